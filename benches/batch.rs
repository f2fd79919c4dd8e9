//! Batch runs of the seed scenario: 1,000 space robot cases (0 to 300 s,
//! RK45 at the seed's tolerances rtol 1e-8, atol 1e-10, output every 0.5 s)
//! through `kane::models::space_robot::run_cases`, on 2 threads against 1.
//!
//! Two measurements:
//!
//! 1. **Interleaved pairs** (the speedup): `ROUNDS` rounds, each timing the
//!    batch on 1 thread and on 2 threads back to back (the order alternating
//!    from round to round), so that a change of the machine's load affects
//!    both sides of a pair alike. Prints each round's speedup `T1 / T2`,
//!    their median, the cores each batch actually had (the process's CPU
//!    time over the wall time: below 2 on 2 threads when other processes
//!    load the machine), the load average before and after, and checks that
//!    both thread counts gave the same results bit for bit.
//! 2. **Criterion** (`batch_seed/threads_1`, `batch_seed/threads_2`): one
//!    batch per iteration, 10 samples (criterion's minimum), flat sampling.
//!
//! ```text
//! cargo bench --bench batch                        # 1,000 cases, 3 rounds, criterion
//! KANE_BATCH_QUICK=1 cargo bench --bench batch     # 100 cases, 2 rounds, no criterion
//! KANE_BATCH_CASES=400 KANE_BATCH_ROUNDS=5 cargo bench --bench batch
//! ```
//!
//! One seed case takes about 20 ms on one core, so the full run is about
//! `3 × (20 + 10) s` for the pairs and `11 × 30 s` for criterion.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode};
use kane::batch::Batch;
use kane::models::space_robot::{SimulationOptions, SpaceRobotCase, run_cases};

/// The seed case with its initial body rates spread by up to ±1 %, so that
/// the cases differ (the same work each, to within their step counts).
fn seed_cases(n: usize) -> Vec<SpaceRobotCase> {
    (0..n)
        .map(|k| {
            let mut case = SpaceRobotCase::seed();
            let spread = 1.0 + 0.02 * (k as f64 / n.max(1) as f64 - 0.5);
            case.scenario.initial_angular_velocity *= spread;
            case
        })
        .collect()
}

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

/// The process's CPU time (user + system, all threads, exited ones
/// included) from `/proc/self/stat`, in seconds (clock ticks of 1/100 s,
/// Linux's `USER_HZ`); `None` where there is no such file.
fn process_cpu_time() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may hold
    // spaces): state is field 3, utime 14, stime 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// One batch on `threads` threads.
struct Timed {
    wall: Duration,
    /// CPU time of the whole process during the batch, s.
    cpu: Option<f64>,
    /// Bits of every case's final attitude and angular momentum drift.
    bits: Vec<u64>,
}

fn timed(cases: &[SpaceRobotCase], options: &SimulationOptions, threads: usize) -> Timed {
    let batch = Batch::new().threads(Some(threads));
    let cpu0 = process_cpu_time();
    let start = Instant::now();
    let outcomes = run_cases(&batch, cases, options).expect("the batch starts");
    let wall = start.elapsed();
    let cpu = process_cpu_time().zip(cpu0).map(|(b, a)| b - a);
    let bits = outcomes
        .iter()
        .flat_map(|o| {
            let s = o.value().expect("every seed case runs");
            let q = s.final_state.orientation.quaternion();
            [q.w, q.i, q.j, q.k, s.angular_momentum_drift].map(f64::to_bits)
        })
        .collect();
    Timed { wall, cpu, bits }
}

fn interleaved_pairs(cases: &[SpaceRobotCase], options: &SimulationOptions, rounds: usize) {
    println!(
        "batch of {} seed cases (RK45, rtol 1e-8, atol 1e-10, 300 s), 2 threads vs 1, {rounds} interleaved rounds",
        cases.len()
    );
    println!("load average before: {}", load_average());
    let mut speedups = Vec::new();
    for round in 0..rounds {
        // Alternate which side goes first.
        let (one, two) = if round % 2 == 0 {
            let one = timed(cases, options, 1);
            (one, timed(cases, options, 2))
        } else {
            let two = timed(cases, options, 2);
            (timed(cases, options, 1), two)
        };
        assert_eq!(one.bits, two.bits, "2 threads gave other results than 1");
        let (t1, t2) = (one.wall.as_secs_f64(), two.wall.as_secs_f64());
        let s = t1 / t2;
        // CPU time / wall time: the cores the batch actually had (2 at
        // most on 2 threads; less when other processes load the machine).
        let cores = |t: &Timed| {
            t.cpu.map_or("?".to_string(), |c| {
                format!("{:.2}", c / t.wall.as_secs_f64())
            })
        };
        // CPU time of the 2-thread batch over the 1-thread one: 1 when
        // running in parallel adds no work (the speedup on an idle machine
        // is then bounded by 2 / this ratio).
        let work = match (one.cpu, two.cpu) {
            (Some(c1), Some(c2)) => format!("{:.3}", c2 / c1),
            _ => "?".to_string(),
        };
        println!(
            "round {round}: 1 thread {t1:.3} s ({:.2} ms/case, {} cores busy), 2 threads {t2:.3} s ({} cores busy), speedup {s:.3}, CPU time 2 threads / 1 {work}",
            1e3 * t1 / cases.len() as f64,
            cores(&one),
            cores(&two),
        );
        speedups.push(s);
    }
    speedups.sort_by(f64::total_cmp);
    let median = speedups[speedups.len() / 2];
    println!(
        "speedup 2 threads / 1: median {median:.3}, min {:.3}, max {:.3} (target 1.8)",
        speedups[0],
        speedups[speedups.len() - 1]
    );
    println!("load average after: {}", load_average());
}

fn criterion_runs(cases: &[SpaceRobotCase], options: &SimulationOptions) {
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(1))
        .configure_from_args();
    let mut group = c.benchmark_group("batch_seed");
    group.sampling_mode(SamplingMode::Flat);
    for threads in [1, 2] {
        group.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| black_box(timed(cases, black_box(options), threads).bits.len()))
        });
    }
    group.finish();
    c.final_summary();
}

fn main() {
    let quick = std::env::var_os("KANE_BATCH_QUICK").is_some();
    let n = env_usize("KANE_BATCH_CASES", if quick { 100 } else { 1000 });
    let rounds = env_usize("KANE_BATCH_ROUNDS", if quick { 2 } else { 3 }).max(1);
    let cases = seed_cases(n);
    let options = SimulationOptions::default();
    // `cargo test --benches` runs the bench binary with `--bench` absent:
    // one tiny pair is enough to check that it works.
    if !std::env::args().any(|a| a == "--bench") {
        interleaved_pairs(&cases[..n.min(4)], &options, 1);
        return;
    }
    interleaved_pairs(&cases, &options, rounds);
    if !quick {
        criterion_runs(&cases, &options);
    }
}
