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

/// The directory of reference data named by the environment variable
/// `var` (written by `scripts/conformance`). Without it the test cannot
/// check anything: under CI (`CI` set to anything but `false` or `0`) that
/// is a failure, so that a passing CI run means the comparison ran;
/// elsewhere the test says how to run it and passes without checking.
pub fn conformance_dir(var: &str) -> Option<std::path::PathBuf> {
    if let Some(dir) = std::env::var_os(var) {
        return Some(std::path::PathBuf::from(dir));
    }
    let under_ci = std::env::var("CI").is_ok_and(|v| !matches!(v.as_str(), "" | "false" | "0"));
    assert!(
        !under_ci,
        "{var} is not set under CI: this comparison with Pinocchio would check nothing; \
         run it through scripts/conformance (cargo test --workspace skips it there)"
    );
    eprintln!(
        "{var} is not set: nothing compared; run scripts/conformance to compare with Pinocchio"
    );
    None
}
