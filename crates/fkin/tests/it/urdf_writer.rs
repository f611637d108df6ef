//! The URDF writer: what it writes reads back as the same document, and
//! what URDF cannot hold is an error, never a file fkin itself rejects.

use fkin::math::Transform;
use fkin::model::{JointSpec, JointType, ModelBuilder};
use fkin::urdf::{self, writer, JointKind};

use crate::urdf::without_positions;

fn round_trip(text: &str) -> (urdf::Document, urdf::Document) {
    let first = urdf::parse(text, "a.urdf").expect("parse").document;
    let written = writer::to_urdf(&first).expect("write");
    let second = urdf::parse(&written, "b.urdf")
        .unwrap_or_else(|e| panic!("{}\n{written}", e.with_source()))
        .document;
    (without_positions(first), without_positions(second))
}

#[test]
fn regression_newlines_tabs_and_returns_in_names_survive_a_round_trip() {
    // `a&#10;b` is a name with a newline; written raw it would come back
    // as `a b` (attribute values normalise whitespace to spaces).
    let text = r#"<robot name="r&#9;1"><link name="a&#10;b"/><link name="a b"/><link name="c&#13;"/>
      <joint name="j&#10;" type="fixed"><parent link="a&#10;b"/><child link="a b"/></joint>
      <joint name="k" type="fixed"><parent link="a b"/><child link="c&#13;"/></joint></robot>"#;
    let (first, second) = round_trip(text);
    assert_eq!(first.links[0].name, "a\nb");
    assert_eq!(first.name, "r\t1");
    assert_eq!(first, second);
}

#[test]
fn regression_a_nul_in_a_model_name_is_a_write_error_not_invalid_xml() {
    let mut b = ModelBuilder::new("r", "base");
    let spec = JointSpec::new(
        "j",
        JointType::Continuous {
            axis: [0.0, 0.0, 1.0],
        },
        Transform::IDENTITY,
    );
    b.add_body(b.root(), spec, "tip\0x").expect("body");
    let model = b.compile().expect("model");
    let e = writer::model_to_urdf(&model).expect_err("NUL");
    assert!(
        matches!(&e, writer::WriteError::Unrepresentable { code: 0, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("U+0000"), "{e}");
}

#[test]
fn regression_an_overflowing_origin_is_a_write_error_not_inf_in_the_file() {
    // Two fixed offsets of 1e308 compose to inf in x.
    let mut b = ModelBuilder::new("r", "base");
    let far = Transform::from_translation([1e308, 0.0, 0.0]);
    let l1 = b
        .add_body(b.root(), JointSpec::new("f1", JointType::Fixed, far), "l1")
        .expect("body");
    let spec = JointSpec::new(
        "j",
        JointType::Continuous {
            axis: [0.0, 0.0, 1.0],
        },
        far,
    );
    b.add_body(l1, spec, "l2").expect("body");
    let model = match b.compile() {
        Ok(model) => model,
        // A model core that rejects the overflow itself must name the joint.
        Err(e) => {
            assert!(e.to_string().contains('j'), "{e}");
            return;
        }
    };
    let e = writer::model_to_urdf(&model).expect_err("inf origin");
    assert!(matches!(e, writer::WriteError::NotFinite { .. }), "{e:?}");
    assert!(e.to_string().contains("joint 'j'"), "{e}");
}

#[test]
fn a_hand_built_document_with_inf_is_refused() {
    let mut doc = urdf::Document {
        name: "r".into(),
        ..Default::default()
    };
    for n in ["a", "b"] {
        doc.links.push(urdf::Link {
            name: n.into(),
            ..Default::default()
        });
    }
    let mut j = urdf::Joint::new("j", JointKind::Fixed, "a", "b");
    j.origin.xyz = [f64::INFINITY, 0.0, 0.0];
    doc.joints.push(j);
    let e = writer::to_urdf(&doc).expect_err("inf");
    assert_eq!(
        e.to_string(),
        "joint 'j': origin xyz: inf is not finite, which URDF cannot hold"
    );
}
