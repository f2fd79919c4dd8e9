//! Every typed constraint error, each naming the constraint at fault; and a
//! user constraint through the `Constraint` trait.

use kane::constraints::{
    BallClosure, ConstrainedSystem, Constraint, ConstraintError, ConstraintRows, ConstraintSet,
    ConstraintWorkspace, RollingDisk,
};
use kane::kinematics::Kinematics;
use kane::{Body, BodyId, Error, Joint, Model, ModelBuilder, Parent};
use nalgebra::{Isometry3, Vector3};

/// A user constraint: `u[speed] = rate` (one nonholonomic row), or a NaN.
#[derive(Debug)]
struct SpeedLock {
    name: String,
    speed: usize,
    rate: f64,
}

impl Constraint for SpeedLock {
    fn name(&self) -> &str {
        &self.name
    }
    fn rows(&self) -> usize {
        1
    }
    fn velocity_rows(
        &self,
        _kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        rows.a_row_mut(0)[self.speed] = 1.0;
        *rows.b_mut(0) = -self.rate;
        Ok(())
    }
}

fn lock(name: &str, speed: usize, rate: f64) -> Box<dyn Constraint> {
    Box::new(SpeedLock {
        name: name.into(),
        speed,
        rate,
    })
}

/// Two links in a chain on revolute joints about z.
fn chain() -> (Model, BodyId, BodyId) {
    let rod = |name: &str| {
        Body::slender_rod(name, 1.0, 1.0, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))
            .unwrap()
    };
    let mut mb = ModelBuilder::new();
    let a = mb
        .add_body(
            rod("a"),
            Parent::Ground,
            Joint::revolute("ja", Vector3::z()),
        )
        .unwrap();
    let b = mb
        .add_body(
            rod("b"),
            a,
            Joint::revolute("jb", Vector3::z())
                .with_parent_placement(Isometry3::translation(1.0, 0.0, 0.0)),
        )
        .unwrap();
    (mb.build().unwrap(), a, b)
}

fn udot_error(model: &Model, set: &ConstraintSet, q: &[f64], u: &[f64]) -> ConstraintError {
    let mut ws = ConstraintWorkspace::new(model, set).unwrap();
    let mut udot = vec![0.0; model.nu()];
    match set.udot(model, &mut ws, 0.0, q, u, &mut udot) {
        Err(Error::Constraint(e)) => e,
        other => panic!("expected a constraint error, got {other:?}"),
    }
}

#[test]
fn a_user_constraint_drives_a_speed() {
    // u_b = 0.7 rad/s locked; the first link swings under the lock's force.
    let (model, _, _) = chain();
    let set = ConstraintSet::new(&model, vec![lock("lock", 1, 0.7)]).unwrap();
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let mut y = vec![0.3, 0.2, 1.0, 0.0];
    system.assemble(0.0, &mut y, 1e-12).unwrap();
    // Minimum-norm projection sets u_b to the locked rate, keeps u_a.
    assert_eq!((y[2], y[3]), (1.0, 0.7));
    let eval = system.evaluate(0.0, &y).unwrap();
    assert!(
        eval.udot()[1].abs() < 1e-14,
        "the locked speed does not accelerate"
    );
    assert_eq!(eval.dependent_speeds(), &[1]);
    assert!(
        eval.reaction(0).unwrap().is_none(),
        "user constraints define no reaction by default"
    );
    // The multiplier is the torque that keeps u_b constant: the generalized
    // inertia force on u_b at the solved accelerations.
    let tree = eval;
    let mut fstar = [0.0; 2];
    tree.generalized_inertia_forces(eval.udot(), &mut fstar)
        .unwrap();
    let lambda = eval.multipliers()[0];
    assert!((lambda + fstar[1] + tree.generalized_active_forces()[1]).abs() < 1e-13);
}

#[test]
fn a_redundant_row_is_named() {
    let (model, _, _) = chain();
    let set =
        ConstraintSet::new(&model, vec![lock("first", 1, 0.5), lock("second", 1, 0.5)]).unwrap();
    match udot_error(&model, &set, &[0.1, 0.2], &[0.0, 0.5]) {
        ConstraintError::Redundant {
            constraint, row, ..
        } => assert_eq!((constraint.as_str(), row), ("second", 0)),
        e => panic!("{e:?}"),
    }
}

#[test]
fn an_inconsistent_row_is_named() {
    let (model, _, _) = chain();
    let set = ConstraintSet::new(&model, vec![lock("slow", 1, 0.5), lock("fast", 1, 2.0)]).unwrap();
    match udot_error(&model, &set, &[0.1, 0.2], &[0.0, 0.5]) {
        ConstraintError::Inconsistent {
            constraint,
            residual,
            ..
        } => {
            assert_eq!(constraint, "fast");
            assert!((residual - 1.5).abs() < 1e-12);
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn named_dependent_speeds_with_a_singular_jacobian_are_refused() {
    let (model, _, _) = chain();
    let set = ConstraintSet::new(&model, vec![lock("lock", 1, 0.5)]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    // The lock's row does not involve speed 0.
    ws.set_dependent_speeds(Some(&[0])).unwrap();
    let mut udot = [0.0; 2];
    match set.udot(&model, &mut ws, 0.0, &[0.1, 0.2], &[0.0, 0.5], &mut udot) {
        Err(Error::Constraint(ConstraintError::SingularJacobian { constraint, .. })) => {
            assert_eq!(constraint, "lock")
        }
        other => panic!("{other:?}"),
    }
    for bad in [&[0usize, 1][..], &[2], &[]] {
        assert!(matches!(
            ws.set_dependent_speeds(Some(bad)),
            Err(Error::Constraint(ConstraintError::InvalidSplit { .. }))
        ));
    }
}

#[test]
fn a_nan_from_a_constraint_is_named() {
    let (model, _, _) = chain();
    let set = ConstraintSet::new(&model, vec![lock("nan", 1, f64::NAN)]).unwrap();
    match udot_error(&model, &set, &[0.1, 0.2], &[0.0, 0.5]) {
        ConstraintError::NonFinite {
            constraint, what, ..
        } => assert_eq!((constraint.as_str(), what), ("nan", "velocity term b")),
        e => panic!("{e:?}"),
    }
}

#[test]
fn a_state_violating_the_constraints_is_named() {
    let (model, _, b) = chain();
    // The tip of b pinned at (1, 1, 0): reachable (|.| = 1.41 < 2).
    let pin = BallClosure::to_ground(
        "pin",
        b,
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.0),
    )
    .in_plane(Vector3::z());
    let set = ConstraintSet::new(&model, vec![Box::new(pin)]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let (q, u) = ([0.0, 0.0], [0.0, 0.0]);
    match set.check_state(&model, &mut ws, 0.0, &q, &u, 1e-9, 1e-9) {
        Err(Error::Constraint(ConstraintError::Violated {
            constraint,
            level,
            residual,
            ..
        })) => {
            assert_eq!((constraint.as_str(), level), ("pin", "position"));
            assert!((residual - 1.0).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // Assembled, it passes; with a wrong speed it fails at the velocity level.
    let (mut q, mut u) = ([0.5, 0.5], [1.0, 0.0]);
    set.assemble(&model, &mut ws, 0.0, &mut q, &mut u, 1e-13)
        .unwrap();
    set.check_state(&model, &mut ws, 0.0, &q, &u, 1e-12, 1e-12)
        .unwrap();
    u[0] += 0.1;
    assert!(matches!(
        set.check_state(&model, &mut ws, 0.0, &q, &u, 1e-12, 1e-12),
        Err(Error::Constraint(ConstraintError::Violated {
            level: "velocity",
            ..
        }))
    ));
}

#[test]
fn an_unreachable_closure_fails_to_assemble() {
    let (model, _, b) = chain();
    // The chain reaches 2 m; the pin is 3 m away.
    let pin = BallClosure::to_ground(
        "far",
        b,
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(3.0, 0.0, 0.0),
    )
    .in_plane(Vector3::z());
    let set = ConstraintSet::new(&model, vec![Box::new(pin)]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let mut q = [0.3, 0.4];
    match set.project_positions(&model, &mut ws, 0.0, &mut q, 1e-12) {
        Err(Error::Constraint(ConstraintError::AssemblyFailed {
            constraint,
            residual,
            ..
        })) => {
            assert_eq!(constraint, "far");
            assert!(residual > 0.5);
        }
        // Stretched straight, the Jacobian loses rank: also a named error.
        Err(Error::Constraint(ConstraintError::Redundant { constraint, .. })) => {
            assert_eq!(constraint, "far")
        }
        other => panic!("{other:?}"),
    }
}

/// A body id the two-body chain does not have (the third body of another model).
fn ghost_body() -> BodyId {
    let mut mb = ModelBuilder::new();
    let mut parent = Parent::Ground;
    let mut last = None;
    for name in ["x", "y", "z"] {
        let id = mb
            .add_body(
                Body::sphere(name, 1.0, 0.1).unwrap(),
                parent,
                Joint::revolute(name, Vector3::z()),
            )
            .unwrap();
        parent = id.into();
        last = Some(id);
    }
    last.unwrap()
}

#[test]
fn invalid_definitions_are_refused_when_the_set_is_built() {
    let (model, a, _) = chain();
    let cases: Vec<(Box<dyn Constraint>, &str)> = vec![
        (
            Box::new(RollingDisk::new(
                "neg",
                a,
                Vector3::zeros(),
                Vector3::y(),
                -0.1,
            )),
            "neg",
        ),
        (
            Box::new(RollingDisk::new(
                "axis",
                a,
                Vector3::zeros(),
                Vector3::zeros(),
                0.1,
            )),
            "axis",
        ),
        (
            Box::new(BallClosure::new(
                "same",
                a,
                Vector3::zeros(),
                a,
                Vector3::x(),
            )),
            "same",
        ),
        (
            Box::new(BallClosure::to_ground(
                "ghost",
                ghost_body(),
                Vector3::zeros(),
                Vector3::x(),
            )),
            "ghost",
        ),
        (
            Box::new(
                BallClosure::to_ground("plane", a, Vector3::zeros(), Vector3::x())
                    .in_plane(Vector3::zeros()),
            ),
            "plane",
        ),
        (
            Box::new(BallClosure::to_ground(
                "rows",
                a,
                Vector3::x(),
                Vector3::x(),
            )),
            "rows",
        ),
    ];
    for (c, name) in cases {
        match ConstraintSet::new(&model, vec![c]) {
            Err(Error::Constraint(ConstraintError::InvalidDefinition { constraint, .. })) => {
                assert_eq!(constraint, name)
            }
            other => panic!("{name}: {other:?}"),
        }
    }
    assert!(
        ConstraintSet::new(&model, vec![lock("x", 0, 1.0), lock("x", 1, 1.0)]).is_err(),
        "duplicate names"
    );
}

#[test]
fn a_wheel_lying_flat_is_degenerate() {
    let mut mb = ModelBuilder::new();
    let d = mb
        .add_body(
            Body::solid_cylinder("disk", 1.0, 0.3, 0.01, Vector3::y()).unwrap(),
            Parent::Ground,
            Joint::free("f"),
        )
        .unwrap();
    let model = mb.build().unwrap();
    let set = ConstraintSet::new(
        &model,
        vec![Box::new(RollingDisk::new(
            "wheel",
            d,
            Vector3::zeros(),
            Vector3::y(),
            0.3,
        ))],
    )
    .unwrap();
    // Rotated 90° about x: the axle points up.
    let c = std::f64::consts::FRAC_1_SQRT_2;
    let q = [0.0, 0.0, 0.0, c, c, 0.0, 0.0];
    match udot_error(&model, &set, &q, &[0.0; 6]) {
        ConstraintError::Degenerate { constraint, .. } => assert_eq!(constraint, "wheel"),
        e => panic!("{e:?}"),
    }
}

#[test]
fn both_assemblies_refuse_a_tolerance_that_is_not_positive() {
    // One Newton loop behind both: complete_positions used to accept a NaN
    // tolerance (and return at once with the errors unchecked).
    let (model, _, b) = chain();
    let pin = BallClosure::to_ground(
        "pin",
        b,
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(1.2, -0.8, 0.0),
    )
    .in_plane(Vector3::z());
    let set = ConstraintSet::new(&model, vec![Box::new(pin)]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    for tol in [f64::NAN, 0.0, -1e-12] {
        let mut q = vec![-0.3, 1.2];
        let refused = |r: Result<usize, Error>| {
            matches!(
                r,
                Err(Error::Eval(kane::EvalError::InvalidParameter {
                    name: "tol",
                    ..
                }))
            )
        };
        assert!(refused(
            set.project_positions(&model, &mut ws, 0.0, &mut q, tol)
        ));
        assert!(refused(set.complete_positions(
            &model,
            &mut ws,
            0.0,
            &mut q,
            &[0, 1],
            tol
        )));
        assert_eq!(q, [-0.3, 1.2], "refused before any step");
    }
}

#[test]
fn a_foreign_body_in_a_constraint_is_named_as_the_model_layer_names_it() {
    // It used to say "body index 2 is not in the model" (issue 20, point 14).
    let (model, _, _) = chain();
    let ghost = ghost_body();
    let cases: Vec<Box<dyn Constraint>> = vec![
        Box::new(BallClosure::to_ground(
            "ball",
            ghost,
            Vector3::zeros(),
            Vector3::x(),
        )),
        Box::new(RollingDisk::new(
            "disk",
            ghost,
            Vector3::zeros(),
            Vector3::y(),
            0.1,
        )),
    ];
    for c in cases {
        match ConstraintSet::new(&model, vec![c]) {
            Err(Error::Constraint(ConstraintError::InvalidDefinition { reason, .. })) => {
                assert!(reason.contains("belongs to model #"), "{reason}");
                assert!(reason.contains("look bodies up by name"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }
}

/// A finite but huge state overflows the velocity products: the
/// constrained du/dt is refused with the model layer's typed error naming a
/// speed, not returned infinite with `Ok`.
#[test]
fn an_overflowing_state_is_refused() {
    let (model, _, _) = chain();
    let set = ConstraintSet::new(&model, vec![lock("lock", 1, 1e200)]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let mut udot = vec![0.0; model.nu()];
    match set.udot(
        &model,
        &mut ws,
        0.0,
        &[0.3, 0.2],
        &[1e200, 1e200],
        &mut udot,
    ) {
        Err(Error::Eval(kane::EvalError::Overflow { index, speed, .. })) => {
            assert_eq!(speed, model.speed_name(index).unwrap());
        }
        other => panic!("expected Overflow, got {other:?}"),
    }
    // The constrained ODE system hands it to the stepper as a non-finite
    // derivative (a rejected step), not as an error.
    let mut sys = ConstrainedSystem::new(&model, &set).unwrap();
    let y = [0.3, 0.2, 1e200, 1e200];
    let mut dydt = [0.0; 4];
    kane::ode::OdeSystem::rhs(&mut sys, 0.0, &y, &mut dydt).unwrap();
    assert!(dydt[2..].iter().any(|x| !x.is_finite()));
}
