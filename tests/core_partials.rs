//! The space robot's partial velocities, partial angular velocities and
//! remainder terms against the seed's hand derivation (seed equations
//! II.15-II.25, /work/shared/seed/000_ccfc616b02faa0da.txt; see also
//! SPACE_ROBOT.md). The seed writes them in mixed components: `e_i` inertial,
//! `b_i` satellite-fixed; a b-component vector `x_B` is `R x_B` in E, with `R`
//! the satellite's rotation (B -> E), which for the free joint to the ground is
//! the rotation of the unit quaternion in `q[3..7]`.
//!
//! Generalized speeds (seed II.14 and the crate's free joint): u1..u3 the
//! satellite's mass-centre velocity (E components), u4..u6 its angular
//! velocity (B components). The arm angles are prescribed:
//! θy = θy0 sin(Ωy t), θz = θz0 (1 − cos Ωz t).
//!
//! Every expected value below is typed in from the seed's formulas, never
//! taken from the code under test.

use approx::assert_relative_eq;
use kane::Workspace;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use nalgebra::Vector3;

mod common;
use common::Rng;

/// One random state of the space robot and the seed's formulas evaluated there.
struct Seed {
    t: f64,
    q: Vec<f64>,
    u: [f64; 6],
    /// Satellite rotation B -> E.
    r: nalgebra::Matrix3<f64>,
    /// Per body (satellite, yellow, green): partial velocities v_r (E), r = 0..5.
    v: [[Vector3<f64>; 6]; 3],
    /// Per body: partial angular velocities ω_r (E).
    w: [[Vector3<f64>; 6]; 3],
    /// Per body: velocity and angular velocity remainders (E).
    vt: [Vector3<f64>; 3],
    wt: [Vector3<f64>; 3],
    /// Per body: total mass-centre velocity (II.17-II.20) and angular velocity
    /// (II.15, II.16) written out directly, E components.
    v_total: [Vector3<f64>; 3],
    w_total: [Vector3<f64>; 3],
}

fn seed_state(p: &SpaceRobotParams, rng: &mut Rng) -> Seed {
    let l = p.length;
    let t = rng.range(0.0, 300.0);
    // Prescribed angles and rates, SPACE_ROBOT.md / seed III.1.
    let (ty, tyd) = (
        p.yellow_amplitude * (p.yellow_frequency * t).sin(),
        p.yellow_amplitude * p.yellow_frequency * (p.yellow_frequency * t).cos(),
    );
    let (tz, tzd) = (
        p.green_amplitude * (1.0 - (p.green_frequency * t).cos()),
        p.green_amplitude * p.green_frequency * (p.green_frequency * t).sin(),
    );
    let quat = rng.quaternion();
    let r = *quat.to_rotation_matrix().matrix();
    // Far from the inertial origin, as in the scenario (7871 km).
    let pos = Vector3::new(
        rng.range(-7e6, 7e6),
        rng.range(-7e6, 7e6),
        rng.range(-7e6, 7e6),
    );
    let qv = quat.quaternion();
    let q = vec![pos.x, pos.y, pos.z, qv.w, qv.i, qv.j, qv.k];
    let mut u = [0.0; 6];
    for x in u.iter_mut() {
        *x = rng.range(-2.0, 2.0);
    }
    let (sy, cy) = ty.sin_cos();
    let (sz, cz) = tz.sin_cos();
    let e = |i: usize| Vector3::ith(i, 1.0);
    let b = |x: f64, y: f64, z: f64| r * Vector3::new(x, y, z);
    let zero = Vector3::zeros();
    // II.21, II.24: the satellite.
    let v_sat = [e(0), e(1), e(2), zero, zero, zero];
    let w_all = [
        zero,
        zero,
        zero,
        b(1.0, 0.0, 0.0),
        b(0.0, 1.0, 0.0),
        b(0.0, 0.0, 1.0),
    ];
    // II.22: the yellow arm.
    let v_yel = [
        e(0),
        e(1),
        e(2),
        b(0.0, -l / 2.0 * sy, 0.0),
        b(l / 2.0 * sy, 0.0, l / 2.0 * (cy - 1.0)),
        b(0.0, l / 2.0 * (1.0 - cy), 0.0),
    ];
    // II.23: the green arm.
    let v_grn = [
        e(0),
        e(1),
        e(2),
        b(0.0, 0.0, l / 10.0 * (1.0 + 5.0 * sz)),
        b(0.0, 0.0, l / 2.0 * (1.0 - cz)),
        b(
            l / 10.0 * (-1.0 - 5.0 * sz),
            l / 10.0 * 5.0 * (cz - 1.0),
            0.0,
        ),
    ];
    // Remainders: the dθ/dt terms of II.15, II.16, II.18, II.20 (u = 0).
    let vt = [
        zero,
        b(l / 2.0 * tyd * sy, 0.0, l / 2.0 * tyd * cy),
        b(l / 10.0 * (-5.0 * tzd * sz), l / 10.0 * 5.0 * tzd * cz, 0.0),
    ];
    let wt = [zero, b(0.0, tyd, 0.0), b(0.0, 0.0, tzd)];
    // Totals, II.15-II.20 written out in full (not as Σ v_r u_r + v_t).
    let [u1, u2, u3, u4, u5, u6] = u;
    let v1 = Vector3::new(u1, u2, u3);
    let v_total = [
        v1,
        v1 + b(
            l / 2.0 * (u5 + tyd) * sy,
            l / 2.0 * ((1.0 - cy) * u6 - u4 * sy),
            l / 2.0 * ((cy - 1.0) * u5 + tyd * cy),
        ),
        v1 + b(
            l / 10.0 * (-(1.0 + 5.0 * sz) * u6 - 5.0 * tzd * sz),
            l / 10.0 * 5.0 * ((cz - 1.0) * u6 + tzd * cz),
            l / 10.0 * ((1.0 + 5.0 * sz) * u4 + 5.0 * (1.0 - cz) * u5),
        ),
    ];
    let w_total = [b(u4, u5, u6), b(u4, u5 + tyd, u6), b(u4, u5, u6 + tzd)];
    Seed {
        t,
        q,
        u,
        r,
        v: [v_sat, v_yel, v_grn],
        w: [w_all, w_all, w_all],
        vt,
        wt,
        v_total,
        w_total,
    }
}

/// Tolerance for all comparisons in this file: the quantities are O(1)
/// (L = 1 m, |u| <= 2, rates <= 0.6 rad/s), built by the code from a
/// quaternion-to-matrix conversion, two or three cross products and sums of
/// O(1) terms, i.e. a few tens of roundings of O(1) numbers: ~1e-15 each. The
/// seed's side has similar round-off. 2e-14 absolute is ~100 ulps of 1; any
/// modelling error (a wrong sign, a missing term, a wrong lever arm) is of the
/// order of the terms themselves, >= 1e-3 at the sampled angles.
const TOL: f64 = 2e-14;

fn check_robot(params: &SpaceRobotParams, seed: u64, samples: usize) -> f64 {
    let robot = SpaceRobot::new(params).unwrap();
    let model = robot.model();
    let bodies = [robot.satellite(), robot.yellow_arm(), robot.green_arm()];
    assert_eq!((model.nq(), model.nu()), (7, 6));
    let mut ws = Workspace::new(model);
    let mut rng = Rng(seed);
    let mut worst: f64 = 0.0;
    let mut track = |got: Vector3<f64>, want: Vector3<f64>, what: &str| {
        let d = (got - want).amax();
        worst = worst.max(d);
        assert!(
            d <= TOL,
            "{what}: got {got:?}, seed says {want:?} (|diff| {d:e})"
        );
    };
    for _ in 0..samples {
        let s = seed_state(params, &mut rng);
        let kin = model.kinematics(&mut ws, s.t, &s.q, &s.u).unwrap();
        // The satellite's rotation is the quaternion's.
        let rot = kin.rotation(robot.satellite()).unwrap();
        for i in 0..3 {
            track(
                rot.matrix().column(i).into_owned(),
                s.r.column(i).into_owned(),
                "R column",
            );
        }
        for (k, &body) in bodies.iter().enumerate() {
            let mut sum_v = Vector3::zeros();
            let mut sum_w = Vector3::zeros();
            for r in 0..6 {
                let v = kin.partial_velocity(body, r).unwrap();
                let w = kin.partial_angular_velocity(body, r).unwrap();
                track(
                    v,
                    s.v[k][r],
                    &format!("body {k} partial velocity v_{}", r + 1),
                );
                track(
                    w,
                    s.w[k][r],
                    &format!("body {k} partial angular velocity w_{}", r + 1),
                );
                sum_v += v * s.u[r];
                sum_w += w * s.u[r];
            }
            let vt = kin.velocity_remainder(body).unwrap();
            let wt = kin.angular_velocity_remainder(body).unwrap();
            track(vt, s.vt[k], &format!("body {k} velocity remainder"));
            track(wt, s.wt[k], &format!("body {k} angular velocity remainder"));
            // Total velocity = Σ v_r u_r + v_t, and both = the seed's II.17-II.20.
            let v = kin.velocity(body).unwrap();
            let w = kin.angular_velocity(body).unwrap();
            track(
                v,
                sum_v + vt,
                &format!("body {k} velocity vs Σ v_r u_r + v_t"),
            );
            track(
                w,
                sum_w + wt,
                &format!("body {k} angular velocity vs Σ ω_r u_r + ω_t"),
            );
            track(
                v,
                s.v_total[k],
                &format!("body {k} velocity vs seed II.17-II.20"),
            );
            track(
                w,
                s.w_total[k],
                &format!("body {k} angular velocity vs seed II.15-II.16"),
            );
        }
    }
    worst
}

#[test]
fn space_robot_partials_match_the_seed_at_the_scenario_amplitudes() {
    // The scenario's own amplitudes (20 deg, -10 deg), random t in [0, 300) s.
    let worst = check_robot(&SpaceRobotParams::default(), 0x5EED_0001, 400);
    println!("seed amplitudes: worst |deviation| {worst:e}");
}

#[test]
fn space_robot_partials_match_the_seed_at_large_arm_angles() {
    // Large amplitudes so that the arm angles sweep most of the circle
    // (θy in ±2.9 rad, θz in [-5, 0] rad), a different L and M, and faster
    // joint rates: the seed's formulas hold for any angle.
    let params = SpaceRobotParams {
        satellite_mass: 3.7,
        length: 1.3,
        yellow_amplitude: 2.9,
        yellow_frequency: 0.7,
        green_amplitude: -2.5,
        green_frequency: 1.1,
        ..SpaceRobotParams::default()
    };
    let worst = check_robot(&params, 0x5EED_0002, 400);
    println!("large amplitudes: worst |deviation| {worst:e}");
}

#[test]
fn space_robot_remainders_are_the_whole_velocity_when_u_is_zero() {
    // With u = 0 the velocity is the remainder alone: II.18/II.20 with u = 0.
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let mut ws = Workspace::new(model);
    let mut rng = Rng(0x5EED_0003);
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        let mut s = seed_state(&SpaceRobotParams::default(), &mut rng);
        s.u = [0.0; 6];
        let kin = model.kinematics(&mut ws, s.t, &s.q, &s.u).unwrap();
        for (k, body) in [robot.satellite(), robot.yellow_arm(), robot.green_arm()]
            .into_iter()
            .enumerate()
        {
            let dv = (kin.velocity(body).unwrap() - s.vt[k]).amax();
            let dw = (kin.angular_velocity(body).unwrap() - s.wt[k]).amax();
            // And the remainders themselves are that velocity.
            let dr = (kin.velocity_remainder(body).unwrap() - s.vt[k])
                .amax()
                .max((kin.angular_velocity_remainder(body).unwrap() - s.wt[k]).amax());
            assert!(dr <= TOL, "body {k}: remainder off by {dr:e}");
            worst = worst.max(dv).max(dw);
            // Same budget as TOL (see there).
            assert!(dv <= TOL && dw <= TOL, "body {k}: dv {dv:e}, dw {dw:e}");
        }
    }
    println!("u = 0: worst |deviation| {worst:e}");
}

#[test]
fn space_robot_partials_at_the_scenario_initial_state() {
    // The seed's own initial state (t = 0: θy = θz = 0, θ̇y = θy0 Ωy, θ̇z = 0).
    // At zero arm angles II.22, II.23 reduce to: v_4^2 = v_5^2 = v_6^2 = 0,
    // v_4^3 = (L/10) b3, v_5^3 = 0, v_6^3 = −(L/10) b1; v_t^2 = (L/2) θ̇y b3.
    let p = SpaceRobotParams::default();
    let robot = SpaceRobot::new(&p).unwrap();
    let model = robot.model();
    let sc = Scenario::seed();
    let mut ws = Workspace::new(model);
    let kin = model
        .kinematics(&mut ws, 0.0, &sc.initial_q(), &sc.initial_u())
        .unwrap();
    let r = *sc.initial_orientation.to_rotation_matrix().matrix();
    let (y, g) = (robot.yellow_arm(), robot.green_arm());
    for rr in 3..6 {
        assert_relative_eq!(
            kin.partial_velocity(y, rr).unwrap(),
            Vector3::zeros(),
            epsilon = TOL
        );
    }
    assert_relative_eq!(
        kin.partial_velocity(g, 3).unwrap(),
        r * Vector3::new(0.0, 0.0, 0.1),
        epsilon = TOL
    );
    assert_relative_eq!(
        kin.partial_velocity(g, 4).unwrap(),
        Vector3::zeros(),
        epsilon = TOL
    );
    assert_relative_eq!(
        kin.partial_velocity(g, 5).unwrap(),
        r * Vector3::new(-0.1, 0.0, 0.0),
        epsilon = TOL
    );
    let tyd = p.yellow_amplitude * p.yellow_frequency;
    assert_relative_eq!(
        kin.velocity_remainder(y).unwrap(),
        r * Vector3::new(0.0, 0.0, 0.5 * tyd),
        epsilon = TOL
    );
    assert_relative_eq!(
        kin.velocity_remainder(g).unwrap(),
        Vector3::zeros(),
        epsilon = TOL
    );
    assert_relative_eq!(
        kin.angular_velocity_remainder(y).unwrap(),
        r * Vector3::new(0.0, tyd, 0.0),
        epsilon = TOL
    );
}
