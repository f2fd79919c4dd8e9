//! A parameter sweep of the space robot on all cores, with a progress bar.
//!
//! The yellow arm's mass (`m_y`, with the satellite's `M = 5 kg`) and its
//! joint amplitude (`θy0`) are swept on a grid; every case integrates the
//! seed scenario (RK45, rtol 1e-8, atol 1e-10) to `--t-end` through
//! `kane::models::space_robot::run_cases`. The table gives each case's
//! attitude change `∠(q(0)⁻¹ q(t_end))`, the largest drive torque of the
//! yellow hinge and the angular momentum drift; the wall time per case and
//! the batch's throughput follow.
//!
//! ```text
//! cargo run --release --example batch_sweep -- [--grid N] [--threads T] [--t-end S] [--csv FILE]
//! ```
//!
//! * `--grid N`     N x N cases [8]
//! * `--threads T`  worker threads [rayon's default: the logical CPUs]
//! * `--t-end S`    simulated time, s [60]
//! * `--csv FILE`   also write one row per case to FILE
//!
//! The bar is drawn on stderr by the batch's progress callback
//! (`Batch::progress`, called once per finished case, in order, one call at
//! a time); it redraws only when its percentage changes.

use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use clap::Parser;
use kane::batch::Batch;
use kane::models::space_robot::{SimulationOptions, SpaceRobotCase, run_cases};

#[derive(Parser, Debug)]
#[command(about = "Sweep the space robot's yellow arm mass and amplitude in parallel")]
struct Args {
    /// Grid size: N x N cases.
    #[arg(long, default_value_t = 8)]
    grid: usize,
    /// Worker threads (default: rayon's, the logical CPUs).
    #[arg(long)]
    threads: Option<usize>,
    /// Simulated time, s.
    #[arg(long, default_value_t = 60.0)]
    t_end: f64,
    /// Also write the results as CSV to this file.
    #[arg(long)]
    csv: Option<std::path::PathBuf>,
}

/// A terminal progress bar of `WIDTH` cells on stderr.
fn draw_bar(completed: usize, total: usize) {
    const WIDTH: usize = 40;
    let filled = WIDTH * completed / total;
    let mut err = std::io::stderr().lock();
    // `\r` returns to the line's start: the bar redraws in place.
    let _ = write!(
        err,
        "\r[{}{}] {:3}% {completed}/{total}",
        "#".repeat(filled),
        " ".repeat(WIDTH - filled),
        100 * completed / total
    );
    if completed == total {
        let _ = writeln!(err);
    }
    let _ = err.flush();
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let n = args.grid.max(1);
    let cases: Vec<SpaceRobotCase> = (0..n * n)
        .map(|k| {
            let (i, j) = (k / n, k % n);
            let frac = |x: usize| {
                if n > 1 {
                    x as f64 / (n - 1) as f64
                } else {
                    0.5
                }
            };
            let mut case = SpaceRobotCase::seed();
            case.params.yellow_arm_mass = Some(0.5 + 2.0 * frac(i)); // 0.5 .. 2.5 kg
            case.params.yellow_amplitude = (5.0 + 35.0 * frac(j)).to_radians(); // 5° .. 40°
            case
        })
        .collect();
    let options = SimulationOptions {
        t_end: args.t_end,
        ..SimulationOptions::default()
    };

    let last_percent = AtomicUsize::new(usize::MAX);
    let batch = Batch::new()
        .threads(args.threads)
        .progress(|completed, total| {
            // Calls come one at a time and in order: redraw on a new percentage.
            let percent = 100 * completed / total;
            if last_percent.swap(percent, Ordering::Relaxed) != percent {
                draw_bar(completed, total);
            }
        });
    let start = Instant::now();
    let outcomes = run_cases(&batch, &cases, &options)?;
    let wall = start.elapsed().as_secs_f64();

    println!(
        "{:>8} {:>8} {:>12} {:>12} {:>10} {:>8}",
        "m_y kg", "θy0 deg", "Δattitude°", "max τ_y N m", "H drift", "ms"
    );
    let mut csv = String::from(
        "yellow_arm_mass,yellow_amplitude,status,error,attitude_change,max_yellow_drive_torque,angular_momentum_drift,wall_time_s\n",
    );
    let mut failed = 0;
    for (case, outcome) in cases.iter().zip(&outcomes) {
        let (m, a) = (
            case.params.yellow_mass(),
            case.params.yellow_amplitude.to_degrees(),
        );
        match outcome.value() {
            Some(s) => {
                println!(
                    "{m:8.3} {a:8.2} {:12.4} {:12.5} {:10.2e} {:8.1}",
                    s.attitude_change.to_degrees(),
                    s.max_yellow_drive_torque,
                    s.angular_momentum_drift,
                    1e3 * outcome.wall_time_s()
                );
                csv += &format!(
                    "{m},{},ok,,{},{},{},{}\n",
                    case.params.yellow_amplitude,
                    s.attitude_change,
                    s.max_yellow_drive_torque,
                    s.angular_momentum_drift,
                    outcome.wall_time_s()
                );
            }
            None => {
                failed += 1;
                let message = outcome.error_message().unwrap_or_default();
                println!("{m:8.3} {a:8.2} {}: {message}", outcome.status());
                csv += &format!(
                    "{m},{},{},\"{}\",,,,{}\n",
                    case.params.yellow_amplitude,
                    outcome.status(),
                    message.replace('"', "\"\""),
                    outcome.wall_time_s()
                );
            }
        }
    }
    let busy: f64 = outcomes.iter().map(|o| o.wall_time_s()).sum();
    println!(
        "{} cases ({failed} failed) in {wall:.2} s: {:.1} cases/s; mean {:.1} ms per case, {:.2} cases running at a time",
        cases.len(),
        cases.len() as f64 / wall,
        1e3 * busy / cases.len() as f64,
        busy / wall,
    );
    if let Some(path) = args.csv {
        std::fs::write(&path, csv)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
