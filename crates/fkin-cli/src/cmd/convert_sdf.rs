//! What `fkin convert FILE.sdf --to urdf` cannot carry over: URDF is one
//! tree of one-valued (or planar, floating) joints.

use crate::CliError;

/// Fails with the list of what URDF cannot hold (loop closures, screw and
/// ball joints); prints a note for what it holds only differently (universal
/// and revolute2 joints as two revolute joints, links fixed to the world by
/// generated joints, SDFormat frames as links on fixed joints).
pub fn check_urdf_can_hold(sdf: &fkin::sdf::Sdf) -> Result<(), CliError> {
    let mut cannot = Vec::new();
    for c in &sdf.closures {
        cannot.push(format!(
            "joint '{}' ({}, {} → {}, {}) closes a kinematic loop: a URDF is a tree",
            c.joint, c.kind, c.parent, c.child, c.location
        ));
    }
    for (kind, why) in [
        ("screw", "URDF has no screw (helical) joint"),
        ("ball", "URDF has no ball (spherical) joint"),
    ] {
        let joints: Vec<&str> = sdf
            .tree
            .iter()
            .filter_map(|t| t.joint.as_ref())
            .filter(|j| j.1 == kind)
            .map(|j| j.0.as_str())
            .collect();
        if !joints.is_empty() {
            cannot.push(format!(
                "{kind} joint{} {}: {why}",
                if joints.len() == 1 { "" } else { "s" },
                joints.join(", ")
            ));
        }
    }
    if !cannot.is_empty() {
        return Err(CliError(format!(
            "{}: URDF cannot hold:\n  {}\n(fkin reads the model with these; only URDF cannot write them)",
            sdf.files[0],
            cannot.join("\n  ")
        )));
    }
    let mut notes = Vec::new();
    for t in &sdf.tree {
        if let Some((j, k)) = &t.joint {
            if *k == "universal" || *k == "revolute2" {
                notes.push(format!(
                    "{k} joint '{j}' is written as two revolute joints, '{j}' and '{j}::axis2', through a link '{j}::intermediate'"
                ));
            }
        }
    }
    let generated: Vec<&str> = sdf
        .tree
        .iter()
        .filter_map(|t| t.joint.as_ref())
        .filter(|j| j.1 == "fixed (generated)")
        .map(|j| j.0.as_str())
        .collect();
    if !generated.is_empty() {
        notes.push(format!(
            "links without a parent joint are fixed to a root link 'world' by {}",
            generated.join(", ")
        ));
    }
    for n in notes {
        warnln!("fkin: note: {n}");
    }
    Ok(())
}
