//! Joint limits (`kane::contact::limits`): a pendulum dropped onto its
//! limit, enforced as a rigid impact (rebound by exactly e) or as a
//! one-sided spring-damper (settles at the static deflection of its closed
//! form, never pulls); URDF `<limit>`s; typed errors.

use std::f64::consts::FRAC_PI_2;

#[cfg(feature = "urdf")]
use kane::contact::JointLimitSpring;
use kane::contact::{
    ImpactError, ImpactOptions, JointLimit, LimitEnforcement, SiteRef, install_joint_limits,
    simulate_with_impacts,
};
use kane::ode::{Integrator, Output, Rk45, Rk45Options, Tolerances};
#[cfg(feature = "urdf")]
use kane::urdf::{self, UrdfOptions};
use kane::{
    Body, BodyId, Error, Joint, ModelBuilder, MultibodySystem, Parent, UniformGravity, Workspace,
};
use nalgebra::Vector3;

const G: f64 = 9.81;
const MASS: f64 = 1.5;
const ARM: f64 = 0.8;

/// A point mass MASS at ARM along body x on a revolute joint about y:
/// θ > 0 turns the arm from horizontal (θ = 0) down towards −z, the
/// gravity torque is M g l cos θ, the inertia M l².
fn pendulum(limits: &[JointLimit]) -> (kane::Model, BodyId, Vec<JointLimit>) {
    let mut b = ModelBuilder::new();
    let bob = Body::point_mass("bob", MASS)
        .unwrap()
        .with_center_of_mass(Vector3::new(ARM, 0.0, 0.0))
        .unwrap();
    let id = b
        .add_body(bob, Parent::Ground, Joint::revolute("hinge", Vector3::y()))
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let limits: Vec<JointLimit> = limits
        .iter()
        .map(|l| JointLimit::new(id, "hinge", l.lower(), l.upper(), l.enforcement()).unwrap())
        .collect();
    let impacts = install_joint_limits(&mut b, &limits);
    (b.build().unwrap(), id, impacts)
}

fn probe(lower: f64, upper: f64, enforcement: LimitEnforcement) -> JointLimit {
    // A placeholder id, rebound to the pendulum's body by `pendulum`.
    let mut b = ModelBuilder::new();
    let id = b
        .add_body(
            Body::point_mass("x", 1.0).unwrap(),
            Parent::Ground,
            Joint::revolute("x", Vector3::y()),
        )
        .unwrap();
    JointLimit::new(id, "hinge", lower, upper, enforcement).unwrap()
}

fn stepper(rtol: f64) -> Rk45 {
    Rk45::new(
        2,
        Rk45Options::with_tol(Tolerances {
            rtol,
            atol: (rtol * 1e-2).into(),
        }),
    )
    .unwrap()
}

/// Released at rest from θ = 0 onto the limit θ = π/2 (hanging): energy
/// gives the impact speed ω₁ = √(2 g / l) (M g l sin θ = ½ M l² ω²); the
/// impact reverses it exactly by e; flights conserve energy, so the next
/// impact comes at e ω₁.
#[test]
fn pendulum_rebounds_from_its_impact_limit_by_exactly_e() {
    let e = 0.5;
    let (model, _, impacts) = pendulum(&[probe(
        -1.0,
        FRAC_PI_2,
        LimitEnforcement::Impact { restitution: e },
    )]);
    let run = simulate_with_impacts(
        &model,
        &[],
        &impacts,
        &mut stepper(1e-12),
        0.0,
        &[0.0, 0.0],
        5.0,
        &ImpactOptions::default(),
    )
    .unwrap();
    assert!(run.impacts.len() >= 3);
    let w1 = (2.0 * G / ARM).sqrt();
    let (mut ratio_err, mut speed_err) = (0.0f64, 0.0f64);
    for (k, imp) in run.impacts.iter().take(3).enumerate() {
        assert_eq!(imp.trigger, SiteRef::UpperLimit(0));
        let s = &imp.report.sites[0];
        ratio_err = ratio_err.max((s.normal_velocity_after / -s.normal_velocity_before - e).abs());
        let expected = e.powi(k as i32) * w1;
        speed_err = speed_err.max((-s.normal_velocity_before - expected).abs() / expected);
        // Generalized impulse M l² (1 + e) ω⁻ (N m s).
        let impulse = MASS * ARM * ARM * (1.0 + e) * -s.normal_velocity_before;
        assert!((s.normal_impulse - impulse).abs() <= 1e-14 * impulse);
    }
    println!("impact limit: |ω⁺/ω⁻ − e| ≤ {ratio_err:e}, impact speeds rel err ≤ {speed_err:e}");
    assert!(ratio_err < 1e-15);
    assert!(speed_err < 1e-9);
}

/// θ* with k θ* = M g l cos θ* (the static balance of the limit's spring
/// against gravity at the upper limit θ = 0), by Newton's method; the
/// small-angle value is M g l / k.
fn static_deflection(k: f64) -> f64 {
    let mgl = MASS * G * ARM;
    let mut x = mgl / k;
    for _ in 0..50 {
        let f = k * x - mgl * x.cos();
        let df = k + mgl * x.sin();
        x -= f / df;
    }
    x
}

/// Dropped from θ = −0.3 onto a spring-damper limit at θ = 0, the pendulum
/// settles at the static deflection of the closed form.
#[test]
fn pendulum_settles_on_its_spring_damper_limit_at_the_static_deflection() {
    let (k, c) = (500.0, 5.0);
    let (model, _, impacts) = pendulum(&[probe(
        -FRAC_PI_2,
        0.0,
        LimitEnforcement::SpringDamper {
            stiffness: k,
            damping: c,
        },
    )]);
    assert!(impacts.is_empty());
    let mut sys = MultibodySystem::new(&model);
    let sol = Integrator::new()
        .output(Output::Final)
        .run(&mut sys, &mut stepper(1e-11), 0.0, &[-0.3, 0.0], 30.0)
        .unwrap();
    let theta = sol.y_final[0];
    let expected = static_deflection(k);
    let err = (theta - expected).abs();
    println!(
        "spring-damper limit: θ = {theta}, closed form {expected} (err {err:e}; small-angle M g l / k = {}), ω = {:e}",
        MASS * G * ARM / k,
        sol.y_final[1]
    );
    assert!(err < 1e-9, "{err:e}");
    assert!(sol.y_final[1].abs() < 1e-9);
}

/// The spring-damper's law at one state: beyond the upper limit by δ with
/// rate ẋ, τ = −max(0, k δ + c ẋ); leaving fast (k δ + c ẋ < 0) it exerts
/// nothing (no sticking pull), so du/dt is gravity's alone.
#[test]
fn spring_damper_limit_pushes_but_never_pulls() {
    let (k, c) = (200.0, 30.0);
    let (model, _, _) = pendulum(&[probe(
        -1.0,
        0.0,
        LimitEnforcement::SpringDamper {
            stiffness: k,
            damping: c,
        },
    )]);
    let mut ws = Workspace::new(&model);
    let inertia = MASS * ARM * ARM;
    let delta: f64 = 0.02;
    for rate in [1.0, 0.0, -0.05, -1.0] {
        let mut udot = [0.0];
        model
            .udot(&mut ws, 0.0, &[delta], &[rate], &mut udot)
            .unwrap();
        let tau = -(k * delta + c * rate).max(0.0);
        let expected = (MASS * G * ARM * delta.cos() + tau) / inertia;
        assert!(
            (udot[0] - expected).abs() < 1e-13,
            "rate {rate}: {} vs {expected}",
            udot[0]
        );
    }
    // Inside the limits: no force.
    let mut udot = [0.0];
    model
        .udot(&mut ws, 0.0, &[-0.5], &[3.0], &mut udot)
        .unwrap();
    assert!((udot[0] - G * 0.5f64.cos() / ARM).abs() < 1e-13);
}

#[cfg(feature = "urdf")]
const URDF: &str = r#"<robot name="arm">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.8 0 0"/><mass value="1.5"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="slider"><inertial><mass value="0.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tip"><inertial><mass value="0.2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-0.5" upper="0.25" effort="10" velocity="2"/></joint>
  <joint name="rail" type="prismatic"><parent link="upper"/><child link="slider"/>
    <axis xyz="1 0 0"/><limit effort="10" velocity="2"/></joint>
  <joint name="wrist" type="continuous"><parent link="slider"/><child link="tip"/>
    <axis xyz="0 0 1"/></joint>
</robot>"#;

/// URDF limits are off by default; enforced on request: the revolute
/// `shoulder` (lower −0.5, upper 0.25) is listed, the prismatic `rail`
/// without bounds (0, 0) and the continuous `wrist` are not.
#[cfg(feature = "urdf")]
#[test]
fn urdf_limits_are_read_and_enforced_on_request() {
    let robot = urdf::load_str(URDF, &UrdfOptions::fixed_base()).unwrap();
    assert!(robot.joint_limits().unwrap().is_empty());
    assert!(robot.clone().build().unwrap().force_elements().is_empty());

    let mut spring = robot.clone();
    let (k, c) = (300.0, 2.0);
    spring
        .enforce_joint_limits(LimitEnforcement::SpringDamper {
            stiffness: k,
            damping: c,
        })
        .unwrap();
    let limits = spring.joint_limits().unwrap();
    assert_eq!(limits.len(), 1);
    assert_eq!(
        (limits[0].name(), limits[0].lower(), limits[0].upper()),
        ("shoulder", -0.5, 0.25)
    );
    let model = spring.build().unwrap();
    assert_eq!(model.force_elements().len(), 1);
    // The same model with the spring added by hand gives the same du/dt
    // beyond the limit.
    let plain = urdf::load_str(URDF, &UrdfOptions::fixed_base()).unwrap();
    let shoulder = plain.joint_body("shoulder").unwrap();
    let mut b = plain.into_builder().unwrap();
    let manual = JointLimit::new(
        shoulder,
        "shoulder",
        -0.5,
        0.25,
        LimitEnforcement::SpringDamper {
            stiffness: k,
            damping: c,
        },
    )
    .unwrap();
    b.add_force(JointLimitSpring::from_limit(&manual).unwrap());
    let reference = b.build().unwrap();
    let (q, u) = ([0.3, 0.1, 0.2], [0.4, -0.2, 1.0]);
    let (mut a, mut r) = ([0.0; 3], [0.0; 3]);
    model
        .udot(&mut Workspace::new(&model), 0.0, &q, &u, &mut a)
        .unwrap();
    reference
        .udot(&mut Workspace::new(&reference), 0.0, &q, &u, &mut r)
        .unwrap();
    assert_eq!(a, r);
    let mut free = [0.0; 3];
    let bare = robot.build().unwrap();
    bare.udot(&mut Workspace::new(&bare), 0.0, &q, &u, &mut free)
        .unwrap();
    assert_ne!(a, free);

    let mut impact = urdf::load_str(URDF, &UrdfOptions::fixed_base()).unwrap();
    impact
        .enforce_joint_limits(LimitEnforcement::Impact { restitution: 0.3 })
        .unwrap();
    assert_eq!(impact.joint_limits().unwrap().len(), 1);
    assert!(impact.build().unwrap().force_elements().is_empty());

    let mut bad = urdf::load_str(URDF, &UrdfOptions::fixed_base()).unwrap();
    assert!(matches!(
        bad.enforce_joint_limits(LimitEnforcement::Impact { restitution: 2.0 }),
        Err(Error::Impact(ImpactError::InvalidParameter { .. }))
    ));
    let swapped = URDF.replace(
        r#"lower="-0.5" upper="0.25""#,
        r#"lower="0.5" upper="0.25""#,
    );
    let mut swapped = urdf::load_str(&swapped, &UrdfOptions::fixed_base()).unwrap();
    swapped
        .enforce_joint_limits(LimitEnforcement::Impact { restitution: 0.3 })
        .unwrap();
    assert!(matches!(
        swapped.joint_limits(),
        Err(Error::Impact(ImpactError::InvalidLimit { .. }))
    ));
}

#[test]
fn bad_limits_are_typed_errors() {
    let ok = LimitEnforcement::Impact { restitution: 0.5 };
    let id = probe(0.0, 1.0, ok).joint();
    for (lo, hi) in [
        (1.0, 1.0),
        (2.0, 1.0),
        (f64::NAN, 1.0),
        (0.0, f64::NAN),
        (f64::INFINITY, f64::INFINITY),
    ] {
        assert!(matches!(
            JointLimit::new(id, "j", lo, hi, ok),
            Err(ImpactError::InvalidLimit { .. })
        ));
    }
    for bad in [
        LimitEnforcement::Impact { restitution: -0.1 },
        LimitEnforcement::Impact {
            restitution: f64::NAN,
        },
        LimitEnforcement::SpringDamper {
            stiffness: 0.0,
            damping: 1.0,
        },
        LimitEnforcement::SpringDamper {
            stiffness: f64::INFINITY,
            damping: 1.0,
        },
        LimitEnforcement::SpringDamper {
            stiffness: 1.0,
            damping: -1.0,
        },
        LimitEnforcement::SpringDamper {
            stiffness: 1.0,
            damping: f64::NAN,
        },
    ] {
        assert!(matches!(
            JointLimit::new(id, "j", 0.0, 1.0, bad),
            Err(ImpactError::InvalidParameter { .. })
        ));
    }
    // One-sided limits are fine.
    JointLimit::new(id, "j", f64::NEG_INFINITY, 1.0, ok).unwrap();

    // In the run: a spring-damper limit, a spherical joint, a prescribed joint.
    let mut b = ModelBuilder::new();
    let ball = b
        .add_body(
            Body::sphere("s", 1.0, 0.1).unwrap(),
            Parent::Ground,
            Joint::spherical("ball"),
        )
        .unwrap();
    let driven = b
        .add_body(
            Body::point_mass("p", 1.0)
                .unwrap()
                .with_center_of_mass(Vector3::x())
                .unwrap(),
            Parent::Body(ball),
            Joint::revolute("driven", Vector3::z())
                .prescribed(kane::motion::Sinusoid::new(1.0, 1.0)),
        )
        .unwrap();
    let model = b.build().unwrap();
    let y0 = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let run = |limit: JointLimit| {
        simulate_with_impacts(
            &model,
            &[],
            &[limit],
            &mut Rk45::new(7, Rk45Options::default()).unwrap(),
            0.0,
            &y0,
            1.0,
            &ImpactOptions::default(),
        )
    };
    let spring = LimitEnforcement::SpringDamper {
        stiffness: 1.0,
        damping: 0.0,
    };
    assert!(matches!(
        run(JointLimit::new(ball, "ball", 0.0, 1.0, spring).unwrap()),
        Err(Error::Impact(ImpactError::SpringLimitInRun { .. }))
    ));
    assert!(matches!(
        run(JointLimit::new(ball, "ball", 0.0, 1.0, ok).unwrap()),
        Err(Error::Impact(ImpactError::NotOneDof { .. }))
    ));
    assert!(matches!(
        run(JointLimit::new(driven, "driven", 0.0, 1.0, ok).unwrap()),
        Err(Error::Impact(ImpactError::PrescribedJoint { .. }))
    ));
    // A spring-damper limit on a spherical joint is refused at evaluation.
    let mut b = ModelBuilder::new();
    let ball = b
        .add_body(
            Body::sphere("s", 1.0, 0.1).unwrap(),
            Parent::Ground,
            Joint::spherical("ball"),
        )
        .unwrap();
    install_joint_limits(
        &mut b,
        &[JointLimit::new(ball, "ball", 0.0, 1.0, spring).unwrap()],
    );
    let model = b.build().unwrap();
    let mut udot = [0.0; 3];
    assert!(matches!(
        model.udot(
            &mut Workspace::new(&model),
            0.0,
            &y0[..4],
            &[0.0; 3],
            &mut udot
        ),
        Err(kane::EvalError::InvalidParameter { .. })
    ));
}
