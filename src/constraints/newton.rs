//! Newton's method on the position constraints `f(q, t) = 0`: the one loop
//! of the assemblies ([`ConstraintSet::project_positions`],
//! [`ConstraintSet::complete_positions`]) and of the linearization's
//! dependent coordinates ([`crate::Linearizer`]).
//!
//! At each iterate the holonomic rows `A_h` of the constraint Jacobian
//! (`df/dt = A_h u` exactly) give a step `δu` ([`NewtonStep`]), and q moves
//! along it through the kinematic equations ([`NewtonChart`]):
//!
//! ```text
//! A_h δu = −f,      q ← q ⊕ δu            (incremental)
//!                   ξ ← ξ + δu, q = q₀ ⊕ ξ  (in the chart at q₀)
//! ```
//!
//! The loop ends by its stopping rule ([`NewtonStop`]) or when the step is
//! below the resolution of q.

use super::assembly::{min_norm_correction, position_errors_into, retract};
use super::elimination::fill_rows;
use super::{ConstraintError, ConstraintSet, ConstraintWorkspace, RANK_TOLERANCE};
use crate::error::Error;
use crate::math::dense::lu_solve;
use crate::model::Model;

/// Iterations of Newton's method before [`ConstraintError::AssemblyFailed`].
pub const MAX_NEWTON_ITERATIONS: usize = 50;

/// True when the Newton correction `du` is below the resolution of the
/// coordinates (4 ulp of the largest |q|, at least of 1): the errors left
/// are the round-off of q itself (a joint angle of 500 rad is resolved only
/// to 1e-13 rad) and no step can reduce them.
fn below_resolution(du: &[f64], q: &[f64]) -> bool {
    let q_max = q.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    du.iter().all(|d| d.abs() <= 4.0 * f64::EPSILON * q_max)
}

/// How a Newton step is chosen.
#[derive(Clone, Copy)]
pub(crate) enum NewtonStep<'a> {
    /// The minimum-norm correction `δu = −A_hᵀ (A_h A_hᵀ)⁻¹ f`.
    MinimumNorm,
    /// Only the named directions move: `A_h[:, d] δu_d = −f`.
    Along(&'a [usize]),
}

/// How q follows the steps.
pub(crate) enum NewtonChart<'a> {
    /// `q ← q ⊕ δu`: each iterate moves from the last (the assemblies).
    Incremental,
    /// `ξ ← ξ + δu`, `q = q₀ ⊕ ξ`: the iterates stay in the chart at `q₀`,
    /// so the coordinates ξ not moved by the steps keep their values
    /// exactly (the linearization's independent coordinates).
    At {
        /// The chart's origin.
        q0: &'a [f64],
        /// The chart coordinates (speed-indexed), updated in place.
        xi: &'a mut [f64],
    },
}

/// When the loop stops.
#[derive(Clone, Copy)]
pub(crate) enum NewtonStop {
    /// Converged once the largest position error is at most `tol`; failed
    /// ([`ConstraintError::AssemblyFailed`]) after three iterations in a row
    /// that do not halve the best error so far (round-off or a singular
    /// configuration), or at [`MAX_NEWTON_ITERATIONS`].
    Tolerance(f64),
    /// To round-off: converged once a step is below the resolution of q or
    /// is not smaller than the step before it (the errors left are
    /// round-off); never fails on the residual. For the linearization,
    /// which differentiates the solution and needs it to the last digits
    /// rather than to a tolerance.
    RoundOff,
}

/// The state of a stopping rule across iterations.
struct NewtonProgress {
    best: f64,
    stalled: usize,
    last_step: f64,
}

impl NewtonProgress {
    fn new() -> Self {
        Self {
            best: f64::INFINITY,
            stalled: 0,
            last_step: f64::INFINITY,
        }
    }

    /// `Ok(true)` when converged on the residual, `Ok(false)` to take a
    /// step; `worst` is the index in `set.holonomic` of the largest error.
    fn check_residual(
        &mut self,
        set: &ConstraintSet,
        it: usize,
        worst: usize,
        residual: f64,
        stop: NewtonStop,
    ) -> Result<bool, Error> {
        let NewtonStop::Tolerance(tol) = stop else {
            return Ok(it == MAX_NEWTON_ITERATIONS);
        };
        if residual <= tol {
            return Ok(true);
        }
        self.stalled = if residual >= 0.5 * self.best {
            self.stalled + 1
        } else {
            0
        };
        if self.stalled >= 3 || it == MAX_NEWTON_ITERATIONS {
            return Err(ConstraintError::AssemblyFailed {
                constraint: set.owner(set.holonomic[worst]).0,
                residual,
                iterations: it,
            }
            .into());
        }
        self.best = self.best.min(residual);
        Ok(false)
    }

    /// True when the step `du` ends the loop before it is taken.
    fn step_ends(&mut self, du: &[f64], q: &[f64], stop: NewtonStop) -> bool {
        if below_resolution(du, q) {
            return true;
        }
        let size = du.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let ends = matches!(stop, NewtonStop::RoundOff) && size >= self.last_step;
        self.last_step = size;
        ends
    }
}

/// Largest entry of `v` in absolute value and its index.
pub(super) fn max_abs(v: &[f64]) -> (usize, f64) {
    v.iter().enumerate().fold(
        (0, 0.0f64),
        |(i, s), (j, x)| if x.abs() > s { (j, x.abs()) } else { (i, s) },
    )
}

impl ConstraintSet {
    /// Newton's method on the position errors `f(q, t) = 0` (see the
    /// module docs): `q` holds the first iterate and receives the last.
    /// Returns the iterations.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn newton_positions(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &mut [f64],
        step: NewtonStep<'_>,
        mut chart: NewtonChart<'_>,
        stop: NewtonStop,
    ) -> Result<usize, Error> {
        let h = self.holonomic_rows();
        let ConstraintWorkspace { ws: tree, buf, .. } = ws;
        let mut progress = NewtonProgress::new();
        for it in 0..=MAX_NEWTON_ITERATIONS {
            let kin = model.kinematics(tree, t, q, &buf.zeros)?;
            position_errors_into(self, &kin, buf)?;
            let (worst, residual) = max_abs(&buf.f);
            if progress.check_residual(self, it, worst, residual, stop)? {
                return Ok(it);
            }
            fill_rows(self, &kin, buf)?;
            match step {
                NewtonStep::MinimumNorm => {
                    buf.tmp[..h].copy_from_slice(&buf.f);
                    min_norm_correction(self, buf, Some(&self.holonomic), t)?;
                }
                NewtonStep::Along(dependent) => {
                    let n = buf.n;
                    for (i, &ri) in self.holonomic.iter().enumerate() {
                        for (j, &d) in dependent.iter().enumerate() {
                            buf.gram[i * h + j] = buf.a[ri * n + d];
                        }
                        buf.tmp[i] = -buf.f[i];
                    }
                    lu_solve(&mut buf.gram[..h * h], &mut buf.tmp[..h], h, RANK_TOLERANCE)
                        .map_err(|(i, pivot)| {
                            Error::from(ConstraintError::SingularJacobian {
                                constraint: self.owner(self.holonomic[i]).0,
                                pivot,
                                t,
                            })
                        })?;
                    buf.du.iter_mut().for_each(|x| *x = 0.0);
                    for (j, &d) in dependent.iter().enumerate() {
                        buf.du[d] = buf.tmp[j];
                    }
                }
            }
            if progress.step_ends(&buf.du, q, stop) {
                return Ok(it);
            }
            match &mut chart {
                NewtonChart::Incremental => retract(model, q, &buf.du),
                NewtonChart::At { q0, xi } => {
                    xi.iter_mut().zip(&buf.du).for_each(|(x, d)| *x += d);
                    q.copy_from_slice(q0);
                    retract(model, q, xi);
                }
            }
        }
        // The residual check ends the loop at the last iteration at the latest.
        Err(ConstraintError::AssemblyFailed {
            constraint: self.owner(self.holonomic[0]).0,
            residual: f64::NAN,
            iterations: MAX_NEWTON_ITERATIONS,
        }
        .into())
    }
}
