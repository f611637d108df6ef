//! The convex hull of a 3-D point set, in `f64`: quickhull (Barber, Dobkin
//! and Huhdanpaa, 1996) with outside sets per face, and a hull that takes
//! more points after it is built ([`Growing`]).
//!
//! Quickhull starts from a tetrahedron of extreme points; every other point
//! goes to the outside set of one face it lies above. Then, while a face
//! has an outside set, it takes its farthest point, finds the faces it sees
//! (a search over face neighbours from that face), replaces them by a fan
//! of new faces from the point to the horizon, and hands their outside
//! points to the new faces.
//!
//! [`Growing`] adds a point to a built hull the same way (beneath-beyond),
//! once it has located the point: by a walk over the faces' cones from a
//! fixed interior point, from the face the previous point was located in or
//! made. The ray from the interior point through a point leaves the hull
//! through the face of its cone, so the point is outside exactly when it is
//! above that face.
//!
//! A point counts as above a face when it is farther than a tolerance
//! relative to the coordinates' size, so nearly coplanar points neither
//! split faces nor break the horizon; a horizon that still is not one
//! simple loop makes [`hull`] return `None` (the caller then has a
//! fallback), and [`Growing::insert`] likewise.

use crate::math::{self, Vec3};

/// No face.
const NONE: u32 = u32::MAX;

/// Steps of a walk before [`locate`] looks at every face instead (a walk
/// can cycle in a triangulation that is not Delaunay's).
const WALK: usize = 4096;

/// A triangle of the hull being built: 64 bytes, one cache line.
#[derive(Clone, Copy, Debug)]
struct Face {
    /// Corners, counter-clockwise seen from outside.
    v: [u32; 3],
    /// The face across edge `(v[i], v[i + 1])`.
    nb: [u32; 3],
    /// Outward unit normal and offset: `n · x = off` on the plane.
    n: Vec3,
    off: f64,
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
            nb: [NONE; 3],
            n,
            off: math::dot(n, a),
            alive: true,
        })
    }

    #[inline]
    fn distance(&self, p: Vec3) -> f64 {
        math::dot(self.n, p) - self.off
    }
}

/// A closed, outward triangle mesh grown one point at a time, and the
/// scratch of one step.
#[derive(Clone, Debug)]
struct Mesh {
    /// Live and dead faces; a dead face's slot is taken by a later new one.
    faces: Vec<Face>,
    /// Slots of dead faces.
    free: Vec<u32>,
    /// Per face, the step that last saw it.
    seen: Vec<u32>,
    stamp: u32,
    /// The last step's faces seen from its point (now dead), and the new
    /// ones, `fresh[i]` on horizon edge `i`.
    visible: Vec<u32>,
    fresh: Vec<u32>,
    /// Horizon edges `(a, b, outer face)`, and their order around it: each
    /// edge's successor and predecessor.
    horizon: Vec<(u32, u32, u32)>,
    succ: Vec<usize>,
    pred: Vec<usize>,
}

impl Mesh {
    fn new(faces: Vec<Face>) -> Mesh {
        Mesh {
            faces,
            free: Vec::new(),
            seen: Vec::new(),
            stamp: 0,
            visible: Vec::new(),
            fresh: Vec::new(),
            horizon: Vec::new(),
            succ: Vec::new(),
            pred: Vec::new(),
        }
    }

    /// Adds point `p`, which is above face `fi` by more than `eps`: the
    /// faces it sees (a search over neighbours from `fi`) die, and a fan of
    /// new faces from `p` to their horizon closes the mesh again. `None`
    /// when the horizon is not one simple loop or a new face is
    /// degenerate.
    fn add(&mut self, pts: &[Vec3], eps: f64, p: u32, fi: u32) -> Option<()> {
        let pp = pts[p as usize];
        let faces = &mut self.faces;
        self.stamp += 1;
        let stamp = self.stamp;
        self.seen.resize(faces.len(), 0);
        let (seen, visible, horizon) = (&mut self.seen, &mut self.visible, &mut self.horizon);
        visible.clear();
        horizon.clear();
        visible.push(fi);
        seen[fi as usize] = stamp;
        let mut k = 0;
        while k < visible.len() {
            let g = faces[visible[k] as usize];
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
        let (succ, pred) = (&mut self.succ, &mut self.pred);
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
        let fresh = &mut self.fresh;
        fresh.clear();
        for &(a, b, h) in horizon.iter() {
            let mut face = Face::new(pts, [a, b, p])?;
            face.nb[0] = h;
            let id = match self.free.pop() {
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
        for &g in visible.iter() {
            faces[g as usize].alive = false;
        }
        self.free.extend_from_slice(visible);
        Some(())
    }

    fn triangles(&self) -> Vec<[u32; 3]> {
        self.faces.iter().filter(|f| f.alive).map(|f| f.v).collect()
    }
}

/// The triangles (indices into `pts`, counter-clockwise seen from outside)
/// of the convex hull of `pts`; `None` when the points are fewer than four,
/// coplanar or not finite, or the hull could not be built robustly.
pub(crate) fn hull(pts: &[Vec3]) -> Option<Vec<[u32; 3]>> {
    let eps = tolerance(pts)?;
    quickhull(pts, eps).map(|(mesh, _)| mesh.triangles())
}

/// The distance above a face that counts (relative to the coordinates'
/// size); `None` when the points are too few or not finite.
fn tolerance(pts: &[Vec3]) -> Option<f64> {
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
    (size > 0.0).then_some(1e-12 * size)
}

/// `(a × b) · q` for points `a`, `b` (relative to the interior point:
/// `rel`), with `a` and `b` in increasing index order, so that the two
/// faces of an edge compute the same value, of opposite signs.
#[inline]
fn side(rel: &[Vec3], a: u32, b: u32, q: Vec3) -> f64 {
    if a < b {
        math::dot(math::cross(rel[a as usize], rel[b as usize]), q)
    } else {
        -math::dot(math::cross(rel[b as usize], rel[a as usize]), q)
    }
}

/// The face whose cone from the interior point (strictly inside the mesh;
/// `rel` holds the points relative to it) holds the direction `q`: a walk
/// from face `start` across an edge whose plane through the interior point
/// has `q` on its far side, for at most `walk` steps, then a look at every
/// face. `None` when no face holds it (rounding).
fn locate(faces: &[Face], rel: &[Vec3], start: u32, q: Vec3, walk: usize) -> Option<u32> {
    let beyond = |f: &Face, first: usize| {
        (0..3)
            .map(|k| (first + k) % 3)
            .find(|&e| side(rel, f.v[e], f.v[(e + 1) % 3], q) < 0.0)
    };
    let mut f = start;
    for step in 0..walk {
        let face = &faces[f as usize];
        // Edges tried from a turning start, so that a walk does not keep
        // circling one way.
        match beyond(face, step % 3) {
            None => return Some(f),
            Some(e) => f = face.nb[e],
        }
    }
    let f = faces
        .iter()
        .position(|f| f.alive && beyond(f, 0).is_none())?;
    u32::try_from(f).ok()
}

/// A convex hull that takes more points after it is built: each is
/// located ([`locate`]) and, when outside, added as quickhull adds a point.
/// The hull only grows, so the interior point it walks from (the centroid
/// of quickhull's first tetrahedron) stays inside.
#[derive(Clone, Debug)]
pub(crate) struct Growing {
    pts: Vec<Vec3>,
    /// The points relative to the interior point.
    rel: Vec<Vec3>,
    o: Vec3,
    eps: f64,
    mesh: Mesh,
    /// Where the next walk starts: a live face.
    at: u32,
}

impl Growing {
    /// The hull of `pts` ([`hull`]'s), ready to grow; `None` when [`hull`]
    /// has none.
    pub(crate) fn new(pts: Vec<Vec3>) -> Option<Growing> {
        let eps = tolerance(&pts)?;
        let (mesh, o) = quickhull(&pts, eps)?;
        let rel = pts.iter().map(|p| math::sub(*p, o)).collect();
        let at = u32::try_from(mesh.faces.iter().position(|f| f.alive)?).ok()?;
        Some(Growing {
            pts,
            rel,
            o,
            eps,
            mesh,
            at,
        })
    }

    /// Adds `p` (nothing changes when it is inside, within the
    /// tolerance); `None` when the hull could not take it robustly (then
    /// the hull is no longer valid: build it again from every point).
    pub(crate) fn insert(&mut self, p: Vec3) -> Option<()> {
        let i = u32::try_from(self.pts.len()).ok()?;
        let q = math::sub(p, self.o);
        if !(q.iter().all(|x| x.is_finite())) {
            return None;
        }
        self.pts.push(p);
        self.rel.push(q);
        let f = locate(&self.mesh.faces, &self.rel, self.at, q, WALK)?;
        if self.mesh.faces[f as usize].distance(p) > self.eps {
            self.mesh.add(&self.pts, self.eps, i, f)?;
            self.at = self.mesh.fresh[0];
        } else {
            self.at = f;
        }
        Some(())
    }

    /// Every point given, built on or inserted.
    pub(crate) fn points(&self) -> &[Vec3] {
        &self.pts
    }

    /// The hull's triangles (indices into [`Growing::points`],
    /// counter-clockwise seen from outside).
    pub(crate) fn triangles(&self) -> Vec<[u32; 3]> {
        self.mesh.triangles()
    }
}

/// A face's outside set: points above it, and the farthest of them.
struct Outside {
    pts: Vec<u32>,
    far: (f64, u32),
}

impl Default for Outside {
    fn default() -> Self {
        Outside {
            pts: Vec::new(),
            far: (f64::NEG_INFINITY, NONE),
        }
    }
}

impl Outside {
    /// Adds point `i` at distance `d` above; an empty set takes its buffer
    /// from `pool` (the dead faces' buffers, so that the hull of n points
    /// allocates O(depth), not O(faces), times).
    fn take(&mut self, i: u32, d: f64, pool: &mut Vec<Vec<u32>>) {
        if self.pts.capacity() == 0 {
            if let Some(buf) = pool.pop() {
                self.pts = buf;
            }
        }
        self.pts.push(i);
        if d > self.far.0 {
            self.far = (d, i);
        }
    }
}

/// The hull by quickhull, and the centroid of its first tetrahedron
/// (strictly inside).
fn quickhull(pts: &[Vec3], eps: f64) -> Option<(Mesh, Vec3)> {
    let mut mesh = Mesh::new(simplex(pts, eps)?);
    let mut o = [0.0; 3];
    for v in mesh.faces[0].v {
        o = math::add(o, pts[v as usize]);
    }
    // The fourth corner: the one face 1 adds to face 0's.
    let apex = mesh.faces[1]
        .v
        .into_iter()
        .find(|v| !mesh.faces[0].v.contains(v))?;
    let o = math::scale(math::add(o, pts[apex as usize]), 0.25);
    let mut outs: Vec<Outside> = (0..4).map(|_| Outside::default()).collect();
    // Every other point to the first face it is above.
    let corners: Vec<u32> = mesh.faces.iter().flat_map(|f| f.v).collect();
    let mut pool: Vec<Vec<u32>> = Vec::new();
    for (i, p) in pts.iter().enumerate() {
        let i = i as u32;
        if corners.contains(&i) {
            continue;
        }
        if let Some(f) = (0..4).find(|&f| mesh.faces[f].distance(*p) > eps) {
            let d = mesh.faces[f].distance(*p);
            outs[f].take(i, d, &mut pool);
        }
    }
    let mut stack: Vec<u32> = (0..4).collect();
    while let Some(fi) = stack.pop() {
        if !mesh.faces[fi as usize].alive || outs[fi as usize].pts.is_empty() {
            continue;
        }
        let p = outs[fi as usize].far.1;
        mesh.add(pts, eps, p, fi)?;
        outs.resize_with(mesh.faces.len(), Outside::default);
        // The seen faces' outside points go to the new faces (or are inside).
        for &gi in &mesh.visible {
            let g = &mut outs[gi as usize];
            g.far = (f64::NEG_INFINITY, NONE);
            let mut outside = std::mem::take(&mut g.pts);
            for &q in &outside {
                if q == p {
                    continue;
                }
                let qp = pts[q as usize];
                for &id in &mesh.fresh {
                    let d = mesh.faces[id as usize].distance(qp);
                    if d > eps {
                        outs[id as usize].take(q, d, &mut pool);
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
            mesh.fresh
                .iter()
                .copied()
                .filter(|&id| !outs[id as usize].pts.is_empty()),
        );
    }
    Some((mesh, o))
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
    fn a_growing_hull_given_the_rest_one_by_one_is_the_hull_of_all() {
        // A cloud, and points on a sphere (all vertices): built on the
        // first part, then every other point inserted, in order.
        let cloud = random(6000, 7);
        let sphere: Vec<Vec3> = random(4000, 8)
            .into_iter()
            .map(|p| math::scale(p, 2.0 / math::dot(p, p).sqrt()))
            .collect();
        for (pts, first) in [(&cloud, 500), (&sphere, 300), (&sphere, 3999)] {
            let mut g = Growing::new(pts[..first].to_vec()).unwrap();
            for p in &pts[first..] {
                g.insert(*p).unwrap();
            }
            assert_eq!(g.points(), &pts[..]);
            let t = g.triangles();
            check(pts, &t);
            let whole = hull(pts).unwrap();
            let (a, b) = (volume(pts, &t), volume(pts, &whole));
            assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
            let corners = |t: &[[u32; 3]]| {
                let mut v: Vec<u32> = t.iter().flatten().copied().collect();
                v.sort_unstable();
                v.dedup();
                v
            };
            assert_eq!(corners(&t), corners(&whole));
        }
        // Inside, on a vertex, or not finite: nothing changes, or refused.
        let mut g = Growing::new(sphere.clone()).unwrap();
        let before = g.triangles();
        g.insert([0.1, 0.2, 0.3]).unwrap();
        g.insert(sphere[17]).unwrap();
        assert_eq!(g.triangles(), before);
        assert!(g.insert([f64::NAN, 0.0, 0.0]).is_none());
    }

    #[test]
    fn a_walk_that_gives_up_finds_the_same_face_among_all() {
        let pts: Vec<Vec3> = random(2000, 9)
            .into_iter()
            .map(|p| math::scale(p, 1.0 / math::dot(p, p).sqrt()))
            .collect();
        let g = Growing::new(pts).unwrap();
        for q in random(200, 10) {
            // The cone of a face holds q when no edge's plane has it beyond.
            let holds = |f: u32| {
                let f = g.mesh.faces[f as usize];
                f.alive && (0..3).all(|e| side(&g.rel, f.v[e], f.v[(e + 1) % 3], q) >= 0.0)
            };
            let walked = locate(&g.mesh.faces, &g.rel, g.at, q, WALK).unwrap();
            let scanned = locate(&g.mesh.faces, &g.rel, g.at, q, 0).unwrap();
            assert!(holds(walked) && holds(scanned), "{q:?}");
        }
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
