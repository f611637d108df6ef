//! xacro without ROS: the XML macro language of ROS robot descriptions,
//! expanded as the ROS 2 `xacro` package (2.x) does.
//!
//! ```no_run
//! let urdf = fkin::xacro::expand(
//!     "robot.urdf.xacro",
//!     [("prefix", "left_")],
//!     &fkin::xacro::Options::default(),
//! )?;
//! # Ok::<(), fkin::xacro::XacroError>(())
//! ```
//!
//! The language: `xacro:property` (values, defaults, blocks, `scope`,
//! lazy evaluation), `xacro:macro` (parameters with `:=` defaults, `^` and
//! `^|default` forwarding, `*block` and `**blocks`), `xacro:insert_block`,
//! `xacro:include` (with substitutions, globs, `ns`), `xacro:if` /
//! `xacro:unless`, `xacro:arg`, `xacro:element`, `xacro:attribute`,
//! `xacro:call`; `${expression}` (a Python subset, interpreted here: no
//! code runs) and `$(arg|find|env|optenv|eval|dirname|cwd ...)`; the `$$`
//! escapes. `$(find pkg)` searches the package folders of
//! [`crate::urdf::resources::Resolver`] (`--package-path`,
//! `ROS_PACKAGE_PATH`, `AMENT_PREFIX_PATH`).
//!
//! Files are read only by `xacro:include` and `xacro.load_yaml`; macro
//! recursion, include depth and output size are bounded ([`Options`]).

// Errors carry their location and stack by value: they are rare and read by people.
#![allow(clippy::result_large_err)]

mod dom;
mod engine;
mod expr;
mod scope;
mod value;

use std::path::{Path, PathBuf};

pub use engine::{Expansion, SourceMap};

/// Stack of the expansion thread: room for `max_macro_depth` 200 with
/// large frames in debug builds.
const STACK_BYTES: usize = 1 << 30;

/// Largest file an expansion reads (the top file, includes, YAML).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Deepest element nesting of a file read, as the URDF reader's.
pub const MAX_NESTING: usize = 128;

/// Options of an expansion.
#[derive(Clone, Debug)]
pub struct Options {
    /// Folders with ROS packages for `$(find pkg)`, searched before
    /// `ROS_PACKAGE_PATH` and the `share` folders of `AMENT_PREFIX_PATH`.
    pub package_paths: Vec<PathBuf>,
    /// Deepest macro call nesting (a macro that calls itself without end
    /// stops here).
    pub max_macro_depth: usize,
    /// Deepest include nesting.
    pub max_include_depth: usize,
    /// Most XML nodes the expansion may produce.
    pub max_nodes: usize,
    /// Largest output, in bytes.
    pub max_output_bytes: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            package_paths: Vec::new(),
            max_macro_depth: 200,
            max_include_depth: 64,
            max_nodes: 5_000_000,
            max_output_bytes: 256 << 20,
        }
    }
}

/// What kind of fault an expansion met.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A file could not be read.
    Io,
    /// A file is not well-formed XML.
    Xml,
    /// An expression failed (syntax, undefined name, type, domain).
    Expression,
    /// `$(...)`: unknown command, undefined argument, missing package or variable.
    Substitution,
    /// A property definition is wrong.
    Property,
    /// A macro definition or call is wrong.
    Macro,
    /// A xacro tag lacks an attribute or has a wrong one.
    Tag,
    /// An `xacro:if` / `xacro:unless` value is not a boolean.
    Condition,
    /// `xacro.load_yaml` failed.
    Yaml,
    /// A bound of [`Options`] was reached.
    Limit,
    /// `xacro.fatal(...)` was called.
    Fatal,
}

/// Where a fault is: file, byte offset, 1-based line and column.
pub type Location = crate::urdf::Location;

/// One level of the include and macro stack.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Frame {
    /// Inside macro `name`, called at `call`.
    Macro {
        /// The macro's name.
        name: String,
        /// The call.
        call: Location,
    },
    /// Inside file `file`, included at `include`.
    Include {
        /// The included file.
        file: String,
        /// The `xacro:include` element.
        include: Location,
    },
}

impl std::fmt::Display for Frame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Frame::Macro { name, call } => write!(f, "in macro '{name}' called from {call}"),
            Frame::Include { file, include } => {
                write!(f, "in file '{file}' included from {include}")
            }
        }
    }
}

/// An expansion error: what, where, and the macros and includes around it
/// (innermost first).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub struct XacroError {
    /// The kind of fault.
    pub kind: ErrorKind,
    /// What went wrong, in words (with how to fix it where known).
    pub message: String,
    /// Where (absent for faults outside any file, e.g. an unreadable top file).
    pub location: Option<Location>,
    /// The macro and include stack, innermost first.
    pub stack: Vec<Frame>,
}

impl std::fmt::Display for XacroError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.location {
            Some(l) => write!(f, "{l}: error: {}", self.message)?,
            None => write!(f, "error: {}", self.message)?,
        }
        for line in self.stack_lines() {
            write!(f, "\n  {line}")?;
        }
        Ok(())
    }
}

impl XacroError {
    /// The message followed by the offending line with a caret under the
    /// column, then the stack.
    pub fn with_source(&self) -> String {
        let mut s = match &self.location {
            Some(l) => format!(
                "{l}: error: {}\n{}",
                self.message,
                crate::diagnostic::render(l.line, &l.source_line, l.excerpt_column)
            ),
            None => format!("error: {}", self.message),
        };
        for line in self.stack_lines() {
            s.push_str(&format!("\n  {line}"));
        }
        s
    }

    /// The stack as lines for people, innermost first: a run of the same
    /// frame (a macro calling itself at one place) is one line with its
    /// count, not hundreds of copies.
    pub fn stack_lines(&self) -> Vec<String> {
        let mut lines = Vec::new();
        let mut i = 0;
        while i < self.stack.len() {
            let run = self.stack[i..]
                .iter()
                .take_while(|f| **f == self.stack[i])
                .count();
            lines.push(if run == 1 {
                self.stack[i].to_string()
            } else {
                format!("{} ({run} times in a row)", self.stack[i])
            });
            i += run;
        }
        lines
    }
}

/// A warning met while expanding (unknown attributes, unprefixed xacro
/// tags, redefined globals, `xacro.warning(...)`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// What.
    pub message: String,
    /// Where, when known.
    pub location: Option<Location>,
    /// Which kind of warning it is.
    pub kind: WarningKind,
}

/// The kind of a [`Warning`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum WarningKind {
    /// A non-finite number (`inf`, `-inf`, `nan`) written into the output,
    /// as the ROS `xacro` writes it: no URDF reader takes it as a length,
    /// an angle or a limit, so `fkin xacro` refuses the file unless told
    /// to write it.
    NonFiniteNumber {
        /// The expression, as written (`${big}`).
        expression: String,
        /// What it gave, as written out (`inf`, `-inf`, `nan`).
        value: String,
    },
    /// Anything else (unknown attributes, unprefixed xacro tags, redefined
    /// globals, `xacro.warning(...)`, ...).
    Other,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.location {
            Some(l) => write!(f, "{l}: warning: {}", self.message),
            None => write!(f, "warning: {}", self.message),
        }
    }
}

/// Expands the xacro file at `path` with arguments `args` (`name:=value`
/// on the xacro command line) into URDF text.
///
/// # Errors
/// [`XacroError`] with the file, line, column and macro stack of the fault.
pub fn expand<I, K, V>(
    path: impl AsRef<Path>,
    args: I,
    options: &Options,
) -> Result<String, XacroError>
where
    I: IntoIterator<Item = (K, V)>,
    K: Into<String>,
    V: Into<String>,
{
    expand_document(path, args, options).map(|e| e.xml)
}

/// Like [`expand`], with the warnings and the files read.
///
/// # Errors
/// See [`expand`].
pub fn expand_document<I, K, V>(
    path: impl AsRef<Path>,
    args: I,
    options: &Options,
) -> Result<Expansion, XacroError>
where
    I: IntoIterator<Item = (K, V)>,
    K: Into<String>,
    V: Into<String>,
{
    let path = path.as_ref();
    let text = crate::files::read_text_bounded(path, MAX_FILE_BYTES).map_err(|e| XacroError {
        kind: ErrorKind::Io,
        message: format!("cannot read '{}': {e}", path.display()),
        location: None,
        stack: Vec::new(),
    })?;
    expand_str(&text, path, args, options)
}

/// Expands xacro `text`, read from `path` (for messages, relative includes
/// and `$(dirname)`).
///
/// # Errors
/// See [`expand`].
pub fn expand_str<I, K, V>(
    text: &str,
    path: impl AsRef<Path>,
    args: I,
    options: &Options,
) -> Result<Expansion, XacroError>
where
    I: IntoIterator<Item = (K, V)>,
    K: Into<String>,
    V: Into<String>,
{
    let args = args
        .into_iter()
        .map(|(k, v)| (k.into(), v.into()))
        .collect();
    // Deep macro nesting recurses deeply: the walk gets a stack of its own
    // (address space only; pages are touched as used).
    let (text, path, options) = (
        text.to_string(),
        path.as_ref().to_path_buf(),
        options.clone(),
    );
    let worker = std::thread::Builder::new()
        .name("xacro".into())
        .stack_size(STACK_BYTES)
        .spawn(move || engine::Engine::new(&options, args).run(&text, &path));
    let failed = |what: &str| XacroError {
        kind: ErrorKind::Limit,
        message: format!("the expansion thread {what}"),
        location: None,
        stack: Vec::new(),
    };
    match worker {
        Ok(h) => h
            .join()
            .unwrap_or_else(|_| Err(failed("stopped unexpectedly"))),
        Err(_) => Err(failed("could not start")),
    }
}

/// Whether `text` looks like xacro: the xacro namespace is declared (the
/// ROS 1 or ROS 2 URI) or `<xacro:` tags are used.
pub fn is_xacro(text: &str) -> bool {
    text.contains("xmlns:xacro") || text.contains("ros.org/wiki/xacro") || text.contains("<xacro:")
}

/// Parses `name:=value` (the xacro command-line form of an argument).
pub fn parse_arg(s: &str) -> Option<(String, String)> {
    let (k, v) = s.split_once(":=")?;
    let k = k.trim();
    (!k.is_empty()).then(|| (k.to_string(), v.to_string()))
}
