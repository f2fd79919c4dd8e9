//! Prints du/dt (and the mass matrix) bit for bit, as hexadecimal `f64`
//! bits, on four models at fixed pseudo-random states: the space robot, the
//! Whipple bicycle (its tree and its constrained du/dt), a URDF robot
//! (Panda, fixed and floating base) and a 64-link chain on a free base (both
//! forward-dynamics methods).
//!
//! A refactoring that claims to be behaviour-neutral runs this before and
//! after and diffs the two outputs:
//!
//! ```sh
//! cargo run --release -q --example udot_bits > before.txt
//! # ... the change ...
//! cargo run --release -q --example udot_bits > after.txt
//! cmp before.txt after.txt
//! ```

use kane::constraints::ConstraintWorkspace;
use kane::models::bicycle::{WhippleBicycle, WhippleParams};
use kane::models::chain::chain;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::{ForwardDynamics, Model, Workspace};

/// A fixed linear congruential sequence in [-1, 1): the same states on every
/// machine and every run.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn hex(label: &str, v: &[f64]) {
    let bits: Vec<String> = v.iter().map(|x| format!("{:016x}", x.to_bits())).collect();
    println!("{label}: {}", bits.join(" "));
}

/// A random state about the neutral configuration, quaternions normalized.
fn random_state(model: &Model, rng: &mut Lcg) -> (Vec<f64>, Vec<f64>) {
    let mut q = model.neutral_q();
    for x in q.iter_mut() {
        *x += 0.5 * rng.next();
    }
    model.normalize_quaternions(&mut q).unwrap();
    let u = (0..model.nu()).map(|_| rng.next()).collect();
    (q, u)
}

fn dump_model(name: &str, model: &Model, rng: &mut Lcg, states: usize) {
    let mut ws = Workspace::new(model);
    let mut udot = vec![0.0; model.nu()];
    for k in 0..states {
        let (q, u) = random_state(model, rng);
        let t = 0.1 * k as f64;
        match model.udot(&mut ws, t, &q, &u, &mut udot) {
            Ok(()) => hex(&format!("{name} udot {k}"), &udot),
            Err(e) => println!("{name} udot {k}: error {e}"),
        }
        match model.mass_matrix(&mut ws, t, &q) {
            Ok(m) => hex(&format!("{name} M {k}"), m.as_slice()),
            Err(e) => println!("{name} M {k}: error {e}"),
        }
    }
}

fn main() {
    let mut rng = Lcg(0x5eed);

    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let scenario = Scenario::seed();
    let mut ws = Workspace::new(robot.model());
    let mut udot = vec![0.0; robot.model().nu()];
    robot
        .model()
        .udot(
            &mut ws,
            1.3,
            &scenario.initial_q(),
            &scenario.initial_u(),
            &mut udot,
        )
        .unwrap();
    hex("space_robot seed udot", &udot);
    dump_model("space_robot", robot.model(), &mut rng, 8);

    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    dump_model("bicycle_tree", bike.model(), &mut rng, 4);
    let mut cws = ConstraintWorkspace::new(bike.model(), bike.constraints()).unwrap();
    for (k, v) in [0.0, 2.0, 4.6, 7.5].into_iter().enumerate() {
        let y = bike.state(v, 0.1, -0.05, 0.2, 0.3).unwrap();
        let (q, u) = y.split_at(bike.model().nq());
        let mut udot = vec![0.0; bike.model().nu()];
        match bike
            .constraints()
            .udot(bike.model(), &mut cws, 0.0, q, u, &mut udot)
        {
            Ok(()) => hex(&format!("bicycle constrained udot {k}"), &udot),
            Err(e) => println!("bicycle constrained udot {k}: error {e}"),
        }
    }

    #[cfg(feature = "urdf")]
    {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/urdf/panda/panda.urdf"
        );
        for (label, options) in [
            ("panda_fixed", kane::urdf::UrdfOptions::fixed_base()),
            ("panda_floating", kane::urdf::UrdfOptions::floating_base()),
            (
                "panda_damped",
                kane::urdf::UrdfOptions::fixed_base()
                    .with_joint_dynamics(kane::urdf::JointDynamics::ViscousDamping),
            ),
        ] {
            let options = options.with_joint_dynamics(if label == "panda_damped" {
                kane::urdf::JointDynamics::ViscousDamping
            } else {
                kane::urdf::JointDynamics::Ignore
            });
            let options = options.with_mimic(kane::urdf::MimicJoints::Independent);
            let model = kane::urdf::load_file(path, &options)
                .unwrap()
                .build()
                .unwrap();
            dump_model(label, &model, &mut rng, 4);
        }
    }

    for method in [
        ForwardDynamics::MassMatrix,
        ForwardDynamics::ArticulatedBody,
    ] {
        let model = chain(64).unwrap().with_forward_dynamics(method);
        dump_model(&format!("chain64 {method:?}"), &model, &mut rng, 3);
    }
}
