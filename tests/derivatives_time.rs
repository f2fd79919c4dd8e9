//! The explicit time derivatives of the dynamics (`DynamicsDerivatives::
//! tau_wrt_t`, `udot_wrt_t`): ∂τ/∂t at fixed (q, u, du/dt) and ∂(du/dt)/∂t
//! at fixed (q, u), from the prescribed joints' rates, accelerations and
//! jerks and the force elements' stated time rates.
//!
//! Checked against Richardson-extrapolated central differences in t of
//! `Model::inverse_dynamics` and `Model::udot` (independent code: the
//! kinematics pass samples each motion at t ± h, then the recursive
//! Newton-Euler pass or the forward dynamics), on the hand-built tree of
//! `tests/derivatives.rs` (a sinusoidal elbow) and on a tree with 1 − cos,
//! polynomial, sum and sinusoidal prescribed joints stacked on each other
//! and on free and spherical joints, fixed and floating base, gravity and
//! spring-dampers. The refusal cases: a motion without jerk, an element
//! without a stated time dependence, a non-finite jerk.
//!
//! Bound: with `h = 1e-3` the extrapolated difference carries O(h⁴ |f⁽⁵⁾|)
//! truncation and O(ε |f| / h) round-off relative to `max(1, |f|∞)`
//! (≈ 1e-12 here: the motions' frequencies are at most 2 rad/s); the
//! measured worst is printed; 1e-8 is far below what a missing term gives
//! (each of the jerk, the advanced rate and the turned axis changes the
//! result by 1e-3 and more).

#[allow(dead_code)]
#[path = "derivatives_tree/mod.rs"]
mod derivatives_tree;

use std::sync::Arc;

use derivatives_tree::{T, body, placement, state, tree};
use kane::kinematics::Kinematics;
use kane::motion::{
    Constant, FnMotion, MotionSample, OneMinusCos, Polynomial, PrescribedMotion, Sinusoid, Sum,
};
use kane::{
    Drive, DynamicsDerivatives, EvalError, ForceAccumulator, ForceDerivatives, ForceElement, Joint,
    Model, ModelBuilder, Parent, SpringDamper, UniformGravity, Workspace,
};
use nalgebra::Vector3;

const H: f64 = 1e-3;
const TOL: f64 = 1e-8;

/// Richardson-extrapolated central difference of `f` at `t`.
fn richardson(t: f64, f: impl Fn(f64) -> Vec<f64>) -> Vec<f64> {
    let central = |h: f64| -> Vec<f64> {
        let (p, m) = (f(t + h), f(t - h));
        p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
    };
    let (d1, d2) = (central(H), central(H / 2.0));
    d1.iter()
        .zip(&d2)
        .map(|(a, b)| (4.0 * b - a) / 3.0)
        .collect()
}

fn relative(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(want)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

/// The tree of prescribed motions of every library kind: a 1 − cos crank
/// on the root, a free link with a spring on it, a polynomial prismatic
/// lift below that, a spherical wrist, a sum-driven spinner on the root
/// carrying a free pod, and a sinusoidal tip on the pod.
fn timed_builder(free_root: bool, tip: Arc<dyn PrescribedMotion>) -> ModelBuilder {
    let mut b = ModelBuilder::new();
    let root_joint = if free_root {
        Joint::free("root")
    } else {
        Joint::revolute("root", Vector3::new(0.3, -0.2, 1.0))
    };
    let i = [0.2, 0.3, 0.25, 0.01, -0.02, 0.015];
    let base = b
        .add_body(
            body("base", 2.5, [0.05, -0.03, 0.02], i),
            Parent::Ground,
            root_joint.with_parent_placement(placement([0.1, -0.2, 0.3], [0.2, 0.1, -0.1])),
        )
        .unwrap();
    let crank = b
        .add_body(
            body(
                "crank",
                0.9,
                [0.2, 0.01, -0.02],
                [0.03, 0.05, 0.06, 0.001, 0.0, 0.002],
            ),
            base,
            Joint::revolute("crank", Vector3::new(0.0, 0.3, 1.0))
                .with_parent_placement(placement([0.3, 0.1, 0.0], [0.0, 0.2, 0.1]))
                .prescribed(OneMinusCos {
                    amplitude: 0.6,
                    angular_frequency: 1.7,
                }),
        )
        .unwrap();
    let link = b
        .add_body(
            body(
                "link",
                0.7,
                [0.25, 0.0, 0.02],
                [0.02, 0.04, 0.05, 0.0, 0.001, 0.0],
            ),
            crank,
            Joint::revolute("knee", Vector3::new(1.0, 0.1, 0.2))
                .with_parent_placement(placement([0.4, 0.0, 0.05], [0.1, 0.0, 0.3])),
        )
        .unwrap();
    let lift = b
        .add_body(
            body(
                "lift",
                0.4,
                [0.0, 0.04, 0.01],
                [0.003, 0.004, 0.002, 0.0, 0.0, 0.0003],
            ),
            link,
            Joint::prismatic("lift", Vector3::new(0.2, 1.0, -0.1))
                .with_parent_placement(placement([0.3, 0.05, 0.0], [0.0, -0.1, 0.2]))
                .prescribed(Polynomial {
                    coefficients: vec![0.05, -0.2, 0.3, 0.4, -0.25],
                }),
        )
        .unwrap();
    b.add_body(
        body(
            "hand",
            0.3,
            [0.02, 0.03, 0.04],
            [0.002, 0.003, 0.0015, 0.0002, 0.0, 0.0001],
        ),
        lift,
        Joint::spherical("wrist")
            .with_parent_placement(placement([0.1, 0.0, 0.05], [0.0, 0.3, 0.0]))
            .with_child_placement(placement([0.0, 0.02, 0.03], [0.1, 0.0, 0.2])),
    )
    .unwrap();
    let spin = b
        .add_body(
            body(
                "spin",
                0.6,
                [0.03, -0.02, 0.1],
                [0.01, 0.012, 0.008, 0.001, 0.0, 0.0],
            ),
            base,
            Joint::revolute("spin", Vector3::new(0.1, 1.0, 0.3))
                .with_parent_placement(placement([-0.2, 0.1, 0.0], [0.0, 0.1, 0.2]))
                .prescribed(Sum(vec![
                    Arc::new(Sinusoid {
                        amplitude: 0.4,
                        angular_frequency: 2.0,
                        phase: 0.3,
                        offset: 0.1,
                    }),
                    Arc::new(Polynomial {
                        coefficients: vec![0.0, 0.3, -0.1, 0.05],
                    }),
                    Arc::new(Constant(0.2)),
                ])),
        )
        .unwrap();
    let pod = b
        .add_body(
            body(
                "pod",
                0.5,
                [0.01, -0.02, 0.04],
                [0.003, 0.004, 0.005, 0.0001, 0.0002, 0.0],
            ),
            spin,
            Joint::free("tether")
                .with_parent_placement(placement([0.1, 0.3, -0.1], [0.2, 0.1, 0.0]))
                .with_child_placement(placement([0.02, 0.0, 0.01], [0.0, -0.1, 0.3])),
        )
        .unwrap();
    b.add_body(
        body(
            "tip",
            0.2,
            [0.1, 0.0, 0.01],
            [0.001, 0.002, 0.002, 0.0, 0.0, 0.0001],
        ),
        pod,
        Joint::revolute("tip", Vector3::new(0.0, 0.2, 1.0))
            .with_parent_placement(placement([0.05, 0.1, 0.0], [0.3, 0.0, -0.2]))
            .with_drive(Drive::Prescribed(tip)),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.2, -0.4, -9.81),
    });
    b.add_force(SpringDamper {
        joint: link,
        stiffness: 30.0,
        damping: 1.2,
        rest: 0.1,
    });
    b.add_force(SpringDamper {
        joint: lift,
        stiffness: 12.0,
        damping: 0.5,
        rest: 0.0,
    });
    b
}

fn tip_sinusoid() -> Arc<dyn PrescribedMotion> {
    Arc::new(Sinusoid {
        amplitude: 0.5,
        angular_frequency: 1.9,
        phase: -0.4,
        offset: 0.0,
    })
}

fn timed(free_root: bool) -> Model {
    timed_builder(free_root, tip_sinusoid()).build().unwrap()
}

/// `∂τ/∂t` and `∂(du/dt)/∂t` of `model` against differences; returns the
/// worst relative errors.
fn check(model: &Model, what: &str) -> (f64, f64) {
    let (q, u, udot) = state(model);
    let mut ws = Workspace::new(model);
    let mut d = DynamicsDerivatives::new(model);
    model
        .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
        .unwrap();
    let dtau = d.tau_wrt_t().unwrap().to_vec();
    let want = richardson(T, |t| {
        let mut ws = Workspace::new(model);
        let id = model.inverse_dynamics(&mut ws, t, &q, &u, &udot).unwrap();
        id.generalized_forces().to_vec()
    });
    let e_tau = relative(&dtau, &want);
    model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
    let dudot = d.udot_wrt_t().unwrap().to_vec();
    let want = richardson(T, |t| {
        let mut ws = Workspace::new(model);
        let mut out = vec![0.0; model.nu()];
        model.udot(&mut ws, t, &q, &u, &mut out).unwrap();
        out
    });
    let e_udot = relative(&dudot, &want);
    // The time column is not trivially small here.
    assert!(want.iter().any(|x| x.abs() > 1e-2), "{what}: {want:?}");
    println!("{what}: dtau/dt {e_tau:.1e}, d(du/dt)/dt {e_udot:.1e}");
    assert!(e_tau < TOL, "{what}: dtau/dt {e_tau:e}");
    assert!(e_udot < TOL, "{what}: d(du/dt)/dt {e_udot:e}");
    (e_tau, e_udot)
}

#[test]
fn time_derivatives_agree_with_richardson_differences() {
    check(&tree(true), "derivatives tree, free root");
    check(&tree(false), "derivatives tree, fixed base");
    check(&timed(true), "timed tree, free root");
    check(&timed(false), "timed tree, fixed base");
}

/// An element with an explicit time law on the fixed base's root
/// (revolute: q_0 is its angle), `F_0 = a sin(ω t) − k q_0`, which states
/// its rate (or, `states_rate: false`, states nothing: taken as
/// time-invariant).
#[derive(Debug)]
struct Tide {
    states_rate: bool,
}

impl ForceElement for Tide {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        f: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let q = kin.q()[0];
        f.add_generalized_force(0, 0.8 * (1.3 * kin.time()).sin() - 2.0 * q)
    }

    fn add_derivatives(
        &self,
        _: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        d.add_generalized_stiffness(0, 0, -2.0)
    }

    fn add_time_derivative(
        &self,
        kin: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        if self.states_rate {
            d.add_generalized_time_rate(0, 0.8 * 1.3 * (1.3 * kin.time()).cos())
        } else {
            // What an element that predates add_time_derivative does.
            let _ = (kin, d);
            Ok(())
        }
    }
}

/// An element that implements `add_derivatives` and keeps the default of
/// `add_time_derivative`.
#[derive(Debug)]
struct Silent;

impl ForceElement for Silent {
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
        _: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }
}

#[test]
fn a_force_element_states_its_time_rate() {
    let mut b = timed_builder(false, tip_sinusoid());
    b.add_force(Tide { states_rate: true });
    check(&b.build().unwrap(), "timed tree with an explicit time law");
    // Stating nothing is taken at its word: the column then misses the
    // rate a ω cos(ω t) on speed 0, and nothing else.
    let mut b = timed_builder(false, tip_sinusoid());
    b.add_force(Tide { states_rate: false });
    let silent = b.build().unwrap();
    let mut b = timed_builder(false, tip_sinusoid());
    b.add_force(Tide { states_rate: true });
    let stated = b.build().unwrap();
    let (q, u, udot) = state(&stated);
    let column = |m: &Model| {
        let mut ws = Workspace::new(m);
        let mut d = DynamicsDerivatives::new(m);
        m.inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
            .unwrap();
        d.tau_wrt_t().unwrap().to_vec()
    };
    let (a, b) = (column(&silent), column(&stated));
    assert!((a[0] - b[0] - 0.8 * 1.3 * (1.3 * T).cos()).abs() < 1e-12);
    assert_eq!(a[1..], b[1..]);
}

/// Both time accessors refuse with `DerivativesUnavailable`, naming the
/// same culprit; returns it.
fn unavailable(d: &DynamicsDerivatives) -> String {
    let name = |e: EvalError| match e {
        EvalError::DerivativesUnavailable { element, .. } => element,
        other => panic!("{other:?}"),
    };
    let a = name(d.tau_wrt_t().unwrap_err());
    assert_eq!(a, name(d.udot_wrt_t().unwrap_err()));
    a
}

/// A model whose time column is unavailable: the call succeeds, the q and
/// u derivatives equal those of `reference` (the same dynamics with a
/// complete time column) bit for bit, and both time accessors refuse,
/// naming the culprit.
fn refused(model: &Model, reference: &Model) -> String {
    let (q, u, _) = state(model);
    let mut ws = Workspace::new(model);
    let mut d = DynamicsDerivatives::new(model);
    model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
    let mut ws_ref = Workspace::new(reference);
    let mut d_ref = DynamicsDerivatives::new(reference);
    reference
        .udot_derivatives(&mut ws_ref, &mut d_ref, T, &q, &u)
        .unwrap();
    assert!(d_ref.udot_wrt_t().is_ok());
    assert_eq!(d.udot_wrt_q(), d_ref.udot_wrt_q());
    assert_eq!(d.udot_wrt_u(), d_ref.udot_wrt_u());
    assert_eq!(d.udot(), d_ref.udot());
    let named = unavailable(&d);
    // The inverse dynamics' derivatives refuse the same way.
    let udot = d.udot().to_vec();
    model
        .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
        .unwrap();
    assert_eq!(unavailable(&d), named);
    named
}

fn cubic() -> FnMotion<impl Fn(f64) -> MotionSample + Send + Sync> {
    FnMotion::new(|t: f64| MotionSample {
        position: 0.3 * t * t * t,
        velocity: 0.9 * t * t,
        acceleration: 1.8 * t,
    })
}

#[test]
fn a_motion_without_jerk_leaves_the_time_column_unavailable_naming_its_joint() {
    let reference = timed_builder(false, Arc::new(cubic().with_jerk(|_| 1.8)))
        .build()
        .unwrap();
    check(&reference, "timed tree, an FnMotion with its jerk");
    let model = timed_builder(false, Arc::new(cubic())).build().unwrap();
    let named = refused(&model, &reference);
    assert_eq!(named, "prescribed motion of joint `tip`");
    // A sum with one term without jerk has none.
    let sum = Sum(vec![Arc::new(cubic()), Arc::new(Constant(0.0))]);
    let model = timed_builder(false, Arc::new(sum)).build().unwrap();
    assert_eq!(
        refused(&model, &reference),
        "prescribed motion of joint `tip`"
    );
}

#[test]
fn an_element_without_a_stated_time_dependence_is_named() {
    let reference = timed(true);
    let mut b = timed_builder(true, tip_sinusoid());
    b.add_force(Silent);
    let named = refused(&b.build().unwrap(), &reference);
    assert!(named.ends_with("Silent"), "{named}");
    // An element that says nothing in its own add_time_derivative is taken
    // at its word (time-invariant); a joint without jerk is named before
    // any element.
    let mut b = timed_builder(true, Arc::new(cubic()));
    b.add_force(Silent);
    let (q, u, _) = state(&reference);
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
    assert_eq!(unavailable(&d), "prescribed motion of joint `tip`");
}

#[test]
fn a_non_finite_jerk_fails_the_call_naming_the_joint() {
    let model = timed_builder(false, Arc::new(cubic().with_jerk(|_| f64::INFINITY)))
        .build()
        .unwrap();
    let (q, u, udot) = state(&model);
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    for e in [
        model
            .udot_derivatives(&mut ws, &mut d, T, &q, &u)
            .unwrap_err(),
        model
            .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
            .unwrap_err(),
    ] {
        match e {
            EvalError::NonFiniteInput { source_name, .. } => {
                assert!(source_name.contains("joint `tip`"), "{source_name}")
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn no_time_dependence_gives_exactly_zero() {
    // No prescribed joint, or only locked ones (Constant), and
    // time-invariant elements: ∂/∂t is exactly zero, not round-off.
    for locked in [false, true] {
        let mut b = ModelBuilder::new();
        let base = b
            .add_body(
                body(
                    "base",
                    2.0,
                    [0.1, 0.0, 0.02],
                    [0.2, 0.3, 0.25, 0.01, 0.0, 0.02],
                ),
                Parent::Ground,
                Joint::free("root"),
            )
            .unwrap();
        let arm = b
            .add_body(
                body(
                    "arm",
                    0.8,
                    [0.2, 0.01, 0.0],
                    [0.02, 0.04, 0.05, 0.0, 0.001, 0.0],
                ),
                base,
                Joint::revolute("shoulder", Vector3::new(0.0, 1.0, 0.3))
                    .with_parent_placement(placement([0.2, 0.1, 0.0], [0.1, 0.0, 0.2])),
            )
            .unwrap();
        let elbow = Joint::revolute("elbow", Vector3::new(1.0, 0.0, 0.2))
            .with_parent_placement(placement([0.3, 0.0, 0.0], [0.0, 0.2, 0.0]));
        let elbow = if locked {
            elbow.prescribed(Constant(0.4))
        } else {
            elbow
        };
        b.add_body(
            body(
                "fore",
                0.5,
                [0.15, 0.0, 0.01],
                [0.005, 0.02, 0.02, 0.0, 0.0, 0.0],
            ),
            arm,
            elbow,
        )
        .unwrap();
        b.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, 0.0, -9.81),
        });
        b.add_force(SpringDamper {
            joint: arm,
            stiffness: 20.0,
            damping: 0.8,
            rest: 0.1,
        });
        let model = b.build().unwrap();
        let (q, u, udot) = state(&model);
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        model
            .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
            .unwrap();
        assert!(d.tau_wrt_t().unwrap().iter().all(|&x| x == 0.0));
        assert!(d.udot_wrt_t().is_err());
        model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
        assert!(d.tau_wrt_t().unwrap().iter().all(|&x| x == 0.0));
        assert!(d.udot_wrt_t().unwrap().iter().all(|&x| x == 0.0));
        // The inverse dynamics' derivatives alone leave no stale du/dt column.
        model
            .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
            .unwrap();
        assert!(d.udot_wrt_t().is_err());
    }
}

/// No time column of an earlier call is ever returned: after a failed call,
/// and for d(du/dt)/dt after the inverse dynamics' derivatives (which do
/// not form it), the accessors refuse.
#[test]
fn a_failed_or_inverse_only_call_leaves_no_stale_time_column() {
    let model = timed(false);
    let (q, u, udot) = state(&model);
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    assert!(d.tau_wrt_t().is_err() && d.udot_wrt_t().is_err());
    model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
    assert!(d.tau_wrt_t().is_ok() && d.udot_wrt_t().is_ok());
    let mut bad = q.clone();
    bad[0] = f64::NAN;
    assert!(
        model
            .udot_derivatives(&mut ws, &mut d, T, &bad, &u)
            .is_err()
    );
    assert!(d.tau_wrt_t().is_err() && d.udot_wrt_t().is_err());
    model
        .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
        .unwrap();
    assert!(d.tau_wrt_t().is_ok());
    let e = d.udot_wrt_t().unwrap_err().to_string();
    assert!(e.contains("inverse_dynamics_derivatives"), "{e}");
}

/// The exact state Jacobian holds t fixed: a jerk that fails the time
/// column does not fail it.
#[test]
fn the_exact_state_jacobian_skips_the_time_column() {
    use kane::ode::OdeSystem;
    let model = timed_builder(false, Arc::new(cubic().with_jerk(|_| f64::INFINITY)))
        .build()
        .unwrap();
    let (q, u, _) = state(&model);
    let y: Vec<f64> = q.iter().chain(&u).copied().collect();
    let n = y.len();
    let mut sys = kane::MultibodySystem::new(&model).with_jacobian(kane::JacobianMethod::Exact);
    let (mut f, mut jac, mut work) = (vec![0.0; n], vec![f64::NAN; n * n], vec![0.0; 5 * n]);
    sys.rhs(T, &y, &mut f).unwrap();
    sys.jacobian(T, &y, &f, &mut jac, &mut work).unwrap();
    assert!(jac.iter().all(|x| x.is_finite()));
}
