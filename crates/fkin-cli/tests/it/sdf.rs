//! `--sdf` on the robot commands, `fkin check` and `fkin convert` on
//! SDFormat files: the same poses as the same robot in URDF, loop closures
//! named, located errors with exit code 2.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::pose::fkin;

fn data(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fkin/tests/data")
        .join(rel)
        .display()
        .to_string()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fkin-cli-sdf-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn matrices(json: &str) -> Vec<(String, Vec<Vec<f64>>)> {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let m = f["matrix"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| {
                    r.as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect()
                })
                .collect();
            (f["name"].as_str().unwrap().to_string(), m)
        })
        .collect()
}

fn frame<'a>(frames: &'a [(String, Vec<Vec<f64>>)], name: &str) -> &'a Vec<Vec<f64>> {
    &frames
        .iter()
        .find(|f| f.0 == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .1
}

fn max_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

const FOUR_BAR: &str = r#"<sdf version="1.7"><model name="four_bar">
  <link name="a"/><link name="b"><pose>0 1 0 0 0 0</pose></link>
  <link name="c"><pose>1 1 0 0 0 0</pose></link><link name="d"><pose>1 0 0 0 0 0</pose></link>
  <joint name="ab" type="revolute"><parent>a</parent><child>b</child><axis><xyz>0 0 1</xyz></axis></joint>
  <joint name="bc" type="revolute"><parent>b</parent><child>c</child><axis><xyz>0 0 1</xyz></axis></joint>
  <joint name="ad" type="revolute"><parent>a</parent><child>d</child><axis><xyz>0 0 1</xyz></axis></joint>
  <joint name="dc" type="revolute"><parent>d</parent><child>c</child><axis><xyz>0 0 1</xyz></axis></joint>
</model></sdf>"#;

#[test]
fn pose_with_sdf_equals_pose_with_the_same_arm_in_urdf() {
    let q = "0.3,-1.2";
    let (code, sdf_out, err) = fkin(&[
        "pose",
        "--sdf",
        &data("sdf/two_link_arm_1_6.sdf"),
        "--q",
        q,
        "--all",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, urdf_out, err) = fkin(&[
        "pose",
        "--urdf",
        &data("urdf/two_link_arm.urdf"),
        "--q",
        q,
        "--all",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let (s, u) = (matrices(&sdf_out), matrices(&urdf_out));
    for link in ["base_link", "link1", "link2"] {
        assert!(max_diff(frame(&s, link), frame(&u, link)) < 1e-12, "{link}");
    }
    // --floating-base: the base link's world pose comes first in q.
    let (code, out, err) = fkin(&[
        "pose",
        "--sdf",
        &data("sdf/turned_axis_1_6.sdf"),
        "--floating-base",
        "--joint",
        "world_to_a.z=2",
        "--joint",
        "world_to_a.qw=1",
        "--frame",
        "a",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let a = frame(&matrices(&out), "a").clone();
    assert!(
        (a[2][3] - 2.0).abs() < 1e-15 && (a[0][0] - 1.0).abs() < 1e-15,
        "{out}"
    );
    let (code, _, err) = fkin(&["pose", "--robot", "puma560", "--floating-base"]);
    assert_eq!(code, 2);
    assert!(err.contains("--urdf <FILE>|--sdf <FILE>"), "{err}");
    // By name, as for URDF.
    let (code, by_name, err) = fkin(&[
        "pose",
        "--sdf",
        &data("sdf/two_link_arm_1_9.sdf"),
        "--joint",
        "joint1=0.3",
        "--joint",
        "joint2=-1.2",
        "--frame",
        "link2",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(max_diff(frame(&matrices(&by_name), "link2"), frame(&u, "link2")) < 1e-12);
}

#[test]
fn check_names_the_loop_closures_and_convert_refuses_them_for_urdf() {
    let dir = scratch("four-bar");
    let file = dir.join("four_bar.sdf");
    std::fs::write(&file, FOUR_BAR).unwrap();
    let f = file.to_str().unwrap();
    let (code, out, err) = fkin(&["check", f]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("1 loop closure"), "{out}");
    assert!(
        out.contains("dc (revolute): d → c at ") && out.contains("four_bar.sdf:7:3"),
        "{out}"
    );
    assert!(out.contains("q has 3 values: ab, bc, ad"), "{out}");
    assert!(err.contains("closes a kinematic loop"), "{err}");
    let (code, out, _) = fkin(&["check", f, "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["loop_closures"][0]["joint"], "dc");
    assert_eq!(v["loop_closures"][0]["line"], 7);
    // The pose still runs (the tree), warning about the closure.
    let (code, _, err) = fkin(&["pose", "--sdf", f, "--q", "0.1,0.2,0.3"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("'dc'"), "{err}");
    let (code, out, err) = fkin(&["convert", f, "--to", "urdf"]);
    assert_eq!(code, 2, "{out}");
    assert!(
        err.contains("URDF cannot hold") && err.contains("'dc'"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_sdf_to_urdf_keeps_every_link_pose() {
    let dir = scratch("convert");
    let out_file = dir.join("arm.urdf");
    let (code, _, err) = fkin(&[
        "convert",
        &data("sdf/two_link_arm_1_9.sdf"),
        "--to",
        "urdf",
        "-o",
        out_file.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let q = "0.7,0.4";
    let (_, a, _) = fkin(&[
        "pose",
        "--sdf",
        &data("sdf/two_link_arm_1_9.sdf"),
        "--q",
        q,
        "--all",
        "--format",
        "json",
    ]);
    let (code, b, err) = fkin(&[
        "pose",
        "--urdf",
        out_file.to_str().unwrap(),
        "--q",
        q,
        "--all",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let (a, b) = (matrices(&a), matrices(&b));
    for link in ["base_link", "link1", "link2", "tool"] {
        assert!(max_diff(frame(&a, link), frame(&b, link)) < 1e-12, "{link}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sdf_errors_are_located_with_exit_code_2() {
    let dir = scratch("errors");
    let file = dir.join("ball.sdf");
    std::fs::write(
        &file,
        "<sdf version=\"1.9\"><model name=\"m\"><link name=\"a\"/><link name=\"b\"/>\n  <joint name=\"shoulder\" type=\"ball\"><parent>a</parent><child>b</child></joint>\n  <joint name=\"g\" type=\"gearbox\"><parent>a</parent><child>b</child></joint>\n</model></sdf>",
    )
    .unwrap();
    let (code, _, err) = fkin(&["pose", "--sdf", file.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("ball.sdf:3:3: error: joint 'g' is a gearbox joint"),
        "{err}"
    );
    assert!(err.contains("    3 |   <joint name=\"g\""), "{err}");
    // Without the gearbox the ball joint reads: 4 quaternion values, by name.
    std::fs::write(
        &file,
        "<sdf version=\"1.9\"><model name=\"m\"><link name=\"a\"/><link name=\"b\"><pose>1 0 0 0 0 0</pose></link>\n  <joint name=\"shoulder\" type=\"ball\"><parent>a</parent><child>a</child></joint>\n</model></sdf>",
    )
    .unwrap();
    let (code, _, err) = fkin(&["check", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("ball.sdf:2:3: error: joint 'shoulder': parent and child are the same link"),
        "{err}"
    );
    std::fs::write(
        &file,
        "<sdf version=\"1.9\"><model name=\"m\"><link name=\"a\"/><link name=\"b\"><pose>1 0 0 0 0 0</pose></link>\n  <joint name=\"shoulder\" type=\"ball\"><pose>-1 0 0 0 0 0</pose><parent>a</parent><child>b</child></joint>\n</model></sdf>",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let h = std::f64::consts::FRAC_PI_4;
    let (qz, qw) = (
        format!("shoulder.qz={}", h.sin()),
        format!("shoulder.qw={}", h.cos()),
    );
    let (code, out, err) = fkin(&[
        "pose", "--sdf", f, "--joint", &qz, "--joint", &qw, "--frame", "b", "--format", "json",
    ]);
    assert_eq!(code, 0, "{err}");
    // A quarter turn about z through the origin takes b from (1, 0, 0) to (0, 1, 0).
    let m = matrices(&out);
    let b = frame(&m, "b");
    assert!(
        (b[0][3]).abs() < 1e-15 && (b[1][3] - 1.0).abs() < 1e-15,
        "{out}"
    );
    let (code, _, err) = fkin(&["convert", f, "--to", "urdf"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("ball joint shoulder: URDF has no ball (spherical) joint"),
        "{err}"
    );
    // What is read leniently is an error under --strict.
    let (code, _, err) = fkin(&["check", &data("sdf/default_axes_1_7.sdf")]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("joint 'j' has no <axis>"), "{err}");
    let (code, _, err) = fkin(&["check", &data("sdf/default_axes_1_7.sdf"), "--strict"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("default_axes_1_7.sdf:9:5: error: joint 'j' has no <axis>")
            && err.contains("--strict"),
        "{err}"
    );
    let world = dir.join("w.sdf");
    std::fs::write(&world, r#"<sdf version="1.6"><world name="w"><model name="a"><link name="l"/></model><model name="b"><link name="l"/></model></world></sdf>"#).unwrap();
    let (code, _, err) = fkin(&["check", world.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("2 models: a, b; choose one with --sdf-model NAME"),
        "{err}"
    );
    let (code, out, err) = fkin(&["check", world.to_str().unwrap(), "--sdf-model", "b"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("model 'b'"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn model_uris_resolve_through_package_path_and_the_gazebo_variables() {
    let dir = scratch("include");
    std::fs::create_dir_all(dir.join("models/arm")).unwrap();
    std::fs::copy(
        data("sdf/two_link_arm_1_6.sdf"),
        dir.join("models/arm/model.sdf"),
    )
    .unwrap();
    let top = dir.join("top.sdf");
    std::fs::write(&top, r#"<sdf version="1.7"><model name="pair"><include><uri>model://arm</uri><name>left</name></include></model></sdf>"#).unwrap();
    let t = top.to_str().unwrap();
    let (code, out, err) = fkin(&[
        "check",
        t,
        "--package-path",
        dir.join("models").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("q has 2 values: left::joint1, left::joint2"),
        "{out}"
    );
    for var in ["GZ_SIM_RESOURCE_PATH", "SDF_PATH", "GAZEBO_MODEL_PATH"] {
        let o = Command::new(env!("CARGO_BIN_EXE_fkin"))
            .args(["check", t])
            .env(
                var,
                format!("/nonexistent:{}", dir.join("models").display()),
            )
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{var}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let o = Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args(["check", t])
        .env_remove("GZ_SIM_RESOURCE_PATH")
        .env_remove("IGN_GAZEBO_RESOURCE_PATH")
        .env_remove("SDF_PATH")
        .env_remove("GAZEBO_MODEL_PATH")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("top.sdf:1:48: error: cannot resolve <uri>model://arm</uri>")
            && err.contains("--package-path"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
