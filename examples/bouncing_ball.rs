//! A ball dropped on the ground with Hunt–Crossley contact: each bounce's
//! restitution is the model's law `e(c v_in)` (see
//! `kane::contact::HuntCrossley`), and the apex heights fall by `e²` per
//! bounce.
//!
//! ```text
//! cargo run --release --example bouncing_ball [-- --out DIR] [--no-gif]
//! ```
//!
//! Writes `summary.json` (per bounce: impact and rebound speeds, the
//! measured and the law's restitution, the apex height and the height the
//! law predicts from the one before) and the motion with its contact points
//! and force arrows as `viewer.html`, `animation.gif` and `contact.png`
//! (the frame of the largest contact force) into `DIR` (default:
//! `kane_bouncing_ball` in the temporary directory).

#[path = "contact_common/mod.rs"]
mod common;

use clap::Parser;
use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
use kane::ode::{Direction, Event};
use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
use nalgebra::Vector3;
use serde::Serialize;

const RADIUS: f64 = 0.1;
const MASS: f64 = 1.0;
const G: f64 = 9.81;
/// Stiffness (N/m^1.5), exponent, dissipation (s/m).
const K: f64 = 1e7;
const N: f64 = 1.5;
const C: f64 = 0.1;
const DROP: f64 = 1.0;

#[derive(Serialize)]
struct Bounce {
    impact_speed: f64,
    rebound_speed: f64,
    restitution: f64,
    restitution_law: f64,
    apex_after: f64,
    apex_predicted: f64,
}

#[derive(Serialize)]
struct Summary {
    radius: f64,
    mass: f64,
    stiffness: f64,
    exponent: f64,
    dissipation: f64,
    drop_height: f64,
    integrator: &'static str,
    bounces: Vec<Bounce>,
    max_restitution_error: f64,
}

/// The law's restitution: `z_out ∈ (−1, 0)` with
/// `z − ln(1 + z) = z_in − ln(1 + z_in)`, `z_in = c v_in`, `e = −z_out/z_in`.
fn restitution_law(c: f64, v_in: f64) -> f64 {
    let z_in = c * v_in;
    let target = z_in - z_in.ln_1p();
    let (mut lo, mut hi) = (-1.0 + f64::EPSILON, 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid - mid.ln_1p() > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    -0.5 * (lo + hi) / z_in
}

fn main() {
    if let Err(e) = run() {
        eprintln!("bouncing_ball: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args = common::Args::parse();
    let out = args.out_dir("bouncing_ball")?;
    let mut b = ModelBuilder::new();
    common::add_floor(&mut b, 0.0, 0.6, 0.6)?;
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
        HuntCrossley::new(K, N, C)?,
        RegularizedCoulomb::new(0.5, 1e-3)?,
    )?;
    b.add_force(contact.clone());
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = b.build()?;
    let y0 = [
        0.0,
        0.0,
        RADIUS + DROP,
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    let events = vec![
        Event::new(|_, y: &[f64]| y[2] - RADIUS).direction(Direction::Falling),
        Event::new(|_, y: &[f64]| y[2] - RADIUS).direction(Direction::Rising),
        Event::new(|_, y: &[f64]| y[9]).direction(Direction::Falling),
    ];
    // h_max well under the contact time (≈ 3 ms here) so that no step
    // jumps over a contact; output every millisecond so that the recording
    // (and the viewer) holds frames in contact.
    let solution = common::simulate(&model, &y0, 3.0, 1e-3, 2e-4, events)?;
    let pick = |i: usize, f: fn(&[f64]) -> f64| -> Vec<f64> {
        solution
            .events
            .iter()
            .filter(|e| e.index == i)
            .map(|e| f(&e.y))
            .collect()
    };
    let touch = pick(0, |y| -y[9]);
    let leave = pick(1, |y| y[9]);
    let apex = pick(2, |y| y[2] - RADIUS);
    let mut bounces = Vec::new();
    let mut h = DROP;
    let mut max_err = 0.0f64;
    for i in 0..touch.len().min(leave.len()).min(apex.len()) {
        let e = leave[i] / touch[i];
        let law = restitution_law(C, touch[i]);
        max_err = max_err.max((e - law).abs());
        println!(
            "bounce {}: impact {:.4} m/s, rebound {:.4} m/s, e = {e:.6} (law {law:.6}), apex {:.5} m (e² h = {:.5} m)",
            i + 1,
            touch[i],
            leave[i],
            apex[i],
            law * law * h
        );
        bounces.push(Bounce {
            impact_speed: touch[i],
            rebound_speed: leave[i],
            restitution: e,
            restitution_law: law,
            apex_after: apex[i],
            apex_predicted: law * law * h,
        });
        h = apex[i];
    }
    let summary = Summary {
        radius: RADIUS,
        mass: MASS,
        stiffness: K,
        exponent: N,
        dissipation: C,
        drop_height: DROP,
        integrator: "Dopri5, rtol 1e-9, atol 1e-11, h_max 2e-4 s",
        bounces,
        max_restitution_error: max_err,
    };
    common::write_outputs(
        &args,
        &out,
        &model,
        &kane::visual::VisualModel::from_model(&model),
        &solution,
        &contact,
        ball,
        1.0,
        &summary,
    )
}
