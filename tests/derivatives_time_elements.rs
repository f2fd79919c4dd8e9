//! The time column of a model without prescribed joints: only the force
//! elements' stated time rates make ∂τ/∂t (`τ = ID − F`, so ∂τ/∂t =
//! −∂F/∂t) and ∂(du/dt)/∂t = −M⁻¹ ∂τ/∂t; the derivative calls form it
//! without the tangent pass along t, whose direction is zero there.
//!
//! Checked against the closed form of the element's rate and against
//! Richardson-extrapolated central differences in t of
//! `Model::inverse_dynamics` and `Model::udot` (independent code), on a
//! fixed-base two-link arm and the same arm on a free base.

#[allow(dead_code)]
#[path = "derivatives_tree/mod.rs"]
mod derivatives_tree;

use derivatives_tree::{T, body, placement, state};
use kane::kinematics::Kinematics;
use kane::{
    DynamicsDerivatives, EvalError, ForceAccumulator, ForceDerivatives, ForceElement, Joint, Model,
    ModelBuilder, Parent, UniformGravity, Workspace,
};
use nalgebra::Vector3;

/// `F_r = a sin(ω t)` on speed `r` (an actuator on a clock), stating its rate.
#[derive(Debug)]
struct Clock {
    speed: usize,
}

const A: f64 = 1.7;
const W: f64 = 2.1;

impl ForceElement for Clock {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        f: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        f.add_generalized_force(self.speed, A * (W * kin.time()).sin())
    }

    fn add_derivatives(
        &self,
        _: &Kinematics<'_>,
        _: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }

    fn add_time_derivative(
        &self,
        kin: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        d.add_generalized_time_rate(self.speed, A * W * (W * kin.time()).cos())
    }
}

fn arm(free_base: bool) -> (Model, usize) {
    let mut b = ModelBuilder::new();
    let (parent, speed) = if free_base {
        let base = Joint::free("base");
        let body = body(
            "base",
            3.0,
            [0.02, 0.0, 0.01],
            [0.1, 0.12, 0.09, 0.0, 0.01, 0.0],
        );
        (
            Parent::Body(b.add_body(body, Parent::Ground, base).unwrap()),
            6,
        )
    } else {
        (Parent::Ground, 0)
    };
    let shoulder = Joint::revolute("shoulder", Vector3::new(0.0, 1.0, 0.3))
        .with_parent_placement(placement([0.2, 0.1, 0.0], [0.1, 0.0, 0.2]));
    let upper = body(
        "upper",
        0.8,
        [0.2, 0.01, 0.0],
        [0.02, 0.04, 0.05, 0.0, 0.001, 0.0],
    );
    let upper = b.add_body(upper, parent, shoulder).unwrap();
    let elbow = Joint::revolute("elbow", Vector3::new(1.0, 0.0, 0.2))
        .with_parent_placement(placement([0.3, 0.0, 0.0], [0.0, 0.2, 0.0]));
    let fore = body(
        "fore",
        0.5,
        [0.15, 0.0, 0.01],
        [0.005, 0.02, 0.02, 0.0, 0.0, 0.0],
    );
    b.add_body(fore, Parent::Body(upper), elbow).unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(Clock { speed });
    (b.build().unwrap(), speed)
}

/// Richardson-extrapolated central difference of `f` at `t`, step 1e-3.
fn richardson(t: f64, f: impl Fn(f64) -> Vec<f64>) -> Vec<f64> {
    let central = |h: f64| {
        let (a, b) = (f(t + h), f(t - h));
        a.iter()
            .zip(&b)
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect::<Vec<f64>>()
    };
    let (d1, d2) = (central(1e-3), central(5e-4));
    d1.iter()
        .zip(&d2)
        .map(|(a, b)| (4.0 * b - a) / 3.0)
        .collect()
}

#[test]
fn the_time_column_without_prescribed_joints_is_the_elements_rate() {
    for free_base in [false, true] {
        let (model, speed) = arm(free_base);
        let (q, u, udot) = state(&model);
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        model
            .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
            .unwrap();
        let dtau = d.tau_wrt_t().unwrap().to_vec();
        for (r, &x) in dtau.iter().enumerate() {
            let want = if r == speed {
                -A * W * (W * T).cos()
            } else {
                0.0
            };
            assert_eq!(x, want, "free base {free_base}: speed {r}");
        }
        let want = richardson(T, |t| {
            let mut ws = Workspace::new(&model);
            let id = model.inverse_dynamics(&mut ws, t, &q, &u, &udot).unwrap();
            id.generalized_forces().to_vec()
        });
        for (x, w) in dtau.iter().zip(&want) {
            assert!(
                (x - w).abs() < 1e-9,
                "free base {free_base}: {dtau:?} vs {want:?}"
            );
        }
        model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
        let dudot = d.udot_wrt_t().unwrap().to_vec();
        let want = richardson(T, |t| {
            let mut ws = Workspace::new(&model);
            let mut out = vec![0.0; model.nu()];
            model.udot(&mut ws, t, &q, &u, &mut out).unwrap();
            out
        });
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        assert!(scale > 1.0, "the column is not trivial: {want:?}");
        for (x, w) in dudot.iter().zip(&want) {
            assert!(
                (x - w).abs() < 1e-8 * scale,
                "free base {free_base}: {dudot:?} vs {want:?}"
            );
        }
    }
}
