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
    // An area, not a volume: the text says so, and the JSON has no volume
    // (the voxels' would be pixels times a voxel's volume).
    assert!(v["voxel"]["volume_m3"].is_null() && v["voxel"]["interior_volume_m3"].is_null());
    assert!(v["voxel"]["cells"].as_u64().unwrap() > 0);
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
    // Native vector: text as <text>, no embedded images.
    assert!(s.contains("<text ") && s.contains("sample density"));
    assert!(!s.contains("data:image/png;base64,"));
    assert!(roxmltree::Document::parse(&s).is_ok());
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
        (vec!["--samples", "1e20"], "too large"),
        (vec!["--point", "1,2"], "3 values"),
        (vec!["--point", "1e300,0,0"], "1e300 m is beyond 1e6 m"),
        (vec!["--compare", "--set", "b2=1"], "a, d, alpha or theta"),
        (vec!["--compare", "--set", "d7=1"], "no d7"),
        (vec!["--dexterity", "--dex-bands", "9"], "--dex-bands"),
        (
            vec!["--dexterity", "--dexterous-threshold", "2"],
            "threshold",
        ),
        // Dexterity settings without the estimate they set.
        (
            vec!["--dex-voxel", "0.07", "--dex-bands", "3"],
            "--dex-voxel, --dex-bands set the dexterity estimate, which is off: add --dexterity",
        ),
        // A width that overflows, not a joint value "not finite".
        (
            vec!["--range", "q2=-1e308:1e308"],
            "range of 'q2' is [-1e308, 1e308]: its width overflows",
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

#[test]
fn a_mimic_joint_that_travels_too_far_names_its_master_variable() {
    // j2 follows j1 with a factor of 1e308: the hint names the variable
    // that can take a range (j1), not the mimic joint, which is none.
    let urdf = tmp("mimic_huge.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="m"><link name="l0"/><link name="l1"/><link name="l2"/>
<joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="1e308"/></joint>
</robot>"#,
    )
    .unwrap();
    let (code, _, err) = fkin(&[
        "workspace",
        "--urdf",
        urdf.to_str().unwrap(),
        "--samples",
        "100",
        "-q",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("which follows 'j1' times 1e308"), "{err}");
    assert!(err.contains("--range j1=LO:HI"), "{err}");
    assert!(!err.contains("--range j2"), "{err}");
}

fn no_panic(code: i32, err: &str) {
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "one error line: {err}");
}

#[test]
fn huge_positions_and_voxels_exit_2_before_sampling() {
    let png = tmp("never.png");
    let _ = std::fs::remove_file(&png);
    let png_arg = png.to_str().unwrap();
    for (args, want) in [
        (
            vec![
                "--robot",
                "planar2",
                "--point",
                "1.7976931348623157e308,1.7976931348623157e308,0",
            ],
            "m is beyond 1e6 m",
        ),
        (vec!["--voxel", "1e-9", "--png", png_arg], "too fine"),
        (vec!["--voxel", "5e-5", "--png", png_arg], "too fine"),
        // Written as given, not as 300 zeros, and no "inf voxels".
        (
            vec!["--voxel", "1e-300"],
            "a voxel of 1e-300 m is too fine for a reach of 0.8904 m: the grid would need more \
             than 1e308 voxels",
        ),
        (vec!["--voxel", "1e300"], "larger than the reach"),
        (
            vec!["--voxel", "0.01", "--dexterity", "--dex-voxel", "0.015"],
            "whole multiple",
        ),
    ] {
        // 10¹² samples: an error found after sampling would never come.
        let mut all = vec!["workspace", "--samples", "1e12"];
        all.extend(args.iter());
        let (code, _, err) = fkin(&all);
        no_panic(code, &err);
        assert!(err.contains(want), "{args:?}: {err}");
    }
    assert!(!png.exists(), "no partial picture");
}

#[test]
fn the_voxel_a_too_coarse_voxel_s_error_suggests_is_not_coarse_itself() {
    let (code, _, err) = fkin(&["workspace", "--robot", "puma560", "--voxel", "5", "-q"]);
    assert_eq!(code, 2, "{err}");
    let suggested = err
        .split("e.g. ")
        .nth(1)
        .and_then(|r| r.split(" m").next())
        .unwrap_or_else(|| panic!("{err}"));
    // A tenth of the reach (0.5 m for the Puma) was then warned as coarse.
    let (code, _, err) = fkin(&[
        "workspace",
        "--robot",
        "puma560",
        "--voxel",
        suggested,
        "--samples",
        "2e4",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        !err.contains("is coarse against"),
        "--voxel {suggested}: {err}"
    );
}

#[test]
fn huge_dh_lengths_exit_2() {
    for (a, want) in [
        ("1e308", "check the units"),
        ("1e100", "check the model's lengths"),
    ] {
        let dh = tmp(&format!("huge{a}.toml"));
        std::fs::write(
            &dh,
            format!(
                "name = \"huge\"\nconvention = \"standard\"\nangles = \"radians\"\n\
                 [[joint]]\nalpha = 0\na = {a}\nd = 0\n[[joint]]\nalpha = 0\na = {a}\nd = 0\n"
            ),
        )
        .unwrap();
        let (code, _, err) = fkin(&[
            "workspace",
            "--dh",
            dh.to_str().unwrap(),
            "--samples",
            "1e12",
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(err.contains(want), "{a}: {err}");
        // Beyond what composes, the file's own value is pointed at (it was
        // "joint or frame 'q1': its post has a translation of 1e308 m").
        if a == "1e308" {
            assert!(
                err.contains(&format!(
                    "{}:6:5: error: joint 1: a = 1e308 is 1e308 m",
                    dh.display()
                )),
                "{err}"
            );
            assert!(!err.contains("its post"), "{err}");
        }
    }
}

#[test]
fn compare_refuses_too_many_variants_before_building_them() {
    let many: Vec<String> = (0..10_000)
        .map(|i| format!("{}", 0.3 + 1e-5 * f64::from(i)))
        .collect();
    let a = format!("a2={}", many.join(","));
    let d = format!("d3={}", many.join(","));
    let t = std::time::Instant::now();
    let (code, _, err) = fkin(&["workspace", "--compare", "--set", &a, "--set", &d]);
    no_panic(code, &err);
    assert!(err.contains("100000000 variants; at most 64"), "{err}");
    // Not a timing test: building 10⁸ combinations would take minutes.
    assert!(t.elapsed().as_secs() < 60);
}

#[test]
fn compare_refuses_a_parameter_set_twice_and_warns_of_angles_read_in_radians() {
    let (code, _, err) = fkin(&[
        "workspace",
        "--samples",
        "1e3",
        "--compare",
        "--set",
        "a2=0.4,0.5",
        "--set",
        "a2=0.1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--set a2 and --set a2 set the same parameter"),
        "{err}"
    );
    let (code, _, err) = fkin(&[
        "workspace",
        "--samples",
        "1e3",
        "--compare",
        "--set",
        "alpha2=90,45",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("is read in radians (up to 5156.6°): add --deg"),
        "{err}"
    );
    let (code, _, err) = fkin(&[
        "workspace",
        "--samples",
        "1e3",
        "--compare",
        "--set",
        "alpha2=90,45",
        "--deg",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("read in radians"), "{err}");
}

#[test]
fn compare_table_gives_each_variant_its_own_unit() {
    let (code, out, err) = fkin(&[
        "workspace",
        "--robot",
        "planar2",
        "--compare",
        "--set",
        "a1=1,0.8",
        "--samples",
        "2e4",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<&str> = out.lines().filter(|l| l.starts_with("a1=")).collect();
    assert_eq!(rows.len(), 2, "{out}");
    for r in rows {
        assert!(r.contains("m²") && !r.contains("m³"), "{r}");
    }
    assert!(!out.contains("area m²  "), "{out}");
}

#[test]
fn outputs_are_checked_before_sampling_and_never_replace_inputs() {
    let dh = tmp("p.toml");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml"),
        &dh,
    )
    .unwrap();
    let before = std::fs::read(&dh).unwrap();
    let d = dh.to_str().unwrap();
    let a = tmp("same.png");
    let a = a.to_str().unwrap();
    let missing = tmp("no/such/folder/c.csv");
    let missing = missing.to_str().unwrap();
    for (args, want) in [
        (vec!["--dh", d, "--png", d], "would overwrite the input"),
        (vec!["--png", a, "--ply", a], "both write to"),
        (vec!["--csv", missing], "does not exist"),
        (vec!["--csv", "-", "--npy", "-"], "standard output"),
    ] {
        let mut all = vec!["workspace", "--samples", "1e12"];
        all.extend(args.iter());
        let (code, _, err) = fkin(&all);
        no_panic(code, &err);
        assert!(err.contains(want), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read(&dh).unwrap(), before);
}

#[test]
fn csv_to_stdout_streams_and_the_summary_goes_to_stderr() {
    let (code, out, err) = fkin(&[
        "workspace",
        "--robot",
        "ur5",
        "--samples",
        "3000",
        "--csv",
        "-",
        "--no-hull",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "x,y,z");
    assert_eq!(lines.len(), 3001);
    assert!(err.contains("voxel volume"), "{err}");
}

#[test]
fn summary_lists_every_sampling_range_and_warns_of_full_turns() {
    let (code, out, err) = fkin(&["workspace", "--samples", "2e4", "--range", "q2=-1:1"]);
    assert_eq!(code, 0, "{err}");
    for q in ["q1", "q2", "q3", "q4", "q5", "q6"] {
        assert!(out.contains(&format!("{q:<10} [")), "{q}: {out}");
    }
    assert!(out.contains("q2         [-1.000, 1.000] rad"), "{out}");
    assert!(out.contains("(--range)") && out.contains("no limits: a full turn"));
    assert!(
        err.contains("warning: q1, q3, q4, q5, q6 without limits are sampled over [-180°, 180°)"),
        "{err}"
    );
    // 2·10⁴ samples over 0.05 m voxels: not settled, and said so with the fix.
    assert!(
        err.contains("not settled") && err.contains("--samples"),
        "{err}"
    );
}

#[test]
fn small_volumes_keep_their_digits() {
    let args = [
        "--robot",
        "planar2",
        "--samples",
        "1e4",
        "--range",
        "q1=0:0.01",
        "--range",
        "q2=0:0.01",
        "--voxel",
        "0.004",
    ];
    let v = json(&args);
    let area = v["plane"]["area_m2"].as_f64().unwrap();
    assert!(area > 0.0 && area < 1e-3, "{area}");
    let mut all = vec!["workspace"];
    all.extend(args);
    let (code, out, _) = fkin(&all);
    assert_eq!(code, 0);
    // About 1e-4 m²: shown with its significant digits, not as 0.0000.
    assert!(
        out.contains(&format!("area            {area:.3e} m²")),
        "{out}"
    );
}

/// The number after `key` in `text`, up to the next space.
fn number_after(text: &str, key: &str) -> f64 {
    let rest = &text[text.find(key).unwrap_or_else(|| panic!("{key}: {text}")) + key.len()..];
    rest.split_whitespace().next().unwrap().parse().unwrap()
}

#[test]
fn unsettled_warning_suggests_a_voxel_coarser_than_the_one_in_use() {
    // A textbook 3R arm in degrees, 2·10⁵ samples: about 17 per 0.05 m
    // voxel, short of the 30 that settle the volume; the suggested voxel
    // used to round back to 0.05 m, the one in use ("a coarser --voxel (at
    // least 0.05 m)").
    let dh = tmp("unsettled-arm3.toml");
    std::fs::write(
        &dh,
        "name = \"arm3\"\nconvention = \"standard\"\nangles = \"degrees\"\n\
         [[joint]]\na = 0\nalpha = 90\nd = 0.3\nlower = -170\nupper = 170\n\
         [[joint]]\na = 0.4\nalpha = 0\nd = 0\nlower = -90\nupper = 90\n\
         [[joint]]\na = 0.3\nalpha = 0\nd = 0\nlower = -135\nupper = 135\n",
    )
    .unwrap();
    let (code, out, err) = fkin(&[
        "workspace",
        "--dh",
        dh.to_str().unwrap(),
        "--samples",
        "2e5",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("not settled"), "{err}");
    let voxel = number_after(&out, "voxels of ");
    let suggested = number_after(&err, "coarser --voxel (at least ");
    assert!(
        suggested > voxel,
        "suggested {suggested} m, in use {voxel} m: {err}"
    );
}

#[test]
fn an_unsettled_volume_with_full_voxels_is_advised_samples_only() {
    // The UR5 at 10⁶ samples: 33 samples a voxel, and still a 1.9 % change,
    // from its rarely reached edges. A coarser voxel was advised (0.1 m),
    // which changed it to 1.8 % and advised 0.2 m: only samples settle it.
    let (code, _, err) = fkin(&[
        "workspace",
        "--robot",
        "ur5",
        "--samples",
        "1e6",
        "--no-hull",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("not settled") && err.contains("use --samples 8e6"),
        "{err}"
    );
    assert!(!err.contains("coarser"), "{err}");
}

#[test]
fn interior_volume_line_is_a_whole_sentence() {
    // The line under the voxel volume ended "the volume lies about between"
    // with nothing after it.
    let (code, out, err) = fkin(&["workspace", "--samples", "1e4"]);
    assert_eq!(code, 0, "{err}");
    let line = out
        .lines()
        .find(|l| l.contains("with all 6 neighbours occupied"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(!line.trim_end().ends_with("between"), "{line}");
    assert!(line.contains("between this and the one above"), "{line}");
}

#[test]
fn dexterity_line_names_the_voxels_both_volumes_are_counted_on() {
    // The dexterity voxels are coarser (0.1 m) than the occupancy voxels
    // (0.05 m); the line said the dexterous and reached volumes were "on the
    // same voxels" right after "voxels of 0.1 m", while both are counted on
    // the 0.05 m ones.
    let (code, out, err) = fkin(&["workspace", "--samples", "2e4", "--dexterity"]);
    assert_eq!(code, 0, "{err}");
    let voxel = number_after(&out, "voxels of ");
    let line = out
        .lines()
        .find(|l| l.contains("dexterous volume"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(
        line.contains(&format!("both counted on the {voxel} m voxels")),
        "{voxel}: {line}"
    );
    let dex = number_after(line, "dexterous volume ");
    let reached = number_after(line, "of the ");
    assert!(dex <= reached, "{line}");
}

#[test]
fn urdf_limits_without_lower_and_upper_are_named_as_the_reason_nothing_moves() {
    // As example-robot-data's double pendulum: <limit> with effort and
    // velocity only reads as [0, 0], so every sample sat at one point and
    // the warning guessed "no moving joint above the frame?".
    let urdf = tmp("point-limits.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="pendulum">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="1 0 0"/><limit effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.2"/><axis xyz="1 0 0"/><limit effort="1" velocity="1"/></joint>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/>
    <origin xyz="0 0 0.2"/></joint>
</robot>"#,
    )
    .unwrap();
    let (code, _, err) = fkin(&[
        "workspace",
        "--urdf",
        urdf.to_str().unwrap(),
        "--samples",
        "1e4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("j1, j2 are sampled at one value") && err.contains("--range NAME=LO:HI"),
        "{err}"
    );
    // With ranges given, the joints move and nothing is said about them.
    let (code, out, err) = fkin(&[
        "workspace",
        "--urdf",
        urdf.to_str().unwrap(),
        "--samples",
        "1e4",
        "--range",
        "j1=-1:1",
        "--range",
        "j2=-1:1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        !err.contains("one value") && !err.contains("does not move"),
        "{err}"
    );
    assert!(out.contains("area") || out.contains("volume"), "{out}");
}

#[test]
fn a_long_run_without_a_terminal_says_how_long_it_will_take() {
    use std::io::BufRead;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args([
            "workspace",
            "--robot",
            "puma560",
            "--samples",
            "1e11",
            "--no-hull",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The note comes at the first round after two seconds of sampling;
    // on a loaded machine (the other tests beside this one) that can take
    // longer, so the lines are read as they come, for up to a minute.
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    let mut err = String::new();
    while !err.contains("samples take about") {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(line) => {
                err.push_str(&line);
                err.push('\n');
            }
            Err(_) => break,
        }
    }
    child.kill().unwrap();
    let _ = child.wait();
    assert!(err.contains("1e11 samples take about"), "{err}");
    assert!(err.contains("Ctrl-C stops the run"), "{err}");
}

#[test]
fn regression_only_the_joints_that_move_the_frame_are_warned_about_and_the_default_frame_is_said() {
    // A base with a wheel (no limits) and two equal arms: the wheel cannot
    // move either hand, and which hand is sampled is a tie to say.
    let dir = std::env::temp_dir().join(format!("fkin-ws-wheel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let arm = |side: &str| {
        format!(
            r#"<link name="{side}1"/><link name="{side}2"/><link name="{side}_hand"/>
  <joint name="{side}_a" type="revolute"><parent link="base"/><child link="{side}1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="{side}_b" type="revolute"><parent link="{side}1"/><child link="{side}2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="{side}_tcp" type="fixed"><parent link="{side}2"/><child link="{side}_hand"/><origin xyz="0.2 0 0"/></joint>"#
        )
    };
    let urdf = dir.join("mobile.urdf");
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="mobile"><link name="base"/><link name="wheel"/>
  <joint name="wheel_joint" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 1 0"/></joint>
  {}{}
</robot>"#,
            arm("left"),
            arm("right")
        ),
    )
    .unwrap();
    let (code, out, err) = fkin(&[
        "workspace",
        "--urdf",
        urdf.to_str().unwrap(),
        "--samples",
        "2e4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("wheel_joint"), "{err}");
    assert!(
        err.contains("note: end effector 'left_hand'") && err.contains("as long: right_hand"),
        "{err}"
    );
    assert!(out.contains("frame left_hand"), "{out}");
    // The summary says which sampled joints cannot move the frame.
    let line = |name: &str| {
        out.lines()
            .find(|l| l.contains(name))
            .unwrap_or_default()
            .to_string()
    };
    assert!(
        line("wheel_joint").ends_with("(cannot move the frame)"),
        "{out}"
    );
    assert!(
        line("right_a").ends_with("(cannot move the frame)"),
        "{out}"
    );
    assert!(!line("left_a").contains("cannot move"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_cloud_that_cannot_be_written_is_named_in_the_error() {
    let (code, _, err) = fkin(&[
        "workspace",
        "-q",
        "--samples",
        "5000",
        "--csv",
        "/dev/null",
        "--npy",
        "/dev/full",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("writing the point cloud of --npy /dev/full: No space left on device"),
        "{err}"
    );
}

#[test]
fn a_run_stopped_by_a_signal_leaves_no_partial_output() {
    // Cloud files grow while sampling; SIGINT (Ctrl-C) and SIGTERM must
    // remove them, not leave hundreds of MB of hidden temporary files.
    let dir = std::env::temp_dir().join(format!("fkin-ws-signal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for signal in ["-INT", "-TERM"] {
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_fkin"))
            .args(["workspace", "-q", "--samples", "1e12"])
            .args(["--csv", "w.csv", "--ply", "w.ply", "--png", "w.png"])
            .current_dir(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Until the cloud's temporary file has data: the run is sampling.
        let growing = || {
            std::fs::read_dir(&dir).unwrap().flatten().any(|e| {
                e.file_name().to_string_lossy().starts_with(".w.csv")
                    && e.metadata().is_ok_and(|m| m.len() > 0)
            })
        };
        let start = std::time::Instant::now();
        while !growing() {
            assert!(start.elapsed().as_secs() < 60, "no cloud written");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let sent = std::process::Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "{signal}: {err}");
        assert!(err.contains("interrupted"), "{err}");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert!(left.is_empty(), "{signal} left {left:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_named_for_another_format_warns_and_is_counted() {
    let ply = tmp("cloud.txt");
    let (code, out, err) = fkin(&[
        "workspace",
        "--samples",
        "2000",
        "--ply",
        ply.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("cloud.txt gets a .ply file, which its name does not say"),
        "{err}"
    );
    let on_stderr = err.matches("fkin: warning:").count();
    assert!(
        out.contains(&format!("warnings        {on_stderr} (on stderr)")),
        "{out}\n{err}"
    );
    assert!(std::fs::read(&ply).unwrap().starts_with(b"ply\n"));
    std::fs::remove_file(&ply).unwrap();
    // A device has no name to say it.
    let (code, _, err) = fkin(&["workspace", "--samples", "2000", "--csv", "/dev/null"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("does not say"), "{err}");
}

#[test]
fn a_planar_workspaces_dexterity_is_an_area_as_its_reach_is() {
    let (code, out, err) = fkin(&[
        "workspace",
        "--robot",
        "planar2",
        "--dexterity",
        "--samples",
        "2e5",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains(" m²") && out.contains("dexterous area "),
        "{out}"
    );
    assert!(!out.contains("m³"), "{out}");
}

/// (Linux's /dev/full fails every write.)
#[cfg(target_os = "linux")]
#[test]
fn a_picture_that_cannot_be_written_leaves_no_point_cloud_behind() {
    let d = std::env::temp_dir().join(format!("fkin-ws-full-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let csv = d.join("g.csv");
    let npy = d.join("g.npy");
    for picture in ["--png", "--svg"] {
        let (code, _, err) = fkin(&[
            "workspace",
            "--samples",
            "1000",
            "-q",
            "--csv",
            csv.to_str().unwrap(),
            "--npy",
            npy.to_str().unwrap(),
            picture,
            "/dev/full",
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains(&format!("writing the picture of {picture} /dev/full")),
            "{err}"
        );
        // The clouds were written first, then put in place only after the
        // pictures: none is left.
        assert!(!csv.exists() && !npy.exists(), "{err}");
        assert_eq!(
            std::fs::read_dir(&d).unwrap().count(),
            0,
            "temporary files left"
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}
