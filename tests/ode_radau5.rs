//! Radau IIA order 5 on stiff problems: Van der Pol (μ = 1000) and
//! Robertson's kinetics against SciPy's `Radau` at tight tolerances
//! (tests/data/radau_scipy.json, scripts/radau_scipy.py), Robertson's mass
//! conservation, a stiff spring-damper pendulum against its closed form, a
//! 1e12 N/m joint spring that explicit Dormand–Prince cannot integrate, the
//! Jacobian's reuse, dense output, and the typed failures.

use std::time::Instant;

use kane::ode::{
    FnSystem, Integrator, OdeError, OdeSystem, Output, Radau5, Radau5Options, Rk45, Rk45Options,
    StepOptions, Stepper, Tolerances,
};
#[path = "common/van_der_pol.rs"]
mod van_der_pol;

use kane::{Body, Joint, ModelBuilder, MultibodySystem, Parent, SpringDamper, UniformGravity};
use nalgebra::Vector3;
use van_der_pol::{VanDerPol, vdp_rhs};

fn tol(rtol: f64, atol: f64) -> Radau5Options {
    Radau5Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    })
}

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("data/radau_scipy.json")).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn van_der_pol_mu_1000_matches_scipy_radau() {
    let r = reference();
    let vdp = &r["van_der_pol"];
    let times = floats(&vdp["t"]);
    let rows: Vec<Vec<f64>> = vdp["y"].as_array().unwrap().iter().map(floats).collect();
    for analytic in [true, false] {
        let mut stepper = Radau5::new(2, tol(1e-8, 1e-8)).unwrap();
        let mut integ = Integrator::new().output(Output::Times(times.clone()));
        let sol = if analytic {
            integ.run(
                &mut VanDerPol::default(),
                &mut stepper,
                0.0,
                &[2.0, 0.0],
                20.0,
            )
        } else {
            integ.run(
                &mut FnSystem::new(2, vdp_rhs),
                &mut stepper,
                0.0,
                &[2.0, 0.0],
                20.0,
            )
        }
        .unwrap();
        for (i, (t, y)) in sol.iter().enumerate() {
            // y0 is O(1); y1 is O(1) on the slow branches where the output
            // times lie. The relaxation oscillation's phase error dominates.
            for k in 0..2 {
                let e = (y[k] - rows[i][k]).abs();
                assert!(
                    e < 1e-4 * (1.0 + rows[i][k].abs()),
                    "analytic J = {analytic}, t = {t}, y[{k}] = {} vs SciPy {}",
                    y[k],
                    rows[i][k]
                );
            }
        }
        let s = sol.stats;
        assert!(s.jacobian_evaluations > 0 && s.lu_decompositions > 0);
        // The Jacobian is reused: far fewer Jacobians than steps.
        assert!(
            2 * s.jacobian_evaluations < s.accepted_steps,
            "{s:?} (analytic J = {analytic})"
        );
        eprintln!(
            "Van der Pol mu = 1000, rtol = atol = 1e-8 on [0, 20], analytic J = {analytic}: {s:?}"
        );
    }
}

#[test]
fn van_der_pol_work_is_comparable_with_scipy() {
    // Same method, same controller: the step counts at rtol = atol = 1e-6
    // agree to within a few percent (the initial step and round-off differ).
    let r = reference();
    let scipy_steps = r["van_der_pol"]["scipy_rtol_1e-6"]["steps"]
        .as_f64()
        .unwrap();
    let mut stepper = Radau5::new(2, tol(1e-6, 1e-6)).unwrap();
    let sol = Integrator::new()
        .output(Output::Final)
        .run(
            &mut VanDerPol::default(),
            &mut stepper,
            0.0,
            &[2.0, 0.0],
            20.0,
        )
        .unwrap();
    let steps = sol.stats.accepted_steps as f64;
    eprintln!(
        "Van der Pol rtol = 1e-6: {} steps, SciPy {scipy_steps}",
        steps
    );
    assert!(
        (steps - scipy_steps).abs() < 0.1 * scipy_steps,
        "{steps} steps against SciPy's {scipy_steps}"
    );
}

fn robertson(_t: f64, y: &[f64], d: &mut [f64]) {
    d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    d[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
    d[2] = 3e7 * y[1] * y[1];
}

#[test]
fn robertson_to_1e11_conserves_mass_and_matches_scipy() {
    let r = reference();
    let rob = &r["robertson"];
    let times = floats(&rob["t"]);
    let rows: Vec<Vec<f64>> = rob["y"].as_array().unwrap().iter().map(floats).collect();
    let opts = Radau5Options::with_tol(Tolerances {
        rtol: 1e-8,
        atol: vec![1e-12, 1e-16, 1e-12].into(),
    });
    let mut stepper = Radau5::new(3, opts).unwrap();
    let mut worst = 0.0f64;
    let sol = Integrator::new()
        .output(Output::Times(times.clone()))
        .post_step(|_t, y| {
            // Every accepted step, not only the output times.
            worst = worst.max((y[0] + y[1] + y[2] - 1.0).abs());
            Ok(kane::ode::PostStep::Continue)
        })
        .run(
            &mut FnSystem::new(3, robertson),
            &mut stepper,
            0.0,
            &[1.0, 0.0, 0.0],
            1e11,
        )
        .unwrap();
    let s = sol.stats;
    eprintln!("Robertson [0, 1e11]: {s:?}, worst |mass - 1| = {worst:e}");
    // Runge–Kutta methods conserve linear invariants; the Newton updates do
    // too (eᵀ f = 0 and eᵀ J = 0 with the finite-difference J as well, to
    // round-off), so the total mass drifts only by round-off per step.
    assert!(
        worst < 1e-15 * (s.accepted_steps as f64).max(10.0),
        "mass drift {worst:e} over {} steps",
        s.accepted_steps
    );
    for (i, (t, y)) in sol.iter().enumerate() {
        for k in 0..3 {
            let scale = if k == 1 { 1e-10 } else { 1e-6 };
            assert!(
                (y[k] - rows[i][k]).abs() < 1e-4 * rows[i][k].abs() + scale,
                "t = {t}: y[{k}] = {:e} vs SciPy {:e}",
                y[k],
                rows[i][k]
            );
        }
    }
    assert!(s.accepted_steps < 2000, "{s:?}");
}

/// A rod of mass m and length L hinged at one end about z, with gravity
/// along z (no torque about the hinge) and a joint spring-damper:
/// I θ'' + c θ' + k θ = 0 with I = m L²/3.
#[test]
fn stiff_spring_damper_pendulum_matches_closed_form() {
    let (m, len, k, c) = (1.0, 1.0, 1e6, 1e6);
    let mut b = ModelBuilder::new();
    let rod = b
        .add_body(
            Body::slender_rod("rod", m, len, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.5 * len, 0.0, 0.0))
                .unwrap(),
            Parent::Ground,
            Joint::revolute("hinge", Vector3::z()),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: rod,
        stiffness: k,
        damping: c,
        rest: 0.0,
    });
    let model = b.build().unwrap();
    let mut sys = MultibodySystem::new(&model);
    let inertia = m * len * len / 3.0;
    let disc = (c * c - 4.0 * inertia * k).sqrt();
    // The slow root in the cancellation-free form −2k/(c + √disc).
    let slow = -2.0 * k / (c + disc);
    let fast = -(c + disc) / (2.0 * inertia);
    let theta0 = 0.1;
    let a = theta0 * fast / (fast - slow);
    let bb = -theta0 * slow / (fast - slow);
    let exact = |t: f64| {
        (
            a * (slow * t).exp() + bb * (fast * t).exp(),
            a * slow * (slow * t).exp() + bb * fast * (fast * t).exp(),
        )
    };
    let times: Vec<f64> = (1..=20).map(|i| 0.1 * i as f64).collect();
    let mut stepper = Radau5::new(2, tol(1e-8, 1e-10)).unwrap();
    let sol = Integrator::new()
        .output(Output::Times(times))
        .run(&mut sys, &mut stepper, 0.0, &[theta0, 0.0], 2.0)
        .unwrap();
    for (t, y) in sol.iter() {
        let (th, om) = exact(t);
        assert!(
            (y[0] - th).abs() < 1e-7 * theta0,
            "t = {t}: θ = {} vs {th}",
            y[0]
        );
        assert!(
            (y[1] - om).abs() < 1e-7 * theta0,
            "t = {t}: ω = {} vs {om}",
            y[1]
        );
    }
    // The fast mode (≈ −3e6 1/s) would hold an explicit method to h ≈ 1e-6.
    assert!(sol.stats.accepted_steps < 500, "{:?}", sol.stats);
    eprintln!("stiff pendulum: {:?}", sol.stats);
}

/// Issue 13's stiff case: a 1 kg slider on a joint spring of 1e12 N/m
/// (natural frequency 1e6 rad/s) under gravity, lightly damped.
#[test]
fn joint_spring_of_1e12_fails_with_rk45_and_runs_with_radau() {
    let (m, k, c, g) = (1.0, 1e12, 1e3, 9.81);
    let mut b = ModelBuilder::new();
    let slider = b
        .add_body(
            Body::point_mass("slider", m).unwrap(),
            Parent::Ground,
            Joint::prismatic("rail", Vector3::y()),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -g, 0.0),
    });
    b.add_force(SpringDamper {
        joint: slider,
        stiffness: k,
        damping: c,
        rest: 0.0,
    });
    let model = b.build().unwrap();
    let y0 = [0.0, 0.0];
    let err = Integrator::new()
        .output(Output::Final)
        .run(
            &mut MultibodySystem::new(&model),
            &mut Rk45::new(2, Rk45Options::default()).unwrap(),
            0.0,
            &y0,
            1.0,
        )
        .unwrap_err();
    let OdeError::TooManySteps { t, .. } = err else {
        panic!("{err:?}");
    };
    eprintln!("Rk45 on the 1e12 N/m spring: TooManySteps at t = {t}");
    assert!(t < 1.0);
    // Radau, default tolerances: the damped oscillation (1e-11 m, decaying
    // as e^{-500 t}) is far below atol, so the quasi-static solution
    // x = −m g / k is what is asked for.
    let mut stepper = Radau5::new(2, Radau5Options::default()).unwrap();
    let start = Instant::now();
    let sol = Integrator::new()
        .output(Output::Final)
        .run(
            &mut MultibodySystem::new(&model),
            &mut stepper,
            0.0,
            &y0,
            1.0,
        )
        .unwrap();
    let elapsed = start.elapsed();
    let x_static = -m * g / k;
    eprintln!(
        "Radau5 on the 1e12 N/m spring, [0, 1] s: {:?} in {elapsed:?}; x = {:e} (static {x_static:e})",
        sol.stats, sol.y_final[0]
    );
    assert!((sol.y_final[0] - x_static).abs() < 1e-3 * x_static.abs());
    assert!(sol.y_final[1].abs() < 1e-6);
    // With atol scaled to the deflection, the transient is resolved and the
    // end state is the static one to that accuracy.
    let opts = Radau5Options::with_tol(Tolerances {
        rtol: 1e-6,
        atol: vec![1e-17, 1e-11].into(),
    });
    let mut stepper = Radau5::new(2, opts).unwrap();
    let start = Instant::now();
    let sol = Integrator::new()
        .output(Output::Final)
        .run(
            &mut MultibodySystem::new(&model),
            &mut stepper,
            0.0,
            &y0,
            1.0,
        )
        .unwrap();
    let elapsed = start.elapsed();
    eprintln!(
        "Radau5, atol = (1e-17 m, 1e-11 m/s): {:?} in {elapsed:?}; x = {:e}",
        sol.stats, sol.y_final[0]
    );
    assert!((sol.y_final[0] - x_static).abs() < 1e-5 * x_static.abs());
}

#[test]
fn dense_output_is_the_collocation_polynomial() {
    // y' = λ y with mild λ: the polynomial reproduces the step's ends and
    // is accurate to order 3 inside.
    let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -2.0 * y[0]);
    let times: Vec<f64> = (1..100).map(|i| 0.0301 * i as f64).collect();
    let mut stepper = Radau5::new(1, tol(1e-9, 1e-12)).unwrap();
    let sol = Integrator::new()
        .output(Output::Times(times))
        .keep_dense_output()
        .run(&mut sys, &mut stepper, 0.0, &[1.0], 3.0)
        .unwrap();
    for (t, y) in sol.iter() {
        assert!((y[0] - (-2.0 * t).exp()).abs() < 1e-7, "t = {t}");
    }
    let (t0, h) = stepper.last_step();
    let mut end = [0.0];
    stepper.dense_output(t0 + h, &mut end).unwrap();
    assert!((end[0] - sol.y_final[0]).abs() < 1e-15);
    let mut y = [0.0];
    sol.eval(1.234, &mut y).unwrap();
    assert!((y[0] - (-2.468f64).exp()).abs() < 1e-7);
}

#[test]
fn backwards_in_time_works() {
    let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = y[0]);
    let mut stepper = Radau5::new(1, tol(1e-8, 1e-10)).unwrap();
    let sol = Integrator::new()
        .output(Output::Final)
        .run(&mut sys, &mut stepper, 1.0, &[1.0], -2.0)
        .unwrap();
    assert!((sol.y_final[0] - (-3f64).exp()).abs() < 1e-8);
}

#[test]
fn singular_iteration_matrix_is_a_typed_error() {
    // A Jacobian equal to μ_real/h·I makes the real iteration matrix zero
    // for every h: a system that reports J = (huge NaN) does so for all h.
    struct Bad;
    impl OdeSystem for Bad {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
            d[0] = -y[0];
            Ok(())
        }
        fn jacobian(
            &mut self,
            _t: f64,
            _y: &[f64],
            _f: &[f64],
            jac: &mut [f64],
            _work: &mut [f64],
        ) -> Result<(), OdeError> {
            jac[0] = f64::NAN;
            Ok(())
        }
    }
    let mut stepper = Radau5::new(1, Radau5Options::default()).unwrap();
    let err = Integrator::new()
        .run(&mut Bad, &mut stepper, 0.0, &[1.0], 1.0)
        .unwrap_err();
    assert!(
        matches!(
            err,
            OdeError::SingularIterationMatrix {
                which: "real",
                attempts: 5,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn newton_failure_is_a_typed_error() {
    // A Jacobian of the wrong sign: the simplified Newton iteration diverges
    // on a stiff problem at every step size the controller can reach
    // before the step-size floor h_min.
    struct WrongJacobian;
    impl OdeSystem for WrongJacobian {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
            d[0] = -1e6 * y[0];
            Ok(())
        }
        fn jacobian(
            &mut self,
            _t: f64,
            _y: &[f64],
            _f: &[f64],
            jac: &mut [f64],
            _work: &mut [f64],
        ) -> Result<(), OdeError> {
            jac[0] = 1e6;
            Ok(())
        }
    }
    let opts = Radau5Options {
        step: StepOptions {
            h_min: 1e-3,
            h_init: Some(0.1),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut stepper = Radau5::new(1, opts).unwrap();
    let err = Integrator::new()
        .run(&mut WrongJacobian, &mut stepper, 0.0, &[1.0], 1.0)
        .unwrap_err();
    assert!(matches!(err, OdeError::NewtonFailure { .. }), "{err:?}");
}

#[test]
fn options_are_validated() {
    let bad = |o: Radau5Options| Radau5::new(2, o).unwrap_err();
    assert!(matches!(
        bad(Radau5Options {
            step: StepOptions {
                h_max: 0.0,
                ..Default::default()
            },
            ..Default::default()
        }),
        OdeError::InvalidStepSize { name: "h_max", .. }
    ));
    assert!(matches!(
        bad(Radau5Options {
            step: StepOptions {
                h_min: 2.0,
                h_max: 1.0,
                ..Default::default()
            },
            ..Default::default()
        }),
        OdeError::StepBounds { .. }
    ));
    assert!(matches!(
        bad(tol(0.0, 1e-6)),
        OdeError::InvalidTolerance { name: "rtol", .. }
    ));
    assert!(matches!(
        Radau5::new(usize::MAX, Radau5Options::default()).unwrap_err(),
        OdeError::DimensionTooLarge { .. }
    ));
}

/// The state follows the time the stepper reports: y' = 1 from t0 = 1e6
/// (where t + h rounds to a multiple of ulp(1e6) ≈ 1.2e-10) with h ≤ 0.1
/// over 10⁴ steps must end with y = t_end − t0 to the round-off of y and of
/// the stages, not of t. A stepper that advances the state by the h it
/// chose while the time advances by fl(t + h) drifts by up to 10⁴ · 5.8e-11
/// (issue 20.11: this drift was the Oregonator's whole error at rtol 1e-10).
#[test]
fn the_state_advances_by_the_step_as_represented() {
    let (t0, span) = (1e6, 1000.0);
    let mut sys = FnSystem::new(1, |_t: f64, _y: &[f64], d: &mut [f64]| d[0] = 1.0);
    let mut opts = tol(1e-10, 1e-12);
    opts.step.h_max = 0.1;
    let mut stepper = Radau5::new(1, opts).unwrap();
    let sol = Integrator::new()
        .output(Output::Final)
        .run(&mut sys, &mut stepper, t0, &[0.0], t0 + span)
        .unwrap();
    assert!(sol.stats.accepted_steps >= 10_000, "{:?}", sol.stats);
    let drift = (sol.y_final[0] - span).abs();
    // The state's own round-off: 10⁴ additions of ulp(1000)/2 ≈ 5.7e-14.
    assert!(drift < 1e-10, "y - (t_end - t0) = {drift:e}");
}

/// Van der Pol as a plain system.
type Vdp = FnSystem<fn(f64, &[f64], &mut [f64])>;

/// A step cut to land on `t + fraction h` from a Van der Pol state where
/// the next full step reuses the LU factors (under `newton`): the system
/// and stepper after it, its time, t_end, the state, and the statistics
/// before and after.
struct Cut {
    sys: Vdp,
    stepper: Radau5,
    t_new: f64,
    t_end: f64,
    y: Vec<f64>,
    before: kane::ode::Stats,
    after: kane::ode::Stats,
}

fn cut_step(newton: kane::ode::NewtonConvergence, fraction: f64) -> Cut {
    let mut sys = Vdp::new(2, vdp_rhs);
    let mut stepper = Radau5::new(2, tol(1e-6, 1e-6).with_newton_convergence(newton)).unwrap();
    let mut stats = kane::ode::Stats::default();
    let (mut t, mut y) = (0.0, vec![2.0, 0.0]);
    stepper.init(&mut sys, t, &y, 2.0).unwrap();
    for _ in 0..500 {
        let mut probe = stepper.clone();
        let (mut yp, mut sp) = (y.clone(), stats);
        probe.step(&mut sys, t, &mut yp, 2.0, &mut sp).unwrap();
        if sp.lu_decompositions == stats.lu_decompositions
            && sp.rejected_steps == stats.rejected_steps
        {
            let before = stats;
            let t_end = t + fraction * stepper.next_step_size();
            let t_new = stepper
                .step(&mut sys, t, &mut y, t_end, &mut stats)
                .unwrap();
            return Cut {
                sys,
                stepper,
                t_new,
                t_end,
                y,
                before,
                after: stats,
            };
        }
        t = stepper.step(&mut sys, t, &mut y, 2.0, &mut stats).unwrap();
    }
    panic!("no step reusing the LU factors in 500 steps");
}

/// Under SciPy's Newton test a step cut to land on t_end keeps the LU
/// factors of the longer step, as SciPy's `Radau` does: a cut by 1 % costs
/// no decomposition and no Jacobian.
#[test]
fn a_step_cut_to_land_on_t_end_keeps_the_factors_under_scipys_test() {
    let Cut {
        t_new,
        t_end,
        before,
        after,
        ..
    } = cut_step(kane::ode::NewtonConvergence::Scipy, 0.99);
    assert_eq!(t_new, t_end);
    assert_eq!(after.rejected_steps, before.rejected_steps);
    assert_eq!(after.jacobian_evaluations, before.jacobian_evaluations);
    assert_eq!(after.lu_decompositions, before.lu_decompositions);
}

/// A step that lands on t_end exactly is not cut: under either Newton test
/// it keeps its LU factors (no decomposition, no Jacobian).
#[test]
fn a_step_landing_on_t_end_exactly_keeps_its_factors() {
    for newton in [
        kane::ode::NewtonConvergence::Scipy,
        kane::ode::NewtonConvergence::HairerWanner,
    ] {
        let Cut {
            t_new,
            t_end,
            before,
            after,
            ..
        } = cut_step(newton, 1.0);
        assert_eq!(t_new, t_end, "{newton:?}");
        assert_eq!(after.rejected_steps, before.rejected_steps, "{newton:?}");
        assert_eq!(
            after.jacobian_evaluations, before.jacobian_evaluations,
            "{newton:?}"
        );
        assert_eq!(
            after.lu_decompositions, before.lu_decompositions,
            "{newton:?}"
        );
    }
}

/// The factors a cut step used under SciPy's test belong to the longer
/// step: stepping on from t_end (to a later end) factors anew.
#[test]
fn a_step_on_from_a_cut_under_scipys_test_factors_anew() {
    let Cut {
        mut sys,
        mut stepper,
        t_new,
        t_end,
        mut y,
        after: mut stats,
        ..
    } = cut_step(kane::ode::NewtonConvergence::Scipy, 0.99);
    assert_eq!(t_new, t_end);
    let before = stats;
    stepper
        .step(&mut sys, t_end, &mut y, t_end + 1.0, &mut stats)
        .unwrap();
    assert_eq!(
        stats.lu_decompositions,
        before.lu_decompositions + 2,
        "{stats:?}"
    );
}

/// Under Hairer and Wanner's test a step cut to land on t_end forms the
/// iteration matrices for its own h (RADAU5: its first iteration may end on
/// a rate measured with the longer step's): a cut to half costs two LU
/// decompositions and no Jacobian.
#[test]
fn a_step_cut_to_land_on_t_end_forms_its_own_iteration_matrices_under_hairer_wanners_test() {
    let Cut {
        t_new,
        t_end,
        before,
        after,
        ..
    } = cut_step(kane::ode::NewtonConvergence::HairerWanner, 0.5);
    assert_eq!(t_new, t_end);
    assert_eq!(after.rejected_steps, before.rejected_steps);
    assert_eq!(after.jacobian_evaluations, before.jacobian_evaluations);
    assert_eq!(after.lu_decompositions, before.lu_decompositions + 2);
}
