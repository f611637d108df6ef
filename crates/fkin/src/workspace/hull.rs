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

/// The volume of the convex hull of `points` (`None` when the hull is flat
/// or the hull algorithm fails).
pub fn hull_volume(points: &[Vec3], lo: Vec3, hi: Vec3) -> Option<HullSize> {
    let cand = hull_candidates(points, lo, hi);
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
    fn square_area() {
        let pts = [[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0], [1.0, 1.0]];
        let h = hull_area(&pts).unwrap();
        assert!((h.measure - 6.0).abs() < 1e-6);
        assert_eq!(h.vertices, 4);
    }
}
