//! The parsed URDF document: every element of the format, with the byte
//! offset of each element in the source (turned into line:column only when
//! an error or warning is reported).

use crate::math::{Transform, Vec3};

/// A URDF `<origin xyz rpy>`: translation, then roll-pitch-yaw (fixed axes
/// X, Y, Z). Both default to zero.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Origin {
    /// Translation in metres.
    pub xyz: Vec3,
    /// Roll, pitch, yaw in radians.
    pub rpy: Vec3,
}

impl Origin {
    /// The rigid transform `parent_from_child` this origin stands for.
    pub fn to_transform(&self) -> Transform {
        Transform::from_xyz_rpy(self.xyz, self.rpy)
    }

    /// The origin of a rigid transform (rpy from its rotation).
    pub fn from_transform(t: &Transform) -> Self {
        Origin {
            xyz: t.translation,
            rpy: t.rotation.to_rpy(),
        }
    }

    /// Whether both parts are zero.
    pub fn is_zero(&self) -> bool {
        self.xyz == [0.0; 3] && self.rpy == [0.0; 3]
    }
}

/// A whole robot description.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Document {
    /// `<robot name>`.
    pub name: String,
    /// Links in file order.
    pub links: Vec<Link>,
    /// Joints in file order.
    pub joints: Vec<Joint>,
    /// Robot-level `<material>` definitions in file order.
    pub materials: Vec<Material>,
    /// Byte offset of `<robot>`.
    pub offset: usize,
}

impl Document {
    /// The index of the link with this name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The index of the joint with this name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }
}

/// A `<link>`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Link {
    /// Unique link name.
    pub name: String,
    /// Mass properties, if given.
    pub inertial: Option<Inertial>,
    /// Visual elements, in order.
    pub visuals: Vec<Visual>,
    /// Collision elements, in order.
    pub collisions: Vec<Collision>,
    /// Byte offset of `<link>`.
    pub offset: usize,
}

/// `<inertial>`: mass and rotational inertia about the centre of mass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertial {
    /// Pose of the centre-of-mass frame in the link frame.
    pub origin: Origin,
    /// Mass in kg.
    pub mass: f64,
    /// `ixx ixy ixz iyy iyz izz` in kg·m².
    pub inertia: Inertia,
    /// Byte offset of `<inertial>`.
    pub offset: usize,
}

/// The six independent entries of a symmetric inertia matrix.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertia {
    /// I_xx.
    pub ixx: f64,
    /// I_xy.
    pub ixy: f64,
    /// I_xz.
    pub ixz: f64,
    /// I_yy.
    pub iyy: f64,
    /// I_yz.
    pub iyz: f64,
    /// I_zz.
    pub izz: f64,
}

/// `<visual>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// Optional `name` attribute.
    pub name: Option<String>,
    /// Pose of the geometry in the link frame.
    pub origin: Origin,
    /// The shape.
    pub geometry: Geometry,
    /// Material: a reference by name or an inline definition.
    pub material: Option<Material>,
    /// Byte offset of `<visual>`.
    pub offset: usize,
}

/// `<collision>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// Optional `name` attribute.
    pub name: Option<String>,
    /// Pose of the geometry in the link frame.
    pub origin: Origin,
    /// The shape.
    pub geometry: Geometry,
    /// Byte offset of `<collision>`.
    pub offset: usize,
}

/// A `<geometry>` shape.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// `<box size="x y z">`.
    Box {
        /// Side lengths in metres.
        size: Vec3,
    },
    /// `<cylinder radius length>` along the local z axis.
    Cylinder {
        /// Radius in metres.
        radius: f64,
        /// Length in metres.
        length: f64,
    },
    /// `<sphere radius>`.
    Sphere {
        /// Radius in metres.
        radius: f64,
    },
    /// `<mesh filename scale>`.
    Mesh {
        /// The URI as written (`package://`, `file://` or a path).
        filename: String,
        /// Per-axis scale, when given.
        scale: Option<Vec3>,
        /// Byte offset of `<mesh>`.
        offset: usize,
    },
}

/// A `<material>`: robot-level definition, or inside a visual.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Material {
    /// Material name (may be empty inside a visual).
    pub name: String,
    /// `<color rgba>`.
    pub color: Option<[f64; 4]>,
    /// `<texture filename>`; `Some("")` for a `<texture/>` without a file.
    pub texture: Option<String>,
    /// Byte offset of `<material>`.
    pub offset: usize,
}

/// The six URDF joint types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the axis within limits.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis within limits.
    Prismatic,
    /// No motion.
    Fixed,
    /// Free motion (7 values `x y z qx qy qz qw`).
    Floating,
    /// Motion `(x, y, θ)` in the plane normal to the axis.
    Planar,
}

impl JointKind {
    /// Every kind, in the order `fkin check` counts them.
    pub const ALL: [JointKind; 6] = [
        JointKind::Revolute,
        JointKind::Continuous,
        JointKind::Prismatic,
        JointKind::Fixed,
        JointKind::Floating,
        JointKind::Planar,
    ];

    /// The `type` attribute value.
    pub fn as_str(&self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
            JointKind::Floating => "floating",
            JointKind::Planar => "planar",
        }
    }

    /// Parses a `type` attribute value.
    pub fn parse(s: &str) -> Option<Self> {
        JointKind::ALL.into_iter().find(|k| k.as_str() == s)
    }

    /// Whether the joint moves.
    pub fn is_movable(&self) -> bool {
        *self != JointKind::Fixed
    }
}

/// `<limit>`. URDF requires it for revolute and prismatic joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// Lower position limit (default 0).
    pub lower: f64,
    /// Upper position limit (default 0).
    pub upper: f64,
    /// Maximum effort, when given (the format requires it).
    pub effort: Option<f64>,
    /// Maximum velocity, when given (the format requires it).
    pub velocity: Option<f64>,
    /// Byte offset of `<limit>`.
    pub offset: usize,
}

/// `<dynamics damping friction>` (defaults 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dynamics {
    /// Viscous damping.
    pub damping: f64,
    /// Static friction.
    pub friction: f64,
}

/// `<mimic joint multiplier offset>`: `value = multiplier · value(joint) + offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The joint followed.
    pub joint: String,
    /// Default 1.
    pub multiplier: f64,
    /// Default 0.
    pub offset: f64,
    /// Byte offset of `<mimic>`.
    pub at: usize,
}

/// `<calibration rising falling>`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Calibration {
    /// Rising-edge reference position.
    pub rising: Option<f64>,
    /// Falling-edge reference position.
    pub falling: Option<f64>,
}

/// `<safety_controller>`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SafetyController {
    /// Default 0.
    pub soft_lower_limit: f64,
    /// Default 0.
    pub soft_upper_limit: f64,
    /// Default 0.
    pub k_position: f64,
    /// Required by the format.
    pub k_velocity: f64,
}

/// A `<joint>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Unique joint name.
    pub name: String,
    /// The joint type.
    pub kind: JointKind,
    /// Parent link frame → joint frame (before the motion).
    pub origin: Origin,
    /// Parent link name.
    pub parent: String,
    /// Child link name.
    pub child: String,
    /// Unit axis in the joint frame (default x); the plane normal for planar joints.
    pub axis: Vec3,
    /// Whether `<axis>` was written.
    pub axis_given: bool,
    /// `<limit>`.
    pub limit: Option<Limit>,
    /// `<dynamics>`.
    pub dynamics: Option<Dynamics>,
    /// `<mimic>`.
    pub mimic: Option<Mimic>,
    /// `<calibration>`.
    pub calibration: Option<Calibration>,
    /// `<safety_controller>`.
    pub safety_controller: Option<SafetyController>,
    /// Byte offset of `<joint>`.
    pub offset: usize,
    /// Byte offset of `<parent>`.
    pub parent_at: usize,
    /// Byte offset of `<child>`.
    pub child_at: usize,
    /// Byte offset of the `xyz` value of `<origin>`, where the translation
    /// is written (of `<origin>` without one, of `<joint>` without
    /// `<origin>`).
    pub origin_at: usize,
}

impl Joint {
    /// A joint with default origin, x axis and no optional elements.
    pub fn new(
        name: impl Into<String>,
        kind: JointKind,
        parent: impl Into<String>,
        child: impl Into<String>,
    ) -> Self {
        Joint {
            name: name.into(),
            kind,
            origin: Origin::default(),
            parent: parent.into(),
            child: child.into(),
            axis: [1.0, 0.0, 0.0],
            axis_given: false,
            limit: None,
            dynamics: None,
            mimic: None,
            calibration: None,
            safety_controller: None,
            offset: 0,
            parent_at: 0,
            child_at: 0,
            origin_at: 0,
        }
    }
}
