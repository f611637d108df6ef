//! `fkin convert`: DH output is a valid `--dh` file with the same poses.

#![allow(clippy::unwrap_used)]

use crate::pose::fkin;

fn position(args: &[&str]) -> Vec<f64> {
    let (code, out, err) = fkin(args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m = &v["frames"][0]["matrix"];
    (0..3).map(|r| m[r][3].as_f64().unwrap()).collect()
}

#[test]
fn converted_toml_is_a_dh_file_with_the_same_end_pose() {
    let dir = std::env::temp_dir().join(format!("fkin-dh-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (robot, q) in [
        ("puma560", "0.1,-0.5,0.8,0.2,0.4,-0.3"),
        ("ur5", "0.3,-1.2,1.1,0.4,-0.6,0.9"),
        ("panda", "0.1,0.2,0.3,-1,0.5,1,0.7"),
        ("stanford", "0.1,0.2,0.5,-1,0.5,1"),
    ] {
        for to in ["dh", "mdh"] {
            let (code, toml, err) = fkin(&["convert", robot, "--to", to, "--format", "toml"]);
            assert_eq!(code, 0, "{err}");
            let path = dir.join(format!("{robot}-{to}.toml"));
            std::fs::write(&path, toml).unwrap();
            let p = path.to_str().unwrap();
            let a = position(&["pose", "--robot", robot, "--q", q, "--format", "json"]);
            let b = position(&["pose", "--dh", p, "--q", q, "--format", "json"]);
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-9, "{robot} {to}: {a:?} vs {b:?}");
            }
            // Reading the file back as INPUT works too.
            let (code, _, err) = fkin(&["convert", p, "--to", "poe"]);
            assert_eq!(code, 0, "{err}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_text_reports_the_check_and_json_the_residual() {
    let (code, out, err) = fkin(&[
        "convert", "--robot", "ur5", "--to", "dh", "--base", "link1", "--tip", "link4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("standard DH") && out.contains("check: FK(DH) vs FK(model)"),
        "{out}"
    );
    let (code, out, _) = fkin(&["convert", "panda", "--to", "mdh", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["convention"], "modified");
    assert_eq!(v["rows"].as_array().unwrap().len(), 7);
    assert!(v["residual"].as_f64().unwrap() < 1e-9);
    let (code, out, _) = fkin(&["convert", "panda", "--to", "poe", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["order"], "omega-v");
    assert_eq!(v["space"].as_array().unwrap().len(), 7);
}

#[test]
fn convert_of_a_folder_says_it_cannot_read_it_as_the_other_commands_do() {
    let dir = std::env::temp_dir().join(format!("fkin-convert-dir-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let d = dir.to_str().unwrap();
    let (code, _, err) = fkin(&["convert", d, "--to", "dh"]);
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains("unknown file type"), "{err}");
    // Word for word what `fkin xacro` says, the OS's reason included.
    let (xcode, _, xerr) = fkin(&["xacro", d]);
    assert_eq!(xcode, 2, "{xerr}");
    assert!(
        xerr.starts_with(&format!("fkin: error: cannot read '{d}': ")),
        "{xerr}"
    );
    assert_eq!(err, xerr);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_errors_exit_2() {
    for (args, want) in [
        (
            vec!["convert", "nope", "--to", "dh"],
            "neither a file nor a built-in",
        ),
        (vec!["convert", "x.urdf", "--to", "dh"], "URDF"),
        (
            vec!["convert", "ur5", "--to", "dh", "--tip", "zz"],
            "no frame 'zz'",
        ),
        (
            vec![
                "convert", "ur5", "--to", "dh", "--base", "link4", "--tip", "link2",
            ],
            "not an ancestor",
        ),
        (
            vec!["convert", "ur5", "--to", "urdf", "--format", "toml"],
            "--format toml does not apply",
        ),
        (
            vec!["convert", "ur5", "--to", "urdf", "--tip", "link3"],
            "--tip does not apply",
        ),
    ] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn nearly_parallel_axes_are_warned_about() {
    let dir = std::env::temp_dir().join(format!("fkin-convert-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tilted.toml");
    std::fs::write(
        &path,
        "name = \"tilted\"\nconvention = \"standard\"\nangles = \"radians\"\n\
         [[joint]]\nalpha = 0.0001\na = 0.4\nd = 0\n[[joint]]\nalpha = 0\na = 0.3\nd = 0\n",
    )
    .unwrap();
    let (code, out, err) = fkin(&["convert", path.to_str().unwrap(), "--to", "mdh"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("ill-conditioned"), "{err}");
    assert!(out.contains("check: FK(DH) vs FK(model)"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn link_names_with_newlines_cannot_inject_rows_into_the_toml() {
    let dir = crate::inputs::scratch("inject");
    let urdf = r#"<robot name="r&#10;[[joint]]&#10;alpha = 0">
  <link name="base&#10;[[joint]]&#10;alpha = 0&#10;a = 0&#10;d = 0"/>
  <link name="l1"/>
  <link name="tip&#10;x"/>
  <joint name="j1&#10;y" type="revolute">
    <parent link="base&#10;[[joint]]&#10;alpha = 0&#10;a = 0&#10;d = 0"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="tip&#10;x"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>"#;
    let path = dir.join("inject.urdf");
    std::fs::write(&path, urdf).unwrap();
    for to in ["dh", "poe"] {
        let (code, toml, err) = fkin(&[
            "convert",
            path.to_str().unwrap(),
            "--to",
            to,
            "--format",
            "toml",
        ]);
        assert_eq!(code, 0, "{err}");
        // Every line is a comment, a key, a table header or blank: nothing
        // from a name starts a line.
        for line in toml.lines() {
            assert!(
                line.is_empty()
                    || line.starts_with('#')
                    || line.starts_with('[')
                    || line.contains(" = "),
                "{line:?} in\n{toml}"
            );
        }
        assert_eq!(toml.matches("[[joint]]\n").count(), 2, "{toml}");
        let out = dir.join(format!("back-{to}.toml"));
        std::fs::write(&out, &toml).unwrap();
        let option = if to == "dh" { "--dh" } else { "--poe" };
        let (code, text, err) = fkin(&["dh", option, out.to_str().unwrap(), "--format", "json"]);
        if to == "dh" {
            assert_eq!(code, 0, "{err}");
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            assert_eq!(v["rows"].as_array().unwrap().len(), 2);
            assert_eq!(v["rows"][0]["name"], "j1\ny");
        }
        let (code, _, err) = fkin(&["pose", option, out.to_str().unwrap(), "--q", "0.3,0.2"]);
        assert_eq!(code, 0, "{err}");
    }
    // Text for people shows the names escaped, one record per line.
    let u = path.to_str().unwrap();
    for args in [
        vec!["pose", "--urdf", u, "--all"],
        vec!["jacobian", "--urdf", u],
        vec!["convert", u, "--to", "poe"],
        vec!["convert", u, "--to", "dh"],
    ] {
        let (code, out, err) = fkin(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(
            !out.lines()
                .any(|l| l.starts_with("[[joint]]") || l.starts_with("alpha = 0")),
            "{args:?}:\n{out}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn poe_files_are_read_by_content_and_round_trip_through_toml() {
    // mr-3r.toml is a POE file: `convert INPUT` reads it as one.
    let (code, out, err) = fkin(&["convert", "../../examples/mr-3r.toml", "--to", "poe"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("product of exponentials"), "{out}");
    let (code, _, err) = fkin(&["convert", "../../examples/mr-3r.toml", "--to", "dh"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("helical") && !err.contains("unknown field"),
        "{err}"
    );
    // --to poe --format toml writes the file --poe reads: same poses.
    let dir = crate::inputs::scratch("poe-toml");
    for (src, q) in [
        (
            vec!["--poe", "../../examples/mr-3r.toml"],
            "1.5707963267948966,3,3.141592653589793",
        ),
        (vec!["--robot", "ur5"], "0.3,-1.2,1.1,0.4,-0.6,0.9"),
        (vec!["--robot", "stanford"], "0.1,0.2,0.5,-1,0.5,1"),
    ] {
        let mut args = vec!["convert", "--to", "poe", "--format", "toml"];
        args.extend(src.iter());
        let (code, toml, err) = fkin(&args);
        assert_eq!(code, 0, "{err}");
        let path = dir.join("chain.toml");
        std::fs::write(&path, &toml).unwrap();
        let mut a = vec!["pose", "--q", q, "--format", "json"];
        a.extend(src.iter());
        let x = position(&a);
        let y = position(&[
            "pose",
            "--poe",
            path.to_str().unwrap(),
            "--q",
            q,
            "--format",
            "json",
        ]);
        for k in 0..3 {
            assert!((x[k] - y[k]).abs() < 1e-12, "{src:?}: {x:?} vs {y:?}");
        }
        // No float noise in the file: no 6e-17 for zero, no -0.0.
        assert!(!toml.contains("e-1") && !toml.contains("-0.0,"), "{toml}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn converted_numbers_have_no_float_noise() {
    let (code, toml, err) = fkin(&["convert", "ur5", "--to", "mdh", "--format", "toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(toml.contains("a = -0.39225\n"), "{toml}");
    let body: String = toml.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(!body.contains("99999") && !body.contains("e-"), "{toml}");
    let (_, text, _) = fkin(&["convert", "ur5", "--to", "dh"]);
    assert!(!text.contains("-0.0°") && !text.contains("99999"), "{text}");
}

#[test]
fn a_table_in_degrees_converts_to_a_table_in_degrees() {
    let dir = std::env::temp_dir().join(format!("fkin-dh-degrees-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    let q = "0.1,-0.5,0.7,0.2,0.4,-0.3";
    let want = position(&["pose", "--dh", src, "--q", q, "--format", "json"]);
    for to in ["dh", "mdh"] {
        let (code, toml, err) = fkin(&["convert", "--dh", src, "--to", to, "--format", "toml"]);
        assert_eq!(code, 0, "{err}");
        assert!(toml.contains("angles = \"degrees\""), "{toml}");
        // Right angles come out as the round numbers people write.
        assert!(
            toml.contains("alpha = -90.0") || toml.contains("alpha = 90.0"),
            "{toml}"
        );
        assert!(toml.contains("lower = -160.0"), "{toml}");
        let path = dir.join(format!("puma-{to}.toml"));
        std::fs::write(&path, &toml).unwrap();
        let got = position(&[
            "pose",
            "--dh",
            path.to_str().unwrap(),
            "--q",
            q,
            "--format",
            "json",
        ]);
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() < 1e-12,
                "{to}: {got:?} vs {want:?}"
            );
        }
    }
    // A built-in (radians) stays in radians.
    let (code, toml, err) = fkin(&["convert", "puma560", "--to", "dh", "--format", "toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(toml.contains("angles = \"radians\""), "{toml}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn regression_joints_declared_tip_first_convert_in_chain_order_with_a_note() {
    let dir = std::env::temp_dir().join(format!("fkin-tip-first-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("rev.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="rev">
  <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0.1" rpy="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0.1 0" rpy="0 0.3 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/>
    <origin xyz="0 0 0.5"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"#,
    )
    .unwrap();
    let u = urdf.to_str().unwrap();
    let expected = position(&[
        "pose",
        "--urdf",
        u,
        "--q",
        "0.3,0.5,0.7",
        "--frame",
        "l3",
        "--format",
        "json",
    ]);
    for (to, flag) in [("poe", "--poe"), ("mdh", "--dh"), ("dh", "--dh")] {
        let (code, toml, err) =
            fkin(&["convert", u, "--to", to, "--tip", "l3", "--format", "toml"]);
        assert_eq!(code, 0, "{err}");
        assert!(
            err.contains(
                "chain order, root first (j1, j2, j3), not in the input's q order (j3, j2, j1)"
            ),
            "{to}: {err}"
        );
        let path = dir.join(format!("rev-{to}.toml"));
        std::fs::write(&path, toml).unwrap();
        // The same joint values, in the chain's order.
        let got = position(&[
            "pose",
            flag,
            path.to_str().unwrap(),
            "--q",
            "0.7,0.5,0.3",
            "--format",
            "json",
        ]);
        for k in 0..3 {
            assert!(
                (got[k] - expected[k]).abs() < 1e-9,
                "{to}: {got:?} vs {expected:?}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dh_of_a_urdf_names_the_convert_command_for_that_file() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/all_joint_types.urdf"
    );
    let (code, _, err) = fkin(&["dh", "--urdf", file]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("is not described by a DH table")
            && err.contains(&format!("`fkin convert {file} --to dh`")),
        "{err}"
    );
}

#[test]
fn the_output_files_extension_chooses_the_format_and_a_contradiction_warns() {
    let dir = std::env::temp_dir().join(format!("fkin-convert-ext-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = dir.join("ur5.toml");
    let toml = toml.to_str().unwrap();
    // No --format: `.toml` is the file --dh reads, not the text table.
    let (code, _, err) = fkin(&["convert", "--robot", "ur5", "--to", "dh", "-o", toml]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
    let q = "0.1,-0.7,1.2,0.3,-0.4,0.5";
    let (code, from_file, err) = fkin(&["pose", "--dh", toml, "--q", q, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let (_, built_in, _) = fkin(&["pose", "--robot", "ur5", "--q", q, "--format", "json"]);
    let position = |s: &str| -> Vec<f64> {
        let v: serde_json::Value = serde_json::from_str(s).unwrap();
        v["frames"][0]["position"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (a, b) = (position(&from_file), position(&built_in));
    assert!(
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12),
        "{a:?} {b:?}"
    );
    let json = dir.join("ur5.json");
    let (code, _, err) = fkin(&[
        "convert",
        "--robot",
        "ur5",
        "--to",
        "poe",
        "-o",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&json)
        .unwrap()
        .trim_start()
        .starts_with('{'));
    // An explicit --format the name contradicts is written, with a warning.
    let urdf = dir.join("ur5.urdf");
    let (code, _, err) = fkin(&[
        "convert",
        "--robot",
        "ur5",
        "--to",
        "dh",
        "--format",
        "toml",
        "-o",
        urdf.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("gets TOML, which its extension does not say"),
        "{err}"
    );
    // A conversion that fails writes nothing: no word on the name it would
    // have had (the warning came before the error).
    let (code, _, err) = fkin(&[
        "convert",
        "--robot",
        "ur5",
        "--to",
        "dh",
        "--base",
        "nope",
        "--format",
        "toml",
        "-o",
        urdf.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains("extension"), "{err}");
    // A slide joint without a range gets URDF's required <limit> as ±1e9 m,
    // said (it was silent).
    let mjcf = dir.join("slide.xml");
    std::fs::write(
        &mjcf,
        "<mujoco><worldbody><body name=\"cart\"><joint name=\"rail\" type=\"slide\" \
         axis=\"1 0 0\"/><geom size=\"0.1\"/></body></worldbody></mujoco>",
    )
    .unwrap();
    let (code, out, err) = fkin(&["convert", mjcf.to_str().unwrap(), "--to", "urdf"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("upper=\"1000000000\""), "{out}");
    assert!(
        err.contains("prismatic joint 'rail' has no limits: written with ±1e9 m"),
        "{err}"
    );
    let (code, _, err) = fkin(&["convert", "--robot", "ur5", "--to", "urdf"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("prismatic"), "{err}");
    // A site named like its body, and a body with two joints: the links
    // that are no frame of the same name are listed (they were not).
    std::fs::write(
        &mjcf,
        "<mujoco><worldbody><body name=\"cart\"><joint name=\"rail\" type=\"slide\" \
         axis=\"1 0 0\" range=\"-1 1\"/><joint name=\"turn\" axis=\"0 0 1\"/>\
         <site name=\"cart\"/><geom size=\"0.1\"/></body></worldbody></mujoco>",
    )
    .unwrap();
    let (code, out, err) = fkin(&["convert", mjcf.to_str().unwrap(), "--to", "urdf"]);
    assert_eq!(code, 0, "{err}");
    let links: Vec<&str> = out
        .lines()
        .filter_map(|l| l.trim().strip_prefix("<link name=\""))
        .filter_map(|l| l.split('"').next())
        .collect();
    // (`cart/rail` is the model's own frame between the two joints.)
    let fresh: Vec<&&str> = links
        .iter()
        .filter(|l| l.ends_with("_frame") || l.contains("_motion"))
        .collect();
    assert!(!fresh.is_empty(), "{out}");
    for l in fresh {
        assert!(err.contains(l), "link {l} not listed:\n{err}\n{out}");
    }
    assert!(err.contains("a site named like a body"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_named_like_a_built_in_robot_is_pointed_out() {
    let dir = std::env::temp_dir().join(format!("fkin-convert-name-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("panda"),
        "<robot name=\"p\"><link name=\"a\"/></robot>",
    )
    .unwrap();
    let run = |input: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_fkin"))
            .args(["convert", input, "--to", "urdf"])
            .current_dir(&dir)
            .output()
            .unwrap();
        (
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (out, err) = run("panda");
    assert!(err.contains("give it as ./panda"), "{err}");
    assert!(
        out.contains("<robot name=\"panda\""),
        "the built-in robot: {out}"
    );
    let (out, err) = run("./panda");
    assert!(!err.contains("built-in"), "{err}");
    assert!(out.contains("<robot name=\"p\""), "the file: {out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn floating_base_takes_the_positional_input_and_refuses_what_cannot_float() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/two_link_arm.urdf"
    );
    let dir = crate::inputs::scratch("convert-float");
    let out = dir.join("floating.urdf");
    let out = out.to_str().unwrap();
    // Positional, as every other option takes it (clap asked for --urdf).
    let (code, _, err) = fkin(&[
        "convert",
        urdf,
        "--floating-base",
        "--to",
        "urdf",
        "-o",
        out,
    ]);
    assert_eq!(code, 0, "{err}");
    let written = std::fs::read_to_string(out).unwrap();
    assert!(
        written.contains("root_joint") && written.contains("floating"),
        "{written}"
    );
    // A DH table or a built-in robot does not float: said, nothing written.
    let table = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    let other = dir.join("table.urdf");
    for input in [table, "puma560"] {
        let (code, _, err) = fkin(&[
            "convert",
            input,
            "--floating-base",
            "--to",
            "urdf",
            "-o",
            other.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{input}: {err}");
        assert!(
            err.contains("--floating-base puts a URDF or SDFormat robot on a floating base"),
            "{err}"
        );
        assert!(!other.exists());
    }
}

#[test]
fn a_table_frame_named_like_the_sources_but_elsewhere_is_warned_about() {
    // Panda's modified table puts frame 7 at the flange (d7 = 0.107 m), the
    // built-in's link7 is 0.107 m before it: same convention, same name.
    let (code, _, err) = fkin(&["convert", "--robot", "panda", "--to", "mdh"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("the table's frame 'link7' is not the source's of the same name (up to 0.107")
            && err.contains("ask the table for it knowing that"),
        "{err}"
    );
    // The Puma 560's modified table is its own: nothing to warn of.
    let (code, _, err) = fkin(&["convert", "--robot", "puma560", "--to", "mdh"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("not the source's"), "{err}");
}

#[test]
fn a_joint_no_dh_row_can_hold_names_the_base_to_start_after_it() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/all_joint_types.urdf"
    );
    let (code, _, err) = fkin(&["convert", urdf, "--to", "dh"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("joint 'float' is floating") && err.contains("--base base "),
        "{err}"
    );
    // And the hint is the way on: past the planar joint, the arm's table.
    let (code, _, err) = fkin(&["convert", urdf, "--to", "dh", "--base", "base"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("joint 'slider' is planar") && err.contains("--base table "),
        "{err}"
    );
    let (code, out, err) = fkin(&["convert", urdf, "--to", "dh", "--base", "table"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("chain table → hand"), "{out}");
}

#[test]
fn a_urdf_written_from_sdformat_or_a_table_hangs_each_joint_from_its_parent_link() {
    // SDFormat's joint1 names base_link as its <parent>; the URDF hung it
    // from world (the top of the fixed group), and a standard-DH table's
    // q2 from q1_motion, its link1 a dead end. The poses were right.
    let sdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/sdf/two_link_arm_1_9.sdf"
    );
    let parent_of = |xml: &str, joint: &str| -> String {
        let doc = roxmltree::Document::parse(xml).unwrap();
        let j = doc
            .descendants()
            .find(|n| n.has_tag_name("joint") && n.attribute("name") == Some(joint))
            .unwrap_or_else(|| panic!("no joint {joint}"));
        j.children()
            .find(|c| c.has_tag_name("parent"))
            .and_then(|c| c.attribute("link"))
            .unwrap()
            .to_string()
    };
    for (input, joints) in [
        (sdf, &[("joint1", "base_link")][..]),
        (
            "puma560-sdh",
            &[("q1", "link0"), ("q2", "link1"), ("q6", "link5")][..],
        ),
    ] {
        let (code, xml, err) = fkin(&["convert", input, "--to", "urdf"]);
        assert_eq!(code, 0, "{err}");
        for (joint, parent) in joints {
            assert_eq!(parent_of(&xml, joint), *parent, "{input}: {xml}");
        }
        // Every link where the source has it.
        let q = "0.3,-0.7,0.5,0.2,-0.4,0.9";
        let n = if input == sdf { 2 } else { 6 };
        let q: Vec<&str> = q.split(',').take(n).collect();
        let q = q.join(",");
        let source = if input == sdf {
            vec!["pose", "--sdf", input]
        } else {
            vec!["pose", "--robot", input]
        };
        let dir = crate::inputs::scratch(&format!("tree-{n}"));
        let file = dir.join("out.urdf");
        std::fs::write(&file, &xml).unwrap();
        let (_, want, _) = fkin(&[&source[..], &["--all", "--q", &q, "--format", "json"]].concat());
        let (_, got, e) = fkin(&[
            "pose",
            "--urdf",
            file.to_str().unwrap(),
            "--all",
            "--q",
            &q,
            "--format",
            "json",
        ]);
        let poses = |text: &str| -> std::collections::BTreeMap<String, Vec<f64>> {
            let v: serde_json::Value = serde_json::from_str(text).unwrap();
            v["frames"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| {
                    let m = f["matrix"].as_array().unwrap();
                    let flat = m
                        .iter()
                        .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
                        .collect();
                    (f["name"].as_str().unwrap().to_string(), flat)
                })
                .collect()
        };
        let (want, got) = (poses(&want), poses(&got));
        for (name, w) in &want {
            let g = got
                .get(name)
                .unwrap_or_else(|| panic!("{input}: no {name} in {got:?} ({e})"));
            let d = w
                .iter()
                .zip(g)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(d < 1e-12, "{input}: {name} {d}");
        }
    }
}

#[test]
fn a_product_of_exponentials_of_no_moving_joint_is_refused_not_written() {
    // It wrote a file that `--poe` then refused ("no [[joint]] screws").
    let dir = crate::inputs::scratch("fixed");
    let urdf = dir.join("fixed.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="fixed"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 1"/></joint></robot>"#,
    )
    .unwrap();
    let out = dir.join("fixed.toml");
    let (code, _, err) = fkin(&[
        "convert",
        urdf.to_str().unwrap(),
        "--to",
        "poe",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no moving joint between 'a' and 'b'"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_dh_table_of_part_of_a_robot_names_the_variables_it_has_no_row_for() {
    // `--to poe` noted them; the DH targets dropped a finger silently.
    let dir = crate::inputs::scratch("off");
    let urdf = dir.join("arm.urdf");
    let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="arm"><link name="base"/><link name="l1"/><link name="l2"/><link name="finger"/>
            <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>{limit}</joint>
            <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>{limit}</joint>
            <joint name="f" type="prismatic"><parent link="l1"/><child link="finger"/><origin xyz="0 0.1 0"/><axis xyz="1 0 0"/>{limit}</joint></robot>"#
        ),
    )
    .unwrap();
    for to in ["dh", "mdh"] {
        let (code, _, err) = fkin(&["convert", urdf.to_str().unwrap(), "--to", to, "--tip", "l2"]);
        assert_eq!(code, 0, "{err}");
        assert!(
            err.contains("off the chain from 'base' to 'l2', so without a row: f; the table's variables are j1, j2"),
            "{to}: {err}"
        );
    }
}

#[test]
fn a_last_joint_no_dh_row_can_hold_suggests_no_table_after_it() {
    // mr-3r's helical q3 is its last joint: "--base link3" then named an
    // empty chain.
    let poe = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/mr-3r.toml");
    let (code, _, err) = fkin(&["convert", poe, "--to", "dh"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("helical"), "{err}");
    assert!(!err.contains("--base"), "{err}");
}
