//! Where a robot comes from: a built-in name, a DH table file or a URDF file.

use std::path::PathBuf;

use clap::Args as ClapArgs;
use fkin::dh::{people_number, DhFile, DhTable};

use crate::format::printable;
use fkin::urdf::{ModelOptions, Urdf};
use fkin::{robots, Model};

use crate::CliError;

/// The robot options shared by every command.
#[derive(ClapArgs, Debug, Clone)]
pub struct RobotArgs {
    /// A built-in robot (see `fkin robots`); the default is puma560.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["dh", "urdf", "poe"])]
    pub robot: Option<String>,
    /// A DH table file (TOML; see the README for the format).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["urdf", "poe"])]
    pub dh: Option<PathBuf>,
    /// A product-of-exponentials file (TOML: home pose and screws; see the README).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["urdf"])]
    pub poe: Option<PathBuf>,
    /// A URDF file. q holds its movable, non-mimic joints in file order.
    #[arg(long, value_name = "FILE", group = "floatable")]
    pub urdf: Option<PathBuf>,
    /// An MJCF (MuJoCo XML) file. q is MuJoCo's qpos (ball: qw qx qy qz,
    /// free: x y z qw qx qy qz); without --q, MuJoCo's qpos0.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["robot", "dh", "poe", "urdf", "floating_base"])]
    pub mjcf: Option<PathBuf>,
    /// A folder with ROS packages, for package:// URIs (repeatable; also
    /// read: ROS_PACKAGE_PATH, AMENT_PREFIX_PATH).
    #[arg(long = "package-path", value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
    /// Put a URDF robot on a floating base: joint `root_joint` from a new
    /// root link `universe`, 7 values `x y z qx qy qz qw` first in q. For
    /// an SDFormat model: its links that no joint moves float, each on a
    /// joint `world_to_LINK` whose 7 values are the link's world pose.
    #[arg(long, requires = "floatable")]
    pub floating_base: bool,
    /// An SDFormat file (1.4–1.9; see docs/SDF.md). q holds its movable,
    /// non-mimic joints in document order (universal: axis, then axis2).
    /// `model://` includes are searched in --package-path, then
    /// GZ_SIM_RESOURCE_PATH, IGN_GAZEBO_RESOURCE_PATH, SDF_PATH, GAZEBO_MODEL_PATH.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["robot", "dh", "poe", "urdf", "mjcf"], group = "floatable")]
    pub sdf: Option<PathBuf>,
    /// The model to read from an SDFormat <world> holding several.
    #[arg(long = "sdf-model", value_name = "NAME", requires = "sdf")]
    pub sdf_model: Option<String>,
}

/// The configuration options shared by the commands that evaluate one `q`.
#[derive(ClapArgs, Debug, Clone)]
pub struct ConfigArgs {
    /// Joint values in q order, comma-separated (radians and metres; an
    /// angle may carry its unit, `90deg`); omitted: the zero configuration.
    #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
    pub q: Option<String>,
    /// A joint value by name, `NAME=VALUE`, on top of --q (repeatable);
    /// an angle may carry its unit (`elbow=30deg`, `elbow=0.5rad`); planar
    /// and floating joints take `NAME.x=...`, `NAME.qw=...`.
    #[arg(long = "joint", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub joint: Vec<String>,
    /// Read revolute values of --q and --joint in degrees.
    #[arg(long)]
    pub deg: bool,
    /// Treat values outside the joint limits as an error, and for a URDF
    /// what its reader accepts leniently (see `fkin check --strict`).
    #[arg(long)]
    pub strict: bool,
}

/// Joint values as `parse_joint_values` read them, in radians: a value
/// written in degrees (`30deg`), or every angle with `deg`; an angle unit on
/// a length is an error naming `what`'s value.
pub fn in_radians(
    model: &fkin::Model,
    q: &mut [f64],
    units: &[Option<bool>],
    deg: bool,
    what: &str,
) -> Result<(), CliError> {
    for (i, ((v, var), unit)) in q.iter_mut().zip(model.variables()).zip(units).enumerate() {
        let angle = var.kind == fkin::model::VariableKind::Angle;
        if unit.is_some() && !angle {
            return Err(CliError(format!(
                "{what}: value {} is '{}', which is not an angle: write its value without an \
                 angle unit",
                i + 1,
                printable(&var.name)
            )));
        }
        if angle && unit.unwrap_or(deg) {
            *v = v.to_radians();
        }
    }
    Ok(())
}

impl ConfigArgs {
    /// The configuration these options give for `model`: `--q` (or the zero
    /// configuration), in radians, then `--joint` settings; values outside
    /// the limits warn on stderr, or fail with `--strict`.
    pub fn resolve(&self, robot: &Robot) -> Result<Vec<f64>, CliError> {
        let model = &robot.model;
        // The angle unit each --q value carries (`30deg`), if any.
        let mut units: Vec<Option<bool>> = Vec::new();
        let mut q = match &self.q {
            None => match &robot.mjcf {
                Some(m) => crate::cmd::check_mjcf::qpos0(m),
                None => model.neutral(),
            },
            Some(text) => crate::cmd::parse_joint_values(text, "--q")?
                .into_iter()
                .map(|(v, unit)| {
                    units.push(unit);
                    v
                })
                .collect(),
        };
        if q.len() != model.nq() {
            let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
            return Err(CliError(format!(
                "--q has {} values but robot '{}' has {} joint variables ({})",
                q.len(),
                printable(&robot.name),
                model.nq(),
                names.join(", ")
            )));
        }
        units.resize(q.len(), None);
        in_radians(model, &mut q, &units, self.deg, "--q")?;
        let q = crate::cmd::set_named_values(model, q, &self.joint, self.deg)?;
        // Angles in the unit the user gave them: --deg, a value written in
        // degrees (`30deg`), or a DH file in degrees.
        let written_deg = units.contains(&Some(true))
            || self.joint.iter().any(|s| {
                s.split_once('=')
                    .is_some_and(|(_, v)| crate::cmd::angle_unit(v).1 == Some(true))
            });
        let degrees = self.deg || written_deg || robot.degrees;
        // A quaternion's components have no limits of their own; what
        // matters is its norm (the quaternion is normalized).
        let vars = model.variables();
        for msg in quaternion_norms(model, &q) {
            if self.strict {
                return Err(CliError(format!("{msg} (--strict)")));
            }
            warnln!("fkin: warning: {msg}; give a unit quaternion");
        }
        // Angles of joints without limits that read like degrees (read in
        // radians without --deg, whatever unit the robot's file uses).
        if !self.deg && (self.q.is_some() || !self.joint.is_empty()) {
            let odd = beyond_full_turn(vars, &q, |_| true);
            if let Some(w) = full_turn_warning(&odd, "add --deg") {
                warnln!("fkin: warning: {w}");
            }
        }
        for v in model.limit_violations(&q)? {
            let kind = model.variables().get(v.index).map(|x| x.kind);
            let angle = kind == Some(fkin::model::VariableKind::Angle);
            let msg = format!(
                "joint '{}' = {}",
                printable(&v.name),
                outside(angle, degrees, v.value, v.lower, v.upper)
            );
            if self.strict {
                return Err(CliError(format!("{msg} (--strict)")));
            }
            let fix = if self.q.is_none() && self.joint.is_empty() && robot.mjcf.is_some() {
                "no --q was given, so this is MuJoCo's qpos0 (each joint at its ref): give values inside \
                 the limits with --q or --joint NAME=VALUE"
            } else if self.q.is_none() && self.joint.is_empty() {
                "no --q was given, so this is the zero configuration: give values inside the limits with \
                 --q or --joint NAME=VALUE"
            } else if angle
                && !self.deg
                && v.value.abs() > std::f64::consts::TAU
                && (v.lower..=v.upper).contains(&v.value.to_radians())
            {
                // 90 read as radians is outside; as degrees it is inside.
                "the value was read in radians: if it is in degrees, add --deg"
            } else {
                "give a value inside the limits (--strict makes this an error)"
            };
            warnln!("fkin: warning: {msg}; {fix}");
        }
        for v in model.mimic_limit_violations(&q)? {
            let angle = turns(model, &v.joint);
            let msg = format!(
                "mimic joint '{}' (following '{}') = {}",
                printable(&v.joint),
                printable(&v.master),
                outside(angle, degrees, v.value, v.lower, v.upper)
                    .replace("its limits", "its own limits")
            );
            if self.strict {
                return Err(CliError(format!("{msg} (--strict)")));
            }
            warnln!(
                "fkin: warning: {msg}; give '{}' a value that keeps it inside",
                printable(&v.master)
            );
        }
        Ok(q)
    }
}

/// `VALUE is outside its limits [LO, HI] UNIT`: angles in degrees (which
/// carry their sign) when `degrees`, else radians; lengths in metres.
pub(crate) fn outside(angle: bool, degrees: bool, value: f64, lower: f64, upper: f64) -> String {
    let show = |x: f64| {
        if angle && degrees {
            format!("{}°", people_number(x.to_degrees(), 4))
        } else {
            people_number(x, 6)
        }
    };
    let unit = match (angle, degrees) {
        (true, true) => "",
        (true, false) => " rad",
        (false, _) => " m",
    };
    format!(
        "{} is outside its limits [{}, {}]{unit}",
        show(value),
        show(lower),
        show(upper)
    )
}

/// A resolved robot.
pub struct Robot {
    /// Name shown in outputs.
    pub name: String,
    /// The compiled model.
    pub model: Model,
    /// The DH table, when the robot came from one.
    pub dh: Option<DhTable>,
    /// The URDF document, when the robot came from one.
    pub urdf: Option<Urdf>,
    /// The MJCF reading, when the robot came from one.
    pub mjcf: Option<fkin::mjcf::Mjcf>,
    /// The SDFormat reading, when the robot came from one.
    pub sdf: Option<fkin::sdf::Sdf>,
    /// Whether the robot's file gave angles in degrees (messages use them).
    pub degrees: bool,
    /// The URDF's text (a xacro file's expansion), when the robot came
    /// from one: what a calibrated URDF is written from.
    pub urdf_text: Option<String>,
}

/// `word` as one POSIX shell word: as it is when made of characters no
/// shell treats specially, else in single quotes.
pub fn shell_word(word: &str) -> String {
    let plain = !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./:=,+@%".contains(c));
    if plain {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

impl RobotArgs {
    /// These options as command-line words (shell-quoted), with the
    /// `--xacro-arg` values given: what another command needs to load the
    /// same robot (paths as given, so relative to the same folder).
    pub fn command_line(&self) -> String {
        let mut words: Vec<String> = Vec::new();
        let mut opt = |name: &str, value: &str| {
            words.push(name.to_string());
            words.push(shell_word(value));
        };
        if let Some(r) = &self.robot {
            opt("--robot", r);
        }
        for (name, path) in [
            ("--dh", &self.dh),
            ("--poe", &self.poe),
            ("--urdf", &self.urdf),
            ("--mjcf", &self.mjcf),
            ("--sdf", &self.sdf),
        ] {
            if let Some(p) = path {
                opt(name, &p.to_string_lossy());
            }
        }
        if let Some(m) = &self.sdf_model {
            opt("--sdf-model", m);
        }
        for p in &self.package_path {
            opt("--package-path", &p.to_string_lossy());
        }
        for (k, v) in XACRO_ARGS.get().into_iter().flatten() {
            opt("--xacro-arg", &format!("{k}:={v}"));
        }
        if self.floating_base {
            words.push("--floating-base".to_string());
        }
        words.join(" ")
    }

    /// Loads the robot these options name.
    pub fn load(&self) -> Result<Robot, CliError> {
        self.load_with(false)
    }

    /// Loads the robot; with `strict`, what the URDF reader reads leniently
    /// is an error (see `fkin::urdf::ParseOptions`).
    pub fn load_with(&self, strict: bool) -> Result<Robot, CliError> {
        if let (Some(m), None) = (&self.sdf_model, &self.sdf) {
            warnln!("{}", sdf_model_ignored(m));
        }
        if let Some(path) = &self.mjcf {
            return crate::cmd::check_mjcf::load(path);
        }
        if let Some(path) = &self.urdf {
            let (text, urdf) = read_urdf_with(path, &self.package_path, strict)?;
            let options = if self.floating_base {
                ModelOptions::floating()
            } else {
                ModelOptions::default()
            };
            let model = urdf
                .build(&text, &path.display().to_string(), &options)
                .map_err(urdf_error)?;
            // Limits read as "no limit" change what every command accepts,
            // and angles that look like degrees every pose: said on every
            // load, not only by `check` (under --strict a lenience is an
            // error already).
            for w in urdf.warnings.iter().filter(|w| match w.kind {
                fkin::urdf::WarningKind::LimitOrder { .. } => !strict,
                fkin::urdf::WarningKind::AngleInDegrees { .. }
                | fkin::urdf::WarningKind::LimitInDegrees { .. } => true,
                _ => false,
            }) {
                warnln!("{w}");
            }
            return Ok(Robot {
                name: urdf.document.name.clone(),
                model,
                dh: None,
                urdf: Some(urdf),
                sdf: None,
                mjcf: None,
                degrees: false,
                urdf_text: Some(text),
            });
        }
        if let Some(path) = &self.sdf {
            let sdf = read_sdf(
                path,
                &self.package_path,
                self.sdf_model.as_deref(),
                strict,
                self.floating_base,
            )?;
            for w in sdf.warnings.iter().filter(|w| {
                matches!(
                    w.kind,
                    fkin::sdf::WarningKind::LoopClosure { .. }
                        | fkin::sdf::WarningKind::LimitOrder { .. }
                        | fkin::sdf::WarningKind::ParallelAxes { .. }
                )
            }) {
                warnln!("{w}");
            }
            return Ok(Robot {
                name: sdf.name.clone(),
                model: sdf.model.clone(),
                dh: None,
                urdf: None,
                sdf: Some(sdf),
                mjcf: None,
                degrees: false,
                urdf_text: None,
            });
        }
        if let Some(path) = &self.poe {
            let text = read_text(path, "POE file")?;
            let (chain, warnings) =
                fkin::poe::PoeChain::from_toml_with_warnings(&text, &path.display().to_string())
                    .map_err(|e| with_caret(&e, e.line, &e.source_line, e.column))?;
            for w in &warnings {
                warnln!("{w}");
            }
            let degrees = text_says_degrees(&text);
            let model = fkin::convert::poe_to_model(&chain)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            return Ok(Robot {
                name: chain.name.clone(),
                model,
                dh: None,
                urdf: None,
                mjcf: None,
                sdf: None,
                degrees,
                urdf_text: None,
            });
        }
        if let Some(path) = &self.dh {
            let file = read_dh_file(path)?;
            let table = file.table;
            let model = table
                .to_model()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            return Ok(Robot {
                name: table.name.clone(),
                model,
                dh: Some(table),
                urdf: None,
                mjcf: None,
                sdf: None,
                degrees: file.degrees,
                urdf_text: None,
            });
        }
        let name = self.robot.as_deref().unwrap_or(robots::DEFAULT);
        let Some(table) = robots::dh(name) else {
            let names: Vec<&str> = robots::ALL.iter().map(|r| r.0).collect();
            return Err(CliError(format!(
                "unknown robot '{name}'; built-in robots are: {} (or give --dh FILE)",
                names.join(", ")
            )));
        };
        let model = table.to_model()?;
        Ok(Robot {
            name: name.to_string(),
            model,
            dh: Some(table),
            urdf: None,
            mjcf: None,
            sdf: None,
            degrees: false,
            urdf_text: None,
        })
    }
}

/// Reads an SDFormat file; `model://` URIs are searched in `package_paths`,
/// then the folders of [`fkin::sdf::RESOURCE_PATH_VARIABLES`]. With
/// `strict`, what the reader reads leniently (an axis left to its default,
/// limits with lower > upper) is an error.
pub fn read_sdf(
    path: &std::path::Path,
    package_paths: &[PathBuf],
    model: Option<&str>,
    strict: bool,
    floating_base: bool,
) -> Result<fkin::sdf::Sdf, CliError> {
    let mut options =
        fkin::sdf::Options::with_paths(package_paths.iter().cloned()).with_environment();
    if let Some(m) = model {
        options = options.with_model(m);
    }
    if floating_base {
        options = options.with_floating_base();
    }
    check_readable(path, "SDFormat file")?;
    let sdf = if is_stream(path) {
        let text = read_text(path, "SDFormat file")?;
        fkin::sdf::parse_str(&text, &path.display().to_string(), &options)
    } else {
        fkin::sdf::load_file(path, &options)
    }
    .map_err(|e| CliError(e.with_source()))?;
    if strict {
        if let Some(w) = sdf.warnings.iter().find(|w| w.kind.is_lenience()) {
            return Err(CliError(format!(
                "{}: error: {} without --strict; --strict makes it an error\n{}",
                w.location,
                w.kind,
                fkin::diagnostic::render(
                    w.location.line,
                    &w.location.source_line,
                    w.location.excerpt_column
                )
            )));
        }
    }
    Ok(sdf)
}

/// Reads and parses a DH table file, with the offending line in the message.
pub fn read_dh(path: &std::path::Path) -> Result<DhTable, CliError> {
    read_dh_file(path).map(|f| f.table)
}

/// The most a stream (a pipe, `/dev/stdin`) is read for one file.
const STREAM_LIMIT: u64 = 64 << 20;

/// The most a regular file named on the command line may hold: no robot
/// description or measurement file comes near it, and a larger one (a
/// sparse file of gigabytes) was read whole and then copied by the parser
/// that refused it, aborting when the memory ran out.
pub const FILE_LIMIT: u64 = 1 << 30;

/// A file's bytes, refused beyond `limit`: a regular file by its size
/// before it is read, a stream (or a file that grows) when it gives one
/// byte past the limit.
pub fn read_file(path: &std::path::Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let too_large = |size: Option<u64>| {
        std::io::Error::other(format!(
            "{}more than {} GiB, larger than any robot, measurement or cloud file; is it the \
             right file?",
            size.map_or(String::new(), |s| format!(
                "{:.1} GiB, ",
                s as f64 / (1u64 << 30) as f64
            )),
            limit >> 30
        ))
    };
    if let Ok(m) = std::fs::metadata(path) {
        if m.is_file() && m.len() > limit {
            return Err(too_large(Some(m.len())));
        }
    }
    fkin::files::read_bounded(path, limit)?.ok_or_else(|| too_large(None))
}

/// What was read of the streams named on the command line: their bytes,
/// or why they could not be read (a stream read in part is not read again:
/// its rest is not the file).
type StreamRead = Result<std::sync::Arc<[u8]>, String>;
static STREAMS: std::sync::Mutex<Vec<(PathBuf, StreamRead)>> = std::sync::Mutex::new(Vec::new());

/// Whether `path` is a stream (a pipe, a terminal, `/dev/stdin`, `<(cmd)`):
/// neither a regular file nor a folder, so readable once only.
pub fn is_stream(path: &std::path::Path) -> bool {
    is_stdin(path) || std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// For the readers that open their file themselves (MJCF and SDFormat,
/// which follow includes): a file that cannot be opened is one `cannot
/// read` line, as [`read_text`] says it, not an error at a made-up line.
pub fn check_readable(path: &std::path::Path, kind: &str) -> Result<(), CliError> {
    match std::fs::metadata(path) {
        Err(e) if !is_stream(path) => Err(CliError(format!(
            "cannot read {kind} '{}': {e}",
            path.display()
        ))),
        _ => Ok(()),
    }
}

/// `-`: the standard input, as a robot file.
fn is_stdin(path: &std::path::Path) -> bool {
    path.as_os_str() == "-"
}

/// The bytes of a file named on the command line. A stream can be read
/// once only, while a command may read its file twice (its format, then
/// its content): a stream's bytes, at most 64 MiB, are kept for the run.
pub fn read_bytes(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    if !is_stream(path) {
        return read_file(path, FILE_LIMIT);
    }
    let mut streams = STREAMS
        .lock()
        .map_err(|_| std::io::Error::other("an earlier read failed"))?;
    if let Some((_, read)) = streams.iter().find(|(p, _)| p == path) {
        return read
            .as_ref()
            .map(|b| b.to_vec())
            .map_err(|e| std::io::Error::other(e.clone()));
    }
    let read = read_stream(path);
    streams.push((
        path.to_path_buf(),
        read.as_ref()
            .map(|b| b.as_slice().into())
            .map_err(|e| e.to_string()),
    ));
    read
}

/// A stream's bytes, at most [`STREAM_LIMIT`].
fn read_stream(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    let got = if is_stdin(path) {
        fkin::files::read_at_most(std::io::stdin().lock(), STREAM_LIMIT)?
    } else {
        fkin::files::read_bounded(path, STREAM_LIMIT)?
    };
    got.ok_or_else(|| std::io::Error::other("more than 64 MiB from a stream; save it to a file"))
}

/// The first `n` bytes of a file named on the command line (fewer when it
/// is shorter; none when it cannot be read), without using up a stream.
pub fn head(path: &std::path::Path, n: usize) -> Vec<u8> {
    if is_stream(path) {
        let mut b = read_bytes(path).unwrap_or_default();
        b.truncate(n);
        return b;
    }
    let mut head = vec![0u8; n];
    let got = std::fs::File::open(path)
        .and_then(|mut f| std::io::Read::read(&mut f, &mut head))
        .unwrap_or(0);
    head.truncate(got);
    head
}

/// A file's text; one that is not UTF-8 is an error at the first bad byte,
/// with its line and column and that line (read lossily) with a caret, as
/// the MJCF and SDFormat readers show it.
/// An empty `kind` names no format ("cannot read 'FILE'").
pub fn read_text(path: &std::path::Path, kind: &str) -> Result<String, CliError> {
    let named = if kind.is_empty() {
        String::new()
    } else {
        format!("{kind} ")
    };
    let bytes =
        read_bytes(path).map_err(|e| format!("cannot read {named}'{}': {e}", path.display()))?;
    let kind = if kind.is_empty() { "file" } else { kind };
    String::from_utf8(bytes).map_err(|e| {
        let (line, column, what) = fkin::diagnostic::not_utf8(&e);
        let text = String::from_utf8_lossy(e.as_bytes());
        let source = text.lines().nth(line - 1).unwrap_or_default();
        CliError(format!(
            "{}:{line}:{column}: error: {what} (a {kind} is UTF-8 text)\n{}",
            path.display(),
            fkin::diagnostic::caret(line, source, column)
        ))
    })
}

/// Reads a DH table file with its angle unit; prints its warnings (angle
/// columns that look like the other unit) on stderr.
pub fn read_dh_file(path: &std::path::Path) -> Result<DhFile, CliError> {
    let text = read_text(path, "DH table")?;
    if text
        .trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('<')
    {
        return Err(CliError(format!(
            "{}: error: this is XML, not a DH table (TOML); a URDF or xacro file is read with \
             --urdf, MJCF with --mjcf, SDFormat with --sdf",
            path.display()
        )));
    }
    let file = DhFile::parse(&text, &path.display().to_string())
        .map_err(|e| with_caret(&e, e.line, &e.source_line, e.column))?;
    for w in &file.warnings {
        warnln!("{w}");
    }
    Ok(file)
}

/// Whether a POE file states `angles = "degrees"`.
fn text_says_degrees(text: &str) -> bool {
    fkin::dh::stated_degrees(text) == Some(true)
}

/// A `FILE:LINE:COL: error: …` message followed by the offending line (a
/// bounded window of it) and a caret under the column.
pub(crate) fn with_caret(
    e: &dyn std::fmt::Display,
    line: usize,
    source_line: &str,
    column: usize,
) -> CliError {
    CliError(format!(
        "{e}\n{}",
        fkin::diagnostic::caret(line, source_line, column)
    ))
}

/// `name:=value` arguments for xacro files (`--xacro-arg`, or trailing
/// `name:=value` words), set once by `main`.
pub static XACRO_ARGS: std::sync::OnceLock<Vec<(String, String)>> = std::sync::OnceLock::new();

/// Whether a xacro file was expanded with [`XACRO_ARGS`] in this run.
pub static XACRO_ARGS_USED: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// The warning for [`XACRO_ARGS`] that no xacro file took (most often a
/// joint value written the xacro way), once: `None` when there are none,
/// when a xacro file used them, or when it was taken already (by `fkin
/// check`, which counts it with the file's warnings, before `main`).
pub fn unused_xacro_args_warning() -> Option<String> {
    use std::sync::atomic::Ordering;
    if XACRO_ARGS_USED.load(Ordering::Relaxed) {
        return None;
    }
    let given: Vec<String> = XACRO_ARGS
        .get()
        .into_iter()
        .flatten()
        .map(|(k, v)| format!("{k}:={v}"))
        .collect();
    if given.is_empty() {
        return None;
    }
    XACRO_ARGS_USED.store(true, Ordering::Relaxed);
    Some(format!(
        "fkin: warning: {} ignored: no xacro file was read (a xacro argument sets a xacro \
         property; a joint value is --joint NAME=VALUE or --q)",
        given.join(" ")
    ))
}

/// The source map of the last xacro expansion read, for warnings and errors
/// computed later from its text ([`at_xacro_source`], [`urdf_error`]).
static LAST_MAP: std::sync::Mutex<Option<fkin::xacro::SourceMap>> = std::sync::Mutex::new(None);

/// The warnings of the last xacro expansion read (printed as it was read),
/// for `check`'s count.
static LAST_XACRO_WARNINGS: std::sync::Mutex<Vec<fkin::xacro::Warning>> =
    std::sync::Mutex::new(Vec::new());

/// The warnings of the xacro expansion [`read_urdf_with`] read last (none
/// for a plain URDF file).
pub fn last_xacro_warnings() -> Vec<fkin::xacro::Warning> {
    LAST_XACRO_WARNINGS
        .lock()
        .map(|w| w.clone())
        .unwrap_or_default()
}

/// A warning about the text [`read_urdf_with`] returned, moved to the xacro
/// source that wrote it (unchanged for plain URDF files).
pub fn at_xacro_source(mut w: fkin::urdf::Warning) -> fkin::urdf::Warning {
    if let Ok(guard) = LAST_MAP.lock() {
        if let Some(found) = guard.as_ref().and_then(|m| m.locate(w.location.offset)) {
            w.location = found;
        }
    }
    w
}

/// A xacro error for the user: with its place and line when it has one,
/// else its message alone (the `fkin: error:` prefix is added on output,
/// so the library's own `error:` would be said twice).
pub fn xacro_error(e: &fkin::xacro::XacroError) -> CliError {
    if e.location.is_some() {
        return CliError(e.with_source());
    }
    let mut s = e.message.clone();
    for line in e.stack_lines() {
        s.push_str(&format!("\n  {line}"));
    }
    CliError(s)
}

/// An error about the text [`read_urdf_with`] returned (building its
/// model), with the offending line, shown where the xacro source wrote it
/// with the macros and includes around it (unchanged for plain URDF files).
pub fn urdf_error(mut e: fkin::urdf::UrdfError) -> CliError {
    let stack = match LAST_MAP.lock() {
        Ok(guard) => guard
            .as_ref()
            .map_or_else(String::new, |m| m.relocate_error(&mut e)),
        Err(_) => String::new(),
    };
    CliError(format!("{}{stack}", e.with_source()))
}

/// Reads and checks a URDF file, or a xacro file (by its `.xacro` extension
/// or the xacro namespace in its text) expanded in memory with
/// [`XACRO_ARGS`] and `package_paths` for `$(find)`. URDF errors and
/// warnings in an expansion point at the xacro source that wrote the
/// element or attribute at fault. With `strict`, what the URDF reader reads
/// leniently is an error.
pub fn read_urdf_with(
    path: &std::path::Path,
    package_paths: &[PathBuf],
    strict: bool,
) -> Result<(String, Urdf), CliError> {
    let mut text = read_text(path, "URDF")?;
    let mut name = path.display().to_string();
    let mut map = None;
    if let Ok(mut last) = LAST_XACRO_WARNINGS.lock() {
        last.clear();
    }
    let by_extension = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"));
    if by_extension || fkin::xacro::is_xacro(&text) {
        let options = fkin::xacro::Options {
            package_paths: package_paths.to_vec(),
            ..fkin::xacro::Options::default()
        };
        let args = XACRO_ARGS.get().cloned().unwrap_or_default();
        XACRO_ARGS_USED.store(true, std::sync::atomic::Ordering::Relaxed);
        let expansion =
            fkin::xacro::expand_str(&text, path, args, &options).map_err(|e| xacro_error(&e))?;
        for w in &expansion.warnings {
            warnln!("{w}");
        }
        if let Ok(mut last) = LAST_XACRO_WARNINGS.lock() {
            last.clone_from(&expansion.warnings);
        }
        text = expansion.xml;
        name.push_str("[xacro]");
        map = Some(expansion.source_map);
    }
    // Faults in an expansion are shown where the xacro source wrote them.
    let at_source = |l: &mut fkin::urdf::Location| -> String {
        map.as_ref().map_or_else(String::new, |m| m.relocate(l))
    };
    let options = if strict {
        fkin::urdf::ParseOptions::strict()
    } else {
        fkin::urdf::ParseOptions::default()
    };
    let mut urdf = fkin::urdf::parse_with(&text, &name, &options).map_err(|mut e| {
        let stack = map
            .as_ref()
            .map_or_else(String::new, |m| m.relocate_error(&mut e));
        // A DH table or POE file given where a URDF was expected.
        let hint = match (&*e.kind, fkin::dh::file_kind(&text)) {
            (fkin::urdf::ErrorKind::NotXml, Some((fkin::dh::FileKind::Dh, _))) => {
                "\nthis is a DH table (it has `convention`): read it with --dh (as in `fkin pose --dh FILE`)"
            }
            (fkin::urdf::ErrorKind::NotXml, Some((fkin::dh::FileKind::Poe, _))) => {
                "\nthis is a product-of-exponentials file (it has `frame` or `[home]`): read it with --poe (as in `fkin pose --poe FILE`)"
            }
            _ => "",
        };
        CliError(format!("{}{stack}{hint}", e.with_source()))
    })?;
    for w in &mut urdf.warnings {
        at_source(&mut w.location);
    }
    if let Ok(mut guard) = LAST_MAP.lock() {
        *guard = map;
    }
    Ok((text, urdf))
}

/// The warning for [`beyond_full_turn`]'s values (none when there are
/// none), ending in `fix`, what to do when they are degrees.
pub(crate) fn full_turn_warning(odd: &[String], fix: &str) -> Option<String> {
    (!odd.is_empty()).then(|| {
        format!(
            "{} rad {} more than a full turn (no limits to check against); if {} degrees, {fix}",
            odd.join(", "),
            if odd.len() == 1 { "is" } else { "are" },
            if odd.len() == 1 {
                "it is in"
            } else {
                "they are in"
            }
        )
    })
}

/// `name = value` of each angle without limits beyond a full turn, of the
/// entries `bare` says were given without a unit: values that read like
/// degrees taken as radians (`fkin pose`, the viewer's `/api/fk`).
pub(crate) fn beyond_full_turn(
    vars: &[fkin::model::Variable],
    q: &[f64],
    bare: impl Fn(usize) -> bool,
) -> Vec<String> {
    vars.iter()
        .zip(q)
        .enumerate()
        .filter(|(i, (v, x))| {
            bare(*i)
                && v.kind == fkin::model::VariableKind::Angle
                && !(v.lower.is_finite() && v.upper.is_finite())
                && x.abs() > std::f64::consts::TAU
        })
        .map(|(_, (v, x))| format!("{} = {}", printable(&v.name), people_number(*x, 6)))
        .collect()
}

/// For each quaternion of `q` whose norm is not 1: that it is normalized,
/// so only its direction counts (`fkin pose`, the viewer's `/api/fk`).
pub(crate) fn quaternion_norms(model: &Model, q: &[f64]) -> Vec<String> {
    let vars = model.variables();
    let mut out = Vec::new();
    let mut i = 0;
    while i < vars.len() {
        if vars[i].kind != fkin::model::VariableKind::Quaternion {
            i += 1;
            continue;
        }
        let joint_of = |k: usize| {
            vars[k]
                .name
                .rsplit_once('.')
                .map_or(&*vars[k].name, |p| p.0)
        };
        let joint = joint_of(i);
        let end = (i..vars.len())
            .find(|&k| {
                vars[k].kind != fkin::model::VariableKind::Quaternion || joint_of(k) != joint
            })
            .unwrap_or(vars.len());
        // As FK normalises it (scaled by the largest component: the sum
        // of squares of 1e300 components overflows, of 1e-300 ones
        // underflows to 0); the order of the components does not matter.
        let norm = match q[i..end] {
            [w, x, y, z] => fkin::math::Quaternion { w, x, y, z }.norm(),
            _ => q[i..end].iter().map(|x| x * x).sum::<f64>().sqrt(),
        };
        if (norm - 1.0).abs() > 1e-6 && norm > 0.0 {
            let msg = format!(
                "the quaternion of joint '{}' has norm {}; it is normalized, so only its \
                 direction counts",
                printable(joint),
                if (1e-4..1e6).contains(&norm) {
                    people_number(norm, 6)
                } else if norm.is_infinite() {
                    // Components near 1e308: finite, their norm is not.
                    format!("above {:.1e}", f64::MAX)
                } else {
                    format!("{norm:.3e}")
                }
            );
            out.push(msg);
        }
        i = end;
    }
    out
}

/// Whether joint `name` turns (its values are angles): for the unit of a
/// mimic joint's value.
pub(crate) fn turns(model: &Model, name: &str) -> bool {
    model.joint_id(name).is_some_and(|j| {
        matches!(
            model.joints()[j.0].joint_type,
            fkin::model::JointType::Revolute { .. } | fkin::model::JointType::Continuous { .. }
        )
    })
}

/// The warning for `--sdf-model` given with a robot that is not an
/// SDFormat file (it was ignored without a word).
pub(crate) fn sdf_model_ignored(model: &str) -> String {
    format!(
        "fkin: warning: --sdf-model {} ignored: no SDFormat file was read (it chooses a model of \
         an SDFormat world)",
        printable(model)
    )
}
