//! URDF import checked against Pinocchio on real robots, the joint name → q/u
//! mapping, and every refused element.
//!
//! The reference du/dt (tests/data/urdf_udot_reference.txt) is computed by
//! scripts/pinocchio/urdf_reference.py: Pinocchio 4.1 parses each URDF with
//! its own parser (urdfdom) and runs ABA, cross-checked in the script by
//! CRBA + Cholesky. The vendored robots are the Franka Emika Panda
//! (Apache-2.0) and ANYbotics ANYmal C (BSD-3-Clause), from the
//! example-robot-data collection (BSD-2-Clause), with their licences beside
//! them; kane_test_tree.urdf is a synthetic tree for what they lack.
#![cfg(feature = "urdf")]

use kane::motion::Sinusoid;
use kane::urdf::{
    self, Base, JointDynamics, LinkFrame, MimicJoints, ROOT_JOINT, UrdfError, UrdfJointType,
    UrdfOptions,
};
use kane::{Error, Model, Parent, UniformGravity, Workspace};
use nalgebra::Vector3;

const REFERENCE: &str = include_str!("data/urdf_udot_reference.txt");
const TREE: &str = include_str!("data/urdf/kane_test_tree/kane_test_tree.urdf");
const PANDA: &str = include_str!("data/urdf/panda/panda.urdf");

/// The reference file's time for every case (the prescribed elbow follows
/// Sinusoid::new(0.7, 1.3) at this time).
const T: f64 = 0.4;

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

fn panda_options() -> UrdfOptions {
    UrdfOptions::fixed_base()
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore)
}

// ----- refused elements --------------------------------------------------------

fn urdf_error(text: &str, options: &UrdfOptions) -> UrdfError {
    match urdf::load_str(text, options) {
        Err(Error::Urdf(e)) => e,
        other => panic!("expected a URDF error, got {other:?}"),
    }
}

const LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>"#;

/// A robot of links `a`, `b`, `c` (massive) and the given joints.
fn robot_with(joints: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a">{LINK}</link><link name="b">{LINK}</link><link name="c">{LINK}</link>{joints}</robot>"#
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/>{extra}</joint>"#
    )
}

#[test]
fn unsupported_joint_types_are_named() {
    // Not a URDF joint type at all (urdfdom refuses `spherical` too).
    let text = robot_with(
        &(joint("j1", "revolute", "a", "b", "") + &joint("j2", "spherical", "b", "c", "")),
    );
    match urdf_error(&text, &UrdfOptions::default()) {
        UrdfError::Invalid {
            line: 1,
            context,
            message,
        } => {
            assert_eq!(context, "joint `j2`, <joint>");
            assert!(
                message.contains("unknown joint type `spherical`"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn mimic_joints_are_refused_unless_asked_for() {
    // The real Panda: its second finger mimics the first.
    let options = UrdfOptions::default().with_joint_dynamics(JointDynamics::Ignore);
    assert_eq!(
        urdf_error(PANDA, &options),
        UrdfError::Mimic {
            joint: "panda_finger_joint2".into(),
            mimicked: "panda_finger_joint1".into()
        }
    );
    let robot = urdf::load_str(PANDA, &options.with_mimic(MimicJoints::Independent)).unwrap();
    assert_eq!(robot.q_range("panda_finger_joint2"), Some(8..9));
}

#[test]
fn joint_damping_and_friction_are_refused_unless_a_rule_is_chosen() {
    let options = UrdfOptions::default().with_mimic(MimicJoints::Independent);
    assert_eq!(
        urdf_error(PANDA, &options),
        UrdfError::JointDynamics {
            joint: "panda_joint1".into(),
            damping: 0.003,
            friction: 0.0
        }
    );
    let text = robot_with(
        &(joint("j", "revolute", "a", "b", r#"<dynamics friction="0.5"/>"#)
            + &joint("k", "fixed", "b", "c", "")),
    );
    let viscous = UrdfOptions::default().with_joint_dynamics(JointDynamics::ViscousDamping);
    assert_eq!(
        urdf_error(&text, &viscous),
        UrdfError::JointDynamics {
            joint: "j".into(),
            damping: 0.0,
            friction: 0.5
        }
    );
    let ignored = UrdfOptions::default().with_joint_dynamics(JointDynamics::Ignore);
    let robot = urdf::load_str(&text, &ignored).unwrap();
    assert_eq!(robot.joint("j").unwrap().friction, 0.5);
}

#[test]
fn loops_and_forests_are_refused() {
    // c is the child of two joints.
    let text = robot_with(
        &(joint("j1", "revolute", "a", "b", "")
            + &joint("j2", "revolute", "a", "c", "")
            + &joint("j3", "revolute", "b", "c", "")),
    );
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        UrdfError::MultipleParents {
            link: "c".into(),
            first: "j2".into(),
            second: "j3".into()
        }
    );
    // b and c form a cycle apart from the root a.
    let text = robot_with(
        &(joint("j1", "revolute", "b", "c", "") + &joint("j2", "revolute", "c", "b", "")),
    );
    assert!(matches!(
        urdf_error(&text, &UrdfOptions::default()),
        UrdfError::ClosedLoop { .. }
    ));
    // Three roots.
    let text = robot_with("");
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        UrdfError::RootCount {
            count: 3,
            links: vec!["a".into(), "b".into(), "c".into()]
        }
    );
    // A joint naming a link that does not exist.
    let text = robot_with(&joint("j1", "revolute", "a", "hand", ""));
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        UrdfError::UnknownLink {
            joint: "j1".into(),
            link: "hand".into()
        }
    );
}

#[test]
fn duplicate_names_are_refused() {
    let text =
        robot_with(&(joint("j", "revolute", "a", "b", "") + &joint("j", "revolute", "b", "c", "")));
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        UrdfError::DuplicateJoint { joint: "j".into() }
    );
    let text = robot_with(
        &(joint(ROOT_JOINT, "revolute", "a", "b", "") + &joint("k", "revolute", "b", "c", "")),
    );
    assert!(urdf::load_str(&text, &UrdfOptions::fixed_base()).is_ok());
    assert_eq!(
        urdf_error(&text, &UrdfOptions::floating_base()),
        UrdfError::DuplicateJoint {
            joint: ROOT_JOINT.into()
        }
    );
    let text = format!(
        r#"<robot name="r"><link name="a">{LINK}</link><link name="a">{LINK}</link></robot>"#
    );
    assert_eq!(
        urdf_error(&text, &UrdfOptions::default()),
        UrdfError::DuplicateLink { link: "a".into() }
    );
}

#[test]
fn bad_numbers_are_named() {
    let text = robot_with(
        &(joint("j1", "revolute", "a", "b", r#"<origin xyz="0 NaN 0"/>"#)
            + &joint("j2", "fixed", "b", "c", "")),
    );
    assert!(matches!(
        urdf_error(&text, &UrdfOptions::default()),
        UrdfError::NonFinite { element: "joint", ref name, attribute: "origin xyz", .. } if name == "j1"
    ));
    let text = robot_with(
        &(joint("j1", "revolute", "a", "b", "").replace("0 0 1", "0 0 0")
            + &joint("j2", "fixed", "b", "c", "")),
    );
    assert!(matches!(
        urdf::load_str(&text, &UrdfOptions::default()),
        Err(Error::Build(kane::BuildError::InvalidAxis { ref joint, .. })) if joint == "j1"
    ));
    // Inertia breaking the triangle inequality, named by link.
    let text = r#"<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial></link></robot>"#;
    assert!(matches!(
        urdf::load_str(text, &UrdfOptions::floating_base()),
        Err(Error::Build(kane::BuildError::InvalidInertia { ref body, .. })) if body == "a"
    ));
    let text = r#"<robot name="r"><link name="a"><inertial><mass value="-1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link></robot>"#;
    assert!(matches!(
        urdf::load_str(text, &UrdfOptions::floating_base()),
        Err(Error::Build(kane::BuildError::InvalidMass { ref body, .. })) if body == "a"
    ));
}

#[test]
fn unreadable_input_is_a_typed_error() {
    assert!(matches!(
        urdf_error("<robot name=\"r\">\n<link", &UrdfOptions::default()),
        UrdfError::Xml { line: 2, .. }
    ));
    assert!(matches!(
        urdf_error(r#"<robot name="r"></robot>"#, &UrdfOptions::default()),
        UrdfError::NoLinks
    ));
    match urdf::load_file("/nonexistent/robot.urdf", &UrdfOptions::default()) {
        Err(Error::Urdf(UrdfError::Io { path, .. })) => assert_eq!(path, "/nonexistent/robot.urdf"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn only_moving_joints_can_be_prescribed() {
    let mut robot = urdf::load_str(TREE, &UrdfOptions::floating_base()).unwrap();
    assert!(matches!(
        robot.prescribe("wrist", Sinusoid::new(1.0, 1.0)),
        Err(Error::Urdf(UrdfError::UnknownJoint { ref joint })) if joint == "wrist"
    ));
    assert!(matches!(
        robot.prescribe("tool_mount", Sinusoid::new(1.0, 1.0)),
        Err(Error::Urdf(UrdfError::NotPrescribable { ref joint })) if joint == "tool_mount"
    ));
    assert!(matches!(
        robot.prescribe(ROOT_JOINT, Sinusoid::new(1.0, 1.0)),
        Err(Error::Urdf(UrdfError::NotPrescribable { ref joint })) if joint == ROOT_JOINT
    ));
}

#[test]
fn malformed_text_is_an_error_never_a_crash() {
    // Every 97th prefix of a real file, and a pathological nesting depth
    // (which would overflow the XML layers' recursion).
    let cut_points = (0..PANDA.len())
        .step_by(97)
        .filter(|&k| PANDA.is_char_boundary(k));
    for k in cut_points {
        assert!(
            urdf::load_str(&PANDA[..k], &panda_options()).is_err(),
            "prefix {k}"
        );
    }
    let n = 200_000;
    let deep = format!(
        r#"<robot name="r"><link name="a">{}{}</link></robot>"#,
        "<x>".repeat(n),
        "</x>".repeat(n)
    );
    assert!(matches!(
        urdf_error(&deep, &UrdfOptions::default()),
        UrdfError::Xml { line: 1, .. }
    ));
    // Nesting inside comments and attribute values does not count.
    let text = format!(
        r#"<robot name="r"><!-- {} --><link name="a&gt;" >{LINK}</link></robot>"#,
        "<x>".repeat(100)
    );
    assert!(urdf::load_str(&text, &UrdfOptions::floating_base()).is_ok());
}

/// A URDF `planar` joint loads as `Joint::planar` with the URDF axis as its
/// normal: the same du/dt, bit for bit, as the model built by hand.
#[test]
fn planar_joint_is_the_core_planar_joint() {
    use kane::{Body, Joint, ModelBuilder};
    use nalgebra::Matrix3;
    let text = r#"<robot name="r">
  <link name="ground"/>
  <link name="puck"><inertial><origin xyz="0.1 0.2 0"/><mass value="2"/>
    <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.5"/></inertial></link>
  <joint name="slide" type="planar"><parent link="ground"/><child link="puck"/>
    <axis xyz="0 0 1"/></joint>
</robot>"#;
    let robot = urdf::load_str(text, &UrdfOptions::fixed_base()).unwrap();
    assert_eq!(
        robot.joint("slide").unwrap().joint_type,
        UrdfJointType::Planar
    );
    let from_urdf = robot.build().unwrap();
    assert_eq!((from_urdf.nq(), from_urdf.nu()), (3, 3));

    let mut b = ModelBuilder::new();
    let body = Body::new(
        "puck",
        2.0,
        Vector3::new(0.1, 0.2, 0.0),
        Matrix3::from_diagonal(&Vector3::new(0.3, 0.4, 0.5)),
    )
    .unwrap();
    b.add_body(body, Parent::Ground, Joint::planar("slide", Vector3::z()))
        .unwrap();
    let by_hand = b.build().unwrap();

    let (q, u) = ([0.3, -0.2, 0.7], [0.5, -1.0, 2.0]);
    let (mut w1, mut w2) = (Workspace::new(&from_urdf), Workspace::new(&by_hand));
    let (mut a1, mut a2) = ([0.0; 3], [0.0; 3]);
    from_urdf.udot(&mut w1, 0.0, &q, &u, &mut a1).unwrap();
    by_hand.udot(&mut w2, 0.0, &q, &u, &mut a2).unwrap();
    assert_eq!(a1.map(f64::to_bits), a2.map(f64::to_bits));
    // Not at rest: the offset centre of mass couples the spin into the
    // translation (a check that the comparison sees a non-trivial du/dt).
    assert!(a1.iter().any(|x| x.abs() > 1e-3), "{a1:?}");

    // A planar joint cannot be prescribed.
    let mut robot = urdf::load_str(text, &UrdfOptions::fixed_base()).unwrap();
    assert!(
        robot
            .prescribe("slide", kane::motion::Constant(0.0))
            .is_err()
    );
}
