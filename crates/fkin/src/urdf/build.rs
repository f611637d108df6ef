//! A checked [`Document`] → [`Model`], through [`ModelBuilder`].

use super::document::{Document, JointKind};
use super::validate::Tree;
use crate::math::Transform;
use crate::model::{JointSpec, JointType, Limits, MimicSpec, Model, ModelBuilder, ModelError};

/// How to build a model from a URDF document.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ModelOptions {
    /// Adds a floating joint of this name (7 values `x y z qx qy qz qw`,
    /// first in `q`) between a new root link `universe` and the URDF's root
    /// link, for legged and flying robots (Pinocchio's free-flyer root).
    pub floating_base: Option<String>,
}

impl ModelOptions {
    /// Options with a floating base joint named `root_joint`.
    pub fn floating() -> Self {
        ModelOptions {
            floating_base: Some("root_joint".to_string()),
        }
    }
}

/// The link that carries a floating base.
pub const FLOATING_BASE_ROOT: &str = "universe";

/// Builds the model of a checked document.
///
/// Joints are added depth-first from the root (Pinocchio's order); the
/// configuration order is the file order of the movable, non-mimic joints,
/// after the floating base.
///
/// # Errors
/// [`ModelError`] when the floating base's names clash with the robot's.
pub fn build_model(
    doc: &Document,
    tree: &Tree,
    options: &ModelOptions,
) -> Result<Model, ModelError> {
    let root = &doc.links[tree.root].name;
    let mut order = Vec::new();
    let (mut b, root_body) = match &options.floating_base {
        Some(joint) => {
            let mut b = ModelBuilder::new(&doc.name, FLOATING_BASE_ROOT);
            let spec = JointSpec::new(joint.clone(), JointType::Floating, Transform::IDENTITY);
            let body = b.add_body(b.root(), spec, root.clone())?;
            order.push(joint.clone());
            (b, body)
        }
        None => {
            let b = ModelBuilder::new(&doc.name, root.clone());
            let r = b.root();
            (b, r)
        }
    };
    let mut body_of = vec![root_body; doc.links.len()];
    for &l in tree.depth_first.iter().skip(1) {
        let Some(ji) = tree.parent_joint[l] else {
            continue;
        };
        let j = &doc.joints[ji];
        let axis = j.axis;
        let joint_type = match j.kind {
            JointKind::Revolute => JointType::Revolute { axis },
            JointKind::Continuous => JointType::Continuous { axis },
            JointKind::Prismatic => JointType::Prismatic { axis },
            JointKind::Fixed => JointType::Fixed,
            JointKind::Floating => JointType::Floating,
            JointKind::Planar => JointType::Planar { normal: axis },
        };
        let mut spec = JointSpec::new(j.name.clone(), joint_type, j.origin.to_transform());
        // Position limits bind revolute and prismatic joints only; lower >
        // upper means "no limit" (validation warns). Elsewhere only effort
        // and velocity are kept, so the builder never rejects what
        // validation accepted.
        let bounded = matches!(j.kind, JointKind::Revolute | JointKind::Prismatic);
        spec.limits = j.limit.map(|l| {
            let (lower, upper) = if bounded && l.lower <= l.upper {
                (l.lower, l.upper)
            } else {
                (f64::NEG_INFINITY, f64::INFINITY)
            };
            Limits {
                lower,
                upper,
                effort: l.effort,
                velocity: l.velocity,
            }
        });
        spec.mimic = j
            .mimic
            .as_ref()
            .filter(|_| j.kind.is_movable())
            .map(|m| MimicSpec {
                master: m.joint.clone(),
                multiplier: m.multiplier,
                offset: m.offset,
            });
        body_of[l] = b.add_body(
            body_of[tree.joint_links[ji].0],
            spec,
            doc.links[l].name.clone(),
        )?;
    }
    order.extend(
        doc.joints
            .iter()
            .filter(|j| j.kind.is_movable() && j.mimic.is_none())
            .map(|j| j.name.clone()),
    );
    b.set_variable_order(order);
    b.compile()
}
