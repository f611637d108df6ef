//! fkin against Pinocchio on every URDF of example-robot-data.
//!
//! `scripts/conformance` writes Pinocchio's link poses at random
//! configurations into a folder and runs this test with
//! `FKIN_CONFORMANCE_DIR` pointing at it; without the variable the test
//! has nothing to compare and says so.

use std::path::Path;

use fkin::model::FrameKind;
use fkin::urdf::{self, ModelOptions};
use fkin::{forward_kinematics_frames, Data};
use serde_json::Value;

/// Files fkin rejects, with the reason it must give. Pinocchio rejects the
/// first (no robot name, no links); the second loads in Pinocchio only with
/// mimic ignored, because its mimic joints follow joints that do not exist.
const REJECTED: &[(&str, &str)] = &[
    (
        "ur_description/urdf/ur3.urdf",
        "robot '(unnamed)' has no links",
    ),
    (
        "alex_description/urdf/alex_psyonic_hands.urdf",
        "joint 'Left_index_q2' mimics 'index_q1', which is not a joint of this robot (did you mean 'Left_index_q1'?)",
    ),
];

/// Largest deviation allowed between fkin and Pinocchio link poses.
const TOLERANCE: f64 = 1e-9;

fn matrix(v: &Value) -> [f64; 12] {
    let a = v.as_array().expect("pose array");
    let mut m = [0.0; 12];
    for (k, x) in a.iter().enumerate() {
        m[k] = x.as_f64().expect("number");
    }
    m
}

#[test]
fn every_example_robot_data_urdf_matches_pinocchio_or_is_rejected_precisely() {
    let Some(dir) = crate::common::conformance_dir("FKIN_CONFORMANCE_DIR") else {
        return;
    };
    let index: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("index.json")).expect("index.json"))
            .expect("index JSON");
    let mut failures = Vec::new();
    let (mut compared, mut rejected, mut poses) = (0, 0, 0usize);
    let mut worst_overall = 0.0f64;
    for case in index.as_array().expect("list") {
        let name = case["name"].as_str().expect("name");
        let file = case["file"].as_str().expect("file");
        let floating = case["floating_base"].as_bool().unwrap_or(false);
        let text = std::fs::read_to_string(file).expect("URDF");
        let options = if floating {
            ModelOptions::floating()
        } else {
            ModelOptions::default()
        };
        let result = urdf::load_model(&text, file, &options);
        let expected_rejection = REJECTED.iter().find(|(f, _)| *f == name);
        match (result, expected_rejection) {
            (Err(e), Some((_, why))) => {
                if e.kind.to_string() != *why {
                    failures.push(format!("{name}: rejected with '{e}', expected '{why}'"));
                }
                rejected += 1;
                continue;
            }
            (Err(e), None) => {
                failures.push(format!("{name}: fkin rejects it: {e}"));
                continue;
            }
            (Ok(_), Some(_)) => {
                failures.push(format!("{name}: fkin accepts a file it must reject"));
                continue;
            }
            (Ok(model), None) => {
                // Writing the document and reading it back changes nothing;
                // the model written as URDF must match Pinocchio as well.
                let doc = urdf::parse(&text, file).expect("parsed above").document;
                let rewritten = urdf::parse(
                    &urdf::writer::to_urdf(&doc).expect("write"),
                    "rewritten.urdf",
                )
                .expect("rewritten document parses")
                .document;
                if crate::urdf::without_positions(doc) != crate::urdf::without_positions(rewritten)
                {
                    failures.push(format!(
                        "{name}: parse → write → parse changed the document"
                    ));
                }
                let exported = urdf::writer::model_to_urdf(&model).expect("export");
                let exported =
                    urdf::load_model(&exported, "exported.urdf", &ModelOptions::default())
                        .expect("exported model loads");
                // Read back, the export has the same frames and variables
                // in the same order.
                let names = |m: &fkin::Model| {
                    let frames: Vec<String> = m.frames().iter().map(|f| f.name.clone()).collect();
                    let vars: Vec<String> = m.variables().iter().map(|v| v.name.clone()).collect();
                    (frames, vars)
                };
                if names(&model) != names(&exported) {
                    failures.push(format!(
                        "{name}: the exported URDF reads back with its frames or variables in \
                         another order"
                    ));
                }
                let Some(reference) = case["reference"].as_str() else {
                    failures.push(format!(
                        "{name}: no Pinocchio reference ({})",
                        case["pinocchio_error"]
                    ));
                    continue;
                };
                let r: Value = serde_json::from_str(
                    &std::fs::read_to_string(Path::new(&dir).join(reference)).expect("reference"),
                )
                .expect("reference JSON");
                let links: Vec<&str> = r["links"]
                    .as_array()
                    .expect("links")
                    .iter()
                    .map(|l| l.as_str().expect("link"))
                    .collect();
                let ours = model
                    .frames()
                    .iter()
                    .filter(|f| f.kind == FrameKind::Link)
                    .count();
                // Pinocchio's free flyer adds no link; fkin adds the `universe` link.
                let expected = links.len() + usize::from(floating);
                if ours != expected {
                    failures.push(format!(
                        "{name}: {ours} link frames, Pinocchio has {expected}"
                    ));
                }
                let mut worst = 0.0f64;
                let mut worst_at = String::new();
                for model in [&model, &exported] {
                    let mut data = Data::new(model);
                    for c in r["configs"].as_array().expect("configs") {
                        let q = c["q"].as_object().expect("q");
                        let q = model
                            .configuration_from_names(
                                &model.neutral(),
                                q.iter()
                                    .map(|(k, v)| (k.as_str(), v.as_f64().expect("value"))),
                            )
                            .expect("names");
                        forward_kinematics_frames(model, &mut data, &q).expect("fk");
                        for (link, pose) in c["poses"].as_object().expect("poses") {
                            let Some(f) = model.frame_id_of_kind(link, FrameKind::Link) else {
                                failures.push(format!("{name}: no link frame '{link}'"));
                                continue;
                            };
                            let m = data.frame(f).unwrap().to_matrix();
                            let p = matrix(pose);
                            for k in 0..12 {
                                let d = (m[k / 4][k % 4] - p[k]).abs();
                                if d > worst {
                                    worst = d;
                                    worst_at = link.clone();
                                }
                            }
                            poses += 1;
                        }
                    }
                }
                worst_overall = worst_overall.max(worst);
                if worst > TOLERANCE {
                    failures.push(format!(
                        "{name} (floating {floating}): link '{worst_at}' differs by {worst:e}"
                    ));
                }
                compared += 1;
            }
        }
    }
    eprintln!(
        "conformance: {compared} cases equal to Pinocchio within {TOLERANCE:e} ({poses} link poses, largest difference {worst_overall:e}), {rejected} rejected as expected"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(compared > 0, "no case compared");
}
