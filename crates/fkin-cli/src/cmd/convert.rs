//! `fkin convert`: a robot (built-in, DH table or URDF) in another
//! description. The DH and POE targets live in [`super::convert_dh`].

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
    /// URDF XML: links for every link and tool frame, joints in q order.
    Urdf,
}

/// Options of `fkin convert`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The robot: a built-in name, a DH table or POE file (`.toml`, told
    /// apart by content), a URDF or xacro, an MJCF or SDFormat file (told
    /// apart by content); or use --robot / --dh / --poe / --urdf / --mjcf / --sdf.
    #[arg(value_name = "INPUT", conflicts_with_all = ["robot", "dh", "poe", "urdf", "mjcf", "sdf"], group = "floatable")]
    input: Option<String>,
    #[command(flatten)]
    robot: RobotArgs,
    /// Target form.
    #[arg(long, value_enum)]
    to: Target,
    /// First frame of the chain (default: the root link); DH and POE targets.
    #[arg(long, value_name = "LINK")]
    base: Option<String>,
    /// Last frame of the chain (default: the end effector); DH and POE targets.
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// Output format of the DH and POE targets (default: from the `-o`
    /// file's extension, `.toml` or `.json`, else text; TOML: the file that
    /// `--dh` or `--poe` reads). URDF is XML and takes none.
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Write here instead of standard output.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Maps the positional INPUT onto the robot options: `.toml` is a DH file,
/// `.urdf` a URDF, a known built-in name a robot.
/// `input` as the DH table or POE file its content says it is.
fn set_table(r: &mut RobotArgs, input: &str, kind: fkin::dh::FileKind) {
    match kind {
        fkin::dh::FileKind::Poe => r.poe = Some(PathBuf::from(input)),
        _ => r.dh = Some(PathBuf::from(input)),
    }
}

fn robot_args(args: &Args) -> Result<RobotArgs, CliError> {
    let r = input_args(args)?;
    // --floating-base may come with the positional INPUT (clap checks it
    // only against --urdf and --sdf): only a URDF or SDFormat robot floats.
    if r.floating_base && r.urdf.is_none() && r.sdf.is_none() {
        return Err(CliError(format!(
            "--floating-base puts a URDF or SDFormat robot on a floating base; '{}' is {}",
            args.input.as_deref().unwrap_or_default(),
            if r.robot.is_some() {
                "a built-in robot"
            } else if r.dh.is_some() {
                "a DH table"
            } else if r.poe.is_some() {
                "a product-of-exponentials file"
            } else {
                "an MJCF file (its free joints are in the model already)"
            }
        )));
    }
    Ok(r)
}

fn input_args(args: &Args) -> Result<RobotArgs, CliError> {
    let Some(input) = &args.input else {
        return Ok(args.robot.clone());
    };
    let mut r = args.robot.clone();
    let lower = input.to_ascii_lowercase();
    if lower.ends_with(".toml") {
        // A DH table or a product of exponentials: told by the content.
        let text = crate::source::read_text(std::path::Path::new(input), "DH or POE file")?;
        let kind = fkin::dh::file_kind(&text).map_or(fkin::dh::FileKind::Dh, |k| k.0);
        set_table(&mut r, input, kind);
        return Ok(r);
    }
    if lower.ends_with(".sdf") || lower.ends_with(".world") {
        r.sdf = Some(PathBuf::from(input));
        return Ok(r);
    }
    if lower.ends_with(".xml") && super::check_mjcf::is_mjcf(std::path::Path::new(input)) {
        r.mjcf = Some(PathBuf::from(input));
        return Ok(r);
    }
    if lower.ends_with(".urdf") || lower.ends_with(".xml") || lower.ends_with(".xacro") {
        r.urdf = Some(PathBuf::from(input));
        return Ok(r);
    }
    if fkin::robots::dh(input).is_some() {
        if std::path::Path::new(input).exists() {
            warnln!(
                "fkin: note: '{input}' is the built-in robot; to read the file of that name, give it \
                 as ./{input}"
            );
        }
        r.robot = Some(input.clone());
        return Ok(r);
    }
    let path = std::path::Path::new(input);
    // `-` is the standard input, as for `check -` and `--urdf -`.
    if (path.exists() && !path.is_dir()) || input == "-" {
        // No telling extension (a pipe, `/dev/stdin`): told by the content.
        let head = crate::source::head(path, 8192);
        let text = String::from_utf8_lossy(&head);
        let text = text.trim_start_matches('\u{feff}').trim_start();
        if super::check_mjcf::is_mjcf(path) {
            r.mjcf = Some(PathBuf::from(input));
            return Ok(r);
        }
        if super::check_sdf::is_sdf(path) {
            r.sdf = Some(PathBuf::from(input));
            return Ok(r);
        }
        if text.starts_with('<') {
            r.urdf = Some(PathBuf::from(input));
            return Ok(r);
        }
        let whole = crate::source::read_bytes(path).unwrap_or_default();
        if let Some((kind, _)) = std::str::from_utf8(&whole)
            .ok()
            .and_then(fkin::dh::file_kind)
        {
            set_table(&mut r, input, kind);
            return Ok(r);
        }
    }
    if path.exists() {
        // A folder, or a file that cannot be read: said as the other commands say it.
        if let Err(e) = crate::source::read_bytes(path) {
            return Err(CliError(format!("cannot read '{input}': {e}")));
        }
        return Err(CliError(format!(
            "'{input}': unknown file type; give a DH table or POE file (.toml), a URDF (.urdf) or an SDFormat file (.sdf)"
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
    if args.to == Target::Urdf {
        let mut given = Vec::new();
        if let Some(f) = args.format {
            given.push(format!("--format {}", format_name(f)));
        }
        if args.base.is_some() {
            given.push("--base".to_string());
        }
        if args.tip.is_some() {
            given.push("--tip".to_string());
        }
        if !given.is_empty() {
            return Err(CliError(format!(
                "--to urdf writes the whole robot as URDF XML: {} {} not apply (only to --to dh, mdh and poe)",
                given.join(", "),
                if given.len() == 1 { "does" } else { "do" }
            )));
        }
    }
    // The extension's warning waits for the conversion: a conversion that
    // fails writes no file for its name to be wrong about.
    let (format, extension_warning) = output_format(args);
    let robot_args = robot_args(args)?;
    let pending = match &args.output {
        Some(path) => {
            let inputs: Vec<&std::path::Path> = [
                &robot_args.dh,
                &robot_args.poe,
                &robot_args.urdf,
                &robot_args.mjcf,
                &robot_args.sdf,
            ]
            .into_iter()
            .flatten()
            .map(|p| p.as_path())
            .collect();
            Some(crate::output::prepare(&inputs, &[("-o", path.as_path())])?.remove(0))
        }
        None => None,
    };
    let robot = robot_args.load()?;
    let (base, tip) = (args.base.as_deref(), args.tip.as_deref());
    let mut buf: Vec<u8> = Vec::new();
    match args.to {
        Target::Dh | Target::Mdh => {
            let conv = if args.to == Target::Dh {
                Convention::Standard
            } else {
                Convention::Modified
            };
            convert_dh::run_dh(
                &robot.model,
                robot.degrees,
                conv,
                base,
                tip,
                format,
                &mut buf,
            )?
        }
        Target::Poe => convert_dh::run_poe(&robot.model, base, tip, format, &mut buf)?,
        Target::Urdf => {
            if let Some(sdf) = &robot.sdf {
                super::convert_sdf::check_urdf_can_hold(sdf)?;
            }
            let text = match (&robot.urdf, &robot.mjcf) {
                (_, Some(m)) => super::check_mjcf::to_urdf(m)?,
                // A URDF read as is keeps its visuals, collisions and inertia.
                (Some(urdf), _) if !robot_args.floating_base => {
                    fkin::urdf::writer::to_urdf(&urdf.document)
                        .map_err(|e| CliError(format!("{}: {e}", robot.name)))?
                }
                // Each link hung from its parent link as the source has it:
                // an SDFormat joint's <parent>, a table's previous frame
                // (without it, a joint hung from the link of the joint
                // before, `world` or `q1_motion`, not from its own parent).
                _ => {
                    let tree = match &robot.sdf {
                        Some(sdf) => sdf.link_tree(),
                        None if robot.model.ends_at_last_frame() => serial_tree(&robot.model),
                        None => Default::default(),
                    };
                    fkin::urdf::writer::model_to_urdf_in_tree(&robot.model, &tree)
                        .map_err(|e| CliError(format!("{}: {e}", robot.name)))?
                }
            };
            // (Not for a URDF written as it was read: its limits are its own.)
            if robot.mjcf.is_some() || robot.urdf.is_none() || robot_args.floating_base {
                let open = fkin::urdf::writer::unlimited_prismatic(&robot.model);
                if !open.is_empty() {
                    warnln!(
                        "fkin: note: prismatic joint{} {} {} no limits: written with ±{:e} m there, \
                         since a URDF prismatic joint needs a <limit>; give the real travel in \
                         the URDF",
                        if open.len() == 1 { "" } else { "s" },
                        open.iter().map(|n| format!("'{n}'")).collect::<Vec<_>>().join(", "),
                        if open.len() == 1 { "has" } else { "have" },
                        fkin::urdf::writer::NO_LIMIT
                    );
                }
            }
            buf.extend_from_slice(text.as_bytes());
        }
    }
    if let Some(w) = extension_warning {
        warnln!("{w}");
    }
    match pending {
        Some(p) => p.write(&buf, out)?,
        None => out.write_all(&buf)?,
    }
    Ok(())
}

/// `--format`, else what the `-o` file's extension says (`.toml`: the file
/// that `--dh` or `--poe` reads, `.json`), else the text table. An extension
/// that names another format than the one written gets a warning: the file
/// would not read back as its name says.
fn output_format(args: &Args) -> (Format, Option<String>) {
    let ext = args
        .output
        .as_ref()
        .filter(|p| p.as_os_str() != "-")
        .and_then(|p| p.extension())
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let by_ext = match ext.as_deref() {
        Some("toml") => Some(Format::Toml),
        Some("json") => Some(Format::Json),
        _ => None,
    };
    let format = args.format.or(by_ext).unwrap_or(Format::Text);
    let (Some(ext), Some(path)) = (ext.as_deref(), &args.output) else {
        return (format, None);
    };
    // What is written, whether the extension says it, and the one that would.
    let (written, fits, wanted) = match (args.to, format) {
        (Target::Urdf, _) => ("URDF XML", matches!(ext, "urdf" | "xml"), "urdf"),
        (_, Format::Text) => (
            "the text table",
            !matches!(ext, "toml" | "json" | "urdf" | "xml"),
            "txt",
        ),
        (_, Format::Toml) => ("TOML", ext == "toml", "toml"),
        (_, Format::Json) => ("JSON", ext == "json", "json"),
    };
    let warning = (!fits).then(|| {
        let also = if args.to == Target::Urdf {
            ""
        } else {
            ", or give the --format its name says"
        };
        format!(
            "fkin: warning: -o {} gets {written}, which its extension does not say; name it \
             .{wanted}{also}",
            path.display(),
        )
    });
    (format, warning)
}

fn format_name(f: Format) -> &'static str {
    match f {
        Format::Text => "text",
        Format::Toml => "toml",
        Format::Json => "json",
    }
}

/// A serial chain's link tree (a DH table's, a POE file's): each link frame
/// hangs from the one before it in the model's order.
fn serial_tree(model: &fkin::Model) -> std::collections::HashMap<String, String> {
    let links: Vec<&str> = model
        .frames()
        .iter()
        .filter(|f| f.kind == fkin::model::FrameKind::Link)
        .map(|f| f.name.as_str())
        .collect();
    links
        .windows(2)
        .map(|w| (w[1].to_string(), w[0].to_string()))
        .collect()
}
