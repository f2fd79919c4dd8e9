//! Property tests of the exact derivatives on random trees (the generators
//! of `tests/properties/spec.rs`: a free root and up to seven links,
//! revolute, prismatic, spherical and fixed joints, 1-DOF joints free or
//! prescribed by random smooth motions, random placements and gravity):
//!
//! - `∂τ/∂δq`, `∂τ/∂u`, `∂τ/∂(du/dt)` against Richardson-extrapolated
//!   central differences of `Model::inverse_dynamics` (q moved by the
//!   model's own `Model::retract`) at a random du/dt;
//! - `∂(du/dt)/∂δq`, `∂(du/dt)/∂u` against differences of `Model::udot`
//!   (the forward dynamics: an independent formulation, Kane's equations or
//!   the articulated-body recursion), so the forward and inverse
//!   derivatives are consistent (`∂(du/dt)/∂x = −M⁻¹ ∂τ/∂x`);
//! - `∂τ/∂t` and `∂(du/dt)/∂t` (the prescribed motions advancing) against
//!   differences in t of the same two functions;
//! - `∂τ/∂(du/dt)` equals the composite-rigid-body mass matrix to
//!   round-off, and `∂(du/dt)/∂τ · M = 1`.
//!
//! Bounds: the differences (h = 1e-3, `(4 D(h/2) − D(h))/3`) carry a
//! truncation error O(h⁴) and round-off O(ε/h) relative to the scale
//! `max(1, |J|∞)`; measured on 4000 cases (`PROPTEST_CASES=4000
//! KANE_PROPERTIES_MEASURE=1 cargo test --release --test
//! derivatives_properties -- --nocapture | grep MEASURE | sort -k3 -g`):
//! see the constants; a wrong term gives 1e-3 and more.

#[allow(dead_code)]
#[path = "properties/spec.rs"]
mod spec;

use kane::{DynamicsDerivatives, Model, Workspace};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

use spec::{Options, build, system};

/// Richardson differences against the exact derivatives (measured worst
/// on 4000 cases: 3.5e-11 for τ's, 6.5e-9 for du/dt's, which the
/// conditioning of M amplifies; for the time column 1.7e-10 and 2.2e-8).
const DIFFERENCES: f64 = 1e-7;
/// Two formulations of M (tangent pass, composite inertias; measured 4.6e-16).
const ROUNDOFF: f64 = 1e-13;
/// `M⁻¹ M − 1`, which grows with M's condition number (measured 1.1e-11:
/// random trees include light bodies far out on long chains).
const INVERSE: f64 = 1e-9;
const H: f64 = 1e-3;

const ALL_JOINTS: Options = Options {
    prescribed: true,
    min_links: 0,
    max_links: 7,
};

fn config() -> ProptestConfig {
    let default = if cfg!(debug_assertions) { 16 } else { 256 };
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn measure(property: &str, value: f64) {
    if std::env::var_os("KANE_PROPERTIES_MEASURE").is_some() {
        println!("MEASURE {property} {value:e}");
    }
}

fn richardson(mut f: impl FnMut(f64) -> Vec<f64>) -> DVector<f64> {
    let mut central = |h: f64| -> Vec<f64> {
        let (p, m) = (f(h), f(-h));
        p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
    };
    let (d1, d2) = (central(H), central(H / 2.0));
    DVector::from_iterator(
        d1.len(),
        d1.iter().zip(&d2).map(|(a, b)| (4.0 * b - a) / 3.0),
    )
}

/// Difference Jacobians of `f(q, u, a)` along q (retraction), u and a.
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
        let shift =
            |x: &[f64], h: f64| -> Vec<f64> { x.iter().zip(e(h)).map(|(x, d)| x + d).collect() };
        out[0].set_column(
            r,
            &richardson(|h| {
                let mut qh = q.to_vec();
                model.retract(&mut qh, &e(h)).unwrap();
                f(&qh, u, a)
            }),
        );
        out[1].set_column(r, &richardson(|h| f(q, &shift(u, h), a)));
        out[2].set_column(r, &richardson(|h| f(q, u, &shift(a, h))));
    }
    out
}

fn relative(got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    (got - want).amax() / want.amax().max(1.0)
}

/// The exact time column against the Richardson difference of `f` in t.
fn relative_in_t(got: &[f64], t: f64, f: impl Fn(f64) -> Vec<f64>) -> f64 {
    let want = richardson(|h| f(t + h));
    let got = DVector::from_column_slice(got);
    (got - &want).amax() / want.amax().max(1.0)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn inverse_dynamics_derivatives_agree_with_differences(
        spec in system(ALL_JOINTS),
        g in spec::gravity(),
        udot in prop::collection::vec(-5.0..5.0f64, 64),
        t in 0.0..2.0f64,
    ) {
        let built = build(&spec, Some(g));
        let model = &built.model;
        let (q, u) = built.y0.split_at(model.nq());
        let udot = &udot[..model.nu()];
        let mut ws = Workspace::new(model);
        let mut d = DynamicsDerivatives::new(model);
        model.inverse_dynamics_derivatives(&mut ws, &mut d, t, q, u, udot).unwrap();
        let tau = |q: &[f64], u: &[f64], a: &[f64]| {
            let mut ws = Workspace::new(model);
            model.inverse_dynamics(&mut ws, t, q, u, a).unwrap().generalized_forces().to_vec()
        };
        let [dq, du, da] = differences(model, q, u, udot, tau);
        let e = [
            relative(d.tau_wrt_q(), &dq),
            relative(d.tau_wrt_u(), &du),
            relative(d.tau_wrt_udot(), &da),
        ];
        measure("derivatives/tau_q", e[0]);
        measure("derivatives/tau_u", e[1]);
        measure("derivatives/tau_udot", e[2]);
        prop_assert!(e.iter().all(|&x| x <= DIFFERENCES), "{e:?}");
        let et = relative_in_t(d.tau_wrt_t().unwrap(), t, |t| {
            let mut ws = Workspace::new(model);
            model.inverse_dynamics(&mut ws, t, q, u, udot).unwrap().generalized_forces().to_vec()
        });
        measure("derivatives/tau_t", et);
        prop_assert!(et <= DIFFERENCES, "dtau/dt off by {et:e}");
        let m = model.mass_matrix(&mut ws, t, q).unwrap();
        let em = relative(d.tau_wrt_udot(), m);
        measure("derivatives/mass_matrix", em);
        prop_assert!(em <= ROUNDOFF, "M off by {em:e}");
    }

    #[test]
    fn udot_derivatives_agree_with_differences_of_the_forward_dynamics(
        spec in system(ALL_JOINTS),
        g in spec::gravity(),
        t in 0.0..2.0f64,
    ) {
        let built = build(&spec, Some(g));
        let model = &built.model;
        let (q, u) = built.y0.split_at(model.nq());
        let mut ws = Workspace::new(model);
        let mut d = DynamicsDerivatives::new(model);
        model.udot_derivatives(&mut ws, &mut d, t, q, u).unwrap();
        let forward = |q: &[f64], u: &[f64], _: &[f64]| {
            let mut ws = Workspace::new(model);
            let mut out = vec![0.0; model.nu()];
            model.udot(&mut ws, t, q, u, &mut out).unwrap();
            out
        };
        let zeros = vec![0.0; model.nu()];
        let [dq, du, _] = differences(model, q, u, &zeros, forward);
        let e = [relative(d.udot_wrt_q(), &dq), relative(d.udot_wrt_u(), &du)];
        measure("derivatives/udot_q", e[0]);
        measure("derivatives/udot_u", e[1]);
        prop_assert!(e.iter().all(|&x| x <= DIFFERENCES), "{e:?}");
        let et = relative_in_t(d.udot_wrt_t().unwrap(), t, |t| {
            let mut ws = Workspace::new(model);
            let mut out = vec![0.0; model.nu()];
            model.udot(&mut ws, t, q, u, &mut out).unwrap();
            out
        });
        measure("derivatives/udot_t", et);
        prop_assert!(et <= DIFFERENCES, "d(du/dt)/dt off by {et:e}");
        let n = model.nu();
        let ei = (d.udot_wrt_tau() * d.tau_wrt_udot() - DMatrix::<f64>::identity(n, n)).amax();
        measure("derivatives/minv_m", ei);
        prop_assert!(ei <= INVERSE, "M⁻¹ M off by {ei:e}");
    }
}
