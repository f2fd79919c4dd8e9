//! Conversion of Python inputs to `f64` slices and of results to new numpy
//! arrays.
//!
//! The rule for inputs: a float64 numpy array of the right shape is read in
//! place (any memory order); anything else goes through `numpy.asarray` and
//! must then have a real numeric dtype (float, integer or bool, converted to
//! float64); object, string and complex dtypes, and wrong shapes, raise
//! `ValueError` naming the argument. Non-finite values are the library's to
//! refuse (it names the entry).

use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyAnyMethods;

use crate::errors::value_error;

/// A float64 array read from a Python argument: its shape and its values in
/// row-major (C) order.
pub struct Input {
    /// Shape.
    pub shape: Vec<usize>,
    /// Values, C order.
    pub data: Vec<f64>,
}

/// Converts any array-like to a float64 [`Input`] (a copy, C order).
pub fn input(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Input> {
    let py = obj.py();
    let arr = if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        a.clone()
    } else {
        let np = py.import("numpy")?;
        let a = np
            .call_method1("asarray", (obj,))
            .map_err(|e| value_error(format!("`{name}` is not an array of numbers: {e}")))?;
        let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "f" | "i" | "u" | "b") {
            let dtype = a.getattr("dtype")?.str()?.to_string();
            return Err(value_error(format!(
                "`{name}` must be an array of real numbers (float64), got dtype {dtype}"
            )));
        }
        let a = a.call_method1("astype", ("float64",))?;
        a.cast::<PyArrayDyn<f64>>()?.clone()
    };
    let ro = arr
        .try_readonly()
        .map_err(|e| value_error(format!("`{name}`: {e}")))?;
    let view = ro.as_array();
    let shape = view.shape().to_vec();
    let data = match view.as_slice() {
        Some(s) => s.to_vec(),
        None => view.iter().copied().collect(),
    };
    Ok(Input { shape, data })
}

/// Runs `f` on the values of a 1-D float64 argument of length `len`,
/// without a copy when it is a contiguous float64 array.
pub fn with_vec<R>(
    obj: &Bound<'_, PyAny>,
    name: &str,
    len: usize,
    f: impl FnOnce(&[f64]) -> PyResult<R>,
) -> PyResult<R> {
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        if a.len() != len {
            return Err(shape_error(name, &[len], &[a.len()]));
        }
        // SAFETY: the GIL is held, so no Python code runs while the values
        // are copied out; the copy is what the evaluation reads, so a
        // Python callback of the model that writes into the caller's array
        // cannot change them under it. (rust-numpy's borrow tracking would
        // cost more than the copy of a few values.)
        if let Ok(s) = unsafe { a.as_slice() } {
            if len <= SMALL {
                let mut buf = [0.0; SMALL];
                buf[..len].copy_from_slice(s);
                return f(&buf[..len]);
            }
            let v = s.to_vec();
            return f(&v);
        }
    }
    let inp = input(obj, name)?;
    if inp.shape.len() != 1 || inp.shape[0] != len {
        return Err(shape_error(name, &[len], &inp.shape));
    }
    f(&inp.data)
}

/// Vectors up to this length are copied to the stack.
const SMALL: usize = 64;

/// A copied 1-D float64 argument of length `len`.
pub fn vec(obj: &Bound<'_, PyAny>, name: &str, len: usize) -> PyResult<Vec<f64>> {
    with_vec(obj, name, len, |s| Ok(s.to_vec()))
}

/// A 1-D float64 argument of any length.
pub fn vec_any(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let inp = input(obj, name)?;
    if inp.shape.len() != 1 {
        return Err(value_error(format!(
            "`{name}` must be 1-D, got shape {:?}",
            inp.shape
        )));
    }
    Ok(inp.data)
}

/// A 2-D float64 argument of shape `(rows, cols)` (`rows` free when `None`);
/// returns the row count and the values in C order.
pub fn matrix(
    obj: &Bound<'_, PyAny>,
    name: &str,
    rows: Option<usize>,
    cols: usize,
) -> PyResult<(usize, Vec<f64>)> {
    let inp = input(obj, name)?;
    let ok = inp.shape.len() == 2 && inp.shape[1] == cols && rows.is_none_or(|r| r == inp.shape[0]);
    if !ok {
        let want = match rows {
            Some(r) => format!("({r}, {cols})"),
            None => format!("(N, {cols})"),
        };
        return Err(value_error(format!(
            "`{name}` must have shape {want}, got {:?}",
            inp.shape
        )));
    }
    Ok((inp.shape[0], inp.data))
}

/// A 3-vector argument.
pub fn vec3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<nalgebra::Vector3<f64>> {
    let v = vec(obj, name, 3)?;
    Ok(nalgebra::Vector3::new(v[0], v[1], v[2]))
}

fn shape_error(name: &str, want: &[usize], got: &[usize]) -> PyErr {
    value_error(format!("`{name}` must have shape {want:?}, got {got:?}"))
}

/// A new 1-D numpy array of `n` entries written by `f`.
pub fn new_vec<'py>(
    py: Python<'py>,
    n: usize,
    f: impl FnOnce(&mut [f64]) -> PyResult<()>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let out = PyArray1::<f64>::zeros(py, n, false);
    // SAFETY: the array was just created and is contiguous; no other
    // reference to it exists until it is returned.
    let s = unsafe { out.as_slice_mut() }.map_err(|e| value_error(e.to_string()))?;
    f(s)?;
    Ok(out)
}

/// A new `(rows, cols)` numpy array from C-order values.
pub fn new_matrix(
    py: Python<'_>,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let a = numpy::ndarray::Array2::from_shape_vec((rows, cols), data)
        .map_err(|e| value_error(e.to_string()))?;
    Ok(numpy::IntoPyArray::into_pyarray(a, py))
}
