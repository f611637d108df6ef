//! `fkin pose`, `fkin dh`, `fkin robots`: outputs and exit codes.

use std::process::Command;

/// Runs the built `fkin` binary.
pub fn fkin(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args(args)
        .output()
        .expect("run fkin");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn pose_json_has_the_documented_schema() {
    let (code, out, err) = fkin(&[
        "pose",
        "--q",
        "0.1,-0.5,0.8,0.2,0.4,-0.3",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["robot"], "puma560");
    assert_eq!(v["q"].as_array().unwrap().len(), 6);
    let frames = v["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 1);
    let m = frames[0]["matrix"].as_array().unwrap();
    assert_eq!(m.len(), 4);
    let x = m[0][3].as_f64().unwrap();
    assert!((x - 0.254108).abs() < 1e-6, "{x}");
}

fn json_pose(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = fkin(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("valid JSON")
}

fn end_position(v: &serde_json::Value) -> [f64; 3] {
    let frames = v["frames"].as_array().expect("frames");
    let m = &frames[frames.len() - 1]["matrix"];
    [0, 1, 2].map(|i| m[i][3].as_f64().expect("number"))
}

/// The README's main command.
#[test]
fn default_robot_is_craigs_puma() {
    let (code, out, err) = fkin(&["pose", "--q", "0.1,-0.5,0.8,0.2,0.4,-0.3"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("robot puma560"), "{out}");
    assert!(out.contains("0.254108 0.175344 -0.212739"), "{out}");
    assert!(out.contains("quaternion"), "{out}");
    assert!(out.contains("rpy"), "{out}");
}

#[test]
fn all_gives_the_seven_dh_frames() {
    let v = json_pose(&["pose", "--all", "--format", "json"]);
    let names: Vec<&str> = v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["link0", "link1", "link2", "link3", "link4", "link5", "link6"]
    );
    let p = end_position(&v);
    for (a, b) in p.iter().zip([0.4521, 0.1491, -0.4331]) {
        assert!((a - b).abs() < 1e-12, "{p:?}");
    }
}

#[test]
fn degrees_and_radians_agree() {
    let rad = json_pose(&[
        "pose",
        "--q",
        "0.1,-0.5,0.8,0.2,0.4,-0.3",
        "--format",
        "json",
    ]);
    let deg: Vec<String> = [0.1f64, -0.5, 0.8, 0.2, 0.4, -0.3]
        .iter()
        .map(|v| v.to_degrees().to_string())
        .collect();
    let deg = json_pose(&["pose", "--q", &deg.join(","), "--deg", "--format", "json"]);
    let (a, b) = (end_position(&rad), end_position(&deg));
    for k in 0..3 {
        assert!((a[k] - b[k]).abs() < 1e-12);
    }
}

#[test]
fn frame_selection_and_dh_file_match_the_builtin() {
    let dh = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    let q = "0.3,0.2,-0.1,0.5,-0.4,0.9";
    let a = json_pose(&["pose", "--q", q, "--format", "json", "--frame", "link3"]);
    let b = json_pose(&[
        "pose", "--dh", dh, "--q", q, "--format", "json", "--frame", "link3",
    ]);
    assert_eq!(a["frames"], b["frames"]);
    assert_eq!(a["frames"][0]["name"], "link3");
}

#[test]
fn prismatic_tool_robot_from_a_file() {
    let dh = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/stanford.toml");
    let v = json_pose(&[
        "pose",
        "--dh",
        dh,
        "--q",
        "0,0,0.5,0,0,0",
        "--format",
        "json",
    ]);
    assert_eq!(v["frames"][0]["name"], "tool");
    let (code, out, _) = fkin(&["dh", "--dh", dh]);
    assert_eq!(code, 0);
    assert!(out.contains("RRPRRR") && out.contains("tool"), "{out}");
}

#[test]
fn bad_input_exits_2_with_one_clear_message() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["pose", "--q", "1,2,3"],
            "--q has 3 values but robot 'puma560' has 6",
        ),
        (
            &["pose", "--q", "1,2,x,4,5,6"],
            "value 3 ('x') is not a number",
        ),
        (&["pose", "--q", "1,2,inf,4,5,6"], "is not finite"),
        (&["pose", "--robot", "r2d2"], "unknown robot 'r2d2'"),
        (
            &["pose", "--frame", "hand"],
            "has no frame 'hand'; frames are: link0",
        ),
        (
            &[
                "pose",
                "--robot",
                "puma560-sdh",
                "--q",
                "3,0,0,0,0,0",
                "--strict",
            ],
            "outside its limits",
        ),
        (
            &["pose", "--dh", "/nonexistent.toml"],
            "cannot read DH table",
        ),
        (&["dh", "--robot", "nope"], "unknown robot 'nope'"),
    ];
    for (args, needle) in cases {
        let (code, out, err) = fkin(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(
            err.lines().filter(|l| l.starts_with("fkin: error")).count(),
            1,
            "{err}"
        );
    }
}

#[test]
fn values_outside_limits_warn_but_succeed() {
    let (code, out, err) = fkin(&["pose", "--robot", "puma560-sdh", "--q", "3,0,0,0,0,0"]);
    assert_eq!(code, 0);
    assert!(
        err.contains("warning: joint 'q1' = 3 is outside its limits"),
        "{err}"
    );
    assert!(out.contains("frame link6"));
    // Craig's table and the README's configuration (no limits) give no warning.
    let (code, _, err) = fkin(&["pose", "--q", "0.1,-0.5,0.8,0.2,0.4,-0.3"]);
    assert_eq!(code, 0);
    assert!(err.is_empty(), "{err}");
}

#[test]
fn dh_file_errors_point_at_the_line() {
    let dir = std::env::temp_dir().join(format!("fkin-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        "name = \"x\"\nconvention = \"modified\"\nangles = \"degrees\"\n\n[[joint]]\nalpha = 0\na = 0.1\nd = oops\n",
    )
    .unwrap();
    let (code, _, err) = fkin(&["pose", "--dh", path.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.toml:8:5: error"), "{err}");
    assert!(err.contains("| d = oops"), "{err}");
    std::fs::write(
        &path,
        "name = \"x\"\nconvention = \"craig-ish\"\nangles = \"degrees\"\n",
    )
    .unwrap();
    let (code, _, err) = fkin(&["dh", "--dh", path.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.toml:2:14") && err.contains("\"standard\""),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dh_prints_a_textbook_table() {
    let (code, out, _) = fkin(&["dh"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("puma560: 6 joints (RRRRRR), modified DH"),
        "{out}"
    );
    assert!(
        out.contains("aⱼ₋₁") && out.contains("0.4318") && out.contains("0.4331"),
        "{out}"
    );
    let (_, out, _) = fkin(&["dh", "--robot", "ur5"]);
    assert!(
        out.contains("standard DH") && out.contains("-0.39225"),
        "{out}"
    );
}

#[test]
fn robots_and_bench() {
    let (code, out, _) = fkin(&["robots"]);
    assert_eq!(code, 0);
    for name in [
        "puma560",
        "puma560-sdh",
        "planar2",
        "stanford",
        "ur5",
        "panda",
    ] {
        assert!(out.contains(name), "{out}");
    }
    let (code, out, err) = fkin(&[
        "bench", "--robot", "planar2", "--runs", "3", "--calls", "100",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("all-frame FK") && out.contains("ns per call"),
        "{out}"
    );
    // --joint takes an angle's unit as --range does; a length none.
    let deg = fkin(&[
        "pose", "--robot", "ur5", "--joint", "q2=90deg", "--format", "json",
    ]);
    let rad = fkin(&[
        "pose",
        "--robot",
        "ur5",
        "--joint",
        "q2=1.5707963267948966",
        "--format",
        "json",
    ]);
    assert_eq!((deg.0, &deg.1), (0, &rad.1), "{}", deg.2);
    let (code, _, err) = fkin(&["pose", "--robot", "stanford", "--joint", "q3=1deg"]);
    assert_eq!(code, 2);
    assert!(err.contains("is not an angle"), "{err}");
    // So does --q, value by value (the others stay radians without --deg).
    let listed = fkin(&[
        "pose",
        "--robot",
        "ur5",
        "--q",
        "0,90deg,0,0,0,0",
        "--format",
        "json",
    ]);
    assert_eq!((listed.0, &listed.1), (0, &rad.1), "{}", listed.2);
    let sign = fkin(&[
        "pose",
        "--robot",
        "ur5",
        "--q",
        "0,90°,0,0,0,0",
        "--format",
        "json",
    ]);
    assert_eq!((sign.0, &sign.1), (0, &rad.1), "{}", sign.2);
    let (code, _, err) = fkin(&["pose", "--robot", "stanford", "--q", "0,0,1deg,0,0,0"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--q: value 3 is 'q3', which is not an angle"),
        "{err}"
    );
    // A limit warning after a value written in degrees is in degrees.
    let (code, _, err) = fkin(&["pose", "--robot", "panda", "--joint", "q4=10deg"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("joint 'q4' = 10° is outside its limits"),
        "{err}"
    );
    // A range past the joint's limits is sampled, with a warning; the
    // summary counts the options' warnings too, and the JSON lists them.
    let args = [
        "workspace",
        "--robot",
        "ur5",
        "--samples",
        "100",
        "--range",
        "q2=0:7",
    ];
    let (code, out, err) = fkin(&args);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("goes beyond the limits of 'q2'"), "{err}");
    let printed = err.matches("fkin: warning: ").count();
    assert!(
        out.contains(&format!("warnings        {printed} (on stderr)")),
        "{out}\n{err}"
    );
    let (_, json, _) = fkin(&[&args[..], &["--format", "json"]].concat());
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["warnings"].as_array().unwrap().len(), printed, "{json}");
    // A joint or range given twice is refused, not the last one taken.
    for args in [
        &[
            "pose", "--robot", "ur5", "--joint", "q1=1", "--joint", "q1=2",
        ][..],
        &[
            "workspace",
            "--robot",
            "ur5",
            "--samples",
            "100",
            "--range",
            "q1=0:1",
            "--range",
            "q1=2:3",
        ],
    ] {
        let (code, _, err) = fkin(args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains("is given twice"), "{err}");
    }
    // No run, no call, no configuration: refused, not timed as one.
    for flag in ["--runs", "--calls", "--batch"] {
        let (code, _, err) = fkin(&["bench", "--robot", "planar2", flag, "0"]);
        assert_eq!(code, 2, "{flag}");
        assert!(err.contains("at least 1 is needed"), "{err}");
    }
}

#[test]
fn closed_pipe_is_not_an_error() {
    use std::io::Read;
    use std::process::Stdio;
    // A pose, and clouds streamed to standard output (`| head`).
    for args in [
        &["pose", "--all", "--format", "json"][..],
        &["workspace", "-q", "--samples", "1e5", "--csv", "-"],
        &["workspace", "-q", "--samples", "1e5", "--npy", "-"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_fkin"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let status = child.wait().unwrap();
        let mut err = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        assert_eq!(status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("error"), "{args:?}: {err}");
    }
}

#[test]
fn a_closed_standard_error_keeps_the_exit_code() {
    // `fkin ... 2>&1 | head -1`: standard error closed before the first
    // warning or error is written. That is no panic (101): an error still
    // exits 2 and a result 0.
    for (args, code) in [
        (&["pose", "--q", "1,2"][..], 2),
        (&["pose", "--nonsense"], 2),
        (&["pose", "--q", "100,0,0,0,0,0"], 0),
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let status = Command::new(env!("CARGO_BIN_EXE_fkin"))
            .args(args)
            .stdout(std::process::Stdio::null())
            .stderr(writer)
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(code), "{args:?}");
    }
}

/// Modern Robotics' FKinSpace example, given as a product-of-exponentials file.
#[test]
fn poe_file_gives_the_modern_robotics_pose() {
    let poe = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/mr-3r.toml");
    let v = json_pose(&[
        "pose",
        "--poe",
        poe,
        "--q",
        "1.5707963267948966,3,3.141592653589793",
        "--format",
        "json",
    ]);
    let m = &v["frames"][0]["matrix"];
    let expect = [
        [0.0, 1.0, 0.0, -5.0],
        [1.0, 0.0, 0.0, 4.0],
        [0.0, 0.0, -1.0, 1.685841],
    ];
    for (i, row) in expect.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            let got = m[i][j].as_f64().unwrap();
            assert!((got - e).abs() < 1e-6, "{i},{j}: {got}");
        }
    }
    let (code, _, err) = fkin(&["pose", "--poe", "/nonexistent.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read POE file"), "{err}");
}

#[test]
fn pose_json_adds_position_rpy_and_quaternion_beside_the_matrix() {
    let v = json_pose(&[
        "pose", "--robot", "planar2", "--q", "0,90", "--deg", "--format", "json",
    ]);
    let f = &v["frames"][0];
    assert!(f["matrix"].is_array());
    let p: Vec<f64> = f["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (p[0] - 1.0).abs() < 1e-12 && (p[1] - 0.5).abs() < 1e-12,
        "{p:?}"
    );
    let yaw = f["rpy"][2].as_f64().unwrap();
    assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "{yaw}");
    let q: Vec<f64> = f["quaternion"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (q[2] - h).abs() < 1e-12 && (q[3] - h).abs() < 1e-12,
        "{q:?}"
    );
}

#[test]
fn pose_text_has_no_negative_zero_degrees() {
    let (code, out, _) = fkin(&["pose", "--robot", "planar2", "--q", "0,-1e-13"]);
    assert_eq!(code, 0);
    assert!(!out.contains("-0.000"), "{out}");
}

#[test]
fn bench_prints_json_for_scripts() {
    let (code, out, err) = fkin(&[
        "bench", "--robot", "planar2", "--runs", "3", "--calls", "100", "--format", "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["robot"], "planar2");
    assert!(v["joint_fk_ns"]["median"].as_f64().unwrap() > 0.0);
    assert!(v["frame_fk_ns"]["fastest"].as_f64().unwrap() > 0.0);
}

#[test]
fn robots_name_the_puma_tables_source() {
    let (code, out, _) = fkin(&["robots"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("Craig, Introduction to Robotics, ch. 3"),
        "{out}"
    );
    assert!(!out.to_lowercase().contains("seed"), "{out}");
}

#[test]
fn limit_warning_names_the_unit_and_the_fix() {
    // A radian table whose elbow cannot be at 0 (as Panda's joint 4): with no
    // --q the warning read "joint 'q2' = 0 is outside its limits [0.5, 2]",
    // no unit and nothing to do about it.
    let dir = std::env::temp_dir().join(format!("fkin-pose-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("elbow.toml");
    std::fs::write(
        &p,
        "name = \"elbow\"\nconvention = \"standard\"\nangles = \"radians\"\n\
         [[joint]]\na = 0.4\nalpha = 0\nd = 0\n\
         [[joint]]\na = 0.3\nalpha = 0\nd = 0\nlower = 0.5\nupper = 2\n",
    )
    .unwrap();
    let p = p.to_str().unwrap();
    let (code, _, err) = fkin(&["pose", "--dh", p]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("joint 'q2' = 0 is outside its limits [0.5, 2] rad; no --q was given")
            && err.contains("--q or --joint NAME=VALUE"),
        "{err}"
    );
    let (code, _, err) = fkin(&["pose", "--dh", p, "--q", "0,3"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("[0.5, 2] rad; give a value inside the limits"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn q_header_is_in_the_units_the_values_were_given_in() {
    // --deg: the angles come back in degrees, marked, not as radians.
    let (code, out, err) = fkin(&["pose", "--q", "10,20,30,0,0,90", "--deg"]);
    assert_eq!(code, 0, "{err}");
    let first = out.lines().next().unwrap();
    assert!(
        first.contains("q = [10.000000°, 20.000000°, 30.000000°"),
        "{first}"
    );
    assert!(first.contains("90.000000°]"), "{first}");
    let (code, out, err) = fkin(&["jacobian", "--q", "10,20,30,0,0,90", "--deg"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.lines().next().unwrap().contains("q = [10.000000°"),
        "{out}"
    );
    // Without --deg: radians, unmarked. A prismatic value is never marked.
    let (code, out, err) = fkin(&["pose", "--q", "0.5,0,0,0,0,0"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.lines()
            .next()
            .unwrap()
            .contains("q = [0.500000, 0.000000"),
        "{out}"
    );
    let (code, out, err) = fkin(&[
        "pose",
        "--robot",
        "stanford",
        "--q",
        "0,0,0.3,0,0,0",
        "--deg",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.lines()
            .next()
            .unwrap()
            .contains("0.000000°, 0.300000, 0.000000°"),
        "{out}"
    );
}

#[test]
fn a_file_given_to_the_wrong_reader_says_what_it_is() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../fkin/tests/data");
    let mjcf = format!("{data}/mjcf/humanoid.xml");
    let urdf = format!("{data}/urdf/two_link_arm.urdf");
    let sdf = format!("{data}/sdf/two_link_arm_1_9.sdf");
    let examples = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let (dh, poe) = (
        format!("{examples}/puma560.toml"),
        format!("{examples}/mr-3r.toml"),
    );
    for (flag, file, says) in [
        (
            "--urdf",
            &mjcf,
            "this is an MJCF (MuJoCo) model, not a URDF",
        ),
        ("--urdf", &sdf, "this is an SDFormat file, not a URDF"),
        ("--mjcf", &urdf, "this is a URDF, not MJCF"),
        (
            "--dh",
            &urdf,
            "this is XML, not a DH table (TOML); a URDF or xacro file is read with --urdf",
        ),
        ("--urdf", &dh, "this is a DH table (it has `convention`): read it with --dh"),
        ("--urdf", &poe, "this is a product-of-exponentials file (it has `frame` or `[home]`): read it with --poe"),
    ] {
        let (code, _, err) = fkin(&["pose", flag, file]);
        assert_eq!(code, 2, "{flag} {file}");
        assert!(err.contains(says), "{flag} {file}: {err}");
    }
}

#[test]
fn a_quaternion_that_is_not_unit_is_warned_about_by_its_norm() {
    let humanoid = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/mjcf/humanoid.xml"
    );
    let (code, _, err) = fkin(&["pose", "--mjcf", humanoid, "--joint", "root.qw=2"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("the quaternion of joint 'root' has norm 2; it is normalized"),
        "{err}"
    );
    // No component is reported as outside limits in metres.
    assert!(!err.contains("outside its limits"), "{err}");
    // Tiny and huge quaternions: their sums of squares underflow and
    // overflow, their norms do not; the poses are those of the unit ones.
    let (_, unit, _) = fkin(&["pose", "--mjcf", humanoid, "--all"]);
    for (args, norm) in [
        (vec!["root.qw=1e-300"], "norm 1.000e-300;"),
        (vec!["root.qw=1e-320"], "norm 1.000e-320;"),
        (vec!["root.qw=1e300"], "norm 1.000e300;"),
    ] {
        let mut all = vec!["pose", "--mjcf", humanoid, "--all"];
        for a in &args {
            all.extend(["--joint", a]);
        }
        let (code, out, err) = fkin(&all);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(err.contains(norm), "{args:?}: {err}");
        let frames = |s: &str| s.lines().skip(1).collect::<Vec<_>>().join("\n");
        assert_eq!(frames(&out), frames(&unit), "{args:?}");
    }
    let (code, _, err) = fkin(&[
        "pose",
        "--mjcf",
        humanoid,
        "--joint",
        "root.qw=2",
        "--strict",
    ]);
    assert_eq!(code, 2, "{err}");
    // A unit quaternion says nothing.
    let (_, _, err) = fkin(&[
        "pose",
        "--mjcf",
        humanoid,
        "--joint",
        "root.qw=0.6",
        "--joint",
        "root.qx=0.8",
    ]);
    assert!(!err.contains("quaternion"), "{err}");
}

#[cfg(target_os = "linux")]
#[test]
fn a_failed_write_to_standard_output_says_so() {
    let full = std::fs::File::options()
        .write(true)
        .open("/dev/full")
        .expect("Linux has /dev/full");
    let out = Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args(["pose", "--all"])
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("writing standard output: No space left"),
        "{err}"
    );
}

#[test]
fn regression_angles_that_read_like_degrees_on_joints_without_limits_are_warned_about() {
    // Craig's Puma has no limits: nothing else would tell.
    let (code, _, err) = fkin(&["pose", "--q", "30,-45,60,0,45,0"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("q1 = 30, q2 = -45, q3 = 60, q5 = 45 rad are more than a full turn"),
        "{err}"
    );
    assert!(err.contains("add --deg"), "{err}");
    for args in [
        &["pose", "--q", "30,-45,60,0,45,0", "--deg"][..],
        &["pose", "--q", "0.5,-1,3,0,6,0"][..],
        &["pose"][..],
    ] {
        let (code, _, err) = fkin(args);
        assert_eq!(code, 0, "{err}");
        assert!(!err.contains("full turn"), "{args:?}: {err}");
    }
}

#[test]
fn angles_that_look_like_degrees_in_a_urdf_are_said_by_every_command_that_loads_it() {
    // `check` listed them; `pose` and `workspace` said nothing, and the
    // poses were those of 90 rad and of limits of ±170 rad.
    let dir = std::env::temp_dir().join(format!("fkin-cli-degrees-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("deg.urdf");
    std::fs::write(
        &f,
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n\
         <joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><origin rpy=\"0 0 90\"/><axis xyz=\"0 0 1\"/><limit lower=\"-170\" upper=\"170\" effort=\"1\" velocity=\"1\"/></joint>\n\
         <joint name=\"j2\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/><origin xyz=\"0.5 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n",
    )
    .unwrap();
    let f = f.to_str().unwrap();
    for args in [
        vec!["pose", "--urdf", f, "--q", "0.1,0.2"],
        vec!["pose", "--urdf", f, "--q", "0.1,0.2", "--strict"],
        vec!["jacobian", "--urdf", f, "--q", "0.1,0.2"],
        vec!["workspace", "--urdf", f, "--samples", "5000", "-q"],
    ] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(
            err.contains(&format!("{f}:2:"))
                && err.contains("rpy=\"0 0 90\": 90 rad is more than a full turn")
                && err.contains("write 1.570796"),
            "{args:?}: {err}"
        );
        assert!(
            err.contains("joint 'j1': limits -170 .. 170 rad are more than two full turns"),
            "{args:?}: {err}"
        );
    }
}
