//! Craig's Puma 560 numbers (modified DH, Introduction to Robotics ch. 3) — the first acceptance test.

use fkin::{forward_kinematics_frames, robots, Data};

use crate::common::assert_vec_close;

#[test]
fn puma560_zero_configuration() {
    let model = robots::by_name("puma560").unwrap();
    let mut data = Data::new(&model);
    forward_kinematics_frames(&model, &mut data, &[0.0; 6]).unwrap();
    let end = data.frame(model.end_effector()).unwrap();
    assert_vec_close(
        end.translation,
        [0.4521, 0.1491, -0.4331],
        1e-12,
        "position at q = 0",
    );
    let r = end.rotation.0;
    let diag = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    for i in 0..3 {
        for j in 0..3 {
            assert!((r[i][j] - diag[i][j]).abs() < 1e-12, "rotation {r:?}");
        }
    }
}

#[test]
fn puma560_seed_configuration() {
    let model = robots::by_name("puma560").unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, -0.5, 0.8, 0.2, 0.4, -0.3];
    forward_kinematics_frames(&model, &mut data, &q).unwrap();
    let end = data.frame(model.end_effector()).unwrap();
    assert_vec_close(
        end.translation,
        [0.254108, 0.175344, -0.212739],
        5e-7,
        "position",
    );
}

#[test]
fn puma560_has_seven_link_frames_matching_the_textbook_chain() {
    let table = robots::puma560();
    let model = table.to_model().unwrap();
    let links: Vec<&str> = model
        .frames()
        .iter()
        .filter(|f| f.kind == fkin::model::FrameKind::Link)
        .map(|f| f.name.as_str())
        .collect();
    assert_eq!(
        links,
        ["link0", "link1", "link2", "link3", "link4", "link5", "link6"]
    );
    let q = [0.1, -0.5, 0.8, 0.2, 0.4, -0.3];
    let reference = table.forward_kinematics(&q).unwrap();
    assert_eq!(reference.len(), 7);
    let mut data = Data::new(&model);
    forward_kinematics_frames(&model, &mut data, &q).unwrap();
    for (i, t) in reference.iter().enumerate() {
        let id = model.frame_id(&format!("link{i}")).unwrap();
        crate::common::assert_close(data.frame(id).unwrap(), t, 1e-14, &format!("frame {{{i}}}"));
    }
}
