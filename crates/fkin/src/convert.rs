//! Conversions between robot descriptions: DH table → screws (POE),
//! screws → [`Model`] (joint frames on the screw axes, ready for URDF
//! export), and any [`Model`] → DH (see [`crate::dh_extract`]).
//!
//! Every conversion is exact up to rounding: tests compare forward
//! kinematics of both sides at random configurations.

use crate::dh::DhTable;
use crate::math::{self, Transform, Twist};
use crate::model::{JointSpec, JointType, Model, ModelBuilder, ModelError};
use crate::poe::{PoeChain, PoeError};

/// Why a conversion failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConvertError {
    /// The intermediate model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The model has no product-of-exponentials form.
    #[error(transparent)]
    Poe(#[from] PoeError),
    /// A screw that is not a unit joint screw.
    #[error("screw {} ('{name}'): {reason}", .index + 1)]
    BadScrew {
        /// 0-based index of the screw (messages count from 1).
        index: usize,
        /// Joint name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// The DH extraction failed.
    #[error(transparent)]
    Extract(Box<crate::dh_extract::ExtractError>),
    /// Screw, name and limit lists of different lengths.
    #[error("the chain has {screws} screws but {names} joint names and {limits} limits")]
    Lengths {
        /// Number of screws.
        screws: usize,
        /// Number of names.
        names: usize,
        /// Number of limit pairs.
        limits: usize,
    },
}

/// The product-of-exponentials form of a DH table: space screws, home pose
/// `M` (of the tool frame when the table has one, else of frame {N}), and
/// body screws via [`PoeChain::body`]. The base transform is included.
///
/// # Errors
/// [`ConvertError`] when the table does not compile.
pub fn dh_to_poe(table: &DhTable) -> Result<PoeChain, ConvertError> {
    let model = table.to_model()?;
    Ok(PoeChain::from_model(&model, model.end_effector())?)
}

/// Builds a [`Model`] from screws: joint `i` is revolute (pitch 0), helical
/// (pitch `ω·v`) or prismatic (`ω = 0`), its frame placed at the point of
/// the axis nearest the base origin, with the base's axes at the home
/// configuration, so that its axis in its own frame is the screw's `ω`
/// (or `v`). Links are `link0 … linkN`, and frame `tool` is the home pose
/// `M`. FK of the model equals [`PoeChain::fk_space`].
///
/// # Errors
/// [`ConvertError::BadScrew`] for a screw whose `ω` is neither zero nor of
/// unit length (or zero with a `v` not of unit length): such a screw scales
/// its variable and has no joint; [`ConvertError::Lengths`] when the lists
/// disagree.
pub fn poe_to_model(chain: &PoeChain) -> Result<Model, ConvertError> {
    let n = chain.space.len();
    if chain.joint_names.len() != n || chain.limits.len() != n {
        return Err(ConvertError::Lengths {
            screws: n,
            names: chain.joint_names.len(),
            limits: chain.limits.len(),
        });
    }
    let mut b = ModelBuilder::new(&chain.name, "link0");
    b.set_ends_at_last_frame(true);
    let mut parent = b.root();
    let mut prev = [0.0; 3];
    for (i, s) in chain.space.iter().enumerate() {
        let name = &chain.joint_names[i];
        let bad = |reason: String| ConvertError::BadScrew {
            index: i,
            name: name.clone(),
            reason,
        };
        let wn = math::norm(s.angular);
        let vn = math::norm(s.linear);
        let (kind, point) = if wn < 1e-12 {
            if (vn - 1.0).abs() > 1e-9 {
                return Err(bad(format!("a prismatic screw needs a unit v, |v| = {vn}")));
            }
            (JointType::Prismatic { axis: s.linear }, prev)
        } else {
            if (wn - 1.0).abs() > 1e-9 {
                return Err(bad(format!("ω must be zero or a unit vector, |ω| = {wn}")));
            }
            let w = math::scale(s.angular, 1.0 / wn);
            let pitch = math::dot(w, s.linear);
            let v_perp = math::sub(s.linear, math::scale(w, pitch));
            // v⊥ = −ω × p  ⇒  p = ω × v⊥ (the axis point nearest the origin).
            let p = math::cross(w, v_perp);
            let kind = if pitch.abs() < 1e-12 {
                JointType::Revolute { axis: w }
            } else {
                JointType::Helical { axis: w, pitch }
            };
            (kind, p)
        };
        let mut spec = JointSpec::new(
            name.clone(),
            kind,
            Transform::from_translation(math::sub(point, prev)),
        );
        let (lo, hi) = chain.limits[i];
        if lo.is_finite() || hi.is_finite() {
            spec = spec.with_limits(lo, hi);
        }
        parent = b.add_body(parent, spec, format!("link{}", i + 1))?;
        prev = point;
    }
    b.add_frame(
        "tool",
        parent,
        Transform::from_translation(math::scale(prev, -1.0)) * chain.home,
    )?;
    Ok(b.compile()?)
}

/// The DH table of a product-of-exponentials chain: through
/// [`poe_to_model`] and [`crate::dh_extract::extract_dh`] from its base to
/// its tool, with the self-check of the extraction.
///
/// # Errors
/// [`ConvertError`] for screws that are not joints, and extraction errors
/// (helical screws have no DH row).
pub fn poe_to_dh(
    chain: &PoeChain,
    convention: crate::dh::Convention,
) -> Result<crate::dh_extract::DhExtraction, ConvertError> {
    let model = poe_to_model(chain)?;
    let (Some(base), Some(tip)) = (model.frame_id("link0"), model.frame_id("tool")) else {
        return Err(ConvertError::Lengths {
            screws: chain.space.len(),
            names: chain.joint_names.len(),
            limits: chain.limits.len(),
        });
    };
    crate::dh_extract::extract_dh(
        &model,
        base,
        tip,
        convention,
        &crate::dh_extract::ExtractOptions::default(),
    )
    .map_err(|e| ConvertError::Extract(Box::new(e)))
}

/// The screws of a [`PoeChain`] as `[ω; v]` rows (Modern Robotics' `Slist`ᵀ).
pub fn screws_wv(screws: &[Twist]) -> Vec<[f64; 6]> {
    screws.iter().map(|s| s.to_wv()).collect()
}
