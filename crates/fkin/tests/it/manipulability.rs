//! Yoshikawa's manipulability: the planar 2R arm's closed form, the Puma's
//! wrist singularity, and Robotics Toolbox's `manipulability` on its Puma 560
//! (numbers in data/rtb_puma560_manipulability.csv, written by
//! scripts/rtb_manipulability.py).

use fkin::jacobian::{manipulability, Part};
use fkin::robots;

#[test]
fn planar2_translation_measure_is_l1_l2_sin_q2() {
    let model = robots::by_name("planar2").unwrap();
    let ee = model.end_effector();
    for deg in [0.0f64, 30.0, 90.0, 135.0, 180.0, -60.0] {
        let q2 = deg.to_radians();
        let w = manipulability(&model, &[0.4, q2], ee, Part::Linear).unwrap();
        let expect = 1.0 * 0.5 * q2.sin().abs();
        assert!((w - expect).abs() < 1e-12, "q2 = {deg}°: {w} vs {expect}");
    }
    // Stretched and folded: zero, the textbook singularities.
    for q2 in [0.0, std::f64::consts::PI] {
        assert!(manipulability(&model, &[0.0, q2], ee, Part::Linear).unwrap() < 1e-12);
    }
}

#[test]
fn puma_wrist_singularity_is_zero() {
    for name in ["puma560", "puma560-sdh"] {
        let model = robots::by_name(name).unwrap();
        let ee = model.end_effector();
        let q = [0.3, -0.6, 0.9, 0.4, 0.0, -0.2];
        let w = manipulability(&model, &q, ee, Part::All).unwrap();
        assert!(w < 1e-12, "{name}: {w}");
        let away =
            manipulability(&model, &[0.3, -0.6, 0.9, 0.4, 0.5, -0.2], ee, Part::All).unwrap();
        assert!(away > 1e-3, "{name}: {away}");
    }
}

#[test]
fn puma560_matches_robotics_toolbox() {
    let text = include_str!("data/rtb_puma560_manipulability.csv");
    let model = robots::by_name("puma560-sdh").unwrap();
    let ee = model.end_effector();
    let mut rows = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), 12, "{line}");
        let q = &v[0..6];
        // The same robot: the toolbox's end position.
        let t = fkin::model::frame_pose(&model, q, ee).unwrap();
        for k in 0..3 {
            assert!(
                (t.translation[k] - v[6 + k]).abs() < 1e-9,
                "{line}: {:?}",
                t.translation
            );
        }
        for (part, expect) in [
            (Part::All, v[9]),
            (Part::Linear, v[10]),
            (Part::Angular, v[11]),
        ] {
            let w = manipulability(&model, q, ee, part).unwrap();
            assert!(
                (w - expect).abs() <= 1e-9 * expect.abs().max(1e-3),
                "{part:?} at {q:?}: fkin {w} vs toolbox {expect}"
            );
        }
        rows += 1;
    }
    assert_eq!(rows, 21);
}

#[test]
fn huge_joint_values_give_an_error_or_a_finite_measure_never_nan() {
    use fkin::jacobian::{compute_frame_jacobian, Jacobian, JacobianError, Reference};
    let model = robots::by_name("stanford").unwrap();
    let ee = model.end_effector();
    // A prismatic value of 1e200 m: the lever arms are finite, their
    // squares are not, and the product of singular values overflows.
    for (d3, part) in [(1e200, Part::Linear), (1e160, Part::All)] {
        let q = [0.3, 0.5, d3, 0.0, 0.0, 0.0];
        let e = manipulability(&model, &q, ee, part).unwrap_err();
        assert!(
            matches!(&e, JacobianError::NonFinite { culprit: Some((name, v)), .. }
                if name == "q3" && *v == d3),
            "{e:?}"
        );
        assert!(e.to_string().contains("joint 'q3' = "), "{e}");
    }
    // At 1e100 the measure is finite, and the singular values are too.
    let q = [0.3, 0.5, 1e100, 0.0, 0.0, 0.0];
    let w = manipulability(&model, &q, ee, Part::Linear).unwrap();
    assert!(w.is_finite() && w > 0.0, "{w}");
    let mut data = fkin::Data::new(&model);
    let mut jac = Jacobian::new(&model, Reference::Aligned);
    compute_frame_jacobian(&model, &mut data, &q, ee, &mut jac).unwrap();
    let s = jac.singular_values(Part::All);
    assert!(s.iter().all(|v| v.is_finite()), "{s:?}");
    assert!((s[0] / 1e100 - 1.0).abs() < 0.5, "{s:?}");
}
