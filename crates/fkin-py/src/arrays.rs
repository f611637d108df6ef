//! numpy in and out: float64 C-contiguous arrays are read in place, any
//! other array-like of real numbers (floats, integers) is converted once by
//! `numpy.require(x, "float64", "CA")`; complex, boolean, string and object arrays
//! are a `TypeError`.

use numpy::{
    PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use crate::errors::err;

/// `obj` as a read-only float64 C-contiguous array, without a copy when it is one.
pub(crate) fn read_f64<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let py = obj.py();
    // A masked array is an ndarray whose mask every read below would
    // ignore: masked entries would be computed as the values under them.
    if obj.get_type().name().is_ok_and(|n| n == "MaskedArray") {
        let numpy = py.import("numpy")?;
        let masked: bool = numpy
            .getattr("ma")?
            .call_method1("getmaskarray", (obj,))?
            .call_method0("any")?
            .extract()?;
        if masked {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "{what}: a masked array with masked entries; their values would be used as if \
                 unmasked: pass {what}.filled(VALUE), or the rows to keep"
            )));
        }
        let data = obj.getattr("data")?;
        return read_f64(&data, what);
    }
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        // In place only when aligned (a view at an odd byte offset is copied).
        if a.is_c_contiguous() && (a.data() as usize).is_multiple_of(std::mem::align_of::<f64>()) {
            return a
                .try_readonly()
                .map_err(|e| err(py, "ShapeError", format!("{what}: {e}")));
        }
    }
    let numpy = py.import("numpy")?;
    let not_numbers = |e: PyErr| {
        // A copy that cannot be allocated (a broadcast view of 10⁹ rows) is
        // a MemoryError, as every allocation is.
        if e.is_instance_of::<pyo3::exceptions::PyMemoryError>(py) {
            return pyo3::exceptions::PyMemoryError::new_err(format!(
                "{what}: cannot be copied to a float64 C-contiguous array ({})",
                e.value(py)
            ));
        }
        // Rows of different lengths are a shape, as every other shape
        // problem is (numpy says "inhomogeneous shape").
        if e.is_instance_of::<pyo3::exceptions::PyValueError>(py)
            && e.value(py).to_string().contains("inhomogeneous")
        {
            return err(
                py,
                "ShapeError",
                format!(
                    "{what}: its rows have different lengths, so it is no array ({})",
                    e.value(py)
                ),
            );
        }
        pyo3::exceptions::PyTypeError::new_err(format!(
            "{what}: cannot be read as an array of numbers ({})",
            e.value(py)
        ))
    };
    // Real numbers only: numpy would take the real part of complex values
    // (with a warning), parse strings and read booleans as 0 and 1.
    let array = numpy.call_method1("asarray", (obj,)).map_err(not_numbers)?;
    let dtype = array.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    let why = match kind.as_str() {
        "f" | "i" | "u" => None,
        "c" => Some("holds complex numbers; joint values and poses are real (pass .real if the imaginary parts are zero)"),
        "b" => Some("holds booleans, not numbers"),
        "U" | "S" => Some("holds strings, not numbers; convert them first, e.g. numpy.asarray(x, dtype=float)"),
        "O" => Some("holds Python objects (mixed or non-numeric entries, or integers too large for int64); pass numbers, e.g. numpy.asarray(x, dtype=float)"),
        _ => Some("does not hold numbers"),
    };
    if let Some(why) = why {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{what}: {why} (dtype {})",
            dtype.str()?
        )));
    }
    // C order and aligned (a view at an odd byte offset is copied too).
    let converted = numpy
        .call_method1("require", (array, "float64", "CA"))
        .map_err(not_numbers)?;
    let a = converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|e| pyo3::exceptions::PyTypeError::new_err(format!("{what}: {e}")))?;
    a.try_readonly()
        .map_err(|e| err(py, "ShapeError", format!("{what}: {e}")))
}

/// The first value that is not finite (NaN, ±inf) among `inputs`, each
/// `(name, values, values per row)`: its input's name, row and value.
pub(crate) fn first_non_finite<'a>(
    inputs: &[(&'a str, &[f64], usize)],
) -> Option<(&'a str, usize, f64)> {
    inputs.iter().find_map(|&(what, values, per)| {
        let at = values.iter().position(|v| !v.is_finite())?;
        Some((what, at / per.max(1), values[at]))
    })
}

/// The caller's `out=` array: of element type `T`, C-contiguous,
/// writeable, of exactly `shape`.
pub(crate) fn out_array<'py, T: numpy::Element>(
    out: &Bound<'py, PyAny>,
    shape: &[usize],
    input: &[f64],
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    let py = out.py();
    let a = out.cast::<PyArrayDyn<T>>().map_err(|_| {
        err(
            py,
            "ShapeError",
            format!(
                "out= must be a numpy {} array of shape {shape:?}",
                numpy::dtype::<T>(py)
            ),
        )
    })?;
    if a.shape() != shape {
        return Err(err(
            py,
            "ShapeError",
            format!("out= has shape {:?}, expected {shape:?}", a.shape()),
        ));
    }
    if !a.is_c_contiguous() {
        return Err(err(py, "ShapeError", "out= must be C-contiguous"));
    }
    // numpy's borrow checks see an overlap only through a common base
    // object; two views of one buffer made apart (`frombuffer` twice) are
    // caught here, by their addresses.
    let (o0, i0) = (a.data() as usize, input.as_ptr() as usize);
    let (o1, i1) = (
        o0 + a.len() * std::mem::size_of::<T>(),
        i0 + std::mem::size_of_val(input),
    );
    if !input.is_empty() && a.len() > 0 && o0 < i1 && i0 < o1 {
        return Err(err(
            py,
            "ShapeError",
            "out= shares memory with q: the results would overwrite the configurations being \
             read; give out= an array of its own",
        ));
    }
    a.try_readwrite().map_err(|e| {
        let why = if !matches!(e, numpy::BorrowError::NotWriteable) {
            // numpy's borrow checking: another call holds the array.
            "it is in use by another call (another thread writing it, or an input of this call); \
             give each call an array of its own"
        } else {
            "it is read-only; pass a writeable array"
        };
        err(
            py,
            "ShapeError",
            format!("out= cannot be written ({e}): {why}"),
        )
    })
}

/// A new zero-filled float64 array of `shape` (C order).
pub(crate) fn new_f64<'py>(py: Python<'py>, shape: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    numpy::PyArray::zeros(py, numpy::IxDyn(shape), false)
}

/// A Python number as a real value: a bool (Python's or numpy's) or a
/// complex number is a `TypeError` naming `what`, as the arrays refuse
/// them (float() would read True as 1, and numpy's complex as its real part).
pub(crate) fn real_number(v: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let kind = v
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    let why = if v.is_instance_of::<pyo3::types::PyBool>() || kind == "bool" || kind == "bool_" {
        Some("is a boolean, not a number")
    } else if v.is_instance_of::<pyo3::types::PyComplex>() || kind.starts_with("complex") {
        Some("is a complex number; give a real one (.real if the imaginary part is zero)")
    } else {
        None
    };
    if let Some(why) = why {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{what} {why}"
        )));
    }
    v.extract::<f64>()
        .map_err(|_| pyo3::exceptions::PyTypeError::new_err(format!("{what} must be a number")))
}
