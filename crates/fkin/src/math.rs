//! Spatial math: rotations, quaternions, rigid transforms, twists, and the
//! exponential and logarithm maps of SO(3) and SE(3).
//!
//! Conventions, used everywhere in fkin:
//! - matrices are row-major (`m[row][col]`);
//! - a [`Transform`] named `a_from_b` maps coordinates in frame `b` to frame `a`;
//! - roll-pitch-yaw is URDF's: fixed axes X, then Y, then Z, so
//!   `R = Rz(yaw) · Ry(pitch) · Rx(roll)`;
//! - quaternions are `(w, x, y, z)` in the struct, written `x y z w` in joint
//!   configurations (as ROS and Pinocchio do);
//! - a [`Twist`] keeps `angular` and `linear` parts by name; where a flat
//!   6-vector is needed, [`Twist::to_wv`] gives Modern Robotics' `[ω; v]` and
//!   [`Twist::to_vw`] the `[v; ω]` order of Jacobian rows.

use std::f64::consts::PI;
use std::ops::Mul;

/// A 3-vector of `f64`.
pub type Vec3 = [f64; 3];

/// `a + b`.
#[inline]
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a − b`.
#[inline]
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `s · a`.
#[inline]
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Dot product.
#[inline]
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product `a × b`.
#[inline]
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euclidean norm.
#[inline]
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// `a / |a|`, or `None` when `a` is zero or not finite.
pub fn normalize(a: Vec3) -> Option<Vec3> {
    let n = norm(a);
    if n.is_finite() && n > 1e-12 {
        Some(scale(a, 1.0 / n))
    } else {
        None
    }
}

/// The unit vector along `a`, scaled first so that neither huge (1e308)
/// nor tiny (1e-300) components overflow or underflow; `None` only for the
/// zero vector or non-finite components.
pub fn direction(a: Vec3) -> Option<Vec3> {
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let m = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if m == 0.0 {
        return None;
    }
    let s = [a[0] / m, a[1] / m, a[2] / m];
    let n = norm(s);
    Some([s[0] / n, s[1] / n, s[2] / n])
}

/// The skew-symmetric matrix `[w]` with `[w] v = w × v` (so(3) hat).
pub fn hat(w: Vec3) -> [[f64; 3]; 3] {
    [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]]
}

/// The vector of a skew-symmetric matrix (so(3) vee); the inverse of [`hat`].
/// Only the skew part of `m` is read.
pub fn vee(m: &[[f64; 3]; 3]) -> Vec3 {
    [
        0.5 * (m[2][1] - m[1][2]),
        0.5 * (m[0][2] - m[2][0]),
        0.5 * (m[1][0] - m[0][1]),
    ]
}

/// `(sin x, cos x)`, several times faster than `f64::sin_cos`. Larger
/// arguments than |x| < 1e5, NaN and infinities go to the standard library.
///
/// Accuracy for |x| < 1e5, measured against `f64::sin_cos` (itself within
/// 1 ulp) at 400 000 random arguments and at every zero of sin and cos
/// (k·π/2) in that range:
/// - absolute error at most ε/2 (1.1e-16) everywhere;
/// - within 2 ulp wherever the result is at least 1e-9 in magnitude;
/// - near a zero of sin or cos (result below 1e-9) the argument reduction's
///   absolute error, below 2e-26 (it grows with |x|), remains: a tiny
///   result can be off by many of its own ulps (up to ~1e5 ulp at |x| ≈ 1e5),
///   though never by more than that absolute amount.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < SIN_COS_FAST_LIMIT) {
        return x.sin_cos();
    }
    sin_cos_reduced(x)
}

/// Below this magnitude [`sin_cos`] uses its own reduction and polynomials.
pub(crate) const SIN_COS_FAST_LIMIT: f64 = 1.0e5;

/// [`sin_cos`] for a constant angle of a description (an origin's roll,
/// pitch or yaw, a DH table's α or θ): an angle within 4 ε (8.9e-16 rad)
/// of a multiple of π/2 gets the exact 0 and ±1 of that multiple. Such an
/// angle is the multiple rounded to a double (`1.5707963267948966` is
/// π/2 to 17 digits), whose cosine would otherwise be 6.1e-17 instead of
/// 0; the exact entries keep zeros in the poses and let the loops skip
/// the products by 0 and 1. Any other angle gets [`sin_cos`] unchanged.
pub fn sin_cos_of_constant(x: f64) -> (f64, f64) {
    const TINY: f64 = 4.0 * f64::EPSILON;
    let (s, c) = sin_cos(x);
    if s.abs() <= TINY {
        (0.0, c.signum())
    } else if c.abs() <= TINY {
        (s.signum(), 0.0)
    } else {
        (s, c)
    }
}

/// `sin_cos` for each entry of `x`, into `s` and `c` (which must be at
/// least as long). Branch-free in the common case, so the loop vectorises.
#[inline(always)]
pub(crate) fn sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    // Four at a time, as arrays: the compiler turns each group into vector
    // code (the loop over the slices it left scalar), and a short tail is
    // padded to a whole group. Each lane is `sin_cos_reduced`, so the bits
    // are those of `sin_cos`.
    const W: usize = 4;
    let n = x.len().min(s.len()).min(c.len());
    let mut i = 0;
    while i < n {
        let m = (n - i).min(W);
        let xs: [f64; W] = std::array::from_fn(|l| if l < m { x[i + l] } else { 0.0 });
        let (mut sv, mut cv) = ([0.0; W], [0.0; W]);
        for l in 0..W {
            (sv[l], cv[l]) = sin_cos_reduced(xs[l]);
        }
        if m == W {
            s[i..i + W].copy_from_slice(&sv);
            c[i..i + W].copy_from_slice(&cv);
        } else {
            // Element by element: `copy_from_slice` of a length unknown at
            // compile time is a call to memcpy, a tenth of the whole FK.
            #[allow(clippy::manual_memcpy)]
            for l in 0..m {
                s[i + l] = sv[l];
                c[i + l] = cv[l];
            }
        }
        i += W;
    }
    if x.iter().any(|v| !(v.abs() < SIN_COS_FAST_LIMIT)) {
        exact_sin_cos_slice(x, s, c);
    }
}

/// The standard library's values for the entries with |x| ≥ 1e5 or not
/// finite; out of line, so that the compiler cannot speculate the calls
/// into the common path.
#[cold]
#[inline(never)]
fn exact_sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    for ((xi, si), ci) in x.iter().zip(s.iter_mut()).zip(c.iter_mut()) {
        if !(xi.abs() < SIN_COS_FAST_LIMIT) {
            (*si, *ci) = xi.sin_cos();
        }
    }
}

/// Constants of [`sin_cos`], shared with the batched lanes so that both
/// compute the same bits.
#[allow(clippy::excessive_precision)]
pub(crate) mod trig {
    /// π/2 in three parts (Cody–Waite reduction).
    pub(crate) const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
    pub(crate) const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
    pub(crate) const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
    /// 2/π.
    pub(crate) const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    /// 1.5·2⁵², rounds to the nearest integer.
    pub(crate) const SHIFT: f64 = 6_755_399_441_055_744.0;
    /// Minimax sine coefficients on [−π/4, π/4].
    pub(crate) const S1: f64 = -1.666_666_666_666_663_243_48e-01;
    pub(crate) const S2: f64 = 8.333_333_333_322_489_461_24e-03;
    pub(crate) const S3: f64 = -1.984_126_982_985_794_931_34e-04;
    pub(crate) const S4: f64 = 2.755_731_370_707_006_767_89e-06;
    pub(crate) const S5: f64 = -2.505_076_025_340_686_341_95e-08;
    pub(crate) const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    /// Minimax cosine coefficients on [−π/4, π/4].
    pub(crate) const C1: f64 = 4.166_666_666_666_660_190_37e-02;
    pub(crate) const C2: f64 = -1.388_888_888_887_410_957_49e-03;
    pub(crate) const C3: f64 = 2.480_158_728_947_672_941_78e-05;
    pub(crate) const C4: f64 = -2.755_731_435_139_066_330_35e-07;
    pub(crate) const C5: f64 = 2.087_572_321_298_174_827_90e-09;
    pub(crate) const C6: f64 = -1.135_964_755_778_819_482_65e-11;
}

/// Cody–Waite reduction by π/2 (three-part constant), polynomials on
/// [−π/4, π/4], and the quadrant chosen with bit masks: no branch, since
/// random angles would mispredict one half the time. Valid for |x| < 1e5.
#[inline(always)]
fn sin_cos_reduced(x: f64) -> (f64, f64) {
    use trig::{INV_PIO2, PIO2_1, PIO2_2, PIO2_3, SHIFT};
    // Round to nearest by adding 1.5·2⁵²: the low mantissa bits then hold
    // the integer n in two's complement (f64::round is a libm call on
    // baseline x86-64).
    let shifted = x * INV_PIO2 + SHIFT;
    let n = shifted - SHIFT;
    let k = shifted.to_bits();
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let (s, c) = kernel_sin_cos(r);
    // Quadrant n mod 4 → (s, c), (c, −s), (−s, −c), (−c, s).
    let swap = 0u64.wrapping_sub(k & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = (k & 2) << 62;
    let cos_sign = (k.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(sin_bits ^ sin_sign),
        f64::from_bits(cos_bits ^ cos_sign),
    )
}

/// Minimax polynomials for sin and cos on [−π/4, π/4].
#[inline(always)]
fn kernel_sin_cos(r: f64) -> (f64, f64) {
    use trig::{C1, C2, C3, C4, C5, C6, S1, S2, S3, S4, S5, S6};
    let z = r * r;
    let w = z * z;
    let ps = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let s = r + r * z * (S1 + z * ps);
    let pc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus_hz = 1.0 - hz;
    let c = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * pc);
    (s, c)
}

/// A 3×3 rotation matrix, row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation(pub [[f64; 3]; 3]);

impl Default for Rotation {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Rotation {
    /// The identity rotation.
    pub const IDENTITY: Rotation = Rotation([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);

    /// Rotation by `angle` radians about X.
    pub fn rot_x(angle: f64) -> Self {
        let (s, c) = sin_cos(angle);
        Rotation([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    }

    /// Rotation by `angle` radians about Y.
    pub fn rot_y(angle: f64) -> Self {
        let (s, c) = sin_cos(angle);
        Rotation([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    }

    /// Rotation by `angle` radians about Z.
    pub fn rot_z(angle: f64) -> Self {
        let (s, c) = sin_cos(angle);
        Rotation([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    }

    /// URDF roll-pitch-yaw: `Rz(yaw) · Ry(pitch) · Rx(roll)`. Angles
    /// within 4 ε of a multiple of π/2 are taken as that multiple
    /// ([`sin_cos_of_constant`]).
    pub fn from_rpy(roll: f64, pitch: f64, yaw: f64) -> Self {
        let (sr, cr) = sin_cos_of_constant(roll);
        let (sp, cp) = sin_cos_of_constant(pitch);
        let (sy, cy) = sin_cos_of_constant(yaw);
        Rotation([
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ])
    }

    /// Roll, pitch, yaw (URDF convention) with pitch in [−π/2, π/2]. At
    /// gimbal lock (|pitch| = π/2) roll is set to 0 and yaw carries the angle.
    pub fn to_rpy(&self) -> Vec3 {
        let m = &self.0;
        let sp = (-m[2][0]).clamp(-1.0, 1.0);
        if m[0][0] != 0.0 || m[1][0] != 0.0 {
            // Yaw first, then pitch and roll from Rz(−yaw)·R = Ry(p)·Rx(r):
            // near gimbal lock the yaw of two tiny entries is inexact, and
            // the roll taken after it makes up for it, so the angles still
            // give R back to rounding (atan2(m21, m22) alone lost 1e-9).
            let yaw = m[1][0].atan2(m[0][0]);
            let (sy, cy) = yaw.sin_cos();
            let pitch = (-m[2][0]).atan2(cy * m[0][0] + sy * m[1][0]);
            let roll = (sy * m[0][2] - cy * m[1][2]).atan2(cy * m[1][1] - sy * m[0][1]);
            [roll, pitch, yaw]
        } else {
            // Gimbal lock: only yaw − roll (pitch = +π/2) or yaw + roll is defined.
            let pitch = sp.signum() * PI / 2.0;
            let yaw = (-m[0][1]).atan2(m[1][1]);
            [0.0, pitch, yaw]
        }
    }

    /// Rotation by `angle` about the unit vector `axis` (Rodrigues' formula).
    /// `axis` must be unit length.
    pub fn from_axis_angle(axis: Vec3, angle: f64) -> Self {
        let (s, c) = sin_cos(angle);
        let v = 1.0 - c;
        let [x, y, z] = axis;
        Rotation([
            [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
            [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
            [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
        ])
    }

    /// `(unit axis, angle)` with angle in [0, π]; the axis is X for the identity.
    pub fn to_axis_angle(&self) -> (Vec3, f64) {
        let w = log_so3(self);
        let th = norm(w);
        if th < 1e-15 {
            ([1.0, 0.0, 0.0], 0.0)
        } else {
            (scale(w, 1.0 / th), th)
        }
    }

    /// The transpose, which is the inverse of a rotation.
    #[inline]
    pub fn transpose(&self) -> Self {
        let m = &self.0;
        Rotation([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }

    /// `R · v`.
    #[inline]
    pub fn apply(&self, v: Vec3) -> Vec3 {
        let m = &self.0;
        [
            m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
        ]
    }

    /// Column `j` of the matrix (the image of basis vector `j`).
    #[inline]
    pub fn column(&self, j: usize) -> Option<Vec3> {
        (j < 3).then(|| self.columns()[j])
    }

    /// The three columns (the images of x, y and z).
    pub fn columns(&self) -> [Vec3; 3] {
        let m = &self.0;
        [
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ]
    }

    /// The largest entry of `|RᵀR − I|`: 0 for an exact rotation.
    pub fn orthonormality_error(&self) -> f64 {
        let p = self.transpose() * *self;
        let mut e: f64 = 0.0;
        for (i, row) in p.0.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let target = if i == j { 1.0 } else { 0.0 };
                e = e.max((v - target).abs());
            }
        }
        e
    }

    /// The determinant.
    pub fn determinant(&self) -> f64 {
        let m = &self.0;
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }

    /// The unit quaternion of this rotation, with `w ≥ 0`.
    pub fn to_quaternion(&self) -> Quaternion {
        let m = &self.0;
        let tr = m[0][0] + m[1][1] + m[2][2];
        // Shepperd: divide by the largest of the four candidate components.
        let q = if tr > m[0][0] && tr > m[1][1] && tr > m[2][2] {
            let s = (1.0 + tr).sqrt() * 2.0;
            Quaternion {
                w: 0.25 * s,
                x: (m[2][1] - m[1][2]) / s,
                y: (m[0][2] - m[2][0]) / s,
                z: (m[1][0] - m[0][1]) / s,
            }
        } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
            let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
            Quaternion {
                w: (m[2][1] - m[1][2]) / s,
                x: 0.25 * s,
                y: (m[0][1] + m[1][0]) / s,
                z: (m[0][2] + m[2][0]) / s,
            }
        } else if m[1][1] > m[2][2] {
            let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
            Quaternion {
                w: (m[0][2] - m[2][0]) / s,
                x: (m[0][1] + m[1][0]) / s,
                y: 0.25 * s,
                z: (m[1][2] + m[2][1]) / s,
            }
        } else {
            let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
            Quaternion {
                w: (m[1][0] - m[0][1]) / s,
                x: (m[0][2] + m[2][0]) / s,
                y: (m[1][2] + m[2][1]) / s,
                z: 0.25 * s,
            }
        };
        let q = q.normalized().unwrap_or(Quaternion::IDENTITY);
        if q.w < 0.0 {
            Quaternion {
                w: -q.w,
                x: -q.x,
                y: -q.y,
                z: -q.z,
            }
        } else {
            q
        }
    }
}

impl Mul for Rotation {
    type Output = Rotation;
    #[inline]
    fn mul(self, b: Rotation) -> Rotation {
        let a = &self.0;
        let b = &b.0;
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for (j, rij) in r[i].iter_mut().enumerate() {
                *rij = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
            }
        }
        Rotation(r)
    }
}

/// A quaternion `w + xi + yj + zk`; rotations use unit quaternions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion {
    /// Scalar part.
    pub w: f64,
    /// i component.
    pub x: f64,
    /// j component.
    pub y: f64,
    /// k component.
    pub z: f64,
}

impl Quaternion {
    /// The identity rotation.
    pub const IDENTITY: Quaternion = Quaternion {
        w: 1.0,
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    /// The quaternion scaled to unit length, or `None` when its norm is zero
    /// or not finite.
    pub fn normalized(&self) -> Option<Quaternion> {
        // Scale by the largest component first: 1e200 components would
        // overflow the sum of squares, 1e-200 ones underflow it.
        let m = self.max_abs();
        if !(m > 0.0) || !m.is_finite() {
            return None;
        }
        let (w, x, y, z) = (self.w / m, self.x / m, self.y / m, self.z / m);
        let n = (w * w + x * x + y * y + z * z).sqrt();
        Some(Quaternion {
            w: w / n,
            x: x / n,
            y: y / n,
            z: z / n,
        })
    }

    /// The Euclidean norm, without overflow or underflow (scaled by the
    /// largest component); NaN when a component is.
    pub fn norm(&self) -> f64 {
        let m = self.max_abs();
        if !(m > 0.0) || !m.is_finite() {
            return m;
        }
        let (w, x, y, z) = (self.w / m, self.x / m, self.y / m, self.z / m);
        m * (w * w + x * x + y * y + z * z).sqrt()
    }

    fn max_abs(&self) -> f64 {
        let c = [self.w, self.x, self.y, self.z];
        if c.iter().any(|v| v.is_nan()) {
            return f64::NAN;
        }
        c.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    }

    /// The rotation matrix of this quaternion, which must be unit length.
    pub fn to_rotation(&self) -> Rotation {
        let Quaternion { w, x, y, z } = *self;
        Rotation([
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ])
    }

    /// The conjugate (the inverse of a unit quaternion).
    pub fn conjugate(&self) -> Quaternion {
        Quaternion {
            w: self.w,
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}

impl Mul for Quaternion {
    type Output = Quaternion;
    fn mul(self, b: Quaternion) -> Quaternion {
        let a = self;
        Quaternion {
            w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        }
    }
}

/// A rigid transform: `p ↦ rotation · p + translation`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Transform {
    /// The rotation part.
    pub rotation: Rotation,
    /// The translation part, in metres.
    pub translation: Vec3,
}

/// Why a 4×4 matrix is not a rigid transform.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TransformError {
    /// An entry is NaN or infinite.
    #[error("the matrix has a non-finite entry")]
    NotFinite,
    /// The last row is not `0 0 0 1`.
    #[error("the last row must be 0 0 0 1")]
    BadLastRow,
    /// The rotation block is not orthonormal with determinant +1.
    #[error(
        "the rotation block is not a rotation (|RᵀR − I| = {error:.2e}, det = {determinant:.6})"
    )]
    NotRotation {
        /// Largest entry of `|RᵀR − I|`.
        error: f64,
        /// Determinant of the block.
        determinant: f64,
    },
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform {
        rotation: Rotation::IDENTITY,
        translation: [0.0, 0.0, 0.0],
    };

    /// A transform from a rotation and a translation.
    pub fn new(rotation: Rotation, translation: Vec3) -> Self {
        Transform {
            rotation,
            translation,
        }
    }

    /// A pure translation.
    pub fn from_translation(t: Vec3) -> Self {
        Transform {
            rotation: Rotation::IDENTITY,
            translation: t,
        }
    }

    /// A pure rotation.
    pub fn from_rotation(r: Rotation) -> Self {
        Transform {
            rotation: r,
            translation: [0.0; 3],
        }
    }

    /// URDF `<origin xyz rpy>`: translate by `xyz`, rotate by roll-pitch-yaw.
    pub fn from_xyz_rpy(xyz: Vec3, rpy: Vec3) -> Self {
        Transform {
            rotation: Rotation::from_rpy(rpy[0], rpy[1], rpy[2]),
            translation: xyz,
        }
    }

    /// Rotation about X.
    pub fn rot_x(a: f64) -> Self {
        Self::from_rotation(Rotation::rot_x(a))
    }
    /// Rotation about Y.
    pub fn rot_y(a: f64) -> Self {
        Self::from_rotation(Rotation::rot_y(a))
    }
    /// Rotation about Z.
    pub fn rot_z(a: f64) -> Self {
        Self::from_rotation(Rotation::rot_z(a))
    }
    /// Translation along X.
    pub fn trans_x(d: f64) -> Self {
        Self::from_translation([d, 0.0, 0.0])
    }
    /// Translation along Y.
    pub fn trans_y(d: f64) -> Self {
        Self::from_translation([0.0, d, 0.0])
    }
    /// Translation along Z.
    pub fn trans_z(d: f64) -> Self {
        Self::from_translation([0.0, 0.0, d])
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        let t = rt.apply(self.translation);
        Transform {
            rotation: rt,
            translation: [-t[0], -t[1], -t[2]],
        }
    }

    /// Maps a point: `R p + t`.
    #[inline]
    pub fn transform_point(&self, p: Vec3) -> Vec3 {
        add(self.rotation.apply(p), self.translation)
    }

    /// Maps a direction: `R v`.
    #[inline]
    pub fn transform_vector(&self, v: Vec3) -> Vec3 {
        self.rotation.apply(v)
    }

    /// The homogeneous 4×4 matrix, row-major.
    pub fn to_matrix(&self) -> [[f64; 4]; 4] {
        let r = &self.rotation.0;
        let t = &self.translation;
        [
            [r[0][0], r[0][1], r[0][2], t[0]],
            [r[1][0], r[1][1], r[1][2], t[1]],
            [r[2][0], r[2][1], r[2][2], t[2]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }

    /// A transform from a homogeneous 4×4 matrix (row-major), checked to be
    /// rigid within `1e-6`.
    ///
    /// # Errors
    /// [`TransformError`] when an entry is not finite, the last row is not
    /// `0 0 0 1`, or the rotation block is not a proper rotation.
    pub fn from_matrix(m: &[[f64; 4]; 4]) -> Result<Self, TransformError> {
        if m.iter().flatten().any(|v| !v.is_finite()) {
            return Err(TransformError::NotFinite);
        }
        if m[3] != [0.0, 0.0, 0.0, 1.0] {
            return Err(TransformError::BadLastRow);
        }
        let r = Rotation([
            [m[0][0], m[0][1], m[0][2]],
            [m[1][0], m[1][1], m[1][2]],
            [m[2][0], m[2][1], m[2][2]],
        ]);
        let error = r.orthonormality_error();
        let determinant = r.determinant();
        if error > 1e-6 || determinant < 0.0 {
            return Err(TransformError::NotRotation { error, determinant });
        }
        Ok(Transform {
            rotation: r,
            translation: [m[0][3], m[1][3], m[2][3]],
        })
    }

    /// The largest absolute difference between the matrices of two transforms.
    pub fn max_abs_diff(&self, other: &Transform) -> f64 {
        let a = self.to_matrix();
        let b = other.to_matrix();
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// Whether every entry is within `1e-12` of the identity.
    pub fn is_identity(&self) -> bool {
        self.max_abs_diff(&Transform::IDENTITY) < 1e-12
    }

    /// The 6×6 adjoint matrix acting on twists in `[ω; v]` order
    /// (Modern Robotics' convention): `[[R, 0], [[p]R, R]]`.
    pub fn adjoint(&self) -> [[f64; 6]; 6] {
        let r = &self.rotation.0;
        let pr = (Rotation(hat(self.translation)) * self.rotation).0;
        let mut a = [[0.0; 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = r[i][j];
                a[i + 3][j + 3] = r[i][j];
                a[i + 3][j] = pr[i][j];
            }
        }
        a
    }

    /// The twist `Ad_T · V`: the same motion expressed in the frame this
    /// transform maps into.
    pub fn act_twist(&self, v: &Twist) -> Twist {
        let w = self.rotation.apply(v.angular);
        let lin = add(self.rotation.apply(v.linear), cross(self.translation, w));
        Twist {
            angular: w,
            linear: lin,
        }
    }
}

impl Mul for Transform {
    type Output = Transform;
    #[inline(always)]
    fn mul(self, b: Transform) -> Transform {
        let a = &self.rotation.0;
        let bt = b.translation;
        Transform {
            rotation: self.rotation * b.rotation,
            translation: [
                a[0][0] * bt[0] + a[0][1] * bt[1] + a[0][2] * bt[2] + self.translation[0],
                a[1][0] * bt[0] + a[1][1] * bt[1] + a[1][2] * bt[2] + self.translation[1],
                a[2][0] * bt[0] + a[2][1] * bt[1] + a[2][2] * bt[2] + self.translation[2],
            ],
        }
    }
}

impl Mul for &Transform {
    type Output = Transform;
    #[inline(always)]
    fn mul(self, b: &Transform) -> Transform {
        *self * *b
    }
}

/// A twist (spatial velocity) or screw: angular and linear parts by name.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Twist {
    /// Angular part ω (rad/s, or the unit rotation axis of a screw).
    pub angular: Vec3,
    /// Linear part v (m/s).
    pub linear: Vec3,
}

impl Twist {
    /// A twist from `(ω, v)`.
    pub fn new(angular: Vec3, linear: Vec3) -> Self {
        Twist { angular, linear }
    }

    /// `[ω; v]`, Modern Robotics' order.
    pub fn to_wv(&self) -> [f64; 6] {
        let (w, v) = (self.angular, self.linear);
        [w[0], w[1], w[2], v[0], v[1], v[2]]
    }

    /// `[v; ω]`, the `[linear; angular]` order of fkin's Jacobian rows.
    pub fn to_vw(&self) -> [f64; 6] {
        let (w, v) = (self.angular, self.linear);
        [v[0], v[1], v[2], w[0], w[1], w[2]]
    }

    /// A twist from Modern Robotics' `[ω; v]`.
    pub fn from_wv(s: [f64; 6]) -> Self {
        Twist {
            angular: [s[0], s[1], s[2]],
            linear: [s[3], s[4], s[5]],
        }
    }

    /// `θ · self`.
    pub fn scaled(&self, theta: f64) -> Self {
        Twist {
            angular: scale(self.angular, theta),
            linear: scale(self.linear, theta),
        }
    }

    /// The se(3) matrix `[[ [ω], v ], [0, 0]]`.
    pub fn hat(&self) -> [[f64; 4]; 4] {
        let w = hat(self.angular);
        let v = self.linear;
        [
            [w[0][0], w[0][1], w[0][2], v[0]],
            [w[1][0], w[1][1], w[1][2], v[1]],
            [w[2][0], w[2][1], w[2][2], v[2]],
            [0.0, 0.0, 0.0, 0.0],
        ]
    }

    /// The twist of an se(3) matrix (inverse of [`Twist::hat`]).
    pub fn vee(m: &[[f64; 4]; 4]) -> Self {
        let w = vee(&[
            [m[0][0], m[0][1], m[0][2]],
            [m[1][0], m[1][1], m[1][2]],
            [m[2][0], m[2][1], m[2][2]],
        ]);
        Twist {
            angular: w,
            linear: [m[0][3], m[1][3], m[2][3]],
        }
    }
}

/// The SO(3) exponential of the rotation vector `w = θ · axis` (Rodrigues).
pub fn exp_so3(w: Vec3) -> Rotation {
    let th2 = dot(w, w);
    let th = th2.sqrt();
    // a = sin θ / θ, b = (1 − cos θ) / θ², by Taylor series near 0.
    let (a, b) = if th < 1e-4 {
        (1.0 - th2 / 6.0, 0.5 - th2 / 24.0)
    } else {
        let (s, c) = sin_cos(th);
        (s / th, (1.0 - c) / th2)
    };
    let k = hat(w);
    let k2 = (Rotation(k) * Rotation(k)).0;
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = if i == j { 1.0 } else { 0.0 } + a * k[i][j] + b * k2[i][j];
        }
    }
    Rotation(r)
}

/// The SO(3) logarithm: the rotation vector `θ · axis` with θ in [0, π].
/// Accurate near θ = 0 and θ = π.
pub fn log_so3(r: &Rotation) -> Vec3 {
    let m = &r.0;
    let tr = m[0][0] + m[1][1] + m[2][2];
    let cos_t = ((tr - 1.0) * 0.5).clamp(-1.0, 1.0);
    let skew = vee(m); // = sin θ · axis
    let sin_t = norm(skew);
    let th = sin_t.atan2(cos_t);
    if th < 1e-6 {
        // θ / sin θ ≈ 1 + θ²/6
        return scale(skew, 1.0 + th * th / 6.0);
    }
    if th < PI - 1e-3 {
        return scale(skew, th / sin_t);
    }
    // Near π the skew part vanishes: read the axis from the symmetric part,
    // B = (R + Rᵀ)/2 − cos θ·I = (1 − cos θ) axis axisᵀ.
    let b = |i: usize, j: usize| 0.5 * (m[i][j] + m[j][i]) - if i == j { cos_t } else { 0.0 };
    let k = (0..3)
        .max_by(|&i, &j| b(i, i).total_cmp(&b(j, j)))
        .unwrap_or(0);
    let col = [b(0, k), b(1, k), b(2, k)];
    let mut axis = normalize(col).unwrap_or([1.0, 0.0, 0.0]);
    // Orient the axis to agree with the (small) skew part: sin θ > 0.
    if dot(axis, skew) < 0.0 {
        axis = scale(axis, -1.0);
    }
    scale(axis, th)
}

/// The SE(3) exponential of the twist `ξ` (already scaled by θ).
pub fn exp_se3(xi: &Twist) -> Transform {
    let w = xi.angular;
    let th2 = dot(w, w);
    let th = th2.sqrt();
    let rot = exp_so3(w);
    // V = I + b [w] + c [w]², b = (1 − cos θ)/θ², c = (θ − sin θ)/θ³.
    let (b, c) = if th < 1e-4 {
        (0.5 - th2 / 24.0, 1.0 / 6.0 - th2 / 120.0)
    } else {
        let (s, co) = sin_cos(th);
        ((1.0 - co) / th2, (th - s) / (th2 * th))
    };
    let v = xi.linear;
    let wv = cross(w, v);
    let wwv = cross(w, wv);
    let t = add(v, add(scale(wv, b), scale(wwv, c)));
    Transform {
        rotation: rot,
        translation: t,
    }
}

/// The SE(3) logarithm: the twist `ξ` with `exp_se3(ξ) = t`, rotation angle in [0, π].
pub fn log_se3(t: &Transform) -> Twist {
    let w = log_so3(&t.rotation);
    let th2 = dot(w, w);
    let th = th2.sqrt();
    // V⁻¹ = I − ½[w] + k [w]², k = (1 − (θ/2) cot(θ/2)) / θ².
    let k = if th < 1e-4 {
        1.0 / 12.0 + th2 / 720.0
    } else {
        let half = 0.5 * th;
        (1.0 - half * half.cos() / half.sin()) / th2
    };
    let p = t.translation;
    let wp = cross(w, p);
    let wwp = cross(w, wp);
    let v = add(sub(p, scale(wp, 0.5)), scale(wwp, k));
    Twist {
        angular: w,
        linear: v,
    }
}

/// Whether every value is finite, in one pass the compiler vectorises:
/// `x · 0` is 0 for finite `x` and NaN otherwise (a search by row that
/// stops at the first bad value branches on every coordinate).
pub(crate) fn all_finite(xs: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let mut it = xs.chunks_exact(8);
    for c in &mut it {
        for k in 0..8 {
            acc[k] += c[k] * 0.0;
        }
    }
    let tail: f64 = it.remainder().iter().map(|x| x * 0.0).sum();
    acc.iter().sum::<f64>() + tail == 0.0
}

/// `v` as written for people: plain, or with an exponent when it is
/// very large or small (1e308, not 309 digits).
pub fn short_number(v: f64) -> String {
    if v != 0.0 && !(1e-5..1e16).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rand_seq(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect()
    }

    #[test]
    // The short spellings of π/2 and π are the point of the test.
    #[allow(clippy::approx_constant)]
    fn constant_angles_at_multiples_of_a_quarter_turn_are_exact() {
        use std::f64::consts::{FRAC_PI_2, PI};
        // As files write them: the double nearest each multiple, and the
        // neighbours of that double.
        for (x, want) in [
            (0.0, (0.0, 1.0)),
            (FRAC_PI_2, (1.0, 0.0)),
            (-FRAC_PI_2, (-1.0, 0.0)),
            (PI, (0.0, -1.0)),
            (-PI, (0.0, -1.0)),
            (4.71238898038469, (-1.0, 0.0)),
            (-4.71238898038469, (1.0, 0.0)),
            (2.0 * PI, (0.0, 1.0)),
            (f64::from_bits(FRAC_PI_2.to_bits() + 1), (1.0, 0.0)),
            (f64::from_bits(PI.to_bits() - 1), (0.0, -1.0)),
        ] {
            assert_eq!(sin_cos_of_constant(x), want, "{x}");
        }
        // Anything farther off is left alone: π/2 to 12 digits (a common
        // spelling, 4.9e-12 short) and ordinary angles.
        for x in [1.57079632679, 3.14159265359, 1e-9, 0.3, -2.0, 1e4] {
            assert_eq!(sin_cos_of_constant(x), sin_cos(x), "{x}");
        }
        // Roll-pitch-yaw built from them holds exact zeros and ones.
        let r = Rotation::from_rpy(FRAC_PI_2, 0.0, -FRAC_PI_2);
        assert!(
            r.0.iter().flatten().all(|&e| e == 0.0 || e.abs() == 1.0),
            "{r:?}"
        );
    }

    #[test]
    fn sin_cos_matches_std_and_the_slice_form_matches_sin_cos() {
        let mut worst: f64 = 0.0;
        for (i, u) in rand_seq(200_000, 7).into_iter().enumerate() {
            let x = u * if i % 2 == 0 { 10.0 } else { 2.0e4 };
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst <= 4.0 * f64::EPSILON, "worst {worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan());
        let big = 1.0e7;
        assert_eq!(sin_cos(big), big.sin_cos());
        let xs = [0.3, -2.0, 1.0e6, f64::NAN, -1.0e4, 7.0];
        let (mut s, mut c) = ([0.0; 6], [0.0; 6]);
        sin_cos_slice(&xs, &mut s, &mut c);
        for i in 0..6 {
            let (s1, c1) = sin_cos(xs[i]);
            assert!(
                s[i].to_bits() == s1.to_bits() && c[i].to_bits() == c1.to_bits(),
                "{}",
                xs[i]
            );
        }
    }

    /// The bounds stated in `sin_cos`'s documentation, against the standard
    /// library (within 1 ulp of the true values): random arguments over the
    /// whole fast range, and every zero of sin and cos there (k·π/2 and its
    /// neighbour), where relative error is largest.
    #[test]
    fn sin_cos_error_bounds_as_documented() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let mut xs: Vec<f64> = rand_seq(400_000, 12345)
            .into_iter()
            .map(|u| u * 0.999_99e5)
            .collect();
        for k in -63_000i64..63_000 {
            let z = k as f64 * std::f64::consts::FRAC_PI_2;
            xs.push(z);
            xs.push(f64::from_bits(z.to_bits() + 1));
        }
        let (mut absolute, mut near_zero, mut relative): (f64, f64, u64) = (0.0, 0.0, 0);
        let mut worst_ulps_anywhere = 0;
        for x in xs.into_iter().filter(|x| x.abs() < SIN_COS_FAST_LIMIT) {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            for (v, v0) in [(s, s0), (c, c0)] {
                absolute = absolute.max((v - v0).abs());
                worst_ulps_anywhere = worst_ulps_anywhere.max(ulps(v, v0));
                if v0.abs() >= 1e-9 {
                    relative = relative.max(ulps(v, v0));
                } else {
                    near_zero = near_zero.max((v - v0).abs());
                }
            }
        }
        assert!(absolute <= f64::EPSILON / 2.0, "absolute {absolute:e}");
        assert!(relative <= 2, "{relative} ulp away from the zeros");
        assert!(near_zero < 2e-26, "near the zeros {near_zero:e}");
        // Why the documentation states an absolute bound near the zeros:
        // there the error is far more than a few ulps of the tiny result.
        assert!(worst_ulps_anywhere > 1000, "{worst_ulps_anywhere}");
    }

    #[test]
    fn rpy_round_trip_and_convention() {
        let r = Rotation::from_rpy(0.3, -0.2, 1.1);
        let e = Rotation::rot_z(1.1) * Rotation::rot_y(-0.2) * Rotation::rot_x(0.3);
        assert!(Transform::from_rotation(r).max_abs_diff(&Transform::from_rotation(e)) < 1e-15);
        let [a, b, c] = r.to_rpy();
        assert!((a - 0.3).abs() < 1e-12 && (b + 0.2).abs() < 1e-12 && (c - 1.1).abs() < 1e-12);
        // Gimbal lock still reproduces the rotation.
        let g = Rotation::from_rpy(0.4, PI / 2.0, 0.9);
        let [a, b, c] = g.to_rpy();
        let back = Rotation::from_rpy(a, b, c);
        assert!(Transform::from_rotation(g).max_abs_diff(&Transform::from_rotation(back)) < 1e-9);
        // Near gimbal lock the angles still give the rotation back to
        // rounding, and a pitch of 1.57079632679 (UR's files) stays that,
        // not π/2.
        #[allow(clippy::approx_constant)]
        let near = [PI / 2.0 - 1e-8, 1.57079632679, -PI / 2.0 + 1e-12, 1.0];
        for pitch in near {
            let r = Rotation::from_rpy(0.3, pitch, -0.2);
            let [a, b, c] = r.to_rpy();
            let back = Rotation::from_rpy(a, b, c);
            let d = Transform::from_rotation(r).max_abs_diff(&Transform::from_rotation(back));
            assert!(d < 1e-15, "pitch {pitch}: {d:e}");
            assert!((b - pitch).abs() < 1e-15, "pitch {pitch} read as {b}");
        }
    }

    #[test]
    fn quaternion_round_trip() {
        let v = rand_seq(400, 3);
        for c in v.chunks(4) {
            let q = Quaternion {
                w: c[0],
                x: c[1],
                y: c[2],
                z: c[3],
            }
            .normalized()
            .unwrap();
            let r = q.to_rotation();
            let q2 = r.to_quaternion();
            let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
            assert!((q2.w - sign * q.w).abs() < 1e-12);
            assert!((q2.x - sign * q.x).abs() < 1e-12);
            assert!(r.orthonormality_error() < 1e-14);
        }
        let q = Quaternion {
            w: 0.0,
            x: 0.0,
            y: 0.0,
            z: 0.0,
        };
        assert!(q.normalized().is_none());
    }

    #[test]
    fn exp_log_so3_round_trip_including_edges() {
        let mut cases: Vec<Vec3> = vec![
            [0.0, 0.0, 0.0],
            [1e-9, -2e-9, 3e-10],
            [1e-5, 0.0, 0.0],
            [0.0, PI, 0.0],
            [PI - 1e-9, 0.0, 0.0],
            scale(normalize([1.0, 2.0, -0.5]).unwrap(), PI),
            scale(normalize([1.0, 2.0, -0.5]).unwrap(), PI - 1e-7),
            scale(normalize([-0.3, 0.1, 0.9]).unwrap(), PI - 2e-3),
        ];
        for c in rand_seq(300, 11).chunks(3) {
            cases.push(scale([c[0], c[1], c[2]], 1.8));
        }
        for w in cases {
            let r = exp_so3(w);
            assert!(r.orthonormality_error() < 1e-14);
            let w2 = log_so3(&r);
            let r2 = exp_so3(w2);
            let d = Transform::from_rotation(r).max_abs_diff(&Transform::from_rotation(r2));
            assert!(d < 1e-12, "w {w:?} → {w2:?}: {d:e}");
            if norm(w) < PI - 1e-6 {
                assert!(norm(sub(w, w2)) < 1e-9, "w {w:?} → {w2:?}");
            }
        }
    }

    #[test]
    fn exp_so3_is_rodrigues_axis_angle() {
        let axis = normalize([0.2, -0.7, 0.4]).unwrap();
        let a = exp_so3(scale(axis, 0.77));
        let b = Rotation::from_axis_angle(axis, 0.77);
        assert!(Transform::from_rotation(a).max_abs_diff(&Transform::from_rotation(b)) < 1e-15);
        let (ax, th) = b.to_axis_angle();
        assert!((th - 0.77).abs() < 1e-12 && norm(sub(ax, axis)) < 1e-12);
    }

    #[test]
    fn exp_log_se3_round_trip() {
        let v = rand_seq(600, 5);
        for c in v.chunks(6) {
            let xi = Twist::new([c[0] * 2.0, c[1] * 2.0, c[2] * 2.0], [c[3], c[4], c[5]]);
            let t = exp_se3(&xi);
            let xi2 = log_se3(&t);
            let t2 = exp_se3(&xi2);
            assert!(t.max_abs_diff(&t2) < 1e-12);
        }
        // Pure translation and tiny rotation.
        let t = Transform::from_translation([1.0, 2.0, 3.0]);
        let xi = log_se3(&t);
        assert!(norm(sub(xi.linear, [1.0, 2.0, 3.0])) < 1e-15);
        let t = Transform::new(exp_so3([0.0, 0.0, PI]), [0.5, -0.1, 0.2]);
        assert!(exp_se3(&log_se3(&t)).max_abs_diff(&t) < 1e-12);
    }

    #[test]
    fn hat_vee_and_adjoint() {
        let w = [0.3, -1.2, 2.0];
        assert_eq!(vee(&hat(w)), w);
        let tw = Twist::new([0.1, 0.2, 0.3], [1.0, -1.0, 0.5]);
        assert_eq!(Twist::vee(&tw.hat()), tw);
        let t = Transform::from_xyz_rpy([0.4, 0.1, -0.3], [0.2, 0.5, -1.0]);
        let ad = t.adjoint();
        let s = tw.to_wv();
        let mut y = [0.0; 6];
        for i in 0..6 {
            y[i] = (0..6).map(|j| ad[i][j] * s[j]).sum();
        }
        let z = t.act_twist(&tw).to_wv();
        for i in 0..6 {
            assert!((y[i] - z[i]).abs() < 1e-14);
        }
        // T exp(ξ) T⁻¹ = exp(Ad_T ξ)
        let lhs = t * exp_se3(&tw) * t.inverse();
        let rhs = exp_se3(&t.act_twist(&tw));
        assert!(lhs.max_abs_diff(&rhs) < 1e-12);
    }

    #[test]
    fn a_bad_value_is_found_in_every_position() {
        for n in [1, 7, 8, 9, 24, 31] {
            assert!(all_finite(&vec![1e308; n]));
            for at in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut xs = vec![-2.5; n];
                    xs[at] = bad;
                    assert!(!all_finite(&xs), "{n} values, {bad} at {at}");
                }
            }
        }
    }

    #[test]
    fn from_matrix_rejects_non_rigid() {
        let mut m = Transform::rot_z(0.3).to_matrix();
        assert!(Transform::from_matrix(&m).is_ok());
        m[0][0] = 2.0;
        assert!(matches!(
            Transform::from_matrix(&m),
            Err(TransformError::NotRotation { .. })
        ));
        let mut m = Transform::IDENTITY.to_matrix();
        m[3][0] = 1.0;
        assert_eq!(Transform::from_matrix(&m), Err(TransformError::BadLastRow));
        let mut m = Transform::IDENTITY.to_matrix();
        m[1][3] = f64::NAN;
        assert_eq!(Transform::from_matrix(&m), Err(TransformError::NotFinite));
    }
}
