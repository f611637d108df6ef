//! Workspace analysis against workspaces known in closed form.

#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;

use fkin::dh::{Convention, DhRow, DhTable};
use fkin::math::{norm, Transform};
use fkin::model::{JointSpec, JointType};
use fkin::workspace::{
    analyse, analyse_cancellable, analyse_into, default_voxel, hull, DexteritySpec, DirectionBins,
    PointSink, Workspace, WorkspaceError, WorkspaceSpec, WorkspaceWarning,
};
use fkin::{Model, ModelBuilder};

fn planar(l1: f64, l2: f64, q2: Option<(f64, f64)>) -> Model {
    let mut r2 = DhRow::revolute(l2, 0.0, 0.0, 0.0);
    if let Some((lo, hi)) = q2 {
        r2 = r2.limits(lo, hi);
    }
    let rows = vec![DhRow::revolute(l1, 0.0, 0.0, 0.0), r2];
    DhTable::new("planar", Convention::Standard, rows)
        .to_model()
        .unwrap()
}

fn run(model: &Model, samples: u64, voxel: f64, keep: bool) -> Workspace {
    let mut spec = WorkspaceSpec::new(model).unwrap();
    spec.samples = samples;
    spec.voxel = voxel;
    spec.keep_points = keep;
    spec.seed = 11;
    analyse(model, &spec, &|_| {}).unwrap()
}

#[track_caller]
fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let rel = (got - want).abs() / want;
    assert!(rel <= tol, "{what}: {got} vs {want} ({:.2} %)", rel * 100.0);
}

#[test]
fn planar_two_link_covers_the_annulus() {
    let (l1, l2) = (1.0, 0.4);
    let model = planar(l1, l2, None);
    let ws = run(&model, 1_000_000, 0.01, true);
    let plane = ws.plane.expect("a planar workspace");
    assert_eq!(plane.normal_axis, 2);
    // Annulus between |l1 − l2| and l1 + l2: area 4π l1 l2.
    assert_rel(plane.area, 4.0 * PI * l1 * l2, 0.02, "pixel area");
    assert!(plane.interior_area < 4.0 * PI * l1 * l2 && 4.0 * PI * l1 * l2 < plane.area);
    assert_rel(
        plane.interior_area,
        4.0 * PI * l1 * l2,
        0.02,
        "interior pixel area",
    );
    let (inner, outer) = ((l1 - l2).abs(), l1 + l2);
    for p in &ws.points {
        let r = norm(*p);
        assert!(r >= inner - 1e-12 && r <= outer + 1e-12, "{p:?} at r = {r}");
    }
    assert!(ws.reach[0] >= inner - 1e-12 && ws.reach[0] < inner + 0.01);
    assert!(ws.reach[1] <= outer + 1e-12 && ws.reach[1] > outer - 0.01);
    // The hull is the outer disc (a polygon inscribed in it).
    let hull = plane.hull_area.unwrap();
    assert!(hull <= PI * outer * outer && hull > 0.995 * PI * outer * outer);
}

#[test]
fn planar_equal_links_cover_the_full_disc() {
    let l = 0.7;
    let model = planar(l, l, None);
    let ws = run(&model, 1_000_000, 0.01, false);
    let plane = ws.plane.expect("a planar workspace");
    assert_rel(plane.area, PI * (2.0 * l) * (2.0 * l), 0.02, "disc area");
    assert!(ws.reach[0] < 0.01, "reaches the base: {}", ws.reach[0]);
}

#[test]
fn joint_limits_shrink_the_annulus_as_predicted() {
    // q1 all round, q2 in [a, b] within [0, π]: radii r(q2)² = l1² + l2² +
    // 2 l1 l2 cos q2, so the area is π · 2 l1 l2 (cos a − cos b).
    let (l1, l2, a, b) = (1.0, 0.5, 0.5, 2.0);
    let model = planar(l1, l2, Some((a, b)));
    let ws = run(&model, 1_000_000, 0.01, false);
    let want = PI * 2.0 * l1 * l2 * (a.cos() - b.cos());
    let full = 4.0 * PI * l1 * l2;
    let area = ws.plane.unwrap().area;
    assert_rel(area, want, 0.02, "limited area");
    assert!(area < 0.7 * full);
    let r = |q: f64| (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * q.cos()).sqrt();
    assert!(ws.reach[0] >= r(b) - 1e-12 && ws.reach[0] < r(b) + 0.01);
    assert!(ws.reach[1] <= r(a) + 1e-12 && ws.reach[1] > r(a) - 0.01);
}

fn cartesian(lim: [(f64, f64); 3]) -> Model {
    let mut b = ModelBuilder::new("cartesian", "base");
    let mut parent = b.root();
    for (k, (lo, hi)) in lim.iter().enumerate() {
        let mut axis = [0.0; 3];
        axis[k] = 1.0;
        let j = JointSpec::new(
            format!("j{k}"),
            JointType::Prismatic { axis },
            Transform::IDENTITY,
        )
        .with_limits(*lo, *hi);
        parent = b.add_body(parent, j, format!("l{k}")).unwrap();
    }
    b.compile().unwrap()
}

#[test]
fn cartesian_robot_covers_its_box() {
    // Ends chosen so that each boundary voxel overlaps the box by ≥ 30 %.
    let lim = [(0.013, 0.467), (-0.236, 0.118), (0.104, 0.395)];
    let s = 0.05;
    let model = cartesian(lim);
    let ws = run(&model, 200_000, s, false);
    let cells: f64 = lim
        .iter()
        .map(|(lo, hi)| (hi / s).floor() - (lo / s).floor() + 1.0)
        .product();
    assert_eq!(ws.voxels.count() as f64, cells, "voxels touched by the box");
    let interior: f64 = lim
        .iter()
        .map(|(lo, hi)| (hi / s).floor() - (lo / s).floor() - 1.0)
        .product();
    assert_eq!(ws.interior_volume, interior * s * s * s);
    // Voxel error: the voxel volume bounds the box from above.
    let vol: f64 = lim.iter().map(|(lo, hi)| hi - lo).product();
    assert!(ws.interior_volume <= vol && vol <= ws.voxel_volume);
    let hull = ws.hull.unwrap().measure;
    assert!(hull <= vol && hull > 0.97 * vol, "hull {hull} vs box {vol}");
    for k in 0..3 {
        assert!(ws.bbox[0][k] >= lim[k].0 && ws.bbox[1][k] < lim[k].1);
    }
}

fn puma_spec(model: &Model, threads: usize) -> WorkspaceSpec {
    let mut spec = WorkspaceSpec::new(model).unwrap();
    spec.samples = 30_000;
    spec.voxel = 0.05;
    spec.seed = 42;
    spec.keep_points = true;
    spec.threads = Some(threads);
    spec.density = true;
    spec.dexterity = Some(DexteritySpec {
        factor: 4,
        bins: DirectionBins::new(3).unwrap(),
        threshold: 0.5,
    });
    spec
}

#[test]
fn same_seed_gives_identical_results_for_any_thread_count() {
    let model = fkin::robots::by_name("puma560").unwrap();
    let one = analyse(&model, &puma_spec(&model, 1), &|_| {}).unwrap();
    for threads in [2, 5] {
        let many = analyse(&model, &puma_spec(&model, threads), &|_| {}).unwrap();
        assert!(one == many, "{threads} threads differ from one");
    }
    let mut other = puma_spec(&model, 2);
    other.seed = 43;
    let other = analyse(&model, &other, &|_| {}).unwrap();
    assert_ne!(one.points, other.points);
    assert!(one.hull.is_some() && one.dexterity.is_some());
}

/// The sampler, the voxel marking and the hull filter compiled in AVX-512
/// registers (where the CPU has them) give what their AVX2 context gives,
/// bit for bit (only these two levels: see the batch test of the same
/// name).
#[test]
fn the_avx512_context_gives_the_avx2_contexts_workspace() {
    use fkin::simd::{self, InstructionSet};
    let model = fkin::robots::by_name("puma560").unwrap();
    let mut spec = puma_spec(&model, 2);
    spec.samples = 3 * fkin::workspace::ROUND;
    simd::limit(Some(InstructionSet::Avx512));
    let wide = analyse(&model, &spec, &|_| {}).unwrap();
    simd::limit(Some(InstructionSet::Avx2));
    let narrow = analyse(&model, &spec, &|_| {}).unwrap();
    simd::limit(None);
    assert!(wide == narrow, "the AVX-512 context's workspace differs");
    assert!(wide.hull.is_some() && wide.points.len() as u64 == spec.samples);
}

#[test]
fn a_long_runs_early_final_hull_is_the_same_for_any_thread_count() {
    // Four rounds and more: the final hull is begun beside the last full
    // round and then given the points that improved a bin, so it holds
    // more candidates than there are bins.
    // An elbow arm of three joints: the cheapest solid workspace.
    let rows = vec![
        DhRow::revolute(0.0, PI / 2.0, 0.3, 0.0),
        DhRow::revolute(0.5, 0.0, 0.0, 0.0),
        DhRow::revolute(0.4, 0.0, 0.0, 0.0),
    ];
    let model = DhTable::new("elbow", Convention::Standard, rows)
        .to_model()
        .unwrap();
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 4 * fkin::workspace::ROUND + 1000;
    spec.voxel = 0.1;
    spec.threads = Some(1);
    let one = analyse(&model, &spec, &|_| {}).unwrap();
    spec.threads = Some(2);
    let two = analyse(&model, &spec, &|_| {}).unwrap();
    assert!(one == two, "2 threads differ from one");
    let h = one.hull.unwrap();
    assert!(h.candidates > 6 * 48 * 48, "{h:?}");
    assert!(h.vertices <= h.candidates);
}

#[test]
fn points_stay_within_the_reach_bound() {
    let model = fkin::robots::by_name("stanford").unwrap();
    let ws = run(&model, 20_000, 0.05, true);
    for p in &ws.points {
        assert!(norm(*p) <= ws.bound, "{p:?} beyond {}", ws.bound);
    }
    assert!(ws.reach[1] > 0.5 * ws.bound);
}

#[test]
fn until_stable_stops_early_on_a_prefix_of_the_samples() {
    let model = planar(1.0, 0.5, None);
    let full = run(&model, 1 << 17, 0.05, true);
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 1 << 17;
    spec.voxel = 0.05;
    spec.keep_points = true;
    spec.seed = 11;
    spec.until_stable = Some(0.01);
    let early = analyse(&model, &spec, &|_| {}).unwrap();
    assert_eq!(early.stability, Some((0.01, true)));
    assert!(early.samples < full.samples);
    assert_eq!(early.points[..], full.points[..early.samples as usize]);
    let last = early.convergence.last().unwrap();
    assert!(last.relative_change.unwrap() < 0.01);
    // The convergence record doubles.
    for w in full.convergence.windows(2) {
        assert_eq!(w[1].samples, 2 * w[0].samples);
    }
    // Stopped at a looser tolerance it asked for, a run is not warned to be
    // unsettled by its change (with more samples advised, against the
    // stop it asked for); the same run without that tolerance is. The
    // full run has ≈ 47 samples a voxel; its last change is set to 3 %.
    let frame = model.end_effector();
    let unsettled = |ws: &fkin::workspace::Workspace| {
        fkin::workspace::warnings(&model, frame, ws)
            .iter()
            .any(|w| matches!(w, fkin::workspace::WorkspaceWarning::NotSettled { .. }))
    };
    let mut loose = full.clone();
    let last = loose.convergence.last_mut().unwrap();
    assert!(loose.samples as f64 >= 20.0 * last.cells as f64, "{last:?}");
    last.relative_change = Some(0.03);
    assert!(unsettled(&loose));
    loose.stability = Some((0.05, true));
    assert!(!unsettled(&loose));
    // Not met, or met at a tighter tolerance than the change: warned.
    loose.stability = Some((0.05, false));
    assert!(unsettled(&loose));
    loose.stability = Some((0.02, true));
    assert!(unsettled(&loose));
}

#[test]
fn dexterity_of_a_spherical_wrist_is_high_near_the_middle_of_reach() {
    let model = fkin::robots::by_name("puma560").unwrap();
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 200_000;
    spec.voxel = 0.05;
    spec.hull = false;
    let bins = DirectionBins::new(2).unwrap();
    spec.dexterity = Some(DexteritySpec {
        factor: 5,
        bins,
        threshold: 0.75,
    });
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    let d = ws.dexterity.clone().unwrap();
    assert!(d.dexterous_volume > 0.0 && d.dexterous_volume <= ws.voxel_volume);
    assert!(d.cells.iter().any(|c| c.1.count_ones() == bins.count()));
    assert!(d.mean_coverage > 0.0 && d.mean_coverage <= 1.0);
}

#[test]
fn bad_input_is_an_error() {
    let model = cartesian([(0.0, 1.0); 3]);
    let mut b = ModelBuilder::new("slider", "base");
    let root = b.root();
    b.add_body(
        root,
        JointSpec::new(
            "s",
            JointType::Prismatic {
                axis: [1.0, 0.0, 0.0],
            },
            Transform::IDENTITY,
        ),
        "l",
    )
    .unwrap();
    let slider = b.compile().unwrap();
    assert_eq!(
        WorkspaceSpec::new(&slider).unwrap_err(),
        WorkspaceError::UnboundedLength("s".into())
    );
    let r = fkin::workspace::sampling_ranges(&slider, &[("s".into(), -0.2, 0.3)]).unwrap();
    assert_eq!(r, vec![(-0.2, 0.3)]);
    assert!(matches!(
        fkin::workspace::sampling_ranges(&model, &[("nope".into(), 0.0, 1.0)]),
        Err(WorkspaceError::UnknownVariable { .. })
    ));
    assert!(matches!(
        fkin::workspace::sampling_ranges(&model, &[("j0".into(), 1.0, 0.0)]),
        Err(WorkspaceError::BadRange { .. })
    ));
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.voxel = 0.0;
    assert_eq!(
        analyse(&model, &spec, &|_| {}).unwrap_err(),
        WorkspaceError::BadVoxel(0.0)
    );
    spec.voxel = 0.1;
    spec.samples = 0;
    assert_eq!(
        analyse(&model, &spec, &|_| {}).unwrap_err(),
        WorkspaceError::NoSamples
    );
    // A stability tolerance of 1 (100 %) or more stops at any doubling: it
    // is refused, as 0 and negative ones are ("2" meant as 2 % stopped at
    // 8 192 samples and said "met").
    spec.samples = 1000;
    for t in [0.0, -0.1, 1.0, 2.0, f64::NAN] {
        spec.until_stable = Some(t);
        assert!(
            matches!(
                analyse(&model, &spec, &|_| {}),
                Err(WorkspaceError::BadParameter { .. })
            ),
            "{t}"
        );
    }
}

#[test]
fn streamed_hull_is_within_1e_3_of_the_hull_of_every_sample() {
    for name in ["puma560", "ur5", "stanford", "panda"] {
        let model = fkin::robots::by_name(name).unwrap();
        let mut spec = WorkspaceSpec::new(&model).unwrap();
        spec.samples = 100_000;
        spec.keep_points = true;
        let ws = analyse(&model, &spec, &|_| {}).unwrap();
        let exact = hull::hull_volume(&ws.points).unwrap();
        let ours = ws.hull.unwrap();
        let rel = (ours.measure - exact.measure).abs() / exact.measure;
        eprintln!(
            "{name}: hull {} ({} vertices) vs exact {} ({} vertices): relative {rel:.2e}",
            ours.measure, ours.vertices, exact.measure, exact.vertices
        );
        assert!(rel <= 1e-3, "{name}: {} vs {}", ours.measure, exact.measure);
        // Built from one point per direction bin at most.
        assert!(ours.candidates <= 6 * 48 * 48, "{}", ours.candidates);
    }
}

#[test]
fn dexterous_volume_never_exceeds_the_reachable_volume() {
    // Puma with a2 = 0.40: the case where a coarser dexterity grid gave
    // more dexterous than reachable volume.
    let table = fkin::robots::puma560();
    let mut t = table.clone();
    t.rows[2].a = 0.40;
    let model = t.to_model().unwrap();
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 200_000;
    spec.dexterity = Some(DexteritySpec {
        factor: 2,
        bins: DirectionBins::new(4).unwrap(),
        threshold: 0.0,
    });
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    let d = ws.dexterity.unwrap();
    // Threshold 0: every reached voxel is dexterous, exactly the voxel volume.
    assert_eq!(d.dexterous_volume, ws.voxel_volume);
    spec.dexterity = Some(DexteritySpec {
        factor: 2,
        bins: DirectionBins::new(4).unwrap(),
        threshold: 0.5,
    });
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    let d = ws.dexterity.unwrap();
    assert!(d.dexterous_volume > 0.0 && d.dexterous_volume < ws.voxel_volume);
}

#[test]
fn default_voxel_does_not_depend_on_the_sample_count() {
    let model = fkin::robots::by_name("puma560").unwrap();
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    let v = spec.voxel;
    for n in [1, 2, 10, 5000, 1_000_000_000] {
        spec.samples = n;
        assert_eq!(default_voxel(&model, &spec).unwrap(), v);
    }
    // Round and about 1/40 of the reach's extent (1.76 m).
    assert_eq!(v, 0.05);
    // The UR5's pilot of one or two samples once gave 0.02 and 0.005 m.
    let ur5 = fkin::robots::by_name("ur5").unwrap();
    let mut spec = WorkspaceSpec::new(&ur5).unwrap();
    for n in [1, 2, 100, 1_000_000] {
        spec.samples = n;
        assert_eq!(default_voxel(&ur5, &spec).unwrap(), 0.05, "{n} samples");
    }
}

#[test]
fn unreliable_volumes_and_unlimited_joints_are_warned() {
    let model = fkin::robots::by_name("puma560").unwrap();
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 10;
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    assert!(
        ws.warnings
            .iter()
            .any(|w| matches!(w, WorkspaceWarning::NotSettled { .. })),
        "{:?}",
        ws.warnings
    );
    let names = ws.warnings.iter().find_map(|w| match w {
        WorkspaceWarning::UnlimitedAngles { names } => Some(names.clone()),
        _ => None,
    });
    assert_eq!(names.unwrap().len(), 6);
    // At 10⁵ the voxels are still filling: the advice is samples of the
    // order that settles (10⁶, below), not the 10⁸ that extrapolating the
    // early, fast-falling change at the late, slow rate asked for.
    spec.samples = 100_000;
    spec.hull = false;
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    let suggested = ws.warnings.iter().find_map(|w| match w {
        WorkspaceWarning::NotSettled {
            suggested_samples, ..
        } => Some(*suggested_samples),
        _ => None,
    });
    let suggested = suggested.expect("10⁵ samples are not settled");
    assert!(
        (2e5..=2e6).contains(&suggested),
        "suggested {suggested:e} samples"
    );
    // Settled at the default: no volume warning.
    spec.samples = 1_000_000;
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    assert!(!ws
        .warnings
        .iter()
        .any(|w| matches!(w, WorkspaceWarning::NotSettled { .. })));
    // A coarse voxel is said to be coarse.
    spec.voxel = 0.5;
    spec.samples = 10_000;
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    assert!(ws
        .warnings
        .iter()
        .any(|w| matches!(w, WorkspaceWarning::CoarseVoxel { .. })));
}

#[test]
fn voxels_too_fine_or_too_coarse_are_refused_before_sampling() {
    let model = planar(1.0, 0.5, None);
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    for v in [1e-9, 5e-5, 1e-300] {
        spec.voxel = v;
        match analyse(&model, &spec, &|_| panic!("sampled")) {
            Err(WorkspaceError::VoxelTooFine { min_voxel, .. }) => {
                assert!(min_voxel > v && min_voxel < 0.01, "{min_voxel}");
            }
            other => panic!("{v}: {other:?}"),
        }
    }
    spec.voxel = 1e300;
    let Err(WorkspaceError::VoxelTooCoarse { reach, .. }) = analyse(&model, &spec, &|_| {}) else {
        panic!("a voxel of 1e300 m was accepted");
    };
    // Just past the reach is refused too, and the voxel the error suggests
    // is accepted: the check and its message agree.
    spec.voxel = reach * 1.01;
    let Err(WorkspaceError::VoxelTooCoarse { max_voxel, .. }) = analyse(&model, &spec, &|_| {})
    else {
        panic!("a voxel past the reach {reach} was accepted");
    };
    // A voxel worth reading: about the default's 40 across the reach's
    // diameter (a voxel just below the reach was then warned as coarse).
    assert!(
        max_voxel > reach / 50.0 && max_voxel < reach / 8.0,
        "{max_voxel} for {reach}"
    );
    spec.voxel = max_voxel;
    assert!(fkin::workspace::check(&model, &spec).is_ok());
    // Dexterity voxels too fine: said of them, with a multiple of the
    // voxel that the check then accepts (the finest length alone was no
    // multiple of the voxel, and following it failed).
    spec.voxel = 0.004;
    spec.dexterity = Some(DexteritySpec {
        factor: 2,
        bins: DirectionBins::new(2).unwrap(),
        threshold: 0.75,
    });
    let Err(WorkspaceError::DexVoxelTooFine {
        suggested, voxel, ..
    }) = fkin::workspace::check(&model, &spec)
    else {
        panic!("a dexterity voxel of 0.008 m was accepted");
    };
    let k = suggested / voxel;
    assert!((k - k.round()).abs() < 1e-9 && k > 2.0, "{suggested}");
    spec.dexterity = Some(DexteritySpec {
        factor: k.round() as u32,
        bins: DirectionBins::new(2).unwrap(),
        threshold: 0.75,
    });
    assert!(fkin::workspace::check(&model, &spec).is_ok(), "{k}");
    spec.dexterity = None;
    spec.voxel = f64::NAN;
    assert!(matches!(
        analyse(&model, &spec, &|_| {}),
        Err(WorkspaceError::BadVoxel(_))
    ));
}

#[test]
fn huge_lengths_are_an_error_not_a_panic() {
    // A DH row with a = 1e150 (the model's largest), and a point at
    // 1.8e308: refused before sampling, by the reach bound.
    // The error names the largest part of the bound and what to do.
    let model = planar(1e150, 0.5, None);
    match WorkspaceSpec::new(&model) {
        Err(e @ WorkspaceError::Unbounded { part, .. }) => {
            assert_eq!(part, 1e150);
            let text = e.to_string();
            assert!(text.contains("the placement (xyz) of joint"), "{text}");
            assert!(text.contains("check the model's lengths"), "{text}");
        }
        other => panic!("{other:?}"),
    }
    let model = planar(1.0, 0.7, None);
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.point = [f64::MAX, f64::MAX, 0.0];
    match analyse(&model, &spec, &|_| {}) {
        Err(e @ WorkspaceError::Unbounded { .. }) => {
            assert!(e.to_string().contains("from the sampled point"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    // A rail with a huge range: its name, and the option that bounds it.
    let mut b = fkin::model::ModelBuilder::new("rail", "base");
    let rail = fkin::model::JointSpec::new(
        "rail",
        fkin::model::JointType::Prismatic {
            axis: [1.0, 0.0, 0.0],
        },
        fkin::Transform::IDENTITY,
    )
    .with_limits(-1e200, 1e200);
    b.add_body(b.root(), rail, "carriage").unwrap();
    let model = b.compile().unwrap();
    match WorkspaceSpec::new(&model) {
        Err(e @ WorkspaceError::Unbounded { .. }) => {
            let text = e.to_string();
            assert!(text.contains("the travel of joint 'rail'"), "{text}");
            assert!(text.contains("--range rail=LO:HI"), "{text}");
        }
        other => panic!("{other:?}"),
    }
}

#[derive(Default)]
struct Collect {
    announced: u64,
    got: Vec<[f64; 3]>,
    calls: usize,
}

impl PointSink for Collect {
    fn begin(&mut self, count: u64) -> std::io::Result<()> {
        self.announced = count;
        Ok(())
    }
    fn points(&mut self, p: &[[f64; 3]]) -> std::io::Result<()> {
        self.calls += 1;
        self.got.extend_from_slice(p);
        Ok(())
    }
}

#[test]
fn sink_gets_every_sample_in_order_in_chunks() {
    let model = fkin::robots::by_name("ur5").unwrap();
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 20_000;
    spec.keep_points = true;
    let kept = analyse(&model, &spec, &|_| {}).unwrap();
    spec.keep_points = false;
    let mut sink = Collect::default();
    let ws = analyse_into(&model, &spec, &|_| {}, Some(&mut sink)).unwrap();
    assert_eq!(sink.announced, 20_000);
    assert_eq!(sink.got, kept.points);
    assert!(sink.calls > 10, "streamed, not at once");
    assert!(ws.points.is_empty());
    // With until_stable the stopping count is announced, and the points are
    // the prefix of the longer run.
    spec.until_stable = Some(0.5);
    let mut sink = Collect::default();
    let ws = analyse_into(&model, &spec, &|_| {}, Some(&mut sink)).unwrap();
    assert!(ws.samples < 20_000);
    assert_eq!(sink.announced, ws.samples);
    assert_eq!(sink.got[..], kept.points[..ws.samples as usize]);
}

#[test]
fn cancel_flag_stops_the_run_at_the_next_chunk() {
    use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
    let model = fkin::robots::by_name("puma560").unwrap();
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 1 << 40;
    spec.hull = false;
    spec.voxel = 0.05;
    spec.threads = Some(2);
    // Set before the start: no sample is drawn.
    let set = AtomicBool::new(true);
    let got = analyse_cancellable(&model, &spec, &|_| {}, None, &set);
    assert_eq!(got.unwrap_err(), WorkspaceError::Cancelled { samples: 0 });
    // Set by the progress report after the first record: the next round is
    // abandoned (2^40 samples would take hours), and no round reports after.
    let cancel = AtomicBool::new(false);
    let last = AtomicU64::new(0);
    let calls = AtomicU64::new(0);
    let progress = |done: u64| {
        calls.fetch_add(1, Ordering::Relaxed);
        last.store(done, Ordering::Relaxed);
        if done >= fkin::workspace::FIRST_RECORD {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    let got = analyse_cancellable(&model, &spec, &progress, None, &cancel);
    let first = fkin::workspace::FIRST_RECORD;
    assert_eq!(
        got.unwrap_err(),
        WorkspaceError::Cancelled { samples: first }
    );
    assert_eq!(last.load(Ordering::Relaxed), first);
    assert_eq!(calls.load(Ordering::Relaxed), 1);
    // Never set: the same call runs to the end.
    spec.samples = 5000;
    let ws = analyse_cancellable(&model, &spec, &|_| {}, None, &AtomicBool::new(false)).unwrap();
    assert_eq!(ws.samples, 5000);
}

#[test]
fn a_point_that_cannot_move_is_warned_about_and_one_sample_only_unsettled() {
    // The frame of a planar arm's first link, at its base: every joint
    // turns about its origin.
    let model = planar(0.5, 0.3, None);
    let mut spec = WorkspaceSpec::new(&model).unwrap();
    spec.samples = 1000;
    spec.voxel = 0.05;
    spec.frame = model.frame_id("link0").unwrap();
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    // The base: no joint above it, so no point of it can move.
    let fixed = ws
        .warnings
        .iter()
        .find(|w| matches!(w, WorkspaceWarning::StaticFrame(_)))
        .expect("a frame that nothing moves is warned about");
    assert!(
        fixed.to_string().contains("no joint moves frame 'link0'"),
        "{fixed}"
    );
    assert!(fixed.to_string().contains("--frame NAME"), "{fixed}");
    // A point of link1 on the first joint's axis: joint 1 turns about it.
    spec.frame = model.frame_id("link1").unwrap();
    spec.point = [-0.5, 0.0, 0.0];
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    let fixed = ws
        .warnings
        .iter()
        .find(|w| matches!(w, WorkspaceWarning::Static))
        .expect("a static point is warned about");
    assert!(fixed.to_string().contains("--point X,Y,Z"), "{fixed}");
    // The tip, with every joint's range pinned to one value: the ranges
    // are at fault, not the point (no --point would move it).
    spec.frame = model.end_effector();
    spec.point = [0.0; 3];
    spec.ranges = vec![(0.0, 0.0), (0.3, 0.3)];
    let ws = analyse(&model, &spec, &|_| {}).unwrap();
    assert!(!ws
        .warnings
        .iter()
        .any(|w| matches!(w, WorkspaceWarning::Static)));
    let pinned = ws
        .warnings
        .iter()
        .find(|w| matches!(w, WorkspaceWarning::PinnedRanges { .. }))
        .expect("pinned ranges are warned about");
    assert!(
        pinned
            .to_string()
            .contains("q1, q2 are sampled at one value")
            && pinned.to_string().contains("--range NAME=LO:HI"),
        "{pinned}"
    );
    // One sample is one position of any robot: not called static.
    let ws = run(&planar(0.5, 0.3, None), 1, 0.05, false);
    assert!(!ws
        .warnings
        .iter()
        .any(|w| matches!(w, WorkspaceWarning::Static)));
    let unsettled = ws
        .warnings
        .iter()
        .find(|w| matches!(w, WorkspaceWarning::NotSettled { .. }))
        .expect("one sample is unsettled");
    // No doubling has happened to compare with (not "a change of 100 %").
    assert!(
        unsettled
            .to_string()
            .contains("no doubling of the samples yet"),
        "{unsettled}"
    );
}

#[test]
fn a_surface_that_is_no_coordinate_plane_is_warned_about_and_a_solid_is_not() {
    let thin = |ws: &Workspace| {
        ws.warnings.iter().find_map(|w| match w {
            WorkspaceWarning::Thin {
                voxels,
                interior,
                flat_hull,
            } => Some((*voxels, *interior, *flat_hull)),
            _ => None,
        })
    };
    // The planar arm tilted 45° about x: a disc in a slanted plane, whose
    // voxel "volume" is its area times the voxel.
    let mut table = DhTable::new(
        "tilted",
        Convention::Standard,
        vec![
            DhRow::revolute(1.0, 0.0, 0.0, 0.0),
            DhRow::revolute(0.5, 0.0, 0.0, 0.0),
        ],
    );
    table.base = Transform::from_xyz_rpy([0.0; 3], [PI / 4.0, 0.0, 0.0]);
    let tilted = table.to_model().unwrap();
    let ws = run(&tilted, 200_000, 0.1, false);
    assert!(ws.plane.is_none());
    let (voxels, interior, flat) = thin(&ws).expect("warned");
    assert!(
        voxels >= 200 && interior == 0 && flat,
        "{voxels} {interior} {flat}"
    );
    let text = ws
        .warnings
        .iter()
        .map(|w| w.to_string())
        .collect::<String>();
    assert!(
        text.contains("on a surface or a curve") && text.contains("the convex hull is flat"),
        "{text}"
    );
    // A point at a fixed distance from the Puma's shoulder: a sphere.
    let puma = fkin::robots::by_name("puma560").unwrap();
    let mut spec = WorkspaceSpec::new(&puma).unwrap();
    spec.frame = puma.frame_id("link3").unwrap();
    spec.samples = 500_000;
    let ws = analyse(&puma, &spec, &|_| {}).unwrap();
    let (_, _, flat) = thin(&ws).expect("warned");
    assert!(!flat);
    // Its volume never settles: more samples are not advised beside "read
    // no volume" (it said "use --samples 8e6" first).
    assert!(
        !ws.warnings
            .iter()
            .any(|w| matches!(w, WorkspaceWarning::NotSettled { .. })),
        "{:?}",
        ws.warnings
    );
    // The Puma's own workspace is a solid.
    let mut spec = WorkspaceSpec::new(&puma).unwrap();
    spec.samples = 500_000;
    let ws = analyse(&puma, &spec, &|_| {}).unwrap();
    assert!(thin(&ws).is_none(), "{:?}", ws.warnings);
}
