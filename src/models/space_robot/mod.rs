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
//! # Sweeps
//! [`SpaceRobotCase`] joins [`SpaceRobotParams`] and [`Scenario`] into one
//! value to sweep or draw (masses, lengths, joint amplitudes and rates,
//! initial attitude and rates); [`SpaceRobotCase::run`] gives one
//! [`CaseSummary`] row (final state, attitude change, momentum drifts,
//! largest drive torques, work counters) and [`run_cases`] runs many on a
//! [`Batch`](crate::batch::Batch), in parallel and bit for bit as one by
//! one.
//!
//! Central gravity (point mass, gravity-gradient torques, J2) is an option:
//! [`SpaceRobot::with_force_elements`] adds
//! [`CentralGravity`](crate::gravity::CentralGravity), and
//! [`Scenario::orbit`] puts the robot on a circular orbit.
//!
//! # Serialization
//! With the cargo feature `serde`, [`SpaceRobotParams`], [`Scenario`],
//! [`Method`], [`SimulationOptions`], [`Sample`], [`SpaceRobotCase`] and
//! [`CaseSummary`] implement `Serialize` and `Deserialize`: structs as maps
//! of their field names (unknown fields are refused; the optional arm
//! masses and lengths may be left out, or `null`, for the seed's rule),
//! vectors as `[x, y, z]`, the Euler angles as `[φ, θ, ψ]`, the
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

mod case;
mod generated;
mod robot;
mod scenario;
mod simulate;

#[cfg(feature = "serde")]
mod quaternion_wxyz;

pub use case::{CaseSummary, SpaceRobotCase, run_cases};
pub use generated::SpaceRobotEquations;
pub use robot::{SpaceRobot, SpaceRobotBodies, SpaceRobotParams};
pub use scenario::Scenario;
pub use simulate::{Method, Sample, SimulationOptions, Trajectory};
