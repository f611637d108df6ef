//! Jacobians of any frame or point of a tree, in an explicit reference frame,
//! with manipulability and condition number.
//!
//! # Layout
//!
//! A [`Jacobian`] is a 6 × `ncols` matrix stored **row-major** in a flat
//! buffer (`values[row · ncols + col]`), rows `[linear; angular]`:
//! rows 0–2 are the linear velocity `v` (m/s per unit of the variable),
//! rows 3–5 the angular velocity `ω` (rad/s). Modern Robotics writes
//! `[ω; v]`: swap the two row blocks ([`Jacobian::to_wv_rows`],
//! [`Jacobian::column_twist`] + [`Twist::to_wv`]).
//!
//! # Reference frames ([`Reference`])
//!
//! | fkin | twist of the frame | Pinocchio | Modern Robotics |
//! |---|---|---|---|
//! | [`Reference::Space`] | at the world origin, world axes | `WORLD` | space Jacobian `J_s` |
//! | [`Reference::Body`] | at the frame origin, frame axes | `LOCAL` | body Jacobian `J_b` |
//! | [`Reference::Aligned`] | at the frame origin, world axes | `LOCAL_WORLD_ALIGNED` | ("geometric Jacobian") |
//!
//! In the aligned frame the linear rows are the time derivative of the
//! frame's world position: `ṗ = J[0..3] · q̇`.
//!
//! # Columns ([`Columns`])
//!
//! - [`Columns::Configuration`]: one column per entry of `q`, in `q` order,
//!   the partial derivatives `∂/∂q_k` of the pose (the twist `T⁻¹·∂T/∂q_k`
//!   expressed as above). Mimic joints add `multiplier ×` their motion to
//!   their master's column; a joint whose axis was given as −X/−Y/−Z
//!   contributes with the sign of its value. A floating joint has 7 columns
//!   `x y z qx qy qz qw`: the derivatives with respect to the raw entries,
//!   including the normalisation of the quaternion (so `J · q̂` along the
//!   quaternion itself is zero). A planar joint `(x, y, θ)` has 3 columns,
//!   translations along the plane's fixed axes, then the rotation.
//! - [`Columns::Velocity`]: Pinocchio's velocity space (`nv` columns): every
//!   one-valued joint as above; a planar joint's columns are `vx, vy` along
//!   the *moving* frame's x and y and `ωz`; a floating joint has 6 columns,
//!   the body twist `(v, ω)` of the joint frame in its own axes. The map from
//!   such a velocity to `q̇` is [`configuration_rate`]:
//!   planar `(ẋ, ẏ) = R(θ)·(vx, vy)`, `θ̇ = ωz`; floating
//!   `ṫ = R(q̂)·v`, `q̇uat = ½ q̂ ⊗ (0, ω)` (times `|q|` for a raw quaternion).
//!   So `J_conf · configuration_rate(v) = J_vel · v`.
//!   Pinocchio's `computeFrameJacobian` columns are these velocity columns
//!   (map joints by name: Pinocchio orders them depth-first; its continuous
//!   joints take two `q` entries but one velocity, like fkin's one column).
//!
//! # Which function reads what
//!
//! [`frame_jacobian`] and [`point_jacobian`] read the joint poses of `data`
//! (filled by [`forward_kinematics`] or [`forward_kinematics_chain`]) and
//! check that they were filled for this very `q` and cover the frame
//! ([`JacobianError::StaleData`] otherwise); [`compute_frame_jacobian`] runs
//! [`forward_kinematics_chain`] over the frame's support first. None allocates.
//!
//! [`forward_kinematics`]: crate::forward_kinematics

use crate::math::{self, Rotation, Transform, Twist, Vec3};
use crate::model::{
    forward_kinematics_chain, Data, FkError, FrameId, Joint, JointId, Model, Motion,
    QuaternionOrder, Source, UnitScrew,
};

/// The frame a Jacobian's twists are expressed in (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reference {
    /// Twist at the world origin, world axes (Pinocchio `WORLD`, Modern Robotics `J_s`).
    Space,
    /// Twist at the frame origin, in the frame's axes (Pinocchio `LOCAL`, Modern Robotics `J_b`).
    Body,
    /// Twist at the frame origin, in world axes (Pinocchio `LOCAL_WORLD_ALIGNED`).
    Aligned,
}

impl Reference {
    /// `"space"`, `"body"` or `"aligned"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Reference::Space => "space",
            Reference::Body => "body",
            Reference::Aligned => "aligned",
        }
    }

    /// One line saying where the twist is taken and in which axes.
    pub fn describe(&self) -> &'static str {
        match self {
            Reference::Space => "space: twist at the world origin, world axes (Pinocchio WORLD)",
            Reference::Body => "body: twist at the frame origin, frame axes (Pinocchio LOCAL)",
            Reference::Aligned => {
                "aligned: twist at the frame origin, world axes (Pinocchio LOCAL_WORLD_ALIGNED)"
            }
        }
    }
}

/// What the Jacobian's columns are derivatives with respect to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Columns {
    /// One column per entry of `q` (`model.nq()` columns).
    Configuration,
    /// One column per velocity degree of freedom (Pinocchio's `nv`; see [`nv`]).
    Velocity,
}

/// Why a Jacobian could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum JacobianError {
    /// Forward kinematics failed (bad `q`, or `data` of another model).
    #[error(transparent)]
    Fk(#[from] FkError),
    /// `data` does not hold the joint poses of this `q` for this frame: run
    /// forward kinematics for the same `q` first (or use
    /// [`compute_frame_jacobian`], which does).
    #[error("the Data does not hold the poses of this configuration for frame {frame}: run forward kinematics with the same q first")]
    StaleData {
        /// The frame asked for.
        frame: usize,
    },
    /// A frame id that is not in the model.
    #[error("frame id {frame} is not a frame of this model ({count} frames)")]
    UnknownFrame {
        /// The id given.
        frame: usize,
        /// Number of frames in the model.
        count: usize,
    },
    /// The output buffer has the wrong size.
    #[error("the Jacobian buffer has {got} entries, expected 6 × {ncols} = {}", 6 * ncols)]
    BufferSize {
        /// Columns expected.
        ncols: usize,
        /// Entries in the buffer.
        got: usize,
    },
    /// The Jacobian, or a measure of it, is beyond what an `f64` holds at
    /// this configuration (a joint value or a length is far too large).
    #[error("the {what} at this configuration is not a finite number (it overflows f64){}; give joint values of a physical size (metres and radians)", culprit_text(.culprit))]
    NonFinite {
        /// What overflowed: `"Jacobian"` or `"manipulability of …"`.
        what: String,
        /// The largest joint value, when it is large enough to be the
        /// cause (name, value), or a quaternion-driven joint whose
        /// quaternion is nearly zero (joint name, norm below 1e-6: its
        /// columns scale as 1/norm); `None` when the lengths of the model are.
        culprit: Option<(String, f64)>,
    },
    /// The [`Jacobian`] was made for a different model.
    #[error("the Jacobian was created for a model with {jacobian_nq} joint variables, this one has {model_nq}")]
    ModelMismatch {
        /// `nq` the Jacobian was made for.
        jacobian_nq: usize,
        /// `nq` of the model given.
        model_nq: usize,
    },
}

/// The end of [`JacobianError::NonFinite`]'s message.
fn culprit_text(culprit: &Option<(String, f64)>) -> String {
    match culprit {
        Some((name, norm)) if norm.abs() < TINY_NORM => format!(
            ": joint '{name}' has a quaternion of norm {norm:e} where a unit one is expected, and \
             its columns scale as 1/norm"
        ),
        Some((name, value)) => format!(": joint '{name}' = {value:e} is too large"),
        None => ": the model's lengths are too large".to_string(),
    }
}

/// A joint value at least this large is named as the likely cause of an
/// overflow; when every value is smaller, the model's lengths are.
const LARGE_VALUE: f64 = 1e6;

/// A quaternion of smaller norm is named as the cause of an overflow.
const TINY_NORM: f64 = 1e-6;

impl JacobianError {
    /// Names the cause of a [`JacobianError::NonFinite`] that does not yet
    /// name one: the largest entry of `q` (when it is at least 10⁶), else
    /// the model's lengths. Other errors are returned as they are.
    pub fn at_configuration(self, model: &Model, q: &[f64]) -> Self {
        match self {
            JacobianError::NonFinite {
                what,
                culprit: None,
            } => JacobianError::NonFinite {
                what,
                culprit: largest_value(model, q),
            },
            other => other,
        }
    }
}

/// The entry of `q` of largest magnitude, by variable name, when it is at
/// least [`LARGE_VALUE`] (or not finite).
fn largest_value(model: &Model, q: &[f64]) -> Option<(String, f64)> {
    // A nearly zero quaternion first: normalised, it is a rotation like
    // any other, but the Jacobian's columns of its components grow as 1/norm.
    for j in model.joints() {
        if let (Some((at, order)), crate::model::Source::Block { start }) =
            (j.motion.quaternion(), j.source)
        {
            if q.len() >= start + at + 4 {
                // Scaled by its largest component: 1e-300 does not underflow.
                let norm = order.read(q, start + at).norm();
                if norm < TINY_NORM {
                    return Some((j.name.clone(), norm));
                }
            }
        }
    }
    let (k, v) = q
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    if v.abs() < LARGE_VALUE && v.is_finite() {
        return None;
    }
    let name = model
        .variables()
        .get(k)
        .map_or_else(|| format!("q[{k}]"), |var| var.name.clone());
    Some((name, v))
}

/// Number of velocity degrees of freedom: `nq` minus one per
/// quaternion-driven joint (floating, ball).
pub fn nv(model: &Model) -> usize {
    let quaternions = model
        .joints()
        .iter()
        .filter(|j| j.motion.quaternion().is_some())
        .count();
    model.nq() - quaternions
}

/// A 6 × n Jacobian, row-major, rows `[linear; angular]`, that knows its
/// reference frame and column space. Allocate once per model, refill per call.
///
/// ```
/// use fkin::jacobian::{compute_frame_jacobian, Jacobian, Reference};
/// let model = fkin::robots::by_name("panda").unwrap();
/// let mut data = fkin::Data::new(&model);
/// let mut jac = Jacobian::new(&model, Reference::Aligned);
/// let tip = model.end_effector();
/// compute_frame_jacobian(&model, &mut data, &[0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.7], tip, &mut jac).unwrap();
/// assert_eq!(jac.reference(), Reference::Aligned);
/// // ω of joint 1 is the world z axis.
/// assert!((jac.get(5, 0).unwrap() - 1.0).abs() < 1e-12);
/// assert!(jac.manipulability() > 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Jacobian {
    reference: Reference,
    columns: Columns,
    nq: usize,
    ncols: usize,
    values: Vec<f64>,
    // First column of each configuration entry (velocity space shifts after floating joints).
    column_of_q: Vec<usize>,
    // Per joint: its axis and a point on it in the joint frame, precomputed.
    axes: Vec<JointAxis>,
}

/// A one-valued joint's motion axis in its own frame (after `post`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct JointAxis {
    /// `None`: not one-valued (universe, planar, floating), computed on the fly.
    screw: Option<UnitScrew>,
    parent: usize,
    axis: Vec3,
    point: Vec3,
    col: usize,
    scale: f64,
}

impl JointAxis {
    const OTHER: JointAxis = JointAxis {
        screw: None,
        parent: 0,
        axis: [0.0; 3],
        point: [0.0; 3],
        col: 0,
        scale: 0.0,
    };

    fn of(joint: &Joint, column_of_q: &[usize]) -> JointAxis {
        let Source::Scalar { index, scale, .. } = joint.source else {
            return JointAxis::OTHER;
        };
        let Some(screw) = joint.motion.screw() else {
            return JointAxis::OTHER;
        };
        let (axis, point) = axis_in_joint_frame(joint, screw.axis);
        JointAxis {
            screw: Some(screw),
            parent: joint.parent.0,
            axis,
            point,
            col: column_of_q.get(index).copied().unwrap_or(index),
            scale,
        }
    }
}

/// The motion axis `local` and a point on it, in the joint frame (after post):
/// `post⁻¹ = (Rᵀ, −Rᵀ t)`.
fn axis_in_joint_frame(joint: &Joint, local: Vec3) -> (Vec3, Vec3) {
    let post = &joint.post;
    if post.translation == [0.0; 3] && post.rotation == Rotation::IDENTITY {
        (local, [0.0; 3])
    } else {
        (
            transpose_apply(&post.rotation, local),
            math::scale(transpose_apply(&post.rotation, post.translation), -1.0),
        )
    }
}

impl Jacobian {
    /// A zero Jacobian with one column per entry of `q`.
    pub fn new(model: &Model, reference: Reference) -> Self {
        Self::with_columns(model, reference, Columns::Configuration)
    }

    /// A zero Jacobian with the given column space.
    pub fn with_columns(model: &Model, reference: Reference, columns: Columns) -> Self {
        let nq = model.nq();
        let mut column_of_q: Vec<usize> = (0..nq).collect();
        let ncols = match columns {
            Columns::Configuration => nq,
            Columns::Velocity => {
                // Each quaternion (4 values) takes 3 columns.
                let mut shift = vec![0usize; nq + 1];
                for j in model.joints() {
                    if let (Some(_), Source::Block { start }) = (j.motion.quaternion(), j.source) {
                        for s in shift.iter_mut().skip(start + j.motion.nq()) {
                            *s += 1;
                        }
                    }
                }
                for (k, c) in column_of_q.iter_mut().enumerate() {
                    *c = k - shift[k];
                }
                nq - shift[nq]
            }
        };
        let axes = model
            .joints()
            .iter()
            .map(|j| JointAxis::of(j, &column_of_q))
            .collect();
        Jacobian {
            reference,
            columns,
            nq,
            ncols,
            values: vec![0.0; 6 * ncols],
            column_of_q,
            axes,
        }
    }

    /// The frame the columns are expressed in.
    pub fn reference(&self) -> Reference {
        self.reference
    }

    /// Changes the reference frame of later fills.
    pub fn set_reference(&mut self, reference: Reference) {
        self.reference = reference;
    }

    /// Configuration or velocity columns.
    pub fn columns(&self) -> Columns {
        self.columns
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// The entries, row-major 6 × [`Jacobian::ncols`], rows `[v; ω]`.
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }

    /// Entry at `row` (0–2 linear, 3–5 angular) and `col`.
    ///
    /// # Panics
    /// When `row ≥ 6` or `col ≥ ncols`.
    pub fn get(&self, row: usize, col: usize) -> Option<f64> {
        if row < 6 && col < self.ncols {
            self.values.get(row * self.ncols + col).copied()
        } else {
            None
        }
    }

    /// Column `col` as a twist (angular and linear parts by name).
    ///
    /// # Panics
    /// When `col ≥ ncols`.
    pub fn column_twist(&self, col: usize) -> Option<Twist> {
        if col >= self.ncols {
            return None;
        }
        let g = |r: usize| self.values[r * self.ncols + col];
        Some(Twist::new([g(3), g(4), g(5)], [g(0), g(1), g(2)]))
    }

    /// The rows as nested arrays `[v; ω]` (allocates).
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        self.values
            .chunks(self.ncols.max(1))
            .map(|r| r.to_vec())
            .collect()
    }

    /// The rows in Modern Robotics' `[ω; v]` order (allocates).
    pub fn to_wv_rows(&self) -> Vec<Vec<f64>> {
        let mut rows = self.to_rows();
        rows.rotate_left(3);
        rows
    }

    /// Singular values of the Jacobian (or of its linear or angular rows),
    /// largest first: `min(rows, ncols)` of them.
    pub fn singular_values(&self, part: Part) -> Vec<f64> {
        let (vals, n) = singular_values(&self.values, self.ncols, part);
        vals[..n].to_vec()
    }

    /// Yoshikawa's manipulability `√det(J·Jᵀ)` of all six rows; for fewer
    /// than six columns, the product of the singular values `√det(Jᵀ·J)`.
    /// Mixes metres and radians: see [`Jacobian::manipulability_of`].
    pub fn manipulability(&self) -> f64 {
        self.manipulability_of(Part::All)
    }

    /// Manipulability of the chosen rows (product of their singular values):
    /// ∞ when that product overflows `f64` (see
    /// [`Jacobian::try_manipulability_of`], which says so instead).
    pub fn manipulability_of(&self, part: Part) -> f64 {
        let (vals, n) = singular_values(&self.values, self.ncols, part);
        if n == 0 {
            return 0.0;
        }
        vals[..n].iter().product()
    }

    /// As [`Jacobian::manipulability_of`], but a product of singular values
    /// beyond `f64` is an error.
    ///
    /// # Errors
    /// [`JacobianError::NonFinite`] (naming no joint:
    /// [`JacobianError::at_configuration`] adds it) when the manipulability
    /// is not finite.
    pub fn try_manipulability_of(&self, part: Part) -> Result<f64, JacobianError> {
        let value = self.manipulability_of(part);
        if value.is_finite() {
            Ok(value)
        } else {
            Err(JacobianError::NonFinite {
                what: format!("manipulability of {}", part.describe()),
                culprit: None,
            })
        }
    }

    /// The 2-norm condition number `σ_max / σ_min` of all six rows (∞ at a
    /// singularity).
    pub fn condition_number(&self) -> f64 {
        self.condition_number_of(Part::All)
    }

    /// Condition number of the chosen rows.
    pub fn condition_number_of(&self, part: Part) -> f64 {
        let (vals, n) = singular_values(&self.values, self.ncols, part);
        if n == 0 {
            return f64::INFINITY;
        }
        let (hi, lo) = (vals[0], vals[n - 1]);
        if lo <= hi * 1e-15 {
            f64::INFINITY
        } else {
            hi / lo
        }
    }
}

/// Which rows a manipulability or condition number is taken over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Part {
    /// All six rows (mixes metres and radians).
    All,
    /// Rows 0–2, the linear velocity.
    Linear,
    /// Rows 3–5, the angular velocity.
    Angular,
}

impl Part {
    /// `"all six rows"`, `"the translation rows"` or `"the rotation rows"`.
    pub fn describe(&self) -> &'static str {
        match self {
            Part::All => "all six rows",
            Part::Linear => "the translation rows",
            Part::Angular => "the rotation rows",
        }
    }
}

/// Fills `jac` with the Jacobian of `frame`, reading `data.world_from_joint`
/// as filled by [`forward_kinematics`](crate::forward_kinematics) for this `q`.
///
/// # Errors
/// [`JacobianError`] when the frame, `q`, `data` or `jac` do not belong to `model`.
pub fn frame_jacobian(
    model: &Model,
    data: &Data,
    q: &[f64],
    frame: FrameId,
    jac: &mut Jacobian,
) -> Result<(), JacobianError> {
    point_jacobian(model, data, q, frame, [0.0; 3], jac)
}

/// The frame `frame` of `model`, or [`JacobianError::UnknownFrame`].
fn frame_of(model: &Model, frame: FrameId) -> Result<&crate::model::Frame, JacobianError> {
    model
        .frames()
        .get(frame.0)
        .ok_or(JacobianError::UnknownFrame {
            frame: frame.0,
            count: model.frames().len(),
        })
}

/// Fills `jac` with the Jacobian of the point `point` (coordinates in
/// `frame`) rigidly attached to `frame`, with the frame's axes; `Body` and
/// `Aligned` twists are taken at that point.
///
/// # Errors
/// As [`frame_jacobian`].
pub fn point_jacobian(
    model: &Model,
    data: &Data,
    q: &[f64],
    frame: FrameId,
    point: Vec3,
    jac: &mut Jacobian,
) -> Result<(), JacobianError> {
    if jac.nq != model.nq() {
        return Err(JacobianError::ModelMismatch {
            jacobian_nq: jac.nq,
            model_nq: model.nq(),
        });
    }
    let f = frame_of(model, frame)?;
    let world_from_joint = current_pose(model, data, q, frame, f.joint)?;
    let target = target_frame(world_from_joint, &f.placement, point, jac.reference);
    let jac_nq = jac.nq;
    let Jacobian {
        reference,
        columns,
        ncols,
        values,
        column_of_q,
        axes,
        ..
    } = jac;
    if axes.len() != model.joints().len() {
        return Err(JacobianError::ModelMismatch {
            jacobian_nq: jac_nq,
            model_nq: model.nq(),
        });
    }
    fill(
        model,
        data,
        q,
        f.joint,
        &target,
        *reference,
        *columns,
        &column_of_q[..],
        axes,
        values,
        *ncols,
    )
}

/// Runs [`forward_kinematics_chain`] for `q` (the frame's ancestors only),
/// then [`frame_jacobian`]: Pinocchio's
/// `computeFrameJacobian`. Allocates nothing.
///
/// # Errors
/// As [`forward_kinematics`](crate::forward_kinematics) and [`frame_jacobian`].
pub fn compute_frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    jac: &mut Jacobian,
) -> Result<(), JacobianError> {
    // Only the frame's support moves it: skip the other branches of a tree.
    let joint = frame_of(model, frame)?.joint;
    forward_kinematics_chain(model, data, q, joint)?;
    frame_jacobian(model, data, q, frame, jac)
}

/// The Jacobian of `frame` in configuration columns into a caller's flat
/// buffer (row-major 6 × `model.nq()`, rows `[v; ω]`), for callers that keep
/// their own matrices. Reads `data.world_from_joint` for this `q`.
///
/// # Errors
/// [`JacobianError::BufferSize`] when `out.len() != 6 · nq`, else as [`frame_jacobian`].
pub fn frame_jacobian_into(
    model: &Model,
    data: &Data,
    q: &[f64],
    frame: FrameId,
    reference: Reference,
    out: &mut [f64],
) -> Result<(), JacobianError> {
    let nq = model.nq();
    if out.len() != 6 * nq {
        return Err(JacobianError::BufferSize {
            ncols: nq,
            got: out.len(),
        });
    }
    let f = frame_of(model, frame)?;
    let world_from_joint = current_pose(model, data, q, frame, f.joint)?;
    let target = target_frame(world_from_joint, &f.placement, [0.0; 3], reference);
    fill(
        model,
        data,
        q,
        f.joint,
        &target,
        reference,
        Columns::Configuration,
        Identity,
        &[],
        out,
        nq,
    )
}

/// The pose of `joint` in `data`, once `data` is known to hold the poses
/// of `q` over `joint`'s support: the precondition of every Jacobian.
fn current_pose<'d>(
    model: &Model,
    data: &'d Data,
    q: &[f64],
    frame: FrameId,
    joint: JointId,
) -> Result<&'d Transform, JacobianError> {
    if data.world_from_joint().len() != model.joints().len() {
        return Err(FkError::DataMismatch.into());
    }
    if q.len() != model.nq() {
        return Err(FkError::ConfigurationLength {
            expected: model.nq(),
            got: q.len(),
        }
        .into());
    }
    if !data.is_current_for(model, q, joint) {
        return Err(JacobianError::StaleData { frame: frame.0 });
    }
    Ok(data.joint(joint)?)
}

/// The target's world origin, and its world rotation where the reference
/// needs it (body twists); space and aligned twists only need the origin.
#[inline(always)]
fn target_frame(
    world_from_joint: &Transform,
    joint_from_frame: &Transform,
    point: Vec3,
    reference: Reference,
) -> Transform {
    let origin = world_from_joint.transform_point(joint_from_frame.transform_point(point));
    let rotation = if reference == Reference::Body {
        world_from_joint.rotation * joint_from_frame.rotation
    } else {
        Rotation::IDENTITY
    };
    Transform::new(rotation, origin)
}

/// Maps a configuration index to its first column.
trait ColumnMap {
    fn col(&self, q_index: usize) -> usize;
}
struct Identity;
impl ColumnMap for Identity {
    #[inline(always)]
    fn col(&self, q_index: usize) -> usize {
        q_index
    }
}
impl ColumnMap for &[usize] {
    #[inline(always)]
    fn col(&self, q_index: usize) -> usize {
        self[q_index]
    }
}

/// Writes twists (given at the target origin `o`, world axes) into columns,
/// converted to the requested reference.
struct Writer<'a, const REF: u8> {
    out: &'a mut [f64],
    ncols: usize,
    target: &'a Transform,
}

impl<const REF: u8> Writer<'_, REF> {
    /// Adds the twist `(v at target origin, ω)`, world axes, to column `c`.
    #[inline(always)]
    fn add(&mut self, c: usize, v: Vec3, w: Vec3) {
        let (v, w) = match REF {
            ALIGNED => (v, w),
            SPACE => (math::add(v, math::cross(self.target.translation, w)), w),
            _ => (
                transpose_apply(&self.target.rotation, v),
                transpose_apply(&self.target.rotation, w),
            ),
        };
        let n = self.ncols;
        let o = &mut self.out[c..];
        o[0] += v[0];
        if o.len() <= 5 * n {
            return;
        }
        o[n] += v[1];
        o[2 * n] += v[2];
        o[3 * n] += w[0];
        o[4 * n] += w[1];
        o[5 * n] += w[2];
    }

    /// A rotation about axis `a` (scaled by `s`) through `p`.
    #[inline(always)]
    fn rotation(&mut self, c: usize, a: Vec3, p: Vec3, s: f64) {
        let w = math::scale(a, s);
        let v = math::cross(w, math::sub(self.target.translation, p));
        self.add(c, v, w);
    }

    /// A translation along `a` at rate `s`.
    #[inline(always)]
    fn translation(&mut self, c: usize, a: Vec3, s: f64) {
        self.add(c, math::scale(a, s), [0.0; 3]);
    }
}

#[inline(always)]
fn transpose_apply(r: &Rotation, v: Vec3) -> Vec3 {
    let m = &r.0;
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// The frame in which the joint's motion acts, after the motion:
/// `world_from_joint · post⁻¹`.
#[inline(always)]
fn motion_frame(joint: &Joint, world: &Transform) -> Transform {
    if joint.post.translation == [0.0; 3] && joint.post.rotation == Rotation::IDENTITY {
        *world
    } else {
        world * &joint.post.inverse()
    }
}

#[allow(clippy::too_many_arguments)]
fn fill(
    model: &Model,
    data: &Data,
    q: &[f64],
    start: JointId,
    target: &Transform,
    reference: Reference,
    columns: Columns,
    map: impl ColumnMap,
    axes: &[JointAxis],
    out: &mut [f64],
    ncols: usize,
) -> Result<(), JacobianError> {
    if columns == Columns::Configuration && q.len() != model.nq() {
        return Err(FkError::ConfigurationLength {
            expected: model.nq(),
            got: q.len(),
        }
        .into());
    }
    out.fill(0.0);
    // One copy of the loop per reference, so the conversion is not a branch per column.
    let filled = match reference {
        Reference::Space => fill_with::<SPACE>(
            model, data, q, start, target, columns, map, axes, out, ncols,
        ),
        Reference::Body => fill_with::<BODY>(
            model, data, q, start, target, columns, map, axes, out, ncols,
        ),
        Reference::Aligned => fill_with::<ALIGNED>(
            model, data, q, start, target, columns, map, axes, out, ncols,
        ),
    };
    filled?;
    // Poses that passed the overflow check keep their products finite, but
    // a scale factor may still push a column beyond f64.
    if out.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(JacobianError::NonFinite {
            what: "Jacobian".to_string(),
            culprit: largest_value(model, q),
        })
    }
}

const SPACE: u8 = 0;
const BODY: u8 = 1;
const ALIGNED: u8 = 2;

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn fill_with<const REF: u8>(
    model: &Model,
    data: &Data,
    q: &[f64],
    start: JointId,
    target: &Transform,
    columns: Columns,
    map: impl ColumnMap,
    axes: &[JointAxis],
    out: &mut [f64],
    ncols: usize,
) -> Result<(), JacobianError> {
    let mut w = Writer::<REF> { out, ncols, target };
    let joints = model.joints();
    let mut cur = start.0;
    while cur != 0 {
        let world = &data.world_from_joint()[cur];
        if let Some(ax) = axes.get(cur) {
            if let Some(screw) = ax.screw {
                // The common case reads only the precomputed table.
                cur = ax.parent;
                let axis = world.rotation.apply(ax.axis);
                if screw.angular != 0.0 {
                    // Without a post transform the joint origin lies on the axis.
                    let point = if ax.point == [0.0; 3] {
                        world.translation
                    } else {
                        world.transform_point(ax.point)
                    };
                    w.rotation(ax.col, axis, point, ax.scale * screw.angular);
                }
                if screw.linear != 0.0 {
                    w.translation(ax.col, axis, ax.scale * screw.linear);
                }
                continue;
            }
        }
        let joint = &joints[cur];
        cur = joint.parent.0;
        match (joint.motion, joint.source) {
            (Motion::Universe, _) => {}
            (Motion::Planar, Source::Block { start }) => {
                let m = motion_frame(joint, world);
                let (x, y, z) = (
                    m.rotation.columns()[0],
                    m.rotation.columns()[1],
                    m.rotation.columns()[2],
                );
                let c = map.col(start);
                match columns {
                    Columns::Configuration => {
                        // The plane's fixed axes: the moving axes turned back by θ.
                        let (s, co) = math::sin_cos(q[start + 2]);
                        let ax = math::sub(math::scale(x, co), math::scale(y, s));
                        let ay = math::add(math::scale(x, s), math::scale(y, co));
                        w.translation(c, ax, 1.0);
                        w.translation(c + 1, ay, 1.0);
                    }
                    Columns::Velocity => {
                        w.translation(c, x, 1.0);
                        w.translation(c + 1, y, 1.0);
                    }
                }
                w.rotation(c + 2, z, m.translation, 1.0);
            }
            (Motion::Floating(order), Source::Block { start }) => {
                quaternion_columns(&mut w, joint, world, q, start, 3, order, columns, &map)?;
            }
            (Motion::Ball(order), Source::Block { start }) => {
                quaternion_columns(&mut w, joint, world, q, start, 0, order, columns, &map)?;
            }
            (motion, Source::Scalar { index, scale, .. }) => {
                let Some(screw) = motion.screw() else {
                    continue;
                };
                let (axis_j, point_j) = axis_in_joint_frame(joint, screw.axis);
                let axis = world.rotation.apply(axis_j);
                let c = map.col(index);
                if screw.angular != 0.0 {
                    let p = world.transform_point(point_j);
                    w.rotation(c, axis, p, scale * screw.angular);
                }
                if screw.linear != 0.0 {
                    w.translation(c, axis, scale * screw.linear);
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// The columns of a quaternion-driven joint (floating: `offset` 3, the
/// translation first; ball: `offset` 0) whose values start at `q[start]`.
#[allow(clippy::too_many_arguments)]
fn quaternion_columns<const REF: u8>(
    w: &mut Writer<'_, REF>,
    joint: &Joint,
    world: &Transform,
    q: &[f64],
    start: usize,
    offset: usize,
    order: QuaternionOrder,
    columns: Columns,
    map: &impl ColumnMap,
) -> Result<(), JacobianError> {
    let m = motion_frame(joint, world);
    let c = map.col(start);
    let translated = offset == 3;
    let axes = m.rotation.columns();
    match columns {
        Columns::Velocity => {
            for (k, a) in axes.iter().enumerate() {
                if translated {
                    w.translation(c + k, *a, 1.0);
                }
                w.rotation(c + offset + k, *a, m.translation, 1.0);
            }
        }
        Columns::Configuration => {
            let raw = order.read(q, start + offset);
            let (Some(u), n) = (raw.normalized(), raw.norm()) else {
                return Err(FkError::ZeroQuaternion(joint.name.clone()).into());
            };
            let (qw, qv) = (u.w, [u.x, u.y, u.z]);
            if translated {
                // d t: along the parent-side axes A = M · R(q̂)ᵀ.
                let a_rot = m.rotation * u.to_rotation().transpose();
                for k in 0..3 {
                    w.translation(c + k, a_rot.columns()[k], 1.0);
                }
            }
            // d quaternion: body angular velocity 2·vec(q̂* ⊗ e_k)/|q|.
            let to_world = |b: Vec3| m.rotation.apply(b);
            let [ow, ox, oy, oz] = order.offsets();
            let base = c + offset;
            for (k, o) in [ox, oy, oz].into_iter().enumerate() {
                let mut e = [0.0; 3];
                e[k] = 1.0;
                let b = math::sub(math::scale(e, qw), math::cross(qv, e));
                w.rotation(base + o, to_world(b), m.translation, 2.0 / n);
            }
            w.rotation(base + ow, to_world(qv), m.translation, -2.0 / n);
        }
    }
    Ok(())
}

/// Converts a velocity-space vector `v` (length [`nv`]) at configuration
/// `q` into the configuration rate `q̇` (length `nq`), so that
/// `J_configuration · q̇ = J_velocity · v`. One-valued joints copy; planar:
/// `(ẋ, ẏ) = R(θ)·(vx, vy)`, `θ̇ = ωz`; floating: `ṫ = R(q̂)·v_lin`,
/// `q̇uat = ½ |q| · q̂ ⊗ (0, ω)` (ω in the joint's own axes); ball: the
/// quaternion part alone. Quaternion components go where the joint's
/// [`QuaternionOrder`] puts them.
///
/// # Errors
/// [`FkError::ConfigurationLength`] when `q`, `v` or `qdot` have the wrong length.
pub fn configuration_rate(
    model: &Model,
    q: &[f64],
    v: &[f64],
    qdot: &mut [f64],
) -> Result<(), FkError> {
    let nq = model.nq();
    let nv = nv(model);
    for (len, expected) in [(q.len(), nq), (v.len(), nv), (qdot.len(), nq)] {
        if len != expected {
            return Err(FkError::ConfigurationLength { expected, got: len });
        }
    }
    // Column index (velocity) of each q index, as in Jacobian::with_columns.
    let jac = Jacobian::with_columns(model, Reference::Space, Columns::Velocity);
    let col = |k: usize| jac.column_of_q[k];
    let mut handled = vec![false; nq];
    for j in model.joints() {
        match (j.motion, j.source) {
            (Motion::Planar, Source::Block { start }) => {
                let c = col(start);
                let (s, co) = q[start + 2].sin_cos();
                qdot[start] = co * v[c] - s * v[c + 1];
                qdot[start + 1] = s * v[c] + co * v[c + 1];
                qdot[start + 2] = v[c + 2];
                handled[start..start + 3].fill(true);
            }
            (motion, Source::Block { start }) => {
                let Some((offset, order)) = motion.quaternion() else {
                    continue;
                };
                let c = col(start);
                let raw = order.read(q, start + offset);
                let n = raw.norm();
                let Some(u) = raw.normalized() else {
                    return Err(FkError::ZeroQuaternion(j.name.clone()));
                };
                if offset == 3 {
                    let lin = u.to_rotation().apply([v[c], v[c + 1], v[c + 2]]);
                    qdot[start..start + 3].copy_from_slice(&lin);
                }
                let om = crate::math::Quaternion {
                    w: 0.0,
                    x: v[c + offset],
                    y: v[c + offset + 1],
                    z: v[c + offset + 2],
                };
                let d = u * om;
                let half = crate::math::Quaternion {
                    w: 0.5 * n * d.w,
                    x: 0.5 * n * d.x,
                    y: 0.5 * n * d.y,
                    z: 0.5 * n * d.z,
                };
                order.write(half, qdot, start + offset);
                handled[start..start + motion.nq()].fill(true);
            }
            _ => {}
        }
    }
    for k in 0..nq {
        if !handled[k] {
            qdot[k] = v[col(k)];
        }
    }
    Ok(())
}

/// The space Jacobian of a product-of-exponentials chain (Modern Robotics'
/// `JacobianSpace`): column i is `Ad(e^[S1]q1 ⋯ e^[S(i−1)]q(i−1)) · S_i`,
/// the twist at the base origin in base axes. Columns are [`Twist`]s, so
/// `[ω; v]` is [`Twist::to_wv`] and fkin's `[v; ω]` rows [`Twist::to_vw`].
/// Independent of [`Model`]; it cross-checks [`Reference::Space`].
///
/// # Errors
/// [`FkError::ConfigurationLength`] unless `q` and `out` have one entry per screw.
pub fn poe_space(space: &[Twist], q: &[f64], out: &mut [Twist]) -> Result<(), FkError> {
    check_poe_lengths(space.len(), q, out)?;
    let mut t = Transform::IDENTITY;
    for ((s, &qi), o) in space.iter().zip(q).zip(out.iter_mut()) {
        *o = t.act_twist(s);
        t = t * math::exp_se3(&s.scaled(qi));
    }
    Ok(())
}

/// One value and one output column per screw.
fn check_poe_lengths(n: usize, q: &[f64], out: &[Twist]) -> Result<(), FkError> {
    for got in [q.len(), out.len()] {
        if got != n {
            return Err(FkError::ConfigurationLength { expected: n, got });
        }
    }
    Ok(())
}

/// The body Jacobian of a product-of-exponentials chain (Modern Robotics'
/// `JacobianBody`): column i is `Ad(e^−[Bn]qn ⋯ e^−[B(i+1)]q(i+1)) · B_i`,
/// the twist at the end frame's origin in its axes (cross-checks
/// [`Reference::Body`]).
///
/// # Errors
/// As [`poe_space`].
pub fn poe_body(body: &[Twist], q: &[f64], out: &mut [Twist]) -> Result<(), FkError> {
    check_poe_lengths(body.len(), q, out)?;
    let mut t = Transform::IDENTITY;
    for i in (0..body.len()).rev() {
        out[i] = t.act_twist(&body[i]);
        t = t * math::exp_se3(&body[i].scaled(-q[i]));
    }
    Ok(())
}

/// Yoshikawa's manipulability of `frame` at `q` over the task rows `part`,
/// as Robotics Toolbox's `robot.manipulability(q, axes=...)` computes it:
/// `√det(J·Jᵀ)` of the chosen rows of the Jacobian in world axes at the
/// frame's origin ([`Reference::Aligned`], the toolbox's `jacob0`), zero at
/// a singular pose. With fewer joints than chosen rows `√det(J·Jᵀ)` is zero
/// at every pose, so this returns the product of the singular values of the
/// chosen rows, `√det(Jᵀ·J)`: for a planar 2R arm's translation rows,
/// `l1·l2·|sin q2|`. [`Part::All`] mixes metres and radians; the
/// translation rows ([`Part::Linear`]) are the measure in metres.
///
/// # Errors
/// As [`compute_frame_jacobian`], and [`JacobianError::NonFinite`] when the
/// manipulability overflows `f64` (a joint value or a length far too large).
pub fn manipulability(
    model: &Model,
    q: &[f64],
    frame: FrameId,
    part: Part,
) -> Result<f64, JacobianError> {
    let mut data = Data::new(model);
    let mut jac = Jacobian::new(model, Reference::Aligned);
    compute_frame_jacobian(model, &mut data, q, frame, &mut jac)?;
    jac.try_manipulability_of(part)
        .map_err(|e| e.at_configuration(model, q))
}

/// Singular values (largest first) of the chosen rows of a row-major 6 × n
/// matrix, and how many there are (`min(rows, n)`), by one-sided Jacobi
/// (Hestenes) rotations on the matrix itself, which keeps small singular
/// values accurate (forming `J·Jᵀ` would square the condition number).
fn singular_values(values: &[f64], n: usize, part: Part) -> ([f64; 6], usize) {
    let rows: &[usize] = match part {
        Part::All => &[0, 1, 2, 3, 4, 5],
        Part::Linear => &[0, 1, 2],
        Part::Angular => &[3, 4, 5],
    };
    let m = rows.len();
    // Scaled by the power of two nearest the largest entry (exact both
    // ways), so that squares of entries beyond 1e154 do not overflow; the
    // singular values scale back linearly.
    let largest = rows
        .iter()
        .flat_map(|&r| &values[r * n..(r + 1) * n])
        .fold(0.0f64, |acc, v| acc.max(v.abs()));
    let scale = if largest > 0.0 && largest.is_finite() {
        2f64.powi((largest.log2().round() as i32).clamp(-1000, 1000))
    } else {
        1.0
    };
    // Orthogonalise the k = min(m, n) vectors: the columns when n ≤ m, else the rows.
    let (k, len) = if n <= m { (n, m) } else { (m, n) };
    let mut vecs: Vec<Vec<f64>> = (0..k)
        .map(|a| {
            (0..len)
                .map(|b| {
                    if n <= m {
                        values[rows[b] * n + a] / scale
                    } else {
                        values[rows[a] * n + b] / scale
                    }
                })
                .collect()
        })
        .collect();
    for _sweep in 0..60 {
        let mut rotated = false;
        for p in 0..k {
            for r in (p + 1)..k {
                let (alpha, beta, gamma) = vecs[p]
                    .iter()
                    .zip(&vecs[r])
                    .fold((0.0, 0.0, 0.0), |(a, b, g), (x, y)| {
                        (a + x * x, b + y * y, g + x * y)
                    });
                if gamma == 0.0 || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let t = if zeta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                let (head, tail) = vecs.split_at_mut(r);
                for (x, y) in head[p].iter_mut().zip(tail[0].iter_mut()) {
                    let (a, b) = (*x, *y);
                    *x = c * a - s * b;
                    *y = s * a + c * b;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    // Each norm scaled by its own largest entry: a vector far smaller than
    // the largest (a singular value 1e-160 of the largest) has squares
    // below the smallest f64, which summed plainly gave a singular value 0
    // (and a manipulability 0 for a Jacobian of full rank).
    let mut out = [0.0; 6];
    for (o, v) in out.iter_mut().zip(&vecs) {
        let big = v.iter().fold(0.0f64, |acc, x| acc.max(x.abs()));
        *o = if big > 0.0 && big.is_finite() {
            big * v.iter().map(|x| (x / big).powi(2)).sum::<f64>().sqrt() * scale
        } else {
            big * scale
        };
    }
    out[..k].sort_by(|a, b| b.total_cmp(a));
    (out, k)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn manipulability_is_the_product_of_singular_values() {
        // J = diag-ish 6×6 with known singular values 1..6 (a permutation of scaled rows).
        let model = crate::robots::by_name("puma560").unwrap();
        let mut jac = Jacobian::new(&model, Reference::Space);
        for (i, v) in jac.values.iter_mut().enumerate() {
            let (r, c) = (i / 6, i % 6);
            *v = if c == (r + 1) % 6 {
                (r + 1) as f64
            } else {
                0.0
            };
        }
        assert!((jac.manipulability() - 720.0).abs() < 1e-9);
        assert!((jac.condition_number() - 6.0).abs() < 1e-12);
        assert_eq!(jac.singular_values(Part::Linear), vec![3.0, 2.0, 1.0]);
    }

    #[test]
    fn singular_values_far_apart_are_both_found() {
        // Orthogonal rows of norms 1e200, 1 and 2 (a prismatic joint at
        // 1e200 beside revolute ones): full rank. Scaled by the largest,
        // the small rows' squares are below the smallest f64; summed
        // plainly, they gave singular values 0 and a manipulability 0.
        let model = crate::robots::by_name("puma560").unwrap();
        let mut jac = Jacobian::new(&model, Reference::Space);
        jac.values.fill(0.0);
        let n = jac.ncols;
        jac.values[0] = 1e200;
        jac.values[n + 1] = 1.0;
        jac.values[2 * n + 2] = -2.0;
        assert_eq!(jac.singular_values(Part::Linear), vec![1e200, 2.0, 1.0]);
        assert_eq!(jac.manipulability_of(Part::Linear), 2e200);
        // σmin ≤ 1e-15·σmax: singular to f64 precision, no condition number.
        assert_eq!(jac.condition_number_of(Part::Linear), f64::INFINITY);
        jac.values[0] = 1e10;
        assert_eq!(jac.condition_number_of(Part::Linear), 1e10);
        assert_eq!(jac.manipulability_of(Part::Linear), 2e10);
    }
}
