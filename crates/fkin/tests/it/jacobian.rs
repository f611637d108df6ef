//! Jacobians against central differences of forward kinematics, against
//! Modern Robotics' JacobianSpace/JacobianBody examples, and against the
//! product-of-exponentials Jacobian of the same chain.

#![allow(clippy::unwrap_used)]

use fkin::jacobian::{
    compute_frame_jacobian, configuration_rate, frame_jacobian_into, nv, poe_body, poe_space,
    point_jacobian, Columns, Jacobian, Reference,
};
use fkin::math::{self, Transform, Twist};
use fkin::model::{
    FrameId, JointSpec, JointType, MimicSpec, Model, ModelBuilder, Motion, QuaternionOrder, Source,
};
use fkin::poe::PoeChain;
use fkin::Quaternion;
use fkin::{forward_kinematics, Data};

const REFS: [Reference; 3] = [Reference::Space, Reference::Body, Reference::Aligned];

/// The pose of `frame` (offset by `point`) at `q`.
fn pose(model: &Model, q: &[f64], frame: FrameId, point: [f64; 3]) -> Transform {
    let mut t = fkin::model::frame_pose(model, q, frame).unwrap();
    t.translation = t.transform_point(point);
    t
}

/// Column k of the Jacobian by central differences of FK, in `reference`.
fn numeric_column(
    model: &Model,
    q: &[f64],
    frame: FrameId,
    point: [f64; 3],
    k: usize,
    reference: Reference,
) -> [f64; 6] {
    let h = 1e-6;
    let mut qp = q.to_vec();
    let mut qm = q.to_vec();
    qp[k] += h;
    qm[k] -= h;
    numeric_between(model, q, &qp, &qm, h, frame, point, reference)
}

/// The pose's rate between `qm` and `qp` (`q ∓ h` along some direction,
/// on the configuration manifold) by central differences, in `reference`.
#[allow(clippy::too_many_arguments)]
fn numeric_between(
    model: &Model,
    q: &[f64],
    qp: &[f64],
    qm: &[f64],
    h: f64,
    frame: FrameId,
    point: [f64; 3],
    reference: Reference,
) -> [f64; 6] {
    let (tp, tm) = (pose(model, qp, frame, point), pose(model, qm, frame, point));
    let t = pose(model, q, frame, point);
    let (rp, rm, r) = (tp.rotation.0, tm.rotation.0, t.rotation.0);
    let mut dr = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            dr[i][j] = (rp[i][j] - rm[i][j]) / (2.0 * h);
        }
    }
    let dp = math::scale(math::sub(tp.translation, tm.translation), 0.5 / h);
    // ω_world = vee(dR Rᵀ), ω_body = vee(Rᵀ dR).
    let mul = |a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]| {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        c
    };
    let tr = |a: &[[f64; 3]; 3]| {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = a[j][i];
            }
        }
        c
    };
    let w_world = math::vee(&mul(&dr, &tr(&r)));
    let (v, w) = match reference {
        Reference::Aligned => (dp, w_world),
        Reference::Space => (math::sub(dp, math::cross(w_world, t.translation)), w_world),
        Reference::Body => (
            t.rotation.transpose().apply(dp),
            math::vee(&mul(&tr(&r), &dr)),
        ),
    };
    [v[0], v[1], v[2], w[0], w[1], w[2]]
}

/// Checks every frame of `model` at `count` random configurations.
fn check_against_differences(model: &Model, count: usize, seed: u64) -> f64 {
    let mut data = Data::new(model);
    let mut worst: f64 = 0.0;
    for q in fkin::random::configurations(model, count, seed) {
        for f in 0..model.frames().len() {
            let frame = FrameId(f);
            for reference in REFS {
                let point = if f % 2 == 0 {
                    [0.0; 3]
                } else {
                    [0.1, -0.2, 0.3]
                };
                let mut jac = Jacobian::new(model, reference);
                forward_kinematics(model, &mut data, &q).unwrap();
                point_jacobian(model, &data, &q, frame, point, &mut jac).unwrap();
                assert_eq!(jac.reference(), reference);
                for k in 0..model.nq() {
                    let num = numeric_column(model, &q, frame, point, k, reference);
                    for (r, n) in num.iter().enumerate() {
                        let e = (jac.get(r, k).unwrap() - n).abs();
                        worst = worst.max(e);
                        assert!(
                            e <= 1e-6,
                            "{}: frame '{}', {reference:?}, column {k} ({}), row {r}: analytic {} vs numeric {n} at q = {q:?}",
                            model.name(),
                            model.frames()[f].name,
                            model.variables()[k].name,
                            jac.get(r, k).unwrap()
                        );
                    }
                }
            }
        }
    }
    worst
}

#[test]
fn every_builtin_robot_matches_central_differences() {
    for (name, _) in fkin::robots::ALL {
        let model = fkin::robots::by_name(name).unwrap();
        check_against_differences(&model, 4, 7);
    }
}

fn rpy(x: f64, y: f64, z: f64, r: f64, p: f64, yw: f64) -> Transform {
    Transform::from_xyz_rpy([x, y, z], [r, p, yw])
}

/// A tree with unaligned and negative axes, prismatic and helical joints,
/// a post transform, and mimic joints (one of them before its master).
pub fn synthetic_tree() -> Model {
    let mut b = ModelBuilder::new("tree", "base");
    let root = b.root();
    let j1 = JointSpec::new(
        "j1",
        JointType::Revolute {
            axis: [0.0, 0.0, 1.0],
        },
        rpy(0.0, 0.0, 0.2, 0.0, 0.0, 0.0),
    );
    let l1 = b.add_body(root, j1, "l1").unwrap();
    let j2 = JointSpec::new(
        "j2",
        JointType::Revolute {
            axis: [0.3, -0.5, 0.8],
        },
        rpy(0.1, 0.05, 0.3, 0.3, -0.2, 0.7),
    );
    let l2 = b.add_body(l1, j2, "l2").unwrap();
    // Branch A: prismatic along −y, then helical, then a tool.
    let j3 = JointSpec::new(
        "j3",
        JointType::Prismatic {
            axis: [0.0, -1.0, 0.0],
        },
        rpy(0.2, 0.0, 0.1, 0.0, 0.4, 0.0),
    );
    let l3 = b.add_body(l2, j3, "l3").unwrap();
    let mut j4 = JointSpec::new(
        "j4",
        JointType::Helical {
            axis: [1.0, 1.0, 0.0],
            pitch: 0.05,
        },
        rpy(0.0, 0.3, 0.0, -0.5, 0.0, 0.2),
    );
    j4.post = rpy(0.05, 0.0, 0.02, 0.1, 0.2, 0.3);
    let l4 = b.add_body(l3, j4, "l4").unwrap();
    b.add_frame("tool_a", l4, rpy(0.0, 0.0, 0.15, 0.0, 0.0, 1.0))
        .unwrap();
    // A fixed joint in between.
    let fx = JointSpec::new(
        "fixed_a",
        JointType::Fixed,
        rpy(0.1, 0.1, 0.0, 0.3, 0.0, 0.0),
    );
    let l4b = b.add_body(l4, fx, "l4b").unwrap();
    // Mimic of j5 declared before j5 itself.
    let mut m1 = JointSpec::new(
        "m_before",
        JointType::Revolute {
            axis: [0.0, 0.0, -1.0],
        },
        rpy(0.0, 0.1, 0.0, 0.0, 0.0, 0.0),
    );
    m1.mimic = Some(MimicSpec {
        master: "j5".into(),
        multiplier: 0.7,
        offset: 0.1,
    });
    b.add_body(l4b, m1, "l_mimic_before").unwrap();
    // Branch B: negative-axis revolute, then a mimic of j1 (x axis), then a prismatic mimic.
    let j5 = JointSpec::new(
        "j5",
        JointType::Revolute {
            axis: [0.0, 0.0, -1.0],
        },
        rpy(-0.1, 0.2, 0.0, 0.0, 1.2, 0.0),
    );
    let l5 = b.add_body(l2, j5, "l5").unwrap();
    let mut m2 = JointSpec::new(
        "m_j1",
        JointType::Revolute {
            axis: [1.0, 0.0, 0.0],
        },
        rpy(0.0, 0.0, 0.25, 0.0, 0.0, 0.0),
    );
    m2.mimic = Some(MimicSpec {
        master: "j1".into(),
        multiplier: -1.5,
        offset: 0.2,
    });
    let l6 = b.add_body(l5, m2, "l6").unwrap();
    let j7 = JointSpec::new(
        "j7",
        JointType::Prismatic {
            axis: [0.0, 0.6, 0.8],
        },
        rpy(0.0, 0.0, 0.1, 0.0, 0.0, 0.0),
    )
    .with_limits(-0.2, 0.3);
    let l7 = b.add_body(l6, j7, "l7").unwrap();
    let mut m3 = JointSpec::new(
        "m_j7",
        JointType::Prismatic {
            axis: [0.0, 0.0, -1.0],
        },
        rpy(0.0, 0.05, 0.0, 0.0, 0.0, 0.0),
    );
    m3.mimic = Some(MimicSpec {
        master: "j7".into(),
        multiplier: 2.0,
        offset: 0.0,
    });
    let l8 = b.add_body(l7, m3, "l8").unwrap();
    b.add_frame("tool_b", l8, rpy(0.0, 0.02, 0.0, 0.0, 0.3, 0.0))
        .unwrap();
    b.compile().unwrap()
}

/// A floating base, a planar joint with a tilted normal, then two revolutes.
pub fn synthetic_mobile() -> Model {
    let mut b = ModelBuilder::new("mobile", "world");
    let root = b.root();
    let fl = JointSpec::new(
        "base",
        JointType::Floating,
        rpy(0.1, 0.0, 0.3, 0.0, 0.0, 0.4),
    );
    let l1 = b.add_body(root, fl, "base_link").unwrap();
    let pl = JointSpec::new(
        "slide",
        JointType::Planar {
            normal: [0.2, 0.3, 0.9],
        },
        rpy(0.0, 0.1, 0.05, 0.2, 0.0, 0.0),
    );
    let l2 = b.add_body(l1, pl, "carriage").unwrap();
    let r1 = JointSpec::new(
        "arm1",
        JointType::Revolute {
            axis: [0.0, 1.0, 0.0],
        },
        rpy(0.3, 0.0, 0.2, 0.0, 0.0, 0.0),
    );
    let l3 = b.add_body(l2, r1, "arm1_link").unwrap();
    let mut r2 = JointSpec::new(
        "arm2",
        JointType::Continuous {
            axis: [0.0, 0.0, 1.0],
        },
        rpy(0.4, 0.0, 0.0, 1.0, 0.0, 0.0),
    );
    r2.post = rpy(0.0, 0.1, 0.0, 0.0, 0.5, 0.0);
    let l4 = b.add_body(l3, r2, "arm2_link").unwrap();
    b.add_frame("hand", l4, rpy(0.2, 0.0, 0.0, 0.0, 0.0, 0.0))
        .unwrap();
    // A second floating joint deeper in the tree.
    let fl2 = JointSpec::new(
        "loose",
        JointType::Floating,
        rpy(0.0, 0.0, 0.1, 0.0, 0.3, 0.0),
    );
    let l5 = b.add_body(l3, fl2, "loose_link").unwrap();
    b.add_frame("loose_tip", l5, rpy(0.1, 0.1, 0.1, 0.0, 0.0, 0.0))
        .unwrap();
    b.compile().unwrap()
}

/// MuJoCo's free joint (`x y z qw qx qy qz`) at the root, ball joints in
/// both quaternion orders (one with a post transform), hinges after and
/// between them, and a branch.
pub fn synthetic_ball() -> Model {
    let mut b = ModelBuilder::new("balls", "world");
    let root = b.root();
    let free = JointSpec::new(
        "root",
        JointType::Free {
            order: QuaternionOrder::WXyz,
        },
        rpy(0.0, 0.1, 1.0, 0.0, 0.0, 0.3),
    );
    let torso = b.add_body(root, free, "torso").unwrap();
    let hip = JointSpec::new(
        "hip",
        JointType::Ball {
            order: QuaternionOrder::WXyz,
        },
        rpy(0.0, -0.1, -0.2, 0.2, 0.0, 0.0),
    );
    let thigh = b.add_body(torso, hip, "thigh").unwrap();
    let knee = JointSpec::new(
        "knee",
        JointType::Revolute {
            axis: [0.0, 1.0, 0.0],
        },
        rpy(0.0, 0.0, -0.4, 0.0, 0.0, 0.0),
    );
    let shin = b.add_body(thigh, knee, "shin").unwrap();
    let mut ankle = JointSpec::new(
        "ankle",
        JointType::Ball {
            order: QuaternionOrder::XyzW,
        },
        rpy(0.0, 0.0, -0.4, 0.0, 0.3, 0.0),
    );
    ankle.post = rpy(0.05, 0.0, -0.02, 0.1, 0.0, 0.4);
    let foot = b.add_body(shin, ankle, "foot").unwrap();
    b.add_frame("toe", foot, rpy(0.1, 0.0, -0.05, 0.0, 0.0, 0.0))
        .unwrap();
    let shoulder = JointSpec::new(
        "shoulder",
        JointType::Ball {
            order: QuaternionOrder::WXyz,
        },
        rpy(0.0, 0.2, 0.3, 0.0, 0.0, 0.0),
    );
    let arm = b.add_body(torso, shoulder, "arm").unwrap();
    let elbow = JointSpec::new(
        "elbow",
        JointType::Prismatic {
            axis: [0.3, 0.0, -1.0],
        },
        rpy(0.0, 0.0, -0.3, 0.0, 0.0, 0.0),
    );
    let hand = b.add_body(arm, elbow, "hand").unwrap();
    b.add_frame("grip", hand, rpy(0.0, 0.0, -0.1, 0.5, 0.0, 0.0))
        .unwrap();
    b.compile().unwrap()
}

#[test]
fn ball_and_mujoco_free_joints_match_central_differences() {
    let model = synthetic_ball();
    assert_eq!(model.nq(), 7 + 4 + 1 + 4 + 4 + 1);
    assert_eq!(nv(&model), model.nq() - 4);
    check_against_differences(&model, 5, 29);
}

/// `q` moved by `h` along velocity direction `k` on the configuration
/// manifold: a quaternion turned by `exp(h·e_k)` in its joint's own axes,
/// a free joint's translation along its own axes (Pinocchio's convention),
/// other values by `h`.
fn step_on_manifold(model: &Model, q: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    for j in model.joints() {
        let Source::Block { start } = j.source else {
            continue;
        };
        let Some((offset, order)) = j.motion.quaternion() else {
            continue;
        };
        let nv = j.motion.nq() - 1;
        let col = col_of(model, start);
        if !(col..col + nv).contains(&k) {
            continue;
        }
        let u = order.read(q, start + offset).normalized().unwrap();
        let d = k - col;
        if d < offset {
            // Translation along the joint's own axis d.
            let axis = u.to_rotation().columns()[d];
            for i in 0..3 {
                out[start + i] += h * axis[i];
            }
        } else {
            let mut e = [0.0; 3];
            e[d - offset] = 1.0;
            let (s, c) = (0.5 * h).sin_cos();
            let turn = Quaternion {
                w: c,
                x: s * e[0],
                y: s * e[1],
                z: s * e[2],
            };
            order.write(u * turn, &mut out, start + offset);
        }
        return out;
    }
    // A one-valued joint: its q entry is the one whose velocity column is k.
    let index = (0..q.len())
        .find(|&i| {
            let joint = &model.joints()[model.variables()[i].joint.0];
            joint.motion.quaternion().is_none() && col_of(model, i) == k
        })
        .unwrap_or_else(|| panic!("no variable for velocity column {k}"));
    out[index] += h;
    out
}

/// The velocity column of configuration entry `i`: one column less after
/// each quaternion block.
fn col_of(model: &Model, i: usize) -> usize {
    i - model
        .joints()
        .iter()
        .filter(|j| matches!(j.motion, Motion::Floating(_) | Motion::Ball(_)))
        .filter(|j| matches!(j.source, Source::Block { start } if start + j.motion.nq() <= i))
        .count()
}

#[test]
fn ball_velocity_columns_match_differences_on_the_manifold() {
    let model = synthetic_ball();
    let mut data = Data::new(&model);
    let h = 1e-6;
    for q in fkin::random::configurations(&model, 4, 31) {
        for frame in ["toe", "grip", "thigh", "torso"] {
            let frame = model.frame_id(frame).unwrap();
            for reference in REFS {
                let mut jv = Jacobian::with_columns(&model, reference, Columns::Velocity);
                compute_frame_jacobian(&model, &mut data, &q, frame, &mut jv).unwrap();
                for k in 0..nv(&model) {
                    let qp = step_on_manifold(&model, &q, k, h);
                    let qm = step_on_manifold(&model, &q, k, -h);
                    let num = numeric_between(&model, &q, &qp, &qm, h, frame, [0.0; 3], reference);
                    for (r, n) in num.iter().enumerate() {
                        let a = jv.get(r, k).unwrap();
                        assert!(
                            (a - n).abs() <= 1e-6,
                            "{reference:?} column {k} row {r}: analytic {a} vs numeric {n}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn ball_configuration_rate_maps_velocity_to_configuration_columns() {
    let model = synthetic_ball();
    let mut data = Data::new(&model);
    let mut rng = fkin::random::SplitMix64::new(9);
    for mut q in fkin::random::configurations(&model, 4, 37) {
        // Non-unit quaternions too: the rate carries their norm.
        for v in &mut q[3..7] {
            *v *= 1.7;
        }
        for v in &mut q[7..11] {
            *v *= 0.4;
        }
        for frame in ["toe", "grip"] {
            let frame = model.frame_id(frame).unwrap();
            for reference in REFS {
                let mut jq = Jacobian::new(&model, reference);
                let mut jv = Jacobian::with_columns(&model, reference, Columns::Velocity);
                compute_frame_jacobian(&model, &mut data, &q, frame, &mut jq).unwrap();
                compute_frame_jacobian(&model, &mut data, &q, frame, &mut jv).unwrap();
                let v: Vec<f64> = (0..nv(&model)).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let mut qdot = vec![0.0; model.nq()];
                configuration_rate(&model, &q, &v, &mut qdot).unwrap();
                for r in 0..6 {
                    let a: f64 = (0..model.nq())
                        .map(|k| jq.get(r, k).unwrap() * qdot[k])
                        .sum();
                    let b: f64 = (0..nv(&model)).map(|k| jv.get(r, k).unwrap() * v[k]).sum();
                    assert!((a - b).abs() < 1e-12, "{reference:?} row {r}: {a} vs {b}");
                }
            }
        }
    }
}

#[test]
fn synthetic_tree_matches_central_differences() {
    let model = synthetic_tree();
    assert_eq!(model.nq(), 6, "j1 j2 j3 j4 j5 j7: {:?}", model.variables());
    check_against_differences(&model, 5, 11);
}

#[test]
fn floating_and_planar_match_central_differences() {
    let model = synthetic_mobile();
    assert_eq!(model.nq(), 7 + 3 + 2 + 7);
    check_against_differences(&model, 5, 13);
}

#[test]
fn raw_unnormalised_quaternion_matches_central_differences() {
    let model = synthetic_mobile();
    let mut q = fkin::random::configurations(&model, 1, 3).remove(0);
    for v in &mut q[3..7] {
        *v *= 2.5; // |q| = 2.5: the derivative includes the normalisation
    }
    let frame = model.frame_id("hand").unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    for reference in REFS {
        let mut jac = Jacobian::new(&model, reference);
        point_jacobian(&model, &data, &q, frame, [0.0; 3], &mut jac).unwrap();
        for k in 0..model.nq() {
            let num = numeric_column(&model, &q, frame, [0.0; 3], k, reference);
            for (r, n) in num.iter().enumerate() {
                assert!(
                    (jac.get(r, k).unwrap() - n).abs() < 1e-6,
                    "{reference:?} col {k} row {r}"
                );
            }
        }
    }
}

#[test]
fn velocity_columns_map_to_configuration_columns() {
    let model = synthetic_mobile();
    assert_eq!(nv(&model), model.nq() - 2);
    let mut data = Data::new(&model);
    let mut rng = fkin::random::SplitMix64::new(5);
    for q in fkin::random::configurations(&model, 5, 17) {
        for frame in ["hand", "loose_tip", "carriage"] {
            let frame = model.frame_id(frame).unwrap();
            for reference in REFS {
                let mut jq = Jacobian::new(&model, reference);
                let mut jv = Jacobian::with_columns(&model, reference, Columns::Velocity);
                assert_eq!(jv.ncols(), nv(&model));
                compute_frame_jacobian(&model, &mut data, &q, frame, &mut jq).unwrap();
                compute_frame_jacobian(&model, &mut data, &q, frame, &mut jv).unwrap();
                let v: Vec<f64> = (0..nv(&model)).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let mut qdot = vec![0.0; model.nq()];
                configuration_rate(&model, &q, &v, &mut qdot).unwrap();
                for r in 0..6 {
                    let a: f64 = (0..model.nq())
                        .map(|k| jq.get(r, k).unwrap() * qdot[k])
                        .sum();
                    let b: f64 = (0..nv(&model)).map(|k| jv.get(r, k).unwrap() * v[k]).sum();
                    assert!((a - b).abs() < 1e-12, "{reference:?} row {r}: {a} vs {b}");
                }
            }
        }
    }
}

/// Pinocchio's convention: the body Jacobian of a free flyer's own frame,
/// in velocity columns, is the identity.
#[test]
fn floating_joint_frame_has_identity_body_velocity_jacobian() {
    let model = synthetic_mobile();
    let frame = model.frame_id("base_link").unwrap();
    let mut data = Data::new(&model);
    let q = fkin::random::configurations(&model, 1, 23).remove(0);
    let mut jv = Jacobian::with_columns(&model, Reference::Body, Columns::Velocity);
    compute_frame_jacobian(&model, &mut data, &q, frame, &mut jv).unwrap();
    for r in 0..6 {
        for c in 0..jv.ncols() {
            let e = if r == c { 1.0 } else { 0.0 };
            assert!(
                (jv.get(r, c).unwrap() - e).abs() < 1e-12,
                "({r}, {c}) = {}",
                jv.get(r, c).unwrap()
            );
        }
    }
}

fn mr_screws() -> Vec<Twist> {
    [
        [0.0, 0.0, 1.0, 0.0, 0.2, 0.2],
        [1.0, 0.0, 0.0, 2.0, 0.0, 3.0],
        [0.0, 1.0, 0.0, 0.0, 2.0, 1.0],
        [1.0, 0.0, 0.0, 0.2, 0.3, 0.4],
    ]
    .iter()
    .map(|s| Twist::from_wv(*s))
    .collect()
}
const MR_THETA: [f64; 4] = [0.2, 1.1, 0.1, 1.2];

/// Modern Robotics' `JacobianSpace` docstring, rows [ω; v].
const MR_JS: [[f64; 4]; 6] = [
    [0.0, 0.98006658, -0.09011564, 0.95749426],
    [0.0, 0.19866933, 0.4445544, 0.28487557],
    [1.0, 0.0, 0.89120736, -0.04528405],
    [0.0, 1.95218638, -2.21635216, -0.51161537],
    [0.2, 0.43654132, -2.43712573, 2.77535713],
    [0.2, 2.96026613, 3.23573065, 2.22512443],
];
/// Modern Robotics' `JacobianBody` docstring (same numbers as body screws).
const MR_JB: [[f64; 4]; 6] = [
    [-0.04528405, 0.99500417, 0.0, 1.0],
    [0.74359313, 0.09304865, 0.36235775, 0.0],
    [-0.66709716, 0.03617541, -0.93203909, 0.0],
    [2.32586047, 1.66809, 0.56410831, 0.2],
    [-1.44321167, 2.94561275, 1.43306521, 0.3],
    [-2.06639565, 1.82881722, -1.58868628, 0.4],
];

fn assert_wv_matches(cols: &[Twist], expect: &[[f64; 4]; 6], tol: f64, what: &str) {
    for (c, t) in cols.iter().enumerate() {
        let wv = t.to_wv();
        for r in 0..6 {
            assert!(
                (wv[r] - expect[r][c]).abs() < tol,
                "{what}: column {c} row {r}: {} vs {}",
                wv[r],
                expect[r][c]
            );
        }
    }
}

#[test]
fn poe_jacobians_match_modern_robotics_examples() {
    let mut out = [Twist::default(); 4];
    poe_space(&mr_screws(), &MR_THETA, &mut out).unwrap();
    assert_wv_matches(&out, &MR_JS, 1e-8, "JacobianSpace");
    poe_body(&mr_screws(), &MR_THETA, &mut out).unwrap();
    // One column per screw, or an error (once the extra columns were left as they were).
    assert!(poe_space(&mr_screws(), &MR_THETA[..3], &mut out).is_err());
    assert!(poe_body(&mr_screws(), &MR_THETA, &mut out[..3]).is_err());
    assert_wv_matches(&out, &MR_JB, 1e-8, "JacobianBody");
}

/// A model realising the screws (helical joints with frames on their axes):
/// its space and body Jacobians are the docstring's.
#[test]
fn model_jacobians_match_modern_robotics_examples() {
    let screws = mr_screws();
    // Space example: any home pose; body example: home = identity so B = S.
    let home = rpy(0.3, -0.2, 0.5, 0.4, 0.1, -0.6);
    for (m, expect, reference) in [
        (home, MR_JS, Reference::Space),
        (Transform::IDENTITY, MR_JB, Reference::Body),
    ] {
        let chain = PoeChain {
            name: "mr".into(),
            space: screws.clone(),
            home: m,
            joint_names: (1..=4).map(|i| format!("j{i}")).collect(),
            limits: vec![(f64::NEG_INFINITY, f64::INFINITY); 4],
        };
        let model = fkin::convert::poe_to_model(&chain).unwrap();
        let tool = model.frame_id("tool").unwrap();
        let mut data = Data::new(&model);
        let mut jac = Jacobian::new(&model, reference);
        compute_frame_jacobian(&model, &mut data, &MR_THETA, tool, &mut jac).unwrap();
        let cols: Vec<Twist> = (0..4).map(|c| jac.column_twist(c).unwrap()).collect();
        assert_wv_matches(&cols, &expect, 1e-8, reference.as_str());
        // The [ω; v] rows agree too.
        let rows = jac.to_wv_rows();
        for r in 0..6 {
            for c in 0..4 {
                assert!((rows[r][c] - expect[r][c]).abs() < 1e-8);
            }
        }
    }
}

/// The model Jacobian equals the POE Jacobian of the same chain, on every
/// built-in robot (space with the space screws, body with the body screws).
#[test]
fn model_jacobian_equals_poe_jacobian_on_builtins() {
    for (name, _) in fkin::robots::ALL {
        let model = fkin::robots::by_name(name).unwrap();
        let tip = model.end_effector();
        let chain = PoeChain::from_model(&model, tip).unwrap();
        let body = chain.body();
        let mut data = Data::new(&model);
        let n = model.nq();
        let mut cols = vec![Twist::default(); n];
        for q in fkin::random::configurations(&model, 10, 29) {
            for (reference, screws) in [(Reference::Space, &chain.space), (Reference::Body, &body)]
            {
                let mut jac = Jacobian::new(&model, reference);
                compute_frame_jacobian(&model, &mut data, &q, tip, &mut jac).unwrap();
                match reference {
                    Reference::Space => poe_space(screws, &q, &mut cols).unwrap(),
                    _ => poe_body(screws, &q, &mut cols).unwrap(),
                }
                for (c, t) in cols.iter().enumerate() {
                    let a = jac.column_twist(c).unwrap().to_vw();
                    let b = t.to_vw();
                    for r in 0..6 {
                        assert!((a[r] - b[r]).abs() < 1e-12, "{name} {reference:?} col {c}");
                    }
                }
            }
        }
    }
}

#[test]
fn flat_buffer_equals_jacobian_struct() {
    let model = synthetic_tree();
    let q = fkin::random::configurations(&model, 1, 31).remove(0);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let tip = model.frame_id("tool_b").unwrap();
    let mut flat = vec![0.0; 6 * model.nq()];
    for reference in REFS {
        frame_jacobian_into(&model, &data, &q, tip, reference, &mut flat).unwrap();
        let mut jac = Jacobian::new(&model, reference);
        fkin::jacobian::frame_jacobian(&model, &data, &q, tip, &mut jac).unwrap();
        assert_eq!(jac.as_slice(), &flat[..]);
    }
    let e = frame_jacobian_into(&model, &data, &q, tip, Reference::Space, &mut flat[1..]);
    assert!(e.unwrap_err().to_string().contains("expected 6 ×"));
}

#[test]
fn manipulability_matches_known_singularities() {
    // planar2: |det J_xy| = l1 l2 |sin q2|, the product of the two singular values
    // of the linear rows (the angular z row adds to All).
    let model = fkin::robots::by_name("planar2").unwrap();
    let tip = model.end_effector();
    let mut data = Data::new(&model);
    let mut jac = Jacobian::new(&model, Reference::Aligned);
    for q2 in [0.3, 1.0, 2.0] {
        compute_frame_jacobian(&model, &mut data, &[0.4, q2], tip, &mut jac).unwrap();
        let expect = 1.0 * 0.5 * f64::sin(q2).abs();
        let w = jac.manipulability_of(fkin::jacobian::Part::Linear);
        assert!((w - expect).abs() < 1e-12, "{w} vs {expect}");
    }
    // Straight arm: singular, condition number infinite.
    compute_frame_jacobian(&model, &mut data, &[0.4, 0.0], tip, &mut jac).unwrap();
    assert!(jac.manipulability_of(fkin::jacobian::Part::Linear) < 1e-12);
    assert!(jac
        .condition_number_of(fkin::jacobian::Part::Linear)
        .is_infinite());
    // Puma wrist singularity (q5 = 0): zero manipulability, infinite condition.
    let puma = fkin::robots::by_name("puma560").unwrap();
    let mut data = Data::new(&puma);
    let mut jac = Jacobian::new(&puma, Reference::Body);
    let tip = puma.end_effector();
    compute_frame_jacobian(
        &puma,
        &mut data,
        &[0.1, -0.5, 0.8, 0.2, 0.0, -0.3],
        tip,
        &mut jac,
    )
    .unwrap();
    assert!(jac.manipulability() < 1e-12, "{}", jac.manipulability());
    assert!(jac.condition_number() > 1e12);
    compute_frame_jacobian(
        &puma,
        &mut data,
        &[0.1, -0.5, 0.8, 0.2, 0.4, -0.3],
        tip,
        &mut jac,
    )
    .unwrap();
    // Manipulability is the same in every reference (rotations and a shift
    // of the reference point leave det(J Jᵀ) unchanged for a 6×6 J).
    let w_body = jac.manipulability();
    assert!(w_body > 1e-4);
    for reference in [Reference::Space, Reference::Aligned] {
        jac.set_reference(reference);
        compute_frame_jacobian(
            &puma,
            &mut data,
            &[0.1, -0.5, 0.8, 0.2, 0.4, -0.3],
            tip,
            &mut jac,
        )
        .unwrap();
        assert!((jac.manipulability() - w_body).abs() < 1e-12 * w_body.max(1.0));
    }
}

#[test]
fn wrong_inputs_are_errors_not_panics() {
    let model = fkin::robots::by_name("ur5").unwrap();
    let other = fkin::robots::by_name("panda").unwrap();
    let mut data = Data::new(&model);
    let mut jac = Jacobian::new(&other, Reference::Space);
    let e = compute_frame_jacobian(&model, &mut data, &[0.0; 6], model.end_effector(), &mut jac);
    assert!(e.unwrap_err().to_string().contains("7 joint variables"));
    let mut jac = Jacobian::new(&model, Reference::Space);
    let e = compute_frame_jacobian(&model, &mut data, &[0.0; 5], model.end_effector(), &mut jac);
    assert!(e
        .unwrap_err()
        .to_string()
        .contains("expected 6 joint values"));
    let e = compute_frame_jacobian(&model, &mut data, &[0.0; 6], FrameId(999), &mut jac);
    assert!(e.unwrap_err().to_string().contains("not a frame"));
}
