//! MJCF (MuJoCo's XML): a reader that builds a [`Model`] whose
//! configuration is exactly MuJoCo's `qpos`, and reports what a tree of
//! joints cannot hold (loop closures, couplings, tendons, mocap bodies).
//!
//! - Bodies nested in `<worldbody>` (and `<frame>`s) become links named as in
//!   the file, in MuJoCo's body order; an unnamed body is `body#N`, with `N`
//!   its MuJoCo body id (the world is 0). Sites become frames named as in
//!   the file (unnamed: `site#N`, the MuJoCo site id). Unnamed joints are
//!   `joint#N` (the MuJoCo joint id).
//! - Joints `hinge`, `slide`, `ball`, `free` (and `<freejoint>`), several per
//!   body in order, with `pos` and `ref`: at `qpos = ref` a body sits where
//!   the file puts it. `q` is MuJoCo's `qpos`: one value per hinge and
//!   slide, `qw qx qy qz` per ball, `x y z qw qx qy qz` per free joint, in
//!   MuJoCo's joint order (see [`QuaternionOrder::WXyz`]).
//! - `<default>` classes (nested, `class`, `childclass`), `<include>`,
//!   `<compiler angle eulerseq autolimits meshdir assetdir>` (MJCF's
//!   default unit is the degree), every orientation form (`quat`, `euler`,
//!   `axisangle`, `xyaxes`, `zaxis`; `fromto` on sites and geoms) on bodies,
//!   frames, sites, geoms and cameras.
//! - Joint ranges become limits when the joint is limited (`limited`, or a
//!   range under `autolimits`, MuJoCo's default).
//! - `<equality><joint>` becomes a [`Coupling`]; by default every joint
//!   stays in `q` (MuJoCo's layout) and couplings are reported;
//!   [`Options::couplings`] = [`CouplingMode::Mimic`] makes the linear ones
//!   mimic joints instead (they then leave `q`). `connect` and `weld`
//!   equalities are [`LoopClosure`]s; tendons are [`Tendon`]s; mocap bodies
//!   are fixed at their file pose and listed. Nothing is dropped silently.
//!
//! ```
//! let xml = r#"<mujoco><worldbody><body name="arm" pos="0 0 1">
//!   <joint name="shoulder" type="hinge" axis="0 1 0" range="-90 90"/>
//!   <site name="tip" pos="0.5 0 0"/></body></worldbody></mujoco>"#;
//! let mjcf = fkin::mjcf::parse(xml, "arm.xml", &Default::default()).unwrap();
//! assert_eq!(mjcf.model.nq(), 1);
//! let limits = mjcf.model.variables()[0].upper;
//! assert!((limits - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
//! ```

mod build;
mod orient;
mod xml;

use std::path::Path;

use crate::model::{Model, ModelError};

pub use crate::model::QuaternionOrder;
pub use xml::{MAX_FILES, MAX_FILE_BYTES, MAX_INCLUDE_DEPTH, MAX_NESTING, MAX_TOTAL_BYTES};

/// What to do with `<equality><joint>` couplings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum CouplingMode {
    /// Keep every joint in `q` (MuJoCo's `qpos` layout) and report the
    /// couplings: the caller samples coupled joints consistently.
    #[default]
    Report,
    /// Make each active coupling with only a linear part (`polycoef = a0
    /// a1 0 0 0` between two hinges or slides) a mimic joint: the follower
    /// leaves `q`, which is then no longer MuJoCo's `qpos`. Others are
    /// reported.
    Mimic,
}

/// Reading options.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct Options {
    /// Couplings kept in `q` and reported, or made mimic joints.
    pub couplings: CouplingMode,
}

impl Options {
    /// Linear couplings as mimic joints.
    pub fn mimic() -> Self {
        Options {
            couplings: CouplingMode::Mimic,
        }
    }
}

/// A model read from MJCF and what its tree of joints does not hold.
#[derive(Clone, Debug)]
pub struct Mjcf {
    /// The model's name (`<mujoco model=...>`, else the file's stem).
    pub name: String,
    /// The kinematic model; `q` is MuJoCo's `qpos` (unless linear
    /// couplings were made mimic joints).
    pub model: Model,
    /// Body names in MuJoCo's body order (index = MuJoCo body id; 0 is `world`).
    pub bodies: Vec<String>,
    /// The parent of each body, by MuJoCo body id (`world` is its own).
    pub body_parents: Vec<usize>,
    /// Site names in MuJoCo's site order.
    pub sites: Vec<String>,
    /// Joints in MuJoCo's joint order.
    pub joints: Vec<JointInfo>,
    /// `connect` and `weld` equalities: loops the tree does not close.
    pub closures: Vec<LoopClosure>,
    /// `<equality><joint>` relations.
    pub couplings: Vec<Coupling>,
    /// Tendons (fixed and spatial), and `<equality><tendon>` relations.
    pub tendons: Vec<Tendon>,
    /// Mocap bodies, fixed at their file pose (MuJoCo moves them by
    /// `mocap_pos`/`mocap_quat`, not by `qpos`).
    pub mocap: Vec<String>,
    /// Files read: the main one, then every include.
    pub files: Vec<String>,
    /// Findings that change nothing fkin computes but a user should know.
    pub notes: Vec<String>,
}

impl Mjcf {
    /// Each body's parent body, by name (`world`'s children included; not
    /// `world` itself, nor bodies without a name): the tree a URDF written
    /// from [`Mjcf::model`] follows
    /// (`fkin::urdf::writer::document_from_model_in_tree`).
    pub fn body_tree(&self) -> std::collections::HashMap<String, String> {
        self.bodies
            .iter()
            .zip(&self.body_parents)
            .enumerate()
            .skip(1)
            .filter(|(_, (name, &p))| !name.is_empty() && !self.bodies[p].is_empty())
            .map(|(_, (name, &p))| (name.clone(), self.bodies[p].clone()))
            .collect()
    }
}

/// One joint as MuJoCo numbers it.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    /// Name (generated `joint#N` when the file gives none).
    pub name: String,
    /// `hinge`, `slide`, `ball` or `free`.
    pub kind: &'static str,
    /// The body it moves.
    pub body: String,
    /// Its first index into `qpos`.
    pub qpos_address: usize,
    /// Its `qpos0` values (MuJoCo's reference configuration: `ref` for
    /// hinges and slides, the identity for balls, the body's file pose for
    /// free joints).
    pub qpos0: Vec<f64>,
}

/// A `connect` or `weld` equality, not enforced by the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopClosure {
    /// Its name, when it has one.
    pub name: Option<String>,
    /// `connect` or `weld`.
    pub kind: String,
    /// The two bodies it ties (the second is `world` when not given).
    pub bodies: [String; 2],
    /// Whether the equality is active at start.
    pub active: bool,
    /// Where it is, `FILE:LINE:COL`.
    pub at: String,
}

/// `joint1 − qpos0₁ = Σ aₖ (joint2 − qpos0₂)ᵏ` (MuJoCo's `<equality><joint>`).
#[derive(Clone, Debug, PartialEq)]
pub struct Coupling {
    /// Its name, when it has one.
    pub name: Option<String>,
    /// The joint constrained (`joint1`).
    pub follower: String,
    /// The joint it follows (`joint2`); `None`: `joint1` is held at `a0`.
    pub master: Option<String>,
    /// `a0 … a4`.
    pub polycoef: [f64; 5],
    /// Whether the equality is active at start.
    pub active: bool,
    /// Whether it became a mimic joint ([`CouplingMode::Mimic`]).
    pub mimic: bool,
    /// Where it is, `FILE:LINE:COL`.
    pub at: String,
}

impl Coupling {
    /// Whether only the constant and linear coefficients are non-zero.
    pub fn is_linear(&self) -> bool {
        self.polycoef[2..].iter().all(|c| *c == 0.0)
    }
}

/// A tendon or a tendon equality.
#[derive(Clone, Debug, PartialEq)]
pub struct Tendon {
    /// Its name, when it has one.
    pub name: Option<String>,
    /// `fixed`, `spatial`, or `equality`.
    pub kind: &'static str,
    /// For fixed tendons: `(joint, coef)`, the tendon length being
    /// `Σ coef · qpos`; for spatial tendons the sites it passes; for an
    /// equality, the tendons it relates (coef 0).
    pub terms: Vec<(String, f64)>,
    /// Where it is, `FILE:LINE:COL`.
    pub at: String,
}

/// A located MJCF error.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: error: {kind}{}", included(.included_from))]
pub struct MjcfError {
    /// The file at fault.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// The line's text.
    pub source_line: String,
    /// What is wrong.
    pub kind: Box<ErrorKind>,
    /// The include chain, innermost first: `FILE:LINE:COL` of each
    /// `<include>` that led to the file.
    pub included_from: Vec<String>,
}

fn included(chain: &[String]) -> String {
    chain
        .iter()
        .map(|c| format!("\n  (included from {c})"))
        .collect()
}

impl MjcfError {
    /// The message with the offending line (a bounded window of it) and a
    /// caret under the column.
    pub fn with_source(&self) -> String {
        format!(
            "{self}\n{}",
            crate::diagnostic::caret(self.line, &self.source_line, self.column)
        )
    }
}

/// What is wrong with an MJCF file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// Malformed XML.
    #[error("malformed XML: {0}")]
    Xml(String),
    /// A NUL byte: not a text file.
    #[error("a NUL byte here: the file is not text; MJCF is XML text")]
    NotText,
    /// A byte that is not UTF-8 (the first), and what to do.
    #[error("{0} (an MJCF file is UTF-8 text)")]
    NotUtf8(String),
    /// The top element is not `<mujoco>`.
    #[error("the top element is <{0}>, expected <mujoco> ({hint})", hint = match .0.as_str() {
        "robot" => "this is a URDF, not MJCF",
        "sdf" => "this is an SDFormat file, not MJCF",
        _ => "is this MJCF?",
    })]
    NotMujoco(String),
    /// A file that could not be read.
    #[error("cannot read '{path}': {message}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// An included file that is nowhere to be found.
    #[error("included file '{file}' not found (tried {})", .tried.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    IncludeMissing {
        /// As written.
        file: String,
        /// Paths tried.
        tried: Vec<std::path::PathBuf>,
    },
    /// Files that include each other.
    #[error("include cycle: {}", .0.join(" → "))]
    IncludeCycle(Vec<String>),
    /// Includes nested too deep.
    #[error("includes nested more than {0} deep")]
    IncludeDepth(usize),
    /// Too many files.
    #[error("more than {0} files included")]
    TooManyFiles(usize),
    /// A file too large, or files too large together.
    #[error("'{0}' is too large (at most 64 MiB per file, 256 MiB in all)")]
    TooLarge(String),
    /// Elements nested too deep.
    #[error("elements are nested more than {0} levels deep")]
    TooDeep(usize),
    /// A required attribute is missing.
    #[error("missing attribute '{0}'")]
    Missing(&'static str),
    /// A number that does not parse or is not finite.
    #[error("attribute '{attr}': '{value}' is not a finite number")]
    BadNumber {
        /// The attribute.
        attr: String,
        /// Its text.
        value: String,
    },
    /// The wrong count of numbers.
    #[error("attribute '{attr}' needs {expected} numbers, got {got}")]
    Count {
        /// The attribute.
        attr: String,
        /// How many it takes.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// A keyword not among the allowed ones.
    #[error("attribute '{attr}': '{value}' is not one of {allowed}")]
    Keyword {
        /// The attribute.
        attr: String,
        /// Its text.
        value: String,
        /// The allowed words.
        allowed: &'static str,
    },
    /// A `class` or `childclass` naming no default class.
    #[error("unknown default class '{0}'")]
    UnknownClass(String),
    /// A top-level `<default>` with a class other than `main`.
    #[error("the top-level <default> is class 'main' and cannot be renamed '{0}'; nest <default class=\"{0}\"> inside it")]
    RenamedMain(String),
    /// Two default classes with one name.
    #[error("default class '{0}' is defined twice")]
    DuplicateClass(String),
    /// Two elements of one kind with one name.
    #[error("{what} name '{name}' is used twice (first at {first})")]
    DuplicateName {
        /// `body`, `joint` or `site`.
        what: &'static str,
        /// The name.
        name: String,
        /// `FILE:LINE:COL` of the first.
        first: String,
    },
    /// More than one orientation form on one element.
    #[error("orientation given twice ('{0}' and '{1}'): keep one")]
    TwoOrientations(String, String),
    /// A zero-length direction or quaternion.
    #[error("attribute '{0}' has zero length")]
    ZeroLength(String),
    /// An xyaxes whose axes are parallel.
    #[error("attribute 'xyaxes': the two axes are parallel")]
    ParallelAxes,
    /// A free joint not directly in a child of the world.
    #[error("free joint '{0}' is in a body that is not a child of the world; MuJoCo's free joint places its body in world coordinates, which fkin supports at the top level only")]
    NestedFree(String),
    /// A free joint with other joints in its body.
    #[error("free joint '{0}' shares its body with other joints; a free joint must be alone in its body")]
    FreeNotAlone(String),
    /// A joint directly in `<worldbody>`.
    #[error("a joint directly in <worldbody>: the world does not move; put the joint in a <body>")]
    WorldJoint,
    /// A mocap body not a child of the world, or with joints.
    #[error("mocap body '{0}' must be a child of the world without joints")]
    BadMocap(String),
    /// A limited joint whose range is empty.
    #[error("joint '{joint}': range [{lower}, {upper}] is empty (lower ≥ upper) but the joint is limited; give lower < upper or limited=\"false\"")]
    BadRange {
        /// The joint.
        joint: String,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A limited ball joint whose range does not start at 0.
    #[error("ball joint '{0}': a limited ball's range is \"0 MAX_ANGLE\"; give range[0] = 0 or limited=\"false\"")]
    BallRange(String),
    /// `fromto` on a shape that has no axis.
    #[error("fromto needs a capsule, cylinder, box or ellipsoid, not a {0}")]
    FromtoType(String),
    /// `fromto` with a `pos` other than zero (the element's or its class's).
    #[error("fromto and '{0}' both give the position (MuJoCo refuses both): keep one")]
    FromtoAndPose(String),
    /// `limited="auto"` with a range while `autolimits` is off.
    #[error("joint '{0}' has a range and limited=\"auto\", but <compiler autolimits=\"false\">: say limited=\"true\" or \"false\"")]
    AutoLimits(String),
    /// An equality or tendon naming a missing joint, body or site.
    #[error("{what} '{name}' is not defined in the model")]
    Unknown {
        /// `joint`, `body`, `site`, `tendon`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// An MJCF element fkin does not expand.
    #[error("<{0}> is not supported by fkin's MJCF reader (it generates bodies at compile time); expand the model with MuJoCo first (mj_saveLastXML)")]
    Unsupported(String),
    /// The compiled model is invalid.
    #[error("{0}")]
    Model(ModelError),
}

/// An error before its location is turned into `FILE:LINE:COL`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Raw {
    loc: xml::Loc,
    kind: ErrorKind,
}

impl Raw {
    pub(crate) fn new(loc: xml::Loc, kind: ErrorKind) -> Self {
        Raw { loc, kind }
    }

    fn locate(self, files: &xml::Files) -> MjcfError {
        let (line, column, source_line) = files.line_col(self.loc);
        let mut chain = Vec::new();
        let mut at = files.list[self.loc.file].included_from;
        while let Some(loc) = at {
            chain.push(where_is(files, loc));
            at = files.list[loc.file].included_from;
            if chain.len() > MAX_INCLUDE_DEPTH + 1 {
                break;
            }
        }
        MjcfError {
            file: files.list[self.loc.file].display.clone(),
            line,
            column,
            source_line,
            kind: Box::new(self.kind),
            included_from: chain,
        }
    }
}

/// `FILE:LINE:COL` of a location.
pub(crate) fn where_is(files: &xml::Files, loc: xml::Loc) -> String {
    let (line, column, _) = files.line_col(loc);
    format!("{}:{line}:{column}", files.list[loc.file].display)
}

/// Reads MJCF text; `file` names it in messages and locates its includes
/// (relative to its folder).
///
/// # Errors
/// [`MjcfError`] with the file, line and column at fault and the include
/// chain that led there.
pub fn parse(text: &str, file: &str, options: &Options) -> Result<Mjcf, MjcfError> {
    let path = Path::new(file);
    let on_disk = path.is_file().then(|| path.to_path_buf());
    let with_dir = on_disk.or_else(|| Some(path.to_path_buf()));
    read(text.to_string(), file.to_string(), with_dir, options)
}

/// Reads an MJCF file and its includes.
///
/// # Errors
/// As [`parse`]; a file that cannot be read is [`ErrorKind::Io`] at 1:1,
/// one that is not UTF-8 [`ErrorKind::NotUtf8`] at its first bad byte.
pub fn load(path: &Path, options: &Options) -> Result<Mjcf, MjcfError> {
    let display = path.display().to_string();
    let io_error = |message: String| MjcfError {
        file: display.clone(),
        line: 1,
        column: 1,
        source_line: String::new(),
        kind: Box::new(ErrorKind::Io {
            path: display.clone(),
            message,
        }),
        included_from: Vec::new(),
    };
    let bytes = xml::read_bounded(path)
        .map_err(|e| io_error(e.to_string()))?
        .ok_or_else(|| io_error("larger than 64 MiB".into()))?;
    let text =
        String::from_utf8(bytes).map_err(|e| xml::Files::not_utf8(display.clone(), path, e))?;
    read(text, display, Some(path.to_path_buf()), options)
}

/// Stack for reading: the XML parser and the body walk recurse once per
/// nesting level (bounded by [`MAX_NESTING`]), which in a debug build takes
/// more than the 2 MiB of a spawned thread's default stack at that depth.
const READER_STACK: usize = 64 << 20;

fn read(
    text: String,
    display: String,
    path: Option<std::path::PathBuf>,
    options: &Options,
) -> Result<Mjcf, MjcfError> {
    std::thread::scope(|s| {
        let reader = std::thread::Builder::new()
            .name("fkin-mjcf".into())
            .stack_size(READER_STACK)
            .spawn_scoped(s, || {
                read_here(text.clone(), display.clone(), path.clone(), options)
            });
        match reader.map(|h| h.join()) {
            Ok(Ok(result)) => result,
            // A panic is a bug: resume it here, where the caller can see it.
            Ok(Err(panic)) => std::panic::resume_unwind(panic),
            // No thread to be had: read on this one.
            Err(_) => read_here(text.clone(), display.clone(), path.clone(), options),
        }
    })
}

fn read_here(
    text: String,
    display: String,
    path: Option<std::path::PathBuf>,
    options: &Options,
) -> Result<Mjcf, MjcfError> {
    let stem = path
        .as_ref()
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "mjcf".into());
    let (files, root) = match xml::Files::load(text, display, path) {
        Ok(x) => x,
        Err((files, raw)) => return Err(raw.locate(&files)),
    };
    build::build(&files, &root, &stem, options).map_err(|raw| raw.locate(&files))
}
