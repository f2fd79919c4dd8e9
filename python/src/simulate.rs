//! `kane.simulate` and `kane.simulate_batch`: integration of a model's
//! equations of motion with the library's steppers, the GIL released.

use kane::ode::{
    Dop853, Dop853Options, Integrator, JacobianRefresh, NewtonConvergence, Output, PiController,
    PostStep, Radau5, Radau5Options, Rk4, Rk4Step, Rk45, Rk45Options, Solution, StepOptions,
    Stepper, Termination, Tolerances,
};
use kane::system::MultibodySystem;
use kane::{JacobianMethod, Model};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::arrays;
use crate::batch::{self, FirstError};
use crate::errors::{py_err, value_error};
use crate::model::PyModel;

/// A stepper and its settings.
#[derive(Clone, Copy)]
pub enum Method {
    /// Dormand–Prince 5(4) with SciPy's RK45 step control.
    Rk45 { rtol: f64, atol: f64 },
    /// Dormand–Prince 8(5,3) with SciPy's DOP853 settings.
    Dop853 { rtol: f64, atol: f64 },
    /// Radau IIA of order 5 (implicit, stiff systems).
    Radau { rtol: f64, atol: f64 },
    /// Classical RK4 with at most step `dt`.
    Rk4 { dt: f64 },
}

/// The method named `name` with its tolerances or step.
pub fn method(name: &str, rtol: f64, atol: f64, dt: Option<f64>) -> PyResult<Method> {
    Ok(match name {
        "rk45" => Method::Rk45 { rtol, atol },
        "dop853" => Method::Dop853 { rtol, atol },
        "radau" => Method::Radau { rtol, atol },
        "rk4" => Method::Rk4 {
            dt: dt.ok_or_else(|| value_error("method \"rk4\" needs a step `dt` (s)"))?,
        },
        other => {
            return Err(value_error(format!(
                "`method` = {other:?}: expected \"rk45\", \"dop853\", \"radau\" or \"rk4\""
            )));
        }
    })
}

/// The Jacobian named `name` ("finite_difference" or "exact").
pub fn jacobian(name: &str) -> PyResult<JacobianMethod> {
    match name {
        "finite_difference" => Ok(JacobianMethod::FiniteDifference),
        "exact" => Ok(JacobianMethod::Exact),
        other => Err(value_error(format!(
            "`jacobian` = {other:?}: expected \"finite_difference\" or \"exact\""
        ))),
    }
}

/// Radau's Newton convergence test named `name` ("scipy" or
/// "hairer_wanner").
pub fn newton(name: &str) -> PyResult<NewtonConvergence> {
    match name {
        "scipy" => Ok(NewtonConvergence::Scipy),
        "hairer_wanner" => Ok(NewtonConvergence::HairerWanner),
        other => Err(value_error(format!(
            "`newton` = {other:?}: expected \"scipy\" or \"hairer_wanner\""
        ))),
    }
}

/// The stepper of `method` for a state of dimension `dim`, with SciPy's
/// rules for Radau.
pub fn stepper(method: Method, dim: usize) -> Result<Box<dyn Stepper + Send>, kane::Error> {
    stepper_for(
        method,
        dim,
        JacobianMethod::FiniteDifference,
        NewtonConvergence::Scipy,
    )
}

/// The stepper of `method` for a state of dimension `dim`; Radau with the
/// exact Jacobian renews it after every step that needed a third Newton
/// iteration (`JacobianRefresh::WhenSlow { rate: 0.0 }`: it costs less
/// than that iteration), with differences by SciPy's rule; its Newton
/// iteration stops by `newton`.
pub fn stepper_for(
    method: Method,
    dim: usize,
    jacobian: JacobianMethod,
    newton: NewtonConvergence,
) -> Result<Box<dyn Stepper + Send>, kane::Error> {
    let tol = |rtol: f64, atol: f64| Tolerances {
        rtol,
        atol: atol.into(),
    };
    Ok(match method {
        Method::Rk45 { rtol, atol } => {
            let opts = Rk45Options {
                step: StepOptions {
                    tol: tol(rtol, atol),
                    ..Rk45Options::default().step
                },
                controller: PiController {
                    beta: 0.0,
                    ..PiController::default()
                },
                ..Rk45Options::default()
            };
            Box::new(Rk45::new(dim, opts)?)
        }
        Method::Dop853 { rtol, atol } => {
            Box::new(Dop853::new(dim, Dop853Options::scipy(tol(rtol, atol)))?)
        }
        Method::Radau { rtol, atol } => {
            let refresh = match jacobian {
                JacobianMethod::Exact => JacobianRefresh::WhenSlow { rate: 0.0 },
                _ => JacobianRefresh::default(),
            };
            let opts = Radau5Options {
                step: StepOptions {
                    tol: tol(rtol, atol),
                    ..Radau5Options::default().step
                },
                jacobian_refresh: refresh,
                newton_convergence: newton,
            };
            Box::new(Radau5::new(dim, opts)?)
        }
        Method::Rk4 { dt } => Box::new(Rk4::new(dim, Rk4Step::Size(dt))?),
    })
}

/// Integrates `model` from `y0` over `(t0, t1)`, renormalizing the
/// quaternions after every step (as the space robot does); output at
/// `t_eval` or at every accepted step; Radau's Jacobian by `jacobian`,
/// its Newton test by `newton`.
#[allow(clippy::too_many_arguments)]
pub fn run(
    model: &Model,
    y0: &[f64],
    t0: f64,
    t1: f64,
    t_eval: Option<&[f64]>,
    method: Method,
    jacobian: JacobianMethod,
    newton: NewtonConvergence,
    max_steps: usize,
) -> Result<Solution, kane::Error> {
    let mut system = MultibodySystem::new(model).with_jacobian(jacobian);
    let nq = model.nq();
    let output = match t_eval {
        Some(t) => Output::Times(t.to_vec()),
        None => Output::Steps,
    };
    let mut integrator = Integrator::new()
        .output(output)
        .max_steps(max_steps)
        .post_step(|_, y: &mut [f64]| {
            model.normalize_quaternions(&mut y[..nq])?;
            Ok(PostStep::Projected)
        });
    let mut stepper = stepper_for(method, y0.len(), jacobian, newton)?;
    let sol = integrator.run(&mut system, &mut *stepper, t0, y0, t1)?;
    Ok(sol)
}

/// The result of `simulate`: output times `t` (K,), states `y` (K, nq+nu),
/// the final time and state, the integrator's statistics and why it ended.
#[pyclass(module = "kane._kane", name = "Solution", frozen)]
pub struct PySolution {
    /// Output times, s, shape (K,).
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// States y = (q, u) at the output times, shape (K, nq + nu).
    #[pyo3(get)]
    y: Py<PyArray2<f64>>,
    /// Where the integration ended, s.
    #[pyo3(get)]
    t_final: f64,
    /// The state there, shape (nq + nu,).
    #[pyo3(get)]
    y_final: Py<PyArray1<f64>>,
    /// Work counters: accepted_steps, rejected_steps, rhs_evaluations,
    /// jacobian_evaluations, lu_decompositions.
    #[pyo3(get)]
    stats: Py<PyDict>,
    /// "completed" (or "stopped").
    #[pyo3(get)]
    status: String,
}

#[pymethods]
impl PySolution {
    fn __repr__(&self) -> String {
        Python::attach(|py| {
            format!(
                "kane.Solution({} outputs, t_final={:?}, status={:?})",
                self.t.bind(py).len().unwrap_or(0),
                self.t_final,
                self.status
            )
        })
    }
}

pub fn solution_stats(py: Python<'_>, stats: &kane::ode::Stats) -> PyResult<Py<PyDict>> {
    let d = PyDict::new(py);
    d.set_item("accepted_steps", stats.accepted_steps)?;
    d.set_item("rejected_steps", stats.rejected_steps)?;
    d.set_item("rhs_evaluations", stats.rhs_evaluations)?;
    d.set_item("jacobian_evaluations", stats.jacobian_evaluations)?;
    d.set_item("lu_decompositions", stats.lu_decompositions)?;
    Ok(d.unbind())
}

fn solution(py: Python<'_>, sol: Solution) -> PyResult<PySolution> {
    let stats = solution_stats(py, &sol.stats)?;
    let k = sol.t.len();
    let status = match sol.termination {
        Termination::Completed => "completed",
        Termination::Event { .. } => "event",
        _ => "stopped",
    };
    Ok(PySolution {
        t: PyArray1::from_vec(py, sol.t).unbind(),
        y: arrays::new_matrix(py, k, sol.dim, sol.y)?.unbind(),
        t_final: sol.t_final,
        y_final: PyArray1::from_vec(py, sol.y_final).unbind(),
        stats,
        status: status.to_string(),
    })
}

/// The arguments shared by the simulate functions.
pub struct Args {
    pub t0: f64,
    pub t1: f64,
    pub t_eval: Option<Vec<f64>>,
    pub method: Method,
    pub jacobian: JacobianMethod,
    pub newton: NewtonConvergence,
}

/// Reads the arguments shared by the simulate functions.
#[allow(clippy::too_many_arguments)]
pub fn args(
    t_span: (f64, f64),
    t_eval: Option<&Bound<'_, PyAny>>,
    method: &str,
    rtol: f64,
    atol: f64,
    dt: Option<f64>,
    jacobian: &str,
    newton: &str,
) -> PyResult<Args> {
    let (t0, t1) = t_span;
    let t_eval = match t_eval {
        Some(t) if !t.is_none() => Some(arrays::vec_any(t, "t_eval")?),
        _ => None,
    };
    Ok(Args {
        t0,
        t1,
        t_eval,
        method: self::method(method, rtol, atol, dt)?,
        jacobian: self::jacobian(jacobian)?,
        newton: self::newton(newton)?,
    })
}

/// Integrates `model` from state `y0` = (q, u) over `t_span` = (t0, t1)
/// with `method` "rk45" (Dormand–Prince 5(4), SciPy's RK45 control),
/// "dop853", "radau" (implicit, stiff) or "rk4" (fixed step `dt`), at
/// tolerances `rtol`, `atol`. Output at the times `t_eval` (from the dense
/// output; they do not change the steps) or, if None, after every step.
/// `jacobian`: Radau's Jacobian, "finite_difference" (one evaluation of
/// the equations per state component, and one more per column whose
/// difference is mostly round-off; kept while the Newton iteration
/// converges fast: SciPy's rule) or "exact" (the model's analytical
/// derivatives, renewed after every step that needed a third Newton
/// iteration; a force element without derivatives, a Python force for
/// one, fails the run with `kane.EvalError` naming it); the explicit
/// methods use no Jacobian and ignore it. `newton`: when Radau's Newton
/// iteration stops, "scipy" (SciPy's test: at least two iterations per
/// step) or "hairer_wanner" (Hairer and Wanner's RADAU5: after one where
/// the last measured contraction allows; cheaper on stiff, damped models,
/// most with `jacobian="exact"`, but less accurate at tight tolerances
/// where errors grow along the solution, as on an orbit); the explicit
/// methods ignore it (a bad name is refused with any method).
/// Quaternions are renormalized after every step. The GIL is released.
/// Errors: `kane.OdeError` (tolerances, step, output times), the model's
/// `kane.EvalError`, `ValueError` for shapes and options.
#[pyfunction]
#[pyo3(signature = (model, y0, t_span, t_eval = None, method = "rk45", rtol = 1e-8, atol = 1e-10, dt = None, max_steps = 10_000_000, jacobian = "finite_difference", newton = "scipy"))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    model: &PyModel,
    y0: &Bound<'_, PyAny>,
    t_span: (f64, f64),
    t_eval: Option<&Bound<'_, PyAny>>,
    method: &str,
    rtol: f64,
    atol: f64,
    dt: Option<f64>,
    max_steps: usize,
    jacobian: &str,
    newton: &str,
) -> PyResult<PySolution> {
    let m = model.model.clone();
    let y0 = arrays::vec(y0, "y0", m.nq() + m.nu())?;
    let a = args(t_span, t_eval, method, rtol, atol, dt, jacobian, newton)?;
    let sol = py
        .detach(|| {
            run(
                &m,
                &y0,
                a.t0,
                a.t1,
                a.t_eval.as_deref(),
                a.method,
                a.jacobian,
                a.newton,
                max_steps,
            )
        })
        .map_err(py_err)?;
    solution(py, sol)
}

/// `simulate` from each row of `Y0` (N, nq+nu), in parallel on `threads`
/// threads (None: all cores), the GIL released. Returns a list of N
/// Solutions, each equal to the serial `simulate` of its row.
#[pyfunction]
#[pyo3(signature = (model, Y0, t_span, t_eval = None, method = "rk45", rtol = 1e-8, atol = 1e-10, dt = None, max_steps = 10_000_000, threads = None, jacobian = "finite_difference", newton = "scipy"))]
#[allow(clippy::too_many_arguments, non_snake_case)]
pub fn simulate_batch(
    py: Python<'_>,
    model: &PyModel,
    Y0: &Bound<'_, PyAny>,
    t_span: (f64, f64),
    t_eval: Option<&Bound<'_, PyAny>>,
    method: &str,
    rtol: f64,
    atol: f64,
    dt: Option<f64>,
    max_steps: usize,
    threads: Option<usize>,
    jacobian: &str,
    newton: &str,
) -> PyResult<Vec<PySolution>> {
    let m = model.model.clone();
    let dim = m.nq() + m.nu();
    let (n, y0) = arrays::matrix(Y0, "Y0", None, dim)?;
    let a = args(t_span, t_eval, method, rtol, atol, dt, jacobian, newton)?;
    let pool = batch::pool(threads)?;
    let result = py.detach(|| {
        let errors = FirstError::new();
        let sols: Vec<Option<Solution>> = pool.install(|| {
            (0..n)
                .into_par_iter()
                .map(|i| {
                    let y = &y0[i * dim..(i + 1) * dim];
                    let t_eval = a.t_eval.as_deref();
                    match run(
                        &m, y, a.t0, a.t1, t_eval, a.method, a.jacobian, a.newton, max_steps,
                    ) {
                        Ok(s) => Some(s),
                        Err(e) => {
                            errors.record(i, e);
                            None
                        }
                    }
                })
                .collect()
        });
        match errors.take() {
            Some(e) => Err(e),
            None => Ok(sols.into_iter().flatten().collect::<Vec<_>>()),
        }
    });
    match result {
        Ok(sols) => sols.into_iter().map(|s| solution(py, s)).collect(),
        Err((row, e)) => {
            let err = py_err(e);
            let msg = format!("row {row}: {}", err.value(py));
            Err(batch::same_type(py, &err, msg))
        }
    }
}
