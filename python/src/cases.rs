//! `run_space_robot_cases`: a table of space robot cases (one column per
//! parameter, one entry per case) run through `kane::batch` to a table of
//! results, the compiled step of `kane.sweep.space_robot_sweep`.

use std::collections::HashMap;

use kane::attitude::quaternion_from_euler_123;
use kane::batch::Batch;
use kane::models::space_robot::{Method, SimulationOptions, SpaceRobotCase, run_cases};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays;
use crate::errors::{py_err, value_error};

/// The parameter columns a table may hold; a missing column takes the
/// seed's value for every case, an unknown one is refused.
const PARAMETERS: [&str; 16] = [
    "satellite_mass",
    "length",
    "yellow_amplitude",
    "yellow_frequency",
    "green_amplitude",
    "green_frequency",
    "yellow_arm_mass",
    "green_arm_mass",
    "yellow_arm_length",
    "green_arm_length",
    "initial_roll",
    "initial_pitch",
    "initial_yaw",
    "initial_wx",
    "initial_wy",
    "initial_wz",
];

/// The result columns of floats, in order.
const RESULTS: [&str; 20] = [
    "t_final",
    "x",
    "y",
    "z",
    "qw",
    "qx",
    "qy",
    "qz",
    "wx",
    "wy",
    "wz",
    "theta_y",
    "theta_z",
    "attitude_change",
    "angular_momentum_drift",
    "linear_momentum_drift",
    "max_yellow_drive_torque",
    "max_green_drive_torque",
    "rhs_evaluations",
    "wall_time",
];

/// The cases of `columns`, `n` of them.
fn cases(columns: &HashMap<String, Vec<f64>>, n: usize) -> PyResult<Vec<SpaceRobotCase>> {
    let angles = ["initial_roll", "initial_pitch", "initial_yaw"];
    let given = angles.iter().filter(|a| columns.contains_key(**a)).count();
    if given != 0 && given != 3 {
        return Err(value_error(
            "the initial attitude needs all three of initial_roll, initial_pitch and \
             initial_yaw (body 1-2-3 angles, rad), or none of them (the seed's attitude)",
        ));
    }
    let col = |name: &str, i: usize| columns.get(name).map(|c| c[i]);
    Ok((0..n)
        .map(|i| {
            let mut case = SpaceRobotCase::seed();
            let p = &mut case.params;
            let set = |v: &mut f64, name: &str| {
                if let Some(x) = col(name, i) {
                    *v = x;
                }
            };
            set(&mut p.satellite_mass, "satellite_mass");
            set(&mut p.length, "length");
            set(&mut p.yellow_amplitude, "yellow_amplitude");
            set(&mut p.yellow_frequency, "yellow_frequency");
            set(&mut p.green_amplitude, "green_amplitude");
            set(&mut p.green_frequency, "green_frequency");
            p.yellow_arm_mass = col("yellow_arm_mass", i).or(p.yellow_arm_mass);
            p.green_arm_mass = col("green_arm_mass", i).or(p.green_arm_mass);
            p.yellow_arm_length = col("yellow_arm_length", i).or(p.yellow_arm_length);
            p.green_arm_length = col("green_arm_length", i).or(p.green_arm_length);
            let s = &mut case.scenario;
            if given == 3 {
                s.initial_orientation = quaternion_from_euler_123(
                    columns["initial_roll"][i],
                    columns["initial_pitch"][i],
                    columns["initial_yaw"][i],
                );
            }
            for (k, name) in ["initial_wx", "initial_wy", "initial_wz"]
                .iter()
                .enumerate()
            {
                if let Some(x) = col(name, i) {
                    s.initial_angular_velocity[k] = x;
                }
            }
            case
        })
        .collect())
}

/// Runs the space robot cases of `columns` (a mapping of parameter name to a
/// 1-D float array, one entry per case; missing parameters take the seed's
/// values) to `t_end` with `method` ("rk45", "dop853", "radau", or "rk4"
/// with step `dt`) and returns a dict of result columns, one entry per
/// case, in the input order: the final time, position, quaternion (w, x, y,
/// z), body angular velocity and arm angles, the attitude change (rad), the
/// momentum drifts, the largest drive torques (N m), the right-hand-side
/// evaluations, the wall time (s), `status` ("ok", "failed", "panicked")
/// and `error` ("" for a good case). A case that fails is a row with its
/// error, never an exception. The GIL is released; `threads` worker
/// threads (default 1) give the same numbers bit for bit as one.
///
/// Raises `ValueError` for an unknown column, columns of different lengths
/// or a bad option.
#[pyfunction]
#[pyo3(signature = (columns, *, t_end = 300.0, rtol = 1e-8, atol = 1e-10, method = "rk45", dt = 0.01, output_dt = 0.5, threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn run_space_robot_cases<'py>(
    py: Python<'py>,
    columns: &Bound<'py, PyDict>,
    t_end: f64,
    rtol: f64,
    atol: f64,
    method: &str,
    dt: f64,
    output_dt: f64,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let mut table: HashMap<String, Vec<f64>> = HashMap::new();
    let mut n: Option<usize> = None;
    for (key, value) in columns.iter() {
        let name: String = key
            .extract()
            .map_err(|_| value_error("column names must be strings"))?;
        if !PARAMETERS.contains(&name.as_str()) {
            return Err(value_error(format!(
                "unknown column {name:?}; the parameters are {PARAMETERS:?}"
            )));
        }
        let v = arrays::vec_any(&value, &name)?;
        match n {
            Some(m) if m != v.len() => {
                return Err(value_error(format!(
                    "column {name:?} has {} entries, the others {m}",
                    v.len()
                )));
            }
            _ => n = Some(v.len()),
        }
        table.insert(name, v);
    }
    let n = n.unwrap_or(0);
    if threads == 0 {
        return Err(value_error("`threads` must be at least 1"));
    }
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
    let cases = cases(&table, n)?;
    let outcomes = py
        .detach(|| run_cases(&Batch::new().threads(Some(threads)), &cases, &options))
        .map_err(py_err)?;

    let mut values = vec![vec![f64::NAN; n]; RESULTS.len()];
    let mut status = Vec::with_capacity(n);
    let mut error = Vec::with_capacity(n);
    for (i, o) in outcomes.iter().enumerate() {
        values[19][i] = o.wall_time.as_secs_f64();
        status.push(o.status().to_string());
        error.push(o.error_message().unwrap_or_default());
        let Ok(s) = &o.result else { continue };
        let f = &s.final_state;
        let q = f.orientation.quaternion();
        let row = [
            f.t,
            f.position.x,
            f.position.y,
            f.position.z,
            q.w,
            q.i,
            q.j,
            q.k,
            f.angular_velocity.x,
            f.angular_velocity.y,
            f.angular_velocity.z,
            f.theta_y,
            f.theta_z,
            s.attitude_change,
            s.angular_momentum_drift,
            s.linear_momentum_drift,
            s.max_yellow_drive_torque,
            s.max_green_drive_torque,
            s.stats.rhs_evaluations as f64,
        ];
        for (k, v) in row.iter().enumerate() {
            values[k][i] = *v;
        }
    }
    let out = PyDict::new(py);
    for (name, v) in RESULTS.iter().zip(values) {
        out.set_item(name, PyArray1::from_vec(py, v))?;
    }
    out.set_item("status", PyList::new(py, status)?)?;
    out.set_item("error", PyList::new(py, error)?)?;
    Ok(out)
}
