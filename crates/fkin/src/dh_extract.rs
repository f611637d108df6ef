//! DH tables (standard or modified) of the serial chain between two frames
//! of any [`Model`], from the common normals of consecutive joint axes.
//!
//! # Frame assignment
//!
//! The joint axes `L_1 … L_n` are taken at the zero configuration, each
//! pointing along its joint's positive motion (so a URDF axis `0 0 -1`
//! gives a DH `z` against the URDF frame's z, and the DH variable equals the
//! model's variable: no sign flips in `q`). Between consecutive axes:
//!
//! - skew axes: the unique common normal gives the line of `x` and the link
//!   length `|a|`;
//! - intersecting axes: `x = ±z_i × z_{i+1}`, `a = 0`;
//! - parallel axes (angle below [`ExtractOptions::parallel_tolerance`]): the
//!   normal through the point where the previous frame arrived on `L_i`, so
//!   that `d` is zero there (Spong's rule); the direction of `L_{i+1}` is
//!   snapped onto `L_i`'s;
//! - coincident axes: `x` carried over, `a = d = 0`.
//!
//! Of the two directions along a normal, `x` takes the one nearer the
//! previous frame's `x`, so that θ offsets stay small (and `a` may be
//! negative, as in the published UR tables).
//!
//! Frame {0} lies on `L_1` at the foot of the base frame's origin, with the
//! base's x axis projected onto it, so the base transform is the identity
//! whenever the base frame's z axis is the first joint axis. Frame {n} is
//! the tip itself where that is a valid DH frame (standard DH, tip x normal
//! to `L_n` and meeting it); otherwise it lies on `L_n` at the foot of the
//! tip's origin, x from the tip's x axis. The
//! remaining constant transforms are the table's `base` (`base_from_frame0`)
//! and `tool` (`frameN_from_tip`), so FK of the table equals
//! `base_from_tip(q)` of the model.
//!
//! Axes within [`ExtractOptions::warn_angle`] of parallel but not snapped
//! get a warning: their common normal (and so `d`) moves by about
//! `distance / angle` for a change of the angle, which is why DH is a poor
//! parameterisation for calibration there (Hayati).
//!
//! Every extraction checks itself: [`DhExtraction::residual`] is the largest
//! entry difference between FK of the table and of the model over random
//! configurations.

use std::fmt;

use crate::dh::{Convention, DhJoint, DhRow, DhTable};
use crate::math::{self, Rotation, Transform, Vec3};
use crate::model::{self, Data, FkError, FrameId, JointId, JointType, Model, Source};

/// Tolerances and checks of [`extract_dh`].
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractOptions {
    /// Axes closer than this angle (radians) to parallel are treated as
    /// parallel (default 1e-10: absorbs rounding such as `1.57079632679` for
    /// π/2). Pairs up to [`ExtractOptions::warn_angle`] are also snapped when
    /// that reproduces the model better than the exact, ill-conditioned normal.
    pub parallel_tolerance: f64,
    /// Axes closer than this angle to parallel, but not snapped, are warned
    /// about (default 0.01 rad ≈ 0.57°).
    pub warn_angle: f64,
    /// Distance (m) below which parallel axes count as coincident (default 1e-10).
    pub coincident_tolerance: f64,
    /// Random configurations of the self-check (default 64).
    pub samples: usize,
    /// Seed of the self-check.
    pub seed: u64,
}

/// Axes snapped to parallel are reported only when they were more than this
/// far apart (radians): below it the difference is floating-point rounding
/// of products of rotations (1e-16 … 1e-15 rad), under 1e-12 m of offset per
/// metre of reach, and a warning would be noise.
pub const QUIET_SNAP_ANGLE: f64 = 1e-12;

impl Default for ExtractOptions {
    fn default() -> Self {
        ExtractOptions {
            parallel_tolerance: 1e-10,
            warn_angle: 1e-2,
            coincident_tolerance: 1e-10,
            samples: 64,
            seed: 1,
        }
    }
}

/// Something the user should know about an extracted table.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum DhWarning {
    /// Consecutive axes nearly parallel: the common normal is ill-conditioned.
    NearlyParallel {
        /// The first joint.
        joint: String,
        /// The next joint.
        next: String,
        /// Angle between the axes (radians).
        angle: f64,
        /// The `d` that the common normal produced (m).
        d: f64,
    },
    /// Axes within the parallel tolerance, treated as exactly parallel.
    SnappedParallel {
        /// The first joint.
        joint: String,
        /// The next joint.
        next: String,
        /// Angle between the axes (radians).
        angle: f64,
    },
}

impl fmt::Display for DhWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DhWarning::NearlyParallel { joint, next, angle, d } => write!(
                f,
                "axes of '{joint}' and '{next}' are {:.3e}° from parallel: DH is ill-conditioned there \
                 (the common normal gives d = {d:.6} m and moves by about distance/angle for any change \
                 of the angle; prefer a parameterisation without this singularity for calibration)",
                angle.to_degrees()
            ),
            DhWarning::SnappedParallel { joint, next, angle } => write!(
                f,
                "axes of '{joint}' and '{next}' differ by {angle:.3e} rad and were treated as parallel \
                 (see the residual)"
            ),
        }
    }
}

/// Why a DH table could not be extracted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExtractError {
    /// A frame id outside the model.
    #[error("frame id {0} is not a frame of this model")]
    UnknownFrame(usize),
    /// The base is not on the path from the root to the tip.
    #[error("'{base}' is not an ancestor of '{tip}': DH needs the serial chain from the base down to the tip")]
    NotAncestor {
        /// Base frame name.
        base: String,
        /// Tip frame name.
        tip: String,
    },
    /// No moving joint between base and tip.
    #[error("there is no moving joint between '{base}' and '{tip}'")]
    EmptyChain {
        /// Base frame name.
        base: String,
        /// Tip frame name.
        tip: String,
    },
    /// A joint DH cannot describe.
    #[error(
        "joint '{joint}' is {kind}: DH rows describe only revolute, continuous and prismatic \
         joints{}",
        after.as_ref().map_or(String::new(), |a| format!(
            "; the chain after it has a table: start there, with --base {a} (base= in Python)"
        ))
    )]
    Unsupported {
        /// The joint.
        joint: String,
        /// Its type.
        kind: &'static str,
        /// The frame the joint moves (its child link), where a chain past
        /// it could begin.
        after: Option<String>,
    },
    /// A mimic joint on the chain.
    #[error("joint '{joint}' mimics '{master}': a DH row has its own variable, so a mimic joint has no DH row (make it independent, or cut the chain before it)")]
    Mimic {
        /// The mimic joint.
        joint: String,
        /// Its master.
        master: String,
    },
    /// Forward kinematics failed (cannot happen for a valid model).
    #[error(transparent)]
    Fk(#[from] FkError),
    /// The table could not be compiled.
    #[error(transparent)]
    Model(#[from] model::ModelError),
}

/// An extracted table and its self-check.
#[derive(Clone, Debug, PartialEq)]
pub struct DhExtraction {
    /// The table: FK equals the model's `base_from_tip`.
    pub table: DhTable,
    /// For each row, the index into the model's `q` of its variable.
    pub variables: Vec<usize>,
    /// Ill-conditioning and snapping notes.
    pub warnings: Vec<DhWarning>,
    /// Largest entry difference of FK (table vs model) over the samples.
    pub residual: f64,
    /// Number of configurations checked.
    pub samples: usize,
}

impl DhExtraction {
    /// The table's joint values for a model configuration.
    ///
    /// # Errors
    /// [`FkError::ConfigurationLength`] when `q` is too short for the
    /// model's variables this table reads.
    pub fn dh_configuration(&self, q: &[f64]) -> Result<Vec<f64>, FkError> {
        self.variables
            .iter()
            .map(|&i| {
                q.get(i).copied().ok_or(FkError::ConfigurationLength {
                    expected: self.variables.iter().max().map_or(0, |m| m + 1),
                    got: q.len(),
                })
            })
            .collect()
    }
}

/// The first frame joint `j` moves (its child link), by name.
fn moved_frame(model: &Model, j: JointId) -> Option<String> {
    model
        .frames()
        .iter()
        .find(|f| f.joint == j && f.kind == model::FrameKind::Link)
        .map(|f| f.name.clone())
}

/// A joint axis line: unit direction and a point.
#[derive(Clone, Copy, Debug)]
struct Line {
    z: Vec3,
    p: Vec3,
}

fn foot(line: &Line, x: Vec3) -> Vec3 {
    let t = math::dot(math::sub(x, line.p), line.z);
    math::add(line.p, math::scale(line.z, t))
}

/// `v` made orthogonal to the unit `z` and normalised, if it is not along `z`.
fn perp(v: Vec3, z: Vec3) -> Option<Vec3> {
    let w = math::sub(v, math::scale(z, math::dot(v, z)));
    let n = math::norm(w);
    (n > 1e-9).then(|| math::scale(w, 1.0 / n))
}

fn frame(origin: Vec3, z: Vec3, x: Vec3) -> Transform {
    let y = math::cross(z, x);
    Transform::new(
        Rotation([[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]),
        origin,
    )
}

/// The common normal between `a` and `b`: foot on `a`, foot on `b`, unit x
/// (from `a` to `b`), the angle between the axes, and whether it was snapped.
struct Normal {
    on_a: Vec3,
    on_b: Vec3,
    x: Vec3,
    angle: f64,
    parallel: bool,
}

fn common_normal(
    a: &Line,
    b: &mut Line,
    arrival: Vec3,
    prev_x: Vec3,
    o: &ExtractOptions,
) -> Normal {
    let c = math::cross(a.z, b.z);
    let s = math::norm(c);
    let angle = s.atan2(math::dot(a.z, b.z).abs());
    if angle < o.parallel_tolerance {
        // Parallel: snap b's direction, normal through the arrival point.
        let sign = if math::dot(a.z, b.z) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        b.z = math::scale(a.z, sign);
        let on_a = arrival;
        let on_b = foot(b, on_a);
        let x = match perp(math::sub(on_b, on_a), a.z) {
            Some(x) if math::norm(math::sub(on_b, on_a)) > o.coincident_tolerance => x,
            _ => perp(prev_x, a.z).unwrap_or_else(|| any_perp(a.z)),
        };
        return Normal {
            on_a,
            on_b: if math::norm(math::sub(on_b, on_a)) > o.coincident_tolerance {
                on_b
            } else {
                on_a
            },
            x,
            angle,
            parallel: true,
        };
    }
    // Closest points of the two lines.
    let w0 = math::sub(a.p, b.p);
    let bb = math::dot(a.z, b.z);
    let d = math::dot(a.z, w0);
    let e = math::dot(b.z, w0);
    // 1 − (za·zb)² computed as |za × zb|², which keeps its digits near parallel.
    let denom = s * s;
    let sa = (bb * e - d) / denom;
    let sb = (e - bb * d) / denom;
    let on_a = math::add(a.p, math::scale(a.z, sa));
    let on_b = math::add(b.p, math::scale(b.z, sb));
    let mut x = math::scale(c, 1.0 / s);
    if math::dot(x, math::sub(on_b, on_a)) < 0.0 {
        x = math::scale(x, -1.0);
    }
    Normal {
        on_a,
        on_b,
        x,
        angle,
        parallel: false,
    }
}

fn any_perp(z: Vec3) -> Vec3 {
    perp([1.0, 0.0, 0.0], z)
        .or_else(|| perp([0.0, 1.0, 0.0], z))
        .unwrap_or([0.0, 0.0, 1.0])
}

/// Reads a standard row `Rz(θ) Tz(d) Tx(a) Rx(α)` from a relative transform.
fn standard_row(t: &Transform) -> (f64, f64, f64, f64) {
    let r = &t.rotation.0;
    let theta = r[1][0].atan2(r[0][0]);
    let alpha = r[2][1].atan2(r[2][2]);
    let (s, c) = theta.sin_cos();
    let a = t.translation[0] * c + t.translation[1] * s;
    (theta, t.translation[2], a, alpha)
}

/// Reads a modified row `Rx(α) Tx(a) Rz(θ) Tz(d)`: returns (θ, d, a, α).
fn modified_row(t: &Transform) -> (f64, f64, f64, f64) {
    let r = &t.rotation.0;
    let alpha = (-r[1][2]).atan2(r[2][2]);
    let theta = (-r[0][1]).atan2(r[0][0]);
    let (sa, ca) = alpha.sin_cos();
    let d = -t.translation[1] * sa + t.translation[2] * ca;
    (theta, d, t.translation[0], alpha)
}

/// Extracts the DH table of the chain from `base` down to `tip`.
///
/// # Errors
/// [`ExtractError`] when `base` is not an ancestor of `tip`, when the chain
/// is empty or holds a joint other than revolute, continuous or prismatic,
/// or a mimic joint.
///
/// ```
/// use fkin::dh::Convention;
/// use fkin::dh_extract::{extract_dh, ExtractOptions};
/// let model = fkin::robots::by_name("ur5").unwrap();
/// let (base, tip) = (model.frame_id("link0").unwrap(), model.end_effector());
/// let x = extract_dh(&model, base, tip, Convention::Modified, &ExtractOptions::default()).unwrap();
/// assert_eq!(x.table.rows.len(), 6);
/// assert!(x.residual < 1e-9);
/// ```
pub fn extract_dh(
    model: &Model,
    base: FrameId,
    tip: FrameId,
    convention: Convention,
    options: &ExtractOptions,
) -> Result<DhExtraction, ExtractError> {
    let exact = extract_with(model, base, tip, convention, options)?;
    // A nearly parallel pair makes the exact table lose digits (d ≈
    // distance/angle); when that shows in the residual, try snapping those
    // pairs to parallel and keep whichever table reproduces the model better.
    let worst_angle = exact
        .warnings
        .iter()
        .filter_map(|w| match w {
            DhWarning::NearlyParallel { angle, .. } => Some(*angle),
            _ => None,
        })
        .fold(0.0, f64::max);
    if (exact.residual.is_nan() || exact.residual > 1e-9) && worst_angle > 0.0 {
        let snapped_options = ExtractOptions {
            parallel_tolerance: worst_angle * (1.0 + 1e-9),
            ..options.clone()
        };
        let snapped = extract_with(model, base, tip, convention, &snapped_options)?;
        if snapped.residual < exact.residual || exact.residual.is_nan() {
            return Ok(snapped);
        }
    }
    Ok(exact)
}

fn extract_with(
    model: &Model,
    base: FrameId,
    tip: FrameId,
    convention: Convention,
    options: &ExtractOptions,
) -> Result<DhExtraction, ExtractError> {
    let (chain, variables, kinds) = serial_chain(model, base, tip)?;
    let joints = model.joints();
    // Axes at the zero configuration, in base coordinates.
    let q0 = model.neutral();
    let mut data = Data::new(model);
    model::forward_kinematics_frames(model, &mut data, &q0)?;
    let world_from_base = data.world_from_frame()[base.0];
    let base_from_world = world_from_base.inverse();
    let base_from_tip = base_from_world * data.world_from_frame()[tip.0];
    let mut lines: Vec<Line> = Vec::with_capacity(chain.len());
    for &j in &chain {
        let Some((axis, point)) = model.joint_axis_in_world(&data, j) else {
            return Err(ExtractError::Unsupported {
                joint: joints[j.0].name.clone(),
                kind: joints[j.0].joint_type.urdf_name(),
                after: moved_frame(model, j),
            });
        };
        let scale = match joints[j.0].source {
            Source::Scalar { scale, .. } => scale.signum(),
            _ => 1.0,
        };
        let z = base_from_world.rotation.apply(math::scale(axis, scale));
        let z = math::normalize(z).unwrap_or([0.0, 0.0, 1.0]);
        lines.push(Line {
            z,
            p: base_from_world.transform_point(point),
        });
    }
    let n = lines.len();
    let names: Vec<String> = chain.iter().map(|j| joints[j.0].name.clone()).collect();

    // Frame {0}: on L1 at the foot of the base origin, x from the base's x.
    let o0 = foot(&lines[0], [0.0; 3]);
    let x0 = perp([1.0, 0.0, 0.0], lines[0].z)
        .or_else(|| perp([0.0, 1.0, 0.0], lines[0].z))
        .unwrap_or([1.0, 0.0, 0.0]);
    let mut warnings = Vec::new();
    let mut dh_frames = vec![frame(o0, lines[0].z, x0)];
    let mut arrival = o0;
    let mut prev_x = x0;
    for i in 0..n.saturating_sub(1) {
        let a = lines[i];
        let mut b = lines[i + 1];
        let mut nrm = common_normal(&a, &mut b, arrival, prev_x, options);
        // Of the two directions of x, keep the one nearer the previous x:
        // small θ offsets (a may then be negative, as in vendor tables).
        if math::dot(nrm.x, prev_x) < -1e-9 {
            nrm.x = math::scale(nrm.x, -1.0);
        }
        lines[i + 1] = b;
        if nrm.parallel && nrm.angle > QUIET_SNAP_ANGLE {
            warnings.push(DhWarning::SnappedParallel {
                joint: names[i].clone(),
                next: names[i + 1].clone(),
                angle: nrm.angle,
            });
        } else if !nrm.parallel && nrm.angle < options.warn_angle {
            warnings.push(DhWarning::NearlyParallel {
                joint: names[i].clone(),
                next: names[i + 1].clone(),
                angle: nrm.angle,
                // d of row i: from the arrival on L_i to the normal's foot.
                d: math::dot(math::sub(nrm.on_a, arrival), a.z),
            });
        }
        let f = match convention {
            // Frame i on L_{i+1}, z along it.
            Convention::Standard => frame(nrm.on_b, b.z, nrm.x),
            // Frame i on L_i, z along it.
            Convention::Modified => frame(nrm.on_a, a.z, nrm.x),
        };
        dh_frames.push(f);
        arrival = nrm.on_b;
        prev_x = nrm.x;
    }
    // Frame {n}: on L_n at the foot of the tip origin, x from the tip's x.
    let last = lines[n - 1];
    let on = foot(&last, base_from_tip.translation);
    let xn = perp(base_from_tip.rotation.columns()[0], last.z)
        .or_else(|| perp(base_from_tip.rotation.columns()[1], last.z))
        .or_else(|| perp(prev_x, last.z))
        .unwrap_or_else(|| any_perp(last.z));
    let fallback = frame(on, last.z, xn);
    // Standard DH leaves z_n free: when the tip itself is a valid frame {n}
    // (its x normal to L_n and meeting it), use it, so the tool is the identity.
    let tip_is_dh = convention == Convention::Standard && {
        let prev = dh_frames[n - 1];
        let rel = prev.inverse() * base_from_tip;
        let x = rel.rotation.columns()[0];
        let t = rel.translation;
        x[2].abs() < 1e-12 && (t[0] * x[1] - t[1] * x[0]).abs() < 1e-12
    };
    dh_frames.push(if tip_is_dh { base_from_tip } else { fallback });

    let mut rows = Vec::with_capacity(n);
    for i in 0..n {
        let rel = dh_frames[i].inverse() * dh_frames[i + 1];
        let (theta, d, a, alpha) = match convention {
            Convention::Standard => standard_row(&rel),
            Convention::Modified => modified_row(&rel),
        };
        let clean = |v: f64| if v.abs() < 1e-15 { 0.0 } else { v };
        let var = &model.variables()[variables[i]];
        let limits =
            (var.lower.is_finite() || var.upper.is_finite()).then_some((var.lower, var.upper));
        rows.push(DhRow {
            name: names[i].clone(),
            joint: kinds[i],
            a: clean(a),
            alpha: clean(alpha),
            d: clean(d),
            theta: clean(theta),
            limits,
        });
    }
    let mut table = DhTable::new(model.name(), convention, rows);
    table.base = dh_frames[0];
    let tool = dh_frames[n].inverse() * base_from_tip;
    table.tool = (!tool.is_identity()).then_some(tool);
    let mut out = DhExtraction {
        table,
        variables,
        warnings,
        residual: 0.0,
        samples: options.samples,
    };
    out.residual = check(model, base, tip, &out, options.samples, options.seed)?;
    Ok(out)
}

/// The moving joints from `base` down to `tip`, their `q` indices and DH
/// joint kinds, checking that DH can describe each.
///
/// # Errors
/// As [`extract_dh`].
#[allow(clippy::type_complexity)]
pub fn serial_chain(
    model: &Model,
    base: FrameId,
    tip: FrameId,
) -> Result<(Vec<JointId>, Vec<usize>, Vec<DhJoint>), ExtractError> {
    let frames = model.frames();
    let bf = frames
        .get(base.0)
        .ok_or(ExtractError::UnknownFrame(base.0))?;
    let tf = frames.get(tip.0).ok_or(ExtractError::UnknownFrame(tip.0))?;
    let support = model
        .support(tf.joint)
        .map_err(|_| ExtractError::UnknownFrame(tip.0))?;
    let start = if bf.joint == JointId(0) {
        0
    } else {
        match support.iter().position(|&j| j == bf.joint) {
            Some(i) => i + 1,
            None => {
                return Err(ExtractError::NotAncestor {
                    base: bf.name.clone(),
                    tip: tf.name.clone(),
                })
            }
        }
    };
    let chain: Vec<JointId> = support[start..].to_vec();
    if chain.is_empty() {
        return Err(ExtractError::EmptyChain {
            base: bf.name.clone(),
            tip: tf.name.clone(),
        });
    }
    let joints = model.joints();
    let mut variables = Vec::with_capacity(chain.len());
    let mut kinds = Vec::with_capacity(chain.len());
    // Where a table past an unsupported joint could start: only where a
    // moving joint follows it (after the last one, `--base` there names an
    // empty chain).
    let after = |k: usize, j: JointId| {
        chain[k + 1..]
            .iter()
            .any(|&n| !matches!(joints[n.0].joint_type, JointType::Fixed))
            .then(|| moved_frame(model, j))
            .flatten()
    };
    for (k, &j) in chain.iter().enumerate() {
        let joint = &joints[j.0];
        if let Some((m, _, _)) = joint.mimic {
            return Err(ExtractError::Mimic {
                joint: joint.name.clone(),
                master: joints[m.0].name.clone(),
            });
        }
        let kind = match joint.joint_type {
            JointType::Revolute { .. } | JointType::Continuous { .. } => DhJoint::Revolute,
            JointType::Prismatic { .. } => DhJoint::Prismatic,
            other => {
                return Err(ExtractError::Unsupported {
                    joint: joint.name.clone(),
                    kind: other.urdf_name(),
                    after: after(k, j),
                })
            }
        };
        let Source::Scalar { index, .. } = joint.source else {
            return Err(ExtractError::Unsupported {
                joint: joint.name.clone(),
                kind: joint.joint_type.urdf_name(),
                after: after(k, j),
            });
        };
        variables.push(index);
        kinds.push(kind);
    }

    Ok((chain, variables, kinds))
}

/// Largest entry difference between FK of the extracted table and the
/// model's `base_from_tip` over `samples` random configurations (and zero).
///
/// # Errors
/// [`FkError`] from the model's forward kinematics.
pub fn check(
    model: &Model,
    base: FrameId,
    tip: FrameId,
    x: &DhExtraction,
    samples: usize,
    seed: u64,
) -> Result<f64, FkError> {
    let mut data = Data::new(model);
    let mut worst: f64 = 0.0;
    let mut qs = crate::random::configurations(model, samples, seed);
    qs.push(model.neutral());
    for q in qs {
        model::forward_kinematics_frames(model, &mut data, &q)?;
        let want = data.frame(base)?.inverse() * *data.frame(tip)?;
        let fk = x.table.forward_kinematics(&x.dh_configuration(&q)?)?;
        let got = fk.last().copied().unwrap_or(Transform::IDENTITY);
        worst = worst.max(got.max_abs_diff(&want));
    }
    Ok(worst)
}
