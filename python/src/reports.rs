//! The compliant contact's reports as numpy arrays (`Model.contacts`), for
//! plots: one row per contact, the library's `ContactReport` fields.

use kane::contact::{CompliantContact, ContactReport};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{new_matrix, with_vec};
use crate::errors::{py_err, value_error};
use crate::model::{PyModel, check_time};

/// The error of a contact query on a model without compliant contact.
pub fn no_contact() -> PyErr {
    value_error(
        "this model has no compliant contact (ModelBuilder.add_compliant_contact, \
         or load_urdf(..., contact=kane.CompliantContact(...)))",
    )
}

/// The geometry names of `contact`, in index order.
pub fn geometry_names(contact: Option<&CompliantContact>) -> Vec<String> {
    contact.map_or_else(Vec::new, |c| {
        c.geometries()
            .iter()
            .map(|g| g.name().to_string())
            .collect()
    })
}

/// `Model.contacts`: the contacts at (t, q, u), computed without touching
/// the element's buffers (so, safe beside batch evaluations).
pub fn contacts<'py>(
    model: &PyModel,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyDict>> {
    check_time(t, "t")?;
    let contact = model.contact.as_ref().ok_or_else(no_contact)?;
    let m = &model.model;
    let reports = with_vec(q, "q", m.nq(), |q| {
        with_vec(u, "u", m.nu(), |u| {
            model.with_ws(|ws| {
                let kin = m.kinematics(ws, t, q, u).map_err(py_err)?;
                contact.contacts(&kin).map_err(py_err)
            })
        })
    })?;
    to_dict(py, &reports)
}

/// The reports as a dict of arrays (see `Model.contacts`).
pub fn to_dict<'py>(py: Python<'py>, reports: &[ContactReport]) -> PyResult<Bound<'py, PyDict>> {
    let k = reports.len();
    let rows3 = |f: &dyn Fn(&ContactReport) -> nalgebra::Vector3<f64>| {
        let data: Vec<f64> = reports
            .iter()
            .flat_map(|r| {
                let v = f(r);
                [v.x, v.y, v.z]
            })
            .collect();
        new_matrix(py, k, 3, data)
    };
    let rows1 = |f: &dyn Fn(&ContactReport) -> f64| {
        PyArray1::from_vec(py, reports.iter().map(f).collect::<Vec<f64>>())
    };
    let index = |f: &dyn Fn(&ContactReport) -> usize| {
        PyArray1::from_vec(
            py,
            reports.iter().map(|r| f(r) as i64).collect::<Vec<i64>>(),
        )
    };
    let d = PyDict::new(py);
    d.set_item("point", rows3(&|r| r.point)?)?;
    d.set_item("normal", rows3(&|r| r.normal)?)?;
    d.set_item("force", rows3(&|r| r.force())?)?;
    d.set_item("friction_force", rows3(&|r| r.friction_force)?)?;
    d.set_item("slip_velocity", rows3(&|r| r.slip_velocity)?)?;
    d.set_item("normal_force", rows1(&|r| r.normal_force))?;
    d.set_item("penetration", rows1(&|r| r.penetration))?;
    d.set_item("penetration_rate", rows1(&|r| r.penetration_rate))?;
    d.set_item("geometry_a", index(&|r| r.geometry_a))?;
    d.set_item("geometry_b", index(&|r| r.geometry_b))?;
    Ok(d)
}
