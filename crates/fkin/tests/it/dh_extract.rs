//! Model → DH extraction: FK of the extracted table equals FK of the model.

#![allow(clippy::unwrap_used)]

use fkin::dh::Convention;
use fkin::dh_extract::{extract_dh, DhWarning, ExtractOptions};
use fkin::math::Transform;
use fkin::model::{JointSpec, JointType, Model, ModelBuilder};

const CONVENTIONS: [Convention; 2] = [Convention::Standard, Convention::Modified];

fn extract(model: &Model, base: &str, tip: &str, c: Convention) -> fkin::dh_extract::DhExtraction {
    let b = model.frame_id(base).unwrap_or_else(|| panic!("no frame {base}"));
    let t = model.frame_id(tip).unwrap_or_else(|| panic!("no frame {tip}"));
    extract_dh(model, b, t, c, &ExtractOptions::default()).unwrap()
}

#[test]
fn builtin_dh_to_model_to_dh_reproduces_fk() {
    for (name, _) in fkin::robots::ALL {
        let model = fkin::robots::by_name(name).unwrap();
        let tip = &model.frames()[model.end_effector().0].name.clone();
        for c in CONVENTIONS {
            let x = extract(&model, "link0", tip, c);
            assert!(x.residual < 1e-9, "{name} {c:?}: residual {:e}\n{}", x.residual, x.table);
            assert_eq!(x.table.rows.len(), model.nq());
            // The table survives its file format.
            let back = fkin::dh::DhTable::from_toml(&x.table.to_toml(), "x").unwrap();
            let q = fkin::random::configurations(&model, 1, 3).remove(0);
            let (a, b) = (x.table.forward_kinematics(&q), back.forward_kinematics(&q));
            assert!(a.last().unwrap().max_abs_diff(b.last().unwrap()) < 1e-12);
        }
    }
}

/// Extracting a DH model in its own convention gives back its own table
/// (the frame assignment picks the same normals, directions and offsets).
#[test]
fn builtin_tables_extract_to_themselves() {
    for (name, _) in fkin::robots::ALL {
        let model = fkin::robots::by_name(name).unwrap();
        let original = fkin::robots::dh(name).unwrap();
        // To the last DH frame (panda's flange tool lies on the last axis and
        // would move into d7, with an identity tool: equivalent, but not equal).
        let tip = format!("link{}", original.rows.len());
        let x = extract(&model, "link0", &tip, original.convention);
        println!("{name}:\n{}{}", x.table, original);
        for (i, (r, s)) in x.table.rows.iter().zip(&original.rows).enumerate() {
            for (what, a, b) in [("a", r.a, s.a), ("alpha", r.alpha, s.alpha), ("d", r.d, s.d), ("theta", r.theta, s.theta)] {
                assert!((a - b).abs() < 1e-12, "{name} row {}: {what} {a} vs {b}", i + 1);
            }
        }
        assert!(x.table.base.is_identity(), "{name}: base {:?}", x.table.base);
        assert!(x.table.tool.unwrap().is_identity(), "{name}: tool");
    }
}
