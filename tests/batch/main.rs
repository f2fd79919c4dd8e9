//! `kane::batch`: batch results equal the cases run one by one, bit for bit,
//! at 1, 2 and 4 threads; failures (a bad parameter, a diverging
//! integration, a panicking closure) stay with their case; the progress
//! callback counts every case once; the space robot's case summary agrees
//! with `SpaceRobot::simulate`.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use kane::MultibodySystem;
use kane::batch::{Batch, BatchError, InitialValue, Outcome, RunError, Status};
use kane::models::space_robot::{
    CaseSummary, Method, Sample, Scenario, SimulationOptions, SpaceRobot, SpaceRobotCase,
    SpaceRobotParams, run_cases,
};
use kane::ode::{
    Dop853, Dop853Options, FnSystem, Integrator, Ode45, Ode45Options, OdeError, Output, PostStep,
    Radau5, Radau5Options, Rk4, Rk4Step, Rk45, Rk45Options, Solution, Stepper, Tolerances,
};
use nalgebra::Vector3;
use proptest::prelude::*;

const THREADS: [usize; 3] = [1, 2, 4];

/// Every `f64` of a sample, as bits.
fn sample_bits(s: &Sample, out: &mut Vec<u64>) {
    let q = s.orientation.quaternion();
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let values = [
        &[s.t][..],
        &v3(&s.position),
        &[q.w, q.i, q.j, q.k],
        &[s.euler_123.0, s.euler_123.1, s.euler_123.2],
        &v3(&s.velocity),
        &v3(&s.angular_velocity),
        &[s.theta_y, s.theta_z],
        &v3(&s.linear_momentum),
        &v3(&s.angular_momentum),
        &[s.kinetic_energy],
        &v3(&s.system_center_of_mass),
    ];
    out.extend(values.iter().flat_map(|v| v.iter()).map(|x| x.to_bits()));
}

/// Every output value of a summary, as bits (the counters as themselves).
fn summary_bits(s: &CaseSummary) -> Vec<u64> {
    let mut out = Vec::new();
    sample_bits(&s.final_state, &mut out);
    out.extend(
        [
            s.attitude_change,
            s.angular_momentum_drift,
            s.linear_momentum_drift,
            s.max_yellow_drive_torque,
            s.max_green_drive_torque,
        ]
        .map(f64::to_bits),
    );
    let st = &s.stats;
    out.extend(
        [
            s.samples,
            st.accepted_steps,
            st.rejected_steps,
            st.rhs_evaluations,
            st.jacobian_evaluations,
            st.lu_decompositions,
        ]
        .map(|n| n as u64),
    );
    out
}

/// Every output value of a solution, as bits.
fn solution_bits(s: &Solution) -> Vec<u64> {
    let mut out: Vec<u64> = s.t.iter().chain(&s.y).map(|x| x.to_bits()).collect();
    out.push(s.t_final.to_bits());
    out.extend(s.y_final.iter().map(|x| x.to_bits()));
    for e in &s.events {
        out.push(e.index as u64);
        out.push(e.t.to_bits());
        out.extend(e.y.iter().map(|x| x.to_bits()));
    }
    let st = &s.stats;
    out.extend(
        [
            st.accepted_steps,
            st.rejected_steps,
            st.rhs_evaluations,
            st.jacobian_evaluations,
            st.lu_decompositions,
        ]
        .map(|n| n as u64),
    );
    out
}

/// A deterministic spread of space robot cases around the seed: arm masses,
/// lengths, joint amplitudes and rates, initial attitude and body rates.
fn spread_of_cases(n: usize) -> Vec<SpaceRobotCase> {
    (0..n)
        .map(|k| {
            let x = k as f64 / n as f64;
            let mut case = SpaceRobotCase::seed();
            case.params.satellite_mass = 4.0 + 2.0 * x;
            case.params.yellow_arm_mass = (k % 2 == 1).then_some(1.0 + x);
            case.params.green_arm_length = (k % 3 == 2).then_some(0.8 + 0.4 * x);
            case.params.yellow_amplitude = (20.0 + 10.0 * x).to_radians();
            case.params.green_frequency = 0.8 + 0.5 * x;
            case.scenario.initial_orientation =
                kane::attitude::quaternion_from_euler_123(0.785, -1.466 + 0.3 * x, 0.105);
            case.scenario.initial_angular_velocity = Vector3::new(0.45 - 0.2 * x, 0.03, -0.02);
            case
        })
        .collect()
}

fn options(method: Method, t_end: f64) -> SimulationOptions {
    SimulationOptions {
        method,
        t_end,
        output_dt: 0.5,
    }
}

fn assert_cases_match_serial(cases: &[SpaceRobotCase], opts: &SimulationOptions) {
    let serial: Vec<_> = cases.iter().map(|c| c.run(opts)).collect();
    for threads in THREADS {
        let outcomes = run_cases(&Batch::new().threads(Some(threads)), cases, opts).unwrap();
        assert_eq!(outcomes.len(), cases.len());
        for (k, (outcome, expected)) in outcomes.iter().zip(&serial).enumerate() {
            match (&outcome.result, expected) {
                (Ok(got), Ok(want)) => assert_eq!(
                    summary_bits(got),
                    summary_bits(want),
                    "case {k} at {threads} threads"
                ),
                (Err(RunError::Failed(got)), Err(want)) => assert_eq!(got, want, "case {k}"),
                (got, want) => panic!("case {k} at {threads} threads: {got:?} vs {want:?}"),
            }
        }
    }
}

/// y' = y², y(0) = y0: blows up at t = 1/y0. The closure panics for a
/// negative y0, as a user's closure might.
fn blow_up_system() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t, y: &[f64], dydt: &mut [f64]| {
        assert!(y[0] >= 0.0, "negative state {}", y[0]);
        dydt[0] = y[0] * y[0];
    })
}

mod cases;
mod failures;
mod integrate;
mod progress;
mod properties;
mod space_robot;
