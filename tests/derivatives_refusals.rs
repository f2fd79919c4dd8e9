//! The derivative calls refuse what they cannot honour: a force element
//! whose stated derivatives are not finite (each of its four parts: the
//! uniform field, the stiffness, the damping, the time rate) and finite
//! inputs whose derivatives overflow, each a typed error naming the source
//! (and, for an overflow, the speed), never a NaN or an infinity returned.

use kane::kinematics::Kinematics;
use kane::{
    Body, DynamicsDerivatives, EvalError, ForceAccumulator, ForceDerivatives, ForceElement, Joint,
    Model, ModelBuilder, Parent, Workspace,
};
use nalgebra::{Matrix3, Vector3};

/// Which part of its derivatives the element states as NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Bad {
    /// None: every part finite.
    Nothing,
    Field,
    Stiffness,
    Damping,
    TimeRate,
}

/// A force element that applies nothing and states one part of its
/// derivatives as NaN (the others finite and non-zero), or none.
#[derive(Debug)]
struct NanPart(Bad);

impl ForceElement for NanPart {
    fn accumulate(
        &self,
        _: &Kinematics<'_>,
        _: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }

    fn add_derivatives(
        &self,
        _: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        let value = |part| if self.0 == part { f64::NAN } else { 0.5 };
        d.add_uniform_field(&Vector3::new(0.0, value(Bad::Field), 0.0));
        d.add_generalized_stiffness(1, 0, value(Bad::Stiffness))?;
        d.add_generalized_damping(0, 1, value(Bad::Damping))
    }

    fn add_time_derivative(
        &self,
        _: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        d.add_generalized_time_rate(
            1,
            if self.0 == Bad::TimeRate {
                f64::NAN
            } else {
                0.5
            },
        )
    }
}

/// Two bodies on the ground: an arm on a revolute joint (speed 0) and a
/// top on a spherical joint (speeds 1-3) whose inertia is not diagonal in
/// its frame, so that a fast spin has a gyroscopic torque.
fn two_branches(element: Option<NanPart>) -> Model {
    let mut b = ModelBuilder::new();
    let arm = Body::new(
        "arm",
        1.0,
        Vector3::new(0.3, 0.0, 0.0),
        Matrix3::identity() * 0.02,
    )
    .unwrap();
    b.add_body(arm, Parent::Ground, Joint::revolute("hinge", Vector3::z()))
        .unwrap();
    let inertia = Matrix3::new(0.3, 0.02, 0.01, 0.02, 0.25, 0.005, 0.01, 0.005, 0.2);
    let top = Body::new("top", 2.0, Vector3::new(0.0, 0.0, 0.1), inertia).unwrap();
    b.add_body(top, Parent::Ground, Joint::spherical("ball"))
        .unwrap();
    if let Some(e) = element {
        b.add_force(e);
    }
    b.build().unwrap()
}

#[test]
fn a_force_element_with_non_finite_derivatives_is_refused() {
    for bad in [Bad::Field, Bad::Stiffness, Bad::Damping, Bad::TimeRate] {
        let m = two_branches(Some(NanPart(bad)));
        let (mut ws, mut d) = (Workspace::new(&m), DynamicsDerivatives::new(&m));
        let (q, u) = (m.neutral_q(), vec![0.1; m.nu()]);
        let udot = vec![0.2; m.nu()];
        let results = [
            m.inverse_dynamics_derivatives(&mut ws, &mut d, 0.0, &q, &u, &udot),
            m.udot_derivatives(&mut ws, &mut d, 0.0, &q, &u),
        ];
        for r in results {
            match r {
                Err(EvalError::NonFiniteInput { source_name, .. }) => {
                    assert!(
                        source_name.contains("force elements"),
                        "{bad:?}: {source_name}"
                    )
                }
                other => panic!("{bad:?}: {other:?}"),
            }
        }
    }
    // The same element with every part finite is accepted.
    let m = two_branches(Some(NanPart(Bad::Nothing)));
    let (mut ws, mut d) = (Workspace::new(&m), DynamicsDerivatives::new(&m));
    let (q, u) = (m.neutral_q(), vec![0.1; m.nu()]);
    m.inverse_dynamics_derivatives(&mut ws, &mut d, 0.0, &q, &u, &[0.2; 4])
        .unwrap();
    m.udot_derivatives(&mut ws, &mut d, 0.0, &q, &u).unwrap();
}

/// A spin of 1e160 rad/s is finite; its gyroscopic torque (~1e320) is not.
/// Only the top's speeds overflow (the arm is another branch): the error
/// names the first of them, speed 1, not the arm's speed 0.
#[test]
fn an_overflow_of_the_derivatives_names_the_speed() {
    let m = two_branches(None);
    let (mut ws, mut d) = (Workspace::new(&m), DynamicsDerivatives::new(&m));
    let q = m.neutral_q();
    let u = [0.1, 1e160, 1e160, 0.0];
    let udot = [0.0; 4];
    let r = m.inverse_dynamics_derivatives(&mut ws, &mut d, 0.0, &q, &u, &udot);
    match r {
        Err(EvalError::NonFiniteInput { source_name, .. }) => {
            let speed = |r| format!("`{}`", m.speed_name(r).unwrap());
            assert!(source_name.contains(&speed(1)), "{source_name}");
            assert!(!source_name.contains(&speed(0)), "{source_name}");
        }
        other => panic!("{other:?}"),
    }
    // At a spin of 1e150 rad/s everything is finite and accepted.
    let u = [0.1, 1e150, 1e150, 0.0];
    m.inverse_dynamics_derivatives(&mut ws, &mut d, 0.0, &q, &u, &udot)
        .unwrap();
}
