//! A bounded, fixed-seed fuzz of the SDFormat reader on stable Rust: mutated
//! test files must give a model or a located error — never a panic — and
//! whatever is accepted must evaluate to finite poses. `FKIN_FUZZ_ITERATIONS`
//! runs more inputs.

#![allow(clippy::panic)]

use std::panic::{catch_unwind, AssertUnwindSafe};

use fkin::random::SplitMix64;
use fkin::sdf::{self, Options};
use fkin::{forward_kinematics_frames, Data};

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
    "<!DOCTYPE sdf [<!ENTITY a \"aaaa\">]>",
    "nan",
    "inf",
    "1e308",
    "-0",
    "\u{1F916}",
    "<link name=\"x\"/>",
    "<link name=\"world\"/>",
    "<joint name=\"j\" type=\"revolute\"><parent>x</parent><child>y</child></joint>",
    "<joint name=\"k\" type=\"universal\"><parent>world</parent><child>x</child></joint>",
    "type=\"screw\"",
    "type=\"ball\"",
    "type=\"fixed\"",
    "<thread_pitch>0</thread_pitch>",
    "<pose relative_to=\"x\">1 2 3 0 0 0</pose>",
    "<pose degrees=\"true\">0 0 0 90 0 0</pose>",
    "<pose rotation_format=\"quat_xyzw\">0 0 0 0 0 0 0</pose>",
    "<frame name=\"f\" attached_to=\"f\"/>",
    "<frame name=\"g\" attached_to=\"x\"><pose relative_to=\"g\"/></frame>",
    "<model name=\"n\"><link name=\"l\"/></model>",
    "<include><uri>model://nothing</uri></include>",
    "<include><uri>t.sdf</uri></include>",
    "<static>true</static>",
    "<axis><xyz expressed_in=\"__model__\">0 0 0</xyz></axis>",
    "<mimic joint=\"j\"><multiplier>1e308</multiplier></mimic>",
    "version=\"1.4\"",
    "version=\"1.9\"",
    "<world name=\"w\">",
    "</world>",
    "canonical_link=\"nope\"",
    "::",
    "__model__",
];

fn mutate(rng: &mut SplitMix64, input: &[u8]) -> Vec<u8> {
    crate::common::mutate(rng, input, TOKENS, 3, 256)
}

fn exercise(text: &str) {
    match sdf::parse_str(text, "fuzz.sdf", &Options::default()) {
        Err(e) => {
            let _ = e.with_source();
            assert!(e.location.line >= 1 && e.location.column >= 1, "{e}");
        }
        Ok(s) => {
            for w in &s.warnings {
                let _ = w.to_string();
            }
            let mut data = Data::new(&s.model);
            let q: Vec<f64> = s
                .model
                .variables()
                .iter()
                .map(|v| 0.5_f64.clamp(v.lower, v.upper))
                .collect();
            if forward_kinematics_frames(&s.model, &mut data, &q).is_ok() {
                for f in 0..s.model.frames().len() {
                    let t = data.frame(fkin::FrameId(f)).unwrap();
                    assert!(t.translation.iter().all(|x| x.is_finite()), "{text}");
                }
            }
        }
    }
}

#[test]
fn mutated_sdformat_files_give_a_model_or_a_located_error_never_a_panic() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/sdf");
    let seeds: Vec<Vec<u8>> = ["two_link_arm_1_6.sdf", "two_link_arm_1_9.sdf"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    let n: usize = std::env::var("FKIN_FUZZ_ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1500);
    let mut rng = SplitMix64::new(0x5DF);
    let mut accepted = 0;
    for i in 0..n {
        let seed = &seeds[i % seeds.len()];
        let bytes = mutate(&mut rng, seed);
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let ok = sdf::parse_str(&text, "fuzz.sdf", &Options::default()).is_ok();
        accepted += usize::from(ok);
        if catch_unwind(AssertUnwindSafe(|| exercise(&text))).is_err() {
            panic!("input {i} panicked:\n{text}");
        }
    }
    // The mutations must leave some files readable, or nothing past the
    // XML parser is exercised.
    assert!(accepted > n / 20, "only {accepted} of {n} accepted");
}
