//! Tests for behaviour a cargo-mutants sample found unchecked (issue 20.15):
//! the articulated-body pivot test with a multi-DOF child, Radau5's Newton
//! work against SciPy's `Radau` (tests/data/radau_newton_scipy.json, from
//! scripts/radau_newton_scipy.py), and the `Dop853` accessors.

use kane::ode::{
    Dop853, Dop853Options, Integrator, OdeError, OdeSystem, Output, Radau5, Radau5Options,
    Tolerances,
};
use kane::{Body, EvalError, ForwardDynamics, Joint, Model, ModelBuilder, Parent, Workspace};
use nalgebra::{Matrix3, Vector3};

#[path = "common/van_der_pol.rs"]
mod van_der_pol;
use van_der_pol::VanDerPol;

// ---------------------------------------------------------------------------
// Articulated body: a near-singular multi-DOF parent with a multi-DOF child.

/// Perpendicular moment of the parent (kg m²).
const I_PERP: f64 = 2.0;

/// A spherical joint on the ground carrying a body with inertia
/// `I⊥ (1 − n nᵀ) + ε n nᵀ` about the joint (n = (1, 1, 0)/√2, mass centre
/// at the joint), and on it, at the same point, a spherical joint carrying a
/// sphere centred there with moment `c = (I⊥ + ε)/2`.
///
/// The child's joint takes up all of its rotational inertia, so the
/// parent's articulated pivots are those of its own inertia's Cholesky
/// factor in the order x, y, z: the second is `2 I⊥ ε / (I⊥ + ε)` ≈ 2ε,
/// after the cancellation of terms of size `J_yy + c = I⊥ + ε` (the parent's
/// own `J_yy` plus the `c` its child's joint removed). The documented rule
/// (a pivot not above 1e-13 of the terms that cancel is a dependent speed)
/// refuses it for ε ≤ 0.5e-13 I⊥.
fn gimbal(eps: f64) -> Model {
    let n = Vector3::new(1.0, 1.0, 0.0).normalize();
    let j = Matrix3::identity() * I_PERP - n * n.transpose() * (I_PERP - eps);
    let parent = Body::new("outer", 3.0, Vector3::zeros(), j).unwrap();
    let c = (I_PERP + eps) / 2.0;
    // A solid sphere: c = 2/5 m r².
    let (m, r) = (2.5, (c / (0.4 * 2.5)).sqrt());
    let child = Body::sphere("inner", m, r).unwrap();
    let mut mb = ModelBuilder::new();
    let p = mb
        .add_body(parent, Parent::Ground, Joint::spherical("outer"))
        .unwrap();
    mb.add_body(child, p, Joint::spherical("inner")).unwrap();
    mb.build().unwrap()
}

fn udot(model: &Model, method: ForwardDynamics) -> Result<Vec<f64>, EvalError> {
    let m = model.clone().with_forward_dynamics(method);
    let mut ws = Workspace::new(&m);
    let mut out = vec![0.0; m.nu()];
    m.udot(&mut ws, 0.0, &m.neutral_q(), &vec![0.0; m.nu()], &mut out)?;
    Ok(out)
}

#[test]
fn near_singular_parent_of_a_multi_dof_child_is_refused_by_both_paths() {
    // Catches the child joint's contribution to its parent's pivot scale
    // being subtracted instead of added: the scale would become
    // |J_yy − c| ≈ 0 and the ABA would accept a pivot of 0.4e-13 I⊥ that is
    // round-off of terms of size I⊥.
    let model = gimbal(0.2e-13 * I_PERP);
    match udot(&model, ForwardDynamics::ArticulatedBody) {
        Err(EvalError::MassMatrixNotPositiveDefinite { index, joint, .. }) => {
            // The parent's second speed (ABA eliminates the leaves first).
            assert_eq!((index, joint.as_str()), (1, "outer"));
        }
        other => panic!("articulated body: expected a singular mass matrix, got {other:?}"),
    }
    match udot(&model, ForwardDynamics::MassMatrix) {
        Err(EvalError::MassMatrixNotPositiveDefinite { .. }) => {}
        other => panic!("mass matrix: expected a singular mass matrix, got {other:?}"),
    }
}

#[test]
fn well_separated_parent_of_a_multi_dof_child_is_accepted_by_both_paths() {
    // The same gimbal with ε = 1e-9 I⊥ (pivot 2e-9 of the scale): both
    // paths solve it, and agree to the conditioning (cond M ≈ 1e9).
    let model = gimbal(1e-9 * I_PERP);
    let q = model.neutral_q();
    assert_eq!(q.len(), 8);
    let aba = udot(&model, ForwardDynamics::ArticulatedBody).unwrap();
    let mm = udot(&model, ForwardDynamics::MassMatrix).unwrap();
    // At rest with no load: no acceleration.
    assert!(aba.iter().chain(&mm).all(|a| *a == 0.0), "{aba:?} {mm:?}");
}

/// The parent of [`gimbal`] (`I⊥ = 2`) carrying, instead of a ball-jointed
/// sphere, a disk on a hinge along the parent's near-null direction n: the
/// disk's moment `c = 2` about n, `c/2` across. The hinge takes up `c` about
/// n, and the disk's moments across n leave the parent's near-null direction
/// alone (its `D` is the same shape with `I⊥' = I⊥ + c/2 = 3`). The parent's
/// second pivot is ≈ 2ε; the terms that cancel in it are `D_yy = I⊥'/2` plus
/// the `c n_y² = c/2` the hinge removed: 2.5. So ε = 1e-13 gives a pivot of
/// 2e-13 against a threshold of 2.5e-13: refused.
fn gimbal_with_rotor(eps: f64) -> Model {
    let n = Vector3::new(1.0, 1.0, 0.0).normalize();
    let nn = n * n.transpose();
    let j = Matrix3::identity() * I_PERP - nn * (I_PERP - eps);
    let parent = Body::new("outer", 3.0, Vector3::zeros(), j).unwrap();
    let c = 2.0;
    let disk = nn * c + (Matrix3::identity() - nn) * (c / 2.0);
    let rotor = Body::new("rotor", 1.5, Vector3::zeros(), disk).unwrap();
    let mut mb = ModelBuilder::new();
    let p = mb
        .add_body(parent, Parent::Ground, Joint::spherical("outer"))
        .unwrap();
    mb.add_body(rotor, p, Joint::revolute("spin", n)).unwrap();
    mb.build().unwrap()
}

#[test]
fn near_singular_parent_of_a_one_dof_child_is_refused_by_both_paths() {
    // Catches the 1-DOF child's contribution to its parent's pivot scale
    // dropped (`*=` or `-=` for `+=`): the threshold would fall to
    // 1e-13 D_yy = 1.5e-13 (or 0.5e-13) and the 2e-13 pivot pass.
    let model = gimbal_with_rotor(1e-13);
    match udot(&model, ForwardDynamics::ArticulatedBody) {
        Err(EvalError::MassMatrixNotPositiveDefinite { index, joint, .. }) => {
            assert_eq!((index, joint.as_str()), (1, "outer"));
        }
        other => panic!("articulated body: expected a singular mass matrix, got {other:?}"),
    }
    match udot(&model, ForwardDynamics::MassMatrix) {
        Err(EvalError::MassMatrixNotPositiveDefinite { .. }) => {}
        other => panic!("mass matrix: expected a singular mass matrix, got {other:?}"),
    }
    // Well separated (ε = 1e-9), both paths accept it.
    let fine = gimbal_with_rotor(1e-9);
    assert!(udot(&fine, ForwardDynamics::ArticulatedBody).is_ok());
    assert!(udot(&fine, ForwardDynamics::MassMatrix).is_ok());
}

// ---------------------------------------------------------------------------
// Radau5: the Newton iteration's work against SciPy's `Radau`.

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("data/radau_newton_scipy.json")).unwrap()
}

/// Robertson's kinetics, analytic Jacobian.
struct Robertson;

impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
        d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        d[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
        d[2] = 3e7 * y[1] * y[1];
        Ok(())
    }
    fn jacobian(
        &mut self,
        _t: f64,
        y: &[f64],
        _f: &[f64],
        jac: &mut [f64],
        _work: &mut [f64],
    ) -> Result<(), OdeError> {
        jac.copy_from_slice(&[
            -0.04,
            0.04,
            0.0,
            1e4 * y[2],
            -1e4 * y[2] - 6e7 * y[1],
            6e7 * y[1],
            1e4 * y[1],
            -1e4 * y[1],
            0.0,
        ]);
        Ok(())
    }
}

/// Work counts (accepted steps, evaluations, Jacobians, LU decompositions).
#[derive(Debug, Clone, Copy)]
struct Work {
    steps: f64,
    nfev: f64,
    njev: f64,
    nlu: f64,
}

/// Radau5's and SciPy's work for the problem `name` at `rtol`.
fn work(name: &str, rtol: f64) -> (Work, Work) {
    let all = reference();
    // Keys are Python's repr of rtol ("1e-05"): match them by value.
    let r = all[name]
        .as_object()
        .unwrap()
        .iter()
        .find(|(k, _)| k.parse::<f64>().unwrap() == rtol)
        .map(|(_, v)| v.clone())
        .unwrap();
    let count = |key: &str| r[key].as_f64().unwrap();
    let scipy = Work {
        steps: count("steps"),
        nfev: count("nfev"),
        njev: count("njev"),
        nlu: count("nlu"),
    };
    let (atol, y0, t_end): (Vec<f64>, Vec<f64>, f64) = match name {
        "van_der_pol" => (vec![rtol; 2], vec![2.0, 0.0], 20.0),
        _ => (
            vec![1e-6 * rtol, 1e-10 * rtol, 1e-6 * rtol],
            vec![1.0, 0.0, 0.0],
            1e5,
        ),
    };
    let opts = Radau5Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    });
    let mut stepper = Radau5::new(y0.len(), opts).unwrap();
    let mut integ = Integrator::new().output(Output::Final).max_steps(1_000_000);
    let sol = match name {
        "van_der_pol" => integ.run(&mut VanDerPol::default(), &mut stepper, 0.0, &y0, t_end),
        _ => integ.run(&mut Robertson, &mut stepper, 0.0, &y0, t_end),
    }
    .unwrap();
    let s = sol.stats;
    let ours = Work {
        steps: s.accepted_steps as f64,
        nfev: s.rhs_evaluations as f64,
        njev: s.jacobian_evaluations as f64,
        nlu: s.lu_decompositions as f64,
    };
    eprintln!("{name} rtol {rtol:e}: Radau5 {ours:?}, SciPy {scipy:?}");
    (ours, scipy)
}

#[test]
fn newton_work_on_stiff_problems_matches_scipy_radau() {
    // Same method, step-size controller, Newton stopping rule and Jacobian
    // update rule (a new Jacobian when Newton needed more than two
    // iterations at a contraction rate above 1e-3) as SciPy's Radau, with
    // analytic Jacobians. The Jacobian count is the sharpest witness of the
    // Newton norm: it counts the iterations that contracted slowly as
    // measured by that norm. Measured: steps and evaluations within 2.5 %,
    // Jacobians within 1.3 % (identical at three of the six points), LU
    // decompositions within 3.6 %.
    //
    // Catches a Newton norm that leaves the complex part of the increment
    // unscaled (`% sc` for `/ sc`): the Jacobians then fall 3-13 % below
    // SciPy's (Robertson at rtol 1e-3: 20 against 23).
    for name in ["van_der_pol", "robertson"] {
        for rtol in [1e-3, 1e-5, 1e-7] {
            let (ours, scipy) = work(name, rtol);
            assert!(
                (ours.steps - scipy.steps).abs() <= 0.05 * scipy.steps,
                "{name} rtol {rtol:e}: {ours:?} against SciPy {scipy:?}"
            );
            assert!(
                (ours.nfev - scipy.nfev).abs() <= 0.05 * scipy.nfev,
                "{name} rtol {rtol:e}: {ours:?} against SciPy {scipy:?}"
            );
            assert!(
                (ours.njev - scipy.njev).abs() <= 0.02 * scipy.njev + 1.0,
                "{name} rtol {rtol:e}: {ours:?} against SciPy {scipy:?}"
            );
            assert!(
                (ours.nlu - scipy.nlu).abs() <= 0.06 * scipy.nlu,
                "{name} rtol {rtol:e}: {ours:?} against SciPy {scipy:?}"
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Dop853 accessors.

fn dop853(dim: usize, rtol: f64) -> Dop853 {
    Dop853::new(
        dim,
        Dop853Options::with_tol(Tolerances {
            rtol,
            atol: 1e-9.into(),
        }),
    )
    .unwrap()
}

#[test]
fn dop853_reports_its_dimension_and_the_rtol_in_force() {
    for dim in [1, 3, 17] {
        assert_eq!(dop853(dim, 1e-6).dim(), dim);
    }
    for rtol in [0.5, 3.7e-5, 1e-11, 1e-13] {
        assert_eq!(dop853(2, rtol).rtol(), rtol);
    }
    // Below 100 eps, 100 eps is in force (as for SciPy).
    assert_eq!(dop853(2, 1e-20).rtol(), Tolerances::MIN_RTOL);
    assert_eq!(Tolerances::MIN_RTOL, 100.0 * f64::EPSILON);
}

#[test]
fn dop853_last_step_ends_where_the_integration_ended() {
    // Catches `last_step` returning a constant: the last accepted step
    // (t0, h) ends at t_end, forwards and backwards.
    for (t_end, sign) in [(3.0, 1.0), (-2.0, -1.0)] {
        let mut sys = kane::ode::FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0]);
        let mut stepper = dop853(1, 1e-8);
        let sol = Integrator::new()
            .output(Output::Final)
            .run(&mut sys, &mut stepper, 0.0, &[1.0], t_end)
            .unwrap();
        let (t0, h) = stepper.last_step();
        assert!(sol.stats.accepted_steps > 2);
        assert!(h * sign > 0.0 && (h.abs()) < t_end.abs(), "{t0} {h}");
        assert!(
            ((t0 + h) - t_end).abs() <= 1e-15 * t_end.abs(),
            "{t0} + {h}"
        );
        assert!(t0 * sign > 0.0);
    }
}
