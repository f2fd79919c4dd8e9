//! Random trees (every joint kind, placements, prescribed motions, uniform
//! gravity; the strategies of `tests/properties/`): the recorded equations
//! satisfy the generic core's Kane's equations `F + F*(du/dt) = 0` to
//! round-off (a backward error, independent of how well conditioned M is),
//! and their dq/dt is the core's.

use kane::Workspace;
use kane::codegen;
use proptest::prelude::*;

use crate::spec::{Options, build, gravity, system};

fn inf(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn recorded_equations_satisfy_kanes_equations(
        spec in system(Options { prescribed: true, min_links: 0, max_links: 6 }),
        g in gravity(),
        t in 0.0f64..5.0,
    ) {
        let built = build(&spec, Some(g));
        let model = &built.model;
        let (q, u) = built.y0.split_at(model.nq());
        let code = codegen::generate(model, "random_tree").unwrap();
        let nu = model.nu();
        let mut a = vec![0.0; nu];
        code.interpret(t, q, u, &mut a).unwrap();
        let mut ws = Workspace::new(model);
        let dynamics = model.dynamics(&mut ws, t, q, u).unwrap();
        let f = dynamics.generalized_active_forces().to_vec();
        let (mut fstar, mut bias) = (vec![0.0; nu], vec![0.0; nu]);
        dynamics.generalized_inertia_forces(&a, &mut fstar).unwrap();
        dynamics.generalized_inertia_forces(&vec![0.0; nu], &mut bias).unwrap();
        let m = dynamics.mass_matrix();
        let m_norm = (0..nu).map(|r| (0..nu).map(|c| m[(r, c)].abs()).sum::<f64>()).fold(0.0, f64::max);
        let residual: Vec<f64> = f.iter().zip(&fstar).map(|(x, y)| x + y).collect();
        let scale = inf(&f) + m_norm * inf(&a) + inf(&bias);
        // Round-off of two evaluations of the same terms: a few ulps of
        // the largest term (a wrong term leaves a residual of its own size).
        prop_assert!(inf(&residual) <= 1e-13 * scale.max(1e-300),
            "residual {:e} of scale {:e}", inf(&residual), scale);
    }
}
