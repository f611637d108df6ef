//! The model builder and engine on synthetic robots: every joint kind,
//! mimic relations, trees, long chains, and bad input.

use fkin::math::{self, Rotation, Transform};
use fkin::model::{
    forward_kinematics_reference, JointSpec, JointType, Limits, MimicSpec, ModelBuilder, ModelError,
};
use fkin::{forward_kinematics_frames, random, Data, FkError, Model};

use crate::common::assert_close;

fn rev(name: &str, axis: [f64; 3], origin: Transform) -> JointSpec {
    JointSpec::new(name, JointType::Revolute { axis }, origin).with_limits(-3.0, 3.0)
}

/// A tree with every joint kind, negative and unaligned axes, a mimic
/// joint listed before its master, and a branch.
fn zoo() -> Model {
    let mut b = ModelBuilder::new("zoo", "base");
    let o = |x: f64, y: f64, z: f64, r: f64, p: f64, yw: f64| {
        Transform::from_xyz_rpy([x, y, z], [r, p, yw])
    };
    let root = b.root();
    let fl = JointSpec::new("free", JointType::Floating, o(0.1, 0.0, 0.5, 0.0, 0.0, 0.3));
    let torso = b.add_body(root, fl, "torso").unwrap();
    let pl = JointSpec::new(
        "slide",
        JointType::Planar {
            normal: [0.0, 1.0, 1.0],
        },
        o(0.0, 0.2, 0.0, 0.1, 0.0, 0.0),
    );
    let sled = b.add_body(torso, pl, "sled").unwrap();
    // Mimic before its master.
    let mut m = rev(
        "follower",
        [0.0, 0.0, -1.0],
        o(0.0, 0.1, 0.0, 0.0, 0.4, 0.0),
    );
    m.mimic = Some(MimicSpec {
        master: "shoulder".into(),
        multiplier: -1.5,
        offset: 0.2,
    });
    let f1 = b.add_body(sled, m, "finger").unwrap();
    let s = rev(
        "shoulder",
        [0.3, -0.2, 0.9],
        o(0.3, 0.0, 0.1, 0.2, -0.1, 0.5),
    );
    let arm = b.add_body(sled, s, "arm").unwrap();
    let e = JointSpec::new(
        "elbow",
        JointType::Continuous {
            axis: [0.0, 1.0, 0.0],
        },
        o(0.0, 0.0, 0.4, 0.0, 0.0, 0.0),
    );
    let fore = b.add_body(arm, e, "forearm").unwrap();
    let p = JointSpec::new(
        "extend",
        JointType::Prismatic {
            axis: [-1.0, 0.0, 0.0],
        },
        o(0.1, 0.0, 0.0, 0.0, 0.3, 0.0),
    )
    .with_limits(0.0, 0.5);
    let ext = b.add_body(fore, p, "extension").unwrap();
    let h = JointSpec::new(
        "screw",
        JointType::Helical {
            axis: [0.0, 0.6, 0.8],
            pitch: 0.01,
        },
        o(0.0, 0.0, 0.1, 0.0, 0.0, 0.0),
    );
    let nut = b.add_body(ext, h, "nut").unwrap();
    let fx = JointSpec::new("mount", JointType::Fixed, o(0.0, 0.05, 0.0, 0.0, 0.0, 1.0));
    let cam = b.add_body(nut, fx, "camera").unwrap();
    b.add_frame(
        "optical",
        cam,
        o(
            0.0,
            0.0,
            0.02,
            -std::f64::consts::FRAC_PI_2,
            0.0,
            -std::f64::consts::FRAC_PI_2,
        ),
    )
    .unwrap();
    let px = rev(
        "wrist_x",
        [-1.0, 0.0, 0.0],
        o(0.0, 0.0, 0.05, 0.0, 0.0, 0.0),
    );
    let w = b.add_body(fore, px, "wrist").unwrap();
    let py = rev("wrist_y", [0.0, 1.0, 0.0], Transform::IDENTITY);
    b.add_body(w, py, "hand").unwrap();
    let _ = f1;
    b.compile().unwrap()
}

#[test]
fn zoo_has_the_expected_variables() {
    let m = zoo();
    // free (7) + slide (3) + shoulder, elbow, extend, screw, wrist_x, wrist_y; follower is mimic.
    assert_eq!(m.nq(), 7 + 3 + 6);
    assert!(m.variable_index("follower").is_none());
    assert_eq!(m.variable_index("free.qw"), Some(6));
    assert_eq!(m.variable_index("slide.theta"), Some(9));
    assert!(m.frame_id("camera").is_some() && m.frame_id("optical").is_some());
    assert!(m.frame_id("mount").is_some());
}

#[test]
fn fast_loop_matches_reference_on_every_joint_kind() {
    let m = zoo();
    let (mut fast, mut slow) = (Data::new(&m), Data::new(&m));
    for q in random::configurations(&m, 200, 9) {
        forward_kinematics_frames(&m, &mut fast, &q).unwrap();
        forward_kinematics_reference(&m, &mut slow, &q).unwrap();
        for (i, (a, b)) in fast
            .world_from_frame()
            .iter()
            .zip(slow.world_from_frame())
            .enumerate()
        {
            assert_close(a, b, 1e-12, &m.frames()[i].name);
        }
    }
}

#[test]
fn mimic_joint_follows_its_master() {
    let m = zoo();
    let mut d = Data::new(&m);
    let mut q = m.neutral();
    let shoulder = m.variable_index("shoulder").unwrap();
    q[shoulder] = 0.4;
    forward_kinematics_frames(&m, &mut d, &q).unwrap();
    let sled = *d.frame(m.frame_id("sled").unwrap()).unwrap();
    let finger = *d.frame(m.frame_id("finger").unwrap()).unwrap();
    let value = -1.5 * 0.4 + 0.2;
    let origin = Transform::from_xyz_rpy([0.0, 0.1, 0.0], [0.0, 0.4, 0.0]);
    let expect = sled * origin * Transform::rot_z(-value);
    assert_close(&finger, &expect, 1e-12, "finger");
}

#[test]
fn planar_joint_moves_in_the_plane_normal_to_its_axis() {
    let mut b = ModelBuilder::new("p", "ground");
    let j = JointSpec::new(
        "xy",
        JointType::Planar {
            normal: [0.0, 0.0, 1.0],
        },
        Transform::IDENTITY,
    );
    b.add_body(b.root(), j, "puck").unwrap();
    let m = b.compile().unwrap();
    let mut d = Data::new(&m);
    forward_kinematics_frames(&m, &mut d, &[0.3, -0.2, 0.5]).unwrap();
    let t = d.frame(m.frame_id("puck").unwrap()).unwrap();
    let expect = Transform::new(Rotation::rot_z(0.5), [0.3, -0.2, 0.0]);
    assert_close(t, &expect, 1e-15, "planar");
}

#[test]
fn floating_joint_normalises_without_touching_the_caller() {
    let mut b = ModelBuilder::new("f", "world");
    b.add_body(
        b.root(),
        JointSpec::new("base", JointType::Floating, Transform::IDENTITY),
        "body",
    )
    .unwrap();
    let m = b.compile().unwrap();
    let mut d = Data::new(&m);
    let q = vec![1.0, 2.0, 3.0, 0.0, 0.0, 2.0, 2.0]; // |quat| = 2√2: 90° about z
    let before = q.clone();
    forward_kinematics_frames(&m, &mut d, &q).unwrap();
    assert_eq!(q, before);
    let t = d.frame(m.frame_id("body").unwrap()).unwrap();
    let expect = Transform::new(
        Rotation::rot_z(std::f64::consts::FRAC_PI_2),
        [1.0, 2.0, 3.0],
    );
    assert_close(t, &expect, 1e-15, "floating");
    let zero = vec![1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(
        forward_kinematics_frames(&m, &mut d, &zero),
        Err(FkError::ZeroQuaternion("base".into()))
    );
}

#[test]
fn long_random_chains_stay_orthonormal() {
    let mut b = ModelBuilder::new("long", "l0");
    let mut rng = random::SplitMix64::new(77);
    let mut parent = b.root();
    for i in 0..500 {
        let axis = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let o = Transform::from_xyz_rpy(
            [
                rng.uniform(-0.1, 0.1),
                rng.uniform(-0.1, 0.1),
                rng.uniform(0.0, 0.2),
            ],
            [
                rng.uniform(-3.0, 3.0),
                rng.uniform(-1.5, 1.5),
                rng.uniform(-3.0, 3.0),
            ],
        );
        let kind = if i % 3 == 0 {
            JointType::Revolute {
                axis: [0.0, 0.0, 1.0],
            }
        } else {
            JointType::Revolute { axis }
        };
        parent = b
            .add_body(
                parent,
                JointSpec::new(format!("j{i}"), kind, o),
                format!("l{}", i + 1),
            )
            .unwrap();
    }
    let m = b.compile().unwrap();
    let mut d = Data::new(&m);
    let (mut slow, mut worst) = (Data::new(&m), 0.0f64);
    for q in random::configurations(&m, 5, 8) {
        forward_kinematics_frames(&m, &mut d, &q).unwrap();
        forward_kinematics_reference(&m, &mut slow, &q).unwrap();
        for t in d.world_from_joint() {
            worst = worst.max(t.rotation.orthonormality_error());
        }
        let last = d.world_from_joint().len() - 1;
        assert_close(
            &d.world_from_joint()[last],
            &slow.world_from_joint()[last],
            1e-10,
            "end of chain",
        );
    }
    assert!(worst < 1e-12, "orthonormality error {worst:e}");
}

#[test]
fn bad_input_is_rejected_with_a_reason() {
    let m = zoo();
    let mut d = Data::new(&m);
    assert_eq!(
        forward_kinematics_frames(&m, &mut d, &[0.0; 3]),
        Err(FkError::ConfigurationLength {
            expected: 16,
            got: 3
        })
    );
    let mut q = m.neutral();
    q[11] = f64::NAN;
    assert!(matches!(
        forward_kinematics_frames(&m, &mut d, &q),
        Err(FkError::NonFinite { index: 11, .. })
    ));
    let other = fkin::robots::by_name("puma560").unwrap();
    let mut wrong = Data::new(&other);
    assert_eq!(
        forward_kinematics_frames(&m, &mut wrong, &m.neutral()),
        Err(FkError::DataMismatch)
    );

    let build = |f: &dyn Fn(&mut ModelBuilder)| {
        let mut b = ModelBuilder::new("bad", "base");
        f(&mut b);
        b.compile()
    };
    let r = build(&|b| {
        b.add_body(
            b.root(),
            rev("j", [0.0, 0.0, 1.0], Transform::IDENTITY),
            "a",
        )
        .unwrap();
        b.add_body(
            b.root(),
            rev("j", [0.0, 0.0, 1.0], Transform::IDENTITY),
            "b",
        )
        .unwrap();
    });
    assert_eq!(r.unwrap_err(), ModelError::DuplicateJoint("j".into()));
    let r = build(&|b| {
        b.add_body(
            b.root(),
            rev("j", [0.0, 0.0, 0.0], Transform::IDENTITY),
            "a",
        )
        .unwrap();
    });
    assert!(matches!(r, Err(ModelError::BadAxis { .. })));
    let r = build(&|b| {
        let mut j = rev("j", [0.0, 0.0, 1.0], Transform::IDENTITY);
        j.limits = Some(Limits::new(1.0, -1.0));
        b.add_body(b.root(), j, "a").unwrap();
    });
    assert!(matches!(r, Err(ModelError::BadLimits { .. })));
    let r = build(&|b| {
        let mut j = rev("j", [0.0, 0.0, 1.0], Transform::IDENTITY);
        j.mimic = Some(MimicSpec {
            master: "ghost".into(),
            multiplier: 1.0,
            offset: 0.0,
        });
        b.add_body(b.root(), j, "a").unwrap();
    });
    assert!(matches!(r, Err(ModelError::UnknownMimicMaster { .. })));
    let r = build(&|b| {
        let mut j1 = rev("j1", [0.0, 0.0, 1.0], Transform::IDENTITY);
        j1.mimic = Some(MimicSpec {
            master: "j2".into(),
            multiplier: 1.0,
            offset: 0.0,
        });
        let mut j2 = rev("j2", [0.0, 0.0, 1.0], Transform::IDENTITY);
        j2.mimic = Some(MimicSpec {
            master: "j1".into(),
            multiplier: 1.0,
            offset: 0.0,
        });
        let a = b.add_body(b.root(), j1, "a").unwrap();
        b.add_body(a, j2, "b").unwrap();
    });
    assert!(matches!(r, Err(ModelError::MimicCycle(_))), "{r:?}");
    let mut t = Transform::IDENTITY;
    t.rotation.0[0][0] = 2.0;
    let r = build(&|b| {
        b.add_body(b.root(), rev("j", [0.0, 0.0, 1.0], t), "a")
            .unwrap();
    });
    assert!(matches!(r, Err(ModelError::BadTransform { .. })));
    let _ = math::norm([1.0, 0.0, 0.0]);
}

#[test]
fn limits_and_names() {
    let m = fkin::robots::by_name("puma560").unwrap();
    let q = m
        .configuration_from_names(&m.neutral(), [("q2", 0.5), ("q6", -1.0)])
        .unwrap();
    assert_eq!(q, vec![0.0, 0.5, 0.0, 0.0, 0.0, -1.0]);
    let e = m
        .configuration_from_names(&m.neutral(), [("elbow", 1.0)])
        .unwrap_err();
    assert!(e.to_string().contains("q1, q2"), "{e}");
    // Craig's table has no limits; Robotics Toolbox's Puma has its qlim.
    assert!(m
        .limit_violations(&[3.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap()
        .is_empty());
    let rtb = fkin::robots::by_name("puma560-sdh").unwrap();
    let v = rtb
        .limit_violations(&[3.0, -1.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap();
    let names: Vec<&str> = v.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["q1", "q2"]); // ±160°, −45…225°
}

#[test]
fn model_is_shared_between_threads_and_data_is_per_thread() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Model>();
    send_sync::<Data>();
    let model = fkin::robots::by_name("panda").unwrap();
    let qs = random::configurations(&model, 64, 3);
    let mut serial = Data::new(&model);
    let expect: Vec<Transform> = qs
        .iter()
        .map(|q| {
            forward_kinematics_frames(&model, &mut serial, q).unwrap();
            *serial.frame(model.end_effector()).unwrap()
        })
        .collect();
    let got: Vec<Transform> = std::thread::scope(|s| {
        let handles: Vec<_> = qs
            .chunks(16)
            .map(|chunk| {
                let model = &model;
                s.spawn(move || {
                    let mut d = Data::new(model);
                    chunk
                        .iter()
                        .map(|q| {
                            forward_kinematics_frames(model, &mut d, q).unwrap();
                            *d.frame(model.end_effector()).unwrap()
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert_eq!(got, expect);
}

/// A robot of fixed joints only has an empty configuration; the loop must
/// not read a value for the universe.
#[test]
fn regression_model_without_moving_joints() {
    let mut b = ModelBuilder::new("rigid", "base");
    let j = JointSpec::new("weld", JointType::Fixed, Transform::trans_z(0.3));
    b.add_body(b.root(), j, "plate").unwrap();
    let m = b.compile().unwrap();
    assert_eq!(m.nq(), 0);
    let mut d = Data::new(&m);
    forward_kinematics_frames(&m, &mut d, &[]).unwrap();
    assert_close(
        d.frame(m.frame_id("plate").unwrap()).unwrap(),
        &Transform::trans_z(0.3),
        0.0,
        "plate",
    );
}

#[test]
fn chain_fk_matches_full_fk_on_the_support() {
    let m = zoo();
    let (mut full, mut chain) = (Data::new(&m), Data::new(&m));
    for q in random::configurations(&m, 50, 21) {
        fkin::forward_kinematics(&m, &mut full, &q).unwrap();
        for j in 1..m.joints().len() {
            let id = fkin::JointId(j);
            fkin::model::forward_kinematics_chain(&m, &mut chain, &q, id).unwrap();
            for s in m.support(id).unwrap() {
                assert_close(
                    &chain.world_from_joint()[s.0],
                    &full.world_from_joint()[s.0],
                    0.0,
                    "support",
                );
            }
        }
    }
}
