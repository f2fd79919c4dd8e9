//! The orbit simulation: the space robot's state plus the work done by the
//! arm drives, integrated with RK45; samples with energies, angular
//! momentum about the Earth's centre and the drive torques.

use kane::gravity::CentralGravity;
use kane::models::space_robot::{Scenario, SpaceRobot};
use kane::ode::{
    Direction, Event, Integrator, OdeError, OdeSystem, Output, PostStep, Rk45, Rk45Options, Stats,
    StepOptions, Tolerances,
};
use kane::{BodyId, DriveForce, Error, Model, Workspace};
use nalgebra::{UnitQuaternion, Vector3};

/// The robot's equations of motion with one more state, the work the
/// prescribed-motion drives have done, `dW/dt = Σ τ_j dθ_j/dt`: then
/// `T + V − W` is constant, which checks the energy with the arms moving.
/// y = (q, u, W).
struct WithDriveWork<'m> {
    model: &'m Model,
    ws: Workspace,
}

impl OdeSystem for WithDriveWork<'_> {
    fn dim(&self) -> usize {
        self.model.nq() + self.model.nu() + 1
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        let (nq, nu) = (self.model.nq(), self.model.nu());
        let (q, u) = (&y[..nq], &y[nq..nq + nu]);
        let d = self.model.dynamics(&mut self.ws, t, q, u)?;
        dydt[nq..nq + nu].copy_from_slice(d.udot());
        dydt[nq + nu] = d.drive_power();
        Ok(self.model.qdot(q, u, &mut dydt[..nq])?)
    }
}

/// One output row.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// Time, s.
    pub t: f64,
    /// Satellite centre of mass, m, inertial components.
    pub position: Vector3<f64>,
    /// Satellite velocity, m/s, inertial components.
    pub velocity: Vector3<f64>,
    /// Satellite attitude (body to inertial), the state's quaternion.
    pub attitude: UnitQuaternion<f64>,
    /// Satellite angular velocity, rad/s, body components.
    pub omega: Vector3<f64>,
    /// Arm angles θy, θz, rad.
    pub theta: [f64; 2],
    /// Drive torques of the yellow and green arm, N m.
    pub torque: [f64; 2],
    /// Kinetic energy, J.
    pub kinetic: f64,
    /// Potential energy, J.
    pub potential: f64,
    /// Work done by the drives since t = 0, J.
    pub work: f64,
    /// Angular momentum about the central body's centre, kg m²/s.
    pub h_center: Vector3<f64>,
    /// System centre of mass, m.
    pub com: Vector3<f64>,
    /// Velocity of the system centre of mass, m/s.
    pub com_velocity: Vector3<f64>,
}

/// A finished run.
pub struct Run {
    /// Output rows.
    pub rows: Vec<Row>,
    /// Times at which the system's centre of mass crossed the initial
    /// orbital plane's reference direction (r0) going forward, s.
    pub crossings: Vec<f64>,
    /// Integrator counters.
    pub stats: Stats,
}

/// What to integrate and how.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// End time, s.
    pub t_end: f64,
    /// Spacing of the output rows, s.
    pub output_dt: f64,
}

/// Integrates `robot` (its force elements included) from `scenario`'s
/// initial state; `gravity` names the central body for the angular momentum
/// about its centre (`None`: about the origin).
pub fn simulate(
    robot: &SpaceRobot,
    scenario: &Scenario,
    gravity: Option<&CentralGravity>,
    options: &RunOptions,
) -> Result<Run, Error> {
    let model = robot.model();
    let (nq, nu) = (model.nq(), model.nu());
    let center = gravity.map_or(Vector3::zeros(), |g| g.center());
    let mut y0 = scenario.initial_state();
    y0.push(0.0);
    // Reference direction and normal of the initial orbital plane.
    let r_ref = (scenario.initial_position - center).normalize();
    let normal = r_ref.cross(&scenario.initial_velocity).normalize();
    let mut event_ws = Workspace::new(model);
    // n · (r̂0 × r_C) rises through zero once per revolution, at r̂0.
    let crossing = Event::new(move |t, y: &[f64]| {
        match model.kinematics(&mut event_ws, t, &y[..nq], &y[nq..nq + nu]) {
            Ok(kin) => normal.dot(&r_ref.cross(&(kin.system_center_of_mass() - center))),
            Err(_) => f64::NAN, // reported by the driver as a non-finite event
        }
    })
    .direction(Direction::Rising);
    let mut system = WithDriveWork {
        model,
        ws: Workspace::new(model),
    };
    let mut stepper = Rk45::new(
        y0.len(),
        Rk45Options {
            step: StepOptions {
                tol: Tolerances {
                    rtol: options.rtol,
                    atol: options.atol.into(),
                },
                ..Rk45Options::default().step
            },
            ..Rk45Options::default()
        },
    )?;
    let solution = Integrator::new()
        .output(Output::Interval(options.output_dt))
        .max_steps(50_000_000)
        .post_step(move |_t, y| {
            // f depends on q only through q/|q|: the cached derivative stays exact.
            model.normalize_quaternions(&mut y[..nq])?;
            Ok(PostStep::Projected)
        })
        .event(crossing)
        .run(
            &mut system,
            &mut stepper,
            scenario.t_start,
            &y0,
            options.t_end,
        )?;
    let mut ws = Workspace::new(model);
    let mut drives: Vec<DriveForce> = Vec::new();
    let mut rows = Vec::with_capacity(solution.len());
    for (t, y) in solution.iter() {
        let (q, u) = (&y[..nq], &y[nq..nq + nu]);
        let d = model.dynamics(&mut ws, t, q, u)?;
        if drives.is_empty() {
            drives = d.drive_forces();
        } else {
            d.drive_forces_into(&mut drives)?;
        }
        let kin = d.kinematics();
        let torque_of = |body: BodyId| {
            drives
                .iter()
                .find(|f| f.body == body)
                .map_or(f64::NAN, |f| f.force)
        };
        let angle = |body: BodyId| -> Result<f64, Error> {
            Ok(kin.joint_coordinate(body)?.map_or(f64::NAN, |s| s.position))
        };
        rows.push(Row {
            t,
            position: kin.center_of_mass(robot.satellite())?,
            velocity: Vector3::new(u[0], u[1], u[2]),
            attitude: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                q[3], q[4], q[5], q[6],
            )),
            omega: Vector3::new(u[3], u[4], u[5]),
            theta: [angle(robot.yellow_arm())?, angle(robot.green_arm())?],
            torque: [torque_of(robot.yellow_arm()), torque_of(robot.green_arm())],
            kinetic: kin.kinetic_energy(),
            potential: kin.potential_energy()?,
            work: y[nq + nu],
            h_center: kin.angular_momentum_about(&center),
            com: kin.system_center_of_mass(),
            com_velocity: kin.system_center_of_mass_velocity(),
        });
    }
    Ok(Run {
        rows,
        crossings: solution.events.iter().map(|e| e.t).collect(),
        stats: solution.stats,
    })
}

/// Largest |drive torque| of each arm (yellow, green), N m, over the rows.
pub fn max_torques(rows: &[Row]) -> [f64; 2] {
    rows.iter().fold([0.0f64; 2], |m, r| {
        [m[0].max(r.torque[0].abs()), m[1].max(r.torque[1].abs())]
    })
}

/// Largest relative drift of `T + V − W`, and the absolute one (J).
pub fn energy_drift(rows: &[Row]) -> (f64, f64) {
    let Some(first) = rows.first() else {
        return (0.0, 0.0);
    };
    let e = |r: &Row| r.kinetic + r.potential - r.work;
    let e0 = e(first);
    let abs = rows.iter().map(|r| (e(r) - e0).abs()).fold(0.0, f64::max);
    (abs / e0.abs().max(f64::MIN_POSITIVE), abs)
}

/// Largest drift of the angular momentum about the centre relative to
/// |H(0)|: of the vector and of its polar (z) component.
pub fn h_drift(rows: &[Row]) -> (f64, f64) {
    let Some(first) = rows.first() else {
        return (0.0, 0.0);
    };
    let h0 = first.h_center;
    let scale = h0.norm().max(f64::MIN_POSITIVE);
    rows.iter().fold((0.0f64, 0.0f64), |(v, z), r| {
        (
            v.max((r.h_center - h0).norm() / scale),
            z.max((r.h_center.z - h0.z).abs() / scale),
        )
    })
}
