//! The calibrated robot as its own URDF: the input file with the origins of
//! the calibrated chain's joints (and of the measured frame's fixed joint)
//! changed, every name, mesh, inertia and limit kept.
//!
//! The geometry: the calibrated product of exponentials, taken into the
//! robot's root frame (the fit's base, [`Chain::base`], is the measurement
//! frame's pose of the nominal chain's base), gives each joint of the chain its screw at
//! the home configuration. Each joint's child link is moved, at home, by
//! the least rotation that takes the joint's nominal axis onto the
//! calibrated one, about the point of the nominal axis nearest the link's
//! origin, onto the point of the calibrated axis nearest it (a prismatic
//! joint: the rotation of its direction, about the link's origin). The
//! joint's axis in its own frame, as written, is then the calibrated
//! axis, and its origin lies on it, so the chain's screws at home are the
//! calibrated ones; the measured frame is put at the calibrated home pose.
//! By the product-of-exponentials formula the URDF's pose of that frame is
//! then the calibrated one at every configuration (checked before the
//! text is returned). Links off the chain keep their origins, so they move
//! with the calibrated link they hang from.

use std::collections::HashMap;

use crate::math::{self, Rotation, Transform, Twist, Vec3};
use crate::poe::PoeChain;

use super::Chain;

/// Why the calibrated URDF could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibratedUrdfError {
    /// The input does not read as a URDF.
    #[error("{0}")]
    Urdf(String),
    /// A joint of the calibrated chain that is not in the file, or not a
    /// revolute, continuous or prismatic joint there.
    #[error("joint '{0}' of the calibrated chain is not a revolute, continuous or prismatic joint of the URDF")]
    Joint(String),
    /// The measured frame is not a link of the file.
    #[error("the measured frame '{0}' is not a link of the URDF")]
    Tip(String),
    /// The measured frame is a moving joint's child link: its pose and the
    /// joint's axis cannot both be the calibrated ones.
    #[error(
        "the measured frame '{tip}' is the child link of joint '{joint}': a URDF puts a joint's \
         axis through its child link's origin, so that link cannot take the calibrated tool pose \
         as well; measure a frame fixed after it (a tool frame)"
    )]
    TipOnJoint {
        /// The measured frame.
        tip: String,
        /// Its moving parent joint.
        joint: String,
    },
    /// The written file does not reproduce the calibrated chain.
    #[error("the calibrated URDF reproduces the calibrated chain only to {0:e} (m or rad)")]
    Check(f64),
}

/// The calibrated URDF and what changed in it.
#[derive(Clone, Debug, PartialEq)]
pub struct CalibratedUrdf {
    /// The file's text.
    pub text: String,
    /// The joints whose `<origin>` changed, in file order.
    pub changed: Vec<String>,
    /// The largest difference between its measured frame's pose and the
    /// calibrated chain's, over the configurations checked (m; rad for the
    /// rotation).
    pub residual: f64,
    /// The written file's default end effector ([`crate::end_effector`]):
    /// not always the measured frame, when the calibration moved it nearer
    /// its joint than a sibling frame that was as far.
    pub end_effector: String,
}

/// The URDF `text` (named `file`) with the geometry of `calibrated`, the
/// fit of `nominal` (the chain made from that URDF's model) to the link
/// `tip` (see the module docs).
///
/// # Errors
/// [`CalibratedUrdfError`].
pub fn calibrated_urdf(
    text: &str,
    file: &str,
    nominal: &Chain,
    calibrated: &Chain,
    tip: &str,
) -> Result<CalibratedUrdf, CalibratedUrdfError> {
    let urdf =
        crate::urdf::parse(text, file).map_err(|e| CalibratedUrdfError::Urdf(e.with_source()))?;
    let doc = &urdf.document;
    let tree = &urdf.tree;
    // The calibrated chain in the URDF's root frame: the fit's base is the
    // registration times the nominal base (a DH chain's table may start off
    // the root), so the root is the nominal base times the fit's inverse.
    let poe = calibrated.to_poe();
    let root_from_measured = nominal.base() * calibrated.base().inverse();
    let screws: Vec<Twist> = poe
        .space
        .iter()
        .map(|s| root_from_measured.act_twist(s))
        .collect();
    let home = root_from_measured * poe.home;
    let calibrated = PoeChain {
        space: screws.clone(),
        home,
        ..poe
    };
    // Every link's nominal pose at the zero configuration.
    let n = doc.links.len();
    let mut pose = vec![Transform::IDENTITY; n];
    for &l in &tree.depth_first {
        if let Some(j) = tree.parent_joint[l] {
            let p = tree.joint_links[j].0;
            pose[l] = pose[p] * doc.joints[j].origin.to_transform();
        }
    }
    let joint_index: HashMap<&str, usize> = doc
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    // The calibrated poses at home of the links that move.
    let mut moved: Vec<Option<Transform>> = vec![None; n];
    for (name, s) in calibrated.joint_names.iter().zip(&screws) {
        let bad = || CalibratedUrdfError::Joint(name.clone());
        let &j = joint_index.get(name.as_str()).ok_or_else(bad)?;
        let joint = &doc.joints[j];
        use crate::urdf::JointKind;
        let prismatic = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => false,
            JointKind::Prismatic => true,
            _ => return Err(bad()),
        };
        let c = tree.joint_links[j].1;
        let w = pose[c];
        let axis = math::normalize(joint.axis).ok_or_else(bad)?;
        let nominal = w.rotation.apply(axis);
        let (target, origin) = if prismatic {
            let d = math::normalize(s.linear).ok_or_else(bad)?;
            (d, w.translation)
        } else {
            let a = math::normalize(s.angular).ok_or_else(bad)?;
            // The calibrated axis's point nearest the origin, then the one
            // nearest the link's origin.
            let q0 = math::cross(a, s.linear);
            let along = math::dot(math::sub(w.translation, q0), a);
            (a, math::add(q0, math::scale(a, along)))
        };
        let turn = rotation_between(nominal, target);
        moved[c] = Some(Transform::new(turn * w.rotation, origin));
    }
    // The measured frame at the calibrated home pose.
    let t = doc
        .links
        .iter()
        .position(|l| l.name == tip)
        .ok_or_else(|| CalibratedUrdfError::Tip(tip.to_string()))?;
    if let Some(j) = tree.parent_joint[t] {
        if moved[t].is_some() {
            return Err(CalibratedUrdfError::TipOnJoint {
                tip: tip.to_string(),
                joint: doc.joints[j].name.clone(),
            });
        }
        moved[t] = Some(home);
    }
    // New origins, top-down: a moved link's joint takes it from its
    // parent's new pose; the others keep theirs.
    let mut new_pose = vec![Transform::IDENTITY; n];
    let mut origins: Vec<(usize, Transform)> = Vec::new();
    for &l in &tree.depth_first {
        let Some(j) = tree.parent_joint[l] else {
            continue;
        };
        let p = tree.joint_links[j].0;
        match moved[l] {
            Some(m) => {
                origins.push((j, new_pose[p].inverse() * m));
                new_pose[l] = m;
            }
            None => new_pose[l] = new_pose[p] * doc.joints[j].origin.to_transform(),
        }
    }
    origins.sort_by_key(|(j, _)| doc.joints[*j].offset);
    let written = rewrite_origins(text, doc, &origins)?;
    let (residual, end_effector) = check(&written, file, &calibrated, tip)?;
    if !(residual <= 1e-9) {
        return Err(CalibratedUrdfError::Check(residual));
    }
    Ok(CalibratedUrdf {
        text: written,
        changed: origins
            .iter()
            .map(|(j, _)| doc.joints[*j].name.clone())
            .collect(),
        residual,
        end_effector,
    })
}

/// The least rotation taking unit `a` to unit `b` (half a turn about an
/// axis normal to both when they are opposite).
fn rotation_between(a: Vec3, b: Vec3) -> Rotation {
    let axis = math::cross(a, b);
    let s = math::norm(axis);
    let c = math::dot(a, b);
    if s < 1e-15 {
        if c > 0.0 {
            return Rotation::IDENTITY;
        }
        let other = if a[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let n = math::normalize(math::cross(a, other)).unwrap_or([0.0, 0.0, 1.0]);
        return Rotation::from_axis_angle(n, std::f64::consts::PI);
    }
    Rotation::from_axis_angle(math::scale(axis, 1.0 / s), s.atan2(c))
}

/// `text` with the `<origin>` of each joint of `origins` (sorted by file
/// position) replaced, or added before its first child element.
fn rewrite_origins(
    text: &str,
    doc: &crate::urdf::Document,
    origins: &[(usize, Transform)],
) -> Result<String, CalibratedUrdfError> {
    let xml = roxmltree::Document::parse_with_options(
        text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        },
    )
    .map_err(|e| CalibratedUrdfError::Urdf(e.to_string()))?;
    let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
    for (j, t) in origins {
        let name = &doc.joints[*j].name;
        let Some(node) = xml.descendants().find(|n| {
            n.has_tag_name("joint")
                && n.parent().is_some_and(|p| p.has_tag_name("robot"))
                && n.attribute("name") == Some(name.as_str())
        }) else {
            return Err(CalibratedUrdfError::Joint(name.clone()));
        };
        let rpy = t.rotation.to_rpy();
        let element = format!(
            "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
            t.translation[0], t.translation[1], t.translation[2], rpy[0], rpy[1], rpy[2]
        );
        match node.children().find(|c| c.has_tag_name("origin")) {
            Some(o) => edits.push((o.range(), element)),
            None => {
                let at = node
                    .children()
                    .find(|c| c.is_element())
                    .map(|c| c.range().start)
                    .ok_or_else(|| CalibratedUrdfError::Joint(name.clone()))?;
                edits.push((at..at, format!("{element}\n    ")));
            }
        }
    }
    let names: Vec<&str> = origins
        .iter()
        .map(|(j, _)| doc.joints[*j].name.as_str())
        .collect();
    if let Some(robot) = xml.descendants().find(|n| n.has_tag_name("robot")) {
        let at = robot.range().start;
        edits.push((
            at..at,
            format!(
                "<!-- fkin calibrate: the origins of {} hold the calibrated geometry; the rest is \
                 the input's -->\n",
                names.join(", ").replace("--", "- -")
            ),
        ));
    }
    edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut out = text.to_string();
    for (range, with) in edits {
        out.replace_range(range, &with);
    }
    Ok(out)
}

/// The largest difference between the pose of `tip` in the URDF `text` and
/// the calibrated chain's, at the zero configuration and at 16 others in
/// the chain's limits; and the text's default end effector.
fn check(
    text: &str,
    file: &str,
    calibrated: &PoeChain,
    tip: &str,
) -> Result<(f64, String), CalibratedUrdfError> {
    let model = crate::urdf::load_model(text, file, &crate::urdf::ModelOptions::default())
        .map_err(|e| CalibratedUrdfError::Urdf(e.with_source()))?;
    let frame = model
        .frame_id(tip)
        .ok_or_else(|| CalibratedUrdfError::Tip(tip.to_string()))?;
    let columns: Vec<usize> = calibrated
        .joint_names
        .iter()
        .map(|n| {
            model
                .variable_index(n)
                .ok_or_else(|| CalibratedUrdfError::Joint(n.clone()))
        })
        .collect::<Result<_, _>>()?;
    let mut rng = crate::random::SplitMix64::new(0x5eed);
    let mut worst = 0.0f64;
    for k in 0..17 {
        let qc: Vec<f64> = calibrated
            .limits
            .iter()
            .map(|&(lo, hi)| {
                let (lo, hi) = (lo.max(-std::f64::consts::PI), hi.min(std::f64::consts::PI));
                if k == 0 || !(lo < hi) {
                    0.0
                } else {
                    rng.uniform(lo, hi)
                }
            })
            .collect();
        let mut q = model.neutral();
        for (&c, &v) in columns.iter().zip(&qc) {
            q[c] = v;
        }
        let got = crate::model::frame_pose(&model, &q, frame)
            .map_err(|e| CalibratedUrdfError::Urdf(e.to_string()))?;
        let want = calibrated
            .fk_space(&qc)
            .map_err(|e| CalibratedUrdfError::Urdf(e.to_string()))?;
        let d = math::sub(got.translation, want.translation);
        worst = worst.max(math::norm(d));
        // The rotations' largest entry difference (about the angle
        // between them when small; an angle from the trace is not exact
        // near zero).
        for (a, b) in got
            .rotation
            .0
            .iter()
            .flatten()
            .zip(want.rotation.0.iter().flatten())
        {
            worst = worst.max((a - b).abs());
        }
    }
    Ok((worst, model.frames()[model.end_effector().0].name.clone()))
}
