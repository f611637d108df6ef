//! `fkin xacro FILE [name:=value ...] [-o OUT]`: what the ROS `xacro`
//! command prints, without ROS (see `fkin::xacro`).

use std::io::Write;
use std::path::PathBuf;

use crate::{CliError, CliResult};

/// Options of `fkin xacro`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The xacro file.
    file: PathBuf,
    /// Arguments `name:=value` (as `xacro` takes them).
    #[arg(value_name = "NAME:=VALUE")]
    args: Vec<String>,
    /// Write here instead of standard output (`-`: standard output).
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
    /// A folder with ROS packages, for $(find PKG) (repeatable; also read:
    /// ROS_PACKAGE_PATH, AMENT_PREFIX_PATH).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
}

/// Runs `fkin xacro`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let mut xargs: Vec<(String, String)> =
        crate::source::XACRO_ARGS.get().cloned().unwrap_or_default();
    crate::source::XACRO_ARGS_USED.store(true, std::sync::atomic::Ordering::Relaxed);
    for a in &args.args {
        let Some(kv) = fkin::xacro::parse_arg(a) else {
            return Err(CliError(format!(
                "argument '{a}': expected NAME:=VALUE (xacro arguments are written with ':=')"
            )));
        };
        xargs.push(kv);
    }
    let pending = match &args.output {
        Some(path) => Some(
            crate::output::prepare(&[args.file.as_path()], &[("-o", path.as_path())])?.remove(0),
        ),
        None => None,
    };
    let options = fkin::xacro::Options {
        package_paths: args.package_path.clone(),
        ..fkin::xacro::Options::default()
    };
    // Read as every robot file is (a stream at most 64 MiB, a byte that is
    // not UTF-8 shown at its line and column).
    let text = crate::source::read_text(&args.file, "")?;
    let expansion = fkin::xacro::expand_str(&text, &args.file, xargs, &options)
        .map_err(|e| crate::source::xacro_error(&e))?;
    if let Some(p) = &pending {
        p.check_not_read("-o", &expansion.files)?;
    }
    for w in &expansion.warnings {
        warnln!("{w}");
    }
    match pending {
        Some(p) => p.write(expansion.xml.as_bytes(), out)?,
        None => out.write_all(expansion.xml.as_bytes())?,
    }
    Ok(())
}
