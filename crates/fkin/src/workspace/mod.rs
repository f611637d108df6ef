//! Workspace analysis: the reachable and dexterous workspace of a frame (or
//! of a point fixed in it), estimated by Monte Carlo sampling of the joint
//! space.
//!
//! [`analyse`] draws configurations uniformly within per-variable ranges
//! ([`sampling_ranges`]: the joint limits, `[−π, π)` for unbounded angles,
//! or the caller's overrides), evaluates forward kinematics and
//! accumulates, for the sampled positions:
//! - the bounding box and the reach (least and greatest distance from the
//!   base origin);
//! - voxel occupancy on a grid of edge `voxel` aligned with the base origin,
//!   and its volume (or, for a planar workspace, the occupied area in the
//!   plane);
//! - the convergence of that volume: its value after 4096, 8192, … samples;
//!   with [`WorkspaceSpec::until_stable`] sampling stops at the first
//!   doubling whose relative change is below the tolerance;
//! - the convex-hull volume ([`hull`]);
//! - optionally the dexterous workspace ([`dexterity`]): per coarser voxel,
//!   which of a fixed set of equal-area bins of the frame's z axis
//!   direction were reached.
//!
//! Sample `i` is drawn from [`SplitMix64::for_index`]`(seed, i)`, so results
//! are identical whatever the number of threads, and a run stopped early is
//! a prefix of a longer one. Work is spread over threads with rayon.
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
pub mod dexterity;
pub mod grid;
pub mod hull;

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::math::{self, Vec3};
use crate::model::{FkError, Model, Motion, Source, VariableKind};
use crate::random::SplitMix64;
use crate::{forward_kinematics, Data, FrameId};

pub use dexterity::DirectionBins;
pub use grid::{Cell, VoxelGrid};
pub use hull::HullSize;

/// Samples per task handed to a thread.
const CHUNK: u64 = 1024;
/// Stored points (kept for the hull only) beyond which the store is reduced
/// to possible hull vertices.
const REDUCE_AT: usize = 1 << 21;
/// Samples before the first convergence record.
const FIRST_RECORD: u64 = 4096;

/// Why a workspace analysis could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WorkspaceError {
    /// A length variable has no limits, so no range to sample.
    #[error("joint variable '{0}' is a length without limits; give it a range (NAME=LO:HI)")]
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
    /// `ranges` does not have one entry per variable.
    #[error("{got} ranges for a model with {expected} joint variables")]
    RangeCount {
        /// `model.nq()`.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// Voxel size not positive and finite.
    #[error("voxel size must be a positive length in metres, got {0}")]
    BadVoxel(f64),
    /// Zero samples asked for.
    #[error("at least one sample is needed")]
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
    /// Forward kinematics failed (not expected for sampled configurations).
    #[error(transparent)]
    Fk(#[from] FkError),
}

/// The dexterity part of a [`WorkspaceSpec`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DexteritySpec {
    /// Edge of a dexterity voxel, in metres (coarser than the occupancy voxel,
    /// so that each holds enough samples).
    pub voxel: f64,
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
    /// Keep every sampled position in [`Workspace::points`].
    pub keep_points: bool,
    /// Compute the convex hull.
    pub hull: bool,
    /// The dexterous workspace, if wanted.
    pub dexterity: Option<DexteritySpec>,
    /// Threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
}

impl WorkspaceSpec {
    /// The end effector's origin, the model's own ranges, 10⁶ samples, seed
    /// 0, a 1 cm voxel (see [`auto_voxel`]), hull on, no dexterity, no
    /// points kept.
    ///
    /// # Errors
    /// As [`sampling_ranges`].
    pub fn new(model: &Model) -> Result<Self, WorkspaceError> {
        let ranges = sampling_ranges(model, &[])?;
        let frame = model.end_effector();
        Ok(WorkspaceSpec {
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
            threads: None,
        })
    }
}

/// The nearest round length (1, 2 or 5 × 10ᵏ).
fn round_length(raw: f64) -> f64 {
    let k = raw.log10().floor();
    let base = 10f64.powf(k);
    let m = raw / base;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * base
}

/// A round voxel edge (1, 2 or 5 × 10ᵏ m) for a workspace whose bounding
/// box has edges `extent`, sampled `samples` times: coarse enough that each
/// voxel of the workspace (taken as half its box) holds about 30 samples,
/// so that occupancy has settled (and no finer than the largest edge / 2000).
/// A flat box (one edge below 10⁻⁹ of the largest) is treated as an area.
pub fn suggested_voxel(extent: Vec3, samples: u64) -> f64 {
    let big = extent.iter().copied().fold(0.0f64, f64::max);
    if !(big.is_finite() && big > 0.0) {
        return 0.01;
    }
    let n = samples.max(1) as f64;
    let mut sorted = extent;
    sorted.sort_by(f64::total_cmp);
    let settled = if sorted[0] <= 1e-9 * big {
        (0.5 * sorted[1].max(1e-9 * big) * sorted[2] * 30.0 / n).sqrt()
    } else {
        (0.5 * sorted[0] * sorted[1] * sorted[2] * 30.0 / n).cbrt()
    };
    round_length(settled.max(big / 2000.0))
}

/// [`suggested_voxel`] for `spec`'s robot, frame and ranges, from the
/// bounding box of a pilot run of 4096 samples (the first samples of the seed).
///
/// # Errors
/// As [`analyse`].
pub fn auto_voxel(model: &Model, spec: &WorkspaceSpec) -> Result<f64, WorkspaceError> {
    let mut pilot = spec.clone();
    pilot.samples = FIRST_RECORD;
    pilot.hull = false;
    pilot.keep_points = false;
    pilot.dexterity = None;
    pilot.until_stable = None;
    let bound = reach_bound(model, spec.frame, spec.point, &spec.ranges);
    pilot.voxel = if bound.is_finite() && bound > 0.0 {
        bound / 16.0
    } else {
        1.0
    };
    let ws = analyse(model, &pilot, &|_| {})?;
    Ok(suggested_voxel(
        math::sub(ws.bbox[1], ws.bbox[0]),
        spec.samples,
    ))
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

/// An upper bound on `|p|` for every reachable position `p` of `point` in
/// `frame` with `q` within `ranges`: the sum along the chain of the
/// placements' and motions' largest translations (triangle inequality).
pub fn reach_bound(model: &Model, frame: FrameId, point: Vec3, ranges: &[(f64, f64)]) -> f64 {
    let Some(f) = model.frames().get(frame.0) else {
        return f64::INFINITY;
    };
    let span = |i: usize| {
        ranges
            .get(i)
            .map_or(f64::INFINITY, |(lo, hi)| lo.abs().max(hi.abs()))
    };
    let mut bound = math::norm(f.placement.translation) + math::norm(point);
    for j in model.support(f.joint).into_iter().flatten() {
        let joint = &model.joints()[j.0];
        bound += math::norm(joint.placement.translation) + math::norm(joint.post.translation);
        let scalar = match joint.source {
            Source::Scalar {
                index,
                scale,
                offset,
            } => scale.abs() * span(index) + offset.abs(),
            _ => 0.0,
        };
        bound += match joint.motion {
            Motion::PrismaticX | Motion::PrismaticY | Motion::PrismaticZ | Motion::Prismatic(_) => {
                scalar
            }
            Motion::Helical(_, pitch) => pitch.abs() * scalar,
            Motion::Planar | Motion::Floating => match joint.source {
                Source::Block { start } => {
                    let n = if joint.motion == Motion::Planar { 2 } else { 3 };
                    (0..n).map(|k| span(start + k).powi(2)).sum::<f64>().sqrt()
                }
                _ => 0.0,
            },
            _ => 0.0,
        };
    }
    bound
}

/// One point of the convergence record.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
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
    /// Each reached dexterity voxel and its mask of reached direction bins.
    pub cells: Vec<(Cell, u64)>,
    /// Volume of dexterity voxels reached at all, m³.
    pub reachable_volume: f64,
    /// Volume of dexterity voxels whose coverage is at least the threshold, m³.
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

/// The result of [`analyse`].
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace {
    /// Samples drawn.
    pub samples: u64,
    /// Samples asked for (more than drawn when stopped by `until_stable`).
    pub requested: u64,
    /// The seed.
    pub seed: u64,
    /// Every sampled position in sample order, when asked for.
    pub points: Vec<Vec3>,
    /// Bounding box, `[min, max]`.
    pub bbox: [Vec3; 2],
    /// Least and greatest distance from the base origin.
    pub reach: [f64; 2],
    /// Occupancy voxel edge, metres.
    pub voxel: f64,
    /// Occupied voxels, sorted.
    pub cells: Vec<Cell>,
    /// `cells.len() · voxel³`: every voxel holding a sample (an upper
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
    /// The reach bound the grids were sized for.
    pub bound: f64,
}

/// How one variable is drawn.
#[derive(Clone, Copy)]
enum Draw {
    Uniform(f64, f64),
    /// First of four quaternion components.
    Quaternion,
    /// Filled by the preceding `Quaternion`.
    Skip,
}

struct Sampler<'a> {
    model: &'a Model,
    draws: Vec<Draw>,
    joint: usize,
    local_point: Vec3,
    local_z: Vec3,
    seed: u64,
}

impl Sampler<'_> {
    #[inline]
    fn configuration(&self, i: u64, q: &mut [f64]) {
        let mut rng = SplitMix64::for_index(self.seed, i);
        for (k, d) in self.draws.iter().enumerate() {
            match *d {
                Draw::Uniform(lo, width) => q[k] = lo + width * rng.next_f64(),
                Draw::Quaternion => {
                    let mut n2 = 0.0;
                    while n2 < 1e-12 {
                        for c in &mut q[k..k + 4] {
                            *c = normal(&mut rng);
                        }
                        n2 = q[k..k + 4].iter().map(|c| c * c).sum::<f64>();
                    }
                    let inv = 1.0 / n2.sqrt();
                    for c in &mut q[k..k + 4] {
                        *c *= inv;
                    }
                }
                Draw::Skip => {}
            }
        }
    }

    /// Position and z axis of the target for sample `i`.
    #[inline]
    fn sample(&self, data: &mut Data, q: &mut [f64], i: u64) -> Result<(Vec3, Vec3), FkError> {
        self.configuration(i, q);
        forward_kinematics(self.model, data, q)?;
        let w = &data.world_from_joint()[self.joint];
        let p = math::add(w.rotation.apply(self.local_point), w.translation);
        Ok((p, w.rotation.apply(self.local_z)))
    }
}

fn normal(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64();
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

struct ChunkOut {
    fresh: u64,
    lo: Vec3,
    hi: Vec3,
    rmin: f64,
    rmax: f64,
    points: Vec<Vec3>,
}

fn check(model: &Model, spec: &WorkspaceSpec) -> Result<(), WorkspaceError> {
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
    }
    if !(spec.voxel.is_finite() && spec.voxel > 0.0) {
        return Err(WorkspaceError::BadVoxel(spec.voxel));
    }
    if spec.samples == 0 {
        return Err(WorkspaceError::NoSamples);
    }
    if model.frames().get(spec.frame.0).is_none() {
        return Err(WorkspaceError::UnknownFrame(spec.frame.0));
    }
    if !spec.point.iter().all(|c| c.is_finite()) {
        return Err(WorkspaceError::BadParameter {
            what: "the point offset",
            range: "finite",
            value: spec
                .point
                .iter()
                .copied()
                .find(|c| !c.is_finite())
                .unwrap_or(0.0),
        });
    }
    if let Some(t) = spec.until_stable {
        if !(t.is_finite() && t > 0.0) {
            return Err(WorkspaceError::BadParameter {
                what: "the stability tolerance",
                range: "positive",
                value: t,
            });
        }
    }
    if let Some(d) = &spec.dexterity {
        if !(d.voxel.is_finite() && d.voxel > 0.0) {
            return Err(WorkspaceError::BadVoxel(d.voxel));
        }
        if !(0.0..=1.0).contains(&d.threshold) {
            return Err(WorkspaceError::BadParameter {
                what: "the dexterity threshold",
                range: "within [0, 1]",
                value: d.threshold,
            });
        }
    }
    Ok(())
}

fn planar_axis(lo: Vec3, hi: Vec3) -> Option<usize> {
    let ext = math::sub(hi, lo);
    let big = ext.iter().copied().fold(0.0f64, f64::max);
    if big <= 0.0 {
        return None;
    }
    (0..3)
        .filter(|&k| ext[k] <= 1e-9 * big)
        .min_by(|&a, &b| ext[a].total_cmp(&ext[b]))
}

fn projected_pixels(cells: &[(Cell, u64)], axis: usize) -> Vec<[i32; 2]> {
    let (a, b) = match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let mut px: Vec<[i32; 2]> = cells.iter().map(|(c, _)| [c[a], c[b]]).collect();
    px.sort_unstable();
    px.dedup();
    px
}

fn interior_pixels(px: &[[i32; 2]]) -> u64 {
    px.iter()
        .filter(|p| {
            [[1, 0], [-1, 0], [0, 1], [0, -1]]
                .iter()
                .all(|n| px.binary_search(&[p[0] + n[0], p[1] + n[1]]).is_ok())
        })
        .count() as u64
}

/// Samples the workspace described by `spec`. `progress` is called from the
/// worker threads with the number of samples drawn so far.
///
/// # Errors
/// [`WorkspaceError`] for an inconsistent spec or when the thread pool
/// cannot be built.
pub fn analyse(
    model: &Model,
    spec: &WorkspaceSpec,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Workspace, WorkspaceError> {
    check(model, spec)?;
    match spec.threads {
        None => run(model, spec, progress),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .build()
                .map_err(|e| WorkspaceError::Threads {
                    threads: n,
                    message: e.to_string(),
                })?;
            pool.install(|| run(model, spec, progress))
        }
    }
}

fn run(
    model: &Model,
    spec: &WorkspaceSpec,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Workspace, WorkspaceError> {
    let frame = &model.frames()[spec.frame.0];
    let vars = model.variables();
    let mut draws = Vec::with_capacity(vars.len());
    let mut k = 0;
    while k < vars.len() {
        if vars[k].kind == VariableKind::Quaternion {
            draws.extend([Draw::Quaternion, Draw::Skip, Draw::Skip, Draw::Skip]);
            k += 4;
        } else {
            let (lo, hi) = spec.ranges[k];
            draws.push(Draw::Uniform(lo, hi - lo));
            k += 1;
        }
    }
    draws.truncate(vars.len());
    let sampler = Sampler {
        model,
        draws,
        joint: frame.joint.0,
        local_point: frame.placement.transform_point(spec.point),
        local_z: frame.placement.rotation.columns()[2],
        seed: spec.seed,
    };
    let bound = reach_bound(model, spec.frame, spec.point, &spec.ranges);
    let grid = VoxelGrid::new(spec.voxel, bound, false);
    let dex_grid = spec.dexterity.map(|d| VoxelGrid::new(d.voxel, bound, true));
    let need_points = spec.keep_points || spec.hull;
    let done = AtomicU64::new(0);

    let mut points: Vec<Vec3> = Vec::new();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let (mut rmin, mut rmax) = (f64::INFINITY, 0.0f64);
    let mut occupied = 0u64;
    let mut convergence: Vec<ConvergencePoint> = Vec::new();
    let mut stability = spec.until_stable.map(|t| (t, false));
    let mut start = 0u64;
    let mut end = FIRST_RECORD.min(spec.samples);
    loop {
        let chunks: Vec<u64> = (start..end).step_by(CHUNK as usize).collect();
        let outs: Vec<Result<ChunkOut, FkError>> = chunks
            .par_iter()
            .map_init(
                || (Data::new(model), model.neutral()),
                |(data, q), &c0| {
                    let c1 = (c0 + CHUNK).min(end);
                    let mut pts = Vec::with_capacity((c1 - c0) as usize);
                    let mut dirs = Vec::new();
                    let mut out = ChunkOut {
                        fresh: 0,
                        lo: [f64::INFINITY; 3],
                        hi: [f64::NEG_INFINITY; 3],
                        rmin: f64::INFINITY,
                        rmax: 0.0,
                        points: Vec::new(),
                    };
                    for i in c0..c1 {
                        let (p, z) = sampler.sample(data, q, i)?;
                        for ((l, h), c) in out.lo.iter_mut().zip(&mut out.hi).zip(p) {
                            *l = l.min(c);
                            *h = h.max(c);
                        }
                        let r = math::norm(p);
                        out.rmin = out.rmin.min(r);
                        out.rmax = out.rmax.max(r);
                        pts.push(p);
                        if let Some(d) = &spec.dexterity {
                            dirs.push((p, 1u64 << d.bins.bin(z)));
                        }
                    }
                    out.fresh = grid.mark_points(&pts);
                    if let Some(g) = &dex_grid {
                        g.or_masks(&dirs);
                    }
                    if need_points {
                        out.points = pts;
                    }
                    let n = done.fetch_add(c1 - c0, Ordering::Relaxed) + (c1 - c0);
                    progress(n);
                    Ok(out)
                },
            )
            .collect();
        for out in outs {
            let out = out?;
            occupied += out.fresh;
            for a in 0..3 {
                lo[a] = lo[a].min(out.lo[a]);
                hi[a] = hi[a].max(out.hi[a]);
            }
            rmin = rmin.min(out.rmin);
            rmax = rmax.max(out.rmax);
            points.extend_from_slice(&out.points);
        }
        if spec.hull && !spec.keep_points && points.len() >= REDUCE_AT {
            hull::reduce(&mut points, lo, hi, planar_axis(lo, hi));
        }
        let (cells, measure) = match planar_axis(lo, hi) {
            Some(axis) => {
                let px = projected_pixels(&grid.cells(), axis).len() as u64;
                (px, px as f64 * spec.voxel * spec.voxel)
            }
            None => (occupied, occupied as f64 * spec.voxel.powi(3)),
        };
        let relative_change = convergence
            .last()
            .map(|prev| (measure - prev.measure).abs() / measure.max(f64::MIN_POSITIVE));
        convergence.push(ConvergencePoint {
            samples: end,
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
        if end >= spec.samples {
            break;
        }
        start = end;
        end = (end * 2).min(spec.samples);
    }
    let samples = end;

    let cells_v = grid.cells();
    let cells: Vec<Cell> = cells_v.iter().map(|c| c.0).collect();
    let voxel_volume = cells.len() as f64 * spec.voxel.powi(3);
    let interior_volume = grid.interior_count(&cells) as f64 * spec.voxel.powi(3);
    let mut hull = None;
    let plane = match planar_axis(lo, hi) {
        Some(axis) => {
            let px = projected_pixels(&cells_v, axis);
            let pixels = px.len() as u64;
            let interior = interior_pixels(&px);
            let hull_area = if spec.hull {
                let (a, b) = match axis {
                    0 => (1, 2),
                    1 => (0, 2),
                    _ => (0, 1),
                };
                let flat: Vec<[f64; 2]> = points.iter().map(|p| [p[a], p[b]]).collect();
                hull::hull_area(&flat).map(|h| h.measure)
            } else {
                None
            };
            Some(Plane {
                normal_axis: axis,
                offset: 0.5 * (lo[axis] + hi[axis]),
                pixels,
                area: pixels as f64 * spec.voxel * spec.voxel,
                interior_area: interior as f64 * spec.voxel * spec.voxel,
                hull_area,
            })
        }
        None => {
            if spec.hull {
                hull = hull::hull_volume(&points, lo, hi);
            }
            None
        }
    };
    if !spec.keep_points {
        points = Vec::new();
    }
    let dexterity = match (spec.dexterity, dex_grid) {
        (Some(d), Some(g)) => {
            let cells = g.cells();
            let bins = f64::from(d.bins.count());
            let cov = |m: u64| f64::from(m.count_ones()) / bins;
            let dexterous = cells.iter().filter(|c| cov(c.1) >= d.threshold).count();
            let n = cells.len().max(1) as f64;
            Some(Dexterity {
                spec: d,
                reachable_volume: cells.len() as f64 * d.voxel.powi(3),
                dexterous_volume: dexterous as f64 * d.voxel.powi(3),
                mean_coverage: cells.iter().map(|c| cov(c.1)).sum::<f64>() / n,
                samples_per_cell: samples as f64 / n,
                cells,
            })
        }
        _ => None,
    };
    Ok(Workspace {
        samples,
        requested: spec.samples,
        seed: spec.seed,
        points,
        bbox: [lo, hi],
        reach: [rmin, rmax],
        voxel: spec.voxel,
        cells,
        voxel_volume,
        interior_volume,
        plane,
        hull,
        convergence,
        stability,
        dexterity,
        bound,
    })
}
