//! One calibration solve: identifiability (SVD of the scaled
//! identification Jacobian), Levenberg–Marquardt with the Huber loss, the
//! covariance and the predicted accuracy, on simulated campaigns (σ 0.5 mm
//! / 0.1° per parameter, 1 mm base and tool offsets, 20 µm noise).
//! Run: `cargo bench -p fkin --bench calibrate`.

#![allow(clippy::unwrap_used)]

use divan::black_box;
use fkin::calibrate::{self, Chain, Measurement, Options, SimulateOptions};

fn main() {
    divan::main();
}

fn campaign(robot: &str, n: usize, full_pose: bool) -> (Chain, Vec<Measurement>) {
    let nominal = fkin::convert::dh_to_poe(&fkin::robots::dh(robot).unwrap()).unwrap();
    let sim = SimulateOptions {
        full_pose,
        ..SimulateOptions::default()
    };
    let truth = calibrate::perturb(&nominal, &sim, 7).unwrap();
    let chain = Chain::poe(&nominal).unwrap();
    let qs = calibrate::random_configurations(&chain, n, 8);
    (chain, calibrate::simulate(&truth, &qs, &sim, 9).unwrap())
}

/// The solve alone, without the predicted accuracy over the workspace.
fn options() -> Options {
    Options {
        accuracy_samples: 0,
        ..Options::default()
    }
}

#[divan::bench]
fn ur5_15_positions() {
    let (chain, data) = campaign("ur5", 15, false);
    let o = options();
    divan::black_box_drop(calibrate::calibrate(black_box(&chain), black_box(&data), &o).unwrap());
}

#[divan::bench]
fn ur5_8_full_poses() {
    let (chain, data) = campaign("ur5", 8, true);
    let o = options();
    divan::black_box_drop(calibrate::calibrate(black_box(&chain), black_box(&data), &o).unwrap());
}

#[divan::bench]
fn ur5_15_positions_with_accuracy() {
    let (chain, data) = campaign("ur5", 15, false);
    let o = Options::default();
    divan::black_box_drop(calibrate::calibrate(black_box(&chain), black_box(&data), &o).unwrap());
}

#[divan::bench]
fn panda_30_positions() {
    let (chain, data) = campaign("panda", 30, false);
    let o = options();
    divan::black_box_drop(calibrate::calibrate(black_box(&chain), black_box(&data), &o).unwrap());
}

#[divan::bench]
fn ur5_select_15_of_500() {
    let (chain, _) = campaign("ur5", 1, false);
    let cand = calibrate::random_configurations(&chain, 500, 3);
    let o = Options::default();
    divan::black_box_drop(
        calibrate::select_poses(&chain, black_box(&cand), 15, false, &o).unwrap(),
    );
}
