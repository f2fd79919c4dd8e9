//! Errors by layer (issue 9.4): each layer's error joins `kane::Error` with
//! `?`, an evaluation error raised inside an integration comes back as
//! `Error::Eval` with its data, an ODE error as `Error::Ode`, and the
//! messages are those of the flat error type they replace.

use kane::constraints::ConstraintError;
use kane::motion::{FnMotion, MotionSample};
use kane::ode::{Integrator, OdeError, PostStep, Rk45, Rk45Options, StepOptions};
use kane::{
    Body, BuildError, Error, EvalError, InertiaDefect, Joint, Model, ModelBuilder, MultibodySystem,
    Parent,
};
use nalgebra::Vector3;

/// A free base with an elbow prescribed to move smoothly before `t = 1` and
/// to return a NaN acceleration after.
fn arm_failing_after_one_second() -> Model {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::sphere("base", 1.0, 0.2).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let motion = FnMotion::new(|t: f64| MotionSample {
        position: 0.1 * t,
        velocity: 0.1,
        acceleration: if t < 1.0 { 0.0 } else { f64::NAN },
    });
    b.add_body(
        Body::slender_rod("arm", 0.3, 0.5, Vector3::x()).unwrap(),
        base,
        Joint::revolute("elbow", Vector3::z()).prescribed(motion),
    )
    .unwrap();
    b.build().unwrap()
}

#[test]
fn each_layer_error_converts_into_error_with_the_question_mark() {
    // Model description.
    let build = || -> Result<Body, Error> { Ok(Body::point_mass("probe", -1.0)?) };
    assert_eq!(
        build().unwrap_err(),
        Error::Build(BuildError::InvalidMass {
            body: "probe".into(),
            mass: -1.0
        })
    );
    let empty = || -> Result<Model, Error> { Ok(ModelBuilder::new().build()?) };
    assert!(matches!(empty(), Err(Error::Build(BuildError::EmptyModel))));
    // Evaluation.
    let model = arm_failing_after_one_second();
    let eval = || -> Result<(), Error> {
        model.qdot(&[0.0; 3], &[0.0; 6], &mut [0.0; 7])?;
        Ok(())
    };
    assert_eq!(
        eval().unwrap_err(),
        Error::Eval(EvalError::StateLength {
            what: "q",
            expected: 7,
            found: 3
        })
    );
    // Constraints.
    let constraint = || -> Result<(), Error> { Err(ConstraintError::Mismatch)? };
    assert_eq!(
        constraint().unwrap_err(),
        Error::Constraint(ConstraintError::Mismatch)
    );
    // URDF (the layer exists with the default feature `urdf`).
    #[cfg(feature = "urdf")]
    {
        let urdf = || -> Result<(), Error> {
            kane::urdf::load_str("<robot name=\"r\"></robot>", &Default::default())?;
            Ok(())
        };
        assert!(
            matches!(urdf(), Err(Error::Urdf(kane::urdf::UrdfError::NoLinks))),
            "{:?}",
            urdf()
        );
    }
    // ODE.
    let ode = || -> Result<Rk45, Error> {
        Ok(Rk45::new(
            1,
            Rk45Options {
                step: StepOptions {
                    h_max: -1.0,
                    ..Default::default()
                },
                ..Default::default()
            },
        )?)
    };
    assert!(matches!(
        ode(),
        Err(Error::Ode(OdeError::InvalidStepSize { name: "h_max", .. }))
    ));
}

#[test]
fn an_evaluation_error_inside_an_integration_comes_back_as_error_eval() {
    let model = arm_failing_after_one_second();
    let mut system = MultibodySystem::new(&model);
    let mut y0 = model.neutral_q();
    y0.extend([0.1; 6]);
    let dim = y0.len();
    let run = |system: &mut MultibodySystem<'_>| {
        Integrator::new().run(
            system,
            &mut Rk45::new(dim, Rk45Options::default()).unwrap(),
            0.0,
            &y0,
            2.0,
        )
    };
    let err = run(&mut system).unwrap_err();
    // In the ODE layer the payload is the evaluation error itself ...
    let OdeError::System(inner) = &err else {
        panic!("{err:?}");
    };
    let Some(EvalError::NonFiniteInput { source_name, t }) = inner.downcast_ref::<EvalError>()
    else {
        panic!("{inner:?}");
    };
    assert!(source_name.contains("elbow"), "{source_name}");
    assert!(*t >= 1.0 && *t <= 2.0, "{t}");
    let (name, time) = (source_name.clone(), *t);
    // ... and converted back (with `From` or with `?`) it is `Error::Eval`
    // with its data, not `Error::Ode`.
    let expected = Error::Eval(EvalError::NonFiniteInput {
        source_name: name,
        t: time,
    });
    assert_eq!(Error::from(err.clone()), expected);
    let mut via_question_mark = || -> Result<(), Error> {
        run(&mut system)?;
        Ok(())
    };
    assert_eq!(via_question_mark().unwrap_err(), expected);
    // An `Error` compares equal to the layer error it carries.
    let payload = inner.downcast_ref::<EvalError>().unwrap().clone();
    assert_eq!(Error::from(err), payload);
}

#[test]
fn errors_of_a_hook_travel_through_the_ode_layer_as_themselves() {
    let mut decay = kane::ode::FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0]);
    let mut run = |error: Error| {
        let mut error = Some(error);
        let err = Integrator::new()
            .post_step(move |_t, _y| match error.take() {
                Some(e) => Err(e.into()),
                None => Ok(PostStep::Continue),
            })
            .run(
                &mut decay,
                &mut Rk45::new(1, Rk45Options::default()).unwrap(),
                0.0,
                &[1.0],
                1.0,
            )
            .unwrap_err();
        Error::from(err)
    };
    for error in [
        Error::Build(BuildError::EmptyModel),
        Error::Eval(EvalError::UnknownSpeed { index: 4, nu: 2 }),
        Error::Constraint(ConstraintError::Mismatch),
        Error::Ode(OdeError::InvalidStepSize {
            name: "h_init",
            value: -1.0,
        }),
    ] {
        assert_eq!(run(error.clone()), error);
    }
}

#[test]
fn an_ode_layer_error_of_a_multibody_run_is_error_ode() {
    let model = arm_failing_after_one_second();
    let mut system = MultibodySystem::new(&model);
    let y0 = vec![f64::NAN; model.nq() + model.nu()];
    let mut run = || -> Result<(), Error> {
        Integrator::new().run(
            &mut system,
            &mut Rk45::new(y0.len(), Rk45Options::default())?,
            0.0,
            &y0,
            1.0,
        )?;
        Ok(())
    };
    assert!(matches!(
        run(),
        Err(Error::Ode(OdeError::NonFiniteState {
            what: "y0",
            index: 0,
            ..
        }))
    ));
}

#[test]
fn messages_are_those_of_the_flat_error_type() {
    // The literal messages of the single `kane::Error` before the split.
    let cases: Vec<(Error, &str)> = vec![
        (
            BuildError::InvalidMass {
                body: "probe".into(),
                mass: -1.0,
            }
            .into(),
            "body `probe`: mass must be finite and positive, got -1",
        ),
        (
            BuildError::InvalidInertia {
                body: "cad".into(),
                defect: InertiaDefect::NotSymmetric,
            }
            .into(),
            "body `cad`: invalid inertia tensor: it is not symmetric",
        ),
        (
            BuildError::DuplicateName {
                name: "hinge".into(),
            }
            .into(),
            "name `hinge` is used twice (body names and joint names must each be unique)",
        ),
        (BuildError::EmptyModel.into(), "the model has no bodies"),
        (
            BuildError::ForeignBody {
                index: 2,
                id_model: 7,
                model: 9,
            }
            .into(),
            "body id 2 belongs to model #7, not to this model (#9); look bodies up by name to carry them across models",
        ),
        (
            EvalError::ForeignBody {
                index: 2,
                id_model: 7,
                model: 9,
            }
            .into(),
            "body id 2 belongs to model #7, not to this model (#9); look bodies up by name to carry them across models",
        ),
        (
            EvalError::StateLength {
                what: "q",
                expected: 7,
                found: 3,
            }
            .into(),
            "`q` has length 3, expected 7",
        ),
        (
            EvalError::DegenerateQuaternion {
                joint: "float".into(),
                index: 3,
                norm: 0.0,
            }
            .into(),
            "joint `float`: quaternion q[3..7] has norm 0, cannot be normalized",
        ),
        (
            EvalError::MassMatrixNotPositiveDefinite {
                index: 6,
                speed: "spin/angle_rate".into(),
                body: "wheel".into(),
                joint: "spin".into(),
                pivot: -0.5,
            }
            .into(),
            "mass matrix is not positive definite at speed u[6] (`spin/angle_rate`, of body `wheel` on joint `spin`): pivot -0.5",
        ),
        (
            EvalError::InvalidParameter {
                context: "Linearizer".into(),
                name: "step",
                value: 2.0,
                reason: "the step must lie in (0, 1)",
            }
            .into(),
            "Linearizer: parameter `step` = 2 is invalid: the step must lie in (0, 1)",
        ),
    ];
    for (error, text) in cases {
        assert_eq!(error.to_string(), text, "{error:?}");
        // The layer error prints the same as the join.
        let layer = match &error {
            Error::Build(e) => e.to_string(),
            Error::Eval(e) => e.to_string(),
            other => panic!("{other:?}"),
        };
        assert_eq!(layer, text);
    }
}
