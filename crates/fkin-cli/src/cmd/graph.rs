//! `fkin graph`: the link/joint graph of a URDF.

use std::io::Write;
use std::path::PathBuf;

use crate::CliResult;

/// Options of `fkin graph`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The URDF file.
    file: PathBuf,
}

/// Runs `fkin graph`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let _ = (args, out);
    Err("fkin graph is not available yet".into())
}
