//! `fkin pose`: forward kinematics for one configuration.

use std::io::Write;

use fkin::model::FrameKind;
use fkin::{forward_kinematics_frames, Data, FrameId};
use serde_json::json;

use crate::format::{matrix_json, pose_text};
use crate::source::{ConfigArgs, RobotArgs};
use crate::CliResult;

/// Output format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Matrix, position, RPY and quaternion, for people.
    Text,
    /// `{"robot", "q", "frames": [{"name", "matrix", "position", "rpy", "quaternion"}]}`.
    Json,
}

/// Options of `fkin pose`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    config: ConfigArgs,
    /// The frame to report (default: the end effector).
    #[arg(long, value_name = "NAME", conflicts_with = "all")]
    frame: Option<String>,
    /// Report every link frame (and tool frames).
    #[arg(long)]
    all: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Runs `fkin pose`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load_with(args.config.strict)?;
    let model = &robot.model;
    let q = args.config.resolve(&robot)?;
    let frames: Vec<FrameId> = if args.all {
        model
            .frames()
            .iter()
            .enumerate()
            .filter(|(_, f)| matches!(f.kind, FrameKind::Link | FrameKind::Tool))
            .map(|(i, _)| FrameId(i))
            .collect()
    } else {
        vec![super::frame_or_default(
            model,
            &robot.name,
            args.frame.as_deref(),
        )?]
    };
    let mut data = Data::new(model);
    forward_kinematics_frames(model, &mut data, &q)?;
    match args.format {
        Format::Json => {
            let mut list = Vec::with_capacity(frames.len());
            for &f in &frames {
                let t = data.frame(f)?;
                let quat = t.rotation.to_quaternion();
                list.push(json!({
                    "name": model.frame_label(f),
                    "matrix": matrix_json(t),
                    "position": t.translation,
                    "rpy": t.rotation.to_rpy(),
                    "quaternion": [quat.x, quat.y, quat.z, quat.w],
                }));
            }
            let doc = json!({"robot": robot.name, "q": q, "frames": list});
            writeln!(out, "{}", crate::format::json_pretty(&doc))?;
        }
        Format::Text => {
            writeln!(
                out,
                "robot {}  q = [{}]",
                crate::format::printable(&robot.name),
                crate::format::q_list(model, &q, args.config.deg)
            )?;
            for &f in &frames {
                write!(
                    out,
                    "{}",
                    pose_text(
                        &crate::format::printable(&model.frame_label(f)),
                        data.frame(f)?
                    )
                )?;
            }
        }
    }
    Ok(())
}
