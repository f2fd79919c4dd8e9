//! Torque-free rigid bodies, spherical joints and welded bodies.

use super::*;

// ----- torque-free rigid body -----------------------------------------------------------

fn free_body_model(body: Body, gravity: Option<Vector3<f64>>) -> Model {
    let mut b = ModelBuilder::new();
    b.add_body(body, Parent::Ground, Joint::free("float"))
        .unwrap();
    if let Some(g) = gravity {
        b.add_force(UniformGravity { acceleration: g });
    }
    b.build().unwrap()
}

/// Euler's equations about the mass centre, body components:
/// I dω/dt + ω × I ω = 0 (no moment about C; uniform gravity has none).
/// The mass centre accelerates with g (0 without gravity); the body origin O,
/// at −c from C (c = centre-of-mass offset, body frame), has
/// a_O = a_C − (α × c + ω × (ω × c)), which in E components is
/// g − R (α_b × c + ω_b × (ω_b × c)), α_b = dω_b/dt.
fn check_rigid_body(c: Vector3<f64>, gravity: Option<Vector3<f64>>, seed: u64) -> f64 {
    let mut rng = Rng(seed);
    let inertia = rng.inertia();
    let model = free_body_model(Body::new("body", 3.2, c, inertia).unwrap(), gravity);
    let mut ws = Workspace::new(&model);
    let g = gravity.unwrap_or_else(Vector3::zeros);
    let inv = inertia.try_inverse().unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let (q, u) = random_state(&model, &mut rng, 2.0);
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[4], q[5], q[6]));
        let w = Vector3::new(u[3], u[4], u[5]);
        let alpha = -(inv * w.cross(&(inertia * w)));
        let a_o = g - rot * (alpha.cross(&c) + w.cross(&w.cross(&c)));
        let want = [a_o.x, a_o.y, a_o.z, alpha.x, alpha.y, alpha.z];
        let got = udot_of(&model, &mut ws, 0.0, &q, &u);
        let d = max_abs_diff(&got, &want);
        worst = worst.max(d);
        // |ω| <= 3.5 rad/s, principal moments in [0.1, 1] kg m² (condition
        // <= 10): |α| <= ~100, and both sides are a 3x3 solve of O(10)
        // numbers: ~1e-14 absolute round-off; 1e-12 leaves margin (g adds
        // ~1e-15).
        assert!(
            d < 1e-12,
            "state q {q:?} u {u:?}: got {got:?}, Euler says {want:?}"
        );
    }
    worst
}

#[test]
fn torque_free_body_with_centre_of_mass_at_the_origin_follows_euler() {
    let w = check_rigid_body(Vector3::zeros(), None, 21);
    println!("torque-free body, c = 0: worst deviation {w:e}");
}

#[test]
fn torque_free_body_with_offset_centre_of_mass() {
    let w1 = check_rigid_body(Vector3::new(0.3, -0.25, 0.4), None, 22);
    // Same with uniform gravity: it adds g to a_C and nothing to α.
    let w2 = check_rigid_body(
        Vector3::new(-0.2, 0.5, 0.1),
        Some(Vector3::new(0.5, -1.0, -9.81)),
        23,
    );
    println!("offset c: worst deviation {w1:e}; with gravity {w2:e}");
}

// ----- spherical joint vs three revolutes -------------------------------------------------

#[test]
fn spherical_joint_equals_a_chain_of_three_revolutes() {
    // A heavy body C pivoting about the fixed point p0. Chain: revolute x
    // (body A), revolute y (body B), revolute z (body C), all three joints at
    // p0; A and B are point masses exactly at p0, which never moves, so they
    // have zero velocity and acceleration and contribute nothing to any
    // generalized force or inertia: the chain is exactly the body C on a ball
    // joint at p0, with orientation R = Rx(a) Ry(b) Rz(c).
    let mut rng = Rng(31);
    let p0 = Vector3::new(0.3, -0.2, 1.5);
    let m = 2.1;
    let c = Vector3::new(0.2, -0.1, -0.6);
    let i_c = rng.inertia();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let heavy = Body::new("C", m, c, i_c).unwrap();

    let mut b = ModelBuilder::new();
    let a_id = b
        .add_body(
            Body::point_mass("A", 0.7).unwrap(),
            Parent::Ground,
            Joint::revolute("rx", Vector3::x())
                .with_parent_placement(Isometry3::translation(p0.x, p0.y, p0.z)),
        )
        .unwrap();
    let b_id = b
        .add_body(
            Body::point_mass("B", 0.4).unwrap(),
            a_id,
            Joint::revolute("ry", Vector3::y()),
        )
        .unwrap();
    let c_chain = b
        .add_body(heavy.clone(), b_id, Joint::revolute("rz", Vector3::z()))
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    let chain = b.build().unwrap();

    let mut b = ModelBuilder::new();
    let c_ball = b
        .add_body(
            heavy,
            Parent::Ground,
            Joint::spherical("ball")
                .with_parent_placement(Isometry3::translation(p0.x, p0.y, p0.z)),
        )
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    let ball = b.build().unwrap();

    let (mut ws1, mut ws2) = (Workspace::new(&chain), Workspace::new(&ball));
    let (mut worst_models, mut worst_analytic): (f64, f64) = (0.0, 0.0);
    for _ in 0..300 {
        // Away from gimbal lock: |b| <= 1.2 rad (cos b >= 0.36).
        let (qa, qb, qc) = (rng.range(-PI, PI), rng.range(-1.2, 1.2), rng.range(-PI, PI));
        let (da, db, dc) = (
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
        );
        let rq = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), qa)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), qb)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), qc);
        // Body components of ω for R = Rx(a) Ry(b) Rz(c) (the seed's II.14):
        // ω_b = (a' cb cc + b' sc, −a' cb sc + b' cc, a' sb + c').
        let (sb, cb, sc, cc) = (qb.sin(), qb.cos(), qc.sin(), qc.cos());
        let wb = Vector3::new(
            da * cb * cc + db * sc,
            -da * cb * sc + db * cc,
            da * sb + dc,
        );
        let d1 = chain
            .dynamics(&mut ws1, 0.0, &[qa, qb, qc], &[da, db, dc])
            .unwrap();
        let (alpha1, acc1) = (
            d1.angular_acceleration(c_chain).unwrap(),
            d1.acceleration(c_chain).unwrap(),
        );
        let (w1, r1) = (
            d1.kinematics().angular_velocity(c_chain).unwrap(),
            d1.kinematics().rotation(c_chain).unwrap(),
        );
        let d2 = ball
            .dynamics(&mut ws2, 0.0, &quat_q(&rq), wb.as_slice())
            .unwrap();
        let (alpha2, acc2) = (
            d2.angular_acceleration(c_ball).unwrap(),
            d2.acceleration(c_ball).unwrap(),
        );
        let w2 = d2.kinematics().angular_velocity(c_ball).unwrap();
        let ud2 = Vector3::from_column_slice(d2.udot());
        // Same pose and angular velocity (kinematics sanity).
        let rot = *rq.to_rotation_matrix().matrix();
        assert_relative_eq!(*r1.matrix(), rot, epsilon = 1e-15);
        assert_relative_eq!(w1, rot * wb, epsilon = 1e-14);
        assert_relative_eq!(w2, rot * wb, epsilon = 1e-14);
        // Analytic: Euler about the fixed pivot O, E components:
        // I_O α + ω × I_O ω = r × m g, r = R c, I_O = R (I_c + m(|c|² 1 − c cᵀ)) Rᵀ;
        // a_C = α × r + ω × (ω × r).
        let r = rot * c;
        let i_o = rot
            * (i_c + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * m)
            * rot.transpose();
        let w = rot * wb;
        let alpha = i_o.try_inverse().unwrap() * (r.cross(&(g * m)) - w.cross(&(i_o * w)));
        let acc = alpha.cross(&r) + w.cross(&w.cross(&r));
        let dm = (alpha1 - alpha2).amax().max((acc1 - acc2).amax());
        let da_ = (alpha1 - alpha)
            .amax()
            .max((acc1 - acc).amax())
            .max((alpha2 - alpha).amax())
            .max((acc2 - acc).amax());
        worst_models = worst_models.max(dm);
        worst_analytic = worst_analytic.max(da_);
        // |α| up to ~50 rad/s² (gravity moment ~13 N m on ~1 kg m², ω² terms
        // ~10); the chain solves through a Jacobian of condition <= 1/cos² b
        // ~ 8: ~1e-14 relative error, ~1e-12 absolute at worst. 1e-11 bounds
        // round-off; any modelling difference is O(1).
        assert!(
            dm < 1e-11,
            "chain vs ball: α {alpha1:?} vs {alpha2:?}, a {acc1:?} vs {acc2:?}"
        );
        assert!(
            da_ < 1e-11,
            "vs Euler about the pivot: α {alpha1:?} / {alpha2:?} vs {alpha:?}, a {acc1:?} / {acc2:?} vs {acc:?}"
        );
        // The ball's du/dt is α in body components (dω_b/dt = Rᵀ α).
        assert!((ud2 - rot.transpose() * alpha).amax() < 1e-11);
    }
    println!(
        "spherical vs 3 revolutes: worst model difference {worst_models:e}, worst vs analytic {worst_analytic:e}"
    );
}

// ----- fixed joint = merged body --------------------------------------------------------------

#[test]
fn welded_pair_behaves_as_the_merged_body() {
    let mut rng = Rng(41);
    let a = Body::cuboid("A", 2.0, Vector3::new(0.6, 0.3, 0.2))
        .unwrap()
        .with_center_of_mass(Vector3::new(0.05, -0.02, 0.01))
        .unwrap();
    let bb = Body::solid_cylinder("B", 0.9, 0.1, 0.5, Vector3::new(0.3, 0.4, 0.866))
        .unwrap()
        .with_center_of_mass(Vector3::new(0.1, 0.05, -0.2))
        .unwrap();
    let parent_pl = Isometry3::new(Vector3::new(0.4, -0.1, 0.25), Vector3::new(0.3, -0.5, 0.8));
    let child_pl = Isometry3::new(Vector3::new(-0.05, 0.02, 0.1), Vector3::new(0.1, 0.2, -0.3));
    // B's frame in A's frame: X = parent_placement · child_placement.
    let pose = parent_pl * child_pl;
    let g = Vector3::new(0.3, -1.2, -9.81);
    let load_point = Vector3::new(0.2, -0.1, 0.3); // in B's frame
    let force = Vector3::new(1.5, -0.7, 2.0);
    let torque = Vector3::new(-0.3, 0.8, 0.25);

    let mut b = ModelBuilder::new();
    let a_id = b
        .add_body(a.clone(), Parent::Ground, Joint::free("float"))
        .unwrap();
    let b_id = b
        .add_body(
            bb.clone(),
            a_id,
            Joint::fixed("weld")
                .with_parent_placement(parent_pl)
                .with_child_placement(child_pl),
        )
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(BodyLoad::constant(b_id, load_point, force, torque));
    let pair = b.build().unwrap();
    assert_eq!((pair.nq(), pair.nu()), (7, 6));

    let merged_body = a.merged_with(&bb, &pose).unwrap();
    let mut b = ModelBuilder::new();
    let m_id = b
        .add_body(merged_body, Parent::Ground, Joint::free("float"))
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(BodyLoad::constant(
        m_id,
        // A point (not a vector): `Isometry * Point3` translates as well as rotates.
        (pose * Point3::from(load_point)).coords,
        force,
        torque,
    ));
    let merged = b.build().unwrap();

    let (mut ws1, mut ws2) = (Workspace::new(&pair), Workspace::new(&merged));
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let (q, u) = random_state(&pair, &mut rng, 3.0);
        let t = rng.range(0.0, 5.0);
        let u1 = udot_of(&pair, &mut ws1, t, &q, &u);
        let u2 = udot_of(&merged, &mut ws2, t, &q, &u);
        let d = max_abs_diff(&u1, &u2);
        worst = worst.max(d);
        // du/dt up to ~100 (|ω| ~ 5 rad/s on a body of small inertia);
        // two different summation orders of the same composite: ~1e-14
        // relative. 1e-11 absolute; a wrong weld pose is off by O(1).
        assert!(d < 1e-11, "welded pair {u1:?} vs merged body {u2:?}");
        let e1 = pair
            .kinematics(&mut ws1, t, &q, &u)
            .unwrap()
            .kinetic_energy();
        let e2 = merged
            .kinematics(&mut ws2, t, &q, &u)
            .unwrap()
            .kinetic_energy();
        assert_relative_eq!(e1, e2, max_relative = 1e-13);
    }
    println!("fixed weld vs merged body: worst |Δ du/dt| = {worst:e}");
}

// ----- momentum and energy ----------------------------------------------------------------------
