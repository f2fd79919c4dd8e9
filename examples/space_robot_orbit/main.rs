//! The seed's space robot in a circular low Earth orbit: central gravity
//! with gravity-gradient torques (and optionally J2) on the satellite and
//! both arms, the arms following their prescribed motions, for one orbit.
//!
//! ```text
//! cargo run --release --example space_robot_orbit -- [--j2] [--no-gradient] [--out DIR]
//! ```
//!
//! The robot starts at the seed's position r0 (7871 km from the Earth's
//! centre) with the seed's attitude, body rates and arm motions, its
//! satellite moving at the circular speed sqrt(μ/|r0|) in the plane of r0
//! and the seed's velocity ([`Scenario::orbit`]). It integrates one Kepler
//! period plus 1 % (so that the crossing that ends the revolution is seen)
//! with the seed's tolerances (RelTol 1e-8, AbsTol 1e-10) unless told
//! otherwise. A second run with the gravity-gradient torque toggled gives
//! the attitude comparison, and two 300 s runs give the largest drive
//! torques of the seed scenario (no gravity) and of the orbit.
//!
//! Output in `DIR` (default `space_robot_orbit_out/`):
//! * `trajectory.csv`: `t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,theta_y,theta_z,
//!   tau_y,tau_z,ke,pe,work,energy_error,hx,hy,hz,com_x,com_y,com_z` (satellite
//!   centre of mass and velocity, inertial components; body-to-inertial
//!   quaternion; body angular velocity in body components; arm angles and
//!   drive torques; kinetic and potential energy, the drives' work and
//!   `T + V − W − E(0)`; angular momentum about the Earth's centre; system
//!   centre of mass; SI units, radians, 17 significant digits);
//! * `summary.json`: the options, `energy_drift_max_rel` (of `T + V − W`,
//!   relative to |E(0)|), `h_about_center_drift_max_rel` (of the angular
//!   momentum about the Earth's centre relative to |H(0)|: the vector, or
//!   with `--j2` its polar component, the part J2 conserves),
//!   `orbit_period_s` (the first crossing of the system's centre of mass
//!   through the initial orbital plane's reference direction r0), the
//!   Kepler and vis-viva periods, the drive torques, integrator statistics;
//! * `orbit.png`, `attitude.png`, `drive_torques.png`, `conservation.png`
//!   (unless `--no-plots`).

mod plots;
mod sim;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use kane::gravity::{CentralGravity, EARTH_MU, GravityGradient, J2};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use serde_json::json;

use sim::{Row, Run, RunOptions};

/// Command line options.
#[derive(Debug, Parser)]
#[command(
    name = "space_robot_orbit",
    about = "The seed's space robot in a circular Earth orbit: central gravity, gravity-gradient torques, optional J2"
)]
struct Cli {
    /// Add the Earth's J2 zonal term (J2 = 1.08262668e-3, R = 6378137 m, pole along inertial z).
    #[arg(long)]
    j2: bool,
    /// Drop the gravity-gradient torques (point-mass attraction only).
    #[arg(long)]
    no_gradient: bool,
    /// Output directory.
    #[arg(long, default_value = "space_robot_orbit_out")]
    out: PathBuf,
    /// Relative tolerance of RK45.
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Absolute tolerance of RK45.
    #[arg(long, default_value_t = 1e-10)]
    atol: f64,
    /// Spacing of the output rows, s.
    #[arg(long, default_value_t = 1.0)]
    output_dt: f64,
    /// Number of orbits to simulate.
    #[arg(long, default_value_t = 1.0)]
    orbits: f64,
    /// Write the CSV and JSON only (and skip the comparison run).
    #[arg(long)]
    no_plots: bool,
}

/// Refuse runs with more output rows than this.
const MAX_ROWS: f64 = 1e7;

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(message) = validate(&cli) {
        eprintln!("space_robot_orbit: {message}");
        return ExitCode::from(2);
    }
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("space_robot_orbit: {message}");
            ExitCode::from(1)
        }
    }
}

fn validate(cli: &Cli) -> Result<(), String> {
    for (name, v) in [
        ("--rtol", cli.rtol),
        ("--atol", cli.atol),
        ("--output-dt", cli.output_dt),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} must be finite and positive, got {v}"));
        }
    }
    if !(cli.orbits.is_finite() && cli.orbits > 0.0 && cli.orbits <= 1000.0) {
        return Err(format!("--orbits must be in (0, 1000], got {}", cli.orbits));
    }
    let rows = cli.orbits * 7000.0 / cli.output_dt;
    if rows > MAX_ROWS {
        return Err(format!(
            "--output-dt {} would write about {rows:.0} rows (at most {MAX_ROWS:.0})",
            cli.output_dt
        ));
    }
    Ok(())
}

/// The gravity field the options ask for, and the same with the gradient toggled.
fn gravity(cli: &Cli, gradient: GravityGradient) -> Result<CentralGravity, String> {
    let g = CentralGravity::earth().with_gradient(gradient);
    if cli.j2 {
        Ok(g.with_j2(J2::earth()))
    } else {
        Ok(g)
    }
}

fn robot_in(gravity: CentralGravity) -> Result<SpaceRobot, String> {
    SpaceRobot::with_force_elements(&SpaceRobotParams::default(), |b, _| {
        b.add_force(gravity);
        Ok(())
    })
    .map_err(|e| e.to_string())
}

fn run(cli: &Cli) -> Result<(), String> {
    let started = Instant::now();
    let gradient = if cli.no_gradient {
        GravityGradient::Off
    } else {
        GravityGradient::SecondOrder
    };
    let other = if cli.no_gradient {
        GravityGradient::SecondOrder
    } else {
        GravityGradient::Off
    };
    let field = gravity(cli, gradient)?;
    let scenario = Scenario::orbit(EARTH_MU).map_err(|e| e.to_string())?;
    let kepler = scenario.t_end;
    let options = RunOptions {
        rtol: cli.rtol,
        atol: cli.atol,
        t_end: (cli.orbits + 0.01) * kepler,
        output_dt: cli.output_dt,
    };
    let robot = robot_in(field)?;
    let main = sim::simulate(&robot, &scenario, Some(&field), &options)
        .map_err(|e| format!("simulation failed: {e}"))?;
    let comparison = if cli.no_plots {
        None
    } else {
        let g = gravity(cli, other)?;
        Some(
            sim::simulate(&robot_in(g)?, &scenario, Some(&g), &options)
                .map_err(|e| format!("comparison run failed: {e}"))?,
        )
    };
    // The seed's 300 s: drive torques without gravity (the seed scenario)
    // and in orbit, on a 0.01 s grid.
    let fine = RunOptions {
        t_end: 300.0,
        output_dt: 0.01,
        ..options
    };
    let seed_robot = SpaceRobot::new(&SpaceRobotParams::default()).map_err(|e| e.to_string())?;
    let seed = sim::simulate(&seed_robot, &Scenario::seed(), None, &fine)
        .map_err(|e| format!("seed run failed: {e}"))?;
    let orbit_300 = sim::simulate(&robot, &scenario, Some(&field), &fine)
        .map_err(|e| format!("300 s orbit run failed: {e}"))?;

    std::fs::create_dir_all(&cli.out)
        .map_err(|e| format!("cannot create '{}': {e}", cli.out.display()))?;
    write_csv(&cli.out.join("trajectory.csv"), &main.rows)?;
    let summary = summary(
        cli,
        &scenario,
        &main,
        comparison.as_ref(),
        &seed,
        &orbit_300,
        started.elapsed().as_secs_f64(),
    );
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(cli.out.join("summary.json"), &text)
        .map_err(|e| format!("cannot write summary.json: {e}"))?;
    if let Some(comparison) = &comparison {
        plots::write_all(
            &cli.out,
            &main,
            comparison,
            &orbit_300.rows,
            gradient == GravityGradient::SecondOrder,
        )?;
    }
    println!("{text}");
    Ok(())
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), String> {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create '{}': {e}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    let err = |e: std::io::Error| format!("cannot write '{}': {e}", path.display());
    writeln!(
        w,
        "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,theta_y,theta_z,tau_y,tau_z,ke,pe,work,energy_error,hx,hy,hz,com_x,com_y,com_z"
    )
    .map_err(err)?;
    let e0 = rows
        .first()
        .map_or(0.0, |r| r.kinetic + r.potential - r.work);
    for r in rows {
        let q = r.attitude.quaternion();
        let values = [
            r.t,
            r.position.x,
            r.position.y,
            r.position.z,
            r.velocity.x,
            r.velocity.y,
            r.velocity.z,
            q.w,
            q.i,
            q.j,
            q.k,
            r.omega.x,
            r.omega.y,
            r.omega.z,
            r.theta[0],
            r.theta[1],
            r.torque[0],
            r.torque[1],
            r.kinetic,
            r.potential,
            r.work,
            r.kinetic + r.potential - r.work - e0,
            r.h_center.x,
            r.h_center.y,
            r.h_center.z,
            r.com.x,
            r.com.y,
            r.com.z,
        ];
        let line: Vec<String> = values.iter().map(|v| format!("{v:.16e}")).collect();
        writeln!(w, "{}", line.join(",")).map_err(err)?;
    }
    w.flush().map_err(err)
}

/// Rotation angle between two attitudes, rad.
pub fn attitude_angle(a: &nalgebra::UnitQuaternion<f64>, b: &nalgebra::UnitQuaternion<f64>) -> f64 {
    a.angle_to(b)
}

fn summary(
    cli: &Cli,
    scenario: &Scenario,
    main: &Run,
    comparison: Option<&Run>,
    seed: &Run,
    orbit_300: &Run,
    seconds: f64,
) -> serde_json::Value {
    let (e_rel, e_abs) = sim::energy_drift(&main.rows);
    let (h_vec, h_polar) = sim::h_drift(&main.rows);
    let kepler = scenario.t_end;
    let mut previous = 0.0;
    let periods: Vec<f64> = main
        .crossings
        .iter()
        .map(|&t| {
            let p = t - previous;
            previous = t;
            p
        })
        .collect();
    let period = periods.first().copied();
    // Vis-viva: the period of the Kepler orbit through the system centre of
    // mass's initial state (the satellite's is the circular one).
    let vis_viva = main.rows.first().map(|r| {
        let (rc, vc) = (r.com.norm(), r.com_velocity.norm());
        let a = 1.0 / (2.0 / rc - vc * vc / EARTH_MU);
        2.0 * std::f64::consts::PI * (a * a * a / EARTH_MU).sqrt()
    });
    let max = sim::max_torques(&main.rows);
    let seed_max = sim::max_torques(&seed.rows);
    let orbit_max = sim::max_torques(&orbit_300.rows);
    let attitude = comparison.map(|c| {
        let angles: Vec<f64> = main
            .rows
            .iter()
            .zip(&c.rows)
            .map(|(a, b)| attitude_angle(&a.attitude, &b.attitude).to_degrees())
            .collect();
        json!({
            "max_deg": angles.iter().copied().fold(0.0, f64::max),
            "final_deg": angles.last().copied(),
        })
    });
    json!({
        "scenario": {
            "mu_m3_s2": EARTH_MU,
            "r0_m": [scenario.initial_position.x, scenario.initial_position.y, scenario.initial_position.z],
            "v0_m_s": [scenario.initial_velocity.x, scenario.initial_velocity.y, scenario.initial_velocity.z],
            "gravity_gradient": !cli.no_gradient,
            "j2": cli.j2,
            "t_end_s": main.rows.last().map(|r| r.t),
        },
        "rtol": cli.rtol,
        "atol": cli.atol,
        "output_dt_s": cli.output_dt,
        "steps": { "accepted": main.stats.accepted_steps, "rejected": main.stats.rejected_steps, "rhs_evaluations": main.stats.rhs_evaluations },
        "energy_drift_max_rel": e_rel,
        "energy_drift_max_abs_j": e_abs,
        "energy_definition": "T + V - W (W: work of the arm drives), relative to |E(0)|",
        "h_about_center_drift_max_rel": if cli.j2 { h_polar } else { h_vec },
        "h_conserved": if cli.j2 { "polar (z) component" } else { "vector" },
        "h_vector_drift_max_rel": h_vec,
        "h_polar_drift_max_rel": h_polar,
        "orbit_period_s": period,
        "orbit_periods_s": periods,
        "kepler_period_s": kepler,
        "orbit_period_rel_diff_vs_kepler": period.map(|p| (p - kepler) / kepler),
        "vis_viva_period_s": vis_viva,
        "max_drive_torque_nm": { "yellow": max[0], "green": max[1] },
        "max_drive_torque_first_300s_nm": {
            "seed_no_gravity": { "yellow": seed_max[0], "green": seed_max[1] },
            "orbit": { "yellow": orbit_max[0], "green": orbit_max[1] },
        },
        "attitude_difference_gradient_vs_none": attitude,
        "wall_time_s": seconds,
    })
}
