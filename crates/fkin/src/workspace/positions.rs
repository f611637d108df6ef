//! The positions stage: for a chunk of configurations, the sampled point's
//! position in the base frame (and, for dexterity, the frame's z axis).
//!
//! [`positions`] is the one entry point the pipeline calls; today it runs
//! the scalar joint pass per configuration.

use crate::forward_kinematics;
use crate::math::{self, Vec3};
use crate::model::{Data, FrameId, Model};

use super::WorkspaceError;

/// The sampled point: a point fixed in a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The frame.
    pub frame: FrameId,
    /// The point, in the frame's coordinates (metres).
    pub point: Vec3,
}

/// Per-thread scratch for [`positions`].
#[derive(Clone, Debug)]
pub struct Scratch {
    data: Data,
    joint: usize,
    local_point: Vec3,
    local_z: Vec3,
}

impl Scratch {
    /// Scratch for `target` of `model`.
    ///
    /// # Errors
    /// [`WorkspaceError::UnknownFrame`] when the frame is not the model's.
    pub fn new(model: &Model, target: Target) -> Result<Self, WorkspaceError> {
        let frame = model
            .frames()
            .get(target.frame.0)
            .ok_or(WorkspaceError::UnknownFrame(target.frame.0))?;
        Ok(Scratch {
            data: Data::new(model),
            joint: frame.joint.0,
            local_point: frame.placement.transform_point(target.point),
            local_z: frame.placement.rotation.columns()[2],
        })
    }
}

/// Positions of the target for each configuration of `q` (row-major,
/// `out.len()` rows of `model.nq()` values) into `out`, and the frame's z
/// axis into `z` when given (same length).
///
/// # Errors
/// [`WorkspaceError::RangeCount`] for mismatched lengths, forward-kinematics
/// errors, and [`WorkspaceError::NonFinitePosition`] (row within the chunk)
/// when a position overflows.
pub fn positions(
    model: &Model,
    scratch: &mut Scratch,
    q: &[f64],
    out: &mut [Vec3],
    mut z: Option<&mut [Vec3]>,
) -> Result<(), WorkspaceError> {
    let nq = model.nq();
    if q.len() != out.len() * nq || z.as_ref().is_some_and(|z| z.len() != out.len()) {
        return Err(WorkspaceError::RangeCount {
            expected: out.len() * nq,
            got: q.len(),
        });
    }
    for (r, p) in out.iter_mut().enumerate() {
        let row = &q[r * nq..(r + 1) * nq];
        forward_kinematics(model, &mut scratch.data, row)?;
        let w = &scratch.data.world_from_joint()[scratch.joint];
        *p = math::add(w.rotation.apply(scratch.local_point), w.translation);
        if !p.iter().all(|c| c.is_finite()) {
            return Err(WorkspaceError::NonFinitePosition { sample: r as u64 });
        }
        if let Some(z) = z.as_deref_mut() {
            z[r] = w.rotation.apply(scratch.local_z);
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn positions_equal_the_frame_pose_of_each_row() {
        let model = crate::robots::by_name("puma560").unwrap();
        let target = Target {
            frame: model.end_effector(),
            point: [0.01, -0.02, 0.1],
        };
        let mut s = Scratch::new(&model, target).unwrap();
        let qs = crate::random::configurations(&model, 7, 3);
        let flat: Vec<f64> = qs.concat();
        let mut out = vec![[0.0; 3]; 7];
        let mut z = vec![[0.0; 3]; 7];
        positions(&model, &mut s, &flat, &mut out, Some(&mut z)).unwrap();
        for (k, q) in qs.iter().enumerate() {
            let pose = crate::model::frame_pose(&model, q, target.frame).unwrap();
            let want = pose.transform_point(target.point);
            for a in 0..3 {
                assert!((out[k][a] - want[a]).abs() < 1e-12);
                assert!((z[k][a] - pose.rotation.columns()[2][a]).abs() < 1e-12);
            }
        }
        // Wrong lengths are errors, not truncations.
        assert!(positions(&model, &mut s, &flat[..40], &mut out, None).is_err());
    }

    #[test]
    fn overflowing_position_is_an_error() {
        // A point at f64::MAX in a rotated frame overflows when rotated.
        let model = crate::robots::by_name("planar2").unwrap();
        let target = Target {
            frame: model.end_effector(),
            point: [f64::MAX, f64::MAX, 0.0],
        };
        let mut s = Scratch::new(&model, target).unwrap();
        let mut out = vec![[0.0; 3]; 2];
        let e = positions(&model, &mut s, &[0.0, 0.0, 0.5, 0.0], &mut out, None).unwrap_err();
        assert_eq!(e, WorkspaceError::NonFinitePosition { sample: 1 });
    }
}
