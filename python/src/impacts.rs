//! `kane.simulate_with_impacts`: the library's event-driven run with rigid
//! impacts at point contacts and impact joint limits, the GIL released.

use kane::contact::{
    ContactRegime, ImpactOptions, ImpactRun, ImpactTermination, SiteRef, simulate_with_impacts,
};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays;
use crate::contact::PyPointContact;
use crate::errors::{py_err, value_error};
use crate::model::{PyModel, check_time};
use crate::simulate;

/// The result of `simulate_with_impacts`: the states at the accepted steps
/// of every flight (at an impact, two rows with the same time: before and
/// after the jump), the impacts, and why the run ended.
#[pyclass(module = "kane._kane", name = "ImpactSolution", frozen)]
pub struct PyImpactSolution {
    /// Output times, s, shape (K,).
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// States y = (q, u), shape (K, nq + nu).
    #[pyo3(get)]
    y: Py<PyArray2<f64>>,
    /// Where the run ended, s.
    #[pyo3(get)]
    t_final: f64,
    /// The state there, shape (nq + nu,).
    #[pyo3(get)]
    y_final: Py<PyArray1<f64>>,
    /// Work counters summed over the flights.
    #[pyo3(get)]
    stats: Py<PyDict>,
    /// "completed" (t_end reached), "resting" (the triggering site came out
    /// of an impact, or arrived, slower than `rest_speed`: resting contact
    /// needs a contact force, not impacts) or "max_impacts".
    #[pyo3(get)]
    status: String,
    /// For "resting": the site at rest, as in `impacts[i]["trigger"]`.
    #[pyo3(get)]
    resting_site: Option<(String, usize)>,
    /// The impacts in time order, each a dict: `t` (s), `trigger` and
    /// `sites` (("contact", i) for `contacts[i]`, ("lower_limit", i) /
    /// ("upper_limit", i) for `model.impact_limits[i]`), per site arrays
    /// `normal_impulse` (S,; N s, or N m s at a revolute limit),
    /// `tangential_impulse` (S, 3; N s, world), `normal_velocity_before`,
    /// `normal_velocity_after` (S,; m/s or rad/s, negative approaching),
    /// `regime` (list of "inactive" | "sticking" | "sliding"), and
    /// `kinetic_energy_before`, `kinetic_energy_after` (J), `sweeps`.
    #[pyo3(get)]
    impacts: Py<PyList>,
}

#[pymethods]
impl PyImpactSolution {
    /// Impact times, s, shape (M,).
    #[getter]
    fn impact_times<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = self
            .impacts
            .bind(py)
            .iter()
            .map(|d| d.get_item("t")?.extract::<f64>())
            .collect::<PyResult<Vec<f64>>>()?;
        Ok(PyArray1::from_vec(py, v))
    }

    fn __repr__(&self) -> String {
        Python::attach(|py| {
            format!(
                "kane.ImpactSolution({} outputs, {} impacts, t_final={:?}, status={:?})",
                self.t.bind(py).len().unwrap_or(0),
                self.impacts.bind(py).len(),
                self.t_final,
                self.status
            )
        })
    }
}

fn site(s: SiteRef) -> (String, usize) {
    match s {
        SiteRef::Contact(i) => ("contact".into(), i),
        SiteRef::LowerLimit(i) => ("lower_limit".into(), i),
        SiteRef::UpperLimit(i) => ("upper_limit".into(), i),
    }
}

fn solution(py: Python<'_>, run: ImpactRun) -> PyResult<PyImpactSolution> {
    let impacts = PyList::empty(py);
    for imp in &run.impacts {
        let d = PyDict::new(py);
        let r = &imp.report;
        d.set_item("t", imp.t)?;
        d.set_item("trigger", site(imp.trigger))?;
        d.set_item(
            "sites",
            imp.sites.iter().map(|&s| site(s)).collect::<Vec<_>>(),
        )?;
        let col = |f: &dyn Fn(&kane::contact::SiteImpulse) -> f64| {
            PyArray1::from_vec(py, r.sites.iter().map(f).collect::<Vec<f64>>())
        };
        d.set_item("normal_impulse", col(&|s| s.normal_impulse))?;
        d.set_item("normal_velocity_before", col(&|s| s.normal_velocity_before))?;
        d.set_item("normal_velocity_after", col(&|s| s.normal_velocity_after))?;
        let tangential: Vec<f64> = r
            .sites
            .iter()
            .flat_map(|s| s.tangential_impulse.iter().copied().collect::<Vec<f64>>())
            .collect();
        d.set_item(
            "tangential_impulse",
            arrays::new_matrix(py, r.sites.len(), 3, tangential)?,
        )?;
        let regimes: Vec<&str> = r
            .sites
            .iter()
            .map(|s| match s.regime {
                ContactRegime::Inactive => "inactive",
                ContactRegime::Sticking => "sticking",
                ContactRegime::Sliding => "sliding",
            })
            .collect();
        d.set_item("regime", regimes)?;
        d.set_item("kinetic_energy_before", r.kinetic_energy_before)?;
        d.set_item("kinetic_energy_after", r.kinetic_energy_after)?;
        d.set_item("sweeps", r.sweeps)?;
        impacts.append(d)?;
    }
    let (status, resting_site) = match run.termination {
        ImpactTermination::Completed => ("completed", None),
        ImpactTermination::Resting { site: s, .. } => ("resting", Some(site(s))),
        ImpactTermination::MaxImpacts { .. } => ("max_impacts", None),
    };
    let k = run.t.len();
    Ok(PyImpactSolution {
        t: PyArray1::from_vec(py, run.t).unbind(),
        y: arrays::new_matrix(py, k, run.dim, run.y)?.unbind(),
        t_final: run.t_final,
        y_final: PyArray1::from_vec(py, run.y_final).unbind(),
        stats: simulate::solution_stats(py, &run.stats)?,
        status: status.to_string(),
        resting_site,
        impacts: impacts.unbind(),
    })
}

/// Integrates `model` from `y0` = (q, u) over `t_span` = (t0, t1) with
/// rigid impacts at the point contacts `contacts` (kane.PointContact) and
/// at the model's impact joint limits (`model.impact_limits`): each gap
/// crossing zero is located as an event on the dense output (Brent's
/// method, to `event_time_tolerance` s, 0: round-off), every site within
/// `gap_tolerance` (m, or rad / m) joins the impact, the speeds jump by
/// Kane's generalized impulse equations `M Δu = Σ Jᵀ P` with restitution
/// and Coulomb friction, and the integration restarts. The run stops with
/// status "resting" when the triggering site leaves (or arrives) slower
/// than `rest_speed` (m/s or rad/s; the documented rule against Zeno
/// chattering), "max_impacts" after `max_impacts` impacts. Methods "rk45",
/// "dop853", "radau" (dense output needed: not "rk4"); `max_steps` per
/// flight. Compliant contact and spring-damper limits in the model act as
/// forces during the flights. The GIL is released.
/// Errors: `kane.ImpactError` (spring-damper limit given as an impact
/// site, no Coulomb solution, bad options), `kane.OdeError`,
/// `kane.EvalError`, `ValueError` (shapes, unknown body names, options).
#[pyfunction(name = "simulate_with_impacts")]
#[pyo3(signature = (model, y0, t_span, contacts = None, method = "rk45", rtol = 1e-8,
    atol = 1e-10, rest_speed = 1e-3, max_impacts = 10_000, gap_tolerance = 1e-8,
    event_time_tolerance = 0.0, max_steps = 100_000))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_with_impacts_py(
    py: Python<'_>,
    model: &PyModel,
    y0: &Bound<'_, PyAny>,
    t_span: (f64, f64),
    contacts: Option<&Bound<'_, PyAny>>,
    method: &str,
    rtol: f64,
    atol: f64,
    rest_speed: f64,
    max_impacts: usize,
    gap_tolerance: f64,
    event_time_tolerance: f64,
    max_steps: usize,
) -> PyResult<PyImpactSolution> {
    let m = model.model.clone();
    let y0 = arrays::vec(y0, "y0", m.nq() + m.nu())?;
    let (t0, t1) = t_span;
    check_time(t0, "t_span[0]")?;
    check_time(t1, "t_span[1]")?;
    if method == "rk4" {
        return Err(value_error(
            "`method` = \"rk4\": impacts are located on the dense output; use \
             \"rk45\", \"dop853\" or \"radau\"",
        ));
    }
    let method = simulate::method(method, rtol, atol, None)?;
    let mut sites = Vec::new();
    if let Some(c) = contacts.filter(|o| !o.is_none()) {
        for (i, item) in c.try_iter()?.enumerate() {
            let item = item?;
            let p = item
                .cast::<PyPointContact>()
                .map_err(|_| value_error(format!("`contacts[{i}]` must be a kane.PointContact")))?;
            sites.push(p.get().resolve(&m)?);
        }
    }
    let options = ImpactOptions {
        rest_speed,
        max_impacts,
        gap_tolerance,
        event_time_tolerance,
        max_steps,
    };
    let limits = model.impact_limits.clone();
    let run = py
        .detach(|| {
            let mut stepper = simulate::stepper(method, y0.len())?;
            simulate_with_impacts(&m, &sites, &limits, &mut *stepper, t0, &y0, t1, &options)
        })
        .map_err(py_err)?;
    solution(py, run)
}
