//! Helpers shared by the integration tests.

#![allow(dead_code)]

use fkin::Transform;

/// Asserts two transforms agree entry-wise within `tol`.
#[track_caller]
pub fn assert_close(a: &Transform, b: &Transform, tol: f64, what: &str) {
    let d = a.max_abs_diff(b);
    assert!(
        d <= tol,
        "{what}: transforms differ by {d:e} (> {tol:e})\n{a:?}\n{b:?}"
    );
}

/// Asserts a 3-vector agrees within `tol`.
#[track_caller]
pub fn assert_vec_close(a: [f64; 3], b: [f64; 3], tol: f64, what: &str) {
    for k in 0..3 {
        assert!((a[k] - b[k]).abs() <= tol, "{what}: {a:?} vs {b:?}");
    }
}
