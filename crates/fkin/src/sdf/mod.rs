//! SDFormat (`.sdf`, versions 1.4–1.9): a position-aware reader that
//! resolves `<include>`s, the pose and frame graph of SDFormat 1.7+ (and
//! the older rules of 1.4–1.6), and builds a [`Model`] through
//! [`crate::ModelBuilder`].
//!
//! - [`load_file`] / [`parse_str`] read a file (and every file it
//!   includes), pick one model (a `<world>` may hold several: choose with
//!   [`Options::model`]), resolve every pose at the zero configuration and
//!   build the model. Each failure is an [`SdfError`] with `FILE:LINE:COL`
//!   in the file where the fault is and the chain of `<include>`s that led
//!   there; findings that are not fatal are [`Warning`]s.
//! - The tree has a root body `world`. Links that no joint moves (a model
//!   without a joint to `world`) are fixed to it at their pose, by a
//!   generated fixed joint `world_to_LINK` (Gazebo and Drake let such a
//!   link float; fkin reports it as a warning), or, with
//!   [`Options::floating_base`], float on a generated floating joint of that
//!   name whose 7 values are the link's world pose.
//! - Joints: `revolute`, `continuous`, `prismatic`, `fixed`, `screw`
//!   (helical), and `universal` / `revolute2` as two revolute joints — `J`
//!   about `<axis>` from the parent to a generated body `J::intermediate`,
//!   then `J::axis2` about `<axis2>` into the child — so their two values
//!   come in the order axis, axis2; `ball` as a spherical joint of 4 values
//!   `J.qx J.qy J.qz J.qw` (a rotation quaternion about the joint frame's
//!   origin, fkin's order, as for floating joints). `gearbox` is not read.
//! - A link that is the child of two joints (a closed chain) keeps the
//!   first joint met breadth-first from the world in file order; the others
//!   are [`LoopClosure`]s, reported, never dropped silently.
//!
//! The configuration order is the document order of the movable, non-mimic
//! joints, nested models and includes expanded where they appear.
//!
//! ```
//! let text = r#"<sdf version="1.9"><model name="m">
//!   <link name="a"/><link name="b"><pose>0 0 1 0 0 0</pose></link>
//!   <joint name="j" type="revolute"><parent>a</parent><child>b</child>
//!     <axis><xyz>0 0 1</xyz></axis></joint></model></sdf>"#;
//! let sdf = fkin::sdf::parse_str(text, "m.sdf", &fkin::sdf::Options::default()).unwrap();
//! assert_eq!(sdf.model.nq(), 1);
//! ```

mod build;
mod read;

use std::path::{Path, PathBuf};

pub use crate::urdf::Location;
use crate::Model;

/// The deepest `<include>` chain followed.
pub const MAX_INCLUDE_DEPTH: usize = 32;
/// The most files read for one model (the top file and its includes).
pub const MAX_FILES: usize = 1024;
/// The largest file read, in bytes.
pub const MAX_FILE_BYTES: usize = 64 << 20;
/// The deepest element nesting accepted.
pub const MAX_NESTING: usize = 128;

/// How to read an SDFormat file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct Options {
    /// Folders searched for `model://NAME` (a folder `NAME` in one of them)
    /// and `package://PKG/...` (a folder `PKG`), in order.
    pub resource_paths: Vec<PathBuf>,
    /// The model to read from a `<world>` (or an `<sdf>`) holding several.
    pub model: Option<String>,
    /// Links that no joint moves (outside static models) float, as in
    /// Gazebo and Drake: each gets a floating joint `world_to_LINK` of 7
    /// values `x y z qx qy qz qw`, the link's pose in the world (first in
    /// q). Without it they are fixed at their pose in the file.
    pub floating_base: bool,
}

/// The environment variables read by [`Options::with_environment`], in
/// order: Gazebo (Harmonic and later), Ignition Gazebo, libsdformat,
/// Gazebo classic. Each holds folders separated by `:`.
pub const RESOURCE_PATH_VARIABLES: [&str; 4] = [
    "GZ_SIM_RESOURCE_PATH",
    "IGN_GAZEBO_RESOURCE_PATH",
    "SDF_PATH",
    "GAZEBO_MODEL_PATH",
];

impl Options {
    /// Options searching `paths` for `model://` URIs.
    pub fn with_paths(paths: impl IntoIterator<Item = PathBuf>) -> Self {
        Options {
            resource_paths: paths.into_iter().collect(),
            model: None,
            floating_base: false,
        }
    }

    /// Links that no joint moves float (see [`Options::floating_base`]).
    pub fn with_floating_base(mut self) -> Self {
        self.floating_base = true;
        self
    }

    /// Adds the folders of [`RESOURCE_PATH_VARIABLES`] after the ones given.
    pub fn with_environment(mut self) -> Self {
        for var in RESOURCE_PATH_VARIABLES {
            if let Some(v) = std::env::var_os(var) {
                self.resource_paths
                    .extend(std::env::split_paths(&v).filter(|p| !p.as_os_str().is_empty()));
            }
        }
        self
    }

    /// Chooses the model named `name`.
    pub fn with_model(mut self, name: impl Into<String>) -> Self {
        self.model = Some(name.into());
        self
    }
}

/// A joint that closes a kinematic loop: not part of the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopClosure {
    /// The joint (scoped name).
    pub joint: String,
    /// Its SDFormat type.
    pub kind: &'static str,
    /// Its parent link (or `world`).
    pub parent: String,
    /// Its child link, already reached through the tree.
    pub child: String,
    /// Where the joint is defined.
    pub location: Location,
}

/// One link of the tree, in depth-first order.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeLink {
    /// The link (scoped name), or `world` for the root.
    pub link: String,
    /// Depth below the root (0 for `world`).
    pub depth: usize,
    /// The joint that moves it (`None` for the root), with its SDFormat
    /// type (`fixed (generated)` for links fixed to the world by fkin).
    pub joint: Option<(String, &'static str)>,
}

/// A read SDFormat model.
#[derive(Clone, Debug)]
pub struct Sdf {
    /// The model's name.
    pub name: String,
    /// The SDFormat version of the file read first.
    pub version: String,
    /// The compiled model.
    pub model: Model,
    /// The tree, depth-first from `world`.
    pub tree: Vec<TreeLink>,
    /// Joints left out of the tree because their child was already reached.
    pub closures: Vec<LoopClosure>,
    /// SDFormat joint types with their counts, in order of first appearance.
    pub joint_counts: Vec<(&'static str, usize)>,
    /// Number of `<link>`s.
    pub links: usize,
    /// Non-fatal findings.
    pub warnings: Vec<Warning>,
    /// Every file read (the top file first), for messages.
    pub files: Vec<String>,
}

/// Reads `path` (and its includes) and builds the model.
///
/// # Errors
/// [`SdfError`] for a file that cannot be read, malformed XML, anything
/// SDFormat forbids or fkin does not read, located in the file at fault.
pub fn load_file(path: &Path, options: &Options) -> Result<Sdf, SdfError> {
    let mut ctx = read::Context::new(options);
    let doc = ctx.read_top(read::Input::Path(path.to_path_buf()))?;
    build::build(&ctx, doc)
}

/// Reads SDFormat text named `file` in messages; relative include paths
/// are taken from the folder of `file`.
///
/// # Errors
/// As [`load_file`].
pub fn parse_str(text: &str, file: &str, options: &Options) -> Result<Sdf, SdfError> {
    let mut ctx = read::Context::new(options);
    let doc = ctx.read_top(read::Input::Text(file.to_string(), text.to_string()))?;
    build::build(&ctx, doc)
}

/// An SDFormat error: what, where, and through which includes.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{location}: error: {kind}{}", chain(.included_from))]
pub struct SdfError {
    /// Where (the element or value at fault).
    pub location: Location,
    /// The `<include>`s that led to this file, innermost first.
    pub included_from: Vec<Location>,
    /// What (boxed to keep `Result`s small).
    pub kind: Box<ErrorKind>,
}

fn chain(from: &[Location]) -> String {
    from.iter()
        .map(|l| format!("\n  included from {l}"))
        .collect()
}

impl Sdf {
    /// Each link's parent link, by scoped name, from [`Sdf::tree`] (the
    /// joints' `<parent>` links): the tree a URDF written from
    /// [`Sdf::model`] follows (`fkin::urdf::writer::document_from_model_in_tree`).
    pub fn link_tree(&self) -> std::collections::HashMap<String, String> {
        let mut out = std::collections::HashMap::new();
        // Depth-first: a link's parent is the last link one level up.
        let mut path: Vec<&str> = Vec::new();
        for t in &self.tree {
            path.truncate(t.depth);
            if let Some(&parent) = path.last() {
                out.insert(t.link.clone(), parent.to_string());
            }
            path.push(&t.link);
        }
        out
    }
}

impl SdfError {
    /// The message with the offending source line and a caret; the include
    /// chain follows.
    pub fn with_source(&self) -> String {
        format!(
            "{}: error: {}\n{}{}",
            self.location,
            self.kind,
            crate::diagnostic::render(
                self.location.line,
                &self.location.source_line,
                self.location.excerpt_column
            ),
            chain(&self.included_from)
        )
    }
}

/// A non-fatal finding, with its place.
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
    /// Whether this is something read leniently (an axis left to its
    /// default, limits with lower > upper) rather than a plain fact; the CLI's
    /// `--strict` makes these errors.
    pub fn is_lenience(&self) -> bool {
        matches!(
            self,
            WarningKind::DefaultAxis { .. } | WarningKind::LimitOrder { .. }
        )
    }
}

/// What a [`Warning`] is about.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WarningKind {
    /// Links no joint moves, fixed to the world at their pose.
    #[error("{} link{} without a parent joint, fixed to the world at {} pose (Gazebo and Drake let {} float: --floating-base does): {}",
        .0.len(), if .0.len() == 1 { "" } else { "s" }, if .0.len() == 1 { "its" } else { "their" },
        if .0.len() == 1 { "it" } else { "them" }, .0.join(", "))]
    FixedRoots(Vec<String>),
    /// A joint left out of the tree: it closes a loop.
    #[error("joint '{joint}' ({kind}) closes a kinematic loop: its child '{child}' is already reached through the tree, so it is left out of the tree (a loop closure, not solved)")]
    LoopClosure {
        /// The joint.
        joint: String,
        /// Its type.
        kind: &'static str,
        /// Its child link.
        child: String,
    },
    /// Joints of a static model, read as fixed.
    #[error("model '{model}' is static: its {} joint{} are read as fixed: {}", .joints.len(), if .joints.len() == 1 { "" } else { "s" }, .joints.join(", "))]
    StaticJoints {
        /// The model.
        model: String,
        /// The joints.
        joints: Vec<String>,
    },
    /// A joint that moves without an `<axis>`: z of its frame is used.
    #[error(
        "joint '{joint}' has no <{axis}>; SDFormat's default 0 0 1 (z of the joint frame) is used"
    )]
    DefaultAxis {
        /// The joint.
        joint: String,
        /// `axis` or `axis2`.
        axis: &'static str,
    },
    /// A universal or revolute2 joint whose two axes are parallel.
    #[error(
        "joint '{joint}' ({kind}): <axis> and <axis2> are parallel, so its two variables turn \
         about one line (a Jacobian of rank one for the pair); give <axis2> across <axis>"
    )]
    ParallelAxes {
        /// The joint.
        joint: String,
        /// `universal` or `revolute2`.
        kind: &'static str,
    },
    /// `lower > upper`.
    #[error(
        "joint '{joint}': lower limit {} is above upper limit {}; read as no limit",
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
    /// A model without links: the model is the world frame alone.
    #[error("model '{0}' has no links: there is nothing to place but the world frame")]
    NoLinks(String),
    /// An element of a version that does not have it, skipped.
    #[error("<{element}> is not part of SDFormat {version}; skipped")]
    NotInVersion {
        /// The element.
        element: String,
        /// The file's version.
        version: String,
    },
}

/// What is wrong with an SDFormat file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file could not be read.
    #[error("cannot read '{path}': {why}")]
    Io {
        /// The path.
        path: String,
        /// The system's reason.
        why: String,
    },
    /// A byte that is not UTF-8 (the first), and what to do.
    #[error("{0} (an SDFormat file is UTF-8 text)")]
    NotUtf8(String),
    /// A file beyond [`MAX_FILE_BYTES`].
    #[error("the file has {0} bytes, more than the {max} read", max = MAX_FILE_BYTES)]
    TooLarge(u64),
    /// The XML itself is malformed.
    #[error("malformed XML: {0}")]
    Xml(String),
    /// Elements nested deeper than [`MAX_NESTING`], or models nested (across
    /// includes) deeper than 64.
    #[error("elements (or models, across includes) are nested more than {0} levels deep")]
    TooDeep(usize),
    /// The top element is not `<sdf>`.
    #[error("the top element is <{0}>, expected <sdf version=\"...\">{hint}", hint = if .0 == "robot" { " (this is a URDF: use --urdf)" } else { "" })]
    NotSdf(String),
    /// A version outside 1.4–1.9.
    #[error("SDFormat version '{0}' is not read: fkin reads 1.4 to 1.9 (convert older files with `gz sdf -p`)")]
    UnsupportedVersion(String),
    /// A required attribute is missing.
    #[error("<{element}> needs a '{attribute}' attribute")]
    MissingAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
    },
    /// A required child element is missing.
    #[error("<{element}> needs a <{child}> element")]
    MissingElement {
        /// The element.
        element: String,
        /// The missing child.
        child: &'static str,
    },
    /// A value that is not a finite number.
    #[error("<{element}>: '{token}' is not a finite number")]
    BadNumber {
        /// The element.
        element: String,
        /// The token.
        token: String,
    },
    /// The wrong count of numbers.
    #[error("<{element}>: expected {expected} numbers, found {found}")]
    WrongCount {
        /// The element.
        element: String,
        /// How many the format wants.
        expected: String,
        /// How many were given.
        found: usize,
    },
    /// A value that is not one of the allowed words.
    #[error("<{element}>: '{value}' is not {allowed}")]
    BadValue {
        /// The element or attribute.
        element: String,
        /// The value.
        value: String,
        /// What is allowed, in words.
        allowed: &'static str,
    },
    /// A quaternion of zero length.
    #[error("<pose rotation_format=\"quat_xyzw\">: the quaternion has zero length")]
    ZeroQuaternion,
    /// A joint type SDFormat does not have.
    #[error("joint '{joint}': unknown type '{kind}' (revolute, continuous, prismatic, fixed, screw, universal, revolute2 or ball)")]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type given.
        kind: String,
    },
    /// A joint type fkin cannot represent (yet).
    #[error("joint '{joint}' is a {kind} joint, which fkin does not read {why}")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
        /// Why, and what to do.
        why: &'static str,
    },
    /// Something of SDFormat that fkin does not read.
    #[error("{0}")]
    Unsupported(String),
    /// A name used twice in one scope.
    #[error("'{name}' names two elements of {model} (a {first} and a {second}); names must be unique there")]
    DuplicateName {
        /// The name.
        name: String,
        /// The model.
        model: String,
        /// What the first one is.
        first: &'static str,
        /// What the second one is.
        second: &'static str,
    },
    /// A reference to a frame that does not exist.
    #[error("{role} '{name}' is not a {what} of model '{model}'{}", did_you_mean(.suggestion))]
    UnknownFrame {
        /// Which reference (`relative_to`, `attached_to`, `parent`, ...).
        role: &'static str,
        /// The name given.
        name: String,
        /// What it should name.
        what: &'static str,
        /// The scope.
        model: String,
        /// The most similar name, if any is close.
        suggestion: Option<String>,
    },
    /// `relative_to` or `attached_to` references forming a cycle.
    #[error("the {0} references form a cycle: {cycle}", cycle = .1.join(" → "))]
    FrameCycle(&'static str, Vec<String>),
    /// A joint whose parent and child are one body.
    #[error("joint '{0}': parent and child are the same link")]
    SelfJoint(String),
    /// A joint whose child is the world.
    #[error("joint '{0}': the child cannot be the world")]
    ChildWorld(String),
    /// A zero axis.
    #[error("joint '{joint}': <{axis}><xyz> is zero (a joint that moves needs a direction)")]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// `axis` or `axis2`.
        axis: &'static str,
    },
    /// A model without links.
    #[error("model '{0}' has no links")]
    NoLinks(String),
    /// A file with no model.
    #[error("the file holds no <model>")]
    NoModel,
    /// A `<world>` or `<sdf>` with several models and none chosen.
    #[error("the file holds {} models: {}; choose one with --sdf-model NAME", .0.len(), .0.join(", "))]
    SeveralModels(Vec<String>),
    /// The model asked for is not in the file.
    #[error("no model '{wanted}' here; the models are: {}", .candidates.join(", "))]
    NoSuchModel {
        /// The name asked for.
        wanted: String,
        /// The models in the file.
        candidates: Vec<String>,
    },
    /// An include URI that could not be resolved.
    #[error("cannot resolve <uri>{uri}</uri>: {why}")]
    Unresolved {
        /// The URI.
        uri: String,
        /// Why, with the places searched.
        why: String,
    },
    /// An include chain that comes back to a file it is in.
    #[error("include cycle: {}", .0.join(" → "))]
    IncludeCycle(Vec<String>),
    /// Includes nested beyond [`MAX_INCLUDE_DEPTH`].
    #[error("includes are nested more than {0} deep")]
    IncludeTooDeep(usize),
    /// More than [`MAX_FILES`] files.
    #[error("more than {0} files are included")]
    TooManyFiles(usize),
    /// A mimic naming an unknown joint or a joint that is not one-valued.
    #[error("joint '{joint}' mimics '{leader}', {why}")]
    BadMimic {
        /// The follower.
        joint: String,
        /// The leader.
        leader: String,
        /// What is wrong.
        why: String,
    },
    /// A name SDFormat reserves: `world`, and `__NAME__`.
    #[error("{what} name '{name}' is reserved in SDFormat (`world` names the world frame, `__NAME__` names are the format's own): rename the {what}")]
    ReservedName {
        /// The name.
        name: String,
        /// `link`, `joint`, `frame` or `model`.
        what: &'static str,
    },
    /// The model could not be built.
    #[error("{0}")]
    Model(#[from] crate::model::ModelError),
}

fn did_you_mean(s: &Option<String>) -> String {
    s.as_ref()
        .map(|n| format!(" (did you mean '{n}'?)"))
        .unwrap_or_default()
}

/// Line and column of `offset` in `text`, with the source excerpt.
pub(crate) fn locate(text: &str, file: &str, offset: usize) -> Location {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text.as_bytes()[..start]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1;
    let end = text[offset..].find('\n').map_or(text.len(), |e| offset + e);
    let column = text[start..offset].chars().count() + 1;
    let (source_line, excerpt_column) =
        crate::diagnostic::excerpt(text[start..end].trim_end_matches('\r'), column);
    Location {
        file: file.to_string(),
        offset,
        line,
        column,
        source_line,
        excerpt_column,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_locate_to_lines_and_character_columns() {
        let text = "<sdf>\r\n  <é a=\"1\"/>\nlast";
        let at = text.find("a=").unwrap_or(0);
        let l = locate(text, "f.sdf", at);
        assert_eq!((l.line, l.column), (2, 6));
        assert_eq!(l.source_line, "  <é a=\"1\"/>");
        assert_eq!(locate(text, "f", text.len() + 5).line, 3);
        // Inside a multi-byte character: the character's start.
        let l = locate("é", "f", 1);
        assert_eq!((l.line, l.column), (1, 1));
    }
}
