//! Convex hull of a stream of points, in fixed memory.
//!
//! [`HullReducer`] is the hull stage of the workspace pipeline. While a
//! round runs, the workers drop the points that the hull built before the
//! previous round was merged shows to be useless (that merge runs beside
//! them): inside its inner ball, or no farther than the point their
//! direction bin held ([`HullFilter::keep_into`]); the reducer filters
//! theirs again with the hull the round began with, its faces included
//! ([`HullReducer::push_filtered`]), and keeps, of those, the farthest
//! from a fixed centre in each direction bin, and rebuilds the hull of
//! those (3-D: our own quickhull in `f64`, `workspace::convex`, with the
//! `quickhull` crate in `f32` as the fallback for inputs whose horizon it
//! cannot close; in a coordinate plane: Andrew's monotone chain in `f64`,
//! exact).
//!
//! The inside test is exact and cheap: directions from a centre inside the
//! hull are binned on the six faces of a cube (a gnomonic projection, so a
//! triangle's image is bounded by its corners' images), each bin listing the
//! hull faces seen through it; a point is inside when it is inside the
//! half-spaces of its bin's faces (one of them is the face its ray leaves
//! through). Planes are computed in `f64` from the original points, with a
//! margin, so the filter only drops points that are inside beyond doubt.
//!
//! A long run begins its final hull early ([`HullReducer::snapshot`]):
//! built from the bins beside the last full round's sampling, it is given
//! at the end only the points that improved a bin since
//! (`convex::Growing`).

use std::sync::Arc;

use glam32::Vec3A;
use quickhull::ConvexTriangleMesh;

use crate::math::{self, Vec3};

/// A convex hull's size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullSize {
    /// Volume in m³ (area in m² for a planar workspace).
    pub measure: f64,
    /// Number of hull vertices.
    pub vertices: usize,
    /// Points handed to the last hull computation.
    pub candidates: usize,
}

/// Cube-map bins per face edge of the 3-D filter: those of the reducer
/// ([`KEEP_BINS`]), so that a filter about the reducer's centre also tells
/// the workers which points their bin would not keep.
const BINS_3D: usize = KEEP_BINS;
/// Angular bins of the 2-D filter.
const BINS_2D: usize = 2048;

/// The read-only test the workers apply to every sample.
#[derive(Clone, Debug, Default)]
pub struct HullFilter {
    kind: FilterKind,
}

#[derive(Clone, Debug, Default)]
enum FilterKind {
    /// Keep every point (no hull yet, or a degenerate one).
    #[default]
    All,
    /// Keep nothing (hull not wanted).
    Nothing,
    Solid(Box<Solid>),
    Flat(Box<Flat>),
}

#[derive(Clone, Debug)]
struct Solid {
    centre: Vec3,
    /// Squared radius of a ball about `centre` inside the hull (a one-test
    /// answer for most points).
    inner2: f64,
    /// `(n, offset)`: inside is `n · p <= offset − margin`.
    planes: Arc<[([f64; 3], f64)]>,
    margin: f64,
    /// Per bin, the squared distance from the centre below which its
    /// points are dropped without looking at its faces ([`threshold`]): the
    /// one value the workers read for most of the points beyond the ball,
    /// four bytes a bin so that the table stays in the first-level caches.
    drop_below: Vec<f32>,
    /// Whether `drop_below` holds the reducer's bins ([`Solid::hold`]).
    holds: bool,
    /// Per bin, its faces and inner ball.
    bins: Arc<[Bin]>,
    faces: Arc<[u32]>,
}
// (The hull's tables are shared between copies: a copy made to raise the
// thresholds while workers still read the filter ([`hold_bins`]) copies
// `drop_below` alone.)

/// One direction bin of [`Solid`].
#[derive(Clone, Copy, Debug)]
struct Bin {
    /// The squared radius of a ball about the centre inside the hull in
    /// the bin's directions: the nearest of its faces' planes.
    inner2: f64,
    /// The bin lists `faces[start..end]`.
    start: u32,
    end: u32,
}

#[derive(Clone, Debug)]
struct Flat {
    axes: (usize, usize),
    centre: [f64; 2],
    /// Counter-clockwise polygon.
    poly: Vec<[f64; 2]>,
    margin: f64,
    start: Vec<u32>,
    edges: Vec<u32>,
}

impl HullFilter {
    /// A filter that keeps nothing (when no hull is wanted).
    pub fn nothing() -> Self {
        HullFilter {
            kind: FilterKind::Nothing,
        }
    }

    /// Whether `p` may be a vertex of the hull (false only when it is
    /// strictly inside the current hull).
    #[inline]
    pub fn keeps(&self, p: Vec3) -> bool {
        match &self.kind {
            FilterKind::All => true,
            FilterKind::Nothing => false,
            FilterKind::Solid(s) => !s.inside(p),
            FilterKind::Flat(f) => !f.inside(p),
        }
    }
}

impl HullFilter {
    /// Whether `p` can change what the reducer holds: it is not strictly
    /// inside the current hull ([`HullFilter::keeps`]) and, when the
    /// filter's direction bins are the reducer's, it is farther from the
    /// centre than the point its bin held when the round began (the
    /// reducer would not take it: [`HullReducer::push`] keeps the farthest
    /// point per bin).
    #[inline]
    pub fn may_change(&self, p: Vec3) -> bool {
        match &self.kind {
            FilterKind::Solid(s) => {
                let d = math::sub(p, s.centre);
                let r2 = math::dot(d, d);
                if r2 < s.inner2 {
                    return false;
                }
                let Some(b) = s.bin(p) else {
                    return false;
                };
                !s.drops(b, r2, p)
            }
            _ => self.keeps(p),
        }
    }

    /// Appends to `kept`, in order, the points of `pts` that
    /// [`HullFilter::may_change`], and, when the filter's direction bins
    /// hold the reducer's (its thresholds are the points the reducer's
    /// bins held when the round began), also those of them that are inside
    /// the hull's faces: most points beyond their bin's held point are
    /// outside the hull (76 000 of 86 000 in a default Puma 560 run), and
    /// the merge ([`HullReducer::push_filtered`]) tests the faces anyway,
    /// for the points that improve their bin.
    pub fn keep_into(&self, pts: &[Vec3], kept: &mut Vec<Vec3>) {
        match &self.kind {
            FilterKind::Solid(s) => s.keep_into(pts, kept),
            FilterKind::Nothing => {}
            FilterKind::All => kept.extend_from_slice(pts),
            FilterKind::Flat(f) => kept.extend(pts.iter().copied().filter(|p| !f.inside(*p))),
        }
    }
}

/// Points per block of [`Solid::keep_staged`].
const PASS: usize = 64;

/// For each mask of four lanes, the lanes set in it, in order, a byte
/// each from the lowest (the rest of the four zero): the compaction of a
/// group of four.
const OUTSIDE_LANES: [u32; 16] = {
    let mut t = [0u32; 16];
    let mut m = 0;
    while m < 16 {
        let (mut k, mut n) = (0, 0);
        while k < 4 {
            if m >> k & 1 == 1 {
                t[m] |= (k as u32) << (8 * n);
                n += 1;
            }
            k += 1;
        }
        m += 1;
    }
    t
};

/// The number of lanes set in each mask of four.
const OUTSIDE_COUNT: [usize; 16] = {
    let mut t = [0usize; 16];
    let mut m = 0;
    while m < 16 {
        t[m] = (m as u32).count_ones() as usize;
        m += 1;
    }
    t
};

/// The cube-map bin of direction `d` (`u32::MAX` for the zero direction):
/// on the cube face of `d`'s largest component (face `2 · axis`, plus one
/// when that component is negative), the bins of the other two divided by
/// its magnitude, `u, v` in `[−1, 1]` ([`bin_of`]). Without branches or
/// indexing by axis (which axis it is, is random from point to point), so
/// that a loop of them runs four lanes at a time.
#[inline(always)]
fn cube_bin(d: Vec3) -> u32 {
    let a = [d[0].abs(), d[1].abs(), d[2].abs()];
    // x, else y, else z, as
    // `if a0 ≥ a1 && a0 ≥ a2 { 0 } else if a1 ≥ a2 { 1 } else { 2 }`.
    let x = (a[0] >= a[1]) & (a[0] >= a[2]);
    let y = !x & (a[1] >= a[2]);
    // The axis's magnitude and the other two coordinates, in the order
    // (y, z) for x, (z, x) for y, (x, y) for z.
    let pick = |ifx: f64, ify: f64, ifz: f64| {
        if x {
            ifx
        } else if y {
            ify
        } else {
            ifz
        }
    };
    let m = pick(a[0], a[1], a[2]);
    let axis_value = pick(d[0], d[1], d[2]);
    let (u, v) = (pick(d[1], d[2], d[0]) / m, pick(d[2], d[0], d[1]) / m);
    let ax = u32::from(!x) + u32::from(!x & !y);
    let face = 2 * ax + u32::from(axis_value < 0.0);
    let bin = (face * BINS_3D as u32 + bin_of(u) as u32) * BINS_3D as u32 + bin_of(v) as u32;
    if m > 0.0 {
        bin
    } else {
        u32::MAX
    }
}

impl Solid {
    /// [`HullFilter::keep_into`] for a solid hull: in blocks, and in stages
    /// over each block, each a loop without branches on the data: the
    /// squared distances of all points, the indices of those outside the
    /// inner ball (most are inside it), their bins, the indices of those
    /// beyond their bin's threshold, and (when the thresholds are not the
    /// reducer's) the face tests for the few left.
    /// The squared distances and the bins run four points at a time where
    /// the CPU has AVX2 (the same operations in each lane, so the same results);
    /// the loads of the bins' thresholds and faces (mostly outside the
    /// first-level cache) overlap with each other.
    fn keep_into(&self, pts: &[Vec3], kept: &mut Vec<Vec3>) {
        #[cfg(all(target_arch = "x86_64", feature = "simd"))]
        let kept = {
            struct Job<'a>(&'a Solid, &'a [Vec3], &'a mut Vec<Vec3>);
            impl crate::simd::Avx2Fn for Job<'_> {
                type Output = ();
                #[inline(always)]
                fn call<const AVX512: bool>(self, _: pulp::x86::V3) {
                    self.0.keep_staged(self.1, self.2);
                }
            }
            match crate::simd::avx2(Job(self, pts, kept)) {
                Ok(()) => return,
                Err(j) => j.2,
            }
        };
        self.keep_staged(pts, kept);
    }

    #[inline(always)]
    fn keep_staged(&self, pts: &[Vec3], kept: &mut Vec<Vec3>) {
        let c = self.centre;
        let faces = !self.holds;
        let mut r2 = [0.0f64; PASS];
        // Four slots of room: a group of four writes all its lanes.
        let mut at = [0u8; PASS + 4];
        let mut dirs = [[0.0f64; 3]; PASS];
        let mut bin = [0u32; PASS];
        for block in pts.chunks(PASS) {
            let r2 = &mut r2[..block.len()];
            for (r, p) in r2.iter_mut().zip(block) {
                let d = math::sub(*p, c);
                *r = math::dot(d, d);
            }
            // The indices of the points outside the ball, four at a time:
            // the lanes' mask picks their offsets from a table (most groups
            // have none).
            let mut n = 0;
            let groups = r2.chunks_exact(4);
            let tail = groups.remainder();
            for (g, r) in groups.enumerate() {
                let out = |k: usize| usize::from(!(r[k] < self.inner2)) << k;
                let mask = out(0) | out(1) | out(2) | out(3);
                // The group's first index in each byte (below 64: no carry).
                let lanes = OUTSIDE_LANES[mask] + (4 * g as u32) * 0x0101_0101;
                at[n..n + 4].copy_from_slice(&lanes.to_le_bytes());
                n += OUTSIDE_COUNT[mask];
            }
            for (i, r) in tail.iter().enumerate() {
                at[n] = (block.len() - tail.len() + i) as u8;
                n += usize::from(!(*r < self.inner2));
            }
            for (d, &i) in dirs[..n].iter_mut().zip(&at[..n]) {
                *d = math::sub(block[usize::from(i)], c);
            }
            for (b, d) in bin[..n].iter_mut().zip(&dirs[..n]) {
                *b = cube_bin(*d);
            }
            let mut m = 0;
            for k in 0..n {
                let below = self
                    .drop_below
                    .get(bin[k] as usize)
                    .map_or(f64::INFINITY, |&t| f64::from(t));
                at[m] = at[k];
                bin[m] = bin[k];
                m += usize::from(!(r2[usize::from(at[k])] < below));
            }
            kept.extend((0..m).filter_map(|k| {
                let p = block[usize::from(at[k])];
                (!(faces && self.inside_faces(bin[k] as usize, p))).then_some(p)
            }));
        }
    }
}

/// The bin of `t` in `[−1, 1]` (a cube-map coordinate): the truncation of
/// `(t + 1) · n / 2`, clamped to `[0, n)`, computed without a conversion
/// instruction (Rust's saturating one has no four-lane form, which would
/// leave a loop of bins scalar): the clamped value plus 2⁵² holds its
/// nearest integer in its low bits, less one when that rounded up.
#[inline]
fn bin_of(t: f64) -> usize {
    const SHIFT: f64 = 4_503_599_627_370_496.0; // 2⁵²
    let x = ((t + 1.0) * 0.5 * BINS_3D as f64)
        .max(0.0)
        .min((BINS_3D - 1) as f64);
    let big = x + SHIFT;
    (big.to_bits() as u32 - u32::from(big - SHIFT > x)) as usize
}

/// The squared distance below which a point of a bin is dropped: inside
/// the bin's inner ball (`r² < inner2`, so inside the hull) or no farther
/// than the point the reducer's bin holds (`r² ≤ best2`, which the bin
/// would not take; −1 when the filter's bins are not the reducer's), as
/// one `f32` rounded down, so that a point it drops is dropped by the
/// `f64` tests too.
fn threshold(inner2: f64, best2: f64) -> f32 {
    // r² ≤ best2 ⇔ r² < next_up(best2).
    let t = inner2.max(best2.next_up());
    let f = t as f32;
    if f64::from(f) > t {
        f.next_down()
    } else {
        f
    }
}

impl Solid {
    #[inline]
    fn inside(&self, p: Vec3) -> bool {
        let d = math::sub(p, self.centre);
        math::dot(d, d) < self.inner2 || self.inside_beyond_ball(p)
    }

    /// [`Solid::inside`] without its first test (for points outside the
    /// inner ball).
    #[inline]
    fn inside_beyond_ball(&self, p: Vec3) -> bool {
        let Some(b) = self.bin(p) else {
            return true;
        };
        let d = math::sub(p, self.centre);
        math::dot(d, d) < self.bins[b].inner2 || self.inside_faces(b, p)
    }

    /// The direction bin of `p` (`None` at the centre, which is inside).
    #[inline]
    fn bin(&self, p: Vec3) -> Option<usize> {
        bin_index(math::sub(p, self.centre))
    }

    /// Whether `p`, seen through bin `b`, is inside the half-spaces of the
    /// bin's faces (the ray from the centre through `p` leaves the hull
    /// through one of them).
    #[inline]
    fn inside_faces(&self, b: usize, p: Vec3) -> bool {
        let bin = self.bins[b];
        self.faces[bin.start as usize..bin.end as usize]
            .iter()
            .all(|&f| {
                let (n, off) = self.planes[f as usize];
                math::dot(n, p) <= off - self.margin
            })
    }

    /// Whether the filter drops `p`, at squared distance `r2` in bin `b`:
    /// inside the inner ball, below the bin's threshold, or inside its
    /// faces.
    #[inline]
    fn drops(&self, b: usize, r2: f64, p: Vec3) -> bool {
        r2 < self.inner2 || r2 < f64::from(self.drop_below[b]) || self.inside_faces(b, p)
    }

    /// Drops, from now on, the points no farther than what the reducer's
    /// `bins` hold (squared distance, point; the filter's bins are theirs).
    fn hold(&mut self, bins: &[(f64, Vec3)]) {
        for ((t, b), slot) in self.drop_below.iter_mut().zip(self.bins.iter()).zip(bins) {
            *t = threshold(b.inner2, slot.0);
        }
        self.holds = true;
    }

    /// The filter for a hull given by its triangles over `pts` (a centre
    /// strictly inside is `centre`); `None` when degenerate.
    fn new(pts: &[Vec3], tris: &[[u32; 3]], centre: Vec3, scale: f64) -> Option<Self> {
        let margin = 1e-9 * scale;
        let mut inner = f64::INFINITY;
        let mut planes = Vec::with_capacity(tris.len());
        // (bin, face) pairs, in face order; sorted by bin below (stable).
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(8 * tris.len());
        // Per bin, the nearest plane of its faces so far.
        let bins = 6 * BINS_3D * BINS_3D;
        let mut nearest = vec![f64::INFINITY; bins];
        for (fi, t) in tris.iter().enumerate() {
            let [a, b, c] = t.map(|i| pts[i as usize]);
            let mut n = math::cross(math::sub(b, a), math::sub(c, a));
            let len = math::norm(n);
            if !(len > 0.0) {
                // A sliver: no plane; its neighbours cover its directions.
                planes.push(([0.0; 3], f64::INFINITY));
                continue;
            }
            n = math::scale(n, 1.0 / len);
            let mut off = math::dot(n, a);
            if math::dot(n, centre) > off {
                n = math::scale(n, -1.0);
                off = -off;
            }
            let h = off - math::dot(n, centre);
            if !(h > 0.0) {
                return None;
            }
            inner = inner.min(h);
            planes.push((n, off));
            let rel = [a, b, c].map(|p| math::sub(p, centre));
            // Most triangles are seen through one cube face only: when its
            // three corners' directions are strictly inside that face's
            // cone (a convex cone), so are all of the triangle's, and the
            // bins it covers are those of its corners' images (the gnomonic
            // projection maps it to a triangle) — no clipping, no other
            // face.
            if let Some((face, [u0, u1, v0, v1])) = one_cube_face(&rel) {
                let (bu0, bu1) = (bin_of(u0), bin_of(u1));
                let (bv0, bv1) = (bin_of(v0), bin_of(v1));
                for bu in bu0..=bu1 {
                    for bv in bv0..=bv1 {
                        let b = (face * BINS_3D + bu) * BINS_3D + bv;
                        pairs.push((b as u32, fi as u32));
                        nearest[b] = nearest[b].min(h);
                    }
                }
                continue;
            }
            for ax in 0..3 {
                for sign in [1.0, -1.0] {
                    // Directions through this cube face have |d| ≥ h and
                    // sign·d[ax] ≥ |d|/√3: clip the triangle there.
                    let cut = h / 3f64.sqrt() * 0.999;
                    let (poly, n) = clip(&rel, ax, sign, cut);
                    if n == 0 {
                        continue;
                    }
                    let (i, j) = ((ax + 1) % 3, (ax + 2) % 3);
                    let (mut u0, mut u1, mut v0, mut v1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
                    for q in &poly[..n] {
                        let m = sign * q[ax];
                        let (u, v) = (q[i] / m, q[j] / m);
                        u0 = u0.min(u);
                        u1 = u1.max(u);
                        v0 = v0.min(v);
                        v1 = v1.max(v);
                    }
                    if u0 > 1.0 || v0 > 1.0 || u1 < -1.0 || v1 < -1.0 {
                        continue;
                    }
                    let face = 2 * ax + usize::from(sign < 0.0);
                    let (bu0, bu1) = (bin_of(u0.max(-1.0)), bin_of(u1.min(1.0)));
                    let (bv0, bv1) = (bin_of(v0.max(-1.0)), bin_of(v1.min(1.0)));
                    for bu in bu0..=bu1 {
                        for bv in bv0..=bv1 {
                            let b = (face * BINS_3D + bu) * BINS_3D + bv;
                            pairs.push((b as u32, fi as u32));
                            nearest[b] = nearest[b].min(h);
                        }
                    }
                }
            }
        }
        // A counting sort: no allocation per bin.
        let mut start = vec![0u32; bins + 1];
        for &(b, _) in &pairs {
            start[b as usize + 1] += 1;
        }
        for b in 0..bins {
            start[b + 1] = start[b + 1].checked_add(start[b])?;
        }
        let mut next = start.clone();
        let mut faces = vec![0u32; pairs.len()];
        for &(b, f) in &pairs {
            let at = &mut next[b as usize];
            faces[*at as usize] = f;
            *at += 1;
        }
        let inner = (inner - 2.0 * margin).max(0.0);
        let bins = nearest
            .iter()
            .zip(start.windows(2))
            .map(|(&h, w)| {
                let r = (h - 2.0 * margin).max(0.0);
                Bin {
                    inner2: r * r,
                    start: w[0],
                    end: w[1],
                }
            })
            .collect::<Vec<Bin>>();
        let drop_below = bins.iter().map(|b| threshold(b.inner2, -1.0)).collect();
        Some(Solid {
            centre,
            inner2: inner * inner,
            planes: planes.into(),
            margin,
            drop_below,
            holds: false,
            bins: bins.into(),
            faces: faces.into(),
        })
    }
}

/// The cube face all three directions `rel` are strictly inside the cone
/// of (each one's largest component, of the same axis and sign, larger than
/// the other two in magnitude), with the bounds `[u0, u1, v0, v1]` of their
/// images on it (the `u, v` of [`cube_bin`]); `None` otherwise.
fn one_cube_face(rel: &[Vec3; 3]) -> Option<(usize, [f64; 4])> {
    let d = rel[0];
    let ax = (0..3).max_by(|&x, &y| d[x].abs().total_cmp(&d[y].abs()))?;
    let negative = d[ax] < 0.0;
    let (i, j) = ((ax + 1) % 3, (ax + 2) % 3);
    let mut b = [f64::MAX, f64::MIN, f64::MAX, f64::MIN];
    for q in rel {
        let m = q[ax].abs();
        if !((q[ax] < 0.0) == negative && m > q[i].abs() && m > q[j].abs()) {
            return None;
        }
        let (u, v) = (q[i] / m, q[j] / m);
        b = [b[0].min(u), b[1].max(u), b[2].min(v), b[3].max(v)];
    }
    Some((2 * ax + usize::from(negative), b))
}

/// The part of triangle `tri` with `sign · p[ax] ≥ cut` (Sutherland–Hodgman).
fn clip(tri: &[Vec3; 3], ax: usize, sign: f64, cut: f64) -> ([Vec3; 4], usize) {
    let f = |p: &Vec3| sign * p[ax] - cut;
    // A triangle cut by one plane keeps at most four corners.
    let (mut out, mut n) = ([[0.0; 3]; 4], 0);
    for k in 0..3 {
        let (p, q) = (tri[k], tri[(k + 1) % 3]);
        let (fp, fq) = (f(&p), f(&q));
        if fp >= 0.0 {
            out[n] = p;
            n += 1;
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            let t = fp / (fp - fq);
            out[n] = math::add(p, math::scale(math::sub(q, p), t));
            n += 1;
        }
    }
    (out, n)
}

/// A monotone "pseudo-angle" of `(x, y)` in `[0, 4)`.
#[inline]
fn pseudo_angle(x: f64, y: f64) -> f64 {
    let s = x.abs() + y.abs();
    if !(s > 0.0) {
        return 0.0;
    }
    let r = y / s;
    if x >= 0.0 {
        if r >= 0.0 {
            r
        } else {
            4.0 + r
        }
    } else {
        2.0 - r
    }
}

#[inline]
fn angle_bin(a: f64) -> usize {
    ((a * 0.25 * BINS_2D as f64) as usize).min(BINS_2D - 1)
}

impl Flat {
    #[inline]
    fn inside(&self, p: Vec3) -> bool {
        let (x, y) = (p[self.axes.0], p[self.axes.1]);
        let (dx, dy) = (x - self.centre[0], y - self.centre[1]);
        if dx == 0.0 && dy == 0.0 {
            return true;
        }
        let b = angle_bin(pseudo_angle(dx, dy));
        let (s, e) = (self.start[b] as usize, self.start[b + 1] as usize);
        let n = self.poly.len();
        self.edges[s..e].iter().all(|&k| {
            let a = self.poly[k as usize];
            let c = self.poly[(k as usize + 1) % n];
            (c[0] - a[0]) * (y - a[1]) - (c[1] - a[1]) * (x - a[0]) >= self.margin
        })
    }

    fn new(poly: Vec<[f64; 2]>, axes: (usize, usize), scale: f64) -> Option<Self> {
        let n = poly.len();
        if n < 3 {
            return None;
        }
        let mut centre = [0.0; 2];
        for p in &poly {
            centre[0] += p[0] / n as f64;
            centre[1] += p[1] / n as f64;
        }
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); BINS_2D];
        for k in 0..n {
            let (a, c) = (poly[k], poly[(k + 1) % n]);
            let ba = angle_bin(pseudo_angle(a[0] - centre[0], a[1] - centre[1]));
            let bc = angle_bin(pseudo_angle(c[0] - centre[0], c[1] - centre[1]));
            // Counter-clockwise: from a's bin forward to c's, wrapping.
            let mut b = ba;
            loop {
                lists[b].push(k as u32);
                if b == bc {
                    break;
                }
                b = (b + 1) % BINS_2D;
            }
        }
        let mut start = vec![0u32];
        let mut edges = Vec::new();
        for l in &lists {
            edges.extend_from_slice(l);
            start.push(u32::try_from(edges.len()).ok()?);
        }
        Some(Flat {
            axes,
            centre,
            poly,
            // Cross products scale with length².
            margin: 1e-9 * scale * scale,
            start,
            edges,
        })
    }
}

/// Andrew's monotone chain: the convex hull of `pts`, counter-clockwise,
/// without collinear points (empty for fewer than 3 distinct points).
pub fn hull_2d(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = pts
        .iter()
        .copied()
        .filter(|q| q[0].is_finite() && q[1].is_finite())
        .collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return Vec::new();
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for &q in &p {
        while h.len() >= 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    let lower = h.len() + 1;
    for &q in p.iter().rev().skip(1) {
        while h.len() >= lower && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    h.pop();
    if h.len() < 3 {
        return Vec::new();
    }
    h
}

/// Twice the signed area of a polygon.
fn twice_area(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// The 3-D hull of `pts`: its vertices (indices into `pts`) and triangles
/// (indices into `pts`). `None` when flat, too few or failed.
fn hull_3d(pts: &[Vec3], centre: Vec3) -> Option<Vec<[u32; 3]>> {
    if pts.len() < 4 {
        return None;
    }
    if let Some(tris) = super::convex::hull(pts) {
        return Some(tris);
    }
    // A horizon our f64 quickhull could not close (near-degenerate input):
    // the `quickhull` crate, in f32 about the centre.
    let keys: Vec<Vec3A> = pts
        .iter()
        .map(|p| {
            let d = math::sub(*p, centre);
            Vec3A::new(d[0] as f32, d[1] as f32, d[2] as f32)
        })
        .collect();
    let mesh = ConvexTriangleMesh::try_from_points(&keys, None).ok()?;
    if mesh.vertices().len() < 4 || mesh.indices().is_empty() {
        return None;
    }
    // Back from the mesh's vertex copies to the original points.
    let bits = |v: &Vec3A| (v.x.to_bits(), v.y.to_bits(), v.z.to_bits());
    let mut index = std::collections::HashMap::with_capacity(mesh.vertices().len());
    for v in mesh.vertices() {
        index.insert(bits(v), u32::MAX);
    }
    for (i, k) in keys.iter().enumerate() {
        if let Some(slot) = index.get_mut(&bits(k)) {
            if *slot == u32::MAX {
                *slot = u32::try_from(i).ok()?;
            }
        }
    }
    let map: Vec<u32> = mesh
        .vertices()
        .iter()
        .map(|v| index.get(&bits(v)).copied().unwrap_or(u32::MAX))
        .collect();
    if map.contains(&u32::MAX) {
        return None;
    }
    Some(
        mesh.indices()
            .iter()
            .map(|t| t.map(|i| map[i as usize]))
            .collect(),
    )
}

/// The corners of `tris` (indices below `n`), each once, in increasing
/// order: a mark per point instead of a sort of the corner list.
fn vertices(n: usize, tris: &[[u32; 3]]) -> Vec<u32> {
    let mut used = vec![false; n];
    for &i in tris.iter().flatten() {
        used[i as usize] = true;
    }
    (0..n as u32).filter(|&i| used[i as usize]).collect()
}

/// Volume enclosed by triangles over `pts` (a fan from `m`, inside).
fn volume(pts: &[Vec3], tris: &[[u32; 3]], m: Vec3) -> f64 {
    tris.iter()
        .map(|t| {
            let a = math::sub(pts[t[0] as usize], m);
            let b = math::sub(pts[t[1] as usize], m);
            let c = math::sub(pts[t[2] as usize], m);
            math::dot(a, math::cross(b, c)).abs() / 6.0
        })
        .sum()
}

/// What the hull reducer has found so far.
#[derive(Clone, Debug, Default)]
enum State {
    /// Before the first round's end: every point is buffered.
    #[default]
    Open,
    /// Radial bins around a centre inside the first points' hull.
    Solid {
        centre: Vec3,
        /// Per cube-map bin: squared distance and the farthest point.
        bins: Vec<(f64, Vec3)>,
        /// Bins improved since the last rebuild.
        changed: usize,
        /// Occupied bins.
        occupied: usize,
        /// The last rebuilt hull: its points and triangles.
        hull: Option<(Vec<Vec3>, Vec<[u32; 3]>)>,
        /// The final hull begun early ([`HullReducer::snapshot`]).
        snapshot: Option<Box<Snapshot>>,
    },
    Flat {
        poly: Vec<[f64; 2]>,
    },
}

/// The final hull of the points the bins held at some point of the run,
/// and what each bin held then.
#[derive(Clone, Debug)]
struct Snapshot {
    held: Vec<f64>,
    hull: super::convex::Growing,
}

/// Cube-map bins per face edge for the kept points.
pub const KEEP_BINS: usize = 48;
/// Bins per block edge merged for the filter's hull.
const FILTER_BLOCK: usize = 3;

/// Rounds shorter than this are not worth a rebuilt filter: a rebuild
/// (the hull of ≈ 1 500 points and the bins' face lists) takes about 2 ms,
/// more than the merge of the extra points the older filter lets through
/// in such a round costs. The thresholds are still updated
/// ([`HullReducer::end_short_round`]).
pub const REBUILD_BEFORE: u64 = 1 << 16;

/// Records after this many samples (the first full round) do not rebuild
/// the filter either; they only raise its bins' thresholds
/// ([`HullReducer::end_short_round`]). The later rebuilds (five in a run of
/// 10⁷ samples, ≈ 1.5 ms each) changed nothing measurable: the default
/// Puma 560 run's hull is the same without them (2.833 601 5 m³, 14 033
/// vertices), and as near the exact hull of every sample at 10⁶ and
/// 3 × 10⁶ samples (1.97 and 2.85 × 10⁻⁴ of its volume below it).
pub const REBUILD_UNTIL: u64 = super::ROUND;

/// The largest side of the box `lo..hi`.
fn extent(lo: Vec3, hi: Vec3) -> f64 {
    math::sub(hi, lo).iter().copied().fold(0.0f64, f64::max)
}

/// Makes the workers' next round skip what the reducer's bins would not
/// take: the filter's thresholds become the bins' points (a copy when
/// workers still read this filter). `false`, and nothing done, unless the
/// state is solid and the filter's bins are the reducer's.
fn hold_bins(state: &State, filter: &mut Arc<HullFilter>) -> bool {
    let (State::Solid { centre, bins, .. }, FilterKind::Solid(s)) = (state, &filter.kind) else {
        return false;
    };
    if s.centre != *centre {
        return false;
    }
    if let FilterKind::Solid(s) = &mut Arc::make_mut(filter).kind {
        s.hold(bins);
    }
    true
}

/// The hull stage of the pipeline. The workers drop the points strictly
/// inside the hull built at the end of the previous round
/// ([`HullReducer::filter`]); the reducer keeps, of the rest, the farthest
/// point from a fixed centre in each of `6 · 48²` equal cube-map direction
/// bins, and rebuilds the hull of those when enough bins improved. Memory
/// is fixed; the hull of the kept points is an inner approximation of the
/// hull of every sample (each of its boundary points is the farthest in
/// its direction), within a few 10⁻⁴ of its volume for smooth workspaces.
/// In a coordinate plane the hull is exact (every vertex is kept).
#[derive(Clone, Debug, Default)]
pub struct HullReducer {
    /// Buffered points (before the first round's end; in a plane, the
    /// polygon's vertices and new points).
    buffer: Vec<Vec3>,
    state: State,
    /// Shared with the workers of the rounds that read it; replaced, never
    /// changed while they may read it (a change clones it first).
    filter: Arc<HullFilter>,
    scale: f64,
    last_candidates: usize,
}

/// Offers `p` to `bins` (about `centre`): it takes its bin when farther
/// than the point held there and not `inside(bin, r²)`.
#[inline]
fn offer(
    bins: &mut [(f64, Vec3)],
    centre: Vec3,
    changed: &mut usize,
    occupied: &mut usize,
    p: Vec3,
    inside: impl Fn(usize, f64) -> bool,
) {
    let d = math::sub(p, centre);
    let Some(b) = bin_index(d) else {
        return;
    };
    let r2 = math::dot(d, d);
    let slot = &mut bins[b];
    if !(r2 > slot.0) || inside(b, r2) {
        return;
    }
    if slot.0 < 0.0 {
        *occupied += 1;
    }
    *slot = (r2, p);
    *changed += 1;
}

/// The bin of direction `d`, for the reducer and the filter alike
/// (`None` for the zero direction).
fn bin_index(d: Vec3) -> Option<usize> {
    let b = cube_bin(d);
    (b != u32::MAX).then_some(b as usize)
}

impl HullReducer {
    /// An empty reducer.
    pub fn new() -> Self {
        HullReducer::default()
    }

    /// The filter for the next round's workers.
    pub fn filter(&self) -> &HullFilter {
        &self.filter
    }

    /// [`HullReducer::filter`], to hand to workers that run while the
    /// reducer goes on (it replaces its filter rather than changing it).
    pub fn shared_filter(&self) -> Arc<HullFilter> {
        Arc::clone(&self.filter)
    }

    /// The centre the filter's directions are taken from (tests).
    #[cfg(test)]
    fn filter_centre(&self) -> Vec3 {
        match &self.filter.kind {
            FilterKind::Solid(s) => s.centre,
            _ => [0.0; 3],
        }
    }

    /// Points held now (buffered, or kept in bins).
    pub fn held(&self) -> usize {
        match &self.state {
            State::Solid { occupied, .. } => *occupied,
            _ => self.buffer.len(),
        }
    }

    /// Adds points kept by workers that filtered with an older filter, in
    /// sample order: those the current filter would also keep
    /// ([`HullFilter::may_change`]), so the bins take what they would have
    /// taken from workers with the current one (and no point that it, or
    /// the older filter, shows to be inside the hull).
    pub fn push_filtered(&mut self, pts: &[Vec3]) {
        let filter = Arc::clone(&self.filter);
        if let (
            State::Solid {
                centre,
                bins,
                changed,
                occupied,
                ..
            },
            FilterKind::Solid(s),
        ) = (&mut self.state, &filter.kind)
        {
            if s.centre == *centre {
                // The filter's bins are the reducer's: one binning serves
                // both, and the inside tests run only for a point that
                // would improve its bin — the points `may_change` and then
                // `push` would take.
                for p in pts {
                    offer(bins, *centre, changed, occupied, *p, |b, r2| {
                        s.drops(b, r2, *p)
                    });
                }
                return;
            }
        }
        for p in pts {
            if filter.may_change(*p) {
                self.push(std::slice::from_ref(p));
            }
        }
    }

    /// Adds points kept by the workers, in sample order.
    pub fn push(&mut self, pts: &[Vec3]) {
        match &mut self.state {
            State::Solid {
                centre,
                bins,
                changed,
                occupied,
                ..
            } => {
                for p in pts {
                    offer(bins, *centre, changed, occupied, *p, |_, _| false);
                }
            }
            _ => self.buffer.extend_from_slice(pts),
        }
    }

    /// Ends a round before a short one (see [`REBUILD_BEFORE`]): once the
    /// bins exist, the filter keeps its hull and only takes the bins'
    /// current points as its thresholds, as [`HullReducer::end_round`] does
    /// when too few bins changed; before that, it is `end_round`.
    pub fn end_short_round(&mut self, lo: Vec3, hi: Vec3, flat_axis: Option<usize>) {
        if flat_axis.is_none() && hold_bins(&self.state, &mut self.filter) {
            self.scale = extent(lo, hi);
            return;
        }
        self.end_round(lo, hi, flat_axis, false);
    }

    /// Ends a round: rebuilds the hull (and the filter) when enough has
    /// changed, or when `force`; `lo`, `hi` are the samples' bounding box so
    /// far and `flat_axis` the axis normal to their plane, when flat.
    pub fn end_round(&mut self, lo: Vec3, hi: Vec3, flat_axis: Option<usize>, force: bool) {
        self.scale = extent(lo, hi);
        if !(self.scale > 0.0) {
            return;
        }
        if let (Some(axis), State::Open | State::Flat { .. }) = (flat_axis, &self.state) {
            if !(force || self.buffer.len() > 4096) {
                return;
            }
            self.rebuild_flat(axis, lo, hi);
            return;
        }
        if let State::Open = self.state {
            if !(force || self.buffer.len() >= 4096) || self.buffer.len() < 4 {
                return;
            }
            let mut m = [0.0; 3];
            for p in &self.buffer {
                m = math::add(m, *p);
            }
            let centre = math::scale(m, 1.0 / self.buffer.len() as f64);
            self.state = State::Solid {
                centre,
                bins: vec![(-1.0, [0.0; 3]); 6 * KEEP_BINS * KEEP_BINS],
                changed: 0,
                occupied: 0,
                hull: None,
                snapshot: None,
            };
            let buf = std::mem::take(&mut self.buffer);
            self.push(&buf);
        }
        let State::Solid {
            centre,
            bins,
            changed,
            occupied,
            hull,
            snapshot,
        } = &mut self.state
        else {
            return;
        };
        if !(force || *changed > (*occupied / 50).max(64)) {
            hold_bins(&self.state, &mut self.filter);
            return;
        }
        *changed = 0;
        if force {
            // The reported hull: the one begun early, given the points
            // that improved a bin since; else of every kept point.
            if let Some(s) = snapshot.take() {
                let mut grown = s.hull;
                let taken = bins
                    .iter()
                    .zip(&s.held)
                    .filter(|(b, held)| b.0 > **held)
                    .all(|(b, _)| grown.insert(b.1).is_some());
                if taken {
                    self.last_candidates = grown.points().len();
                    *hull = Some((grown.points().to_vec(), grown.triangles()));
                    return;
                }
            }
            let pts: Vec<Vec3> = bins.iter().filter(|b| b.0 >= 0.0).map(|b| b.1).collect();
            self.last_candidates = pts.len();
            *hull = hull_3d(&pts, *centre).map(|tris| (pts, tris));
            return;
        }
        // The filter: the hull of the farthest point of each 3 × 3 block of
        // bins — a tenth of the points, so cheap to rebuild, and still an
        // inner hull, so the filter stays exact.
        let n = KEEP_BINS / FILTER_BLOCK;
        let mut pts: Vec<Vec3> = Vec::with_capacity(6 * n * n);
        for face in 0..6 {
            for bu in 0..n {
                for bv in 0..n {
                    let mut best: Option<(f64, Vec3)> = None;
                    for du in 0..FILTER_BLOCK {
                        for dv in 0..FILTER_BLOCK {
                            let (u, v) = (bu * FILTER_BLOCK + du, bv * FILTER_BLOCK + dv);
                            let b = bins[(face * KEEP_BINS + u) * KEEP_BINS + v];
                            if b.0 >= 0.0 && best.is_none_or(|x| b.0 > x.0) {
                                best = Some(b);
                            }
                        }
                    }
                    pts.extend(best.map(|b| b.1));
                }
            }
        }
        let Some(tris) = hull_3d(&pts, *centre) else {
            return;
        };
        let mut m = [0.0; 3];
        let mut used = vec![false; pts.len()];
        let mut k = 0usize;
        for t in &tris {
            for &i in t {
                if !used[i as usize] {
                    used[i as usize] = true;
                    m = math::add(m, pts[i as usize]);
                    k += 1;
                }
            }
        }
        let m = math::scale(m, 1.0 / k.max(1) as f64);
        // About the reducer's centre when it is inside (then the bins are
        // shared), else about the mean of the hull's vertices.
        let solid = match Solid::new(&pts, &tris, *centre, self.scale) {
            Some(mut s) => {
                s.hold(bins);
                Some(s)
            }
            None => Solid::new(&pts, &tris, m, self.scale),
        };
        self.filter = Arc::new(HullFilter {
            kind: solid.map_or(FilterKind::All, |s| FilterKind::Solid(Box::new(s))),
        });
    }

    /// Begins the final hull now, with the points the bins hold, so that
    /// most of its work can run beside the last rounds' sampling;
    /// [`HullReducer::finish`] then adds the points that improve a bin
    /// from here on. That hull holds the bins' final points and some they
    /// replaced, so it is no smaller than theirs and still inside the hull
    /// of every sample. Nothing happens before the first rebuild or in a
    /// plane.
    pub fn snapshot(&mut self) {
        if let State::Solid { bins, snapshot, .. } = &mut self.state {
            let pts: Vec<Vec3> = bins.iter().filter(|b| b.0 >= 0.0).map(|b| b.1).collect();
            let held = bins.iter().map(|b| b.0).collect();
            *snapshot =
                super::convex::Growing::new(pts).map(|hull| Box::new(Snapshot { held, hull }));
        }
    }

    fn rebuild_flat(&mut self, axis: usize, lo: Vec3, hi: Vec3) {
        let axes = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        self.last_candidates = self.buffer.len();
        let flat: Vec<[f64; 2]> = self.buffer.iter().map(|p| [p[axes.0], p[axes.1]]).collect();
        let poly = hull_2d(&flat);
        if poly.is_empty() {
            return;
        }
        let offset = 0.5 * (lo[axis] + hi[axis]);
        self.buffer = poly
            .iter()
            .map(|q| {
                let mut p = [0.0; 3];
                p[axes.0] = q[0];
                p[axes.1] = q[1];
                p[axis] = offset;
                p
            })
            .collect();
        self.filter = Arc::new(HullFilter {
            kind: Flat::new(poly.clone(), axes, self.scale)
                .map_or(FilterKind::All, |f| FilterKind::Flat(Box::new(f))),
        });
        self.state = State::Flat { poly };
    }

    /// The final hull: volume (or area, when flat), vertex count and the
    /// points of the last computation. `None` when the points are too few
    /// or degenerate.
    pub fn finish(&mut self, lo: Vec3, hi: Vec3, flat_axis: Option<usize>) -> Option<HullSize> {
        self.end_round(lo, hi, flat_axis, true);
        match &self.state {
            State::Open => None,
            State::Solid { hull, .. } => {
                let (pts, tris) = hull.as_ref()?;
                let used = vertices(pts.len(), tris);
                let mut m = [0.0; 3];
                for &i in &used {
                    m = math::add(m, pts[i as usize]);
                }
                let m = math::scale(m, 1.0 / used.len().max(1) as f64);
                let v = volume(pts, tris, m);
                (v > 0.0 && v.is_finite()).then_some(HullSize {
                    measure: v,
                    vertices: used.len(),
                    candidates: self.last_candidates,
                })
            }
            State::Flat { poly } => {
                let a = 0.5 * twice_area(poly).abs();
                (a > 0.0 && a.is_finite()).then_some(HullSize {
                    measure: a,
                    vertices: poly.len(),
                    candidates: self.last_candidates,
                })
            }
        }
    }
}

/// The volume of the convex hull of `points`, computed at once (no
/// filtering); `None` when flat or too few.
pub fn hull_volume(points: &[Vec3]) -> Option<HullSize> {
    let (lo, hi) = bounds(points)?;
    let centre = math::scale(math::add(lo, hi), 0.5);
    let tris = hull_3d(points, centre)?;
    let v = volume(points, &tris, centre);
    let used = vertices(points.len(), tris.as_slice());
    (v > 0.0 && v.is_finite()).then_some(HullSize {
        measure: v,
        vertices: used.len(),
        candidates: points.len(),
    })
}

/// The area of the convex hull of 2-D points (`None` for fewer than 3 not
/// on a line).
pub fn hull_area(points: &[[f64; 2]]) -> Option<HullSize> {
    let poly = hull_2d(points);
    let a = 0.5 * twice_area(&poly).abs();
    (a > 0.0 && a.is_finite()).then_some(HullSize {
        measure: a,
        vertices: poly.len(),
        candidates: points.len(),
    })
}

fn bounds(points: &[Vec3]) -> Option<(Vec3, Vec3)> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        if !p.iter().all(|c| c.is_finite()) {
            return None;
        }
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo[0] <= hi[0]).then_some((lo, hi))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    fn ball(n: usize, seed: u64) -> Vec<Vec3> {
        let mut rng = SplitMix64::new(seed);
        let mut out = Vec::new();
        while out.len() < n {
            let p = [
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            ];
            if math::norm(p) <= 1.0 {
                out.push([p[0] * 0.8 + 0.3, p[1] * 0.5, p[2] * 1.2]);
            }
        }
        out
    }

    /// Feeds `pts` through the reducer in rounds of `round`, filtering as
    /// the pipeline's workers do.
    /// The reducer fed as the workspace run feeds it (`staged`: through
    /// [`HullFilter::keep_into`]; else only the points outside the hull).
    fn streamed_with(pts: &[Vec3], round: usize, staged: bool) -> (HullSize, usize, usize) {
        let mut r = HullReducer::new();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let (mut most, mut pushed) = (0, 0);
        for chunk in pts.chunks(round) {
            let mut kept = Vec::new();
            if staged {
                r.filter().keep_into(chunk, &mut kept);
            } else {
                kept.extend(chunk.iter().copied().filter(|p| r.filter().keeps(*p)));
            }
            pushed += kept.len();
            for p in chunk {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            if staged {
                r.push_filtered(&kept);
            } else {
                r.push(&kept);
            }
            most = most.max(r.held());
            r.end_round(lo, hi, None, false);
        }
        (r.finish(lo, hi, None).unwrap(), most, pushed)
    }

    /// As the workspace run feeds it: the workers of a round filter with
    /// the filter of two rounds before (the merge of the round before runs
    /// beside them), and the merge filters again with the filter of the
    /// round before ([`HullReducer::push_filtered`]).
    fn streamed_lagging(pts: &[Vec3], round: usize) -> (HullSize, usize) {
        let mut r = HullReducer::new();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut pending: Option<(Vec<Vec3>, Vec3, Vec3)> = None;
        let mut pushed = 0;
        for chunk in pts.chunks(round) {
            let older = r.shared_filter();
            if let Some((kept, l, h)) = pending.take() {
                r.push_filtered(&kept);
                r.end_round(l, h, None, false);
            }
            let mut kept = Vec::new();
            older.keep_into(chunk, &mut kept);
            pushed += kept.len();
            for p in chunk {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            pending = Some((kept, lo, hi));
        }
        if let Some((kept, _, _)) = pending {
            r.push_filtered(&kept);
        }
        (r.finish(lo, hi, None).unwrap(), pushed)
    }

    #[test]
    fn merging_with_one_binning_takes_what_the_filter_and_push_take() {
        let pts = ball(60_000, 12);
        let mut r = HullReducer::new();
        r.push(&pts[..8192]);
        let (lo, hi) = bounds(&pts).unwrap();
        r.end_round(lo, hi, None, false);
        assert!(matches!(r.filter().kind, FilterKind::Solid(_)));
        assert_eq!(
            r.filter_centre(),
            match &r.state {
                State::Solid { centre, .. } => *centre,
                _ => unreachable!(),
            }
        );
        let mut plain = r.clone();
        r.push_filtered(&pts[8192..]);
        let f = plain.shared_filter();
        let kept: Vec<Vec3> = pts[8192..]
            .iter()
            .copied()
            .filter(|p| f.may_change(*p))
            .collect();
        plain.push(&kept);
        let bins = |r: &HullReducer| match &r.state {
            State::Solid { bins, changed, .. } => (bins.clone(), *changed),
            _ => unreachable!(),
        };
        assert_eq!(bins(&r), bins(&plain));
        assert!(bins(&r).1 > 0);
        assert_eq!(r.finish(lo, hi, None), plain.finish(lo, hi, None));
    }

    #[test]
    fn a_short_round_keeps_the_filters_hull_and_takes_the_bins_thresholds() {
        let pts = ball(60_000, 12);
        let (lo, hi) = bounds(&pts).unwrap();
        let mut r = HullReducer::new();
        r.push(&pts[..8192]);
        r.end_round(lo, hi, None, false);
        let planes = |r: &HullReducer| match &r.filter().kind {
            FilterKind::Solid(s) => (s.planes.clone(), s.drop_below.clone()),
            _ => unreachable!(),
        };
        let (before, below_before) = planes(&r);
        r.push_filtered(&pts[8192..40_000]);
        // A full end of round would rebuild here (enough bins changed) ...
        let mut full = r.clone();
        full.end_round(lo, hi, None, false);
        assert_ne!(planes(&full).0, before);
        // ... the end of a short one keeps the hull and raises thresholds.
        r.end_short_round(lo, hi, None);
        let (after, below_after) = planes(&r);
        assert_eq!(after, before);
        assert!(below_after.iter().zip(&below_before).all(|(a, b)| a >= b));
        assert!(below_after.iter().zip(&below_before).any(|(a, b)| a > b));
        // And the streamed hull is still within 1e-3 of the exact one.
        r.push_filtered(&pts[40_000..]);
        let whole = hull_volume(&pts).unwrap();
        let h = r.finish(lo, hi, None).unwrap();
        assert!(h.measure <= whole.measure * (1.0 + 1e-7));
        assert!(
            h.measure >= whole.measure * (1.0 - 1e-3),
            "{} vs {}",
            h.measure,
            whole.measure
        );
    }

    #[test]
    fn a_merge_beside_the_next_round_keeps_the_hull_within_1e_3() {
        // Workers a round behind let more points through (60 213 against
        // 53 508 here); the merge's filter, faces included, drops them
        // again, so the bins stay as close (8.85e-4 below for both: a point
        // only the older filter drops, inside its inner ball but not inside
        // the newer hull, is rare).
        let pts = ball(200_000, 5);
        let whole = hull_volume(&pts).unwrap();
        let (serial, _, fresh) = streamed_with(&pts, 8192, true);
        let (lagging, stale) = streamed_lagging(&pts, 8192);
        assert!(stale > fresh, "{stale} vs {fresh}");
        assert!(lagging.measure <= whole.measure * (1.0 + 1e-7));
        let gap = |h: HullSize| (whole.measure - h.measure) / whole.measure;
        assert!(gap(lagging) <= 1e-3, "{:e}", gap(lagging));
        assert!(
            (gap(lagging) - gap(serial)).abs() <= 1e-4,
            "{:e} vs {:e}",
            gap(lagging),
            gap(serial)
        );
    }

    fn streamed(pts: &[Vec3], round: usize) -> (HullSize, usize) {
        let (h, most, _) = streamed_with(pts, round, true);
        (h, most)
    }

    #[test]
    fn a_bins_one_threshold_drops_only_what_its_two_tests_drop() {
        let mut rng = SplitMix64::new(3);
        for _ in 0..100_000 {
            let inner2 = rng.uniform(0.0, 1.0);
            let best2 = if rng.next_f64() < 0.2 {
                -1.0
            } else {
                rng.uniform(0.0, 1.2)
            };
            let t = f64::from(threshold(inner2, best2));
            // Just below the threshold: dropped by the f64 tests too.
            let below = t.next_down();
            assert!(below < inner2 || below <= best2, "{inner2} {best2} {t}");
            // Within an f32 step (2⁻²³ relative) of the larger test.
            let exact = inner2.max(best2);
            assert!(t >= exact * (1.0 - 1.2e-7), "{t} vs {exact}");
        }
        // Never above the f64 tests' bound, so a point beyond the one held
        // is never dropped.
        let t = f64::from(threshold(0.25, 0.5));
        assert!(t <= 0.5f64.next_up() && t >= 0.5 * (1.0 - 1.2e-7), "{t}");
        assert_eq!(threshold(f64::INFINITY, -1.0), f32::INFINITY);
    }

    #[test]
    fn a_directions_bin_is_on_its_largest_components_face() {
        let n = BINS_3D as u32;
        let at = |face: u32, u: u32, v: u32| (face * n + u) * n + v;
        assert_eq!(cube_bin([1.0, 0.0, 0.0]), at(0, 24, 24));
        assert_eq!(cube_bin([0.0, 0.0, -2.0]), at(5, 24, 24));
        // y is largest: u from z, v from x.
        assert_eq!(cube_bin([0.5, -1.0, 0.99]), at(3, 47, 36));
        // Ties go to the earlier axis.
        assert_eq!(cube_bin([1.0, 1.0, 0.0]), at(0, 47, 24));
        assert_eq!(cube_bin([0.0, -3.0, -3.0]), at(3, 0, 24));
        assert_eq!(cube_bin([0.0; 3]), u32::MAX);
        assert_eq!(cube_bin([f64::NAN, 0.0, 0.0]), u32::MAX);
        // As the plain branching form, for random directions.
        let mut rng = SplitMix64::new(9);
        for _ in 0..10_000 {
            let d = [0, 1, 2].map(|_| rng.uniform(-1.0, 1.0));
            let a = d.map(f64::abs);
            let ax = if a[0] >= a[1] && a[0] >= a[2] {
                0
            } else if a[1] >= a[2] {
                1
            } else {
                2
            };
            let (i, j) = ((ax + 1) % 3, (ax + 2) % 3);
            let face = 2 * ax + usize::from(d[ax] < 0.0);
            let want = (face * BINS_3D + bin_of(d[i] / a[ax])) * BINS_3D + bin_of(d[j] / a[ax]);
            assert_eq!(cube_bin(d) as usize, want, "{d:?}");
        }
    }

    #[test]
    fn a_bin_is_the_truncation_at_every_edge_and_beyond_the_range() {
        let truncated = |t: f64| (((t + 1.0) * 0.5 * BINS_3D as f64) as usize).min(BINS_3D - 1);
        let mut ts = vec![
            -1.0,
            1.0,
            0.37,
            -0.0,
            -1.5,
            2.0,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
        ];
        for k in 0..=BINS_3D {
            let edge = k as f64 * 2.0 / BINS_3D as f64 - 1.0;
            ts.extend([
                edge,
                edge.next_up(),
                edge.next_down(),
                edge + 1e-9,
                edge - 1e-9,
            ]);
            ts.extend((0..50).map(|i| edge + f64::from(i) / (50.0 * BINS_3D as f64)));
        }
        for t in ts {
            assert_eq!(bin_of(t), truncated(t), "{t}");
        }
    }

    #[test]
    fn skipping_what_the_bins_would_not_take_changes_nothing() {
        // The workers' cut of points no farther than their bin's holds the
        // reducer to the same bins as the full inside test followed by the
        // plain merge, so to the same hull; it hands over a fraction of
        // the points (a quarter of these sparse 2·10⁵; 86 000 of 10⁷ in a
        // default Puma 560 run).
        let pts = ball(200_000, 11);
        let (staged, _, few) = streamed_with(&pts, 8192, true);
        let (plain, _, _) = streamed_with(&pts, 8192, false);
        assert_eq!(staged, plain);
        assert!(few < pts.len() / 3, "{few}");
    }

    #[test]
    fn a_final_hull_begun_early_is_the_hull_of_its_points_and_no_smaller() {
        let pts = ball(200_000, 5);
        let whole = hull_volume(&pts).unwrap();
        let (plain, _, _) = streamed_with(&pts, 8192, true);
        // The same stream, the final hull begun after three quarters.
        let mut r = HullReducer::new();
        let (lo, hi) = bounds(&pts).unwrap();
        for (k, chunk) in pts.chunks(8192).enumerate() {
            let mut kept = Vec::new();
            r.filter().keep_into(chunk, &mut kept);
            r.push_filtered(&kept);
            r.end_round(lo, hi, None, false);
            if k == 18 {
                r.snapshot();
                assert!(matches!(
                    &r.state,
                    State::Solid {
                        snapshot: Some(_),
                        ..
                    }
                ));
            }
        }
        let early = r.finish(lo, hi, None).unwrap();
        let State::Solid {
            hull: Some((points, _)),
            snapshot: None,
            ..
        } = &r.state
        else {
            unreachable!()
        };
        // It holds the points of the bins then, and those that improved a
        // bin after: more candidates, a hull at least as large, still
        // inside the hull of every point.
        assert!(early.candidates > plain.candidates, "{early:?} {plain:?}");
        assert!(early.measure >= plain.measure * (1.0 - 1e-12));
        assert!(early.measure <= whole.measure * (1.0 + 1e-7));
        assert!((whole.measure - early.measure) / whole.measure <= 1e-3);
        let again = hull_volume(points).unwrap();
        assert!((again.measure - early.measure).abs() <= 1e-12 * early.measure);
        assert_eq!(again.vertices, early.vertices);
    }

    #[test]
    fn streamed_hull_equals_the_hull_of_every_point() {
        let pts = ball(200_000, 5);
        let whole = hull_volume(&pts).unwrap();
        let (h, most) = streamed(&pts, 8192);
        // The kept points' hull is inside, within 1e-3 (8.9e-4 here: the
        // surface of a solid ellipsoid of 2·10⁵ uniform points is sparse).
        assert!(h.measure <= whole.measure * (1.0 + 1e-7));
        assert!(
            (h.measure - whole.measure).abs() <= 1e-3 * whole.measure,
            "{} vs {}",
            h.measure,
            whole.measure
        );
        // Bounded: at most one point per bin, whatever the count.
        assert!(most <= 6 * KEEP_BINS * KEEP_BINS, "held {most}");
    }

    #[test]
    fn filter_never_drops_a_hull_vertex() {
        let pts = ball(50_000, 8);
        let mut r = HullReducer::new();
        r.push(&pts[..10_000]);
        let (lo, hi) = bounds(&pts).unwrap();
        r.end_round(lo, hi, None, false);
        // Every point the filter drops is inside the hull of the first 10⁴.
        let whole = hull_volume(&pts).unwrap();
        let kept: Vec<Vec3> = pts[..10_000]
            .iter()
            .chain(pts[10_000..].iter().filter(|p| r.filter().keeps(**p)))
            .copied()
            .collect();
        assert!(kept.len() < 15_000, "{}", kept.len());
        // The staged chunk form keeps, in order, the points that may change
        // the bins, and of the others only some beyond their bin's held
        // point that its faces show to be inside (the merge tests those);
        // the bins take the same from both (a chunk that does not divide
        // the pass, and the centre itself, dropped).
        let mut rest = pts[10_000..].to_vec();
        rest.insert(777, r.filter_centre());
        let mut staged = Vec::new();
        r.filter().keep_into(&rest, &mut staged);
        let one_by_one: Vec<Vec3> = rest
            .iter()
            .copied()
            .filter(|p| r.filter().may_change(*p))
            .collect();
        let mut next = one_by_one.iter().peekable();
        let mut inside = 0;
        for p in &staged {
            if next.peek() == Some(&p) {
                next.next();
            } else {
                assert!(!r.filter().keeps(*p), "{p:?}");
                inside += 1;
            }
        }
        assert_eq!(next.next(), None);
        assert!(inside > 0, "the faces are left to the merge");
        assert!(!staged.contains(&r.filter_centre()));
        let (mut merged, mut plain) = (r.clone(), r.clone());
        merged.push_filtered(&staged);
        plain.push(&one_by_one);
        let bins = |r: &HullReducer| match &r.state {
            State::Solid { bins, changed, .. } => (bins.clone(), *changed),
            _ => unreachable!(),
        };
        assert_eq!(bins(&merged), bins(&plain));
        let again = hull_volume(&kept).unwrap();
        assert!((again.measure - whole.measure).abs() <= 1e-7 * whole.measure);
        // A point just outside a face is kept, the centre dropped.
        assert!(!r.filter().keeps([0.3, 0.0, 0.0]));
        assert!(r.filter().keeps([0.3, 0.0, 1.3]));
    }

    #[test]
    fn cube_volume_exact() {
        let mut pts: Vec<Vec3> = ball(1000, 3).iter().map(|p| math::scale(*p, 0.3)).collect();
        for c in 0..8 {
            pts.push([
                2.0 * f64::from(c & 1) - 1.0,
                f64::from((c >> 1) & 1) - 0.5,
                1.5 * f64::from(c >> 2) - 0.75,
            ]);
        }
        let h = hull_volume(&pts).unwrap();
        assert!((h.measure - 2.0 * 1.0 * 1.5).abs() < 1e-12, "{}", h.measure);
        assert_eq!(h.vertices, 8);
    }

    #[test]
    fn flat_stream_gives_the_polygon_area() {
        let mut rng = SplitMix64::new(4);
        let pts: Vec<Vec3> = (0..100_000)
            .map(|_| {
                let (r, t) = (
                    rng.next_f64().sqrt(),
                    rng.uniform(0.0, std::f64::consts::TAU),
                );
                [r * t.cos(), 0.25, r * t.sin()]
            })
            .collect();
        let mut red = HullReducer::new();
        let (lo, hi) = bounds(&pts).unwrap();
        for chunk in pts.chunks(4096) {
            let kept: Vec<Vec3> = chunk
                .iter()
                .copied()
                .filter(|p| red.filter().keeps(*p))
                .collect();
            red.push(&kept);
            red.end_round(lo, hi, Some(1), false);
        }
        let h = red.finish(lo, hi, Some(1)).unwrap();
        let flat: Vec<[f64; 2]> = pts.iter().map(|p| [p[0], p[2]]).collect();
        let whole = hull_area(&flat).unwrap();
        assert!(
            (h.measure - whole.measure).abs() < 1e-12,
            "{} {}",
            h.measure,
            whole.measure
        );
        assert!(
            whole.measure < std::f64::consts::PI && whole.measure > 0.99 * std::f64::consts::PI
        );
    }

    #[test]
    fn square_area_and_degenerate_inputs() {
        let pts = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 3.0],
            [0.0, 3.0],
            [1.0, 1.0],
            [1.0, 0.0],
        ];
        let h = hull_area(&pts).unwrap();
        assert_eq!(h.measure, 6.0);
        assert_eq!(h.vertices, 4);
        assert!(hull_area(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).is_none());
        assert!(hull_area(&[[f64::NAN, 0.0], [1.0, f64::INFINITY]]).is_none());
        assert!(hull_volume(&[[f64::MAX, f64::MAX, 0.0]; 5]).is_none());
    }
}
