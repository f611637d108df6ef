//! `fkin jacobian`: the Jacobian of one frame at one configuration, in a
//! named reference frame, with manipulability and condition number.

use std::io::Write;

use fkin::jacobian::{compute_frame_jacobian, Columns, Jacobian, Part, Reference};
use fkin::model::Model;
use fkin::{Data, FrameId};
use serde_json::json;

use crate::format::num;
use crate::source::{ConfigArgs, RobotArgs};
use crate::{CliError, CliResult};

/// Output format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A labelled matrix with manipulability and condition number.
    Text,
    /// `{"robot", "frame", "reference", "rows": "linear-angular", "columns",
    /// "q", "matrix", "manipulability": {"axes", "value", "definition"},
    /// "condition_number"}`; `columns` names each column's variable (a
    /// floating base's velocity columns: `root.vx` …).
    Json,
}

/// The reference frame, as named on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefArg {
    /// Twist at the world origin, world axes (Pinocchio WORLD, Modern Robotics J_s).
    Space,
    /// Twist at the frame origin, frame axes (Pinocchio LOCAL, Modern Robotics J_b).
    Body,
    /// Twist at the frame origin, world axes (Pinocchio LOCAL_WORLD_ALIGNED).
    Aligned,
}

impl From<RefArg> for Reference {
    fn from(r: RefArg) -> Self {
        match r {
            RefArg::Space => Reference::Space,
            RefArg::Body => Reference::Body,
            RefArg::Aligned => Reference::Aligned,
        }
    }
}

/// What the columns differentiate.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColArg {
    /// One column per entry of q.
    Configuration,
    /// Pinocchio's velocity space (6 columns per floating joint).
    Velocity,
}

/// The task rows of the manipulability measure (Robotics Toolbox's `axes`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxesArg {
    /// The three translation rows: a measure in metres (the default).
    Trans,
    /// The three rotation rows.
    Rot,
    /// All six rows (mixes metres and radians, as the toolbox's default).
    All,
}

impl AxesArg {
    fn part(self) -> Part {
        match self {
            AxesArg::Trans => Part::Linear,
            AxesArg::Rot => Part::Angular,
            AxesArg::All => Part::All,
        }
    }

    fn name(self) -> &'static str {
        match self {
            AxesArg::Trans => "trans",
            AxesArg::Rot => "rot",
            AxesArg::All => "all",
        }
    }

    fn rows(self) -> usize {
        if self == AxesArg::All {
            6
        } else {
            3
        }
    }

    fn describe(self) -> &'static str {
        match self {
            AxesArg::Trans => "the translation rows",
            AxesArg::Rot => "the rotation rows",
            AxesArg::All => "all six rows (metres and radians mixed)",
        }
    }
}

/// Options of `fkin jacobian`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    config: ConfigArgs,
    /// The frame (default: the end effector).
    #[arg(long, value_name = "NAME")]
    frame: Option<String>,
    /// Where the twists are taken and in which axes.
    #[arg(long, value_enum, default_value_t = RefArg::Aligned)]
    reference: RefArg,
    /// Columns per configuration entry (d(pose)/dq) or per velocity degree
    /// of freedom (Pinocchio's, and Python's `jacobian` default); they
    /// differ for planar, ball and floating joints only. The manipulability
    /// is taken on the velocity columns either way.
    #[arg(long, value_enum, default_value_t = ColArg::Configuration)]
    columns: ColArg,
    /// Task rows of the manipulability and condition number (Yoshikawa's
    /// measure on the Jacobian in world axes at the frame, as Robotics
    /// Toolbox's `manipulability(q, axes=...)`); default trans.
    #[arg(long, value_enum, default_value_t = AxesArg::Trans)]
    axes: AxesArg,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// A measure for people: 6 significant digits, scientific only when tiny
/// or huge, and 0 for a value that is numerically zero.
fn people_sci(v: f64) -> String {
    if v.abs() < 1e-12 {
        "0".to_string()
    } else if (1e-4..1e6).contains(&v.abs()) {
        let digits = 5usize.saturating_sub(v.abs().log10().floor().max(0.0) as usize);
        fkin::dh::people_number(v, digits + 1)
    } else {
        format!("{v:.5e}")
    }
}

/// The frame called `name`, or the end effector.
pub fn frame(model: &Model, robot: &str, name: Option<&str>) -> Result<FrameId, CliError> {
    super::frame_or_default(model, robot, name)
}

/// Column labels: variable names, or velocity names for floating joints.
fn column_names(model: &Model, columns: Columns) -> Vec<String> {
    match columns {
        Columns::Configuration => model.variables().iter().map(|v| v.name.clone()).collect(),
        Columns::Velocity => {
            let mut out = Vec::new();
            for v in model.variables() {
                if let Some(joint) = v.name.strip_suffix(".qx") {
                    for c in ["wx", "wy", "wz"] {
                        out.push(format!("{joint}.{c}"));
                    }
                } else if [".qy", ".qz", ".qw"].iter().any(|s| v.name.ends_with(s)) {
                    // Three angular columns per quaternion, named at qx.
                } else if let Some(joint) = v.name.strip_suffix(".x") {
                    out.push(format!("{joint}.vx"));
                } else if let Some(joint) = v.name.strip_suffix(".y") {
                    out.push(format!("{joint}.vy"));
                } else if let Some(joint) = v.name.strip_suffix(".z") {
                    out.push(format!("{joint}.vz"));
                } else if let Some(joint) = v.name.strip_suffix(".theta") {
                    out.push(format!("{joint}.wz"));
                } else {
                    out.push(v.name.clone());
                }
            }
            out
        }
    }
}

/// Runs `fkin jacobian`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load_with(args.config.strict)?;
    let model = &robot.model;
    let q = args.config.resolve(&robot)?;
    let fid = frame(model, &robot.name, args.frame.as_deref())?;
    let reference: Reference = args.reference.into();
    let columns = match args.columns {
        ColArg::Configuration => Columns::Configuration,
        ColArg::Velocity => Columns::Velocity,
    };
    let mut jac = Jacobian::with_columns(model, reference, columns);
    let mut data = Data::new(model);
    compute_frame_jacobian(model, &mut data, &q, fid, &mut jac)?;
    let frame_name = &model.frame_label(fid);
    // The measure is taken in world axes at the frame (the toolbox's jacob0),
    // whatever reference the matrix is printed in, and on the velocity
    // columns whatever columns it is printed with: a floating or ball
    // joint's four quaternion columns would make it depend on how the
    // rotation is written (Python's `manipulability` takes the same).
    let mut aligned = Jacobian::with_columns(model, Reference::Aligned, Columns::Velocity);
    compute_frame_jacobian(model, &mut data, &q, fid, &mut aligned)?;
    let part = args.axes.part();
    let measure = aligned
        .try_manipulability_of(part)
        .map_err(|e| e.at_configuration(model, &q))?;
    let cond = aligned.condition_number_of(part);
    let few = aligned.ncols() < args.axes.rows();
    // Said where the printed columns are not the measure's.
    let on = if columns == Columns::Configuration && model.nq() != aligned.ncols() {
        ", on the velocity columns (one per degree of freedom)"
    } else {
        ""
    };
    let definition = if few {
        format!(
            "product of the singular values of {}, √det(Jᵀ·J): {} columns < {} rows{on}",
            args.axes.describe(),
            aligned.ncols(),
            args.axes.rows()
        )
    } else {
        format!("Yoshikawa's √det(J·Jᵀ) of {}{on}", args.axes.describe())
    };
    match args.format {
        Format::Json => {
            // Keys in the documented order, one matrix row per line.
            let rows: Vec<String> = jac
                .to_rows()
                .iter()
                .map(|r| Ok(format!("    {}", serde_json::to_string(&json!(r))?)))
                .collect::<Result<_, serde_json::Error>>()?;
            writeln!(
                out,
                "{{\n  \"robot\": {},\n  \"frame\": {},\n  \"reference\": {},\n  \"rows\": \"linear-angular\",\n  \"columns\": {},\n  \"q\": {},\n  \"matrix\": [\n{}\n  ],\n  \"manipulability\": {},\n  \"condition_number\": {}\n}}",
                json!(robot.name),
                json!(frame_name),
                json!(reference.as_str()),
                json!(column_names(model, columns)),
                json!(q),
                rows.join(",\n"),
                json!({"axes": args.axes.name(), "value": measure, "definition": definition}),
                if cond.is_finite() { json!(cond) } else { json!(null) }
            )?;
        }
        Format::Text => {
            writeln!(
                out,
                "robot {}  frame {}  q = [{}]",
                crate::format::printable(&robot.name),
                crate::format::printable(frame_name),
                crate::format::q_list(model, &q, args.config.deg)
            )?;
            writeln!(out, "reference {}", reference.describe())?;
            writeln!(
                out,
                "rows [linear; angular]: v in m, ω in rad, per unit of each column's variable{}{}",
                if columns == Columns::Velocity {
                    " (velocity space)"
                } else {
                    ""
                },
                if args.config.deg {
                    " (per radian for angles, though q is shown in degrees)"
                } else {
                    ""
                }
            )?;
            let names = column_names(model, columns);
            let cells: Vec<Vec<String>> = jac
                .to_rows()
                .iter()
                .map(|r| r.iter().map(|v| num(*v)).collect())
                .collect();
            let w = cells
                .iter()
                .flatten()
                .map(|c| c.chars().count())
                .chain(names.iter().map(|n| n.chars().count()))
                .max()
                .unwrap_or(1);
            let header: Vec<String> = names.iter().map(|n| format!("{n:>w$}")).collect();
            writeln!(out, "      {}", header.join("  "))?;
            for (label, row) in ["vx", "vy", "vz", "ωx", "ωy", "ωz"].iter().zip(&cells) {
                let line: Vec<String> = row.iter().map(|c| format!("{c:>w$}")).collect();
                writeln!(out, "  {label}  {}", line.join("  "))?;
            }
            writeln!(
                out,
                "manipulability (--axes {}) = {}  [{definition}]",
                args.axes.name(),
                people_sci(measure)
            )?;
            if cond.is_finite() {
                writeln!(
                    out,
                    "condition number σmax/σmin (--axes {}) = {}",
                    args.axes.name(),
                    people_sci(cond)
                )?;
            } else {
                writeln!(
                    out,
                    "condition number σmax/σmin (--axes {}): none, the Jacobian is singular to double precision (σmin ≤ 1e-15·σmax; its manipulability may still be far from 0)",
                    args.axes.name()
                )?;
            }
        }
    }
    Ok(())
}
