//! The seed's Table 1 reproduced, beside the corrected physics.
//!
//! The seed document (`/shared/seed/000_ccfc616b02faa0da.txt`) verifies its
//! space robot by the variances of an "angular momentum" (its Table 1:
//! 1.8261e-07, 2.1511e-09, 3.4094e-07). This example runs **the seed's own
//! `spaceRobot` function as printed** ([`seed::SeedSpaceRobot`]: its wrong
//! inertias, equations and state kept, see SPACE_ROBOT.md "Where the seed is
//! wrong") with MATLAB's `ode45` steps ([`kane::ode::Ode45`], `Refine = 4`
//! output, RelTol 1e-8, AbsTol 1e-10, 0 to 300 s) and prints that table: its
//! numbers come back to every printed digit. Beside it, kane's built-in
//! (corrected) space robot on the same scenario: its true angular momentum
//! about the system centre of mass and its drift, and the rotation angle
//! between the two models' satellite attitudes over time (plotted).
//!
//! ```text
//! cargo run --release --example seed_comparison [-- OUTPUT_DIR]
//! ```
//!
//! Writes `OUTPUT_DIR` (default `seed_comparison_out/`): `table1.json` (keys
//! `var_lx`, `var_ly`, `var_lz`, `rows`, `rhs_evals`,
//! `attitude_difference_deg`, and the corrected model's figures) and
//! `attitude_difference.png`.

mod seed;
#[path = "../support/mod.rs"]
mod support;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kane::attitude::{quaternion_from_euler_123, rotation_angle_between};
use kane::models::space_robot::{Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams};
use kane::ode::{Integrator, Ode45, Ode45Options, Output, Tolerances};
use serde::Serialize;
use support::Error;

/// Times at which `table1.json` reports the attitude difference, s.
const REPORT_TIMES: [f64; 5] = [0.5, 1.0, 5.0, 10.0, 300.0];

/// The figures written to `table1.json`.
#[derive(Debug, Serialize)]
struct Table1 {
    /// Sample variance (N − 1) of the seed's "L_x", (kg m²/s)².
    var_lx: f64,
    /// Sample variance of the seed's "L_y".
    var_ly: f64,
    /// Sample variance of the seed's "L_z".
    var_lz: f64,
    /// Output rows of the seed model's `ode45` run (Refine = 4).
    rows: usize,
    /// Right-hand side evaluations of that run.
    rhs_evals: usize,
    /// Accepted steps of that run.
    accepted_steps: usize,
    /// Rejected steps of that run.
    rejected_steps: usize,
    /// Rotation angle between the seed's and the corrected attitude at
    /// [`REPORT_TIMES`].
    attitude_difference_deg: Vec<AttitudeDifference>,
    /// The corrected model's angular momentum about the system centre of
    /// mass at t = 0, kg m²/s, inertial components.
    corrected_h0: [f64; 3],
    /// Its largest relative drift over the run, max |H(t) − H(0)| / |H(0)|.
    corrected_h_drift: f64,
    /// Right-hand side evaluations of the corrected model's run.
    corrected_rhs_evals: usize,
}

/// The rotation angle between the two models' attitudes at one time.
#[derive(Debug, Serialize)]
struct AttitudeDifference {
    /// Time, s.
    t: f64,
    /// Angle, deg.
    deg: f64,
}

/// The seed model's run and the corrected model's, compared.
struct Comparison {
    table: Table1,
    /// The 0.5 s grid of the corrected run, s.
    times: Vec<f64>,
    /// Attitude difference on that grid, deg.
    difference_deg: Vec<f64>,
}

/// Sample variance with the N − 1 normalization (MATLAB's `var`), in two
/// passes (mean first) for accuracy.
fn sample_variance(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)
}

/// `v` as MATLAB's `%.4e` prints it (at least two exponent digits:
/// `1.8261e-07`).
fn matlab_e4(v: f64) -> String {
    let s = format!("{v:.4e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let (sign, digits) = match e.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', e),
            };
            format!("{m}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

fn run_err(e: impl std::fmt::Display) -> Error {
    Error::Run(e.to_string())
}

fn compare() -> Result<Comparison, Error> {
    // The seed's model, as its MATLAB script runs it.
    let mut seed_model = seed::SeedSpaceRobot::default();
    let y0 = seed::initial_state();
    let opts = Ode45Options {
        tol: Tolerances {
            rtol: seed::REL_TOL,
            atol: seed::ABS_TOL.into(),
        },
        ..Ode45Options::default()
    };
    let mut stepper = Ode45::new(y0.len(), opts).map_err(run_err)?;
    let sol = Integrator::new()
        .output(Output::Refine(4))
        .keep_dense_output()
        .run(&mut seed_model, &mut stepper, 0.0, &y0, seed::T_END)
        .map_err(run_err)?;
    let mut columns = [Vec::new(), Vec::new(), Vec::new()];
    for (_, y) in sol.iter() {
        let l = seed::angular_momentum(y);
        for k in 0..3 {
            columns[k].push(l[k]);
        }
    }
    let dense = sol
        .dense
        .as_ref()
        .ok_or_else(|| run_err("no dense output"))?;

    // The corrected model on the same scenario (kane's default method, RK45
    // at the seed's tolerances, sampled every 0.5 s).
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).map_err(run_err)?;
    let traj = robot
        .simulate(&Scenario::seed(), &SimulationOptions::default())
        .map_err(run_err)?;

    let mut times = Vec::with_capacity(traj.samples.len());
    let mut difference_deg = Vec::with_capacity(traj.samples.len());
    let mut z = vec![0.0; y0.len()];
    for s in &traj.samples {
        dense.eval(s.t, &mut z).map_err(run_err)?;
        // The seed's state holds body 1-2-3 angles (its matrix II.12).
        let q_seed = quaternion_from_euler_123(z[3], z[4], z[5]);
        times.push(s.t);
        difference_deg.push(rotation_angle_between(&q_seed, &s.orientation).to_degrees());
    }
    let mut attitude_difference_deg = Vec::with_capacity(REPORT_TIMES.len());
    for t in REPORT_TIMES {
        let i = times
            .iter()
            .position(|&ti| (ti - t).abs() < 1e-9)
            .ok_or_else(|| run_err(format!("no sample at t = {t} s")))?;
        attitude_difference_deg.push(AttitudeDifference {
            t,
            deg: difference_deg[i],
        });
    }
    let h0 = traj.samples[0].angular_momentum;
    let table = Table1 {
        var_lx: sample_variance(&columns[0]),
        var_ly: sample_variance(&columns[1]),
        var_lz: sample_variance(&columns[2]),
        rows: sol.len(),
        rhs_evals: sol.stats.rhs_evaluations,
        accepted_steps: sol.stats.accepted_steps,
        rejected_steps: sol.stats.rejected_steps,
        attitude_difference_deg,
        corrected_h0: [h0.x, h0.y, h0.z],
        corrected_h_drift: traj.angular_momentum_drift(),
        corrected_rhs_evals: traj.stats.rhs_evaluations,
    };
    Ok(Comparison {
        table,
        times,
        difference_deg,
    })
}

fn run_into(dir: &Path) -> Result<Comparison, Error> {
    let c = compare()?;
    support::create_output_dir(dir)?;
    let path = dir.join("table1.json");
    support::json::write(&path, &c.table).map_err(|e| support::write_error(&path, &e))?;
    support::plot::stacked(
        &dir.join("attitude_difference.png"),
        "Rotation angle between the seed's attitude and the corrected model's",
        &c.times,
        &[support::plot::Panel {
            label: "angle (deg)".to_string(),
            values: c.difference_deg.clone(),
        }],
    )?;
    Ok(c)
}

fn run() -> Result<(), Error> {
    let mut args = std::env::args_os().skip(1);
    let dir = args
        .next()
        .map_or_else(|| PathBuf::from("seed_comparison_out"), PathBuf::from);
    if args.next().is_some() {
        return Err(Error::Usage(
            "usage: seed_comparison [OUTPUT_DIR]".to_string(),
        ));
    }
    let c = run_into(&dir)?;
    let t = &c.table;
    println!("The seed's own spaceRobot model (its inertias and equations, as printed),");
    println!("MATLAB ode45 steps, Refine = 4, RelTol 1e-8, AbsTol 1e-10, 0..300 s:");
    println!(
        "  {} rows, {} accepted / {} rejected steps, {} evaluations",
        t.rows, t.accepted_steps, t.rejected_steps, t.rhs_evals
    );
    println!("  Table 1 (seed's \"angular momentum\", sample variance):");
    println!("    | L  | here       | seed       |");
    println!("    | Lx | {} | 1.8261e-07 |", matlab_e4(t.var_lx));
    println!("    | Ly | {} | 2.1511e-09 |", matlab_e4(t.var_ly));
    println!("    | Lz | {} | 3.4094e-07 |", matlab_e4(t.var_lz));
    println!("The corrected model (kane's space robot, RK45 at the same tolerances):");
    println!(
        "  H(0) about the system centre of mass = ({:.12}, {:.12}, {:.12}) kg m^2/s",
        t.corrected_h0[0], t.corrected_h0[1], t.corrected_h0[2]
    );
    println!(
        "  max |H(t) - H(0)| / |H(0)| = {:.3e} ({} evaluations)",
        t.corrected_h_drift, t.corrected_rhs_evals
    );
    println!("Rotation angle between the two models' attitudes:");
    for d in &t.attitude_difference_deg {
        println!("  t = {:>5} s: {:8.3} deg", d.t, d.deg);
    }
    println!("Wrote {}", dir.display());
    Ok(())
}

fn main() -> ExitCode {
    support::exit("seed_comparison", run())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's Table 1 (its section IV): the variances printed with
    /// `%.4e`. Reproduced to every printed digit, and written with the
    /// documented keys.
    #[test]
    fn reproduces_the_seeds_table_1_and_writes_table1_json() {
        let dir = std::env::temp_dir().join(format!("kane_seedcmp_{}", std::process::id()));
        let c = run_into(&dir).unwrap();
        let json = std::fs::read_to_string(dir.join("table1.json")).unwrap();
        let png = std::fs::metadata(dir.join("attitude_difference.png"))
            .unwrap()
            .len();
        std::fs::remove_dir_all(&dir).unwrap();
        let t = &c.table;
        assert_eq!(matlab_e4(t.var_lx), "1.8261e-07");
        assert_eq!(matlab_e4(t.var_ly), "2.1511e-09");
        assert_eq!(matlab_e4(t.var_lz), "3.4094e-07");
        // ODE45.md: 4477 rows (4 per accepted step, plus t = 0).
        assert_eq!(t.rows, 4477);
        assert_eq!(t.rows, 4 * t.accepted_steps + 1);
        for key in [
            "\"var_lx\"",
            "\"var_ly\"",
            "\"var_lz\"",
            "\"rows\"",
            "\"rhs_evals\"",
            "\"attitude_difference_deg\"",
        ] {
            assert!(json.contains(key), "table1.json lacks {key}");
        }
        assert_eq!(t.attitude_difference_deg.len(), REPORT_TIMES.len());
        // The corrected model conserves H (SPACE_ROBOT.md's initial value);
        // the seed's attitude departs from it at once (SPACE_ROBOT.md: about
        // 18 deg after 0.5 s).
        assert!((t.corrected_h0[2] - 0.056511007792910).abs() < 1e-12);
        assert!(t.corrected_h_drift < 1e-6);
        // Both start from the same Euler angles (round-off apart).
        assert!(c.difference_deg[0] < 1e-12);
        let at: Vec<f64> = t.attitude_difference_deg.iter().map(|d| d.t).collect();
        assert_eq!(at, REPORT_TIMES);
        assert!(t.attitude_difference_deg[0].deg > 10.0);
        assert!(png > 10_000);
    }

    #[test]
    fn matlab_exponent_format() {
        assert_eq!(matlab_e4(1.82611e-7), "1.8261e-07");
        assert_eq!(matlab_e4(12345.0), "1.2345e+04");
        assert_eq!(matlab_e4(1.5e-100), "1.5000e-100");
    }

    #[test]
    fn sample_variance_is_normalized_by_n_minus_1() {
        // 1, 2, 3, 4: mean 2.5, squared deviations sum 5, N − 1 = 3.
        assert_eq!(sample_variance(&[1.0, 2.0, 3.0, 4.0]), 5.0 / 3.0);
    }
}
