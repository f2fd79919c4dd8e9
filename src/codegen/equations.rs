//! What generated Rust code implements, and the checked entry points and
//! ODE system every implementation gets.

use crate::model::view::{all_finite, check_finite};
use crate::model::{EvalError, check_len};
use crate::ode::{OdeError, OdeSystem};

/// The equations of one model as generated code (see [`crate::codegen`]):
/// the unchecked kernels a generated module implements, and the checked
/// entry points built on them, which report errors as
/// [`Model::udot`](crate::Model::udot) does.
pub trait GeneratedEquations: Send + Sync {
    /// Number of coordinates q.
    fn nq(&self) -> usize;
    /// Number of generalized speeds u.
    fn nu(&self) -> usize;
    /// Where each quaternion starts in q.
    fn quaternion_offsets(&self) -> &'static [usize];
    /// The joint of each quaternion.
    fn quaternion_joints(&self) -> &'static [&'static str];
    /// The speeds' names.
    fn speed_names(&self) -> &'static [&'static str];
    /// The body whose joint owns each speed.
    fn speed_bodies(&self) -> &'static [&'static str];
    /// The joint that owns each speed.
    fn speed_joints(&self) -> &'static [&'static str];
    /// du/dt with no input check; `Err((k, d))` for a pivot `d` of speed `k`
    /// that failed the factorization's test, `k = usize::MAX` for slices of
    /// the wrong lengths.
    fn udot_unchecked(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        udot: &mut [f64],
    ) -> Result<(), (usize, f64)>;
    /// dq/dt with no input check (slices of the wrong lengths write nothing).
    fn qdot_unchecked(&self, q: &[f64], u: &[f64], qdot: &mut [f64]);

    /// Number of the time terms: the terms of du/dt that depend on `t`
    /// alone (prescribed motions), which evaluations at one time share (an
    /// explicit Runge–Kutta step evaluates twice at its end time). 0, the
    /// default, for equations without them.
    fn time_terms_len(&self) -> usize {
        0
    }
    /// The time terms at `t` into `tt` ([`time_terms_len`](Self::time_terms_len)
    /// entries; another length writes nothing). The default writes nothing.
    fn time_terms_unchecked(&self, t: f64, tt: &mut [f64]) {
        let _ = (t, tt);
    }
    /// [`udot_unchecked`](Self::udot_unchecked) with the time terms `tt` of
    /// [`time_terms_unchecked`](Self::time_terms_unchecked)`(t)` given: the
    /// same operations on the same numbers, so the same bits. A `tt` of
    /// another length is not used (du/dt is formed from `t`), as by the
    /// default, which ignores it.
    fn udot_with_time_terms_unchecked(
        &self,
        t: f64,
        tt: &[f64],
        q: &[f64],
        u: &[f64],
        udot: &mut [f64],
    ) -> Result<(), (usize, f64)> {
        let _ = tt;
        self.udot_unchecked(t, q, u, udot)
    }

    /// du/dt at `(t, q, u)` into `udot`, with the checks and errors of
    /// [`Model::udot`](crate::Model::udot): lengths
    /// ([`EvalError::StateLength`]), non-finite entries
    /// ([`EvalError::NonFiniteState`]), a quaternion of no attitude (norm
    /// not above `sqrt(f64::MIN_POSITIVE)`, [`EvalError::DegenerateQuaternion`]),
    /// a failed pivot ([`EvalError::MassMatrixNotPositiveDefinite`]), an
    /// overflowing result ([`EvalError::Overflow`]).
    fn udot(&self, t: f64, q: &[f64], u: &[f64], udot: &mut [f64]) -> Result<(), EvalError> {
        checked_udot(self, t, q, u, udot, |e, udot| {
            e.udot_unchecked(t, q, u, udot)
        })
    }

    /// dq/dt at `(q, u)` into `qdot`, with the checks of
    /// [`Model::qdot`](crate::Model::qdot).
    fn qdot(&self, q: &[f64], u: &[f64], qdot: &mut [f64]) -> Result<(), EvalError> {
        check_inputs(self, q, u)?;
        check_len("dq/dt", self.nq(), qdot.len())?;
        self.qdot_unchecked(q, u, qdot);
        Ok(())
    }

    /// `(dq/dt, du/dt)` at `(t, y)`, `y = (q, u)`, into `dydt`.
    fn state_derivative(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), EvalError> {
        let (nq, nu) = (self.nq(), self.nu());
        check_len("y", nq + nu, y.len())?;
        check_len("dy/dt", nq + nu, dydt.len())?;
        let (q, u) = y.split_at(nq);
        let (qdot, udot) = dydt.split_at_mut(nq);
        self.udot(t, q, u, udot)?;
        self.qdot_unchecked(q, u, qdot);
        Ok(())
    }
}

/// The checks of [`GeneratedEquations::udot`] around `kernel(e, udot)`, the
/// unchecked du/dt at `(t, q, u)`: the inputs before it, the pivot and
/// overflow errors after it.
#[inline]
fn checked_udot<E: GeneratedEquations + ?Sized>(
    e: &E,
    t: f64,
    q: &[f64],
    u: &[f64],
    udot: &mut [f64],
    kernel: impl FnOnce(&E, &mut [f64]) -> Result<(), (usize, f64)>,
) -> Result<(), EvalError> {
    check_inputs(e, q, u)?;
    check_len("du/dt", e.nu(), udot.len())?;
    check_time(t)?;
    kernel(e, udot).map_err(|(index, pivot)| pivot_error(e, index, pivot))?;
    if all_finite(udot) {
        return Ok(());
    }
    match udot.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(EvalError::Overflow {
            what: "du/dt",
            index,
            speed: name(e.speed_names(), index),
            t,
        }),
    }
}

/// [`checked_udot`] for a stepper, whose own check finds a non-finite
/// derivative: `y = (q, u)` is tested in one pass (the detailed test names
/// the entry only when it fails) and du/dt is not tested after the kernel
/// (an overflow reaches the stepper as the non-finite values it is, which
/// reject the step, as [`GeneratedSystem`]'s docs state).
#[inline]
fn checked_udot_for_stepper<E: GeneratedEquations + ?Sized>(
    e: &E,
    t: f64,
    y: &[f64],
    q: &[f64],
    u: &[f64],
    udot: &mut [f64],
    kernel: impl FnOnce(&E, &mut [f64]) -> Result<(), (usize, f64)>,
) -> Result<(), EvalError> {
    if all_finite(y) && t.is_finite() {
        check_quaternions(e, q)?;
    } else {
        check_inputs(e, q, u)?;
        check_time(t)?;
    }
    kernel(e, udot).map_err(|(index, pivot)| pivot_error(e, index, pivot))
}

fn check_time(t: f64) -> Result<(), EvalError> {
    if !t.is_finite() {
        return Err(EvalError::NonFiniteState {
            what: "t",
            index: 0,
            value: t,
        });
    }
    Ok(())
}

fn pivot_error<E: GeneratedEquations + ?Sized>(e: &E, index: usize, pivot: f64) -> EvalError {
    EvalError::MassMatrixNotPositiveDefinite {
        index,
        speed: name(e.speed_names(), index),
        body: name(e.speed_bodies(), index),
        joint: name(e.speed_joints(), index),
        pivot,
    }
}

fn name(names: &[&str], index: usize) -> String {
    names
        .get(index)
        .map_or_else(|| format!("speed {index}"), |s| (*s).to_owned())
}

#[inline]
fn check_inputs<E: GeneratedEquations + ?Sized>(
    e: &E,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    check_len("q", e.nq(), q.len())?;
    check_len("u", e.nu(), u.len())?;
    check_finite("q", q)?;
    check_finite("u", u)?;
    check_quaternions(e, q)
}

/// `EvalError::DegenerateQuaternion` for a quaternion of `q` whose norm is
/// not finite or not above `sqrt(MIN_POSITIVE)`.
#[inline]
fn check_quaternions<E: GeneratedEquations + ?Sized>(e: &E, q: &[f64]) -> Result<(), EvalError> {
    for (i, &at) in e.quaternion_offsets().iter().enumerate() {
        let n2 = q[at..at + 4].iter().map(|x| x * x).sum::<f64>();
        // The test is on the norm n = sqrt(n2); a finite n2 above
        // 4·MIN_POSITIVE passes it without the root (sqrt is correctly
        // rounded and monotone: n ≥ 2^-510 > sqrt(MIN_POSITIVE) = 2^-511).
        if n2.is_finite() && n2 > 4.0 * f64::MIN_POSITIVE {
            continue;
        }
        let n = n2.sqrt();
        if !(n.is_finite() && n > f64::MIN_POSITIVE.sqrt()) {
            return Err(EvalError::DegenerateQuaternion {
                joint: e
                    .quaternion_joints()
                    .get(i)
                    .map_or_else(String::new, |s| (*s).to_owned()),
                index: at,
                norm: n,
            });
        }
    }
    Ok(())
}

/// Generated equations as an [`OdeSystem`] with the state `y = (q, u)`,
/// as [`MultibodySystem`](crate::MultibodySystem) is for a model: an
/// evaluation error ends the integration with it, except an overflow of
/// du/dt, handed to the stepper as a non-finite derivative so that the
/// step is rejected and retried shorter: with time terms du/dt is not
/// tested here and the stepper gets the kernel's own non-finite values;
/// without, the overflowing entry is set to +∞. (The explicit steppers and
/// Radau5's Newton iteration test every derivative they get; Radau5's
/// difference Jacobian and error refinement reject through a non-finite
/// iteration matrix or error norm.)
///
/// It keeps the time terms of the last evaluation
/// ([`GeneratedEquations::time_terms_len`]: the prescribed motions' sines
/// and cosines) and reuses them at the same `t` (same bits), as an explicit
/// Runge–Kutta step's last two stages are: the same numbers as recomputed,
/// so the same derivative.
#[derive(Debug, Clone)]
pub struct GeneratedSystem<E> {
    equations: E,
    /// The time terms at the time `time_terms_at` (its bits), if any yet.
    time_terms: Vec<f64>,
    time_terms_at: Option<u64>,
}

impl<E: GeneratedEquations + Default> Default for GeneratedSystem<E> {
    fn default() -> Self {
        Self::new(E::default())
    }
}

impl<E: GeneratedEquations> GeneratedSystem<E> {
    /// The system of `equations` (its time-term buffer allocated here, once).
    pub fn new(equations: E) -> Self {
        GeneratedSystem {
            time_terms: vec![0.0; equations.time_terms_len()],
            time_terms_at: None,
            equations,
        }
    }

    /// The equations.
    pub fn equations(&self) -> &E {
        &self.equations
    }

    /// [`GeneratedEquations::state_derivative`], its time terms taken from
    /// the cache when `t` is the cached time.
    fn state_derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), EvalError> {
        let e = &self.equations;
        if self.time_terms.is_empty() {
            return e.state_derivative(t, y, dydt);
        }
        let (nq, nu) = (e.nq(), e.nu());
        check_len("y", nq + nu, y.len())?;
        check_len("dy/dt", nq + nu, dydt.len())?;
        let (q, u) = y.split_at(nq);
        let (qdot, udot) = dydt.split_at_mut(nq);
        let (tt, at) = (&mut self.time_terms, &mut self.time_terms_at);
        checked_udot_for_stepper(e, t, y, q, u, udot, |e, udot| {
            // After the checks: t is finite here.
            if *at != Some(t.to_bits()) {
                e.time_terms_unchecked(t, tt);
                *at = Some(t.to_bits());
            }
            e.udot_with_time_terms_unchecked(t, tt, q, u, udot)
        })?;
        e.qdot_unchecked(q, u, qdot);
        Ok(())
    }
}

impl<E: GeneratedEquations> OdeSystem for GeneratedSystem<E> {
    fn dim(&self) -> usize {
        self.equations.nq() + self.equations.nu()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        match self.state_derivative(t, y, dydt) {
            Err(EvalError::Overflow { index, .. }) => {
                dydt[self.equations.nq() + index] = f64::INFINITY;
                Ok(())
            }
            other => other.map_err(OdeError::from),
        }
    }
}
