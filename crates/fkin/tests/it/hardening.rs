//! Regression tests for inputs that once crashed, truncated silently or
//! gave non-finite numbers with success: every misuse of the library API is
//! a typed error, and every overflow names its joint.

use fkin::dh::{Convention, DhRow, DhTable};
use fkin::jacobian::{compute_frame_jacobian, frame_jacobian, Jacobian, JacobianError, Reference};
use fkin::math::{Quaternion, Rotation, Transform};
use fkin::model::{
    forward_kinematics_chain, forward_kinematics_reference, frame_pose, ConfigurationError,
    JointSpec, JointType, MimicSpec, ModelBuilder, ModelError,
};
use fkin::poe::{PoeChain, PoeError};
use fkin::{forward_kinematics, forward_kinematics_frames, random, robots, Data, FkError};
use fkin::{FrameId, JointId, Model};

fn rev_z(name: &str, origin: Transform) -> JointSpec {
    JointSpec::new(
        name,
        JointType::Revolute {
            axis: [0.0, 0.0, 1.0],
        },
        origin,
    )
}

fn prism_x(name: &str) -> JointSpec {
    JointSpec::new(
        name,
        JointType::Prismatic {
            axis: [1.0, 0.0, 0.0],
        },
        Transform::IDENTITY,
    )
}

fn two_row_planar() -> DhTable {
    DhTable::new(
        "p2",
        Convention::Standard,
        vec![
            DhRow::revolute(1.0, 0.0, 0.0, 0.0),
            DhRow::revolute(1.0, 0.0, 0.0, 0.0),
        ],
    )
}

// ---- non-finite results -------------------------------------------------

#[test]
fn regression_dh_a_1e308_is_an_error_naming_the_joint_not_inf_in_the_matrix() {
    let mut t = two_row_planar();
    t.rows[1].a = 1e308;
    // The table's own FK composes 1e308 with 1 m: finite; two such rows overflow.
    t.rows[0].a = 1e308;
    let e = t.forward_kinematics(&[0.0, 0.0]).unwrap_err();
    assert_eq!(e, FkError::NonFiniteResult { joint: "q2".into() });
    // The model refuses constants that could overflow any product.
    match t.to_model() {
        Err(ModelError::TooLarge { value, .. }) => assert_eq!(value, 1e308),
        other => panic!("expected TooLarge, got {other:?}"),
    }
}

#[test]
fn regression_two_mimic_multipliers_of_1e200_are_an_error_not_a_nan_rotation() {
    let mut b = ModelBuilder::new("m", "base");
    let l1 = b
        .add_body(b.root(), rev_z("j1", Transform::IDENTITY), "l1")
        .unwrap();
    let mut j2 = rev_z("j2", Transform::IDENTITY);
    j2.mimic = Some(MimicSpec {
        master: "j1".into(),
        multiplier: 1e200,
        offset: 0.0,
    });
    let l2 = b.add_body(l1, j2, "l2").unwrap();
    let mut j3 = rev_z("j3", Transform::IDENTITY);
    j3.mimic = Some(MimicSpec {
        master: "j2".into(),
        multiplier: 1e200,
        offset: 0.0,
    });
    b.add_body(l2, j3, "l3").unwrap();
    let e = b.compile().unwrap_err();
    assert_eq!(
        e,
        ModelError::MimicOverflow {
            joint: "j3".into(),
            free: "j1".into()
        }
    );
    assert!(e.to_string().contains("j3"), "{e}");
}

#[test]
fn regression_mimic_value_overflowing_at_run_time_is_an_error_naming_the_joint() {
    // One multiplier of 1e200 compiles; q = 1e200 makes the value 1e400.
    let mut b = ModelBuilder::new("m", "base");
    let l1 = b
        .add_body(b.root(), rev_z("j1", Transform::IDENTITY), "l1")
        .unwrap();
    let mut j2 = rev_z("j2", Transform::trans_x(1.0));
    j2.mimic = Some(MimicSpec {
        master: "j1".into(),
        multiplier: 1e200,
        offset: 0.0,
    });
    b.add_body(l1, j2, "l2").unwrap();
    let m = b.compile().unwrap();
    let mut d = Data::new(&m);
    let want = FkError::NonFiniteResult { joint: "j2".into() };
    assert_eq!(forward_kinematics(&m, &mut d, &[1e200]), Err(want.clone()));
    assert_eq!(
        forward_kinematics_reference(&m, &mut d, &[1e200]),
        Err(want)
    );
    // Small values of the same model are fine, and agree with the reference.
    forward_kinematics_frames(&m, &mut d, &[1e-201]).unwrap();
}

#[test]
fn regression_two_fixed_joints_at_1e308_are_an_error_naming_the_joint() {
    let mut b = ModelBuilder::new("f", "base");
    let far = Transform::trans_x(1e308);
    let l1 = b
        .add_body(b.root(), JointSpec::new("a", JointType::Fixed, far), "l1")
        .unwrap();
    b.add_body(l1, JointSpec::new("b", JointType::Fixed, far), "l2")
        .unwrap();
    match b.compile() {
        Err(ModelError::TooLarge { name, .. }) => assert_eq!(name, "a"),
        other => panic!("expected TooLarge, got {other:?}"),
    }
    // Each allowed alone (0.6e150 m), composed beyond the bound at the second.
    let mut b = ModelBuilder::new("f", "base");
    let mut parent = b.root();
    for k in 0..3 {
        let j = JointSpec::new(
            format!("f{k}"),
            JointType::Fixed,
            Transform::trans_x(0.6e150),
        );
        parent = b.add_body(parent, j, format!("l{k}")).unwrap();
    }
    match b.compile() {
        Err(ModelError::TooLarge { name, value, .. }) => {
            assert_eq!(name, "f1");
            assert!(value > 1e150, "{value}");
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
}

#[test]
fn regression_prismatic_values_that_overflow_name_the_joint_in_both_evaluators() {
    let mut b = ModelBuilder::new("p", "base");
    let l1 = b.add_body(b.root(), prism_x("s1"), "l1").unwrap();
    b.add_body(l1, prism_x("s2"), "l2").unwrap();
    let m = b.compile().unwrap();
    let mut d = Data::new(&m);
    // Each finite, together beyond what frames on them could compose.
    let q = [0.9e300, 0.9e300];
    let want = Err(FkError::NonFiniteResult { joint: "s2".into() });
    assert_eq!(forward_kinematics(&m, &mut d, &q), want);
    assert_eq!(forward_kinematics_reference(&m, &mut d, &q), want);
    let tip = m.frame_id("l2").unwrap();
    assert_eq!(frame_pose(&m, &q, tip), want.map(|()| Transform::IDENTITY));
    // A pose that failed is not current for Jacobians.
    let mut jac = Jacobian::new(&m, Reference::Aligned);
    assert!(matches!(
        frame_jacobian(&m, &d, &q, tip, &mut jac),
        Err(JacobianError::StaleData { .. })
    ));
}

#[test]
fn regression_floating_quaternion_of_1e200_is_normalised_like_the_reference() {
    let mut b = ModelBuilder::new("fb", "world");
    b.add_body(
        b.root(),
        JointSpec::new("root", JointType::Floating, Transform::IDENTITY),
        "torso",
    )
    .unwrap();
    let m = b.compile().unwrap();
    let torso = m.frame_id("torso").unwrap();
    let quarter = Rotation::rot_z(std::f64::consts::FRAC_PI_2);
    for scale in [1e200, 1.0, 1e-200, 1e-310] {
        // (qx qy qz qw) = s · (0 0 1 1): a quarter turn about z.
        let q = [0.5, 0.0, 0.0, 0.0, 0.0, scale, scale];
        let mut fast = Data::new(&m);
        forward_kinematics_frames(&m, &mut fast, &q).unwrap();
        let mut slow = Data::new(&m);
        forward_kinematics_reference(&m, &mut slow, &q).unwrap();
        let want = Transform::new(quarter, [0.5, 0.0, 0.0]);
        for d in [&fast, &slow] {
            let got = d.frame(torso).unwrap();
            assert!(got.max_abs_diff(&want) < 1e-15, "scale {scale:e}: {got:?}");
        }
    }
    // Unusable quaternions are the same typed error on both paths.
    let zero = [0.0; 7];
    let want = Err(FkError::ZeroQuaternion("root".into()));
    assert_eq!(forward_kinematics(&m, &mut Data::new(&m), &zero), want);
    assert_eq!(
        forward_kinematics_reference(&m, &mut Data::new(&m), &zero),
        want
    );
    let q = Quaternion {
        w: 1e200,
        x: 0.0,
        y: 0.0,
        z: 1e200,
    };
    assert!((q.norm() - 2f64.sqrt() * 1e200).abs() < 1e185);
}

#[test]
fn regression_huge_and_tiny_axes_are_directions_not_zero_length() {
    for axis in [[1e308, 1e308, 1e308], [0.0, 0.0, 1e-300]] {
        let mut b = ModelBuilder::new("a", "base");
        let j = JointSpec::new("j", JointType::Revolute { axis }, Transform::IDENTITY);
        b.add_body(b.root(), j, "l").unwrap();
        let m = b.compile().unwrap();
        let tip = m.frame_id("l").unwrap();
        let t = frame_pose(&m, &[0.3], tip).unwrap();
        let n = fkin::math::direction(axis).unwrap();
        let want = Rotation::from_axis_angle(n, 0.3);
        assert!(
            Transform::from_rotation(want).max_abs_diff(&t) < 1e-15,
            "{axis:?}"
        );
    }
    assert_eq!(fkin::math::direction([0.0; 3]), None);
    assert_eq!(fkin::math::direction([f64::NAN, 0.0, 1.0]), None);
}

#[test]
fn regression_limits_of_1e308_sample_finite_values() {
    let mut b = ModelBuilder::new("l", "base");
    let j = prism_x("s").with_limits(-1e308, 1e308);
    b.add_body(b.root(), j, "l").unwrap();
    let m = b.compile().unwrap();
    for q in random::configurations(&m, 64, 1) {
        assert!(q[0].is_finite() && q[0].abs() <= 1e308, "{q:?}");
    }
}

#[test]
fn regression_infinite_equal_limits_and_nan_limits_are_errors_with_a_reason() {
    for (lo, hi, says) in [
        (f64::INFINITY, f64::INFINITY, "no finite value"),
        (f64::NAN, 1.0, "NaN"),
        (1.0, -1.0, "swap"),
    ] {
        let mut b = ModelBuilder::new("l", "base");
        b.add_body(b.root(), prism_x("s").with_limits(lo, hi), "l")
            .unwrap();
        let e = b.compile().unwrap_err();
        assert!(matches!(e, ModelError::BadLimits { .. }), "{e:?}");
        assert!(e.to_string().contains(says), "{e}");
    }
    // Limits on a continuous joint are ignored, as URDF says, not judged.
    let mut b = ModelBuilder::new("c", "base");
    let mut j = JointSpec::new(
        "c",
        JointType::Continuous {
            axis: [0.0, 0.0, 1.0],
        },
        Transform::IDENTITY,
    );
    j = j.with_limits(1.0, -1.0);
    b.add_body(b.root(), j, "l").unwrap();
    let m = b.compile().unwrap();
    assert_eq!(m.variables()[0].lower, f64::NEG_INFINITY);
}

// ---- bad ids and lengths ------------------------------------------------

fn puma() -> Model {
    robots::by_name("puma560").unwrap()
}

#[test]
fn regression_configuration_from_names_with_an_empty_base_is_an_error() {
    let m = puma();
    let e = m.configuration_from_names(&[], [("q1", 0.1)]).unwrap_err();
    assert_eq!(
        e,
        ConfigurationError::Length {
            expected: 6,
            got: 0
        }
    );
    let e = m
        .configuration_from_names(&m.neutral(), [("elbow", 0.1)])
        .unwrap_err();
    assert!(matches!(e, ConfigurationError::Unknown { ref name, .. } if name == "elbow"));
}

#[cfg(feature = "urdf")]
#[test]
fn a_urdf_fixed_joint_given_a_value_is_named_as_fixed() {
    // A URDF's fixed joint is folded into a frame, and named as fixed.
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="weld" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    let m = fkin::urdf::load_model(urdf, "r.urdf", &Default::default()).unwrap();
    let e = m
        .configuration_from_names(&m.neutral(), [("weld", 0.1)])
        .unwrap_err();
    assert_eq!(
        e,
        ConfigurationError::Fixed {
            name: "weld".into()
        }
    );
    assert_eq!(e.to_string(), "'weld' is a fixed joint: it takes no value");
}

#[test]
fn regression_frame_and_joint_ids_beyond_the_model_are_errors() {
    let m = puma();
    let mut d = Data::new(&m);
    forward_kinematics_frames(&m, &mut d, &[0.0; 6]).unwrap();
    let n = m.frames().len();
    let bad = FrameId(999);
    let unknown = FkError::UnknownFrame {
        frame: 999,
        count: n,
    };
    assert_eq!(d.frame(bad), Err(unknown.clone()));
    assert_eq!(m.frame(bad).map(|_| ()), Err(unknown.clone()));
    assert_eq!(frame_pose(&m, &[0.0; 6], bad), Err(unknown));
    let unknown_joint = FkError::UnknownJoint {
        joint: 999,
        count: m.joints().len(),
    };
    assert_eq!(m.support(JointId(999)), Err(unknown_joint.clone()));
    assert_eq!(d.joint(JointId(999)), Err(unknown_joint.clone()));
    assert_eq!(
        forward_kinematics_chain(&m, &mut d, &[0.0; 6], JointId(999)),
        Err(unknown_joint)
    );
    assert_eq!(m.joint_axis_in_world(&d, JointId(999)), None);
    assert_eq!(
        PoeChain::from_model(&m, bad),
        Err(PoeError::UnknownFrame {
            frame: 999,
            count: n
        })
    );
}

#[test]
fn regression_wrong_length_q_is_an_error_not_a_truncated_answer() {
    // DhTable::forward_kinematics once returned 2 frames for q = [0.3].
    let t = two_row_planar();
    let short = FkError::ConfigurationLength {
        expected: 2,
        got: 1,
    };
    assert_eq!(t.forward_kinematics(&[0.3]), Err(short.clone()));
    assert_eq!(t.forward_kinematics(&[0.3, 0.1]).unwrap().len(), 3);
    assert!(t.link_transform(5, 0.0).is_err());
    let m = t.to_model().unwrap();
    let tip = m.end_effector();
    let chain = PoeChain::from_model(&m, tip).unwrap();
    assert_eq!(chain.fk_space(&[0.3]), Err(short.clone()));
    assert_eq!(
        chain.fk_body(&[0.3, 0.1, 0.2]).map(|_| ()),
        Err(FkError::ConfigurationLength {
            expected: 2,
            got: 3
        })
    );
    assert!(matches!(
        chain.fk_space(&[0.3, f64::NAN]),
        Err(FkError::NonFinite { index: 1, .. })
    ));
    assert_eq!(m.limit_violations(&[0.3]), Err(short.clone()));
    let mut rng = random::SplitMix64::new(1);
    assert_eq!(
        random::uniform_configuration(&m, &mut rng, &mut [0.0]),
        Err(short)
    );
    // The right lengths agree with each other.
    let q = [0.3, -0.7];
    let dh = *t.forward_kinematics(&q).unwrap().last().unwrap();
    assert!(chain.fk_space(&q).unwrap().max_abs_diff(&dh) < 1e-12);
    assert!(chain.fk_body(&q).unwrap().max_abs_diff(&dh) < 1e-12);
}

#[test]
fn regression_frame_jacobian_on_data_of_another_configuration_is_an_error() {
    let m = robots::by_name("panda").unwrap();
    let tip = m.end_effector();
    let q1 = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.7];
    let q2 = [0.1, -0.3, 0.0, -2.0, 0.0, 1.8, 0.7];
    let mut d = Data::new(&m);
    let mut jac = Jacobian::new(&m, Reference::Space);
    // Never filled.
    assert_eq!(
        frame_jacobian(&m, &d, &q1, tip, &mut jac),
        Err(JacobianError::StaleData { frame: tip.0 })
    );
    forward_kinematics(&m, &mut d, &q1).unwrap();
    frame_jacobian(&m, &d, &q1, tip, &mut jac).unwrap();
    let fresh = jac.clone();
    // Filled for another q.
    assert_eq!(
        frame_jacobian(&m, &d, &q2, tip, &mut jac),
        Err(JacobianError::StaleData { frame: tip.0 })
    );
    // A chain run covers its own support only.
    let first = m.frame_id("link1").unwrap();
    forward_kinematics_chain(&m, &mut d, &q1, m.frames()[first.0].joint).unwrap();
    frame_jacobian(&m, &d, &q1, first, &mut jac).unwrap();
    assert_eq!(
        frame_jacobian(&m, &d, &q1, tip, &mut jac),
        Err(JacobianError::StaleData { frame: tip.0 })
    );
    // compute_frame_jacobian fills what it needs and matches.
    compute_frame_jacobian(&m, &mut d, &q1, tip, &mut jac).unwrap();
    assert_eq!(jac, fresh);
}

#[test]
fn regression_data_of_another_model_is_an_error_everywhere() {
    let a = puma();
    let b = robots::by_name("panda").unwrap();
    let mut d = Data::new(&b);
    assert_eq!(
        forward_kinematics(&a, &mut d, &[0.0; 6]),
        Err(FkError::DataMismatch)
    );
    assert_eq!(fkin::update_frames(&a, &mut d), Err(FkError::DataMismatch));
}

#[test]
fn regression_dh_extract_check_with_a_frame_id_beyond_the_model_is_an_error() {
    use fkin::dh_extract::{check, extract_dh, ExtractOptions};
    let m = robots::by_name("ur5").unwrap();
    let (base, tip) = (m.frame_id("link0").unwrap(), m.end_effector());
    let x = extract_dh(
        &m,
        base,
        tip,
        Convention::Modified,
        &ExtractOptions::default(),
    )
    .unwrap();
    assert!(check(&m, base, tip, &x, 4, 1).unwrap() < 1e-9);
    assert!(matches!(
        check(&m, FrameId(999), tip, &x, 4, 1),
        Err(FkError::UnknownFrame { frame: 999, .. })
    ));
    assert!(matches!(
        x.dh_configuration(&[]),
        Err(FkError::ConfigurationLength { got: 0, .. })
    ));
}

#[test]
fn regression_revolute_arms_skip_the_overflow_check_yet_stay_finite_at_any_finite_q() {
    // Rotations by ±q only: every pose is bounded, and both evaluators agree.
    for name in ["puma560", "ur5", "panda"] {
        let m = robots::by_name(name).unwrap();
        let q = vec![1.7e308; m.nq()];
        let (mut fast, mut slow) = (Data::new(&m), Data::new(&m));
        forward_kinematics_frames(&m, &mut fast, &q).unwrap();
        forward_kinematics_reference(&m, &mut slow, &q).unwrap();
        for (a, b) in fast.world_from_frame().iter().zip(slow.world_from_frame()) {
            assert!(a.max_abs_diff(b) < 1e-9, "{name}");
            assert!(a.to_matrix().iter().flatten().all(|v| v.is_finite()));
        }
    }
    // A mimic factor of 2 on a revolute joint can overflow its value: checked.
    let mut b = ModelBuilder::new("m", "base");
    let l1 = b
        .add_body(b.root(), rev_z("j1", Transform::IDENTITY), "l1")
        .unwrap();
    let mut j2 = rev_z("j2", Transform::trans_x(1.0));
    j2.mimic = Some(MimicSpec {
        master: "j1".into(),
        multiplier: 2.0,
        offset: 0.0,
    });
    b.add_body(l1, j2, "l2").unwrap();
    let m = b.compile().unwrap();
    let want = Err(FkError::NonFiniteResult { joint: "j2".into() });
    assert_eq!(forward_kinematics(&m, &mut Data::new(&m), &[1.7e308]), want);
    assert_eq!(
        forward_kinematics_reference(&m, &mut Data::new(&m), &[1.7e308]),
        want
    );
}

#[cfg(feature = "urdf")]
#[test]
fn mimic_joints_outside_their_own_limits_are_found() {
    // j1 = 2 · j2 + 0.1, bounded to [-1, 1] while j2 may go to 2.
    let urdf = r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
          <mimic joint="j2" multiplier="2" offset="0.1"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
          <limit lower="0" upper="2" effort="1" velocity="1"/></joint></robot>"#;
    let m = fkin::urdf::load_model(urdf, "t.urdf", &Default::default()).unwrap();
    assert!(m.mimic_limit_violations(&[0.4]).unwrap().is_empty());
    let v = m.mimic_limit_violations(&[0.9]).unwrap();
    assert_eq!(v.len(), 1);
    assert_eq!((v[0].joint.as_str(), v[0].master.as_str()), ("j1", "j2"));
    assert!((v[0].value - 1.9).abs() < 1e-15 && v[0].lower == -1.0 && v[0].upper == 1.0);
    // At the limit itself, nothing.
    assert!(m.mimic_limit_violations(&[0.45]).unwrap().is_empty());
    assert!(m.mimic_limit_violations(&[]).is_err());
}
