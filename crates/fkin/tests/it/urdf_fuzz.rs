//! A bounded, fixed-seed fuzz of the URDF reader on stable Rust: mutated
//! real files and arbitrary bytes must give a result or an error — never a
//! panic — and whatever is accepted must build, evaluate and survive a
//! write → read round trip. `FKIN_FUZZ_ITERATIONS` runs more inputs.

// A failing test reports by panicking.
#![allow(clippy::panic)]

use std::panic::{catch_unwind, AssertUnwindSafe};

use fkin::random::SplitMix64;
use fkin::urdf::{self, ModelOptions};
use fkin::{forward_kinematics_frames, Data};

use crate::urdf::{data_dir, without_positions};

const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "'",
    "=",
    " ",
    "\n",
    "&amp;",
    "&#0;",
    "&#9;",
    "&#10;",
    "&#13;",
    "\t",
    "\r",
    "\u{0}",
    "\u{1}",
    "\u{FFFE}",
    "&#x110000;",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "<!DOCTYPE robot [<!ENTITY a \"aaaa\">]>",
    "<?xml version=\"1.0\"?>",
    "<link name=\"x\"/>",
    "<joint name=\"j\" type=\"fixed\"><parent link=\"x\"/><child link=\"y\"/></joint>",
    "type=\"planar\"",
    "type=\"floating\"",
    "type=\"continuous\"",
    "<mimic joint=\"j\"/>",
    "<axis xyz=\"0 0 0\"/>",
    "nan",
    "inf",
    "1e308",
    "-1e308",
    "-0",
    "0x1",
    "1e-320",
    "\u{00e9}",
    "\u{1F916}",
    "<origin xyz=\"1 2 3\" rpy=\"4 5 6\"/>",
    "<limit lower=\"1\" upper=\"-1\"/>",
    "<geometry><mesh filename=\"package:///a/b.stl\"/></geometry>",
    "<texture/>",
    "xmlns:x=\"u\"",
    "<capsule radius=\"1\" length=\"1\"/>",
    "<plane/>",
    " drake:x=\"1\"",
    "<drake:y/>",
    "<xacro:z/>",
    " scale=\"2\"",
    " scale=\"1 2\"",
    "<inertial><mass value=\"1\"/></inertial>",
    "  <?xml version=\"1.0\"?>",
    "\u{feff}",
    "<limit effort=\"1\" velocity=\"1\"/>",
];

/// The first 64 KiB of `bytes`, as text (invalid UTF-8 replaced).
fn as_text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(&bytes[..bytes.len().min(1 << 16)]).into_owned()
}

fn mutate(rng: &mut SplitMix64, input: &[u8]) -> Vec<u8> {
    crate::common::mutate(rng, input, TOKENS, 8, 256)
}

/// Everything the reader's users do with a file; panics on a broken promise.
fn exercise(text: &str) {
    match urdf::parse(text, "fuzz.urdf") {
        Err(e) => {
            let _ = e.with_source();
            assert!(e.location.line >= 1 && e.location.column >= 1, "{e}");
        }
        Ok(parsed) => {
            for w in &parsed.warnings {
                let _ = w.to_string();
            }
            let written = urdf::writer::to_urdf(&parsed.document)
                .unwrap_or_else(|e| panic!("an accepted document must be writable: {e}"));
            let again = urdf::parse(&written, "written.urdf").unwrap_or_else(|e| {
                panic!("an accepted document must be written readably: {e}\n{written}")
            });
            assert_eq!(
                without_positions(parsed.document.clone()),
                without_positions(again.document),
                "round trip changed the document"
            );
            for options in [ModelOptions::default(), ModelOptions::floating()] {
                let Ok(model) = parsed.model(&options) else {
                    continue;
                };
                let mut data = Data::new(&model);
                for q in fkin::random::configurations(&model, 2, 3) {
                    let _ = forward_kinematics_frames(&model, &mut data, &q);
                }
                if let Ok(xml) = urdf::writer::model_to_urdf(&model) {
                    urdf::load_model(&xml, "exported.urdf", &ModelOptions::default())
                        .unwrap_or_else(|e| panic!("an exported model must load: {e}\n{xml}"));
                }
            }
        }
    }
}

fn run(text: &str, what: &str) {
    if catch_unwind(AssertUnwindSafe(|| exercise(text))).is_err() {
        panic!("{what}: the reader panicked on this input:\n{text}");
    }
}

#[test]
fn mutated_urdfs_and_random_bytes_never_panic() {
    let iterations: usize = std::env::var("FKIN_FUZZ_ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000);
    let mut seeds: Vec<Vec<u8>> = Vec::new();
    for dir in [data_dir(), data_dir().join("broken")] {
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .expect("data")
            .flatten()
            .map(|e| e.path())
            .collect();
        files.sort();
        for f in files
            .into_iter()
            .filter(|f| f.extension().is_some_and(|e| e == "urdf"))
        {
            let bytes = std::fs::read(&f).expect("file");
            // Large files mutate slowly; a prefix keeps the loop quick.
            if bytes.len() < 8000 {
                seeds.push(bytes);
            }
        }
    }
    assert!(seeds.len() >= 10);
    let mut rng = SplitMix64::new(0x5eed_u64);
    for i in 0..iterations {
        let input = if i % 10 == 9 {
            let n = (rng.next_u64() % 512) as usize;
            (0..n).map(|_| rng.next_u64() as u8).collect()
        } else {
            let seed = &seeds[(rng.next_u64() as usize) % seeds.len()];
            mutate(&mut rng, seed)
        };
        run(&as_text(&input), &format!("iteration {i}"));
    }
}

#[test]
fn pathological_shapes_are_handled_without_recursion_or_blowup() {
    let deep = format!(
        "<robot name=\"r\"><link name=\"a\">{}{}</link></robot>",
        "<x>".repeat(20_000),
        "</x>".repeat(20_000)
    );
    let many_numbers = format!(
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"{}\"/></joint></robot>",
        "1 ".repeat(200_000)
    );
    let long_name = format!(
        "<robot name=\"{}\"><link name=\"a\"/></robot>",
        "n".repeat(1 << 20)
    );
    let laughs = "<!DOCTYPE r [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\"><!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\">]><robot name=\"&c;\"><link name=\"a\"/></robot>";
    for (what, text) in [
        ("deep nesting", deep.as_str()),
        ("many numbers", many_numbers.as_str()),
        ("long name", long_name.as_str()),
        ("entities", laughs),
        ("empty", ""),
        ("only a declaration", "<?xml version=\"1.0\"?>"),
    ] {
        run(text, what);
    }
}

#[test]
fn regression_deep_nesting_is_an_error_not_a_stack_overflow() {
    let deep = format!(
        "<robot name=\"r\">\n<link name=\"a\">{}</link></robot>",
        "<x>".repeat(100_000)
    );
    let e = urdf::parse(&deep, "deep.urdf").expect_err("too deep");
    assert_eq!(*e.kind, urdf::ErrorKind::TooDeep(128));
    assert_eq!(e.location.line, 2);
    // Nesting inside comments, CDATA and attribute values is not nesting.
    let fine = format!(
        "<robot name=\"r\"><!-- {} --><link name=\"a\"><visual name=\"{}\"><geometry><box size=\"1 1 1\"/></geometry></visual></link><gazebo><![CDATA[{}]]></gazebo></robot>",
        "<x>".repeat(1000),
        "&lt;x&gt;".repeat(1000),
        "<x>".repeat(1000)
    );
    urdf::parse(&fine, "fine.urdf").expect("fine");
}

/// Everything a DH or POE file's users do with it; panics on a broken promise.
#[cfg(feature = "toml-files")]
fn exercise_table(text: &str) {
    let models = [
        fkin::dh::DhTable::from_toml(text, "fuzz.toml")
            .ok()
            .and_then(|t| t.to_model().ok()),
        fkin::poe::PoeChain::from_toml(text, "fuzz.toml")
            .ok()
            .and_then(|c| fkin::convert::poe_to_model(&c).ok()),
    ];
    for model in models.into_iter().flatten() {
        let mut data = Data::new(&model);
        for q in fkin::random::configurations(&model, 2, 3) {
            let _ = forward_kinematics_frames(&model, &mut data, &q);
        }
        if let Ok(xml) = urdf::writer::model_to_urdf(&model) {
            urdf::load_model(&xml, "exported.urdf", &ModelOptions::default())
                .unwrap_or_else(|e| panic!("an exported table must load: {e}\n{xml}"));
        }
    }
}

#[cfg(feature = "toml-files")]
#[test]
fn mutated_dh_and_poe_files_never_panic() {
    let iterations: usize = std::env::var("FKIN_FUZZ_ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(&examples)
        .expect("examples")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| std::fs::read(p).expect("file"))
        .collect();
    seeds.sort();
    assert!(seeds.len() >= 2, "{}", examples.display());
    let mut rng = SplitMix64::new(0xd4_u64);
    for i in 0..iterations {
        let seed = &seeds[(rng.next_u64() as usize) % seeds.len()];
        let input = as_text(&mutate(&mut rng, seed));
        if catch_unwind(AssertUnwindSafe(|| exercise_table(&input))).is_err() {
            panic!("iteration {i}: a DH or POE reader panicked on:\n{input}");
        }
    }
}
