//! Recordings: the poses recorded at output times equal the kinematics of the
//! states at those times, and independent closed forms where there are some.

mod visual_scene;

use approx::assert_relative_eq;
use kane::motion::Sinusoid;
use kane::ode::{Integrator, Output, PostStep, Rk45, Rk45Options, StepOptions, Tolerances};
use kane::visual::{Recorder, Recording, Scene, View, ViewCenter, VisualError, VisualModel};
use kane::{Body, Joint, Model, ModelBuilder, MultibodySystem, Parent, Workspace};
use nalgebra::{Isometry3, Rotation3, UnitQuaternion, Vector3};

/// A free base with a prescribed arm and a free (unactuated) hinge on the
/// arm: every kind of coordinate the recording has to follow.
fn robot() -> Model {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 4.0, Vector3::new(0.8, 0.4, 0.3)).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let arm = b
        .add_body(
            Body::slender_rod("arm", 0.6, 0.7, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.35, 0.0, 0.0))
                .unwrap(),
            base,
            Joint::revolute("shoulder", Vector3::z())
                .with_parent_placement(Isometry3::translation(0.4, 0.0, 0.0))
                .prescribed(Sinusoid::new(0.8, 2.0)),
        )
        .unwrap();
    b.add_body(
        Body::sphere("hand", 0.3, 0.05)
            .unwrap()
            .with_center_of_mass(Vector3::new(0.2, 0.0, 0.0))
            .unwrap(),
        arm,
        Joint::revolute("wrist", Vector3::y())
            .with_parent_placement(Isometry3::translation(0.7, 0.0, 0.0)),
    )
    .unwrap();
    b.build().unwrap()
}

fn y0() -> Vec<f64> {
    let q = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5);
    let qc = q.quaternion();
    vec![
        // q: base position, quaternion (w, x, y, z), wrist angle
        1.0, -2.0, 0.5, qc.w, qc.i, qc.j, qc.k, 0.4, //
        // u: base velocity (E), angular velocity (body), wrist rate
        0.2, 0.1, -0.3, 0.4, -0.6, 0.9, 1.5,
    ]
}

fn options() -> Rk45Options {
    Rk45Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-9,
                atol: 1e-11.into(),
            },
            ..Rk45Options::default().step
        },
        ..Rk45Options::default()
    }
}

#[test]
fn recording_equals_the_kinematics_at_every_output_time() {
    let model = robot();
    let y0 = y0();
    let times: Vec<f64> = (0..=40).map(|i| 0.05 * i as f64).collect();
    let mut system = MultibodySystem::new(&model);
    let mut stepper = Rk45::new(y0.len(), options()).unwrap();
    let solution = Integrator::new()
        .output(Output::Times(times.clone()))
        .run(&mut system, &mut stepper, 0.0, &y0, 2.0)
        .unwrap();
    let recording = Recording::from_solution(&model, &solution).unwrap();
    assert_eq!(recording.times(), &times[..]);
    assert_eq!(recording.num_bodies(), 3);
    assert_eq!(recording.body_names(), ["base", "arm", "hand"]);

    let mut ws = Workspace::new(&model);
    let nq = model.nq();
    for (i, (t, y)) in solution.iter().enumerate() {
        let kin = model.kinematics(&mut ws, t, &y[..nq], &y[nq..]).unwrap();
        for id in model.body_ids() {
            let pose = recording.pose(i, id).unwrap();
            // Same kinematics pass: the origin is the same number; the
            // rotation went through a quaternion and back (round-off).
            assert_eq!(
                pose.translation.vector,
                kin.origin(id).unwrap(),
                "frame {i}"
            );
            assert_relative_eq!(
                *pose.rotation.to_rotation_matrix().matrix(),
                *kin.rotation(id).unwrap().matrix(),
                epsilon = 1e-15
            );
        }
        assert_eq!(
            *recording.center_of_mass(i).unwrap(),
            kin.system_center_of_mass()
        );
        // Independently of the kinematics pass: the floating base's pose is
        // its coordinates (identity placements).
        let base = recording.frame(i).unwrap()[0];
        assert_eq!(base.translation.vector, Vector3::new(y[0], y[1], y[2]));
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(y[3], y[4], y[5], y[6]));
        assert_relative_eq!(base.rotation.angle_to(&q), 0.0, epsilon = 1e-7);
    }
    assert!(recording.frame(41).is_none());
}

#[test]
fn prescribed_pendulum_matches_its_closed_form() {
    // θ(t) = A sin Ωt about y: the rod's rotation is R_y(θ) and its origin
    // stays at the hinge; the bob sits at R_y(θ) (0, 0, −L).
    use visual_scene::{A, L, OMEGA};
    let p = visual_scene::pendulum();
    let rec = visual_scene::recording(&p, 50);
    for (i, &t) in rec.times().iter().enumerate() {
        let r = Rotation3::from_axis_angle(&Vector3::y_axis(), A * (OMEGA * t).sin());
        let rod = rec.pose(i, p.rod).unwrap();
        assert_relative_eq!(
            *rod.rotation.to_rotation_matrix().matrix(),
            *r.matrix(),
            epsilon = 1e-14
        );
        assert_eq!(rod.translation.vector, Vector3::zeros());
        let bob = rec.pose(i, p.bob).unwrap();
        assert_relative_eq!(
            bob.translation.vector,
            r * Vector3::new(0.0, 0.0, -L),
            epsilon = 1e-14
        );
        assert_eq!(
            rec.pose(i, p.base).unwrap().translation.vector,
            Vector3::new(0.0, -1.2, -0.9)
        );
    }
}

#[test]
fn a_post_step_hook_records_the_same_poses_as_the_solution() {
    // Recording while integrating (the hook sees each accepted step's end)
    // gives the frames that Output::Steps stores.
    let model = robot();
    let y0 = y0();
    let nq = model.nq();
    let mut recorder = Recorder::new(&model);
    recorder.record(0.0, &y0[..nq], &y0[nq..]).unwrap();
    let mut system = MultibodySystem::new(&model);
    let mut stepper = Rk45::new(y0.len(), options()).unwrap();
    let solution = {
        let recorder = &mut recorder;
        Integrator::new()
            .output(Output::Steps)
            .post_step(move |t, y| {
                recorder
                    .record(t, &y[..nq], &y[nq..])
                    .expect("an accepted state is recordable");
                Ok(PostStep::Continue)
            })
            .run(&mut system, &mut stepper, 0.0, &y0, 1.0)
            .unwrap()
    };
    let hooked = recorder.finish();
    let stored = Recording::from_solution(&model, &solution).unwrap();
    assert!(stored.num_frames() > 10);
    assert_eq!(hooked, stored);
}

#[test]
fn scene_follows_the_requested_centre() {
    let model = robot();
    let y0 = y0();
    let mut system = MultibodySystem::new(&model);
    let mut stepper = Rk45::new(y0.len(), options()).unwrap();
    let solution = Integrator::new()
        .output(Output::Interval(0.25))
        .run(&mut system, &mut stepper, 0.0, &y0, 2.0)
        .unwrap();
    let rec = Recording::from_solution(&model, &solution).unwrap();
    let visuals = VisualModel::from_model(&model);
    let base = model.body_id("base").unwrap();
    for (center, expect) in [
        (ViewCenter::CenterOfMass, None),
        (
            ViewCenter::InitialCenterOfMass,
            Some(*rec.center_of_mass(0).unwrap()),
        ),
        (
            ViewCenter::Fixed(Vector3::new(1.0, 2.0, 3.0)),
            Some(Vector3::new(1.0, 2.0, 3.0)),
        ),
        (ViewCenter::Body(base), None),
    ] {
        let view = View {
            center,
            ..View::default()
        };
        let scene = Scene::new(&visuals, &rec, &view).unwrap();
        for (i, &t) in rec.times().iter().enumerate() {
            let c = match (center, expect) {
                (_, Some(c)) => c,
                (ViewCenter::CenterOfMass, None) => *rec.center_of_mass(i).unwrap(),
                _ => rec.pose(i, base).unwrap().translation.vector,
            };
            let drawn = scene.pose_at(t, base).unwrap();
            let true_pose = rec.pose(i, base).unwrap();
            assert_relative_eq!(
                drawn.translation.vector + c,
                true_pose.translation.vector,
                epsilon = 1e-12
            );
            assert_eq!(drawn.rotation, true_pose.rotation);
        }
    }
    // Between frames the scene interpolates: halfway, the mean position.
    let scene = Scene::new(&visuals, &rec, &View::default()).unwrap();
    let (a, b) = (
        scene.pose_at(0.25, base).unwrap(),
        scene.pose_at(0.5, base).unwrap(),
    );
    let mid = scene.pose_at(0.375, base).unwrap();
    assert_relative_eq!(
        mid.translation.vector,
        (a.translation.vector + b.translation.vector) / 2.0,
        epsilon = 1e-14
    );
}

#[test]
fn mismatched_inputs_are_refused() {
    let model = robot();
    let p = visual_scene::pendulum();
    let rec = visual_scene::recording(&p, 4);
    assert!(matches!(
        Scene::new(&VisualModel::from_model(&model), &rec, &View::default()),
        Err(VisualError::BodyMismatch { .. })
    ));
    let empty = Recorder::new(&p.model).finish();
    assert!(matches!(
        Scene::new(&VisualModel::from_model(&p.model), &empty, &View::default()),
        Err(VisualError::EmptyRecording)
    ));
    // A body id of another, larger model is out of the pendulum's range.
    let mut b = ModelBuilder::new();
    let mut last = Parent::Ground;
    for k in 0..4 {
        let id = b
            .add_body(
                Body::point_mass(format!("p{k}"), 1.0).unwrap(),
                last,
                Joint::fixed(format!("j{k}")),
            )
            .unwrap();
        last = Parent::Body(id);
    }
    let four = b.build().unwrap();
    let beyond = View {
        center: ViewCenter::Body(four.body_id("p3").unwrap()),
        ..View::default()
    };
    assert!(matches!(
        Scene::new(&VisualModel::from_model(&p.model), &rec, &beyond),
        Err(VisualError::UnknownBody {
            index: 3,
            bodies: 3
        })
    ));
}
