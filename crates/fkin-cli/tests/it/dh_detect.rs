//! `fkin dh detect` and `fkin dh` still printing tables.

#![allow(clippy::unwrap_used)]

use crate::pose::fkin;

#[test]
fn dh_without_subcommand_still_prints_the_table() {
    let (code, out, err) = fkin(&["dh", "--robot", "ur5"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("ur5: 6 joints (RRRRRR), standard DH"),
        "{out}"
    );
}

#[test]
fn detect_finds_the_convention_of_a_mislabelled_table() {
    let dir = std::env::temp_dir().join(format!("fkin-detect-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The panda's modified table, exported, then labelled standard.
    let (_, toml, _) = fkin(&["convert", "panda", "--to", "mdh", "--format", "toml"]);
    let wrong = toml.replace("convention = \"modified\"", "convention = \"standard\"");
    assert_ne!(wrong, toml);
    let path = dir.join("panda-wrong.toml");
    std::fs::write(&path, wrong).unwrap();
    let p = path.to_str().unwrap();
    let (code, out, err) = fkin(&["dh", "detect", "--dh", p, "--reference-robot", "panda"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("verdict: modified DH (the table is labelled standard)"),
        "{out}"
    );
    let (code, out, _) = fkin(&[
        "dh",
        "detect",
        "--dh",
        p,
        "--reference-robot",
        "panda",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["convention"], "modified");
    assert_eq!(v["explained"], true);
    assert_eq!(v["corrected"]["convention"], "modified");
    // A datasheet pose (3 decimals) with a matching tolerance.
    let (code, out, err) = fkin(&[
        "dh",
        "detect",
        "--dh",
        p,
        "--pose",
        "0.307,0,0.590,180,0,-45",
        "--deg",
        "--q",
        "0,-45,0,-135,0,90,45",
        "--tolerance",
        "1e-3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("verdict: modified DH"), "{out}");
    assert!(out.contains("rotation error"), "{out}");
    // A position alone compares no rotation, and says none.
    let position_only = [
        "dh",
        "detect",
        "--dh",
        p,
        "--pose",
        "0.307,0,0.590",
        "--deg",
        "--q",
        "0,-45,0,-135,0,90,45",
        "--tolerance",
        "1e-3",
    ];
    let (code, out, err) = fkin(&position_only);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("position error") && !out.contains("rotation error"),
        "{out}"
    );
    let (_, out, _) = fkin(&[&position_only[..], &["--format", "json"]].concat());
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["oriented"], false, "{out}");
    // Nothing compared: no number.
    assert!(v["rotation_error"].is_null(), "{out}");
    assert!(v["as_labelled"]["rotation_error"].is_null(), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_pose_beyond_a_physical_size_is_refused_not_an_infinite_error() {
    let puma = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    for (pose, what) in [
        ("1e200,0,0", "position 1e200 m is beyond 1e6 m"),
        ("0,0,0,1e308,0,0", "angle 1e308 is beyond 1e6 rad"),
        ("1,0,0,0,0,1,0,0,0,0,1,-1e300,0,0,0,1", "position -1e300 m"),
    ] {
        let (code, out, err) = fkin(&["dh", "detect", "--dh", puma, "--pose", pose]);
        assert_eq!(code, 2, "{pose}: {out}{err}");
        assert!(err.contains(what), "{pose}: {err}");
        assert!(!out.contains("inf"), "{out}");
    }
}

#[test]
fn detect_reports_what_remains_for_the_toolbox_puma() {
    let (code, out, err) = fkin(&[
        "dh",
        "detect",
        "--robot",
        "puma560",
        "--reference-robot",
        "puma560-sdh",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("no reading explains") && out.contains("remain"),
        "{out}"
    );
}

#[test]
fn detect_errors_exit_2() {
    for (args, want) in [
        (vec!["dh", "detect", "--robot", "ur5"], "give a reference"),
        (
            vec!["dh", "detect", "--robot", "ur5", "--pose", "1,2"],
            "--pose has 2 numbers",
        ),
        (
            vec![
                "dh",
                "detect",
                "--robot",
                "ur5",
                "--reference-robot",
                "panda",
            ],
            "has 7 joints",
        ),
        (
            vec![
                "dh", "detect", "--robot", "ur5", "--pose", "1,2,3", "--q", "1,2",
            ],
            "has 2 values",
        ),
    ] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

/// A URDF of the same robot as the reference: the panda exported to URDF,
/// against its modified table labelled standard.
#[test]
fn detect_against_a_urdf_reference() {
    let dir = std::env::temp_dir().join(format!("fkin-detect-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("panda.urdf");
    let u = urdf.to_str().unwrap();
    let (code, _, err) = fkin(&["convert", "panda", "--to", "urdf", "-o", u]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = fkin(&[
        "dh",
        "detect",
        "--robot",
        "panda",
        "--reference-urdf",
        u,
        "--tip",
        "tool",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("verdict: the table is modified DH, as labelled"),
        "{out}"
    );
    let (_, toml, _) = fkin(&["convert", "panda", "--to", "mdh", "--format", "toml"]);
    let wrong = dir.join("wrong.toml");
    std::fs::write(
        &wrong,
        toml.replace("convention = \"modified\"", "convention = \"standard\""),
    )
    .unwrap();
    let w = wrong.to_str().unwrap();
    let (code, out, err) = fkin(&[
        "dh",
        "detect",
        "--dh",
        w,
        "--reference-urdf",
        u,
        "--tip",
        "tool",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("verdict: modified DH (the table is labelled standard)"),
        "{out}"
    );
    let (code, _, err) = fkin(&[
        "dh",
        "detect",
        "--robot",
        "panda",
        "--reference-urdf",
        u,
        "--tip",
        "nowhere",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--tip 'nowhere'"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A long table, judged against itself: each reading's search for
/// reversed joints went over the whole table once per candidate (37 s at
/// 1 000 rows in a release build); it is near-linear now. The watchdog is
/// thirty times what the debug build takes here.
#[test]
fn detect_on_a_thousand_row_table_is_near_linear() {
    let dir = crate::inputs::scratch("detect-long");
    let mut text =
        String::from("name = \"long\"\nconvention = \"standard\"\nangles = \"radians\"\n");
    for i in 0..1000 {
        let x = (i as f64 * 0.7).sin();
        text.push_str(&format!(
            "[[joint]]\nalpha = {}\na = {}\nd = {}\n",
            1.4 * x,
            0.005 * (1.0 + x),
            0.004 * (1.0 - x)
        ));
    }
    let path = dir.join("long.toml");
    std::fs::write(&path, text).unwrap();
    let p = path.to_str().unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args(["dh", "detect", "--dh", p, "--reference-dh", p])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > std::time::Duration::from_secs(120) {
            child.kill().ok();
            panic!("dh detect on 1 000 rows ran past 120 s: the search is not near-linear");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    assert!(status.success());
    let mut out = String::new();
    std::io::Read::read_to_string(&mut child.stdout.take().unwrap(), &mut out).unwrap();
    assert!(out.contains("as labelled"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn detect_degrees_reading_converts_the_limits_too() {
    let dir = crate::inputs::scratch("detect-deg");
    // The panda's modified table in degrees, labelled radians.
    let (_, toml, _) = fkin(&["convert", "panda", "--to", "mdh", "--format", "toml"]);
    let mut deg = String::new();
    for line in toml.lines() {
        let converted = ["alpha = ", "theta = ", "lower = ", "upper = "]
            .iter()
            .find_map(|k| line.strip_prefix(k).map(|v| (k, v)))
            .map(|(k, v)| format!("{k}{:?}", v.parse::<f64>().unwrap().to_degrees()));
        deg.push_str(&converted.unwrap_or_else(|| line.to_string()));
        deg.push('\n');
    }
    let path = dir.join("panda-deg.toml");
    std::fs::write(&path, deg).unwrap();
    let (code, out, err) = fkin(&[
        "dh",
        "detect",
        "--dh",
        path.to_str().unwrap(),
        "--reference-robot",
        "panda",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["degrees"], true, "{out}");
    assert_eq!(v["corrected"]["angles"], "radians");
    // Panda q1 limits ±2.8973 rad, not ±166°.
    let lower = v["corrected"]["rows"][0]["lower"].as_f64().unwrap();
    assert!((lower + 2.8973).abs() < 1e-9, "{lower}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dh_prints_json_for_scripts() {
    let (code, out, err) = fkin(&["dh", "--robot", "planar2", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["convention"], "standard");
    assert_eq!(v["angles"], "radians");
    assert_eq!(v["rows"][1]["a"], 0.5);
}

#[test]
fn detect_text_prints_errors_for_people() {
    let (code, out, err) = fkin(&[
        "dh",
        "detect",
        "--robot",
        "panda",
        "--reference-robot",
        "panda",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("e0 ") && !out.contains("e0\n"), "{out}");
}

#[test]
fn dh_to_a_json_file_writes_json_and_a_text_one_is_warned_about() {
    let dir = std::env::temp_dir().join(format!("fkin-dh-json-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("puma.json");
    let f = file.to_str().unwrap();
    let (code, _, err) = fkin(&["dh", "--robot", "puma560", "-o", f]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(v["robot"], "puma560");
    let (code, _, err) = fkin(&["dh", "--robot", "puma560", "-o", f, "--format", "text"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("writing text into a .json file"), "{err}");
    // dh detect picks JSON from the name too.
    let report = dir.join("detect.json");
    let puma = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    let (code, _, err) = fkin(&[
        "dh",
        "detect",
        "--dh",
        puma,
        "--reference-robot",
        "puma560",
        "-o",
        report.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert!(v["verdict"].is_string(), "{v}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bench_checks_its_frame_before_timing_anything() {
    let (code, out, err) = fkin(&[
        "bench", "--robot", "ur5", "--batch", "10", "--frame", "nosuch",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no frame 'nosuch'"), "{err}");
    assert!(out.is_empty(), "{out}");
}

#[test]
fn dh_to_a_toml_file_writes_the_table_dh_reads_with_its_tool_and_base() {
    let dir = std::env::temp_dir().join(format!("fkin-dh-toml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let q = "0.1,0.2,0.3,-1,0.5,1,0.7";
    for robot in ["panda", "ur5"] {
        let file = dir.join(format!("{robot}.toml"));
        let f = file.to_str().unwrap();
        let (code, _, err) = fkin(&["dh", "--robot", robot, "-o", f]);
        assert_eq!(code, 0, "{err}");
        let n = if robot == "panda" { 7 } else { 6 };
        let q: Vec<&str> = q.split(',').take(n).collect();
        let q = q.join(",");
        // Every frame, the tool's included, as the built-in's.
        let all = |src: &[&str]| {
            let mut args = vec!["pose", "--q", &q, "--all", "--format", "json"];
            args.extend_from_slice(src);
            let (code, out, err) = fkin(&args);
            assert_eq!(code, 0, "{err}");
            let v: serde_json::Value = serde_json::from_str(&out).unwrap();
            v["frames"]
                .as_array()
                .unwrap()
                .iter()
                .map(|fr| {
                    (
                        fr["name"].as_str().unwrap().to_string(),
                        fr["matrix"].clone(),
                    )
                })
                .collect::<Vec<_>>()
        };
        let (ours, theirs) = (all(&["--dh", f]), all(&["--robot", robot]));
        assert_eq!(ours.len(), theirs.len(), "{robot}");
        for ((na, a), (nb, b)) in ours.iter().zip(&theirs) {
            assert_eq!(na, nb);
            for r in 0..4 {
                for c in 0..4 {
                    let (x, y) = (a[r][c].as_f64().unwrap(), b[r][c].as_f64().unwrap());
                    assert!((x - y).abs() < 1e-12, "{robot} {na}: {x} vs {y}");
                }
            }
        }
    }
    // Text asked for into a .toml file is warned about; detect refuses TOML.
    let f = dir.join("t.toml");
    let f = f.to_str().unwrap();
    let (code, _, err) = fkin(&["dh", "--robot", "ur5", "-o", f, "--format", "text"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("writing text into a .toml file"), "{err}");
    let (code, _, err) = fkin(&[
        "dh",
        "detect",
        "--robot",
        "ur5",
        "--pose",
        "0,0,1",
        "--q",
        "0,0,0,0,0,0",
        "-o",
        f,
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("writes a verdict, as text or JSON"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
