//! The SDFormat reader: each rule of the format against poses worked out
//! by hand (or by the same robot read from URDF), both the 1.4–1.6 and the
//! 1.7+ semantics, and errors with their file:line:column.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

use fkin::math::{Rotation, Transform};
use fkin::random::SplitMix64;
use fkin::sdf::{self, ErrorKind, Options, Sdf, WarningKind};
use fkin::{forward_kinematics_frames, Data, Model};

use crate::common::assert_close;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn read(text: &str) -> Sdf {
    sdf::parse_str(text, "t.sdf", &Options::default())
        .unwrap_or_else(|e| panic!("{}", e.with_source()))
}

fn fails(text: &str) -> sdf::SdfError {
    match sdf::parse_str(text, "t.sdf", &Options::default()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

fn pose(model: &Model, q: &[f64], frame: &str) -> Transform {
    let mut data = Data::new(model);
    forward_kinematics_frames(model, &mut data, q).unwrap();
    let id = model
        .frame_id(frame)
        .unwrap_or_else(|| panic!("no frame {frame}"));
    *data.frame(id).unwrap()
}

fn random_q(rng: &mut SplitMix64, n: usize) -> Vec<f64> {
    (0..n).map(|_| (rng.next_f64() * 2.0 - 1.0) * PI).collect()
}

fn at(e: &sdf::SdfError) -> (usize, usize) {
    (e.location.line, e.location.column)
}

/// A fresh folder under the system's temporary folder.
fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fkin-sdf-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_same_arm_in_urdf_and_in_sdformat_1_6_and_1_9_gives_the_same_poses() {
    let (text, _) = (
        std::fs::read_to_string(data_dir().join("urdf/two_link_arm.urdf")).unwrap(),
        (),
    );
    let urdf = fkin::urdf::load_model(&text, "two_link_arm.urdf", &Default::default()).unwrap();
    let mut rng = SplitMix64::new(14);
    for file in ["two_link_arm_1_6.sdf", "two_link_arm_1_9.sdf"] {
        let s = sdf::load_file(&data_dir().join("sdf").join(file), &Options::default()).unwrap();
        let names: Vec<&str> = s
            .model
            .variables()
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        assert_eq!(names, ["joint1", "joint2"], "{file}");
        for _ in 0..50 {
            let q = random_q(&mut rng, 2);
            for link in ["base_link", "link1", "link2"] {
                assert_close(
                    &pose(&s.model, &q, link),
                    &pose(&urdf, &q, link),
                    1e-12,
                    &format!("{file} {link} at {q:?}"),
                );
            }
        }
        assert!(s.closures.is_empty());
    }
}

#[test]
fn a_frame_attached_to_a_link_moves_with_it_at_its_degrees_pose() {
    let s = sdf::load_file(
        &data_dir().join("sdf/two_link_arm_1_9.sdf"),
        &Options::default(),
    )
    .unwrap();
    let q = [0.4, -1.1];
    let expected =
        pose(&s.model, &q, "link2") * Transform::new(Rotation::rot_z(FRAC_PI_2), [0.0, 0.0, 0.25]);
    assert_close(&pose(&s.model, &q, "tool"), &expected, 1e-15, "tool");
}

/// A revolute joint whose child link is turned, in each version's rules:
/// the axis `0 0 1` is the model's z in 1.4 (and 1.5–1.6 with
/// use_parent_model_frame, and 1.7+ expressed_in="__model__"), the child's
/// z (the joint frame) otherwise.
fn turned(version: &str, axis: &str) -> String {
    format!(
        r#"<sdf version="{version}"><model name="m">
  <pose>1 2 3 0 0 {FRAC_PI_2}</pose>
  <link name="a"/>
  <link name="c"><pose>0 0 0 {FRAC_PI_2} 0 0</pose></link>
  <link name="d"><pose>1 0 0 0 0 0</pose></link>
  <joint name="j" type="continuous"><parent>a</parent><child>c</child>{axis}</joint>
  <joint name="k" type="fixed"><parent>c</parent><child>d</child></joint>
</model></sdf>"#
    )
}

#[test]
fn axes_are_in_the_model_frame_in_1_4_and_on_request_and_in_the_joint_frame_otherwise() {
    let model_z = "<axis><xyz>0 0 1</xyz></axis>";
    let q = 0.7;
    // World: the model frame is Rz(π/2) at (1, 2, 3); c is Rx(π/2) in it.
    let r0 = Rotation::rot_z(FRAC_PI_2) * Rotation::rot_x(FRAC_PI_2);
    let c0 = [1.0, 2.0, 3.0];
    // d sits 1 m along the model's x, i.e. along the world's y, from c.
    let d_offset = [0.0, 1.0, 0.0];
    let expect = |axis_world: [f64; 3]| {
        let r = Rotation::from_axis_angle(axis_world, q);
        let c = Transform::new(r * r0, c0);
        let off = r.apply(d_offset);
        let d = Transform::new(
            r * Rotation::rot_z(FRAC_PI_2),
            [c0[0] + off[0], c0[1] + off[1], c0[2] + off[2]],
        );
        (c, d)
    };
    // The child's z in the world: Rz(π/2)·Rx(π/2)·z = x.
    let cases = [
        (turned("1.4", model_z), [0.0, 0.0, 1.0]),
        (turned("1.6", model_z), [1.0, 0.0, 0.0]),
        (
            turned(
                "1.5",
                "<axis><xyz>0 0 1</xyz><use_parent_model_frame>true</use_parent_model_frame></axis>",
            ),
            [0.0, 0.0, 1.0],
        ),
        (turned("1.7", model_z), [1.0, 0.0, 0.0]),
        (
            turned("1.8", r#"<axis><xyz expressed_in="__model__">0 0 1</xyz></axis>"#),
            [0.0, 0.0, 1.0],
        ),
        (
            turned("1.9", r#"<axis><xyz expressed_in="d">0 0 1</xyz></axis>"#),
            [0.0, 0.0, 1.0],
        ),
    ];
    for (i, (text, axis)) in cases.iter().enumerate() {
        let s = read(text);
        let (c, d) = expect(*axis);
        assert_close(
            &pose(&s.model, &[q], "c"),
            &c,
            1e-14,
            &format!("case {i} c"),
        );
        assert_close(
            &pose(&s.model, &[q], "d"),
            &d,
            1e-14,
            &format!("case {i} d"),
        );
        assert!(
            s.warnings
                .iter()
                .any(|w| matches!(&w.kind, WarningKind::FixedRoots(l) if l == &["a".to_string()])),
            "case {i}: {:?}",
            s.warnings
        );
    }
}

#[test]
fn joint_poses_are_relative_to_the_child_link_before_1_7_and_by_default_after() {
    // The joint frame 1 m along y from the child at (1, 0, 0): a quarter
    // turn about z through (1, 1, 0) takes the child to (2, 1, 0).
    for version in ["1.6", "1.7"] {
        let s = read(&format!(
            r#"<sdf version="{version}"><model name="m"><link name="a"/>
              <link name="c"><pose>1 0 0 0 0 0</pose></link>
              <joint name="j" type="revolute"><pose>0 1 0 0 0 0</pose><parent>a</parent><child>c</child>
                <axis><xyz>0 0 1</xyz></axis></joint></model></sdf>"#
        ));
        let expected = Transform::new(Rotation::rot_z(FRAC_PI_2), [2.0, 1.0, 0.0]);
        assert_close(
            &pose(&s.model, &[FRAC_PI_2], "c"),
            &expected,
            1e-15,
            version,
        );
    }
    // 1.7: relative_to another frame.
    let s = read(
        r#"<sdf version="1.7"><model name="m"><link name="a"><pose>0 0 5 0 0 0</pose></link>
          <link name="c"><pose>1 0 0 0 0 0</pose></link>
          <joint name="j" type="revolute"><pose relative_to="a">1 1 -5 0 0 0</pose><parent>a</parent><child>c</child>
            <axis><xyz>0 0 1</xyz></axis></joint></model></sdf>"#,
    );
    let expected = Transform::new(Rotation::rot_z(FRAC_PI_2), [2.0, 1.0, 0.0]);
    assert_close(
        &pose(&s.model, &[FRAC_PI_2], "c"),
        &expected,
        1e-15,
        "relative_to a",
    );
}

#[test]
fn universal_and_revolute2_joints_turn_about_axis_then_axis2_in_that_order() {
    for kind in ["universal", "revolute2"] {
        let s = read(&format!(
            r#"<sdf version="1.9"><model name="m"><link name="a"/><link name="c"><pose>0 0 1 0 0 0</pose></link>
              <joint name="u" type="{kind}"><pose>0 0 -1 0 0 0</pose><parent>a</parent><child>c</child>
                <axis><xyz>1 0 0</xyz></axis><axis2><xyz>0 1 0</xyz></axis2></joint></model></sdf>"#
        ));
        let names: Vec<&str> = s
            .model
            .variables()
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        assert_eq!(names, ["u", "u::axis2"], "{kind}");
        let (q1, q2) = (0.3, -0.8);
        let r = Rotation::rot_x(q1) * Rotation::rot_y(q2);
        let expected = Transform::new(r, r.apply([0.0, 0.0, 1.0]));
        assert_close(&pose(&s.model, &[q1, q2], "c"), &expected, 1e-15, kind);
        assert!(s.model.frame_id("u::intermediate").is_some());
        assert_eq!(
            s.tree.last().unwrap().joint,
            Some((
                "u".to_string(),
                if kind == "universal" {
                    "universal"
                } else {
                    "revolute2"
                }
            ))
        );
    }
}

#[test]
fn a_universal_joint_with_parallel_axes_is_warned_about() {
    // Both axes 0 0 1: two variables for one turn, accepted without a word.
    for (axis2, warned) in [("0 0 1", true), ("0 0 -2", true), ("0 1 0", false)] {
        let s = read(&format!(
            r#"<sdf version="1.9"><model name="m"><link name="a"/><link name="c"/>
              <joint name="u" type="universal"><parent>a</parent><child>c</child>
                <axis><xyz>0 0 1</xyz></axis><axis2><xyz>{axis2}</xyz></axis2></joint></model></sdf>"#
        ));
        let said = s
            .warnings
            .iter()
            .any(|w| w.to_string().contains("<axis> and <axis2> are parallel"));
        assert_eq!(said, warned, "{axis2}: {:?}", s.warnings);
    }
}

#[test]
fn a_screw_joint_advances_minus_one_over_thread_pitch_per_radian() {
    // Gazebo's thread_pitch: radians per metre, positive for a left-handed
    // thread: -10 rad/m is a right-handed 0.1 m per radian.
    let s = read(
        r#"<sdf version="1.6"><model name="m"><link name="a"/><link name="c"/>
          <joint name="s" type="screw"><parent>a</parent><child>c</child><thread_pitch>-10</thread_pitch>
            <axis><xyz>0 0 1</xyz></axis></joint></model></sdf>"#,
    );
    let expected = Transform::new(Rotation::rot_z(2.0), [0.0, 0.0, 0.2]);
    assert_close(&pose(&s.model, &[2.0], "c"), &expected, 1e-15, "screw");
}

#[test]
fn limits_and_mimic_are_read_from_the_axis() {
    let s = read(
        r#"<sdf version="1.9"><model name="m"><link name="a"/><link name="b"/><link name="c"/>
          <joint name="lead" type="revolute"><parent>a</parent><child>b</child>
            <axis><xyz>0 0 1</xyz><limit><lower>-0.5</lower><upper>1.5</upper></limit></axis></joint>
          <joint name="follow" type="revolute"><parent>a</parent><child>c</child>
            <axis><xyz>0 0 1</xyz><mimic joint="lead"><multiplier>2</multiplier><offset>0.1</offset><reference>0.25</reference></mimic></axis></joint>
          </model></sdf>"#,
    );
    assert_eq!(s.model.nq(), 1);
    let v = &s.model.variables()[0];
    assert_eq!((v.lower, v.upper), (-0.5, 1.5));
    // follower = 2 · (0.75 − 0.25) + 0.1 = 1.1
    let expected = Transform::from_rotation(Rotation::rot_z(1.1));
    assert_close(&pose(&s.model, &[0.75], "c"), &expected, 1e-15, "mimic");
}

#[test]
fn a_closed_chain_is_a_tree_plus_named_loop_closures() {
    // A four-bar: a → b → c, a → d → c; the second joint into c closes it.
    let s = read(
        r#"<sdf version="1.7"><model name="four_bar">
          <link name="a"/><link name="b"><pose>0 1 0 0 0 0</pose></link>
          <link name="c"><pose>1 1 0 0 0 0</pose></link><link name="d"><pose>1 0 0 0 0 0</pose></link>
          <joint name="ab" type="revolute"><parent>a</parent><child>b</child><axis><xyz>0 0 1</xyz></axis></joint>
          <joint name="bc" type="revolute"><parent>b</parent><child>c</child><axis><xyz>0 0 1</xyz></axis></joint>
          <joint name="ad" type="revolute"><parent>a</parent><child>d</child><axis><xyz>0 0 1</xyz></axis></joint>
          <joint name="dc" type="revolute"><parent>d</parent><child>c</child><axis><xyz>0 0 1</xyz></axis></joint>
          </model></sdf>"#,
    );
    let names: Vec<&str> = s
        .model
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(names, ["ab", "bc", "ad"]);
    assert_eq!(s.closures.len(), 1);
    let c = &s.closures[0];
    assert_eq!(
        (c.joint.as_str(), c.parent.as_str(), c.child.as_str()),
        ("dc", "d", "c")
    );
    assert_eq!(c.location.line, 7);
    assert!(s
        .warnings
        .iter()
        .any(|w| matches!(&w.kind, WarningKind::LoopClosure { joint, .. } if joint == "dc")));
}

#[test]
fn a_static_model_reads_its_joints_as_fixed_and_says_so() {
    let s = read(
        r#"<sdf version="1.6"><model name="m"><static>true</static><link name="a"/><link name="b"><pose>0 0 1 0 0 0</pose></link>
          <joint name="j" type="revolute"><parent>a</parent><child>b</child><axis><xyz>0 0 1</xyz></axis></joint>
          </model></sdf>"#,
    );
    assert_eq!(s.model.nq(), 0);
    assert_close(
        &pose(&s.model, &[], "b"),
        &Transform::trans_z(1.0),
        0.0,
        "b",
    );
    assert!(s
        .warnings
        .iter()
        .any(|w| matches!(&w.kind, WarningKind::StaticJoints { joints, .. } if joints == &["j".to_string()])));
}

const NESTED: &str = r#"<sdf version="1.8"><model name="robot">
  <link name="base"/>
  <model name="arm">
    <pose>1 0 0 0 0 1.5707963267948966</pose>
    <link name="l"><pose>1 0 0 0 0 0</pose></link>
    <frame name="tip" attached_to="l"><pose>0 0 1 0 0 0</pose></frame>
  </model>
  <joint name="j" type="revolute">
    <parent>base</parent><child>arm::l</child>
    <axis><xyz expressed_in="arm::__model__">1 0 0</xyz></axis>
  </joint>
</model></sdf>"#;

#[test]
fn nested_models_scope_their_names_and_place_their_frames() {
    let s = read(NESTED);
    // arm at (1, 0, 0) turned a quarter about z; l 1 m along arm's x: (1, 1, 0).
    let l0 = Transform::new(Rotation::rot_z(FRAC_PI_2), [1.0, 1.0, 0.0]);
    assert_close(&pose(&s.model, &[0.0], "arm::l"), &l0, 1e-15, "l at 0");
    // The axis is arm's x = the world's y, through l's origin.
    let q = 0.6;
    let r = Rotation::rot_y(q);
    let l = Transform::new(r * Rotation::rot_z(FRAC_PI_2), [1.0, 1.0, 0.0]);
    assert_close(&pose(&s.model, &[q], "arm::l"), &l, 1e-15, "l at q");
    let tip = l * Transform::trans_z(1.0);
    assert_close(&pose(&s.model, &[q], "arm::tip"), &tip, 1e-15, "tip");
}

fn write(dir: &Path, rel: &str, text: &str) -> PathBuf {
    let p = dir.join(rel);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(&p, text).unwrap();
    p
}

const ARM_1_6: &str = r#"<?xml version="1.0"?>
<sdf version="1.6"><model name="arm">
  <pose>5 5 5 0 0 0</pose>
  <link name="base"/>
  <link name="l"><pose>0 0 1 0 0 0</pose></link>
  <joint name="j" type="revolute"><parent>base</parent><child>l</child><axis><xyz>1 0 0</xyz></axis></joint>
</model></sdf>"#;

#[test]
fn includes_resolve_model_uris_through_model_config_with_name_and_pose_overrides() {
    let dir = temp_dir("include");
    write(
        &dir,
        "models/arm/model.config",
        r#"<?xml version="1.0"?><model><name>arm</name>
          <sdf version="1.5">old.sdf</sdf><sdf version="1.6">arm.sdf</sdf><sdf version="1.11">new.sdf</sdf></model>"#,
    );
    write(&dir, "models/arm/arm.sdf", ARM_1_6);
    // Gazebo's sun: an included <light>, no model to choose.
    write(
        &dir,
        "models/sun/model.sdf",
        r#"<sdf version="1.6"><light name="sun" type="directional"/></sdf>"#,
    );
    let top = write(
        &dir,
        "world.sdf",
        r#"<sdf version="1.9"><world name="w">
          <include><uri>model://sun</uri></include>
          <model name="ground"><static>true</static><link name="g"/></model>
          <model name="robot">
            <link name="torso"/>
            <include><uri>model://arm</uri><name>left</name><pose>0 1 0 0 0 0</pose></include>
            <include><uri>model://arm</uri><name>right</name><pose relative_to="left">0 -2 0 0 0 0</pose></include>
            <joint name="lj" type="fixed"><parent>torso</parent><child>left::base</child></joint>
          </model></world></sdf>"#,
    );
    let options = Options::with_paths([dir.join("models")]).with_model("robot");
    let s = sdf::load_file(&top, &options).unwrap_or_else(|e| panic!("{}", e.with_source()));
    let names: Vec<&str> = s
        .model
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(names, ["left::j", "right::j"]);
    let q = [0.5, -0.25];
    // left at (0, 1, 0) (the include's pose replaces the model's), l 1 m up,
    // turning about x through its own origin (the 1.6 joint frame is the
    // child's).
    let left = Transform::new(Rotation::rot_x(0.5), [0.0, 1.0, 1.0]);
    assert_close(&pose(&s.model, &q, "left::l"), &left, 1e-15, "left");
    let right = Transform::new(Rotation::rot_x(-0.25), [0.0, -1.0, 1.0]);
    assert_close(&pose(&s.model, &q, "right::l"), &right, 1e-15, "right");
    assert_eq!(s.files.len(), 3);
    // Without a model chosen the world is ambiguous; the error names the models.
    let e = sdf::load_file(&top, &Options::with_paths([dir.join("models")])).unwrap_err();
    assert!(
        matches!(&*e.kind, ErrorKind::SeveralModels(m) if m == &["ground", "robot"]),
        "{e}"
    );
    // Without the path the URI is unresolved, at the <uri>.
    let e = sdf::load_file(&top, &Options::default().with_model("robot")).unwrap_err();
    assert!(matches!(&*e.kind, ErrorKind::Unresolved { .. }), "{e}");
    assert_eq!(e.location.line, 2, "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_error_in_an_included_file_is_located_there_with_the_include_chain() {
    let dir = temp_dir("chain");
    write(
        &dir,
        "bad.sdf",
        "<sdf version=\"1.7\">\n<model name=\"bad\">\n  <link name=\"l\"><pose>0 0 x 0 0 0</pose></link>\n</model></sdf>",
    );
    let top = write(
        &dir,
        "top.sdf",
        "<sdf version=\"1.7\"><model name=\"m\">\n<link name=\"a\"/>\n  <include><uri>bad.sdf</uri></include>\n</model></sdf>",
    );
    let e = sdf::load_file(&top, &Options::default()).unwrap_err();
    assert!(
        matches!(&*e.kind, ErrorKind::BadNumber { token, .. } if token == "x"),
        "{e}"
    );
    assert!(e.location.file.ends_with("bad.sdf"), "{e}");
    assert_eq!(at(&e), (3, 28));
    assert_eq!(e.included_from.len(), 1);
    assert!(e.included_from[0].file.ends_with("top.sdf"));
    assert_eq!(e.included_from[0].line, 3);
    assert!(e.to_string().contains("included from"), "{e}");
    // A cycle: a includes b includes a.
    write(
        &dir,
        "a.sdf",
        r#"<sdf version="1.7"><model name="a"><link name="x"/><include><uri>b.sdf</uri></include></model></sdf>"#,
    );
    write(
        &dir,
        "b.sdf",
        r#"<sdf version="1.7"><model name="b"><link name="y"/><include><uri>a.sdf</uri></include></model></sdf>"#,
    );
    let e = sdf::load_file(&dir.join("a.sdf"), &Options::default()).unwrap_err();
    match &*e.kind {
        ErrorKind::IncludeCycle(chain) => assert_eq!(chain.len(), 3, "{chain:?}"),
        other => panic!("{other}"),
    }
    assert!(e.location.file.ends_with("b.sdf"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn regression_a_file_that_is_not_utf8_is_an_error_at_its_first_bad_byte() {
    let dir = temp_dir("latin1");
    let bad = dir.join("bad.sdf");
    std::fs::write(
        &bad,
        b"<sdf version=\"1.7\">\n  <model name=\"m\">\xff<link name=\"l\"/></model>\n</sdf>\n",
    )
    .unwrap();
    let e = sdf::load_file(&bad, &Options::default()).unwrap_err();
    assert_eq!(at(&e), (2, 19), "{e}");
    assert_eq!(
        e.to_string(),
        format!(
            "{}:2:19: error: byte 0xff is not UTF-8 text; save the file as UTF-8 \
             (an SDFormat file is UTF-8 text)",
            bad.display()
        )
    );
    let shown = e.with_source();
    assert!(
        shown.contains("\n    2 |   <model name=\"m\">\u{FFFD}<link"),
        "{shown}"
    );
    // In an included file: at its bad byte there, with the include chain.
    let top = write(
        &dir,
        "top.sdf",
        "<sdf version=\"1.7\"><model name=\"top\">\n<link name=\"a\"/>\n  <include><uri>bad.sdf</uri></include>\n</model></sdf>",
    );
    let e = sdf::load_file(&top, &Options::default()).unwrap_err();
    assert!(e.location.file.ends_with("bad.sdf"), "{e}");
    assert_eq!(at(&e), (2, 19), "{e}");
    assert!(matches!(&*e.kind, ErrorKind::NotUtf8(_)), "{e}");
    assert_eq!(e.included_from.len(), 1, "{e}");
    assert!(e.included_from[0].file.ends_with("top.sdf"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_ball_joint_turns_the_child_about_the_joint_frame_by_its_quaternion() {
    // The joint frame 1 m along y from the child at (1, 0, 0) (1.6: relative
    // to the child); q = x y z w of a rotation.
    let s = read(
        r#"<sdf version="1.6"><model name="m"><link name="a"/>
          <link name="c"><pose>1 0 0 0 0 0</pose></link>
          <joint name="shoulder" type="ball"><pose>0 1 0 0 0 0</pose><parent>a</parent><child>c</child></joint>
          </model></sdf>"#,
    );
    let names: Vec<&str> = s
        .model
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        names,
        ["shoulder.qx", "shoulder.qy", "shoulder.qz", "shoulder.qw"]
    );
    let h = FRAC_PI_2 / 2.0;
    let quarter = [0.0, 0.0, h.sin(), h.cos()];
    let expected = Transform::new(Rotation::rot_z(FRAC_PI_2), [2.0, 1.0, 0.0]);
    assert_close(
        &pose(&s.model, &quarter, "c"),
        &expected,
        1e-15,
        "quarter turn",
    );
    // Any rotation: about the unit axis n by θ, through the pivot (1, 1, 0).
    let mut rng = SplitMix64::new(9);
    for _ in 0..20 {
        let n = fkin::math::normalize([
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ])
        .unwrap();
        let theta = rng.uniform(-PI, PI);
        let (sn, cs) = (theta / 2.0).sin_cos();
        let q = [n[0] * sn, n[1] * sn, n[2] * sn, cs];
        let r = Rotation::from_axis_angle(n, theta);
        let off = r.apply([0.0, -1.0, 0.0]);
        let expected = Transform::new(r, [1.0 + off[0], 1.0 + off[1], off[2]]);
        assert_close(&pose(&s.model, &q, "c"), &expected, 1e-14, "ball");
    }
    assert_eq!(s.joint_counts, [("ball", 1)]);
}

#[test]
fn bad_files_are_located_errors() {
    type Case = (&'static str, (usize, usize), fn(&ErrorKind) -> bool);
    let cases: &[Case] = &[
        // A file cut short: where its text ends, not 1:1.
        (
            "<sdf version=\"1.9\">\n  <model name=\"m\">\n    <link name=\"a\"/>\n",
            (3, 21),
            |k| matches!(k, ErrorKind::Xml(m) if m.contains("never closed")),
        ),
        (
            "<sdf version=\"1.7\"><model name=\"m\"><link name=\"a\"/>\n<joint name=\"j\" type=\"revolute\"><parent>a</parent><child>bb</child></joint></model></sdf>",
            (2, 58),
            |k| matches!(k, ErrorKind::UnknownFrame { role: "child", name, .. } if name == "bb"),
        ),
        (
            "<sdf version=\"1.7\"><model name=\"m\">\n<link name=\"a\"><pose relative_to=\"b\"/></link>\n<link name=\"b\"><pose relative_to=\"a\"/></link></model></sdf>",
            (2, 1),
            |k| matches!(k, ErrorKind::FrameCycle("relative_to", names) if names.len() == 3),
        ),
        (
            "<sdf version=\"2.0\"><model name=\"m\"/></sdf>",
            (1, 15),
            |k| matches!(k, ErrorKind::UnsupportedVersion(v) if v == "2.0"),
        ),
        (
            "<sdf version=\"1.6\"><model name=\"m\">\n  <link name=\"world\"/></model></sdf>",
            (2, 15),
            |k| matches!(k, ErrorKind::ReservedName { what: "link", .. }),
        ),
        (
            "<sdf version=\"1.6\"><model name=\"m\"><link name=\"a\"><pose>1 2 3</pose></link></model></sdf>",
            (1, 51),
            |k| matches!(k, ErrorKind::WrongCount { found: 3, .. }),
        ),
        (
            "<sdf version=\"1.9\"><model name=\"m\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"hinge\"><parent>a</parent><child>b</child></joint></model></sdf>",
            (1, 90),
            |k| matches!(k, ErrorKind::UnknownJointType { kind, .. } if kind == "hinge"),
        ),
        (
            "<sdf version=\"1.9\"><model name=\"m\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"revolute\"><parent>a</parent><child>b</child><axis><xyz>0 0 0</xyz></axis></joint></model></sdf>",
            (1, 140),
            |k| matches!(k, ErrorKind::ZeroAxis { .. }),
        ),
        (
            "<robot name=\"r\"/>",
            (1, 1),
            |k| matches!(k, ErrorKind::NotSdf(r) if r == "robot"),
        ),
        (
            "<sdf version=\"1.7\"><model name=\"m\"><link name=\"a\"/><link name=\"a\"/></model></sdf>",
            (1, 52),
            |k| matches!(k, ErrorKind::DuplicateName { .. }),
        ),
    ];
    for (text, place, check) in cases {
        let e = fails(text);
        assert!(check(&e.kind), "{text}\n→ {e}");
        assert_eq!(at(&e), *place, "{text}\n→ {}", e.with_source());
    }
}

#[test]
fn regression_deeply_nested_elements_are_an_error_not_a_stack_overflow() {
    let text = format!(
        "<sdf version=\"1.7\"><model name=\"m\">{}</model></sdf>",
        "<a>".repeat(100_000)
    );
    let e = fails(&text);
    assert!(matches!(&*e.kind, ErrorKind::TooDeep(_)), "{e}");
    // Nested models as deep as allowed read (and name their scopes).
    let mut t = String::from("<sdf version=\"1.7\"><model name=\"m\"><link name=\"l\"/>");
    for i in 0..50 {
        t.push_str(&format!("<model name=\"n{i}\"><link name=\"l\"/>"));
    }
    t.push_str(&"</model>".repeat(51));
    t.push_str("</sdf>");
    let s = read(&t);
    assert_eq!(s.links, 51);
    // A file that includes itself through a chain of nested models stops
    // at the include cycle; one nesting models too deep stops at the depth.
    let mut t = String::from("<sdf version=\"1.7\"><model name=\"m\"><link name=\"l\"/>");
    for i in 0..70 {
        t.push_str(&format!("<model name=\"n{i}\"><link name=\"l\"/>"));
    }
    t.push_str(&"</model>".repeat(71));
    t.push_str("</sdf>");
    let e = fails(&t);
    assert!(matches!(&*e.kind, ErrorKind::TooDeep(64)), "{e}");
}

#[test]
fn a_world_model_is_chosen_by_name_and_a_wrong_name_lists_the_candidates() {
    let text = r#"<sdf version="1.6"><world name="w">
      <model name="a"><pose>0 0 1 0 0 0</pose><link name="l"/></model>
      <model name="b"><pose>0 0 2 0 0 0</pose><link name="l"/></model></world></sdf>"#;
    let s = sdf::parse_str(text, "w.sdf", &Options::default().with_model("b")).unwrap();
    assert_close(
        &pose(&s.model, &[], "l"),
        &Transform::trans_z(2.0),
        0.0,
        "b",
    );
    let e = sdf::parse_str(text, "w.sdf", &Options::default().with_model("c")).unwrap_err();
    assert!(
        matches!(&*e.kind, ErrorKind::NoSuchModel { candidates, .. } if candidates == &["a", "b"]),
        "{e}"
    );
}

#[test]
fn a_frame_on_the_model_frame_rides_on_the_canonical_link() {
    // canonical_link="b": the model frame (and frames attached to it) move
    // with b, though b is not the first link.
    let text = r#"<sdf version="1.8"><model name="m" canonical_link="b">
      <link name="a"/><link name="b"><pose>0 0 1 0 0 0</pose></link>
      <joint name="j" type="revolute"><parent>a</parent><child>b</child><axis><xyz>1 0 0</xyz></axis></joint>
      <frame name="f"><pose>0 1 0 0 0 0</pose></frame>
    </model></sdf>"#;
    let s = read(text);
    let q = 0.5;
    // f is 1 m along y from the model origin; b turns about x through (0, 0, 1).
    let b = Transform::new(Rotation::rot_x(q), [0.0, 0.0, 1.0]);
    let f0 = Transform::trans_y(1.0);
    let expected = b * (Transform::trans_z(1.0).inverse() * f0);
    assert_close(&pose(&s.model, &[q], "f"), &expected, 1e-15, "f on b");
    // Without canonical_link the first link (a, fixed) carries it.
    let s = read(&text.replace(" canonical_link=\"b\"", ""));
    assert_close(&pose(&s.model, &[q], "f"), &f0, 1e-15, "f on a");
}

#[test]
fn an_include_can_make_a_model_static() {
    let dir = temp_dir("static");
    write(&dir, "arm.sdf", ARM_1_6);
    let top = write(
        &dir,
        "top.sdf",
        r#"<sdf version="1.7"><model name="m"><link name="t"/>
          <include><uri>arm.sdf</uri><static>true</static></include></model></sdf>"#,
    );
    let s = sdf::load_file(&top, &Options::default()).unwrap();
    assert_eq!(s.model.nq(), 0);
    assert!(s
        .warnings
        .iter()
        .any(|w| matches!(&w.kind, WarningKind::StaticJoints { model, .. } if model == "arm")));
    // The include's pose replaced nothing here: the arm keeps its own.
    assert_close(
        &pose(&s.model, &[], "arm::l"),
        &Transform::from_translation([5.0, 5.0, 6.0]),
        1e-15,
        "arm::l",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn with_a_floating_base_free_links_take_their_world_pose_from_q() {
    let text = r#"<sdf version="1.7"><model name="m"><pose>0 0 3 0 0 0</pose>
      <link name="body"><pose>1 0 0 0 0 0</pose></link><link name="arm"><pose>1 0 1 0 0 0</pose></link>
      <joint name="j" type="revolute"><parent>body</parent><child>arm</child><axis><xyz>0 1 0</xyz></axis></joint>
      <model name="crate"><static>true</static><link name="box"/></model>
    </model></sdf>"#;
    let s = sdf::parse_str(text, "t.sdf", &Options::default().with_floating_base()).unwrap();
    let names: Vec<&str> = s
        .model
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "world_to_body.x",
            "world_to_body.y",
            "world_to_body.z",
            "world_to_body.qx",
            "world_to_body.qy",
            "world_to_body.qz",
            "world_to_body.qw",
            "j"
        ]
    );
    // The static crate stays fixed where the file puts it.
    assert!(s.warnings.iter().any(
        |w| matches!(&w.kind, WarningKind::FixedRoots(l) if l == &["crate::box".to_string()])
    ));
    let h = FRAC_PI_2 / 2.0;
    let q = [0.5, -0.5, 2.0, 0.0, 0.0, h.sin(), h.cos(), 0.3];
    let body = Transform::new(Rotation::rot_z(FRAC_PI_2), [0.5, -0.5, 2.0]);
    assert_close(&pose(&s.model, &q, "body"), &body, 1e-15, "body");
    // The joint frame is the child's (1.7 default): arm turns about its own origin.
    let arm = body * Transform::trans_z(1.0) * Transform::rot_y(0.3);
    assert_close(&pose(&s.model, &q, "arm"), &arm, 1e-15, "arm");
    assert_close(
        &pose(&s.model, &q, "crate::box"),
        &Transform::trans_z(3.0),
        1e-15,
        "crate",
    );
}

#[test]
fn an_axis_of_huge_or_tiny_length_is_a_direction_not_zero() {
    // `0 0 1e160` squared overflows, `0 0 1e-160` squared underflows: both
    // were "<axis><xyz> is zero"; the MJCF reader took them.
    for xyz in ["0 0 1e160", "0 0 1e-160", "0 0 1", "0 0 7"] {
        let s = read(&format!(
            "<sdf version=\"1.9\"><model name=\"m\"><link name=\"a\"/><link name=\"b\"><pose>1 0 0 0 0 0</pose></link>\
             <joint name=\"j\" type=\"revolute\"><parent>a</parent><child>b</child><axis><xyz>{xyz}</xyz></axis></joint></model></sdf>"
        ));
        // b turns about its own origin: its x axis onto y.
        let t = pose(&s.model, &[FRAC_PI_2], "b");
        near(t.rotation.apply([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]);
    }
    let s = read(
        "<sdf version=\"1.9\"><model name=\"m\"><link name=\"a\"/><link name=\"b\"><pose>1 0 0 0 0 0</pose></link>\
         <joint name=\"j\" type=\"revolute\"><parent>a</parent><child>b</child><axis><xyz>1e-300 1e-300 0</xyz></axis></joint></model></sdf>",
    );
    let t = pose(&s.model, &[PI], "b");
    near(t.rotation.apply([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]);
}

#[test]
fn a_pose_too_far_is_pointed_at_in_its_link_not_at_the_model() {
    // Joint f places link l, which has no pose of its own: the 1e200 m is
    // l's <pose>, on line 3 (the error pointed at <model>).
    let e = fails(
        "<sdf version=\"1.9\"><model name=\"a\">\n <link name=\"l\"><pose>1e200 0 0 0 0 0</pose></link>\n\
         <link name=\"m\"/>\n <joint name=\"f\" type=\"fixed\"><parent>world</parent><child>l</child></joint>\n\
         <joint name=\"j\" type=\"revolute\"><parent>l</parent><child>m</child><axis><xyz>0 0 1</xyz></axis></joint>\n\
         </model></sdf>",
    );
    assert_eq!(at(&e), (2, 2), "{}", e.with_source());
}

/// Two points equal within 1e-15 m.
fn near(a: [f64; 3], b: [f64; 3]) {
    assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-15), "{a:?} ≠ {b:?}");
}
