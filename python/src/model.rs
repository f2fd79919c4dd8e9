//! `kane.Model`: a built model, evaluated from numpy arrays.

use std::sync::{Arc, Mutex};

use kane::{Model, Workspace};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PySlice, PyTuple};

use crate::arrays::{self, new_matrix, new_vec, with_vec};
use crate::batch;
use crate::callbacks::TauGuard;
use crate::errors::{py_err, value_error};
use crate::pickle::Description;

/// A built multibody model: evaluate its equations of motion from numpy
/// arrays. Immutable and thread-safe; pickles by its description.
#[pyclass(module = "kane._kane", name = "Model", frozen)]
pub struct PyModel {
    /// The library's model (shared with batch workers).
    pub model: Arc<Model>,
    /// The workspace of the serial calls (held only with the GIL).
    ws: Mutex<Workspace>,
    /// How to rebuild the model (pickling).
    pub description: Description,
    /// The compliant contact element, if the model has one (its reports).
    pub contact: Option<kane::contact::CompliantContact>,
    /// The impact joint limits, for `simulate_with_impacts`.
    pub impact_limits: Vec<kane::contact::JointLimit>,
}

impl PyModel {
    /// Wraps a built model.
    pub fn new(model: Model, description: Description) -> PyModel {
        let ws = Workspace::new(&model);
        PyModel {
            model: Arc::new(model),
            ws: Mutex::new(ws),
            description,
            contact: None,
            impact_limits: Vec::new(),
        }
    }

    /// The model with its compliant contact element and impact limits.
    pub fn with_contact(
        mut self,
        contact: Option<kane::contact::CompliantContact>,
        impact_limits: Vec<kane::contact::JointLimit>,
    ) -> PyModel {
        self.contact = contact;
        self.impact_limits = impact_limits;
        self
    }

    /// Runs `f` with the serial workspace (a fresh one if it is in use).
    pub(crate) fn with_ws<R>(&self, f: impl FnOnce(&mut Workspace) -> R) -> R {
        match self.ws.try_lock() {
            Ok(mut ws) => f(&mut ws),
            Err(_) => f(&mut Workspace::new(&self.model)),
        }
    }

    fn joint_id(&self, name: &str) -> PyResult<kane::BodyId> {
        self.model.joint_id(name).ok_or_else(|| {
            value_error(format!(
                "no joint named `{name}`; the joints are {:?}",
                self.joint_names()
            ))
        })
    }
}

/// Checks a time argument.
pub fn check_time(t: f64, name: &str) -> PyResult<()> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(value_error(format!("`{name}` = {t} must be finite")))
    }
}

/// Checks joint forces (the binding's own rule: finite).
pub fn check_tau(tau: &[f64], name: &str) -> PyResult<()> {
    match tau.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(value_error(format!(
            "`{name}` entry {i} = {} must be finite",
            tau[i]
        ))),
    }
}

/// Runs `f` with the optional `tau` argument read as nu values.
pub fn with_tau<R>(
    tau: Option<&Bound<'_, PyAny>>,
    nu: usize,
    f: impl FnOnce(Option<&[f64]>) -> PyResult<R>,
) -> PyResult<R> {
    match tau {
        None => f(None),
        Some(t) if t.is_none() => f(None),
        Some(t) => with_vec(t, "tau", nu, |tau| {
            check_tau(tau, "tau")?;
            f(Some(tau))
        }),
    }
}

#[pymethods]
impl PyModel {
    /// Number of generalized coordinates (length of q).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Number of generalized speeds (length of u).
    #[getter]
    fn nu(&self) -> usize {
        self.model.nu()
    }

    /// Number of bodies.
    #[getter]
    fn num_bodies(&self) -> usize {
        self.model.num_bodies()
    }

    /// Total mass of the bodies, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// The joint names, one per body, in body order (fixed URDF joints are
    /// merged into their parent's body and are not listed).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model
            .body_ids()
            .filter_map(|id| self.model.joint(id).ok().map(|j| j.name().to_string()))
            .collect()
    }

    /// The body names, in body order.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.model
            .body_ids()
            .filter_map(|id| self.model.body(id).ok().map(|b| b.name().to_string()))
            .collect()
    }

    /// The name of each generalized speed (its joint's name), length nu.
    #[getter]
    fn speed_names(&self) -> Vec<String> {
        (0..self.model.nu())
            .filter_map(|r| self.model.speed_name(r).ok().map(str::to_string))
            .collect()
    }

    /// The names of the prescribed joints, in the order of `drive_forces`.
    #[getter]
    fn prescribed_joint_names(&self) -> Vec<String> {
        self.model
            .body_ids()
            .filter_map(|id| self.model.joint(id).ok())
            .filter(|j| j.is_prescribed())
            .map(|j| j.name().to_string())
            .collect()
    }

    /// The slice of q holding joint `name`'s coordinates (empty for a
    /// prescribed joint). `ValueError` for an unknown name.
    fn q_slice<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PySlice>> {
        let r = self.model.q_range(self.joint_id(name)?).map_err(py_err)?;
        Ok(PySlice::new(py, r.start as isize, r.end as isize, 1))
    }

    /// The slice of u holding joint `name`'s speeds (empty for a prescribed
    /// joint). `ValueError` for an unknown name.
    fn u_slice<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PySlice>> {
        let r = self.model.u_range(self.joint_id(name)?).map_err(py_err)?;
        Ok(PySlice::new(py, r.start as isize, r.end as isize, 1))
    }

    /// The neutral configuration: zero coordinates, identity quaternions.
    fn neutral_q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.model.neutral_q())
    }

    /// q with every quaternion scaled to unit norm (a new array).
    /// `EvalError` for a zero quaternion.
    fn normalize_quaternions<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut q = arrays::vec(q, "q", self.model.nq())?;
        self.model.normalize_quaternions(&mut q).map_err(py_err)?;
        Ok(PyArray1::from_vec(py, q))
    }

    /// The generalized accelerations du/dt at (t, q, u) with joint forces
    /// `tau` (generalized forces, length nu, added to the applied forces;
    /// `None`: none). A new array of length nu, or, with `out` (a writeable,
    /// contiguous float64 array of length nu), the result written into
    /// `out` and `out` returned (no allocation; `out` is unchanged when the
    /// call raises, and may be one of the inputs).
    #[pyo3(signature = (q, u, t = 0.0, tau = None, out = None))]
    fn udot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        t: f64,
        tau: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        check_time(t, "t")?;
        let (nq, nu) = (self.model.nq(), self.model.nu());
        let out = match out {
            Some(o) if !o.is_none() => Some(arrays::out_vec(o, "out", nu)?),
            _ => None,
        };
        with_vec(q, "q", nq, |q| {
            with_vec(u, "u", nu, |u| {
                with_tau(tau, nu, |tau| {
                    let eval = |out: &mut [f64]| {
                        let _tau = TauGuard::new(tau);
                        self.with_ws(|ws| self.model.udot(ws, t, q, u, out))
                            .map_err(py_err)
                    };
                    match out {
                        None => new_vec(py, nu, eval),
                        Some(o) => arrays::write_out(o, nu, eval),
                    }
                })
            })
        })
    }

    /// The state derivative dy/dt = (dq/dt, du/dt) at (t, y), y = (q, u):
    /// the right-hand side for `scipy.integrate.solve_ivp(m.rhs, ...)`.
    #[pyo3(signature = (t, y, tau = None))]
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: &Bound<'py, PyAny>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        check_time(t, "t")?;
        let (nq, nu) = (self.model.nq(), self.model.nu());
        with_vec(y, "y", nq + nu, |y| {
            with_tau(tau, nu, |tau| {
                new_vec(py, nq + nu, |out| {
                    let _tau = TauGuard::new(tau);
                    let (q, u) = y.split_at(nq);
                    let (qd, ud) = out.split_at_mut(nq);
                    self.with_ws(|ws| self.model.state_derivative(ws, t, q, u, qd, ud))
                        .map_err(py_err)
                })
            })
        })
    }

    /// The kinematic differential equations dq/dt at (q, u) (quaternion
    /// rates ½ q ⊗ (0, ω)). A new array of length nq.
    fn qdot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (nq, nu) = (self.model.nq(), self.model.nu());
        with_vec(q, "q", nq, |q| {
            with_vec(u, "u", nu, |u| {
                new_vec(py, nq, |out| self.model.qdot(q, u, out).map_err(py_err))
            })
        })
    }

    /// The mass matrix M(q, t), shape (nu, nu), symmetric positive definite.
    #[pyo3(signature = (q, t = 0.0))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        t: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        check_time(t, "t")?;
        let nu = self.model.nu();
        let data = with_vec(q, "q", self.model.nq(), |q| {
            self.with_ws(|ws| {
                let m = self.model.mass_matrix(ws, t, q).map_err(py_err)?;
                let mut data = Vec::with_capacity(nu * nu);
                for i in 0..nu {
                    for j in 0..nu {
                        data.push(m[(i, j)]);
                    }
                }
                Ok(data)
            })
        })?;
        new_matrix(py, nu, nu, data)
    }

    /// Kinetic energy at (t, q, u), J.
    #[pyo3(signature = (q, u, t = 0.0))]
    fn kinetic_energy(&self, q: &Bound<'_, PyAny>, u: &Bound<'_, PyAny>, t: f64) -> PyResult<f64> {
        check_time(t, "t")?;
        let (nq, nu) = (self.model.nq(), self.model.nu());
        with_vec(q, "q", nq, |q| {
            with_vec(u, "u", nu, |u| {
                self.with_ws(|ws| {
                    let kin = self.model.kinematics(ws, t, q, u).map_err(py_err)?;
                    Ok(kin.kinetic_energy())
                })
            })
        })
    }

    /// The force or torque each prescribed joint's drive applies at
    /// (t, q, u) with joint forces `tau` (N m or N), in the order of
    /// `prescribed_joint_names`.
    #[pyo3(signature = (q, u, t = 0.0, tau = None))]
    fn drive_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        t: f64,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        check_time(t, "t")?;
        let (nq, nu) = (self.model.nq(), self.model.nu());
        let v = with_vec(q, "q", nq, |q| {
            with_vec(u, "u", nu, |u| {
                with_tau(tau, nu, |tau| {
                    let _tau = TauGuard::new(tau);
                    self.with_ws(|ws| {
                        let d = self.model.dynamics(ws, t, q, u).map_err(py_err)?;
                        Ok(d.drive_forces()
                            .iter()
                            .map(|f| f.force)
                            .collect::<Vec<f64>>())
                    })
                })
            })
        })?;
        Ok(PyArray1::from_vec(py, v))
    }

    /// du/dt for N states at once: Q (N, nq), U (N, nu), T (N,) or None
    /// (t = 0), TAU (N, nu) or None. Runs in parallel on `threads` threads
    /// (None: all cores) with the GIL released; row i equals
    /// `udot(Q[i], U[i], T[i], TAU[i])` bit for bit. Returns (N, nu).
    #[pyo3(signature = (Q, U, T = None, TAU = None, threads = None))]
    #[allow(non_snake_case)]
    fn udot_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
        U: &Bound<'py, PyAny>,
        T: Option<&Bound<'py, PyAny>>,
        TAU: Option<&Bound<'py, PyAny>>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (nq, nu) = (self.model.nq(), self.model.nu());
        let (n, q) = arrays::matrix(Q, "Q", None, nq)?;
        let (_, u) = arrays::matrix(U, "U", Some(n), nu)?;
        let t = match T {
            Some(t) if !t.is_none() => {
                let t = arrays::vec(t, "T", n)?;
                if let Some(i) = t.iter().position(|x| !x.is_finite()) {
                    return Err(value_error(format!(
                        "`T` entry {i} = {} must be finite",
                        t[i]
                    )));
                }
                Some(t)
            }
            _ => None,
        };
        let tau = match TAU {
            Some(x) if !x.is_none() => {
                let (_, tau) = arrays::matrix(x, "TAU", Some(n), nu)?;
                check_tau(&tau, "TAU")?;
                Some(tau)
            }
            _ => None,
        };
        let pool = batch::pool(threads)?;
        let model = self.model.clone();
        let out = py
            .detach(|| batch::udot_rows(&model, &pool, n, &q, &u, t.as_deref(), tau.as_deref()))
            .map_err(|(row, e)| {
                let err = py_err(e);
                let msg = format!("row {row}: {}", err.value(py));
                batch::same_type(py, &err, msg)
            })?;
        new_matrix(py, n, nu, out)
    }

    /// The time of the Rust call behind `udot` (the workspace call on
    /// slices, no Python), ns per call: the best of `repeats` bursts of `n`
    /// calls (the burst least disturbed by other load), the reference for
    /// the binding's overhead in the benchmark.
    #[pyo3(signature = (q, u, tau = None, n = 1000, repeats = 100))]
    fn _rust_udot_ns(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        u: &Bound<'_, PyAny>,
        tau: Option<&Bound<'_, PyAny>>,
        n: usize,
        repeats: usize,
    ) -> PyResult<f64> {
        let (nq, nu) = (self.model.nq(), self.model.nu());
        let q = arrays::vec(q, "q", nq)?;
        let u = arrays::vec(u, "u", nu)?;
        let tau = match tau {
            Some(t) if !t.is_none() => Some(arrays::vec(t, "tau", nu)?),
            _ => None,
        };
        let model = self.model.clone();
        py.detach(|| {
            let mut ws = Workspace::new(&model);
            let mut out = vec![0.0; nu];
            let _tau = TauGuard::new(tau.as_deref());
            model.udot(&mut ws, 0.0, &q, &u, &mut out)?;
            let mut best = f64::INFINITY;
            for _ in 0..repeats.max(1) {
                let start = std::time::Instant::now();
                for _ in 0..n {
                    model.udot(&mut ws, 0.0, std::hint::black_box(&q), &u, &mut out)?;
                    std::hint::black_box(&out);
                }
                best = best.min(start.elapsed().as_secs_f64() * 1e9 / n.max(1) as f64);
            }
            Ok(best)
        })
        .map_err(|e: kane::EvalError| py_err(e))
    }

    /// The binding's own steps of `udot`, without the evaluation, for the
    /// benchmark's account of the overhead: `stage` 0 parses the arguments
    /// only, 1 also reads q, u, tau and takes the workspace, 2 also
    /// allocates the result array (returned; its entries are zero).
    #[pyo3(signature = (q, u, t = 0.0, tau = None, out = None, stage = 0))]
    #[allow(clippy::too_many_arguments)]
    fn _udot_binding_probe<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        t: f64,
        tau: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
        stage: u8,
    ) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        let _ = out;
        if stage == 0 {
            return Ok(None);
        }
        check_time(t, "t")?;
        let (nq, nu) = (self.model.nq(), self.model.nu());
        with_vec(q, "q", nq, |q| {
            with_vec(u, "u", nu, |u| {
                with_tau(tau, nu, |tau| {
                    let _tau = TauGuard::new(tau);
                    self.with_ws(|ws| {
                        std::hint::black_box((ws, q, u));
                    });
                    if stage == 1 {
                        return Ok(None);
                    }
                    new_vec(py, nu, |_| Ok(())).map(Some)
                })
            })
        })
    }

    /// The time of the Rust calls behind a 1-thread `udot_batch`: one
    /// workspace, the rows of Q, U, TAU (N, nq), (N, nu), (N, nu) in order,
    /// no threads, no Python; ns per row, the best of `repeats` passes. The
    /// benchmark's reference for the batch's own cost per row.
    #[pyo3(signature = (Q, U, TAU = None, repeats = 3))]
    #[allow(non_snake_case)]
    fn _rust_udot_rows_ns(
        &self,
        py: Python<'_>,
        Q: &Bound<'_, PyAny>,
        U: &Bound<'_, PyAny>,
        TAU: Option<&Bound<'_, PyAny>>,
        repeats: usize,
    ) -> PyResult<f64> {
        let (nq, nu) = (self.model.nq(), self.model.nu());
        let (n, q) = arrays::matrix(Q, "Q", None, nq)?;
        let (_, u) = arrays::matrix(U, "U", Some(n), nu)?;
        let tau = match TAU {
            Some(x) if !x.is_none() => Some(arrays::matrix(x, "TAU", Some(n), nu)?.1),
            _ => None,
        };
        let model = self.model.clone();
        py.detach(|| {
            let mut ws = Workspace::new(&model);
            let mut out = vec![0.0; n * nu];
            let mut best = f64::INFINITY;
            for _ in 0..repeats.max(1) {
                let start = std::time::Instant::now();
                for (i, o) in out.chunks_mut(nu.max(1)).enumerate().take(n) {
                    let _tau = TauGuard::new(tau.as_ref().map(|x| &x[i * nu..(i + 1) * nu]));
                    let (qi, ui) = (&q[i * nq..(i + 1) * nq], &u[i * nu..(i + 1) * nu]);
                    model.udot(&mut ws, 0.0, qi, ui, &mut o[..nu])?;
                }
                std::hint::black_box(&out);
                best = best.min(start.elapsed().as_secs_f64() * 1e9 / n.max(1) as f64);
            }
            Ok(best)
        })
        .map_err(|e: kane::EvalError| py_err(e))
    }

    /// Pickling: the model is rebuilt from its description (URDF text and
    /// options, the builder's calls, or the built-in model's parameters).
    /// A model holding a Python callable refuses with `TypeError`.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        self.description.reduce(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "kane.Model({} bodies, nq={}, nu={}, {})",
            self.model.num_bodies(),
            self.model.nq(),
            self.model.nu(),
            self.description.summary()
        )
    }

    /// The compliant contacts at (t, q, u): a dict of new arrays, a row per
    /// contact: `point`, `normal` (B into A), `force` (on A; B gets its
    /// opposite), `friction_force`, `slip_velocity` (K, 3; world, SI);
    /// `normal_force`, `penetration`, `penetration_rate`, `geometry_a`,
    /// `geometry_b` (K,). `ValueError` without compliant contact.
    #[pyo3(signature = (q, u, t = 0.0))]
    fn contacts<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        t: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        crate::reports::contacts(self, py, q, u, t)
    }

    /// The compliant contact's geometry names, in index order (or empty).
    #[getter]
    fn contact_geometry_names(&self) -> Vec<String> {
        crate::reports::geometry_names(self.contact.as_ref())
    }

    /// Geometry index pairs of shapes without a contact test (box–box,
    /// box–capsule): they never touch.
    #[getter]
    fn unsupported_contact_pairs(&self) -> Vec<(usize, usize)> {
        self.contact
            .as_ref()
            .map_or_else(Vec::new, |c| c.unsupported_pairs().to_vec())
    }

    /// The joints with an impact limit (kane.ImpactLimit), in the order of
    /// the impact sites of `simulate_with_impacts`: (joint name, lower,
    /// upper).
    #[getter]
    fn impact_limits(&self) -> Vec<(String, f64, f64)> {
        self.impact_limits
            .iter()
            .map(|l| (l.name().to_string(), l.lower(), l.upper()))
            .collect()
    }

    /// A dict of the model's sizes and names (for inspection).
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("nq", self.model.nq())?;
        d.set_item("nu", self.model.nu())?;
        d.set_item("joint_names", self.joint_names())?;
        d.set_item("body_names", self.body_names())?;
        d.set_item("speed_names", self.speed_names())?;
        d.set_item("description", self.description.summary())?;
        Ok(d)
    }
}
