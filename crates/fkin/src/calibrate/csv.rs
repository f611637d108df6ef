//! The measurements file: comma-separated values with a header.
//!
//! ```text
//! # comments and blank lines are skipped
//! q1,q2,q3,q4,q5,q6,x,y,z
//! 0.1,-1.2,0.8,0.3,-0.4,1.0,0.3121,0.1443,0.5562
//! ```
//!
//! Columns: one per joint, named `q1`…`qN` or by the joint names; `x, y, z`
//! (the measured point); optionally `qx, qy, qz, qw` (the measured
//! orientation as a unit quaternion), `tx, ty, tz` (the measured point in
//! the tool frame, per row), `sigma` (σ of each coordinate) and
//! `sigma_rot` (σ of each rotation component). Radians and metres unless
//! the units say otherwise.

use super::Measurement;
use crate::math::{Quaternion, Vec3};

/// Units of a measurements file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CsvUnits {
    /// Revolute joint values and `sigma_rot` in degrees.
    pub degrees: bool,
    /// Lengths (x, y, z, tool points, sigma, prismatic joints) in millimetres.
    pub millimetres: bool,
}

/// A measurements file that could not be read, with its position.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: error: {message}")]
pub struct CsvError {
    /// The file (or label) read.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong and how to fix it.
    pub message: String,
    /// The offending line.
    pub source_line: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Col {
    Joint(usize),
    /// A joint of the robot that is not on the chain calibrated.
    Ignored(usize),
    P(usize),
    Quat(usize),
    Tool(usize),
    Sigma,
    SigmaRot,
}

/// Fields of a line with their 1-based columns.
fn fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, c) in line.char_indices() {
        if c == ',' {
            out.push((start, &line[start..i]));
            start = i + 1;
        }
    }
    out.push((start, &line[start..]));
    out.into_iter()
        .map(|(s, f)| {
            let lead = f.len() - f.trim_start().len();
            (line[..s + lead].chars().count() + 1, f.trim())
        })
        .collect()
}

/// `text` without a byte-order mark (Excel's "CSV UTF-8"), which is not
/// part of the first name.
fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The lines that are neither blank nor comments, with their 1-based
/// numbers: the header, then the rows.
fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
}

/// Whether the header of a measurements or poses file names the
/// orientation columns `qx, qy, qz, qw`, read as [`read_csv`] reads it.
pub fn has_orientation_columns(text: &str) -> bool {
    let Some((_, header)) = content_lines(without_bom(text)).next() else {
        return false;
    };
    let names: Vec<String> = fields(header)
        .into_iter()
        .map(|(_, n)| n.to_ascii_lowercase())
        .collect();
    ["qx", "qy", "qz", "qw"]
        .iter()
        .all(|c| names.iter().any(|n| n == c))
}

/// Reads measurements. `joints` are the robot's joint names (q order) and
/// `prismatic` which of them are lengths; `file` labels errors.
///
/// # Errors
/// [`CsvError`] at the line and column of a missing, unknown or repeated
/// column, a field that is not a finite number, a wrong number of fields,
/// a quaternion that is not of unit length, a σ that is not positive, or
/// a file without data.
pub fn read_csv(
    text: &str,
    file: &str,
    joints: &[String],
    prismatic: &[bool],
    units: CsvUnits,
) -> Result<Vec<Measurement>, CsvError> {
    read_table(text, file, joints, &[], prismatic, units, true)
}

/// [`read_csv`] for a chain that leaves some of the robot's joints out
/// (`others`: their names): a column naming one of them is read as a
/// number and ignored, so that a log of every joint can be fitted.
///
/// # Errors
/// As [`read_csv`].
pub fn read_csv_of_chain(
    text: &str,
    file: &str,
    joints: &[String],
    others: &[String],
    prismatic: &[bool],
    units: CsvUnits,
) -> Result<Vec<Measurement>, CsvError> {
    read_table(text, file, joints, others, prismatic, units, true)
}

/// Reads joint configurations (candidate poses): a file like
/// [`read_csv`]'s in which `x, y, z` may be absent; measured columns, if
/// any, are checked and ignored, and so are the columns of `others`, the
/// robot's joints off the chain (as in [`read_csv_of_chain`]).
///
/// # Errors
/// As [`read_csv`], except that no measured point is required.
pub fn read_configurations(
    text: &str,
    file: &str,
    joints: &[String],
    others: &[String],
    prismatic: &[bool],
    units: CsvUnits,
) -> Result<Vec<Vec<f64>>, CsvError> {
    Ok(
        read_table(text, file, joints, others, prismatic, units, false)?
            .into_iter()
            .map(|m| m.q)
            .collect(),
    )
}

fn read_table(
    text: &str,
    file: &str,
    joints: &[String],
    others: &[String],
    prismatic: &[bool],
    units: CsvUnits,
    need_point: bool,
) -> Result<Vec<Measurement>, CsvError> {
    let err = |line: usize, column: usize, src: &str, message: String| CsvError {
        file: file.to_string(),
        line,
        column,
        message,
        source_line: src.to_string(),
    };
    let n = joints.len();
    let text = without_bom(text);
    let mut lines = content_lines(text);
    let Some((hline, header)) = lines.next() else {
        // Only comments and blank lines (or nothing): after the last line.
        let last = text.lines().count().max(1);
        let shown = text.lines().last().unwrap_or("");
        let shown = shown.strip_suffix('\r').unwrap_or(shown);
        return Err(err(
            last,
            shown.chars().count() + 1,
            shown,
            format!(
                "no header: the file holds no line but comments and blank ones; the first \
                 other line must name the columns, e.g. {},x,y,z",
                (1..=n)
                    .map(|i| format!("q{i}"))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
        ));
    };
    let accepted = format!(
        "q1..q{n} or the joint names ({}), x, y, z, and optionally qx, qy, qz, qw (orientation), \
         tx, ty, tz (tool point), sigma, sigma_rot",
        joints.join(", ")
    );
    let mut cols = Vec::new();
    for (column, name) in fields(header) {
        let c = if let Some(j) = joints.iter().position(|j| j == name) {
            Col::Joint(j)
        } else if let Some(k) = others.iter().position(|j| j == name) {
            Col::Ignored(k)
        } else {
            match name.to_ascii_lowercase().as_str() {
                "x" => Col::P(0),
                "y" => Col::P(1),
                "z" => Col::P(2),
                "qx" => Col::Quat(0),
                "qy" => Col::Quat(1),
                "qz" => Col::Quat(2),
                "qw" => Col::Quat(3),
                "tx" => Col::Tool(0),
                "ty" => Col::Tool(1),
                "tz" => Col::Tool(2),
                "sigma" => Col::Sigma,
                "sigma_rot" => Col::SigmaRot,
                lower => match lower
                    .strip_prefix('q')
                    .and_then(|d| d.parse::<usize>().ok())
                {
                    Some(k) if (1..=n).contains(&k) => Col::Joint(k - 1),
                    _ => {
                        return Err(err(
                            hline,
                            column,
                            header,
                            format!("unknown column '{name}'; the columns are {accepted}"),
                        ))
                    }
                },
            }
        };
        if cols.iter().any(|(_, x)| *x == c) {
            return Err(err(
                hline,
                column,
                header,
                format!("column '{name}' appears twice; keep one"),
            ));
        }
        cols.push((column, c));
    }
    let has = |c: Col| cols.iter().any(|(_, x)| *x == c);
    let missing: Vec<String> = (0..n)
        .filter(|&j| !has(Col::Joint(j)))
        .map(|j| format!("q{} ({})", j + 1, joints[j]))
        .collect();
    if !missing.is_empty() {
        return Err(err(
            hline,
            1,
            header,
            format!(
                "no column for joint {}; the chain calibrated has {n} joints: name them q1..q{n} \
                 or by name",
                missing.join(", ")
            ),
        ));
    }
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        if need_point && !has(Col::P(k)) {
            return Err(err(
                hline,
                1,
                header,
                format!("no column '{name}': the measured point needs x, y and z"),
            ));
        }
    }
    let quats = (0..4).filter(|&k| has(Col::Quat(k))).count();
    if quats != 0 && quats != 4 {
        return Err(err(
            hline,
            1,
            header,
            "an orientation needs all four columns qx, qy, qz, qw (a unit quaternion)".into(),
        ));
    }
    let tools = (0..3).filter(|&k| has(Col::Tool(k))).count();
    if tools != 0 && tools != 3 {
        return Err(err(
            hline,
            1,
            header,
            "a tool point needs all three columns tx, ty, tz".into(),
        ));
    }
    let len = if units.millimetres { 1e-3 } else { 1.0 };
    let ang = if units.degrees {
        std::f64::consts::PI / 180.0
    } else {
        1.0
    };
    let mut out = Vec::new();
    for (ln, line) in lines {
        let f = fields(line);
        if f.len() != cols.len() {
            return Err(err(
                ln,
                f.last().map_or(1, |l| l.0),
                line,
                format!(
                    "{} fields but the header names {} columns",
                    f.len(),
                    cols.len()
                ),
            ));
        }
        let mut m = Measurement::position(vec![0.0; n], [0.0; 3]);
        m.line = ln;
        let mut quat = [0.0; 4];
        let mut tool: Vec3 = [0.0; 3];
        for (&(column, text), &(_, c)) in f.iter().zip(&cols) {
            let v: f64 = text
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| err(ln, column, line, format!("'{text}' is not a finite number")))?;
            // Beyond any robot (the fit refuses it too, without the column).
            let what = match c {
                Col::Joint(_) => Some("a joint value"),
                Col::P(_) => Some("a position coordinate"),
                Col::Tool(_) => Some("a tool point coordinate"),
                _ => None,
            };
            let scale = match c {
                Col::Joint(j) if !prismatic.get(j).copied().unwrap_or(false) => ang,
                _ => len,
            };
            if let Some(what) = what.filter(|_| !((v * scale).abs() <= super::MAX_MEASURED)) {
                return Err(err(
                    ln,
                    column,
                    line,
                    format!(
                        "{what} {text} is beyond ±{:e}; check the units (metres and radians unless \
                         --mm or --deg) and the columns",
                        super::MAX_MEASURED
                    ),
                ));
            }
            match c {
                Col::Joint(j) => {
                    m.q[j] = v * if prismatic.get(j).copied().unwrap_or(false) {
                        len
                    } else {
                        ang
                    }
                }
                Col::Ignored(_) => {}
                Col::P(k) => m.position[k] = v * len,
                Col::Quat(k) => quat[k] = v,
                Col::Tool(k) => tool[k] = v * len,
                Col::Sigma | Col::SigmaRot => {
                    let (s, unit) = if c == Col::Sigma {
                        (v * len, "m")
                    } else {
                        (v * ang, "rad")
                    };
                    // The fit's own bounds, checked here with the column.
                    if !(v > 0.0) || !(super::MIN_SIGMA..=super::MAX_SIGMA).contains(&s) {
                        return Err(err(
                            ln,
                            column,
                            line,
                            format!(
                                "σ must be a positive number from {:e} to {:e} {unit}, got {text}{}",
                                super::MIN_SIGMA,
                                super::MAX_SIGMA,
                                if v > 0.0 && s > super::MAX_SIGMA {
                                    " (check the units: metres and radians unless --mm or --deg)"
                                } else {
                                    ""
                                }
                            ),
                        ));
                    }
                    if c == Col::Sigma {
                        m.sigma_position = Some(s);
                    } else {
                        m.sigma_rotation = Some(s);
                    }
                }
            }
        }
        if quats == 4 {
            let q = Quaternion {
                w: quat[3],
                x: quat[0],
                y: quat[1],
                z: quat[2],
            };
            let norm = q.norm();
            let at = cols
                .iter()
                .find(|(_, c)| *c == Col::Quat(0))
                .map_or(1, |(i, _)| {
                    f[cols.iter().position(|x| x.0 == *i).unwrap_or(0)].0
                });
            if !((norm - 1.0).abs() < 1e-3) {
                return Err(err(
                    ln,
                    at,
                    line,
                    format!(
                        "the quaternion (qx, qy, qz, qw) has length {norm:.6}; give a unit quaternion"
                    ),
                ));
            }
            m.orientation = q.normalized().map(|q| q.to_rotation());
        }
        m.tool_point = tool;
        out.push(m);
    }
    if out.is_empty() {
        return Err(err(
            hline,
            1,
            header,
            "no measurements after the header".into(),
        ));
    }
    Ok(out)
}

/// The measurements as a file [`read_csv`] reads back (radians, metres,
/// full precision), joints named `q1`…`qN`.
pub fn write_csv(data: &[Measurement]) -> String {
    write_csv_named(data, &[])
}

/// The header of `n` joint columns as the files written here name them:
/// the joint's name from `joints`, `q1`…`qN` where a name is missing or
/// empty (both read back by [`read_csv_of_chain`] and
/// [`read_configurations`]).
pub fn joint_columns(n: usize, joints: &[String]) -> Vec<String> {
    (1..=n)
        .map(|i| {
            joints
                .get(i - 1)
                .filter(|j| !j.is_empty())
                .cloned()
                .unwrap_or_else(|| format!("q{i}"))
        })
        .collect()
}

/// [`write_csv`] with the joint columns named `joints` (`q1`…`qN` where
/// a name is missing or empty), so that the file cannot be read in another
/// joint order.
pub fn write_csv_named(data: &[Measurement], joints: &[String]) -> String {
    let n = data.first().map_or(0, |m| m.q.len());
    let quat = data.iter().any(|m| m.orientation.is_some());
    let tool = data.iter().any(|m| m.tool_point != [0.0; 3]);
    let mut head = joint_columns(n, joints);
    head.extend(["x", "y", "z"].map(String::from));
    if quat {
        head.extend(["qx", "qy", "qz", "qw"].map(String::from));
    }
    if tool {
        head.extend(["tx", "ty", "tz"].map(String::from));
    }
    let mut s = head.join(",");
    s.push('\n');
    for m in data {
        let mut row: Vec<String> = m.q.iter().map(|v| format!("{v:?}")).collect();
        row.extend(m.position.iter().map(|v| format!("{v:?}")));
        if quat {
            let q = m
                .orientation
                .map(|r| r.to_quaternion())
                .unwrap_or(Quaternion {
                    w: 1.0,
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                });
            row.extend([q.x, q.y, q.z, q.w].iter().map(|v| format!("{v:?}")));
        }
        if tool {
            row.extend(m.tool_point.iter().map(|v| format!("{v:?}")));
        }
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}
