//! `fkin dh`: print a robot's DH table.

use std::io::Write;

use crate::source::RobotArgs;
use crate::CliResult;

/// Options of `fkin dh`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
}

/// Prints the table like Robotics Toolbox's `print(robot)`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load()?;
    let Some(table) = &robot.dh else {
        return Err(crate::CliError(format!(
            "robot '{}' has no DH table (try `fkin convert --to dh`)",
            robot.name
        )));
    };
    write!(out, "{table}")?;
    Ok(())
}
