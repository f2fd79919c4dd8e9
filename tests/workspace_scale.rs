//! Workspaces of very large models: no abort, a typed error naming the size
//! (issue 15, point 5: `Workspace::new` on a 100,000-link chain used to abort
//! the process on an 80 GB allocation). On the default (articulated-body)
//! path such a model needs no dense storage at all (issue 11).

use kane::models::chain::chain;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::{EvalError, Workspace};

#[test]
fn a_100_000_link_chain_builds_and_its_workspace_never_aborts() {
    use kane::ForwardDynamics;
    let model = chain(100_000).unwrap();
    assert_eq!(model.nu(), 100_006);
    let dense_bytes = 100_006u128 * 100_006 * 8;
    let check_typed = |e: &EvalError| {
        let EvalError::WorkspaceTooLarge { what, bytes, nu } = e else {
            panic!("not the typed error: {e}");
        };
        assert_eq!((*bytes, *nu), (dense_bytes, 100_006), "{what}");
        assert!(e.to_string().contains(&dense_bytes.to_string()), "{e}");
    };
    let (q, u) = (model.neutral_q(), vec![0.0; model.nu()]);
    let mut udot = vec![0.0; model.nu()];

    // The default path (articulated body) needs no dense storage: the
    // workspace is O(n), du/dt evaluates; the mass matrix, asked for, is
    // allocated then, or refused with the typed error.
    assert_eq!(model.forward_dynamics(), ForwardDynamics::ArticulatedBody);
    let mut ws = Workspace::try_new(&model).unwrap();
    let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
    let tip = model.body_ids().last().unwrap();
    let x = kin.origin(tip).unwrap().x;
    assert!((x - 0.5 * 100_000.0).abs() < 1e-6, "tip at x = {x}");
    model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
    // At rest with no forces nothing accelerates.
    assert!(udot.iter().all(|&a| a == 0.0));
    match model.mass_matrix(&mut ws, 0.0, &q) {
        // A machine with 160 GB to spare: nothing to refuse.
        Ok(_) => {}
        Err(e) => check_typed(&e),
    }

    // Forced onto the mass-matrix path, the same chain needs the dense
    // storage up front.
    let forced = model.with_forward_dynamics(ForwardDynamics::MassMatrix);
    match Workspace::try_new(&forced) {
        Ok(_) => {}
        Err(e) => {
            check_typed(&e);
            // The infallible constructor builds the workspace without the
            // dense storage: the O(n) kinematics evaluate, the dense path
            // reports the same error instead of aborting.
            let mut ws = Workspace::new(&forced);
            forced.kinematics(&mut ws, 0.0, &q, &u).unwrap();
            let err = forced.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap_err();
            check_typed(&err);
            let err = forced.mass_matrix(&mut ws, 0.0, &q).unwrap_err();
            check_typed(&err);
            assert!(forced.dynamics(&mut ws, 0.0, &q, &u).is_err());
        }
    }
}

#[test]
fn try_new_and_new_give_the_same_du_dt_bit_for_bit() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let s = Scenario::seed();
    let (q, u) = (s.initial_q(), s.initial_u());
    let mut a = Workspace::new(model);
    let mut b = Workspace::try_new(model).unwrap();
    let (mut ua, mut ub) = (vec![0.0; model.nu()], vec![0.0; model.nu()]);
    for t in [0.0, 1.3, 40.0] {
        model.udot(&mut a, t, &q, &u, &mut ua).unwrap();
        model.udot(&mut b, t, &q, &u, &mut ub).unwrap();
        assert_eq!(
            ua.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            ub.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
}
