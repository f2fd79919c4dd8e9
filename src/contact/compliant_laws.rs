//! The compliant contact laws: the Hunt–Crossley normal force and the
//! regularized Coulomb friction.

use nalgebra::Vector3;

use crate::model::BuildError;

fn invalid(what: &'static str, name: &'static str, value: f64, reason: &'static str) -> BuildError {
    BuildError::InvalidParameter {
        context: what.to_owned(),
        name,
        value,
        reason,
    }
}

/// The Hunt–Crossley normal force (Hunt and Crossley 1975):
///
/// ```text
/// f_n = max(0, k δⁿ (1 + c δ̇))
/// ```
///
/// with the penetration `δ ≥ 0` (m), its rate `δ̇` (m/s, positive while
/// the shapes approach), the stiffness `k` (N/mⁿ), the exponent `n` (1: a
/// linear spring; 3/2: Hertz's sphere on a plane, for which
/// `k = (4/3) E* √R`) and the dissipation `c` (s/m). The force never pulls:
/// it is clamped at zero when `1 + c δ̇ < 0` (fast separation).
///
/// Restitution: while the force is positive, `m v dv/dδ = −k δⁿ (1 + c v)`
/// separates, so a body of mass `m` meeting a fixed surface at speed
/// `v_in` (no other force during the contact) leaves at `v_out = e v_in`
/// where `z_out = −e c v_in` solves
///
/// ```text
/// z − ln(1 + z) = z_in − ln(1 + z_in),   z_in = c v_in,   −1 < z_out < 0,
/// ```
///
/// independent of `k`, `n` and `m`; at low speed
/// `e = 1 − (2/3) c v_in + (4/9) (c v_in)² + O((c v_in)³)` (Hunt and
/// Crossley's `e ≈ 1 − α v_in` with `c = (3/2) α`). To have a restitution
/// `e` at an impact speed `v`, take `c ≈ 3 (1 − e) / (2 v)`.
///
/// Integrators: the contact's natural frequency is
/// `ω = √(n k δⁿ⁻¹ / m)`; Radau5 integrates it at any stiffness; with the
/// explicit steppers (Dopri5, Dop853) keep `h_max` well below `1/ω` during
/// contact (the adaptive control finds this itself, at a cost of steps).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HuntCrossley {
    stiffness: f64,
    exponent: f64,
    dissipation: f64,
}

impl HuntCrossley {
    /// The law with stiffness `k` (N/mⁿ, finite, > 0), exponent `n`
    /// (finite, ≥ 1, so that the force is Lipschitz in δ for the implicit
    /// steppers' Newton iteration) and dissipation `c` (s/m, finite, ≥ 0).
    ///
    /// Errors: [`BuildError::InvalidParameter`] naming the parameter.
    pub fn new(
        stiffness: f64,
        exponent: f64,
        dissipation: f64,
    ) -> Result<HuntCrossley, BuildError> {
        const WHAT: &str = "Hunt-Crossley contact";
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(invalid(
                WHAT,
                "stiffness",
                stiffness,
                "must be finite and positive",
            ));
        }
        if !(exponent.is_finite() && exponent >= 1.0) {
            return Err(invalid(
                WHAT,
                "exponent",
                exponent,
                "must be finite and at least 1",
            ));
        }
        if !(dissipation.is_finite() && dissipation >= 0.0) {
            return Err(invalid(
                WHAT,
                "dissipation",
                dissipation,
                "must be finite and non-negative",
            ));
        }
        Ok(HuntCrossley {
            stiffness,
            exponent,
            dissipation,
        })
    }

    /// Stiffness `k`, N/mⁿ.
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// Exponent `n`.
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// Dissipation `c`, s/m.
    pub fn dissipation(&self) -> f64 {
        self.dissipation
    }

    /// The normal force `max(0, k δⁿ (1 + c δ̇))`, N, at the penetration
    /// `depth` (m; none if not positive) and its rate `rate` (m/s).
    #[inline]
    pub fn normal_force(&self, depth: f64, rate: f64) -> f64 {
        if depth.is_nan() || depth <= 0.0 {
            return 0.0;
        }
        // δⁿ for the two usual exponents without `powf` (a third of the
        // cost of a contact): exact to round-off either way.
        let power = if self.exponent == 1.0 {
            depth
        } else if self.exponent == 1.5 {
            depth * depth.sqrt()
        } else {
            depth.powf(self.exponent)
        };
        let elastic = self.stiffness * power;
        (elastic * (1.0 + self.dissipation * rate)).max(0.0)
    }

    /// The elastic energy `k δⁿ⁺¹ / (n + 1)`, J, stored at `depth` (m).
    pub fn elastic_energy(&self, depth: f64) -> f64 {
        if depth.is_nan() || depth <= 0.0 {
            return 0.0;
        }
        self.stiffness * depth.powf(self.exponent + 1.0) / (self.exponent + 1.0)
    }
}

/// Coulomb friction regularized by a transition speed `v_s` (m/s):
///
/// ```text
/// f_t = −μ f_n v_t / √(|v_t|² + v_s²)
/// ```
///
/// with the slip velocity `v_t` (the tangential part of the contact points'
/// relative velocity) and the friction coefficient `μ`. It is Coulomb's law
/// `−μ f_n v_t/|v_t|` up to the factor `|v_t| / √(|v_t|² + v_s²)`: at slip
/// speeds `|v_t| ≫ v_s` the force falls short by the relative amount
/// `1 − |v_t|/√(|v_t|² + v_s²) ≤ v_s² / (2 |v_t|²)`, and below `v_s` it is
/// a viscous drag of coefficient `μ f_n / v_s`. Consequences, derived in
/// the tests' closed forms:
///
/// - a body sliding to rest under `μ m g` stops after
///   `(v0 √(v0² + v_s²) + v_s² asinh(v0/v_s)) / (2 μ g)` instead of
///   `v0² / (2 μ g)` (longer by at most `v_s² (1/2 + asinh(v0/v_s)) / (2 μ g)`),
///   and it slows to the slip speed `v_s` at
///   `t_s = (S(v0) − S(v_s)) / (μ g)`, `S(v) = √(v² + v_s²) − v_s ln((v_s + √(v² + v_s²)) / v)`,
///   within `v_s / (μ g)` of Coulomb's stopping time `v0 / (μ g)` (then the
///   slip decays exponentially, at the rate `μ g / v_s`);
/// - a body held by static friction on a slope at angle θ (tan θ < μ)
///   creeps at `v_s tan θ / √(μ² − tan² θ)`: choose `v_s` for the creep
///   the application tolerates;
/// - the slip dynamics has the rate `μ f_n / (m_eff v_s)` near zero slip:
///   with an explicit stepper, keep `h` below `2 m_eff v_s / (μ f_n)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RegularizedCoulomb {
    friction: f64,
    transition_speed: f64,
}

impl RegularizedCoulomb {
    /// The law with the friction coefficient `μ` (finite, ≥ 0; 0: no
    /// friction) and the transition speed `v_s` (m/s, finite, > 0).
    ///
    /// Errors: [`BuildError::InvalidParameter`] naming the parameter.
    pub fn new(friction: f64, transition_speed: f64) -> Result<RegularizedCoulomb, BuildError> {
        const WHAT: &str = "regularized Coulomb friction";
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(invalid(
                WHAT,
                "friction",
                friction,
                "must be finite and non-negative",
            ));
        }
        if !(transition_speed.is_finite() && transition_speed > 0.0) {
            return Err(invalid(
                WHAT,
                "transition_speed",
                transition_speed,
                "must be finite and positive",
            ));
        }
        Ok(RegularizedCoulomb {
            friction,
            transition_speed,
        })
    }

    /// No friction (μ = 0).
    pub fn frictionless() -> RegularizedCoulomb {
        RegularizedCoulomb {
            friction: 0.0,
            transition_speed: 1.0,
        }
    }

    /// The friction coefficient μ.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// The transition speed `v_s`, m/s.
    pub fn transition_speed(&self) -> f64 {
        self.transition_speed
    }

    /// The friction force `−μ f_n v_t / √(|v_t|² + v_s²)`, N, for the normal
    /// force `normal_force` (N) and the slip velocity `slip` (m/s).
    #[inline]
    pub fn force(&self, normal_force: f64, slip: &Vector3<f64>) -> Vector3<f64> {
        let vs = self.transition_speed;
        slip * (-self.friction * normal_force / (slip.norm_squared() + vs * vs).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hunt_crossley_values_and_clamp() {
        let hc = HuntCrossley::new(2.0, 1.5, 0.5).unwrap();
        assert_eq!(hc.normal_force(0.0, 1.0), 0.0);
        assert_eq!(hc.normal_force(-1.0, 1.0), 0.0);
        // 2 · 0.25^1.5 · (1 + 0.5 · 2) = 2 · 0.125 · 2.
        assert!((hc.normal_force(0.25, 2.0) - 0.5).abs() < 1e-15);
        // Separating faster than 1/c: no pull.
        assert_eq!(hc.normal_force(0.25, -3.0), 0.0);
        assert!((hc.elastic_energy(0.25) - 2.0 * 0.25f64.powf(2.5) / 2.5).abs() < 1e-16);
        assert!(HuntCrossley::new(-1.0, 1.5, 0.0).is_err());
        assert!(HuntCrossley::new(1.0, 0.5, 0.0).is_err());
        assert!(HuntCrossley::new(1.0, 1.5, f64::NAN).is_err());
        assert!(HuntCrossley::new(f64::INFINITY, 1.5, 0.0).is_err());
    }

    #[test]
    fn friction_opposes_slip_and_saturates_at_mu_fn() {
        let f = RegularizedCoulomb::new(0.5, 1e-3).unwrap();
        let slip = Vector3::new(3.0, -4.0, 0.0);
        let ft = f.force(10.0, &slip);
        let expected = -slip / 5.0 * (0.5 * 10.0 * 5.0 / (25.0f64 + 1e-6).sqrt());
        assert!((ft - expected).norm() < 1e-14);
        assert!(ft.norm() < 5.0);
        assert_eq!(f.force(10.0, &Vector3::zeros()), Vector3::zeros());
        assert!(RegularizedCoulomb::new(-0.1, 1e-3).is_err());
        assert!(RegularizedCoulomb::new(0.1, 0.0).is_err());
    }
}
