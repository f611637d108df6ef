//! `fkin workspace`: Monte Carlo reachable and dexterous workspace, point
//! clouds, pictures and the comparison of DH design variants.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use fkin::dh::{Convention, DhTable};
use fkin::model::VariableKind;
use fkin::workspace::cloud::{CloudFormat, CloudWriter, PlyEncoding};
use fkin::workspace::{
    analyse_into, default_voxel, sampling_ranges, DexteritySpec, DirectionBins, PointSink,
    Workspace, WorkspaceSpec,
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
    #[arg(allow_negative_numbers = true, long, value_name = "N", default_value = "1e6", value_parser = parse_count)]
    samples: u64,
    /// Random seed: the same seed gives the same samples on any number of threads.
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "N",
        default_value_t = 0
    )]
    seed: u64,
    /// Worker threads (default: one per core).
    #[arg(allow_negative_numbers = true, long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1024))]
    threads: Option<u64>,
    /// Sampling range of one joint variable, overriding its limits (radians
    /// and metres; degrees for angles with --deg). Repeatable.
    #[arg(long = "range", value_name = "NAME=LO:HI", allow_hyphen_values = true)]
    ranges: Vec<String>,
    /// Read angles of --range and --set in degrees.
    #[arg(long)]
    deg: bool,
    /// Voxel edge in metres (default: a round value of about 1/40 of the
    /// workspace's extent, from a pilot run's bounding box; independent of
    /// --samples).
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
    /// Dexterity voxel edge in metres, a whole multiple of --voxel
    /// (default: 2 × --voxel).
    #[arg(long, allow_hyphen_values = true, value_name = "SIZE")]
    dex_voxel: Option<f64>,
    /// Bands of the direction sphere: 2·B² equal-area bins (1 to 5;
    /// default 4).
    #[arg(allow_negative_numbers = true, long, value_name = "B")]
    dex_bands: Option<u32>,
    /// Coverage (fraction of direction bins) from which a voxel is dexterous
    /// (default 0.5).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    dexterous_threshold: Option<f64>,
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

/// The outputs of a run, checked before any sampling.
struct Outputs {
    /// Each cloud's format, destination, and its option and path as given.
    clouds: Vec<(CloudFormat, Dest, String)>,
    /// The pictures, with their option and path as given.
    png: Option<(crate::output::Pending, String)>,
    svg: Option<(crate::output::Pending, String)>,
    /// Some output is standard output: the summary goes to stderr.
    stdout_taken: bool,
    /// Warnings about the outputs (already on stderr), for the summary.
    warnings: Vec<String>,
}

/// Where a cloud goes.
enum Dest {
    File(crate::output::Writer),
    Stdout,
}

fn prepare_outputs(args: &Args) -> Result<Outputs, CliError> {
    let inputs: Vec<&Path> = [
        &args.robot.dh,
        &args.robot.poe,
        &args.robot.urdf,
        &args.robot.mjcf,
        &args.robot.sdf,
    ]
    .into_iter()
    .flatten()
    .map(PathBuf::as_path)
    .collect();
    let ply_format = CloudFormat::Ply(if args.ply_ascii {
        PlyEncoding::Ascii
    } else {
        PlyEncoding::BinaryLittleEndian
    });
    let named: Vec<(&str, &Path, Option<CloudFormat>)> = [
        ("--ply", &args.ply, Some(ply_format)),
        ("--csv", &args.csv, Some(CloudFormat::Csv)),
        ("--npy", &args.npy, Some(CloudFormat::Npy)),
        ("--png", &args.png, None),
        ("--svg", &args.svg, None),
    ]
    .into_iter()
    .filter_map(|(o, p, f)| p.as_deref().map(|p| (o, p, f)))
    .collect();
    let list: Vec<(&str, &Path)> = named.iter().map(|(o, p, _)| (*o, *p)).collect();
    let pending = crate::output::prepare(&inputs, &list)?;
    // Each option writes one format: a name that says another is kept (the
    // option is explicit) but would mislead whoever opens the file.
    let mut warnings = Vec::new();
    for (option, path) in &list {
        let want = &option[2..];
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        // (A pipe or device, `/dev/stdout`, has no name to say it.)
        if !crate::source::is_stream(path) && ext.as_deref() != Some(want) {
            let w = format!(
                "{option} {} gets a .{want} file, which its name does not say; name it .{want}",
                path.display()
            );
            warnln!("fkin: warning: {w}");
            warnings.push(w);
        }
    }
    let mut out = Outputs {
        clouds: Vec::new(),
        png: None,
        svg: None,
        stdout_taken: false,
        warnings,
    };
    for ((option, path, format), p) in named.into_iter().zip(pending) {
        let stdout = path == Path::new("-");
        out.stdout_taken |= stdout;
        match (format, option) {
            (Some(f), _) => {
                let dest = if stdout {
                    Dest::Stdout
                } else {
                    Dest::File(p.writer()?)
                };
                out.clouds
                    .push((f, dest, format!("{option} {}", path.display())));
            }
            (None, "--png") => out.png = Some((p, format!("--png {}", path.display()))),
            (None, _) => out.svg = Some((p, format!("--svg {}", path.display()))),
        }
    }
    Ok(out)
}

/// Sends each round's points to the thread that writes the clouds.
struct ChannelSink(mpsc::SyncSender<Msg>);

enum Msg {
    Begin(u64),
    Points(Vec<[f64; 3]>),
}

impl PointSink for ChannelSink {
    fn begin(&mut self, count: u64) -> std::io::Result<()> {
        self.0
            .send(Msg::Begin(count))
            .map_err(|_| std::io::Error::other("cloud writer stopped"))
    }
    fn points(&mut self, points: &[[f64; 3]]) -> std::io::Result<()> {
        self.0
            .send(Msg::Points(points.to_vec()))
            .map_err(|_| std::io::Error::other("cloud writer stopped"))
    }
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
    let (spec, frame_name, mut said) = build_spec(args, &robot.model, false)?;
    let outputs = prepare_outputs(args)?;
    let Outputs {
        clouds,
        png,
        svg,
        stdout_taken,
        warnings,
    } = outputs;
    said.extend(warnings);
    let (ws, ready) = sample_with_clouds(args, &robot.model, &spec, clouds, out)?;
    let heading = format!("{} workspace, frame {frame_name}", robot.name);
    // Every output is written before any is put in place: a picture that
    // cannot be written leaves no point cloud behind.
    let pictures = write_pictures(png, svg, || workspace_sheet(&heading, &ws))?;
    for r in ready.into_iter().chain(pictures) {
        r.commit(out)?;
    }
    for w in &ws.warnings {
        warnln!("fkin: warning: {w}");
    }
    let text = match args.format {
        Format::Json => {
            let mut doc = summary_json(&robot.name, &frame_name, &robot.model, &spec, &ws);
            // The options' warnings first, as on stderr.
            if let Some(Value::Array(list)) = doc.get_mut("warnings") {
                let mut all: Vec<Value> = said.iter().map(|w| Value::from(w.as_str())).collect();
                all.append(list);
                *list = all;
            }
            format!("{}\n", serde_json::to_string_pretty(&doc)?)
        }
        Format::Text => {
            let mut text = summary_text(&robot.name, &frame_name, &robot.model, &spec, &ws);
            let n = said.len() + ws.warnings.len();
            if n > 0 {
                text += &format!("warnings        {n} (on stderr)\n");
            }
            text
        }
    };
    if stdout_taken {
        warn_print!("{text}");
    } else {
        write!(out, "{text}")?;
    }
    Ok(())
}

fn build_spec(
    args: &Args,
    model: &Model,
    force_dexterity: bool,
) -> Result<(WorkspaceSpec, String, Vec<String>), CliError> {
    let frame = match &args.frame {
        None => super::default_end_effector(model),
        Some(name) => super::lookup_frame(model, model.name(), name)?,
    };
    let frame_name = model.frame_label(frame);
    let point = match &args.point {
        None => [0.0; 3],
        Some(text) => {
            let v = super::parse_values(text, "--point")?;
            let max = fkin::workspace::MAX_REACH;
            if let Some(c) = v.iter().find(|c| c.abs() > max) {
                return Err(CliError(format!(
                    "--point '{text}': {} m is beyond {max:e} m; give the point's offset from its frame in metres",
                    fkin::dh::short_number(*c)
                )));
            }
            <[f64; 3]>::try_from(v.as_slice())
                .map_err(|_| CliError(format!("--point needs 3 values (x,y,z), got {}", v.len())))?
        }
    };
    let mut overrides = Vec::new();
    let mut said = Vec::new();
    for r in &args.ranges {
        let o = super::parse_range(r, model, args.deg, "--range", &mut said)?;
        if overrides.iter().any(|p: &(String, f64, f64)| p.0 == o.0) {
            return Err(CliError(format!(
                "--range {} is given twice; give each variable's range once",
                o.0
            )));
        }
        overrides.push(o);
    }
    let ranges = sampling_ranges(model, &overrides)?;
    if !(args.dexterity || force_dexterity) {
        let given: Vec<&str> = [
            ("--dex-voxel", args.dex_voxel.is_some()),
            ("--dex-bands", args.dex_bands.is_some()),
            ("--dexterous-threshold", args.dexterous_threshold.is_some()),
        ]
        .into_iter()
        .filter_map(|(name, set)| set.then_some(name))
        .collect();
        if !given.is_empty() {
            return Err(CliError(format!(
                "{} set{} the dexterity estimate, which is off: add --dexterity",
                given.join(", "),
                if given.len() == 1 { "s" } else { "" }
            )));
        }
    }
    let dexterity = if args.dexterity || force_dexterity {
        let bands = args.dex_bands.unwrap_or(4);
        let bins = DirectionBins::new(bands).ok_or_else(|| {
            CliError(format!(
                "--dex-bands must be 1 to {}, got {}",
                fkin::workspace::dexterity::MAX_BANDS,
                bands
            ))
        })?;
        Some(DexteritySpec {
            factor: 2,
            bins,
            threshold: args.dexterous_threshold.unwrap_or(0.5),
        })
    } else {
        None
    };
    let mut spec = WorkspaceSpec {
        frame,
        point,
        ranges,
        samples: args.samples,
        seed: args.seed,
        voxel: args.voxel.unwrap_or(1.0),
        until_stable: args.until_stable,
        keep_points: false,
        hull: !args.no_hull,
        dexterity,
        density: args.png.is_some() || args.svg.is_some(),
        threads: args.threads.map(|t| t as usize),
    };
    if args.voxel.is_none() {
        spec.voxel = default_voxel(model, &spec)?;
    }
    if let (Some(d), Some(size)) = (&mut spec.dexterity, args.dex_voxel) {
        d.factor = dex_factor(size, spec.voxel)?;
    }
    fkin::workspace::check(model, &spec)?;
    for w in &said {
        warnln!("fkin: warning: {w}");
    }
    Ok((spec, frame_name, said))
}

/// `--dex-voxel SIZE` as a whole multiple of the voxel.
fn dex_factor(size: f64, voxel: f64) -> Result<u32, CliError> {
    let k = (size / voxel).round();
    let whole = size.is_finite() && size > 0.0 && (1.0..=64.0).contains(&k);
    if !whole || (k * voxel - size).abs() > 1e-9 * size {
        // The multiples on either side (a finer dexterity voxel holds fewer
        // samples, so the one above is often the one to take).
        let ratio = if size.is_finite() { size / voxel } else { 64.0 };
        let (below, above) = (
            ratio.floor().clamp(1.0, 64.0),
            ratio.ceil().clamp(1.0, 64.0),
        );
        let near = if below == above {
            fkin::dh::short_number(below * voxel).to_string()
        } else {
            format!(
                "{} or {}",
                fkin::dh::short_number(below * voxel),
                fkin::dh::short_number(above * voxel)
            )
        };
        return Err(CliError(format!(
            "--dex-voxel {size} must be a whole multiple (1 to 64) of the voxel {voxel} m, so \
             that dexterity voxels are unions of reached voxels; e.g. --dex-voxel {near}"
        )));
    }
    Ok(k as u32)
}

fn sample_with_clouds(
    args: &Args,
    model: &Model,
    spec: &WorkspaceSpec,
    clouds: Vec<(CloudFormat, Dest, String)>,
    out: &mut dyn Write,
) -> Result<(Workspace, Vec<crate::output::Ready>), CliError> {
    if clouds.is_empty() {
        return Ok((sample(args, model, spec, None)?, Vec::new()));
    }
    let names: Vec<String> = clouds.iter().map(|(_, _, n)| n.clone()).collect();
    let mut writers: Vec<CloudWriter<DestWriter>> = clouds
        .into_iter()
        .map(|(f, d, _)| CloudWriter::new(f, DestWriter(d, Vec::new())))
        .collect();
    let (tx, rx) = mpsc::sync_channel::<Msg>(4);
    let mut failed: Option<CliError> = None;
    let ws = std::thread::scope(|scope| {
        let worker = scope.spawn(move || {
            let mut sink = ChannelSink(tx);
            sample(args, model, spec, Some(&mut sink))
        });
        for msg in rx {
            if failed.is_some() {
                continue;
            }
            for (w, name) in writers.iter_mut().zip(&names) {
                let r = match &msg {
                    Msg::Begin(n) => w.begin(*n),
                    Msg::Points(p) => w.points(p),
                };
                if let Err(e) = r {
                    failed = Some(CliError(format!("writing the point cloud of {name}: {e}")));
                    break;
                }
                // Standard output: flush each round, so memory stays bounded.
                if let Err(e) = w_flush_stdout(w, out) {
                    failed = Some(e);
                    break;
                }
            }
        }
        worker
            .join()
            .unwrap_or_else(|_| Err(CliError("internal: the sampling thread failed".into())))
    });
    if let Some(e) = failed {
        return Err(e);
    }
    let ws = ws?;
    let mut ready = Vec::new();
    for (w, name) in writers.into_iter().zip(&names) {
        let dest = w
            .finish()
            .map_err(|e| CliError(format!("writing the point cloud of {name}: {e}")))?;
        match dest.0 {
            Dest::File(w) => ready.push(w.ready()?),
            Dest::Stdout => out.write_all(&dest.1).map_err(stdout_error)?,
        }
    }
    Ok((ws, ready))
}

/// A cloud destination: a checked file, or standard output buffered per round.
struct DestWriter(Dest, Vec<u8>);

impl Write for DestWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.0 {
            Dest::File(w) => w.write(buf),
            Dest::Stdout => self.1.write(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.0 {
            Dest::File(w) => w.flush(),
            Dest::Stdout => Ok(()),
        }
    }
}

/// A failed write of a cloud to standard output; a reader that closed the
/// pipe (`| head`) took what it wanted, and the run ends quietly.
fn stdout_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        CliError(crate::BROKEN_PIPE.to_string())
    } else {
        CliError(format!("writing standard output: {e}"))
    }
}

fn w_flush_stdout(w: &mut CloudWriter<DestWriter>, out: &mut dyn Write) -> Result<(), CliError> {
    let d = w.get_mut();
    if let Dest::Stdout = d.0 {
        out.write_all(&d.1).map_err(stdout_error)?;
        d.1.clear();
    }
    Ok(())
}

fn sample(
    args: &Args,
    model: &Model,
    spec: &WorkspaceSpec,
    sink: Option<&mut dyn PointSink>,
) -> Result<Workspace, CliError> {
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
    // Without a terminal there is no bar: a long run says once, after two
    // seconds, about how long it will take.
    let start = std::time::Instant::now();
    let told = std::sync::atomic::AtomicBool::new(args.quiet || show);
    let progress = |n: u64| {
        if let Some(pb) = &bar {
            pb.set_position(n);
        }
        let elapsed = start.elapsed().as_secs_f64();
        if n > 0 && elapsed >= 2.0 && !told.swap(true, std::sync::atomic::Ordering::Relaxed) {
            let total = elapsed * spec.samples as f64 / n as f64;
            if total > 60.0 {
                warnln!(
                    "fkin: note: {} samples take about {} at the rate so far; \
                     Ctrl-C stops the run (fewer --samples, or --until-stable TOL, end it sooner)",
                    if spec.samples >= 1_000_000 {
                        format!("{:e}", spec.samples as f64)
                    } else {
                        spec.samples.to_string()
                    },
                    super::about_duration(total)
                );
            }
        }
    };
    let ws = analyse_into(model, spec, &progress, sink);
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    Ok(ws?)
}

/// The pictures, written but not yet in place (see [`crate::output::Ready`]).
fn write_pictures(
    png: Option<(crate::output::Pending, String)>,
    svg: Option<(crate::output::Pending, String)>,
    scene: impl FnOnce() -> Scene,
) -> Result<Vec<crate::output::Ready>, CliError> {
    let mut ready = Vec::new();
    if png.is_none() && svg.is_none() {
        return Ok(ready);
    }
    let scene = scene();
    // Named as the clouds' errors are: the option and the path given.
    fn named(what: &str) -> impl Fn(CliError) -> CliError + '_ {
        move |CliError(e)| CliError(format!("writing the picture of {what}: {e}"))
    }
    if let Some((p, what)) = png {
        let mut bytes = Vec::new();
        scene.write_png(&mut bytes).map_err(CliError)?;
        ready.push(p.ready(&bytes).map_err(named(&what))?);
    }
    if let Some((p, what)) = svg {
        let mut bytes = Vec::new();
        scene.write_svg(&mut bytes).map_err(CliError)?;
        ready.push(p.ready(&bytes).map_err(named(&what))?);
    }
    Ok(ready)
}

const AXIS: [&str; 3] = ["x", "y", "z"];

/// `v` with four significant digits, in plain notation where that reads
/// well and in scientific notation for very small or large values.
pub fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mut e = v.abs().log10().floor();
    // 0.99996 rounds to 1.000, not 1.0000 (five digits): the exponent of
    // the rounded value.
    let decimals = |e: f64| (3.0 - e).max(0.0) as usize;
    if (-3.0..5.0).contains(&e) {
        let rounded: f64 = format!("{v:.*}", decimals(e)).parse().unwrap_or(v);
        if rounded.abs() >= 10f64.powf(e + 1.0) {
            e += 1.0;
        }
    }
    if (-3.0..5.0).contains(&e) {
        format!("{v:.*}", decimals(e))
    } else {
        format!("{v:.3e}")
    }
}

fn range_text(model: &Model, k: usize, r: (f64, f64)) -> String {
    let v = &model.variables()[k];
    let limited = v.lower.is_finite() && v.upper.is_finite();
    let source = if limited && (r.0, r.1) == (v.lower, v.upper) {
        "limits"
    } else if !limited
        && v.kind == VariableKind::Angle
        && r == (-std::f64::consts::PI, std::f64::consts::PI)
    {
        "no limits: a full turn"
    } else {
        "--range"
    };
    match v.kind {
        VariableKind::Angle => format!(
            "{:<10} [{}, {}] rad = [{:.1}°, {:.1}°] ({source})",
            v.name,
            sig(r.0),
            sig(r.1),
            r.0.to_degrees(),
            r.1.to_degrees()
        ),
        _ => format!("{:<10} [{}, {}] m ({source})", v.name, sig(r.0), sig(r.1)),
    }
}

fn summary_json(
    robot: &str,
    frame: &str,
    model: &Model,
    spec: &WorkspaceSpec,
    ws: &Workspace,
) -> Value {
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
            "voxel_m": d.voxel,
            "bins": d.spec.bins.count(),
            "bands": d.spec.bins.bands(),
            "bin_solid_angle_sr": d.spec.bins.solid_angle(),
            "angular_resolution_deg": d.spec.bins.resolution_deg(),
            "threshold": d.spec.threshold,
            "reached_cells": d.cells.len(),
            "reachable_volume_m3": ws.plane.is_none().then_some(ws.voxel_volume),
            "dexterous_volume_m3": d.dexterous_volume,
            "mean_coverage": d.mean_coverage,
            "samples_per_cell": d.samples_per_cell,
        })
    });
    let ranges: Vec<Value> = model
        .variables()
        .iter()
        .zip(&ws.ranges)
        .filter(|(v, _)| v.kind != VariableKind::Quaternion)
        .map(|(v, r)| {
            json!({
                "name": v.name,
                "unit": if v.kind == VariableKind::Angle { "rad" } else { "m" },
                "lo": r.0,
                "hi": r.1,
                "limited": v.lower.is_finite() && v.upper.is_finite(),
            })
        })
        .collect();
    json!({
        "robot": robot,
        "frame": frame,
        "point": spec.point,
        "samples": ws.samples,
        "requested_samples": ws.requested,
        "seed": ws.seed,
        "ranges": ranges,
        "bounding_box": {"min": ws.bbox[0], "max": ws.bbox[1]},
        "reach": {"min_m": ws.reach[0], "max_m": ws.reach[1]},
        "reach_bound_m": ws.bound,
        "voxel": {
            "size_m": ws.voxel,
            "cells": ws.voxels.count(),
            // A planar workspace has an area (`plane`), not a volume.
            "volume_m3": ws.plane.is_none().then_some(ws.voxel_volume),
            "interior_volume_m3": ws.plane.is_none().then_some(ws.interior_volume),
        },
        "plane": plane,
        "convex_hull": hull,
        "convergence": ws.convergence.iter().map(|c| json!({
            "samples": c.samples,
            "cells": c.cells,
            "measure": c.measure,
            "relative_change": c.relative_change,
        })).collect::<Vec<_>>(),
        "until_stable": ws.stability.map(|(t, met)| json!({"tolerance": t, "met": met})),
        "dexterity": dex,
        "warnings": ws.warnings.iter().map(ToString::to_string).collect::<Vec<_>>(),
    })
}

fn summary_text(
    robot: &str,
    frame: &str,
    model: &Model,
    spec: &WorkspaceSpec,
    ws: &Workspace,
) -> String {
    let mut s = String::new();
    let f = sig;
    s += &format!(
        "robot {robot}  frame {frame}  point [{}, {}, {}]\n",
        spec.point[0], spec.point[1], spec.point[2]
    );
    s += &format!("samples         {} (seed {})\n", ws.samples, ws.seed);
    let vars: Vec<usize> = (0..model.nq())
        .filter(|&k| model.variables()[k].kind != VariableKind::Quaternion)
        .collect();
    let moves = fkin::workspace::moving_variables(model, spec.frame);
    for (i, &k) in vars.iter().enumerate() {
        s += &format!(
            "{}{}{}\n",
            if i == 0 {
                "sampled         "
            } else {
                "                "
            },
            range_text(model, k, ws.ranges[k]),
            if moves.get(k).copied().unwrap_or(true) {
                ""
            } else {
                "  (cannot move the frame)"
            }
        );
    }
    if vars.len() < model.nq() {
        s += "                floating orientation: uniform over all rotations\n";
    }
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
                "                {} m² in pixels with all 4 neighbours occupied; the area lies between this and the one above\n",
                f(p.interior_area)
            );
            if let Some(h) = p.hull_area {
                s += &format!("convex hull     {} m² (area)\n", f(h));
            }
        }
        None => {
            s += &format!(
                "voxel volume    {} m³ ({} of {} m)\n",
                f(ws.voxel_volume),
                crate::format::counted(
                    usize::try_from(ws.voxels.count()).unwrap_or(usize::MAX),
                    "voxel",
                    "voxels"
                ),
                ws.voxel
            );
            s += &format!(
                "                {} m³ in voxels with all 6 neighbours occupied; the volume lies between this and the one above\n",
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
            fkin::dh::people_number(d.voxel, 6)
        );
        // A planar workspace has an area: the dexterous share of its
        // voxels, of the area reached.
        let (what, dexterous, reached, unit) = match &ws.plane {
            Some(p) if ws.voxel_volume > 0.0 => (
                "area",
                d.dexterous_volume / ws.voxel_volume * p.area,
                p.area,
                "m²",
            ),
            _ => ("volume", d.dexterous_volume, ws.voxel_volume, "m³"),
        };
        s += &format!(
            "                dexterous {what} {} {unit} (coverage ≥ {}) of the {} {unit} reached, both counted on the {} m voxels; mean coverage {:.2}; {:.0} samples per dexterity voxel\n",
            f(dexterous),
            d.spec.threshold,
            f(reached),
            ws.voxel,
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
    let angle = field == "alpha" || field == "theta";
    if deg && angle {
        for v in &mut values {
            *v = v.to_radians();
        }
    }
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if angle && !deg && largest > std::f64::consts::TAU {
        warnln!(
            "fkin: warning: --set '{s}' is read in radians (up to {}°): add --deg if you meant degrees",
            fkin::dh::people_number(largest.to_degrees(), 1)
        );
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
    // Two --set of one parameter: the last would silently win.
    for (i, p) in params.iter().enumerate() {
        if let Some(q) = params[..i]
            .iter()
            .find(|q| q.field == p.field && q.row == p.row)
        {
            return Err(CliError(format!(
                "--set {} and --set {} set the same parameter; give its values once (--set {}=V1,V2,...)",
                q.text, p.text, p.text
            )));
        }
    }
    let count = params
        .iter()
        .try_fold(1usize, |n, p| n.checked_mul(p.values.len()))
        .unwrap_or(usize::MAX);
    if count > 64 {
        return Err(CliError(format!(
            "--set gives {} variants; at most 64 are compared",
            if count == usize::MAX {
                "too many".to_string()
            } else {
                count.to_string()
            }
        )));
    }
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
    let Outputs {
        png,
        svg,
        stdout_taken,
        ..
    } = prepare_outputs(args)?;
    // One voxel size for every variant, so that volumes compare.
    let base_model = table.to_model()?;
    let (base_spec, frame_name, _) = build_spec(args, &base_model, true)?;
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
            label.push(format!("{}={}", p.text, fkin::dh::short_number(shown)));
        }
        let label = label.join(" ");
        let model = t.to_model().map_err(|e| format!("variant {label}: {e}"))?;
        let (mut spec, _, _) = build_spec(args, &model, true)?;
        spec.voxel = base_spec.voxel;
        spec.dexterity = base_spec.dexterity;
        fkin::workspace::check(&model, &spec).map_err(|e| format!("variant {label}: {e}"))?;
        let ws = sample(args, &model, &spec, None)?;
        for w in &ws.warnings {
            warnln!("fkin: warning: variant {label}: {w}");
        }
        results.push((label, ws));
    }
    let heading = format!("{name} designs, frame {frame_name}");
    for r in write_pictures(png, svg, || {
        let refs: Vec<(String, &Workspace)> = results.iter().map(|(l, w)| (l.clone(), w)).collect();
        compare_sheet(&heading, &refs)
    })? {
        r.commit(out)?;
    }
    let mut text = String::new();
    match args.format {
        Format::Json => {
            use std::fmt::Write as _;
            let rows: Vec<Value> = results
                .iter()
                .map(|(label, ws)| {
                    json!({
                        "variant": label,
                        "samples": ws.samples,
                        "planar": ws.plane.is_some(),
                        "voxel_volume_m3": ws.plane.is_none().then_some(ws.voxel_volume),
                        "area_m2": ws.plane.map(|p| p.area),
                        "hull_area_m2": ws.plane.and_then(|p| p.hull_area),
                        "hull_volume_m3": ws.hull.map(|h| h.measure),
                        "reach_min_m": ws.reach[0],
                        "reach_max_m": ws.reach[1],
                        "dexterous_volume_m3": ws.dexterity.as_ref().map(|d| d.dexterous_volume),
                    })
                })
                .collect();
            let dex = base_spec.dexterity.map(
                |d| json!({"voxel_m": base_spec.voxel * f64::from(d.factor), "bins": d.bins.count(), "threshold": d.threshold}),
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
                "samples_per_variant": args.samples,
                "variants": rows,
            });
            writeln!(text, "{}", serde_json::to_string_pretty(&doc)?)?;
        }
        Format::Text => {
            use std::fmt::Write as _;
            writeln!(
                text,
                "{name} ({} DH), frame {frame_name}, {} samples per variant, voxel {} m",
                table.convention.as_str(),
                args.samples,
                base_spec.voxel
            )?;
            if table.convention == Convention::Modified {
                writeln!(
                    text,
                    "subscripts are Craig's: a_i and alpha_i are in row i+1, d_i and theta_i in row i"
                )?;
            }
            if let Some(d) = base_spec.dexterity {
                writeln!(
                    text,
                    "dexterous: coverage ≥ {} of {} z-axis bins in {} m voxels (estimate)",
                    d.threshold,
                    d.bins.count(),
                    fkin::dh::people_number(base_spec.voxel * f64::from(d.factor), 6)
                )?;
            }
            let w = results.iter().map(|r| r.0.len()).max().unwrap_or(7).max(7);
            // Each row carries its own unit: a planar variant is an area.
            writeln!(
                text,
                "{:<w$}  {:>13}  {:>13}  {:>9}  {:>9}  {:>13}",
                "variant", "volume/area", "hull", "reach min", "reach max", "dexterous m³"
            )?;
            for (label, ws) in &results {
                let (v, h, unit) = match &ws.plane {
                    Some(p) => (p.area, p.hull_area, "m²"),
                    None => (ws.voxel_volume, ws.hull.map(|h| h.measure), "m³"),
                };
                writeln!(
                    text,
                    "{:<w$}  {:>13}  {:>13}  {:>9}  {:>9}  {:>13}",
                    label,
                    format!("{} {unit}", sig(v)),
                    h.map_or("-".to_string(), |h| format!("{} {unit}", sig(h))),
                    sig(ws.reach[0]),
                    sig(ws.reach[1]),
                    ws.dexterity
                        .as_ref()
                        .filter(|_| ws.plane.is_none())
                        .map_or("-".to_string(), |d| sig(d.dexterous_volume))
                )?;
            }
        }
    }
    if stdout_taken {
        warn_print!("{text}");
    } else {
        write!(out, "{text}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn four_significant_digits_also_when_rounding_carries() {
        assert_eq!(super::sig(0.99996), "1.000");
        assert_eq!(super::sig(0.12344), "0.1234");
        assert_eq!(super::sig(9.99951), "10.00");
        assert_eq!(super::sig(99999.6), "1.000e5");
        assert_eq!(super::sig(-0.0099996), "-0.01000");
        assert_eq!(super::sig(2.5), "2.500");
    }
}
