//! Times the space robot's du/dt from the generated code
//! (`SpaceRobotEquations`, see `kane::codegen`) or from the generic core, in
//! the format of `scripts/sympy_codegen/run_interleaved.sh`'s `EXTRA_CMD`
//! hook, so that it runs interleaved with the SymPy C and Pinocchio:
//!
//! ```text
//! cargo build --release --example codegen_timing
//! EXTRA_CMD='target/release/examples/codegen_timing generated' \
//!     bash scripts/sympy_codegen/run_interleaved.sh 5
//! ```
//!
//! Arguments: `generated` (the raw kernel, no input checks: what the SymPy C
//! is), `checked` (the `GeneratedEquations::udot` entry point, with the
//! checks of `Model::udot`) or `generic` (`Model::udot`); then optionally
//! the calls per repetition [1000000] and the repetitions [11]. Each
//! repetition cycles over a ring of 16 prepared states (t in [0, 300], a
//! random unit quaternion, speeds in [-1, 1]); it prints every repetition's
//! ns per call and the median as `RESULT kane_<what> median_ns <ns>`.
//!
//! `seed [RUNS]` instead integrates the seed scenario (RK45, rtol 1e-8,
//! atol 1e-10, 300 s) RUNS times [10] with the generated and with the
//! generic du/dt, alternating, and prints each run's integration wall time
//! and the medians (the figure `summary.json` reports as `wall_seconds`).

use std::hint::black_box;
use std::time::Instant;

use kane::Workspace;
use kane::codegen::GeneratedEquations;
use kane::models::space_robot::{SpaceRobot, SpaceRobotEquations, SpaceRobotParams};

const RING: usize = 16;

fn usage() -> ! {
    eprintln!("usage: codegen_timing generated|checked|generic [CALLS [REPS]] | seed [RUNS]");
    std::process::exit(2);
}

/// The seed scenario's integration wall time, generated and generic.
fn seed(runs: usize) {
    use kane::models::space_robot::{Scenario, SimulationOptions};
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).expect("the built-in model is valid");
    let (scenario, options) = (Scenario::seed(), SimulationOptions::default());
    let (mut generated, mut generic) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        let a = robot
            .simulate_generated_with_progress(&scenario, &options, &mut |_| {})
            .expect("the seed run succeeds");
        let b = robot
            .simulate(&scenario, &options)
            .expect("the seed run succeeds");
        assert_eq!(a.stats.rhs_evaluations, b.stats.rhs_evaluations);
        generated.push(a.integration_seconds * 1e3);
        generic.push(b.integration_seconds * 1e3);
    }
    for (name, v) in [("generated", &mut generated), ("generic", &mut generic)] {
        let line: Vec<String> = v.iter().map(|x| format!("{x:.2}")).collect();
        v.sort_by(f64::total_cmp);
        println!(
            "seed run, {name}: ms {} ; median {:.2} ms",
            line.join(" "),
            v[runs / 2]
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("seed") {
        let runs = match args.get(1).map(|a| a.parse::<usize>()) {
            None => 10,
            Some(Ok(n)) if n > 0 => n,
            _ => usage(),
        };
        return seed(runs);
    }
    let what = args.first().map(String::as_str).unwrap_or_else(|| usage());
    if !matches!(what, "generated" | "checked" | "generic") {
        usage();
    }
    let number = |i: usize, default: usize| match args.get(i).map(|a| a.parse::<usize>()) {
        None => default,
        Some(Ok(n)) if n > 0 => n,
        _ => usage(),
    };
    let (calls, reps) = (number(1, 1_000_000), number(2, 11));
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).expect("the built-in model is valid");
    let model = robot.model();
    // SplitMix64 states: reproducible, no dependency.
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut unit = move || {
        seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let states: Vec<(f64, [f64; 7], [f64; 6])> = (0..RING)
        .map(|_| {
            let t = 300.0 * unit();
            let mut quat = [0.0; 4];
            quat.iter_mut().for_each(|x| *x = 2.0 * unit() - 1.0);
            let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            let q = [
                unit(),
                unit(),
                unit(),
                quat[0] / n,
                quat[1] / n,
                quat[2] / n,
                quat[3] / n,
            ];
            let u = std::array::from_fn(|_| 2.0 * unit() - 1.0);
            (t, q, u)
        })
        .collect();
    let mut ws = Workspace::new(model);
    let mut udot = [0.0; 6];
    let mut checksum = 0.0;
    let mut per_call = Vec::with_capacity(reps);
    for _ in 0..reps {
        let start = Instant::now();
        for i in 0..calls {
            let (t, q, u) = &states[i % RING];
            let (q, u) = (black_box(q), black_box(u));
            match what {
                "generated" => SpaceRobotEquations::udot(*t, q, u, &mut udot).map_err(|_| ()),
                "checked" => SpaceRobotEquations
                    .udot(*t, q, u, &mut udot)
                    .map_err(|_| ()),
                _ => model.udot(&mut ws, *t, q, u, &mut udot).map_err(|_| ()),
            }
            .unwrap_or_else(|()| panic!("du/dt failed at state {}", i % RING));
            checksum += udot[3];
        }
        per_call.push(start.elapsed().as_secs_f64() * 1e9 / calls as f64);
    }
    let line: Vec<String> = per_call.iter().map(|x| format!("{x:.1}")).collect();
    println!(
        "kane_{what}: {calls} calls x {reps} reps, ring of {RING} states; ns per call: {}",
        line.join(" ")
    );
    per_call.sort_by(f64::total_cmp);
    println!("checksum {checksum:e}");
    println!("RESULT kane_{what} median_ns {:.2}", per_call[reps / 2]);
}
