//! SDFormat XML → a flat [`Document`]: every model scope, link, joint and
//! frame of the chosen model, with `<include>`s read in place. Names are
//! scoped (`inner::link`); poses are kept as written (resolved in `build`).

use std::path::{Path, PathBuf};
use std::rc::Rc;

use roxmltree::Node;

use super::{locate, ErrorKind, Options, SdfError, WarningKind};
use super::{MAX_FILES, MAX_FILE_BYTES, MAX_INCLUDE_DEPTH, MAX_NESTING};
use crate::math::{Quaternion, Rotation, Transform, Vec3};

/// The deepest nesting of models, across includes.
const MAX_MODEL_DEPTH: usize = 64;

/// The most XML nodes read from one file (a robot needs thousands).
const MAX_NODES: u32 = 4_000_000;

/// A place: a file read and a byte offset in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Pos {
    pub file: usize,
    pub offset: usize,
}

pub(crate) struct SourceFile {
    pub name: String,
    pub text: Rc<str>,
    pub path: Option<PathBuf>,
    pub included_at: Option<Pos>,
}

pub(crate) enum Input {
    Path(PathBuf),
    Text(String, String),
}

/// `1.minor`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Version(pub u32);

impl Version {
    /// Whether the pose and frame semantics of 1.7+ apply.
    pub fn frames(self) -> bool {
        self.0 >= 7
    }
}

/// A name written in the file, with where.
pub(crate) type Named = (String, Pos);

pub(crate) struct PoseEl {
    pub value: Transform,
    pub relative_to: Option<Named>,
}

pub(crate) struct Scope {
    /// Scoped name of the model (`outer::inner`; the top model's own name).
    pub name: String,
    /// Prefix of the names inside (`""` for the top model, `inner::`).
    pub prefix: String,
    pub parent: Option<usize>,
    pub version: Version,
    pub pose: Option<PoseEl>,
    pub canonical: Option<Named>,
    pub is_static: bool,
    pub at: Pos,
}

pub(crate) struct Link {
    pub name: String,
    pub scope: usize,
    pub pose: Option<PoseEl>,
    pub at: Pos,
}

pub(crate) struct MimicEl {
    pub leader: Named,
    pub axis2: bool,
    pub multiplier: f64,
    pub offset: f64,
    pub reference: f64,
}

pub(crate) struct AxisEl {
    pub xyz: Vec3,
    pub xyz_at: Pos,
    pub expressed_in: Option<Named>,
    pub model_frame: bool,
    pub limit: (f64, f64),
    pub limit_at: Pos,
    pub mimic: Option<MimicEl>,
}

pub(crate) struct JointEl {
    pub name: String,
    pub scope: usize,
    pub kind: String,
    pub kind_at: Pos,
    pub parent: Named,
    pub child: Named,
    pub pose: Option<PoseEl>,
    pub axis: Option<AxisEl>,
    pub axis2: Option<AxisEl>,
    /// Metres per radian, right-handed.
    pub pitch: f64,
    pub at: Pos,
}

pub(crate) struct FrameEl {
    pub name: String,
    pub scope: usize,
    pub attached_to: Option<Named>,
    pub pose: Option<PoseEl>,
    pub at: Pos,
}

#[derive(Default)]
pub(crate) struct Document {
    pub scopes: Vec<Scope>,
    pub links: Vec<Link>,
    pub joints: Vec<JointEl>,
    pub frames: Vec<FrameEl>,
}

pub(crate) struct Context<'o> {
    pub options: &'o Options,
    pub files: Vec<SourceFile>,
    /// Files of the include chain being read (indices into `files`).
    stack: Vec<usize>,
    pub warnings: Vec<(Pos, WarningKind)>,
    pub top_version: String,
}

#[derive(Default)]
struct Overrides {
    name: Option<String>,
    pose: Option<PoseEl>,
    is_static: Option<bool>,
}

type Res<T> = Result<T, SdfError>;

fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    // Namespaced elements (`drake:...`) are extensions: not read.
    node.children()
        .filter(|c| c.is_element() && c.tag_name().namespace().is_none())
}

fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    elements(node).find(|c| c.tag_name().name() == name)
}

impl<'o> Context<'o> {
    pub fn new(options: &'o Options) -> Self {
        Context {
            options,
            files: Vec::new(),
            stack: Vec::new(),
            warnings: Vec::new(),
            top_version: String::new(),
        }
    }

    /// An error at `at`, with the include chain that led there.
    pub fn err(&self, at: Pos, kind: ErrorKind) -> SdfError {
        let f = &self.files[at.file];
        let mut included_from = Vec::new();
        let mut up = f.included_at;
        while let Some(p) = up {
            let g = &self.files[p.file];
            included_from.push(locate(&g.text, &g.name, p.offset));
            up = g.included_at;
        }
        SdfError {
            location: locate(&f.text, &f.name, at.offset),
            included_from,
            kind: Box::new(kind),
        }
    }

    fn io_error(&self, at: Option<Pos>, path: &Path, why: String) -> SdfError {
        let kind = ErrorKind::Io {
            path: path.display().to_string(),
            why,
        };
        match at {
            Some(p) => self.err(p, kind),
            None => SdfError {
                location: super::Location {
                    file: path.display().to_string(),
                    line: 1,
                    column: 1,
                    ..super::Location::default()
                },
                included_from: Vec::new(),
                kind: Box::new(kind),
            },
        }
    }

    fn pos(&self, file: usize, node: Node) -> Pos {
        Pos {
            file,
            offset: node.range().start,
        }
    }

    /// Reads a file into `files`.
    fn load(&mut self, path: &Path, at: Option<Pos>) -> Res<usize> {
        if self.files.len() >= MAX_FILES {
            let p = at.unwrap_or(Pos { file: 0, offset: 0 });
            return Err(self.err(p, ErrorKind::TooManyFiles(MAX_FILES)));
        }
        let meta = std::fs::metadata(path).map_err(|e| self.io_error(at, path, e.to_string()))?;
        if meta.len() > MAX_FILE_BYTES as u64 {
            let kind = ErrorKind::TooLarge(meta.len());
            return Err(match at {
                Some(p) => self.err(p, kind),
                None => {
                    let mut e = self.io_error(None, path, String::new());
                    e.kind = Box::new(kind);
                    e
                }
            });
        }
        let bytes = crate::files::read_bounded(path, MAX_FILE_BYTES as u64)
            .map_err(|e| self.io_error(at, path, e.to_string()))?
            .ok_or_else(|| {
                let why = format!(
                    "more than {} MiB (a device or an endless stream?)",
                    MAX_FILE_BYTES >> 20
                );
                self.io_error(at, path, why)
            })?;
        // Not UTF-8: the text read lossily (the same up to the first bad
        // byte) gives that byte's line for the message.
        let (text, not_utf8) = match String::from_utf8(bytes) {
            Ok(text) => (text, None),
            Err(e) => {
                let (_, _, what) = crate::diagnostic::not_utf8(&e);
                let offset = e.utf8_error().valid_up_to();
                let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
                (text, Some((offset, ErrorKind::NotUtf8(what))))
            }
        };
        self.files.push(SourceFile {
            name: path.display().to_string(),
            text: Rc::from(text),
            path: Some(std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())),
            included_at: at,
        });
        let index = self.files.len() - 1;
        if let Some((offset, kind)) = not_utf8 {
            return Err(self.err(
                Pos {
                    file: index,
                    offset,
                },
                kind,
            ));
        }
        Ok(index)
    }

    /// Parses file `index` and returns its `<sdf>` element's version.
    fn parse<'t>(&self, index: usize, text: &'t str) -> Res<(roxmltree::Document<'t>, Version)> {
        let at = |offset| Pos {
            file: index,
            offset,
        };
        if let Some(offset) = too_deep(text) {
            return Err(self.err(at(offset), ErrorKind::TooDeep(MAX_NESTING)));
        }
        let options = roxmltree::ParsingOptions {
            allow_dtd: true,
            nodes_limit: MAX_NODES,
        };
        let xml = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
            // A file cut short is reported where its text ends, not at 1:1.
            let p = e.pos();
            let offset = crate::xml_depth::end_of_text_error(text, &e)
                .unwrap_or_else(|| offset_of(text, p.row as usize, p.col as usize));
            self.err(at(offset), ErrorKind::Xml(crate::xml_depth::message(&e)))
        })?;
        let root = xml.root_element();
        if root.tag_name().name() != "sdf" {
            return Err(self.err(
                at(root.range().start),
                ErrorKind::NotSdf(root.tag_name().name().to_string()),
            ));
        }
        let Some(v) = root.attribute_node("version") else {
            return Err(self.err(
                at(root.range().start),
                ErrorKind::MissingAttribute {
                    element: "sdf".into(),
                    attribute: "version",
                },
            ));
        };
        let version = match v.value().trim().split_once('.') {
            Some(("1", minor)) => match minor.parse::<u32>() {
                Ok(m @ 4..=9) => Some(Version(m)),
                _ => None,
            },
            _ => None,
        };
        let Some(version) = version else {
            return Err(self.err(
                at(v.range_value().start),
                ErrorKind::UnsupportedVersion(v.value().to_string()),
            ));
        };
        Ok((xml, version))
    }

    pub fn read_top(&mut self, input: Input) -> Res<Document> {
        let index = match input {
            Input::Path(p) => self.load(&p, None)?,
            Input::Text(name, text) => {
                let path = PathBuf::from(&name);
                self.files.push(SourceFile {
                    name,
                    text: Rc::from(text),
                    path: Some(std::fs::canonicalize(&path).unwrap_or(path)),
                    included_at: None,
                });
                0
            }
        };
        let text = self.files[index].text.clone();
        let (xml, version) = self.parse(index, &text)?;
        self.top_version = format!("1.{}", version.0);
        let root = xml.root_element();
        // Candidates: models of the <sdf>, and models and includes of its worlds.
        let mut candidates: Vec<(String, Node)> = Vec::new();
        for c in elements(root) {
            match c.tag_name().name() {
                "model" => candidates.push((self.model_name(index, c)?, c)),
                "world" => {
                    for m in elements(c) {
                        match m.tag_name().name() {
                            "model" => candidates.push((self.model_name(index, m)?, m)),
                            "include" => {
                                if let Some(name) = self.included_name(index, m, version)? {
                                    candidates.push((name, m));
                                }
                            }
                            _ => {}
                        }
                    }
                }
                _ => {}
            }
        }
        let names: Vec<String> = candidates.iter().map(|c| c.0.clone()).collect();
        for (k, (name, node)) in candidates.iter().enumerate() {
            if candidates[..k].iter().any(|c| c.0 == *name) {
                return Err(self.err(
                    self.pos(index, *node),
                    ErrorKind::DuplicateName {
                        name: name.clone(),
                        model: "the world".into(),
                        first: "model",
                        second: "model",
                    },
                ));
            }
        }
        let chosen = match &self.options.model {
            Some(wanted) => candidates.iter().find(|c| c.0 == *wanted).ok_or_else(|| {
                self.err(
                    self.pos(index, root),
                    ErrorKind::NoSuchModel {
                        wanted: wanted.clone(),
                        candidates: names.clone(),
                    },
                )
            })?,
            None => match candidates.len() {
                0 => return Err(self.err(self.pos(index, root), ErrorKind::NoModel)),
                1 => &candidates[0],
                _ => return Err(self.err(self.pos(index, root), ErrorKind::SeveralModels(names))),
            },
        };
        let node = chosen.1;
        self.stack.push(index);
        let mut doc = Document::default();
        let in_world = node.parent_element().map(|p| p.tag_name().name()) == Some("world");
        if node.tag_name().name() == "include" {
            self.read_include(&mut doc, node, index, None, version)?;
        } else {
            self.read_model(&mut doc, node, index, None, Overrides::default(), version)?;
        }
        if !in_world {
            if let Some(PoseEl {
                relative_to: Some((r, at)),
                ..
            }) = &doc.scopes[0].pose
            {
                return Err(self.err(
                    *at,
                    ErrorKind::Unsupported(format!(
                        "the top model's <pose relative_to=\"{r}\">: relative_to must be left empty there (the pose places the model in the world)"
                    )),
                ));
            }
        }
        if in_world {
            if let Some(PoseEl {
                relative_to: Some((r, at)),
                ..
            }) = &doc.scopes[0].pose
            {
                if r != "world" {
                    return Err(self.err(
                        *at,
                        ErrorKind::Unsupported(format!(
                            "a model placed relative_to=\"{r}\" in a <world> is not read: fkin places the chosen model in the world frame (relative_to=\"world\")"
                        )),
                    ));
                }
            }
        }
        Ok(doc)
    }

    fn model_name(&self, file: usize, node: Node) -> Res<String> {
        node.attribute("name").map(str::to_string).ok_or_else(|| {
            self.err(
                self.pos(file, node),
                ErrorKind::MissingAttribute {
                    element: "model".into(),
                    attribute: "name",
                },
            )
        })
    }

    /// The name of the model a world's `<include>` brings (its `<name>`, or
    /// the included model's); `None` when the file holds no model (Gazebo's
    /// `model://sun` is a `<light>`), which is no candidate.
    fn included_name(&mut self, file: usize, node: Node, version: Version) -> Res<Option<String>> {
        let before = self.files.len();
        let (index, _) = self.open_include(file, node, version)?;
        let text = self.files[index].text.clone();
        let (xml, _) = self.parse(index, &text)?;
        let name = match child(xml.root_element(), "model") {
            Some(m) => match child(node, "name") {
                Some(n) => Some(n.text().unwrap_or("").trim().to_string()),
                None => Some(self.model_name(index, m)?),
            },
            None => None,
        };
        // Read again when chosen: keep the file list to what is used.
        self.files.truncate(before);
        Ok(name)
    }

    fn read_model(
        &mut self,
        doc: &mut Document,
        node: Node,
        file: usize,
        parent: Option<usize>,
        ov: Overrides,
        version: Version,
    ) -> Res<usize> {
        let local = match ov.name {
            Some(n) => n,
            None => self.model_name(file, node)?,
        };
        let at = self.pos(file, node);
        self.check_name(node, file, &local, "model")?;
        if let Some(a) = node.attribute_node("placement_frame") {
            return Err(self.err(
                Pos {
                    file,
                    offset: a.range().start,
                },
                ErrorKind::Unsupported(
                    "placement_frame is not read: give the model's <pose> of its __model__ frame"
                        .into(),
                ),
            ));
        }
        let mut depth = 0;
        let mut up = parent;
        while let Some(p) = up {
            depth += 1;
            up = doc.scopes[p].parent;
        }
        if depth > MAX_MODEL_DEPTH {
            return Err(self.err(at, ErrorKind::TooDeep(MAX_MODEL_DEPTH)));
        }
        let (name, prefix) = match parent {
            None => (local.clone(), String::new()),
            Some(p) => {
                let name = format!("{}{local}", doc.scopes[p].prefix);
                let prefix = format!("{name}::");
                (name, prefix)
            }
        };
        let canonical = node
            .attribute_node("canonical_link")
            .filter(|a| !a.value().is_empty())
            .map(|a| {
                (
                    a.value().to_string(),
                    Pos {
                        file,
                        offset: a.range_value().start,
                    },
                )
            });
        let index = doc.scopes.len();
        doc.scopes.push(Scope {
            name,
            prefix,
            parent,
            version,
            pose: None,
            canonical,
            is_static: false,
            at,
        });
        let mut pose = ov.pose;
        let mut is_static = None;
        for c in elements(node) {
            match c.tag_name().name() {
                "pose" if pose.is_none() => pose = Some(self.read_pose(c, file, version)?),
                "static" if is_static.is_none() => is_static = Some(self.read_bool(c, file)?),
                "link" => {
                    let name = self.req_attr(c, file, "name")?;
                    self.check_name(c, file, &name, "link")?;
                    self.unique_children(c, file, &name)?;
                    let pose = match child(c, "pose") {
                        Some(p) => Some(self.read_pose(p, file, version)?),
                        None => None,
                    };
                    doc.links.push(Link {
                        name: format!("{}{name}", doc.scopes[index].prefix),
                        scope: index,
                        pose,
                        at: self.pos(file, c),
                    });
                }
                "joint" => {
                    let j = self.read_joint(doc, c, file, index, version)?;
                    doc.joints.push(j);
                }
                "frame" if version.frames() => {
                    let name = self.req_attr(c, file, "name")?;
                    self.check_name(c, file, &name, "frame")?;
                    let attached_to = self.opt_attr(c, file, "attached_to");
                    let pose = match child(c, "pose") {
                        Some(p) => Some(self.read_pose(p, file, version)?),
                        None => None,
                    };
                    doc.frames.push(FrameEl {
                        name: format!("{}{name}", doc.scopes[index].prefix),
                        scope: index,
                        attached_to,
                        pose,
                        at: self.pos(file, c),
                    });
                }
                "frame" => self.warnings.push((
                    self.pos(file, c),
                    WarningKind::NotInVersion {
                        element: "frame".into(),
                        version: format!("1.{}", version.0),
                    },
                )),
                "model" => {
                    self.read_model(doc, c, file, Some(index), Overrides::default(), version)?;
                }
                "include" => {
                    self.read_include(doc, c, file, Some(index), version)?;
                }
                _ => {}
            }
        }
        let s = &mut doc.scopes[index];
        s.pose = pose;
        s.is_static = ov.is_static.or(is_static).unwrap_or(false);
        Ok(index)
    }

    /// Resolves an `<include>`'s URI and reads the file; returns its index
    /// and the place of the `<uri>`.
    fn open_include(&mut self, file: usize, node: Node, _version: Version) -> Res<(usize, Pos)> {
        let Some(u) = child(node, "uri") else {
            return Err(self.err(
                self.pos(file, node),
                ErrorKind::MissingElement {
                    element: "include".into(),
                    child: "uri",
                },
            ));
        };
        let at = self.pos(file, u);
        let uri = u.text().unwrap_or("").trim().to_string();
        let path = self.resolve(&uri, file, at)?;
        if self.stack.len() >= MAX_INCLUDE_DEPTH {
            return Err(self.err(at, ErrorKind::IncludeTooDeep(MAX_INCLUDE_DEPTH)));
        }
        let canonical = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
        if let Some(k) = self
            .stack
            .iter()
            .position(|&f| self.files[f].path.as_deref() == Some(canonical.as_path()))
        {
            let mut names: Vec<String> = self.stack[k..]
                .iter()
                .map(|&f| self.files[f].name.clone())
                .collect();
            names.push(path.display().to_string());
            return Err(self.err(at, ErrorKind::IncludeCycle(names)));
        }
        let index = self.load(&path, Some(at))?;
        Ok((index, at))
    }

    fn read_include(
        &mut self,
        doc: &mut Document,
        node: Node,
        file: usize,
        parent: Option<usize>,
        version: Version,
    ) -> Res<usize> {
        if let Some(p) = child(node, "placement_frame") {
            return Err(self.err(
                self.pos(file, p),
                ErrorKind::Unsupported(
                    "<include><placement_frame> is not read: give the <pose> of the model frame"
                        .into(),
                ),
            ));
        }
        let mut ov = Overrides::default();
        if let Some(n) = child(node, "name") {
            ov.name = Some(n.text().unwrap_or("").trim().to_string());
        }
        if let Some(p) = child(node, "pose") {
            ov.pose = Some(self.read_pose(p, file, version)?);
        }
        if let Some(s) = child(node, "static") {
            ov.is_static = Some(self.read_bool(s, file)?);
        }
        let (index, _) = self.open_include(file, node, version)?;
        let text = self.files[index].text.clone();
        let (xml, inner) = self.parse(index, &text)?;
        let Some(m) = child(xml.root_element(), "model") else {
            return Err(self.err(self.pos(index, xml.root_element()), ErrorKind::NoModel));
        };
        self.stack.push(index);
        let r = self.read_model(doc, m, index, parent, ov, inner);
        self.stack.pop();
        r
    }

    /// The SDFormat file an include URI names.
    fn resolve(&self, uri: &str, file: usize, at: Pos) -> Res<PathBuf> {
        let unresolved = |why: String| {
            self.err(
                at,
                ErrorKind::Unresolved {
                    uri: uri.to_string(),
                    why,
                },
            )
        };
        let base = self.files[file]
            .path
            .as_deref()
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let searched = |rest: &str| -> Result<PathBuf, SdfError> {
            for dir in &self.options.resource_paths {
                let p = dir.join(rest);
                if p.exists() {
                    return Ok(p);
                }
            }
            let dirs: Vec<String> = self
                .options
                .resource_paths
                .iter()
                .map(|d| d.display().to_string())
                .collect();
            Err(unresolved(format!(
                "'{rest}' is in none of the resource folders ({}); give its parent folder with --package-path DIR or one of {}",
                if dirs.is_empty() { "none given".to_string() } else { dirs.join(", ") },
                super::RESOURCE_PATH_VARIABLES.join(", ")
            )))
        };
        let path = if let Some(rest) = uri.strip_prefix("model://") {
            searched(rest)?
        } else if let Some(rest) = uri.strip_prefix("package://") {
            searched(rest)?
        } else if let Some(rest) = uri.strip_prefix("file://") {
            base.join(rest)
        } else if uri.contains("://") {
            return Err(unresolved(
                "fkin reads local files only (no Fuel or web URIs): download the model and give its folder with --package-path".into(),
            ));
        } else if uri.is_empty() {
            return Err(unresolved("the URI is empty".into()));
        } else {
            base.join(uri)
        };
        if path.is_dir() {
            return self.model_file(&path).map_err(unresolved);
        }
        if !path.exists() {
            return Err(unresolved(format!("'{}' does not exist", path.display())));
        }
        Ok(path)
    }

    /// The SDFormat file of a model folder: `model.config`'s `<sdf>` of the
    /// highest version fkin reads, else `model.sdf`.
    fn model_file(&self, dir: &Path) -> Result<PathBuf, String> {
        let config = dir.join("model.config");
        if let Ok(text) = std::fs::read_to_string(&config) {
            let xml = roxmltree::Document::parse(&text)
                .map_err(|e| format!("{}: malformed XML: {e}", config.display()))?;
            let mut best: Option<(u32, String)> = None;
            for s in xml
                .descendants()
                .filter(|n| n.is_element() && n.tag_name().name() == "sdf")
            {
                let minor = s
                    .attribute("version")
                    .and_then(|v| v.trim().strip_prefix("1."))
                    .and_then(|m| m.parse::<u32>().ok())
                    .unwrap_or(0);
                let name = s.text().unwrap_or("").trim().to_string();
                if name.is_empty() || minor > 9 {
                    continue;
                }
                if best.as_ref().is_none_or(|b| minor > b.0) {
                    best = Some((minor, name));
                }
            }
            return match best {
                Some((_, name)) => Ok(dir.join(name)),
                None => Err(format!(
                    "{} names no <sdf> file of version 1.4 to 1.9",
                    config.display()
                )),
            };
        }
        let sdf = dir.join("model.sdf");
        if sdf.exists() {
            return Ok(sdf);
        }
        Err(format!(
            "the folder '{}' has neither model.config nor model.sdf",
            dir.display()
        ))
    }

    /// SDFormat reserves `world` and names of the form `__NAME__`.
    fn check_name(&self, node: Node, file: usize, name: &str, what: &'static str) -> Res<()> {
        if name == "world" || (name.len() >= 4 && name.starts_with("__") && name.ends_with("__")) {
            let at = node
                .attribute_node("name")
                .map_or(node.range().start, |a| a.range_value().start);
            return Err(self.err(
                Pos { file, offset: at },
                ErrorKind::ReservedName {
                    name: name.to_string(),
                    what,
                },
            ));
        }
        Ok(())
    }

    /// Two `<collision>`s (or `<visual>`s) of one link with one name:
    /// libsdformat rejects the file.
    fn unique_children(&self, link: Node, file: usize, link_name: &str) -> Res<()> {
        for kind in ["collision", "visual"] {
            let mut seen = std::collections::HashSet::new();
            for c in elements(link).filter(|c| c.tag_name().name() == kind) {
                if let Some(n) = c.attribute("name") {
                    if !seen.insert(n) {
                        return Err(self.err(
                            self.pos(file, c),
                            ErrorKind::DuplicateName {
                                name: n.to_string(),
                                model: format!("link '{link_name}'"),
                                first: kind,
                                second: kind,
                            },
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    fn req_attr(&self, node: Node, file: usize, name: &'static str) -> Res<String> {
        node.attribute(name).map(str::to_string).ok_or_else(|| {
            self.err(
                self.pos(file, node),
                ErrorKind::MissingAttribute {
                    element: node.tag_name().name().to_string(),
                    attribute: name,
                },
            )
        })
    }

    fn opt_attr(&self, node: Node, file: usize, name: &str) -> Option<Named> {
        node.attribute_node(name)
            .filter(|a| !a.value().trim().is_empty())
            .map(|a| {
                (
                    a.value().trim().to_string(),
                    Pos {
                        file,
                        offset: a.range_value().start,
                    },
                )
            })
    }

    /// The text of an element and the offset of its first character.
    fn text<'a>(&self, node: Node<'a, '_>, file: usize) -> (&'a str, usize) {
        let text = node.text().unwrap_or("");
        let src = &self.files[file].text;
        let offset = node
            .first_child()
            .filter(|c| c.is_text())
            .map(|c| c.range())
            .filter(|r| src.get(r.clone()) == Some(text))
            .map_or(node.range().start, |r| r.start);
        (text, offset)
    }

    fn numbers(&self, node: Node, file: usize) -> Res<Vec<f64>> {
        let (text, base) = self.text(node, file);
        let mut out = Vec::new();
        for token in text.split_ascii_whitespace() {
            let offset = base + (token.as_ptr() as usize - text.as_ptr() as usize);
            match token.parse::<f64>() {
                Ok(v) if v.is_finite() => out.push(v),
                _ => {
                    return Err(self.err(
                        Pos { file, offset },
                        ErrorKind::BadNumber {
                            element: node.tag_name().name().to_string(),
                            token: token.chars().take(40).collect(),
                        },
                    ))
                }
            }
            if out.len() > 16 {
                break;
            }
        }
        Ok(out)
    }

    fn number(&self, node: Node, file: usize) -> Res<f64> {
        let v = self.numbers(node, file)?;
        if v.len() != 1 {
            return Err(self.err(
                self.pos(file, node),
                ErrorKind::WrongCount {
                    element: node.tag_name().name().to_string(),
                    expected: "1".into(),
                    found: v.len(),
                },
            ));
        }
        Ok(v[0])
    }

    fn opt_number(&self, node: Node, file: usize, name: &str, default: f64) -> Res<f64> {
        match child(node, name) {
            Some(c) => self.number(c, file),
            None => Ok(default),
        }
    }

    fn read_bool(&self, node: Node, file: usize) -> Res<bool> {
        let (text, offset) = self.text(node, file);
        bool_word(text.trim()).ok_or_else(|| {
            self.err(
                Pos { file, offset },
                ErrorKind::BadValue {
                    element: node.tag_name().name().to_string(),
                    value: text.trim().chars().take(40).collect(),
                    allowed: "true, false, 1 or 0",
                },
            )
        })
    }

    fn read_pose(&self, node: Node, file: usize, version: Version) -> Res<PoseEl> {
        let at = self.pos(file, node);
        if let Some(f) = self.opt_attr(node, file, "frame") {
            if !version.frames() {
                return Err(self.err(
                    f.1,
                    ErrorKind::Unsupported(
                        "the 'frame' attribute of <pose> (SDFormat 1.5–1.6) is not read: write the file in SDFormat 1.7+ with relative_to".into(),
                    ),
                ));
            }
        }
        let relative_to = self.opt_attr(node, file, "relative_to");
        let degrees = match node.attribute_node("degrees") {
            Some(a) => bool_word(a.value().trim()).ok_or_else(|| {
                self.err(
                    Pos {
                        file,
                        offset: a.range_value().start,
                    },
                    ErrorKind::BadValue {
                        element: "pose degrees".into(),
                        value: a.value().chars().take(40).collect(),
                        allowed: "true or false",
                    },
                )
            })?,
            None => false,
        };
        let quat = match node.attribute_node("rotation_format") {
            None => false,
            Some(a) => match a.value().trim() {
                "euler_rpy" => false,
                "quat_xyzw" => true,
                other => {
                    return Err(self.err(
                        Pos {
                            file,
                            offset: a.range_value().start,
                        },
                        ErrorKind::BadValue {
                            element: "pose rotation_format".into(),
                            value: other.chars().take(40).collect(),
                            allowed: "euler_rpy or quat_xyzw",
                        },
                    ))
                }
            },
        };
        let v = self.numbers(node, file)?;
        let expected = if quat { 7 } else { 6 };
        let value = if v.is_empty() {
            Transform::IDENTITY
        } else if v.len() != expected {
            return Err(self.err(
                at,
                ErrorKind::WrongCount {
                    element: "pose".into(),
                    expected: if quat {
                        "7 (x y z qx qy qz qw)".into()
                    } else {
                        "6 (x y z roll pitch yaw)".into()
                    },
                    found: v.len(),
                },
            ));
        } else if quat {
            let q = Quaternion {
                w: v[6],
                x: v[3],
                y: v[4],
                z: v[5],
            };
            let Some(q) = q.normalized() else {
                return Err(self.err(at, ErrorKind::ZeroQuaternion));
            };
            Transform::new(q.to_rotation(), [v[0], v[1], v[2]])
        } else {
            let k = if degrees {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            Transform::new(
                Rotation::from_rpy(v[3] * k, v[4] * k, v[5] * k),
                [v[0], v[1], v[2]],
            )
        };
        Ok(PoseEl { value, relative_to })
    }

    fn read_axis(&self, node: Node, file: usize, version: Version) -> Res<AxisEl> {
        let (xyz, xyz_at, expressed_in) = match child(node, "xyz") {
            Some(x) => {
                let v = self.numbers(x, file)?;
                if v.len() != 3 {
                    return Err(self.err(
                        self.pos(file, x),
                        ErrorKind::WrongCount {
                            element: "xyz".into(),
                            expected: "3".into(),
                            found: v.len(),
                        },
                    ));
                }
                let e = if version.frames() {
                    self.opt_attr(x, file, "expressed_in")
                } else {
                    None
                };
                ([v[0], v[1], v[2]], self.pos(file, x), e)
            }
            None => ([0.0, 0.0, 1.0], self.pos(file, node), None),
        };
        // 1.4: axes in the model frame; 1.5–1.6: on request.
        let model_frame = match version.0 {
            4 => true,
            5 | 6 => match child(node, "use_parent_model_frame") {
                Some(u) => self.read_bool(u, file)?,
                None => false,
            },
            _ => false,
        };
        let (mut limit, mut limit_at) = ((-1e16, 1e16), self.pos(file, node));
        if let Some(l) = child(node, "limit") {
            limit = (
                self.opt_number(l, file, "lower", -1e16)?,
                self.opt_number(l, file, "upper", 1e16)?,
            );
            limit_at = self.pos(file, l);
        }
        let mimic = match child(node, "mimic") {
            None => None,
            Some(m) => {
                let Some(leader) = self.opt_attr(m, file, "joint") else {
                    return Err(self.err(
                        self.pos(file, m),
                        ErrorKind::MissingAttribute {
                            element: "mimic".into(),
                            attribute: "joint",
                        },
                    ));
                };
                let axis2 = match m.attribute("axis").map(str::trim) {
                    None | Some("axis") => false,
                    Some("axis2") => true,
                    Some(other) => {
                        return Err(self.err(
                            self.pos(file, m),
                            ErrorKind::BadValue {
                                element: "mimic axis".into(),
                                value: other.chars().take(40).collect(),
                                allowed: "axis or axis2",
                            },
                        ))
                    }
                };
                Some(MimicEl {
                    leader,
                    axis2,
                    multiplier: self.opt_number(m, file, "multiplier", 1.0)?,
                    offset: self.opt_number(m, file, "offset", 0.0)?,
                    reference: self.opt_number(m, file, "reference", 0.0)?,
                })
            }
        };
        Ok(AxisEl {
            xyz,
            xyz_at,
            expressed_in,
            model_frame,
            limit,
            limit_at,
            mimic,
        })
    }

    fn read_joint(
        &self,
        doc: &Document,
        node: Node,
        file: usize,
        scope: usize,
        version: Version,
    ) -> Res<JointEl> {
        let name = self.req_attr(node, file, "name")?;
        self.check_name(node, file, &name, "joint")?;
        let kind = self.req_attr(node, file, "type")?;
        let kind_at = node
            .attribute_node("type")
            .map_or(self.pos(file, node), |a| Pos {
                file,
                offset: a.range_value().start,
            });
        let link_ref = |role: &'static str| -> Res<Named> {
            match child(node, role) {
                Some(c) => {
                    let (t, offset) = self.text(c, file);
                    Ok((t.trim().to_string(), Pos { file, offset }))
                }
                None => Err(self.err(
                    self.pos(file, node),
                    ErrorKind::MissingElement {
                        element: format!("joint name=\"{name}\""),
                        child: role,
                    },
                )),
            }
        };
        let parent = link_ref("parent")?;
        let child_ref = link_ref("child")?;
        let pose = match child(node, "pose") {
            Some(p) => Some(self.read_pose(p, file, version)?),
            None => None,
        };
        let axis = match child(node, "axis") {
            Some(a) => Some(self.read_axis(a, file, version)?),
            None => None,
        };
        let axis2 = match child(node, "axis2") {
            Some(a) => Some(self.read_axis(a, file, version)?),
            None => None,
        };
        let pitch = if let Some(p) = child(node, "screw_thread_pitch") {
            // SDFormat 1.10: metres per revolution, right-handed.
            self.number(p, file)? / (2.0 * std::f64::consts::PI)
        } else {
            // Gazebo classic's `thread_pitch`: radians per metre, positive
            // for a left-handed thread.
            let p = match child(node, "thread_pitch") {
                Some(p) => (self.number(p, file)?, self.pos(file, p)),
                None => (1.0, self.pos(file, node)),
            };
            if p.0 == 0.0 {
                return Err(self.err(
                    p.1,
                    ErrorKind::BadValue {
                        element: "thread_pitch".into(),
                        value: "0".into(),
                        allowed: "a non-zero number (radians per metre)",
                    },
                ));
            }
            -1.0 / p.0
        };
        Ok(JointEl {
            name: format!("{}{name}", doc.scopes[scope].prefix),
            scope,
            kind,
            kind_at,
            parent,
            child: child_ref,
            pose,
            axis,
            axis2,
            pitch,
            at: self.pos(file, node),
        })
    }
}

fn bool_word(s: &str) -> Option<bool> {
    match s {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// Byte offset of a 1-based row and column (in characters).
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut start = 0;
    for _ in 1..row {
        match text[start..].find('\n') {
            Some(i) => start += i + 1,
            None => break,
        }
    }
    text[start..]
        .char_indices()
        .nth(col.saturating_sub(1))
        .map_or(text.len(), |(i, _)| start + i)
}

/// The offset of the first start tag nested deeper than [`MAX_NESTING`].
fn too_deep(text: &str) -> Option<usize> {
    crate::xml_depth::first_too_deep(text, MAX_NESTING)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_past_comments_cdata_and_quoted_brackets() {
        let deep = "<a>".repeat(MAX_NESTING + 1);
        assert_eq!(too_deep(&deep), Some(3 * MAX_NESTING));
        assert_eq!(too_deep(&"<a>".repeat(MAX_NESTING)), None);
        let flat = format!(
            "<sdf>{}</sdf>",
            "<!-- <a> --><![CDATA[<b>]]><c x=\"<d>\"/>".repeat(1000)
        );
        assert_eq!(too_deep(&flat), None);
        assert_eq!(too_deep("<a><b"), None);
    }

    #[test]
    fn xml_rows_and_columns_become_byte_offsets() {
        let text = "ab\nçd\ne";
        assert_eq!(offset_of(text, 1, 1), 0);
        assert_eq!(offset_of(text, 2, 2), 5);
        assert_eq!(offset_of(text, 3, 1), 7);
        assert_eq!(offset_of(text, 9, 9), text.len());
    }

    #[test]
    fn booleans_are_the_four_words_sdformat_allows() {
        assert_eq!(bool_word("true"), Some(true));
        assert_eq!(bool_word("1"), Some(true));
        assert_eq!(bool_word("false"), Some(false));
        assert_eq!(bool_word("0"), Some(false));
        assert_eq!(bool_word("yes"), None);
    }
}
