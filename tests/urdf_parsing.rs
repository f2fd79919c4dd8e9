//! Reading URDF text: unexpanded xacro refused, every unread element listed
//! with its line, visual details (a texture without a file) never stopping
//! the dynamics, parse errors naming the element, the link or joint and the
//! line, a robot with no moving joint, and no panic on mutated real files.
#![cfg(feature = "urdf")]

use kane::ode::{Integrator, Rk45, Rk45Options};
use kane::urdf::{
    self, IgnoredElement, InertiaRule, JointDynamics, MimicJoints, UrdfError, UrdfOptions,
};
use kane::{Error, MultibodySystem, UniformGravity, Workspace};
use nalgebra::Vector3;

const PANDA: &str = include_str!("data/urdf/panda/panda.urdf");
const ANYMAL: &str = include_str!("data/urdf/anymal_c/anymal.urdf");
const TREE: &str = include_str!("data/urdf/kane_test_tree/kane_test_tree.urdf");
const ICUB: &str = include_str!("data/urdf/example-robot-data/icub_description__icub.urdf");
const HECTOR: &str =
    include_str!("data/urdf/example-robot-data/hector_description__quadrotor_base.urdf");

const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>"#;

fn urdf_error(text: &str) -> UrdfError {
    match urdf::load_str(text, &UrdfOptions::fixed_base()) {
        Err(Error::Urdf(e)) => e,
        other => panic!("expected a URDF error, got {other:?}"),
    }
}

fn pendulum(extra_link: &str, extra_robot: &str) -> String {
    format!(
        "<robot name=\"p\">\n<link name=\"base\"/>\n<link name=\"bob\">\n{INERTIAL}\n{extra_link}\n</link>\n\
         <joint name=\"hinge\" type=\"continuous\"><parent link=\"base\"/><child link=\"bob\"/></joint>\n{extra_robot}\n</robot>"
    )
}

#[test]
fn unexpanded_xacro_is_refused_with_the_command_that_expands_it() {
    // The trial's file: an include and a macro call beside one link loaded
    // as a one-body robot.
    let text = format!(
        "<robot name=\"ur5\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
         <xacro:include filename=\"$(find ur_description)/urdf/ur5.urdf.xacro\"/>\n\
         <xacro:ur5_robot prefix=\"\"/>\n<link name=\"world\">{INERTIAL}</link>\n</robot>"
    );
    let e = urdf_error(&text);
    assert_eq!(
        e,
        UrdfError::Xacro {
            line: 2,
            what: "the element <xacro:include>".into()
        }
    );
    assert!(
        e.to_string()
            .contains("expand the file first (`xacro file.urdf.xacro > file.urdf`)"),
        "{e}"
    );
    // A property expression in a value, a macro body, text content.
    let expr = pendulum("", "").replace(r#"<mass value="1"/>"#, r#"<mass value="${m}"/>"#);
    assert_eq!(
        urdf_error(&expr),
        UrdfError::Xacro {
            line: 4,
            what: "the expression `${m}`".into()
        }
    );
    assert!(matches!(
        urdf_error(&pendulum(
            "",
            r#"<xacro:macro name="leg"><link name="x"/></xacro:macro>"#
        )),
        UrdfError::Xacro { line: 8, .. }
    ));
    assert!(matches!(
        urdf_error(&pendulum("", "<gazebo>${prefix}</gazebo>")),
        UrdfError::Xacro { line: 8, .. }
    ));
    // Inside a comment it is no element: the expanded files of
    // example-robot-data keep their xacro in comments.
    let commented = pendulum("", r#"<!-- <xacro:include filename="a.xacro"/> ${x} -->"#);
    assert!(urdf::load_str(&commented, &UrdfOptions::fixed_base()).is_ok());
}

#[test]
fn every_unread_element_is_listed_with_its_line() {
    let text = pendulum(
        "<collision><geometry><box size=\"1 1 1\"/></geometry><surface/></collision>\n<sensor name=\"imu\"/>",
        "<gazebo reference=\"bob\"><mu>0.5</mu></gazebo>\n<transmission name=\"t\"/>",
    );
    let robot = urdf::load_str(&text, &UrdfOptions::fixed_base()).unwrap();
    let ignored: Vec<(&str, usize)> = robot
        .ignored_elements()
        .iter()
        .map(|IgnoredElement { path, line }| (path.as_str(), *line))
        .collect();
    assert_eq!(
        ignored,
        [
            // The collision is read; only its unknown child is listed.
            ("link `bob` <collision> <surface>", 5),
            ("link `bob` <sensor>", 6),
            ("<robot> <gazebo>", 9),
            ("<robot> <transmission>", 10),
        ]
    );
    // Within the elements that are read, an unknown child is listed too.
    let text = pendulum("", "").replace(
        r#"<mass value="1"/>"#,
        r#"<mass value="1"/><damping value="3"/>"#,
    );
    let robot = urdf::load_str(&text, &UrdfOptions::fixed_base()).unwrap();
    assert_eq!(
        robot.ignored_elements(),
        [IgnoredElement {
            path: "link `bob` <inertial> <damping>".into(),
            line: 4
        }]
    );
    // The Panda: its safety controllers, nothing else; its collision meshes
    // are read and skipped by the contact geometries.
    let robot = urdf::load_str(
        PANDA,
        &UrdfOptions::fixed_base()
            .with_mimic(MimicJoints::Independent)
            .with_joint_dynamics(JointDynamics::Ignore),
    )
    .unwrap();
    let ignored = robot.ignored_elements();
    assert!(!ignored.is_empty());
    assert!(
        ignored
            .iter()
            .all(|e| e.path.ends_with("<safety_controller>")),
        "{ignored:?}"
    );
    let first = &ignored[0];
    let line = PANDA.lines().nth(first.line - 1).unwrap();
    assert!(
        line.contains("<safety_controller"),
        "line {}: {line}",
        first.line
    );
    let skipped = robot.skipped_collisions();
    assert!(
        !skipped.is_empty() && skipped.iter().all(|s| s.contains(": mesh `")),
        "{skipped:?}"
    );
}

#[test]
fn a_texture_without_a_file_does_not_stop_the_dynamics() {
    // As in the iCub files: a material with a colour and an empty texture.
    let text = pendulum(
        r#"<visual><geometry><sphere radius="0.1"/></geometry><material name="red"><color rgba="1 0 0 1"/><texture/></material></visual>"#,
        r#"<material name="grey"><texture/></material>"#,
    );
    let robot = urdf::load_str(&text, &UrdfOptions::fixed_base()).unwrap();
    assert_eq!(robot.ignored_elements().len(), 2);
    assert!(
        robot.ignored_elements()[0]
            .path
            .ends_with("<material> <texture>")
    );
    let model = robot.clone().build().unwrap();
    let visuals = robot.visual_model(&model).unwrap();
    let bob = model.body_id("bob").unwrap();
    assert_eq!(
        visuals.visuals(bob).unwrap()[0].color,
        kane::visual::Color::rgb(255, 0, 0)
    );
    // The real iCub loads (its dynamics is compared with Pinocchio in
    // urdf_example_robot_data.rs).
    let icub = urdf::load_str(
        ICUB,
        &UrdfOptions::floating_base()
            .with_joint_dynamics(JointDynamics::Ignore)
            .with_inertia(InertiaRule::PositiveSemiDefinite),
    );
    assert!(icub.is_ok(), "{icub:?}");
}

#[test]
fn parse_errors_name_the_element_the_link_or_joint_and_the_line() {
    let cases: [(&str, &str, usize, &str, &str); 6] = [
        (
            r#"<mass value="1"/>"#,
            r#"<mass value="one"/>"#,
            4,
            "link `bob`, <mass>",
            "`one` is not a number",
        ),
        (
            r#"<mass value="1"/>"#,
            r#"<mass/>"#,
            4,
            "link `bob`, <mass>",
            "required attribute `value` is missing",
        ),
        (
            r#"<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>"#,
            "",
            4,
            "link `bob`, <inertial>",
            "no <inertia> element",
        ),
        (
            r#"<child link="bob"/>"#,
            "",
            7,
            "joint `hinge`, <joint>",
            "no <child link=...> element",
        ),
        (
            r#"<parent link="base"/>"#,
            r#"<parent link="base"/><origin xyz="1 2"/>"#,
            7,
            "joint `hinge`, <origin>",
            "must have 3 numbers, it has 2",
        ),
        (
            r#"type="continuous""#,
            r#"type="hinge""#,
            7,
            "joint `hinge`, <joint>",
            "unknown joint type `hinge`",
        ),
    ];
    for (from, to, line, context, message) in cases {
        let text = pendulum("", "").replacen(from, to, 1);
        match urdf_error(&text) {
            UrdfError::Invalid {
                line: l,
                context: c,
                message: m,
            } => {
                assert_eq!((l, c.as_str()), (line, context), "{to}");
                assert!(m.contains(message), "{to}: {m}");
            }
            other => panic!("{to}: {other:?}"),
        }
    }
    // A non-finite number, with its line.
    let text = pendulum("", "").replacen(r#"<mass value="1"/>"#, r#"<mass value="inf"/>"#, 1);
    assert!(matches!(
        urdf_error(&text),
        UrdfError::NonFinite {
            line: 4,
            element: "link",
            attribute: "mass",
            ..
        }
    ));
    // Malformed XML: where the parser stopped.
    let text = pendulum("", "").replacen("</link>", "</lnk>", 1);
    assert!(matches!(urdf_error(&text), UrdfError::Xml { line: 6, .. }));
    assert!(matches!(
        urdf_error("<robot name=\"r\">\n<link name=\"a\">"),
        UrdfError::Xml { line: 2, .. }
    ));
    assert!(matches!(
        urdf_error("<sdf/>"),
        UrdfError::Xml { line: 1, .. }
    ));
}

#[test]
fn a_robot_without_moving_joints_is_a_model_with_zero_degrees_of_freedom() {
    // The Hector quadrotor's frame, one link: on a fixed base, one body
    // welded to the ground.
    let robot = urdf::load_str(HECTOR, &UrdfOptions::fixed_base()).unwrap();
    assert_eq!(robot.num_bodies(), 1);
    let mut builder = robot.into_builder().unwrap();
    builder.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = builder.build().unwrap();
    assert_eq!((model.nq(), model.nu(), model.num_bodies()), (0, 0, 1));
    let mut ws = Workspace::new(&model);
    let mut udot = [];
    model.udot(&mut ws, 0.0, &[], &[], &mut udot).unwrap();
    assert_eq!(model.mass_matrix(&mut ws, 0.0, &[]).unwrap().len(), 0);
    let kin = model.kinematics(&mut ws, 0.0, &[], &[]).unwrap();
    assert_eq!(kin.kinetic_energy(), 0.0);
    assert_eq!(kin.system_center_of_mass(), Vector3::zeros());
    // Integrating an empty state: no panic, whatever the solver says.
    let mut system = MultibodySystem::new(&model);
    if let Ok(mut rk) = Rk45::new(0, Rk45Options::default()) {
        let _ = Integrator::new().run(&mut system, &mut rk, 0.0, &[], 1.0);
    }
    // On a floating base it is a free body.
    let model = urdf::load_str(HECTOR, &UrdfOptions::floating_base())
        .unwrap()
        .build()
        .unwrap();
    assert_eq!((model.nq(), model.nu()), (7, 6));
}

/// A small deterministic generator (xorshift64*), so that a failure is
/// reproducible from its case number.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Byte ranges `start..end` in a text.
type Spans = Vec<(usize, usize)>;

/// Byte ranges of the numbers and of the elements (`<name ...>` to its
/// matching `</name>` or `/>`) of `text`.
fn spans(text: &str) -> (Spans, Spans) {
    let b = text.as_bytes();
    let mut numbers = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let s = i;
            while i < b.len() && (b[i].is_ascii_digit() || b".eE-+".contains(&b[i])) {
                i += 1;
            }
            numbers.push((s, i));
        }
        i += 1;
    }
    let mut elements = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    for (k, _) in text.match_indices('<') {
        let rest = &text[k..];
        let end = rest.find('>').map_or(text.len(), |e| k + e + 1);
        if rest.starts_with("</") {
            if let Some(s) = stack.pop() {
                elements.push((s, end));
            }
        } else if rest.starts_with("<!") || rest.starts_with("<?") {
        } else if text[..end].ends_with("/>") {
            elements.push((k, end));
        } else {
            stack.push(k);
        }
    }
    (numbers, elements)
}

/// One random mutation of `text`.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let (numbers, elements) = spans(text);
    match rng.below(7) {
        // A number replaced by something else.
        0..=2 if !numbers.is_empty() => {
            let (s, e) = numbers[rng.below(numbers.len())];
            let by = [
                "NaN", "inf", "-inf", "-1", "0", "1e308", "abc", "", "1 2", "${x}", "-0",
            ][rng.below(11)];
            format!("{}{by}{}", &text[..s], &text[e..])
        }
        // An element deleted.
        3 if !elements.is_empty() => {
            let (s, e) = elements[rng.below(elements.len())];
            format!("{}{}", &text[..s], &text[e..])
        }
        // An element duplicated.
        4 if !elements.is_empty() => {
            let (s, e) = elements[rng.below(elements.len())];
            format!("{}{}{}", &text[..e], &text[s..e], &text[e..])
        }
        // Truncated.
        5 => {
            let mut k = rng.below(text.len());
            while !text.is_char_boundary(k) {
                k -= 1;
            }
            text[..k].to_owned()
        }
        // A byte of markup replaced.
        _ => {
            // A one-byte character at k (the files are ASCII but for a few
            // names); none in a text too short or all multi-byte: unchanged.
            let one_byte = |k: usize| text.is_char_boundary(k) && text.is_char_boundary(k + 1);
            let mut k = rng.below(text.len().saturating_sub(1));
            while k > 0 && !one_byte(k) {
                k -= 1;
            }
            if text.is_empty() || !one_byte(k) {
                return text.to_owned();
            }
            let by = ["<", ">", "\"", "&", "/", " ", "\u{0}"][rng.below(7)];
            format!("{}{by}{}", &text[..k], &text[k + 1..])
        }
    }
}

#[test]
fn mutated_real_files_give_an_error_or_a_model_never_a_panic() {
    let options = [
        UrdfOptions::fixed_base(),
        UrdfOptions::floating_base()
            .with_mimic(MimicJoints::Independent)
            .with_joint_dynamics(JointDynamics::ViscousDamping)
            .with_inertia(InertiaRule::PositiveSemiDefinite),
    ];
    let (mut loaded, mut refused) = (0, 0);
    for (f, file) in [PANDA, ANYMAL, TREE, ICUB, HECTOR].iter().enumerate() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ (f as u64 + 1));
        for case in 0..300 {
            let mut text = mutate(file, &mut rng);
            if case % 3 == 0 {
                text = mutate(&text, &mut rng); // two mutations
            }
            for options in &options {
                match urdf::load_str(&text, options).and_then(|r| r.build()) {
                    Ok(model) => {
                        loaded += 1;
                        let mut ws = Workspace::new(&model);
                        let (q, u) = (model.neutral_q(), vec![0.1; model.nu()]);
                        let mut udot = vec![0.0; model.nu()];
                        // Ok, or a typed error (a mutation may make the
                        // mass matrix singular).
                        let _ = model.udot(&mut ws, 0.0, &q, &u, &mut udot);
                    }
                    Err(e) => {
                        refused += 1;
                        assert!(!e.to_string().is_empty());
                    }
                }
            }
        }
    }
    // Both outcomes occur: the mutations reach past the XML layer.
    assert!(
        loaded > 300 && refused > 300,
        "loaded {loaded}, refused {refused}"
    );
}
