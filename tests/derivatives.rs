//! The exact derivatives of the inverse and forward dynamics
//! (`Model::inverse_dynamics_derivatives`, `Model::udot_derivatives`) on a
//! hand-built tree with every joint kind: a free root (the computation
//! frame), a revolute arm with a spring-damper, a prescribed revolute, a
//! prismatic slider, a spherical wrist, a planar joint, and a free joint
//! below another body (its across-joint bias `v_t ×ᵐ v_r`), all with
//! gravity and non-trivial placements.
//!
//! Checked against Richardson-extrapolated central differences of
//! `Model::inverse_dynamics` and `Model::udot` along the model's own
//! retraction (independent code: the kinematics pass, the recursive
//! Newton-Euler pass and the forward dynamics), `∂τ/∂(du/dt)` against the
//! composite-rigid-body mass matrix, and `M⁻¹ M = 1`.
//!
//! Bound for the differences: with `h = 1e-3` the extrapolated difference
//! `(4 D(h/2) − D(h))/3` has truncation error O(h⁴ |f⁽⁵⁾|) ≈ 1e-12 and
//! round-off O(ε |f| / h) ≈ 1e-13 relative to the scale `max(1, |f|∞)` of
//! the quantity; the measured worst is printed by the test (about 1e-10 and
//! below, see the assertions), and `1e-8` is far below what a wrong or
//! missing term gives (1e-3 and more: each was checked by removing it).

#[allow(dead_code)]
#[path = "derivatives_tree/mod.rs"]
mod derivatives_tree;

use derivatives_tree::{T, state, tree, tree_builder};
use kane::kinematics::Kinematics;
use kane::{DynamicsDerivatives, EvalError, ForceAccumulator, ForceElement, Model, Workspace};
use nalgebra::DMatrix;

const H: f64 = 1e-3;
const TOL: f64 = 1e-8;

/// Richardson-extrapolated central difference of `f` at 0 along a scalar.
fn richardson(mut f: impl FnMut(f64) -> Vec<f64>) -> Vec<f64> {
    let mut central = |h: f64| -> Vec<f64> {
        let (p, m) = (f(h), f(-h));
        p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
    };
    let (d1, d2) = (central(H), central(H / 2.0));
    d1.iter()
        .zip(&d2)
        .map(|(a, b)| (4.0 * b - a) / 3.0)
        .collect()
}

fn tau(model: &Model, q: &[f64], u: &[f64], udot: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    let id = model.inverse_dynamics(&mut ws, T, q, u, udot).unwrap();
    id.generalized_forces().to_vec()
}

fn forward(model: &Model, q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    let mut out = vec![0.0; model.nu()];
    model.udot(&mut ws, T, q, u, &mut out).unwrap();
    out
}

/// The three difference Jacobians of `f(q, u, a)` (q along the retraction).
fn differences(
    model: &Model,
    q: &[f64],
    u: &[f64],
    a: &[f64],
    f: impl Fn(&[f64], &[f64], &[f64]) -> Vec<f64>,
) -> [DMatrix<f64>; 3] {
    let nu = model.nu();
    let mut out = [
        DMatrix::zeros(nu, nu),
        DMatrix::zeros(nu, nu),
        DMatrix::zeros(nu, nu),
    ];
    for r in 0..nu {
        let e = |h: f64| -> Vec<f64> { (0..nu).map(|i| if i == r { h } else { 0.0 }).collect() };
        let along_q = richardson(|h| {
            let mut qh = q.to_vec();
            model.retract(&mut qh, &e(h)).unwrap();
            f(&qh, u, a)
        });
        let shift =
            |x: &[f64], h: f64| -> Vec<f64> { x.iter().zip(e(h)).map(|(x, d)| x + d).collect() };
        let along_u = richardson(|h| f(q, &shift(u, h), a));
        let along_a = richardson(|h| f(q, u, &shift(a, h)));
        out[0].set_column(r, &nalgebra::DVector::from_vec(along_q));
        out[1].set_column(r, &nalgebra::DVector::from_vec(along_u));
        out[2].set_column(r, &nalgebra::DVector::from_vec(along_a));
    }
    out
}

fn relative(got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    let scale = want.amax().max(1.0);
    (got - want).amax() / scale
}

#[test]
fn inverse_dynamics_derivatives_agree_with_richardson_differences() {
    for free_root in [true, false] {
        let model = tree(free_root);
        let (q, u, udot) = state(&model);
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        model
            .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
            .unwrap();
        // The tangent pass's own τ against `Model::inverse_dynamics`: two
        // formulations (spatial wrenches about O' with gravity per body;
        // wrenches at the mass centres with gravity folded into the ground's
        // acceleration), so equal to round-off, not bit for bit.
        let want = tau(&model, &q, &u, &udot);
        let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
        let diff = d
            .tau()
            .iter()
            .zip(want.iter())
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(diff <= 1e-13 * scale, "τ: {diff:e} of {scale}");
        let [dq, du, da] = differences(&model, &q, &u, &udot, |q, u, a| tau(&model, q, u, a));
        let e = [
            relative(d.tau_wrt_q(), &dq),
            relative(d.tau_wrt_u(), &du),
            relative(d.tau_wrt_udot(), &da),
        ];
        println!(
            "free root {free_root}: dtau/dq {:.1e}, dtau/du {:.1e}, dtau/dudot {:.1e}",
            e[0], e[1], e[2]
        );
        assert!(e.iter().all(|&x| x < TOL), "{e:?}");
        assert!(d.udot().iter().all(|x| x.is_nan()));
        assert!(d.udot_wrt_q().iter().all(|x| x.is_nan()));
    }
}

#[test]
fn tau_wrt_udot_is_the_mass_matrix() {
    for free_root in [true, false] {
        let model = tree(free_root);
        let (q, u, udot) = state(&model);
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        model
            .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
            .unwrap();
        let m = model.mass_matrix(&mut ws, T, &q).unwrap().clone();
        // Two formulations (tangent RNEA columns, composite inertias): round-off.
        let e = relative(d.tau_wrt_udot(), &m);
        assert!(e < 1e-14, "{e:e}");
    }
}

#[test]
fn udot_derivatives_agree_with_richardson_differences_of_the_forward_dynamics() {
    for free_root in [true, false] {
        let model = tree(free_root);
        let (q, u, _) = state(&model);
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
        assert_eq!(d.udot(), forward(&model, &q, &u).as_slice());
        // τ at the forward dynamics' du/dt vanishes (the applied forces are
        // all force elements).
        assert!(d.tau().iter().all(|x| x.abs() < 1e-12), "{:?}", d.tau());
        let zeros = vec![0.0; model.nu()];
        let [dq, du, _] = differences(&model, &q, &u, &zeros, |q, u, _| forward(&model, q, u));
        let e = [relative(d.udot_wrt_q(), &dq), relative(d.udot_wrt_u(), &du)];
        println!(
            "free root {free_root}: dudot/dq {:.1e}, dudot/du {:.1e}",
            e[0], e[1]
        );
        assert!(e.iter().all(|&x| x < TOL), "{e:?}");
        let m = d.tau_wrt_udot().clone();
        let identity = DMatrix::<f64>::identity(model.nu(), model.nu());
        let e = (d.udot_wrt_tau() * &m - &identity).amax();
        assert!(e < 1e-12, "{e:e}");
    }
}

#[test]
fn udot_wrt_tau_is_the_response_to_an_applied_generalized_force() {
    #[derive(Debug)]
    struct Push(usize, f64);
    impl ForceElement for Push {
        fn accumulate(
            &self,
            _: &Kinematics<'_>,
            f: &mut ForceAccumulator<'_>,
        ) -> Result<(), EvalError> {
            f.add_generalized_force(self.0, self.1)
        }
    }
    let model = tree(true);
    let (q, u, _) = state(&model);
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
    let base = forward(&model, &q, &u);
    for r in [0, 4, 7, model.nu() - 1] {
        let pushed = |h: f64| {
            let mut b = tree_builder(true);
            b.add_force(Push(r, h));
            let m = b.build().unwrap();
            forward(&m, &q, &u)
        };
        // du/dt is affine in an applied force: one difference is exact to round-off.
        let (p, m) = (pushed(1.0), pushed(-1.0));
        for i in 0..model.nu() {
            let diff = (p[i] - m[i]) / 2.0;
            let e = (diff - d.udot_wrt_tau()[(i, r)]).abs() / (1.0 + base[i].abs());
            assert!(e < 1e-9, "row {i} column {r}: {e:e}");
        }
    }
}

#[test]
fn a_force_element_without_derivatives_is_refused_by_name() {
    #[derive(Debug)]
    struct Drag;
    impl ForceElement for Drag {
        fn accumulate(
            &self,
            _: &Kinematics<'_>,
            _: &mut ForceAccumulator<'_>,
        ) -> Result<(), EvalError> {
            Ok(())
        }
    }
    let mut b = tree_builder(false);
    b.add_force(Drag);
    let model = b.build().unwrap();
    let (q, u, udot) = state(&model);
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    let e = model
        .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
        .unwrap_err();
    match e {
        EvalError::DerivativesUnavailable { element, .. } => {
            assert!(element.ends_with("Drag"), "{element}")
        }
        other => panic!("{other:?}"),
    }
    assert!(model.udot_derivatives(&mut ws, &mut d, T, &q, &u).is_err());
}

#[test]
fn buffers_of_another_model_are_refused() {
    let (a, b) = (tree(true), tree(false));
    let (q, u, udot) = state(&a);
    let mut ws = Workspace::new(&a);
    let mut d = DynamicsDerivatives::new(&b);
    let e = a
        .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
        .unwrap_err();
    assert!(matches!(e, EvalError::WorkspaceMismatch { .. }), "{e:?}");
    let e = a.inverse_dynamics_derivatives(
        &mut ws,
        &mut DynamicsDerivatives::new(&a),
        T,
        &q,
        &u,
        &udot[1..],
    );
    assert!(matches!(e, Err(EvalError::StateLength { .. })), "{e:?}");
}
