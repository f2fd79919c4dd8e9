//! Cost of one accepted Dormand–Prince step (6 right-hand side evaluations,
//! error norm, controller, dense-output coefficients) on the Arenstorf orbit.

// Published constants are quoted with all their digits, as printed.
#![allow(clippy::excessive_precision)]

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use kane::ode::{FnSystem, OdeSystem, Rk45, Rk45Options, Stats, Stepper, Tolerances};

const MU: f64 = 0.012277471;
const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
const T: f64 = 17.0652165601579625588917206249;

fn arenstorf(_t: f64, y: &[f64], d: &mut [f64]) {
    let mu1 = 1.0 - MU;
    // r³ as r²·sqrt(r²): the same value as powf(1.5), cheaper.
    let r1 = (y[0] + MU).powi(2) + y[1] * y[1];
    let r2 = (y[0] - mu1).powi(2) + y[1] * y[1];
    let (d1, d2) = (r1 * r1.sqrt(), r2 * r2.sqrt());
    d[0] = y[2];
    d[1] = y[3];
    d[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2;
    d[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2;
}

fn bench(c: &mut Criterion) {
    let mut sys = FnSystem::new(4, arenstorf);
    let opts = Rk45Options::with_tol(Tolerances {
        rtol: 1e-8,
        atol: 1e-8.into(),
    });
    let mut stepper = Rk45::new(4, opts).unwrap();
    stepper.init(&mut sys, 0.0, &Y0, T).unwrap();
    // Settle the controller with a few steps, then time the next one, which
    // must be accepted at the first attempt (one step = 6 evaluations).
    let mut y = Y0;
    let mut t = 0.0;
    let mut stats = Stats::default();
    for _ in 0..20 {
        t = stepper.step(&mut sys, t, &mut y, T, &mut stats).unwrap();
    }
    let mut probe = (stepper.clone(), y, Stats::default());
    probe
        .0
        .step(&mut sys, t, &mut probe.1, T, &mut probe.2)
        .unwrap();
    assert_eq!(
        probe.2.rejected_steps, 0,
        "the timed step must be a single attempt"
    );

    // Each iteration takes the same step from a fresh copy; the copy is made
    // outside the timed routine.
    c.bench_function("rk45_step_arenstorf", |b| {
        b.iter_batched_ref(
            || (stepper.clone(), y, Stats::default()),
            |(st, y, stats)| black_box(st.step(&mut sys, t, y, T, stats).unwrap()),
            BatchSize::SmallInput,
        )
    });
    // The same stepper marching along the orbit, warm in cache: the mean
    // cost per accepted step, rejected attempts (~6 % here) included; the
    // rare restart at t = T is part of the mean (1 in ~340 steps).
    let mut st = stepper.clone();
    let (mut t_run, mut y_run) = (t, y);
    let mut stats_run = Stats::default();
    c.bench_function("rk45_step_arenstorf_marching", |b| {
        b.iter(|| {
            if t_run == T {
                st.init(&mut sys, 0.0, &Y0, T).unwrap();
                (t_run, y_run) = (0.0, Y0);
            }
            t_run = st
                .step(&mut sys, t_run, &mut y_run, T, &mut stats_run)
                .unwrap();
            black_box(t_run)
        })
    });
    // For reference: one right-hand side evaluation.
    let mut d = [0.0; 4];
    c.bench_function("arenstorf_rhs", |b| {
        b.iter(|| {
            sys.rhs(black_box(t), black_box(&y), &mut d).unwrap();
            black_box(d[2])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
