//! The position limits of a loaded robot's joints, enforced on request.

use super::*;
use crate::contact::{ImpactError, JointLimit, LimitEnforcement};

impl UrdfRobot {
    /// Enforces the `<limit lower upper>` of the revolute and prismatic
    /// joints as `enforcement` chooses (joint limits are off by default):
    /// [`LimitEnforcement::SpringDamper`] adds a
    /// [`JointLimitSpring`](crate::contact::JointLimitSpring) per limit to
    /// the model [`build`](Self::build) and [`into_builder`](Self::into_builder)
    /// make; with [`LimitEnforcement::Impact`] the model has none, and
    /// [`joint_limits`](Self::joint_limits) is what to give
    /// [`simulate_with_impacts`](crate::contact::simulate_with_impacts).
    ///
    /// Errors: [`ImpactError::InvalidParameter`] for a bad stiffness,
    /// damping or restitution.
    pub fn enforce_joint_limits(
        &mut self,
        enforcement: LimitEnforcement,
    ) -> Result<&mut UrdfRobot, Error> {
        // Validated on a probe limit: the parameters do not depend on the joint.
        JointLimit::new(
            BodyId {
                index: 0,
                model: self.tag,
            },
            "probe",
            0.0,
            1.0,
            enforcement,
        )?;
        self.limit_enforcement = Some(enforcement);
        Ok(self)
    }

    /// The enforced position limits, in file order: one per revolute or
    /// prismatic joint with `lower < upper` that is not prescribed (a
    /// prescribed joint's drive holds it). Empty unless
    /// [`enforce_joint_limits`](Self::enforce_joint_limits) was called.
    ///
    /// Left out, as URDF reads them: a `<limit>` with `lower == upper`
    /// (absent `lower` and `upper` read as 0: such a limit would weld the
    /// joint; use a fixed joint for that), continuous, floating and planar
    /// joints. Errors: [`ImpactError::InvalidLimit`] naming a joint with
    /// `lower > upper`.
    pub fn joint_limits(&self) -> Result<Vec<JointLimit>, Error> {
        let Some(enforcement) = self.limit_enforcement else {
            return Ok(Vec::new());
        };
        let mut limits = Vec::new();
        for j in &self.joints {
            let Some(body) = j.body else { continue };
            let bounded = matches!(
                j.joint_type,
                UrdfJointType::Revolute | UrdfJointType::Prismatic
            );
            if !bounded || self.staged[body.index].joint.is_prescribed() || j.lower == j.upper {
                continue;
            }
            if j.lower > j.upper {
                return Err(ImpactError::InvalidLimit {
                    joint: j.name.clone(),
                    lower: j.lower,
                    upper: j.upper,
                }
                .into());
            }
            limits.push(JointLimit::new(
                body,
                j.name.clone(),
                j.lower,
                j.upper,
                enforcement,
            )?);
        }
        Ok(limits)
    }
}
