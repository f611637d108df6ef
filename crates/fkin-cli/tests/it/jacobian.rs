//! `fkin jacobian`: schema, agreement with differences of FK, errors.

#![allow(clippy::unwrap_used)]

use crate::pose::fkin;

#[test]
fn jacobian_json_has_the_documented_keys_and_matches_differences_of_fk() {
    let q = [0.1, -0.4, 0.3, -1.9, 0.2, 1.5, 0.6];
    let qs: Vec<String> = q.iter().map(|v| v.to_string()).collect();
    let (code, out, err) = fkin(&[
        "jacobian",
        "--robot",
        "panda",
        "--q",
        &qs.join(","),
        "--reference",
        "aligned",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    let mut sorted = keys.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        [
            "columns",
            "condition_number",
            "frame",
            "manipulability",
            "matrix",
            "q",
            "reference",
            "robot",
            "rows"
        ]
    );
    // Keys appear in the documented order in the text.
    let pos: Vec<usize> = [
        "\"robot\"",
        "\"frame\"",
        "\"reference\"",
        "\"rows\"",
        "\"columns\"",
        "\"q\"",
        "\"matrix\"",
    ]
    .iter()
    .map(|k| out.find(k).unwrap())
    .collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{out}");
    assert_eq!(v["reference"], "aligned");
    assert_eq!(v["rows"], "linear-angular");
    // Each column's variable, as the text output labels them.
    let names: Vec<&str> = v["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(names, ["q1", "q2", "q3", "q4", "q5", "q6", "q7"]);
    assert_eq!(v["frame"], "tool");
    let m = v["matrix"].as_array().unwrap();
    assert_eq!(m.len(), 6);
    // Linear rows of the aligned Jacobian = d(position)/dq, by central differences.
    let model = fkin::robots::by_name("panda").unwrap();
    let tip = model.end_effector();
    let h = 1e-6;
    for k in 0..7 {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[k] += h;
        qm[k] -= h;
        let pp = fkin::model::frame_pose(&model, &qp, tip)
            .unwrap()
            .translation;
        let pm = fkin::model::frame_pose(&model, &qm, tip)
            .unwrap()
            .translation;
        for r in 0..3 {
            let num = (pp[r] - pm[r]) / (2.0 * h);
            let got = m[r][k].as_f64().unwrap();
            assert!((got - num).abs() < 1e-7, "row {r} col {k}: {got} vs {num}");
        }
    }
}

#[test]
fn jacobian_text_names_the_reference_and_reports_manipulability() {
    let (code, out, err) = fkin(&[
        "jacobian",
        "--robot",
        "ur5",
        "--q",
        "0.1,0.2,0.3,0.4,0.5,0.6",
        "--reference",
        "body",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("reference body"), "{out}");
    assert!(out.contains("LOCAL"), "{out}");
    assert!(out.contains("[linear; angular]"), "{out}");
    assert!(out.contains("manipulability"), "{out}");
    assert!(out.contains("condition number"), "{out}");
    assert_eq!(
        out.lines()
            .filter(|l| l.trim_start().starts_with(['v', 'ω']))
            .count(),
        6
    );
    // At a wrist singularity the condition number of all six rows is
    // reported as undefined in words: no "inf" with exit 0.
    let (code, out, _) = fkin(&[
        "jacobian",
        "--q",
        "0.1,-0.5,0.8,0.2,0,-0.3",
        "--axes",
        "all",
    ]);
    assert_eq!(code, 0);
    assert!(
        out.contains("none, the Jacobian is singular to double precision"),
        "{out}"
    );
    assert!(!out.contains("inf"), "{out}");
}

#[test]
fn jacobian_degrees_equal_radians() {
    let (_, a, _) = fkin(&[
        "jacobian",
        "--q",
        "10,20,30,40,50,60",
        "--deg",
        "--format",
        "json",
    ]);
    let q: Vec<String> = [10.0f64, 20.0, 30.0, 40.0, 50.0, 60.0]
        .iter()
        .map(|d| d.to_radians().to_string())
        .collect();
    let (_, b, _) = fkin(&["jacobian", "--q", &q.join(","), "--format", "json"]);
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(&a).unwrap(),
        serde_json::from_str(&b).unwrap(),
    );
    assert_eq!(a["matrix"], b["matrix"]);
}

#[test]
fn jacobian_errors_exit_2() {
    let (code, _, err) = fkin(&["jacobian", "--frame", "nope"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("no frame 'nope'") && err.contains("link6"),
        "{err}"
    );
    let (code, _, err) = fkin(&["jacobian", "--q", "1,2"]);
    assert_eq!(code, 2);
    assert!(err.contains("6 joint variables"), "{err}");
}

fn manipulability(args: &[&str]) -> (f64, String) {
    let mut all = vec!["jacobian", "--format", "json"];
    all.extend(args.iter());
    let (code, out, err) = fkin(&all);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    (
        v["manipulability"]["value"].as_f64().unwrap(),
        v["manipulability"]["axes"].as_str().unwrap().to_string(),
    )
}

#[test]
fn planar2_manipulability_is_zero_stretched_and_folded() {
    // Default: the translation rows, l1·l2·|sin q2| with l1 = 1, l2 = 0.5.
    for (q2, expect) in [(0.0f64, 0.0), (90.0, 0.5), (180.0, 0.0), (30.0, 0.25)] {
        let q = format!("0.3,{q2}");
        let (w, axes) = manipulability(&["--robot", "planar2", "--q", &q, "--deg"]);
        assert_eq!(axes, "trans");
        assert!((w - expect).abs() < 1e-12, "q2 = {q2}°: {w}");
    }
    let (code, out, _) = fkin(&["jacobian", "--robot", "planar2", "--q", "0,90", "--deg"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("manipulability (--axes trans) = 0.5")
            && out.contains("product of the singular values of the translation rows, √det(Jᵀ·J): 2 columns < 3 rows"),
        "{out}"
    );
    // The columns are per radian, whatever unit q is shown in.
    assert!(
        out.contains("per radian for angles, though q is shown in degrees"),
        "{out}"
    );
}

#[test]
fn puma_manipulability_is_zero_at_the_wrist_singularity_in_every_reference() {
    for reference in ["space", "body", "aligned"] {
        let (w, _) = manipulability(&[
            "--q",
            "0.1,-0.5,0.8,0.2,0,-0.3",
            "--axes",
            "all",
            "--reference",
            reference,
        ]);
        assert!(w < 1e-12, "{reference}: {w}");
        let (w, _) = manipulability(&[
            "--q",
            "0.1,-0.5,0.8,0.2,0.4,-0.3",
            "--axes",
            "all",
            "--reference",
            reference,
        ]);
        assert!(w > 1e-3, "{reference}: {w}");
    }
    // The translation rows at q5 = 0 are not singular.
    let (w, _) = manipulability(&["--q", "0.1,-0.5,0.8,0.2,0,-0.3"]);
    assert!(w > 1e-3, "{w}");
}

#[test]
fn an_overflowing_manipulability_is_an_error_naming_the_joint_not_nan() {
    for (q, axes) in [
        ("0.3,0.5,1e200,0,0,0", "trans"),
        ("0.3,0.5,1e160,0,0,0", "all"),
    ] {
        for format in ["text", "json"] {
            let (code, out, err) = fkin(&[
                "jacobian", "--robot", "stanford", "--q", q, "--axes", axes, "--format", format,
            ]);
            assert_eq!(code, 2, "{q} {axes} {format}: {out}");
            assert!(!out.contains("NaN") && !out.contains("null"), "{out}");
            assert!(
                err.contains("fkin: error: the manipulability")
                    && err.contains("joint 'q3' = 1e")
                    && err.contains("give joint values of a physical size"),
                "{err}"
            );
        }
    }
}

#[test]
fn an_overflow_from_a_nearly_zero_quaternion_names_it_not_the_lengths() {
    // Normalised, the quaternion is a rotation like any other (pose takes
    // it with a warning); the Jacobian's quaternion columns grow as 1/norm
    // (at 1e-300 they are 1e300, finite, and the warning says why; at
    // 1e-320 they overflow).
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/all_joint_types.urdf"
    );
    let (code, _, err) = fkin(&[
        "jacobian",
        "--urdf",
        urdf,
        "--q",
        "0,0,0,1e-320,0,0,0,0,0,0,0,0,0,0,0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("joint 'float' has a quaternion of norm 1e-320"),
        "{err}"
    );
    assert!(!err.contains("lengths are too large"), "{err}");
}

#[test]
fn the_manipulability_is_the_velocity_columns_whatever_columns_are_printed() {
    // A floating base's quaternion columns would make it depend on how the
    // rotation is written; Python's `manipulability` takes the same.
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/all_joint_types.urdf"
    );
    let q = "0.1,-0.2,0.3,0.5,0.5,0.5,0.5,0.4,0.2,-0.3,0.5,0.1,0.2,0.3,0.4";
    let run = |columns: &str, axes: &str| {
        let (code, out, err) = fkin(&[
            "jacobian",
            "--urdf",
            urdf,
            "--q",
            q,
            "--columns",
            columns,
            "--axes",
            axes,
            "--format",
            "json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        (
            v["columns"].as_array().unwrap().len(),
            v["manipulability"]["value"].as_f64().unwrap(),
            v["manipulability"]["definition"]
                .as_str()
                .unwrap()
                .to_string(),
        )
    };
    for axes in ["trans", "rot", "all"] {
        let (nq, m_q, def_q) = run("configuration", axes);
        let (nv, m_v, def_v) = run("velocity", axes);
        assert!(nq > nv, "{nq} {nv}");
        assert!(
            m_v > 0.0 && (m_q - m_v).abs() <= 1e-12 * m_v,
            "{axes}: {m_q} vs {m_v}"
        );
        assert!(
            def_q.ends_with("on the velocity columns (one per degree of freedom)"),
            "{def_q}"
        );
        assert!(!def_v.contains("velocity columns"), "{def_v}");
    }
}
