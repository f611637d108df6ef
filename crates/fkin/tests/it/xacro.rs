//! xacro expansion: every language feature on small files, with the
//! expected output written by hand from the ROS 2 xacro rules, and error
//! positions with the macro and include stack.

use std::path::{Path, PathBuf};

use fkin::xacro::{expand, expand_document, ErrorKind, Frame, Options, XacroError};

const NS: &str = r#"xmlns:xacro="http://www.ros.org/wiki/xacro""#;

/// A fresh folder for one test's files.
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fkin-xacro-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(d: &Path, name: &str, text: &str) -> PathBuf {
    let p = d.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&p, text).unwrap();
    p
}

/// The output without the XML declaration and banner, whitespace collapsed.
fn body(xml: &str) -> String {
    let doc = roxmltree::Document::parse(xml).unwrap();
    fn walk(n: roxmltree::Node, out: &mut String) {
        if n.is_element() {
            out.push('<');
            out.push_str(n.tag_name().name());
            let mut attrs: Vec<_> = n.attributes().map(|a| (a.name(), a.value())).collect();
            attrs.sort();
            for (k, v) in attrs {
                out.push_str(&format!(" {k}=\"{v}\""));
            }
            out.push('>');
            for c in n.children() {
                walk(c, out);
            }
            out.push_str(&format!("</{}>", n.tag_name().name()));
        } else if n.is_text() {
            out.push_str(
                &n.text()
                    .unwrap_or("")
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" "),
            );
        }
    }
    let mut s = String::new();
    walk(doc.root_element(), &mut s);
    s
}

fn run(name: &str, text: &str) -> String {
    run_args(name, text, &[])
}

fn run_args(name: &str, text: &str, args: &[(&str, &str)]) -> String {
    let d = dir(name);
    let p = write(&d, "robot.urdf.xacro", text);
    let args: Vec<(String, String)> = args
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    body(&expand(&p, args, &Options::default()).unwrap())
}

fn fail(name: &str, text: &str) -> XacroError {
    let d = dir(name);
    let p = write(&d, "robot.urdf.xacro", text);
    expand(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap_err()
}

fn line_col(e: &XacroError) -> (usize, usize) {
    let l = e.location.as_ref().expect("a location");
    (l.line, l.column)
}

#[test]
fn properties_numbers_and_strings_print_as_python() {
    let out = run(
        "props",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="w" value="0.5"/>
  <xacro:property name="n" value="3"/>
  <xacro:property name="flag" value="true"/>
  <xacro:property name="q" value="'quoted'"/>
  <a v="${{w * 2}}" i="${{n // 2}}" d="${{n / 2}}" b="${{flag}}" s="${{q}}" t="x${{n}}y" e="${{1e-5 * 1}}"/>
</robot>"#
        ),
    );
    assert_eq!(
        out,
        r#"<robot name="r"><a b="True" d="1.5" e="1e-05" i="1" s="quoted" t="x3y" v="1.0"></a></robot>"#
    );
}

#[test]
fn properties_are_lazy_and_see_later_definitions() {
    let out = run(
        "lazy",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="a" value="${{b + 1}}"/>
  <xacro:property name="b" value="2"/>
  <x v="${{a}}"/>
  <xacro:property name="c" value="${{b}}" lazy_eval="false"/>
  <xacro:property name="b" value="10"/>
  <y v="${{c}} ${{b}}"/>
</robot>"#
        ),
    );
    assert_eq!(
        out,
        r#"<robot name="r"><x v="3"></x><y v="2 10"></y></robot>"#
    );
}

#[test]
fn circular_properties_are_an_error_at_the_definition() {
    let e = fail(
        "circular",
        &format!(
            "<robot name=\"r\" {NS}>\n  <xacro:property name=\"a\" value=\"${{b}}\"/>\n  <xacro:property name=\"b\" value=\"${{a}}\"/>\n  <x v=\"${{a}}\"/>\n</robot>"
        ),
    );
    assert_eq!(e.kind, ErrorKind::Property);
    assert!(e.message.contains("a -> b -> a"), "{}", e.message);
    assert_eq!(line_col(&e).0, 2);
}

#[test]
fn property_default_remove_and_scopes() {
    let out = run(
        "scopes",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="p" value="1"/>
  <xacro:property name="p" default="2"/>
  <xacro:property name="d" default="5"/>
  <xacro:macro name="m">
    <xacro:property name="g" value="7" scope="global"/>
    <xacro:property name="up" value="8" scope="parent"/>
    <xacro:property name="local" value="9"/>
  </xacro:macro>
  <xacro:m/>
  <a p="${{p}}" d="${{d}}" g="${{g}}" up="${{up}}" l="${{'local' in python.dir() if False else 0}}"/>
  <xacro:property name="p" remove="true"/>
  <xacro:property name="p" default="3"/>
  <b p="${{p}}"/>
</robot>"#
        ),
    );
    assert_eq!(
        out,
        r#"<robot name="r"><a d="5" g="7" l="0" p="1" up="8"></a><b p="3"></b></robot>"#
    );
    let e = fail(
        "scopes-local",
        &format!(
            "<robot name=\"r\" {NS}>\n<xacro:macro name=\"m\"><xacro:property name=\"local\" value=\"9\"/></xacro:macro>\n<xacro:m/>\n<a v=\"${{local}}\"/></robot>"
        ),
    );
    assert!(
        e.message.contains("name 'local' is not defined"),
        "{}",
        e.message
    );
    assert_eq!(line_col(&e), (4, 7));
}

#[test]
fn block_properties_insert_their_content() {
    let out = run(
        "blockprop",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="s" value="2"/>
  <xacro:property name="geom"><box size="${{s}} 1 1"/><sphere radius="1"/></xacro:property>
  <link name="l"><xacro:insert_block name="geom"/></link>
</robot>"#
        ),
    );
    assert_eq!(
        out,
        r#"<robot name="r"><link name="l"><box size="2 1 1"></box><sphere radius="1"></sphere></link></robot>"#
    );
}

#[test]
fn macros_with_defaults_forwarding_and_blocks() {
    let out = run(
        "macros",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="prefix" value="left_"/>
  <xacro:macro name="link" params="name prefix:=^ size:=^|3 len:=2 *origin **extra">
    <link name="${{prefix}}${{name}}" size="${{size}}" len="${{len}}">
      <xacro:insert_block name="origin"/>
      <xacro:insert_block name="extra"/>
    </link>
  </xacro:macro>
  <xacro:link name="a" len="${{1 + 1.5}}">
    <origin xyz="0 0 ${{prefix == 'left_'}}"/>
    <extra><mass value="1"/><inertia ixx="1"/></extra>
  </xacro:link>
</robot>"#
        ),
    );
    assert_eq!(
        out,
        r#"<robot name="r"><link len="2.5" name="left_a" size="3"><origin xyz="0 0 True"></origin><mass value="1"></mass><inertia ixx="1"></inertia></link></robot>"#
    );
}

#[test]
fn macro_errors_name_the_call_and_the_stack() {
    let text = format!(
        "<robot name=\"r\" {NS}>\n  <xacro:macro name=\"inner\" params=\"x\">\n    <a v=\"${{x + undefined_thing}}\"/>\n  </xacro:macro>\n  <xacro:macro name=\"arm\" params=\"\">\n    <xacro:inner x=\"1\"/>\n  </xacro:macro>\n  <xacro:arm/>\n</robot>"
    );
    let e = fail("stack", &text);
    assert_eq!(e.kind, ErrorKind::Expression);
    assert!(
        e.message.contains("name 'undefined_thing' is not defined"),
        "{}",
        e.message
    );
    assert_eq!(line_col(&e), (3, 11));
    let frames: Vec<String> = e.stack.iter().map(ToString::to_string).collect();
    assert_eq!(frames.len(), 2, "{frames:?}");
    assert!(
        frames[0].starts_with("in macro 'inner' called from ")
            && frames[0].ends_with("robot.urdf.xacro:6:5"),
        "{frames:?}"
    );
    assert!(
        frames[1].starts_with("in macro 'arm' called from ")
            && frames[1].ends_with("robot.urdf.xacro:8:3"),
        "{frames:?}"
    );
    let shown = e.to_string();
    assert!(
        shown.contains("robot.urdf.xacro:3:11: error: name 'undefined_thing'"),
        "{shown}"
    );

    for (name, call, want) in [
        ("unknown", "<xacro:nope/>", "unknown macro name: xacro:nope"),
        (
            "badparam",
            "<xacro:inner x=\"1\" y=\"2\"/>",
            "invalid parameter \"y\"",
        ),
        ("missing", "<xacro:inner/>", "undefined parameters [x]"),
        (
            "blocks",
            "<xacro:inner x=\"1\"><b/></xacro:inner>",
            "unused block \"b\"",
        ),
    ] {
        let e = fail(
            name,
            &format!("<robot name=\"r\" {NS}>\n<xacro:macro name=\"inner\" params=\"x\"><a v=\"${{x}}\"/></xacro:macro>\n  {call}\n</robot>"),
        );
        assert_eq!(e.kind, ErrorKind::Macro, "{name}");
        assert!(e.message.contains(want), "{name}: {}", e.message);
        assert_eq!(line_col(&e).0, 3, "{name}");
    }
}

#[test]
fn recursion_is_bounded() {
    let d = dir("recursion");
    let options = Options {
        max_macro_depth: 40,
        max_nodes: 20_000,
        ..Options::default()
    };
    let p = write(
        &d,
        "r.xacro",
        &format!("<robot name=\"r\" {NS}>\n<xacro:macro name=\"m\"><xacro:m/></xacro:macro>\n<xacro:m/>\n</robot>"),
    );
    let e = expand(&p, Vec::<(String, String)>::new(), &options).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Limit);
    assert!(e.message.contains("nested deeper than 40"), "{}", e.message);
    assert_eq!(e.stack.len(), 40);
    // For people, the 39 calls from inside the macro are one line, the
    // top-level call another.
    let lines = e.stack_lines();
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(
        lines[0].ends_with("r.xacro:2:23 (39 times in a row)"),
        "{lines:?}"
    );
    assert!(lines[1].ends_with("r.xacro:3:1"), "{lines:?}");
    assert_eq!(e.to_string().lines().count(), 3, "{e}");
    // A macro whose output doubles at each level stops at a bound (the one
    // on call stacks, here: each level's call leaves one).
    let p = write(
        &d,
        "r2.xacro",
        &format!(
            "<robot name=\"r\" {NS}>\n<xacro:macro name=\"m\" params=\"n\"><xacro:if value=\"${{n > 0}}\"><xacro:m n=\"${{n-1}}\"/><xacro:m n=\"${{n-1}}\"/></xacro:if><x/></xacro:macro>\n<xacro:m n=\"30\"/>\n</robot>"
        ),
    );
    let e = expand(&p, Vec::<(String, String)>::new(), &options).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Limit);
    assert!(e.message.contains("exceed 5000"), "{}", e.message);
    // Wide instead of deep: a hundred calls of 500 nodes each stop at the
    // node bound.
    let x500 = "<x/>".repeat(500);
    let ten = |name: &str, inner: &str| {
        format!(
            "<xacro:macro name=\"{name}\">{}</xacro:macro>",
            format!("<xacro:{inner}/>").repeat(10)
        )
    };
    let p = write(
        &d,
        "r4.xacro",
        &format!(
            "<robot name=\"r\" {NS}>\n<xacro:macro name=\"big\">{x500}</xacro:macro>{}{}\n<xacro:hundred/>\n</robot>",
            ten("ten", "big"),
            ten("hundred", "ten")
        ),
    );
    let e = expand(&p, Vec::<(String, String)>::new(), &options).unwrap_err();
    assert!(
        e.message.contains("more than 20000 XML nodes"),
        "{}",
        e.message
    );
    // One that doubles its calls but outputs a node only at the bottom
    // stops at the bound on call stacks kept for the source map (a quarter
    // of the nodes), before the memory fills.
    let p = write(
        &d,
        "r3.xacro",
        &format!(
            "<robot name=\"r\" {NS}>\n<xacro:macro name=\"m\" params=\"n\"><xacro:if value=\"${{n > 0}}\"><xacro:m n=\"${{n-1}}\"/><xacro:m n=\"${{n-1}}\"/></xacro:if><xacro:unless value=\"${{n > 0}}\"><x/></xacro:unless></xacro:macro>\n<xacro:m n=\"36\"/>\n</robot>"
        ),
    );
    let e = expand(&p, Vec::<(String, String)>::new(), &options).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Limit);
    assert!(e.message.contains("exceed 5000"), "{}", e.message);
}

#[test]
fn recursive_macros_with_a_base_case_expand() {
    let out = run(
        "chain",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:macro name="chain" params="n">
    <link name="l${{n}}"/>
    <xacro:if value="${{n > 1}}"><xacro:chain n="${{n - 1}}"/></xacro:if>
  </xacro:macro>
  <xacro:chain n="3"/>
</robot>"#
        ),
    );
    assert_eq!(
        out,
        r#"<robot name="r"><link name="l3"></link><link name="l2"></link><link name="l1"></link></robot>"#
    );
}

#[test]
fn conditions_accept_python_booleans_and_reject_others() {
    let out = run(
        "cond",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:if value="true"><a/></xacro:if>
  <xacro:if value="0"><b/></xacro:if>
  <xacro:unless value="${{1 == 2}}"><c/></xacro:unless>
  <xacro:if value="${{'x' in 'xyz' and 3 > 2}}"><d/></xacro:if>
  <xacro:if value="0.5"><e/></xacro:if>
  <xacro:if value=" 0.0 "><f/></xacro:if>
  <xacro:unless value="1e-3"><g/></xacro:unless>
</robot>"#
        ),
    );
    // Numbers as the reference reads them, bool(float(text)).
    assert_eq!(
        out,
        r#"<robot name="r"><a></a><c></c><d></d><e></e></robot>"#
    );
    let e = fail(
        "cond-bad",
        &format!("<robot name=\"r\" {NS}>\n  <xacro:if value=\"maybe\"><a/></xacro:if>\n</robot>"),
    );
    assert_eq!(e.kind, ErrorKind::Condition);
    assert_eq!(line_col(&e), (2, 20));
}

#[test]
fn args_from_the_caller_and_defaults() {
    let text = format!(
        r#"<robot name="r" {NS}>
  <xacro:arg name="prefix" default="none_"/>
  <xacro:arg name="scale" default="2"/>
  <a n="$(arg prefix)base" s="${{$(arg scale) * 2}}" e="$(eval scale * 3)" f="$(eval scale + 1)"/>
</robot>"#
    );
    assert_eq!(
        run_args("args", &text, &[("prefix", "left_")]),
        r#"<robot name="r"><a e="6" f="3" n="left_base" s="4"></a></robot>"#
    );
    assert_eq!(
        run_args("args2", &text, &[("scale", "0.5")]),
        r#"<robot name="r"><a e="1.5" f="1.5" n="none_base" s="1.0"></a></robot>"#
    );
    let e = fail(
        "arg-undef",
        &format!("<robot name=\"r\" {NS}>\n  <a n=\"x $(arg nope)\"/>\n</robot>"),
    );
    assert_eq!(e.kind, ErrorKind::Substitution);
    assert!(
        e.message.contains("undefined argument 'nope'"),
        "{}",
        e.message
    );
    assert_eq!(line_col(&e), (2, 11));
}

#[test]
fn includes_with_substitutions_namespaces_and_the_include_stack() {
    let d = dir("include");
    write(
        &d,
        "parts/arm.xacro",
        &format!(
            "<robot {NS} xmlns:gazebo=\"http://gazebosim.org\">\n  <xacro:property name=\"len\" value=\"0.3\"/>\n  <xacro:macro name=\"arm\" params=\"side\">\n    <link name=\"${{side}}_arm\" len=\"${{len}}\"/>\n  </xacro:macro>\n</robot>"
        ),
    );
    write(
        &d,
        "parts/bad.xacro",
        &format!("<robot {NS}>\n\n  <oops v=\"${{1/0}}\"/>\n</robot>"),
    );
    let pkg = d.join("share");
    write(
        &pkg,
        "mypkg/urdf/wheel.xacro",
        &format!("<robot {NS}><link name=\"wheel\"/></robot>"),
    );
    let top = write(
        &d,
        "robot.urdf.xacro",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="part" value="arm"/>
  <xacro:include filename="parts/${{part}}.xacro"/>
  <xacro:include filename="parts/arm.xacro" ns="other"/>
  <xacro:include filename="$(find mypkg)/urdf/wheel.xacro"/>
  <xacro:include filename="missing.xacro" optional="true"/>
  <xacro:arm side="left"/>
  <xacro:other.arm side="right"/>
  <a len="${{other.len * 2}}"/>
</robot>"#
        ),
    );
    let options = Options {
        package_paths: vec![pkg.clone()],
        ..Options::default()
    };
    let x = expand_document(&top, Vec::<(String, String)>::new(), &options).unwrap();
    assert_eq!(
        body(&x.xml),
        r#"<robot name="r"><link name="wheel"></link><link len="0.3" name="left_arm"></link><link len="0.3" name="right_arm"></link><a len="0.6"></a></robot>"#
    );
    assert!(x.xml.contains("xmlns:gazebo=\"http://gazebosim.org\""));
    assert!(!x.xml.contains("xmlns:xacro"));
    assert_eq!(x.files.len(), 4);

    let top2 = write(
        &d,
        "top2.xacro",
        &format!(
            "<robot name=\"r\" {NS}>\n   <xacro:include filename=\"parts/bad.xacro\"/>\n</robot>"
        ),
    );
    let e = expand(&top2, Vec::<(String, String)>::new(), &Options::default()).unwrap_err();
    assert!(e.message.contains("division by zero"), "{}", e.message);
    assert!(e.location.as_ref().unwrap().file.ends_with("bad.xacro"));
    assert_eq!(line_col(&e), (3, 12));
    match &e.stack[..] {
        [Frame::Include { file, include }] => {
            assert!(file.ends_with("bad.xacro"));
            assert_eq!((include.line, include.column), (2, 4));
        }
        s => panic!("stack {s:?}"),
    }
    let no_pkg = write(&d, "top3.xacro", &format!("<robot name=\"r\" {NS}>\n<xacro:include filename=\"$(find absent_pkg)/x.xacro\"/>\n</robot>"));
    let e = expand(&no_pkg, Vec::<(String, String)>::new(), &options).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Substitution);
    assert!(
        e.message.contains("package 'absent_pkg' not found"),
        "{}",
        e.message
    );
}

#[test]
fn element_attribute_escapes_and_comments() {
    let out = run(
        "element",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="tag" value="joint"/>
  <xacro:element xacro:name="${{tag}}" name="j">
    <xacro:attribute name="type" value="${{'revol' + 'ute'}}"/>
  </xacro:element>
  <e a="$${{not}} $$(arg x) $5 $" b="cost: $"/>
  <t>${{2 * 3}} and $${{kept}}</t>
</robot>"#
        ),
    );
    assert_eq!(
        out,
        r#"<robot name="r"><joint name="j" type="revolute"></joint><e a="${not} $(arg x) $5 $" b="cost: $"></e><t>6 and ${kept}</t></robot>"#
    );
}

#[test]
fn math_and_yaml() {
    let d = dir("yaml");
    write(
        &d,
        "cfg.yaml",
        "arm:\n  length: 0.5\n  joints: [a, b]\n  angle: !degrees 90\n",
    );
    let top = write(
        &d,
        "robot.urdf.xacro",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:property name="cfg" value="${{xacro.load_yaml('cfg.yaml')}}"/>
  <a l="${{cfg.arm.length * 2}}" j="${{cfg['arm']['joints'][-1]}}" n="${{len(cfg.arm.joints)}}" ang="${{cfg.arm.angle}}"/>
  <m c="${{math.cos(pi)}}" r="${{radians(90)}}" g="${{degrees(pi / 4)}}" s="${{sqrt(2) ** 2}}" t="${{round(2.675, 2)}}"/>
</robot>"#
        ),
    );
    let out = body(&expand(&top, Vec::<(String, String)>::new(), &Options::default()).unwrap());
    assert_eq!(
        out,
        r#"<robot name="r"><a ang="1.5707963267948966" j="b" l="1.0" n="2"></a><m c="-1.0" g="45.0" r="1.5707963267948966" s="2.0000000000000004" t="2.67"></m></robot>"#
    );
}

#[test]
fn expressions_cannot_run_code() {
    for src in [
        "__import__('os').system('true')",
        "().__class__",
        "open('/etc/passwd')",
        "eval('1')",
    ] {
        let e = fail(
            "safety",
            &format!("<robot name=\"r\" {NS}>\n<a v=\"${{{src}}}\"/>\n</robot>"),
        );
        assert_eq!(e.kind, ErrorKind::Expression, "{src}");
        assert_eq!(line_col(&e).0, 2);
    }
}

#[test]
fn xml_errors_have_positions() {
    let e = fail(
        "xml",
        &format!("<robot name=\"r\" {NS}>\n  <link name=\"a\">\n</robot>"),
    );
    assert_eq!(e.kind, ErrorKind::Xml);
    assert_eq!(line_col(&e).0, 3);
}

#[test]
fn regression_a_duplicate_name_in_an_expansion_names_both_definitions_in_the_source() {
    let d = dir("duplicate");
    let p = write(
        &d,
        "r.urdf.xacro",
        &format!(
            "<robot name=\"r\" {NS}>\n  <xacro:macro name=\"l\" params=\"n\">\n    \
             <link name=\"${{n}}\"/>\n  </xacro:macro>\n  <xacro:l n=\"a\"/>\n  \
             <xacro:l n=\"a\"/>\n</robot>"
        ),
    );
    let x = expand_document(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap();
    let mut e = fkin::urdf::parse(&x.xml, "r.urdf[xacro]").unwrap_err();
    let stack = x.source_map.relocate_error(&mut e);
    let file = p.display().to_string();
    assert_eq!(
        e.to_string(),
        format!(
            "{file}:3:5: error: duplicate link name 'a' (first defined at {file}:3:5); \
             rename one of them"
        )
    );
    assert_eq!(
        stack,
        format!(
            "\n  in macro 'l' called from {file}:6:3\
             \n  (first definition in macro 'l' called from {file}:5:3)"
        )
    );
}

#[test]
fn undeclared_xacro_prefix_still_expands() {
    // minidom, which the reference uses, does not check prefixes.
    let out = run(
        "undeclared",
        "<robot name=\"r\">\n<xacro:property name=\"a\" value=\"1\"/>\n<x v=\"${a}\"/>\n</robot>",
    );
    assert_eq!(out, r#"<robot name="r"><x v="1"></x></robot>"#);
}

#[test]
fn unprefixed_tags_stay_and_warn() {
    let d = dir("unprefixed");
    let p = write(
        &d,
        "r.xacro",
        &format!("<robot name=\"r\" {NS}>\n  <property name=\"a\" value=\"1\"/>\n</robot>"),
    );
    let x = expand_document(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap();
    assert_eq!(
        body(&x.xml),
        r#"<robot name="r"><property name="a" value="1"></property></robot>"#
    );
    assert_eq!(x.warnings.len(), 1);
    assert!(x.warnings[0].message.contains("<xacro:property>"));
    assert_eq!(x.warnings[0].location.as_ref().unwrap().line, 2);
}

#[test]
fn a_non_finite_number_written_out_warns_at_its_expression() {
    // Written as xacro writes it, but said: `inf` is no URDF number. An
    // `inf` inside an expression (a bound clamped by min) is not.
    let d = dir("nonfinite");
    let p = write(
        &d,
        "r.xacro",
        &format!(
            "<robot name=\"r\" {NS}>\n  <xacro:property name=\"big\" value=\"${{float('inf')}}\"/>\n  \
             <a v=\"${{min(big, 3)}}\"/>\n  <b xyz=\"${{big}} 0 0\">${{math.nan}}</b>\n</robot>"
        ),
    );
    let x = expand_document(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap();
    assert_eq!(
        body(&x.xml),
        r#"<robot name="r"><a v="3"></a><b xyz="inf 0 0">nan</b></robot>"#
    );
    let at: Vec<(usize, usize)> = x
        .warnings
        .iter()
        .map(|w| {
            let l = w.location.as_ref().unwrap();
            (l.line, l.column)
        })
        .collect();
    assert_eq!(at, [(4, 11), (4, 23)], "{:?}", x.warnings);
    assert!(
        x.warnings[0].message.contains("'${big}' is inf"),
        "{:?}",
        x.warnings
    );
    assert!(x.warnings[1].message.contains("is nan"), "{:?}", x.warnings);
    assert!(
        x.warnings
            .iter()
            .all(|w| matches!(w.kind, fkin::xacro::WarningKind::NonFiniteNumber { .. })),
        "{:?}",
        x.warnings
    );
}

#[test]
fn arithmetic_on_an_infinity_gives_the_infinity_and_an_overflow_is_an_error() {
    // As in Python: `inf / 2` is `inf` (written out, then warned about);
    // finite numbers that overflow are an error here, where Python writes
    // `inf`.
    let d = dir("infarith");
    let p = write(
        &d,
        "r.xacro",
        &format!(
            "<robot name=\"r\" {NS}>\n  <xacro:property name=\"L\" value=\"inf\"/>\n  \
             <a v=\"${{L/2}} ${{-L*3}} ${{L+1}} ${{math.sqrt(L)}} ${{max(L, 2) ** 2}}\"/>\n</robot>"
        ),
    );
    let x = expand_document(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap();
    assert_eq!(
        body(&x.xml),
        r#"<robot name="r"><a v="inf -inf inf inf inf"></a></robot>"#
    );
    assert_eq!(x.warnings.len(), 5, "{:?}", x.warnings);
    assert!(x
        .warnings
        .iter()
        .all(|w| matches!(w.kind, fkin::xacro::WarningKind::NonFiniteNumber { .. })));
    for (expr, op) in [
        ("1e300*1e10", "*"),
        ("1e300/1e-10", "/"),
        ("10.0**400", "**"),
    ] {
        let p = write(
            &d,
            "o.xacro",
            &format!("<robot name=\"r\" {NS}><a v=\"${{{expr}}}\"/></robot>"),
        );
        let e =
            expand_document(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap_err();
        assert!(
            e.message.contains(&format!("{op}: result too large")),
            "{expr}: {e}"
        );
    }
}

#[test]
fn env_optenv_dirname_and_call() {
    let d = dir("env");
    let p = write(
        &d,
        "r.xacro",
        &format!(
            r#"<robot name="r" {NS}>
  <xacro:macro name="m" params="v"><m v="${{v}}"/></xacro:macro>
  <xacro:call macro="m" v="1"/>
  <a o="$(optenv FKIN_XACRO_SURELY_UNSET fallback value)" d="$(dirname)"/>
</robot>"#
        ),
    );
    let out = body(&expand(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap());
    let dir_abs = d.display().to_string();
    assert_eq!(
        out,
        format!(r#"<robot name="r"><m v="1"></m><a d="{dir_abs}" o="fallback value"></a></robot>"#)
    );
}

#[test]
fn output_size_is_bounded() {
    let d = dir("size");
    let p = write(
        &d,
        "r.xacro",
        &format!("<robot name=\"r\" {NS}><a v=\"${{'x' * 100000}}\"/></robot>"),
    );
    let options = Options {
        max_output_bytes: 50_000,
        ..Options::default()
    };
    let e = expand(&p, Vec::<(String, String)>::new(), &options).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Limit);
}

#[test]
fn truncated_and_mangled_files_give_errors_not_panics() {
    let d = dir("mangled");
    let text = format!(
        "<robot name=\"r\" {NS}>\n  <xacro:property name=\"é\" value=\"${{1 + 2}}\"/>\n  <xacro:macro name=\"m\" params=\"a:=1 *b\">\n    <l a=\"${{a}} &amp; ü\"><xacro:insert_block name=\"b\"/></l>\n  </xacro:macro>\n  <xacro:m a=\"$(arg x)\"><o/></xacro:m>\n  <t>$${{x}} ${{[1, 2][0]}}</t>\n</robot>\n"
    );
    let p = d.join("r.xacro");
    let mut cuts: Vec<usize> = (0..=text.len())
        .filter(|i| text.is_char_boundary(*i))
        .collect();
    cuts.dedup();
    let mut errors = 0;
    for cut in cuts {
        // Cut the text there, and drop the character there.
        let next = (cut + 1..=text.len())
            .find(|i| text.is_char_boundary(*i))
            .unwrap_or(text.len());
        for variant in [
            text[..cut].to_string(),
            format!("{}{}", &text[..cut], &text[next..]),
        ] {
            let r = fkin::xacro::expand_str(&variant, &p, [("x", "1")], &Options::default());
            if let Err(e) = r {
                errors += 1;
                let l = e.location.as_ref().map_or(1, |l| l.line);
                assert!(l >= 1);
                assert!(!e.message.is_empty());
            }
        }
    }
    assert!(errors > 100, "{errors}");
}

#[test]
fn comments_outside_the_root_are_kept_where_they_were() {
    // A licence header before the root and a note after it, as the
    // reference writes them: after the banner, and after the root.
    let d = dir("outer-comments");
    let p = write(
        &d,
        "robot.urdf.xacro",
        "<?xml version=\"1.0\"?>\n<!-- licence -->\n<!-- second -->\n\
         <robot name=\"t\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><link name=\"a\"/></robot>\n\
         <!-- trailing -->\n",
    );
    let xml = expand(&p, Vec::<(String, String)>::new(), &Options::default()).unwrap();
    let lines: Vec<&str> = xml.lines().collect();
    let banner_end = lines
        .iter()
        .rposition(|l| l.starts_with("<!-- ===="))
        .unwrap();
    assert_eq!(
        lines[banner_end + 1..banner_end + 3],
        ["<!-- licence -->", "<!-- second -->"],
        "{xml}"
    );
    assert_eq!(lines[banner_end + 3], "<robot name=\"t\">", "{xml}");
    assert_eq!(*lines.last().unwrap(), "<!-- trailing -->", "{xml}");
}
