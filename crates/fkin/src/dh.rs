//! Denavit–Hartenberg tables, standard and modified (Craig), their TOML file
//! format, a textbook evaluator and compilation into a [`Model`].
//!
//! - Standard DH, row i: `T_{i−1,i} = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)`.
//! - Modified DH, row i: `T_{i−1,i} = Rx(α_{i−1}) · Tx(a_{i−1}) · Rz(θ_i) · Tz(d_i)`;
//!   the row of joint i holds `α_{i−1}` and `a_{i−1}`, as in Craig's tables.
//!
//! For a revolute row the joint variable is added to `theta`; for a prismatic
//! row it is added to `d`. The compiled model's link frames `link0 … linkN`
//! are exactly the DH frames {0} … {N}; a tool transform adds frame `tool`.
//!
//! # File format
//!
//! ```toml
//! name = "puma560"
//! convention = "modified"   # or "standard"
//! angles = "degrees"        # or "radians": alpha, theta and revolute limits
//! lengths = "metres"        # optional; or "millimetres"
//!
//! [[joint]]
//! alpha = 0                 # required, as are a and d
//! a = 0
//! d = 0
//! theta = 0                 # optional offset, default 0
//! type = "revolute"         # optional, or "prismatic"
//! lower = -160              # optional limits, in the units above
//! upper = 160
//!
//! [tool]                    # optional, like [base]
//! xyz = [0, 0, 0.1]
//! rpy = [0, 0, 0]           # in the angle unit above
//! ```

use std::fmt;

#[cfg(feature = "toml-files")]
use serde::Deserialize;

use crate::math::{Rotation, Transform};
use crate::model::{FkError, JointSpec, JointType, Model, ModelBuilder, ModelError};

/// Which DH convention a table is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Denavit–Hartenberg: `Rz(θ) Tz(d) Tx(a) Rx(α)`.
    Standard,
    /// Craig's modified DH: `Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)`.
    Modified,
}

impl Convention {
    /// `"standard"` or `"modified"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        }
    }

    /// The convention a name stands for: `"standard"` (also `"sdh"`,
    /// `"dh"`) or `"modified"` (also `"mdh"`, `"craig"`), as DH files and
    /// the Python package take them.
    pub fn from_name(name: &str) -> Option<Convention> {
        match name {
            "standard" | "sdh" | "dh" => Some(Convention::Standard),
            "modified" | "mdh" | "craig" => Some(Convention::Modified),
            _ => None,
        }
    }
}

/// Which parameter of a row is the joint variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DhJoint {
    /// θ = q + theta.
    Revolute,
    /// d = q + d.
    Prismatic,
}

/// One row of a DH table. Lengths in metres, angles in radians.
#[derive(Clone, Debug, PartialEq)]
pub struct DhRow {
    /// Joint name (`q1`, `q2`, … when not given).
    pub name: String,
    /// Revolute or prismatic.
    pub joint: DhJoint,
    /// Link length (a_i, or a_{i−1} in modified DH).
    pub a: f64,
    /// Link twist (α_i, or α_{i−1} in modified DH).
    pub alpha: f64,
    /// Link offset d_i (added to q for prismatic rows).
    pub d: f64,
    /// Joint angle θ_i (added to q for revolute rows).
    pub theta: f64,
    /// Limits on q, when given.
    pub limits: Option<(f64, f64)>,
}

impl DhRow {
    /// A revolute row with no limits.
    pub fn revolute(a: f64, alpha: f64, d: f64, theta: f64) -> Self {
        DhRow {
            name: String::new(),
            joint: DhJoint::Revolute,
            a,
            alpha,
            d,
            theta,
            limits: None,
        }
    }

    /// A prismatic row with no limits.
    pub fn prismatic(a: f64, alpha: f64, d: f64, theta: f64) -> Self {
        DhRow {
            name: String::new(),
            joint: DhJoint::Prismatic,
            a,
            alpha,
            d,
            theta,
            limits: None,
        }
    }

    /// Sets the limits on q.
    pub fn limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits = Some((lower, upper));
        self
    }
}

/// A DH table with optional base and tool transforms.
#[derive(Clone, Debug, PartialEq)]
pub struct DhTable {
    /// Robot name.
    pub name: String,
    /// Standard or modified.
    pub convention: Convention,
    /// One row per joint.
    pub rows: Vec<DhRow>,
    /// `world_from_frame0`.
    pub base: Transform,
    /// `frameN_from_tool`, when the table has a tool.
    pub tool: Option<Transform>,
}

/// A DH file that could not be read, with its position.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: error: {message}")]
pub struct DhError {
    /// The file (or label) read.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong and how to fix it.
    pub message: String,
    /// The offending source line.
    pub source_line: String,
}

impl DhTable {
    /// A table from rows, with identity base and no tool.
    pub fn new(name: impl Into<String>, convention: Convention, rows: Vec<DhRow>) -> Self {
        let mut rows = rows;
        for (i, r) in rows.iter_mut().enumerate() {
            if r.name.is_empty() {
                r.name = format!("q{}", i + 1);
            }
        }
        DhTable {
            name: name.into(),
            convention,
            rows,
            base: Transform::IDENTITY,
            tool: None,
        }
    }

    /// `T_{i−1,i}` for row `i` at joint value `q`, by the textbook matrix
    /// (independent of [`Model`]; used as the reference evaluator).
    ///
    /// # Errors
    /// [`FkError::UnknownJoint`] when the table has no row `i`.
    pub fn link_transform(&self, i: usize, q: f64) -> Result<Transform, FkError> {
        let r = self.rows.get(i).ok_or(FkError::UnknownJoint {
            joint: i,
            count: self.rows.len(),
        })?;
        let (theta, d) = match r.joint {
            DhJoint::Revolute => (r.theta + q, r.d),
            DhJoint::Prismatic => (r.theta, r.d + q),
        };
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = r.alpha.sin_cos();
        let a = r.a;
        let m = match self.convention {
            Convention::Standard => [
                [ct, -st * ca, st * sa, a * ct],
                [st, ct * ca, -ct * sa, a * st],
                [0.0, sa, ca, d],
                [0.0, 0.0, 0.0, 1.0],
            ],
            Convention::Modified => [
                [ct, -st, 0.0, a],
                [st * ca, ct * ca, -sa, -d * sa],
                [st * sa, ct * sa, ca, d * ca],
                [0.0, 0.0, 0.0, 1.0],
            ],
        };
        Ok(Transform::new(
            Rotation([
                [m[0][0], m[0][1], m[0][2]],
                [m[1][0], m[1][1], m[1][2]],
                [m[2][0], m[2][1], m[2][2]],
            ]),
            [m[0][3], m[1][3], m[2][3]],
        ))
    }

    /// World poses of frames {0} … {N} (and the tool, if any) by chaining
    /// [`DhTable::link_transform`].
    ///
    /// # Errors
    /// [`FkError::ConfigurationLength`] unless `q` has one value per row,
    /// [`FkError::NonFinite`] for a NaN or infinite value, and
    /// [`FkError::NonFiniteResult`] (naming the row's joint, `q1` … `qN`, or
    /// `tool`) when a pose overflows.
    pub fn forward_kinematics(&self, q: &[f64]) -> Result<Vec<Transform>, FkError> {
        if q.len() != self.rows.len() {
            return Err(FkError::ConfigurationLength {
                expected: self.rows.len(),
                got: q.len(),
            });
        }
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return Err(FkError::NonFinite {
                index: i,
                name: format!("q{}", i + 1),
            });
        }
        let finite = |t: &Transform| {
            t.rotation
                .0
                .iter()
                .flatten()
                .chain(&t.translation)
                .all(|v| v.is_finite())
        };
        let mut t = self.base;
        let mut out = Vec::with_capacity(self.rows.len() + 2);
        out.push(t);
        for (i, &qi) in q.iter().enumerate() {
            t = t * self.link_transform(i, qi)?;
            if !finite(&t) {
                return Err(FkError::NonFiniteResult {
                    joint: format!("q{}", i + 1),
                });
            }
            out.push(t);
        }
        if let Some(tool) = self.tool {
            let end = t * tool;
            if !finite(&end) {
                return Err(FkError::NonFiniteResult {
                    joint: "tool".into(),
                });
            }
            out.push(end);
        }
        Ok(out)
    }

    /// Compiles the table into a [`Model`] with link frames `link0 … linkN`
    /// (the DH frames) and, when there is a tool, frame `tool`.
    ///
    /// # Errors
    /// [`ModelError`] for bad limits or non-finite parameters.
    pub fn to_model(&self) -> Result<Model, ModelError> {
        let has_base = !self.base.is_identity();
        let mut b = ModelBuilder::new(&self.name, if has_base { "world" } else { "link0" });
        b.set_ends_at_last_frame(true);
        b.set_joint_frames(false);
        let mut parent = b.root();
        if has_base {
            let j = JointSpec::new("base", JointType::Fixed, self.base);
            parent = b.add_body(parent, j, "link0")?;
        }
        let z = [0.0, 0.0, 1.0];
        for (i, r) in self.rows.iter().enumerate() {
            if ![r.a, r.alpha, r.d, r.theta].iter().all(|v| v.is_finite()) {
                return Err(ModelError::BadTransform {
                    name: r.name.clone(),
                    what: "DH row",
                });
            }
            let (kind, placement, post) = match (self.convention, r.joint) {
                (Convention::Standard, DhJoint::Revolute) => (
                    JointType::Revolute { axis: z },
                    Transform::IDENTITY,
                    turn_z(r.theta)
                        * Transform::trans_z(r.d)
                        * Transform::trans_x(r.a)
                        * turn_x(r.alpha),
                ),
                (Convention::Standard, DhJoint::Prismatic) => (
                    JointType::Prismatic { axis: z },
                    turn_z(r.theta),
                    Transform::trans_z(r.d) * Transform::trans_x(r.a) * turn_x(r.alpha),
                ),
                (Convention::Modified, DhJoint::Revolute) => (
                    JointType::Revolute { axis: z },
                    turn_x(r.alpha)
                        * Transform::trans_x(r.a)
                        * turn_z(r.theta)
                        * Transform::trans_z(r.d),
                    Transform::IDENTITY,
                ),
                (Convention::Modified, DhJoint::Prismatic) => (
                    JointType::Prismatic { axis: z },
                    turn_x(r.alpha)
                        * Transform::trans_x(r.a)
                        * turn_z(r.theta)
                        * Transform::trans_z(r.d),
                    Transform::IDENTITY,
                ),
            };
            let mut spec = JointSpec::new(&r.name, kind, placement);
            spec.post = post;
            if let Some((lo, hi)) = r.limits {
                spec = spec.with_limits(lo, hi);
            }
            parent = b.add_body(parent, spec, format!("link{}", i + 1))?;
        }
        if let Some(tool) = self.tool {
            b.add_frame("tool", parent, tool)?;
        }
        b.compile()
    }

    /// Parses a DH table file (see the module docs for the format).
    /// `file` labels error messages.
    ///
    /// # Errors
    /// [`DhError`] with line and column for syntax errors, unknown or missing
    /// keys, bad units, non-finite numbers and `lower > upper`.
    #[cfg(feature = "toml-files")]
    pub fn from_toml(text: &str, file: &str) -> Result<DhTable, DhError> {
        DhFile::parse(text, file).map(|f| f.table)
    }
}

#[cfg(feature = "toml-files")]
/// A DH file as read: the table, the angle unit the file was written in
/// and the warnings about its numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct DhFile {
    /// The table, in radians and metres.
    pub table: DhTable,
    /// Whether the file gave its angles in degrees (`angles = "degrees"`),
    /// so that messages about its joint values can use the same unit.
    pub degrees: bool,
    /// Numbers that look like the other angle unit, one per column.
    pub warnings: Vec<DhWarning>,
}

#[cfg(feature = "toml-files")]
/// A suspicious number in a DH file: where, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: warning: {message}")]
#[non_exhaustive]
pub struct DhWarning {
    /// The file (or label) read.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What looks wrong and what to do.
    pub message: String,
}

#[cfg(feature = "toml-files")]
/// A DH length beyond this many metres, with no `lengths` stated, warns
/// that the table may be in millimetres.
const MILLIMETRE_HINT_M: f64 = 20.0;

/// `Rx(α)` of a table's constant α; within 4 ε of a multiple of π/2 it is
/// that multiple's exact turn ([`crate::math::sin_cos_of_constant`]).
fn turn_x(alpha: f64) -> Transform {
    Transform::from_rotation(Rotation::from_rpy(alpha, 0.0, 0.0))
}

/// `Rz(θ)` of a table's constant θ, as [`turn_x`].
fn turn_z(theta: f64) -> Transform {
    Transform::from_rotation(Rotation::from_rpy(0.0, 0.0, theta))
}

#[cfg(feature = "toml-files")]
/// The TOML reader's message, with what to write for a missing column or key.
fn with_fix(message: &str) -> String {
    let fix = match message {
        "missing field `angles`" => "; state the angle unit: angles = \"degrees\" or angles = \"radians\"",
        "missing field `convention`" => {
            "; write convention = \"standard\" (Rz θ·Tz d·Tx a·Rx α) or \"modified\" (Craig: Rx α·Tx a·Rz θ·Tz d)"
        }
        "missing field `a`" | "missing field `alpha`" | "missing field `d`" => {
            "; every [[joint]] row needs alpha, a and d (write 0 for none)"
        }
        _ => "",
    };
    format!("{}{fix}", crate::diagnostic::toml_type_error(message))
}

#[cfg(feature = "toml-files")]
impl DhFile {
    /// Parses a DH table file (see the module docs for the format),
    /// keeping its angle unit and warnings about angle columns whose values
    /// look like the other unit (`alpha = 90` under `angles = "radians"`,
    /// or only small fractional angles under `angles = "degrees"`).
    ///
    /// # Errors
    /// As [`DhTable::from_toml`].
    pub fn parse(text: &str, file: &str) -> Result<DhFile, DhError> {
        let err_at = |offset: usize, message: String| {
            let (line, column, source_line) = line_col(text, offset);
            DhError {
                file: file.to_string(),
                line,
                column,
                message,
                source_line,
            }
        };
        if let Some((FileKind::Poe, at)) = file_kind(text) {
            return Err(err_at(
                at,
                "this is a product-of-exponentials file (it has `frame` or `[home]`), not a DH table: read it as a POE file (`--poe` on the command line)".to_string(),
            ));
        }
        let raw: RawTable = toml::from_str(text).map_err(|e| {
            let off = e.span().map(|s| s.start).unwrap_or(0);
            err_at(off, with_fix(e.message().trim()))
        })?;
        let deg = angles_in_degrees(&raw.angles).map_err(|(at, m)| err_at(at, m))?;
        let convention = match Convention::from_name(raw.convention.get_ref()) {
            Some(c) => c,
            None => {
                let other = raw.convention.get_ref();
                return Err(err_at(
                    raw.convention.span().start,
                    format!(
                        "convention = \"{other}\": write \"standard\" (Rz θ·Tz d·Tx a·Rx α) or \"modified\" (Craig: Rx α·Tx a·Rz θ·Tz d)"
                    ),
                ));
            }
        };
        let length_scale = length_unit(raw.lengths.as_ref()).map_err(|(at, m)| err_at(at, m))?;
        let ang = |v: f64| if deg { v.to_radians() } else { v };
        if raw.joint.is_empty() {
            return Err(err_at(0, "the table has no [[joint]] rows".to_string()));
        }
        let mut rows = Vec::with_capacity(raw.joint.len());
        let mut seen: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        // (value as written, offset of its row) of the alpha and theta
        // columns, the revolute limits, and the base and tool rpy.
        let mut angle_values: [Vec<(f64, usize)>; 5] = Default::default();
        for (i, sp) in raw.joint.iter().enumerate() {
            let at = sp.span().start;
            let j = sp.get_ref();
            let joint = match j.r#type.as_deref().unwrap_or("revolute") {
                "revolute" | "R" => DhJoint::Revolute,
                "prismatic" | "P" => DhJoint::Prismatic,
                other => {
                    return Err(err_at(
                        at,
                        format!(
                            "joint {}: type \"{other}\": write \"revolute\" or \"prismatic\"",
                            i + 1
                        ),
                    ))
                }
            };
            let vals = [j.a, j.alpha, j.d, j.theta.unwrap_or(0.0)];
            if let Some(k) = vals.iter().position(|v| !v.is_finite()) {
                let name = ["a", "alpha", "d", "theta"][k];
                return Err(err_at(
                    value_offset(text, sp.span(), name).unwrap_or(at),
                    format!(
                        "joint {}: {name} = {} is not a finite number; give a number",
                        i + 1,
                        vals[k]
                    ),
                ));
            }
            // A length past what composes without overflow is refused at
            // its value, not later by the model without a position.
            for (k, name) in [(0, "a"), (2, "d")] {
                let metres = vals[k] * length_scale;
                if !(metres.abs() <= crate::model::MAX_CONSTANT) {
                    return Err(err_at(
                        value_offset(text, sp.span(), name).unwrap_or(at),
                        format!(
                            "joint {}: {name} = {} is {} m, beyond the {:e} m that compose \
                             without overflow; check the units (lengths = \"metres\" or \
                             \"millimetres\")",
                            i + 1,
                            crate::math::short_number(vals[k]),
                            crate::math::short_number(metres),
                            crate::model::MAX_CONSTANT
                        ),
                    ));
                }
            }
            let conv = |v: f64| match joint {
                DhJoint::Revolute => ang(v),
                DhJoint::Prismatic => v * length_scale,
            };
            let limits = match (&j.lower, &j.upper) {
                (None, None) => None,
                (Some(lo_s), Some(hi_s)) => {
                    let (lo, hi) = (*lo_s.get_ref(), *hi_s.get_ref());
                    for (v, sp) in [(lo, lo_s), (hi, hi_s)] {
                        if !v.is_finite() || !conv(v).is_finite() {
                            return Err(err_at(
                                sp.span().start,
                                format!(
                                    "joint {}: limit {v} is not a finite number; omit lower and upper for a joint without limits",
                                    i + 1
                                ),
                            ));
                        }
                    }
                    if lo > hi {
                        return Err(err_at(
                            hi_s.span().start,
                            format!(
                                "joint {}: lower limit {} is above upper limit {}",
                                i + 1,
                                crate::math::short_number(lo),
                                crate::math::short_number(hi)
                            ),
                        ));
                    }
                    if joint == DhJoint::Revolute {
                        angle_values[2].push((lo, lo_s.span().start));
                        angle_values[2].push((hi, hi_s.span().start));
                    }
                    Some((conv(lo), conv(hi)))
                }
                _ => {
                    return Err(err_at(
                        at,
                        format!("joint {}: give both lower and upper, or neither", i + 1),
                    ))
                }
            };
            let name = match &j.name {
                Some(n) => {
                    if let Some(first) = seen.get(n.get_ref().as_str()) {
                        return Err(err_at(
                            n.span().start,
                            format!(
                                "joint {}: name \"{}\" is already the name of joint {first}; give each joint its own name",
                                i + 1,
                                n.get_ref().escape_debug()
                            ),
                        ));
                    }
                    n.get_ref().clone()
                }
                None => format!("q{}", i + 1),
            };
            if let Some(first) = seen.insert(name.clone(), i + 1) {
                return Err(err_at(
                    at,
                    format!(
                        "joint {}: its default name {name} is already the name of joint {first}; give each joint its own name",
                        i + 1
                    ),
                ));
            }
            // A warning points at the value itself where it is written.
            let key_at = |key: &str| value_offset(text, sp.span(), key).unwrap_or(at);
            if joint == DhJoint::Revolute {
                angle_values[1].push((j.theta.unwrap_or(0.0), key_at("theta")));
            }
            angle_values[0].push((j.alpha, key_at("alpha")));
            rows.push(DhRow {
                name,
                joint,
                a: j.a * length_scale,
                alpha: ang(j.alpha),
                d: j.d * length_scale,
                theta: ang(j.theta.unwrap_or(0.0)),
                limits,
            });
        }
        let to_tf = |o: &Option<toml::Spanned<RawOrigin>>| -> Result<Transform, DhError> {
            let Some(o) = o else {
                return Ok(Transform::IDENTITY);
            };
            let r = o.get_ref();
            let xyz = r.xyz.unwrap_or([0.0; 3]).map(|v| v * length_scale);
            let rpy = r.rpy.unwrap_or([0.0; 3]).map(ang);
            if xyz.iter().chain(&rpy).any(|v| !v.is_finite()) {
                return Err(err_at(
                    o.span().start,
                    "xyz and rpy must be finite".to_string(),
                ));
            }
            Ok(Transform::from_xyz_rpy(xyz, rpy))
        };
        let base = to_tf(&raw.base)?;
        let tool = match &raw.tool {
            None => None,
            Some(_) => Some(to_tf(&raw.tool)?),
        };
        for (k, o) in [(3, &raw.base), (4, &raw.tool)] {
            if let Some(o) = o {
                let rpy = o.get_ref().rpy.unwrap_or([0.0; 3]);
                let at = value_offset(text, o.span(), "rpy").unwrap_or(o.span().start);
                angle_values[k].extend(rpy.map(|v| (v, at)));
            }
        }
        let mut warnings = unit_warnings(
            text,
            file,
            &["alpha", "theta", "limit", "[base] rpy", "[tool] rpy"],
            &angle_values,
            deg,
        );
        // Lengths default to metres: a table written in millimetres without
        // saying so reads as an arm hundreds of metres long.
        if raw.lengths.is_none() {
            let long = raw.joint.iter().find_map(|sp| {
                let j = sp.get_ref();
                [("a", j.a), ("d", j.d)]
                    .into_iter()
                    .find(|(_, v)| v.abs() > MILLIMETRE_HINT_M)
                    .map(|(c, v)| {
                        let at = value_offset(text, sp.span(), c).unwrap_or(sp.span().start);
                        (c, v, at)
                    })
            });
            if let Some((column, v, at)) = long {
                let (line, col, _) = line_col(text, at);
                warnings.push(DhWarning {
                    file: file.to_string(),
                    line,
                    column: col,
                    message: format!(
                        "{column} = {} is read as {} m (no lengths stated): if the table is in millimetres, write lengths = \"millimetres\"; if metres are meant, write lengths = \"metres\"",
                        short_number(v),
                        short_number(v)
                    ),
                });
            }
        }
        Ok(DhFile {
            table: DhTable {
                name: raw.name.unwrap_or_else(|| "robot".to_string()),
                convention,
                rows,
                base,
                tool,
            },
            degrees: deg,
            warnings,
        })
    }
}

#[cfg(feature = "toml-files")]
pub use crate::math::short_number;

#[cfg(feature = "toml-files")]
/// The offset of the value of `key = value` within `span` of `text` (a
/// `[[joint]]` table's lines), for messages about one field of a row.
pub(crate) fn value_offset(text: &str, span: std::ops::Range<usize>, key: &str) -> Option<usize> {
    let body = text.get(span.clone())?;
    let mut at = span.start;
    for line in body.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix(key) {
            let rest_trim = rest.trim_start();
            if let Some(value) = rest_trim.strip_prefix('=') {
                let lead = line.len() - value.trim_start().len();
                return Some(at + lead);
            }
        }
        at += line.len();
    }
    None
}

#[cfg(feature = "toml-files")]
/// The warnings of [`unit_mismatch`] for each angle column of a DH or POE
/// file: `values[k]` holds column `names[k]`'s values as written, each
/// with the offset the warning points at.
pub(crate) fn unit_warnings(
    text: &str,
    file: &str,
    names: &[&str],
    values: &[Vec<(f64, usize)>],
    degrees: bool,
) -> Vec<DhWarning> {
    names
        .iter()
        .zip(values)
        .filter_map(|(column, values)| {
            let (message, at) = unit_mismatch(column, values, degrees)?;
            let (line, col, _) = line_col(text, at);
            Some(DhWarning {
                file: file.to_string(),
                line,
                column: col,
                message,
            })
        })
        .collect()
}

#[cfg(feature = "toml-files")]
/// Whether an angle column reads like the other unit: under radians, a
/// value beyond 2π (α = 90 is 5156.6°); under degrees, every non-zero value
/// small and fractional (α = 1.5708 is π/2 in radians). The message names
/// the column and the first such row.
fn unit_mismatch(column: &str, values: &[(f64, usize)], degrees: bool) -> Option<(String, usize)> {
    use std::f64::consts::TAU;
    if degrees {
        let nonzero: Vec<&(f64, usize)> = values.iter().filter(|(v, _)| *v != 0.0).collect();
        let small = |v: f64| v.abs() <= TAU && (v - v.round()).abs() > 1e-9;
        let first = nonzero.first()?;
        if nonzero.iter().all(|(v, _)| small(*v)) {
            return Some((
                format!(
                    "every non-zero {column} is a small fraction ({column} = {}) under angles = \"degrees\": if the table is in radians, write angles = \"radians\"",
                    first.0
                ),
                first.1,
            ));
        }
        None
    } else {
        let (v, at) = values.iter().find(|(v, _)| v.abs() > TAU + 1e-9)?;
        // Beyond 10⁶ rad no unit makes it an angle of a real joint.
        let said = if v.abs() > 1e6 {
            format!(
                "{column} = {} under angles = \"radians\" is over 10⁵ turns, in radians or degrees: \
                 check the value",
                short_number(*v)
            )
        } else {
            format!(
                "{column} = {} under angles = \"radians\" is {:.1}°: if the table is in degrees, write angles = \"degrees\"",
                short_number(*v),
                v.to_degrees()
            )
        };
        Some((said, *at))
    }
}

#[cfg(feature = "toml-files")]
/// Whether a DH or POE file's `angles` says degrees (`None` when the
/// file is not TOML or states no valid unit).
pub fn stated_degrees(text: &str) -> Option<bool> {
    #[derive(Deserialize)]
    struct Angles {
        angles: Option<toml::Spanned<String>>,
    }
    let a: Angles = toml::from_str(text).ok()?;
    angles_in_degrees(&a.angles?).ok()
}

/// What a TOML robot file describes, told by its keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FileKind {
    /// A DH table: it has `convention`.
    Dh,
    /// A product of exponentials: it has `frame` or `[home]`.
    Poe,
}

#[cfg(feature = "toml-files")]
/// Which kind of robot file `text` is, and the byte offset of the key that
/// tells (`None` when it is not TOML or has neither kind's keys).
pub fn file_kind(text: &str) -> Option<(FileKind, usize)> {
    #[derive(Deserialize)]
    struct Keys {
        convention: Option<toml::Spanned<toml::Value>>,
        frame: Option<toml::Spanned<toml::Value>>,
        home: Option<toml::Spanned<toml::Value>>,
    }
    let keys: Keys = toml::from_str(text).ok()?;
    match (keys.convention, keys.frame.or(keys.home)) {
        (Some(c), None) => Some((FileKind::Dh, c.span().start)),
        (None, Some(p)) => Some((FileKind::Poe, p.span().start)),
        _ => None,
    }
}

impl DhTable {
    /// The table as a DH file that [`DhTable::from_toml`] reads back exactly
    /// (radians, metres, full precision).
    pub fn to_toml(&self) -> String {
        self.to_toml_with(false, &|v| v)
    }

    /// The table as a DH file with its angles (alpha, theta, revolute
    /// limits, base and tool rpy) in degrees when `degrees`, as a table
    /// written in degrees is best given back, and every number passed
    /// through `number` before it is written (to shorten `89.99999999999999`,
    /// say). In degrees, read back, its FK equals this table's to rounding
    /// (≈ 1e-15), not bit for bit.
    pub fn to_toml_with(&self, degrees: bool, number: &dyn Fn(f64) -> f64) -> String {
        let ang = |v: f64| number(if degrees { v.to_degrees() } else { v });
        let mut s = String::new();
        s.push_str(&format!("name = {}\n", toml_str(&self.name)));
        s.push_str(&format!("convention = \"{}\"\n", self.convention.as_str()));
        s.push_str(if degrees {
            "angles = \"degrees\"\nlengths = \"metres\"\n"
        } else {
            "angles = \"radians\"\nlengths = \"metres\"\n"
        });
        let origin = |s: &mut String, title: &str, t: &Transform| {
            let rpy = t.rotation.to_rpy().map(ang);
            let p = t.translation.map(number);
            s.push_str(&format!(
                "\n[{title}]\nxyz = [{:?}, {:?}, {:?}]\nrpy = [{:?}, {:?}, {:?}]\n",
                p[0], p[1], p[2], rpy[0], rpy[1], rpy[2]
            ));
        };
        if !self.base.is_identity() {
            origin(&mut s, "base", &self.base);
        }
        if let Some(t) = &self.tool {
            origin(&mut s, "tool", t);
        }
        for r in &self.rows {
            s.push_str("\n[[joint]]\n");
            s.push_str(&format!("name = {}\n", toml_str(&r.name)));
            if r.joint == DhJoint::Prismatic {
                s.push_str("type = \"prismatic\"\n");
            }
            s.push_str(&format!(
                "alpha = {:?}\na = {:?}\nd = {:?}\ntheta = {:?}\n",
                ang(r.alpha),
                number(r.a),
                number(r.d),
                ang(r.theta)
            ));
            if let Some((lo, hi)) = r.limits {
                let (lo, hi) = match r.joint {
                    DhJoint::Revolute => (ang(lo), ang(hi)),
                    DhJoint::Prismatic => (number(lo), number(hi)),
                };
                s.push_str(&format!("lower = {lo:?}\nupper = {hi:?}\n"));
            }
        }
        s
    }

    /// The joint types as letters, e.g. `RRPRRR`.
    pub fn joint_letters(&self) -> String {
        self.rows
            .iter()
            .map(|r| {
                if r.joint == DhJoint::Revolute {
                    'R'
                } else {
                    'P'
                }
            })
            .collect()
    }
}

#[cfg(feature = "toml-files")]
/// `s` as a TOML basic string: quotes, backslashes and every control
/// character (newlines, NUL) escaped, so no name can end a string or a
/// comment.
pub(crate) fn toml_string(s: &str) -> String {
    toml_str(s)
}

fn toml_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if c.is_control() => o.push_str(&format!("\\u{:04X}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

#[cfg(feature = "toml-files")]
/// `angles = "degrees" | "radians"` of a table file: whether angles are in
/// degrees, or the offset and message of the error.
pub(crate) fn angles_in_degrees(v: &toml::Spanned<String>) -> Result<bool, (usize, String)> {
    match v.get_ref().as_str() {
        "degrees" | "deg" => Ok(true),
        "radians" | "rad" => Ok(false),
        other => Err((
            v.span().start,
            format!("angles = \"{other}\": write \"degrees\" or \"radians\""),
        )),
    }
}

#[cfg(feature = "toml-files")]
/// `lengths = "metres" | "millimetres"` (optional, metres by default): the
/// factor to metres, or the offset and message of the error.
pub(crate) fn length_unit(v: Option<&toml::Spanned<String>>) -> Result<f64, (usize, String)> {
    match v.map(|s| (s.get_ref().as_str(), s.span().start)) {
        None | Some(("metres" | "meters" | "m", _)) => Ok(1.0),
        Some(("millimetres" | "millimeters" | "mm", _)) => Ok(1e-3),
        Some((other, at)) => Err((
            at,
            format!("lengths = \"{other}\": write \"metres\" or \"millimetres\""),
        )),
    }
}

#[cfg(feature = "toml-files")]
/// 1-based line and column (in characters) of a byte offset, and that line.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize, String) {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary_compat(offset)];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let column = before[start..].chars().count() + 1;
    let end = text[start..]
        .find('\n')
        .map(|i| start + i)
        .unwrap_or(text.len());
    (
        line,
        column,
        text[start..end].trim_end_matches('\r').to_string(),
    )
}

#[cfg(feature = "toml-files")]
trait FloorCharBoundary {
    fn floor_char_boundary_compat(&self, i: usize) -> usize;
}
#[cfg(feature = "toml-files")]
impl FloorCharBoundary for str {
    fn floor_char_boundary_compat(&self, mut i: usize) -> usize {
        while i > 0 && !self.is_char_boundary(i) {
            i -= 1;
        }
        i
    }
}

#[cfg(feature = "toml-files")]
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable {
    name: Option<String>,
    convention: toml::Spanned<String>,
    angles: toml::Spanned<String>,
    lengths: Option<toml::Spanned<String>>,
    base: Option<toml::Spanned<RawOrigin>>,
    tool: Option<toml::Spanned<RawOrigin>>,
    #[serde(default)]
    joint: Vec<toml::Spanned<RawJoint>>,
}

#[cfg(feature = "toml-files")]
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOrigin {
    xyz: Option<[f64; 3]>,
    rpy: Option<[f64; 3]>,
}

#[cfg(feature = "toml-files")]
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: Option<toml::Spanned<String>>,
    r#type: Option<String>,
    a: f64,
    alpha: f64,
    d: f64,
    theta: Option<f64>,
    lower: Option<toml::Spanned<f64>>,
    upper: Option<toml::Spanned<f64>>,
}

/// Prints the table as a box-drawn grid, like Robotics Toolbox's `print(robot)`:
/// angles in degrees, lengths in metres, joint variables as `q1`, `q2`, ….
impl fmt::Display for DhTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.rows.len();
        writeln!(
            f,
            "{}: {} joints ({}), {} DH",
            printable(&self.name),
            n,
            self.joint_letters(),
            self.convention.as_str()
        )?;
        let num = |v: f64| people_number(v, 6);
        let deg = |v: f64| people_degrees(v);
        let var = |r: &DhRow, base: f64, is_var: bool, angle: bool| -> String {
            if !is_var {
                return if angle { deg(base) } else { num(base) };
            }
            let q = &printable(&r.name);
            let shown = if angle { deg(base) } else { num(base) };
            // Spaced, so that a name ending in a digit does not run into
            // the offset ("joint7 - 45.0°", not "joint7-45.0°").
            if shown == "0" || shown == "0.0°" {
                q.clone()
            } else if let Some(magnitude) = shown.strip_prefix('-') {
                format!("{q} - {magnitude}")
            } else {
                format!("{q} + {shown}")
            }
        };
        let header: Vec<&str> = match self.convention {
            Convention::Standard => vec!["θⱼ", "dⱼ", "aⱼ", "⍺ⱼ", "q⁻", "q⁺"],
            Convention::Modified => vec!["aⱼ₋₁", "⍺ⱼ₋₁", "θⱼ", "dⱼ", "q⁻", "q⁺"],
        };
        let mut table: Vec<Vec<String>> = Vec::new();
        for r in &self.rows {
            let rev = r.joint == DhJoint::Revolute;
            let theta = var(r, r.theta, rev, true);
            let d = var(r, r.d, !rev, false);
            let lim = |v: Option<f64>| match v {
                None => "-".to_string(),
                Some(x) if rev => deg(x),
                Some(x) => num(x),
            };
            let lo = lim(r.limits.map(|l| l.0));
            let hi = lim(r.limits.map(|l| l.1));
            table.push(match self.convention {
                Convention::Standard => vec![theta, d, num(r.a), deg(r.alpha), lo, hi],
                Convention::Modified => vec![num(r.a), deg(r.alpha), theta, d, lo, hi],
            });
        }
        let width: Vec<usize> = (0..header.len())
            .map(|c| {
                table
                    .iter()
                    .map(|row| row[c].chars().count())
                    .chain([header[c].chars().count()])
                    .max()
                    .unwrap_or(1)
            })
            .collect();
        let line = |f: &mut fmt::Formatter<'_>, l: &str, m: &str, r: &str| -> fmt::Result {
            let segs: Vec<String> = width.iter().map(|w| "─".repeat(w + 2)).collect();
            writeln!(f, "{l}{}{r}", segs.join(m))
        };
        let row = |f: &mut fmt::Formatter<'_>, cells: &[String]| -> fmt::Result {
            let mut s = String::from("│");
            for (c, w) in cells.iter().zip(&width) {
                let pad = w - c.chars().count();
                s.push_str(&format!(" {}{c} │", " ".repeat(pad)));
            }
            writeln!(f, "{s}")
        };
        line(f, "┌", "┬", "┐")?;
        row(f, &header.iter().map(|s| s.to_string()).collect::<Vec<_>>())?;
        line(f, "├", "┼", "┤")?;
        for r in &table {
            row(f, r)?;
        }
        line(f, "└", "┴", "┘")?;
        let show = |f: &mut fmt::Formatter<'_>, title: &str, t: &Transform| -> fmt::Result {
            let [x, y, z] = t.translation;
            let [r, p, yw] = t.rotation.to_rpy();
            writeln!(
                f,
                "{title} = xyz ({}, {}, {}) m, rpy ({}, {}, {})",
                num(x),
                num(y),
                num(z),
                deg(r),
                deg(p),
                deg(yw)
            )
        };
        if !self.base.is_identity() {
            show(f, "base", &self.base)?;
        }
        if let Some(t) = &self.tool {
            show(f, "tool", t)?;
        }
        Ok(())
    }
}

/// `s` with control characters written as escapes (`\n`), for text output.
fn printable(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// A number for people: at most `decimals` decimals, trailing zeros
/// dropped, no negative zero (`0.39224999999999993` → `0.39225`,
/// `-4.9e-12` → `0`); scientific notation from 10⁶ on.
pub fn people_number(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() >= 1e6 {
        return format!("{v:.6e}");
    }
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

/// An error or residual for people: `0`, fixed decimals from 10⁻³ to 10⁶
/// (`1.528`, never `1.528e0`), scientific with 4 digits below (`3.331e-16`).
pub fn people_error(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() {
        format!("{v}")
    } else if (1e-3..1e6).contains(&a) {
        people_number(v, 6)
    } else {
        format!("{v:.3e}")
    }
}

/// An angle given in radians, for people, in degrees with one decimal
/// (`-0.0°` never appears); an angle too large for degrees stays in radians.
pub fn people_degrees(radians: f64) -> String {
    let d = radians.to_degrees();
    if !d.is_finite() || d.abs() >= 1e6 {
        return format!("{} rad", people_number(radians, 6));
    }
    let s = format!("{d:.1}");
    if s == "-0.0" {
        "0.0°".to_string()
    } else {
        format!("{s}°")
    }
}

#[cfg(all(test, feature = "toml-files"))]
mod tests {
    use super::*;

    const PUMA: &str = r#"
name = "puma"
convention = "modified"
angles = "degrees"

[[joint]]
alpha = 0
a = 0
d = 0
lower = -160
upper = 160

[[joint]]
alpha = -90
a = 0
d = 0
"#;

    #[test]
    fn a_row_value_that_is_not_finite_is_named_at_its_place_and_huge_ones_print_short() {
        let text = "convention = \"standard\"\nangles = \"radians\"\n[[joint]]\na = 0.1\nalpha = nan\nd = 0\n";
        let e = DhFile::parse(text, "n.toml").unwrap_err();
        assert_eq!((e.line, e.column), (5, 9), "{e}");
        assert!(
            e.message.contains("alpha = NaN is not a finite number"),
            "{e}"
        );
        let text = "convention = \"standard\"\nangles = \"radians\"\n[[joint]]\na = 1e18\nalpha = 0\nd = 0\n";
        let w = DhFile::parse(text, "b.toml").unwrap().warnings;
        assert!(
            w[0].message.starts_with("a = 1e18 is read as 1e18 m"),
            "{}",
            w[0].message
        );
    }

    #[test]
    fn convention_aliases_are_the_names_people_use() {
        for (name, want) in [
            ("standard", Convention::Standard),
            ("dh", Convention::Standard),
            ("sdh", Convention::Standard),
            ("modified", Convention::Modified),
            ("mdh", Convention::Modified),
            ("craig", Convention::Modified),
        ] {
            let text = format!(
                "convention = \"{name}\"\nangles = \"radians\"\n[[joint]]\na = 0.1\nalpha = 0\nd = 0\n"
            );
            assert_eq!(
                DhFile::parse(&text, "c.toml").unwrap().table.convention,
                want,
                "{name}"
            );
        }
        let text =
            "convention = \"dhx\"\nangles = \"radians\"\n[[joint]]\na = 0.1\nalpha = 0\nd = 0\n";
        let e = DhFile::parse(text, "c.toml").unwrap_err().to_string();
        assert!(e.contains("write \"standard\""), "{e}");
    }

    #[test]
    fn parses_degrees_and_limits() {
        let t = DhTable::from_toml(PUMA, "p.toml").unwrap();
        assert_eq!(t.rows.len(), 2);
        assert!((t.rows[1].alpha + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        let (lo, hi) = t.rows[0].limits.unwrap();
        assert!(
            (lo + 160f64.to_radians()).abs() < 1e-15 && (hi - 160f64.to_radians()).abs() < 1e-15
        );
        assert_eq!(t.rows[0].name, "q1");
    }

    #[test]
    fn errors_carry_line_and_column() {
        let bad = PUMA.replace("alpha = -90", "alpha = -90\nalfa = 3");
        let e = DhTable::from_toml(&bad, "p.toml").unwrap_err();
        assert_eq!(e.line, 15, "{e}");
        assert!(e.message.contains("alfa"), "{e}");
        assert!(
            e.to_string()
                .starts_with("p.toml:15:1: error: unknown field `alfa`"),
            "{e}"
        );

        let e = DhTable::from_toml(
            &PUMA.replace("angles = \"degrees\"", "angles = \"grad\""),
            "p",
        )
        .unwrap_err();
        assert_eq!(e.line, 4);
        assert!(e.message.contains("degrees"), "{e}");

        let e = DhTable::from_toml(&PUMA.replace("angles = \"degrees\"\n", ""), "p").unwrap_err();
        assert!(e.message.contains("angles"), "{e}");

        let e = DhTable::from_toml(&PUMA.replace("upper = 160", "upper = -170"), "p").unwrap_err();
        assert!(e.message.contains("above upper"), "{e}");
        assert_eq!((e.line, e.column), (11, 9), "{e}");
        assert_eq!(e.source_line, "upper = -170");

        let e = DhTable::from_toml(&PUMA.replace("d = 0\nlower", "lower"), "p").unwrap_err();
        assert!(e.message.contains("missing field `d`"), "{e}");
    }

    #[test]
    fn toml_round_trip_is_exact() {
        let mut t = DhTable::from_toml(PUMA, "p").unwrap();
        t.tool = Some(Transform::from_xyz_rpy([0.0, 0.0, 0.1], [0.1, 0.2, 0.3]));
        t.rows[1].joint = DhJoint::Prismatic;
        t.rows[1].limits = Some((0.1, 0.5));
        let back = DhTable::from_toml(&t.to_toml(), "x").unwrap();
        assert_eq!(back.rows, t.rows);
        assert!(back.tool.unwrap().max_abs_diff(&t.tool.unwrap()) < 1e-15);
    }

    #[test]
    fn display_shows_every_row() {
        let t = DhTable::from_toml(PUMA, "p").unwrap();
        let s = t.to_string();
        assert!(s.contains("modified DH"));
        assert!(s.contains("-90.0°"));
        assert!(s.contains("-160.0°"));
        assert_eq!(s.lines().filter(|l| l.starts_with('│')).count(), 3);
    }

    #[test]
    fn infinite_limits_are_errors_with_their_position() {
        let e = DhTable::from_toml(
            &PUMA.replace("lower = -160\nupper = 160", "lower = inf\nupper = inf"),
            "p",
        )
        .unwrap_err();
        assert!(e.message.contains("not a finite number"), "{e}");
        assert_eq!((e.line, e.column), (10, 9), "{e}");
        // Finite in degrees, still finite in radians: accepted.
        let t = DhTable::from_toml(
            &PUMA.replace("lower = -160\nupper = 160", "lower = -1e308\nupper = 1e308"),
            "p",
        )
        .unwrap();
        assert!(t.rows[0].limits.unwrap().1.is_finite());
    }

    #[test]
    fn duplicate_joint_name_carries_line_and_column() {
        let text = PUMA
            .replace("d = 0\nlower", "d = 0\nname = \"elbow\"\nlower")
            .replace("alpha = -90", "name = \"elbow\"\nalpha = -90");
        let e = DhTable::from_toml(&text, "p.toml").unwrap_err();
        assert!(e.message.contains("already the name of joint 1"), "{e}");
        assert_eq!((e.line, e.column), (15, 8), "{e}");
        // A given name equal to another row's default name.
        let text = PUMA.replace("alpha = -90", "name = \"q1\"\nalpha = -90");
        let e = DhTable::from_toml(&text, "p.toml").unwrap_err();
        assert!(e.message.contains("joint 2"), "{e}");
    }

    #[test]
    fn angle_columns_in_the_other_unit_warn() {
        let radians = PUMA.replace("angles = \"degrees\"", "angles = \"radians\"");
        let radians = radians.replace("lower = -160\nupper = 160\n", "");
        let f = DhFile::parse(&radians, "p.toml").unwrap();
        assert!(!f.degrees);
        assert_eq!(f.warnings.len(), 1, "{:?}", f.warnings);
        let w = f.warnings[0].to_string();
        assert!(
            w.starts_with(
                "p.toml:12:9: warning: alpha = -90 under angles = \"radians\" is -5156.6°"
            ),
            "{w}"
        );
        let degrees = PUMA.replace("alpha = -90", "alpha = -1.5708");
        let f = DhFile::parse(&degrees, "p.toml").unwrap();
        assert!(f.degrees);
        assert_eq!(f.warnings.len(), 1, "{:?}", f.warnings);
        assert!(f.warnings[0].message.contains("angles = \"radians\""));
        // The file as it is: no warning.
        assert!(DhFile::parse(PUMA, "p").unwrap().warnings.is_empty());
    }

    #[test]
    fn a_poe_file_is_named_as_such() {
        let poe = "frame = \"space\"\nangles = \"radians\"\n[home]\nxyz = [0, 0, 1]\n[[joint]]\nscrew = [0, 0, 1, 0, 0, 0]\n";
        let e = DhTable::from_toml(poe, "mr.toml").unwrap_err();
        assert!(e.message.contains("product-of-exponentials file"), "{e}");
        assert_eq!((e.line, e.column), (1, 9), "{e}");
        assert_eq!(file_kind(poe).map(|k| k.0), Some(FileKind::Poe));
        assert_eq!(file_kind(PUMA).map(|k| k.0), Some(FileKind::Dh));
    }

    #[test]
    fn names_with_newlines_cannot_escape_the_toml_string() {
        let mut t = DhTable::from_toml(PUMA, "p").unwrap();
        t.name = "x\"\n[[joint]]\n# \u{0}".into();
        t.rows[0].name = "a\nb".into();
        let back = DhTable::from_toml(&t.to_toml(), "x").unwrap();
        assert_eq!(back.name, t.name);
        assert_eq!(back.rows.len(), 2);
        assert_eq!(back.rows[0].name, "a\nb");
    }

    #[test]
    fn numbers_for_people_have_no_float_noise() {
        assert_eq!(people_number(0.39224999999999993, 6), "0.39225");
        assert_eq!(people_number(-4.9e-12, 6), "0");
        assert_eq!(people_number(-0.0, 6), "0");
        assert_eq!(people_number(1.528, 6), "1.528");
        assert_eq!(people_degrees(-1e-12), "0.0°");
        assert_eq!(people_error(1.528), "1.528");
        assert_eq!(people_error(0.0), "0");
        assert_eq!(people_error(3.3306690738754696e-16), "3.331e-16");
        assert_eq!(people_degrees(-std::f64::consts::FRAC_PI_2), "-90.0°");
        let mut t = DhTable::from_toml(PUMA, "p").unwrap();
        t.rows[0].theta = -4.9e-12;
        t.rows[1].a = 0.39224999999999993;
        let s = t.to_string();
        assert!(!s.contains("-0") && s.contains("0.39225"), "{s}");
    }
}
