//! Inputs large enough that a quadratic or cubic pass would take minutes in
//! a debug build: each must load in about a second (no timing is asserted;
//! a regression shows as a test that does not finish).

use std::fmt::Write as _;

use fkin::urdf::{self, resources::Resolver, ModelOptions, WarningKind};

#[test]
fn regression_ten_thousand_joint_mimic_chain_resolves_in_linear_time() {
    let n = 10_000;
    let mut s = String::from("<robot name=\"r\"><link name=\"l0\"/>\n");
    for i in 1..=n {
        let mimic = if i > 1 {
            format!(
                "<mimic joint=\"j{}\" multiplier=\"1\" offset=\"0.5\"/>",
                i - 1
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{i}\"/><axis xyz=\"0 0 1\"/>{mimic}</joint>",
            i - 1
        );
    }
    s.push_str("</robot>\n");
    let model = urdf::load_model(&s, "mimic.urdf", &ModelOptions::default()).expect("loads");
    assert_eq!(model.nq(), 1);
    // Joint k follows j1 with offset 0.5·(k − 1): the composed chain is exact.
    let mut data = fkin::Data::new(&model);
    fkin::forward_kinematics_frames(&model, &mut data, &[0.0]).expect("fk");
    let tip = model.frame_id("l4").expect("l4");
    let angle: f64 = (0..4).map(|k| 0.5 * k as f64).sum();
    let r = data.frame(tip).expect("frame").rotation.0;
    assert!((r[1][0] - angle.sin()).abs() < 1e-12, "{r:?}");
}

#[test]
fn regression_mimic_cycle_in_a_long_chain_is_still_found() {
    let mut b = fkin::ModelBuilder::new("r", "l0");
    let mut body = b.root();
    for i in 1..=3000 {
        let mut spec = fkin::model::JointSpec::new(
            format!("j{i}"),
            fkin::model::JointType::Continuous {
                axis: [0.0, 0.0, 1.0],
            },
            fkin::math::Transform::IDENTITY,
        );
        spec.mimic = Some(fkin::model::MimicSpec {
            master: format!("j{}", if i == 1 { 3000 } else { i - 1 }),
            multiplier: 1.0,
            offset: 0.0,
        });
        body = b.add_body(body, spec, format!("l{i}")).expect("body");
    }
    match b.compile() {
        Err(fkin::model::ModelError::MimicCycle(names)) => {
            assert_eq!(names.len(), 3001);
            assert_eq!(names.first(), names.last());
        }
        other => panic!("expected a mimic cycle, got {other:?}"),
    }
}

#[test]
fn regression_hundred_thousand_distinct_unknown_elements_are_counted_in_linear_time() {
    let n = 100_000;
    let mut s = String::from("<robot name=\"r\"><link name=\"a\"/>");
    for i in 0..n {
        let _ = write!(s, "<u{i}/>");
    }
    s.push_str("<u7/></robot>");
    let parsed = urdf::parse(&s, "u.urdf").expect("parses");
    let skipped: Vec<_> = parsed
        .warnings
        .iter()
        .filter_map(|w| match &w.kind {
            WarningKind::Skipped(kinds) => Some(kinds),
            _ => None,
        })
        .collect();
    assert_eq!(skipped.len(), 1, "one line for every skipped kind");
    assert_eq!(skipped[0].len(), n);
    assert_eq!(skipped[0][7], ("u7".to_string(), 2));
    // The message stays one short line.
    let text = parsed.warnings[0].to_string();
    assert!(text.len() < 300, "{text}");
    assert!(
        text.contains("and 99990 more of 99990 other kinds"),
        "{text}"
    );
}

#[test]
fn regression_hundred_thousand_missing_meshes_are_listed_in_linear_time() {
    let n = 100_000;
    let mut s = String::from("<robot name=\"r\"><link name=\"a\">");
    for i in 0..n {
        let _ = write!(
            s,
            "<visual><geometry><mesh filename=\"package://p/m{i}.stl\"/></geometry></visual>"
        );
    }
    // A repeated URI is listed once.
    s.push_str("<collision><geometry><mesh filename=\"package://p/m3.stl\"/></geometry></collision></link></robot>");
    let parsed = urdf::parse(&s, "m.urdf").expect("parses");
    let resolver = Resolver {
        base_dir: None,
        package_paths: Vec::new(),
    };
    let w = resolver
        .check(&parsed.document, &s, "m.urdf")
        .expect("missing files");
    match w.kind {
        WarningKind::UnresolvedResources(list) => assert_eq!(list.len(), n),
        other => panic!("{other:?}"),
    }
}
