//! Space robot batches against serial runs.

use super::*;

#[test]
fn space_robot_batch_equals_serial_runs_bit_for_bit_at_1_2_4_threads() {
    // The seed's 300 s at the seed tolerances: the full run, 3,639 steps each.
    let cases = spread_of_cases(8);
    let seed_options = SimulationOptions::default();
    assert_cases_match_serial(&cases, &seed_options);
}

#[test]
fn space_robot_batch_equals_serial_runs_with_every_method() {
    let cases = spread_of_cases(6);
    for method in [
        Method::Dop853 {
            rtol: 1e-10,
            atol: 1e-12,
        },
        Method::Radau {
            rtol: 1e-6,
            atol: 1e-9,
        },
        Method::Rk4 { dt: 0.01 },
    ] {
        assert_cases_match_serial(&cases, &options(method, 20.0));
    }
}
