//! A profiling harness: evaluates the space robot's du/dt in a loop and
//! prints the mean time per call. Run it under a profiler, e.g.
//!
//! ```text
//! cargo build --release --example udot_loop
//! valgrind --tool=callgrind ./target/release/examples/udot_loop 20000
//! ```
//!
//! (callgrind counts instructions, repeatable on a noisy machine; the
//! criterion benchmarks in `benches/` give the timings.)

use kane::Workspace;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};

fn main() {
    let calls: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        None => 1_000_000,
        Some(Ok(n)) => n,
        Some(Err(_)) => {
            eprintln!("usage: udot_loop [CALLS]");
            std::process::exit(2);
        }
    };
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).expect("the built-in model is valid");
    let model = robot.model();
    let scenario = Scenario::seed();
    let (q, u) = (scenario.initial_q(), scenario.initial_u());
    let mut ws = Workspace::new(model);
    let mut udot = vec![0.0; model.nu()];
    let mut checksum = 0.0;
    let start = std::time::Instant::now();
    for i in 0..calls {
        if let Err(e) = model.udot(&mut ws, i as f64 * 1e-3, &q, &u, &mut udot) {
            eprintln!("udot failed: {e}");
            std::process::exit(1);
        }
        checksum += udot[0];
    }
    let ns = start.elapsed().as_nanos() as f64 / calls.max(1) as f64;
    println!("{calls} calls, {ns:.1} ns per call (checksum {checksum:e})");
}
