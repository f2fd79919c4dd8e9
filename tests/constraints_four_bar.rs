//! The four-bar linkage (a closed loop) against closed-form results: the
//! position analysis of a crank-rocker, static reactions under gravity by
//! hand, the loop residual over a long run with projection, and the typed
//! error of a redundant closure.

use kane::constraints::{
    BallClosure, ConstrainedSystem, ConstraintError, ConstraintSet, ConstraintWorkspace,
};
use kane::motion::{Constant, Polynomial};
use kane::ode::{Integrator, Output, PostStep, Rk45, Rk45Options, Tolerances};
use kane::{Body, Error, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Vector2, Vector3};

/// Link lengths: crank a, coupler b, rocker c, ground d. Grashof: the
/// shortest (a) plus the longest (b, d) is less than the other two, and the
/// crank is the shortest link: a crank-rocker.
const A: f64 = 0.3;
const B: f64 = 1.0;
const C: f64 = 0.8;
const D: f64 = 1.0;
const G: f64 = 9.81;

/// Uniform rods of 1 kg per metre along their body x axes.
fn rod(name: &str, len: f64) -> Body {
    Body::slender_rod(name, len, len, Vector3::x())
        .unwrap()
        .with_center_of_mass(Vector3::new(len / 2.0, 0.0, 0.0))
        .unwrap()
}

/// q = (crank angle, coupler angle relative to the crank, rocker angle) with
/// the crank free, or (coupler, rocker) with the crank prescribed.
fn four_bar(crank: Joint, planar: bool) -> (Model, ConstraintSet) {
    let mut mb = ModelBuilder::new();
    let crank = mb.add_body(rod("crank", A), Parent::Ground, crank).unwrap();
    let coupler = mb
        .add_body(
            rod("coupler", B),
            crank,
            Joint::revolute("A", Vector3::z())
                .with_parent_placement(Isometry3::translation(A, 0.0, 0.0)),
        )
        .unwrap();
    let rocker = mb
        .add_body(
            rod("rocker", C),
            Parent::Ground,
            Joint::revolute("D", Vector3::z())
                .with_parent_placement(Isometry3::translation(D, 0.0, 0.0)),
        )
        .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -G, 0.0),
    });
    let model = mb.build().unwrap();
    let mut closure = BallClosure::new(
        "B",
        coupler,
        Vector3::new(B, 0.0, 0.0),
        rocker,
        Vector3::new(C, 0.0, 0.0),
    );
    if planar {
        closure = closure.in_plane(Vector3::z());
    }
    let set = ConstraintSet::new(&model, vec![Box::new(closure)]).unwrap();
    (model, set)
}

/// Closed-form position analysis: the coupler's and rocker's absolute
/// angles for crank angle `th2`, open branch (B above the line A-D):
/// θ4 = angle(A − D) − acos((c² + L² − b²) / (2 c L)), L = |A − D|.
fn closed_form(th2: f64) -> (f64, f64) {
    let a = Vector2::new(A * th2.cos(), A * th2.sin());
    let da = a - Vector2::new(D, 0.0);
    let l = da.norm();
    let th4 = da.y.atan2(da.x) - ((C * C + l * l - B * B) / (2.0 * C * l)).acos();
    let b = Vector2::new(D + C * th4.cos(), C * th4.sin());
    let ab = b - a;
    (ab.y.atan2(ab.x), th4)
}

fn wrap(x: f64) -> f64 {
    (x + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

fn options(rtol: f64, atol: f64) -> Rk45Options {
    Rk45Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    })
}

#[test]
fn driven_crank_rocker_follows_the_closed_form_position_analysis() {
    // Crank at constant speed (prescribed); coupler and rocker have no
    // freedom left (p = 0): the motion is pure kinematics through the
    // constraint's velocity and acceleration terms.
    let (th0, w) = (1.0, 2.0);
    let crank = Joint::revolute("O", Vector3::z()).prescribed(Polynomial {
        coefficients: vec![th0, w],
    });
    let (model, set) = four_bar(crank, true);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let (th3, th4) = closed_form(th0);
    let mut y = vec![th3 - th0 + 0.05, th4 - 0.05, 0.0, 0.0];
    system.assemble(0.0, &mut y, 1e-14).unwrap();
    assert!((wrap(y[0] + th0 - th3)).abs() < 1e-12 && (y[1] - th4).abs() < 1e-12);
    let times: Vec<f64> = (1..=40).map(|i| 0.1 * i as f64).collect();
    let mut stepper = Rk45::new(4, options(1e-11, 1e-12)).unwrap();
    // No projection: the accuracy is the integrator's and the constraint
    // terms' (b from the prescribed rate, c from its velocity products).
    let sol = Integrator::new()
        .output(Output::Times(times.clone()))
        .run(&mut system, &mut stepper, 0.0, &y, 4.0)
        .unwrap();
    let mut worst = 0.0f64;
    for (t, y) in sol.iter() {
        let th2 = th0 + w * t;
        let (th3, th4) = closed_form(th2);
        worst = worst
            .max(wrap(y[0] + th2 - th3).abs())
            .max(wrap(y[1] - th4).abs());
    }
    // Over 1.3 crank turns at rtol 1e-11 the global error stays ~1e-9.
    assert!(worst < 1e-8, "largest angle error {worst:e} rad");
}

#[test]
fn static_reactions_under_gravity_match_a_hand_calculation() {
    let th2 = 60f64.to_radians();
    let (model, set) = four_bar(
        Joint::revolute("O", Vector3::z()).prescribed(Constant(th2)),
        true,
    );
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let (th3, th4) = closed_form(th2);
    let mut q = vec![th3 - th2 + 0.02, th4 + 0.03];
    let mut u = vec![0.1, -0.1];
    set.assemble(&model, &mut ws, 0.0, &mut q, &mut u, 1e-14)
        .unwrap();
    let eval = set.evaluate(&model, &mut ws, 0.0, &q, &u).unwrap();
    assert!(
        eval.udot().iter().all(|a| a.abs() < 1e-12),
        "{:?}",
        eval.udot()
    );
    let r = eval.reaction(0).unwrap().unwrap();

    // Hand calculation. λ: the force on the coupler at B (the rocker gets
    // −λ). Moments about the coupler's pin A (the crank is held) and the
    // rocker's pivot D, weights m g at the rods' midpoints (m = length):
    //   (B − A) × λ = −(G3 − A) × W3,    (B − D) × λ = (G4 − D) × W4.
    let cross = |u: Vector2<f64>, v: Vector2<f64>| u.x * v.y - u.y * v.x;
    let pa = Vector2::new(A * th2.cos(), A * th2.sin());
    let pd = Vector2::new(D, 0.0);
    let pb = pd + C * Vector2::new(th4.cos(), th4.sin());
    let (g3, g4) = ((pa + pb) / 2.0, (pd + pb) / 2.0);
    let (w3, w4) = (Vector2::new(0.0, -B * G), Vector2::new(0.0, -C * G));
    let (ab, db) = (pb - pa, pb - pd);
    let (r1, r2) = (-cross(g3 - pa, w3), cross(g4 - pd, w4));
    // [−ab.y ab.x; −db.y db.x] (λx, λy) = (r1, r2)
    let det = -ab.y * db.x + ab.x * db.y;
    let lx = (r1 * db.x - ab.x * r2) / det;
    let ly = (-ab.y * r2 + db.y * r1) / det;
    let scale = (B + C) * G;
    assert!(
        (r.force.x - lx).abs() < 1e-12 * scale,
        "λx {} vs {lx}",
        r.force.x
    );
    assert!(
        (r.force.y - ly).abs() < 1e-12 * scale,
        "λy {} vs {ly}",
        r.force.y
    );
    assert_eq!(r.force.z, 0.0);
    assert!((r.point - Vector3::new(pb.x, pb.y, 0.0)).norm() < 1e-12);
}

#[test]
fn a_full_ball_closure_on_a_planar_linkage_is_redundant() {
    // The out-of-plane row of a ball closure on a planar linkage is zero.
    let (model, set) = four_bar(Joint::revolute("O", Vector3::z()), false);
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let (th3, th4) = closed_form(1.0);
    let (q, u) = ([1.0, th3 - 1.0, th4], [0.0; 3]);
    let mut udot = [0.0; 3];
    match set.udot(&model, &mut ws, 0.0, &q, &u, &mut udot) {
        Err(Error::Constraint(ConstraintError::Redundant {
            constraint, row, ..
        })) => {
            assert_eq!((constraint.as_str(), row), ("B", 2));
        }
        other => panic!("expected a redundant-constraint error, got {other:?}"),
    }
}

#[test]
fn loop_residual_stays_at_round_off_over_1000_s_with_projection() {
    // The free crank-rocker under gravity, the crank turning over and over.
    let (model, set) = four_bar(Joint::revolute("O", Vector3::z()), true);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let th2 = 1.0;
    let (th3, th4) = closed_form(th2);
    let mut y = vec![th2, th3 - th2, th4, 6.0, 0.0, 0.0];
    system.assemble(0.0, &mut y, 1e-14).unwrap();
    // Crank rate 6 rad/s; the coupler's and rocker's rates follow.
    y[3] = 6.0;
    system
        .workspace_mut()
        .set_dependent_speeds(Some(&[1, 2]))
        .unwrap();
    let (q, u) = y.split_at_mut(3);
    set.complete_speeds(&model, system.workspace_mut(), 0.0, q, u)
        .unwrap();
    system.workspace_mut().set_dependent_speeds(None).unwrap();
    system.check_state(0.0, &y, 1e-14, 1e-14).unwrap();
    let e0 = system.energy(0.0, &y).unwrap();
    let mut projector = system.projector().unwrap();
    let mut stepper = Rk45::new(6, options(1e-9, 1e-12)).unwrap();
    let mut worst_energy = 0.0f64;
    let mut worst_closed_form = 0.0f64;
    let times: Vec<f64> = (1..=1000).map(|i| i as f64).collect();
    let sol = Integrator::new()
        .output(Output::Times(times))
        .max_steps(2_000_000)
        .post_step(|t, y| {
            projector.project(t, y)?;
            Ok(PostStep::Modified)
        })
        .run(&mut system, &mut stepper, 0.0, &y, 1000.0)
        .unwrap();
    for (t, y) in sol.iter() {
        worst_energy = worst_energy.max((system.energy(t, y).unwrap() - e0).abs());
        let (c3, c4) = closed_form(y[0]);
        worst_closed_form = worst_closed_form
            .max(wrap(y[0] + y[1] - c3).abs())
            .max(wrap(y[2] - c4).abs());
    }
    let (pos, _) = system.position_residual(1000.0, &sol.y_final).unwrap();
    let (vel, _) = system.velocity_residual(1000.0, &sol.y_final).unwrap();
    println!(
        "four-bar after 1000 s: loop residual {pos:e} m, velocity residual {vel:e} m/s, |ΔE| max {worst_energy:e} J of {e0} J, closed-form angle error {worst_closed_form:e} rad, {} steps",
        sol.stats.accepted_steps
    );
    assert!(sol.y_final[0].abs() > 50.0, "the crank turns over");
    // Round-off: the crank angle has grown to ~6000 rad (~950 turns), which
    // a double resolves to ulp(6000) = 9.1e-13 rad; Newton stops at 4 ulp
    // of the largest coordinate, so the closure point is resolved to
    // ~4 ulp x (link lengths) ~ 5e-12 m. The bound is 2x that.
    let resolution =
        4.0 * f64::EPSILON * sol.y_final[..3].iter().fold(1.0f64, |m, x| m.max(x.abs()));
    assert!(
        pos < 2.0 * resolution * (A + B + C),
        "loop residual {pos:e} m, resolution {resolution:e} rad"
    );
    assert!(vel < 1e-12, "velocity residual {vel:e}");
    // Output times fall between steps: the dense output's interpolation
    // error (~rtol), not the projected steps' residual, bounds this.
    assert!(
        worst_closed_form < 1e-8,
        "closed-form error {worst_closed_form:e}"
    );
    // rtol 1e-9 per step over ~1e5 steps, projections included.
    assert!(
        worst_energy < 1e-6 * e0.abs().max(1.0),
        "energy drift {worst_energy:e}"
    );
}

#[test]
fn assemble_keeps_the_independent_speeds_the_user_set() {
    // Issue 20, point 12: a crank started at 12 rad/s came out almost
    // still (assemble projected all the speeds by minimum norm).
    let (model, set) = four_bar(Joint::revolute("O", Vector3::z()), true);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    system
        .workspace_mut()
        .set_dependent_speeds(Some(&[1, 2]))
        .unwrap();
    let th2 = 1.0;
    let (th3, th4) = closed_form(th2);
    let mut y = vec![th2, th3 - th2 + 0.03, th4 - 0.02, 0.0, 0.0, 0.0];
    {
        let (_, u) = system.split_mut(&mut y).unwrap();
        u[0] = 12.0;
    }
    system.assemble(0.0, &mut y, 1e-14).unwrap();
    assert_eq!(y[3], 12.0, "the independent speed as set");
    // The dependent rates from the closed form's derivative at the
    // assembled crank angle (central differences, step 1e-6: ~1e-10).
    let h = 1e-6;
    let (p, m) = (closed_form(y[0] + h), closed_form(y[0] - h));
    let (w3, w4) = (
        12.0 * wrap(p.0 - m.0) / (2.0 * h),
        12.0 * wrap(p.1 - m.1) / (2.0 * h),
    );
    assert!(
        (y[4] - (w3 - 12.0)).abs() < 1e-7 * 12.0,
        "{} vs {}",
        y[4],
        w3 - 12.0
    );
    assert!((y[5] - w4).abs() < 1e-7 * 12.0, "{} vs {w4}", y[5]);
    let (residual, _) = system.velocity_residual(0.0, &y).unwrap();
    assert!(residual < 1e-12, "{residual}");
}

#[test]
fn integration_from_a_state_off_the_constraints_is_refused() {
    // Issue 20, point 1: 0.1 rad added to an assembled crank angle
    // integrated without complaint, the loop open by 9e-2 m all along.
    let (model, set) = four_bar(Joint::revolute("O", Vector3::z()), true);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let th2 = 1.0;
    let (th3, th4) = closed_form(th2);
    let mut y = vec![th2, th3 - th2, th4, 0.0, 0.0, 0.0];
    system.assemble(0.0, &mut y, 1e-14).unwrap();
    let mut stepper = Rk45::new(6, options(1e-9, 1e-12)).unwrap();
    // On the constraints: it runs.
    let sol = Integrator::new()
        .output(Output::Final)
        .run(&mut system, &mut stepper, 0.0, &y, 0.1);
    assert!(sol.is_ok(), "{sol:?}");
    y[0] += 0.1;
    let err = Integrator::new()
        .output(Output::Final)
        .run(&mut system, &mut stepper, 0.0, &y, 0.1)
        .map_err(Error::from)
        .unwrap_err();
    match err {
        Error::Constraint(ConstraintError::Violated {
            constraint,
            level,
            residual,
            ..
        }) => {
            assert_eq!((constraint.as_str(), level), ("B", "position"));
            assert!(residual > 1e-2, "{residual}");
        }
        other => panic!("{other:?}"),
    }
}
