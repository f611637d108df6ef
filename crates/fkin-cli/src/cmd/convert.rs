//! `fkin convert`: a robot description in another form. The DH and POE
//! targets live in [`super::convert_dh`].

use std::io::Write;
use std::path::PathBuf;

use fkin::dh::Convention;

use super::convert_dh::{self, Format};
use crate::source::RobotArgs;
use crate::{CliError, CliResult};

/// What to convert to.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Standard DH table (Rz θ · Tz d · Tx a · Rx α).
    Dh,
    /// Modified DH table (Craig: Rx α · Tx a · Rz θ · Tz d).
    Mdh,
    /// Product of exponentials: space and body screws and the home pose.
    Poe,
}

/// Options of `fkin convert`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The robot: a built-in name or a DH table file (`.toml`); or use --robot / --dh.
    #[arg(value_name = "INPUT", conflicts_with_all = ["robot", "dh"])]
    input: Option<String>,
    #[command(flatten)]
    robot: RobotArgs,
    /// Target form.
    #[arg(long, value_enum)]
    to: Target,
    /// First frame of the chain (default: the root link).
    #[arg(long, value_name = "LINK")]
    base: Option<String>,
    /// Last frame of the chain (default: the end effector).
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// Output format (TOML: a DH table file for `--dh`).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Maps the positional INPUT onto the robot options: a path ending in
/// `.toml` is a DH file, a known built-in name a robot.
fn robot_args(args: &Args) -> Result<RobotArgs, CliError> {
    let Some(input) = &args.input else {
        return Ok(args.robot.clone());
    };
    let lower = input.to_ascii_lowercase();
    if lower.ends_with(".toml") {
        return Ok(RobotArgs {
            robot: None,
            dh: Some(PathBuf::from(input)),
        });
    }
    if lower.ends_with(".urdf") || lower.ends_with(".xacro") {
        return Err(CliError(format!(
            "'{input}': URDF input is read by the URDF front end; this build converts built-in robots and DH files"
        )));
    }
    if fkin::robots::dh(input).is_some() {
        return Ok(RobotArgs {
            robot: Some(input.clone()),
            dh: None,
        });
    }
    if std::path::Path::new(input).exists() {
        return Err(CliError(format!(
            "'{input}': unknown file type; give a DH table (.toml)"
        )));
    }
    let names: Vec<&str> = fkin::robots::ALL.iter().map(|r| r.0).collect();
    Err(CliError(format!(
        "'{input}' is neither a file nor a built-in robot ({})",
        names.join(", ")
    )))
}

/// Runs `fkin convert`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = robot_args(args)?.load()?;
    let (base, tip) = (args.base.as_deref(), args.tip.as_deref());
    match args.to {
        Target::Dh => convert_dh::run_dh(
            &robot.model,
            Convention::Standard,
            base,
            tip,
            args.format,
            out,
        ),
        Target::Mdh => convert_dh::run_dh(
            &robot.model,
            Convention::Modified,
            base,
            tip,
            args.format,
            out,
        ),
        Target::Poe => convert_dh::run_poe(&robot.model, base, tip, args.format, out),
    }
}
