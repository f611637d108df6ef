//! Kinematic calibration: the robot's true geometry from measured poses.
//!
//! A [`Chain`] (product of exponentials, Hayati-modified DH or plain DH,
//! always with base and tool) is fitted to [`Measurement`]s (joint values
//! and the measured end point, optionally the orientation) by
//! Levenberg–Marquardt on the analytic identification Jacobian, with a
//! Huber loss by iteratively reweighted least squares. Before the fit, the
//! singular value decomposition of the column-scaled identification
//! Jacobian gives its rank; parameters with no effect on the measurements
//! or redundant with others are held at their nominal values and named in
//! the report with the reason (the rank is found again at the fitted
//! geometry, and a parameter redundant only there keeps the correction the
//! first fit gave it). After it: parameter standard deviations
//! (residual variance factor, at least 1, × (JᵀWJ)⁻¹ on the identifiable
//! subspace), the
//! predicted position accuracy over the workspace, the observability
//! indices and the condition number of the pose set.
//!
//! ```
//! use fkin::calibrate::{self, Chain, Options, SimulateOptions};
//! let nominal = fkin::convert::dh_to_poe(&fkin::robots::ur5()).unwrap();
//! let sim = SimulateOptions::default();
//! let truth = calibrate::perturb(&nominal, &sim, 7).unwrap();
//! let poses = calibrate::random_configurations(&Chain::poe(&nominal).unwrap(), 30, 8);
//! let data = calibrate::simulate(&truth, &poses, &sim, 9).unwrap();
//! let fit = calibrate::calibrate(&Chain::poe(&nominal).unwrap(), &data, &Options::default()).unwrap();
//! assert!(fit.after.position_rms < 0.04e-3);
//! ```

mod chain;
mod csv;
mod select;
mod simulate;
#[cfg(feature = "urdf")]
mod urdf_out;

pub use chain::{Chain, ChainError, ModelKind, Param, ParamGroup, ParamKind, HAYATI_PARALLEL};
pub use csv::{
    has_orientation_columns, joint_columns, read_configurations, read_csv, read_csv_of_chain,
    write_csv, write_csv_named, CsvError, CsvUnits,
};
pub use select::{select_next_poses, select_poses, Selection};
pub use simulate::{perturb, random_configurations, simulate, SimulateOptions};
#[cfg(feature = "urdf")]
pub use urdf_out::{calibrated_urdf, CalibratedUrdf, CalibratedUrdfError};

use nalgebra::{DMatrix, DVector};

use crate::math::{self, Rotation, Transform, Twist, Vec3};

/// One measurement: joint values and what was measured at them.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    /// Joint values (radians, metres), one per joint.
    pub q: Vec<f64>,
    /// Measured position of the tool point in the measurement frame (m).
    pub position: Vec3,
    /// Measured orientation of the tool frame, for full-pose measurements.
    pub orientation: Option<Rotation>,
    /// The measured point in the tool frame (m); zero for the tool origin.
    pub tool_point: Vec3,
    /// Standard deviation of each position coordinate (m), if given.
    pub sigma_position: Option<f64>,
    /// Standard deviation of each rotation component (rad), if given.
    pub sigma_rotation: Option<f64>,
    /// Line of the file it came from (1-based; 0 when not from a file).
    pub line: usize,
}

impl Measurement {
    /// A position measurement of the tool origin.
    pub fn position(q: Vec<f64>, position: Vec3) -> Self {
        Measurement {
            q,
            position,
            orientation: None,
            tool_point: [0.0; 3],
            sigma_position: None,
            sigma_rotation: None,
            line: 0,
        }
    }
}

/// Solver options.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Huber loss (on the normalised residual of each measurement), by
    /// iteratively reweighted least squares; off: plain least squares.
    pub robust: bool,
    /// Position standard deviation of measurements that give none (m).
    pub sigma_position: f64,
    /// Rotation standard deviation of full-pose measurements that give none (rad).
    pub sigma_rotation: f64,
    /// Most Levenberg–Marquardt iterations.
    pub max_iterations: usize,
    /// A parameter whose scaled Jacobian column keeps less than this
    /// fraction of its length once the columns before it in the
    /// identification order are projected out is redundant.
    pub rank_tolerance: f64,
    /// Start from the rigid registration of the nominal model's points to
    /// the measured ones (for a measurement frame far from the base).
    pub register: bool,
    /// Random configurations for the predicted accuracy.
    pub accuracy_samples: usize,
    /// Seed of those configurations.
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            robust: true,
            sigma_position: 20e-6,
            sigma_rotation: 0.002_f64.to_radians(),
            max_iterations: 100,
            rank_tolerance: 1e-6,
            register: true,
            accuracy_samples: 1000,
            seed: 1,
        }
    }
}

/// Why a calibration could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibError {
    /// The model cannot be calibrated.
    #[error(transparent)]
    Chain(#[from] ChainError),
    /// No measurements.
    #[error("no measurements: give at least one line of data")]
    NoMeasurements,
    /// A measurement with the wrong number of joint values.
    #[error("{} has {got} joint values but the robot has {expected} joints", which(*.index, *.line))]
    Length {
        /// 0-based measurement index.
        index: usize,
        /// Its line.
        line: usize,
        /// Joints of the robot.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A NaN or infinite value in a measurement.
    #[error("{} has a value that is not a finite number", which(*.index, *.line))]
    NonFinite {
        /// 0-based measurement index.
        index: usize,
        /// Its line.
        line: usize,
    },
    /// A measured orientation that is not a rotation matrix.
    #[error("{}: its orientation is not a rotation (RᵀR differs from the identity by {error:.1e}, determinant {determinant:.3}); give a rotation matrix (or a unit quaternion qx, qy, qz, qw)", which(*.index, *.line))]
    NotRotation {
        /// 0-based measurement index.
        index: usize,
        /// Its line.
        line: usize,
        /// Largest entry of `RᵀR − I`.
        error: f64,
        /// `det R`.
        determinant: f64,
    },
    /// A standard deviation that is zero, negative, not finite or beyond
    /// [`MAX_SIGMA`].
    #[error("a measurement standard deviation must be a positive number from {MIN_SIGMA:e} to {MAX_SIGMA:e} (metres or radians), got {0:e}")]
    BadSigma(f64),
    /// A measured length or joint value far beyond any robot.
    #[error("{}: {what} {value:e} is beyond ±{MAX_MEASURED:e}; check the units (metres and radians unless --mm or --deg) and the columns", which(*.index, *.line))]
    OutOfRange {
        /// 0-based measurement index.
        index: usize,
        /// Its line.
        line: usize,
        /// "a position coordinate", "a joint value", "a tool point coordinate".
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// Fewer measured values than identifiable parameters.
    #[error(
        "{values} measured values are too few for the {params} identifiable parameters of this \
         model: give at least {} position measurements at varied poses (or a third fewer with \
         orientation)",
        (params + 1).div_ceil(3)
    )]
    TooFew {
        /// Measured scalar values.
        values: usize,
        /// Identifiable parameters.
        params: usize,
    },
    /// The solution left the range where numbers are finite.
    #[error("the fit diverged (non-finite values); check the measurement units (--mm, --deg) and frames")]
    Diverged,
}

/// The largest measured coordinate or joint value taken (metres or
/// radians): far beyond any robot, and small enough that squares and
/// products of the fit stay finite.
pub const MAX_MEASURED: f64 = 1e6;

/// The largest measurement standard deviation taken (metres or radians).
pub const MAX_SIGMA: f64 = 1e3;

/// The smallest measurement standard deviation taken (metres or radians):
/// a picometre, far below any measuring instrument. Much smaller σ make the
/// normalised residuals overflow (σ = 1e-300 made the fit diverge).
pub const MIN_SIGMA: f64 = 1e-12;

/// "measurement 6 (line 7)" for one read from a file; "measurement 6
/// (row 5 of the data)" for one given in memory (line 0).
fn which(index: usize, line: usize) -> String {
    if line > 0 {
        format!("measurement {} (line {line})", index + 1)
    } else {
        format!("measurement {} (row {index} of the data)", index + 1)
    }
}

/// Whether a parameter was identified, and if not why.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Identified.
    Free,
    /// Held at its nominal value: it has no effect on the measurements.
    Unobservable(String),
    /// Held at its nominal value: only a combination with the named
    /// parameters is observable.
    Redundant {
        /// The identified parameters it is redundant with.
        with: Vec<String>,
        /// Why, in words.
        reason: String,
    },
}

/// One parameter of the report.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamReport {
    /// The parameter.
    pub param: Param,
    /// Identified or held, and why.
    pub status: Status,
    /// The correction found (in the parameter's unit: m or rad). For the
    /// base's parameters, the change from the nominal base, the initial
    /// registration included: `x y z` the base origin's displacement, `rx
    /// ry rz` the rotation vector of `R · R_nominalᵀ`.
    pub correction: f64,
    /// Its standard deviation (0 for held parameters; NaN when the
    /// residual variance cannot be estimated).
    pub sigma: f64,
    /// The calibrated value, for DH-row parameters and the base (its
    /// origin `x y z` and the rotation vector `rx ry rz` of its rotation).
    pub value: Option<f64>,
}

/// Fit errors of a model on a set of measurements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitStats {
    /// Number of measurements.
    pub count: usize,
    /// RMS position error (m).
    pub position_rms: f64,
    /// Largest position error (m).
    pub position_max: f64,
    /// RMS rotation error (rad) of the full-pose measurements (0 if none).
    pub rotation_rms: f64,
    /// Largest rotation error (rad).
    pub rotation_max: f64,
    /// How many of the measurements are full poses (with an orientation):
    /// with none, the rotation errors are not measured, not zero.
    pub oriented: usize,
}

/// Observability of the pose set: the indices of Borm & Menq (O1),
/// Driels & Pathre (O2), Nahvi et al. (O3, O4) and an A-optimality index
/// (O5), from the singular values σ of the identification Jacobian with
/// unit-length columns over the identified parameters (k of them, L poses):
/// `O1 = (σ1⋯σk)^(1/k)/√L`, `O2 = σmin/σmax`, `O3 = σmin`,
/// `O4 = σmin²/σmax`, `O5 = 1/Σ(1/σi²) = 1/trace((JᵀJ)⁻¹)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observability {
    /// O1.
    pub o1: f64,
    /// O2 (inverse condition number).
    pub o2: f64,
    /// O3 (smallest singular value).
    pub o3: f64,
    /// O4 (noise amplification index).
    pub o4: f64,
    /// O5.
    pub o5: f64,
    /// Condition number σmax/σmin.
    pub condition: f64,
}

/// The predicted position accuracy of the calibrated model: the standard
/// deviation of the tool point (√trace of its covariance from the
/// parameters' covariance) over random configurations within the limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accuracy {
    /// RMS over the samples (m).
    pub rms: f64,
    /// Largest (m).
    pub max: f64,
    /// Number of configurations.
    pub samples: usize,
}

/// The result of [`calibrate`].
#[derive(Clone, Debug)]
pub struct Calibration {
    /// The calibrated model.
    pub chain: Chain,
    /// Every parameter: status, correction, standard deviation.
    pub params: Vec<ParamReport>,
    /// Rank of the identification Jacobian (= identified parameters).
    pub rank: usize,
    /// Singular values of the scaled Jacobian of the identified parameters at the solution.
    pub singular_values: Vec<f64>,
    /// Observability indices of the pose set.
    pub observability: Observability,
    /// The nominal model on the fitting set.
    pub before: FitStats,
    /// The nominal model after the rigid registration alone.
    pub registered: FitStats,
    /// The calibrated model on the fitting set.
    pub after: FitStats,
    /// Residual variance factor (≈ 1 when the given σ are right).
    pub variance_factor: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Measurements the Huber loss weighted down below 1/2 (0-based).
    pub outliers: Vec<usize>,
    /// Predicted position accuracy over the workspace.
    pub predicted: Accuracy,
    /// Indices of the identified parameters.
    pub free: Vec<usize>,
    /// Covariance of the identified parameters (in `free` order).
    pub covariance: Vec<Vec<f64>>,
}

impl Calibration {
    /// Why this fit is not to be believed, when it is not: the residuals
    /// far beyond the stated σ (a variance factor over 10⁴, residuals 100 ×
    /// σ), or joint corrections no manufacturing error makes (over 0.1 m
    /// or 10° for a joint's geometry or zero offset). Both come from wrong
    /// units (millimetres read as metres, degrees as radians), a wrong
    /// joint column order or σ, far more often than from the robot.
    pub fn implausible(&self) -> Option<String> {
        let mut why = Vec::new();
        if self.variance_factor > 1e4 {
            why.push(format!(
                "the residuals are {} times the stated σ (variance factor {:.2e})",
                crate::dh::people_number(self.variance_factor.sqrt().round(), 0),
                self.variance_factor
            ));
        }
        let joint =
            |p: &ParamReport| matches!(p.param.group, ParamGroup::Joint(_) | ParamGroup::Offset(_));
        let identified = |p: &&ParamReport| p.status == Status::Free && joint(p);
        let length = self
            .params
            .iter()
            .filter(identified)
            .filter(|p| p.param.kind == ParamKind::Length)
            .map(|p| p.correction.abs())
            .fold(0.0, f64::max);
        let angle = self
            .params
            .iter()
            .filter(identified)
            .filter(|p| p.param.kind == ParamKind::Angle)
            .map(|p| p.correction.abs())
            .fold(0.0, f64::max);
        if length > 0.1 || angle > 10f64.to_radians() {
            why.push(format!(
                "joint corrections reach {:.0} mm and {:.1}°, far beyond manufacturing errors",
                length * 1e3,
                angle.to_degrees()
            ));
        }
        (!why.is_empty()).then(|| why.join("; "))
    }

    /// The predicted standard deviation (m, √trace of the covariance) of
    /// the calibrated position of `tool_point` at `q`.
    pub fn position_sigma(&self, q: &[f64], tool_point: Vec3) -> f64 {
        let mut tw = Vec::new();
        let t = self.chain.pose(q, Some(&mut tw));
        let x = t.transform_point(tool_point);
        let rows: Vec<Vec3> = self
            .free
            .iter()
            .map(|&p| math::add(tw[p].linear, math::cross(tw[p].angular, x)))
            .collect();
        let mut var = 0.0;
        for a in 0..rows.len() {
            for b in 0..rows.len() {
                var += math::dot(rows[a], rows[b]) * self.covariance[a][b];
            }
        }
        var.max(0.0).sqrt()
    }
}

/// The measured values of the data: position rows and, for full poses,
/// rotation rows, each divided by its σ.
struct Problem<'a> {
    data: &'a [Measurement],
    sigma_p: Vec<f64>,
    sigma_r: Vec<f64>,
    rows: usize,
}

impl<'a> Problem<'a> {
    fn new(chain: &Chain, data: &'a [Measurement], o: &Options) -> Result<Self, CalibError> {
        if data.is_empty() {
            return Err(CalibError::NoMeasurements);
        }
        let sigma_ok = |s: f64| (MIN_SIGMA..=MAX_SIGMA).contains(&s);
        for s in [o.sigma_position, o.sigma_rotation] {
            if !sigma_ok(s) {
                return Err(CalibError::BadSigma(s));
            }
        }
        let n = chain.dof();
        let mut rows = 0;
        let mut sigma_p = Vec::with_capacity(data.len());
        let mut sigma_r = Vec::with_capacity(data.len());
        for (i, m) in data.iter().enumerate() {
            if m.q.len() != n {
                return Err(CalibError::Length {
                    index: i,
                    line: m.line,
                    expected: n,
                    got: m.q.len(),
                });
            }
            let rot_ok = m
                .orientation
                .is_none_or(|r| r.0.iter().flatten().all(|v| v.is_finite()));
            let finite =
                m.q.iter()
                    .chain(&m.position)
                    .chain(&m.tool_point)
                    .all(|v| v.is_finite());
            if !finite || !rot_ok {
                return Err(CalibError::NonFinite {
                    index: i,
                    line: m.line,
                });
            }
            let groups: [(&'static str, &[f64]); 3] = [
                ("a joint value", &m.q),
                ("a position coordinate", &m.position),
                ("a tool point coordinate", &m.tool_point),
            ];
            for (what, values) in groups {
                if let Some(&value) = values.iter().find(|v| v.abs() > MAX_MEASURED) {
                    return Err(CalibError::OutOfRange {
                        index: i,
                        line: m.line,
                        what,
                        value,
                    });
                }
            }
            // As `Transform::from_matrix` accepts a rotation.
            if let Some(r) = &m.orientation {
                let (error, determinant) = (r.orthonormality_error(), r.determinant());
                if !(error <= 1e-6 && determinant > 0.0) {
                    return Err(CalibError::NotRotation {
                        index: i,
                        line: m.line,
                        error,
                        determinant,
                    });
                }
            }
            let sp = m.sigma_position.unwrap_or(o.sigma_position);
            let sr = m.sigma_rotation.unwrap_or(o.sigma_rotation);
            for s in [sp, sr] {
                if !sigma_ok(s) {
                    return Err(CalibError::BadSigma(s));
                }
            }
            sigma_p.push(sp);
            sigma_r.push(sr);
            rows += if m.orientation.is_some() { 6 } else { 3 };
        }
        Ok(Problem {
            data,
            sigma_p,
            sigma_r,
            rows,
        })
    }

    /// Normalised residuals (measured − predicted) / σ and, with `free`,
    /// the Jacobian of the prediction over those parameters.
    fn eval(&self, chain: &Chain, free: Option<&[usize]>) -> (Vec<f64>, Option<DMatrix<f64>>) {
        let mut r = Vec::with_capacity(self.rows);
        let mut jac = free.map(|f| DMatrix::zeros(self.rows, f.len()));
        let mut tw: Vec<Twist> = Vec::new();
        let mut row = 0;
        for (i, m) in self.data.iter().enumerate() {
            let t = chain.pose(&m.q, jac.is_some().then_some(&mut tw));
            let x = t.transform_point(m.tool_point);
            let sp = self.sigma_p[i];
            for k in 0..3 {
                r.push((m.position[k] - x[k]) / sp);
            }
            if let (Some(j), Some(f)) = (jac.as_mut(), free) {
                for (c, &p) in f.iter().enumerate() {
                    let dx = math::add(tw[p].linear, math::cross(tw[p].angular, x));
                    for k in 0..3 {
                        j[(row + k, c)] = dx[k] / sp;
                    }
                }
            }
            row += 3;
            if let Some(rm) = m.orientation {
                let sr = self.sigma_r[i];
                let e = math::log_so3(&(rm * t.rotation.transpose()));
                for k in 0..3 {
                    r.push(e[k] / sr);
                }
                if let (Some(j), Some(f)) = (jac.as_mut(), free) {
                    for (c, &p) in f.iter().enumerate() {
                        for k in 0..3 {
                            j[(row + k, c)] = tw[p].angular[k] / sr;
                        }
                    }
                }
                row += 3;
            }
        }
        (r, jac)
    }

    /// `(start, len)` of each measurement's rows.
    fn blocks(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::with_capacity(self.data.len());
        let mut s = 0;
        for m in self.data {
            let len = if m.orientation.is_some() { 6 } else { 3 };
            out.push((s, len));
            s += len;
        }
        out
    }
}

/// Fit errors of `chain` on `data` (any lengths mismatch is an error).
///
/// # Errors
/// [`CalibError::Length`] and [`CalibError::NonFinite`] for bad data.
pub fn fit_stats(chain: &Chain, data: &[Measurement]) -> Result<FitStats, CalibError> {
    Problem::new(chain, data, &Options::default())?;
    Ok(stats(chain, data))
}

fn stats(chain: &Chain, data: &[Measurement]) -> FitStats {
    let (mut sp, mut mp, mut sr, mut mr, mut nr) = (0.0, 0.0f64, 0.0, 0.0f64, 0usize);
    for m in data {
        let t = chain.pose(&m.q, None);
        let e = math::norm(math::sub(m.position, t.transform_point(m.tool_point)));
        sp += e * e;
        mp = mp.max(e);
        if let Some(rm) = m.orientation {
            let a = math::norm(math::log_so3(&(rm * t.rotation.transpose())));
            sr += a * a;
            mr = mr.max(a);
            nr += 1;
        }
    }
    let n = data.len().max(1) as f64;
    FitStats {
        count: data.len(),
        position_rms: (sp / n).sqrt(),
        position_max: mp,
        rotation_rms: if nr > 0 { (sr / nr as f64).sqrt() } else { 0.0 },
        rotation_max: mr,
        oriented: nr,
    }
}

/// Median of the chi distribution with `k` degrees of freedom (Wilson–Hilferty).
fn chi_median(k: usize) -> f64 {
    let k = k as f64;
    (k * (1.0 - 2.0 / (9.0 * k)).powi(3)).sqrt()
}

/// √ of the 95 % quantile of χ²(k): the Huber threshold of a block.
fn huber_c(k: usize) -> f64 {
    match k {
        3 => 7.8147_f64.sqrt(),
        _ => 12.5916_f64.sqrt(),
    }
}

/// Normalised block norms.
fn block_norms(r: &[f64], blocks: &[(usize, usize)]) -> Vec<f64> {
    blocks
        .iter()
        .map(|&(s, l)| r[s..s + l].iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect()
}

/// The robust scale: median block norm over the chi median.
fn robust_scale(norms: &[f64], blocks: &[(usize, usize)]) -> f64 {
    let mut v: Vec<f64> = norms
        .iter()
        .zip(blocks)
        .map(|(n, b)| n / chi_median(b.1))
        .collect();
    v.sort_by(f64::total_cmp);
    let med = if v.is_empty() {
        1.0
    } else if v.len() % 2 == 1 {
        v[v.len() / 2]
    } else {
        0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
    };
    med.max(1e-9)
}

/// Huber cost and weights of blocks at scale `s`.
fn huber(norms: &[f64], blocks: &[(usize, usize)], s: f64, robust: bool) -> (f64, Vec<f64>) {
    let mut cost = 0.0;
    let mut w = Vec::with_capacity(norms.len());
    for (t, b) in norms.iter().zip(blocks) {
        let c = huber_c(b.1) * s;
        if !robust || *t <= c {
            cost += 0.5 * t * t;
            w.push(1.0);
        } else {
            cost += c * t - 0.5 * c * c;
            w.push(c / t);
        }
    }
    (cost, w)
}

/// The rigid transform that best maps `from` onto `to` (Kabsch), or `None`
/// for fewer than three points or points on a line.
fn register(from: &[Vec3], to: &[Vec3]) -> Option<Transform> {
    if from.len() < 3 {
        return None;
    }
    let n = from.len() as f64;
    let mean = |p: &[Vec3]| {
        let mut c = [0.0; 3];
        for v in p {
            c = math::add(c, *v);
        }
        math::scale(c, 1.0 / n)
    };
    let (cf, ct) = (mean(from), mean(to));
    let mut h = nalgebra::Matrix3::<f64>::zeros();
    for (a, b) in from.iter().zip(to) {
        let (a, b) = (math::sub(*a, cf), math::sub(*b, ct));
        for i in 0..3 {
            for j in 0..3 {
                h[(i, j)] += a[i] * b[j];
            }
        }
    }
    if !h.iter().all(|v| v.is_finite()) {
        return None;
    }
    let svd = h.try_svd(true, true, f64::EPSILON, SVD_ITERATIONS)?;
    let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    if !(s[1] > 1e-9 * s[0]) {
        return None;
    }
    let (u, vt) = (svd.u?, svd.v_t?);
    let v = vt.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let r =
        v * nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, d)) * u.transpose();
    let rot = Rotation([
        [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
        [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
        [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
    ]);
    let t = math::sub(ct, rot.apply(cf));
    Some(Transform::new(rot, t))
}

/// The order in which parameters are kept when some are redundant: those
/// earlier win. POE: screws, home pose, offsets, base (the screws are in
/// the measurement frame, so they carry the base; offsets fold into later
/// screws). DH: base, tool, rows (so that e.g. `d1` yields to `base z`).
fn keep_order(chain: &Chain) -> Vec<usize> {
    let rank = |g: ParamGroup| match (chain.kind, g) {
        (ModelKind::Poe, ParamGroup::Joint(_)) => 0,
        (ModelKind::Poe, ParamGroup::Tool) => 1,
        (ModelKind::Poe, ParamGroup::Offset(_)) => 2,
        (ModelKind::Poe, _) => 3,
        (_, ParamGroup::Base) => 0,
        (_, ParamGroup::Tool) => 1,
        _ => 2,
    };
    let mut idx: Vec<usize> = (0..chain.params().len()).collect();
    idx.sort_by_key(|&i| rank(chain.params()[i].group));
    idx
}

/// Takes out of `kept` the parameters that the measurements do not
/// determine (1σ past [`plausible`], from the kept columns of `jac`, whose
/// rows are in units of the measurements' σ), the most uncertain first;
/// returns them with the σ they had.
fn hold_undetermined(
    jac: &DMatrix<f64>,
    norms: &[f64],
    params: &[Param],
    kept: &mut Vec<usize>,
) -> Vec<(usize, f64)> {
    let mut weak = Vec::new();
    while !kept.is_empty() {
        let sub = DMatrix::from_fn(jac.nrows(), kept.len(), |r, k| {
            jac[(r, kept[k])] / norms[kept[k]]
        });
        let Some(svd) = checked_svd(sub, false, true) else {
            break;
        };
        let Some(vt) = svd.v_t.as_ref() else {
            break;
        };
        let s = &svd.singular_values;
        let smax = s.iter().fold(0.0f64, |m, v| m.max(*v));
        // σ of parameter k: √((JᵀJ)⁻¹)ₖₖ, unscaled from unit columns.
        let sigma = |k: usize| -> f64 {
            let var: f64 = (0..s.len())
                .map(|i| {
                    if s[i] > 1e-12 * smax {
                        (vt[(i, k)] / s[i]).powi(2)
                    } else if vt[(i, k)].abs() > 1e-9 {
                        f64::INFINITY
                    } else {
                        0.0
                    }
                })
                .sum();
            var.sqrt() / norms[kept[k]]
        };
        let worst = (0..kept.len())
            .map(|k| (k, sigma(k)))
            .map(|(k, sd)| (k, sd, sd / plausible(&params[kept[k]])))
            .filter(|(_, _, ratio)| *ratio > 1.0)
            .max_by(|a, b| a.2.total_cmp(&b.2));
        let Some((k, sd, _)) = worst else {
            break;
        };
        weak.push((kept.remove(k), sd));
    }
    weak
}

/// The largest uncertainty (1σ) a parameter may have and still count as
/// identified: the corrections no manufacturing error exceeds (as
/// [`Calibration::implausible`] judges them), 0.1 m and 10°.
fn plausible(p: &Param) -> f64 {
    match p.kind {
        ParamKind::Length => 0.1,
        ParamKind::Angle => 10f64.to_radians(),
    }
}

/// Column scale for comparing parameters of both units: angles act through
/// the lever arm `reach`.
fn unit_scale(p: &Param, reach: f64) -> f64 {
    match p.kind {
        ParamKind::Length => 1.0,
        ParamKind::Angle => reach,
    }
}

/// Which parameters can be identified from `jac` (all parameters'
/// columns): the rest with the reason.
fn identifiability(
    chain: &Chain,
    jac: &DMatrix<f64>,
    reach: f64,
    tol: f64,
    has_orientation: bool,
    has_tool_points: bool,
) -> (Vec<usize>, Vec<(usize, Status)>) {
    let params = chain.params();
    let norms: Vec<f64> = (0..params.len()).map(|j| jac.column(j).norm()).collect();
    let biggest = norms
        .iter()
        .zip(params)
        .map(|(n, p)| n * unit_scale(p, reach))
        .fold(0.0, f64::max);
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut kept: Vec<usize> = Vec::new();
    let mut redundant: Vec<usize> = Vec::new();
    let mut fixed = Vec::new();
    for j in keep_order(chain) {
        let p = &params[j];
        if !(norms[j] * unit_scale(p, reach) > 1e-9 * biggest) {
            let why = if p.group == ParamGroup::Tool
                && p.kind == ParamKind::Angle
                && !has_orientation
            {
                if has_tool_points {
                    "the measured tool points do not constrain this rotation; add points off its axis or measure orientation".to_string()
                } else {
                    "position-only measurements of one tool point do not see the tool's orientation; measure orientation or several tool points".to_string()
                }
            } else {
                "it has no effect on the measured values at these poses".to_string()
            };
            fixed.push((j, Status::Unobservable(why)));
            continue;
        }
        let mut c = jac.column(j).into_owned() / norms[j];
        for _ in 0..2 {
            for b in &basis {
                let d = b.dot(&c);
                c -= b * d;
            }
        }
        let left = c.norm();
        if left < tol {
            redundant.push(j);
        } else {
            basis.push(c / left);
            kept.push(j);
        }
    }
    // The rank test passes columns barely out of the span of the others (a
    // wrist seen from its centre, after a fit has moved the geometry by
    // noise), whose parameters the measurements do not determine: their σ
    // (the rows are in units of the measurements' σ) is past any plausible
    // correction. The most uncertain of them is held, and the σ of the rest
    // found again, until every kept parameter is determined.
    let weak = hold_undetermined(jac, &norms, params, &mut kept);
    redundant.extend(weak.iter().map(|(j, _)| *j));
    if !redundant.is_empty() {
        // Each held column as a least-squares combination of the kept ones
        // (one decomposition for all of them), to name its partners.
        let sub = DMatrix::from_fn(jac.nrows(), kept.len(), |r, k| {
            jac[(r, kept[k])] / norms[kept[k]]
        });
        let svd = checked_svd(sub, true, true);
        for &j in &redundant {
            let p = &params[j];
            let target = jac.column(j).into_owned() / norms[j];
            let coef = svd
                .as_ref()
                .and_then(|s| s.solve(&target, 1e-12).ok())
                .unwrap_or_else(|| DVector::zeros(kept.len()));
            let mut order: Vec<usize> = (0..kept.len()).collect();
            order.sort_by(|a, b| coef[*b].abs().total_cmp(&coef[*a].abs()));
            let top = coef.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let with: Vec<String> = order
                .iter()
                .take(3)
                .filter(|&&k| coef[k].abs() > 0.1 * top)
                .map(|&k| params[kept[k]].name.clone())
                .collect();
            let weakly = weak.iter().find(|(k, _)| *k == j).map(|(_, s)| *s);
            let reason = match (chain.kind, p.group) {
                _ if weakly.is_some() => format!(
                    "the measurements leave it uncertain by ±{} ({}): more poses that move it, \
                     or measured orientations, would identify it",
                    match p.kind {
                        ParamKind::Length => format!("{:.3} m", weakly.unwrap_or(0.0)),
                        ParamKind::Angle => format!("{:.3}°", weakly.unwrap_or(0.0).to_degrees()),
                    },
                    if with.is_empty() {
                        "they see it only in combination with the others".to_string()
                    } else {
                        format!("they see it mostly in a combination with {}", with.join(", "))
                    }
                ),
                (ModelKind::Poe, ParamGroup::Base) => {
                    "not fitted: the screws and home pose are identified in the measurement frame, so they carry the base; its correction is the initial registration's".to_string()
                }
                (ModelKind::Poe, ParamGroup::Offset(_)) => {
                    "a zero offset in the product of exponentials only turns the later screws and the home pose, which are identified".to_string()
                }
                _ => format!(
                    "only a combination with {} changes the measured values",
                    with.join(", ")
                ),
            };
            fixed.push((j, Status::Redundant { with, reason }));
        }
    }
    kept.sort_unstable();
    (kept, fixed)
}

/// Solves `(A + λ·diag A) Δ = g`.
fn damped_step(a: &DMatrix<f64>, g: &DVector<f64>, lambda: f64) -> Option<DVector<f64>> {
    let mut m = a.clone();
    for i in 0..m.nrows() {
        let d = a[(i, i)].max(1e-300);
        m[(i, i)] += lambda * d;
    }
    nalgebra::linalg::Cholesky::new(m).map(|c| c.solve(g))
}

/// Calibrates `nominal` to `data`.
///
/// # Errors
/// [`CalibError`] for bad data, fewer values than identifiable parameters,
/// or a fit that diverges.
pub fn calibrate(
    nominal: &Chain,
    data: &[Measurement],
    options: &Options,
) -> Result<Calibration, CalibError> {
    let problem = Problem::new(nominal, data, options)?;
    let blocks = problem.blocks();
    let before = stats(nominal, data);
    let mut chain = nominal.clone();
    if options.register {
        let from: Vec<Vec3> = data
            .iter()
            .map(|m| chain.pose(&m.q, None).transform_point(m.tool_point))
            .collect();
        let to: Vec<Vec3> = data.iter().map(|m| m.position).collect();
        if let Some(t) = register(&from, &to) {
            chain.premultiply_base(&t);
        }
    }
    let registered = stats(&chain, data);
    let start = chain.clone();
    let reach = data
        .iter()
        .map(|m| math::norm(m.position))
        .fold(0.1f64, f64::max);
    let all: Vec<usize> = (0..chain.params().len()).collect();
    let has_orientation = data.iter().any(|m| m.orientation.is_some());
    let has_tool_points = data.iter().any(|m| m.tool_point != [0.0; 3]);
    let np = chain.params().len();
    let mut correction = vec![0.0; np];
    let mut iterations = 0;
    // Identify, fit, and identify again at the solution: a parameter
    // unobservable at the nominal geometry (a wrist seen from its centre)
    // may be observable at the fitted one (the tool found 1 mm off it).
    let mut free: Vec<usize> = Vec::new();
    let mut fixed = Vec::new();
    for _pass in 0..3 {
        let (_, full) = problem.eval(&chain, Some(&all));
        let full = full.ok_or(CalibError::Diverged)?;
        let (f, x) = identifiability(
            &chain,
            &full,
            reach,
            options.rank_tolerance,
            has_orientation,
            has_tool_points,
        );
        if f.len() >= problem.rows {
            // So few rows bound the rank: count what varied poses identify,
            // so that the message gives the number needed, not a bound
            // that moves with each added measurement.
            let params = identifiable_in_general(
                &chain,
                options,
                reach,
                &all,
                has_orientation,
                has_tool_points,
            )
            .max(f.len());
            return Err(CalibError::TooFew {
                values: problem.rows,
                params,
            });
        }
        if f == free {
            break;
        }
        // A parameter free in the last fit and held now (the measurements do
        // not determine it at the fitted geometry) may have wandered along
        // the direction they do not see: fit again from the start, so that
        // it is held at nominal, not where it wandered to.
        if free.iter().any(|p| !f.contains(p)) {
            chain = start.clone();
            correction.fill(0.0);
        }
        free = f;
        fixed = x;
        iterations += levenberg_marquardt(
            &problem,
            &blocks,
            &mut chain,
            &free,
            &mut correction,
            reach,
            options,
        );
    }
    let (r, jac) = problem.eval(&chain, Some(&free));
    if !r.iter().all(|v| v.is_finite()) {
        return Err(CalibError::Diverged);
    }
    // Statistics at the solution.
    let j = jac.ok_or(CalibError::Diverged)?;
    let norms = block_norms(&r, &blocks);
    let s = robust_scale(&norms, &blocks);
    let (_, w) = huber(&norms, &blocks, s, options.robust);
    let dof = problem.rows as f64 - free.len() as f64;
    let chi2: f64 = norms.iter().zip(&w).map(|(t, w)| w * t * t).sum();
    let variance_factor = if dof > 0.0 { chi2 / dof } else { f64::NAN };
    let k = free.len();
    let col: Vec<f64> = (0..k).map(|c| j.column(c).norm().max(1e-300)).collect();
    let mut scaled = j.clone();
    let mut wscaled = j.clone();
    for (bi, &(st, len)) in blocks.iter().enumerate() {
        for row in st..st + len {
            for c in 0..k {
                scaled[(row, c)] /= col[c];
                wscaled[(row, c)] *= w[bi].sqrt() / col[c];
            }
        }
    }
    let mut sv: Vec<f64> = checked_svd(scaled.clone(), false, false)
        .ok_or(CalibError::Diverged)?
        .singular_values
        .iter()
        .copied()
        .collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    let observability = observability(&sv, data.len());
    // Covariance of the free parameters: s²·D (Vᵀ S⁻² V) D.
    let wsvd = checked_svd(wscaled, false, true).ok_or(CalibError::Diverged)?;
    let mut cov = DMatrix::zeros(k, k);
    if let Some(vt) = wsvd.v_t.as_ref() {
        let smax = wsvd.singular_values.iter().fold(0.0f64, |m, v| m.max(*v));
        for (i, &si) in wsvd.singular_values.iter().enumerate() {
            if si > 1e-12 * smax {
                let row = vt.row(i);
                for a in 0..k {
                    for b in 0..k {
                        cov[(a, b)] += row[a] * row[b] / (si * si);
                    }
                }
            }
        }
    }
    // The residuals' variance scales the covariance, but never below the
    // measurements' own: a fit closer than the stated σ (an exact fit of
    // repeated poses) does not make the parameters surer than the
    // measurements are. No estimate (no redundancy) stays NaN.
    let scale = if variance_factor.is_nan() {
        f64::NAN
    } else {
        variance_factor.max(1.0)
    };
    for a in 0..k {
        for b in 0..k {
            cov[(a, b)] *= scale / (col[a] * col[b]);
        }
    }
    let predicted = predicted_accuracy(&chain, &free, &cov, data, options);
    let values = chain.row_values();
    let mut params: Vec<ParamReport> = chain
        .params()
        .iter()
        .enumerate()
        .map(|(i, p)| ParamReport {
            param: p.clone(),
            status: Status::Free,
            correction: correction[i],
            sigma: 0.0,
            value: values[i],
        })
        .collect();
    for (k, &p) in free.iter().enumerate() {
        params[p].sigma = cov[(k, k)].max(0.0).sqrt();
    }
    base_from_nominal(&mut params, &nominal.base(), &chain.base());
    for (p, st) in fixed {
        params[p].status = st;
    }
    let outliers = w
        .iter()
        .enumerate()
        .filter(|(_, w)| **w < 0.5)
        .map(|(i, _)| i)
        .collect();
    let after = stats(&chain, data);
    Ok(Calibration {
        chain,
        params,
        rank: k,
        singular_values: sv,
        observability,
        before,
        registered,
        after,
        variance_factor,
        iterations,
        outliers,
        predicted,
        covariance: (0..k)
            .map(|a| (0..k).map(|b| cov[(a, b)]).collect())
            .collect(),
        free,
    })
}

/// The base parameters' corrections and values against the nominal base.
/// The fit's increments start from the registered base, so summed they
/// leave out the registration: a base measured 1 mm off, and found so,
/// read as a correction of 0 while the written model moved it 1 mm.
fn base_from_nominal(params: &mut [ParamReport], nominal: &Transform, fitted: &Transform) {
    let Some(first) = params
        .iter()
        .position(|p| p.param.group == ParamGroup::Base)
    else {
        return;
    };
    let turn = math::log_so3(&(fitted.rotation * nominal.rotation.transpose()));
    let now = math::log_so3(&fitted.rotation);
    let shift = math::sub(fitted.translation, nominal.translation);
    for k in 0..3 {
        for (i, correction, value) in [
            (first + k, turn[k], now[k]),
            (first + 3 + k, shift[k], fitted.translation[k]),
        ] {
            if let Some(p) = params.get_mut(i) {
                p.correction = correction;
                p.value = Some(value);
            }
        }
    }
}

/// Levenberg–Marquardt with Huber weights over the parameters `free`,
/// from and into `chain`; adds the steps to `correction`. Returns the
/// iterations.
fn levenberg_marquardt(
    problem: &Problem,
    blocks: &[(usize, usize)],
    chain: &mut Chain,
    free: &[usize],
    correction: &mut [f64],
    reach: f64,
    options: &Options,
) -> usize {
    let np = chain.params().len();
    let expand = |d: &DVector<f64>| {
        let mut full = vec![0.0; np];
        for (k, &p) in free.iter().enumerate() {
            full[p] = d[k];
        }
        full
    };
    let (mut r, mut jac) = problem.eval(chain, Some(free));
    let mut lambda = 1e-3;
    let mut iterations = 0;
    for _ in 0..options.max_iterations {
        let Some(j) = jac.as_ref() else { break };
        let norms = block_norms(&r, blocks);
        let s = robust_scale(&norms, blocks);
        let (cost, w) = huber(&norms, blocks, s, options.robust);
        let mut wj = j.clone();
        let mut wr = DVector::from_vec(r.clone());
        for (bi, &(st, len)) in blocks.iter().enumerate() {
            let sw = w[bi].sqrt();
            for row in st..st + len {
                wr[row] *= sw;
                for c in 0..wj.ncols() {
                    wj[(row, c)] *= sw;
                }
            }
        }
        let a = wj.transpose() * &wj;
        let g = wj.transpose() * &wr;
        iterations += 1;
        let mut accepted = None;
        while lambda < 1e12 {
            let Some(step) = damped_step(&a, &g, lambda) else {
                lambda *= 10.0;
                continue;
            };
            let delta = expand(&step);
            let mut trial = chain.clone();
            trial.apply(&delta);
            let (rt, _) = problem.eval(&trial, None);
            let (ct, _) = huber(&block_norms(&rt, blocks), blocks, s, options.robust);
            if ct.is_finite() && ct <= cost {
                accepted = Some((trial, delta, ct));
                lambda = (lambda / 3.0).max(1e-12);
                break;
            }
            lambda *= 4.0;
        }
        let Some((trial, delta, ct)) = accepted else {
            break;
        };
        *chain = trial;
        for (c, d) in correction.iter_mut().zip(&delta) {
            *c += d;
        }
        let small = delta
            .iter()
            .zip(chain.params())
            .all(|(d, p)| (d * unit_scale(p, reach)).abs() < 1e-10);
        let (nr, nj) = problem.eval(chain, Some(free));
        r = nr;
        jac = nj;
        if small || cost - ct <= 1e-10 * cost.max(1e-300) {
            break;
        }
    }
    iterations
}

/// The indices of [`Observability`] from singular values (any order).
pub fn observability(sv: &[f64], poses: usize) -> Observability {
    let k = sv.len().max(1) as f64;
    let max = sv.iter().fold(0.0f64, |m, v| m.max(*v));
    let min = sv.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    let log_mean = sv.iter().map(|v| v.max(1e-300).ln()).sum::<f64>() / k;
    Observability {
        o1: log_mean.exp() / (poses.max(1) as f64).sqrt(),
        o2: min / max,
        o3: min,
        o4: min * min / max,
        o5: 1.0 / sv.iter().map(|v| 1.0 / (v * v)).sum::<f64>(),
        condition: max / min,
    }
}

fn predicted_accuracy(
    chain: &Chain,
    free: &[usize],
    cov: &DMatrix<f64>,
    data: &[Measurement],
    options: &Options,
) -> Accuracy {
    let n = options.accuracy_samples;
    if n == 0 {
        return Accuracy {
            rms: 0.0,
            max: 0.0,
            samples: 0,
        };
    }
    let tool = data.first().map_or([0.0; 3], |m| m.tool_point);
    let mut tw = Vec::new();
    let (mut sum, mut max) = (0.0, 0.0f64);
    for q in random_configurations(chain, n, options.seed) {
        let t = chain.pose(&q, Some(&mut tw));
        let x = t.transform_point(tool);
        let rows: Vec<Vec3> = free
            .iter()
            .map(|&p| math::add(tw[p].linear, math::cross(tw[p].angular, x)))
            .collect();
        let mut var = 0.0;
        for a in 0..free.len() {
            for b in 0..free.len() {
                var += math::dot(rows[a], rows[b]) * cov[(a, b)];
            }
        }
        let sd = var.max(0.0).sqrt();
        sum += sd * sd;
        max = max.max(sd);
    }
    Accuracy {
        rms: (sum / n as f64).sqrt(),
        max,
        samples: n,
    }
}

/// The identification Jacobian of `chain` over all its parameters at the
/// measurements' configurations (rows: position, then rotation for full
/// poses, each divided by the options' σ), for analysis and tests.
///
/// # Errors
/// As [`calibrate`] for bad data.
pub fn identification_jacobian(
    chain: &Chain,
    data: &[Measurement],
    options: &Options,
) -> Result<Vec<Vec<f64>>, CalibError> {
    let problem = Problem::new(chain, data, options)?;
    let all: Vec<usize> = (0..chain.params().len()).collect();
    let (_, j) = problem.eval(chain, Some(&all));
    let j = j.ok_or(CalibError::Diverged)?;
    Ok((0..j.nrows())
        .map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect())
        .collect())
}

/// The parameters of `chain` that many varied poses identify (measured as
/// the data are: with or without orientation), for the message that says
/// how many measurements are needed.
fn identifiable_in_general(
    chain: &Chain,
    options: &Options,
    reach: f64,
    all: &[usize],
    has_orientation: bool,
    has_tool_points: bool,
) -> usize {
    let n = 2 * all.len() + 8;
    // At a geometry a little off the nominal one, as the fit sees it after
    // its first pass (a wrist seen from its exact centre hides its tool).
    let mut chain = chain.clone();
    let mut rng = crate::random::SplitMix64::new(0x5eed);
    let delta: Vec<f64> = chain
        .params()
        .iter()
        .map(|_| 1e-3 * (2.0 * rng.next_f64() - 1.0))
        .collect();
    chain.apply(&delta);
    let chain = &chain;
    let data: Vec<Measurement> = random_configurations(chain, n, 0x5eed)
        .into_iter()
        .map(|q| {
            let t = chain.pose(&q, None);
            let mut m = Measurement::position(q, t.translation);
            m.orientation = has_orientation.then_some(t.rotation);
            m
        })
        .collect();
    let Ok(problem) = Problem::new(chain, &data, options) else {
        return 0;
    };
    match problem.eval(chain, Some(all)) {
        (_, Some(full)) => identifiability(
            chain,
            &full,
            reach,
            options.rank_tolerance,
            has_orientation,
            has_tool_points,
        )
        .0
        .len(),
        _ => 0,
    }
}

/// Most iterations of an SVD: nalgebra's `svd` iterates without a bound,
/// which a matrix with non-finite or extreme entries can make endless.
const SVD_ITERATIONS: usize = 10_000;

/// The SVD of `m`, or `None` for an empty matrix, one with a value that
/// is not finite, or one that does not converge (nalgebra's `svd` panics
/// on the first and may not end on the others).
fn checked_svd(
    m: DMatrix<f64>,
    u: bool,
    v: bool,
) -> Option<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    if m.is_empty() || !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    m.try_svd(u, v, f64::EPSILON, SVD_ITERATIONS)
}

/// Condition number of the identification Jacobian over the parameters
/// `columns` with unit-length columns.
pub fn condition_number(jac: &[Vec<f64>], columns: &[usize]) -> f64 {
    let m = jac.len();
    let mut a = DMatrix::from_fn(m, columns.len(), |r, c| jac[r][columns[c]]);
    for c in 0..columns.len() {
        let n = a.column(c).norm();
        if n > 0.0 {
            a.column_mut(c).scale_mut(1.0 / n);
        }
    }
    let Some(sv) = checked_svd(a, false, false).map(|s| s.singular_values) else {
        return f64::INFINITY;
    };
    let max = sv.iter().fold(0.0f64, |m, v| m.max(*v));
    let min = sv.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    max / min
}
