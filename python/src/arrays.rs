//! Conversion of Python inputs to `f64` slices and of results to new numpy
//! arrays.
//!
//! The rule for inputs: a float64 numpy array of the right shape is read in
//! place (any memory order); anything else goes through `numpy.asarray` and
//! must then have a real numeric dtype (float, integer or bool, converted to
//! float64); object, string and complex dtypes, and wrong shapes, raise
//! `ValueError` naming the argument. Non-finite values are the library's to
//! refuse (it names the entry).

use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods};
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
    // SAFETY: `fast_slice` reads the array's header only after checking
    // it is a numpy array; the GIL is held, so no Python code runs while the
    // values are copied out; the copy is what the evaluation reads, so a
    // Python callback of the model that writes into the caller's array
    // cannot change them under it.
    if let Some(s) = unsafe { fast_slice(obj) } {
        if s.len() != len {
            return Err(shape_error(name, &[len], &[s.len()]));
        }
        if len <= SMALL {
            let mut buf = [0.0; SMALL];
            buf[..len].copy_from_slice(s);
            return f(&buf[..len]);
        }
        let v = s.to_vec();
        return f(&v);
    }
    let inp = input(obj, name)?;
    if inp.shape.len() != 1 || inp.shape[0] != len {
        return Err(shape_error(name, &[len], &inp.shape));
    }
    f(&inp.data)
}

/// The values of a 1-D, aligned, C-contiguous, native-endian float64 numpy
/// array, read from its header (rust-numpy's checked path compares dtypes
/// and tracks borrows, which costs more than the evaluation of a small
/// model's kinematics); `None` for anything else.
///
/// # Safety
/// The GIL must be held and the slice used before any Python code runs.
unsafe fn fast_slice<'a>(obj: &'a Bound<'_, PyAny>) -> Option<&'a [f64]> {
    use numpy::npyffi::{
        self, NPY_ARRAY_ALIGNED, NPY_ARRAY_C_CONTIGUOUS, NPY_TYPES, PyArrayObject,
    };
    let ptr = obj.as_ptr();
    unsafe {
        if npyffi::array::PyArray_Check(obj.py(), ptr) == 0 {
            return None;
        }
        let arr = &(*(ptr as *mut PyArrayObject)).fields;
        let descr = &(*arr.descr).fields;
        let flags = NPY_ARRAY_ALIGNED | NPY_ARRAY_C_CONTIGUOUS;
        if arr.nd != 1
            || descr.type_num != NPY_TYPES::NPY_DOUBLE as std::os::raw::c_int
            || descr.byteorder == b'>' as std::os::raw::c_char
            || arr.flags & flags != flags
        {
            return None;
        }
        let n = *arr.dimensions as usize;
        if n == 0 {
            return Some(&[]);
        }
        Some(std::slice::from_raw_parts(arr.data as *const f64, n))
    }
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
