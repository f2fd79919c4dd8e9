//! Loop closures against the tree formulation of the same joint: a free
//! body closed to the ground by a ball (a spherical joint) or a hinge (a
//! revolute joint), and a body closed by a hinge to a moving body, at
//! states with large rates. The accelerations must agree to round-off and
//! the reactions must satisfy Newton-Euler for the closed body.

use kane::constraints::{BallClosure, ConstraintSet, ConstraintWorkspace, HingeClosure};
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity, Workspace};
use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

const G: Vector3<f64> = Vector3::new(0.0, -9.81, 0.0);

/// A body with a full inertia tensor, its centre of mass off the origin.
fn lump(name: &str) -> Body {
    let i = Matrix3::new(0.30, 0.02, -0.01, 0.02, 0.25, 0.03, -0.01, 0.03, 0.20);
    Body::new(name, 2.5, Vector3::new(0.4, 0.1, -0.05), i).unwrap()
}

fn with_gravity(mut mb: ModelBuilder) -> Model {
    mb.add_force(UniformGravity { acceleration: G });
    mb.build().unwrap()
}

#[test]
fn ball_closure_to_the_ground_is_a_spherical_joint() {
    let mut mb = ModelBuilder::new();
    mb.add_body(lump("b"), Parent::Ground, Joint::spherical("s"))
        .unwrap();
    let tree = with_gravity(mb);
    let mut mb = ModelBuilder::new();
    let b = mb
        .add_body(lump("b"), Parent::Ground, Joint::free("f"))
        .unwrap();
    let free = with_gravity(mb);
    let pin = BallClosure::to_ground("pin", b, Vector3::zeros(), Vector3::zeros());
    let set = ConstraintSet::new(&free, vec![Box::new(pin)]).unwrap();

    let r = UnitQuaternion::from_euler_angles(0.4, -0.7, 1.1);
    let w = Vector3::new(1.5, -2.0, 0.8); // body components
    let qs = [r.w, r.i, r.j, r.k];
    let mut ws = Workspace::new(&tree);
    let mut udot_tree = [0.0; 3];
    tree.udot(&mut ws, 0.0, &qs, w.as_slice(), &mut udot_tree)
        .unwrap();

    let qf = [0.0, 0.0, 0.0, r.w, r.i, r.j, r.k];
    let uf = [0.0, 0.0, 0.0, w.x, w.y, w.z];
    let mut cws = ConstraintWorkspace::new(&free, &set).unwrap();
    let eval = set.evaluate(&free, &mut cws, 0.0, &qf, &uf).unwrap();
    let udot = eval.udot();
    for i in 0..3 {
        assert!(
            (udot[3 + i] - udot_tree[i]).abs() < 1e-12,
            "{udot:?} vs {udot_tree:?}"
        );
        assert!(udot[i].abs() < 1e-12, "the pivot does not accelerate");
    }
    // Newton: m a_c = F_pin + m g, with a_c from the solved accelerations.
    let body = free.body(b).unwrap();
    let c = r * body.center_of_mass();
    let w_e = r * w;
    let alpha = r * Vector3::new(udot[3], udot[4], udot[5]);
    let a_c = alpha.cross(&c) + w_e.cross(&w_e.cross(&c));
    let reaction = eval.reaction(0).unwrap().unwrap();
    let residual = body.mass() * a_c - reaction.force - body.mass() * G;
    assert!(residual.norm() < 1e-11, "Newton residual {residual:?}");
}

#[test]
fn hinge_closure_to_the_ground_is_a_revolute_joint() {
    let axis = Vector3::new(0.3, -0.5, 0.8).normalize();
    let pivot = Vector3::new(0.1, 0.2, -0.3); // in the body frame
    let mut mb = ModelBuilder::new();
    mb.add_body(
        lump("b"),
        Parent::Ground,
        Joint::revolute("r", axis)
            .with_child_placement(Isometry3::translation(-pivot.x, -pivot.y, -pivot.z)),
    )
    .unwrap();
    let tree = with_gravity(mb);
    let mut mb = ModelBuilder::new();
    let b = mb
        .add_body(lump("b"), Parent::Ground, Joint::free("f"))
        .unwrap();
    let free = with_gravity(mb);
    let hinge = HingeClosure::to_ground("hinge", b, pivot, axis, Vector3::zeros(), axis);
    let set = ConstraintSet::new(&free, vec![Box::new(hinge)]).unwrap();

    let (theta, rate) = (0.9, 3.0);
    let mut ws = Workspace::new(&tree);
    let mut udot_tree = [0.0];
    tree.udot(&mut ws, 0.0, &[theta], &[rate], &mut udot_tree)
        .unwrap();
    // The same state of the free body: rotated by θ about the axis through
    // the ground origin, the body point `pivot` at the origin.
    let r = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), theta);
    let origin = -(r * pivot);
    let qf = [origin.x, origin.y, origin.z, r.w, r.i, r.j, r.k];
    let w_body = r.inverse() * (axis * rate);
    let v_origin = (axis * rate).cross(&origin);
    let uf = [
        v_origin.x, v_origin.y, v_origin.z, w_body.x, w_body.y, w_body.z,
    ];
    let mut cws = ConstraintWorkspace::new(&free, &set).unwrap();
    let eval = set.evaluate(&free, &mut cws, 0.0, &qf, &uf).unwrap();
    assert!(eval.velocity_residual() < 1e-14);
    assert!(eval.acceleration_residual() < 1e-12);
    let udot = eval.udot();
    let alpha = r * Vector3::new(udot[3], udot[4], udot[5]);
    // Body-component rates: α_E = R ω̇_body (ω × ω = 0).
    let expected = axis * udot_tree[0];
    assert!(
        (alpha - expected).norm() < 1e-12,
        "{alpha:?} vs {expected:?}"
    );
    // The hinge's torque has no component along its axis.
    let reaction = eval.reaction(0).unwrap().unwrap();
    assert!(reaction.torque.dot(&axis).abs() < 1e-12 * reaction.torque.norm().max(1.0));
    assert!(
        reaction.torque.norm() > 1e-3,
        "the hinge carries the gyroscopic moment"
    );
}

#[test]
fn hinge_closure_between_moving_bodies_is_a_revolute_joint() {
    // Link 1 on a revolute joint about z; body 2 hinged to it about link
    // 1's x axis at (1, 0, 0): as a tree, and as a free body 2 with a hinge
    // closure to link 1.
    let link = || {
        Body::slender_rod("l1", 1.0, 1.0, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))
            .unwrap()
    };
    let mut mb = ModelBuilder::new();
    let l1 = mb
        .add_body(link(), Parent::Ground, Joint::revolute("j1", Vector3::z()))
        .unwrap();
    mb.add_body(
        lump("b"),
        l1,
        Joint::revolute("j2", Vector3::x())
            .with_parent_placement(Isometry3::translation(1.0, 0.0, 0.0)),
    )
    .unwrap();
    let tree = with_gravity(mb);
    let mut mb = ModelBuilder::new();
    let l1 = mb
        .add_body(link(), Parent::Ground, Joint::revolute("j1", Vector3::z()))
        .unwrap();
    let b = mb
        .add_body(lump("b"), Parent::Ground, Joint::free("f"))
        .unwrap();
    let free = with_gravity(mb);
    let hinge = HingeClosure::new(
        "hinge",
        b,
        Vector3::zeros(),
        Vector3::x(),
        l1,
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::x(),
    );
    let set = ConstraintSet::new(&free, vec![Box::new(hinge)]).unwrap();

    let (q1, q2, u1, u2) = (0.7, -0.4, 2.0, -3.0);
    let mut ws = Workspace::new(&tree);
    let mut udot_tree = [0.0; 2];
    tree.udot(&mut ws, 0.0, &[q1, q2], &[u1, u2], &mut udot_tree)
        .unwrap();
    let r1 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q1);
    let r2 = r1 * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), q2);
    let p = r1 * Vector3::x();
    let w1 = Vector3::z() * u1;
    let w2 = w1 + r1 * Vector3::x() * u2;
    let v = w1.cross(&p);
    let w2_body = r2.inverse() * w2;
    let qf = [q1, p.x, p.y, p.z, r2.w, r2.i, r2.j, r2.k];
    let uf = [u1, v.x, v.y, v.z, w2_body.x, w2_body.y, w2_body.z];
    let mut cws = ConstraintWorkspace::new(&free, &set).unwrap();
    let eval = set.evaluate(&free, &mut cws, 0.0, &qf, &uf).unwrap();
    assert!(eval.velocity_residual() < 1e-14);
    let udot = eval.udot();
    assert!(
        (udot[0] - udot_tree[0]).abs() < 1e-11,
        "{} vs {}",
        udot[0],
        udot_tree[0]
    );
    // Body 2's angular acceleration: tree α2 = α1 + d/dt(x1 u2) = ż u̇1 + x1 u̇2 + w1 × x1 u2.
    let x1 = r1 * Vector3::x();
    let alpha_tree = Vector3::z() * udot_tree[0] + x1 * udot_tree[1] + w1.cross(&x1) * u2;
    let alpha = r2 * Vector3::new(udot[4], udot[5], udot[6]);
    assert!(
        (alpha - alpha_tree).norm() < 1e-11,
        "{alpha:?} vs {alpha_tree:?}"
    );
}
