//! Simulated calibration campaigns: a perturbed "true" robot and noisy
//! measurements of it, for tests and for planning.

use super::{CalibError, Chain, ChainError, Measurement, ParamGroup, ParamKind};
use crate::math::{self, Vec3};
use crate::poe::PoeChain;
use crate::random::SplitMix64;

/// How a simulated robot differs from its nominal model and how it is measured.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulateOptions {
    /// σ of each joint-axis point offset (m).
    pub length_sigma: f64,
    /// σ of each angle: axis tilts, zero offsets, base and tool rotations (rad).
    pub angle_sigma: f64,
    /// σ of each base and tool translation (m).
    pub frame_sigma: f64,
    /// σ of each measured coordinate (m).
    pub noise: f64,
    /// σ of each measured rotation component (rad), for full poses.
    pub angle_noise: f64,
    /// Measure orientation too.
    pub full_pose: bool,
    /// Fraction of measurements made gross outliers.
    pub outlier_fraction: f64,
    /// Size of an outlier's position error (m), in a random direction.
    pub outlier_size: f64,
}

impl Default for SimulateOptions {
    /// The protocol of the documentation: σ 0.5 mm and 0.1° per parameter,
    /// 1 mm base and tool offsets, 20 µm noise, no outliers.
    fn default() -> Self {
        SimulateOptions {
            length_sigma: 0.5e-3,
            angle_sigma: 0.1_f64.to_radians(),
            frame_sigma: 1e-3,
            noise: 20e-6,
            angle_noise: 0.002_f64.to_radians(),
            full_pose: false,
            outlier_fraction: 0.0,
            outlier_size: 5e-3,
        }
    }
}

/// A standard normal draw (Box–Muller).
pub(crate) fn gauss(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64();
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The "true" robot: `nominal` with every joint axis tilted and moved,
/// every zero offset, base and tool changed by random errors of the given
/// σ, seeded.
///
/// # Errors
/// [`ChainError`] when `nominal` has a joint that cannot be calibrated.
pub fn perturb(nominal: &PoeChain, o: &SimulateOptions, seed: u64) -> Result<PoeChain, ChainError> {
    let mut chain = Chain::poe(nominal)?;
    let mut rng = SplitMix64::new(seed);
    let delta: Vec<f64> = chain
        .params()
        .iter()
        .map(|p| {
            let s = match (p.group, p.kind) {
                (_, ParamKind::Angle) => o.angle_sigma,
                (ParamGroup::Base | ParamGroup::Tool, ParamKind::Length) => o.frame_sigma,
                (_, ParamKind::Length) => o.length_sigma,
            };
            s * gauss(&mut rng)
        })
        .collect();
    chain.apply(&delta);
    Ok(chain.to_poe())
}

/// `n` configurations drawn uniformly within the chain's joint limits, seeded.
pub fn random_configurations(chain: &Chain, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            chain
                .limits
                .iter()
                .map(|&(lo, hi)| rng.uniform(lo, hi))
                .collect()
        })
        .collect()
}

/// Measurements of `truth` at `configs`: the tool origin's position (and
/// orientation with `full_pose`) with Gaussian noise, and the outliers.
///
/// # Errors
/// [`CalibError::Chain`] when `truth` cannot be evaluated as a chain,
/// [`CalibError::Length`] for a configuration of the wrong length.
pub fn simulate(
    truth: &PoeChain,
    configs: &[Vec<f64>],
    o: &SimulateOptions,
    seed: u64,
) -> Result<Vec<Measurement>, CalibError> {
    let mut rng = SplitMix64::new(seed);
    let n = configs.len();
    let outliers = (o.outlier_fraction.clamp(0.0, 1.0) * n as f64).round() as usize;
    // Which measurements are outliers: a seeded shuffle's first ones.
    let mut order: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    let mut is_outlier = vec![false; n];
    for &i in order.iter().take(outliers) {
        is_outlier[i] = true;
    }
    let mut out = Vec::with_capacity(n);
    for (i, q) in configs.iter().enumerate() {
        let t = truth.fk_space(q).map_err(|_| CalibError::Length {
            index: i,
            line: 0,
            expected: truth.space.len(),
            got: q.len(),
        })?;
        let mut p: Vec3 = t.translation;
        for c in p.iter_mut() {
            *c += o.noise * gauss(&mut rng);
        }
        if is_outlier[i] {
            let dir = loop {
                let d = [gauss(&mut rng), gauss(&mut rng), gauss(&mut rng)];
                if let Some(u) = math::normalize(d) {
                    break u;
                }
            };
            p = math::add(p, math::scale(dir, o.outlier_size));
        }
        let orientation = o.full_pose.then(|| {
            let e = [
                o.angle_noise * gauss(&mut rng),
                o.angle_noise * gauss(&mut rng),
                o.angle_noise * gauss(&mut rng),
            ];
            math::exp_so3(e) * t.rotation
        });
        out.push(Measurement {
            q: q.clone(),
            position: p,
            orientation,
            tool_point: [0.0; 3],
            sigma_position: None,
            sigma_rotation: None,
            line: 0,
        });
    }
    Ok(out)
}
