//! MJCF in the CLI: loading for every robot command (`--mjcf`), `fkin check`
//! on an MJCF file (the body tree with its joints, q in MuJoCo's qpos
//! order, loop closures, couplings, tendons, mocap bodies), and the list of
//! what `fkin convert --to urdf` cannot carry over.

use std::io::Write;
use std::path::Path;

use fkin::mjcf::{Mjcf, Options};
use serde_json::json;

use crate::format::printable;
use crate::source::Robot;
use crate::{CliError, CliResult};

/// Whether the file's top element is `<mujoco>` (MJCF rather than URDF).
pub fn is_mjcf(path: &Path) -> bool {
    let head = crate::source::head(path, 8192);
    let text = String::from_utf8_lossy(&head);
    let mut rest: &str = &text;
    // Skip the declaration, comments and processing instructions.
    loop {
        rest = rest.trim_start_matches('\u{feff}').trim_start();
        if let Some(r) = rest.strip_prefix("<!--") {
            match r.find("-->") {
                Some(e) => rest = &r[e + 3..],
                None => return false,
            }
        } else if let Some(r) = rest.strip_prefix("<?") {
            match r.find("?>") {
                Some(e) => rest = &r[e + 2..],
                None => return false,
            }
        } else {
            break;
        }
    }
    rest.strip_prefix("<mujoco")
        .is_some_and(|r| r.starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/'))
}

/// MuJoCo's `qpos0`: `ref` of hinges and slides, identity balls, free
/// joints at their body's file pose.
pub fn qpos0(m: &Mjcf) -> Vec<f64> {
    let q: Vec<f64> = m.joints.iter().flat_map(|j| j.qpos0.clone()).collect();
    if q.len() == m.model.nq() {
        q
    } else {
        m.model.neutral()
    }
}

/// What the tree does not enforce, in one sentence (empty when nothing).
fn unenforced(m: &Mjcf) -> String {
    let mut parts = Vec::new();
    let count =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    if !m.closures.is_empty() {
        parts.push(count(
            m.closures.len(),
            "loop closure (connect/weld)",
            "loop closures (connect/weld)",
        ));
    }
    if !m.couplings.is_empty() {
        parts.push(count(
            m.couplings.len(),
            "joint coupling",
            "joint couplings",
        ));
    }
    if !m.tendons.is_empty() {
        parts.push(count(m.tendons.len(), "tendon", "tendons"));
    }
    if !m.mocap.is_empty() {
        parts.push(count(
            m.mocap.len(),
            "mocap body (fixed at its file pose)",
            "mocap bodies (fixed at their file poses)",
        ));
    }
    parts.join(", ")
}

/// Loads `--mjcf FILE`; says on stderr what the tree does not enforce.
pub fn load(path: &Path) -> Result<Robot, CliError> {
    load_with(path, true)
}

/// [`load`]; with `note`, the note on what is not enforced (`fkin check`
/// lists it itself).
fn load_with(path: &Path, note: bool) -> Result<Robot, CliError> {
    crate::source::check_readable(path, "MJCF file")?;
    let m = if crate::source::is_stream(path) {
        let text = crate::source::read_text(path, "MJCF file")?;
        fkin::mjcf::parse(&text, &path.display().to_string(), &Options::default())
    } else {
        fkin::mjcf::load(path, &Options::default())
    }
    .map_err(|e| CliError(e.with_source()))?;
    let what = unenforced(&m);
    if note && !what.is_empty() {
        warnln!(
            "fkin: note: {}: {what}: reported, not enforced (q is MuJoCo's qpos; see `fkin check {}`)",
            path.display(),
            path.display()
        );
    }
    Ok(Robot {
        name: m.name.clone(),
        model: m.model.clone(),
        dh: None,
        urdf: None,
        sdf: None,
        mjcf: Some(m),
        degrees: false,
        urdf_text: None,
    })
}

fn name(n: &Option<String>) -> String {
    n.as_deref()
        .map(printable)
        .unwrap_or_else(|| "(unnamed)".into())
}

/// `fkin check` on an MJCF file.
pub fn run(file: &Path, quiet: bool, json_out: bool, out: &mut impl Write) -> CliResult {
    let robot = load_with(file, false)?;
    let Some(m) = &robot.mjcf else {
        return Ok(());
    };
    let model = &m.model;
    let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
    let mut kinds: Vec<(&str, usize)> = Vec::new();
    for k in ["hinge", "slide", "ball", "free"] {
        let n = m.joints.iter().filter(|j| j.kind == k).count();
        if n > 0 {
            kinds.push((k, n));
        }
    }
    if json_out {
        let tree: Vec<_> = (1..m.bodies.len())
            .map(|b| {
                let joints: Vec<_> = m
                    .joints
                    .iter()
                    .filter(|j| j.body == m.bodies[b])
                    .map(|j| json!({"name": j.name, "type": j.kind, "qpos": j.qpos_address}))
                    .collect();
                json!({"body": m.bodies[b], "parent": m.bodies[m.body_parents[b]], "joints": joints})
            })
            .collect();
        let closures: Vec<_> = m
            .closures
            .iter()
            .map(|c| json!({"name": c.name, "type": c.kind, "bodies": c.bodies, "active": c.active, "at": c.at}))
            .collect();
        let couplings: Vec<_> = m
            .couplings
            .iter()
            .map(|c| json!({"name": c.name, "joint1": c.follower, "joint2": c.master, "polycoef": c.polycoef, "linear": c.is_linear(), "active": c.active, "at": c.at}))
            .collect();
        let tendons: Vec<_> = m
            .tendons
            .iter()
            .map(|t| json!({"name": t.name, "type": t.kind, "terms": t.terms, "at": t.at}))
            .collect();
        let by_type: serde_json::Map<String, serde_json::Value> = kinds
            .iter()
            .map(|(k, n)| (k.to_string(), json!(n)))
            .collect();
        let doc = json!({
            "ok": true,
            "robot": m.name,
            "format": "mjcf",
            "file": file.display().to_string(),
            "files": m.files,
            "bodies": m.bodies.len(),
            "sites": m.sites,
            "joints": {"total": m.joints.len(), "by_type": by_type},
            "q": names,
            "qpos0": qpos0(m),
            "tree": tree,
            "loop_closures": closures,
            "couplings": couplings,
            "tendons": tendons,
            "mocap": m.mocap,
            "notes": m.notes,
        });
        writeln!(out, "{}", crate::format::json_pretty(&doc))?;
        return Ok(());
    }
    writeln!(
        out,
        "MJCF model '{}' ({})",
        printable(&m.name),
        file.display()
    )?;
    if m.files.len() > 1 {
        writeln!(out, "includes: {}", m.files[1..].join(", "))?;
    }
    if !quiet {
        let mut depth = vec![0usize; m.bodies.len()];
        for b in 1..m.bodies.len() {
            depth[b] = depth[m.body_parents[b]] + 1;
            let joints: Vec<String> = m
                .joints
                .iter()
                .filter(|j| j.body == m.bodies[b])
                .map(|j| format!("{} ({})", printable(&j.name), j.kind))
                .collect();
            let link = if joints.is_empty() {
                "fixed".to_string()
            } else {
                joints.join(", ")
            };
            let mocap = if m.mocap.contains(&m.bodies[b]) {
                " [mocap]"
            } else {
                ""
            };
            writeln!(
                out,
                "{}{} --[{link}]--> {}{mocap}",
                "  ".repeat(depth[b].min(24)),
                printable(&m.bodies[m.body_parents[b]]),
                printable(&m.bodies[b])
            )?;
        }
    }
    let listed: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    writeln!(
        out,
        "{}, {}, {}{}",
        crate::format::counted(m.bodies.len(), "body", "bodies"),
        crate::format::counted(m.sites.len(), "site", "sites"),
        crate::format::counted(m.joints.len(), "joint", "joints"),
        if listed.is_empty() {
            String::new()
        } else {
            format!(": {}", listed.join(", "))
        }
    )?;
    writeln!(
        out,
        "{}",
        crate::format::q_values("q (MuJoCo's qpos)", &names)
    )?;
    for c in &m.closures {
        writeln!(
            out,
            "loop closure: {} {} between '{}' and '{}'{} ({}): not enforced",
            c.kind,
            name(&c.name),
            printable(&c.bodies[0]),
            printable(&c.bodies[1]),
            if c.active { "" } else { ", inactive" },
            c.at
        )?;
    }
    for c in &m.couplings {
        let rel = match &c.master {
            Some(master) => format!(
                "{} − ref = poly({} − ref), coefficients {:?}{}",
                printable(&c.follower),
                printable(master),
                c.polycoef,
                if c.is_linear() {
                    " (linear)"
                } else {
                    " (nonlinear)"
                }
            ),
            None => format!("{} held at ref + {}", printable(&c.follower), c.polycoef[0]),
        };
        writeln!(
            out,
            "coupling {}: {rel}{} ({}): both joints stay in q",
            name(&c.name),
            if c.active { "" } else { ", inactive" },
            c.at
        )?;
    }
    for t in &m.tendons {
        let terms: Vec<String> = t
            .terms
            .iter()
            .map(|(n, c)| {
                if t.kind == "fixed" {
                    format!("{c}·{n}")
                } else {
                    n.clone()
                }
            })
            .collect();
        writeln!(
            out,
            "tendon {} ({}): {} ({})",
            name(&t.name),
            t.kind,
            terms.join(" + "),
            t.at
        )?;
    }
    if !m.mocap.is_empty() {
        writeln!(
            out,
            "mocap bodies (fixed at their file poses): {}",
            m.mocap.join(", ")
        )?;
    }
    for n in &m.notes {
        writeln!(out, "note: {n}")?;
    }
    Ok(())
}

/// The links of a written URDF that are not a frame of the same name:
/// frames renamed because an earlier frame has their name (a site named
/// like a body), and links added between a body's joints. Read back from
/// the text, so that the list is what the file holds.
fn renamed_links(model: &fkin::Model, text: &str) -> Vec<String> {
    let Ok(doc) = fkin::urdf::parse(text, "converted") else {
        return Vec::new();
    };
    let mut seen = std::collections::HashSet::new();
    let frames = super::link_and_tool_names(model);
    // The second of two frames of one name is the one renamed.
    let renamed: Vec<&str> = frames
        .iter()
        .filter(|n| !seen.insert(**n))
        .copied()
        .collect();
    let names: std::collections::HashSet<&str> = frames.iter().copied().collect();
    let added: Vec<&str> = doc
        .document
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !names.contains(n))
        .collect();
    let mut out = Vec::new();
    if !renamed.is_empty() {
        let fresh: Vec<&str> = added
            .iter()
            .copied()
            .filter(|n| renamed.iter().any(|r| n.starts_with(&format!("{r}_frame"))))
            .collect();
        out.push(format!(
            "frames named like an earlier one (a site named like a body) are links of new names: \
             {} (as {})",
            renamed.join(", "),
            fresh.join(", ")
        ));
    }
    let helpers: Vec<&str> = added
        .iter()
        .copied()
        .filter(|n| !renamed.iter().any(|r| n.starts_with(&format!("{r}_frame"))))
        .collect();
    if !helpers.is_empty() {
        out.push(format!(
            "links added between the joints of one body (a URDF joint moves one link): {}",
            helpers.join(", ")
        ));
    }
    out
}

/// URDF text for an MJCF robot, and what URDF cannot hold, on stderr.
///
/// # Errors
/// Ball joints, which URDF has no joint for (all are named).
pub fn to_urdf(m: &Mjcf) -> Result<String, CliError> {
    let balls: Vec<&str> = m
        .joints
        .iter()
        .filter(|j| j.kind == "ball")
        .map(|j| j.name.as_str())
        .collect();
    if !balls.is_empty() {
        return Err(CliError(format!(
            "{}: URDF has no ball joint, and this model has {}: {}",
            printable(&m.name),
            balls.len(),
            balls.join(", ")
        )));
    }
    let mut lost = Vec::new();
    let free: Vec<&str> = m
        .joints
        .iter()
        .filter(|j| j.kind == "free")
        .map(|j| j.name.as_str())
        .collect();
    if !free.is_empty() {
        lost.push(format!(
            "free joints written as URDF floating joints, whose q is x y z qx qy qz qw (not MuJoCo's x y z qw qx qy qz): {}",
            free.join(", ")
        ));
    }
    let refs: Vec<String> = m
        .joints
        .iter()
        .filter(|j| j.qpos0.iter().any(|v| *v != 0.0) && matches!(j.kind, "hinge" | "slide"))
        .map(|j| format!("{}={}", j.name, j.qpos0[0]))
        .collect();
    if !refs.is_empty() {
        let shown = refs.len().min(6);
        lost.push(format!(
            "URDF has no joint ref: its q is MuJoCo's qpos (the origins are turned back by ref), \
             so the file's pose (qpos0) is at q = ref, not at q = 0: {}{}",
            refs[..shown].join(", "),
            if refs.len() > shown {
                format!(" and {} more", refs.len() - shown)
            } else {
                String::new()
            }
        ));
    }
    for c in &m.closures {
        lost.push(format!(
            "loop closure {} {} between '{}' and '{}' dropped (URDF is a tree)",
            c.kind,
            name(&c.name),
            c.bodies[0],
            c.bodies[1]
        ));
    }
    for c in &m.couplings {
        lost.push(format!(
            "coupling {} of '{}' dropped (URDF mimic is not written from MJCF)",
            name(&c.name),
            c.follower
        ));
    }
    for t in &m.tendons {
        lost.push(format!("tendon {} dropped", name(&t.name)));
    }
    if !m.sites.is_empty() {
        lost.push(format!("{} sites become fixed links", m.sites.len()));
    }
    if !m.mocap.is_empty() {
        lost.push(format!("mocap bodies fixed: {}", m.mocap.join(", ")));
    }
    lost.push("geoms, meshes, inertia and actuators are not written (kinematics only)".into());
    // Each link under its parent body, as the file nests them.
    let text = fkin::urdf::writer::model_to_urdf_in_tree(&m.model, &m.body_tree())
        .map_err(|e| CliError(format!("{}: {e}", printable(&m.name))))?;
    lost.extend(renamed_links(&m.model, &text));
    warnln!(
        "fkin: URDF cannot hold all of MJCF model '{}':",
        printable(&m.name)
    );
    for l in &lost {
        warnln!("  - {l}");
    }
    Ok(text)
}
