//! One module per subcommand.

pub mod bench;
pub mod check;
pub mod convert;
pub mod convert_dh;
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
        let names: Vec<&str> = model
            .frames()
            .iter()
            .filter(|f| {
                matches!(
                    f.kind,
                    fkin::model::FrameKind::Link | fkin::model::FrameKind::Tool
                )
            })
            .map(|f| f.name.as_str())
            .collect();
        crate::CliError(format!(
            "robot '{robot}' has no frame '{name}'; frames are: {}",
            names.join(", ")
        ))
    })
}

/// Parses a comma- or space-separated list of numbers.
pub fn parse_values(text: &str, what: &str) -> Result<Vec<f64>, crate::CliError> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .enumerate()
        .map(|(i, s)| {
            let v: f64 = s.parse().map_err(|_| {
                crate::CliError(format!("{what}: value {} ('{s}') is not a number", i + 1))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(crate::CliError(format!(
                    "{what}: value {} ('{s}') is not finite",
                    i + 1
                )))
            }
        })
        .collect()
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
        let what = format!("--joint {name}");
        let mut v = match parse_values(value, &what)?.as_slice() {
            [v] => *v,
            _ => {
                return Err(crate::CliError(format!(
                    "--joint '{s}': expected one number after '='"
                )))
            }
        };
        let angle = model
            .variable_index(name)
            .is_some_and(|i| model.variables()[i].kind == fkin::model::VariableKind::Angle);
        if deg && angle {
            v = v.to_radians();
        }
        pairs.push((name, v));
    }
    Ok(model.configuration_from_names(&q, pairs)?)
}
