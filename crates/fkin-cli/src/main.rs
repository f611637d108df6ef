//! `fkin`: forward kinematics from the command line.
//!
//! Each subcommand parses its arguments, resolves the robot source, calls
//! the `fkin` library and formats the result. Exit codes: 0 ok, 2 error,
//! 130 stopped by Ctrl-C or SIGTERM (no partial output is left); a closed
//! output pipe is not an error.

/// `eprintln!` that ignores a failed write: a closed or full standard
/// error (`fkin ... 2>&1 | head -1`) must not turn a result into a panic.
macro_rules! warnln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

/// `eprint!` that ignores a failed write (see [`warnln!`]).
macro_rules! warn_print {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stderr(), $($t)*);
    }};
}

mod cmd;
mod format;
mod interrupt;
mod output;
mod plot;
mod source;

use std::io::Write;
use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

/// An error for the user: printed as `fkin: error: ...`, exit code 2.
#[derive(Debug)]
pub struct CliError(pub String);

impl<E: std::fmt::Display> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError(e.to_string())
    }
}

/// Result of a subcommand.
pub type CliResult = Result<(), CliError>;

#[derive(Parser)]
#[command(
    name = "fkin",
    version,
    about = "Forward kinematics for DH, POE, URDF, xacro, MJCF and SDFormat robots"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// An argument `name:=value` for a xacro robot file (repeatable; a
    /// bare `name:=value` word does the same).
    #[arg(long = "xacro-arg", value_name = "NAME:=VALUE", global = true)]
    xacro_arg: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Pose of the end effector, one frame or every link frame.
    Pose(cmd::pose::Args),
    /// Print a robot's DH table; `fkin dh detect` finds which convention explains a reference.
    Dh(Box<cmd::dh::Args>),
    /// List the built-in robots.
    Robots,
    /// Convert a robot to a DH table (standard or modified), screws (POE) or URDF.
    Convert(cmd::convert::Args),
    /// Jacobian of a frame in a named reference frame, with manipulability.
    Jacobian(cmd::jacobian::Args),
    /// Time forward kinematics for a robot (median ns per call).
    Bench(cmd::bench::Args),
    /// Reachable and dexterous workspace by sampling: volumes, clouds, pictures, design comparison.
    Workspace(Box<cmd::workspace::Args>),
    /// Check a robot file (URDF, xacro, MJCF, SDFormat, DH or POE): its tree, joint counts and warnings (like check_urdf).
    Check(cmd::check::Args),
    /// Draw a URDF's link/joint graph as DOT or SVG (like urdf_to_graphiz).
    Graph(cmd::graph::Args),
    /// Serve a browser viewer with a slider per joint and exact frame poses.
    View(Box<cmd::view::Args>),
    /// Expand a xacro file into URDF (like the ROS `xacro` command).
    Xacro(cmd::xacro::Args),
    /// Calibrate a robot's geometry from measured poses; `simulate` a campaign, `select` poses.
    Calibrate(Box<cmd::calibrate::Args>),
}

/// The command line with bare `name:=value` words turned into
/// `--xacro-arg name:=value` (except for `fkin xacro`, which takes them as
/// they are).
fn xacro_words(argv: Vec<std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    if argv.get(1).is_some_and(|a| a == "xacro") {
        return argv;
    }
    let mut out = Vec::with_capacity(argv.len());
    let mut prev_is_option = false;
    for a in argv {
        let word = a
            .to_str()
            .is_some_and(|s| !s.starts_with('-') && fkin::xacro::parse_arg(s).is_some());
        if word && !prev_is_option {
            out.push("--xacro-arg".into());
        }
        prev_is_option = a == "--xacro-arg";
        out.push(a);
    }
    out
}

/// A command-line error from the parser as the documented single line
/// `fkin: error: ...`, with the usage and where the full help is.
fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut message = String::new();
    let mut tips = Vec::new();
    let mut usage = None;
    for line in text.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if let Some(m) = line.strip_prefix("error: ") {
            message = m.to_string();
        } else if let Some(t) = line.strip_prefix("tip: ") {
            tips.push(t.to_string());
        } else if let Some(u) = line.strip_prefix("Usage: ") {
            usage = Some(u.to_string());
        } else if line.starts_with("For more information") {
        } else if !message.is_empty() && usage.is_none() && tips.is_empty() {
            message.push(' ');
            message.push_str(line);
        }
    }
    let mut out = format!("fkin: error: {message}");
    for t in tips {
        out.push_str(&format!("; {t}"));
    }
    if let Some(u) = usage {
        let command: Vec<&str> = u
            .split_whitespace()
            .take_while(|w| !w.starts_with(['[', '<', '-']))
            .collect();
        out.push_str(&format!(
            " (usage: {u}; see '{} --help')",
            command.join(" ")
        ));
    } else {
        let sub: Vec<String> = std::env::args()
            .skip(1)
            .take_while(|a| !a.starts_with('-'))
            .take(2)
            .collect();
        let known = |w: &String| Cli::command().find_subcommand(w).is_some();
        let words: Vec<&String> = match sub.first() {
            Some(first) if known(first) => {
                let nested = sub.get(1).filter(|w| {
                    Cli::command()
                        .find_subcommand(first)
                        .is_some_and(|c| c.find_subcommand(w.as_str()).is_some())
                });
                std::iter::once(first).chain(nested).collect()
            }
            _ => Vec::new(),
        };
        let mut cmd = String::from("fkin");
        for w in words {
            cmd.push(' ');
            cmd.push_str(w);
        }
        out.push_str(&format!(" (see '{cmd} --help')"));
    }
    out
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse_from(xacro_words(std::env::args_os().collect())) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            warnln!("{}", one_line(&e));
            return ExitCode::from(2);
        }
    };
    let mut xargs = Vec::new();
    for a in &cli.xacro_arg {
        match fkin::xacro::parse_arg(a) {
            Some(kv) => xargs.push(kv),
            None => {
                warnln!("fkin: error: --xacro-arg '{a}': expected NAME:=VALUE");
                return ExitCode::from(2);
            }
        }
    }
    let _ = source::XACRO_ARGS.set(xargs);
    interrupt::install();
    let mut out = Stdout {
        inner: std::io::stdout().lock(),
        failed: None,
    };
    let result = match cli.command {
        Command::Pose(a) => cmd::pose::run(&a, &mut out),
        Command::Dh(a) => cmd::dh::run(&a, &mut out),
        Command::Robots => cmd::robots(&mut out),
        Command::Bench(a) => cmd::bench::run(&a, &mut out),
        Command::Workspace(a) => cmd::workspace::run(&a, &mut out),
        Command::Jacobian(a) => cmd::jacobian::run(&a, &mut out),
        Command::Check(a) => cmd::check::run(&a, &mut out),
        Command::Graph(a) => cmd::graph::run(&a, &mut out),
        Command::Convert(a) => cmd::convert::run(&a, &mut out),
        Command::View(a) => cmd::view::run(&a, &mut out),
        Command::Xacro(a) => cmd::xacro::run(&a, &mut out),
        Command::Calibrate(a) => cmd::calibrate::run(&a, &mut out),
    };
    let flushed = out.flush();
    // `name:=value` words with no xacro file to take them: most often a
    // joint value written the xacro way.
    if result.is_ok() {
        if let Some(w) = source::unused_xacro_args_warning() {
            warnln!("{w}");
        }
    }
    match result.map(|_| flushed) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            warnln!("fkin: error: writing standard output: {e}");
            ExitCode::from(2)
        }
        Err(CliError(msg)) if msg == BROKEN_PIPE => ExitCode::SUCCESS,
        // A failed write to standard output, passed up as its message.
        Err(CliError(msg)) if out.failed.as_ref() == Some(&msg) => {
            warnln!("fkin: error: writing standard output: {msg}");
            ExitCode::from(2)
        }
        // Messages that carry their own `FILE:LINE:COL: error:` are shown as they are.
        Err(CliError(msg)) if msg.lines().next().is_some_and(|l| l.contains(": error: ")) => {
            warnln!("{msg}");
            ExitCode::from(2)
        }
        Err(CliError(msg)) => {
            warnln!("fkin: error: {msg}");
            ExitCode::from(2)
        }
    }
}

/// Standard output, remembering the message of its first failed write (so
/// that the error, passed up as text, can say where it happened).
struct Stdout<W> {
    inner: W,
    failed: Option<String>,
}

impl<W: Write> Stdout<W> {
    fn note<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        if let Err(e) = &r {
            self.failed.get_or_insert_with(|| e.to_string());
        }
        r
    }
}

impl<W: Write> Write for Stdout<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.inner.write(buf);
        self.note(r)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.inner.flush();
        self.note(r)
    }
}

/// The message of an I/O error for a closed pipe, which exits quietly.
pub const BROKEN_PIPE: &str = "Broken pipe (os error 32)";
