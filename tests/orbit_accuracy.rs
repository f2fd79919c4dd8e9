//! Orbit-grade accuracy of a rigid satellite whose body origin is off its
//! mass centre (issue 20, point 10): at orbital speed (7.5 km/s) and 6,900 km
//! from the Earth's centre, the angular acceleration must agree with Euler's
//! equations about the mass centre with the MacCullagh gravity-gradient
//! torque, whatever the origin's offset.
//!
//! Reference (independent of the code under test): Euler's equations in
//! body components about the mass centre C,
//! `I_C ω̇ = T − ω × I_C ω`, `T = 3μ/r⁵ r_b × I_C r_b`, with `r_b` the
//! body-frame components of the vector from the Earth's centre to C
//! (Hughes, *Spacecraft Attitude Dynamics*, 1986, §8.1). The
//! translational motion does not enter it: the satellite's velocity only
//! sets the state's speeds.

use kane::gravity::{CentralGravity, EARTH_MU};
use kane::ode::{Dop853, Dop853Options, Integrator, Output, Tolerances};
use kane::{Body, Joint, Model, ModelBuilder, MultibodySystem, Parent, Workspace};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use serde_json::Value;

const MASS: f64 = 830.0;
const RADIUS: f64 = 6.9e6;

/// A general (non-diagonal) central inertia, kg m².
fn inertia() -> Matrix3<f64> {
    Matrix3::new(
        410.0, 12.5, -31.0, //
        12.5, 655.0, 18.0, //
        -31.0, 18.0, 905.0,
    )
}

/// The mass centre in body components: `offset` m from the origin.
fn com(offset: f64) -> Vector3<f64> {
    Vector3::new(0.6, -0.48, 0.64) * offset
}

fn satellite(offset: f64) -> Model {
    let body = Body::new("sat", MASS, com(offset), inertia()).unwrap();
    let mut b = ModelBuilder::new();
    b.add_body(body, Parent::Ground, Joint::free("float"))
        .unwrap();
    b.add_force(CentralGravity::earth());
    b.build().unwrap()
}

/// Attitude, the mass centre's position and velocity (circular speed, an
/// inclined orbit) and the angular velocity (body components).
struct State {
    att: UnitQuaternion<f64>,
    r_c: Vector3<f64>,
    v_c: Vector3<f64>,
    w_b: Vector3<f64>,
}

fn state() -> State {
    let r_hat = Vector3::new(0.6, -0.3, 0.742).normalize();
    let along = Vector3::new(0.2, 0.9, 0.1).cross(&r_hat).normalize();
    let v_circ = (EARTH_MU / RADIUS).sqrt();
    State {
        att: UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1),
        r_c: r_hat * RADIUS,
        v_c: along * v_circ,
        w_b: Vector3::new(2.0e-4, -1.1e-3, 6.0e-4),
    }
}

/// The model's (q, u) of the state: the origin at `r_c − R c`, moving at
/// `v_c − ω × R c`.
fn q_u(s: &State, offset: f64, quat_scale: f64) -> ([f64; 7], [f64; 6]) {
    let c_e = s.att * com(offset);
    let w_e = s.att * s.w_b;
    let p = s.r_c - c_e;
    let v = s.v_c - w_e.cross(&c_e);
    let a = s.att.quaternion().coords * quat_scale;
    (
        [p.x, p.y, p.z, a.w, a.x, a.y, a.z],
        [v.x, v.y, v.z, s.w_b.x, s.w_b.y, s.w_b.z],
    )
}

/// Euler's equations about the mass centre with the MacCullagh torque.
fn euler_reference(s: &State) -> Vector3<f64> {
    let i = inertia();
    let r_b = s.att.inverse_transform_vector(&s.r_c);
    let r = r_b.norm();
    let torque = r_b.cross(&(i * r_b)) * (3.0 * EARTH_MU / r.powi(5));
    let gyro = s.w_b.cross(&(i * s.w_b));
    i.lu().solve(&(torque - gyro)).unwrap()
}

fn angular_acceleration(model: &Model, q: &[f64; 7], u: &[f64; 6]) -> Vector3<f64> {
    let mut ws = Workspace::new(model);
    let mut udot = [0.0; 6];
    model.udot(&mut ws, 0.0, q, u, &mut udot).unwrap();
    Vector3::new(udot[3], udot[4], udot[5])
}

#[test]
fn angular_acceleration_matches_euler_about_the_mass_centre_for_any_origin_offset() {
    let s = state();
    let want = euler_reference(&s);
    for offset in [0.0, 0.1, 0.21, 0.3] {
        let model = satellite(offset);
        let (q, u) = q_u(&s, offset, 1.0);
        let got = angular_acceleration(&model, &q, &u);
        let rel = (got - want).norm() / want.norm();
        eprintln!("offset {offset} m: dω/dt relative error {rel:.2e}");
        assert!(
            rel < 1e-12,
            "offset {offset} m: {got:?} vs {want:?}: {rel:e}"
        );
    }
}

#[test]
fn scaling_the_quaternion_does_not_change_the_angular_acceleration() {
    let s = state();
    for offset in [0.0, 0.21] {
        let model = satellite(offset);
        let (q, u) = q_u(&s, offset, 1.0);
        let (q_scaled, _) = q_u(&s, offset, 1.0 + 1e-6);
        let a = angular_acceleration(&model, &q, &u);
        let b = angular_acceleration(&model, &q_scaled, &u);
        let rel = (a - b).norm() / a.norm();
        eprintln!("offset {offset} m: quaternion scaled by 1 + 1e-6 changes dω/dt by {rel:.2e}");
        assert!(rel < 1e-13, "offset {offset} m: {rel:e}");
    }
}

/// The reference of `scripts/satellite_attitude_reference.py` (SciPy's
/// DOP853 on Newton-Euler about the mass centre, see the script).
fn reference() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/satellite_attitude_reference.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

fn quat(v: &Value) -> UnitQuaternion<f64> {
    let c = |i: usize| v[i].as_f64().unwrap();
    UnitQuaternion::from_quaternion(Quaternion::new(c(0), c(1), c(2), c(3)))
}

/// The attitude error (rad) of the model integrated by DOP853 at `rtol`
/// against the reference, largest over the reference's nine times (two
/// orbits), for the body origin `offset` m off the mass centre.
fn attitude_error(reference: &Value, offset: f64, rtol: f64) -> f64 {
    // The reference's parameters are the test's.
    assert_eq!(reference["mass"].as_f64().unwrap(), MASS);
    for r in 0..3 {
        for c in 0..3 {
            assert_eq!(
                reference["inertia"][r][c].as_f64().unwrap(),
                inertia()[(r, c)]
            );
        }
    }
    let s = State {
        att: quat(&reference["q0"]),
        r_c: vec3(&reference["r0"]),
        v_c: vec3(&reference["v0"]),
        w_b: vec3(&reference["w0"]),
    };
    let model = satellite(offset);
    let (q, u) = q_u(&s, offset, 1.0);
    let y0: Vec<f64> = q.iter().chain(&u).copied().collect();
    let samples = reference["samples"].as_array().unwrap();
    let times: Vec<f64> = samples.iter().map(|x| x["t"].as_f64().unwrap()).collect();
    // Absolute tolerances scaled with rtol: positions, quaternion, velocity, rates.
    let k = rtol / 1e-13;
    let atol: Vec<f64> = [1e-6; 3]
        .iter()
        .chain(&[1e-15; 4])
        .chain(&[1e-9; 3])
        .chain(&[1e-18; 3])
        .map(|a| a * k)
        .collect();
    let mut stepper = Dop853::new(
        y0.len(),
        Dop853Options::with_tol(Tolerances {
            rtol,
            atol: atol.into(),
        }),
    )
    .unwrap();
    let mut sys = MultibodySystem::new(&model);
    let sol = Integrator::new()
        .output(Output::Times(times.clone()))
        .max_steps(10_000_000)
        .run(&mut sys, &mut stepper, 0.0, &y0, *times.last().unwrap())
        .unwrap();
    let mut worst = 0.0f64;
    for (i, sample) in samples.iter().enumerate() {
        let y = &sol.y[i * sol.dim..(i + 1) * sol.dim];
        let att = UnitQuaternion::from_quaternion(Quaternion::new(y[3], y[4], y[5], y[6]));
        worst = worst.max(att.angle_to(&quat(&sample["q"])));
    }
    worst
}

/// Two orbits at rtol 1e-13: the attitude within 1e-9 rad of the reference
/// whatever the origin's offset (the issue measured about 1e-7 rad with the
/// origin 0.1-0.3 m off the mass centre, from rtol 1e-10 to 3e-14).
#[test]
fn attitude_over_two_orbits_matches_the_newton_euler_reference() {
    let reference = reference();
    let self_difference = reference["self_difference_rad"].as_f64().unwrap();
    assert!(self_difference < 1e-11, "{self_difference:e}");
    for offset in [0.0, 0.1, 0.21, 0.3] {
        let err = attitude_error(&reference, offset, 1e-13);
        eprintln!("offset {offset} m, rtol 1e-13: attitude error {err:.2e} rad");
        assert!(err < 1e-9, "offset {offset} m: {err:e} rad");
    }
}

/// The error falls with the tolerance for an off-centre origin as for one
/// at the mass centre (the symptom was a floor near 1e-7 rad).
#[test]
fn attitude_error_falls_with_the_tolerance_off_the_mass_centre() {
    let reference = reference();
    for offset in [0.0, 0.3] {
        let loose = attitude_error(&reference, offset, 1e-10);
        let tight = attitude_error(&reference, offset, 1e-12);
        eprintln!("offset {offset} m: rtol 1e-10 {loose:.2e} rad, rtol 1e-12 {tight:.2e} rad");
        assert!(
            tight < 1e-9 && tight < loose,
            "offset {offset} m: {loose:e} -> {tight:e}"
        );
    }
}

/// A free-floating tree in orbit: the satellite with a two-link arm (one
/// revolute, one ball joint) off its mass centre.
fn satellite_with_arm(offset: f64) -> Model {
    let mut b = ModelBuilder::new();
    let sat = b
        .add_body(
            Body::new("sat", MASS, com(offset), inertia()).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let link = |name: &str| {
        Body::solid_cylinder(name, 12.0, 0.05, 1.5, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.75, 0.0, 0.0))
            .unwrap()
    };
    let upper = b
        .add_body(
            link("upper"),
            sat,
            Joint::revolute("shoulder", Vector3::new(0.0, 0.6, 0.8))
                .with_parent_placement(nalgebra::Isometry3::translation(1.1, 0.2, -0.3)),
        )
        .unwrap();
    b.add_body(
        link("fore"),
        upper,
        Joint::spherical("elbow")
            .with_parent_placement(nalgebra::Isometry3::translation(1.5, 0.0, 0.0)),
    )
    .unwrap();
    b.add_force(CentralGravity::earth());
    b.build().unwrap()
}

/// A state of the arm model: the satellite at `state()`, the arm moving.
fn arm_state(model: &Model, offset: f64) -> (Vec<f64>, Vec<f64>) {
    let s = state();
    let (q6, u6) = q_u(&s, offset, 1.0);
    let mut q = model.neutral_q();
    q[..7].copy_from_slice(&q6);
    q[7] = 0.4;
    let elbow = UnitQuaternion::from_euler_angles(0.2, -0.3, 0.5);
    q[8..12].copy_from_slice(&[elbow.w, elbow.i, elbow.j, elbow.k]);
    let mut u = vec![0.0; model.nu()];
    u[..6].copy_from_slice(&u6);
    u[6] = 0.02;
    u[7..10].copy_from_slice(&[0.01, -0.03, 0.015]);
    (q, u)
}

/// Kane's equations do not change under a Galilean shift when no force
/// depends on velocity: the root's velocity changed by 7.5 km/s leaves du/dt
/// unchanged bit for bit (the dynamics are evaluated in a frame translating
/// with the root), on both forward-dynamics paths.
#[test]
fn du_dt_is_unchanged_bit_for_bit_by_a_galilean_shift_of_the_root() {
    for method in [
        kane::ForwardDynamics::MassMatrix,
        kane::ForwardDynamics::ArticulatedBody,
    ] {
        let model = satellite_with_arm(0.21).with_forward_dynamics(method);
        let (q, u) = arm_state(&model, 0.21);
        let mut shifted = u.clone();
        for (x, dv) in shifted[..3].iter_mut().zip([-7400.0, 1200.5, 310.25]) {
            *x += dv;
        }
        let mut ws = Workspace::new(&model);
        let (mut a, mut b) = (vec![0.0; model.nu()], vec![0.0; model.nu()]);
        model.udot(&mut ws, 0.0, &q, &u, &mut a).unwrap();
        model.udot(&mut ws, 0.0, &q, &shifted, &mut b).unwrap();
        assert_eq!(a, b, "{method:?}");
        // The views still report the absolute velocities.
        let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
        let root = model.body_ids().next().unwrap();
        let want = state().v_c;
        let got = kin.velocity(root).unwrap();
        assert!(
            (got - want).norm() < 1e-11 * want.norm(),
            "{got:?} vs {want:?}"
        );
    }
}

/// The mass-matrix and articulated-body paths agree on the arm model in
/// orbit to round-off of the small terms (both take gravity relative to the
/// free-falling frame), and the satellite's angular acceleration is the same
/// whatever the origin offset's effect on the rounding.
#[test]
fn both_paths_agree_in_orbit() {
    let mm = satellite_with_arm(0.3).with_forward_dynamics(kane::ForwardDynamics::MassMatrix);
    let aba = satellite_with_arm(0.3).with_forward_dynamics(kane::ForwardDynamics::ArticulatedBody);
    let (q, u) = arm_state(&mm, 0.3);
    let (mut a, mut b) = (vec![0.0; mm.nu()], vec![0.0; mm.nu()]);
    mm.udot(&mut Workspace::new(&mm), 0.0, &q, &u, &mut a)
        .unwrap();
    aba.udot(&mut Workspace::new(&aba), 0.0, &q, &u, &mut b)
        .unwrap();
    // Translation rates ~ 8.4 m/s² (the field), rotation rates ~ 1e-4.
    for r in 0..3 {
        assert!(
            (a[r] - b[r]).abs() < 1e-14 * a[r].abs().max(1.0),
            "speed {r}: {} vs {}",
            a[r],
            b[r]
        );
    }
    for r in 3..mm.nu() {
        let scale = a[3..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(
            (a[r] - b[r]).abs() < 1e-12 * scale,
            "speed {r}: {} vs {}",
            a[r],
            b[r]
        );
    }
}

/// The dynamics view reports the whole forces although the solve took the
/// field relative to the free-falling frame: Kane's equations
/// `F + F* = 0` hold with its `F` and `F*`, and `F` is the generalized
/// force of the whole field (the same as through the constrained
/// equations with no constraint, which do not use the frame).
#[test]
fn the_dynamics_view_reports_the_whole_forces_in_orbit() {
    let model = satellite_with_arm(0.21);
    let (q, u) = arm_state(&model, 0.21);
    let mut ws = Workspace::new(&model);
    let dynamics = model.dynamics(&mut ws, 0.0, &q, &u).unwrap();
    let f = dynamics.generalized_active_forces().to_vec();
    let mut fstar = vec![0.0; model.nu()];
    dynamics
        .generalized_inertia_forces(dynamics.udot(), &mut fstar)
        .unwrap();
    let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e3, "the weight is in F: {scale}");
    for r in 0..model.nu() {
        assert!(
            (f[r] + fstar[r]).abs() < 1e-12 * scale,
            "speed {r}: F {} F* {}",
            f[r],
            fstar[r]
        );
    }
    let set = kane::constraints::ConstraintSet::new(&model, vec![]).unwrap();
    let mut cws = kane::constraints::ConstraintWorkspace::new(&model, &set).unwrap();
    let eval = set.evaluate(&model, &mut cws, 0.0, &q, &u).unwrap();
    for (r, (a, b)) in f.iter().zip(eval.generalized_active_forces()).enumerate() {
        assert!((a - b).abs() < 1e-12 * scale, "speed {r}: {a} vs {b}");
    }
}

/// Drive forces of a prescribed joint in orbit: the view's (frame solve,
/// field restored) against the constrained equations' with no constraint
/// (no frame), and both paths' du/dt the same to round-off.
#[test]
fn drive_forces_in_orbit_agree_with_the_path_without_the_frame() {
    let mut b = ModelBuilder::new();
    let sat = b
        .add_body(
            Body::new("sat", MASS, com(0.21), inertia()).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    b.add_body(
        Body::slender_rod("arm", 20.0, 2.0, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(1.0, 0.0, 0.0))
            .unwrap(),
        sat,
        Joint::revolute("drive", Vector3::z())
            .with_parent_placement(nalgebra::Isometry3::translation(1.0, 0.0, 0.0))
            .prescribed(kane::motion::Sinusoid::new(0.3, 0.05)),
    )
    .unwrap();
    b.add_force(CentralGravity::earth());
    let model = b.build().unwrap();
    let s = state();
    let (q, u) = q_u(&s, 0.21, 1.0);
    let mut ws = Workspace::new(&model);
    let dynamics = model.dynamics(&mut ws, 3.0, &q, &u).unwrap();
    let tau = dynamics.drive_forces()[0].force;
    let udot_tree = dynamics.udot().to_vec();
    let set = kane::constraints::ConstraintSet::new(&model, vec![]).unwrap();
    let mut cws = kane::constraints::ConstraintWorkspace::new(&model, &set).unwrap();
    let eval = set.evaluate(&model, &mut cws, 3.0, &q, &u).unwrap();
    let tau_c = eval.drive_forces().unwrap()[0].force;
    // The arm's inertia torque ~ 27 kg m² x 1e-4 rad/s²; the frame-free
    // path keeps ~1e-13 N m of round-off from the weight's moment.
    assert!(
        (tau - tau_c).abs() < 1e-9 * tau.abs().max(1e-4),
        "{tau} vs {tau_c}"
    );
    assert!(tau.abs() > 1e-6, "{tau}");
    for (r, (a, b)) in udot_tree.iter().zip(eval.udot()).enumerate() {
        assert!(
            (a - b).abs() < 1e-9 * a.abs().max(1e-6),
            "speed {r}: {a} vs {b}"
        );
    }
}

/// A second tree on the ground beside the free satellite (body 0) sees the
/// ground moving in the computation frame and the whole field: each tree's
/// du/dt is the same as in a model of its own.
#[test]
fn a_second_tree_on_the_ground_is_unaffected_by_the_frame() {
    // The hinge 12 m from the satellite (far bodies lose digits to the
    // lever arm about the computation origin, frame or no frame).
    let hinge = state().r_c + Vector3::new(7.0, -9.0, 3.5);
    let pendulum = |b: &mut ModelBuilder| {
        b.add_body(
            Body::solid_cylinder("bob", 3.0, 0.1, 0.8, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.4, 0.0, 0.0))
                .unwrap(),
            Parent::Ground,
            Joint::revolute("hinge", Vector3::new(0.0, 0.6, 0.8))
                .with_parent_placement(nalgebra::Isometry3::translation(hinge.x, hinge.y, hinge.z)),
        )
        .unwrap();
    };
    let mut b = ModelBuilder::new();
    b.add_body(
        Body::new("sat", MASS, com(0.21), inertia()).unwrap(),
        Parent::Ground,
        Joint::free("float"),
    )
    .unwrap();
    pendulum(&mut b);
    b.add_force(CentralGravity::earth());
    let both = b.build().unwrap();
    let mut b = ModelBuilder::new();
    pendulum(&mut b);
    b.add_force(CentralGravity::earth());
    let alone = b.build().unwrap();

    let s = state();
    let (q6, u6) = q_u(&s, 0.21, 1.0);
    let (qp, up) = (0.7, 0.35);
    let q: Vec<f64> = q6.iter().copied().chain([qp]).collect();
    let u: Vec<f64> = u6.iter().copied().chain([up]).collect();
    let mut a = vec![0.0; 7];
    both.udot(&mut Workspace::new(&both), 0.0, &q, &u, &mut a)
        .unwrap();
    let mut p = [0.0];
    alone
        .udot(&mut Workspace::new(&alone), 0.0, &[qp], &[up], &mut p)
        .unwrap();
    // The pendulum's inertia about the satellite's origin (12 m away,
    // m d² ≈ 430 kg m²) against its 0.6 kg m² about the hinge: the mass
    // matrix keeps ε · 430 / 0.6 ≈ 1e-13 of the pendulum's rate.
    assert!(
        (a[6] - p[0]).abs() < 1e-12 * p[0].abs(),
        "{} vs {}",
        a[6],
        p[0]
    );
    let sat = satellite(0.21);
    let mut b6 = [0.0; 6];
    sat.udot(&mut Workspace::new(&sat), 0.0, &q6, &u6, &mut b6)
        .unwrap();
    for r in 0..6 {
        assert!(
            (a[r] - b6[r]).abs() <= 1e-15 * b6[r].abs().max(1e-6),
            "speed {r}: {} vs {}",
            a[r],
            b6[r]
        );
    }
}
