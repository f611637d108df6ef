//! [`ModelBuilder::compile`] as a sequence of named passes, each with one job:
//!
//! 1. [`check_names`]: link and joint names are unique;
//! 2. [`validate`]: every transform, axis, pitch, limit and mimic factor
//!    given is usable on its own;
//! 3. [`fold_fixed`]: fixed joints disappear, their links become frames on
//!    the nearest moving ancestor, and each joint type is specialised into
//!    its [`Motion`] (the one compiled joint-kind enum);
//! 4. [`resolve_mimic`]: every mimic joint is expressed in terms of a free
//!    joint, chains composed, cycles rejected;
//! 5. [`variable_order`]: the order of the free joints in `q`;
//! 6. [`name_variables`]: the entries of `q` (names, units, limits) and
//!    where each joint reads its value;
//! 7. [`pack`]: the flat arrays the hot loop runs over.
//!
//! Every pass returns what the next one needs; none reads global state.

use std::collections::HashMap;

use super::{
    BodyNode, Frame, FrameKind, Joint, JointId, JointSpec, JointType, Limits, Model, ModelBuilder,
    ModelError, Motion, QuaternionOrder, Source, Variable, MAX_CONSTANT,
};
use crate::kernel;
use crate::math::{self, Rotation, Transform, Vec3};

pub(super) fn compile(b: &ModelBuilder) -> Result<Model, ModelError> {
    check_names(&b.bodies)?;
    validate(b)?;
    let folded = fold_fixed(b)?;
    let Folded {
        mut joints,
        frames,
        joint_of_name,
        specs,
    } = folded;
    let root = resolve_mimic(&mut joints, &specs, &joint_of_name)?;
    let order = variable_order(b.variable_order.as_deref(), &joints, &joint_of_name)?;
    let variables = name_variables(&mut joints, &order, &root);
    let (hot, hot_frames, floating) = pack(&joints, &frames);
    let overflow_check = needs_overflow_check(joints.iter().skip(1));
    Ok(Model {
        name: b.name.clone(),
        parents: joints.iter().map(|j| j.parent.0).collect(),
        joints,
        frames,
        variables,
        hot,
        hot_frames,
        floating,
        ends_at_last_frame: b.ends_at_last_frame,
        overflow_check,
    })
}

/// Whether some finite `q` could make a pose overflow. Rotations about
/// axes by `scale · q` with `|scale| ≤ 1` and no offset are finite for any
/// finite `q`, and products of rotations stay bounded, so the translations
/// are bounded by the sum of the constant ones (each at most
/// [`MAX_CONSTANT`]): such models need no check in the loop. Anything
/// driven in translation by `q` (prismatic, helical, planar, floating),
/// mimic factors above 1 and offsets may overflow; ball joints, turned by
/// a normalised quaternion, cannot.
pub(crate) fn needs_overflow_check<'a>(mut joints: impl Iterator<Item = &'a Joint>) -> bool {
    joints.any(|j| {
        // A ball joint turns by a unit quaternion: bounded whatever q.
        if matches!(j.motion, Motion::Ball(_)) {
            return false;
        }
        let rotation_only = j.motion.screw().is_some_and(|s| s.linear == 0.0);
        let tame = match j.source {
            Source::Scalar { scale, offset, .. } => scale.abs() <= 1.0 && offset == 0.0,
            _ => false,
        };
        !(rotation_only && tame)
    })
}

/// Pass 1: no two links and no two joints share a name.
fn check_names(bodies: &[BodyNode]) -> Result<(), ModelError> {
    let mut links: HashMap<&str, ()> = HashMap::with_capacity(bodies.len());
    let mut joints: HashMap<&str, ()> = HashMap::with_capacity(bodies.len());
    for body in bodies {
        if links.insert(body.name.as_str(), ()).is_some() {
            return Err(ModelError::DuplicateLink(body.name.clone()));
        }
        if let Some((_, j)) = &body.parent {
            if joints.insert(j.name.as_str(), ()).is_some() {
                return Err(ModelError::DuplicateJoint(j.name.clone()));
            }
        }
    }
    Ok(())
}

/// A finite rigid transform whose translation is at most [`MAX_CONSTANT`].
fn check_transform(t: &Transform, name: &str, what: &'static str) -> Result<(), ModelError> {
    let finite = t.to_matrix().iter().flatten().all(|v| v.is_finite());
    if !finite || Transform::from_matrix(&t.to_matrix()).is_err() {
        return Err(ModelError::BadTransform {
            name: name.to_string(),
            what,
        });
    }
    check_size(t, name, what)
}

/// The translation of a (composed) constant transform is at most
/// [`MAX_CONSTANT`] in each coordinate, so that no product of it with a
/// pose that passed the loop's check can overflow.
pub(crate) fn check_size(t: &Transform, name: &str, what: &'static str) -> Result<(), ModelError> {
    let largest = t
        .translation
        .iter()
        .fold(0.0f64, |m, v| if v.abs() > m { v.abs() } else { m });
    if !(largest <= MAX_CONSTANT) {
        return Err(ModelError::TooLarge {
            name: name.to_string(),
            what,
            value: largest,
        });
    }
    Ok(())
}

/// Pass 2: each joint's and frame's own data, before anything is composed.
fn validate(b: &ModelBuilder) -> Result<(), ModelError> {
    for j in b
        .bodies
        .iter()
        .filter_map(|n| n.parent.as_ref().map(|(_, j)| j))
    {
        check_transform(&j.placement, &j.name, "origin")?;
        check_transform(&j.post, &j.name, "post")?;
        if let Some(axis) = j.joint_type.axis() {
            if math::direction(axis).is_none() {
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
        // Continuous, planar, floating and ball joints have no position
        // limits: whatever was given is ignored (as URDF says), not judged.
        let limited = !unlimited(&j.joint_type);
        if let Some(l) = j.limits.filter(|_| limited) {
            let interval =
                l.lower <= l.upper && l.lower < f64::INFINITY && l.upper > f64::NEG_INFINITY;
            if !interval {
                return Err(ModelError::BadLimits {
                    joint: j.name.clone(),
                    lower: l.lower,
                    upper: l.upper,
                });
            }
        }
        if let Some(m) = &j.mimic {
            if !m.multiplier.is_finite() || !m.offset.is_finite() {
                return Err(ModelError::BadMimic(j.name.clone()));
            }
        }
    }
    for f in &b.frames {
        check_transform(&f.placement, &f.name, "frame placement")?;
    }
    Ok(())
}

/// Joint kinds without position limits on their values.
fn unlimited(t: &JointType) -> bool {
    matches!(
        t,
        JointType::Continuous { .. }
            | JointType::Planar { .. }
            | JointType::Floating
            | JointType::Free { .. }
            | JointType::Ball { .. }
    )
}

/// What [`fold_fixed`] produces.
struct Folded<'a> {
    /// Moving joints, index 0 the universe, parents first.
    joints: Vec<Joint>,
    frames: Vec<Frame>,
    joint_of_name: HashMap<String, usize>,
    /// The spec of each moving joint (`None` for the universe).
    specs: Vec<Option<&'a JointSpec>>,
}

/// Pass 3: moving joints in body order (parents come first by
/// construction); fixed joints folded into the placements of what they
/// carry; link, joint and user frames attached to their moving joint.
fn fold_fixed(b: &ModelBuilder) -> Result<Folded<'_>, ModelError> {
    let mut joints: Vec<Joint> = vec![Joint::universe()];
    // For each body: (moving joint it rides on, joint_from_body).
    let mut body_at: Vec<(JointId, Transform)> = Vec::with_capacity(b.bodies.len());
    let mut frames: Vec<Frame> = Vec::new();
    let mut joint_of_name: HashMap<String, usize> = HashMap::new();
    let mut specs: Vec<Option<&JointSpec>> = vec![None];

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
        check_size(
            &placement,
            &spec.name,
            "origin composed with the fixed joints above it",
        )?;
        if spec.joint_type == JointType::Fixed {
            let at = placement * spec.post;
            check_size(
                &at,
                &spec.name,
                "origin composed with the fixed joints above it",
            )?;
            body_at.push((pj, at));
            frames.push(Frame::new(&spec.name, FrameKind::FixedJoint, pj, at));
            frames.push(Frame::new(&body.name, FrameKind::Link, pj, at));
            continue;
        }
        let id = joints.len();
        let (motion, placement, post, sign) = specialise(&spec.joint_type, placement, spec.post);
        let limits = if unlimited(&spec.joint_type) {
            spec.limits.map(|l| Limits {
                lower: f64::NEG_INFINITY,
                upper: f64::INFINITY,
                ..l
            })
        } else {
            spec.limits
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
        specs.push(Some(spec));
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
        let placement = at * f.placement;
        check_size(
            &placement,
            &f.name,
            "frame placement composed with fixed joints",
        )?;
        frames.push(Frame::new(&f.name, f.kind, j, placement));
    }
    Ok(Folded {
        joints,
        frames,
        joint_of_name,
        specs,
    })
}

/// `value(joint) = a · value(free) + b`: a joint's value in terms of a free one.
#[derive(Clone, Copy)]
struct Affine {
    free: usize,
    a: f64,
    b: f64,
}

/// Pass 4: records each mimic relation on its joint and resolves every
/// joint to the free joint it follows (itself when not a mimic), composing
/// chains in linear time (each joint is resolved once, memoised).
fn resolve_mimic(
    joints: &mut [Joint],
    specs: &[Option<&JointSpec>],
    joint_of_name: &HashMap<String, usize>,
) -> Result<Vec<Affine>, ModelError> {
    let n = joints.len();
    let mut master: Vec<Option<(usize, f64, f64)>> = vec![None; n];
    for (id, spec) in specs.iter().enumerate() {
        let Some(spec) = spec else { continue };
        let Some(m) = &spec.mimic else { continue };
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
    // 0 = not visited, 1 = on the current path, 2 = resolved.
    let mut state = vec![0u8; n];
    let mut root: Vec<Affine> = (0..n)
        .map(|i| Affine {
            free: i,
            a: 1.0,
            b: 0.0,
        })
        .collect();
    let mut path: Vec<usize> = Vec::new();
    for start in 1..n {
        if state[start] == 2 {
            continue;
        }
        // Walk up to a resolved joint or a free one, then resolve the path backwards.
        path.clear();
        let mut cur = start;
        loop {
            if state[cur] == 2 {
                break;
            }
            if state[cur] == 1 {
                let at = path.iter().position(|&k| k == cur).unwrap_or(0);
                let mut names: Vec<String> =
                    path[at..].iter().map(|&k| joints[k].name.clone()).collect();
                names.push(joints[cur].name.clone());
                return Err(ModelError::MimicCycle(names));
            }
            state[cur] = 1;
            path.push(cur);
            match master[cur] {
                Some((m, _, _)) => cur = m,
                None => break,
            }
        }
        for &k in path.iter().rev() {
            state[k] = 2;
            let Some((m, mul, off)) = master[k] else {
                continue;
            };
            let r = root[m];
            // value(k) = mul · (a · free + b) + off
            let composed = Affine {
                free: r.free,
                a: mul * r.a,
                b: mul * r.b + off,
            };
            if !composed.a.is_finite() || !composed.b.is_finite() {
                return Err(ModelError::MimicOverflow {
                    joint: joints[k].name.clone(),
                    free: joints[r.free].name.clone(),
                });
            }
            root[k] = composed;
        }
    }
    Ok(root)
}

/// Pass 5: the free (moving, non-mimic) joints in `q` order: the requested
/// order when one was set, else joint order.
fn variable_order(
    names: Option<&[String]>,
    joints: &[Joint],
    joint_of_name: &HashMap<String, usize>,
) -> Result<Vec<usize>, ModelError> {
    let n = joints.len();
    let is_free = |i: usize| joints[i].mimic.is_none();
    let free: Vec<usize> = (1..n).filter(|&i| is_free(i)).collect();
    let Some(names) = names else {
        return Ok(free);
    };
    let mut out = Vec::with_capacity(names.len());
    // Membership by flag, not by search: orders of 10^5 joints stay linear.
    let mut listed = vec![false; n];
    for nm in names {
        match joint_of_name.get(nm) {
            Some(&id) if is_free(id) => {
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
    Ok(out)
}

/// Pass 6: the entries of `q`, from each free joint's [`Motion::variables`],
/// and the [`Source`] every joint reads its value from.
fn name_variables(joints: &mut [Joint], order: &[usize], root: &[Affine]) -> Vec<Variable> {
    let n = joints.len();
    let mut start_of: Vec<usize> = vec![usize::MAX; n];
    let mut variables = Vec::new();
    for &id in order {
        start_of[id] = variables.len();
        let j = &joints[id];
        for (suffix, kind, lower, upper) in j.motion.variables(&j.limits) {
            let name = if suffix.is_empty() {
                j.name.clone()
            } else {
                format!("{}.{suffix}", j.name)
            };
            variables.push(Variable {
                name,
                joint: JointId(id),
                kind,
                lower,
                upper,
            });
        }
    }
    for id in 1..n {
        let r = root[id];
        let sign = match joints[id].source {
            Source::Scalar { scale, .. } => scale,
            _ => 1.0,
        };
        joints[id].source = if joints[id].motion.nq() == 1 {
            Source::Scalar {
                index: start_of[r.free],
                scale: sign * r.a,
                offset: sign * r.b,
            }
        } else {
            Source::Block {
                start: start_of[id],
            }
        };
    }
    variables
}

/// Where a quaternion-driven joint's quaternion sits: `(q index, order, joint)`.
type QuaternionSlot = (usize, QuaternionOrder, usize);

/// Pass 7: the hot loop's joint and frame arrays, and the floating joints
/// whose quaternions are checked before it runs.
fn pack(
    joints: &[Joint],
    frames: &[Frame],
) -> (
    Vec<kernel::HotJoint>,
    Vec<kernel::HotFrame>,
    Vec<QuaternionSlot>,
) {
    let hot = joints.iter().map(hot_joint).collect();
    // A fixed joint's frame and its child link's frame are the same pose:
    // compute it once and copy it for the second.
    let mut first_of: HashMap<(usize, [u64; 16]), usize> = HashMap::new();
    let hot_frames = frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let m = kernel::M34::from_transform(&f.placement);
            let mut bits = [0u64; 16];
            for (k, v) in m.0.iter().flatten().enumerate() {
                bits[k] = v.to_bits();
            }
            let key = (f.joint.0, bits);
            let placement = match first_of.get(&key) {
                _ if f.identity => kernel::FramePlacement::Joint,
                // An earlier frame: the frame pass has its pose already.
                Some(&k) => kernel::FramePlacement::Copy(k),
                None => {
                    first_of.insert(key, i);
                    kernel::FramePlacement::of(&f.placement)
                }
            };
            kernel::HotFrame {
                joint: f.joint.0,
                placement,
            }
        })
        .collect();
    let floating = joints
        .iter()
        .enumerate()
        .filter_map(|(i, j)| match (j.motion.quaternion(), j.source) {
            (Some((offset, order)), Source::Block { start }) => Some((start + offset, order, i)),
            _ => None,
        })
        .collect();
    (hot, hot_frames, floating)
}

fn hot_joint(j: &Joint) -> kernel::HotJoint {
    use kernel::Shape;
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
        // The universe: never evaluated.
        Source::None => (0, 0.0, 0.0),
    };
    kernel::HotJoint {
        parent: j.parent.0,
        kind: j.motion,
        shape,
        index,
        scale,
        offset,
        a: kernel::M34::from_transform(&j.placement),
        b: kernel::M34::from_transform(&j.post),
        a_axis: kernel::axis_of(&j.placement),
        b_axis: kernel::axis_of(&j.post),
        a_quarter: kernel::quarter_of(&j.placement),
        b_quarter: kernel::quarter_of(&j.post),
    }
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

/// The one place where a described [`JointType`] becomes a compiled
/// [`Motion`]: picks the fastest motion, folding any frame change needed
/// into the placement and post transforms. Returns the sign applied to the
/// joint value (−1 for axes along −X, −Y or −Z).
fn specialise(
    t: &JointType,
    placement: Transform,
    post: Transform,
) -> (Motion, Transform, Transform, f64) {
    // Axes were validated by `validate`.
    let unit = |a: Vec3| math::direction(a).unwrap_or([0.0, 0.0, 1.0]);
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
        JointType::Floating => (
            Motion::Floating(QuaternionOrder::XyzW),
            placement,
            post,
            1.0,
        ),
        JointType::Free { order } => (Motion::Floating(order), placement, post, 1.0),
        JointType::Ball { order } => (Motion::Ball(order), placement, post, 1.0),
        JointType::Fixed => (Motion::Universe, placement, post, 1.0),
    }
}
