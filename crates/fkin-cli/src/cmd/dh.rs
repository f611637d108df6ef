//! `fkin dh`: print a robot's DH table; `fkin dh detect`: find which
//! convention (or which common mistake) explains a reference.

use std::io::Write;
use std::path::PathBuf;

use fkin::detect::{detect, samples_from, DetectOptions, Sample};
use fkin::dh::DhTable;
use fkin::Transform;
use serde_json::json;

use crate::source::{read_dh, RobotArgs};
use crate::{CliError, CliResult};

/// Options of `fkin dh`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    action: Option<Action>,
    #[command(flatten)]
    robot: RobotArgs,
    /// Output format: `text`, the table for people, `json` (radians and
    /// metres, as `fkin convert --to dh --format json` writes it) or `toml`
    /// (the file `--dh` reads). Default: `json` for `-o FILE.json`, `toml`
    /// for `-o FILE.toml`, else `text`.
    #[arg(long, value_enum, hide_possible_values = true)]
    format: Option<Format>,
    /// Write here instead of standard output (`-`: standard output); never
    /// over the table read.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Subcommands of `fkin dh`.
#[derive(clap::Subcommand, Debug)]
pub enum Action {
    /// Which DH convention (or which usual mistake) explains a reference:
    /// a known end pose, or a second description of the same robot.
    Detect(DetectArgs),
}

/// Output format of `fkin dh detect`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A verdict for people.
    Text,
    /// Machine-readable verdict and corrected table.
    Json,
    /// The table as the TOML file `--dh` reads (`fkin dh` only).
    Toml,
}

/// Options of `fkin dh detect`.
#[derive(clap::Args, Debug)]
pub struct DetectArgs {
    /// The table to judge (--dh FILE, or a built-in --robot).
    #[command(flatten)]
    robot: RobotArgs,
    /// A known end pose: `x,y,z` (position only), `x,y,z,roll,pitch,yaw`
    /// (URDF rpy), or 16 numbers (row-major 4×4). Repeat with one --q each.
    #[arg(long, value_name = "POSE", allow_hyphen_values = true)]
    pose: Vec<String>,
    /// The configuration of each --pose (default: zero, for one pose).
    #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
    q: Vec<String>,
    /// Angles of --q and of the pose's rpy in degrees.
    #[arg(long)]
    deg: bool,
    /// A second DH table of the same robot as the reference.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["pose", "reference_robot"])]
    reference_dh: Option<PathBuf>,
    /// A built-in robot as the reference.
    #[arg(long, value_name = "NAME", conflicts_with = "pose")]
    reference_robot: Option<String>,
    /// A URDF of the same robot as the reference (the chain from --base to --tip).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["pose", "reference_robot", "reference_dh"])]
    reference_urdf: Option<PathBuf>,
    /// First link of the URDF chain (default: its root).
    #[arg(long, value_name = "LINK", requires = "reference_urdf")]
    base: Option<String>,
    /// Last link of the URDF chain (default: its last link).
    #[arg(long, value_name = "LINK", requires = "reference_urdf")]
    tip: Option<String>,
    /// Random configurations compared against a reference description
    /// (at most 10 000).
    #[arg(allow_negative_numbers = true, long, default_value = "12", value_parser = super::count_parser("samples", MAX_SAMPLES))]
    samples: u64,
    /// Largest error (m or rad) that counts as explained: a positive,
    /// finite number.
    #[arg(allow_negative_numbers = true, long, default_value_t = 1e-6, value_parser = parse_tolerance)]
    tolerance: f64,
    /// Output format (default: `json` for `-o FILE.json`, else `text`).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Write here instead of standard output (`-`: standard output); never
    /// over a file read.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Checks `output` against the files a run reads, before the work starts.
fn prepare_output(
    output: &Option<PathBuf>,
    inputs: &[&Option<PathBuf>],
) -> Result<Option<crate::output::Pending>, CliError> {
    let Some(path) = output else {
        return Ok(None);
    };
    let inputs: Vec<&std::path::Path> = inputs.iter().filter_map(|p| p.as_deref()).collect();
    Ok(Some(
        crate::output::prepare(&inputs, &[("-o", path.as_path())])?.remove(0),
    ))
}

/// Writes `buf` to the prepared output, or to `out`.
fn finish(pending: Option<crate::output::Pending>, buf: &[u8], out: &mut impl Write) -> CliResult {
    match pending {
        Some(p) => p.write(buf, out)?,
        None => out.write_all(buf)?,
    }
    Ok(())
}

/// The most reference configurations `dh detect` compares: each one costs
/// a pass over the table per reading tried.
const MAX_SAMPLES: u64 = 10_000;

fn parse_tolerance(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(_) => Err(format!(
            "'{s}' is not a usable tolerance: give a positive, finite error in m or rad, e.g. 1e-6"
        )),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

/// The format `fkin dh` and `fkin dh detect` write: the one asked for (a
/// `.json` file written as text is warned about), else `json` for a
/// `.json` file.
fn table_format(asked: Option<Format>, output: Option<&std::path::Path>) -> Format {
    let ext = output
        .and_then(|p| p.extension())
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let by_ext = match ext.as_deref() {
        Some("json") => Some(Format::Json),
        Some("toml") => Some(Format::Toml),
        _ => None,
    };
    match (asked, by_ext) {
        (Some(f), Some(e)) if f != e => {
            let name = |f: Format| match f {
                Format::Text => "text",
                Format::Json => "JSON",
                Format::Toml => "TOML",
            };
            warnln!(
                "fkin: warning: -o {}: writing {} into a .{} file as --format asks (leave out \
                 --format for {})",
                output.map_or(String::new(), |p| p.display().to_string()),
                name(f),
                ext.as_deref().unwrap_or_default(),
                name(e)
            );
            f
        }
        (Some(f), _) => f,
        (None, Some(e)) => e,
        (None, None) => Format::Text,
    }
}

/// Runs `fkin dh` (prints the table) or its subcommand.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    if let Some(Action::Detect(d)) = &args.action {
        let r = &d.robot;
        let pending = prepare_output(
            &d.output,
            &[
                &r.dh,
                &r.poe,
                &r.urdf,
                &r.mjcf,
                &r.sdf,
                &d.reference_dh,
                &d.reference_urdf,
            ],
        )?;
        let mut buf = Vec::new();
        run_detect(d, &mut buf)?;
        return finish(pending, &buf, out);
    }
    let r = &args.robot;
    let pending = prepare_output(&args.output, &[&r.dh, &r.poe, &r.urdf, &r.mjcf, &r.sdf])?;
    let mut buf: Vec<u8> = Vec::new();
    print_table(args, &mut buf)?;
    finish(pending, &buf, out)
}

fn print_table(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load()?;
    let Some(table) = &robot.dh else {
        // A file of another description: say how to get its table.
        let r = &args.robot;
        let file = [&r.poe, &r.urdf, &r.mjcf, &r.sdf]
            .into_iter()
            .find_map(|p| p.as_ref());
        let convert = match file {
            Some(f) => format!(
                "`fkin convert {} --to dh` (or --to mdh) extracts one where the joint axes allow",
                f.display()
            ),
            None => "`fkin convert FILE --to dh` extracts one".to_string(),
        };
        return Err(crate::CliError(format!(
            "robot '{}' is not described by a DH table, so `fkin dh` has none to print; {convert}",
            crate::format::printable(&robot.name)
        )));
    };
    match table_format(args.format, args.output.as_deref()) {
        Format::Text => write!(out, "{table}")?,
        Format::Json => writeln!(
            out,
            "{}",
            crate::format::json_pretty(&super::convert_dh::table_json(table))
        )?,
        Format::Toml => write!(out, "{}", table.to_toml_with(robot.degrees, &|v| v))?,
    }
    Ok(())
}

/// Largest position component and angle a `--pose` may have: beyond, a
/// pose's error overflows or means nothing.
const POSE_LENGTH_LIMIT: f64 = 1e6;
const POSE_ANGLE_LIMIT: f64 = 1e6;

fn parse_pose(text: &str, deg: bool) -> Result<(Transform, bool), CliError> {
    let v = super::parse_values(text, "--pose")?;
    let position = match v.len() {
        16 => vec![v[3], v[7], v[11]],
        n => v[..n.min(3)].to_vec(),
    };
    if let Some(x) = position.iter().find(|x| x.abs() > POSE_LENGTH_LIMIT) {
        return Err(CliError(format!(
            "--pose '{text}': position {} m is beyond {POSE_LENGTH_LIMIT:e} m; give the position in metres",
            fkin::dh::short_number(*x)
        )));
    }
    if v.len() == 6 {
        let limit = if deg {
            POSE_ANGLE_LIMIT.to_degrees()
        } else {
            POSE_ANGLE_LIMIT
        };
        if let Some(a) = v[3..].iter().find(|a| a.abs() > limit) {
            return Err(CliError(format!(
                "--pose '{text}': angle {} is beyond {limit:e}{}; give roll, pitch and yaw within a turn or a few",
                fkin::dh::short_number(*a),
                if deg { "°" } else { " rad" }
            )));
        }
    }
    let ang = |x: f64| if deg { x.to_radians() } else { x };
    match v.len() {
        3 => Ok((Transform::from_translation([v[0], v[1], v[2]]), false)),
        6 => Ok((
            Transform::from_xyz_rpy([v[0], v[1], v[2]], [ang(v[3]), ang(v[4]), ang(v[5])]),
            true,
        )),
        16 => {
            let mut m = [[0.0; 4]; 4];
            for (i, x) in v.iter().enumerate() {
                m[i / 4][i % 4] = *x;
            }
            let t = Transform::from_matrix(&m).map_err(|e| CliError(format!("--pose: {e}")))?;
            Ok((t, true))
        }
        n => Err(CliError(format!(
            "--pose has {n} numbers: give x,y,z, or x,y,z,roll,pitch,yaw, or 16 (a row-major 4×4)"
        ))),
    }
}

fn reference_table(args: &DetectArgs) -> Result<Option<DhTable>, CliError> {
    if let Some(p) = &args.reference_dh {
        return Ok(Some(read_dh(p)?));
    }
    if let Some(name) = &args.reference_robot {
        return fkin::robots::dh(name).map(Some).ok_or_else(|| {
            let names: Vec<&str> = fkin::robots::ALL.iter().map(|r| r.0).collect();
            CliError(format!(
                "unknown robot '{name}'; built-in robots are: {}",
                names.join(", ")
            ))
        });
    }
    Ok(None)
}

fn run_detect(args: &DetectArgs, out: &mut impl Write) -> CliResult {
    // A verdict is text or JSON; TOML is refused here, before any work.
    let json = match table_format(args.format, args.output.as_deref()) {
        Format::Toml => {
            return Err(CliError(
                "`fkin dh detect` writes a verdict, as text or JSON (--format text|json; \
                 name the file .txt or .json); the corrected table as TOML is `fkin dh --dh \
                 FILE -o TABLE.toml` once the file is corrected"
                    .into(),
            ))
        }
        Format::Json => true,
        Format::Text => false,
    };
    let robot = args.robot.load()?;
    let Some(table) = robot.dh else {
        return Err(CliError(format!(
            "robot '{}' has no DH table to judge",
            robot.name
        )));
    };
    let n = table.rows.len();
    let samples: Vec<Sample> = if let Some(path) = &args.reference_urdf {
        let reference = crate::source::RobotArgs {
            urdf: Some(path.clone()),
            robot: None,
            dh: None,
            poe: None,
            ..args.robot.clone()
        }
        .load()?;
        let m = &reference.model;
        let link = |name: &Option<String>, default: fkin::FrameId, what: &str| match name {
            None => Ok(default),
            Some(l) => m.frame_id(l).ok_or_else(|| {
                CliError(format!(
                    "{what} '{l}': the URDF '{}' has no such link",
                    path.display()
                ))
            }),
        };
        let base = link(&args.base, fkin::FrameId(0), "--base")?;
        let tip = link(&args.tip, m.end_effector(), "--tip")?;
        fkin::detect::samples_from_model(&table, m, base, tip, args.samples as usize, 7)
            .map_err(|e| CliError(format!("{}: {e}", path.display())))?
    } else if let Some(reference) = reference_table(args)? {
        if reference.rows.len() != n {
            return Err(CliError(format!(
                "the reference '{}' has {} joints, the table has {n}",
                reference.name,
                reference.rows.len()
            )));
        }
        samples_from(&table, args.samples as usize, 7, |q| {
            let frames = reference.forward_kinematics(q)?;
            Ok::<_, fkin::FkError>(frames.last().copied().unwrap_or(Transform::IDENTITY))
        })
        .map_err(|e| CliError(format!("the reference '{}': {e}", reference.name)))?
    } else {
        if args.pose.is_empty() {
            return Err(CliError(
                "give a reference: --pose (with --q), --reference-dh FILE, --reference-robot NAME or --reference-urdf FILE"
                    .into(),
            ));
        }
        if !(args.q.len() == args.pose.len() || (args.q.is_empty() && args.pose.len() == 1)) {
            return Err(CliError(format!(
                "{} --pose but {} --q: give one --q per --pose",
                args.pose.len(),
                args.q.len()
            )));
        }
        let mut s = Vec::new();
        for (i, p) in args.pose.iter().enumerate() {
            let (pose, orientation) = parse_pose(p, args.deg)?;
            let mut q = match args.q.get(i) {
                Some(t) => super::parse_values(t, "--q")?,
                None => vec![0.0; n],
            };
            if q.len() != n {
                return Err(CliError(format!(
                    "--q number {} has {} values, the table has {n} joints",
                    i + 1,
                    q.len()
                )));
            }
            if args.deg {
                for (v, r) in q.iter_mut().zip(&table.rows) {
                    if r.joint == fkin::dh::DhJoint::Revolute {
                        *v = v.to_radians();
                    }
                }
            }
            s.push(Sample {
                q,
                pose,
                orientation,
            });
        }
        s
    };
    let options = DetectOptions {
        tolerance: args.tolerance,
        ..DetectOptions::default()
    };
    let d = detect(&table, &samples, &options)?;
    match json {
        false => {
            writeln!(
                out,
                "table {} ({} DH, {n} joints) against {} reference pose(s)",
                crate::format::printable(&table.name),
                table.convention.as_str(),
                samples.len()
            )?;
            write!(out, "{d}")?;
            if d.explained() && d.best.reading.changes(d.labelled) > 0 {
                writeln!(out, "the table read this way:")?;
                write!(out, "{}", d.best.table)?;
            }
        }
        true => {
            let c = &d.best;
            let doc = json!({
                "table": table.name,
                "labelled": d.labelled.as_str(),
                "explained": d.explained(),
                "verdict": c.reading.describe(d.labelled),
                "convention": c.reading.convention.as_str(),
                "shift": c.reading.shift,
                "swap_a_d": c.reading.swap_a_d,
                "degrees": c.reading.degrees,
                "flipped": c.reading.flipped.iter().map(|i| i + 1).collect::<Vec<_>>(),
                "fitted": c.reading.fitted,
                // Without orientations in the reference, no rotation was
                // compared: its errors are null.
                "oriented": d.oriented,
                "position_error": c.position_error,
                "rotation_error": d.oriented.then_some(c.rotation_error),
                "as_labelled": {
                    "position_error": d.as_labelled.position_error,
                    "rotation_error": d.oriented.then_some(d.as_labelled.rotation_error),
                },
                "corrected": super::convert_dh::table_json(&c.table),
            });
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
    }
    Ok(())
}
