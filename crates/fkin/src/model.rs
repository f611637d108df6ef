//! The kinematic model: an editable [`ModelBuilder`] compiled into a frozen,
//! flat [`Model`], and the per-thread [`Data`] that forward kinematics fills.
//!
//! Joints are stored topologically (`parent(i) < i`); joint 0 is the fixed
//! "universe". Each moving joint maps its parent's frame to its own as
//! `parent_from_joint(q) = placement · motion(q) · post`, where `motion` is a
//! rotation or translation about a local axis. URDF joints have
//! `post = identity`; standard-DH rows put their fixed part in `post` so that
//! the joint frame is exactly the DH link frame.
//!
//! Fixed joints are folded away at compile time: the links they carry become
//! [`Frame`]s on the nearest moving ancestor, so forward kinematics visits
//! moving joints only.
//!
//! Which function fills which field of [`Data`]:
//! - [`forward_kinematics`] fills `world_from_joint` (one per joint, index 0 the universe);
//! - [`update_frames`] fills `world_from_frame` from `world_from_joint`;
//! - [`forward_kinematics_frames`] does both.

mod compile;
#[cfg(feature = "mjcf")]
pub(crate) use compile::check_size;
pub(crate) use compile::needs_overflow_check;

use crate::kernel;
use crate::math::{self, Quaternion, Rotation, Transform, Vec3};

/// The largest translation (metres, per coordinate) a constant transform
/// may have, alone or composed with the fixed joints above it. Far beyond
/// any robot, it keeps every product of a constant with a pose that passed
/// forward kinematics' overflow check finite.
pub const MAX_CONSTANT: f64 = 1e150;

/// Index of a joint in a [`Model`] (0 is the universe).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JointId(pub usize);

/// Index of a frame in a [`Model`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub usize);

/// Index of a body (link) in a [`ModelBuilder`]; 0 is the root.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BodyId(pub usize);

/// What kind of joint connects a body to its parent, as described by the user.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum JointType {
    /// No motion: folded into frames at compile time.
    Fixed,
    /// Rotation about a unit `axis`, bounded by limits.
    Revolute {
        /// Rotation axis in the joint frame (normalised at compile time).
        axis: Vec3,
    },
    /// Rotation about `axis` without limits; one variable, like revolute.
    Continuous {
        /// Rotation axis in the joint frame.
        axis: Vec3,
    },
    /// Translation along a unit `axis`.
    Prismatic {
        /// Translation direction in the joint frame.
        axis: Vec3,
    },
    /// Screw motion: rotation θ about `axis` with translation `pitch · θ` along it.
    Helical {
        /// Screw axis direction in the joint frame.
        axis: Vec3,
        /// Metres of translation per radian.
        pitch: f64,
    },
    /// Planar motion `(x, y, θ)` in the plane normal to `normal`.
    ///
    /// For `normal = z` the variables are translation along the joint frame's
    /// x and y, then rotation about z. For any other normal the plane's x and
    /// y axes are the images of the frame's x and y under the shortest
    /// rotation that takes z onto `normal`.
    Planar {
        /// Plane normal in the joint frame.
        normal: Vec3,
    },
    /// Free motion: 7 values `x y z qx qy qz qw` (the quaternion is
    /// normalised on use; the caller's values are never changed). The same
    /// as [`JointType::Free`] with [`QuaternionOrder::XyzW`].
    Floating,
    /// Free motion: 7 values, the translation `x y z` then a quaternion in
    /// `order` (MuJoCo's free joint: [`QuaternionOrder::WXyz`], `x y z qw qx
    /// qy qz`). Normalised on use, as [`JointType::Floating`].
    Free {
        /// Where the quaternion's components sit in `q`.
        order: QuaternionOrder,
    },
    /// Spherical (ball) motion: 4 values, a rotation quaternion in `order`
    /// (MuJoCo's ball joint: `qw qx qy qz`), 3 velocity degrees of freedom.
    /// The quaternion is normalised on use; a zero one is an error.
    Ball {
        /// Where the quaternion's components sit in `q`.
        order: QuaternionOrder,
    },
}

/// Where the four components of a joint's quaternion sit in `q`: the one
/// place that says it, read by every evaluator, the Jacobian and the
/// variable names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum QuaternionOrder {
    /// `qx qy qz qw` (fkin's floating joints, Pinocchio, ROS messages).
    XyzW,
    /// `qw qx qy qz` (MuJoCo's `qpos`).
    WXyz,
}

impl QuaternionOrder {
    /// Offsets of `w`, `x`, `y`, `z` from the quaternion's first entry.
    pub const fn offsets(self) -> [usize; 4] {
        match self {
            QuaternionOrder::XyzW => [3, 0, 1, 2],
            QuaternionOrder::WXyz => [0, 1, 2, 3],
        }
    }

    /// The quaternion stored at `q[at..at + 4]` (not normalised).
    #[inline(always)]
    pub fn read(self, q: &[f64], at: usize) -> Quaternion {
        let [w, x, y, z] = self.offsets();
        Quaternion {
            w: q[at + w],
            x: q[at + x],
            y: q[at + y],
            z: q[at + z],
        }
    }

    /// Writes `quat` into `q[at..at + 4]`.
    pub fn write(self, quat: Quaternion, q: &mut [f64], at: usize) {
        let [w, x, y, z] = self.offsets();
        q[at + w] = quat.w;
        q[at + x] = quat.x;
        q[at + y] = quat.y;
        q[at + z] = quat.z;
    }

    /// The variable-name suffixes in `q` order.
    pub const fn names(self) -> [&'static str; 4] {
        match self {
            QuaternionOrder::XyzW => ["qx", "qy", "qz", "qw"],
            QuaternionOrder::WXyz => ["qw", "qx", "qy", "qz"],
        }
    }
}

impl JointType {
    /// Number of configuration values this joint takes (before mimic).
    pub fn nq(&self) -> usize {
        match self {
            JointType::Fixed => 0,
            JointType::Planar { .. } => 3,
            JointType::Floating | JointType::Free { .. } => 7,
            JointType::Ball { .. } => 4,
            _ => 1,
        }
    }

    /// The URDF name of the joint type (`helical` is fkin's own; `ball`,
    /// which URDF lacks, is MJCF's and SDF's name).
    pub fn urdf_name(&self) -> &'static str {
        match self {
            JointType::Fixed => "fixed",
            JointType::Revolute { .. } => "revolute",
            JointType::Continuous { .. } => "continuous",
            JointType::Prismatic { .. } => "prismatic",
            JointType::Helical { .. } => "helical",
            JointType::Planar { .. } => "planar",
            JointType::Floating | JointType::Free { .. } => "floating",
            JointType::Ball { .. } => "ball",
        }
    }

    /// The axis (or plane normal) of the joint, if it has one.
    pub fn axis(&self) -> Option<Vec3> {
        match *self {
            JointType::Revolute { axis }
            | JointType::Continuous { axis }
            | JointType::Prismatic { axis }
            | JointType::Helical { axis, .. } => Some(axis),
            JointType::Planar { normal } => Some(normal),
            JointType::Fixed
            | JointType::Floating
            | JointType::Free { .. }
            | JointType::Ball { .. } => None,
        }
    }
}

/// Joint limits; angles in radians, lengths in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lowest value.
    pub lower: f64,
    /// Highest value.
    pub upper: f64,
    /// Maximum effort (N or N·m), when known.
    pub effort: Option<f64>,
    /// Maximum velocity, when known.
    pub velocity: Option<f64>,
}

impl Limits {
    /// Position limits without effort or velocity.
    pub fn new(lower: f64, upper: f64) -> Self {
        Limits {
            lower,
            upper,
            effort: None,
            velocity: None,
        }
    }

    /// No bounds.
    pub const UNBOUNDED: Limits = Limits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        effort: None,
        velocity: None,
    };
}

/// A mimic relation: `value = multiplier · value(master) + offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct MimicSpec {
    /// Name of the joint followed.
    pub master: String,
    /// Factor applied to the master's value.
    pub multiplier: f64,
    /// Added after scaling.
    pub offset: f64,
}

/// Everything the builder needs to know about one joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    /// Unique joint name.
    pub name: String,
    /// Joint type and axis.
    pub joint_type: JointType,
    /// Parent frame → joint frame before the motion (URDF's `<origin>`).
    pub placement: Transform,
    /// Applied after the motion; identity for URDF joints.
    pub post: Transform,
    /// Position limits, if any.
    pub limits: Option<Limits>,
    /// The joint this one follows, if any.
    pub mimic: Option<MimicSpec>,
}

impl JointSpec {
    /// A joint with the given name, type and placement, no post transform,
    /// no limits and no mimic.
    pub fn new(name: impl Into<String>, joint_type: JointType, placement: Transform) -> Self {
        JointSpec {
            name: name.into(),
            joint_type,
            placement,
            post: Transform::IDENTITY,
            limits: None,
            mimic: None,
        }
    }

    /// Sets the position limits.
    pub fn with_limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits = Some(Limits::new(lower, upper));
        self
    }
}

/// What a frame stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FrameKind {
    /// A link (body) frame; DH link frames {0} … {n} are of this kind.
    Link,
    /// The frame of a moving joint (equal to its child link's frame).
    Joint,
    /// The frame of a fixed joint (equal to its child link's frame).
    FixedJoint,
    /// A tool point or other user frame.
    Tool,
}

/// A named frame rigidly attached to a joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The frame's name.
    pub name: String,
    /// What it stands for.
    pub kind: FrameKind,
    /// The moving joint it rides on.
    pub joint: JointId,
    /// `joint_from_frame`.
    pub placement: Transform,
    identity: bool,
}

/// How one joint's motion is computed: the one compiled joint-kind enum,
/// read by the hot loop (`kernel`), the reference evaluator, the Jacobian
/// and every exporter. [`JointType`] (what the user describes) becomes a
/// `Motion` in exactly one place, the compiler's `specialise`.
///
/// Adding a joint kind (universal, …) means: a [`JointType`] variant and
/// its arm in `specialise`; a `Motion` variant with its arms in
/// [`Motion::nq`], [`Motion::variables`] and [`Motion::screw`] (`None` for
/// multi-valued kinds); its arm in the kernel's `motion_matrix`, in the
/// batched lanes and in the reference evaluator; and, for multi-valued
/// kinds, its columns in the Jacobian and its part of `configuration_rate`.
/// Quaternion-driven kinds ([`Motion::Floating`], [`Motion::Ball`]) say
/// where their quaternion is through [`Motion::quaternion`], which the
/// zero-quaternion checks, `nv` and the velocity columns read.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Motion {
    /// The universe (joint 0).
    Universe,
    /// Rotation about local X.
    RevoluteX,
    /// Rotation about local Y.
    RevoluteY,
    /// Rotation about local Z.
    RevoluteZ,
    /// Rotation about a general unit axis.
    Revolute(Vec3),
    /// Translation along local X.
    PrismaticX,
    /// Translation along local Y.
    PrismaticY,
    /// Translation along local Z.
    PrismaticZ,
    /// Translation along a general unit axis.
    Prismatic(Vec3),
    /// Screw motion about a unit axis with a pitch.
    Helical(Vec3, f64),
    /// `(x, y, θ)` in the local XY plane.
    Planar,
    /// The translation `x y z`, then a quaternion in the given order.
    Floating(QuaternionOrder),
    /// A rotation quaternion in the given order.
    Ball(QuaternionOrder),
}

/// The unit twist of a one-valued motion in its own frame (before `post`):
/// angular velocity `angular · axis`, linear velocity `linear · axis` per
/// unit of the joint value. Revolute: `(1, 0)`; prismatic: `(0, 1)`;
/// helical: `(1, pitch)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitScrew {
    /// Unit axis in the motion frame.
    pub axis: Vec3,
    /// Radians of rotation about `axis` per unit value.
    pub angular: f64,
    /// Metres of translation along `axis` per unit value.
    pub linear: f64,
}

impl Motion {
    /// Number of configuration values the motion reads.
    pub fn nq(&self) -> usize {
        match self {
            Motion::Universe => 0,
            Motion::Planar => 3,
            Motion::Floating(_) => 7,
            Motion::Ball(_) => 4,
            _ => 1,
        }
    }

    /// For motions driven by a quaternion: its offset from the joint's first
    /// `q` entry and its component order.
    pub fn quaternion(&self) -> Option<(usize, QuaternionOrder)> {
        match *self {
            Motion::Floating(order) => Some((3, order)),
            Motion::Ball(order) => Some((0, order)),
            _ => None,
        }
    }

    /// Number of velocity degrees of freedom (one less than [`Motion::nq`]
    /// for quaternion-driven motions).
    pub fn nv(&self) -> usize {
        self.nq() - usize::from(self.quaternion().is_some())
    }

    /// The screw of a one-valued motion; `None` for the universe and
    /// multi-valued motions.
    pub fn screw(&self) -> Option<UnitScrew> {
        let (axis, angular, linear) = match *self {
            Motion::RevoluteX => ([1.0, 0.0, 0.0], 1.0, 0.0),
            Motion::RevoluteY => ([0.0, 1.0, 0.0], 1.0, 0.0),
            Motion::RevoluteZ => ([0.0, 0.0, 1.0], 1.0, 0.0),
            Motion::Revolute(a) => (a, 1.0, 0.0),
            Motion::PrismaticX => ([1.0, 0.0, 0.0], 0.0, 1.0),
            Motion::PrismaticY => ([0.0, 1.0, 0.0], 0.0, 1.0),
            Motion::PrismaticZ => ([0.0, 0.0, 1.0], 0.0, 1.0),
            Motion::Prismatic(a) => (a, 0.0, 1.0),
            Motion::Helical(a, pitch) => (a, 1.0, pitch),
            Motion::Universe | Motion::Planar | Motion::Floating(_) | Motion::Ball(_) => {
                return None
            }
        };
        Some(UnitScrew {
            axis,
            angular,
            linear,
        })
    }

    /// The configuration entries of a free joint with this motion:
    /// `(name suffix, kind, lower, upper)`; an empty suffix means the joint's
    /// own name. One-valued motions take their bounds from `limits`.
    pub fn variables(&self, limits: &Limits) -> Vec<(&'static str, VariableKind, f64, f64)> {
        let inf = f64::INFINITY;
        match self {
            Motion::Universe => Vec::new(),
            Motion::Planar => vec![
                ("x", VariableKind::Length, -inf, inf),
                ("y", VariableKind::Length, -inf, inf),
                ("theta", VariableKind::Angle, -inf, inf),
            ],
            Motion::Floating(order) => {
                let mut v: Vec<_> = ["x", "y", "z"]
                    .into_iter()
                    .map(|c| (c, VariableKind::Length, -inf, inf))
                    .collect();
                v.extend(
                    order
                        .names()
                        .into_iter()
                        .map(|c| (c, VariableKind::Quaternion, -1.0, 1.0)),
                );
                v
            }
            Motion::Ball(order) => order
                .names()
                .into_iter()
                .map(|c| (c, VariableKind::Quaternion, -1.0, 1.0))
                .collect(),
            Motion::PrismaticX | Motion::PrismaticY | Motion::PrismaticZ | Motion::Prismatic(_) => {
                vec![("", VariableKind::Length, limits.lower, limits.upper)]
            }
            _ => vec![("", VariableKind::Angle, limits.lower, limits.upper)],
        }
    }
}

/// Where a joint's value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Source {
    /// No value (universe).
    None,
    /// `scale · q[index] + offset`; mimic joints and negative axes use this.
    Scalar {
        /// Index into the configuration.
        index: usize,
        /// Factor applied.
        scale: f64,
        /// Offset added.
        offset: f64,
    },
    /// A run of configuration values starting at `start` (planar, floating).
    Block {
        /// First index into the configuration.
        start: usize,
    },
}

/// A compiled joint: everything an evaluator needs, and all it reads.
///
/// `world_from_joint = world_from_parent · placement · M(value) · post`,
/// where `M` is [`Joint::motion`] (for one-valued motions, the screw of
/// [`Motion::screw`] by `value`) and the value comes from
/// [`Joint::source`]: `scale · q[index] + offset` (mimic joints and axes
/// along −X/−Y/−Z fold into `scale`, so [`Joint::mimic`] is informative
/// only), or the run `q[start..start + motion.nq()]` for planar and
/// floating joints (the quaternion normalised after scaling). Parents come
/// first ([`Model::parents`]); joint 0 is the universe. Both built-in
/// evaluators, the Jacobian and batch evaluators read exactly these fields.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name.
    pub name: String,
    /// Parent joint (`parent < self`); the universe is its own parent.
    pub parent: JointId,
    /// The joint as described.
    pub joint_type: JointType,
    /// How the motion is evaluated.
    pub motion: Motion,
    /// Where its value comes from.
    pub source: Source,
    /// Parent frame → joint frame before the motion.
    pub placement: Transform,
    /// After the motion.
    pub post: Transform,
    /// Position limits (unbounded when none were given).
    pub limits: Limits,
    /// The master joint, multiplier and offset, for mimic joints.
    pub mimic: Option<(JointId, f64, f64)>,
    has_placement: bool,
    has_post: bool,
    // Placement and post as given, before any axis folding, for export.
    spec_placement: Transform,
    spec_post: Transform,
}

impl Joint {
    /// Joint 0: the fixed universe.
    fn universe() -> Joint {
        Joint {
            name: "universe".to_string(),
            parent: JointId(0),
            joint_type: JointType::Fixed,
            motion: Motion::Universe,
            source: Source::None,
            placement: Transform::IDENTITY,
            post: Transform::IDENTITY,
            limits: Limits::UNBOUNDED,
            mimic: None,
            has_placement: false,
            has_post: false,
            spec_placement: Transform::IDENTITY,
            spec_post: Transform::IDENTITY,
        }
    }

    /// The placement and post transform as the user gave them.
    pub fn spec_placement_post(&self) -> (Transform, Transform) {
        (self.spec_placement, self.spec_post)
    }
}

/// What a configuration value means, for units and display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum VariableKind {
    /// An angle in radians.
    Angle,
    /// A length in metres.
    Length,
    /// A quaternion component (no unit).
    Quaternion,
}

/// One entry of the configuration vector `q`.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Joint name, with `.x`, `.y`, `.theta` or `.qw` etc. for multi-value joints.
    pub name: String,
    /// The joint it drives.
    pub joint: JointId,
    /// Angle, length or quaternion component.
    pub kind: VariableKind,
    /// Lowest allowed value (−∞ when unbounded).
    pub lower: f64,
    /// Highest allowed value (+∞ when unbounded).
    pub upper: f64,
}

/// A configuration value outside its limits.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitViolation {
    /// Index into `q`.
    pub index: usize,
    /// Variable name.
    pub name: String,
    /// The value given.
    pub value: f64,
    /// Lower limit.
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
}

/// A mimic joint driven outside its own limits (see
/// [`Model::mimic_limit_violations`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MimicViolation {
    /// The mimic joint.
    pub joint: String,
    /// The joint it follows.
    pub master: String,
    /// Its value (`multiplier · master + offset`).
    pub value: f64,
    /// Lower limit.
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
}

/// Why a builder could not be compiled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// Two joints share a name.
    #[error("duplicate joint name '{0}'")]
    DuplicateJoint(String),
    /// Two links share a name.
    #[error("duplicate link name '{0}'")]
    DuplicateLink(String),
    /// A body id that this builder did not hand out.
    #[error("unknown body id {0}")]
    UnknownBody(usize),
    /// A joint axis of zero length or with non-finite entries.
    #[error("joint '{joint}': axis {axis:?} is not a non-zero finite vector")]
    BadAxis {
        /// The joint.
        joint: String,
        /// The axis given.
        axis: Vec3,
    },
    /// A transform with non-finite entries or a non-rotation block.
    #[error("joint or frame '{name}': its {what} transform is not a finite rigid transform")]
    BadTransform {
        /// The joint or frame.
        name: String,
        /// Which transform.
        what: &'static str,
    },
    /// `lower > upper`, a NaN limit, `lower = +∞` or `upper = −∞`: no value
    /// would be allowed.
    #[error("joint '{joint}': {}", limits_problem(*.lower, *.upper))]
    BadLimits {
        /// The joint.
        joint: String,
        /// Lower limit given.
        lower: f64,
        /// Upper limit given.
        upper: f64,
    },
    /// A mimic naming a joint that does not exist.
    #[error("joint '{joint}' mimics '{master}', which is not a joint of this robot")]
    UnknownMimicMaster {
        /// The mimic joint.
        joint: String,
        /// The missing master.
        master: String,
    },
    /// Mimic relations that form a cycle.
    #[error("mimic joints form a cycle: {}", .0.join(" → "))]
    MimicCycle(Vec<String>),
    /// Mimic on or of a joint that is not one-valued.
    #[error("joint '{joint}': mimic needs one-valued joints (revolute, continuous, prismatic, helical), but '{other}' is {kind}")]
    MimicNotScalar {
        /// The mimic joint.
        joint: String,
        /// The joint that is not one-valued.
        other: String,
        /// Its type.
        kind: &'static str,
    },
    /// A non-finite mimic multiplier or offset.
    #[error("joint '{0}': mimic multiplier and offset must be finite")]
    BadMimic(String),
    /// A variable order naming an unknown or non-free joint, or leaving one out.
    #[error("variable order: {0}")]
    BadVariableOrder(String),
    /// A constant translation (alone, or composed with the fixed joints
    /// above it) beyond [`MAX_CONSTANT`]: products with it would overflow.
    #[error("joint or frame '{name}': its {what} has a translation of {value:e} m, beyond the {max:e} m that compose without overflow; check the units", max = MAX_CONSTANT)]
    TooLarge {
        /// The joint or frame.
        name: String,
        /// Which transform.
        what: &'static str,
        /// The largest coordinate (∞ or NaN when the composition overflowed).
        value: f64,
    },
    /// A mimic chain whose composed multiplier or offset overflows.
    #[error("joint '{joint}': following '{free}' through its mimic chain multiplies to a factor or offset that is not finite; reduce the multipliers")]
    MimicOverflow {
        /// The mimic joint.
        joint: String,
        /// The free joint at the end of its chain.
        free: String,
    },
}

/// What is wrong with limits `[lower, upper]`, in words.
fn limits_problem(lower: f64, upper: f64) -> String {
    if lower.is_nan() || upper.is_nan() {
        format!("limits [{lower}, {upper}] contain NaN; give numbers (or no limits)")
    } else if lower == f64::INFINITY || upper == f64::NEG_INFINITY {
        format!(
            "limits [{lower}, {upper}] allow no finite value; give finite bounds (or no limits)"
        )
    } else {
        format!(
            "lower limit {} is above upper limit {}; swap them",
            math::short_number(lower),
            math::short_number(upper)
        )
    }
}

/// Why forward kinematics could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FkError {
    /// `q` has the wrong length.
    #[error("expected {expected} joint values, got {got}")]
    ConfigurationLength {
        /// `model.nq()`.
        expected: usize,
        /// `q.len()`.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("joint value {} ('{name}') is not finite", .index + 1)]
    NonFinite {
        /// Index into `q`.
        index: usize,
        /// Variable name.
        name: String,
    },
    /// A floating joint's quaternion has zero norm.
    #[error("joint '{0}': its quaternion has zero length; give a rotation quaternion (identity: w = 1, x = y = z = 0)")]
    ZeroQuaternion(String),
    /// The [`Data`] was made for another model.
    #[error("the Data was created for a different model")]
    DataMismatch,
    /// A pose overflowed (non-finite, or so large that frames on it could
    /// not be composed) at this configuration.
    #[error("joint '{joint}': its pose overflows at this configuration (not finite, or translations summing beyond 1e300 m): a joint value or factor is too large")]
    NonFiniteResult {
        /// The joint to blame: of the first joint whose pose overflowed and
        /// its ancestors, the one translated by the largest value.
        joint: String,
    },
    /// A frame id beyond the model's frames.
    #[error("frame id {frame} is out of range: the model has {count} frames")]
    UnknownFrame {
        /// The id given.
        frame: usize,
        /// `model.frames().len()`.
        count: usize,
    },
    /// A joint id beyond the model's joints.
    #[error("joint id {joint} is out of range: the model has {count} joints")]
    UnknownJoint {
        /// The id given.
        joint: usize,
        /// `model.joints().len()`.
        count: usize,
    },
}

struct BodyNode {
    name: String,
    parent: Option<(BodyId, JointSpec)>,
}

struct FrameSpec {
    name: String,
    body: BodyId,
    placement: Transform,
    kind: FrameKind,
}

/// An editable description of a robot; [`ModelBuilder::compile`] validates
/// it and produces a [`Model`]. Every front end (DH, POE, URDF) goes through it.
///
/// ```
/// use fkin::model::{ModelBuilder, JointSpec, JointType};
/// use fkin::math::Transform;
/// let mut b = ModelBuilder::new("arm", "base");
/// let j = JointSpec::new("shoulder", JointType::Revolute { axis: [0.0, 0.0, 1.0] },
///                        Transform::trans_z(0.1));
/// let link1 = b.add_body(b.root(), j, "link1").unwrap();
/// b.add_frame("tip", link1, Transform::trans_x(0.5)).unwrap();
/// let model = b.compile().unwrap();
/// assert_eq!(model.nq(), 1);
/// ```
pub struct ModelBuilder {
    name: String,
    bodies: Vec<BodyNode>,
    frames: Vec<FrameSpec>,
    variable_order: Option<Vec<String>>,
    joint_frames: bool,
    ends_at_last_frame: bool,
}

impl ModelBuilder {
    /// A builder with one root body.
    pub fn new(robot_name: impl Into<String>, root_body: impl Into<String>) -> Self {
        ModelBuilder {
            name: robot_name.into(),
            bodies: vec![BodyNode {
                name: root_body.into(),
                parent: None,
            }],
            frames: Vec::new(),
            variable_order: None,
            joint_frames: true,
            ends_at_last_frame: false,
        }
    }

    /// The root body.
    pub fn root(&self) -> BodyId {
        BodyId(0)
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Adds a body attached to `parent` by `joint`.
    ///
    /// # Errors
    /// [`ModelError::UnknownBody`] when `parent` is not from this builder.
    pub fn add_body(
        &mut self,
        parent: BodyId,
        joint: JointSpec,
        body_name: impl Into<String>,
    ) -> Result<BodyId, ModelError> {
        if parent.0 >= self.bodies.len() {
            return Err(ModelError::UnknownBody(parent.0));
        }
        self.bodies.push(BodyNode {
            name: body_name.into(),
            parent: Some((parent, joint)),
        });
        Ok(BodyId(self.bodies.len() - 1))
    }

    /// Adds a tool frame (or any named point) rigidly attached to `body`.
    ///
    /// # Errors
    /// [`ModelError::UnknownBody`] when `body` is not from this builder.
    pub fn add_frame(
        &mut self,
        name: impl Into<String>,
        body: BodyId,
        placement: Transform,
    ) -> Result<(), ModelError> {
        if body.0 >= self.bodies.len() {
            return Err(ModelError::UnknownBody(body.0));
        }
        self.frames.push(FrameSpec {
            name: name.into(),
            body,
            placement,
            kind: FrameKind::Tool,
        });
        Ok(())
    }

    /// Whether each moving joint also gets a frame named after it (on by
    /// default; it coincides with its child link's frame). DH tables turn it
    /// off: their joint frames are the link frames.
    pub fn set_joint_frames(&mut self, on: bool) {
        self.joint_frames = on;
    }

    /// Whether every moving joint is an arm joint, so that the end effector
    /// is the frame after the last of them (off by default). A DH table or
    /// a product of exponentials turns it on: its rows are the arm to the
    /// frame it was written for, so no joint there is taken for a gripper's
    /// by its name ([`crate::end_effector`]), as a URDF's last joint
    /// `gripper_roll` would be.
    pub fn set_ends_at_last_frame(&mut self, on: bool) {
        self.ends_at_last_frame = on;
    }

    /// Orders the configuration vector by these joint names (every free,
    /// non-mimic moving joint exactly once). Without it the order is the
    /// order in which joints were added.
    pub fn set_variable_order(&mut self, joint_names: Vec<String>) {
        self.variable_order = Some(joint_names);
    }

    /// Validates the description and builds the frozen model.
    ///
    /// # Errors
    /// [`ModelError`] for duplicate names, bad axes, limits or transforms,
    /// and unknown or cyclic mimic relations.
    pub fn compile(&self) -> Result<Model, ModelError> {
        compile::compile(self)
    }
}

impl Frame {
    fn new(name: &str, kind: FrameKind, joint: JointId, placement: Transform) -> Self {
        Frame {
            name: name.to_string(),
            kind,
            joint,
            identity: placement.is_identity(),
            placement,
        }
    }
}

/// A compiled, immutable robot model. Share it between threads; give each
/// thread its own [`Data`].
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    name: String,
    joints: Vec<Joint>,
    frames: Vec<Frame>,
    variables: Vec<Variable>,
    parents: Vec<usize>,
    hot: Vec<kernel::HotJoint>,
    hot_frames: Vec<kernel::HotFrame>,
    /// `(q index of the quaternion, its order, joint)` of each
    /// quaternion-driven joint (floating, ball), checked before the loop.
    floating: Vec<(usize, QuaternionOrder, usize)>,
    /// Every moving joint is an arm joint ([`ModelBuilder::set_ends_at_last_frame`]).
    ends_at_last_frame: bool,
    /// Whether forward kinematics must check its poses for overflow: false
    /// when every moving joint rotates with a value of at most |q| (no
    /// translation driven by q, mimic factors at most 1, no offsets), so
    /// that every pose is bounded by the compile-time bounded constants.
    overflow_check: bool,
}

impl Model {
    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of configuration values (length of `q`).
    pub fn nq(&self) -> usize {
        self.variables.len()
    }

    /// Every joint, index 0 being the universe.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Every frame.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The configuration's entries, in `q` order.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The joint with this name.
    pub fn joint_id(&self, name: &str) -> Option<JointId> {
        self.joints.iter().position(|j| j.name == name).map(JointId)
    }

    /// The frame with this name. Where frames of several kinds share a name
    /// (a URDF link and joint, an MJCF body and site) the link wins, then
    /// the tool frame, then the joint's; `KIND:NAME` chooses (`link:`,
    /// `joint:`, `tool:` or `site:`), as [`Model::frame_label`] writes the
    /// others. A frame named exactly so is found first.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        let rank = |k: FrameKind| match k {
            FrameKind::Link => 0,
            FrameKind::Tool => 1,
            FrameKind::Joint => 2,
            FrameKind::FixedJoint => 3,
        };
        let exact = self
            .frames
            .iter()
            .enumerate()
            .filter(|(_, f)| f.name == name)
            .min_by_key(|(_, f)| rank(f.kind))
            .map(|(i, _)| FrameId(i));
        exact.or_else(|| {
            let (kind, rest) = name.split_once(':')?;
            let kinds: &[FrameKind] = match kind {
                "link" | "body" => &[FrameKind::Link],
                "joint" => &[FrameKind::Joint, FrameKind::FixedJoint],
                "tool" | "site" => &[FrameKind::Tool],
                _ => return None,
            };
            kinds.iter().find_map(|&k| self.frame_id_of_kind(rest, k))
        })
    }

    /// How to name frame `id` so that [`Model::frame_id`] finds it: its name,
    /// or `KIND:NAME` (`joint:LF_HAA`, `tool:a`) where a frame of another
    /// kind has the name and is found by it first.
    pub fn frame_label(&self, id: FrameId) -> String {
        let f = &self.frames[id.0];
        if self.frame_id(&f.name) == Some(id) {
            return f.name.clone();
        }
        let kind = match f.kind {
            FrameKind::Link => "link",
            FrameKind::Joint | FrameKind::FixedJoint => "joint",
            FrameKind::Tool => "tool",
        };
        format!("{kind}:{}", f.name)
    }

    /// The frame with this name and kind.
    pub fn frame_id_of_kind(&self, name: &str, kind: FrameKind) -> Option<FrameId> {
        self.frames
            .iter()
            .position(|f| f.name == name && f.kind == kind)
            .map(FrameId)
    }

    /// Whether every moving joint is an arm joint, as in a DH table or a
    /// product of exponentials ([`ModelBuilder::set_ends_at_last_frame`]).
    pub fn ends_at_last_frame(&self) -> bool {
        self.ends_at_last_frame
    }

    /// The end effector, by the rule of [`crate::end_effector`] (the tool
    /// frame after the longest chain of independent moving joints; for a
    /// serial chain the last tool frame, else the last link frame).
    pub fn end_effector(&self) -> FrameId {
        crate::end_effector::choose(self).frame
    }

    /// The zero configuration: zeros, and identity quaternions for floating joints.
    pub fn neutral(&self) -> Vec<f64> {
        self.variables
            .iter()
            .map(|v| {
                if v.name.ends_with(".qw") && v.kind == VariableKind::Quaternion {
                    1.0
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// Index into `q` of the variable with this name.
    pub fn variable_index(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// Fills a configuration from `name → value` pairs on top of `base`
    /// (e.g. [`Model::neutral`]). Mimic joints cannot be set.
    ///
    /// # Errors
    /// [`ConfigurationError`]: `base` of the wrong length, or the first name
    /// that is not a variable (with why: mimic, fixed, or unknown).
    pub fn configuration_from_names<'a>(
        &self,
        base: &[f64],
        values: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Vec<f64>, ConfigurationError> {
        if base.len() != self.nq() {
            return Err(ConfigurationError::Length {
                expected: self.nq(),
                got: base.len(),
            });
        }
        let mut q = base.to_vec();
        for (name, v) in values {
            let Some(i) = self.variable_index(name) else {
                let name = name.to_string();
                return Err(match self.joint_id(&name) {
                    Some(j) => match (&self.joints[j.0].mimic, self.joints[j.0].joint_type) {
                        (Some((m, _, _)), _) => ConfigurationError::Mimic {
                            master: self.joints[m.0].name.clone(),
                            name,
                        },
                        (None, JointType::Fixed) => ConfigurationError::Fixed { name },
                        _ => ConfigurationError::Unknown {
                            name,
                            variables: self.variables.iter().map(|v| v.name.clone()).collect(),
                        },
                    },
                    // Fixed joints are folded into frames: one of those.
                    None if name == "universe"
                        || self
                            .frames
                            .iter()
                            .any(|f| f.kind == FrameKind::FixedJoint && f.name == name) =>
                    {
                        ConfigurationError::Fixed { name }
                    }
                    None => ConfigurationError::Unknown {
                        name,
                        variables: self.variables.iter().map(|v| v.name.clone()).collect(),
                    },
                });
            };
            q[i] = v;
        }
        Ok(q)
    }

    /// The values of `q` outside their limits (NaN values count as outside).
    /// A quaternion's components are not checked: their ±1 bounds are the
    /// unit sphere's, and `q` may hold any non-zero quaternion.
    ///
    /// # Errors
    /// [`FkError::ConfigurationLength`] when `q.len() != nq`: a shorter `q`
    /// is never checked in part.
    pub fn limit_violations(&self, q: &[f64]) -> Result<Vec<LimitViolation>, FkError> {
        if q.len() != self.nq() {
            return Err(FkError::ConfigurationLength {
                expected: self.nq(),
                got: q.len(),
            });
        }
        Ok(self
            .variables
            .iter()
            .zip(q)
            .enumerate()
            .filter(|(_, (v, &x))| {
                v.kind != VariableKind::Quaternion
                    && !(x >= v.lower - 1e-12 && x <= v.upper + 1e-12)
            })
            .map(|(i, (v, &x))| LimitViolation {
                index: i,
                name: v.name.clone(),
                value: x,
                lower: v.lower,
                upper: v.upper,
            })
            .collect())
    }

    /// The mimic joints whose own value at `q` (`multiplier · master +
    /// offset`, a mimic of a mimic followed to its root) lies outside their
    /// own limits: a URDF may bound a follower more tightly than its
    /// master's range implies (a gripper finger driven past its stop).
    ///
    /// # Errors
    /// [`FkError::ConfigurationLength`] when `q` has the wrong length.
    pub fn mimic_limit_violations(&self, q: &[f64]) -> Result<Vec<MimicViolation>, FkError> {
        if q.len() != self.nq() {
            return Err(FkError::ConfigurationLength {
                expected: self.nq(),
                got: q.len(),
            });
        }
        // The value of joint `j` as its description states it.
        let value = |mut j: usize| -> Option<f64> {
            let (mut scale, mut offset) = (1.0, 0.0);
            for _ in 0..self.joints.len() {
                match self.joints[j].mimic {
                    Some((m, k, o)) => {
                        offset += scale * o;
                        scale *= k;
                        j = m.0;
                    }
                    None => {
                        let Source::Scalar { index, .. } = self.joints[j].source else {
                            return None;
                        };
                        return Some(scale * q[index] + offset);
                    }
                }
            }
            None
        };
        Ok(self
            .joints
            .iter()
            .enumerate()
            .filter_map(|(j, joint)| {
                let (master, _, _) = joint.mimic?;
                let Limits { lower, upper, .. } = joint.limits;
                let v = value(j)?;
                (!(v >= lower - 1e-12 && v <= upper + 1e-12)).then(|| MimicViolation {
                    joint: joint.name.clone(),
                    master: self.joints[master.0].name.clone(),
                    value: v,
                    lower,
                    upper,
                })
            })
            .collect())
    }

    /// The world direction of joint `j`'s motion axis and a point on it, from
    /// the joint poses in `data` (one-valued joints only; `None` otherwise,
    /// and for ids beyond the model or a `data` of another model).
    /// The joint value drives the motion with the factor of its [`Source`]
    /// (−1 for axes given as −X, −Y or −Z, the multiplier for mimic joints).
    pub fn joint_axis_in_world(&self, data: &Data, j: JointId) -> Option<(Vec3, Vec3)> {
        let joint = self.joints.get(j.0)?;
        if data.world_from_joint.len() != self.joints.len() {
            return None;
        }
        let world = data.world_from_joint.get(j.0)?;
        let motion_frame = if joint.has_post {
            *world * joint.post.inverse()
        } else {
            *world
        };
        let screw = joint.motion.screw()?;
        Some((
            motion_frame.rotation.apply(screw.axis),
            motion_frame.translation,
        ))
    }

    /// The chain of moving joints from the universe to `j` (universe
    /// excluded), root first.
    ///
    /// # Errors
    /// [`FkError::UnknownJoint`] for an id beyond the model.
    pub fn support(&self, j: JointId) -> Result<Vec<JointId>, FkError> {
        if j.0 >= self.joints.len() {
            return Err(FkError::UnknownJoint {
                joint: j.0,
                count: self.joints.len(),
            });
        }
        let mut out = Vec::new();
        let mut cur = j.0;
        while cur != 0 {
            out.push(JointId(cur));
            cur = self.parents[cur];
        }
        out.reverse();
        Ok(out)
    }

    /// The frame with this id.
    ///
    /// # Errors
    /// [`FkError::UnknownFrame`] for an id beyond the model.
    pub fn frame(&self, f: FrameId) -> Result<&Frame, FkError> {
        self.frames.get(f.0).ok_or(FkError::UnknownFrame {
            frame: f.0,
            count: self.frames.len(),
        })
    }

    /// The parent of every joint, by index (`parents()[0] == 0`, the
    /// universe; `parents()[i] < i` otherwise). Batch evaluators build their
    /// own programs from this, [`Joint::motion`], [`Joint::source`],
    /// [`Joint::placement`], [`Joint::post`] and [`Joint::mimic`].
    pub fn parents(&self) -> &[usize] {
        &self.parents
    }
}

/// Why [`Model::configuration_from_names`] could not build a configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigurationError {
    /// The base configuration has the wrong length.
    #[error("expected {expected} joint values, got {got}")]
    Length {
        /// `model.nq()`.
        expected: usize,
        /// `base.len()`.
        got: usize,
    },
    /// The name is a mimic joint, whose value follows its master.
    #[error(
        "unknown joint variable '{name}' (it is a mimic joint: set its master '{master}' instead)"
    )]
    Mimic {
        /// The name given.
        name: String,
        /// The joint it follows.
        master: String,
    },
    /// The name is a fixed joint, which takes no value.
    #[error("'{name}' is a fixed joint: it takes no value")]
    Fixed {
        /// The name given.
        name: String,
    },
    /// No joint variable has this name.
    #[error("unknown joint variable '{name}'; variables are: {}", .variables.join(", "))]
    Unknown {
        /// The name given.
        name: String,
        /// Every variable of the model, in `q` order.
        variables: Vec<String>,
    },
}

/// Which joint poses of a [`Data`] are current, and for which `q`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Filled {
    /// None (new, or the last call failed).
    Nothing,
    /// Every joint ([`forward_kinematics`]).
    All,
    /// The support of this joint ([`forward_kinematics_chain`]).
    Chain(usize),
}

/// Results and buffers of forward kinematics for one model, owned by one
/// thread. Each joint pose is stored once; frame poses are computed from
/// them by [`update_frames`]. `Data` remembers the `q` it was filled for,
/// so that Jacobians can check they read poses of the same configuration.
#[derive(Clone, Debug)]
pub struct Data {
    world_from_joint: Vec<Transform>,
    world_from_frame: Vec<Transform>,
    scratch: kernel::Scratch,
    q: Vec<f64>,
    filled: Filled,
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        Data {
            world_from_joint: vec![Transform::IDENTITY; model.joints.len()],
            world_from_frame: vec![Transform::IDENTITY; model.frames.len()],
            scratch: kernel::Scratch::new(model.joints.len()),
            q: vec![0.0; model.nq()],
            filled: Filled::Nothing,
        }
    }

    /// The world pose of a frame, as filled by the last [`update_frames`]
    /// (identity before any).
    ///
    /// # Errors
    /// [`FkError::UnknownFrame`] for an id beyond this data's model.
    pub fn frame(&self, f: FrameId) -> Result<&Transform, FkError> {
        self.world_from_frame.get(f.0).ok_or(FkError::UnknownFrame {
            frame: f.0,
            count: self.world_from_frame.len(),
        })
    }

    /// The world pose of a joint frame, as filled by the last forward
    /// kinematics call (identity before any).
    ///
    /// # Errors
    /// [`FkError::UnknownJoint`] for an id beyond this data's model.
    pub fn joint(&self, j: JointId) -> Result<&Transform, FkError> {
        self.world_from_joint.get(j.0).ok_or(FkError::UnknownJoint {
            joint: j.0,
            count: self.world_from_joint.len(),
        })
    }

    /// World pose of each joint frame (index 0: the universe, identity), as
    /// filled by [`forward_kinematics`].
    pub fn world_from_joint(&self) -> &[Transform] {
        &self.world_from_joint
    }

    /// World pose of each frame of [`Model::frames`], as filled by
    /// [`update_frames`].
    pub fn world_from_frame(&self) -> &[Transform] {
        &self.world_from_frame
    }

    /// Whether the joint poses of `joint`'s support are those of `q` (the
    /// last successful forward-kinematics call was for exactly this `q`
    /// and covered `joint`).
    pub fn is_current_for(&self, model: &Model, q: &[f64], joint: JointId) -> bool {
        if !self.belongs_to(model) || self.q.as_slice() != q {
            return false;
        }
        match self.filled {
            Filled::Nothing => false,
            Filled::All => joint.0 < model.joints.len(),
            Filled::Chain(last) => {
                // `joint` must be on the computed chain: an ancestor of `last` (or it).
                let mut cur = last;
                loop {
                    if cur == joint.0 {
                        return true;
                    }
                    if cur == 0 {
                        return false;
                    }
                    cur = model.parents[cur];
                }
            }
        }
    }

    /// Sets the poses of `support` (the chain of joints ending at `last`)
    /// from `pose`, and records them as those of `q`, as
    /// [`forward_kinematics_chain`] would: for evaluators that compute the
    /// same poses another way (the batched engine).
    pub(crate) fn set_chain(
        &mut self,
        q: &[f64],
        last: JointId,
        support: &[usize],
        mut pose: impl FnMut(usize) -> Transform,
    ) {
        for &j in support {
            if let Some(slot) = self.world_from_joint.get_mut(j) {
                *slot = pose(j);
            }
        }
        self.q.clear();
        self.q.extend_from_slice(q);
        self.filled = Filled::Chain(last.0);
    }

    fn belongs_to(&self, model: &Model) -> bool {
        self.world_from_joint.len() == model.joints.len()
            && self.world_from_frame.len() == model.frames.len()
            && self.q.len() == model.nq()
    }
}

/// Checks `q` against the model: length, finiteness, quaternion norms.
/// The error paths are out of line, so the checks inline into the callers.
#[inline(always)]
fn check_q(model: &Model, data: &mut Data, q: &[f64]) -> Result<(), FkError> {
    data.filled = Filled::Nothing;
    if !data.belongs_to(model) {
        return Err(FkError::DataMismatch);
    }
    if q.len() != model.variables.len() {
        return Err(FkError::ConfigurationLength {
            expected: model.variables.len(),
            got: q.len(),
        });
    }
    if let Some(i) = q.iter().position(|v| !v.is_finite()) {
        return Err(non_finite(model, i));
    }
    for &(at, order, j) in &model.floating {
        if order.read(q, at).normalized().is_none() {
            return Err(zero_quaternion(model, j));
        }
    }
    Ok(())
}

#[cold]
#[inline(never)]
fn non_finite(model: &Model, i: usize) -> FkError {
    FkError::NonFinite {
        index: i,
        name: model.variables[i].name.clone(),
    }
}

#[cold]
#[inline(never)]
fn zero_quaternion(model: &Model, j: usize) -> FkError {
    FkError::ZeroQuaternion(model.joints[j].name.clone())
}

/// After a failed overflow check: the first joint on `joints` (root first)
/// whose pose has a non-finite or too-large entry, cumulatively as the
/// kernel sums them, then [`Model::overflow_culprit`] of it.
fn overflowing_joint(
    model: &Model,
    data: &Data,
    q: &[f64],
    joints: impl Iterator<Item = usize>,
) -> FkError {
    let mut acc = [0.0; 4];
    let mut last = 0;
    for i in joints {
        last = i;
        kernel::accumulate_transform(&mut acc, &data.world_from_joint[i]);
        if !kernel::bounded(&acc) {
            break;
        }
    }
    FkError::NonFiniteResult {
        joint: model.joints[model.overflow_culprit(q, last)].name.clone(),
    }
}

impl Model {
    /// The joint to blame when the pose of joint `last` overflows at `q`:
    /// of `last` and its ancestors, the one that translates by the largest
    /// value (a prismatic value of 1e300 makes the poses of the joints
    /// after it overflow, not its own), else `last`.
    pub(crate) fn overflow_culprit(&self, q: &[f64], last: usize) -> usize {
        let mut best = (0.0f64, last);
        let mut j = last;
        while j != 0 {
            let joint = &self.joints[j];
            let size = match (joint.motion, joint.source) {
                (
                    Motion::PrismaticX
                    | Motion::PrismaticY
                    | Motion::PrismaticZ
                    | Motion::Prismatic(_)
                    | Motion::Helical(..),
                    Source::Scalar {
                        index,
                        scale,
                        offset,
                    },
                ) => q.get(index).map_or(0.0, |v| (scale * v + offset).abs()),
                (Motion::Planar, Source::Block { start }) => q
                    .get(start..start + 2)
                    .map_or(0.0, |v| v[0].abs().max(v[1].abs())),
                (Motion::Floating(_), Source::Block { start }) => q
                    .get(start..start + 3)
                    .map_or(0.0, |v| v.iter().fold(0.0f64, |m, x| m.max(x.abs()))),
                _ => 0.0,
            };
            if size > best.0 {
                best = (size, j);
            }
            j = joint.parent.0;
        }
        best.1
    }
}

/// Fills the joint poses of `data` for configuration `q`. Allocates nothing.
///
/// # Errors
/// [`FkError`] when `q` has the wrong length or non-finite values, a
/// floating joint's quaternion is zero, `data` belongs to another model, or
/// a pose overflows ([`FkError::NonFiniteResult`], naming the joint).
///
/// ```
/// let model = fkin::robots::by_name("puma560").unwrap();
/// let mut data = fkin::Data::new(&model);
/// fkin::forward_kinematics(&model, &mut data, &[0.0; 6]).unwrap();
/// ```
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<(), FkError> {
    check_q(model, data, q)?;
    if !kernel::run(
        &model.hot,
        q,
        &mut data.scratch,
        &mut data.world_from_joint,
        model.overflow_check,
    ) {
        return Err(overflowing_joint(model, data, q, 1..model.joints.len()));
    }
    data.q.copy_from_slice(q);
    data.filled = Filled::All;
    Ok(())
}

/// Fills the poses of joint `joint` and its ancestors (its support) only,
/// as one frame's pose or Jacobian needs; other entries keep their previous
/// values. Allocates nothing.
///
/// # Errors
/// As [`forward_kinematics`]; a joint id beyond the model is
/// [`FkError::UnknownJoint`].
pub fn forward_kinematics_chain(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    joint: JointId,
) -> Result<(), FkError> {
    check_q(model, data, q)?;
    if joint.0 >= model.joints.len() {
        return Err(FkError::UnknownJoint {
            joint: joint.0,
            count: model.joints.len(),
        });
    }
    if !kernel::run_chain(
        &model.hot,
        q,
        &mut data.scratch,
        &mut data.world_from_joint,
        joint.0,
        model.overflow_check,
    ) {
        let support = model.support(joint)?;
        return Err(overflowing_joint(
            model,
            data,
            q,
            support.into_iter().map(|j| j.0),
        ));
    }
    data.q.copy_from_slice(q);
    data.filled = Filled::Chain(joint.0);
    Ok(())
}

/// The reference evaluator: the same kinematics as [`forward_kinematics_frames`],
/// one plain transform product at a time. Kept as the oracle the fast loop
/// is tested against; it checks every pose for overflow as it goes.
///
/// # Errors
/// As [`forward_kinematics`].
pub fn forward_kinematics_reference(
    model: &Model,
    data: &mut Data,
    q: &[f64],
) -> Result<(), FkError> {
    check_q(model, data, q)?;
    let world = &mut data.world_from_joint;
    world[0] = Transform::IDENTITY;
    let mut magnitude = [0.0; 4];
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let value = |src: Source| match src {
            Source::Scalar {
                index,
                scale,
                offset,
            } => scale * q[index] + offset,
            _ => 0.0,
        };
        let start = match j.source {
            Source::Block { start } => start,
            _ => 0,
        };
        let motion = match (j.motion, j.motion.screw()) {
            (_, Some(s)) => {
                let v = value(j.source);
                Transform::new(
                    Rotation::from_axis_angle(s.axis, s.angular * v),
                    math::scale(s.axis, s.linear * v),
                )
            }
            (Motion::Planar, _) => {
                Transform::trans_x(q[start])
                    * Transform::trans_y(q[start + 1])
                    * Transform::rot_z(q[start + 2])
            }
            (Motion::Floating(order), _) => {
                let Some(unit) = order.read(q, start + 3).normalized() else {
                    return Err(FkError::ZeroQuaternion(j.name.clone()));
                };
                Transform::new(unit.to_rotation(), [q[start], q[start + 1], q[start + 2]])
            }
            (Motion::Ball(order), _) => {
                let Some(unit) = order.read(q, start).normalized() else {
                    return Err(FkError::ZeroQuaternion(j.name.clone()));
                };
                Transform::from_rotation(unit.to_rotation())
            }
            _ => Transform::IDENTITY,
        };
        world[i] = world[j.parent.0] * j.placement * motion * j.post;
        // The fast loop's rule, summed in the same order.
        kernel::accumulate_transform(&mut magnitude, &world[i]);
        if !kernel::bounded(&magnitude) {
            return Err(FkError::NonFiniteResult {
                joint: model.joints[model.overflow_culprit(q, i)].name.clone(),
            });
        }
    }
    for (out, f) in data.world_from_frame.iter_mut().zip(&model.frames) {
        *out = world[f.joint.0] * f.placement;
    }
    data.q.copy_from_slice(q);
    data.filled = Filled::All;
    Ok(())
}

/// Fills the frame poses of `data` from the joint poses of the last
/// [`forward_kinematics`] call.
///
/// # Errors
/// [`FkError::DataMismatch`] when `data` belongs to another model.
pub fn update_frames(model: &Model, data: &mut Data) -> Result<(), FkError> {
    if !data.belongs_to(model) || model.hot_frames.len() != data.world_from_frame.len() {
        return Err(FkError::DataMismatch);
    }
    kernel::frames(
        &model.hot_frames,
        &data.world_from_joint,
        &mut data.world_from_frame,
    );
    Ok(())
}

/// [`forward_kinematics`] then [`update_frames`]: the pose of every frame.
///
/// # Errors
/// As [`forward_kinematics`].
pub fn forward_kinematics_frames(model: &Model, data: &mut Data, q: &[f64]) -> Result<(), FkError> {
    forward_kinematics(model, data, q)?;
    update_frames(model, data)
}

/// The world pose of one frame (allocates a [`Data`]; for repeated calls
/// keep a `Data` and use [`forward_kinematics_frames`]).
///
/// # Errors
/// As [`forward_kinematics`]; [`FkError::UnknownFrame`] for an id beyond the model.
pub fn frame_pose(model: &Model, q: &[f64], frame: FrameId) -> Result<Transform, FkError> {
    let f = model.frame(frame)?;
    let mut data = Data::new(model);
    forward_kinematics_chain(model, &mut data, q, f.joint)?;
    Ok(data.world_from_joint[f.joint.0] * f.placement)
}
