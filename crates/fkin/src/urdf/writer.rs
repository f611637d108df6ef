//! URDF XML from a [`Document`] ([`to_urdf`]) or from any [`Model`]
//! ([`document_from_model`], [`model_to_urdf`]).
//!
//! Numbers are written in Rust's shortest round-trip form, so parse → write
//! → parse gives back the same document (positions aside).
//!
//! A model joint may carry a `post` transform after its motion (standard DH
//! rows do); URDF cannot. Such a joint is written as the joint itself (origin
//! and motion) into a link `<joint>_motion`, followed by a fixed joint whose
//! origin is the post transform into the named link; the joints below start
//! from that motion link with the post folded into their origins. Every
//! named link keeps its world pose at every configuration.

use std::collections::HashSet;
use std::fmt::Write as _;

use super::document::*;
use crate::math::{self, Transform, Vec3};
use crate::model::{FrameKind, JointId, JointType, Model, Motion};

/// Why a model or document cannot be written as URDF.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// A joint type URDF has no word for.
    #[error("joint '{joint}' is {kind}, which URDF cannot describe")]
    Unsupported {
        /// The joint.
        joint: String,
        /// Its type.
        kind: &'static str,
    },
    /// A number that is not finite (an origin composed past the range of
    /// f64, say), which no URDF reader accepts.
    #[error("{what}: {value} is not finite, which URDF cannot hold")]
    NotFinite {
        /// Where: the element and its owner.
        what: String,
        /// The value.
        value: f64,
    },
    /// A name or URI with a character XML 1.0 cannot represent (NUL and
    /// the other control characters but tab, newline and carriage return).
    #[error("{what} {name:?} holds U+{code:04X}, which XML cannot represent")]
    Unrepresentable {
        /// What the text is (`link name`, `mesh filename`, ...).
        what: String,
        /// The text, escaped for reading.
        name: String,
        /// The offending character.
        code: u32,
    },
}

/// Whether XML 1.0 can carry this character (literally or as `&#N;`).
fn xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..)
}

/// Text for a quoted attribute. Tab, newline and carriage return become
/// character references: written raw, a reader normalises them to spaces,
/// and `a&#10;b` would come back as `a b`.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\t' => o.push_str("&#9;"),
            '\n' => o.push_str("&#10;"),
            '\r' => o.push_str("&#13;"),
            _ => o.push(c),
        }
    }
    o
}

/// Every name and number of `doc` can be written and read back as they are.
fn check_document(doc: &Document) -> Result<(), WriteError> {
    fn text(what: &str, owner: &str, s: &str) -> Result<(), WriteError> {
        match s.chars().find(|&c| !xml_char(c)) {
            None => Ok(()),
            Some(c) => Err(WriteError::Unrepresentable {
                what: if owner.is_empty() {
                    what.to_string()
                } else {
                    format!("{owner}: {what}")
                },
                name: s.to_string(),
                code: u32::from(c),
            }),
        }
    }
    fn finite(what: &str, owner: &str, values: &[f64]) -> Result<(), WriteError> {
        match values.iter().find(|v| !v.is_finite()) {
            None => Ok(()),
            Some(&value) => Err(WriteError::NotFinite {
                what: format!("{owner}: {what}"),
                value,
            }),
        }
    }
    fn origin(o: &Origin, owner: &str) -> Result<(), WriteError> {
        finite("origin xyz", owner, &o.xyz)?;
        finite("origin rpy", owner, &o.rpy)
    }
    fn geometry(g: &Geometry, owner: &str) -> Result<(), WriteError> {
        match g {
            Geometry::Box { size } => finite("box size", owner, size),
            Geometry::Cylinder { radius, length } => finite("cylinder", owner, &[*radius, *length]),
            Geometry::Sphere { radius } => finite("sphere radius", owner, &[*radius]),
            Geometry::Mesh {
                filename, scale, ..
            } => {
                text("mesh filename", owner, filename)?;
                finite("mesh scale", owner, scale.as_ref().map_or(&[], |s| &s[..]))
            }
        }
    }
    fn material(m: &Material, owner: &str) -> Result<(), WriteError> {
        text("material name", owner, &m.name)?;
        text(
            "texture filename",
            owner,
            m.texture.as_deref().unwrap_or(""),
        )?;
        finite(
            "color rgba",
            owner,
            m.color.as_ref().map_or(&[], |c| &c[..]),
        )
    }
    text("robot name", "", &doc.name)?;
    for m in &doc.materials {
        material(m, &format!("material '{}'", m.name))?;
    }
    for l in &doc.links {
        text("link name", "", &l.name)?;
        let owner = format!("link '{}'", l.name);
        if let Some(i) = &l.inertial {
            origin(&i.origin, &owner)?;
            let t = &i.inertia;
            finite(
                "inertial",
                &owner,
                &[i.mass, t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
            )?;
        }
        for v in &l.visuals {
            text("visual name", &owner, v.name.as_deref().unwrap_or(""))?;
            origin(&v.origin, &owner)?;
            geometry(&v.geometry, &owner)?;
            if let Some(m) = &v.material {
                material(m, &owner)?;
            }
        }
        for c in &l.collisions {
            text("collision name", &owner, c.name.as_deref().unwrap_or(""))?;
            origin(&c.origin, &owner)?;
            geometry(&c.geometry, &owner)?;
        }
    }
    for j in &doc.joints {
        text("joint name", "", &j.name)?;
        let owner = format!("joint '{}'", j.name);
        text("parent link", &owner, &j.parent)?;
        text("child link", &owner, &j.child)?;
        origin(&j.origin, &owner)?;
        finite("axis", &owner, &j.axis)?;
        if let Some(l) = &j.limit {
            finite("limit", &owner, &[l.lower, l.upper])?;
            finite(
                "limit",
                &owner,
                &[l.effort, l.velocity].map(|v| v.unwrap_or(0.0)),
            )?;
        }
        if let Some(d) = &j.dynamics {
            finite("dynamics", &owner, &[d.damping, d.friction])?;
        }
        if let Some(m) = &j.mimic {
            text("mimic joint", &owner, &m.joint)?;
            finite("mimic", &owner, &[m.multiplier, m.offset])?;
        }
        if let Some(c) = &j.calibration {
            finite(
                "calibration",
                &owner,
                &[c.rising, c.falling].map(|v| v.unwrap_or(0.0)),
            )?;
        }
        if let Some(s) = &j.safety_controller {
            finite(
                "safety_controller",
                &owner,
                &[
                    s.soft_lower_limit,
                    s.soft_upper_limit,
                    s.k_position,
                    s.k_velocity,
                ],
            )?;
        }
    }
    Ok(())
}

fn nums(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn origin(o: &Origin, indent: &str, out: &mut String) {
    if !o.is_zero() {
        let _ = writeln!(
            out,
            "{indent}<origin xyz=\"{}\" rpy=\"{}\"/>",
            nums(&o.xyz),
            nums(&o.rpy)
        );
    }
}

fn geometry(g: &Geometry, indent: &str, out: &mut String) {
    let shape = match g {
        Geometry::Box { size } => format!("<box size=\"{}\"/>", nums(size)),
        Geometry::Cylinder { radius, length } => {
            format!("<cylinder radius=\"{radius}\" length=\"{length}\"/>")
        }
        Geometry::Sphere { radius } => format!("<sphere radius=\"{radius}\"/>"),
        Geometry::Mesh {
            filename, scale, ..
        } => match scale {
            Some(s) => format!(
                "<mesh filename=\"{}\" scale=\"{}\"/>",
                esc(filename),
                nums(s)
            ),
            None => format!("<mesh filename=\"{}\"/>", esc(filename)),
        },
    };
    let _ = writeln!(out, "{indent}<geometry>{shape}</geometry>");
}

fn material(m: &Material, indent: &str, out: &mut String) {
    if m.color.is_none() && m.texture.is_none() {
        let _ = writeln!(out, "{indent}<material name=\"{}\"/>", esc(&m.name));
        return;
    }
    let _ = writeln!(out, "{indent}<material name=\"{}\">", esc(&m.name));
    if let Some(c) = m.color {
        let _ = writeln!(out, "{indent}  <color rgba=\"{}\"/>", nums(&c));
    }
    match m.texture.as_deref() {
        Some("") => {
            let _ = writeln!(out, "{indent}  <texture/>");
        }
        Some(t) => {
            let _ = writeln!(out, "{indent}  <texture filename=\"{}\"/>", esc(t));
        }
        None => {}
    }
    let _ = writeln!(out, "{indent}</material>");
}

fn name_attr(n: &Option<String>) -> String {
    n.as_ref()
        .map(|n| format!(" name=\"{}\"", esc(n)))
        .unwrap_or_default()
}

/// The URDF XML of a document. Reading it back with [`super::parse`] gives
/// the same document (positions aside).
///
/// # Errors
/// [`WriteError::NotFinite`] for a number that is not finite and
/// [`WriteError::Unrepresentable`] for a name XML cannot hold (a document
/// from [`super::parse`] has neither).
pub fn to_urdf(doc: &Document) -> Result<String, WriteError> {
    check_document(doc)?;
    let mut out = String::with_capacity(256 + 200 * (doc.links.len() + doc.joints.len()));
    out.push_str("<?xml version=\"1.0\"?>\n");
    let _ = writeln!(out, "<robot name=\"{}\">", esc(&doc.name));
    for m in &doc.materials {
        material(m, "  ", &mut out);
    }
    for l in &doc.links {
        let empty = l.inertial.is_none() && l.visuals.is_empty() && l.collisions.is_empty();
        if empty {
            let _ = writeln!(out, "  <link name=\"{}\"/>", esc(&l.name));
            continue;
        }
        let _ = writeln!(out, "  <link name=\"{}\">", esc(&l.name));
        if let Some(i) = &l.inertial {
            out.push_str("    <inertial>\n");
            origin(&i.origin, "      ", &mut out);
            let t = &i.inertia;
            let _ = writeln!(out, "      <mass value=\"{}\"/>", i.mass);
            let _ = writeln!(
                out,
                "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
                t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz
            );
            out.push_str("    </inertial>\n");
        }
        for v in &l.visuals {
            let _ = writeln!(out, "    <visual{}>", name_attr(&v.name));
            origin(&v.origin, "      ", &mut out);
            geometry(&v.geometry, "      ", &mut out);
            if let Some(m) = &v.material {
                material(m, "      ", &mut out);
            }
            out.push_str("    </visual>\n");
        }
        for c in &l.collisions {
            let _ = writeln!(out, "    <collision{}>", name_attr(&c.name));
            origin(&c.origin, "      ", &mut out);
            geometry(&c.geometry, "      ", &mut out);
            out.push_str("    </collision>\n");
        }
        out.push_str("  </link>\n");
    }
    for j in &doc.joints {
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{}\">",
            esc(&j.name),
            j.kind.as_str()
        );
        let _ = writeln!(out, "    <parent link=\"{}\"/>", esc(&j.parent));
        let _ = writeln!(out, "    <child link=\"{}\"/>", esc(&j.child));
        origin(&j.origin, "    ", &mut out);
        if !matches!(j.kind, JointKind::Fixed | JointKind::Floating) || j.axis != [1.0, 0.0, 0.0] {
            let _ = writeln!(out, "    <axis xyz=\"{}\"/>", nums(&j.axis));
        }
        if let Some(l) = &j.limit {
            let _ = write!(
                out,
                "    <limit lower=\"{}\" upper=\"{}\"",
                l.lower, l.upper
            );
            if let Some(e) = l.effort {
                let _ = write!(out, " effort=\"{e}\"");
            }
            if let Some(v) = l.velocity {
                let _ = write!(out, " velocity=\"{v}\"");
            }
            out.push_str("/>\n");
        }
        if let Some(d) = &j.dynamics {
            let _ = writeln!(
                out,
                "    <dynamics damping=\"{}\" friction=\"{}\"/>",
                d.damping, d.friction
            );
        }
        if let Some(m) = &j.mimic {
            let _ = writeln!(
                out,
                "    <mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>",
                esc(&m.joint),
                m.multiplier,
                m.offset
            );
        }
        if let Some(c) = &j.calibration {
            out.push_str("    <calibration");
            if let Some(r) = c.rising {
                let _ = write!(out, " rising=\"{r}\"");
            }
            if let Some(f) = c.falling {
                let _ = write!(out, " falling=\"{f}\"");
            }
            out.push_str("/>\n");
        }
        if let Some(s) = &j.safety_controller {
            let _ = writeln!(
                out,
                "    <safety_controller soft_lower_limit=\"{}\" soft_upper_limit=\"{}\" k_position=\"{}\" k_velocity=\"{}\"/>",
                s.soft_lower_limit, s.soft_upper_limit, s.k_position, s.k_velocity
            );
        }
        out.push_str("  </joint>\n");
    }
    out.push_str("</robot>\n");
    Ok(out)
}

/// Limits written for a bounded joint whose model has none (URDF requires
/// `<limit>` on prismatic joints).
pub const NO_LIMIT: f64 = 1e9;

/// The prismatic joints of `model` without a limit on one side or both,
/// which [`document_from_model`] writes with ±[`NO_LIMIT`] m there (a
/// URDF prismatic joint must have a `<limit>`): for a note to the reader.
pub fn unlimited_prismatic(model: &Model) -> Vec<String> {
    model
        .joints()
        .iter()
        .filter(|j| matches!(j.joint_type, JointType::Prismatic { .. }))
        .filter(|j| !j.limits.lower.is_finite() || !j.limits.upper.is_finite())
        .map(|j| j.name.clone())
        .collect()
}

struct Names {
    used: HashSet<String>,
}

impl Names {
    fn fresh(&mut self, base: &str) -> String {
        let mut name = base.to_string();
        let mut k = 1;
        while self.used.contains(&name) {
            name = format!("{base}_{k}");
            k += 1;
        }
        self.used.insert(name.clone());
        name
    }
}

/// A URDF document for any model: links for its link and tool frames,
/// joints for its moving joints, fixed joints for the rest (see the module
/// docs for joints with a post transform). Movable joints are written in
/// configuration order, so the document's `q` is the model's, and the
/// joints in the model's frame order where that allows, so that the model
/// read back lists its frames in the same order.
///
/// # Errors
/// [`WriteError::Unsupported`] for helical joints.
pub fn document_from_model(model: &Model) -> Result<Document, WriteError> {
    document_in_tree(model, None)
}

/// [`document_from_model`] with each link hung from the link its source
/// file hangs it from: `link_parent` maps a link frame's name to its
/// parent link's (an MJCF body's parent body). A model keeps only which
/// moving joint each frame rides on, so without this every link rides
/// directly on its joint's link (an MJCF `link1` nested in `link0` came
/// out as a child of `world`). Links whose parent rides on another joint,
/// or that are not in the map, keep that plain placement; the poses are
/// the same either way.
///
/// # Errors
/// As [`document_from_model`].
pub fn document_from_model_in_tree(
    model: &Model,
    link_parent: &std::collections::HashMap<String, String>,
) -> Result<Document, WriteError> {
    document_in_tree(model, Some(link_parent))
}

fn document_in_tree(
    model: &Model,
    link_parent: Option<&std::collections::HashMap<String, String>>,
) -> Result<Document, WriteError> {
    let frames = model.frames();
    let joints = model.joints();
    let mut link_names = Names {
        used: frames
            .iter()
            .filter(|f| matches!(f.kind, FrameKind::Link | FrameKind::Tool))
            .map(|f| f.name.clone())
            .collect(),
    };
    let mut joint_names = Names {
        used: joints.iter().map(|j| j.name.clone()).collect(),
    };
    let is_link = |k: FrameKind| matches!(k, FrameKind::Link | FrameKind::Tool);
    // One URDF link per link or tool frame; a frame whose name an earlier
    // one took (an MJCF site named like a body) gets a fresh name.
    let mut taken: HashSet<String> = HashSet::new();
    let link_name: Vec<String> = frames
        .iter()
        .map(|f| {
            if !is_link(f.kind) || taken.insert(f.name.clone()) {
                f.name.clone()
            } else {
                link_names.fresh(&format!("{}_frame", f.name))
            }
        })
        .collect();
    let root = frames
        .iter()
        .position(|f| f.kind == FrameKind::Link && f.joint == JointId(0))
        .unwrap_or(0);
    let mut doc = Document {
        name: model.name().to_string(),
        ..Document::default()
    };
    // The link right after each joint's motion, and the frame it stands for.
    let mut motion_link: Vec<String> = vec![String::new(); joints.len()];
    let mut primary: Vec<Option<usize>> = vec![None; joints.len()];
    motion_link[0] = link_name[root].clone();
    primary[0] = Some(root);
    for (id, j) in joints.iter().enumerate().skip(1) {
        let first = frames.iter().position(|f| {
            f.kind == FrameKind::Link && f.joint == JointId(id) && f.placement.is_identity()
        });
        match first {
            Some(f) if j.post.is_identity() => {
                motion_link[id] = link_name[f].clone();
                primary[id] = Some(f);
            }
            _ => motion_link[id] = link_names.fresh(&format!("{}_motion", j.name)),
        }
    }
    for (_, name) in frames
        .iter()
        .zip(&link_name)
        .filter(|(f, _)| is_link(f.kind))
    {
        doc.links.push(Link {
            name: name.clone(),
            ..Link::default()
        });
    }
    for (id, name) in motion_link.iter().enumerate().skip(1) {
        if primary[id].is_none() {
            doc.links.push(Link {
                name: name.clone(),
                ..Link::default()
            });
        }
    }

    // Moving joints in configuration order (mimic joints after).
    let first_var = |id: usize| {
        model
            .variables()
            .iter()
            .position(|v| v.joint == JointId(id))
            .unwrap_or(usize::MAX)
    };
    let mut order: Vec<usize> = (1..joints.len()).collect();
    order.sort_by_key(|&id| (first_var(id), id));
    // Where each joint's first frame is: the document is written in the
    // model's frame order when that keeps the configuration order, so that
    // reading it back gives the frames in the same order.
    let mut first_frame = vec![usize::MAX; joints.len()];
    for (i, f) in frames.iter().enumerate().rev() {
        first_frame[f.joint.0] = i;
    }
    // Per written joint: its first frame, and its first variable (none for
    // fixed and mimic joints).
    let mut keys: Vec<(usize, Option<usize>)> = Vec::with_capacity(frames.len());
    // Where each moving joint and each frame's fixed joint is in `doc.joints`.
    let mut moving_at: Vec<Option<usize>> = vec![None; joints.len()];
    let mut fixed_at: Vec<Option<usize>> = vec![None; frames.len()];
    for &id in &order {
        let j = &joints[id];
        let parent_post = joints[j.parent.0].post;
        let o = parent_post * j.placement;
        let unbounded = !j.limits.lower.is_finite() || !j.limits.upper.is_finite();
        let (kind, axis): (JointKind, Vec3) = match (j.joint_type, j.motion) {
            (_, Motion::Planar) => (JointKind::Planar, [0.0, 0.0, 1.0]),
            (JointType::Floating | JointType::Free { .. }, _) => {
                (JointKind::Floating, [1.0, 0.0, 0.0])
            }
            (JointType::Revolute { axis }, _) if unbounded => (JointKind::Continuous, axis),
            (JointType::Revolute { axis }, _) => (JointKind::Revolute, axis),
            (JointType::Continuous { axis }, _) => (JointKind::Continuous, axis),
            (JointType::Prismatic { axis }, _) => (JointKind::Prismatic, axis),
            (t, _) => {
                return Err(WriteError::Unsupported {
                    joint: j.name.clone(),
                    kind: t.urdf_name(),
                })
            }
        };
        let mut joint = Joint::new(
            j.name.clone(),
            kind,
            motion_link[j.parent.0].clone(),
            motion_link[id].clone(),
        );
        joint.origin = Origin::from_transform(&o);
        joint.axis = math::normalize(axis).unwrap_or([1.0, 0.0, 0.0]);
        if matches!(kind, JointKind::Revolute | JointKind::Prismatic) {
            let l = j.limits;
            let bound = |v: f64, s: f64| if v.is_finite() { v } else { s * NO_LIMIT };
            joint.limit = Some(Limit {
                lower: bound(l.lower, -1.0),
                upper: bound(l.upper, 1.0),
                // ROS tools need both; 0 stands for "not given".
                effort: Some(l.effort.unwrap_or(0.0)),
                velocity: Some(l.velocity.unwrap_or(0.0)),
                offset: 0,
            });
        }
        joint.mimic = j.mimic.map(|(m, mul, off)| Mimic {
            joint: joints[m.0].name.clone(),
            multiplier: mul,
            offset: off,
            at: 0,
        });
        moving_at[id] = Some(doc.joints.len());
        doc.joints.push(joint);
        keys.push((
            first_frame[id],
            Some(first_var(id)).filter(|&v| v != usize::MAX),
        ));
    }
    // Fixed joints for every other link and tool frame.
    for (i, f) in frames.iter().enumerate() {
        if !is_link(f.kind) || i == root || primary[f.joint.0] == Some(i) {
            continue;
        }
        keys.push((i, None));
        let name = match i.checked_sub(1).map(|p| &frames[p]) {
            Some(p)
                if p.kind == FrameKind::FixedJoint
                    && p.joint == f.joint
                    && p.placement == f.placement =>
            {
                p.name.clone()
            }
            _ => joint_names.fresh(&format!("{}_joint", f.name)),
        };
        let mut joint = Joint::new(
            name,
            JointKind::Fixed,
            motion_link[f.joint.0].clone(),
            link_name[i].clone(),
        );
        let post: Transform = joints[f.joint.0].post;
        joint.origin = Origin::from_transform(&(post * f.placement));
        fixed_at[i] = Some(doc.joints.len());
        doc.joints.push(joint);
    }
    if let Some(link_parent) = link_parent {
        let at = Placed {
            moving: &moving_at,
            fixed: &fixed_at,
            primary: &primary,
            link_name: &link_name,
        };
        hang_in_tree(model, &mut doc, &at, link_parent);
    }
    in_frame_order(&mut doc.joints, &keys);
    Ok(doc)
}

/// What [`hang_in_tree`] needs of the document being written.
struct Placed<'a> {
    /// The document index of each moving joint's `<joint>`, by model joint.
    moving: &'a [Option<usize>],
    /// The document index of each frame's fixed `<joint>`, by frame.
    fixed: &'a [Option<usize>],
    /// The frame each moving joint's link stands for.
    primary: &'a [Option<usize>],
    /// Each frame's link name.
    link_name: &'a [String],
}

/// Moves each `<joint>` whose child link has a parent link in
/// `link_parent` under that link, when both ride on the same moving joint
/// (so the origin between them is constant): the origin becomes the one
/// from that link. A moving joint's child link is the first link frame on
/// it that the map knows, or, for joints in a row with no such frame
/// between them (an MJCF body with several joints), the first after them. The document is left
/// as it was if the map would make a cycle.
fn hang_in_tree(
    model: &Model,
    doc: &mut Document,
    at: &Placed<'_>,
    link_parent: &std::collections::HashMap<String, String>,
) {
    let (frames, joints) = (model.frames(), model.joints());
    let mut by_name: std::collections::HashMap<&str, usize> = Default::default();
    for (i, f) in frames.iter().enumerate() {
        if f.kind == FrameKind::Link {
            by_name.entry(f.name.as_str()).or_insert(i);
        }
    }
    // A link frame's pose in its joint's link.
    let in_joint_link = |i: usize| -> Transform {
        let j = frames[i].joint.0;
        if at.primary[j] == Some(i) {
            Transform::IDENTITY
        } else {
            joints[j].post * frames[i].placement
        }
    };
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); joints.len()];
    for (id, j) in joints.iter().enumerate().skip(1) {
        children[j.parent.0].push(id);
    }
    // The first link frame in the map on `k` or, through joints in a row
    // whose links are not in it (an MJCF body's `body/joint` links), after.
    let body_of = |mut k: usize| -> Option<usize> {
        for _ in 0..joints.len() {
            if let Some(i) = frames.iter().position(|f| {
                f.kind == FrameKind::Link && f.joint.0 == k && link_parent.contains_key(&f.name)
            }) {
                return Some(i);
            }
            match children[k].as_slice() {
                [only] => k = *only,
                _ => return None,
            }
        }
        None
    };
    // The parent link frame of frame `i`, when it rides on joint `j` and
    // is not already `j`'s own link.
    let parent_on = |i: usize, j: usize| -> Option<usize> {
        let p = *by_name.get(link_parent.get(&frames[i].name)?.as_str())?;
        (p != i && frames[p].joint.0 == j && at.primary[j] != Some(p)).then_some(p)
    };
    let before = doc.joints.clone();
    for (k, d) in at.moving.iter().enumerate() {
        let Some(d) = *d else { continue };
        let j = joints[k].parent.0;
        let Some(p) = body_of(k).and_then(|b| parent_on(b, j)) else {
            continue;
        };
        let o = joints[j].post * joints[k].placement;
        doc.joints[d].parent = at.link_name[p].clone();
        doc.joints[d].origin = Origin::from_transform(&(in_joint_link(p).inverse() * o));
    }
    for (i, d) in at.fixed.iter().enumerate() {
        let Some(d) = *d else { continue };
        let Some(p) = parent_on(i, frames[i].joint.0) else {
            continue;
        };
        doc.joints[d].parent = at.link_name[p].clone();
        doc.joints[d].origin =
            Origin::from_transform(&(in_joint_link(p).inverse() * in_joint_link(i)));
    }
    // Every link reaches the root by its parents, or nothing is changed.
    let parent: std::collections::HashMap<&str, &str> = doc
        .joints
        .iter()
        .map(|j| (j.child.as_str(), j.parent.as_str()))
        .collect();
    let rooted = parent.keys().all(|&c| {
        let mut cur = c;
        for _ in 0..=parent.len() {
            match parent.get(cur) {
                Some(&p) => cur = p,
                None => return true,
            }
        }
        false
    });
    if !rooted {
        doc.joints = before;
    }
}

/// Orders `joints` as the model's frames when that keeps the configuration
/// order. `keys` holds, per joint, the index of its first frame in the
/// model and its first variable (none for fixed and mimic joints).
///
/// The URDF reader numbers the variables in document order and lists the
/// frames depth first, each link's children in document order. So the
/// model read back has the frames of `model` in its order when the
/// document lists the moving joints in configuration order and each link's
/// child joints in frame order: the first order here that meets both, the
/// earliest frame first. When none does (variables in an order that no
/// URDF can give, as an MJCF or SDFormat file may have), the configuration
/// order wins and `joints` is left as it is.
fn in_frame_order(joints: &mut Vec<Joint>, keys: &[(usize, Option<usize>)]) {
    use std::cmp::Reverse;
    let n = joints.len();
    let mut next: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut before = vec![0usize; n];
    let mut chain = |mut order: Vec<usize>, by: &dyn Fn(usize) -> usize| {
        order.sort_by_key(|&i| by(i));
        for w in order.windows(2) {
            next[w[0]].push(w[1]);
            before[w[1]] += 1;
        }
    };
    chain((0..n).filter(|&i| keys[i].1.is_some()).collect(), &|i| {
        keys[i].1.unwrap_or(usize::MAX)
    });
    let mut children: std::collections::BTreeMap<&str, Vec<usize>> = Default::default();
    for (i, j) in joints.iter().enumerate() {
        children.entry(j.parent.as_str()).or_default().push(i);
    }
    for (_, c) in children {
        chain(c, &|i| keys[i].0);
    }
    let mut ready: std::collections::BinaryHeap<Reverse<(usize, usize)>> = (0..n)
        .filter(|&i| before[i] == 0)
        .map(|i| Reverse((keys[i].0, i)))
        .collect();
    let mut order = Vec::with_capacity(n);
    while let Some(Reverse((_, i))) = ready.pop() {
        order.push(i);
        for &k in &next[i] {
            before[k] -= 1;
            if before[k] == 0 {
                ready.push(Reverse((keys[k].0, k)));
            }
        }
    }
    if order.len() == n {
        let mut taken: Vec<Option<Joint>> = joints.drain(..).map(Some).collect();
        joints.extend(order.iter().filter_map(|&i| taken[i].take()));
    }
}

/// The URDF XML of a model (see [`document_from_model`]).
///
/// # Errors
/// As [`document_from_model`] and [`to_urdf`] (an origin that overflows
/// when composed, a name with a NUL).
pub fn model_to_urdf(model: &Model) -> Result<String, WriteError> {
    to_urdf(&document_from_model(model)?)
}

/// The URDF XML of a model with its links in a source file's tree (see
/// [`document_from_model_in_tree`]).
///
/// # Errors
/// As [`model_to_urdf`].
pub fn model_to_urdf_in_tree(
    model: &Model,
    link_parent: &std::collections::HashMap<String, String>,
) -> Result<String, WriteError> {
    to_urdf(&document_from_model_in_tree(model, link_parent)?)
}
