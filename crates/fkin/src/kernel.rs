//! The forward-kinematics hot loop.
//!
//! Transforms are kept here as 3×4 row-major matrices `[R | t]` so that one
//! product is three rows of 4-wide multiply-adds, which the compiler turns
//! into vector code. Per joint the local transform `A · M(q) · B` is built
//! off the dependency chain (sin/cos and one cheap row or column rotation),
//! leaving a single matrix product on the chain from parent to child. The
//! previous joint's pose stays in registers, so a serial chain never reads
//! its own results back from memory.

use crate::math::{self, Rotation, Transform};
use crate::model::Motion;

/// `[R | t]`, row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct M34(pub [[f64; 4]; 3]);

impl M34 {
    pub const IDENTITY: M34 = M34([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ]);

    #[inline(always)]
    pub fn from_transform(t: &Transform) -> M34 {
        let r = &t.rotation.0;
        let p = &t.translation;
        M34([
            [r[0][0], r[0][1], r[0][2], p[0]],
            [r[1][0], r[1][1], r[1][2], p[1]],
            [r[2][0], r[2][1], r[2][2], p[2]],
        ])
    }

    #[inline(always)]
    pub fn to_transform(self) -> Transform {
        let m = &self.0;
        Transform {
            rotation: Rotation([
                [m[0][0], m[0][1], m[0][2]],
                [m[1][0], m[1][1], m[1][2]],
                [m[2][0], m[2][1], m[2][2]],
            ]),
            translation: [m[0][3], m[1][3], m[2][3]],
        }
    }

    /// `self · b`.
    #[inline(always)]
    pub fn mul(&self, b: &M34) -> M34 {
        let a = &self.0;
        let b = &b.0;
        let mut c = [[0.0; 4]; 3];
        for i in 0..3 {
            let t = [0.0, 0.0, 0.0, a[i][3]];
            for k in 0..4 {
                c[i][k] = a[i][0] * b[0][k] + a[i][1] * b[1][k] + a[i][2] * b[2][k] + t[k];
            }
        }
        M34(c)
    }

    /// `Rz(θ) · self`: mixes rows 0 and 1.
    #[inline(always)]
    fn pre_rot_z(&mut self, s: f64, c: f64) {
        let (r0, r1) = (self.0[0], self.0[1]);
        for k in 0..4 {
            self.0[0][k] = c * r0[k] - s * r1[k];
            self.0[1][k] = s * r0[k] + c * r1[k];
        }
    }

    /// `Rx(θ) · self`: mixes rows 1 and 2.
    #[inline(always)]
    fn pre_rot_x(&mut self, s: f64, c: f64) {
        let (r1, r2) = (self.0[1], self.0[2]);
        for k in 0..4 {
            self.0[1][k] = c * r1[k] - s * r2[k];
            self.0[2][k] = s * r1[k] + c * r2[k];
        }
    }

    /// `Ry(θ) · self`: mixes rows 0 and 2.
    #[inline(always)]
    fn pre_rot_y(&mut self, s: f64, c: f64) {
        let (r0, r2) = (self.0[0], self.0[2]);
        for k in 0..4 {
            self.0[0][k] = c * r0[k] + s * r2[k];
            self.0[2][k] = c * r2[k] - s * r0[k];
        }
    }

    /// `Trans(d · e_axis) · self`.
    #[inline(always)]
    fn pre_translate(&mut self, axis: usize, d: f64) {
        self.0[axis][3] += d;
    }

    /// `self · Rz(θ)`: mixes columns 0 and 1.
    #[inline(always)]
    fn post_rot_z(&mut self, s: f64, c: f64) {
        for row in self.0.iter_mut() {
            let (x, y) = (row[0], row[1]);
            row[0] = x * c + y * s;
            row[1] = y * c - x * s;
        }
    }

    /// `self · Rx(θ)`: mixes columns 1 and 2.
    #[inline(always)]
    fn post_rot_x(&mut self, s: f64, c: f64) {
        for row in self.0.iter_mut() {
            let (y, z) = (row[1], row[2]);
            row[1] = y * c + z * s;
            row[2] = z * c - y * s;
        }
    }

    /// `self · Ry(θ)`: mixes columns 0 and 2.
    #[inline(always)]
    fn post_rot_y(&mut self, s: f64, c: f64) {
        for row in self.0.iter_mut() {
            let (x, z) = (row[0], row[2]);
            row[0] = x * c - z * s;
            row[2] = x * s + z * c;
        }
    }

    /// `self · c` for a constant `c` whose rotation turns about coordinate
    /// axis `K` only (see [`axis_of`]): the translation column and two
    /// rotation columns change, 18 products instead of the full 36.
    #[inline(always)]
    fn mul_axis<const K: usize>(&mut self, c: &M34) {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let c = &c.0;
        let (cii, cij, cji, cjj) = (c[i][i], c[i][j], c[j][i], c[j][j]);
        let t = [c[0][3], c[1][3], c[2][3]];
        for row in self.0.iter_mut() {
            let x = *row;
            row[3] = x[0] * t[0] + x[1] * t[1] + x[2] * t[2] + x[3];
            row[i] = x[i] * cii + x[j] * cji;
            row[j] = x[i] * cij + x[j] * cjj;
        }
    }

    /// `self · Trans(t)`, `t` the translation of `c` (whose rotation is
    /// the identity).
    #[inline(always)]
    fn translate(&mut self, c: &M34) {
        self.translate_by([c.0[0][3], c.0[1][3], c.0[2][3]]);
    }

    /// `self · Trans(t)`.
    #[inline(always)]
    fn translate_by(&mut self, t: [f64; 3]) {
        for row in self.0.iter_mut() {
            row[3] += row[0] * t[0] + row[1] * t[1] + row[2] * t[2];
        }
    }

    /// `self · Trans(d · e_axis)`.
    #[inline(always)]
    fn post_translate(&mut self, axis: usize, d: f64) {
        for row in self.0.iter_mut() {
            row[3] += row[axis] * d;
        }
    }
}

/// Where the local transform's constant parts are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    /// `M(q)`.
    Bare,
    /// `A · M(q)`.
    Pre,
    /// `M(q) · B`.
    Post,
    /// `A · M(q) · B`.
    Both,
}

/// One moving joint, packed for the loop.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct HotJoint {
    pub parent: usize,
    /// The compiled motion, the same enum the model and the Jacobian read.
    pub kind: Motion,
    pub shape: Shape,
    /// Scalar joints: value = scale · q[index] + offset. Block joints: q[index..].
    pub index: usize,
    pub scale: f64,
    pub offset: f64,
    pub a: M34,
    pub b: M34,
    /// The coordinate axis `a`'s (and `b`'s) rotation turns about, when it
    /// turns about one only, [`PURE_TRANSLATION`] when it does not turn
    /// ([`axis_of`]); 3 otherwise.
    pub a_axis: u8,
    pub b_axis: u8,
}

/// [`axis_of`] for a constant transform whose rotation is the identity.
pub(crate) const PURE_TRANSLATION: u8 = 4;

/// The coordinate axis `k` about which the rotation of `t` turns, when
/// row and column `k` are exactly those of the identity (URDF origins with
/// one non-zero angle, DH's `Rx(α)`); 3 otherwise.
pub(crate) fn axis_of(t: &Transform) -> u8 {
    let r = &t.rotation.0;
    if t.rotation == Rotation::IDENTITY {
        return PURE_TRANSLATION;
    }
    (0..3)
        .find(|&k| r[k][k] == 1.0 && (0..3).all(|m| m == k || (r[k][m] == 0.0 && r[m][k] == 0.0)))
        .map_or(3, |k| k as u8)
}

/// One frame, packed for the loop.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct HotFrame {
    pub joint: usize,
    pub placement: FramePlacement,
}

/// How a frame's pose follows from its joint's: the constant placement,
/// sorted by what the product needs (a fixed joint's `xyz` alone changes
/// the translation only; one angle mixes two columns).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum FramePlacement {
    /// The joint's pose itself.
    Joint,
    /// The pose of an earlier frame (a lower index: the frame pass has
    /// computed it already) with the same joint and placement.
    Copy(usize),
    /// `joint · Trans(t)`.
    Translate([f64; 3]),
    /// `joint · c`, `c` turning about coordinate axis 0, 1 or 2 only.
    Axis(u8, M34),
    /// `joint · c`.
    General(M34),
}

impl FramePlacement {
    /// The placement for constant `m` (not the identity, not a copy).
    pub fn of(m: M34, t: &Transform) -> FramePlacement {
        match axis_of(t) {
            PURE_TRANSLATION => FramePlacement::Translate([m.0[0][3], m.0[1][3], m.0[2][3]]),
            k @ 0..=2 => FramePlacement::Axis(k, m),
            _ => FramePlacement::General(m),
        }
    }
}

/// The motion as a matrix (general kinds only).
#[inline(always)]
fn motion_matrix(kind: Motion, v: f64, q: &[f64], index: usize) -> M34 {
    match kind {
        Motion::Revolute(axis) => M34::from_transform(&Transform::from_rotation(
            Rotation::from_axis_angle(axis, v),
        )),
        Motion::Prismatic(axis) => {
            let mut m = M34::IDENTITY;
            for k in 0..3 {
                m.0[k][3] = axis[k] * v;
            }
            m
        }
        Motion::Helical(axis, pitch) => {
            let mut m = M34::from_transform(&Transform::from_rotation(Rotation::from_axis_angle(
                axis, v,
            )));
            for k in 0..3 {
                m.0[k][3] = axis[k] * pitch * v;
            }
            m
        }
        Motion::Planar => {
            let (s, c) = math::sin_cos(q[index + 2]);
            M34([
                [c, -s, 0.0, q[index]],
                [s, c, 0.0, q[index + 1]],
                [0.0, 0.0, 1.0, 0.0],
            ])
        }
        Motion::Floating(order) => {
            // Zero quaternions are rejected before the loop; `normalized`
            // scales first, as the reference evaluator does.
            let unit = order
                .read(q, index + 3)
                .normalized()
                .unwrap_or(math::Quaternion::IDENTITY);
            let t = Transform::new(unit.to_rotation(), [q[index], q[index + 1], q[index + 2]]);
            M34::from_transform(&t)
        }
        Motion::Ball(order) => {
            let unit = order
                .read(q, index)
                .normalized()
                .unwrap_or(math::Quaternion::IDENTITY);
            M34::from_transform(&Transform::from_rotation(unit.to_rotation()))
        }
        _ => M34::IDENTITY,
    }
}

/// `A · M(q) · B` for one joint, given its value `v` and `(sin v, cos v)`.
#[inline(never)]
fn local(j: &HotJoint, q: &[f64], v: f64, s: f64, c: f64) -> M34 {
    // `m` starts as A (the motion post-multiplies it) or as B (the motion
    // pre-multiplies it).
    let premul = j.shape == Shape::Post;
    let mut m = match j.shape {
        Shape::Bare => M34::IDENTITY,
        Shape::Post => j.b,
        Shape::Pre | Shape::Both => j.a,
    };
    match (j.kind, premul) {
        (Motion::RevoluteZ, false) => m.post_rot_z(s, c),
        (Motion::RevoluteZ, true) => m.pre_rot_z(s, c),
        (Motion::RevoluteX, false) => m.post_rot_x(s, c),
        (Motion::RevoluteX, true) => m.pre_rot_x(s, c),
        (Motion::RevoluteY, false) => m.post_rot_y(s, c),
        (Motion::RevoluteY, true) => m.pre_rot_y(s, c),
        (Motion::PrismaticX, false) => m.post_translate(0, v),
        (Motion::PrismaticX, true) => m.pre_translate(0, v),
        (Motion::PrismaticY, false) => m.post_translate(1, v),
        (Motion::PrismaticY, true) => m.pre_translate(1, v),
        (Motion::PrismaticZ, false) => m.post_translate(2, v),
        (Motion::PrismaticZ, true) => m.pre_translate(2, v),
        (kind, _) => {
            let mm = motion_matrix(kind, v, q, j.index);
            m = if premul { mm.mul(&m) } else { m.mul(&mm) };
        }
    }
    if j.shape == Shape::Both {
        m = m.mul(&j.b);
    }
    m
}

/// Per-call buffers of the loop, one entry per joint. The poses themselves
/// live only in the caller's `[Transform]` (no second copy).
#[derive(Clone, Debug)]
pub(crate) struct Scratch {
    values: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    chain: Vec<usize>,
}

impl Scratch {
    pub fn new(n: usize) -> Self {
        Scratch {
            values: vec![0.0; n],
            sin: vec![0.0; n],
            cos: vec![1.0; n],
            chain: Vec::with_capacity(n),
        }
    }
}

/// Above this sum of magnitudes the loop's results are reported as
/// overflowing: frames (whose constant offsets are bounded at compile time
/// by `MAX_CONSTANT`) stay finite on top of any pose that passes.
pub(crate) const MAX_MAGNITUDE: f64 = 1e300;

/// Sums `|entry|` of a pose into four independent lanes (off the
/// parent-to-child chain, so it costs a few vector adds per joint). NaN and
/// ∞ propagate; a sum above [`MAX_MAGNITUDE`] means some entry overflowed.
#[inline(always)]
fn accumulate(acc: &mut [f64; 4], t: &M34) {
    for k in 0..4 {
        acc[k] += t.0[0][k].abs() + t.0[1][k].abs() + t.0[2][k].abs();
    }
}

#[inline(always)]
pub(crate) fn bounded(acc: &[f64; 4]) -> bool {
    acc.iter().all(|&a| a < MAX_MAGNITUDE)
}

/// [`accumulate`] for a [`Transform`]: the reference evaluator and the
/// error path sum exactly as the loop does, so all three agree on which
/// configurations overflow.
pub(crate) fn accumulate_transform(acc: &mut [f64; 4], t: &Transform) {
    accumulate(acc, &M34::from_transform(t));
}

/// Runs the loop: fills `out` (one entry per joint, index 0 the universe).
/// `q` has been checked. With `check`, returns `false` when some pose is
/// not finite (or so large that a frame on it could overflow); `out` is
/// then unspecified. Without it (models whose poses are bounded whatever
/// the finite `q`: see `Model::overflow_check`), returns `true`.
#[inline]
pub(crate) fn run(
    joints: &[HotJoint],
    q: &[f64],
    scratch: &mut Scratch,
    out: &mut [Transform],
    check: bool,
) -> bool {
    // The same arithmetic in AVX2 registers where the CPU has them (the
    // generic build's baseline is SSE2, whose two-operand forms and narrow
    // registers cost a fifth more instructions); no fused multiply-adds.
    #[cfg(all(target_arch = "x86_64", feature = "simd"))]
    if let Some(simd) = pulp::x86::V3::try_new() {
        struct Job<'a>(
            &'a [HotJoint],
            &'a [f64],
            &'a mut Scratch,
            &'a mut [Transform],
            bool,
        );
        impl pulp::NullaryFnOnce for Job<'_> {
            type Output = bool;
            #[inline(always)]
            fn call(self) -> bool {
                run_portable(self.0, self.1, self.2, self.3, self.4)
            }
        }
        return simd.vectorize(Job(joints, q, scratch, out, check));
    }
    run_portable(joints, q, scratch, out, check)
}

#[inline(always)]
fn run_portable(
    joints: &[HotJoint],
    q: &[f64],
    scratch: &mut Scratch,
    out: &mut [Transform],
    check: bool,
) -> bool {
    if check {
        run_with::<true>(joints, q, scratch, out)
    } else {
        run_with::<false>(joints, q, scratch, out)
    }
}

#[inline(always)]
fn run_with<const CHECK: bool>(
    joints: &[HotJoint],
    q: &[f64],
    scratch: &mut Scratch,
    out: &mut [Transform],
) -> bool {
    let n = joints.len().min(scratch.values.len()).min(out.len());
    if n == 0 {
        return true;
    }
    // Joint values, then all sines and cosines in one vectorisable pass,
    // off the parent-to-child dependency chain.
    // Joint 0 is the universe, which reads no value (q may be empty).
    scratch.values[0] = 0.0;
    for (v, j) in scratch.values[1..n].iter_mut().zip(&joints[1..n]) {
        *v = j.scale * q[j.index] + j.offset;
    }
    math::sin_cos_slice(
        &scratch.values[..n],
        &mut scratch.sin[..n],
        &mut scratch.cos[..n],
    );
    out[0] = Transform::IDENTITY;
    let mut acc = [0.0; 4];
    let mut prev = M34::IDENTITY;
    for i in 1..n {
        let j = &joints[i];
        let parent = if j.parent + 1 == i {
            prev
        } else {
            M34::from_transform(&out[j.parent])
        };
        let t = step(
            j,
            &parent,
            q,
            scratch.values[i],
            scratch.sin[i],
            scratch.cos[i],
        );
        if CHECK {
            accumulate(&mut acc, &t);
        }
        out[i] = t.to_transform();
        prev = t;
    }
    !CHECK || bounded(&acc)
}

/// Like [`run`] for the ancestors of joint `last` only (its support, root
/// first), as a Jacobian of one frame needs: the other joints' entries are
/// left as they were.
pub(crate) fn run_chain(
    joints: &[HotJoint],
    q: &[f64],
    scratch: &mut Scratch,
    out: &mut [Transform],
    last: usize,
    check: bool,
) -> bool {
    #[cfg(all(target_arch = "x86_64", feature = "simd"))]
    if let Some(simd) = pulp::x86::V3::try_new() {
        struct Job<'a>(
            &'a [HotJoint],
            &'a [f64],
            &'a mut Scratch,
            &'a mut [Transform],
            usize,
            bool,
        );
        impl pulp::NullaryFnOnce for Job<'_> {
            type Output = bool;
            #[inline(always)]
            fn call(self) -> bool {
                run_chain_portable(self.0, self.1, self.2, self.3, self.4, self.5)
            }
        }
        return simd.vectorize(Job(joints, q, scratch, out, last, check));
    }
    run_chain_portable(joints, q, scratch, out, last, check)
}

#[inline(always)]
fn run_chain_portable(
    joints: &[HotJoint],
    q: &[f64],
    scratch: &mut Scratch,
    out: &mut [Transform],
    last: usize,
    check: bool,
) -> bool {
    let n = joints.len().min(scratch.values.len()).min(out.len());
    if last >= n {
        return true;
    }
    scratch.chain.clear();
    let mut cur = last;
    while cur != 0 {
        scratch.chain.push(cur);
        cur = joints[cur].parent;
    }
    let m = scratch.chain.len();
    // A support that is most of the robot (a serial arm) is faster through
    // the full loop, whose value pass needs no gather.
    if 4 * m >= 3 * (n - 1) {
        return run_portable(joints, q, scratch, out, check);
    }
    scratch.chain.reverse();
    // Values and their sines and cosines, packed in chain order, in one pass.
    for (v, &i) in scratch.values[..m].iter_mut().zip(&scratch.chain) {
        let j = &joints[i];
        *v = j.scale * q[j.index] + j.offset;
    }
    math::sin_cos_slice(
        &scratch.values[..m],
        &mut scratch.sin[..m],
        &mut scratch.cos[..m],
    );
    out[0] = Transform::IDENTITY;
    let mut acc = [0.0; 4];
    // Each joint's parent is the one before it in the chain: keep it in registers.
    let mut prev = M34::IDENTITY;
    for k in 0..m {
        let i = scratch.chain[k];
        let j = &joints[i];
        let t = step(
            j,
            &prev,
            q,
            scratch.values[k],
            scratch.sin[k],
            scratch.cos[k],
        );
        if check {
            accumulate(&mut acc, &t);
        }
        out[i] = t.to_transform();
        prev = t;
    }
    !check || bounded(&acc)
}

/// `parent · A · M(q) · B` for one joint.
#[inline(always)]
fn step(j: &HotJoint, parent: &M34, q: &[f64], v: f64, s: f64, c: f64) -> M34 {
    let parent = *parent;
    {
        // The two shapes of nearly every real joint get straight-line code.
        match (j.kind, j.shape) {
            // A placement that only translates (URDF origins without angles):
            // `parent · A` changes the translation column alone, and the
            // joint's rotation mixes two columns of the parent directly.
            // (A placement that also turns is left to the full product
            // below: the two dependent column mixes cost more latency than
            // the product's three-term sums save.)
            (Motion::RevoluteX | Motion::RevoluteY | Motion::RevoluteZ, Shape::Pre)
                if j.a_axis == PURE_TRANSLATION =>
            {
                let mut t = parent;
                t.translate(&j.a);
                match j.kind {
                    Motion::RevoluteX => t.post_rot_x(s, c),
                    Motion::RevoluteY => t.post_rot_y(s, c),
                    _ => t.post_rot_z(s, c),
                }
                t
            }
            // Prismatic joints (grippers' fingers, linear axes): after a
            // placement that only translates, `parent · Trans(a + e v)`, one
            // translation; else `parent · (A · Trans(e v))`. The same sums as
            // the general path, without its out-of-line call.
            (
                Motion::PrismaticX | Motion::PrismaticY | Motion::PrismaticZ | Motion::Prismatic(_),
                Shape::Pre | Shape::Bare,
            ) => {
                let e = match j.kind {
                    Motion::PrismaticX => [1.0, 0.0, 0.0],
                    Motion::PrismaticY => [0.0, 1.0, 0.0],
                    Motion::PrismaticZ => [0.0, 0.0, 1.0],
                    Motion::Prismatic(axis) => axis,
                    _ => [0.0; 3],
                };
                if j.shape == Shape::Bare || j.a_axis == PURE_TRANSLATION {
                    let mut d = match j.shape {
                        Shape::Bare => [0.0; 3],
                        _ => [j.a.0[0][3], j.a.0[1][3], j.a.0[2][3]],
                    };
                    for k in 0..3 {
                        d[k] += e[k] * v;
                    }
                    let mut t = parent;
                    t.translate_by(d);
                    t
                } else {
                    let mut a = j.a;
                    a.translate_by([e[0] * v, e[1] * v, e[2] * v]);
                    parent.mul(&a)
                }
            }
            // Standard DH: `parent · Rz(θ) · B`, `B = Tz(d)·Tx(a)·Rx(α)`.
            (Motion::RevoluteZ, Shape::Post) if j.b_axis < 3 => {
                let mut t = parent;
                t.post_rot_z(s, c);
                match j.b_axis {
                    0 => t.mul_axis::<0>(&j.b),
                    1 => t.mul_axis::<1>(&j.b),
                    _ => t.mul_axis::<2>(&j.b),
                }
                t
            }
            (Motion::RevoluteZ, Shape::Pre) => {
                let mut a = j.a;
                a.post_rot_z(s, c);
                parent.mul(&a)
            }
            (Motion::RevoluteZ, Shape::Bare) => {
                let mut t = parent;
                t.post_rot_z(s, c);
                t
            }
            (Motion::RevoluteZ, Shape::Post) => {
                let mut b = j.b;
                b.pre_rot_z(s, c);
                parent.mul(&b)
            }
            // URDF joints about X or Y (UR's shoulder, elbow and wrists).
            (Motion::RevoluteY, Shape::Pre) => {
                let mut a = j.a;
                a.post_rot_y(s, c);
                parent.mul(&a)
            }
            (Motion::RevoluteX, Shape::Pre) => {
                let mut a = j.a;
                a.post_rot_x(s, c);
                parent.mul(&a)
            }
            // The second and third joints of an MJCF body (hinges about
            // its own axes, no offset): the parent's columns turned in place.
            (Motion::RevoluteX, Shape::Bare) => {
                let mut t = parent;
                t.post_rot_x(s, c);
                t
            }
            (Motion::RevoluteY, Shape::Bare) => {
                let mut t = parent;
                t.post_rot_y(s, c);
                t
            }
            _ => parent.mul(&local(j, q, v, s, c)),
        }
    }
}

/// Fills `out` with the world pose of every frame. The specialised
/// products give the bits of the full one: the terms they leave out are
/// products with the placement's exact zeros and ones.
#[inline]
pub(crate) fn frames(frames: &[HotFrame], joints: &[Transform], out: &mut [Transform]) {
    for (i, f) in frames.iter().enumerate().take(out.len()) {
        let joint = &joints[f.joint];
        out[i] = match &f.placement {
            FramePlacement::Copy(k) => out[*k],
            FramePlacement::Joint => *joint,
            FramePlacement::Translate(t) => {
                let r = &joint.rotation.0;
                let p = &joint.translation;
                let mut moved = *joint;
                for k in 0..3 {
                    moved.translation[k] = r[k][0] * t[0] + r[k][1] * t[1] + r[k][2] * t[2] + p[k];
                }
                moved
            }
            FramePlacement::Axis(axis, c) => {
                let mut m = M34::from_transform(joint);
                match axis {
                    0 => m.mul_axis::<0>(c),
                    1 => m.mul_axis::<1>(c),
                    _ => m.mul_axis::<2>(c),
                }
                m.to_transform()
            }
            FramePlacement::General(c) => M34::from_transform(joint).mul(c).to_transform(),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: &M34, b: &Transform) {
        let d = a.to_transform().max_abs_diff(b);
        assert!(d < 1e-15, "{d:e}");
    }

    #[test]
    fn specialised_frame_placements_give_the_full_products_bits() {
        let joint = Transform::from_xyz_rpy([0.4, 0.1, -0.3], [0.2, 0.5, -1.0]);
        let placements = [
            Transform::from_xyz_rpy([0.1, -0.2, 0.3], [0.0; 3]),
            Transform::from_xyz_rpy([0.0, 0.0, 0.08], [1.3, 0.0, 0.0]),
            Transform::from_xyz_rpy([0.2, 0.0, 0.0], [0.0, -0.4, 0.0]),
            Transform::from_xyz_rpy([0.0, 0.05, 0.0], [0.0, 0.0, 3.1]),
            Transform::from_xyz_rpy([0.3, 0.2, 0.1], [0.3, -0.2, 0.9]),
            Transform::from_xyz_rpy([0.0, -0.316, 0.0], [FRAC_PI_2, 0.0, 0.0]),
        ];
        let mut hot = vec![HotFrame {
            joint: 0,
            placement: FramePlacement::Joint,
        }];
        for t in &placements {
            hot.push(HotFrame {
                joint: 0,
                placement: FramePlacement::of(M34::from_transform(t), t),
            });
        }
        hot.push(HotFrame {
            joint: 0,
            placement: FramePlacement::Copy(3),
        });
        let kinds: Vec<u8> = hot
            .iter()
            .map(|f| match f.placement {
                FramePlacement::Joint => 0,
                FramePlacement::Copy(_) => 1,
                FramePlacement::Translate(_) => 2,
                FramePlacement::Axis(..) => 3,
                FramePlacement::General(_) => 4,
            })
            .collect();
        assert_eq!(kinds, [0, 2, 3, 3, 3, 4, 3, 1]);
        let mut out = vec![Transform::IDENTITY; hot.len()];
        frames(&hot, &[joint], &mut out);
        let full = |t: &Transform| {
            M34::from_transform(&joint)
                .mul(&M34::from_transform(t))
                .to_transform()
        };
        assert_eq!(out[0], joint);
        for (k, t) in placements.iter().enumerate() {
            assert_eq!(out[k + 1], full(t), "placement {k}");
        }
        assert_eq!(out[7], out[3]);
    }

    #[test]
    fn row_and_column_operations_match_full_products() {
        let t = Transform::from_xyz_rpy([0.4, 0.1, -0.3], [0.2, 0.5, -1.0]);
        let m = M34::from_transform(&t);
        let (s, c) = math::sin_cos(0.7);
        type Op = fn(&mut M34, f64, f64);
        let ops: [(Op, Transform, bool); 6] = [
            (M34::post_rot_z, Transform::rot_z(0.7), false),
            (M34::post_rot_x, Transform::rot_x(0.7), false),
            (M34::post_rot_y, Transform::rot_y(0.7), false),
            (M34::pre_rot_z, Transform::rot_z(0.7), true),
            (M34::pre_rot_x, Transform::rot_x(0.7), true),
            (M34::pre_rot_y, Transform::rot_y(0.7), true),
        ];
        for (op, r, pre) in ops {
            let mut a = m;
            op(&mut a, s, c);
            close(&a, &if pre { r * t } else { t * r });
        }
        for axis in 0..3 {
            let mut e = [0.0; 3];
            e[axis] = 0.25;
            let mut a = m;
            a.post_translate(axis, 0.25);
            close(&a, &(t * Transform::from_translation(e)));
            let mut a = m;
            a.pre_translate(axis, 0.25);
            close(&a, &(Transform::from_translation(e) * t));
        }
        let u = Transform::from_xyz_rpy([-0.2, 0.3, 0.1], [1.0, -0.4, 0.3]);
        close(&m.mul(&M34::from_transform(&u)), &(t * u));
        // One-axis constants: the short product equals the full one, and
        // only they are classified as such.
        for (k, rpy) in [
            (0, [0.7, 0.0, 0.0]),
            (1, [0.0, -1.2, 0.0]),
            (2, [0.0, 0.0, 2.5]),
        ] {
            let c = Transform::from_xyz_rpy([0.1, -0.2, 0.3], rpy);
            assert_eq!(axis_of(&c), k);
            let mut a = m;
            match k {
                0 => a.mul_axis::<0>(&M34::from_transform(&c)),
                1 => a.mul_axis::<1>(&M34::from_transform(&c)),
                _ => a.mul_axis::<2>(&M34::from_transform(&c)),
            }
            close(&a, &(t * c));
        }
        assert_eq!(axis_of(&u), 3);
        let p = Transform::from_translation([1.0, 2.0, 3.0]);
        assert_eq!(axis_of(&p), PURE_TRANSLATION);
        let mut a = m;
        a.translate(&M34::from_transform(&p));
        close(&a, &(t * p));
    }

    #[test]
    fn prismatic_steps_equal_the_general_product() {
        let parent =
            M34::from_transform(&Transform::from_xyz_rpy([0.4, 0.1, -0.3], [0.2, 0.5, -1.0]));
        let placements = [
            (Shape::Bare, Transform::IDENTITY),
            (Shape::Pre, Transform::from_translation([0.0, 0.0, 0.0584])),
            (
                Shape::Pre,
                Transform::from_xyz_rpy([0.1, -0.2, 0.3], [0.0, 0.0, -0.785]),
            ),
            (
                Shape::Pre,
                Transform::from_xyz_rpy([0.1, -0.2, 0.3], [0.3, -0.4, 1.1]),
            ),
        ];
        let kinds = [
            Motion::PrismaticX,
            Motion::PrismaticY,
            Motion::PrismaticZ,
            Motion::Prismatic([0.0, -1.0, 0.0]),
            Motion::Prismatic([0.6, 0.0, 0.8]),
        ];
        for (shape, a) in placements {
            for kind in kinds {
                let a = M34::from_transform(&a);
                let j = HotJoint {
                    parent: 0,
                    kind,
                    shape,
                    index: 0,
                    scale: 1.0,
                    offset: 0.0,
                    a,
                    b: M34::IDENTITY,
                    a_axis: axis_of(&a.to_transform()),
                    b_axis: PURE_TRANSLATION,
                };
                for v in [0.037, -1.25, 0.0] {
                    let fast = step(&j, &parent, &[v], v, 0.0, 1.0);
                    let general = parent.mul(&local(&j, &[v], v, 0.0, 1.0));
                    // The same sums: equal to the last bit (zeros' signs aside).
                    assert_eq!(fast, general, "{kind:?} {shape:?} {v}");
                }
            }
        }
    }
}
