//! A box launched along the ground at v0 slides to rest under regularized
//! Coulomb friction: it stops after `v0²/(2 μ g)` at `t = v0/(μ g)`, within
//! the regularization's errors (see `kane::contact::RegularizedCoulomb`).
//!
//! ```text
//! cargo run --release --example box_sliding [-- --out DIR] [--no-gif]
//! ```
//!
//! Writes `summary.json` (the distance and the time to slow to `v_s`, with
//! Coulomb's and the regularized law's closed forms, and the sum of the
//! normal forces at rest against m g) and the motion with its contact
//! points and force arrows as `viewer.html`, `animation.gif` and
//! `contact.png` (the frame of the largest contact force) into `DIR`
//! (default: `kane_box_sliding` in the temporary directory).

#[path = "contact_common/mod.rs"]
mod common;

use clap::Parser;
use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
use kane::ode::{Direction, Event};
use kane::{Body, Joint, ModelBuilder, MultibodySystem, Parent, UniformGravity};
use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

const G: f64 = 9.81;
const MASS: f64 = 2.0;
const MU: f64 = 0.4;
const VS: f64 = 1e-3;
const V0: f64 = 1.5;
/// Linear corner springs, N/m, and the dissipation that damps the box's
/// rocking on its corners (s/m).
const K: f64 = 1e6;
const C: f64 = 200.0;

#[derive(Serialize)]
struct Summary {
    mass: f64,
    friction: f64,
    transition_speed: f64,
    initial_speed: f64,
    distance: f64,
    distance_coulomb: f64,
    distance_regularized: f64,
    time_to_transition_speed: f64,
    time_coulomb: f64,
    normal_force_sum_at_rest: f64,
    weight: f64,
    contacts_at_rest: usize,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("box_sliding: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args = common::Args::parse();
    let out = args.out_dir("box_sliding")?;
    let half = Vector3::new(0.1, 0.075, 0.05);
    let mut b = ModelBuilder::new();
    common::add_floor(&mut b, 0.2, 0.8, 0.4)?;
    let body = b.add_body(
        Body::cuboid("box", MASS, 2.0 * half)?,
        Parent::Ground,
        Joint::free("float"),
    )?;
    let contact = CompliantContact::new(
        vec![
            ContactGeometry::ground_plane("ground", 0.0)?,
            ContactGeometry::cuboid("box", body.into(), Isometry3::identity(), half)?,
        ],
        HuntCrossley::new(K, 1.0, C)?,
        RegularizedCoulomb::new(MU, VS)?,
    )?;
    b.add_force(contact.clone());
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = b.build()?;
    // On its four bottom corners at their static compression m g/(4 k).
    let z0 = half.z - MASS * G / (4.0 * K);
    let y0 = [
        0.0, 0.0, z0, 1.0, 0.0, 0.0, 0.0, V0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let events = vec![Event::new(|_, y: &[f64]| y[7] - VS).direction(Direction::Falling)];
    let solution = common::simulate(&model, &y0, 0.6, 0.005, 1e-3, events)?;
    let distance = solution.y_final[0];
    let t_s = solution.events.first().map_or(f64::NAN, |e| e.t);
    let mut system = MultibodySystem::new(&model);
    let kin = system.kinematics(solution.t_final, &solution.y_final)?;
    let at_rest = contact.contacts(&kin)?;
    let normal_sum: f64 = at_rest.iter().map(|r| r.normal_force).sum();
    let summary = Summary {
        mass: MASS,
        friction: MU,
        transition_speed: VS,
        initial_speed: V0,
        distance,
        distance_coulomb: V0 * V0 / (2.0 * MU * G),
        distance_regularized: (V0 * (V0 * V0 + VS * VS).sqrt() + VS * VS * (V0 / VS).asinh())
            / (2.0 * MU * G),
        time_to_transition_speed: t_s,
        time_coulomb: V0 / (MU * G),
        normal_force_sum_at_rest: normal_sum,
        weight: MASS * G,
        contacts_at_rest: at_rest.len(),
    };
    println!(
        "distance {distance:.7} m (Coulomb {:.7} m), slowed to v_s at {t_s:.6} s (Coulomb stop {:.6} s); at rest Σ f_n = {normal_sum:.9} N, m g = {:.9} N",
        summary.distance_coulomb,
        summary.time_coulomb,
        MASS * G
    );
    common::write_outputs(
        &args,
        &out,
        &model,
        &kane::visual::VisualModel::from_model(&model),
        &solution,
        &contact,
        body,
        0.5,
        &summary,
    )
}
