//! Joint limits: bounds `lower ≤ x ≤ upper` on a revolute (rad) or
//! prismatic (m) joint coordinate `x`, enforced in one of two ways the user
//! chooses with [`LimitEnforcement`]:
//!
//! - [`LimitEnforcement::SpringDamper`]: a one-sided spring-damper force
//!   element [`JointLimitSpring`] acting only while the limit is exceeded,
//!   with penetration `δ = lower − x > 0` (or `x − upper > 0`) and
//!
//!   ```text
//!   τ = max(0, k δ − c ẋ)    at the lower limit (pushes x up),
//!   τ = −max(0, k δ + c ẋ)   at the upper limit (pushes x down),
//!   ```
//!
//!   stiffness `k` in N m/rad (revolute) or N/m (prismatic), damping `c` in
//!   N m s/rad or N s/m. The clamp at zero means it never pulls the joint
//!   into the limit (no sticking). A body resting on the limit under a load
//!   `τ₀` settles at `δ = τ₀ / k`. Stiff limits make the equations stiff:
//!   with explicit steppers keep the step below about `0.1 √(I/k)` (`I`
//!   the inertia the joint moves) or use `Radau5`.
//! - [`LimitEnforcement::Impact`]: a rigid impact at the limit with
//!   restitution `e` (the joint speed reverses to `−e` times its value, by
//!   the generalized impulse equations with `J = ±e_r`, see
//!   [`impulse`](super::impulse)), applied by the event-driven run
//!   [`simulate_with_impacts`](super::simulate_with_impacts).
//!
//! [`install_joint_limits`] adds the spring-damper limits to a model builder
//! and returns the impact limits for the run. URDF `<limit lower upper>`
//! are read by `UrdfRobot::joint_limits` (off by default: see
//! `UrdfRobot::enforce_joint_limits`).

use super::impulse::Site;
use crate::ForceAccumulator;
use crate::error::impact::ImpactError;
use crate::kinematics::Kinematics;
use crate::model::{BodyId, EvalError, ForceElement, Model, ModelBuilder};

/// How a joint limit is enforced (see the [module docs](self) for the
/// equations and units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LimitEnforcement {
    /// A one-sided spring-damper: stiffness `k` (N m/rad or N/m, > 0) and
    /// damping `c` (N m s/rad or N s/m, ≥ 0).
    SpringDamper {
        /// Stiffness `k`.
        stiffness: f64,
        /// Damping `c`.
        damping: f64,
    },
    /// A rigid impact with restitution `e ∈ [0, 1]`.
    Impact {
        /// Coefficient of restitution `e`.
        restitution: f64,
    },
}

impl LimitEnforcement {
    fn check(&self, joint: &str) -> Result<(), ImpactError> {
        let bad = |name, value, reason| ImpactError::InvalidParameter {
            context: format!("limit of joint `{joint}`"),
            name,
            value,
            reason,
        };
        match *self {
            LimitEnforcement::SpringDamper { stiffness, damping } => {
                if !(stiffness > 0.0 && stiffness.is_finite()) {
                    return Err(bad("stiffness", stiffness, "must be finite and positive"));
                }
                if !(damping >= 0.0 && damping.is_finite()) {
                    return Err(bad("damping", damping, "must be finite and non-negative"));
                }
            }
            LimitEnforcement::Impact { restitution } => {
                if !(0.0..=1.0).contains(&restitution) {
                    return Err(bad("restitution", restitution, "must be in [0, 1]"));
                }
            }
        }
        Ok(())
    }
}

/// Bounds on a revolute or prismatic joint's coordinate and how they are
/// enforced. A bound may be infinite (a one-sided limit).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimit {
    joint: BodyId,
    name: String,
    lower: f64,
    upper: f64,
    enforcement: LimitEnforcement,
}

impl JointLimit {
    /// The limits `lower < upper` (rad or m; `-inf` / `+inf` for none) of
    /// body `joint`'s joint, named `name` in errors. Errors:
    /// [`ImpactError::InvalidLimit`] for NaN bounds or `lower >= upper`,
    /// [`ImpactError::InvalidParameter`] for a non-positive or non-finite
    /// stiffness, a negative damping, a restitution outside `[0, 1]`. The
    /// joint kind is checked where the model is known (at evaluation, in
    /// [`install_joint_limits`] and in the run).
    pub fn new(
        joint: BodyId,
        name: impl Into<String>,
        lower: f64,
        upper: f64,
        enforcement: LimitEnforcement,
    ) -> Result<JointLimit, ImpactError> {
        let name = name.into();
        // Ordered bounds: NaN compares as no ordering and is refused too.
        let ordered = lower.partial_cmp(&upper) == Some(std::cmp::Ordering::Less);
        if !ordered || lower == f64::INFINITY || upper == f64::NEG_INFINITY {
            return Err(ImpactError::InvalidLimit {
                joint: name,
                lower,
                upper,
            });
        }
        enforcement.check(&name)?;
        Ok(JointLimit {
            joint,
            name,
            lower,
            upper,
            enforcement,
        })
    }

    /// The body whose joint is limited.
    pub fn joint(&self) -> BodyId {
        self.joint
    }

    /// The joint's name as given.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Lower bound, rad or m.
    pub fn lower(&self) -> f64 {
        self.lower
    }

    /// Upper bound, rad or m.
    pub fn upper(&self) -> f64 {
        self.upper
    }

    /// How it is enforced.
    pub fn enforcement(&self) -> LimitEnforcement {
        self.enforcement
    }

    /// The joint's coordinate index in `q` and speed index in `u` for an
    /// impact limit. Errors: [`ImpactError::NotOneDof`],
    /// [`ImpactError::PrescribedJoint`], a foreign id.
    pub(crate) fn indices(&self, model: &Model) -> Result<(usize, usize), crate::Error> {
        let joint = model.joint(self.joint)?;
        if joint.kind().one_dof().is_none() {
            return Err(ImpactError::NotOneDof {
                joint: joint.name().to_owned(),
            }
            .into());
        }
        if joint.is_prescribed() {
            return Err(ImpactError::PrescribedJoint {
                joint: joint.name().to_owned(),
            }
            .into());
        }
        Ok((
            model.q_range(self.joint)?.start,
            model.u_range(self.joint)?.start,
        ))
    }

    /// The impact site at the lower (`at_upper == false`) or upper bound.
    pub(crate) fn site(&self, r: usize, at_upper: bool) -> Site {
        let restitution = match self.enforcement {
            LimitEnforcement::Impact { restitution } => restitution,
            LimitEnforcement::SpringDamper { .. } => 0.0,
        };
        Site::Joint {
            r,
            sign: if at_upper { -1.0 } else { 1.0 },
            restitution,
        }
    }
}

/// The one-sided spring-damper of a joint limit, a [`ForceElement`] (see
/// the [module docs](self) for its law). Its potential energy is
/// `½ k δ²` (the damping is dissipative).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimitSpring {
    joint: BodyId,
    lower: f64,
    upper: f64,
    stiffness: f64,
    damping: f64,
}

impl JointLimitSpring {
    /// The spring-damper of `limit`; `None` for an impact limit.
    pub fn from_limit(limit: &JointLimit) -> Option<JointLimitSpring> {
        match limit.enforcement {
            LimitEnforcement::SpringDamper { stiffness, damping } => Some(JointLimitSpring {
                joint: limit.joint,
                lower: limit.lower,
                upper: limit.upper,
                stiffness,
                damping,
            }),
            LimitEnforcement::Impact { .. } => None,
        }
    }

    /// Penetration `δ ≥ 0` beyond a bound and the side: +1 below `lower`,
    /// −1 above `upper`, 0 inside.
    fn penetration(&self, x: f64) -> (f64, f64) {
        if x < self.lower {
            (self.lower - x, 1.0)
        } else if x > self.upper {
            (x - self.upper, -1.0)
        } else {
            (0.0, 0.0)
        }
    }
}

impl ForceElement for JointLimitSpring {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let Some(sample) = kin.joint_coordinate(self.joint)? else {
            return Err(EvalError::InvalidParameter {
                context: format!("limit of the joint of body {}", self.joint.index()),
                name: "joint limit",
                value: f64::NAN,
                reason: "limits apply to revolute and prismatic joints only",
            });
        };
        let (delta, side) = self.penetration(sample.position);
        if side != 0.0 {
            // Rate into the limit: −ẋ at the lower bound, +ẋ at the upper.
            let closing = -side * sample.velocity;
            let magnitude = (self.stiffness * delta + self.damping * closing).max(0.0);
            forces.add_joint_force(self.joint, side * magnitude)?;
        }
        Ok(())
    }

    fn potential_energy(&self, kin: &Kinematics<'_>) -> Result<Option<f64>, EvalError> {
        let Some(sample) = kin.joint_coordinate(self.joint)? else {
            return Ok(None);
        };
        let (delta, _) = self.penetration(sample.position);
        Ok(Some(0.5 * self.stiffness * delta * delta))
    }
}

/// Adds the spring-damper limits of `limits` to `builder` as
/// [`JointLimitSpring`] force elements and returns the impact limits, for
/// [`simulate_with_impacts`](super::simulate_with_impacts). The joint kinds
/// are checked when the model is evaluated (a spring-damper on a joint that
/// is not revolute or prismatic is an [`EvalError::InvalidParameter`]) and
/// by the run (impact limits).
pub fn install_joint_limits(builder: &mut ModelBuilder, limits: &[JointLimit]) -> Vec<JointLimit> {
    let mut impacts = Vec::new();
    for limit in limits {
        match JointLimitSpring::from_limit(limit) {
            Some(spring) => {
                builder.add_force(spring);
            }
            None => impacts.push(limit.clone()),
        }
    }
    impacts
}
