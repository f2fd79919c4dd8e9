//! `kane.models.space_robot()`: the seed's corrected space robot and its
//! scenario, simulated as the Rust example `space_robot` does.

use kane::models::space_robot::{
    Method, Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams,
};
use kane::system::MultibodySystem;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays;
use crate::callbacks::JointTorques;
use crate::errors::{py_err, value_error};
use crate::model::PyModel;
use crate::pickle::Description;

fn params(p: [f64; 6]) -> SpaceRobotParams {
    SpaceRobotParams {
        satellite_mass: p[0],
        length: p[1],
        yellow_amplitude: p[2],
        yellow_frequency: p[3],
        green_amplitude: p[4],
        green_frequency: p[5],
        ..SpaceRobotParams::default()
    }
}

fn robot(p: [f64; 6]) -> Result<SpaceRobot, kane::Error> {
    SpaceRobot::with_force_elements(&params(p), |b, _| {
        b.add_force(JointTorques);
        Ok(())
    })
}

/// The space robot's model as a `kane.Model`.
pub fn build_model(p: [f64; 6]) -> PyResult<PyModel> {
    let r = robot(p).map_err(py_err)?;
    Ok(PyModel::new(
        r.model().clone(),
        Description::SpaceRobot { params: p },
    ))
}

/// The CSV column name of a joint's drive (`yellow hinge` -> `tau_yellow_hinge`),
/// as the Rust example writes it.
fn drive_column(joint: &str) -> String {
    let mut name = String::new();
    for c in joint.chars() {
        if c.is_ascii_alphanumeric() {
            name.push(c.to_ascii_lowercase());
        } else if !name.ends_with('_') {
            name.push('_');
        }
    }
    format!("tau_{}", name.trim_matches('_'))
}

/// The columns of `Trajectory.data` before the drive torques, as in the Rust
/// example's `trajectory.csv`.
const STATE_COLUMNS: [&str; 26] = [
    "t", "x", "y", "z", "qw", "qx", "qy", "qz", "phi", "theta", "psi", "vx", "vy", "vz", "wx",
    "wy", "wz", "theta_y", "theta_z", "px", "py", "pz", "hx", "hy", "hz", "ke",
];

/// The space robot: a satellite with two arms whose joint angles are
/// prescribed (θy = θy0 sin(Ωy t), θz = θz0 (1 − cos(Ωz t))), free-floating
/// without external forces. `model` is its kane.Model (q: satellite position
/// and quaternion (w, x, y, z); u: its velocity, world components, and
/// angular velocity, body components).
#[pyclass(module = "kane._kane", name = "SpaceRobot", frozen)]
pub struct PySpaceRobot {
    robot: SpaceRobot,
    p: [f64; 6],
    /// The model.
    #[pyo3(get)]
    model: Py<PyModel>,
}

/// A space robot run: `data` (K, len(columns)) with the columns of the Rust
/// example's `trajectory.csv` (t, position, quaternion, Euler 1-2-3 angles,
/// velocity, angular velocity, arm angles, linear and angular momentum,
/// kinetic energy, drive torques), and the integrator's `stats`.
#[pyclass(module = "kane._kane", name = "Trajectory", frozen)]
pub struct PyTrajectory {
    /// Column names.
    #[pyo3(get)]
    columns: Vec<String>,
    /// The rows, shape (K, len(columns)).
    #[pyo3(get)]
    data: Py<PyArray2<f64>>,
    /// accepted_steps, rejected_steps, rhs_evaluations, jacobian_evaluations,
    /// lu_decompositions.
    #[pyo3(get)]
    stats: Py<PyDict>,
    /// Largest relative drift of the angular momentum about the system
    /// centre of mass.
    #[pyo3(get)]
    angular_momentum_drift: f64,
    /// Largest relative drift of the total linear momentum.
    #[pyo3(get)]
    linear_momentum_drift: f64,
}

#[pymethods]
impl PyTrajectory {
    /// Column `name` as a new array (K,). `ValueError` for an unknown name.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let j = self.columns.iter().position(|c| c == name).ok_or_else(|| {
            value_error(format!(
                "no column {name:?}; the columns are {:?}",
                self.columns
            ))
        })?;
        let data = self.data.bind(py);
        let col = data.call_method1("__getitem__", ((py.Ellipsis(), j),))?;
        Ok(col.call_method0("copy")?.cast_into::<PyArray1<f64>>()?)
    }
}

#[pymethods]
impl PySpaceRobot {
    /// The initial state y0 = (q, u) of the seed scenario.
    fn initial_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, Scenario::seed().initial_state())
    }

    /// The parameters, as a dict.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let names = [
            "satellite_mass",
            "length",
            "yellow_amplitude",
            "yellow_frequency",
            "green_amplitude",
            "green_frequency",
        ];
        for (n, v) in names.iter().zip(self.p) {
            d.set_item(n, v)?;
        }
        Ok(d)
    }

    /// Runs the seed scenario to `t_end` (s) with samples every `output_dt`
    /// (s), as `cargo run --release --example space_robot` does with the
    /// same options (defaults: rk45, rtol 1e-8, atol 1e-10, t_end 300,
    /// output_dt 0.5; rk4 takes `dt`). The GIL is released.
    #[pyo3(signature = (method = "rk45", rtol = 1e-8, atol = 1e-10, dt = 0.01, t_end = 300.0, output_dt = 0.5))]
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        py: Python<'_>,
        method: &str,
        rtol: f64,
        atol: f64,
        dt: f64,
        t_end: f64,
        output_dt: f64,
    ) -> PyResult<PyTrajectory> {
        let method = match method {
            "rk45" => Method::Rk45 { rtol, atol },
            "dop853" => Method::Dop853 { rtol, atol },
            "radau" => Method::Radau { rtol, atol },
            "rk4" => Method::Rk4 { dt },
            other => {
                return Err(value_error(format!(
                    "`method` = {other:?}: expected \"rk45\", \"dop853\", \"radau\" or \"rk4\""
                )));
            }
        };
        let options = SimulationOptions {
            method,
            t_end,
            output_dt,
        };
        let robot = &self.robot;
        let (rows, ncols, traj) = py
            .detach(|| -> Result<_, kane::Error> {
                let traj = robot.simulate(&Scenario::seed(), &options)?;
                let model = robot.model();
                let mut out: Vec<kane::DriveForce> = model
                    .body_ids()
                    .filter_map(|id| {
                        let j = model.joint(id).ok().filter(|j| j.is_prescribed())?;
                        Some(kane::DriveForce {
                            body: id,
                            joint: j.name().to_string(),
                            force: 0.0,
                        })
                    })
                    .collect();
                let mut system = MultibodySystem::new(model);
                let ncols = STATE_COLUMNS.len() + out.len();
                let mut rows = Vec::with_capacity(traj.samples.len() * ncols);
                for s in &traj.samples {
                    let q = s.orientation.quaternion();
                    let (p, v, w) = (&s.position, &s.velocity, &s.angular_velocity);
                    let y = [
                        p.x, p.y, p.z, q.w, q.i, q.j, q.k, v.x, v.y, v.z, w.x, w.y, w.z,
                    ];
                    system.dynamics(s.t, &y)?.drive_forces_into(&mut out)?;
                    rows.extend_from_slice(&[
                        s.t,
                        p.x,
                        p.y,
                        p.z,
                        q.w,
                        q.i,
                        q.j,
                        q.k,
                        s.euler_123.0,
                        s.euler_123.1,
                        s.euler_123.2,
                        v.x,
                        v.y,
                        v.z,
                        w.x,
                        w.y,
                        w.z,
                        s.theta_y,
                        s.theta_z,
                        s.linear_momentum.x,
                        s.linear_momentum.y,
                        s.linear_momentum.z,
                        s.angular_momentum.x,
                        s.angular_momentum.y,
                        s.angular_momentum.z,
                        s.kinetic_energy,
                    ]);
                    rows.extend(out.iter().map(|d| d.force));
                }
                Ok((rows, ncols, traj))
            })
            .map_err(py_err)?;
        let mut columns: Vec<String> = STATE_COLUMNS.iter().map(|s| s.to_string()).collect();
        for id in robot.model().body_ids() {
            if let Ok(j) = robot.model().joint(id)
                && j.is_prescribed()
            {
                columns.push(drive_column(j.name()));
            }
        }
        let stats = PyDict::new(py);
        stats.set_item("accepted_steps", traj.stats.accepted_steps)?;
        stats.set_item("rejected_steps", traj.stats.rejected_steps)?;
        stats.set_item("rhs_evaluations", traj.stats.rhs_evaluations)?;
        stats.set_item("jacobian_evaluations", traj.stats.jacobian_evaluations)?;
        stats.set_item("lu_decompositions", traj.stats.lu_decompositions)?;
        let k = traj.samples.len();
        Ok(PyTrajectory {
            columns,
            data: arrays::new_matrix(py, k, ncols, rows)?.unbind(),
            stats: stats.unbind(),
            angular_momentum_drift: traj.angular_momentum_drift(),
            linear_momentum_drift: traj.linear_momentum_drift(),
        })
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let f = py.import("kane._kane")?.getattr("space_robot")?;
        let args = PyTuple::new(py, self.p)?;
        Ok((f, args))
    }
}

/// The space robot with the seed's parameters by default (satellite mass 5
/// kg, length 1 m, yellow arm 20° at 1.5 rad/s, green arm −10° at 0.8
/// rad/s). Errors: `kane.BuildError` naming a parameter out of range.
#[pyfunction]
#[pyo3(signature = (satellite_mass = 5.0, length = 1.0, yellow_amplitude = None, yellow_frequency = 1.5, green_amplitude = None, green_frequency = 0.8))]
pub fn space_robot(
    py: Python<'_>,
    satellite_mass: f64,
    length: f64,
    yellow_amplitude: Option<f64>,
    yellow_frequency: f64,
    green_amplitude: Option<f64>,
    green_frequency: f64,
) -> PyResult<PySpaceRobot> {
    let d = SpaceRobotParams::default();
    let p = [
        satellite_mass,
        length,
        yellow_amplitude.unwrap_or(d.yellow_amplitude),
        yellow_frequency,
        green_amplitude.unwrap_or(d.green_amplitude),
        green_frequency,
    ];
    let r = robot(p).map_err(py_err)?;
    let model = Py::new(
        py,
        PyModel::new(r.model().clone(), Description::SpaceRobot { params: p }),
    )?;
    Ok(PySpaceRobot { robot: r, p, model })
}
