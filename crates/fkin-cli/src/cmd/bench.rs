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
    #[arg(long, default_value_t = 31)]
    runs: usize,
    /// Calls per run.
    #[arg(long, default_value_t = 10_000)]
    calls: usize,
}

/// `(median, fastest)` ns per call over `runs` timed runs of `calls` calls.
fn median_ns(runs: usize, calls: usize, mut f: impl FnMut(usize)) -> (f64, f64) {
    // Warm up caches and branch predictors.
    for i in 0..calls.min(2000) {
        f(i);
    }
    let mut times: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let t0 = Instant::now();
            for i in 0..calls {
                f(i);
            }
            t0.elapsed().as_nanos() as f64 / calls as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], times[0])
}

/// Runs `fkin bench`.
pub fn run(args: &Args, out: &mut impl Write) -> CliResult {
    let robot = args.robot.load()?;
    let model = &robot.model;
    let qs = fkin::random::configurations(model, 1024, 42);
    let mut data = Data::new(model);
    let calls = args.calls.max(1);
    let joints = median_ns(args.runs, calls, |i| {
        let q = &qs[i & 1023];
        let _ = forward_kinematics(black_box(model), &mut data, black_box(q));
        black_box(&data.world_from_joint());
    });
    let frames = median_ns(args.runs, calls, |i| {
        let q = &qs[i & 1023];
        let _ = forward_kinematics_frames(black_box(model), &mut data, black_box(q));
        black_box(&data.world_from_frame());
    });
    writeln!(
        out,
        "{}: {} joint variables, {} moving joints, {} frames",
        robot.name,
        model.nq(),
        model.joints().len() - 1,
        model.frames().len()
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
    Ok(())
}
