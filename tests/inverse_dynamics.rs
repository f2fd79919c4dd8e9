//! Inverse dynamics (`Model::inverse_dynamics`) and the generalized gravity
//! (`Model::generalized_gravity`) checked by identities that do not use the
//! recursion under test:
//!
//! - forward then inverse: a model with extra generalized forces τ_app
//!   applied (a force element) has du/dt from `Model::udot` (both forward
//!   methods); the inverse dynamics of the model without them returns τ_app,
//!   and the drive forces equal `Dynamics::drive_forces`;
//! - the dense path: τ = −F*(du/dt) − F from `Model::dynamics` (the mass
//!   matrix and Kane's terms) at any du/dt;
//! - errors on every wrong input.
//!
//! The generalized gravity is in `tests/inverse_dynamics_gravity.rs`, Pinocchio's
//! values in `tests/inverse_dynamics_pinocchio.rs`; random
//! trees in `tests/inverse_dynamics_properties.rs`.
#![cfg(feature = "urdf")]

mod common;
#[path = "common/urdf_cases.rs"]
mod urdf_cases;

use common::Rng;
use kane::kinematics::Kinematics;
use kane::models::bicycle::{WhippleBicycle, WhippleParams};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::motion::Sinusoid;
use kane::urdf::{self, Base, UrdfOptions};
use kane::{
    EvalError, ForceAccumulator, ForceElement, ForwardDynamics, JointForce, Model, SpringDamper,
    UniformGravity, Workspace,
};
use nalgebra::{DVector, Vector3};
use urdf_cases::*;

/// Round-off bound, relative to the size of the terms (see
/// `backward_error_scale`, `dense_tau`): measured at most 2e-15 over the
/// cases below (print them with `--nocapture`); a wrong term gives 1e-3
/// and more.
const ROUNDOFF: f64 = 1e-12;
const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// Generalized forces applied on the speeds: the actuators of the identity.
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

/// The identity on one model: forward dynamics of `with` (which has the
/// extra element `Applied(tau_app)`), inverse dynamics of `without`.
fn forward_then_inverse(
    with: &Model,
    without: &Model,
    t: f64,
    q: &[f64],
    u: &[f64],
    tau_app: &[f64],
) -> f64 {
    let nu = with.nu();
    let mut worst = 0.0f64;
    for method in [
        ForwardDynamics::MassMatrix,
        ForwardDynamics::ArticulatedBody,
    ] {
        let fwd = with.clone().with_forward_dynamics(method);
        let mut ws = Workspace::new(&fwd);
        let mut udot = vec![0.0; nu];
        fwd.udot(&mut ws, t, q, u, &mut udot).unwrap();
        let drives: Vec<f64> = fwd
            .dynamics(&mut ws, t, q, u)
            .unwrap()
            .drive_forces()
            .iter()
            .map(|d| d.force)
            .collect();
        let mut ws = Workspace::new(without);
        let scale = backward_error_scale(without, &mut ws, t, q, u, &udot, tau_app);
        let id = without.inverse_dynamics(&mut ws, t, q, u, &udot).unwrap();
        worst = worst.max(rel_diff(id.generalized_forces(), tau_app, scale));
        // The view's drive forces are at its own (mass-matrix) du/dt:
        // compared where the forward method is the same.
        if method == ForwardDynamics::MassMatrix {
            let dscale = scale + inf_norm(&drives);
            worst = worst.max(rel_diff(id.drive_forces(), &drives, dscale));
        }
    }
    worst
}

#[test]
fn inverse_of_forward_dynamics_returns_the_applied_forces_on_urdf_robots() {
    let mut rng = Rng(23);
    for (label, builder) in urdf_cases() {
        let nu = builder().0.build().unwrap().nu();
        for s in 0..3 {
            let tau_app: Vec<f64> = (0..nu).map(|_| rng.range(-20.0, 20.0)).collect();
            let mut b = builder().0;
            b.add_force(UniformGravity { acceleration: G });
            let without = b.build().unwrap();
            let mut b = builder().0;
            b.add_force(UniformGravity { acceleration: G });
            b.add_force(Applied(tau_app.clone()));
            let with = b.build().unwrap();
            let (q, u, _) = random_state(&without, &mut rng);
            let err = forward_then_inverse(&with, &without, 0.4, &q, &u, &tau_app);
            println!("{label} state {s}: {err:.1e}");
            assert!(err <= ROUNDOFF, "{label} state {s}: {err:e}");
        }
    }
}

#[test]
fn inverse_of_forward_dynamics_on_the_space_robot() {
    let params = SpaceRobotParams::default();
    let s = Scenario::seed();
    let (q, u) = (s.initial_q(), s.initial_u());
    let plain = SpaceRobot::new(&params).unwrap();
    let nu = plain.model().nu();
    let tau_app: Vec<f64> = (0..nu).map(|r| 3.0 * (r as f64 + 0.5).sin()).collect();
    let applied = tau_app.clone();
    let with = SpaceRobot::with_force_elements(&params, move |b, _| {
        b.add_force(Applied(applied));
        Ok(())
    })
    .unwrap();
    for t in [0.0, 0.7, 3.1] {
        let err = forward_then_inverse(with.model(), plain.model(), t, &q, &u, &tau_app);
        assert!(err <= ROUNDOFF, "t = {t}: {err:e}");
        // Without applied forces the free base needs none.
        let mut ws = Workspace::new(plain.model());
        let mut udot = vec![0.0; nu];
        plain.model().udot(&mut ws, t, &q, &u, &mut udot).unwrap();
        let id = plain
            .model()
            .inverse_dynamics(&mut ws, t, &q, &u, &udot)
            .unwrap();
        assert!(inf_norm(id.generalized_forces()) < 1e-13, "t = {t}");
        assert_eq!(id.drive_forces().len(), 2);
        assert!(inf_norm(id.drive_forces()) > 1e-3, "the arms are driven");
    }
}

/// The generic identity for a built model: by linearity of the forward
/// dynamics in the applied forces, `udot = udot_0 + M⁻¹ τ_app` (M from
/// `Model::mass_matrix`, solved here by nalgebra's Cholesky) is the du/dt of
/// the model with τ_app applied; its inverse dynamics is τ_app.
fn identity_by_mass_matrix(model: &Model, t: f64, q: &[f64], u: &[f64], tau_app: &[f64]) -> f64 {
    let nu = model.nu();
    let mut ws = Workspace::new(model);
    let mut udot0 = vec![0.0; nu];
    model.udot(&mut ws, t, q, u, &mut udot0).unwrap();
    let m = model.mass_matrix(&mut ws, t, q).unwrap().clone();
    let x = m
        .clone()
        .cholesky()
        .unwrap()
        .solve(&DVector::from_column_slice(tau_app));
    let udot: Vec<f64> = udot0.iter().zip(x.iter()).map(|(a, b)| a + b).collect();
    let scale = backward_error_scale(model, &mut ws, t, q, u, &udot, tau_app);
    let id = model.inverse_dynamics(&mut ws, t, q, u, &udot).unwrap();
    rel_diff(id.generalized_forces(), tau_app, scale)
}

#[test]
fn inverse_of_forward_dynamics_on_the_bicycle_tree() {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let model = bike.model();
    let nq = model.nq();
    let mut rng = Rng(5);
    for v in [0.0, 2.0, 5.0] {
        let y = bike.state(v, 0.1, -0.2, 0.3, 0.4).unwrap();
        let (q, u) = y.split_at(nq);
        let tau_app: Vec<f64> = (0..model.nu()).map(|_| rng.range(-5.0, 5.0)).collect();
        let err = identity_by_mass_matrix(model, 0.0, q, u, &tau_app);
        assert!(err <= ROUNDOFF, "v = {v}: {err:e}");
        let err = identity_by_mass_matrix(model, 0.0, q, u, &vec![0.0; model.nu()]);
        assert!(err <= ROUNDOFF, "v = {v}, no applied force: {err:e}");
    }
}

/// τ from the dense path: `τ = −F*(du/dt) − F`, with
/// `F*(du/dt) = −(M du/dt + C)` and the generalized active forces F.
fn dense_tau(model: &Model, t: f64, q: &[f64], u: &[f64], udot: &[f64]) -> (Vec<f64>, f64) {
    let mut ws = Workspace::new(model);
    let d = model.dynamics(&mut ws, t, q, u).unwrap();
    let mut fstar = vec![0.0; model.nu()];
    d.generalized_inertia_forces(udot, &mut fstar).unwrap();
    let f = d.generalized_active_forces();
    let scale = 1.0 + inf_norm(&fstar) + inf_norm(f);
    (fstar.iter().zip(f).map(|(a, b)| -a - b).collect(), scale)
}

#[test]
fn inverse_dynamics_equals_the_dense_path_at_any_acceleration() {
    let mut rng = Rng(11);
    for (label, builder) in urdf_cases() {
        // A spring-damper and a motor on the last 1-DOF joint (on the
        // prescribed tree's telescope, behind the driven elbow).
        let (mut b, last) = builder();
        b.add_force(UniformGravity { acceleration: G });
        b.add_force(SpringDamper {
            joint: last,
            stiffness: 30.0,
            damping: 0.2,
            rest: 0.3,
        });
        b.add_force(JointForce::new(last, |t, q, v| 2.0 + t - q * v));
        let model = b.build().unwrap();
        for _ in 0..3 {
            let (q, u, a) = random_state(&model, &mut rng);
            let (want, scale) = dense_tau(&model, 0.4, &q, &u, &a);
            let mut ws = Workspace::new(&model);
            let id = model.inverse_dynamics(&mut ws, 0.4, &q, &u, &a).unwrap();
            let err = rel_diff(id.generalized_forces(), &want, scale);
            assert!(err <= ROUNDOFF, "{label}: {err:e}");
        }
    }
}

#[test]
fn wrong_inputs_are_typed_errors() {
    let mut b = urdf_builder("panda/panda.urdf", Base::Floating, false);
    b.add_force(UniformGravity { acceleration: G });
    let model = b.build().unwrap();
    let (nq, nu) = (model.nq(), model.nu());
    let mut ws = Workspace::new(&model);
    let (q, u, a) = (model.neutral_q(), vec![0.1; nu], vec![0.2; nu]);
    let len = |e| matches!(e, EvalError::StateLength { .. });
    let nonfinite = |e| matches!(e, EvalError::NonFiniteState { .. });
    assert!(len(model
        .inverse_dynamics(&mut ws, 0.0, &q, &u, &a[1..])
        .unwrap_err()));
    assert!(len(model
        .inverse_dynamics(&mut ws, 0.0, &q[1..], &u, &a)
        .unwrap_err()));
    assert!(len(model
        .inverse_dynamics(&mut ws, 0.0, &q, &[0.0; 3], &a)
        .unwrap_err()));
    assert!(len(model
        .generalized_gravity(&mut ws, 0.0, &vec![0.0; nq + 1])
        .unwrap_err()));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut x = a.clone();
        x[3] = bad;
        match model
            .inverse_dynamics(&mut ws, 0.0, &q, &u, &x)
            .unwrap_err()
        {
            EvalError::NonFiniteState { what, index, .. } => {
                assert_eq!((what, index), ("du/dt", 3));
            }
            e => panic!("{e}"),
        }
        let mut x = q.clone();
        x[8] = bad;
        assert!(nonfinite(
            model
                .inverse_dynamics(&mut ws, 0.0, &x, &u, &a)
                .unwrap_err()
        ));
        assert!(nonfinite(
            model.generalized_gravity(&mut ws, 0.0, &x).unwrap_err()
        ));
        let mut x = u.clone();
        x[0] = bad;
        assert!(nonfinite(
            model
                .inverse_dynamics(&mut ws, 0.0, &q, &x, &a)
                .unwrap_err()
        ));
        assert!(nonfinite(
            model
                .inverse_dynamics(&mut ws, bad, &q, &u, &a)
                .unwrap_err()
        ));
        assert!(nonfinite(
            model.generalized_gravity(&mut ws, bad, &q).unwrap_err()
        ));
    }
    // Finite inputs that overflow: refused, never an infinite τ.
    let huge = vec![1e200; nu];
    assert!(matches!(
        model
            .inverse_dynamics(&mut ws, 0.0, &q, &huge, &a)
            .unwrap_err(),
        EvalError::NonFiniteInput { .. }
    ));
    let fine = vec![1e150; nu];
    assert!(model.inverse_dynamics(&mut ws, 0.0, &q, &u, &fine).is_ok());
    let mut zero_quat = q.clone();
    zero_quat[3..7].fill(0.0);
    assert!(matches!(
        model
            .generalized_gravity(&mut ws, 0.0, &zero_quat)
            .unwrap_err(),
        EvalError::DegenerateQuaternion { .. }
    ));
    let other = urdf_builder("ur5/ur5.urdf", Base::Fixed, false)
        .build()
        .unwrap();
    let mut foreign = Workspace::new(&other);
    assert!(matches!(
        model
            .inverse_dynamics(&mut foreign, 0.0, &q, &u, &a)
            .unwrap_err(),
        EvalError::WorkspaceMismatch { .. }
    ));
    assert!(matches!(
        model
            .generalized_gravity(&mut foreign, 0.0, &q)
            .unwrap_err(),
        EvalError::WorkspaceMismatch { .. }
    ));
    // After errors the workspace still gives the right answer.
    let (want, scale) = dense_tau(&model, 0.0, &q, &u, &a);
    let id = model.inverse_dynamics(&mut ws, 0.0, &q, &u, &a).unwrap();
    assert!(rel_diff(id.generalized_forces(), &want, scale) <= ROUNDOFF);
}

#[test]
fn a_force_element_returning_nan_is_reported() {
    #[derive(Debug)]
    struct Broken;
    impl ForceElement for Broken {
        fn accumulate(
            &self,
            _kin: &Kinematics<'_>,
            forces: &mut ForceAccumulator<'_>,
        ) -> Result<(), EvalError> {
            forces.add_generalized_force(0, f64::NAN)
        }
        fn is_gravity(&self) -> bool {
            true
        }
    }
    let mut b = urdf_builder("ur5/ur5.urdf", Base::Fixed, false);
    b.add_force(Broken);
    let model = b.build().unwrap();
    let nu = model.nu();
    let mut ws = Workspace::new(&model);
    let q = model.neutral_q();
    let z = vec![0.0; nu];
    assert!(matches!(
        model
            .inverse_dynamics(&mut ws, 0.0, &q, &z, &z)
            .unwrap_err(),
        EvalError::NonFiniteInput { .. }
    ));
    assert!(matches!(
        model.generalized_gravity(&mut ws, 0.0, &q).unwrap_err(),
        EvalError::NonFiniteInput { .. }
    ));
}

#[test]
fn a_long_chain_on_the_articulated_body_path_needs_no_dense_storage() {
    // 2,000 links: the dense mass matrix would be 32 MB per matrix; the
    // inverse dynamics runs in O(n) and agrees with the forward dynamics.
    let model = kane::models::floating_tree::floating_tree(1, 2000).unwrap();
    assert_eq!(model.forward_dynamics(), ForwardDynamics::ArticulatedBody);
    let (q, u) = kane::models::floating_tree::sample_state(&model);
    let mut ws = Workspace::new(&model);
    let mut udot = vec![0.0; model.nu()];
    model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
    let id = model.inverse_dynamics(&mut ws, 0.0, &q, &u, &udot).unwrap();
    let tau = id.generalized_forces().to_vec();
    assert_eq!(tau.len(), model.nu());
    // τ = M du/dt + C cancels to round-off: relative to the size of C
    // (the inverse dynamics at du/dt = 0).
    let zeros = vec![0.0; model.nu()];
    let c = model
        .inverse_dynamics(&mut ws, 0.0, &q, &u, &zeros)
        .unwrap();
    let scale = inf_norm(c.generalized_forces());
    println!("{:e}", inf_norm(&tau) / scale);
    assert!(
        inf_norm(&tau) <= 1e-11 * scale,
        "{:e}",
        inf_norm(&tau) / scale
    );
}

#[test]
fn drive_forces_are_net_of_the_joint_forces_on_the_prescribed_joint() {
    // A motor of 4 N m on the prescribed elbow shares its load: the drive
    // exerts 4 N m less, and the motion (prescribed) is the same; a spring
    // on it too, against Dynamics::drive_forces.
    let file = "kane_test_tree/kane_test_tree.urdf";
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    for base in [Base::Fixed, Base::Floating] {
        let build = |motor: f64, spring: bool| {
            let options = UrdfOptions::default().with_base(base);
            let mut robot = urdf::load_file(&path, &options).unwrap();
            robot.prescribe("elbow", Sinusoid::new(0.7, 1.3)).unwrap();
            let elbow = robot.joint_body("elbow").unwrap();
            let mut b = robot.into_builder().unwrap();
            b.add_force(UniformGravity { acceleration: G });
            b.add_force(JointForce::new(elbow, move |_, _, _| motor));
            if spring {
                b.add_force(SpringDamper {
                    joint: elbow,
                    stiffness: 25.0,
                    damping: 0.4,
                    rest: -0.2,
                });
            }
            b.build().unwrap()
        };
        let (plain, motored, sprung) = (build(0.0, false), build(4.0, false), build(0.0, true));
        let mut rng = Rng(41);
        let (q, u, a) = random_state(&plain, &mut rng);
        let t = 0.4;
        let drive = |m: &Model| {
            let mut ws = Workspace::new(m);
            m.inverse_dynamics(&mut ws, t, &q, &u, &a)
                .unwrap()
                .drive_forces()[0]
        };
        let (d0, d4) = (drive(&plain), drive(&motored));
        assert!(
            (d0 - d4 - 4.0).abs() <= 1e-12 * (1.0 + d0.abs()),
            "{base:?}: {d0} {d4}"
        );
        let mut ws = Workspace::new(&sprung);
        let view = sprung.dynamics(&mut ws, t, &q, &u).unwrap();
        let (udot, want) = (view.udot().to_vec(), view.drive_forces()[0].force);
        let mut ws = Workspace::new(&sprung);
        let got = sprung
            .inverse_dynamics(&mut ws, t, &q, &u, &udot)
            .unwrap()
            .drive_forces()[0];
        assert!(
            (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
            "{base:?}: {got} {want}"
        );
        let mut ws = Workspace::new(&plain);
        let unsprung = plain
            .inverse_dynamics(&mut ws, t, &q, &u, &udot)
            .unwrap()
            .drive_forces()[0];
        assert!((got - unsprung).abs() > 1e-3, "the spring loads the joint");
    }
}
