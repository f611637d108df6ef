//! The same robot in several descriptions must agree: the compiled model,
//! the textbook DH chain, and the product of exponentials (space and body).

use fkin::dh::{Convention, DhRow, DhTable};
use fkin::math::Transform;
use fkin::model::{forward_kinematics_reference, FrameKind};
use fkin::poe::PoeChain;
use fkin::{forward_kinematics_frames, random, robots, Data};

use crate::common::{assert_close, assert_vec_close};

#[test]
fn every_builtin_matches_its_textbook_dh_chain_at_every_link() {
    for (name, _) in robots::ALL {
        let table = robots::dh(name).unwrap();
        let model = table.to_model().unwrap();
        let mut data = Data::new(&model);
        for q in random::configurations(&model, 50, 1) {
            forward_kinematics_frames(&model, &mut data, &q).unwrap();
            let reference = table.forward_kinematics(&q).unwrap();
            for (i, t) in reference.iter().enumerate().take(table.rows.len() + 1) {
                let id = model.frame_id(&format!("link{i}")).unwrap();
                assert_close(
                    data.frame(id).unwrap(),
                    t,
                    1e-12,
                    &format!("{name} frame {{{i}}}"),
                );
            }
            if table.tool.is_some() {
                let id = model.frame_id("tool").unwrap();
                assert_close(
                    data.frame(id).unwrap(),
                    reference.last().unwrap(),
                    1e-12,
                    name,
                );
            }
        }
    }
}

#[test]
fn dh_poe_space_and_poe_body_agree_on_every_builtin() {
    for (name, _) in robots::ALL {
        let model = robots::by_name(name).unwrap();
        let tip = model.end_effector();
        let chain = PoeChain::from_model(&model, tip).unwrap();
        assert_eq!(chain.space.len(), model.nq(), "{name}");
        let mut data = Data::new(&model);
        for q in random::configurations(&model, 100, 2) {
            forward_kinematics_frames(&model, &mut data, &q).unwrap();
            let dh = data.frame(tip).unwrap();
            assert_close(
                &chain.fk_space(&q).unwrap(),
                dh,
                1e-12,
                &format!("{name} space POE"),
            );
            assert_close(
                &chain.fk_body(&q).unwrap(),
                dh,
                1e-12,
                &format!("{name} body POE"),
            );
        }
    }
}

/// Craig's Puma in modified DH and the same arm in standard DH
/// (REFERENCES.md) give the same end pose.
#[test]
fn puma560_modified_and_standard_descriptions_agree() {
    let h = std::f64::consts::FRAC_PI_2;
    let sdh = DhTable::new(
        "puma560-sdh-same-arm",
        Convention::Standard,
        vec![
            DhRow::revolute(0.0, -h, 0.0, 0.0),
            DhRow::revolute(0.4318, 0.0, 0.0, 0.0),
            DhRow::revolute(0.0203, -h, 0.1491, 0.0),
            DhRow::revolute(0.0, h, 0.4331, 0.0),
            DhRow::revolute(0.0, -h, 0.0, 0.0),
            DhRow::revolute(0.0, 0.0, 0.0, 0.0),
        ],
    );
    let mdh = robots::puma560();
    let (a, b) = (mdh.to_model().unwrap(), sdh.to_model().unwrap());
    let (mut da, mut db) = (Data::new(&a), Data::new(&b));
    for q in random::configurations(&a, 100, 3) {
        forward_kinematics_frames(&a, &mut da, &q).unwrap();
        forward_kinematics_frames(&b, &mut db, &q).unwrap();
        assert_close(
            da.frame(a.end_effector()).unwrap(),
            db.frame(b.end_effector()).unwrap(),
            1e-12,
            "T_0^6",
        );
    }
}

/// Robotics Toolbox's Puma is Craig's arm mirrored and raised:
/// `T_rtb(q) = Tz(0.67183) · Rx(π) · T_craig(−q1, q2, …, q6)` when the
/// Craig table uses the toolbox's d3 = 0.15005 and d4 = 0.4318.
#[test]
fn robotics_toolbox_puma_is_the_seed_arm_mirrored_and_raised() {
    let rtb = robots::by_name("puma560-sdh").unwrap();
    let mut craig = robots::puma560();
    craig.rows[2].d = 0.15005;
    craig.rows[3].d = 0.4318;
    let craig = craig.to_model().unwrap();
    let base = Transform::trans_z(0.67183) * Transform::rot_x(std::f64::consts::PI);
    let (mut dr, mut dc) = (Data::new(&rtb), Data::new(&craig));
    forward_kinematics_frames(&rtb, &mut dr, &[0.0; 6]).unwrap();
    assert_vec_close(
        dr.frame(rtb.end_effector()).unwrap().translation,
        [0.4521, -0.15005, 1.10363],
        5e-6,
        "RTB Puma at q = 0",
    );
    let q = [0.1, -0.5, 0.8, 0.2, 0.4, -0.3];
    forward_kinematics_frames(&rtb, &mut dr, &q).unwrap();
    assert_vec_close(
        dr.frame(rtb.end_effector()).unwrap().translation,
        [0.284355, -0.122273, 0.883327],
        5e-6,
        "RTB Puma at the reference q",
    );
    for q in random::configurations(&rtb, 100, 4) {
        let mut qc = q.clone();
        qc[0] = -qc[0];
        forward_kinematics_frames(&rtb, &mut dr, &q).unwrap();
        forward_kinematics_frames(&craig, &mut dc, &qc).unwrap();
        let expect = base * *dc.frame(craig.end_effector()).unwrap();
        assert_close(
            dr.frame(rtb.end_effector()).unwrap(),
            &expect,
            1e-12,
            "mirror relation",
        );
    }
}

#[test]
fn published_zero_poses_of_ur5_and_panda() {
    let ur5 = robots::by_name("ur5").unwrap();
    let mut d = Data::new(&ur5);
    forward_kinematics_frames(&ur5, &mut d, &[0.0; 6]).unwrap();
    // x = a2 + a3, y = −(d4 + d6), z = d1 − d5.
    assert_vec_close(
        d.frame(ur5.end_effector()).unwrap().translation,
        [-0.81725, -0.19145, -0.005491],
        1e-12,
        "UR5 at q = 0",
    );
    let panda = robots::by_name("panda").unwrap();
    let mut d = Data::new(&panda);
    forward_kinematics_frames(&panda, &mut d, &[0.0; 7]).unwrap();
    let flange = d.frame(panda.end_effector()).unwrap();
    // x = a4 + a5 + a7 = 0.088, z = d1 + d3 + d5 − d_flange = 0.926, flange z down.
    assert_vec_close(
        flange.translation,
        [0.088, 0.0, 0.926],
        1e-12,
        "Panda flange",
    );
    assert_vec_close(
        flange.rotation.columns()[2],
        [0.0, 0.0, -1.0],
        1e-12,
        "Panda flange z",
    );
}

#[test]
fn prismatic_joint_moves_along_the_previous_z_axis() {
    let model = robots::by_name("stanford").unwrap();
    let mut data = Data::new(&model);
    let mut q = vec![0.3, -0.7, 0.5, 0.2, 0.4, -0.1];
    forward_kinematics_frames(&model, &mut data, &q).unwrap();
    let f2 = model.frame_id("link2").unwrap();
    let f3 = model.frame_id("link3").unwrap();
    let z2 = data.frame(f2).unwrap().rotation.columns()[2];
    let p3 = data.frame(f3).unwrap().translation;
    q[2] += 0.25;
    forward_kinematics_frames(&model, &mut data, &q).unwrap();
    let p3b = data.frame(f3).unwrap().translation;
    for k in 0..3 {
        assert!((p3b[k] - p3[k] - 0.25 * z2[k]).abs() < 1e-12);
    }
    assert_eq!(model.variables()[2].kind, fkin::model::VariableKind::Length);
}

#[test]
fn fast_loop_matches_the_reference_evaluator_on_builtins() {
    for (name, _) in robots::ALL {
        let model = robots::by_name(name).unwrap();
        let (mut fast, mut slow) = (Data::new(&model), Data::new(&model));
        for q in random::configurations(&model, 50, 5) {
            forward_kinematics_frames(&model, &mut fast, &q).unwrap();
            forward_kinematics_reference(&model, &mut slow, &q).unwrap();
            for (a, b) in fast.world_from_frame().iter().zip(slow.world_from_frame()) {
                assert_close(a, b, 1e-13, name);
            }
        }
    }
}

#[test]
fn dh_frames_are_exactly_the_link_frames() {
    let model = robots::by_name("ur5").unwrap();
    let links: Vec<&str> = model
        .frames()
        .iter()
        .filter(|f| f.kind == FrameKind::Link)
        .map(|f| f.name.as_str())
        .collect();
    assert_eq!(
        links,
        ["link0", "link1", "link2", "link3", "link4", "link5", "link6"]
    );
}

#[cfg(feature = "urdf")]
#[test]
fn the_poe_of_a_chain_leaves_out_the_joints_off_it_and_equals_the_model() {
    // An arm with a two-finger gripper (one finger mimics the other): the
    // chain to the hand's tool frame has the arm's joints only.
    let urdf = r#"<robot name="arm">
      <link name="base"/><link name="l1"/><link name="l2"/><link name="hand"/>
      <link name="f1"/><link name="f2"/><link name="tool"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
        <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
        <origin xyz="0.1 0 0.2" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
      <joint name="j3" type="prismatic"><parent link="l2"/><child link="hand"/>
        <origin xyz="0.4 0 0" rpy="0 0.3 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.2" effort="1" velocity="1"/></joint>
      <joint name="finger" type="prismatic"><parent link="hand"/><child link="f1"/>
        <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
      <joint name="finger2" type="prismatic"><parent link="hand"/><child link="f2"/>
        <axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="finger"/></joint>
      <joint name="tcp" type="fixed"><parent link="hand"/><child link="tool"/><origin xyz="0 0 0.1"/></joint>
    </robot>"#;
    let model = fkin::urdf::load_model(urdf, "arm.urdf", &Default::default()).unwrap();
    let tip = model.frame_id("tool").unwrap();
    assert!(PoeChain::from_model(&model, tip).is_err());
    let (chain, left_out) = PoeChain::from_model_chain(&model, tip).unwrap();
    assert_eq!(left_out, ["finger", "finger2"]);
    assert_eq!(chain.joint_names, ["j1", "j2", "j3"]);
    let mut data = Data::new(&model);
    for q in random::configurations(&model, 100, 4) {
        forward_kinematics_frames(&model, &mut data, &q).unwrap();
        // q is (j1, j2, j3, finger): the chain's variables are the first three.
        assert_eq!(q.len(), 4);
        for pose in [
            chain.fk_space(&q[..3]).unwrap(),
            chain.fk_body(&q[..3]).unwrap(),
        ] {
            assert_close(&pose, data.frame(tip).unwrap(), 1e-12, "chain POE");
        }
    }
}

#[cfg(feature = "urdf")]
#[test]
fn regression_the_poe_of_joints_declared_tip_first_is_in_chain_order_and_equals_the_model() {
    // q is the file's order (j3, j2, j1), the chain's is root first (j1, j2,
    // j3): the screws used to be multiplied in q order, so the POE of this
    // arm gave the wrong pose.
    let urdf = r#"<robot name="rev">
      <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/>
      <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
        <origin xyz="0.3 0 0.1" rpy="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
        <origin xyz="0.4 0.1 0" rpy="0 0.3 0"/><axis xyz="0 0 1"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
      <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/>
        <origin xyz="0 0 0.5"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    </robot>"#;
    let model = fkin::urdf::load_model(urdf, "rev.urdf", &Default::default()).unwrap();
    let tip = model.frame_id("l3").unwrap();
    // The strict form (calibration's): its q would not be the model's.
    let err = PoeChain::from_model(&model, tip).unwrap_err();
    assert!(
        matches!(&err, fkin::poe::PoeError::OutOfOrder { joint, above } if joint == "j2" && above == "j1"),
        "{err}"
    );
    let (chain, left_out) = PoeChain::from_model_chain(&model, tip).unwrap();
    assert!(left_out.is_empty());
    assert_eq!(chain.joint_names, ["j1", "j2", "j3"]);
    let mut data = Data::new(&model);
    for q in random::configurations(&model, 100, 5) {
        forward_kinematics_frames(&model, &mut data, &q).unwrap();
        let chain_q = [q[2], q[1], q[0]];
        for pose in [
            chain.fk_space(&chain_q).unwrap(),
            chain.fk_body(&chain_q).unwrap(),
        ] {
            assert_close(&pose, data.frame(tip).unwrap(), 1e-12, "tip-first POE");
        }
    }
}
