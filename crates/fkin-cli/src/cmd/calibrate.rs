//! `fkin calibrate`: fit a robot's geometry to measured poses;
//! `fkin calibrate simulate`: a simulated campaign; `fkin calibrate select`:
//! which poses to measure.

use std::io::Write;
use std::path::{Path, PathBuf};

use fkin::calibrate::{
    self, Calibration, Chain, CsvUnits, FitStats, Measurement, ModelKind, Options, ParamKind,
    SimulateOptions, Status,
};
use fkin::poe::PoeChain;
use serde_json::{json, Value};

use crate::output;
use crate::source::{Robot, RobotArgs};
use crate::{CliError, CliResult};

/// The parameterisation to identify.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelArg {
    /// Product of exponentials: screw axes, home pose (well conditioned).
    Poe,
    /// DH rows with Hayati's β where consecutive axes are within 5° of parallel.
    MdhHayati,
    /// Plain DH rows (ill-conditioned at parallel axes; for comparison).
    Dh,
}

/// Report format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// For people.
    Text,
    /// Machine-readable.
    Json,
}

/// Options of `fkin calibrate`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    command: Option<Sub>,
    #[command(flatten)]
    fit: FitArgs,
}

#[derive(clap::Subcommand, Debug)]
enum Sub {
    /// Simulate a campaign: a perturbed "true" robot and noisy measurements of it.
    Simulate(SimArgs),
    /// Choose which poses to measure from a candidate set.
    Select(SelectArgs),
}

/// Units of the measurement files.
#[derive(clap::Args, Debug, Clone)]
struct UnitArgs {
    /// Revolute joint values (and sigma_rot) in the files are degrees.
    #[arg(long)]
    deg: bool,
    /// Lengths in the files (x, y, z, tool points, sigma, prismatic joints) are millimetres.
    #[arg(long)]
    mm: bool,
}

impl UnitArgs {
    fn units(&self) -> CsvUnits {
        CsvUnits {
            degrees: self.deg,
            millimetres: self.mm,
        }
    }
}

#[derive(clap::Args, Debug)]
struct FitArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The frame measured: the chain from the base to it is calibrated
    /// (default: the model's end effector; `fkin pose --all` lists the frames).
    #[arg(long, value_name = "NAME")]
    frame: Option<String>,
    /// The measurements (CSV: a header naming q1..qN or the joint names, x,y,z
    /// and optionally qx,qy,qz,qw, tx,ty,tz, sigma, sigma_rot).
    #[arg(long, value_name = "FILE.csv")]
    measurements: Option<PathBuf>,
    /// Measurements not used in the fit, to report the calibrated model's accuracy on.
    #[arg(long, value_name = "FILE.csv")]
    validate: Option<PathBuf>,
    /// The parameterisation to identify.
    #[arg(long, value_enum, default_value = "poe")]
    model: ModelArg,
    #[command(flatten)]
    units: UnitArgs,
    /// σ of each measured coordinate where the file gives none (m; with --mm, mm)
    /// [default: 20 µm, that is 20e-6, or 0.02 with --mm]
    #[arg(long, value_name = "SIGMA")]
    sigma_position: Option<String>,
    /// σ of each measured rotation component where the file gives none (degrees).
    #[arg(long, value_name = "DEG", default_value = "0.002")]
    sigma_rotation: String,
    /// Plain least squares instead of the Huber loss.
    #[arg(long)]
    least_squares: bool,
    /// Report format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Write the calibrated robot (repeatable): `.urdf` a URDF, `.toml` a POE file.
    #[arg(long, short, value_name = "FILE")]
    output: Vec<PathBuf>,
    /// Write the calibrated robot as a DH table file (when the chain has one).
    #[arg(long, value_name = "FILE.toml")]
    dh_out: Option<PathBuf>,
    /// Report and write a fit that is not plausible (corrections of
    /// decimetres or tens of degrees), with a warning, instead of refusing
    /// it (exit 2, nothing written).
    #[arg(long)]
    accept_implausible: bool,
}

#[derive(clap::Args, Debug)]
struct SimArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The frame measured: the chain from the base to it is calibrated
    /// (default: the model's end effector; `fkin pose --all` lists the frames).
    #[arg(long, value_name = "NAME")]
    frame: Option<String>,
    /// σ of each joint-axis offset (m).
    #[arg(long, value_name = "SIGMA", default_value = "0.0005")]
    errors: String,
    /// σ of each angle error: axis tilts, zero offsets, base and tool rotations (degrees).
    #[arg(long, value_name = "DEG", default_value = "0.1")]
    angle_errors: String,
    /// σ of each base and tool translation (m).
    #[arg(long, value_name = "SIGMA", default_value = "0.001")]
    frame_errors: String,
    /// σ of each measured coordinate (m).
    #[arg(long, value_name = "SIGMA", default_value = "20e-6")]
    noise: String,
    /// σ of each measured rotation component (degrees), with --full-pose.
    #[arg(long, value_name = "DEG", default_value = "0.002")]
    angle_noise: String,
    /// Measure orientation too (qx, qy, qz, qw columns).
    #[arg(long)]
    full_pose: bool,
    /// Fraction of measurements made gross outliers.
    #[arg(long, value_name = "FRACTION", default_value = "0")]
    outliers: String,
    /// Size of an outlier's position error (m).
    #[arg(long, value_name = "M", default_value = "0.005")]
    outlier_size: String,
    /// Number of measurements (random poses within the joint limits).
    #[arg(allow_negative_numbers = true, long, value_name = "K",
          value_parser = super::positive_count("poses", u64::MAX))]
    poses: usize,
    /// Seed of the errors, poses and noise.
    #[arg(allow_negative_numbers = true, long, default_value_t = 1)]
    seed: u64,
    /// The measurements file to write (`-`: standard output).
    #[arg(long, short, value_name = "FILE.csv")]
    output: PathBuf,
    /// The true perturbed robot (POE file); default: next to the
    /// measurements, `NAME.truth.toml`.
    #[arg(long, value_name = "FILE.toml")]
    truth: Option<PathBuf>,
    /// Also write this many fresh poses of the same robot, for validation.
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "K",
        requires = "validation_out",
        value_parser = super::positive_count("validation poses", u64::MAX)
    )]
    validation: Option<usize>,
    /// Where to write the validation measurements.
    #[arg(long, value_name = "FILE.csv", requires = "validation")]
    validation_out: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
struct SelectArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The frame measured: the chain from the base to it is calibrated
    /// (default: the model's end effector; `fkin pose --all` lists the frames).
    #[arg(long, value_name = "NAME")]
    frame: Option<String>,
    /// The candidate poses (CSV with the joint columns, as for --measurements).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "random")]
    candidates: Option<PathBuf>,
    /// Draw this many random candidates within the joint limits instead.
    #[arg(allow_negative_numbers = true, long, value_name = "N",
          value_parser = super::positive_count("candidates", u64::MAX))]
    random: Option<usize>,
    /// Seed of the random candidates.
    #[arg(allow_negative_numbers = true, long, default_value_t = 1)]
    seed: u64,
    /// How many poses to choose.
    #[arg(allow_negative_numbers = true, long, value_name = "K",
          value_parser = super::positive_count("poses to choose", u64::MAX))]
    select: usize,
    /// Poses already measured (a measurements or candidates CSV): choose
    /// the ones to measure next.
    #[arg(long, value_name = "FILE.csv")]
    measured: Option<PathBuf>,
    /// The poses will be measured with orientation.
    #[arg(long)]
    full_pose: bool,
    /// The parameterisation to plan for.
    #[arg(long, value_enum, default_value = "poe")]
    model: ModelArg,
    #[command(flatten)]
    units: UnitArgs,
    /// Write the chosen poses here (CSV with q1..qN, in the units --deg and
    /// --mm give the files; `-`: standard output,
    /// the report then going to standard error). Without it the CSV follows
    /// the text report; the JSON report holds the poses instead (`poses`,
    /// one row of joint values each in the files' units, `angles` and
    /// `lengths` saying which, and `chosen`, their 0-based indices
    /// among the candidates).
    #[arg(long, short, value_name = "FILE.csv")]
    output: Option<PathBuf>,
    /// Report format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
}

/// Runs `fkin calibrate` or one of its subcommands.
///
/// # Errors
/// Bad options or files, a robot that cannot be calibrated, output errors.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    match &args.command {
        Some(Sub::Simulate(s)) => simulate(s, out),
        Some(Sub::Select(s)) => select(s, out),
        None => fit(&args.fit, out),
    }
}

/// A number option: finite, and positive unless `zero_ok`.
fn number(text: &str, option: &str, zero_ok: bool) -> Result<f64, CliError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| CliError(format!("{option} '{text}': not a number")))?;
    if !v.is_finite() || v < 0.0 || (v == 0.0 && !zero_ok) {
        let want = if zero_ok {
            "zero or positive"
        } else {
            "positive"
        };
        return Err(CliError(format!(
            "{option} {text}: must be a finite {want} number"
        )));
    }
    Ok(v)
}

/// The input paths of the robot options, so that no output replaces them.
fn robot_inputs(r: &RobotArgs) -> Vec<&Path> {
    [&r.dh, &r.poe, &r.urdf]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect()
}

/// The frame measured: the one `--frame` named, or the model's end
/// effector.
#[derive(Clone, Copy)]
struct Measured {
    tip: fkin::FrameId,
    /// Whether `--frame` chose it.
    chosen: bool,
}

/// The frame `--frame` names, or the model's end effector; a frame that
/// nothing moves is an error.
fn measured_frame(robot: &Robot, frame: Option<&str>) -> Result<Measured, CliError> {
    let model = &robot.model;
    let tip = match frame {
        Some(name) => super::lookup_frame(model, &robot.name, name)?,
        None => model.end_effector(),
    };
    if model.frames()[tip.0].joint == fkin::JointId(0) {
        return Err(CliError(format!(
            "frame '{}' has no joint above it: nothing moves it, so there is nothing to \
             calibrate; choose a frame after the robot's joints (--frame NAME)",
            model.frames()[tip.0].name
        )));
    }
    Ok(Measured {
        tip,
        chosen: frame.is_some(),
    })
}

/// The nominal product of exponentials of a robot, to the frame measured.
/// Its joints are in chain order, root first; the measurements' columns
/// are matched by name, so a URDF that declares them in another order is
/// read alike (a note says so: the calibrated files take q in chain order).
fn nominal_poe(robot: &Robot, measured: Measured) -> Result<PoeChain, CliError> {
    let model = &robot.model;
    let tip = measured.tip;
    let fail = |e: &dyn std::fmt::Display| {
        CliError(format!(
            "robot '{}' cannot be calibrated: {e}; calibration needs a serial chain of \
             revolute, prismatic or helical joints, each driven by its own variable",
            robot.name
        ))
    };
    let (chain, left_out) = PoeChain::from_model_chain(model, tip).map_err(|e| fail(&e))?;
    // Joints off the chain to the end effector (a gripper's fingers) cannot
    // move it and are left out, as `fkin convert --to poe` leaves them. A
    // joint left out that mimics one on the chain is an error: the chain
    // goes on through it (the end effector stopped before it), and the
    // measured point most likely lies beyond.
    // (Not when --frame chose the frame: a finger's chain leaves out the
    // finger that mimics it.)
    if let (false, Some(j)) = (measured.chosen, chain.left_out_following(model, &left_out)) {
        return Err(fail(&fkin::poe::PoeError::NotSerial(j.clone())));
    }
    if !left_out.is_empty() {
        warnln!(
            "fkin: note: the calibration covers the chain to '{}'; {} {} not on it and left out: \
             the files need a column for each joint on the chain (columns of the others are ignored)",
            model.frames()[tip.0].name,
            left_out.join(", "),
            if left_out.len() == 1 { "is" } else { "are" }
        );
    }
    super::convert_dh::poe_order_note(model, &chain, "calibrated chain and its files");
    Ok(chain)
}

/// The calibration model of a robot, for the chain to `frame`.
fn chain_of(robot: &Robot, kind: ModelArg, frame: Option<&str>) -> Result<Chain, CliError> {
    let fail = |e: &dyn std::fmt::Display| CliError(format!("robot '{}': {e}", robot.name));
    let measured = measured_frame(robot, frame)?;
    match kind {
        ModelArg::Poe => Chain::poe(&nominal_poe(robot, measured)?).map_err(|e| fail(&e)),
        ModelArg::MdhHayati | ModelArg::Dh => {
            // The robot's own table ends at its end effector (its tool);
            // the chain to another frame is converted from its screws.
            let own = robot
                .dh
                .as_ref()
                .filter(|_| measured.tip == robot.model.end_effector());
            let table = match own {
                Some(t) => t.clone(),
                None => {
                    let poe = nominal_poe(robot, measured)?;
                    fkin::convert::poe_to_dh(&poe, fkin::dh::Convention::Modified)
                        .map_err(|e| {
                            CliError(format!(
                                "robot '{}' has no DH table ({e}); use --model poe",
                                robot.name
                            ))
                        })?
                        .table
                }
            };
            Chain::dh(&table, kind == ModelArg::MdhHayati).map_err(|e| fail(&e))
        }
    }
}

/// The robot's joint variables that are not on `chain` (a gripper's
/// fingers, the joints after the frame measured): their columns in a file
/// are read and ignored, so that a log of every joint can be used.
fn off_chain(robot: &Robot, chain: &Chain) -> Vec<String> {
    robot
        .model
        .variables()
        .iter()
        .map(|v| v.name.clone())
        .filter(|n| !chain.joint_names.contains(n))
        .collect()
}

/// A CSV file of the chain's joint values (and, with `measured`, the
/// measured points), as every input file is read: a stream at most
/// 64 MiB, '-' the standard input, a byte that is not UTF-8 shown at its
/// place; an error shows its line with a caret.
fn read_table<T>(
    path: &Path,
    what: &str,
    read: impl FnOnce(&str, &str) -> Result<T, calibrate::CsvError>,
) -> Result<T, CliError> {
    let text = crate::source::read_text(path, what)?;
    read(&text, &path.display().to_string()).map_err(|e| {
        CliError(format!(
            "{e}\n{}",
            fkin::diagnostic::caret(e.line, &e.source_line, e.column)
        ))
    })
}

fn read_configurations(
    path: &Path,
    robot: &Robot,
    chain: &Chain,
    units: CsvUnits,
) -> Result<Vec<Vec<f64>>, CliError> {
    let prismatic: Vec<bool> = (0..chain.dof()).map(|i| chain.is_prismatic(i)).collect();
    let others = off_chain(robot, chain);
    read_table(path, "poses file", |text, file| {
        calibrate::read_configurations(text, file, &chain.joint_names, &others, &prismatic, units)
    })
}

fn read_measurements(
    path: &Path,
    robot: &Robot,
    chain: &Chain,
    units: CsvUnits,
) -> Result<Vec<Measurement>, CliError> {
    let prismatic: Vec<bool> = (0..chain.dof()).map(|i| chain.is_prismatic(i)).collect();
    let others = off_chain(robot, chain);
    read_table(path, "measurements file", |text, file| {
        calibrate::read_csv_of_chain(text, file, &chain.joint_names, &others, &prismatic, units)
    })
}

fn fit(a: &FitArgs, out: &mut impl Write) -> CliResult {
    // The fit's warnings: printed as they come, and listed in the JSON.
    let mut warnings: Vec<String> = Vec::new();
    let mut warn = |message: String| {
        warnln!("fkin: warning: {message}");
        warnings.push(message);
    };
    let Some(mpath) = &a.measurements else {
        return Err(CliError(
            "give the measurements with --measurements FILE.csv (or see 'fkin calibrate simulate --help' \
             to make some)"
                .into(),
        ));
    };
    let mut inputs = robot_inputs(&a.robot);
    inputs.push(mpath);
    if let Some(v) = &a.validate {
        inputs.push(v);
    }
    let mut outs: Vec<(&str, &Path)> = Vec::new();
    for o in &a.output {
        let lower = o.to_string_lossy().to_ascii_lowercase();
        if !(lower.ends_with(".urdf") || lower.ends_with(".toml")) {
            return Err(CliError(format!(
                "-o {}: the format is chosen by the extension: .urdf (URDF) or .toml (POE file)",
                o.display()
            )));
        }
        outs.push(("-o", o));
    }
    if let Some(d) = &a.dh_out {
        outs.push(("--dh-out", d));
    }
    let pending = output::prepare(&inputs, &outs)?;
    // A DH table file: read back with --dh, which takes TOML only (checked
    // after an output over an input, the worse mistake).
    if let Some(d) = &a.dh_out {
        if !d.to_string_lossy().to_ascii_lowercase().ends_with(".toml") && d != Path::new("-") {
            return Err(CliError(format!(
                "--dh-out {}: the DH table is a TOML file (read back with --dh); name it .toml",
                d.display()
            )));
        }
    }
    let robot = a.robot.load()?;
    let chain = chain_of(&robot, a.model, a.frame.as_deref())?;
    // What URDF cannot describe (a helical joint) is known from the nominal
    // chain: say so before the fit, not after it.
    let nominal_poe = chain.to_poe();
    let nominal_urdf = fkin::convert::poe_to_model(&nominal_poe)
        .map_err(|e| e.to_string())
        .and_then(|m| fkin::urdf::writer::model_to_urdf(&m).map_err(|e| e.to_string()));
    if let (Err(e), Some(o)) = (
        &nominal_urdf,
        a.output
            .iter()
            .find(|o| o.to_string_lossy().to_ascii_lowercase().ends_with(".urdf")),
    ) {
        return Err(CliError(format!(
            "-o {}: {e}; write the calibrated robot as a POE file instead (-o NAME.toml)",
            o.display()
        )));
    }
    if a.dh_out.is_some() && chain.to_dh_table().is_none() {
        if let Err(e) = fkin::convert::poe_to_dh(&nominal_poe, fkin::dh::Convention::Modified) {
            return Err(CliError(format!(
                "--dh-out: the chain has no DH table ({e}); write the calibrated robot with -o \
                 FILE.toml{}",
                if nominal_urdf.is_ok() {
                    " or FILE.urdf"
                } else {
                    ""
                }
            )));
        }
    }
    let other_outputs = if nominal_urdf.is_ok() {
        "use -o FILE.toml or FILE.urdf"
    } else {
        "use -o FILE.toml"
    };
    let units = a.units.units();
    let data = read_measurements(mpath, &robot, &chain, units)?;
    let validation = match &a.validate {
        Some(p) => Some(read_measurements(p, &robot, &chain, units)?),
        None => None,
    };
    if let (Some(p), Some(v)) = (&a.validate, &validation) {
        if *v == data {
            warn(format!(
                "--validate {} holds the measurements fitted (--measurements {}): \
                 its accuracy is the fit's own, not an independent check; validate on \
                 measurements left out of the fit",
                p.display(),
                mpath.display()
            ));
        }
    }
    let len = if a.units.mm { 1e-3 } else { 1.0 };
    let options = Options {
        robust: !a.least_squares,
        // The default is 20 µm in either unit.
        sigma_position: match &a.sigma_position {
            Some(s) => number(s, "--sigma-position", false)? * len,
            None => 20e-6,
        },
        sigma_rotation: number(&a.sigma_rotation, "--sigma-rotation", false)?.to_radians(),
        ..Options::default()
    };
    let started = std::time::Instant::now();
    let c = calibrate::calibrate(&chain, &data, &options)
        .map_err(|e| CliError(format!("{}: {e}", mpath.display())))?;
    let solve_seconds = started.elapsed().as_secs_f64();
    // A fit that still misses by millimetres is a wrong unit, joint order
    // or frame far more often than a robot that bad; unless only the
    // outliers the robust fit weighted down miss (the report lists them).
    let inliers: Vec<calibrate::Measurement> = data
        .iter()
        .enumerate()
        .filter(|(i, _)| !c.outliers.contains(i))
        .map(|(_, m)| m.clone())
        .collect();
    let inlier_rms = if c.outliers.is_empty() || inliers.is_empty() {
        c.after.position_rms
    } else {
        calibrate::fit_stats(&c.chain, &inliers).map_or(c.after.position_rms, |s| s.position_rms)
    };
    if inlier_rms > 1e-3 {
        warn(format!(
            "the calibrated model still misses the measurements by {} mm RMS: check the \
             units (--mm for millimetres, --deg for joint values in degrees), the joint column order \
             and the tool point",
            mm(c.after.position_rms)
        ));
    }
    if let Some(why) = c.implausible() {
        let what = if matches!(a.model, ModelArg::Dh) {
            format!(
                "this fit is not plausible: {why}: the plain DH model is ill-conditioned where \
                 consecutive axes are nearly parallel (a UR's shoulder, elbow and wrist); use \
                 --model mdh-hayati or --model poe"
            )
        } else {
            format!(
                "this fit is not plausible: {why}: check the units (--mm for millimetres, --deg \
                 for joint values in degrees), the joint column order, --sigma-position, outliers \
                 (without --least-squares) and the nominal model"
            )
        };
        if !a.accept_implausible {
            return Err(CliError(format!(
                "{}: {what}; nothing was written (--accept-implausible reports and writes it anyway)",
                mpath.display()
            )));
        }
        warn(what);
    }
    // A pose set that pins down only a few parameters: say so, since the
    // report's accuracy covers the identified ones alone.
    let total = c.params.len();
    if c.rank * 2 < total {
        let mut distinct: Vec<&[f64]> = data.iter().map(|m| m.q.as_slice()).collect();
        distinct.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        distinct.dedup();
        warn(format!(
            "only {} of {total} parameters are identified from {} measurements at {} \
             distinct configuration{}: the others stay nominal, and the predicted accuracy covers \
             the identified ones alone; measure at more, varied poses (`fkin calibrate select` \
             chooses them)",
            c.rank,
            data.len(),
            distinct.len(),
            if distinct.len() == 1 { "" } else { "s" }
        ));
    }
    let val = match &validation {
        Some(v) => Some((
            calibrate::fit_stats(&chain, v).map_err(|e| CliError(e.to_string()))?,
            calibrate::fit_stats(&c.chain, v).map_err(|e| CliError(e.to_string()))?,
        )),
        None => None,
    };
    // The outputs, all made before any is written.
    let poe = c.chain.to_poe();
    let urdf_out = a
        .output
        .iter()
        .any(|o| o.to_string_lossy().to_ascii_lowercase().ends_with(".urdf"));
    // A URDF robot's calibrated URDF is its own file with the calibrated
    // joint origins (every name, mesh and limit kept, in its root frame);
    // any other robot's, or where that cannot be, the chain's own links.
    let urdf_text = if !urdf_out {
        None
    } else if let (Some(text), false) = (&robot.urdf_text, a.robot.floating_base) {
        let tip = &robot.model.frames()[measured_frame(&robot, a.frame.as_deref())?.tip.0].name;
        let file = a
            .robot
            .urdf
            .as_deref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        match calibrate::calibrated_urdf(text, &file, &chain, &c.chain, tip) {
            Ok(u) => {
                if u.end_effector != *tip {
                    warn(format!(
                        "the calibrated URDF's default end effector is '{}', not the measured \
                         '{tip}' (the calibrated pose of '{tip}' changed which frame lies \
                         farthest after the last joint): give --frame {tip} when you use it",
                        u.end_effector
                    ));
                }
                // Its poses are the root's, not the measurements': say
                // where the root is in the measurement frame (compared
                // with the measurements as they are, it was millimetres
                // off with nothing said).
                let base = c.chain.base() * chain.base().inverse();
                let show = |v: [f64; 3]| v.map(|x| fkin::dh::people_number(x, 6)).join(" ");
                warnln!(
                    "fkin: note: the calibrated URDF is in the robot's root frame, as the input \
                     is; the measurement frame's pose of that root, which it leaves out, is xyz \
                     = \"{}\" rpy = \"{}\" (a fixed joint with this origin from a link of \
                     the measurement frame puts its poses where the measurements are)",
                    show(base.translation),
                    show(base.rotation.to_rpy())
                );
                Some(u.text)
            }
            Err(e) => {
                warn(format!(
                    "the calibrated URDF names its links link0 … link{}, tool (the measured \
                     frame), not the input's: {e}",
                    c.chain.joint_names.len()
                ));
                None
            }
        }
    } else {
        None
    };
    let mut files: Vec<Vec<u8>> = Vec::new();
    for o in &a.output {
        if o.to_string_lossy().to_ascii_lowercase().ends_with(".urdf") {
            match &urdf_text {
                Some(t) => files.push(t.clone().into_bytes()),
                None => {
                    let model = fkin::convert::poe_to_model(&poe)?;
                    files.push(fkin::urdf::writer::model_to_urdf(&model)?.into_bytes());
                }
            }
        } else {
            files.push(poe.to_toml().into_bytes());
        }
    }
    if a.dh_out.is_some() {
        let table = match c.chain.to_dh_table() {
            Some(t) => t,
            None => {
                let x = fkin::convert::poe_to_dh(&poe, fkin::dh::Convention::Modified).map_err(
                    |e| {
                        CliError(format!(
                            "--dh-out: the calibrated chain has no DH table ({e}); {other_outputs}"
                        ))
                    },
                )?;
                if !(x.residual < 1e-9) {
                    return Err(CliError(format!(
                        "--dh-out: the DH table of the calibrated chain reproduces it only to {:e}; \
                         {other_outputs}",
                        x.residual
                    )));
                }
                // Calibrated axes that were parallel are now a fraction of
                // a degree apart: the table is exact, but its common
                // normals lie metres away (a UR's d of ±100 m).
                let far: Vec<String> = x
                    .warnings
                    .iter()
                    .filter_map(|w| match w {
                        fkin::dh_extract::DhWarning::NearlyParallel {
                            joint,
                            next,
                            angle,
                            d,
                        } => Some(format!(
                            "{joint} and {next} ({:.3}° apart: d = {d:.3} m)",
                            angle.to_degrees()
                        )),
                        _ => None,
                    })
                    .collect();
                if !far.is_empty() {
                    warn(format!(
                        "--dh-out: the calibrated axes of {} are nearly parallel, \
                         where a plain DH table is ill-conditioned. The table reproduces the \
                         calibrated chain (to {:.0e} m), but its rows are not the report's \
                         parameters, and a tool that rounds them is far off; to use the \
                         calibrated robot elsewhere, write -o FILE.urdf or -o FILE.toml",
                        far.join(", "),
                        x.residual.max(f64::MIN_POSITIVE)
                    ));
                }
                x.table
            }
        };
        files.push(table.to_toml().into_bytes());
    }
    let report = match a.format {
        Format::Text => text_report(&robot.name, a.model, &c, &data, val.as_ref()),
        Format::Json => {
            let mut report =
                json_report(&robot.name, a.model, &c, &data, val.as_ref(), solve_seconds);
            report["warnings"] = json!(warnings);
            let mut s = serde_json::to_string_pretty(&report)?;
            s.push('\n');
            s
        }
    };
    for (p, bytes) in pending.into_iter().zip(files) {
        p.write(&bytes, out)?;
    }
    out.write_all(report.as_bytes())?;
    Ok(())
}

fn model_name(m: ModelArg) -> &'static str {
    match m {
        ModelArg::Poe => ModelKind::Poe.as_str(),
        ModelArg::MdhHayati => ModelKind::Hayati.as_str(),
        ModelArg::Dh => ModelKind::Dh.as_str(),
    }
}

fn mm(v: f64) -> String {
    fkin::dh::people_number(v * 1e3, 4)
}

fn deg(v: f64) -> String {
    fkin::dh::people_number(v.to_degrees(), 5)
}

fn stats_line(s: &FitStats) -> String {
    let mut t = format!(
        "RMS {} mm, max {} mm",
        mm(s.position_rms),
        mm(s.position_max)
    );
    if s.rotation_rms > 0.0 {
        t.push_str(&format!(
            "; rotation RMS {}°, max {}°",
            deg(s.rotation_rms),
            deg(s.rotation_max)
        ));
    }
    t
}

fn value_with_unit(v: f64, kind: ParamKind) -> String {
    match kind {
        ParamKind::Length => format!("{} mm", mm(v)),
        ParamKind::Angle => format!("{}°", deg(v)),
    }
}

fn text_report(
    name: &str,
    model: ModelArg,
    c: &Calibration,
    data: &[Measurement],
    val: Option<&(FitStats, FitStats)>,
) -> String {
    let full = data.iter().filter(|m| m.orientation.is_some()).count();
    let mut s = format!(
        "calibration of {name} ({} model) from {} measurements ({} with orientation)\n",
        model_name(model),
        data.len(),
        full
    );
    s.push_str(&format!(
        "  fitting set, nominal:     {}\n",
        stats_line(&c.before)
    ));
    s.push_str(&format!(
        "  fitting set, registered:  {}\n",
        stats_line(&c.registered)
    ));
    s.push_str(&format!(
        "  fitting set, calibrated:  {}\n",
        stats_line(&c.after)
    ));
    if let Some((b, a)) = val {
        s.push_str(&format!(
            "  validation ({}), nominal:    {}\n",
            b.count,
            stats_line(b)
        ));
        s.push_str(&format!(
            "  validation ({}), calibrated: {}\n",
            a.count,
            stats_line(a)
        ));
    }
    s.push_str(&format!(
        "  predicted position accuracy (1σ over {} random poses): RMS {} mm, max {} mm\n",
        c.predicted.samples,
        mm(c.predicted.rms),
        mm(c.predicted.max)
    ));
    s.push_str(&format!(
        "  residual variance factor {} (≈ 1 when the measurement σ are right), {} iterations\n",
        fkin::dh::people_number(c.variance_factor, 3),
        c.iterations
    ));
    let o = &c.observability;
    s.push_str(&format!(
        "  pose set: condition number {}, O1 {}, O2 {}, O3 {}, O4 {}, O5 {}\n",
        // Four significant digits: fixed decimals printed small indices as 0.
        super::workspace::sig(o.condition),
        super::workspace::sig(o.o1),
        super::workspace::sig(o.o2),
        super::workspace::sig(o.o3),
        super::workspace::sig(o.o4),
        super::workspace::sig(o.o5),
    ));
    if !c.outliers.is_empty() {
        let lines: Vec<String> = c
            .outliers
            .iter()
            .map(|&i| match data[i].line {
                0 => format!("#{}", i + 1),
                l => format!("line {l}"),
            })
            .collect();
        s.push_str(&format!(
            "  outliers (weighted down by the Huber loss): {}\n",
            lines.join(", ")
        ));
    }
    // A base that the registration moved is not at its nominal value: its
    // correction is printed, as the JSON report gives it.
    let moved = |p: &fkin::calibrate::ParamReport| {
        (p.correction != 0.0).then(|| {
            format!(
                " (correction {})",
                value_with_unit(p.correction, p.param.kind)
            )
        })
    };
    s.push_str(&format!(
        "rank: {} of {} parameters identified; not fitted (held at nominal, unless a correction is shown):\n",
        c.rank,
        c.params.len(),
    ));
    for p in &c.params {
        let shown = moved(p).unwrap_or_default();
        match &p.status {
            Status::Free => {}
            Status::Unobservable(why) => s.push_str(&format!(
                "  {:<22} unobservable: {why}{shown}\n",
                p.param.name
            )),
            Status::Redundant { reason, .. } => s.push_str(&format!(
                "  {:<22} redundant: {reason}{shown}\n",
                p.param.name
            )),
        }
    }
    s.push_str("identified parameters (correction ± 1σ):\n");
    for p in c.params.iter().filter(|p| p.status == Status::Free) {
        let value = p
            .value
            .map(|v| format!("  (now {})", value_with_unit(v, p.param.kind)))
            .unwrap_or_default();
        s.push_str(&format!(
            "  {:<22} {:>14} ± {}{value}\n",
            p.param.name,
            value_with_unit(p.correction, p.param.kind),
            value_with_unit(p.sigma, p.param.kind)
        ));
    }
    s
}

fn stats_json(s: &FitStats) -> Value {
    json!({
        "count": s.count,
        "position_rms_m": s.position_rms,
        "position_max_m": s.position_max,
        // Without an orientation measured, a 0 would read as a perfect fit.
        "rotation_rms_rad": if s.oriented > 0 { json!(s.rotation_rms) } else { Value::Null },
        "rotation_max_rad": if s.oriented > 0 { json!(s.rotation_max) } else { Value::Null },
    })
}

/// A number for JSON: finite, or null.
fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn json_report(
    name: &str,
    model: ModelArg,
    c: &Calibration,
    data: &[Measurement],
    val: Option<&(FitStats, FitStats)>,
    solve_seconds: f64,
) -> Value {
    let params: Vec<Value> = c
        .params
        .iter()
        .map(|p| {
            let (status, reason, with) = match &p.status {
                Status::Free => ("identified", Value::Null, Value::Null),
                Status::Unobservable(w) => ("unobservable", json!(w), Value::Null),
                Status::Redundant { with, reason } => ("redundant", json!(reason), json!(with)),
            };
            json!({
                "name": p.param.name,
                "unit": match p.param.kind { ParamKind::Length => "m", ParamKind::Angle => "rad" },
                "status": status,
                "reason": reason,
                "redundant_with": with,
                "correction": p.correction,
                "sigma": num(p.sigma),
                "value": p.value,
            })
        })
        .collect();
    let o = &c.observability;
    json!({
        "robot": name,
        "model": model_name(model),
        "measurements": data.len(),
        "fit": {
            "nominal": stats_json(&c.before),
            "registered": stats_json(&c.registered),
            "calibrated": stats_json(&c.after),
        },
        "validation": val.map(|(b, a)| json!({"nominal": stats_json(b), "calibrated": stats_json(a)})),
        "predicted_position_sigma_m": {"rms": num(c.predicted.rms), "max": num(c.predicted.max), "samples": c.predicted.samples},
        "variance_factor": num(c.variance_factor),
        "iterations": c.iterations,
        "solve_seconds": solve_seconds,
        "rank": c.rank,
        "parameters_total": c.params.len(),
        "observability": {
            "condition_number": num(o.condition), "o1": num(o.o1), "o2": num(o.o2),
            "o3": num(o.o3), "o4": num(o.o4), "o5": num(o.o5),
        },
        "singular_values": c.singular_values,
        "outliers": c.outliers.iter().map(|&i| json!({"index": i, "line": data[i].line})).collect::<Vec<_>>(),
        "parameters": params,
    })
}

/// The most poses a simulated campaign writes, and the most candidates a
/// selection scans (each about 3 kB, every one scanned per pose chosen).
const MAX_SIMULATED: usize = 1_000_000;
const MAX_CANDIDATES: usize = 100_000;

/// `number`, at most `max` (a simulated error or noise beyond any robot:
/// its truth file would be one fkin refuses to read).
fn bounded(text: &str, option: &str, max: f64, unit: &str) -> Result<f64, CliError> {
    let v = number(text, option, true)?;
    if v > max {
        return Err(CliError(format!(
            "{option} {text}: at most {max} {unit} (a standard deviation of the simulated errors)"
        )));
    }
    Ok(v)
}

fn simulate(a: &SimArgs, out: &mut impl Write) -> CliResult {
    if a.poses == 0 {
        return Err(CliError("--poses must be at least 1".into()));
    }
    for (option, n) in [("--poses", Some(a.poses)), ("--validation", a.validation)] {
        if n.is_some_and(|n| n > MAX_SIMULATED) {
            return Err(CliError(format!(
                "{option} {}: at most {MAX_SIMULATED} poses are simulated",
                n.unwrap_or_default()
            )));
        }
    }
    let o = SimulateOptions {
        length_sigma: bounded(&a.errors, "--errors", 1.0, "m")?,
        angle_sigma: bounded(&a.angle_errors, "--angle-errors", 45.0, "°")?.to_radians(),
        frame_sigma: bounded(&a.frame_errors, "--frame-errors", 10.0, "m")?,
        noise: bounded(&a.noise, "--noise", 1.0, "m")?,
        angle_noise: bounded(&a.angle_noise, "--angle-noise", 45.0, "°")?.to_radians(),
        full_pose: a.full_pose,
        outlier_fraction: number(&a.outliers, "--outliers", true)?,
        outlier_size: bounded(&a.outlier_size, "--outlier-size", 10.0, "m")?,
    };
    if o.outlier_fraction > 1.0 {
        return Err(CliError(format!(
            "--outliers {}: a fraction from 0 to 1",
            a.outliers
        )));
    }
    let truth_path = match (&a.truth, output::Target::parse(&a.output)) {
        (Some(t), _) => t.clone(),
        (None, output::Target::File(f)) => {
            let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            f.with_file_name(format!("{stem}.truth.toml"))
        }
        (None, output::Target::Stdout) => {
            return Err(CliError(
                "-o - writes the measurements to standard output: give --truth FILE.toml for the true robot".into(),
            ))
        }
    };
    // The default truth file is not the user's --truth: say where it came from.
    let truth_label = if a.truth.is_some() {
        "--truth"
    } else {
        "the default --truth (named after -o)"
    };
    let mut outs: Vec<(&str, &Path)> = vec![("-o", &a.output), (truth_label, &truth_path)];
    if let Some(v) = &a.validation_out {
        outs.push(("--validation-out", v));
    }
    // Named for what they hold, so that a robot file is not replaced by a
    // table (or a table written where a robot file is expected).
    for (option, path, ext, what) in [
        (
            "-o",
            Some(a.output.as_path()),
            ".csv",
            "the measurements are a CSV table",
        ),
        (
            "--validation-out",
            a.validation_out.as_deref(),
            ".csv",
            "the measurements are a CSV table",
        ),
        (
            "--truth",
            Some(truth_path.as_path()),
            ".toml",
            "the true robot is a POE file (TOML)",
        ),
    ] {
        let Some(path) = path.filter(|p| *p != Path::new("-")) else {
            continue;
        };
        if !path.to_string_lossy().to_ascii_lowercase().ends_with(ext) {
            return Err(CliError(format!(
                "{option} {}: {what}; name it {ext}",
                path.display()
            )));
        }
    }
    let pending = output::prepare(&robot_inputs(&a.robot), &outs)?;
    let robot = a.robot.load()?;
    let nominal = nominal_poe(&robot, measured_frame(&robot, a.frame.as_deref())?)?;
    let chain =
        Chain::poe(&nominal).map_err(|e| CliError(format!("robot '{}': {e}", robot.name)))?;
    let truth = calibrate::perturb(&nominal, &o, a.seed).map_err(|e| CliError(e.to_string()))?;
    let qs = calibrate::random_configurations(&chain, a.poses, a.seed.wrapping_add(1));
    let data = calibrate::simulate(&truth, &qs, &o, a.seed.wrapping_add(2))
        .map_err(|e| CliError(e.to_string()))?;
    // The command that makes this campaign again (less its outputs), then
    // what its options mean.
    let mut again = format!("fkin calibrate simulate {}", a.robot.command_line());
    if let Some(f) = &a.frame {
        again.push_str(&format!(" --frame {}", crate::source::shell_word(f)));
    }
    // The numbers as given (a degree turned into radians and back need not
    // print the same).
    let w = |s: &String| crate::source::shell_word(s.trim());
    again.push_str(&format!(
        " --poses {} --seed {} --errors {} --angle-errors {} --frame-errors {} --noise {}",
        a.poses,
        a.seed,
        w(&a.errors),
        w(&a.angle_errors),
        w(&a.frame_errors),
        w(&a.noise)
    ));
    if o.full_pose {
        again.push_str(&format!(" --full-pose --angle-noise {}", w(&a.angle_noise)));
    }
    if o.outlier_fraction > 0.0 {
        again.push_str(&format!(
            " --outliers {} --outlier-size {}",
            w(&a.outliers),
            w(&a.outlier_size)
        ));
    }
    let header = format!(
        "# {again}\n# errors σ {} m / {}°, base and tool σ {} m, noise σ {} m{}\n",
        o.length_sigma,
        o.angle_sigma.to_degrees(),
        o.frame_sigma,
        o.noise,
        if o.outlier_fraction > 0.0 {
            format!(", {} outliers of {} m", o.outlier_fraction, o.outlier_size)
        } else {
            String::new()
        }
    );
    let mut files = vec![
        format!(
            "{header}{}",
            calibrate::write_csv_named(&data, &chain.joint_names)
        ),
        truth.to_toml(),
    ];
    if let Some(k) = a.validation {
        let vq = calibrate::random_configurations(&chain, k, a.seed.wrapping_add(3));
        let clean = SimulateOptions {
            outlier_fraction: 0.0,
            ..o.clone()
        };
        let v = calibrate::simulate(&truth, &vq, &clean, a.seed.wrapping_add(4))
            .map_err(|e| CliError(e.to_string()))?;
        files.push(format!(
            "# validation poses of the same robot, no outliers\n{}",
            calibrate::write_csv_named(&v, &chain.joint_names)
        ));
    }
    for (p, text) in pending.into_iter().zip(files) {
        p.write(text.as_bytes(), out)?;
    }
    Ok(())
}

fn select(a: &SelectArgs, out: &mut impl Write) -> CliResult {
    if a.select == 0 {
        return Err(CliError("--select must be at least 1".into()));
    }
    let mut inputs = robot_inputs(&a.robot);
    if let Some(c) = &a.candidates {
        inputs.push(c);
    }
    if let Some(m) = &a.measured {
        inputs.push(m);
    }
    let outs: Vec<(&str, &Path)> = a.output.iter().map(|o| ("-o", o.as_path())).collect();
    let pending = output::prepare(&inputs, &outs)?;
    let robot = a.robot.load()?;
    let chain = chain_of(&robot, a.model, a.frame.as_deref())?;
    let candidates = match (&a.candidates, a.random) {
        (Some(path), _) => read_configurations(path, &robot, &chain, a.units.units())?,
        (None, Some(n)) if n > MAX_CANDIDATES => {
            return Err(CliError(format!(
                "--random {n}: at most {MAX_CANDIDATES} candidates (each takes about 3 kB, and \
                 every one is scanned for each pose chosen)"
            )))
        }
        (None, Some(n)) => calibrate::random_configurations(&chain, n, a.seed),
        (None, None) => {
            return Err(CliError(
                "give the candidate poses with --candidates FILE.csv or --random N".into(),
            ))
        }
    };
    if a.select > candidates.len() {
        return Err(CliError(format!(
            "--select {} but there are only {} candidates",
            a.select,
            candidates.len()
        )));
    }
    let measured = match &a.measured {
        Some(path) => read_configurations(path, &robot, &chain, a.units.units())?,
        None => Vec::new(),
    };
    // Orientations measured before, positions planned now: said, since the
    // choice (and the count of identifiable parameters) differs.
    if let (Some(path), false) = (&a.measured, a.full_pose) {
        let head = crate::source::head(path, 1 << 16);
        if calibrate::has_orientation_columns(&String::from_utf8_lossy(&head)) {
            warnln!(
                "fkin: warning: {} has orientations (qx, qy, qz, qw), but the poses are chosen for \
                 positions only; add --full-pose if the next measurements have orientations too",
                path.display()
            );
        }
    }
    let s = calibrate::select_next_poses(
        &chain,
        &measured,
        &candidates,
        a.select,
        a.full_pose,
        &Options::default(),
    )
    .map_err(|e| CliError(e.to_string()))?;
    let chosen: Vec<Measurement> = s
        .indices
        .iter()
        .map(|&i| {
            // In the files' units (--deg, --mm), as the candidates were
            // read: the chosen file is read back with the same options.
            let q = candidates[i]
                .iter()
                .enumerate()
                .map(
                    |(j, &v)| match (chain.is_prismatic(j), a.units.mm, a.units.deg) {
                        (true, true, _) => v * 1e3,
                        (false, _, true) => v.to_degrees(),
                        _ => v,
                    },
                )
                .collect();
            Measurement::position(q, [0.0; 3])
        })
        .collect();
    let mut csv = String::new();
    let n = chain.dof();
    // Named as `simulate` names its columns, so that the file cannot be
    // read in another joint order.
    csv.push_str(&calibrate::joint_columns(n, &chain.joint_names).join(","));
    csv.push('\n');
    for m in &chosen {
        csv.push_str(
            &m.q.iter()
                .map(|v| format!("{v:?}"))
                .collect::<Vec<_>>()
                .join(","),
        );
        csv.push('\n');
    }
    let o = &s.observability;
    // Said in both formats: the JSON gave a condition number alone.
    let unidentified = (!s.workspace_variance.is_finite()).then(|| {
        let values = if a.full_pose { 6 } else { 3 };
        format!(
            "these poses cannot identify them all: a campaign needs more than {} {}",
            s.rank / values,
            if a.full_pose {
                "full poses"
            } else {
                "positions"
            }
        )
    });
    let report = match a.format {
        Format::Text => {
            let quality = if let Some(why) = &unidentified {
                why.clone()
            } else {
                format!(
                    "condition number {}, O1 {}, predicted position σ over the workspace {} × the \
                     measurement σ",
                    fkin::dh::people_number(o.condition, 2),
                    fkin::dh::people_number(o.o1, 4),
                    fkin::dh::people_number(s.workspace_variance.sqrt(), 4)
                )
            };
            format!(
                "chose {} of {} candidate poses{} for {} ({} model, {}): {} identifiable parameters; \
                 {quality}\n\
                 criterion: each pose lowers most the predicted position variance averaged over the workspace\n",
                s.indices.len(),
                candidates.len(),
                if measured.is_empty() {
                    String::new()
                } else {
                    format!(" to add to the {} measured", measured.len())
                },
                robot.name,
                model_name(a.model),
                if a.full_pose { "full poses" } else { "positions" },
                s.rank,
            )
        }
        Format::Json => {
            // The chosen poses themselves go into the report: standard output
            // then holds one JSON document, and random candidates, which no
            // file lists, can be read back.
            let poses: Vec<&[f64]> = chosen.iter().map(|m| m.q.as_slice()).collect();
            let mut t = serde_json::to_string_pretty(&json!({
                "chosen": s.indices,
                "joints": chain.joint_names,
                "poses": poses,
                "angles": if a.units.deg { "degrees" } else { "radians" },
                "lengths": if a.units.mm { "millimetres" } else { "metres" },
                "candidates": candidates.len(),
                "rank": s.rank,
                "condition_number": num(o.condition),
                "o1": num(o.o1),
                "workspace_sigma_per_measurement_sigma": num(s.workspace_variance.sqrt()),
                "warning": unidentified,
            }))?;
            t.push('\n');
            t
        }
    };
    match pending.into_iter().next() {
        Some(p) => {
            p.write(csv.as_bytes(), out)?;
            if a.output
                .as_ref()
                .is_some_and(|o| o.as_path() == Path::new("-"))
            {
                warn_print!("{report}");
            } else {
                out.write_all(report.as_bytes())?;
            }
        }
        None => {
            out.write_all(report.as_bytes())?;
            if a.format == Format::Text {
                out.write_all(csv.as_bytes())?;
            }
        }
    }
    Ok(())
}
