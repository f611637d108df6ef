//! The `fkin._fkin` extension module: conversions between numpy / Python
//! values and the `fkin` library, and the mapping of its errors to Python
//! exceptions. No kinematics is computed here; everything calls `fkin`.
//!
//! Built by maturin (see `pyproject.toml`); the Python package around it is
//! `python/fkin/`.

mod arrays;
mod batch;
mod errors;
mod loaders;
mod pickle;
mod robot;
mod workspace;

use fkin::detect::{DetectOptions, Sample};
use fkin::math::Rotation;
use fkin::Transform;
use numpy::{PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::{new_f64, read_f64};
use crate::errors::err;
use crate::robot::Robot;

/// Issues a Python `UserWarning`.
pub(crate) fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    let msg = std::ffi::CString::new(message.replace('\0', " "))
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    PyErr::warn(py, &category, &msg, 1)
}

/// The rotation blocks of `t`: (..., 4, 4) or (..., 3, 3) → leading shape and rotations.
fn rotations(py: Python<'_>, t: &Bound<'_, PyAny>) -> PyResult<(Vec<usize>, Vec<Rotation>)> {
    let a = read_f64(t, "T")?;
    let shape = a.shape().to_vec();
    let k = match shape.as_slice() {
        [.., 4, 4] => 4,
        [.., 3, 3] => 3,
        _ => {
            return Err(err(
                py,
                "ShapeError",
                format!("T has shape {shape:?}; give (..., 4, 4) poses or (..., 3, 3) rotations"),
            ))
        }
    };
    let v = a
        .as_slice()
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    // A single matrix is "T", one of a batch "T[i]" (flat index).
    let single = shape.len() == 2;
    // Checked without the GIL: a batch of millions takes a while.
    let out = py
        .detach(|| checked_rotations(v, k, single))
        .map_err(|(kind, message)| err(py, kind, message))?;
    Ok((shape[..shape.len() - 2].to_vec(), out))
}

/// The rotations of the `k × k` matrices in `v`, each checked to be one;
/// else the error's kind and message.
fn checked_rotations(
    v: &[f64],
    k: usize,
    single: bool,
) -> Result<Vec<Rotation>, (&'static str, String)> {
    let which = |i: usize| {
        if single {
            "T".to_string()
        } else {
            format!("T[{i}]")
        }
    };
    let mut out = Vec::with_capacity(v.len() / (k * k));
    for m in v.chunks_exact(k * k) {
        let r = Rotation([
            [m[0], m[1], m[2]],
            [m[k], m[k + 1], m[k + 2]],
            [m[2 * k], m[2 * k + 1], m[2 * k + 2]],
        ]);
        if r.0.iter().flatten().any(|x| !x.is_finite()) {
            return Err(("NonFiniteError", "T has a non-finite entry".into()));
        }
        // A pose's last row is 0 0 0 1 (as fkin.DH's base= and detect
        // check it); another 4 × 4 is no rigid transform.
        if k == 4 && m[12..16] != [0.0, 0.0, 0.0, 1.0] {
            return Err((
                "ConversionError",
                format!(
                    "{} is not a pose: its last row is {:?}, not [0, 0, 0, 1]; give rigid \
                     transforms or (..., 3, 3) rotations",
                    which(out.len()),
                    &m[12..16]
                ),
            ));
        }
        // A rotation, to the rounding of printed or float32 data (four
        // decimals put RᵀR about 1e-4 from I): RᵀR = I, det = +1.
        let off = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| {
                let d: f64 = (0..3).map(|k| r.0[k][i] * r.0[k][j]).sum();
                (d - if i == j { 1.0 } else { 0.0 }).abs()
            })
            .fold(0.0f64, f64::max);
        let det = r.0[0][0] * (r.0[1][1] * r.0[2][2] - r.0[1][2] * r.0[2][1])
            - r.0[0][1] * (r.0[1][0] * r.0[2][2] - r.0[1][2] * r.0[2][0])
            + r.0[0][2] * (r.0[1][0] * r.0[2][1] - r.0[1][1] * r.0[2][0]);
        if off > 1e-3 {
            return Err((
                "ConversionError",
                format!(
                    "{} is not a rotation: R^T R differs from the identity by {off:.6e} \
                     (more than the 1e-3 allowed), det R = {det:.6}; give poses or rotation \
                     matrices",
                    which(out.len())
                ),
            ));
        }
        if det <= 0.0 {
            return Err((
                "ConversionError",
                format!(
                    "{} is not a rotation: det R = {det:.6}, a reflection (a left-handed \
                     frame); give poses or rotation matrices",
                    which(out.len())
                ),
            ));
        }
        out.push(r);
    }
    Ok(out)
}

/// Roll, pitch, yaw (URDF's fixed-axis X-Y-Z: R = Rz(yaw) Ry(pitch) Rx(roll))
/// of poses (..., 4, 4) or rotations (..., 3, 3): shape (..., 3), radians.
#[pyfunction]
fn rpy<'py>(py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let (mut shape, rs) = rotations(py, t)?;
    shape.push(3);
    let a = new_f64(py, &shape);
    {
        let mut rw = a
            .try_readwrite()
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
        let s = rw.as_slice_mut()?;
        py.detach(|| {
            for (o, r) in s.chunks_exact_mut(3).zip(&rs) {
                o.copy_from_slice(&r.to_rpy());
            }
        });
    }
    Ok(a.into_any())
}

/// Unit quaternions (x, y, z, w) — Pinocchio's and SciPy's order, w >= 0 —
/// of poses (..., 4, 4) or rotations (..., 3, 3): shape (..., 4).
#[pyfunction]
fn quaternion<'py>(py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let (mut shape, rs) = rotations(py, t)?;
    shape.push(4);
    let a = new_f64(py, &shape);
    {
        let mut rw = a
            .try_readwrite()
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
        let s = rw.as_slice_mut()?;
        py.detach(|| {
            for (o, r) in s.chunks_exact_mut(4).zip(&rs) {
                let q = r.to_quaternion();
                let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
                o.copy_from_slice(&[sign * q.x, sign * q.y, sign * q.z, sign * q.w]);
            }
        });
    }
    Ok(a.into_any())
}

/// What fkin.detect found: which reading of a DH table explains reference poses.
#[pyclass(frozen, module = "fkin", name = "Detection")]
struct Detection {
    inner: fkin::detect::Detection,
    /// What `fkin.detect` was given: the table, copies of `q` and the
    /// poses, the tolerance. A detection is pickled as these and detected
    /// again when unpickled, which gives the same result (the search is
    /// deterministic).
    args: Py<PyTuple>,
}

#[pymethods]
impl Detection {
    /// Whether some reading fits the reference within the tolerance.
    #[getter]
    fn explained(&self) -> bool {
        self.inner.explained()
    }

    /// The convention of the best reading: "standard" or "modified".
    #[getter]
    fn convention(&self) -> &'static str {
        self.inner.best.reading.convention.as_str()
    }

    /// The best reading in words (e.g. "as labelled", "standard DH, not modified").
    #[getter]
    fn description(&self) -> String {
        self.inner.best.reading.describe(self.inner.labelled)
    }

    /// Worst position error of the best reading over the samples, metres.
    #[getter]
    fn position_error(&self) -> f64 {
        self.inner.best.position_error
    }

    /// Worst rotation error of the best reading, radians; None when the
    /// reference gave positions only (nothing was compared, as the command
    /// line's JSON gives null).
    #[getter]
    fn rotation_error(&self) -> Option<f64> {
        self.inner
            .oriented
            .then_some(self.inner.best.rotation_error)
    }

    /// The table as the best reading reads it, as a robot.
    #[getter]
    fn robot(&self, py: Python<'_>) -> PyResult<Robot> {
        let t = self.inner.best.table.clone();
        let model = t.to_model().map_err(|e| errors::model_err(py, &e))?;
        Ok(Robot::new(model, Some(t), "DH"))
    }

    fn __str__(&self) -> String {
        self.inner.to_string()
    }

    /// Pickling (multiprocessing, joblib, dask): detected again from the
    /// same inputs when unpickled.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let restore = py.import("fkin._fkin")?.getattr("_restore_detection")?;
        Ok((restore, self.args.bind(py).clone()))
    }

    fn __repr__(&self) -> String {
        format!(
            "<fkin.Detection {}: {} (position error {:.3e} m)>",
            if self.inner.explained() {
                "explained"
            } else {
                "not explained"
            },
            self.description(),
            self.inner.best.position_error
        )
    }
}

/// Which DH convention (or which usual mistake: shifted a/alpha columns,
/// a and d swapped, degrees, reversed joints) makes `table` (a DH robot)
/// reproduce reference end poses: q (N, n) with poses (N, 4, 4), or end
/// positions (N, 3) when the orientation is unknown.
#[pyfunction]
#[pyo3(signature = (table, q, poses, *, tolerance=1e-6))]
fn detect(
    py: Python<'_>,
    table: &Bound<'_, Robot>,
    q: &Bound<'_, PyAny>,
    poses: &Bound<'_, PyAny>,
    tolerance: f64,
) -> PyResult<Detection> {
    let Some(dh) = &table.get().dh else {
        return Err(err(
            py,
            "ConversionError",
            "detect needs a DH robot (fkin.DH, a DH file or a built-in)",
        ));
    };
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "tolerance= must be a positive number of metres, got {tolerance}"
        )));
    }
    let n = dh.rows.len();
    let qa = read_f64(q, "q")?;
    let qshape = qa.shape().to_vec();
    let rows = match qshape.as_slice() {
        [m, k] if *k == n => *m,
        _ => {
            return Err(err(
                py,
                "ShapeError",
                format!("q has shape {qshape:?}, expected (N, {n})"),
            ))
        }
    };
    let pa = read_f64(poses, "poses")?;
    let pshape = pa.shape().to_vec();
    let orientation = match pshape.as_slice() {
        [m, 4, 4] if *m == rows => true,
        [m, 3] if *m == rows => false,
        _ => {
            return Err(err(
                py,
                "ShapeError",
                format!("poses has shape {pshape:?}, expected ({rows}, 4, 4) or ({rows}, 3)"),
            ))
        }
    };
    let qv = qa
        .as_slice()
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    let pv = pa
        .as_slice()
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    // NaN or ±inf: named by row, as fk names them.
    let per_pose = if orientation { 16 } else { 3 };
    if let Some((what, row, v)) =
        crate::arrays::first_non_finite(&[("q", qv, n), ("poses", pv, per_pose)])
    {
        return Err(err(
            py,
            "NonFiniteError",
            format!("{what}: row {row} has a value that is not finite ({v})"),
        ));
    }
    let mut samples = Vec::with_capacity(rows);
    for i in 0..rows {
        let pose = if orientation {
            let m = &pv[16 * i..16 * i + 16];
            let mut mm = [[0.0; 4]; 4];
            for (r, row) in mm.iter_mut().enumerate() {
                row.copy_from_slice(&m[4 * r..4 * r + 4]);
            }
            Transform::from_matrix(&mm)
                .map_err(|e| err(py, "ShapeError", format!("poses[{i}]: {e}")))?
        } else {
            let p = &pv[3 * i..3 * i + 3];
            Transform::from_translation([p[0], p[1], p[2]])
        };
        samples.push(Sample {
            q: qv[n * i..n * (i + 1)].to_vec(),
            pose,
            orientation,
        });
    }
    let options = DetectOptions {
        tolerance,
        ..DetectOptions::default()
    };
    // Wrong inputs (no rows, wrong lengths) are a ShapeError, a ValueError.
    let inner = fkin::detect::detect(dh, &samples, &options).map_err(|e| {
        let class = match e {
            fkin::detect::DetectError::NoSamples | fkin::detect::DetectError::Length { .. } => {
                "ShapeError"
            }
            _ => "Error",
        };
        err(py, class, e.to_string())
    })?;
    let args = PyTuple::new(
        py,
        [
            table.clone().into_any(),
            qa.as_array().to_pyarray(py).into_any(),
            pa.as_array().to_pyarray(py).into_any(),
            tolerance.into_pyobject(py)?.into_any(),
        ],
    )?
    .unbind();
    Ok(Detection { inner, args })
}

/// Detects again what a pickled `fkin.Detection` found (the callable of
/// `Detection.__reduce__`).
#[pyfunction]
fn _restore_detection(
    py: Python<'_>,
    table: &Bound<'_, Robot>,
    q: &Bound<'_, PyAny>,
    poses: &Bound<'_, PyAny>,
    tolerance: f64,
) -> PyResult<Detection> {
    detect(py, table, q, poses, tolerance)
}

/// For scripts/bench_python.py: seconds per run of the batched forward
/// kinematics on `q` (N, nq), one thread, end-effector (or `frame`) poses
/// into a buffer allocated once — the Rust batch path without Python around it.
#[pyfunction]
#[pyo3(signature = (robot, q, frame=None, runs=5))]
fn _bench_forward(
    py: Python<'_>,
    robot: &Robot,
    q: &Bound<'_, PyAny>,
    frame: Option<&str>,
    runs: usize,
) -> PyResult<Vec<f64>> {
    let id = robot.frame(py, frame)?;
    let a = read_f64(q, "q")?;
    let nq = robot.model.nq();
    let values = a
        .as_slice()
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    if nq == 0 || values.len() % nq != 0 {
        return Err(err(
            py,
            "ShapeError",
            format!("q must have shape (N, {nq})"),
        ));
    }
    let rows = values.len() / nq;
    let mut out = vec![0.0; rows * 16];
    let model = &*robot.model;
    let cache = &robot.cache;
    let ids = [id];
    py.detach(|| {
        let mut times = Vec::with_capacity(runs);
        for _ in 0..runs {
            let start = std::time::Instant::now();
            batch::forward(
                model,
                cache,
                values,
                rows,
                &ids,
                batch::Output::Pose,
                batch::Values::F64(&mut out),
                Some(1),
            )
            .map_err(|_| "a configuration failed".to_string())?;
            times.push(start.elapsed().as_secs_f64());
        }
        Ok::<_, String>(times)
    })
    .map_err(|e| err(py, "Error", e))
}

/// The `fkin._fkin` module.
#[pymodule]
fn _fkin(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_class::<workspace::Workspace>()?;
    m.add_class::<Detection>()?;
    m.add_function(wrap_pyfunction!(loaders::load, m)?)?;
    m.add_function(wrap_pyfunction!(loaders::check, m)?)?;
    m.add_function(wrap_pyfunction!(loaders::robot, m)?)?;
    m.add_function(wrap_pyfunction!(loaders::builtin_robots, m)?)?;
    m.add_function(wrap_pyfunction!(loaders::dh, m)?)?;
    m.add_function(wrap_pyfunction!(loaders::poe, m)?)?;
    m.add_function(wrap_pyfunction!(rpy, m)?)?;
    m.add_function(wrap_pyfunction!(quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(detect, m)?)?;
    m.add_function(wrap_pyfunction!(_restore_detection, m)?)?;
    m.add_function(wrap_pyfunction!(_bench_forward, m)?)?;
    m.add_function(wrap_pyfunction!(pickle::_restore_robot, m)?)?;
    m.add_function(wrap_pyfunction!(workspace::_restore_workspace, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
