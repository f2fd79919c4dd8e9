//! Inverse dynamics and the generalized gravity checked against Pinocchio on
//! real robots, fixed and floating base, with and without gravity.
//!
//! The reference (tests/data/rnea_reference.txt) is written by
//! scripts/pinocchio/rnea_reference.py: Pinocchio 4.1 parses each URDF with
//! its own parser (urdfdom) and computes `rnea(q, v, a)` (cross-checked in
//! the script against CRBA + nonLinearEffects) and
//! `computeGeneralizedGravity(q)` (against `rnea(q, 0, 0)`), converted to
//! kane's coordinates and speeds joint by joint (the free flyer's force part
//! rotated to world components, `τ_lin = R τ_lin,Pin`; see the script's
//! docstring). Robots: Franka Emika Panda, UR5, ANYmal C, TALOS (reduced),
//! and the synthetic test tree (prismatic and continuous joints, welded
//! links), also with its elbow prescribed, where the elbow's row is the
//! drive force.
#![cfg(feature = "urdf")]

use kane::motion::Sinusoid;
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Model, UniformGravity, Workspace};
use nalgebra::Vector3;

const REFERENCE: &str = include_str!("data/rnea_reference.txt");
/// The reference's time (the prescribed elbow follows Sinusoid::new(0.7, 1.3)).
const T: f64 = 0.4;
/// Relative bound per case, `|Δ|∞ / max(|ref|∞, 1)` (the 1e-10).
const TOL: f64 = 1e-10;

struct Row {
    name: String,
    q: Vec<f64>,
    u: Vec<f64>,
    udot: Vec<f64>,
    tau: Vec<f64>,
    g: Vec<f64>,
}

struct Case {
    robot: String,
    base: Base,
    gravity_z: f64,
    state: usize,
    rows: Vec<Row>,
}

fn floats(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|x| x.parse().expect("reference float"))
        .collect()
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    let mut current: Option<Case> = None;
    for line in REFERENCE.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = line.split(';').collect();
        match f[0] {
            "case" => {
                current = Some(Case {
                    robot: f[1].to_owned(),
                    base: if f[2] == "floating" {
                        Base::Floating
                    } else {
                        Base::Fixed
                    },
                    gravity_z: f[3].parse().unwrap(),
                    state: f[4].parse().unwrap(),
                    rows: Vec::new(),
                })
            }
            "end" => out.push(current.take().expect("case before end")),
            name => current.as_mut().unwrap().rows.push(Row {
                name: name.to_owned(),
                q: floats(f[1]),
                u: floats(f[2]),
                udot: floats(f[3]),
                tau: floats(f[4]),
                g: floats(f[5]),
            }),
        }
    }
    out
}

fn load(case: &Case) -> Model {
    let file = match case.robot.as_str() {
        "panda" => "panda/panda.urdf",
        "ur5" => "ur5/ur5.urdf",
        "anymal_c" => "anymal_c/anymal.urdf",
        "talos_reduced" => "example-robot-data/talos_data__talos_reduced.urdf",
        "kane_test_tree" | "kane_test_tree_prescribed" => "kane_test_tree/kane_test_tree.urdf",
        other => panic!("unknown robot {other}"),
    };
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    // Pinocchio's rnea is rigid-body only (no joint damping) and loads mimic
    // joints as independent ones.
    let options = UrdfOptions::default()
        .with_base(case.base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    let mut robot = urdf::load_file(path, &options).unwrap();
    if case.robot == "kane_test_tree_prescribed" {
        robot.prescribe("elbow", Sinusoid::new(0.7, 1.3)).unwrap();
    }
    let mut builder = robot.into_builder().unwrap();
    if case.gravity_z != 0.0 {
        builder.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, 0.0, case.gravity_z),
        });
    }
    builder.build().unwrap()
}

/// The largest relative difference of τ and of g on one case.
fn compare(case: &Case) -> (f64, f64) {
    let model = load(case);
    let (nq, nu) = (model.nq(), model.nu());
    let (mut q, mut u, mut udot) = (vec![f64::NAN; nq], vec![f64::NAN; nu], vec![f64::NAN; nu]);
    for row in &case.rows {
        let id = model.joint_id(&row.name).unwrap();
        let (qr, ur) = (model.q_range(id).unwrap(), model.u_range(id).unwrap());
        q[qr].copy_from_slice(&row.q);
        u[ur.clone()].copy_from_slice(&row.u);
        udot[ur].copy_from_slice(&row.udot);
    }
    assert!(q.iter().chain(&u).chain(&udot).all(|x| x.is_finite()));
    let mut ws = Workspace::new(&model);
    let prescribed: Vec<usize> = model
        .body_ids()
        .filter(|&b| model.joint(b).unwrap().is_prescribed())
        .map(|b| b.index())
        .collect();
    // One quantity's (kane, reference) pairs over every joint's entries.
    let diff = |out: &[f64], drives: &[f64], pick: fn(&Row) -> &[f64]| {
        let (mut d, mut scale) = (0.0f64, 1.0f64);
        for row in &case.rows {
            let id = model.joint_id(&row.name).unwrap();
            let got: &[f64] = match prescribed.iter().position(|&k| k == id.index()) {
                Some(i) => &drives[i..i + 1],
                None => &out[model.u_range(id).unwrap()],
            };
            let want = pick(row);
            assert_eq!(got.len(), want.len(), "{} {}", case.robot, row.name);
            for (a, b) in got.iter().zip(want) {
                d = d.max((a - b).abs());
                scale = scale.max(b.abs());
            }
        }
        d / scale
    };
    let id = model.inverse_dynamics(&mut ws, T, &q, &u, &udot).unwrap();
    let e_tau = diff(id.generalized_forces(), id.drive_forces(), |r| &r.tau);
    let g = model.generalized_gravity(&mut ws, T, &q).unwrap();
    let e_g = diff(g.generalized_forces(), g.drive_forces(), |r| &r.g);
    (e_tau, e_g)
}

#[test]
fn inverse_dynamics_and_gravity_match_pinocchio_on_every_robot() {
    let cases = cases();
    assert_eq!(
        cases.len(),
        72,
        "6 robots x 2 bases x 2 gravities x 3 states"
    );
    let mut worst: Vec<(String, f64, f64)> = Vec::new();
    let mut failures = Vec::new();
    for case in &cases {
        let (e_tau, e_g) = compare(case);
        if !(e_tau <= TOL && e_g <= TOL) {
            failures.push(format!(
                "{} {:?} g={} state {}: tau {e_tau:e}, g {e_g:e}",
                case.robot, case.base, case.gravity_z, case.state
            ));
        }
        let label = format!("{} {:?}", case.robot, case.base);
        match worst.iter_mut().find(|(r, ..)| *r == label) {
            Some((_, t, g)) => {
                *t = t.max(e_tau);
                *g = g.max(e_g);
            }
            None => worst.push((label, e_tau, e_g)),
        }
    }
    // Shown with --nocapture: the accuracy table of the report.
    for (robot, t, g) in &worst {
        println!("{robot}: largest relative difference tau {t:.1e}, g {g:.1e}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn the_gravity_vector_of_the_reference_is_nonzero_only_with_gravity() {
    // Guards the reference itself: g = 0 without gravity, and large with it
    // (a file of zeros would pass the comparison above trivially for g).
    for case in cases() {
        let largest = case
            .rows
            .iter()
            .flat_map(|r| r.g.iter())
            .fold(0.0f64, |m, x| m.max(x.abs()));
        if case.gravity_z == 0.0 {
            assert_eq!(largest, 0.0, "{}", case.robot);
        } else {
            assert!(largest > 1.0, "{} {largest}", case.robot);
        }
    }
}
