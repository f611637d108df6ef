//! `fkin graph FILE.urdf`: the link/joint graph, as Graphviz DOT or as an
//! SVG drawn here (layered: one row per tree depth, leaves side by side,
//! each parent centred over its children), so no Graphviz is needed.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use fkin::urdf::{Document, Joint, Tree};

use crate::CliResult;

/// Output format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Graphviz DOT text.
    Dot,
    /// A standalone SVG picture.
    Svg,
}

/// Options of `fkin graph`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The URDF file.
    file: PathBuf,
    /// Output format (default: from the -o extension, else dot).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Write here instead of standard output.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
    /// A folder with ROS packages, for `$(find PKG)` in a xacro file
    /// (repeatable; also read: ROS_PACKAGE_PATH, AMENT_PREFIX_PATH).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn dot_esc(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

/// A label number: 6 decimals from 10⁻⁴ to 10⁶, else 6 significant
/// digits in scientific form (`1e-7` was `0`, `1e20` 21 digits).
fn num(v: f64) -> String {
    let a = v.abs();
    if v != 0.0 && !(1e-4..1e6).contains(&a) {
        let s = format!("{v:.5e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        "0".into()
    } else {
        format!("{r}")
    }
}

fn triple(v: [f64; 3]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

/// The edge label lines of a joint: name, type (and mimic), origin.
fn joint_lines(j: &Joint) -> Vec<String> {
    let mut kind = j.kind.as_str().to_string();
    if let Some(m) = &j.mimic {
        kind.push_str(&format!(", mimics {}", m.joint));
    }
    let mut lines = vec![format!("{} ({kind})", j.name)];
    lines.push(format!("xyz: {}", triple(j.origin.xyz)));
    lines.push(format!("rpy: {}", triple(j.origin.rpy)));
    lines
}

/// Graphviz DOT: links are boxes, joints labelled edges.
pub fn dot(doc: &Document) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "digraph \"{}\" {{", dot_esc(&doc.name));
    let _ = writeln!(s, "  node [shape=box, fontname=\"Helvetica\"];");
    let _ = writeln!(s, "  edge [fontname=\"Helvetica\", fontsize=10];");
    for l in &doc.links {
        let _ = writeln!(s, "  \"{}\";", dot_esc(&l.name));
    }
    for j in &doc.joints {
        let _ = writeln!(
            s,
            "  \"{}\" -> \"{}\" [label=\"{}\"];",
            dot_esc(&j.parent),
            dot_esc(&j.child),
            joint_lines(j)
                .iter()
                .map(|l| dot_esc(l))
                .collect::<Vec<_>>()
                .join("\\n")
        );
    }
    s.push_str("}\n");
    s
}

const ROW: f64 = 120.0;
const NODE_H: f64 = 28.0;
const MARGIN: f64 = 20.0;

/// An SVG of the tree, laid out without recursion (deep chains are fine).
pub fn svg(doc: &Document, tree: &Tree) -> String {
    let n = doc.links.len();
    // A slot holds the widest label of any node or edge, so labels of
    // siblings (several children of one link) never overlap.
    let longest_link = doc
        .links
        .iter()
        .map(|l| l.name.chars().count())
        .max()
        .unwrap_or(4);
    let longest_label = doc
        .joints
        .iter()
        .flat_map(joint_lines)
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0);
    let slot = (longest_link as f64 * 7.0 + 24.0)
        .max(longest_label as f64 * 5.6 + 16.0)
        .max(90.0);
    let mut depth = vec![0usize; n];
    let mut x = vec![0.0f64; n];
    let mut next = 0.0;
    // Pre-order: depths, and leaf slots left to right.
    for &l in &tree.depth_first {
        if let Some(j) = tree.parent_joint[l] {
            depth[l] = depth[tree.joint_links[j].0] + 1;
        }
        if tree.child_joints[l].is_empty() {
            x[l] = next;
            next += 1.0;
        }
    }
    // Reverse pre-order: children are placed before their parent.
    for &l in tree.depth_first.iter().rev() {
        let kids = &tree.child_joints[l];
        if let (Some(&a), Some(&b)) = (kids.first(), kids.last()) {
            x[l] = 0.5 * (x[tree.joint_links[a].1] + x[tree.joint_links[b].1]);
        }
    }
    let width = next.max(1.0) * slot + 2.0 * MARGIN;
    let height = (depth.iter().max().copied().unwrap_or(0) as f64 + 1.0) * ROW + 2.0 * MARGIN;
    let cx = |l: usize| MARGIN + (x[l] + 0.5) * slot;
    let cy = |l: usize| MARGIN + depth[l] as f64 * ROW + NODE_H / 2.0;
    let mut s = String::with_capacity(512 + 400 * n);
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"Helvetica, Arial, sans-serif\">"
    );
    let _ = writeln!(s, "<title>{}</title>", esc(&doc.name));
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<defs><marker id=\"arrow-moving\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#1f5fa8\"/></marker><marker id=\"arrow-fixed\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#888888\"/></marker></defs>"
    );
    let mut labels = String::with_capacity(300 * n);
    for (ji, j) in doc.joints.iter().enumerate() {
        let (p, c) = tree.joint_links[ji];
        let (x1, y1, x2, y2) = (cx(p), cy(p) + NODE_H / 2.0, cx(c), cy(c) - NODE_H / 2.0);
        let (color, marker) = if j.kind.is_movable() {
            ("#1f5fa8", "arrow-moving")
        } else {
            ("#888888", "arrow-fixed")
        };
        let _ = writeln!(
            s,
            "<line x1=\"{x1:.1}\" y1=\"{y1:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\" stroke=\"{color}\" stroke-width=\"1.5\" marker-end=\"url(#{marker})\"/>"
        );
        // The label sits in the child's column, just above it: siblings'
        // labels are a slot apart. Labels are drawn after every edge, each
        // on a white box, so that no edge runs through one.
        let (mx, my) = (x2, y2 - 44.0);
        let lines = joint_lines(j);
        let chars = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0);
        let (bw, bh) = (chars as f64 * 5.6 + 6.0, lines.len() as f64 * 12.0 + 3.0);
        let _ = write!(
            labels,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{bw:.1}\" height=\"{bh:.1}\" fill=\"white\" fill-opacity=\"0.9\"/>",
            mx - bw / 2.0,
            my - 10.0
        );
        let _ = write!(labels, "<text x=\"{mx:.1}\" y=\"{my:.1}\" font-size=\"10\" text-anchor=\"middle\" fill=\"{color}\">");
        for (k, line) in lines.iter().enumerate() {
            let _ = write!(
                labels,
                "<tspan x=\"{mx:.1}\" dy=\"{}\">{}</tspan>",
                if k == 0 { 0 } else { 12 },
                esc(line)
            );
        }
        labels.push_str("</text>\n");
    }
    s.push_str(&labels);
    for (l, link) in doc.links.iter().enumerate() {
        let w = (link.name.chars().count() as f64 * 7.0 + 16.0).min(slot - 6.0);
        let _ = writeln!(
            s,
            "<g><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{w:.1}\" height=\"{NODE_H}\" rx=\"4\" fill=\"#eef3fa\" stroke=\"#333333\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{}</text></g>",
            cx(l) - w / 2.0,
            cy(l) - NODE_H / 2.0,
            cx(l),
            cy(l) + 4.0,
            esc(&link.name)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The format to write: `--format`, else the `-o` extension (`.dot`, `.gv`,
/// `.svg`; none or `-`: DOT). Without `--format`, another extension is
/// refused rather than guessed; with it, any extension but a picture's
/// (`.png`, `.pdf`, …, which text would mislabel) takes that format.
fn output_format(
    given: Option<Format>,
    output: Option<&std::path::Path>,
) -> Result<Format, crate::CliError> {
    let ext = output
        .filter(|p| p.as_os_str() != "-")
        .and_then(|p| p.extension())
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let by_ext = match ext.as_deref() {
        None => None,
        Some("dot" | "gv") => Some(Format::Dot),
        Some("svg") => Some(Format::Svg),
        Some(other)
            if given.is_some()
                && !matches!(
                    other,
                    "png" | "jpg" | "jpeg" | "gif" | "bmp" | "tif" | "tiff" | "webp" | "pdf" | "ps" | "eps"
                ) =>
        {
            None
        }
        Some(other) => {
            return Err(crate::CliError(format!(
                "-o: fkin graph writes DOT (.dot, .gv) or SVG (.svg), not .{other}; for a picture write .svg and convert it (e.g. `resvg graph.svg graph.png`), or render the DOT with Graphviz (`dot -Tpng`)"
            )))
        }
    };
    match (given, by_ext) {
        (Some(g), Some(e)) if g != e => Err(crate::CliError(format!(
            "--format {} does not match the -o extension (.{})",
            if g == Format::Dot { "dot" } else { "svg" },
            ext.unwrap_or_default()
        ))),
        (Some(g), _) => Ok(g),
        (None, e) => Ok(e.unwrap_or(Format::Dot)),
    }
}

/// Runs `fkin graph`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    output_format(args.format, args.output.as_deref())?;
    let pending = match &args.output {
        Some(path) => Some(
            crate::output::prepare(&[args.file.as_path()], &[("-o", path.as_path())])?.remove(0),
        ),
        None => None,
    };
    let format = output_format(args.format, args.output.as_deref())?;
    let (_, urdf) = crate::source::read_urdf_with(&args.file, &args.package_path, false).map_err(
        |crate::CliError(e)| {
            // MJCF and SDFormat: their tree as a URDF is one command away.
            if e.contains("this is an MJCF") || e.contains("this is an SDFormat") {
                let file = crate::source::shell_word(&args.file.display().to_string());
                crate::CliError(format!(
                    "{e}\ngraph draws a URDF's tree: `fkin check {file}` prints this model's tree; \
                     for a picture, convert it first where URDF has its joint kinds (no ball \
                     joints): `fkin convert {file} --to urdf -o robot.urdf`, then `fkin graph \
                     robot.urdf`"
                ))
            } else {
                crate::CliError(e)
            }
        },
    )?;
    let text = match format {
        Format::Dot => dot(&urdf.document),
        Format::Svg => svg(&urdf.document, &urdf.tree),
    };
    match pending {
        Some(p) => p.write(text.as_bytes(), out)?,
        None => out.write_all(text.as_bytes())?,
    }
    Ok(())
}
