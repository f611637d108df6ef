//! URDF messages and leniency: what a newcomer's file gets, where it is,
//! and what `strict` turns into errors.

use fkin::urdf::{self, ErrorKind, ModelOptions, ParseOptions, WarningKind};

const ARM: &str = r#"<robot name="r"><link name="a"/><link name="b"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>LIMIT</joint></robot>"#;

fn arm(limit: &str) -> String {
    ARM.replace("LIMIT", limit)
}

fn warnings(text: &str) -> Vec<WarningKind> {
    urdf::parse(text, "r.urdf")
        .unwrap_or_else(|e| panic!("{}", e.with_source()))
        .warnings
        .into_iter()
        .map(|w| w.kind)
        .collect()
}

fn error(text: &str, file: &str) -> urdf::UrdfError {
    urdf::parse(text, file).expect_err("an error")
}

#[test]
fn regression_a_100_mb_line_error_prints_a_bounded_window() {
    let text = format!(
        "<robot name=\"r\"><link name=\"a\"/>{}<link name=\"b\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"1 oops 2\"/></joint></robot>",
        "<gazebo/>".repeat(2_000_000)
    );
    let e = error(&text, "big.urdf");
    let shown = e.with_source();
    assert!(shown.len() < 1000, "{} bytes", shown.len());
    assert!(shown.contains("oops"), "{shown}");
    // The caret sits under the token.
    let lines: Vec<&str> = shown.lines().collect();
    let col = lines[2].find('^').expect("caret");
    let shown_line: String = lines[1].chars().skip(col).take(4).collect();
    assert_eq!(shown_line, "oops", "{shown}");
}

#[test]
fn regression_a_nul_byte_says_not_text_and_is_never_echoed() {
    let text = "<robot name=\"r\">\n<link name=\"a\u{0}\"/></robot>";
    let e = error(text, "r.urdf");
    assert_eq!(*e.kind, ErrorKind::NotText(0));
    assert_eq!((e.location.line, e.location.column), (2, 14));
    let shown = e.with_source();
    assert!(shown.contains("not text"), "{shown}");
    assert!(!shown.contains('\0'), "{shown:?}");
}

#[test]
fn regression_a_non_xml_file_says_it_is_not_xml() {
    let e = error("name = \"puma\"\n[[joint]]\n", "robot.urdf");
    assert_eq!(*e.kind, ErrorKind::NotXml);
    assert!(e.to_string().contains("not XML"), "{e}");
}

#[test]
fn regression_xml_errors_give_their_position_once() {
    let e = error("<robot name=\"r\">\n<link name=\"a\"></robot>", "r.urdf");
    let msg = e.to_string();
    assert_eq!(msg.matches("2:").count(), 1, "{msg}");
    assert!(msg.starts_with("r.urdf:2:"), "{msg}");
}

#[test]
fn regression_xacro_files_are_named_with_how_to_expand_them() {
    let text = r#"<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="arm.xacro"/>
  <xacro:arm prefix="left"/>
</robot>"#;
    let e = error(text, "robot.urdf.xacro");
    assert!(matches!(&*e.kind, ErrorKind::Xacro(_)), "{e}");
    assert_eq!(e.location.line, 3);
    assert!(
        e.to_string()
            .contains("xacro robot.urdf.xacro > robot.urdf"),
        "{e}"
    );
    // Without the namespace declaration, and with no links at all.
    let e = error("<robot name=\"r\"><xacro:arm/></robot>", "r.urdf");
    assert!(matches!(&*e.kind, ErrorKind::Xacro(_)), "{e}");
    let e = error("<robot name=\"r\"></robot>", "r.urdf.xacro");
    assert!(matches!(&*e.kind, ErrorKind::Xacro(_)), "{e}");
}

#[test]
fn regression_a_limit_without_lower_and_upper_warns_that_the_joint_cannot_move() {
    let w = warnings(&arm(r#"<limit effort="1" velocity="1"/>"#));
    assert!(
        w.iter()
            .any(|k| matches!(k, WarningKind::CannotMove { why, .. } if why.contains("[0, 0]"))),
        "{w:?}"
    );
    assert!(warnings(&arm(
        r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#
    ))
    .is_empty());
}

#[test]
fn regression_axis_length_is_judged_after_scaling() {
    for axis in ["1e308 1e308 1e308", "0 0 1e-300"] {
        let text = arm(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#)
            .replace("0 0 1\"/>", &format!("{axis}\"/>"));
        let parsed = urdf::parse(&text, "r.urdf").unwrap_or_else(|e| panic!("{axis}: {e}"));
        let a = parsed.document.joints[0].axis;
        let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        assert!((norm - 1.0).abs() < 1e-15, "{axis}: {a:?}");
    }
    let zero = arm(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#)
        .replace("0 0 1\"/>", "0 0 0\"/>");
    assert!(matches!(
        *error(&zero, "r.urdf").kind,
        ErrorKind::BadAxis { .. }
    ));
}

#[test]
fn regression_lower_above_upper_is_no_limit_in_validation_and_model_alike() {
    let text = arm(r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#);
    let w = warnings(&text);
    assert!(
        w.iter()
            .any(|k| matches!(k, WarningKind::LimitOrder { .. })),
        "{w:?}"
    );
    let model = urdf::load_model(&text, "r.urdf", &ModelOptions::default()).expect("model");
    let v = &model.variables()[0];
    assert_eq!((v.lower, v.upper), (f64::NEG_INFINITY, f64::INFINITY));
    assert!(model.limit_violations(&[5.0]).expect("q").is_empty());
    let e = urdf::parse_with(&text, "r.urdf", &ParseOptions::strict()).expect_err("strict");
    assert!(
        matches!(&*e.kind, ErrorKind::Strict(WarningKind::LimitOrder { .. })),
        "{e}"
    );
    assert_eq!(e.location.line, 2);
}

#[test]
fn regression_limits_on_continuous_joints_never_fail_the_model_builder() {
    let text = arm(r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#)
        .replace("type=\"revolute\"", "type=\"continuous\"");
    let model = urdf::load_model(&text, "r.urdf", &ModelOptions::default())
        .unwrap_or_else(|e| panic!("{}", e.with_source()));
    assert_eq!(model.nq(), 1);
}

#[test]
fn regression_floating_base_name_clashes_point_at_the_definition_with_a_hint() {
    let text = "<robot name=\"r\">\n<link name=\"universe\"/></robot>";
    let e = urdf::load_model(text, "r.urdf", &ModelOptions::floating()).expect_err("clash");
    assert!(
        matches!(&*e.kind, ErrorKind::FloatingBaseClash { .. }),
        "{e}"
    );
    assert_eq!(e.location.line, 2);
    assert!(e.to_string().contains("rename"), "{e}");
    let text = arm(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#)
        .replace("name=\"j\"", "name=\"root_joint\"");
    let e = urdf::load_model(&text, "r.urdf", &ModelOptions::floating()).expect_err("clash");
    assert!(e.to_string().contains("joint 'root_joint'"), "{e}");
}

#[test]
fn lenient_where_kinematics_does_not_care_and_strict_makes_each_an_error() {
    let base = r#"<robot name="r"><link name="a">X</link></robot>"#;
    let cases = [
        (
            "<inertial><mass value=\"1\"/></inertial>",
            "inertia",
        ),
        (
            "<visual><geometry><capsule radius=\"1\" length=\"2\"/></geometry></visual><collision><geometry><plane normal=\"0 0 1\"/></geometry></collision>",
            "capsule",
        ),
        (
            "<visual><geometry><mesh filename=\"m.stl\" scale=\"2\"/></geometry></visual>",
            "uniform",
        ),
        (
            "<drake:proximity_properties/><visual drake:accepting_renderer=\"x\"><geometry><box size=\"1 1 1\"/></geometry></visual>",
            "drake",
        ),
    ];
    for (inner, word) in cases {
        let text = base.replace('X', inner);
        let parsed = urdf::parse(&text, "r.urdf").unwrap_or_else(|e| panic!("{inner}: {e}"));
        let lenient: Vec<_> = parsed
            .warnings
            .iter()
            .filter(|w| w.kind.is_lenience())
            .collect();
        assert!(!lenient.is_empty(), "{inner}: {:?}", parsed.warnings);
        assert!(lenient[0].to_string().contains(word), "{}", lenient[0]);
        let e = urdf::parse_with(&text, "r.urdf", &ParseOptions::strict()).expect_err("strict");
        assert!(matches!(&*e.kind, ErrorKind::Strict(_)), "{inner}: {e}");
    }
    // The uniform scale is used, the Drake visual kept.
    let text = base.replace('X', cases[2].0);
    let doc = urdf::parse(&text, "r.urdf").expect("ok").document;
    assert!(matches!(
        doc.links[0].visuals[0].geometry,
        urdf::Geometry::Mesh {
            scale: Some([2.0, 2.0, 2.0]),
            ..
        }
    ));
    let text = base.replace('X', cases[3].0);
    assert_eq!(
        urdf::parse(&text, "r.urdf").expect("ok").document.links[0]
            .visuals
            .len(),
        1
    );
    // Whitespace before the declaration.
    let text = format!("\n  <?xml version=\"1.0\"?>\n{}", base.replace('X', ""));
    let w = warnings(&text);
    assert_eq!(w, vec![WarningKind::SpaceBeforeDeclaration]);
    assert!(urdf::parse_with(&text, "r.urdf", &ParseOptions::strict()).is_err());
}

#[test]
fn a_truncated_file_and_a_model_error_point_where_they_are() {
    // The end of the stream is where the text stops, not 1:1.
    let cut = "<robot name=\"r\"><link name=\"a\"/>\n<link name=\"b\"";
    let e = error(cut, "cut.urdf");
    assert_eq!(
        (e.location.line, e.location.column),
        (2, 15),
        "{}",
        e.with_source()
    );
    let open = "<robot name=\"r\"><link name=\"a\"/>\n<link";
    let e = error(open, "open.urdf");
    assert_eq!(e.location.line, 2, "{}", e.with_source());
    // An origin too large to compose: at its xyz, not at <robot>.
    let text = arm(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#)
        .replace("<axis", "<origin xyz=\"1e300 0 0\"/><axis");
    let doc = urdf::parse(&text, "big.urdf").unwrap();
    let e = doc
        .build(&text, "big.urdf", &ModelOptions::default())
        .expect_err("too large");
    assert_eq!(
        (e.location.line, e.location.column),
        (2, 81),
        "{}",
        e.with_source()
    );
}

#[test]
fn regression_a_duplicate_name_gives_the_first_definition_as_file_line_column() {
    // Both links on one line: a line alone would not say which is first.
    let text = "<robot name=\"r\">\n  <link name=\"a\"/><link name=\"a\"/>\n</robot>";
    let e = error(text, "dup.urdf");
    assert_eq!((e.location.line, e.location.column), (2, 19));
    assert_eq!(
        e.to_string(),
        "dup.urdf:2:19: error: duplicate link name 'a' (first defined at dup.urdf:2:3); \
         rename one of them"
    );
    let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\n\
        <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\
        <joint name=\"j\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>";
    let e = error(text, "dup.urdf");
    assert_eq!(
        e.to_string(),
        "dup.urdf:2:73: error: duplicate joint name 'j' (first defined at dup.urdf:2:1); \
         rename one of them"
    );
    let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n\
        <joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\
        <joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint></robot>";
    let e = error(text, "two.urdf");
    assert!(
        e.to_string()
            .ends_with("joint 'j2' and joint 'j1' (at two.urdf:2:1) both name it as child"),
        "{e}"
    );
}

#[test]
fn regression_a_model_error_points_at_the_value_at_fault_not_at_its_joint() {
    let built = |text: &str| {
        urdf::parse(text, "r.urdf")
            .unwrap_or_else(|e| panic!("{}", e.with_source()))
            .build(text, "r.urdf", &ModelOptions::default())
            .expect_err("a model error")
    };
    let at = |e: &urdf::UrdfError| (e.location.line, e.location.column);
    let link = |n: &str| format!("<link name=\"{n}\"/>");
    let fixed = |name: &str, parent: &str, child: &str, inner: &str| {
        format!(
            "<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/>\
             <child link=\"{child}\"/>{inner}</joint>"
        )
    };
    // Too large alone: at the xyz value, after rpy.
    let text = format!(
        "<robot name=\"r\">{}{}\n{}</robot>",
        link("a"),
        link("b"),
        fixed(
            "j",
            "a",
            "b",
            "\n  <origin rpy=\"0 0 0\" xyz=\"0 1e200 0\"/>"
        )
    );
    let e = built(&text);
    assert!(matches!(&*e.kind, ErrorKind::Model(_)), "{e}");
    assert_eq!(at(&e), (3, 28), "{}", e.with_source());
    // Too large with the fixed joints above it: at the second one's xyz.
    let text = format!(
        "<robot name=\"r\">{}{}{}\n{}\n{}</robot>",
        link("a"),
        link("b"),
        link("c"),
        fixed("j1", "a", "b", "<origin xyz=\"1e150 0 0\"/>"),
        fixed("j2", "b", "c", "<origin xyz=\"1e150 0 0\"/>")
    );
    let e = built(&text);
    assert!(e.to_string().contains("'j2'"), "{e}");
    assert_eq!(at(&e), (3, 79), "{}", e.with_source());
    // A mimic chain that overflows: at the <mimic> of the joint named.
    let slide = |name: &str, parent: &str, child: &str, inner: &str| {
        format!(
            "<joint name=\"{name}\" type=\"prismatic\"><parent link=\"{parent}\"/>\
             <child link=\"{child}\"/><limit lower=\"-1\" upper=\"1\"/>{inner}</joint>\n"
        )
    };
    let text = format!(
        "<robot name=\"r\">{}{}{}{}\n{}{}{}</robot>",
        link("a"),
        link("b"),
        link("c"),
        link("d"),
        slide("j1", "a", "b", ""),
        slide("j2", "b", "c", "<mimic joint=\"j1\" multiplier=\"1e200\"/>"),
        slide("j3", "c", "d", "<mimic joint=\"j2\" multiplier=\"1e200\"/>")
    );
    let e = built(&text);
    assert!(e.to_string().contains("'j3'"), "{e}");
    assert_eq!(at(&e), (4, 99), "{}", e.with_source());
}

#[test]
fn an_origin_angle_beyond_a_full_turn_warns_that_urdf_wants_radians() {
    let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\n<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><origin rpy=\"0 90 0\"/></joint></robot>";
    let parsed = urdf::parse(text, "r.urdf").unwrap();
    let w = parsed
        .warnings
        .iter()
        .find(|w| matches!(w.kind, WarningKind::AngleInDegrees { .. }))
        .unwrap_or_else(|| panic!("{:?}", parsed.warnings));
    let shown = w.to_string();
    assert!(
        shown.starts_with("r.urdf:2:")
            && shown.contains("90 rad is more than a full turn")
            && shown.contains("write 1.570796"),
        "{shown}"
    );
    assert!(
        !w.kind.is_lenience(),
        "a valid file: not an error under --strict"
    );
    // Too large for either unit: short, and no degrees to write.
    let huge = text.replace("0 90 0", "1e308 0 0");
    let parsed = urdf::parse(&huge, "r.urdf").unwrap();
    let shown = parsed.warnings[0].to_string();
    assert!(
        shown.contains("1e308 rad is more than a full turn") && shown.contains("check the value"),
        "{shown}"
    );
    assert!(shown.len() < 200 && !shown.contains("write"), "{shown}");
    // A full turn, or a little under, is no warning.
    for rpy in ["0 6.283185307179586 0", "-6.2 3.1 0", "0 0 0"] {
        let t = text.replace("0 90 0", rpy);
        assert!(
            !warnings(&t)
                .iter()
                .any(|k| matches!(k, WarningKind::AngleInDegrees { .. })),
            "{rpy}"
        );
    }
}

#[test]
fn revolute_limits_beyond_two_turns_warn_that_urdf_wants_radians() {
    let limit = |lo: &str, hi: &str| {
        format!("<limit lower=\"{lo}\" upper=\"{hi}\" effort=\"1\" velocity=\"1\"/>")
    };
    let text = arm(&limit("-170", "170"));
    let parsed = urdf::parse(&text, "r.urdf").unwrap();
    let w = parsed
        .warnings
        .iter()
        .find(|w| matches!(w.kind, WarningKind::LimitInDegrees { .. }))
        .unwrap_or_else(|| panic!("{:?}", parsed.warnings));
    let shown = w.to_string();
    assert!(
        shown.starts_with("r.urdf:2:")
            && shown.contains("joint 'j': limits -170 .. 170 rad are more than two full turns")
            && shown.contains("write lower=\"-2.967060\" upper=\"2.967060\""),
        "{shown}"
    );
    assert!(
        !w.kind.is_lenience(),
        "a valid file: not an error under --strict"
    );
    // A wrist of ±400° (6.98 rad), two turns, ±1e16 for "no limit" (as
    // example-robot-data's iris rotors), a prismatic joint's metres and a
    // continuous joint's ignored limits are no warning.
    for (kind, lo, hi) in [
        ("revolute", "-1e16", "1e16"),
        ("revolute", "0", "3600.5"),
        ("revolute", "-6.98", "6.98"),
        ("revolute", "-12.566370614359172", "0"),
        ("prismatic", "-170", "170"),
        ("continuous", "-170", "170"),
    ] {
        let t = arm(&limit(lo, hi)).replace("type=\"revolute\"", &format!("type=\"{kind}\""));
        assert!(
            !warnings(&t)
                .iter()
                .any(|k| matches!(k, WarningKind::LimitInDegrees { .. })),
            "{kind} {lo} {hi}"
        );
    }
}

#[test]
fn what_check_urdf_refuses_warns_and_is_an_error_under_strict() {
    // urdfdom (check_urdf) refuses each of these files; fkin reads them,
    // says so, and `strict` refuses them too.
    let limit = arm(r#"<limit lower="-1" upper="1" velocity="1"/>"#);
    let dynamics = arm(r#"<limit lower="-1" upper="1" effort="1" velocity="1"/><dynamics/>"#);
    let materials = r#"<robot name="r">
<material name="m"><color rgba="1 0 0 1"/></material>
<material name="m"><color rgba="0 0 1 1"/></material>
<link name="a"><visual><geometry><box size="1 1 1"/></geometry><material name="m"/></visual></link></robot>"#;
    let cases: [(&str, &str, usize); 3] = [
        (&limit, "no 'effort'", 2),
        (
            &dynamics,
            "<dynamics> has neither 'damping' nor 'friction'",
            2,
        ),
        (
            materials,
            "material 'm' is defined twice at robot level (first on line 2)",
            3,
        ),
    ];
    for (text, words, line) in cases {
        let parsed = urdf::parse(text, "r.urdf").unwrap_or_else(|e| panic!("{e}"));
        let w: Vec<_> = parsed
            .warnings
            .iter()
            .filter(|w| w.kind.is_lenience())
            .collect();
        assert!(
            w.len() == 1 && w[0].to_string().contains(words) && w[0].location.line == line,
            "{words}: {:?}",
            parsed.warnings
        );
        let e = urdf::parse_with(text, "r.urdf", &ParseOptions::strict()).expect_err("strict");
        assert!(
            matches!(&*e.kind, ErrorKind::Strict(_)) && e.location.line == line,
            "{e}"
        );
    }
    // The first definition of the material is the one used.
    let doc = urdf::parse(materials, "r.urdf").expect("ok").document;
    assert_eq!(doc.materials.len(), 1);
    assert_eq!(doc.materials[0].color, Some([1.0, 0.0, 0.0, 1.0]));
}

#[test]
fn a_joint_from_a_link_to_itself_and_a_mimic_of_an_unknown_joint_say_what_they_are() {
    let e = error(
        r#"<robot name="r"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="a"/></joint></robot>"#,
        "r.urdf",
    );
    assert!(
        matches!(&*e.kind, ErrorKind::SelfJoint { joint, link } if joint == "j" && link == "a"),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("has link 'a' as both parent and child"),
        "{e}"
    );
    // `jj` is nearest `j`, the joint itself: following it is a cycle, so it
    // is not suggested.
    let e = error(
        r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="continuous"><parent link="a"/><child link="b"/><mimic joint="jj"/></joint></robot>"#,
        "r.urdf",
    );
    assert!(!e.to_string().contains("did you mean"), "{e}");
}
