//! URDF joints and links beyond the plain tree of massive links: URDF
//! `floating` joints, massless links (the intermediate links of humanoid
//! hips and shoulders, a massless root under a floating base, zero mass
//! with a rotational inertia), and a robot with no moving joint.
#![cfg(feature = "urdf")]

use kane::motion::Sinusoid;
use kane::urdf::{self, UrdfError, UrdfJointType, UrdfOptions};
use kane::{Error, Workspace};

const TREE: &str = include_str!("data/urdf/kane_test_tree/kane_test_tree.urdf");

fn urdf_error(text: &str, options: &UrdfOptions) -> UrdfError {
    match urdf::load_str(text, options) {
        Err(Error::Urdf(e)) => e,
        other => panic!("expected a URDF error, got {other:?}"),
    }
}

#[test]
fn a_floating_joint_is_a_free_joint() {
    // A fixed base whose massless world link carries the tree on a URDF
    // floating joint is the same robot as the tree on a floating base.
    let world = TREE.replacen(
        "<link ",
        r#"<link name="world"/><joint name="float" type="floating"><parent link="world"/><child link="torso"/></joint><link "#,
        1,
    );
    assert!(
        world.contains(r#"<link name="torso">"#),
        "the tree's root is `torso`"
    );
    let by_joint = urdf::load_str(&world, &UrdfOptions::fixed_base()).unwrap();
    assert_eq!(
        by_joint.joint("float").unwrap().joint_type,
        UrdfJointType::Floating
    );
    assert_eq!(by_joint.q_range("float"), Some(0..7));
    assert!(matches!(
        urdf::load_str(&world, &UrdfOptions::fixed_base())
            .unwrap()
            .prescribe("float", Sinusoid::new(1.0, 1.0)),
        Err(Error::Urdf(UrdfError::NotPrescribable { .. }))
    ));
    let a = by_joint.build().unwrap();
    let b = urdf::load_str(TREE, &UrdfOptions::floating_base())
        .unwrap()
        .build()
        .unwrap();
    assert_eq!((a.nq(), a.nu()), (b.nq(), b.nu()));
    let q: Vec<f64> = (0..a.nq()).map(|i| 0.3 * (i as f64 + 1.0).sin()).collect();
    let mut q = q;
    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    q[3..7].iter_mut().for_each(|x| *x /= norm);
    let u: Vec<f64> = (0..a.nu()).map(|i| 0.5 * (i as f64 * 0.7).cos()).collect();
    let (mut wa, mut wb) = (Workspace::new(&a), Workspace::new(&b));
    let (mut da, mut db) = (vec![0.0; a.nu()], vec![0.0; b.nu()]);
    a.udot(&mut wa, 0.0, &q, &u, &mut da).unwrap();
    b.udot(&mut wb, 0.0, &q, &u, &mut db).unwrap();
    for (x, y) in da.iter().zip(&db) {
        assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} vs {y}");
    }
}

#[test]
fn massless_links_are_bodies_where_the_dynamics_is_well_posed() {
    let text = r#"<robot name="r"><link name="base"/><link name="frame"/>
        <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
        <joint name="weld" type="fixed"><parent link="base"/><child link="frame"/></joint>
        <joint name="hinge" type="revolute"><parent link="frame"/><child link="arm"/><origin xyz="1 0 0"/></joint>
        </robot>"#;
    // Fixed base: the massless base and frame are the ground.
    let model = urdf::load_str(text, &UrdfOptions::fixed_base())
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(model.num_bodies(), 1);
    // Floating base on the massless root: the root's rotation about the
    // hinge axis and the hinge move the arm alike, so the mass matrix is
    // singular; the evaluation says at which speed.
    let model = urdf::load_str(text, &UrdfOptions::floating_base())
        .unwrap()
        .build()
        .unwrap();
    let (q, u) = (model.neutral_q(), vec![0.0; model.nu()]);
    let mut udot = vec![0.0; model.nu()];
    match model.udot(&mut Workspace::new(&model), 0.0, &q, &u, &mut udot) {
        Err(kane::EvalError::MassMatrixNotPositiveDefinite { .. }) => {}
        other => panic!("{other:?}"),
    }
    // A massless link with no inertia at the end of a moving joint: its
    // joint moves nothing, refused at build naming it.
    let text = text.replace(
        r#"<link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>"#,
        r#"<link name="arm"/>"#,
    );
    assert!(matches!(
        urdf::load_str(&text, &UrdfOptions::fixed_base()).unwrap().build(),
        Err(Error::Build(kane::BuildError::SingularJointInertia { ref body, ref joint, .. }))
            if body == "arm" && joint == "hinge"
    ));
    // The humanoid's hip: two massless links between three hinges, then
    // a massive thigh. Well posed (the thigh has inertia about every axis),
    // and the same dynamics as one spherical-like chain with the mass on
    // the last link: M is the thigh's rotational inertia in the joint axes.
    let hip = format!(
        r#"<robot name="hip"><link name="pelvis"/><link name="h1"/><link name="h2"/>
        <link name="thigh"><inertial><origin xyz="0 0 -0.2"/><mass value="3"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.01"/></inertial></link>
        {}{}{}</robot>"#,
        r#"<joint name="yaw" type="revolute"><parent link="pelvis"/><child link="h1"/><axis xyz="0 0 1"/></joint>"#,
        r#"<joint name="roll" type="revolute"><parent link="h1"/><child link="h2"/><axis xyz="1 0 0"/></joint>"#,
        r#"<joint name="pitch" type="revolute"><parent link="h2"/><child link="thigh"/><axis xyz="0 1 0"/></joint>"#
    );
    let model = urdf::load_str(&hip, &UrdfOptions::fixed_base())
        .unwrap()
        .build()
        .unwrap();
    assert_eq!((model.num_bodies(), model.nu()), (3, 3));
    let mut ws = Workspace::new(&model);
    let m = model.mass_matrix(&mut ws, 0.0, &[0.0; 3]).unwrap();
    // At q = 0 the axes are z, x, y; the thigh's inertia about the hip:
    // diag(0.05 + 3 * 0.04, 0.05 + 3 * 0.04, 0.01) in x, y, z.
    let expected = [[0.01, 0.0, 0.0], [0.0, 0.17, 0.0], [0.0, 0.0, 0.17]];
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (m[(i, j)] - expected[i][j]).abs() < 1e-15,
                "M[{i}][{j}] = {}",
                m[(i, j)]
            );
        }
    }
    // Zero mass with a rotational inertia (`bolt`'s feet): a rotor.
    let rotor = r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.2"/></inertial></link>
        <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
        <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>"#;
    let one = rotor.replace(
        r#"<joint name="slide" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>"#,
        "",
    );
    let model = urdf::load_str(&one, &UrdfOptions::fixed_base())
        .unwrap()
        .build();
    // A model needs some mass in total.
    assert!(matches!(model, Err(Error::Build(kane::BuildError::NoMass))));
    let with_mass = one.replace(
        r#"<link name="a"/>"#,
        r#"<link name="a"/><link name="c"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link><joint name="c" type="continuous"><parent link="a"/><child link="c"/></joint>"#,
    );
    let model = urdf::load_str(&with_mass, &UrdfOptions::fixed_base())
        .unwrap()
        .build()
        .unwrap();
    let spin = model
        .u_range(model.joint_id("spin").unwrap())
        .unwrap()
        .start;
    let mut ws = Workspace::new(&model);
    let m = model.mass_matrix(&mut ws, 0.0, &[0.0; 2]).unwrap();
    assert_eq!(m[(spin, spin)], 0.2);
    // A massless body translated by its joint: refused at build.
    let slide = with_mass.replace(
        r#"type="continuous"><parent link="a"/><child link="b"/>"#,
        r#"type="prismatic"><parent link="a"/><child link="b"/>"#,
    );
    assert!(matches!(
        urdf::load_str(&slide, &UrdfOptions::fixed_base()).unwrap().build(),
        Err(Error::Build(kane::BuildError::MasslessTranslation { ref body, ref joint }))
            if body == "b" && joint == "spin"
    ));
    // Two parents for b in `rotor`: still a loop.
    assert!(matches!(
        urdf_error(rotor, &UrdfOptions::fixed_base()),
        UrdfError::MultipleParents { .. }
    ));
}
