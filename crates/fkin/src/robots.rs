//! Built-in robots, each from a published DH table.

use std::f64::consts::FRAC_PI_2 as HALF_PI;

use crate::dh::{Convention, DhRow, DhTable};
use crate::math::Transform;
use crate::model::Model;

/// The default robot.
pub const DEFAULT: &str = "puma560";

/// Every built-in robot: `(name, one-line description)`.
pub const ALL: &[(&str, &str)] = &[
    (
        "puma560",
        "Puma 560, modified DH from Craig, Introduction to Robotics, ch. 3; the default",
    ),
    (
        "puma560-sdh",
        "Puma 560, standard DH as in Robotics Toolbox's DH.Puma560 (0.672 m base)",
    ),
    (
        "planar2",
        "two-link planar arm, l1 = 1 m, l2 = 0.5 m, standard DH",
    ),
    (
        "stanford",
        "Stanford arm (RRPRRR, prismatic third joint), standard DH",
    ),
    (
        "ur5",
        "Universal Robots UR5, standard DH from Universal Robots; its base is ur_description's `base`, base_link turned 180° about z",
    ),
    (
        "panda",
        "Franka Emika Panda, modified DH from Franka, with the 0.107 m flange",
    ),
];

fn deg(v: f64) -> f64 {
    v.to_radians()
}

/// Puma 560 in Craig's modified DH, the table of Craig's *Introduction to
/// Robotics* (ch. 3), rows
/// `(α_{i−1}, a_{i−1}, d_i)` = (0, 0, 0), (−90°, 0, 0), (0, 0.4318, 0.1491),
/// (−90°, 0.0203, 0.4331), (90°, 0, 0), (−90°, 0, 0). Craig's table gives
/// no joint limits, so none are
/// set (sampling takes ±180°); `puma560-sdh` carries Robotics Toolbox's.
pub fn puma560() -> DhTable {
    let rows = vec![
        DhRow::revolute(0.0, 0.0, 0.0, 0.0),
        DhRow::revolute(0.0, -HALF_PI, 0.0, 0.0),
        DhRow::revolute(0.4318, 0.0, 0.1491, 0.0),
        DhRow::revolute(0.0203, -HALF_PI, 0.4331, 0.0),
        DhRow::revolute(0.0, HALF_PI, 0.0, 0.0),
        DhRow::revolute(0.0, -HALF_PI, 0.0, 0.0),
    ];
    DhTable::new("puma560", Convention::Modified, rows)
}

/// Puma 560 in standard DH as in Robotics Toolbox's `models.DH.Puma560`
/// (Corke): d = (0.67183, 0, 0.15005, 0.4318, 0, 0), a = (0, 0.4318, 0.0203,
/// 0, 0, 0), α = (90°, 0, −90°, 90°, −90°, 0). Its base is 0.672 m above
/// Craig's, and its arm is mirrored. Limits: the toolbox's `qlim`
/// (±160°, −45…225°, −225…45°, −110…170°, ±100°, ±266°).
pub fn puma560_sdh() -> DhTable {
    let rows = vec![
        DhRow::revolute(0.0, HALF_PI, 0.67183, 0.0).limits(deg(-160.0), deg(160.0)),
        DhRow::revolute(0.4318, 0.0, 0.0, 0.0).limits(deg(-45.0), deg(225.0)),
        DhRow::revolute(0.0203, -HALF_PI, 0.15005, 0.0).limits(deg(-225.0), deg(45.0)),
        DhRow::revolute(0.0, HALF_PI, 0.4318, 0.0).limits(deg(-110.0), deg(170.0)),
        DhRow::revolute(0.0, -HALF_PI, 0.0, 0.0).limits(deg(-100.0), deg(100.0)),
        DhRow::revolute(0.0, 0.0, 0.0, 0.0).limits(deg(-266.0), deg(266.0)),
    ];
    DhTable::new("puma560-sdh", Convention::Standard, rows)
}

/// The textbook two-link planar arm (e.g. Spong, *Robot Modeling and
/// Control*, ex. 3.1) with l1 = 1 m and l2 = 0.5 m; both joints ±180°.
pub fn planar2() -> DhTable {
    let rows = vec![
        DhRow::revolute(1.0, 0.0, 0.0, 0.0).limits(-std::f64::consts::PI, std::f64::consts::PI),
        DhRow::revolute(0.5, 0.0, 0.0, 0.0).limits(-std::f64::consts::PI, std::f64::consts::PI),
    ];
    DhTable::new("planar2", Convention::Standard, rows)
}

/// The Stanford arm (Scheinman), standard DH as in Robotics Toolbox's
/// `models.DH.Stanford` (after Paul, 1981): d1 = 0.412, d2 = 0.154, joint 3
/// prismatic with θ3 = −90°, a3 = 0.0203 and a stroke of 12–50 inches.
pub fn stanford() -> DhTable {
    let rows = vec![
        DhRow::revolute(0.0, -HALF_PI, 0.412, 0.0).limits(deg(-170.0), deg(170.0)),
        DhRow::revolute(0.0, HALF_PI, 0.154, 0.0).limits(deg(-170.0), deg(170.0)),
        DhRow::prismatic(0.0203, 0.0, 0.0, -HALF_PI).limits(12.0 * 0.0254, 50.0 * 0.0254),
        DhRow::revolute(0.0, -HALF_PI, 0.0, 0.0).limits(deg(-170.0), deg(170.0)),
        DhRow::revolute(0.0, HALF_PI, 0.0, 0.0).limits(deg(-90.0), deg(90.0)),
        DhRow::revolute(0.0, 0.0, 0.0, 0.0).limits(deg(-170.0), deg(170.0)),
    ];
    DhTable::new("stanford", Convention::Standard, rows)
}

/// Universal Robots UR5, standard DH as published by Universal Robots
/// ("DH parameters for calculations of kinematics and dynamics"):
/// d = (0.089159, 0, 0, 0.10915, 0.09465, 0.0823), a = (0, −0.425, −0.39225,
/// 0, 0, 0), α = (90°, 0, 0, 90°, −90°, 0); every joint ±360°.
///
/// Its base frame is the controller's: in ROS's `ur_description` URDFs
/// that is the frame `base`, which is `base_link` turned by 180° about z,
/// so poses from `base_link` have x and y negated.
pub fn ur5() -> DhTable {
    let l = 2.0 * std::f64::consts::PI;
    let rows = vec![
        DhRow::revolute(0.0, HALF_PI, 0.089159, 0.0).limits(-l, l),
        DhRow::revolute(-0.425, 0.0, 0.0, 0.0).limits(-l, l),
        DhRow::revolute(-0.39225, 0.0, 0.0, 0.0).limits(-l, l),
        DhRow::revolute(0.0, HALF_PI, 0.10915, 0.0).limits(-l, l),
        DhRow::revolute(0.0, -HALF_PI, 0.09465, 0.0).limits(-l, l),
        DhRow::revolute(0.0, 0.0, 0.0823, 0.0).limits(-l, l),
    ];
    DhTable::new("ur5", Convention::Standard, rows)
}

/// Franka Emika Panda, Craig's modified DH as published by Franka
/// ("Robot and interface specifications"), rows `(a_{i−1}, d_i, α_{i−1})`:
/// (0, 0.333, 0), (0, 0, −90°), (0, 0.316, 90°), (0.0825, 0, 90°),
/// (−0.0825, 0.384, −90°), (0, 0, 90°), (0.088, 0, 90°), and the flange
/// d = 0.107 as the tool; Franka's joint limits.
pub fn panda() -> DhTable {
    let rows = vec![
        DhRow::revolute(0.0, 0.0, 0.333, 0.0).limits(-2.8973, 2.8973),
        DhRow::revolute(0.0, -HALF_PI, 0.0, 0.0).limits(-1.7628, 1.7628),
        DhRow::revolute(0.0, HALF_PI, 0.316, 0.0).limits(-2.8973, 2.8973),
        DhRow::revolute(0.0825, HALF_PI, 0.0, 0.0).limits(-3.0718, -0.0698),
        DhRow::revolute(-0.0825, -HALF_PI, 0.384, 0.0).limits(-2.8973, 2.8973),
        DhRow::revolute(0.0, HALF_PI, 0.0, 0.0).limits(-0.0175, 3.7525),
        DhRow::revolute(0.088, HALF_PI, 0.0, 0.0).limits(-2.8973, 2.8973),
    ];
    let mut t = DhTable::new("panda", Convention::Modified, rows);
    t.tool = Some(Transform::trans_z(0.107));
    t
}

/// The DH table of a built-in robot.
pub fn dh(name: &str) -> Option<DhTable> {
    Some(match name {
        "puma560" => puma560(),
        "puma560-sdh" => puma560_sdh(),
        "planar2" => planar2(),
        "stanford" => stanford(),
        "ur5" => ur5(),
        "panda" => panda(),
        _ => return None,
    })
}

/// The compiled model of a built-in robot.
pub fn by_name(name: &str) -> Option<Model> {
    dh(name).and_then(|t| t.to_model().ok())
}
