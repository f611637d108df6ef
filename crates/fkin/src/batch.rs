//! Batched forward kinematics: many configurations at once, in SIMD lanes.
//!
//! A [`Batch`] is built once from a compiled [`Model`] and a choice of
//! outputs (which frames, and poses or positions). It is a flat "program":
//! per moving joint its parent, constant placement and post transforms,
//! motion kind and where its value comes from (mimic joints read their
//! master's entry). It then evaluates configurations [`LANES`] at a time,
//! structure-of-arrays: every arithmetic operation acts on the same entry
//! of [`LANES`] configurations, so the parent-to-child chain of one
//! configuration overlaps with the chains of the others, and the constant
//! placements are shared by all lanes.
//!
//! # Input and output layout
//!
//! - `qs`: `N × nq` values, row-major (configuration `n` is
//!   `qs[n·nq .. (n+1)·nq]`, in [`Model::variables`] order).
//! - `out`: `N × frames × k` values, row-major by configuration, then by
//!   frame in the order asked for, then `k` values per frame
//!   ([`Layout::values`]): [`Layout::Pose34`] is the 3 × 4 matrix
//!   `[R | t]` row by row (12 values), [`Layout::Pose44`] the 4 × 4
//!   homogeneous matrix row by row (16 values, last row `0 0 0 1`),
//!   [`Layout::Position`] the origin `x y z` (3 values).
//!
//! Nothing is allocated per call: the caller owns `out` and a
//! [`BatchData`] (one per thread, like [`crate::Data`]).
//!
//! [`Batch::run_f32`] and [`Batch::run_parallel_f32`] write the same
//! layout in `f32`: the arithmetic stays in `f64` and each value is the
//! `f64` result rounded to the nearest `f32` (bit for bit `x as f32`;
//! relative error at most 2⁻²⁴ ≈ 6·10⁻⁸, 0.06 µm on a 1 m arm). Half the
//! memory, and the number type of most GPU and learning code. (There is
//! no `f32` arithmetic with twice the lanes.)
//!
//! # Arithmetic and dispatch
//!
//! On x86-64 the evaluation runs with AVX2 and FMA when the CPU has them
//! (detected at run time, through the `pulp` crate, so the generic build
//! needs no `-C target-cpu`; the `simd` feature, on by default; where the
//! CPU has AVX-512 too, the same code in its 32 registers, with the same
//! results: see [`crate::simd`]), else in
//! portable code that the compiler vectorises for the baseline (SSE2: the
//! same lanes, the same formulas, each multiply-add rounded twice, so the
//! results differ from the AVX2 path only by rounding); aarch64 uses NEON and FMA, which
//! every such CPU has. Within one process every configuration goes through
//! the same code, so [`Batch::run_parallel`] gives results bit-identical to
//! [`Batch::run`] for any number of threads. The poses agree with the
//! single-call [`crate::forward_kinematics_frames`] to within rounding
//! (≈ 1e-15 m or rad per joint); the tests hold them to 1e-12.
//!
//! # Evaluation order
//!
//! Configurations are taken in blocks of up to 16 lane groups (64
//! configurations, fewer for models whose poses would not fit in about
//! 96 KiB): first every joint value and its sine and cosine, then joint by
//! joint over all lane groups of the block, each joint followed by the
//! frames that read its pose (written while that pose is still in the
//! first-level cache). Each joint is decoded once per block; revolute and prismatic joints about a
//! coordinate axis run in loops specialised for the kind of their constant
//! placement (none, translation, rotation about one axis, general), and
//! the lane groups' dependency chains overlap. Standard DH's post-motion
//! transform is folded into the children's placements. For
//! [`Layout::Position`], a revolute joint whose frame origin lies on its
//! axis cannot move that origin and is not evaluated (the Puma's wrist).
//!
//! # Sines and cosines
//!
//! [`sin_cos_lanes`] evaluates [`LANES`] angles with the Cody–Waite
//! reduction and the minimax polynomials of [`crate::math::sin_cos`], in
//! Horner form, without branches; the batch uses the same formulas with
//! fused multiply-adds where the CPU has them. Both are within 2.3e-16 of
//! the standard library's values (2 ulp where |result| ≥ 1e-9; 1.04 ulp
//! was the largest error measured) for |x| < 1e5; for larger |x| and
//! non-finite values (rare: one test per lane group) the lanes concerned
//! are recomputed with the standard library, whose reduction is exact.
//! The batch takes four lane groups at a time, so that four independent
//! polynomial chains hide each other's latency, and writes the results
//! straight to its buffers, fixing the rare lanes after the loop.

#[cfg(feature = "parallel")]
use rayon::prelude::*;

use crate::jacobian::{Columns, Jacobian, JacobianError, Reference};
use crate::math::Transform;
use crate::model::{Data, FkError, FrameId, JointId, Model, Motion, QuaternionOrder, Source};

/// Configurations evaluated together (one AVX2 register of `f64`).
pub const LANES: usize = 4;

/// Configurations per task of [`Batch::run_parallel`]: large enough to
/// amortise scheduling, small enough to balance two or more threads.
#[cfg(feature = "parallel")]
const CHUNK: usize = 256;

type V = [f64; LANES];
/// A 3 × 4 pose `[R | t]` of every lane, entry `4·row + col`.
type P = [V; 12];

/// What is written per frame and configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layout {
    /// `[R | t]`, 3 × 4 row-major: 12 values.
    Pose34,
    /// The homogeneous 4 × 4 matrix, row-major: 16 values.
    Pose44,
    /// The frame origin `x y z` in the base frame: 3 values.
    Position,
}

impl Layout {
    /// Values written per frame and configuration.
    pub fn values(self) -> usize {
        match self {
            Layout::Pose34 => 12,
            Layout::Pose44 => 16,
            Layout::Position => 3,
        }
    }
}

/// Why a batch could not be built or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BatchError {
    /// `qs.len()` is not a multiple of `nq`.
    #[error("{got} joint values are not a whole number of configurations of {nq} values each")]
    ConfigurationsLength {
        /// Values per configuration (`model.nq()`).
        nq: usize,
        /// `qs.len()`.
        got: usize,
    },
    /// `out` does not have room for exactly the requested outputs.
    #[error("the output buffer has {got} values, expected {expected} ({configurations} configurations × {frames} frames × {per_frame} values)")]
    OutputLength {
        /// Values needed.
        expected: usize,
        /// `out.len()`.
        got: usize,
        /// Configurations in `qs`.
        configurations: usize,
        /// Frames asked for.
        frames: usize,
        /// Values per frame ([`Layout::values`]).
        per_frame: usize,
    },
    /// One configuration is invalid (non-finite value, zero quaternion).
    #[error("configuration {row}: {source}")]
    Row {
        /// Index of the configuration in `qs` (0-based).
        row: usize,
        /// What is wrong with it, as the single-call path says.
        source: FkError,
    },
    /// A frame id that is not in the model.
    #[error("frame id {frame} is not a frame of this model ({count} frames)")]
    UnknownFrame {
        /// The id given.
        frame: usize,
        /// Number of frames in the model.
        count: usize,
    },
    /// The Jacobian of one configuration could not be filled.
    #[error("configuration {row}: {source}")]
    Jacobian {
        /// Index of the configuration.
        row: usize,
        /// Why.
        source: JacobianError,
    },
    /// A model with so many joint values that `N × nq` overflows.
    #[error("{configurations} configurations of {nq} values overflow the address space")]
    TooLarge {
        /// Configurations asked for.
        configurations: usize,
        /// Values per configuration.
        nq: usize,
    },
}

/// The motion of one joint, as the lanes evaluate it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum LaneMotion {
    /// Rotation about local X, Y or Z (0, 1, 2) by value slot `v`.
    RotAxis(usize),
    /// Rotation about a unit axis.
    Rot([f64; 3]),
    /// Translation along local X, Y or Z.
    TransAxis(usize),
    /// Translation along a unit axis.
    Trans([f64; 3]),
    /// Rotation about a unit axis and `pitch ·` value along it.
    Helical([f64; 3], f64),
    /// `Trans(x, y, 0) · Rz(θ)` from `q[start..start+3]` (θ in the value slot).
    Planar { start: usize },
    /// `[R(q̂) | t]` from `q[start..start+7]`, the quaternion in `order`.
    Floating {
        start: usize,
        order: QuaternionOrder,
    },
    /// `[R(q̂) | 0]` from `q[start..start+4]`.
    Ball {
        start: usize,
        order: QuaternionOrder,
    },
}

/// One moving joint of the program.
#[derive(Clone, Debug, PartialEq)]
struct Op {
    /// Slot of the parent joint's pose (0 is the base, identity).
    parent: usize,
    pre: Option<Const>,
    /// `pre` when it is an exact quarter turn: `(k, n, t)` for `n` · 90°
    /// about axis `k` and the translation `t`, for the loops of revolute
    /// and prismatic joints, which rename and negate columns instead of
    /// multiplying (a separate field, not a `Const` kind: the frame writes
    /// match on `Const` per group, and a larger enum slowed them).
    quarter: Option<(usize, usize, [f64; 3])>,
    motion: LaneMotion,
    post: Option<Const>,
    /// Value slot (for one-valued joints and planar θ).
    value: usize,
    /// Buffer slots of the parent's pose and of this pose (0 is the base;
    /// a pose kept for a frame or a joint other than the next has its own
    /// slot, one only the next joint reads goes to one of two scratch slots).
    src: usize,
    dst: usize,
}

/// One distinct frame pose to write: a joint's pose, times a constant
/// placement, stored at the output index of every requested frame that
/// has it (a link and its joint frame, say).
#[derive(Clone, Debug, PartialEq)]
struct FrameWrite {
    /// Buffer slot of its joint's pose.
    slot: usize,
    placement: Option<Const>,
    /// Output indices (frame order) of the frames that get this pose.
    targets: Vec<usize>,
}

/// Where a value slot reads: `scale · q[index] + offset`, exactly as the
/// single-call path computes it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ValueOp {
    index: usize,
    scale: f64,
    offset: f64,
}

/// Batched forward kinematics of one model for a fixed set of frames and a
/// fixed [`Layout`] (see the module docs).
///
/// ```
/// use fkin::batch::{Batch, BatchData, Layout};
/// let model = fkin::robots::by_name("puma560").unwrap();
/// let tip = model.end_effector();
/// let batch = Batch::new(&model, &[tip], Layout::Position).unwrap();
/// let qs = vec![0.0; 10 * model.nq()];
/// let mut out = vec![0.0; batch.output_len(10)];
/// batch.run(&mut BatchData::new(&batch), &qs, &mut out).unwrap();
/// assert!((out[0] - 0.4521).abs() < 1e-3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    nq: usize,
    variable_names: Vec<String>,
    /// `(q index of the quaternion, its order, joint name)` of each
    /// quaternion-driven joint (floating, ball) evaluated.
    floating: Vec<(usize, QuaternionOrder, String)>,
    /// Value slots, those needing sine and cosine first.
    values: Vec<ValueOp>,
    trig: usize,
    ops: Vec<Op>,
    /// Buffer slot of each model joint's pose (0 for the base and joints
    /// not evaluated or not kept).
    slots: Vec<usize>,
    /// Buffer slots per lane group: the base, the kept poses, two scratch.
    world_slots: usize,
    /// Lane groups per block (see [`block`]).
    groups: usize,
    /// The distinct frame poses, in the order they are written: those
    /// of the base first, then each right after its joint's pose is
    /// computed (while that pose is still in the first-level cache), the
    /// ones after operation `i` being `writes[write_start[i + 1]..
    /// write_start[i + 2]]`.
    writes: Vec<FrameWrite>,
    write_start: Vec<usize>,
    frame_ids: Vec<FrameId>,
    layout: Layout,
    /// For models whose poses can overflow at finite joint values
    /// (translations driven by `q`, mimic factors above 1): the model and
    /// the joint each requested frame rides on, for the error that names
    /// the joint to blame. `None` for the others, whose outputs are never
    /// checked.
    overflow_joints: Option<(std::sync::Arc<Model>, Vec<usize>)>,
    /// For those models, bounds on any pose entry: `a + b · max|q|`, `a`
    /// from the constant translations, `b` from the joints that translate
    /// by a multiple of their value. Below the output's range, no output
    /// is scanned.
    entry_bound: (f64, f64),
}

/// Per-thread buffers of a [`Batch`] (joint values, sines, cosines and
/// poses of one block of lane groups, slot by slot: a pose at `slot ·
/// groups + group`, `groups` the batch's; a value, sine or cosine at
/// `value · g + group`, `g` the block's own groups, so that a block's
/// values are contiguous).
#[derive(Clone, Debug)]
pub struct BatchData {
    world: Vec<P>,
    values: Vec<V>,
    sin: Vec<V>,
    cos: Vec<V>,
}

impl BatchData {
    /// Buffers sized for `batch`.
    pub fn new(batch: &Batch) -> Self {
        let g = batch.groups;
        BatchData {
            // Slot 0, the base, stays the identity.
            world: vec![identity(); batch.world_slots * g],
            values: vec![[0.0; LANES]; batch.values.len() * g],
            sin: vec![[0.0; LANES]; batch.trig * g],
            cos: vec![[0.0; LANES]; batch.trig * g],
        }
    }

    fn fits(&self, batch: &Batch) -> bool {
        let g = batch.groups;
        self.world.len() == batch.world_slots * g
            && self.values.len() == batch.values.len() * g
            && self.sin.len() == batch.trig * g
    }
}

/// A quaternion the single call cannot normalise (its
/// [`crate::math::Quaternion::normalized`] is `None`): every component zero.
/// A tiny one (1e-300) is a direction like any other, and its sum of
/// squares, which underflows, must not decide.
fn is_zero_quaternion(q: &[f64]) -> bool {
    q.iter().all(|v| *v == 0.0)
}

/// Bytes of a block's buffers ([`BatchData`]) to aim for: within the
/// second-level cache, so the poses one joint writes are still there when
/// the next reads them.
const BLOCK_BYTES: usize = 96 * 1024;

/// At most this many lane groups per block.
const MAX_GROUPS: usize = 16;

fn m12(t: &Transform) -> [f64; 12] {
    let r = &t.rotation.0;
    let p = &t.translation;
    [
        r[0][0], r[0][1], r[0][2], p[0], r[1][0], r[1][1], r[1][2], p[1], r[2][0], r[2][1],
        r[2][2], p[2],
    ]
}

/// A constant transform shared by all lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Const {
    /// A pure translation (rotation exactly the identity): 9 multiply-adds.
    Translation([f64; 3]),
    /// A rotation about coordinate axis `k` (rotation columns
    /// `i = (k + 1) mod 3` and `j = (k + 2) mod 3` mixed by the entries
    /// `r = [R_ii, R_ij, R_ji, R_jj]`, column `k` kept) and a translation:
    /// 21 multiply-adds. URDF origins with one non-zero roll, pitch or yaw
    /// and DH's `Rx(α)·Tx(a)` are of this kind.
    Axis { k: usize, r: [f64; 4], t: [f64; 3] },
    /// Any rigid transform, 3 × 4 row-major: 36.
    General([f64; 12]),
}

impl Const {
    fn translation(&self) -> [f64; 3] {
        match self {
            Const::Translation(t) | Const::Axis { t, .. } => *t,
            Const::General(m) => [m[3], m[7], m[11]],
        }
    }
}

/// The largest `|x|` of finite values, in eight independent lanes (one
/// running maximum would be a chain of dependent comparisons).
fn max_abs(xs: &[f64]) -> f64 {
    let bigger = |m: f64, v: f64| if v > m { v } else { m };
    let mut m = [0.0f64; 8];
    let mut it = xs.chunks_exact(8);
    for c in &mut it {
        for k in 0..8 {
            m[k] = bigger(m[k], c[k].abs());
        }
    }
    let tail = it.remainder().iter().fold(0.0, |x, v| bigger(x, v.abs()));
    m.iter().fold(tail, |x, &v| bigger(x, v))
}

/// `(a, b)` with every pose entry at most `a + b · max|q|` in magnitude
/// (over the `needed` joints, those the batch evaluates):
/// rotation entries are at most 1, and a translation is a sum of rotated
/// constant translations (`a`: their lengths, the largest frame placement
/// and 3 for the rotation entries) and of joint displacements along unit
/// axes (`b`: `|scale| · max(1, |pitch|)` summed over the joints, and
/// `|offset|` folded into `a`). Floating joints' translations are `q`.
fn entry_bound(model: &Model, needed: &[bool]) -> (f64, f64) {
    let len = |t: &Transform| t.translation.iter().map(|v| v.abs()).sum::<f64>();
    let mut a = 3.0;
    let mut b = 0.0;
    for (j, _) in model.joints().iter().zip(needed).filter(|(_, n)| **n) {
        a += len(&j.placement) + len(&j.post);
        let pitch = match j.motion {
            crate::model::Motion::Helical(_, p) => p.abs().max(1.0),
            _ => 1.0,
        };
        match j.source {
            crate::model::Source::Scalar { scale, offset, .. } => {
                b += scale.abs() * pitch * 3.0;
                a += offset.abs() * pitch * 3.0;
            }
            crate::model::Source::Block { .. } => b += 3.0,
            crate::model::Source::None => {}
        }
    }
    a += model
        .frames()
        .iter()
        .map(|f| len(&f.placement))
        .fold(0.0, f64::max);
    (a, b)
}

/// `(k, n, t)` when the rotation of `t` is exactly `n` quarter turns
/// about coordinate axis `k` (`n` = 1, 2, 3), with translation `t`:
/// the placements [`mul_quarter`] applies without products. Panda's
/// `Rx(±π/2)` origins and DH's α = ±π/2 are of this kind.
fn quarter(t: &Transform) -> Option<(usize, usize, [f64; 3])> {
    let q = usize::from(crate::kernel::quarter_of(t));
    (q > 0).then(|| ((q - 1) / 3, (q - 1) % 3 + 1, t.translation))
}

/// `None` when `t` is exactly the identity (then the product is skipped).
fn constant(t: &Transform) -> Option<Const> {
    use crate::kernel::{axis_of, PURE_TRANSLATION};
    if *t == Transform::IDENTITY {
        return None;
    }
    Some(match axis_of(t) {
        PURE_TRANSLATION => Const::Translation(t.translation),
        k @ 0..=2 => {
            // The exact zeros and the one are left out of the product.
            let k = usize::from(k);
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let r = &t.rotation.0;
            Const::Axis {
                k,
                r: [r[i][i], r[i][j], r[j][i], r[j][j]],
                t: t.translation,
            }
        }
        _ => Const::General(m12(t)),
    })
}

impl Batch {
    /// A program for the frames `frames` (in that order; repeats allowed)
    /// written as `layout`. Only the joints those frames ride on, and their
    /// ancestors, are evaluated.
    ///
    /// # Errors
    /// [`BatchError::UnknownFrame`] for a frame id beyond the model.
    pub fn new(model: &Model, frames: &[FrameId], layout: Layout) -> Result<Batch, BatchError> {
        let all = model.frames();
        if let Some(f) = frames.iter().find(|f| f.0 >= all.len()) {
            return Err(BatchError::UnknownFrame {
                frame: f.0,
                count: all.len(),
            });
        }
        Ok(Self::build(model, frames, layout, false))
    }

    /// A program for every frame of the model, in [`Model::frames`] order.
    pub fn all_frames(model: &Model, layout: Layout) -> Batch {
        let ids: Vec<FrameId> = (0..model.frames().len()).map(FrameId).collect();
        Self::build(model, &ids, layout, false)
    }

    /// [`Batch::new`] for frame ids known to be in range; `keep_all` keeps
    /// every joint pose in its own slot (for the Jacobian's chain).
    fn build(model: &Model, frames: &[FrameId], layout: Layout, keep_all: bool) -> Batch {
        let all = model.frames();
        let joints = model.joints();
        // Each frame as (joint, placement from that joint's pose). A joint's
        // post transform is folded into the placements after it (see
        // below). For positions, a revolute joint whose frame origin lies on
        // its axis does not move that origin: the frame becomes a point in
        // the parent's pose, and the joint is not evaluated for it.
        let targets: Vec<(usize, Transform)> = frames
            .iter()
            .map(|f| {
                let fr = &all[f.0];
                let mut j = fr.joint.0;
                if keep_all {
                    return (j, fr.placement);
                }
                let mut place = joints[j].post * fr.placement;
                while layout == Layout::Position && j != 0 {
                    let jt = &joints[j];
                    let a = match jt.motion {
                        Motion::RevoluteX => [1.0, 0.0, 0.0],
                        Motion::RevoluteY => [0.0, 1.0, 0.0],
                        Motion::RevoluteZ => [0.0, 0.0, 1.0],
                        Motion::Revolute(a) => a,
                        _ => break,
                    };
                    let t = place.translation;
                    let on_axis = t[1] * a[2] == t[2] * a[1]
                        && t[2] * a[0] == t[0] * a[2]
                        && t[0] * a[1] == t[1] * a[0];
                    if !on_axis {
                        break;
                    }
                    let pre = joints[jt.parent.0].post * jt.placement;
                    place = Transform::from_translation(pre.transform_point(t));
                    j = jt.parent.0;
                }
                (j, place)
            })
            .collect();
        // The joints needed: every ancestor of a requested frame's joint.
        let mut needed = vec![false; joints.len()];
        for &(j, _) in &targets {
            let mut j = j;
            while j != 0 && !needed[j] {
                needed[j] = true;
                j = joints[j].parent.0;
            }
        }
        // Value slots: rotating joints first, so sines and cosines are one run.
        let mut values = Vec::new();
        let mut slot_of_value = vec![usize::MAX; joints.len()];
        for pass in 0..2 {
            for (i, j) in joints.iter().enumerate().skip(1) {
                if !needed[i] {
                    continue;
                }
                let rotating = matches!(
                    j.motion,
                    Motion::RevoluteX
                        | Motion::RevoluteY
                        | Motion::RevoluteZ
                        | Motion::Revolute(_)
                        | Motion::Helical(..)
                        | Motion::Planar
                );
                let op = match j.source {
                    Source::Scalar {
                        index,
                        scale,
                        offset,
                    } => Some(ValueOp {
                        index,
                        scale,
                        offset,
                    }),
                    Source::Block { start } if j.motion == Motion::Planar => Some(ValueOp {
                        index: start + 2,
                        scale: 1.0,
                        offset: 0.0,
                    }),
                    _ => None,
                };
                if let Some(op) = op {
                    if rotating == (pass == 0) {
                        slot_of_value[i] = values.len();
                        values.push(op);
                    }
                }
            }
        }
        let trig = joints
            .iter()
            .enumerate()
            .filter(|(i, j)| {
                needed[*i]
                    && matches!(
                        j.motion,
                        Motion::RevoluteX
                            | Motion::RevoluteY
                            | Motion::RevoluteZ
                            | Motion::Revolute(_)
                            | Motion::Helical(..)
                            | Motion::Planar
                    )
            })
            .count();
        let mut slot = vec![0usize; joints.len()];
        let mut ops = Vec::new();
        let mut floating = Vec::new();
        for (i, j) in joints.iter().enumerate().skip(1) {
            if !needed[i] {
                continue;
            }
            let motion = match (j.motion, j.source) {
                (Motion::RevoluteX, _) => LaneMotion::RotAxis(0),
                (Motion::RevoluteY, _) => LaneMotion::RotAxis(1),
                (Motion::RevoluteZ, _) => LaneMotion::RotAxis(2),
                (Motion::Revolute(a), _) => LaneMotion::Rot(a),
                (Motion::PrismaticX, _) => LaneMotion::TransAxis(0),
                (Motion::PrismaticY, _) => LaneMotion::TransAxis(1),
                (Motion::PrismaticZ, _) => LaneMotion::TransAxis(2),
                (Motion::Prismatic(a), _) => LaneMotion::Trans(a),
                (Motion::Helical(a, p), _) => LaneMotion::Helical(a, p),
                (Motion::Planar, Source::Block { start }) => LaneMotion::Planar { start },
                (Motion::Floating(order), Source::Block { start }) => {
                    floating.push((start + 3, order, j.name.clone()));
                    LaneMotion::Floating { start, order }
                }
                (Motion::Ball(order), Source::Block { start }) => {
                    floating.push((start, order, j.name.clone()));
                    LaneMotion::Ball { start, order }
                }
                // Anything else has no motion: a fixed offset.
                _ => LaneMotion::TransAxis(usize::MAX),
            };
            // A joint's post transform (standard DH's `Tz(d)·Tx(a)·Rx(α)`)
            // is folded into its children's placements and its frames', so
            // that every joint is `parent · A · motion`. Only the Jacobian,
            // which reads the joint poses themselves, keeps it.
            let (pre, post) = if keep_all {
                (j.placement, j.post)
            } else {
                (joints[j.parent.0].post * j.placement, Transform::IDENTITY)
            };
            ops.push(Op {
                parent: slot[j.parent.0],
                pre: constant(&pre),
                quarter: quarter(&pre),
                motion,
                post: constant(&post),
                value: slot_of_value[i],
                src: 0,
                dst: 0,
            });
            slot[i] = ops.len();
        }
        // Distinct (joint pose, placement) pairs, grouped by the operation
        // whose pose they read (slot `i + 1` is operation `i`'s; 0 the base).
        let mut writes: Vec<(usize, FrameWrite)> = Vec::new();
        for (f, (j, placement)) in targets.iter().enumerate() {
            let (slot, placement) = (slot[*j], constant(placement));
            match writes
                .iter_mut()
                .find(|(_, w)| w.slot == slot && w.placement == placement)
            {
                Some((_, w)) => w.targets.push(f),
                None => writes.push((
                    slot,
                    FrameWrite {
                        slot,
                        placement,
                        targets: vec![f],
                    },
                )),
            }
        }
        writes.sort_by_key(|(after, _)| *after);
        let mut write_start = vec![0usize; ops.len() + 2];
        for (after, _) in &writes {
            write_start[after + 1] += 1;
        }
        for i in 1..write_start.len() {
            write_start[i] += write_start[i - 1];
        }
        let mut writes: Vec<FrameWrite> = writes.into_iter().map(|(_, w)| w).collect();
        let mut read = vec![false; ops.len() + 1];
        for (i, op) in ops.iter().enumerate() {
            if op.parent != i {
                read[op.parent] = true;
            }
        }
        // Buffer slots: the base, each kept pose, then two scratch slots
        // taken in turn by the poses only the next joint reads (and the
        // frames, which are written before the next joint runs).
        let kept = (0..ops.len()).filter(|&i| keep_all || read[i + 1]).count();
        let scratch = [kept + 1, kept + 2];
        let mut buffer = vec![0usize; ops.len() + 1];
        let (mut next, mut turn) = (1, 0);
        for (i, op) in ops.iter_mut().enumerate() {
            op.src = buffer[op.parent];
            op.dst = if keep_all || read[i + 1] {
                next += 1;
                next - 1
            } else {
                turn ^= 1;
                scratch[turn]
            };
            buffer[i + 1] = op.dst;
        }
        for w in &mut writes {
            w.slot = buffer[w.slot];
        }
        let slots = slot.iter().map(|&s| buffer[s]).collect();
        let world_slots = kept + 3;
        let values_len = values.len();
        let per_group = world_slots * std::mem::size_of::<P>()
            + (values_len + 2 * trig) * std::mem::size_of::<V>();
        let groups = (BLOCK_BYTES / per_group).clamp(1, MAX_GROUPS);
        Batch {
            nq: model.nq(),
            variable_names: model.variables().iter().map(|v| v.name.clone()).collect(),
            floating,
            values,
            trig,
            ops,
            slots,
            world_slots,
            groups,
            writes,
            write_start,
            frame_ids: frames.to_vec(),
            layout,
            // Only the joints evaluated can overflow an output: panda's
            // fingers, prismatic, do not move its hand.
            overflow_joints: crate::model::needs_overflow_check(
                joints
                    .iter()
                    .zip(&needed)
                    .filter(|(_, n)| **n)
                    .map(|(j, _)| j),
            )
            .then(|| {
                let on: Vec<usize> = frames.iter().map(|f| all[f.0].joint.0).collect();
                (std::sync::Arc::new(model.clone()), on)
            }),
            entry_bound: entry_bound(model, &needed),
        }
    }

    /// Whether some output of `qs` may be beyond `limit`: only then are the
    /// outputs scanned (a vectorised pass over `qs` decides).
    fn may_overflow(&self, qs: &[f64], limit: f64) -> bool {
        if self.overflow_joints.is_none() {
            return false;
        }
        let (a, b) = self.entry_bound;
        !(a + b * max_abs(qs) <= limit)
    }

    /// The first configuration (by row) of `out` (holding `first..` rows)
    /// with a value that is not finite or beyond [`kernel::MAX_MAGNITUDE`]
    /// (for `f32`, beyond its range), as the single-call path's
    /// [`FkError::NonFiniteResult`] naming the frame's joint. Only models
    /// that can overflow are checked.
    fn overflowing<T: InRange>(
        &self,
        qs: &[f64],
        out: &[T],
        first: usize,
    ) -> Result<(), BatchError> {
        let Some((model, on)) = &self.overflow_joints else {
            return Ok(());
        };
        let per_frame = self.layout.values();
        let per = self.values_per_configuration();
        if per == 0 {
            return Ok(());
        }
        match out.iter().position(|v| !v.in_range()) {
            None => Ok(()),
            Some(at) => {
                let row = at / per;
                let q = qs
                    .get(row * self.nq..(row + 1) * self.nq)
                    .unwrap_or_default();
                let joint = model.overflow_culprit(q, on[(at % per) / per_frame]);
                Err(BatchError::Row {
                    row: first + row,
                    source: FkError::NonFiniteResult {
                        joint: model.joints()[joint].name.clone(),
                    },
                })
            }
        }
    }

    /// Values per configuration (`model.nq()`).
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// The frames written, in output order.
    pub fn frames(&self) -> &[FrameId] {
        &self.frame_ids
    }

    /// What is written per frame.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Values written per configuration: frames × [`Layout::values`].
    pub fn values_per_configuration(&self) -> usize {
        self.frame_ids.len() * self.layout.values()
    }

    /// Length of the output for `n` configurations.
    pub fn output_len(&self, n: usize) -> usize {
        n.saturating_mul(self.values_per_configuration())
    }

    /// Number of configurations in `qs`, checking both buffers' lengths.
    fn check_lengths(&self, qs: &[f64], out_len: usize) -> Result<usize, BatchError> {
        let n = if self.nq == 0 {
            // A robot without joint values: the output says how many.
            out_len / self.values_per_configuration().max(1)
        } else {
            if !qs.len().is_multiple_of(self.nq) {
                return Err(BatchError::ConfigurationsLength {
                    nq: self.nq,
                    got: qs.len(),
                });
            }
            qs.len() / self.nq
        };
        let expected =
            n.checked_mul(self.values_per_configuration())
                .ok_or(BatchError::TooLarge {
                    configurations: n,
                    nq: self.nq,
                })?;
        if out_len != expected {
            return Err(BatchError::OutputLength {
                expected,
                got: out_len,
                configurations: n,
                frames: self.frame_ids.len(),
                per_frame: self.layout.values(),
            });
        }
        Ok(n)
    }

    /// The first invalid configuration among `qs` (rows numbered from `first`).
    /// The first row of `qs` (and the joint) with a zero quaternion.
    fn first_zero_quaternion<'a>(&'a self, qs: &[f64]) -> Option<(usize, &'a str)> {
        if self.floating.is_empty() {
            return None;
        }
        qs.chunks_exact(self.nq).enumerate().find_map(|(r, q)| {
            self.floating
                .iter()
                .find(|(at, _, _)| is_zero_quaternion(&q[*at..*at + 4]))
                .map(|(_, _, name)| (r, name.as_str()))
        })
    }

    fn validate(&self, qs: &[f64], first: usize) -> Result<(), BatchError> {
        if self.nq == 0 {
            return Ok(());
        }
        // One vectorisable pass finds whether any value is bad; rows are
        // searched only then.
        if crate::math::all_finite(qs) {
            // Every value is finite: only a zero quaternion can be wrong.
            if let Some((r, name)) = self.first_zero_quaternion(qs) {
                return Err(BatchError::Row {
                    row: first + r,
                    source: FkError::ZeroQuaternion(name.to_string()),
                });
            }
            return Ok(());
        }
        for (r, q) in qs.chunks_exact(self.nq).enumerate() {
            if q.iter().all(|v| v.is_finite()) {
                let zero = self
                    .floating
                    .iter()
                    .find(|(at, _, _)| is_zero_quaternion(&q[*at..*at + 4]));
                if let Some((_, _, name)) = zero {
                    return Err(BatchError::Row {
                        row: first + r,
                        source: FkError::ZeroQuaternion(name.clone()),
                    });
                }
                continue;
            }
            let index = q.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return Err(BatchError::Row {
                row: first + r,
                source: FkError::NonFinite {
                    index,
                    name: self.variable_names.get(index).cloned().unwrap_or_default(),
                },
            });
        }
        Ok(())
    }

    /// Evaluates every configuration of `qs` (row-major `N × nq`) into
    /// `out` (`N × frames × values`, see the module docs).
    ///
    /// # Errors
    /// [`BatchError`] for wrong lengths or an invalid configuration (the
    /// first one, by row); `out` is then left untouched. A configuration
    /// whose pose overflows (a prismatic value of 1e308; only models that
    /// can overflow are checked) is found after the evaluation:
    /// [`BatchError::Row`] with [`FkError::NonFiniteResult`], as the
    /// single call says it, and `out` holds unspecified values.
    pub fn run(&self, work: &mut BatchData, qs: &[f64], out: &mut [f64]) -> Result<(), BatchError> {
        self.run_into(work, qs, out)
    }

    /// [`Batch::run`] with the output in `f32`: each value is the `f64`
    /// result rounded to the nearest `f32` (relative error ≤ 2⁻²⁴ ≈ 6·10⁻⁸:
    /// 0.06 µm on a 1 m arm), while the arithmetic stays in `f64`. Half the
    /// bytes to store, which is what limits the every-frame output of a
    /// large robot, and what GPU and learning code usually takes.
    ///
    /// # Errors
    /// As [`Batch::run`].
    pub fn run_f32(
        &self,
        work: &mut BatchData,
        qs: &[f64],
        out: &mut [f32],
    ) -> Result<(), BatchError> {
        self.run_into(work, qs, out)
    }

    fn run_into<T: Element>(
        &self,
        work: &mut BatchData,
        qs: &[f64],
        out: &mut [T],
    ) -> Result<(), BatchError> {
        let n = self.check_lengths(qs, out.len())?;
        self.validate(qs, 0)?;
        if !work.fits(self) {
            *work = BatchData::new(self);
        }
        self.eval(work, qs, out, n);
        self.check_overflow(qs, out)
    }

    /// After a run: the first configuration of `out` whose pose overflowed,
    /// when any can have (out of line: the run's own code stays as it was).
    #[inline(never)]
    fn check_overflow<T: InRange>(&self, qs: &[f64], out: &[T]) -> Result<(), BatchError> {
        if !self.may_overflow(qs, T::LIMIT) {
            return Ok(());
        }
        self.overflowing(qs, out, 0)
    }

    /// [`Batch::run`] over rayon's thread pool (feature `parallel`, on by default). The result is bit-identical
    /// to [`Batch::run`] whatever the number of threads: every configuration
    /// is evaluated by the same code, independently of the others.
    ///
    /// # Errors
    /// As [`Batch::run`] (the invalid configuration reported is the first by row).
    #[cfg(feature = "parallel")]
    pub fn run_parallel(&self, qs: &[f64], out: &mut [f64]) -> Result<(), BatchError> {
        self.run_parallel_into(qs, out)
    }

    /// [`Batch::run_f32`] over rayon's thread pool, bit-identical to it for
    /// any number of threads.
    ///
    /// # Errors
    /// As [`Batch::run`].
    #[cfg(feature = "parallel")]
    pub fn run_parallel_f32(&self, qs: &[f64], out: &mut [f32]) -> Result<(), BatchError> {
        self.run_parallel_into(qs, out)
    }

    #[cfg(feature = "parallel")]
    fn run_parallel_into<T: Element>(&self, qs: &[f64], out: &mut [T]) -> Result<(), BatchError> {
        let n = self.check_lengths(qs, out.len())?;
        if n == 0 {
            return Ok(());
        }
        let per = self.values_per_configuration();
        if self.nq > 0 {
            qs.par_chunks(CHUNK * self.nq)
                .enumerate()
                .map(|(c, chunk)| self.validate(chunk, c * CHUNK))
                .find_first(|r| r.is_err())
                .unwrap_or(Ok(()))?;
        }
        if per == 0 {
            return Ok(());
        }
        let nq = self.nq;
        out.par_chunks_mut(CHUNK * per).enumerate().for_each_init(
            || BatchData::new(self),
            |work, (c, o)| {
                let rows = o.len() / per;
                let q = &qs[(c * CHUNK * nq).min(qs.len())..][..rows * nq];
                self.eval(work, q, o, rows);
            },
        );
        self.check_overflow(qs, out)
    }

    /// Dispatches to the widest instruction set the CPU has.
    fn eval<T: Element>(&self, work: &mut BatchData, qs: &[f64], out: &mut [T], n: usize) {
        dispatch(Job {
            batch: self,
            work,
            qs,
            out: Some(out),
            n,
        });
    }

    /// The joint poses of one block of up to [`LANES`] rows, for the batched Jacobian.
    fn eval_block_world(&self, work: &mut BatchData, qs: &[f64], rows: usize) {
        dispatch(Job::<f64> {
            batch: self,
            work,
            qs,
            out: None,
            n: rows,
        });
    }

    /// Lane `lane` of the pose in slot `slot` after [`Batch::eval_block_world`].
    fn world_pose(&self, work: &BatchData, slot: usize, lane: usize) -> Transform {
        let p = &work.world[slot * self.groups];
        let g = |k: usize| p[k][lane];
        Transform {
            rotation: crate::math::Rotation([
                [g(0), g(1), g(2)],
                [g(4), g(5), g(6)],
                [g(8), g(9), g(10)],
            ]),
            translation: [g(3), g(7), g(11)],
        }
    }
}

/// Batched frame Jacobians: for each of `N` configurations the 6 × `ncols`
/// Jacobian of one frame, as [`crate::jacobian::frame_jacobian`] computes it
/// (rows `[v; ω]`, row-major; `ncols` is `nq` for
/// [`Columns::Configuration`], `nv` for [`Columns::Velocity`]), written
/// one after another into a caller-owned slice of `N × 6 × ncols` values.
///
/// The poses of the frame's support are evaluated in lanes as by [`Batch`];
/// the columns are then filled per configuration by the single-call code.
#[derive(Clone, Debug)]
pub struct BatchJacobian {
    model: Model,
    batch: Batch,
    frame: FrameId,
    reference: Reference,
    columns: Columns,
    ncols: usize,
    /// The frame's joint.
    joint: JointId,
    /// The support of the frame's joint (model joint ids).
    support: Vec<usize>,
}

/// Per-thread buffers of a [`BatchJacobian`].
#[derive(Clone, Debug)]
pub struct BatchJacobianData {
    work: BatchData,
    data: Data,
    jac: Jacobian,
}

impl BatchJacobianData {
    /// Buffers sized for `j`.
    pub fn new(j: &BatchJacobian) -> Self {
        BatchJacobianData {
            work: BatchData::new(&j.batch),
            data: Data::new(&j.model),
            jac: Jacobian::with_columns(&j.model, j.reference, j.columns),
        }
    }
}

impl BatchJacobian {
    /// Jacobians of `frame` in `reference`, with `columns` (a copy of the
    /// model is kept).
    ///
    /// # Errors
    /// [`BatchError::UnknownFrame`] for a frame id beyond the model.
    pub fn new(
        model: &Model,
        frame: FrameId,
        reference: Reference,
        columns: Columns,
    ) -> Result<Self, BatchError> {
        // Checks the frame id; every pose of the chain is then kept.
        Batch::new(model, &[frame], Layout::Position)?;
        let batch = Batch::build(model, &[frame], Layout::Position, true);
        let joint = model.frames()[frame.0].joint;
        let support = model
            .support(joint)
            .map_err(|_| BatchError::UnknownFrame {
                frame: frame.0,
                count: model.frames().len(),
            })?
            .into_iter()
            .map(|j| j.0)
            .collect();
        let ncols = Jacobian::with_columns(model, reference, columns).ncols();
        Ok(BatchJacobian {
            model: model.clone(),
            batch,
            frame,
            reference,
            columns,
            ncols,
            joint,
            support,
        })
    }

    /// Columns of each Jacobian.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Values per configuration (`nq` of the model).
    pub fn nq(&self) -> usize {
        self.batch.nq
    }

    /// Length of the output for `n` configurations: `n × 6 × ncols`.
    pub fn output_len(&self, n: usize) -> usize {
        n.saturating_mul(6 * self.ncols)
    }

    fn check(&self, qs: &[f64], out: &[f64]) -> Result<usize, BatchError> {
        let per = 6 * self.ncols;
        let n = if self.batch.nq == 0 {
            out.len() / per.max(1)
        } else {
            if !qs.len().is_multiple_of(self.batch.nq) {
                return Err(BatchError::ConfigurationsLength {
                    nq: self.batch.nq,
                    got: qs.len(),
                });
            }
            qs.len() / self.batch.nq
        };
        if out.len() != self.output_len(n) {
            return Err(BatchError::OutputLength {
                expected: self.output_len(n),
                got: out.len(),
                configurations: n,
                frames: 1,
                per_frame: per,
            });
        }
        self.batch.validate(qs, 0)?;
        Ok(n)
    }

    /// Fills `out` (`N × 6 × ncols`) with the Jacobian of every configuration of `qs`.
    ///
    /// # Errors
    /// As [`Batch::run`]; `out` is then left untouched.
    pub fn run(
        &self,
        work: &mut BatchJacobianData,
        qs: &[f64],
        out: &mut [f64],
    ) -> Result<(), BatchError> {
        let n = self.check(qs, out)?;
        self.eval(work, qs, out, n, 0)
    }

    /// [`BatchJacobian::run`] over rayon's thread pool; bit-identical to it
    /// for any number of threads.
    ///
    /// # Errors
    /// As [`BatchJacobian::run`].
    #[cfg(feature = "parallel")]
    pub fn run_parallel(&self, qs: &[f64], out: &mut [f64]) -> Result<(), BatchError> {
        let n = self.check(qs, out)?;
        let per = 6 * self.ncols;
        if n == 0 || per == 0 {
            return Ok(());
        }
        let nq = self.batch.nq;
        out.par_chunks_mut(CHUNK * per)
            .enumerate()
            .map_init(
                || BatchJacobianData::new(self),
                |work, (c, o)| {
                    let rows = o.len() / per;
                    let q = &qs[(c * CHUNK * nq).min(qs.len())..][..rows * nq];
                    self.eval(work, q, o, rows, c * CHUNK)
                },
            )
            .find_first(|r| r.is_err())
            .unwrap_or(Ok(()))
    }

    fn eval(
        &self,
        work: &mut BatchJacobianData,
        qs: &[f64],
        out: &mut [f64],
        n: usize,
        first: usize,
    ) -> Result<(), BatchError> {
        let nq = self.batch.nq;
        let per = 6 * self.ncols;
        let mut row = 0;
        while row < n {
            let rows = (n - row).min(LANES);
            self.batch
                .eval_block_world(&mut work.work, &qs[row * nq..(row + rows) * nq], rows);
            for l in 0..rows {
                let r = row + l;
                let q = &qs[r * nq..(r + 1) * nq];
                let (batch, wk) = (&self.batch, &work.work);
                work.data.set_chain(q, self.joint, &self.support, |j| {
                    batch.world_pose(wk, batch.slots[j], l)
                });
                crate::jacobian::frame_jacobian(
                    &self.model,
                    &work.data,
                    q,
                    self.frame,
                    &mut work.jac,
                )
                .map_err(|source| BatchError::Jacobian {
                    row: first + r,
                    source,
                })?;
                out[r * per..(r + 1) * per].copy_from_slice(work.jac.as_slice());
            }
            row += rows;
        }
        Ok(())
    }
}

/// One evaluation: every block into `out`, or (without `out`) the joint
/// poses of a single block left in `work`.
struct Job<'a, T> {
    batch: &'a Batch,
    work: &'a mut BatchData,
    qs: &'a [f64],
    out: Option<&'a mut [T]>,
    n: usize,
}

impl<T: Element> Job<'_, T> {
    #[inline(always)]
    fn run<F: MulAdd>(self, isa: F) {
        match self.out {
            Some(out) => eval_blocks(isa, self.batch, self.work, self.qs, out, self.n),
            None => block::<F, T>(isa, self.batch, self.work, self.qs, self.n, None),
        }
    }
}

/// [`Job::run`] with fused multiply-adds, inlined into an AVX2/FMA
/// context ([`crate::simd::avx2`]; `call` must be `inline(always)` for the
/// features to apply).
#[cfg(all(target_arch = "x86_64", feature = "simd"))]
struct Avx2Job<'a, T>(Job<'a, T>);

#[cfg(all(target_arch = "x86_64", feature = "simd"))]
impl<T: Element> crate::simd::Avx2Fn for Avx2Job<'_, T> {
    type Output = ();
    #[inline(always)]
    fn call<const AVX512: bool>(self, simd: pulp::x86::V3) {
        self.0.run(Fused::<AVX512>(simd))
    }
}

/// Writes `v` into every entry of `out` with the vector stores the
/// evaluation uses (AVX2's 32-byte stores where the CPU has them): the
/// stores of [`Batch::run`] without its arithmetic, which `fkin bench
/// --batch` times as the floor of an every-frame output.
#[doc(hidden)]
pub fn store_only(out: &mut [f64], v: f64) {
    #[cfg(all(target_arch = "x86_64", feature = "simd"))]
    let (out, v) = {
        struct Fill<'a>(&'a mut [f64], f64);
        impl crate::simd::Avx2Fn for Fill<'_> {
            type Output = ();
            #[inline(always)]
            fn call<const AVX512: bool>(self, _: pulp::x86::V3) {
                fill_lanes(self.0, self.1);
            }
        }
        match crate::simd::avx2(Fill(out, v)) {
            Ok(()) => return,
            Err(Fill(out, v)) => (out, v),
        }
    };
    fill_lanes(out, v);
}

#[inline(always)]
fn fill_lanes(out: &mut [f64], v: f64) {
    let mut groups = out.chunks_exact_mut(LANES);
    for c in &mut groups {
        c.copy_from_slice(&[v; LANES]);
    }
    groups.into_remainder().fill(v);
}

/// The instruction set the batch runs with on this CPU:
/// `"AVX2+FMA in AVX-512 registers"`, `"AVX2+FMA"` (x86-64, see
/// [`crate::simd`]), `"NEON+FMA"` or `"portable"` (always on x86-64
/// without the `simd` feature).
pub fn instruction_set() -> &'static str {
    #[cfg(target_arch = "aarch64")]
    return "NEON+FMA";
    #[allow(unreachable_code)]
    crate::simd::current().name()
}

/// Runs `job` with AVX2 and FMA where the CPU has them (and the `simd`
/// feature is on; in AVX-512 registers where it has those too), else
/// portably.
fn dispatch<T: Element>(job: Job<'_, T>) {
    #[cfg(all(target_arch = "x86_64", feature = "simd"))]
    let job = match crate::simd::avx2(Avx2Job(job)) {
        Ok(()) => return,
        Err(Avx2Job(job)) => job,
    };
    // Every aarch64 CPU has NEON and FMA.
    #[cfg(target_arch = "aarch64")]
    return job.run(Fused);
    #[allow(unreachable_code)]
    job.run(Plain)
}

/// The number type of an output: `f64`, or `f32` rounded from the `f64`
/// results.
trait Element: InRange + Copy + Send + Sync + 'static {
    /// The bottom row of a 4 × 4 pose.
    const LAST_ROW: [Self; 4];
    /// Four values, rounded to nearest, at once (one conversion instruction for `f32`).
    fn from_row(r: [f64; 4]) -> [Self; 4];
}

/// The range of an output type, for the overflow check after a run.
trait InRange: Copy + Send + Sync {
    /// Finite and within what the single-call path accepts.
    fn in_range(self) -> bool;
    /// A bound on pose entries below which every output is in range.
    const LIMIT: f64;
}

impl Element for f64 {
    const LAST_ROW: [f64; 4] = [0.0, 0.0, 0.0, 1.0];
    #[inline(always)]
    fn from_row(r: [f64; 4]) -> [f64; 4] {
        r
    }
}

impl InRange for f64 {
    fn in_range(self) -> bool {
        self.abs() <= crate::kernel::MAX_MAGNITUDE
    }
    const LIMIT: f64 = crate::kernel::MAX_MAGNITUDE;
}

impl Element for f32 {
    const LAST_ROW: [f32; 4] = [0.0, 0.0, 0.0, 1.0];
    #[inline(always)]
    fn from_row(r: [f64; 4]) -> [f32; 4] {
        [r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32]
    }
}

impl InRange for f32 {
    fn in_range(self) -> bool {
        self.is_finite()
    }
    const LIMIT: f64 = 1e37;
}

/// Multiply-add as the evaluation does it: fused where the CPU has FMA;
/// and the one cross-lane operation, a 4 × 4 transpose.
trait MulAdd: Copy {
    fn mul_add(a: f64, b: f64, c: f64) -> f64;

    /// `[a, b, c, d]` (one entry of four lanes each) → per lane `l` the
    /// row `[a_l, b_l, c_l, d_l]`.
    #[inline(always)]
    fn transpose4(self, a: V, b: V, c: V, d: V) -> [V; 4] {
        let mut t = [[0.0; 4]; 4];
        for (l, row) in t.iter_mut().enumerate() {
            *row = [a[l], b[l], c[l], d[l]];
        }
        t
    }
}

/// `a · b + c` in one rounding (an FMA instruction); AVX2 shuffles.
/// `AVX512`: which context it runs in (see [`crate::simd::Avx2Fn`]), so
/// that the two contexts share no function.
#[cfg(all(target_arch = "x86_64", feature = "simd"))]
#[derive(Clone, Copy)]
struct Fused<const AVX512: bool>(pulp::x86::V3);
#[cfg(all(target_arch = "x86_64", feature = "simd"))]
impl<const AVX512: bool> MulAdd for Fused<AVX512> {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }

    /// Two unpacks and two lane permutes per pair of rows. Written as
    /// plain array code instead, the compiler sees every lane extracted
    /// and evaluates the whole pose lane by lane, in scalar code.
    #[inline(always)]
    fn transpose4(self, a: V, b: V, c: V, d: V) -> [V; 4] {
        use pulp::cast;
        let avx = self.0.avx;
        let (a, b, c, d) = (cast(a), cast(b), cast(c), cast(d));
        // [a0 b0 a2 b2], [a1 b1 a3 b3], [c0 d0 c2 d2], [c1 d1 c3 d3].
        let ab0 = avx._mm256_unpacklo_pd(a, b);
        let ab1 = avx._mm256_unpackhi_pd(a, b);
        let cd0 = avx._mm256_unpacklo_pd(c, d);
        let cd1 = avx._mm256_unpackhi_pd(c, d);
        [
            cast(avx._mm256_permute2f128_pd::<0x20>(ab0, cd0)),
            cast(avx._mm256_permute2f128_pd::<0x20>(ab1, cd1)),
            cast(avx._mm256_permute2f128_pd::<0x31>(ab0, cd0)),
            cast(avx._mm256_permute2f128_pd::<0x31>(ab1, cd1)),
        ]
    }
}

/// `a · b + c` in one rounding (an FMA instruction).
#[cfg(target_arch = "aarch64")]
#[derive(Clone, Copy)]
struct Fused;
#[cfg(target_arch = "aarch64")]
impl MulAdd for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

/// `a · b + c` in two roundings (no FMA: a libm call would be slow).
#[derive(Clone, Copy)]
struct Plain;
impl MulAdd for Plain {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

#[inline(always)]
fn splat(x: f64) -> V {
    [x; LANES]
}

#[inline(always)]
fn identity() -> P {
    let mut p = [[0.0; LANES]; 12];
    p[0] = splat(1.0);
    p[5] = splat(1.0);
    p[10] = splat(1.0);
    p
}

/// `a · b + c`, lane-wise.
#[inline(always)]
fn fma<F: MulAdd>(a: V, b: V, c: V) -> V {
    let mut r = [0.0; LANES];
    for l in 0..LANES {
        r[l] = F::mul_add(a[l], b[l], c[l]);
    }
    r
}

/// `a · k + c`, lane-wise, `k` a constant.
#[inline(always)]
fn fmk<F: MulAdd>(a: V, k: f64, c: V) -> V {
    fma::<F>(a, splat(k), c)
}

#[inline(always)]
fn mul(a: V, b: V) -> V {
    let mut r = [0.0; LANES];
    for l in 0..LANES {
        r[l] = a[l] * b[l];
    }
    r
}

#[inline(always)]
fn mulk(a: V, k: f64) -> V {
    mul(a, splat(k))
}

#[inline(always)]
fn add(a: V, b: V) -> V {
    let mut r = [0.0; LANES];
    for l in 0..LANES {
        r[l] = a[l] + b[l];
    }
    r
}

#[inline(always)]
fn sub(a: V, b: V) -> V {
    let mut r = [0.0; LANES];
    for l in 0..LANES {
        r[l] = a[l] - b[l];
    }
    r
}

#[inline(always)]
fn div(a: V, b: V) -> V {
    let mut r = [0.0; LANES];
    for l in 0..LANES {
        r[l] = a[l] / b[l];
    }
    r
}

/// `p = p · c`, `c` a constant pose. The coordinate axis of
/// [`Const::Axis`] becomes a compile-time constant, so every index below is
/// static and the pose stays in registers.
#[inline(always)]
fn mul_pc<F: MulAdd>(p: &mut P, c: &Const) {
    match c {
        Const::General(m) => {
            for r in 0..3 {
                mul_pc_row::<F>(p, r, m);
            }
        }
        Const::Axis { k: 0, r, t } => mul_axis::<F, 0>(p, r, t),
        Const::Axis { k: 1, r, t } => mul_axis::<F, 1>(p, r, t),
        Const::Axis { r, t, .. } => mul_axis::<F, 2>(p, r, t),
        Const::Translation(t) => translate::<F>(p, t),
    }
}

/// `p = p · c` for a placement of `N` quarter turns about axis
/// `K`: with `R_ii = R_jj = c` and `R_ji = −R_ij = s` exactly 0 or ±1, the
/// columns `a_i c + a_j s` and `a_j c − a_i s` are `a_j` and `−a_i` (N =
/// 1), `−a_i` and `−a_j` (N = 2), `−a_j` and `a_i` (N = 3): the products
/// of [`mul_axis`] without the terms that are exactly zero.
#[inline(always)]
fn mul_quarter<F: MulAdd, const K: usize, const N: usize>(p: &mut P, t: &[f64; 3]) {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let neg = |v: V| -> V { std::array::from_fn(|l| -v[l]) };
    for r in 0..3 {
        let a = [p[4 * r], p[4 * r + 1], p[4 * r + 2], p[4 * r + 3]];
        p[4 * r + 3] = translate_row::<F>(a, t);
        let (ai, aj) = (a[i], a[j]);
        (p[4 * r + i], p[4 * r + j]) = match N {
            1 => (aj, neg(ai)),
            2 => (neg(ai), neg(aj)),
            _ => (neg(aj), ai),
        };
    }
}

/// `p = p · Trans(t)`.
#[inline(always)]
fn translate<F: MulAdd>(p: &mut P, t: &[f64; 3]) {
    for r in 0..3 {
        let a = [p[4 * r], p[4 * r + 1], p[4 * r + 2], p[4 * r + 3]];
        p[4 * r + 3] = translate_row::<F>(a, t);
    }
}

/// `p = p · c` for a [`Const::Axis`] about axis `K`.
#[inline(always)]
fn mul_axis<F: MulAdd, const K: usize>(p: &mut P, m: &[f64; 4], t: &[f64; 3]) {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    for r in 0..3 {
        let a = [p[4 * r], p[4 * r + 1], p[4 * r + 2], p[4 * r + 3]];
        p[4 * r + 3] = translate_row::<F>(a, t);
        // Column i: a_i R_ii + a_j R_ji; column j: a_i R_ij + a_j R_jj.
        let (ai, aj) = (a[i], a[j]);
        p[4 * r + i] = fmk::<F>(aj, m[2], mulk(ai, m[0]));
        p[4 * r + j] = fmk::<F>(aj, m[3], mulk(ai, m[1]));
    }
}

/// Row `a` of a pose times the point `t`.
#[inline(always)]
fn translate_row<F: MulAdd>(a: [V; 4], t: &[f64; 3]) -> V {
    let x = fmk::<F>(a[0], t[0], a[3]);
    let x = fmk::<F>(a[1], t[1], x);
    fmk::<F>(a[2], t[2], x)
}

/// Row `r` of `p` times the constant pose `c` (3 × 4 row-major), in place.
#[inline(always)]
fn mul_pc_row<F: MulAdd>(p: &mut P, r: usize, c: &[f64; 12]) {
    let a = [p[4 * r], p[4 * r + 1], p[4 * r + 2], p[4 * r + 3]];
    for k in 0..3 {
        let t = mulk(a[0], c[k]);
        let t = fmk::<F>(a[1], c[4 + k], t);
        p[4 * r + k] = fmk::<F>(a[2], c[8 + k], t);
    }
    let t = fmk::<F>(a[0], c[3], a[3]);
    let t = fmk::<F>(a[1], c[7], t);
    p[4 * r + 3] = fmk::<F>(a[2], c[11], t);
}

/// `p · m`, both in lanes.
#[inline(always)]
fn mul_pp<F: MulAdd>(p: &P, m: &P) -> P {
    let mut o = [[0.0; LANES]; 12];
    for r in 0..3 {
        let (a0, a1, a2, a3) = (p[4 * r], p[4 * r + 1], p[4 * r + 2], p[4 * r + 3]);
        for k in 0..3 {
            let t = mul(a0, m[k]);
            let t = fma::<F>(a1, m[4 + k], t);
            o[4 * r + k] = fma::<F>(a2, m[8 + k], t);
        }
        let t = fma::<F>(a0, m[3], a3);
        let t = fma::<F>(a1, m[7], t);
        o[4 * r + 3] = fma::<F>(a2, m[11], t);
    }
    o
}

/// `p · R` for a rotation `R` in lanes (the translation column is kept).
#[inline(always)]
fn mul_rot<F: MulAdd>(p: &mut P, m: &[V; 9]) {
    for r in 0..3 {
        let (a0, a1, a2) = (p[4 * r], p[4 * r + 1], p[4 * r + 2]);
        for k in 0..3 {
            let t = mul(a0, m[k]);
            let t = fma::<F>(a1, m[3 + k], t);
            p[4 * r + k] = fma::<F>(a2, m[6 + k], t);
        }
    }
}

/// `p · R_axis(θ)`: mixes two rotation columns.
#[inline(always)]
fn post_rot<F: MulAdd>(p: &mut P, axis: usize, s: V, c: V) {
    match axis {
        0 => post_rot_axis::<F, 0>(p, s, c),
        1 => post_rot_axis::<F, 1>(p, s, c),
        _ => post_rot_axis::<F, 2>(p, s, c),
    }
}

/// [`post_rot`] about axis `K`: Rx mixes columns (1, 2), Ry (2, 0), Rz
/// (0, 1): (u, w) → (u c + w s, w c − u s).
#[inline(always)]
fn post_rot_axis<F: MulAdd, const K: usize>(p: &mut P, s: V, c: V) {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    for r in 0..3 {
        let (u, w) = (p[4 * r + i], p[4 * r + j]);
        p[4 * r + i] = fma::<F>(u, c, mul(w, s));
        p[4 * r + j] = sub(mul(w, c), mul(u, s));
    }
}

/// `p · Trans(d e_K)`: column `K` times `d` added to the translation.
#[inline(always)]
fn post_trans_axis<F: MulAdd, const K: usize>(p: &mut P, d: V) {
    for r in 0..3 {
        p[4 * r + 3] = fma::<F>(p[4 * r + K], d, p[4 * r + 3]);
    }
}

/// `p · Trans(d)` for a translation `d` in lanes.
#[inline(always)]
fn post_trans<F: MulAdd>(p: &mut P, d: [V; 3]) {
    for r in 0..3 {
        let t = fma::<F>(p[4 * r], d[0], p[4 * r + 3]);
        let t = fma::<F>(p[4 * r + 1], d[1], t);
        p[4 * r + 3] = fma::<F>(p[4 * r + 2], d[2], t);
    }
}

/// Rodrigues: `R = c I + s [a]× + (1 − c) a aᵀ`, row-major.
#[inline(always)]
fn axis_rotation<F: MulAdd>(a: [f64; 3], s: V, c: V) -> [V; 9] {
    let one_c = sub(splat(1.0), c);
    let mut m = [[0.0; LANES]; 9];
    for i in 0..3 {
        for j in 0..3 {
            let sym = mulk(one_c, a[i] * a[j]);
            m[3 * i + j] = if i == j {
                fma::<F>(splat(1.0), c, sym)
            } else {
                sym
            };
        }
    }
    // [a]× = [[0, −a2, a1], [a2, 0, −a0], [−a1, a0, 0]].
    m[1] = fmk::<F>(s, -a[2], m[1]);
    m[2] = fmk::<F>(s, a[1], m[2]);
    m[3] = fmk::<F>(s, a[2], m[3]);
    m[5] = fmk::<F>(s, -a[0], m[5]);
    m[6] = fmk::<F>(s, -a[1], m[6]);
    m[7] = fmk::<F>(s, a[0], m[7]);
    m
}

/// Sine and cosine of each lane, in the portable arithmetic (each
/// multiply-add rounded twice). The batch itself uses the same formulas
/// with fused multiply-adds where the CPU has them. Both are within
/// 2.3e-16 of the standard library's values for every finite input (see
/// the module docs); no branch unless a lane has |x| ≥ 1e5 or is not
/// finite.
pub fn sin_cos_lanes(x: [f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    sin_cos_n::<Plain, LANES>(x)
}

/// [`sin_cos_lanes`] for `N` lanes with the multiply-adds of `F`, the
/// lanes with |x| ≥ 1e5 or not finite taken from the standard library.
#[inline(always)]
fn sin_cos_n<F: MulAdd, const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let (mut sin, mut cos, big) = sin_cos_fast::<F, N>(x);
    if big {
        exact_sin_cos(&x, &mut sin, &mut cos);
    }
    (sin, cos)
}

/// The fast path of [`sin_cos_n`]: the Cody–Waite reduction and minimax
/// polynomials of [`crate::math::sin_cos`], in Horner form (one
/// multiply-add per coefficient), and the quadrant chosen by selects.
/// Written lane by lane; the compiler turns the loop into vector code, and
/// with `N` = 16 (four registers) each constant is loaded once for all.
/// Also says whether a lane has |x| ≥ 1e5 or is not finite, whose values
/// here are meaningless; the caller fixes those lanes after its loop, so
/// that the results go straight from registers to its buffers.
#[inline(always)]
fn sin_cos_fast<F: MulAdd, const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N], bool) {
    use crate::math::trig::*;
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    let mut big = false;
    for l in 0..N {
        let x = x[l];
        big |= !(x.abs() < crate::math::SIN_COS_FAST_LIMIT);
        // Round x·2/π to the nearest integer n with the 1.5·2⁵² shift; the
        // low mantissa bits then hold n in two's complement.
        let shifted = F::mul_add(x, INV_PIO2, SHIFT);
        let n = shifted - SHIFT;
        let k = shifted.to_bits();
        let r = F::mul_add(n, -PIO2_1, x);
        let r = F::mul_add(n, -PIO2_2, r);
        let r = F::mul_add(n, -PIO2_3, r);
        let z = r * r;
        let ps = F::mul_add(z, S6, S5);
        let ps = F::mul_add(z, ps, S4);
        let ps = F::mul_add(z, ps, S3);
        let ps = F::mul_add(z, ps, S2);
        let ps = F::mul_add(z, ps, S1);
        let s = F::mul_add(r * z, ps, r);
        let pc = F::mul_add(z, C6, C5);
        let pc = F::mul_add(z, pc, C4);
        let pc = F::mul_add(z, pc, C3);
        let pc = F::mul_add(z, pc, C2);
        let pc = F::mul_add(z, pc, C1);
        // cos = 1 − z/2 + z²·pc, with the rounding of 1 − z/2 carried.
        let hz = 0.5 * z;
        let w = 1.0 - hz;
        let c = w + F::mul_add(z * z, pc, (1.0 - w) - hz);
        // Quadrant n mod 4 → (s, c), (c, −s), (−s, −c), (−c, s): a select
        // (one blend each) on n's low bit, then the signs.
        let (s, c) = if k & 1 != 0 { (c, s) } else { (s, c) };
        sin[l] = f64::from_bits(s.to_bits() ^ ((k & 2) << 62));
        cos[l] = f64::from_bits(c.to_bits() ^ ((k.wrapping_add(1) & 2) << 62));
    }
    (sin, cos, big)
}

/// Sines and cosines of the lane groups `vals` into `sin` and `cos`, four
/// groups at a time (with two, the polynomials' latency showed: 41 % of
/// panda's batched hand pose sat in this loop), then two, then one, with
/// the standard library's values for the lanes the fast path does not
/// take, fixed after the loop.
#[inline(always)]
fn sin_cos_groups<F: MulAdd>(vals: &[V], sin: &mut [V], cos: &mut [V]) {
    let groups = vals.len().min(sin.len()).min(cos.len());
    let mut big = false;
    let mut g = 0;
    while g + 4 <= groups {
        big |= sin_cos_step::<F, 4, { 4 * LANES }>(vals, sin, cos, g);
        g += 4;
    }
    while g + 2 <= groups {
        big |= sin_cos_step::<F, 2, { 2 * LANES }>(vals, sin, cos, g);
        g += 2;
    }
    if g < groups {
        big |= sin_cos_step::<F, 1, LANES>(vals, sin, cos, g);
    }
    if big {
        for ((x, s), c) in vals.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            exact_sin_cos(x, s, c);
        }
    }
}

/// One step of [`sin_cos_groups`]: the `K` groups from `g` (`N` = `K` ·
/// [`LANES`] lanes); whether a lane needs the standard library.
#[inline(always)]
fn sin_cos_step<F: MulAdd, const K: usize, const N: usize>(
    vals: &[V],
    sin: &mut [V],
    cos: &mut [V],
    g: usize,
) -> bool {
    let x: [f64; N] = std::array::from_fn(|l| vals[g + l / LANES][l % LANES]);
    let (s, c, big) = sin_cos_fast::<F, N>(x);
    for h in 0..K {
        sin[g + h] = std::array::from_fn(|l| s[h * LANES + l]);
        cos[g + h] = std::array::from_fn(|l| c[h * LANES + l]);
    }
    big
}

/// The standard library's sine and cosine for the lanes with |x| ≥ 1e5 or
/// not finite. Out of line, so that the compiler cannot speculate the
/// calls into the common path.
#[cold]
#[inline(never)]
fn exact_sin_cos<const N: usize>(x: &[f64; N], sin: &mut [f64; N], cos: &mut [f64; N]) {
    for l in 0..N {
        if !(x[l].abs() < crate::math::SIN_COS_FAST_LIMIT) {
            (sin[l], cos[l]) = x[l].sin_cos();
        }
    }
}

/// Evaluates `n` configurations block by block (at most
/// `LANES · groups` rows each) and writes their frames.
#[inline(always)]
fn eval_blocks<F: MulAdd, T: Element>(
    isa: F,
    b: &Batch,
    work: &mut BatchData,
    qs: &[f64],
    out: &mut [T],
    n: usize,
) {
    let per = b.values_per_configuration();
    let (nq, block_rows) = (b.nq, LANES * b.groups);
    let mut row = 0;
    while row < n {
        let rows = (n - row).min(block_rows);
        let out = &mut out[row * per..(row + rows) * per];
        block(
            isa,
            b,
            work,
            &qs[row * nq..(row + rows) * nq],
            rows,
            Some(out),
        );
        row += rows;
    }
}

/// Lane `l` of group `g` reads row `LANES · g + l` (the last row for the
/// spare lanes of a partial group).
#[inline(always)]
fn lane_row(rows: usize, g: usize, l: usize) -> usize {
    (LANES * g + l).min(rows - 1)
}

/// Joint values, their sines and cosines, then the joint poses of the
/// `rows ≤ LANES · groups` configurations of `qs`, into `work`, and (with
/// `out`) their frames, each written right after its joint.
///
/// The loops run operation by operation, each over all lane groups of the
/// block: an operation is decoded once per block, its constants stay in
/// registers, and the lane groups are independent of each other, so the
/// processor overlaps their dependency chains.
#[inline(always)]
fn block<F: MulAdd, T: Element>(
    isa: F,
    b: &Batch,
    work: &mut BatchData,
    qs: &[f64],
    rows: usize,
    mut out: Option<&mut [T]>,
) {
    let (nq, gs, groups) = (b.nq, b.groups, rows.div_ceil(LANES));
    let BatchData {
        world,
        values,
        sin,
        cos,
    } = work;
    // Joint values, exactly as the single-call path forms them (a product
    // and a sum, not fused), value by value, each for the block's `groups`
    // lane groups in a row (so that the block's values are contiguous,
    // whatever its size); the rotating joints' come first. Their sines
    // and cosines are taken right away, each value's steps over the groups
    // overlapping, and its loads with the next value's arithmetic. With
    // few groups (TALOS: 4 a block) a value is a step or two, its
    // polynomial's latency exposed, right after loads of values whose
    // stores have not left the store buffer: such a block takes every
    // rotating value in one pass after the loop.
    let one_pass = groups < 8;
    for (k, op) in b.values.iter().enumerate() {
        let (i, full) = (op.index, rows / LANES);
        let vals = &mut values[k * groups..][..groups];
        for (v, c) in vals.iter_mut().zip(qs.chunks_exact(LANES * nq)) {
            let x: V = std::array::from_fn(|l| c[l * nq + i]);
            *v = add(mulk(x, op.scale), splat(op.offset));
        }
        if full < groups {
            let x: V = std::array::from_fn(|l| qs[lane_row(rows, full, l) * nq + i]);
            vals[full] = add(mulk(x, op.scale), splat(op.offset));
        }
        if k < b.trig && !one_pass {
            sin_cos_groups::<F>(
                vals,
                &mut sin[k * groups..][..groups],
                &mut cos[k * groups..][..groups],
            );
        }
    }
    if one_pass {
        let n = b.trig * groups;
        sin_cos_groups::<F>(&values[..n], &mut sin[..n], &mut cos[..n]);
    }
    let lanes = Lanes {
        values,
        sin,
        cos,
        qs,
        nq,
        rows,
        gs,
        groups,
    };
    if let Some(out) = out.as_deref_mut() {
        write_frames(isa, b, 0, world, out, rows);
    }
    for (i, op) in b.ops.iter().enumerate() {
        joint::<F>(op, world, &lanes);
        if let Some(out) = out.as_deref_mut() {
            write_frames(isa, b, i + 1, world, out, rows);
        }
    }
}

/// What the joints of one block read besides the poses.
struct Lanes<'a> {
    values: &'a [V],
    sin: &'a [V],
    cos: &'a [V],
    qs: &'a [f64],
    nq: usize,
    rows: usize,
    /// Lane groups per pose slot of the buffer, and those used by this
    /// block (also the stride of its values, sines and cosines).
    gs: usize,
    groups: usize,
}

/// One step of a joint's pose, applied to lane group `g` (a trait, not a
/// closure, so that it inlines into the AVX2 context).
trait Step<F: MulAdd> {
    fn apply(&self, p: &mut P, g: usize);
}

/// No constant placement.
struct NoPre;
impl<F: MulAdd> Step<F> for NoPre {
    #[inline(always)]
    fn apply(&self, _: &mut P, _: usize) {}
}

/// A translation.
struct PreTrans<'a>(&'a [f64; 3]);
impl<F: MulAdd> Step<F> for PreTrans<'_> {
    #[inline(always)]
    fn apply(&self, p: &mut P, _: usize) {
        translate::<F>(p, self.0)
    }
}

/// A rotation about coordinate axis `K` and a translation.
struct PreAxis<'a, const K: usize>(&'a [f64; 4], &'a [f64; 3]);
impl<F: MulAdd, const K: usize> Step<F> for PreAxis<'_, K> {
    #[inline(always)]
    fn apply(&self, p: &mut P, _: usize) {
        mul_axis::<F, K>(p, self.0, self.1)
    }
}

/// `N` quarter turns about coordinate axis `K` and a translation.
struct PreQuarter<'a, const K: usize, const N: usize>(&'a [f64; 3]);
impl<F: MulAdd, const K: usize, const N: usize> Step<F> for PreQuarter<'_, K, N> {
    #[inline(always)]
    fn apply(&self, p: &mut P, _: usize) {
        mul_quarter::<F, K, N>(p, self.0)
    }
}

/// Any constant transform.
struct PreGeneral<'a>(&'a [f64; 12]);
impl<F: MulAdd> Step<F> for PreGeneral<'_> {
    #[inline(always)]
    fn apply(&self, p: &mut P, _: usize) {
        for r in 0..3 {
            mul_pc_row::<F>(p, r, self.0);
        }
    }
}

/// A revolute joint about coordinate axis `K`: sines and cosines by group.
struct RotK<'a, const K: usize>(&'a [V], &'a [V]);
impl<F: MulAdd, const K: usize> Step<F> for RotK<'_, K> {
    #[inline(always)]
    fn apply(&self, p: &mut P, g: usize) {
        post_rot_axis::<F, K>(p, self.0[g], self.1[g])
    }
}

/// A prismatic joint along coordinate axis `K`: values by group.
struct TransK<'a, const K: usize>(&'a [V]);
impl<F: MulAdd, const K: usize> Step<F> for TransK<'_, K> {
    #[inline(always)]
    fn apply(&self, p: &mut P, g: usize) {
        post_trans_axis::<F, K>(p, self.0[g])
    }
}

/// `world[dst + g] = world[src + g] · a · m` for every lane group `g`.
/// Inlined into the dispatched context in release builds; a call of its
/// own in debug builds, whose frames do not share slots between the
/// match arms of [`joint`]: inlined there, the dozens of loops' poses
/// made one frame of more than a megabyte.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline(never))]
fn each<F: MulAdd>(
    world: &mut [P],
    (src, dst, groups): (usize, usize, usize),
    a: impl Step<F>,
    m: impl Step<F>,
) {
    for g in 0..groups {
        let mut p = world[src + g];
        a.apply(&mut p, g);
        m.apply(&mut p, g);
        world[dst + g] = p;
    }
}

/// [`each`] with the constant placement `pre`, its kind chosen once for
/// all groups.
#[inline(always)]
fn with_pre<F: MulAdd>(op: &Op, world: &mut [P], at: (usize, usize, usize), m: impl Step<F>) {
    if let Some((k, n, t)) = &op.quarter {
        return match (k, n) {
            (0, 1) => each::<F>(world, at, PreQuarter::<0, 1>(t), m),
            (0, 2) => each::<F>(world, at, PreQuarter::<0, 2>(t), m),
            (0, _) => each::<F>(world, at, PreQuarter::<0, 3>(t), m),
            (1, 1) => each::<F>(world, at, PreQuarter::<1, 1>(t), m),
            (1, 2) => each::<F>(world, at, PreQuarter::<1, 2>(t), m),
            (1, _) => each::<F>(world, at, PreQuarter::<1, 3>(t), m),
            (_, 1) => each::<F>(world, at, PreQuarter::<2, 1>(t), m),
            (_, 2) => each::<F>(world, at, PreQuarter::<2, 2>(t), m),
            _ => each::<F>(world, at, PreQuarter::<2, 3>(t), m),
        };
    }
    match &op.pre {
        None => each::<F>(world, at, NoPre, m),
        Some(Const::Translation(t)) => each::<F>(world, at, PreTrans(t), m),
        Some(Const::Axis { k: 0, r, t }) => each::<F>(world, at, PreAxis::<0>(r, t), m),
        Some(Const::Axis { k: 1, r, t }) => each::<F>(world, at, PreAxis::<1>(r, t), m),
        Some(Const::Axis { r, t, .. }) => each::<F>(world, at, PreAxis::<2>(r, t), m),
        Some(Const::General(c)) => each::<F>(world, at, PreGeneral(c), m),
    }
}

/// The pose of joint `op` in every lane group of the block. Revolute and
/// prismatic joints about a coordinate axis without a post transform (URDF
/// and DH arms) run in loops specialised for their placement kind and
/// axis; the other kinds dispatch per group.
#[inline(always)]
fn joint<F: MulAdd>(op: &Op, world: &mut [P], x: &Lanes<'_>) {
    let (gs, groups) = (x.gs, x.groups);
    let at = (op.src * gs, op.dst * gs, groups);
    if op.post.is_none() {
        match op.motion {
            LaneMotion::RotAxis(k) => {
                let s = &x.sin[op.value * groups..][..groups];
                let c = &x.cos[op.value * groups..][..groups];
                return match k {
                    0 => with_pre::<F>(op, world, at, RotK::<0>(s, c)),
                    1 => with_pre::<F>(op, world, at, RotK::<1>(s, c)),
                    _ => with_pre::<F>(op, world, at, RotK::<2>(s, c)),
                };
            }
            LaneMotion::TransAxis(k) if k < 3 => {
                let d = &x.values[op.value * groups..][..groups];
                return match k {
                    0 => with_pre::<F>(op, world, at, TransK::<0>(d)),
                    1 => with_pre::<F>(op, world, at, TransK::<1>(d)),
                    _ => with_pre::<F>(op, world, at, TransK::<2>(d)),
                };
            }
            _ => {}
        }
    }
    each::<F>(world, at, NoPre, Generic(op, x));
}

/// Any joint, its placement and post transform chosen per group.
struct Generic<'a, 'b>(&'a Op, &'a Lanes<'b>);
impl<F: MulAdd> Step<F> for Generic<'_, '_> {
    #[inline(always)]
    fn apply(&self, p: &mut P, g: usize) {
        let (op, x) = (self.0, self.1);
        if let Some(a) = &op.pre {
            mul_pc::<F>(p, a);
        }
        motion::<F>(p, op, g, x);
        if let Some(c) = &op.post {
            mul_pc::<F>(p, c);
        }
    }
}

/// `p · motion(q)` of joint `op` in lane group `g`, any joint kind.
#[inline(always)]
fn motion<F: MulAdd>(t: &mut P, op: &Op, g: usize, x: &Lanes<'_>) {
    let v = op.value.wrapping_mul(x.groups).wrapping_add(g);
    let row = |l: usize| &x.qs[lane_row(x.rows, g, l) * x.nq..][..x.nq];
    match op.motion {
        LaneMotion::RotAxis(axis) => post_rot::<F>(t, axis, x.sin[v], x.cos[v]),
        LaneMotion::Rot(a) => {
            let m = axis_rotation::<F>(a, x.sin[v], x.cos[v]);
            mul_rot::<F>(t, &m);
        }
        LaneMotion::TransAxis(0) => post_trans_axis::<F, 0>(t, x.values[v]),
        LaneMotion::TransAxis(1) => post_trans_axis::<F, 1>(t, x.values[v]),
        LaneMotion::TransAxis(2) => post_trans_axis::<F, 2>(t, x.values[v]),
        LaneMotion::TransAxis(_) => {}
        LaneMotion::Trans(a) => {
            let d = x.values[v];
            post_trans::<F>(t, [mulk(d, a[0]), mulk(d, a[1]), mulk(d, a[2])]);
        }
        LaneMotion::Helical(a, pitch) => {
            let d = mulk(x.values[v], pitch);
            post_trans::<F>(t, [mulk(d, a[0]), mulk(d, a[1]), mulk(d, a[2])]);
            let m = axis_rotation::<F>(a, x.sin[v], x.cos[v]);
            mul_rot::<F>(t, &m);
        }
        LaneMotion::Planar { start } => {
            let xs: V = std::array::from_fn(|l| row(l)[start]);
            let ys: V = std::array::from_fn(|l| row(l)[start + 1]);
            post_trans::<F>(t, [xs, ys, splat(0.0)]);
            post_rot::<F>(t, 2, x.sin[v], x.cos[v]);
        }
        LaneMotion::Floating { start, order } => {
            let r = quaternion_rotation(order, x, g, start + 3);
            let mut m = [[0.0; LANES]; 12];
            for i in 0..3 {
                for j in 0..3 {
                    m[4 * i + j] = r[3 * i + j];
                }
                for l in 0..LANES {
                    m[4 * i + 3][l] = row(l)[start + i];
                }
            }
            *t = mul_pp::<F>(t, &m);
        }
        LaneMotion::Ball { start, order } => {
            let m = quaternion_rotation(order, x, g, start);
            mul_rot::<F>(t, &m);
        }
    }
}

/// The rotation matrix (row-major) of the quaternions stored at
/// `q[at..at + 4]` of lane group `g`'s rows, normalised: in lanes, the
/// operations of [`crate::math::Quaternion::normalized`] and
/// [`crate::math::Quaternion::to_rotation`] (divisions and square roots
/// are correctly rounded, so each lane is the single call's to the bit).
/// Zero and non-finite quaternions were rejected before the loop.
#[inline(always)]
fn quaternion_rotation(order: QuaternionOrder, x: &Lanes<'_>, g: usize, at: usize) -> [V; 9] {
    let [iw, ix, iy, iz] = order.offsets();
    let mut c = [[0.0; LANES]; 4];
    for l in 0..LANES {
        let q = &x.qs[lane_row(x.rows, g, l) * x.nq + at..][..4];
        c[0][l] = q[iw];
        c[1][l] = q[ix];
        c[2][l] = q[iy];
        c[3][l] = q[iz];
    }
    let mut m = [0.0; LANES];
    for l in 0..LANES {
        m[l] = c.iter().fold(0.0f64, |m, v| m.max(v[l].abs()));
    }
    let [w, x, y, z] = c.map(|v| div(v, m));
    let mut n = add(add(add(mul(w, w), mul(x, x)), mul(y, y)), mul(z, z));
    for v in &mut n {
        *v = v.sqrt();
    }
    let [w, x, y, z] = [w, x, y, z].map(|v| div(v, n));
    let (one, two) = (splat(1.0), splat(2.0));
    let twice = |a: V| mul(two, a);
    [
        sub(one, twice(add(mul(y, y), mul(z, z)))),
        twice(sub(mul(x, y), mul(w, z))),
        twice(add(mul(x, z), mul(w, y))),
        twice(add(mul(x, y), mul(w, z))),
        sub(one, twice(add(mul(x, x), mul(z, z)))),
        twice(sub(mul(y, z), mul(w, x))),
        twice(sub(mul(x, z), mul(w, y))),
        twice(add(mul(y, z), mul(w, x))),
        sub(one, twice(add(mul(x, x), mul(y, y)))),
    ]
}

/// Writes the frame poses that read slot `after`'s joint (0: the base) for
/// the block's `rows` configurations into `out` (the block's rows).
#[inline(always)]
fn write_frames<F: MulAdd, T: Element>(
    isa: F,
    b: &Batch,
    after: usize,
    world: &[P],
    out: &mut [T],
    rows: usize,
) {
    let writes = &b.writes[b.write_start[after]..b.write_start[after + 1]];
    if writes.is_empty() {
        return;
    }
    let nf = b.frame_ids.len();
    for w in writes {
        match b.layout {
            Layout::Position => write_frame::<F, 3, T>(isa, w, world, b.groups, out, nf, rows),
            Layout::Pose34 => write_frame::<F, 12, T>(isa, w, world, b.groups, out, nf, rows),
            Layout::Pose44 => write_frame::<F, 16, T>(isa, w, world, b.groups, out, nf, rows),
        }
    }
}

/// One distinct frame pose of every lane group, `K` values per frame (3,
/// 12 or 16) at each of its output indices: `out` seen as `[f64; K]` rows,
/// row `(LANES · g + l) · nf + t` for lane `l` of group `g` and frame `t`,
/// so that each store is one bounds check and whole vector stores.
#[inline(always)]
fn write_frame<F: MulAdd, const K: usize, T: Element>(
    isa: F,
    w: &FrameWrite,
    world: &[P],
    gs: usize,
    out: &mut [T],
    nf: usize,
    rows: usize,
) {
    let (out, _) = out.as_chunks_mut::<K>();
    let full = rows / LANES;
    let poses = &world[w.slot * gs..][..rows.div_ceil(LANES)];
    for (g, m) in poses.iter().enumerate() {
        let lanes = if g < full { LANES } else { rows - LANES * full };
        let base = LANES * g * nf;
        if K == 3 {
            // Positions: only the translation column of the placed pose.
            // Spelled out: a closure through `array::from_fn` is not
            // always inlined, and outside the AVX2 context each lane's
            // multiply-add becomes a call.
            let xyz: [V; 3] = match &w.placement {
                Some(c) => {
                    let t = c.translation();
                    [
                        translate_row::<F>([m[0], m[1], m[2], m[3]], &t),
                        translate_row::<F>([m[4], m[5], m[6], m[7]], &t),
                        translate_row::<F>([m[8], m[9], m[10], m[11]], &t),
                    ]
                }
                None => [m[3], m[7], m[11]],
            };
            // Through the transpose's shuffles: read lane by lane, the
            // compiler evaluated the placement above in scalar code.
            let tr = isa
                .transpose4(xyz[0], xyz[1], xyz[2], xyz[2])
                .map(T::from_row);
            for &t in &w.targets {
                for (l, row) in tr.iter().enumerate().take(lanes) {
                    out[base + l * nf + t].copy_from_slice(&row[..K]);
                }
            }
            continue;
        }
        // Row r of lane l is [m[4r][l] .. m[4r+3][l]].
        let mut m = *m;
        if let Some(c) = &w.placement {
            mul_pc::<F>(&mut m, c);
        }
        let tr = [
            isa.transpose4(m[0], m[1], m[2], m[3]),
            isa.transpose4(m[4], m[5], m[6], m[7]),
            isa.transpose4(m[8], m[9], m[10], m[11]),
        ];
        let store = |o: &mut [T; K], l: usize| {
            for (r, rows) in tr.iter().enumerate() {
                o[4 * r..4 * r + 4].copy_from_slice(&T::from_row(rows[l]));
            }
            if K == 16 {
                o[12..16].copy_from_slice(&T::LAST_ROW);
            }
        };
        if lanes == LANES {
            // One output row per lane, split once per group: each store
            // is then a check of `t` and an offset from the lane's row
            // (indexing `out` itself took five instructions a lane).
            let (front, back) = out[base..base + LANES * nf].split_at_mut(2 * nf);
            let (r0, r1) = front.split_at_mut(nf);
            let (r2, r3) = back.split_at_mut(nf);
            for &t in &w.targets {
                store(&mut r0[t], 0);
                store(&mut r1[t], 1);
                store(&mut r2[t], 2);
                store(&mut r3[t], 3);
            }
        } else {
            for &t in &w.targets {
                for l in 0..lanes {
                    store(&mut out[base + l * nf + t], l);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn store_only_writes_every_entry() {
        for n in [0, 3, 4, 10, 1001] {
            let mut v = vec![0.0; n];
            store_only(&mut v, 2.5);
            assert!(v.iter().all(|&x| x == 2.5), "{n}");
        }
    }

    /// `a · b + c` in one rounding, as the AVX2 and NEON paths compute it
    /// (the standard library's `mul_add` is exact on every CPU).
    #[derive(Clone, Copy)]
    struct SoftFused;
    impl MulAdd for SoftFused {
        fn mul_add(a: f64, b: f64, c: f64) -> f64 {
            a.mul_add(b, c)
        }
    }

    #[test]
    fn positions_skip_the_joints_that_cannot_move_the_frame_origin() {
        // The Puma's wrist axes meet at link6's origin: its position depends
        // on the first three joints only; its pose on all six.
        let puma = crate::robots::by_name("puma560").unwrap();
        let ee = [puma.end_effector()];
        assert_eq!(
            Batch::new(&puma, &ee, Layout::Position).unwrap().ops.len(),
            3
        );
        assert_eq!(Batch::new(&puma, &ee, Layout::Pose34).unwrap().ops.len(), 6);
        // A frame off the last axis keeps that joint.
        let arm = crate::robots::by_name("planar2").unwrap();
        let ee = [arm.end_effector()];
        assert_eq!(
            Batch::new(&arm, &ee, Layout::Position).unwrap().ops.len(),
            2
        );
    }

    #[test]
    fn lane_sin_cos_is_within_two_ulp_of_the_standard_library_over_the_whole_range() {
        // Decades from 1e-300 to 1e300, both signs, multiples of π/4 and
        // their neighbours, and the fast path's limit.
        let mut xs = vec![
            0.0,
            -0.0,
            1e5,
            -1e5,
            1e5 - 1e-11,
            f64::MAX,
            f64::MIN_POSITIVE,
        ];
        let mut e = -300.0f64;
        while e <= 300.0 {
            for m in [1.0, 1.7, 3.3, 7.9] {
                xs.push(m * 10f64.powf(e));
                xs.push(-m * 10f64.powf(e));
            }
            e += 0.5;
        }
        for k in -4000..4000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_4;
            xs.extend([x, f64::from_bits(x.to_bits() + 1), x + 1e-9]);
        }
        let mut state = 7u64;
        for _ in 0..20000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            xs.push((u - 0.5) * 2.0e5);
        }
        let mut worst = 0.0f64;
        for chunk in xs.chunks(LANES) {
            let mut x = [0.0; LANES];
            x[..chunk.len()].copy_from_slice(chunk);
            for (s, c) in [sin_cos_lanes(x), sin_cos_n::<SoftFused, LANES>(x)] {
                for l in 0..LANES {
                    let (s1, c1) = x[l].sin_cos();
                    for (got, want, what) in [(s[l], s1, "sin"), (c[l], c1, "cos")] {
                        let d = (got - want).abs();
                        assert!(d <= 2.3e-16, "{what} {:e}: {got:e} vs {want:e}", x[l]);
                        if want.abs() >= 1e-9 {
                            let ulp = f64::EPSILON * want.abs();
                            assert!(d <= 2.0 * ulp, "{what} {:e}: {d:e}", x[l]);
                            worst = worst.max(d / ulp);
                        }
                    }
                }
            }
        }
        eprintln!("largest error: {worst:.2} ulp");
    }

    #[test]
    fn quaternion_rotations_in_lanes_equal_the_single_call_to_the_bit() {
        use crate::math::Quaternion;
        // Rows `[pad, w, x, y, z]`: unit and non-unit, huge and tiny (the
        // scaling by the largest component), negative, and one row in a
        // partial group (lanes past it read the last row).
        let rows: [[f64; 4]; 6] = [
            [1.0, 0.0, 0.0, 0.0],
            [0.3, -0.5, 0.7, 0.1],
            [2e200, -3e200, 1e199, 5e200],
            [1e-200, 4e-201, -7e-200, 2e-200],
            [-0.9, 0.0, 0.4, -1e-9],
            [0.0, 0.0, 0.0, 3.0],
        ];
        for order in [QuaternionOrder::WXyz, QuaternionOrder::XyzW] {
            let mut qs = Vec::new();
            for [w, x, y, z] in rows {
                let mut q = [0.0; 5];
                order.write(Quaternion { w, x, y, z }, &mut q, 1);
                qs.extend_from_slice(&q);
            }
            let lanes = Lanes {
                values: &[],
                sin: &[],
                cos: &[],
                qs: &qs,
                nq: 5,
                rows: rows.len(),
                gs: 2,
                groups: 2,
            };
            for g in 0..2 {
                let m = quaternion_rotation(order, &lanes, g, 1);
                for l in 0..LANES {
                    let [w, x, y, z] = rows[(LANES * g + l).min(rows.len() - 1)];
                    let want = Quaternion { w, x, y, z }
                        .normalized()
                        .unwrap()
                        .to_rotation()
                        .0;
                    for (k, got) in m.iter().enumerate() {
                        assert_eq!(
                            got[l].to_bits(),
                            want[k / 3][k % 3].to_bits(),
                            "{order:?}, group {g}, lane {l}, entry {k}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn sines_of_lane_groups_equal_lane_by_lane_in_every_position_of_the_loop() {
        // 1 to 9 groups take the four-group, two-group and one-group loops;
        // a lane beyond the fast range (or infinite) sits in each of them.
        let special = [1.5e5, -3.0e7, 1e300, f64::INFINITY];
        for groups in 1..=9 {
            for at in 0..groups * LANES {
                let vals: Vec<V> = (0..groups)
                    .map(|g| {
                        std::array::from_fn(|l| {
                            let i = g * LANES + l;
                            if i == at {
                                special[at % special.len()]
                            } else {
                                (i as f64 - 7.5) * 0.93
                            }
                        })
                    })
                    .collect();
                let (mut sin, mut cos) = (vec![[0.0; LANES]; groups], vec![[0.0; LANES]; groups]);
                sin_cos_groups::<Plain>(&vals, &mut sin, &mut cos);
                for g in 0..groups {
                    let (s, c) = sin_cos_lanes(vals[g]);
                    for l in 0..LANES {
                        let what = format!("{groups} groups, lane {g}.{l}");
                        assert_eq!(sin[g][l].to_bits(), s[l].to_bits(), "{what}");
                        assert_eq!(cos[g][l].to_bits(), c[l].to_bits(), "{what}");
                    }
                }
                let (s, _) = vals[at / LANES][at % LANES].sin_cos();
                let got = sin[at / LANES][at % LANES];
                assert!(got.to_bits() == s.to_bits() || (got.is_nan() && s.is_nan()));
            }
        }
    }
}
