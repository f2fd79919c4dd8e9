//! The planar joint against references: Pinocchio's `JointModelPlanar`
//! (tests/data/planar_pinocchio.txt, by scripts/pinocchio/planar_reference.py):
//! M and du/dt; partial velocities against finite differences along dq/dt;
//! constraints (the assembly's retraction) and the linearization, a planar
//! body pinned in its plane being a compound pendulum, `ω² = m g d / I_O`;
//! labels, the neutral state, `State`'s accessors and build-time refusals.

mod common;
mod planar;

use common::Rng;
use kane::constraints::{BallClosure, ConstraintSet, ConstraintWorkspace};
use kane::linearize::Linearizer;
use kane::{Body, BuildError, Joint, Model, ModelBuilder, Parent, State, Workspace};
use nalgebra::{DMatrix, Vector2, Vector3};
use planar::*;

#[test]
fn mass_matrix_and_udot_match_pinocchio_joint_model_planar() {
    let text = include_str!("data/planar_pinocchio.txt");
    let mut cases = 0;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    while let Some(head) = lines.next() {
        let name = head.split(';').nth(1).unwrap();
        let mut field = |tag: &str| -> Vec<f64> {
            let l = lines.next().unwrap();
            let mut it = l.split(';');
            assert_eq!(it.next(), Some(tag));
            it.map(|x| x.parse().unwrap()).collect()
        };
        let (q, u, udot, m) = (field("q"), field("u"), field("udot"), field("M"));
        assert_eq!(lines.next(), Some("end"));
        let model = pinocchio_model(name);
        let got = udot_both(&model, &q, &u);
        let scale = udot.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        let err = got
            .iter()
            .zip(&udot)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
        eprintln!("Pinocchio {name}: du/dt {:e} (relative)", err / scale);
        assert!(
            err < 1e-12 * scale,
            "{name}: du/dt {got:?} vs {udot:?}: {err:e}"
        );
        let mm = mass_matrix(&model, &q);
        let want = DMatrix::from_row_slice(4, 4, &m);
        let err = (&mm - &want).amax();
        eprintln!("Pinocchio {name}: M {:e} (relative)", err / want.amax());
        assert!(err < 1e-13 * want.amax(), "{name}: M {err:e}\n{mm}{want}");
        assert_spd(&mm);
        cases += 1;
    }
    assert_eq!(cases, 6);
}

#[test]
fn partial_velocities_are_the_derivatives_of_the_positions_along_dq_dt() {
    // v_k = Σ_r v_r^k u_r and ω_k = Σ_r ω_r^k u_r against central differences
    // of the mass centres and rotations along q ± h dq/dt(q, u).
    let mut rng = Rng(3);
    for name in ["planar_root", "planar_on_arm"] {
        let model = pinocchio_model(name);
        let q: Vec<f64> = (0..4).map(|_| rng.range(-1.0, 1.0)).collect();
        let u: Vec<f64> = (0..4).map(|_| rng.range(-1.5, 1.5)).collect();
        let mut qd = vec![0.0; 4];
        model.qdot(&q, &u, &mut qd).unwrap();
        let h = 1e-6;
        let at = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
        let (qp, qm) = (at(h), at(-h));
        let zeros = [0.0; 4];
        let (mut w0, mut wp, mut wm) = (
            Workspace::new(&model),
            Workspace::new(&model),
            Workspace::new(&model),
        );
        let kin = model.kinematics(&mut w0, 0.0, &q, &u).unwrap();
        let kp = model.kinematics(&mut wp, 0.0, &qp, &zeros).unwrap();
        let km = model.kinematics(&mut wm, 0.0, &qm, &zeros).unwrap();
        for id in model.body_ids() {
            let fd_v =
                (kp.center_of_mass(id).unwrap() - km.center_of_mass(id).unwrap()) / (2.0 * h);
            let fd_r =
                (kp.rotation(id).unwrap().matrix() - km.rotation(id).unwrap().matrix()) / (2.0 * h);
            let w_skew = fd_r * kin.rotation(id).unwrap().matrix().transpose();
            let fd_w = Vector3::new(w_skew[(2, 1)], w_skew[(0, 2)], w_skew[(1, 0)]);
            let (mut v, mut w) = (Vector3::zeros(), Vector3::zeros());
            for (r, ur) in u.iter().enumerate() {
                v += kin.partial_velocity(id, r).unwrap() * *ur;
                w += kin.partial_angular_velocity(id, r).unwrap() * *ur;
            }
            assert!((v - kin.velocity(id).unwrap()).norm() < 1e-14 * 10.0);
            eprintln!(
                "{name}: partials vs differences: v {:e}, ω {:e}",
                (v - fd_v).norm(),
                (w - fd_w).norm()
            );
            assert!((v - fd_v).norm() < 1e-8, "{name} {id:?}: v {v} vs {fd_v}");
            assert!((w - fd_w).norm() < 1e-8, "{name} {id:?}: ω {w} vs {fd_w}");
        }
    }
}

/// A planar body (normal z) in gravity −y, its point `pin` held at the
/// ground origin by an in-plane ball closure: a compound pendulum.
fn pinned_puck() -> (Model, ConstraintSet, f64) {
    let (m, d) = (2.0, 0.4);
    let i_zz = 0.09;
    let puck = body(
        "puck",
        m,
        [d, 0.0, 0.0],
        [[0.05, 0.0, 0.0], [0.0, 0.07, 0.0], [0.0, 0.0, i_zz]],
    );
    let mut b = ModelBuilder::new();
    let p = b
        .add_body(puck, Parent::Ground, Joint::planar("table", Vector3::z()))
        .unwrap();
    gravity(&mut b, Vector3::new(0.0, -9.81, 0.0));
    let model = b.build().unwrap();
    let pin =
        BallClosure::to_ground("pin", p, Vector3::zeros(), Vector3::zeros()).in_plane(Vector3::z());
    let set = ConstraintSet::new(&model, vec![Box::new(pin)]).unwrap();
    let omega = (m * 9.81 * d / (i_zz + m * d * d)).sqrt();
    (model, set, omega)
}

#[test]
fn a_pinned_planar_body_assembles_and_linearizes_to_a_compound_pendulum() {
    let (model, set, omega) = pinned_puck();
    // Assembly from a guess off the constraint: Newton through the planar
    // retraction must bring the origin back to the pin, keeping θ's role.
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let mut q = vec![0.05, -0.03, 0.6];
    let mut u = vec![0.2, -0.1, 0.5];
    let iterations = set
        .assemble(&model, &mut ws, 0.0, &mut q, &mut u, 1e-13)
        .unwrap();
    assert!(iterations >= 1);
    assert!(q[0].abs() < 1e-13 && q[1].abs() < 1e-13, "{q:?}");
    // The pinned origin has no velocity: the child-side speeds vanish.
    assert!(u[0].abs() < 1e-12 && u[1].abs() < 1e-12, "{u:?}");
    // Hanging: the body's x axis points down, θ = −π/2.
    let q0 = [0.0, 0.0, -std::f64::consts::FRAC_PI_2];
    let lm = Linearizer::new(&model, &set)
        .unwrap()
        .linearize(0.0, &q0, &[0.0; 3])
        .unwrap();
    let ev = lm.eigenvalues();
    let im = ev.iter().fold(0.0f64, |m, e| m.max(e.im));
    eprintln!(
        "pendulum frequency: {:e} (relative)",
        (im - omega).abs() / omega
    );
    assert!((im - omega).abs() < 1e-9 * omega, "{ev:?} vs ω = {omega}");
    assert!(ev.iter().all(|e| e.re.abs() < 1e-9), "{ev:?}");
}

#[test]
fn labels_neutral_state_and_refusals() {
    let (model, _, _) = puck_with_pendulum(Vector3::z(), None);
    let names: Vec<&str> = (0..model.nu())
        .map(|r| model.speed_name(r).unwrap())
        .collect();
    assert_eq!(
        names,
        ["table/vx", "table/vy", "table/wz", "hinge/angle_rate"]
    );
    assert_eq!(model.neutral_q(), vec![0.0; 4]);
    let id = model.joint_id("table").unwrap();
    let mut state = State::new(&model);
    state
        .set_planar_pose("table", Vector2::new(0.4, -0.2), 1.1)
        .unwrap()
        .set_planar_velocity(id, Vector2::new(0.3, 0.5), -0.7)
        .unwrap();
    assert_eq!(state.y(), &[0.4, -0.2, 1.1, 0.0, 0.3, 0.5, -0.7, 0.0]);
    assert_eq!(
        state.planar_velocity("table").unwrap(),
        (Vector2::new(0.3, 0.5), -0.7)
    );
    assert_eq!(
        state.planar_pose(id).unwrap(),
        (Vector2::new(0.4, -0.2), 1.1)
    );
    assert!(matches!(
        state.planar_pose("hinge"),
        Err(kane::EvalError::JointKindMismatch {
            kind: "revolute",
            ..
        })
    ));
    assert!(matches!(
        state.coordinate("table"),
        Err(kane::EvalError::JointKindMismatch { kind: "planar", .. })
    ));
    assert_eq!(
        (model.q_range(id).unwrap(), model.u_range(id).unwrap()),
        (0..3, 0..3)
    );

    let add = |joint: Joint, body: Body| {
        let mut b = ModelBuilder::new();
        b.add_body(body, Parent::Ground, joint)
            .map(|_| ())
            .and_then(|_| b.build().map(|_| ()))
    };
    let puck = || {
        body(
            "puck",
            1.0,
            [0.0; 3],
            [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
        )
    };
    assert!(matches!(
        add(Joint::planar("p", Vector3::zeros()), puck()),
        Err(BuildError::InvalidAxis { .. })
    ));
    assert!(matches!(
        add(
            Joint::planar("p", Vector3::z()).prescribed(kane::motion::Sinusoid::new(0.1, 1.0)),
            puck()
        ),
        Err(BuildError::PrescribedMultiDof { .. })
    ));
    // A point mass off the joint origin has no inertia about its own
    // normal line: the spin moves nothing.
    let point = Body::point_mass("dot", 1.0)
        .unwrap()
        .with_center_of_mass(Vector3::x())
        .unwrap();
    assert!(matches!(
        add(Joint::planar("p", Vector3::z()), point),
        Err(BuildError::SingularJointInertia { .. })
    ));
    // A rod along the normal: the same.
    let rod = Body::slender_rod("rod", 1.0, 1.0, Vector3::z()).unwrap();
    assert!(matches!(
        add(Joint::planar("p", Vector3::z()), rod),
        Err(BuildError::SingularJointInertia { .. })
    ));
    // A rod in the plane spins about its normal: accepted.
    let rod = Body::slender_rod("rod", 1.0, 1.0, Vector3::x()).unwrap();
    assert!(add(Joint::planar("p", Vector3::z()), rod).is_ok());
}
