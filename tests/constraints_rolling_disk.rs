//! A thin disk rolling without slip on flat ground: steady precession on a
//! circle at constant lean against the analytic relation between lean,
//! precession rate and radius, the contact force of that motion, and energy
//! conservation over long unsteady runs.

use kane::constraints::{ConstrainedSystem, ConstraintSet, RollingDisk};
use kane::ode::{Integrator, Output, PostStep, Rk45, Rk45Options, Tolerances};
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

const M: f64 = 1.5;
const R: f64 = 0.3;
const G: f64 = 9.81;

/// The disk (axle = body y, centre at the body origin) on a free joint.
fn disk() -> (Model, ConstraintSet) {
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.25, 0.5, 0.25)) * (M * R * R);
    let mut mb = ModelBuilder::new();
    let d = mb
        .add_body(
            Body::new("disk", M, Vector3::zeros(), inertia).unwrap(),
            Parent::Ground,
            Joint::free("free"),
        )
        .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = mb.build().unwrap();
    let wheel = RollingDisk::new("contact", d, Vector3::zeros(), Vector3::y(), R);
    let set = ConstraintSet::new(&model, vec![Box::new(wheel)]).unwrap();
    (model, set)
}

/// Steady precession with the contact point on a circle of radius `rho`
/// about the origin, leaning by `theta` towards its centre. A derivation
/// from the angular momentum about the centre of mass (H rotating with the
/// precession rate Ω, the contact force from Newton's law for the circular
/// motion of G) gives, for a thin disk (I_axle = m r²/2, I_diam = m r²/4),
///   Ω² = 4 g tan θ / (6 ρ − 5 r sin θ),   spin about the axle s = −Ω ρ / r,
/// the classical result (e.g. Kane & Levinson 1985, problem 6.x; Crandall et
/// al., Dynamics of Mechanical and Electromechanical Systems, 1968).
/// Returns the state and Ω.
fn steady_state(theta: f64, rho: f64) -> (Vec<f64>, f64) {
    let omega = (4.0 * G * theta.tan() / (6.0 * rho - 5.0 * R * theta.sin())).sqrt();
    let (n, e_r, e_t) = (Vector3::z(), Vector3::x(), Vector3::y());
    let d = n * theta.cos() - e_r * theta.sin(); // rim's up, in the wheel plane
    let a = e_r * theta.cos() + n * theta.sin(); // axle
    let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[e_t, a, e_t.cross(&a)]));
    let quat = UnitQuaternion::from_rotation_matrix(&rot);
    let center = e_r * rho + d * R;
    let spin = -omega * rho / R;
    let w_body = rot.inverse() * (n * omega + a * spin);
    let v = e_t * omega * (rho - R * theta.sin());
    let y = vec![
        center.x, center.y, center.z, quat.w, quat.i, quat.j, quat.k, v.x, v.y, v.z, w_body.x,
        w_body.y, w_body.z,
    ];
    (y, omega)
}

/// Lean angle (axle's elevation) and the contact point, from the state alone.
fn lean_and_contact(y: &[f64]) -> (f64, Vector3<f64>) {
    let quat = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(y[3], y[4], y[5], y[6]));
    let a = quat * Vector3::y();
    let n = Vector3::z();
    let up = (n - a * a.dot(&n)).normalize();
    (a.z.asin(), Vector3::new(y[0], y[1], y[2]) - up * R)
}

fn options(rtol: f64) -> Rk45Options {
    Rk45Options::with_tol(Tolerances {
        rtol,
        atol: (rtol * 1e-2).into(),
    })
}

#[test]
fn steady_precession_keeps_lean_and_radius_and_has_the_analytic_contact_force() {
    let (model, set) = disk();
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let (theta, rho) = (0.3, 1.2);
    let (y0, omega) = steady_state(theta, rho);
    // The analytic state satisfies the constraints to round-off.
    let (pos, _) = system.position_residual(0.0, &y0).unwrap();
    let (vel, _) = system.velocity_residual(0.0, &y0).unwrap();
    assert!(pos < 1e-15 && vel < 1e-14, "{pos:e} {vel:e}");

    // Contact force: N = m g up, friction m Ω² R_G towards the centre.
    let eval = system.evaluate(0.0, &y0).unwrap();
    let f = eval.reaction(0).unwrap().unwrap().force;
    let r_g = rho - R * theta.sin();
    let expected = Vector3::new(-M * omega * omega * r_g, 0.0, M * G);
    assert!(
        (f - expected).norm() < 1e-12 * M * G,
        "contact force {f:?} vs {expected:?}"
    );
    // Steady: the lean rate's derivative vanishes (all of du/dt is the
    // centripetal and precessional turning of the velocity vectors).
    let (y_dot_lean, _) = {
        let dt = 1e-4;
        let mut stepper = Rk45::new(13, options(1e-12)).unwrap();
        let sol = Integrator::new()
            .output(Output::Final)
            .run(&mut system, &mut stepper, 0.0, &y0, dt)
            .unwrap();
        ((lean_and_contact(&sol.y_final).0 - theta) / dt, ())
    };
    assert!(y_dot_lean.abs() < 1e-8, "lean rate {y_dot_lean:e}");

    // Five precession periods: lean and radius stay put.
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut projector = system.projector().unwrap();
    let mut stepper = Rk45::new(13, options(1e-11)).unwrap();
    let times: Vec<f64> = (1..=50).map(|i| 0.1 * period * i as f64).collect();
    let sol = Integrator::new()
        .output(Output::Times(times))
        .post_step(|t, y| {
            projector.project(t, y)?;
            Ok(PostStep::Modified)
        })
        .run(&mut system, &mut stepper, 0.0, &y0, 5.0 * period)
        .unwrap();
    let (mut d_lean, mut d_rho) = (0.0f64, 0.0f64);
    for (_, y) in sol.iter() {
        let (lean, contact) = lean_and_contact(y);
        d_lean = d_lean.max((lean - theta).abs());
        d_rho = d_rho.max((contact.xy().norm() - rho).abs());
    }
    println!("steady precession, 5 periods: |Δlean| {d_lean:e} rad, |Δρ| {d_rho:e} m");
    // rtol 1e-11 over ~300 steps: the lean stays to ~1e-9.
    assert!(
        d_lean < 1e-8 && d_rho < 1e-8,
        "lean {d_lean:e}, radius {d_rho:e}"
    );
}

#[test]
fn a_disk_leaning_the_wrong_amount_does_not_precess_steadily() {
    // The relation is sharp: 5 % more precession rate than Ω(θ) changes the
    // lean within one period (guards against a test that cannot fail).
    let (model, set) = disk();
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let (theta, rho) = (0.3, 1.2);
    let (mut y, omega) = steady_state(theta, rho);
    // Scale all rates by 1.05: still rolling, but too fast for this lean.
    for v in &mut y[7..] {
        *v *= 1.05;
    }
    let period = 2.0 * std::f64::consts::PI / omega;
    let times: Vec<f64> = (1..=40).map(|i| period * i as f64 / 40.0).collect();
    let mut stepper = Rk45::new(13, options(1e-10)).unwrap();
    let sol = Integrator::new()
        .output(Output::Times(times))
        .run(&mut system, &mut stepper, 0.0, &y, period)
        .unwrap();
    let change = sol
        .iter()
        .map(|(_, y)| (lean_and_contact(y).0 - theta).abs())
        .fold(0.0f64, f64::max);
    println!("5 % too fast: the lean changes by up to {change:e} rad in one period");
    assert!(change > 1e-3, "lean changed by only {change:e}");
}

#[test]
fn energy_is_conserved_over_long_unsteady_runs() {
    let (model, set) = disk();
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    // Not steady: precessing too slowly for the lean, with a lean rate; the
    // disk wobbles and wanders, rolling all the time.
    let (mut y, _) = steady_state(0.2, 0.8);
    y[10] += 0.7; // add a lean rate about the heading (body x)
    for v in &mut y[7..] {
        *v *= 0.8;
    }
    system.assemble(0.0, &mut y, 1e-14).unwrap();
    let e0 = system.energy(0.0, &y).unwrap();
    let mut projector = system.projector().unwrap();
    let mut stepper = Rk45::new(13, options(1e-10)).unwrap();
    let times: Vec<f64> = (1..=100).map(|i| i as f64).collect();
    let sol = Integrator::new()
        .output(Output::Times(times))
        .post_step(|t, y| {
            projector.project(t, y)?;
            Ok(PostStep::Modified)
        })
        .run(&mut system, &mut stepper, 0.0, &y, 100.0)
        .unwrap();
    let mut worst = 0.0f64;
    let mut leans = (f64::INFINITY, f64::NEG_INFINITY);
    for (t, y) in sol.iter() {
        worst = worst.max((system.energy(t, y).unwrap() - e0).abs());
        let (lean, _) = lean_and_contact(y);
        leans = (leans.0.min(lean), leans.1.max(lean));
    }
    let (vel, _) = system.velocity_residual(100.0, &sol.y_final).unwrap();
    println!(
        "rolling disk, 100 s: |ΔE| max {worst:e} J of {e0} J ({:e} relative), lean in [{}, {}], velocity residual {vel:e}, {} steps",
        worst / e0,
        leans.0,
        leans.1,
        sol.stats.accepted_steps
    );
    assert!(leans.1 - leans.0 > 0.05, "the motion is unsteady");
    assert!(vel < 1e-13);
    // rtol 1e-10 per step over ~1e4 steps.
    assert!(worst < 1e-7 * e0, "energy drift {worst:e} of {e0}");
}

/// A disk lying almost flat (axle 1e-4 to 1e-7 rad from the normal) still
/// has its contact point and height to round-off, so the projector reaches
/// its 1e-12 m. The rotated axle is unit only to round-off; forming the
/// rim's "up" as n − (n·a) a put that ε into its normal component and the
/// contact height carried r ε / |n⊥| (7e-10 m at 1e-7 rad): Newton stalled
/// above the tolerance (AssemblyFailed in a property test's wheel that tipped
/// over).
#[test]
fn a_nearly_flat_disk_has_its_contact_height_to_round_off() {
    let (model, set) = disk();
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let mut projector = system.projector().unwrap();
    let wheel = model.body_id("disk").unwrap();
    let contact = RollingDisk::new("contact", wheel, Vector3::zeros(), Vector3::y(), R);
    let mut ws = kane::Workspace::new(&model);
    let (mut worst_height, mut worst_residual) = (0.0f64, 0.0f64);
    for tilt in [1e-4, 1e-5, 1e-6, 1e-7] {
        for k in 0..8 {
            let phi = 0.8 * k as f64;
            let a = Vector3::new(tilt * phi.cos(), tilt * phi.sin(), 1.0).normalize();
            let quat = UnitQuaternion::rotation_between(&Vector3::y(), &a).unwrap();
            let sin_tilt = a.x.hypot(a.y);
            // On the ground exactly (up to the round-off of the rotation).
            let mut y = vec![0.3, -0.2, R * sin_tilt, quat.w, quat.i, quat.j, quat.k];
            y.extend([0.0; 6]);
            let kin = model.kinematics(&mut ws, 0.0, &y[..7], &[0.0; 6]).unwrap();
            worst_height = worst_height.max(contact.contact_point(&kin).unwrap().z.abs());
            worst_residual = worst_residual.max(system.position_residual(0.0, &y).unwrap().0);
            // 1 µm off the ground: back onto it to the default 1e-12 m.
            y[2] += 1e-6;
            projector.project(0.0, &mut y).unwrap();
            let (residual, _) = system.position_residual(0.0, &y).unwrap();
            assert!(residual <= 1e-12, "tilt {tilt:e}: residual {residual:e}");
        }
    }
    // About R ε = 7e-17 m (the rotation's round-off).
    assert!(worst_height < 1e-15, "contact height {worst_height:e}");
    assert!(worst_residual < 1e-15, "position error {worst_residual:e}");
}
