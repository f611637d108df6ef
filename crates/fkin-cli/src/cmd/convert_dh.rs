//! The DH and POE targets of `fkin convert`: model → standard or modified
//! DH (with the self-check), model → product of exponentials. Each
//! function takes a resolved robot, so any robot source (built-in, DH file,
//! URDF) can call them.

use std::io::Write;

use fkin::dh::{Convention, DhJoint, DhTable};
use fkin::dh_extract::{extract_dh, DhExtraction, ExtractOptions};
use fkin::model::Model;
use fkin::poe::PoeChain;
use fkin::{FrameId, Transform};
use serde_json::{json, Value};

use crate::format::{num, printable};
use crate::{CliError, CliResult};

/// Output format of `fkin convert`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A table for people, with the self-check and warnings.
    Text,
    /// The file that `--dh` (DH targets) or `--poe` (the POE target) reads.
    Toml,
    /// Machine-readable.
    Json,
}

/// The frame called `name` (a link or tool preferred), or `default`.
pub fn frame_or(
    model: &Model,
    name: Option<&str>,
    default: FrameId,
    what: &str,
) -> Result<FrameId, CliError> {
    match name {
        None => Ok(default),
        Some(name) => super::lookup_frame(model, model.name(), name)
            .map_err(|e| CliError(format!("{what}: {}", e.0))),
    }
}

/// Says on stderr when the converted chain takes its joints in another
/// order than the model's `q` (`variables`: the model's `q` index of each
/// of the chain's values, root first), so that the same joint values are
/// not given in the wrong order.
fn order_note(model: &Model, variables: &[usize], what: &str) {
    if variables.windows(2).all(|w| w[0] < w[1]) {
        return;
    }
    let names = |order: &[usize]| {
        order
            .iter()
            .map(|&i| model.variables()[i].name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut sorted = variables.to_vec();
    sorted.sort_unstable();
    warnln!(
        "fkin: note: the {what} take the joints in chain order, root first ({}), not in the \
         input's q order ({}): give their values in that order",
        names(variables),
        names(&sorted)
    );
}

/// [`order_note`] for a product of exponentials of `model`.
pub fn poe_order_note(model: &Model, chain: &PoeChain, what: &str) {
    order_note(model, &chain.variable_columns(model), what);
}

/// Warns of each frame of the table named like a frame of the source but
/// not at its pose (at the source's neutral configuration, about the
/// chain's base): a table's frames are its own DH frames, so a script that
/// asks the table for the source's `link7` would silently get another
/// frame (Panda's frame 7 is moved along its axis to the flange: d7 holds
/// the 0.107 m).
fn moved_names_note(model: &Model, base_id: FrameId, x: &DhExtraction) {
    let Ok(table) = x.table.to_model() else {
        return;
    };
    let q = model.neutral();
    let (Ok(qt), Ok(base)) = (
        x.dh_configuration(&q),
        fkin::model::frame_pose(model, &q, base_id),
    ) else {
        return;
    };
    let base_inv = base.inverse();
    let (mut moved, mut far, mut turned) = (Vec::new(), 0.0f64, 0.0f64);
    for (i, f) in table.frames().iter().enumerate() {
        let Some(sid) = model.frame_id(&f.name) else {
            continue;
        };
        let (Ok(ours), Ok(theirs)) = (
            fkin::model::frame_pose(&table, &qt, FrameId(i)),
            fkin::model::frame_pose(model, &q, sid),
        ) else {
            continue;
        };
        let rel = ours.inverse() * (base_inv * theirs);
        let dist = fkin::math::norm(rel.translation);
        let c = rel.rotation.columns();
        let angle = ((c[0][0] + c[1][1] + c[2][2] - 1.0) / 2.0)
            .clamp(-1.0, 1.0)
            .acos();
        if dist > 1e-9 || angle > 1e-9 {
            moved.push(format!("'{}'", printable(&f.name)));
            far = far.max(dist);
            turned = turned.max(angle);
        }
    }
    if moved.is_empty() {
        return;
    }
    let (these, are) = if moved.len() == 1 {
        ("frame", "is")
    } else {
        ("frames", "are")
    };
    warnln!(
        "fkin: warning: the table's {these} {} {are} not the source's of the same name (up to {} m \
         and {:.1}° apart): a DH table's frames are its own, placed by its convention (the last \
         one at the tip's foot on the last joint's axis), so ask the table for {} knowing that",
        moved.join(", "),
        num(far),
        turned.to_degrees(),
        if moved.len() == 1 { "it" } else { "them" },
    );
}

/// Extracts and prints the DH table of `model` between `base` and `tip`
/// (default: the root link and the end effector).
///
/// # Errors
/// Unknown frames, a chain DH cannot describe, output errors.
pub fn run_dh(
    model: &Model,
    degrees: bool,
    convention: Convention,
    base: Option<&str>,
    tip: Option<&str>,
    format: Format,
    out: &mut impl Write,
) -> CliResult {
    let base_id = frame_or(model, base, FrameId(0), "--base")?;
    let tip_id = frame_or(model, tip, model.end_effector(), "--tip")?;
    let x = extract_dh(
        model,
        base_id,
        tip_id,
        convention,
        &ExtractOptions::default(),
    )?;
    for w in &x.warnings {
        warnln!("fkin: warning: {w}");
    }
    order_note(model, &x.variables, "table's rows");
    // As `--to poe` says it: the robot's other variables (a gripper's
    // fingers) have no row; dropping them without a word read as a loss.
    let off: Vec<&str> = model
        .variables()
        .iter()
        .enumerate()
        .filter(|(i, _)| !x.variables.contains(i))
        .map(|(_, v)| v.name.as_str())
        .collect();
    if !off.is_empty() {
        warnln!(
            "fkin: note: off the chain from '{}' to '{}', so without a row: {}; the table's \
             variables are {}",
            printable(&model.frames()[base_id.0].name),
            printable(&model.frames()[tip_id.0].name),
            printable(&off.join(", ")),
            x.variables
                .iter()
                .map(|&i| printable(&model.variables()[i].name))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    moved_names_note(model, base_id, &x);
    let base_name = &model.frames()[base_id.0].name;
    let tip_name = &model.frames()[tip_id.0].name;
    if x.residual.is_nan() || x.residual > 1e-9 {
        warnln!(
            "fkin: warning: the table reproduces the model only to {} (worst entry over {} configurations)",
            fkin::dh::people_error(x.residual),
            x.samples + 1
        );
    }
    match format {
        Format::Text => {
            write!(out, "{}", tidy(&x.table))?;
            writeln!(
                out,
                "chain {b} → {t}; base = {b}_from_frame0, tool = frame{n}_from_{t}",
                b = printable(base_name),
                t = printable(tip_name),
                n = x.table.rows.len()
            )?;
            writeln!(
                out,
                "check: FK(DH) vs FK(model), max entry difference {} over {} configurations",
                fkin::dh::people_error(x.residual),
                x.samples + 1
            )?;
        }
        Format::Toml => {
            let (robot, b, t) = (
                printable(model.name()),
                printable(base_name),
                printable(tip_name),
            );
            writeln!(
                out,
                "# DH table of {robot} from '{b}' to '{t}', extracted by fkin convert.\n# FK of this table equals the model's {b}_from_{t} to {:.1e} (largest entry difference over {} configurations).",
                x.residual.max(1e-15),
                x.samples + 1
            )?;
            // In the source's angle unit, every number shortened.
            write!(
                out,
                "{}",
                tidy(&x.table).to_toml_with(degrees, &tidy_number)
            )?;
        }
        Format::Json => {
            let doc = dh_json(&x, base_name, tip_name);
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
    }
    Ok(())
}

/// `v` without the noise of extraction: values below 1e-13 (m or rad)
/// are zero, and a value within 64 units in the last place of a decimal of
/// at most 12 significant digits becomes the shortest such decimal, so
/// that `0.39224999999999993` is written `0.39225` (far below the check's
/// tolerance) while exact values such as π/2 keep every digit.
pub fn tidy_number(v: f64) -> f64 {
    if v.abs() < 1e-13 {
        return 0.0;
    }
    for digits in 1..=12usize {
        let short: f64 = format!("{v:.*e}", digits - 1).parse().unwrap_or(v);
        if (short - v).abs() <= 64.0 * f64::EPSILON * v.abs() {
            return short;
        }
    }
    v
}

/// The table with every number passed through [`tidy_number`].
pub fn tidy(t: &DhTable) -> DhTable {
    let mut t = t.clone();
    for r in &mut t.rows {
        for v in [&mut r.a, &mut r.alpha, &mut r.d, &mut r.theta] {
            *v = tidy_number(*v);
        }
        r.limits = r.limits.map(|(lo, hi)| (tidy_number(lo), tidy_number(hi)));
    }
    t.base = tidy_transform(&t.base);
    t.tool = t.tool.as_ref().map(tidy_transform);
    t
}

/// The transform with every matrix entry passed through [`tidy_number`].
fn tidy_transform(tf: &Transform) -> Transform {
    let m = tf.to_matrix().map(|r| r.map(tidy_number));
    Transform::from_matrix(&m).unwrap_or(*tf)
}

fn matrix(t: &Transform) -> Value {
    json!(t.to_matrix())
}

/// A DH table as JSON: rows with radians and metres, base and tool matrices.
pub fn table_json(t: &DhTable) -> Value {
    let rows: Vec<Value> = t
        .rows
        .iter()
        .map(|r| {
            json!({
                "name": r.name,
                "type": if r.joint == DhJoint::Revolute { "revolute" } else { "prismatic" },
                "a": r.a, "alpha": r.alpha, "d": r.d, "theta": r.theta,
                "lower": r.limits.map(|l| l.0), "upper": r.limits.map(|l| l.1),
            })
        })
        .collect();
    json!({
        "robot": t.name,
        "convention": t.convention.as_str(),
        "angles": "radians",
        "rows": rows,
        "base": matrix(&t.base),
        "tool": t.tool.as_ref().map(matrix),
    })
}

fn dh_json(x: &DhExtraction, base: &str, tip: &str) -> Value {
    let mut v = table_json(&x.table);
    v["base_frame"] = json!(base);
    v["tip_frame"] = json!(tip);
    v["residual"] = json!(x.residual);
    v["warnings"] = json!(x.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>());
    v
}

/// Prints the product-of-exponentials form of the chain from the root to `tip`.
///
/// # Errors
/// A model that is not one serial chain of screw joints, `--base` other than
/// the root, output errors.
pub fn run_poe(
    model: &Model,
    base: Option<&str>,
    tip: Option<&str>,
    format: Format,
    out: &mut impl Write,
) -> CliResult {
    let tip_id = frame_or(model, tip, model.end_effector(), "--tip")?;
    let base_id = frame_or(model, base, FrameId(0), "--base")?;
    if model.frames()[base_id.0].joint.0 != 0 {
        return Err(CliError(
            "--to poe: screws are given in the root frame; --base must be a frame on the root link"
                .into(),
        ));
    }
    let (mut chain, left_out) = PoeChain::from_model_chain(model, tip_id)?;
    // A POE file needs a screw (its reader refuses one without): say so
    // here, as the DH targets do, not write a file `--poe` cannot read.
    if chain.space.is_empty() {
        return Err(CliError(format!(
            "--to poe: there is no moving joint between '{}' and '{}': a product of \
             exponentials needs at least one screw (--tip FRAME names another end)",
            model.frames()[base_id.0].name,
            model.frames()[tip_id.0].name
        )));
    }
    if !left_out.is_empty() {
        warnln!(
            "fkin: note: {} not on the chain to '{}' and left out (they cannot move it); \
             the screws' variables are {}",
            match left_out.as_slice() {
                [one] => format!("joint '{one}' is"),
                many => format!("joints {} are", many.join(", ")),
            },
            model.frames()[tip_id.0].name,
            chain.joint_names.join(", ")
        );
    }
    poe_order_note(model, &chain, "screws");
    // Re-express in the base frame (identity for the root link itself).
    let root_from_base = {
        let mut data = fkin::Data::new(model);
        fkin::forward_kinematics_frames(model, &mut data, &model.neutral())?;
        data.world_from_frame()[base_id.0]
    };
    let base_from_root = root_from_base.inverse();
    chain.space = chain
        .space
        .iter()
        .map(|s| base_from_root.act_twist(s))
        .collect();
    chain.home = base_from_root * chain.home;
    chain.space = chain
        .space
        .iter()
        .map(|s| fkin::math::Twist::from_wv(s.to_wv().map(tidy_number)))
        .collect();
    chain.home = tidy_transform(&chain.home);
    let body = chain.body();
    let tip_name = &model.frames()[tip_id.0].name;
    match format {
        Format::Toml => {
            writeln!(
                out,
                "# Product of exponentials of {} to '{}', written by fkin convert; read it with --poe.",
                printable(model.name()),
                printable(tip_name)
            )?;
            write!(out, "{}", chain.to_toml())?;
        }
        Format::Json => {
            let doc = json!({
                "robot": model.name(),
                "tip_frame": tip_name,
                "order": "omega-v",
                "joints": chain.joint_names,
                "space": chain.space.iter().map(|s| s.to_wv()).collect::<Vec<_>>(),
                "body": body.iter().map(|s| s.to_wv()).collect::<Vec<_>>(),
                "home": matrix(&chain.home),
            });
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => {
            writeln!(
                out,
                "{}: product of exponentials to '{}', screws [ω; v] (Modern Robotics order)",
                printable(model.name()),
                printable(tip_name)
            )?;
            let names: Vec<String> = chain.joint_names.iter().map(|n| printable(n)).collect();
            let w = names.iter().map(|n| n.chars().count()).max().unwrap_or(1);
            writeln!(
                out,
                "  {:w$}  {:<60}   body B_i (tip frame)",
                "joint", "space S_i (base frame)"
            )?;
            for ((n, s), b) in names.iter().zip(&chain.space).zip(&body) {
                let f = |v: [f64; 6]| {
                    v.iter()
                        .map(|x| format!("{:>10}", num(*x)))
                        .collect::<Vec<_>>()
                        .join("")
                };
                writeln!(out, "  {n:w$}  {}   {}", f(s.to_wv()), f(b.to_wv()))?;
            }
            writeln!(out, "home pose M (tip at q = 0):")?;
            for r in chain.home.to_matrix() {
                let cells: Vec<String> = r.iter().map(|v| format!("{:>10}", num(*v))).collect();
                writeln!(out, "  [{} ]", cells.join(""))?;
            }
        }
    }
    Ok(())
}
