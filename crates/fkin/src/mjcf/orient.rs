//! Numbers and orientations as MJCF writes them: `quat` (w x y z),
//! `axisangle`, `euler` (with `<compiler eulerseq>`), `xyaxes`, `zaxis`,
//! and `fromto` (a segment: its midpoint, z along it, pointing at `from`), in the angle unit of
//! `<compiler angle>`.

use crate::math::{self, Quaternion, Rotation, Transform, Vec3};

use super::xml::Attr;
use super::{ErrorKind, Raw};

/// The orientation attributes, in the order MuJoCo documents them.
pub const FORMS: [&str; 5] = ["quat", "axisangle", "xyaxes", "zaxis", "euler"];

/// `<compiler>` settings that change numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compiler {
    /// Angles (euler, axisangle, hinge range and ref) in degrees.
    pub degree: bool,
    /// Euler sequence: lowercase letters turn about the moving axes
    /// (intrinsic), uppercase about the fixed ones (extrinsic).
    pub eulerseq: [u8; 3],
    /// `limited="auto"` means: limited when a range is given.
    pub autolimits: bool,
}

impl Default for Compiler {
    fn default() -> Self {
        Compiler {
            degree: true,
            eulerseq: *b"xyz",
            autolimits: true,
        }
    }
}

impl Compiler {
    /// An angle in the file's unit, in radians.
    pub fn angle(&self, v: f64) -> f64 {
        if self.degree {
            v / 180.0 * std::f64::consts::PI
        } else {
            v
        }
    }
}

/// The numbers of an attribute, exactly `n` of them, all finite.
pub fn numbers(a: &Attr, n: usize) -> Result<Vec<f64>, Raw> {
    let v = all_numbers(a)?;
    if v.len() != n {
        return Err(Raw::new(
            a.loc,
            ErrorKind::Count {
                attr: a.name.clone(),
                expected: n,
                got: v.len(),
            },
        ));
    }
    Ok(v)
}

/// Every number of an attribute, all finite.
pub fn all_numbers(a: &Attr) -> Result<Vec<f64>, Raw> {
    a.value
        .split_ascii_whitespace()
        .map(|t| match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(Raw::new(
                // At the token (exact unless the value holds entity references).
                super::xml::Loc {
                    offset: a.loc.offset + (t.as_ptr() as usize - a.value.as_ptr() as usize),
                    ..a.loc
                },
                ErrorKind::BadNumber {
                    attr: a.name.clone(),
                    value: t.chars().take(40).collect(),
                },
            )),
        })
        .collect()
}

/// Three numbers.
pub fn vec3(a: &Attr) -> Result<Vec3, Raw> {
    let v = numbers(a, 3)?;
    Ok([v[0], v[1], v[2]])
}

fn unit(a: &Attr, v: Vec3) -> Result<Vec3, Raw> {
    math::direction(v).ok_or_else(|| Raw::new(a.loc, ErrorKind::ZeroLength(a.name.clone())))
}

/// The rotation of one orientation attribute (`a.name` one of [`FORMS`]).
pub fn rotation(a: &Attr, c: &Compiler) -> Result<Rotation, Raw> {
    match a.name.as_str() {
        "quat" => {
            let v = numbers(a, 4)?;
            let q = Quaternion {
                w: v[0],
                x: v[1],
                y: v[2],
                z: v[3],
            }
            .normalized()
            .ok_or_else(|| Raw::new(a.loc, ErrorKind::ZeroLength("quat".into())))?;
            Ok(q.to_rotation())
        }
        "axisangle" => {
            let v = numbers(a, 4)?;
            let axis = unit(a, [v[0], v[1], v[2]])?;
            Ok(axis_angle(axis, c.angle(v[3])).to_rotation())
        }
        "euler" => {
            let v = numbers(a, 3)?;
            let mut q = Quaternion::IDENTITY;
            for (k, &letter) in c.eulerseq.iter().enumerate() {
                let axis = match letter.to_ascii_lowercase() {
                    b'x' => [1.0, 0.0, 0.0],
                    b'y' => [0.0, 1.0, 0.0],
                    _ => [0.0, 0.0, 1.0],
                };
                let turn = axis_angle(axis, c.angle(v[k]));
                // Moving axes: the turn comes after; fixed axes: before.
                q = if letter.is_ascii_lowercase() {
                    q * turn
                } else {
                    turn * q
                };
            }
            Ok(q.to_rotation())
        }
        "xyaxes" => {
            let v = numbers(a, 6)?;
            let x = unit(a, [v[0], v[1], v[2]])?;
            let y = [v[3], v[4], v[5]];
            let y = math::sub(y, math::scale(x, math::dot(x, y)));
            let y = math::direction(y)
                .filter(|_| math::norm([v[3], v[4], v[5]]) > 0.0)
                .ok_or_else(|| Raw::new(a.loc, ErrorKind::ParallelAxes))?;
            let z = math::cross(x, y);
            Ok(Rotation([
                [x[0], y[0], z[0]],
                [x[1], y[1], z[1]],
                [x[2], y[2], z[2]],
            ]))
        }
        _ => {
            let z = unit(a, vec3(a)?)?;
            Ok(z_to(z))
        }
    }
}

/// `(cos θ/2, sin θ/2 · axis)`.
fn axis_angle(axis: Vec3, angle: f64) -> Quaternion {
    let (s, c) = (0.5 * angle).sin_cos();
    Quaternion {
        w: c,
        x: s * axis[0],
        y: s * axis[1],
        z: s * axis[2],
    }
}

/// The shortest rotation taking z onto the unit vector `z` (a half turn
/// about x for −z), as MuJoCo's `zaxis` and `fromto`.
pub fn z_to(z: Vec3) -> Rotation {
    let axis = math::cross([0.0, 0.0, 1.0], z);
    let s = math::norm(axis);
    let axis = if s < 1e-10 {
        [1.0, 0.0, 0.0]
    } else {
        math::scale(axis, 1.0 / s)
    };
    axis_angle(axis, s.atan2(z[2])).to_rotation()
}

/// A `fromto` segment as a frame: the midpoint, z along `from − to`
/// (MuJoCo's choice).
pub fn fromto(a: &Attr) -> Result<Transform, Raw> {
    let v = numbers(a, 6)?;
    let from = [v[0], v[1], v[2]];
    let to = [v[3], v[4], v[5]];
    let z = unit(a, math::sub(from, to))?;
    Ok(Transform::new(
        z_to(z),
        math::scale(math::add(from, to), 0.5),
    ))
}
