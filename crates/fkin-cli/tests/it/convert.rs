//! `fkin convert`: DH output is a valid `--dh` file with the same poses.

#![allow(clippy::unwrap_used)]

use crate::pose::fkin;

fn position(args: &[&str]) -> Vec<f64> {
    let (code, out, err) = fkin(args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m = &v["frames"][0]["matrix"];
    (0..3).map(|r| m[r][3].as_f64().unwrap()).collect()
}

#[test]
fn converted_toml_is_a_dh_file_with_the_same_end_pose() {
    let dir = std::env::temp_dir().join(format!("fkin-dh-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (robot, q) in [
        ("puma560", "0.1,-0.5,0.8,0.2,0.4,-0.3"),
        ("ur5", "0.3,-1.2,1.1,0.4,-0.6,0.9"),
        ("panda", "0.1,0.2,0.3,-1,0.5,1,0.7"),
        ("stanford", "0.1,0.2,0.5,-1,0.5,1"),
    ] {
        for to in ["dh", "mdh"] {
            let (code, toml, err) = fkin(&["convert", robot, "--to", to, "--format", "toml"]);
            assert_eq!(code, 0, "{err}");
            let path = dir.join(format!("{robot}-{to}.toml"));
            std::fs::write(&path, toml).unwrap();
            let p = path.to_str().unwrap();
            let a = position(&["pose", "--robot", robot, "--q", q, "--format", "json"]);
            let b = position(&["pose", "--dh", p, "--q", q, "--format", "json"]);
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-9, "{robot} {to}: {a:?} vs {b:?}");
            }
            // Reading the file back as INPUT works too.
            let (code, _, err) = fkin(&["convert", p, "--to", "poe"]);
            assert_eq!(code, 0, "{err}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_text_reports_the_check_and_json_the_residual() {
    let (code, out, err) = fkin(&[
        "convert", "--robot", "ur5", "--to", "dh", "--base", "link1", "--tip", "link4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("standard DH") && out.contains("check: FK(DH) vs FK(model)"),
        "{out}"
    );
    let (code, out, _) = fkin(&["convert", "panda", "--to", "mdh", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["convention"], "modified");
    assert_eq!(v["rows"].as_array().unwrap().len(), 7);
    assert!(v["residual"].as_f64().unwrap() < 1e-9);
    let (code, out, _) = fkin(&["convert", "panda", "--to", "poe", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["order"], "omega-v");
    assert_eq!(v["space"].as_array().unwrap().len(), 7);
}

#[test]
fn convert_errors_exit_2() {
    for (args, want) in [
        (
            vec!["convert", "nope", "--to", "dh"],
            "neither a file nor a built-in",
        ),
        (vec!["convert", "x.urdf", "--to", "dh"], "URDF"),
        (
            vec!["convert", "ur5", "--to", "dh", "--tip", "zz"],
            "no frame 'zz'",
        ),
        (
            vec![
                "convert", "ur5", "--to", "dh", "--base", "link4", "--tip", "link2",
            ],
            "not an ancestor",
        ),
        (
            vec!["convert", "ur5", "--to", "poe", "--format", "toml"],
            "no TOML",
        ),
    ] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn nearly_parallel_axes_are_warned_about() {
    let dir = std::env::temp_dir().join(format!("fkin-convert-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tilted.toml");
    std::fs::write(
        &path,
        "name = \"tilted\"\nconvention = \"standard\"\nangles = \"radians\"\n\
         [[joint]]\nalpha = 0.0001\na = 0.4\nd = 0\n[[joint]]\nalpha = 0\na = 0.3\nd = 0\n",
    )
    .unwrap();
    let (code, out, err) = fkin(&["convert", path.to_str().unwrap(), "--to", "mdh"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("ill-conditioned"), "{err}");
    assert!(out.contains("check: FK(DH) vs FK(model)"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}
