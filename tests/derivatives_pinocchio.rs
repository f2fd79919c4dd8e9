//! The exact derivatives of the dynamics checked against Pinocchio's
//! `computeRNEADerivatives` and `computeABADerivatives` on Panda and UR5,
//! fixed and floating base, without and with gravity.
//!
//! The reference (tests/data/derivatives_pinocchio.json) is written by
//! scripts/pinocchio/derivatives_reference.py: Pinocchio 4.1 parses each
//! URDF itself and computes the derivatives, which the script converts to
//! kane's coordinates (the free flyer's translation speed and tangent in
//! world components, `T = diag(R, 1)`, and the terms the rotation-dependent
//! conversion adds; see its docstring) and checks two ways (the forward
//! derivatives against `−M⁻¹` times the inverse ones, the inverse ones
//! against central differences in kane's coordinates).
//!
//! Bound: `|Δ|∞ / max(|ref|∞, 1) ≤ 1e-10` per case and quantity (the
//! issue's figure); the test prints the measured worst per robot and
//! quantity.
#![cfg(feature = "urdf")]

use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{DynamicsDerivatives, Model, UniformGravity, Workspace};
use nalgebra::{DMatrix, Vector3};
use serde::Deserialize;

const REFERENCE: &str = include_str!("data/derivatives_pinocchio.json");
const TOL: f64 = 1e-10;
/// Time of the evaluation (the robots have no prescribed joint).
const T: f64 = 0.0;

#[derive(Deserialize)]
struct Reference {
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct JointState {
    name: String,
    q: Vec<f64>,
    u: Vec<f64>,
    udot: Vec<f64>,
}

#[derive(Deserialize)]
struct Case {
    robot: String,
    base: String,
    gravity_z: f64,
    state: usize,
    joints: Vec<JointState>,
    tau_q: Vec<Vec<f64>>,
    tau_u: Vec<Vec<f64>>,
    tau_udot: Vec<Vec<f64>>,
    udot: Vec<f64>,
    udot_q: Vec<Vec<f64>>,
    udot_u: Vec<Vec<f64>>,
    udot_tau: Vec<Vec<f64>>,
}

fn load(case: &Case) -> Model {
    let file = match case.robot.as_str() {
        "panda" => "panda/panda.urdf",
        "ur5" => "ur5/ur5.urdf",
        other => panic!("unknown robot {other}"),
    };
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let base = if case.base == "floating" {
        Base::Floating
    } else {
        Base::Fixed
    };
    // Pinocchio's algorithms are rigid-body only (no joint damping) and
    // load mimic joints as independent ones.
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    let robot = urdf::load_file(path, &options).unwrap();
    let mut builder = robot.into_builder().unwrap();
    if case.gravity_z != 0.0 {
        builder.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, 0.0, case.gravity_z),
        });
    }
    builder.build().unwrap()
}

/// The largest relative difference of `got` (kane's order) against `want`
/// (Pinocchio's joint order, `perm[i]` the kane index of entry i).
fn matrix_error(got: &DMatrix<f64>, want: &[Vec<f64>], perm: &[usize]) -> f64 {
    let (mut d, mut scale) = (0.0f64, 1.0f64);
    for (i, row) in want.iter().enumerate() {
        assert_eq!(row.len(), perm.len());
        for (j, w) in row.iter().enumerate() {
            d = d.max((got[(perm[i], perm[j])] - w).abs());
            scale = scale.max(w.abs());
        }
    }
    d / scale
}

fn vector_error(got: &[f64], want: &[f64], perm: &[usize]) -> f64 {
    let (mut d, mut scale) = (0.0f64, 1.0f64);
    for (i, w) in want.iter().enumerate() {
        d = d.max((got[perm[i]] - w).abs());
        scale = scale.max(w.abs());
    }
    d / scale
}

const QUANTITIES: [&str; 7] = [
    "dtau/dq",
    "dtau/du",
    "dtau/dudot",
    "du/dt",
    "dudot/dq",
    "dudot/du",
    "dudot/dtau",
];

/// Per quantity, the relative errors of one case.
fn compare(case: &Case) -> [f64; 7] {
    let model = load(case);
    let (mut q, mut u, mut udot) = (
        vec![f64::NAN; model.nq()],
        vec![f64::NAN; model.nu()],
        vec![f64::NAN; model.nu()],
    );
    let mut perm = Vec::new();
    for j in &case.joints {
        let id = model.joint_id(&j.name).unwrap();
        let (qr, ur) = (model.q_range(id).unwrap(), model.u_range(id).unwrap());
        q[qr].copy_from_slice(&j.q);
        u[ur.clone()].copy_from_slice(&j.u);
        udot[ur.clone()].copy_from_slice(&j.udot);
        perm.extend(ur);
    }
    assert_eq!(perm.len(), model.nu());
    assert!(q.iter().chain(&u).chain(&udot).all(|x| x.is_finite()));
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    model
        .inverse_dynamics_derivatives(&mut ws, &mut d, T, &q, &u, &udot)
        .unwrap();
    let inverse = [
        matrix_error(d.tau_wrt_q(), &case.tau_q, &perm),
        matrix_error(d.tau_wrt_u(), &case.tau_u, &perm),
        matrix_error(d.tau_wrt_udot(), &case.tau_udot, &perm),
    ];
    model.udot_derivatives(&mut ws, &mut d, T, &q, &u).unwrap();
    [
        inverse[0],
        inverse[1],
        inverse[2],
        vector_error(d.udot(), &case.udot, &perm),
        matrix_error(d.udot_wrt_q(), &case.udot_q, &perm),
        matrix_error(d.udot_wrt_u(), &case.udot_u, &perm),
        matrix_error(d.udot_wrt_tau(), &case.udot_tau, &perm),
    ]
}

#[test]
fn derivatives_match_pinocchio_on_panda_and_ur5() {
    let reference: Reference = serde_json::from_str(REFERENCE).unwrap();
    assert_eq!(reference.cases.len(), 16);
    let mut worst: Vec<((String, String), [f64; 7])> = Vec::new();
    let mut failures = Vec::new();
    for case in &reference.cases {
        let e = compare(case);
        let key = (case.robot.clone(), case.base.clone());
        match worst.iter_mut().find(|(k, _)| *k == key) {
            Some((_, w)) => w.iter_mut().zip(&e).for_each(|(w, e)| *w = w.max(*e)),
            None => worst.push((key, e)),
        }
        for (name, e) in QUANTITIES.iter().zip(&e) {
            if e.is_nan() || *e > TOL {
                failures.push(format!(
                    "{} {} g={} state {}: {name} off by {e:e}",
                    case.robot, case.base, case.gravity_z, case.state
                ));
            }
        }
    }
    for ((robot, base), w) in &worst {
        let row: Vec<String> = QUANTITIES
            .iter()
            .zip(w)
            .map(|(n, e)| format!("{n} {e:.1e}"))
            .collect();
        println!("{robot} {base}: {}", row.join(", "));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
