//! Index ranges and quaternion normalization.

use super::*;

#[test]
fn out_of_range_speed_and_body_indices() {
    let model = test_model();
    let mut ws = Workspace::new(&model);
    let (q, u) = good_state();
    let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
    let hand = model.body_id("hand").unwrap();
    assert!(kin.partial_velocity(hand, 9).is_ok());
    let us = EvalError::UnknownSpeed { index: 10, nu: 10 };
    assert_eq!(kin.partial_velocity(hand, 10).unwrap_err(), us);
    assert_eq!(kin.partial_angular_velocity(hand, 10).unwrap_err(), us);
    assert_eq!(model.speed_name(10).unwrap_err(), us);
    // A body id from a bigger model.
    let mut b = ModelBuilder::new();
    let mut parent = Parent::Ground;
    for k in 0..5 {
        let id = b
            .add_body(
                Body::sphere(format!("p{k}"), 1.0, 0.1).unwrap(),
                parent,
                Joint::revolute(format!("j{k}"), Vector3::z()),
            )
            .unwrap();
        parent = Parent::Body(id);
    }
    let big = b.build().unwrap();
    let foreign = big.body_id("p4").unwrap();
    assert!(matches!(
        kin.partial_velocity(foreign, 0).unwrap_err(),
        EvalError::ForeignBody { index: 4, .. }
    ));
    assert!(matches!(
        kin.velocity(foreign).unwrap_err(),
        EvalError::ForeignBody { index: 4, .. }
    ));
}

#[test]
fn quaternions_are_normalized_on_use() {
    // Scaling every quaternion in q by 3 (or by 0.01) changes nothing: the
    // orientation is that of the unit quaternion.
    let model = test_model();
    let mut ws = Workspace::new(&model);
    let mut rng = Rng(71);
    let mut worst: f64 = 0.0;
    let mut worst_cond: f64 = 0.0;
    for _ in 0..50 {
        let q1 = UnitQuaternion::from_quaternion(Quaternion::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ));
        let q2 = UnitQuaternion::from_quaternion(Quaternion::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ));
        let (a, b) = (q1.quaternion(), q2.quaternion());
        let q = vec![
            0.1,
            -0.2,
            0.3,
            a.w,
            a.i,
            a.j,
            a.k,
            rng.range(-3.0, 3.0),
            b.w,
            b.i,
            b.j,
            b.k,
        ];
        let u: Vec<f64> = (0..10).map(|_| rng.range(-2.0, 2.0)).collect();
        let mut base = vec![0.0; 10];
        model.udot(&mut ws, 0.0, &q, &u, &mut base).unwrap();
        // Condition number of M: the sensitivity of du/dt to a perturbation
        // of the rotation (and of every other input) relative to its size.
        let cond = {
            let d = model.dynamics(&mut ws, 0.0, &q, &u).unwrap();
            let ev = d.mass_matrix().clone().symmetric_eigen().eigenvalues;
            ev.max() / ev.min()
        };
        worst_cond = worst_cond.max(cond);
        let e_base = model
            .kinematics(&mut ws, 0.0, &q, &u)
            .unwrap()
            .kinetic_energy();
        for s in [3.0, 0.01] {
            let mut qs = q.clone();
            qs[3..7].iter_mut().for_each(|x| *x *= s);
            qs[8..12].iter_mut().for_each(|x| *x *= s);
            let mut got = vec![0.0; 10];
            model.udot(&mut ws, 0.0, &qs, &u, &mut got).unwrap();
            let scale = base.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let d = got
                .iter()
                .zip(&base)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
                / scale;
            worst = worst.max(d / cond);
            // Normalizing a scaled quaternion reproduces the unit one to an
            // ulp or two (~2e-16 relative); the solve amplifies an input
            // perturbation by at most cond(M) (the light hand makes cond ~1e3
            // here). 20 eps cond(M) bounds the round-off; an unnormalized
            // rotation (scale 3 or 0.01) would be off by O(1).
            assert!(
                d < 20.0 * f64::EPSILON * cond,
                "scale {s}: {got:?} vs {base:?} (cond {cond:e})"
            );
            let kin = model.kinematics(&mut ws, 0.0, &qs, &u).unwrap();
            assert_relative_eq!(kin.kinetic_energy(), e_base, max_relative = 1e-14);
        }
    }
    println!(
        "normalization: worst |Δ du/dt| / max|du/dt| / cond(M) = {worst:e} (eps = {:e}); worst cond(M) {worst_cond:e}",
        f64::EPSILON
    );
}

#[test]
fn kinematics_reports_the_normalized_coordinates_it_used() {
    // `Kinematics::q` is documented as "the coordinates as used (quaternions
    // normalized)". With the quaternions of q scaled by 3 it must return the
    // unit quaternions (the ones the poses were computed from).
    let model = test_model();
    let mut ws = Workspace::new(&model);
    let (q, u) = good_state();
    let mut qs = q.clone();
    qs[3..7].iter_mut().for_each(|x| *x *= 3.0);
    qs[8..12].iter_mut().for_each(|x| *x *= 3.0);
    let kin = model.kinematics(&mut ws, 0.0, &qs, &u).unwrap();
    let used = kin.q();
    for i in (3..7).chain(8..12) {
        // One division by the norm: an ulp or two.
        assert_relative_eq!(used[i], q[i], epsilon = 1e-15);
    }
    // Positions and angles are passed through unchanged.
    for i in [0, 1, 2, 7] {
        assert_eq!(used[i], q[i]);
    }
}
