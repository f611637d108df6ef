//! Product of exponentials (Brockett; Lynch & Park, *Modern Robotics* ch. 4).
//!
//! - Space form: `T(θ) = e^[S1]θ1 ⋯ e^[Sn]θn · M`, screws `S_i` in the base frame.
//! - Body form: `T(θ) = M · e^[B1]θ1 ⋯ e^[Bn]θn`, with `B_i = Ad_{M⁻¹} S_i`.
//!
//! Screws are [`Twist`]s `(ω, v)`: for a revolute joint with unit axis ω
//! through point p and pitch h, `v = −ω × p + h ω`; for a prismatic joint
//! `ω = 0` and `v` is the unit direction. This evaluator is independent of
//! [`Model`]; [`PoeChain::from_model`] extracts the screws of any serial model.

use crate::math::{self, exp_se3, Transform, Twist, Vec3};
use crate::model::{self, Data, FkError, FrameId, JointType, Model, Source};

/// The screw of a revolute (pitch 0) or helical joint: unit axis `omega`
/// through `point`, `pitch` metres per radian.
pub fn screw_revolute(omega: Vec3, point: Vec3, pitch: f64) -> Twist {
    let v = math::add(
        math::scale(math::cross(omega, point), -1.0),
        math::scale(omega, pitch),
    );
    Twist::new(omega, v)
}

/// The screw of a prismatic joint along the unit direction `v`.
pub fn screw_prismatic(v: Vec3) -> Twist {
    Twist::new([0.0; 3], v)
}

/// A serial chain in product-of-exponentials form.
#[derive(Clone, Debug, PartialEq)]
pub struct PoeChain {
    /// Robot name.
    pub name: String,
    /// Screw axes in the space (base) frame at the home configuration.
    pub space: Vec<Twist>,
    /// End-effector pose at the home configuration.
    pub home: Transform,
    /// Joint names, one per screw.
    pub joint_names: Vec<String>,
    /// Joint limits, one per screw.
    pub limits: Vec<(f64, f64)>,
}

/// Why a model has no product-of-exponentials form.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PoeError {
    /// The model has moving joints off the chain to the tip.
    #[error("joint '{0}' is not on the chain to the tip: the product of exponentials needs a serial chain")]
    NotSerial(String),
    /// A joint that is not one screw (planar, floating) or a mimic joint.
    #[error("joint '{joint}' ({kind}) is not a single screw joint driven by its own variable")]
    NotScrew {
        /// The joint.
        joint: String,
        /// Why.
        kind: String,
    },
    /// The model's `q` does not follow the chain from the root (a URDF
    /// that declares a joint before the joint above it).
    #[error("joint '{joint}' is below '{above}' on the chain but before it in q: a product of exponentials takes q in chain order, root first; declare the joints in that order (fkin convert --to poe writes the chain with its own q)")]
    OutOfOrder {
        /// The joint that comes first in `q`.
        joint: String,
        /// The joint above it on the chain.
        above: String,
    },
    /// A frame id beyond the model.
    #[error("frame id {frame} is out of range: the model has {count} frames")]
    UnknownFrame {
        /// The id given.
        frame: usize,
        /// Number of frames of the model.
        count: usize,
    },
}

/// `q` checked against the chain: one finite value per screw.
fn check_chain_q(n: usize, q: &[f64]) -> Result<(), FkError> {
    if q.len() != n {
        return Err(FkError::ConfigurationLength {
            expected: n,
            got: q.len(),
        });
    }
    if let Some(i) = q.iter().position(|v| !v.is_finite()) {
        return Err(FkError::NonFinite {
            index: i,
            name: format!("q{}", i + 1),
        });
    }
    Ok(())
}

/// The pose, or [`FkError::NonFiniteResult`] when it overflowed.
fn finite_pose(t: Transform) -> Result<Transform, FkError> {
    let ok = t
        .rotation
        .0
        .iter()
        .flatten()
        .chain(&t.translation)
        .all(|v| v.is_finite());
    if ok {
        Ok(t)
    } else {
        Err(FkError::NonFiniteResult {
            joint: "the product of exponentials".into(),
        })
    }
}

/// `e^[S1]q1 ⋯ e^[Sn]qn · M`.
///
/// # Errors
/// [`FkError::ConfigurationLength`] unless `q` has one value per screw,
/// [`FkError::NonFinite`] for NaN or infinite values,
/// [`FkError::NonFiniteResult`] when the product overflows.
pub fn fk_space(space: &[Twist], home: &Transform, q: &[f64]) -> Result<Transform, FkError> {
    check_chain_q(space.len(), q)?;
    let mut t = Transform::IDENTITY;
    for (s, &qi) in space.iter().zip(q) {
        t = t * exp_se3(&s.scaled(qi));
    }
    finite_pose(t * *home)
}

/// `M · e^[B1]q1 ⋯ e^[Bn]qn`.
///
/// # Errors
/// As [`fk_space`].
pub fn fk_body(home: &Transform, body: &[Twist], q: &[f64]) -> Result<Transform, FkError> {
    check_chain_q(body.len(), q)?;
    let mut t = *home;
    for (b, &qi) in body.iter().zip(q) {
        t = t * exp_se3(&b.scaled(qi));
    }
    finite_pose(t)
}

impl PoeChain {
    /// The body-frame screws `B_i = Ad_{M⁻¹} S_i`.
    pub fn body(&self) -> Vec<Twist> {
        let inv = self.home.inverse();
        self.space.iter().map(|s| inv.act_twist(s)).collect()
    }

    /// End pose by the space form.
    ///
    /// # Errors
    /// As the free function [`fk_space`].
    pub fn fk_space(&self, q: &[f64]) -> Result<Transform, FkError> {
        fk_space(&self.space, &self.home, q)
    }

    /// End pose by the body form.
    ///
    /// # Errors
    /// As the free function [`fk_space`].
    pub fn fk_body(&self, q: &[f64]) -> Result<Transform, FkError> {
        fk_body(&self.home, &self.body(), q)
    }

    /// Extracts `(S_i, M)` of the serial chain from the universe to `tip`,
    /// at the model's zero configuration. Every moving joint of the model
    /// must lie on that chain, be one screw and not be a mimic joint, and
    /// the model's `q` must list them root first (then the chain's `q` is
    /// the model's).
    ///
    /// # Errors
    /// [`PoeError`] when the model is not such a serial chain.
    pub fn from_model(model: &Model, tip: FrameId) -> Result<PoeChain, PoeError> {
        Self::extract(model, tip, true).map(|(chain, _)| chain)
    }

    /// [`PoeChain::from_model`] for the chain from the universe to `tip` of
    /// any model: the moving joints off that chain (a gripper's fingers,
    /// another arm) cannot move the tip and are left out, and are returned
    /// by name. The chain's variables are then those of its own joints in
    /// chain order, root first ([`PoeChain::joint_names`]), not the model's
    /// `q`.
    ///
    /// # Errors
    /// [`PoeError`] when a joint on the chain is not one screw or is a
    /// mimic joint.
    pub fn from_model_chain(
        model: &Model,
        tip: FrameId,
    ) -> Result<(PoeChain, Vec<String>), PoeError> {
        Self::extract(model, tip, false)
    }

    /// The `q` index in `model` of each of this chain's joints, in chain
    /// order: how a configuration of `model` reads as one of this chain.
    pub fn variable_columns(&self, model: &Model) -> Vec<usize> {
        self.joint_names
            .iter()
            .filter_map(|n| {
                let j = model.joint_id(n)?;
                model.variables().iter().position(|v| v.joint == j)
            })
            .collect()
    }

    /// Of the joints `left_out` by [`PoeChain::from_model_chain`], the first
    /// that mimics a joint of this chain: the chain goes on through it (the
    /// end effector stopped before it), so a point measured beyond it is
    /// not this chain's. Joints that follow one off the chain (a gripper's
    /// second finger) are harmless.
    pub fn left_out_following<'a>(
        &self,
        model: &Model,
        left_out: &'a [String],
    ) -> Option<&'a String> {
        left_out.iter().find(|name| {
            model
                .joint_id(name)
                .and_then(|j| model.joints()[j.0].mimic)
                .is_some_and(|(leader, _, _)| {
                    let leader = &model.joints()[leader.0].name;
                    self.joint_names.iter().any(|n| n == leader)
                })
        })
    }

    fn extract(
        model: &Model,
        tip: FrameId,
        whole: bool,
    ) -> Result<(PoeChain, Vec<String>), PoeError> {
        let frame = model.frame(tip).map_err(|_| PoeError::UnknownFrame {
            frame: tip.0,
            count: model.frames().len(),
        })?;
        let chain = model
            .support(frame.joint)
            .map_err(|_| PoeError::UnknownFrame {
                frame: tip.0,
                count: model.frames().len(),
            })?;
        let mut left_out = Vec::new();
        for (i, j) in model.joints().iter().enumerate().skip(1) {
            if !chain.iter().any(|c| c.0 == i) {
                if whole {
                    return Err(PoeError::NotSerial(j.name.clone()));
                }
                if j.joint_type.nq() > 0 {
                    left_out.push(j.name.clone());
                }
            }
        }
        let q0 = model.neutral();
        let mut data = Data::new(model);
        model::forward_kinematics_frames(model, &mut data, &q0).map_err(|e| {
            PoeError::NotScrew {
                joint: model.name().into(),
                kind: e.to_string(),
            }
        })?;
        let mut space = Vec::new();
        let mut names = Vec::new();
        let mut limits = Vec::new();
        // The screws in chain order, root first: the product's order.
        let mut ordered: Vec<(usize, model::JointId, f64)> = Vec::new();
        for &jid in &chain {
            let j = &model.joints()[jid.0];
            let Source::Scalar {
                index,
                scale,
                offset,
            } = j.source
            else {
                return Err(PoeError::NotScrew {
                    joint: j.name.clone(),
                    kind: j.joint_type.urdf_name().to_string(),
                });
            };
            if j.mimic.is_some() || offset != 0.0 {
                return Err(PoeError::NotScrew {
                    joint: j.name.clone(),
                    kind: "mimic".into(),
                });
            }
            ordered.push((index, jid, scale));
        }
        if whole {
            // The model's q must then be the chain's, one value per screw
            // in the product's order.
            if let Some(w) = ordered.windows(2).find(|w| w[1].0 < w[0].0) {
                return Err(PoeError::OutOfOrder {
                    joint: model.joints()[w[1].1 .0].name.clone(),
                    above: model.joints()[w[0].1 .0].name.clone(),
                });
            }
        }
        for (_, jid, scale) in ordered {
            let j = &model.joints()[jid.0];
            let Some((axis, point)) = model.joint_axis_in_world(&data, jid) else {
                return Err(PoeError::NotScrew {
                    joint: j.name.clone(),
                    kind: j.joint_type.urdf_name().to_string(),
                });
            };
            let axis = math::scale(axis, scale);
            let s = match j.joint_type {
                JointType::Prismatic { .. } => screw_prismatic(axis),
                JointType::Helical { pitch, .. } => screw_revolute(axis, point, pitch),
                _ => screw_revolute(axis, point, 0.0),
            };
            space.push(s);
            names.push(j.name.clone());
            limits.push((j.limits.lower, j.limits.upper));
        }
        let chain = PoeChain {
            name: model.name().to_string(),
            space,
            home: data.world_from_frame()[tip.0],
            joint_names: names,
            limits,
        };
        Ok((chain, left_out))
    }
}

/// A product-of-exponentials file that could not be read, with its position.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: error: {message}")]
pub struct PoeFileError {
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

/// How far from 1 the length of a file's unit axis, or of a screw's ω
/// (or v, prismatic), may be.
#[cfg(feature = "toml-files")]
const UNIT_TOLERANCE: f64 = 1e-9;

/// `[a, b, c]` as a file would write it.
#[cfg(feature = "toml-files")]
fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(feature = "toml-files")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChain {
    name: Option<String>,
    frame: toml::Spanned<String>,
    angles: toml::Spanned<String>,
    lengths: Option<toml::Spanned<String>>,
    home: toml::Spanned<RawHome>,
    #[serde(default)]
    joint: Vec<toml::Spanned<RawScrew>>,
}

#[cfg(feature = "toml-files")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHome {
    matrix: Option<[[f64; 4]; 4]>,
    xyz: Option<[f64; 3]>,
    rpy: Option<[f64; 3]>,
}

#[cfg(feature = "toml-files")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScrew {
    name: Option<String>,
    r#type: Option<String>,
    axis: Option<toml::Spanned<[f64; 3]>>,
    point: Option<toml::Spanned<[f64; 3]>>,
    pitch: Option<toml::Spanned<f64>>,
    screw: Option<[f64; 6]>,
    lower: Option<f64>,
    upper: Option<f64>,
}

#[cfg(feature = "toml-files")]
impl PoeChain {
    /// Reads a product-of-exponentials file (TOML). `file` labels errors.
    ///
    /// ```toml
    /// name = "rrp"
    /// frame = "space"            # the screws are S_i in the base frame; or "body": B_i in the tool frame
    /// angles = "radians"         # rpy of [home] and revolute limits; or "degrees"
    /// lengths = "metres"         # optional; or "millimetres"
    ///
    /// [home]                     # M, the tool pose at q = 0
    /// xyz = [0.5, 0, 0.2]        # or matrix = [[...4], [...4], [...4], [0, 0, 0, 1]]
    /// rpy = [0, 0, 0]
    ///
    /// [[joint]]
    /// type = "revolute"          # axis ω and a point q on it, optional pitch (m/rad)
    /// axis = [0, 0, 1]
    /// point = [0, 0, 0]
    ///
    /// [[joint]]
    /// type = "prismatic"         # axis v
    /// axis = [1, 0, 0]
    /// lower = 0
    /// upper = 0.3
    ///
    /// [[joint]]
    /// screw = [0, 0, 1, 0, -0.5, 0]   # or the screw [ω; v] itself (Modern Robotics' order)
    /// ```
    ///
    /// # Errors
    /// [`PoeFileError`] with line and column for syntax errors, unknown or
    /// missing keys, units not stated, zero or non-unit axes and screws, and
    /// `lower > upper`.
    pub fn from_toml(text: &str, file: &str) -> Result<PoeChain, PoeFileError> {
        Self::from_toml_with_warnings(text, file).map(|(chain, _)| chain)
    }

    /// [`PoeChain::from_toml`], with warnings about angles that read like
    /// the other unit: `[home] rpy` or revolute limits beyond a full turn
    /// under `angles = "radians"` (`rpy = [0, 0, 90]`), or only small
    /// fractions under `angles = "degrees"` (`lower = -3.14`).
    ///
    /// # Errors
    /// As [`PoeChain::from_toml`].
    pub fn from_toml_with_warnings(
        text: &str,
        file: &str,
    ) -> Result<(PoeChain, Vec<crate::dh::DhWarning>), PoeFileError> {
        let err_at = |offset: usize, message: String| {
            let (line, column, source_line) = crate::dh::line_col(text, offset);
            PoeFileError {
                file: file.to_string(),
                line,
                column,
                message,
                source_line,
            }
        };
        if let Some((crate::dh::FileKind::Dh, at)) = crate::dh::file_kind(text) {
            return Err(err_at(
                at,
                "this is a DH table file (it has `convention`), not a product of exponentials: read it as a DH table (`--dh` on the command line)".into(),
            ));
        }
        let raw: RawChain = toml::from_str(text).map_err(|e| {
            let off = e.span().map(|s| s.start).unwrap_or(0);
            err_at(off, crate::diagnostic::toml_type_error(e.message().trim()))
        })?;
        let deg = crate::dh::angles_in_degrees(&raw.angles).map_err(|(at, m)| err_at(at, m))?;
        let body = match raw.frame.get_ref().as_str() {
            "space" => false,
            "body" => true,
            other => {
                return Err(err_at(
                    raw.frame.span().start,
                    format!("frame = \"{other}\": write \"space\" (screws S_i in the base frame) or \"body\" (B_i in the tool frame)"),
                ))
            }
        };
        let scale_len =
            crate::dh::length_unit(raw.lengths.as_ref()).map_err(|(at, m)| err_at(at, m))?;
        let ang = |v: f64| if deg { v.to_radians() } else { v };
        let h = raw.home.get_ref();
        let home_at = raw.home.span().start;
        // Angles as written, for the unit check: [home] rpy, revolute limits.
        let mut angle_values: [Vec<(f64, usize)>; 2] = Default::default();
        if let Some(rpy) = h.rpy {
            let at = crate::dh::value_offset(text, raw.home.span(), "rpy").unwrap_or(home_at);
            angle_values[0].extend(rpy.map(|v| (v, at)));
        }
        let home = match (h.matrix, h.xyz, h.rpy) {
            (Some(m), None, None) => {
                let mut m = m;
                for row in m.iter_mut().take(3) {
                    row[3] *= scale_len;
                }
                Transform::from_matrix(&m)
                    .map_err(|e| err_at(home_at, format!("[home] matrix: {e}")))?
            }
            (None, xyz, rpy) => {
                let xyz = xyz.unwrap_or([0.0; 3]).map(|v| v * scale_len);
                let rpy = rpy.unwrap_or([0.0; 3]).map(ang);
                if xyz.iter().chain(&rpy).any(|v| !v.is_finite()) {
                    return Err(err_at(home_at, "[home]: xyz and rpy must be finite".into()));
                }
                Transform::from_xyz_rpy(xyz, rpy)
            }
            _ => {
                return Err(err_at(
                    home_at,
                    "[home]: give either matrix or xyz/rpy".into(),
                ))
            }
        };
        if raw.joint.is_empty() {
            return Err(err_at(0, "the file has no [[joint]] screws".into()));
        }
        let (mut screws, mut names, mut limits) = (Vec::new(), Vec::new(), Vec::new());
        for (i, sp) in raw.joint.iter().enumerate() {
            let at = sp.span().start;
            let j = sp.get_ref();
            let n = i + 1;
            // An axis as written: a unit vector (to the screw's tolerance),
            // else an error at its value that gives the unit vector.
            let unit = |axis: &toml::Spanned<[f64; 3]>| -> Result<Vec3, PoeFileError> {
                let (v, at) = (*axis.get_ref(), axis.span().start);
                let u = math::normalize(v).ok_or_else(|| {
                    err_at(
                        at,
                        format!("joint {n}: axis must be a non-zero finite vector"),
                    )
                })?;
                let len = math::norm(v);
                if (len - 1.0).abs() > UNIT_TOLERANCE {
                    return Err(err_at(
                        at,
                        format!(
                            "joint {n}: axis = {} must be a unit vector, |axis| = {len}; write axis = {}",
                            list(&v),
                            list(&u)
                        ),
                    ));
                }
                Ok(u)
            };
            let (screw, prismatic) = match (j.r#type.as_deref(), j.screw) {
                (None, Some(s)) => {
                    let extra: Vec<&str> = [
                        ("axis", j.axis.is_some()),
                        ("point", j.point.is_some()),
                        ("pitch", j.pitch.is_some()),
                    ]
                    .iter()
                    .filter(|(_, given)| *given)
                    .map(|(k, _)| *k)
                    .collect();
                    if !extra.is_empty() {
                        return Err(err_at(
                            at,
                            format!(
                                "joint {n}: screw = [ω; v] is the whole screw, so {} would be ignored: give either screw, or type with axis, point and pitch",
                                extra.join(" and ")
                            ),
                        ));
                    }
                    let w = [s[0], s[1], s[2]];
                    let v = [s[3] * scale_len, s[4] * scale_len, s[5] * scale_len];
                    if s.iter().any(|x| !x.is_finite()) {
                        return Err(err_at(at, format!("joint {n}: screw must be finite")));
                    }
                    let (wn, vn) = (math::norm(w), math::norm(v));
                    if wn >= 1e-12 && (wn - 1.0).abs() > UNIT_TOLERANCE {
                        return Err(err_at(
                            at,
                            format!("joint {n}: screw = [ω; v] needs ω of length 0 (prismatic) or 1 (revolute or helical), |ω| = {wn}"),
                        ));
                    }
                    if wn < 1e-12 && (vn - 1.0).abs() > UNIT_TOLERANCE {
                        return Err(err_at(
                            at,
                            format!("joint {n}: a prismatic screw [0, 0, 0; v] needs a unit v, |v| = {vn}"),
                        ));
                    }
                    (Twist::new(w, v), wn < 1e-12)
                }
                (Some("revolute") | Some("helical"), None) => {
                    let w = unit(j.axis.as_ref().ok_or_else(|| err_at(at, format!("joint {n}: revolute needs axis")))?)?;
                    let p = j.point.as_ref().ok_or_else(|| err_at(at, format!("joint {n}: revolute needs point (a point on the axis)")))?;
                    let point = p.get_ref().map(|x| x * scale_len);
                    if point.iter().any(|x| !x.is_finite()) {
                        return Err(err_at(
                            p.span().start,
                            format!("joint {n}: point = {} is not a finite point: give three finite coordinates", list(p.get_ref())),
                        ));
                    }
                    let pitch = match &j.pitch {
                        Some(h) if !(h.get_ref() * scale_len).is_finite() => {
                            return Err(err_at(
                                h.span().start,
                                format!("joint {n}: pitch = {} is not a finite number: give the pitch in length units per radian (0 for a revolute joint)", h.get_ref()),
                            ))
                        }
                        Some(h) => h.get_ref() * scale_len,
                        None => 0.0,
                    };
                    (screw_revolute(w, point, pitch), false)
                }
                (Some("prismatic"), None) => {
                    if j.point.is_some() || j.pitch.is_some() {
                        return Err(err_at(
                            at,
                            format!("joint {n}: a prismatic joint is a direction only: remove point and pitch"),
                        ));
                    }
                    let v = unit(j.axis.as_ref().ok_or_else(|| err_at(at, format!("joint {n}: prismatic needs axis")))?)?;
                    (screw_prismatic(v), true)
                }
                (Some(other), None) => {
                    return Err(err_at(at, format!("joint {n}: type \"{other}\": write \"revolute\" or \"prismatic\", or give screw = [ω; v]")))
                }
                (Some(_), Some(_)) => {
                    return Err(err_at(at, format!("joint {n}: give either type with axis/point or screw, not both")))
                }
                (None, None) => {
                    return Err(err_at(at, format!("joint {n}: give type = \"revolute\" or \"prismatic\" with axis (and point), or screw = [ω; v]")))
                }
            };
            let conv = |v: f64| if prismatic { v * scale_len } else { ang(v) };
            if !prismatic {
                // Each limit's warning points at its value.
                for (v, key) in [(j.lower, "lower"), (j.upper, "upper")] {
                    if let Some(v) = v {
                        let at = crate::dh::value_offset(text, sp.span(), key).unwrap_or(at);
                        angle_values[1].push((v, at));
                    }
                }
            }
            for v in [j.lower, j.upper].into_iter().flatten() {
                if !v.is_finite() || !conv(v).is_finite() {
                    return Err(err_at(
                        at,
                        format!("joint {n}: limit {v} is not a finite number; omit lower and upper for a joint without limits"),
                    ));
                }
            }
            let lim = match (j.lower, j.upper) {
                (None, None) => (f64::NEG_INFINITY, f64::INFINITY),
                (Some(lo), Some(hi)) if lo <= hi => (conv(lo), conv(hi)),
                (Some(lo), Some(hi)) => {
                    return Err(err_at(
                        at,
                        format!(
                            "joint {n}: lower limit {} is above upper limit {}",
                            crate::math::short_number(lo),
                            crate::math::short_number(hi)
                        ),
                    ))
                }
                _ => {
                    return Err(err_at(
                        at,
                        format!("joint {n}: give both lower and upper, or neither"),
                    ))
                }
            };
            let name = j.name.clone().unwrap_or_else(|| format!("q{n}"));
            if let Some(first) = names.iter().position(|m: &String| *m == name) {
                return Err(err_at(
                    at,
                    format!(
                        "joint {n}: name \"{}\" is already the name of joint {}; give each joint its own name",
                        name.escape_debug(),
                        first + 1
                    ),
                ));
            }
            screws.push(screw);
            names.push(name);
            limits.push(lim);
        }
        let space = if body {
            screws.iter().map(|b| home.act_twist(b)).collect()
        } else {
            screws
        };
        let warnings =
            crate::dh::unit_warnings(text, file, &["[home] rpy", "limit"], &angle_values, deg);
        let chain = PoeChain {
            name: raw.name.unwrap_or_else(|| "robot".to_string()),
            space,
            home,
            joint_names: names,
            limits,
        };
        Ok((chain, warnings))
    }
}

#[cfg(feature = "toml-files")]
impl PoeChain {
    /// The chain as a product-of-exponentials file that
    /// [`PoeChain::from_toml`] reads back to the same chain: space screws,
    /// the home matrix, radians and metres, names and finite limits.
    pub fn to_toml(&self) -> String {
        let num = |v: f64| format!("{v:?}");
        let list = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ");
        let mut s = String::new();
        s.push_str(&format!("name = {}\n", crate::dh::toml_string(&self.name)));
        s.push_str("frame = \"space\"\nangles = \"radians\"\nlengths = \"metres\"\n\n[home]\n");
        let rows: Vec<String> = self
            .home
            .to_matrix()
            .iter()
            .map(|r| format!("[{}]", list(r)))
            .collect();
        s.push_str(&format!("matrix = [{}]\n", rows.join(", ")));
        for (i, screw) in self.space.iter().enumerate() {
            s.push_str("\n[[joint]]\n");
            if let Some(name) = self.joint_names.get(i) {
                s.push_str(&format!("name = {}\n", crate::dh::toml_string(name)));
            }
            s.push_str(&format!("screw = [{}]\n", list(&screw.to_wv())));
            if let Some(&(lo, hi)) = self.limits.get(i) {
                if lo.is_finite() && hi.is_finite() {
                    s.push_str(&format!("lower = {}\nupper = {}\n", num(lo), num(hi)));
                }
            }
        }
        s
    }
}

// Its Modern Robotics example also reads the chain from a file.
#[cfg(all(test, feature = "toml-files"))]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Modern Robotics, FKinSpace / FKinBody docstring example.
    #[test]
    fn modern_robotics_fkin_example() {
        let home = Transform::from_matrix(&[
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 6.0],
            [0.0, 0.0, -1.0, 2.0],
            [0.0, 0.0, 0.0, 1.0],
        ])
        .unwrap();
        let space = vec![
            Twist::from_wv([0.0, 0.0, 1.0, 4.0, 0.0, 0.0]),
            Twist::from_wv([0.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
            Twist::from_wv([0.0, 0.0, -1.0, -6.0, 0.0, -0.1]),
        ];
        let q = [PI / 2.0, 3.0, PI];
        let expect = [
            [0.0, 1.0, 0.0, -5.0],
            [1.0, 0.0, 0.0, 4.0],
            [0.0, 0.0, -1.0, 1.685841],
        ];
        let chain = PoeChain {
            name: "mr".into(),
            space,
            home,
            joint_names: vec!["a".into(), "b".into(), "c".into()],
            limits: vec![(-PI, PI); 3],
        };
        for t in [chain.fk_space(&q), chain.fk_body(&q)] {
            let m = t.unwrap().to_matrix();
            for i in 0..3 {
                for j in 0..4 {
                    assert!((m[i][j] - expect[i][j]).abs() < 1e-6, "{m:?}");
                }
            }
        }
        // The same chain from a file, in space and in body form.
        let file = |frame: &str, screws: &[[f64; 6]]| {
            let mut t = format!(
                "frame = \"{frame}\"\nangles = \"radians\"\n[home]\nmatrix = [[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]]\n"
            );
            for s in screws {
                t.push_str(&format!("[[joint]]\nscrew = {s:?}\n"));
            }
            PoeChain::from_toml(&t, "mr.toml").unwrap()
        };
        let from_space = file(
            "space",
            &chain.space.iter().map(|s| s.to_wv()).collect::<Vec<_>>(),
        );
        let from_body = file(
            "body",
            &[
                [0.0, 0.0, -1.0, 2.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0, 0.0, 0.0, 0.1],
            ],
        );
        for c in [&from_space, &from_body] {
            let d = c
                .fk_space(&q)
                .unwrap()
                .max_abs_diff(&chain.fk_space(&q).unwrap());
            assert!(d < 1e-12, "{d:e}");
        }
        // The docstring's body screws.
        let body = chain.body();
        let b_expect = [
            [0.0, 0.0, -1.0, 2.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.1],
        ];
        for (b, e) in body.iter().zip(b_expect) {
            let w = b.to_wv();
            for k in 0..6 {
                assert!((w[k] - e[k]).abs() < 1e-12, "{w:?} vs {e:?}");
            }
        }
    }

    /// Modern Robotics Example 4.5: the UR5 at θ = (0, −π/2, 0, 0, π/2, 0).
    #[test]
    fn modern_robotics_ur5_example() {
        let (w1, w2, l1, l2, h1, h2) = (0.109, 0.082, 0.425, 0.392, 0.089, 0.095);
        let home = Transform::from_matrix(&[
            [-1.0, 0.0, 0.0, l1 + l2],
            [0.0, 0.0, 1.0, w1 + w2],
            [0.0, 1.0, 0.0, h1 - h2],
            [0.0, 0.0, 0.0, 1.0],
        ])
        .unwrap();
        let space = vec![
            screw_revolute([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 0.0),
            screw_revolute([0.0, 1.0, 0.0], [0.0, 0.0, h1], 0.0),
            screw_revolute([0.0, 1.0, 0.0], [l1, 0.0, h1], 0.0),
            screw_revolute([0.0, 1.0, 0.0], [l1 + l2, 0.0, h1], 0.0),
            screw_revolute([0.0, 0.0, -1.0], [l1 + l2, w1, 0.0], 0.0),
            screw_revolute([0.0, 1.0, 0.0], [l1 + l2, 0.0, h1 - h2], 0.0),
        ];
        let q = [0.0, -PI / 2.0, 0.0, 0.0, PI / 2.0, 0.0];
        let t = fk_space(&space, &home, &q).unwrap();
        let e = [
            [0.0, -1.0, 0.0, 0.095],
            [1.0, 0.0, 0.0, 0.109],
            [0.0, 0.0, 1.0, 0.988],
        ];
        let m = t.to_matrix();
        for i in 0..3 {
            for j in 0..4 {
                assert!((m[i][j] - e[i][j]).abs() < 1e-9, "{m:?}");
            }
        }
    }
}

#[cfg(all(test, feature = "toml-files"))]
mod file_tests {
    use super::*;

    const RRP: &str = r#"
name = "rrp"
frame = "space"
angles = "degrees"

[home]
xyz = [1.0, 0, 0.5]
rpy = [0, 90, 0]

[[joint]]
type = "revolute"
axis = [0, 0, 1]
point = [0, 0, 0]
lower = -90
upper = 90

[[joint]]
type = "revolute"
axis = [0, 1, 0]
point = [0.5, 0, 0.5]

[[joint]]
type = "prismatic"
axis = [1, 0, 0]
lower = 0
upper = 0.2
"#;

    #[test]
    fn reads_revolute_and_prismatic_screws() {
        let c = PoeChain::from_toml(RRP, "rrp.toml").unwrap();
        assert_eq!(c.joint_names, ["q1", "q2", "q3"]);
        assert!((c.limits[0].1 - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(c.limits[2], (0.0, 0.2));
        // S2 = (ω, −ω × q) with ω = y, q = (0.5, 0, 0.5).
        let s2 = c.space[1].to_wv();
        let expect = [0.0, 1.0, 0.0, -0.5, 0.0, 0.5];
        for k in 0..6 {
            assert!((s2[k] - expect[k]).abs() < 1e-15, "{s2:?}");
        }
        // q3 slides the tool along x.
        let a = c.fk_space(&[0.0, 0.0, 0.0]).unwrap();
        let b = c.fk_space(&[0.0, 0.0, 0.1]).unwrap();
        assert!((b.translation[0] - a.translation[0] - 0.1).abs() < 1e-15);
    }

    #[test]
    fn file_errors_name_the_line() {
        let e = PoeChain::from_toml(&RRP.replace("axis = [0, 1, 0]", "axis = [0, 0, 0]"), "f")
            .unwrap_err();
        assert!(
            e.message.contains("joint 2: axis must be a non-zero"),
            "{e}"
        );
        assert_eq!((e.line, e.column), (19, 8), "{e}"); // its value
        let e = PoeChain::from_toml(&RRP.replace("frame = \"space\"", "frame = \"world\""), "f")
            .unwrap_err();
        assert!(e.message.contains("\"space\""), "{e}");
        assert_eq!((e.line, e.column), (3, 9));
        let e = PoeChain::from_toml(&RRP.replace("point = [0.5, 0, 0.5]\n", ""), "f").unwrap_err();
        assert!(e.message.contains("needs point"), "{e}");
        let e = PoeChain::from_toml(&RRP.replace("upper = 0.2", "upper = -0.2"), "f").unwrap_err();
        assert!(e.message.contains("above upper"), "{e}");
        let e = PoeChain::from_toml(
            &RRP.replace(
                "rpy = [0, 90, 0]",
                "rpy = [0, 90, 0]\nmatrix = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]",
            ),
            "f",
        )
        .unwrap_err();
        assert!(e.message.contains("either matrix or xyz"), "{e}");
    }

    #[test]
    fn non_unit_screws_are_errors_with_their_line() {
        let text = RRP.replace(
            "type = \"prismatic\"\naxis = [1, 0, 0]",
            "screw = [0, 0, 2, 0, 0, 0]",
        );
        let e = PoeChain::from_toml(&text, "f").unwrap_err();
        assert!(
            e.message.contains("joint 3") && e.message.contains("|ω| = 2"),
            "{e}"
        );
        assert_eq!(e.line, 22, "{e}");
        let text = RRP.replace(
            "type = \"prismatic\"\naxis = [1, 0, 0]",
            "screw = [0, 0, 0, 0, 0, 0]",
        );
        let e = PoeChain::from_toml(&text, "f").unwrap_err();
        assert!(e.message.contains("needs a unit v"), "{e}");
    }

    #[test]
    fn non_unit_axes_are_errors_at_their_value() {
        for (from, to, line) in [
            ("axis = [0, 1, 0]", "axis = [0, 2, 0]", 19),
            ("axis = [1, 0, 0]", "axis = [5, 0, 0]", 24),
        ] {
            let e = PoeChain::from_toml(&RRP.replace(from, to), "f").unwrap_err();
            assert_eq!((e.line, e.column), (line, 8), "{e}");
            assert!(
                e.message.contains("must be a unit vector")
                    && e.message.contains("|axis| = ")
                    && e.message.contains("write axis = ["),
                "{e}"
            );
        }
        // Within the screw's tolerance of 1 an axis is read as given.
        let near = RRP.replace("axis = [0, 1, 0]", "axis = [0, 1.0000000001, 0]");
        assert!(PoeChain::from_toml(&near, "f").is_ok());
    }

    #[test]
    fn a_pitch_or_point_that_is_not_finite_is_an_error_at_its_value() {
        for pitch in ["nan", "inf", "-inf"] {
            let text = RRP.replace(
                "point = [0.5, 0, 0.5]",
                &format!("point = [0.5, 0, 0.5]\npitch = {pitch}"),
            );
            let e = PoeChain::from_toml(&text, "f").unwrap_err();
            assert!(
                e.message.contains("joint 2: pitch = ")
                    && e.message.contains("is not a finite number"),
                "{pitch}: {e}"
            );
            assert_eq!(e.source_line, format!("pitch = {pitch}"), "{e}");
            assert_eq!(e.column, 9, "{e}");
        }
        let e = PoeChain::from_toml(
            &RRP.replace("point = [0.5, 0, 0.5]", "point = [nan, 0, 0]"),
            "f",
        )
        .unwrap_err();
        assert!(
            e.message
                .contains("joint 2: point = [NaN, 0, 0] is not a finite point"),
            "{e}"
        );
        assert_eq!((e.line, e.column), (20, 9), "{e}");
    }

    #[test]
    fn pitch_beside_a_screw_is_an_error() {
        let text = RRP.replace(
            "type = \"prismatic\"\naxis = [1, 0, 0]",
            "screw = [0, 0, 0, 1, 0, 0]\npitch = 0.1",
        );
        let e = PoeChain::from_toml(&text, "f").unwrap_err();
        assert!(
            e.message.contains("joint 3") && e.message.contains("pitch"),
            "{e}"
        );
        assert_eq!(e.line, 22, "{e}");
    }

    #[test]
    fn infinite_limits_and_duplicate_names_are_errors() {
        let e = PoeChain::from_toml(&RRP.replace("upper = 0.2", "upper = inf"), "f").unwrap_err();
        assert!(
            e.message.contains("joint 3") && e.message.contains("finite"),
            "{e}"
        );
        let text = RRP
            .replace("axis = [0, 0, 1]", "name = \"a\"\naxis = [0, 0, 1]")
            .replace("axis = [0, 1, 0]", "name = \"a\"\naxis = [0, 1, 0]");
        let e = PoeChain::from_toml(&text, "f").unwrap_err();
        assert!(
            e.message.contains("joint 2") && e.message.contains("joint 1"),
            "{e}"
        );
        assert_eq!(e.line, 18, "{e}");
    }

    #[test]
    fn a_dh_file_is_named_as_such() {
        let dh =
            "convention = \"standard\"\nangles = \"radians\"\n[[joint]]\na = 1\nalpha = 0\nd = 0\n";
        let e = PoeChain::from_toml(dh, "t.toml").unwrap_err();
        assert!(e.message.contains("DH table file"), "{e}");
        assert_eq!(e.line, 1);
    }

    #[test]
    fn to_toml_reads_back_to_the_same_chain() {
        let mut c = PoeChain::from_toml(RRP, "rrp.toml").unwrap();
        c.joint_names[1] = "elbow\n[[joint]]".into();
        let back = PoeChain::from_toml(&c.to_toml(), "back.toml").unwrap();
        assert_eq!(back.joint_names, c.joint_names);
        assert_eq!(back.limits, c.limits);
        assert_eq!(back.space.len(), 3);
        for (a, b) in back.space.iter().zip(&c.space) {
            assert_eq!(a.to_wv(), b.to_wv());
        }
        assert_eq!(back.home.max_abs_diff(&c.home), 0.0);
    }
}
