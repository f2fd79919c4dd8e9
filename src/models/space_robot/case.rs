//! Sweepable cases: the robot's parameters and the scenario as one value,
//! run to one summary row.

use crate::DriveForce;
use crate::attitude::rotation_angle_between;
use crate::batch::{Batch, BatchError, Outcome};
use crate::error::Error;
use crate::ode::Stats;
use crate::system::MultibodySystem;

use super::simulate::max_relative_drift;
use super::{Sample, Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams};

/// One case of a sweep: the robot's parameters (masses, lengths, joint
/// motion amplitudes and rates) and the scenario (initial position,
/// attitude, velocity and body rates, start time). `Default` is the seed's
/// case.
///
/// A sweep varies any of these fields; a Monte Carlo dispersion draws them.
/// With the cargo feature `serde` it is a map `{"params": {..}, "scenario":
/// {..}}` of the two (see the [module docs](super), "Serialization").
///
/// ```
/// use kane::models::space_robot::{SimulationOptions, SpaceRobotCase};
///
/// let mut case = SpaceRobotCase::seed();
/// case.params.yellow_arm_mass = Some(2.0); // heavier than the seed's M/4
/// let options = SimulationOptions { t_end: 10.0, ..SimulationOptions::default() };
/// let summary = case.run(&options)?;
/// assert_eq!(summary.final_state.t, 10.0);
/// // With no external forces both momenta are conserved, to the tolerances.
/// assert!(summary.angular_momentum_drift < 1e-6);
/// assert!(summary.linear_momentum_drift < 1e-9);
/// # Ok::<(), kane::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SpaceRobotCase {
    /// The robot's parameters.
    pub params: SpaceRobotParams,
    /// The initial state and start time ([`Scenario::t_end`], `rtol` and
    /// `atol` are not used by [`run`](Self::run): the end time and the
    /// method are the [`SimulationOptions`]').
    pub scenario: Scenario,
}

impl Default for SpaceRobotCase {
    fn default() -> Self {
        SpaceRobotCase::seed()
    }
}

/// What one run of a [`SpaceRobotCase`] gives: one row of a results table.
///
/// The drifts and the drive torques are taken over the output samples
/// (`t_start + k output_dt` and `t_end`, as [`SpaceRobot::simulate`]
/// samples): a smaller [`SimulationOptions::output_dt`] samples them more
/// finely without changing the steps.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct CaseSummary {
    /// The state and diagnostics at the end time.
    pub final_state: Sample,
    /// The angle of the satellite's rotation from its initial to its final
    /// attitude, rad, in `[0, π]` (the angle of `q(0)⁻¹ q(t_end)`).
    pub attitude_change: f64,
    /// `max_k |H(t_k) − H(0)| / |H(0)|`, `H` the angular momentum about the
    /// system centre of mass (the absolute drift if `H(0) = 0`), as
    /// [`Trajectory::angular_momentum_drift`](super::Trajectory::angular_momentum_drift).
    pub angular_momentum_drift: f64,
    /// `max_k |P(t_k) − P(0)| / |P(0)|`, `P` the total linear momentum, as
    /// [`Trajectory::linear_momentum_drift`](super::Trajectory::linear_momentum_drift).
    pub linear_momentum_drift: f64,
    /// `max_k |τ_y(t_k)|`, N m: the largest torque the yellow hinge's drive
    /// exerts to hold the prescribed angle (see
    /// [`Dynamics::drive_forces`](crate::Dynamics::drive_forces)).
    pub max_yellow_drive_torque: f64,
    /// `max_k |τ_z(t_k)|`, N m, of the green hinge's drive.
    pub max_green_drive_torque: f64,
    /// The number of output samples.
    pub samples: usize,
    /// The integrator's work counters.
    pub stats: Stats,
}

impl SpaceRobotCase {
    /// The seed's case: [`SpaceRobotParams::default`] and [`Scenario::seed`].
    pub fn seed() -> SpaceRobotCase {
        SpaceRobotCase {
            params: SpaceRobotParams::default(),
            scenario: Scenario::seed(),
        }
    }

    /// Builds the robot and integrates the scenario with `options` (as
    /// [`SpaceRobot::simulate`], bit for bit), then summarizes the run.
    ///
    /// Allocates per run: the model (its parameters are the case's), its
    /// workspace, the stepper's buffers and the output states (one per
    /// sample); nothing per step.
    ///
    /// # Errors
    /// A parameter the robot cannot be built from
    /// ([`BuildError::InvalidParameter`](crate::BuildError::InvalidParameter),
    /// naming it), and whatever the integration returns (an invalid
    /// tolerance or step, a diverging integration, ...).
    pub fn run(&self, options: &SimulationOptions) -> Result<CaseSummary, Error> {
        let robot = SpaceRobot::new(&self.params)?;
        let mut system = MultibodySystem::new(robot.model());
        let solution = robot.integrate(&mut system, &self.scenario, options, &mut |_| {})?;
        // The robot's two prescribed joints' drives, filled by the first
        // sample and overwritten in place by the others.
        let yellow = robot.yellow_arm();
        let mut drives: Vec<DriveForce> = Vec::new();
        let (mut max_yellow, mut max_green) = (0.0f64, 0.0f64);
        let mut momenta = Vec::with_capacity(solution.len());
        for (t, y) in solution.iter() {
            let dynamics = system.dynamics(t, y)?;
            let kin = dynamics.kinematics();
            momenta.push((
                kin.angular_momentum_about_center_of_mass(),
                kin.linear_momentum(),
            ));
            if drives.is_empty() {
                drives = dynamics.drive_forces();
            } else {
                dynamics.drive_forces_into(&mut drives)?;
            }
            for drive in &drives {
                // The other drive is the green hinge's.
                let torque = drive.force;
                let max = if drive.body == yellow {
                    &mut max_yellow
                } else {
                    &mut max_green
                };
                *max = max.max(torque.abs());
            }
        }
        let final_state = robot.sample(&mut system, solution.t_final, &solution.y_final)?;
        Ok(CaseSummary {
            final_state,
            attitude_change: rotation_angle_between(
                &self.scenario.initial_orientation,
                &final_state.orientation,
            ),
            angular_momentum_drift: max_relative_drift(momenta.iter().map(|m| m.0)),
            linear_momentum_drift: max_relative_drift(momenta.iter().map(|m| m.1)),
            max_yellow_drive_torque: max_yellow,
            max_green_drive_torque: max_green,
            samples: solution.len(),
            stats: solution.stats,
        })
    }
}

/// Runs every case with `options` on `batch` ([`Batch::run`]): one
/// [`Outcome`] per case, in the order of `cases`, each bit for bit the
/// case's [`SpaceRobotCase::run`] (whatever the thread count) or its error
/// (a bad parameter, a diverging integration, a panic), with its wall time.
///
/// Each case builds its own model (its parameters are the case's), so the
/// workers keep no state between cases; allocation per run is that of
/// [`SpaceRobotCase::run`].
///
/// ```
/// use kane::batch::{Batch, Status};
/// use kane::models::space_robot::{SimulationOptions, SpaceRobotCase, run_cases};
///
/// let mut cases = vec![SpaceRobotCase::seed(); 3];
/// cases[1].params.green_amplitude = 0.3;
/// cases[2].params.length = -1.0; // refused, named in the error
/// let options = SimulationOptions { t_end: 2.0, ..SimulationOptions::default() };
/// let outcomes = run_cases(&Batch::new().threads(Some(2)), &cases, &options)?;
/// assert_eq!(outcomes[0].status(), Status::Ok);
/// assert_eq!(outcomes[1].status(), Status::Ok);
/// assert_eq!(outcomes[2].status(), Status::Failed);
/// assert!(outcomes[2].error_message().unwrap().contains("length"));
/// // Bit for bit the case run alone.
/// assert_eq!(outcomes[1].result.as_ref().ok(), Some(&cases[1].run(&options)?));
/// # Ok::<(), kane::Error>(())
/// ```
///
/// # Errors
/// [`BatchError`] only if the batch cannot start.
pub fn run_cases(
    batch: &Batch<'_>,
    cases: &[SpaceRobotCase],
    options: &SimulationOptions,
) -> Result<Vec<Outcome<CaseSummary>>, BatchError> {
    batch.run(
        cases,
        || Ok(()),
        |_, case: &SpaceRobotCase| case.run(options),
    )
}
