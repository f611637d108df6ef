//! Conversions DH ⇄ POE ⇄ Model on every built-in robot.

#![allow(clippy::unwrap_used)]

use fkin::convert::{dh_to_poe, poe_to_dh, poe_to_model};
use fkin::dh::Convention;

#[test]
fn dh_to_poe_matches_dh_fk_on_every_builtin() {
    for (name, _) in fkin::robots::ALL {
        let table = fkin::robots::dh(name).unwrap();
        let chain = dh_to_poe(&table).unwrap();
        assert_eq!(chain.space.len(), table.rows.len());
        let model = table.to_model().unwrap();
        for q in fkin::random::configurations(&model, 20, 9) {
            let want = *table.forward_kinematics(&q).unwrap().last().unwrap();
            for got in [chain.fk_space(&q).unwrap(), chain.fk_body(&q).unwrap()] {
                assert!(
                    got.max_abs_diff(&want) < 1e-12,
                    "{name}: {:e}",
                    got.max_abs_diff(&want)
                );
            }
        }
    }
}

#[test]
fn poe_to_model_and_back_to_dh_on_every_builtin() {
    for (name, _) in fkin::robots::ALL {
        let table = fkin::robots::dh(name).unwrap();
        let chain = dh_to_poe(&table).unwrap();
        let model = poe_to_model(&chain).unwrap();
        let tool = model.frame_id("tool").unwrap();
        // The rebuilt model's screws are the chain's.
        let again = fkin::poe::PoeChain::from_model(&model, tool).unwrap();
        for (a, b) in again.space.iter().zip(&chain.space) {
            let (a, b) = (a.to_wv(), b.to_wv());
            for k in 0..6 {
                assert!((a[k] - b[k]).abs() < 1e-12, "{name}: {a:?} vs {b:?}");
            }
        }
        for c in [Convention::Standard, Convention::Modified] {
            let x = poe_to_dh(&chain, c).unwrap();
            assert!(x.residual < 1e-9, "{name} {c:?}: {:e}", x.residual);
            // POE → DH → POE: the same end poses.
            let back = dh_to_poe(&x.table).unwrap();
            for q in fkin::random::configurations(&model, 20, 10) {
                let d = back
                    .fk_space(&q)
                    .unwrap()
                    .max_abs_diff(&chain.fk_space(&q).unwrap());
                assert!(d < 1e-9, "{name} {c:?}: {d:e}");
            }
        }
    }
}

#[test]
fn screws_that_are_no_joint_are_errors() {
    let mut chain = dh_to_poe(&fkin::robots::ur5()).unwrap();
    chain.space[2].angular = [0.0, 0.0, 2.0];
    let e = poe_to_model(&chain).unwrap_err();
    assert!(e.to_string().contains("|ω| = 2"), "{e}");
    chain.joint_names.pop();
    assert!(poe_to_model(&chain)
        .unwrap_err()
        .to_string()
        .contains("5 joint names"));
}
