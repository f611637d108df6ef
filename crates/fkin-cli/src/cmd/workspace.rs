//! `fkin workspace`: Monte Carlo reachable and dexterous workspace, point
//! clouds, pictures and the comparison of DH design variants.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use fkin::dh::{Convention, DhTable};
use fkin::workspace::cloud::{write_csv, write_npy, write_ply, PlyEncoding};
use fkin::workspace::{
    analyse, auto_voxel, sampling_ranges, DexteritySpec, DirectionBins, Workspace, WorkspaceSpec,
};
use fkin::Model;
use serde_json::{json, Value};

use crate::plot::sheet::{compare_sheet, workspace_sheet};
use crate::plot::Scene;
use crate::source::RobotArgs;
use crate::{CliError, CliResult};

/// Summary format.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// For people.
    Text,
    /// One JSON document.
    Json,
}

/// Options of `fkin workspace`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// The frame to sample (default: the end effector).
    #[arg(long, value_name = "NAME")]
    frame: Option<String>,
    /// A point fixed in the frame, in its coordinates (metres).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    point: Option<String>,
    /// Number of samples (e.g. 1e6); the most, with --until-stable.
    #[arg(long, value_name = "N", default_value = "1e6", value_parser = parse_count)]
    samples: u64,
    /// Random seed: the same seed gives the same samples on any number of threads.
    #[arg(long, value_name = "N", default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1024))]
    threads: Option<u64>,
    /// Sampling range of one joint variable, overriding its limits (radians
    /// and metres; degrees for angles with --deg). Repeatable.
    #[arg(long = "range", value_name = "NAME=LO:HI", allow_hyphen_values = true)]
    ranges: Vec<String>,
    /// Read angles of --range and --set in degrees.
    #[arg(long)]
    deg: bool,
    /// Voxel edge in metres (default: a round value with about 30 samples
    /// per voxel, from a pilot run's bounding box).
    #[arg(long, allow_hyphen_values = true, value_name = "SIZE")]
    voxel: Option<f64>,
    /// Stop sampling when the voxel volume changes by less than TOL
    /// (relative) between doublings of the sample count.
    #[arg(long, allow_hyphen_values = true, value_name = "TOL")]
    until_stable: Option<f64>,
    /// Skip the convex hull.
    #[arg(long)]
    no_hull: bool,
    /// Estimate the dexterous workspace (directions of the frame's z axis).
    #[arg(long)]
    dexterity: bool,
    /// Dexterity voxel edge in metres (default: 2 × --voxel).
    #[arg(long, allow_hyphen_values = true, value_name = "SIZE")]
    dex_voxel: Option<f64>,
    /// Bands of the direction sphere: 2·B² equal-area bins (1 to 5).
    #[arg(long, value_name = "B", default_value_t = 4)]
    dex_bands: u32,
    /// Coverage (fraction of direction bins) from which a voxel is dexterous.
    #[arg(
        long,
        value_name = "T",
        default_value_t = 0.5,
        allow_hyphen_values = true
    )]
    dexterous_threshold: f64,
    /// Write the position cloud as PLY (binary little-endian).
    #[arg(long, value_name = "FILE")]
    ply: Option<PathBuf>,
    /// Write the PLY as ASCII instead.
    #[arg(long, requires = "ply")]
    ply_ascii: bool,
    /// Write the position cloud as CSV (x,y,z).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write the position cloud as NumPy .npy, shape (N, 3), float64.
    #[arg(long, value_name = "FILE")]
    npy: Option<PathBuf>,
    /// Write the pictures as PNG.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Write the pictures as SVG.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Summary format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// Compare variants of a DH robot given by --set.
    #[arg(long, requires = "set", conflicts_with_all = ["ply", "csv", "npy"])]
    compare: bool,
    /// DH parameter values to compare, e.g. a2=0.40,0.45,0.50: `a`, `d`,
    /// `alpha` or `theta` with the convention's own subscript. Standard DH:
    /// a_i, alpha_i, d_i, theta_i are in row i (1-based). Modified DH
    /// (Craig): d_i, theta_i in row i, a_i and alpha_i in row i+1 (so a0 and
    /// alpha0 are in row 1). Repeatable: every combination is run.
    #[arg(
        long,
        value_name = "PARAM=V1,V2,...",
        requires = "compare",
        allow_hyphen_values = true
    )]
    set: Vec<String>,
}

fn parse_count(s: &str) -> Result<u64, String> {
    super::count_parser("samples", 1_000_000_000_000)(s)
}

/// Runs `fkin workspace`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load()?;
    if args.compare {
        let Some(table) = &robot.dh else {
            return Err(CliError(
                "--compare needs a DH robot (--robot NAME or --dh FILE)".into(),
            ));
        };
        return compare(args, &robot.name, table, out);
    }
    let (spec, frame_name) = build_spec(args, &robot.model, false)?;
    let ws = sample(args, &robot.model, &spec)?;
    write_clouds(args, &ws)?;
    let heading = format!("{} workspace, frame {frame_name}", robot.name);
    write_pictures(args, || workspace_sheet(&heading, &ws))?;
    match args.format {
        Format::Json => {
            let doc = summary_json(&robot.name, &frame_name, &spec, &ws);
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => write!(
            out,
            "{}",
            summary_text(&robot.name, &frame_name, &spec, &ws)
        )?,
    }
    Ok(())
}

fn build_spec(
    args: &Args,
    model: &Model,
    force_dexterity: bool,
) -> Result<(WorkspaceSpec, String), CliError> {
    let frame = match &args.frame {
        None => model.end_effector(),
        Some(name) => super::lookup_frame(model, model.name(), name)?,
    };
    let frame_name = model.frames()[frame.0].name.clone();
    let point = match &args.point {
        None => [0.0; 3],
        Some(text) => {
            let v = super::parse_values(text, "--point")?;
            <[f64; 3]>::try_from(v.as_slice())
                .map_err(|_| CliError(format!("--point needs 3 values (x,y,z), got {}", v.len())))?
        }
    };
    let mut overrides = Vec::new();
    for r in &args.ranges {
        overrides.push(super::parse_range(r, model, args.deg, "--range")?);
    }
    let ranges = sampling_ranges(model, &overrides)?;
    let dexterity = if args.dexterity || force_dexterity {
        let bins = DirectionBins::new(args.dex_bands).ok_or_else(|| {
            CliError(format!(
                "--dex-bands must be 1 to {}, got {}",
                fkin::workspace::dexterity::MAX_BANDS,
                args.dex_bands
            ))
        })?;
        Some(DexteritySpec {
            voxel: args.dex_voxel.unwrap_or(0.0),
            bins,
            threshold: args.dexterous_threshold,
        })
    } else {
        None
    };
    let keep_points = args.ply.is_some()
        || args.csv.is_some()
        || args.npy.is_some()
        || args.png.is_some()
        || args.svg.is_some();
    let mut spec = WorkspaceSpec {
        frame,
        point,
        ranges,
        samples: args.samples,
        seed: args.seed,
        voxel: args.voxel.unwrap_or(1.0),
        until_stable: args.until_stable,
        keep_points,
        hull: !args.no_hull,
        dexterity,
        threads: args.threads.map(|t| t as usize),
    };
    if args.voxel.is_none() {
        spec.voxel = auto_voxel(model, &spec)?;
    }
    if let Some(d) = &mut spec.dexterity {
        if args.dex_voxel.is_none() {
            d.voxel = 2.0 * spec.voxel;
        }
    }
    Ok((spec, frame_name))
}

fn sample(args: &Args, model: &Model, spec: &WorkspaceSpec) -> Result<Workspace, CliError> {
    let show = !args.quiet && std::io::stderr().is_terminal() && spec.samples >= 200_000;
    let bar = if show {
        let pb = indicatif::ProgressBar::new(spec.samples);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{prefix} [{bar:40}] {human_pos}/{human_len} samples, {elapsed} elapsed, eta {eta}",
        ) {
            pb.set_style(style.progress_chars("=> "));
        }
        pb.set_prefix(format!("sampling {}", model.name()));
        Some(pb)
    } else {
        None
    };
    let progress = |n: u64| {
        if let Some(pb) = &bar {
            pb.set_position(n);
        }
    };
    let ws = analyse(model, spec, &progress);
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    Ok(ws?)
}

fn create(path: &Path) -> Result<BufWriter<File>, CliError> {
    File::create(path)
        .map(BufWriter::new)
        .map_err(|e| CliError(format!("cannot create '{}': {e}", path.display())))
}

fn finish(path: &Path, r: std::io::Result<()>) -> Result<(), CliError> {
    r.map_err(|e| CliError(format!("writing '{}': {e}", path.display())))
}

fn write_clouds(args: &Args, ws: &Workspace) -> Result<(), CliError> {
    if let Some(p) = &args.ply {
        let enc = if args.ply_ascii {
            PlyEncoding::Ascii
        } else {
            PlyEncoding::BinaryLittleEndian
        };
        let mut w = create(p)?;
        finish(
            p,
            write_ply(&mut w, &ws.points, enc).and_then(|_| w.flush()),
        )?;
    }
    if let Some(p) = &args.csv {
        let mut w = create(p)?;
        finish(p, write_csv(&mut w, &ws.points).and_then(|_| w.flush()))?;
    }
    if let Some(p) = &args.npy {
        let mut w = create(p)?;
        finish(p, write_npy(&mut w, &ws.points).and_then(|_| w.flush()))?;
    }
    Ok(())
}

fn write_pictures(args: &Args, scene: impl FnOnce() -> Scene) -> Result<(), CliError> {
    if args.png.is_none() && args.svg.is_none() {
        return Ok(());
    }
    let scene = scene();
    if let Some(p) = &args.png {
        let mut w = create(p)?;
        scene
            .write_png(&mut w)
            .and_then(|_| w.flush().map_err(|e| e.to_string()))
            .map_err(|e| CliError(format!("writing '{}': {e}", p.display())))?;
    }
    if let Some(p) = &args.svg {
        let mut w = create(p)?;
        scene
            .write_svg(&mut w)
            .and_then(|_| w.flush().map_err(|e| e.to_string()))
            .map_err(|e| CliError(format!("writing '{}': {e}", p.display())))?;
    }
    Ok(())
}

const AXIS: [&str; 3] = ["x", "y", "z"];

fn summary_json(robot: &str, frame: &str, spec: &WorkspaceSpec, ws: &Workspace) -> Value {
    let plane = ws.plane.map(|p| {
        json!({
            "normal_axis": AXIS[p.normal_axis],
            "offset_m": p.offset,
            "pixels": p.pixels,
            "area_m2": p.area,
            "interior_area_m2": p.interior_area,
            "hull_area_m2": p.hull_area,
        })
    });
    let hull = ws.hull.map(
        |h| json!({"volume_m3": h.measure, "vertices": h.vertices, "candidates": h.candidates}),
    );
    let dex = ws.dexterity.as_ref().map(|d| {
        json!({
            "estimate": "Monte Carlo lower bound: fraction of direction bins of the frame's z axis reached in each dexterity voxel",
            "voxel_m": d.spec.voxel,
            "bins": d.spec.bins.count(),
            "bands": d.spec.bins.bands(),
            "bin_solid_angle_sr": d.spec.bins.solid_angle(),
            "angular_resolution_deg": d.spec.bins.resolution_deg(),
            "threshold": d.spec.threshold,
            "reached_cells": d.cells.len(),
            "reachable_volume_m3": d.reachable_volume,
            "dexterous_volume_m3": d.dexterous_volume,
            "mean_coverage": d.mean_coverage,
            "samples_per_cell": d.samples_per_cell,
        })
    });
    json!({
        "robot": robot,
        "frame": frame,
        "point": spec.point,
        "samples": ws.samples,
        "requested_samples": ws.requested,
        "seed": ws.seed,
        "bounding_box": {"min": ws.bbox[0], "max": ws.bbox[1]},
        "reach": {"min_m": ws.reach[0], "max_m": ws.reach[1]},
        "reach_bound_m": ws.bound,
        "voxel": {
            "size_m": ws.voxel,
            "cells": ws.cells.len(),
            "volume_m3": ws.voxel_volume,
            "interior_volume_m3": ws.interior_volume,
        },
        "plane": plane,
        "convex_hull": hull,
        "convergence": ws.convergence,
        "until_stable": ws.stability.map(|(t, met)| json!({"tolerance": t, "met": met})),
        "dexterity": dex,
    })
}

fn summary_text(robot: &str, frame: &str, spec: &WorkspaceSpec, ws: &Workspace) -> String {
    let mut s = String::new();
    let f = |v: f64| format!("{v:.4}");
    s += &format!(
        "robot {robot}  frame {frame}  point [{}, {}, {}]\n",
        spec.point[0], spec.point[1], spec.point[2]
    );
    s += &format!("samples         {} (seed {})\n", ws.samples, ws.seed);
    s += &format!(
        "bounding box    x [{}, {}]  y [{}, {}]  z [{}, {}] m\n",
        f(ws.bbox[0][0]),
        f(ws.bbox[1][0]),
        f(ws.bbox[0][1]),
        f(ws.bbox[1][1]),
        f(ws.bbox[0][2]),
        f(ws.bbox[1][2])
    );
    s += &format!(
        "reach           {} .. {} m from the base origin\n",
        f(ws.reach[0]),
        f(ws.reach[1])
    );
    match &ws.plane {
        Some(p) => {
            s += &format!(
                "planar          every sample has {} = {}: the workspace is an area\n",
                AXIS[p.normal_axis],
                f(p.offset)
            );
            s += &format!(
                "area            {} m² by pixel occupancy ({} pixels of {} m)\n",
                f(p.area),
                p.pixels,
                ws.voxel
            );
            s += &format!(
                "                {} m² in pixels with all 4 neighbours occupied; the area lies about between\n",
                f(p.interior_area)
            );
            if let Some(h) = p.hull_area {
                s += &format!("convex hull     {} m² (area)\n", f(h));
            }
        }
        None => {
            s += &format!(
                "voxel volume    {} m³ ({} voxels of {} m)\n",
                f(ws.voxel_volume),
                ws.cells.len(),
                ws.voxel
            );
            s += &format!(
                "                {} m³ in voxels with all 6 neighbours occupied; the volume lies about between\n",
                f(ws.interior_volume)
            );
            match ws.hull {
                Some(h) => {
                    s += &format!(
                        "convex hull     {} m³ ({} vertices)\n",
                        f(h.measure),
                        h.vertices
                    )
                }
                None if spec.hull => {
                    s += "convex hull     none (the samples are flat or too few)\n"
                }
                None => {}
            }
        }
    }
    let unit = if ws.plane.is_some() { "m²" } else { "m³" };
    s += &format!(
        "convergence     samples → voxel {}\n",
        if ws.plane.is_some() { "area" } else { "volume" }
    );
    for c in &ws.convergence {
        s += &format!(
            "  {:>12}  {} {unit}{}\n",
            c.samples,
            f(c.measure),
            c.relative_change
                .map_or(String::new(), |r| format!("  (change {:.2} %)", 100.0 * r))
        );
    }
    if let Some((tol, met)) = ws.stability {
        s += &format!(
            "until stable    tolerance {:.2} %: {}\n",
            100.0 * tol,
            if met {
                format!("met after {} samples", ws.samples)
            } else {
                format!("not met within {} samples", ws.requested)
            }
        );
    }
    if let Some(d) = &ws.dexterity {
        s += &format!(
            "dexterity       estimate: {} equal-area bins of the z-axis direction ({:.3} sr, about {:.0}°), voxels of {} m\n",
            d.spec.bins.count(),
            d.spec.bins.solid_angle(),
            d.spec.bins.resolution_deg(),
            d.spec.voxel
        );
        s += &format!(
            "                dexterous volume {} m³ (coverage ≥ {}) of {} m³ reached; mean coverage {:.2}; {:.0} samples per voxel\n",
            f(d.dexterous_volume),
            d.spec.threshold,
            f(d.reachable_volume),
            d.mean_coverage,
            d.samples_per_cell
        );
        s += "                (a lower bound: more samples can only reach more bins)\n";
    }
    s
}

/// One DH parameter set by `--set`.
#[derive(Clone, Debug)]
struct Param {
    field: &'static str,
    row: usize,
    values: Vec<f64>,
    text: String,
}

fn parse_set(s: &str, table: &DhTable, deg: bool) -> Result<Param, CliError> {
    let (name, vals) = s.split_once('=').ok_or_else(|| {
        CliError(format!(
            "--set '{s}': expected PARAM=V1,V2,..., e.g. a2=0.40,0.45"
        ))
    })?;
    let name = name.trim();
    let digits = name.trim_start_matches(|c: char| c.is_ascii_alphabetic());
    let letters = &name[..name.len() - digits.len()];
    let field = match letters {
        "a" => "a",
        "d" => "d",
        "alpha" => "alpha",
        "theta" => "theta",
        _ => {
            return Err(CliError(format!(
            "--set '{name}': the parameter must be a, d, alpha or theta followed by a row number"
        )))
        }
    };
    let sub: usize = digits
        .parse()
        .map_err(|_| CliError(format!("--set '{name}': no subscript after '{letters}'")))?;
    // Craig's a_{i-1} and alpha_{i-1} sit in row i.
    let shift = table.convention == Convention::Modified && (field == "a" || field == "alpha");
    let row = if shift { sub + 1 } else { sub };
    let n = table.rows.len();
    if row == 0 || row > n {
        let valid = if shift {
            format!("0 to {}", n - 1)
        } else {
            format!("1 to {n}")
        };
        return Err(CliError(format!(
            "--set '{name}': {} DH has no {letters}{sub} for {n} joints ({letters} subscripts {valid})",
            table.convention.as_str()
        )));
    }
    let mut values = super::parse_values(vals, &format!("--set {name}"))?;
    if values.is_empty() {
        return Err(CliError(format!("--set '{name}': no values")));
    }
    if deg && (field == "alpha" || field == "theta") {
        for v in &mut values {
            *v = v.to_radians();
        }
    }
    Ok(Param {
        field,
        row,
        values,
        text: name.to_string(),
    })
}

fn apply(table: &mut DhTable, p: &Param, v: f64) {
    let r = &mut table.rows[p.row - 1];
    match p.field {
        "a" => r.a = v,
        "d" => r.d = v,
        "alpha" => r.alpha = v,
        _ => r.theta = v,
    }
}

fn compare(args: &Args, name: &str, table: &DhTable, out: &mut impl Write) -> CliResult {
    let params: Vec<Param> = args
        .set
        .iter()
        .map(|s| parse_set(s, table, args.deg))
        .collect::<Result<_, _>>()?;
    // Every combination, the last --set varying fastest.
    let mut combos: Vec<Vec<f64>> = vec![Vec::new()];
    for p in &params {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                p.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push(*v);
                    c
                })
            })
            .collect();
    }
    if combos.len() > 64 {
        return Err(CliError(format!(
            "--set gives {} variants; at most 64 are compared",
            combos.len()
        )));
    }
    // One voxel size for every variant, so that volumes compare.
    let base_model = table.to_model()?;
    let (base_spec, frame_name) = build_spec(args, &base_model, true)?;
    let mut results: Vec<(String, Workspace)> = Vec::new();
    for combo in &combos {
        let mut t = table.clone();
        let mut label = Vec::new();
        for (p, v) in params.iter().zip(combo) {
            apply(&mut t, p, *v);
            let shown = if args.deg && (p.field == "alpha" || p.field == "theta") {
                v.to_degrees()
            } else {
                *v
            };
            label.push(format!("{}={shown}", p.text));
        }
        let label = label.join(" ");
        let model = t.to_model().map_err(|e| format!("variant {label}: {e}"))?;
        let (mut spec, _) = build_spec(args, &model, true)?;
        spec.voxel = base_spec.voxel;
        spec.dexterity = base_spec.dexterity;
        spec.keep_points = args.png.is_some() || args.svg.is_some();
        let ws = sample(args, &model, &spec)?;
        results.push((label, ws));
    }
    let heading = format!("{name} designs, frame {frame_name}");
    write_pictures(args, || {
        let refs: Vec<(String, &Workspace)> = results.iter().map(|(l, w)| (l.clone(), w)).collect();
        compare_sheet(&heading, &refs)
    })?;
    match args.format {
        Format::Json => {
            let rows: Vec<Value> = results
                .iter()
                .map(|(label, ws)| {
                    json!({
                        "variant": label,
                        "samples": ws.samples,
                        "voxel_volume_m3": ws.voxel_volume,
                        "area_m2": ws.plane.map(|p| p.area),
                        "hull_volume_m3": ws.hull.map(|h| h.measure),
                        "reach_min_m": ws.reach[0],
                        "reach_max_m": ws.reach[1],
                        "dexterous_volume_m3": ws.dexterity.as_ref().map(|d| d.dexterous_volume),
                    })
                })
                .collect();
            let dex = base_spec.dexterity.map(
                |d| json!({"voxel_m": d.voxel, "bins": d.bins.count(), "threshold": d.threshold}),
            );
            let doc = json!({
                "robot": name,
                "frame": frame_name,
                "convention": table.convention.as_str(),
                "subscripts": if table.convention == Convention::Modified {
                    "Craig's: a_i and alpha_i in row i+1, d_i and theta_i in row i"
                } else {
                    "a_i, alpha_i, d_i, theta_i in row i"
                },
                "voxel_m": base_spec.voxel,
                "dexterity": dex,
                "variants": rows,
            });
            writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => {
            writeln!(
                out,
                "{name} ({} DH), frame {frame_name}, {} samples per variant, voxel {} m",
                table.convention.as_str(),
                args.samples,
                base_spec.voxel
            )?;
            if table.convention == Convention::Modified {
                writeln!(
                    out,
                    "subscripts are Craig's: a_i and alpha_i are in row i+1, d_i and theta_i in row i"
                )?;
            }
            if let Some(d) = base_spec.dexterity {
                writeln!(
                    out,
                    "dexterous: coverage ≥ {} of {} z-axis bins in {} m voxels (estimate)",
                    d.threshold,
                    d.bins.count(),
                    d.voxel
                )?;
            }
            let w = results.iter().map(|r| r.0.len()).max().unwrap_or(7).max(7);
            let planar = results.iter().any(|r| r.1.plane.is_some());
            let (vh, hh) = if planar {
                ("area m²", "hull m²")
            } else {
                ("volume m³", "hull m³")
            };
            writeln!(
                out,
                "{:<w$}  {:>10}  {:>10}  {:>9}  {:>9}  {:>13}",
                "variant", vh, hh, "reach min", "reach max", "dexterous m³"
            )?;
            for (label, ws) in &results {
                let (v, h) = match &ws.plane {
                    Some(p) => (p.area, p.hull_area),
                    None => (ws.voxel_volume, ws.hull.map(|h| h.measure)),
                };
                writeln!(
                    out,
                    "{:<w$}  {:>10.4}  {:>10}  {:>9.4}  {:>9.4}  {:>13}",
                    label,
                    v,
                    h.map_or("-".to_string(), |h| format!("{h:.4}")),
                    ws.reach[0],
                    ws.reach[1],
                    ws.dexterity
                        .as_ref()
                        .map_or("-".to_string(), |d| format!("{:.4}", d.dexterous_volume))
                )?;
            }
        }
    }
    Ok(())
}
