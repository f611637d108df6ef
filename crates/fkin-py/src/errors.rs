//! Library errors → the exception classes of `fkin._errors` (defined in
//! Python so that they can derive from both `fkin.Error` and `ValueError`).

use fkin::FkError;
use pyo3::prelude::*;

/// An exception of class `fkin.<class>` with `message`.
pub(crate) fn err(py: Python<'_>, class: &str, message: impl Into<String>) -> PyErr {
    make(py, class, (message.into(),))
}

/// A file exception (`fkin.UrdfError`, …) with its position.
pub(crate) fn file_err(
    py: Python<'_>,
    class: &str,
    message: impl Into<String>,
    path: &str,
    line: Option<usize>,
    column: Option<usize>,
) -> PyErr {
    make(py, class, (message.into(), path.to_string(), line, column))
}

fn make<'py, A>(py: Python<'py>, class: &str, args: A) -> PyErr
where
    A: pyo3::call::PyCallArgs<'py>,
{
    let built = py
        .import("fkin._errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.call1(args));
    match built {
        Ok(value) => PyErr::from_value(value),
        Err(e) => e,
    }
}

/// A forward-kinematics error; `at` names the configuration in a batch
/// (`"configuration 5: "`), empty for one configuration.
pub(crate) fn fk_err(py: Python<'_>, e: &FkError, at: &str) -> PyErr {
    let class = match e {
        FkError::ConfigurationLength { .. } => "ShapeError",
        FkError::NonFinite { .. } | FkError::NonFiniteResult { .. } => "NonFiniteError",
        FkError::UnknownFrame { .. } | FkError::UnknownJoint { .. } => "UnknownNameError",
        FkError::ZeroQuaternion(_) => "ConfigurationError",
        _ => "Error",
    };
    err(py, class, format!("{at}{e}"))
}

/// A Jacobian error (only forward-kinematics failures are expected here).
pub(crate) fn jacobian_err(py: Python<'_>, e: &fkin::jacobian::JacobianError, at: &str) -> PyErr {
    match e {
        fkin::jacobian::JacobianError::Fk(fk) => fk_err(py, fk, at),
        fkin::jacobian::JacobianError::NonFinite { .. } => {
            err(py, "NonFiniteError", format!("{at}{e}"))
        }
        other => err(py, "Error", other.to_string()),
    }
}

/// A model that could not be compiled.
pub(crate) fn model_err(py: Python<'_>, e: &fkin::ModelError) -> PyErr {
    err(py, "ModelError", e.to_string())
}

/// `OSError(errno, strerror, filename)` for an I/O error with an OS code,
/// as Python's own `open()` raises it: the subclass (FileNotFoundError,
/// PermissionError, …), `.errno` and `.filename` follow, and the message
/// says the errno once. `None` for an error without a code.
pub(crate) fn os_error(e: &std::io::Error, path: &std::path::Path) -> Option<PyErr> {
    let code = e.raw_os_error()?;
    let text = e.to_string();
    let strerror = text
        .strip_suffix(&format!(" (os error {code})"))
        .unwrap_or(&text)
        .to_string();
    Some(pyo3::exceptions::PyOSError::new_err((
        code,
        strerror,
        path.display().to_string(),
    )))
}
