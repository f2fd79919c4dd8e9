//! The simulation behind the example: the built-in space robot and the seed
//! scenario, integrated by `kane`, turned into output rows.

use kane::models::space_robot::{
    self, Sample, Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams,
};
use serde::Serialize;

use crate::support::drives::Drives;

/// Integration method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Adaptive Dormand-Prince 5(4).
    #[value(name = "rk45")]
    Rk45,
    /// Adaptive Dormand-Prince 8(5,3).
    #[value(name = "dop853")]
    Dop853,
    /// Implicit Radau IIA of order 5 (for stiff systems).
    #[value(name = "radau")]
    Radau,
    /// Classical fixed-step Runge-Kutta 4.
    #[value(name = "rk4")]
    Rk4,
}

impl Method {
    /// The name given on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Rk45 => "rk45",
            Method::Dop853 => "dop853",
            Method::Radau => "radau",
            Method::Rk4 => "rk4",
        }
    }
}

impl SimOptions {
    /// The library's method for these options.
    pub fn library_method(&self) -> space_robot::Method {
        match self.method {
            Method::Rk45 => space_robot::Method::Rk45 {
                rtol: self.rtol,
                atol: self.atol,
            },
            Method::Dop853 => space_robot::Method::Dop853 {
                rtol: self.rtol,
                atol: self.atol,
            },
            Method::Radau => space_robot::Method::Radau {
                rtol: self.rtol,
                atol: self.atol,
            },
            Method::Rk4 => space_robot::Method::Rk4 { dt: self.dt },
        }
    }
}

/// Options of one run.
#[derive(Clone, Copy, Debug)]
pub struct SimOptions {
    /// Integration method.
    pub method: Method,
    /// Relative tolerance (rk45, dop853, radau).
    pub rtol: f64,
    /// Absolute tolerance (rk45, dop853, radau).
    pub atol: f64,
    /// Fixed step (rk4), s.
    pub dt: f64,
    /// End time, s.
    pub t_end: f64,
    /// Spacing of the output rows, s.
    pub output_dt: f64,
    /// du/dt from the generic core instead of the generated code
    /// (`SpaceRobotEquations`, the default).
    pub generic: bool,
}

/// One output row; all SI units; names match the CSV header.
#[derive(Clone, Debug)]
pub struct Row {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub qw: f64,
    pub qx: f64,
    pub qy: f64,
    pub qz: f64,
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
    pub vx: f64,
    pub vy: f64,
    pub vz: f64,
    pub wx: f64,
    pub wy: f64,
    pub wz: f64,
    pub theta_y: f64,
    pub theta_z: f64,
    pub px: f64,
    pub py: f64,
    pub pz: f64,
    pub hx: f64,
    pub hy: f64,
    pub hz: f64,
    pub ke: f64,
    /// Torque of each prescribed joint's drive, N m, in the order of
    /// [`RunInfo::drive_joints`].
    pub tau: Vec<f64>,
}

/// Integrator statistics of one run and the names of the driven joints.
pub struct RunInfo {
    pub steps_accepted: u64,
    pub steps_rejected: u64,
    pub rhs_evals: u64,
    /// Jacobian evaluations (radau; 0 for the explicit methods).
    pub jacobian_evals: u64,
    /// LU decompositions of the iteration matrices (radau; 0 otherwise).
    pub lu_decompositions: u64,
    pub wall_seconds: f64,
    /// Names of the prescribed joints, in the order of [`Row::tau`].
    pub drive_joints: Vec<String>,
}

/// Runs the scenario; `progress` is called now and then with the fraction done (0..=1).
pub fn run(
    opts: &SimOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<(Vec<Row>, RunInfo), kane::Error> {
    let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
    let options = SimulationOptions {
        method: opts.library_method(),
        t_end: opts.t_end,
        output_dt: opts.output_dt,
    };
    let trajectory = if opts.generic {
        robot.simulate_with_progress(&Scenario::seed(), &options, progress)?
    } else {
        robot.simulate_generated_with_progress(&Scenario::seed(), &options, progress)?
    };
    // The integration alone: the sampling of the output rows is not in it.
    let wall_seconds = trajectory.integration_seconds;
    let mut drives = Drives::new(robot.model())?;
    let mut rows = Vec::with_capacity(trajectory.samples.len());
    for s in &trajectory.samples {
        rows.push(row(s, drives.at(s.t, &state(s))?));
    }
    let info = RunInfo {
        steps_accepted: trajectory.stats.accepted_steps as u64,
        steps_rejected: trajectory.stats.rejected_steps as u64,
        rhs_evals: trajectory.stats.rhs_evaluations as u64,
        jacobian_evals: trajectory.stats.jacobian_evaluations as u64,
        lu_decompositions: trajectory.stats.lu_decompositions as u64,
        wall_seconds,
        drive_joints: drives.names().to_vec(),
    };
    Ok((rows, info))
}

/// The output row of sample `s` with drive torques `tau`.
fn row(s: &Sample, tau: Vec<f64>) -> Row {
    let q = s.orientation.quaternion();
    Row {
        t: s.t,
        x: s.position.x,
        y: s.position.y,
        z: s.position.z,
        qw: q.w,
        qx: q.i,
        qy: q.j,
        qz: q.k,
        phi: s.euler_123.0,
        theta: s.euler_123.1,
        psi: s.euler_123.2,
        vx: s.velocity.x,
        vy: s.velocity.y,
        vz: s.velocity.z,
        wx: s.angular_velocity.x,
        wy: s.angular_velocity.y,
        wz: s.angular_velocity.z,
        theta_y: s.theta_y,
        theta_z: s.theta_z,
        px: s.linear_momentum.x,
        py: s.linear_momentum.y,
        pz: s.linear_momentum.z,
        hx: s.angular_momentum.x,
        hy: s.angular_momentum.y,
        hz: s.angular_momentum.z,
        ke: s.kinetic_energy,
        tau,
    }
}

/// The state `y = (q, u)` of the space robot at sample `s`: the
/// satellite's frame sits at its centre of mass, so `q` is its position and
/// its (normalized) quaternion, and `u` its velocity and body angular
/// velocity.
pub fn state(s: &Sample) -> [f64; 13] {
    let (p, q) = (&s.position, s.orientation.quaternion());
    let (v, w) = (&s.velocity, &s.angular_velocity);
    [
        p.x, p.y, p.z, q.w, q.i, q.j, q.k, v.x, v.y, v.z, w.x, w.y, w.z,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Options of a short run sampled every `output_dt`.
    fn short(t_end: f64, output_dt: f64) -> SimOptions {
        SimOptions {
            method: Method::Rk45,
            rtol: 1e-11,
            atol: 1e-13,
            dt: 0.01,
            t_end,
            output_dt,
            generic: false,
        }
    }

    /// A dop853 run: the statistics are its own (12 evaluations per step,
    /// FSAL, plus 3 on each step with an output time), it conserves H and P, and it
    /// agrees with rk45 at tight tolerances.
    #[test]
    fn dop853_runs_with_its_statistics() {
        let opts = SimOptions {
            method: Method::Dop853,
            ..short(20.0, 0.5)
        };
        let (rows, info) = run(&opts, &mut |_| {}).unwrap();
        let (rk45_rows, rk45_info) = run(&short(20.0, 0.5), &mut |_| {}).unwrap();
        assert_eq!(rows.len(), 41);
        assert!(info.steps_accepted > 0);
        // 8th order takes far fewer steps than 5th order at rtol 1e-11.
        assert!(
            info.rhs_evals < rk45_info.rhs_evals,
            "dop853 {} vs rk45 {} evaluations",
            info.rhs_evals,
            rk45_info.rhs_evals
        );
        let h0 = [rows[0].hx, rows[0].hy, rows[0].hz];
        let n0 = (h0[0].powi(2) + h0[1].powi(2) + h0[2].powi(2)).sqrt();
        for (r, s) in rows.iter().zip(&rk45_rows) {
            let dh =
                ((r.hx - h0[0]).powi(2) + (r.hy - h0[1]).powi(2) + (r.hz - h0[2]).powi(2)).sqrt();
            assert!(dh / n0 < 1e-8, "t = {}: H drift {}", r.t, dh / n0);
            // Attitude quaternions of the two methods agree (same sign:
            // both start from the same quaternion and move continuously).
            let dq = (r.qw - s.qw).abs()
                + (r.qx - s.qx).abs()
                + (r.qy - s.qy).abs()
                + (r.qz - s.qz).abs();
            assert!(dq < 1e-7, "t = {}: quaternions differ by {dq}", r.t);
        }
    }

    /// A radau run: its statistics count Jacobians and LU decompositions,
    /// it conserves H, and it agrees with rk45 (both at tight tolerances).
    #[test]
    fn radau_runs_with_its_statistics() {
        let opts = SimOptions {
            method: Method::Radau,
            rtol: 1e-9,
            atol: 1e-11,
            ..short(10.0, 0.5)
        };
        let (rows, info) = run(&opts, &mut |_| {}).unwrap();
        let (rk45_rows, _) = run(&short(10.0, 0.5), &mut |_| {}).unwrap();
        assert_eq!(rows.len(), 21);
        assert!(info.steps_accepted > 0);
        assert!(info.jacobian_evals >= 1, "{}", info.jacobian_evals);
        assert!(info.lu_decompositions >= info.jacobian_evals);
        let h0 = [rows[0].hx, rows[0].hy, rows[0].hz];
        let n0 = (h0[0].powi(2) + h0[1].powi(2) + h0[2].powi(2)).sqrt();
        for (r, s) in rows.iter().zip(&rk45_rows) {
            let dh =
                ((r.hx - h0[0]).powi(2) + (r.hy - h0[1]).powi(2) + (r.hz - h0[2]).powi(2)).sqrt();
            assert!(dh / n0 < 1e-6, "t = {}: H drift {}", r.t, dh / n0);
            let dq = (r.qw - s.qw).abs()
                + (r.qx - s.qx).abs()
                + (r.qy - s.qy).abs()
                + (r.qz - s.qz).abs();
            assert!(dq < 1e-6, "t = {}: quaternions differ by {dq}", r.t);
        }
    }

    #[test]
    fn the_state_is_rebuilt_from_the_first_sample() {
        let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
        let scenario = Scenario::seed();
        let options = SimulationOptions {
            t_end: 1.0,
            ..SimulationOptions::default()
        };
        let trajectory = robot.simulate(&scenario, &options).unwrap();
        let y = state(&trajectory.samples[0]);
        let y0 = scenario.initial_state();
        for (i, (a, b)) in y.iter().zip(&y0).enumerate() {
            // The quaternion is normalized on output: equal to round-off.
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0),
                "y[{i}]: {a} vs {b}"
            );
        }
    }

    /// The drive columns against the physics: with no external forces the
    /// drives' power `Σ τ_j dθ_j/dt` is the rate of the kinetic energy,
    /// here differentiated by central differences of the simulated `ke`
    /// column, with `dθ_j/dt` from the seed's motion laws (yellow
    /// `θy0 sin Ωy t`, green `θz0 (1 − cos Ωz t)`). Swapped columns, a wrong
    /// sign or a torque evaluated at another sample all fail.
    #[test]
    fn drive_power_is_the_rate_of_kinetic_energy() {
        let h = 1e-3;
        let (rows, info) = run(&short(3.0, h), &mut |_| {}).unwrap();
        assert_eq!(info.drive_joints, ["yellow hinge", "green hinge"]);
        let p = SpaceRobotParams::default();
        let rate_y =
            |t: f64| p.yellow_amplitude * p.yellow_frequency * (p.yellow_frequency * t).cos();
        let rate_z = |t: f64| p.green_amplitude * p.green_frequency * (p.green_frequency * t).sin();
        let (mut largest, mut worst): (f64, f64) = (0.0, 0.0);
        for k in (100..rows.len() - 1).step_by(97) {
            let r = &rows[k];
            let power = r.tau[0] * rate_y(r.t) + r.tau[1] * rate_z(r.t);
            let ke_rate = (rows[k + 1].ke - rows[k - 1].ke) / (2.0 * h);
            largest = largest.max(power.abs());
            worst = worst.max((power - ke_rate).abs());
            // Central difference error ~ h² T'''/6 ~ 1e-6 W here, plus the
            // integration error of ke (rtol 1e-11) amplified by 1/h.
            assert!(
                (power - ke_rate).abs() < 1e-5 * (1.0 + power.abs()),
                "t = {}: drive power {power} W, dT/dt {ke_rate} W",
                r.t
            );
        }
        eprintln!("largest drive power {largest} W, largest mismatch {worst} W");
        // The check is not vacuous: the drive power reaches 0.076 W on
        // these samples, far above the tolerance.
        assert!(largest > 0.05, "{largest}");
    }
}
