//! Linearization of the (constrained) equations of motion about an
//! operating point: `dx/dt ≈ A δx + B δτ` in the independent coordinates
//! and speeds, for chosen generalized-force inputs.
//!
//! # The state
//!
//! Coordinates are perturbed in the tangent space of the configuration,
//! one direction per generalized speed: `q(ξ) = q₀ ⊕ ξ` adds `ξ_r` to joint
//! angles, displacements and free translations and turns quaternions by
//! `q₀ ⊗ exp(ξ_ω / 2)` (ξ_ω in the joint's child-side frame, like its
//! angular velocity); a planar joint's `(ξ_x, ξ_y, ξ_θ)` move it by the
//! exponential of SE(2), the motion at those speeds for a unit time. The
//! `h` holonomic constraints remove `h` of these
//! directions: the **independent coordinates** `ξ_i` (nu − h of them) are
//! set, the dependent ones are solved from `f(q₀ ⊕ ξ) = 0` by Newton's
//! method. Of the speeds, the **independent speeds** `u_i` (nu − m) are set
//! and the dependent ones solved from `A u + b = 0`. The state is
//! `x = (ξ_i, u_i)` and
//!
//! ```text
//! dx/dt = g(x, τ) = (dξ_i/dt, du_i/dt),   dξ/dt = u  (angles, translations),
//! dξ_ω/dt = J_r(ξ_ω)⁻¹ ω,   J_r⁻¹(θ) = 1 + ½[θ]× + (1/θ² − (1 + cos θ)/(2 θ sin θ)) [θ]×²
//! planar: dξ_θ/dt = ω,  dρ/dt = g v − ω h ρ   (ρ = ξ_x + i ξ_y, v = v_x + i v_y,
//!         g = (ξ_θ/2) cot(ξ_θ/2) + i ξ_θ/2,  h = (g − 1)/ξ_θ)
//! ```
//!
//! with du_i/dt from Kane's equations with dependent speeds
//! ([`crate::constraints`]) and `τ` generalized forces added on the named
//! input speeds. Choose the independent coordinates and speeds (e.g. a
//! bicycle's lean, steer and rear-wheel rate), or let the pivoted
//! factorization of the constraint Jacobian choose them.
//!
//! # Example
//!
//! A compound pendulum closed to the ground by a hinge, as a free body: six
//! tangent directions and six speeds, five holonomic rows; one coordinate
//! and one speed remain, with `ω² = m g d / I_O` about the hanging
//! equilibrium (a sphere of radius r on an arm d: `I_O = 2/5 m r² + m d²`).
//!
//! ```
//! use kane::constraints::{ConstraintSet, HingeClosure};
//! use kane::linearize::Linearizer;
//! use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
//! use nalgebra::{UnitQuaternion, Vector3};
//!
//! let (m, d, r) = (2.0, 0.4, 0.1);
//! let body = Body::sphere("bob", m, r)?.with_center_of_mass(Vector3::new(d, 0.0, 0.0))?;
//! let i_o = 0.4 * m * r * r + m * d * d;
//! let mut mb = ModelBuilder::new();
//! let b = mb.add_body(body, Parent::Ground, Joint::free("free"))?;
//! mb.add_force(UniformGravity { acceleration: Vector3::new(0.0, -9.81, 0.0) });
//! let model = mb.build()?;
//! let hinge = HingeClosure::to_ground("pivot", b, Vector3::zeros(), Vector3::z(), Vector3::zeros(), Vector3::z());
//! let set = ConstraintSet::new(&model, vec![Box::new(hinge)])?;
//!
//! // Hanging: the body's x axis points down.
//! let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -std::f64::consts::FRAC_PI_2);
//! let q = [0.0, 0.0, 0.0, r.w, r.i, r.j, r.k];
//! let lm = Linearizer::new(&model, &set)?.inputs(&[5]).linearize(0.0, &q, &[0.0; 6])?;
//! let omega = (m * 9.81 * d / i_o).sqrt();
//! let ev = lm.eigenvalues();
//! assert!((ev[1].im - omega).abs() < 1e-10 * omega && ev[1].re.abs() < 1e-10);
//! // B: a unit torque about z accelerates the rotation by 1 / I_O.
//! assert!((lm.b[(1, 0)] - 1.0 / i_o).abs() < 1e-12);
//! # Ok::<(), kane::Error>(())
//! ```
//!
//! # Accuracy
//!
//! `A = ∂g/∂x` by central differences, Richardson-extrapolated twice
//! (steps h, h/2, h/4 with `h = step · max(1, |x_j|)`): the truncation error
//! is O(h⁶) and the round-off error O(ε/h), about 1e-12 relative at the
//! default `step = 1e-2` on smooth problems (the speed columns are exact up
//! to round-off: g is quadratic in the speeds). `B` is exact: g is affine in
//! τ, and its columns are differences at τ = 0 and τ = e_k. Measured: the
//! eigenvalues of a pendulum closed by a hinge to the ground to 1e-12
//! relative (tests/linearize.rs), the Whipple bicycle's to about 1e-11 of the
//! benchmark values (tests/whipple_bicycle.rs).
//!
//! [`Linearizer::jacobian`] with [`JacobianMethod::Exact`] forms `A`
//! exactly instead, with or without constraints: the bicycle's eigenvalues
//! then agree with those of the benchmark's published matrices to 6.5e-13
//! over 0-10 m/s (Richardson's: 4.7e-12;
//! tests/linearize_exact_constrained/).

use nalgebra::{Complex, DMatrix};

use crate::constraints::{
    ConstraintError, ConstraintSet, ConstraintWorkspace, NewtonChart, NewtonStep, NewtonStop,
    RANK_TOLERANCE,
};
use crate::derivatives::JacobianMethod;
use crate::error::Error;
use crate::model::EvalError;
use crate::model::{Model, check_len};

/// Linearizes a model under a constraint set (possibly empty) about an
/// operating point. See the [module docs](self).
#[derive(Debug)]
pub struct Linearizer<'m> {
    model: &'m Model,
    set: SetRef<'m>,
    ws: ConstraintWorkspace,
    coordinates: Option<Vec<usize>>,
    speeds: Option<Vec<usize>>,
    inputs: Vec<usize>,
    step: f64,
    jacobian: JacobianMethod,
}

/// The constraint set of a [`Linearizer`]: the user's, or its own empty one.
#[derive(Debug)]
enum SetRef<'m> {
    Borrowed(&'m ConstraintSet),
    Empty(Box<ConstraintSet>),
}

impl std::ops::Deref for SetRef<'_> {
    type Target = ConstraintSet;
    fn deref(&self) -> &ConstraintSet {
        match self {
            SetRef::Borrowed(set) => set,
            SetRef::Empty(set) => set,
        }
    }
}

/// The linearized equations `d(δx)/dt = A δx + B δτ` about an operating
/// point, with `x = (ξ_i, u_i)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// State matrix (n_x x n_x), n_x = `coordinates.len() + speeds.len()`.
    pub a: DMatrix<f64>,
    /// Input matrix (n_x x `inputs.len()`).
    pub b: DMatrix<f64>,
    /// The independent coordinates: tangent directions, as speed indices.
    pub coordinates: Vec<usize>,
    /// The independent speeds (speed indices).
    pub speeds: Vec<usize>,
    /// The input speeds: column k of B is the response to a unit
    /// generalized force on speed `inputs[k]`.
    pub inputs: Vec<usize>,
}

impl LinearModel {
    /// Eigenvalues of `A`, sorted by real part, then imaginary part (1/s).
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        let mut e: Vec<Complex<f64>> = self.a.complex_eigenvalues().iter().copied().collect();
        e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        e
    }

    /// Row/column of the state belonging to independent coordinate `r`
    /// (a speed index), if it is one.
    pub fn coordinate_index(&self, r: usize) -> Option<usize> {
        self.coordinates.iter().position(|&c| c == r)
    }

    /// Row/column of the state belonging to independent speed `r`.
    pub fn speed_index(&self, r: usize) -> Option<usize> {
        self.speeds
            .iter()
            .position(|&c| c == r)
            .map(|i| i + self.coordinates.len())
    }

    /// The submatrix of `A` on the state indices `idx` (rows and columns).
    pub fn a_sub(&self, idx: &[usize]) -> DMatrix<f64> {
        DMatrix::from_fn(idx.len(), idx.len(), |i, j| self.a[(idx[i], idx[j])])
    }
}

impl<'m> Linearizer<'m> {
    /// A linearizer for `model` under `set`, with automatic choices, no
    /// inputs and the default step 1e-2.
    pub fn new(model: &'m Model, set: &'m ConstraintSet) -> Result<Linearizer<'m>, Error> {
        Ok(Linearizer {
            model,
            set: SetRef::Borrowed(set),
            ws: ConstraintWorkspace::new(model, set)?,
            coordinates: None,
            speeds: None,
            inputs: Vec::new(),
            step: 1e-2,
            jacobian: JacobianMethod::FiniteDifference,
        })
    }

    /// A linearizer for `model` without constraints (its state is the
    /// model's own: all coordinates and speeds are independent), with the
    /// defaults of [`new`](Self::new): the same as `new` with an empty
    /// [`ConstraintSet`], which it holds itself.
    pub fn unconstrained(model: &'m Model) -> Result<Linearizer<'m>, Error> {
        let set = Box::new(ConstraintSet::new(model, Vec::new())?);
        Ok(Linearizer {
            model,
            ws: ConstraintWorkspace::new(model, &set)?,
            set: SetRef::Empty(set),
            coordinates: None,
            speeds: None,
            inputs: Vec::new(),
            step: 1e-2,
            jacobian: JacobianMethod::FiniteDifference,
        })
    }

    /// Names the independent coordinates (tangent directions as speed
    /// indices; `nu − h` of them).
    pub fn independent_coordinates(mut self, coordinates: &[usize]) -> Linearizer<'m> {
        self.coordinates = Some(coordinates.to_vec());
        self
    }

    /// Names the independent speeds (`nu − m` of them).
    pub fn independent_speeds(mut self, speeds: &[usize]) -> Linearizer<'m> {
        self.speeds = Some(speeds.to_vec());
        self
    }

    /// The speeds on which unit generalized forces are the inputs (joint
    /// torques of revolute joints, forces of prismatic ones).
    pub fn inputs(mut self, inputs: &[usize]) -> Linearizer<'m> {
        self.inputs = inputs.to_vec();
        self
    }

    /// The relative finite-difference step (default 1e-2; see the module
    /// docs for the error it gives). It must lie in the open interval
    /// (0, 1): zero (which would divide 0 by 0), a negative step, one of 1 or
    /// more, or NaN is refused by [`linearize`](Self::linearize) with
    /// [`EvalError::InvalidParameter`] naming `step`.
    pub fn step(mut self, step: f64) -> Linearizer<'m> {
        self.step = step;
        self
    }

    /// How `A` is formed: Richardson-extrapolated central differences (the
    /// default, see the module docs), or exactly ([`JacobianMethod::Exact`]).
    /// Without constraints, from [`Model::udot_derivatives`] in the chart
    /// `q₀ ⊕ ξ`:
    ///
    /// ```text
    /// A = [ ∂(C(ξ) u)/∂ξ |₀   1           ]    B = [ 0        ]
    ///     [ ∂(du/dt)/∂δq      ∂(du/dt)/∂u ]        [ M⁻¹ E_in ]
    /// ```
    ///
    /// (`C` the chart rates; `∂(C u)/∂ξ` is `−½ [ω]×` for a rotation
    /// vector and the planar joint's terms of `algorithms/derivatives/chart.rs`).
    ///
    /// Under constraints, from the tree's derivatives of τ at the
    /// constrained accelerations `a` and the rows' exact tangents
    /// ([`Constraint::row_tangents`](crate::constraints::Constraint::row_tangents):
    /// `∂(A u + b)/∂δq`, `∂(A a + c)/∂(δq, u)`, `D = ∂(Aᵀλ)/∂δq`), through
    /// the chart of the configuration constraints (a unit independent
    /// coordinate moves the tangent by `Ξ = [1; −A_h,d⁻¹ A_h,i]`), the
    /// dependent speeds' elimination (`u_d` follows q by
    /// `−A_d⁻¹ ∂(A u + b)/∂δq Ξ` and `u_i` by `N = [1; −A_d⁻¹ A_i]`) and
    /// the derivative of Kane's reduced equations
    ///
    /// ```text
    /// (Nᵀ M N) δa_i = Nᵀ ((D − ∂τ/∂δq) δq − ∂τ/∂u δu − M w + δτ_in),   w_d = −A_d⁻¹ (∂(A a + c)/∂δq δq + ∂(A a + c)/∂u δu)
    /// ```
    ///
    /// (the full derivation in `constraints/linearization.rs`). No
    /// step and no finite differences: the agreement with the Richardson
    /// `A` is Richardson's own error, measured below 1e-11 of the largest
    /// entry on the Whipple bicycle, a four-bar, a loop in a floating tree,
    /// two hinged free bodies and a rolling disk
    /// (tests/linearize_exact_constrained/). [`linearize`](Self::linearize)
    /// refuses `Exact` with a force element that offers no derivatives
    /// ([`EvalError::DerivativesUnavailable`]), and with a constraint that
    /// offers no row tangents (the same error, naming the constraint).
    pub fn jacobian(mut self, method: JacobianMethod) -> Linearizer<'m> {
        self.jacobian = method;
        self
    }

    /// Linearizes about `(t, q0, u0)`, which must satisfy the constraints
    /// (to 1e-9; [`ConstraintSet::assemble`] projects a guess).
    ///
    /// Errors: [`ConstraintError::Violated`] for an operating point off the
    /// constraints, [`ConstraintError::InvalidSplit`] for a wrong choice of
    /// independent coordinates, speeds or inputs,
    /// [`ConstraintError::SingularJacobian`] if the dependent coordinates
    /// or speeds cannot be solved for, [`EvalError::InvalidParameter`]
    /// (`step`) for a [`step`](Self::step) outside (0, 1), and the errors of
    /// the evaluation.
    pub fn linearize(&mut self, t: f64, q0: &[f64], u0: &[f64]) -> Result<LinearModel, Error> {
        let model = self.model;
        check_len("q", model.nq(), q0.len())?;
        check_len("u", model.nu(), u0.len())?;
        let step = self.step;
        if !(step.is_finite() && step > 0.0 && step < 1.0) {
            return Err(Error::Eval(EvalError::InvalidParameter {
                context: "Linearizer".into(),
                name: "step",
                value: step,
                reason: "the step must lie in (0, 1)",
            }));
        }
        let mut q0 = q0.to_vec();
        model.normalize_quaternions(&mut q0)?;
        // An earlier call that failed may have left its split named.
        self.ws.set_dependent_speeds(None)?;
        self.set
            .check_state(model, &mut self.ws, t, &q0, u0, 1e-9, 1e-9)?;
        let n = model.nu();
        let coordinates = match &self.coordinates {
            Some(c) => validate(
                "independent coordinates",
                c,
                n,
                n - self.set.holonomic_rows(),
            )?,
            None => self.automatic_coordinates(t, &q0)?,
        };
        let set = &*self.set;
        let speeds = match &self.speeds {
            Some(s) => validate("independent speeds", s, n, n - set.rows())?,
            None => {
                let eval = set.evaluate(model, &mut self.ws, t, &q0, u0)?;
                eval.independent_speeds().to_vec()
            }
        };
        for &r in &self.inputs {
            if r >= n {
                return Err(split_error(
                    "inputs",
                    format!("speed {r} is out of range (nu = {n})"),
                ));
            }
        }
        if self.jacobian == JacobianMethod::Exact {
            let (a, b) = crate::constraints::linearization::exact_linearization_under(
                model,
                set,
                &mut self.ws,
                (t, &q0, u0),
                &coordinates,
                &speeds,
                &self.inputs,
            )?;
            let inputs = self.inputs.clone();
            return Ok(LinearModel {
                a,
                b,
                coordinates,
                speeds,
                inputs,
            });
        }
        let dependent_speeds: Vec<usize> = (0..n).filter(|r| !speeds.contains(r)).collect();
        self.ws.set_dependent_speeds(Some(&dependent_speeds))?;
        let dependent_coordinates: Vec<usize> =
            (0..n).filter(|r| !coordinates.contains(r)).collect();
        let mut rates = Rates {
            model,
            set,
            ws: &mut self.ws,
            q0: &q0,
            coordinates: &coordinates,
            speeds: &speeds,
            dependent_coordinates: &dependent_coordinates,
            inputs: &self.inputs,
            t,
        };
        let (pc, ps) = (coordinates.len(), speeds.len());
        let nx = pc + ps;
        let mut x0 = vec![0.0; nx];
        for (k, &r) in speeds.iter().enumerate() {
            x0[pc + k] = u0[r];
        }
        let tau0 = vec![0.0; self.inputs.len()];
        let mut a = DMatrix::zeros(nx, nx);
        let (mut gp, mut gm) = (vec![0.0; nx], vec![0.0; nx]);
        let mut x = x0.clone();
        let mut column = |j: usize, h: f64, rates: &mut Rates<'_>| -> Result<Vec<f64>, Error> {
            x[j] = x0[j] + h;
            rates.eval(&x, &tau0, &mut gp)?;
            x[j] = x0[j] - h;
            rates.eval(&x, &tau0, &mut gm)?;
            x[j] = x0[j];
            Ok(gp
                .iter()
                .zip(&gm)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect())
        };
        for j in 0..nx {
            let h = step * x0[j].abs().max(1.0);
            let d1 = column(j, h, &mut rates)?;
            let d2 = column(j, h / 2.0, &mut rates)?;
            let d4 = column(j, h / 4.0, &mut rates)?;
            for i in 0..nx {
                let r1 = (4.0 * d2[i] - d1[i]) / 3.0;
                let r2 = (4.0 * d4[i] - d2[i]) / 3.0;
                a[(i, j)] = (16.0 * r2 - r1) / 15.0;
            }
        }
        let mut b = DMatrix::zeros(nx, self.inputs.len());
        let mut g0 = vec![0.0; nx];
        rates.eval(&x0, &tau0, &mut g0)?;
        let mut tau = tau0.clone();
        for k in 0..self.inputs.len() {
            tau[k] = 1.0;
            rates.eval(&x0, &tau, &mut gp)?;
            tau[k] = 0.0;
            for i in 0..nx {
                b[(i, k)] = gp[i] - g0[i];
            }
        }
        self.ws.set_dependent_speeds(None)?;
        Ok(LinearModel {
            a,
            b,
            coordinates,
            speeds,
            inputs: self.inputs.clone(),
        })
    }

    /// Independent coordinates by complete pivoting on the holonomic rows:
    /// the non-pivot columns.
    fn automatic_coordinates(&mut self, t: f64, q0: &[f64]) -> Result<Vec<usize>, Error> {
        let n = self.model.nu();
        let h = self.set.holonomic_rows();
        let zeros = vec![0.0; n];
        let eval = self.set.evaluate(self.model, &mut self.ws, t, q0, &zeros)?;
        let mut rows: Vec<Vec<f64>> = Vec::with_capacity(h);
        for k in 0..self.set.constraints().count() {
            let range = self.set.row_range(k).unwrap_or(0..0);
            let hk = self
                .set
                .constraints()
                .nth(k)
                .map_or(0, |c| c.holonomic_rows());
            for i in range.start..range.start + hk {
                rows.push(eval.jacobian_row(i).unwrap_or(&[]).to_vec());
            }
        }
        let mut dependent = vec![false; n];
        let mut done = vec![false; h];
        for _ in 0..h {
            let (mut bi, mut bj, mut bv) = (0, 0, 0.0f64);
            for (i, row) in rows.iter().enumerate().filter(|(i, _)| !done[*i]) {
                let scale = row.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for (j, v) in row.iter().enumerate().filter(|(j, _)| !dependent[*j]) {
                    let rel = if scale > 0.0 { v.abs() / scale } else { 0.0 };
                    if rel > bv {
                        (bi, bj, bv) = (i, j, rel);
                    }
                }
            }
            if bv <= RANK_TOLERANCE {
                return Err(split_error(
                    "independent coordinates",
                    "the holonomic rows are rank deficient at the operating point".into(),
                ));
            }
            done[bi] = true;
            dependent[bj] = true;
            let pivot_row = rows[bi].clone();
            for (i, row) in rows.iter_mut().enumerate() {
                if !done[i] {
                    let f = row[bj] / pivot_row[bj];
                    row.iter_mut()
                        .zip(&pivot_row)
                        .for_each(|(x, p)| *x -= f * p);
                }
            }
        }
        Ok((0..n).filter(|&j| !dependent[j]).collect())
    }
}

fn split_error(what: &'static str, reason: String) -> Error {
    ConstraintError::InvalidSplit { what, reason }.into()
}

/// Sorted, distinct, in range, of the right count.
fn validate(
    what: &'static str,
    list: &[usize],
    n: usize,
    count: usize,
) -> Result<Vec<usize>, Error> {
    let mut v = list.to_vec();
    v.sort_unstable();
    v.dedup();
    if v.len() != list.len() || v.len() != count || v.iter().any(|&r| r >= n) {
        return Err(split_error(
            what,
            format!("{count} distinct indices below {n} are needed, got {list:?}"),
        ));
    }
    Ok(v)
}

/// Evaluates g(x, τ) (see the module docs).
struct Rates<'a> {
    model: &'a Model,
    set: &'a ConstraintSet,
    ws: &'a mut ConstraintWorkspace,
    q0: &'a [f64],
    coordinates: &'a [usize],
    speeds: &'a [usize],
    dependent_coordinates: &'a [usize],
    inputs: &'a [usize],
    t: f64,
}

impl Rates<'_> {
    fn eval(&mut self, x: &[f64], tau: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let (model, set, t) = (self.model, self.set, self.t);
        let n = model.nu();
        let pc = self.coordinates.len();
        let mut xi = vec![0.0; n];
        for (k, &r) in self.coordinates.iter().enumerate() {
            xi[r] = x[k];
        }
        let mut q = self.q0.to_vec();
        let h = set.holonomic_rows();
        // Newton on the dependent ξ, in the chart at q0 (so the independent
        // ξ keep their values), to round-off: the root is unique near ξ = 0,
        // and the Jacobian A_h (tangent at q, not at q0) is exact at ξ = 0
        // and close nearby, so the iteration converges to that root.
        if h > 0 {
            q.copy_from_slice(self.q0);
            crate::constraints::retract_from(model, &mut q, &xi);
            set.newton_positions(
                model,
                self.ws,
                t,
                &mut q,
                NewtonStep::Along(self.dependent_coordinates),
                NewtonChart::At {
                    q0: self.q0,
                    xi: &mut xi,
                },
                NewtonStop::RoundOff,
            )?;
        }
        q.copy_from_slice(self.q0);
        crate::constraints::retract_from(model, &mut q, &xi);
        let mut u = vec![0.0; n];
        for (k, &r) in self.speeds.iter().enumerate() {
            u[r] = x[pc + k];
        }
        set.complete_speeds(model, self.ws, t, &q, &mut u)?;
        let forces = self.ws.generalized_forces_mut();
        forces.iter_mut().for_each(|f| *f = 0.0);
        for (&r, &v) in self.inputs.iter().zip(tau) {
            forces[r] += v;
        }
        let eval = set.evaluate(model, self.ws, t, &q, &u);
        let udot = match eval {
            Ok(e) => e.udot().to_vec(),
            Err(e) => {
                self.ws
                    .generalized_forces_mut()
                    .iter_mut()
                    .for_each(|f| *f = 0.0);
                return Err(e);
            }
        };
        self.ws
            .generalized_forces_mut()
            .iter_mut()
            .for_each(|f| *f = 0.0);
        // dξ/dt: u, except for rotation vectors of quaternion joints and
        // planar joints
        let mut xi_dot = u.clone();
        // (each kind's chart rates are in its file of `crate::model::joint`).
        for j in &model.joints {
            if j.nq > 0 {
                j.chart_rates(&xi, &u, &mut xi_dot);
            }
        }
        for (k, &r) in self.coordinates.iter().enumerate() {
            out[k] = xi_dot[r];
        }
        for (k, &r) in self.speeds.iter().enumerate() {
            out[pc + k] = udot[r];
        }
        Ok(())
    }
}
