//! fkin's MJCF reader against MuJoCo's `mj_kinematics` on every MJCF model
//! of the PyPI wheels of dm_control, gymnasium, gymnasium-robotics,
//! robosuite and metaworld: body poses (`xpos`, `xmat`) and site poses
//! (`site_xpos`, `site_xmat`) at random in-range `qpos`, passed to fkin
//! unchanged, within 1e-12.
//!
//! `scripts/mjcf_conformance` writes MuJoCo's poses and runs this test with
//! `FKIN_MJCF_CONFORMANCE_DIR` pointing at them.

use fkin::mjcf::{self, Options};
use fkin::model::FrameKind;
use fkin::{forward_kinematics_frames, Data};
use serde_json::Value;

const TOLERANCE: f64 = 1e-12;
/// Through URDF text: origins as xyz and roll-pitch-yaw, whose conversion
/// loses digits near pitch ±90° (3e-12 seen).
const URDF_TOLERANCE: f64 = 1e-10;

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

/// The model written as URDF (`fkin convert --to urdf`) and read back: every
/// body at the same pose for `qpos` (free joints' quaternions reordered to
/// URDF's x y z w). Models with ball joints, which URDF lacks, are skipped.
fn urdf_round_trip(m: &mjcf::Mjcf, qpos: &[f64]) -> Result<(), String> {
    if m.joints.iter().any(|j| j.kind == "ball") {
        return Ok(());
    }
    let xml = fkin::urdf::writer::model_to_urdf(&m.model).map_err(|e| e.to_string())?;
    let back = fkin::urdf::load_model(&xml, "exported.urdf", &Default::default())
        .map_err(|e| e.to_string())?;
    let mut q = qpos.to_vec();
    for j in m.joints.iter().filter(|j| j.kind == "free") {
        let a = j.qpos_address + 3;
        q[a..a + 4].copy_from_slice(&[qpos[a + 1], qpos[a + 2], qpos[a + 3], qpos[a]]);
    }
    let (mut d1, mut d2) = (Data::new(&m.model), Data::new(&back));
    forward_kinematics_frames(&m.model, &mut d1, qpos).map_err(|e| e.to_string())?;
    forward_kinematics_frames(&back, &mut d2, &q).map_err(|e| e.to_string())?;
    for b in &m.bodies {
        let (Some(f1), Some(f2)) = (
            m.model.frame_id_of_kind(b, FrameKind::Link),
            back.frame_id_of_kind(b, FrameKind::Link),
        ) else {
            return Err(format!("body '{b}' missing"));
        };
        let d = d1
            .frame(f1)
            .expect("frame")
            .max_abs_diff(d2.frame(f2).expect("frame"));
        if d > URDF_TOLERANCE {
            return Err(format!("body '{b}' moved by {d:.1e}"));
        }
    }
    Ok(())
}

#[test]
fn mjcf_conformance_against_mujoco() {
    let Some(dir) = crate::common::conformance_dir("FKIN_MJCF_CONFORMANCE_DIR") else {
        return;
    };
    let index: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("index.json")).expect("index"))
            .expect("index.json");
    let models = index["models"].as_array().expect("models");
    let mut rejected_by_mujoco = Vec::new();
    let mut failures = Vec::new();
    let (mut compared, mut poses, mut worst, mut exported) = (0usize, 0usize, 0.0f64, 0usize);
    for entry in models {
        let file = entry["file"].as_str().unwrap_or_default().to_string();
        if entry["mujoco"] != "compiles" {
            // fkin's verdict is shown beside MuJoCo's: MuJoCo also rejects
            // for meshes, materials, masses and sensors, which kinematics
            // does not read.
            let fkin = match mjcf::load(std::path::Path::new(&file), &Options::default()) {
                Ok(_) => "fkin reads its kinematics".to_string(),
                Err(e) => format!("fkin rejects too: {}", e.kind),
            };
            rejected_by_mujoco.push(format!(
                "{file}: {} [{fkin}]",
                entry["reason"].as_str().unwrap_or_default()
            ));
            continue;
        }
        let reference: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(entry["data"].as_str().expect("data")))
                .expect("data file"),
        )
        .expect("data json");
        let m = match mjcf::load(std::path::Path::new(&file), &Options::default()) {
            Ok(m) => m,
            Err(e) => {
                failures.push(format!("{file}: fkin rejects what MuJoCo compiles: {e}"));
                continue;
            }
        };
        let model = &m.model;
        let nq = reference["nq"].as_u64().unwrap_or(0) as usize;
        if model.nq() != nq || m.bodies.len() != reference["bodies"].as_array().map_or(0, Vec::len)
        {
            failures.push(format!(
                "{file}: fkin has nq {} and {} bodies, MuJoCo nq {nq} and {} bodies",
                model.nq(),
                m.bodies.len(),
                reference["nbody"]
            ));
            continue;
        }
        if m.sites.len() != reference["nsite"].as_u64().unwrap_or(0) as usize {
            failures.push(format!(
                "{file}: fkin has {} sites, MuJoCo {}",
                m.sites.len(),
                reference["nsite"]
            ));
            continue;
        }
        // Names MuJoCo knows must be fkin's, in MuJoCo's order.
        for (kind, names) in [("bodies", &m.bodies), ("sites", &m.sites)] {
            for (k, name) in reference[kind].as_array().into_iter().flatten().enumerate() {
                if let Some(n) = name.as_str() {
                    if n != names[k] && !(k == 0 && kind == "bodies") {
                        failures.push(format!(
                            "{file}: {kind}[{k}] is '{}' in fkin, '{n}' in MuJoCo",
                            names[k]
                        ));
                    }
                }
            }
        }
        let body_frames: Vec<_> = m
            .bodies
            .iter()
            .map(|b| {
                model
                    .frame_id_of_kind(b, FrameKind::Link)
                    .expect("body frame")
            })
            .collect();
        let site_frames: Vec<_> = m
            .sites
            .iter()
            .map(|s| {
                model
                    .frame_id_of_kind(s, FrameKind::Tool)
                    .expect("site frame")
            })
            .collect();
        let mut data = Data::new(model);
        let mut bad = None;
        for (r, row) in reference["rows"]
            .as_array()
            .into_iter()
            .flatten()
            .enumerate()
        {
            let q = numbers(&row["qpos"]);
            if let Err(e) = forward_kinematics_frames(model, &mut data, &q) {
                bad = Some(format!("row {r}: {e}"));
                break;
            }
            for (what, frames, pos, mat) in [
                ("body", &body_frames, "xpos", "xmat"),
                ("site", &site_frames, "site_xpos", "site_xmat"),
            ] {
                let ps = row[pos].as_array().cloned().unwrap_or_default();
                let ms = row[mat].as_array().cloned().unwrap_or_default();
                for (k, f) in frames.iter().enumerate() {
                    let t = data.frame(*f).expect("frame");
                    let (p, x) = (numbers(&ps[k]), numbers(&ms[k]));
                    let mut d = 0.0f64;
                    for i in 0..3 {
                        d = d.max((t.translation[i] - p[i]).abs());
                        for j in 0..3 {
                            d = d.max((t.rotation.0[i][j] - x[3 * i + j]).abs());
                        }
                    }
                    worst = worst.max(d);
                    poses += 1;
                    if d > TOLERANCE && bad.is_none() {
                        let name = if what == "body" {
                            &m.bodies[k]
                        } else {
                            &m.sites[k]
                        };
                        bad = Some(format!(
                            "row {r}: {what} '{name}' differs by {d:.2e} (fkin {:?} vs MuJoCo {p:?})",
                            t.translation
                        ));
                    }
                }
            }
        }
        if bad.is_none() {
            bad = urdf_round_trip(&m, &numbers(&reference["rows"][0]["qpos"]))
                .err()
                .map(|e| format!("as URDF: {e}"));
            exported += usize::from(bad.is_none() && m.joints.iter().all(|j| j.kind != "ball"));
        }
        match bad {
            Some(b) => failures.push(format!("{file}: {b}")),
            None => compared += 1,
        }
    }
    eprintln!(
        "MJCF against MuJoCo {}: {} MJCF files, {} compiled by MuJoCo, {compared} equal in fkin ({poses} poses, worst {worst:.1e})",
        index["mujoco"],
        models.len(),
        models.len() - rejected_by_mujoco.len()
    );
    eprintln!("{exported} of them (those without ball joints) written as URDF and read back with the same body poses");
    eprintln!("MuJoCo rejects {} files:", rejected_by_mujoco.len());
    for r in &rejected_by_mujoco {
        eprintln!("  {r}");
    }
    assert!(compared > 0, "no model compared");
    assert!(
        failures.is_empty(),
        "{} of the models MuJoCo compiles fail in fkin:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
