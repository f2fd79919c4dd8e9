//! The simulation behind the example: the built-in space robot and the seed
//! scenario, integrated by `kane`, turned into output rows.

use std::time::Instant;

use kane::models::space_robot::{self, Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams};

/// Integration method.
pub enum Method {
    /// Adaptive Dormand-Prince 5(4).
    Rk45,
    /// Classical fixed-step Runge-Kutta 4.
    Rk4,
}

/// Options of one run.
pub struct SimOptions {
    /// Integration method.
    pub method: Method,
    /// Relative tolerance (rk45).
    pub rtol: f64,
    /// Absolute tolerance (rk45).
    pub atol: f64,
    /// Fixed step (rk4), s.
    pub dt: f64,
    /// End time, s.
    pub t_end: f64,
    /// Spacing of the output rows, s.
    pub output_dt: f64,
}

/// One output row; all SI units; names match the CSV header.
#[derive(Clone, Copy, Debug)]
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
}

/// Integrator statistics of one run.
pub struct RunInfo {
    pub steps_accepted: u64,
    pub steps_rejected: u64,
    pub rhs_evals: u64,
    pub wall_seconds: f64,
}

/// Runs the scenario; `progress` is called now and then with the fraction done (0..=1).
pub fn run(
    opts: &SimOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<(Vec<Row>, RunInfo), String> {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).map_err(|e| e.to_string())?;
    let method = match opts.method {
        Method::Rk45 => space_robot::Method::Rk45 {
            rtol: opts.rtol,
            atol: opts.atol,
        },
        Method::Rk4 => space_robot::Method::Rk4 { dt: opts.dt },
    };
    let options = SimulationOptions {
        method,
        t_end: opts.t_end,
        output_dt: opts.output_dt,
    };
    let start = Instant::now();
    let trajectory = robot
        .simulate_with_progress(&Scenario::seed(), &options, progress)
        .map_err(|e| e.to_string())?;
    let wall_seconds = start.elapsed().as_secs_f64();
    let rows = trajectory
        .samples
        .iter()
        .map(|s| {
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
            }
        })
        .collect();
    let info = RunInfo {
        steps_accepted: trajectory.stats.accepted_steps as u64,
        steps_rejected: trajectory.stats.rejected_steps as u64,
        rhs_evals: trajectory.stats.rhs_evaluations as u64,
        wall_seconds,
    };
    Ok((rows, info))
}
