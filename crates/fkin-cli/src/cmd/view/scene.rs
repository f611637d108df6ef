//! What the page draws, as JSON: the joint variables with their slider
//! ranges, the frames, and the visuals, each placed in the frame of the
//! model joint it rides on (so one FK result places everything).
//!
//! URDF robots get their `<visual>` shapes and meshes; DH and POE robots a
//! skeleton: a cylinder along each joint's axis and a rod from each joint to
//! the next joint, link frame or tool frame.

use fkin::math::{self, Rotation, Transform, Vec3};
use fkin::model::{FrameKind, JointType, Motion, VariableKind};
use fkin::urdf::{Document, Geometry};
use fkin::{Data, Model};
use serde_json::{json, Value};

use super::meshes::Meshes;

/// The page's view of the model.
pub struct Scene {
    /// `GET /api/model`.
    pub json: Value,
    /// Indices into `model.frames()` of the frames the page shows, in order.
    pub frames: Vec<usize>,
    /// Things the user should know (missing meshes, unsupported formats).
    pub warnings: Vec<String>,
}

/// A row-major 4×4 matrix as 16 numbers.
pub fn flat(t: &Transform) -> Vec<f64> {
    t.to_matrix().iter().flatten().copied().collect()
}

/// The rotation that takes +z onto the unit vector `d`.
fn z_onto(d: Vec3) -> Rotation {
    let c = d[2].clamp(-1.0, 1.0);
    match math::normalize(math::cross([0.0, 0.0, 1.0], d)) {
        Some(axis) if (1.0 - c.abs()) > 1e-12 => Rotation::from_axis_angle(axis, c.acos()),
        _ if c < 0.0 => Rotation::rot_x(std::f64::consts::PI),
        _ => Rotation::IDENTITY,
    }
}

/// The axis of a joint's motion in its motion frame, for one-axis joints.
fn motion_axis(j: &fkin::model::Joint) -> Option<Vec3> {
    match j.motion {
        Motion::RevoluteX | Motion::PrismaticX => Some([1.0, 0.0, 0.0]),
        Motion::RevoluteY | Motion::PrismaticY => Some([0.0, 1.0, 0.0]),
        Motion::RevoluteZ | Motion::PrismaticZ => Some([0.0, 0.0, 1.0]),
        Motion::Revolute(a) | Motion::Prismatic(a) | Motion::Helical(a, _) => Some(a),
        _ => None,
    }
}

fn kind_name(k: VariableKind) -> &'static str {
    match k {
        VariableKind::Angle => "angle",
        VariableKind::Length => "length",
        VariableKind::Quaternion => "quaternion",
        _ => "other",
    }
}

fn finite_or_null(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// Builds the scene of `model` (with its URDF document, when it has one).
pub fn build(
    name: &str,
    source: &str,
    model: &Model,
    initial: &[f64],
    urdf: Option<&Document>,
    meshes: &mut Meshes,
) -> Scene {
    let mut warnings = Vec::new();
    let frames: Vec<usize> = model
        .frames()
        .iter()
        .enumerate()
        .filter(|(_, f)| matches!(f.kind, FrameKind::Link | FrameKind::Tool))
        .map(|(i, _)| i)
        .collect();

    // The robot's size at the configuration it is shown in first sets the
    // skeleton's and the frame axes' proportions.
    let mut data = Data::new(model);
    let size = match fkin::forward_kinematics_frames(model, &mut data, initial) {
        Ok(()) => data
            .world_from_frame()
            .iter()
            .chain(data.world_from_joint())
            .map(|t| math::norm(t.translation))
            .fold(0.0f64, f64::max),
        Err(_) => 0.0,
    }
    .max(0.1);

    let variables: Vec<Value> = model
        .variables()
        .iter()
        .map(|v| {
            let joint = &model.joints()[v.joint.0];
            json!({
                "name": v.name,
                "joint": joint.name,
                "kind": kind_name(v.kind),
                "type": joint.joint_type.urdf_name(),
                "lower": finite_or_null(v.lower),
                "upper": finite_or_null(v.upper),
            })
        })
        .collect();
    let joints: Vec<Value> = model
        .joints()
        .iter()
        .map(|j| {
            let mimic = j.mimic.map(|(m, k, o)| {
                json!({"master": model.joints()[m.0].name, "multiplier": k, "offset": o})
            });
            json!({
                "name": j.name,
                "parent": j.parent.0,
                "type": j.joint_type.urdf_name(),
                "mimic": mimic,
            })
        })
        .collect();
    let frame_list: Vec<Value> = frames
        .iter()
        .map(|&i| {
            let f = &model.frames()[i];
            json!({
                "name": f.name,
                "kind": if f.kind == FrameKind::Tool { "tool" } else { "link" },
                "joint": f.joint.0,
            })
        })
        .collect();

    let visuals = match urdf {
        Some(doc) => urdf_visuals(model, doc, meshes, &mut warnings),
        None => skeleton(model, size),
    };
    let end = model.end_effector();
    let json = json!({
        "robot": name,
        "source": source,
        "size": size,
        "variables": variables,
        // Where the page starts and what its reset returns to: `fkin pose`'s
        // configuration without --q (MuJoCo's qpos0 for MJCF).
        "neutral": initial,
        "joints": joints,
        "frames": frame_list,
        "end_effector": model.frames()[end.0].name,
        "visuals": visuals,
        "skeleton": urdf.is_none(),
        "warnings": warnings,
    });
    Scene {
        json,
        frames,
        warnings,
    }
}

/// The `<visual>`s of every link, placed in the frame of the link's joint.
fn urdf_visuals(
    model: &Model,
    doc: &Document,
    meshes: &mut Meshes,
    warnings: &mut Vec<String>,
) -> Vec<Value> {
    let mut out = Vec::new();
    for link in &doc.links {
        let Some(fid) = model.frame_id_of_kind(&link.name, FrameKind::Link) else {
            continue;
        };
        let frame = &model.frames()[fid.0];
        for v in &link.visuals {
            let geometry = match &v.geometry {
                Geometry::Box { size } => json!({"type": "box", "size": size}),
                Geometry::Cylinder { radius, length } => {
                    json!({"type": "cylinder", "radius": radius, "length": length})
                }
                Geometry::Sphere { radius } => json!({"type": "sphere", "radius": radius}),
                Geometry::Mesh {
                    filename, scale, ..
                } => match meshes.add(filename) {
                    Ok(url) => json!({
                        "type": "mesh",
                        "url": url,
                        "format": url.rsplit('.').next().unwrap_or(""),
                        "scale": scale.unwrap_or([1.0; 3]),
                        "uri": filename,
                    }),
                    Err(why) => {
                        if !warnings.contains(&why) {
                            warnings.push(why);
                        }
                        continue;
                    }
                },
            };
            // A visual names a robot-level material or defines its own.
            let color = v.material.as_ref().and_then(|m| {
                m.color.or_else(|| {
                    doc.materials
                        .iter()
                        .find(|d| d.name == m.name)
                        .and_then(|d| d.color)
                })
            });
            let pose = frame.placement * v.origin.to_transform();
            out.push(json!({
                "joint": frame.joint.0,
                "link": link.name,
                "origin": flat(&pose),
                "geometry": geometry,
                "color": color,
            }));
        }
    }
    out
}

/// Joint cylinders and link rods for a model without visuals.
fn skeleton(model: &Model, size: f64) -> Vec<Value> {
    let joint_r = 0.03 * size;
    let joint_l = 0.1 * size;
    let rod_r = 0.012 * size;
    let mut out = Vec::new();
    let motion_origin = |j: usize| -> Vec3 {
        if j == 0 {
            [0.0; 3]
        } else {
            model.joints()[j].post.inverse().translation
        }
    };
    let rod = |joint: usize, a: Vec3, b: Vec3, name: &str, out: &mut Vec<Value>| {
        let d = math::sub(b, a);
        let len = math::norm(d);
        if len < 1e-9 {
            return;
        }
        let mid = math::scale(math::add(a, b), 0.5);
        let pose = Transform::new(z_onto(math::scale(d, 1.0 / len)), mid);
        out.push(json!({
            "joint": joint,
            "link": name,
            "origin": flat(&pose),
            "geometry": {"type": "cylinder", "radius": rod_r, "length": len},
            "color": [0.62, 0.64, 0.68, 1.0],
        }));
    };
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        // The rod from the parent joint's axis point to this joint's.
        rod(
            j.parent.0,
            motion_origin(j.parent.0),
            j.placement.translation,
            &j.name,
            &mut out,
        );
        let Some(axis) = motion_axis(j) else {
            continue;
        };
        let Some(axis) = math::normalize(axis) else {
            continue;
        };
        let prismatic = matches!(j.joint_type, JointType::Prismatic { .. });
        let pose = j.post.inverse() * Transform::from_rotation(z_onto(axis));
        let geometry = if prismatic {
            json!({"type": "box", "size": [1.6 * joint_r, 1.6 * joint_r, joint_l]})
        } else {
            json!({"type": "cylinder", "radius": joint_r, "length": joint_l})
        };
        let color = if prismatic {
            [0.25, 0.55, 0.9, 1.0]
        } else {
            [0.95, 0.55, 0.15, 1.0]
        };
        out.push(json!({
            "joint": i,
            "link": j.name,
            "origin": flat(&pose),
            "geometry": geometry,
            "color": color,
        }));
    }
    // Rods out to frames placed off their joint's axis point (tool frames, link offsets).
    for f in model.frames() {
        if matches!(f.kind, FrameKind::Link | FrameKind::Tool) {
            let j = f.joint.0;
            rod(
                j,
                motion_origin(j),
                f.placement.translation,
                &f.name,
                &mut out,
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_onto_takes_z_to_the_direction() {
        for d in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [0.0, -0.6, 0.8],
        ] {
            let r = z_onto(d);
            let z = r.apply([0.0, 0.0, 1.0]);
            for k in 0..3 {
                assert!((z[k] - d[k]).abs() < 1e-12, "{d:?} -> {z:?}");
            }
            assert!(r.orthonormality_error() < 1e-12);
        }
    }

    #[test]
    fn skeleton_rods_end_on_the_next_joint_axis_for_every_dh_robot() {
        // The rod into joint j, placed by its parent's frame, must end where
        // FK puts joint j's axis point, at a random configuration.
        for (name, _) in fkin::robots::ALL {
            let model = fkin::robots::by_name(name).unwrap();
            let mut data = Data::new(&model);
            let q: Vec<f64> = (0..model.nq()).map(|i| 0.3 + 0.17 * i as f64).collect();
            fkin::forward_kinematics(&model, &mut data, &q).unwrap();
            for (i, j) in model.joints().iter().enumerate().skip(1) {
                let end =
                    data.world_from_joint()[j.parent.0].transform_point(j.placement.translation);
                let axis_point = (data.world_from_joint()[i] * j.post.inverse()).translation;
                // Revolute motion keeps the axis point; prismatic motion moves it along the axis.
                if matches!(j.joint_type, JointType::Prismatic { .. }) {
                    continue;
                }
                for k in 0..3 {
                    assert!((end[k] - axis_point[k]).abs() < 1e-9, "{name} joint {i}");
                }
            }
        }
    }
}
