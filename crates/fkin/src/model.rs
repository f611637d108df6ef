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

use std::collections::HashMap;

use crate::kernel;
use crate::math::{self, Quaternion, Rotation, Transform, Vec3};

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
    /// normalised on use; the caller's values are never changed).
    Floating,
}

impl JointType {
    /// Number of configuration values this joint takes (before mimic).
    pub fn nq(&self) -> usize {
        match self {
            JointType::Fixed => 0,
            JointType::Planar { .. } => 3,
            JointType::Floating => 7,
            _ => 1,
        }
    }

    /// The URDF name of the joint type (`helical` is fkin's own).
    pub fn urdf_name(&self) -> &'static str {
        match self {
            JointType::Fixed => "fixed",
            JointType::Revolute { .. } => "revolute",
            JointType::Continuous { .. } => "continuous",
            JointType::Prismatic { .. } => "prismatic",
            JointType::Helical { .. } => "helical",
            JointType::Planar { .. } => "planar",
            JointType::Floating => "floating",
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
            JointType::Fixed | JointType::Floating => None,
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

/// How one joint's motion is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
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
    /// `x y z qx qy qz qw`.
    Floating,
}

/// Where a joint's value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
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

/// A compiled joint.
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
    /// The placement and post transform as the user gave them.
    pub fn spec_placement_post(&self) -> (Transform, Transform) {
        (self.spec_placement, self.spec_post)
    }
}

/// What a configuration value means, for units and display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
    /// `lower > upper`, or a NaN limit.
    #[error("joint '{joint}': {}", if lower.is_nan() || upper.is_nan() {
        format!("limits [{lower}, {upper}]: NaN is not a number; give finite limits")
    } else {
        format!("lower limit {lower} is above upper limit {upper}")
    })]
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
    #[error("joint value {index} ('{name}') is not finite")]
    NonFinite {
        /// Index into `q`.
        index: usize,
        /// Variable name.
        name: String,
    },
    /// A floating joint's quaternion has zero norm.
    #[error("floating joint '{0}': the quaternion (qx qy qz qw) has zero length")]
    ZeroQuaternion(String),
    /// The [`Data`] was made for another model.
    #[error("the Data was created for a different model")]
    DataMismatch,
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
        compile(self)
    }
}

fn check_transform(t: &Transform, name: &str, what: &'static str) -> Result<(), ModelError> {
    let finite = t.to_matrix().iter().flatten().all(|v| v.is_finite());
    if !finite || Transform::from_matrix(&t.to_matrix()).is_err() {
        return Err(ModelError::BadTransform {
            name: name.to_string(),
            what,
        });
    }
    Ok(())
}

/// The shortest rotation taking z onto the unit vector `n`.
fn rotation_z_to(n: Vec3) -> Rotation {
    let z = [0.0, 0.0, 1.0];
    let c = math::dot(z, n);
    if c > 1.0 - 1e-15 {
        return Rotation::IDENTITY;
    }
    if c < -1.0 + 1e-15 {
        return Rotation::rot_x(std::f64::consts::PI);
    }
    let axis = math::cross(z, n);
    let s = math::norm(axis);
    Rotation::from_axis_angle(math::scale(axis, 1.0 / s), s.atan2(c))
}

fn compile(b: &ModelBuilder) -> Result<Model, ModelError> {
    let mut seen_links: HashMap<&str, ()> = HashMap::new();
    let mut seen_joints: HashMap<&str, ()> = HashMap::new();
    for body in &b.bodies {
        if seen_links.insert(body.name.as_str(), ()).is_some() {
            return Err(ModelError::DuplicateLink(body.name.clone()));
        }
        if let Some((_, j)) = &body.parent {
            if seen_joints.insert(j.name.as_str(), ()).is_some() {
                return Err(ModelError::DuplicateJoint(j.name.clone()));
            }
        }
    }

    // Per-body joint specs, validated.
    let specs: Vec<Option<&JointSpec>> = b
        .bodies
        .iter()
        .map(|n| n.parent.as_ref().map(|(_, j)| j))
        .collect();
    for j in specs.iter().flatten() {
        check_transform(&j.placement, &j.name, "origin")?;
        check_transform(&j.post, &j.name, "post")?;
        if let Some(axis) = j.joint_type.axis() {
            if math::normalize(axis).is_none() {
                return Err(ModelError::BadAxis {
                    joint: j.name.clone(),
                    axis,
                });
            }
        }
        if let JointType::Helical { pitch, .. } = j.joint_type {
            if !pitch.is_finite() {
                return Err(ModelError::BadTransform {
                    name: j.name.clone(),
                    what: "pitch",
                });
            }
        }
        if let Some(l) = j.limits {
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(ModelError::BadLimits {
                    joint: j.name.clone(),
                    lower: l.lower,
                    upper: l.upper,
                });
            }
        }
    }
    for f in &b.frames {
        check_transform(&f.placement, &f.name, "frame placement")?;
    }

    // Moving joints in body order (parents come first by construction).
    let mut joints: Vec<Joint> = vec![Joint {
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
    }];
    // For each body: (moving joint it rides on, joint_from_body).
    let mut body_at: Vec<(JointId, Transform)> = Vec::with_capacity(b.bodies.len());
    let mut frames: Vec<Frame> = Vec::new();
    let mut joint_of_name: HashMap<String, usize> = HashMap::new();
    let mut spec_of_joint: Vec<Option<&JointSpec>> = vec![None];

    for (bi, body) in b.bodies.iter().enumerate() {
        let Some((parent, spec)) = &body.parent else {
            body_at.push((JointId(0), Transform::IDENTITY));
            frames.push(Frame::new(
                &body.name,
                FrameKind::Link,
                JointId(0),
                Transform::IDENTITY,
            ));
            continue;
        };
        if parent.0 >= bi {
            return Err(ModelError::UnknownBody(parent.0));
        }
        let (pj, p_from_body) = body_at[parent.0];
        let placement = p_from_body * spec.placement;
        if spec.joint_type == JointType::Fixed {
            let at = placement * spec.post;
            body_at.push((pj, at));
            frames.push(Frame::new(&spec.name, FrameKind::FixedJoint, pj, at));
            frames.push(Frame::new(&body.name, FrameKind::Link, pj, at));
            continue;
        }
        let id = joints.len();
        let (motion, placement, post, sign) = specialise(&spec.joint_type, placement, spec.post);
        let limits = match spec.joint_type {
            JointType::Continuous { .. } | JointType::Planar { .. } | JointType::Floating => {
                spec.limits.map(|l| Limits {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    ..l
                })
            }
            _ => spec.limits,
        }
        .unwrap_or(Limits::UNBOUNDED);
        joints.push(Joint {
            name: spec.name.clone(),
            parent: pj,
            joint_type: spec.joint_type,
            motion,
            source: Source::Scalar {
                index: 0,
                scale: sign,
                offset: 0.0,
            },
            has_placement: !placement.is_identity(),
            has_post: !post.is_identity(),
            placement,
            post,
            limits,
            mimic: None,
            spec_placement: spec.placement,
            spec_post: spec.post,
        });
        joint_of_name.insert(spec.name.clone(), id);
        spec_of_joint.push(Some(spec));
        body_at.push((JointId(id), Transform::IDENTITY));
        if b.joint_frames {
            frames.push(Frame::new(
                &spec.name,
                FrameKind::Joint,
                JointId(id),
                Transform::IDENTITY,
            ));
        }
        frames.push(Frame::new(
            &body.name,
            FrameKind::Link,
            JointId(id),
            Transform::IDENTITY,
        ));
    }
    for f in &b.frames {
        let (j, at) = body_at[f.body.0];
        frames.push(Frame::new(&f.name, f.kind, j, at * f.placement));
    }

    // Mimic: resolve each mimic joint to a free joint, composing chains.
    let n = joints.len();
    let mut master: Vec<Option<(usize, f64, f64)>> = vec![None; n];
    for (id, spec) in spec_of_joint.iter().enumerate() {
        let Some(spec) = spec else { continue };
        let Some(m) = &spec.mimic else { continue };
        if !m.multiplier.is_finite() || !m.offset.is_finite() {
            return Err(ModelError::BadMimic(spec.name.clone()));
        }
        if spec.joint_type.nq() != 1 {
            return Err(ModelError::MimicNotScalar {
                joint: spec.name.clone(),
                other: spec.name.clone(),
                kind: spec.joint_type.urdf_name(),
            });
        }
        let Some(&mid) = joint_of_name.get(&m.master) else {
            // A fixed joint is no valid master either.
            return Err(ModelError::UnknownMimicMaster {
                joint: spec.name.clone(),
                master: m.master.clone(),
            });
        };
        let mt = joints[mid].joint_type;
        if mt.nq() != 1 {
            return Err(ModelError::MimicNotScalar {
                joint: spec.name.clone(),
                other: m.master.clone(),
                kind: mt.urdf_name(),
            });
        }
        master[id] = Some((mid, m.multiplier, m.offset));
        joints[id].mimic = Some((JointId(mid), m.multiplier, m.offset));
    }
    // root[id] = (free joint, a, b) with value(id) = a · value(free) + b.
    // Each joint is resolved once and reused by the joints that follow it,
    // so a chain of 10^4 mimic joints stays linear.
    let mut root: Vec<Option<(usize, f64, f64)>> = vec![None; n];
    let mut on_walk = vec![false; n];
    for start in 1..n {
        let mut walk: Vec<usize> = Vec::new();
        let mut cur = start;
        while root[cur].is_none() {
            let Some((m, _, _)) = master[cur] else {
                root[cur] = Some((cur, 1.0, 0.0));
                break;
            };
            if std::mem::replace(&mut on_walk[cur], true) {
                let from = walk.iter().position(|&k| k == cur).unwrap_or(0);
                let mut names: Vec<String> = walk[from..]
                    .iter()
                    .map(|&k| joints[k].name.clone())
                    .collect();
                names.push(joints[cur].name.clone());
                return Err(ModelError::MimicCycle(names));
            }
            walk.push(cur);
            cur = m;
        }
        // value(k) = mul · value(m) + off = mul · (a · value(free) + c) + off.
        for &k in walk.iter().rev() {
            if let (Some((m, mul, off)), None) = (master[k], root[k]) {
                if let Some((free, a, c)) = root[m] {
                    root[k] = Some((free, mul * a, mul * c + off));
                }
            }
        }
    }

    // Free variables, in the requested order.
    let free: Vec<usize> = (1..n).filter(|&i| master[i].is_none()).collect();
    let order: Vec<usize> = match &b.variable_order {
        None => free.clone(),
        Some(names) => {
            let mut out = Vec::with_capacity(names.len());
            // Membership by flag, not by search: orders of 10^5 joints stay linear.
            let mut listed = vec![false; n];
            for nm in names {
                match joint_of_name.get(nm) {
                    Some(&id) if master[id].is_none() => {
                        if std::mem::replace(&mut listed[id], true) {
                            return Err(ModelError::BadVariableOrder(format!(
                                "'{nm}' is listed twice"
                            )));
                        }
                        out.push(id)
                    }
                    Some(_) => {
                        return Err(ModelError::BadVariableOrder(format!(
                            "'{nm}' is a mimic joint, not a free variable"
                        )))
                    }
                    None => {
                        return Err(ModelError::BadVariableOrder(format!(
                            "'{nm}' is not a moving joint"
                        )))
                    }
                }
            }
            if out.len() != free.len() {
                let missing: Vec<&str> = free
                    .iter()
                    .filter(|&&i| !listed[i])
                    .map(|&i| joints[i].name.as_str())
                    .collect();
                return Err(ModelError::BadVariableOrder(format!(
                    "joints missing from the order: {}",
                    missing.join(", ")
                )));
            }
            out
        }
    };
    let mut start_of: Vec<usize> = vec![usize::MAX; n];
    let mut variables = Vec::new();
    for &id in &order {
        start_of[id] = variables.len();
        let j = &joints[id];
        let l = j.limits;
        let var = |name: String, kind, lower, upper| Variable {
            name,
            joint: JointId(id),
            kind,
            lower,
            upper,
        };
        let inf = f64::INFINITY;
        match j.joint_type {
            JointType::Planar { .. } => {
                variables.push(var(
                    format!("{}.x", j.name),
                    VariableKind::Length,
                    -inf,
                    inf,
                ));
                variables.push(var(
                    format!("{}.y", j.name),
                    VariableKind::Length,
                    -inf,
                    inf,
                ));
                variables.push(var(
                    format!("{}.theta", j.name),
                    VariableKind::Angle,
                    -inf,
                    inf,
                ));
            }
            JointType::Floating => {
                for c in ["x", "y", "z"] {
                    variables.push(var(
                        format!("{}.{c}", j.name),
                        VariableKind::Length,
                        -inf,
                        inf,
                    ));
                }
                for c in ["qx", "qy", "qz", "qw"] {
                    variables.push(var(
                        format!("{}.{c}", j.name),
                        VariableKind::Quaternion,
                        -1.0,
                        1.0,
                    ));
                }
            }
            JointType::Prismatic { .. } => {
                variables.push(var(j.name.clone(), VariableKind::Length, l.lower, l.upper))
            }
            _ => variables.push(var(j.name.clone(), VariableKind::Angle, l.lower, l.upper)),
        }
    }
    for id in 1..n {
        let Some((free_id, a, c)) = root[id] else {
            continue;
        };
        let sign = match joints[id].source {
            Source::Scalar { scale, .. } => scale,
            _ => 1.0,
        };
        joints[id].source = match joints[id].joint_type {
            JointType::Planar { .. } | JointType::Floating => Source::Block {
                start: start_of[id],
            },
            _ => Source::Scalar {
                index: start_of[free_id],
                scale: sign * a,
                offset: sign * c,
            },
        };
    }

    let parents = joints.iter().map(|j| j.parent.0).collect();
    let hot = joints.iter().map(hot_joint).collect();
    // A fixed joint's frame and its child link's frame are the same pose:
    // compute it once and copy it for the second.
    let mut first_of: HashMap<(usize, [u64; 12]), usize> = HashMap::new();
    let hot_frames = frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let m = kernel::M34::from_transform(&f.placement);
            let key = (
                f.joint.0,
                m.0.map(|row| row.map(f64::to_bits))
                    .concat()
                    .try_into()
                    .unwrap_or([0; 12]),
            );
            let copy_of = match first_of.get(&key) {
                Some(&k) if !f.identity => Some(k),
                _ => {
                    first_of.insert(key, i);
                    None
                }
            };
            kernel::HotFrame {
                joint: f.joint.0,
                placement: (!f.identity).then_some(m),
                copy_of,
            }
        })
        .collect();
    let floating = joints
        .iter()
        .enumerate()
        .filter_map(|(i, j)| match (j.motion, j.source) {
            (Motion::Floating, Source::Block { start }) => Some((start, i)),
            _ => None,
        })
        .collect();
    Ok(Model {
        name: b.name.clone(),
        joints,
        frames,
        variables,
        parents,
        hot,
        hot_frames,
        floating,
    })
}

fn hot_joint(j: &Joint) -> kernel::HotJoint {
    use kernel::{Kind, Shape};
    let kind = match j.motion {
        Motion::RevoluteX => Kind::RotX,
        Motion::RevoluteY => Kind::RotY,
        Motion::RevoluteZ | Motion::Universe => Kind::RotZ,
        Motion::Revolute(a) => Kind::Rot(a),
        Motion::PrismaticX => Kind::TransX,
        Motion::PrismaticY => Kind::TransY,
        Motion::PrismaticZ => Kind::TransZ,
        Motion::Prismatic(a) => Kind::Trans(a),
        Motion::Helical(a, p) => Kind::Helical(a, p),
        Motion::Planar => Kind::Planar,
        Motion::Floating => Kind::Floating,
    };
    let shape = match (j.has_placement, j.has_post) {
        (false, false) => Shape::Bare,
        (true, false) => Shape::Pre,
        (false, true) => Shape::Post,
        (true, true) => Shape::Both,
    };
    let (index, scale, offset) = match j.source {
        Source::Scalar {
            index,
            scale,
            offset,
        } => (index, scale, offset),
        Source::Block { start } => (start, 0.0, 0.0),
        // The universe: a zero rotation that is never evaluated.
        Source::None => (0, 0.0, 0.0),
    };
    kernel::HotJoint {
        parent: j.parent.0,
        kind,
        shape,
        index,
        scale,
        offset,
        a: kernel::M34::from_transform(&j.placement),
        b: kernel::M34::from_transform(&j.post),
    }
}

/// Picks the fastest motion for a joint type, folding any frame change
/// needed into the placement and post transforms. Returns the sign applied
/// to the joint value (−1 for axes along −X, −Y or −Z).
fn specialise(
    t: &JointType,
    placement: Transform,
    post: Transform,
) -> (Motion, Transform, Transform, f64) {
    let unit = |a: Vec3| math::normalize(a).unwrap_or([0.0, 0.0, 1.0]);
    let aligned = |a: Vec3| -> Option<(usize, f64)> {
        let a = unit(a);
        (0..3).find_map(|k| {
            let others = (0..3).filter(|&i| i != k).all(|i| a[i].abs() < 1e-12);
            if others && (a[k].abs() - 1.0).abs() < 1e-12 {
                Some((k, a[k].signum()))
            } else {
                None
            }
        })
    };
    match *t {
        JointType::Revolute { axis } | JointType::Continuous { axis } => match aligned(axis) {
            Some((0, s)) => (Motion::RevoluteX, placement, post, s),
            Some((1, s)) => (Motion::RevoluteY, placement, post, s),
            Some((_, s)) => (Motion::RevoluteZ, placement, post, s),
            None => (Motion::Revolute(unit(axis)), placement, post, 1.0),
        },
        JointType::Prismatic { axis } => match aligned(axis) {
            Some((0, s)) => (Motion::PrismaticX, placement, post, s),
            Some((1, s)) => (Motion::PrismaticY, placement, post, s),
            Some((_, s)) => (Motion::PrismaticZ, placement, post, s),
            None => (Motion::Prismatic(unit(axis)), placement, post, 1.0),
        },
        JointType::Helical { axis, pitch } => {
            (Motion::Helical(unit(axis), pitch), placement, post, 1.0)
        }
        JointType::Planar { normal } => {
            let p = Transform::from_rotation(rotation_z_to(unit(normal)));
            (Motion::Planar, placement * p, p.inverse() * post, 1.0)
        }
        JointType::Floating => (Motion::Floating, placement, post, 1.0),
        JointType::Fixed => (Motion::Universe, placement, post, 1.0),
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
    /// `(first q index, joint)` of each floating joint, checked before the loop.
    floating: Vec<(usize, usize)>,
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

    /// The frame with this name. Where a link and a joint share a name the
    /// link wins; use [`Model::frame_id_of_kind`] to choose.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        let rank = |k: FrameKind| match k {
            FrameKind::Link => 0,
            FrameKind::Tool => 1,
            FrameKind::Joint => 2,
            FrameKind::FixedJoint => 3,
        };
        self.frames
            .iter()
            .enumerate()
            .filter(|(_, f)| f.name == name)
            .min_by_key(|(_, f)| rank(f.kind))
            .map(|(i, _)| FrameId(i))
    }

    /// The frame with this name and kind.
    pub fn frame_id_of_kind(&self, name: &str, kind: FrameKind) -> Option<FrameId> {
        self.frames
            .iter()
            .position(|f| f.name == name && f.kind == kind)
            .map(FrameId)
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
    /// A message naming the first unknown variable.
    pub fn configuration_from_names<'a>(
        &self,
        base: &[f64],
        values: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Vec<f64>, String> {
        let mut q = base.to_vec();
        for (name, v) in values {
            match self.variable_index(name) {
                Some(i) => q[i] = v,
                None => {
                    let hint = match self.joint_id(name) {
                        Some(j) if self.joints[j.0].mimic.is_some() => {
                            " (it is a mimic joint: set its master instead)".to_string()
                        }
                        Some(j) if self.joints[j.0].joint_type == JointType::Fixed => {
                            " (it is fixed)".to_string()
                        }
                        _ => {
                            let names: Vec<&str> =
                                self.variables.iter().map(|v| v.name.as_str()).collect();
                            format!("; variables are: {}", names.join(", "))
                        }
                    };
                    return Err(format!("unknown joint variable '{name}'{hint}"));
                }
            }
        }
        Ok(q)
    }

    /// The values of `q` outside their limits.
    pub fn limit_violations(&self, q: &[f64]) -> Vec<LimitViolation> {
        self.variables
            .iter()
            .zip(q)
            .enumerate()
            .filter(|(_, (v, &x))| x < v.lower - 1e-12 || x > v.upper + 1e-12)
            .map(|(i, (v, &x))| LimitViolation {
                index: i,
                name: v.name.clone(),
                value: x,
                lower: v.lower,
                upper: v.upper,
            })
            .collect()
    }

    /// The world direction of joint `j`'s motion axis and a point on it, from
    /// `data.world_from_joint` (one-valued joints only; `None` otherwise).
    /// The joint value drives the motion with the factor of its [`Source`]
    /// (−1 for axes given as −X, −Y or −Z, the multiplier for mimic joints).
    pub fn joint_axis_in_world(&self, data: &Data, j: JointId) -> Option<(Vec3, Vec3)> {
        let joint = self.joints.get(j.0)?;
        let world = data.world_from_joint.get(j.0)?;
        let motion_frame = if joint.has_post {
            *world * joint.post.inverse()
        } else {
            *world
        };
        let axis = match joint.motion {
            Motion::RevoluteX | Motion::PrismaticX => motion_frame.rotation.column(0),
            Motion::RevoluteY | Motion::PrismaticY => motion_frame.rotation.column(1),
            Motion::RevoluteZ | Motion::PrismaticZ => motion_frame.rotation.column(2),
            Motion::Revolute(a) | Motion::Prismatic(a) | Motion::Helical(a, _) => {
                motion_frame.rotation.apply(a)
            }
            _ => return None,
        };
        Some((axis, motion_frame.translation))
    }

    /// The chain of moving joints from the universe to `j` (excluded universe), root first.
    pub fn support(&self, j: JointId) -> Vec<JointId> {
        let mut out = Vec::new();
        let mut cur = j.0;
        while cur != 0 {
            out.push(JointId(cur));
            cur = self.parents[cur];
        }
        out.reverse();
        out
    }
}

/// Results and buffers of forward kinematics for one model, owned by one thread.
#[derive(Clone, Debug)]
pub struct Data {
    /// World pose of each joint frame (index 0: the universe, identity).
    /// Filled by [`forward_kinematics`].
    pub world_from_joint: Vec<Transform>,
    /// World pose of each frame of [`Model::frames`]. Filled by [`update_frames`].
    pub world_from_frame: Vec<Transform>,
    scratch: kernel::Scratch,
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        Data {
            world_from_joint: vec![Transform::IDENTITY; model.joints.len()],
            world_from_frame: vec![Transform::IDENTITY; model.frames.len()],
            scratch: kernel::Scratch::new(model.joints.len()),
        }
    }

    /// The world pose of a frame, as filled by the last [`update_frames`].
    pub fn frame(&self, f: FrameId) -> &Transform {
        &self.world_from_frame[f.0]
    }
}

/// Checks `q` against the model: length, finiteness, quaternion norms.
fn check_q(model: &Model, data: &Data, q: &[f64]) -> Result<(), FkError> {
    if data.world_from_joint.len() != model.joints.len()
        || data.world_from_frame.len() != model.frames.len()
    {
        return Err(FkError::DataMismatch);
    }
    if q.len() != model.variables.len() {
        return Err(FkError::ConfigurationLength {
            expected: model.variables.len(),
            got: q.len(),
        });
    }
    if let Some(i) = q.iter().position(|v| !v.is_finite()) {
        return Err(FkError::NonFinite {
            index: i,
            name: model.variables[i].name.clone(),
        });
    }
    Ok(())
}

/// Fills `data.world_from_joint` for configuration `q`. Allocates nothing.
///
/// # Errors
/// [`FkError`] when `q` has the wrong length or non-finite values, a
/// floating joint's quaternion is zero, or `data` belongs to another model.
///
/// ```
/// let model = fkin::robots::by_name("puma560").unwrap();
/// let mut data = fkin::Data::new(&model);
/// fkin::forward_kinematics(&model, &mut data, &[0.0; 6]).unwrap();
/// ```
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<(), FkError> {
    check_q(model, data, q)?;
    for &(start, j) in &model.floating {
        let n2: f64 = q[start + 3..start + 7].iter().map(|v| v * v).sum();
        if !(n2.sqrt() > 1e-12) {
            return Err(FkError::ZeroQuaternion(model.joints[j].name.clone()));
        }
    }
    kernel::run(&model.hot, q, &mut data.scratch, &mut data.world_from_joint);
    Ok(())
}

/// Fills `data.world_from_joint` for joint `joint` and its ancestors (its
/// support) only, as one frame's pose or Jacobian needs; other entries keep
/// their previous values. Allocates nothing.
///
/// # Errors
/// As [`forward_kinematics`]; a joint id beyond the model is
/// [`FkError::DataMismatch`].
pub fn forward_kinematics_chain(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    joint: JointId,
) -> Result<(), FkError> {
    check_q(model, data, q)?;
    if joint.0 >= model.joints.len() {
        return Err(FkError::DataMismatch);
    }
    for &(start, j) in &model.floating {
        let n2: f64 = q[start + 3..start + 7].iter().map(|v| v * v).sum();
        if !(n2.sqrt() > 1e-12) {
            return Err(FkError::ZeroQuaternion(model.joints[j].name.clone()));
        }
    }
    kernel::run_chain(
        &model.hot,
        q,
        &mut data.scratch,
        &mut data.world_from_joint,
        joint.0,
    );
    Ok(())
}

/// The reference evaluator: the same kinematics as [`forward_kinematics_frames`],
/// one plain transform product at a time. Kept as the oracle the fast loop
/// is tested against.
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
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let scalar = |src: Source| match src {
            Source::Scalar {
                index,
                scale,
                offset,
            } => scale * q[index] + offset,
            _ => 0.0,
        };
        let motion = match j.motion {
            Motion::RevoluteX => Transform::rot_x(scalar(j.source)),
            Motion::RevoluteY => Transform::rot_y(scalar(j.source)),
            Motion::RevoluteZ => Transform::rot_z(scalar(j.source)),
            Motion::Revolute(axis) => {
                Transform::from_rotation(Rotation::from_axis_angle(axis, scalar(j.source)))
            }
            Motion::PrismaticX => Transform::trans_x(scalar(j.source)),
            Motion::PrismaticY => Transform::trans_y(scalar(j.source)),
            Motion::PrismaticZ => Transform::trans_z(scalar(j.source)),
            Motion::Prismatic(axis) => {
                Transform::from_translation(math::scale(axis, scalar(j.source)))
            }
            Motion::Helical(axis, pitch) => {
                let v = scalar(j.source);
                Transform::new(
                    Rotation::from_axis_angle(axis, v),
                    math::scale(axis, pitch * v),
                )
            }
            Motion::Planar => {
                let Source::Block { start } = j.source else {
                    continue;
                };
                Transform::trans_x(q[start])
                    * Transform::trans_y(q[start + 1])
                    * Transform::rot_z(q[start + 2])
            }
            Motion::Floating => {
                let Source::Block { start } = j.source else {
                    continue;
                };
                let quat = Quaternion {
                    w: q[start + 6],
                    x: q[start + 3],
                    y: q[start + 4],
                    z: q[start + 5],
                };
                let Some(unit) = quat.normalized() else {
                    return Err(FkError::ZeroQuaternion(j.name.clone()));
                };
                Transform::new(unit.to_rotation(), [q[start], q[start + 1], q[start + 2]])
            }
            Motion::Universe => Transform::IDENTITY,
        };
        world[i] = world[j.parent.0] * j.placement * motion * j.post;
    }
    for (out, f) in data.world_from_frame.iter_mut().zip(&model.frames) {
        *out = world[f.joint.0] * f.placement;
    }
    Ok(())
}

/// Fills `data.world_from_frame` from the joint poses of the last
/// [`forward_kinematics`] call.
pub fn update_frames(model: &Model, data: &mut Data) {
    kernel::frames(
        &model.hot_frames,
        &data.scratch,
        &data.world_from_joint,
        &mut data.world_from_frame,
    );
}

/// [`forward_kinematics`] then [`update_frames`]: the pose of every frame.
///
/// # Errors
/// As [`forward_kinematics`].
pub fn forward_kinematics_frames(model: &Model, data: &mut Data, q: &[f64]) -> Result<(), FkError> {
    forward_kinematics(model, data, q)?;
    update_frames(model, data);
    Ok(())
}

/// The world pose of one frame (allocates a [`Data`]; for repeated calls
/// keep a `Data` and use [`forward_kinematics_frames`]).
///
/// # Errors
/// As [`forward_kinematics`].
pub fn frame_pose(model: &Model, q: &[f64], frame: FrameId) -> Result<Transform, FkError> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q)?;
    let f = &model.frames[frame.0];
    Ok(data.world_from_joint[f.joint.0] * f.placement)
}
