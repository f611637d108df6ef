//! The DH-convention detector on Craig's Puma, UR5 and Panda.

#![allow(clippy::unwrap_used)]

use fkin::detect::{detect, samples_from, DetectOptions, Detection, Sample};
use fkin::dh::{Convention, DhTable};
use fkin::math::Transform;

fn against(table: &DhTable, truth: &DhTable) -> Detection {
    let samples = samples_from(table, 12, 3, |q| {
        truth.forward_kinematics(q).map(|f| *f.last().unwrap())
    })
    .unwrap();
    let d = detect(table, &samples, &DetectOptions::default()).unwrap();
    println!("{} vs {}:\n{d}", table.name, truth.name);
    d
}

fn relabel(mut t: DhTable, c: Convention) -> DhTable {
    t.convention = c;
    t
}

#[test]
fn correct_tables_are_confirmed_as_labelled() {
    for name in ["puma560", "ur5", "panda", "stanford"] {
        let t = fkin::robots::dh(name).unwrap();
        let d = against(&t, &t);
        assert!(d.explained());
        assert_eq!(d.best.reading.changes(t.convention), 0, "{name}: {d}");
        assert!(d.to_string().contains("as labelled"));
    }
}

#[test]
fn panda_modified_table_labelled_standard_is_detected_as_modified() {
    let truth = fkin::robots::panda();
    let d = against(&relabel(truth.clone(), Convention::Standard), &truth);
    assert!(d.as_labelled.score() > 1e-2, "{d}");
    assert_eq!(d.best.reading.convention, Convention::Modified, "{d}");
    assert_eq!(d.best.reading.changes(Convention::Standard), 1, "{d}");
}

#[test]
fn ur5_standard_table_labelled_modified_is_detected_as_standard() {
    let truth = fkin::robots::ur5();
    let d = against(&relabel(truth.clone(), Convention::Modified), &truth);
    assert_eq!(d.best.reading.convention, Convention::Standard, "{d}");
    assert_eq!(d.best.reading.changes(Convention::Modified), 1, "{d}");
}

#[test]
fn ur5_with_a_and_d_swapped_is_detected() {
    let truth = fkin::robots::ur5();
    let mut bad = truth.clone();
    for r in &mut bad.rows {
        std::mem::swap(&mut r.a, &mut r.d);
    }
    let d = against(&bad, &truth);
    assert!(
        d.best.reading.swap_a_d && d.best.reading.changes(Convention::Standard) == 1,
        "{d}"
    );
}

#[test]
fn panda_degrees_read_as_radians_is_detected() {
    let truth = fkin::robots::panda();
    let mut bad = truth.clone();
    for r in &mut bad.rows {
        r.alpha = r.alpha.to_degrees();
        r.theta = r.theta.to_degrees();
    }
    let d = against(&bad, &truth);
    assert!(
        d.best.reading.degrees && d.best.reading.changes(Convention::Modified) == 1,
        "{d}"
    );
}

#[test]
fn panda_alpha_shifted_by_a_row_is_detected() {
    let truth = fkin::robots::panda();
    let mut bad = truth.clone();
    // Each row's a, α written one row too high (α_{i} where α_{i−1} belongs).
    let n = bad.rows.len();
    for i in 0..n {
        let (a, al) = if i + 1 < n {
            (truth.rows[i + 1].a, truth.rows[i + 1].alpha)
        } else {
            (0.0, 0.0)
        };
        bad.rows[i].a = a;
        bad.rows[i].alpha = al;
    }
    let d = against(&bad, &truth);
    // Modified numbers moved up a row are a standard table: both readings
    // fit, and the report says they are the same thing.
    assert!(
        d.fits
            .iter()
            .any(|c| c.reading.shift == -1 && c.reading.convention == Convention::Modified),
        "{d}"
    );
    assert_eq!(d.best.reading.convention, Convention::Standard, "{d}");
    assert!(
        d.to_string().contains("differ by exactly that shift"),
        "{d}"
    );
}

#[test]
fn ur5_missing_base_and_tool_offsets_are_fitted() {
    let truth = {
        let mut t = fkin::robots::ur5();
        t.base = Transform::from_xyz_rpy([0.1, -0.2, 0.8], [0.0, 0.0, 0.7]);
        t.tool = Some(Transform::from_xyz_rpy([0.0, 0.0, 0.15], [0.3, 0.0, 0.0]));
        t
    };
    let d = against(&fkin::robots::ur5(), &truth);
    assert!(
        d.best.reading.fitted && d.best.reading.changes(Convention::Standard) == 1,
        "{d}"
    );
    assert!(d.best.table.base.max_abs_diff(&truth.base) < 1e-9);
    assert!(
        d.best
            .table
            .tool
            .unwrap()
            .max_abs_diff(&truth.tool.unwrap())
            < 1e-9
    );
}

/// REFERENCES.md: with equal numbers, Robotics Toolbox's Puma is
/// `Tz(0.67183) · Rx(π) · T_craig(−q1, q2, …, q6)`.
#[test]
fn craig_puma_vs_robotics_toolbox_form_with_equal_numbers() {
    let seed = fkin::robots::puma560();
    let rtb = |q: &[f64]| {
        let mut q = q.to_vec();
        q[0] = -q[0];
        seed.forward_kinematics(&q).map(|f| {
            Transform::trans_z(0.67183)
                * Transform::rot_x(std::f64::consts::PI)
                * *f.last().unwrap()
        })
    };
    let samples = samples_from(&seed, 12, 4, rtb).unwrap();
    let d = detect(&seed, &samples, &DetectOptions::default()).unwrap();
    println!("{d}");
    let r = &d.best.reading;
    assert_eq!(r.convention, Convention::Modified, "{d}");
    assert_eq!(r.flipped, vec![0], "{d}");
    assert!(r.fitted, "{d}");
    let expect = Transform::trans_z(0.67183) * Transform::rot_x(std::f64::consts::PI);
    assert!(
        d.best.table.base.max_abs_diff(&expect) < 1e-9,
        "{:?}",
        d.best.table.base
    );
}

/// The Toolbox's own numbers differ (d3 = 0.15005, d4 = 0.4318): no reading
/// explains them exactly, and the report says how much remains.
#[test]
fn craig_puma_vs_robotics_toolbox_puma_says_what_remains() {
    let d = against(&fkin::robots::puma560(), &fkin::robots::puma560_sdh());
    assert!(!d.explained(), "{d}");
    assert!(d.best.score() < 0.01 && d.best.score() > 1e-4, "{d}");
    assert!(d.to_string().contains("remain"), "{d}");
    // Reading the Toolbox's standard numbers as modified fails; the detector
    // says standard.
    let sdh = fkin::robots::puma560_sdh();
    let d = against(&relabel(sdh.clone(), Convention::Modified), &sdh);
    assert!(d.as_labelled.score() > 1e-2);
    assert_eq!(d.best.reading.convention, Convention::Standard, "{d}");
}

#[test]
fn a_single_datasheet_position_identifies_the_convention() {
    let truth = fkin::robots::panda();
    let q = vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let p = *truth.forward_kinematics(&q).unwrap().last().unwrap();
    let s = vec![Sample {
        q,
        pose: p,
        orientation: false,
    }];
    let d = detect(
        &relabel(truth, Convention::Standard),
        &s,
        &DetectOptions::default(),
    )
    .unwrap();
    assert!(!d.fit_possible);
    assert_eq!(d.best.reading.convention, Convention::Modified, "{d}");
}

#[test]
fn wrong_lengths_are_errors() {
    let t = fkin::robots::ur5();
    let s = vec![Sample {
        q: vec![0.0; 5],
        pose: Transform::IDENTITY,
        orientation: true,
    }];
    assert!(detect(&t, &s, &DetectOptions::default())
        .unwrap_err()
        .to_string()
        .contains("5 values"));
    assert!(detect(&t, &[], &DetectOptions::default()).is_err());
}

/// Robotics Toolbox issue #290: the UR5 DH table and the UR5 URDF "disagree".
/// Against a model written like the URDF, the detector explains it: the
/// table is right, the frames differ by a constant base and tool.
#[test]
fn ur5_dh_vs_urdf_like_model_differs_by_base_and_tool_only() {
    let model = crate::dh_extract::ur5_urdf_like();
    let (base, tip) = (
        model.frame_id("base").unwrap(),
        model.frame_id("tool").unwrap(),
    );
    let table = fkin::robots::ur5();
    let samples = fkin::detect::samples_from_model(&table, &model, base, tip, 12, 8).unwrap();
    let d = detect(&table, &samples, &DetectOptions::default()).unwrap();
    println!("{d}");
    assert!(d.as_labelled.score() > 1e-2, "{d}");
    let r = &d.best.reading;
    assert!(r.fitted && r.changes(Convention::Standard) == 1, "{d}");
    // The fitted base is the URDF's base_link → base turn, Rz(π).
    let rz = Transform::rot_z(std::f64::consts::PI);
    assert!(
        d.best.table.base.max_abs_diff(&rz.inverse()) < 1e-6,
        "{:?}",
        d.best.table.base
    );
}
