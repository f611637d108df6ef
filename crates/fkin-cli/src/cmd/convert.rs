//! `fkin convert --to FORMAT`: a robot (built-in, DH table or URDF) in
//! another description.

use std::io::Write;
use std::path::PathBuf;

use crate::source::RobotArgs;
use crate::{CliError, CliResult};

/// Formats a robot can be converted to.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// URDF XML: links for every link and tool frame, joints in q order.
    Urdf,
}

/// Options of `fkin convert`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// The format to write.
    #[arg(long, value_enum)]
    to: Target,
    /// Write here instead of standard output.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Runs `fkin convert`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load()?;
    let text = match args.to {
        Target::Urdf => match &robot.urdf {
            // A URDF read as is keeps its visuals, collisions and inertia.
            Some(urdf) if !args.robot.floating_base => fkin::urdf::writer::to_urdf(&urdf.document),
            _ => fkin::urdf::writer::model_to_urdf(&robot.model)
                .map_err(|e| CliError(format!("{}: {e}", robot.name)))?,
        },
    };
    match &args.output {
        Some(path) => std::fs::write(path, text)
            .map_err(|e| CliError(format!("cannot write '{}': {e}", path.display())))?,
        None => out.write_all(text.as_bytes())?,
    }
    Ok(())
}
