//! `fkin check` and `fkin graph` on files a newcomer brings.

use std::path::PathBuf;

use crate::pose::fkin;

fn write(name: &str, text: &str) -> String {
    let dir: PathBuf = std::env::temp_dir().join(format!("fkin-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p.display().to_string()
}

/// A 2-joint arm whose hand carries two fingers, the second mimicking the first.
const GRIPPER: &str = r#"<robot name="g"><link name="base"/><link name="l1"/><link name="l2"/><link name="hand"/><link name="tcp"/><link name="left"/><link name="right"/>
<joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
<joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0 0 1"/><axis xyz="0 1 0"/></joint>
<joint name="hand_joint" type="fixed"><parent link="l2"/><child link="hand"/><origin xyz="0 0 0.5"/></joint>
<joint name="tcp_joint" type="fixed"><parent link="hand"/><child link="tcp"/><origin xyz="0 0 0.1"/></joint>
<joint name="f1" type="prismatic"><parent link="hand"/><child link="left"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
<joint name="f2" type="prismatic"><parent link="hand"/><child link="right"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="f1"/></joint>
<gazebo/><gazebo/><transmission name="t"/>
</robot>"#;

#[test]
fn regression_pose_default_is_the_tool_frame_not_the_last_finger_and_says_so() {
    let file = write("gripper.urdf", GRIPPER);
    let (code, out, err) = fkin(&["pose", "--urdf", &file, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"name\": \"tcp\""), "{out}");
    assert!(
        err.contains("end effector 'tcp'") && err.contains("--frame"),
        "{err}"
    );
    let (code, _, err) = fkin(&["pose", "--urdf", &file, "--frame", "base"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("frame 'base' has no moving joint above it"),
        "{err}"
    );
}

#[test]
fn check_lists_the_end_effector_and_counts_mimic_joints_unambiguously() {
    let file = write("gripper_check.urdf", GRIPPER);
    let (code, out, err) = fkin(&["check", "-q", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("6 joints: 2 continuous, 2 prismatic, 2 fixed\n"),
        "{out}"
    );
    assert!(
        out.contains("1 of the moving joints is a mimic joint"),
        "{out}"
    );
    assert!(out.contains("end effector: tcp ("), "{out}");
    assert!(
        err.contains("skipped 2 <gazebo>, 1 <transmission>"),
        "{err}"
    );
}

#[test]
fn check_format_json_is_one_object_with_every_part() {
    let file = write("gripper_json.urdf", GRIPPER);
    let (code, out, err) = fkin(&["check", "--format", "json", &file]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["ok"], true);
    assert_eq!(v["robot"], "g");
    assert_eq!(v["root"], "base");
    assert_eq!(v["links"], 7);
    assert_eq!(v["joints"]["total"], 6);
    assert_eq!(v["joints"]["by_type"]["prismatic"], 2);
    assert_eq!(v["mimic"], 1);
    assert_eq!(v["q"], serde_json::json!(["j1", "j2", "f1"]));
    assert_eq!(v["end_effector"]["frame"], "tcp");
    assert_eq!(v["tree"].as_array().map(Vec::len), Some(7));
    assert_eq!(v["tree"][6]["mimics"], "f1");
    assert!(
        v["warnings"][0]["message"]
            .as_str()
            .is_some_and(|m| m.contains("gazebo")),
        "{v}"
    );
}

#[test]
fn check_strict_makes_lenient_readings_errors() {
    let text = GRIPPER.replace(
        "<link name=\"l1\"/>",
        "<link name=\"l1\"><inertial><mass value=\"1\"/></inertial></link>",
    );
    let file = write("lenient.urdf", &text);
    let (code, _, err) = fkin(&["check", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("<inertial> without <inertia>"), "{err}");
    let (code, _, err) = fkin(&["check", "--strict", &file]);
    assert_eq!(code, 2);
    assert!(err.contains("error:") && err.contains("--strict"), "{err}");
    let (code, _, err) = fkin(&["pose", "--urdf", &file, "--strict"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("<inertial> without <inertia>"), "{err}");
    let (code, _, err) = fkin(&["pose", "--urdf", &file]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn regression_graph_refuses_to_write_dot_into_a_png() {
    let file = write("gripper_graph.urdf", GRIPPER);
    let png = write("graph.png", "");
    std::fs::remove_file(&png).expect("rm");
    let (code, _, err) = fkin(&["graph", &file, "-o", &png]);
    assert_eq!(code, 2);
    assert!(err.contains(".svg") && err.contains(".dot"), "{err}");
    assert!(!std::path::Path::new(&png).exists());
    let (code, _, err) = fkin(&[
        "graph",
        &file,
        "--format",
        "dot",
        "-o",
        &png.replace(".png", ".svg"),
    ]);
    assert_eq!(code, 2, "{err}");
    // An explicit format wins over an extension of no picture kind, but
    // still not over .png.
    let txt = png.replace(".png", ".txt");
    let (code, _, err) = fkin(&["graph", &file, "--format", "dot", "-o", &txt]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&txt)
        .unwrap()
        .starts_with("digraph"));
    let (code, _, err) = fkin(&["graph", &file, "--format", "dot", "-o", &png]);
    assert_eq!(code, 2, "{err}");
    assert!(!std::path::Path::new(&png).exists());
}

#[test]
fn regression_graph_svg_sibling_labels_do_not_overlap_and_edges_have_arrowheads() {
    let file = write("gripper_svg.urdf", GRIPPER);
    let (code, svg, err) = fkin(&["graph", &file, "--format", "svg"]);
    assert_eq!(code, 0, "{err}");
    let doc = roxmltree::Document::parse(&svg).expect("svg");
    let lines: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("line"))
        .collect();
    assert_eq!(lines.len(), 6);
    assert!(lines.iter().all(|l| l
        .attribute("marker-end")
        .is_some_and(|m| m.starts_with("url(#"))));
    // Edge labels: the three children of `hand` (tcp, left, right) are
    // labelled in separate columns at least as wide as their longest line.
    let labels: Vec<(f64, usize)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.children().any(|c| c.has_tag_name("tspan")))
        .map(|t| {
            let x: f64 = t.attribute("x").and_then(|v| v.parse().ok()).expect("x");
            let widest = t
                .children()
                .filter_map(|c| c.text())
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0);
            (x, widest)
        })
        .collect();
    assert_eq!(labels.len(), 6);
    let mut xs: Vec<(f64, usize)> = labels[3..].to_vec();
    xs.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in xs.windows(2) {
        // 10 px text: a character is at most about 6 px wide.
        let need = 3.0 * (w[0].1 + w[1].1) as f64;
        assert!(w[1].0 - w[0].0 >= need, "labels overlap: {w:?}");
    }
    // No edge is drawn over a label: every label comes after every line,
    // on a white box of its own.
    let order: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("line") || n.has_tag_name("text"))
        .map(|n| n.tag_name().name())
        .collect();
    let last_line = order.iter().rposition(|t| *t == "line").expect("lines");
    let first_text = order.iter().position(|t| *t == "text").expect("labels");
    assert!(last_line < first_text, "{order:?}");
    let boxes = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("white"))
        .count();
    assert_eq!(boxes, 1 + 6, "the page and one box a label");
}

#[test]
fn check_format_json_of_a_bad_file_is_one_object_with_the_error() {
    let file = write(
        "malformed_json.urdf",
        "<robot name=\"x\"><link name=\"a\"/>\n<joint name=\"j\" type=\"revolute\"",
    );
    let (code, out, err) = fkin(&["check", "--format", "json", &file]);
    assert_eq!(code, 2, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["ok"], false, "{v}");
    assert_eq!(v["file"], file.as_str());
    let e = &v["error"];
    assert_eq!(e["file"], file.as_str(), "{v}");
    assert_eq!(
        (e["line"].as_u64(), e["column"].as_u64()),
        (Some(2), Some(32)),
        "{v}"
    );
    assert!(
        e["message"]
            .as_str()
            .is_some_and(|m| m.starts_with("malformed XML")),
        "{v}"
    );
    // The text error is still on stderr.
    assert!(
        err.contains(&format!("{file}:2:32: error: malformed XML")),
        "{err}"
    );
    // An error without a place (a file that cannot be read) has null line and column.
    let missing = format!("{file}.missing");
    let (code, out, err) = fkin(&["check", "--format", "json", &missing]);
    assert_eq!(code, 2, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["ok"], false, "{v}");
    assert!(
        v["error"]["line"].is_null() && v["error"]["column"].is_null(),
        "{v}"
    );
    assert!(
        v["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("cannot read")),
        "{v}"
    );
    assert!(err.starts_with("fkin: error: cannot read"), "{err}");
}

#[test]
fn graph_of_an_mjcf_or_sdformat_file_says_how_to_draw_it() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../fkin/tests/data");
    for file in ["mjcf/humanoid.xml", "sdf/two_link_arm_1_9.sdf"] {
        let path = format!("{data}/{file}");
        let (code, _, err) = fkin(&["graph", &path]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("--to urdf -o robot.urdf`, then `fkin graph robot.urdf`"),
            "{err}"
        );
        // A way that works whatever its joint kinds (humanoid's ball joints
        // have no URDF form).
        assert!(
            err.contains(&format!("`fkin check {path}` prints")),
            "{err}"
        );
        let (code, out, err) = fkin(&["check", &path]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("--["), "{out}");
    }
}

#[test]
fn check_counts_the_xacro_expansions_warnings_with_the_files() {
    // It printed the expansion's warnings, then "0 warnings".
    let file = write(
        "warns.urdf.xacro",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n  \
         <xacro:property name=\"len\" value=\"0.5\"/>\n  <link name=\"a\"/><link name=\"b\"/>\n  \
         <joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>\
         <origin xyz=\"${len} 0 0\"/></joint>\n</robot>\n",
    );
    let (code, out, err) = fkin(&["check", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("redefining global symbol: len"), "{err}");
    assert!(
        out.contains("1 warning (1 from the xacro expansion, printed above)"),
        "{out}"
    );
    let (code, out, err) = fkin(&["check", "--format", "json", &file]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let w = &v["warnings"];
    assert_eq!(w.as_array().map(Vec::len), Some(1), "{v}");
    assert!(
        w[0]["message"]
            .as_str()
            .is_some_and(|m| m.contains("redefining global symbol: len")),
        "{v}"
    );
    assert_eq!(w[0]["line"], 2, "{v}");
}

#[test]
fn check_reads_a_dh_table_or_poe_file_as_dh_and_poe_read_it() {
    let examples = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let (code, out, err) = fkin(&["check", &format!("{examples}/puma560.toml")]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("a DH table") && out.contains("6 joints") && out.contains("0 warnings"),
        "{out}"
    );
    let (code, out, err) = fkin(&[
        "check",
        &format!("{examples}/mr-3r.toml"),
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(
        (v["ok"].as_bool(), v["kind"].as_str()),
        (Some(true), Some("poe")),
        "{out}"
    );
    // Its unit warnings, as --dh gives them, counted.
    let deg = write(
        "deg.toml",
        "name = \"d\"\nconvention = \"standard\"\nangles = \"radians\"\n[[joint]]\nalpha = 90\na = 0\nd = 0\n",
    );
    let (code, out, err) = fkin(&["check", &deg]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("deg.toml:5:9: warning: alpha = 90 under angles = \"radians\""),
        "{err}"
    );
    assert!(out.contains("1 warning"), "{out}");
    // Its errors at FILE:LINE:COL, in the file's words, exit 2; a .toml
    // file without the keys of either kind is read as a DH table.
    let typo = write("typo.toml", "[[joint]]\nalpha = 0\na = \"zero\"\nd = 0\n");
    let (code, _, err) = fkin(&["check", &typo]);
    assert_eq!(code, 2);
    assert!(
        err.contains("typo.toml:3:5: error: string \"zero\" where a number is expected")
            && err.contains("    3 | a = \"zero\""),
        "{err}"
    );
}
