//! Batched forward kinematics and Jacobians against the single-call path:
//! every built-in DH robot, a POE chain, fkin's test URDFs (every joint
//! kind, trees) and, under `scripts/conformance`, every example-robot-data
//! URDF; at zeros, limits, random and large angles.

use std::path::{Path, PathBuf};

use fkin::batch::{Batch, BatchData, BatchError, BatchJacobian, BatchJacobianData, Layout};
use fkin::jacobian::{compute_frame_jacobian, Columns, Jacobian, Reference};
use fkin::model::VariableKind;
use fkin::urdf::{self, ModelOptions};
use fkin::{forward_kinematics, forward_kinematics_frames, Data, FkError, FrameId, Model};

/// Largest deviation allowed between the batch and single-call poses, per
/// metre of the pose's size (a prismatic joint at 100 m scales rounding).
const TOLERANCE: f64 = 1e-12;

fn test_urdfs() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/urdf");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    assert!(files.len() >= 4, "test URDFs missing in {dir:?}");
    files
}

fn load(path: &Path, floating: bool) -> Model {
    let text = std::fs::read_to_string(path).unwrap();
    let options = if floating {
        ModelOptions::floating()
    } else {
        ModelOptions::default()
    };
    urdf::load_model(&text, &path.to_string_lossy(), &options).unwrap()
}

fn dh_robots() -> Vec<Model> {
    let mut models: Vec<Model> = [
        "puma560",
        "puma560-sdh",
        "planar2",
        "stanford",
        "ur5",
        "panda",
    ]
    .iter()
    .map(|n| fkin::robots::by_name(n).unwrap())
    .collect();
    // The same UR5 as a product of exponentials.
    let ur5 = &models[4];
    let chain = fkin::poe::PoeChain::from_model(ur5, ur5.end_effector()).unwrap();
    models.push(fkin::convert::poe_to_model(&chain).unwrap());
    models
}

/// Zeros, both limits, random values, and large angles (beyond the fast
/// sine's range too), row-major; an odd count so a partial block is tested.
fn configurations(model: &Model) -> Vec<f64> {
    let mut rows: Vec<Vec<f64>> = vec![model.neutral()];
    for pick in [0, 1] {
        let mut q = model.neutral();
        for (k, v) in model.variables().iter().enumerate() {
            let bound = if pick == 0 { v.lower } else { v.upper };
            if bound.is_finite() && v.kind != VariableKind::Quaternion {
                q[k] = bound;
            }
        }
        rows.push(q);
    }
    rows.extend(fkin::random::configurations(model, 61, 7));
    let large = [
        1e3,
        -2.5e3,
        12_345.678,
        -98_765.432,
        99_999.99,
        1.5e5,
        -3.0e7,
        1e12,
    ];
    for (r, base) in fkin::random::configurations(model, large.len(), 11)
        .into_iter()
        .enumerate()
    {
        let mut q = base;
        for (k, v) in model.variables().iter().enumerate() {
            if v.kind == VariableKind::Angle {
                q[k] = large[(r + k) % large.len()] + k as f64 * 0.37;
            }
        }
        rows.push(q);
    }
    rows.concat()
}

/// [`configurations`], and quaternions of any length, which are directions
/// to FK (not to a Jacobian by quaternion component, which grows as
/// 1 / length): tiny (their sum of squares underflows, subnormal
/// components too) and huge (it overflows).
fn fk_configurations(model: &Model) -> Vec<f64> {
    let mut rows = vec![configurations(model)];
    for (r, mut q) in fkin::random::configurations(model, 3, 13)
        .into_iter()
        .enumerate()
    {
        for (k, v) in model.variables().iter().enumerate() {
            if v.kind == VariableKind::Quaternion {
                q[k] *= [1e-300, 1e-310, 1e300][r];
            }
        }
        rows.push(q);
    }
    rows.concat()
}

/// Configurations in `qs` (a robot without joint values gets 5 empty ones).
fn count(model: &Model, qs: &[f64]) -> usize {
    qs.len().checked_div(model.nq()).unwrap_or(5)
}

/// The batch (every frame, 3 × 4) equals `forward_kinematics_frames`, row by row.
fn check_model(model: &Model, what: &str) -> usize {
    let nq = model.nq();
    let qs = fk_configurations(model);
    let n = count(model, &qs);
    let batch = Batch::all_frames(model, Layout::Pose34);
    let mut out = vec![f64::NAN; batch.output_len(n)];
    batch
        .run(&mut BatchData::new(&batch), &qs, &mut out)
        .unwrap();
    let mut data = Data::new(model);
    let nf = model.frames().len();
    let mut worst = 0.0f64;
    for r in 0..n {
        let q = &qs[r * nq..(r + 1) * nq];
        forward_kinematics_frames(model, &mut data, q).unwrap();
        for f in 0..nf {
            let t = &data.world_from_frame()[f];
            let o = &out[(r * nf + f) * 12..(r * nf + f + 1) * 12];
            let size = 1.0f64.max(t.translation.iter().fold(0.0, |m, x| m.max(x.abs())));
            for i in 0..3 {
                for k in 0..4 {
                    let want = if k < 3 {
                        t.rotation.0[i][k]
                    } else {
                        t.translation[i]
                    };
                    let d = (o[4 * i + k] - want).abs() / size;
                    worst = worst.max(d);
                    assert!(
                        d <= TOLERANCE,
                        "{what}: row {r} frame '{}' entry ({i},{k}): batch {} vs {want} (q = {q:?})",
                        model.frames()[f].name,
                        o[4 * i + k]
                    );
                }
            }
        }
    }
    // Positions only (the engine drops joints that cannot move a frame's
    // origin): every frame, and the end effector alone.
    for frames in [
        (0..nf).map(FrameId).collect::<Vec<_>>(),
        vec![model.end_effector()],
    ] {
        let batch = Batch::new(model, &frames, Layout::Position).unwrap();
        let mut out = vec![f64::NAN; batch.output_len(n)];
        batch
            .run(&mut BatchData::new(&batch), &qs, &mut out)
            .unwrap();
        for r in 0..n {
            let q = &qs[r * nq..(r + 1) * nq];
            forward_kinematics_frames(model, &mut data, q).unwrap();
            for (i, f) in frames.iter().enumerate() {
                let t = data.world_from_frame()[f.0].translation;
                let size = 1.0f64.max(t.iter().fold(0.0, |m, x| m.max(x.abs())));
                for k in 0..3 {
                    let d = (out[(r * frames.len() + i) * 3 + k] - t[k]).abs() / size;
                    worst = worst.max(d);
                    assert!(
                        d <= TOLERANCE,
                        "{what}: row {r} frame '{}' position {k}: batch {} vs {} (q = {q:?})",
                        model.frames()[f.0].name,
                        out[(r * frames.len() + i) * 3 + k],
                        t[k]
                    );
                }
            }
        }
    }
    eprintln!("{what}: {n} configurations × {nf} frames, worst {worst:.1e}");
    n * nf
}

#[test]
fn batch_equals_scalar_on_the_dh_and_poe_robots() {
    for model in dh_robots() {
        check_model(&model, model.name());
    }
}

#[test]
fn batch_equals_scalar_on_the_test_urdfs_with_every_joint_kind() {
    for path in test_urdfs() {
        for floating in [false, true] {
            let model = load(&path, floating);
            check_model(
                &model,
                &format!("{} (free flyer {floating})", path.display()),
            );
        }
    }
    // The joint kinds that file must cover for this test to mean anything.
    let model = load(&test_urdfs()[0], false);
    let types: Vec<&str> = model
        .joints()
        .iter()
        .map(|j| j.joint_type.urdf_name())
        .collect();
    for kind in ["floating", "planar", "continuous", "revolute", "prismatic"] {
        assert!(types.contains(&kind), "all_joint_types.urdf lacks {kind}");
    }
    assert!(model.joints().iter().any(|j| j.mimic.is_some()));
}

/// The AVX2 code compiled in AVX-512 registers (where the CPU has them)
/// gives the AVX2 context's bits: every frame in each layout, `f32`, and
/// the batched Jacobian, on every joint kind. Only these two levels are
/// switched here: the limit is process-wide, other tests compare runs with
/// each other bit for bit, and the portable code rounds differently.
#[test]
fn the_avx512_context_gives_the_avx2_contexts_bits() {
    use fkin::simd::{self, InstructionSet};
    let best = simd::current();
    let mut models: Vec<(String, Model)> = Vec::new();
    for path in test_urdfs() {
        for floating in [false, true] {
            models.push((
                format!("{} ({floating})", path.display()),
                load(&path, floating),
            ));
        }
    }
    models.extend(dh_robots().into_iter().map(|m| (m.name().to_string(), m)));
    let run = |model: &Model, set: InstructionSet| -> (Vec<u64>, Vec<u32>, InstructionSet) {
        simd::limit(Some(set));
        let used = simd::current();
        let qs = fk_configurations(model);
        let n = count(model, &qs);
        let mut bits = Vec::new();
        for layout in [Layout::Pose34, Layout::Pose44, Layout::Position] {
            let batch = Batch::all_frames(model, layout);
            let mut out = vec![0.0; batch.output_len(n)];
            batch
                .run(&mut BatchData::new(&batch), &qs, &mut out)
                .unwrap();
            bits.extend(out.iter().map(|v| v.to_bits()));
        }
        let batch = Batch::all_frames(model, Layout::Pose34);
        let mut single = vec![0.0f32; batch.output_len(n)];
        batch
            .run_f32(&mut BatchData::new(&batch), &qs, &mut single)
            .unwrap();
        if model.nq() > 0 {
            let qs = configurations(model);
            let n = count(model, &qs);
            let jac = BatchJacobian::new(
                model,
                model.end_effector(),
                Reference::Space,
                Columns::Velocity,
            )
            .unwrap();
            let mut out = vec![0.0; jac.output_len(n)];
            jac.run(&mut BatchJacobianData::new(&jac), &qs, &mut out)
                .unwrap();
            bits.extend(out.iter().map(|v| v.to_bits()));
        }
        simd::limit(None);
        (bits, single.iter().map(|v| v.to_bits()).collect(), used)
    };
    for (what, model) in &models {
        let (wide, wide32, used) = run(model, InstructionSet::Avx512);
        assert_eq!(used, best.min(InstructionSet::Avx512));
        let (narrow, narrow32, used) = run(model, InstructionSet::Avx2);
        assert_eq!(used, best.min(InstructionSet::Avx2));
        assert!(wide == narrow, "{what}: the AVX-512 context's poses differ");
        assert!(
            wide32 == narrow32,
            "{what}: the AVX-512 context's f32 poses differ"
        );
    }
    if best < InstructionSet::Avx512 {
        eprintln!(
            "note: this CPU has no AVX-512, so both runs took the {} path",
            best.name()
        );
    }
}

#[test]
fn batch_equals_scalar_on_helical_and_general_axes() {
    use fkin::model::{JointSpec, JointType, ModelBuilder};
    use fkin::Transform;
    let mut b = ModelBuilder::new("screws", "base");
    let kinds = [
        JointType::Helical {
            axis: [0.3, -0.4, 0.8],
            pitch: 0.05,
        },
        JointType::Revolute {
            axis: [0.0, 0.0, -1.0],
        },
        JointType::Prismatic {
            axis: [0.2, 0.7, -0.1],
        },
        JointType::Revolute {
            axis: [1.0, 2.0, 3.0],
        },
        JointType::Planar {
            normal: [0.0, 1.0, 1.0],
        },
        JointType::Continuous {
            axis: [-1.0, 0.0, 0.0],
        },
    ];
    let mut parent = b.root();
    for (k, t) in kinds.iter().enumerate() {
        let mut spec = JointSpec::new(
            format!("j{k}"),
            *t,
            Transform::from_xyz_rpy([0.1, -0.05 * k as f64, 0.2], [0.3, -0.2, 0.1 * k as f64]),
        );
        if k == 3 {
            spec.post = Transform::from_xyz_rpy([0.0, 0.1, 0.0], [0.5, 0.0, 0.0]);
        }
        parent = b.add_body(parent, spec, format!("l{k}")).unwrap();
    }
    b.add_frame("tip", parent, Transform::trans_x(0.3)).unwrap();
    let model = b.compile().unwrap();
    check_model(&model, "screws");
}

#[test]
fn batch_equals_scalar_on_exact_quarter_turn_origins_about_every_axis() {
    // Origins of 90°, 180° and -90° about x, y and z (the batch renames
    // and negates columns for them), before revolute and prismatic joints
    // along each axis, and a fixed joint's quarter turn for a frame.
    let turns = [
        "1.5707963267948966",
        "3.141592653589793",
        "-1.5707963267948966",
    ];
    let mut links = String::from(r#"<link name="l0"/>"#);
    let mut joints = String::new();
    let mut i = 0;
    for axis in 0..3 {
        for turn in turns {
            let mut rpy = ["0"; 3];
            rpy[axis] = turn;
            let kind = if i % 4 == 3 { "prismatic" } else { "revolute" };
            let dir = ["1 0 0", "0 1 0", "0 0 1"][(i + 1) % 3];
            links.push_str(&format!(r#"<link name="l{}"/>"#, i + 1));
            joints.push_str(&format!(
                r#"<joint name="j{i}" type="{kind}"><parent link="l{i}"/><child link="l{}"/><origin xyz="0.1 -0.2 0.3" rpy="{}"/><axis xyz="{dir}"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>"#,
                i + 1,
                rpy.join(" ")
            ));
            i += 1;
        }
    }
    links.push_str(r#"<link name="tool"/>"#);
    joints.push_str(&format!(
        r#"<joint name="tool_joint" type="fixed"><parent link="l{i}"/><child link="tool"/><origin xyz="0 0 0.05" rpy="0 1.5707963267948966 0"/></joint>"#
    ));
    let text = format!(r#"<robot name="quarters">{links}{joints}</robot>"#);
    let model = urdf::load_model(&text, "quarters.urdf", &ModelOptions::default()).unwrap();
    assert!(check_model(&model, "quarters") > 0);
}

#[test]
fn batch_equals_scalar_on_ball_and_mujoco_free_joints() {
    let model = crate::jacobian::synthetic_ball();
    let checked = check_model(&model, "balls");
    assert!(checked > 0);
    // Non-unit quaternions are normalised alike on both paths.
    let mut qs = configurations(&model);
    for (k, v) in qs.iter_mut().enumerate() {
        if model.variables()[k % model.nq()].kind == VariableKind::Quaternion {
            *v *= 3.5;
        }
    }
    let n = count(&model, &qs);
    let batch = Batch::all_frames(&model, Layout::Pose34);
    let mut out = vec![f64::NAN; batch.output_len(n)];
    batch
        .run(&mut BatchData::new(&batch), &qs, &mut out)
        .unwrap();
    let mut data = Data::new(&model);
    let nf = model.frames().len();
    for r in 0..n {
        forward_kinematics_frames(&model, &mut data, &qs[r * model.nq()..][..model.nq()]).unwrap();
        for f in 0..nf {
            let m = data.world_from_frame()[f].to_matrix();
            let o = &out[(r * nf + f) * 12..][..12];
            for i in 0..3 {
                for k in 0..4 {
                    let scale = 1.0f64.max(m[i][3].abs());
                    assert!((o[4 * i + k] - m[i][k]).abs() <= TOLERANCE * scale);
                }
            }
        }
    }
    check_jacobian(&model, "balls");
}

/// fkin's MJCF test models: MuJoCo's free joints, balls, several hinges
/// per body, joint offsets and refs.
#[cfg(feature = "mjcf")]
#[test]
fn batch_equals_scalar_on_the_mjcf_test_models() {
    for name in ["panda.xml", "humanoid.xml", "features.xml"] {
        let path = crate::mjcf::data_dir().join(name);
        let m = fkin::mjcf::load(&path, &Default::default()).unwrap();
        check_model(&m.model, name);
        check_jacobian(&m.model, name);
    }
}

/// A zero ball quaternion is reported by row and joint, as a floating one is.
#[test]
fn zero_ball_quaternion_is_reported_by_row_and_joint() {
    let model = crate::jacobian::synthetic_ball();
    let mut qs = fkin::random::configurations(&model, 3, 5).concat();
    let hip = model.variable_index("hip.qw").unwrap();
    for k in 0..4 {
        qs[model.nq() + hip + k] = 0.0;
    }
    let batch = Batch::all_frames(&model, Layout::Position);
    let mut out = vec![0.0; batch.output_len(3)];
    let err = batch
        .run(&mut BatchData::new(&batch), &qs, &mut out)
        .unwrap_err();
    assert_eq!(
        err,
        BatchError::Row {
            row: 1,
            source: FkError::ZeroQuaternion("hip".into()),
        }
    );
    assert!(out.iter().all(|v| *v == 0.0), "output written on error");
}

#[test]
fn an_overflowing_pose_is_an_error_by_row_as_in_the_single_call() {
    use fkin::dh::{Convention, DhRow, DhTable};
    let table = DhTable::new(
        "slides",
        Convention::Standard,
        vec![
            DhRow::prismatic(0.0, 0.0, 0.0, 0.0),
            DhRow::prismatic(0.0, 0.0, 0.0, 0.0),
        ],
    );
    let model = table.to_model().unwrap();
    let qs = [0.1, 0.2, 1.0, 2.0, 1e308, 1e308, 0.3, 0.4];
    // The single call refuses row 2.
    let mut data = Data::new(&model);
    let single = forward_kinematics(&model, &mut data, &qs[4..6]).unwrap_err();
    assert!(
        matches!(single, FkError::NonFiniteResult { .. }),
        "{single}"
    );
    for layout in [Layout::Position, Layout::Pose34, Layout::Pose44] {
        let batch = Batch::all_frames(&model, layout);
        let mut out = vec![0.0; batch.output_len(4)];
        let err = batch
            .run(&mut BatchData::new(&batch), &qs, &mut out)
            .unwrap_err();
        assert!(
            matches!(
                &err,
                BatchError::Row {
                    row: 2,
                    source: FkError::NonFiniteResult { .. }
                }
            ),
            "{err}"
        );
        let mut par = vec![0.0; batch.output_len(4)];
        assert_eq!(batch.run_parallel(&qs, &mut par).unwrap_err(), err);
        // f32 output: beyond its range is refused too (1e39 m).
        let big = [0.1, 0.2, 1e39, 0.0];
        let mut o32 = vec![0.0f32; batch.output_len(2)];
        let e32 = batch
            .run_f32(&mut BatchData::new(&batch), &big, &mut o32)
            .unwrap_err();
        assert!(matches!(e32, BatchError::Row { row: 1, .. }), "{e32}");
    }
    // Only the joints a batch evaluates are checked: a frame that the
    // overflowing slide does not move is finite, and not an error.
    let arm = DhTable::new(
        "arm",
        Convention::Standard,
        vec![
            DhRow::revolute(0.5, 0.0, 0.0, 0.0),
            DhRow::prismatic(0.0, 0.0, 0.0, 0.0),
        ],
    )
    .to_model()
    .unwrap();
    let link1 = arm.frame_id("link1").unwrap();
    let link2 = arm.frame_id("link2").unwrap();
    let rows = [0.3, 1e308, -0.2, 0.1];
    let batch = Batch::new(&arm, &[link1], Layout::Pose34).unwrap();
    let mut out = vec![0.0; batch.output_len(2)];
    batch
        .run(&mut BatchData::new(&batch), &rows, &mut out)
        .unwrap();
    let mut data = Data::new(&arm);
    let single = forward_kinematics(&arm, &mut data, &rows[..2]);
    assert!(single.is_err(), "the single call checks every joint");
    assert!((out[3] - 0.5 * 0.3f64.cos()).abs() < 1e-15, "{out:?}");
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
    let batch = Batch::new(&arm, &[link2], Layout::Pose34).unwrap();
    let mut out = vec![0.0; batch.output_len(2)];
    let err = batch
        .run(&mut BatchData::new(&batch), &rows, &mut out)
        .unwrap_err();
    assert!(matches!(err, BatchError::Row { row: 0, .. }), "{err}");
    // The joint blamed is the one whose value is too large, not the first
    // whose pose overflowed after it: the Stanford arm's prismatic q3.
    let stanford = fkin::robots::dh("stanford").unwrap().to_model().unwrap();
    let q = [0.3, 0.4, 1e300, 0.2, 0.1, 0.3];
    let mut data = Data::new(&stanford);
    let single = forward_kinematics(&stanford, &mut data, &q).unwrap_err();
    assert_eq!(single, FkError::NonFiniteResult { joint: "q3".into() });
    let reference =
        fkin::model::forward_kinematics_reference(&stanford, &mut data, &q).unwrap_err();
    assert_eq!(reference, single);
    // The batch's outputs overflow at 1e308; its hand frame rides on q6.
    let q = [0.3, 0.4, 1e308, 0.2, 0.1, 0.3];
    let batch = Batch::new(&stanford, &[stanford.end_effector()], Layout::Pose34).unwrap();
    let mut out = vec![0.0; batch.output_len(1)];
    let err = batch
        .run(&mut BatchData::new(&batch), &q, &mut out)
        .unwrap_err();
    assert_eq!(
        err,
        BatchError::Row {
            row: 0,
            source: single
        }
    );
    // Large rows still in range: no error.
    let batch = Batch::all_frames(&model, Layout::Position);
    let mut out = vec![0.0; batch.output_len(2)];
    batch
        .run(
            &mut BatchData::new(&batch),
            &[1e10, 1e10, -3.0, 4.0],
            &mut out,
        )
        .unwrap();
}

/// One frame, a list with repeats, every frame; 3 × 4, 4 × 4 and positions:
/// the same numbers in the documented places.
#[test]
fn every_output_choice_is_a_rearrangement_of_the_full_poses() {
    let model = load(&test_urdfs()[0], true);
    let nq = model.nq();
    let qs = configurations(&model);
    let n = qs.len() / nq;
    let all = Batch::all_frames(&model, Layout::Pose34);
    let mut full = vec![0.0; all.output_len(n)];
    all.run(&mut BatchData::new(&all), &qs, &mut full).unwrap();
    let nf = model.frames().len();
    let ee = model.end_effector();
    let list = [ee, FrameId(0), FrameId(nf - 1), ee, FrameId(nf / 2)];
    for layout in [Layout::Pose34, Layout::Pose44, Layout::Position] {
        for frames in [&list[..1], &list[..]] {
            let batch = Batch::new(&model, frames, layout).unwrap();
            let k = layout.values();
            assert_eq!(batch.values_per_configuration(), frames.len() * k);
            let mut out = vec![f64::NAN; batch.output_len(n)];
            batch
                .run(&mut BatchData::new(&batch), &qs, &mut out)
                .unwrap();
            for r in 0..n {
                for (i, f) in frames.iter().enumerate() {
                    let o = &out[(r * frames.len() + i) * k..][..k];
                    let m = &full[(r * nf + f.0) * 12..][..12];
                    let want: Vec<f64> = match layout {
                        Layout::Pose34 => m.to_vec(),
                        Layout::Pose44 => m.iter().copied().chain([0.0, 0.0, 0.0, 1.0]).collect(),
                        Layout::Position => vec![m[3], m[7], m[11]],
                    };
                    for (a, b) in o.iter().zip(&want) {
                        let size = 1.0f64.max(b.abs());
                        assert!((a - b).abs() <= TOLERANCE * size, "{layout:?} row {r}");
                    }
                }
            }
        }
    }
}

#[test]
fn parallel_results_are_bit_identical_for_any_thread_count() {
    let model = fkin::robots::by_name("panda").unwrap();
    let n = 3001;
    let qs: Vec<f64> = fkin::random::configurations(&model, n, 5).concat();
    let batch = Batch::all_frames(&model, Layout::Pose34);
    let mut serial = vec![0.0; batch.output_len(n)];
    batch
        .run(&mut BatchData::new(&batch), &qs, &mut serial)
        .unwrap();
    let jac = BatchJacobian::new(
        &model,
        model.end_effector(),
        Reference::Space,
        Columns::Velocity,
    )
    .unwrap();
    let mut jac_serial = vec![0.0; jac.output_len(n)];
    jac.run(&mut BatchJacobianData::new(&jac), &qs, &mut jac_serial)
        .unwrap();
    for threads in [1, 2, 3, 8] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut out = vec![0.0; batch.output_len(n)];
        pool.install(|| batch.run_parallel(&qs, &mut out)).unwrap();
        assert!(
            out.iter()
                .zip(&serial)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{threads} threads: poses differ"
        );
        let mut jout = vec![0.0; jac.output_len(n)];
        pool.install(|| jac.run_parallel(&qs, &mut jout)).unwrap();
        assert!(
            jout.iter()
                .zip(&jac_serial)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{threads} threads: Jacobians differ"
        );
    }
}

#[test]
fn f32_output_is_the_f64_output_rounded_in_every_layout_and_thread_count() {
    // A tree with every joint kind on a floating base, and a 7-joint arm;
    // 1001 rows: full lane groups, a partial one, several parallel chunks.
    let n = 1001;
    for model in [
        load(&test_urdfs()[0], true),
        fkin::robots::by_name("panda").unwrap(),
    ] {
        let qs: Vec<f64> = fkin::random::configurations(&model, n, 11).concat();
        let nf = model.frames().len();
        let some = [model.end_effector(), FrameId(0), FrameId(nf - 1)];
        for layout in [Layout::Pose34, Layout::Pose44, Layout::Position] {
            for batch in [
                Batch::all_frames(&model, layout),
                Batch::new(&model, &some, layout).unwrap(),
            ] {
                let mut wide = vec![0.0; batch.output_len(n)];
                let mut work = BatchData::new(&batch);
                batch.run(&mut work, &qs, &mut wide).unwrap();
                let mut narrow = vec![f32::NAN; batch.output_len(n)];
                batch.run_f32(&mut work, &qs, &mut narrow).unwrap();
                let bad = narrow
                    .iter()
                    .zip(&wide)
                    .position(|(a, b)| a.to_bits() != (*b as f32).to_bits());
                assert_eq!(bad, None, "{layout:?}: value {bad:?}");
                // Rounded to nearest: within half an f32 ulp of the f64 value.
                let worst = narrow
                    .iter()
                    .zip(&wide)
                    .map(|(a, b)| (f64::from(*a) - b).abs() / b.abs().max(1e-30))
                    .fold(0.0f64, f64::max);
                assert!(worst <= f64::from(f32::EPSILON) / 2.0, "{worst:e}");
                let mut par = vec![0.0f32; batch.output_len(n)];
                for threads in [1, 3] {
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .unwrap();
                    pool.install(|| batch.run_parallel_f32(&qs, &mut par))
                        .unwrap();
                    assert!(
                        par.iter()
                            .zip(&narrow)
                            .all(|(a, b)| a.to_bits() == b.to_bits()),
                        "{threads} threads"
                    );
                }
                // The same errors as the f64 output, and nothing written.
                let mut bad_q = qs.clone();
                bad_q[500 * model.nq()] = f64::NAN;
                let mut untouched = vec![-7.0f32; batch.output_len(n)];
                assert!(matches!(
                    batch.run_f32(&mut work, &bad_q, &mut untouched),
                    Err(BatchError::Row { row: 500, .. })
                ));
                assert!(matches!(
                    batch.run_parallel_f32(&bad_q, &mut untouched),
                    Err(BatchError::Row { row: 500, .. })
                ));
                assert!(untouched.iter().all(|&v| v == -7.0));
                assert!(matches!(
                    batch.run_f32(&mut work, &qs, &mut narrow[1..]),
                    Err(BatchError::OutputLength { .. })
                ));
            }
        }
    }
}

#[test]
fn bad_rows_are_reported_by_row_and_joint_and_leave_the_output_untouched() {
    let model = load(&test_urdfs()[0], false);
    let nq = model.nq();
    let n = 700;
    let mut qs: Vec<f64> = fkin::random::configurations(&model, n, 3).concat();
    let batch = Batch::all_frames(&model, Layout::Position);
    let mut out = vec![-7.0; batch.output_len(n)];
    // A NaN in row 600 and an infinity in row 300 (another parallel chunk):
    // the first by row is reported, with the variable as the scalar path names it.
    qs[600 * nq + 2] = f64::NAN;
    qs[300 * nq + nq - 1] = f64::INFINITY;
    let mut data = Data::new(&model);
    let scalar = forward_kinematics(&model, &mut data, &qs[300 * nq..301 * nq]).unwrap_err();
    let want = BatchError::Row {
        row: 300,
        source: scalar,
    };
    let mut work = BatchData::new(&batch);
    assert_eq!(batch.run(&mut work, &qs, &mut out), Err(want.clone()));
    assert_eq!(batch.run_parallel(&qs, &mut out), Err(want.clone()));
    assert!(
        out.iter().all(|&v| v == -7.0),
        "output written despite the error"
    );
    let msg = want.to_string();
    assert!(
        msg.starts_with("configuration 300: joint value")
            && msg.contains(&model.variables()[nq - 1].name),
        "{msg}"
    );
    // A zero quaternion.
    let fl = load(&test_urdfs()[0], false);
    let start = fl
        .variables()
        .iter()
        .position(|v| v.kind == VariableKind::Quaternion)
        .unwrap();
    let mut qz: Vec<f64> = fkin::random::configurations(&fl, 9, 4).concat();
    qz[5 * nq + start..5 * nq + start + 4].fill(0.0);
    let b = Batch::all_frames(&fl, Layout::Pose34);
    let mut o = vec![0.0; b.output_len(9)];
    match b.run(&mut BatchData::new(&b), &qz, &mut o) {
        Err(BatchError::Row {
            row: 5,
            source: FkError::ZeroQuaternion(name),
        }) => assert!(fl.joint_id(&name).is_some()),
        other => panic!("{other:?}"),
    }
    // Lengths.
    assert_eq!(
        batch.run(&mut work, &qs[..2 * nq + 1], &mut out),
        Err(BatchError::ConfigurationsLength {
            nq,
            got: 2 * nq + 1
        })
    );
    assert!(matches!(
        batch.run(&mut work, &qs[..2 * nq], &mut out),
        Err(BatchError::OutputLength {
            configurations: 2,
            ..
        })
    ));
    assert!(matches!(
        Batch::new(&model, &[FrameId(10_000)], Layout::Pose34),
        Err(BatchError::UnknownFrame { frame: 10_000, .. })
    ));
    // Empty input is fine.
    batch.run(&mut work, &[], &mut []).unwrap();
}

/// The batched Jacobian equals `compute_frame_jacobian` on every kind of robot.
fn check_jacobian(model: &Model, what: &str) {
    let nq = model.nq();
    let qs = configurations(model);
    let n = count(model, &qs);
    let mut data = Data::new(model);
    let frames = [model.end_effector(), FrameId(model.frames().len() / 2)];
    for frame in frames {
        for reference in [Reference::Space, Reference::Body, Reference::Aligned] {
            for columns in [Columns::Configuration, Columns::Velocity] {
                let bj = BatchJacobian::new(model, frame, reference, columns).unwrap();
                let nc = bj.ncols();
                let mut out = vec![f64::NAN; bj.output_len(n)];
                bj.run(&mut BatchJacobianData::new(&bj), &qs, &mut out)
                    .unwrap();
                let mut jac = Jacobian::with_columns(model, reference, columns);
                for r in 0..n {
                    let q = &qs[r * nq..(r + 1) * nq];
                    compute_frame_jacobian(model, &mut data, q, frame, &mut jac).unwrap();
                    let o = &out[r * 6 * nc..(r + 1) * 6 * nc];
                    let size = 1.0f64.max(jac.as_slice().iter().fold(0.0, |m, x| m.max(x.abs())));
                    for (k, (a, b)) in o.iter().zip(jac.as_slice()).enumerate() {
                        assert!(
                            (a - b).abs() <= TOLERANCE * size,
                            "{what} {reference:?} {columns:?} row {r} entry {k}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn batched_jacobian_equals_the_single_call_jacobian() {
    for model in dh_robots() {
        check_jacobian(&model, model.name());
    }
    for path in test_urdfs() {
        check_jacobian(&load(&path, true), &path.to_string_lossy());
    }
}

/// Every example-robot-data URDF listed by `scripts/conformance` (which
/// sets `FKIN_CONFORMANCE_DIR`), poses and Jacobians.
#[test]
fn batch_equals_scalar_on_every_conformance_urdf() {
    let Some(dir) = crate::common::conformance_dir("FKIN_CONFORMANCE_DIR") else {
        return;
    };
    let index: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(&dir).join("index.json")).expect("index.json"),
    )
    .expect("index JSON");
    let (mut robots, mut poses) = (0, 0);
    for case in index.as_array().expect("list") {
        let file = case["file"].as_str().expect("file");
        let floating = case["floating_base"].as_bool().unwrap_or(false);
        let text = std::fs::read_to_string(file).expect("URDF");
        let options = if floating {
            ModelOptions::floating()
        } else {
            ModelOptions::default()
        };
        // Files fkin rejects are checked (with their messages) by `conformance`.
        let Ok(model) = urdf::load_model(&text, file, &options) else {
            continue;
        };
        poses += check_model(&model, file);
        check_jacobian(&model, file);
        robots += 1;
    }
    eprintln!("batch = scalar on {robots} example-robot-data robots, {poses} frame poses");
    assert!(robots >= 50, "only {robots} robots compared");
}
