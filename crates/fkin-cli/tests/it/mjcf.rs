//! `--mjcf` on the robot commands, `fkin check` and `fkin convert` on MJCF.

use std::path::PathBuf;

use crate::pose::fkin;

fn data(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../fkin/tests/data/mjcf")
        .join(name)
        .display()
        .to_string()
}

fn write(name: &str, text: &str) -> String {
    let dir: PathBuf = std::env::temp_dir().join(format!("fkin-mjcf-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p.display().to_string()
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

#[test]
fn a_qpos_row_passes_unchanged_and_names_reach_ball_components() {
    let file = data("humanoid.xml");
    let q: Vec<String> = (0..40)
        .map(|k| match k {
            3 | 12 | 19 => "1".to_string(),
            4..=6 | 13..=15 | 20..=22 => "0".to_string(),
            _ => format!("{:.3}", 0.01 * k as f64),
        })
        .collect();
    let (code, out, err) = fkin(&[
        "pose",
        "--mjcf",
        &file,
        "--q",
        &q.join(","),
        "--frame",
        "head",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let got: Vec<f64> = v["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let want: Vec<f64> = q.iter().map(|s| s.parse().unwrap()).collect();
    assert_eq!(got, want);
    // Without --q: MuJoCo's qpos0 (the free body where the file puts it, head_z at ref 10°).
    let (code, out, err) = fkin(&[
        "pose", "--mjcf", &file, "--frame", "pelvis", "--format", "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(
        v["frames"][0]["position"],
        serde_json::json!([0.0, 0.0, 1.0])
    );
    assert!((v["q"][11].as_f64().unwrap() - 10f64.to_radians()).abs() < 1e-15);
    // A half turn of the shoulder by name.
    let (code, out, err) = fkin(&[
        "pose",
        "--mjcf",
        &file,
        "--joint",
        "right_shoulder.qw=0",
        "--joint",
        "right_shoulder.qx=1",
        "--frame",
        "right_upper_arm",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let m = &json(&out)["frames"][0]["matrix"];
    assert_eq!(m[1][1].as_f64().unwrap(), -1.0, "{m}");
}

#[test]
fn check_lists_the_tree_closures_couplings_and_tendons() {
    let (code, out, err) = fkin(&["check", &data("features.xml")]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("MJCF model 'features'"), "{out}");
    // check lists what is not enforced itself: no note sending to check.
    assert!(!err.contains("see `fkin check"), "{err}");
    let (code, _, err) = fkin(&["pose", "--mjcf", &data("features.xml")]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("reported, not enforced"), "{err}");
    assert!(
        out.contains("base --[yaw (hinge), pitch (hinge)]--> turret"),
        "{out}"
    );
    assert!(
        out.contains("loop closure: connect loop between 'forearm' and 'floater'"),
        "{out}"
    );
    assert!(
        out.contains("loop closure: weld (unnamed) between 'mocap_target' and 'floater'"),
        "{out}"
    );
    assert!(out.contains("coupling follow: elbow"), "{out}");
    assert!(out.contains("(nonlinear)"), "{out}");
    assert!(
        out.contains("tendon sum (fixed): 1·yaw + -2·pitch"),
        "{out}"
    );
    assert!(
        out.contains("mocap bodies (fixed at their file poses): mocap_target"),
        "{out}"
    );
    assert!(
        out.contains("q (MuJoCo's qpos) has 18 values: slider, yaw"),
        "{out}"
    );
    assert!(
        err.contains("2 loop closures (connect/weld), 2 joint couplings, 1 tendon"),
        "{err}"
    );
    let (code, out, _) = fkin(&["check", "--format", "json", &data("features.xml")]);
    assert_eq!(code, 0);
    let v = json(&out);
    assert_eq!(v["format"], "mjcf");
    assert_eq!(
        v["loop_closures"][0]["bodies"],
        serde_json::json!(["forearm", "floater"])
    );
    assert_eq!(v["couplings"][1]["linear"], false);
    assert_eq!(v["joints"]["by_type"]["ball"], 1);
    assert_eq!(v["q"].as_array().unwrap().len(), 18);
}

#[test]
fn a_bad_file_is_a_located_error_with_its_include_chain_and_exit_code_2() {
    let inner = write(
        "inner.xml",
        "<mujoco>\n  <body name=\"b\" euler=\"0 0\"/>\n</mujoco>\n",
    );
    let outer = write(
        "outer.xml",
        "<mujoco><worldbody>\n<include file=\"inner.xml\"/>\n</worldbody></mujoco>\n",
    );
    for args in [
        vec!["check", outer.as_str()],
        vec!["pose", "--mjcf", outer.as_str()],
    ] {
        let (code, out, err) = fkin(&args);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty());
        assert!(
            err.contains(&format!(
                "{inner}:2:25: error: attribute 'euler' needs 3 numbers, got 2"
            )),
            "{err}"
        );
        assert!(
            err.contains(&format!("(included from {outer}:2:16)")),
            "{err}"
        );
        assert!(
            err.contains("    2 |   <body name=\"b\" euler=\"0 0\"/>"),
            "{err}"
        );
    }
    let (code, _, err) = fkin(&["pose", "--mjcf", &outer, "--urdf", &outer]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("cannot be used with"), "{err}");
}

#[test]
fn convert_to_urdf_lists_what_urdf_cannot_hold_and_refuses_ball_joints() {
    let (code, out, err) = fkin(&["convert", &data("panda.xml"), "--to", "urdf"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("<?xml") || out.starts_with("<robot"),
        "{out}"
    );
    assert!(
        err.contains("URDF cannot hold all of MJCF model 'panda'"),
        "{err}"
    );
    assert!(
        err.contains("coupling fingers of 'finger_joint1' dropped"),
        "{err}"
    );
    assert!(err.contains("1 sites become fixed links"), "{err}");
    // The URDF has the same kinematics: the hand at some q.
    let urdf = write("panda.urdf", &out);
    let q = "0.1,-0.4,0.3,-2.0,0.2,1.5,0.7,0.01,0.02";
    let pose = |flag: &str, file: &str| {
        let (code, out, err) = fkin(&[
            "pose", flag, file, "--q", q, "--frame", "hand", "--format", "json",
        ]);
        assert_eq!(code, 0, "{err}");
        json(&out)["frames"][0]["matrix"].clone()
    };
    let (a, b) = (pose("--mjcf", &data("panda.xml")), pose("--urdf", &urdf));
    for i in 0..3 {
        for k in 0..4 {
            let d = (a[i][k].as_f64().unwrap() - b[i][k].as_f64().unwrap()).abs();
            assert!(d < 1e-12, "({i},{k}): {a} vs {b}");
        }
    }
    let (code, out, err) = fkin(&["convert", &data("features.xml"), "--to", "urdf"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains("URDF has no ball joint, and this model has 1: wrist"),
        "{err}"
    );
}

#[test]
fn bench_runs_the_batched_engine_on_an_mjcf_model() {
    let (code, out, err) = fkin(&[
        "bench",
        "--mjcf",
        &data("humanoid.xml"),
        "--batch",
        "64",
        "--runs",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("humanoid"), "{out}");
}

#[test]
fn regression_a_ref_outside_the_range_warns_of_qpos0_not_of_zeros() {
    let file = write(
        "outside.xml",
        r#"<mujoco><worldbody><body name="b"><joint name="j" ref="100" range="-90 90"/></body></worldbody></mujoco>"#,
    );
    let (code, out, err) = fkin(&["pose", "--mjcf", &file, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("joint 'j' = 1.745329 is outside its limits"),
        "{err}"
    );
    assert!(
        err.contains("MuJoCo's qpos0 (each joint at its ref)"),
        "{err}"
    );
    assert!((json(&out)["q"][0].as_f64().unwrap() - 100f64.to_radians()).abs() < 1e-15);
}

#[test]
fn a_converted_urdf_takes_qpos_and_its_note_says_where_the_file_pose_is() {
    let xml = write(
        "ref.xml",
        r#"<mujoco><worldbody><body name="a" pos="0 0 0.1" euler="0 0 90"><joint name="j1" axis="0 0 1" ref="30"/><body name="b" pos="0.3 0 0"><joint name="j2" axis="0 1 0"/><site name="tip" pos="0.2 0 0"/></body></body></worldbody></mujoco>"#,
    );
    let urdf = xml.replace(".xml", ".urdf");
    let (code, _, err) = fkin(&["convert", &xml, "--to", "urdf", "-o", &urdf]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("its q is MuJoCo's qpos")
            && err.contains("at q = ref, not at q = 0: j1=0.5235987755982988"),
        "{err}"
    );
    let position = |args: &[&str]| -> String {
        let (code, out, err) = fkin(args);
        assert_eq!(code, 0, "{err}");
        out.lines()
            .find(|l| l.contains("position"))
            .unwrap_or_default()
            .to_string()
    };
    // The same q gives the same pose; the MJCF default (qpos0) is q = ref.
    for q in ["0,0", "0.4,-0.3"] {
        assert_eq!(
            position(&["pose", "--mjcf", &xml, "--frame", "tip", "--q", q]),
            position(&["pose", "--urdf", &urdf, "--frame", "tip", "--q", q]),
        );
    }
    assert_eq!(
        position(&["pose", "--mjcf", &xml, "--frame", "tip"]),
        position(&[
            "pose",
            "--urdf",
            &urdf,
            "--frame",
            "tip",
            "--q",
            "0.5235987755982988,0"
        ]),
    );
}
