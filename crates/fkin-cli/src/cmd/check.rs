//! `fkin check FILE.urdf`: what check_urdf reports, and more — the robot,
//! its root, the link tree with joint names and types, counts by joint type,
//! the configuration order and every warning with its line.

use std::io::Write;
use std::path::PathBuf;

use fkin::urdf::resources::Resolver;
use fkin::urdf::{JointKind, ModelOptions};

use crate::source::read_urdf_with;
use crate::CliResult;

/// Options of `fkin check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The URDF file.
    file: PathBuf,
    /// A folder with ROS packages, for package:// URIs (repeatable; also
    /// read: ROS_PACKAGE_PATH, AMENT_PREFIX_PATH).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Print no tree, only the summary and warnings.
    #[arg(long, short)]
    quiet: bool,
}

/// Deepest indentation drawn; deeper links show their depth instead.
const MAX_INDENT: usize = 24;

/// Runs `fkin check`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let (text, urdf) = read_urdf_with(&args.file, &args.package_path)?;
    let file = args.file.display().to_string();
    let model = urdf
        .model(&ModelOptions::default())
        .map_err(|e| format!("{file}: {e}"))?;
    let doc = &urdf.document;
    let tree = &urdf.tree;
    let mut warnings = urdf.warnings.clone();
    let resolver = Resolver::new(Some(&args.file), &args.package_path);
    warnings.extend(resolver.check(doc, &text, &file));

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
    let counts: Vec<String> = JointKind::ALL
        .iter()
        .filter_map(|k| {
            let n = doc.joints.iter().filter(|j| j.kind == *k).count();
            (n > 0).then(|| format!("{n} {}", k.as_str()))
        })
        .collect();
    let mimic = doc.joints.iter().filter(|j| j.mimic.is_some()).count();
    writeln!(
        out,
        "{} links, {} joints{}{}",
        doc.links.len(),
        doc.joints.len(),
        if counts.is_empty() {
            String::new()
        } else {
            format!(": {}", counts.join(", "))
        },
        if mimic > 0 {
            format!(" ({mimic} mimic)")
        } else {
            String::new()
        }
    )?;
    let names: Vec<&str> = model.variables().iter().map(|v| v.name.as_str()).collect();
    writeln!(out, "q has {} values: {}", model.nq(), names.join(", "))?;
    writeln!(
        out,
        "{} warning{}",
        warnings.len(),
        if warnings.len() == 1 { "" } else { "s" }
    )?;
    for w in &warnings {
        eprintln!("{w}");
    }
    Ok(())
}
