//! `robot.workspace(...)`: the library's workspace analysis, run off the
//! Python thread so that Ctrl-C (and any other signal) is seen while it works;
//! a signal that raises cancels the run, and the call returns once the
//! worker has stopped (within a chunk of samples per thread).

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use fkin::workspace::{self as ws, DexteritySpec, DirectionBins, WorkspaceError, WorkspaceSpec};
use fkin::{FrameId, Model};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::err;

/// How often the waiting Python thread looks for signals.
const POLL: Duration = Duration::from_millis(50);

/// After how long a run estimates its duration, and from what estimate on
/// it says so (as the command line does without a terminal).
const ESTIMATE_AFTER: Duration = Duration::from_secs(2);
const LONG_RUN_S: f64 = 60.0;

/// The note of a run of `samples` that has done `done` in `elapsed`
/// seconds, when it will take over [`LONG_RUN_S`] at that rate.
fn long_run_note(samples: u64, done: u64, elapsed: f64) -> Option<String> {
    if done == 0 {
        return None;
    }
    let total = elapsed * samples as f64 / done as f64;
    (total > LONG_RUN_S).then(|| {
        format!(
            "workspace: {} samples take about {} at the rate so far; Ctrl-C \
             (KeyboardInterrupt) stops the run (fewer samples=, or until_stable=TOL, end it \
             sooner)",
            if samples >= 1_000_000 {
                format!("{:e}", samples as f64)
            } else {
                samples.to_string()
            },
            fkin::diagnostic::about_duration(total)
        )
    })
}

/// The options of `robot.workspace`.
pub(crate) struct Options {
    pub samples: u64,
    pub voxel: Option<f64>,
    pub seed: u64,
    pub dexterity: bool,
    pub threads: Option<usize>,
    pub frame: FrameId,
    pub point: [f64; 3],
    pub ranges: Vec<(String, f64, f64)>,
    pub hull: bool,
    pub points: bool,
    pub until_stable: Option<f64>,
}

/// `ranges=` as `(name, lo, hi)` overrides.
pub(crate) fn ranges(d: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64, f64)>> {
    let mut out = Vec::new();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let name: String = k.extract()?;
            let (lo, hi): (f64, f64) = v.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "ranges['{name}'] must be a pair (lo, hi) in radians or metres"
                ))
            })?;
            out.push((name, lo, hi));
        }
    }
    Ok(out)
}

fn ws_err(py: Python<'_>, e: &WorkspaceError) -> PyErr {
    let class = match e {
        WorkspaceError::UnknownVariable { .. } => "UnknownNameError",
        WorkspaceError::Fk(fk) => return crate::errors::fk_err(py, fk, ""),
        _ => "WorkspaceError",
    };
    // In Python's keyword names, as the warnings are.
    err(py, class, python_words(&e.to_string()))
}

/// The memory available to new allocations, from `/proc/meminfo`'s
/// `MemAvailable` (Linux); `None` where that cannot be read.
fn available_bytes() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// The most samples one run may ask for (as the command line's `--samples`).
const MAX_SAMPLES: u64 = 1_000_000_000_000;

/// Builds the spec and runs the analysis on a worker thread; the calling
/// thread releases the GIL and checks for signals every 50 ms. When a
/// signal handler raises (KeyboardInterrupt), the run is cancelled and the
/// worker joined before the exception propagates, so nothing keeps
/// computing behind the caller's back. After two seconds, a run that will
/// take over a minute at its rate so far says so once, as a `UserWarning`
/// (a warnings filter that makes it an error cancels the run the same way).
pub(crate) fn run(py: Python<'_>, model: &Arc<Model>, o: Options) -> PyResult<Workspace> {
    if o.samples > MAX_SAMPLES {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "samples= must be at most 10**12 (about 13 hours on two cores), got {}",
            o.samples
        )));
    }
    if o.points {
        // Every position is kept: ask for the memory now, not after hours.
        // The system may promise more than it has (overcommit), so the
        // memory available now (Linux's MemAvailable) bounds it too.
        let bytes = o.samples as f64 * 24.0;
        let mut probe: Vec<[f64; 3]> = Vec::new();
        let fits = usize::try_from(o.samples)
            .ok()
            .is_some_and(|n| probe.try_reserve_exact(n).is_ok())
            && available_bytes().is_none_or(|a| bytes <= a);
        drop(probe);
        if !fits {
            return Err(pyo3::exceptions::PyMemoryError::new_err(format!(
                "points=True keeps every position: {:.3} GB for {} samples, more than this \
                 machine has free; pass points=False (the volumes, hull and reach need no \
                 points), or fewer samples",
                bytes / 1e9,
                o.samples
            )));
        }
    }
    let overrides: Vec<(String, f64, f64)> = o.ranges;
    let range_warnings = range_warnings(model, &overrides);
    let mut spec = WorkspaceSpec::new(model).map_err(|e| ws_err(py, &e))?;
    spec.ranges = ws::sampling_ranges(model, &overrides).map_err(|e| ws_err(py, &e))?;
    spec.frame = o.frame;
    spec.point = o.point;
    spec.samples = o.samples;
    spec.seed = o.seed;
    spec.until_stable = o.until_stable;
    spec.keep_points = o.points;
    spec.hull = o.hull;
    // The run goes into the package's pool for this process (see
    // `batch::pool`), not rayon's global one.
    spec.threads = None;
    let pool = crate::batch::pool(o.threads).map_err(|m| err(py, "WorkspaceError", m))?;
    if o.dexterity {
        let bins = DirectionBins::new(4)
            .ok_or_else(|| err(py, "WorkspaceError", "no direction bins for 4 bands"))?;
        spec.dexterity = Some(DexteritySpec {
            factor: 2,
            bins,
            threshold: 0.5,
        });
    }
    let voxel = o.voxel;
    let name = model.frames()[o.frame.0].name.clone();
    let model = Arc::clone(model);
    let (tx, rx) = std::sync::mpsc::channel();
    let cancel = Arc::new(AtomicBool::new(false));
    let stop = Arc::clone(&cancel);
    let done = Arc::new(AtomicU64::new(0));
    let counter = Arc::clone(&done);
    let samples = spec.samples;
    let worker = std::thread::Builder::new()
        .name("fkin-workspace".into())
        .spawn(move || {
            let result = (|| {
                if let Some(v) = voxel {
                    spec.voxel = v;
                } else {
                    spec.voxel = ws::default_voxel(&model, &spec)?;
                }
                let progress = |n: u64| counter.store(n, Ordering::Relaxed);
                pool.install(|| ws::analyse_cancellable(&model, &spec, &progress, None, &stop))
                    .map(|w| (w, spec.frame))
            })();
            // The receiver is gone when the caller was interrupted.
            let _ = tx.send(result);
        })
        .map_err(|e| {
            err(
                py,
                "Error",
                format!("cannot start the workspace thread: {e}"),
            )
        })?;
    let mut rx = rx;
    let start = std::time::Instant::now();
    let mut told = false;
    let (w, frame) = loop {
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(result) => break result.map_err(|e| ws_err(py, &e))?,
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                let elapsed = start.elapsed();
                let mut said = Ok(());
                if !told && elapsed >= ESTIMATE_AFTER {
                    let n = done.load(Ordering::Relaxed);
                    if n > 0 {
                        told = true;
                        if let Some(note) = long_run_note(samples, n, elapsed.as_secs_f64()) {
                            said = crate::warn(py, &note);
                        }
                    }
                }
                if let Err(e) = said.and_then(|()| py.check_signals()) {
                    cancel.store(true, Ordering::Relaxed);
                    // A panic on the worker is already reported by Rust's hook.
                    let _ = py.detach(move || worker.join());
                    return Err(e);
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                return Err(err(
                    py,
                    "Error",
                    "the workspace thread stopped unexpectedly",
                ))
            }
        }
    };
    // What the command line says on stderr, with this API's names.
    let mut warnings: Vec<String> = range_warnings;
    warnings.extend(w.warnings.iter().map(|x| python_words(&x.to_string())));
    if let Some((tolerance, false)) = w.stability {
        warnings.push(format!(
            "until_stable={tolerance}: the change stayed above {:.2} % within the {} samples \
             asked for; ask for more samples= or a larger tolerance",
            100.0 * tolerance,
            w.requested
        ));
    }
    for m in &warnings {
        crate::warn(py, m)?;
    }
    Ok(Workspace::new(py, w, frame, name, warnings))
}

/// What the command line says of its `--range` options, for `ranges=`: an
/// angle's range beyond a full turn reads like degrees, and a range past
/// the joint's limits samples configurations the robot cannot take.
fn range_warnings(model: &fkin::Model, ranges: &[(String, f64, f64)]) -> Vec<String> {
    use fkin::workspace::RangeConcern;
    let mut out = Vec::new();
    let show = |x: f64| fkin::dh::people_number(x, 6);
    for (name, lo, hi) in ranges {
        let Some(index) = model.variable_index(name) else {
            continue;
        };
        let angle = model.variables()[index].kind == fkin::model::VariableKind::Angle;
        let given = format!("ranges['{name}'] = ({}, {})", show(*lo), show(*hi));
        for concern in fkin::workspace::range_concerns(model, index, *lo, *hi) {
            out.push(match concern {
                RangeConcern::DegreesLike => format!(
                    "{given} is read in radians ({}° to {}°): pass numpy.radians of it if you \
                     meant degrees",
                    fkin::dh::people_number(lo.to_degrees(), 1),
                    fkin::dh::people_number(hi.to_degrees(), 1)
                ),
                RangeConcern::BeyondLimits { lower, upper } => format!(
                    "{given} goes beyond the limits of '{name}' [{}, {}] {}: the samples there \
                     are configurations the robot cannot take",
                    show(lower),
                    show(upper),
                    if angle { "rad" } else { "m" }
                ),
            });
        }
    }
    out
}

/// A command-line workspace message with the keyword arguments of
/// `Robot.workspace` for the options it names.
fn python_words(message: &str) -> String {
    // Python's dexterity voxel is twice the voxel: no --dex-voxel to give.
    let message = match message.find("; use --dex-voxel ") {
        Some(at) => format!(
            "{}; use a coarser voxel= (the dexterity voxel is twice it)",
            &message[..at]
        ),
        None => message.to_string(),
    };
    // The longer phrases first: "--samples " alone would also eat the
    // space of "more --samples or".
    message
        .replace("(--range NAME=LO:HI)", "(ranges={NAME: (LO, HI)})")
        .replace(
            "more --samples or a larger --dex-voxel",
            "more samples= or a larger voxel= (the dexterity voxel is twice it)",
        )
        .replace("coarser --voxel (", "coarser voxel= (")
        .replace("more --samples", "more samples=")
        .replace("--samples ", "samples=")
        .replace("--voxel ", "voxel=")
}

/// What a workspace run gives Python: the numbers its getters return (the
/// voxel grid, dexterity cells and density counts of the library's result
/// are not exposed, so they are not kept).
#[derive(Clone, Debug, PartialEq)]
struct Summary {
    samples: u64,
    requested: u64,
    seed: u64,
    voxel: f64,
    voxel_volume: f64,
    interior_volume: f64,
    hull_volume: Option<f64>,
    /// (normal axis, offset, area, interior area, hull area).
    plane: Option<(usize, f64, f64, f64, Option<f64>)>,
    reach: (f64, f64),
    bbox: [[f64; 3]; 2],
    /// (samples, cells, measure, relative change).
    convergence: Vec<(u64, u64, f64, Option<f64>)>,
    /// (dexterous volume, mean coverage).
    dexterity: Option<(f64, f64)>,
}

impl Summary {
    fn of(w: &ws::Workspace) -> Self {
        Summary {
            samples: w.samples,
            requested: w.requested,
            seed: w.seed,
            voxel: w.voxel,
            voxel_volume: w.voxel_volume,
            interior_volume: w.interior_volume,
            hull_volume: w.hull.map(|h| h.measure),
            plane: w.plane.map(|p| {
                (
                    p.normal_axis,
                    p.offset,
                    p.area,
                    p.interior_area,
                    p.hull_area,
                )
            }),
            reach: (w.reach[0], w.reach[1]),
            bbox: w.bbox,
            convergence: w
                .convergence
                .iter()
                .map(|c| (c.samples, c.cells, c.measure, c.relative_change))
                .collect(),
            dexterity: w
                .dexterity
                .as_ref()
                .map(|d| (d.dexterous_volume, d.mean_coverage)),
        }
    }
}

/// The pickled state's tag and format.
const TAG: &str = "fkin.Workspace";
const VERSION: u32 = 1;

type Counts = (u64, u64, u64, f64, f64, f64);
type Measures = (
    Option<f64>,
    Option<(usize, f64, f64, f64, Option<f64>)>,
    (f64, f64),
    [[f64; 3]; 2],
    Vec<(u64, u64, f64, Option<f64>)>,
    Option<(f64, f64)>,
);

/// The result of `robot.workspace(...)`: sampled positions, volumes, hull,
/// convergence and (optionally) dexterity.
#[pyclass(frozen, module = "fkin", name = "Workspace")]
pub(crate) struct Workspace {
    summary: Summary,
    points: Py<PyArray2<f64>>,
    frame: usize,
    frame_name: String,
    warnings: Vec<String>,
}

impl Workspace {
    fn new(
        py: Python<'_>,
        mut inner: ws::Workspace,
        frame: FrameId,
        frame_name: String,
        warnings: Vec<String>,
    ) -> Self {
        let pts = std::mem::take(&mut inner.points);
        let n = pts.len();
        let flat: Vec<f64> = pts.into_iter().flatten().collect();
        let array = PyArray1::from_vec(py, flat);
        let points = frozen(
            array
                .reshape([n, 3])
                .unwrap_or_else(|_| PyArray2::zeros(py, [0, 3], false)),
        )
        .unbind();
        Workspace {
            summary: Summary::of(&inner),
            points,
            frame: frame.0,
            frame_name,
            warnings,
        }
    }
}

/// Rebuilds a pickled workspace result (the callable of
/// `Workspace.__reduce__`).
#[pyfunction]
pub(crate) fn _restore_workspace(state: &Bound<'_, pyo3::types::PyTuple>) -> PyResult<Workspace> {
    use pyo3::exceptions::PyValueError;
    let not_ours = || PyValueError::new_err("not a pickled fkin.Workspace");
    let (tag, version, rest): (String, u32, Bound<'_, PyAny>) =
        state.extract().map_err(|_| not_ours())?;
    if tag != TAG {
        return Err(not_ours());
    }
    if version != VERSION {
        return Err(PyValueError::new_err(format!(
            "a fkin.Workspace pickled in format {version}; this fkin reads format {VERSION}"
        )));
    }
    let (counts, measures, points, frame, frame_name, warnings): (
        Counts,
        Measures,
        Bound<'_, PyArray2<f64>>,
        usize,
        String,
        Vec<String>,
    ) = rest.extract().map_err(|_| not_ours())?;
    let (samples, requested, seed, voxel, voxel_volume, interior_volume) = counts;
    let (hull_volume, plane, reach, bbox, convergence, dexterity) = measures;
    // What a run cannot have given.
    let measure = |v: f64| v.is_finite() && v >= 0.0;
    let rows = points.shape()[0] as u64;
    let wrong = if points.shape()[1] != 3 || !points.is_c_contiguous() {
        Some("the points are not a C-ordered (N, 3) array")
    } else if rows != 0 && rows != samples {
        Some("the points are not one per sample")
    } else if samples > requested {
        Some("more samples than were asked for")
    } else if !(voxel.is_finite() && voxel > 0.0) {
        Some("the voxel is not a positive length")
    } else if ![voxel_volume, interior_volume]
        .into_iter()
        .chain(hull_volume)
        .all(measure)
    {
        Some("a volume is negative or not finite")
    } else if plane.is_some_and(|p| p.0 > 2) {
        Some("the plane's normal axis is not 0, 1 or 2")
    } else {
        None
    };
    if let Some(what) = wrong {
        return Err(PyValueError::new_err(format!(
            "not a pickled fkin.Workspace: {what}"
        )));
    }
    Ok(Workspace {
        summary: Summary {
            samples,
            requested,
            seed,
            voxel,
            voxel_volume,
            interior_volume,
            hull_volume,
            plane,
            reach,
            bbox,
            convergence,
            dexterity,
        },
        points: frozen(points).unbind(),
        frame,
        frame_name,
        warnings,
    })
}

/// `a`, read-only to Python: a result's points are not changed afterwards
/// (a write to `ws.points` changed what every later read, `to_ply` and a
/// pickle gave).
fn frozen(a: Bound<'_, PyArray2<f64>>) -> Bound<'_, PyArray2<f64>> {
    // (Setting the flag cannot fail on an array that owns its data or
    // views a writeable one; were it to, the array stays as it was.)
    let _ = a
        .getattr("flags")
        .and_then(|f| f.setattr("writeable", false));
    a
}

#[pymethods]
impl Workspace {
    /// Every sampled position, shape (samples, 3) (empty with points=False).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.points.bind(py).clone()
    }

    /// Samples drawn (fewer than asked for when until_stable stopped early).
    #[getter]
    fn samples(&self) -> u64 {
        self.summary.samples
    }

    /// Samples asked for.
    #[getter]
    fn requested(&self) -> u64 {
        self.summary.requested
    }

    /// The seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.summary.seed
    }

    /// The occupancy voxel edge in metres.
    #[getter]
    fn voxel(&self) -> f64 {
        self.summary.voxel
    }

    /// Index of the frame sampled.
    #[getter]
    fn frame(&self) -> usize {
        self.frame
    }

    /// Name of the frame sampled.
    #[getter]
    fn frame_name(&self) -> &str {
        &self.frame_name
    }

    /// What the run found worth saying (also given as UserWarning): joints
    /// sampled over a full turn, a volume not settled, an unmet
    /// until_stable, ...
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Volume of the occupied voxels, m^3 (an upper estimate of the reachable
    /// volume); None for a planar workspace, which has an area (plane).
    #[getter]
    fn voxel_volume(&self) -> Option<f64> {
        self.summary
            .plane
            .is_none()
            .then_some(self.summary.voxel_volume)
    }

    /// Volume of the voxels whose six neighbours are occupied too, m^3 (a
    /// lower estimate); None for a planar workspace, which has an area (plane).
    #[getter]
    fn interior_volume(&self) -> Option<f64> {
        self.summary
            .plane
            .is_none()
            .then_some(self.summary.interior_volume)
    }

    /// Convex-hull volume in m^3 (None without the hull or for a flat workspace).
    #[getter]
    fn hull_volume(&self) -> Option<f64> {
        self.summary.hull_volume
    }

    /// For a planar workspace: (normal axis 0/1/2, offset, area m^2, interior
    /// area m^2, hull area m^2 or None); None otherwise.
    #[getter]
    fn plane(&self) -> Option<(usize, f64, f64, f64, Option<f64>)> {
        self.summary.plane
    }

    /// Least and greatest distance of a sample from the base origin, m.
    #[getter]
    fn reach(&self) -> (f64, f64) {
        self.summary.reach
    }

    /// Bounding box of the samples: [[xmin, ymin, zmin], [xmax, ymax, zmax]].
    #[getter]
    fn bbox<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let b = self.summary.bbox;
        let v = vec![b[0][0], b[0][1], b[0][2], b[1][0], b[1][1], b[1][2]];
        PyArray1::from_vec(py, v)
            .reshape([2, 3])
            .unwrap_or_else(|_| PyArray2::zeros(py, [2, 3], false))
    }

    /// The volume (area, when planar) after 4096, 8192, ... samples:
    /// (samples, occupied cells, measure, relative change or None).
    #[getter]
    fn convergence(&self) -> Vec<(u64, u64, f64, Option<f64>)> {
        self.summary.convergence.clone()
    }

    /// Volume of the occupancy voxels whose dexterity voxel (2 x 2 x 2 of
    /// them) reached at least half of the z-axis directions, m^3 (a part of
    /// voxel_volume); None without dexterity.
    #[getter]
    fn dexterous_volume(&self) -> Option<f64> {
        self.summary.dexterity.map(|d| d.0)
    }

    /// Mean fraction of directions reached over the reachable dexterity voxels.
    #[getter]
    fn mean_coverage(&self) -> Option<f64> {
        self.summary.dexterity.map(|d| d.1)
    }

    /// Pickling (multiprocessing, joblib, dask): every value the getters
    /// return, and the points array as numpy pickles it.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        let restore = py.import("fkin._fkin")?.getattr("_restore_workspace")?;
        let s = &self.summary;
        let counts: Counts = (
            s.samples,
            s.requested,
            s.seed,
            s.voxel,
            s.voxel_volume,
            s.interior_volume,
        );
        let measures: Measures = (
            s.hull_volume,
            s.plane,
            s.reach,
            s.bbox,
            s.convergence.clone(),
            s.dexterity,
        );
        let rest = (
            counts,
            measures,
            self.points.clone_ref(py),
            self.frame,
            self.frame_name.clone(),
            self.warnings.clone(),
        );
        let state = (TAG, VERSION, rest).into_pyobject(py)?;
        Ok((restore, pyo3::types::PyTuple::new(py, [state])?))
    }

    /// Writes the points as PLY (binary little-endian, or ASCII with
    /// binary=False). The file is written beside `path` and renamed into place.
    #[pyo3(signature = (path, *, binary=true))]
    fn to_ply(&self, py: Python<'_>, path: std::path::PathBuf, binary: bool) -> PyResult<()> {
        let points = self
            .points
            .bind(py)
            .try_readonly()
            .map_err(|e| err(py, "Error", format!("points: {e}")))?;
        // Row by row, whatever the array's memory order.
        let pts: Vec<[f64; 3]> = points
            .as_array()
            .rows()
            .into_iter()
            .map(|r| [r[0], r[1], r[2]])
            .collect();
        if pts.is_empty() {
            return Err(err(
                py,
                "WorkspaceError",
                "no points to write: run robot.workspace(points=True)",
            ));
        }
        let encoding = if binary {
            ws::cloud::PlyEncoding::BinaryLittleEndian
        } else {
            ws::cloud::PlyEncoding::Ascii
        };
        let mut tmp_name = path
            .file_name()
            .map(|n| n.to_os_string())
            .unwrap_or_default();
        tmp_name.push(".part");
        let tmp = path.with_file_name(tmp_name);
        let write = || -> std::io::Result<()> {
            let file = std::fs::File::create(&tmp)?;
            let mut w = std::io::BufWriter::new(file);
            ws::cloud::write_ply(&mut w, &pts, encoding)?;
            std::io::Write::flush(&mut w)?;
            drop(w);
            std::fs::rename(&tmp, &path)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            match crate::errors::os_error(&e, &path) {
                Some(os) => os,
                None => pyo3::exceptions::PyOSError::new_err(format!(
                    "cannot write '{}': {e}",
                    path.display()
                )),
            }
        })
    }

    fn __repr__(&self) -> String {
        let w = &self.summary;
        let hull = match w.hull_volume {
            Some(v) => format!(", hull {v:.6} m^3"),
            None => String::new(),
        };
        let dex = match w.dexterity {
            Some((v, _)) => format!(", dexterous {v:.6} m^3"),
            None => String::new(),
        };
        if let Some((_, _, area, interior_area, hull_area)) = w.plane {
            let hull = match hull_area {
                Some(a) => format!(", hull {a:.6} m^2"),
                None => String::new(),
            };
            return format!(
                "<fkin.Workspace {} samples, voxel {} m: planar, area {:.6} m^2 (interior {:.6}){hull}, reach [{:.4}, {:.4}] m>",
                w.samples, w.voxel, area, interior_area, w.reach.0, w.reach.1
            );
        }
        format!(
            "<fkin.Workspace {} samples, voxel {} m: volume {:.6} m^3 (interior {:.6}){hull}{dex}, reach [{:.4}, {:.4}] m>",
            w.samples, w.voxel, w.voxel_volume, w.interior_volume, w.reach.0, w.reach.1
        )
    }
}
