//! Work over many configurations: rows of `Q` in chunks on rayon threads.
//!
//! Every row is computed on its own, so the results do not depend on the
//! number of threads (and an error names the first failing row whatever
//! the thread count). The GIL is released by the callers around these.

use std::sync::{Arc, Mutex, OnceLock};

use fkin::batch::{Batch, BatchData, Layout};
use fkin::{FkError, FrameId, Model};
use rayon::prelude::*;

/// Rows handed to a thread at a time.
const CHUNK: usize = 256;
/// The most threads `threads=` may ask for (each is an operating-system
/// thread, and a pool is kept per count).
pub(crate) const MAX_THREADS: usize = 1024;

/// The threads worth starting for `rows` rows: no more than one per chunk,
/// since a pool of thousands of threads takes longer to start than the
/// work (the results do not depend on the count).
fn useful(n: usize, rows: usize) -> usize {
    n.min(rows.div_ceil(CHUNK)).max(1)
}

/// What the batched forward kinematics writes per frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Output {
    /// The row-major 4×4 `world_from_frame` (16 numbers).
    Pose,
    /// Its translation (3 numbers).
    Position,
}

/// Where the batched forward kinematics writes: float64, or float32
/// rounded from the float64 results.
pub(crate) enum Values<'a> {
    F64(&'a mut [f64]),
    F32(&'a mut [f32]),
}

/// A built program and what it was built for.
type Program = (Vec<FrameId>, Output, Arc<Batch>);

/// A robot's batch programs and buffers, kept between calls: the program
/// of the last frames and output asked for, and one caller's buffers.
#[derive(Default)]
pub(crate) struct Cache {
    program: Mutex<Option<Program>>,
    work: Mutex<Option<BatchData>>,
}

impl Cache {
    /// The program for `frames` and `output`, built once per change.
    fn program(
        &self,
        model: &Model,
        frames: &[FrameId],
        output: Output,
    ) -> Result<Arc<Batch>, fkin::batch::BatchError> {
        let mut slot = self.program.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((f, o, p)) = slot.as_ref() {
            if f == frames && *o == output {
                return Ok(p.clone());
            }
        }
        let layout = match output {
            Output::Pose => Layout::Pose44,
            Output::Position => Layout::Position,
        };
        let p = Arc::new(Batch::new(model, frames, layout)?);
        *slot = Some((frames.to_vec(), output, p.clone()));
        Ok(p)
    }
}

/// Threads for a batch: `None` is rayon's default (one per core).
pub(crate) type Threads = Option<usize>;

/// The batched forward kinematics: for each row of `qs` (`model.nq()` values
/// each), the poses or positions of `frames`, in order, into `out`
/// (`rows × frames.len() × output.len()`), by the library's batched engine
/// ([`fkin::batch::Batch`]). The one place where configurations are turned
/// into poses in bulk; one row gives what it gives inside a batch.
///
/// # Errors
/// The first row (lowest index) whose configuration fails, with its error.
#[allow(clippy::too_many_arguments)]
pub(crate) fn forward(
    model: &Model,
    cache: &Cache,
    qs: &[f64],
    rows: usize,
    frames: &[FrameId],
    output: Output,
    out: Values<'_>,
    threads: Threads,
) -> Result<(), BatchError<FkError>> {
    debug_assert_eq!(qs.len(), rows * model.nq());
    let program = cache.program(model, frames, output).map_err(engine_err)?;
    let serial = |work: &mut BatchData, out: Values<'_>| match out {
        Values::F64(o) => program.run(work, qs, o),
        Values::F32(o) => program.run_f32(work, qs, o),
    };
    let parallel = |out: Values<'_>| match out {
        Values::F64(o) => program.run_parallel(qs, o),
        Values::F32(o) => program.run_parallel_f32(qs, o),
    };
    let result = if threads == Some(1) || rows <= CHUNK {
        match cache.work.try_lock() {
            Ok(mut slot) => {
                let work = slot.get_or_insert_with(|| BatchData::new(&program));
                serial(work, out)
            }
            Err(_) => serial(&mut BatchData::new(&program), out),
        }
    } else {
        pool(threads.map(|n| useful(n, rows)))
            .map_err(BatchError::Threads)?
            .install(|| parallel(out))
    };
    result.map_err(engine_err)
}

fn engine_err(e: fkin::batch::BatchError) -> BatchError<FkError> {
    match e {
        fkin::batch::BatchError::Row { row, source } => BatchError::Row(row, source),
        other => BatchError::Threads(other.to_string()),
    }
}

/// Why a batch stopped.
#[derive(Debug)]
pub(crate) enum BatchError<E> {
    /// The lowest failing row and its error.
    Row(usize, E),
    /// The thread pool could not be started, or the engine refused the call.
    Threads(String),
}

/// Runs `f(state, q_row, out_row)` for every row: `qs` holds `rows × nq`
/// values, `out` `rows × per_row`. Each thread's `state` comes from `init`.
/// A row with a value that is not finite is found before anything is
/// written, so that `out` is then left as it was (as `fk` leaves it).
///
/// # Errors
/// The lowest failing row and its error, or a pool that cannot start.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_rows<S, E, I, F>(
    qs: &[f64],
    nq: usize,
    rows: usize,
    out: &mut [f64],
    per_row: usize,
    threads: Threads,
    init: I,
    f: F,
) -> Result<(), BatchError<E>>
where
    E: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, &[f64], &mut [f64]) -> Result<(), E> + Sync + Send,
{
    debug_assert_eq!(qs.len(), rows * nq);
    debug_assert_eq!(out.len(), rows * per_row);
    let q_of = |row: usize| &qs[row * nq..(row + 1) * nq];
    if let Some(i) = qs.iter().position(|v| !v.is_finite()) {
        // The error of the lowest failing row, from the rows up to this
        // one evaluated into a scratch row.
        let bad = i / nq.max(1);
        let mut state = init();
        let mut scratch = vec![0.0; per_row];
        for r in 0..=bad {
            f(&mut state, q_of(r), &mut scratch).map_err(|e| BatchError::Row(r, e))?;
        }
    }
    // Rows first..first + o.len() / per_row of one chunk.
    let chunk = |state: &mut S, first: usize, o: &mut [f64]| -> Result<(), BatchError<E>> {
        for (r, o) in o.chunks_exact_mut(per_row).enumerate() {
            f(state, q_of(first + r), o).map_err(|e| BatchError::Row(first + r, e))?;
        }
        Ok(())
    };
    if per_row == 0 {
        let mut state = init();
        for row in 0..rows {
            f(&mut state, q_of(row), &mut []).map_err(|e| BatchError::Row(row, e))?;
        }
        return Ok(());
    }
    if threads == Some(1) || rows <= CHUNK {
        let mut state = init();
        return chunk(&mut state, 0, out);
    }
    let parallel = |out: &mut [f64]| {
        out.par_chunks_mut(CHUNK * per_row)
            .enumerate()
            .try_for_each_init(&init, |state, (c, o)| chunk(state, c * CHUNK, o))
    };
    let result = pool(threads.map(|n| useful(n, rows)))
        .map_err(BatchError::Threads)?
        .install(|| parallel(out));
    match result {
        // Another thread may have failed first on a later row: find the lowest.
        Err(BatchError::Row(row, e)) => {
            let mut state = init();
            let mut scratch = vec![0.0; per_row];
            for r in 0..row {
                f(&mut state, q_of(r), &mut scratch).map_err(|e| BatchError::Row(r, e))?;
            }
            Err(BatchError::Row(row, e))
        }
        other => other,
    }
}

/// The thread pool for `threads` (`None`: rayon's default size, one
/// thread per core or `RAYON_NUM_THREADS`), built once per size and
/// process and kept. Every parallel run of the package goes through one of
/// these, never rayon's global pool: a process forked from one that ran
/// fkin (`multiprocessing`'s default start method on Linux) has none of the
/// parent's threads, and a pool built there would wait for them for ever.
/// A new process id starts with no pools; the parent's are forgotten, not
/// dropped (their threads do not exist in the child).
pub(crate) fn pool(threads: Option<usize>) -> Result<Arc<rayon::ThreadPool>, String> {
    // The most recently used first; a scan over `threads=` values keeps at
    // most this many pools (the others' threads end when their last call
    // returns), not a pool of idle threads per value ever asked for.
    const KEPT: usize = 4;
    type Pools = (u32, Vec<(usize, Arc<rayon::ThreadPool>)>);
    static POOLS: OnceLock<Mutex<Pools>> = OnceLock::new();
    let pools = POOLS.get_or_init(|| Mutex::new((std::process::id(), Vec::new())));
    let mut pools = pools.lock().unwrap_or_else(|p| p.into_inner());
    let pid = std::process::id();
    if pools.0 != pid {
        std::mem::forget(std::mem::take(&mut pools.1));
        pools.0 = pid;
    }
    let n = threads.unwrap_or(0);
    if let Some(i) = pools.1.iter().position(|(k, _)| *k == n) {
        let hit = pools.1.remove(i);
        pools.1.insert(0, hit.clone());
        return Ok(hit.1);
    }
    let built = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| format!("cannot start {n} threads: {e}"))?;
    let p = Arc::new(built);
    pools.1.insert(0, (n, p.clone()));
    pools.1.truncate(KEPT);
    Ok(p)
}
