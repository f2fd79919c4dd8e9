//! The tree's tables (subtrees, prescribed joints) and the O(n) drive forces,
//! checked against independent formulations.

use kane::motion::{Polynomial, Sinusoid};
use kane::{
    Body, BodyId, Joint, JointForce, Model, ModelBuilder, Parent, SpringDamper, UniformGravity,
    Workspace,
};
use nalgebra::{Isometry3, Vector3};

/// Which bodies of [`tree`] have prescribed joints (indices 1, 3, 5), and
/// their motions.
const PRESCRIBED: [usize; 3] = [1, 3, 5];

fn motion(k: usize) -> Sinusoid {
    Sinusoid::new(0.4 + 0.1 * k as f64, 0.8 + 0.3 * k as f64)
}

/// A floating base with two branches: 0 - 1P - 2 - 3P, and 0 - 4 - 5P (P:
/// prescribed when `prescribe`), gravity, and a spring on prescribed joint 3.
/// With `prescribe == false` the same joints are free, each loaded by the
/// constant joint force `drive[i]` (the drive of `PRESCRIBED[i]`).
fn tree(prescribe: bool, drive: [f64; 3]) -> Model {
    let mut b = ModelBuilder::new();
    let rod = |name: &str, len: f64| {
        Body::slender_rod(name, 1.0 + len, len, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.5 * len, 0.05, 0.0))
            .unwrap()
    };
    let joints = [
        Joint::revolute("j1", Vector3::z()),
        Joint::revolute("j2", Vector3::y()),
        Joint::revolute("j3", Vector3::new(1.0, 0.0, 1.0)),
        Joint::revolute("j4", Vector3::y()),
        Joint::prismatic("j5", Vector3::x()),
    ];
    let parents = [0, 1, 2, 0, 4];
    let mut ids = vec![
        b.add_body(
            Body::cuboid("base", 8.0, Vector3::new(1.0, 0.8, 0.6)).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap(),
    ];
    for (i, j) in joints.into_iter().enumerate() {
        let k = i + 1;
        let j = j.with_parent_placement(Isometry3::new(
            Vector3::new(0.5, 0.1 * k as f64, -0.2),
            Vector3::new(0.1 * k as f64, 0.2, 0.0),
        ));
        let j = if prescribe && PRESCRIBED.contains(&k) {
            j.prescribed(motion(k))
        } else {
            j
        };
        ids.push(
            b.add_body(
                rod(&format!("b{k}"), 0.6 + 0.1 * k as f64),
                ids[parents[i]],
                j,
            )
            .unwrap(),
        );
    }
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -3.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: ids[3],
        stiffness: 4.0,
        damping: 0.3,
        rest: 0.1,
    });
    if !prescribe {
        for (i, &k) in PRESCRIBED.iter().enumerate() {
            let tau = drive[i];
            b.add_force(JointForce::new(ids[k], move |_, _, _| tau));
        }
    }
    b.build().unwrap()
}

#[test]
fn subtrees_list_the_descendants_depth_first() {
    let model = tree(true, [0.0; 3]);
    let subtree = |k: usize| {
        let id = model.body_ids().nth(k).unwrap();
        model
            .subtree(id)
            .unwrap()
            .map(BodyId::index)
            .collect::<Vec<_>>()
    };
    assert_eq!(subtree(0), [0, 1, 2, 3, 4, 5]);
    assert_eq!(subtree(1), [1, 2, 3]);
    assert_eq!(subtree(3), [3]);
    assert_eq!(subtree(4), [4, 5]);
    assert_eq!(model.num_prescribed(), 3);
}

/// Inverse dynamics against forward dynamics: the drive forces reported with
/// the joints prescribed, applied as plain joint forces to the same tree with
/// those joints free, at the same state, must give the prescribed
/// accelerations on those joints and the same du/dt on the others. Joint 3's
/// drive carries a spring's share and rides in joint 1's subtree, so both
/// the nesting of subtrees and the element share are exercised.
#[test]
fn drive_forces_applied_as_joint_forces_reproduce_the_prescribed_motion() {
    let a = tree(true, [0.0; 3]);
    let t = 0.7;
    let q_a = {
        let mut q = a.neutral_q();
        q[..3].copy_from_slice(&[0.3, -0.2, 0.1]);
        q[3..7].copy_from_slice(&[0.9, 0.1, -0.3, 0.2]);
        q[7] = 0.4; // j2
        q[8] = -0.6; // j4
        q
    };
    let u_a: Vec<f64> = (0..a.nu()).map(|i| 0.3 * (1.0 + i as f64).sin()).collect();
    let mut ws = Workspace::new(&a);
    let d = a.dynamics(&mut ws, t, &q_a, &u_a).unwrap();
    let mut out = d.drive_forces();
    d.drive_forces_into(&mut out).unwrap();
    assert_eq!(
        out.iter().map(|f| f.body.index()).collect::<Vec<_>>(),
        PRESCRIBED
    );
    let drive = [out[0].force, out[1].force, out[2].force];
    assert!(
        drive.iter().all(|f| f.abs() > 1e-2),
        "nontrivial drives: {drive:?}"
    );
    let power: f64 = PRESCRIBED
        .iter()
        .zip(drive)
        .map(|(&k, f)| f * kane::motion::PrescribedMotion::sample(&motion(k), t).velocity)
        .sum();
    assert!((d.drive_power() - power).abs() <= 1e-12 * power.abs().max(1.0));
    let udot_a = d.udot().to_vec();

    // The same state with the prescribed coordinates free.
    let b = tree(false, drive);
    let (mut q_b, mut u_b) = (vec![0.0; b.nq()], vec![0.0; b.nu()]);
    let (mut ia, mut ja) = (0, 0);
    for id in b.body_ids() {
        let (qr, ur) = (b.q_range(id).unwrap(), b.u_range(id).unwrap());
        if PRESCRIBED.contains(&id.index()) {
            let s = kane::motion::PrescribedMotion::sample(&motion(id.index()), t);
            q_b[qr.start] = s.position;
            u_b[ur.start] = s.velocity;
        } else {
            q_b[qr.clone()].copy_from_slice(&q_a[ia..ia + qr.len()]);
            u_b[ur.clone()].copy_from_slice(&u_a[ja..ja + ur.len()]);
            ia += qr.len();
            ja += ur.len();
        }
    }
    let mut ws_b = Workspace::new(&b);
    let mut udot_b = vec![0.0; b.nu()];
    b.udot(&mut ws_b, t, &q_b, &u_b, &mut udot_b).unwrap();
    let scale = udot_b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let mut ja = 0;
    for id in b.body_ids() {
        let ur = b.u_range(id).unwrap();
        if PRESCRIBED.contains(&id.index()) {
            let s = kane::motion::PrescribedMotion::sample(&motion(id.index()), t);
            let got = udot_b[ur.start];
            assert!(
                (got - s.acceleration).abs() <= 1e-11 * scale,
                "joint {}: {got} vs prescribed {}",
                id.index(),
                s.acceleration
            );
        } else {
            for r in ur {
                assert!(
                    (udot_b[r] - udot_a[ja]).abs() <= 1e-11 * scale,
                    "speed {r}: {} vs {}",
                    udot_b[r],
                    udot_a[ja]
                );
                ja += 1;
            }
        }
    }
}

/// A long chain welded to the ground with every joint prescribed (300 nested
/// subtrees, no free speed): the drives do all the work, so their power must
/// balance the energy rate, `Σ τ_j dq_j/dt = dT/dt + dV/dt`, with the
/// kinetic energy rate from the body accelerations and the potential rate
/// from the mass-centre velocities.
#[test]
fn drive_power_of_a_long_prescribed_chain_balances_the_energy_rate() {
    let n = 300;
    let mut b = ModelBuilder::new();
    let mut parent = b
        .add_body(
            Body::cuboid("base", 10.0, Vector3::new(1.0, 0.8, 0.6)).unwrap(),
            Parent::Ground,
            Joint::fixed("weld"),
        )
        .unwrap();
    for i in 0..n {
        let rod = Body::slender_rod(format!("link{i}"), 1.0, 0.5, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.25, 0.0, 0.0))
            .unwrap();
        let axis = if i % 2 == 0 {
            Vector3::z()
        } else {
            Vector3::y()
        };
        let j = Joint::revolute(format!("j{i}"), axis)
            .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0))
            .prescribed(Polynomial {
                coefficients: vec![0.01 * i as f64, 0.002, -0.003 * (i % 5) as f64],
            });
        parent = b.add_body(rod, parent, j).unwrap();
    }
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = b.build().unwrap();
    assert_eq!((model.nu(), model.num_prescribed()), (0, n));
    let mut ws = Workspace::new(&model);
    let d = model.dynamics(&mut ws, 0.8, &[], &[]).unwrap();
    let kin = d.kinematics();
    // dV/dt of uniform gravity: −m g · v summed.
    let g = Vector3::new(0.0, 0.0, -9.81);
    let dv: f64 = model
        .body_ids()
        .map(|id| -model.body(id).unwrap().mass() * g.dot(&kin.velocity(id).unwrap()))
        .sum();
    let balance = d.kinetic_energy_rate() + dv;
    let p = d.drive_power();
    assert!(p.abs() > 1.0, "the check needs a nonzero power: {p}");
    assert!(
        (p - balance).abs() <= 1e-9 * p.abs(),
        "drive power {p} vs dT/dt + dV/dt {balance}"
    );
}
