//! The positions stage: for a chunk of configurations, the sampled point's
//! position in the base frame (and, for dexterity, the frame's z axis).
//!
//! [`positions`] is the one entry point the pipeline calls. It runs the
//! batched engine ([`crate::batch`]): positions only when the point is the
//! frame's origin and no axis is wanted, else the frame's 3 × 4 pose.

use crate::batch::{Batch, BatchData, BatchError, Layout};
use crate::math::{self, Rotation, Vec3};
use crate::model::{FrameId, Model};

use super::WorkspaceError;

/// The sampled point: a point fixed in a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The frame.
    pub frame: FrameId,
    /// The point, in the frame's coordinates (metres).
    pub point: Vec3,
}

/// Per-thread scratch for [`positions`]: the frame's batch programs and
/// their buffers.
#[derive(Clone, Debug)]
pub struct Scratch {
    /// Origins only (a target at the frame origin, no axis).
    origin: Batch,
    origin_work: BatchData,
    /// Full poses (a point off the origin, or the z axis).
    pose: Batch,
    pose_work: BatchData,
    point: Vec3,
    buf: Vec<f64>,
}

impl Scratch {
    /// Scratch for `target` of `model`.
    ///
    /// # Errors
    /// [`WorkspaceError::UnknownFrame`] when the frame is not the model's.
    pub fn new(model: &Model, target: Target) -> Result<Self, WorkspaceError> {
        let unknown = |_| WorkspaceError::UnknownFrame(target.frame.0);
        let origin = Batch::new(model, &[target.frame], Layout::Position).map_err(unknown)?;
        let pose = Batch::new(model, &[target.frame], Layout::Pose34).map_err(unknown)?;
        Ok(Scratch {
            origin_work: BatchData::new(&origin),
            pose_work: BatchData::new(&pose),
            origin,
            pose,
            point: target.point,
            buf: Vec::new(),
        })
    }
}

/// The workspace's error for a batch error on a chunk.
fn chunk_error(e: BatchError, expected: usize, got: usize) -> WorkspaceError {
    match e {
        BatchError::Row { source, .. } => source.into(),
        _ => WorkspaceError::RangeCount { expected, got },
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
    let n = out.len();
    if q.len() != n * nq || z.as_ref().is_some_and(|z| z.len() != n) {
        return Err(WorkspaceError::RangeCount {
            expected: n * nq,
            got: q.len(),
        });
    }
    let at_origin = scratch.point == [0.0; 3] && z.is_none();
    if at_origin {
        // The batch's rows of three are the points themselves.
        scratch
            .origin
            .run(&mut scratch.origin_work, q, out.as_flattened_mut())
            .map_err(|e| chunk_error(e, n * nq, q.len()))?;
    } else {
        scratch.buf.resize(scratch.pose.output_len(n), 0.0);
        scratch
            .pose
            .run(&mut scratch.pose_work, q, &mut scratch.buf)
            .map_err(|e| chunk_error(e, n * nq, q.len()))?;
        for (r, (p, m)) in out.iter_mut().zip(scratch.buf.chunks_exact(12)).enumerate() {
            let rotation = Rotation([[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]]);
            *p = math::add(rotation.apply(scratch.point), [m[3], m[7], m[11]]);
            if let Some(z) = z.as_deref_mut() {
                z[r] = [m[2], m[6], m[10]];
            }
        }
    }
    if !crate::math::all_finite(out.as_flattened()) {
        if let Some(r) = out.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(WorkspaceError::NonFinitePosition { sample: r as u64 });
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
