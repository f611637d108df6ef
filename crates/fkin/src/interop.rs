//! Conversions to and from other math crates, each behind its own feature
//! (`nalgebra`, `glam`, `mint`), so that fkin never pins a user to a version
//! of a math crate. Plain `[[f64; 4]; 4]` (row-major) always works:
//! [`Transform::to_matrix`] and [`Transform::from_matrix`].

#[allow(unused_imports)]
use crate::math::{Quaternion, Rotation, Transform};

#[cfg(feature = "nalgebra")]
mod with_nalgebra {
    use super::*;
    use nalgebra as na;

    impl From<Transform> for na::Isometry3<f64> {
        fn from(t: Transform) -> Self {
            let q: na::UnitQuaternion<f64> = t.rotation.into();
            na::Isometry3::from_parts(na::Translation3::from(na::Vector3::from(t.translation)), q)
        }
    }
    impl From<na::Isometry3<f64>> for Transform {
        fn from(i: na::Isometry3<f64>) -> Self {
            let r: Rotation = i.rotation.into();
            Transform::new(r, i.translation.vector.into())
        }
    }
    impl From<Rotation> for na::Rotation3<f64> {
        fn from(r: Rotation) -> Self {
            let m = r.0;
            na::Rotation3::from_matrix_unchecked(na::Matrix3::new(
                m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
            ))
        }
    }
    impl From<na::Rotation3<f64>> for Rotation {
        fn from(r: na::Rotation3<f64>) -> Self {
            let m = r.matrix();
            Rotation(std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])))
        }
    }
    impl From<Rotation> for na::UnitQuaternion<f64> {
        fn from(r: Rotation) -> Self {
            let q = r.to_quaternion();
            na::UnitQuaternion::new_unchecked(na::Quaternion::new(q.w, q.x, q.y, q.z))
        }
    }
    impl From<na::UnitQuaternion<f64>> for Rotation {
        fn from(q: na::UnitQuaternion<f64>) -> Self {
            Quaternion {
                w: q.w,
                x: q.i,
                y: q.j,
                z: q.k,
            }
            .to_rotation()
        }
    }
    impl From<Transform> for na::Matrix4<f64> {
        fn from(t: Transform) -> Self {
            let m = t.to_matrix();
            na::Matrix4::from_fn(|i, j| m[i][j])
        }
    }
}

#[cfg(feature = "glam")]
mod with_glam {
    use super::*;

    impl From<Transform> for glam::DMat4 {
        fn from(t: Transform) -> Self {
            let m = t.to_matrix();
            // glam is column-major.
            glam::DMat4::from_cols_array_2d(&std::array::from_fn(|c| {
                std::array::from_fn(|r| m[r][c])
            }))
        }
    }
    impl From<glam::DQuat> for Rotation {
        fn from(q: glam::DQuat) -> Self {
            Quaternion {
                w: q.w,
                x: q.x,
                y: q.y,
                z: q.z,
            }
            .to_rotation()
        }
    }
    impl From<Rotation> for glam::DQuat {
        fn from(r: Rotation) -> Self {
            let q = r.to_quaternion();
            glam::DQuat::from_xyzw(q.x, q.y, q.z, q.w)
        }
    }
    impl From<Transform> for glam::DAffine3 {
        fn from(t: Transform) -> Self {
            glam::DAffine3::from_rotation_translation(t.rotation.into(), t.translation.into())
        }
    }
    impl From<glam::DAffine3> for Transform {
        fn from(a: glam::DAffine3) -> Self {
            let m = a.matrix3;
            Transform::new(
                Rotation(std::array::from_fn(|r| {
                    std::array::from_fn(|c| m.col(c)[r])
                })),
                a.translation.into(),
            )
        }
    }
}

#[cfg(feature = "mint")]
mod with_mint {
    use super::*;

    impl From<Transform> for mint::RowMatrix4<f64> {
        fn from(t: Transform) -> Self {
            t.to_matrix().into()
        }
    }
    impl From<Rotation> for mint::RowMatrix3<f64> {
        fn from(r: Rotation) -> Self {
            r.0.into()
        }
    }
    impl From<mint::RowMatrix3<f64>> for Rotation {
        fn from(m: mint::RowMatrix3<f64>) -> Self {
            Rotation(m.into())
        }
    }
    impl From<Quaternion> for mint::Quaternion<f64> {
        fn from(q: Quaternion) -> Self {
            mint::Quaternion {
                v: mint::Vector3 {
                    x: q.x,
                    y: q.y,
                    z: q.z,
                },
                s: q.w,
            }
        }
    }
    impl From<mint::Quaternion<f64>> for Quaternion {
        fn from(q: mint::Quaternion<f64>) -> Self {
            Quaternion {
                w: q.s,
                x: q.v.x,
                y: q.v.y,
                z: q.v.z,
            }
        }
    }
}

#[cfg(all(test, feature = "nalgebra", feature = "glam", feature = "mint"))]
mod tests {
    use super::*;

    #[test]
    fn conversions_round_trip() {
        let t = Transform::from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let iso: nalgebra::Isometry3<f64> = t.into();
        let back: Transform = iso.into();
        assert!(back.max_abs_diff(&t) < 1e-14);
        let p = iso * nalgebra::Point3::new(1.0, 2.0, 3.0);
        let q = t.transform_point([1.0, 2.0, 3.0]);
        assert!((p.x - q[0]).abs() < 1e-14 && (p.z - q[2]).abs() < 1e-14);
        let a: glam::DAffine3 = t.into();
        let back: Transform = a.into();
        assert!(back.max_abs_diff(&t) < 1e-14);
        let m4: glam::DMat4 = t.into();
        let g = m4.transform_point3(glam::DVec3::new(1.0, 2.0, 3.0));
        assert!((g.y - q[1]).abs() < 1e-14);
        let mq: mint::Quaternion<f64> = t.rotation.to_quaternion().into();
        let back: Quaternion = mq.into();
        assert!((back.to_rotation().0[0][1] - t.rotation.0[0][1]).abs() < 1e-14);
    }
}
