//! Central gravity against closed forms written independently of
//! `src/gravity.rs`, at a state off the equator where J2 and the
//! gravity-gradient torque are both non-zero: the J2 acceleration in its
//! Cartesian form, the gravity-gradient torque in Euler's principal-axis form,
//! and the builder switches (`with_j2`, `without_j2`, `with_gradient`) that a
//! conservation test cannot see (energy and polar angular momentum are
//! conserved with or without J2, with or without the gradient torque).
//!
//! References: the J2 acceleration
//! `a = −μ r/r³ − (3/2) J2 μ Re²/r⁵ [(1 − 5 z²/r²) x, (1 − 5 z²/r²) y, (3 − 5 z²/r²) z]`
//! (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.,
//! 2013, §8.6; Montenbruck & Gill, *Satellite Orbits*, 2000, §3.2, the n = 2
//! zonal term); the gravity-gradient torque in principal axes
//! `T = 3μ/r³ ((C − B) c2 c3, (A − C) c3 c1, (B − A) c1 c2)` with `c` the
//! body-frame unit vector along the radius (Hughes, *Spacecraft Attitude
//! Dynamics*, 1986, §8.1; Wie, *Space Vehicle Dynamics and Control*, 2008,
//! §6.4).

use kane::gravity::{
    CentralGravity, EARTH_EQUATORIAL_RADIUS, EARTH_J2, EARTH_MU, GravityGradient, J2,
};
use kane::{Body, Joint, Model, ModelBuilder, Parent, Workspace};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Principal moments of the test satellite (kg m²), all different so that
/// every component of the gradient torque is non-zero.
const MOMENTS: [f64; 3] = [400.0, 650.0, 900.0];
const MASS: f64 = 830.0;

/// A free satellite with its mass centre at the body origin.
fn satellite(gravity: CentralGravity) -> Model {
    let body = Body::new(
        "sat",
        MASS,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::from(MOMENTS)),
    )
    .unwrap();
    let mut b = ModelBuilder::new();
    b.add_body(body, Parent::Ground, Joint::free("float"))
        .unwrap();
    b.add_force(gravity);
    b.build().unwrap()
}

/// 7000 km from the centre at latitude ≈ 48° (z/r = 0.74), and an attitude
/// with no principal axis along the radius.
fn state() -> (Vector3<f64>, UnitQuaternion<f64>) {
    let r = Vector3::new(0.6, -0.3, 0.742).normalize() * 7.0e6;
    let att = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
    (r, att)
}

/// du/dt of the satellite at rest at `state()` (u: velocity in E, then the
/// angular velocity in body components).
fn udot(model: &Model) -> [f64; 6] {
    let (r, att) = state();
    let q = [r.x, r.y, r.z, att.w, att.i, att.j, att.k];
    let mut ws = Workspace::new(model);
    let mut out = [0.0; 6];
    model.udot(&mut ws, 0.0, &q, &[0.0; 6], &mut out).unwrap();
    out
}

/// The point-mass plus J2 acceleration in Vallado's Cartesian form.
fn j2_acceleration(r: &Vector3<f64>, j2: f64, re: f64) -> Vector3<f64> {
    let rn = r.norm();
    let s2 = (r.z / rn).powi(2);
    let k = -EARTH_MU / rn.powi(3);
    let p = 1.5 * j2 * (re / rn).powi(2);
    Vector3::new(
        k * r.x * (1.0 - p * (5.0 * s2 - 1.0)),
        k * r.y * (1.0 - p * (5.0 * s2 - 1.0)),
        k * r.z * (1.0 - p * (5.0 * s2 - 3.0)),
    )
}

/// The point-mass acceleration alone.
fn point_mass_acceleration(r: &Vector3<f64>) -> Vector3<f64> {
    -r * (EARTH_MU / r.norm().powi(3))
}

/// Euler's equations at rest, `ω̇_i = T_i / I_i`, with the principal-axis
/// gravity-gradient torque.
fn gradient_angular_acceleration(r: &Vector3<f64>, att: &UnitQuaternion<f64>) -> Vector3<f64> {
    let c = att.inverse_transform_vector(&r.normalize());
    let [a, b, cc] = MOMENTS;
    let k = 3.0 * EARTH_MU / r.norm().powi(3);
    Vector3::new(
        k * (cc - b) * c.y * c.z / a,
        k * (a - cc) * c.z * c.x / b,
        k * (b - a) * c.x * c.y / cc,
    )
}

fn linear(u: &[f64; 6]) -> Vector3<f64> {
    Vector3::new(u[0], u[1], u[2])
}

fn angular(u: &[f64; 6]) -> Vector3<f64> {
    Vector3::new(u[3], u[4], u[5])
}

/// Relative error of `got` against `want`.
fn rel(got: &Vector3<f64>, want: &Vector3<f64>) -> f64 {
    (got - want).norm() / want.norm()
}

#[test]
fn j2_acceleration_off_the_equator_matches_the_cartesian_closed_form() {
    // Catches `with_j2` dropping its field: the J2 part is 1.2e-3 of the
    // point-mass acceleration here, the tolerance 1e-12. The gradient force
    // (the MacCullagh term) is below 1e-13 relative and is switched off to
    // compare with the point-mass formula alone.
    let model = satellite(
        CentralGravity::earth()
            .with_gradient(GravityGradient::Off)
            .with_j2(J2::earth()),
    );
    let (r, _) = state();
    let want = j2_acceleration(&r, EARTH_J2, EARTH_EQUATORIAL_RADIUS);
    let got = linear(&udot(&model));
    let e = rel(&got, &want);
    assert!(e < 1e-12, "J2 acceleration: {got:?} vs {want:?} ({e:e})");
    // The J2 part is large enough to be seen.
    let j2_part = rel(&point_mass_acceleration(&r), &want);
    assert!(j2_part > 1e-4, "{j2_part:e}");
}

#[test]
fn j2_with_other_coefficients_matches_the_closed_form() {
    // A made-up oblate body (J2 = 0.05, Re = 6.5e6 m): the coefficient and the
    // radius both enter, with their own exponents.
    let (j2, re) = (0.05, 6.5e6);
    let model = satellite(
        CentralGravity::earth()
            .with_gradient(GravityGradient::Off)
            .with_j2(J2::new(j2, re).unwrap()),
    );
    let (r, _) = state();
    let want = j2_acceleration(&r, j2, re);
    let e = rel(&linear(&udot(&model)), &want);
    assert!(e < 1e-12, "{e:e}");
}

#[test]
fn j2_potential_matches_the_zonal_closed_form() {
    // V = −μ m / r + μ m J2 Re² / (2 r³) (3 sin²φ − 1) (the n = 2 zonal term),
    // from `body_load` at the same state.
    let gravity = CentralGravity::earth()
        .with_gradient(GravityGradient::Off)
        .with_j2(J2::earth());
    let model = satellite(gravity);
    let (r, att) = state();
    let q = [r.x, r.y, r.z, att.w, att.i, att.j, att.k];
    let mut ws = Workspace::new(&model);
    let kin = model.kinematics(&mut ws, 0.0, &q, &[0.0; 6]).unwrap();
    let body = model.body_ids().next().unwrap();
    let (force, torque, v) = gravity.body_load(&kin, body).unwrap();
    let rn = r.norm();
    let s2 = (r.z / rn).powi(2);
    let want = -EARTH_MU * MASS / rn
        + EARTH_MU * MASS * EARTH_J2 * EARTH_EQUATORIAL_RADIUS.powi(2) / (2.0 * rn.powi(3))
            * (3.0 * s2 - 1.0);
    assert!(((v - want) / want).abs() < 1e-14, "{v} vs {want}");
    let f_want = j2_acceleration(&r, EARTH_J2, EARTH_EQUATORIAL_RADIUS) * MASS;
    assert!(rel(&force, &f_want) < 1e-13);
    assert_eq!(torque, Vector3::zeros());
}

#[test]
fn without_j2_restores_the_point_mass_field() {
    // Catches `without_j2` keeping the term: after with_j2 then without_j2
    // the acceleration is the point mass's to 1e-12 (J2 would be 1.2e-3).
    let model = satellite(
        CentralGravity::earth()
            .with_gradient(GravityGradient::Off)
            .with_j2(J2::earth())
            .without_j2(),
    );
    let (r, _) = state();
    let e = rel(&linear(&udot(&model)), &point_mass_acceleration(&r));
    assert!(e < 1e-12, "{e:e}");
    assert_eq!(
        CentralGravity::earth()
            .with_j2(J2::earth())
            .without_j2()
            .j2(),
        None
    );
}

#[test]
fn gravity_gradient_torque_off_the_equator_matches_eulers_principal_axis_form() {
    // The default includes the second-order term: at rest the angular
    // acceleration is Euler's T_i / I_i with Hughes's torque, 1.8e-6 rad/s²
    // here, each component non-zero.
    let model = satellite(CentralGravity::earth());
    let (r, att) = state();
    let want = gradient_angular_acceleration(&r, &att);
    assert!(want.iter().all(|w| w.abs() > 1e-7), "{want:?}");
    let u = udot(&model);
    let e = rel(&angular(&u), &want);
    assert!(e < 1e-12, "{:?} vs {want:?} ({e:e})", angular(&u));
    // The translational part stays the point mass's (the MacCullagh force is
    // O((ρ/r)²) = 1e-14 relative).
    assert!(rel(&linear(&u), &point_mass_acceleration(&r)) < 1e-12);
}

#[test]
fn gradient_off_gives_no_torque_and_gradient_on_restores_it() {
    // Catches `with_gradient` dropping its field both ways: Off must remove
    // the torque exactly, SecondOrder (after Off) must bring it back.
    let off = satellite(CentralGravity::earth().with_gradient(GravityGradient::Off));
    let u = udot(&off);
    assert_eq!(angular(&u), Vector3::zeros(), "gradient Off: {u:?}");
    let (r, att) = state();
    assert!(rel(&linear(&u), &point_mass_acceleration(&r)) < 1e-14);
    let on = satellite(
        CentralGravity::earth()
            .with_gradient(GravityGradient::Off)
            .with_gradient(GravityGradient::SecondOrder),
    );
    let want = gradient_angular_acceleration(&r, &att);
    assert!(rel(&angular(&udot(&on)), &want) < 1e-12);
    assert_eq!(
        CentralGravity::earth()
            .with_gradient(GravityGradient::Off)
            .gradient(),
        GravityGradient::Off
    );
}

#[test]
fn j2_and_gradient_together_superpose() {
    // Both terms at once: J2 on the translation, the gradient on the rotation.
    let model = satellite(CentralGravity::earth().with_j2(J2::earth()));
    let (r, att) = state();
    let u = udot(&model);
    assert!(
        rel(
            &linear(&u),
            &j2_acceleration(&r, EARTH_J2, EARTH_EQUATORIAL_RADIUS)
        ) < 1e-12
    );
    assert!(rel(&angular(&u), &gradient_angular_acceleration(&r, &att)) < 1e-12);
}

#[test]
fn accessors_report_the_parameters_given() {
    // Catches `J2::j2` and the other accessors returning constants (the
    // field law reads the fields directly, so no dynamics test sees them).
    let j2 = J2::new(0.05, 6.5e6).unwrap();
    assert_eq!((j2.j2(), j2.equatorial_radius()), (0.05, 6.5e6));
    let earth = J2::earth();
    assert_eq!(
        (earth.j2(), earth.equatorial_radius()),
        (EARTH_J2, EARTH_EQUATORIAL_RADIUS)
    );
    assert_eq!(J2::default(), earth);
    let center = Vector3::new(1.5, -2.0, 3.25);
    let g = CentralGravity::new(4.2e13)
        .unwrap()
        .with_center(center)
        .unwrap()
        .with_j2(j2);
    assert_eq!(g.mu(), 4.2e13);
    assert_eq!(g.center(), center);
    assert_eq!(g.j2(), Some(j2));
    assert_eq!(g.gradient(), GravityGradient::SecondOrder);
    assert_eq!(CentralGravity::earth().mu(), EARTH_MU);
    assert_eq!(CentralGravity::earth().j2(), None);
}
