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

    /// du/dt at `(t, q, u)` into `udot`, with the checks and errors of
    /// [`Model::udot`](crate::Model::udot): lengths
    /// ([`EvalError::StateLength`]), non-finite entries
    /// ([`EvalError::NonFiniteState`]), a quaternion of no attitude (norm
    /// not above `sqrt(f64::MIN_POSITIVE)`, [`EvalError::DegenerateQuaternion`]),
    /// a failed pivot ([`EvalError::MassMatrixNotPositiveDefinite`]), an
    /// overflowing result ([`EvalError::Overflow`]).
    fn udot(&self, t: f64, q: &[f64], u: &[f64], udot: &mut [f64]) -> Result<(), EvalError> {
        check_inputs(self, q, u)?;
        check_len("du/dt", self.nu(), udot.len())?;
        if !t.is_finite() {
            return Err(EvalError::NonFiniteState {
                what: "t",
                index: 0,
                value: t,
            });
        }
        self.udot_unchecked(t, q, u, udot)
            .map_err(|(index, pivot)| EvalError::MassMatrixNotPositiveDefinite {
                index,
                speed: name(self.speed_names(), index),
                body: name(self.speed_bodies(), index),
                joint: name(self.speed_joints(), index),
                pivot,
            })?;
        if all_finite(udot) {
            return Ok(());
        }
        match udot.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(index) => Err(EvalError::Overflow {
                what: "du/dt",
                index,
                speed: name(self.speed_names(), index),
                t,
            }),
        }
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

fn name(names: &[&str], index: usize) -> String {
    names
        .get(index)
        .map_or_else(|| format!("speed {index}"), |s| (*s).to_owned())
}

fn check_inputs<E: GeneratedEquations + ?Sized>(
    e: &E,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    check_len("q", e.nq(), q.len())?;
    check_len("u", e.nu(), u.len())?;
    check_finite("q", q)?;
    check_finite("u", u)?;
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
/// du/dt, handed to the stepper as the infinite derivative it is so that
/// the step is rejected and retried shorter.
#[derive(Debug, Clone, Default)]
pub struct GeneratedSystem<E> {
    equations: E,
}

impl<E: GeneratedEquations> GeneratedSystem<E> {
    /// The system of `equations`.
    pub fn new(equations: E) -> Self {
        GeneratedSystem { equations }
    }

    /// The equations.
    pub fn equations(&self) -> &E {
        &self.equations
    }
}

impl<E: GeneratedEquations> OdeSystem for GeneratedSystem<E> {
    fn dim(&self) -> usize {
        self.equations.nq() + self.equations.nu()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        match self.equations.state_derivative(t, y, dydt) {
            Err(EvalError::Overflow { index, .. }) => {
                dydt[self.equations.nq() + index] = f64::INFINITY;
                Ok(())
            }
            other => other.map_err(OdeError::from),
        }
    }
}
