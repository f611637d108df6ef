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
use crate::model::{self, Data, FrameId, JointType, Model, Source};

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
}

/// `e^[S1]q1 ⋯ e^[Sn]qn · M`.
pub fn fk_space(space: &[Twist], home: &Transform, q: &[f64]) -> Transform {
    let mut t = Transform::IDENTITY;
    for (s, &qi) in space.iter().zip(q) {
        t = t * exp_se3(&s.scaled(qi));
    }
    t * *home
}

/// `M · e^[B1]q1 ⋯ e^[Bn]qn`.
pub fn fk_body(home: &Transform, body: &[Twist], q: &[f64]) -> Transform {
    let mut t = *home;
    for (b, &qi) in body.iter().zip(q) {
        t = t * exp_se3(&b.scaled(qi));
    }
    t
}

impl PoeChain {
    /// The body-frame screws `B_i = Ad_{M⁻¹} S_i`.
    pub fn body(&self) -> Vec<Twist> {
        let inv = self.home.inverse();
        self.space.iter().map(|s| inv.act_twist(s)).collect()
    }

    /// End pose by the space form.
    pub fn fk_space(&self, q: &[f64]) -> Transform {
        fk_space(&self.space, &self.home, q)
    }

    /// End pose by the body form.
    pub fn fk_body(&self, q: &[f64]) -> Transform {
        fk_body(&self.home, &self.body(), q)
    }

    /// Extracts `(S_i, M)` of the serial chain from the universe to `tip`,
    /// at the model's zero configuration. Every moving joint of the model
    /// must lie on that chain, be one screw and not be a mimic joint.
    ///
    /// # Errors
    /// [`PoeError`] when the model is not such a serial chain.
    pub fn from_model(model: &Model, tip: FrameId) -> Result<PoeChain, PoeError> {
        let frame = &model.frames()[tip.0];
        let chain = model.support(frame.joint);
        for (i, j) in model.joints().iter().enumerate().skip(1) {
            if !chain.iter().any(|c| c.0 == i) {
                return Err(PoeError::NotSerial(j.name.clone()));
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
        // The chain in q order, so that q maps onto the screws one to one.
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
        ordered.sort_by_key(|o| o.0);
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
        Ok(PoeChain {
            name: model.name().to_string(),
            space,
            home: data.world_from_frame[tip.0],
            joint_names: names,
            limits,
        })
    }
}

#[cfg(test)]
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
            let m = t.to_matrix();
            for i in 0..3 {
                for j in 0..4 {
                    assert!((m[i][j] - expect[i][j]).abs() < 1e-6, "{m:?}");
                }
            }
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
        let t = fk_space(&space, &home, &q);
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
