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

mod checks;
mod generator;
mod regressions;
