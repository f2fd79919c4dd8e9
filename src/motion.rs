//! Prescribed joint motion: a coordinate given as a function of time with its
//! first and second derivatives, all analytic, and optionally its third
//! (the jerk, [`PrescribedMotion::jerk`]: the time derivatives of the
//! dynamics need it, [`crate::derivatives`]).
//!
//! A prescribed coordinate adds no generalized speed. Its rate enters the
//! velocities as the remainder terms `v_t`, `ω_t` of the partial velocity
//! tables, and its second derivative enters the accelerations; the joint drive
//! supplies whatever force or torque makes the coordinate follow.

use std::fmt;
use std::sync::Arc;

use crate::math::trig;

/// A coordinate's value and its first two time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionSample {
    /// The coordinate: rad for revolute, m for prescribed prismatic joints.
    pub position: f64,
    /// Its first time derivative.
    pub velocity: f64,
    /// Its second time derivative.
    pub acceleration: f64,
}

impl MotionSample {
    /// True when all three entries are finite.
    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.velocity.is_finite() && self.acceleration.is_finite()
    }
}

/// A joint coordinate prescribed as a function of time.
///
/// Implementations must return analytic derivatives (never finite
/// differences): they enter the equations of motion directly. A non-finite
/// sample is reported as [`EvalError::NonFiniteInput`](crate::EvalError::NonFiniteInput).
pub trait PrescribedMotion: Send + Sync + fmt::Debug {
    /// The coordinate and its first two derivatives at time `t` (s).
    fn sample(&self, t: f64) -> MotionSample;

    /// The third time derivative of the coordinate at `t`, `d³q/dt³` (rad/s³
    /// or m/s³), exact (never a difference of the acceleration), or `None`
    /// (the default) when the motion does not know it.
    ///
    /// Only the explicit time derivatives of the dynamics read it
    /// ([`DynamicsDerivatives::tau_wrt_t`](crate::DynamicsDerivatives::tau_wrt_t),
    /// [`DynamicsDerivatives::udot_wrt_t`](crate::DynamicsDerivatives::udot_wrt_t)):
    /// with prescribed coordinates `q_p(t)`,
    /// `∂τ/∂t = Σ_p (∂τ/∂q_p q̇_p + ∂τ/∂q̇_p q̈_p + ∂τ/∂q̈_p q⃛_p)`. A motion
    /// answering `None` leaves them unavailable, naming its joint; the
    /// derivatives with respect to q and u do not need it. Every library
    /// motion answers exactly ([`Sum`]: when all its terms do; [`FnMotion`]:
    /// when given one, [`FnMotion::with_jerk`]).
    fn jerk(&self, t: f64) -> Option<f64> {
        let _ = t;
        None
    }

    /// The motion as a closed form of `t`, for the code generator
    /// ([`crate::codegen`]), which emits it as arithmetic on `t`. `None`
    /// (the default, and the answer of [`FnMotion`]) means the motion has no
    /// closed form the generator knows: generating code for a model with it
    /// is refused ([`CodegenError::UnsupportedMotion`](crate::codegen::CodegenError::UnsupportedMotion)).
    /// A user's motion that is one of the [`MotionForm`]s may return it; it
    /// must then sample exactly as that form does.
    fn closed_form(&self) -> Option<MotionForm> {
        None
    }
}

/// A prescribed motion in closed form (see [`PrescribedMotion::closed_form`]):
/// the library's own motions, by value.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum MotionForm {
    /// [`Sinusoid`].
    Sinusoid(Sinusoid),
    /// [`OneMinusCos`].
    OneMinusCos(OneMinusCos),
    /// [`Constant`].
    Constant(f64),
    /// [`Polynomial`]'s coefficients, lowest degree first.
    Polynomial(Vec<f64>),
    /// [`Sum`] of motions that all have closed forms.
    Sum(Vec<MotionForm>),
}

/// `q(t) = amplitude sin(angular_frequency t + phase) + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// Amplitude (rad or m).
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    pub angular_frequency: f64,
    /// Phase at t = 0, rad.
    pub phase: f64,
    /// Constant offset (rad or m).
    pub offset: f64,
}

impl Sinusoid {
    /// `amplitude sin(angular_frequency t)`, no phase, no offset.
    pub fn new(amplitude: f64, angular_frequency: f64) -> Sinusoid {
        Sinusoid {
            amplitude,
            angular_frequency,
            phase: 0.0,
            offset: 0.0,
        }
    }
}

impl PrescribedMotion for Sinusoid {
    fn sample(&self, t: f64) -> MotionSample {
        let w = self.angular_frequency;
        let (s, c) = trig::sin_cos(w * t + self.phase);
        MotionSample {
            position: self.amplitude * s + self.offset,
            velocity: self.amplitude * w * c,
            acceleration: -self.amplitude * w * w * s,
        }
    }

    /// `−amplitude ω³ cos(ω t + phase)`.
    fn jerk(&self, t: f64) -> Option<f64> {
        let w = self.angular_frequency;
        Some(-self.amplitude * w * w * w * trig::cos(w * t + self.phase))
    }

    fn closed_form(&self) -> Option<MotionForm> {
        Some(MotionForm::Sinusoid(*self))
    }
}

/// `q(t) = amplitude (1 − cos(angular_frequency t))`: starts at rest at zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneMinusCos {
    /// Amplitude (rad or m); the coordinate swings between 0 and 2 amplitude.
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    pub angular_frequency: f64,
}

impl PrescribedMotion for OneMinusCos {
    fn sample(&self, t: f64) -> MotionSample {
        let w = self.angular_frequency;
        let (s, c) = trig::sin_cos(w * t);
        MotionSample {
            position: self.amplitude * (1.0 - c),
            velocity: self.amplitude * w * s,
            acceleration: self.amplitude * w * w * c,
        }
    }

    /// `−amplitude ω³ sin(ω t)`.
    fn jerk(&self, t: f64) -> Option<f64> {
        let w = self.angular_frequency;
        Some(-self.amplitude * w * w * w * trig::sin(w * t))
    }

    fn closed_form(&self) -> Option<MotionForm> {
        Some(MotionForm::OneMinusCos(*self))
    }
}

/// A coordinate held at a constant value (a locked joint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constant(pub f64);

impl PrescribedMotion for Constant {
    fn sample(&self, _t: f64) -> MotionSample {
        MotionSample {
            position: self.0,
            velocity: 0.0,
            acceleration: 0.0,
        }
    }

    /// Zero.
    fn jerk(&self, _t: f64) -> Option<f64> {
        Some(0.0)
    }

    fn closed_form(&self) -> Option<MotionForm> {
        Some(MotionForm::Constant(self.0))
    }
}

/// `q(t) = c0 + c1 t + c2 t² + ...`, coefficients lowest degree first.
#[derive(Debug, Clone, PartialEq)]
pub struct Polynomial {
    /// Coefficients `c0, c1, ...`; empty means the zero polynomial.
    pub coefficients: Vec<f64>,
}

impl PrescribedMotion for Polynomial {
    fn sample(&self, t: f64) -> MotionSample {
        // Horner's scheme for the value and both derivatives at once.
        let (mut p, mut dp, mut ddp) = (0.0, 0.0, 0.0);
        for &c in self.coefficients.iter().rev() {
            ddp = ddp * t + 2.0 * dp;
            dp = dp * t + p;
            p = p * t + c;
        }
        MotionSample {
            position: p,
            velocity: dp,
            acceleration: ddp,
        }
    }

    /// `Σ_i i (i−1) (i−2) c_i t^(i−3)`, by Horner's scheme as `sample`.
    fn jerk(&self, t: f64) -> Option<f64> {
        let (mut p, mut dp, mut ddp, mut dddp) = (0.0, 0.0, 0.0, 0.0);
        for &c in self.coefficients.iter().rev() {
            dddp = dddp * t + 3.0 * ddp;
            ddp = ddp * t + 2.0 * dp;
            dp = dp * t + p;
            p = p * t + c;
        }
        Some(dddp)
    }

    fn closed_form(&self) -> Option<MotionForm> {
        Some(MotionForm::Polynomial(self.coefficients.clone()))
    }
}

/// The sum of several motions (e.g. a few sinusoids on a polynomial).
#[derive(Debug, Clone)]
pub struct Sum(pub Vec<Arc<dyn PrescribedMotion>>);

impl PrescribedMotion for Sum {
    fn sample(&self, t: f64) -> MotionSample {
        self.0.iter().fold(MotionSample::default(), |acc, m| {
            let s = m.sample(t);
            MotionSample {
                position: acc.position + s.position,
                velocity: acc.velocity + s.velocity,
                acceleration: acc.acceleration + s.acceleration,
            }
        })
    }

    /// The sum of the terms' jerks; `None` if any term has none.
    fn jerk(&self, t: f64) -> Option<f64> {
        self.0.iter().try_fold(0.0, |acc, m| Some(acc + m.jerk(t)?))
    }

    fn closed_form(&self) -> Option<MotionForm> {
        self.0
            .iter()
            .map(|m| m.closed_form())
            .collect::<Option<Vec<_>>>()
            .map(MotionForm::Sum)
    }
}

/// A motion given by a user closure returning the sample at `t`, and
/// optionally a second closure giving its jerk `d³q/dt³`
/// ([`FnMotion::with_jerk`]; without one, [`PrescribedMotion::jerk`] is
/// `None` and the time derivatives of the dynamics are unavailable for the
/// joint).
///
/// ```
/// use kane::motion::{FnMotion, MotionSample, PrescribedMotion};
/// // q = t³: q' = 3t², q'' = 6t, q''' = 6.
/// let cubic = FnMotion::new(|t: f64| MotionSample {
///     position: t * t * t,
///     velocity: 3.0 * t * t,
///     acceleration: 6.0 * t,
/// });
/// assert_eq!(cubic.sample(2.0).acceleration, 12.0);
/// assert_eq!(cubic.jerk(2.0), None);
/// let cubic = cubic.with_jerk(|_t| 6.0);
/// assert_eq!(cubic.jerk(2.0), Some(6.0));
/// ```
pub struct FnMotion<F> {
    sample: F,
    jerk: Option<JerkFn>,
}

/// The jerk closure of an [`FnMotion`].
type JerkFn = Box<dyn Fn(f64) -> f64 + Send + Sync>;

impl<F: Fn(f64) -> MotionSample + Send + Sync> FnMotion<F> {
    /// Wraps the closure (no jerk).
    pub fn new(f: F) -> FnMotion<F> {
        FnMotion {
            sample: f,
            jerk: None,
        }
    }

    /// The same motion with `jerk(t)`, which must be the exact third
    /// derivative of the sample's position.
    pub fn with_jerk(self, jerk: impl Fn(f64) -> f64 + Send + Sync + 'static) -> FnMotion<F> {
        FnMotion {
            sample: self.sample,
            jerk: Some(Box::new(jerk)),
        }
    }
}

impl<F> fmt::Debug for FnMotion<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("FnMotion(..)")
    }
}

impl<F: Fn(f64) -> MotionSample + Send + Sync> PrescribedMotion for FnMotion<F> {
    fn sample(&self, t: f64) -> MotionSample {
        (self.sample)(t)
    }

    fn jerk(&self, t: f64) -> Option<f64> {
        self.jerk.as_ref().map(|j| j(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Checks the derivatives of a motion, the jerk included, against
    /// central differences (tolerance: the O(h²) truncation of the
    /// difference at h = 1e-5).
    fn check_derivatives(m: &dyn PrescribedMotion, ts: &[f64]) {
        let h = 1e-5;
        for &t in ts {
            let (s, sp, sm) = (m.sample(t), m.sample(t + h), m.sample(t - h));
            assert_relative_eq!(
                s.velocity,
                (sp.position - sm.position) / (2.0 * h),
                epsilon = 1e-8
            );
            assert_relative_eq!(
                s.acceleration,
                (sp.velocity - sm.velocity) / (2.0 * h),
                epsilon = 1e-8
            );
            assert_relative_eq!(
                m.jerk(t).unwrap(),
                (sp.acceleration - sm.acceleration) / (2.0 * h),
                epsilon = 1e-8
            );
        }
    }

    #[test]
    fn builtin_derivatives_are_consistent() {
        let ts = [0.0, 0.3, 1.7, 12.5];
        check_derivatives(
            &Sinusoid {
                amplitude: 0.35,
                angular_frequency: 1.5,
                phase: 0.2,
                offset: -0.1,
            },
            &ts,
        );
        check_derivatives(
            &OneMinusCos {
                amplitude: -0.17,
                angular_frequency: 0.8,
            },
            &ts,
        );
        check_derivatives(
            &Polynomial {
                coefficients: vec![0.5, -0.2, 0.03, 0.001],
            },
            &ts,
        );
        check_derivatives(&Constant(2.0), &ts);
        check_derivatives(
            &Sum(vec![
                Arc::new(Sinusoid::new(0.1, 2.0)),
                Arc::new(Constant(0.3)),
            ]),
            &ts,
        );
    }

    #[test]
    fn polynomial_values() {
        // 1 + 2t + 3t² at t = 2: 17, derivative 2 + 6t = 14, second 6.
        let p = Polynomial {
            coefficients: vec![1.0, 2.0, 3.0],
        };
        assert_eq!(
            p.sample(2.0),
            MotionSample {
                position: 17.0,
                velocity: 14.0,
                acceleration: 6.0
            }
        );
        assert_eq!(
            Polynomial {
                coefficients: vec![]
            }
            .sample(3.0),
            MotionSample::default()
        );
    }

    #[test]
    fn jerks_in_closed_form() {
        // 1 + 2t + 3t² + 4t³ + 5t⁴: q''' = 24 + 120 t, 264 at t = 2.
        let p = Polynomial {
            coefficients: vec![1.0, 2.0, 3.0, 4.0, 5.0],
        };
        assert_eq!(p.jerk(2.0), Some(264.0));
        assert_eq!(
            Polynomial {
                coefficients: vec![1.0, 2.0, 3.0]
            }
            .jerk(2.0),
            Some(0.0)
        );
        // 2 sin(3t + π/2) = 2 cos 3t: q''' = 54 sin 3t, 54 at t = π/6.
        let s = Sinusoid {
            amplitude: 2.0,
            angular_frequency: 3.0,
            phase: std::f64::consts::FRAC_PI_2,
            offset: 5.0,
        };
        assert_relative_eq!(
            s.jerk(std::f64::consts::PI / 6.0).unwrap(),
            54.0,
            epsilon = 1e-13
        );
        // 0.5 (1 − cos 2t): q''' = −4 sin 2t, −4 at t = π/4.
        let c = OneMinusCos {
            amplitude: 0.5,
            angular_frequency: 2.0,
        };
        assert_relative_eq!(
            c.jerk(std::f64::consts::FRAC_PI_4).unwrap(),
            -4.0,
            epsilon = 1e-15
        );
        assert_eq!(Constant(3.0).jerk(1.0), Some(0.0));
        let both = Sum(vec![Arc::new(p.clone()), Arc::new(c)]);
        assert_eq!(both.jerk(0.0), Some(24.0));
        let cubic = FnMotion::new(|t: f64| MotionSample {
            position: t * t * t,
            velocity: 3.0 * t * t,
            acceleration: 6.0 * t,
        });
        assert_eq!(cubic.jerk(1.0), None);
        let unknown = Sum(vec![Arc::new(p), Arc::new(cubic)]);
        assert_eq!(
            unknown.jerk(1.0),
            None,
            "a term without jerk: the sum has none"
        );
        let known = FnMotion::new(|t: f64| MotionSample {
            position: t * t * t,
            velocity: 3.0 * t * t,
            acceleration: 6.0 * t,
        })
        .with_jerk(|_| 6.0);
        check_derivatives(&known, &[0.0, 1.5]);
    }

    #[test]
    fn one_minus_cos_starts_at_rest() {
        let m = OneMinusCos {
            amplitude: 1.0,
            angular_frequency: 2.0,
        };
        let s = m.sample(0.0);
        assert_eq!((s.position, s.velocity), (0.0, 0.0));
        assert_eq!(s.acceleration, 4.0);
    }
}
