//! Property-based tests of the constrained equations on random systems: a
//! random chain of two to four spherical links hanging from the ground with
//! its tip pinned to a ground point (a spatial closed loop), beside a random
//! free chassis with one or two wheels rolling without slip (a rolling
//! wheel alone when there is no chain), random masses, inertias, geometry
//! and states, under gravity.
//!
//! Properties (each case builds its model from the description, so proptest
//! shrinks to a small system):
//! * Kane's equations hold term by term at a random state:
//!   `Nᵀ (F + F*) = 0` for the solved du/dt, `F + F* + Aᵀ λ = 0` for the
//!   multipliers, `A du/dt + c = 0`, and the constrained mass matrix
//!   `Nᵀ M N` is symmetric positive definite (round-off bounds);
//! * energy is conserved (no dissipation, no drives) and the velocity
//!   constraints hold to round-off after every projected step;
//! * without projection the constraints drift only by the integration
//!   error, which checks every acceleration bias `c` (a wrong bias drifts at
//!   first order in time).
//!
//! Bounds: `K * TOL * scale` for integration errors, `K = 100`, and
//! `1e-12 * scale` (4500 ulp) for round-off. Normalized values measured on
//! 400 cases per property (`KANE_PROPERTIES_MEASURE=1 PROPTEST_CASES=400
//! cargo test --release --test constraints_properties -- --nocapture | grep MEASURE`):
//!
//! | quantity | unit | median | p99 | max | bound |
//! |---|---|---|---|---|---|
//! | energy drift over 1 s, projected | TOL x energy scale | 0.13 | 1.9 | 3.7 | 100 |
//! | velocity residual after projection | ulp x speed scale | 4.2 | 34 | 51 | 4500 |
//! | velocity drift over 0.3 s, unprojected | TOL x speed scale | 0.42 | 4.6 | 5.4 | 100 |
//! | position drift over 0.3 s, unprojected | TOL x speed scale | 0.07 | 0.34 | 0.86 | 100 |
//!
//! Degenerate cases, where the library's typed error is right, are kept
//! out after checking them: the generator filters out (nearly) straight
//! chains, whose pin is redundant (`pin_conditioning`), and a run in which
//! a wheel falls flat (a chassis on one or two wheels tips over) is
//! rejected (`reject_if_a_wheel_fell_flat`). Explicit regression tests hold
//! the minimal failing inputs found before.
//!
//! Dropping the rolling contact's moving-point term from the acceleration
//! bias makes the unprojected velocity drift 1e-1 (6e8 in these units).

use kane::constraints::{
    BallClosure, ConstrainedSystem, Constraint, ConstraintError, ConstraintSet,
    ConstraintWorkspace, RollingDisk,
};
use kane::ode::{Integrator, OdeError, Output, PostStep, Rk45, Rk45Options, Tolerances};
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity, Workspace};
use nalgebra::{DMatrix, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

const G: f64 = 9.81;
/// Integration tolerance (relative and absolute).
const TOL: f64 = 1e-10;

#[derive(Clone, Debug)]
struct Link {
    mass: f64,
    dims: [f64; 3],
    /// From the joint to the next joint (and the tip), body frame, m.
    vector: [f64; 3],
    /// Initial rotation vector of its spherical joint, rad.
    rotation: [f64; 3],
}

#[derive(Clone, Debug)]
struct Wheel {
    radius: f64,
    mass: f64,
    /// Axle position in the chassis frame, m, and axle direction.
    at: [f64; 3],
    axle: [f64; 3],
}

#[derive(Clone, Debug)]
struct Spec {
    chain: Vec<Link>,
    chassis_mass: f64,
    chassis_dims: [f64; 3],
    /// Chassis tilt (rotation vector), rad.
    tilt: [f64; 3],
    wheels: Vec<Wheel>,
    /// Random speeds before projection, one per generalized speed (cycled).
    speeds: Vec<f64>,
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn triple(lo: f64, hi: f64) -> impl Strategy<Value = [f64; 3]> {
    [lo..hi, lo..hi, lo..hi]
}

fn link() -> impl Strategy<Value = Link> {
    (
        0.3..3.0f64,
        triple(0.05, 0.4),
        triple(-0.6, 0.6),
        triple(-1.2, 1.2),
    )
        .prop_map(|(mass, dims, vector, rotation)| {
            // Keep the links at least 0.2 m long (a pin at a zero-length link's
            // tip would sit on the joint).
            let mut vector = vector;
            if v3(vector).norm() < 0.2 {
                vector[0] += 0.4;
            }
            Link {
                mass,
                dims,
                vector,
                rotation,
            }
        })
}

fn wheel() -> impl Strategy<Value = Wheel> {
    (
        0.15..0.5f64,
        0.2..2.0f64,
        triple(-0.6, 0.6),
        triple(-0.3, 0.3),
    )
        .prop_map(|(radius, mass, at, axle)| Wheel {
            radius,
            mass,
            at,
            // Mostly along y (a cart's axle), tilted at random.
            axle: [axle[0], 1.0, axle[2]],
        })
}

fn spec() -> impl Strategy<Value = Spec> {
    unfiltered_spec().prop_filter("a (nearly) straight chain: the pin is redundant", |s| {
        pin_conditioning(s) >= MIN_PIN_CONDITIONING
    })
}

fn unfiltered_spec() -> impl Strategy<Value = Spec> {
    (
        prop::collection::vec(link(), 0..=4),
        0.5..5.0f64,
        triple(0.2, 0.8),
        triple(-0.4, 0.4),
        prop::collection::vec(wheel(), 1..=2),
        prop::collection::vec(-2.0..2.0f64, 6..=6),
    )
        .prop_map(
            |(mut chain, chassis_mass, chassis_dims, tilt, wheels, speeds)| {
                // A pinned chain needs two links to move at all.
                if chain.len() == 1 {
                    chain.clear();
                }
                Spec {
                    chain,
                    chassis_mass,
                    chassis_dims,
                    tilt,
                    wheels,
                    speeds,
                }
            },
        )
}

/// The joints of the chain and its tip (the pinned point) at the initial
/// configuration, ground frame: joint `i + 1` sits at link `i`'s `vector`,
/// turned by the rotations of joints `0..=i`.
fn chain_points(spec: &Spec) -> Vec<Vector3<f64>> {
    let (mut p, mut r) = (Vector3::zeros(), UnitQuaternion::identity());
    let mut points = vec![p];
    for l in &spec.chain {
        r *= UnitQuaternion::from_scaled_axis(v3(l.rotation));
        p += r * v3(l.vector);
        points.push(p);
    }
    points
}

/// Conditioning `σ_min / σ_max` of the pin's three rows at the initial
/// configuration. The tip's velocity is `Σ ω_i × (tip − p_i)` over the
/// joints, so the rows are `[−[r_0]× … −[r_k]×]` (times rotations, which
/// keep the singular values), `r_i = tip − p_i`. Zero when the joints and
/// the tip are collinear: a straight chain cannot move its tip along its
/// line, and the pin is redundant. 1 without a chain.
fn pin_conditioning(spec: &Spec) -> f64 {
    let points = chain_points(spec);
    let Some((tip, joints)) = points.split_last().filter(|_| !spec.chain.is_empty()) else {
        return 1.0;
    };
    let mut rows = DMatrix::zeros(3, 3 * joints.len());
    for (i, p) in joints.iter().enumerate() {
        let block = (tip - p).cross_matrix();
        rows.view_mut((0, 3 * i), (3, 3)).copy_from(&block);
    }
    let sv = rows.singular_values();
    sv.min() / sv.max()
}

/// Below this [`pin_conditioning`] the generator rejects a chain as
/// (nearly) straight. At exactly straight the library rightly reports the
/// pin `Redundant`; near it the loop passes close to a singular
/// configuration, whose time scale shrinks with the distance from it (a
/// chain at 1e-5 needs more than 1e5 steps for 0.5 s at TOL; 1e-4 passes).
/// Random draws fall below 1e-3 about never; shrinking (towards zero
/// rotations and links along x) would otherwise end on a straight chain.
const MIN_PIN_CONDITIONING: f64 = 1e-3;

/// The model, its constraints and a state satisfying them.
fn build(spec: &Spec) -> (Model, ConstraintSet, Vec<f64>) {
    try_build(spec).unwrap()
}

/// [`build`], with the error of the speeds' projection (a redundant pin).
fn try_build(spec: &Spec) -> Result<(Model, ConstraintSet, Vec<f64>), kane::Error> {
    let mut mb = ModelBuilder::new();
    let mut parent = Parent::Ground;
    let mut at = Vector3::zeros();
    let mut chain_ids = Vec::new();
    for (i, l) in spec.chain.iter().enumerate() {
        let body = Body::cuboid(format!("link{i}"), l.mass, v3(l.dims))
            .unwrap()
            .with_center_of_mass(v3(l.vector) * 0.5)
            .unwrap();
        let id = mb
            .add_body(
                body,
                parent,
                Joint::spherical(format!("s{i}")).with_parent_placement(Isometry3::from_parts(
                    Translation3::from(at),
                    UnitQuaternion::identity(),
                )),
            )
            .unwrap();
        chain_ids.push(id);
        parent = id.into();
        at = v3(l.vector);
    }
    let chassis = mb
        .add_body(
            Body::cuboid("chassis", spec.chassis_mass, v3(spec.chassis_dims)).unwrap(),
            Parent::Ground,
            Joint::free("chassis"),
        )
        .unwrap();
    let mut wheel_ids = Vec::new();
    for (i, w) in spec.wheels.iter().enumerate() {
        let axle = v3(w.axle).normalize();
        let id = mb
            .add_body(
                Body::solid_cylinder(format!("wheel{i}"), w.mass, w.radius, 0.02, axle).unwrap(),
                chassis,
                Joint::revolute(format!("axle{i}"), axle)
                    .with_parent_placement(Isometry3::translation(w.at[0], w.at[1], w.at[2])),
            )
            .unwrap();
        wheel_ids.push((id, axle, w.radius));
    }
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = mb.build().unwrap();

    // Configuration: the chain's random rotations, the chassis tilted 2 m
    // away from the chain.
    let mut q = model.neutral_q();
    for (id, l) in chain_ids.iter().zip(&spec.chain) {
        let r = UnitQuaternion::from_scaled_axis(v3(l.rotation));
        let o = model.q_range(*id).unwrap().start;
        q[o..o + 4].copy_from_slice(&[r.w, r.i, r.j, r.k]);
    }
    let o = model.q_range(chassis).unwrap().start;
    let r = UnitQuaternion::from_scaled_axis(v3(spec.tilt));
    q[o..o + 7].copy_from_slice(&[2.0, 0.0, 1.0, r.w, r.i, r.j, r.k]);

    // Constraints made to hold at q: the chain's tip pinned where it is,
    // each wheel's ground plane at its current lowest point.
    let mut ws = Workspace::new(&model);
    let u0 = vec![0.0; model.nu()];
    let kin = model.kinematics(&mut ws, 0.0, &q, &u0).unwrap();
    let mut constraints: Vec<Box<dyn Constraint>> = Vec::new();
    if let (Some(&tip_body), Some(l)) = (chain_ids.last(), spec.chain.last()) {
        let tip = kin.point_position(tip_body, &v3(l.vector)).unwrap();
        constraints.push(Box::new(BallClosure::to_ground(
            "pin",
            tip_body,
            v3(l.vector),
            tip,
        )));
    }
    for (i, &(id, axle, radius)) in wheel_ids.iter().enumerate() {
        let c = kin.origin(id).unwrap();
        let a = kin.rotation(id).unwrap() * axle;
        let height = c.z - radius * (1.0 - a.z * a.z).sqrt();
        constraints.push(Box::new(
            RollingDisk::new(format!("wheel{i}"), id, Vector3::zeros(), axle, radius)
                .on_plane(Vector3::z(), height),
        ));
    }
    let set = ConstraintSet::new(&model, constraints).unwrap();
    let mut u: Vec<f64> = (0..model.nu())
        .map(|r| spec.speeds[r % spec.speeds.len()])
        .collect();
    let mut cws = ConstraintWorkspace::new(&model, &set).unwrap();
    set.project_speeds(&model, &mut cws, 0.0, &q, &mut u)?;
    q.extend_from_slice(&u);
    Ok((model, set, q))
}

/// A characteristic energy: kinetic energy plus m g (1 m) per body, J.
fn energy_scale(system: &mut ConstrainedSystem<'_>, y: &[f64]) -> f64 {
    let m = system.model().total_mass();
    system.kinematics(0.0, y).unwrap().kinetic_energy() + m * G
}

/// A characteristic speed: the largest |u|, at least 1.
fn speed_scale(model: &Model, y: &[f64]) -> f64 {
    y[model.nq()..].iter().fold(1.0f64, |m, x| m.max(x.abs()))
}

/// With `KANE_PROPERTIES_MEASURE=1`, prints a normalized drift (to size
/// the bounds: `... -- --nocapture | grep MEASURE`).
fn measure(what: &str, value: f64) {
    if std::env::var_os("KANE_PROPERTIES_MEASURE").is_some() {
        println!("MEASURE {what} {value:e}");
    }
}

fn options() -> Rk45Options {
    Rk45Options::with_tol(Tolerances {
        rtol: TOL,
        atol: TOL.into(),
    })
}

/// Kane's equations term by term at the initial state (see the module docs).
fn kanes_equations_hold(spec: &Spec) -> Result<(), TestCaseError> {
    let (model, set, y) = build(spec);
    let (q, u) = y.split_at(model.nq());
    let mut cws = ConstraintWorkspace::new(&model, &set).unwrap();
    let eval = set.evaluate(&model, &mut cws, 0.0, q, u).unwrap();
    let n = model.nu();
    let (dep, ind) = (
        eval.dependent_speeds().to_vec(),
        eval.independent_speeds().to_vec(),
    );
    let tree = eval;
    let mut fstar = vec![0.0; n];
    tree.generalized_inertia_forces(eval.udot(), &mut fstar)
        .unwrap();
    let total: Vec<f64> = (0..n)
        .map(|r| tree.generalized_active_forces()[r] + fstar[r])
        .collect();
    let scale = tree.mass_matrix().amax() * eval.udot().iter().fold(1.0f64, |m, x| m.max(x.abs()))
        + total.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    // Nᵀ (F + F*) = 0: (F + F*)_r + Σ_s (F + F*)_s A_sr = 0.
    for (j, &r) in ind.iter().enumerate() {
        let mut s = total[r];
        for (k, &d) in dep.iter().enumerate() {
            s += total[d] * eval.dependent_coefficient(k, j).unwrap();
        }
        prop_assert!(
            s.abs() < 1e-12 * scale,
            "Kane's equation {r}: {s:e} (scale {scale:e})"
        );
    }
    // F + F* + Aᵀ λ = 0 (the multipliers are the constraint forces).
    let lambda = eval.multipliers();
    for (r, t) in total.iter().enumerate() {
        let at_l: f64 = (0..set.rows())
            .map(|i| eval.jacobian_row(i).unwrap()[r] * lambda[i])
            .sum();
        prop_assert!(
            (t + at_l).abs() < 1e-11 * scale,
            "speed {r}: {:e}",
            t + at_l
        );
    }
    let c_scale = eval
        .acceleration_bias()
        .iter()
        .fold(1.0f64, |m, x| m.max(x.abs()));
    prop_assert!(eval.acceleration_residual() < 1e-12 * (c_scale + scale));
    prop_assert!(eval.velocity_residual() < 1e-13 * speed_scale(&model, &y));
    // Nᵀ M N: symmetric, positive definite.
    let mr = eval.constrained_mass_matrix();
    let mr = DMatrix::from_fn(mr.nrows(), mr.ncols(), |i, j| mr[(i, j)]);
    prop_assert!((&mr - mr.transpose()).amax() <= 1e-14 * mr.amax());
    let eig = mr.clone().symmetric_eigenvalues();
    prop_assert!(eig.min() > 1e-9 * eig.max(), "eigenvalues {eig}");
    Ok(())
}

/// Energy conservation over 1 s with a projection after every step, and
/// the velocity constraints after each projection.
fn energy_is_conserved(spec: &Spec) -> Result<(), TestCaseError> {
    let (model, set, y0) = build(spec);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let e0 = system.energy(0.0, &y0).unwrap();
    let scale = energy_scale(&mut system, &y0);
    let v_scale = speed_scale(&model, &y0);
    let mut projector = system.projector().unwrap();
    let mut check = system.clone();
    let mut worst_velocity = 0.0f64;
    let mut last = y0.clone();
    let mut stepper = Rk45::new(y0.len(), options()).unwrap();
    let run = Integrator::new()
        .output(Output::Final)
        .post_step(|t, y| {
            projector.project(t, y)?;
            worst_velocity = worst_velocity.max(check.velocity_residual(t, y)?.0);
            last.copy_from_slice(y);
            Ok(PostStep::Modified)
        })
        .run(&mut system, &mut stepper, 0.0, &y0, 1.0);
    let sol = match run {
        Ok(sol) => sol,
        Err(e) => return Err(run_failed(spec, &model, &last, e)),
    };
    let drift = (system.energy(1.0, &sol.y_final).unwrap() - e0).abs();
    measure("energy", drift / (TOL * scale));
    measure(
        "projected velocity residual",
        worst_velocity / (f64::EPSILON * v_scale),
    );
    // Round-off of the projection; the integration error at TOL.
    prop_assert!(
        worst_velocity < 1e-12 * v_scale,
        "velocity residual {worst_velocity:e}"
    );
    prop_assert!(
        drift < 100.0 * TOL * scale,
        "energy drift {drift:e} (scale {scale:e})"
    );
    Ok(())
}

/// The drift of the constraints over 0.3 s without projection.
fn constraints_drift_by_the_integration_error(spec: &Spec) -> Result<(), TestCaseError> {
    let (model, set, y0) = build(spec);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let v_scale = speed_scale(&model, &y0);
    let mut last = y0.clone();
    let mut stepper = Rk45::new(y0.len(), options()).unwrap();
    let run = Integrator::new()
        .output(Output::Final)
        .post_step(|_, y| {
            model.normalize_quaternions(&mut y[..model.nq()])?;
            last.copy_from_slice(y);
            Ok(PostStep::Projected)
        })
        .run(&mut system, &mut stepper, 0.0, &y0, 0.3);
    let sol = match run {
        Ok(sol) => sol,
        Err(e) => return Err(run_failed(spec, &model, &last, e)),
    };
    let (vel, _) = system.velocity_residual(0.3, &sol.y_final).unwrap();
    let (pos, _) = system.position_residual(0.3, &sol.y_final).unwrap();
    measure("unprojected velocity drift", vel / (TOL * v_scale));
    measure("unprojected position drift", pos / (TOL * v_scale));
    // A wrong acceleration bias of relative size δ drifts by ~δ v_scale t.
    prop_assert!(
        vel < 100.0 * TOL * v_scale,
        "velocity drift {vel:e} (scale {v_scale})"
    );
    prop_assert!(pos < 100.0 * TOL * v_scale, "position drift {pos:e}");
    Ok(())
}

/// Sine of the angle between each wheel's axle and the ground's normal at
/// the state `y` (0: the wheel lies flat).
fn wheel_tilt_sines(spec: &Spec, model: &Model, y: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    let (q, u) = y.split_at(model.nq());
    let kin = model.kinematics(&mut ws, 0.0, q, u).unwrap();
    (0..spec.wheels.len())
        .map(|i| {
            let id = model.body_id(&format!("wheel{i}")).unwrap();
            let a = kin.rotation(id).unwrap() * v3(spec.wheels[i].axle).normalize();
            a.x.hypot(a.y)
        })
        .collect()
}

/// Below this sine of the axle's tilt from the normal a wheel lies flat.
const FLAT: f64 = 1e-6;

/// Rejects a case whose integration failed because a wheel fell flat. The
/// chassis has only one or two wheels, so it can tip over within the run;
/// a flat wheel has no contact point and `RollingDisk`'s `Degenerate` error
/// is right. Only that case is rejected, and only after checking it: the
/// error is `Degenerate` for a wheel whose axle was within `FLAT` (1e-6
/// rad) of the normal at the last accepted step (the library's threshold is
/// 1e-8). The caller fails the case on any other error.
fn reject_if_a_wheel_fell_flat(
    spec: &Spec,
    model: &Model,
    last: &[f64],
    err: &kane::Error,
) -> Result<(), TestCaseError> {
    if let kane::Error::Constraint(ConstraintError::Degenerate { constraint, .. }) = err {
        let sines = wheel_tilt_sines(spec, model, last);
        if let Some(i) = (0..sines.len()).find(|i| *constraint == format!("wheel{i}")) {
            let why = format!("wheel {i} fell flat (tilt sine {:e})", sines[i]);
            prop_assume!(sines[i] >= FLAT, "{}", why);
        }
    }
    Ok(())
}

/// The failure of a run that did not end in a flat wheel.
fn run_failed(spec: &Spec, model: &Model, last: &[f64], err: OdeError) -> TestCaseError {
    let err = kane::Error::from(err);
    match reject_if_a_wheel_fell_flat(spec, model, last, &err) {
        Err(reject) => reject,
        Ok(()) => TestCaseError::fail(format!("the integration failed: {err}")),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn kanes_equations_hold_term_by_term_and_the_constrained_mass_matrix_is_spd(spec in spec()) {
        kanes_equations_hold(&spec)?;
    }

    #[test]
    fn energy_is_conserved_and_the_constraints_hold_after_every_projected_step(spec in spec()) {
        energy_is_conserved(&spec)?;
    }

    #[test]
    fn without_projection_the_constraints_drift_only_by_the_integration_error(spec in spec()) {
        constraints_drift_by_the_integration_error(&spec)?;
    }
}

#[test]
fn the_generator_makes_both_loops_and_wheels() {
    // Guard for the properties: a case with a chain has a pinned loop.
    let spec = Spec {
        chain: vec![
            Link {
                mass: 1.0,
                dims: [0.1, 0.1, 0.3],
                vector: [0.0, 0.0, -0.5],
                rotation: [0.3, 0.1, 0.0],
            },
            Link {
                mass: 1.0,
                dims: [0.1, 0.1, 0.3],
                vector: [0.4, 0.0, -0.3],
                rotation: [0.0, 0.5, 0.2],
            },
        ],
        chassis_mass: 2.0,
        chassis_dims: [0.6, 0.4, 0.2],
        tilt: [0.1, 0.0, 0.0],
        wheels: vec![Wheel {
            radius: 0.3,
            mass: 1.0,
            at: [0.3, 0.2, 0.0],
            axle: [0.0, 1.0, 0.0],
        }],
        speeds: vec![1.0, -0.5, 0.3, 0.7, -1.2, 0.4],
    };
    let (model, set, y) = build(&spec);
    assert_eq!((set.rows(), set.holonomic_rows()), (6, 4));
    assert_eq!(model.nu(), 3 + 3 + 6 + 1);
    // `chain_points` (behind the straight-chain filter) is the model's
    // geometry: the joints at the links' origins, the tip at the pin.
    let mut ws = Workspace::new(&model);
    let (q, u) = y.split_at(model.nq());
    let kin = model.kinematics(&mut ws, 0.0, q, u).unwrap();
    let points = chain_points(&spec);
    for (i, p) in points.iter().enumerate().take(spec.chain.len()) {
        let id = model.body_id(&format!("link{i}")).unwrap();
        assert!((kin.origin(id).unwrap() - p).norm() < 1e-15, "joint {i}");
    }
    let tip = model.body_id("link1").unwrap();
    let at = kin.point_position(tip, &v3(spec.chain[1].vector)).unwrap();
    assert!((at - points[2]).norm() < 1e-15);
    assert!(pin_conditioning(&spec) > 10.0 * MIN_PIN_CONDITIONING);
}

/// A wheel of the regression cases, axle along (x, 1, z).
fn wheel_at(radius: f64, mass: f64, at: [f64; 3], axle: [f64; 2]) -> Wheel {
    Wheel {
        radius,
        mass,
        at,
        axle: [axle[0], 1.0, axle[1]],
    }
}

/// Minimal failing inputs of the energy property (shrunk by proptest)
/// before the rolling disk formed n⊥ as a × (n × a): a chassis tips over,
/// its wheel comes within 1e-4 rad of lying flat, the contact height's
/// round-off grew to r ε / |n⊥| = 1e-12 m and the projector's Newton
/// iteration stalled above its 1e-12 (`AssemblyFailed` for `wheel0`). They
/// must pass, not be rejected as flat.
#[test]
fn regression_a_nearly_flat_wheel_is_projected_to_the_tolerance() {
    let cases = [
        Spec {
            chain: vec![],
            chassis_mass: 0.5,
            chassis_dims: [0.2; 3],
            tilt: [
                0.020439109904306696,
                0.04989806886026981,
                0.012989205541118815,
            ],
            wheels: vec![
                wheel_at(
                    0.21967887192298863,
                    0.2,
                    [
                        -0.02828774199311373,
                        -0.2169123606099359,
                        -0.32892457397023267,
                    ],
                    [-0.15505025050177695, 0.2817054493566988],
                ),
                wheel_at(
                    0.4048055140076966,
                    0.2,
                    [
                        -0.08851836356307981,
                        0.25831182120537316,
                        0.32386184906105736,
                    ],
                    [0.22263768205285342, 0.06633148404042126],
                ),
            ],
            speeds: vec![0.0; 6],
        },
        Spec {
            chain: vec![],
            chassis_mass: 4.425179140986553,
            chassis_dims: [0.302333637240158, 0.4242337070502482, 0.4070199868095578],
            tilt: [-0.1249555370789569, 0.0, 0.0],
            wheels: vec![wheel_at(
                0.2280870765582421,
                0.32353516167863416,
                [0.0, -0.4293971520361799, 0.2157373894912003],
                [0.23356370900262768, 0.0],
            )],
            speeds: vec![
                -1.630718538863206,
                0.0,
                0.0,
                1.9111499165078134,
                -1.9538946220090017,
                0.0,
            ],
        },
        Spec {
            chain: vec![],
            chassis_mass: 3.8275933750467734,
            chassis_dims: [0.2; 3],
            tilt: [
                0.30884302964415056,
                0.20274594683465383,
                -0.16938684631472442,
            ],
            wheels: vec![
                wheel_at(
                    0.3634529776351164,
                    0.2,
                    [
                        -0.3574490736255462,
                        0.39250180501572435,
                        -0.3986887694505386,
                    ],
                    [-0.1578710816289725, 0.09561541628183336],
                ),
                wheel_at(
                    0.29567861851990357,
                    0.2,
                    [-0.3826432705695725, -0.4677882958139106, 0.5090009502394582],
                    [-0.25663587284528744, 0.2873432198562624],
                ),
            ],
            speeds: vec![0.0; 6],
        },
    ];
    for (i, spec) in cases.iter().enumerate() {
        if let Err(e) = energy_is_conserved(spec) {
            panic!("case {i}: {e}");
        }
    }
}

/// The minimal input proptest reported as `Redundant { constraint: "pin",
/// row: 0, pivot: 0.0, t: 0.0 }`: shrinking a failing case moves the
/// chain's rotations and the links' off-axis components to zero, and a
/// chain straight along x cannot move its tip along x (the pin's x row is
/// zero). The library's error is right; the generator no longer makes it.
#[test]
fn regression_a_straight_chain_is_redundant_and_not_generated() {
    let link = |x: f64| Link {
        mass: 0.3,
        dims: [0.05; 3],
        vector: [x, 0.0, 0.0],
        rotation: [0.0; 3],
    };
    let spec = Spec {
        chain: vec![link(0.4), link(0.4)],
        chassis_mass: 0.5,
        chassis_dims: [0.2; 3],
        tilt: [0.0; 3],
        wheels: vec![wheel_at(0.15, 0.2, [0.0; 3], [0.0; 2])],
        speeds: vec![0.0; 6],
    };
    match try_build(&spec) {
        Err(kane::Error::Constraint(ConstraintError::Redundant { constraint, .. })) => {
            assert_eq!(constraint, "pin")
        }
        other => panic!("expected the pin to be redundant, got {:?}", other.err()),
    }
    assert_eq!(pin_conditioning(&spec), 0.0);
    assert!(pin_conditioning(&spec) < MIN_PIN_CONDITIONING);
}

/// A minimal failing input of the term-by-term property (shrunk by
/// proptest; seed 5 of 400 cases): two wheels on a tilted chassis, no
/// chain. One projection `u ← u − Aᵀ (A Aᵀ)⁻¹ (A u + b)` left a velocity
/// residual of 2e-13 (the normal equations square the rows' condition);
/// `project_speeds` refines once, which brings it to round-off.
#[test]
fn regression_projected_speeds_satisfy_the_constraints_to_round_off() {
    let spec = Spec {
        chain: vec![],
        chassis_mass: 0.5,
        chassis_dims: [0.2; 3],
        tilt: [
            -0.27975662796718803,
            -0.2895665635909675,
            0.22882455098987572,
        ],
        wheels: vec![
            wheel_at(
                0.15,
                0.2,
                [0.3721840274889713, -0.3753700166043334, 0.4795990392178392],
                [-0.28680032486835394, 0.0],
            ),
            wheel_at(
                0.15,
                0.2,
                [
                    0.09587378569832476,
                    -0.0324379574964866,
                    -0.5546716269591541,
                ],
                [0.0, 0.11689478834479987],
            ),
        ],
        speeds: vec![0.0, 1.9301965628288325, 0.0, 0.0, 0.0, 0.0],
    };
    if let Err(e) = kanes_equations_hold(&spec) {
        panic!("{e}");
    }
}
