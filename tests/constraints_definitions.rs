//! Constraint behaviour no other test pins down: a rheonomic constraint
//! (b ≠ 0, c ≠ 0) against its closed form, invalid hinge and ball
//! definitions refused for the right reason (the exact variant and the
//! parameter at fault), bodies of another model refused, and the 1e-12
//! threshold on axes and normals (a vector of norm exactly 1e-12 is refused).

use kane::constraints::{
    BallClosure, Constraint, ConstraintError, ConstraintRows, ConstraintSet, ConstraintWorkspace,
    HingeClosure, RollingDisk,
};
use kane::{Body, BodyId, Error, Joint, Kinematics, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Vector3};

/// Two rods hinged about z in series (an arm), under gravity along −y.
fn arm() -> (Model, BodyId, BodyId) {
    let rod = |name: &str| {
        Body::slender_rod(name, 1.0, 0.5, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.25, 0.0, 0.0))
            .unwrap()
    };
    let mut mb = ModelBuilder::new();
    let a = mb
        .add_body(
            rod("upper"),
            Parent::Ground,
            Joint::revolute("shoulder", Vector3::z()),
        )
        .unwrap();
    let b = mb
        .add_body(
            rod("lower"),
            a,
            Joint::revolute("elbow", Vector3::z())
                .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0)),
        )
        .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -9.81, 0.0),
    });
    (mb.build().unwrap(), a, b)
}

/// One free body (six speeds: room for a hinge's five rows).
fn free_body() -> (Model, BodyId) {
    let mut mb = ModelBuilder::new();
    let a = mb
        .add_body(
            Body::cuboid("box", 2.0, Vector3::new(0.3, 0.2, 0.1)).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    (mb.build().unwrap(), a)
}

/// The shoulder angle driven by a law of time, `θ1(t) = A sin(Ω t)`, as a
/// rheonomic constraint: `f = θ1 − A sin Ω t`, one holonomic row with
/// `A = [1, 0]`, `b = −A Ω cos Ω t` and `c = d/dt (A u + b) = A Ω² sin Ω t`.
#[derive(Debug)]
struct DrivenShoulder;

const AMP: f64 = 0.3;
const OMEGA: f64 = 2.5;

impl Constraint for DrivenShoulder {
    fn name(&self) -> &str {
        "driven shoulder"
    }
    fn rows(&self) -> usize {
        1
    }
    fn holonomic_rows(&self) -> usize {
        1
    }
    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        let t = kin.time();
        rows.a_row_mut(0)[0] = 1.0;
        *rows.b_mut(0) = -AMP * OMEGA * (OMEGA * t).cos();
        *rows.bias_mut(0) = AMP * OMEGA * OMEGA * (OMEGA * t).sin();
        Ok(())
    }
    fn position_error(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), Error> {
        out[0] = kin.q()[0] - AMP * (OMEGA * kin.time()).sin();
        Ok(())
    }
}

#[test]
fn rheonomic_constraint_residual_bias_and_motion_follow_the_driving_law() {
    // Catches `A u + b` formed as `A u − b` in either velocity residual, and
    // an acceleration bias replaced by a constant: at t = 0.7 the law gives
    // b = −0.3 · 2.5 cos 1.75 = 0.1334..., c = 1.8423..., both far from 0, ±1.
    let (model, _, _) = arm();
    let set = ConstraintSet::new(&model, vec![Box::new(DrivenShoulder)]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let t = 0.7;
    let b = -AMP * OMEGA * (OMEGA * t).cos();
    let c = AMP * OMEGA * OMEGA * (OMEGA * t).sin();
    let q = [AMP * (OMEGA * t).sin(), -0.6];
    // On the constraint: u1 = A Ω cos Ω t = −b; off it by 0.25 rad/s.
    let off = 0.25;
    let u = [-b + off, 1.1];
    let (res, owner) = set.velocity_residual(&model, &mut ws, t, &q, &u).unwrap();
    assert!((res - off).abs() < 1e-15, "set residual {res} vs {off}");
    assert_eq!(owner, Some(0));
    let eval = set.evaluate(&model, &mut ws, t, &q, &u).unwrap();
    assert!((eval.velocity_residual() - off).abs() < 1e-15);
    assert_eq!(eval.velocity_term(), &[b]);
    assert_eq!(eval.acceleration_bias(), &[c]);
    // A du/dt + c = 0: the shoulder's angular acceleration is the law's,
    // d²/dt² (A sin Ω t) = −A Ω² sin Ω t.
    let want = -AMP * OMEGA * OMEGA * (OMEGA * t).sin();
    assert!(
        (eval.udot()[0] - want).abs() < 1e-12 * want.abs(),
        "{:?}",
        eval.udot()
    );
    assert!(eval.acceleration_residual() < 1e-14);
    // On the constraint the residual vanishes.
    let on = [-b, 1.1];
    let (res, _) = set.velocity_residual(&model, &mut ws, t, &q, &on).unwrap();
    assert!(res < 1e-16, "{res}");
    // And at t = 0 the constraint and the set agree that q = 0 is on it.
    let (pos, _) = set
        .position_residual(&model, &mut ws, 0.0, &[0.0, 0.3])
        .unwrap();
    assert_eq!(pos, 0.0);
}

/// Refusal by `ConstraintSet::new` as `InvalidDefinition` of constraint
/// `name` whose reason mentions `what`.
fn refused(model: &Model, c: Box<dyn Constraint>, name: &str, what: &str) {
    match ConstraintSet::new(model, vec![c]) {
        Err(Error::Constraint(ConstraintError::InvalidDefinition { constraint, reason })) => {
            assert_eq!(constraint, name);
            assert!(
                reason.contains(what),
                "{name}: reason {reason:?} should name {what:?}"
            );
        }
        other => panic!("{name}: expected InvalidDefinition naming {what:?}, got {other:?}"),
    }
}

#[test]
fn invalid_hinge_definitions_are_refused_naming_the_parameter() {
    // Catches `HingeClosure::check` replaced by `Ok(())`: each of these would
    // otherwise build a set whose rows are zero or NaN.
    let (model, a, b) = arm();
    let (z, p) = (Vector3::z(), Vector3::zeros());
    let nan = Vector3::new(f64::NAN, 0.0, 1.0);
    let cases: Vec<(HingeClosure, &str)> = vec![
        (
            HingeClosure::new("h", a, p, Vector3::zeros(), b, p, z),
            "axis_a",
        ),
        (
            HingeClosure::new("h", a, p, z, b, p, Vector3::zeros()),
            "axis_b",
        ),
        (HingeClosure::new("h", a, p, nan, b, p, z), "axis_a"),
        (HingeClosure::to_ground("h", a, p, z, p, nan), "axis_b"),
        (
            HingeClosure::to_ground("h", a, p, z * 1e-12, p, z),
            "axis_a",
        ),
        (
            HingeClosure::new("h", a, p, z, a, p, z),
            "two different bodies",
        ),
        (
            HingeClosure::new("h", a, Vector3::new(0.0, f64::INFINITY, 0.0), z, b, p, z),
            "point_a",
        ),
        (HingeClosure::new("h", a, p, z, b, nan, z), "point_b"),
        (
            HingeClosure::to_ground("h", a, p, z, nan, z),
            "ground point",
        ),
    ];
    for (c, what) in cases {
        refused(&model, Box::new(c), "h", what);
    }
    // A hinge with valid axes is accepted (the axes need not be unit).
    let (free, f) = free_body();
    let ok = HingeClosure::to_ground("h", f, p, z * 3.0, p, z * 1e-11);
    if let Err(e) = ConstraintSet::new(&free, vec![Box::new(ok)]) {
        panic!("{e:?}");
    }
}

/// A model with three bodies: its ids are "ghosts" in `arm()`'s model (the
/// third has an index `arm()` does not have; the first two have indices it
/// has, but belong to another model).
fn other_model_bodies() -> Vec<BodyId> {
    let mut mb = ModelBuilder::new();
    let mut parent = Parent::Ground;
    let mut ids = Vec::new();
    for name in ["x", "y", "z"] {
        let id = mb
            .add_body(
                Body::sphere(name, 1.0, 0.1).unwrap(),
                parent,
                Joint::revolute(name, Vector3::z()),
            )
            .unwrap();
        parent = id.into();
        ids.push(id);
    }
    mb.build().unwrap();
    ids
}

#[test]
fn bodies_of_another_model_are_refused_as_invalid_definitions() {
    // Catches the ball closure's body check (shared by the hinge) replaced by
    // `Ok(())`: a foreign id whose index exists in this model would otherwise
    // silently constrain this model's body of that index.
    let (model, a, _) = arm();
    let (p, z) = (Vector3::zeros(), Vector3::z());
    for ghost in other_model_bodies() {
        refused(
            &model,
            Box::new(BallClosure::to_ground("ball", ghost, p, p)),
            "ball",
            "body",
        );
        refused(
            &model,
            Box::new(BallClosure::new("ball", a, p, ghost, p)),
            "ball",
            "body",
        );
        refused(
            &model,
            Box::new(BallClosure::new("ball", ghost, p, a, p)),
            "ball",
            "body",
        );
        refused(
            &model,
            Box::new(HingeClosure::new("hinge", a, p, z, ghost, p, z)),
            "hinge",
            "body",
        );
        refused(
            &model,
            Box::new(HingeClosure::to_ground("hinge", ghost, p, z, p, z)),
            "hinge",
            "body",
        );
        refused(
            &model,
            Box::new(RollingDisk::new("disk", ghost, p, z, 0.1)),
            "disk",
            "body",
        );
    }
}

#[test]
fn axes_and_normals_of_norm_exactly_1e_12_are_refused() {
    // The documented threshold: a direction must have a norm above 1e-12.
    // Catches `n > 1e-12` loosened to `n >= 1e-12`.
    let tiny = Vector3::new(1e-12, 0.0, 0.0);
    assert_eq!(tiny.norm(), 1e-12);
    let (model, a, _) = arm();
    let p = Vector3::zeros();
    refused(
        &model,
        Box::new(RollingDisk::new("disk", a, p, tiny, 0.1)),
        "disk",
        "axis",
    );
    refused(
        &model,
        Box::new(RollingDisk::new("disk", a, p, Vector3::y(), 0.1).on_plane(tiny, 0.0)),
        "disk",
        "plane normal",
    );
    refused(
        &model,
        Box::new(HingeClosure::to_ground("h", a, p, tiny, p, Vector3::x())),
        "h",
        "axis_a",
    );
    refused(
        &model,
        Box::new(HingeClosure::to_ground("h", a, p, Vector3::x(), p, tiny)),
        "h",
        "axis_b",
    );
    refused(
        &model,
        Box::new(BallClosure::to_ground("b", a, p, p).in_plane(tiny)),
        "b",
        "plane normal",
    );
    // Just above the threshold they are accepted (and normalized).
    let above = tiny * (1.0 + 1e-15);
    assert!(above.norm() > 1e-12);
    let (free, f) = free_body();
    let disk = RollingDisk::new("disk", f, p, above, 0.1).on_plane(above.yzx(), 0.0);
    if let Err(e) = ConstraintSet::new(&free, vec![Box::new(disk.clone())]) {
        panic!("{e:?}");
    }
    assert_eq!(disk.directions()[0], Vector3::z());
    let ball = BallClosure::to_ground("b", a, p, p).in_plane(above);
    if let Err(e) = ConstraintSet::new(&model, vec![Box::new(ball.clone())]) {
        panic!("{e:?}");
    }
    assert_eq!(ball.directions().len(), 2);
}

/// A nonholonomic user constraint `u0 + 2 u1 + 0.3 = 0` that keeps the
/// trait's defaults (no holonomic rows, no position error, no check).
#[derive(Debug)]
struct SkewedSpeeds;

impl Constraint for SkewedSpeeds {
    fn name(&self) -> &str {
        "skewed"
    }
    fn rows(&self) -> usize {
        1
    }
    fn velocity_rows(
        &self,
        _kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        rows.a_row_mut(0).copy_from_slice(&[1.0, 2.0]);
        *rows.b_mut(0) = 0.3;
        Ok(())
    }
}

#[test]
fn default_constraint_is_nonholonomic_and_its_coefficients_are_bounded() {
    // Catches the trait's default `holonomic_rows` returning 1, and
    // `dependent_coefficient` answering for k = m.
    let (model, _, _) = arm();
    let set = ConstraintSet::new(&model, vec![Box::new(SkewedSpeeds)]).unwrap();
    assert_eq!((set.rows(), set.holonomic_rows()), (1, 0));
    assert_eq!(SkewedSpeeds.holonomic_rows(), 0);
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    // No position constraint: any configuration is on it.
    let (pos, owner) = set
        .position_residual(&model, &mut ws, 0.0, &[0.4, -1.0])
        .unwrap();
    assert_eq!((pos, owner), (0.0, None));
    let q = [0.4, -1.0];
    let u = [1.0, -0.65];
    let eval = set.evaluate(&model, &mut ws, 0.0, &q, &u).unwrap();
    // Complete pivoting picks the larger coefficient: u1 depends on u0,
    // u1 = −u0/2 − 0.15, so A_dr = −1/2.
    assert_eq!(eval.dependent_speeds(), &[1]);
    assert_eq!(eval.independent_speeds(), &[0]);
    assert_eq!(eval.dependent_coefficient(0, 0), Some(-0.5));
    assert_eq!(eval.dependent_coefficient(1, 0), None);
    assert_eq!(eval.dependent_coefficient(0, 1), None);
    assert!(eval.velocity_residual() < 1e-16);
}
