//! Kinematic calibration: Jacobians against finite differences, recovery
//! of injected errors on the built-in robots, the conditioning of DH
//! parameters at parallel axes, outliers, identifiability and outputs.

use fkin::calibrate::{
    self, calibrate, Calibration, Chain, Measurement, ModelKind, Options, SimulateOptions, Status,
};
use fkin::poe::PoeChain;

fn nominal(robot: &str) -> PoeChain {
    fkin::convert::dh_to_poe(&fkin::robots::dh(robot).unwrap()).unwrap()
}

fn model(robot: &str, kind: ModelKind) -> Chain {
    match kind {
        ModelKind::Poe => Chain::poe(&nominal(robot)).unwrap(),
        ModelKind::Hayati => Chain::dh(&fkin::robots::dh(robot).unwrap(), true).unwrap(),
        ModelKind::Dh => Chain::dh(&fkin::robots::dh(robot).unwrap(), false).unwrap(),
    }
}

/// A campaign: the true robot, `n` fitting measurements, 200 validation ones.
fn campaign(
    robot: &str,
    n: usize,
    sim: &SimulateOptions,
    seed: u64,
) -> (PoeChain, Vec<Measurement>, Vec<Measurement>) {
    let truth = calibrate::perturb(&nominal(robot), sim, seed).unwrap();
    let chain = Chain::poe(&nominal(robot)).unwrap();
    let fit_q = calibrate::random_configurations(&chain, n, seed + 1);
    let val_q = calibrate::random_configurations(&chain, 200, seed + 2);
    let fit = calibrate::simulate(&truth, &fit_q, sim, seed + 3).unwrap();
    let clean = SimulateOptions {
        noise: 0.0,
        angle_noise: 0.0,
        outlier_fraction: 0.0,
        ..sim.clone()
    };
    let val = calibrate::simulate(&truth, &val_q, &clean, seed + 4).unwrap();
    (truth, fit, val)
}

fn report(c: &Calibration) -> String {
    let mut s = format!(
        "rank {} before {:.3e} after {:.3e} pred {:.3e} vf {:.3} it {}\n",
        c.rank,
        c.before.position_rms,
        c.after.position_rms,
        c.predicted.rms,
        c.variance_factor,
        c.iterations
    );
    for p in &c.params {
        s.push_str(&format!(
            "  {:<24} {:>12.3e} ± {:>10.3e} {:?}\n",
            p.param.name, p.correction, p.sigma, p.status
        ));
    }
    s
}

/// The position and rotation derivative of the tool point by central
/// differences of `chain.pose` over parameter `k`.
fn central(chain: &Chain, q: &[f64], tool: [f64; 3], k: usize, h: f64) -> [f64; 6] {
    let np = chain.params().len();
    let mut plus = chain.clone();
    let mut minus = chain.clone();
    let mut d = vec![0.0; np];
    d[k] = h;
    plus.apply(&d);
    d[k] = -h;
    minus.apply(&d);
    let (tp, tm) = (plus.pose(q, None), minus.pose(q, None));
    let (xp, xm) = (tp.transform_point(tool), tm.transform_point(tool));
    let w = fkin::math::log_so3(&(tp.rotation * tm.rotation.transpose()));
    let mut out = [0.0; 6];
    for i in 0..3 {
        out[i] = (xp[i] - xm[i]) / (2.0 * h);
        out[i + 3] = w[i] / (2.0 * h);
    }
    out
}

#[test]
fn identification_jacobian_matches_central_differences() {
    let tool = [0.03, -0.02, 0.05];
    for robot in ["ur5", "puma560", "panda", "stanford"] {
        for kind in [ModelKind::Poe, ModelKind::Hayati, ModelKind::Dh] {
            // Away from the nominal values, so that no term vanishes by symmetry.
            let mut chain = model(robot, kind);
            let np = chain.params().len();
            let mut rng = fkin::random::SplitMix64::new(5);
            let d: Vec<f64> = (0..np).map(|_| rng.uniform(-0.01, 0.01)).collect();
            chain.apply(&d);
            let options = Options {
                sigma_position: 1.0,
                sigma_rotation: 1.0,
                ..Options::default()
            };
            for q in calibrate::random_configurations(&chain, 3, 9) {
                let t = chain.pose(&q, None);
                let mut m = Measurement::position(q.clone(), t.transform_point(tool));
                m.orientation = Some(t.rotation);
                m.tool_point = tool;
                let jac = calibrate::identification_jacobian(&chain, &[m], &options).unwrap();
                for k in 0..np {
                    let fd = central(&chain, &q, tool, k, 1e-6);
                    for r in 0..6 {
                        let a = jac[r][k];
                        assert!(
                            (a - fd[r]).abs() <= 1e-6 * (1.0 + fd[r].abs()),
                            "{robot} {kind:?} {} row {r}: analytic {a} vs central {}",
                            chain.params()[k].name,
                            fd[r]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn recovers_injected_errors_within_their_uncertainty() {
    for robot in ["ur5", "puma560", "panda"] {
        for kind in [ModelKind::Poe, ModelKind::Hayati] {
            let (truth, fit, val) = campaign(robot, 30, &SimulateOptions::default(), 21);
            let c = calibrate(&model(robot, kind), &fit, &Options::default()).unwrap();
            let v = calibrate::fit_stats(&c.chain, &val).unwrap();
            assert!(
                v.position_rms < 0.05e-3,
                "{robot} {kind:?}: validation RMS {} m\n{}",
                v.position_rms,
                report(&c)
            );
            // Every fresh pose's error within 4 predicted standard deviations.
            for m in &val {
                let e = fkin::math::norm(fkin::math::sub(
                    c.chain.pose(&m.q, None).translation,
                    truth.fk_space(&m.q).unwrap().translation,
                ));
                let sigma = c.position_sigma(&m.q, [0.0; 3]);
                assert!(e < 4.0 * sigma, "{robot} {kind:?}: error {e} vs σ {sigma}");
            }
            // The identified joint axes, parameter by parameter (POE: the
            // axes are in the measurement frame in both models).
            if kind == ModelKind::Poe {
                let cal = c.chain.to_poe();
                for i in 0..truth.space.len() {
                    let (a, b) = (truth.space[i].angular, cal.space[i].angular);
                    let angle =
                        fkin::math::norm(fkin::math::cross(a, b)).atan2(fkin::math::dot(a, b));
                    let sd = |name: &str| {
                        c.params
                            .iter()
                            .find(|p| p.param.name == format!("{} {name}", cal.joint_names[i]))
                            .unwrap()
                            .sigma
                    };
                    let sigma = sd("axis tilt x").hypot(sd("axis tilt y"));
                    assert!(
                        angle < 4.0 * sigma,
                        "{robot} joint {}: axis off by {angle} rad, σ {sigma}",
                        i + 1
                    );
                }
            }
            assert!(
                (0.5..2.0).contains(&c.variance_factor),
                "{robot} {kind:?}: variance factor {}",
                c.variance_factor
            );
        }
    }
}

/// Validation RMS against the true robot after calibrating from `n`
/// poses chosen by `select_poses` from 200 random candidates.
fn selected_campaign(robot: &str, n: usize, sim: &SimulateOptions, seed: u64) -> f64 {
    let (truth, _, val) = campaign(robot, n, sim, seed);
    let chain = model(robot, ModelKind::Poe);
    let cand = calibrate::random_configurations(&chain, 200, seed + 100);
    let s = calibrate::select_poses(&chain, &cand, n, sim.full_pose, &Options::default()).unwrap();
    assert_eq!(s.indices.len(), n);
    let qs: Vec<Vec<f64>> = s.indices.iter().map(|&i| cand[i].clone()).collect();
    let fit = calibrate::simulate(&truth, &qs, sim, seed + 3).unwrap();
    let c = calibrate(&chain, &fit, &Options::default()).unwrap();
    calibrate::fit_stats(&c.chain, &val).unwrap().position_rms
}

#[test]
fn ur5_from_15_selected_positions_is_within_40_micrometres() {
    for seed in [31, 32, 33] {
        let rms = selected_campaign("ur5", 15, &SimulateOptions::default(), seed);
        assert!(rms <= 0.04e-3, "seed {seed}: validation RMS {rms}");
    }
}

/// The 0.04 mm target from 8 full poses is met on 3 of these 5 campaigns
/// (0.029–0.056 mm): 48 values for 30 parameters leave little redundancy.
#[test]
fn ur5_from_8_selected_full_poses_is_near_40_micrometres() {
    let full = SimulateOptions {
        full_pose: true,
        ..SimulateOptions::default()
    };
    let mut sum = 0.0;
    for seed in [31, 32, 33, 34, 35] {
        let rms = selected_campaign("ur5", 8, &full, seed);
        assert!(rms <= 0.06e-3, "seed {seed}: validation RMS {rms}");
        sum += rms;
    }
    assert!(sum / 5.0 <= 0.045e-3, "mean validation RMS {}", sum / 5.0);
}

#[test]
fn selected_poses_predict_better_than_random_ones() {
    let chain = model("ur5", ModelKind::Poe);
    let cand = calibrate::random_configurations(&chain, 200, 3);
    let options = Options::default();
    let chosen = calibrate::select_poses(&chain, &cand, 15, false, &options).unwrap();
    let mut worse = 0;
    for seed in 0..10 {
        let random: Vec<Vec<f64>> = calibrate::random_configurations(&chain, 15, 1000 + seed);
        let r = calibrate::select_poses(&chain, &random, 15, false, &options).unwrap();
        if r.workspace_variance > chosen.workspace_variance {
            worse += 1;
        }
        assert!(chosen.observability.o1 > 0.0 && r.observability.condition.is_finite());
    }
    assert_eq!(
        worse, 10,
        "the selection should beat every random set of 15"
    );
}

#[test]
fn huber_resists_five_percent_outliers_of_5_mm() {
    let sim = SimulateOptions {
        outlier_fraction: 0.05,
        outlier_size: 5e-3,
        ..SimulateOptions::default()
    };
    for n in [20, 40] {
        let (_, fit, val) = campaign("ur5", n, &sim, 41);
        let robust = calibrate(&model("ur5", ModelKind::Poe), &fit, &Options::default()).unwrap();
        let plain = calibrate(
            &model("ur5", ModelKind::Poe),
            &fit,
            &Options {
                robust: false,
                ..Options::default()
            },
        )
        .unwrap();
        let vr = calibrate::fit_stats(&robust.chain, &val)
            .unwrap()
            .position_rms;
        let vp = calibrate::fit_stats(&plain.chain, &val)
            .unwrap()
            .position_rms;
        eprintln!("{n}: robust {vr} plain {vp} outliers {:?}", robust.outliers);
        assert!(vr <= 0.05e-3, "{n} poses: robust validation RMS {vr}");
        assert!(vp > 3.0 * vr, "{n} poses: least squares {vp} vs Huber {vr}");
        assert_eq!(robust.outliers.len(), (0.05 * n as f64).round() as usize);
    }
}

#[test]
fn ur5_dh_parameters_jump_at_parallel_axes_where_poe_and_hayati_do_not() {
    // Joint 3's axis tilted by 0.01° out of parallel with joints 2 and 4,
    // about a direction between its frame's x and y (so that the tilt is
    // not only about the common normal, which DH's α would absorb).
    let nominal = nominal("ur5");
    let mut truth_chain = Chain::poe(&nominal).unwrap();
    let at = |name: &str| {
        truth_chain
            .params()
            .iter()
            .position(|p| p.name == name)
            .unwrap()
    };
    let (kx, ky) = (at("q3 axis tilt x"), at("q3 axis tilt y"));
    let mut d = vec![0.0; truth_chain.params().len()];
    d[kx] = 0.01_f64.to_radians() * std::f64::consts::FRAC_1_SQRT_2;
    d[ky] = d[kx];
    truth_chain.apply(&d);
    let truth = truth_chain.to_poe();
    // Noise-free full poses of the perturbed arm.
    let exact = SimulateOptions {
        noise: 0.0,
        angle_noise: 0.0,
        full_pose: true,
        ..SimulateOptions::default()
    };
    let qs = calibrate::random_configurations(&truth_chain, 30, 4);
    let data = calibrate::simulate(&truth, &qs, &exact, 5).unwrap();
    let largest = |c: &Calibration| {
        c.params
            .iter()
            .map(|p| p.correction.abs())
            .fold(0.0, f64::max)
    };
    let poe = calibrate(&model("ur5", ModelKind::Poe), &data, &Options::default()).unwrap();
    let hayati = calibrate(&model("ur5", ModelKind::Hayati), &data, &Options::default()).unwrap();
    for c in [&poe, &hayati] {
        assert!(c.after.position_max < 1e-9, "{}", report(c));
        assert!(largest(c) < 1e-3, "{}", report(c));
    }
    // The DH table of the same arm: exact, by extraction.
    let x = fkin::convert::poe_to_dh(&truth, fkin::dh::Convention::Standard).unwrap();
    let ur5 = fkin::robots::ur5();
    let dh_jump = x
        .table
        .rows
        .iter()
        .zip(&ur5.rows)
        .map(|(a, b)| (a.d - b.d).abs().max((a.a - b.a).abs()))
        .fold(0.0, f64::max);
    eprintln!(
        "largest change: POE {:e}, Hayati {:e}, DH {dh_jump:e} (residual {:e})",
        largest(&poe),
        largest(&hayati),
        x.residual
    );
    assert!(x.residual < 1e-6);
    assert!(dh_jump > 1000.0 * largest(&poe).max(largest(&hayati)));
    // Conditioning of the identification Jacobian at the true arm.
    let mut dh_true = Chain::dh(&x.table, false).unwrap();
    let dh_fit = calibrate(&dh_true, &data, &Options::default()).unwrap();
    dh_true = dh_fit.chain.clone();
    let poe_cond = poe.observability.condition;
    let dh_cond = dh_fit.observability.condition;
    eprintln!(
        "condition number: POE {poe_cond:e}, Hayati {:e}, DH {dh_cond:e}",
        hayati.observability.condition
    );
    assert!(dh_cond > 1000.0 * poe_cond, "{}", report(&dh_fit));
    assert!(dh_true.dof() == 6);
}

fn status<'a>(c: &'a Calibration, name: &str) -> &'a Status {
    &c.params
        .iter()
        .find(|p| p.param.name == name)
        .unwrap()
        .status
}

#[test]
fn rank_report_names_what_is_held_and_why() {
    let (_, fit, _) = campaign("ur5", 20, &SimulateOptions::default(), 51);
    // DH: d1 yields to base z, θ1 to base rz; the tool's orientation is
    // invisible to position-only measurements.
    let dh = calibrate(&model("ur5", ModelKind::Hayati), &fit, &Options::default()).unwrap();
    match status(&dh, "d1") {
        Status::Redundant { with, .. } => assert_eq!(with, &["base z"]),
        s => panic!("d1: {s:?}"),
    }
    match status(&dh, "θ1") {
        Status::Redundant { with, .. } => assert_eq!(with, &["base rz"]),
        s => panic!("θ1: {s:?}"),
    }
    for r in ["tool rx", "tool ry", "tool rz"] {
        assert!(matches!(status(&dh, r), Status::Unobservable(_)), "{r}");
    }
    // POE: 4 per revolute joint + 6 for the home pose − 3 unseen rotations.
    let poe = calibrate(&model("ur5", ModelKind::Poe), &fit, &Options::default()).unwrap();
    assert_eq!(poe.rank, 4 * 6 + 6 - 3);
    assert_eq!(dh.rank, poe.rank);
    for p in &poe.params {
        let held = !matches!(p.status, Status::Free);
        let expect = matches!(
            p.param.group,
            calibrate::ParamGroup::Base | calibrate::ParamGroup::Offset(_)
        ) || p.param.name.starts_with("home r");
        assert_eq!(held, expect, "{}: {:?}", p.param.name, p.status);
        assert_eq!(p.sigma > 0.0, !held, "{}", p.param.name);
    }
    // Full poses see the tool's orientation.
    let full = SimulateOptions {
        full_pose: true,
        ..SimulateOptions::default()
    };
    let (_, fit, _) = campaign("ur5", 10, &full, 52);
    let poe = calibrate(&model("ur5", ModelKind::Poe), &fit, &Options::default()).unwrap();
    assert_eq!(poe.rank, 4 * 6 + 6);
    let o = poe.observability;
    assert!(o.o1 > 0.0 && o.o2 > 0.0 && o.o2 <= 1.0 && o.o3 > 0.0 && o.o4 > 0.0 && o.o5 > 0.0);
    assert!((o.condition * o.o2 - 1.0).abs() < 1e-9);
}

#[test]
fn calibrated_models_reproduce_their_fk_when_written_and_read_back() {
    let full = SimulateOptions {
        full_pose: true,
        ..SimulateOptions::default()
    };
    for robot in ["ur5", "panda"] {
        let (_, fit, val) = campaign(robot, 12, &full, 61);
        for kind in [ModelKind::Poe, ModelKind::Hayati, ModelKind::Dh] {
            let c = calibrate(&model(robot, kind), &fit, &Options::default()).unwrap();
            let poe = c.chain.to_poe();
            let back = PoeChain::from_toml(&poe.to_toml(), "calibrated.toml").unwrap();
            let urdf_model = fkin::convert::poe_to_model(&back).unwrap();
            let xml = fkin::urdf::writer::model_to_urdf(&urdf_model).unwrap();
            let read =
                fkin::urdf::load_model(&xml, "calibrated.urdf", &Default::default()).unwrap();
            let mut data = fkin::Data::new(&read);
            for m in &val {
                let want = c.chain.pose(&m.q, None);
                assert!(back.fk_space(&m.q).unwrap().max_abs_diff(&want) < 1e-9);
                fkin::forward_kinematics_frames(&read, &mut data, &m.q).unwrap();
                let tool = read.frame_id("tool").unwrap();
                let got = data.frame(tool).unwrap();
                assert!(got.max_abs_diff(&want) < 1e-9, "{robot} {kind:?} URDF");
            }
            if kind == ModelKind::Dh {
                let table = c.chain.to_dh_table().unwrap();
                let text = table.to_toml();
                let read = fkin::dh::DhTable::from_toml(&text, "calibrated.dh.toml").unwrap();
                for m in &val {
                    let fk = read.forward_kinematics(&m.q).unwrap();
                    let want = c.chain.pose(&m.q, None);
                    assert!(fk.last().unwrap().max_abs_diff(&want) < 1e-9);
                }
            }
        }
    }
}

#[test]
fn measurements_file_round_trips_and_reports_positions() {
    let full = SimulateOptions {
        full_pose: true,
        ..SimulateOptions::default()
    };
    let (_, fit, _) = campaign("ur5", 5, &full, 71);
    let names: Vec<String> = (1..=6).map(|i| format!("q{i}")).collect();
    let text = calibrate::write_csv(&fit);
    let units = calibrate::CsvUnits::default();
    let back = calibrate::read_csv(&text, "m.csv", &names, &[false; 6], units).unwrap();
    for (a, b) in fit.iter().zip(&back) {
        assert_eq!(a.q, b.q);
        assert_eq!(a.position, b.position);
        let (ra, rb) = (a.orientation.unwrap(), b.orientation.unwrap());
        assert!(fkin::math::norm(fkin::math::log_so3(&(ra * rb.transpose()))) < 1e-12);
    }
    // Degrees and millimetres; joints by name; comments.
    let named = ["a", "b"].map(String::from);
    let text = "# a comment\nb, a ,x,y,z,sigma\n90,180,1000,-2,3.5,0.02\n";
    let units = calibrate::CsvUnits {
        degrees: true,
        millimetres: true,
    };
    let m = calibrate::read_csv(text, "m.csv", &named, &[false, true], units).unwrap();
    assert_eq!(m.len(), 1);
    assert!((m[0].q[0] - std::f64::consts::PI).abs() < 1e-15);
    assert!((m[0].q[1] - 0.09).abs() < 1e-15, "prismatic in mm");
    assert_eq!(m[0].position, [1.0, -0.002, 0.0035]);
    assert_eq!(m[0].sigma_position, Some(2e-5));
    assert_eq!(m[0].line, 3);
    // A byte-order mark (Excel's CSV UTF-8) before the header is no part of it.
    let bom = format!("\u{feff}{}", text.trim_start_matches("# a comment\n"));
    let b = calibrate::read_csv(&bom, "m.csv", &named, &[false, true], units).unwrap();
    assert_eq!(b[0].q, m[0].q);
    let err = |text: &str| {
        let e = calibrate::read_csv(text, "m.csv", &named, &[false; 2], Default::default())
            .unwrap_err();
        (e.line, e.column, e.message)
    };
    let (l, c, msg) = err("a,b,x,y,z,w\n1,2,3,4,5,6\n");
    assert_eq!((l, c), (1, 11));
    assert!(msg.contains("unknown column 'w'"), "{msg}");
    let (l, c, msg) = err("a,b,x,y,z\n1,2,3,oops,5\n");
    assert_eq!((l, c), (2, 7));
    assert!(msg.contains("'oops' is not a finite number"), "{msg}");
    let (l, _, msg) = err("a,x,y,z\n1,2,3,4\n");
    assert_eq!(l, 1);
    assert!(msg.contains("no column for joint q2 (b)"), "{msg}");
    let (l, c, msg) = err("a,b,x,y,z,qx,qy,qz,qw\n1,2,3,4,5,0,0,0,2\n");
    assert_eq!((l, c), (2, 11));
    assert!(msg.contains("unit quaternion"), "{msg}");
    let (l, _, msg) = err("a,b,x,y,z\n1,2,3,4\n");
    assert_eq!(l, 2);
    assert!(
        msg.contains("4 fields but the header names 5 columns"),
        "{msg}"
    );
    let (_, _, msg) = err("a,b,x,y,z\n");
    assert!(msg.contains("no measurements"), "{msg}");
    let (_, _, msg) = err("a,b,x,y,z,a\n");
    assert!(msg.contains("appears twice"), "{msg}");
}

#[test]
fn an_exact_fit_of_repeated_poses_is_not_surer_than_the_measurements() {
    // Thirty copies of one measurement: three parameters (the tool point)
    // fit them exactly, residual variance 0. Their σ is still that of a
    // mean of 30 measurements of σ = 20 µm per coordinate, not 0, and so
    // is the predicted accuracy.
    let chain = model("ur5", ModelKind::Poe);
    let q = vec![0.0; 6];
    let data: Vec<Measurement> = (0..30)
        .map(|_| Measurement::position(q.clone(), [0.1, 0.2, 0.3]))
        .collect();
    let fit = calibrate(&chain, &data, &Options::default()).unwrap();
    assert_eq!(fit.rank, 3);
    assert!(fit.after.position_rms < 1e-12);
    assert!(fit.variance_factor < 1e-12);
    let floor = 20e-6 / 30f64.sqrt();
    let sigmas: Vec<f64> = fit
        .params
        .iter()
        .filter(|p| p.status == Status::Free)
        .map(|p| p.sigma)
        .collect();
    assert_eq!(sigmas.len(), 3);
    for s in sigmas {
        assert!(
            (s - floor).abs() < 1e-3 * floor,
            "σ = {s:e}, want {floor:e}"
        );
    }
    assert!(fit.predicted.rms >= floor, "{:?}", fit.predicted);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let chain = model("ur5", ModelKind::Poe);
    let (_, fit, _) = campaign("ur5", 5, &SimulateOptions::default(), 81);
    // 15 values for 27 parameters: the message says so, whatever the count
    // given (so few rows identify fewer, which it once reported instead).
    assert!(matches!(
        calibrate(&chain, &fit, &Options::default()),
        Err(calibrate::CalibError::TooFew {
            values: 15,
            params: 27
        })
    ));
    assert!(matches!(
        calibrate(&chain, &fit[..1], &Options::default()),
        Err(calibrate::CalibError::TooFew {
            values: 3,
            params: 27
        })
    ));
    let mut short = fit.clone();
    short[2].q.pop();
    assert!(matches!(
        calibrate(&chain, &short, &Options::default()),
        Err(calibrate::CalibError::Length {
            index: 2,
            expected: 6,
            got: 5,
            ..
        })
    ));
    let mut nan = fit.clone();
    nan[1].position[0] = f64::NAN;
    assert!(matches!(
        calibrate(&chain, &nan, &Options::default()),
        Err(calibrate::CalibError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        calibrate(&chain, &[], &Options::default()),
        Err(calibrate::CalibError::NoMeasurements)
    ));
    // Orientations that are no rotation: scaled, a reflection, zero.
    for bad in [
        fkin::math::Rotation([[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]),
        fkin::math::Rotation([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]),
        fkin::math::Rotation([[0.0; 3]; 3]),
    ] {
        let mut skew = fit.clone();
        skew[3].orientation = Some(bad);
        let e = calibrate(&chain, &skew, &Options::default()).unwrap_err();
        assert!(
            matches!(e, calibrate::CalibError::NotRotation { index: 3, .. }),
            "{e}"
        );
        assert!(e.to_string().contains("is not a rotation"), "{e}");
    }
    // A screw that scales its variable (a mimic or geared joint) has no joint frame.
    let mut geared = nominal("ur5");
    geared.space[3] = geared.space[3].scaled(2.0);
    match Chain::poe(&geared) {
        Err(calibrate::ChainError::Joint {
            index: 3, reason, ..
        }) => {
            assert!(reason.contains("mimic"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_tracker_frame_far_from_the_base_is_registered_first() {
    // The same campaign seen from a tracker 2 m away, turned by 100° about
    // a tilted axis: the fit must find the base and the same accuracy.
    let (truth, fit, val) = campaign("ur5", 20, &SimulateOptions::default(), 91);
    let tracker = fkin::Transform::new(fkin::math::exp_so3([0.3, -0.5, 1.6]), [2.0, -1.5, 0.4]);
    let moved = |data: &[Measurement]| -> Vec<Measurement> {
        data.iter()
            .map(|m| {
                let mut m = m.clone();
                m.position = tracker.transform_point(m.position);
                m
            })
            .collect()
    };
    let c = calibrate(
        &model("ur5", ModelKind::Hayati),
        &moved(&fit),
        &Options::default(),
    )
    .unwrap();
    let v = calibrate::fit_stats(&c.chain, &moved(&val)).unwrap();
    assert!(
        c.before.position_rms > 1.0,
        "the nominal model is metres off"
    );
    assert!(
        v.position_rms < 0.06e-3,
        "validation RMS {}\n{}",
        v.position_rms,
        report(&c)
    );
    // The base found is the tracker frame up to the robot's own base error
    // (1 mm, 0.1°) and what d1 and θ1 hand over to it.
    let off = tracker.inverse() * c.chain.base();
    let angle = fkin::math::norm(fkin::math::log_so3(&off.rotation));
    assert!(
        fkin::math::norm(off.translation) < 5e-3 && angle < 1f64.to_radians(),
        "{off:?}"
    );
    assert!(truth.space.len() == 6);
}

#[test]
fn next_poses_complete_a_campaign_better_than_random_ones() {
    let chain = model("ur5", ModelKind::Poe);
    let measured = calibrate::random_configurations(&chain, 10, 5);
    let cand = calibrate::random_configurations(&chain, 200, 6);
    let options = Options::default();
    let next = calibrate::select_next_poses(&chain, &measured, &cand, 5, false, &options).unwrap();
    assert_eq!(next.indices.len(), 5);
    assert!(next.indices.iter().all(|&i| i < cand.len()));
    for seed in 0..10 {
        let random = calibrate::random_configurations(&chain, 5, 2000 + seed);
        let r =
            calibrate::select_next_poses(&chain, &measured, &random, 5, false, &options).unwrap();
        assert!(
            next.workspace_variance < r.workspace_variance,
            "seed {seed}: {} vs {}",
            next.workspace_variance,
            r.workspace_variance
        );
    }
    // Without measured poses it is select_poses.
    let a = calibrate::select_poses(&chain, &cand, 5, false, &options).unwrap();
    let b = calibrate::select_next_poses(&chain, &[], &cand, 5, false, &options).unwrap();
    assert_eq!(a, b);
}

#[test]
fn too_few_poses_are_not_reported_well_conditioned() {
    // Two positions are 6 rows for more than 20 parameters: the condition
    // number of so few rows' singular values alone looked fine (and the
    // JSON report gave it without the text's "cannot identify them all").
    let chain = model("ur5", ModelKind::Poe);
    let cand = calibrate::random_configurations(&chain, 50, 3);
    let options = Options::default();
    let s = calibrate::select_poses(&chain, &cand, 2, false, &options).unwrap();
    assert!(s.rank > 6, "rank {}", s.rank);
    assert!(s.workspace_variance.is_infinite());
    assert!(
        s.observability.condition.is_infinite() && s.observability.o3 == 0.0,
        "{:?}",
        s.observability
    );
    // Enough poses: finite again.
    let s = calibrate::select_poses(&chain, &cand, 12, false, &options).unwrap();
    assert!(s.observability.condition.is_finite() && s.workspace_variance.is_finite());
}

#[test]
fn a_wrist_seen_from_its_centre_is_held_not_fitted_to_noise() {
    // The toolbox's Puma ends at the wrist centre, where the last three
    // axes meet: positions there do not see the wrist. The exact robot with
    // 10 µm noise must not come back with wrist parameters "identified" at
    // σ of kilometres and a 22° zero offset.
    let chain = model("puma560-sdh", ModelKind::Poe);
    let truth = nominal("puma560-sdh");
    let q = calibrate::random_configurations(&chain, 60, 0);
    let sim = SimulateOptions {
        noise: 1e-5,
        length_sigma: 0.0,
        angle_sigma: 0.0,
        frame_sigma: 0.0,
        ..SimulateOptions::default()
    };
    let data = calibrate::simulate(&truth, &q, &sim, 1).unwrap();
    let c = calibrate(&chain, &data, &Options::default()).unwrap();
    for p in &c.params {
        if p.status == Status::Free {
            let bound = match p.param.kind {
                calibrate::ParamKind::Length => 0.1,
                calibrate::ParamKind::Angle => 10f64.to_radians(),
            };
            assert!(
                p.sigma <= bound,
                "{} identified at ±{}",
                p.param.name,
                p.sigma
            );
        }
    }
    assert!(c.implausible().is_none(), "{:?}", c.implausible());
    let largest = c
        .params
        .iter()
        .map(|p| p.correction.abs())
        .fold(0.0, f64::max);
    assert!(largest < 1e-3, "a correction of {largest} on exact data");
    assert!(c.predicted.rms < 1e-4, "predicted {} m", c.predicted.rms);
    // And the held wrist parameters say why.
    let weak = c
        .params
        .iter()
        .filter(|p| matches!(&p.status, Status::Redundant { reason, .. } if reason.contains("leave it uncertain by")))
        .count();
    assert!(weak > 0, "{}", report(&c));
}
