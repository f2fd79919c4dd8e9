//! The exact Jacobians built on the derivatives: `MultibodySystem`'s state
//! Jacobian `∂f/∂y` in the raw coordinates (quaternions included, of any
//! norm) for `Radau5`, and the `Linearizer`'s exact `A` and `B` for a
//! system without constraints.
//!
//! - `∂f/∂y` against Richardson-extrapolated central differences of
//!   `rhs` in y itself (no chart: the raw coordinates are perturbed,
//!   quaternions off the unit sphere too), on the tree with every joint
//!   kind; bound as in tests/derivatives.rs (truncation O(h⁴) ≈ 1e-12,
//!   round-off O(ε/h) ≈ 1e-13 relative to max(1, |J|∞), measured below
//!   1e-9; a wrong term is 1e-3 and more).
//! - Radau5 on a stiff chain (joint springs of 1e5 N m/rad under gravity)
//!   with the exact and the finite-difference Jacobian: the same end state
//!   to the integration's tolerance, and fewer right-hand-side evaluations
//!   with the exact one (the counts are printed).
//! - The exact `A`, `B` of the linearizer against its own Richardson ones
//!   (1e-8: the differences' documented accuracy is about 1e-12 relative on
//!   smooth problems, the speeds' columns exact).

#[allow(dead_code)]
#[path = "derivatives_tree/mod.rs"]
mod derivatives_tree;

use derivatives_tree::{T, state, tree};
use kane::constraints::{ConstraintSet, HingeClosure};
use kane::linearize::Linearizer;
use kane::ode::{Integrator, OdeSystem, Output, Radau5, Radau5Options, Tolerances};
use kane::{
    Body, JacobianMethod, Joint, ModelBuilder, MultibodySystem, Parent, SpringDamper,
    UniformGravity,
};
use nalgebra::{DMatrix, Vector3};

#[test]
fn exact_state_jacobian_agrees_with_differences_in_the_raw_coordinates() {
    for free_root in [true, false] {
        let model = tree(free_root);
        let (mut q, u, _) = state(&model);
        // Quaternions off the unit sphere: the evaluation normalizes them,
        // the kinematic equations use them as given.
        for (i, x) in q.iter_mut().enumerate() {
            if free_root && (3..7).contains(&i) {
                *x *= 1.3;
            }
        }
        let y: Vec<f64> = q.iter().chain(&u).copied().collect();
        let n = y.len();
        let mut exact = MultibodySystem::new(&model).with_jacobian(JacobianMethod::Exact);
        assert_eq!(exact.jacobian_method(), JacobianMethod::Exact);
        let mut f = vec![0.0; n];
        exact.rhs(T, &y, &mut f).unwrap();
        let mut jac = vec![f64::NAN; n * n];
        exact.jacobian(T, &y, &f, &mut jac, &mut []).unwrap();
        let jac = DMatrix::from_column_slice(n, n, &jac);
        let mut plain = MultibodySystem::new(&model);
        let mut rhs = |y: &[f64]| {
            let mut out = vec![0.0; n];
            plain.rhs(T, y, &mut out).unwrap();
            out
        };
        let mut diff = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut central = |h: f64| -> Vec<f64> {
                let (mut yp, mut ym) = (y.clone(), y.clone());
                yp[j] += h;
                ym[j] -= h;
                let (p, m) = (rhs(&yp), rhs(&ym));
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            };
            let (d1, d2) = (central(1e-3), central(5e-4));
            for i in 0..n {
                diff[(i, j)] = (4.0 * d2[i] - d1[i]) / 3.0;
            }
        }
        let e = (&jac - &diff).amax() / diff.amax().max(1.0);
        println!("free root {free_root}: exact df/dy against differences {e:.1e}");
        assert!(e < 1e-8, "{e:e}");
    }
}

/// A chain of `links` rods on stiff, damped revolute springs under gravity.
fn stiff_chain(links: usize) -> kane::Model {
    let mut b = ModelBuilder::new();
    let mut parent = Parent::Ground;
    for k in 0..links {
        let rod = Body::cuboid(format!("rod{k}"), 1.0, Vector3::new(0.5, 0.05, 0.05))
            .unwrap()
            .with_center_of_mass(Vector3::new(0.25, 0.0, 0.0))
            .unwrap();
        let joint = Joint::revolute(format!("j{k}"), Vector3::z()).with_parent_placement(
            nalgebra::Isometry3::translation(if k == 0 { 0.0 } else { 0.5 }, 0.0, 0.0),
        );
        let id = b.add_body(rod, parent, joint).unwrap();
        b.add_force(SpringDamper {
            joint: id,
            stiffness: 1e5,
            damping: 1e3,
            rest: 0.0,
        });
        parent = Parent::Body(id);
    }
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -9.81, 0.0),
    });
    b.build().unwrap()
}

#[test]
fn radau5_with_the_exact_jacobian_reaches_the_same_state_with_fewer_evaluations() {
    let model = stiff_chain(6);
    let n = model.nq() + model.nu();
    let mut y0 = vec![0.0; n];
    for (k, x) in y0[..model.nq()].iter_mut().enumerate() {
        *x = 0.8 * (k as f64 + 1.0).sin();
    }
    let run = |method: JacobianMethod| {
        let opts = Radau5Options::with_tol(Tolerances {
            rtol: 1e-6,
            atol: 1e-9.into(),
        });
        let mut stepper = Radau5::new(n, opts).unwrap();
        let mut system = MultibodySystem::new(&model).with_jacobian(method);
        Integrator::new()
            .output(Output::Final)
            .run(&mut system, &mut stepper, 0.0, &y0, 10.0)
            .unwrap()
    };
    let (exact, fd) = (
        run(JacobianMethod::Exact),
        run(JacobianMethod::FiniteDifference),
    );
    println!("exact Jacobian: {:?}", exact.stats);
    println!("finite differences: {:?}", fd.stats);
    let scale = fd.y_final.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let e = exact
        .y_final
        .iter()
        .zip(&fd.y_final)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale;
    println!("end states differ by {e:.1e} relative");
    // Both solve the same ODE to rtol 1e-8; the Jacobian only steers Newton.
    assert!(e < 1e-6, "{e:e}");
    assert!(
        exact.stats.rhs_evaluations < fd.stats.rhs_evaluations,
        "{:?} vs {:?}",
        exact.stats,
        fd.stats
    );
}

#[test]
fn exact_linearization_agrees_with_the_richardson_one() {
    let model = tree(true);
    let (q, u, _) = state(&model);
    let inputs = [1, 6, 9];
    let exact = Linearizer::unconstrained(&model)
        .unwrap()
        .inputs(&inputs)
        .jacobian(JacobianMethod::Exact)
        .linearize(T, &q, &u)
        .unwrap();
    let richardson = Linearizer::unconstrained(&model)
        .unwrap()
        .inputs(&inputs)
        .linearize(T, &q, &u)
        .unwrap();
    assert_eq!(exact.coordinates, richardson.coordinates);
    assert_eq!(exact.speeds, richardson.speeds);
    let ea = (&exact.a - &richardson.a).amax() / richardson.a.amax().max(1.0);
    let eb = (&exact.b - &richardson.b).amax() / richardson.b.amax().max(1.0);
    println!("exact A against Richardson {ea:.1e}, B {eb:.1e}");
    assert!(ea < 1e-8 && eb < 1e-8, "{ea:e} {eb:e}");
    // A chosen order of the independent coordinates and speeds is honoured.
    let nu = model.nu();
    let order: Vec<usize> = (0..nu).rev().collect();
    let permuted = Linearizer::unconstrained(&model)
        .unwrap()
        .independent_coordinates(&order)
        .independent_speeds(&order)
        .jacobian(JacobianMethod::Exact)
        .linearize(T, &q, &u)
        .unwrap();
    let reference = Linearizer::unconstrained(&model)
        .unwrap()
        .independent_coordinates(&order)
        .independent_speeds(&order)
        .linearize(T, &q, &u)
        .unwrap();
    let ep = (&permuted.a - &reference.a).amax() / reference.a.amax().max(1.0);
    assert!(ep < 1e-8, "{ep:e}");
}

#[test]
fn exact_linearization_under_constraints_agrees_with_the_richardson_one() {
    // Formerly refused; the constrained case is tested in depth in
    // tests/linearize_exact_constrained.rs.
    let mut b = ModelBuilder::new();
    let bob = Body::sphere("bob", 2.0, 0.1)
        .unwrap()
        .with_center_of_mass(Vector3::new(0.4, 0.0, 0.0))
        .unwrap();
    let id = b
        .add_body(bob, Parent::Ground, Joint::free("free"))
        .unwrap();
    let model = b.build().unwrap();
    let hinge = HingeClosure::to_ground(
        "pivot",
        id,
        Vector3::zeros(),
        Vector3::z(),
        Vector3::zeros(),
        Vector3::z(),
    );
    let set = ConstraintSet::new(&model, vec![Box::new(hinge)]).unwrap();
    let q = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let u = [0.0, 0.0, 0.0, 0.0, 0.0, 1.3];
    let exact = Linearizer::new(&model, &set)
        .unwrap()
        .inputs(&[5])
        .jacobian(JacobianMethod::Exact)
        .linearize(0.0, &q, &u)
        .unwrap();
    let richardson = Linearizer::new(&model, &set)
        .unwrap()
        .inputs(&[5])
        .linearize(0.0, &q, &u)
        .unwrap();
    let ea = (&exact.a - &richardson.a).amax() / richardson.a.amax().max(1.0);
    let eb = (&exact.b - &richardson.b).amax() / richardson.b.amax().max(1.0);
    assert!(ea < 1e-10 && eb < 1e-10, "{ea:e} {eb:e}");
}
