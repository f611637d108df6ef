//! `fkin check`, `fkin graph`, `fkin convert` and `--urdf` on other commands.

// A failing test reports by panicking.
#![allow(clippy::panic)]

use std::path::{Path, PathBuf};

use crate::pose::fkin;

fn data(name: &str) -> String {
    let p: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fkin/tests/data/urdf")
        .join(name);
    p.display().to_string()
}

#[test]
fn check_prints_root_tree_counts_and_order() {
    let file = data("two_link_arm.urdf");
    let (code, out, err) = fkin(&["check", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("robot 'two_link_arm'"), "{out}");
    assert!(
        out.contains("root link: base_link (1 child joint)"),
        "{out}"
    );
    assert!(
        out.contains("base_link --[joint1 (revolute)]--> link1"),
        "{out}"
    );
    assert!(
        out.contains("    link1 --[joint2 (revolute)]--> link2"),
        "{out}"
    );
    assert!(out.contains("3 links, 2 joints: 2 revolute"), "{out}");
    assert!(out.contains("q has 2 values: joint1, joint2"), "{out}");
}

#[test]
fn check_reports_warnings_with_their_lines() {
    let file = data("all_joint_types.urdf");
    let (code, out, err) = fkin(&["check", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("1 floating, 1 planar"), "{out}");
    assert!(
        err.contains(&format!(
            "{file}:112:3: warning: skipped 1 <transmission>, 1 <gazebo> (not used for kinematics)"
        )),
        "{err}"
    );
    assert!(err.contains("mesh or texture files not found"), "{err}");
    assert!(err.contains("meshes/finger.stl"), "{err}");
}

#[test]
fn check_failure_shows_file_line_column_and_caret_exit_2() {
    let file = data("broken/bad_number.urdf");
    let (code, out, err) = fkin(&["check", &file]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines[0],
        format!("{file}:7:22: error: xyz=\"0.1 oops 0.2 0.3\": 'oops' is not a finite number")
    );
    assert!(
        lines[1].ends_with("|     <origin xyz=\"0.1 oops 0.2 0.3\"/>"),
        "{err}"
    );
    assert_eq!(lines[2].find('^'), Some(8 + 21), "{err}");
}

#[test]
fn regression_a_duplicate_name_and_a_too_large_origin_point_at_the_place_at_fault() {
    let dir = std::env::temp_dir().join(format!("fkin-cli-urdf-faults-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dup = dir.join("dup.urdf");
    std::fs::write(
        &dup,
        "<robot name=\"r\">\n  <link name=\"a\"/><link name=\"a\"/>\n</robot>\n",
    )
    .unwrap();
    let file = dup.display().to_string();
    let (code, _, err) = fkin(&["check", &file]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        err.lines().next(),
        Some(
            format!(
                "{file}:2:19: error: duplicate link name 'a' (first defined at {file}:2:3); \
                 rename one of them"
            )
            .as_str()
        ),
        "{err}"
    );
    let big = dir.join("big.urdf");
    std::fs::write(
        &big,
        "<robot name=\"r\">\n  <link name=\"a\"/><link name=\"b\"/>\n  \
         <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>\n    \
         <origin rpy=\"0 0 0\" xyz=\"1e300 0 0\"/>\n  </joint>\n</robot>\n",
    )
    .unwrap();
    let file = big.display().to_string();
    for args in [vec!["check", &file], vec!["pose", "--urdf", &file]] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{err}");
        let lines: Vec<&str> = err.lines().collect();
        assert!(
            lines[0].starts_with(&format!(
                "{file}:4:30: error: joint or frame 'j': its origin has a translation of 1e300 m"
            )),
            "{err}"
        );
        assert_eq!(lines[2].find('^'), Some(8 + 29), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pose_urdf_by_joint_name_matches_library() {
    let file = data("two_link_arm.urdf");
    let (code, out, err) = fkin(&[
        "pose",
        "--urdf",
        &file,
        "--joint",
        "joint2=-0.4",
        "--joint",
        "joint1=0.5",
        "--frame",
        "link2",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["robot"], "two_link_arm");
    assert_eq!(v["q"], serde_json::json!([0.5, -0.4]));
    assert_eq!(v["frames"][0]["name"], "link2");
    let text = std::fs::read_to_string(&file).expect("file");
    let model = fkin::urdf::load_model(&text, &file, &Default::default()).expect("model");
    let mut d = fkin::Data::new(&model);
    fkin::forward_kinematics_frames(&model, &mut d, &[0.5, -0.4]).expect("fk");
    let m = d
        .frame(model.frame_id("link2").expect("link2"))
        .unwrap()
        .to_matrix();
    for r in 0..4 {
        for c in 0..4 {
            let got = v["frames"][0]["matrix"][r][c].as_f64().expect("number");
            assert!(
                (got - m[r][c]).abs() < 1e-12,
                "{r},{c}: {got} vs {}",
                m[r][c]
            );
        }
    }
}

#[test]
fn pose_urdf_all_lists_every_link_and_floating_base_adds_seven_values() {
    let file = data("two_link_arm.urdf");
    let (code, out, err) = fkin(&["pose", "--urdf", &file, "--all", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let names: Vec<&str> = v["frames"]
        .as_array()
        .expect("frames")
        .iter()
        .map(|f| f["name"].as_str().expect("name"))
        .collect();
    assert_eq!(names, ["base_link", "link1", "link2"]);
    let (code, out, err) = fkin(&[
        "pose",
        "--urdf",
        &file,
        "--floating-base",
        "--joint",
        "root_joint.z=2",
        "--frame",
        "base_link",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["q"].as_array().expect("q").len(), 9);
    assert_eq!(v["frames"][0]["matrix"][2][3], 2.0);
}

#[test]
fn pose_unknown_joint_name_is_an_error_naming_the_variables() {
    let file = data("two_link_arm.urdf");
    let (code, _, err) = fkin(&["pose", "--urdf", &file, "--joint", "elbow=1"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown joint variable 'elbow'"), "{err}");
    assert!(err.contains("joint1, joint2"), "{err}");
}

#[test]
fn bench_runs_on_a_urdf() {
    let file = data("two_link_arm.urdf");
    let (code, out, err) = fkin(&["bench", "--urdf", &file, "--runs", "1", "--calls", "10"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("two_link_arm: 2 joint variables"), "{out}");
}

#[test]
fn convert_builtin_to_urdf_then_pose_matches_the_dh_robot() {
    let dir = std::env::temp_dir().join(format!("fkin-urdf-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for robot in ["puma560", "puma560-sdh", "stanford", "panda"] {
        let out = dir.join(format!("{robot}.urdf"));
        let out = out.display().to_string();
        let (code, _, err) = fkin(&["convert", "--robot", robot, "--to", "urdf", "-o", &out]);
        assert_eq!(code, 0, "{err}");
        let (code, _, err) = fkin(&["check", &out]);
        assert_eq!(code, 0, "{robot}: {err}");
        let q = "0.1,-0.5,0.8,0.2,0.4,-0.3,0.5";
        let n = fkin::robots::by_name(robot).expect("robot").nq();
        let q: String = q.split(',').take(n).collect::<Vec<_>>().join(",");
        let (c1, dh, e1) = fkin(&[
            "pose", "--robot", robot, "--q", &q, "--all", "--format", "json",
        ]);
        let (c2, urdf, e2) = fkin(&[
            "pose", "--urdf", &out, "--q", &q, "--all", "--format", "json",
        ]);
        assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
        let dh: serde_json::Value = serde_json::from_str(&dh).expect("json");
        let urdf: serde_json::Value = serde_json::from_str(&urdf).expect("json");
        for f in dh["frames"].as_array().expect("frames") {
            let g = urdf["frames"]
                .as_array()
                .expect("frames")
                .iter()
                .find(|g| g["name"] == f["name"])
                .unwrap_or_else(|| panic!("{robot}: no {} in the URDF", f["name"]));
            for r in 0..4 {
                for c in 0..4 {
                    let (a, b) = (
                        f["matrix"][r][c].as_f64().expect("n"),
                        g["matrix"][r][c].as_f64().expect("n"),
                    );
                    assert!((a - b).abs() < 1e-12, "{robot} {}: {a} vs {b}", f["name"]);
                }
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_urdf_to_urdf_keeps_visuals() {
    let file = data("all_joint_types.urdf");
    let (code, out, err) = fkin(&["convert", "--urdf", &file, "--to", "urdf"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("<mesh filename=\"meshes/finger.stl\" scale=\"0.001 0.001 0.001\"/>"),
        "{out}"
    );
    assert!(
        out.contains("<mimic joint=\"elbow\" multiplier=\"-0.5\" offset=\"0.25\"/>"),
        "{out}"
    );
}

#[test]
fn graph_dot_has_a_node_per_link_and_a_labelled_edge_per_joint() {
    let file = data("two_link_arm.urdf");
    let (code, out, err) = fkin(&["graph", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("digraph \"two_link_arm\" {"), "{out}");
    for l in ["base_link", "link1", "link2"] {
        assert!(out.contains(&format!("  \"{l}\";")), "{out}");
    }
    assert!(
        out.contains("\"link1\" -> \"link2\" [label=\"joint2 (revolute)\\nxyz: 0 0 0.3\\nrpy: 1.5708 0 0\"];"),
        "{out}"
    );
}

#[test]
fn graph_svg_is_well_formed_xml_with_every_link() {
    let file = data("all_joint_types.urdf");
    let (code, out, err) = fkin(&["graph", &file, "--format", "svg"]);
    assert_eq!(code, 0, "{err}");
    let doc = roxmltree::Document::parse(&out).expect("well-formed SVG");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.parent().is_some_and(|p| p.has_tag_name("g")))
        .filter_map(|n| n.text().map(str::to_string))
        .collect();
    let urdf = std::fs::read_to_string(&file).expect("file");
    let parsed = fkin::urdf::parse(&urdf, &file).expect("parse");
    assert_eq!(texts.len(), parsed.document.links.len());
    for l in &parsed.document.links {
        assert!(texts.contains(&l.name), "{} missing", l.name);
    }
    assert_eq!(
        doc.descendants().filter(|n| n.has_tag_name("line")).count(),
        parsed.document.joints.len()
    );
    // Link boxes in one row never overlap, and children sit below parents.
    let attr = |n: roxmltree::Node, a: &str| {
        n.attribute(a)
            .and_then(|v| v.parse::<f64>().ok())
            .expect("number")
    };
    let mut boxes: Vec<(f64, f64, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.parent().is_some_and(|p| p.has_tag_name("g")))
        .map(|n| (attr(n, "y"), attr(n, "x"), attr(n, "x") + attr(n, "width")))
        .collect();
    boxes.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    for w in boxes.windows(2) {
        if w[0].0 == w[1].0 {
            assert!(w[0].2 <= w[1].1, "overlapping boxes {w:?}");
        }
    }
    for l in doc.descendants().filter(|n| n.has_tag_name("line")) {
        assert!(attr(l, "y2") > attr(l, "y1"));
    }
}

#[test]
fn package_uris_resolve_through_ros_package_path_and_ament_prefix_path() {
    let dir = std::env::temp_dir().join(format!("fkin-pkg-env-{}", std::process::id()));
    let mesh = dir.join("ws/src/my_robot/meshes");
    let share = dir.join("install/share/my_robot/meshes");
    std::fs::create_dir_all(&mesh).expect("dir");
    std::fs::create_dir_all(&share).expect("dir");
    std::fs::write(mesh.join("a.stl"), "solid").expect("file");
    std::fs::write(share.join("a.stl"), "solid").expect("file");
    let urdf = dir.join("robot.urdf");
    std::fs::write(
        &urdf,
        "<robot name=\"r\"><link name=\"a\"><visual><geometry><mesh filename=\"package://my_robot/meshes/a.stl\"/></geometry></visual></link></robot>",
    )
    .expect("urdf");
    let urdf = urdf.display().to_string();
    let run = |env: &[(&str, String)]| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_fkin"));
        c.args(["check", &urdf])
            .env_remove("ROS_PACKAGE_PATH")
            .env_remove("AMENT_PREFIX_PATH");
        for (k, v) in env {
            c.env(k, v);
        }
        let out = c.output().expect("run");
        assert_eq!(out.status.code(), Some(0));
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    assert!(run(&[]).contains("1 mesh or texture file not found"));
    let ros = format!("/nonexistent:{}", dir.join("ws/src").display());
    assert!(!run(&[("ROS_PACKAGE_PATH", ros)]).contains("not found"));
    let ament = dir.join("install").display().to_string();
    assert!(!run(&[("AMENT_PREFIX_PATH", ament)]).contains("not found"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_link_and_a_joint_of_one_name_are_told_apart_by_kind() {
    // As anymal_c's LF_HAA: a link and the revolute joint after it share a
    // name. The name finds the link (which the joint does not move);
    // `joint:LF_HAA` the joint's frame, which turns with it.
    let dir = std::env::temp_dir().join(format!("fkin-same-name-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("same.urdf");
    std::fs::write(
        &file,
        r#"<robot name="same"><link name="base"/><link name="LF_HAA"/><link name="hip"/>
  <joint name="mount" type="fixed"><parent link="base"/><child link="LF_HAA"/><origin xyz="1 0 0"/></joint>
  <joint name="LF_HAA" type="revolute"><parent link="LF_HAA"/><child link="hip"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let yaw = |args: &[&str]| -> (String, f64) {
        let mut all = vec!["pose", "--urdf", f, "--q", "0.5", "--format", "json"];
        all.extend(args);
        let (code, out, err) = fkin(&all);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let frame = &v["frames"][0];
        (
            frame["name"].as_str().unwrap().to_string(),
            frame["rpy"][2].as_f64().unwrap(),
        )
    };
    assert_eq!(yaw(&["--frame", "LF_HAA"]), ("LF_HAA".to_string(), 0.0));
    assert_eq!(
        yaw(&["--frame", "link:LF_HAA"]),
        ("LF_HAA".to_string(), 0.0)
    );
    let (name, turn) = yaw(&["--frame", "joint:LF_HAA"]);
    assert_eq!(name, "joint:LF_HAA");
    assert!((turn - 0.5).abs() < 1e-15, "{turn}");
    let (code, _, err) = fkin(&["pose", "--urdf", f, "--frame", "joint:nowhere"]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn graph_labels_give_tiny_and_huge_offsets_in_scientific_form() {
    let dir = std::env::temp_dir().join(format!("fkin-graph-num-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("nums.urdf");
    std::fs::write(
        &file,
        r#"<robot name="n"><link name="a"/><link name="b"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1e-7 1e20 0.5" rpy="0 0 -0.25"/></joint></robot>"#,
    )
    .unwrap();
    let (code, out, err) = fkin(&["graph", file.to_str().unwrap(), "--format", "dot"]);
    assert_eq!(code, 0, "{err}");
    // 1e-7 was "0", 1e20 twenty-one digits.
    assert!(out.contains("xyz: 1e-7 1e20 0.5"), "{out}");
    assert!(out.contains("rpy: 0 0 -0.25"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_quaternion_of_components_near_the_largest_double_has_its_norm_said_finitely() {
    let file = data("all_joint_types.urdf");
    let (code, _, err) = fkin(&[
        "pose",
        "--urdf",
        &file,
        "--q=0,0,0,1e308,1e308,1e308,1e308,0,0,0,0,0,0,0,0",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("has norm above 1.8e308"), "{err}");
    assert!(!err.contains("inf"), "{err}");
}
