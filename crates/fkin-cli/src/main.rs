//! `fkin`: forward kinematics from the command line.
//!
//! Each subcommand parses its arguments, resolves the robot source, calls
//! the `fkin` library and formats the result. Exit codes: 0 ok, 2 error;
//! a closed output pipe is not an error.

mod cmd;
mod format;
mod output;
mod plot;
mod source;

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    about = "Forward kinematics for DH, POE and URDF robots"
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
    /// Check a URDF file: its tree, joint counts and warnings (like check_urdf).
    Check(cmd::check::Args),
    /// Draw a URDF's link/joint graph as DOT or SVG (like urdf_to_graphiz).
    Graph(cmd::graph::Args),
    /// Serve a browser viewer with a slider per joint and exact frame poses.
    View(Box<cmd::view::Args>),
    /// Expand a xacro file into URDF (like the ROS `xacro` command).
    Xacro(cmd::xacro::Args),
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

fn main() -> ExitCode {
    let cli = Cli::parse_from(xacro_words(std::env::args_os().collect()));
    let mut xargs = Vec::new();
    for a in &cli.xacro_arg {
        match fkin::xacro::parse_arg(a) {
            Some(kv) => xargs.push(kv),
            None => {
                eprintln!("fkin: error: --xacro-arg '{a}': expected NAME:=VALUE");
                return ExitCode::from(2);
            }
        }
    }
    let _ = source::XACRO_ARGS.set(xargs);
    let mut out = std::io::stdout().lock();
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
    };
    let flushed = out.flush();
    match result.map(|_| flushed) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            eprintln!("fkin: error: writing output: {e}");
            ExitCode::from(2)
        }
        Err(CliError(msg)) if msg == BROKEN_PIPE => ExitCode::SUCCESS,
        // Messages that carry their own `FILE:LINE:COL: error:` are shown as they are.
        Err(CliError(msg)) if msg.lines().next().is_some_and(|l| l.contains(": error: ")) => {
            eprintln!("{msg}");
            ExitCode::from(2)
        }
        Err(CliError(msg)) => {
            eprintln!("fkin: error: {msg}");
            ExitCode::from(2)
        }
    }
}

/// The message of an I/O error for a closed pipe, which exits quietly.
pub const BROKEN_PIPE: &str = "Broken pipe (os error 32)";
