//! Criterion benchmark of compliant contact: n spheres (free bodies) resting
//! on a ground plane in a square grid, 2.5 radii apart (so the broad phase
//! pairs each sphere with the plane only), n = 100 and 400. Measured: the
//! contact evaluation alone (`CompliantContact::evaluate`: placing the
//! geometries, sweep and prune, narrow phase, forces and reports) and the
//! whole du/dt with the contact element; the cost per contact is the time
//! over n. O(n): the per-contact figure stays put from 100 to 400.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity, Workspace};
use nalgebra::Vector3;

const RADIUS: f64 = 0.1;

fn spheres_on_plane(n: usize) -> (Model, CompliantContact, Vec<f64>, Vec<f64>) {
    let mut b = ModelBuilder::new();
    let mut geometries = vec![ContactGeometry::ground_plane("ground", 0.0).unwrap()];
    for i in 0..n {
        let id = b
            .add_body(
                Body::sphere(format!("ball{i}"), 1.0, RADIUS).unwrap(),
                Parent::Ground,
                Joint::free(format!("float{i}")),
            )
            .unwrap();
        geometries.push(
            ContactGeometry::sphere(format!("ball{i}"), id.into(), Vector3::zeros(), RADIUS)
                .unwrap(),
        );
    }
    let contact = CompliantContact::new(
        geometries,
        HuntCrossley::new(1e6, 1.5, 0.2).unwrap(),
        RegularizedCoulomb::new(0.5, 1e-3).unwrap(),
    )
    .unwrap();
    b.add_force(contact.clone());
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = b.build().unwrap();
    let side = (n as f64).sqrt().ceil() as usize;
    let mut q = Vec::with_capacity(7 * n);
    let mut u = Vec::with_capacity(6 * n);
    for i in 0..n {
        let (x, y) = ((i % side) as f64, (i / side) as f64);
        q.extend_from_slice(&[
            2.5 * RADIUS * x,
            2.5 * RADIUS * y,
            RADIUS - 1e-3,
            1.0,
            0.0,
            0.0,
            0.0,
        ]);
        u.extend_from_slice(&[0.1, -0.05, -0.01, 0.3, 0.2, 0.1]);
    }
    (model, contact, q, u)
}

fn contact(c: &mut Criterion) {
    for n in [100, 400] {
        let (model, contact, q, u) = spheres_on_plane(n);
        let mut ws = Workspace::new(&model);
        {
            let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
            assert_eq!(contact.evaluate(&kin).unwrap(), n);
        }
        c.bench_function(&format!("contact/evaluate_{n}_spheres_on_plane"), |b| {
            let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
            b.iter(|| black_box(contact.evaluate(black_box(&kin)).unwrap()))
        });
        let mut udot = vec![0.0; model.nu()];
        c.bench_function(&format!("contact/udot_{n}_spheres_on_plane"), |b| {
            b.iter(|| {
                model
                    .udot(
                        &mut ws,
                        black_box(0.0),
                        black_box(&q),
                        black_box(&u),
                        &mut udot,
                    )
                    .unwrap();
                black_box(udot[0])
            })
        });
    }
}

criterion_group!(benches, contact);
criterion_main!(benches);
