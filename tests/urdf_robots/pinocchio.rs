//! Du/dt against Pinocchio, joint names and loading.

use super::*;

fn data_path(rel: &str) -> String {
    format!("{}/tests/data/urdf/{rel}", env!("CARGO_MANIFEST_DIR"))
}

struct JointRow {
    name: String,
    q: Vec<f64>,
    u: Vec<f64>,
    udot: Vec<f64>,
}

struct Case {
    robot: String,
    base: Base,
    gravity_z: f64,
    state: usize,
    joints: Vec<JointRow>,
}

fn floats(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|x| x.parse().expect("reference float"))
        .collect()
}

fn reference_cases() -> Vec<Case> {
    let mut cases = Vec::new();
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
                    joints: Vec::new(),
                })
            }
            "end" => cases.push(current.take().expect("case before end")),
            name => current.as_mut().unwrap().joints.push(JointRow {
                name: name.to_owned(),
                q: floats(f[1]),
                u: floats(f[2]),
                udot: floats(f[3]),
            }),
        }
    }
    cases
}

/// The robot of a reference case, as the test loads it.
fn load_case(case: &Case) -> Model {
    let (file, options) = match case.robot.as_str() {
        "kane_test_tree" | "kane_test_tree_prescribed" => {
            ("kane_test_tree/kane_test_tree.urdf", UrdfOptions::default())
        }
        // Pinocchio's ABA is rigid-body only and loads the mimic finger as
        // an independent joint.
        "panda" => (
            "panda/panda.urdf",
            UrdfOptions::default()
                .with_mimic(MimicJoints::Independent)
                .with_joint_dynamics(JointDynamics::Ignore),
        ),
        "panda_damped" => (
            "panda/panda.urdf",
            UrdfOptions::default()
                .with_mimic(MimicJoints::Independent)
                .with_joint_dynamics(JointDynamics::ViscousDamping),
        ),
        "anymal_c" => ("anymal_c/anymal.urdf", UrdfOptions::default()),
        other => panic!("unknown robot {other}"),
    };
    let mut robot = urdf::load_file(data_path(file), &options.with_base(case.base)).unwrap();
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

#[test]
fn udot_matches_pinocchio_on_every_robot_fixed_and_floating() {
    let cases = reference_cases();
    assert_eq!(cases.len(), 51, "reference file has all cases");
    let mut worst: Vec<(String, f64)> = Vec::new();
    for case in &cases {
        let model = load_case(case);
        let mut q = vec![f64::NAN; model.nq()];
        let mut u = vec![f64::NAN; model.nu()];
        // Assemble the state joint by joint from the names: this is the
        // name → q/u mapping under test.
        for row in &case.joints {
            let id = model
                .joint_id(&row.name)
                .unwrap_or_else(|| panic!("{}: no joint {}", case.robot, row.name));
            let (qr, ur) = (model.q_range(id).unwrap(), model.u_range(id).unwrap());
            assert_eq!(qr.len(), row.q.len(), "{} q of {}", case.robot, row.name);
            assert_eq!(ur.len(), row.u.len(), "{} u of {}", case.robot, row.name);
            q[qr].copy_from_slice(&row.q);
            u[ur].copy_from_slice(&row.u);
        }
        assert!(
            q.iter().chain(&u).all(|x| x.is_finite()),
            "every coordinate set"
        );
        let mut ws = Workspace::new(&model);
        let mut udot = vec![0.0; model.nu()];
        model.udot(&mut ws, T, &q, &u, &mut udot).unwrap();
        let mut diff = 0.0_f64;
        let mut scale = 0.0_f64;
        for row in &case.joints {
            let ur = model.u_range(model.joint_id(&row.name).unwrap()).unwrap();
            for (k, r) in ur.zip(&row.udot) {
                diff = diff.max((udot[k] - r).abs());
                scale = scale.max(r.abs());
            }
        }
        let rel = diff / scale;
        assert!(
            rel <= 1e-10,
            "{} {:?} g={} state {}: |du/dt - Pinocchio| / |Pinocchio| = {rel:e}",
            case.robot,
            case.base,
            case.gravity_z,
            case.state
        );
        match worst.iter_mut().find(|(r, _)| *r == case.robot) {
            Some((_, w)) => *w = w.max(rel),
            None => worst.push((case.robot.clone(), rel)),
        }
    }
    // Shown with --nocapture: the largest difference on each robot.
    for (robot, w) in worst {
        println!("{robot}: largest relative du/dt difference against Pinocchio {w:.1e}");
    }
}

#[test]
fn joint_names_map_to_q_and_u_in_depth_first_order() {
    let robot = urdf::load_str(TREE, &UrdfOptions::floating_base()).unwrap();
    // Floating root, then the arm (first child in the file after the welded
    // battery), then the leg.
    let expected = [
        (ROOT_JOINT, 0..7, 0..6),
        ("shoulder", 7..8, 6..7),
        ("elbow", 8..9, 7..8),
        ("telescope_slide", 9..10, 8..9),
        ("hip_slide", 10..11, 9..10),
        ("knee", 11..12, 10..11),
    ];
    for (name, qr, ur) in &expected {
        assert_eq!(robot.q_range(name).as_ref(), Some(qr), "{name}");
        assert_eq!(robot.u_range(name).as_ref(), Some(ur), "{name}");
    }
    // Fixed joints have no body and no coordinates.
    for name in ["battery_mount", "elbow_offset", "tool_mount"] {
        assert_eq!(robot.joint_body(name), None);
        assert_eq!(robot.q_range(name), None);
        assert_eq!(robot.joint(name).unwrap().joint_type, UrdfJointType::Fixed);
    }
    let elbow = robot.joint("elbow").unwrap();
    assert_eq!(elbow.joint_type, UrdfJointType::Revolute);
    assert_eq!((elbow.lower, elbow.upper, elbow.effort), (-2.0, 2.0, 40.0));
    assert_eq!(
        robot.joint("shoulder").unwrap().joint_type,
        UrdfJointType::Continuous
    );

    let model = robot.clone().build().unwrap();
    assert_eq!((model.nq(), model.nu(), model.num_bodies()), (12, 11, 6));
    for (name, qr, ur) in expected {
        let id = model.joint_id(name).unwrap();
        assert_eq!(Some(id), robot.joint_body(name));
        assert_eq!(
            (model.q_range(id).unwrap(), model.u_range(id).unwrap()),
            (qr, ur)
        );
    }
    assert_eq!(model.speed_name(6).unwrap(), "shoulder/angle_rate");
    assert_eq!(model.speed_name(8).unwrap(), "telescope_slide/rate");
    // Bodies are named after the link on the moving joint; welded links are
    // merged: all 17.5 kg of the file are on the floating robot.
    let torso = model.body_id("torso").unwrap();
    assert_eq!(model.joint(torso).unwrap().name(), ROOT_JOINT);
    assert!(model.body_id("battery").is_none());
    assert!((model.total_mass() - 17.5).abs() < 1e-13);
    assert!((model.body(torso).unwrap().mass() - 9.5).abs() < 1e-15);
    // Where the welded links are: the battery on the torso body at its
    // joint origin; the massless elbow frame on the upper arm.
    let battery = robot.link_frame("battery").unwrap();
    assert_eq!(battery.parent, Parent::Body(torso));
    assert!((battery.pose.translation.vector - Vector3::new(-0.05, 0.0, -0.1)).norm() < 1e-15);
    let upper_arm = model.body_id("upper_arm").unwrap();
    assert_eq!(
        robot.link_frame("elbow_frame").unwrap().parent,
        Parent::Body(upper_arm)
    );

    // A fixed base: the torso and battery are the ground.
    let fixed = urdf::load_str(TREE, &UrdfOptions::fixed_base()).unwrap();
    assert_eq!(fixed.q_range("shoulder"), Some(0..1));
    assert_eq!(
        fixed.link_frame("battery"),
        Some(&LinkFrame {
            parent: Parent::Ground,
            pose: battery.pose
        })
    );
    let model = fixed.build().unwrap();
    assert_eq!((model.nq(), model.nu(), model.num_bodies()), (5, 5, 5));
    assert!((model.total_mass() - 8.0).abs() < 1e-13);
}

#[test]
fn prescribing_a_joint_removes_its_coordinate() {
    let mut robot = urdf::load_str(TREE, &UrdfOptions::fixed_base()).unwrap();
    robot.prescribe("elbow", Sinusoid::new(0.7, 1.3)).unwrap();
    assert_eq!(robot.q_range("elbow"), Some(1..1));
    assert_eq!(robot.q_range("telescope_slide"), Some(1..2));
    let model = robot.build().unwrap();
    assert_eq!((model.nq(), model.nu()), (4, 4));
    let elbow = model.joint_id("elbow").unwrap();
    assert!(model.joint(elbow).unwrap().is_prescribed());
    assert!(model.u_range(elbow).unwrap().is_empty());
}

#[test]
fn a_file_and_its_text_load_the_same_robot() {
    let a = urdf::load_file(data_path("panda/panda.urdf"), &panda_options()).unwrap();
    let b = urdf::load_str(PANDA, &panda_options()).unwrap();
    assert_eq!(a.name(), "panda");
    // The same joints, bodies by index (each load tags its ids with the
    // builder they will be added to, so the ids themselves differ).
    let strip = |r: &urdf::UrdfRobot| -> Vec<_> {
        r.joints()
            .iter()
            .map(|j| {
                let mut j = j.clone();
                let index = j.body.map(|b| b.index());
                j.body = None;
                (j, index)
            })
            .collect()
    };
    assert_eq!(strip(&a), strip(&b));
    let (ma, mb) = (a.build().unwrap(), b.build().unwrap());
    assert_eq!((ma.nq(), ma.nu(), ma.num_bodies()), (9, 9, 9));
    for (ia, ib) in ma.body_ids().zip(mb.body_ids()) {
        assert_eq!(ma.body(ia).unwrap(), mb.body(ib).unwrap());
    }
}
