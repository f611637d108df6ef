//! `fkin pose`, `fkin dh`, `fkin robots`: outputs and exit codes.

use std::process::Command;

/// Runs the built `fkin` binary.
pub fn fkin(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args(args)
        .output()
        .expect("run fkin");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn pose_json_has_the_documented_schema() {
    let (code, out, err) = fkin(&[
        "pose",
        "--q",
        "0.1,-0.5,0.8,0.2,0.4,-0.3",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["robot"], "puma560");
    assert_eq!(v["q"].as_array().unwrap().len(), 6);
    let frames = v["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 1);
    let m = frames[0]["matrix"].as_array().unwrap();
    assert_eq!(m.len(), 4);
    let x = m[0][3].as_f64().unwrap();
    assert!((x - 0.254108).abs() < 1e-6, "{x}");
}
