//! Convex-hull volume of a point cloud, by the `quickhull` crate.
//!
//! Before the hull, points that cannot be hull vertices are dropped, exactly:
//! on a coarse grid, a point whose cell has all eight diagonal neighbours
//! `(±1, ±1, ±1)` occupied is strictly beaten, in every direction `d`, by a
//! point of the neighbour in the octant of `d` (each coordinate of that
//! point is strictly beyond), so it is interior to the hull.

use glam32::{Vec2, Vec3A};
use quickhull::{ConvexHull2d, ConvexTriangleMesh};

use crate::math::{self, Vec3};

/// A convex hull's size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullSize {
    /// Volume in m³ (area in m² for [`hull_area`]).
    pub measure: f64,
    /// Number of hull vertices.
    pub vertices: usize,
    /// Points handed to the hull algorithm after the interior filter.
    pub candidates: usize,
}

/// Points that may be vertices of the hull of `points` (a superset of them).
pub fn hull_candidates(points: &[Vec3], lo: Vec3, hi: Vec3) -> Vec<Vec3> {
    let n = points.len();
    if n < 4096 {
        return points.to_vec();
    }
    let ext = math::sub(hi, lo);
    let vol = ext.iter().map(|e| e.max(1e-12)).product::<f64>();
    // About 16 points per cell.
    let h = (vol * 16.0 / n as f64).cbrt();
    let dims: [usize; 3] = [0, 1, 2].map(|k| ((ext[k] / h).floor() as usize + 1).clamp(1, 1024));
    let cell = |p: &Vec3| -> [usize; 3] {
        [0, 1, 2].map(|k| (((p[k] - lo[k]) / h).floor().max(0.0) as usize).min(dims[k] - 1))
    };
    let idx = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
    let mut occupied = vec![false; dims[0] * dims[1] * dims[2]];
    for p in points {
        occupied[idx(cell(p))] = true;
    }
    let mut interior = vec![false; occupied.len()];
    for z in 1..dims[2].saturating_sub(1) {
        for y in 1..dims[1].saturating_sub(1) {
            for x in 1..dims[0].saturating_sub(1) {
                let mut all = true;
                'n: for dz in [0, 2] {
                    for dy in [0, 2] {
                        for dx in [0, 2] {
                            if !occupied[idx([x + dx - 1, y + dy - 1, z + dz - 1])] {
                                all = false;
                                break 'n;
                            }
                        }
                    }
                }
                interior[idx([x, y, z])] = all;
            }
        }
    }
    points
        .iter()
        .filter(|p| !interior[idx(cell(p))])
        .copied()
        .collect()
}

/// Drops points that are not needed for the hull of `points`, in place: in
/// 3-D those [`hull_candidates`] rules out; for points in the coordinate
/// plane normal to `flat_axis`, all but the 2-D hull's vertices. The hull
/// (volume or area) of what is left is that of the input, so a long run can
/// reduce its store between batches.
pub fn reduce(points: &mut Vec<Vec3>, lo: Vec3, hi: Vec3, flat_axis: Option<usize>) {
    match flat_axis {
        None => *points = hull_candidates(points, lo, hi),
        Some(axis) => {
            let (a, b) = match axis {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            let c = [0.5 * (lo[a] + hi[a]), 0.5 * (lo[b] + hi[b])];
            let key = |p: &Vec3| Vec2::new((p[a] - c[0]) as f32, (p[b] - c[1]) as f32);
            let flat: Vec<Vec2> = points.iter().map(key).collect();
            let hull = ConvexHull2d::from_points(&flat);
            let vertices: std::collections::HashSet<(u32, u32)> = hull
                .vertices()
                .iter()
                .map(|v| (v.x.to_bits(), v.y.to_bits()))
                .collect();
            let mut seen = std::collections::HashSet::new();
            points.retain(|p| {
                let k = key(p);
                let bits = (k.x.to_bits(), k.y.to_bits());
                vertices.contains(&bits) && seen.insert(bits)
            });
        }
    }
}

/// The points of `points` that are vertices of the hull of their spatial
/// group: groups are blocks of an 8 × 8 × 8 grid over `[lo, hi]`, split into
/// runs of at most 8192 points. A vertex of the whole hull is a vertex of its
/// group's hull, so the hull of the result is that of the input; and each
/// hull is small, which keeps the final one fast.
pub fn group_vertices(points: &[Vec3], lo: Vec3, hi: Vec3) -> Vec<Vec3> {
    use rayon::prelude::*;
    const B: f64 = 8.0;
    const RUN: usize = 8192;
    if points.len() <= 4 * RUN {
        return points.to_vec();
    }
    let ext = math::sub(hi, lo);
    let block = |p: &Vec3| -> u32 {
        let k = |a: usize| {
            let t = if ext[a] > 0.0 {
                (p[a] - lo[a]) / ext[a] * B
            } else {
                0.0
            };
            (t.max(0.0) as u32).min(B as u32 - 1)
        };
        (k(2) * 8 + k(1)) * 8 + k(0)
    };
    let mut order: Vec<(u32, u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (block(p), i as u32))
        .collect();
    order.sort_unstable();
    // Runs of one block, at most RUN long.
    let mut runs: Vec<&[(u32, u32)]> = Vec::new();
    let mut rest = &order[..];
    while !rest.is_empty() {
        let b = rest[0].0;
        let same = rest.iter().take(RUN).take_while(|e| e.0 == b).count();
        let (run, tail) = rest.split_at(same);
        runs.push(run);
        rest = tail;
    }
    let kept: Vec<Vec<Vec3>> = runs
        .par_iter()
        .map(|run| {
            let group: Vec<Vec3> = run.iter().map(|e| points[e.1 as usize]).collect();
            let mut c = [0.0; 3];
            for p in &group {
                c = math::add(c, *p);
            }
            let c = math::scale(c, 1.0 / group.len() as f64);
            let key = |p: &Vec3| {
                let d = math::sub(*p, c);
                Vec3A::new(d[0] as f32, d[1] as f32, d[2] as f32)
            };
            let pts: Vec<Vec3A> = group.iter().map(key).collect();
            match ConvexTriangleMesh::try_from_points(&pts, None) {
                Ok(mesh) if mesh.vertices().len() >= 4 && !mesh.indices().is_empty() => {
                    let bits = |v: &Vec3A| (v.x.to_bits(), v.y.to_bits(), v.z.to_bits());
                    let vs: std::collections::HashSet<_> =
                        mesh.vertices().iter().map(bits).collect();
                    group
                        .iter()
                        .zip(&pts)
                        .filter(|(_, k)| vs.contains(&bits(k)))
                        .map(|(p, _)| *p)
                        .collect()
                }
                // Flat or failed: keep the whole group.
                _ => group,
            }
        })
        .collect();
    kept.concat()
}

/// The volume of the convex hull of `points` (`None` when the hull is flat
/// or the hull algorithm fails).
pub fn hull_volume(points: &[Vec3], lo: Vec3, hi: Vec3) -> Option<HullSize> {
    let cand = group_vertices(&hull_candidates(points, lo, hi), lo, hi);
    if cand.len() < 4 {
        return None;
    }
    let centre = math::scale(math::add(lo, hi), 0.5);
    let pts: Vec<Vec3A> = cand
        .iter()
        .map(|p| {
            let d = math::sub(*p, centre);
            Vec3A::new(d[0] as f32, d[1] as f32, d[2] as f32)
        })
        .collect();
    let mesh = ConvexTriangleMesh::try_from_points(&pts, None).ok()?;
    let verts = mesh.vertices();
    if verts.len() < 4 {
        return None;
    }
    let v64: Vec<Vec3> = verts
        .iter()
        .map(|v| [f64::from(v.x), f64::from(v.y), f64::from(v.z)])
        .collect();
    // Fan of tetrahedra from the vertex mean, which is inside the hull.
    let mut m = [0.0; 3];
    for v in &v64 {
        m = math::add(m, *v);
    }
    let m = math::scale(m, 1.0 / v64.len() as f64);
    let vol: f64 = mesh
        .indices()
        .iter()
        .map(|t| {
            let a = math::sub(v64[t[0] as usize], m);
            let b = math::sub(v64[t[1] as usize], m);
            let c = math::sub(v64[t[2] as usize], m);
            math::dot(a, math::cross(b, c)).abs() / 6.0
        })
        .sum();
    (vol > 0.0).then_some(HullSize {
        measure: vol,
        vertices: verts.len(),
        candidates: cand.len(),
    })
}

/// The area of the convex hull of 2-D points (`None` for fewer than 3).
pub fn hull_area(points: &[[f64; 2]]) -> Option<HullSize> {
    if points.len() < 3 {
        return None;
    }
    let (mut cx, mut cy) = (0.0, 0.0);
    for p in points {
        cx += p[0];
        cy += p[1];
    }
    let (cx, cy) = (cx / points.len() as f64, cy / points.len() as f64);
    let pts: Vec<Vec2> = points
        .iter()
        .map(|p| Vec2::new((p[0] - cx) as f32, (p[1] - cy) as f32))
        .collect();
    let hull = ConvexHull2d::from_points(&pts);
    let v = hull.vertices();
    if v.len() < 3 {
        return None;
    }
    let mut twice = 0.0f64;
    for i in 0..v.len() {
        let a = v[i];
        let b = v[(i + 1) % v.len()];
        twice += f64::from(a.x) * f64::from(b.y) - f64::from(b.x) * f64::from(a.y);
    }
    Some(HullSize {
        measure: twice.abs() * 0.5,
        vertices: v.len(),
        candidates: points.len(),
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    #[test]
    fn cube_hull_volume_and_filter_keeps_the_corners() {
        let mut rng = SplitMix64::new(3);
        let mut pts: Vec<Vec3> = (0..50_000)
            .map(|_| {
                [
                    rng.uniform(0.0, 2.0),
                    rng.uniform(0.0, 1.0),
                    rng.uniform(0.0, 0.5),
                ]
            })
            .collect();
        // The exact corners, so the hull is the box.
        for c in 0..8 {
            pts.push([
                2.0 * f64::from(c & 1),
                f64::from((c >> 1) & 1),
                0.5 * f64::from(c >> 2),
            ]);
        }
        let cand = hull_candidates(&pts, [0.0; 3], [2.0, 1.0, 0.5]);
        assert!(
            cand.len() < pts.len() / 2,
            "{} of {}",
            cand.len(),
            pts.len()
        );
        let h = hull_volume(&pts, [0.0; 3], [2.0, 1.0, 0.5]).unwrap();
        assert!((h.measure - 1.0).abs() < 1e-5, "{}", h.measure);
    }

    #[test]
    fn sphere_hull_matches_the_unfiltered_hull() {
        let mut rng = SplitMix64::new(5);
        let pts: Vec<Vec3> = (0..40_000)
            .filter_map(|_| {
                let p = [
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                ];
                (math::norm(p) <= 1.0).then_some(p)
            })
            .collect();
        let lo = [-1.0; 3];
        let hi = [1.0; 3];
        let filtered = hull_volume(&pts, lo, hi).unwrap();
        // Hull of every point, with no filter.
        let all: Vec<Vec3A> = pts
            .iter()
            .map(|p| Vec3A::new(p[0] as f32, p[1] as f32, p[2] as f32))
            .collect();
        let mesh = ConvexTriangleMesh::try_from_points(&all, None).unwrap();
        assert!(filtered.candidates < pts.len());
        assert_eq!(filtered.vertices, mesh.vertices().len());
        assert!((filtered.measure - f64::from(mesh.volume())).abs() < 1e-4);
        // And close to 4π/3 from below.
        assert!(filtered.measure < 4.0 / 3.0 * std::f64::consts::PI);
        assert!(filtered.measure > 0.95 * 4.0 / 3.0 * std::f64::consts::PI);
    }

    #[test]
    fn reduce_keeps_the_hull() {
        let mut rng = SplitMix64::new(9);
        let pts: Vec<Vec3> = (0..30_000)
            .map(|_| {
                [
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(0.0, 2.0),
                    rng.uniform(0.0, 0.3),
                ]
            })
            .collect();
        let (lo, hi) = ([-1.0, 0.0, 0.0], [1.0, 2.0, 0.3]);
        let before = hull_volume(&pts, lo, hi).unwrap();
        let mut fewer = pts.clone();
        reduce(&mut fewer, lo, hi, None);
        assert!(fewer.len() < pts.len());
        let after = hull_volume(&fewer, lo, hi).unwrap();
        assert_eq!(before.vertices, after.vertices);
        assert!((before.measure - after.measure).abs() < 1e-9);
        // In a plane: only the 2-D hull's vertices stay.
        let flat: Vec<Vec3> = pts.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let area = |v: &[Vec3]| {
            hull_area(&v.iter().map(|p| [p[0], p[1]]).collect::<Vec<_>>())
                .unwrap()
                .measure
        };
        let mut few = flat.clone();
        reduce(&mut few, [-1.0, 0.0, 0.0], [1.0, 2.0, 0.0], Some(2));
        assert!(few.len() < 100, "{}", few.len());
        assert!((area(&few) - area(&flat)).abs() < 1e-6);
    }

    #[test]
    fn group_vertices_keep_the_hull() {
        let mut rng = SplitMix64::new(21);
        let pts: Vec<Vec3> = (0..120_000)
            .map(|_| {
                let p = [
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-0.5, 0.5),
                ];
                [p[0], p[1] * (1.0 - p[0] * p[0]), p[2]]
            })
            .collect();
        let (lo, hi) = ([-1.0; 3], [1.0, 1.0, 0.5]);
        let kept = group_vertices(&pts, lo, hi);
        assert!(kept.len() < pts.len() / 5, "{}", kept.len());
        let all: Vec<Vec3A> = pts
            .iter()
            .map(|p| Vec3A::new(p[0] as f32, p[1] as f32, p[2] as f32))
            .collect();
        let whole = f64::from(
            ConvexTriangleMesh::try_from_points(&all, None)
                .unwrap()
                .volume(),
        );
        let ours = hull_volume(&pts, lo, hi).unwrap().measure;
        assert!((whole - ours).abs() < 1e-5 * whole, "{whole} vs {ours}");
    }

    #[test]
    fn square_area() {
        let pts = [[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0], [1.0, 1.0]];
        let h = hull_area(&pts).unwrap();
        assert!((h.measure - 6.0).abs() < 1e-6);
        assert_eq!(h.vertices, 4);
    }
}
