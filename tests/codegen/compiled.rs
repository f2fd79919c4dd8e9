//! The generated Rust, compiled: bit for bit the recorded graph, and the
//! generic core's du/dt and dq/dt to round-off, at 1,000 random states per
//! model; its checked entry points refuse what the generic model refuses.

use crate::agreement::{backward_error, random_state, rel_err};
use crate::common::Rng;
use crate::regenerate;
use kane::codegen::{self, GeneratedEquations};
use kane::models::space_robot::SpaceRobotEquations;
use kane::{EvalError, Model, Workspace};

#[path = "generated/bicycle.rs"]
mod bicycle;
#[path = "generated/chain12.rs"]
mod chain12;
#[cfg(feature = "urdf")]
#[path = "generated/panda.rs"]
mod panda;

/// Checks that every du/dt of `eq` is bit for bit the interpreted graph's,
/// solves the generic core's equations to a backward error of 1e-14, and
/// that its dq/dt is the core's; returns the largest difference of du/dt
/// from the core's (relative, `rel_err`).
fn compare(model: &Model, name: &str, eq: &dyn GeneratedEquations) -> f64 {
    let code = codegen::generate(model, name).unwrap();
    let mut ws = Workspace::new(model);
    let mut rng = Rng(11);
    let (nq, nu) = (model.nq(), model.nu());
    let (mut a, mut b, mut c) = (vec![0.0; nu], vec![0.0; nu], vec![0.0; nu]);
    let (mut qa, mut qb) = (vec![0.0; nq], vec![0.0; nq]);
    let (mut eu, mut eq_, mut eb) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..1000 {
        let (t, q, u) = random_state(model, &mut rng);
        eq.udot(t, &q, &u, &mut a).unwrap();
        code.interpret(t, &q, &u, &mut c).unwrap();
        assert!(
            a.iter().zip(&c).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}: compiled {a:?} != interpreted {c:?}"
        );
        model.udot(&mut ws, t, &q, &u, &mut b).unwrap();
        eu = eu.max(rel_err(&a, &b));
        eb = eb.max(backward_error(model, &mut ws, t, &q, &u, &a));
        eq.qdot(&q, &u, &mut qa).unwrap();
        model.qdot(&q, &u, &mut qb).unwrap();
        eq_ = eq_.max(rel_err(&qa, &qb));
    }
    println!("{name}: du/dt {eu:.2e} from the core's (backward error {eb:.2e}), dq/dt {eq_:.2e}");
    assert!(eb <= 1e-14, "{name}: backward error {eb:e}");
    assert!(eq_ == 0.0, "{name}: dq/dt differs by {eq_:e}");
    eu
}

#[test]
fn space_robot() {
    compare(
        &regenerate::space_robot(),
        "space_robot",
        &SpaceRobotEquations,
    );
}

#[test]
fn chain12() {
    compare(
        &regenerate::chain12(),
        "chain12",
        &chain12::Chain12Equations,
    );
}

#[test]
fn bicycle() {
    compare(
        &regenerate::bicycle(),
        "bicycle",
        &bicycle::BicycleEquations,
    );
}

#[cfg(feature = "urdf")]
#[test]
fn panda() {
    compare(&regenerate::panda(), "panda", &panda::PandaEquations);
}

#[test]
fn checked_entry_points_refuse_what_the_model_refuses() {
    let e = SpaceRobotEquations;
    let (q, u) = (regenerate::space_robot().neutral_q(), vec![0.0; 6]);
    let mut out = vec![0.0; 6];
    let err = e.udot(0.0, &q[..6], &u, &mut out).unwrap_err();
    assert!(matches!(err, EvalError::StateLength { .. }), "{err}");
    let mut bad = q.clone();
    bad[0] = f64::NAN;
    let err = e.udot(0.0, &bad, &u, &mut out).unwrap_err();
    assert!(
        matches!(err, EvalError::NonFiniteState { index: 0, .. }),
        "{err}"
    );
    let err = e.udot(f64::INFINITY, &q, &u, &mut out).unwrap_err();
    assert!(
        matches!(err, EvalError::NonFiniteState { what: "t", .. }),
        "{err}"
    );
    let mut zero_quaternion = q.clone();
    zero_quaternion[3..7].fill(0.0);
    let err = e.udot(0.0, &zero_quaternion, &u, &mut out).unwrap_err();
    assert!(
        matches!(&err, EvalError::DegenerateQuaternion { joint, index: 3, .. } if joint == "satellite"),
        "{err}"
    );
    // Below sqrt(f64::MIN_POSITIVE) the norm carries no attitude.
    let mut tiny_quaternion = q.clone();
    tiny_quaternion[3..7].copy_from_slice(&[1e-160, 0.0, 0.0, 0.0]);
    let err = e.udot(0.0, &tiny_quaternion, &u, &mut out).unwrap_err();
    assert!(
        matches!(&err, EvalError::DegenerateQuaternion { index: 3, .. }),
        "{err}"
    );
    let mut bad_u = u.clone();
    bad_u[4] = f64::INFINITY;
    let err = e.udot(0.0, &q, &bad_u, &mut out).unwrap_err();
    assert!(
        matches!(
            err,
            EvalError::NonFiniteState {
                what: "u",
                index: 4,
                ..
            }
        ),
        "{err}"
    );
    let mut huge = u.clone();
    huge[3] = 1e200;
    huge[4] = 1e200;
    let err = e.udot(0.0, &q, &huge, &mut out).unwrap_err();
    assert!(matches!(err, EvalError::Overflow { .. }), "{err}");
    let mut qdot = vec![0.0; 7];
    assert!(e.qdot(&q, &u[..5], &mut qdot).is_err());
}

/// The ODE system hands an overflowing du/dt entry to the stepper as the
/// non-finite value it is, in its place in dy/dt (after the nq entries of
/// dq/dt), so that the step is rejected; other errors end the integration.
#[test]
fn the_ode_system_hands_an_overflow_to_the_stepper_as_non_finite() {
    use kane::ode::OdeSystem;
    let mut system = codegen::GeneratedSystem::new(SpaceRobotEquations);
    let (nq, nu) = (SpaceRobotEquations::NQ, SpaceRobotEquations::NU);
    assert_eq!(system.dim(), nq + nu);
    let mut y = regenerate::space_robot().neutral_q();
    y.extend([0.0, 0.0, 0.0, 1e200, 1e200, 0.0]);
    let mut out = vec![0.0; nu];
    let err = SpaceRobotEquations.udot(0.0, &y[..nq], &y[nq..], &mut out);
    let Err(EvalError::Overflow { index, .. }) = err else {
        panic!("{err:?}")
    };
    let mut dydt = vec![0.0; nq + nu];
    system.rhs(0.0, &y, &mut dydt).unwrap();
    assert!(!dydt[nq + index].is_finite(), "{dydt:?}");
    assert!(dydt[..nq].iter().all(|x| x.is_finite()), "{dydt:?}");
    y[0] = f64::NAN;
    assert!(system.rhs(0.0, &y, &mut dydt).is_err());
}

#[test]
fn the_operation_counts_are_the_listings() {
    let count = |m: &Model, name: &str| codegen::generate(m, name).unwrap().operations().0.total();
    assert_eq!(
        SpaceRobotEquations::OPERATIONS,
        count(&regenerate::space_robot(), "space_robot")
    );
    assert_eq!(
        chain12::Chain12Equations::OPERATIONS,
        count(&regenerate::chain12(), "chain12")
    );
    assert_eq!(
        bicycle::BicycleEquations::OPERATIONS,
        count(&regenerate::bicycle(), "bicycle")
    );
    #[cfg(feature = "urdf")]
    assert_eq!(
        panda::PandaEquations::OPERATIONS,
        count(&regenerate::panda(), "panda")
    );
}

/// The quaternion test of the checked entry points (a fast path on the
/// squared norm, the root only near the limit) refuses exactly the
/// quaternions the generic model refuses, with the same reported norm, at
/// and around both the limit sqrt(f64::MIN_POSITIVE) = 2^-511 and the fast
/// path's bound (squared norm 4·MIN_POSITIVE, norm 2^-510).
#[test]
fn the_quaternion_norm_limit_is_the_models_to_the_last_bit() {
    let e = SpaceRobotEquations;
    let model = regenerate::space_robot();
    let (mut q, u) = (model.neutral_q(), vec![0.1; 6]);
    let (mut a, mut b) = (vec![0.0; 7], vec![0.0; 7]);
    let (mut refused, mut accepted) = (0, 0);
    let limit = 2f64.powi(-511);
    // Norms near the limit for one, two and four equal components, and near
    // the fast path's bound.
    let bases = [
        limit,
        limit / 2f64.sqrt(),
        limit / 2.0,
        2.0 * limit,
        limit * 2f64.sqrt(),
    ];
    for base in bases {
        for k in -4i64..=4 {
            let s = f64::from_bits((base.to_bits() as i64 + k) as u64);
            for comps in [[s, 0.0, 0.0, 0.0], [0.0, s, s, 0.0], [s, -s, s, -s]] {
                q[3..7].copy_from_slice(&comps);
                let (g, m) = (e.qdot(&q, &u, &mut a), model.qdot(&q, &u, &mut b));
                match (g, m) {
                    (Ok(()), Ok(())) => accepted += 1,
                    (
                        Err(EvalError::DegenerateQuaternion { norm: ng, .. }),
                        Err(EvalError::DegenerateQuaternion { norm: nm, .. }),
                    ) => {
                        assert_eq!(ng.to_bits(), nm.to_bits(), "{comps:?}");
                        refused += 1;
                    }
                    (g, m) => panic!("{comps:?}: generated {g:?}, model {m:?}"),
                }
            }
        }
    }
    // A squared norm one ulp above MIN_POSITIVE (2^-1022 + 2^-1074) whose
    // root rounds to the limit itself: refused, although n² > MIN_POSITIVE.
    q[3..7].copy_from_slice(&[limit, 2f64.powi(-537), 0.0, 0.0]);
    let err = e.qdot(&q, &u, &mut a).unwrap_err();
    assert!(
        matches!(err, EvalError::DegenerateQuaternion { norm, .. } if norm == limit),
        "{err}"
    );
    assert!(model.qdot(&q, &u, &mut b).is_err());
    // Both outcomes occur on both sides of the limit.
    assert!(
        refused > 12 && accepted > 12,
        "{refused} refused, {accepted} accepted"
    );
}
