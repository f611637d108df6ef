//! `fkin pose`: forward kinematics for one configuration.

use std::io::Write;

use fkin::model::{FrameKind, VariableKind};
use fkin::{forward_kinematics_frames, Data, FrameId};
use serde_json::json;

use crate::format::{matrix_json, pose_text};
use crate::source::RobotArgs;
use crate::{CliError, CliResult};

/// Output format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Matrix, position, RPY and quaternion, for people.
    Text,
    /// `{"robot", "q", "frames": [{"name", "matrix"}]}`.
    Json,
}

/// Options of `fkin pose`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Joint values in q order, comma-separated (radians and metres);
    /// omitted: the zero configuration.
    #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
    q: Option<String>,
    /// A joint value by name, `NAME=VALUE`, on top of --q (repeatable);
    /// planar and floating joints take `NAME.x=...`, `NAME.qw=...`.
    #[arg(long = "joint", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    joint: Vec<String>,
    /// Read revolute values of --q and --joint in degrees.
    #[arg(long)]
    deg: bool,
    /// The frame to report (default: the end effector).
    #[arg(long, value_name = "NAME", conflicts_with = "all")]
    frame: Option<String>,
    /// Report every link frame (and tool frames).
    #[arg(long)]
    all: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Treat values outside the joint limits as an error.
    #[arg(long)]
    strict: bool,
}

/// Runs `fkin pose`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load()?;
    let model = &robot.model;
    let mut q = match &args.q {
        None => model.neutral(),
        Some(text) => super::parse_values(text, "--q")?,
    };
    if q.len() != model.nq() {
        let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
        return Err(CliError(format!(
            "--q has {} values but robot '{}' has {} joint variables ({})",
            q.len(),
            robot.name,
            model.nq(),
            names.join(", ")
        )));
    }
    if args.deg {
        for (v, var) in q.iter_mut().zip(model.variables()) {
            if var.kind == VariableKind::Angle {
                *v = v.to_radians();
            }
        }
    }
    let q = super::set_named_values(model, q, &args.joint, args.deg)?;
    let violations = model.limit_violations(&q);
    for v in &violations {
        let msg = format!(
            "joint '{}' = {} is outside its limits [{}, {}]",
            v.name, v.value, v.lower, v.upper
        );
        if args.strict {
            return Err(CliError(format!("{msg} (--strict)")));
        }
        eprintln!("fkin: warning: {msg}");
    }
    let frames: Vec<FrameId> = if args.all {
        model
            .frames()
            .iter()
            .enumerate()
            .filter(|(_, f)| matches!(f.kind, FrameKind::Link | FrameKind::Tool))
            .map(|(i, _)| FrameId(i))
            .collect()
    } else if let Some(name) = &args.frame {
        vec![super::lookup_frame(model, &robot.name, name)?]
    } else {
        vec![model.end_effector()]
    };
    let mut data = Data::new(model);
    forward_kinematics_frames(model, &mut data, &q)?;
    match args.format {
        Format::Json => {
            let list: Vec<_> = frames
                .iter()
                .map(|&f| {
                    json!({"name": model.frames()[f.0].name, "matrix": matrix_json(data.frame(f))})
                })
                .collect();
            let doc = json!({"robot": robot.name, "q": q, "frames": list});
            writeln!(out, "{}", crate::format::json_pretty(&doc))?;
        }
        Format::Text => {
            let qs: Vec<String> = q.iter().map(|v| crate::format::num(*v)).collect();
            writeln!(out, "robot {}  q = [{}]", robot.name, qs.join(", "))?;
            for &f in &frames {
                write!(
                    out,
                    "{}",
                    pose_text(&model.frames()[f.0].name, data.frame(f))
                )?;
            }
        }
    }
    Ok(())
}
