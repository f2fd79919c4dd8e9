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
use kane::{Body, Joint, Model, ModelBuilder, Parent, Workspace};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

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
        assert!(rel < 1e-12, "offset {offset} m: {got:?} vs {want:?}: {rel:e}");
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

#[test]
fn probe_terms() {
    let s = state();
    for offset in [0.1, 0.21, 0.3] {
        // (a) gravity only: satellite at rest translationally (v_c = 0)
        let mut s0 = state();
        s0.v_c = Vector3::zeros();
        let model = satellite(offset);
        let (q, u) = q_u(&s0, offset, 1.0);
        let got = angular_acceleration(&model, &q, &u);
        let want = euler_reference(&s0);
        let ra = (got - want).norm() / want.norm();
        // (b) velocity only: negligible gravity
        let body = Body::new("sat", MASS, com(offset), inertia()).unwrap();
        let mut b = ModelBuilder::new();
        b.add_body(body, Parent::Ground, Joint::free("float")).unwrap();
        b.add_force(CentralGravity::new(1e-300).unwrap());
        let m2 = b.build().unwrap();
        let (q, u) = q_u(&s, offset, 1.0);
        let got = angular_acceleration(&m2, &q, &u);
        let i = inertia();
        let want = i.lu().solve(&(-s.w_b.cross(&(i * s.w_b)))).unwrap();
        let rb = (got - want).norm() / want.norm();
        eprintln!("offset {offset}: gravity-only {ra:.2e}, velocity-only {rb:.2e} (|alpha| {:.2e})", want.norm());
    }
}
