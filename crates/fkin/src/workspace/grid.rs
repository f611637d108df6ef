//! Voxel grids aligned with the base origin: cell `(i, j, k)` is the cube
//! `[i·s, (i+1)·s) × [j·s, (j+1)·s) × [k·s, (k+1)·s)`.
//!
//! A grid covers the cube `[−B, B]³` of a reach bound `B` (every reachable
//! point lies inside), so it is a dense store of known size: [`Lattice::new`]
//! refuses a grid of more than a given number of cells before anything is
//! sampled, and indices can never overflow. Marking is an atomic `OR`, so
//! the result does not depend on the order in which threads mark.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::math::Vec3;

/// A voxel index.
pub type Cell = [i32; 3];

/// The cells of edge `size` covering `[−bound, bound]³`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice {
    size: f64,
    inv: f64,
    /// Axis index `i` is cell `i − half`.
    half: i64,
    side: i64,
}

/// A lattice that would be too large.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TooManyCells {
    /// Cells the lattice would need (may be infinite).
    pub cells: f64,
}

impl Lattice {
    /// The lattice of cells of edge `size` over `[−bound, bound]³`, with at
    /// most `max_cells` cells.
    ///
    /// # Errors
    /// [`TooManyCells`] when it would exceed `max_cells` (or `size` and
    /// `bound` are not positive and finite).
    pub fn new(size: f64, bound: f64, max_cells: u64) -> Result<Self, TooManyCells> {
        let per_axis = 2.0 * ((bound / size).ceil() + 1.0);
        let cells = per_axis.powi(3);
        let usable = size > 0.0 && size.is_finite() && bound >= 0.0 && bound.is_finite();
        if !(usable && cells <= max_cells as f64) {
            return Err(TooManyCells {
                cells: if cells.is_nan() { f64::INFINITY } else { cells },
            });
        }
        let half = (bound / size).ceil() as i64 + 1;
        Ok(Lattice {
            size,
            inv: 1.0 / size,
            half,
            side: 2 * half,
        })
    }

    /// Cell edge in metres.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Cells per axis.
    pub fn side(&self) -> usize {
        self.side as usize
    }

    /// Total cells.
    pub fn len(&self) -> usize {
        (self.side * self.side * self.side) as usize
    }

    /// Whether the lattice has no cells (never: at least 2 per axis).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The cell containing `p` (`None` outside the lattice or non-finite).
    #[inline]
    pub fn cell_of(&self, p: Vec3) -> Option<Cell> {
        let mut c = [0i32; 3];
        for k in 0..3 {
            let t = p[k] * self.inv;
            if !(t >= -(self.half as f64) && t < self.half as f64) {
                return None;
            }
            // Floor without a libm call (baseline x86-64 has no `roundsd`).
            let i = t as i64;
            c[k] = (if i as f64 > t { i - 1 } else { i }) as i32;
        }
        Some(c)
    }

    /// The linear index of cell `c` (`None` outside).
    #[inline]
    pub fn index(&self, c: Cell) -> Option<usize> {
        let (s, h) = (self.side, self.half);
        let ix = i64::from(c[0]) + h;
        let iy = i64::from(c[1]) + h;
        let iz = i64::from(c[2]) + h;
        if ix < 0 || iy < 0 || iz < 0 || ix >= s || iy >= s || iz >= s {
            return None;
        }
        // x-major, so that walking the store yields cells in sorted order.
        Some(((ix * s + iy) * s + iz) as usize)
    }

    /// The index of the cell containing `p`.
    #[inline]
    pub fn index_of(&self, p: Vec3) -> Option<usize> {
        self.cell_of(p).and_then(|c| self.index(c))
    }

    /// The cell of linear index `i`.
    pub fn cell(&self, i: usize) -> Cell {
        let i = i as i64;
        let s = self.side;
        [
            (i / (s * s) - self.half) as i32,
            ((i / s) % s - self.half) as i32,
            (i % s - self.half) as i32,
        ]
    }
}

/// Concurrent occupancy: one bit per cell.
#[derive(Debug)]
pub struct Occupancy {
    lattice: Lattice,
    words: Vec<AtomicU64>,
}

impl Occupancy {
    /// An empty grid over `lattice`.
    pub fn new(lattice: Lattice) -> Self {
        Occupancy {
            lattice,
            words: (0..lattice.len().div_ceil(64))
                .map(|_| AtomicU64::new(0))
                .collect(),
        }
    }

    /// Marks the cells of `points`; returns how many were outside the
    /// lattice (0 when the reach bound holds).
    pub fn mark(&self, points: &[Vec3]) -> u64 {
        // Where the CPU has AVX2 (and so SSE4.1's `roundsd`), a cell is one
        // rounding per coordinate; the baseline's `floor` is a library call.
        #[cfg(all(target_arch = "x86_64", feature = "simd"))]
        {
            struct Job<'a>(&'a Occupancy, &'a [Vec3]);
            impl crate::simd::Avx2Fn for Job<'_> {
                type Output = u64;
                #[inline(always)]
                fn call<const AVX512: bool>(self, _: pulp::x86::V3) -> u64 {
                    self.0.mark_rounding(self.1)
                }
            }
            if let Ok(n) = crate::simd::avx2(Job(self, points)) {
                return n;
            }
        }
        self.mark_portable(points)
    }

    /// [`Occupancy::mark`] with `f64::floor` (one instruction in the
    /// caller's AVX2 context): the cells of [`Lattice::index_of`].
    #[inline(always)]
    #[cfg_attr(not(all(target_arch = "x86_64", feature = "simd")), allow(dead_code))]
    fn mark_rounding(&self, points: &[Vec3]) -> u64 {
        let l = &self.lattice;
        let (h, s) = (l.half as f64, l.side as usize);
        let mut outside = 0;
        for &p in points {
            let t = [p[0] * l.inv, p[1] * l.inv, p[2] * l.inv];
            let inside = t.iter().all(|&t| t >= -h && t < h);
            if !inside {
                outside += 1;
                continue;
            }
            // In range, so `floor(t) + half` is an exact integer in
            // [0, side).
            let c = t.map(|t| (t.floor() + h) as i32 as usize);
            let i = (c[0] * s + c[1]) * s + c[2];
            let w = &self.words[i >> 6];
            let bit = 1u64 << (i & 63);
            if w.load(Ordering::Relaxed) & bit == 0 {
                w.fetch_or(bit, Ordering::Relaxed);
            }
        }
        outside
    }

    fn mark_portable(&self, points: &[Vec3]) -> u64 {
        let mut outside = 0;
        for &p in points {
            match self.lattice.index_of(p) {
                Some(i) => {
                    let w = &self.words[i >> 6];
                    let bit = 1u64 << (i & 63);
                    if w.load(Ordering::Relaxed) & bit == 0 {
                        w.fetch_or(bit, Ordering::Relaxed);
                    }
                }
                None => outside += 1,
            }
        }
        outside
    }

    /// Occupied cells now.
    pub fn count(&self) -> u64 {
        self.words
            .iter()
            .map(|w| u64::from(w.load(Ordering::Relaxed).count_ones()))
            .sum()
    }

    /// A copy of the set so far.
    pub fn snapshot(&self) -> VoxelSet {
        let words: Vec<u64> = self
            .words
            .iter()
            .map(|w| w.load(Ordering::Relaxed))
            .collect();
        let count = words.iter().map(|w| u64::from(w.count_ones())).sum();
        VoxelSet {
            lattice: self.lattice,
            words,
            count,
        }
    }

    /// The finished set.
    pub fn freeze(self) -> VoxelSet {
        let words: Vec<u64> = self.words.into_iter().map(AtomicU64::into_inner).collect();
        let count = words.iter().map(|w| u64::from(w.count_ones())).sum();
        VoxelSet {
            lattice: self.lattice,
            words,
            count,
        }
    }
}

/// A finished set of occupied voxels.
#[derive(Clone, Debug, PartialEq)]
pub struct VoxelSet {
    lattice: Lattice,
    words: Vec<u64>,
    count: u64,
}

impl VoxelSet {
    /// The lattice.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// Occupied cells.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Whether cell `c` is occupied.
    pub fn contains(&self, c: Cell) -> bool {
        self.lattice
            .index(c)
            .is_some_and(|i| self.words[i >> 6] & (1u64 << (i & 63)) != 0)
    }

    /// The occupied cells, sorted.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        self.words.iter().enumerate().flat_map(move |(wi, &w)| {
            let mut bits = w;
            std::iter::from_fn(move || {
                (bits != 0).then(|| {
                    let b = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    self.lattice.cell(wi * 64 + b)
                })
            })
        })
    }

    /// How many occupied cells have all six face neighbours occupied.
    pub fn interior_count(&self) -> u64 {
        const N: [[i32; 3]; 6] = [
            [1, 0, 0],
            [-1, 0, 0],
            [0, 1, 0],
            [0, -1, 0],
            [0, 0, 1],
            [0, 0, -1],
        ];
        self.cells()
            .filter(|c| {
                N.iter()
                    .all(|n| self.contains([c[0] + n[0], c[1] + n[1], c[2] + n[2]]))
            })
            .count() as u64
    }

    /// Occupied pixels of the projection along `axis` and those with all
    /// four neighbours occupied.
    pub fn projected(&self, axis: usize) -> (u64, u64) {
        let (a, b) = other_axes(axis);
        let s = self.lattice.side();
        let h = self.lattice.half;
        let mut px = vec![false; s * s];
        for c in self.cells() {
            px[(c[a] as i64 + h) as usize * s + (c[b] as i64 + h) as usize] = true;
        }
        let at = |i: usize, j: usize| px[i * s + j];
        let mut n = 0;
        let mut interior = 0;
        for i in 0..s {
            for j in 0..s {
                if !at(i, j) {
                    continue;
                }
                n += 1;
                if i > 0
                    && j > 0
                    && i + 1 < s
                    && j + 1 < s
                    && at(i - 1, j)
                    && at(i + 1, j)
                    && at(i, j - 1)
                    && at(i, j + 1)
                {
                    interior += 1;
                }
            }
        }
        (n, interior)
    }
}

/// The two axes other than `axis`, in order.
pub fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// Concurrent 64-bit masks per cell (direction bins for dexterity).
#[derive(Debug)]
pub struct MaskGrid {
    lattice: Lattice,
    words: Vec<AtomicU64>,
}

impl MaskGrid {
    /// An empty grid over `lattice`.
    pub fn new(lattice: Lattice) -> Self {
        MaskGrid {
            lattice,
            words: (0..lattice.len()).map(|_| AtomicU64::new(0)).collect(),
        }
    }

    /// ORs each mask into its cell; returns how many cells were outside
    /// the lattice.
    pub fn or_masks(&self, items: &[(Cell, u64)]) -> u64 {
        let mut outside = 0;
        for &(c, mask) in items {
            match self.lattice.index(c) {
                Some(i) => {
                    let w = &self.words[i];
                    if w.load(Ordering::Relaxed) & mask != mask {
                        w.fetch_or(mask, Ordering::Relaxed);
                    }
                }
                None => outside += 1,
            }
        }
        outside
    }

    /// The non-empty cells with their masks, sorted.
    pub fn freeze(self) -> (Lattice, Vec<(Cell, u64)>) {
        let lattice = self.lattice;
        let cells = self
            .words
            .into_iter()
            .map(AtomicU64::into_inner)
            .enumerate()
            .filter(|(_, m)| *m != 0)
            .map(|(i, m)| (lattice.cell(i), m))
            .collect();
        (lattice, cells)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn cells_and_order() {
        let l = Lattice::new(0.1, 1.0, 1 << 20).unwrap();
        let g = Occupancy::new(l);
        let pts = [
            [0.01, 0.02, 0.03],
            [-0.31, 0.0, 0.29],
            [0.015, 0.025, 0.035],
        ];
        assert_eq!(g.mark(&pts), 0);
        let s = g.freeze();
        assert_eq!(s.count(), 2);
        let cells: Vec<Cell> = s.cells().collect();
        assert_eq!(cells, vec![[-4, 0, 2], [0, 0, 0]]);
        assert!(s.contains([0, 0, 0]) && !s.contains([0, 0, 1]));
        assert!(!s.contains([i32::MAX, 0, 0]));
    }

    #[test]
    fn rounding_and_portable_marks_agree_at_cell_edges() {
        let l = Lattice::new(0.05, 0.87, 1 << 24).unwrap();
        let h = l.half as f64 * 0.05;
        let mut rng = crate::random::SplitMix64::new(4);
        let mut pts: Vec<Vec3> = (0..20_000)
            .map(|_| [0; 3].map(|_| rng.uniform(-1.1 * h, 1.1 * h)))
            .collect();
        // On, just below and just above cell edges and the lattice's ends.
        for k in -20..=20 {
            let e = f64::from(k) * 0.05;
            for x in [e, e.next_down(), e.next_up(), -h, h, h.next_down()] {
                pts.push([x, -x, 0.3 * x]);
            }
        }
        pts.push([f64::NAN, 0.0, 0.0]);
        let (a, b) = (Occupancy::new(l), Occupancy::new(l));
        let outside = a.mark_portable(&pts);
        assert_eq!(b.mark_rounding(&pts), outside);
        assert!(outside > 0);
        assert_eq!(b.mark(&pts), outside);
        let (a, b) = (a.freeze(), b.freeze());
        assert!(a.count() > 1000);
        assert!(a.cells().eq(b.cells()));
    }

    #[test]
    fn interior_of_a_filled_block() {
        let g = Occupancy::new(Lattice::new(0.1, 1.0, 1 << 20).unwrap());
        let mut pts = Vec::new();
        for i in 0..4 {
            for j in 0..3 {
                for k in 0..5 {
                    pts.push([
                        0.1 * i as f64 + 0.05,
                        0.1 * j as f64 + 0.05,
                        0.1 * k as f64 - 0.25,
                    ]);
                }
            }
        }
        g.mark(&pts);
        let s = g.freeze();
        assert_eq!(s.count(), 60);
        // (4 − 2)(3 − 2)(5 − 2) cells have all six neighbours.
        assert_eq!(s.interior_count(), 6);
        // Along z: a 4 × 3 rectangle, (4 − 2)(3 − 2) inside.
        assert_eq!(s.projected(2), (12, 2));
    }

    #[test]
    fn oversized_lattices_are_refused_not_saturated() {
        // 1e-300 m voxels over 1 m: far beyond any store.
        let e = Lattice::new(1e-300, 1.0, 1 << 30).unwrap_err();
        assert!(e.cells > 1e300);
        assert!(Lattice::new(1e-9, 1.0, 1 << 30).is_err());
        assert!(Lattice::new(0.0, 1.0, 1 << 30).is_err());
        assert!(Lattice::new(0.1, f64::INFINITY, 1 << 30).is_err());
        assert!(Lattice::new(f64::NAN, 1.0, 1 << 30).is_err());
        // Points beyond the lattice are counted, never folded onto an edge.
        let g = Occupancy::new(Lattice::new(0.5, 1.0, 1 << 20).unwrap());
        assert_eq!(g.mark(&[[1e300, 0.0, 0.0], [f64::NAN, 0.0, 0.0]]), 2);
        assert_eq!(g.count(), 0);
    }

    #[test]
    fn masks_or_together() {
        let g = MaskGrid::new(Lattice::new(0.5, 2.0, 1 << 20).unwrap());
        g.or_masks(&[([0, 0, 0], 0b01), ([0, 0, 0], 0b10), ([-1, 0, 0], 0b10)]);
        assert_eq!(g.or_masks(&[([9, 0, 0], 1)]), 1);
        let (_, cells) = g.freeze();
        assert_eq!(cells, vec![([-1, 0, 0], 0b10), ([0, 0, 0], 0b11)]);
    }
}
