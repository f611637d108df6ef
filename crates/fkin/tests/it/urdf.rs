//! URDF: reader, validation, model building, resources — checked against an
//! independent evaluator written straight from the URDF specification.

// A failing test reports by panicking.
#![allow(clippy::panic)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fkin::math::{Quaternion, Rotation, Transform};
use fkin::model::FrameKind;
use fkin::urdf::{self, Document, ErrorKind, JointKind, ModelOptions, WarningKind};
use fkin::{forward_kinematics_frames, Data, Model};

use crate::common::assert_close;

pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/urdf")
}

pub fn read(name: &str) -> (String, String) {
    let path = data_dir().join(name);
    let text = std::fs::read_to_string(&path).expect("test file");
    (text, path.display().to_string())
}

/// World pose of every link, by the URDF specification: walk from the root,
/// `world_from_child = world_from_parent · origin · motion(value)`.
pub fn reference_fk(
    doc: &Document,
    values: &HashMap<String, Vec<f64>>,
) -> HashMap<String, Transform> {
    let mut world: HashMap<String, Transform> = HashMap::new();
    let children: Vec<&str> = doc.joints.iter().map(|j| j.child.as_str()).collect();
    let root = doc
        .links
        .iter()
        .find(|l| !children.contains(&l.name.as_str()))
        .expect("root");
    world.insert(root.name.clone(), Transform::IDENTITY);
    let value = |name: &str| -> Vec<f64> {
        let j = &doc.joints[doc.joint_index(name).expect("joint")];
        match &j.mimic {
            Some(m) if j.kind != JointKind::Fixed => {
                let master = values[&m.joint][0];
                vec![m.multiplier * master + m.offset]
            }
            _ => values.get(name).cloned().unwrap_or_default(),
        }
    };
    while world.len() < doc.links.len() {
        for j in &doc.joints {
            if world.contains_key(&j.child) {
                continue;
            }
            let Some(parent) = world.get(&j.parent).copied() else {
                continue;
            };
            let v = value(&j.name);
            let a = j.axis;
            let motion = match j.kind {
                JointKind::Fixed => Transform::IDENTITY,
                JointKind::Revolute | JointKind::Continuous => {
                    Transform::from_rotation(Rotation::from_axis_angle(a, v[0]))
                }
                JointKind::Prismatic => {
                    Transform::from_translation([a[0] * v[0], a[1] * v[0], a[2] * v[0]])
                }
                JointKind::Planar => {
                    assert_eq!(
                        a,
                        [0.0, 0.0, 1.0],
                        "reference planar joints are normal to z"
                    );
                    Transform::from_translation([v[0], v[1], 0.0]) * Transform::rot_z(v[2])
                }
                JointKind::Floating => {
                    let q = Quaternion {
                        w: v[6],
                        x: v[3],
                        y: v[4],
                        z: v[5],
                    };
                    Transform::new(
                        q.normalized().expect("quaternion").to_rotation(),
                        [v[0], v[1], v[2]],
                    )
                }
            };
            world.insert(j.child.clone(), parent * j.origin.to_transform() * motion);
        }
    }
    world
}

/// The values of `q` by joint name, for [`reference_fk`].
pub fn values_by_joint(model: &Model, doc: &Document, q: &[f64]) -> HashMap<String, Vec<f64>> {
    let mut out = HashMap::new();
    for j in &doc.joints {
        let suffixes: &[&str] = match j.kind {
            JointKind::Planar => &[".x", ".y", ".theta"],
            JointKind::Floating => &[".x", ".y", ".z", ".qx", ".qy", ".qz", ".qw"],
            JointKind::Fixed => &[],
            _ => &[""],
        };
        let v: Option<Vec<f64>> = suffixes
            .iter()
            .map(|s| {
                model
                    .variable_index(&format!("{}{s}", j.name))
                    .map(|i| q[i])
            })
            .collect();
        if let Some(v) = v {
            out.insert(j.name.clone(), v);
        }
    }
    out
}

/// Asserts fkin's link frames equal the reference at random configurations.
pub fn assert_matches_reference(text: &str, file: &str, samples: usize) -> Model {
    let parsed = urdf::parse(text, file).expect("parse");
    let model = parsed.model(&ModelOptions::default()).expect("model");
    let mut data = Data::new(&model);
    for q in fkin::random::configurations(&model, samples, 7) {
        forward_kinematics_frames(&model, &mut data, &q).expect("fk");
        let reference = reference_fk(
            &parsed.document,
            &values_by_joint(&model, &parsed.document, &q),
        );
        for link in &parsed.document.links {
            let f = model
                .frame_id_of_kind(&link.name, FrameKind::Link)
                .expect("link frame");
            assert_close(
                data.frame(f).unwrap(),
                &reference[&link.name],
                1e-12,
                &format!("{file}: {}", link.name),
            );
        }
    }
    model
}

#[test]
#[allow(clippy::approx_constant)] // the reference file writes 1.5708
fn two_link_arm_matches_hand_composition() {
    let (text, file) = read("two_link_arm.urdf");
    let model = assert_matches_reference(&text, &file, 50);
    assert_eq!(model.nq(), 2);
    let q = [0.7, -1.1];
    let mut data = Data::new(&model);
    forward_kinematics_frames(&model, &mut data, &q).expect("fk");
    let expected = Transform::trans_z(0.1)
        * Transform::rot_z(q[0])
        * Transform::trans_z(0.3)
        * Transform::rot_x(1.5708)
        * Transform::rot_z(q[1]);
    let link2 = model.frame_id("link2").expect("link2");
    assert_close(data.frame(link2).unwrap(), &expected, 1e-14, "link2");
}

#[test]
fn every_joint_type_matches_the_specification() {
    let (text, file) = read("all_joint_types.urdf");
    let model = assert_matches_reference(&text, &file, 200);
    // float (7) + slider (3) + wheel + shoulder + elbow + extend + finger_a.
    assert_eq!(model.nq(), 15);
}

#[test]
fn variable_order_is_file_order_of_movable_non_mimic_joints() {
    let (text, file) = read("all_joint_types.urdf");
    let parsed = urdf::parse(&text, &file).expect("parse");
    let model = parsed.model(&ModelOptions::default()).expect("model");
    let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
    let expected: Vec<String> = parsed
        .document
        .joints
        .iter()
        .filter(|j| j.kind.is_movable() && j.mimic.is_none())
        .flat_map(|j| match j.kind {
            JointKind::Floating => ["x", "y", "z", "qx", "qy", "qz", "qw"]
                .iter()
                .map(|c| format!("{}.{c}", j.name))
                .collect::<Vec<_>>(),
            JointKind::Planar => ["x", "y", "theta"]
                .iter()
                .map(|c| format!("{}.{c}", j.name))
                .collect(),
            _ => vec![j.name.clone()],
        })
        .collect();
    assert_eq!(names, expected);
}

#[test]
fn regression_mimic_before_master() {
    let (text, file) = read("all_joint_types.urdf");
    let model = urdf::load_model(&text, &file, &ModelOptions::default()).expect("model");
    let q = model
        .configuration_from_names(&model.neutral(), [("finger_a", 0.03)])
        .expect("names");
    let mut data = Data::new(&model);
    forward_kinematics_frames(&model, &mut data, &q).expect("fk");
    let hand = *data.frame(model.frame_id("hand").expect("hand")).unwrap();
    let a = hand.inverse()
        * *data
            .frame(model.frame_id("finger_a_link").expect("a"))
            .unwrap();
    let b = hand.inverse()
        * *data
            .frame(model.frame_id("finger_b_link").expect("b"))
            .unwrap();
    // finger_b follows finger_a along −y: the fingers open symmetrically.
    assert!(
        (a.translation[1] - 0.05).abs() < 1e-12,
        "{:?}",
        a.translation
    );
    assert!(
        (b.translation[1] + 0.05).abs() < 1e-12,
        "{:?}",
        b.translation
    );
    assert!(model
        .configuration_from_names(&q, [("finger_b", 0.1)])
        .is_err());
}

#[test]
fn planar_joint_moves_in_the_plane_normal_to_its_axis() {
    let text = r#"<robot name="p"><link name="a"/><link name="b"/>
      <joint name="p" type="planar"><parent link="a"/><child link="b"/>
      <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.1"/><axis xyz="0.2 -0.5 0.8"/></joint></robot>"#;
    let model = urdf::load_model(text, "p.urdf", &ModelOptions::default()).expect("model");
    assert_eq!(model.nq(), 3);
    let origin = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.3, -0.2, 0.1]);
    let n = fkin::math::normalize([0.2, -0.5, 0.8]).expect("unit");
    let mut data = Data::new(&model);
    for q in fkin::random::configurations(&model, 50, 3) {
        forward_kinematics_frames(&model, &mut data, &q).expect("fk");
        let local = origin.inverse() * *data.frame(model.frame_id("b").expect("b")).unwrap();
        // Translation stays in the plane; the rotation is about the normal by θ.
        assert!(fkin::math::dot(local.translation, n).abs() < 1e-12);
        let d = fkin::math::norm(local.translation);
        assert!((d - (q[0] * q[0] + q[1] * q[1]).sqrt()).abs() < 1e-12);
        assert_close(
            &Transform::from_rotation(local.rotation),
            &Transform::from_rotation(Rotation::from_axis_angle(n, q[2])),
            1e-12,
            "planar rotation",
        );
    }
}

#[test]
fn floating_base_option_adds_a_free_root() {
    let (text, file) = read("two_link_arm.urdf");
    let model = urdf::load_model(&text, &file, &ModelOptions::floating()).expect("model");
    assert_eq!(model.nq(), 9);
    assert_eq!(model.variables()[0].name, "root_joint.x");
    assert_eq!(model.variables()[6].name, "root_joint.qw");
    let fixed = urdf::load_model(&text, &file, &ModelOptions::default()).expect("model");
    let base = Transform::new(
        Quaternion {
            w: 0.5,
            x: 0.5,
            y: -0.5,
            z: 0.5,
        }
        .to_rotation(),
        [1.0, 2.0, 3.0],
    );
    let q = [1.0, 2.0, 3.0, 0.5, -0.5, 0.5, 0.5, 0.4, 0.9];
    let (mut d1, mut d2) = (Data::new(&model), Data::new(&fixed));
    forward_kinematics_frames(&model, &mut d1, &q).expect("fk");
    forward_kinematics_frames(&fixed, &mut d2, &q[7..]).expect("fk");
    for link in ["base_link", "link1", "link2"] {
        let a = d1.frame(model.frame_id(link).expect("link")).unwrap();
        let b = base * *d2.frame(fixed.frame_id(link).expect("link")).unwrap();
        assert_close(a, &b, 1e-14, link);
    }
}

#[test]
fn wide_and_deep_trees_match_the_specification() {
    for name in ["wide_tree.urdf", "deep_chain.urdf"] {
        let (text, file) = read(name);
        assert_matches_reference(&text, &file, 5);
    }
}

/// `(file, line, column, what the error must say)`.
const BROKEN: &[(&str, usize, usize, &str)] = &[
    (
        "bad_number.urdf",
        7,
        22,
        "xyz=\"0.1 oops 0.2 0.3\": 'oops' is not a finite number",
    ),
    (
        "wrong_count.urdf",
        7,
        18,
        "xyz=\"0.1 0.2\": expected 3 numbers, found 2",
    ),
    (
        "malformed.urdf",
        4,
        1,
        "malformed XML: expected 'link' tag, not 'robot'",
    ),
    (
        "duplicate_link.urdf",
        4,
        3,
        "duplicate link name 'a' (first defined at ",
    ),
    (
        "duplicate_joint.urdf",
        6,
        3,
        "duplicate joint name 'j' (first defined at ",
    ),
    (
        "unknown_link.urdf",
        6,
        5,
        "joint 'j': child link 'bb' is not defined (did you mean 'b'?)",
    ),
    (
        "two_parents.urdf",
        8,
        5,
        "link 'c' has two parents: joint 'j2' and joint 'j1' (at ",
    ),
    ("cycle.urdf", 7, 3, "the joints form a cycle: b → c → a → b"),
    ("no_root.urdf", 4, 3, "the joints form a cycle: b → a → b"),
    (
        "several_roots.urdf",
        4,
        3,
        "2 root links (links that are no joint's child): a, c",
    ),
    ("no_links.urdf", 1, 1, "robot 'no_links' has no links"),
    (
        "unknown_mimic.urdf",
        7,
        5,
        "joint 'j' mimics 'jj', which is not a joint of this robot",
    ),
    (
        "mimic_cycle.urdf",
        5,
        73,
        "mimic joints form a cycle: j1 → j2 → j1",
    ),
    (
        "zero_axis.urdf",
        7,
        16,
        "joint 'j': axis [0.0, 0.0, 0.0] has zero length",
    ),
    (
        "unknown_type.urdf",
        4,
        25,
        "joint 'j': unknown type 'hinge'",
    ),
    (
        "missing_limit.urdf",
        4,
        3,
        "<joint> needs a <limit> element (required for revolute joints",
    ),
    ("nan_value.urdf", 7, 20, "'nan' is not a finite number"),
];

#[test]
fn every_broken_file_is_rejected_with_its_line_and_column() {
    for &(name, line, column, message) in BROKEN {
        let (text, file) = read(&format!("broken/{name}"));
        let e = match urdf::load_model(&text, &file, &ModelOptions::default()) {
            Ok(_) => panic!("{name}: accepted"),
            Err(e) => e,
        };
        let shown = e.to_string();
        assert!(
            shown.contains(message),
            "{name}: '{shown}' does not say '{message}'"
        );
        assert_eq!(
            (e.location.line, e.location.column),
            (line, column),
            "{name}: {shown}"
        );
        assert!(
            shown.starts_with(&format!("{file}:{line}:{column}: error: ")),
            "{shown}"
        );
        // The caret line points under the column (of the shown window).
        let with_source = e.with_source();
        let caret = with_source.lines().last().expect("caret line");
        let at = e.location.excerpt_column;
        assert_eq!(caret.find('^'), Some(8 + at - 1), "{with_source}");
        let line_text = text.lines().nth(line - 1).expect("line");
        assert_eq!(
            e.location.source_line.chars().nth(at - 1),
            line_text.chars().nth(column - 1),
            "{with_source}"
        );
    }
}

#[test]
fn regression_trailing_garbage_in_numbers_is_an_error() {
    // urdf-rs reads "0.1 oops 0.2 0.3" as three numbers; fkin must not.
    for bad in [
        "0.1 0.2 0.3x",
        "0.1,0.2,0.3",
        "1 2 3 4",
        "0x10 0 0",
        "",
        "inf 0 0",
    ] {
        let text = format!(
            r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed">
            <parent link="a"/><child link="b"/><origin xyz="{bad}"/></joint></robot>"#
        );
        let e = urdf::parse(&text, "r.urdf")
            .err()
            .unwrap_or_else(|| panic!("'{bad}' accepted"));
        assert!(
            matches!(
                *e.kind,
                ErrorKind::BadNumber { .. } | ErrorKind::WrongCount { .. }
            ),
            "{bad}: {e}"
        );
    }
}

#[test]
fn lenient_where_urdfdom_is_lenient_with_warnings() {
    let text = r#"<robot name="r">
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><box size="1 1 1"/></geometry><material name="m"><texture/></material></visual></link>
  <link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1"/></joint>
  <transmission name="t"/><transmission name="t2"/>
  <gazebo/>
</robot>"#;
    let parsed = urdf::parse(text, "r.urdf").expect("lenient");
    let kinds: Vec<&WarningKind> = parsed.warnings.iter().map(|w| &w.kind).collect();
    assert!(
        kinds.contains(&&WarningKind::RootInertia("a".into())),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&&WarningKind::TextureWithoutFile),
        "{kinds:?}"
    );
    assert!(kinds.contains(&&WarningKind::LimitMissing {
        joint: "j".into(),
        attribute: "effort"
    }));
    assert!(kinds.contains(&&WarningKind::LimitMissing {
        joint: "j".into(),
        attribute: "velocity"
    }));
    // One line for every skipped kind, in order of first appearance.
    assert!(kinds.contains(&&WarningKind::Skipped(vec![
        ("transmission".into(), 2),
        ("gazebo".into(), 1),
    ])));
    let t = parsed
        .warnings
        .iter()
        .find(|w| w.kind == WarningKind::TextureWithoutFile)
        .expect("w");
    assert_eq!(t.location.line, 3);
    // Warnings are in file order.
    let lines: Vec<usize> = parsed.warnings.iter().map(|w| w.location.line).collect();
    let mut sorted = lines.clone();
    sorted.sort();
    assert_eq!(lines, sorted);
}

#[test]
fn every_element_of_the_format_is_read() {
    let (text, file) = read("all_joint_types.urdf");
    let doc = urdf::parse(&text, &file).expect("parse").document;
    assert_eq!(doc.materials.len(), 2);
    assert_eq!(
        doc.materials[1].texture.as_deref(),
        Some("textures/wood.png")
    );
    let base = &doc.links[doc.link_index("base").expect("base")];
    let i = base.inertial.expect("inertial");
    assert_eq!(
        (i.mass, i.inertia.ixy, i.inertia.izz, i.origin.xyz[2]),
        (5.0, 0.001, 0.3, 0.05)
    );
    assert_eq!(base.visuals[0].name.as_deref(), Some("body"));
    assert_eq!(
        base.visuals[0].geometry,
        urdf::Geometry::Box {
            size: [0.4, 0.3, 0.1]
        }
    );
    assert_eq!(base.collisions[0].name.as_deref(), Some("body_collision"));
    let fb = &doc.links[doc.link_index("finger_b_link").expect("link")];
    let urdf::Geometry::Mesh {
        filename, scale, ..
    } = &fb.visuals[0].geometry
    else {
        panic!("mesh expected")
    };
    assert_eq!(
        (filename.as_str(), *scale),
        ("meshes/finger.stl", Some([0.001; 3]))
    );
    let shoulder = &doc.joints[doc.joint_index("shoulder").expect("shoulder")];
    let s = 1.0 / 3f64.sqrt();
    assert!(
        shoulder.axis.iter().all(|a| (a - s).abs() < 1e-15),
        "axis normalised"
    );
    assert_eq!(shoulder.calibration.expect("calibration").rising, Some(0.1));
    let sc = shoulder.safety_controller.expect("safety");
    assert_eq!(
        (sc.soft_lower_limit, sc.k_position, sc.k_velocity),
        (-1.9, 10.0, 5.0)
    );
    let wheel = &doc.joints[doc.joint_index("wheel").expect("wheel")];
    assert_eq!(wheel.dynamics.expect("dynamics").damping, 0.1);
    let follow = &doc.joints[doc.joint_index("wrist_follow").expect("j")];
    let m = follow.mimic.as_ref().expect("mimic");
    assert_eq!(
        (m.joint.as_str(), m.multiplier, m.offset),
        ("elbow", -0.5, 0.25)
    );
    let limit = shoulder.limit.expect("limit");
    assert_eq!(
        (limit.lower, limit.upper, limit.effort, limit.velocity),
        (-2.0, 2.0, Some(50.0), Some(3.0))
    );
}

#[test]
fn regression_packages_are_found_by_their_package_xml_in_a_workspace() {
    // ws/src/REPO/FOLDER/package.xml naming the package (a nested
    // repository, a folder not named as its package): `--package-path
    // ws/src` used to find neither.
    let dir = std::env::temp_dir().join(format!("fkin-urdf-crawl-{}", std::process::id()));
    let src = dir.join("ws/src");
    let put = |rel: &str, text: &str| {
        let p = src.join(rel);
        std::fs::create_dir_all(p.parent().expect("parent")).expect("dirs");
        std::fs::write(p, text).expect("file");
    };
    let xml = |name: &str| {
        format!("<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name> {name} </name>\n</package>\n")
    };
    put(
        "franka_ros/qut_description/package.xml",
        &xml("qut_description"),
    );
    put("franka_ros/qut_description/meshes/a.stl", "solid");
    put(
        "clearpath/ridgeback_desc/package.xml",
        &xml("ridgeback_description"),
    );
    put("clearpath/ridgeback_desc/meshes/b.stl", "solid");
    // Ignored, hidden, and inside another package: not packages.
    put("old/COLCON_IGNORE", "");
    put("old/stale/package.xml", &xml("stale"));
    put(".git/hidden/package.xml", &xml("hidden"));
    put(
        "clearpath/ridgeback_desc/vendor/inner/package.xml",
        &xml("inner"),
    );
    let r = urdf::resources::Resolver::new(None, std::slice::from_ref(&src));
    assert_eq!(
        r.resolve("package://qut_description/meshes/a.stl"),
        Ok(src.join("franka_ros/qut_description/meshes/a.stl"))
    );
    assert_eq!(
        r.resolve("package://ridgeback_description/meshes/b.stl"),
        Ok(src.join("clearpath/ridgeback_desc/meshes/b.stl"))
    );
    for name in ["stale", "hidden", "inner"] {
        assert_eq!(urdf::resources::crawled_package(&src, name), None, "{name}");
    }
    // `$(find PKG)` in xacro, the same way.
    #[cfg(feature = "xacro")]
    {
        let xacro = dir.join("robot.urdf.xacro");
        std::fs::write(
        &xacro,
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="$(find ridgeback_description)"/></robot>"#,
    )
    .expect("file");
        let options = fkin::xacro::Options {
            package_paths: vec![src.clone()],
            ..fkin::xacro::Options::default()
        };
        let text = std::fs::read_to_string(&xacro).expect("read");
        let out = fkin::xacro::expand_str(&text, &xacro, Vec::<(String, String)>::new(), &options)
            .expect("expand");
        assert!(
            out.xml.contains("clearpath/ridgeback_desc\""),
            "{}",
            out.xml
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn resources_resolve_package_file_and_relative_uris() {
    let dir = std::env::temp_dir().join(format!("fkin-urdf-res-{}", std::process::id()));
    let pkg = dir.join("pkgs/my_robot/meshes");
    std::fs::create_dir_all(&pkg).expect("dirs");
    std::fs::create_dir_all(dir.join("urdf/meshes")).expect("dirs");
    std::fs::write(pkg.join("a.stl"), "solid").expect("file");
    std::fs::write(dir.join("urdf/meshes/b.stl"), "solid").expect("file");
    let abs = dir.join("urdf/meshes/b.stl");
    let urdf_path = dir.join("urdf/robot.urdf");
    let r = urdf::resources::Resolver::new(Some(&urdf_path), &[dir.join("pkgs")]);
    assert_eq!(
        r.resolve("package://my_robot/meshes/a.stl"),
        Ok(pkg.join("a.stl"))
    );
    assert_eq!(
        r.resolve("package:///my_robot/meshes/a.stl"),
        Ok(pkg.join("a.stl"))
    );
    assert_eq!(r.resolve("meshes/b.stl"), Ok(dir.join("urdf/meshes/b.stl")));
    assert_eq!(
        r.resolve(&format!("file://{}", abs.display())),
        Ok(abs.clone())
    );
    assert!(r.resolve("package://other/x.stl").is_err());
    assert!(r.resolve("file:///usr/Romeo/x.mesh").is_err());
    // A package folder that is the package itself.
    let r2 = urdf::resources::Resolver::new(None, &[dir.join("pkgs/my_robot")]);
    assert_eq!(
        r2.resolve("package://my_robot/meshes/a.stl"),
        Ok(pkg.join("a.stl"))
    );

    let text = r#"<robot name="r"><link name="a"><visual><geometry><mesh filename="package://my_robot/meshes/a.stl"/></geometry></visual>
<visual><geometry><mesh filename="meshes/missing.stl"/></geometry></visual>
<collision><geometry><mesh filename="meshes/missing.stl"/></geometry></collision></link></robot>"#;
    let parsed = urdf::parse(text, "robot.urdf").expect("parse");
    let w = r
        .check(&parsed.document, text, "robot.urdf")
        .expect("a warning");
    let WarningKind::UnresolvedResources(list) = &w.kind else {
        panic!("{w}")
    };
    assert_eq!(list.len(), 1, "each missing file once: {list:?}");
    assert_eq!(list[0].0, "meshes/missing.stl");
    assert_eq!(w.location.line, 2);
    std::fs::remove_dir_all(&dir).ok();
}

fn chain(n: usize) -> String {
    let mut s = String::from("<robot name=\"chain\">\n<link name=\"l0\"/>\n");
    for i in 1..n {
        s.push_str(&format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.001\" rpy=\"0 0.001 0\"/><axis xyz=\"0 0 1\"/></joint>\n",
            i - 1
        ));
    }
    s + "</robot>\n"
}

#[test]
fn ten_thousand_link_chain_loads_and_evaluates_without_recursion() {
    let text = chain(10_000);
    // A small stack: any recursion on depth would overflow it.
    let model = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            let model =
                urdf::load_model(&text, "chain.urdf", &ModelOptions::default()).expect("model");
            let mut data = Data::new(&model);
            forward_kinematics_frames(&model, &mut data, &vec![0.0; model.nq()]).expect("fk");
            let tip = data
                .frame(model.frame_id("l9999").expect("tip"))
                .unwrap()
                .translation;
            (model.nq(), tip)
        })
        .expect("thread")
        .join()
        .expect("no overflow");
    assert_eq!(model.0, 9_999);
    // Step k (1 mm) is pitched by k · 0.001 rad about y: its height is cos of that.
    assert!(
        (model.1[2]
            - (0..9_999)
                .map(|k| (k as f64 * 0.001).cos() * 0.001)
                .sum::<f64>())
        .abs()
            < 1e-9
    );
}

/// The document without source positions, for comparing a re-read document.
pub fn without_positions(mut d: Document) -> Document {
    d.offset = 0;
    for l in &mut d.links {
        l.offset = 0;
        if let Some(i) = &mut l.inertial {
            i.offset = 0;
        }
        let clear_geometry = |g: &mut urdf::Geometry| {
            if let urdf::Geometry::Mesh { offset, .. } = g {
                *offset = 0;
            }
        };
        for v in &mut l.visuals {
            v.offset = 0;
            clear_geometry(&mut v.geometry);
            if let Some(m) = &mut v.material {
                m.offset = 0;
            }
        }
        for c in &mut l.collisions {
            c.offset = 0;
            clear_geometry(&mut c.geometry);
        }
    }
    for m in &mut d.materials {
        m.offset = 0;
    }
    for j in &mut d.joints {
        j.offset = 0;
        j.parent_at = 0;
        j.child_at = 0;
        j.origin_at = 0;
        j.axis_given = false;
        if let Some(l) = &mut j.limit {
            l.offset = 0;
        }
        if let Some(m) = &mut j.mimic {
            m.at = 0;
        }
    }
    d
}

#[test]
fn parse_write_parse_keeps_every_element() {
    for name in [
        "all_joint_types.urdf",
        "two_link_arm.urdf",
        "wide_tree.urdf",
    ] {
        let (text, file) = read(name);
        let first = urdf::parse(&text, &file).expect("parse").document;
        let written = urdf::writer::to_urdf(&first).expect("write");
        let second = urdf::parse(&written, "written.urdf")
            .unwrap_or_else(|e| panic!("{name}: {}\n{written}", e.with_source()))
            .document;
        assert_eq!(
            without_positions(first),
            without_positions(second),
            "{name}"
        );
    }
}

/// FK of every link frame of `a` equals the frame of that name in `b`.
fn assert_same_links(a: &Model, b: &Model, samples: usize, what: &str) {
    assert_eq!(a.nq(), b.nq(), "{what}");
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    for q in fkin::random::configurations(a, samples, 11) {
        forward_kinematics_frames(a, &mut da, &q).expect("fk");
        forward_kinematics_frames(b, &mut db, &q).expect("fk");
        for (i, f) in a.frames().iter().enumerate() {
            if !matches!(f.kind, FrameKind::Link | FrameKind::Tool) {
                continue;
            }
            let g = b
                .frame_id_of_kind(&f.name, FrameKind::Link)
                .unwrap_or_else(|| panic!("{what}: no link '{}' in the export", f.name));
            assert_close(
                da.frame(fkin::FrameId(i)).unwrap(),
                db.frame(g).unwrap(),
                1e-12,
                &format!("{what}: {}", f.name),
            );
        }
    }
}

#[test]
fn model_to_urdf_keeps_kinematics_of_every_link() {
    let (text, file) = read("all_joint_types.urdf");
    let model = urdf::load_model(&text, &file, &ModelOptions::default()).expect("model");
    let written = urdf::writer::model_to_urdf(&model).expect("write");
    let back = urdf::load_model(&written, "written.urdf", &ModelOptions::default())
        .unwrap_or_else(|e| panic!("{}\n{written}", e.with_source()));
    assert_same_links(&model, &back, 100, "all_joint_types");
}

/// Frame and variable names of a model, in its order.
fn frame_and_variable_names(m: &Model) -> (Vec<String>, Vec<String>) {
    (
        m.frames().iter().map(|f| f.name.clone()).collect(),
        m.variables().iter().map(|v| v.name.clone()).collect(),
    )
}

#[test]
fn an_exported_urdf_reads_back_with_the_frames_and_variables_in_their_order() {
    // Fixed joints between moving ones (a tool flange, then a finger) and
    // trees: the export used to put every fixed joint last, so the frames
    // read back came in another order.
    for name in [
        "all_joint_types.urdf",
        "wide_tree.urdf",
        "two_link_arm.urdf",
    ] {
        let (text, file) = read(name);
        let model = urdf::load_model(&text, &file, &ModelOptions::default()).expect("model");
        let written = urdf::writer::model_to_urdf(&model).expect("write");
        let back = urdf::load_model(&written, "written.urdf", &ModelOptions::default())
            .unwrap_or_else(|e| panic!("{}\n{written}", e.with_source()));
        assert_eq!(
            frame_and_variable_names(&model),
            frame_and_variable_names(&back),
            "{name}\n{written}"
        );
    }
    // A link whose first child is fixed and whose second moves.
    let text = r#"<robot name="r">
  <link name="base"/><link name="a"/><link name="flange"/><link name="b"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="a"/><child link="flange"/>
    <origin xyz="0 0 0.1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;
    let model = urdf::load_model(text, "r.urdf", &ModelOptions::default()).expect("model");
    let written = urdf::writer::model_to_urdf(&model).expect("write");
    let back = urdf::load_model(&written, "written.urdf", &ModelOptions::default()).expect("back");
    assert_eq!(
        frame_and_variable_names(&model),
        frame_and_variable_names(&back),
        "{written}"
    );
}

#[test]
fn every_builtin_dh_robot_exports_to_urdf_with_identical_fk() {
    for (name, _) in fkin::robots::ALL {
        let table = fkin::robots::dh(name).expect("table");
        let model = table.to_model().expect("model");
        let written = urdf::writer::model_to_urdf(&model).expect("write");
        let back = urdf::load_model(&written, "dh.urdf", &ModelOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {}\n{written}", e.with_source()));
        assert_same_links(&model, &back, 50, name);
        // And against the DH table's own textbook evaluator.
        let mut data = Data::new(&back);
        for q in fkin::random::configurations(&model, 50, 5) {
            forward_kinematics_frames(&back, &mut data, &q).expect("fk");
            let frames = table.forward_kinematics(&q).unwrap();
            for (i, t) in frames.iter().enumerate().take(table.rows.len() + 1) {
                let f = back.frame_id(&format!("link{i}")).expect("link frame");
                assert_close(data.frame(f).unwrap(), t, 1e-12, &format!("{name} link{i}"));
            }
        }
    }
}

#[test]
fn a_joint_named_like_a_link_that_is_not_its_child_is_warned_about() {
    let text = r#"<robot name="r">
  <link name="base"/><link name="hip"/><link name="thigh"/>
  <joint name="hip" type="revolute"><parent link="hip"/><child link="thigh"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="base_hip" type="fixed"><parent link="base"/><child link="hip"/></joint>
</robot>"#;
    let parsed = urdf::parse(text, "r.urdf").expect("parse");
    let shared: Vec<_> = parsed
        .warnings
        .iter()
        .filter(|w| matches!(w.kind, WarningKind::SharedName { .. }))
        .collect();
    assert_eq!(shared.len(), 1, "{:?}", parsed.warnings);
    assert!(
        shared[0].to_string().contains("child link 'thigh'"),
        "{}",
        shared[0]
    );
    // A joint named like its own child link is one place: no warning.
    let same = text.replace(r#"<joint name="hip""#, r#"<joint name="thigh""#);
    let parsed = urdf::parse(&same, "r.urdf").expect("parse");
    assert!(
        !parsed
            .warnings
            .iter()
            .any(|w| matches!(w.kind, WarningKind::SharedName { .. })),
        "{:?}",
        parsed.warnings
    );
}

#[test]
fn a_dtd_is_refused_with_the_way_out_in_every_xml_reader() {
    let head = "<?xml version=\"1.0\"?>\n<!DOCTYPE r [ <!ENTITY L \"0.5\"> ]>\n";
    let urdf = format!("{head}<robot name=\"r\"><link name=\"a\"/></robot>");
    let e = urdf::load_model(&urdf, "d.urdf", &ModelOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("d.urdf:1:1:") && e.contains("remove it"),
        "{e}"
    );
    #[cfg(feature = "mjcf")]
    {
        let mjcf = format!("{head}<mujoco><worldbody/></mujoco>");
        let e = fkin::mjcf::parse(&mjcf, "d.xml", &Default::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("(DTD) is not read") && e.contains("remove it"),
            "{e}"
        );
    }
}
