//! A timing harness for the scaling models of `kane::models::floating_tree`,
//! with the protocol of `scripts/pinocchio/chains_aba.cpp` (the same models in
//! Pinocchio), so that the two can be run back to back in quick alternation
//! on a noisy machine (`scripts/pinocchio/compare_chains.py` does):
//!
//! ```text
//! cargo run --release --example floating_tree_loop -- [BUDGET_S] [REPS] [METHOD]
//! ```
//!
//! For each model (chains of 1, 2, 4, ..., 64 links, the 4x6 tree) it runs
//! `REPS` repetitions of about `BUDGET_S` seconds (default 0.1 s, 7) of
//! du/dt and prints the min and median time per call. `METHOD` is `auto`
//! (default), `mass_matrix` or `articulated_body`. Valgrind's callgrind
//! counts its instructions repeatably.

use std::time::Instant;

use kane::models::floating_tree::{floating_tree, sample_state};
use kane::{ForwardDynamics, Workspace};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let budget: f64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(0.1);
    let reps: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(7).max(1);
    let method = match args.get(3).map(String::as_str) {
        None | Some("auto") => ForwardDynamics::Auto,
        Some("mass_matrix") => ForwardDynamics::MassMatrix,
        Some("articulated_body") => ForwardDynamics::ArticulatedBody,
        Some(other) => {
            eprintln!("unknown method `{other}`: auto, mass_matrix or articulated_body");
            std::process::exit(2);
        }
    };
    let cases: Vec<(String, usize, usize)> = [1, 2, 4, 8, 16, 32, 64]
        .iter()
        .map(|&n| (format!("chain/{n}"), 1, n))
        .chain(std::iter::once(("tree/4x6".to_string(), 4, 6)))
        .collect();
    println!(
        "{:<10} {:>4} {:>16} {:>12} {:>12}",
        "model", "nu", "method", "min ns", "median ns"
    );
    // Warm-up: 0.2 s of the first model's calls before anything is timed, so
    // that the first model is not timed while the core is still ramping up
    // its clock (scripts/pinocchio/chains_aba.cpp does the same).
    {
        let model = floating_tree(1, 1).expect("valid model");
        let (q, u) = sample_state(&model);
        let mut ws = Workspace::new(&model);
        let mut udot = vec![0.0; model.nu()];
        let start = Instant::now();
        while start.elapsed().as_secs_f64() < 0.2 {
            model
                .udot(&mut ws, 0.0, std::hint::black_box(&q), &u, &mut udot)
                .expect("du/dt");
        }
    }
    for (name, limbs, links) in cases {
        let model = floating_tree(limbs, links)
            .expect("valid model")
            .with_forward_dynamics(method);
        let (q, u) = sample_state(&model);
        let mut ws = Workspace::new(&model);
        let mut udot = vec![0.0; model.nu()];
        let mut sink = 0.0;
        let mut run = |calls: usize| {
            let start = Instant::now();
            for _ in 0..calls {
                model
                    .udot(&mut ws, 0.0, std::hint::black_box(&q), &u, &mut udot)
                    .expect("du/dt");
                sink += std::hint::black_box(udot[0]);
            }
            start.elapsed().as_secs_f64() * 1e9 / calls as f64
        };
        let pilot = run(200);
        let calls = ((budget * 1e9 / pilot) as usize).max(200);
        run(calls / 10);
        let mut ns: Vec<f64> = (0..reps).map(|_| run(calls)).collect();
        ns.sort_by(f64::total_cmp);
        println!(
            "{:<10} {:>4} {:>16} {:>12.1} {:>12.1}",
            name,
            model.nu(),
            format!("{:?}", model.forward_dynamics()),
            ns[0],
            ns[reps / 2]
        );
        assert!(sink.is_finite());
    }
}
