//! Compliant contact against closed forms: the Hunt–Crossley restitution
//! law, apex heights of a bouncing ball, a box sliding to rest and a sphere
//! that slides and then rolls, under regularized Coulomb friction.
//!
//! Every reference is a closed form of the model (derived in the comments
//! and in `kane::contact`'s docs); none is produced by the code under test.

use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
use kane::ode::{
    Direction, Dopri5, Dopri5Options, Event, Integrator, Output, Radau5, Radau5Options, Solution,
    StepOptions, Stepper, Tolerances,
};
use kane::{Body, Joint, Model, ModelBuilder, MultibodySystem, Parent, UniformGravity};
use nalgebra::{Isometry3, Vector3};

const G: f64 = 9.81;

/// One free body with one geometry on it, a ground plane at z = 0, and
/// optionally gravity.
fn scene(
    body: Body,
    geometry: impl FnOnce(Parent) -> ContactGeometry,
    normal: HuntCrossley,
    friction: RegularizedCoulomb,
    gravity: bool,
) -> (Model, CompliantContact) {
    let mut b = ModelBuilder::new();
    let id = b
        .add_body(body, Parent::Ground, Joint::free("float"))
        .unwrap();
    let contact = CompliantContact::new(
        vec![
            ContactGeometry::ground_plane("ground", 0.0).unwrap(),
            geometry(id.into()),
        ],
        normal,
        friction,
    )
    .unwrap();
    b.add_force(contact.clone());
    if gravity {
        b.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, 0.0, -G),
        });
    }
    (b.build().unwrap(), contact)
}

fn dopri(dim: usize, rtol: f64, h_max: f64) -> Dopri5 {
    let options = Dopri5Options {
        step: StepOptions {
            tol: Tolerances {
                rtol,
                atol: (rtol * 1e-2).into(),
            },
            h_max,
            ..StepOptions::default()
        },
        ..Dopri5Options::default()
    };
    Dopri5::new(dim, options).unwrap()
}

fn run(
    model: &Model,
    stepper: &mut dyn Stepper,
    y0: &[f64],
    t_end: f64,
    events: Vec<Event<'_>>,
) -> Solution {
    let mut system = MultibodySystem::new(model);
    let mut integrator = Integrator::new()
        .output(Output::Final)
        .max_steps(10_000_000);
    for e in events {
        integrator = integrator.event(e);
    }
    integrator
        .run(&mut system, stepper, 0.0, y0, t_end)
        .unwrap()
}

/// The Hunt–Crossley restitution at the impact speed `v_in`: the root
/// `z_out ∈ (−1, 0)` of `z − ln(1 + z) = z_in − ln(1 + z_in)`, `z_in = c v_in`,
/// found by bisection; `e = −z_out / z_in`. (While the force is positive,
/// `m v dv/dδ = −k δⁿ (1 + c v)` separates into
/// `(m/c²)(z − ln(1 + z)) + k δⁿ⁺¹/(n + 1) = const` with `z = c δ̇`, and
/// δ = 0 at both ends of the contact.)
fn restitution(c: f64, v_in: f64) -> f64 {
    let z_in = c * v_in;
    let target = z_in - z_in.ln_1p();
    let phi = |z: f64| z - z.ln_1p() - target;
    // phi(-1⁺) = +∞, phi(0) = −target < 0: one root in (−1, 0).
    let (mut lo, mut hi) = (-1.0 + f64::EPSILON, 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if phi(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    -0.5 * (lo + hi) / z_in
}

const RADIUS: f64 = 0.1;

/// The state of a ball at height `z` (centre) with vertical speed `vz`.
fn ball_state(x: f64, z: f64, vx: f64, vz: f64) -> Vec<f64> {
    vec![x, 0.0, z, 1.0, 0.0, 0.0, 0.0, vx, 0.0, vz, 0.0, 0.0, 0.0]
}

/// The rebound speed of a ball thrown at the plane at `v_in` without
/// gravity, measured once it has left.
fn rebound_speed(stepper: &mut dyn Stepper, k: f64, c: f64, v_in: f64) -> f64 {
    let (model, _) = scene(
        Body::sphere("ball", 1.0, RADIUS).unwrap(),
        |p| ContactGeometry::sphere("ball", p, Vector3::zeros(), RADIUS).unwrap(),
        HuntCrossley::new(k, 1.5, c).unwrap(),
        RegularizedCoulomb::new(0.5, 1e-3).unwrap(),
        false,
    );
    let gap = 1e-3;
    let y0 = ball_state(0.0, RADIUS + gap, 0.0, -v_in);
    // Flight to the plane, the contact (well under 0.05 s at these
    // stiffnesses and speeds), then flight again.
    let sol = run(&model, stepper, &y0, 2.0 * gap / v_in + 0.05, vec![]);
    let y = &sol.y_final;
    assert!(y[2] > RADIUS, "the ball has left the plane: z = {}", y[2]);
    y[9]
}

/// The measured restitution equals the closed-form law at every impact
/// speed, and its low-speed form `1 − (2/3) c v_in` is wrong by
/// `(4/9)(c v_in)²`: the error drops fourfold when v_in halves.
#[test]
fn hunt_crossley_rebound_follows_the_restitution_law() {
    let (k, c) = (1e7, 0.3);
    let speeds = [0.4, 0.2, 0.1, 0.05];
    let mut linear_errors = Vec::new();
    for &v in &speeds {
        let mut stepper = dopri(13, 1e-11, 1e-4);
        let e = rebound_speed(&mut stepper, k, c, v) / v;
        let exact = restitution(c, v);
        // rtol 1e-11 per step over ~10³ contact steps: the rebound speed to
        // better than 1e-7 relative.
        assert!((e - exact).abs() < 1e-7, "v_in {v}: e = {e}, law {exact}");
        let linear = 1.0 - 2.0 / 3.0 * c * v;
        let err = e - linear;
        // e = 1 − (2/3)a + (4/9)a² + O(a³), a = c v_in ≤ 0.12: the a² term
        // within 20 % (the a³ term is about a times it).
        let a = c * v;
        assert!(
            (err / (4.0 / 9.0 * a * a) - 1.0).abs() < 0.2,
            "v_in {v}: e − (1 − 2/3 a) = {err}"
        );
        linear_errors.push(err);
    }
    for w in linear_errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((ratio - 4.0).abs() < 0.3, "error ratio per halving {ratio}");
    }
}

/// Radau5 integrates a stiffer contact (k = 10⁹ N/m^1.5) to the same law.
#[test]
fn radau5_integrates_stiff_contact_to_the_law() {
    let (k, c, v) = (1e9, 0.3, 0.2);
    let options = Radau5Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-9,
                atol: 1e-11.into(),
            },
            h_max: 1e-4,
            ..StepOptions::default()
        },
        ..Default::default()
    };
    let mut stepper = Radau5::new(13, options).unwrap();
    let e = rebound_speed(&mut stepper, k, c, v) / v;
    let exact = restitution(c, v);
    // rtol 1e-9: the rebound speed to 1e-6 relative.
    assert!((e - exact).abs() < 1e-6, "Radau5: e = {e}, law {exact}");
}

/// A dropped ball's apex heights: each is `v_out²/(2g)` of the bounce
/// before (free flight), and the ratio of successive heights is `e(v_i)²`
/// with `v_i = √(2 g h_i)` the impact speed and `e` the closed-form law,
/// within the effect of gravity during the contact.
#[test]
fn bouncing_ball_apex_heights_follow_e_squared() {
    let (k, c, n) = (1e9, 0.05, 1.5);
    let (model, _) = scene(
        Body::sphere("ball", 1.0, RADIUS).unwrap(),
        |p| ContactGeometry::sphere("ball", p, Vector3::zeros(), RADIUS).unwrap(),
        HuntCrossley::new(k, n, c).unwrap(),
        RegularizedCoulomb::new(0.5, 1e-3).unwrap(),
        true,
    );
    let h0 = 0.2;
    let y0 = ball_state(0.0, RADIUS + h0, 0.0, 0.0);
    let mut stepper = dopri(13, 1e-11, 1e-4);
    let events = vec![
        // 0: apex (vz falls through zero), 1: touch, 2: leave.
        Event::new(|_, y: &[f64]| y[9]).direction(Direction::Falling),
        Event::new(|_, y: &[f64]| y[2] - RADIUS).direction(Direction::Falling),
        Event::new(|_, y: &[f64]| y[2] - RADIUS).direction(Direction::Rising),
    ];
    let sol = run(&model, &mut stepper, &y0, 1.6, events);
    let apexes: Vec<f64> = std::iter::once(h0)
        .chain(
            sol.events
                .iter()
                .filter(|e| e.index == 0)
                .map(|e| e.y[2] - RADIUS),
        )
        .collect();
    let touch: Vec<f64> = sol
        .events
        .iter()
        .filter(|e| e.index == 1)
        .map(|e| -e.y[9])
        .collect();
    let leave: Vec<f64> = sol
        .events
        .iter()
        .filter(|e| e.index == 2)
        .map(|e| e.y[9])
        .collect();
    assert!(apexes.len() >= 5, "apexes {apexes:?}");
    for i in 0..apexes.len() - 1 {
        let (h, h_next) = (apexes[i], apexes[i + 1]);
        let v_i = (2.0 * G * h).sqrt();
        // Free flight: touch speed √(2 g h), apex v_out²/(2g).
        assert!(
            (touch[i] / v_i - 1.0).abs() < 1e-8,
            "bounce {i}: touch {} vs {v_i}",
            touch[i]
        );
        assert!((h_next / (leave[i] * leave[i] / (2.0 * G)) - 1.0).abs() < 1e-8);
        let e = restitution(c, v_i);
        // Gravity during the contact: against the contact force it changes
        // the speed profile along δ by the relative amount 2 g δ / v_i², at
        // most 2 g δ_max / v_i² with the elastic compression
        // δ_max = ((n + 1) m v_i² / (2k))^(1/(n+1)); the dissipated share
        // 1 − e² changes by that factor (twice it, as margin for the longer
        // compression).
        let d_max = ((n + 1.0) * v_i * v_i / (2.0 * k)).powf(1.0 / (n + 1.0));
        let tol = (1.0 - e * e) * 2.0 * (2.0 * G * d_max / (v_i * v_i));
        let ratio = h_next / h;
        assert!(
            (ratio - e * e).abs() < tol,
            "bounce {i}: h ratio {ratio}, e² {} (tol {tol:e})",
            e * e
        );
    }
}

/// Kinetic helpers: the body's mass-centre velocity x component and the
/// ball's slip speed at its contact point.
fn slide(
    body: Body,
    geometry: impl FnOnce(Parent) -> ContactGeometry,
    normal: HuntCrossley,
    friction: RegularizedCoulomb,
    y0: Vec<f64>,
    t_end: f64,
    slip: impl FnMut(f64, &[f64]) -> f64,
) -> Solution {
    let (model, _) = scene(body, geometry, normal, friction, true);
    let mut stepper = dopri(13, 1e-10, 1e-3);
    let events = vec![Event::new(slip).direction(Direction::Falling)];
    run(&model, &mut stepper, &y0, t_end, events)
}

/// `S(v) = √(v² + v_s²) − v_s ln((v_s + √(v² + v_s²)) / v)`: the
/// antiderivative of `√(v² + v_s²) / v`, so that a slip decaying as
/// `ds/dt = −κ s / √(s² + v_s²)` goes from `s0` to `s1` in `(S(s0) − S(s1))/κ`.
fn s_antiderivative(v: f64, vs: f64) -> f64 {
    let r = (v * v + vs * vs).sqrt();
    r - vs * ((vs + r) / v).ln()
}

/// A box sliding on the plane at v0 (friction μ) stops after
/// `v0²/(2 μ g)` and at `v0/(μ g)`, within the regularization's errors.
#[test]
fn box_slides_to_rest() {
    let (mu, vs, v0, m) = (0.5, 1e-3, 1.0, 1.0);
    let k = 1e6;
    let half = Vector3::new(0.1, 0.1, 0.05);
    // Resting on its four bottom corners: δ = m g / (4 k) each (n = 1).
    let z0 = half.z - m * G / (4.0 * k);
    let mut y0 = ball_state(0.0, z0, v0, 0.0);
    y0[1] = 0.0;
    let sol = slide(
        Body::cuboid("box", m, 2.0 * half).unwrap(),
        |p| ContactGeometry::cuboid("box", p, Isometry3::identity(), half).unwrap(),
        // The friction's moment about the mass centre rocks the box on its
        // corners (at √(4 k a²/I) ≈ 3100 rad/s), and an undamped rocking
        // moves the corners at ~1e-3 m/s, as fast as v_s: c = 200 s/m damps
        // it (damping k c δ ≈ 490 N s/m per corner, about half critical).
        HuntCrossley::new(k, 1.0, 200.0).unwrap(),
        RegularizedCoulomb::new(mu, vs).unwrap(),
        y0,
        0.4,
        |_, y| y[7] - vs,
    );
    let distance = sol.y_final[0];
    let coulomb = v0 * v0 / (2.0 * mu * G);
    // ∫ √(v² + v_s²) dv / (μ g) from 0 to v0.
    let regularized =
        (v0 * (v0 * v0 + vs * vs).sqrt() + vs * vs * (v0 / vs).asinh()) / (2.0 * mu * G);
    let bound = vs * vs * (0.5 + (v0 / vs).asinh()) / (2.0 * mu * G);
    // The closed forms are those of a point slider. The box also tilts on
    // its corners under the friction's moment μ m g h about the mass centre
    // (h the half-height), by θ = μ m g h / (4 k a²) (four corners at ±a):
    // when the friction vanishes at rest, the tilt relaxes and shifts the
    // mass centre by h θ against the corners.
    let tilt_shift = mu * m * G * half.z / (4.0 * k * half.x * half.x) * half.z;
    println!(
        "box: distance {distance}, Coulomb {coulomb}, regularized {regularized}, bound {bound:e}, tilt shift {tilt_shift:e}"
    );
    assert!(
        (distance - coulomb).abs() <= bound,
        "distance {distance} vs {coulomb}, bound {bound:e}"
    );
    assert!(
        (distance - regularized).abs() <= 2.0 * tilt_shift,
        "distance {distance} vs {regularized}"
    );
    assert!(
        sol.y_final[7].abs() < 1e-6,
        "at rest: vx {}",
        sol.y_final[7]
    );
    let t_s = sol
        .events
        .iter()
        .find(|e| e.index == 0)
        .expect("slows to v_s")
        .t;
    let t_closed = (s_antiderivative(v0, vs) - s_antiderivative(vs, vs)) / (mu * G);
    println!(
        "box: t(v_s) {t_s}, closed form {t_closed}, Coulomb {}",
        v0 / (mu * G)
    );
    assert!((t_s - v0 / (mu * G)).abs() < vs / (mu * G));
    // The tilt's shift, at the slip speed v_s, as a time.
    assert!(
        (t_s - t_closed).abs() < tilt_shift / vs,
        "t_s {t_s} vs {t_closed}"
    );
}

/// A uniform sphere launched sliding without spin rolls from
/// `t = 2 v0 / (7 μ g)` on, at `5/7 v0`.
#[test]
fn sphere_slides_then_rolls() {
    let (mu, vs, v0, m) = (0.3, 1e-3, 1.0, 1.0);
    let (k, n) = (1e7, 1.5);
    let depth = (m * G / k).powf(1.0 / n);
    let y0 = ball_state(0.0, RADIUS - depth, v0, 0.0);
    // Slip at the contact point, (0, 0, −ρ) from the centre, ρ = r − δ/2:
    // v_x − ω_y ρ (ω in body components, equal to E ones without rotation
    // about x or z).
    let rho = RADIUS - 0.5 * depth;
    let sol = slide(
        Body::sphere("ball", m, RADIUS).unwrap(),
        |p| ContactGeometry::sphere("ball", p, Vector3::zeros(), RADIUS).unwrap(),
        HuntCrossley::new(k, n, 0.1).unwrap(),
        RegularizedCoulomb::new(mu, vs).unwrap(),
        y0,
        0.3,
        move |_, y| y[7] - y[11] * rho - vs,
    );
    // m v + (I/ρ) ω is kept (the friction's impulse and moment about the
    // centre are tied by the lever arm ρ): rolling (v = ω ρ) at
    // v0 / (1 + (2/5)(r/ρ)²), which is 5/7 v0 for ρ = r.
    let v_roll = v0 / (1.0 + 0.4 * (RADIUS / rho).powi(2));
    let v_final = sol.y_final[7];
    println!(
        "sphere: v_final {v_final}, lever-arm law {v_roll}, 5/7 v0 {}",
        5.0 / 7.0 * v0
    );
    assert!(
        (v_final - v_roll).abs() < 1e-7,
        "v_final {v_final} vs {v_roll}"
    );
    assert!((v_final - 5.0 / 7.0 * v0).abs() < 2.0 / 7.0 * depth / RADIUS * v0);
    // The slip decays as ds/dt = −κ s/√(s² + v_s²), κ = μ g (1 + m ρ²/I).
    let kappa = mu * G * (1.0 + 2.5 * (rho / RADIUS).powi(2));
    let t_s = sol
        .events
        .iter()
        .find(|e| e.index == 0)
        .expect("starts rolling")
        .t;
    let t_closed = (s_antiderivative(v0, vs) - s_antiderivative(vs, vs)) / kappa;
    let t_coulomb = 2.0 * v0 / (7.0 * mu * G);
    println!("sphere: rolling from {t_s}, closed form {t_closed}, 2 v0/(7 μ g) {t_coulomb}");
    assert!((t_s - t_closed).abs() < 1e-7, "t_s {t_s} vs {t_closed}");
    assert!((t_s - t_coulomb).abs() < vs / kappa + 2.0 * depth / RADIUS * t_coulomb);
}
