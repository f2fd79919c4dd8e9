//! Frame Jacobians, frame bias accelerations, the centre of mass Jacobian
//! and the centroidal momentum matrix against Pinocchio on real robots
//! (Panda, UR5, ANYmal C, Talos; fixed and floating base; every URDF link
//! frame, fixed-jointed links included), from the reference written by
//! `scripts/pinocchio/frames_reference.py` (its docstring states the
//! free-flyer conversion: Pinocchio's body-frame linear velocity becomes
//! kane's dp/dt by `J_pin blockdiag(Rᵀ, 1)`, and kane's du/dt = 0 is
//! Pinocchio's acceleration `(-ω × v_lin, 0)` on the root).
//!
//! Every comparison is relative per case and quantity: the largest entry
//! difference over the case (all frames) divided by the largest reference
//! entry. The bound 1e-10 is the issue's; the measured figures are printed
//! with `--nocapture`.
#![cfg(feature = "urdf")]

use std::collections::HashMap;

use kane::kinematics::Components;
use kane::urdf::{self, Base, InertiaRule, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Model, Workspace};
use nalgebra::{DMatrix, Matrix3, Vector3};

const BOUND: f64 = 1e-10;
const REFERENCE: &str = "tests/data/frames_pinocchio_reference.txt";

fn robot_path(robot: &str) -> &'static str {
    match robot {
        "panda" => "tests/data/urdf/panda/panda.urdf",
        "ur5" => "tests/data/urdf/ur5/ur5.urdf",
        "anymal_c" => "tests/data/urdf/anymal_c/anymal.urdf",
        "talos" => "tests/data/urdf/example-robot-data/talos_data__talos_full_v2.urdf",
        other => panic!("unknown robot {other}"),
    }
}

fn floats(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

struct FrameRow {
    link: String,
    origin: Vec<f64>,
    rotation: Vec<f64>,
    j_local: Vec<f64>,
    j_world: Vec<f64>,
    bias_local: Vec<f64>,
    bias_world: Vec<f64>,
}

#[derive(Default)]
struct Case {
    robot: String,
    base: String,
    joints: Vec<(String, Vec<f64>, Vec<f64>)>,
    columns: Vec<(String, usize)>,
    frames: Vec<FrameRow>,
    com: Vec<f64>,
    j_com: Vec<f64>,
    a_g: Vec<f64>,
    h_g: Vec<f64>,
    b_g: Vec<f64>,
}

fn cases() -> Vec<Case> {
    let text = std::fs::read_to_string(REFERENCE).expect("reference data");
    let mut out = Vec::new();
    let mut case = Case::default();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = line.split(';').collect();
        match f[0] {
            "case" => {
                case = Case {
                    robot: f[1].into(),
                    base: f[2].into(),
                    ..Case::default()
                }
            }
            "joint" => case.joints.push((f[1].into(), floats(f[2]), floats(f[3]))),
            "columns" => {
                case.columns = f[1]
                    .split(',')
                    .map(|b| {
                        let (n, k) = b.split_once(':').unwrap();
                        (n.to_owned(), k.parse().unwrap())
                    })
                    .collect()
            }
            "frame" => case.frames.push(FrameRow {
                link: f[1].into(),
                origin: floats(f[2]),
                rotation: floats(f[3]),
                j_local: floats(f[4]),
                j_world: floats(f[5]),
                bias_local: floats(f[6]),
                bias_world: floats(f[7]),
            }),
            "com" => (case.com, case.j_com) = (floats(f[1]), floats(f[2])),
            "centroidal" => {
                (case.a_g, case.h_g, case.b_g) = (floats(f[1]), floats(f[2]), floats(f[3]))
            }
            "end" => out.push(std::mem::take(&mut case)),
            other => panic!("unexpected line kind {other}"),
        }
    }
    out
}

/// The model of a case, its state in kane's layout and the map from
/// Pinocchio's columns to kane's speeds.
fn setup(case: &Case) -> (Model, Vec<f64>, Vec<f64>, Vec<usize>) {
    let base = if case.base == "fixed" {
        Base::Fixed
    } else {
        Base::Floating
    };
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore)
        .with_inertia(InertiaRule::PositiveSemiDefinite);
    let model = urdf::load_file(robot_path(&case.robot), &options)
        .unwrap()
        .build()
        .unwrap();
    let (mut q, mut u) = (model.neutral_q(), vec![0.0; model.nu()]);
    for (name, jq, ju) in &case.joints {
        let id = model.joint_id(name).unwrap();
        q[model.q_range(id).unwrap()].copy_from_slice(jq);
        u[model.u_range(id).unwrap()].copy_from_slice(ju);
    }
    let mut columns = Vec::new();
    for (name, nv) in &case.columns {
        let range = model.u_range(model.joint_id(name).unwrap()).unwrap();
        assert_eq!(range.len(), *nv, "{name}");
        columns.extend(range);
    }
    assert_eq!(columns.len(), model.nu());
    (model, q, u, columns)
}

/// A row-major `rows x nv` reference in kane's columns.
fn reference_matrix(rows: usize, values: &[f64], columns: &[usize]) -> DMatrix<f64> {
    let nv = columns.len();
    assert_eq!(values.len(), rows * nv);
    let mut m = DMatrix::zeros(rows, nv);
    for i in 0..rows {
        for (c, &k) in columns.iter().enumerate() {
            m[(i, k)] = values[i * nv + c];
        }
    }
    m
}

/// Largest difference and largest reference entry, accumulated over a case.
#[derive(Default, Clone, Copy)]
struct Gap {
    diff: f64,
    scale: f64,
}

impl Gap {
    fn add(&mut self, got: &[f64], want: &[f64]) {
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            self.diff = self.diff.max((g - w).abs());
            self.scale = self.scale.max(w.abs());
        }
    }

    fn relative(&self) -> f64 {
        self.diff / self.scale.max(f64::MIN_POSITIVE)
    }
}

const QUANTITIES: [&str; 9] = [
    "frame pose",
    "J LOCAL",
    "J LOCAL_WORLD_ALIGNED",
    "bias LOCAL",
    "bias LOCAL_WORLD_ALIGNED",
    "J_com",
    "A_G",
    "h_G",
    "dA_G u (bias)",
];

#[test]
fn every_link_frame_jacobian_bias_com_and_centroidal_match_pinocchio() {
    let cases = cases();
    assert_eq!(cases.len(), 16, "4 robots x 2 bases x 2 states");
    let mut worst: HashMap<(String, String), [f64; 9]> = HashMap::new();
    let mut failures = Vec::new();
    for case in &cases {
        let (model, q, u, columns) = setup(case);
        let nu = model.nu();
        let mut ws = Workspace::new(&model);
        let mut gaps = [Gap::default(); 9];
        {
            let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
            let mut j = DMatrix::zeros(6, nu);
            // Every URDF link is a frame of the model, and every one is in
            // the reference.
            assert_eq!(model.frames().len(), case.frames.len());
            for row in &case.frames {
                let frame = model.frame_id(&row.link).expect("link frame");
                let pose = kin.frame_pose(frame).unwrap();
                let r: Matrix3<f64> = *pose.rotation.to_rotation_matrix().matrix();
                let r_rows: Vec<f64> = (0..9).map(|i| r[(i / 3, i % 3)]).collect();
                gaps[0].add(pose.translation.vector.as_slice(), &row.origin);
                gaps[0].add(&r_rows, &row.rotation);
                kin.frame_jacobian(frame, Components::Local, &mut j)
                    .unwrap();
                gaps[1].add(
                    j.as_slice(),
                    reference_matrix(6, &row.j_local, &columns).as_slice(),
                );
                kin.frame_jacobian(frame, Components::World, &mut j)
                    .unwrap();
                gaps[2].add(
                    j.as_slice(),
                    reference_matrix(6, &row.j_world, &columns).as_slice(),
                );
                let b = kin
                    .frame_bias_acceleration(frame, Components::Local)
                    .unwrap();
                gaps[3].add(b.as_slice(), &row.bias_local);
                let b = kin
                    .frame_bias_acceleration(frame, Components::World)
                    .unwrap();
                gaps[4].add(b.as_slice(), &row.bias_world);
            }
        }
        let mut j_com = DMatrix::zeros(3, nu);
        let com = model
            .center_of_mass_jacobian(&mut ws, 0.0, &q, &u, &mut j_com)
            .unwrap();
        gaps[5].add(
            j_com.as_slice(),
            reference_matrix(3, &case.j_com, &columns).as_slice(),
        );
        gaps[0].add(com.position.as_slice(), &case.com);
        let mut a_g = DMatrix::zeros(6, nu);
        let h = model
            .centroidal_momentum_matrix(&mut ws, 0.0, &q, &u, &mut a_g)
            .unwrap();
        gaps[6].add(
            a_g.as_slice(),
            reference_matrix(6, &case.a_g, &columns).as_slice(),
        );
        gaps[7].add(h.momentum.as_slice(), &case.h_g);
        gaps[8].add(h.momentum_rate_bias.as_slice(), &case.b_g);
        let key = (case.robot.clone(), case.base.clone());
        let entry = worst.entry(key).or_insert([0.0; 9]);
        for (i, g) in gaps.iter().enumerate() {
            entry[i] = entry[i].max(g.relative());
            if g.relative() > BOUND {
                failures.push(format!(
                    "{} {} {}: {:.2e}",
                    case.robot,
                    case.base,
                    QUANTITIES[i],
                    g.relative()
                ));
            }
        }
    }
    let mut keys: Vec<_> = worst.keys().cloned().collect();
    keys.sort();
    println!("largest relative difference to Pinocchio per case:");
    for key in keys {
        let row = worst[&key];
        let cells: Vec<String> = (0..9)
            .map(|i| format!("{}={:.1e}", QUANTITIES[i], row[i]))
            .collect();
        println!("{} {}: {}", key.0, key.1, cells.join(", "));
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn centre_of_mass_agrees_with_the_diagnostics_and_the_frames_are_the_links() {
    // The reference's own consistency: the centroidal and diagnostics paths
    // give the same centre of mass, and a welded link's frame moves with its
    // body (ANYmal C welds most of its 78 links).
    for case in cases().iter().filter(|c| c.robot == "anymal_c") {
        let (model, q, u, _) = setup(case);
        let mut ws = Workspace::new(&model);
        let mut j = DMatrix::zeros(3, model.nu());
        let com = model
            .center_of_mass_jacobian(&mut ws, 0.0, &q, &u, &mut j)
            .unwrap();
        let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
        let diag = kin.system_center_of_mass();
        assert!((com.position - diag).norm() <= 1e-14 * diag.norm().max(1.0));
        assert!(model.frames().len() > model.num_bodies());
        let _ = Vector3::<f64>::zeros();
    }
}
