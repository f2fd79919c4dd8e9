//! Simulation runs: the method, the options, the samples and the trajectory.

use nalgebra::{UnitQuaternion, Vector3};

use crate::error::Error;
use crate::model::BodyId;
use crate::ode::Solution;
use crate::system::MultibodySystem;

use super::{Scenario, SpaceRobot};

/// The integration method of a [`SpaceRobot::simulate`] run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase", deny_unknown_fields)
)]
pub enum Method {
    /// Adaptive Dormand–Prince 5(4) with these tolerances and SciPy's `RK45`
    /// step-size control (an I controller: safety 0.9, growth at most 10x,
    /// shrink at most 5x; the error norm is the same scaled RMS norm). On the
    /// seed scenario it takes SciPy's `solve_ivp` steps to one (kane 3639
    /// accepted and 406 rejected, SciPy 3640 and 406: round-off in the error
    /// estimate flips one accept/reject decision).
    Rk45 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (every component).
        atol: f64,
    },
    /// Adaptive Dormand–Prince 8(5,3) ([`Dop853`](crate::ode::Dop853)) with
    /// these tolerances and SciPy's `DOP853` settings
    /// ([`Dop853Options::scipy`](crate::ode::Dop853Options::scipy)): the
    /// high-order choice for tight tolerances. Its dense output gives the
    /// samples (three more evaluations on each step that contains a sample
    /// time, counted in the statistics).
    Dop853 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (every component).
        atol: f64,
    },
    /// Radau IIA of order 5 ([`Radau5`](crate::ode::Radau5)), the implicit
    /// method for stiff systems, with these tolerances and its Jacobian by
    /// forward differences ([`OdeSystem::jacobian`](crate::ode::OdeSystem::jacobian)'s
    /// default). The space robot is not stiff, so this is for comparison
    /// and for models that add stiff elements: at the seed tolerances it
    /// takes 18,192 steps where `Rk45` takes 3,639 (its error estimate is of
    /// third order). The statistics count its Jacobians and LU
    /// decompositions; `rhs_evaluations` excludes the evaluations inside
    /// the finite-difference Jacobians.
    Radau {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (every component).
        atol: f64,
    },
    /// Classical fixed-step RK4 with at most this step, s.
    Rk4 {
        /// Step size, s.
        dt: f64,
    },
}

/// Options of a [`SpaceRobot::simulate`] run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SimulationOptions {
    /// Integration method. Default: RK45 at the seed's tolerances (1e-8, 1e-10).
    pub method: Method,
    /// End time, s. Default 300.
    pub t_end: f64,
    /// Spacing of the output samples, s (from the dense output: it does not
    /// change the steps). Default 0.5.
    pub output_dt: f64,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        let s = Scenario::seed();
        SimulationOptions {
            method: Method::Rk45 {
                rtol: s.rtol,
                atol: s.atol,
            },
            t_end: s.t_end,
            output_dt: 0.5,
        }
    }
}

/// The state and diagnostics at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Satellite centre of mass, m, E components.
    pub position: Vector3<f64>,
    /// Satellite orientation (B to E), unit quaternion.
    #[cfg_attr(feature = "serde", serde(with = "super::quaternion_wxyz"))]
    pub orientation: UnitQuaternion<f64>,
    /// Body-fixed 1-2-3 Euler angles (φ, θ, ψ) of the orientation, rad.
    pub euler_123: (f64, f64, f64),
    /// Satellite centre-of-mass velocity, m/s, E components (u1..u3).
    pub velocity: Vector3<f64>,
    /// Satellite angular velocity, rad/s, B components (u4..u6).
    pub angular_velocity: Vector3<f64>,
    /// Yellow arm angle θy, rad.
    pub theta_y: f64,
    /// Green arm angle θz, rad.
    pub theta_z: f64,
    /// Total linear momentum, kg m/s, E components.
    pub linear_momentum: Vector3<f64>,
    /// Total angular momentum about the system centre of mass, kg m²/s, E
    /// components.
    pub angular_momentum: Vector3<f64>,
    /// Kinetic energy, J.
    pub kinetic_energy: f64,
    /// System centre of mass, m, E components.
    pub system_center_of_mass: Vector3<f64>,
}

/// The result of [`SpaceRobot::simulate`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Trajectory {
    /// Samples at `t_start + k output_dt` for k = 0, 1, ... and at `t_end`.
    pub samples: Vec<Sample>,
    /// The integrator's work counters.
    pub stats: crate::ode::Stats,
    /// Wall time of the integration alone (not of the sampling), s.
    pub integration_seconds: f64,
}

impl Trajectory {
    /// Largest relative drift `max_t |X(t) − X(0)| / |X(0)|` of the angular
    /// momentum about the system centre of mass (the absolute drift if
    /// `X(0) = 0`).
    pub fn angular_momentum_drift(&self) -> f64 {
        self.drift(|s| s.angular_momentum)
    }

    /// Largest relative drift of the total linear momentum.
    pub fn linear_momentum_drift(&self) -> f64 {
        self.drift(|s| s.linear_momentum)
    }

    fn drift(&self, f: impl Fn(&Sample) -> Vector3<f64>) -> f64 {
        max_relative_drift(self.samples.iter().map(f))
    }
}

/// `max_k |x_k − x_0| / |x_0|` over a sequence (`|x_k − x_0|` if `x_0 = 0`;
/// 0 for an empty sequence).
pub(super) fn max_relative_drift(mut values: impl Iterator<Item = Vector3<f64>>) -> f64 {
    let Some(x0) = values.next() else {
        return 0.0;
    };
    // A zero initial value (a system at rest) has only an absolute drift.
    let scale = if x0.norm() > 0.0 { x0.norm() } else { 1.0 };
    // The first value's own term, |x0 − x0| / scale = 0, is the fold's start.
    values.map(|x| (x - x0).norm() / scale).fold(0.0, f64::max)
}

impl SpaceRobot {
    /// Integrates `scenario` with `options`; see [`simulate_with_progress`](Self::simulate_with_progress).
    pub fn simulate(
        &self,
        scenario: &Scenario,
        options: &SimulationOptions,
    ) -> Result<Trajectory, Error> {
        self.simulate_with_progress(scenario, options, &mut |_| {})
    }

    /// Integrates `scenario` from its start to `options.t_end`, sampling every
    /// `options.output_dt` from the dense output, and calls `progress` with
    /// the fraction of the span done after each step.
    pub fn simulate_with_progress(
        &self,
        scenario: &Scenario,
        options: &SimulationOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Trajectory, Error> {
        let mut system = MultibodySystem::new(self.model());
        let start = std::time::Instant::now();
        let solution = self.integrate(&mut system, scenario, options, progress)?;
        let integration_seconds = start.elapsed().as_secs_f64();
        self.trajectory(&mut system, solution, integration_seconds)
    }

    /// As [`simulate_with_progress`](Self::simulate_with_progress), with du/dt
    /// from the generated code ([`SpaceRobotEquations`](super::SpaceRobotEquations),
    /// see [`crate::codegen`]) instead of the generic core: the same
    /// equations, so the same trajectory to round-off, several times faster.
    /// The samples' diagnostics come from the model as before.
    ///
    /// The generated module holds the default parameters: a robot built
    /// with other parameters or with force elements is refused with
    /// [`CodegenError::ModelMismatch`](crate::codegen::CodegenError::ModelMismatch).
    pub fn simulate_generated_with_progress(
        &self,
        scenario: &Scenario,
        options: &SimulationOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Trajectory, Error> {
        let equations = self.generated_equations()?;
        let mut generated = crate::codegen::GeneratedSystem::new(equations);
        let start = std::time::Instant::now();
        let solution = self.integrate(&mut generated, scenario, options, progress)?;
        let integration_seconds = start.elapsed().as_secs_f64();
        let mut system = MultibodySystem::new(self.model());
        self.trajectory(&mut system, solution, integration_seconds)
    }

    /// The samples of `solution` (its states at the output times).
    fn trajectory(
        &self,
        system: &mut MultibodySystem<'_>,
        solution: Solution,
        integration_seconds: f64,
    ) -> Result<Trajectory, Error> {
        let mut samples = Vec::with_capacity(solution.len());
        for (t, y) in solution.iter() {
            samples.push(self.sample(system, t, y)?);
        }
        Ok(Trajectory {
            samples,
            stats: solution.stats,
            integration_seconds,
        })
    }

    /// The integration of [`simulate_with_progress`](Self::simulate_with_progress):
    /// the solution's states `y = (q, u)` at the output times; `system` is
    /// this robot's.
    pub(super) fn integrate<S: crate::ode::OdeSystem>(
        &self,
        system: &mut S,
        scenario: &Scenario,
        options: &SimulationOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Solution, Error> {
        use crate::ode::{
            Dop853, Dop853Options, Integrator, Output, PiController, PostStep, Radau5,
            Radau5Options, Rk4, Rk4Step, Rk45, Rk45Options, StepOptions, Tolerances,
        };

        let (model, nq) = (self.model(), self.model().nq());
        let y0 = scenario.initial_state();
        let (t0, t_end) = (scenario.t_start, options.t_end);
        let span = t_end - t0;
        let mut integrator = Integrator::new()
            .output(Output::Interval(options.output_dt))
            .max_steps(10_000_000)
            .post_step(|t, y: &mut [f64]| {
                progress(((t - t0) / span).clamp(0.0, 1.0));
                // Renormalize the quaternion after every step. du/dt depends
                // on q only through q/|q|, and the quaternion rate ½ q ⊗ (0, ω)
                // scales with |q|: f at the projected state differs from the
                // cached FSAL derivative by the relative amount |q| − 1 in
                // the quaternion rates alone, the size of the projection
                // itself (the step's norm drift, far below its local error).
                // No re-evaluation is needed (hence `Projected`, not
                // `Modified`; Model::normalize_quaternions states the rule).
                model.normalize_quaternions(&mut y[..nq])?;
                Ok(PostStep::Projected)
            });
        let dim = y0.len();
        let solution = match options.method {
            Method::Rk45 { rtol, atol } => {
                let opts = Rk45Options {
                    step: StepOptions {
                        tol: Tolerances {
                            rtol,
                            atol: atol.into(),
                        },
                        ..Rk45Options::default().step
                    },
                    controller: PiController {
                        beta: 0.0,
                        ..PiController::default()
                    },
                    ..Rk45Options::default()
                };
                integrator.run(system, &mut Rk45::new(dim, opts)?, t0, &y0, t_end)?
            }
            Method::Dop853 { rtol, atol } => {
                let opts = Dop853Options::scipy(Tolerances {
                    rtol,
                    atol: atol.into(),
                });
                integrator.run(system, &mut Dop853::new(dim, opts)?, t0, &y0, t_end)?
            }
            Method::Radau { rtol, atol } => {
                let opts = Radau5Options {
                    step: StepOptions {
                        tol: Tolerances {
                            rtol,
                            atol: atol.into(),
                        },
                        ..Radau5Options::default().step
                    },
                    ..Default::default()
                };
                integrator.run(system, &mut Radau5::new(dim, opts)?, t0, &y0, t_end)?
            }
            Method::Rk4 { dt } => integrator.run(
                system,
                &mut Rk4::new(dim, Rk4Step::Size(dt))?,
                t0,
                &y0,
                t_end,
            )?,
        };
        Ok(solution)
    }

    /// The state and diagnostics at `(t, y)`; `system` is this robot's.
    pub(super) fn sample(
        &self,
        system: &mut MultibodySystem<'_>,
        t: f64,
        y: &[f64],
    ) -> Result<Sample, Error> {
        let kin = system.kinematics(t, y)?;
        let sat = self.satellite();
        // The state's own (normalized) quaternion: continuous along the
        // trajectory, unlike one re-derived from the rotation matrix.
        let (q, u) = (kin.q(), kin.u());
        let orientation =
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(q[3], q[4], q[5], q[6]));
        let angle = |b: BodyId| -> Result<f64, Error> {
            Ok(kin.joint_coordinate(b)?.map_or(0.0, |s| s.position))
        };
        Ok(Sample {
            t,
            position: kin.center_of_mass(sat)?,
            orientation,
            euler_123: crate::attitude::euler_123_from_rotation(&orientation.to_rotation_matrix()),
            velocity: Vector3::new(u[0], u[1], u[2]),
            angular_velocity: Vector3::new(u[3], u[4], u[5]),
            theta_y: angle(self.yellow_arm())?,
            theta_z: angle(self.green_arm())?,
            linear_momentum: kin.linear_momentum(),
            angular_momentum: kin.angular_momentum_about_center_of_mass(),
            kinetic_energy: kin.kinetic_energy(),
            system_center_of_mass: kin.system_center_of_mass(),
        })
    }
}
