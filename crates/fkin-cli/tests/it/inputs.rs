//! Bad input on the command line and in DH and POE files: one clear
//! message with its position, exit code 2, never a silent guess.

use crate::pose::fkin;

/// A scratch folder for this test's files.
pub fn scratch(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fkin-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn fails_with(args: &[&str], want: &str) -> String {
    let (code, _, err) = fkin(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(err.contains(want), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

const DEG_TABLE: &str = r#"name = "two"
convention = "modified"
angles = "degrees"

[[joint]]
alpha = 0
a = 0
d = 0
lower = -160
upper = 160

[[joint]]
alpha = -90
a = 0.3
d = 0
"#;

#[test]
fn empty_q_items_are_errors_naming_the_position() {
    let err = fails_with(
        &["pose", "--q", "0.1,,-0.5,0.2,0.4,-0.3,0.1"],
        "value 2 is empty",
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    fails_with(&["pose", "--q", "0.1,0.2,0.3,0.4,0.5,"], "value 6 is empty");
    fails_with(
        &["jacobian", "--q", ",0.1,0.2,0.3,0.4,0.5"],
        "value 1 is empty",
    );
    // Space-separated values still read.
    let (code, _, err) = fkin(&["pose", "--q", "0.1 0.2 0.3 0.4 0.5 0.6"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn argument_errors_are_one_line_with_a_usage_hint() {
    for (args, want) in [
        (vec!["pose", "--bogus"], "unexpected argument '--bogus'"),
        (vec!["pose", "--format", "yaml"], "invalid value 'yaml'"),
        (vec!["convert"], "--to"),
        (vec!["dh", "detect", "--samples", "x"], "not a whole number"),
    ] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("fkin: error: "), "{err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(err.contains("--help"), "{args:?}: {err}");
    }
    // Help itself still prints and succeeds.
    let (code, out, _) = fkin(&["pose", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("--q"));
}

#[test]
fn too_many_samples_say_too_large_with_the_bound() {
    let err = fails_with(
        &["workspace", "--samples", "1e20"],
        "too large, at most 1000000000000",
    );
    assert!(!err.contains("whole number"), "{err}");
    fails_with(
        &[
            "dh",
            "detect",
            "--reference-robot",
            "puma560",
            "--samples",
            "1e11",
        ],
        "too large, at most 10000",
    );
}

#[test]
fn detect_tolerance_must_be_positive_and_finite() {
    for t in ["nan", "inf", "-1", "0"] {
        let option = format!("--tolerance={t}");
        fails_with(
            &["dh", "detect", "--reference-robot", "puma560", &option],
            "not a usable tolerance",
        );
    }
}

#[test]
fn dh_infinite_limits_and_duplicate_names_carry_line_and_column() {
    let dir = scratch("dh-bad");
    let inf = write(
        &dir,
        "inf.toml",
        &DEG_TABLE.replace("lower = -160\nupper = 160", "lower = inf\nupper = inf"),
    );
    let err = fails_with(
        &["pose", "--dh", &inf],
        "inf.toml:9:9: error: joint 1: limit inf",
    );
    assert!(err.contains("omit lower and upper"), "{err}");
    let dup = write(
        &dir,
        "dup.toml",
        &DEG_TABLE
            .replace("d = 0\nlower", "d = 0\nname = \"j\"\nlower")
            .replace("alpha = -90", "name = \"j\"\nalpha = -90"),
    );
    fails_with(
        &["pose", "--dh", &dup],
        "dup.toml:14:8: error: joint 2: name \"j\"",
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn poe_pitch_beside_a_screw_and_duplicate_names_are_errors_with_position() {
    let dir = scratch("poe-bad");
    let base = "name = \"p\"\nframe = \"space\"\nangles = \"radians\"\n\n[home]\nxyz = [1, 0, 0]\n\n[[joint]]\nscrew = [0, 0, 1, 0, 0, 0]\n";
    let pitch = write(&dir, "pitch.toml", &format!("{base}pitch = 0.1\n"));
    fails_with(
        &["pose", "--poe", &pitch],
        "pitch.toml:8:1: error: joint 1: screw",
    );
    let dup = write(
        &dir,
        "dup.toml",
        &format!("{base}name = \"a\"\n\n[[joint]]\nname = \"a\"\nscrew = [0, 0, 1, 0, -1, 0]\n"),
    );
    fails_with(
        &["pose", "--poe", &dup],
        "dup.toml:12:1: error: joint 2: name \"a\" is already the name of joint 1",
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn poe_axes_that_are_not_unit_vectors_are_errors_at_the_axis() {
    let dir = scratch("poe-axis");
    let base = "name = \"p\"\nframe = \"space\"\nangles = \"radians\"\n\n[home]\nxyz = [1, 0, 0]\n\n[[joint]]\n";
    let revolute = write(
        &dir,
        "r.toml",
        &format!("{base}type = \"revolute\"\naxis = [0, 0, 2]\npoint = [0, 0, 0]\n"),
    );
    let err = fails_with(
        &["pose", "--poe", &revolute],
        "r.toml:10:8: error: joint 1: axis = [0, 0, 2] must be a unit vector, |axis| = 2",
    );
    assert!(err.contains("write axis = [0, 0, 1]"), "{err}");
    let prismatic = write(
        &dir,
        "p.toml",
        &format!("{base}type = \"prismatic\"\naxis = [0, 0, 5]\n"),
    );
    fails_with(
        &["pose", "--poe", &prismatic],
        "p.toml:10:8: error: joint 1: axis = [0, 0, 5] must be a unit vector, |axis| = 5",
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_poe_pitch_that_is_not_finite_is_an_error_at_the_pitch() {
    let dir = scratch("poe-pitch");
    let hp = write(
        &dir,
        "hp.toml",
        "name = \"p\"\nframe = \"space\"\nangles = \"radians\"\n\n[home]\nxyz = [1, 0, 0]\n\n[[joint]]\ntype = \"revolute\"\naxis = [0, 0, 1]\npoint = [0, 0, 0]\npitch = nan\n",
    );
    let err = fails_with(
        &["pose", "--poe", &hp],
        "hp.toml:12:9: error: joint 1: pitch = NaN is not a finite number",
    );
    assert!(!err.contains("origin"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dh_and_poe_files_given_to_the_other_option_say_which_they_are() {
    let dir = scratch("kinds");
    let dh = write(&dir, "t.toml", DEG_TABLE);
    fails_with(
        &["pose", "--dh", "../../examples/mr-3r.toml"],
        "mr-3r.toml:6:9: error: this is a product-of-exponentials file",
    );
    fails_with(
        &["pose", "--poe", &dh],
        "t.toml:2:14: error: this is a DH table file",
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn limit_messages_use_the_files_degrees() {
    let dir = scratch("units");
    let p = write(&dir, "deg.toml", DEG_TABLE);
    let (code, _, err) = fkin(&["pose", "--dh", &p, "--q", "170,0", "--deg"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("joint 'q1' = 170° is outside its limits [-160°, 160°]"),
        "{err}"
    );
    // Radians on the command line, the file in degrees: still degrees.
    let err = fails_with(
        &["pose", "--dh", &p, "--q", "3,0", "--strict"],
        "joint 'q1' = 171.8873° is outside its limits [-160°, 160°] (--strict)",
    );
    assert!(!err.contains("2.79"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn angle_columns_in_the_other_unit_warn_with_their_line() {
    let dir = scratch("unit-warn");
    let rad = write(
        &dir,
        "rad.toml",
        &DEG_TABLE
            .replace("angles = \"degrees\"", "angles = \"radians\"")
            .replace("lower = -160\nupper = 160\n", ""),
    );
    let (code, _, err) = fkin(&["pose", "--dh", &rad]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("rad.toml:11:9: warning: alpha = -90 under angles = \"radians\" is -5156.6°"),
        "{err}"
    );
    let deg = write(
        &dir,
        "deg.toml",
        &DEG_TABLE.replace("alpha = -90", "alpha = -1.5708"),
    );
    let (code, _, err) = fkin(&["dh", "--dh", &deg]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: every non-zero alpha is a small fraction"),
        "{err}"
    );
    let (_, _, err) = fkin(&["dh", "--dh", &write(&dir, "ok.toml", DEG_TABLE)]);
    assert!(!err.contains("warning"), "{err}");
    // Limits and the base and tool rpy are angles too.
    let table =
        "convention = \"standard\"\nangles = \"radians\"\n[[joint]]\na = 1\nalpha = 0\nd = 0\n";
    for (extra, says) in [
        (
            "lower = -180\nupper = 180\n",
            "t.toml:7:9: warning: limit = -180 under angles = \"radians\" is -10313.2°",
        ),
        (
            "[base]\nrpy = [0, 0, 90]\n",
            "t.toml:8:7: warning: [base] rpy = 90 under angles = \"radians\"",
        ),
        (
            "[tool]\nrpy = [180, 0, 0]\n",
            "t.toml:8:7: warning: [tool] rpy = 180 under angles = \"radians\"",
        ),
    ] {
        let (code, _, err) = fkin(&[
            "pose",
            "--dh",
            &write(&dir, "t.toml", &format!("{table}{extra}")),
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains(says), "{extra}: {err}");
    }
    let deg = table.replace("radians", "degrees") + "lower = -3.14\nupper = 3.14\n";
    let (_, _, err) = fkin(&["pose", "--dh", &write(&dir, "t.toml", &deg)]);
    assert!(
        err.contains("warning: every non-zero limit is a small fraction (limit = -3.14)"),
        "{err}"
    );
    // And in a product-of-exponentials file: the home rpy and the limits.
    let poe = "frame = \"space\"\nangles = \"radians\"\n[home]\nxyz = [1, 0, 0]\nrpy = [0, 0, 90]\n[[joint]]\ntype = \"revolute\"\naxis = [0, 0, 1]\npoint = [0, 0, 0]\nlower = -170\nupper = 170\n";
    let (code, _, err) = fkin(&["pose", "--poe", &write(&dir, "p.toml", poe)]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("p.toml:5:7: warning: [home] rpy = 90 under angles = \"radians\""),
        "{err}"
    );
    assert!(
        err.contains("p.toml:10:9: warning: limit = -170 under angles = \"radians\""),
        "{err}"
    );
    let (_, _, err) = fkin(&[
        "pose",
        "--poe",
        &write(
            &dir,
            "p.toml",
            &poe.replace("90", "1.5").replace("170", "3"),
        ),
    ]);
    assert!(!err.contains("warning"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn range_options_follow_deg_and_warn_when_radians_look_like_degrees() {
    let (code, _, err) = fkin(&[
        "workspace",
        "--samples",
        "200",
        "--range",
        "q2=-90:90",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("--range 'q2=-90:90' is read in radians"),
        "{err}"
    );
    // Degrees by --deg or by a unit suffix sample exactly what radians do.
    let run = |range: &[&str]| {
        let mut all = vec![
            "workspace",
            "--samples",
            "200",
            "--quiet",
            "--format",
            "json",
        ];
        all.extend(range.iter());
        let (code, out, err) = fkin(&all);
        assert_eq!(code, 0, "{range:?}: {err}");
        assert!(!err.contains("read in radians"), "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v["bounding_box"].clone()
    };
    let radians = run(&["--range", "q2=1.5707963267948966:1.5707963267948966"]);
    assert_eq!(run(&["--range", "q2=90:90", "--deg"]), radians);
    assert_eq!(run(&["--range", "q2=90deg:90deg"]), radians);
    assert_ne!(run(&["--range", "q2=0:0"]), radians);
}

#[test]
fn outputs_never_replace_the_table_read() {
    let dir = scratch("outputs");
    let t = write(&dir, "t.toml", DEG_TABLE);
    let before = std::fs::read_to_string(&t).unwrap();
    for args in [
        vec!["dh", "--dh", &t, "-o", &t],
        vec!["dh", "detect", "--dh", &t, "--reference-dh", &t, "-o", &t],
        vec!["convert", &t, "--to", "dh", "--format", "toml", "-o", &t],
    ] {
        fails_with(&args, "would overwrite the input");
        assert_eq!(std::fs::read_to_string(&t).unwrap(), before, "{args:?}");
    }
    let out = dir.join("table.json");
    let o = out.to_str().unwrap();
    let (code, stdout, err) = fkin(&["dh", "--dh", &t, "--format", "json", "-o", o]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.is_empty());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["rows"].as_array().unwrap().len(), 2);
    // A failed run leaves no file behind.
    let missing = dir.join("never.txt");
    fails_with(
        &[
            "dh",
            "--dh",
            "no-such.toml",
            "-o",
            missing.to_str().unwrap(),
        ],
        "cannot read",
    );
    assert!(!missing.exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn missing_dh_keys_say_what_to_write() {
    // A hand-written table without its angle unit said only "missing field
    // `angles`", and a row without d only "missing field `d`".
    let dir = scratch("missing-keys");
    let no_unit = write(
        &dir,
        "no-unit.toml",
        "name = \"arm\"\nconvention = \"standard\"\n[[joint]]\na = 0.4\nalpha = 0\nd = 0\n",
    );
    let err = fails_with(&["pose", "--dh", &no_unit], "missing field `angles`");
    assert!(
        err.contains("angles = \"degrees\" or angles = \"radians\""),
        "{err}"
    );
    let no_d = write(
        &dir,
        "no-d.toml",
        "name = \"arm\"\nconvention = \"standard\"\nangles = \"degrees\"\n[[joint]]\na = 0.4\nalpha = 0\n",
    );
    let err = fails_with(&["pose", "--dh", &no_d], "missing field `d`");
    assert!(
        err.contains("needs alpha, a and d (write 0 for none)"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dh_lengths_in_millimetres_without_a_unit_warn() {
    // A textbook table copied in millimetres, no `lengths` line: it read as
    // an arm 700 m long, silently.
    let dir = scratch("mm");
    let body = "[[joint]]\na = 0\nalpha = 90\nd = 300\n\
                [[joint]]\na = 400\nalpha = 0\nd = 0\n";
    let head = "name = \"arm\"\nconvention = \"standard\"\nangles = \"degrees\"\n";
    let p = write(&dir, "mm.toml", &format!("{head}{body}"));
    let (code, _, err) = fkin(&["pose", "--dh", &p]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("mm.toml:7:5: warning: d = 300 is read as 300 m")
            && err.contains("lengths = \"millimetres\""),
        "{err}"
    );
    // Stating the unit, either one, silences it.
    for unit in ["millimetres", "metres"] {
        let p = write(
            &dir,
            "stated.toml",
            &format!("{head}lengths = \"{unit}\"\n{body}"),
        );
        let (code, _, err) = fkin(&["pose", "--dh", &p]);
        assert_eq!(code, 0, "{err}");
        assert!(!err.contains("warning"), "{unit}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_joint_setting_that_is_not_a_finite_number_is_named_as_written() {
    let err = fails_with(
        &["pose", "--joint", "q2=nan"],
        "--joint q2=nan: 'nan' is not a finite number; give q2 a finite value",
    );
    assert!(!err.contains("value 1"), "{err}");
    fails_with(
        &["pose", "--joint", "q2=-inf"],
        "--joint q2=-inf: '-inf' is not a finite number",
    );
    let err = fails_with(
        &["pose", "--joint", "q2=abc"],
        "--joint q2=abc: 'abc' is not a number",
    );
    assert!(!err.contains("value 1"), "{err}");
    fails_with(
        &["pose", "--joint", "q2=1,2"],
        "--joint 'q2=1,2': expected one number after '='",
    );
}

#[test]
fn joint_values_with_a_unit_say_to_use_deg() {
    // `--q 90deg,0` said only "is not a number"; now --q takes an angle's
    // unit as --joint and --range do, and a value that is no number says
    // both ways of giving degrees.
    let err = fails_with(
        &["pose", "--robot", "planar2", "--q", "90x,0"],
        "('90x') is not a number",
    );
    assert!(
        err.contains("revolute values in degrees with --deg or a unit (30deg)"),
        "{err}"
    );
    for args in [
        &["pose", "--robot", "planar2", "--joint", "q1=90deg"][..],
        &["pose", "--robot", "planar2", "--q", "90deg,0"][..],
    ] {
        let (code, out, err) = fkin(args);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("q = [1.570796, 0.000000]"), "{out}");
    }
}

#[test]
fn regression_not_utf8_is_located_alike_in_the_urdf_mjcf_and_sdformat_readers() {
    let dir = scratch("latin1-xml");
    let cases: [(&str, &[u8], &str, &str); 3] = [
        (
            "bad.urdf",
            b"<robot name=\"r\">\n  <link name=\"a\">\xff</link>\n</robot>\n",
            "2:18",
            "a URDF",
        ),
        (
            "bad.xml",
            b"<mujoco>\n  <worldbody>\xff</worldbody>\n</mujoco>\n",
            "2:14",
            "an MJCF file",
        ),
        (
            "bad.sdf",
            b"<sdf version=\"1.7\">\n  <model name=\"m\">\xff</model>\n</sdf>\n",
            "2:19",
            "an SDFormat file",
        ),
    ];
    for (name, bytes, at, what) in cases {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        let p = p.to_str().unwrap();
        let flag = match name {
            "bad.urdf" => "--urdf",
            "bad.xml" => "--mjcf",
            _ => "--sdf",
        };
        for args in [vec!["check", p], vec!["pose", flag, p]] {
            let err = fails_with(
                &args,
                &format!(
                    "{p}:{at}: error: byte 0xff is not UTF-8 text; save the file as UTF-8 \
                     ({what} is UTF-8 text)\n"
                ),
            );
            // One place, the real one; the line follows with a caret.
            assert!(!err.contains(":1:1:") && !err.contains("line 2"), "{err}");
            assert!(err.contains("\u{FFFD}<") && err.contains('^'), "{err}");
        }
    }
}

#[test]
fn a_file_that_is_not_utf8_is_an_error_at_its_first_bad_byte() {
    let dir = scratch("latin1");
    let p = dir.join("latin1.urdf");
    std::fs::write(&p, b"<robot name=\"r\">\n<link name=\"a\xe9\"/></robot>").unwrap();
    let p = p.to_str().unwrap();
    let err = fails_with(
        &["check", p],
        "latin1.urdf:2:14: error: byte 0xe9 is not UTF-8 text",
    );
    assert!(err.contains("save the file as UTF-8"), "{err}");
    let bin = dir.join("bin.dh.toml");
    std::fs::write(&bin, b"\x00\x01\x02\xff").unwrap();
    fails_with(
        &["pose", "--dh", bin.to_str().unwrap()],
        "this is not a text file",
    );
}

/// `fkin ARGS` with `input` on standard input.
fn fkin_stdin(args: &[&str], input: &[u8]) -> (i32, String, String) {
    use std::io::Write;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_fkin"))
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    // A reader that stops early closes the pipe: not an error here.
    let _ = stdin.write_all(input);
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn regression_a_file_on_standard_input_is_read_once_by_the_commands_that_look_at_its_format() {
    // `check` and `convert` look at a file's start to tell its format, then
    // read it: from a pipe, the second read used to get nothing ("the
    // document does not have a root node", "unknown file type").
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../fkin/tests/data");
    for (file, check_says, convert_to, convert_says) in [
        (
            "urdf/all_joint_types.urdf",
            "robot 'all_joint_types' (/dev/stdin)",
            "urdf",
            "<robot name=\"all_joint_types\">",
        ),
        (
            "mjcf/panda.xml",
            "MJCF model 'panda' (/dev/stdin)",
            "mdh",
            "panda: 7 joints (RRRRRRR), modified DH",
        ),
        (
            "sdf/two_link_arm_1_9.sdf",
            "model 'two_link_arm' (/dev/stdin, SDFormat 1.9)",
            "urdf",
            "<robot name=\"two_link_arm\">",
        ),
    ] {
        let bytes = std::fs::read(format!("{data}/{file}")).unwrap();
        let (code, out, err) = fkin_stdin(&["check", "/dev/stdin"], &bytes);
        assert_eq!(code, 0, "{file}: {err}");
        assert!(out.contains(check_says), "{file}: {out}");
        let (code, out, err) = fkin_stdin(&["convert", "/dev/stdin", "--to", convert_to], &bytes);
        assert_eq!(code, 0, "{file}: {err}");
        assert!(out.contains(convert_says), "{file}: {out}");
    }
    // A DH table, told from a POE file by its keys.
    let puma = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    let (code, out, err) = fkin_stdin(
        &["convert", "/dev/stdin", "--to", "urdf"],
        &std::fs::read(puma).unwrap(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("<robot name=\"puma560\">"), "{out}");
    // `check -` tells a DH table or POE file by its keys, as `check
    // /dev/stdin` does (it took them for XML: "the file is not XML").
    for (file, says) in [
        ("puma560.toml", "robot 'puma560' (-): a DH table"),
        ("mr-3r.toml", "(-): a product-of-exponentials file"),
    ] {
        let path = format!("{}/../../examples/{file}", env!("CARGO_MANIFEST_DIR"));
        let (code, out, err) = fkin_stdin(&["check", "-"], &std::fs::read(path).unwrap());
        assert_eq!(code, 0, "{file}: {err}");
        assert!(out.contains(says), "{file}: {out}");
    }
    // `-` is the standard input too, as `-o -` is the standard output.
    let bytes = std::fs::read(format!("{data}/urdf/all_joint_types.urdf")).unwrap();
    let (code, out, err) = fkin_stdin(&["check", "-"], &bytes);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("robot 'all_joint_types' (-)"), "{out}");
    // convert's positional input too ("'-' is neither a file nor a
    // built-in robot").
    let (code, out, err) = fkin_stdin(&["convert", "-", "--to", "urdf"], &bytes);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("<robot name=\"all_joint_types\">"), "{out}");
    let (code, out, err) = fkin_stdin(&["pose", "--urdf", "-", "--format", "json"], &bytes);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"robot\": \"all_joint_types\""), "{out}");
}

#[test]
fn a_missing_mjcf_or_sdf_file_is_one_line_not_a_made_up_place() {
    for (option, kind) in [("--mjcf", "MJCF file"), ("--sdf", "SDFormat file")] {
        let (code, _, err) = fkin(&["pose", option, "/nonexistent/robot.file"]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.starts_with(&format!(
                "fkin: error: cannot read {kind} '/nonexistent/robot.file': "
            )) && !err.contains(":1:1:"),
            "{err}"
        );
    }
}

#[test]
fn check_of_a_missing_file_names_a_format_only_when_the_name_does() {
    for (file, kind) in [
        ("/nonexistent/robot.xml", "robot file"),
        ("/nonexistent/robot", "robot file"),
        ("/nonexistent/robot.urdf", "URDF"),
        ("/nonexistent/robot.sdf", "SDFormat file"),
    ] {
        let (code, _, err) = fkin(&["check", file]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.starts_with(&format!("fkin: error: cannot read {kind} '{file}': ")),
            "{file}: {err}"
        );
    }
}

#[test]
fn an_infinite_range_bound_is_said_to_be_not_finite() {
    let (code, _, err) = fkin(&["workspace", "--range", "q1=-inf:1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("'-inf' is not a finite number"), "{err}");
}

#[test]
fn a_stream_past_64_mib_is_one_error_for_every_reader_not_a_parse_of_its_rest() {
    let mut big = b"<robot name=\"b\"><link name=\"a\"/>\n".to_vec();
    big.resize(65 << 20, b' ');
    big.extend_from_slice(b"</robot>\n");
    for args in [
        &["check", "-"][..],
        &["xacro", "-"],
        &["pose", "--urdf", "-"],
    ] {
        let (code, _, err) = fkin_stdin(args, &big);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains("more than 64 MiB from a stream"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn an_sdformat_include_of_an_endless_device_is_an_error() {
    let dir = std::env::temp_dir().join(format!("fkin-cli-zero-sdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("z.sdf");
    std::fs::write(
        &file,
        r#"<sdf version="1.9"><model name="top"><include><uri>/dev/zero</uri></include><link name="x"/></model></sdf>"#,
    )
    .unwrap();
    let (code, _, err) = fkin(&["check", &file.display().to_string()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("more than 64 MiB"), "{err}");
}

#[test]
fn an_mjcf_include_of_a_folder_says_so_not_that_it_is_missing() {
    let dir = std::env::temp_dir().join(format!("fkin-cli-mjcf-folder-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    let file = dir.join("m.xml");
    std::fs::write(
        &file,
        r#"<mujoco><include file="parts"/><worldbody/></mujoco>"#,
    )
    .unwrap();
    let (code, _, err) = fkin(&["check", &file.display().to_string()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is a folder, not a file"), "{err}");
}

#[test]
fn xacro_arguments_with_no_xacro_file_to_take_them_are_warned_about() {
    let (code, _, err) = fkin(&["pose", "--robot", "ur5", "q1:=0.5"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("q1:=0.5 ignored: no xacro file was read") && err.contains("--joint"),
        "{err}"
    );
    // `fkin check` counts it with the file's warnings, once (its summary
    // said "0 warnings" right after it).
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fkin/tests/data/urdf/two_link_arm.urdf"
    );
    let dh = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    for file in [urdf, dh] {
        let (code, out, err) = fkin(&["check", file, "foo:=1"]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(err.matches("foo:=1 ignored").count(), 1, "{err}");
        assert!(!out.contains("\n0 warnings"), "{out}");
        let (code, out, err) = fkin(&["check", "--format", "json", file, "foo:=1"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!(v["warnings"].to_string().contains("foo:=1 ignored"), "{v}");
    }
}

#[test]
fn a_negative_count_is_a_bad_value_not_an_unknown_option() {
    for (args, says) in [
        (
            vec!["workspace", "--samples", "-5"],
            "'-5' is not a whole number of samples",
        ),
        (
            vec!["bench", "--runs", "-3"],
            "invalid value '-3' for '--runs",
        ),
        (
            vec!["workspace", "--seed", "-1"],
            "invalid value '-1' for '--seed",
        ),
    ] {
        let err = fails_with(&args, says);
        assert!(!err.contains("unexpected argument"), "{err}");
    }
}

#[test]
fn degrees_typed_without_deg_get_the_hint_on_a_table_in_degrees() {
    let puma = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    // 90 read as radians is far outside ±160°; as degrees it is inside.
    let (code, _, err) = fkin(&["pose", "--dh", puma, "--q", "90,0,0,0,0,0"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("outside its limits") && err.contains("add --deg"),
        "{err}"
    );
    // 3 rad is outside as radians and would be inside as degrees, but it is
    // no full turn: no hint.
    let (_, _, err) = fkin(&["pose", "--dh", puma, "--q", "3,0,0,0,0,0"]);
    assert!(
        err.contains("outside its limits") && !err.contains("--deg"),
        "{err}"
    );
    let (_, _, err) = fkin(&["pose", "--dh", puma, "--q", "90,0,0,0,0,0", "--deg"]);
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn a_mimic_joint_past_its_own_limits_warns_and_strict_refuses() {
    let dir = scratch("mimic-limits");
    let urdf = write(
        &dir,
        "m.urdf",
        r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
          <mimic joint="j2" multiplier="2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
          <limit lower="0" upper="2" effort="1" velocity="1"/></joint></robot>"#,
    );
    let (code, _, err) = fkin(&["pose", "--urdf", &urdf, "--q", "0.9"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "mimic joint 'j1' (following 'j2') = 1.8 is outside its own limits [-1, 1] rad"
        ),
        "{err}"
    );
    fails_with(
        &["pose", "--urdf", &urdf, "--q", "0.9", "--strict"],
        "(--strict)",
    );
    let (_, _, err) = fkin(&["pose", "--urdf", &urdf, "--q", "0.4", "--strict"]);
    assert!(!err.contains("mimic"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_file_of_gigabytes_is_refused_before_it_is_read() {
    // A sparse 1.5 GiB file was read whole and then copied by the parser
    // that refused it (an abort when the memory ran out at 3 GiB).
    let d = scratch("huge");
    let big = d.join("big.urdf");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(3 << 29)
        .unwrap();
    let big = big.to_str().unwrap();
    for args in [
        vec!["check", big],
        vec!["pose", "--urdf", big],
        vec!["pose", "--dh", big],
        vec!["view", "--robot", "ur5", "--cloud", big],
    ] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("1.5 GiB, more than 1 GiB"), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_sdf_model_with_no_sdformat_file_is_said_to_be_ignored() {
    let dh = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/puma560.toml");
    for args in [
        vec!["pose", "--robot", "ur5", "--sdf-model", "zz"],
        vec!["pose", "--dh", dh, "--sdf-model", "zz"],
        vec!["check", "--sdf-model", "zz", dh],
    ] {
        let (code, _, err) = fkin(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(
            err.contains("--sdf-model zz ignored: no SDFormat file was read"),
            "{args:?}: {err}"
        );
    }
}
