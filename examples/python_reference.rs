//! Reference values for the Python package's bit-for-bit tests
//! (python/tests/test_rust_bits.py): du/dt and the mass matrix computed by
//! the Rust crate itself, at deterministic states, on the models the Python
//! package builds (URDF robots, a `ModelBuilder` model, the space robot),
//! with joint forces `tau` added as the last force element, as the binding
//! does; and a contact case: du/dt and the contact reports of a scene with
//! compliant contact and a spring-damper joint limit, and a run with rigid
//! impacts at a point contact and a joint limit; and the exact derivatives
//! of the dynamics (python/tests/test_derivatives.py). Every float is written as
//! the hex of its bits.
//!
//! Run: `cargo run --release --example python_reference > python/tests/data/rust_reference.json`

use kane::contact::{
    CompliantContact, ContactGeometry, HuntCrossley, ImpactLaw, ImpactOptions, JointLimit,
    LimitEnforcement, RegularizedCoulomb, Shape, UnilateralContact, install_joint_limits,
    simulate_with_impacts,
};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::motion::Sinusoid;
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{
    Body, BodyLoad, DynamicsDerivatives, EvalError, ForceAccumulator, ForceElement, Joint,
    Kinematics, Model, ModelBuilder, Parent, SpringDamper, UniformGravity, Workspace,
};
use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::{Value, json};

/// Constant generalized forces, one per speed (the binding's `tau`).
#[derive(Debug)]
struct Tau(Vec<f64>);

impl ForceElement for Tau {
    fn accumulate(
        &self,
        _: &Kinematics<'_>,
        f: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        for (r, &v) in self.0.iter().enumerate() {
            f.add_generalized_force(r, v)?;
        }
        Ok(())
    }
}

fn hex(x: f64) -> Value {
    Value::String(format!("{:016x}", x.to_bits()))
}

fn hexes(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| hex(x)).collect())
}

/// A deterministic state k of a model: joint values in ±0.9, speeds in
/// ±0.7, joint forces in ±2; quaternions of free joints normalized.
fn state(model: &Model, k: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let kf = k as f64;
    let mut q: Vec<f64> = (0..model.nq())
        .map(|i| 0.9 * (1.7 * i as f64 + 0.61 * kf + 0.3).sin())
        .collect();
    for id in model.body_ids() {
        let j = model.joint(id).unwrap();
        if matches!(j.kind(), kane::JointKind::Free) && !j.is_prescribed() {
            let r = model.q_range(id).unwrap();
            q[r.start + 3] = 0.8 + 0.1 * kf;
        }
    }
    model.normalize_quaternions(&mut q).unwrap();
    let u = (0..model.nu())
        .map(|i| 0.7 * (0.9 * i as f64 + 1.3 * kf).cos())
        .collect();
    let tau = (0..model.nu())
        .map(|i| 2.0 * (0.4 * i as f64 + 0.77 * kf + 0.1).sin())
        .collect();
    (q, u, tau)
}

/// du/dt and M of `build(tau)` at states 0..n, at time `t(k)`.
fn cases(base: &dyn Fn(&[f64]) -> Model, n: usize, t: impl Fn(usize) -> f64) -> Vec<Value> {
    let probe = base(&[]);
    (0..n)
        .map(|k| {
            let (q, u, tau) = state(&probe, k);
            let model = base(&tau);
            let mut ws = Workspace::new(&model);
            let mut udot = vec![0.0; model.nu()];
            let tk = t(k);
            model.udot(&mut ws, tk, &q, &u, &mut udot).unwrap();
            let m = model.mass_matrix(&mut ws, tk, &q).unwrap();
            let nu = model.nu();
            let mm: Vec<f64> = (0..nu * nu).map(|i| m[(i / nu, i % nu)]).collect();
            json!({"t": hex(tk), "q": hexes(&q), "u": hexes(&u), "tau": hexes(&tau),
                   "udot": hexes(&udot), "mass_matrix": hexes(&mm)})
        })
        .collect()
}

fn urdf_model(path: &str, base: Base, g: [f64; 3], tau: &[f64]) -> Model {
    let opts = UrdfOptions::default()
        .with_base(base)
        .with_joint_dynamics(JointDynamics::Ignore)
        .with_mimic(MimicJoints::Independent);
    let robot = urdf::load_file(path, &opts).unwrap();
    let mut b = robot.into_builder().unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(g[0], g[1], g[2]),
    });
    if !tau.is_empty() {
        b.add_force(Tau(tau.to_vec()));
    }
    b.build().unwrap()
}

/// The builder model of python/tests/test_rust_bits.py, call for call.
fn builder_model(tau: &[f64]) -> Model {
    let mut b = ModelBuilder::new();
    let inertia1 = Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.0, 0.0, 0.0, 0.04);
    let l1 = b
        .add_body(
            Body::new("link1", 1.5, Vector3::new(0.1, 0.0, -0.2), inertia1).unwrap(),
            Parent::Ground,
            Joint::revolute("hinge1", Vector3::new(0.0, 1.0, 0.0)),
        )
        .unwrap();
    let inertia2 = Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.005));
    let place2 = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, -0.5),
        UnitQuaternion::from_quaternion(Quaternion::new(1.0, 0.0, 0.0, 0.0)),
    );
    let l2 = b
        .add_body(
            Body::new("link2", 0.8, Vector3::new(0.0, 0.0, -0.3), inertia2).unwrap(),
            l1,
            Joint::revolute("hinge2", Vector3::new(1.0, 0.0, 0.0)).with_parent_placement(place2),
        )
        .unwrap();
    let place3 = Isometry3::from_parts(
        Translation3::new(0.1, 0.0, 0.0),
        UnitQuaternion::from_quaternion(Quaternion::new(0.2f64.cos(), 0.0, 0.2f64.sin(), 0.0)),
    );
    let motion = Sinusoid {
        amplitude: 0.1,
        angular_frequency: 2.0,
        phase: 0.3,
        offset: 0.05,
    };
    b.add_body(
        Body::new("slider", 0.3, Vector3::zeros(), Matrix3::zeros()).unwrap(),
        l2,
        Joint::prismatic("slide", Vector3::new(0.0, 0.0, 1.0))
            .with_parent_placement(place3)
            .prescribed(motion),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: l2,
        stiffness: 3.0,
        damping: 0.2,
        rest: 0.1,
    });
    b.add_force(BodyLoad::constant(
        l1,
        Vector3::new(0.1, 0.0, 0.0),
        Vector3::new(1.0, 0.0, 0.5),
        Vector3::new(0.0, 0.2, 0.0),
    ));
    if !tau.is_empty() {
        b.add_force(Tau(tau.to_vec()));
    }
    b.build().unwrap()
}

fn space_robot_model(tau: &[f64]) -> Model {
    let tau = tau.to_vec();
    let r = SpaceRobot::with_force_elements(&SpaceRobotParams::default(), |b, _| {
        if !tau.is_empty() {
            b.add_force(Tau(tau));
        }
        Ok(())
    })
    .unwrap();
    r.model().clone()
}

/// The contact scene of python/tests/test_contact_bits.py, call for call: a
/// ball and a box on free joints and an arm on a revolute joint; gravity,
/// then compliant contact among a ground plane, a sphere, a box and a
/// capsule, then the arm's limit (a spring-damper, or an impact), then
/// `tau`. Returns the model, the contact element and the impact limits.
fn contact_model(tau: &[f64], impact_limit: bool) -> (Model, CompliantContact, Vec<JointLimit>) {
    let mut b = ModelBuilder::new();
    let diag = |x: f64, y: f64, z: f64| Matrix3::from_diagonal(&Vector3::new(x, y, z));
    let ball = b
        .add_body(
            Body::new("ball", 0.5, Vector3::zeros(), diag(0.002, 0.002, 0.002)).unwrap(),
            Parent::Ground,
            Joint::free("ball_joint"),
        )
        .unwrap();
    let cube = b
        .add_body(
            Body::new("box", 1.0, Vector3::zeros(), diag(0.004, 0.004, 0.006)).unwrap(),
            Parent::Ground,
            Joint::free("box_joint"),
        )
        .unwrap();
    let place = Isometry3::from_parts(
        Translation3::new(0.0, 1.0, 0.6),
        UnitQuaternion::from_quaternion(Quaternion::new(1.0, 0.0, 0.0, 0.0)),
    );
    let arm = b
        .add_body(
            Body::new(
                "arm",
                0.7,
                Vector3::new(0.0, 0.0, -0.25),
                diag(0.01, 0.01, 0.002),
            )
            .unwrap(),
            Parent::Ground,
            Joint::revolute("arm_joint", Vector3::new(0.0, 1.0, 0.0)).with_parent_placement(place),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let capsule_pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, -0.25),
        UnitQuaternion::from_quaternion(Quaternion::new(1.0, 0.0, 0.0, 0.0)),
    );
    let box_pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::from_quaternion(Quaternion::new(1.0, 0.0, 0.0, 0.0)),
    );
    let geometries = vec![
        ContactGeometry::ground_plane("ground", 0.0).unwrap(),
        ContactGeometry::sphere("ball", ball.into(), Vector3::zeros(), 0.1).unwrap(),
        ContactGeometry::new(
            "box",
            cube.into(),
            box_pose,
            Shape::Box {
                half_extents: Vector3::new(0.1, 0.1, 0.05),
            },
        )
        .unwrap(),
        ContactGeometry::new(
            "arm",
            arm.into(),
            capsule_pose,
            Shape::Capsule {
                radius: 0.05,
                half_length: 0.2,
            },
        )
        .unwrap(),
    ];
    let contact = CompliantContact::new(
        geometries,
        HuntCrossley::new(1e5, 1.5, 0.3).unwrap(),
        RegularizedCoulomb::new(0.6, 1e-2).unwrap(),
    )
    .unwrap();
    b.add_force(contact.clone());
    let enforcement = if impact_limit {
        LimitEnforcement::Impact { restitution: 0.6 }
    } else {
        LimitEnforcement::SpringDamper {
            stiffness: 200.0,
            damping: 1.5,
        }
    };
    let limit = JointLimit::new(arm, "arm_joint", -0.5, 0.5, enforcement).unwrap();
    let impacts = install_joint_limits(&mut b, &[limit]);
    if !tau.is_empty() {
        b.add_force(Tau(tau.to_vec()));
    }
    (b.build().unwrap(), contact, impacts)
}

/// States of the contact scene: each geometry in contact (the ball 2 mm
/// into the ground, the box tilted on a corner, the arm's capsule below
/// the ground and past its lower limit), moving.
fn contact_states() -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let (c, s) = (0.05f64.cos(), 0.05f64.sin());
    (0..3)
        .map(|k| {
            let kf = k as f64;
            let q = vec![
                0.1 * kf,
                0.0,
                0.098 - 0.0005 * kf,
                1.0,
                0.0,
                0.0,
                0.0,
                0.5,
                0.2,
                0.05 + 0.002 * kf,
                c,
                s,
                0.0,
                0.0,
                -0.55 - 0.01 * kf,
            ];
            let u = vec![
                0.3,
                -0.1,
                -0.2 * kf,
                0.5,
                0.0,
                1.0,
                0.4,
                0.0,
                -0.3,
                0.0,
                0.2,
                0.0,
                -0.7 + 0.3 * kf,
            ];
            let tau = (0..13).map(|i| 0.1 * (i as f64 - 6.0) * kf).collect();
            (q, u, tau)
        })
        .collect()
}

fn contact_case() -> Value {
    let mut states = Vec::new();
    for (k, (q, u, tau)) in contact_states().into_iter().enumerate() {
        let tau = if k == 0 { Vec::new() } else { tau };
        let (model, contact, _) = contact_model(&tau, false);
        let mut ws = Workspace::new(&model);
        let mut udot = vec![0.0; model.nu()];
        model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
        let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
        let reports = contact.contacts(&kin).unwrap();
        let rows = |f: &dyn Fn(&kane::contact::ContactReport) -> Vector3<f64>| {
            hexes(
                &reports
                    .iter()
                    .flat_map(|r| f(r).iter().copied().collect::<Vec<_>>())
                    .collect::<Vec<_>>(),
            )
        };
        let tau_value = if tau.is_empty() {
            Value::Null
        } else {
            hexes(&tau)
        };
        states.push(json!({
            "q": hexes(&q), "u": hexes(&u), "tau": tau_value, "udot": hexes(&udot),
            "point": rows(&|r| r.point), "normal": rows(&|r| r.normal), "force": rows(&|r| r.force()),
            "normal_force": hexes(&reports.iter().map(|r| r.normal_force).collect::<Vec<_>>()),
            "geometry_a": reports.iter().map(|r| r.geometry_a).collect::<Vec<_>>(),
            "geometry_b": reports.iter().map(|r| r.geometry_b).collect::<Vec<_>>(),
        }));
    }
    // A run with rigid impacts: the ball (its centre on the plane z = 0.1,
    // e = 0.7, μ = 0.2) and the arm at its impact limit (e = 0.6), the box
    // landing in compliant contact, rk45 at rtol 1e-9, atol 1e-11.
    let (model, _, limits) = contact_model(&[], true);
    let ball = model.body_id("ball").unwrap();
    let point = UnilateralContact::point_on_plane(
        ball,
        Vector3::zeros(),
        Vector3::new(0.0, 0.0, 1.0),
        0.1,
        ImpactLaw::new(0.7, 0.2).unwrap(),
    )
    .unwrap();
    let mut y0 = vec![0.0; 28];
    y0[2] = 0.6;
    y0[3] = 1.0;
    y0[9] = 1.0;
    y0[10] = 1.0;
    y0[14] = 0.3;
    y0[15] = 0.4;
    y0[18] = 1.5;
    y0[27] = 3.0;
    // The binding's "rk45": SciPy's RK45 step control (no PI term).
    let options = kane::ode::Rk45Options {
        step: kane::ode::StepOptions {
            tol: kane::ode::Tolerances {
                rtol: 1e-9,
                atol: 1e-11.into(),
            },
            ..kane::ode::Rk45Options::default().step
        },
        controller: kane::ode::PiController {
            beta: 0.0,
            ..kane::ode::PiController::default()
        },
        ..kane::ode::Rk45Options::default()
    };
    let mut stepper = kane::ode::Rk45::new(28, options).unwrap();
    let run = simulate_with_impacts(
        &model,
        &[point],
        &limits,
        &mut stepper,
        0.0,
        &y0,
        1.5,
        &ImpactOptions::default(),
    )
    .unwrap();
    let impact_times: Vec<f64> = run.impacts.iter().map(|i| i.t).collect();
    let triggers: Vec<String> = run
        .impacts
        .iter()
        .map(|i| format!("{:?}", i.trigger))
        .collect();
    json!({"states": states,
           "impacts": {"y0": hexes(&y0), "t_end": 1.5, "t": hexes(&run.t),
                       "y_final": hexes(&run.y_final), "impact_times": hexes(&impact_times),
                       "triggers": triggers}})
}

/// The exact derivatives of the floating ANYmal (no joint forces) at state
/// 0, t = 0.2: `Model::inverse_dynamics_derivatives` at du/dt = u / 2 and
/// `Model::udot_derivatives`, matrices in C order (python/tests/test_derivatives.py).
fn derivatives_case(g: [f64; 3]) -> Value {
    let model = urdf_model(
        "tests/data/urdf/anymal_c/anymal.urdf",
        Base::Floating,
        g,
        &[],
    );
    let (q, u, _) = state(&model, 0);
    let a: Vec<f64> = u.iter().map(|x| 0.5 * x).collect();
    let nu = model.nu();
    let c = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> {
        (0..nu * nu).map(|i| m[(i / nu, i % nu)]).collect()
    };
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    model
        .inverse_dynamics_derivatives(&mut ws, &mut d, 0.2, &q, &u, &a)
        .unwrap();
    let id = json!({"udot": hexes(&a), "tau": hexes(d.tau()),
                    "dtau_dq": hexes(&c(d.tau_wrt_q())), "dtau_du": hexes(&c(d.tau_wrt_u())),
                    "dtau_dudot": hexes(&c(d.tau_wrt_udot()))});
    model
        .udot_derivatives(&mut ws, &mut d, 0.2, &q, &u)
        .unwrap();
    let fd = json!({"udot": hexes(d.udot()), "dudot_dq": hexes(&c(d.udot_wrt_q())),
                    "dudot_du": hexes(&c(d.udot_wrt_u())), "dudot_dtau": hexes(&c(d.udot_wrt_tau()))});
    json!({"t": hex(0.2), "q": hexes(&q), "u": hexes(&u),
           "inverse_dynamics_derivatives": id, "udot_derivatives": fd})
}

fn main() {
    let g = [0.0, 0.0, -9.81];
    let robots = [
        (
            "panda_fixed",
            "tests/data/urdf/panda/panda.urdf",
            Base::Fixed,
        ),
        (
            "panda_floating",
            "tests/data/urdf/panda/panda.urdf",
            Base::Floating,
        ),
        ("ur5_fixed", "tests/data/urdf/ur5/ur5.urdf", Base::Fixed),
        (
            "anymal_c_floating",
            "tests/data/urdf/anymal_c/anymal.urdf",
            Base::Floating,
        ),
    ];
    let mut out = serde_json::Map::new();
    for (name, path, base) in robots {
        let build = |tau: &[f64]| urdf_model(path, base, g, tau);
        let base_name = if base == Base::Fixed {
            "fixed"
        } else {
            "floating"
        };
        out.insert(
            name.into(),
            json!({"urdf": path, "base": base_name, "gravity": g,
                   "joint_dynamics": "ignore", "mimic": "independent",
                   "states": cases(&build, 3, |_| 0.0)}),
        );
    }
    out.insert(
        "builder".into(),
        json!({"states": cases(&builder_model, 3, |k| 0.25 + 0.5 * k as f64)}),
    );
    // The space robot at its seed state and two others, at t = 1.3 s etc.
    let sr = |tau: &[f64]| space_robot_model(tau);
    let mut states = cases(&sr, 3, |k| 1.3 + k as f64);
    let seed = Scenario::seed();
    {
        let (q, u) = (seed.initial_q(), seed.initial_u());
        let model = sr(&[]);
        let mut ws = Workspace::new(&model);
        let mut udot = vec![0.0; model.nu()];
        model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
        let m = model.mass_matrix(&mut ws, 0.0, &q).unwrap();
        let nu = model.nu();
        let mm: Vec<f64> = (0..nu * nu).map(|i| m[(i / nu, i % nu)]).collect();
        states.push(
            json!({"t": hex(0.0), "q": hexes(&q), "u": hexes(&u), "tau": Value::Null,
                           "udot": hexes(&udot), "mass_matrix": hexes(&mm)}),
        );
    }
    out.insert("space_robot".into(), json!({"states": states}));
    out.insert("contact".into(), contact_case());
    out.insert("derivatives".into(), derivatives_case(g));
    println!(
        "{}",
        serde_json::to_string_pretty(&Value::Object(out)).unwrap()
    );
}
