//! URDF: a position-aware reader, validation, the model built from it, and a
//! writer.
//!
//! - [`parse`] reads URDF text into a [`Document`] (every element of the
//!   format) and checks it: numbers, counts, names, the tree, mimic
//!   relations, limits. Each failure is an [`UrdfError`] with
//!   `file:line:column`; non-fatal findings are [`Warning`]s.
//! - [`build_model`] turns a checked document into a [`Model`] through
//!   [`crate::ModelBuilder`]: a frame for every link (named by the link) and
//!   every joint, fixed joints folded, mimic joints following their masters,
//!   and optionally a floating base.
//! - [`resources`] resolves `package://`, `file://` and relative mesh paths
//!   without ROS.
//! - [`writer`] turns a [`Document`] or any [`Model`] back into URDF XML.
//!
//! The configuration order of a model read from URDF is the file order of
//! its movable, non-mimic joints (after the floating base, when one is
//! added); planar joints take `(x, y, θ)`, floating joints
//! `x y z qx qy qz qw`. Values can be given by name with
//! [`Model::configuration_from_names`].
//!
//! ```
//! let text = r#"<robot name="r"><link name="a"/><link name="b"/>
//!   <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
//!   <axis xyz="0 0 1"/></joint></robot>"#;
//! let urdf = fkin::urdf::parse(text, "r.urdf").unwrap();
//! let model = urdf.model(&fkin::urdf::ModelOptions::default()).unwrap();
//! assert_eq!(model.nq(), 1);
//! ```

mod build;
mod document;
mod reader;
pub mod resources;
mod validate;
pub mod writer;

pub use build::{build_model, ModelOptions, FLOATING_BASE_ROOT};
pub use document::*;
pub use reader::parse_unchecked;
pub use validate::{validate, Tree};

use crate::model::Model;

/// A parsed and checked URDF file.
#[derive(Clone, Debug)]
pub struct Urdf {
    /// The document.
    pub document: Document,
    /// Its kinematic tree.
    pub tree: Tree,
    /// Non-fatal findings, in file order.
    pub warnings: Vec<Warning>,
}

/// How strictly to read URDF.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct ParseOptions {
    /// Make the findings fkin reads leniently, as urdfdom and Pinocchio do
    /// (see [`WarningKind::is_lenience`]), errors.
    pub strict: bool,
}

impl ParseOptions {
    /// Lenient findings are errors.
    pub fn strict() -> Self {
        ParseOptions { strict: true }
    }
}

/// Reads and checks URDF text. `file` names the source in messages.
///
/// # Errors
/// [`UrdfError`] for malformed XML, bad numbers, missing attributes, and
/// every structural problem (see [`ErrorKind`]).
pub fn parse(text: &str, file: &str) -> Result<Urdf, UrdfError> {
    parse_with(text, file, &ParseOptions::default())
}

/// [`parse`] with options: under [`ParseOptions::strict`] the first lenient
/// finding is an [`ErrorKind::Strict`] error.
///
/// # Errors
/// As [`parse`].
pub fn parse_with(text: &str, file: &str, options: &ParseOptions) -> Result<Urdf, UrdfError> {
    // Turn offsets into lines only when something is reported.
    let unchecked = reader::parse_unchecked(text).map_err(|e| {
        // An unexpanded xacro file without xacro elements reads as empty.
        match (&e.kind, file.ends_with(".xacro")) {
            (ErrorKind::NoLinks(_), true) => {
                RawError::new(e.offset, ErrorKind::Xacro("robot".into()))
            }
            _ => e,
        }
        .locate(text, file)
    })?;
    let (document, mut raw) = unchecked;
    let tree = validate(&document, &mut raw).map_err(|e| e.locate(text, file))?;
    if options.strict {
        if let Some(w) = raw.iter().find(|w| w.kind.is_lenience()) {
            return Err(
                RawError::new(w.offset, ErrorKind::Strict(w.kind.clone())).locate(text, file)
            );
        }
    }
    let warnings = locate_warnings(text, file, raw);
    Ok(Urdf {
        document,
        tree,
        warnings,
    })
}

/// Reads, checks and builds a model in one step.
///
/// # Errors
/// As [`parse`] and [`Urdf::build`].
pub fn load_model(text: &str, file: &str, options: &ModelOptions) -> Result<Model, UrdfError> {
    parse(text, file)?.build(text, file, options)
}

impl Urdf {
    /// Builds the model (see [`build_model`]).
    ///
    /// # Errors
    /// As [`build_model`].
    pub fn model(
        &self,
        options: &ModelOptions,
    ) -> Result<crate::model::Model, crate::model::ModelError> {
        build_model(&self.document, &self.tree, options)
    }

    /// Builds the model, with errors located in `text` (the text this was
    /// parsed from, named `file`): a link `universe` or a joint named like
    /// the floating base points at its definition and says what to rename.
    ///
    /// # Errors
    /// [`ErrorKind::FloatingBaseClash`], or [`ErrorKind::Model`] for what
    /// [`build_model`] rejects.
    pub fn build(
        &self,
        text: &str,
        file: &str,
        options: &ModelOptions,
    ) -> Result<Model, UrdfError> {
        if let Some(joint) = &options.floating_base {
            let doc = &self.document;
            let clash = doc
                .links
                .iter()
                .find(|l| l.name == FLOATING_BASE_ROOT || l.name == *joint)
                .map(|l| ("link", l.name.clone(), l.offset))
                .or_else(|| {
                    doc.joints
                        .iter()
                        .find(|j| j.name == *joint)
                        .map(|j| ("joint", j.name.clone(), j.offset))
                });
            if let Some((what, name, at)) = clash {
                return Err(RawError::new(
                    at,
                    ErrorKind::FloatingBaseClash {
                        what,
                        name,
                        joint: joint.clone(),
                    },
                )
                .locate(text, file));
            }
        }
        self.model(options).map_err(|e| {
            // At the joint the error names, where it names one: at what
            // holds the value at fault (the origin's xyz, <limit>, <mimic>)
            // where the joint writes it.
            use crate::model::ModelError as E;
            let joint = |name: &str| self.document.joints.iter().find(|j| j.name == name);
            let at = match &e {
                E::BadTransform { name, .. } | E::TooLarge { name, .. } => {
                    joint(name).map(|j| j.origin_at)
                }
                E::BadLimits { joint: name, .. } => {
                    joint(name).map(|j| j.limit.map_or(j.offset, |l| l.offset))
                }
                E::UnknownMimicMaster { joint: name, .. }
                | E::MimicNotScalar { joint: name, .. }
                | E::MimicOverflow { joint: name, .. }
                | E::BadMimic(name) => {
                    joint(name).map(|j| j.mimic.as_ref().map_or(j.offset, |m| m.at))
                }
                E::BadAxis { joint: name, .. } | E::DuplicateJoint(name) => {
                    joint(name).map(|j| j.offset)
                }
                _ => None,
            };
            RawError::new(at.unwrap_or(self.document.offset), ErrorKind::Model(e))
                .locate(text, file)
        })
    }
}

/// Where in the source something is: byte offset, 1-based line and column
/// (in characters).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// The file as named by the caller.
    pub file: String,
    /// Byte offset.
    pub offset: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// The text of that line around the column, at most
    /// [`crate::diagnostic::CONTEXT`] characters on each side (see
    /// [`crate::diagnostic::excerpt`]).
    pub source_line: String,
    /// The 1-based column of this place in `source_line`.
    pub excerpt_column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// Line starts of a text, for turning byte offsets into line:column.
struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    fn new(text: &'a str) -> Self {
        let mut starts = vec![0];
        // Chunks without a newline are skipped by a test the compiler vectorises.
        for (k, chunk) in text.as_bytes().chunks(64).enumerate() {
            if chunk.contains(&b'\n') {
                starts.extend(
                    chunk
                        .iter()
                        .enumerate()
                        .filter(|(_, &b)| b == b'\n')
                        .map(|(i, _)| k * 64 + i + 1),
                );
            }
        }
        LineIndex { text, starts }
    }

    fn locate(&self, file: &str, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset).max(1);
        let start = self.starts[line - 1];
        let end = self.text[start..]
            .find('\n')
            .map_or(self.text.len(), |e| start + e);
        let prefix = self.text.get(start..offset).unwrap_or("");
        let column = prefix.chars().count() + 1;
        let (source_line, excerpt_column) =
            crate::diagnostic::excerpt(self.text[start..end].trim_end_matches('\r'), column);
        Location {
            file: file.to_string(),
            offset,
            line,
            column,
            source_line,
            excerpt_column,
        }
    }
}

fn locate_warnings(text: &str, file: &str, raw: Vec<RawWarning>) -> Vec<Warning> {
    if raw.is_empty() {
        return Vec::new();
    }
    // Warnings come sorted: walk forward once, counting newlines with a
    // vectorised count instead of indexing every line.
    let b = text.as_bytes();
    let (mut pos, mut line, mut line_start) = (0usize, 1usize, 0usize);
    raw.into_iter()
        .map(|w| {
            let offset = w.offset.min(b.len());
            if offset < pos {
                (pos, line, line_start) = (0, 1, 0);
            }
            let segment = &b[pos..offset];
            line += segment.iter().filter(|&&c| c == b'\n').count();
            if let Some(nl) = text[pos..offset].rfind('\n') {
                line_start = pos + nl + 1;
            }
            pos = offset;
            let end = text[line_start..]
                .find('\n')
                .map_or(text.len(), |e| line_start + e);
            let prefix = text.get(line_start..offset).unwrap_or("");
            let column = prefix.chars().count() + 1;
            let (source_line, excerpt_column) =
                crate::diagnostic::excerpt(text[line_start..end].trim_end_matches('\r'), column);
            Warning {
                location: Location {
                    file: file.to_string(),
                    offset,
                    line,
                    column,
                    source_line,
                    excerpt_column,
                },
                kind: w.kind,
            }
        })
        .collect()
}

/// A URDF error: what went wrong and where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{location}: error: {kind}")]
pub struct UrdfError {
    /// Where (the element or attribute at fault).
    pub location: Location,
    /// What (boxed to keep `Result`s small).
    pub kind: Box<ErrorKind>,
}

impl UrdfError {
    /// The message with the offending source line (a bounded window of it)
    /// and a caret under the column.
    pub fn with_source(&self) -> String {
        format!(
            "{self}\n{}",
            crate::diagnostic::render(
                self.location.line,
                &self.location.source_line,
                self.location.excerpt_column
            )
        )
    }
}

/// An error before its position is turned into line:column.
#[derive(Clone, Debug, PartialEq)]
pub struct RawError {
    /// Byte offset of the element or attribute at fault.
    pub offset: usize,
    /// What went wrong.
    pub kind: ErrorKind,
}

impl RawError {
    pub(crate) fn new(offset: usize, kind: ErrorKind) -> Self {
        RawError { offset, kind }
    }

    /// Attaches a file name and turns the offset into line:column.
    pub fn locate(self, text: &str, file: &str) -> UrdfError {
        let index = LineIndex::new(text);
        let mut kind = self.kind;
        // Until now the first definition held its byte offset only.
        if let Some(first) = kind.first_definition_mut() {
            *first = index.locate(file, first.offset);
        }
        UrdfError {
            location: index.locate(file, self.offset),
            kind: Box::new(kind),
        }
    }
}

/// A warning before its position is turned into line:column.
#[derive(Clone, Debug, PartialEq)]
pub struct RawWarning {
    /// Byte offset.
    pub offset: usize,
    /// What was found.
    pub kind: WarningKind,
}

/// What a top element other than `<robot>` says the file is.
fn other_format(top: &str) -> &'static str {
    match top {
        "mujoco" => ": this is an MJCF (MuJoCo) model, not a URDF",
        "sdf" => ": this is an SDFormat file, not a URDF",
        _ => "",
    }
}

/// What is wrong with a URDF file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The XML itself is malformed.
    #[error("malformed XML: {0}")]
    Xml(String),
    /// A control byte (NUL, ...): the file is not text.
    #[error("byte 0x{0:02X} here: the file is not text (a binary or corrupted file?); a URDF is XML text")]
    NotText(u8),
    /// Text that does not start like XML.
    #[error("the file is not XML: a URDF starts with '<robot' (or '<?xml')")]
    NotXml,
    /// A xacro file (macros, properties, includes) not yet expanded.
    #[error("this is a xacro file (<{0}...>), not URDF: expand it first, e.g. `xacro robot.urdf.xacro > robot.urdf` (pip install xacro)")]
    Xacro(String),
    /// A finding that is a warning, made an error by [`ParseOptions::strict`].
    #[error("{0} without --strict; --strict makes it an error")]
    Strict(WarningKind),
    /// A name the floating base needs is taken by the robot.
    #[error("{what} '{name}' clashes with the floating base, which adds a root link '{}' and a joint '{joint}': rename it in the file", FLOATING_BASE_ROOT)]
    FloatingBaseClash {
        /// `link` or `joint`.
        what: &'static str,
        /// The name.
        name: String,
        /// The floating base joint's name.
        joint: String,
    },
    /// Elements nested deeper than the reader accepts.
    #[error("elements are nested more than {0} levels deep (URDF needs a handful)")]
    TooDeep(usize),
    /// The top element is not `<robot>`.
    #[error("the top element is <{0}>, expected <robot>{hint}", hint = other_format(.0))]
    NotRobot(String),
    /// A required attribute is missing.
    #[error("<{element}> needs a '{attribute}' attribute")]
    MissingAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
    },
    /// A required child element is missing.
    #[error("<{element}> needs a <{child}> element{hint}")]
    MissingElement {
        /// The element.
        element: String,
        /// The missing child.
        child: &'static str,
        /// Extra advice, starting with a separator.
        hint: &'static str,
    },
    /// A value that is not a finite number.
    #[error("{attribute}=\"{value}\": '{token}' is not a finite number")]
    BadNumber {
        /// The attribute.
        attribute: String,
        /// The whole attribute value.
        value: String,
        /// The offending token.
        token: String,
    },
    /// The wrong count of numbers.
    #[error("{attribute}=\"{value}\": expected {expected} numbers, found {found}")]
    WrongCount {
        /// The attribute.
        attribute: String,
        /// The whole attribute value.
        value: String,
        /// How many the format wants.
        expected: usize,
        /// How many were given.
        found: usize,
    },
    /// A joint `type` outside the six URDF types.
    #[error("joint '{joint}': unknown type '{kind}' (revolute, continuous, prismatic, fixed, floating or planar)")]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type given.
        kind: String,
    },
    /// `<geometry>` without a known shape.
    #[error("<geometry> needs one of <box>, <cylinder>, <sphere> or <mesh>{0}")]
    BadGeometry(String),
    /// Two links with one name.
    #[error("duplicate link name '{name}' (first defined at {first}); rename one of them")]
    DuplicateLink {
        /// The name.
        name: String,
        /// Where the first definition is.
        first: Box<Location>,
    },
    /// Two joints with one name.
    #[error("duplicate joint name '{name}' (first defined at {first}); rename one of them")]
    DuplicateJoint {
        /// The name.
        name: String,
        /// Where the first definition is.
        first: Box<Location>,
    },
    /// A joint names a link that does not exist.
    #[error("joint '{joint}': {role} link '{link}' is not defined{}", did_you_mean(.suggestion))]
    UnknownLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link.
        link: String,
        /// The most similar link name, if any is close.
        suggestion: Option<String>,
    },
    /// A link is the child of two joints.
    #[error("link '{link}' has two parents: joint '{second}' and joint '{first}' (at {first_at}) both name it as child")]
    TwoParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// Where the first joint is.
        first_at: Box<Location>,
        /// The second joint.
        second: String,
    },
    /// Joints forming a closed loop.
    #[error("the joints form a cycle: {}", .0.join(" → "))]
    Cycle(Vec<String>),
    /// A joint whose parent and child are one link.
    #[error(
        "joint '{joint}' has link '{link}' as both parent and child; a joint connects two links"
    )]
    SelfJoint {
        /// The joint.
        joint: String,
        /// The link.
        link: String,
    },
    /// More than one link without a parent.
    #[error("{} root links (links that are no joint's child): {}; a URDF is one tree", .0.len(), .0.join(", "))]
    SeveralRoots(Vec<String>),
    /// A robot without links.
    #[error("robot '{0}' has no links")]
    NoLinks(String),
    /// A mimic naming an unknown joint.
    #[error("joint '{joint}' mimics '{master}', which is not a joint of this robot{}", did_you_mean(.suggestion))]
    UnknownMimic {
        /// The mimic joint.
        joint: String,
        /// The missing master.
        master: String,
        /// The most similar joint name, if any is close.
        suggestion: Option<String>,
    },
    /// A mimic on or of a joint that is not one-valued, or of a fixed joint.
    #[error("joint '{joint}' ({joint_kind}) mimics '{master}' ({master_kind}): mimic needs revolute, continuous or prismatic joints on both sides")]
    BadMimic {
        /// The mimic joint.
        joint: String,
        /// Its type.
        joint_kind: &'static str,
        /// The master.
        master: String,
        /// The master's type.
        master_kind: &'static str,
    },
    /// Mimic relations forming a cycle.
    #[error("mimic joints form a cycle: {}", .0.join(" → "))]
    MimicCycle(Vec<String>),
    /// A zero axis.
    #[error(
        "joint '{joint}': axis {axis:?} has zero length (a joint that moves needs a direction)"
    )]
    BadAxis {
        /// The joint.
        joint: String,
        /// The axis given.
        axis: [f64; 3],
    },
    /// The model could not be built (a name clash with the floating base, say).
    #[error("{0}")]
    Model(#[from] crate::model::ModelError),
}

impl ErrorKind {
    /// The earlier definition a duplicate name or a second parent clashes
    /// with, which moves with the error's own place (into a xacro source).
    pub(crate) fn first_definition_mut(&mut self) -> Option<&mut Location> {
        match self {
            ErrorKind::DuplicateLink { first, .. }
            | ErrorKind::DuplicateJoint { first, .. }
            | ErrorKind::TwoParents {
                first_at: first, ..
            } => Some(first.as_mut()),
            _ => None,
        }
    }
}

/// `12 <gazebo>, 6 <transmission>`, at most ten kinds named.
fn skipped_list(kinds: &[(String, usize)]) -> String {
    const SHOWN: usize = 10;
    let mut s: Vec<String> = kinds
        .iter()
        .take(SHOWN)
        .map(|(name, n)| format!("{n} <{name}>"))
        .collect();
    if kinds.len() > SHOWN {
        let rest: usize = kinds[SHOWN..].iter().map(|k| k.1).sum();
        s.push(format!(
            "and {rest} more of {} other kinds",
            kinds.len() - SHOWN
        ));
    }
    s.join(", ")
}

fn did_you_mean(s: &Option<String>) -> String {
    s.as_ref()
        .map(|n| format!(" (did you mean '{n}'?)"))
        .unwrap_or_default()
}

/// The candidate most like `wanted`: one that contains it (preferring the
/// longest common prefix with `context`, the name of the element asking),
/// else one within a small edit distance.
pub(crate) fn suggest<'a>(
    wanted: &str,
    context: &str,
    candidates: impl Iterator<Item = &'a str>,
) -> Option<String> {
    let common = |a: &str, b: &str| a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count();
    let limit = (wanted.chars().count() / 3).max(1);
    let mut best: Option<((usize, usize, usize), &str)> = None;
    for c in candidates {
        let key = if !wanted.is_empty() && c.contains(wanted) {
            (0, usize::MAX - common(c, context), c.len())
        } else {
            let d = edit_distance(wanted, c);
            if d > limit {
                continue;
            }
            (1, d, c.len())
        };
        match &best {
            Some((k, _)) if *k <= key => {}
            _ => best = Some((key, c)),
        }
    }
    best.map(|(_, c)| c.to_string())
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// A non-fatal finding, with its place in the source.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// Where.
    pub location: Location,
    /// What.
    pub kind: WarningKind,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: warning: {}", self.location, self.kind)
    }
}

impl WarningKind {
    /// Whether this is something fkin reads leniently where kinematics does
    /// not care (as urdfdom and Pinocchio do), an error under
    /// [`ParseOptions::strict`].
    pub fn is_lenience(&self) -> bool {
        matches!(
            self,
            WarningKind::SpaceBeforeDeclaration
                | WarningKind::UndeclaredPrefix(_)
                | WarningKind::InertiaMissing(_)
                | WarningKind::UnknownGeometry { .. }
                | WarningKind::ScaleCount { .. }
                | WarningKind::LimitOrder { .. }
                | WarningKind::LimitMissing { .. }
                | WarningKind::DuplicateMaterial { .. }
                | WarningKind::EmptyDynamics(_)
        )
    }
}

/// What a [`Warning`] is about.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WarningKind {
    /// Elements that are not kinematics (`<transmission>`, `<gazebo>`) or
    /// not URDF, skipped: each element name with its count, in order of first
    /// appearance (the warning points at the first).
    #[error("skipped {} (not used for kinematics)", skipped_list(.0))]
    Skipped(Vec<(String, usize)>),
    /// A second copy of an element that may appear once; the first is used.
    #[error("<{element}> appears more than once in <{parent}>; the first one is used")]
    Repeated {
        /// The element.
        element: String,
        /// Where.
        parent: String,
    },
    /// The root link has inertia, which a fixed base ignores.
    #[error("root link '{0}' has an <inertial>; with a fixed base it has no effect (KDL rejects this; add a floating base for a free-flying robot)")]
    RootInertia(String),
    /// A `<limit>` without `effort` or `velocity`, which the format requires.
    #[error("joint '{joint}': <limit> has no '{attribute}' (required by the URDF format)")]
    LimitMissing {
        /// The joint.
        joint: String,
        /// `effort` or `velocity`.
        attribute: &'static str,
    },
    /// `<mimic>` on fixed joints, which have nothing to follow (the
    /// warning points at the first).
    #[error("{} fixed joint{} with a <mimic>, ignored: {}", .0.len(), if .0.len() == 1 { "" } else { "s" }, .0.join(", "))]
    MimicOnFixed(Vec<String>),
    /// `<texture/>` without a `filename`.
    #[error("<texture> without a 'filename'")]
    TextureWithoutFile,
    /// A visual material naming no robot-level material and defining nothing.
    #[error("material '{0}' is not defined at robot level")]
    UndefinedMaterial(String),
    /// A robot-level material defined again (urdfdom refuses the file).
    #[error("material '{name}' is defined twice at robot level (first on line {first_line}); the first definition is used, and check_urdf refuses the file: rename or remove one")]
    DuplicateMaterial {
        /// The material.
        name: String,
        /// The line of the first definition.
        first_line: usize,
    },
    /// `<dynamics/>` with neither damping nor friction (urdfdom refuses it).
    #[error("joint '{0}': <dynamics> has neither 'damping' nor 'friction'; read as zero, and check_urdf refuses the file: give one or remove the element")]
    EmptyDynamics(String),
    /// Whitespace before `<?xml ...?>`, which XML forbids; ignored.
    #[error("whitespace before the <?xml ...?> declaration (XML wants it first); ignored")]
    SpaceBeforeDeclaration,
    /// A namespace prefix used but never declared (Drake's `drake:`).
    #[error("namespace prefix '{0}:' is not declared (xmlns:{0}=\"...\"); its elements and attributes are skipped")]
    UndeclaredPrefix(String),
    /// An origin angle beyond a full turn: likely degrees where URDF
    /// wants radians.
    #[error("rpy=\"{value}\": {} rad is more than a full turn; URDF angles are radians{}", crate::math::short_number(*.angle), degrees_hint(*.angle, *.radians))]
    AngleInDegrees {
        /// The attribute as written.
        value: String,
        /// The angle.
        angle: f64,
        /// The angle read as degrees, in radians.
        radians: f64,
    },
    /// A joint named like a link that is not its child: two frames of one
    /// name at different places.
    #[error("joint '{name}' has the name of a link that is not its child: a frame named '{name}' is the link; the joint's frame is that of its child link '{child}'")]
    SharedName {
        /// The shared name.
        name: String,
        /// The joint's child link.
        child: String,
    },
    /// `<inertial>` without `<inertia>`: read as zero inertia.
    #[error("link '{0}': <inertial> without <inertia>; read as zero inertia (kinematics does not use it)")]
    InertiaMissing(String),
    /// A `<geometry>` shape outside the URDF specification.
    #[error("link '{link}': <{shape}> is not a URDF geometry (box, cylinder, sphere, mesh); that {element} is skipped")]
    UnknownGeometry {
        /// The link.
        link: String,
        /// `visual` or `collision`.
        element: &'static str,
        /// The shape element.
        shape: String,
    },
    /// A mesh `scale` without three numbers.
    #[error("mesh scale=\"{value}\": expected 3 numbers, found {found}; {used}")]
    ScaleCount {
        /// The attribute as written.
        value: String,
        /// How many numbers it holds.
        found: usize,
        /// What is used instead.
        used: &'static str,
    },
    /// `lower > upper` (PyBullet's files use it for "no limit").
    #[error(
        "joint '{joint}': lower limit {} is above upper limit {}; read as no limit (as PyBullet \
         does), so any value is accepted",
        crate::math::short_number(*lower),
        crate::math::short_number(*upper)
    )]
    LimitOrder {
        /// The joint.
        joint: String,
        /// Lower.
        lower: f64,
        /// Upper.
        upper: f64,
    },
    /// A revolute joint's limits beyond two full turns and at most 3600 (ten
    /// turns in degrees): likely degrees where URDF wants radians. Larger
    /// limits (±1e16) are the usual way to write "no limit", and no warning.
    #[error("joint '{joint}': limits {} .. {} rad are more than two full turns; URDF angles are radians{}", crate::math::short_number(*.lower), crate::math::short_number(*.upper), limit_degrees_hint(*.lower, *.upper))]
    LimitInDegrees {
        /// The joint.
        joint: String,
        /// Lower.
        lower: f64,
        /// Upper.
        upper: f64,
    },
    /// A revolute or prismatic joint whose limits allow one value only.
    #[error("joint '{joint}': {why}, so the joint cannot move; give lower and upper (or type=\"continuous\" for a rotation without limits)")]
    CannotMove {
        /// The joint.
        joint: String,
        /// Why the range is one value.
        why: String,
    },
    /// Mesh or texture files that could not be found.
    #[error("{} mesh or texture file{} not found:{}{}", .0.len(), if .0.len() == 1 { "" } else { "s" },
        .0.iter().take(12).map(|(u, why)| format!("\n    {u} ({why})")).collect::<String>(),
        if .0.len() > 12 { format!("\n    ... and {} more", .0.len() - 12) } else { String::new() })]
    UnresolvedResources(Vec<(String, String)>),
}

/// The end of [`WarningKind::AngleInDegrees`]'s message: what to write if
/// the angle is in degrees (nothing for an angle too large for either unit).
fn degrees_hint(angle: f64, radians: f64) -> String {
    if angle.abs() > 1e6 {
        " (and over 10⁵ turns in degrees too: check the value)".to_string()
    } else {
        format!(
            " (if {} is in degrees, write {radians:.6})",
            crate::math::short_number(angle)
        )
    }
}

/// The end of [`WarningKind::LimitInDegrees`]'s message: the limits in
/// radians, if they are degrees.
fn limit_degrees_hint(lower: f64, upper: f64) -> String {
    format!(
        " (if they are in degrees, write lower=\"{:.6}\" upper=\"{:.6}\")",
        lower.to_radians(),
        upper.to_radians()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_index_gives_lines_columns_in_characters_and_the_source_line() {
        let text = "<robot>\r\n  <é a=\"1\"/>\nlast";
        let index = LineIndex::new(text);
        let at = text.find("a=").expect("a");
        let l = index.locate("f.urdf", at);
        assert_eq!((l.line, l.column), (2, 6));
        assert_eq!(l.source_line, "  <é a=\"1\"/>");
        assert_eq!(index.locate("f", 0).line, 1);
        assert_eq!(index.locate("f", text.len() + 10).line, 3);
    }

    #[test]
    fn suggestions_prefer_names_containing_the_wanted_one_then_close_spellings() {
        let names = ["Right_index_q1", "Left_index_q1", "Left_middle_q1"];
        assert_eq!(
            suggest("index_q1", "Left_index_q2", names.into_iter()).as_deref(),
            Some("Left_index_q1")
        );
        assert_eq!(
            suggest("index_q1", "Right_index_q2", names.into_iter()).as_deref(),
            Some("Right_index_q1")
        );
        assert_eq!(
            suggest("bb", "j", ["a", "b"].into_iter()).as_deref(),
            Some("b")
        );
        assert_eq!(
            suggest("shoulder", "j", ["elbow", "wrist"].into_iter()),
            None
        );
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn warnings_are_located_like_errors() {
        let text = "a\r\nbé c\n\nd e f\ng";
        let offsets = [0, 1, 3, 6, 8, 9, 10, 12, 14, 15, text.len()];
        let raw = offsets
            .iter()
            .map(|&offset| RawWarning {
                offset,
                kind: WarningKind::TextureWithoutFile,
            })
            .collect();
        let index = LineIndex::new(text);
        for (w, &o) in locate_warnings(text, "f", raw).iter().zip(&offsets) {
            assert_eq!(w.location, index.locate("f", o), "offset {o}");
        }
    }
}
