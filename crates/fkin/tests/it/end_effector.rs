//! The default end effector: the tool frame after the longest chain of
//! independent moving joints, on synthetic trees and on example-robot-data.

use std::path::PathBuf;

use fkin::end_effector::choose;
use fkin::urdf::{self, ModelOptions};
use fkin::Model;

fn model(text: &str) -> Model {
    urdf::load_model(text, "r.urdf", &ModelOptions::default())
        .unwrap_or_else(|e| panic!("{}", e.with_source()))
}

fn chosen(m: &Model) -> &str {
    &m.frames()[choose(m).frame.0].name
}

/// `<link>` and `<joint>` text for a joint `name` from `parent` to a new link `child`.
fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    let limit = if kind == "revolute" || kind == "prismatic" {
        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
    } else {
        ""
    };
    format!(
        "<link name=\"{child}\"/><joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"0 0 1\"/>{limit}{extra}</joint>\n"
    )
}

fn arm(prefix: &str, from: &str, n: usize) -> (String, String) {
    let mut s = String::new();
    let mut parent = from.to_string();
    for i in 1..=n {
        let child = format!("{prefix}link{i}");
        s.push_str(&joint(
            &format!("{prefix}j{i}"),
            "revolute",
            &parent,
            &child,
            "",
        ));
        parent = child;
    }
    (s, parent)
}

#[test]
fn regression_a_base_frame_after_the_arm_is_not_the_end_effector() {
    // UR's files: `base` hangs off base_link after the arm in file order,
    // `ee_link` and `tool0` after the wrist.
    let (a, last) = arm("", "base_link", 6);
    let text = format!(
        "<robot name=\"ur\"><link name=\"base_link\"/>{a}{}{}{}</robot>",
        joint(
            "ee_fixed_joint",
            "fixed",
            &last,
            "ee_link",
            "<origin xyz=\"0 0.08 0\" rpy=\"0 0 1.57\"/>"
        ),
        joint("base_fixed", "fixed", "base_link", "base", ""),
        joint(
            "tool0_fixed",
            "fixed",
            &last,
            "tool0",
            "<origin xyz=\"0 0.08 0\" rpy=\"-1.57 0 0\"/>"
        ),
    );
    let m = model(&text);
    assert_eq!(chosen(&m), "tool0");
    assert_eq!(m.frames()[m.end_effector().0].name, "tool0");
    assert_eq!(choose(&m).arm_joints, 6);
}

#[test]
fn regression_fingers_on_mimic_joints_are_not_the_end_effector() {
    let (a, last) = arm("", "link0", 7);
    let text = format!(
        "<robot name=\"panda\"><link name=\"link0\"/>{a}{}{}{}{}</robot>",
        joint(
            "hand_joint",
            "fixed",
            &last,
            "hand",
            "<origin xyz=\"0 0 0.1\"/>"
        ),
        joint(
            "tcp_joint",
            "fixed",
            "hand",
            "hand_tcp",
            "<origin xyz=\"0 0 0.1\"/>"
        ),
        joint(
            "finger1",
            "prismatic",
            "hand",
            "leftfinger",
            "<origin xyz=\"0 0 0.05\"/>"
        ),
        joint(
            "finger2",
            "prismatic",
            "hand",
            "rightfinger",
            "<origin xyz=\"0 0 0.05\"/><mimic joint=\"finger1\"/>"
        ),
    );
    let m = model(&text);
    let c = choose(&m);
    assert_eq!(chosen(&m), "hand_tcp", "{}", c.reason);
    assert_eq!(c.arm_joints, 7);
    assert!(c.reason.contains("finger1"), "{}", c.reason);
}

#[test]
fn two_independent_fingers_end_at_the_hand() {
    let (a, last) = arm("", "base", 3);
    let text = format!(
        "<robot name=\"r\"><link name=\"base\"/>{a}{}{}</robot>",
        joint("f1", "prismatic", &last, "left", ""),
        joint("f2", "prismatic", &last, "right", ""),
    );
    let m = model(&text);
    assert_eq!(chosen(&m), "link3");
    assert_eq!(choose(&m).arm_joints, 3);
}

#[test]
fn a_single_jaw_gripper_joint_after_an_arm_is_named_and_not_counted() {
    let (a, last) = arm("", "base", 5);
    let text = format!(
        "<robot name=\"so\"><link name=\"base\"/>{a}{}{}</robot>",
        joint(
            "tool_joint",
            "fixed",
            &last,
            "gripper_frame",
            "<origin xyz=\"0 0 0.1\"/>"
        ),
        joint("gripper", "revolute", &last, "jaw", ""),
    );
    let m = model(&text);
    assert_eq!(chosen(&m), "gripper_frame");
    assert_eq!(choose(&m).arm_joints, 5);
    // A robot that is one finger keeps its joints: its tip is the end.
    let (f, _) = arm("finger_", "base", 3);
    let m = model(&format!(
        "<robot name=\"f\"><link name=\"base\"/>{f}</robot>"
    ));
    assert_eq!((chosen(&m), choose(&m).arm_joints), ("finger_link3", 3));
}

#[test]
fn a_hand_with_several_fingers_ends_the_arm_at_the_palm() {
    let (a, last) = arm("", "base", 6);
    let palm = joint(
        "palm_joint",
        "fixed",
        &last,
        "palm",
        "<origin xyz=\"0 0 0.1\"/>",
    );
    let (i, _) = arm("index_", "palm", 3);
    let (t, _) = arm("middle_", "palm", 2);
    let m = model(&format!(
        "<robot name=\"h\"><link name=\"base\"/>{a}{palm}{i}{t}</robot>"
    ));
    let c = choose(&m);
    assert_eq!((chosen(&m), c.arm_joints), ("palm", 6), "{}", c.reason);
}

#[test]
fn regression_a_hand_of_three_long_fingers_ends_the_arm_at_the_palm() {
    // TIAGo's hand: fingers of seven joints each, no mimic joints, a torso
    // and a 7-joint arm above. The end effector was a fingertip.
    let (a, last) = arm("", "base", 8);
    let palm = joint(
        "palm_joint",
        "fixed",
        &last,
        "palm",
        "<origin xyz=\"0 0 0.1\"/>",
    );
    let (i, _) = arm("index_", "palm", 7);
    let (m2, _) = arm("middle_", "palm", 7);
    let (r, _) = arm("ring_", "palm", 6);
    let m = model(&format!(
        "<robot name=\"h\"><link name=\"base\"/>{a}{palm}{i}{m2}{r}</robot>"
    ));
    let c = choose(&m);
    assert_eq!((chosen(&m), c.arm_joints), ("palm", 8), "{}", c.reason);
    // Two such fingers are a robot's two limbs, not a hand: the longer one.
    let (a, last) = arm("", "base", 8);
    let palm = joint(
        "palm_joint",
        "fixed",
        &last,
        "palm",
        "<origin xyz=\"0 0 0.1\"/>",
    );
    let (i, _) = arm("index_", "palm", 7);
    let (r, _) = arm("ring_", "palm", 6);
    let m = model(&format!(
        "<robot name=\"h\"><link name=\"base\"/>{a}{palm}{i}{r}</robot>"
    ));
    assert_eq!(chosen(&m), "index_link7");
}

#[test]
fn limbs_of_a_humanoid_tie_to_the_first_and_say_so() {
    let (torso, top) = arm("torso_", "pelvis", 2);
    let (left, _) = arm("left_", &top, 7);
    let (right, _) = arm("right_", &top, 7);
    let (leg, _) = arm("leg_", "pelvis", 6);
    let text =
        format!("<robot name=\"h\"><link name=\"pelvis\"/>{torso}{left}{right}{leg}</robot>");
    let m = model(&text);
    let c = choose(&m);
    assert_eq!(chosen(&m), "left_link7");
    assert_eq!(c.arm_joints, 9);
    assert!(c.reason.contains("right_link7"), "{}", c.reason);
    let names: Vec<&str> = c
        .candidates
        .iter()
        .map(|k| m.frames()[k.frame.0].name.as_str())
        .collect();
    assert_eq!(names, ["left_link7", "right_link7", "leg_link6"]);
}

#[test]
fn a_star_of_many_limbs_is_chosen_in_linear_time_and_named_briefly() {
    // 20 000 one-joint limbs on one link: the choice used to compare every
    // limb end with every other (23 s); the tie list named all of them.
    let limbs: String = (1..20_000)
        .map(|i| joint(&format!("j{i}"), "revolute", "l0", &format!("l{i}"), ""))
        .collect();
    let m = model(&format!(
        "<robot name=\"r\"><link name=\"l0\"/>{limbs}</robot>"
    ));
    let t = std::time::Instant::now();
    let c = choose(&m);
    // Generous: the quadratic form took seconds even in release builds.
    assert!(t.elapsed().as_secs_f64() < 2.0, "{:?}", t.elapsed());
    assert_eq!(chosen(&m), "l1");
    assert_eq!(c.candidates.len(), 19_999);
    assert!(c.reason.contains("l2, l3"), "{}", c.reason);
    assert!(c.reason.contains("and 19990 more"), "{}", c.reason);
    assert!(c.reason.len() < 300, "{}", c.reason);
}

#[test]
fn a_chain_moved_by_one_mimicked_joint_ends_at_its_last_link() {
    // j1 drives j2..j4 (each mimics the one before): j1 would be a
    // gripper's joint, but nothing else moves, so the chain is the arm.
    let mimic = |m: &str| format!("<mimic joint=\"{m}\" multiplier=\"2\"/>");
    let text = format!(
        "<robot name=\"r\"><link name=\"l0\"/>{}{}{}{}</robot>",
        joint("j1", "revolute", "l0", "l1", ""),
        joint("j2", "revolute", "l1", "l2", &mimic("j1")),
        joint("j3", "revolute", "l2", "l3", &mimic("j2")),
        joint("j4", "revolute", "l3", "l4", &mimic("j3")),
    );
    let m = model(&text);
    let c = choose(&m);
    assert_eq!(chosen(&m), "l4");
    assert!(!c.reason.contains("no independent"), "{}", c.reason);
    assert!(c.reason.contains("mimic"), "{}", c.reason);
}

#[test]
fn a_robot_that_does_not_move_gets_its_last_link() {
    let text = format!(
        "<robot name=\"r\"><link name=\"a\"/>{}</robot>",
        joint("f", "fixed", "a", "b", "")
    );
    let m = model(&text);
    let c = choose(&m);
    assert_eq!((chosen(&m), c.arm_joints, c.last_joint), ("b", 0, None));
}

#[test]
fn serial_dh_robots_keep_their_last_frame() {
    for (name, _) in fkin::robots::ALL {
        let m = fkin::robots::by_name(name).expect("robot");
        let c = choose(&m);
        assert_eq!(c.arm_joints, m.nq(), "{name}");
        let f = &m.frames()[c.frame.0];
        let last = m
            .frames()
            .iter()
            .rposition(|f| f.kind == fkin::model::FrameKind::Tool)
            .or_else(|| {
                m.frames()
                    .iter()
                    .rposition(|f| f.kind == fkin::model::FrameKind::Link)
            })
            .expect("frames");
        assert_eq!(c.frame.0, last, "{name}: {}", f.name);
    }
}

/// example-robot-data's robots folder: `FKIN_EXAMPLE_ROBOT_DATA`, else the
/// virtualenv that scripts/conformance creates.
fn example_robot_data() -> PathBuf {
    if let Some(p) = std::env::var_os("FKIN_EXAMPLE_ROBOT_DATA") {
        return PathBuf::from(p);
    }
    let home = std::env::var_os("HOME")
        .map(PathBuf::from)
        .unwrap_or_default();
    let lib = home.join(".cache/fkin-conformance/venv/lib");
    let py = std::fs::read_dir(&lib)
        .ok()
        .and_then(|mut d| d.next())
        .and_then(|e| e.ok())
        .map(|e| e.path())
        .unwrap_or(lib);
    py.join("site-packages/cmeel.prefix/share/example-robot-data/robots")
}

#[test]
#[ignore = "needs example-robot-data (PyPI); scripts/conformance runs it"]
fn example_robot_data_arms_end_at_their_tool() {
    let robots = example_robot_data();
    assert!(
        robots.is_dir(),
        "no example-robot-data at {}",
        robots.display()
    );
    let cases = [
        ("ur_description/urdf/ur5_robot.urdf", "tool0", 6),
        ("ur_description/urdf/ur10_robot.urdf", "tool0", 6),
        ("panda_description/urdf/panda.urdf", "panda_hand_tcp", 7),
        (
            "talos_data/robots/talos_full_v2.urdf",
            "gripper_left_base_link",
            9,
        ),
        ("solo_description/robots/solo.urdf", "FL_FOOT", 2),
        // Fingers of seven joints each (no mimic joints): the hand.
        (
            "tiago_description/robots/tiago.urdf",
            "hand_grasping_frame",
            8,
        ),
        (
            "kinova_description/robots/kinova.urdf",
            "j2s6s200_end_effector",
            6,
        ),
    ];
    let mut failures = Vec::new();
    for (path, want, joints) in cases {
        let file = robots.join(path);
        let text =
            std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let m = model(&text);
        let c = choose(&m);
        let got = &m.frames()[c.frame.0].name;
        eprintln!("{path}: {got} ({}) — {}", c.arm_joints, c.reason);
        if got != want || c.arm_joints != joints {
            failures.push(format!(
                "{path}: {got} with {} joints, expected {want} with {joints}",
                c.arm_joints
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "needs example-robot-data (PyPI); scripts/conformance runs it"]
fn example_robot_data_ur5_equals_the_built_in_ur5_from_its_base_frame() {
    // The built-in UR5 is Universal Robots' DH table, whose base is the
    // controller's base frame: in ROS's ur_description that is the frame
    // `base`, base_link turned by 180° about z. From `base` to `tool0` the
    // two descriptions agree.
    let file = example_robot_data().join("ur_description/urdf/ur5_robot.urdf");
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let urdf = model(&text);
    let dh = fkin::robots::by_name("ur5").unwrap();
    let (base, tool) = (
        urdf.frame_id("base").unwrap(),
        urdf.frame_id("tool0").unwrap(),
    );
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..50 {
        let q: Vec<f64> = (0..6)
            .map(|_| {
                rng ^= rng << 13;
                rng ^= rng >> 7;
                rng ^= rng << 17;
                (rng >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
            })
            .collect();
        let b = fkin::model::frame_pose(&urdf, &q, base).unwrap();
        let t = fkin::model::frame_pose(&urdf, &q, tool).unwrap();
        let rel = b.inverse() * t;
        let want = fkin::model::frame_pose(&dh, &q, dh.end_effector()).unwrap();
        let (a, w) = (rel.to_matrix(), want.to_matrix());
        for r in 0..3 {
            for c in 0..4 {
                assert!((a[r][c] - w[r][c]).abs() < 1e-9, "q {q:?}: {a:?} vs {w:?}");
            }
        }
        // From base_link instead, x and y are negated: the 180° turn.
        let from_link = t.to_matrix();
        assert!(
            (from_link[0][3] + w[0][3]).abs() < 1e-9 && (from_link[1][3] + w[1][3]).abs() < 1e-9
        );
    }
}

#[test]
fn a_dh_table_or_product_of_exponentials_ends_at_its_last_row_whatever_its_name() {
    use fkin::dh::{Convention, DhRow, DhTable};
    // A table's last row named like a gripper's joint is still the arm's:
    // the table was written for the frame after it (a URDF's
    // `LeftGripperYaw` converted to a table kept its tip, and lost it again
    // when the table was read back).
    let mut rows: Vec<DhRow> = (0..5)
        .map(|_| DhRow::revolute(0.1, 0.0, 0.0, 0.0))
        .collect();
    rows[4].name = "finger_roll".into();
    let table = DhTable::new("g5", Convention::Standard, rows);
    let m = table.to_model().unwrap();
    assert!(m.ends_at_last_frame());
    let c = choose(&m);
    assert_eq!((chosen(&m), c.arm_joints), ("link5", 5), "{}", c.reason);
    let tip = fkin::model::frame_pose(&m, &[0.0; 5], m.end_effector()).unwrap();
    assert!((tip.translation[0] - 0.5).abs() < 1e-15);
    // Its product of exponentials too.
    let poe = fkin::poe::PoeChain::from_model(&m, m.end_effector()).unwrap();
    let back = fkin::convert::poe_to_model(&poe).unwrap();
    assert_eq!((chosen(&back), choose(&back).arm_joints), ("tool", 5));
    // A URDF with that chain still takes the named joint for a gripper's.
    let (a, last) = arm("", "base", 4);
    let text = format!(
        "<robot name=\"u\"><link name=\"base\"/>{a}{}</robot>",
        joint("finger_roll", "revolute", &last, "tip", "")
    );
    let u = model(&text);
    assert_eq!((chosen(&u), choose(&u).arm_joints), ("link4", 4));
    assert!(!u.ends_at_last_frame());
}
