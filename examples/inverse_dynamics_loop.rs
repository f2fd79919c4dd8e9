//! A profiling harness for inverse dynamics: evaluates
//! `Model::inverse_dynamics` on one of the models of
//! `benches/inverse_dynamics.rs` (the same models, states and du/dt) in a
//! loop and prints the mean time per call. Under callgrind the instruction
//! count per call is the difference of two runs divided by the difference
//! of their call counts (the set-up cancels), repeatable on a loaded
//! machine:
//!
//! ```text
//! cargo build --release --example inverse_dynamics_loop
//! for n in 0 1000; do valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     ./target/release/examples/inverse_dynamics_loop panda_fixed 0 $n; done
//! ```
//!
//! Models: panda_fixed, panda_floating, anymal_c_fixed, anymal_c_floating,
//! chain64; the second argument is g_z (0 or -9.81).

#[path = "support/profiling.rs"]
mod profiling;

use kane::Workspace;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = || -> ! {
        eprintln!("usage: inverse_dynamics_loop MODEL GZ CALLS");
        std::process::exit(2)
    };
    let (Some(name), Some(Ok(gz)), Some(Ok(calls))) = (
        args.get(1),
        args.get(2).map(|a| a.parse::<f64>()),
        args.get(3).map(|a| a.parse::<usize>()),
    ) else {
        usage()
    };
    let Some((model, q, u)) = profiling::model_and_state(name, gz) else {
        usage()
    };
    let udot: Vec<f64> = (0..model.nu())
        .map(|i| 0.3 * (0.9 * i as f64).sin())
        .collect();
    let mut ws = Workspace::new(&model);
    let mut checksum = 0.0;
    let start = std::time::Instant::now();
    for _ in 0..calls {
        match model.inverse_dynamics(
            &mut ws,
            0.0,
            std::hint::black_box(&q),
            std::hint::black_box(&u),
            std::hint::black_box(&udot),
        ) {
            Ok(id) => checksum += id.generalized_forces()[0],
            Err(e) => {
                eprintln!("inverse dynamics failed: {e}");
                std::process::exit(1);
            }
        }
    }
    let ns = start.elapsed().as_nanos() as f64 / calls.max(1) as f64;
    println!("{name} g_z {gz}: {calls} calls, {ns:.1} ns per call (checksum {checksum:e})");
}
