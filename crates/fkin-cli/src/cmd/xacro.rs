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
    /// Write a non-finite number that an expression gives (`inf`, `nan`)
    /// into the output as the ROS xacro does, with a warning. Without it
    /// such a file is refused (exit 2): no URDF reader takes one as a
    /// length, an angle or a limit.
    #[arg(long)]
    allow_non_finite: bool,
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
    if !args.allow_non_finite {
        for w in &expansion.warnings {
            if let fkin::xacro::WarningKind::NonFiniteNumber { expression, value } = &w.kind {
                return Err(non_finite_error(w, expression, value));
            }
        }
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

/// The refusal of a non-finite number written out: where, the line with a
/// caret under the expression, and the two ways on.
fn non_finite_error(w: &fkin::xacro::Warning, expression: &str, value: &str) -> CliError {
    let message = format!(
        "'{expression}' is {value}: no URDF reader takes a non-finite number as a length, angle or limit; fix the \
         expression, or pass --allow-non-finite to write it as the ROS xacro does"
    );
    CliError(match &w.location {
        Some(l) => format!(
            "{l}: error: {message}\n{}",
            fkin::diagnostic::render(l.line, &l.source_line, l.excerpt_column)
        ),
        None => message,
    })
}
