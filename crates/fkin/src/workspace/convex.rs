//! The convex hull of a 3-D point set, in `f64`: quickhull (Barber, Dobkin
//! and Huhdanpaa, 1996) with outside sets per face.
//!
//! Start from a tetrahedron of extreme points; every other point goes to
//! the outside set of one face it lies above. Then, while a face has an
//! outside set, take its farthest point, find the faces it sees (a search
//! over face neighbours from that face), replace them by a fan of new faces
//! from the point to the horizon, and hand their outside points to the new
//! faces. A point counts as above a face when it is farther than a tolerance
//! relative to the coordinates' size, so nearly coplanar points neither
//! split faces nor break the horizon; a horizon that still is not one simple
//! loop makes [`hull`] return `None` (the caller then has a fallback).

use crate::math::{self, Vec3};

/// No face.
const NONE: u32 = u32::MAX;

struct Face {
    /// Corners, counter-clockwise seen from outside.
    v: [u32; 3],
    /// Outward unit normal and offset: `n · x = off` on the plane.
    n: Vec3,
    off: f64,
    /// The face across edge `(v[i], v[i + 1])`.
    nb: [u32; 3],
    /// Points above the face, and the farthest of them.
    outside: Vec<u32>,
    far: (f64, u32),
    alive: bool,
}

impl Face {
    fn new(pts: &[Vec3], v: [u32; 3]) -> Option<Face> {
        let [a, b, c] = v.map(|i| pts[i as usize]);
        let n = math::cross(math::sub(b, a), math::sub(c, a));
        let len = math::dot(n, n).sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let n = math::scale(n, 1.0 / len);
        Some(Face {
            v,
            n,
            off: math::dot(n, a),
            nb: [NONE; 3],
            outside: Vec::new(),
            far: (f64::NEG_INFINITY, NONE),
            alive: true,
        })
    }

    #[inline]
    fn distance(&self, p: Vec3) -> f64 {
        math::dot(self.n, p) - self.off
    }

    /// Adds point `i` at distance `d` above; an empty outside set takes
    /// its buffer from `pool` (the dead faces' buffers, so that the hull of
    /// n points allocates O(depth), not O(faces), times).
    fn take(&mut self, i: u32, d: f64, pool: &mut Vec<Vec<u32>>) {
        if self.outside.capacity() == 0 {
            if let Some(buf) = pool.pop() {
                self.outside = buf;
            }
        }
        self.outside.push(i);
        if d > self.far.0 {
            self.far = (d, i);
        }
    }
}

/// The triangles (indices into `pts`, counter-clockwise seen from outside)
/// of the convex hull of `pts`; `None` when the points are fewer than four,
/// coplanar or not finite, or the hull could not be built robustly.
pub(crate) fn hull(pts: &[Vec3]) -> Option<Vec<[u32; 3]>> {
    if pts.len() < 4 || u32::try_from(pts.len()).is_err() {
        return None;
    }
    let size = pts.iter().flatten().fold(0.0f64, |m, x| {
        if x.is_finite() {
            m.max(x.abs())
        } else {
            f64::NAN
        }
    });
    if !(size > 0.0) {
        return None;
    }
    let eps = 1e-12 * size;
    let mut faces = simplex(pts, eps)?;
    // Every other point to the first face it is above.
    let corners: Vec<u32> = faces.iter().flat_map(|f| f.v).collect();
    let mut pool: Vec<Vec<u32>> = Vec::new();
    for (i, p) in pts.iter().enumerate() {
        let i = i as u32;
        if corners.contains(&i) {
            continue;
        }
        if let Some(f) = faces.iter_mut().find(|f| f.distance(*p) > eps) {
            let d = f.distance(*p);
            f.take(i, d, &mut pool);
        }
    }
    let mut stack: Vec<u32> = (0..4).collect();
    let mut seen = vec![0u32; 4];
    let mut stamp = 0u32;
    let (mut visible, mut horizon, mut fresh) = (Vec::new(), Vec::new(), Vec::new());
    // The horizon's order: each edge's successor and predecessor.
    let (mut succ, mut pred): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
    // Slots of dead faces, for new ones.
    let mut free: Vec<u32> = Vec::new();
    while let Some(fi) = stack.pop() {
        let f = &faces[fi as usize];
        if !f.alive || f.outside.is_empty() {
            continue;
        }
        let p = f.far.1;
        let pp = pts[p as usize];
        // The faces `p` sees, and the horizon edges (a, b, outer face).
        stamp += 1;
        seen.resize(faces.len(), 0);
        visible.clear();
        horizon.clear();
        visible.push(fi);
        seen[fi as usize] = stamp;
        let mut k = 0;
        while k < visible.len() {
            let g = &faces[visible[k] as usize];
            for e in 0..3 {
                let h = g.nb[e];
                if seen[h as usize] == stamp {
                    continue;
                }
                if faces[h as usize].distance(pp) > eps {
                    seen[h as usize] = stamp;
                    visible.push(h);
                } else {
                    horizon.push((g.v[e], g.v[(e + 1) % 3], h));
                }
            }
            k += 1;
        }
        // The horizon must be one simple loop: from edge 0, each edge's
        // successor (the first edge starting where it ends) leads through
        // all of them and back to edge 0. (An edge met twice would repeat a
        // cycle without edge 0, so the walk would not close in time; so
        // every vertex starts and ends one edge.)
        let h = horizon.len();
        if h < 3 {
            return None;
        }
        succ.clear();
        succ.resize(h, 0);
        let (mut i, mut steps) = (0, 0);
        loop {
            let end = horizon[i].1;
            let j = horizon.iter().position(|e| e.0 == end)?;
            succ[i] = j;
            steps += 1;
            if j == 0 {
                break;
            }
            if steps >= h {
                return None;
            }
            i = j;
        }
        if steps != h {
            return None;
        }
        pred.clear();
        pred.resize(h, 0);
        for (i, &j) in succ.iter().enumerate() {
            pred[j] = i;
        }
        // The fan from p, in the slots of faces that died in earlier steps
        // where there are any (so the face table stays about the size of
        // the hull, and in cache, instead of growing with every step).
        fresh.clear();
        for &(a, b, h) in &horizon {
            let mut face = Face::new(pts, [a, b, p])?;
            face.nb[0] = h;
            let id = match free.pop() {
                Some(id) => {
                    faces[id as usize] = face;
                    id
                }
                None => {
                    faces.push(face);
                    u32::try_from(faces.len() - 1).ok()?
                }
            };
            let outer = &mut faces[h as usize];
            let e = (0..3).find(|&e| outer.v[e] == b && outer.v[(e + 1) % 3] == a)?;
            outer.nb[e] = id;
            fresh.push(id);
        }
        for (i, &id) in fresh.iter().enumerate() {
            // Across (b, p): the new face on the edge after; across (p, a):
            // the one on the edge before.
            let face = &mut faces[id as usize];
            face.nb[1] = fresh[succ[i]];
            face.nb[2] = fresh[pred[i]];
        }
        // The seen faces' outside points go to the new faces (or are inside).
        for &gi in &visible {
            free.push(gi);
            let g = &mut faces[gi as usize];
            g.alive = false;
            let mut outside = std::mem::take(&mut g.outside);
            for &q in &outside {
                if q == p {
                    continue;
                }
                let qp = pts[q as usize];
                for &id in &fresh {
                    let d = faces[id as usize].distance(qp);
                    if d > eps {
                        faces[id as usize].take(q, d, &mut pool);
                        break;
                    }
                }
            }
            if outside.capacity() > 0 {
                outside.clear();
                pool.push(outside);
            }
        }
        stack.extend(
            fresh
                .iter()
                .copied()
                .filter(|&id| !faces[id as usize].outside.is_empty()),
        );
    }
    Some(faces.iter().filter(|f| f.alive).map(|f| f.v).collect())
}

/// A tetrahedron of extreme points, its faces oriented outward and linked;
/// `None` when the points are (nearly) coplanar.
fn simplex(pts: &[Vec3], eps: f64) -> Option<Vec<Face>> {
    let mut ext = [0usize; 6];
    for (i, p) in pts.iter().enumerate() {
        for a in 0..3 {
            if p[a] < pts[ext[2 * a]][a] {
                ext[2 * a] = i;
            }
            if p[a] > pts[ext[2 * a + 1]][a] {
                ext[2 * a + 1] = i;
            }
        }
    }
    let d2 = |i: usize, j: usize| {
        let d = math::sub(pts[i], pts[j]);
        math::dot(d, d)
    };
    let (mut i0, mut i1, mut best) = (0, 0, -1.0);
    for &a in &ext {
        for &b in &ext {
            if d2(a, b) > best {
                (i0, i1, best) = (a, b, d2(a, b));
            }
        }
    }
    if !(best.sqrt() > eps) {
        return None;
    }
    let u = math::sub(pts[i1], pts[i0]);
    let line = |p: Vec3| {
        let c = math::cross(u, math::sub(p, pts[i0]));
        math::dot(c, c)
    };
    let i2 = (0..pts.len()).max_by(|&a, &b| line(pts[a]).total_cmp(&line(pts[b])))?;
    if !(line(pts[i2]).sqrt() / math::dot(u, u).sqrt() > eps) {
        return None;
    }
    let n = math::cross(u, math::sub(pts[i2], pts[i0]));
    let n = math::scale(n, 1.0 / math::dot(n, n).sqrt());
    let plane = |p: Vec3| math::dot(n, math::sub(p, pts[i0]));
    let i3 = (0..pts.len()).max_by(|&a, &b| plane(pts[a]).abs().total_cmp(&plane(pts[b]).abs()))?;
    if !(plane(pts[i3]).abs() > eps) {
        return None;
    }
    let [a, b, c, d] = [i0, i1, i2, i3].map(|i| i as u32);
    // Counter-clockwise from outside: d must be below the first face.
    let v = if plane(pts[i3]) > 0.0 {
        [[a, c, b], [a, b, d], [b, c, d], [c, a, d]]
    } else {
        [[a, b, c], [a, d, b], [b, d, c], [c, d, a]]
    };
    let mut faces = v
        .iter()
        .map(|&t| Face::new(pts, t))
        .collect::<Option<Vec<Face>>>()?;
    for f in 0..4 {
        for e in 0..3 {
            let (x, y) = (faces[f].v[e], faces[f].v[(e + 1) % 3]);
            let g = (0..4)
                .find(|&g| (0..3).any(|k| faces[g].v[k] == y && faces[g].v[(k + 1) % 3] == x))?;
            faces[f].nb[e] = g as u32;
        }
    }
    Some(faces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn volume(pts: &[Vec3], tris: &[[u32; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| pts[i as usize]);
                math::dot(a, math::cross(b, c)) / 6.0
            })
            .sum()
    }

    fn random(n: usize, seed: u64) -> Vec<Vec3> {
        let mut s = seed;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..n).map(|_| [u(), u(), u()]).collect()
    }

    /// Closed, outward, convex: every point is below every face, each edge
    /// is shared by exactly two faces in opposite directions, and the
    /// vertices, edges and faces satisfy Euler's formula.
    fn check(pts: &[Vec3], tris: &[[u32; 3]]) {
        let size = pts.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        for t in tris {
            let f = Face::new(pts, *t).unwrap();
            for p in pts {
                assert!(f.distance(*p) <= 1e-9 * size, "point above a face");
            }
        }
        let mut edges: Vec<(u32, u32)> = tris
            .iter()
            .flat_map(|t| (0..3).map(move |e| (t[e], t[(e + 1) % 3])))
            .collect();
        edges.sort_unstable();
        for w in edges.windows(2) {
            assert_ne!(w[0], w[1], "an edge used twice in one direction");
        }
        for &(a, b) in &edges {
            assert!(edges.binary_search(&(b, a)).is_ok(), "open edge");
        }
        let mut v: Vec<u32> = tris.iter().flatten().copied().collect();
        v.sort_unstable();
        v.dedup();
        assert_eq!(v.len() + tris.len(), edges.len() / 2 + 2, "Euler");
    }

    #[test]
    fn cube_and_octahedron_have_their_exact_volume() {
        let mut cube: Vec<Vec3> = Vec::new();
        for i in 0..8 {
            cube.push([(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64]);
        }
        // Interior and face points must not become vertices.
        cube.extend([[0.5, 0.5, 0.5], [0.5, 0.5, 0.0], [0.25, 0.75, 1.0]]);
        let t = hull(&cube).unwrap();
        check(&cube, &t);
        assert!((volume(&cube, &t) - 1.0).abs() < 1e-15);
        let mut octa = vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 2.0, 0.0],
            [0.0, -2.0, 0.0],
            [0.0, 0.0, 3.0],
            [0.0, 0.0, -3.0],
        ];
        octa.extend(random(200, 3).iter().map(|p| math::scale(*p, 0.3)));
        let t = hull(&octa).unwrap();
        check(&octa, &t);
        assert_eq!(t.len(), 8);
        assert!((volume(&octa, &t) - 8.0).abs() < 1e-14);
    }

    #[test]
    fn random_clouds_and_points_on_a_sphere_give_closed_convex_hulls() {
        // In a cube, and all on a sphere (every point a vertex): the hull's
        // volume approaches the sphere's from below.
        let pts = random(20_000, 1);
        let t = hull(&pts).unwrap();
        check(&pts[..2000], &hull(&pts[..2000]).unwrap());
        assert!(volume(&pts, &t) <= 8.0 && volume(&pts, &t) > 7.8);
        let sphere: Vec<Vec3> = random(3000, 2)
            .into_iter()
            .map(|p| math::scale(p, 10.0 / math::dot(p, p).sqrt()))
            .collect();
        let t = hull(&sphere).unwrap();
        check(&sphere, &t);
        let v = volume(&sphere, &t);
        let ball = 4.0 / 3.0 * std::f64::consts::PI * 1000.0;
        assert!(v < ball && v > 0.99 * ball, "{v} vs {ball}");
        let mut used: Vec<u32> = t.iter().flatten().copied().collect();
        used.sort_unstable();
        used.dedup();
        assert_eq!(used.len(), sphere.len());
    }

    #[test]
    fn points_on_the_faces_of_a_box_and_on_a_grid() {
        // Many exactly and nearly coplanar points: the box's corners are the
        // only vertices, and the volume is exact.
        let mut pts: Vec<Vec3> = random(4000, 6)
            .into_iter()
            .enumerate()
            .map(|(i, mut p)| {
                let a = i % 3;
                p[a] = if i % 2 == 0 { 1.0 } else { -1.0 };
                p[(a + 1) % 3] += 1e-14 * p[(a + 2) % 3];
                p.map(|x| x.clamp(-1.0, 1.0))
            })
            .collect();
        for i in 0..8 {
            pts.push([0, 1, 2].map(|a| if (i >> a) & 1 == 1 { 1.0 } else { -1.0 }));
        }
        let t = hull(&pts).unwrap();
        check(&pts, &t);
        assert!((volume(&pts, &t) - 8.0).abs() < 1e-12);
        // A 9 × 9 × 9 lattice.
        let grid: Vec<Vec3> = (0..729)
            .map(|i| [(i % 9) as f64, ((i / 9) % 9) as f64, (i / 81) as f64])
            .collect();
        let t = hull(&grid).unwrap();
        check(&grid, &t);
        assert!((volume(&grid, &t) - 512.0).abs() < 1e-9);
    }

    #[test]
    fn flat_and_bad_inputs_have_no_hull() {
        assert!(hull(&[[0.0; 3]; 3]).is_none());
        let flat: Vec<Vec3> = random(100, 4).iter().map(|p| [p[0], p[1], 0.5]).collect();
        assert!(hull(&flat).is_none());
        let mut bad = random(10, 5);
        bad[3][1] = f64::NAN;
        assert!(hull(&bad).is_none());
        assert!(hull(&[[1.0, 2.0, 3.0]; 50]).is_none());
    }
}
