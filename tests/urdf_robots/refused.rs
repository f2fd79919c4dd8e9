//! Elements the importer refuses, each a typed error naming it.

use super::*;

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
