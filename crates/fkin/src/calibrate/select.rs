//! Pose selection: which poses to measure, from a candidate set.

use nalgebra::DMatrix;

use super::{
    identifiability, observability, CalibError, Chain, Measurement, Observability, Options, Problem,
};
use crate::math;

/// The result of [`select_poses`].
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    /// Indices into the candidates, in the order chosen.
    pub indices: Vec<usize>,
    /// Observability of the chosen set (identifiable parameters).
    pub observability: Observability,
    /// Identifiable parameters.
    pub rank: usize,
    /// The criterion, trace(W (JᵀJ)⁻¹) of the campaign: the predicted
    /// variance of the tool position averaged over the workspace, per
    /// unit variance of a measured coordinate (independent of scaling).
    pub workspace_variance: f64,
}

/// Chooses `k` of `candidates` greedily for the accuracy that matters
/// after calibration: each step adds the pose that most lowers the
/// predicted position variance averaged over the workspace,
/// `trace(W (JᵀJ + εI)⁻¹)` with `W` the mean `J_pᵀJ_p` of the tool
/// position over 200 random configurations (I-optimality; columns scaled
/// to unit RMS over the candidates, ε = 10⁻⁶ so that the first poses can
/// be ranked), over the parameters identifiable from the candidates.
/// `full_pose` selects for position-and-orientation measurements.
///
/// # Errors
/// [`CalibError`] for candidates of the wrong length or non-finite values.
pub fn select_poses(
    chain: &Chain,
    candidates: &[Vec<f64>],
    k: usize,
    full_pose: bool,
    options: &Options,
) -> Result<Selection, CalibError> {
    select_next_poses(chain, &[], candidates, k, full_pose, options)
}

/// Which `k` of `candidates` to measure next, given the configurations
/// already `measured`: as [`select_poses`], starting from the information
/// of the measured poses. The selection's observability and trace are of
/// the whole campaign (measured and chosen poses).
///
/// # Errors
/// As [`select_poses`].
pub fn select_next_poses(
    chain: &Chain,
    measured: &[Vec<f64>],
    candidates: &[Vec<f64>],
    k: usize,
    full_pose: bool,
    options: &Options,
) -> Result<Selection, CalibError> {
    let m0 = measured.len();
    let all: Vec<Vec<f64>> = measured.iter().chain(candidates).cloned().collect();
    let data: Vec<Measurement> = all
        .iter()
        .map(|q| {
            let mut m = Measurement::position(q.clone(), [0.0; 3]);
            if q.len() == chain.dof() && q.iter().all(|v| v.is_finite()) {
                let t = chain.pose(q, None);
                m.position = t.translation;
                m.orientation = full_pose.then_some(t.rotation);
            }
            m
        })
        .collect();
    let problem = Problem::new(chain, &data, options)?;
    let every: Vec<usize> = (0..chain.params().len()).collect();
    let (_, jac) = problem.eval(chain, Some(&every));
    let jac = jac.ok_or(CalibError::Diverged)?;
    let reach = data
        .iter()
        .map(|m| math::norm(m.position))
        .fold(0.1f64, f64::max);
    let (free, _) = identifiability(chain, &jac, reach, options.rank_tolerance, full_pose, false);
    let r = free.len();
    let rows = if full_pose { 6 } else { 3 };
    let n = all.len();
    let scale: Vec<f64> = free
        .iter()
        .map(|&p| (jac.column(p).norm() / (n.max(1) as f64).sqrt()).max(1e-300))
        .collect();
    let block =
        |i: usize| DMatrix::from_fn(rows, r, |a, c| jac[(i * rows + a, free[c])] / scale[c]);
    // W: the workspace's mean position information, same scaling.
    let mut wmat = DMatrix::<f64>::zeros(r, r);
    let mut tw = Vec::new();
    let samples = super::random_configurations(chain, 200, options.seed ^ 0x5eed);
    for q in &samples {
        let t = chain.pose(q, Some(&mut tw));
        let x = t.translation;
        let jp = DMatrix::from_fn(3, r, |a, c| {
            let p = free[c];
            math::add(tw[p].linear, math::cross(tw[p].angular, x))[a] / scale[c]
        });
        wmat += jp.transpose() * jp;
    }
    wmat /= samples.len().max(1) as f64;
    let eps = 1e-6;
    let blocks: Vec<DMatrix<f64>> = (0..n).map(block).collect();
    let mut info = DMatrix::<f64>::identity(r, r) * eps;
    for u in &blocks[..m0] {
        info += u.transpose() * u;
    }
    let mut ainv = info
        .try_inverse()
        .unwrap_or_else(|| DMatrix::<f64>::identity(r, r) / eps);
    let mut chosen = Vec::with_capacity(k.min(n - m0));
    let mut taken = vec![false; n];
    for t in taken.iter_mut().take(m0) {
        *t = true;
    }
    for _ in 0..k.min(n - m0) {
        let mut best: Option<(usize, f64)> = None;
        for (i, u) in blocks.iter().enumerate() {
            if taken[i] {
                continue;
            }
            let b = u * &ainv;
            let s = DMatrix::<f64>::identity(rows, rows) + &b * u.transpose();
            let Some(si) = s.try_inverse() else { continue };
            let gain = (si * &b * &wmat * b.transpose()).trace();
            if best.is_none_or(|(_, g)| gain > g) {
                best = Some((i, gain));
            }
        }
        let Some((i, _)) = best else { break };
        let u = &blocks[i];
        let b = u * &ainv;
        let s = DMatrix::<f64>::identity(rows, rows) + &b * u.transpose();
        if let Some(si) = s.try_inverse() {
            ainv -= b.transpose() * si * &b;
        }
        taken[i] = true;
        chosen.push(i);
    }
    let campaign: Vec<usize> = (0..m0).chain(chosen.iter().copied()).collect();
    let mut stacked = DMatrix::zeros(campaign.len() * rows, r);
    for (s, &i) in campaign.iter().enumerate() {
        stacked
            .view_mut((s * rows, 0), (rows, r))
            .copy_from(&blocks[i]);
    }
    let mut unit = stacked.clone();
    for c in 0..r {
        let nrm = unit.column(c).norm();
        if nrm > 0.0 {
            unit.column_mut(c).scale_mut(1.0 / nrm);
        }
    }
    let mut sv: Vec<f64> = super::checked_svd(unit, false, false)
        .map(|s| s.singular_values.iter().copied().collect())
        .unwrap_or_default();
    // Fewer rows than parameters: the SVD gives one value a row, and the
    // others are 0 (a rank of at most the rows). Left out, the few values
    // there are looked well conditioned.
    sv.resize(sv.len().max(r), 0.0);
    let info = stacked.transpose() * &stacked;
    // The rows are divided by σ (Problem::eval), W's are not: divide by σ²
    // for the variance per unit measurement variance. A campaign that
    // cannot identify every parameter has none.
    let smax = sv.iter().fold(0.0f64, |m, v| m.max(*v));
    let full_rank = sv.len() == r && sv.iter().all(|v| *v > 1e-10 * smax);
    let workspace_variance = match info.try_inverse() {
        Some(m) if full_rank => {
            (&wmat * m).trace() / (options.sigma_position * options.sigma_position)
        }
        _ => f64::INFINITY,
    };
    Ok(Selection {
        indices: chosen.iter().map(|i| i - m0).collect(),
        observability: observability(&sv, campaign.len()),
        rank: r,
        workspace_variance,
    })
}
