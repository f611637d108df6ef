//! Voxel occupancy on a grid aligned with the base origin: cell `(i, j, k)`
//! is the cube `[i·s, (i+1)·s) × [j·s, (j+1)·s) × [k·s, (k+1)·s)`.
//!
//! A dense atomic store over a cube that bounds every reachable point is
//! used when it fits in [`DENSE_LIMIT_BITS`]; cells outside it (or every
//! cell, when the cube is too large) go to a sparse map. Marking is an
//! `OR`, so the result does not depend on the order in which threads mark.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use crate::math::Vec3;

/// Largest dense store, in bits; beyond it the sparse map is used.
pub const DENSE_LIMIT_BITS: u64 = 1 << 28;

/// A voxel index.
pub type Cell = [i32; 3];

/// The cell containing `p` for cell size `size`.
#[inline]
pub fn cell_of(p: Vec3, size: f64) -> Cell {
    let inv = 1.0 / size;
    [
        floor_i32(p[0] * inv),
        floor_i32(p[1] * inv),
        floor_i32(p[2] * inv),
    ]
}

/// `t.floor() as i32` without a libm call (baseline x86-64 has no `roundsd`):
/// truncate, then step down for negative non-integers. Saturates like `as`.
#[inline]
fn floor_i32(t: f64) -> i32 {
    let i = t as i32;
    if f64::from(i) > t {
        i.saturating_sub(1)
    } else {
        i
    }
}

#[derive(Debug)]
struct Dense {
    /// Cells per axis; axis index `i` is cell `i − half`.
    side: i64,
    half: i64,
    words: Vec<AtomicU64>,
}

impl Dense {
    #[inline]
    fn index(&self, c: Cell) -> Option<usize> {
        let (s, h) = (self.side, self.half);
        let ix = c[0] as i64 + h;
        let iy = c[1] as i64 + h;
        let iz = c[2] as i64 + h;
        if ix < 0 || iy < 0 || iz < 0 || ix >= s || iy >= s || iz >= s {
            return None;
        }
        // x-major, so that walking the store yields cells in sorted order.
        Some(((ix * s + iy) * s + iz) as usize)
    }

    fn cell(&self, i: usize) -> Cell {
        let i = i as i64;
        let s = self.side;
        [
            (i / (s * s) - self.half) as i32,
            ((i / s) % s - self.half) as i32,
            (i % s - self.half) as i32,
        ]
    }
}

/// A set of voxels, each holding one bit (occupancy grids) or a 64-bit
/// mask (mask grids), filled concurrently.
#[derive(Debug)]
pub struct VoxelGrid {
    size: f64,
    masks: bool,
    dense: Option<Dense>,
    sparse: Mutex<HashMap<Cell, u64>>,
}

impl VoxelGrid {
    /// A grid of cells of edge `size` for points within `bound` of the
    /// origin in every coordinate; `masks` keeps a 64-bit mask per cell.
    pub fn new(size: f64, bound: f64, masks: bool) -> Self {
        let dense = if bound.is_finite() && size > 0.0 && bound / size < 1e6 {
            let half = (bound / size).ceil() as i64 + 1;
            let side = 2 * half;
            let cells = (side as u64).saturating_pow(3);
            let bits = if masks {
                cells.saturating_mul(64)
            } else {
                cells
            };
            (bits <= DENSE_LIMIT_BITS).then(|| {
                let n = if masks { cells } else { cells.div_ceil(64) };
                Dense {
                    side,
                    half,
                    words: (0..n).map(|_| AtomicU64::new(0)).collect(),
                }
            })
        } else {
            None
        };
        VoxelGrid {
            size,
            masks,
            dense,
            sparse: Mutex::new(HashMap::new()),
        }
    }

    /// Edge length of a cell in metres.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Whether the dense store is in use.
    pub fn is_dense(&self) -> bool {
        self.dense.is_some()
    }

    /// Marks the cells of a batch of points (occupancy grids) and returns
    /// how many cells became occupied.
    pub fn mark_points(&self, points: &[Vec3]) -> u64 {
        debug_assert!(!self.masks);
        let mut fresh = 0u64;
        let mut rest: Vec<Cell> = Vec::new();
        if let Some(d) = &self.dense {
            // Plain loads first (independent, so cache misses overlap), then
            // the locked ORs only for bits not yet set.
            let mut todo: Vec<usize> = Vec::with_capacity(points.len());
            for &p in points {
                let c = cell_of(p, self.size);
                match d.index(c) {
                    Some(i) => {
                        if d.words[i >> 6].load(Ordering::Relaxed) & (1u64 << (i & 63)) == 0 {
                            todo.push(i);
                        }
                    }
                    None => rest.push(c),
                }
            }
            for i in todo {
                let bit = 1u64 << (i & 63);
                if d.words[i >> 6].fetch_or(bit, Ordering::Relaxed) & bit == 0 {
                    fresh += 1;
                }
            }
        } else {
            rest.extend(points.iter().map(|&p| cell_of(p, self.size)));
        }
        if !rest.is_empty() {
            rest.sort_unstable();
            rest.dedup();
            if let Ok(mut map) = self.sparse.lock() {
                for c in rest {
                    if map.insert(c, 1).is_none() {
                        fresh += 1;
                    }
                }
            }
        }
        fresh
    }

    /// ORs masks into the cells of points (mask grids).
    pub fn or_masks(&self, items: &[(Vec3, u64)]) {
        debug_assert!(self.masks);
        let mut rest: Vec<(Cell, u64)> = Vec::new();
        for &(p, mask) in items {
            let c = cell_of(p, self.size);
            match self.dense.as_ref().and_then(|d| d.index(c).map(|i| (d, i))) {
                Some((d, i)) => {
                    let w = &d.words[i];
                    if w.load(Ordering::Relaxed) & mask != mask {
                        w.fetch_or(mask, Ordering::Relaxed);
                    }
                }
                None => rest.push((c, mask)),
            }
        }
        if !rest.is_empty() {
            if let Ok(mut map) = self.sparse.lock() {
                for (c, m) in rest {
                    *map.entry(c).or_insert(0) |= m;
                }
            }
        }
    }

    /// Whether cell `c` is non-empty.
    pub fn contains(&self, c: Cell) -> bool {
        if let Some((d, i)) = self.dense.as_ref().and_then(|d| d.index(c).map(|i| (d, i))) {
            let v = if self.masks {
                d.words[i].load(Ordering::Relaxed)
            } else {
                d.words[i >> 6].load(Ordering::Relaxed) & (1u64 << (i & 63))
            };
            if v != 0 {
                return true;
            }
        }
        self.sparse.lock().is_ok_and(|m| m.contains_key(&c))
    }

    /// How many of `cells` have all six face neighbours non-empty.
    pub fn interior_count(&self, cells: &[Cell]) -> u64 {
        const N: [[i32; 3]; 6] = [
            [1, 0, 0],
            [-1, 0, 0],
            [0, 1, 0],
            [0, -1, 0],
            [0, 0, 1],
            [0, 0, -1],
        ];
        cells
            .iter()
            .filter(|c| {
                N.iter()
                    .all(|n| self.contains([c[0] + n[0], c[1] + n[1], c[2] + n[2]]))
            })
            .count() as u64
    }

    /// Every non-empty cell with its value (1 for occupancy), sorted.
    pub fn cells(&self) -> Vec<(Cell, u64)> {
        let mut out = Vec::new();
        if let Some(d) = &self.dense {
            for (wi, w) in d.words.iter().enumerate() {
                let v = w.load(Ordering::Relaxed);
                if v == 0 {
                    continue;
                }
                if self.masks {
                    out.push((d.cell(wi), v));
                } else {
                    let mut bits = v;
                    while bits != 0 {
                        let b = bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        out.push((d.cell(wi * 64 + b), 1));
                    }
                }
            }
        }
        if let Ok(map) = self.sparse.lock() {
            if !map.is_empty() {
                out.extend(map.iter().map(|(c, v)| (*c, *v)));
                out.sort_unstable();
            }
        }
        debug_assert!(out.windows(2).all(|w| w[0].0 < w[1].0));
        out
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn cells_agree_dense_and_sparse() {
        let pts = [
            [0.01, 0.02, 0.03],
            [-0.31, 0.0, 0.29],
            [0.015, 0.025, 0.035],
        ];
        for bound in [1.0, f64::INFINITY, 0.1] {
            let g = VoxelGrid::new(0.1, bound, false);
            assert_eq!(g.is_dense(), bound.is_finite());
            assert_eq!(g.mark_points(&pts), 2);
            assert_eq!(g.mark_points(&pts), 0);
            let cells: Vec<Cell> = g.cells().into_iter().map(|c| c.0).collect();
            assert_eq!(cells, vec![[-4, 0, 2], [0, 0, 0]]);
            assert!(g.contains([0, 0, 0]) && !g.contains([0, 0, 1]));
        }
    }

    #[test]
    fn interior_of_a_filled_block() {
        for bound in [1.0, f64::INFINITY] {
            let g = VoxelGrid::new(0.1, bound, false);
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
            assert_eq!(g.mark_points(&pts), 60);
            let cells: Vec<Cell> = g.cells().into_iter().map(|c| c.0).collect();
            // (4 − 2)(3 − 2)(5 − 2) cells have all six neighbours.
            assert_eq!(g.interior_count(&cells), 6);
        }
    }

    #[test]
    fn floor_matches_std() {
        for t in [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.999,
            -2.999,
            1e9,
            -1e9,
            3e9,
            -3e9,
            -2147483648.5,
        ] {
            assert_eq!(floor_i32(t), t.floor() as i32, "{t}");
        }
        assert_eq!(floor_i32(f64::NAN), 0);
    }

    #[test]
    fn masks_or_together() {
        for bound in [2.0, f64::INFINITY] {
            let g = VoxelGrid::new(0.5, bound, true);
            g.or_masks(&[
                ([0.1, 0.1, 0.1], 0b01),
                ([0.2, 0.3, 0.4], 0b10),
                ([-0.2, 0.3, 0.4], 0b10),
            ]);
            assert_eq!(g.cells(), vec![([-1, 0, 0], 0b10), ([0, 0, 0], 0b11)]);
        }
    }
}
