//! Property tests of the inverse dynamics on random trees (the generators of
//! `tests/properties/spec.rs`: a free root and up to seven links, revolute,
//! prismatic, spherical and fixed joints, 1-DOF joints free or prescribed by
//! random smooth motions, random gravity):
//!
//! - forward then inverse: with random generalized forces τ_app applied (a
//!   force element), `Model::udot` (both forward methods) gives du/dt; the
//!   inverse dynamics of the model without τ_app returns τ_app, and its drive
//!   forces equal `Dynamics::drive_forces`;
//! - the dense path: τ = −F*(du/dt) − F at a random du/dt;
//! - the generalized gravity of an undriven tree is −F at rest.
//!
//! Bound: `ROUNDOFF` relative to the size of the terms (for the identity,
//! the backward-error scale `1 + |τ_app| + |C − F| + ‖M‖∞ |du/dt|∞` of the
//! forward solve, which makes the bound independent of M's conditioning).
//! Measured on 20 000 cases per property (`PROPTEST_CASES=20000
//! KANE_PROPERTIES_MEASURE=1 cargo test --release --test
//! inverse_dynamics_properties -- --nocapture | grep MEASURE`): maxima
//! 2.4e-16 (τ, forward then inverse), 7.6e-17 (drive forces), 1.7e-15
//! (dense path), 0 (gravity: the same sums in the same order); 1e-12
//! leaves a margin of 500 and is far below what a wrong term gives (1e-3
//! and more).

#[allow(dead_code)]
#[path = "properties/spec.rs"]
mod spec;

use kane::kinematics::Kinematics;
use kane::{
    EvalError, ForceAccumulator, ForceElement, ForwardDynamics, Model, ModelBuilder, Parent,
    UniformGravity, Workspace,
};
use nalgebra::Vector3;
use proptest::prelude::*;

use spec::{Options, SystemSpec, parts, system};

const ROUNDOFF: f64 = 1e-12;

const ALL_JOINTS: Options = Options {
    prescribed: true,
    min_links: 0,
    max_links: 7,
};
const UNDRIVEN: Options = Options {
    prescribed: false,
    min_links: 0,
    max_links: 7,
};

fn config() -> ProptestConfig {
    let default = if cfg!(debug_assertions) { 64 } else { 1500 };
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

#[derive(Debug)]
struct Applied(Vec<f64>);

impl ForceElement for Applied {
    fn accumulate(
        &self,
        _kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        for (r, &f) in self.0.iter().enumerate() {
            forces.add_generalized_force(r, f)?;
        }
        Ok(())
    }
}

/// The spec's model with gravity `g` and, if given, the applied forces (the
/// first nu of `tau`); and its initial (q, u).
fn model(spec: &SystemSpec, g: Vector3<f64>, tau: Option<&[f64]>) -> (Model, Vec<f64>, Vec<f64>) {
    let mut b = ModelBuilder::new();
    let mut ids = Vec::new();
    let (mut q, mut u) = (Vec::new(), Vec::new());
    for p in parts(spec) {
        let parent = match p.parent {
            None => Parent::Ground,
            Some(i) => Parent::Body(ids[i]),
        };
        ids.push(b.add_body(p.body, parent, p.joint).unwrap());
        q.extend(p.q);
        u.extend(p.u);
    }
    b.add_force(UniformGravity { acceleration: g });
    if let Some(tau) = tau {
        b.add_force(Applied(tau[..u.len()].to_vec()));
    }
    (b.build().unwrap(), q, u)
}

fn inf_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// The size of the terms a backward-stable forward solve leaves its
/// round-off relative to: `1 + |τ_app| + |C − F| + ‖M‖∞ |du/dt|∞` (a
/// Cholesky solve's residual is O(ε ‖M‖ |x|), whatever M's condition).
fn backward_error_scale(
    model: &Model,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    u: &[f64],
    udot: &[f64],
    tau_app: &[f64],
) -> f64 {
    let zeros = vec![0.0; model.nu()];
    let bias = inf_norm(
        model
            .inverse_dynamics(ws, t, q, u, &zeros)
            .unwrap()
            .generalized_forces(),
    );
    let m = model.mass_matrix(ws, t, q).unwrap();
    let m_norm = m
        .row_iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    1.0 + inf_norm(tau_app) + bias + m_norm * inf_norm(udot)
}

fn forces() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-20.0..20.0f64, 64)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn inverse_of_forward_dynamics_returns_the_applied_forces(
        spec in system(ALL_JOINTS),
        g in spec::gravity(),
        tau in forces(),
        t in 0.0..2.0f64,
    ) {
        let (without, q, u) = model(&spec, g, None);
        let (with, ..) = model(&spec, g, Some(&tau));
        let tau_app = &tau[..without.nu()];
        for method in [ForwardDynamics::MassMatrix, ForwardDynamics::ArticulatedBody] {
            let fwd = with.clone().with_forward_dynamics(method);
            let mut ws = Workspace::new(&fwd);
            let mut udot = vec![0.0; fwd.nu()];
            fwd.udot(&mut ws, t, &q, &u, &mut udot).unwrap();
            let drives: Vec<f64> = fwd.dynamics(&mut ws, t, &q, &u).unwrap()
                .drive_forces().iter().map(|d| d.force).collect();
            let mut ws = Workspace::new(&without);
            let scale = backward_error_scale(&without, &mut ws, t, &q, &u, &udot, tau_app);
            let id = without.inverse_dynamics(&mut ws, t, &q, &u, &udot).unwrap();
            let e = max_diff(id.generalized_forces(), tau_app) / scale;
            // The view's drive forces are at its own (mass-matrix) du/dt:
            // compared where the forward method is the same.
            let dscale = scale + inf_norm(&drives);
            let ed = if method == ForwardDynamics::MassMatrix {
                max_diff(id.drive_forces(), &drives) / dscale
            } else {
                0.0
            };
            measure("inverse/forward_then_inverse", e);
            measure("inverse/drives", ed);
            prop_assert!(e <= ROUNDOFF, "tau off by {e:e}");
            prop_assert!(ed <= ROUNDOFF, "drive forces off by {ed:e}");
        }
    }

    #[test]
    fn inverse_dynamics_equals_the_dense_path(
        spec in system(ALL_JOINTS),
        g in spec::gravity(),
        udot in forces(),
        t in 0.0..2.0f64,
    ) {
        let (model, q, u) = model(&spec, g, None);
        let udot = &udot[..model.nu()];
        let mut ws = Workspace::new(&model);
        let d = model.dynamics(&mut ws, t, &q, &u).unwrap();
        let mut fstar = vec![0.0; model.nu()];
        d.generalized_inertia_forces(udot, &mut fstar).unwrap();
        let f = d.generalized_active_forces();
        let want: Vec<f64> = fstar.iter().zip(f).map(|(a, b)| -a - b).collect();
        let scale = 1.0 + inf_norm(&fstar) + inf_norm(f);
        let mut ws = Workspace::new(&model);
        let id = model.inverse_dynamics(&mut ws, t, &q, &u, udot).unwrap();
        let e = max_diff(id.generalized_forces(), &want) / scale;
        measure("inverse/dense", e);
        prop_assert!(e <= ROUNDOFF, "off by {e:e}");
    }

    #[test]
    fn generalized_gravity_is_minus_the_active_forces_at_rest(
        spec in system(UNDRIVEN),
        g in spec::gravity(),
        t in 0.0..2.0f64,
    ) {
        let (model, q, _) = model(&spec, g, None);
        let zeros = vec![0.0; model.nu()];
        let mut ws = Workspace::new(&model);
        let f = model.dynamics(&mut ws, t, &q, &zeros).unwrap()
            .generalized_active_forces().to_vec();
        let gv = model.generalized_gravity(&mut ws, t, &q).unwrap();
        let minus_f: Vec<f64> = f.iter().map(|x| -x).collect();
        let e = max_diff(gv.generalized_forces(), &minus_f) / (1.0 + inf_norm(&f));
        measure("inverse/gravity", e);
        prop_assert!(e <= ROUNDOFF, "off by {e:e}");
    }
}
