//! `fkin check FILE.urdf`: what check_urdf reports, and more — the robot,
//! its root, the link tree with joint names and types, counts by joint type,
//! the configuration order and every warning with its line.

use std::io::Write;
use std::path::PathBuf;

use fkin::urdf::resources::Resolver;
use fkin::urdf::{JointKind, ModelOptions};
use serde_json::json;

use crate::source::read_urdf_with;
use crate::{CliError, CliResult};

/// Output format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Lines for people; warnings on stderr.
    Text,
    /// One JSON object on stdout (warnings included).
    Json,
}

/// Options of `fkin check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The URDF (or xacro), MJCF (MuJoCo XML, told by its <mujoco> element) or
    /// SDFormat (`.sdf`, or an `<sdf>` file) file, or a DH table or POE file
    /// (TOML, as --dh and --poe read them).
    file: PathBuf,
    /// The model to read from an SDFormat <world> holding several.
    #[arg(long = "sdf-model", value_name = "NAME")]
    model: Option<String>,
    /// A folder with ROS packages, for package:// URIs (repeatable; also
    /// read: ROS_PACKAGE_PATH, AMENT_PREFIX_PATH).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Print no tree, only the summary and warnings.
    #[arg(long, short)]
    quiet: bool,
    /// Make what fkin reads leniently (inertia-less inertials, non-URDF
    /// geometry, a mesh scale of one number, undeclared namespace prefixes,
    /// whitespace before `<?xml?>`, lower > upper) an error.
    #[arg(long)]
    strict: bool,
    /// Output format: text, or json
    /// `{"ok": true, "robot", "file", "root", "links", "joints", "mimic", "q", "end_effector", "tree", "warnings"}`;
    /// a file with an error gives `{"ok": false, "file", "error": {"file", "line", "column", "message"}}`
    /// (and the error on stderr, exit code 2).
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
}

/// Deepest indentation drawn; deeper links show their depth instead.
const MAX_INDENT: usize = 24;

/// Runs `fkin check`. With `--format json`, an error is also one JSON
/// object on stdout, so that a program reading it always gets one.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let result = check(args, out);
    if let (Format::Json, Err(CliError(message))) = (args.format, &result) {
        if message != crate::BROKEN_PIPE {
            let file = args.file.display().to_string();
            let doc = json!({"ok": false, "file": file, "error": error_json(message, &file)});
            // Standard output may be what failed: the error stays on stderr.
            let _ = writeln!(out, "{}", crate::format::json_pretty(&doc));
        }
    }
    result
}

/// `{"file", "line", "column", "message"}` of an error message: its first
/// line is `FILE:LINE:COL: error: MESSAGE` when it has a place (the file may
/// be one the checked file includes), else the message alone, about `file`.
fn error_json(message: &str, file: &str) -> serde_json::Value {
    let first = message.lines().next().unwrap_or_default();
    if let Some((place, text)) = first.split_once(": error: ") {
        let mut parts = place.rsplitn(3, ':');
        let (column, line, at) = (parts.next(), parts.next(), parts.next());
        if let (Some(Ok(column)), Some(Ok(line)), Some(at)) = (
            column.map(str::parse::<usize>),
            line.map(str::parse::<usize>),
            at,
        ) {
            return json!({"file": at, "line": line, "column": column, "message": text});
        }
    }
    json!({"file": file, "line": null, "column": null, "message": message})
}

/// `fkin check` proper.
fn check(args: &Args, out: &mut impl Write) -> CliResult {
    // A file that cannot be opened cannot say what it is: only a name that
    // says it names the format.
    let ext = args
        .file
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let kind = match ext.as_deref() {
        Some("urdf" | "xacro") => "URDF",
        Some("sdf" | "world") => "SDFormat file",
        Some("mjcf") => "MJCF file",
        _ => "robot file",
    };
    crate::source::check_readable(&args.file, kind)?;
    if super::check_mjcf::is_mjcf(&args.file) {
        return super::check_mjcf::run(&args.file, args.quiet, args.format == Format::Json, out);
    }
    if super::check_sdf::is_sdf(&args.file) {
        return super::check_sdf::run(
            &args.file,
            &args.package_path,
            args.model.as_deref(),
            args.quiet,
            args.strict,
            args.format,
            out,
        );
    }
    if let Some(m) = &args.model {
        warnln!("{}", crate::source::sdf_model_ignored(m));
    }
    // A DH table or POE file (TOML) is checked as `--dh` / `--poe` read it;
    // standard input too (a stream's bytes are kept for the URDF reader).
    let xml_name = matches!(
        ext.as_deref(),
        Some("urdf" | "xacro" | "xml" | "sdf" | "world" | "mjcf")
    );
    if !xml_name {
        let text = crate::source::read_text(&args.file, "robot file")?;
        // By its keys; a `.toml` file without them is read as a DH table,
        // whose reader says what is missing.
        let kind = fkin::dh::file_kind(&text)
            .map(|(k, _)| k)
            .or((ext.as_deref() == Some("toml")).then_some(fkin::dh::FileKind::Dh));
        if let Some(kind) = kind {
            return check_table(args, &text, kind, out);
        }
    }
    let (text, urdf) = read_urdf_with(&args.file, &args.package_path, args.strict)?;
    // Printed as the file was expanded; counted with the others.
    let xacro_warnings = crate::source::last_xacro_warnings();
    // `name:=value` words no xacro file took: counted and listed too (the
    // summary said "0 warnings" after printing it).
    let unused_args = crate::source::unused_xacro_args_warning();
    let file = args.file.display().to_string();
    let model = urdf
        .build(&text, &file, &ModelOptions::default())
        .map_err(crate::source::urdf_error)?;
    let doc = &urdf.document;
    let tree = &urdf.tree;
    let mut warnings = urdf.warnings.clone();
    let resolver = Resolver::new(Some(&args.file), &args.package_path);
    warnings.extend(
        resolver
            .check(doc, &text, &file)
            .map(crate::source::at_xacro_source),
    );

    let choice = fkin::end_effector::choose(&model);
    let frame_name = |f: fkin::FrameId| model.frame_label(f);
    let counts: Vec<(&str, usize)> = JointKind::ALL
        .iter()
        .map(|k| {
            (
                k.as_str(),
                doc.joints.iter().filter(|j| j.kind == *k).count(),
            )
        })
        .filter(|(_, n)| *n > 0)
        .collect();
    // Mimic joints that move (a <mimic> on a fixed joint is ignored).
    let mimic = doc
        .joints
        .iter()
        .filter(|j| j.mimic.is_some() && j.kind.is_movable())
        .count();
    let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
    if args.format == Format::Json {
        let tree: Vec<_> = tree
            .depth_first
            .iter()
            .map(|&l| {
                let j = tree.parent_joint[l].map(|j| &doc.joints[j]);
                json!({
                    "link": doc.links[l].name,
                    "parent": j.map(|j| j.parent.as_str()),
                    "joint": j.map(|j| j.name.as_str()),
                    "type": j.map(|j| j.kind.as_str()),
                    "mimics": j.and_then(|j| j.mimic.as_ref()).filter(|_| j.is_some_and(|j| j.kind.is_movable())).map(|m| m.joint.as_str()),
                })
            })
            .collect();
        let kinds: serde_json::Map<String, serde_json::Value> = counts
            .iter()
            .map(|(k, n)| (k.to_string(), json!(n)))
            .collect();
        let candidates: Vec<_> = choice
            .candidates
            .iter()
            .map(|c| json!({"frame": frame_name(c.frame), "joints": c.arm_joints}))
            .collect();
        let expansion = xacro_warnings.iter().map(|w| {
            let at = w.location.as_ref();
            json!({"line": at.map(|l| l.line), "column": at.map(|l| l.column), "message": w.message})
        });
        let file_warnings = warnings.iter().map(|w| {
            json!({"line": w.location.line, "column": w.location.column, "message": w.kind.to_string()})
        });
        let unused = unused_args.iter().map(|w| {
            json!({"line": null, "column": null, "message": w.trim_start_matches("fkin: warning: ")})
        });
        let warns: Vec<_> = unused.chain(expansion).chain(file_warnings).collect();
        if let Some(w) = &unused_args {
            warnln!("{w}");
        }
        let doc_json = json!({
            "ok": true,
            "robot": doc.name,
            "file": file,
            "root": doc.links[urdf.tree.root].name,
            "links": doc.links.len(),
            "joints": {"total": doc.joints.len(), "by_type": kinds},
            "mimic": mimic,
            "q": names,
            "end_effector": {"frame": frame_name(choice.frame), "reason": choice.reason, "candidates": candidates},
            "tree": tree,
            "warnings": warns,
        });
        writeln!(out, "{}", crate::format::json_pretty(&doc_json))?;
        return Ok(());
    }
    writeln!(out, "robot '{}' ({file})", doc.name)?;
    writeln!(
        out,
        "root link: {} ({} child joint{})",
        doc.links[tree.root].name,
        tree.child_joints[tree.root].len(),
        if tree.child_joints[tree.root].len() == 1 {
            ""
        } else {
            "s"
        }
    )?;
    if !args.quiet {
        // Depth-first without recursion: (link, depth).
        let mut stack = vec![(tree.root, 0usize)];
        while let Some((l, depth)) = stack.pop() {
            let mut line = String::new();
            if depth > 0 {
                let shown = depth.min(MAX_INDENT);
                line.push_str(&"  ".repeat(shown));
                if depth > MAX_INDENT {
                    line.push_str(&format!("[depth {depth}] "));
                }
                let j = tree.parent_joint[l].map(|j| &doc.joints[j]);
                if let Some(j) = j {
                    let mimic = j
                        .mimic
                        .as_ref()
                        .map(|m| format!(", mimics {}", m.joint))
                        .unwrap_or_default();
                    line.push_str(&format!(
                        "{} --[{} ({}{mimic})]--> ",
                        doc.links[tree.joint_links[tree.parent_joint[l].unwrap_or(0)].0].name,
                        j.name,
                        j.kind.as_str()
                    ));
                }
            }
            line.push_str(&doc.links[l].name);
            writeln!(out, "{line}")?;
            for &j in tree.child_joints[l].iter().rev() {
                stack.push((tree.joint_links[j].1, depth + 1));
            }
        }
    }
    let listed: Vec<String> = counts.iter().map(|(k, n)| format!("{n} {k}")).collect();
    writeln!(
        out,
        "{}, {}{}",
        crate::format::counted(doc.links.len(), "link", "links"),
        crate::format::counted(doc.joints.len(), "joint", "joints"),
        if listed.is_empty() {
            String::new()
        } else {
            format!(": {}", listed.join(", "))
        }
    )?;
    if mimic > 0 {
        writeln!(
            out,
            "{mimic} of the moving joints {} mimic joint{} (following another joint, not in q)",
            if mimic == 1 { "is a" } else { "are" },
            if mimic == 1 { "" } else { "s" }
        )?;
    }
    writeln!(out, "{}", crate::format::q_values("q", &names))?;
    writeln!(
        out,
        "end effector: {} ({})",
        frame_name(choice.frame),
        choice.reason
    )?;
    if choice.candidates.len() > 1 {
        const SHOWN: usize = 12;
        let others: Vec<String> = choice.candidates[1..]
            .iter()
            .take(SHOWN)
            .map(|c| {
                format!(
                    "{} ({} joint{})",
                    frame_name(c.frame),
                    c.arm_joints,
                    if c.arm_joints == 1 { "" } else { "s" }
                )
            })
            .collect();
        let more = choice.candidates.len().saturating_sub(1 + SHOWN);
        writeln!(
            out,
            "other limb ends (--frame NAME): {}{}",
            others.join(", "),
            if more > 0 {
                format!(", and {more} more")
            } else {
                String::new()
            }
        )?;
    }
    let total = warnings.len() + xacro_warnings.len() + usize::from(unused_args.is_some());
    writeln!(
        out,
        "{total} warning{}{}",
        if total == 1 { "" } else { "s" },
        match xacro_warnings.len() {
            0 => String::new(),
            k => format!(" ({k} from the xacro expansion, printed above)"),
        }
    )?;
    if let Some(w) = &unused_args {
        warnln!("{w}");
    }
    for w in &warnings {
        warnln!("{w}");
    }
    Ok(())
}

/// `fkin check` of a DH table or POE file: read as `--dh` / `--poe` read it
/// (the same errors, at FILE:LINE:COL), then its summary and warnings.
fn check_table(
    args: &Args,
    text: &str,
    kind: fkin::dh::FileKind,
    out: &mut impl Write,
) -> CliResult {
    let file = args.file.display().to_string();
    let caret = crate::source::with_caret;
    let (what, name, detail, model, warnings) = match kind {
        fkin::dh::FileKind::Dh => {
            let parsed = fkin::dh::DhFile::parse(text, &file)
                .map_err(|e| caret(&e, e.line, &e.source_line, e.column))?;
            let t = &parsed.table;
            let model = t
                .to_model()
                .map_err(|e| CliError(format!("{file}: error: {e}")))?;
            let detail = format!(
                "{} convention, angles in {}",
                t.convention.as_str(),
                if parsed.degrees { "degrees" } else { "radians" }
            );
            ("DH table", t.name.clone(), detail, model, parsed.warnings)
        }
        // Poe (the kinds are non-exhaustive).
        _ => {
            let (chain, warnings) = fkin::poe::PoeChain::from_toml_with_warnings(text, &file)
                .map_err(|e| caret(&e, e.line, &e.source_line, e.column))?;
            let model = fkin::convert::poe_to_model(&chain)
                .map_err(|e| CliError(format!("{file}: error: {e}")))?;
            let detail = format!(
                "angles in {}",
                if fkin::dh::stated_degrees(text) == Some(true) {
                    "degrees"
                } else {
                    "radians"
                }
            );
            (
                "product-of-exponentials file",
                chain.name.clone(),
                detail,
                model,
                warnings,
            )
        }
    };
    let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
    let tip = model.frame_label(model.end_effector());
    let unused_args = crate::source::unused_xacro_args_warning();
    if let Some(w) = &unused_args {
        warnln!("{w}");
    }
    let count = warnings.len() + usize::from(unused_args.is_some());
    if args.format == Format::Json {
        let unused = unused_args.iter().map(|w| {
            json!({"line": null, "column": null, "message": w.trim_start_matches("fkin: warning: ")})
        });
        let warns: Vec<_> = unused
            .chain(
                warnings
                    .iter()
                    .map(|w| json!({"line": w.line, "column": w.column, "message": w.message})),
            )
            .collect();
        let doc = json!({
            "ok": true,
            "kind": if kind == fkin::dh::FileKind::Dh { "dh" } else { "poe" },
            "robot": name,
            "file": file,
            "joints": model.nq(),
            "detail": detail,
            "q": names,
            "end_effector": {"frame": tip},
            "warnings": warns,
        });
        writeln!(out, "{}", crate::format::json_pretty(&doc))?;
        return Ok(());
    }
    for w in &warnings {
        warnln!("{w}");
    }
    writeln!(out, "robot '{name}' ({file}): a {what}")?;
    writeln!(
        out,
        "{}, {detail}",
        crate::format::counted(model.nq(), "joint", "joints")
    )?;
    writeln!(out, "{}", crate::format::q_values("q", &names))?;
    writeln!(out, "end effector: {tip}")?;
    writeln!(out, "{count} warning{}", if count == 1 { "" } else { "s" })?;
    Ok(())
}
