//! The forward-kinematics hot loop.
//!
//! The joint loop keeps transforms `[R | t]` by columns, each a 4-wide
//! vector (`[x, y, z, 0]`): a joint's rotation about a coordinate axis
//! mixes two columns, a translation adds the columns' multiples to the
//! last, and a placement that turns by a quarter (panda's `Rx(±π/2)`, DH's
//! α = ±π/2) only renames columns, so the common joints take a handful of
//! vector multiply-adds and no product. A general placement is a product
//! of four columns, each three 4-wide multiply-adds. Per joint the
//! constant parts are folded off the dependency chain where they can be;
//! the previous joint's pose stays in registers, so a serial chain never
//! reads its own results back from memory. The frame pass, which only
//! multiplies stored poses by constants, works by rows.

use crate::math::{self, Rotation, Transform};
use crate::model::Motion;

/// `[R | t]` by columns: `self.0[k]` is column `k` as `[x, y, z, 0]`, so
/// that a joint's rotation, which mixes two columns, and a translation,
/// which adds the columns' multiples to the last one, are a few 4-wide
/// multiply-adds each, and a quarter turn only renames columns. A product
/// with a constant is four columns of 4-wide multiply-adds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct M34(pub [[f64; 4]; 4]);

impl M34 {
    pub const IDENTITY: M34 = M34([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0],
    ]);

    #[inline(always)]
    pub fn from_transform(t: &Transform) -> M34 {
        let r = &t.rotation.0;
        let p = &t.translation;
        M34([
            [r[0][0], r[1][0], r[2][0], 0.0],
            [r[0][1], r[1][1], r[2][1], 0.0],
            [r[0][2], r[1][2], r[2][2], 0.0],
            [p[0], p[1], p[2], 0.0],
        ])
    }

    #[inline(always)]
    pub fn to_transform(self) -> Transform {
        let m = &self.0;
        Transform {
            rotation: Rotation([
                [m[0][0], m[1][0], m[2][0]],
                [m[0][1], m[1][1], m[2][1]],
                [m[0][2], m[1][2], m[2][2]],
            ]),
            translation: [m[3][0], m[3][1], m[3][2]],
        }
    }

    /// The translation column.
    #[inline(always)]
    pub fn translation(&self) -> [f64; 3] {
        [self.0[3][0], self.0[3][1], self.0[3][2]]
    }

    /// `self · b`: entry `(i, k)` is `a_i0 b_0k + a_i1 b_1k + a_i2 b_2k`
    /// (`+ a_i3` in the translation column), summed in that order.
    #[inline(always)]
    pub fn mul(&self, b: &M34) -> M34 {
        let a = &self.0;
        let mut c = [[0.0; 4]; 4];
        for k in 0..4 {
            let bk = b.0[k];
            let t = if k == 3 { a[3] } else { [0.0; 4] };
            for l in 0..4 {
                c[k][l] = a[0][l] * bk[0] + a[1][l] * bk[1] + a[2][l] * bk[2] + t[l];
            }
        }
        M34(c)
    }

    /// `Rz(θ) · self`: mixes rows 0 and 1.
    #[inline(always)]
    fn pre_rot_z(&mut self, s: f64, c: f64) {
        for col in self.0.iter_mut() {
            let (x, y) = (col[0], col[1]);
            col[0] = c * x - s * y;
            col[1] = s * x + c * y;
        }
    }

    /// `Rx(θ) · self`: mixes rows 1 and 2.
    #[inline(always)]
    fn pre_rot_x(&mut self, s: f64, c: f64) {
        for col in self.0.iter_mut() {
            let (y, z) = (col[1], col[2]);
            col[1] = c * y - s * z;
            col[2] = s * y + c * z;
        }
    }

    /// `Ry(θ) · self`: mixes rows 0 and 2.
    #[inline(always)]
    fn pre_rot_y(&mut self, s: f64, c: f64) {
        for col in self.0.iter_mut() {
            let (x, z) = (col[0], col[2]);
            col[0] = c * x + s * z;
            col[2] = c * z - s * x;
        }
    }

    /// `Trans(d · e_axis) · self`.
    #[inline(always)]
    fn pre_translate(&mut self, axis: usize, d: f64) {
        self.0[3][axis] += d;
    }

    /// `self · Rz(θ)`: mixes columns 0 and 1.
    #[inline(always)]
    fn post_rot_z(&mut self, s: f64, c: f64) {
        self.post_rot_k::<2>(s, c);
    }

    /// `self · Rx(θ)`: mixes columns 1 and 2.
    #[inline(always)]
    fn post_rot_x(&mut self, s: f64, c: f64) {
        self.post_rot_k::<0>(s, c);
    }

    /// `self · Ry(θ)`: mixes columns 2 and 0.
    #[inline(always)]
    fn post_rot_y(&mut self, s: f64, c: f64) {
        self.post_rot_k::<1>(s, c);
    }

    /// `self · R_K(θ)`: columns `(u, w)` = `(K + 1, K + 2)` (mod 3) become
    /// `(u c + w s, w c − u s)`.
    #[inline(always)]
    fn post_rot_k<const K: usize>(&mut self, s: f64, c: f64) {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let (u, w) = (self.0[i], self.0[j]);
        for l in 0..4 {
            self.0[i][l] = u[l] * c + w[l] * s;
            self.0[j][l] = w[l] * c - u[l] * s;
        }
    }

    /// `self · c` for a constant `c` whose rotation turns about coordinate
    /// axis `K` only (see [`axis_of`]): the translation column and two
    /// rotation columns change, 18 products instead of the full 36.
    #[inline(always)]
    fn mul_axis<const K: usize>(&mut self, c: &M34) {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let c = &c.0;
        // Entry (row, column) of `c` is `c[column][row]`.
        let (cii, cij, cji, cjj) = (c[i][i], c[j][i], c[i][j], c[j][j]);
        let t = [c[3][0], c[3][1], c[3][2]];
        let x = self.0;
        for l in 0..4 {
            self.0[3][l] = x[0][l] * t[0] + x[1][l] * t[1] + x[2][l] * t[2] + x[3][l];
            self.0[i][l] = x[i][l] * cii + x[j][l] * cji;
            self.0[j][l] = x[i][l] * cij + x[j][l] * cjj;
        }
    }

    /// `self · Trans(t)`, `t` the translation of `c`.
    #[inline(always)]
    fn translate(&mut self, c: &M34) {
        self.translate_by(c.translation());
    }

    /// `self · Trans(t)`.
    #[inline(always)]
    fn translate_by(&mut self, t: [f64; 3]) {
        for l in 0..4 {
            self.0[3][l] += self.0[0][l] * t[0] + self.0[1][l] * t[1] + self.0[2][l] * t[2];
        }
    }

    /// `self · Trans(d · e_axis)`.
    #[inline(always)]
    fn post_translate(&mut self, axis: usize, d: f64) {
        for l in 0..4 {
            self.0[3][l] += self.0[axis][l] * d;
        }
    }

    /// `self · R` for a quarter turn `R` ([`quarter_of`]'s code, not 0):
    /// two rotation columns exchanged and negated, no products.
    #[inline(always)]
    fn quarter(&mut self, code: u8) {
        match code {
            1 => self.quarter_k::<0, 1>(),
            2 => self.quarter_k::<0, 2>(),
            3 => self.quarter_k::<0, 3>(),
            4 => self.quarter_k::<1, 1>(),
            5 => self.quarter_k::<1, 2>(),
            6 => self.quarter_k::<1, 3>(),
            7 => self.quarter_k::<2, 1>(),
            8 => self.quarter_k::<2, 2>(),
            _ => self.quarter_k::<2, 3>(),
        }
    }

    /// `self · R_K(Q π/2)`: [`M34::post_rot_k`] with `(s, c)` exactly
    /// `(1, 0)`, `(0, −1)` or `(−1, 0)`.
    #[inline(always)]
    fn quarter_k<const K: usize, const Q: u8>(&mut self) {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let neg = |v: [f64; 4]| v.map(|e| -e);
        let (u, w) = (self.0[i], self.0[j]);
        (self.0[i], self.0[j]) = match Q {
            1 => (w, neg(u)),
            2 => (neg(u), neg(w)),
            _ => (neg(w), u),
        };
    }

    /// `self · c` for a constant `c` whose rotation is a quarter turn
    /// (`code` from [`quarter_of`]): its translation, then the turn.
    #[inline(always)]
    fn mul_quarter(&mut self, c: &M34, code: u8) {
        self.translate(c);
        self.quarter(code);
    }
}

/// `[R | t]` by rows, for the frame pass: a frame's pose is its joint's
/// (a [`Transform`], whose rows load as they are) times a constant, with no
/// joint rotation to mix columns, so rows need no transposes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct R34(pub [[f64; 4]; 3]);

impl R34 {
    #[inline(always)]
    pub fn from_transform(t: &Transform) -> R34 {
        let r = &t.rotation.0;
        let p = &t.translation;
        R34([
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

    /// `self · b`, each entry summed as [`M34::mul`] sums it.
    #[inline(always)]
    pub fn mul(&self, b: &R34) -> R34 {
        let a = &self.0;
        let b = &b.0;
        let mut c = [[0.0; 4]; 3];
        for i in 0..3 {
            let t = [0.0, 0.0, 0.0, a[i][3]];
            for k in 0..4 {
                c[i][k] = a[i][0] * b[0][k] + a[i][1] * b[1][k] + a[i][2] * b[2][k] + t[k];
            }
        }
        R34(c)
    }

    /// [`M34::mul_axis`] by rows.
    #[inline(always)]
    fn mul_axis<const K: usize>(&mut self, c: &R34) {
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
    /// [`quarter_of`] `a` and `b`: non-zero when the rotation is a quarter
    /// turn, whose product only renames columns.
    pub a_quarter: u8,
    pub b_quarter: u8,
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

/// `1 + 3 k + (n − 1)` when the rotation of `t` is exactly a turn by
/// `n π/2` (`n` = 1, 2 or 3) about coordinate axis `k` (URDF origins such
/// as `rpy="1.5707963267948966 0 0"`, DH's α = ±π/2, whose angles are
/// exact: see [`math::sin_cos_of_constant`]); 0 otherwise. Multiplying by
/// such a rotation only renames and negates columns.
pub(crate) fn quarter_of(t: &Transform) -> u8 {
    let k = axis_of(t);
    if k > 2 {
        return 0;
    }
    let k = usize::from(k);
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let r = &t.rotation.0;
    // R_ii = R_jj = c, R_ji = −R_ij = s.
    let (c, s) = (r[i][i], r[j][i]);
    if r[j][j] != c || r[i][j] != -s {
        return 0;
    }
    let n = if s == 1.0 && c == 0.0 {
        1
    } else if s == 0.0 && c == -1.0 {
        2
    } else if s == -1.0 && c == 0.0 {
        3
    } else {
        return 0;
    };
    1 + 3 * k as u8 + (n - 1)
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
    /// `joint · c`, `c` turning about coordinate axis 0, 1 or 2 only
    /// (a quarter turn too: its exact zeros and ones give the full
    /// product's bits).
    Axis(u8, R34),
    /// `joint · c`.
    General(R34),
}

impl FramePlacement {
    /// The placement for constant `t` (not the identity, not a copy).
    pub fn of(t: &Transform) -> FramePlacement {
        let m = R34::from_transform(t);
        match axis_of(t) {
            PURE_TRANSLATION => FramePlacement::Translate(t.translation),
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
                m.0[3][k] = axis[k] * v;
            }
            m
        }
        Motion::Helical(axis, pitch) => {
            let mut m = M34::from_transform(&Transform::from_rotation(Rotation::from_axis_angle(
                axis, v,
            )));
            for k in 0..3 {
                m.0[3][k] = axis[k] * pitch * v;
            }
            m
        }
        Motion::Planar => {
            let (s, c) = math::sin_cos(q[index + 2]);
            M34([
                [c, s, 0.0, 0.0],
                [-s, c, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [q[index], q[index + 1], 0.0, 0.0],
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
    let m = &t.0;
    for l in 0..4 {
        acc[l] += m[0][l].abs() + m[1][l].abs() + m[2][l].abs() + m[3][l].abs();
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
            // A placement that turns by a quarter (most of panda's): its
            // translation, its columns renamed, then the joint's two columns
            // mixed; the full product's sums without its products by 0 and 1.
            (Motion::RevoluteX | Motion::RevoluteY | Motion::RevoluteZ, Shape::Pre)
                if j.a_quarter != 0 =>
            {
                let mut t = parent;
                t.mul_quarter(&j.a, j.a_quarter);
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
                        _ => j.a.translation(),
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
            // Standard DH with α = ±π/2 (most arms' rows): the turn renames
            // columns.
            (Motion::RevoluteZ, Shape::Post) if j.b_quarter != 0 => {
                let mut t = parent;
                t.post_rot_z(s, c);
                t.mul_quarter(&j.b, j.b_quarter);
                t
            }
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
                let mut m = R34::from_transform(joint);
                match axis {
                    0 => m.mul_axis::<0>(c),
                    1 => m.mul_axis::<1>(c),
                    _ => m.mul_axis::<2>(c),
                }
                m.to_transform()
            }
            FramePlacement::General(c) => R34::from_transform(joint).mul(c).to_transform(),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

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
            Transform::from_xyz_rpy([0.088, 0.0, 0.0], [0.0, 0.0, PI]),
        ];
        let mut hot = vec![HotFrame {
            joint: 0,
            placement: FramePlacement::Joint,
        }];
        for t in &placements {
            hot.push(HotFrame {
                joint: 0,
                placement: FramePlacement::of(t),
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
        assert_eq!(kinds, [0, 2, 3, 3, 3, 4, 3, 3, 1]);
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
        assert_eq!(out[8], out[3]);
    }

    #[test]
    fn quarter_turns_are_found_and_only_they() {
        let quarter = |rpy: [f64; 3]| quarter_of(&Transform::from_xyz_rpy([0.1, 0.2, 0.3], rpy));
        let h = FRAC_PI_2;
        for (k, rpy) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
            .into_iter()
            .enumerate()
        {
            for (n, angle) in [h, PI, -h].into_iter().enumerate() {
                let code = quarter(rpy.map(|e| e * angle));
                assert_eq!(code, 1 + 3 * k as u8 + n as u8, "axis {k}, angle {angle}");
                // 3π/2 is −π/2, as a file may write it.
                if n == 2 {
                    assert_eq!(quarter(rpy.map(|e| e * 3.0 * h)), code);
                }
            }
        }
        // Not quarter turns: none, other angles, π/2 to 12 digits, two axes.
        #[allow(clippy::approx_constant)]
        let short = 1.57079632679;
        for rpy in [
            [0.0; 3],
            [0.7, 0.0, 0.0],
            [short, 0.0, 0.0],
            [h, 0.0, h],
            [0.0, -0.5, PI],
        ] {
            assert_eq!(quarter(rpy), 0, "{rpy:?}");
        }
    }

    #[test]
    fn quarter_turn_steps_give_the_full_products_bits() {
        let parent =
            M34::from_transform(&Transform::from_xyz_rpy([0.4, 0.1, -0.3], [0.2, 0.5, -1.0]));
        let h = FRAC_PI_2;
        for rpy in [
            [h, 0.0, 0.0],
            [-h, 0.0, 0.0],
            [PI, 0.0, 0.0],
            [0.0, h, 0.0],
            [0.0, 3.0 * h, 0.0],
            [0.0, PI, 0.0],
            [0.0, 0.0, h],
            [0.0, 0.0, -h],
            [0.0, 0.0, PI],
        ] {
            let c = Transform::from_xyz_rpy([0.0825, -0.316, 0.107], rpy);
            assert_ne!(quarter_of(&c), 0, "{rpy:?}");
            let m = M34::from_transform(&c);
            for kind in [Motion::RevoluteX, Motion::RevoluteY, Motion::RevoluteZ] {
                for (shape, a, b) in [
                    (Shape::Pre, m, M34::IDENTITY),
                    (Shape::Post, M34::IDENTITY, m),
                ] {
                    let j = HotJoint {
                        parent: 0,
                        kind,
                        shape,
                        index: 0,
                        scale: 1.0,
                        offset: 0.0,
                        a,
                        b,
                        a_axis: axis_of(&a.to_transform()),
                        b_axis: axis_of(&b.to_transform()),
                        a_quarter: quarter_of(&a.to_transform()),
                        b_quarter: quarter_of(&b.to_transform()),
                    };
                    for v in [0.37, -2.5, 0.0] {
                        let (sv, cv) = math::sin_cos(v);
                        let fast = step(&j, &parent, &[v], v, sv, cv);
                        let general = parent.mul(&local(&j, &[v], v, sv, cv));
                        // Zeros' signs aside, equal to the last bit.
                        assert_eq!(fast, general, "{rpy:?} {kind:?} {shape:?} {v}");
                    }
                }
            }
            // A frame on the joint: its pose times the placement.
            let mut out = [Transform::IDENTITY];
            let hot = [HotFrame {
                joint: 0,
                placement: FramePlacement::of(&c),
            }];
            frames(&hot, &[parent.to_transform()], &mut out);
            assert_eq!(out[0], parent.mul(&m).to_transform(), "{rpy:?}");
        }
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
                    a_quarter: quarter_of(&a.to_transform()),
                    b_quarter: 0,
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
