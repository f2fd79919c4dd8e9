//! Compliant contact on random scenes, parameters and states, including
//! NaN, infinities, zeros and negative values: every constructor returns a
//! typed error or a value, every evaluation a typed error or finite forces
//! that never pull; nothing panics. Also: the evaluation allocates nothing
//! once its buffers have grown, and Newton's third law holds per contact.

use kane::contact::{
    CompliantContact, ContactGeometry, ContactOptions, HuntCrossley, RegularizedCoulomb, Shape,
};
use kane::{Body, BuildError, Joint, ModelBuilder, MultibodySystem, Parent, UniformGravity};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_in;

/// Any float, often a special one.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -2.0..2.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-1e-3),
        1 => Just(1e300),
        1 => 1e-9..1e-6f64,
    ]
}

/// Mostly a value in `lo..hi`, sometimes a wild one.
fn param(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![8 => lo..hi, 1 => wild()]
}

/// Mostly a sane vector of `n` components, sometimes a wild one.
fn values(n: usize, scale: f64) -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        4 => proptest::collection::vec(-scale..scale, n),
        1 => proptest::collection::vec(wild(), n),
    ]
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        param(0.01, 0.3).prop_map(|radius| Shape::Sphere { radius }),
        (param(0.01, 0.3), param(0.0, 0.3)).prop_map(|(radius, half_length)| Shape::Capsule {
            radius,
            half_length
        }),
        (param(0.01, 0.3), param(0.01, 0.3), param(0.01, 0.3)).prop_map(|(a, b, c)| Shape::Box {
            half_extents: Vector3::new(a, b, c)
        }),
        Just(Shape::HalfSpace),
    ]
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    (
        param(-0.2, 0.2),
        param(-0.2, 0.2),
        param(-0.2, 0.2),
        -3.0..3.0f64,
        -3.0..3.0f64,
    )
        .prop_map(|(x, y, z, a, b)| {
            Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(a, b, 0.0),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Random geometries on 1 to 4 free bodies, random laws and states:
    /// typed errors or finite, non-pulling forces.
    #[test]
    fn random_scenes_give_typed_errors_or_finite_forces(
        shapes in proptest::collection::vec((shape(), pose()), 1..5),
        k in param(1e2, 1e8), n in param(1.0, 2.0), c in param(0.0, 2.0),
        mu in param(0.0, 1.5), vs in param(1e-4, 1e-1),
        q in values(28, 0.3),
        u in values(24, 3.0),
        adjacent in any::<bool>(),
    ) {
        let hc = HuntCrossley::new(k, n, c);
        let fr = RegularizedCoulomb::new(mu, vs);
        for e in [hc.clone().err(), fr.clone().err()].into_iter().flatten() {
            prop_assert!(matches!(e, BuildError::InvalidParameter { .. }), "{:?}", e);
        }
        let (Ok(hc), Ok(fr)) = (hc, fr) else { return Ok(()) };
        let mut b = ModelBuilder::new();
        let mut geometries = vec![ContactGeometry::ground_plane("ground", 0.0).unwrap()];
        let mut parent = Parent::Ground;
        for (i, (shape, pose)) in shapes.iter().enumerate() {
            let id = b.add_body(Body::sphere(format!("b{i}"), 1.0, 0.1).unwrap(), parent, Joint::free(format!("j{i}"))).unwrap();
            parent = id.into();
            match ContactGeometry::new(format!("g{i}"), id.into(), *pose, *shape) {
                Ok(g) => geometries.push(g),
                Err(e) => prop_assert!(matches!(e, BuildError::InvalidParameter { .. }), "{:?}", e),
            }
        }
        let contact = CompliantContact::with_options(geometries, hc, fr, ContactOptions { adjacent_bodies: adjacent }).unwrap();
        b.add_force(contact.clone());
        b.add_force(UniformGravity { acceleration: Vector3::new(0.0, 0.0, -9.81) });
        let model = b.build().unwrap();
        let nb = shapes.len();
        let (q, u) = (&q[..7 * nb], &u[..6 * nb]);
        let mut ws = kane::Workspace::new(&model);
        let mut udot = vec![0.0; model.nu()];
        // Any state: an error (non-finite state or force, a degenerate
        // quaternion, a singular mass matrix) or the contacts' forces are
        // finite, never pull and stay in the friction cone. (A finite but
        // huge state, ω = 1e300, overflows the gyroscopic terms: the
        // dynamics refuses it with `NonFiniteInput`, with or without
        // contact.)
        if model.udot(&mut ws, 0.0, q, u, &mut udot).is_ok() {
            for r in contact.last_contacts() {
                prop_assert!(r.normal_force >= 0.0 && r.normal_force.is_finite());
                prop_assert!(r.friction_force.iter().all(|x| x.is_finite()));
                prop_assert!(r.penetration > 0.0);
                prop_assert!((r.normal.norm() - 1.0).abs() < 1e-12);
                // Coulomb's cone, scaled so that μ up to 1e300 does not
                // overflow the check's own norm.
                let cone = fr.friction() * r.normal_force;
                if cone > 0.0 {
                    prop_assert!((r.friction_force / cone).norm() <= 1.0 + 1e-12);
                } else {
                    prop_assert!(r.friction_force.norm() == 0.0);
                }
            }
        }
    }
}

/// A scene of spheres, capsules and boxes on a plane and against each
/// other: after a first evaluation, du/dt allocates nothing.
#[test]
fn contact_evaluation_allocates_nothing() {
    let mut b = ModelBuilder::new();
    let mut geometries = vec![ContactGeometry::ground_plane("ground", 0.0).unwrap()];
    for i in 0..12 {
        let id = b
            .add_body(
                Body::sphere(format!("b{i}"), 1.0, 0.1).unwrap(),
                Parent::Ground,
                Joint::free(format!("j{i}")),
            )
            .unwrap();
        let shape = match i % 3 {
            0 => Shape::Sphere { radius: 0.1 },
            1 => Shape::Capsule {
                radius: 0.05,
                half_length: 0.1,
            },
            _ => Shape::Box {
                half_extents: Vector3::new(0.1, 0.08, 0.06),
            },
        };
        geometries.push(
            ContactGeometry::new(format!("g{i}"), id.into(), Isometry3::identity(), shape).unwrap(),
        );
    }
    let contact = CompliantContact::new(
        geometries,
        HuntCrossley::new(1e6, 1.5, 0.2).unwrap(),
        RegularizedCoulomb::new(0.5, 1e-3).unwrap(),
    )
    .unwrap();
    b.add_force(contact.clone());
    let model = b.build().unwrap();
    // Bodies in a row 0.15 m apart, all 1 cm into the ground, spinning:
    // plane contacts and neighbour contacts.
    let mut y = Vec::new();
    for i in 0..12 {
        y.extend_from_slice(&[0.15 * i as f64, 0.0, 0.05, 1.0, 0.0, 0.0, 0.0]);
    }
    for i in 0..12 {
        y.extend_from_slice(&[0.1, 0.0, -0.2, 0.0, 0.0, i as f64]);
    }
    let mut system = MultibodySystem::new(&model);
    let mut dydt = vec![0.0; y.len()];
    use kane::ode::OdeSystem;
    system.rhs(0.0, &y, &mut dydt).unwrap();
    let count = contact.with_last_contacts(|c| c.len());
    let pairs = contact.with_last_contacts(|c| c.iter().filter(|r| r.geometry_b != 0).count());
    assert!(
        count > 12 && pairs > 0,
        "{count} contacts, {pairs} between bodies"
    );
    let n = allocations_in(|| {
        for i in 0..100 {
            system.rhs(i as f64 * 1e-3, &y, &mut dydt).unwrap();
        }
    });
    assert_eq!(n, 0, "100 evaluations allocated {n} times");
}

/// Two spheres pressed together, one spinning: the forces on A and B are
/// opposite and act at one point, so the pair adds no net force or moment
/// (the total momentum of an isolated pair is kept).
#[test]
fn pair_forces_are_equal_and_opposite() {
    let mut b = ModelBuilder::new();
    let a = b
        .add_body(
            Body::sphere("a", 1.0, 0.1).unwrap(),
            Parent::Ground,
            Joint::free("ja"),
        )
        .unwrap();
    let c = b
        .add_body(
            Body::sphere("c", 2.0, 0.2).unwrap(),
            Parent::Ground,
            Joint::free("jc"),
        )
        .unwrap();
    let contact = CompliantContact::new(
        vec![
            ContactGeometry::sphere("a", a.into(), Vector3::zeros(), 0.1).unwrap(),
            ContactGeometry::sphere("c", c.into(), Vector3::zeros(), 0.2).unwrap(),
        ],
        HuntCrossley::new(1e5, 1.5, 0.5).unwrap(),
        RegularizedCoulomb::new(0.7, 1e-2).unwrap(),
    )
    .unwrap();
    b.add_force(contact.clone());
    let model = b.build().unwrap();
    let q = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.25, 0.05, 0.02, 1.0, 0.0, 0.0, 0.0,
    ];
    let u = [0.3, 0.0, 0.1, 0.0, 2.0, 5.0, -0.1, 0.2, 0.0, 1.0, 0.0, 0.0];
    let mut ws = kane::Workspace::new(&model);
    let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
    let reports = contact.contacts(&kin).unwrap();
    assert_eq!(reports.len(), 1);
    let r = reports[0];
    let d: Vector3<f64> = Vector3::new(0.25, 0.05, 0.02);
    // δ = 0.3 − |d|, normal from B (c) into A (a): −d/|d|.
    assert!((r.penetration - (0.3 - d.norm())).abs() < 1e-15);
    assert!((r.normal + d / d.norm()).norm() < 1e-15);
    assert!(r.friction_force.norm() > 0.0 && r.friction_force.dot(&r.normal).abs() < 1e-12);
    // du/dt: total linear momentum rate m_a a_a + m_c a_c = 0.
    let mut udot = vec![0.0; 12];
    model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
    // The origin accelerations are the mass-centre ones here (centred
    // spheres), E components.
    for i in 0..3 {
        let p = 1.0 * udot[i] + 2.0 * udot[6 + i];
        assert!(p.abs() < 1e-9 * r.force().norm(), "momentum rate {i}: {p}");
    }
}

/// Geometries on a body and on its parent overlap at their joint: by
/// default they are not tested, with `adjacent_bodies` they are; a body's
/// own geometries never.
#[test]
fn adjacent_bodies_are_excluded_by_default() {
    let contacts = |adjacent: bool| {
        let mut b = ModelBuilder::new();
        let upper = b
            .add_body(
                Body::sphere("upper", 1.0, 0.1).unwrap(),
                Parent::Ground,
                Joint::free("f"),
            )
            .unwrap();
        let lower = b
            .add_body(
                Body::sphere("lower", 1.0, 0.1).unwrap(),
                upper,
                Joint::revolute("knee", Vector3::y()),
            )
            .unwrap();
        let geometries = vec![
            ContactGeometry::sphere("u", upper.into(), Vector3::zeros(), 0.1).unwrap(),
            ContactGeometry::sphere("u2", upper.into(), Vector3::new(0.0, 0.0, 0.05), 0.1).unwrap(),
            ContactGeometry::sphere("l", lower.into(), Vector3::new(0.0, 0.0, 0.15), 0.1).unwrap(),
        ];
        let contact = CompliantContact::with_options(
            geometries,
            HuntCrossley::new(1e4, 1.0, 0.0).unwrap(),
            RegularizedCoulomb::frictionless(),
            ContactOptions {
                adjacent_bodies: adjacent,
            },
        )
        .unwrap();
        b.add_force(contact.clone());
        let model = b.build().unwrap();
        let mut ws = kane::Workspace::new(&model);
        let q = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let kin = model.kinematics(&mut ws, 0.0, &q, &[0.0; 7]).unwrap();
        contact.contacts(&kin).unwrap()
    };
    assert!(contacts(false).is_empty());
    let with = contacts(true);
    // l (centre z = 0.15) against u (0) and u2 (0.05): two contacts, never
    // u against u2.
    assert_eq!(with.len(), 2, "{with:?}");
    assert!(with.iter().all(|r| r.geometry_a == 2 || r.geometry_b == 2));
}
