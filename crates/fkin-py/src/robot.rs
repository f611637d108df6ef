//! `fkin.Robot`: a compiled model and what it was built from.

use std::sync::Arc;

use fkin::dh::DhTable;
use fkin::jacobian::{self, Columns, Jacobian, Part, Reference};
use fkin::model::FrameKind;
use fkin::random::{uniform_configuration, SplitMix64};
use fkin::{Data, FrameId, Model};
use numpy::{PyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arrays::{out_array, read_f64};
use crate::batch::{self, BatchError, Output, Threads};
use crate::errors::{err, fk_err, jacobian_err};
use crate::pickle::Recipe;

/// A robot: its compiled kinematic model, from a built-in, a DH table, a
/// product of exponentials or a URDF file. Immutable; share it freely
/// between threads.
#[pyclass(frozen, module = "fkin", name = "Robot")]
pub(crate) struct Robot {
    pub(crate) model: Arc<Model>,
    /// The DH table, when the robot came from one.
    pub(crate) dh: Option<DhTable>,
    /// Where it came from: "built-in", "DH", "POE", "URDF".
    pub(crate) source: &'static str,
    /// Non-fatal findings of the file it was read from.
    pub(crate) warnings: Vec<String>,
    /// Batch programs and buffers reused between calls.
    pub(crate) cache: batch::Cache,
    /// What it is rebuilt from when unpickled.
    pub(crate) recipe: Recipe,
    /// The default frame, chosen once (the choice walks the whole tree),
    /// the note that says why where it is not simply the last frame (as
    /// the command line prints it), and whether it was tied with other
    /// limbs' ends (then the note is also a warning at load).
    end_effector: FrameId,
    choice_note: Option<String>,
    tied: bool,
}

impl Robot {
    pub(crate) fn new(model: Model, dh: Option<DhTable>, source: &'static str) -> Self {
        let choice = fkin::end_effector::choose(&model);
        let tied = choice.tied();
        let choice_note = choice.needs_note(&model).then(|| {
            format!(
                "note: end effector '{}': {}; give frame=NAME for another (robot.frame_names lists them)",
                model.frame_label(choice.frame),
                choice.reason
            )
        });
        Robot {
            cache: batch::Cache::default(),
            end_effector: choice.frame,
            choice_note,
            tied,
            model: Arc::new(model),
            dh,
            source,
            warnings: Vec::new(),
            recipe: Recipe::Dh,
        }
    }

    /// The robot rebuilt from `recipe` when unpickled (a DH robot's is its
    /// table).
    pub(crate) fn with_recipe(mut self, recipe: Recipe) -> Self {
        self.recipe = recipe;
        self
    }

    /// A note when the default end effector is one of several equally long
    /// limbs' ends (a quadruped's feet, a humanoid's hands).
    pub(crate) fn tie_note(&self) -> Option<&str> {
        self.choice_note.as_deref().filter(|_| self.tied)
    }

    /// The frame called `name`, or the end effector.
    pub(crate) fn frame(&self, py: Python<'_>, name: Option<&str>) -> PyResult<FrameId> {
        let Some(name) = name else {
            return Ok(self.end_effector);
        };
        self.model.frame_id(name).ok_or_else(|| {
            let labels: Vec<String> = (0..self.model.frames().len())
                .map(|i| self.model.frame_label(FrameId(i)))
                .collect();
            unknown(py, "frame", name, labels.iter())
        })
    }

    /// The frames of `frames=`: "all" or a sequence of names.
    fn frame_list(&self, py: Python<'_>, frames: &Bound<'_, PyAny>) -> PyResult<Vec<FrameId>> {
        if let Ok(s) = frames.cast::<PyString>() {
            let s: String = s.extract()?;
            if s == "all" {
                return Ok((0..self.model.frames().len()).map(FrameId).collect());
            }
            return Err(PyValueError::new_err(format!(
                "frames= takes \"all\" or a list of frame names, got {s:?} (for one frame use frame=)"
            )));
        }
        let mut ids = Vec::new();
        for item in frames.try_iter()? {
            let item = item?;
            let name: String = item
                .extract()
                .map_err(|_| PyTypeError::new_err("frames= must hold frame names (str)"))?;
            ids.push(self.frame(py, Some(&name))?);
        }
        if ids.is_empty() {
            return Err(err(py, "ShapeError", "frames= names no frame"));
        }
        Ok(ids)
    }

    /// `q` as configurations: `(rows, batch shape, values)`, the batch shape
    /// being `q`'s leading dimensions (none for one configuration; `rows` is
    /// their product); a dict sets joints by name on top of the neutral
    /// configuration.
    fn configurations<'py>(
        &self,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<(usize, Vec<usize>, Configurations<'py>)> {
        let py = q.py();
        let nq = self.model.nq();
        // numpy reads None as NaN: say what it is instead.
        if q.is_none() {
            return Err(PyTypeError::new_err(format!(
                "q is None; give {nq} joint values (robot.neutral() for the neutral configuration)"
            )));
        }
        if let Ok(d) = q.cast::<PyDict>() {
            let mut pairs = Vec::with_capacity(d.len());
            for (k, v) in d.iter() {
                let k: String = k.extract().map_err(|_| {
                    PyTypeError::new_err("q as a dict maps joint names (str) to values")
                })?;
                let v = crate::arrays::real_number(&v, &format!("q['{k}']"))?;
                pairs.push((k, v));
            }
            let values = self
                .model
                .configuration_from_names(
                    &self.model.neutral(),
                    pairs.iter().map(|(k, v)| (k.as_str(), *v)),
                )
                .map_err(|e| {
                    let class = match e {
                        fkin::model::ConfigurationError::Length { .. } => "ShapeError",
                        _ => "UnknownNameError",
                    };
                    err(py, class, e.to_string())
                })?;
            return Ok((1, Vec::new(), Configurations::Owned(values)));
        }
        let a = read_f64(q, "q")?;
        let shape = a.shape().to_vec();
        let (rows, lead) = match shape.as_slice() {
            [n] if *n == nq => (1, Vec::new()),
            // Any number of batch dimensions, as numpy broadcasts: (N, nq),
            // (A, B, nq), … The array is C-contiguous, so its rows are in
            // the order of the flattened batch. The product cannot overflow:
            // numpy bounds an array's size by isize::MAX.
            [lead @ .., m] if *m == nq && !lead.is_empty() => {
                (lead.iter().product(), lead.to_vec())
            }
            // A 0-d array, as a Python number: one joint's value.
            [] if nq == 1 => (1, Vec::new()),
            _ => {
                let number = shape.iter().product::<usize>() == 1
                    && (shape.is_empty()
                        || q.is_instance_of::<pyo3::types::PyFloat>()
                        || q.is_instance_of::<pyo3::types::PyInt>());
                let what = if number {
                    "q is a single number".to_string()
                } else {
                    format!("q has shape {shape:?}")
                };
                return Err(err(
                    py,
                    "ShapeError",
                    format!(
                        "{what}; robot '{}' takes ({nq},), (N, {nq}) or (..., {nq}) ({})",
                        self.model.name(),
                        self.variable_names().join(", ")
                    ),
                ));
            }
        };
        Ok((rows, lead, Configurations::Array(a)))
    }

    /// One warning for the joint values of `qs` outside their limits, as
    /// the command line gives (the poses are computed all the same): the
    /// first such value, and how many configurations have one. Angles
    /// beyond a full turn are said to read like degrees; so are those of
    /// joints without limits (nothing else to check them against), as the
    /// command line says of them.
    fn warn_outside_limits(&self, py: Python<'_>, qs: &[f64], lead: &[usize]) -> PyResult<()> {
        use fkin::model::VariableKind;
        // A value that is not finite is the evaluation's error, which names
        // it: no warning that it is outside the limits and computed all the
        // same, before it.
        if qs.iter().any(|v| !v.is_finite()) {
            return Ok(());
        }
        let vars = self.model.variables();
        let limited = |v: &fkin::model::Variable| v.lower.is_finite() && v.upper.is_finite();
        // A quaternion's components are bounded by its norm, not limits;
        // the others with the command line's 1e-12 of slack.
        let (lo, hi): (Vec<f64>, Vec<f64>) = vars
            .iter()
            .map(|v| match v.kind {
                VariableKind::Quaternion => (f64::NEG_INFINITY, f64::INFINITY),
                _ => (v.lower - 1e-12, v.upper + 1e-12),
            })
            .unzip();
        let show = |x: f64| fkin::dh::people_number(x, 6);
        let more = |others: usize| match others {
            0 => String::new(),
            1 => " (and 1 other configuration)".to_string(),
            n => format!(" (and {n} other configurations)"),
        };
        if let Some((r, i, others)) = first_outside(qs, &lo, &hi) {
            let v = &vars[i];
            let (value, lo, hi) = (qs[r * lo.len() + i], v.lower, v.upper);
            let angle = v.kind == VariableKind::Angle;
            let unit = if angle { "rad" } else { "m" };
            let degrees = if angle && value.abs() > std::f64::consts::TAU {
                " (beyond a full turn: degrees? pass numpy.radians(q))"
            } else {
                ""
            };
            crate::warn(
                py,
                &format!(
                    "{}joint value {} ('{}') = {} {unit} is outside its limits [{}, {}] {unit}{degrees}{}; \
                     the poses are computed all the same",
                    row_label(r, lead),
                    i + 1,
                    v.name,
                    show(value),
                    show(lo),
                    show(hi),
                    more(others)
                ),
            )?;
        }
        // Angles of joints without limits beyond a full turn.
        let tau = std::f64::consts::TAU;
        let (lo, hi): (Vec<f64>, Vec<f64>) = vars
            .iter()
            .map(|v| match v.kind {
                VariableKind::Angle if !limited(v) => (-tau, tau),
                _ => (f64::NEG_INFINITY, f64::INFINITY),
            })
            .unzip();
        if let Some((r, i, others)) = first_outside(qs, &lo, &hi) {
            let v = &vars[i];
            crate::warn(
                py,
                &format!(
                    "{}joint value {} ('{}') = {} rad is more than a full turn (the joint has no \
                     limits to check against){}: if q is in degrees, pass numpy.radians(q); the poses \
                     are computed all the same",
                    row_label(r, lead),
                    i + 1,
                    v.name,
                    show(qs[r * lo.len() + i]),
                    more(others)
                ),
            )?;
        }
        Ok(())
    }

    fn variable_names(&self) -> Vec<&str> {
        self.model
            .variables()
            .iter()
            .map(|v| v.name.as_str())
            .collect()
    }

    /// The batched forward kinematics with the GIL released, into `out` or a new array.
    #[allow(clippy::too_many_arguments)]
    fn forward<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        frames: Option<&Bound<'py, PyAny>>,
        output: Output,
        out: Option<&Bound<'py, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
        dtype: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let threads = check_threads(threads)?;
        let single = is_float32(py, dtype)?;
        if let (false, None, Some(o)) = (single, dtype, out) {
            if o.cast::<numpy::PyArrayDyn<f32>>().is_ok() {
                return Err(err(
                    py,
                    "ShapeError",
                    "out= is float32: pass dtype=numpy.float32 too (the default result is float64)",
                ));
            }
        }
        let (ids, many) = match (frame, frames) {
            (Some(_), Some(_)) => {
                return Err(PyTypeError::new_err("give frame= or frames=, not both"))
            }
            (_, Some(fs)) => (self.frame_list(py, fs)?, true),
            (f, None) => (vec![self.frame(py, f)?], false),
        };
        let (rows, lead, qs) = self.configurations(q)?;
        self.warn_outside_limits(py, qs.as_slice()?, &lead)?;
        let mut shape = lead.clone();
        if many {
            shape.push(ids.len());
        }
        match output {
            Output::Pose => shape.extend([4, 4]),
            Output::Position => shape.push(3),
        }
        let model = &*self.model;
        let cache = &self.cache;
        let values = qs.as_slice()?;
        let mut target = if single {
            Poses::F32(Target::new(out, &shape, values)?)
        } else {
            Poses::F64(Target::new(out, &shape, values)?)
        };
        let slice = target.values()?;
        let run = || batch::forward(model, cache, values, rows, &ids, output, slice, threads);
        let result = if rows > 1 { py.detach(run) } else { run() };
        result.map_err(|e| batch_err(py, e, &lead, |py, e, at| fk_err(py, &e, at)))?;
        target.finish(py)
    }

    /// Jacobians (`part = None`) or manipulability (`Some(part)`) of each row.
    #[allow(clippy::too_many_arguments)]
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        reference: Reference,
        columns: Columns,
        part: Option<Part>,
        out: Option<&Bound<'py, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let threads = check_threads(threads)?;
        let id = self.frame(py, frame)?;
        if self.model.frames()[id.0].joint == fkin::JointId(0) {
            crate::warn(
                py,
                &format!(
                    "frame '{}' has no moving joint above it: its pose does not depend on q, and its \
                     Jacobian is zero",
                    self.model.frames()[id.0].name
                ),
            )?;
        }
        let (rows, lead, qs) = self.configurations(q)?;
        self.warn_outside_limits(py, qs.as_slice()?, &lead)?;
        let nv = match columns {
            Columns::Velocity => jacobian::nv(&self.model),
            Columns::Configuration => self.model.nq(),
        };
        let mut shape = lead.clone();
        let per_row = match part {
            None => {
                shape.extend([6, nv]);
                6 * nv
            }
            Some(_) => 1,
        };
        let model = &*self.model;
        let values = qs.as_slice()?;
        let mut target = Target::new(out, &shape, values)?;
        let slice = target.as_mut_slice()?;
        let mut run = || {
            batch::run_rows(
                values,
                model.nq(),
                rows,
                slice,
                per_row,
                threads,
                || {
                    (
                        Data::new(model),
                        Jacobian::with_columns(model, reference, columns),
                    )
                },
                |(data, jac), q, o| {
                    jacobian::compute_frame_jacobian(model, data, q, id, jac)?;
                    match part {
                        None => o.copy_from_slice(jac.as_slice()),
                        Some(p) => {
                            o[0] = jac
                                .try_manipulability_of(p)
                                .map_err(|e| e.at_configuration(model, q))?
                        }
                    }
                    Ok(())
                },
            )
        };
        let result = if rows > 1 { py.detach(run) } else { run() };
        result.map_err(|e| batch_err(py, e, &lead, |py, e, at| jacobian_err(py, &e, at)))?;
        if part.is_some() && lead.is_empty() && out.is_none() {
            let value = target.as_mut_slice()?[0];
            return Ok(pyo3::types::PyFloat::new(py, value).into_any());
        }
        target.finish(py)
    }
}

/// Configurations read from Python: a numpy array (read in place) or values built here.
enum Configurations<'py> {
    Array(numpy::PyReadonlyArrayDyn<'py, f64>),
    Owned(Vec<f64>),
}

impl Configurations<'_> {
    fn as_slice(&self) -> PyResult<&[f64]> {
        match self {
            Configurations::Array(a) => a
                .as_slice()
                .map_err(|e| PyValueError::new_err(format!("q: {e}"))),
            Configurations::Owned(v) => Ok(v),
        }
    }
}

/// Where results go: the caller's `out=` (checked against the shape), or a
/// new buffer handed to numpy without a copy when done.
enum Target<'py, T: numpy::Element = f64> {
    Caller(Bound<'py, PyAny>, numpy::PyReadwriteArrayDyn<'py, T>),
    Fresh(Vec<T>, Vec<usize>),
}

impl<'py, T: numpy::Element + Copy + Default> Target<'py, T> {
    /// `input`: the values the call reads, which `out=` must not overlap.
    fn new(out: Option<&Bound<'py, PyAny>>, shape: &[usize], input: &[f64]) -> PyResult<Self> {
        // numpy 2 takes 64 dimensions, its Rust binding 32: beyond, an
        // answer, not a panic of the binding.
        if shape.len() > 32 {
            return Err(Python::attach(|py| {
                err(
                    py,
                    "ShapeError",
                    format!(
                        "the result would have {} dimensions (q's batch dimensions and the \
                         result's own), more than the 32 an array may have here; reshape q to \
                         fewer batch dimensions",
                        shape.len()
                    ),
                )
            }));
        }
        Ok(match out {
            Some(o) => Target::Caller(o.clone(), out_array(o, shape, input)?),
            None => Target::Fresh(fresh(shape)?, shape.to_vec()),
        })
    }

    fn as_mut_slice(&mut self) -> PyResult<&mut [T]> {
        match self {
            Target::Caller(_, rw) => Ok(rw.as_slice_mut()?),
            Target::Fresh(v, _) => Ok(v),
        }
    }

    fn finish(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Target::Caller(o, _) => Ok(o),
            Target::Fresh(v, shape) => {
                let a = numpy::ndarray::Array::from_shape_vec(numpy::IxDyn(&shape), v)
                    .map_err(|e| PyValueError::new_err(e.to_string()))?;
                Ok(PyArrayDyn::from_owned_array(py, a).into_any())
            }
        }
    }
}

/// A zeroed buffer for a result of `shape`; a `MemoryError` that gives the
/// size when it cannot be had (instead of the process aborting).
fn fresh<T: Copy + Default>(shape: &[usize]) -> PyResult<Vec<T>> {
    let len = shape.iter().try_fold(1usize, |n, &k| n.checked_mul(k));
    let bytes = len.and_then(|n| n.checked_mul(std::mem::size_of::<T>()));
    let too_big = || {
        let size = bytes.map_or_else(
            || "more than 2^64 bytes".to_string(),
            |b| format!("{:.3} GB", b as f64 / 1e9),
        );
        pyo3::exceptions::PyMemoryError::new_err(format!(
            "cannot allocate the result of shape {shape:?} ({size}); ask for fewer \
             configurations or frames at a time"
        ))
    };
    let (Some(len), Some(_)) = (len, bytes) else {
        return Err(too_big());
    };
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| too_big())?;
    v.resize(len, T::default());
    Ok(v)
}

/// The target of `fk` and `positions`: float64, or float32 (`dtype=`).
enum Poses<'py> {
    F64(Target<'py, f64>),
    F32(Target<'py, f32>),
}

impl<'py> Poses<'py> {
    fn values(&mut self) -> PyResult<batch::Values<'_>> {
        Ok(match self {
            Poses::F64(t) => batch::Values::F64(t.as_mut_slice()?),
            Poses::F32(t) => batch::Values::F32(t.as_mut_slice()?),
        })
    }

    fn finish(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Poses::F64(t) => t.finish(py),
            Poses::F32(t) => t.finish(py),
        }
    }
}

/// Whether `dtype=` asks for float32 (None and float64: no; anything
/// numpy does not read as one of the two: a TypeError).
fn is_float32(py: Python<'_>, dtype: Option<&Bound<'_, PyAny>>) -> PyResult<bool> {
    let Some(d) = dtype else {
        return Ok(false);
    };
    let name = py
        .import("numpy")?
        .call_method1("dtype", (d,))
        .and_then(|t| t.getattr("name"))
        .and_then(|n| n.extract::<String>())
        .map_err(|e| {
            PyTypeError::new_err(format!(
                "dtype= must be numpy.float64 or numpy.float32 ({})",
                e.value(py)
            ))
        })?;
    match name.as_str() {
        "float64" => Ok(false),
        "float32" => Ok(true),
        other => Err(PyTypeError::new_err(format!(
            "dtype= must be numpy.float64 or numpy.float32, not {other}"
        ))),
    }
}

fn check_threads(threads: Option<&Bound<'_, PyAny>>) -> PyResult<Threads> {
    let threads = threads.map(|v| count_arg("threads", v)).transpose()?;
    match threads {
        Some(n) if n < 1 => Err(PyValueError::new_err(format!(
            "threads= must be at least 1 (None: one per core), got {n}"
        ))),
        Some(n) if n > crate::batch::MAX_THREADS as i128 => Err(PyValueError::new_err(format!(
            "threads= must be at most {} (None: one per core), got {n}",
            crate::batch::MAX_THREADS
        ))),
        t => Ok(t.map(|n| n as usize)),
    }
}

/// A Python int for `name=`, not a bool: `threads=True` read as one
/// thread, and `random(True)` as one configuration.
fn count_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<i128> {
    if is_bool(v) {
        return Err(PyTypeError::new_err(format!(
            "{name}= takes a number, not {}: {}",
            if v.is_truthy()? { "True" } else { "False" },
            match name {
                "threads" =>
                    "threads=1 for one thread, threads=None (the default) for one per core",
                _ => "a count such as 1 or 1000",
            }
        )));
    }
    v.extract::<i128>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}= takes an integer, got {}",
            crate::loaders::type_name(v)
        ))
    })
}

/// A Python or numpy bool (`np.bool_` is no `bool` subclass, but reads
/// as 1 through `__float__`).
fn is_bool(v: &Bound<'_, PyAny>) -> bool {
    v.is_instance_of::<pyo3::types::PyBool>()
        || v.get_type()
            .name()
            .is_ok_and(|n| n == "bool" || n == "bool_")
}

/// `seed=`: an integer, not a bool.
fn seed_count(v: &Bound<'_, PyAny>) -> PyResult<i128> {
    count_arg("seed", v)
}

/// `voxel=`: a length in metres (`None` for the default), not a bool.
fn voxel_arg(v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<f64>> {
    match v {
        None => Ok(None),
        Some(v) if is_bool(v) => Err(PyTypeError::new_err(format!(
            "voxel= takes a length in metres, not {}",
            if v.is_truthy()? { "True" } else { "False" }
        ))),
        Some(v) => v.extract::<f64>().map(Some).map_err(|_| {
            PyTypeError::new_err(format!(
                "voxel= takes a length in metres, got {}",
                crate::loaders::type_name(v)
            ))
        }),
    }
}

/// A count or seed given as a Python int: at least 0 (a ValueError that
/// names the parameter, not a bare OverflowError).
/// `samples=`: an integer, or a float that is one (`5e5`, as the
/// workspace's advice and the command line write sample counts).
fn samples_count(v: &Bound<'_, PyAny>) -> PyResult<i128> {
    whole_number("samples", v)
}

/// An integer, or a float that is one.
fn whole_number(name: &str, v: &Bound<'_, PyAny>) -> PyResult<i128> {
    if is_bool(v) {
        return count_arg(name, v);
    }
    if let Ok(n) = v.extract::<i128>() {
        return Ok(n);
    }
    match v.extract::<f64>() {
        Ok(x) if x.is_finite() && x.fract() == 0.0 && x.abs() < 1e30 => Ok(x as i128),
        Ok(x) => Err(PyValueError::new_err(format!(
            "{name}= must be a whole number, got {x}"
        ))),
        Err(_) => Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{name}= must be a whole number, got {}",
            v.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))),
    }
}

pub(crate) fn unsigned(name: &str, v: i128) -> PyResult<u64> {
    u64::try_from(v).map_err(|_| {
        PyValueError::new_err(if v < 0 {
            format!("{name}= must be at least 0, got {v}")
        } else {
            format!("{name}= must be at most {}, got {v}", u64::MAX)
        })
    })
}

/// A batch error as an exception; rows are named only for batched input,
/// by their index in `q`'s batch shape `lead`.
fn batch_err<E>(
    py: Python<'_>,
    e: BatchError<E>,
    lead: &[usize],
    map: impl Fn(Python<'_>, E, &str) -> PyErr,
) -> PyErr {
    match e {
        BatchError::Row(row, e) => map(py, e, &row_label(row, lead)),
        BatchError::Threads(msg) => err(py, "Error", msg),
    }
}

/// `"configuration 5: "` for row 5 of an `(N, nq)` batch, `"configuration
/// (1, 2): "` for the row at `q[1, 2]` of an `(A, B, nq)` one, and nothing
/// for one configuration.
/// The first row of `qs` (rows of `lo.len()` values) with a value below
/// `lo` or above `hi`, that value's index, and how many rows after it have
/// one. Branch-free over blocks of whole rows against the bounds repeated
/// (the compiler vectorises it); rows are looked at one by one only in a
/// block that has a value outside, so a pass over q costs little beside
/// the batch. NaN compares false: it is an error later.
fn first_outside(qs: &[f64], lo: &[f64], hi: &[f64]) -> Option<(usize, usize, usize)> {
    let nq = lo.len();
    if nq == 0 || lo.iter().chain(hi).all(|b| b.is_infinite()) {
        return None;
    }
    let per_block = 64usize.div_ceil(nq);
    let (lo_block, hi_block): (Vec<f64>, Vec<f64>) = (0..per_block * nq)
        .map(|k| (lo[k % nq], hi[k % nq]))
        .unzip();
    let outside = |values: &[f64], lo: &[f64], hi: &[f64]| {
        let mut bad = 0u64;
        for ((x, l), h) in values.iter().zip(lo).zip(hi) {
            bad |= u64::from(*x < *l) | u64::from(*x > *h);
        }
        bad != 0
    };
    let from = qs
        .chunks(nq * per_block)
        .position(|c| outside(c, &lo_block, &hi_block))?
        * per_block;
    let mut rows = qs
        .chunks_exact(nq)
        .enumerate()
        .skip(from)
        .filter(|(_, row)| outside(row, lo, hi));
    let (r, row) = rows.next()?;
    let i = (0..nq).find(|&i| row[i] < lo[i] || row[i] > hi[i])?;
    Some((r, i, rows.count()))
}

fn row_label(row: usize, lead: &[usize]) -> String {
    match lead {
        [] => String::new(),
        [_] => format!("configuration {row}: "),
        _ => {
            let mut index = vec![0; lead.len()];
            let mut rest = row;
            for (i, &n) in index.iter_mut().zip(lead).rev() {
                *i = rest % n.max(1);
                rest /= n.max(1);
            }
            let index: Vec<String> = index.iter().map(usize::to_string).collect();
            format!("configuration ({}): ", index.join(", "))
        }
    }
}

/// An unknown-name error listing (up to 40 of) the known names.
pub(crate) fn unknown<'a>(
    py: Python<'_>,
    what: &str,
    name: &str,
    known: impl Iterator<Item = &'a String>,
) -> PyErr {
    let known: Vec<&String> = known.collect();
    let mut list: Vec<&str> = known.iter().take(40).map(|s| s.as_str()).collect();
    if known.len() > 40 {
        list.push("…");
    }
    err(
        py,
        "UnknownNameError",
        format!("no {what} '{name}'; {what}s are: {}", list.join(", ")),
    )
}

fn parse_reference(reference: &str) -> PyResult<Reference> {
    match reference {
        "aligned" => Ok(Reference::Aligned),
        "space" => Ok(Reference::Space),
        "body" => Ok(Reference::Body),
        other => Err(PyValueError::new_err(format!(
            "reference= is \"aligned\" (Pinocchio LOCAL_WORLD_ALIGNED), \"space\" (WORLD, Modern Robotics J_s) or \"body\" (LOCAL, J_b), got {other:?}"
        ))),
    }
}

fn parse_columns(columns: &str) -> PyResult<Columns> {
    match columns {
        "velocity" => Ok(Columns::Velocity),
        "configuration" => Ok(Columns::Configuration),
        other => Err(PyValueError::new_err(format!(
            "columns= is \"velocity\" (one per degree of freedom, nv, as Pinocchio) or \"configuration\" (one per entry of q, nq, as `fkin jacobian`'s default), got {other:?}"
        ))),
    }
}

fn parse_axes(axes: &str) -> PyResult<Part> {
    match axes {
        "all" => Ok(Part::All),
        "trans" => Ok(Part::Linear),
        "rot" => Ok(Part::Angular),
        other => Err(PyValueError::new_err(format!(
            "axes= is \"all\", \"trans\" or \"rot\" (as Robotics Toolbox), got {other:?}"
        ))),
    }
}

#[pymethods]
impl Robot {
    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Number of configuration values (the length of q).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Number of velocity degrees of freedom (Jacobian columns): nq less one per floating joint.
    #[getter]
    fn nv(&self) -> usize {
        jacobian::nv(&self.model)
    }

    /// The names of the entries of q, in order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model
            .variables()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// The names of every frame (links, joints, tools), in model order; a
    /// frame whose name an earlier kind took is `joint:NAME` (`tool:NAME`),
    /// so that each name given back to `fk` is that frame.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        (0..self.model.frames().len())
            .map(|i| self.model.frame_label(FrameId(i)))
            .collect()
    }

    /// The names of the link frames.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.model
            .frames()
            .iter()
            .filter(|f| f.kind == FrameKind::Link)
            .map(|f| f.name.clone())
            .collect()
    }

    /// Lower joint limits, shape (nq,) (-inf where unbounded).
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let v: Vec<f64> = self.model.variables().iter().map(|v| v.lower).collect();
        numpy::PyArray1::from_vec(py, v)
    }

    /// Upper joint limits, shape (nq,) (inf where unbounded).
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let v: Vec<f64> = self.model.variables().iter().map(|v| v.upper).collect();
        numpy::PyArray1::from_vec(py, v)
    }

    /// The name of the default frame of fk, positions, jacobian and workspace.
    #[getter]
    fn end_effector(&self) -> String {
        self.model.frame_label(self.end_effector)
    }

    /// Warnings found when the robot's file was read (FILE:LINE:COL: warning: ...),
    /// and a note that says why the default end effector is the one it is,
    /// where it is not simply the last frame (one of several equally long
    /// limbs' ends, a gripper's joints not counted), as the command line
    /// prints it.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        let mut all = self.warnings.clone();
        all.extend(self.choice_note.clone());
        all
    }

    /// "built-in", "DH", "POE" or "URDF".
    #[getter]
    fn source(&self) -> &str {
        self.source
    }

    /// The zero configuration (identity quaternions for floating joints), shape (nq,).
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_vec(py, self.model.neutral())
    }

    /// Configurations drawn uniformly within the limits (unbounded angles in
    /// [-pi, pi), unbounded lengths in [-1, 1) m with a warning naming them,
    /// uniform quaternions):
    /// shape (nq,) for n=None, else (n, nq). Row i depends on seed and i only.
    #[pyo3(signature = (n=None, seed=0))]
    fn random<'py>(
        &self,
        py: Python<'py>,
        n: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = seed_count)] seed: i128,
    ) -> PyResult<Bound<'py, PyAny>> {
        let seed = unsigned("seed", seed)?;
        let n = n
            .map(|v| count_arg("n", v))
            .transpose()?
            .map(|n| {
                unsigned("n", n).and_then(|n| {
                    usize::try_from(n)
                        .map_err(|_| PyValueError::new_err(format!("n= is too large, got {n}")))
                })
            })
            .transpose()?;
        // Lengths without limits (a prismatic joint, a floating base's
        // position) have no range to be drawn from: say what was used.
        let unbounded: Vec<&str> = self
            .model
            .variables()
            .iter()
            .filter(|v| {
                v.kind == fkin::model::VariableKind::Length
                    && !(v.lower.is_finite() && v.upper.is_finite())
            })
            .map(|v| v.name.as_str())
            .collect();
        if !unbounded.is_empty() {
            crate::warn(
                py,
                &format!(
                    "{} without limits {} drawn from [-1, 1) m; where another range matters, draw \
                     {} yourself (or give the joint limits in the robot file)",
                    unbounded.join(", "),
                    if unbounded.len() == 1 { "is" } else { "are" },
                    if unbounded.len() == 1 { "it" } else { "them" }
                ),
            )?;
        }
        let nq = self.model.nq();
        let rows = n.unwrap_or(1);
        let shape: Vec<usize> = match n {
            None => vec![nq],
            Some(n) => vec![n, nq],
        };
        let mut target = Target::new(None, &shape, &[])?;
        let model = &*self.model;
        let slice = target.as_mut_slice()?;
        // Without the GIL: millions of rows take a while.
        let drawn = py.detach(|| {
            for (i, q) in slice.chunks_exact_mut(nq.max(1)).take(rows).enumerate() {
                let mut rng = SplitMix64::for_index(seed, i as u64);
                uniform_configuration(model, &mut rng, &mut q[..nq])?;
            }
            Ok::<(), fkin::FkError>(())
        });
        drawn.map_err(|e| fk_err(py, &e, ""))?;
        target.finish(py)
    }

    /// Poses `world_from_frame` as 4x4 float64 matrices.
    ///
    /// q: shape (nq,) -> (4, 4); (N, nq) -> (N, 4, 4), any batch shape
    /// (..., nq) -> (..., 4, 4); or a dict of joint
    /// names (others neutral). frame: a frame name (default: the end
    /// effector); frames: "all" or a list of names -> (..., F, 4, 4).
    /// out: a C-contiguous array of the result's shape and dtype to fill.
    /// threads: for batches (None: one per core); results do not depend on it.
    /// dtype: float64 (default) or float32, the float64 result rounded to
    /// nearest (half the memory; the arithmetic stays in float64).
    #[pyo3(signature = (q, frame=None, *, frames=None, out=None, threads=None, dtype=None))]
    #[allow(clippy::too_many_arguments)]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        frames: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
        dtype: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.forward(py, q, frame, frames, Output::Pose, out, threads, dtype)
    }

    /// Frame origins in the base frame: (3,) for one q, (..., 3) for a batch,
    /// (..., F, 3) with frames=. dtype: float64 (default) or float32.
    #[pyo3(signature = (q, frame=None, *, frames=None, out=None, threads=None, dtype=None))]
    #[allow(clippy::too_many_arguments)]
    fn positions<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        frames: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
        dtype: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.forward(py, q, frame, frames, Output::Position, out, threads, dtype)
    }

    /// The frame Jacobian, rows [v; w] (linear velocity, then angular), one
    /// column per velocity degree of freedom: (6, nv), or (..., 6, nv).
    ///
    /// reference: "aligned" (twist at the frame origin in base axes; Pinocchio
    /// LOCAL_WORLD_ALIGNED, the geometric Jacobian), "space" (at the base
    /// origin; Pinocchio WORLD, Modern Robotics J_s with its rows swapped) or
    /// "body" (frame axes; Pinocchio LOCAL, Modern Robotics J_b, rows swapped).
    ///
    /// columns: "velocity" (the default, as Pinocchio: one column per degree
    /// of freedom, nv; a planar joint's in its moving frame, a floating or
    /// ball joint's angular ones a body rate) or "configuration" (one column
    /// per entry of q, nq: d(pose)/dq, the `fkin jacobian` command's default).
    /// They differ only for planar, ball and floating joints.
    #[pyo3(signature = (q, frame=None, *, reference="aligned", columns="velocity", out=None, threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        reference: &str,
        columns: &str,
        out: Option<&Bound<'py, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let reference = parse_reference(reference)?;
        let columns = parse_columns(columns)?;
        self.jacobians(py, q, frame, reference, columns, None, out, threads)
    }

    /// Yoshikawa's manipulability sqrt(det(J J^T)) of the aligned Jacobian's
    /// rows chosen by axes ("trans", the default as on the command line: a
    /// measure in metres; "rot"; "all", Robotics Toolbox's default, which
    /// mixes metres and radians; with fewer joints than rows, the product
    /// of the singular values): a float, or q's batch shape (N,), (A, B), ….
    #[pyo3(signature = (q, frame=None, *, axes="trans", out=None, threads=None))]
    fn manipulability<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        axes: &str,
        out: Option<&Bound<'py, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let part = parse_axes(axes)?;
        self.jacobians(
            py,
            q,
            frame,
            Reference::Aligned,
            Columns::Velocity,
            Some(part),
            out,
            threads,
        )
    }

    /// Monte Carlo reachable (and optionally dexterous) workspace of a frame
    /// (default: the end effector), or of a point fixed in it.
    #[pyo3(signature = (samples=1_000_000, *, voxel=None, seed=0, dexterity=false, threads=None,
        frame=None, point=None, ranges=None, hull=true, points=true, until_stable=None))]
    #[allow(clippy::too_many_arguments)]
    fn workspace(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = samples_count)] samples: i128,
        voxel: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = seed_count)] seed: i128,
        dexterity: bool,
        threads: Option<&Bound<'_, PyAny>>,
        frame: Option<&str>,
        point: Option<&Bound<'_, PyAny>>,
        ranges: Option<&Bound<'_, PyDict>>,
        hull: bool,
        points: bool,
        until_stable: Option<f64>,
    ) -> PyResult<crate::workspace::Workspace> {
        let options = crate::workspace::Options {
            // (0 is the library's WorkspaceError, as on the command line;
            // a negative count is the same error, not another type.)
            samples: match samples {
                n if n < 0 => {
                    return Err(err(
                        py,
                        "WorkspaceError",
                        format!("samples= must be at least 1, got {n}"),
                    ))
                }
                n => unsigned("samples", n)?,
            },
            voxel: voxel_arg(voxel)?,
            seed: unsigned("seed", seed)?,
            dexterity,
            threads: check_threads(threads)?,
            frame: self.frame(py, frame)?,
            // Read here so that its error names it (pyo3's said only
            // "expected a sequence of length 3").
            point: match point {
                None => [0.0; 3],
                Some(p) => p.extract::<[f64; 3]>().map_err(|e| {
                    PyValueError::new_err(format!(
                        "point= is the point x, y, z (metres) in the frame whose workspace is \
                         sampled: {e}"
                    ))
                })?,
            },
            ranges: crate::workspace::ranges(ranges)?,
            hull,
            points,
            until_stable,
        };
        crate::workspace::run(py, &self.model, options)
    }

    /// This robot's serial chain from base to tip (default: the root and the
    /// end effector) as a DH table robot, checked against this robot's FK.
    #[pyo3(signature = (convention="modified", *, base=None, tip=None))]
    fn to_dh(
        &self,
        py: Python<'_>,
        convention: &str,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> PyResult<Robot> {
        let convention = crate::loaders::parse_convention(convention)?;
        let base = match base {
            None => FrameId(0),
            Some(b) => self.frame(py, Some(b))?,
        };
        let tip = self.frame(py, tip)?;
        let x = fkin::dh_extract::extract_dh(
            &self.model,
            base,
            tip,
            convention,
            &fkin::dh_extract::ExtractOptions::default(),
        )
        .map_err(|e| err(py, "ConversionError", e.to_string()))?;
        let mut warnings: Vec<String> = x.warnings.iter().map(|w| w.to_string()).collect();
        if x.residual.is_nan() || x.residual > 1e-9 {
            warnings.push(format!(
                "the table reproduces the model only to {:.3e} (worst entry over {} configurations)",
                x.residual,
                x.samples + 1
            ));
        }
        // Joints off the base-to-tip chain (a gripper's fingers) are not in
        // the table: say which, since q loses them.
        let kept: Vec<&str> = x.table.rows.iter().map(|r| r.name.as_str()).collect();
        let left: Vec<&str> = self
            .model
            .variables()
            .iter()
            .map(|v| v.name.as_str())
            .filter(|n| !kept.contains(n))
            .collect();
        // The table takes its joints root first, which need not be this
        // robot's q order: the same q would then give other poses.
        if !x.variables.windows(2).all(|w| w[0] < w[1]) {
            let names = |order: &[usize]| {
                order
                    .iter()
                    .map(|&i| self.model.variables()[i].name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let mut sorted = x.variables.clone();
            sorted.sort_unstable();
            warnings.push(format!(
                "the DH table takes its joints in chain order, root first ({}), not in this \
                 robot's q order ({}): reorder q for it",
                names(&x.variables),
                names(&sorted)
            ));
        }
        if !left.is_empty() {
            warnings.push(format!(
                "the DH table holds the {} joints from the base to '{}'; {} {} not on that chain \
                 and left out (nq {} → {})",
                kept.len(),
                self.model.frames()[tip.0].name,
                left.join(", "),
                if left.len() == 1 { "is" } else { "are" },
                self.model.nq(),
                kept.len()
            ));
        }
        for w in &warnings {
            crate::warn(py, w)?;
        }
        let model = x
            .table
            .to_model()
            .map_err(|e| crate::errors::model_err(py, &e))?;
        let mut robot = Robot::new(model, Some(x.table), "DH");
        robot.warnings = warnings;
        Ok(robot)
    }

    /// Identifies the robot's true geometry from measured tool positions
    /// (N × 3, metres) and optionally orientations (N × 3 × 3 rotation
    /// matrices) at the joint values `q` (N × nq), in the measurement
    /// frame. Returns the calibrated robot and the report (a dict: errors
    /// before and after, every parameter with its correction, standard
    /// deviation and status, rank, observability, predicted accuracy).
    /// `frame` names the frame measured (default: the end effector): the
    /// chain from the base to it is calibrated, and q has a column per
    /// joint of the robot (those off that chain are ignored). A fit that
    /// is not plausible (corrections far beyond manufacturing errors)
    /// raises `CalibrationError`, as the command line refuses it;
    /// `accept_implausible=True` returns it with a warning.
    #[pyo3(signature = (q, positions, orientations=None, *, model="poe", robust=true, sigma_position=20e-6, sigma_rotation=None, frame=None, accept_implausible=false))]
    #[allow(clippy::too_many_arguments)]
    fn calibrate<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        positions: &Bound<'py, PyAny>,
        orientations: Option<&Bound<'py, PyAny>>,
        model: &str,
        robust: bool,
        sigma_position: f64,
        sigma_rotation: Option<f64>,
        frame: Option<&str>,
        accept_implausible: bool,
    ) -> PyResult<(Robot, Bound<'py, PyDict>)> {
        use fkin::calibrate::{self as cal, Chain, Measurement, Options, Status};
        let tip = self.frame(py, frame)?;
        let fail = |m: String| err(py, "CalibrationError", m);
        let nq = self.model.nq();
        let qa = read_f64(q, "q")?;
        let pa = read_f64(positions, "positions")?;
        let (qs, ps) = (qa.as_slice()?, pa.as_slice()?);
        if qa.shape().len() != 2 {
            return Err(err(
                py,
                "ShapeError",
                format!("q: expected shape (N, {nq}), got {:?}", qa.shape()),
            ));
        }
        let (n, width) = (qa.shape()[0], qa.shape()[1]);
        let tip_name = self.model.frames()[tip.0].name.clone();
        if self.model.frames()[tip.0].joint == fkin::JointId(0) {
            return Err(fail(format!(
                "frame '{tip_name}' has no joint above it: nothing moves it, so there is \
                 nothing to calibrate; choose a frame after the robot's joints (frame=)"
            )));
        }
        if pa.shape() != [n, 3] {
            return Err(err(
                py,
                "ShapeError",
                format!("positions: expected shape ({n}, 3), got {:?}", pa.shape()),
            ));
        }
        let rot = match orientations {
            None => None,
            Some(o) => {
                let oa = read_f64(o, "orientations")?;
                if oa.shape() != [n, 3, 3] {
                    return Err(err(
                        py,
                        "ShapeError",
                        format!(
                            "orientations: expected shape ({n}, 3, 3), got {:?}",
                            oa.shape()
                        ),
                    ));
                }
                Some(oa.as_slice()?.to_vec())
            }
        };
        // NaN or ±inf: named by row, as fk and detect name them.
        if let Some((what, row, v)) = crate::arrays::first_non_finite(&[
            ("q", qs, width),
            ("positions", ps, 3),
            ("orientations", rot.as_deref().unwrap_or(&[]), 9),
        ]) {
            return Err(err(
                py,
                "NonFiniteError",
                format!(
                    "{what}: measurement {} (row {row} of the data) has a value that is not a \
                     finite number ({v})",
                    row + 1
                ),
            ));
        }
        // The chain to the frame measured; joints off it (a gripper's fingers)
        // are left out, and q's columns are taken in the chain's order, as
        // the command line does. The joints left out go in the report, not a
        // warning: q keeps their columns, and they cannot move the frame.
        type Nominal = (fkin::poe::PoeChain, Vec<usize>, Vec<String>);
        let poe = || -> PyResult<Nominal> {
            let model = &self.model;
            let cannot = |e: &dyn std::fmt::Display| {
                fail(format!(
                    "robot '{}' cannot be calibrated: {e}; calibration needs a serial chain of \
                     revolute, prismatic or helical joints, each driven by its own variable",
                    model.name()
                ))
            };
            let (chain, left_out) =
                fkin::poe::PoeChain::from_model_chain(model, tip).map_err(|e| cannot(&e))?;
            let columns = chain.variable_columns(model);
            // A joint left out that follows one on the chain: the chain goes on
            // through it, and the measured point most likely lies beyond the
            // end effector (not when the frame was chosen).
            if let (None, Some(j)) = (frame, chain.left_out_following(model, &left_out)) {
                return Err(cannot(&fkin::poe::PoeError::NotSerial(j.clone())));
            }
            if !columns.windows(2).all(|w| w[0] < w[1]) {
                crate::warn(
                    py,
                    &format!(
                        "calibrate: the calibrated robot takes its joints in chain order, root \
                         first ({}), not in this robot's q order",
                        chain.joint_names.join(", ")
                    ),
                )?;
            }
            Ok((chain, columns, left_out))
        };
        let (chain, columns, left_out) = match model {
            "poe" => {
                let (p, columns, left_out) = poe()?;
                (
                    Chain::poe(&p).map_err(|e| fail(e.to_string()))?,
                    columns,
                    left_out,
                )
            }
            "mdh-hayati" | "dh" => {
                // The robot's own table ends at its end effector; the chain
                // to another frame is converted from its screws.
                let own = self.dh.as_ref().filter(|_| tip == self.end_effector);
                let (table, columns, left_out) = match own {
                    Some(t) => (t.clone(), (0..nq).collect(), Vec::new()),
                    None => {
                        let (p, columns, left_out) = poe()?;
                        let table = fkin::convert::poe_to_dh(&p, fkin::dh::Convention::Modified)
                            .map_err(|e| fail(format!("no DH table ({e}); use model=\"poe\"")))?
                            .table;
                        (table, columns, left_out)
                    }
                };
                (
                    Chain::dh(&table, model == "mdh-hayati").map_err(|e| fail(e.to_string()))?,
                    columns,
                    left_out,
                )
            }
            other => {
                return Err(PyValueError::new_err(format!(
                    "model={other:?}: choose \"poe\", \"mdh-hayati\" or \"dh\""
                )))
            }
        };
        // q has a column per variable of the robot, or one per joint of
        // the chain (as the command line's files have).
        let columns: Vec<usize> = if width == nq {
            columns
        } else if width == columns.len() {
            (0..width).collect()
        } else {
            let chain = if columns.len() == nq {
                String::new()
            } else {
                format!(
                    " or (N, {}) (one per joint of the chain to '{tip_name}')",
                    columns.len()
                )
            };
            return Err(err(
                py,
                "ShapeError",
                format!(
                    "q: expected shape (N, {nq}) (a column per variable of the robot){chain}, \
                     got {:?}",
                    qa.shape()
                ),
            ));
        };
        let data: Vec<Measurement> = (0..n)
            .map(|i| {
                let row = &qs[i * width..(i + 1) * width];
                let mut m = Measurement::position(
                    columns.iter().map(|&c| row[c]).collect(),
                    [ps[3 * i], ps[3 * i + 1], ps[3 * i + 2]],
                );
                if let Some(r) = &rot {
                    let r = &r[9 * i..9 * i + 9];
                    m.orientation = Some(fkin::math::Rotation([
                        [r[0], r[1], r[2]],
                        [r[3], r[4], r[5]],
                        [r[6], r[7], r[8]],
                    ]));
                }
                m
            })
            .collect();
        let defaults = Options::default();
        let options = Options {
            robust,
            sigma_position,
            sigma_rotation: sigma_rotation.unwrap_or(defaults.sigma_rotation),
            ..defaults
        };
        let c = py
            .detach(|| cal::calibrate(&chain, &data, &options))
            .map_err(|e| fail(e.to_string()))?;
        let calibrated = match (model, c.chain.to_dh_table()) {
            ("poe", _) | (_, None) => {
                let chain = c.chain.to_poe();
                let m = fkin::convert::poe_to_model(&chain).map_err(|e| fail(e.to_string()))?;
                Robot::new(m, None, "POE").with_recipe(Recipe::Poe(chain))
            }
            (_, Some(t)) => {
                let m = t.to_model().map_err(|e| fail(e.to_string()))?;
                Robot::new(m, Some(t), "DH")
            }
        };
        if let Some(why) = c.implausible() {
            let advice = if model == "dh" {
                "the plain DH model is ill-conditioned where consecutive axes are nearly \
                 parallel: use model=\"mdh-hayati\" or model=\"poe\""
            } else {
                "check the units (metres and radians), the joint order of q, sigma_position, \
                 outliers (robust=True) and the nominal model"
            };
            let what = format!("this fit is not plausible: {why}: {advice}");
            if !accept_implausible {
                return Err(fail(format!(
                    "{what}; accept_implausible=True returns it anyway"
                )));
            }
            crate::warn(py, &format!("calibrate: {what}"))?;
        }
        let report = PyDict::new(py);
        let stats = |f: &cal::FitStats| -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            d.set_item("count", f.count)?;
            d.set_item("position_rms", f.position_rms)?;
            d.set_item("position_max", f.position_max)?;
            // None without an orientation measured (0 would read as exact).
            let rotation = |v: f64| (f.oriented > 0).then_some(v);
            d.set_item("rotation_rms", rotation(f.rotation_rms))?;
            d.set_item("rotation_max", rotation(f.rotation_max))?;
            Ok(d)
        };
        report.set_item("model", model)?;
        report.set_item("frame", &tip_name)?;
        report.set_item("left_out", left_out)?;
        report.set_item("before", stats(&c.before)?)?;
        report.set_item("registered", stats(&c.registered)?)?;
        report.set_item("after", stats(&c.after)?)?;
        report.set_item("rank", c.rank)?;
        report.set_item("iterations", c.iterations)?;
        report.set_item("variance_factor", c.variance_factor)?;
        report.set_item("outliers", c.outliers.clone())?;
        report.set_item("singular_values", c.singular_values.clone())?;
        // A URDF robot's calibrated URDF: its own file with the calibrated
        // joint origins (names, meshes and limits kept), in its root frame,
        // as `fkin calibrate -o FILE.urdf` writes it; None for other robots,
        // or where a URDF cannot hold the fit (the measured frame is a
        // joint's own child link: report["urdf_note"] says so).
        let (urdf, note) = match &self.recipe {
            Recipe::Urdf {
                text,
                file,
                floating_base: None,
            } => match cal::calibrated_urdf(text, file, &chain, &c.chain, &tip_name) {
                Ok(u) => {
                    if u.end_effector != tip_name {
                        crate::warn(
                            py,
                            &format!(
                                "calibrate: the calibrated URDF's default end effector is \
                                 '{}', not the measured '{tip_name}' (the calibrated pose of \
                                 '{tip_name}' changed which frame lies farthest after the last \
                                 joint): pass frame='{tip_name}' when you use report[\"urdf\"]",
                                u.end_effector
                            ),
                        )?;
                    }
                    (Some(u.text), None)
                }
                Err(e) => (None, Some(e.to_string())),
            },
            _ => (None, None),
        };
        report.set_item("urdf", urdf)?;
        report.set_item("urdf_note", note)?;
        let o = &c.observability;
        let obs = PyDict::new(py);
        for (k, v) in [
            ("o1", o.o1),
            ("o2", o.o2),
            ("o3", o.o3),
            ("o4", o.o4),
            ("o5", o.o5),
            ("condition", o.condition),
        ] {
            obs.set_item(k, v)?;
        }
        report.set_item("observability", obs)?;
        let acc = PyDict::new(py);
        acc.set_item("rms", c.predicted.rms)?;
        acc.set_item("max", c.predicted.max)?;
        acc.set_item("samples", c.predicted.samples)?;
        report.set_item("predicted", acc)?;
        let mut params = Vec::with_capacity(c.params.len());
        for p in &c.params {
            let d = PyDict::new(py);
            d.set_item("name", &p.param.name)?;
            let (status, reason) = match &p.status {
                Status::Free => ("identified", String::new()),
                Status::Unobservable(r) => ("unobservable", r.clone()),
                Status::Redundant { reason, .. } => ("redundant", reason.clone()),
            };
            d.set_item("status", status)?;
            d.set_item("reason", reason)?;
            d.set_item("correction", p.correction)?;
            d.set_item("sigma", p.sigma)?;
            params.push(d);
        }
        report.set_item("params", params)?;
        Ok((calibrated, report))
    }

    /// The robot as URDF XML text.
    fn to_urdf(&self, py: Python<'_>) -> PyResult<String> {
        fkin::urdf::writer::model_to_urdf(&self.model)
            .map_err(|e| err(py, "ConversionError", e.to_string()))
    }

    /// The DH table as a file that fkin.load reads (DH robots only).
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        match &self.dh {
            Some(t) => Ok(t.to_toml()),
            // A POE robot (a POE file, fkin.POE) writes its POE file.
            None if self.source == "POE" => {
                fkin::poe::PoeChain::from_model(&self.model, self.end_effector)
                    .map(|c| c.to_toml())
                    .map_err(|e| err(py, "ConversionError", e.to_string()))
            }
            None => Err(err(
                py,
                "ConversionError",
                format!(
                    "robot '{}' is neither a DH table nor a POE chain; robot.to_dh() gives a DH \
                     table to write",
                    self.model.name()
                ),
            )),
        }
    }

    /// The DH table like Robotics Toolbox's print(robot), or the joint tree.
    fn __str__(&self) -> String {
        if let Some(t) = &self.dh {
            return t.to_string();
        }
        let m = &*self.model;
        let mut s = format!(
            "{}: {} joint variables, {} frames ({})\n",
            m.name(),
            m.nq(),
            m.frames().len(),
            self.source
        );
        let joints = m.joints();
        let mut depth = vec![0usize; joints.len()];
        for (i, j) in joints.iter().enumerate().skip(1) {
            depth[i] = depth[j.parent.0] + 1;
            let limits = if j.limits.lower.is_finite() || j.limits.upper.is_finite() {
                format!(" [{}, {}]", j.limits.lower, j.limits.upper)
            } else {
                String::new()
            };
            let mimic = match j.mimic {
                Some((master, k, o)) => {
                    format!(" mimics {} (x{k} {o:+})", joints[master.0].name)
                }
                None => String::new(),
            };
            s.push_str(&format!(
                "{}{} ({}){limits}{mimic}\n",
                "  ".repeat(depth[i]),
                j.name,
                j.joint_type.urdf_name()
            ));
        }
        s.push_str(&format!("end effector: {}", self.end_effector()));
        s
    }

    /// Pickling (multiprocessing, joblib, dask): the robot is rebuilt from
    /// its DH table, screws or URDF text, to the same poses bit for bit.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        crate::pickle::reduce(py, self)
    }

    fn __repr__(&self) -> String {
        format!(
            "<fkin.Robot '{}' ({}): nq={}, {} frames, end effector '{}'>",
            self.model.name(),
            self.source,
            self.model.nq(),
            self.model.frames().len(),
            self.end_effector()
        )
    }
}
