//! `fkin check FILE.sdf`: the SDFormat model read — its tree from the
//! world, joint counts by SDFormat type, the configuration order, the loop
//! closures (joints left out of the tree) and every warning with its line.

use std::io::Write;
use std::path::Path;

use serde_json::json;

use super::check::Format;
use crate::CliResult;

/// Deepest indentation drawn; deeper links show their depth instead.
const MAX_INDENT: usize = 24;

/// Whether `path` is to be read as SDFormat: the `.sdf` extension, or an
/// `<sdf` top element.
pub fn is_sdf(path: &Path) -> bool {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("sdf") || e.eq_ignore_ascii_case("world"))
    {
        return true;
    }
    let head = crate::source::head(path, 512);
    let text = String::from_utf8_lossy(&head);
    // The first element, past the declaration and comments.
    let mut rest = text.as_ref();
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("<?") {
            rest = r.split_once("?>").map_or("", |p| p.1);
        } else if let Some(r) = rest.strip_prefix("<!--") {
            rest = r.split_once("-->").map_or("", |p| p.1);
        } else {
            // `<sdf` as a whole name: `<sdfx>` is no SDFormat root.
            return rest.strip_prefix("<sdf").is_some_and(|r| {
                r.starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/') || r.is_empty()
            });
        }
    }
}

/// Runs `fkin check` on an SDFormat file.
pub fn run(
    file: &Path,
    package_path: &[std::path::PathBuf],
    model: Option<&str>,
    quiet: bool,
    strict: bool,
    format: Format,
    out: &mut impl Write,
) -> CliResult {
    let sdf = crate::source::read_sdf(file, package_path, model, strict, false)?;
    let shown = file.display().to_string();
    let m = &sdf.model;
    let names: Vec<&str> = m.variables().iter().map(|v| v.name.as_str()).collect();
    let choice = fkin::end_effector::choose(m);
    let end = m.frames()[choice.frame.0].name.as_str();
    let joints: usize = sdf.joint_counts.iter().map(|c| c.1).sum();
    if format == Format::Json {
        let tree: Vec<_> = sdf
            .tree
            .iter()
            .map(|t| {
                json!({
                    "link": t.link,
                    "depth": t.depth,
                    "joint": t.joint.as_ref().map(|j| j.0.as_str()),
                    "type": t.joint.as_ref().map(|j| j.1),
                })
            })
            .collect();
        let kinds: serde_json::Map<String, serde_json::Value> = sdf
            .joint_counts
            .iter()
            .map(|(k, n)| (k.to_string(), json!(n)))
            .collect();
        let closures: Vec<_> = sdf
            .closures
            .iter()
            .map(|c| {
                json!({"joint": c.joint, "type": c.kind, "parent": c.parent, "child": c.child,
                       "line": c.location.line, "column": c.location.column, "file": c.location.file})
            })
            .collect();
        let warns: Vec<_> = sdf
            .warnings
            .iter()
            .map(|w| json!({"file": w.location.file, "line": w.location.line, "column": w.location.column, "message": w.kind.to_string()}))
            .collect();
        let doc = json!({
            "ok": true,
            "format": "sdformat",
            "version": sdf.version,
            "model": sdf.name,
            "file": shown,
            "files": sdf.files,
            "root": "world",
            "links": sdf.links,
            "joints": {"total": joints, "by_type": kinds},
            "q": names,
            "end_effector": end,
            "tree": tree,
            "loop_closures": closures,
            "warnings": warns,
        });
        writeln!(out, "{}", crate::format::json_pretty(&doc))?;
        return Ok(());
    }
    writeln!(
        out,
        "model '{}' ({shown}, SDFormat {}{})",
        sdf.name,
        sdf.version,
        if sdf.files.len() > 1 {
            format!(", {} files read with its includes", sdf.files.len())
        } else {
            String::new()
        }
    )?;
    writeln!(out, "root: world")?;
    if !quiet {
        for t in &sdf.tree {
            let mut line = String::new();
            if t.depth > 0 {
                line.push_str(&"  ".repeat(t.depth.min(MAX_INDENT)));
                if t.depth > MAX_INDENT {
                    line.push_str(&format!("[depth {}] ", t.depth));
                }
            }
            if let Some((j, k)) = &t.joint {
                line.push_str(&format!("--[{j} ({k})]--> "));
            }
            line.push_str(&t.link);
            writeln!(out, "{line}")?;
        }
    }
    let listed: Vec<String> = sdf
        .joint_counts
        .iter()
        .map(|(k, n)| format!("{n} {k}"))
        .collect();
    writeln!(
        out,
        "{}, {}{}",
        crate::format::counted(sdf.links, "link", "links"),
        crate::format::counted(joints, "joint", "joints"),
        if listed.is_empty() {
            String::new()
        } else {
            format!(": {}", listed.join(", "))
        }
    )?;
    writeln!(out, "{}", crate::format::q_values("q", &names))?;
    writeln!(out, "end effector: {end} ({})", choice.reason)?;
    if sdf.closures.is_empty() {
        writeln!(out, "no loop closures (the joints form a tree)")?;
    } else {
        writeln!(
            out,
            "{} loop closure{} (joints left out of the tree, not solved):",
            sdf.closures.len(),
            if sdf.closures.len() == 1 { "" } else { "s" }
        )?;
        for c in &sdf.closures {
            writeln!(
                out,
                "  {} ({}): {} → {} at {}",
                c.joint, c.kind, c.parent, c.child, c.location
            )?;
        }
    }
    writeln!(
        out,
        "{} warning{}",
        sdf.warnings.len(),
        if sdf.warnings.len() == 1 { "" } else { "s" }
    )?;
    for w in &sdf.warnings {
        warnln!("{w}");
    }
    Ok(())
}
