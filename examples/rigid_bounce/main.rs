//! Rigid impacts by Kane's generalized impulse equations, in two scenes:
//! a ball bouncing on the ground (restitution e, event-driven until it
//! comes to rest) and a pendulum swinging onto its joint limit (an impact
//! limit with restitution e).
//!
//! ```text
//! cargo run --release --example rigid_bounce -- [--out DIR] [--restitution E]
//! ```
//!
//! Writes `DIR/summary.json` (default `DIR`: `rigid_bounce_out`) with, per
//! scene, every impact's time and normal speeds before and after, and the
//! closed forms they are compared with: the ball's rebound ratio e, its
//! first touchdown at √(2 h / g) with speed √(2 g h), apex heights e^{2k} h
//! from the flight times (h_k = g Δt_k² / 8); the pendulum's impact speed
//! √(2 g / l) and rebound ratio e. Prints the worst deviations.

#[path = "../support/mod.rs"]
mod support;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use kane::contact::{
    ImpactLaw, ImpactOptions, ImpactRun, JointLimit, LimitEnforcement, UnilateralContact,
    install_joint_limits, simulate_with_impacts,
};
use kane::ode::{Rk45, Rk45Options, Tolerances};
use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
use nalgebra::Vector3;
use serde::Serialize;

const G: f64 = 9.81;

#[derive(Parser, Debug)]
#[command(
    name = "rigid_bounce",
    about = "Rigid impacts: a bouncing ball and a pendulum on its limit"
)]
struct Args {
    /// Output directory for summary.json.
    #[arg(long, default_value = "rigid_bounce_out")]
    out: PathBuf,
    /// Coefficient of restitution, in [0, 1].
    #[arg(long, default_value_t = 0.8)]
    restitution: f64,
    /// Drop height of the ball's lowest point, m.
    #[arg(long, default_value_t = 1.0)]
    height: f64,
}

#[derive(Serialize)]
struct Impact {
    t: f64,
    speed_before: f64,
    speed_after: f64,
    kinetic_energy_before: f64,
    kinetic_energy_after: f64,
}

#[derive(Serialize)]
struct Scene {
    impacts: Vec<Impact>,
    termination: String,
    /// max |v⁺ / v⁻ − e| over the impacts.
    rebound_ratio_error: f64,
    /// max relative error of the impact speeds against the closed form.
    impact_speed_error: f64,
    accepted_steps: usize,
}

#[derive(Serialize)]
struct Summary {
    restitution: f64,
    gravity: f64,
    ball: Scene,
    /// max relative error of the apex heights g Δt² / 8 against e^{2k} h.
    ball_apex_error: f64,
    ball_first_touchdown: f64,
    ball_first_touchdown_closed_form: f64,
    pendulum: Scene,
}

fn stepper(dim: usize) -> Result<Rk45, kane::Error> {
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-14.into(),
    };
    Ok(Rk45::new(dim, Rk45Options::with_tol(tol))?)
}

/// The scene's impacts, and the worst rebound and impact-speed errors
/// against `e` and `speed(k)`, the closed-form impact speed of impact k.
fn scene(run: &ImpactRun, e: f64, speed: impl Fn(usize) -> f64) -> Scene {
    let mut scene = Scene {
        impacts: Vec::new(),
        termination: format!("{:?}", run.termination),
        rebound_ratio_error: 0.0,
        impact_speed_error: 0.0,
        accepted_steps: run.stats.accepted_steps,
    };
    for (k, imp) in run.impacts.iter().enumerate() {
        let s = &imp.report.sites[0];
        let (before, after) = (-s.normal_velocity_before, s.normal_velocity_after);
        scene.rebound_ratio_error = scene.rebound_ratio_error.max((after / before - e).abs());
        scene.impact_speed_error = scene
            .impact_speed_error
            .max((before - speed(k)).abs() / speed(k));
        scene.impacts.push(Impact {
            t: imp.t,
            speed_before: before,
            speed_after: after,
            kinetic_energy_before: imp.report.kinetic_energy_before,
            kinetic_energy_after: imp.report.kinetic_energy_after,
        });
    }
    scene
}

fn run(args: &Args) -> Result<Summary, Box<dyn std::error::Error>> {
    let e = args.restitution;
    let law = ImpactLaw::frictionless(e)?;
    let gravity = UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    };

    // The ball: a sphere on a free joint, its centre's contact with z = ρ.
    let radius = 0.1;
    let mut b = ModelBuilder::new();
    let ball = b.add_body(
        Body::sphere("ball", 0.3, radius)?,
        Parent::Ground,
        Joint::free("free"),
    )?;
    b.add_force(gravity);
    let model = b.build()?;
    let contact =
        UnilateralContact::point_on_plane(ball, Vector3::zeros(), Vector3::z(), radius, law)?;
    let h = args.height;
    let mut y0 = vec![0.0; 13];
    y0[2] = h + radius;
    y0[3] = 1.0;
    let options = ImpactOptions::default();
    let run_ball = simulate_with_impacts(
        &model,
        &[contact],
        &[],
        &mut stepper(13)?,
        0.0,
        &y0,
        60.0,
        &options,
    )?;
    let v1 = (2.0 * G * h).sqrt();
    let ball_scene = scene(&run_ball, e, |k| e.powi(k as i32) * v1);
    let mut apex_error: f64 = 0.0;
    for (k, pair) in run_ball.impacts.windows(2).enumerate() {
        let dt = pair[1].t - pair[0].t;
        let expected = e.powi(2 * (k as i32 + 1)) * h;
        apex_error = apex_error.max((G * dt * dt / 8.0 - expected).abs() / expected);
    }

    // The pendulum: a point mass at l on a revolute joint about y, released
    // horizontally onto the limit θ = π/2 (hanging).
    let arm = 0.8;
    let mut b = ModelBuilder::new();
    let bob = Body::point_mass("bob", 1.5)?.with_center_of_mass(Vector3::new(arm, 0.0, 0.0))?;
    let hinge = b.add_body(bob, Parent::Ground, Joint::revolute("hinge", Vector3::y()))?;
    b.add_force(gravity);
    let limit = JointLimit::new(
        hinge,
        "hinge",
        -std::f64::consts::PI,
        std::f64::consts::FRAC_PI_2,
        LimitEnforcement::Impact { restitution: e },
    )?;
    let impact_limits = install_joint_limits(&mut b, &[limit]);
    let model = b.build()?;
    let run_pendulum = simulate_with_impacts(
        &model,
        &[],
        &impact_limits,
        &mut stepper(2)?,
        0.0,
        &[0.0, 0.0],
        20.0,
        &options,
    )?;
    let w1 = (2.0 * G / arm).sqrt();
    let pendulum = scene(&run_pendulum, e, |k| e.powi(k as i32) * w1);

    Ok(Summary {
        restitution: e,
        gravity: G,
        ball_first_touchdown: run_ball.impacts.first().map_or(f64::NAN, |i| i.t),
        ball_first_touchdown_closed_form: (2.0 * h / G).sqrt(),
        ball: ball_scene,
        ball_apex_error: apex_error,
        pendulum,
    })
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = run(&args).and_then(|summary| {
        std::fs::create_dir_all(&args.out)?;
        let path = args.out.join("summary.json");
        support::json::write(&path, &summary)?;
        println!(
            "ball: {} impacts ({}), |v⁺/v⁻ − e| ≤ {:.1e}, impact speeds ≤ {:.1e} rel, apexes ≤ {:.1e} rel",
            summary.ball.impacts.len(),
            summary.ball.termination,
            summary.ball.rebound_ratio_error,
            summary.ball.impact_speed_error,
            summary.ball_apex_error
        );
        println!(
            "pendulum: {} impacts ({}), |ω⁺/ω⁻ − e| ≤ {:.1e}, impact speeds ≤ {:.1e} rel",
            summary.pendulum.impacts.len(),
            summary.pendulum.termination,
            summary.pendulum.rebound_ratio_error,
            summary.pendulum.impact_speed_error
        );
        println!("wrote {}", path.display());
        Ok(())
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rigid_bounce: {e}");
            ExitCode::FAILURE
        }
    }
}
