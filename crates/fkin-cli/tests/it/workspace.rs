//! `fkin workspace`: summaries, cloud files, pictures, comparison, errors.

#![allow(clippy::unwrap_used)]

use super::pose::fkin;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fkin-ws-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["workspace", "--format", "json"];
    all.extend_from_slice(args);
    let (code, out, err) = fkin(&all);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn planar_summary_reports_the_annulus_area() {
    let v = json(&["--robot", "planar2", "--samples", "2e5", "--voxel", "0.02"]);
    // planar2: l1 = 1, l2 = 0.5, annulus area 4π l1 l2 = 2π.
    let area = v["plane"]["area_m2"].as_f64().unwrap();
    assert!((area - 2.0 * std::f64::consts::PI).abs() < 0.04 * 2.0 * std::f64::consts::PI);
    assert_eq!(v["plane"]["normal_axis"], "z");
    assert!((v["reach"]["max_m"].as_f64().unwrap() - 1.5).abs() < 0.01);
    assert!((v["reach"]["min_m"].as_f64().unwrap() - 0.5).abs() < 0.01);
    assert_eq!(v["samples"], 200_000);
    let conv = v["convergence"].as_array().unwrap();
    assert_eq!(conv[0]["samples"], 4096);
}

#[test]
fn thread_count_does_not_change_the_summary() {
    let args = ["--samples", "50000", "--dexterity", "--voxel", "0.05"];
    let one = json(&[&args[..], &["--seed", "9", "--threads", "1"]].concat());
    let two = json(&[&args[..], &["--seed", "9", "--threads", "2"]].concat());
    assert_eq!(one, two);
    assert!(one["convex_hull"]["volume_m3"].as_f64().unwrap() > 0.5);
    assert!(one["dexterity"]["dexterous_volume_m3"].as_f64().unwrap() > 0.0);
    let other = json(&[&args[..], &["--seed", "10"]].concat());
    assert_ne!(one["bounding_box"], other["bounding_box"]);
}

#[test]
fn thread_count_does_not_change_the_cloud() {
    let files: Vec<Vec<u8>> = ["1", "3"]
        .iter()
        .map(|t| {
            let path = tmp(&format!("t{t}.npy"));
            let (code, _, err) = fkin(&[
                "workspace",
                "--robot",
                "ur5",
                "--samples",
                "20000",
                "--seed",
                "5",
                "--threads",
                t,
                "--npy",
                path.to_str().unwrap(),
            ]);
            assert_eq!(code, 0, "{err}");
            std::fs::read(path).unwrap()
        })
        .collect();
    assert_eq!(files[0].len(), 128 + 20000 * 24);
    assert!(
        files[0] == files[1],
        "1 and 3 threads wrote different clouds"
    );
}

#[test]
fn cloud_files_have_standard_headers() {
    let (ply, npy, csv) = (tmp("c.ply"), tmp("c.npy"), tmp("c.csv"));
    let (code, _, err) = fkin(&[
        "workspace",
        "--samples",
        "1000",
        "--quiet",
        "--ply",
        ply.to_str().unwrap(),
        "--npy",
        npy.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let p = std::fs::read(&ply).unwrap();
    let head = String::from_utf8_lossy(&p[..200]);
    assert!(head.starts_with("ply\nformat binary_little_endian 1.0\n"));
    assert!(head.contains(
        "element vertex 1000\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
    ));
    let body = head.find("end_header\n").unwrap() + 11;
    assert_eq!(p.len() - body, 1000 * 12);
    let n = std::fs::read(&npy).unwrap();
    assert_eq!(&n[..6], b"\x93NUMPY");
    let hl = u16::from_le_bytes([n[8], n[9]]) as usize;
    assert_eq!((10 + hl) % 64, 0);
    assert!(String::from_utf8_lossy(&n[10..10 + hl])
        .contains("'descr': '<f8', 'fortran_order': False, 'shape': (1000, 3)"));
    assert_eq!(n.len(), 10 + hl + 1000 * 24);
    // The CSV holds the same points as the .npy, exactly.
    let text = std::fs::read_to_string(&csv).unwrap();
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    let from_npy: Vec<f64> = n[10 + hl..10 + hl + 24]
        .chunks(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(first, from_npy);
    assert_eq!(text.lines().count(), 1001);
}

#[test]
fn pictures_are_png_and_svg() {
    let (png, svg) = (tmp("w.png"), tmp("w.svg"));
    let (code, _, err) = fkin(&[
        "workspace",
        "--samples",
        "20000",
        "--dexterity",
        "--png",
        png.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let p = std::fs::read(&png).unwrap();
    assert_eq!(&p[..8], b"\x89PNG\r\n\x1a\n");
    let w = u32::from_be_bytes(p[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(p[20..24].try_into().unwrap());
    assert!(w >= 1000 && h >= 800, "{w}x{h}");
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.contains("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert!(s.trim_end().ends_with("</svg>"));
    assert!(s.contains("data:image/png;base64,"));
}

#[test]
fn compare_ranks_longer_upper_arms_larger() {
    let v = json(&[
        "--compare",
        "--set",
        "a2=0.3,0.4318,0.55",
        "--samples",
        "40000",
        "--voxel",
        "0.05",
    ]);
    let rows = v["variants"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[1]["variant"], "a2=0.4318");
    let vol: Vec<f64> = rows
        .iter()
        .map(|r| r["voxel_volume_m3"].as_f64().unwrap())
        .collect();
    let reach: Vec<f64> = rows
        .iter()
        .map(|r| r["reach_max_m"].as_f64().unwrap())
        .collect();
    assert!(vol[0] < vol[1] && vol[1] < vol[2], "{vol:?}");
    assert!(reach[0] < reach[1] && reach[1] < reach[2], "{reach:?}");
    // The unchanged design is the built-in Puma: the same reach as without --compare.
    let base = json(&["--samples", "40000", "--voxel", "0.05"]);
    assert_eq!(rows[1]["reach_max_m"], base["reach"]["max_m"]);
    assert!(rows
        .iter()
        .all(|r| r["dexterous_volume_m3"].as_f64().unwrap() > 0.0));
}

#[test]
fn bad_options_exit_2_with_a_message() {
    for (args, want) in [
        (vec!["--range", "q2=1:0"], "range of 'q2'"),
        (vec!["--range", "nope=0:1"], "no joint variable 'nope'"),
        (vec!["--range", "q2"], "expected NAME=LO:HI"),
        (vec!["--frame", "nowhere"], "no frame 'nowhere'"),
        (vec!["--voxel", "-1"], "voxel size"),
        (vec!["--samples", "1.5"], "whole number"),
        (vec!["--point", "1,2"], "3 values"),
        (vec!["--compare", "--set", "b2=1"], "a, d, alpha or theta"),
        (vec!["--compare", "--set", "d7=1"], "no d7"),
        (vec!["--dexterity", "--dex-bands", "9"], "--dex-bands"),
        (
            vec!["--dexterity", "--dexterous-threshold", "2"],
            "threshold",
        ),
    ] {
        let mut all = vec!["workspace"];
        if !args.contains(&"--samples") {
            all.extend(["--samples", "100"]);
        }
        all.extend(args.iter());
        let (code, _, err) = fkin(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
