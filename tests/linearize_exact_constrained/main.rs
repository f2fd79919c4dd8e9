//! The exact linearization of constrained systems
//! (`Linearizer::jacobian(JacobianMethod::Exact)` with constraints, issue 23):
//! against the four-bar's closed form, against the Richardson-extrapolated
//! central differences of the same linearizer (the default method, an
//! independent formulation: it differentiates the evaluated rates, never the
//! row tangents), and the Whipple bicycle's eigenvalues against those of the
//! benchmark's published matrices (Meijaard et al. 2007, /work/shared/WHIPPLE.md).
//!
//! Richardson's accuracy here: truncation O(h⁶) at h = 1e-2 and round-off
//! ~ε/h, about 1e-12 relative to the largest entry of A (module docs of
//! `linearize`). The comparisons use 1e-10 of the largest entry: a factor
//! of ~100 above the measured agreement (printed by each test).

use kane::constraints::{
    BallClosure, Constraint, ConstraintRows, ConstraintSet, ConstraintWorkspace, HingeClosure,
    RollingDisk,
};
use kane::linearize::{LinearModel, Linearizer};
use kane::models::bicycle::{WhippleBicycle, WhippleParams};
use kane::{
    Body, Error, EvalError, JacobianMethod, Joint, Kinematics, Model, ModelBuilder, Parent,
    UniformGravity,
};
use nalgebra::{DMatrix, Isometry3, Matrix2, Matrix3, Matrix4, UnitQuaternion, Vector3};
use proptest::prelude::*;

mod bicycle;
#[path = "../common/four_bar.rs"]
mod four_bar;
use bicycle::{bicycle_both, bicycle_state};

/// Both linearizations of `(model, set)` at `(q, u)` with the given split.
fn both(
    model: &Model,
    set: &ConstraintSet,
    split: Option<(&[usize], &[usize])>,
    inputs: &[usize],
    q: &[f64],
    u: &[f64],
) -> (LinearModel, LinearModel) {
    let lin = |method: JacobianMethod| {
        let mut l = Linearizer::new(model, set)
            .unwrap()
            .inputs(inputs)
            .jacobian(method);
        if let Some((c, s)) = split {
            l = l.independent_coordinates(c).independent_speeds(s);
        }
        l.linearize(0.0, q, u).unwrap()
    };
    (
        lin(JacobianMethod::Exact),
        lin(JacobianMethod::FiniteDifference),
    )
}

/// `max |X − Y| / max(|Y|, 1)`.
fn rel(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    (x - y).amax() / y.amax().max(1.0)
}

fn assert_agree(exact: &LinearModel, fd: &LinearModel, what: &str) -> f64 {
    assert_eq!(exact.coordinates, fd.coordinates, "{what}");
    assert_eq!(exact.speeds, fd.speeds, "{what}");
    let (ea, eb) = (rel(&exact.a, &fd.a), rel(&exact.b, &fd.b));
    assert!(
        ea < 1e-10 && eb < 1e-10,
        "{what}: exact A differs from Richardson's by {ea:e} (B {eb:e})\nexact {:.8}\nrichardson {:.8}",
        exact.a,
        fd.a
    );
    ea.max(eb)
}

#[test]
fn four_bar_exact_a_matches_the_closed_form() {
    // The closed form θ̈(θ, θ̇) of `common/four_bar.rs`, differentiated by
    // Richardson differences of h = 1e-3, h/2 (accurate to ~1e-12; see
    // tests/linearize_four_bar.rs): independent of the code under test.
    let (theta, theta_dot) = (1.0, 1.7);
    let f = |th: f64, w: f64| four_bar::closed_form(th, w, 0.2, 0.3).2[0];
    let derivative = |g: &dyn Fn(f64) -> f64, x: f64| {
        let d = |h: f64| (g(x + h) - g(x - h)) / (2.0 * h);
        (4.0 * d(0.5e-3) - d(1e-3)) / 3.0
    };
    let (model, set) = four_bar::model();
    let (q, u, _) = four_bar::closed_form(theta, theta_dot, 0.2, 0.3);
    let (exact, fd) = both(&model, &set, Some((&[0, 2], &[0, 2])), &[0], &q, &u);
    let mut want = DMatrix::<f64>::zeros(4, 4);
    want[(0, 2)] = 1.0;
    want[(1, 3)] = 1.0;
    want[(2, 0)] = derivative(&|th| f(th, theta_dot), theta);
    want[(2, 2)] = derivative(&|w| f(theta, w), theta_dot);
    let scale = want[(2, 0)].abs();
    let e = (&exact.a - &want).amax() / scale;
    let d = assert_agree(&exact, &fd, "four-bar");
    println!("four-bar: exact A against the closed form {e:.1e}, against Richardson {d:.1e}");
    assert!(e < 1e-11, "{e:e}\n{}", exact.a);
}

#[test]
fn four_bar_exact_matches_richardson_with_the_automatic_split() {
    let (model, set) = four_bar::model();
    let mut worst = 0.0f64;
    for (theta, rate) in [(0.3, -2.0), (1.0, 1.7), (2.5, 0.4), (-1.2, 3.0)] {
        let (q, u, _) = four_bar::closed_form(theta, rate, 0.4, -0.7);
        let (exact, fd) = both(&model, &set, None, &[0, 1, 3], &q, &u);
        worst = worst.max(assert_agree(&exact, &fd, "four-bar"));
    }
    println!("four-bar, automatic split: exact against Richardson {worst:.1e}");
}

/// A floating base (a 5 kg box) with two limbs of two 1 kg rods each
/// (revolute about z, then y), their tips joined by a ball closure: a loop
/// in a floating tree, under gravity. The tips coincide at q = 0.
fn floating_loop() -> (Model, ConstraintSet) {
    let rod = |name: &str| {
        Body::slender_rod(name, 1.0, 0.3, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.15, 0.0, 0.0))
            .unwrap()
    };
    let mut mb = ModelBuilder::new();
    let base = mb
        .add_body(
            Body::new("base", 5.0, Vector3::zeros(), Matrix3::identity() * 0.13).unwrap(),
            Parent::Ground,
            Joint::free("base"),
        )
        .unwrap();
    let mut tips = Vec::new();
    for (side, y) in [("a", 0.2), ("b", -0.2)] {
        let l1 = mb
            .add_body(
                rod(&format!("{side}1")),
                base,
                Joint::revolute(format!("{side}z"), Vector3::z())
                    .with_parent_placement(Isometry3::translation(0.0, y, 0.0)),
            )
            .unwrap();
        let l2 = mb
            .add_body(
                rod(&format!("{side}2")),
                l1,
                Joint::revolute(format!("{side}y"), Vector3::y())
                    .with_parent_placement(Isometry3::translation(0.3, 0.0, 0.0)),
            )
            .unwrap();
        tips.push(l2);
    }
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = mb.build().unwrap();
    let closure = BallClosure::new(
        "tips",
        tips[0],
        Vector3::new(0.3, 0.0, 0.0),
        tips[1],
        Vector3::new(0.3, 0.4, 0.0),
    );
    let set = ConstraintSet::new(&model, vec![Box::new(closure)]).unwrap();
    (model, set)
}

/// A free body hinged to the ground at its origin about z (the module
/// example of `linearize`): one coordinate and one speed remain.
fn hinged_pendulum() -> (Model, ConstraintSet) {
    let mut mb = ModelBuilder::new();
    let bob = Body::sphere("bob", 2.0, 0.1)
        .unwrap()
        .with_center_of_mass(Vector3::new(0.4, 0.1, 0.05))
        .unwrap();
    let b = mb
        .add_body(bob, Parent::Ground, Joint::free("free"))
        .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -9.81, 0.0),
    });
    let model = mb.build().unwrap();
    let hinge = HingeClosure::to_ground(
        "pivot",
        b,
        Vector3::zeros(),
        Vector3::z(),
        Vector3::zeros(),
        Vector3::z(),
    );
    let set = ConstraintSet::new(&model, vec![Box::new(hinge)]).unwrap();
    (model, set)
}

/// Two free bodies hinged to each other (a loop between two tree
/// branches, both moving): the hinge's axis rows turn with both bodies.
/// The hinge sits at `H_A` on A (axis `α_A`) and `H_B` on B.
const H_A: [f64; 3] = [0.3, -0.1, 0.2];
const H_B: [f64; 3] = [-0.2, 0.15, 0.05];

fn alpha_a() -> Vector3<f64> {
    Vector3::new(0.3, 0.5, 0.8).normalize()
}

/// B's attitude relative to A at zero hinge angle.
fn r0() -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.4, -0.3, 0.9)
}

fn hinged_pair() -> (Model, ConstraintSet) {
    let mut mb = ModelBuilder::new();
    let box_body = |name: &str, m: f64, c: Vector3<f64>| {
        Body::new(
            name,
            m,
            c,
            Matrix3::new(0.3, 0.02, -0.01, 0.02, 0.2, 0.03, -0.01, 0.03, 0.25),
        )
        .unwrap()
    };
    let a = mb
        .add_body(
            box_body("A", 3.0, Vector3::new(0.05, 0.1, -0.02)),
            Parent::Ground,
            Joint::free("A"),
        )
        .unwrap();
    let b = mb
        .add_body(
            box_body("B", 2.0, Vector3::new(-0.1, 0.0, 0.07)),
            Parent::Ground,
            Joint::free("B"),
        )
        .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = mb.build().unwrap();
    let alpha_b = r0().inverse() * alpha_a();
    let hinge = HingeClosure::new(
        "hinge",
        a,
        Vector3::from(H_A),
        alpha_a(),
        b,
        Vector3::from(H_B),
        alpha_b,
    );
    let set = ConstraintSet::new(&model, vec![Box::new(hinge)]).unwrap();
    (model, set)
}

/// A thin disk (radius 0.3 m, 1.5 kg) on a free joint rolling on z = 0.
fn rolling_coin() -> (Model, ConstraintSet) {
    let (m, r) = (1.5, 0.3);
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.25, 0.5, 0.25)) * (m * r * r);
    let mut mb = ModelBuilder::new();
    let d = mb
        .add_body(
            Body::new("disk", m, Vector3::zeros(), inertia).unwrap(),
            Parent::Ground,
            Joint::free("free"),
        )
        .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = mb.build().unwrap();
    let wheel = RollingDisk::new("contact", d, Vector3::zeros(), Vector3::y(), r);
    let set = ConstraintSet::new(&model, vec![Box::new(wheel)]).unwrap();
    (model, set)
}

/// Assembles the guess `(q, u)` onto the constraints (positions to
/// round-off, then the dependent speeds).
fn assemble(model: &Model, set: &ConstraintSet, q: &mut [f64], u: &mut [f64]) {
    let mut ws = ConstraintWorkspace::new(model, set).unwrap();
    set.assemble(model, &mut ws, 0.0, q, u, 1e-14).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn bicycle_random_states(
        v in 0.0..10.0f64, lean in -0.5..0.5f64, steer in -0.6..0.6f64,
        lean_rate in -2.0..2.0f64, steer_rate in -3.0..3.0f64,
    ) {
        let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
        let y = bicycle_state(&bike, [v, lean, steer, lean_rate, steer_rate]);
        let (exact, fd) = bicycle_both(&bike, &y);
        assert_agree(&exact, &fd, "bicycle");
    }

    #[test]
    fn floating_loop_random_states(
        euler in prop::array::uniform3(-3.0..3.0f64),
        p in prop::array::uniform3(-1.0..1.0f64),
        angles in prop::array::uniform4(-0.4..0.4f64),
        u in prop::array::uniform10(-1.5..1.5f64),
    ) {
        let (model, set) = floating_loop();
        let r = UnitQuaternion::from_euler_angles(euler[0], euler[1], euler[2]);
        let mut q = vec![p[0], p[1], p[2], r.w, r.i, r.j, r.k];
        // The loop holds the limbs mirror-symmetric: start near that.
        q.extend_from_slice(&[angles[0], angles[1], -angles[0], angles[1]]);
        let mut u = u.to_vec();
        assemble(&model, &set, &mut q, &mut u);
        let (exact, fd) = both(&model, &set, None, &[6, 9], &q, &u);
        assert_agree(&exact, &fd, "floating loop");
    }

    #[test]
    fn hinged_pendulum_random_states(theta in -3.0..3.0f64, w in -4.0..4.0f64) {
        let (model, set) = hinged_pendulum();
        let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
        let mut q = vec![0.0, 0.0, 0.0, r.w, r.i, r.j, r.k];
        let mut u = vec![0.0, 0.0, 0.0, 0.0, 0.0, w];
        assemble(&model, &set, &mut q, &mut u);
        let (exact, fd) = both(&model, &set, None, &[5], &q, &u);
        assert_agree(&exact, &fd, "hinged pendulum");
    }

    #[test]
    fn hinged_pair_random_states(
        euler in prop::array::uniform3(-3.0..3.0f64),
        p in prop::array::uniform3(-1.0..1.0f64),
        gamma in -3.0..3.0f64,
        u in prop::array::uniform12(-2.0..2.0f64),
    ) {
        let (model, set) = hinged_pair();
        let ra = UnitQuaternion::from_euler_angles(euler[0], euler[1], euler[2]);
        let rb = ra * UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(alpha_a()), gamma) * r0();
        let pa = Vector3::from(p);
        let pb = pa + ra * Vector3::from(H_A) - rb * Vector3::from(H_B);
        let mut q = vec![pa.x, pa.y, pa.z, ra.w, ra.i, ra.j, ra.k];
        q.extend_from_slice(&[pb.x, pb.y, pb.z, rb.w, rb.i, rb.j, rb.k]);
        let mut u = u.to_vec();
        assemble(&model, &set, &mut q, &mut u);
        let (exact, fd) = both(&model, &set, None, &[3, 10], &q, &u);
        assert_agree(&exact, &fd, "hinged pair");
    }

    #[test]
    fn rolling_coin_random_states(
        heading in -3.0..3.0f64, tilt in -1.0..1.0f64, spin_angle in -3.0..3.0f64,
        w in prop::array::uniform3(-5.0..5.0f64),
    ) {
        let (model, set) = rolling_coin();
        let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), spin_angle);
        let mut q = vec![0.2, -0.1, 0.3, r.w, r.i, r.j, r.k];
        let mut u = vec![0.0, 0.0, 0.0, w[0], w[1], w[2]];
        assemble(&model, &set, &mut q, &mut u);
        let (exact, fd) = both(&model, &set, None, &[4], &q, &u);
        assert_agree(&exact, &fd, "rolling coin");
    }
}

/// A user constraint (the pendulum's bob held at x velocity zero) that
/// offers no row tangents.
#[derive(Debug)]
struct NoTangents(kane::BodyId);

impl Constraint for NoTangents {
    fn name(&self) -> &str {
        "no tangents"
    }
    fn rows(&self) -> usize {
        1
    }
    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        rows.add_point_velocity(0, kin, self.0, &Vector3::zeros(), &Vector3::x(), 1.0)
    }
}

#[test]
fn a_constraint_without_row_tangents_is_refused_by_name() {
    let mut mb = ModelBuilder::new();
    let b = mb
        .add_body(
            Body::sphere("bob", 1.0, 0.1).unwrap(),
            Parent::Ground,
            Joint::free("free"),
        )
        .unwrap();
    let model = mb.build().unwrap();
    let set = ConstraintSet::new(&model, vec![Box::new(NoTangents(b))]).unwrap();
    let q = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let mut lin = Linearizer::new(&model, &set)
        .unwrap()
        .jacobian(JacobianMethod::Exact);
    let e = lin.linearize(0.0, &q, &[0.0; 6]).unwrap_err();
    match e {
        Error::Eval(EvalError::DerivativesUnavailable { element, .. }) => {
            assert!(element.contains("no tangents"), "{element}")
        }
        other => panic!("{other:?}"),
    }
    // Richardson still linearizes it, and the linearizer stays usable.
    let mut fd = Linearizer::new(&model, &set).unwrap();
    assert!(fd.linearize(0.0, &q, &[0.0; 6]).is_ok());
}

/// The four-bar's closure at B written as a user constraint with the public
/// helpers (rows, position errors and row tangents): the exact
/// linearization through `RowTangents::add_point_velocity` matches the
/// built-in `BallClosure`'s and Richardson's.
#[derive(Debug)]
struct UserBall {
    coupler: kane::BodyId,
    rocker: kane::BodyId,
}

impl UserBall {
    const DIRS: [Vector3<f64>; 2] = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0)];
    fn ends(&self) -> [(kane::BodyId, Vector3<f64>, f64); 2] {
        [
            (self.coupler, Vector3::new(four_bar::B, 0.0, 0.0), 1.0),
            (self.rocker, Vector3::new(four_bar::C, 0.0, 0.0), -1.0),
        ]
    }
}

impl Constraint for UserBall {
    fn name(&self) -> &str {
        "user ball"
    }
    fn rows(&self) -> usize {
        2
    }
    fn holonomic_rows(&self) -> usize {
        2
    }
    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        for (i, e) in Self::DIRS.iter().enumerate() {
            for (body, point, scale) in self.ends() {
                rows.add_point_velocity(i, kin, body, &point, e, scale)?;
            }
        }
        Ok(())
    }
    fn position_error(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), Error> {
        let [(a, pa, _), (b, pb, _)] = self.ends();
        let d = kin.point_position(a, &pa)? - kin.point_position(b, &pb)?;
        for (o, e) in out.iter_mut().zip(&Self::DIRS) {
            *o = e.dot(&d);
        }
        Ok(())
    }
    fn row_tangents(
        &self,
        kin: &Kinematics<'_>,
        tangents: &mut kane::constraints::RowTangents<'_>,
    ) -> Result<(), Error> {
        for (i, e) in Self::DIRS.iter().enumerate() {
            for (body, point, scale) in self.ends() {
                tangents.add_point_velocity(i, kin, body, &point, e, scale)?;
            }
        }
        // A row out of range is refused, not a panic.
        let bad = tangents.add_point_velocity(
            2,
            kin,
            self.coupler,
            &Vector3::zeros(),
            &Self::DIRS[0],
            1.0,
        );
        assert!(bad.is_err());
        Ok(())
    }
}

#[test]
fn a_user_constraint_with_the_public_helpers_linearizes_exactly() {
    let (model, builtin) = four_bar::model();
    let user = UserBall {
        coupler: model.body_id("coupler").unwrap(),
        rocker: model.body_id("rocker").unwrap(),
    };
    let set = ConstraintSet::new(&model, vec![Box::new(user)]).unwrap();
    let (q, u, _) = four_bar::closed_form(0.8, -1.3, 0.1, 0.5);
    let split: Option<(&[usize], &[usize])> = Some((&[0, 2], &[0, 2]));
    let (exact, fd) = both(&model, &set, split, &[0, 2], &q, &u);
    assert_agree(&exact, &fd, "user ball");
    let (builtin_exact, _) = both(&model, &builtin, split, &[0, 2], &q, &u);
    let e = rel(&exact.a, &builtin_exact.a);
    assert!(e < 1e-13, "{e:e}");
}
