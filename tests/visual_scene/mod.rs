//! The scene shared by the viewer tests: a box welded to the ground (never
//! moves) and a pendulum (rod and bob) whose hinge angle is prescribed, so
//! the poses are known functions of time and no integration is needed.

// Each test binary uses part of the shared scene.
#![allow(dead_code)]

pub mod contact;

use kane::motion::Sinusoid;
use kane::visual::{Recorder, Recording, Scene, View, VisualModel};
use kane::{Body, BodyId, Joint, Model, ModelBuilder, Parent};
use nalgebra::{Isometry3, Vector3};

/// Length of the pendulum, m.
pub const L: f64 = 1.0;
/// Swing: θ(t) = A sin(Ω t) about E's y axis, from hanging straight down.
pub const A: f64 = 1.2;
pub const OMEGA: f64 = 1.5;
/// Recorded span, s (the swing's period is 2π/Ω ≈ 4.19 s).
pub const T_END: f64 = 4.0;

pub struct Pendulum {
    pub model: Model,
    pub base: BodyId,
    pub rod: BodyId,
    pub bob: BodyId,
}

pub fn pendulum() -> Pendulum {
    let mut b = ModelBuilder::new();
    // The base: a box to one side of the hinge, welded to the ground.
    let base = b
        .add_body(
            Body::cuboid("base", 10.0, Vector3::new(0.6, 0.6, 0.3)).unwrap(),
            Parent::Ground,
            Joint::fixed("weld").with_parent_placement(Isometry3::translation(0.0, -1.2, -0.9)),
        )
        .unwrap();
    // The rod hangs along -z of its frame, hinged at the origin about y.
    let rod = b
        .add_body(
            Body::slender_rod("rod", 1.0, L, Vector3::z())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.0, 0.0, -0.5 * L))
                .unwrap(),
            Parent::Ground,
            Joint::revolute("hinge", Vector3::y()).prescribed(Sinusoid::new(A, OMEGA)),
        )
        .unwrap();
    let bob = b
        .add_body(
            Body::sphere("bob", 2.0, 0.12).unwrap(),
            rod,
            Joint::fixed("bob weld").with_parent_placement(Isometry3::translation(0.0, 0.0, -L)),
        )
        .unwrap();
    Pendulum {
        model: b.build().unwrap(),
        base,
        rod,
        bob,
    }
}

/// The recording at `n + 1` equally spaced times over [0, T_END].
pub fn recording(p: &Pendulum, n: usize) -> Recording {
    let mut r = Recorder::new(&p.model);
    for i in 0..=n {
        r.record(T_END * i as f64 / n as f64, &[], &[]).unwrap();
    }
    r.finish()
}

/// The default scene of the pendulum, recorded at 201 times.
pub fn scene(p: &Pendulum, view: &View) -> Scene {
    Scene::new(&VisualModel::from_model(&p.model), &recording(p, 200), view).unwrap()
}
