//! Motion constraints by Kane's method: closed kinematic loops, rolling
//! without slip, user constraints; dependent speeds, constraint forces and
//! the projection of a state onto the constraints.
//!
//! # The equations
//!
//! A tree [`Model`] has `n = nu()` generalized speeds `u`. A [`ConstraintSet`]
//! adds `m` velocity constraints, linear in `u`,
//!
//! ```text
//! A(q, t) u + b(q, t) = 0                                   (m rows)
//! ```
//!
//! of which `h` rows are the time derivatives of configuration
//! (holonomic) constraints `f(q, t) = 0` (a loop closure, the contact height
//! of a wheel) and the others are nonholonomic (the no-slip conditions of a
//! wheel). Differentiating once more,
//!
//! ```text
//! A du/dt + c = 0,     c = dA/dt u + db/dt    (the acceleration bias: d/dt (A u + b) at du/dt = 0)
//! ```
//!
//! Kane's treatment splits `u` into `p = n − m` independent speeds `u_i` and
//! `m` dependent speeds `u_d`, with `A_d` (the columns of the dependent
//! speeds) invertible:
//!
//! ```text
//! u_d = A_dr u_i + e,         A_dr = −A_d⁻¹ A_i,  e = −A_d⁻¹ b      (Kane & Levinson's A_sr)
//! du_d/dt = A_dr du_i/dt + g,  g = −A_d⁻¹ c
//! ```
//!
//! and the dynamical equations are, for every independent speed `r`,
//!
//! ```text
//! (F_r + F*_r) + Σ_s (F_s + F*_s) A_sr = 0        (s over the dependent speeds)
//! ```
//!
//! (Kane & Levinson, *Dynamics: Theory and Applications*, 1985, §4.4 and
//! §6.1; SymPy's `KanesMethod` with `u_dependent`). With the tree's
//! `F* = −(M du/dt + C)` and `N = [I; A_dr]` (so `du/dt = N du_i/dt + w`,
//! `w_d = g`, `w_i = 0`) they read
//!
//! ```text
//! (Nᵀ M N) du_i/dt = Nᵀ (F − C − M w)
//! ```
//!
//! where `Nᵀ M N`, the constrained mass matrix, is symmetric positive
//! definite and is solved by Cholesky. The full `du/dt` (all `n` speeds) is
//! then the unique solution of the constrained equations whatever the split,
//! so the state integrated by [`ConstrainedSystem`] is the full `(q, u)`.
//!
//! ## Choice of the dependent speeds
//!
//! By default the split is chosen at **every evaluation** by Gauss–Jordan
//! elimination of the row-equilibrated `A` with complete pivoting: each pivot
//! is the largest remaining entry, and its column becomes a dependent speed.
//! So the dependent speeds follow the configuration (a four-bar passes
//! through configurations where any fixed choice would be singular), and the
//! rank is checked at every evaluation: a relative pivot below
//! [`RANK_TOLERANCE`] means the constraints are redundant or inconsistent
//! there, and is reported as such ([`ConstraintError::Redundant`],
//! [`ConstraintError::Inconsistent`]) naming the constraint of the row.
//! Complete pivoting reveals the rank reliably in practice (column-pivoted QR
//! is more robust on contrived matrices of Kahan's kind, at twice the cost);
//! near a singular configuration (a linkage at a toggle position) the
//! multipliers grow like `1/pivot` while `du/dt` stays accurate until the
//! pivot reaches the tolerance. Alternatively name the dependent speeds with
//! [`ConstraintWorkspace::set_dependent_speeds`]; a singular `A_d` is then
//! [`ConstraintError::SingularJacobian`].
//!
//! ## Constraint forces: multipliers
//!
//! The constraint forces are the Lagrange multipliers `λ` (m values) of
//! `M du/dt = F − C + Aᵀ λ`, recovered from the dependent rows as
//! `λ = A_d⁻ᵀ (M du/dt − F + C)_d` after the solve, at the cost of one
//! `m x m` product: auxiliary speeds (Kane & Levinson §4.8) would need a
//! second kinematics pass per evaluation. Each row of a built-in constraint
//! is a velocity component of a point or an angular velocity component
//! along a known direction, so its multiplier is a force or torque component
//! along that direction: [`ConstrainedDynamics::reaction`] turns them into
//! the force and torque the constraint exerts on its first body.
//!
//! ## Drive forces of prescribed joints
//!
//! A prescribed joint has no speed, so the constraint forces on its
//! coordinate are not among `Aᵀ λ`: with `a_ij` the coefficient of the
//! prescribed rate `dq_j/dt` in row `i` (the part `Σ_j a_ij dq_j/dt` of `b`,
//! filled by the row helpers), the constraints exert `Σ_i λ_i a_ij` on it,
//! and the drive holds the coordinate against the tree's inertia and loads
//! and against that: [`ConstrainedDynamics::drive_forces`] reports
//! `τ_j = (tree's inverse dynamics at the constrained du/dt)_j − Σ_i λ_i a_ij`,
//! so that `Σ_j τ_j dq_j/dt` is the power the drives deliver (the motor
//! torque of a prescribed crank in a slider-crank, checked against virtual
//! work in `tests/constraints_drive_forces.rs`).
//!
//! ## Staying on the constraints
//!
//! The integrated equations enforce `A du/dt + c = 0`; round-off and the
//! integrator's truncation error make `f(q)` and `A u + b` drift.
//! [`ConstraintSet::project_positions`] (Newton on `f(q) = 0` with the
//! minimum-norm correction `δu = −A_hᵀ (A_h A_hᵀ)⁻¹ f`, retracted onto q
//! through the kinematic equations) and
//! [`ConstraintSet::project_speeds`] (`u ← u − Aᵀ (A Aᵀ)⁻¹ (A u + b)`)
//! remove it; [`Projector`] packages both for an
//! [`Integrator::post_step`](crate::ode::Integrator::post_step) hook.
//!
//! ## Limitations
//!
//! * The constrained mass matrix `Nᵀ M N` must be positive definite; the
//!   tree's own `M` need not be (it is never factored): a body without
//!   inertia of its own inside a loop (a coupler whose mass sits on its
//!   pin) evaluates, since the loop moves it only with bodies that have
//!   inertia. A model must still pass its build-time checks (every body
//!   has a positive mass; a rigid subtree has inertia for its joint's
//!   speeds).
//! * A configuration where the constraints lose rank (a linkage at a
//!   singular position, a wheel lying flat) is refused with a typed error,
//!   not continued through.
//! * Constraint rows are linear in the speeds; an explicit time dependence
//!   goes into `b` and its rate into the bias `c` (the user's
//!   [`Constraint`] supplies both).
//!
//! # Example: a four-bar linkage held still under gravity
//!
//! Ground pivots O = (0, 0, 0) and D = (1, 0, 0); a crank OA of 0.3 m whose
//! angle is held at 60°, a coupler AB of 1 m and a rocker DB of 0.8 m, all
//! hinged about z. The coupler and rocker form two tree branches; a ball
//! closure in the x-y plane joins their ends at B. The closure's reaction is
//! the force the rocker exerts on the coupler at B.
//!
//! ```
//! use kane::constraints::{BallClosure, ConstraintSet, ConstraintWorkspace};
//! use kane::motion::Constant;
//! use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
//! use nalgebra::{Isometry3, Vector3};
//!
//! let rod = |name: &str, len: f64| {
//!     Body::slender_rod(name, len, len, Vector3::x())?
//!         .with_center_of_mass(Vector3::new(len / 2.0, 0.0, 0.0))
//! };
//! let (a, b, c, d) = (0.3, 1.0, 0.8, 1.0);
//! let crank_angle = 60f64.to_radians();
//! let mut mb = ModelBuilder::new();
//! let crank = mb.add_body(
//!     rod("crank", a)?,
//!     Parent::Ground,
//!     Joint::revolute("O", Vector3::z()).prescribed(Constant(crank_angle)),
//! )?;
//! let coupler = mb.add_body(
//!     rod("coupler", b)?,
//!     crank,
//!     Joint::revolute("A", Vector3::z()).with_parent_placement(Isometry3::translation(a, 0.0, 0.0)),
//! )?;
//! let rocker = mb.add_body(
//!     rod("rocker", c)?,
//!     Parent::Ground,
//!     Joint::revolute("D", Vector3::z()).with_parent_placement(Isometry3::translation(d, 0.0, 0.0)),
//! )?;
//! mb.add_force(UniformGravity { acceleration: Vector3::new(0.0, -9.81, 0.0) });
//! let model = mb.build()?;
//!
//! let closure = BallClosure::new("B", coupler, Vector3::new(b, 0.0, 0.0), rocker, Vector3::new(c, 0.0, 0.0))
//!     .in_plane(Vector3::z());
//! let set = ConstraintSet::new(&model, vec![Box::new(closure)])?;
//! let mut ws = ConstraintWorkspace::new(&model, &set)?;
//!
//! // A rough guess of the coupler and rocker angles, assembled by Newton.
//! let mut q = vec![-0.5, 1.6];
//! set.project_positions(&model, &mut ws, 0.0, &mut q, 1e-13)?;
//! let mut u = vec![0.0, 0.0];
//! set.project_speeds(&model, &mut ws, 0.0, &q, &mut u)?;
//!
//! let eval = set.evaluate(&model, &mut ws, 0.0, &q, &u)?;
//! assert!(eval.udot().iter().all(|a| a.abs() < 1e-12)); // held by the crank: at rest
//! let reaction = eval.reaction(0)?.expect("ball closures define their reaction");
//! // The rocker is in equilibrium about its pivot D under its weight (0.8 kg
//! // at its midpoint) and the closure's force −λ at B.
//! let (p_b, p_d) = (reaction.point, Vector3::new(d, 0.0, 0.0));
//! let weight = Vector3::new(0.0, -9.81 * c, 0.0);
//! let moment = (p_b - p_d).cross(&-reaction.force) + ((p_b - p_d) / 2.0).cross(&weight);
//! assert!(moment.norm() < 1e-12);
//! # Ok::<(), kane::Error>(())
//! ```

mod assembly;
mod bias;
mod elimination;
mod kane;
pub(crate) mod linearization;
mod loop_closure;
mod newton;
mod reactions;
mod rolling;
mod system;
mod tangents;
mod view;
mod workspace;

use std::fmt;

use nalgebra::Vector3;

use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::{BodyId, Model};

pub use crate::error::constraint::ConstraintError;
pub(crate) use assembly::retract as retract_from;
pub use elimination::RANK_TOLERANCE;
pub use loop_closure::{BallClosure, HingeClosure};
pub use newton::MAX_NEWTON_ITERATIONS;
pub(crate) use newton::{NewtonChart, NewtonStep, NewtonStop};
pub use reactions::Reaction;
pub use rolling::RollingDisk;
pub use system::{ConstrainedSystem, Projector, START_TOLERANCE};
pub use tangents::RowTangents;
pub use view::ConstrainedDynamics;
pub use workspace::ConstraintWorkspace;

/// A motion constraint: `rows()` velocity constraints `A u + b = 0`, linear
/// in the generalized speeds.
///
/// Required: [`name`](Self::name), [`rows`](Self::rows) and
/// [`velocity_rows`](Self::velocity_rows). A holonomic constraint also
/// overrides [`holonomic_rows`](Self::holonomic_rows) and
/// [`position_error`](Self::position_error): its first `holonomic_rows()`
/// velocity rows must then be the exact time derivatives of the position
/// errors (`A_h u + b_h = df/dt`), which is what lets Newton's method use
/// them as the Jacobian. Built-ins: [`BallClosure`], [`HingeClosure`],
/// [`RollingDisk`].
///
/// Evaluations must not allocate if the constrained du/dt is to stay
/// allocation-free.
pub trait Constraint: Send + Sync + fmt::Debug {
    /// The constraint's name, used in every error about it.
    fn name(&self) -> &str;

    /// Number of velocity-constraint rows (at least 1).
    fn rows(&self) -> usize;

    /// How many of the rows (the first ones) are derivatives of position
    /// constraints `f(q, t) = 0`. Default 0: all rows nonholonomic.
    fn holonomic_rows(&self) -> usize {
        0
    }

    /// Checks the definition against the model (bodies exist, parameters
    /// valid). Called once by [`ConstraintSet::new`]. Default: nothing to check.
    fn check(&self, model: &Model) -> Result<(), ConstraintError> {
        let _ = model;
        Ok(())
    }

    /// Writes the constraint's rows of `A` (as coefficients of `u`), `b`, and
    /// the acceleration bias `c = d/dt (A u + b)` at du/dt = 0 into `rows`,
    /// which arrive zeroed, at the state of `kin`. The
    /// [`ConstraintRows::add_point_velocity`] and
    /// [`ConstraintRows::add_angular_velocity`] helpers fill all three from
    /// the partial velocity tables.
    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error>;

    /// Writes the `holonomic_rows()` position errors `f(q, t)` (in the units
    /// of the rows: m for points, rad for angles) into `out`. Default:
    /// nothing (no holonomic rows).
    fn position_error(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), Error> {
        let _ = (kin, out);
        Ok(())
    }

    /// The exact derivatives of the rows along one tangent direction of the
    /// state (a tangent coordinate of q or a speed), written into
    /// `tangents`: `∂(A u + b)/∂δq`, `∂(A a + c)/∂x` at the constrained
    /// accelerations `a`, and `∂(Aᵀ λ)/∂δq` at the multipliers `λ` (the
    /// equations and the point helper are on [`RowTangents`]). Used by the
    /// exact linearization of a constrained system
    /// ([`Linearizer::jacobian`](crate::linearize::Linearizer::jacobian)
    /// with [`JacobianMethod::Exact`](crate::JacobianMethod::Exact)).
    /// Default: refused with
    /// [`EvalError::DerivativesUnavailable`](crate::EvalError::DerivativesUnavailable)
    /// naming the constraint. The built-ins ([`BallClosure`],
    /// [`HingeClosure`], [`RollingDisk`]) implement it.
    fn row_tangents(
        &self,
        kin: &Kinematics<'_>,
        tangents: &mut RowTangents<'_>,
    ) -> Result<(), Error> {
        let _ = (kin, tangents);
        Err(crate::model::EvalError::DerivativesUnavailable {
            element: format!("constraint `{}`", self.name()),
            reason: "the constraint does not implement Constraint::row_tangents",
        }
        .into())
    }

    /// The force and torque the constraint exerts on its first body, from
    /// its multipliers `lambda` (one per row), if the constraint knows their
    /// meaning. Default `None` (the multipliers stay available through
    /// [`ConstrainedDynamics::multipliers`]).
    fn reaction(&self, kin: &Kinematics<'_>, lambda: &[f64]) -> Result<Option<Reaction>, Error> {
        let _ = (kin, lambda);
        Ok(None)
    }
}

/// Where a [`Constraint`] writes its rows: `rows` rows of `A` (each of length
/// `nu`), of `b` and of the acceleration bias `c`. Entries arrive zeroed; the
/// helpers add to them.
#[derive(Debug)]
pub struct ConstraintRows<'a> {
    nu: usize,
    a: &'a mut [f64],
    b: &'a mut [f64],
    bias: &'a mut [f64],
    /// Coefficients of the prescribed joints' rates (rows x np).
    np: usize,
    prescribed: &'a mut [f64],
    by_hand: &'a mut [bool],
    declared: &'a mut [bool],
}

impl<'a> ConstraintRows<'a> {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.b.len()
    }

    /// Row `i` of `A`: the coefficients of `u` (length `nu`). A row written
    /// by hand in a model with prescribed joints must also give its
    /// coefficients of their rates with
    /// [`prescribed_row_mut`](Self::prescribed_row_mut), or the drive
    /// forces of [`ConstrainedDynamics::drive_forces`] are refused.
    pub fn a_row_mut(&mut self, i: usize) -> &mut [f64] {
        self.by_hand[i] = true;
        &mut self.a[i * self.nu..(i + 1) * self.nu]
    }

    /// Entry `i` of `b` (the part of the constraint velocity that does not
    /// multiply `u`: from prescribed motion, or an explicit time dependence).
    /// As for [`a_row_mut`](Self::a_row_mut), a hand-written `b` needs
    /// [`prescribed_row_mut`](Self::prescribed_row_mut) for the drive forces.
    pub fn b_mut(&mut self, i: usize) -> &mut f64 {
        self.by_hand[i] = true;
        &mut self.b[i]
    }

    /// Row `i`'s coefficients `a_ij` of the prescribed joints' rates
    /// (one per prescribed joint, in body order, length
    /// [`Model::num_prescribed`]): the part `Σ_j a_ij dq_j/dt` of `b`. They
    /// are the row's partial velocities with respect to the prescribed
    /// coordinates, so `Σ_i λ_i a_ij` is the constraint's generalized force
    /// on prescribed coordinate `j`, which the drive must balance
    /// ([`ConstrainedDynamics::drive_forces`]). The helpers fill them; a
    /// row written by hand must fill them here (leave them zero if no
    /// prescribed joint moves the row's points), which also declares that
    /// it did.
    pub fn prescribed_row_mut(&mut self, i: usize) -> &mut [f64] {
        self.declared[i] = true;
        &mut self.prescribed[i * self.np..(i + 1) * self.np]
    }

    /// Entry `i` of the acceleration bias `c = d/dt (A u + b)` at du/dt = 0.
    pub fn bias_mut(&mut self, i: usize) -> &mut f64 {
        &mut self.bias[i]
    }

    /// Adds `scale · dir · v^P` to row `i`, for the body point `P` of `body`
    /// at `point` (body-frame components, m) and a direction `dir` fixed in
    /// E (E components): the partial velocities `scale · dir · v_r^P` to A,
    /// the prescribed-motion remainder to b, and `scale · dir · a^P` at
    /// du/dt = 0 to the bias. A direction that moves must add its own
    /// `d(dir)/dt · v^P` to the bias.
    pub fn add_point_velocity(
        &mut self,
        i: usize,
        kin: &Kinematics<'_>,
        body: BodyId,
        point: &Vector3<f64>,
        dir: &Vector3<f64>,
        scale: f64,
    ) -> Result<(), Error> {
        let k = kin.model.check_body(body)?;
        let p = kin.stage().position[k] + kin.stage().rotation[k] * point;
        self.add_point_velocity_rel(i, kin, k, &p, dir, scale);
        Ok(())
    }

    /// As [`add_point_velocity`](Self::add_point_velocity), for the point of
    /// `body` at `p_rel` relative to the computation origin (E components).
    pub(crate) fn add_point_velocity_rel(
        &mut self,
        i: usize,
        kin: &Kinematics<'_>,
        k: usize,
        p_rel: &Vector3<f64>,
        dir: &Vector3<f64>,
        scale: f64,
    ) {
        let d = dir * scale;
        let nu = self.nu;
        let row = &mut self.a[i * nu..(i + 1) * nu];
        bias::for_each_speed_of(kin, k, |r| {
            row[r] += d.dot(&kin.stage().partial_twist[r].velocity_at(p_rel));
        });
        self.b[i] += d.dot(&kin.stage().twist_remainder[k].velocity_at(p_rel));
        let ap = &mut self.prescribed[i * self.np..(i + 1) * self.np];
        bias::for_each_prescribed_of(kin, k, |j, axis| {
            ap[j] += d.dot(&axis.velocity_at(p_rel));
        });
        self.bias[i] += d.dot(&bias::point_bias_rel(kin, k, p_rel));
    }

    /// Adds `scale · dir · ω^k` to row `i`: the partial angular velocities of
    /// `body` along `dir` (E components, fixed in E) to A, the remainder to
    /// b and `scale · dir · α^k` at du/dt = 0 to the bias. A moving direction
    /// must add its own `d(dir)/dt · ω^k` to the bias.
    pub fn add_angular_velocity(
        &mut self,
        i: usize,
        kin: &Kinematics<'_>,
        body: BodyId,
        dir: &Vector3<f64>,
        scale: f64,
    ) -> Result<(), Error> {
        let k = kin.model.check_body(body)?;
        let d = dir * scale;
        let nu = self.nu;
        let row = &mut self.a[i * nu..(i + 1) * nu];
        bias::for_each_speed_of(kin, k, |r| {
            row[r] += d.dot(&kin.stage().partial_twist[r].ang);
        });
        self.b[i] += d.dot(&kin.stage().twist_remainder[k].ang);
        let ap = &mut self.prescribed[i * self.np..(i + 1) * self.np];
        bias::for_each_prescribed_of(kin, k, |j, axis| {
            ap[j] += d.dot(&axis.ang);
        });
        self.bias[i] += d.dot(&kin.stage().frame_bias_acceleration[k].ang);
        Ok(())
    }
}

/// The constraints of one model, with their row layout.
///
/// Rows are numbered constraint by constraint in the order given; within a
/// constraint its holonomic rows come first.
#[derive(Debug)]
pub struct ConstraintSet {
    pub(crate) constraints: Vec<Box<dyn Constraint>>,
    /// First row of each constraint, and the total at the end.
    pub(crate) row_offset: Vec<usize>,
    /// Global row index of each holonomic row, in order.
    pub(crate) holonomic: Vec<usize>,
    /// Owning constraint of each row.
    pub(crate) row_owner: Vec<usize>,
    pub(crate) model_id: u64,
    pub(crate) nu: usize,
    pub(crate) id: u64,
}

static NEXT_SET_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

impl ConstraintSet {
    /// The set of `constraints` on `model`.
    ///
    /// Errors ([`Error::Constraint`]): a constraint with no rows, more
    /// holonomic rows than rows, bodies not in the model, more rows in total
    /// than speeds ([`ConstraintError::InvalidDefinition`]).
    pub fn new(
        model: &Model,
        constraints: Vec<Box<dyn Constraint>>,
    ) -> Result<ConstraintSet, Error> {
        let mut row_offset = Vec::with_capacity(constraints.len() + 1);
        let mut holonomic = Vec::new();
        let mut row_owner = Vec::new();
        let mut m = 0;
        for (k, c) in constraints.iter().enumerate() {
            let invalid = |reason: String| ConstraintError::InvalidDefinition {
                constraint: c.name().to_owned(),
                reason,
            };
            c.check(model)?;
            if c.rows() == 0 {
                return Err(invalid("a constraint needs at least one row".into()).into());
            }
            if c.holonomic_rows() > c.rows() {
                return Err(invalid(format!(
                    "{} holonomic rows declared of {} rows",
                    c.holonomic_rows(),
                    c.rows()
                ))
                .into());
            }
            if constraints[..k].iter().any(|o| o.name() == c.name()) {
                return Err(invalid("two constraints have this name".into()).into());
            }
            row_offset.push(m);
            holonomic.extend(m..m + c.holonomic_rows());
            row_owner.extend(std::iter::repeat_n(k, c.rows()));
            m += c.rows();
        }
        row_offset.push(m);
        if m > model.nu() {
            let name = constraints.last().map_or("", |c| c.name()).to_owned();
            return Err(ConstraintError::InvalidDefinition {
                constraint: name,
                reason: format!(
                    "the constraints have {m} rows in total but the model has only {} speeds",
                    model.nu()
                ),
            }
            .into());
        }
        Ok(ConstraintSet {
            constraints,
            row_offset,
            holonomic,
            row_owner,
            model_id: model.id,
            nu: model.nu(),
            id: NEXT_SET_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        })
    }

    /// Number of velocity-constraint rows `m`.
    pub fn rows(&self) -> usize {
        *self.row_offset.last().unwrap_or(&0)
    }

    /// Number of holonomic rows `h` (position constraints).
    pub fn holonomic_rows(&self) -> usize {
        self.holonomic.len()
    }

    /// Number of independent speeds `p = nu − m` (which ones they are at a
    /// state: [`ConstrainedDynamics::independent_speeds`]).
    pub fn num_independent_speeds(&self) -> usize {
        self.nu - self.rows()
    }

    /// Number of independent speeds `p = nu − m`.
    #[deprecated(
        note = "use `num_independent_speeds`: `independent_speeds` names the list of speeds (`ConstrainedDynamics::independent_speeds`, `Linearizer::independent_speeds`)"
    )]
    pub fn independent_speeds(&self) -> usize {
        self.num_independent_speeds()
    }

    /// The constraints, in order.
    pub fn constraints(&self) -> impl Iterator<Item = &dyn Constraint> {
        self.constraints.iter().map(|c| c.as_ref())
    }

    /// Range of constraint `k`'s rows among all rows.
    pub fn row_range(&self, k: usize) -> Option<std::ops::Range<usize>> {
        (k + 1 < self.row_offset.len()).then(|| self.row_offset[k]..self.row_offset[k + 1])
    }

    /// Index of the constraint named `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.constraints.iter().position(|c| c.name() == name)
    }

    /// Name and local row of global row `row` (for error messages).
    pub(crate) fn owner(&self, row: usize) -> (String, usize) {
        let k = self.row_owner[row];
        (
            self.constraints[k].name().to_owned(),
            row - self.row_offset[k],
        )
    }

    pub(crate) fn check_model(&self, model: &Model) -> Result<(), Error> {
        if self.model_id != model.id {
            return Err(ConstraintError::Mismatch.into());
        }
        Ok(())
    }
}
