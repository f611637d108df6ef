//! The ball (spherical) joint and the free joint with MuJoCo's quaternion
//! order: textbook rotations, the quaternion order as the joint's own
//! property, the reference evaluator, names, neutral and random values,
//! errors.

use fkin::math::Rotation;
use fkin::model::{
    forward_kinematics_reference, JointSpec, JointType, ModelBuilder, QuaternionOrder, VariableKind,
};
use fkin::{forward_kinematics_frames, Data, FkError, Model, Transform};

use crate::common::assert_close;
use crate::jacobian::synthetic_ball;

fn one_ball(order: QuaternionOrder) -> Model {
    let mut b = ModelBuilder::new("one", "base");
    let spec = JointSpec::new(
        "ball",
        JointType::Ball { order },
        Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.4, 0.0, -0.2]),
    );
    let link = b.add_body(b.root(), spec, "link").unwrap();
    b.add_frame("tip", link, Transform::trans_x(0.5)).unwrap();
    b.compile().unwrap()
}

fn tip(model: &Model, q: &[f64]) -> Transform {
    let mut data = Data::new(model);
    forward_kinematics_frames(model, &mut data, q).unwrap();
    *data.frame(model.frame_id("tip").unwrap()).unwrap()
}

#[test]
fn ball_quaternion_of_a_quarter_turn_about_z_is_rz_of_a_quarter_turn() {
    let h = std::f64::consts::FRAC_PI_4;
    let model = one_ball(QuaternionOrder::WXyz);
    let got = tip(&model, &[h.cos(), 0.0, 0.0, h.sin()]);
    let want = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.4, 0.0, -0.2])
        * Transform::from_rotation(Rotation::rot_z(2.0 * h))
        * Transform::trans_x(0.5);
    assert_close(&got, &want, 1e-15, "quarter turn");
}

#[test]
fn quaternion_order_is_the_joints_own_and_only_permutes_q() {
    let w_first = one_ball(QuaternionOrder::WXyz);
    let w_last = one_ball(QuaternionOrder::XyzW);
    let names =
        |m: &Model| -> Vec<String> { m.variables().iter().map(|v| v.name.clone()).collect() };
    assert_eq!(
        names(&w_first),
        ["ball.qw", "ball.qx", "ball.qy", "ball.qz"]
    );
    assert_eq!(names(&w_last), ["ball.qx", "ball.qy", "ball.qz", "ball.qw"]);
    for q in fkin::random::configurations(&w_first, 20, 3) {
        let permuted = [q[1], q[2], q[3], q[0]];
        assert_eq!(tip(&w_first, &q), tip(&w_last, &permuted));
    }
    // MuJoCo's free joint: x y z qw qx qy qz.
    let model = synthetic_ball();
    let root: Vec<&str> = model.variables()[..7]
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        root,
        ["root.x", "root.y", "root.z", "root.qw", "root.qx", "root.qy", "root.qz"]
    );
}

#[test]
fn ball_takes_four_values_and_its_neutral_is_the_identity() {
    let model = one_ball(QuaternionOrder::WXyz);
    assert_eq!(model.nq(), 4);
    assert_eq!(fkin::jacobian::nv(&model), 3);
    assert!(model
        .variables()
        .iter()
        .all(|v| v.kind == VariableKind::Quaternion));
    assert_eq!(model.neutral(), [1.0, 0.0, 0.0, 0.0]);
    let at_rest = tip(&model, &model.neutral());
    let want = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.4, 0.0, -0.2]) * Transform::trans_x(0.5);
    assert_close(&at_rest, &want, 1e-15, "neutral");
    let named = model
        .configuration_from_names(&model.neutral(), [("ball.qw", 0.0), ("ball.qx", 1.0)])
        .unwrap();
    assert_eq!(named, [0.0, 1.0, 0.0, 0.0]);
}

/// As for floating joints: a quaternion of any non-zero norm is normalised
/// on use (the caller's values are untouched), a zero one is an error
/// naming the joint.
#[test]
fn non_unit_ball_quaternions_are_normalised_and_zero_is_an_error() {
    let model = one_ball(QuaternionOrder::WXyz);
    let q = [0.3, -0.5, 0.2, 0.7];
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let unit: Vec<f64> = q.iter().map(|v| v / n).collect();
    for scale in [1e-150, 0.01, 7.0, 1e150] {
        let scaled: Vec<f64> = q.iter().map(|v| v * scale).collect();
        assert_close(&tip(&model, &scaled), &tip(&model, &unit), 1e-15, "scaled");
    }
    let mut data = Data::new(&model);
    assert_eq!(
        forward_kinematics_frames(&model, &mut data, &[0.0; 4]),
        Err(FkError::ZeroQuaternion("ball".into()))
    );
    assert_eq!(
        forward_kinematics_reference(&model, &mut data, &[0.0; 4]),
        Err(FkError::ZeroQuaternion("ball".into()))
    );
}

#[test]
fn fast_loop_equals_the_reference_evaluator_with_ball_joints() {
    let model = synthetic_ball();
    let mut fast = Data::new(&model);
    let mut reference = Data::new(&model);
    for mut q in fkin::random::configurations(&model, 50, 41) {
        q[12] *= 2.0; // a non-unit quaternion (ankle, x y z w)
        forward_kinematics_frames(&model, &mut fast, &q).unwrap();
        forward_kinematics_reference(&model, &mut reference, &q).unwrap();
        for (f, (a, b)) in fast
            .world_from_frame()
            .iter()
            .zip(reference.world_from_frame())
            .enumerate()
        {
            assert_close(a, b, 1e-12, &model.frames()[f].name);
        }
    }
}

#[test]
fn random_ball_quaternions_are_unit_and_cover_the_sphere() {
    let model = one_ball(QuaternionOrder::WXyz);
    let mut mean = [0.0; 4];
    let qs = fkin::random::configurations(&model, 4000, 13);
    for q in &qs {
        let n: f64 = q.iter().map(|v| v * v).sum();
        assert!((n - 1.0).abs() < 1e-12);
        for k in 0..4 {
            mean[k] += q[k].abs() / qs.len() as f64;
        }
    }
    // E|c| of one coordinate of a uniform point on S³ is 4 / (3π) ≈ 0.4244.
    for m in mean {
        assert!(
            (m - 4.0 / (3.0 * std::f64::consts::PI)).abs() < 0.02,
            "{mean:?}"
        );
    }
}

#[test]
fn urdf_writer_refuses_a_ball_joint_by_name() {
    let model = one_ball(QuaternionOrder::WXyz);
    let err = fkin::urdf::writer::model_to_urdf(&model).unwrap_err();
    assert_eq!(
        err,
        fkin::urdf::writer::WriteError::Unsupported {
            joint: "ball".into(),
            kind: "ball",
        }
    );
    assert!(err.to_string().contains("'ball'"), "{err}");
}

/// Workspace sampling draws each ball's quaternion on the unit sphere, and
/// the reach bound holds: a ball turns, it does not translate.
#[cfg(feature = "workspace")]
#[test]
fn workspace_samples_ball_joints_on_the_sphere_within_the_reach_bound() {
    use fkin::workspace::{reach_bound, sample::Sampler, sampling_ranges};
    let model = one_ball(QuaternionOrder::WXyz);
    let ranges = sampling_ranges(&model, &[]).unwrap();
    let tip_frame = model.frame_id("tip").unwrap();
    let bound = reach_bound(&model, tip_frame, [0.0; 3], &ranges);
    let base = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.4, 0.0, -0.2]).translation;
    // |placement| + 0.5 for the tip: the ball adds no length.
    let want = fkin::math::norm(base) + 0.5;
    assert!((bound - want).abs() < 1e-12, "{bound} vs {want}");
    let sampler = Sampler::new(&model, &ranges, 7);
    let mut q = vec![0.0; model.nq()];
    for i in 0..500 {
        sampler.configuration(i, &mut q);
        let n: f64 = q.iter().map(|v| v * v).sum();
        assert!((n - 1.0).abs() < 1e-12, "{q:?}");
        let p = tip(&model, &q).translation;
        let d = fkin::math::norm(fkin::math::sub(p, base));
        assert!((d - 0.5).abs() < 1e-12, "the tip stays on its sphere: {d}");
    }
}
