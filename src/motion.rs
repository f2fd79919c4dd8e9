//! Prescribed joint motion: a coordinate given as a function of time with its
//! first and second derivatives, all analytic.
//!
//! A prescribed coordinate adds no generalized speed. Its rate enters the
//! velocities as the remainder terms `v_t`, `ω_t` of the partial velocity
//! tables, and its second derivative enters the accelerations; the joint drive
//! supplies whatever force or torque makes the coordinate follow.

use std::fmt;
use std::sync::Arc;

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
        let (s, c) = (w * t + self.phase).sin_cos();
        MotionSample {
            position: self.amplitude * s + self.offset,
            velocity: self.amplitude * w * c,
            acceleration: -self.amplitude * w * w * s,
        }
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
        let (s, c) = (w * t).sin_cos();
        MotionSample {
            position: self.amplitude * (1.0 - c),
            velocity: self.amplitude * w * s,
            acceleration: self.amplitude * w * w * c,
        }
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

    fn closed_form(&self) -> Option<MotionForm> {
        self.0
            .iter()
            .map(|m| m.closed_form())
            .collect::<Option<Vec<_>>>()
            .map(MotionForm::Sum)
    }
}

/// A motion given by a user closure returning the sample at `t`.
///
/// ```
/// use kane::motion::{FnMotion, MotionSample, PrescribedMotion};
/// // q = t³: q' = 3t², q'' = 6t.
/// let cubic = FnMotion::new(|t: f64| MotionSample {
///     position: t * t * t,
///     velocity: 3.0 * t * t,
///     acceleration: 6.0 * t,
/// });
/// assert_eq!(cubic.sample(2.0).acceleration, 12.0);
/// ```
pub struct FnMotion<F>(F);

impl<F: Fn(f64) -> MotionSample + Send + Sync> FnMotion<F> {
    /// Wraps the closure.
    pub fn new(f: F) -> FnMotion<F> {
        FnMotion(f)
    }
}

impl<F> fmt::Debug for FnMotion<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("FnMotion(..)")
    }
}

impl<F: Fn(f64) -> MotionSample + Send + Sync> PrescribedMotion for FnMotion<F> {
    fn sample(&self, t: f64) -> MotionSample {
        (self.0)(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Checks the derivatives of a motion against central differences
    /// (tolerance: the O(h²) truncation of the difference at h = 1e-5).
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
