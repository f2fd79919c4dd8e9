//! Reference values for the Python package's bit-for-bit tests
//! (python/tests/test_rust_bits.py): du/dt and the mass matrix computed by
//! the Rust crate itself, at deterministic states, on the models the Python
//! package builds (URDF robots, a `ModelBuilder` model, the space robot),
//! with joint forces `tau` added as the last force element, as the binding
//! does. Every float is written as the hex of its bits.
//!
//! Run: `cargo run --release --example python_reference > python/tests/data/rust_reference.json`

use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::motion::Sinusoid;
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{
    Body, BodyLoad, EvalError, ForceAccumulator, ForceElement, Joint, Kinematics, Model,
    ModelBuilder, Parent, SpringDamper, UniformGravity, Workspace,
};
use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::{Value, json};

/// Constant generalized forces, one per speed (the binding's `tau`).
#[derive(Debug)]
struct Tau(Vec<f64>);

impl ForceElement for Tau {
    fn accumulate(
        &self,
        _: &Kinematics<'_>,
        f: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        for (r, &v) in self.0.iter().enumerate() {
            f.add_generalized_force(r, v)?;
        }
        Ok(())
    }
}

fn hex(x: f64) -> Value {
    Value::String(format!("{:016x}", x.to_bits()))
}

fn hexes(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| hex(x)).collect())
}

/// A deterministic state k of a model: joint values in ±0.9, speeds in
/// ±0.7, joint forces in ±2; quaternions of free joints normalized.
fn state(model: &Model, k: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let kf = k as f64;
    let mut q: Vec<f64> = (0..model.nq())
        .map(|i| 0.9 * (1.7 * i as f64 + 0.61 * kf + 0.3).sin())
        .collect();
    for id in model.body_ids() {
        let j = model.joint(id).unwrap();
        if matches!(j.kind(), kane::JointKind::Free) && !j.is_prescribed() {
            let r = model.q_range(id).unwrap();
            q[r.start + 3] = 0.8 + 0.1 * kf;
        }
    }
    model.normalize_quaternions(&mut q).unwrap();
    let u = (0..model.nu())
        .map(|i| 0.7 * (0.9 * i as f64 + 1.3 * kf).cos())
        .collect();
    let tau = (0..model.nu())
        .map(|i| 2.0 * (0.4 * i as f64 + 0.77 * kf + 0.1).sin())
        .collect();
    (q, u, tau)
}

/// du/dt and M of `build(tau)` at states 0..n, at time `t(k)`.
fn cases(base: &dyn Fn(&[f64]) -> Model, n: usize, t: impl Fn(usize) -> f64) -> Vec<Value> {
    let probe = base(&[]);
    (0..n)
        .map(|k| {
            let (q, u, tau) = state(&probe, k);
            let model = base(&tau);
            let mut ws = Workspace::new(&model);
            let mut udot = vec![0.0; model.nu()];
            let tk = t(k);
            model.udot(&mut ws, tk, &q, &u, &mut udot).unwrap();
            let m = model.mass_matrix(&mut ws, tk, &q).unwrap();
            let nu = model.nu();
            let mm: Vec<f64> = (0..nu * nu).map(|i| m[(i / nu, i % nu)]).collect();
            json!({"t": hex(tk), "q": hexes(&q), "u": hexes(&u), "tau": hexes(&tau),
                   "udot": hexes(&udot), "mass_matrix": hexes(&mm)})
        })
        .collect()
}

fn urdf_model(path: &str, base: Base, g: [f64; 3], tau: &[f64]) -> Model {
    let opts = UrdfOptions::default()
        .with_base(base)
        .with_joint_dynamics(JointDynamics::Ignore)
        .with_mimic(MimicJoints::Independent);
    let robot = urdf::load_file(path, &opts).unwrap();
    let mut b = robot.into_builder().unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(g[0], g[1], g[2]),
    });
    if !tau.is_empty() {
        b.add_force(Tau(tau.to_vec()));
    }
    b.build().unwrap()
}

/// The builder model of python/tests/test_rust_bits.py, call for call.
fn builder_model(tau: &[f64]) -> Model {
    let mut b = ModelBuilder::new();
    let inertia1 = Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.0, 0.0, 0.0, 0.04);
    let l1 = b
        .add_body(
            Body::new("link1", 1.5, Vector3::new(0.1, 0.0, -0.2), inertia1).unwrap(),
            Parent::Ground,
            Joint::revolute("hinge1", Vector3::new(0.0, 1.0, 0.0)),
        )
        .unwrap();
    let inertia2 = Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.005));
    let place2 = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, -0.5),
        UnitQuaternion::from_quaternion(Quaternion::new(1.0, 0.0, 0.0, 0.0)),
    );
    let l2 = b
        .add_body(
            Body::new("link2", 0.8, Vector3::new(0.0, 0.0, -0.3), inertia2).unwrap(),
            l1,
            Joint::revolute("hinge2", Vector3::new(1.0, 0.0, 0.0)).with_parent_placement(place2),
        )
        .unwrap();
    let place3 = Isometry3::from_parts(
        Translation3::new(0.1, 0.0, 0.0),
        UnitQuaternion::from_quaternion(Quaternion::new(0.2f64.cos(), 0.0, 0.2f64.sin(), 0.0)),
    );
    let motion = Sinusoid {
        amplitude: 0.1,
        angular_frequency: 2.0,
        phase: 0.3,
        offset: 0.05,
    };
    b.add_body(
        Body::new("slider", 0.3, Vector3::zeros(), Matrix3::zeros()).unwrap(),
        l2,
        Joint::prismatic("slide", Vector3::new(0.0, 0.0, 1.0))
            .with_parent_placement(place3)
            .prescribed(motion),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: l2,
        stiffness: 3.0,
        damping: 0.2,
        rest: 0.1,
    });
    b.add_force(BodyLoad::constant(
        l1,
        Vector3::new(0.1, 0.0, 0.0),
        Vector3::new(1.0, 0.0, 0.5),
        Vector3::new(0.0, 0.2, 0.0),
    ));
    if !tau.is_empty() {
        b.add_force(Tau(tau.to_vec()));
    }
    b.build().unwrap()
}

fn space_robot_model(tau: &[f64]) -> Model {
    let tau = tau.to_vec();
    let r = SpaceRobot::with_force_elements(&SpaceRobotParams::default(), |b, _| {
        if !tau.is_empty() {
            b.add_force(Tau(tau));
        }
        Ok(())
    })
    .unwrap();
    r.model().clone()
}

fn main() {
    let g = [0.0, 0.0, -9.81];
    let robots = [
        (
            "panda_fixed",
            "tests/data/urdf/panda/panda.urdf",
            Base::Fixed,
        ),
        (
            "panda_floating",
            "tests/data/urdf/panda/panda.urdf",
            Base::Floating,
        ),
        ("ur5_fixed", "tests/data/urdf/ur5/ur5.urdf", Base::Fixed),
        (
            "anymal_c_floating",
            "tests/data/urdf/anymal_c/anymal.urdf",
            Base::Floating,
        ),
    ];
    let mut out = serde_json::Map::new();
    for (name, path, base) in robots {
        let build = |tau: &[f64]| urdf_model(path, base, g, tau);
        let base_name = if base == Base::Fixed {
            "fixed"
        } else {
            "floating"
        };
        out.insert(
            name.into(),
            json!({"urdf": path, "base": base_name, "gravity": g,
                   "joint_dynamics": "ignore", "mimic": "independent",
                   "states": cases(&build, 3, |_| 0.0)}),
        );
    }
    out.insert(
        "builder".into(),
        json!({"states": cases(&builder_model, 3, |k| 0.25 + 0.5 * k as f64)}),
    );
    // The space robot at its seed state and two others, at t = 1.3 s etc.
    let sr = |tau: &[f64]| space_robot_model(tau);
    let mut states = cases(&sr, 3, |k| 1.3 + k as f64);
    let seed = Scenario::seed();
    {
        let (q, u) = (seed.initial_q(), seed.initial_u());
        let model = sr(&[]);
        let mut ws = Workspace::new(&model);
        let mut udot = vec![0.0; model.nu()];
        model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
        let m = model.mass_matrix(&mut ws, 0.0, &q).unwrap();
        let nu = model.nu();
        let mm: Vec<f64> = (0..nu * nu).map(|i| m[(i / nu, i % nu)]).collect();
        states.push(
            json!({"t": hex(0.0), "q": hexes(&q), "u": hexes(&u), "tau": Value::Null,
                           "udot": hexes(&udot), "mass_matrix": hexes(&mm)}),
        );
    }
    out.insert("space_robot".into(), json!({"states": states}));
    println!(
        "{}",
        serde_json::to_string_pretty(&Value::Object(out)).unwrap()
    );
}
