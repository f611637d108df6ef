//! A read [`Document`] → [`Sdf`]: names resolved in their model scopes,
//! every pose resolved at the zero configuration through the pose graph
//! (SDFormat 1.7+ `relative_to` / `attached_to`, or the fixed rules of
//! 1.4–1.6), the tree chosen breadth-first from the world, and the model
//! built through [`ModelBuilder`].

use std::collections::{HashMap, HashSet, VecDeque};

use super::read::{AxisEl, Context, Document, Named, Pos};
use super::{locate, ErrorKind, LoopClosure, Sdf, SdfError, TreeLink, Warning, WarningKind};
use crate::math::{Transform, Vec3};
use crate::model::{
    BodyId, JointSpec, JointType, Limits, MimicSpec, ModelBuilder, QuaternionOrder,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Node {
    World,
    Model(usize),
    Link(usize),
    Joint(usize),
    Frame(usize),
}

type Res<T> = Result<T, SdfError>;

/// SDFormat spec defaults for an absent limit, read as unbounded.
const NO_LIMIT: f64 = 1e16;

struct Graph<'c, 'o> {
    ctx: &'c Context<'o>,
    doc: &'c Document,
    /// Links, frames and nested models by scoped name.
    entities: HashMap<String, Node>,
    joints: HashMap<String, usize>,
    poses: HashMap<Node, Transform>,
    bodies: HashMap<Node, Option<usize>>,
}

fn kind_word(n: Node) -> &'static str {
    match n {
        Node::World => "world",
        Node::Model(_) => "model",
        Node::Link(_) => "link",
        Node::Joint(_) => "joint",
        Node::Frame(_) => "frame",
    }
}

impl<'c, 'o> Graph<'c, 'o> {
    fn new(ctx: &'c Context<'o>, doc: &'c Document) -> Res<Self> {
        let mut g = Graph {
            ctx,
            doc,
            entities: HashMap::new(),
            joints: HashMap::new(),
            poses: HashMap::new(),
            bodies: HashMap::new(),
        };
        let entries = doc
            .scopes
            .iter()
            .enumerate()
            .skip(1)
            .map(|(i, s)| (s.name.clone(), Node::Model(i), s.at, s.parent.unwrap_or(0)))
            .chain(
                doc.links
                    .iter()
                    .enumerate()
                    .map(|(i, l)| (l.name.clone(), Node::Link(i), l.at, l.scope)),
            )
            .chain(
                doc.frames
                    .iter()
                    .enumerate()
                    .map(|(i, f)| (f.name.clone(), Node::Frame(i), f.at, f.scope)),
            );
        for (name, node, at, scope) in entries {
            if let Some(&first) = g.entities.get(&name) {
                return Err(g.duplicate(&name, first, node, at, scope));
            }
            g.entities.insert(name, node);
        }
        for (i, j) in doc.joints.iter().enumerate() {
            let node = Node::Joint(i);
            if let Some(&k) = g.joints.get(&j.name) {
                return Err(g.duplicate(&j.name, Node::Joint(k), node, j.at, j.scope));
            }
            // Before 1.7 a link and a joint may share a name.
            if doc.scopes[j.scope].version.frames() {
                if let Some(&first) = g.entities.get(&j.name) {
                    return Err(g.duplicate(&j.name, first, node, j.at, j.scope));
                }
            }
            g.joints.insert(j.name.clone(), i);
        }
        Ok(g)
    }

    fn duplicate(&self, name: &str, first: Node, second: Node, at: Pos, scope: usize) -> SdfError {
        let prefix = &self.doc.scopes[scope].prefix;
        self.ctx.err(
            at,
            ErrorKind::DuplicateName {
                name: name
                    .strip_prefix(prefix.as_str())
                    .unwrap_or(name)
                    .to_string(),
                model: format!("model '{}'", self.doc.scopes[scope].name),
                first: kind_word(first),
                second: kind_word(second),
            },
        )
    }

    fn name(&self, n: Node) -> String {
        match n {
            Node::World => "world".into(),
            Node::Model(s) => format!("{}::__model__", self.doc.scopes[s].name),
            Node::Link(i) => self.doc.links[i].name.clone(),
            Node::Joint(i) => self.doc.joints[i].name.clone(),
            Node::Frame(i) => self.doc.frames[i].name.clone(),
        }
    }

    fn at(&self, n: Node) -> Pos {
        match n {
            Node::World | Node::Model(_) => {
                let s = if let Node::Model(s) = n { s } else { 0 };
                self.doc.scopes[s].at
            }
            Node::Link(i) => self.doc.links[i].at,
            Node::Joint(i) => self.doc.joints[i].at,
            Node::Frame(i) => self.doc.frames[i].at,
        }
    }

    /// The frame a name written in `scope` refers to. `links_only`: the
    /// rules before 1.7, whose joint parents and children name links alone
    /// (libsdformat reads frames there from 1.7 on); `world_ok`: a joint's
    /// parent.
    fn resolve(
        &self,
        scope: usize,
        named: &Named,
        role: &'static str,
        links_only: bool,
        world_ok: bool,
    ) -> Res<Node> {
        let (name, at) = (named.0.as_str(), named.1);
        if name == "world" && world_ok {
            return Ok(Node::World);
        }
        let s = &self.doc.scopes[scope];
        let full = format!("{}{name}", s.prefix);
        let found = if links_only {
            match self.entities.get(&full) {
                Some(&n @ Node::Link(_)) => Some(n),
                _ => None,
            }
        } else if name == "__model__" {
            Some(Node::Model(scope))
        } else if let Some(m) = full.strip_suffix("::__model__") {
            match self.entities.get(m) {
                Some(&n @ Node::Model(_)) => Some(n),
                _ => None,
            }
        } else {
            self.entities
                .get(&full)
                .copied()
                .or_else(|| self.joints.get(&full).map(|&j| Node::Joint(j)))
        };
        found.ok_or_else(|| {
            let what = if links_only { "link" } else { "frame" };
            let candidates = self
                .entities
                .iter()
                .filter(|(_, n)| !links_only || matches!(n, Node::Link(_)))
                .map(|(k, _)| k.as_str())
                .chain(
                    self.joints
                        .keys()
                        .map(String::as_str)
                        .filter(|_| !links_only),
                )
                .filter_map(|k| k.strip_prefix(s.prefix.as_str()));
            let mut sorted: Vec<&str> = candidates.collect();
            sorted.sort_unstable();
            self.ctx.err(
                at,
                ErrorKind::UnknownFrame {
                    role,
                    name: name.to_string(),
                    what,
                    model: s.name.clone(),
                    suggestion: crate::urdf::suggest(name, name, sorted.into_iter()),
                },
            )
        })
    }

    /// A joint's child (the frame its pose defaults to).
    fn joint_child(&self, j: usize) -> Res<Node> {
        let joint = &self.doc.joints[j];
        let v = self.doc.scopes[joint.scope].version;
        let n = self.resolve(joint.scope, &joint.child, "child", !v.frames(), true)?;
        if n == Node::World {
            return Err(self
                .ctx
                .err(joint.child.1, ErrorKind::ChildWorld(joint.name.clone())));
        }
        Ok(n)
    }

    fn joint_parent(&self, j: usize) -> Res<Node> {
        let joint = &self.doc.joints[j];
        let v = self.doc.scopes[joint.scope].version;
        self.resolve(joint.scope, &joint.parent, "parent", !v.frames(), true)
    }

    /// The frame `n`'s pose is written relative to, and that pose.
    fn relative(&self, n: Node) -> Res<(Node, Transform)> {
        let pick = |pose: &Option<super::read::PoseEl>,
                    scope: usize,
                    default: Node|
         -> Res<(Node, Transform)> {
            match pose {
                None => Ok((default, Transform::IDENTITY)),
                Some(p) => {
                    let target = match &p.relative_to {
                        Some(r) => self.resolve(scope, r, "relative_to", false, false)?,
                        None => default,
                    };
                    Ok((target, p.value))
                }
            }
        };
        match n {
            Node::World => Ok((Node::World, Transform::IDENTITY)),
            Node::Model(0) => Ok((
                Node::World,
                self.doc.scopes[0]
                    .pose
                    .as_ref()
                    .map_or(Transform::IDENTITY, |p| p.value),
            )),
            Node::Model(s) => {
                let parent = self.doc.scopes[s].parent.unwrap_or(0);
                pick(&self.doc.scopes[s].pose, parent, Node::Model(parent))
            }
            Node::Link(i) => {
                let l = &self.doc.links[i];
                pick(&l.pose, l.scope, Node::Model(l.scope))
            }
            Node::Joint(i) => {
                let j = &self.doc.joints[i];
                pick(&j.pose, j.scope, self.joint_child(i)?)
            }
            Node::Frame(i) => {
                let f = &self.doc.frames[i];
                let default = match &f.attached_to {
                    Some(a) => self.resolve(f.scope, a, "attached_to", false, false)?,
                    None => Node::Model(f.scope),
                };
                pick(&f.pose, f.scope, default)
            }
        }
    }

    /// The world pose of `start` at the zero configuration.
    fn pose(&mut self, start: Node) -> Res<Transform> {
        let mut chain: Vec<(Node, Transform)> = Vec::new();
        let mut on_chain = HashSet::new();
        let mut n = start;
        let mut base = loop {
            if let Some(&x) = self.poses.get(&n) {
                break x;
            }
            if n == Node::World {
                break Transform::IDENTITY;
            }
            if !on_chain.insert(n) {
                let k = chain.iter().position(|c| c.0 == n).unwrap_or(0);
                let mut names: Vec<String> = chain[k..].iter().map(|c| self.name(c.0)).collect();
                names.push(self.name(n));
                return Err(self
                    .ctx
                    .err(self.at(n), ErrorKind::FrameCycle("relative_to", names)));
            }
            let (target, x) = self.relative(n)?;
            chain.push((n, x));
            n = target;
        };
        for (node, x) in chain.into_iter().rev() {
            base = base * x;
            self.poses.insert(node, base);
        }
        Ok(base)
    }

    /// The link `start` moves with (`None`: the world).
    fn body(&mut self, start: Node) -> Res<Option<usize>> {
        let mut chain = Vec::new();
        let mut on_chain = HashSet::new();
        let mut n = start;
        let found = loop {
            if let Some(&b) = self.bodies.get(&n) {
                break b;
            }
            if !on_chain.insert(n) {
                let k = chain.iter().position(|&c| c == n).unwrap_or(0);
                let mut names: Vec<String> = chain[k..].iter().map(|&c| self.name(c)).collect();
                names.push(self.name(n));
                return Err(self
                    .ctx
                    .err(self.at(n), ErrorKind::FrameCycle("attached_to", names)));
            }
            chain.push(n);
            n = match n {
                Node::World => break None,
                Node::Link(i) => break Some(i),
                Node::Joint(j) => self.joint_child(j)?,
                Node::Frame(i) => {
                    let f = &self.doc.frames[i];
                    match &f.attached_to {
                        Some(a) => self.resolve(f.scope, a, "attached_to", false, false)?,
                        None => Node::Model(f.scope),
                    }
                }
                Node::Model(s) => self.canonical(s)?,
            };
        };
        for c in chain {
            self.bodies.insert(c, found);
        }
        Ok(found)
    }

    /// The canonical link of model scope `s` (or the nested model holding it).
    fn canonical(&self, s: usize) -> Res<Node> {
        let scope = &self.doc.scopes[s];
        if let Some(c) = &scope.canonical {
            let n = self.resolve(s, c, "canonical_link", false, false)?;
            if !matches!(n, Node::Link(_)) {
                return Err(self.ctx.err(
                    c.1,
                    ErrorKind::Unsupported(format!(
                        "canonical_link '{}' is a {}, not a link",
                        c.0,
                        kind_word(n)
                    )),
                ));
            }
            return Ok(n);
        }
        if let Some(i) = self.doc.links.iter().position(|l| l.scope == s) {
            return Ok(Node::Link(i));
        }
        if let Some(k) = self.doc.scopes.iter().position(|c| c.parent == Some(s)) {
            return Ok(Node::Model(k));
        }
        Err(self
            .ctx
            .err(scope.at, ErrorKind::NoLinks(scope.name.clone())))
    }

    /// A joint axis in the joint frame.
    fn axis(
        &mut self,
        j: usize,
        axis: &AxisEl,
        which: &'static str,
        x_wj: &Transform,
    ) -> Res<Vec3> {
        let joint = &self.doc.joints[j];
        let frame = match &axis.expressed_in {
            Some(e) => Some(self.resolve(joint.scope, e, "expressed_in", false, false)?),
            None if axis.model_frame => Some(Node::Model(joint.scope)),
            None => None,
        };
        let v = match frame {
            None => axis.xyz,
            Some(f) => {
                let x_wf = self.pose(f)?;
                x_wj.rotation
                    .transpose()
                    .apply(x_wf.rotation.apply(axis.xyz))
            }
        };
        // Scaled before it is normalised: `0 0 1e160` and `0 0 1e-160` are
        // directions (their squared lengths overflow or underflow), as
        // SDFormat and the MJCF reader take them.
        crate::math::direction(v).ok_or_else(|| {
            self.ctx.err(
                axis.xyz_at,
                ErrorKind::ZeroAxis {
                    joint: joint.name.clone(),
                    axis: which,
                },
            )
        })
    }
}

fn limits(axis: Option<&AxisEl>, joint: &str, warnings: &mut Vec<(Pos, WarningKind)>) -> Limits {
    let Some(a) = axis else {
        return Limits::UNBOUNDED;
    };
    let (lo, hi) = a.limit;
    if lo > hi {
        warnings.push((
            a.limit_at,
            WarningKind::LimitOrder {
                joint: joint.to_string(),
                lower: lo,
                upper: hi,
            },
        ));
        return Limits::UNBOUNDED;
    }
    Limits::new(
        if lo <= -NO_LIMIT {
            f64::NEG_INFINITY
        } else {
            lo
        },
        if hi >= NO_LIMIT { f64::INFINITY } else { hi },
    )
}

/// The fkin joint names of SDFormat joint `name` of kind `kind`: two for
/// universal and revolute2.
fn split_names(name: &str, kind: &str) -> Vec<String> {
    match kind {
        "universal" | "revolute2" => vec![name.to_string(), format!("{name}::axis2")],
        _ => vec![name.to_string()],
    }
}

fn kind_static(kind: &str) -> &'static str {
    match kind {
        "revolute" => "revolute",
        "continuous" => "continuous",
        "prismatic" => "prismatic",
        "fixed" => "fixed",
        "screw" => "screw",
        "universal" => "universal",
        "revolute2" => "revolute2",
        "ball" => "ball",
        "gearbox" => "gearbox",
        _ => "unknown",
    }
}

pub(crate) fn build(ctx: &Context, doc: Document) -> Res<Sdf> {
    let mut g = Graph::new(ctx, &doc)?;
    let mut warnings: Vec<(Pos, WarningKind)> = ctx.warnings.clone();
    // Joint types first: every joint, in file order.
    for j in &doc.joints {
        match j.kind.as_str() {
            "revolute" | "continuous" | "prismatic" | "fixed" | "screw" | "universal"
            | "revolute2" | "ball" => {}
            "gearbox" => {
                return Err(ctx.err(
                    j.at,
                    ErrorKind::UnsupportedJoint {
                        joint: j.name.clone(),
                        kind: "gearbox".into(),
                        why: "(it couples two other joints); give a revolute joint with a <mimic> instead",
                    },
                ))
            }
            other => {
                return Err(ctx.err(
                    j.kind_at,
                    ErrorKind::UnknownJointType {
                        joint: j.name.clone(),
                        kind: other.chars().take(40).collect(),
                    },
                ))
            }
        }
    }
    if doc.links.is_empty() {
        // libsdformat accepts a model without links (a static placeholder).
        warnings.push((
            doc.scopes[0].at,
            WarningKind::NoLinks(doc.scopes[0].name.clone()),
        ));
    }
    // Static scopes (a static model makes its nested models static too).
    let mut is_static = vec![false; doc.scopes.len()];
    for (i, s) in doc.scopes.iter().enumerate() {
        is_static[i] = s.is_static || s.parent.is_some_and(|p| is_static[p]);
    }
    // Parent and child bodies of every joint (None: the world).
    let mut ends = Vec::with_capacity(doc.joints.len());
    for (i, j) in doc.joints.iter().enumerate() {
        let p = g.joint_parent(i)?;
        let c = g.joint_child(i)?;
        let pb = g.body(p)?;
        let Some(cb) = g.body(c)? else {
            return Err(ctx.err(j.child.1, ErrorKind::ChildWorld(j.name.clone())));
        };
        if pb == Some(cb) {
            return Err(ctx.err(j.at, ErrorKind::SelfJoint(j.name.clone())));
        }
        ends.push((pb, cb));
    }
    // Children of each body (index 0 the world, 1 + i link i), file order.
    let nb = doc.links.len() + 1;
    let slot = |b: Option<usize>| b.map_or(0, |i| i + 1);
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nb];
    let mut incoming = vec![0usize; doc.links.len()];
    for (j, &(p, c)) in ends.iter().enumerate() {
        children[slot(p)].push(j);
        incoming[c] += 1;
    }
    // Breadth-first from the world; then links no joint moves; then loops.
    let mut visited = vec![false; nb];
    visited[0] = true;
    let mut tree_joint: Vec<bool> = vec![false; doc.joints.len()];
    let mut closures = Vec::new();
    let mut roots: Vec<usize> = Vec::new();
    let mut queue = VecDeque::from([0usize]);
    let mut order: Vec<usize> = Vec::new(); // bodies in the order added
    let drain = |queue: &mut VecDeque<usize>,
                 visited: &mut Vec<bool>,
                 tree_joint: &mut Vec<bool>,
                 closures: &mut Vec<usize>,
                 order: &mut Vec<usize>| {
        while let Some(b) = queue.pop_front() {
            for &j in &children[b] {
                let c = ends[j].1 + 1;
                if visited[c] {
                    closures.push(j);
                } else {
                    visited[c] = true;
                    tree_joint[j] = true;
                    order.push(c);
                    queue.push_back(c);
                }
            }
        }
    };
    drain(
        &mut queue,
        &mut visited,
        &mut tree_joint,
        &mut closures,
        &mut order,
    );
    for pass in 0..2 {
        for l in 0..doc.links.len() {
            if !visited[l + 1] && (pass == 1 || incoming[l] == 0) {
                visited[l + 1] = true;
                roots.push(l);
                order.push(l + 1);
                queue.push_back(l + 1);
                drain(
                    &mut queue,
                    &mut visited,
                    &mut tree_joint,
                    &mut closures,
                    &mut order,
                );
            }
        }
    }
    closures.sort_unstable();
    // The model.
    let top = &doc.scopes[0];
    let mut b = ModelBuilder::new(top.name.clone(), "world");
    // A model error points at the joint, link or frame it names (a link's
    // huge <pose> is named through the joint that places it), else at the
    // model.
    let model_err = |e: crate::model::ModelError| {
        use crate::model::ModelError as M;
        let name = match &e {
            M::DuplicateJoint(n) | M::DuplicateLink(n) | M::BadMimic(n) => Some(n),
            M::BadAxis { joint, .. }
            | M::BadLimits { joint, .. }
            | M::UnknownMimicMaster { joint, .. }
            | M::MimicNotScalar { joint, .. }
            | M::MimicOverflow { joint, .. } => Some(joint),
            M::BadTransform { name, .. } | M::TooLarge { name, .. } => Some(name),
            _ => None,
        };
        let at = name
            .and_then(|n| {
                let joint = doc.joints.iter().find(|j| j.name == *n).map(|j| {
                    // Placed by its child link's pose when it has none.
                    match (&j.pose, doc.links.iter().find(|l| l.name == j.child.0)) {
                        (None, Some(l)) if l.pose.is_some() => l.at,
                        _ => j.at,
                    }
                });
                joint
                    .or_else(|| doc.links.iter().find(|l| l.name == *n).map(|l| l.at))
                    .or_else(|| doc.frames.iter().find(|f| f.name == *n).map(|f| f.at))
            })
            .unwrap_or(top.at);
        ctx.err(at, ErrorKind::Model(e))
    };
    let joint_index = g.joints.clone();
    let mut body_id: Vec<Option<BodyId>> = vec![None; nb];
    body_id[0] = Some(b.root());
    let mut parent_of: Vec<Option<(usize, String, &'static str)>> = vec![None; nb];
    let joint_names: HashSet<&str> = doc.joints.iter().map(|j| j.name.as_str()).collect();
    let mut root_joint = HashMap::new();
    for &l in &roots {
        let mut name = format!("world_to_{}", doc.links[l].name);
        while joint_names.contains(name.as_str()) {
            name.push('_');
        }
        root_joint.insert(l, name);
    }
    // Mimic leaders: the fkin joint each SDFormat (joint, axis) becomes.
    let mut static_joints: Vec<(usize, Vec<String>)> = Vec::new();
    let mut follows: HashSet<String> = HashSet::new();
    let mut joint_of_body: HashMap<usize, usize> = HashMap::new();
    for (j, &(_, c)) in ends.iter().enumerate() {
        if tree_joint[j] {
            joint_of_body.insert(c + 1, j);
        }
    }
    let mut floating: Vec<String> = Vec::new();
    let mut fixed_roots: Vec<String> = Vec::new();
    for &bslot in &order {
        let l = bslot - 1;
        let x_wc = g.pose(Node::Link(l))?;
        if let Some(name) = root_joint.get(&l) {
            let floats = ctx.options.floating_base && !is_static[doc.links[l].scope];
            let spec = if floats {
                // q holds the link's world pose itself.
                floating.push(name.clone());
                JointSpec::new(name.clone(), JointType::Floating, Transform::IDENTITY)
            } else {
                fixed_roots.push(doc.links[l].name.clone());
                JointSpec::new(name.clone(), JointType::Fixed, x_wc)
            };
            body_id[bslot] = Some(
                b.add_body(b.root(), spec, doc.links[l].name.clone())
                    .map_err(model_err)?,
            );
            let kind = if floats {
                "floating (generated)"
            } else {
                "fixed (generated)"
            };
            parent_of[bslot] = Some((0, name.clone(), kind));
            continue;
        }
        let Some(&j) = joint_of_body.get(&bslot) else {
            continue;
        };
        let joint = &doc.joints[j];
        let (pb, _) = ends[j];
        let pslot = slot(pb);
        let parent_id = body_id[pslot]
            .ok_or_else(|| ctx.err(joint.at, ErrorKind::SelfJoint(joint.name.clone())))?;
        let x_wp = match pb {
            Some(p) => g.pose(Node::Link(p))?,
            None => Transform::IDENTITY,
        };
        let x_wj = g.pose(Node::Joint(j))?;
        let placement = x_wp.inverse() * x_wj;
        let post = x_wj.inverse() * x_wc;
        let frozen = is_static[joint.scope] && joint.kind != "fixed";
        if frozen {
            let top_static = {
                let mut s = joint.scope;
                while let Some(p) = doc.scopes[s].parent.filter(|&p| is_static[p]) {
                    s = p;
                }
                s
            };
            match static_joints.iter_mut().find(|(s, _)| *s == top_static) {
                Some((_, v)) => v.push(joint.name.clone()),
                None => static_joints.push((top_static, vec![joint.name.clone()])),
            }
        }
        let kind = if frozen { "fixed" } else { joint.kind.as_str() };
        let mimic = |axis: Option<&AxisEl>,
                     follows: &mut HashSet<String>,
                     me: &str|
         -> Res<Option<MimicSpec>> {
            let Some(m) = axis.and_then(|a| a.mimic.as_ref()) else {
                return Ok(None);
            };
            let leader = joint_index
                .get(&format!("{}{}", doc.scopes[joint.scope].prefix, m.leader.0))
                .copied();
            let bad = |why: String| {
                ctx.err(
                    m.leader.1,
                    ErrorKind::BadMimic {
                        joint: me.to_string(),
                        leader: m.leader.0.clone(),
                        why,
                    },
                )
            };
            let Some(k) = leader else {
                return Err(bad("which is not a joint of this model".into()));
            };
            let lj = &doc.joints[k];
            let names = split_names(&lj.name, &lj.kind);
            let target = if m.axis2 { names.get(1) } else { names.first() };
            let Some(target) = target else {
                return Err(bad(format!("whose type {} has no axis2", lj.kind)));
            };
            if matches!(lj.kind.as_str(), "fixed" | "ball") || is_static[lj.scope] {
                return Err(bad(format!(
                    "which is {} and has no value to follow",
                    if is_static[lj.scope] {
                        "static"
                    } else {
                        lj.kind.as_str()
                    }
                )));
            }
            if !tree_joint[k] {
                return Err(bad("which closes a loop (it is not in the tree)".into()));
            }
            follows.insert(me.to_string());
            Ok(Some(MimicSpec {
                master: target.clone(),
                multiplier: m.multiplier,
                offset: m.offset - m.multiplier * m.reference,
            }))
        };
        let default_axis = |which: &'static str, warnings: &mut Vec<(Pos, WarningKind)>| {
            warnings.push((
                joint.at,
                WarningKind::DefaultAxis {
                    joint: joint.name.clone(),
                    axis: which,
                },
            ));
        };
        // A ball joint has no axis (its <axis> holds only dynamics).
        let axial = kind != "fixed" && kind != "ball";
        let axis1 = match &joint.axis {
            Some(a) if axial => g.axis(j, a, "axis", &x_wj)?,
            None if axial => {
                default_axis("axis", &mut warnings);
                [0.0, 0.0, 1.0]
            }
            _ => [0.0, 0.0, 1.0],
        };
        let lim = limits(joint.axis.as_ref(), &joint.name, &mut warnings);
        let joint_type = match kind {
            "fixed" => JointType::Fixed,
            "revolute" => JointType::Revolute { axis: axis1 },
            "continuous" => JointType::Continuous { axis: axis1 },
            "prismatic" => JointType::Prismatic { axis: axis1 },
            "screw" => JointType::Helical {
                axis: axis1,
                pitch: joint.pitch,
            },
            "ball" => JointType::Ball {
                order: QuaternionOrder::XyzW,
            },
            _ => JointType::Revolute { axis: axis1 },
        };
        let two = matches!(kind, "universal" | "revolute2");
        let mut spec = JointSpec::new(joint.name.clone(), joint_type, placement);
        if axial && kind != "continuous" {
            spec.limits = Some(lim);
        }
        if axial {
            spec.mimic = mimic(joint.axis.as_ref(), &mut follows, &joint.name)?;
        }
        let child_name = doc.links[l].name.clone();
        if two {
            let axis2 = match &joint.axis2 {
                Some(a) => g.axis(j, a, "axis2", &x_wj)?,
                None => {
                    default_axis("axis2", &mut warnings);
                    [0.0, 0.0, 1.0]
                }
            };
            // Parallel axes turn about one line: two variables for one
            // motion, which no fit or Jacobian can tell apart.
            let cross = crate::math::cross(axis1, axis2);
            if crate::math::dot(cross, cross) < 1e-12 {
                warnings.push((
                    joint.at,
                    WarningKind::ParallelAxes {
                        joint: joint.name.clone(),
                        kind: if kind == "universal" {
                            "universal"
                        } else {
                            "revolute2"
                        },
                    },
                ));
            }
            let mid_name = format!("{}::intermediate", joint.name);
            let mid = b.add_body(parent_id, spec, mid_name).map_err(model_err)?;
            let second = format!("{}::axis2", joint.name);
            let mut spec2 = JointSpec::new(
                second.clone(),
                JointType::Revolute { axis: axis2 },
                Transform::IDENTITY,
            );
            spec2.post = post;
            spec2.limits = Some(limits(joint.axis2.as_ref(), &second, &mut warnings));
            spec2.mimic = mimic(joint.axis2.as_ref(), &mut follows, &second)?;
            body_id[bslot] = Some(b.add_body(mid, spec2, child_name).map_err(model_err)?);
        } else {
            spec.post = post;
            body_id[bslot] = Some(b.add_body(parent_id, spec, child_name).map_err(model_err)?);
        }
        parent_of[bslot] = Some((pslot, joint.name.clone(), kind_static(kind)));
    }
    // Frames.
    for (i, f) in doc.frames.iter().enumerate() {
        let body = g.body(Node::Frame(i))?;
        let x_wb = match body {
            Some(l) => g.pose(Node::Link(l))?,
            None => Transform::IDENTITY,
        };
        let x_wf = g.pose(Node::Frame(i))?;
        let id = body_id[slot(body)].unwrap_or(b.root());
        b.add_frame(f.name.clone(), id, x_wb.inverse() * x_wf)
            .map_err(model_err)?;
    }
    // Configuration order: the floating roots, then the document order of
    // the movable, non-mimic joints.
    let mut variables = floating;
    for (j, joint) in doc.joints.iter().enumerate() {
        if !tree_joint[j] || joint.kind == "fixed" || is_static[joint.scope] {
            continue;
        }
        for n in split_names(&joint.name, &joint.kind) {
            if !follows.contains(&n) {
                variables.push(n);
            }
        }
    }
    b.set_variable_order(variables);
    let model = b.compile().map_err(model_err)?;
    // Findings.
    if !fixed_roots.is_empty() {
        warnings.push((top.at, WarningKind::FixedRoots(fixed_roots)));
    }
    for (s, joints) in static_joints {
        warnings.push((
            doc.scopes[s].at,
            WarningKind::StaticJoints {
                model: doc.scopes[s].name.clone(),
                joints,
            },
        ));
    }
    let closure_list: Vec<LoopClosure> = closures
        .iter()
        .map(|&j| {
            let joint = &doc.joints[j];
            let f = &ctx.files[joint.at.file];
            warnings.push((
                joint.at,
                WarningKind::LoopClosure {
                    joint: joint.name.clone(),
                    kind: kind_static(&joint.kind),
                    child: doc.links[ends[j].1].name.clone(),
                },
            ));
            LoopClosure {
                joint: joint.name.clone(),
                kind: kind_static(&joint.kind),
                parent: ends[j]
                    .0
                    .map_or("world".to_string(), |p| doc.links[p].name.clone()),
                child: doc.links[ends[j].1].name.clone(),
                location: locate(&f.text, &f.name, joint.at.offset),
            }
        })
        .collect();
    // Tree, depth-first.
    let mut kids: Vec<Vec<usize>> = vec![Vec::new(); nb];
    for &s in &order {
        if let Some((p, _, _)) = &parent_of[s] {
            kids[*p].push(s);
        }
    }
    let mut tree = Vec::with_capacity(nb);
    let mut stack = vec![(0usize, 0usize)];
    while let Some((s, depth)) = stack.pop() {
        tree.push(TreeLink {
            link: if s == 0 {
                "world".into()
            } else {
                doc.links[s - 1].name.clone()
            },
            depth,
            joint: parent_of[s].as_ref().map(|(_, n, k)| (n.clone(), *k)),
        });
        for &k in kids[s].iter().rev() {
            stack.push((k, depth + 1));
        }
    }
    let mut joint_counts: Vec<(&'static str, usize)> = Vec::new();
    for j in &doc.joints {
        let k = kind_static(&j.kind);
        match joint_counts.iter_mut().find(|c| c.0 == k) {
            Some(c) => c.1 += 1,
            None => joint_counts.push((k, 1)),
        }
    }
    warnings.sort_by_key(|w| (w.0.file, w.0.offset));
    let warnings = warnings
        .into_iter()
        .map(|(at, kind)| {
            let f = &ctx.files[at.file];
            Warning {
                location: locate(&f.text, &f.name, at.offset),
                kind,
            }
        })
        .collect();
    Ok(Sdf {
        name: top.name.clone(),
        version: ctx.top_version.clone(),
        model,
        tree,
        closures: closure_list,
        joint_counts,
        links: doc.links.len(),
        warnings,
        files: ctx.files.iter().map(|f| f.name.clone()).collect(),
    })
}
