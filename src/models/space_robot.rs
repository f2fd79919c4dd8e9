//! The three-body space robot: a satellite with two arms whose joint angles
//! are prescribed functions of time, free-floating with no external forces.
//!
//! It is built through the public core API like any user model: the generic
//! Kane core derives its equations of motion; nothing here is hand-derived.
//!
//! # The model
//! - Satellite: box `L x L/5 x L/5`, mass `M`, frame B at its centre of mass,
//!   `b1` along the long side; inertia `M L² diag(1/150, 13/150, 13/150)`.
//!   Free joint to the inertial frame E: `q = (r_B, quaternion)`,
//!   `u1..u3` the velocity of B (E components), `u4..u6` the angular velocity
//!   of B (B components).
//! - Yellow arm: slender rod, length `L`, mass `M/4`, hinged at
//!   `r_BM = (L/2) b1` about `b2`, angle `θy(t) = θy0 sin(Ωy t)`; at `θy = 0`
//!   it points along `−b1`, in general along `(−cos θy, 0, sin θy)`.
//! - Green arm: slender rod, length `L`, mass `M/4`, hinged at
//!   `r_BN = −(L/2) b1 + (L/10) b2` about `b3`, angle
//!   `θz(t) = θz0 (1 − cos(Ωz t))`; it points along `(cos θz, sin θz, 0)`.
//!
//! # Where the seed document is wrong, and what the crate does instead
//! The scenario comes from a graduate assignment (Kane's method, MATLAB
//! `ode45`). Its kinematics (II.14–II.25) are right; the following are not,
//! so a comparison with its figures will differ:
//! 1. Satellite inertia: the seed writes `1/125`, `13/125`; a box
//!    `L x L/5 x L/5` has `M L² diag(1/150, 13/150, 13/150)`.
//! 2. Arm inertia: the seed uses `M L²/12` for arms of mass `M/4`, and
//!    constant tensors for rods along `b2`/`b3`. The arms have `(M/4) L²/12`
//!    and lie along `(−cos θy, 0, sin θy)` and `(cos θz, sin θz, 0)`, so their
//!    tensors in B change with the joint angles.
//! 3. Translation: the seed drops the arms' accelerations from `F1*..F3*` and
//!    sets `du1/dt = du2/dt = du3/dt = 0`. The satellite's centre of mass does
//!    not move uniformly; the *system's* does.
//! 4. Kinematic equations: the seed's code sets `dq4..6/dt = u4..6`; the true
//!    relation inverts (II.14), singular at `θ = ±90°`, and the scenario starts
//!    6° from it. The crate keeps attitude as a unit quaternion.
//! 5. The seed's code integrates Euler rates as if they were `du/dt`,
//!    multiplies the right-hand side by `E` instead of solving `E du/dt = rhs`,
//!    sets `E(3,1) = E(3,2) = 0`, and has typos (`gamma_delta`, `beta²/300`;
//!    (II.45) defines `γ` and `δ` identically, `δ` should be `1 − cos θy`).
//! 6. Verification: the seed's "angular momentum" is `(I1 + I2 + I3)` times
//!    three state entries, with the wrong inertias, without the arms' offsets
//!    and relative rates, and in body components (which a conserved vector
//!    does not keep constant). Its Table 1 proves nothing. The crate checks
//!    the total angular momentum about the system centre of mass in inertial
//!    components, and the total linear momentum.
//! 7. Initial angular velocity: the seed's table prints 0.045, its code 0.45
//!    and reads the numbers as Euler-angle rates; the scenario uses the code's
//!    numbers as body angular velocity components `(u4, u5, u6)`.
//! 8. Units: SI throughout (the seed labels positions in km). No gravity, as
//!    in the seed.
//!
//! Central gravity (point mass, gravity-gradient torques, J2) is an option:
//! [`SpaceRobot::with_force_elements`] adds
//! [`CentralGravity`](crate::gravity::CentralGravity), and
//! [`Scenario::orbit`] puts the robot on a circular orbit.
//!
//! # Serialization
//! With the cargo feature `serde`, [`SpaceRobotParams`], [`Scenario`],
//! [`Method`], [`SimulationOptions`] and [`Sample`] implement `Serialize` and
//! `Deserialize`: structs as maps of their field names (unknown fields are
//! refused), vectors as `[x, y, z]`, the Euler angles as `[φ, θ, ψ]`, the
//! method as `{"rk45": {"rtol": .., "atol": ..}}` or `{"rk4": {"dt": ..}}`,
//! and quaternions scalar-first as `[w, x, y, z]`, the crate's convention
//! (not nalgebra's own `[x, y, z, w]`). A quaternion read back must be unit to
//! 1e-9 (`| |q| − 1 | ≤ 1e-9`, which ten significant digits of text keep) and
//! is then renormalized, unless it is unit to round-off already, so that a
//! written quaternion reads back bit for bit; any other is refused.
//!
//! ```
//! use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
//! use kane::Workspace;
//! let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
//! let scenario = Scenario::seed();
//! let mut ws = Workspace::new(robot.model());
//! let kin = robot.model().kinematics(&mut ws, 0.0, &scenario.initial_q(), &scenario.initial_u())?;
//! // SPACE_ROBOT.md: kinetic energy at t = 0 is 77.96217729250338 J.
//! assert!((kin.kinetic_energy() - 77.96217729250338).abs() < 1e-12);
//! # Ok::<(), kane::Error>(())
//! ```

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::attitude::quaternion_from_euler_123;
use crate::error::Error;
use crate::model::BuildError;
use crate::model::{Body, BodyId, Joint, Model, ModelBuilder, Parent};
use crate::motion::{OneMinusCos, Sinusoid};

/// Physical parameters of the space robot. `Default` gives the seed's values.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SpaceRobotParams {
    /// Satellite mass `M`, kg (each arm has `M/4`). Default 5.
    pub satellite_mass: f64,
    /// Length `L`, m: satellite long side and arm length. Default 1.
    pub length: f64,
    /// Yellow arm amplitude `θy0`, rad. Default 20° = 20π/180 exactly.
    pub yellow_amplitude: f64,
    /// Yellow arm angular frequency `Ωy`, rad/s. Default 1.5.
    pub yellow_frequency: f64,
    /// Green arm amplitude `θz0`, rad. Default −10° = −10π/180 exactly.
    pub green_amplitude: f64,
    /// Green arm angular frequency `Ωz`, rad/s. Default 0.8.
    pub green_frequency: f64,
}

impl Default for SpaceRobotParams {
    fn default() -> Self {
        SpaceRobotParams {
            satellite_mass: 5.0,
            length: 1.0,
            yellow_amplitude: 20.0f64.to_radians(),
            yellow_frequency: 1.5,
            green_amplitude: (-10.0f64).to_radians(),
            green_frequency: 0.8,
        }
    }
}

/// The ids of the space robot's three bodies, handed to the `add` callback
/// of [`SpaceRobot::with_force_elements`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpaceRobotBodies {
    /// The satellite (B).
    pub satellite: BodyId,
    /// The yellow arm (hinge about b2).
    pub yellow_arm: BodyId,
    /// The green arm (hinge about b3).
    pub green_arm: BodyId,
}

/// The built space robot: the model and the ids of its three bodies.
#[derive(Debug, Clone)]
pub struct SpaceRobot {
    model: Model,
    params: SpaceRobotParams,
    satellite: BodyId,
    yellow_arm: BodyId,
    green_arm: BodyId,
}

impl SpaceRobot {
    /// Builds the model. Errors name the parameter if a mass or length is not
    /// positive and finite.
    pub fn new(params: &SpaceRobotParams) -> Result<SpaceRobot, Error> {
        SpaceRobot::with_force_elements(params, |_, _| Ok(()))
    }

    /// Builds the model with extra force elements: once the three bodies are
    /// in, `add` is called with the builder and their ids and may add any
    /// force elements (central gravity, joint motors, ...). With an `add`
    /// that adds nothing this is [`SpaceRobot::new`].
    ///
    /// ```
    /// use kane::gravity::CentralGravity;
    /// use kane::models::space_robot::{SpaceRobot, SpaceRobotParams};
    /// let robot = SpaceRobot::with_force_elements(&SpaceRobotParams::default(), |b, _| {
    ///     b.add_force(CentralGravity::earth());
    ///     Ok(())
    /// })?;
    /// assert_eq!(robot.model().force_elements().len(), 1);
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn with_force_elements(
        params: &SpaceRobotParams,
        add: impl FnOnce(&mut ModelBuilder, &SpaceRobotBodies) -> Result<(), Error>,
    ) -> Result<SpaceRobot, Error> {
        let (m, l) = (params.satellite_mass, params.length);
        if !(m.is_finite() && m > 0.0) {
            return Err(Error::Build(BuildError::InvalidParameter {
                context: "space robot".into(),
                name: "satellite_mass",
                value: m,
                reason: "must be finite and positive",
            }));
        }
        if !(l.is_finite() && l > 0.0) {
            return Err(Error::Build(BuildError::InvalidParameter {
                context: "space robot".into(),
                name: "length",
                value: l,
                reason: "must be finite and positive",
            }));
        }
        for (name, value) in [
            ("yellow_amplitude", params.yellow_amplitude),
            ("yellow_frequency", params.yellow_frequency),
            ("green_amplitude", params.green_amplitude),
            ("green_frequency", params.green_frequency),
        ] {
            if !value.is_finite() {
                return Err(Error::Build(BuildError::InvalidParameter {
                    context: "space robot".into(),
                    name,
                    value,
                    reason: "must be finite",
                }));
            }
        }
        let mut b = ModelBuilder::new();
        let satellite = b.add_body(
            Body::cuboid("satellite", m, Vector3::new(l, l / 5.0, l / 5.0))?,
            Parent::Ground,
            Joint::free("satellite"),
        )?;
        // Each arm's frame turns with its joint; the rod lies along −x
        // (yellow) or +x (green) of that frame.
        let yellow = Body::slender_rod("yellow arm", m / 4.0, l, Vector3::x())?
            .with_center_of_mass(Vector3::new(-l / 2.0, 0.0, 0.0))?;
        let yellow_arm = b.add_body(
            yellow,
            satellite,
            Joint::revolute("yellow hinge", Vector3::y())
                .with_parent_placement(Isometry3::translation(l / 2.0, 0.0, 0.0))
                .prescribed(Sinusoid::new(
                    params.yellow_amplitude,
                    params.yellow_frequency,
                )),
        )?;
        let green = Body::slender_rod("green arm", m / 4.0, l, Vector3::x())?
            .with_center_of_mass(Vector3::new(l / 2.0, 0.0, 0.0))?;
        let green_arm = b.add_body(
            green,
            satellite,
            Joint::revolute("green hinge", Vector3::z())
                .with_parent_placement(Isometry3::translation(-l / 2.0, l / 10.0, 0.0))
                .prescribed(OneMinusCos {
                    amplitude: params.green_amplitude,
                    angular_frequency: params.green_frequency,
                }),
        )?;
        add(
            &mut b,
            &SpaceRobotBodies {
                satellite,
                yellow_arm,
                green_arm,
            },
        )?;
        Ok(SpaceRobot {
            model: b.build()?,
            params: *params,
            satellite,
            yellow_arm,
            green_arm,
        })
    }

    /// The multibody model: `q = (x, y, z, qw, qx, qy, qz)`, `u = (u1..u6)`.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &SpaceRobotParams {
        &self.params
    }

    /// The satellite body (B).
    pub fn satellite(&self) -> BodyId {
        self.satellite
    }

    /// The yellow arm (hinge about b2).
    pub fn yellow_arm(&self) -> BodyId {
        self.yellow_arm
    }

    /// The green arm (hinge about b3).
    pub fn green_arm(&self) -> BodyId {
        self.green_arm
    }
}

/// The seed's simulation scenario (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Scenario {
    /// Satellite centre of mass at t = 0, m, E components.
    pub initial_position: Vector3<f64>,
    /// Satellite orientation at t = 0 (maps B components to E components).
    #[cfg_attr(feature = "serde", serde(with = "quaternion_wxyz"))]
    pub initial_orientation: UnitQuaternion<f64>,
    /// Satellite centre-of-mass velocity at t = 0, m/s, E components (u1..u3).
    pub initial_velocity: Vector3<f64>,
    /// Satellite angular velocity at t = 0, rad/s, B components (u4..u6).
    pub initial_angular_velocity: Vector3<f64>,
    /// Start time, s.
    pub t_start: f64,
    /// End time of the seed's run, s. [`SpaceRobot::simulate`] integrates to
    /// [`SimulationOptions::t_end`], whose default is this value.
    pub t_end: f64,
    /// Relative tolerance of the seed's `ode45` (the default of
    /// [`SimulationOptions::method`]).
    pub rtol: f64,
    /// Absolute tolerance of the seed's `ode45` (the default of
    /// [`SimulationOptions::method`]).
    pub atol: f64,
}

impl Scenario {
    /// The seed's scenario: r_B(0) = (5681, 3161, 4437) km, body 1-2-3 angles
    /// (45°, −84°, 6°), v = (2, 4, 1) m/s, ω = (0.45, 0.03, −0.02) rad/s in
    /// B, 0 to 300 s, RelTol 1e-8, AbsTol 1e-10.
    pub fn seed() -> Scenario {
        Scenario {
            initial_position: Vector3::new(5681e3, 3161e3, 4437e3),
            initial_orientation: quaternion_from_euler_123(
                45.0f64.to_radians(),
                (-84.0f64).to_radians(),
                6.0f64.to_radians(),
            ),
            initial_velocity: Vector3::new(2.0, 4.0, 1.0),
            initial_angular_velocity: Vector3::new(0.45, 0.03, -0.02),
            t_start: 0.0,
            t_end: 300.0,
            rtol: 1e-8,
            atol: 1e-10,
        }
    }

    /// The seed's robot in a circular orbit about a central body with
    /// gravitational parameter `mu` (m³/s², e.g.
    /// [`EARTH_MU`](crate::gravity::EARTH_MU)) centred at the inertial origin:
    /// the seed's position r0, attitude, body rates, arm motions and
    /// tolerances, and the satellite's velocity `sqrt(μ/|r0|)` along the
    /// direction of the seed's velocity with its component along r0 removed
    /// (so in the plane of r0 and the seed's velocity, perpendicular to r0).
    /// `t_end` is one Kepler period `2π sqrt(|r0|³/μ)` (6949.5 s for the
    /// Earth). The *satellite's* centre of mass is on the circular orbit: the
    /// system's centre of mass differs from it by the arms' offsets and
    /// rates (~0.1 m and ~0.1 m/s), so the system's orbit has an
    /// eccentricity of order 1e-5.
    ///
    /// Errors: `mu` not finite and positive.
    pub fn orbit(mu: f64) -> Result<Scenario, Error> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(Error::Build(BuildError::InvalidParameter {
                context: "space robot orbit scenario".into(),
                name: "mu",
                value: mu,
                reason: "must be finite and positive",
            }));
        }
        let seed = Scenario::seed();
        let r0 = seed.initial_position;
        let r_hat = r0.normalize();
        let v = seed.initial_velocity;
        let along = (v - r_hat * v.dot(&r_hat)).normalize();
        let r = r0.norm();
        Ok(Scenario {
            initial_velocity: along * (mu / r).sqrt(),
            t_end: 2.0 * std::f64::consts::PI * (r * r * r / mu).sqrt(),
            ..seed
        })
    }

    /// `q` at t = 0: position then quaternion (w, x, y, z).
    pub fn initial_q(&self) -> Vec<f64> {
        let p = &self.initial_position;
        let q = self.initial_orientation.quaternion();
        vec![p.x, p.y, p.z, q.w, q.i, q.j, q.k]
    }

    /// `u` at t = 0: (u1..u6).
    pub fn initial_u(&self) -> Vec<f64> {
        let v = &self.initial_velocity;
        let w = &self.initial_angular_velocity;
        vec![v.x, v.y, v.z, w.x, w.y, w.z]
    }

    /// The full state `y = (q, u)` at t = 0.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut y = self.initial_q();
        y.extend(self.initial_u());
        y
    }
}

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
    #[cfg_attr(feature = "serde", serde(with = "quaternion_wxyz"))]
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
        let Some(first) = self.samples.first() else {
            return 0.0;
        };
        let x0 = f(first);
        // A zero initial value (a system at rest) has only an absolute drift.
        let scale = if x0.norm() > 0.0 { x0.norm() } else { 1.0 };
        self.samples
            .iter()
            .map(|s| (f(s) - x0).norm() / scale)
            .fold(0.0, f64::max)
    }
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
        use crate::ode::{
            Dop853, Dop853Options, Integrator, Output, PiController, PostStep, Radau5,
            Radau5Options, Rk4, Rk4Step, Rk45, Rk45Options, StepOptions, Tolerances,
        };
        use crate::system::MultibodySystem;

        let mut system = MultibodySystem::new(&self.model);
        let (model, nq) = (&self.model, self.model.nq());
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
                integrator.run(&mut system, &mut Rk45::new(dim, opts)?, t0, &y0, t_end)?
            }
            Method::Dop853 { rtol, atol } => {
                let opts = Dop853Options::scipy(Tolerances {
                    rtol,
                    atol: atol.into(),
                });
                integrator.run(&mut system, &mut Dop853::new(dim, opts)?, t0, &y0, t_end)?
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
                };
                integrator.run(&mut system, &mut Radau5::new(dim, opts)?, t0, &y0, t_end)?
            }
            Method::Rk4 { dt } => integrator.run(
                &mut system,
                &mut Rk4::new(dim, Rk4Step::Size(dt))?,
                t0,
                &y0,
                t_end,
            )?,
        };
        drop(integrator);
        let mut samples = Vec::with_capacity(solution.len());
        for (t, y) in solution.iter() {
            samples.push(self.sample(&mut system, t, y)?);
        }
        Ok(Trajectory {
            samples,
            stats: solution.stats,
        })
    }

    /// The state and diagnostics at `(t, y)`; `system` is this robot's.
    fn sample(
        &self,
        system: &mut crate::system::MultibodySystem<'_>,
        t: f64,
        y: &[f64],
    ) -> Result<Sample, Error> {
        let kin = system.kinematics(t, y)?;
        let sat = self.satellite;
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
            theta_y: angle(self.yellow_arm)?,
            theta_z: angle(self.green_arm)?,
            linear_momentum: kin.linear_momentum(),
            angular_momentum: kin.angular_momentum_about_center_of_mass(),
            kinetic_energy: kin.kinetic_energy(),
            system_center_of_mass: kin.system_center_of_mass(),
        })
    }
}

/// Serde form of a unit quaternion: `[w, x, y, z]`, scalar first (see the
/// module docs, "Serialization").
#[cfg(feature = "serde")]
mod quaternion_wxyz {
    use nalgebra::{Quaternion, UnitQuaternion};
    use serde::{Deserialize, Deserializer, Serialize, Serializer, de::Error as _};

    /// Largest `| |q| − 1 |` accepted on reading.
    const UNIT_TOLERANCE: f64 = 1e-9;

    pub fn serialize<S: Serializer>(q: &UnitQuaternion<f64>, s: S) -> Result<S::Ok, S::Error> {
        [q.w, q.i, q.j, q.k].serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<UnitQuaternion<f64>, D::Error> {
        let [w, x, y, z] = <[f64; 4]>::deserialize(d)?;
        let q = Quaternion::new(w, x, y, z);
        let norm = q.norm();
        let unit = norm.is_finite() && (norm - 1.0).abs() <= UNIT_TOLERANCE;
        if !unit {
            return Err(D::Error::custom(format!(
                "quaternion [w, x, y, z] = [{w}, {x}, {y}, {z}] has norm {norm}, not 1 (to {UNIT_TOLERANCE:e})"
            )));
        }
        // Unit to round-off (as written by `serialize`): kept bit for bit.
        if (norm - 1.0).abs() <= 4.0 * f64::EPSILON {
            Ok(UnitQuaternion::new_unchecked(q))
        } else {
            Ok(UnitQuaternion::new_normalize(q))
        }
    }
}
