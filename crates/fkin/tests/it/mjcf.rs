//! The MJCF reader against textbook values and against fkin's other
//! representations: the Panda against its DH table, joint `pos` and `ref`
//! against the formula, every orientation form against one rotation,
//! units, defaults, includes, couplings, closures, and located errors.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

use fkin::math::{Rotation, Transform};
use fkin::mjcf::{self, CouplingMode, ErrorKind, Mjcf, MjcfError, Options};
use fkin::model::{FrameKind, VariableKind};
use fkin::{forward_kinematics_frames, Data, Model};

use crate::common::assert_close;

pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mjcf")
}

fn read(xml: &str) -> Result<Mjcf, MjcfError> {
    mjcf::parse(xml, "test.xml", &Options::default())
}

fn ok(xml: &str) -> Mjcf {
    read(xml).unwrap_or_else(|e| panic!("{}", e.with_source()))
}

fn err(xml: &str) -> MjcfError {
    match read(xml) {
        Ok(_) => panic!("accepted: {xml}"),
        Err(e) => e,
    }
}

fn pose(model: &Model, q: &[f64], frame: &str, kind: FrameKind) -> Transform {
    let mut data = Data::new(model);
    forward_kinematics_frames(model, &mut data, q).unwrap();
    let id = model
        .frame_id_of_kind(frame, kind)
        .unwrap_or_else(|| panic!("no frame {frame}"));
    *data.frame(id).unwrap()
}

fn body(model: &Model, q: &[f64], name: &str) -> Transform {
    pose(model, q, name, FrameKind::Link)
}

fn rdiff(a: &Rotation, b: &Rotation) -> f64 {
    (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| (a.0[i][j] - b.0[i][j]).abs())
        .fold(0.0, f64::max)
}

fn trans(x: f64, y: f64, z: f64) -> Transform {
    Transform::new(Rotation::IDENTITY, [x, y, z])
}

fn rot(r: Rotation) -> Transform {
    Transform::from_rotation(r)
}

#[test]
fn panda_mjcf_equals_the_panda_dh_table() {
    let m = mjcf::load(&data_dir().join("panda.xml"), &Options::default()).unwrap();
    let dh = fkin::robots::by_name("panda").unwrap();
    assert_eq!(m.model.nq(), 9);
    for q in fkin::random::configurations(&dh, 20, 3) {
        let mut qm = q.clone();
        qm.extend([0.02, 0.02]);
        let flange = pose(
            &dh,
            &q,
            &dh.frames()[dh.end_effector().0].name,
            FrameKind::Tool,
        );
        let hand = body(&m.model, &qm, "hand");
        // Menagerie's hand is the flange turned −45° about z.
        let want = flange * rot(Rotation::rot_z(-PI / 4.0));
        assert_close(&hand, &want, 1e-6, "hand");
        let tcp = pose(&m.model, &qm, "tcp", FrameKind::Tool);
        assert_close(&tcp, &(hand * trans(0.0, 0.0, 0.1034)), 1e-15, "tcp");
    }
    // Franka's limits, read in radians (angle="radian").
    let v = &m.model.variables()[3];
    assert_eq!((v.lower, v.upper), (-3.0718, -0.0698));
    assert_eq!(m.model.variables()[7].kind, VariableKind::Length);
    assert_eq!(m.couplings.len(), 1);
    assert_eq!(
        m.tendons[0].terms,
        [("finger_joint1".into(), 0.5), ("finger_joint2".into(), 0.5)]
    );
}

/// MuJoCo: `xanchor = xpos + xmat·pos`, the body turned about the anchor
/// by `qpos − ref`: `T = T_body · Trans(pos) · R(axis, q − ref) · Trans(−pos)`.
#[test]
fn hinge_turns_about_its_anchor_by_qpos_minus_ref() {
    let m = ok(
        r#"<mujoco><worldbody><body name="b" pos="1 2 3" euler="0 0 90">
        <joint name="j" axis="0 1 0" pos="0.5 0 0" ref="30"/></body></worldbody></mujoco>"#,
    );
    let file_pose = trans(1.0, 2.0, 3.0) * rot(Rotation::rot_z(FRAC_PI_2));
    let r = PI / 6.0;
    assert_eq!(m.joints[0].qpos0, [r]);
    assert_close(&body(&m.model, &[r], "b"), &file_pose, 1e-15, "at ref");
    let q = 1.1;
    let want =
        file_pose * trans(0.5, 0.0, 0.0) * rot(Rotation::rot_y(q - r)) * trans(-0.5, 0.0, 0.0);
    assert_close(&body(&m.model, &[q], "b"), &want, 1e-15, "turned");
}

#[test]
fn slide_moves_by_qpos_minus_ref_and_ignores_pos() {
    let m = ok(r#"<mujoco><worldbody><body name="b" pos="0 0 1">
        <joint name="s" type="slide" axis="0 0 2" pos="5 5 5" ref="0.25"/></body></worldbody></mujoco>"#);
    assert_close(
        &body(&m.model, &[0.25], "b"),
        &trans(0.0, 0.0, 1.0),
        1e-15,
        "at ref",
    );
    assert_close(
        &body(&m.model, &[1.0], "b"),
        &trans(0.0, 0.0, 1.75),
        1e-15,
        "moved",
    );
}

#[test]
fn several_joints_in_one_body_compose_in_file_order() {
    let m = ok(
        r#"<mujoco><compiler angle="radian"/><worldbody><body name="b">
        <joint name="a" axis="0 0 1"/><joint name="c" axis="1 0 0" pos="0 0 1"/>
        <joint name="s" type="slide" axis="0 1 0"/></body></worldbody></mujoco>"#,
    );
    let q = [0.3, -0.7, 0.2];
    let want = rot(Rotation::rot_z(0.3))
        * trans(0.0, 0.0, 1.0)
        * rot(Rotation::rot_x(-0.7))
        * trans(0.0, 0.0, -1.0)
        * trans(0.0, 0.2, 0.0);
    assert_close(&body(&m.model, &q, "b"), &want, 1e-15, "composed");
}

#[test]
fn every_orientation_form_gives_the_same_rotation() {
    // A quarter turn about z, then the frame's x (now world y) down by 90°.
    let forms = [
        r#"quat="0.5 0.5 -0.5 0.5""#,
        r#"axisangle="1 -1 1 120""#,
        r#"euler="0 0 90" "#,
        r#"xyaxes="0 0 1 -1 0 0""#,
        r#"zaxis="0 1 0""#,
    ];
    let mut rotations = Vec::new();
    for f in forms {
        let m = ok(&format!(
            r#"<mujoco><worldbody><body name="b" {f}/></worldbody></mujoco>"#
        ));
        rotations.push(body(&m.model, &[], "b").rotation);
    }
    let want = Rotation([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]);
    for (k, r) in rotations[..2].iter().chain(&rotations[3..4]).enumerate() {
        assert!(rdiff(r, &want) < 1e-7, "form {k}: {r:?}");
    }
    // euler 0 0 90: Rz(90°); zaxis y: the shortest turn taking z to y, −90° about x.
    assert!(rdiff(&rotations[2], &Rotation::rot_z(FRAC_PI_2)) < 1e-15);
    assert!(rdiff(&rotations[4], &Rotation::rot_x(-FRAC_PI_2)) < 1e-15);
}

#[test]
fn euler_sequences_turn_about_moving_or_fixed_axes() {
    let (a, b, c) = (0.3, -0.5, 1.2);
    let at = |seq: &str| {
        let m = ok(&format!(
            r#"<mujoco><compiler angle="radian" eulerseq="{seq}"/><worldbody>
            <body name="b" euler="{a} {b} {c}"/></worldbody></mujoco>"#
        ));
        body(&m.model, &[], "b").rotation
    };
    let intrinsic = Rotation::rot_x(a) * Rotation::rot_y(b) * Rotation::rot_z(c);
    let extrinsic = Rotation::rot_z(c) * Rotation::rot_y(b) * Rotation::rot_x(a);
    assert!(rdiff(&at("xyz"), &intrinsic) < 1e-15);
    assert!(rdiff(&at("XYZ"), &extrinsic) < 1e-15);
    let zyx = Rotation::rot_z(a) * Rotation::rot_y(b) * Rotation::rot_x(c);
    assert!(rdiff(&at("zyx"), &zyx) < 1e-15);
}

#[test]
fn angles_are_degrees_unless_the_compiler_says_radian() {
    let xml = |compiler: &str| {
        format!(
            r#"<mujoco>{compiler}<worldbody><body name="b"><joint name="j" range="-90 45"/>
            </body></worldbody></mujoco>"#
        )
    };
    let deg = ok(&xml(""));
    assert_eq!(deg.model.variables()[0].lower, -FRAC_PI_2);
    assert!((deg.model.variables()[0].upper - PI / 4.0).abs() < 1e-16);
    let rad = ok(&xml(r#"<compiler angle="radian"/>"#));
    assert_eq!(rad.model.variables()[0].lower, -90.0);
    // autolimits off: a range with limited="auto" is MuJoCo's error.
    let e = err(&xml(r#"<compiler autolimits="false"/>"#));
    assert!(matches!(*e.kind, ErrorKind::AutoLimits(_)), "{e}");
    // limited="false" keeps the joint free whatever the range.
    let free = ok(
        r#"<mujoco><worldbody><body><joint limited="false" range="-1 1"/></body></worldbody></mujoco>"#,
    );
    assert_eq!(free.model.variables()[0].upper, f64::INFINITY);
}

#[test]
fn qpos_layout_is_mujocos_and_a_qpos_row_passes_unchanged() {
    let m = mjcf::load(&data_dir().join("features.xml"), &Options::default()).unwrap();
    let names: Vec<&str> = m
        .model
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "slider",
            "yaw",
            "pitch",
            "elbow",
            "forearm_roll",
            "wrist.qw",
            "wrist.qx",
            "wrist.qy",
            "wrist.qz",
            "joint#6",
            "free.x",
            "free.y",
            "free.z",
            "free.qw",
            "free.qx",
            "free.qy",
            "free.qz",
            "flap_joint"
        ]
    );
    let addresses: Vec<usize> = m.joints.iter().map(|j| j.qpos_address).collect();
    assert_eq!(addresses, [0, 1, 2, 3, 4, 5, 9, 10, 17]);
    // Unnamed bodies and sites: their MuJoCo ids.
    assert_eq!(&m.bodies[6..8], ["body#6", "body#7"]);
    assert_eq!(
        m.sites,
        [
            "world_site",
            "in_frame",
            "grip",
            "site#3",
            "site#4",
            "flap_tip"
        ]
    );
    // At qpos0 every body is where the file puts it: the free body too.
    let q0: Vec<f64> = m.joints.iter().flat_map(|j| j.qpos0.clone()).collect();
    let floater = body(&m.model, &q0, "floater");
    let q = q0[13..17].to_vec();
    assert!(
        (floater.translation[0] - 2.0).abs() < 1e-15
            && (floater.translation[2] - 1.0).abs() < 1e-15
    );
    assert!((q.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-15);
    assert_eq!(m.mocap, ["mocap_target"]);
    let mocap = body(&m.model, &q0, "mocap_target");
    assert!(rdiff(&mocap.rotation, &Rotation::rot_x(PI)) < 1e-15);
}

#[test]
fn defaults_nest_and_childclass_reaches_nested_bodies() {
    let m = ok(r#"<mujoco><default><joint axis="1 0 0"/>
        <default class="a"><joint axis="0 1 0" range="-1 1"/>
          <default class="b"><joint type="slide"/></default></default></default>
        <compiler angle="radian"/>
        <worldbody><body childclass="a"><joint name="j1"/>
          <body><joint name="j2" class="b"/><body><joint name="j3" axis="0 0 1"/></body></body>
        </body><body><joint name="j4"/></body></worldbody></mujoco>"#);
    let kinds: Vec<&str> = m.joints.iter().map(|j| j.kind).collect();
    assert_eq!(kinds, ["hinge", "slide", "hinge", "hinge"]);
    let axis = |j: usize| m.model.joints()[j + 1].joint_type.axis().unwrap();
    assert_eq!(axis(0), [0.0, 1.0, 0.0]);
    assert_eq!(axis(1), [0.0, 1.0, 0.0]);
    assert_eq!(axis(2), [0.0, 0.0, 1.0]);
    assert_eq!(axis(3), [1.0, 0.0, 0.0]);
    assert_eq!(m.model.variables()[1].upper, 1.0);
    assert_eq!(m.model.variables()[3].upper, f64::INFINITY);
    let e = err(r#"<mujoco><worldbody><body childclass="nope"/></worldbody></mujoco>"#);
    assert!(
        matches!(&*e.kind, ErrorKind::UnknownClass(c) if c == "nope"),
        "{e}"
    );
    assert_eq!((e.line, e.column), (1, 38), "{e}");
}

#[test]
fn couplings_are_reported_or_made_mimic_joints() {
    let path = data_dir().join("features.xml");
    let report = mjcf::load(&path, &Options::default()).unwrap();
    assert_eq!(report.couplings.len(), 2);
    assert!(report.couplings[0].is_linear() && !report.couplings[1].is_linear());
    assert!(report.couplings.iter().all(|c| !c.mimic));
    let mimic = mjcf::load(&path, &Options::mimic()).unwrap();
    assert_eq!(mimic.model.nq(), report.model.nq() - 1);
    assert!(mimic.couplings[0].mimic && !mimic.couplings[1].mimic);
    // elbow − ref_e = 0.1 − 0.5 (yaw − ref_y): the mimic model at some yaw
    // equals the full model with elbow set by the relation.
    let q0: Vec<f64> = report.joints.iter().flat_map(|j| j.qpos0.clone()).collect();
    let (ref_y, ref_e) = (q0[1], q0[3]);
    let mut full = q0.clone();
    full[1] = 0.4;
    full[3] = ref_e + 0.1 - 0.5 * (0.4 - ref_y);
    let mut short = full.clone();
    short.remove(3);
    assert_close(
        &body(&mimic.model, &short, "forearm"),
        &body(&report.model, &full, "forearm"),
        1e-15,
        "mimic",
    );
    assert_eq!(CouplingMode::default(), CouplingMode::Report);
}

#[test]
fn connect_and_weld_are_loop_closures_naming_their_bodies() {
    let m = mjcf::load(&data_dir().join("features.xml"), &Options::default()).unwrap();
    let c: Vec<(&str, [&str; 2])> = m
        .closures
        .iter()
        .map(|c| {
            (
                c.kind.as_str(),
                [c.bodies[0].as_str(), c.bodies[1].as_str()],
            )
        })
        .collect();
    assert_eq!(
        c,
        [
            ("connect", ["forearm", "floater"]),
            ("weld", ["mocap_target", "floater"])
        ]
    );
    assert!(
        m.closures[0].at.ends_with("features.xml:43:5"),
        "{}",
        m.closures[0].at
    );
    assert_eq!(
        m.tendons[0].terms,
        [("yaw".into(), 1.0), ("pitch".into(), -2.0)]
    );
}

#[test]
fn includes_are_read_relative_to_the_including_file_and_errors_name_the_chain() {
    let dir = std::env::temp_dir().join(format!("fkin-mjcf-include-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let main = dir.join("main.xml");
    std::fs::write(
        &main,
        "<mujoco>\n  <include file=\"sub/a.xml\"/>\n</mujoco>\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("sub/a.xml"),
        "<mujoco><worldbody>\n<include file=\"b.xml\"/></worldbody></mujoco>",
    )
    .unwrap();
    std::fs::write(
        dir.join("sub/b.xml"),
        "<mujoco>\n<body name=\"x\" pos=\"1 2 oops\"/></mujoco>",
    )
    .unwrap();
    let e = mjcf::load(&main, &Options::default()).unwrap_err();
    assert!(e.file.ends_with("b.xml"), "{e}");
    assert_eq!((e.line, e.column), (2, 25));
    assert!(
        matches!(&*e.kind, ErrorKind::BadNumber { value, .. } if value == "oops"),
        "{e}"
    );
    assert_eq!(e.included_from.len(), 2, "{e}");
    assert!(
        e.included_from[0].ends_with("a.xml:2:16") && e.included_from[1].ends_with("main.xml:2:18"),
        "{e}"
    );
    let shown = e.with_source();
    assert!(
        shown.contains("included from") && shown.contains('^'),
        "{shown}"
    );
    // Fixed, it loads; a cycle is an error naming the files.
    std::fs::write(dir.join("sub/b.xml"), "<mujoco><body name=\"x\"/></mujoco>").unwrap();
    let m = mjcf::load(&main, &Options::default()).unwrap();
    assert_eq!(m.bodies, ["world", "x"]);
    assert_eq!(m.files.len(), 3);
    // Windows separators (as metaworld writes them) are read as '/'.
    let windows = dir.join("windows.xml");
    std::fs::write(&windows, "<mujoco><include file=\"sub\\a.xml\"/></mujoco>").unwrap();
    assert_eq!(
        mjcf::load(&windows, &Options::default()).unwrap().bodies,
        ["world", "x"]
    );
    std::fs::write(
        dir.join("sub/b.xml"),
        "<mujoco><include file=\"a.xml\"/></mujoco>",
    )
    .unwrap();
    let e = mjcf::load(&main, &Options::default()).unwrap_err();
    assert!(
        matches!(&*e.kind, ErrorKind::IncludeCycle(files) if files.len() == 3),
        "{e}"
    );
    std::fs::write(
        dir.join("sub/b.xml"),
        "<mujoco><include file=\"missing.xml\"/></mujoco>",
    )
    .unwrap();
    let e = mjcf::load(&main, &Options::default()).unwrap_err();
    assert!(matches!(&*e.kind, ErrorKind::IncludeMissing { .. }), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn regression_a_file_that_is_not_utf8_is_an_error_at_its_first_bad_byte() {
    let dir = std::env::temp_dir().join(format!("fkin-mjcf-latin1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("main.xml");
    std::fs::write(
        &main,
        b"<mujoco>\n  <worldbody>\xff</worldbody>\n</mujoco>\n",
    )
    .unwrap();
    let e = mjcf::load(&main, &Options::default()).unwrap_err();
    assert_eq!((e.line, e.column), (2, 14), "{e}");
    assert_eq!(
        e.to_string(),
        format!(
            "{}:2:14: error: byte 0xff is not UTF-8 text; save the file as UTF-8 \
             (an MJCF file is UTF-8 text)",
            main.display()
        )
    );
    // The line is shown with the bad byte replaced, the caret under it.
    let shown = e.with_source();
    assert!(
        shown.ends_with("    2 |   <worldbody>\u{FFFD}</worldbody>\n      |              ^"),
        "{shown}"
    );
    // In an included file: at its bad byte there, with the include chain.
    let top = dir.join("top.xml");
    std::fs::write(
        &top,
        "<mujoco>\n  <include file=\"main.xml\"/>\n</mujoco>\n",
    )
    .unwrap();
    let e = mjcf::load(&top, &Options::default()).unwrap_err();
    assert!(e.file.ends_with("main.xml"), "{e}");
    assert_eq!((e.line, e.column), (2, 14), "{e}");
    assert!(matches!(&*e.kind, ErrorKind::NotUtf8(_)), "{e}");
    assert_eq!(e.included_from.len(), 1, "{e}");
    assert!(e.included_from[0].ends_with("top.xml:2:18"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Each bad file: the error kind and where it points.
#[test]
fn errors_are_located_and_say_what_to_fix() {
    let cases: &[(&str, (usize, usize), &str)] = &[
        ("<robot/>", (1, 1), "expected <mujoco>"),
        ("<mujoco><worldbody><body pos=\"1 2\"/></worldbody></mujoco>", (1, 31), "needs 3 numbers, got 2"),
        ("<mujoco><worldbody><body pos=\"1 2 nan\"/></worldbody></mujoco>", (1, 35), "not a finite number"),
        ("<mujoco><worldbody><body quat=\"1 0 0 0\" euler=\"0 0 1\"/></worldbody></mujoco>", (1, 48), "orientation given twice"),
        ("<mujoco><worldbody><body quat=\"0 0 0 0\"/></worldbody></mujoco>", (1, 32), "zero length"),
        ("<mujoco><worldbody><body><joint axis=\"0 0 0\"/></body></worldbody></mujoco>", (1, 39), "zero length"),
        ("<mujoco><worldbody><body><joint type=\"screw\"/></body></worldbody></mujoco>", (1, 39), "not one of hinge|slide|ball|free"),
        ("<mujoco><worldbody><body><body><freejoint name=\"f\"/></body></body></worldbody></mujoco>", (1, 32), "not a child of the world"),
        ("<mujoco><worldbody><body><freejoint name=\"f\"/><joint/></body></worldbody></mujoco>", (1, 26), "must be alone"),
        ("<mujoco><worldbody><body mocap=\"true\"><joint/></body></worldbody></mujoco>", (1, 20), "mocap body"),
        ("<mujoco><worldbody><body><joint range=\"1 -1\"/></body></worldbody></mujoco>", (1, 40), "is empty"),
        ("<mujoco><worldbody><body name=\"a\"/><body name=\"a\"/></worldbody></mujoco>", (1, 48), "used twice"),
        ("<mujoco><equality><joint joint1=\"nope\"/></equality></mujoco>", (1, 34), "joint 'nope' is not defined"),
        ("<mujoco><worldbody><composite/></worldbody></mujoco>", (1, 20), "<composite> is not supported"),
        ("<mujoco><worldbody><site fromto=\"0 0 0 1 0 0\"/></worldbody></mujoco>", (1, 34), "fromto needs a capsule"),
        ("<mujoco><compiler angle=\"grad\"/></mujoco>", (1, 26), "not one of degree|radian"),
        ("<mujoco><worldbody><body><joint type=\"ball\" range=\"-1 1\"/></body></worldbody></mujoco>", (1, 52), "range[0] = 0"),
        ("<mujoco><worldbody><body></worldbody></mujoco>", (1, 26), "malformed XML"),
        // A file cut short: where its text ends, not 1:1.
        ("<mujoco model=\"m\">\n  <worldbody>\n    <body name=\"a\">\n", (3, 20), "never closed"),
        ("<mujoco>\0</mujoco>", (1, 9), "not text"),
        ("<mujoco><worldbody><camera xyaxes=\"1 0 0 2 0 0\"/></worldbody></mujoco>", (1, 36), "parallel"),
        ("<mujoco><worldbody><body><geom zaxis=\"0 0 0\"/></body></worldbody></mujoco>", (1, 39), "zero length"),
        ("<mujoco><worldbody><body name=\"far\" pos=\"1e200 0 0\"/></worldbody></mujoco>", (1, 42), "'far': its pos has a translation of 1e200 m"),
        ("<mujoco><worldbody><body><joint name=\"j\" pos=\"0 -1e200 0\"/></body></worldbody></mujoco>", (1, 47), "'j': its pos has a translation of 1e200 m"),
        ("<mujoco><worldbody><site pos=\"0 0 1e151\"/></worldbody></mujoco>", (1, 31), "'site': its pos"),
        ("<mujoco><worldbody><site name=\"s\" type=\"capsule\" size=\"0.1\" fromto=\"1e200 0 0 1e200 0 1\"/></worldbody></mujoco>", (1, 69), "'s': its fromto has a translation of 1e200 m"),
        // Each in range, too far together: the composition, at the body.
        ("<mujoco><worldbody><body name=\"a\" pos=\"1e150 0 0\"><body name=\"far\" pos=\"1e150 0 0\"/></body></worldbody></mujoco>", (1, 63), "far/weld"),
        ("<mujoco><worldbody><body name=\"b\">\n<joint type=\"slide\" ref=\"1e300\"/></body></worldbody></mujoco>", (2, 1), "beyond the"),
        ("<mujoco><default class=\"x\"/></mujoco>", (1, 25), "cannot be renamed"),
        ("<mujoco><worldbody><frame><joint/></frame></worldbody></mujoco>", (1, 27), "the world does not move"),
    ];
    for (xml, at, says) in cases {
        let e = err(xml);
        assert_eq!((e.line, e.column), *at, "{xml}: {e}");
        let text = e.to_string();
        assert!(text.starts_with("test.xml:"), "{text}");
        assert!(text.contains(says), "{xml}: {text}");
    }
}

#[test]
fn regression_deep_nesting_is_an_error_not_a_stack_overflow() {
    let n = 5000;
    let xml = format!(
        "<mujoco><worldbody>{}{}</worldbody></mujoco>",
        "<body><joint/>".repeat(n),
        "</body>".repeat(n)
    );
    let e = err(&xml);
    assert!(matches!(*e.kind, ErrorKind::TooDeep(_)), "{e}");
    // As deep as a real model, fine.
    let xml = format!(
        "<mujoco><worldbody>{}{}</worldbody></mujoco>",
        "<body><joint/>".repeat(150),
        "</body>".repeat(150)
    );
    assert_eq!(ok(&xml).model.nq(), 150);
}

#[test]
fn humanoid_has_mujocos_qpos_and_balls_in_w_first_order() {
    let m = mjcf::load(&data_dir().join("humanoid.xml"), &Options::default()).unwrap();
    assert_eq!(m.model.nq(), 40);
    assert_eq!(fkin::jacobian::nv(&m.model), 40 - 3);
    let at = |n: &str| m.model.variable_index(n).unwrap();
    assert_eq!(at("root.qw"), 3);
    assert_eq!(at("right_shoulder.qw") + 1, at("right_shoulder.qx"));
    // A half turn of the right shoulder about its x: qw = 0, qx = 1.
    let mut q: Vec<f64> = m.joints.iter().flat_map(|j| j.qpos0.clone()).collect();
    let rest = body(&m.model, &q, "right_lower_arm");
    q[at("right_shoulder.qw")] = 0.0;
    q[at("right_shoulder.qx")] = 1.0;
    let turned = body(&m.model, &q, "right_lower_arm");
    let upper = body(&m.model, &q, "right_upper_arm");
    // Turned about the anchor (0 0.02 0 in the upper arm) by π about x.
    let anchor = upper * trans(0.0, 0.02, 0.0);
    let want = anchor * rot(Rotation::rot_x(PI)) * anchor.inverse() * rest;
    assert_close(&turned, &want, 1e-14, "shoulder");
}

#[test]
fn regression_a_site_named_like_a_body_exports_as_its_own_urdf_link() {
    // dm_control's CMU humanoid has a body and a site both called "root".
    let m = ok(
        r#"<mujoco><worldbody><body name="root" pos="0 0 1"><freejoint name="root"/>
        <site name="root" pos="0.1 0 0"/><body name="leg"><joint name="hip"/></body>
        </body></worldbody></mujoco>"#,
    );
    let xml = fkin::urdf::writer::model_to_urdf(&m.model).unwrap();
    let back = fkin::urdf::load_model(&xml, "root.urdf", &Default::default())
        .unwrap_or_else(|e| panic!("{e}\n{xml}"));
    let q = [0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0, 0.4];
    let site = pose(&back, &q, "root_frame", FrameKind::Link);
    let mut qm = q;
    qm[3..7].copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
    let want = pose(&m.model, &qm, "root", FrameKind::Tool);
    assert_close(&site, &want, 1e-15, "site");
}

#[test]
fn a_site_named_like_a_body_is_tool_colon_name_and_a_body_named_like_a_joints_link_is_read() {
    // MuJoCo keeps bodies and sites apart: a site `a` in body `a` is legal.
    // As frames of one name, `a` gave the body and the default end effector
    // the site, both printed as `a`. The name stays MuJoCo's; the site is
    // `tool:a` (or `site:a`), and is labelled so.
    let m = ok(
        r#"<mujoco><worldbody><body name="a" pos="1 0 0"><joint name="j" axis="0 0 1"/>
        <site name="a" pos="0 1 0"/></body></worldbody></mujoco>"#,
    );
    let q = [0.5];
    let (s, c) = (0.5f64.sin(), 0.5f64.cos());
    near(body(&m.model, &q, "a").translation, [1.0, 0.0, 0.0]);
    let site = pose(&m.model, &q, "a", FrameKind::Tool);
    near(site.translation, [1.0 - s, c, 0.0]);
    assert_eq!(m.sites, ["a"]);
    let (by_kind, by_alias) = (m.model.frame_id("tool:a"), m.model.frame_id("site:a"));
    assert_eq!(by_kind, m.model.frame_id_of_kind("a", FrameKind::Tool));
    assert_eq!(by_kind, by_alias);
    assert_eq!(m.model.frame_id("body:a"), m.model.frame_id("a"));
    assert!(
        m.notes
            .iter()
            .any(|n| n.contains("site 'a' has the name of a body") && n.contains("'tool:a'")),
        "{:?}",
        m.notes
    );
    let ee = m.model.end_effector();
    assert_eq!(Some(ee), by_kind);
    assert_eq!(
        m.model.frame_label(ee),
        "tool:a",
        "the default end effector is labelled as frame_id finds it"
    );
    assert_eq!(m.model.frame_label(m.model.frame_id("a").unwrap()), "a");
    // A body `x/j1` beside body `x` of joints j1 and j2, whose link between
    // the two was `x/j1` too: MuJoCo compiles it; it was a duplicate link.
    let m = ok(r#"<mujoco><worldbody>
        <body name="x" pos="1 0 0"><joint name="j1" axis="0 0 1"/><joint name="j2" axis="0 1 0"/></body>
        <body name="x/j1" pos="0 5 0"/></worldbody></mujoco>"#);
    near(
        body(&m.model, &[0.0, 0.0], "x/j1").translation,
        [0.0, 5.0, 0.0],
    );
    near(
        body(&m.model, &[0.3, 0.2], "x").translation,
        [1.0, 0.0, 0.0],
    );
    assert!(m.model.frame_id("x/j1#2").is_some());
    assert!(
        m.notes
            .iter()
            .any(|n| n.contains("body 'x'") && n.contains("'x/j1#2'")),
        "{:?}",
        m.notes
    );
}

#[test]
fn fromto_takes_an_orientation_or_a_zero_pos_and_refuses_any_other_pos_as_mujoco_does() {
    // MuJoCo 4.2: "both pos and fromto defined" for a pos other than zero,
    // the element's or its class's; an orientation yields to the segment.
    let site = |default: &str, attrs: &str| {
        format!(
            r#"<mujoco><default><site {default}/></default><worldbody><body name="b"><joint name="j"/>
            <site name="s" {attrs} fromto="0 0 0 0 0 1" type="capsule" size="0.1"/></body></worldbody></mujoco>"#
        )
    };
    for (default, attrs) in [
        ("", ""),
        ("", r#"quat="0 1 0 0""#),
        ("", r#"pos="0 0 0""#),
        (r#"pos="0 0 0""#, ""),
    ] {
        let m = ok(&site(default, attrs));
        let t = pose(&m.model, &[0.0], "s", FrameKind::Tool);
        near(t.translation, [0.0, 0.0, 0.5]);
    }
    for (default, attrs) in [("", r#"pos="5 5 5""#), (r#"pos="5 5 5""#, "")] {
        let e = err(&site(default, attrs));
        assert!(
            matches!(&*e.kind, ErrorKind::FromtoAndPose(p) if p == "pos"),
            "{e}"
        );
    }
}

/// Two points equal within 1e-15 m.
fn near(a: [f64; 3], b: [f64; 3]) {
    assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-15), "{a:?} ≠ {b:?}");
}

#[test]
fn a_urdf_written_from_mjcf_keeps_the_body_tree_and_every_pose() {
    // The Panda nests link1 in the fixed link0 and the fingers in the
    // hand; a body with two joints, a fixed body under a moving one, and a
    // site. The URDF used to hang link1 from `world` and the fingers from
    // link7: the poses right, the tree not the file's.
    let nested = ok(r#"<mujoco><worldbody>
        <body name="base" pos="0 0 0.1" euler="0 0 30">
          <body name="upper" pos="0.2 0 0"><joint name="a" axis="0 0 1"/><joint name="b" axis="0 1 0"/>
            <body name="plate" pos="0 0.1 0" euler="10 0 0">
              <body name="tip" pos="0.3 0 0"><joint name="c" type="slide" axis="1 0 0"/>
                <site name="s" pos="0 0 0.05"/>
              </body>
            </body>
          </body>
        </body></worldbody></mujoco>"#);
    let panda = mjcf::load(&data_dir().join("panda.xml"), &Options::default()).unwrap();
    for (m, parents) in [
        (
            &nested,
            &[("base", "world"), ("plate", "upper"), ("tip", "plate")][..],
        ),
        (
            &panda,
            &[
                ("link1", "link0"),
                ("left_finger", "hand"),
                ("right_finger", "hand"),
            ][..],
        ),
    ] {
        let doc =
            fkin::urdf::writer::document_from_model_in_tree(&m.model, &m.body_tree()).unwrap();
        for (child, parent) in parents {
            let j = doc.joints.iter().find(|j| j.child == *child);
            assert_eq!(
                j.map(|j| j.parent.as_str()),
                Some(*parent),
                "{}: parent of {child}",
                m.name
            );
        }
        if m.name == "test" {
            // A body with two joints: the first hangs from the parent body.
            let a = doc.joints.iter().find(|j| j.name == "a").unwrap();
            assert_eq!(a.parent, "base");
        }
        let xml = fkin::urdf::writer::to_urdf(&doc).unwrap();
        let back = fkin::urdf::load_model(&xml, "back.urdf", &Default::default())
            .unwrap_or_else(|e| panic!("{e}\n{xml}"));
        assert_eq!(back.nq(), m.model.nq());
        for q in fkin::random::configurations(&m.model, 20, 3) {
            for f in m.model.frames() {
                if f.kind == FrameKind::Link {
                    let want = pose(&m.model, &q, &f.name, f.kind);
                    let got = pose(&back, &q, &f.name, FrameKind::Link);
                    assert_close(&got, &want, 1e-12, &format!("{}: {}", m.name, f.name));
                }
            }
        }
    }
}
