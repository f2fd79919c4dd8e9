//! The frame queries and the centroidal quantities allocate nothing once
//! the model, workspace and output matrices exist.
#![cfg(feature = "urdf")]

use kane::Workspace;
use kane::kinematics::{Components, FrameRef};
use kane::urdf::{self, UrdfOptions};
use nalgebra::{DMatrix, Vector3};

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_in;

#[test]
fn frame_queries_and_centroidal_quantities_allocate_nothing() {
    let model = urdf::load_file(
        "tests/data/urdf/anymal_c/anymal.urdf",
        &UrdfOptions::floating_base(),
    )
    .unwrap()
    .build()
    .unwrap();
    let (nu, q) = (model.nu(), model.neutral_q());
    let u: Vec<f64> = (0..nu).map(|i| 0.1 * i as f64 - 0.5).collect();
    let mut ws = Workspace::new(&model);
    let (mut j, mut j_g, mut a_g) = (
        DMatrix::zeros(6, nu),
        DMatrix::zeros(3, nu),
        DMatrix::zeros(6, nu),
    );
    let foot = model.frame_id("LF_FOOT").unwrap();
    let base = model.body_ids().next().unwrap();
    let n = allocations_in(|| {
        let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
        for target in [
            FrameRef::from(foot),
            FrameRef::from(base),
            FrameRef::Point {
                body: base,
                point: Vector3::x(),
            },
        ] {
            for c in [Components::World, Components::Local] {
                kin.frame_jacobian(target, c, &mut j).unwrap();
                std::hint::black_box(kin.frame_pose(target).unwrap());
                std::hint::black_box(kin.frame_velocity(target, c).unwrap());
                std::hint::black_box(kin.frame_bias_acceleration(target, c).unwrap());
                std::hint::black_box(kin.frame_prescribed_velocity(target, c).unwrap());
                std::hint::black_box(kin.frame_prescribed_acceleration(target, c).unwrap());
            }
        }
        std::hint::black_box(
            model
                .centroidal_momentum_matrix(&mut ws, 0.0, &q, &u, &mut a_g)
                .unwrap(),
        );
        std::hint::black_box(
            model
                .center_of_mass_jacobian(&mut ws, 0.0, &q, &u, &mut j_g)
                .unwrap(),
        );
    });
    assert_eq!(n, 0);
}
