//! Helpers shared by the integration tests.

#![allow(dead_code)]

use fkin::random::SplitMix64;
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

/// A random mutation of `input` for the fuzz tests: 1 to `rounds` edits,
/// each a changed or inserted byte, a deleted run (≤ 64 bytes), one of
/// `tokens` inserted, a duplicated run (≤ `chunk` bytes: repeated
/// elements, duplicate names), a truncation, or a digit swapped for
/// another digit or a sign.
pub fn mutate(
    rng: &mut SplitMix64,
    input: &[u8],
    tokens: &[&str],
    rounds: u64,
    chunk: u64,
) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.next_u64() % rounds {
        let at = (rng.next_u64() as usize) % v.len().max(1);
        match rng.next_u64() % 7 {
            0 if !v.is_empty() => {
                let k = at.min(v.len() - 1);
                v[k] = rng.next_u64() as u8;
            }
            1 => v.insert(at.min(v.len()), rng.next_u64() as u8),
            2 if !v.is_empty() => {
                let end = (at + (rng.next_u64() % 64) as usize).min(v.len());
                v.drain(at.min(end)..end);
            }
            3 => {
                let t = tokens[(rng.next_u64() as usize) % tokens.len()];
                let at = at.min(v.len());
                v.splice(at..at, t.bytes());
            }
            4 if !v.is_empty() => {
                let end = (at + (rng.next_u64() % chunk) as usize).min(v.len());
                let run: Vec<u8> = v[at.min(end)..end].to_vec();
                let to = (rng.next_u64() as usize) % v.len();
                v.splice(to..to, run);
            }
            5 => v.truncate(at),
            _ => {
                if let Some(p) = v[at.min(v.len())..].iter().position(|b| b.is_ascii_digit()) {
                    v[at + p] = b"0123456789-.e "[(rng.next_u64() % 14) as usize];
                }
            }
        }
    }
    v
}
