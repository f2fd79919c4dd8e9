//! Central gravity (`kane::gravity`): the two-body problem against Kepler's
//! closed form, gravity-gradient pitch libration against its linear theory,
//! the force and torque against finite differences of the potential, the
//! digits far from the origin, and conservation for random trees (proptest).

#[allow(dead_code)]
#[path = "properties/spec.rs"]
mod spec;

use std::f64::consts::PI;

use kane::gravity::{CentralGravity, EARTH_MU, GravityGradient, J2};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::ode::{
    Direction, Event, Integrator, Output, PostStep, Rk45, Rk45Options, Solution, Tolerances,
};
use kane::{Body, Joint, Model, ModelBuilder, MultibodySystem, Parent, Workspace};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// RK45 from `y0` at t = 0 to `t_end`, quaternions renormalized after each
/// step, with the given output and events.
fn integrate<'a>(
    model: &'a Model,
    y0: &[f64],
    t_end: f64,
    rtol: f64,
    atol: f64,
    output: Output,
    events: Vec<Event<'a>>,
) -> Solution {
    let mut sys = MultibodySystem::new(model);
    let opts = Rk45Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    });
    let mut stepper = Rk45::new(y0.len(), opts).unwrap();
    let nq = model.nq();
    let mut integrator = Integrator::new()
        .output(output)
        .max_steps(1_000_000)
        .post_step(move |_t, y| {
            model.normalize_quaternions(&mut y[..nq])?;
            Ok(PostStep::Projected)
        });
    for e in events {
        integrator = integrator.event(e);
    }
    integrator
        .run(&mut sys, &mut stepper, 0.0, y0, t_end)
        .unwrap()
}

fn single_body(body: Body, gravity: CentralGravity) -> Model {
    let mut b = ModelBuilder::new();
    b.add_body(body, Parent::Ground, Joint::free("float"))
        .unwrap();
    b.add_force(gravity);
    b.build().unwrap()
}

/// Two-body problem (point-mass field, no J2) for a rigid body with e = 0.2:
/// the period 2π sqrt(a³/μ), the specific orbital energy −μ/(2a) and the
/// specific angular momentum sqrt(μ a (1 − e²)) of the closed form (e.g.
/// Vallado, *Fundamentals of Astrodynamics and Applications*, ch. 1–2).
#[test]
fn kepler_orbit_matches_the_closed_form() {
    let model = single_body(
        Body::cuboid("sat", 100.0, Vector3::new(2.0, 1.0, 0.5)).unwrap(),
        CentralGravity::default().with_gradient(GravityGradient::Off),
    );
    let (mu, e, r_p) = (EARTH_MU, 0.2, 7.0e6);
    let a = r_p / (1.0 - e);
    let v_p = (mu * (1.0 + e) / r_p).sqrt();
    let period = 2.0 * PI * (a * a * a / mu).sqrt();
    // Periapsis on x, the orbit inclined by 30° about x; no rotation.
    let (s, c) = (PI / 6.0).sin_cos();
    let y0 = [
        r_p,
        0.0,
        0.0,
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        v_p * c,
        v_p * s,
        0.0,
        0.0,
        0.0,
    ];
    // Periapsis passages: the radial velocity r · v rises through zero.
    let periapsis = Event::new(|_t, y: &[f64]| y[0] * y[7] + y[1] * y[8] + y[2] * y[9])
        .direction(Direction::Rising);
    let sol = integrate(
        &model,
        &y0,
        1.5 * period,
        1e-12,
        1e-6,
        Output::Interval(period / 50.0),
        vec![periapsis],
    );
    // The first root is t = 0 itself only if r · v starts negative; it
    // starts at exactly 0, so the first reported rise is one period later.
    let t_peri = sol.events.iter().map(|h| h.t).find(|&t| t > 1.0).unwrap();
    let period_err = (t_peri - period).abs() / period;
    assert!(
        period_err < 1e-9,
        "period {t_peri} s vs {period} s: {period_err:e}"
    );

    let energy = -mu / (2.0 * a);
    let h = (mu * a * (1.0 - e * e)).sqrt();
    let h_dir = Vector3::new(0.0, -s, c);
    let mut ws = Workspace::new(&model);
    let m = model.total_mass();
    let (mut de, mut dh) = (0.0f64, 0.0f64);
    for (t, y) in sol.iter() {
        let kin = model.kinematics(&mut ws, t, &y[..7], &y[7..]).unwrap();
        let eps = (kin.kinetic_energy() + kin.potential_energy().unwrap()) / m;
        de = de.max((eps - energy).abs() / energy.abs());
        let hv = kin.angular_momentum_about(&Vector3::zeros()) / m;
        dh = dh.max((hv - h_dir * h).norm() / h);
    }
    assert!(de < 1e-10, "specific energy error {de:e}");
    assert!(dh < 1e-10, "specific angular momentum error {dh:e}");
}

/// Pitch angle of the body about the orbit normal e3 (rad): the angle from
/// the radial direction to the body z axis, measured about e3.
fn pitch(y: &[f64]) -> f64 {
    let r = Vector3::new(y[0], y[1], y[2]).normalize();
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(y[3], y[4], y[5], y[6]));
    let z_b = q * Vector3::z();
    let along = Vector3::z().cross(&r);
    z_b.dot(&along).atan2(z_b.dot(&r))
}

/// Gravity-gradient pitch libration in a circular orbit: body axes x along
/// track, y along the orbit normal, z radial; small pitch oscillations about
/// y have the frequency n sqrt(3 (I_x − I_z) / I_y) (Hughes, *Spacecraft
/// Attitude Dynamics*, ch. 9; Kaplan, *Modern Spacecraft Dynamics and
/// Control*, §5.2), n the orbital rate.
#[test]
fn pitch_libration_has_the_classic_frequency() {
    // Principal moments I_x = 3, I_y = 3.5, I_z = 1 kg m² (triangle
    // inequality holds).
    let (ix, iy, iz) = (3.0, 3.5, 1.0);
    let body = Body::new(
        "sat",
        10.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(ix, iy, iz)),
    )
    .unwrap();
    // The LEO orbital rate n = sqrt(μ/r³) of r = 7e6 m, but about a small
    // central body (r = 7 km, μ = n² r³): the orbital speed is then 7.5 m/s
    // instead of 7.5 km/s. At 7.5 km/s the core's velocity-product terms
    // carry a round-off angular acceleration of ~1e-8 rad/s² (see
    // `free_body_at_orbital_speed_has_no_spurious_angular_acceleration`),
    // larger than this test's gravity-gradient signal (~2e-9 rad/s²).
    let n = (EARTH_MU / 7.0e6f64.powi(3)).sqrt();
    let r0 = 7000.0;
    let mu = n * n * r0 * r0 * r0;
    let model = single_body(body, CentralGravity::new(mu).unwrap());
    let omega_p = n * (3.0 * (ix - iz) / iy).sqrt();
    // Orbit in the x-y plane; at t = 0 the body sits on +x: body z radial
    // (along +x), body y along the orbit normal (+z), body x = y × z (+y,
    // along track), then pitched by θ0 about body y.
    let theta0 = 1e-3;
    let base = UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
        Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]),
    ));
    let att = base * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta0);
    // Circular speed from the model's own radial acceleration (the
    // second-order force adds ~(I/m)/r² to the point-mass pull: with
    // sqrt(μ/r) the orbit would be eccentric by that much and force the pitch).
    let mut ws = Workspace::new(&model);
    let mut a0 = [0.0; 6];
    let q0 = [r0, 0.0, 0.0, att.w, att.i, att.j, att.k];
    model
        .udot(&mut ws, 0.0, &q0, &[0.0, 0.0, 0.0, 0.0, n, 0.0], &mut a0)
        .unwrap();
    let v = (-a0[0] * r0).sqrt();
    let y0 = [
        r0, 0.0, 0.0, att.w, att.i, att.j, att.k, 0.0, v, 0.0, 0.0, n, 0.0,
    ];
    assert!((pitch(&y0) - theta0).abs() < 1e-15);
    let libration_period = 2.0 * PI / omega_p;
    let crossings = Event::new(|_t, y: &[f64]| pitch(y));
    // rtol 1e-13: at 1e-12 the zero crossings carry an integration error of
    // ~5e-8 of the period (measured: 4451.60400 s at 1e-12, 4451.60427 s at
    // 1e-13), as large as the bound on the amplitude-corrected period below.
    let sol = integrate(
        &model,
        &y0,
        3.2 * libration_period,
        1e-13,
        1e-16,
        Output::Final,
        vec![crossings],
    );
    let t: Vec<f64> = sol.events.iter().map(|h| h.t).collect();
    assert!(t.len() >= 6, "{} pitch zero crossings", t.len());
    // Zero crossings are half a libration period apart.
    let measured = 2.0 * (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let rel = (measured - libration_period).abs() / libration_period;
    // θ'' = −(ω_p²/2) sin 2θ is a pendulum in 2θ: its period at amplitude
    // 2θ0 is longer by (2θ0)²/16 = 2.5e-7 than the linear theory's.
    let corrected = libration_period * (1.0 + theta0 * theta0 / 4.0);
    let rel_corrected = (measured - corrected).abs() / corrected;
    println!(
        "libration: measured period {measured} s, linear theory {libration_period} s, \
         relative error {rel:e} ({rel_corrected:e} against the amplitude-corrected period)"
    );
    assert!(rel < 1e-6, "libration period error {rel:e}");
    assert!(
        rel_corrected < 5e-8,
        "amplitude-corrected period error {rel_corrected:e}"
    );
}

/// Finite differences of the potential: with μ, the body size and the
/// distance of order one, every term (point mass, second order, J2) is
/// visible, and the generalized active forces of a free body equal
/// −∂V/∂(translation) and −∂V/∂(rotation angle about the body axes).
#[test]
fn force_and_torque_are_minus_the_gradient_of_the_potential() {
    let gravity = CentralGravity::new(5.0)
        .unwrap()
        .with_center(Vector3::new(-3.0, 1.0, 2.0))
        .unwrap()
        .with_j2(J2::new(0.05, 1.5).unwrap());
    let inertia = Matrix3::new(0.5, 0.05, -0.03, 0.05, 0.4, 0.02, -0.03, 0.02, 0.3);
    let body = Body::new("b", 2.0, Vector3::new(0.1, -0.2, 0.05), inertia).unwrap();
    let model = single_body(body, gravity);
    let mut ws = Workspace::new(&model);
    let att = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
    let q = [0.5, -0.4, 0.8, att.w, att.i, att.j, att.k];
    let potential = |ws: &mut Workspace, q: &[f64]| {
        model
            .kinematics(ws, 0.0, q, &[0.0; 6])
            .unwrap()
            .potential_energy()
            .unwrap()
    };
    let fr: Vec<f64> = model
        .dynamics(&mut ws, 0.0, &q, &[0.0; 6])
        .unwrap()
        .generalized_active_forces()
        .to_vec();
    let h = 1e-5;
    for i in 0..3 {
        let (mut qp, mut qm) = (q, q);
        qp[i] += h;
        qm[i] -= h;
        let d = -(potential(&mut ws, &qp) - potential(&mut ws, &qm)) / (2.0 * h);
        assert!(
            (fr[i] - d).abs() < 1e-8 * (1.0 + d.abs()),
            "F_{i}: {} vs {d}",
            fr[i]
        );
    }
    // u4..u6 are body-frame angular velocity components: their partial
    // angular velocities are the body axes, so F_r = −∂V/∂θ for the body
    // rotated by θ about its own axis (q ⊗ exp(θ e_i / 2)).
    for i in 0..3 {
        let rotated = |theta: f64| {
            let a = att
                * UnitQuaternion::from_axis_angle(
                    &nalgebra::Unit::new_unchecked(Vector3::ith(i, 1.0)),
                    theta,
                );
            [q[0], q[1], q[2], a.w, a.i, a.j, a.k]
        };
        let d = -(potential(&mut ws, &rotated(h)) - potential(&mut ws, &rotated(-h))) / (2.0 * h);
        assert!(
            (fr[3 + i] - d).abs() < 1e-8 * (1.0 + d.abs()),
            "F_{}: {} vs {d}",
            4 + i,
            fr[3 + i]
        );
    }
}

/// The gradient torque of a body 7e6 m from the centre, evaluated (a) with
/// the centre at the inertial origin and (b) in a frame centred near the
/// body (the same configuration shifted by −r0), agrees to 1e-12 relative,
/// and with the closed form 3μ/(2r³)(I_x − I_z) sin 2α for a body pitched by
/// α in the plane of its x and z principal axes.
#[test]
fn gradient_torque_keeps_its_digits_far_from_the_origin() {
    let (ix, iy, iz) = (12.0, 9.0, 4.0);
    let body = || {
        Body::new(
            "sat",
            50.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(ix, iy, iz)),
        )
        .unwrap()
    };
    let r0 = Vector3::new(7.0e6, 0.0, 0.0);
    let alpha = 0.3;
    // Body x axis rotated by α about e2 away from the radial (e1) direction.
    let att = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), alpha);
    let near = Vector3::new(0.1, 0.0, 0.3);
    let eval = |gravity: CentralGravity, p: Vector3<f64>| {
        let model = single_body(body(), gravity);
        let mut ws = Workspace::new(&model);
        let q = [p.x, p.y, p.z, att.w, att.i, att.j, att.k];
        let kin = model.kinematics(&mut ws, 0.0, &q, &[0.0; 6]).unwrap();
        let root = model.body_ids().next().unwrap();
        gravity.body_load(&kin, root).unwrap()
    };
    let (_, t_far, _) = eval(CentralGravity::default(), r0 + near);
    let (_, t_near, _) = eval(CentralGravity::default().with_center(-r0).unwrap(), near);
    let rel = (t_far - t_near).norm() / t_near.norm();
    assert!(rel < 1e-12, "far {t_far:?} vs near {t_near:?}: {rel:e}");
    let r = (r0 + near).norm();
    // In body components r̂ = (cos φ, 0, sin φ) with φ = α + β (β the tilt
    // of r̂ from e1 by `near`), so r̂ × I r̂ = (0, (I_x − I_z) sin φ cos φ, 0).
    let closed =
        1.5 * EARTH_MU / (r * r * r) * (ix - iz) * (2.0 * (alpha + (near.z / r).atan())).sin();
    let rel_closed = (t_far.y - closed).abs() / closed.abs();
    assert!(
        rel_closed < 1e-12,
        "torque {} vs closed form {closed}: {rel_closed:e}",
        t_far.y
    );
}

/// A free rigid body with no forces and no rotation, translating at 7.5 km/s
/// (an orbital speed), must have zero angular acceleration. The
/// velocity-product wrench `v ×* (I v)` formed as written leaves
/// `v × (m v)` ≈ m |v|² ε ≈ 1e-8 N m of spurious torque (1e-8 rad/s² here);
/// the core leaves that term out (`Inertia::bias_force`), on both paths.
#[test]
fn free_body_at_orbital_speed_has_no_spurious_angular_acceleration() {
    let inertia = Matrix3::from_diagonal(&Vector3::new(3.0, 3.5, 1.0));
    let model = single_body(
        Body::new("sat", 10.0, Vector3::zeros(), inertia).unwrap(),
        CentralGravity::new(1e-300)
            .unwrap()
            .with_gradient(GravityGradient::Off),
    );
    let att = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1);
    let q = [7e6, 1.0, 2.0, att.w, att.i, att.j, att.k];
    let u = [0.1, 7545.123456, 2263.5370368, 0.0, 0.0, 0.0];
    for method in [
        kane::ForwardDynamics::MassMatrix,
        kane::ForwardDynamics::ArticulatedBody,
    ] {
        let model = model.clone().with_forward_dynamics(method);
        let mut ws = Workspace::new(&model);
        let mut udot = [0.0; 6];
        model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
        let alpha = Vector3::new(udot[3], udot[4], udot[5]).norm();
        assert!(
            alpha < 1e-15,
            "{method:?}: spurious angular acceleration {alpha:e} rad/s²"
        );
    }
}

const FIELD_TOL: f64 = 1e-10;

/// A random free-floating tree (every 1-DOF joint free) in a strong central
/// field: μ = 100 m³/s², centre 10 m from the root, so that the tidal
/// forces and gravity-gradient torques are a sizeable part of the motion.
/// Returns the model and y0 (the root given the circular speed on top of
/// its random velocity).
fn tree_in_field(spec: &spec::SystemSpec, gravity: CentralGravity) -> (Model, Vec<f64>) {
    let mut parts = spec::parts(spec);
    let v_circ = (gravity.mu() / 10.0).sqrt();
    parts[0].u[1] += v_circ;
    let mut b = ModelBuilder::new();
    let mut ids = Vec::new();
    let (mut q, mut u) = (Vec::new(), Vec::new());
    for p in parts {
        let parent = match p.parent {
            None => Parent::Ground,
            Some(i) => Parent::Body(ids[i]),
        };
        ids.push(b.add_body(p.body, parent, p.joint).unwrap());
        q.extend(p.q);
        u.extend(p.u);
    }
    b.add_force(gravity);
    let model = b.build().unwrap();
    q.extend(u);
    (model, q)
}

/// Largest drifts of T + V, of the angular momentum about the centre c and
/// of its polar component, with their scales (max T + max |V|, and the
/// largest Σ_k |m_k (r_k − c) × v_k| + |I_k ω_k|).
fn field_drifts(model: &Model, sol: &Solution, c: Vector3<f64>) -> [f64; 5] {
    let mut ws = Workspace::new(model);
    let nq = model.nq();
    let (mut e0, mut h0) = (None, None);
    let (mut de, mut dh, mut dhz, mut e_scale, mut h_scale) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (t, y) in sol.iter() {
        let kin = model.kinematics(&mut ws, t, &y[..nq], &y[nq..]).unwrap();
        let (tk, v) = (kin.kinetic_energy(), kin.potential_energy().unwrap());
        let h = kin.angular_momentum_about(&c);
        let e = tk + v;
        let e0 = *e0.get_or_insert(e);
        let h0 = *h0.get_or_insert(h);
        de = de.max((e - e0).abs());
        dh = dh.max((h - h0).norm());
        dhz = dhz.max((h.z - h0.z).abs());
        e_scale = e_scale.max(tk.abs() + v.abs());
        let mut hs = 0.0;
        for b in model.body_ids() {
            let body = model.body(b).unwrap();
            let r = kin.rotation(b).unwrap();
            let i_w = r.matrix() * body.inertia() * r.matrix().transpose();
            hs += (body.mass()
                * (kin.center_of_mass(b).unwrap() - c).cross(&kin.velocity(b).unwrap()))
            .norm()
                + (i_w * kin.angular_velocity(b).unwrap()).norm();
        }
        h_scale = h_scale.max(hs);
    }
    [de, dh, dhz, e_scale, h_scale]
}

const UNDRIVEN: spec::Options = spec::Options {
    prescribed: false,
    min_links: 0,
    max_links: 4,
};

/// Bound factor: drift <= K · TOL · scale. The normalized drifts
/// `drift / (TOL · scale)` (printed with `--nocapture`) measured over the 24
/// cases of both properties: at most 1.6.
const K_FIELD: f64 = 20.0;

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 12,
        failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::Direct(
            concat!(env!("CARGO_MANIFEST_DIR"), "/proptest-regressions/gravity.txt"),
        ))),
        ..ProptestConfig::default()
    })]

    /// Point mass + gravity gradient: T + V and the angular momentum about
    /// the centre are constants of the model; the integration keeps them to
    /// its tolerance.
    #[test]
    fn random_trees_conserve_energy_and_angular_momentum_about_the_centre(
        spec in spec::system(UNDRIVEN),
    ) {
        let c = Vector3::new(-10.0, 0.0, 0.0);
        let gravity = CentralGravity::new(100.0).unwrap().with_center(c).unwrap();
        let (model, y0) = tree_in_field(&spec, gravity);
        let sol = integrate(&model, &y0, 1.5, FIELD_TOL, FIELD_TOL, Output::Interval(0.1), vec![]);
        let [de, dh, _, es, hs] = field_drifts(&model, &sol, c);
        println!("normalized drifts: energy {:e}, angular momentum {:e}", de / (FIELD_TOL * es), dh / (FIELD_TOL * hs));
        prop_assert!(de <= K_FIELD * FIELD_TOL * es, "T + V drift {de:e}, scale {es:e}");
        prop_assert!(dh <= K_FIELD * FIELD_TOL * hs, "H_c drift {dh:e}, scale {hs:e}");
    }

    /// With J2 (pole e3 through the centre) the field is axisymmetric: T + V
    /// and the polar component of the angular momentum about the centre are
    /// conserved (the other components are not).
    #[test]
    fn with_j2_energy_and_polar_angular_momentum_are_conserved(
        spec in spec::system(UNDRIVEN),
    ) {
        let c = Vector3::new(-10.0, 0.0, 3.0);
        let gravity = CentralGravity::new(100.0).unwrap().with_center(c).unwrap()
            .with_j2(J2::new(0.05, 6.0).unwrap());
        let (model, y0) = tree_in_field(&spec, gravity);
        let sol = integrate(&model, &y0, 1.5, FIELD_TOL, FIELD_TOL, Output::Interval(0.1), vec![]);
        let [de, _, dhz, es, hs] = field_drifts(&model, &sol, c);
        println!("normalized drifts (J2): energy {:e}, polar angular momentum {:e}", de / (FIELD_TOL * es), dhz / (FIELD_TOL * hs));
        prop_assert!(de <= K_FIELD * FIELD_TOL * es, "T + V drift {de:e}, scale {es:e}");
        prop_assert!(dhz <= K_FIELD * FIELD_TOL * hs, "H_c·e3 drift {dhz:e}, scale {hs:e}");
    }
}

/// `Scenario::orbit`: the seed's position and attitude, the circular speed
/// perpendicular to r0 in the plane of r0 and the seed's velocity, one
/// Kepler period; invalid μ refused.
#[test]
fn orbit_scenario_is_the_seed_on_a_circular_orbit() {
    let seed = Scenario::seed();
    let orbit = Scenario::orbit(EARTH_MU).unwrap();
    let r0 = seed.initial_position;
    let v = orbit.initial_velocity;
    assert_eq!(orbit.initial_position, r0);
    assert_eq!(orbit.initial_orientation, seed.initial_orientation);
    assert_eq!(
        orbit.initial_angular_velocity,
        seed.initial_angular_velocity
    );
    assert!((v.norm() - (EARTH_MU / r0.norm()).sqrt()).abs() < 1e-9);
    assert!(v.dot(&r0).abs() < 1e-9 * v.norm() * r0.norm());
    // In the plane of r0 and the seed's velocity, on the seed's side.
    let normal = r0.cross(&seed.initial_velocity);
    assert!(v.dot(&normal).abs() < 1e-9 * v.norm() * normal.norm());
    assert!(v.dot(&seed.initial_velocity) > 0.0);
    let period = 2.0 * PI * (r0.norm().powi(3) / EARTH_MU).sqrt();
    assert!((orbit.t_end - period).abs() < 1e-9 * period);
    assert!((6949.0..6950.0).contains(&orbit.t_end));
    for mu in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(Scenario::orbit(mu).is_err());
    }
}

/// The robot in orbit for 300 s (prescribed arms, gradient torques): the
/// angular momentum about the Earth's centre is conserved, and
/// `with_force_elements` adding nothing is `SpaceRobot::new`.
#[test]
fn space_robot_in_orbit_conserves_angular_momentum_about_the_centre() {
    let params = SpaceRobotParams::default();
    let none = SpaceRobot::with_force_elements(&params, |_, _| Ok(())).unwrap();
    let plain = SpaceRobot::new(&params).unwrap();
    let s = Scenario::seed();
    let (mut a, mut b) = ([0.0; 6], [0.0; 6]);
    let (mut wa, mut wb) = (Workspace::new(none.model()), Workspace::new(plain.model()));
    none.model()
        .udot(&mut wa, 2.0, &s.initial_q(), &s.initial_u(), &mut a)
        .unwrap();
    plain
        .model()
        .udot(&mut wb, 2.0, &s.initial_q(), &s.initial_u(), &mut b)
        .unwrap();
    assert_eq!(a, b);

    let robot = SpaceRobot::with_force_elements(&params, |b, _| {
        b.add_force(CentralGravity::earth());
        Ok(())
    })
    .unwrap();
    let model = robot.model();
    let orbit = Scenario::orbit(EARTH_MU).unwrap();
    let sol = integrate(
        model,
        &orbit.initial_state(),
        300.0,
        1e-10,
        1e-10,
        Output::Interval(10.0),
        vec![],
    );
    let mut ws = Workspace::new(model);
    let nq = model.nq();
    let mut h0 = None;
    let mut drift = 0.0f64;
    for (t, y) in sol.iter() {
        let kin = model.kinematics(&mut ws, t, &y[..nq], &y[nq..]).unwrap();
        let h = kin.angular_momentum_about(&Vector3::zeros());
        let h0 = *h0.get_or_insert(h);
        drift = drift.max((h - h0).norm() / h0.norm());
    }
    println!("robot in orbit, 300 s: H about the centre drifts by {drift:e} relative");
    // Measured 6e-15.
    assert!(drift < 1e-13, "H about the centre drifted by {drift:e}");
}

/// Invalid parameters and a body at the centre are errors naming the cause.
#[test]
fn invalid_gravity_inputs_are_refused() {
    assert!(CentralGravity::new(0.0).is_err());
    assert!(CentralGravity::new(f64::NAN).is_err());
    assert!(
        CentralGravity::earth()
            .with_center(Vector3::new(0.0, f64::INFINITY, 0.0))
            .is_err()
    );
    assert!(J2::new(f64::NAN, 1.0).is_err());
    assert!(J2::new(1e-3, 0.0).is_err());
    let model = single_body(
        Body::sphere("ball", 1.0, 0.1).unwrap(),
        CentralGravity::earth(),
    );
    let mut ws = Workspace::new(&model);
    let mut udot = [0.0; 6];
    let err = model
        .udot(
            &mut ws,
            0.0,
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            &[0.0; 6],
            &mut udot,
        )
        .unwrap_err();
    assert!(err.to_string().contains("ball"), "{err}");
}
