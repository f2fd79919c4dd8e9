//! Momentum conservation and the drive-power energy balance.

use super::*;

/// A free-floating 4-body tree, no forces: base (free), slider on the base
/// (prismatic, prescribed), arm on the slider (revolute, prescribed), ball on
/// the base (spherical, free).
fn floating_tree() -> Model {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 4.0, Vector3::new(0.8, 0.5, 0.3))
                .unwrap()
                .with_center_of_mass(Vector3::new(0.05, 0.02, -0.03))
                .unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let slider = b
        .add_body(
            Body::cuboid("slider", 0.7, Vector3::new(0.2, 0.1, 0.1)).unwrap(),
            base,
            Joint::prismatic("slide", Vector3::new(1.0, 0.5, -0.2))
                .with_parent_placement(Isometry3::new(
                    Vector3::new(0.3, 0.1, 0.2),
                    Vector3::new(0.0, 0.4, 0.0),
                ))
                .prescribed(Sinusoid {
                    amplitude: 0.15,
                    angular_frequency: 2.0,
                    phase: 0.3,
                    offset: 0.05,
                }),
        )
        .unwrap();
    b.add_body(
        Body::slender_rod("arm", 0.5, 0.6, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.3, 0.0, 0.0))
            .unwrap(),
        slider,
        Joint::revolute("elbow", Vector3::new(0.2, 0.3, 1.0))
            .with_parent_placement(Isometry3::translation(0.1, 0.0, 0.05))
            .prescribed(Sum(vec![
                Arc::new(Sinusoid::new(0.8, 1.3)),
                Arc::new(Polynomial {
                    coefficients: vec![0.1, -0.2, 0.05],
                }),
            ])),
    )
    .unwrap();
    b.add_body(
        Body::new(
            "ball",
            1.1,
            Vector3::new(0.0, 0.15, -0.1),
            Matrix3::new(
                0.02, 0.003, -0.001, 0.003, 0.03, 0.002, -0.001, 0.002, 0.025,
            ),
        )
        .unwrap(),
        base,
        Joint::spherical("shoulder").with_parent_placement(Isometry3::new(
            Vector3::new(-0.35, 0.0, 0.1),
            Vector3::new(0.5, 0.0, -0.2),
        )),
    )
    .unwrap();
    b.build().unwrap()
}

struct Diag {
    p: Vector3<f64>,
    h: Vector3<f64>,
    t: f64,
}

fn diag(model: &Model, ws: &mut Workspace, t: f64, q: &[f64], u: &[f64]) -> Diag {
    let kin = model.kinematics(ws, t, q, u).unwrap();
    Diag {
        p: kin.linear_momentum(),
        h: kin.angular_momentum_about_center_of_mass(),
        t: kin.kinetic_energy(),
    }
}

/// Momentum and energy rates at random states of a model with no external
/// forces: dP/dt = 0, dH_C/dt = 0, dT/dt = drive power, checked both through
/// the dynamics' own rates and by central differences of the diagnostics
/// along the state derivative (t ± h, q ± h dq/dt, u ± h du/dt): the
/// derivative along the tangent of the trajectory is the time derivative.
/// A random state `(t, q, u)`.
type StateSampler<'a> = dyn FnMut(&mut Rng) -> (f64, Vec<f64>, Vec<f64>) + 'a;

fn check_momentum(model: &Model, seed: u64, states: &mut StateSampler<'_>) {
    let mut ws = Workspace::new(model);
    let mut rng = Rng(seed);
    let h = 1e-5;
    let (mut w_rate, mut w_fd, mut w_e, mut w_efd): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..100 {
        let (t, q, u) = states(&mut rng);
        let (p_rate, h_rate, t_rate, power, ud) = {
            let d = model.dynamics(&mut ws, t, &q, &u).unwrap();
            (
                d.linear_momentum_rate(),
                d.angular_momentum_rate_about_center_of_mass(),
                d.kinetic_energy_rate(),
                d.drive_power(),
                d.udot().to_vec(),
            )
        };
        let mut qd = vec![0.0; model.nq()];
        model.qdot(&q, &u, &mut qd).unwrap();
        let step = |s: f64| {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
            let us: Vec<f64> = u.iter().zip(&ud).map(|(a, b)| a + s * b).collect();
            (t + s, qs, us)
        };
        let (tp, qp, up) = step(h);
        let (tm, qm, um) = step(-h);
        let dp = diag(model, &mut ws, tp, &qp, &up);
        let dm = diag(model, &mut ws, tm, &qm, &um);
        let fd_p = (dp.p - dm.p) / (2.0 * h);
        let fd_h = (dp.h - dm.h) / (2.0 * h);
        let fd_t = (dp.t - dm.t) / (2.0 * h);
        let rate = p_rate.amax().max(h_rate.amax());
        let fd = fd_p.amax().max(fd_h.amax());
        w_rate = w_rate.max(rate);
        w_fd = w_fd.max(fd);
        w_e = w_e.max((t_rate - power).abs());
        w_efd = w_efd.max((t_rate - fd_t).abs());
        // Rates: sums of m a and I α + ω × I ω of O(10) N terms that cancel:
        // ~1e-14 round-off; 1e-12. A missing term would leave O(1).
        assert!(rate < 1e-12, "dP/dt {p_rate:?}, dH/dt {h_rate:?}");
        // Finite differences: truncation h²/6 |x'''| with |x'''| <= ~1e3
        // along the straight tangent line (speeds ~3, rates ~10 s^-1):
        // ~2e-8; round-off eps |P, H| / h ~ 2e-16 * 20 / 1e-5 ~ 5e-10. 1e-7
        // bounds both; a non-conserving model would show O(1).
        assert!(
            fd < 1e-7,
            "finite differences: dP/dt {fd_p:?}, dH/dt {fd_h:?}"
        );
        // dT/dt = Σ τ dθ/dt (no external forces): both O(10) W, round-off
        // 1e-13; against the difference of T, the same 1e-7 budget as above.
        assert!(
            (t_rate - power).abs() < 1e-11,
            "dT/dt {t_rate} vs drive power {power}"
        );
        assert!(
            (t_rate - fd_t).abs() < 1e-7,
            "dT/dt {t_rate} vs finite difference {fd_t}"
        );
    }
    println!(
        "momentum rates: worst {w_rate:e}; finite-difference rates: worst {w_fd:e}; |dT/dt - power| {w_e:e}; |dT/dt - FD| {w_efd:e}"
    );
}

#[test]
fn space_robot_conserves_momentum_and_energy_balances_drive_power() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    check_momentum(model, 51, &mut |rng| {
        let t = rng.range(0.0, 300.0);
        let qu = rng.quaternion();
        let mut q = vec![
            rng.range(-10.0, 10.0),
            rng.range(-10.0, 10.0),
            rng.range(-10.0, 10.0),
        ];
        q.extend(quat_q(&qu));
        let u = (0..6).map(|_| rng.range(-3.0, 3.0)).collect();
        (t, q, u)
    });
}

#[test]
fn floating_tree_conserves_momentum_and_energy_balances_drive_power() {
    let model = floating_tree();
    assert_eq!((model.nq(), model.nu()), (11, 9));
    let m2 = model.clone();
    check_momentum(&model, 52, &mut |rng| {
        let (q, u) = random_state(&m2, rng, 3.0);
        (rng.range(0.0, 20.0), q, u)
    });
}

#[test]
fn drive_power_is_nonzero_so_the_energy_check_has_teeth() {
    // Guard against a vacuous energy check: at a generic state the prescribed
    // joints do work (|dT/dt| well above the 1e-11 tolerance).
    let model = floating_tree();
    let mut ws = Workspace::new(&model);
    let mut rng = Rng(53);
    let (q, u) = random_state(&model, &mut rng, 3.0);
    let d = model.dynamics(&mut ws, 0.7, &q, &u).unwrap();
    assert!(
        d.drive_power().abs() > 1e-3,
        "drive power {}",
        d.drive_power()
    );
}
