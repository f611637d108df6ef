//! Workspace analysis: the reachable and dexterous workspace of a frame (or
//! of a point fixed in it), estimated by Monte Carlo sampling of the joint
//! space.
//!
//! [`analyse`] runs a pipeline of stages over chunks of samples:
//! 1. [`sample`]: configurations drawn uniformly within per-variable ranges
//!    ([`sampling_ranges`]: the joint limits, `[−π, π)` for unbounded angles,
//!    or the caller's overrides); sample `i` comes from its own stream
//!    [`SplitMix64::for_index`](crate::random::SplitMix64::for_index)`(seed, i)`,
//!    the variables that cannot move the frame held at their midpoint
//!    ([`Sampler::holding`]);
//! 2. [`positions()`]: the sampled point's position (and the frame's z axis);
//! 3. reducers, each consuming every chunk: the bounding box and reach, the
//!    voxel occupancy ([`grid`]), the hull candidates ([`hull`]), the
//!    direction bins of the dexterous workspace ([`dexterity`]), sample
//!    density projections for pictures, and the point cloud (in sample
//!    order, to the caller's [`PointSink`]).
//!
//! Chunks run in parallel within a round; between rounds the reducers merge
//! in sample order (the hull's merge, the costliest, beside the next round's
//! sampling, on a fixed schedule), so every result is identical for any
//! number of threads,
//! and a run stopped early is a prefix of a longer one. Memory is bounded by
//! the grids (sized from the reach before sampling starts), the hull's
//! vertices and one round of points, never by the number of samples.
//!
//! ```
//! use fkin::workspace::{analyse, WorkspaceSpec};
//! let model = fkin::robots::by_name("planar2").unwrap();
//! let mut spec = WorkspaceSpec::new(&model).unwrap();
//! spec.samples = 20_000;
//! spec.voxel = 0.05;
//! let ws = analyse(&model, &spec, &|_| {}).unwrap();
//! assert!(ws.reach[1] <= 1.5 + 1e-12);
//! let plane = ws.plane.unwrap(); // planar arm: an area, in the XY plane
//! assert_eq!(plane.normal_axis, 2);
//! ```

pub mod cloud;
mod convex;
pub mod dexterity;
pub mod grid;
pub mod hull;
pub mod positions;
pub mod sample;

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use rayon::prelude::*;

use crate::math::{self, Vec3};
use crate::model::{FkError, Model, Motion, Source, VariableKind};
use crate::{FrameId, JointId};

pub use dexterity::DirectionBins;
pub use grid::{Cell, Lattice, VoxelSet};
pub use hull::HullSize;
pub use positions::{positions, Target};
pub use sample::Sampler;

/// Samples per chunk (the unit of parallel work).
pub const CHUNK: u64 = 1024;
/// Most samples per round (the unit of merging; bounds the points in flight).
pub const ROUND: u64 = 1 << 18;
/// Samples before the first convergence record.
pub const FIRST_RECORD: u64 = 4096;
/// Most cells of the occupancy grid (a bit each: 128 MiB).
pub const MAX_CELLS: u64 = 1 << 30;
/// Most cells of the dexterity grid (64 bits each: 128 MiB).
pub const MAX_DEX_CELLS: u64 = 1 << 24;
/// Largest reach bound accepted, metres.
pub const MAX_REACH: f64 = 1e6;
/// Bins per side of each density projection.
pub const DENSITY_BINS: usize = 512;

/// Why a workspace analysis could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WorkspaceError {
    /// A length variable has no limits, so no range to sample.
    #[error(
        "joint variable '{0}' is a length without limits; give it a range (--range {0}=LO:HI; \
         ranges= in Python){note}",
        note = if .0.contains('.') {
            " (a floating or planar joint moves the whole robot: without it, the workspace is \
             the robot's own)"
        } else {
            ""
        }
    )]
    UnboundedLength(String),
    /// A range with `lo > hi` or a non-finite end.
    #[error("range of '{name}' is [{lo}, {hi}]; it needs finite ends with lo <= hi")]
    BadRange {
        /// Variable name.
        name: String,
        /// Lower end given.
        lo: f64,
        /// Upper end given.
        hi: f64,
    },
    /// A range whose width `hi − lo` overflows (limits of ±1e308).
    #[error("range of '{name}' is [{lo:e}, {hi:e}]: its width overflows; give a range of a physical size (--range {name}=LO:HI)")]
    RangeTooWide {
        /// Variable name.
        name: String,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// A range override for a variable the model does not have.
    #[error("no joint variable '{name}' to set a range for; variables are: {known}")]
    UnknownVariable {
        /// The name given.
        name: String,
        /// The model's variables, comma-separated.
        known: String,
    },
    /// A range for a quaternion component.
    #[error("'{0}' is a quaternion component; floating orientations are always sampled uniformly")]
    QuaternionRange(String),
    /// `ranges` does not have one entry per variable (or a chunk's lengths
    /// do not match).
    #[error("{got} values where {expected} were expected (one range per joint variable)")]
    RangeCount {
        /// Expected.
        expected: usize,
        /// Given.
        got: usize,
    },
    /// Voxel size not positive and finite.
    #[error(
        "the voxel size (--voxel; voxel= in Python) must be a positive length in metres, got {}",
        math::short_number(*.0)
    )]
    BadVoxel(f64),
    /// Voxels so small that the grid over the reach would be too large.
    #[error(
        "a voxel of {} m is too fine for a reach of {reach:.4} m: the grid would need {} voxels \
         (at most {max}); use a voxel of at least {min_voxel} m",
        math::short_number(*voxel),
        cell_count(*cells)
    )]
    VoxelTooFine {
        /// Voxel asked for.
        voxel: f64,
        /// The reach bound.
        reach: f64,
        /// Cells the grid would need.
        cells: f64,
        /// The most allowed.
        max: u64,
        /// The finest voxel allowed.
        min_voxel: f64,
    },
    /// Dexterity voxels so small that their grid over the reach would be
    /// too large.
    #[error(
        "a dexterity voxel of {} m ({factor} × the voxel of {} m) is too fine for a reach of \
         {reach:.4} m: its grid would need {} voxels (at most {max}); use --dex-voxel \
         {} (a multiple of --voxel) or a coarser --voxel",
        math::short_number(*dex_voxel),
        math::short_number(*voxel),
        cell_count(*cells),
        math::short_number(*suggested)
    )]
    DexVoxelTooFine {
        /// The dexterity voxel: `factor` × `voxel`.
        dex_voxel: f64,
        /// The occupancy voxel.
        voxel: f64,
        /// Occupancy voxels per dexterity voxel edge.
        factor: u32,
        /// The reach bound.
        reach: f64,
        /// Cells the grid would need.
        cells: f64,
        /// The most allowed.
        max: u64,
        /// The finest multiple of `voxel` that fits.
        suggested: f64,
    },
    /// A voxel larger than the whole reach.
    #[error(
        "a voxel of {} m is larger than the reach ({reach:.4} m): the volume would be \
         meaningless; use a voxel of a few hundredths of the workspace across, e.g. {max_voxel} \
         m, or leave the voxel out for the default",
        math::short_number(*voxel)
    )]
    VoxelTooCoarse {
        /// Voxel asked for.
        voxel: f64,
        /// The reach bound: the coarsest voxel allowed.
        reach: f64,
        /// A round voxel to suggest: the workspace's diameter bound over
        /// [`DEFAULT_VOXELS_ACROSS`], which no coarse-voxel warning follows
        /// (a tenth of the reach did).
        max_voxel: f64,
    },
    /// The dexterity voxel is not a whole multiple of the voxel.
    #[error("the dexterity voxel must be a whole multiple (1 to 64) of the voxel, got {0}")]
    BadDexFactor(u32),
    /// The positions are not bounded by a usable distance.
    #[error(
        "the sampled point can lie {reach:e} m from the base (a bound from the link lengths and \
         ranges), {part:e} m of it from {largest}; at most {max:e} m is supported: {fix}"
    )]
    Unbounded {
        /// The reach bound (may be infinite).
        reach: f64,
        /// [`MAX_REACH`].
        max: f64,
        /// The bound's largest term.
        part: f64,
        /// Where that term comes from (a joint's placement or travel, or
        /// the point).
        largest: String,
        /// What to do about it.
        fix: String,
    },
    /// A sampled position overflowed.
    #[error("sample {sample} gives a non-finite position: the model's numbers overflow")]
    NonFinitePosition {
        /// The sample's index.
        sample: u64,
    },
    /// A position beyond the reach bound (a defect of the bound).
    #[error("sample {sample} lies beyond the reach bound {reach} m")]
    BeyondBound {
        /// The sample's index (first such).
        sample: u64,
        /// The bound.
        reach: f64,
    },
    /// Zero samples asked for.
    #[error("at least one sample is needed (--samples; samples= in Python)")]
    NoSamples,
    /// A tolerance or threshold outside its range.
    #[error("{what} must be {range}, got {value}")]
    BadParameter {
        /// Which parameter.
        what: &'static str,
        /// What it must be.
        range: &'static str,
        /// The value given.
        value: f64,
    },
    /// The frame does not belong to the model.
    #[error("frame index {0} is not a frame of this model")]
    UnknownFrame(usize),
    /// The thread pool could not be built.
    #[error("cannot start {threads} threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The reason.
        message: String,
    },
    /// The point sink failed.
    #[error("writing the points: {0}")]
    Output(String),
    /// The caller's cancellation flag was set ([`analyse_cancellable`]).
    #[error("the workspace analysis was cancelled after {samples} samples")]
    Cancelled {
        /// Samples drawn by the last complete round before the flag was seen.
        samples: u64,
    },
    /// Forward kinematics failed (not expected for sampled configurations).
    #[error(transparent)]
    Fk(#[from] FkError),
}

/// The dexterity part of a [`WorkspaceSpec`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DexteritySpec {
    /// A dexterity voxel is `factor` occupancy voxels along each axis
    /// (coarser, so that each holds enough samples; aligned with them, so
    /// that the dexterous voxels are a subset of the reached ones).
    pub factor: u32,
    /// The direction bins of the frame's z axis.
    pub bins: DirectionBins,
    /// Coverage (fraction of bins reached) from which a voxel counts as dexterous.
    pub threshold: f64,
}

/// What to sample and what to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceSpec {
    /// The frame whose origin (plus [`WorkspaceSpec::point`]) is sampled.
    pub frame: FrameId,
    /// A point fixed in the frame, in the frame's coordinates (metres).
    pub point: Vec3,
    /// Per-variable `[lo, hi)` sampling ranges, in `q` order (quaternion
    /// components: ignored, sampled uniformly on the sphere).
    pub ranges: Vec<(f64, f64)>,
    /// Number of samples (the most, with `until_stable`).
    pub samples: u64,
    /// Random seed.
    pub seed: u64,
    /// Occupancy voxel edge, metres.
    pub voxel: f64,
    /// Stop at the first doubling whose relative volume change is below this.
    pub until_stable: Option<f64>,
    /// Keep every sampled position in [`Workspace::points`] (memory grows
    /// with the samples; prefer a [`PointSink`]).
    pub keep_points: bool,
    /// Compute the convex hull.
    pub hull: bool,
    /// The dexterous workspace, if wanted.
    pub dexterity: Option<DexteritySpec>,
    /// Accumulate the sample-density projections ([`Workspace::density`]).
    pub density: bool,
    /// Threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
}

impl WorkspaceSpec {
    /// The end effector's origin, the model's own ranges, 10⁶ samples, seed
    /// 0, the voxel of [`default_voxel`], hull on, no dexterity, no points
    /// kept, no density.
    ///
    /// # Errors
    /// As [`sampling_ranges`] and [`default_voxel`].
    pub fn new(model: &Model) -> Result<Self, WorkspaceError> {
        let ranges = sampling_ranges(model, &[])?;
        let frame = model.end_effector();
        let mut spec = WorkspaceSpec {
            frame,
            point: [0.0; 3],
            ranges,
            samples: 1_000_000,
            seed: 0,
            voxel: 0.01,
            until_stable: None,
            keep_points: false,
            hull: true,
            dexterity: None,
            density: false,
            threads: None,
        };
        spec.voxel = default_voxel(model, &spec)?;
        Ok(spec)
    }

    /// The target: frame and point.
    pub fn target(&self) -> Target {
        Target {
            frame: self.frame,
            point: self.point,
        }
    }
}

/// The 1, 2 or 5 × 10ᵏ nearest to `raw` on a log scale.
pub fn round_length(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return raw;
    }
    let k = raw.log10().floor();
    let base = 10f64.powf(k);
    let m = raw / base;
    // Geometric midpoints of 1–2, 2–5 and 5–10.
    let nice = if m < 2f64.sqrt() {
        1.0
    } else if m < 10f64.sqrt() {
        2.0
    } else if m < 50f64.sqrt() {
        5.0
    } else {
        10.0
    };
    nice * base
}

/// The smallest 1, 2 or 5 × 10ᵏ strictly larger than `current` and at
/// least `raw`: a coarser voxel to suggest, never the one in use.
fn coarser_length(raw: f64, current: f64) -> f64 {
    let mut c = round_length(raw.max(current));
    while c.is_finite() && c <= current * (1.0 + 1e-9) {
        c = round_length(c * 2.2);
    }
    c
}

/// A grid's cell count for a message: `1.234e12`, or "more than 1e308"
/// where it overflowed (a voxel of 1e-300 m printed "inf").
fn cell_count(cells: f64) -> String {
    if cells.is_finite() {
        format!("{cells:.3e}")
    } else {
        "more than 1e308".to_string()
    }
}

/// Voxels across the workspace's largest extent at the default voxel.
pub const DEFAULT_VOXELS_ACROSS: f64 = 40.0;

/// The default voxel for `spec`'s robot, frame and ranges: the largest edge
/// of the bounding box of a pilot of 4096 samples (the seed's first) over
/// [`DEFAULT_VOXELS_ACROSS`], rounded to 1, 2 or 5 × 10ᵏ m. It depends on
/// the reach only, not on the number of samples (so runs of any length
/// compare), and is made coarser where the grid over the reach bound would
/// be too large.
///
/// # Errors
/// As [`analyse`]'s checks of the ranges and reach.
pub fn default_voxel(model: &Model, spec: &WorkspaceSpec) -> Result<f64, WorkspaceError> {
    check_ranges(model, spec)?;
    let bound = checked_bound(model, spec)?;
    let sampler = sampler(model, spec);
    let mut scratch = positions::Scratch::new(model, spec.target())?;
    // Always the full pilot, even for fewer samples, so that the voxel does
    // not depend on the count.
    let n = FIRST_RECORD as usize;
    let mut q = vec![0.0; n * model.nq()];
    sampler.fill(0, &mut q);
    let mut pts = vec![[0.0; 3]; n];
    positions(model, &mut scratch, &q, &mut pts, None)?;
    let mut s = Stats::EMPTY;
    s.add_all(&pts);
    let ext = math::sub(s.hi, s.lo);
    let big = ext.iter().copied().fold(0.0f64, f64::max);
    let raw = if big > 0.0 { big } else { bound.max(1e-3) } / DEFAULT_VOXELS_ACROSS;
    let mut v = round_length(raw);
    while Lattice::new(v, bound, MAX_CELLS).is_err() && v < MAX_REACH {
        v = round_length(v * 2.5);
    }
    Ok(v)
}

/// The sampling range of each variable: its limits, `[−π, π)` for an
/// unbounded angle, overridden by `overrides` (`name, lo, hi`).
///
/// # Errors
/// [`WorkspaceError::UnboundedLength`] for a length without limits or
/// override; [`WorkspaceError::UnknownVariable`], [`WorkspaceError::BadRange`],
/// [`WorkspaceError::QuaternionRange`] for bad overrides.
pub fn sampling_ranges(
    model: &Model,
    overrides: &[(String, f64, f64)],
) -> Result<Vec<(f64, f64)>, WorkspaceError> {
    let vars = model.variables();
    let mut out: Vec<Option<(f64, f64)>> = vars
        .iter()
        .map(|v| match v.kind {
            VariableKind::Quaternion => Some((0.0, 0.0)),
            _ if v.lower.is_finite() && v.upper.is_finite() => Some((v.lower, v.upper)),
            VariableKind::Angle => Some((-std::f64::consts::PI, std::f64::consts::PI)),
            VariableKind::Length => None,
        })
        .collect();
    for (name, lo, hi) in overrides {
        let Some(i) = model.variable_index(name) else {
            let known: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
            return Err(WorkspaceError::UnknownVariable {
                name: name.clone(),
                known: known.join(", "),
            });
        };
        if vars[i].kind == VariableKind::Quaternion {
            return Err(WorkspaceError::QuaternionRange(name.clone()));
        }
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(WorkspaceError::BadRange {
                name: name.clone(),
                lo: *lo,
                hi: *hi,
            });
        }
        out[i] = Some((*lo, *hi));
    }
    out.into_iter()
        .zip(vars)
        .map(|(r, v)| r.ok_or_else(|| WorkspaceError::UnboundedLength(v.name.clone())))
        .collect()
}

/// What may be wrong with a sampling range that a user gave for one joint
/// variable: found by [`range_concerns`], worded by each front end in its
/// own option names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RangeConcern {
    /// An angle range reaching past a full turn (|bound| > 2π): likely
    /// degrees given as radians.
    DegreesLike,
    /// The range goes past the variable's own limits `[lower, upper]`
    /// (radians or metres): those samples are configurations the robot
    /// cannot take.
    BeyondLimits {
        /// The variable's lower limit.
        lower: f64,
        /// The variable's upper limit.
        upper: f64,
    },
}

/// The [`RangeConcern`]s of the range `[lo, hi]` (radians or metres) for
/// variable `index` of `model`, in that order; none for an index out of
/// range.
pub fn range_concerns(model: &Model, index: usize, lo: f64, hi: f64) -> Vec<RangeConcern> {
    let Some(v) = model.variables().get(index) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    if v.kind == VariableKind::Angle && lo.abs().max(hi.abs()) > std::f64::consts::TAU {
        out.push(RangeConcern::DegreesLike);
    }
    if (v.lower.is_finite() && lo < v.lower - 1e-12)
        || (v.upper.is_finite() && hi > v.upper + 1e-12)
    {
        out.push(RangeConcern::BeyondLimits {
            lower: v.lower,
            upper: v.upper,
        });
    }
    out
}

/// An upper bound on `|p|` for every reachable position `p` of `point` in
/// `frame` with `q` within `ranges`: the sum along the chain of the
/// placements' and motions' largest translations (triangle inequality).
pub fn reach_bound(model: &Model, frame: FrameId, point: Vec3, ranges: &[(f64, f64)]) -> f64 {
    reach_terms(model, frame, point, ranges).0
}

/// What makes up a reach bound's largest term.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ReachPart {
    /// The point in the frame and the frame's placement on its joint.
    Point,
    /// A joint's constant placement.
    Placement(JointId),
    /// A joint's motion over its range.
    Motion(JointId),
}

/// [`reach_bound`], and its largest term with where it comes from.
fn reach_terms(
    model: &Model,
    frame: FrameId,
    point: Vec3,
    ranges: &[(f64, f64)],
) -> (f64, f64, ReachPart) {
    let Some(f) = model.frames().get(frame.0) else {
        return (f64::INFINITY, f64::INFINITY, ReachPart::Point);
    };
    let span = |i: usize| {
        ranges
            .get(i)
            .map_or(f64::INFINITY, |(lo, hi)| lo.abs().max(hi.abs()))
    };
    let mut bound = math::norm(f.placement.translation) + math::norm(point);
    let mut largest = (bound, ReachPart::Point);
    let mut note = |value: f64, part: ReachPart| {
        // NaN (∞ − ∞ never arises: terms are non-negative) counts as the largest.
        if !(value <= largest.0) {
            largest = (value, part);
        }
    };
    for j in model.support(f.joint).into_iter().flatten() {
        let joint = &model.joints()[j.0];
        let placed = math::norm(joint.placement.translation) + math::norm(joint.post.translation);
        bound += placed;
        note(placed, ReachPart::Placement(j));
        let scalar = match joint.source {
            Source::Scalar {
                index,
                scale,
                offset,
            } => scale.abs() * span(index) + offset.abs(),
            _ => 0.0,
        };
        let moved = match joint.motion {
            Motion::PrismaticX | Motion::PrismaticY | Motion::PrismaticZ | Motion::Prismatic(_) => {
                scalar
            }
            Motion::Helical(_, pitch) => pitch.abs() * scalar,
            Motion::Planar | Motion::Floating(_) => match joint.source {
                Source::Block { start } => {
                    let n = if joint.motion == Motion::Planar { 2 } else { 3 };
                    (0..n).map(|k| span(start + k).powi(2)).sum::<f64>().sqrt()
                }
                _ => 0.0,
            },
            _ => 0.0,
        };
        bound += moved;
        note(moved, ReachPart::Motion(j));
    }
    (bound, largest.0, largest.1)
}

/// One point of the convergence record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConvergencePoint {
    /// Samples drawn so far.
    pub samples: u64,
    /// Occupied voxels (pixels in the plane, for a planar workspace).
    pub cells: u64,
    /// Voxel volume in m³ (area in m² for a planar workspace).
    pub measure: f64,
    /// `|measure − previous| / measure` (none for the first record).
    pub relative_change: Option<f64>,
}

/// A workspace that lies in a coordinate plane of the base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// The axis normal to the plane (0 x, 1 y, 2 z).
    pub normal_axis: usize,
    /// The coordinate along that axis.
    pub offset: f64,
    /// Occupied pixels (voxels projected along the normal).
    pub pixels: u64,
    /// Pixel-occupancy area, m²: every pixel holding a sample (an upper
    /// estimate; boundary pixels count whole).
    pub area: f64,
    /// Area of the occupied pixels whose four neighbours are occupied too,
    /// m² (a lower estimate; the true area typically lies between).
    pub interior_area: f64,
    /// Convex-hull area in the plane, m².
    pub hull_area: Option<f64>,
}

/// The dexterous workspace estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct Dexterity {
    /// The spec it was computed with.
    pub spec: DexteritySpec,
    /// Edge of a dexterity voxel, metres (`factor × voxel`).
    pub voxel: f64,
    /// Each reached dexterity voxel and its mask of reached direction bins.
    pub cells: Vec<(Cell, u64)>,
    /// Volume of the occupancy voxels whose dexterity voxel has coverage at
    /// least the threshold, m³: a part of [`Workspace::voxel_volume`], on
    /// the same grid.
    pub dexterous_volume: f64,
    /// Mean coverage over reached dexterity voxels.
    pub mean_coverage: f64,
    /// Samples per reached dexterity voxel, on average.
    pub samples_per_cell: f64,
}

impl Dexterity {
    /// Coverage of a mask: the fraction of bins it has.
    pub fn coverage(&self, mask: u64) -> f64 {
        f64::from(mask.count_ones()) / f64::from(self.spec.bins.count())
    }
}

/// Sample counts projected on the three coordinate planes of the base,
/// over the square `[−bound, bound]²` in [`DENSITY_BINS`]² bins.
#[derive(Clone, Debug, PartialEq)]
pub struct Density {
    /// Half the side of the square, metres.
    pub bound: f64,
    /// Bins per side.
    pub bins: usize,
    /// `[xy, xz, yz]`: counts, row-major, first axis major.
    pub counts: [Vec<u64>; 3],
}

impl Density {
    /// The count of plane `plane` (0 xy, 1 xz, 2 yz) at bin `(i, j)`.
    pub fn count(&self, plane: usize, i: usize, j: usize) -> u64 {
        self.counts[plane][i * self.bins + j]
    }

    /// Centre of bin `i` along an axis, metres.
    pub fn centre(&self, i: usize) -> f64 {
        -self.bound + (i as f64 + 0.5) * 2.0 * self.bound / self.bins as f64
    }
}

/// Samples after which the voxel volume's change per doubling would be
/// below [`SETTLED_CHANGE`]: the change taken to fall by `2^-a` per
/// doubling, `a` a third, or less when the last two doublings fell slower
/// (at least 0.2). The early doublings fall faster (the volume is still
/// filling), the late ones slower (only boundary voxels are left to hit),
/// so a faster rate seen so far is not trusted. At most 10¹²; four times
/// the samples when no doubling is recorded.
fn samples_to_settle(samples: u64, convergence: &[ConvergencePoint]) -> f64 {
    let changes: Vec<f64> = convergence
        .iter()
        .filter_map(|c| c.relative_change)
        .filter(|c| c.is_finite())
        .collect();
    let n = samples as f64;
    let Some(&last) = changes.last() else {
        return 4.0 * n;
    };
    if !(last > SETTLED_CHANGE) {
        return 2.0 * n;
    }
    let rate = match changes.len().checked_sub(2).map(|i| changes[i]) {
        Some(prev) if prev > 0.0 => (prev / last).log2().clamp(0.2, 1.0 / 3.0),
        _ => 1.0 / 3.0,
    };
    let doublings = ((last / SETTLED_CHANGE).log2() / rate).ceil().max(1.0);
    (n * doublings.exp2()).min(1e12)
}

/// Something about a result the caller should know, with what to do.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WorkspaceWarning {
    /// Revolute variables without limits sampled over a full turn.
    #[error(
        "{} without limits {} sampled over [-180°, 180°) (a full turn); if the real joint \
         has limits, give them (--range NAME=LO:HI)",
        names.join(", "),
        if names.len() == 1 { "is" } else { "are" }
    )]
    UnlimitedAngles {
        /// The variables.
        names: Vec<String>,
    },
    /// The voxel volume has not settled.
    #[error(
        "the voxel volume is not settled: {per_voxel:.1} samples per occupied voxel and {}; use \
         --samples {suggested_samples:.0e}{}",
        if change.is_nan() {
            "no doubling of the samples yet to compare with".to_string()
        } else {
            format!("a change of {change:.1} % from the previous sample count")
        },
        coarser.map_or(String::new(), |v| format!(" or a coarser --voxel (at least {v} m)"))
    )]
    NotSettled {
        /// Samples per occupied voxel.
        per_voxel: f64,
        /// Relative change at the last doubling, percent (NaN: no doubling
        /// yet, at 4096 samples or fewer).
        change: f64,
        /// Samples that would give about 30 per voxel seen so far and,
        /// once there are 20, a change below 1 % extrapolated from the
        /// last doublings.
        suggested_samples: f64,
        /// A voxel that would give about 30 samples each now, while the
        /// voxels have fewer than that; `None` once they have them, when
        /// the change is what is left: it comes from the rarely reached
        /// edges of the workspace, which a coarser voxel does not settle
        /// (a UR5 at 10⁶ samples: 1.9 % at 0.05 m, 1.8 % at 0.1 m).
        coarser: Option<f64>,
    },
    /// The voxel is coarse against the workspace.
    #[error(
        "a voxel of {voxel} m is coarse against the workspace ({extent:.4} m across): its volume \
         is off by up to a voxel layer; use --voxel {suggested} or finer"
    )]
    CoarseVoxel {
        /// The voxel.
        voxel: f64,
        /// Largest extent of the bounding box.
        extent: f64,
        /// A finer voxel.
        suggested: f64,
    },
    /// Joints whose limits are one value (`lower = upper`, as a URDF
    /// `<limit>` without `lower` and `upper` reads) and so never move.
    #[error(
        "{} {} sampled at one value: {} limits are lower = upper (a URDF <limit> without lower \
         and upper reads as [0, 0]); give the real range with --range NAME=LO:HI",
        names.join(", "),
        if names.len() == 1 { "is" } else { "are" },
        if names.len() == 1 { "its" } else { "their" }
    )]
    PointLimits {
        /// The variables.
        names: Vec<String>,
    },
    /// Every sample lies at one point.
    #[error(
        "every sample is at one position: no joint above the frame moves the sampled point \
         (it lies on their axes, or none moves); sample a point off the axes, fixed in the \
         frame (--point X,Y,Z; point= in Python)"
    )]
    Static,
    /// Every variable that moves the frame was sampled at one value.
    #[error(
        "every sample is at one position: {} {} sampled at one value (a range LO:HI with \
         LO = HI); give {} a range that moves (--range NAME=LO:HI; ranges= in Python)",
        names.join(", "),
        if names.len() == 1 { "is" } else { "are" },
        if names.len() == 1 { "it" } else { "them" }
    )]
    PinnedRanges {
        /// The variables.
        names: Vec<String>,
    },
    /// The frame has no moving joint above it.
    #[error(
        "every sample is at one position: no joint moves frame '{0}' (nothing above it \
         moves); choose a frame after the robot's joints (--frame NAME; frame= in Python)"
    )]
    StaticFrame(String),
    /// The samples lie on a surface or a curve (or in a layer thinner
    /// than the voxels), not in a coordinate plane: almost no voxel is
    /// interior, so the voxel volume is a layer of voxels over the set.
    #[error(
        "the samples lie on a surface or a curve, not in a volume: {interior} of the {voxels} \
         voxels reached {} all six neighbours reached too, so the voxel volume is about the \
         surface's area times the voxel and shrinks with it{}; if the set has a thickness, \
         choose a voxel finer than it (--voxel; voxel= in Python), else read no volume from \
         this run",
        if *interior == 1 { "has" } else { "have" },
        if *flat_hull { ", and the convex hull is flat" } else { "" }
    )]
    Thin {
        /// Occupied voxels.
        voxels: u64,
        /// Of those, the interior ones.
        interior: u64,
        /// Whether the convex hull's volume is nearly zero too (a plane
        /// that is not a coordinate plane).
        flat_hull: bool,
    },
    /// Few samples per dexterity voxel.
    #[error(
        "only {per_cell:.0} samples per dexterity voxel for {bins} direction bins: coverage is \
         underestimated; use more --samples or a larger --dex-voxel"
    )]
    FewDexteritySamples {
        /// Samples per reached dexterity voxel.
        per_cell: f64,
        /// Direction bins.
        bins: u32,
    },
}

/// Samples per occupied voxel below which a volume is called unsettled.
pub const SETTLED_PER_VOXEL: f64 = 20.0;
/// Occupied voxels from which a set without interior voxels is called
/// thin ([`WorkspaceWarning::Thin`]); fewer are the coarse voxel's case.
const THIN_MIN_VOXELS: u64 = 200;
/// The interior share of the occupied voxels below which a settled set is
/// called thin: a solid's is far above (the Puma 560, UR5, Panda and
/// Stanford arm at the default voxel: 84–88 %), a surface's far below (a
/// tilted planar arm: 0; the Puma's `link3`, a point at a fixed distance
/// from the shoulder: 2–3 %).
const THIN_INTERIOR: f64 = 0.1;
/// Relative change at the last doubling above which a volume is unsettled.
pub const SETTLED_CHANGE: f64 = 0.01;

/// The result of [`analyse`].
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace {
    /// Samples drawn.
    pub samples: u64,
    /// Samples asked for (more than drawn when stopped by `until_stable`).
    pub requested: u64,
    /// The seed.
    pub seed: u64,
    /// The sampling range of each variable, in `q` order.
    pub ranges: Vec<(f64, f64)>,
    /// Every sampled position in sample order, when asked for.
    pub points: Vec<Vec3>,
    /// Bounding box, `[min, max]`.
    pub bbox: [Vec3; 2],
    /// Least and greatest distance from the base origin.
    pub reach: [f64; 2],
    /// Occupancy voxel edge, metres.
    pub voxel: f64,
    /// The occupied voxels.
    pub voxels: VoxelSet,
    /// Occupied voxels × voxel³: every voxel holding a sample (an upper
    /// estimate; boundary voxels count whole).
    pub voxel_volume: f64,
    /// Volume of the occupied voxels whose six face neighbours are occupied
    /// too (a lower estimate; the true volume typically lies between).
    pub interior_volume: f64,
    /// Set when every sample lies in one coordinate plane.
    pub plane: Option<Plane>,
    /// Convex hull of the samples (3-D; none for a planar workspace).
    pub hull: Option<HullSize>,
    /// Volume (or area) against samples drawn.
    pub convergence: Vec<ConvergencePoint>,
    /// The tolerance of `until_stable` and whether it was met.
    pub stability: Option<(f64, bool)>,
    /// The dexterous workspace, when asked for.
    pub dexterity: Option<Dexterity>,
    /// Sample-density projections, when asked for.
    pub density: Option<Density>,
    /// The reach bound the grids were sized for.
    pub bound: f64,
    /// What the caller should know about these numbers.
    pub warnings: Vec<WorkspaceWarning>,
}

impl Workspace {
    /// The measure of the workspace: the voxel volume, or the pixel area
    /// for a planar one.
    pub fn measure(&self) -> f64 {
        self.plane.map_or(self.voxel_volume, |p| p.area)
    }
}

/// Receives the sampled positions in sample order, streamed as they are
/// produced: a cloud file writer, for one.
pub trait PointSink: Send {
    /// Called once, before any point, with the number of points to come.
    ///
    /// # Errors
    /// The sink's own.
    fn begin(&mut self, count: u64) -> std::io::Result<()>;
    /// The next positions.
    ///
    /// # Errors
    /// The sink's own.
    fn points(&mut self, points: &[Vec3]) -> std::io::Result<()>;
}

/// Bounding box and reach of a set of positions (finite: the positions
/// stage refuses others).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Stats {
    lo: Vec3,
    hi: Vec3,
    /// Least and greatest squared distance from the base origin (the
    /// square root of the extreme is the extreme of the square roots).
    r2min: f64,
    r2max: f64,
}

impl Stats {
    const EMPTY: Stats = Stats {
        lo: [f64::INFINITY; 3],
        hi: [f64::NEG_INFINITY; 3],
        r2min: f64::INFINITY,
        r2max: 0.0,
    };

    /// Adds every point of `pts`. Four points at a time, each into its own
    /// accumulators, with plain comparisons (one `min`/`max` instruction
    /// each; the NaN rules of `f64::min` cost a compare and a blend more),
    /// so the loop vectorises and no chain waits on the previous point.
    /// Minimum and maximum are exact, so the grouping changes nothing.
    fn add_all(&mut self, pts: &[Vec3]) {
        #[inline(always)]
        fn lt(a: f64, b: f64) -> f64 {
            if a < b {
                a
            } else {
                b
            }
        }
        #[inline(always)]
        fn gt(a: f64, b: f64) -> f64 {
            if a > b {
                a
            } else {
                b
            }
        }
        let mut lo = [f64::INFINITY; 12];
        let mut hi = [f64::NEG_INFINITY; 12];
        let mut r2lo = [f64::INFINITY; 4];
        let mut r2hi = [0.0f64; 4];
        let (groups, rest) = pts.as_chunks::<4>();
        for g in groups {
            for (l, p) in g.iter().enumerate() {
                for k in 0..3 {
                    lo[3 * l + k] = lt(p[k], lo[3 * l + k]);
                    hi[3 * l + k] = gt(p[k], hi[3 * l + k]);
                }
                let r2 = math::dot(*p, *p);
                r2lo[l] = lt(r2, r2lo[l]);
                r2hi[l] = gt(r2, r2hi[l]);
            }
        }
        for p in rest {
            for k in 0..3 {
                lo[k] = lt(p[k], lo[k]);
                hi[k] = gt(p[k], hi[k]);
            }
            let r2 = math::dot(*p, *p);
            r2lo[0] = lt(r2, r2lo[0]);
            r2hi[0] = gt(r2, r2hi[0]);
        }
        for l in 0..4 {
            for k in 0..3 {
                self.lo[k] = lt(lo[3 * l + k], self.lo[k]);
                self.hi[k] = gt(hi[3 * l + k], self.hi[k]);
            }
            self.r2min = lt(r2lo[l], self.r2min);
            self.r2max = gt(r2hi[l], self.r2max);
        }
    }

    fn merge(&mut self, o: &Stats) {
        for k in 0..3 {
            self.lo[k] = self.lo[k].min(o.lo[k]);
            self.hi[k] = self.hi[k].max(o.hi[k]);
        }
        self.r2min = self.r2min.min(o.r2min);
        self.r2max = self.r2max.max(o.r2max);
    }

    /// Least and greatest distance from the base origin.
    fn reach(&self) -> [f64; 2] {
        [self.r2min.sqrt(), self.r2max.sqrt()]
    }
}

fn check_ranges(model: &Model, spec: &WorkspaceSpec) -> Result<(), WorkspaceError> {
    if spec.ranges.len() != model.nq() {
        return Err(WorkspaceError::RangeCount {
            expected: model.nq(),
            got: spec.ranges.len(),
        });
    }
    for (v, &(lo, hi)) in model.variables().iter().zip(&spec.ranges) {
        if v.kind != VariableKind::Quaternion && !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(WorkspaceError::BadRange {
                name: v.name.clone(),
                lo,
                hi,
            });
        }
        if !(hi - lo).is_finite() {
            return Err(WorkspaceError::RangeTooWide {
                name: v.name.clone(),
                lo,
                hi,
            });
        }
    }
    if model.frames().get(spec.frame.0).is_none() {
        return Err(WorkspaceError::UnknownFrame(spec.frame.0));
    }
    if let Some(c) = spec.point.iter().copied().find(|c| !c.is_finite()) {
        return Err(WorkspaceError::BadParameter {
            what: "the point offset",
            range: "finite",
            value: c,
        });
    }
    Ok(())
}

fn checked_bound(model: &Model, spec: &WorkspaceSpec) -> Result<f64, WorkspaceError> {
    let (bound, part, from) = reach_terms(model, spec.frame, spec.point, &spec.ranges);
    if !(bound <= MAX_REACH) {
        let joint = |j: JointId| model.joints()[j.0].name.clone();
        let (largest, fix) = match from {
            ReachPart::Point => (
                "the sampled point and its frame's placement".to_string(),
                "check the point and the model's lengths".to_string(),
            ),
            ReachPart::Placement(j) => (
                format!("the placement (xyz) of joint '{}'", joint(j)),
                "check the model's lengths".to_string(),
            ),
            ReachPart::Motion(j) => {
                let name = joint(j);
                // A mimic joint's range is its master's variable's, times
                // its factor.
                let var = match model.joints()[j.0].source {
                    Source::Scalar { index, scale, .. } => model
                        .variables()
                        .get(index)
                        .map(|v| (v.name.clone(), scale)),
                    _ => None,
                };
                match var {
                    Some((v, scale)) if v != name => (
                        format!(
                            "the travel of joint '{name}', which follows '{v}' times {scale:e}, over \
                             its range"
                        ),
                        format!(
                            "check the mimic multiplier of '{name}', or give '{v}' a smaller range \
                             (--range {v}=LO:HI)"
                        ),
                    ),
                    _ => (
                        format!("the travel of joint '{name}' over its range"),
                        format!("give it a smaller range (--range {name}=LO:HI)"),
                    ),
                }
            }
        };
        return Err(WorkspaceError::Unbounded {
            reach: bound,
            max: MAX_REACH,
            part,
            largest,
            fix,
        });
    }
    Ok(bound)
}

/// The grids of a checked spec.
struct Plan {
    bound: f64,
    lattice: Lattice,
    dex: Option<Lattice>,
}

/// The finest voxel whose lattice over `bound` has at most `max` cells.
fn finest_voxel(bound: f64, max: u64) -> f64 {
    let mut v = round_length(2.0 * bound / (max as f64).cbrt());
    while Lattice::new(v, bound, max).is_err() {
        v *= 1.25;
    }
    v
}

/// Checks `spec` against `model` before anything is sampled: ranges,
/// point, reach, and the grid sizes the voxels imply.
///
/// # Errors
/// The first problem found.
pub fn check(model: &Model, spec: &WorkspaceSpec) -> Result<(), WorkspaceError> {
    plan(model, spec).map(|_| ())
}

fn plan(model: &Model, spec: &WorkspaceSpec) -> Result<Plan, WorkspaceError> {
    check_ranges(model, spec)?;
    if spec.samples == 0 {
        return Err(WorkspaceError::NoSamples);
    }
    if !(spec.voxel.is_finite() && spec.voxel > 0.0) {
        return Err(WorkspaceError::BadVoxel(spec.voxel));
    }
    let bound = checked_bound(model, spec)?;
    if bound > 0.0 && spec.voxel > bound {
        return Err(WorkspaceError::VoxelTooCoarse {
            voxel: spec.voxel,
            reach: bound,
            max_voxel: round_length(2.0 * bound / DEFAULT_VOXELS_ACROSS),
        });
    }
    let lattice =
        Lattice::new(spec.voxel, bound, MAX_CELLS).map_err(|e| WorkspaceError::VoxelTooFine {
            voxel: spec.voxel,
            reach: bound,
            cells: e.cells,
            max: MAX_CELLS,
            min_voxel: finest_voxel(bound, MAX_CELLS),
        })?;
    // A relative change of 1 (100 %) or more is met by any doubling: no
    // stop condition at all (2 read as "2 %" stopped at 8 192 samples).
    if let Some(t) = spec.until_stable {
        if !(t.is_finite() && t > 0.0 && t < 1.0) {
            return Err(WorkspaceError::BadParameter {
                what: "the stability tolerance (a relative change: 0.01 is 1 %)",
                range: "between 0 and 1",
                value: t,
            });
        }
    }
    let dex = match &spec.dexterity {
        None => None,
        Some(d) => {
            if !(1..=64).contains(&d.factor) {
                return Err(WorkspaceError::BadDexFactor(d.factor));
            }
            if !(0.0..=1.0).contains(&d.threshold) {
                return Err(WorkspaceError::BadParameter {
                    what: "the dexterity threshold",
                    range: "within [0, 1]",
                    value: d.threshold,
                });
            }
            let size = spec.voxel * f64::from(d.factor);
            // One more cell per side: dexterity cells are derived from the
            // occupancy cells, which reach half a cell further.
            // Said of the dexterity voxel, with a multiple of the voxel
            // that fits (the finest length alone named the wrong option
            // and was no multiple, so following it failed).
            let l = Lattice::new(size, bound + size, MAX_DEX_CELLS).map_err(|e| {
                let finest = finest_voxel(bound, MAX_DEX_CELLS);
                let mut k = (finest / spec.voxel).ceil().max(1.0);
                while Lattice::new(spec.voxel * k, bound + spec.voxel * k, MAX_DEX_CELLS).is_err()
                    && k < 1e9
                {
                    k += 1.0;
                }
                WorkspaceError::DexVoxelTooFine {
                    dex_voxel: size,
                    voxel: spec.voxel,
                    factor: d.factor,
                    reach: bound,
                    cells: e.cells,
                    max: MAX_DEX_CELLS,
                    suggested: spec.voxel * k,
                }
            })?;
            Some(l)
        }
    };
    Ok(Plan {
        bound,
        lattice,
        dex,
    })
}

fn planar_axis(lo: Vec3, hi: Vec3) -> Option<usize> {
    let ext = math::sub(hi, lo);
    let big = ext.iter().copied().fold(0.0f64, f64::max);
    if !(big > 0.0) {
        return None;
    }
    (0..3)
        .filter(|&k| ext[k] <= 1e-9 * big)
        .min_by(|&a, &b| ext[a].total_cmp(&ext[b]))
}

/// Samples the workspace described by `spec`. `progress` is called between
/// rounds with the number of samples drawn so far.
///
/// # Errors
/// [`WorkspaceError`] for an inconsistent spec (found before sampling), a
/// position that overflows, or when the thread pool cannot be built.
pub fn analyse(
    model: &Model,
    spec: &WorkspaceSpec,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Workspace, WorkspaceError> {
    analyse_into(model, spec, progress, None)
}

/// [`analyse`], streaming every sampled position to `sink` in sample order.
/// With [`WorkspaceSpec::until_stable`] the count is known only at the end,
/// so the positions are streamed by a second pass over the same samples.
///
/// # Errors
/// As [`analyse`]; [`WorkspaceError::Output`] when the sink fails.
pub fn analyse_into(
    model: &Model,
    spec: &WorkspaceSpec,
    progress: &(dyn Fn(u64) + Sync),
    sink: Option<&mut dyn PointSink>,
) -> Result<Workspace, WorkspaceError> {
    analyse_cancellable(model, spec, progress, sink, &AtomicBool::new(false))
}

/// [`analyse_into`] that stops when another thread sets `cancel`: every
/// chunk of [`CHUNK`] samples looks at the flag before it starts, so the
/// run ends within a chunk's work per thread (the rest of the round is
/// skipped), with [`WorkspaceError::Cancelled`].
///
/// # Errors
/// As [`analyse_into`]; [`WorkspaceError::Cancelled`] once `cancel` is set.
pub fn analyse_cancellable(
    model: &Model,
    spec: &WorkspaceSpec,
    progress: &(dyn Fn(u64) + Sync),
    sink: Option<&mut dyn PointSink>,
    cancel: &AtomicBool,
) -> Result<Workspace, WorkspaceError> {
    let plan = plan(model, spec)?;
    in_pool(spec.threads, || match (sink, spec.until_stable) {
        (Some(sink), Some(_)) => {
            let ws = run(model, spec, &plan, progress, None, cancel)?;
            let mut only = spec.clone();
            only.samples = ws.samples;
            only.until_stable = None;
            only.hull = false;
            only.dexterity = None;
            only.density = false;
            only.keep_points = false;
            let plan2 = Plan { dex: None, ..plan };
            run(model, &only, &plan2, &|_| {}, Some(sink), cancel)?;
            Ok(ws)
        }
        (sink, _) => run(model, spec, &plan, progress, sink, cancel),
    })
}

fn in_pool<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T, WorkspaceError> + Send,
) -> Result<T, WorkspaceError> {
    match threads {
        None => f(),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| WorkspaceError::Threads {
                threads: n,
                message: e.to_string(),
            })?
            .install(f),
    }
}

/// What one chunk gives the sequential reducers.
struct ChunkOut {
    stats: Stats,
    /// Points the hull filter kept.
    kept: Vec<Vec3>,
    /// Every position, when a cloud is wanted.
    points: Vec<Vec3>,
    /// First sample outside the grids, if any.
    outside: Option<u64>,
}

/// A round's kept points, waiting for the hull's merge.
struct PendingHull {
    kept: Vec<Vec<Vec3>>,
    /// Whether the round ended at a record (the filter is rebuilt there).
    rebuild: bool,
    /// Samples of the round after it (0: none).
    next: u64,
    /// Samples drawn by the end of the round.
    samples: u64,
    /// Whether the final hull begins after this merge.
    snapshot: bool,
    /// The samples' bounding box after the round.
    lo: Vec3,
    hi: Vec3,
}

impl PendingHull {
    /// Merges the round into `hull`, and rebuilds its filter at a record.
    fn merge_into(self, hull: &mut hull::HullReducer) {
        for kept in &self.kept {
            hull.push_filtered(kept);
        }
        if self.rebuild {
            let flat = planar_axis(self.lo, self.hi);
            if self.next < hull::REBUILD_BEFORE || self.samples > hull::REBUILD_UNTIL {
                hull.end_short_round(self.lo, self.hi, flat);
            } else {
                hull.end_round(self.lo, self.hi, flat, false);
            }
        }
        if self.snapshot {
            hull.snapshot();
        }
    }
}

/// The sampler of `spec`: the variables that cannot move the frame are not
/// drawn (they change no position, and the others keep their values).
fn sampler(model: &Model, spec: &WorkspaceSpec) -> Sampler {
    Sampler::new(model, &spec.ranges, spec.seed).holding(&moving_variables(model, spec.frame))
}

/// The record points: 4096 · 2ᵏ, then the total.
fn next_record(done: u64, total: u64) -> u64 {
    let mut r = FIRST_RECORD;
    while r <= done {
        r *= 2;
    }
    r.min(total)
}

/// Density projections accumulated by the workers.
struct DensityAcc {
    bound: f64,
    counts: [Vec<AtomicU64>; 3],
}

impl DensityAcc {
    fn new(bound: f64) -> Self {
        let n = DENSITY_BINS * DENSITY_BINS;
        let mk = || (0..n).map(|_| AtomicU64::new(0)).collect::<Vec<_>>();
        DensityAcc {
            bound: bound.max(1e-9),
            counts: [mk(), mk(), mk()],
        }
    }

    fn add(&self, pts: &[Vec3]) {
        let n = DENSITY_BINS as f64;
        let bin =
            |c: f64| (((c + self.bound) / (2.0 * self.bound) * n) as usize).min(DENSITY_BINS - 1);
        for p in pts {
            let (x, y, z) = (bin(p[0]), bin(p[1]), bin(p[2]));
            self.counts[0][x * DENSITY_BINS + y].fetch_add(1, Ordering::Relaxed);
            self.counts[1][x * DENSITY_BINS + z].fetch_add(1, Ordering::Relaxed);
            self.counts[2][y * DENSITY_BINS + z].fetch_add(1, Ordering::Relaxed);
        }
    }

    fn finish(self) -> Density {
        let [a, b, c] = self.counts;
        let f = |v: Vec<AtomicU64>| v.into_iter().map(AtomicU64::into_inner).collect();
        Density {
            bound: self.bound,
            bins: DENSITY_BINS,
            counts: [f(a), f(b), f(c)],
        }
    }
}

fn run(
    model: &Model,
    spec: &WorkspaceSpec,
    plan: &Plan,
    progress: &(dyn Fn(u64) + Sync),
    mut sink: Option<&mut dyn PointSink>,
    cancel: &AtomicBool,
) -> Result<Workspace, WorkspaceError> {
    let sampler = sampler(model, spec);
    let target = spec.target();
    positions::Scratch::new(model, target)?;
    let nq = model.nq();
    let occupancy = grid::Occupancy::new(plan.lattice);
    let dex_grid = plan.dex.map(grid::MaskGrid::new);
    let density = spec.density.then(|| DensityAcc::new(plan.bound));
    let mut hull = hull::HullReducer::new();
    let nothing = std::sync::Arc::new(hull::HullFilter::nothing());
    let want_cloud = spec.keep_points || sink.is_some();
    if let Some(s) = sink.as_deref_mut() {
        s.begin(spec.samples)
            .map_err(|e| WorkspaceError::Output(e.to_string()))?;
    }
    let mut points: Vec<Vec3> = Vec::new();
    let mut stats = Stats::EMPTY;
    let mut convergence: Vec<ConvergencePoint> = Vec::new();
    let mut stability = spec.until_stable.map(|t| (t, false));
    let mut done = 0u64;
    // One round of samples, `done..end`, its workers filtering with `filter`.
    let sample_round = |done: u64, end: u64, filter: &hull::HullFilter| {
        let starts: Vec<u64> = (done..end).step_by(CHUNK as usize).collect();
        starts
            .par_iter()
            .map_init(
                || {
                    (
                        positions::Scratch::new(model, target),
                        Vec::<f64>::new(),
                        Vec::<Vec3>::new(),
                        Vec::<Vec3>::new(),
                    )
                },
                |(scratch, q, pts, zs), &c0| {
                    if cancel.load(Ordering::Relaxed) {
                        return Err(WorkspaceError::Cancelled { samples: done });
                    }
                    let scratch = scratch.as_mut().map_err(|e| e.clone())?;
                    let n = ((c0 + CHUNK).min(end) - c0) as usize;
                    q.resize(n * nq, 0.0);
                    pts.resize(n, [0.0; 3]);
                    sampler.fill(c0, q);
                    let z = if dex_grid.is_some() {
                        zs.resize(n, [0.0; 3]);
                        Some(&mut zs[..])
                    } else {
                        None
                    };
                    positions(model, scratch, q, pts, z).map_err(|e| match e {
                        WorkspaceError::NonFinitePosition { sample } => {
                            WorkspaceError::NonFinitePosition {
                                sample: c0 + sample,
                            }
                        }
                        e => e,
                    })?;
                    let mut st = Stats::EMPTY;
                    st.add_all(pts);
                    let mut outside = (occupancy.mark(pts) > 0).then_some(c0);
                    if let (Some(g), Some(d)) = (&dex_grid, &spec.dexterity) {
                        let k = d.factor as i32;
                        let items: Vec<(Cell, u64)> = pts
                            .iter()
                            .zip(zs.iter())
                            .filter_map(|(p, z)| {
                                let c = plan.lattice.cell_of(*p)?;
                                Some((c.map(|i| i.div_euclid(k)), 1u64 << d.bins.bin(*z)))
                            })
                            .collect();
                        if g.or_masks(&items) > 0 {
                            outside = outside.or(Some(c0));
                        }
                    }
                    if let Some(d) = &density {
                        d.add(pts);
                    }
                    let mut kept = Vec::new();
                    filter.keep_into(pts, &mut kept);
                    Ok(ChunkOut {
                        stats: st,
                        kept,
                        points: if want_cloud { pts.clone() } else { Vec::new() },
                        outside,
                    })
                },
            )
            .collect::<Vec<Result<ChunkOut, WorkspaceError>>>()
    };
    // The hull's share of a round (merging its kept points into the bins,
    // and at a record rebuilding the filter) runs while the next round
    // samples. Those workers filter with the hull before that merge; the
    // merge filters each point again with the hull as it was when the
    // round began ([`hull::HullReducer::push_filtered`]), so the bins take
    // what a merge between rounds would let them take.
    let mut pending: Option<PendingHull> = None;
    // The final hull begins with the merge beside the round after which
    // less than a round is left (the hull of ≈ 14 000 points is then built
    // beside that round's sampling, not alone after it; the points that
    // improve a bin later are added at the end). Only in runs of four
    // rounds or more, so that few points are left to add.
    let mut begun = !(spec.hull && spec.samples >= 4 * ROUND);
    loop {
        let round = (done < spec.samples).then(|| {
            let record = next_record(done, spec.samples);
            (record, record.min(done + ROUND))
        });
        if let (Some((_, end)), Some(p), false) = (round, pending.as_mut(), begun) {
            if spec.samples - end < ROUND {
                p.snapshot = true;
                begun = true;
            }
        }
        let filter = if spec.hull {
            hull.shared_filter()
        } else {
            std::sync::Arc::clone(&nothing)
        };
        let (outs, ()) = rayon::join(
            || round.map(|(_, end)| sample_round(done, end, &filter)),
            || {
                if let Some(p) = pending.take() {
                    p.merge_into(&mut hull);
                }
            },
        );
        let (Some(outs), Some((record, end))) = (outs, round) else {
            break;
        };
        let mut kept = Vec::with_capacity(outs.len());
        for out in outs {
            let out = out?;
            if let Some(sample) = out.outside {
                return Err(WorkspaceError::BeyondBound {
                    sample,
                    reach: plan.bound,
                });
            }
            stats.merge(&out.stats);
            if spec.hull {
                kept.push(out.kept);
            }
            if let Some(s) = sink.as_deref_mut() {
                s.points(&out.points)
                    .map_err(|e| WorkspaceError::Output(e.to_string()))?;
            }
            if spec.keep_points {
                points.extend_from_slice(&out.points);
            }
        }
        done = end;
        // The hull's filter is rebuilt at the convergence records only, up
        // to [`hull::REBUILD_UNTIL`] samples (three small hulls for 10⁷).
        // (Not after the last round: no worker reads that filter.)
        pending = Some(PendingHull {
            kept,
            snapshot: false,
            rebuild: spec.hull && done == record && done < spec.samples,
            next: next_record(done, spec.samples).min(done + ROUND) - done,
            samples: done,
            lo: stats.lo,
            hi: stats.hi,
        });
        progress(done);
        if done == record {
            let (cells, measure) = match planar_axis(stats.lo, stats.hi) {
                Some(axis) => {
                    // Cheap enough per record: the grid is bounded.
                    let frozen = snapshot(&occupancy);
                    let px = frozen.projected(axis).0;
                    (px, px as f64 * spec.voxel * spec.voxel)
                }
                None => {
                    let n = occupancy.count();
                    (n, n as f64 * spec.voxel.powi(3))
                }
            };
            let relative_change = convergence
                .last()
                .map(|prev| (measure - prev.measure).abs() / measure.max(f64::MIN_POSITIVE));
            convergence.push(ConvergencePoint {
                samples: done,
                cells,
                measure,
                relative_change,
            });
            if let (Some((tol, met)), Some(rel)) = (stability.as_mut(), relative_change) {
                if rel < *tol {
                    *met = true;
                    break;
                }
            }
        }
    }
    // A run that stopped at a stable record has that round still to merge
    // (its filter rebuild, if any, is left to `finish`).
    if let Some(mut p) = pending.take() {
        p.rebuild = false;
        p.snapshot = false;
        p.merge_into(&mut hull);
    }
    let samples = done;
    let voxels = occupancy.freeze();
    let v3 = spec.voxel.powi(3);
    let voxel_volume = voxels.count() as f64 * v3;
    let interior_volume = voxels.interior_count() as f64 * v3;
    let flat = planar_axis(stats.lo, stats.hi);
    let hull_size = if spec.hull {
        hull.finish(stats.lo, stats.hi, flat)
    } else {
        None
    };
    let plane = flat.map(|axis| {
        let (pixels, interior) = voxels.projected(axis);
        let s2 = spec.voxel * spec.voxel;
        Plane {
            normal_axis: axis,
            offset: 0.5 * (stats.lo[axis] + stats.hi[axis]),
            pixels,
            area: pixels as f64 * s2,
            interior_area: interior as f64 * s2,
            hull_area: hull_size.map(|h| h.measure),
        }
    });
    let dexterity = match (spec.dexterity, dex_grid) {
        (Some(d), Some(g)) => {
            let (_, cells) = g.freeze();
            let bins = f64::from(d.bins.count());
            let cov = |m: u64| f64::from(m.count_ones()) / bins;
            let k = d.factor as i32;
            let dexterous = voxels
                .cells()
                .filter(|c| {
                    let dc = c.map(|i| i.div_euclid(k));
                    cells
                        .binary_search_by(|e| e.0.cmp(&dc))
                        .is_ok_and(|i| cov(cells[i].1) >= d.threshold)
                })
                .count();
            let n = cells.len().max(1) as f64;
            Some(Dexterity {
                spec: d,
                voxel: spec.voxel * f64::from(d.factor),
                dexterous_volume: dexterous as f64 * v3,
                mean_coverage: cells.iter().map(|c| cov(c.1)).sum::<f64>() / n,
                samples_per_cell: samples as f64 / n,
                cells,
            })
        }
        _ => None,
    };
    let mut ws = Workspace {
        samples,
        requested: spec.samples,
        seed: spec.seed,
        ranges: spec.ranges.clone(),
        points,
        bbox: [stats.lo, stats.hi],
        reach: stats.reach(),
        voxel: spec.voxel,
        voxels,
        voxel_volume,
        interior_volume,
        plane,
        hull: if flat.is_some() { None } else { hull_size },
        convergence,
        stability,
        dexterity,
        density: density.map(DensityAcc::finish),
        bound: plan.bound,
        warnings: Vec::new(),
    };
    ws.warnings = warnings(model, spec.frame, &ws);
    Ok(ws)
}

/// A copy of the occupancy so far.
fn snapshot(g: &grid::Occupancy) -> VoxelSet {
    g.snapshot()
}

/// For each variable of `model`, whether it can move `frame`: it drives a
/// joint above the frame, directly or through a mimic joint (a mobile
/// base's wheels, the other arm and the fingers do not).
pub fn moving_variables(model: &Model, frame: FrameId) -> Vec<bool> {
    let vars = model.variables();
    let mut moves = vec![false; vars.len()];
    let support = model
        .frames()
        .get(frame.0)
        .and_then(|f| model.support(f.joint).ok())
        .unwrap_or_default();
    for j in support {
        if let Source::Scalar { index, .. } = model.joints()[j.0].source {
            if let Some(m) = moves.get_mut(index) {
                *m = true;
            }
        }
        for (m, v) in moves.iter_mut().zip(vars) {
            *m |= v.joint == j;
        }
    }
    moves
}

/// The warnings a result deserves (`frame`: the frame sampled).
pub fn warnings(model: &Model, frame: FrameId, ws: &Workspace) -> Vec<WorkspaceWarning> {
    let mut out = Vec::new();
    // The ranges of the variables that cannot move the frame change
    // nothing.
    let vars = model.variables();
    let moves = moving_variables(model, frame);
    let names: Vec<String> = vars
        .iter()
        .zip(&ws.ranges)
        .zip(&moves)
        .filter(|((v, r), m)| {
            **m && v.kind == VariableKind::Angle
                && !(v.lower.is_finite() && v.upper.is_finite())
                && r.0 == -std::f64::consts::PI
                && r.1 == std::f64::consts::PI
        })
        .map(|((v, _), _)| v.name.clone())
        .collect();
    if !names.is_empty() {
        out.push(WorkspaceWarning::UnlimitedAngles { names });
    }
    let point: Vec<String> = vars
        .iter()
        .zip(&ws.ranges)
        .zip(&moves)
        .filter(|((v, r), m)| **m && v.lower == v.upper && r.0 == v.lower && r.1 == v.upper)
        .map(|((v, _), _)| v.name.clone())
        .collect();
    let point_limits = !point.is_empty();
    if point_limits {
        out.push(WorkspaceWarning::PointLimits { names: point });
    }
    let ext = math::sub(ws.bbox[1], ws.bbox[0]);
    let big = ext.iter().copied().fold(0.0f64, f64::max);
    // (One sample is one position whatever the robot: only unsettled.)
    if !(big > 0.0) && ws.samples > 1 {
        // The variables that move the frame, sampled at one value each,
        // by the caller's ranges (not the file's point limits, said above).
        let pinned: Vec<String> = vars
            .iter()
            .zip(&ws.ranges)
            .zip(&moves)
            .filter(|((_, r), m)| **m && r.0 == r.1)
            .map(|((v, _), _)| v.name.clone())
            .collect();
        let all_pinned = moves.iter().zip(&ws.ranges).all(|(m, r)| !*m || r.0 == r.1);
        out.push(if moves.iter().any(|m| *m) && all_pinned {
            if !point_limits {
                WorkspaceWarning::PinnedRanges { names: pinned }
            } else {
                return out;
            }
        } else if moves.iter().any(|m| *m) {
            WorkspaceWarning::Static
        } else {
            let name = model.frames().get(frame.0).map(|f| f.name.clone());
            WorkspaceWarning::StaticFrame(name.unwrap_or_default())
        });
        return out;
    }
    let cells = ws
        .convergence
        .last()
        .map_or(ws.voxels.count(), |c| c.cells)
        .max(1);
    let per_voxel = ws.samples as f64 / cells as f64;
    let change = ws.convergence.last().and_then(|c| c.relative_change);
    // A run that stopped at a looser `until_stable` tolerance it asked for
    // is settled to that tolerance: warning of its change, with more
    // samples advised, would contradict the stop it asked for.
    let settled_change = match ws.stability {
        Some((tolerance, true)) => tolerance.max(SETTLED_CHANGE),
        _ => SETTLED_CHANGE,
    };
    // Voxels full enough to tell, and next to none interior: a set with no
    // thickness (a tilted planar arm, a point that keeps its distance from
    // a joint), whose "volume" is the voxel's. Its volume then never
    // settles (it is the set's area times the voxel, and voxels at its
    // rarely reached edges keep adding to it), so more samples are not
    // advised: the warning below says to read no volume.
    let (voxels, interior) = (ws.voxels.count(), ws.voxels.interior_count());
    let thin = ws.plane.is_none()
        && voxels >= THIN_MIN_VOXELS
        && per_voxel >= SETTLED_PER_VOXEL
        && (interior as f64) < THIN_INTERIOR * voxels as f64;
    if !thin && (per_voxel < SETTLED_PER_VOXEL || change.is_none_or(|c| c > settled_change)) {
        let change = change.unwrap_or(f64::NAN);
        let dims = if ws.plane.is_some() { 2.0 } else { 3.0 };
        // While most voxels have few samples, the volume grows because
        // voxels are still being found, and its change falls fast once
        // they fill: extrapolating it at the slow rate of the later
        // doublings asked for 100× too many (10⁸ for the Puma at 10⁵,
        // which settles by 10⁶). Then ask for about 30 samples a voxel;
        // past that, the change's own extrapolation.
        let suggested_samples = if per_voxel < SETTLED_PER_VOXEL {
            30.0 * cells as f64
        } else {
            (30.0 * cells as f64).max(samples_to_settle(ws.samples, &ws.convergence))
        };
        out.push(WorkspaceWarning::NotSettled {
            per_voxel,
            change: 100.0 * change,
            suggested_samples,
            coarser: (per_voxel < SETTLED_PER_VOXEL).then(|| {
                coarser_length(
                    ws.voxel * (30.0 / per_voxel).max(2.0).powf(1.0 / dims),
                    ws.voxel,
                )
            }),
        });
    }
    if thin {
        let box_volume = ext.iter().product::<f64>();
        out.push(WorkspaceWarning::Thin {
            voxels,
            interior,
            flat_hull: ws
                .hull
                .is_none_or(|h| !(h.measure > 1e-6 * box_volume.max(ws.voxel.powi(3)))),
        });
    }
    if big > 0.0 && ws.voxel > big / 10.0 {
        out.push(WorkspaceWarning::CoarseVoxel {
            voxel: ws.voxel,
            extent: big,
            suggested: round_length(big / DEFAULT_VOXELS_ACROSS),
        });
    }
    if let Some(d) = &ws.dexterity {
        if d.samples_per_cell < 10.0 * f64::from(d.spec.bins.count()) {
            out.push(WorkspaceWarning::FewDexteritySamples {
                per_cell: d.samples_per_cell,
                bins: d.spec.bins.count(),
            });
        }
    }
    out
}

/// Streams the positions of samples `0..count` of `spec` to `sink`, in
/// order (the same positions [`analyse`] samples).
///
/// # Errors
/// As [`analyse`].
pub fn stream_points(
    model: &Model,
    spec: &WorkspaceSpec,
    count: u64,
    sink: &mut dyn PointSink,
) -> Result<(), WorkspaceError> {
    let mut only = spec.clone();
    only.samples = count;
    only.until_stable = None;
    only.hull = false;
    only.dexterity = None;
    only.density = false;
    only.keep_points = false;
    analyse_into(model, &only, &|_| {}, Some(sink)).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_like_degrees_or_past_the_limits_is_a_concern_and_a_plain_one_is_not() {
        let model = crate::robots::by_name("panda").expect("built-in");
        // q1's limits are within ±π; q1 is an angle.
        let v = &model.variables()[0];
        assert!(v.lower.is_finite() && v.upper.is_finite());
        assert_eq!(range_concerns(&model, 0, v.lower, v.upper), vec![]);
        assert_eq!(range_concerns(&model, 0, -0.5, 0.5), vec![]);
        assert_eq!(
            range_concerns(&model, 0, -90.0, 90.0),
            vec![
                RangeConcern::DegreesLike,
                RangeConcern::BeyondLimits {
                    lower: v.lower,
                    upper: v.upper
                }
            ]
        );
        // Past the limits but within a turn: one concern.
        assert_eq!(
            range_concerns(&model, 0, v.lower - 0.1, 0.0),
            vec![RangeConcern::BeyondLimits {
                lower: v.lower,
                upper: v.upper
            }]
        );
        // No such variable: nothing to say.
        assert_eq!(range_concerns(&model, 99, -90.0, 90.0), vec![]);
    }

    #[test]
    fn the_samples_to_settle_assume_a_slow_fall_of_the_change() {
        let points = |changes: &[f64]| -> Vec<ConvergencePoint> {
            let mut v = vec![ConvergencePoint {
                samples: 4096,
                cells: 1,
                measure: 1.0,
                relative_change: None,
            }];
            for (k, &c) in changes.iter().enumerate() {
                v.push(ConvergencePoint {
                    samples: 8192 << k,
                    cells: 1,
                    measure: 1.0,
                    relative_change: Some(c),
                });
            }
            v
        };
        // UR5's history at 10⁶: halving per doubling so far, but the later
        // doublings fall slower; a third per doubling asks for 8×, where
        // it settles (4× did not).
        let ur5 = points(&[0.26, 0.17, 0.09, 0.038, 0.019]);
        assert_eq!(samples_to_settle(1_000_000, &ur5), 8e6);
        // A slower fall seen is used: 2⁻⁰·²⁵ per doubling, 1.9 % → 1 % in 4.
        let slow = points(&[0.0226, 0.019]);
        assert_eq!(samples_to_settle(1_000_000, &slow), 16e6);
        // Settled, no doubling yet, and the bound.
        assert_eq!(samples_to_settle(1000, &points(&[0.005])), 2000.0);
        assert_eq!(samples_to_settle(1000, &points(&[])), 4000.0);
        assert_eq!(samples_to_settle(1 << 40, &points(&[0.9])), 1e12);
    }

    #[test]
    fn stats_of_a_batch_are_those_of_its_points_one_by_one() {
        let mut rng = crate::random::SplitMix64::new(3);
        for n in [0usize, 1, 3, 4, 5, 8, 11, 1000] {
            let pts: Vec<Vec3> = (0..n)
                .map(|_| [0; 3].map(|_: i32| rng.uniform(-2.0, 2.0)))
                .collect();
            let mut s = Stats::EMPTY;
            s.add_all(&pts[..n / 2]);
            s.add_all(&pts[n / 2..]);
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            let (mut rmin, mut rmax) = (f64::INFINITY, 0.0f64);
            for p in &pts {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
                rmin = rmin.min(math::norm(*p));
                rmax = rmax.max(math::norm(*p));
            }
            assert_eq!((s.lo, s.hi), (lo, hi), "{n} points");
            let reach = s.reach();
            if n == 0 {
                assert_eq!((s.r2min, s.r2max), (f64::INFINITY, 0.0));
            } else {
                assert_eq!(reach, [rmin, rmax], "{n} points");
            }
        }
    }
}
