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
            // Uninitialized, not zeroed: only the `len` entries written are
            // read (zeroing the whole buffer cost more than the copy).
            let mut buf = [std::mem::MaybeUninit::<f64>::uninit(); SMALL];
            for (slot, &x) in buf.iter_mut().zip(s) {
                slot.write(x);
            }
            // SAFETY: the first `len` entries were just written.
            let copy = unsafe { std::slice::from_raw_parts(buf.as_ptr().cast::<f64>(), len) };
            return f(copy);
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

/// The `out=` argument of a call returning a vector of `len` entries: a
/// 1-D, C-contiguous, aligned, writeable, native-endian float64 numpy array
/// of length `len`; `ValueError` naming `name` and what is wrong for
/// anything else (another type, dtype, shape, memory order, a read-only
/// array). The result is written into it only once the evaluation has
/// succeeded (an error leaves it unchanged), and the inputs were copied
/// before, so it may be one of them (`m.udot(q, u, out=u)`).
pub fn out_vec<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    len: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    use numpy::npyffi::{
        self, NPY_ARRAY_ALIGNED, NPY_ARRAY_C_CONTIGUOUS, NPY_ARRAY_WRITEABLE, NPY_TYPES,
        PyArrayObject,
    };
    let ptr = obj.as_ptr();
    // SAFETY: the header is read only after `PyArray_Check` says `obj` is a
    // numpy array; the GIL is held.
    let problem = unsafe {
        if npyffi::array::PyArray_Check(obj.py(), ptr) == 0 {
            Some(format!("a numpy array, got {}", obj.get_type().name()?))
        } else {
            let arr = &(*(ptr as *mut PyArrayObject)).fields;
            let descr = &(*arr.descr).fields;
            if descr.type_num != NPY_TYPES::NPY_DOUBLE as std::os::raw::c_int
                || descr.byteorder == b'>' as std::os::raw::c_char
            {
                Some("of dtype float64 (native byte order)".to_string())
            } else if arr.nd != 1 || *arr.dimensions as usize != len {
                let shape = std::slice::from_raw_parts(arr.dimensions, arr.nd as usize);
                Some(format!("of shape {:?}, got {shape:?}", [len]))
            } else if arr.flags & (NPY_ARRAY_ALIGNED | NPY_ARRAY_C_CONTIGUOUS)
                != (NPY_ARRAY_ALIGNED | NPY_ARRAY_C_CONTIGUOUS)
            {
                Some("contiguous and aligned".to_string())
            } else if arr.flags & NPY_ARRAY_WRITEABLE == 0 {
                Some("writeable".to_string())
            } else {
                None
            }
        }
    };
    match problem {
        // SAFETY: checked above: a 1-D float64 numpy array.
        None => Ok(unsafe { obj.cast_unchecked::<PyArray1<f64>>() }.clone()),
        Some(p) => Err(value_error(format!("`{name}` must be {p}"))),
    }
}

/// Runs `f` on a scratch buffer of `n` zeros and copies it into `out` (see
/// [`out_vec`]) once `f` has succeeded.
pub fn write_out<'py>(
    out: Bound<'py, PyArray1<f64>>,
    n: usize,
    f: impl FnOnce(&mut [f64]) -> PyResult<()>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let mut small = [0.0; SMALL];
    let mut large = Vec::new();
    let buf = if n <= SMALL {
        &mut small[..n]
    } else {
        large.resize(n, 0.0);
        &mut large[..]
    };
    f(buf)?;
    // SAFETY: `out_vec` checked it is contiguous and writeable, of length
    // `n`; the GIL is held and no Python code runs during the copy.
    unsafe { out.as_slice_mut() }
        .map_err(|e| value_error(e.to_string()))?
        .copy_from_slice(buf);
    Ok(out)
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
    // SAFETY: a new, uninitialized, C-contiguous array (numpy's
    // `PyArray_Zeros` goes through calloc and costs more than the fill
    // below); its entries are set to zero before anything reads them, and no
    // other reference to it exists until it is returned.
    let out = unsafe { PyArray1::<f64>::new(py, n, false) };
    let s = unsafe { out.as_slice_mut() }.map_err(|e| value_error(e.to_string()))?;
    s.fill(0.0);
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
