//! Work-precision comparison of kane's adaptive steppers (issue 13, point 6).
//!
//! For four problems (the seed scenario of the space robot, the Arenstorf
//! orbit, the stiff Van der Pol oscillator with μ = 1000, and a chain with
//! stiff joint springs), four methods (`Rk45`, `Dop853`, `Radau5` with its
//! finite-difference Jacobian, and on the two multibody problems `Radau5`
//! with the model's exact Jacobian) and each
//! rtol in 1e-4, 1e-5, ..., 1e-12 (atol = rtol), it integrates to the end
//! time and records the work (evaluations of f, including the n evaluations
//! of every finite-difference Jacobian, which `Stats::rhs_evaluations` leaves
//! out; steps; Jacobians; LU decompositions; wall time) and the error at the
//! end against a reference that does not come from kane
//! (`tests/data/work_precision_reference.json`, written by
//! `scripts/work_precision_reference.py`; the chain's
//! `tests/data/stiff_chain_reference.json`, by
//! `scripts/stiff_chain_reference.py` with Pinocchio and SciPy). See
//! `docs/work_precision.md`.
//!
//! ```text
//! cargo run --release --example work_precision [-- [--quick] [--repeat N] [--ensemble N] [OUTPUT_DIR]]
//! ```
//!
//! Writes `OUTPUT_DIR` (default `work_precision_out/`): `work_precision.png`
//! (one log-log panel per problem), `table.csv` (every counter of every
//! run) and `table.md` (evaluations and error per method and rtol).
//! `--quick` runs rtol = 1e-4, 1e-8 and 1e-12 only; `--repeat N` times
//! Radau5's two Jacobians on the multibody problems by the median of N
//! interleaved runs; `--ensemble N` compares those two on the stiff chain
//! over N perturbed initial states (`ensemble.md`).

mod ensemble;
mod plot;
mod runner;
#[path = "../support/mod.rs"]
mod support;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use runner::{Kind, Method, Problem, Record};
use support::{Error, say};

/// Work-precision comparison of Rk45, DOP853 and Radau5 (differences and exact Jacobians).
#[derive(Debug, Parser)]
#[command(name = "work_precision")]
struct Cli {
    /// Only rtol = 1e-4, 1e-8 and 1e-12 (for CI).
    #[arg(long)]
    quick: bool,
    /// Time Radau5's two Jacobians by the median of N runs each,
    /// interleaved (finite differences, exact, finite differences, ...) on
    /// the multibody problems; the other wall times are single runs.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    repeat: u32,
    /// Also compare Radau5's two Jacobians on the stiff chain over N
    /// perturbed initial states (mean evaluations; `ensemble.md`).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=10_000))]
    ensemble: u32,
    /// Output directory.
    #[arg(default_value = "work_precision_out")]
    output_dir: PathBuf,
}

/// Four significant digits in exponent form, `-` for a non-finite value.
fn sci(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.3e}")
    } else {
        "-".to_string()
    }
}

/// `table.csv`: one line per run, every counter.
fn csv(records: &[Record]) -> String {
    let mut s = String::from(
        "problem,method,rtol,atol,status,accepted_steps,rejected_steps,rhs_evaluations,\
         jacobian_rhs_evaluations,total_evaluations,jacobians,lu_decompositions,wall_s,error\n",
    );
    for r in records {
        let status = match &r.failure {
            None => "ok".to_string(),
            // No commas or quotes inside a field.
            Some(f) => format!("failed: {}", f.replace([',', '"'], ";")),
        };
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{},{},{},{},{},{},{},{},{:.6},{:.16e}",
            r.problem,
            r.method.name(),
            r.rtol,
            r.atol,
            status,
            r.accepted_steps,
            r.rejected_steps,
            r.rhs_evaluations,
            r.jacobian_rhs_evaluations,
            r.total_evaluations,
            r.jacobians,
            r.lu_decompositions,
            r.wall_s,
            r.error
        );
    }
    s
}

/// `table.md`: per problem, evaluations and error of each method per rtol.
fn markdown(problems: &[Problem], rtols: &[f64], records: &[Record], notes: &[String]) -> String {
    let mut s = String::new();
    for p in problems {
        let _ = writeln!(s, "### {}\n", p.title);
        let _ = writeln!(
            s,
            "Error: {}; {}. Radau5's evaluations include those of its finite-difference \
             Jacobians (n = {} to 2n = {} each: one more for a column whose \
             difference is mostly round-off; their total in parentheses).\n",
            p.error_measure,
            if p.atol_scale == 1.0 {
                "atol = rtol".to_string()
            } else {
                format!("atol = {} rtol", support::num(p.atol_scale))
            },
            p.y0.len(),
            2 * p.y0.len()
        );
        s.push_str("| rtol |");
        for m in Method::ALL {
            let _ = write!(s, " {0} evals | {0} steps (rej.) | {0} error |", m.name());
        }
        s.push_str(" Radau5 Jacobians / LU | Radau5 wall s (exact J) |\n|---:|");
        for _ in Method::ALL {
            s.push_str("---:|---:|---:|");
        }
        s.push_str("---:|---:|\n");
        for &rtol in rtols {
            let _ = write!(s, "| {} |", support::num(rtol));
            for m in Method::ALL {
                let Some(r) = records
                    .iter()
                    .find(|r| r.problem == p.name && r.method == m && r.rtol == rtol)
                else {
                    s.push_str(" | | |");
                    continue;
                };
                let evals = if r.jacobian_rhs_evaluations > 0 {
                    format!("{} ({})", r.total_evaluations, r.jacobian_rhs_evaluations)
                } else {
                    r.total_evaluations.to_string()
                };
                match &r.failure {
                    None => {
                        let _ = write!(
                            s,
                            " {evals} | {} ({}) | {} |",
                            r.accepted_steps,
                            r.rejected_steps,
                            sci(r.error)
                        );
                    }
                    Some(f) => {
                        let _ = write!(s, " {evals} | failed | {f} |");
                    }
                }
            }
            let find = |m: Method| {
                records
                    .iter()
                    .find(|r| r.problem == p.name && r.method == m && r.rtol == rtol)
            };
            match (find(Method::Radau5), find(Method::Radau5Exact)) {
                (Some(r), exact) => {
                    let _ = write!(s, " {} / {}", r.jacobians, r.lu_decompositions);
                    match exact {
                        Some(e) => {
                            let _ = writeln!(
                                s,
                                " (exact J: {} / {}) | {:.6} ({:.6}) |",
                                e.jacobians, e.lu_decompositions, r.wall_s, e.wall_s
                            );
                        }
                        None => {
                            let _ = writeln!(s, " | {:.6} |", r.wall_s);
                        }
                    }
                }
                (None, _) => s.push_str(" | |\n"),
            }
        }
        s.push('\n');
    }
    for n in notes {
        let _ = writeln!(s, "{n}\n");
    }
    s
}

fn write_file(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| support::write_error(path, &e))
}

/// The median wall time of `repeat` runs of each Radau5 variant on each
/// multibody problem and rtol, the two variants alternating so that both
/// see the same machine (it is shared, and changes speed).
fn retime_radau(problems: &[Problem], rtols: &[f64], records: &mut [Record], repeat: usize) {
    let methods = [Method::Radau5, Method::Radau5Exact];
    for p in problems.iter().filter(|p| p.kind.is_multibody()) {
        for &rtol in rtols {
            let mut times = [Vec::with_capacity(repeat), Vec::with_capacity(repeat)];
            for _ in 0..repeat {
                for (t, &m) in times.iter_mut().zip(&methods) {
                    t.push(runner::run(p, m, rtol).wall_s);
                }
            }
            let medians = times.map(|mut t| {
                t.sort_by(f64::total_cmp);
                let h = t.len() / 2;
                if t.len() % 2 == 1 {
                    t[h]
                } else {
                    0.5 * (t[h - 1] + t[h])
                }
            });
            for (&median, &m) in medians.iter().zip(&methods) {
                if let Some(r) = records
                    .iter_mut()
                    .find(|r| r.problem == p.name && r.method == m && r.rtol == rtol)
                {
                    r.wall_s = median;
                }
            }
            say(format_args!(
                "{:<12} rtol {:<6} Radau5 wall time, median of {repeat}: {:.4} s (exact J {:.4} s)\n",
                p.name,
                support::num(rtol),
                medians[0],
                medians[1],
            ));
        }
    }
}

/// Runs the comparison at `rtols` and writes the three files into `dir`.
fn run_into(dir: &Path, rtols: &[f64], repeat: usize) -> Result<Vec<Record>, Error> {
    let problems = runner::problems().map_err(Error::Run)?;
    support::create_output_dir(dir)?;
    let mut records = Vec::new();
    for p in &problems {
        for m in Method::ALL {
            if m == Method::Radau5Exact && !p.kind.is_multibody() {
                continue;
            }
            for &rtol in rtols {
                let r = runner::run(p, m, rtol);
                match &r.failure {
                    None => say(format_args!(
                        "{:<12} {:<7} rtol {:<6} {:>10} evaluations, {:>8} steps, error {:.3e} ({:.2} s)\n",
                        p.name,
                        m.name(),
                        support::num(rtol),
                        r.total_evaluations,
                        r.accepted_steps,
                        r.error,
                        r.wall_s
                    )),
                    Some(f) => say(format_args!(
                        "{:<12} {:<7} rtol {:<6} failed: {f}\n",
                        p.name,
                        m.name(),
                        support::num(rtol)
                    )),
                }
                records.push(r);
            }
        }
    }
    if repeat > 1 {
        retime_radau(&problems, rtols, &mut records, repeat);
    }
    // The cross-check of the space robot's reference: kane's DOP853 at the
    // reference's own tolerance and at 1e-13, against SciPy's DOP853 on the
    // independent formulation (evaluations and final attitude).
    let mut notes = Vec::new();
    if let Some(p) = problems
        .iter()
        .find(|p| matches!(p.kind, Kind::SpaceRobot(_)))
    {
        let (tol, nfev, nfev_13) = runner::space_robot_reference_run().map_err(Error::Run)?;
        for (rtol, scipy) in [(tol, nfev), (1e-13, nfev_13)] {
            let r = runner::run(p, Method::Dop853, rtol);
            let note = match &r.failure {
                None => format!(
                    "Cross-check (space robot): kane's DOP853 at rtol = atol = {} takes {} \
                     evaluations (SciPy's DOP853 at the same settings: {scipy}) and ends {:.3e} \
                     rad in attitude from the reference.",
                    support::num(rtol),
                    r.total_evaluations,
                    r.error
                ),
                Some(f) => format!(
                    "Cross-check (space robot): kane's DOP853 at {} failed: {f}",
                    support::num(rtol)
                ),
            };
            say(format_args!("{note}\n"));
            notes.push(note);
        }
    }
    let path = dir.join("table.csv");
    write_file(&path, &csv(&records))?;
    let path = dir.join("table.md");
    write_file(&path, &markdown(&problems, rtols, &records, &notes))?;
    plot::work_precision(&dir.join("work_precision.png"), &problems, &records)?;
    Ok(records)
}

fn run(cli: &Cli) -> Result<(), Error> {
    let rtols: &[f64] = if cli.quick {
        &runner::QUICK_RTOLS
    } else {
        &runner::RTOLS
    };
    let start = Instant::now();
    run_into(&cli.output_dir, rtols, cli.repeat as usize)?;
    if cli.ensemble > 0 {
        let problems = runner::problems().map_err(Error::Run)?;
        if let Some(chain) = problems.iter().find(|p| p.name == "stiff_chain") {
            let table = ensemble::compare(chain, rtols, cli.ensemble as usize);
            write_file(&cli.output_dir.join("ensemble.md"), &table)?;
            say(format_args!("{table}"));
        }
    }
    say(format_args!(
        "Wrote {} (table.csv, table.md, work_precision.png) in {:.1} s\n",
        cli.output_dir.display(),
        start.elapsed().as_secs_f64()
    ));
    Ok(())
}

fn main() -> ExitCode {
    // clap prints --help on stdout with status 0, a usage error on stderr
    // with status 2.
    let cli = Cli::try_parse().unwrap_or_else(|e| e.exit());
    support::exit("work_precision", run(&cli))
}
