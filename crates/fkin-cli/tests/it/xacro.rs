//! `fkin xacro`, and xacro files wherever a URDF is taken.

#![allow(clippy::panic)]

use std::path::{Path, PathBuf};

use crate::pose::fkin;

fn data(name: &str) -> String {
    let p: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fkin/tests/data/xacro")
        .join(name);
    p.display().to_string()
}

fn share() -> String {
    data("share")
}

#[test]
fn xacro_expands_with_arguments_and_packages() {
    let (code, out, err) = fkin(&[
        "xacro",
        &data("demo_arm.urdf.xacro"),
        "prefix:=l_",
        "--package-path",
        &share(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("<?xml version=\"1.0\" ?>"), "{out}");
    assert!(out.contains("<link name=\"l_base_link\"/>"), "{out}");
    // upper = lower * 0.8, defined lazily before `lower`.
    assert!(
        out.contains("<cylinder length=\"0.4\" radius=\"0.02\"/>"),
        "{out}"
    );
    assert!(
        out.contains("<origin rpy=\"1.5707963267948966 0 0\" xyz=\"0 0 0.4\"/>"),
        "{out}"
    );
    assert!(
        !out.contains("xmlns:xacro") && !out.contains("<xacro:"),
        "{out}"
    );
}

#[test]
fn xacro_writes_the_output_file() {
    let dir = std::env::temp_dir().join(format!("fkin-cli-xacro-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let target = dir.join("arm.urdf");
    let t = target.display().to_string();
    let (code, out, err) = fkin(&[
        "xacro",
        &data("demo_arm.urdf.xacro"),
        "-o",
        &t,
        "--package-path",
        &share(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.is_empty());
    let text = std::fs::read_to_string(&target).unwrap();
    assert!(text.contains("<link name=\"base_link\"/>"), "{text}");
    // The expansion read as a URDF gives the same poses as the xacro file itself.
    let (c1, from_urdf, e1) = fkin(&[
        "pose", "--urdf", &t, "--all", "--format", "json", "--q", "0.3,-0.7",
    ]);
    let (c2, from_xacro, e2) = fkin(&[
        "pose",
        "--urdf",
        &data("demo_arm.urdf.xacro"),
        "--package-path",
        &share(),
        "--all",
        "--format",
        "json",
        "--q",
        "0.3,-0.7",
    ]);
    assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
    assert_eq!(from_urdf, from_xacro);
    assert!(from_xacro.contains("\"forearm\""), "{from_xacro}");
}

#[test]
fn check_and_pose_take_xacro_arguments() {
    let (code, out, err) = fkin(&[
        "check",
        &data("demo_arm.urdf.xacro"),
        "--package-path",
        &share(),
        "prefix:=r_",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("root link: r_base_link"), "{out}");
    assert!(
        out.contains("q has 2 values: r_upper_arm_joint, r_forearm_joint"),
        "{out}"
    );
    let (code, out, err) = fkin(&[
        "pose",
        "--urdf",
        &data("demo_arm.urdf.xacro"),
        "--package-path",
        &share(),
        "--xacro-arg",
        "prefix:=r_",
        "--frame",
        "r_forearm",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("frame r_forearm"), "{out}");
    let (code, out, err) = fkin(&[
        "convert",
        &data("demo_arm.urdf.xacro"),
        "--package-path",
        &share(),
        "--to",
        "dh",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.is_empty());
}

#[test]
fn xacro_errors_give_file_line_column_caret_and_macro_stack() {
    let file = data("broken_macro.urdf.xacro");
    let (code, out, err) = fkin(&["xacro", &file]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines[0],
        format!(
            "{file}:4:40: error: name 'radius' is not defined (in expression '${{radius * 2}}')"
        )
    );
    assert!(lines[2].ends_with('^'), "{err}");
    assert_eq!(
        lines[3],
        format!("  in macro 'wheel' called from {file}:7:5")
    );
    assert_eq!(
        lines[4],
        format!("  in macro 'base' called from {file}:9:3")
    );
    // The same through check.
    let (code, _, err2) = fkin(&["check", &file]);
    assert_eq!(code, 2);
    assert_eq!(err2.lines().next(), Some(lines[0]));
}

#[test]
fn missing_package_says_how_to_fix() {
    let (code, _, err) = fkin(&["xacro", &data("demo_arm.urdf.xacro")]);
    assert_eq!(code, 2);
    assert!(
        err.contains("demo_arm.urdf.xacro:8:28: error: package 'demo_arm_description' not found"),
        "{err}"
    );
    assert!(err.contains("--package-path"), "{err}");
}

#[test]
fn a_missing_file_says_error_once() {
    let (code, out, err) = fkin(&["xacro", "missing.urdf"]);
    assert_eq!(code, 2, "{out}");
    assert!(
        err.starts_with("fkin: error: cannot read 'missing.urdf': "),
        "{err}"
    );
    assert_eq!(err.matches("error:").count(), 1, "{err}");
}

#[test]
fn bad_argument_words_are_rejected() {
    let (code, _, err) = fkin(&["xacro", &data("demo_arm.urdf.xacro"), "prefix=l_"]);
    assert_eq!(code, 2);
    assert!(err.contains("expected NAME:=VALUE"), "{err}");
}

#[test]
fn urdf_faults_in_an_expansion_point_at_the_xacro_source_and_macro() {
    let file = data("bad_origin.urdf.xacro");
    let (code, out, err) = fkin(&["check", &file]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines[0],
        format!("{file}:7:20: error: xyz=\"0 0 0.1m\": '0.1m' is not a finite number")
    );
    assert!(
        lines[1].contains("<origin xyz=\"0 0 ${offset}\"/>"),
        "{err}"
    );
    assert_eq!(
        lines[3],
        format!("  in macro 'joint' called from {file}:13:3")
    );
}

/// A xacro file of `text` in a fresh folder.
fn scratch(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("fkin-cli-xacro-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("robot.urdf.xacro");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn regression_a_duplicate_name_in_an_expansion_gives_both_places_in_the_xacro_source() {
    let file = scratch(
        "duplicate",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
         <!-- two\n     lines -->\n\
         <xacro:macro name=\"l\" params=\"n\">\n    <link name=\"${n}\"/>\n</xacro:macro>\n\
         <xacro:l n=\"a\"/>\n<link name=\"b\"/>\n<xacro:l n=\"a\"/>\n</robot>\n",
    );
    let (code, out, err) = fkin(&["check", &file]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines[0],
        format!(
            "{file}:5:5: error: duplicate link name 'a' (first defined at {file}:5:5); \
             rename one of them"
        )
    );
    assert_eq!(lines[3], format!("  in macro 'l' called from {file}:9:1"));
    assert_eq!(
        lines[4],
        format!("  (first definition in macro 'l' called from {file}:7:1)")
    );
}

#[test]
fn regression_a_model_error_in_an_expansion_points_at_the_xacro_source() {
    let file = scratch(
        "too-large",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
         <xacro:property name=\"far\" value=\"1e300\"/>\n\
         <link name=\"a\"/><link name=\"b\"/>\n\
         <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>\n\
         <origin rpy=\"0 0 0\" xyz=\"${far} 0 0\"/></joint>\n</robot>\n",
    );
    for args in [vec!["check", &file], vec!["pose", "--urdf", &file]] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.starts_with(&format!(
                "{file}:5:26: error: joint or frame 'j': its origin has a translation of 1e300 m"
            )),
            "{err}"
        );
        assert!(err.contains("xyz=\"${far} 0 0\""), "{err}");
    }
}

#[test]
fn redefining_a_builtin_says_to_rename_it() {
    // A macro parameter named `len` (xacro's Python built-in) warned only
    // "redefining global symbol: len", as ROS xacro does, with no fix.
    let dir = std::env::temp_dir().join(format!("fkin-xacro-builtin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("seg.urdf.xacro");
    std::fs::write(
        &p,
        r#"<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="arm">
  <xacro:macro name="seg" params="name len"><link name="${name}_${len}"/></xacro:macro>
  <xacro:seg name="a" len="1"/>
</robot>"#,
    )
    .unwrap();
    let (code, out, err) = fkin(&["xacro", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("a_1"), "{out}");
    assert!(
        err.contains("warning: redefining global symbol: len")
            && err.contains("rename the property or parameter"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn regression_graph_takes_the_package_path_its_error_asks_for() {
    let (code, _, err) = fkin(&["graph", &data("demo_arm.urdf.xacro")]);
    assert_eq!(code, 2);
    assert!(err.contains("--package-path"), "{err}");
    let (code, out, err) = fkin(&[
        "graph",
        &data("demo_arm.urdf.xacro"),
        "--package-path",
        &share(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("digraph"), "{out}");
    assert!(out.contains("\"base_link\""), "{out}");
}

#[test]
fn regression_a_mistyped_argument_is_warned_about() {
    // xacro ignores an argument the file never declares or reads: a typo
    // (prefx:=) then silently gives the default robot.
    let (code, out, err) = fkin(&[
        "xacro",
        &data("demo_arm.urdf.xacro"),
        "prefx:=l_",
        "--package-path",
        &share(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("<link name=\"base_link\"/>"), "{out}");
    assert!(
        err.contains("argument 'prefx' given but neither declared nor read by the file (its arguments: prefix)"),
        "{err}"
    );
    let (code, _, err) = fkin(&[
        "xacro",
        &data("demo_arm.urdf.xacro"),
        "prefix:=l_",
        "--package-path",
        &share(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("neither declared"), "{err}");
}

#[test]
fn an_output_onto_a_file_the_expansion_included_is_refused() {
    let main = scratch(
        "overwrite",
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:include filename="part.xacro"/><xacro:part/></robot>"#,
    );
    let dir = Path::new(&main).parent().unwrap().to_path_buf();
    let part = dir.join("part.xacro");
    let text = r#"<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:macro name="part"><link name="a"/></xacro:macro></robot>"#;
    std::fs::write(&part, text).unwrap();
    let (code, _, err) = fkin(&["xacro", &main, "-o", &part.display().to_string()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("which the expansion read"), "{err}");
    assert_eq!(
        std::fs::read_to_string(&part).unwrap(),
        text,
        "the include was replaced"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn endless_includes_and_deep_nesting_are_errors_not_unbounded_memory() {
    let main = scratch(
        "zero",
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:include filename="/dev/zero"/></robot>"#,
    );
    let (code, _, err) = fkin(&["xacro", &main]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("more than 64 MiB"), "{err}");
    let (code, _, err) = fkin(&["xacro", "/dev/zero"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("more than 64 MiB"), "{err}");
    let n = 20_000;
    let deep = format!(
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="a"/>{}{}</robot>"#,
        "<x>".repeat(n),
        "</x>".repeat(n)
    );
    let main = scratch("deep", &deep);
    for command in ["xacro", "check"] {
        let (code, _, err) = fkin(&[command, &main]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("nested more than 128 levels deep"), "{err}");
    }
}

#[test]
fn a_computed_element_or_attribute_name_that_is_not_an_xml_name_is_an_error() {
    for (body, says) in [
        (
            r#"<link name="a"><xacro:attribute name="x y" value="1"/></link>"#,
            "invalid attribute name 'x y'",
        ),
        (
            r#"<xacro:element xacro:name="b&lt;c"/>"#,
            "invalid element name 'b<c'",
        ),
        (
            r#"<xacro:element xacro:name="1bad"/>"#,
            "invalid element name '1bad'",
        ),
    ] {
        let file = scratch(
            "names",
            &format!(
                r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">{body}</robot>"#
            ),
        );
        let (code, out, err) = fkin(&["xacro", &file]);
        assert_eq!(code, 2, "{body}: {out}");
        assert!(err.contains(says), "{body}: {err}");
    }
    // Names that are XML names pass.
    let file = scratch(
        "good-names",
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:element xacro:name="link"><xacro:attribute name="name" value="a"/></xacro:element></robot>"#,
    );
    let (code, out, err) = fkin(&["xacro", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains(r#"<link name="a"/>"#), "{out}");
}

#[test]
fn a_non_finite_number_written_out_is_refused_unless_allowed() {
    let file = scratch(
        "nonfinite",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n  \
         <xacro:property name=\"big\" value=\"${float('inf')}\"/>\n  \
         <link name=\"a\"/>\n  <a v=\"${min(big, 3)}\"/>\n  \
         <b xyz=\"${big} 0 0\"/>\n</robot>\n",
    );
    let out = Path::new(&file).with_file_name("out.urdf");
    let o = out.display().to_string();
    let (code, stdout, err) = fkin(&["xacro", &file, "-o", &o]);
    assert_eq!(code, 2, "{err}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        err.contains(&format!(
            "{file}:5:11: error: '${{big}}' is inf: no URDF reader"
        )),
        "{err}"
    );
    assert!(err.contains("--allow-non-finite"), "{err}");
    // The line, with a caret under the expression.
    assert!(err.contains("<b xyz=\"${big} 0 0\"/>"), "{err}");
    assert!(!out.exists(), "an output was left behind");
    // Allowed: written as the ROS xacro writes it, with the warning.
    let (code, _, err) = fkin(&["xacro", &file, "-o", &o, "--allow-non-finite"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: '${big}' is inf"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("<b xyz=\"inf 0 0\"/>"), "{text}");
    // An inf inside an expression (clamped by min) is no fault.
    assert!(text.contains("<a v=\"3\"/>"), "{text}");
}
