//! `fkin convert`: a robot in another description.

use std::io::Write;

use crate::source::RobotArgs;
use crate::CliResult;

/// Options of `fkin convert`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
}

/// Runs `fkin convert`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let _ = (args, out);
    Err("fkin convert is not available yet".into())
}
