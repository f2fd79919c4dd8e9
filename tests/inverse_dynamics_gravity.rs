//! The generalized gravity (`Model::generalized_gravity`) checked by
//! identities that do not use the recursion under test: −F at rest from
//! the dense path (`Model::dynamics`), the gradient of the potential energy
//! (diagnostics), what it includes (uniform and central gravity) and what it
//! excludes (springs, joint forces, prescribed rates and accelerations).
//! The inverse dynamics itself is in `tests/inverse_dynamics.rs`.
#![cfg(feature = "urdf")]

mod common;
#[path = "common/urdf_cases.rs"]
mod urdf_cases;

use common::Rng;
use kane::gravity::CentralGravity;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::motion::Constant;
use kane::urdf::{self, Base, JointDynamics, UrdfOptions};
use kane::{JointForce, SpringDamper, UniformGravity, Workspace};
use nalgebra::Vector3;
use urdf_cases::*;

/// Round-off bound, relative to the size of the terms: measured at most
/// 2e-15 over the cases below; a wrong term gives 1e-3 and more.
const ROUNDOFF: f64 = 1e-12;
const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

#[test]
fn generalized_gravity_is_minus_the_active_forces_at_rest() {
    for (label, builder) in urdf_cases() {
        let mut b = builder().0;
        b.add_force(UniformGravity { acceleration: G });
        let model = b.build().unwrap();
        let mut rng = Rng(3);
        let (q, _, _) = random_state(&model, &mut rng);
        let zeros = vec![0.0; model.nu()];
        let mut ws = Workspace::new(&model);
        let g = model
            .generalized_gravity(&mut ws, 0.4, &q)
            .unwrap()
            .generalized_forces()
            .to_vec();
        if model.num_prescribed() == 0 {
            let d = model.dynamics(&mut ws, 0.4, &q, &zeros).unwrap();
            let f = d.generalized_active_forces().to_vec();
            let scale = 1.0 + inf_norm(&f);
            let minus_f: Vec<f64> = f.iter().map(|x| -x).collect();
            assert!(rel_diff(&g, &minus_f, scale) <= ROUNDOFF, "{label}");
            assert!(inf_norm(&g) > 1.0, "{label}: gravity acts");
        }
    }
}

#[test]
fn generalized_gravity_holds_prescribed_joints_still_and_ignores_other_elements() {
    let t: f64 = 0.4;
    let elbow_at_t = 0.7 * (1.3 * t).sin();
    for base in [Base::Fixed, Base::Floating] {
        let file = "kane_test_tree/kane_test_tree.urdf";
        // The elbow on its sinusoid, with springs, joint forces, viscous
        // damping (the URDF's), and gravity both uniform and central.
        let mut b = urdf_builder(file, base, true);
        b.add_force(UniformGravity { acceleration: G });
        let (mut extra, c) = urdf_builder_and_last_joint(file, base, true);
        extra.add_force(UniformGravity { acceleration: G });
        let m0 = b.build().unwrap();
        extra.add_force(SpringDamper {
            joint: c,
            stiffness: 50.0,
            damping: 0.5,
            rest: 0.1,
        });
        extra.add_force(JointForce::new(c, |_, _, _| 4.0));
        let mixed = extra.build().unwrap();
        // The same tree with the elbow held at its position at t.
        let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
        let options = UrdfOptions::default()
            .with_base(base)
            .with_joint_dynamics(JointDynamics::ViscousDamping);
        let mut robot = urdf::load_file(path, &options).unwrap();
        robot.prescribe("elbow", Constant(elbow_at_t)).unwrap();
        let mut held = robot.into_builder().unwrap();
        held.add_force(UniformGravity { acceleration: G });
        let held = held.build().unwrap();

        let mut rng = Rng(17);
        let (q, _, _) = random_state(&m0, &mut rng);
        let zeros = vec![0.0; m0.nu()];
        let mut ws = Workspace::new(&m0);
        let g0 = m0.generalized_gravity(&mut ws, t, &q).unwrap();
        let (g0, d0) = (g0.generalized_forces().to_vec(), g0.drive_forces().to_vec());
        let mut ws = Workspace::new(&mixed);
        let gm = mixed.generalized_gravity(&mut ws, t, &q).unwrap();
        assert_eq!(
            gm.generalized_forces(),
            &g0[..],
            "{base:?}: only gravity counts"
        );
        assert_eq!(gm.drive_forces(), &d0[..], "{base:?}");
        let mut ws = Workspace::new(&held);
        let id = held
            .inverse_dynamics(&mut ws, t, &q, &zeros, &zeros)
            .unwrap();
        let scale = 1.0 + inf_norm(&g0) + inf_norm(&d0);
        assert!(
            rel_diff(id.generalized_forces(), &g0, scale) <= ROUNDOFF,
            "{base:?}"
        );
        assert!(
            rel_diff(id.drive_forces(), &d0, scale) <= ROUNDOFF,
            "{base:?}"
        );
        assert!(d0[0].abs() > 0.1, "{base:?}: the elbow holds its load");
        // The moving elbow's own inverse dynamics at rest differs (its
        // prescribed rate and acceleration act): the rest really is imposed.
        let mut ws = Workspace::new(&m0);
        let moving = m0.inverse_dynamics(&mut ws, t, &q, &zeros, &zeros).unwrap();
        assert!(rel_diff(moving.generalized_forces(), &g0, scale) > 1e-6);
    }
}

#[test]
fn generalized_gravity_is_the_gradient_of_the_potential_energy() {
    // Fixed-base arms with revolute joints only: q_r is the angle of speed r,
    // so g_r = ∂V/∂q_r. Richardson-extrapolated central differences of V
    // from the diagnostics (error O(h⁴) ~ 1e-10 relative at h = 1e-3).
    for file in ["panda/panda.urdf", "ur5/ur5.urdf"] {
        let mut b = urdf_builder(file, Base::Fixed, false);
        b.add_force(UniformGravity { acceleration: G });
        let model = b.build().unwrap();
        assert_eq!(model.nq(), model.nu());
        let mut rng = Rng(29);
        let (q, _, _) = random_state(&model, &mut rng);
        let zeros = vec![0.0; model.nu()];
        let mut ws = Workspace::new(&model);
        let g = model
            .generalized_gravity(&mut ws, 0.0, &q)
            .unwrap()
            .generalized_forces()
            .to_vec();
        let mut v = |q: &[f64]| -> f64 {
            let kin = model.kinematics(&mut ws, 0.0, q, &zeros).unwrap();
            kin.potential_energy().unwrap()
        };
        let scale = 1.0 + inf_norm(&g);
        for r in 0..model.nu() {
            let mut d = |h: f64| {
                let (mut a, mut b) = (q.clone(), q.clone());
                a[r] += h;
                b[r] -= h;
                (v(&a) - v(&b)) / (2.0 * h)
            };
            let (d1, d2) = (d(1e-3), d(5e-4));
            let grad = d2 + (d2 - d1) / 3.0;
            // Prismatic fingers: q is m, the derivative is still ∂V/∂q.
            assert!(
                (g[r] - grad).abs() <= 1e-8 * scale,
                "{file} speed {r}: {} vs {grad}",
                g[r]
            );
        }
    }
}

#[test]
fn central_gravity_counts_as_gravity() {
    let robot = SpaceRobot::with_force_elements(&SpaceRobotParams::default(), |b, _| {
        b.add_force(CentralGravity::default());
        Ok(())
    })
    .unwrap();
    let model = robot.model();
    let s = Scenario::orbit(kane::gravity::EARTH_MU).unwrap();
    let q = s.initial_q();
    let mut ws = Workspace::new(model);
    let g = model
        .generalized_gravity(&mut ws, 0.0, &q)
        .unwrap()
        .generalized_forces()
        .to_vec();
    // The base's share: minus the gravitational pull, about μ m / r² ≈ 60 N
    // on the 7.5 kg robot at orbit radius.
    let pull = Vector3::new(g[0], g[1], g[2]).norm();
    assert!((40.0..80.0).contains(&pull), "{pull}");
}
