//! The element tree → a [`Model`]: compiler settings, default classes, the
//! body tree in MuJoCo's order, then equalities and tendons.

use std::collections::{HashMap, HashSet};

use crate::math::{Rotation, Transform, Vec3};
use crate::model::{
    BodyId, JointSpec, JointType, Limits, MimicSpec, ModelBuilder, QuaternionOrder,
};

use super::orient::{self, Compiler, FORMS};
use super::xml::{Attr, Elem, Files, Loc};
use super::{
    where_is, Coupling, CouplingMode, ErrorKind, JointInfo, LoopClosure, Mjcf, Options, Raw, Tendon,
};

/// Elements that generate bodies when MuJoCo compiles: not expanded here.
const GENERATORS: [&str; 5] = ["composite", "flexcomp", "replicate", "attach", "skin"];

/// A default class: its parent and its element defaults.
struct Class<'a> {
    parent: Option<usize>,
    elems: Vec<&'a Elem>,
}

/// One body (link) to add, in order.
struct LinkSpec {
    parent: usize,
    joint: JointSpec,
    name: String,
    /// An intermediate `BODY/JOINT` link of a body with several joints,
    /// named here, not in the file.
    generated: bool,
}

/// A joint as read, before couplings.
struct ReadJoint {
    /// Index into `links` of the link it creates.
    link: usize,
    kind: &'static str,
    qpos0: Vec<f64>,
}

struct Reader<'a> {
    files: &'a Files,
    compiler: Compiler,
    classes: Vec<Class<'a>>,
    class_of: HashMap<&'a str, usize>,
    links: Vec<LinkSpec>,
    /// `(name, link index (0 = world), link_from_frame, name generated)`.
    sites: Vec<(String, usize, Transform, bool)>,
    bodies: Vec<String>,
    body_parents: Vec<usize>,
    joints: Vec<JointInfo>,
    read_joints: Vec<ReadJoint>,
    mocap: Vec<String>,
    qpos: usize,
    first_body: HashMap<String, Loc>,
    first_joint: HashMap<String, Loc>,
    first_site: HashMap<String, Loc>,
    /// Link index (0 = world) of each body name.
    body_link: HashMap<String, usize>,
    /// MuJoCo body index of each link index.
    link_body: Vec<usize>,
    site_body: HashMap<String, String>,
    notes: Vec<String>,
}

pub(super) fn build(
    files: &Files,
    root: &Elem,
    stem: &str,
    options: &Options,
) -> Result<Mjcf, Raw> {
    let compiler = read_compiler(root)?;
    let mut r = Reader {
        files,
        compiler,
        classes: Vec::new(),
        class_of: HashMap::new(),
        links: Vec::new(),
        sites: Vec::new(),
        bodies: vec!["world".to_string()],
        body_parents: vec![0],
        joints: Vec::new(),
        read_joints: Vec::new(),
        mocap: Vec::new(),
        qpos: 0,
        first_body: HashMap::new(),
        first_joint: HashMap::new(),
        first_site: HashMap::new(),
        body_link: HashMap::from([("world".to_string(), 0)]),
        link_body: vec![0],
        site_body: HashMap::new(),
        notes: Vec::new(),
    };
    r.first_body.insert("world".into(), root.loc);
    // The top-level defaults are class "main".
    r.classes.push(Class {
        parent: None,
        elems: Vec::new(),
    });
    r.class_of.insert("main", 0);
    for d in root.children_named("default") {
        if let Some(c) = d.attr("class").filter(|c| c.value != "main") {
            return Err(Raw::new(c.loc, ErrorKind::RenamedMain(c.value.clone())));
        }
        r.read_defaults(d, 0, true)?;
    }
    for wb in root.children_named("worldbody") {
        r.children(wb, 0, Transform::IDENTITY, 0, true, 0)?;
    }
    let mut couplings = Vec::new();
    let mut closures = Vec::new();
    let mut tendons = Vec::new();
    for eq in root.children_named("equality") {
        r.equalities(eq, &mut couplings, &mut closures, &mut tendons)?;
    }
    for t in root.children_named("tendon") {
        r.tendons(t, &mut tendons)?;
    }
    if options.couplings == CouplingMode::Mimic {
        r.apply_mimic(&mut couplings);
    }
    for name in ["meshdir", "assetdir", "texturedir"] {
        if root
            .children_named("compiler")
            .any(|c| c.attr(name).is_some())
        {
            r.notes.push(format!(
                "<compiler {name}> read; meshes are not loaded (kinematics only)"
            ));
        }
    }
    let name = root
        .attr("model")
        .map(|a| a.value.clone())
        .unwrap_or_else(|| stem.to_string());
    let mut b = ModelBuilder::new(name.clone(), "world");
    // MuJoCo's frames are bodies and sites: no frame per joint (a joint's
    // frame is its body's, or the intermediate `BODY/JOINT` link's).
    b.set_joint_frames(false);
    r.rename_clashes();
    // A model error points at the element it names, else at <mujoco>.
    let located = |e: crate::model::ModelError| {
        let loc = r.element_of(&e).unwrap_or(root.loc);
        Raw::new(loc, ErrorKind::Model(e))
    };
    let mut ids: Vec<BodyId> = vec![b.root()];
    for l in &r.links {
        let id = b
            .add_body(ids[l.parent], l.joint.clone(), l.name.clone())
            .map_err(located)?;
        ids.push(id);
    }
    // MuJoCo numbers sites body by body (in body order), in file order
    // within a body.
    let mut order: Vec<usize> = (0..r.sites.len()).collect();
    order.sort_by_key(|&k| r.link_body[r.sites[k].1]);
    let sites: Vec<(String, usize, Transform)> = order
        .into_iter()
        .enumerate()
        .map(|(id, k)| {
            let (name, link, at, generated) = r.sites[k].clone();
            let name = if generated {
                format!("site#{id}")
            } else {
                name
            };
            (name, link, at)
        })
        .collect();
    // MuJoCo keeps sites and bodies apart; here both are frames, and a
    // frame's name finds the body first.
    let link_names: HashSet<&str> = std::iter::once("world")
        .chain(r.links.iter().map(|l| l.name.as_str()))
        .collect();
    let mut site_notes = Vec::new();
    for (site, _, _) in &sites {
        if link_names.contains(site.as_str()) {
            site_notes.push(format!(
                "site '{site}' has the name of a body: '{site}' is the body's frame, \
                 'tool:{site}' the site's"
            ));
        }
    }
    for (site, link, at) in &sites {
        b.add_frame(site.clone(), ids[*link], *at)
            .map_err(located)?;
    }
    let model = b.compile().map_err(located)?;
    r.notes.extend(site_notes);
    Ok(Mjcf {
        name,
        model,
        bodies: r.bodies,
        body_parents: r.body_parents,
        sites: sites.into_iter().map(|s| s.0).collect(),
        joints: r.joints,
        closures,
        couplings,
        tendons,
        mocap: r.mocap,
        files: files.list.iter().map(|f| f.display.clone()).collect(),
        notes: r.notes,
    })
}

fn keyword<'e>(a: &'e Attr, allowed: &'static str) -> Result<&'e str, Raw> {
    let v = a.value.trim();
    if allowed.split('|').any(|w| w == v) {
        Ok(v)
    } else {
        Err(Raw::new(
            a.loc,
            ErrorKind::Keyword {
                attr: a.name.clone(),
                value: v.chars().take(40).collect(),
                allowed,
            },
        ))
    }
}

fn boolean(a: &Attr) -> Result<bool, Raw> {
    Ok(keyword(a, "true|false")? == "true")
}

/// `<compiler>` settings; where several set one attribute the last wins.
fn read_compiler(root: &Elem) -> Result<Compiler, Raw> {
    let mut c = Compiler::default();
    for e in root.children_named("compiler") {
        if let Some(a) = e.attr("angle") {
            c.degree = keyword(a, "degree|radian")? == "degree";
        }
        if let Some(a) = e.attr("eulerseq") {
            let v = a.value.trim().as_bytes();
            if v.len() != 3 || !v.iter().all(|b| b"xyzXYZ".contains(b)) {
                return Err(Raw::new(
                    a.loc,
                    ErrorKind::Keyword {
                        attr: "eulerseq".into(),
                        value: a.value.chars().take(40).collect(),
                        allowed: "three letters of xyzXYZ",
                    },
                ));
            }
            c.eulerseq = [v[0], v[1], v[2]];
        }
        if let Some(a) = e.attr("autolimits") {
            c.autolimits = boolean(a)?;
        }
        if let Some(a) = e.attr("coordinate") {
            keyword(a, "local")?;
        }
    }
    Ok(c)
}

/// The point of a `pos` attribute of element `name`, refused there when a
/// coordinate is beyond what composes without overflow (else the error
/// would come when the model is compiled, pointing at the body).
fn position(a: &Attr, name: &str) -> Result<Vec3, Raw> {
    let v = orient::vec3(a)?;
    crate::model::check_size(&Transform::new(Rotation::IDENTITY, v), name, "pos")
        .map_err(|e| Raw::new(a.loc, ErrorKind::Model(e)))?;
    Ok(v)
}

/// `base`, or `base#2`, `base#3`, … : the first not in `taken`.
fn fresh_name(base: &str, taken: &HashSet<String>) -> String {
    if !taken.contains(base) {
        return base.to_string();
    }
    (2..)
        .map(|k| format!("{base}#{k}"))
        .find(|n| !taken.contains(n))
        .unwrap_or_default()
}

impl<'a> Reader<'a> {
    /// Renames the intermediate `BODY/JOINT` links whose name a body of
    /// the file has (a body named `x/j1` beside a body `x` with joints `j1`
    /// and `j2`): MuJoCo has no such links, so the file's name stays.
    fn rename_clashes(&mut self) {
        let mut taken: HashSet<String> = self.bodies.iter().cloned().collect();
        taken.extend(self.links.iter().map(|l| l.name.clone()));
        for i in 0..self.links.len() {
            let l = &self.links[i];
            if !l.generated || !self.bodies.contains(&l.name) {
                continue;
            }
            let fresh = fresh_name(&l.name, &taken);
            self.notes.push(format!(
                "the link between the joints of body '{}' would be called '{}', the name of a \
                 body: it is called '{fresh}' here",
                self.bodies[self.link_body[i + 1]],
                l.name
            ));
            taken.insert(fresh.clone());
            self.links[i].name = fresh;
        }
    }

    /// The element a model error names: a joint, a body (also through its
    /// `BODY/weld` joint or `BODY/JOINT` link) or a site.
    fn element_of(&self, e: &crate::model::ModelError) -> Option<Loc> {
        use crate::model::ModelError as M;
        let name = match e {
            M::DuplicateJoint(n) | M::DuplicateLink(n) | M::BadMimic(n) => n,
            M::BadAxis { joint, .. }
            | M::BadLimits { joint, .. }
            | M::UnknownMimicMaster { joint, .. }
            | M::MimicNotScalar { joint, .. }
            | M::MimicOverflow { joint, .. } => joint,
            M::BadTransform { name, .. } | M::TooLarge { name, .. } => name,
            M::MimicCycle(names) => names.first()?,
            _ => return None,
        };
        let body = name.split('/').next().unwrap_or(name);
        let joint = name.rsplit('/').next().unwrap_or(name);
        self.first_joint
            .get(name)
            .or_else(|| self.first_site.get(name))
            .or_else(|| self.first_body.get(name))
            .or_else(|| self.first_joint.get(joint))
            .or_else(|| self.first_body.get(body))
            .copied()
    }

    fn at(&self, loc: Loc) -> String {
        where_is(self.files, loc)
    }

    fn read_defaults(&mut self, d: &'a Elem, parent: usize, top: bool) -> Result<(), Raw> {
        let index = if top {
            0
        } else {
            let Some(name) = d.attr("class") else {
                return Err(Raw::new(d.loc, ErrorKind::Missing("class")));
            };
            if self.class_of.contains_key(name.value.as_str()) {
                return Err(Raw::new(
                    name.loc,
                    ErrorKind::DuplicateClass(name.value.clone()),
                ));
            }
            self.classes.push(Class {
                parent: Some(parent),
                elems: Vec::new(),
            });
            let i = self.classes.len() - 1;
            self.class_of.insert(name.value.as_str(), i);
            i
        };
        for c in &d.children {
            if c.name == "default" {
                self.read_defaults(c, index, false)?;
            } else {
                self.classes[index].elems.push(c);
            }
        }
        Ok(())
    }

    /// The class an element uses: its `class`, else the one it inherits.
    fn class(&self, e: &Elem, inherited: usize, attr: &str) -> Result<usize, Raw> {
        match e.attr(attr) {
            Some(a) => self
                .class_of
                .get(a.value.as_str())
                .copied()
                .ok_or_else(|| Raw::new(a.loc, ErrorKind::UnknownClass(a.value.clone()))),
            None => Ok(inherited),
        }
    }

    /// The attribute on the element, else from its class and the classes above.
    fn get(&self, e: &'a Elem, kind: &str, class: Option<usize>, name: &str) -> Option<&'a Attr> {
        if let Some(a) = e.attr(name) {
            return Some(a);
        }
        let mut cur = class;
        while let Some(c) = cur {
            for d in self.classes[c].elems.iter().rev() {
                if d.name == kind {
                    if let Some(a) = d.attr(name) {
                        return Some(a);
                    }
                }
            }
            cur = self.classes[c].parent;
        }
        None
    }

    /// The orientation: the element's own form, else its classes'.
    fn rotation(&self, e: &'a Elem, kind: &str, class: Option<usize>) -> Result<Rotation, Raw> {
        let own: Vec<&Attr> = FORMS.iter().filter_map(|f| e.attr(f)).collect();
        let forms = if own.is_empty() {
            let mut found = Vec::new();
            let mut cur = class;
            while let Some(c) = cur {
                for d in self.classes[c]
                    .elems
                    .iter()
                    .rev()
                    .filter(|d| d.name == kind)
                {
                    found = FORMS.iter().filter_map(|f| d.attr(f)).collect();
                    if !found.is_empty() {
                        break;
                    }
                }
                if !found.is_empty() {
                    break;
                }
                cur = self.classes[c].parent;
            }
            found
        } else {
            own
        };
        if forms.len() > 1 {
            return Err(Raw::new(
                forms[1].loc,
                ErrorKind::TwoOrientations(forms[0].name.clone(), forms[1].name.clone()),
            ));
        }
        match forms.first() {
            Some(a) => orient::rotation(a, &self.compiler),
            None => Ok(Rotation::IDENTITY),
        }
    }

    /// `pos` and the orientation of an element (`fromto` first, where allowed).
    fn pose(&self, e: &'a Elem, kind: &str, class: Option<usize>) -> Result<Transform, Raw> {
        if matches!(kind, "site" | "geom") {
            if let Some(a) = self.get(e, kind, class, "fromto") {
                // As MuJoCo: a segment is a shape's axis, and it says the pose.
                let shape = self
                    .get(e, kind, class, "type")
                    .map_or("sphere", |t| t.value.trim());
                if !matches!(shape, "capsule" | "cylinder" | "box" | "ellipsoid") {
                    return Err(Raw::new(
                        a.loc,
                        ErrorKind::FromtoType(shape.chars().take(40).collect()),
                    ));
                }
                // As MuJoCo: a `pos` other than zero, the element's or its
                // class's, is an error ("both pos and fromto defined"); an
                // orientation, or `pos="0 0 0"`, yields to the segment.
                if let Some(p) = self.get(e, kind, class, "pos") {
                    let at = position(p, e.attr("name").map_or(kind, |n| n.value.as_str()))?;
                    if at != [0.0; 3] {
                        return Err(Raw::new(p.loc, ErrorKind::FromtoAndPose(p.name.clone())));
                    }
                }
                // A midpoint too far to compose is an error at `fromto`.
                let t = orient::fromto(a)?;
                let name = e.attr("name").map_or(kind, |n| n.value.as_str());
                crate::model::check_size(&t, name, "fromto")
                    .map_err(|err| Raw::new(a.loc, ErrorKind::Model(err)))?;
                return Ok(t);
            }
        }
        let pos = match self.get(e, kind, class, "pos") {
            Some(a) => position(a, e.attr("name").map_or(kind, |n| n.value.as_str()))?,
            None => [0.0; 3],
        };
        Ok(Transform::new(self.rotation(e, kind, class)?, pos))
    }

    /// The children of a body, the world or a frame: bodies, frames, sites;
    /// geoms and cameras are checked. `link` is the link they ride on,
    /// `at` the pose of `e`'s frame in it.
    fn children(
        &mut self,
        e: &'a Elem,
        link: usize,
        at: Transform,
        class: usize,
        world: bool,
        depth: usize,
    ) -> Result<(), Raw> {
        for c in &e.children {
            match c.name.as_str() {
                "body" => self.body(c, link, at, class, world, depth + 1)?,
                "frame" => {
                    let fclass = self.class(c, class, "childclass")?;
                    let f = at * self.pose(c, "frame", None)?;
                    self.children(c, link, f, fclass, world, depth + 1)?;
                }
                "site" => {
                    let sclass = self.class(c, class, "class")?;
                    let pose = at * self.pose(c, "site", Some(sclass))?;
                    // Unnamed sites are numbered once all are in MuJoCo's order.
                    let generated = c.attr("name").is_none_or(|a| a.value.is_empty());
                    let name = if generated {
                        format!("site#unnamed{}", self.sites.len())
                    } else {
                        self.unique_name(c, "site", 0)?
                    };
                    let body = self.bodies[self.body_of_link(link)].clone();
                    self.site_body.insert(name.clone(), body);
                    self.sites.push((name, link, pose, generated));
                }
                "geom" | "camera" | "light" => {
                    let gclass = self.class(c, class, "class")?;
                    self.pose(c, &c.name, Some(gclass))?;
                }
                "joint" | "freejoint" if world => {
                    return Err(Raw::new(c.loc, ErrorKind::WorldJoint));
                }
                g if GENERATORS.contains(&g) => {
                    return Err(Raw::new(c.loc, ErrorKind::Unsupported(g.to_string())))
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The MuJoCo body (index into `bodies`) whose frame `link` is.
    fn body_of_link(&self, link: usize) -> usize {
        self.link_body.get(link).copied().unwrap_or(0)
    }

    /// The element's name, or `kind#id`; a name used twice is an error.
    fn unique_name(&mut self, e: &Elem, kind: &'static str, id: usize) -> Result<String, Raw> {
        let (name, loc) = match e.attr("name") {
            Some(a) if !a.value.is_empty() => (a.value.clone(), a.loc),
            _ => (format!("{kind}#{id}"), e.loc),
        };
        let seen = match kind {
            "body" => &mut self.first_body,
            "joint" => &mut self.first_joint,
            _ => &mut self.first_site,
        };
        if let Some(first) = seen.get(&name) {
            let first = *first;
            return Err(Raw::new(
                loc,
                ErrorKind::DuplicateName {
                    what: kind,
                    name,
                    first: self.at(first),
                },
            ));
        }
        seen.insert(name.clone(), loc);
        Ok(name)
    }

    /// The joints of a body (its own and those of its frames), in order,
    /// with the pose of their frame in the body and their class.
    fn gather_joints(
        &self,
        e: &'a Elem,
        at: Transform,
        class: usize,
        out: &mut Vec<(&'a Elem, Transform, usize)>,
    ) -> Result<(), Raw> {
        for c in &e.children {
            match c.name.as_str() {
                "joint" | "freejoint" => {
                    let jclass = self.class(c, class, "class")?;
                    out.push((c, at, jclass));
                }
                "frame" => {
                    let fclass = self.class(c, class, "childclass")?;
                    let f = at * self.pose(c, "frame", None)?;
                    self.gather_joints(c, f, fclass, out)?;
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn body(
        &mut self,
        e: &'a Elem,
        parent: usize,
        at: Transform,
        inherited: usize,
        parent_is_world: bool,
        depth: usize,
    ) -> Result<(), Raw> {
        if depth > super::MAX_NESTING {
            return Err(Raw::new(e.loc, ErrorKind::TooDeep(super::MAX_NESTING)));
        }
        let class = self.class(e, inherited, "childclass")?;
        let id = self.bodies.len();
        let name = self.unique_name(e, "body", id)?;
        self.bodies.push(name.clone());
        self.body_parents.push(self.body_of_link(parent));
        let pose = at * self.pose(e, "body", None)?;
        let mut joints = Vec::new();
        self.gather_joints(e, Transform::IDENTITY, class, &mut joints)?;
        let mocap = match e.attr("mocap") {
            Some(a) => boolean(a)?,
            None => false,
        };
        if mocap {
            if !parent_is_world || !joints.is_empty() {
                return Err(Raw::new(e.loc, ErrorKind::BadMocap(name)));
            }
            self.mocap.push(name.clone());
        }
        let mut link = parent;
        let mut pending = pose;
        if joints.is_empty() {
            self.links.push(LinkSpec {
                parent,
                joint: JointSpec::new(format!("{name}/weld"), JointType::Fixed, pose),
                name: name.clone(),
                generated: false,
            });
            self.link_body.push(id);
            link = self.links.len();
        }
        let count = joints.len();
        for (k, (j, frame, jclass)) in joints.into_iter().enumerate() {
            let jid = self.joints.len();
            let jname = self.unique_name(j, "joint", jid)?;
            let kind = if j.name == "freejoint" {
                "free"
            } else {
                match self.get(j, "joint", Some(jclass), "type") {
                    Some(a) => keyword(a, "hinge|slide|ball|free")?,
                    None => "hinge",
                }
            };
            let kind: &'static str = match kind {
                "hinge" => "hinge",
                "slide" => "slide",
                "ball" => "ball",
                _ => "free",
            };
            let jget = |n: &str| {
                if j.name == "freejoint" {
                    None
                } else {
                    self.get(j, "joint", Some(jclass), n)
                }
            };
            let pos = match jget("pos") {
                Some(a) => frame.transform_point(position(a, &jname)?),
                None => frame.translation,
            };
            let axis = match jget("axis") {
                Some(a) => {
                    let v = orient::vec3(a)?;
                    crate::math::direction(v)
                        .ok_or_else(|| Raw::new(a.loc, ErrorKind::ZeroLength("axis".into())))?
                }
                None => [0.0, 0.0, 1.0],
            };
            let axis = frame.rotation.apply(axis);
            let angular = kind == "hinge";
            let reference = match jget("ref") {
                Some(a) if matches!(kind, "hinge" | "slide") => {
                    let v = orient::numbers(a, 1)?[0];
                    if angular {
                        self.compiler.angle(v)
                    } else {
                        v
                    }
                }
                _ => 0.0,
            };
            let limits = self.limits(j, &jname, kind, &jget)?;
            let trans = |p: Vec3| Transform::new(Rotation::IDENTITY, p);
            let neg = |p: Vec3| [-p[0], -p[1], -p[2]];
            let (spec, qpos0) = match kind {
                "hinge" => {
                    let mut s = JointSpec::new(
                        jname.clone(),
                        JointType::Revolute { axis },
                        pending * trans(pos),
                    );
                    s.post = Transform::from_rotation(Rotation::from_axis_angle(axis, -reference))
                        * trans(neg(pos));
                    s.limits = limits;
                    (s, vec![reference])
                }
                "slide" => {
                    let mut s =
                        JointSpec::new(jname.clone(), JointType::Prismatic { axis }, pending);
                    s.post = trans(crate::math::scale(axis, -reference));
                    s.limits = limits;
                    (s, vec![reference])
                }
                "ball" => {
                    let mut s = JointSpec::new(
                        jname.clone(),
                        JointType::Ball {
                            order: QuaternionOrder::WXyz,
                        },
                        pending * trans(pos),
                    );
                    s.post = trans(neg(pos));
                    (s, vec![1.0, 0.0, 0.0, 0.0])
                }
                _ => {
                    if !parent_is_world {
                        return Err(Raw::new(j.loc, ErrorKind::NestedFree(jname)));
                    }
                    if count > 1 {
                        return Err(Raw::new(j.loc, ErrorKind::FreeNotAlone(jname)));
                    }
                    let q = pose.rotation.to_quaternion();
                    let t = pose.translation;
                    let s = JointSpec::new(
                        jname.clone(),
                        JointType::Free {
                            order: QuaternionOrder::WXyz,
                        },
                        Transform::IDENTITY,
                    );
                    (s, vec![t[0], t[1], t[2], q.w, q.x, q.y, q.z])
                }
            };
            pending = Transform::IDENTITY;
            let link_name = if k + 1 == count {
                name.clone()
            } else {
                format!("{name}/{jname}")
            };
            self.links.push(LinkSpec {
                parent: link,
                joint: spec,
                name: link_name,
                generated: k + 1 < count,
            });
            self.link_body.push(id);
            link = self.links.len();
            self.joints.push(JointInfo {
                name: jname,
                kind,
                body: name.clone(),
                qpos_address: self.qpos,
                qpos0: qpos0.clone(),
            });
            self.read_joints.push(ReadJoint {
                link: link - 1,
                kind,
                qpos0,
            });
            self.qpos += match kind {
                "ball" => 4,
                "free" => 7,
                _ => 1,
            };
        }
        self.body_link.insert(name, link);
        self.children(e, link, Transform::IDENTITY, class, false, depth)
    }

    /// The limits of a hinge or slide, by `limited`, `range` and autolimits.
    fn limits(
        &self,
        j: &Elem,
        name: &str,
        kind: &str,
        get: &dyn Fn(&str) -> Option<&'a Attr>,
    ) -> Result<Option<Limits>, Raw> {
        let range = get("range");
        if kind == "ball" {
            // MuJoCo limits a ball's rotation angle to range[1] and wants
            // range[0] = 0; fkin samples balls freely and checks only that.
            let limited = match get("limited") {
                Some(a) => keyword(a, "true|false|auto")? != "false",
                None => self.compiler.autolimits,
            };
            if let (true, Some(a)) = (limited, range) {
                let v = orient::numbers(a, 2)?;
                if v[0] != 0.0 {
                    return Err(Raw::new(a.loc, ErrorKind::BallRange(name.to_string())));
                }
            }
        }
        if !matches!(kind, "hinge" | "slide") {
            return Ok(None);
        }
        let limited = match get("limited") {
            Some(a) => keyword(a, "true|false|auto")?,
            None => "auto",
        };
        let limited = match (limited, range) {
            ("true", _) => true,
            ("false", _) => false,
            (_, None) => false,
            (_, Some(a)) => {
                if !self.compiler.autolimits {
                    return Err(Raw::new(a.loc, ErrorKind::AutoLimits(name.to_string())));
                }
                true
            }
        };
        if !limited {
            return Ok(None);
        }
        let (lo, hi, loc) = match range {
            Some(a) => {
                let v = orient::numbers(a, 2)?;
                (v[0], v[1], a.loc)
            }
            None => (0.0, 0.0, j.loc),
        };
        if lo >= hi {
            return Err(Raw::new(
                loc,
                ErrorKind::BadRange {
                    joint: name.to_string(),
                    lower: lo,
                    upper: hi,
                },
            ));
        }
        let (lo, hi) = if kind == "hinge" {
            (self.compiler.angle(lo), self.compiler.angle(hi))
        } else {
            (lo, hi)
        };
        Ok(Some(Limits::new(lo, hi)))
    }

    fn name_of(e: &Elem) -> Option<String> {
        e.attr("name").map(|a| a.value.clone())
    }

    fn known(&self, a: &Attr, what: &'static str) -> Result<String, Raw> {
        let ok = match what {
            "joint" => self.first_joint.contains_key(&a.value),
            "body" => self.body_link.contains_key(&a.value),
            "site" => self.site_body.contains_key(&a.value),
            _ => true,
        };
        if ok {
            Ok(a.value.clone())
        } else {
            Err(Raw::new(
                a.loc,
                ErrorKind::Unknown {
                    what,
                    name: a.value.clone(),
                },
            ))
        }
    }

    fn equalities(
        &mut self,
        eq: &'a Elem,
        couplings: &mut Vec<Coupling>,
        closures: &mut Vec<LoopClosure>,
        tendons: &mut Vec<Tendon>,
    ) -> Result<(), Raw> {
        for c in &eq.children {
            let active = match c.attr("active") {
                Some(a) => boolean(a)?,
                None => true,
            };
            match c.name.as_str() {
                "joint" => {
                    let Some(j1) = c.attr("joint1") else {
                        return Err(Raw::new(c.loc, ErrorKind::Missing("joint1")));
                    };
                    let follower = self.known(j1, "joint")?;
                    let master = c
                        .attr("joint2")
                        .map(|a| self.known(a, "joint"))
                        .transpose()?;
                    let mut polycoef = [0.0, 1.0, 0.0, 0.0, 0.0];
                    if let Some(a) = c.attr("polycoef") {
                        let v = orient::all_numbers(a)?;
                        if v.len() > 5 {
                            return Err(Raw::new(
                                a.loc,
                                ErrorKind::Count {
                                    attr: "polycoef".into(),
                                    expected: 5,
                                    got: v.len(),
                                },
                            ));
                        }
                        polycoef = [0.0; 5];
                        polycoef[..v.len()].copy_from_slice(&v);
                    }
                    couplings.push(Coupling {
                        name: Self::name_of(c),
                        follower,
                        master,
                        polycoef,
                        active,
                        mimic: false,
                        at: self.at(c.loc),
                    });
                }
                "connect" | "weld" => {
                    let end = |b: &str, s: &str| -> Result<String, Raw> {
                        if let Some(a) = c.attr(b) {
                            return self.known(a, "body");
                        }
                        if let Some(a) = c.attr(s) {
                            let site = self.known(a, "site")?;
                            let body = self.site_body.get(&site).cloned().unwrap_or_default();
                            return Ok(format!("{body} (site {site})"));
                        }
                        Ok("world".to_string())
                    };
                    if c.attr("body1").is_none() && c.attr("site1").is_none() {
                        return Err(Raw::new(c.loc, ErrorKind::Missing("body1")));
                    }
                    closures.push(LoopClosure {
                        name: Self::name_of(c),
                        kind: c.name.clone(),
                        bodies: [end("body1", "site1")?, end("body2", "site2")?],
                        active,
                        at: self.at(c.loc),
                    });
                }
                "tendon" => {
                    let terms = ["tendon1", "tendon2"]
                        .iter()
                        .filter_map(|t| c.attr(t))
                        .map(|a| (a.value.clone(), 0.0))
                        .collect();
                    tendons.push(Tendon {
                        name: Self::name_of(c),
                        kind: "equality",
                        terms,
                        at: self.at(c.loc),
                    });
                }
                other => self.notes.push(format!(
                    "{}: <equality><{other}> is not a kinematic relation fkin models; ignored",
                    self.at(c.loc)
                )),
            }
        }
        Ok(())
    }

    fn tendons(&mut self, t: &'a Elem, out: &mut Vec<Tendon>) -> Result<(), Raw> {
        for c in &t.children {
            match c.name.as_str() {
                "fixed" => {
                    let mut terms = Vec::new();
                    for j in c.children_named("joint") {
                        let Some(a) = j.attr("joint") else {
                            return Err(Raw::new(j.loc, ErrorKind::Missing("joint")));
                        };
                        let name = self.known(a, "joint")?;
                        let coef = match j.attr("coef") {
                            Some(a) => orient::numbers(a, 1)?[0],
                            None => 1.0,
                        };
                        terms.push((name, coef));
                    }
                    out.push(Tendon {
                        name: Self::name_of(c),
                        kind: "fixed",
                        terms,
                        at: self.at(c.loc),
                    });
                }
                "spatial" => {
                    let terms = c
                        .children
                        .iter()
                        .filter_map(|s| s.attr("site").or_else(|| s.attr("geom")))
                        .map(|a| (a.value.clone(), 0.0))
                        .collect();
                    out.push(Tendon {
                        name: Self::name_of(c),
                        kind: "spatial",
                        terms,
                        at: self.at(c.loc),
                    });
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Active linear couplings between two hinges or slides become mimic
    /// joints: `q₁ = a1 · q₂ + (a0 + q0₁ − a1 · q0₂)`.
    fn apply_mimic(&mut self, couplings: &mut [Coupling]) {
        let index: HashMap<String, usize> = self
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.clone(), i))
            .collect();
        for c in couplings.iter_mut() {
            let Some(master) = &c.master else { continue };
            let (Some(&f), Some(&m)) = (index.get(&c.follower), index.get(master)) else {
                continue;
            };
            let scalar = |k: usize| matches!(self.read_joints[k].kind, "hinge" | "slide");
            let link = self.read_joints[f].link;
            if !c.active
                || !c.is_linear()
                || !scalar(f)
                || !scalar(m)
                || f == m
                || self.links[link].joint.mimic.is_some()
            {
                continue;
            }
            let [a0, a1, ..] = c.polycoef;
            let (y0, x0) = (self.read_joints[f].qpos0[0], self.read_joints[m].qpos0[0]);
            self.links[link].joint.mimic = Some(MimicSpec {
                master: master.clone(),
                multiplier: a1,
                offset: a0 + y0 - a1 * x0,
            });
            c.mimic = true;
        }
    }
}
