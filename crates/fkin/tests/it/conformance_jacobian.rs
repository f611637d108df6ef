//! fkin's frame Jacobians against Pinocchio's `computeFrameJacobian`
//! (WORLD and LOCAL_WORLD_ALIGNED) on the URDFs of example-robot-data.
//!
//! `scripts/conformance` writes the references and runs this test with
//! `FKIN_CONFORMANCE_JACOBIAN_DIR` pointing at them; without the variable
//! there is nothing to compare and the test says so.

use fkin::jacobian::{compute_frame_jacobian, Columns, Jacobian, Reference};
use fkin::model::{FrameKind, Motion};
use fkin::urdf::{self, ModelOptions};
use fkin::{Data, Model};
use serde_json::Value;

const TOLERANCE: f64 = 1e-9;

/// Names of fkin's velocity columns, as the reference script writes them.
fn velocity_column_names(model: &Model) -> Vec<String> {
    let vars = model.variables();
    let mut names = Vec::new();
    let mut i = 0;
    while i < vars.len() {
        let joint = &model.joints()[vars[i].joint.0];
        if matches!(joint.motion, Motion::Floating(_)) {
            names.extend((0..6).map(|k| format!("{}.v{k}", joint.name)));
            i += 7;
        } else {
            names.push(vars[i].name.clone());
            i += 1;
        }
    }
    names
}

#[test]
fn frame_jacobians_match_pinocchio_on_example_robot_data() {
    let Some(dir) = crate::common::conformance_dir("FKIN_CONFORMANCE_JACOBIAN_DIR") else {
        return;
    };
    let index: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("index.json")).expect("index"))
            .expect("index JSON");
    let (mut cases, mut matrices, mut worst) = (0usize, 0usize, 0.0f64);
    let mut failures = Vec::new();
    for case in index.as_array().expect("list") {
        let name = case["name"].as_str().expect("name");
        let file = case["file"].as_str().expect("file");
        let floating = case["floating_base"].as_bool().unwrap_or(false);
        let options = if floating {
            ModelOptions::floating()
        } else {
            ModelOptions::default()
        };
        let text = std::fs::read_to_string(file).expect("URDF");
        let model = match urdf::load_model(&text, file, &options) {
            Ok(m) => m,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        let r: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(case["reference"].as_str().expect("reference")))
                .expect("reference file"),
        )
        .expect("reference JSON");
        let pin_cols: Vec<&str> = r["columns"]
            .as_array()
            .expect("columns")
            .iter()
            .map(|c| c.as_str().expect("name"))
            .collect();
        let ours = velocity_column_names(&model);
        if ours.len() != pin_cols.len() {
            failures.push(format!(
                "{name}: {} velocity columns, Pinocchio has {}",
                ours.len(),
                pin_cols.len()
            ));
            continue;
        }
        let Some(map) = ours
            .iter()
            .map(|n| pin_cols.iter().position(|p| p == n))
            .collect::<Option<Vec<usize>>>()
        else {
            failures.push(format!(
                "{name}: column names differ: {ours:?} vs {pin_cols:?}"
            ));
            continue;
        };
        let mut data = Data::new(&model);
        let mut space = Jacobian::with_columns(&model, Reference::Space, Columns::Velocity);
        let mut aligned = Jacobian::with_columns(&model, Reference::Aligned, Columns::Velocity);
        let mut case_worst = 0.0f64;
        for config in r["configs"].as_array().expect("configs") {
            let named: Vec<(&str, f64)> = config["q"]
                .as_object()
                .expect("q")
                .iter()
                .map(|(k, v)| (k.as_str(), v.as_f64().expect("value")))
                .collect();
            let q = model
                .configuration_from_names(&model.neutral(), named)
                .expect("names");
            for (frame, jac) in config["jacobians"].as_object().expect("jacobians") {
                let Some(fid) = model.frame_id_of_kind(frame, FrameKind::Link) else {
                    failures.push(format!("{name}: no link {frame}"));
                    continue;
                };
                for (ours, key) in [(&mut space, "world"), (&mut aligned, "aligned")] {
                    compute_frame_jacobian(&model, &mut data, &q, fid, ours).expect("jacobian");
                    let theirs = jac[key].as_array().expect("rows");
                    for (row, values) in theirs.iter().enumerate() {
                        let values = values.as_array().expect("row");
                        for (col, &pc) in map.iter().enumerate() {
                            let p = values[pc].as_f64().expect("number");
                            case_worst = case_worst.max((ours.get(row, col).unwrap() - p).abs());
                        }
                    }
                    matrices += 1;
                }
            }
        }
        if case_worst > TOLERANCE {
            failures.push(format!(
                "{name} (floating base: {floating}): differs by {case_worst:e}"
            ));
        }
        worst = worst.max(case_worst);
        cases += 1;
    }
    eprintln!(
        "jacobian conformance: {cases} cases, {matrices} Jacobians equal to Pinocchio within {TOLERANCE:e} (largest difference {worst:e}); {} failures",
        failures.len()
    );
    assert!(cases > 0, "no cases in the reference index");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// UR5 and Panda as their makers' URDFs (example-robot-data) → standard and
/// modified DH tables whose FK equals the URDF's, checked here
/// independently of the extraction's own check.
#[test]
fn dh_tables_of_the_ur5_and_panda_urdfs_reproduce_them() {
    use fkin::dh::Convention;
    use fkin::dh_extract::{extract_dh, ExtractOptions};
    use fkin::{forward_kinematics_frames, random};
    let Some(dir) = crate::common::conformance_dir("FKIN_CONFORMANCE_JACOBIAN_DIR") else {
        return;
    };
    let index: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("index.json")).expect("index"))
            .expect("index JSON");
    let file_of = |suffix: &str| {
        index
            .as_array()
            .expect("list")
            .iter()
            .find(|c| c["name"].as_str().is_some_and(|n| n.ends_with(suffix)))
            .and_then(|c| c["file"].as_str())
            .expect("robot in example-robot-data")
            .to_string()
    };
    for (suffix, base, tip) in [
        ("ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"),
        (
            "panda_description/urdf/panda.urdf",
            "panda_link0",
            "panda_hand",
        ),
    ] {
        let file = file_of(suffix);
        let text = std::fs::read_to_string(&file).expect("URDF");
        let model = urdf::load_model(&text, &file, &ModelOptions::default()).expect("loads");
        let b = model
            .frame_id_of_kind(base, FrameKind::Link)
            .expect("base link");
        let t = model
            .frame_id_of_kind(tip, FrameKind::Link)
            .expect("tip link");
        for convention in [Convention::Standard, Convention::Modified] {
            let x = extract_dh(&model, b, t, convention, &ExtractOptions::default())
                .unwrap_or_else(|e| panic!("{suffix} {convention:?}: {e}"));
            assert!(
                x.residual <= 1e-9,
                "{suffix} {convention:?}: residual {:e}",
                x.residual
            );
            let dh = x.table.to_model().expect("table compiles");
            let (mut dm, mut dd) = (Data::new(&model), Data::new(&dh));
            let mut worst = 0.0f64;
            for q in random::configurations(&model, 50, 11) {
                forward_kinematics_frames(&model, &mut dm, &q).expect("fk");
                forward_kinematics_frames(&dh, &mut dd, &x.dh_configuration(&q).unwrap())
                    .expect("fk");
                let base_from_tip = dm.frame(b).unwrap().inverse() * *dm.frame(t).unwrap();
                worst = worst.max(
                    dd.frame(dh.end_effector())
                        .unwrap()
                        .max_abs_diff(&base_from_tip),
                );
            }
            eprintln!("{suffix} → {convention:?} DH: FK difference {worst:e}");
            assert!(
                worst <= 1e-9,
                "{suffix} {convention:?}: FK differs by {worst:e}"
            );
        }
    }
}
