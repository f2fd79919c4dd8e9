//! The models and states of the profiling harnesses
//! (`examples/inverse_dynamics_loop.rs`, `examples/udot_derivatives_loop.rs`)
//! and of `benches/inverse_dynamics.rs`: Panda and ANYmal C from
//! tests/data/urdf (fixed or floating base) and the 64-link chain of
//! `floating_tree(1, 64)`, each with gravity g_z. Shared by inclusion:
//!
//! ```ignore
//! #[path = "support/profiling.rs"]
//! mod profiling;
//! ```

use kane::models::floating_tree::{BASE_SIDE, LINK_LENGTH, sample_state};
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Vector3};

/// The model named `name` (panda_fixed, panda_floating, anymal_c_fixed,
/// anymal_c_floating, chain64) with gravity `gz` along z, and its state;
/// `None` for another name.
pub fn model_and_state(name: &str, gz: f64) -> Option<(Model, Vec<f64>, Vec<f64>)> {
    if name == "chain64" {
        let m = chain(gz);
        let (q, u) = sample_state(&m);
        return Some((m, q, u));
    }
    let (file, base) = match name {
        "panda_fixed" => ("panda/panda.urdf", Base::Fixed),
        "panda_floating" => ("panda/panda.urdf", Base::Floating),
        "anymal_c_fixed" => ("anymal_c/anymal.urdf", Base::Fixed),
        "anymal_c_floating" => ("anymal_c/anymal.urdf", Base::Floating),
        _ => return None,
    };
    let m = load(file, base, gz);
    let (q, u) = state(&m);
    Some((m, q, u))
}

fn with_gravity(mut b: ModelBuilder, gz: f64) -> Model {
    if gz != 0.0 {
        b.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, 0.0, gz),
        });
    }
    b.build().expect("the model is valid")
}

/// A URDF robot as the benchmark loads it (Pinocchio's rigid-body model).
fn load(file: &str, base: Base, gz: f64) -> Model {
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    let b = urdf::load_file(path, &options)
        .expect("the URDF loads")
        .into_builder()
        .expect("the URDF builds");
    with_gravity(b, gz)
}

/// The 64-link chain of `floating_tree(1, 64)`, with gravity `gz`.
fn chain(gz: f64) -> Model {
    let mut b = ModelBuilder::new();
    let mut parent = b
        .add_body(
            Body::cuboid("base", 5.0, Vector3::repeat(BASE_SIDE)).expect("valid body"),
            Parent::Ground,
            Joint::free("base"),
        )
        .expect("valid joint");
    let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
    for i in 0..64 {
        let placement = if i == 0 {
            Isometry3::translation(BASE_SIDE / 2.0, 0.0, 0.0)
        } else {
            Isometry3::translation(LINK_LENGTH, 0.0, 0.0)
        };
        let link = Body::solid_cylinder(format!("link0_{i}"), 1.0, 0.02, LINK_LENGTH, Vector3::x())
            .expect("valid body")
            .with_center_of_mass(Vector3::new(LINK_LENGTH / 2.0, 0.0, 0.0))
            .expect("valid centre of mass");
        parent = b
            .add_body(
                link,
                parent,
                Joint::revolute(format!("joint0_{i}"), axes[i % 3])
                    .with_parent_placement(placement),
            )
            .expect("valid joint");
    }
    with_gravity(b, gz)
}

/// The benchmark's state of a URDF robot (benches/inverse_dynamics.rs).
fn state(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = (0..model.nq()).map(|i| ((i as f64) * 0.7).sin()).collect();
    if let Some(root) = model.joint_id(urdf::ROOT_JOINT) {
        let r = model.q_range(root).expect("the root joint has coordinates");
        let quat = [0.5, -0.3, 0.7, 0.4];
        let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..4 {
            q[r.start + 3 + k] = quat[k] / n;
        }
    }
    let u = (0..model.nu())
        .map(|i| ((i as f64) * 1.3 + 0.2).cos())
        .collect();
    (q, u)
}
