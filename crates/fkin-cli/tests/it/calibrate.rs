//! `fkin calibrate`: a simulated campaign end to end, the outputs read back,
//! and the errors a user meets.

use crate::pose::fkin;

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("fkin-calibrate-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn end_position(args: &[&str]) -> Vec<f64> {
    let (code, out, err) = fkin(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m = &v["frames"][0]["matrix"];
    (0..3).map(|r| m[r][3].as_f64().unwrap()).collect()
}

#[test]
fn simulated_campaign_calibrates_and_the_outputs_load_back() {
    let d = dir("campaign");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--poses",
        "30",
        "--seed",
        "4",
        "-o",
        &p("fit.csv"),
        "--validation",
        "100",
        "--validation-out",
        &p("val.csv"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(d.join("fit.truth.toml").exists());
    let (code, out, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        &p("fit.csv"),
        "--validate",
        &p("val.csv"),
        "--format",
        "json",
        "-o",
        &p("cal.toml"),
        "-o",
        &p("cal.urdf"),
        "--dh-out",
        &p("cal.dh.toml"),
    ]);
    assert_eq!(code, 0, "{err}");
    // The UR5's parallel shoulder, elbow and wrist axes are calibrated a
    // fraction of a degree apart: the DH file is exact but ill-conditioned,
    // and the warning says so and what to write instead.
    assert!(
        err.contains("--dh-out: the calibrated axes of q2 and q3 (")
            && err.contains("nearly parallel")
            && err.contains("write -o FILE.urdf or -o FILE.toml"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["rank"], 27);
    let before = v["validation"]["nominal"]["position_rms_m"]
        .as_f64()
        .unwrap();
    let after = v["validation"]["calibrated"]["position_rms_m"]
        .as_f64()
        .unwrap();
    // The validation file has the 20 µm noise: its floor is √3 · 20 µm.
    assert!(before > 1e-3 && after < 0.06e-3, "{before} → {after}");
    let held: Vec<&str> = v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["status"] != "identified")
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert!(
        held.contains(&"home rx") && held.contains(&"base z"),
        "{held:?}"
    );
    // The three outputs and the true robot agree to the calibration's accuracy.
    let q = "0.3,-1.2,1.1,0.4,-0.6,0.9";
    let a = end_position(&[
        "pose",
        "--poe",
        &p("cal.toml"),
        "--q",
        q,
        "--format",
        "json",
    ]);
    let b = end_position(&[
        "pose",
        "--urdf",
        &p("cal.urdf"),
        "--q",
        q,
        "--format",
        "json",
    ]);
    let c = end_position(&[
        "pose",
        "--dh",
        &p("cal.dh.toml"),
        "--q",
        q,
        "--format",
        "json",
    ]);
    let t = end_position(&[
        "pose",
        "--poe",
        &p("fit.truth.toml"),
        "--q",
        q,
        "--format",
        "json",
    ]);
    let n = end_position(&["pose", "--robot", "ur5", "--q", q, "--format", "json"]);
    for k in 0..3 {
        assert!(
            (a[k] - b[k]).abs() < 1e-9 && (a[k] - c[k]).abs() < 1e-9,
            "{a:?} {b:?} {c:?}"
        );
        assert!(
            (a[k] - t[k]).abs() < 0.2e-3,
            "calibrated {a:?} vs true {t:?}"
        );
    }
    assert!(
        (0..3).any(|k| (n[k] - t[k]).abs() > 1e-3),
        "the truth differs from the nominal"
    );
    // The text report says what is held and why.
    let (code, out, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        &p("fit.csv"),
        "--model",
        "mdh-hayati",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("d1                     redundant: only a combination with base z"),
        "{out}"
    );
    assert!(
        out.contains("β2") && out.contains("predicted position accuracy"),
        "{out}"
    );
}

#[test]
fn select_writes_the_chosen_poses() {
    let d = dir("select");
    let out_path = d.join("chosen.csv");
    let o = out_path.to_str().unwrap();
    let (code, out, err) = fkin(&[
        "calibrate",
        "select",
        "--robot",
        "panda",
        "--random",
        "150",
        "--select",
        "12",
        "-o",
        o,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("chose 12 of 150"), "{out}");
    let text = std::fs::read_to_string(&out_path).unwrap();
    assert_eq!(text.lines().count(), 13);
    assert!(text.starts_with("q1,q2,q3,q4,q5,q6,q7\n"));
    // A URDF robot's columns are its joints' names, as `simulate` writes
    // them (they were q1, q2: a file that reads in any joint order).
    let arm = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/two_link_arm.urdf"
    );
    let named = d.join("named.csv");
    let (code, _, err) = fkin(&[
        "calibrate",
        "select",
        "--urdf",
        arm,
        "--random",
        "50",
        "--select",
        "6",
        "-o",
        named.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&named).unwrap();
    assert!(text.starts_with("joint1,joint2\n"), "{text}");
    // The chosen file is a candidates file too.
    let (code, out, err) = fkin(&[
        "calibrate",
        "select",
        "--robot",
        "panda",
        "--candidates",
        o,
        "--select",
        "12",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("chose 12 of 12"), "{out}");
    // The next poses given those measured.
    let (code, out, err) = fkin(&[
        "calibrate",
        "select",
        "--robot",
        "panda",
        "--random",
        "100",
        "--seed",
        "9",
        "--select",
        "4",
        "--measured",
        o,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("chose 4 of 100 candidate poses to add to the 12 measured"),
        "{out}"
    );
    assert_eq!(
        out.lines()
            .filter(|l| l.split(',').all(|v| v.parse::<f64>().is_ok()))
            .count(),
        4,
        "{out}"
    );
    assert!(!err.contains("orientations"), "{err}");
    // Poses measured with orientations, the next planned for positions:
    // said (the choice and the parameters identified differ).
    let full = d.join("full.csv");
    let full = full.to_str().unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "panda",
        "--poses",
        "12",
        "--full-pose",
        "-o",
        full,
    ]);
    assert_eq!(code, 0, "{err}");
    let args = [
        "calibrate",
        "select",
        "--robot",
        "panda",
        "--random",
        "100",
        "--select",
        "4",
        "--measured",
        full,
    ];
    let (code, _, err) = fkin(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("has orientations (qx, qy, qz, qw), but the poses are chosen for positions only; add --full-pose"),
        "{err}"
    );
    let (code, out, err) = fkin(&[&args[..], &["--full-pose"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        !err.contains("orientations") && out.contains("full poses"),
        "{err}\n{out}"
    );
}

#[test]
fn bad_measurements_are_errors_with_their_position() {
    let d = dir("bad");
    let f = d.join("m.csv");
    let file = f.to_str().unwrap();
    std::fs::write(
        &f,
        "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,0.1,0.2,0.3\n0,0,0,0,0,0,0.1,zz,0.3\n",
    )
    .unwrap();
    let (code, _, err) = fkin(&["calibrate", "--robot", "ur5", "--measurements", file]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with(&format!("{file}:3:17: error: 'zz' is not a finite number")),
        "{err}"
    );
    std::fs::write(&f, "q1,q2,x,y,z\n").unwrap();
    let (code, _, err) = fkin(&["calibrate", "--robot", "ur5", "--measurements", file]);
    assert_eq!(code, 2);
    assert!(err.contains(":1:1: error: no column for joint q3"), "{err}");
    // Comments alone: the error is after them, and shows the last.
    std::fs::write(&f, "# fkin calibrate simulate\n\n# seed 1\n").unwrap();
    let (code, _, err) = fkin(&["calibrate", "--robot", "ur5", "--measurements", file]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with(&format!("{file}:3:9: error: no header")) && err.contains("3 | # seed 1"),
        "{err}"
    );
    // Too few measurements for the model.
    std::fs::write(&f, "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,0.1,0.2,0.3\n").unwrap();
    let (code, _, err) = fkin(&["calibrate", "--robot", "ur5", "--measurements", file]);
    assert_eq!(code, 2);
    assert!(err.contains("too few"), "{err}");
    // No measurements option; an output over the input; an unknown extension.
    let (code, _, err) = fkin(&["calibrate", "--robot", "ur5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--measurements FILE.csv"), "{err}");
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        file,
        "--dh-out",
        file,
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("would overwrite the input"), "{err}");
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        file,
        "-o",
        "x.json",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains(".urdf (URDF) or .toml (POE file)"), "{err}");
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--poses",
        "5",
        "--noise=-1",
        "-o",
        "-",
        "--truth",
        "t.toml",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--noise"), "{err}");
}

#[test]
fn mimic_joints_cannot_be_calibrated() {
    let urdf = r#"<robot name="m">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="2"/></joint>
</robot>"#;
    let d = dir("mimic");
    let u = d.join("m.urdf");
    std::fs::write(&u, urdf).unwrap();
    let m = d.join("m.csv");
    std::fs::write(&m, "q1,x,y,z\n0.1,0.5,0.1,0\n").unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "--urdf",
        u.to_str().unwrap(),
        "--measurements",
        m.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("cannot be calibrated") && err.contains("j2"),
        "{err}"
    );
}

#[test]
fn millimetres_read_as_metres_are_refused_with_the_fix_named() {
    let d = dir("units");
    let f = d.join("m.csv");
    let (code, csv, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--poses",
        "15",
        "-o",
        "-",
        "--truth",
        d.join("t.toml").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // The same file with x, y, z in millimetres.
    let mut out = String::new();
    for line in csv.lines().filter(|l| !l.starts_with('#')) {
        let mut fields: Vec<String> = line.split(',').map(String::from).collect();
        if fields[6].parse::<f64>().is_ok() {
            for v in &mut fields[6..9] {
                *v = format!("{}", v.parse::<f64>().unwrap() * 1000.0);
            }
        }
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    std::fs::write(&f, &out).unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        f.to_str().unwrap(),
    ]);
    // Refused as not plausible, after the warning that names the fix.
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("warning: the calibrated model still misses")
            && err.contains("this fit is not plausible")
            && err.contains("--mm"),
        "{err}"
    );
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        f.to_str().unwrap(),
        "--mm",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn one_pose_measured_thirty_times_is_warned_about_and_not_exact() {
    let d = dir("same");
    let f = d.join("same.csv");
    let mut csv = String::from("q1,q2,q3,q4,q5,q6,x,y,z\n");
    for _ in 0..30 {
        csv.push_str("0,0,0,0,0,0,0.1,0.2,0.3\n");
    }
    std::fs::write(&f, csv).unwrap();
    let (code, out, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        f.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: only 3 of 42 parameters are identified from 30 measurements at 1 distinct configuration")
            && err.contains("fkin calibrate select"),
        "{err}"
    );
    // σ of a mean of 30 measurements of 20 µm: 0.004 mm, not 0.
    assert!(!out.contains("± 0 mm"), "{out}");
    assert!(out.contains("± 0.0037 mm"), "{out}");
}

#[test]
fn regression_a_urdf_that_declares_its_joints_tip_first_calibrates() {
    // q is the file's order (j2, j1); the chain's is j1, j2. The nominal
    // model used to multiply the screws in q order: exact data then
    // "missed" by hundreds of millimetres.
    let d = dir("tip-first");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    std::fs::write(
        p("arm.urdf"),
        r#"<robot name="arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0.1 0.2" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="tcp" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.3 0 0"/></joint>
</robot>
"#,
    )
    .unwrap();
    let arm = p("arm.urdf");
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--urdf",
        &arm,
        "--poses",
        "12",
        "--errors",
        "0",
        "--angle-errors",
        "0",
        "--frame-errors",
        "0",
        "--noise",
        "0",
        "-o",
        &p("m.csv"),
        "--truth",
        &p("truth.toml"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("chain order, root first (j1, j2)"), "{err}");
    // Columns named by joint, so the file reads in one order only; each row
    // is the URDF's own pose of the tool.
    let csv = std::fs::read_to_string(p("m.csv")).unwrap();
    let mut rows = csv.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(rows.next(), Some("j1,j2,x,y,z"));
    for row in rows.take(3) {
        let v: Vec<&str> = row.split(',').collect();
        let at = end_position(&[
            "pose",
            "--urdf",
            &arm,
            "--joint",
            &format!("j1={}", v[0]),
            "--joint",
            &format!("j2={}", v[1]),
            "--frame",
            "tool",
            "--format",
            "json",
        ]);
        for k in 0..3 {
            let want: f64 = v[2 + k].parse().unwrap();
            assert!((at[k] - want).abs() < 1e-12, "{row}: {at:?}");
        }
    }
    let (code, out, err) = fkin(&["calibrate", "--urdf", &arm, "--measurements", &p("m.csv")]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("fitting set, nominal:     RMS 0 mm"), "{out}");
    assert!(!err.contains("warning"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn absurd_measurements_sigmas_and_counts_are_errors_not_panics() {
    let d = dir("absurd");
    let csv = d.join("p.csv");
    std::fs::write(
        &csv,
        "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,1e200,0,0\n0.1,0.2,0,0,0,0,0,1e200,0\n",
    )
    .unwrap();
    let csv = csv.to_str().unwrap();
    let (code, _, err) = fkin(&["calibrate", "--robot", "ur5", "--measurements", csv]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("a position coordinate 1e200 is beyond"),
        "{err}"
    );
    let sim = d.join("fit.csv");
    let sim = sim.to_str().unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--poses",
        "15",
        "-o",
        sim,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        sim,
        "--sigma-position",
        "1e300",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("from 1e-12 to 1e3"), "{err}");
    // So small a σ that the normalised residuals overflow: refused by name
    // (it was "the fit diverged … check the units").
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        sim,
        "--sigma-position=1e-300",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("from 1e-12 to 1e3") && err.contains("1e-300"),
        "{err}"
    );
    // Metres and radians read as millimetres and degrees: a fit not to be
    // believed, refused with nothing written; reported and written with a
    // warning when accepted; the right units: no word of it.
    let bad = d.join("bad.urdf");
    let bad_s = bad.to_str().unwrap();
    let (code, out, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        sim,
        "--mm",
        "--deg",
        "-o",
        bad_s,
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("this fit is not plausible") && err.contains("--accept-implausible"),
        "{err}"
    );
    assert!(!bad.exists(), "a refused fit was written");
    let (code, out, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        sim,
        "--mm",
        "--deg",
        "-o",
        bad_s,
        "--accept-implausible",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: this fit is not plausible"), "{err}");
    assert!(out.contains("calibrated"), "{out}");
    assert!(bad.exists());
    let (code, _, err) = fkin(&["calibrate", "--robot", "ur5", "--measurements", sim]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("plausible"), "{err}");
    // The fitted measurements given again as the validation set: said.
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        sim,
        "--validate",
        sim,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("holds the measurements fitted") && err.contains("not an independent check"),
        "{err}"
    );
    // The JSON report lists the same warnings (and none without them).
    let json = |extra: &[&str]| -> serde_json::Value {
        let args = [
            &[
                "calibrate",
                "--robot",
                "ur5",
                "--measurements",
                sim,
                "--format",
                "json",
            ][..],
            extra,
        ]
        .concat();
        let (code, out, err) = fkin(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).expect("json")
    };
    let listed = json(&["--validate", sim]);
    let w = listed["warnings"].as_array().expect("warnings");
    assert!(
        w.len() == 1
            && w[0]
                .as_str()
                .unwrap()
                .contains("holds the measurements fitted"),
        "{w:?}"
    );
    assert_eq!(json(&[])["warnings"], serde_json::json!([]));
    // A simulated campaign is written under names that say what they hold:
    // a robot file is not replaced by a table.
    let robot_file = d.join("robot.urdf");
    std::fs::write(&robot_file, "<robot name=\"r\"/>").unwrap();
    for (args, says) in [
        (
            vec!["-o", robot_file.to_str().unwrap()],
            "the measurements are a CSV table; name it .csv",
        ),
        (
            vec!["-o", sim, "--truth", robot_file.to_str().unwrap()],
            "the true robot is a POE file (TOML); name it .toml",
        ),
        (
            vec![
                "-o",
                sim,
                "--validation",
                "5",
                "--validation-out",
                robot_file.to_str().unwrap(),
            ],
            "--validation-out",
        ),
    ] {
        let mut all = vec!["calibrate", "simulate", "--robot", "ur5", "--poses", "5"];
        all.extend(args);
        let (code, _, err) = fkin(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(err.contains(says), "{all:?}: {err}");
        assert_eq!(
            std::fs::read_to_string(&robot_file).unwrap(),
            "<robot name=\"r\"/>",
            "{all:?}"
        );
    }
    for (args, says) in [
        (
            &[
                "select",
                "--robot",
                "ur5",
                "--random",
                "100000000",
                "--select",
                "5",
            ][..],
            "at most 100000 candidates",
        ),
        (
            &[
                "simulate", "--robot", "ur5", "--poses", "3", "--errors", "1e308", "-o", "-",
            ],
            "--errors 1e308: at most 1 m",
        ),
        (
            &[
                "simulate",
                "--robot",
                "ur5",
                "--poses",
                "1000000000",
                "-o",
                "-",
            ],
            "at most 1000000 poses",
        ),
    ] {
        let mut all = vec!["calibrate"];
        all.extend_from_slice(args);
        let (code, _, err) = fkin(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn joints_off_the_chain_to_the_tip_are_left_out_with_a_note() {
    // An arm with a finger on its first link, off the chain to the tip.
    let urdf = r#"<robot name="g">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="finger"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="f" type="prismatic"><parent link="a"/><child link="finger"/><origin xyz="0.1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
</robot>"#;
    let d = dir("offchain");
    let u = d.join("g.urdf");
    std::fs::write(&u, urdf).unwrap();
    let u = u.to_str().unwrap();
    let m = d.join("g.csv");
    let m = m.to_str().unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--urdf",
        u,
        "--poses",
        "30",
        "-o",
        m,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("f is not on it and left out"), "{err}");
    let (code, out, err) = fkin(&["calibrate", "--urdf", u, "--measurements", m]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("calibration of g"), "{out}");
}

/// The JSON report of `fkin calibrate ARGS --format json`, which must succeed.
fn json_report(args: &[&str]) -> serde_json::Value {
    let mut args = args.to_vec();
    args.extend(["--format", "json"]);
    let (code, out, err) = fkin(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn a_frame_before_the_end_effector_is_calibrated_with_its_own_chain() {
    // ur5's link5 is a joint short of the tool: the campaign measures
    // it, its files have a column per joint of the chain to it, and both
    // the screw model and the DH model (converted from the screws, since
    // the robot's own table ends at the tool) take it.
    let d = dir("frame");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--frame",
        "link5",
        "--poses",
        "40",
        "--seed",
        "3",
        "-o",
        &p("fit.csv"),
        "--validation",
        "60",
        "--validation-out",
        &p("val.csv"),
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(d.join("fit.csv")).unwrap();
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    assert!(header.starts_with("q1,q2,q3,q4,q5,x,y,z"), "{header}");
    assert!(
        csv.starts_with("# fkin calibrate simulate --robot ur5 --frame link5 "),
        "{csv}"
    );
    for model in ["poe", "mdh-hayati"] {
        let v = json_report(&[
            "calibrate",
            "--robot",
            "ur5",
            "--frame",
            "link5",
            "--model",
            model,
            "--measurements",
            &p("fit.csv"),
            "--validate",
            &p("val.csv"),
        ]);
        let after = v["validation"]["calibrated"]["position_rms_m"]
            .as_f64()
            .unwrap();
        let before = v["validation"]["nominal"]["position_rms_m"]
            .as_f64()
            .unwrap();
        assert!(
            before > 5e-4 && after < 0.06e-3,
            "{model}: {before} → {after}"
        );
    }
    // A frame the robot does not have is named, with the frames it has.
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--frame",
        "nowhere",
        "--measurements",
        &p("fit.csv"),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("nowhere") && err.contains("link4"), "{err}");
}

#[test]
fn a_parameter_held_only_at_the_fitted_geometry_is_held_at_nominal() {
    // ur5's chain to link3, Hayati rows: a3 is free in the first fit and
    // redundant at the fitted geometry. The fit runs again from the start
    // with it held, so that, like every held parameter, it is at nominal
    // (it used to keep the first fit's 0.124 mm) and the fit is as good.
    let d = dir("held");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--frame",
        "link3",
        "--poses",
        "40",
        "-o",
        &p("fit.csv"),
    ]);
    assert_eq!(code, 0, "{err}");
    let args = [
        "calibrate",
        "--robot",
        "ur5",
        "--frame",
        "link3",
        "--model",
        "mdh-hayati",
        "--measurements",
        &p("fit.csv"),
    ];
    let v = json_report(&args);
    let held: Vec<(&str, f64)> = v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["status"] != "identified")
        .map(|p| {
            (
                p["name"].as_str().unwrap(),
                p["correction"].as_f64().unwrap(),
            )
        })
        .collect();
    assert!(held.iter().any(|h| h.0 == "a3"), "{held:?}");
    assert!(held.iter().all(|h| h.1 == 0.0), "{held:?}");
    let rms = v["fit"]["calibrated"]["position_rms_m"].as_f64().unwrap();
    assert!(rms < 5e-5, "calibrated RMS {rms} m");
    let (code, out, err) = fkin(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("not fitted (held at nominal")
            && !out
                .lines()
                .any(|l| l.contains("redundant:") && l.contains("(correction ")),
        "{out}"
    );
}

#[test]
fn a_log_of_every_joint_fits_a_shorter_chain_and_the_base_is_refused() {
    // The campaign of link5, its file given a column for q6 too (a
    // controller's log of every joint): the column is read and ignored.
    let d = dir("log");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--frame",
        "link5",
        "--poses",
        "30",
        "-o",
        &p("fit.csv"),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(d.join("fit.csv")).unwrap();
    let widened: Vec<String> = text
        .lines()
        .map(|l| match l {
            l if l.starts_with('#') => l.to_string(),
            l if l.starts_with("q1,") => l.replacen(",x,", ",q6,x,", 1),
            l => {
                let mut f: Vec<&str> = l.split(',').collect();
                f.insert(5, "0.25");
                f.join(",")
            }
        })
        .collect();
    std::fs::write(d.join("log.csv"), widened.join("\n")).unwrap();
    let fit = |file: &str| {
        let v = json_report(&[
            "calibrate",
            "--robot",
            "ur5",
            "--frame",
            "link5",
            "--measurements",
            &p(file),
        ]);
        v["fit"]["calibrated"]["position_rms_m"].as_f64().unwrap()
    };
    assert_eq!(fit("log.csv"), fit("fit.csv"));
    // The base frame has nothing above it to calibrate.
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--frame",
        "link0",
        "--measurements",
        &p("fit.csv"),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("frame 'link0' has no joint above it"), "{err}");
    assert!(!err.contains("left out"), "{err}");
}

#[test]
fn a_simulated_files_header_is_the_command_that_makes_it_again() {
    let d = dir("again");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--frame",
        "link5",
        "--poses",
        "12",
        "--seed",
        "7",
        "--full-pose",
        "--outliers",
        "0.2",
        "--angle-errors",
        "0.3",
        "-o",
        &p("a.csv"),
    ]);
    assert_eq!(code, 0, "{err}");
    let first = std::fs::read_to_string(d.join("a.csv")).unwrap();
    let header = first.lines().next().unwrap();
    let words: Vec<&str> = header.strip_prefix("# fkin ").unwrap().split(' ').collect();
    assert!(
        words.contains(&"--full-pose") && words.contains(&"--outliers"),
        "{header}"
    );
    let mut args = words.clone();
    let (b, truth) = (p("b.csv"), p("b.truth.toml"));
    args.extend(["-o", &b, "--truth", &truth]);
    let (code, _, err) = fkin(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    assert_eq!(std::fs::read_to_string(d.join("b.csv")).unwrap(), first);
}

#[test]
fn a_dh_table_output_not_named_toml_is_refused_before_the_work() {
    let d = dir("dh-out-name");
    let out = d.join("table.urdf");
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        d.join("not-read.csv").to_str().unwrap(),
        "--dh-out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("is a TOML file (read back with --dh); name it .toml"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn the_text_reports_observability_indices_as_the_json_gives_them() {
    let d = dir("observability");
    let csv = d.join("pu.csv");
    let csv = csv.to_str().unwrap();
    let (code, _, err) = fkin(&["calibrate", "simulate", "--poses", "20", "-o", csv]);
    assert_eq!(code, 0, "{err}");
    let v = json_report(&["calibrate", "--measurements", csv]);
    let (code, out, err) = fkin(&["calibrate", "--measurements", csv]);
    assert_eq!(code, 0, "{err}");
    let line = out.lines().find(|l| l.contains("pose set:")).unwrap();
    for (label, key) in [("O4 ", "o4"), ("O5 ", "o5"), ("O2 ", "o2")] {
        let text: f64 = line
            .split(label)
            .nth(1)
            .unwrap()
            .split([',', ' '])
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let json = v["observability"][key].as_f64().unwrap();
        assert!(
            json > 0.0 && (text / json - 1.0).abs() < 1e-3,
            "{label}{text} vs {json}: {line}"
        );
    }
}

#[test]
fn a_value_beyond_any_robot_is_pointed_at_in_the_file() {
    let d = dir("beyond");
    let f = d.join("m.csv");
    std::fs::write(&f, "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,0,2e6,0\n").unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        f.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("m.csv:2:15: error: a position coordinate 2e6 is beyond ±1e6"),
        "{err}"
    );
    // A joint value, at its own column.
    std::fs::write(&f, "q1,q2,q3,q4,q5,q6,x,y,z\n1e7,0,0,0,0,0,0,0,0\n").unwrap();
    let (_, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--measurements",
        f.to_str().unwrap(),
    ]);
    assert!(
        err.contains("m.csv:2:1: error: a joint value 1e7 is beyond"),
        "{err}"
    );
}

#[test]
fn outliers_the_fit_weighted_down_do_not_make_it_look_wrong() {
    // One gross outlier in 12 full poses: the Huber loss finds it; the
    // RMS over all rows (1.4 mm) is that outlier, not a unit mistake.
    let d = dir("outlier-rms");
    let csv = d.join("o.csv");
    let csv = csv.to_str().unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--poses",
        "12",
        "--full-pose",
        "--seed",
        "5",
        "--outliers",
        "0.1",
        "-o",
        csv,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--model",
        "mdh-hayati",
        "--measurements",
        csv,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("outliers (weighted down by the Huber loss): line"),
        "{out}"
    );
    assert!(!err.contains("still misses the measurements"), "{err}");
    // Without the robust loss the same row is a miss, and said.
    let (_, _, err) = fkin(&[
        "calibrate",
        "--robot",
        "ur5",
        "--model",
        "mdh-hayati",
        "--measurements",
        csv,
        "--least-squares",
    ]);
    assert!(err.contains("still misses the measurements"), "{err}");
}

#[test]
fn a_product_of_exponentials_base_moved_by_the_registration_shows_its_correction() {
    // The screws carry the base, so its parameters are not fitted; but the
    // registration moved it: the text listed them "held at nominal" while
    // the JSON gave their nonzero corrections.
    let d = dir("poe-base");
    let csv = d.join("m.csv").to_str().unwrap().to_string();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--poses",
        "30",
        "-o",
        &csv,
    ]);
    assert_eq!(code, 0, "{err}");
    let args = [
        "calibrate",
        "--robot",
        "ur5",
        "--model",
        "poe",
        "--measurements",
        &csv,
    ];
    let v = json_report(&args);
    let base: Vec<&serde_json::Value> = v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["name"].as_str().unwrap().starts_with("base "))
        .collect();
    assert!(
        base.iter()
            .any(|p| p["status"] == "redundant" && p["correction"].as_f64() != Some(0.0)),
        "{base:?}"
    );
    let (code, out, err) = fkin(&args);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out
        .lines()
        .filter(|l| l.trim_start().starts_with("base ") && l.contains("redundant:"))
        .collect();
    assert!(!lines.is_empty(), "{out}");
    for (l, p) in lines.iter().zip(&base) {
        let shown = p["correction"].as_f64().unwrap() != 0.0;
        assert_eq!(l.contains("(correction "), shown, "{l}\n{p}");
        assert!(l.contains("initial registration"), "{l}");
    }
}

#[test]
fn the_base_correction_is_from_the_nominal_base_and_rotations_unmeasured_are_null() {
    // Exact measurements of the Puma with its base moved 1 mm along x,
    // fitted from the nominal table: the registration finds the 1 mm, and
    // the report says so (it said 0, the fit's increments after the
    // registration, while the written table moved the base 1 mm).
    let d = dir("base");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let table = |base: &str| {
        format!(
            "name = \"p\"\nconvention = \"modified\"\nangles = \"degrees\"\nlengths = \"metres\"\n{base}\
             [[joint]]\nalpha = 0\na = 0\nd = 0\n[[joint]]\nalpha = -90\na = 0\nd = 0\n\
             [[joint]]\nalpha = 0\na = 0.4318\nd = 0.1491\n[[joint]]\nalpha = -90\na = 0.0203\nd = 0.4331\n\
             [[joint]]\nalpha = 90\na = 0\nd = 0\n[[joint]]\nalpha = -90\na = 0\nd = 0\n"
        )
    };
    std::fs::write(d.join("nominal.toml"), table("")).unwrap();
    std::fs::write(
        d.join("moved.toml"),
        table("[base]\nxyz = [0.001, 0, 0]\nrpy = [0, 0, 0]\n"),
    )
    .unwrap();
    for (csv, full) in [("full.csv", true), ("positions.csv", false)] {
        let mut args = vec![
            "calibrate",
            "simulate",
            "--dh",
            "MOVED",
            "--errors",
            "0",
            "--angle-errors",
            "0",
            "--frame-errors",
            "0",
            "--noise",
            "0",
            "--angle-noise",
            "0",
            "--poses",
            "30",
            "-o",
            "OUT",
        ];
        if full {
            args.push("--full-pose");
        }
        let (moved, out) = (p("moved.toml"), p(csv));
        let args: Vec<&str> = args
            .iter()
            .map(|&a| match a {
                "MOVED" => moved.as_str(),
                "OUT" => out.as_str(),
                a => a,
            })
            .collect();
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 0, "{err}");
        let v = json_report(&[
            "calibrate",
            "--dh",
            &p("nominal.toml"),
            "--model",
            "mdh-hayati",
            "--measurements",
            &out,
        ]);
        let base: Vec<(&str, f64, f64)> = v["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["name"].as_str().unwrap().starts_with("base "))
            .map(|p| {
                (
                    p["name"].as_str().unwrap(),
                    p["correction"].as_f64().unwrap(),
                    p["value"].as_f64().unwrap(),
                )
            })
            .collect();
        assert_eq!(base.len(), 6, "{v}");
        for (name, correction, value) in base {
            let want = if name == "base x" { 1e-3 } else { 0.0 };
            assert!(
                (correction - want).abs() < 1e-12 && (value - want).abs() < 1e-12,
                "{csv}: {name} {correction} (now {value})"
            );
        }
        let rotation = &v["fit"]["calibrated"]["rotation_rms_rad"];
        assert_eq!(rotation.is_null(), !full, "{csv}: {v}");
    }
    // σ beyond the bounds in a row is pointed at, with its column.
    let csv = std::fs::read_to_string(d.join("positions.csv")).unwrap();
    let mut lines: Vec<String> = csv
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(String::from)
        .collect();
    lines[0].push_str(",sigma");
    for l in &mut lines[1..] {
        l.push_str(",1e-5");
    }
    lines[3] = lines[3].replace(",1e-5", ",1e4");
    std::fs::write(d.join("sigma.csv"), lines.join("\n") + "\n").unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "--dh",
        &p("nominal.toml"),
        "--measurements",
        &p("sigma.csv"),
    ]);
    assert_eq!(code, 2, "{err}");
    let column = lines[3].rfind(',').unwrap() + 2;
    assert!(
        err.starts_with(&format!(
            "{}:4:{column}: error: σ must be a positive number from 1e-12 to 1e3 m, got 1e4 (check the units",
            p("sigma.csv")
        )),
        "{err}"
    );
}

#[test]
fn select_as_json_is_one_document_holding_the_chosen_poses() {
    let select = |n: &str| {
        let (code, out, err) = fkin(&[
            "calibrate",
            "select",
            "--robot",
            "ur5",
            "--random",
            "60",
            "--select",
            n,
            "--format",
            "json",
        ]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let v = select("5");
    let poses = v["poses"].as_array().unwrap();
    assert_eq!(poses.len(), 5, "{v}");
    assert!(
        poses.iter().all(|q| q.as_array().unwrap().len() == 6),
        "{v}"
    );
    assert_eq!(v["joints"].as_array().unwrap().len(), 6, "{v}");
    assert_eq!(v["chosen"].as_array().unwrap().len(), 5, "{v}");
    // 15 position values cannot identify 20-odd parameters: no condition
    // number, and the text's warning (the JSON gave a good-looking one).
    assert!(v["condition_number"].is_null(), "{v}");
    assert!(
        v["warning"]
            .as_str()
            .is_some_and(|w| w.contains("cannot identify them all")),
        "{v}"
    );
    let v = select("20");
    assert!(
        v["condition_number"].as_f64().is_some_and(|c| c > 1.0) && v["warning"].is_null(),
        "{v}"
    );
    // The text report is followed by the CSV, as before.
    let (code, out, err) = fkin(&[
        "calibrate",
        "select",
        "--robot",
        "ur5",
        "--random",
        "60",
        "--select",
        "5",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        out.lines()
            .filter(|l| l.split(',').all(|v| v.parse::<f64>().is_ok()))
            .count(),
        5,
        "{out}"
    );
}

#[test]
fn outputs_a_helical_joint_cannot_take_are_refused_before_the_fit() {
    let d = dir("helical");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let sdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/sdf/screw_1_9.sdf"
    );
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--sdf",
        sdf,
        "--poses",
        "20",
        "-o",
        &p("m.csv"),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = fkin(&[
        "calibrate",
        "--sdf",
        sdf,
        "--measurements",
        &p("m.csv"),
        "-o",
        &p("c.urdf"),
        "-o",
        &p("c.toml"),
    ]);
    assert_eq!(code, 2, "{err}");
    // Refused by option and with the fix, before the fit (whose warnings
    // came first before), and nothing written.
    assert!(
        err.starts_with(&format!(
            "fkin: error: -o {}: joint 'thread' is helical, which URDF cannot describe; write the \
             calibrated robot as a POE file instead (-o NAME.toml)",
            p("c.urdf")
        )),
        "{err}"
    );
    assert!(!d.join("c.urdf").exists() && !d.join("c.toml").exists());
    let (code, _, err) = fkin(&[
        "calibrate",
        "--sdf",
        sdf,
        "--measurements",
        &p("m.csv"),
        "--dh-out",
        &p("c.dh.toml"),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.starts_with("fkin: error: --dh-out: the chain has no DH table")
            && err
                .trim_end()
                .ends_with("write the calibrated robot with -o FILE.toml"),
        "{err}"
    );
}

#[test]
fn select_writes_the_chosen_poses_in_the_units_it_read_them() {
    // Candidates in degrees (--deg) come back in degrees: the chosen file
    // is read with the same options. They came back in radians.
    let d = dir("select-deg");
    let cands = d.join("c.csv");
    let rows: Vec<String> = (0..40)
        .map(|k| {
            (0..6)
                .map(|j| format!("{}", ((k * 7 + j * 13) % 90) as f64 - 45.0))
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    std::fs::write(&cands, format!("q1,q2,q3,q4,q5,q6\n{}\n", rows.join("\n"))).unwrap();
    let c = cands.to_str().unwrap();
    let (code, out, err) = fkin(&[
        "calibrate",
        "select",
        "--robot",
        "ur5",
        "--candidates",
        c,
        "--select",
        "5",
        "--deg",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["angles"], "degrees", "{v}");
    for (pose, &i) in v["poses"].as_array().unwrap().iter().zip(
        &v["chosen"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_u64().unwrap() as usize)
            .collect::<Vec<_>>(),
    ) {
        let want: Vec<f64> = rows[i].split(',').map(|x| x.parse().unwrap()).collect();
        let got: Vec<f64> = pose
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            want.iter().zip(&got).all(|(a, b)| (a - b).abs() < 1e-9),
            "{want:?} vs {got:?}"
        );
    }
}

/// A six-joint arm in URDF with a UR's names, a tool frame, a sibling
/// frame as far as it, and a camera on the forearm (off the chain).
const NAMED_ARM: &str = r#"<?xml version="1.0"?>
<robot name="named_arm">
  <link name="base_link"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
  <link name="shoulder_link"/><link name="upper_arm_link"/><link name="forearm_link"/>
  <link name="wrist_1_link"/><link name="wrist_2_link"/><link name="wrist_3_link"/>
  <link name="tool0"/><link name="camera_link"/>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0.136 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 -0.12 0.425"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0 0 0.392" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/><origin xyz="0 0.093 0"/></joint>
  <joint name="wrist_3_joint" type="continuous"><parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <axis xyz="0 1 0"/></joint>
  <joint name="tool_fixed" type="fixed"><parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0.0823 0.0946" rpy="-1.5707963267948966 0 0"/></joint>
  <joint name="camera_fixed" type="fixed"><parent link="forearm_link"/><child link="camera_link"/>
    <origin xyz="0.05 0 0.2" rpy="0 0 0.3"/></joint>
</robot>
"#;

fn matrix(args: &[&str]) -> [[f64; 4]; 4] {
    let (code, out, err) = fkin(&[&["pose", "--format", "json"][..], args].concat());
    assert_eq!(code, 0, "{args:?}: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m = &v["frames"][0]["matrix"];
    std::array::from_fn(|i| std::array::from_fn(|j| m[i][j].as_f64().unwrap()))
}

fn mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

/// The inverse of a rigid transform.
fn rigid_inverse(a: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut r = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[j][i];
        }
        r[i][3] = -(0..3).map(|k| a[k][i] * a[k][3]).sum::<f64>();
    }
    r[3][3] = 1.0;
    r
}

fn largest_difference(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_urdf_robots_calibrated_urdf_keeps_its_names_and_gives_the_calibrated_poses() {
    let d = dir("named-urdf");
    let urdf = d.join("arm.urdf");
    std::fs::write(&urdf, NAMED_ARM).unwrap();
    let urdf = urdf.to_str().unwrap();
    let m = d.join("m.csv");
    let m = m.to_str().unwrap();
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--urdf",
        urdf,
        "--frame",
        "tool0",
        "--poses",
        "40",
        "--seed",
        "5",
        "-o",
        m,
    ]);
    assert_eq!(code, 0, "{err}");
    let (cal_urdf, cal_toml) = (d.join("cal.urdf"), d.join("cal.toml"));
    let (cal_urdf, cal_toml) = (cal_urdf.to_str().unwrap(), cal_toml.to_str().unwrap());
    let (code, _, err) = fkin(&[
        "calibrate",
        "--urdf",
        urdf,
        "--frame",
        "tool0",
        "--measurements",
        m,
        "-o",
        cal_urdf,
        "-o",
        cal_toml,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("names its links link0"), "{err}");
    let text = std::fs::read_to_string(cal_urdf).unwrap();
    // The input's names, its visual, and a comment on what changed.
    let names = |t: &str| -> Vec<String> {
        let doc = roxmltree::Document::parse(t).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("link") || n.has_tag_name("joint"))
            .filter_map(|n| n.attribute("name").map(String::from))
            .collect()
    };
    assert_eq!(names(&text), names(NAMED_ARM));
    assert!(text.contains("<box size=\"0.1 0.1 0.1\"/>"), "{text}");
    assert!(
        text.contains("fkin calibrate: the origins of shoulder_pan_joint"),
        "{text}"
    );
    assert!(
        text.contains("tool_fixed hold the calibrated geometry"),
        "{text}"
    );
    // The measured frame's poses are the calibrated chain's, up to the
    // base (the measurement frame's pose of the root), at any q.
    let qs = [
        "0,0,0,0,0,0",
        "0.4,-1.1,0.9,0.3,-0.7,1.2",
        "-2,0.5,-1.5,2.5,1,-0.2",
    ];
    let ours = |q: &str| matrix(&["--urdf", cal_urdf, "--frame", "tool0", "--q", q]);
    let poe = |q: &str| matrix(&["--poe", cal_toml, "--q", q]);
    let base = mul(&poe(qs[0]), &rigid_inverse(&ours(qs[0])));
    for q in &qs[1..] {
        let gap = largest_difference(&mul(&base, &ours(q)), &poe(q));
        assert!(gap < 1e-9, "q {q}: {gap:e}");
    }
    // That base is said, as a fixed joint's origin (it was nowhere in the
    // text report, and the URDF read millimetres off the measurements).
    let said = |key: &str| -> [f64; 3] {
        let at = err
            .find(&format!("{key} = \""))
            .unwrap_or_else(|| panic!("{err}"))
            + key.len()
            + 4;
        let v: Vec<f64> = err[at..]
            .split('"')
            .next()
            .unwrap()
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect();
        [v[0], v[1], v[2]]
    };
    let (t, [r, p, y]) = (said("xyz"), said("rpy"));
    let (cr, sr, cp, sp, cy, sy) = (r.cos(), r.sin(), p.cos(), p.sin(), y.cos(), y.sin());
    let noted = [
        [
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            t[0],
        ],
        [
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            t[1],
        ],
        [-sp, cp * sr, cp * cr, t[2]],
        [0.0, 0.0, 0.0, 1.0],
    ];
    assert!(largest_difference(&noted, &base) < 1e-5, "{err}");
    // The camera, off the chain, keeps its place on the forearm.
    let q = qs[1];
    let on_forearm = |file: &str| {
        let forearm = matrix(&["--urdf", file, "--frame", "forearm_link", "--q", q]);
        let camera = matrix(&["--urdf", file, "--frame", "camera_link", "--q", q]);
        mul(&rigid_inverse(&forearm), &camera)
    };
    assert!(largest_difference(&on_forearm(cal_urdf), &on_forearm(urdf)) < 1e-12);
    // The calibrated URDF, read as the nominal robot, is the fit: the
    // registration alone takes it to the fit's residual.
    let fit = |file: &str| {
        let (code, out, err) = fkin(&[
            "calibrate",
            "--urdf",
            file,
            "--frame",
            "tool0",
            "--measurements",
            m,
            "--format",
            "json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        (
            v["fit"]["registered"]["position_rms_m"].as_f64().unwrap(),
            v["fit"]["calibrated"]["position_rms_m"].as_f64().unwrap(),
        )
    };
    let (_, after) = fit(urdf);
    let (registered, _) = fit(cal_urdf);
    assert!(
        (registered - after).abs() < 1e-3 * after.max(1e-6),
        "{registered} against {after}"
    );
    // A joint's own child link measured: a URDF cannot put it at the
    // calibrated tool pose and keep the joint's axis through it; the URDF
    // is the chain's own, said.
    let (wm, wu) = (d.join("w.csv"), d.join("w.urdf"));
    let (wm, wu) = (wm.to_str().unwrap(), wu.to_str().unwrap());
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--urdf",
        urdf,
        "--frame",
        "wrist_3_link",
        "--poses",
        "40",
        "-o",
        wm,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = fkin(&[
        "calibrate",
        "--urdf",
        urdf,
        "--frame",
        "wrist_3_link",
        "--measurements",
        wm,
        "-o",
        wu,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("names its links link0 … link6, tool (the measured frame), not the input's: the measured frame 'wrist_3_link' is the child link of joint 'wrist_3_joint'"),
        "{err}"
    );
    assert!(std::fs::read_to_string(wu)
        .unwrap()
        .contains("<link name=\"link6\""));
}

#[test]
fn counts_read_as_every_count_does_1e3_and_zero_named() {
    // As --samples and --calls: 1e3 is a count, 0 is refused by name.
    let d = dir("counts");
    let m = d.join("m.csv");
    let v = d.join("v.csv");
    let (code, _, err) = fkin(&[
        "calibrate",
        "simulate",
        "--robot",
        "ur5",
        "--poses",
        "1e2",
        "--validation",
        "2e1",
        "--validation-out",
        v.to_str().unwrap(),
        "-o",
        m.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read_to_string(&v)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .count(),
        21
    );
    let (code, out, err) = fkin(&[
        "calibrate",
        "select",
        "--robot",
        "ur5",
        "--random",
        "1e3",
        "--select",
        "1e1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("chose 10 of 1000"), "{out}");
    for (opt, what) in [("--random", "candidates"), ("--select", "poses to choose")] {
        let mut args = vec![
            "calibrate",
            "select",
            "--robot",
            "ur5",
            "--random",
            "50",
            "--select",
            "5",
        ];
        let i = args.iter().position(|a| *a == opt).unwrap();
        args[i + 1] = "0";
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains(&format!("at least 1 is needed ({what})")),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}
