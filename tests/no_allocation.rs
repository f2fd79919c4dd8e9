//! Evaluating the equations of motion and taking integrator steps allocate
//! nothing once the model, workspace and stepper are set up.

use kane::MultibodySystem;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::ode::{
    Dop853, Dop853Options, OdeSystem, Radau5, Radau5Options, Rk4, Rk4Step, Rk45, Rk45Options,
    Stats, StepOptions, Stepper, Tolerances,
};
use kane::{Body, Joint, ModelBuilder, Parent, SpringDamper, UniformGravity, Workspace};
use nalgebra::{Isometry3, Vector3};

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_in;

#[test]
fn udot_allocates_nothing() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let s = Scenario::seed();
    let (q, u) = (s.initial_q(), s.initial_u());
    let mut ws = Workspace::new(model);
    let mut udot = vec![0.0; model.nu()];
    let mut qdot = vec![0.0; model.nq()];
    let n = allocations_in(|| {
        for i in 0..100 {
            let t = i as f64 * 0.37;
            model.udot(&mut ws, t, &q, &u, &mut udot).unwrap();
            model
                .state_derivative(&mut ws, t, &q, &u, &mut qdot, &mut udot)
                .unwrap();
        }
    });
    assert_eq!(n, 0, "du/dt allocated {n} times in 200 evaluations");
}

#[test]
fn udot_with_force_elements_allocates_nothing() {
    // A pendulum chain with gravity and a spring: the force-element path.
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::sphere("base", 2.0, 0.3).unwrap(),
            Parent::Ground,
            Joint::spherical("ball"),
        )
        .unwrap();
    let link = b
        .add_body(
            Body::slender_rod("link", 1.0, 1.0, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))
                .unwrap(),
            base,
            Joint::revolute("elbow", Vector3::z())
                .with_parent_placement(Isometry3::translation(0.3, 0.0, 0.0)),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: link,
        stiffness: 3.0,
        damping: 0.1,
        rest: 0.2,
    });
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let q = [0.9, 0.1, -0.3, 0.2, 0.4];
    let u = [0.1, -0.2, 0.3, 0.5];
    let mut udot = [0.0; 4];
    let n = allocations_in(|| {
        for _ in 0..100 {
            model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
        }
    });
    assert_eq!(n, 0, "du/dt with force elements allocated {n} times");
}

#[test]
fn articulated_body_udot_allocates_nothing() {
    // The O(n) path, automatic (the 4x6 tree is above the crossover) and
    // forced on a small model, with gravity and a joint spring; and the
    // mass-matrix path forced on the tree (the tree-sparse factorization).
    use kane::ForwardDynamics;
    use kane::models::floating_tree::{floating_tree, sample_state};
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 5.0, Vector3::repeat(0.4)).unwrap(),
            Parent::Ground,
            Joint::free("base"),
        )
        .unwrap();
    let arm = b
        .add_body(
            Body::solid_cylinder("arm", 1.0, 0.02, 0.3, Vector3::x()).unwrap(),
            base,
            Joint::revolute("shoulder", Vector3::z())
                .with_parent_placement(Isometry3::translation(0.2, 0.0, 0.0)),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: arm,
        stiffness: 3.0,
        damping: 0.1,
        rest: 0.2,
    });
    let small = b
        .build()
        .unwrap()
        .with_forward_dynamics(ForwardDynamics::ArticulatedBody);
    let tree = floating_tree(4, 6).unwrap();
    assert_eq!(tree.forward_dynamics(), ForwardDynamics::ArticulatedBody);
    let tree_mm = tree
        .clone()
        .with_forward_dynamics(ForwardDynamics::MassMatrix);
    for model in [&small, &tree, &tree_mm] {
        let (q, u) = sample_state(model);
        let mut ws = Workspace::new(model);
        let mut udot = vec![0.0; model.nu()];
        let n = allocations_in(|| {
            for i in 0..100 {
                model
                    .udot(&mut ws, i as f64 * 0.1, &q, &u, &mut udot)
                    .unwrap();
            }
        });
        assert_eq!(
            n,
            0,
            "du/dt ({:?}) allocated {n} times",
            model.forward_dynamics()
        );
    }
}

#[test]
fn udot_in_central_gravity_allocates_nothing() {
    use kane::gravity::{CentralGravity, J2};
    let robot = SpaceRobot::with_force_elements(&SpaceRobotParams::default(), |b, _| {
        b.add_force(CentralGravity::earth().with_j2(J2::earth()));
        Ok(())
    })
    .unwrap();
    let model = robot.model();
    let s = Scenario::orbit(kane::gravity::EARTH_MU).unwrap();
    let (q, u) = (s.initial_q(), s.initial_u());
    let mut ws = Workspace::new(model);
    let mut udot = vec![0.0; model.nu()];
    let n = allocations_in(|| {
        for i in 0..100 {
            model
                .udot(&mut ws, i as f64 * 0.37, &q, &u, &mut udot)
                .unwrap();
        }
    });
    assert_eq!(n, 0, "du/dt in central gravity allocated {n} times");
}

#[test]
fn generalized_jacobian_allocates_nothing_once_set_up() {
    use kane::free_floating::{FreeFloating, GeneralizedJacobian};
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let ff = FreeFloating::new(model).unwrap();
    let mut jac = GeneralizedJacobian::new(&ff);
    let s = Scenario::seed();
    let (q, u) = (s.initial_q(), s.initial_u());
    let mut ws = Workspace::new(model);
    let tip = Vector3::new(-1.0, 0.0, 0.0);
    let mut rates = [0.0; 2];
    let n = allocations_in(|| {
        for i in 0..100 {
            let kin = model.kinematics(&mut ws, i as f64 * 0.37, &q, &u).unwrap();
            ff.evaluate(&kin, robot.yellow_arm(), &tip, &mut jac)
                .unwrap();
            ff.joint_rates(&kin, &mut rates).unwrap();
        }
    });
    assert_eq!(n, 0, "the generalized Jacobian allocated {n} times");
}

#[test]
fn integrator_steps_allocate_nothing() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let y0 = Scenario::seed().initial_state();
    let mut system = MultibodySystem::new(robot.model());
    let dim = system.dim();
    let options = Rk45Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-8,
                atol: 1e-10.into(),
            },
            ..Rk45Options::default().step
        },
        ..Rk45Options::default()
    };
    let mut rk45 = Rk45::new(dim, options).unwrap();
    let mut rk4 = Rk4::new(dim, Rk4Step::Size(0.01)).unwrap();
    // DOP853 with its dense output on (three more stages per step).
    let mut dop853 = Dop853::new(
        dim,
        Dop853Options::with_tol(Tolerances {
            rtol: 1e-10,
            atol: 1e-12.into(),
        }),
    )
    .unwrap();
    // Radau IIA with the default finite-difference Jacobian of the
    // multibody system: Jacobians, LU decompositions and Newton iterations.
    let mut radau5 = Radau5::new(
        dim,
        Radau5Options::with_tol(Tolerances {
            rtol: 1e-8,
            atol: 1e-10.into(),
        }),
    )
    .unwrap();
    // A stepper behind a box, as chosen at run time.
    let mut boxed: Box<dyn Stepper> = Box::new(Rk45::new(dim, Rk45Options::default()).unwrap());
    let mut out = vec![0.0; dim];
    let mut stats_seen = Vec::new();
    for stepper in [
        &mut rk45 as &mut dyn StepperObject,
        &mut rk4,
        &mut dop853,
        &mut radau5,
        &mut boxed,
    ] {
        let mut y = y0.clone();
        let mut stats = Stats::default();
        stepper.init_dyn(&mut system, 0.0, &y, 300.0);
        let mut t = 0.0;
        let n = allocations_in(|| {
            for _ in 0..200 {
                t = stepper.step_dyn(&mut system, t, &mut y, 300.0, &mut stats);
                stepper.dense_dyn(t, &mut out);
                system.project(&mut y).unwrap();
            }
        });
        assert_eq!(n, 0, "200 steps allocated {n} times");
        assert!(t > 0.0);
        stats_seen.push(stats);
    }
    // The measured Radau steps did evaluate Jacobians and factor matrices.
    let radau = stats_seen[3];
    assert!(
        radau.jacobian_evaluations >= 1 && radau.lu_decompositions >= 2,
        "{radau:?}"
    );
}

/// Object-safe wrapper so one loop covers all the steppers.
trait StepperObject {
    fn init_dyn(&mut self, sys: &mut MultibodySystem<'_>, t0: f64, y0: &[f64], t_end: f64);
    fn step_dyn(
        &mut self,
        sys: &mut MultibodySystem<'_>,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> f64;
    fn dense_dyn(&self, t: f64, out: &mut [f64]);
}

impl<S: Stepper + ?Sized> StepperObject for S {
    fn init_dyn(&mut self, sys: &mut MultibodySystem<'_>, t0: f64, y0: &[f64], t_end: f64) {
        self.init(sys, t0, y0, t_end).unwrap();
    }
    fn step_dyn(
        &mut self,
        sys: &mut MultibodySystem<'_>,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> f64 {
        self.step(sys, t, y, t_end, stats).unwrap()
    }
    fn dense_dyn(&self, t: f64, out: &mut [f64]) {
        self.dense_output(t, out).unwrap();
    }
}

#[test]
fn multibody_qdot_and_udot_alone_allocate_nothing() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let y = Scenario::seed().initial_state();
    let mut system = MultibodySystem::new(robot.model());
    let (nq, nu) = (robot.model().nq(), robot.model().nu());
    let (mut qdot, mut udot) = (vec![0.0; nq], vec![0.0; nu]);
    system.udot(0.0, &y, &mut udot).unwrap();
    let n = allocations_in(|| {
        for k in 0..100 {
            system.qdot(&y, &mut qdot).unwrap();
            system.udot(0.01 * k as f64, &y, &mut udot).unwrap();
        }
    });
    assert_eq!(n, 0, "dq/dt and du/dt allocated {n} times");
}

#[cfg(feature = "urdf")]
#[test]
fn urdf_robot_udot_allocates_nothing() {
    use kane::urdf::{self, JointDynamics, MimicJoints, UrdfOptions};
    // The Panda on a floating base with gravity and its joint damping as
    // JointForce elements (ViscousDamping): the loaded model's hot path.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/urdf/panda/panda.urdf"
    );
    let options = UrdfOptions::floating_base()
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::ViscousDamping);
    let mut b = urdf::load_file(path, &options)
        .unwrap()
        .into_builder()
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let mut q = vec![0.3; model.nq()];
    q[3..7].copy_from_slice(&[0.5, 0.5, -0.5, 0.5]);
    let u = vec![0.2; model.nu()];
    let mut udot = vec![0.0; model.nu()];
    let n = allocations_in(|| {
        for _ in 0..100 {
            model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
        }
    });
    assert_eq!(n, 0, "du/dt of a URDF robot allocated {n} times");
}

/// A planar four-bar (crank, coupler, rocker; ball closure in the plane)
/// and a rolling disk: the constrained hot paths.
fn constrained_models() -> Vec<(kane::Model, kane::constraints::ConstraintSet, Vec<f64>)> {
    use kane::constraints::{BallClosure, ConstraintSet, RollingDisk};
    let rod = |name: &str, len: f64| {
        Body::slender_rod(name, len, len, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(len / 2.0, 0.0, 0.0))
            .unwrap()
    };
    let mut b = ModelBuilder::new();
    let crank = b
        .add_body(
            rod("crank", 0.3),
            Parent::Ground,
            Joint::revolute("O", Vector3::z()),
        )
        .unwrap();
    let coupler = b
        .add_body(
            rod("coupler", 1.0),
            crank,
            Joint::revolute("A", Vector3::z())
                .with_parent_placement(Isometry3::translation(0.3, 0.0, 0.0)),
        )
        .unwrap();
    let rocker = b
        .add_body(
            rod("rocker", 0.8),
            Parent::Ground,
            Joint::revolute("D", Vector3::z())
                .with_parent_placement(Isometry3::translation(1.0, 0.0, 0.0)),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -9.81, 0.0),
    });
    let four_bar = b.build().unwrap();
    let closure = BallClosure::new(
        "B",
        coupler,
        Vector3::new(1.0, 0.0, 0.0),
        rocker,
        Vector3::new(0.8, 0.0, 0.0),
    )
    .in_plane(Vector3::z());
    let four_bar_set = ConstraintSet::new(&four_bar, vec![Box::new(closure)]).unwrap();

    let mut b = ModelBuilder::new();
    let disk = b
        .add_body(
            Body::solid_cylinder("disk", 1.0, 0.3, 0.01, Vector3::y()).unwrap(),
            Parent::Ground,
            Joint::free("free"),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let disk_model = b.build().unwrap();
    let wheel = RollingDisk::new("wheel", disk, Vector3::zeros(), Vector3::y(), 0.3);
    let disk_set = ConstraintSet::new(&disk_model, vec![Box::new(wheel)]).unwrap();
    let c = 0.1f64.cos();
    let s = 0.1f64.sin();
    // Leaning 0.2 rad about x, rolling along x; assembled below.
    let disk_y = vec![0.0, 0.0, 0.3, c, s, 0.0, 0.0, 1.0, 0.0, 0.0, 0.2, -3.0, 0.4];
    vec![
        (four_bar, four_bar_set, vec![1.0, -1.4, 1.6, 2.0, 0.0, 0.0]),
        (disk_model, disk_set, disk_y),
    ]
}

#[test]
fn constrained_udot_and_projection_allocate_nothing() {
    use kane::constraints::ConstrainedSystem;
    for (model, set, mut y) in constrained_models() {
        let mut system = ConstrainedSystem::new(&model, &set).unwrap();
        system.assemble(0.0, &mut y, 1e-13).unwrap();
        let mut projector = system.projector().unwrap();
        let mut dydt = vec![0.0; system.dim()];
        let mut y1 = y.clone();
        let mut reactions = 0.0;
        let n = allocations_in(|| {
            for i in 0..100 {
                let t = 0.01 * i as f64;
                system.rhs(t, &y, &mut dydt).unwrap();
                let eval = system.evaluate(t, &y).unwrap();
                reactions += eval.reaction(0).unwrap().unwrap().force.norm();
                // A perturbed state put back on the constraints.
                y1.copy_from_slice(&y);
                y1[0] += 1e-6;
                projector.project(t, &mut y1).unwrap();
            }
        });
        assert_eq!(n, 0, "constrained evaluations allocated {n} times");
        assert!(reactions > 0.0);
    }
}

#[test]
fn constrained_integrator_steps_allocate_nothing() {
    use kane::constraints::ConstrainedSystem;
    for (model, set, mut y) in constrained_models() {
        let mut system = ConstrainedSystem::new(&model, &set).unwrap();
        system.assemble(0.0, &mut y, 1e-13).unwrap();
        let mut projector = system.projector().unwrap();
        let options = Rk45Options {
            step: StepOptions {
                tol: Tolerances {
                    rtol: 1e-8,
                    atol: 1e-10.into(),
                },
                ..Rk45Options::default().step
            },
            ..Rk45Options::default()
        };
        let mut rk45 = Rk45::new(y.len(), options).unwrap();
        let mut stats = Stats::default();
        rk45.init(&mut system, 0.0, &y, 100.0).unwrap();
        let mut t = 0.0;
        let n = allocations_in(|| {
            for _ in 0..100 {
                t = rk45
                    .step(&mut system, t, &mut y, 100.0, &mut stats)
                    .unwrap();
                projector.project(t, &mut y).unwrap();
                rk45.state_modified(&mut system, t, &y).unwrap();
            }
        });
        assert_eq!(n, 0, "100 constrained steps allocated {n} times");
        assert!(t > 0.0);
    }
}

#[test]
fn planar_joint_udot_and_qdot_allocate_nothing() {
    // A planar joint (not about a coordinate axis) under a revolute and a
    // spherical child, both forward-dynamics methods, and dq/dt.
    use kane::ForwardDynamics;
    let mut b = ModelBuilder::new();
    let puck = b
        .add_body(
            Body::cuboid("puck", 2.0, Vector3::new(0.3, 0.2, 0.1)).unwrap(),
            Parent::Ground,
            Joint::planar("table", Vector3::new(0.1, 0.2, 1.0)),
        )
        .unwrap();
    b.add_body(
        Body::solid_cylinder("arm", 1.0, 0.02, 0.3, Vector3::x()).unwrap(),
        puck,
        Joint::revolute("hinge", Vector3::y())
            .with_parent_placement(Isometry3::translation(0.2, 0.0, 0.0)),
    )
    .unwrap();
    b.add_body(
        Body::sphere("ball", 0.5, 0.05).unwrap(),
        puck,
        Joint::spherical("knob").with_parent_placement(Isometry3::translation(0.0, 0.1, 0.1)),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -9.81, -1.0),
    });
    let model = b.build().unwrap();
    let q = [0.1, -0.2, 0.7, 0.4, 0.9, 0.1, -0.2, 0.3];
    let u = [0.5, -0.3, 1.2, 0.8, 0.1, -0.4, 0.6];
    for method in [
        ForwardDynamics::MassMatrix,
        ForwardDynamics::ArticulatedBody,
    ] {
        let model = model.clone().with_forward_dynamics(method);
        let mut ws = Workspace::new(&model);
        let (mut qdot, mut udot) = (vec![0.0; model.nq()], vec![0.0; model.nu()]);
        let n = allocations_in(|| {
            for i in 0..100 {
                model.qdot(&q, &u, &mut qdot).unwrap();
                model
                    .udot(&mut ws, i as f64 * 0.1, &q, &u, &mut udot)
                    .unwrap();
            }
        });
        assert_eq!(n, 0, "planar du/dt ({method:?}) allocated {n} times");
    }
}
