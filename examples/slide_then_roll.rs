//! A uniform ball launched sliding without spin: friction slows it and
//! spins it up until it rolls, at `5/7 v0` from `t = 2 v0/(7 μ g)` on.
//!
//! ```text
//! cargo run --release --example slide_then_roll [-- --out DIR] [--no-gif]
//! ```
//!
//! Writes `summary.json` (the rolling speed and the time rolling starts,
//! with the closed forms) and the motion with its contact points and force
//! arrows as `viewer.html`, `animation.gif` and `contact.png` (the frame of
//! the largest contact force) into `DIR` (default: `kane_slide_then_roll`
//! in the temporary directory).

#[path = "contact_common/mod.rs"]
mod common;

use clap::Parser;
use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
use kane::ode::{Direction, Event};
use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
use nalgebra::Vector3;
use serde::Serialize;

const G: f64 = 9.81;
const RADIUS: f64 = 0.1;
const MASS: f64 = 1.0;
const MU: f64 = 0.2;
const VS: f64 = 1e-3;
const V0: f64 = 2.0;
const K: f64 = 1e7;
const N: f64 = 1.5;

#[derive(Serialize)]
struct Summary {
    radius: f64,
    friction: f64,
    transition_speed: f64,
    initial_speed: f64,
    rolling_speed: f64,
    rolling_speed_closed_form: f64,
    rolling_starts: f64,
    rolling_starts_closed_form: f64,
    static_penetration: f64,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("slide_then_roll: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args = common::Args::parse();
    let out = args.out_dir("slide_then_roll")?;
    let mut b = ModelBuilder::new();
    common::add_floor(&mut b, 0.8, 2.0, 0.4)?;
    let ball = b.add_body(
        Body::sphere("ball", MASS, RADIUS)?,
        Parent::Ground,
        Joint::free("float"),
    )?;
    let contact = CompliantContact::new(
        vec![
            ContactGeometry::ground_plane("ground", 0.0)?,
            ContactGeometry::sphere("ball", ball.into(), Vector3::zeros(), RADIUS)?,
        ],
        HuntCrossley::new(K, N, 0.1)?,
        RegularizedCoulomb::new(MU, VS)?,
    )?;
    b.add_force(contact.clone());
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = b.build()?;
    let depth = (MASS * G / K).powf(1.0 / N);
    let rho = RADIUS - 0.5 * depth;
    let y0 = [
        0.0,
        0.0,
        RADIUS - depth,
        1.0,
        0.0,
        0.0,
        0.0,
        V0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    // Slip of the contact point (ω in body components: about y only here).
    let events =
        vec![Event::new(move |_, y: &[f64]| y[7] - y[11] * rho - VS).direction(Direction::Falling)];
    let solution = common::simulate(&model, &y0, 0.6, 0.005, 1e-3, events)?;
    let summary = Summary {
        radius: RADIUS,
        friction: MU,
        transition_speed: VS,
        initial_speed: V0,
        rolling_speed: solution.y_final[7],
        rolling_speed_closed_form: 5.0 / 7.0 * V0,
        rolling_starts: solution.events.first().map_or(f64::NAN, |e| e.t),
        rolling_starts_closed_form: 2.0 * V0 / (7.0 * MU * G),
        static_penetration: depth,
    };
    println!(
        "rolls at {:.6} m/s (5/7 v0 = {:.6}) from t = {:.6} s (2 v0/(7 μ g) = {:.6} s)",
        summary.rolling_speed,
        summary.rolling_speed_closed_form,
        summary.rolling_starts,
        summary.rolling_starts_closed_form
    );
    common::write_outputs(
        &args,
        &out,
        &model,
        &kane::visual::VisualModel::from_model(&model),
        &solution,
        &contact,
        ball,
        0.5,
        &summary,
    )
}
