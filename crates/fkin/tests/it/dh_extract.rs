//! Model → DH extraction: FK of the extracted table equals FK of the model.

#![allow(clippy::unwrap_used)]

use fkin::dh::Convention;
use fkin::dh_extract::{extract_dh, DhExtraction, DhWarning, ExtractError, ExtractOptions};
use fkin::math::Transform;
use fkin::model::{JointSpec, JointType, MimicSpec, Model, ModelBuilder};

const CONVENTIONS: [Convention; 2] = [Convention::Standard, Convention::Modified];

fn extract(model: &Model, base: &str, tip: &str, c: Convention) -> fkin::dh_extract::DhExtraction {
    let b = model.frame_id(base).ok_or(base).unwrap();
    let t = model.frame_id(tip).ok_or(tip).unwrap();
    extract_dh(model, b, t, c, &ExtractOptions::default()).unwrap()
}

#[test]
fn builtin_dh_to_model_to_dh_reproduces_fk() {
    for (name, _) in fkin::robots::ALL {
        let model = fkin::robots::by_name(name).unwrap();
        let tip = &model.frames()[model.end_effector().0].name.clone();
        for c in CONVENTIONS {
            let x = extract(&model, "link0", tip, c);
            assert!(
                x.residual < 1e-9,
                "{name} {c:?}: residual {:e}\n{}",
                x.residual,
                x.table
            );
            assert_eq!(x.table.rows.len(), model.nq());
            // The table survives its file format.
            #[cfg(feature = "toml-files")]
            {
                let back = fkin::dh::DhTable::from_toml(&x.table.to_toml(), "x").unwrap();
                let q = fkin::random::configurations(&model, 1, 3).remove(0);
                let (a, b) = (
                    x.table.forward_kinematics(&q).unwrap(),
                    back.forward_kinematics(&q).unwrap(),
                );
                assert!(a.last().unwrap().max_abs_diff(b.last().unwrap()) < 1e-12);
            }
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
            for (what, a, b) in [
                ("a", r.a, s.a),
                ("alpha", r.alpha, s.alpha),
                ("d", r.d, s.d),
                ("theta", r.theta, s.theta),
            ] {
                assert!(
                    (a - b).abs() < 1e-12,
                    "{name} row {}: {what} {a} vs {b}",
                    i + 1
                );
            }
        }
        assert!(
            x.table.base.is_identity(),
            "{name}: base {:?}",
            x.table.base
        );
        assert!(x.table.tool.is_none(), "{name}: tool {:?}", x.table.tool);
    }
}

fn rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
    Transform::from_xyz_rpy(xyz, rpy)
}

fn rev(name: &str, axis: [f64; 3], origin: Transform) -> JointSpec {
    JointSpec::new(name, JointType::Revolute { axis }, origin)
}

/// A serial model from (joint, child link) pairs, plus an optional tool.
fn chain(name: &str, joints: Vec<JointSpec>, tool: Option<Transform>) -> Model {
    let mut b = ModelBuilder::new(name, "base");
    let mut parent = b.root();
    for (i, j) in joints.into_iter().enumerate() {
        parent = b.add_body(parent, j, format!("l{}", i + 1)).unwrap();
    }
    if let Some(t) = tool {
        b.add_frame("tool", parent, t).unwrap();
    }
    b.compile().unwrap()
}

/// The UR5 as its URDF writes it (ur_description, origins and axes verbatim,
/// including the 1.57079632679 for π/2).
#[allow(clippy::approx_constant)]
pub fn ur5_urdf_like() -> Model {
    let h = 1.57079632679;
    chain(
        "ur5-urdf",
        vec![
            rev(
                "shoulder_pan_joint",
                [0.0, 0.0, 1.0],
                rpy([0.0, 0.0, 0.089159], [0.0; 3]),
            ),
            rev(
                "shoulder_lift_joint",
                [0.0, 1.0, 0.0],
                rpy([0.0, 0.13585, 0.0], [0.0, h, 0.0]),
            ),
            rev(
                "elbow_joint",
                [0.0, 1.0, 0.0],
                rpy([0.0, -0.1197, 0.425], [0.0; 3]),
            ),
            rev(
                "wrist_1_joint",
                [0.0, 1.0, 0.0],
                rpy([0.0, 0.0, 0.39225], [0.0, h, 0.0]),
            ),
            rev(
                "wrist_2_joint",
                [0.0, 0.0, 1.0],
                rpy([0.0, 0.093, 0.0], [0.0; 3]),
            ),
            rev(
                "wrist_3_joint",
                [0.0, 1.0, 0.0],
                rpy([0.0, 0.0, 0.09465], [0.0; 3]),
            ),
        ],
        Some(rpy([0.0, 0.0823, 0.0], [0.0, 0.0, h])),
    )
}

/// The Panda as its URDF writes it (example-robot-data panda.urdf, with the flange).
fn panda_urdf_like() -> Model {
    let h = std::f64::consts::FRAC_PI_2;
    let z = [0.0, 0.0, 1.0];
    chain(
        "panda-urdf",
        vec![
            rev("panda_joint1", z, rpy([0.0, 0.0, 0.333], [0.0; 3])),
            rev("panda_joint2", z, rpy([0.0; 3], [-h, 0.0, 0.0])),
            rev("panda_joint3", z, rpy([0.0, -0.316, 0.0], [h, 0.0, 0.0])),
            rev("panda_joint4", z, rpy([0.0825, 0.0, 0.0], [h, 0.0, 0.0])),
            rev(
                "panda_joint5",
                z,
                rpy([-0.0825, 0.384, 0.0], [-h, 0.0, 0.0]),
            ),
            rev("panda_joint6", z, rpy([0.0; 3], [h, 0.0, 0.0])),
            rev("panda_joint7", z, rpy([0.088, 0.0, 0.0], [h, 0.0, 0.0])),
        ],
        Some(Transform::trans_z(0.107)),
    )
}

/// `B · A(q) · T = C(q)` for constant B, T, fitted at q = 0 with B given.
fn agree_up_to_base_tool(a: &Model, c: &fkin::dh::DhTable, base: Transform, what: &str) {
    let tip = a.end_effector();
    let q0 = a.neutral();
    let a0 = fkin::model::frame_pose(a, &q0, tip).unwrap();
    let c0 = *c.forward_kinematics(&q0).unwrap().last().unwrap();
    let tool = (base * a0).inverse() * c0;
    for q in fkin::random::configurations(a, 20, 5) {
        let lhs = base * fkin::model::frame_pose(a, &q, tip).unwrap() * tool;
        let rhs = *c.forward_kinematics(&q).unwrap().last().unwrap();
        assert!(
            lhs.max_abs_diff(&rhs) < 1e-9,
            "{what}: {:e}",
            lhs.max_abs_diff(&rhs)
        );
    }
}

#[test]
fn ur5_and_panda_urdf_like_models_match_their_dh_tables() {
    // UR's DH base frame is the URDF base_link turned by π about z (ur_description's
    // base_link-base_fixed_joint).
    agree_up_to_base_tool(
        &ur5_urdf_like(),
        &fkin::robots::ur5(),
        Transform::rot_z(std::f64::consts::PI),
        "ur5",
    );
    agree_up_to_base_tool(
        &panda_urdf_like(),
        &fkin::robots::panda(),
        Transform::IDENTITY,
        "panda",
    );
}

#[test]
fn ur5_and_panda_urdf_like_models_extract_to_exact_dh() {
    for (model, expect_std, expect_mdh) in [
        (ur5_urdf_like(), Some(fkin::robots::ur5()), None),
        (panda_urdf_like(), None, Some(fkin::robots::panda())),
    ] {
        for c in CONVENTIONS {
            let x = extract(&model, "base", "tool", c);
            assert!(
                x.residual < 1e-9,
                "{} {c:?}: {:e}\n{}",
                model.name(),
                x.residual,
                x.table
            );
            // The link geometry (|a|, |d| of the inner rows, |α|) is the published table's.
            let published = if c == Convention::Standard {
                &expect_std
            } else {
                &expect_mdh
            };
            if let Some(p) = published {
                println!("{}{}", x.table, p);
                for (i, (r, s)) in x.table.rows.iter().zip(&p.rows).enumerate() {
                    assert!(
                        (r.a.abs() - s.a.abs()).abs() < 1e-9,
                        "{} row {}: a {} vs {}",
                        model.name(),
                        i + 1,
                        r.a,
                        s.a
                    );
                    assert!(
                        (r.alpha.abs() - s.alpha.abs()).abs() < 1e-9,
                        "{} row {}: alpha",
                        model.name(),
                        i + 1
                    );
                }
            }
        }
    }
}

fn assert_exact(x: &DhExtraction, what: &str) {
    assert!(
        x.residual < 1e-9,
        "{what}: residual {:e}\n{}",
        x.residual,
        x.table
    );
}

#[test]
fn parallel_intersecting_coincident_prismatic_and_negative_axes() {
    let y = [0.0, 1.0, 0.0];
    let model = chain(
        "mixed",
        vec![
            // Negative axis, off the base origin.
            rev("a", [0.0, 0.0, -1.0], rpy([0.1, 0.2, 0.3], [0.2, 0.0, 0.0])),
            // Intersects a's axis.
            rev("b", y, rpy([0.0, 0.0, 0.15], [0.0; 3])),
            // Parallel to b, 0.4 away and shifted along the axis.
            rev("c", y, rpy([0.4, 0.05, 0.0], [0.0; 3])),
            // Coincident with c (same line, opposite direction).
            rev("d", [0.0, -1.0, 0.0], rpy([0.0, 0.2, 0.0], [0.0; 3])),
            // Prismatic, skew to d.
            JointSpec::new(
                "e",
                JointType::Prismatic {
                    axis: [0.0, 0.0, -1.0],
                },
                rpy([0.1, 0.0, 0.3], [0.0, 0.0, 0.4]),
            ),
            // Unaligned revolute.
            rev(
                "f",
                [0.3, -0.4, 0.866],
                rpy([0.0, 0.1, 0.2], [0.1, 0.2, 0.3]),
            ),
        ],
        Some(rpy([0.05, 0.0, 0.1], [0.3, -0.2, 0.1])),
    );
    for c in CONVENTIONS {
        let x = extract(&model, "base", "tool", c);
        assert_exact(&x, "mixed");
        println!("{}", x.table);
        let rows = &x.table.rows;
        match c {
            Convention::Standard => {
                // Row i holds a_i between L_i and L_{i+1}.
                assert!(rows[0].a.abs() < 1e-12, "a ⟂ b intersect: a1 = 0");
                assert!((rows[1].a.abs() - 0.4).abs() < 1e-12, "b ∥ c: a2 = 0.4");
                assert!(rows[1].d.abs() < 1e-12, "b ∥ c: normal through o1, d2 = 0");
                assert!(
                    rows[2].a.abs() < 1e-12 && rows[2].d.abs() < 1e-12,
                    "c, d coincide"
                );
                assert!(
                    (rows[2].alpha.abs() - std::f64::consts::PI).abs() < 1e-12,
                    "c, d opposite"
                );
            }
            Convention::Modified => {
                assert!(rows[1].a.abs() < 1e-12);
                assert!((rows[2].a.abs() - 0.4).abs() < 1e-12);
                assert!(rows[3].a.abs() < 1e-12);
            }
        }
        assert_eq!(x.table.joint_letters(), "RRRRPR");
    }
}

#[test]
fn branch_of_a_tree_between_two_links() {
    let mut b = ModelBuilder::new("tree", "base");
    let l1 = b
        .add_body(
            b.root(),
            rev("j1", [0.0, 0.0, 1.0], rpy([0.0, 0.0, 0.3], [0.0; 3])),
            "l1",
        )
        .unwrap();
    let l2 = b
        .add_body(
            l1,
            rev("j2", [0.0, 1.0, 0.0], rpy([0.1, 0.0, 0.2], [0.0; 3])),
            "l2",
        )
        .unwrap();
    // Branch A.
    let a3 = b
        .add_body(
            l2,
            rev("a3", [1.0, 0.0, 0.0], rpy([0.3, 0.0, 0.0], [0.0; 3])),
            "a3",
        )
        .unwrap();
    b.add_body(
        a3,
        rev("a4", [0.0, 0.0, 1.0], rpy([0.2, 0.1, 0.0], [0.0; 3])),
        "a4",
    )
    .unwrap();
    // Branch B, with a floating joint and a mimic that the chain avoids.
    let b3 = b
        .add_body(
            l2,
            rev("b3", [0.0, 1.0, 0.0], rpy([0.0, 0.3, 0.0], [0.0; 3])),
            "b3",
        )
        .unwrap();
    let mut m = rev("b4", [0.0, 0.0, 1.0], rpy([0.0, 0.0, 0.2], [0.0; 3]));
    m.mimic = Some(MimicSpec {
        master: "b3".into(),
        multiplier: 2.0,
        offset: 0.0,
    });
    b.add_body(b3, m, "b4").unwrap();
    b.add_body(
        l1,
        JointSpec::new("free", JointType::Floating, Transform::IDENTITY),
        "loose",
    )
    .unwrap();
    let model = b.compile().unwrap();
    for c in CONVENTIONS {
        let x = extract(&model, "l1", "a4", c);
        assert_exact(&x, "l1 → a4");
        assert_eq!(
            x.table
                .rows
                .iter()
                .map(|r| r.name.as_str())
                .collect::<Vec<_>>(),
            ["j2", "a3", "a4"]
        );
    }
    let (l1, a4, b4, b3) = (
        model.frame_id("l1").unwrap(),
        model.frame_id("a4").unwrap(),
        model.frame_id("b4").unwrap(),
        model.frame_id("b3").unwrap(),
    );
    let o = ExtractOptions::default();
    let e = extract_dh(&model, a4, l1, Convention::Standard, &o).unwrap_err();
    assert!(matches!(e, ExtractError::NotAncestor { .. }), "{e}");
    let e = extract_dh(&model, b3, a4, Convention::Standard, &o).unwrap_err();
    assert!(matches!(e, ExtractError::NotAncestor { .. }), "{e}");
    let e = extract_dh(&model, l1, b4, Convention::Standard, &o).unwrap_err();
    assert!(e.to_string().contains("mimics 'b3'"), "{e}");
    let loose = model.frame_id("loose").unwrap();
    let e = extract_dh(&model, l1, loose, Convention::Standard, &o).unwrap_err();
    assert!(e.to_string().contains("floating"), "{e}");
    let e = extract_dh(&model, l1, l1, Convention::Standard, &o).unwrap_err();
    assert!(matches!(e, ExtractError::EmptyChain { .. }), "{e}");
}

/// A point about calibration: tilting one of two parallel axes by
/// a tiny angle moves the common normal, and with it d, by distance/angle.
#[test]
fn tiny_tilt_of_a_parallel_pair_moves_d_by_orders_of_magnitude() {
    let make = |tilt: f64| {
        chain(
            "pair",
            vec![
                rev("j1", [0.0, 0.0, 1.0], Transform::IDENTITY),
                rev("j2", [0.0, 1.0, 0.0], rpy([0.0, 0.0, 0.1], [0.0; 3])),
                // Parallel to j2 (0.4 m along x) unless tilted about x... tilt in the xy plane.
                rev(
                    "j3",
                    [tilt.sin(), tilt.cos(), 0.0],
                    rpy([0.4, 0.0, 0.0], [0.0; 3]),
                ),
                rev("j4", [0.0, 0.0, 1.0], rpy([0.3, 0.0, 0.0], [0.0; 3])),
            ],
            None,
        )
    };
    let d_of = |tilt: f64| {
        let m = make(tilt);
        let x = extract(&m, "base", "l4", Convention::Standard);
        // Exact, or (when snapped) off by about the tilt times the lever.
        assert!(
            x.residual < 1e-9_f64.max(10.0 * tilt),
            "tilt {tilt}: {:e}",
            x.residual
        );
        (x.table.rows.clone(), x.warnings.clone())
    };
    let (straight, w0) = d_of(0.0);
    assert!(w0.is_empty(), "{w0:?}");
    assert!(straight[1].d.abs() < 1e-12, "parallel: d2 = 0");
    let tilt = 1e-5;
    let (tilted, w) = d_of(tilt);
    let jump = (tilted[1].d - straight[1].d).abs();
    println!(
        "tilt {tilt:e} rad moves d2 by {jump} m; warnings: {}",
        w.iter()
            .map(|w| w.to_string())
            .collect::<Vec<_>>()
            .join("; ")
    );
    assert!(jump > 1e4 * tilt, "d moved by {jump} only");
    assert!(
        w.iter()
            .any(|w| matches!(w, DhWarning::NearlyParallel { .. })),
        "{w:?}"
    );
    // Where the exact normal loses more digits than snapping costs, the pair
    // is snapped to parallel and reported.
    // Below the parallel tolerance (1e-10 rad) the pair is always snapped.
    let (rows, w) = d_of(1e-11);
    assert!(
        w.iter()
            .any(|w| matches!(w, DhWarning::SnappedParallel { .. })),
        "{w:?}"
    );
    assert!(rows[1].d.abs() < 1e-12);
    // Above it, whichever of exact and snapped reproduces the model better
    // (d_of checks the residual either way).
    for tilt in [1e-9, 1e-7, 1e-3] {
        let (rows, w) = d_of(tilt);
        println!("tilt {tilt:e}: d2 = {}, {w:?}", rows[1].d);
    }
}

/// Rounding-level differences between parallel axes (1e-16 rad, from joint
/// frames turned by π/2 in floating point) are not reported: snapped pairs
/// warn only above `QUIET_SNAP_ANGLE`.
#[test]
#[cfg(feature = "urdf")]
fn no_snapped_parallel_warning_for_rounding_noise() {
    use fkin::dh::Convention;
    let text = r#"<robot name="noise">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="1.5707963267948966 0.3 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0.1 0" rpy="-1.5707963267948966 0 0.7"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"#;
    let urdf = fkin::urdf::parse(text, "noise.urdf").unwrap();
    let model = urdf.model(&fkin::urdf::ModelOptions::default()).unwrap();
    let base = model.frame_id("base").unwrap();
    let tip = model.frame_id("l3").unwrap();
    for conv in [Convention::Standard, Convention::Modified] {
        let x = extract_dh(&model, base, tip, conv, &ExtractOptions::default()).unwrap();
        assert!(x.residual < 1e-9, "{conv:?}: residual {:e}", x.residual);
        assert!(x.warnings.is_empty(), "{conv:?}: {:?}", x.warnings);
    }
}
