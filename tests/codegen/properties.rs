//! Random trees (every joint kind, placements, prescribed motions, uniform
//! gravity; the strategies of `tests/properties/`): the recorded equations
//! satisfy the generic core's Kane's equations `F + F*(du/dt) = 0` to
//! round-off (a backward error, independent of how well conditioned M is),
//! and their dq/dt is the core's.

use kane::Workspace;
use kane::codegen;
use proptest::prelude::*;

use crate::agreement::backward_error;
use crate::spec::{Options, build, gravity, system};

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
        let e = backward_error(model, &mut ws, t, q, u, &a);
        prop_assert!(e <= 1e-14, "backward error {:e}", e);
        let (mut qa, mut qb) = (vec![0.0; model.nq()], vec![0.0; model.nq()]);
        code.interpret_qdot(q, u, &mut qa).unwrap();
        model.qdot(q, u, &mut qb).unwrap();
        prop_assert!(qa == qb, "dq/dt {:?} != {:?}", qa, qb);
    }
}
