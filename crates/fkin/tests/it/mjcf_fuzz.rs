//! A bounded, fixed-seed fuzz of the MJCF reader on stable Rust: mutated
//! test models (with their includes) and arbitrary bytes give a model or a
//! located error — never a panic — and what is accepted evaluates and
//! exports. `FKIN_FUZZ_ITERATIONS` runs more inputs.

#![allow(clippy::panic)]

use std::panic::{catch_unwind, AssertUnwindSafe};

use fkin::mjcf::{self, Options};
use fkin::random::SplitMix64;
use fkin::{forward_kinematics_frames, Data};

use crate::mjcf::data_dir;

const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "=",
    " ",
    "\n",
    "&amp;",
    "&#0;",
    "\u{0}",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "<!DOCTYPE m [<!ENTITY a \"aaaa\">]>",
    "<body>",
    "</body>",
    "<body name=\"x\"/>",
    "<joint/>",
    "<freejoint/>",
    "<joint type=\"ball\"/>",
    "<joint type=\"slide\" ref=\"1e308\"/>",
    " type=\"free\"",
    " class=\"small\"",
    " childclass=\"tip\"",
    " mocap=\"true\"",
    " quat=\"0 0 0 0\"",
    " euler=\"1 2 3\"",
    " xyaxes=\"1 0 0 1 0 0\"",
    " zaxis=\"0 0 -1\"",
    " axisangle=\"0 0 0 1\"",
    " fromto=\"0 0 0 0 0 0\"",
    " range=\"1 -1\"",
    " limited=\"true\"",
    " ref=\"nan\"",
    "<include file=\"features.xml\"/>",
    "<include file=\"parts/arm.xml\"/>",
    "<include file=\"/dev/zero\"/>",
    "<default class=\"small\"/>",
    "<frame euler=\"0 0 90\">",
    "</frame>",
    "<site/>",
    "<composite/>",
    "<equality><joint joint1=\"yaw\"/></equality>",
    "<connect body1=\"nope\"/>",
    "<compiler angle=\"radian\" eulerseq=\"XyZ\"/>",
    "1e-320",
    "-0",
    "inf",
    "\u{1F916}",
    "\u{feff}",
];

fn mutate(rng: &mut SplitMix64, input: &[u8]) -> Vec<u8> {
    crate::common::mutate(rng, input, TOKENS, 3, 400)
}

/// What a user does with a file; panics on a broken promise.
fn exercise(text: &str, file: &str) {
    for options in [Options::default(), Options::mimic()] {
        match mjcf::parse(text, file, &options) {
            Err(e) => {
                let _ = e.with_source();
                assert!(e.line >= 1 && e.column >= 1, "{e}");
            }
            Ok(m) => {
                let model = &m.model;
                let mut data = Data::new(model);
                for q in fkin::random::configurations(model, 2, 3) {
                    if let Ok(()) = forward_kinematics_frames(model, &mut data, &q) {
                        for t in data.world_from_frame() {
                            assert!(
                                t.translation.iter().all(|v| v.is_finite()),
                                "non-finite pose"
                            );
                        }
                    }
                }
                if let Ok(xml) = fkin::urdf::writer::model_to_urdf(model) {
                    fkin::urdf::load_model(&xml, "exported.urdf", &Default::default())
                        .unwrap_or_else(|e| panic!("an exported model must load: {e}\n{xml}"));
                }
            }
        }
    }
}

#[test]
fn mutated_mjcf_and_random_bytes_never_panic() {
    let iterations: usize = std::env::var("FKIN_FUZZ_ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1500);
    let dir = data_dir();
    let seeds: Vec<Vec<u8>> = ["features.xml", "humanoid.xml", "panda.xml", "parts/arm.xml"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).expect("seed"))
        .collect();
    // Includes resolve against the data folder.
    let file = dir.join("fuzz.xml").display().to_string();
    let mut rng = SplitMix64::new(0x6d6a_6366);
    let mut accepted = 0;
    for i in 0..iterations {
        let input = if i % 10 == 9 {
            let n = (rng.next_u64() % 512) as usize;
            (0..n).map(|_| rng.next_u64() as u8).collect()
        } else {
            let seed = (rng.next_u64() as usize) % seeds.len();
            mutate(&mut rng, &seeds[seed])
        };
        let text = String::from_utf8_lossy(&input).into_owned();
        if catch_unwind(AssertUnwindSafe(|| exercise(&text, &file))).is_err() {
            panic!("input {i}: the reader panicked on:\n{text}");
        }
        accepted += usize::from(mjcf::parse(&text, &file, &Options::default()).is_ok());
    }
    // The mutations must leave some inputs valid, or the test only tries errors.
    assert!(
        accepted > iterations / 25,
        "only {accepted} of {iterations} accepted"
    );
}
