//! A pendulum integrated through the whole stack (model, Kane core, RK45,
//! events): its period against the exact one.

use kane::ode::{Direction, Event, Integrator, Output, Rk45, Rk45Options, StepOptions, Tolerances};
use kane::{Body, Joint, ModelBuilder, MultibodySystem, Parent, UniformGravity};
use nalgebra::Vector3;

/// The arithmetic-geometric mean.
fn agm(mut a: f64, mut b: f64) -> f64 {
    while (a - b).abs() > 1e-16 * a {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    a
}

/// Period of a point-mass pendulum of length `l` released at rest from
/// `theta0`, measured by integration as the time between two successive
/// upward zero crossings of the angle (events located on the dense output).
fn measured_period(l: f64, g: f64, theta0: f64) -> f64 {
    let mut b = ModelBuilder::new();
    // A point mass at distance l below a hinge about x: the angle is q.
    let bob = Body::point_mass("bob", 0.7)
        .unwrap()
        .with_center_of_mass(Vector3::new(0.0, 0.0, -l))
        .unwrap();
    b.add_body(bob, Parent::Ground, Joint::revolute("hinge", Vector3::x()))
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -g),
    });
    let model = b.build().unwrap();
    let mut system = MultibodySystem::new(&model);
    let options = Rk45Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-12,
                atol: 1e-14.into(),
            },
            ..Rk45Options::default().step
        },
        ..Rk45Options::default()
    };
    let mut stepper = Rk45::new(2, options).unwrap();
    let t_small = 2.0 * std::f64::consts::PI * (l / g).sqrt();
    let solution = Integrator::new()
        .output(Output::Final)
        .event(
            Event::new(|_, y: &[f64]| y[0])
                .direction(Direction::Rising)
                .time_tolerance(1e-13),
        )
        .run(
            &mut system,
            &mut stepper,
            0.0,
            &[theta0, 0.0],
            2.6 * t_small,
        )
        .unwrap();
    let roots: Vec<f64> = solution.events.iter().map(|e| e.t).collect();
    assert!(roots.len() >= 2, "roots {roots:?}");
    roots[1] - roots[0]
}

#[test]
fn small_angle_period_is_two_pi_sqrt_l_over_g() {
    let (l, g) = (1.3, 9.81);
    let theta0 = 1e-4;
    let t = measured_period(l, g, theta0);
    let t0 = 2.0 * std::f64::consts::PI * (l / g).sqrt();
    println!(
        "period {t} s, 2 pi sqrt(l/g) = {t0} s, rel {:e}",
        (t - t0) / t0
    );
    // The finite-amplitude correction is theta0²/16 = 6.25e-10; the integration
    // at rtol 1e-12 and the root location (1e-13 s) are well below 1e-9.
    assert!(((t - t0) / t0).abs() < 2e-9);
}

#[test]
fn large_amplitude_period_matches_the_elliptic_integral() {
    // Exact period: T = 2 pi sqrt(l/g) / AGM(1, cos(theta0/2)).
    let (l, g) = (0.8, 9.81);
    let theta0: f64 = 2.0;
    let t = measured_period(l, g, theta0);
    let exact = 2.0 * std::f64::consts::PI * (l / g).sqrt() / agm(1.0, (theta0 / 2.0).cos());
    println!(
        "period {t} s, exact {exact} s, rel {:e}",
        (t - exact) / exact
    );
    // Integration at rtol 1e-12 over ~2.6 periods and roots located to
    // 1e-13 s: the relative error is a few 1e-12; 1e-10 keeps a margin while
    // the small-angle formula would miss by 30 %.
    assert!(((t - exact) / exact).abs() < 1e-10);
}
