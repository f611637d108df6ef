//! `fkin bench`: how long forward kinematics takes for the user's robot.

use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use fkin::{forward_kinematics, forward_kinematics_frames, Data};

use crate::source::RobotArgs;
use crate::CliResult;

/// Options of `fkin bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Number of timed runs; the median is reported.
    #[arg(allow_negative_numbers = true, long, default_value = "31", value_parser = super::positive_count("runs", 100_000))]
    runs: usize,
    /// Calls per run.
    #[arg(allow_negative_numbers = true, long, default_value = "10000", value_parser = super::positive_count("calls", 100_000_000))]
    calls: usize,
    /// Also time batched FK over N configurations (default 4096), beside the single call.
    #[arg(allow_negative_numbers = true, long, value_name = "N", num_args = 0..=1, default_missing_value = "4096",
          value_parser = super::positive_count("configurations", 10_000_000))]
    batch: Option<usize>,
    /// The end-effector frame timed by --batch (default: the model's end effector).
    #[arg(long, value_name = "NAME", requires = "batch")]
    frame: Option<String>,
    /// The most the batch may use, to compare instruction sets: `avx512`
    /// (the AVX2 code in AVX-512 registers), `avx2` or `portable` (default:
    /// the best this CPU has).
    #[arg(long, value_enum, value_name = "SET", requires = "batch")]
    simd: Option<Simd>,
    /// Output format: `text`, or `json` with the same figures (the single
    /// call's only: with `--batch`, text only, and `json` is refused).
    #[arg(long, value_enum, default_value_t = crate::cmd::pose::Format::Text, hide_possible_values = true)]
    format: crate::cmd::pose::Format,
}

/// An instruction set of `--simd`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum Simd {
    Avx512,
    Avx2,
    Portable,
}

/// `(median, fastest)` ns per call over `runs` timed runs of `calls` calls.
/// When the first run says the rest will take over a minute, a note on
/// stderr says how long (`what`: the loop timed).
fn median_ns(runs: usize, calls: usize, what: &str, mut f: impl FnMut(usize)) -> (f64, f64) {
    // Warm up caches and branch predictors.
    for i in 0..calls.min(2000) {
        f(i);
    }
    let runs = runs.max(1);
    let mut times: Vec<f64> = Vec::with_capacity(runs);
    for r in 0..runs {
        let t0 = Instant::now();
        for i in 0..calls {
            f(i);
        }
        let elapsed = t0.elapsed();
        if r == 0 {
            let rest = elapsed.as_secs_f64() * (runs - 1) as f64;
            if rest > 60.0 {
                warnln!(
                    "fkin: note: {what}: {runs} timed runs take about {} at this rate; \
                     Ctrl-C stops it (fewer --runs, --calls or --batch end it sooner)",
                    super::about_duration(rest)
                );
            }
        }
        times.push(elapsed.as_nanos() as f64 / calls as f64);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], times[0])
}

/// The frames by kind, as `fkin pose --all` does not list them all: "13
/// links, 12 joint frames" (Panda: 25 frames, of which `pose --all`
/// prints the 13 links).
fn frame_kinds(model: &fkin::Model) -> String {
    use fkin::model::FrameKind;
    let count = |k: FrameKind| model.frames().iter().filter(|f| f.kind == k).count();
    [
        (count(FrameKind::Link), "link", "links"),
        (count(FrameKind::Joint), "joint frame", "joint frames"),
        (
            count(FrameKind::FixedJoint),
            "fixed-joint frame",
            "fixed-joint frames",
        ),
        (count(FrameKind::Tool), "tool frame", "tool frames"),
    ]
    .iter()
    .filter(|(n, _, _)| *n > 0)
    .map(|&(n, one, many)| crate::format::counted(n, one, many))
    .collect::<Vec<_>>()
    .join(", ")
}

/// Why `(median, fastest)` timings may not be worth reading: runs so short
/// that the clock's resolution and the warm-up count, or a median far
/// above the fastest run (a busy machine).
fn noise(runs: usize, calls: usize, timings: &[(f64, f64)]) -> Vec<String> {
    let mut out = Vec::new();
    let shortest = timings
        .iter()
        .map(|t| t.0 * calls as f64)
        .fold(f64::INFINITY, f64::min);
    if shortest < 1e6 {
        out.push(format!(
            "each run takes {:.0} µs, too short to time well: give more --calls (10000 or more)",
            shortest / 1e3
        ));
    }
    if runs < 5 {
        out.push(format!(
            "{runs} timed run{} cannot show how much the timings vary: give --runs 11 or more",
            if runs == 1 { "" } else { "s" }
        ));
    } else if let Some(t) = timings.iter().find(|t| t.0 > 1.5 * t.1) {
        out.push(format!(
            "the median run is {:.1}× the fastest: the machine is busy, so the figures vary; \
             the fastest run is the least disturbed",
            t.0 / t.1
        ));
    }
    out
}

/// Runs `fkin bench`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    if args.format == crate::cmd::pose::Format::Json && args.batch.is_some() {
        return Err(crate::CliError(
            "--batch prints text only; leave out --format json".into(),
        ));
    }
    if let Some(set) = args.simd {
        fkin::simd::limit(Some(match set {
            Simd::Avx512 => fkin::simd::InstructionSet::Avx512,
            Simd::Avx2 => fkin::simd::InstructionSet::Avx2,
            Simd::Portable => fkin::simd::InstructionSet::Portable,
        }));
    }
    let robot = args.robot.load()?;
    let model = &robot.model;
    // The frame is checked before anything is timed or printed.
    let ee = match args.batch {
        Some(_) => Some(super::jacobian::frame(
            model,
            &robot.name,
            args.frame.as_deref(),
        )?),
        None => None,
    };
    let qs = fkin::random::configurations(model, 1024, 42);
    let mut data = Data::new(model);
    // Time the calls only if they succeed (an error path is not the work).
    for q in &qs {
        forward_kinematics_frames(model, &mut data, q)?;
    }
    let calls = args.calls;
    let joints = median_ns(
        args.runs,
        calls,
        &format!("joint FK, {calls} calls a run"),
        |i| {
            let q = &qs[i & 1023];
            let _ = forward_kinematics(black_box(model), &mut data, black_box(q));
            black_box(&data.world_from_joint());
        },
    );
    let frames = median_ns(
        args.runs,
        calls,
        &format!("all-frame FK, {calls} calls a run"),
        |i| {
            let q = &qs[i & 1023];
            let _ = forward_kinematics_frames(black_box(model), &mut data, black_box(q));
            black_box(&data.world_from_frame());
        },
    );
    if args.format == crate::cmd::pose::Format::Json {
        let doc = serde_json::json!({
            "robot": robot.name,
            "nq": model.nq(),
            "moving_joints": model.joints().len() - 1,
            "frames": model.frames().len(),
            "runs": args.runs,
            "calls_per_run": calls,
            "joint_fk_ns": {"median": joints.0, "fastest": joints.1},
            "frame_fk_ns": {"median": frames.0, "fastest": frames.1},
        });
        writeln!(out, "{}", crate::format::json_pretty(&doc))?;
        return Ok(());
    }
    writeln!(
        out,
        "{}: {} joint variables, {} moving joints, {} frames ({})",
        crate::format::printable(&robot.name),
        model.nq(),
        model.joints().len() - 1,
        model.frames().len(),
        frame_kinds(model)
    )?;
    // The fastest run is the one least disturbed by other work on the machine.
    writeln!(
        out,
        "  joint FK      {:8.1} ns per call (fastest run {:.1})",
        joints.0, joints.1
    )?;
    writeln!(
        out,
        "  all-frame FK  {:8.1} ns per call (fastest run {:.1})",
        frames.0, frames.1
    )?;
    writeln!(
        out,
        "  (median of {} runs × {} calls, random q within limits)",
        args.runs, calls
    )?;
    for w in noise(args.runs, calls, &[joints, frames]) {
        warnln!("fkin: warning: {w}");
    }
    if let (Some(n), Some(ee)) = (args.batch, ee) {
        batch(model, ee, n, args.runs, out)?;
    }
    Ok(())
}

/// `--batch N`: ns per configuration and configurations per second on one
/// core, single call and batch, for the end effector and every frame.
/// The output block the batch is timed into: a size that stays in a core's
/// L2 cache.
const OUTPUT_BLOCK_BYTES: usize = 256 * 1024;
/// The smaller block of the second every-frame line: a first-level cache.
const L1_BLOCK_BYTES: usize = 32 * 1024;

/// Configurations per output block of `bytes` for `per` values per
/// configuration (a multiple of the lane count, at least one block of
/// lanes).
fn block_rows(bytes: usize, per: usize, value_bytes: usize) -> usize {
    let lanes = fkin::batch::LANES;
    (bytes / (value_bytes * per.max(1)) / lanes * lanes).max(lanes)
}

fn batch(
    model: &fkin::Model,
    ee: fkin::FrameId,
    n: usize,
    runs: usize,
    out: &mut impl Write,
) -> CliResult {
    use fkin::batch::{Batch, BatchData, Layout};
    let n = n.max(1);
    if n < fkin::batch::LANES {
        warnln!(
            "fkin: warning: --batch {n} is fewer configurations than the batch's {} lanes, so its \
             lanes are mostly idle and it cannot run faster than the single call; give --batch \
             4096 (the default of --batch alone)",
            fkin::batch::LANES
        );
    }
    let nq = model.nq();
    let qs = fkin::random::configurations(model, n, 7).concat();
    let mut data = Data::new(model);
    let frame = &model.frames()[ee.0];
    if frame.joint.0 == 0 {
        writeln!(
            out,
            "  note: frame '{}' does not move with any joint; choose one with --frame",
            frame.name
        )?;
    }
    let every = model.frames().len();
    let cases = [
        (
            format!("end-effector pose ({})", frame.name),
            Batch::new(model, &[ee], Layout::Pose34),
            OUTPUT_BLOCK_BYTES,
            false,
        ),
        (
            format!("end-effector position ({})", frame.name),
            Batch::new(model, &[ee], Layout::Position),
            OUTPUT_BLOCK_BYTES,
            false,
        ),
        (
            format!("every frame, poses ({every})"),
            Ok(Batch::all_frames(model, Layout::Pose34)),
            OUTPUT_BLOCK_BYTES,
            false,
        ),
        (
            format!("  same, into {} KiB blocks", L1_BLOCK_BYTES / 1024),
            Ok(Batch::all_frames(model, Layout::Pose34)),
            L1_BLOCK_BYTES,
            false,
        ),
        (
            "  same, as f32 (run_f32)".to_string(),
            Ok(Batch::all_frames(model, Layout::Pose34)),
            OUTPUT_BLOCK_BYTES,
            true,
        ),
    ];
    writeln!(
        out,
        "  batch of {n} configuration{} ({}, lanes of {}), one core, ns per configuration,",
        if n == 1 { "" } else { "s" },
        fkin::batch::instruction_set(),
        fkin::batch::LANES
    )?;
    writeln!(
        out,
        "  results written chunk by chunk into one output block of at most {} KiB",
        OUTPUT_BLOCK_BYTES / 1024
    )?;
    writeln!(
        out,
        "  (every frame also into {} KiB, a first-level cache: the stores then do not wait for lines",
        L1_BLOCK_BYTES / 1024
    )?;
    writeln!(out, "  from the second-level cache);")?;
    writeln!(
        out,
        "  the single call does the same work: the end effector's chain only (forward_kinematics_chain),"
    )?;
    writeln!(
        out,
        "  or every joint and frame (forward_kinematics_frames):"
    )?;
    // Wide enough for the longest label (a long frame name).
    let width = cases.iter().map(|c| c.0.chars().count()).max().unwrap_or(0) + 2;
    writeln!(
        out,
        "  {:<w$}{:>12}{:>12}{:>10}{:>12}",
        "",
        "single call",
        "batch",
        "speed-up",
        "batch /s",
        w = width
    )?;
    let mut stores_alone = None;
    for (k, (name, b, bytes, narrow)) in cases.into_iter().enumerate() {
        let b = b?;
        let mut work = BatchData::new(&b);
        // The results go into one cache-sized block, reused chunk after
        // chunk, as a consumer of millions of poses would do: what is timed
        // is the evaluation, not the memory bus.
        let value_bytes = if narrow { 4 } else { 8 };
        let block = block_rows(bytes, b.values_per_configuration(), value_bytes).min(n);
        let mut buf = vec![0.0; if narrow { 0 } else { b.output_len(block) }];
        let mut buf32 = vec![0.0f32; if narrow { b.output_len(block) } else { 0 }];
        let single = median_ns(
            runs,
            1,
            &format!("{}, {n} single calls a run", name.trim()),
            |_| {
                for q in qs.chunks_exact(nq.max(1)).take(n) {
                    if k >= 2 {
                        let _ = forward_kinematics_frames(model, &mut data, black_box(q));
                        black_box(data.world_from_frame());
                    } else {
                        // The end effector's chain only, as the batch
                        // evaluates it (on a tree, the whole model's joint
                        // FK would be more work than the batch does).
                        let _ = fkin::model::forward_kinematics_chain(
                            model,
                            &mut data,
                            black_box(q),
                            frame.joint,
                        );
                        black_box(data.world_from_joint()[frame.joint.0] * frame.placement);
                    }
                }
            },
        );
        let batched = median_ns(
            runs,
            1,
            &format!("{}, a batch of {n} a run", name.trim()),
            |_| {
                let mut row = 0;
                while row < n {
                    let rows = block.min(n - row);
                    let chunk = &qs[row * nq..(row + rows) * nq];
                    let _ = if narrow {
                        b.run_f32(
                            &mut work,
                            black_box(chunk),
                            black_box(&mut buf32[..b.output_len(rows)]),
                        )
                    } else {
                        b.run(
                            &mut work,
                            black_box(chunk),
                            black_box(&mut buf[..b.output_len(rows)]),
                        )
                    };
                    row += rows;
                }
            },
        );
        if k == 2 {
            // What limits every frame: the same bytes stored into the same
            // block with no kinematics (each configuration's rows in turn).
            let per = b.values_per_configuration();
            let stored = median_ns(
                runs,
                1,
                &format!("stores of {n} configurations' frames a run"),
                |_| {
                    let mut row = 0;
                    while row < n {
                        let rows = block.min(n - row);
                        fkin::batch::store_only(&mut buf[..rows * per], black_box(1.0));
                        black_box(&mut buf);
                        row += rows;
                    }
                },
            );
            stores_alone = Some((stored.0 / n as f64, per * 8));
        }
        let (s, t) = (single.0 / n as f64, batched.0 / n as f64);
        writeln!(
            out,
            "  {:<w$}{:>12.1}{:>12.1}{:>9.1}×{:>12.3e}",
            name,
            s,
            t,
            s / t,
            1e9 / t,
            w = width
        )?;
    }
    if let Some((ns, bytes)) = stores_alone {
        writeln!(
            out,
            "  every frame's {bytes} bytes a configuration stored alone into the same block (no \
             kinematics): {ns:.1} ns"
        )?;
    }
    Ok(())
}
