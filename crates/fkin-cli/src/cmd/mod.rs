//! One module per subcommand.

pub mod bench;
pub mod calibrate;
pub mod check;
pub mod check_mjcf;
pub mod check_sdf;
pub mod convert;
pub mod convert_dh;
pub mod convert_sdf;
pub mod dh;
pub mod graph;
pub mod jacobian;
pub mod pose;
pub mod view;
pub mod workspace;
pub mod xacro;

use std::io::Write;

use crate::CliResult;

/// `fkin robots`: the built-in robots.
pub fn robots(out: &mut impl Write) -> CliResult {
    for (name, about) in fkin::robots::ALL {
        let model = fkin::robots::by_name(name).ok_or("built-in robot failed to compile")?;
        writeln!(out, "{name:<12} {:>2} joints  {about}", model.nq())?;
    }
    Ok(())
}

/// The frame called `name` of `model`, or an error listing the link and tool
/// frames (`robot` names the robot in the message).
pub fn lookup_frame(
    model: &fkin::Model,
    robot: &str,
    name: &str,
) -> Result<fkin::FrameId, crate::CliError> {
    model.frame_id(name).ok_or_else(|| {
        let names = link_and_tool_names(model);
        let joints = model
            .frames()
            .iter()
            .filter(|f| {
                matches!(
                    f.kind,
                    fkin::model::FrameKind::Joint | fkin::model::FrameKind::FixedJoint
                )
            })
            .count();
        crate::CliError(format!(
            "robot '{robot}' has no frame '{name}'; frames are: {}{}",
            names.join(", "),
            if joints > 0 {
                format!(", and the {joints} joint frames, by their joints' names")
            } else {
                String::new()
            }
        ))
    })
}

/// The default end effector; on stderr, which frame was chosen and how to
/// pick another, when the choice is not simply the robot's last frame.
pub fn default_end_effector(model: &fkin::Model) -> fkin::FrameId {
    let choice = fkin::end_effector::choose(model);
    if choice.needs_note(model) {
        warnln!(
            "fkin: note: end effector '{}': {}; choose another with --frame NAME (`fkin check` lists the candidates)",
            model.frame_label(choice.frame),
            choice.reason
        );
    }
    choice.frame
}

/// The frame called `name`, or the default end effector. On stderr: which
/// frame was chosen and how to pick another, when the choice is not simply
/// the robot's last frame; a warning when the frame has no moving joint
/// above it (its pose does not depend on q).
pub fn frame_or_default(
    model: &fkin::Model,
    robot: &str,
    name: Option<&str>,
) -> Result<fkin::FrameId, crate::CliError> {
    let frame = match name {
        Some(name) => lookup_frame(model, robot, name)?,
        None => default_end_effector(model),
    };
    let f = &model.frames()[frame.0];
    if f.joint == fkin::JointId(0) {
        warnln!(
            "fkin: warning: frame '{}' has no moving joint above it: its pose does not depend on q",
            f.name
        );
    }
    Ok(frame)
}

/// Parses a comma-separated list of numbers (or a space-separated one when
/// it has no comma). An empty item (`0.1,,-0.5`, a trailing comma) is an
/// error naming its position: dropping it would shift every later value.
pub fn parse_values(text: &str, what: &str) -> Result<Vec<f64>, crate::CliError> {
    Ok(parse_listed(text, what, false)?
        .into_iter()
        .map(|(v, _)| v)
        .collect())
}

/// [`parse_values`] for joint values: an item may carry an angle unit
/// (`30deg`, `30°`, `0.5rad`), as `--joint` and `--range` take, returned
/// beside the number (`Some(true)` degrees, `Some(false)` radians, the number
/// as written).
pub fn parse_joint_values(
    text: &str,
    what: &str,
) -> Result<Vec<(f64, Option<bool>)>, crate::CliError> {
    parse_listed(text, what, true)
}

fn parse_listed(
    text: &str,
    what: &str,
    units: bool,
) -> Result<Vec<(f64, Option<bool>)>, crate::CliError> {
    let text = text.trim();
    if text.is_empty() {
        return Ok(Vec::new());
    }
    let items: Vec<&str> = if text.contains(',') {
        text.split(',').map(str::trim).collect()
    } else {
        text.split_whitespace().collect()
    };
    items
        .iter()
        .enumerate()
        .map(|(i, s)| {
            if s.is_empty() {
                return Err(crate::CliError(format!(
                    "{what}: value {} is empty (in '{}'); give a number at every position",
                    i + 1,
                    crate::format::printable(text)
                )));
            }
            let (number, unit) = if units { angle_unit(s) } else { (*s, None) };
            let v: f64 = number.trim().parse().map_err(|_| {
                crate::CliError(format!(
                    "{what}: value {} ('{}') is not a number; write plain numbers: radians and \
                     metres, or revolute values in degrees with --deg{}",
                    i + 1,
                    crate::format::printable(s),
                    if units { " or a unit (30deg)" } else { "" }
                ))
            })?;
            if v.is_finite() {
                Ok((v, unit))
            } else {
                Err(crate::CliError(format!(
                    "{what}: value {} ('{s}') is not finite",
                    i + 1
                )))
            }
        })
        .collect()
}

/// Parses a count such as `12`, `1_000` or `1e6`, at most `max`: for the
/// `--samples`-style options (`clap` value parsers take the returned
/// closure). Too large a count says so and gives the bound.
pub fn count_parser(
    what: &'static str,
    max: u64,
) -> impl Fn(&str) -> Result<u64, String> + Clone + Send + Sync + 'static {
    move |s: &str| {
        let clean: String = s.trim().chars().filter(|c| *c != '_').collect();
        let v = match clean.parse::<u64>() {
            Ok(n) => n as f64,
            Err(_) => match clean.parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 && v.fract() == 0.0 => v,
                Ok(v) if v.is_infinite() && v > 0.0 => f64::INFINITY,
                _ => return Err(format!("'{s}' is not a whole number of {what}")),
            },
        };
        if v > max as f64 {
            return Err(format!("'{s}' {what} is too large, at most {max}"));
        }
        Ok(v as u64)
    }
}

pub use fkin::diagnostic::about_duration;

/// [`count_parser`] for counts that must be at least 1, as `usize`.
pub fn positive_count(
    what: &'static str,
    max: u64,
) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync + 'static {
    let count = count_parser(what, max);
    move |s: &str| match count(s)? {
        0 => Err(format!("at least 1 is needed ({what})")),
        n => usize::try_from(n).map_err(|_| format!("'{s}' {what} is too large")),
    }
}

/// Parses `NAME=LO:HI` (a `--range`-style option) for `model`: angles in
/// degrees when `deg`, as `--q` reads them; a value may carry its own unit,
/// `deg` (or `°`) or `rad`. An angle range written without a unit beyond
/// ±2π while reading radians is a warning (it reads like degrees: add
/// `--deg`). Returns the variable name and the range in radians and metres
/// (the caller checks that LO ≤ HI).
pub fn parse_range(
    text: &str,
    model: &fkin::Model,
    deg: bool,
    option: &str,
    warnings: &mut Vec<String>,
) -> Result<(String, f64, f64), crate::CliError> {
    let bad = || {
        crate::CliError(format!(
            "{option} '{}': expected NAME=LO:HI, e.g. q2=-1.5:1.5 (or q2=-90deg:90deg)",
            crate::format::printable(text)
        ))
    };
    let (name, rest) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = rest.split_once(':').ok_or_else(bad)?;
    let name = name.trim();
    let index = model.variable_index(name).ok_or_else(|| {
        let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
        crate::CliError(format!(
            "{option} '{}': no joint variable '{}'; variables are: {}",
            crate::format::printable(text),
            crate::format::printable(name),
            names.join(", ")
        ))
    })?;
    let angle = model.variables()[index].kind == fkin::model::VariableKind::Angle;
    let value = |t: &str| -> Result<(f64, bool), crate::CliError> {
        let (num, unit) = angle_unit(t);
        let v: f64 = num.trim().parse().map_err(|_| bad())?;
        if !v.is_finite() {
            return Err(crate::CliError(format!(
                "{option} '{}': '{}' is not a finite number; give finite bounds (a joint \
                 without limits is sampled over a full turn when --range leaves it out)",
                crate::format::printable(text),
                crate::format::printable(t.trim())
            )));
        }
        if unit.is_some() && !angle {
            return Err(crate::CliError(format!(
                "{option} '{}': '{name}' is a length (metres): write its range without an angle unit",
                crate::format::printable(text)
            )));
        }
        let in_degrees = unit.unwrap_or(deg && angle);
        Ok((if in_degrees { v.to_radians() } else { v }, unit.is_some()))
    };
    let ((lo, lo_unit), (hi, hi_unit)) = (value(lo)?, value(hi)?);
    for concern in fkin::workspace::range_concerns(model, index, lo, hi) {
        match concern {
            // A bound written with its unit says what it means.
            fkin::workspace::RangeConcern::DegreesLike if !deg && !lo_unit && !hi_unit => warnings
                .push(format!(
                    "{option} '{}' is read in radians ({}° to {}°): add --deg, or write \
                     {name}={}deg:{}deg, if you meant degrees",
                    crate::format::printable(text),
                    fkin::dh::people_number(lo.to_degrees(), 1),
                    fkin::dh::people_number(hi.to_degrees(), 1),
                    fkin::dh::people_number(lo, 6),
                    fkin::dh::people_number(hi, 6)
                )),
            fkin::workspace::RangeConcern::DegreesLike => {}
            fkin::workspace::RangeConcern::BeyondLimits { lower, upper } => {
                let show = |x: f64| {
                    if angle {
                        format!("{}°", fkin::dh::people_number(x.to_degrees(), 1))
                    } else {
                        format!("{} m", fkin::dh::people_number(x, 6))
                    }
                };
                warnings.push(format!(
                    "{option} '{}' goes beyond the limits of '{name}' [{}, {}]: the samples \
                     there are configurations the robot cannot take",
                    crate::format::printable(text),
                    show(lower),
                    show(upper)
                ));
            }
        }
    }
    Ok((name.to_string(), lo, hi))
}

/// A value's number and its angle unit, if it carries one: `Some(true)` for
/// `deg` or `°`, `Some(false)` for `rad` (`--range`, `--joint` and `--q`).
pub(crate) fn angle_unit(text: &str) -> (&str, Option<bool>) {
    let t = text.trim();
    if let Some(n) = t.strip_suffix("deg").or_else(|| t.strip_suffix('°')) {
        (n, Some(true))
    } else if let Some(n) = t.strip_suffix("rad") {
        (n, Some(false))
    } else {
        (t, None)
    }
}

/// Applies `NAME=VALUE` settings (`--joint`) to `q`; angles in degrees when `deg`.
pub fn set_named_values(
    model: &fkin::Model,
    q: Vec<f64>,
    settings: &[String],
    deg: bool,
) -> Result<Vec<f64>, crate::CliError> {
    let mut pairs = Vec::with_capacity(settings.len());
    for s in settings {
        let Some((name, value)) = s.split_once('=') else {
            return Err(crate::CliError(format!(
                "--joint '{s}': expected NAME=VALUE"
            )));
        };
        let name = name.trim();
        let angle = model
            .variable_index(name)
            .is_some_and(|i| model.variables()[i].kind == fkin::model::VariableKind::Angle);
        // An angle may carry its unit, as in --range: 30deg, 30°, 0.5rad.
        let (number, unit) = angle_unit(value);
        if unit.is_some() && !angle {
            return Err(crate::CliError(format!(
                "--joint '{s}': '{name}' is not an angle: write its value without an angle unit"
            )));
        }
        let number = number.trim();
        if number.is_empty() || number.contains(',') || number.split_whitespace().nth(1).is_some() {
            return Err(crate::CliError(format!(
                "--joint '{s}': expected one number after '='"
            )));
        }
        // The setting itself says where: a list's "value 1" would not.
        let at = format!("--joint {}", crate::format::printable(s.trim()));
        let shown = crate::format::printable(number);
        let mut v: f64 = number.parse().map_err(|_| {
            crate::CliError(format!(
                "{at}: '{shown}' is not a number; write a plain number: radians or metres, or \
                 an angle in degrees with --deg or a unit (30deg)"
            ))
        })?;
        if !v.is_finite() {
            return Err(crate::CliError(format!(
                "{at}: '{shown}' is not a finite number; give {name} a finite value"
            )));
        }
        if unit.unwrap_or(deg) && angle {
            v = v.to_radians();
        }
        if pairs.iter().any(|(n, _)| *n == name) {
            return Err(crate::CliError(format!(
                "--joint {name} is given twice; give each joint once"
            )));
        }
        pairs.push((name, v));
    }
    Ok(model.configuration_from_names(&q, pairs)?)
}

/// The names of the link and tool frames, in the model's order (what
/// `pose --all` lists, and what a URDF writes as links).
pub fn link_and_tool_names(model: &fkin::Model) -> Vec<&str> {
    model
        .frames()
        .iter()
        .filter(|f| {
            matches!(
                f.kind,
                fkin::model::FrameKind::Link | fkin::model::FrameKind::Tool
            )
        })
        .map(|f| f.name.as_str())
        .collect()
}
