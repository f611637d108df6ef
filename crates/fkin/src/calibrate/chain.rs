//! The kinematic model being calibrated: a base transform, one link per
//! joint and a tool transform, with the parameters each one exposes.
//!
//! Two kinds of link:
//! - a **joint frame** (POE): `X_i = G_i · J_i(q_i + o_i) · G_i⁻¹`, where
//!   `J_i` is the motion about (revolute, helical) or along (prismatic) the
//!   z axis of the frame `G_i` whose z axis is the joint's screw axis and
//!   whose origin is a point on it. This is the product of exponentials
//!   `e^[S_i] q_i` written through the frame of its axis. The minimal update
//!   of a revolute screw is `G_i ← G_i · exp(ξ)` with `ξ` = rotation about
//!   the frame's x and y (the unit axis moves on its tangent sphere: 2
//!   parameters) and translation along x and y (the point moves
//!   perpendicular to the axis: 2 parameters); a prismatic direction takes
//!   the two rotations only. Rotations about and shifts along the axis do not
//!   change the screw and are not parameters.
//! - a **DH row**: a product of elementary motions (`Rz θ · Tz d · Tx a ·
//!   Rx α` standard, `Rx α · Tx a · Rz θ · Tz d` modified), with Hayati's
//!   extra `Ry β` for nearly parallel consecutive axes, where `d` is then
//!   held at its nominal value.
//!
//! Base: `B ← exp(ξ) · B` (in the measurement frame); tool: `E ← E ·
//! exp(ξ)` (in the flange frame). The derivative of the end pose with
//! respect to every parameter is the spatial twist it causes, derived in
//! closed form (checked against finite differences in the tests).

use crate::dh::{Convention, DhJoint, DhRow, DhTable};
use crate::math::{self, exp_se3, Rotation, Transform, Twist, Vec3};
use crate::poe::PoeChain;

/// Whether a parameter is a length (metres) or an angle (radians).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// Metres.
    Length,
    /// Radians.
    Angle,
}

/// What part of the robot a parameter belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParamGroup {
    /// The base transform (measurement frame to robot base).
    Base,
    /// The tool transform (flange to measured point and orientation).
    Tool,
    /// The geometry of joint `i` (0-based): its screw axis or DH row.
    Joint(usize),
    /// The zero offset of joint `i` (0-based).
    Offset(usize),
}

/// One identification parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Name shown in reports, e.g. `base z`, `d1`, `shoulder axis tilt x`.
    pub name: String,
    /// Unit.
    pub kind: ParamKind,
    /// Where it belongs.
    pub group: ParamGroup,
}

/// The parameterisation of a calibration model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// Product of exponentials: screw axes, home pose, joint offsets.
    Poe,
    /// DH rows with Hayati's β for nearly parallel consecutive axes.
    Hayati,
    /// Plain DH rows (for comparison: ill-conditioned at parallel axes).
    Dh,
}

impl ModelKind {
    /// `poe`, `mdh-hayati` or `dh`.
    pub fn as_str(&self) -> &'static str {
        match self {
            ModelKind::Poe => "poe",
            ModelKind::Hayati => "mdh-hayati",
            ModelKind::Dh => "dh",
        }
    }
}

/// Consecutive joint axes within this angle of parallel (radians; 5°) take
/// Hayati's β in place of `d` in the `mdh-hayati` model.
pub const HAYATI_PARALLEL: f64 = 5.0 * std::f64::consts::PI / 180.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Gen {
    Rx,
    Ry,
    Rz,
    Tx,
    Ty,
    Tz,
}

impl Gen {
    fn twist(self) -> Twist {
        let mut s = [0.0; 6];
        let k = match self {
            Gen::Rx => 0,
            Gen::Ry => 1,
            Gen::Rz => 2,
            Gen::Tx => 3,
            Gen::Ty => 4,
            Gen::Tz => 5,
        };
        s[k] = 1.0;
        Twist::from_wv(s)
    }

    fn motion(self, v: f64) -> Transform {
        match self {
            Gen::Rx => Transform::rot_x(v),
            Gen::Ry => Transform::rot_y(v),
            Gen::Rz => Transform::rot_z(v),
            Gen::Tx => Transform::trans_x(v),
            Gen::Ty => Transform::trans_y(v),
            Gen::Tz => Transform::trans_z(v),
        }
    }

    fn kind(self) -> ParamKind {
        match self {
            Gen::Rx | Gen::Ry | Gen::Rz => ParamKind::Angle,
            _ => ParamKind::Length,
        }
    }
}

/// An elementary motion of a DH row; `param` is its parameter index, if
/// identified; the joint's own motion adds `q` to `value`.
#[derive(Clone, Debug, PartialEq)]
struct Op {
    gen: Gen,
    value: f64,
    param: Option<usize>,
}

#[derive(Clone, Debug, PartialEq)]
enum Link {
    Screw {
        g: Transform,
        prismatic: bool,
        pitch: f64,
        offset: f64,
        /// First of the 4 (revolute, helical) or 2 (prismatic) parameters.
        first: usize,
        offset_param: usize,
    },
    Row {
        ops: Vec<Op>,
        /// Index into `ops` of the joint's motion.
        joint: usize,
        /// The table's row, for reports and DH output.
        convention: Convention,
    },
}

/// A robot model to calibrate, with its current parameter values.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Robot name.
    pub name: String,
    /// The parameterisation.
    pub kind: ModelKind,
    base: Transform,
    links: Vec<Link>,
    tool: Transform,
    params: Vec<Param>,
    /// Joint names, one per joint (q order).
    pub joint_names: Vec<String>,
    /// Joint limits (finite; ±π or ±1 m where the source has none).
    pub limits: Vec<(f64, f64)>,
    prismatic: Vec<bool>,
}

const SE3_NAMES: [&str; 6] = ["rx", "ry", "rz", "x", "y", "z"];

fn se3_kind(k: usize) -> ParamKind {
    if k < 3 {
        ParamKind::Angle
    } else {
        ParamKind::Length
    }
}

/// A frame whose z axis is `z` (unit) and origin `p`.
fn frame_on_axis(z: Vec3, p: Vec3) -> Transform {
    // The base axis least aligned with z, projected out.
    let a = if z[0].abs() <= z[1].abs() && z[0].abs() <= z[2].abs() {
        [1.0, 0.0, 0.0]
    } else if z[1].abs() <= z[2].abs() {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let x =
        math::normalize(math::sub(a, math::scale(z, math::dot(a, z)))).unwrap_or([1.0, 0.0, 0.0]);
    let y = math::cross(z, x);
    Transform::new(
        Rotation([[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]),
        p,
    )
}

fn se3_params(params: &mut Vec<Param>, prefix: &str, group: ParamGroup) {
    for (k, n) in SE3_NAMES.iter().enumerate() {
        params.push(Param {
            name: format!("{prefix} {n}"),
            kind: se3_kind(k),
            group,
        });
    }
}

fn finite_limits(l: Option<(f64, f64)>, prismatic: bool) -> (f64, f64) {
    match l {
        Some((lo, hi)) if lo.is_finite() && hi.is_finite() && lo < hi => (lo, hi),
        _ if prismatic => (-1.0, 1.0),
        _ => (-std::f64::consts::PI, std::f64::consts::PI),
    }
}

/// Why a chain cannot be calibrated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChainError {
    /// A screw that is not a unit joint screw.
    #[error("joint {} ('{joint}') cannot be calibrated: {reason}", .index + 1)]
    Joint {
        /// 0-based joint index.
        index: usize,
        /// Joint name.
        joint: String,
        /// Why, and what to do.
        reason: String,
    },
    /// The chain has no joints.
    #[error("the robot has no joints to calibrate")]
    NoJoints,
}

/// 1 + the joint number, for names.
fn jname(names: &[String], i: usize) -> String {
    names
        .get(i)
        .filter(|n| !n.is_empty())
        .cloned()
        .unwrap_or_else(|| format!("q{}", i + 1))
}

impl Chain {
    /// A product-of-exponentials model of `chain`: per joint its screw (4
    /// parameters for a revolute or helical joint, 2 for a prismatic one,
    /// the pitch held) and zero offset, then the home pose `M` as the tool,
    /// and the base.
    ///
    /// # Errors
    /// [`ChainError::Joint`] for a screw that is neither a unit rotation
    /// axis nor a unit direction (it scales its variable, as a mimic or
    /// gear joint does, and has no joint frame).
    pub fn poe(chain: &PoeChain) -> Result<Chain, ChainError> {
        let n = chain.space.len();
        if n == 0 {
            return Err(ChainError::NoJoints);
        }
        let mut params = Vec::new();
        let mut links = Vec::with_capacity(n);
        let mut prismatic = Vec::with_capacity(n);
        let mut limits = Vec::with_capacity(n);
        let names: Vec<String> = (0..n).map(|i| jname(&chain.joint_names, i)).collect();
        for (i, s) in chain.space.iter().enumerate() {
            let wn = math::norm(s.angular);
            let vn = math::norm(s.linear);
            let bad = |reason: &str| ChainError::Joint {
                index: i,
                joint: names[i].clone(),
                reason: reason.to_string(),
            };
            let (g, pris, pitch) = if wn > 1e-9 {
                if (wn - 1.0).abs() > 1e-6 {
                    return Err(bad(
                        "its screw's rotation axis is not of unit length (a scaled or mimic joint); \
                         calibrate the joint that drives it",
                    ));
                }
                let w = math::scale(s.angular, 1.0 / wn);
                let pitch = math::dot(w, s.linear);
                (frame_on_axis(w, math::cross(w, s.linear)), false, pitch)
            } else {
                if (vn - 1.0).abs() > 1e-6 {
                    return Err(bad(
                        "its prismatic direction is not of unit length (a scaled or mimic joint); \
                         calibrate the joint that drives it",
                    ));
                }
                (
                    frame_on_axis(math::scale(s.linear, 1.0 / vn), [0.0; 3]),
                    true,
                    0.0,
                )
            };
            let first = params.len();
            let name = &names[i];
            let mut push = |what: &str, kind| {
                params.push(Param {
                    name: format!("{name} {what}"),
                    kind,
                    group: ParamGroup::Joint(i),
                })
            };
            push("axis tilt x", ParamKind::Angle);
            push("axis tilt y", ParamKind::Angle);
            if !pris {
                push("point x", ParamKind::Length);
                push("point y", ParamKind::Length);
            }
            let offset_param = params.len();
            params.push(Param {
                name: format!("{name} zero offset"),
                kind: if pris {
                    ParamKind::Length
                } else {
                    ParamKind::Angle
                },
                group: ParamGroup::Offset(i),
            });
            links.push(Link::Screw {
                g,
                prismatic: pris,
                pitch,
                offset: 0.0,
                first,
                offset_param,
            });
            prismatic.push(pris);
            limits.push(finite_limits(chain.limits.get(i).copied(), pris));
        }
        se3_params(&mut params, "home", ParamGroup::Tool);
        se3_params(&mut params, "base", ParamGroup::Base);
        Ok(Chain {
            name: chain.name.clone(),
            kind: ModelKind::Poe,
            base: Transform::IDENTITY,
            links,
            tool: chain.home,
            params,
            joint_names: names,
            limits,
            prismatic,
        })
    }

    /// A DH model of `table`: base, tool (identity when the table has none),
    /// then per row θ, d, a, α in the table's convention; with `hayati`,
    /// rows whose consecutive axes are within [`HAYATI_PARALLEL`] of
    /// parallel take β (a rotation about y) and hold `d` of a revolute row
    /// at its nominal value.
    ///
    /// # Errors
    /// [`ChainError::NoJoints`] for an empty table.
    pub fn dh(table: &DhTable, hayati: bool) -> Result<Chain, ChainError> {
        let n = table.rows.len();
        if n == 0 {
            return Err(ChainError::NoJoints);
        }
        let mut params = Vec::new();
        se3_params(&mut params, "base", ParamGroup::Base);
        se3_params(&mut params, "tool", ParamGroup::Tool);
        let mut links = Vec::with_capacity(n);
        let names: Vec<String> = (0..n)
            .map(|i| {
                jname(
                    &table
                        .rows
                        .iter()
                        .map(|r| r.name.clone())
                        .collect::<Vec<_>>(),
                    i,
                )
            })
            .collect();
        for (i, r) in table.rows.iter().enumerate() {
            let k = i + 1;
            let pris = r.joint == DhJoint::Prismatic;
            let parallel = r.alpha.sin().abs() < HAYATI_PARALLEL.sin();
            // The row's α relates two joint axes except for the last
            // standard row (its z is the end frame's) and the first
            // modified row (its z_{i-1} is the base's): there the base or
            // tool rotation already plays β's part.
            let between_joints = match table.convention {
                Convention::Standard => i + 1 < n,
                Convention::Modified => i > 0,
            };
            let beta = hayati && parallel && between_joints;
            let op = |params: &mut Vec<Param>, gen: Gen, value: f64, label: &str, free: bool| {
                let param = free.then(|| {
                    params.push(Param {
                        name: format!("{label}{k}"),
                        kind: gen.kind(),
                        group: ParamGroup::Joint(i),
                    });
                    params.len() - 1
                });
                Op { gen, value, param }
            };
            let hold_d = beta && !pris;
            let (ops, joint) = match table.convention {
                Convention::Standard => {
                    let mut ops = vec![
                        op(&mut params, Gen::Rz, r.theta, "θ", true),
                        op(&mut params, Gen::Tz, r.d, "d", !hold_d),
                        op(&mut params, Gen::Tx, r.a, "a", true),
                        op(&mut params, Gen::Rx, r.alpha, "α", true),
                    ];
                    if beta {
                        ops.push(op(&mut params, Gen::Ry, 0.0, "β", true));
                    }
                    (ops, if pris { 1 } else { 0 })
                }
                Convention::Modified => {
                    let mut ops = vec![op(&mut params, Gen::Rx, r.alpha, "α", true)];
                    if beta {
                        ops.push(op(&mut params, Gen::Ry, 0.0, "β", true));
                    }
                    ops.push(op(&mut params, Gen::Tx, r.a, "a", true));
                    ops.push(op(&mut params, Gen::Rz, r.theta, "θ", true));
                    ops.push(op(&mut params, Gen::Tz, r.d, "d", !hold_d));
                    let j = ops.len() - if pris { 1 } else { 2 };
                    (ops, j)
                }
            };
            links.push(Link::Row {
                ops,
                joint,
                convention: table.convention,
            });
        }
        let prismatic: Vec<bool> = table
            .rows
            .iter()
            .map(|r| r.joint == DhJoint::Prismatic)
            .collect();
        Ok(Chain {
            name: table.name.clone(),
            kind: if hayati {
                ModelKind::Hayati
            } else {
                ModelKind::Dh
            },
            base: table.base,
            links,
            tool: table.tool.unwrap_or(Transform::IDENTITY),
            params,
            joint_names: names,
            limits: table
                .rows
                .iter()
                .zip(&prismatic)
                .map(|(r, &p)| finite_limits(r.limits, p))
                .collect(),
            prismatic,
        })
    }

    /// The parameters, in the order of the twists of [`Chain::pose`].
    pub fn params(&self) -> &[Param] {
        &self.params
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Whether joint `i` is prismatic.
    pub fn is_prismatic(&self, i: usize) -> bool {
        self.prismatic.get(i).copied().unwrap_or(false)
    }

    /// The base transform (measurement frame from robot base).
    pub fn base(&self) -> Transform {
        self.base
    }

    /// Replaces the base by `t · base` (an initial registration).
    pub fn premultiply_base(&mut self, t: &Transform) {
        self.base = *t * self.base;
    }

    /// The end pose (tool frame in the measurement frame) at `q`; with
    /// `twists`, also the spatial twist `∂T/∂p_k · T⁻¹` of every parameter.
    /// `q` must have one value per joint (checked by the callers).
    pub fn pose(&self, q: &[f64], mut twists: Option<&mut Vec<Twist>>) -> Transform {
        if let Some(t) = twists.as_deref_mut() {
            t.clear();
            t.resize(self.params.len(), Twist::default());
        }
        let set = |k: usize, tw: Twist, tws: &mut Option<&mut Vec<Twist>>| {
            if let Some(t) = tws.as_deref_mut() {
                t[k] = tw;
            }
        };
        let mut p = self.base;
        for (i, link) in self.links.iter().enumerate() {
            let qi = q.get(i).copied().unwrap_or(0.0);
            match link {
                Link::Screw {
                    g,
                    prismatic,
                    pitch,
                    offset,
                    first,
                    offset_param,
                } => {
                    let a = p * *g;
                    let v = qi + offset;
                    let jm = if *prismatic {
                        Transform::trans_z(v)
                    } else {
                        let mut m = Transform::rot_z(v);
                        m.translation[2] = pitch * v;
                        m
                    };
                    let aj = a * jm;
                    if twists.is_some() {
                        let gens: &[Gen] = if *prismatic {
                            &[Gen::Rx, Gen::Ry]
                        } else {
                            &[Gen::Rx, Gen::Ry, Gen::Tx, Gen::Ty]
                        };
                        for (k, gen) in gens.iter().enumerate() {
                            let e = gen.twist();
                            let (x, y) = (a.act_twist(&e), aj.act_twist(&e));
                            let tw = Twist::new(
                                math::sub(x.angular, y.angular),
                                math::sub(x.linear, y.linear),
                            );
                            set(first + k, tw, &mut twists);
                        }
                        let axis = if *prismatic {
                            Twist::new([0.0; 3], [0.0, 0.0, 1.0])
                        } else {
                            Twist::new([0.0, 0.0, 1.0], [0.0, 0.0, *pitch])
                        };
                        set(*offset_param, a.act_twist(&axis), &mut twists);
                    }
                    p = aj * g.inverse();
                }
                Link::Row { ops, joint, .. } => {
                    for (k, op) in ops.iter().enumerate() {
                        if let Some(idx) = op.param {
                            set(idx, p.act_twist(&op.gen.twist()), &mut twists);
                        }
                        let v = if k == *joint { op.value + qi } else { op.value };
                        p = p * op.gen.motion(v);
                    }
                }
            }
        }
        let t = p * self.tool;
        if twists.is_some() {
            for k in 0..6 {
                let e = Twist::from_wv({
                    let mut s = [0.0; 6];
                    s[k] = 1.0;
                    s
                });
                if let Some(idx) = self.group_index(ParamGroup::Base, k) {
                    set(idx, e, &mut twists);
                }
                if let Some(idx) = self.group_index(ParamGroup::Tool, k) {
                    set(idx, t.act_twist(&e), &mut twists);
                }
            }
        }
        t
    }

    /// Index of the `k`-th parameter of `group`.
    fn group_index(&self, group: ParamGroup, k: usize) -> Option<usize> {
        self.params
            .iter()
            .enumerate()
            .filter(|(_, p)| p.group == group)
            .nth(k)
            .map(|(i, _)| i)
    }

    /// Applies the increment `delta` (one value per parameter, in its unit)
    /// to the current values.
    pub fn apply(&mut self, delta: &[f64]) {
        let d = |k: usize| delta.get(k).copied().unwrap_or(0.0);
        let se3 = |first: usize| {
            Twist::new(
                [d(first), d(first + 1), d(first + 2)],
                [d(first + 3), d(first + 4), d(first + 5)],
            )
        };
        if let Some(b) = self.group_index(ParamGroup::Base, 0) {
            self.base = exp_se3(&se3(b)) * self.base;
        }
        if let Some(t) = self.group_index(ParamGroup::Tool, 0) {
            self.tool = self.tool * exp_se3(&se3(t));
        }
        for link in &mut self.links {
            match link {
                Link::Screw {
                    g,
                    prismatic,
                    offset,
                    first,
                    offset_param,
                    ..
                } => {
                    let (lx, ly) = if *prismatic {
                        (0.0, 0.0)
                    } else {
                        (d(*first + 2), d(*first + 3))
                    };
                    let xi = Twist::new([d(*first), d(*first + 1), 0.0], [lx, ly, 0.0]);
                    *g = *g * exp_se3(&xi);
                    *offset += d(*offset_param);
                }
                Link::Row { ops, .. } => {
                    for op in ops {
                        if let Some(k) = op.param {
                            op.value += d(k);
                        }
                    }
                }
            }
        }
    }

    /// The calibrated robot as a product of exponentials in the measurement
    /// frame: joint offsets, base and tool folded in, so that
    /// `PoeChain::fk_space(q)` equals [`Chain::pose`] at the same `q`.
    pub fn to_poe(&self) -> PoeChain {
        let mut space = Vec::with_capacity(self.links.len());
        let mut p = self.base;
        for link in &self.links {
            match link {
                Link::Screw {
                    g,
                    prismatic,
                    pitch,
                    offset,
                    ..
                } => {
                    let a = p * *g;
                    let axis = if *prismatic {
                        Twist::new([0.0; 3], [0.0, 0.0, 1.0])
                    } else {
                        Twist::new([0.0, 0.0, 1.0], [0.0, 0.0, *pitch])
                    };
                    space.push(a.act_twist(&axis));
                    let jm = if *prismatic {
                        Transform::trans_z(*offset)
                    } else {
                        let mut m = Transform::rot_z(*offset);
                        m.translation[2] = pitch * offset;
                        m
                    };
                    p = a * jm * g.inverse();
                }
                Link::Row { ops, joint, .. } => {
                    for (k, op) in ops.iter().enumerate() {
                        if k == *joint {
                            space.push(p.act_twist(&op.gen.twist()));
                        }
                        p = p * op.gen.motion(op.value);
                    }
                }
            }
        }
        PoeChain {
            name: self.name.clone(),
            space,
            home: p * self.tool,
            joint_names: self.joint_names.clone(),
            limits: self.limits.clone(),
        }
    }

    /// The model as a DH table, when it is one (plain DH, or Hayati rows
    /// whose β is zero): rows with the current values, base and tool.
    pub fn to_dh_table(&self) -> Option<DhTable> {
        let mut rows = Vec::with_capacity(self.links.len());
        let mut convention = Convention::Standard;
        for (i, link) in self.links.iter().enumerate() {
            let Link::Row {
                ops, convention: c, ..
            } = link
            else {
                return None;
            };
            convention = *c;
            let get = |g: Gen| ops.iter().find(|o| o.gen == g).map_or(0.0, |o| o.value);
            if get(Gen::Ry) != 0.0 {
                return None;
            }
            let (a, alpha, d, theta) = (get(Gen::Tx), get(Gen::Rx), get(Gen::Tz), get(Gen::Rz));
            let mut row = if self.prismatic[i] {
                DhRow::prismatic(a, alpha, d, theta)
            } else {
                DhRow::revolute(a, alpha, d, theta)
            };
            row.name = self.joint_names[i].clone();
            let (lo, hi) = self.limits[i];
            row = row.limits(lo, hi);
            rows.push(row);
        }
        let mut t = DhTable::new(&self.name, convention, rows);
        t.base = self.base;
        t.tool = Some(self.tool);
        Some(t)
    }

    /// The current values of the DH-row parameters (θ, d, a, α, β) by
    /// parameter index, for reports; screw and se(3) parameters are
    /// increments and have none.
    pub fn row_values(&self) -> Vec<Option<f64>> {
        let mut out = vec![None; self.params.len()];
        for link in &self.links {
            if let Link::Row { ops, .. } = link {
                for op in ops {
                    if let Some(k) = op.param {
                        out[k] = Some(op.value);
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ur5_poe() -> PoeChain {
        crate::convert::dh_to_poe(&crate::robots::ur5()).expect("ur5")
    }

    #[test]
    fn every_model_reproduces_the_nominal_fk() {
        let table = crate::robots::ur5();
        let poe = ur5_poe();
        let q = [0.3, -1.1, 0.7, 0.2, -0.4, 1.3];
        let reference = poe.fk_space(&q).expect("fk");
        for chain in [
            Chain::poe(&poe).expect("poe"),
            Chain::dh(&table, false).expect("dh"),
            Chain::dh(&table, true).expect("hayati"),
        ] {
            assert!(chain.pose(&q, None).max_abs_diff(&reference) < 1e-12);
            let back = chain.to_poe().fk_space(&q).expect("fk");
            assert!(back.max_abs_diff(&reference) < 1e-12);
        }
    }

    #[test]
    fn hayati_rows_are_the_parallel_ones() {
        let chain = Chain::dh(&crate::robots::ur5(), true).expect("hayati");
        let betas: Vec<&str> = chain
            .params()
            .iter()
            .filter(|p| p.name.starts_with('β'))
            .map(|p| p.name.as_str())
            .collect();
        assert_eq!(betas, ["β2", "β3"]);
        assert!(!chain
            .params()
            .iter()
            .any(|p| p.name == "d2" || p.name == "d3"));
    }
}
