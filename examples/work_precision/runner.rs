//! The problems, the methods and one measured run of the work-precision
//! comparison. Self-contained (kane and serde_json only), so that
//! `tests/work_precision.rs` includes it too and checks the claims of
//! `docs/work_precision.md` with the same code.

use std::time::Instant;

use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::ode::{
    Dop853, Dop853Options, FnSystem, Integrator, JacobianRefresh, NewtonConvergence, OdeError,
    OdeSystem, Output, PiController, PostStep, Radau5, Radau5Options, Rk45, Rk45Options,
    StepOptions, Stepper, Tolerances,
};
use kane::system::MultibodySystem;
use kane::{
    Body, JacobianMethod, Joint, Model, ModelBuilder, Parent, SpringDamper, UniformGravity,
};
use nalgebra::{Isometry3, Matrix3, Quaternion, UnitQuaternion, Vector3};

/// The reference final states (scripts/work_precision_reference.py: SciPy on
/// an independent formulation, the test set's published values; not kane).
pub const REFERENCE_JSON: &str = include_str!("../../tests/data/work_precision_reference.json");

/// The stiff chain's reference (scripts/stiff_chain_reference.py: Pinocchio's
/// `aba` integrated by SciPy's Radau with Pinocchio's exact Jacobian,
/// cross-checked by SciPy's DOP853; not kane).
pub const STIFF_CHAIN_JSON: &str = include_str!("../../tests/data/stiff_chain_reference.json");

/// The relative tolerances of the full comparison: 1e-4, 1e-5, ..., 1e-12.
pub const RTOLS: [f64; 9] = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];

/// The tolerances of `--quick` (CI).
pub const QUICK_RTOLS: [f64; 3] = [1e-4, 1e-8, 1e-12];

/// Accepted steps allowed per run (as `SpaceRobot::simulate`); an explicit
/// method that needs more on the stiff problem is recorded as failed.
pub const MAX_STEPS: usize = 10_000_000;

/// The methods compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Dormand–Prince 5(4) with SciPy's `RK45` step control, configured as
    /// `SpaceRobot::simulate` does (I controller: PI with β = 0).
    Rk45,
    /// Dormand–Prince 8(5,3), `Dop853Options::scipy`.
    Dop853,
    /// Radau IIA order 5, finite-difference Jacobian (the default of
    /// `OdeSystem::jacobian`).
    Radau5,
    /// Radau IIA order 5 with the exact Jacobian of a multibody system
    /// (`MultibodySystem::with_jacobian(JacobianMethod::Exact)`: the
    /// analytical derivatives of du/dt); multibody problems only.
    Radau5Exact,
}

impl Method {
    /// All of them, in the order of the table.
    pub const ALL: [Method; 4] = [
        Method::Rk45,
        Method::Dop853,
        Method::Radau5,
        Method::Radau5Exact,
    ];

    /// The name in the table and the plot.
    pub fn name(self) -> &'static str {
        match self {
            Method::Rk45 => "Rk45",
            Method::Dop853 => "DOP853",
            Method::Radau5 => "Radau5",
            Method::Radau5Exact => "Radau5 exact J",
        }
    }

    /// The stepper for `dim` components at these tolerances; Radau5 with
    /// the Newton test `newton`.
    pub fn stepper(
        self,
        dim: usize,
        tol: Tolerances,
        newton: NewtonConvergence,
    ) -> Result<Box<dyn Stepper>, OdeError> {
        Ok(match self {
            Method::Rk45 => Box::new(Rk45::new(
                dim,
                Rk45Options {
                    step: StepOptions {
                        tol,
                        ..Rk45Options::default().step
                    },
                    controller: PiController {
                        beta: 0.0,
                        ..PiController::default()
                    },
                    ..Rk45Options::default()
                },
            )?),
            Method::Dop853 => Box::new(Dop853::new(dim, Dop853Options::scipy(tol))?),
            Method::Radau5 | Method::Radau5Exact => {
                let options = Radau5Options::with_tol(tol).with_newton_convergence(newton);
                // The exact Jacobian costs about 3 evaluations of f, the
                // third Newton iteration it saves 3 and the solves: renewed
                // after every step that needed one (JacobianRefresh's docs).
                Box::new(Radau5::new(
                    dim,
                    if self == Method::Radau5Exact {
                        options.with_jacobian_refresh(JacobianRefresh::WhenSlow { rate: 0.0 })
                    } else {
                        options
                    },
                )?)
            }
        })
    }
}

/// Which problem, with what it needs to run.
pub enum Kind {
    /// kane's space robot (seed scenario), quaternion renormalized after
    /// every step as `SpaceRobot::simulate` does.
    SpaceRobot(Box<SpaceRobot>),
    /// The Arenstorf orbit, restricted three-body problem.
    Arenstorf {
        /// Mass ratio.
        mu: f64,
    },
    /// Van der Pol, y'' = μ (1 − y²) y' − y.
    VanDerPol {
        /// Stiffness parameter.
        mu: f64,
    },
    /// A pendulum chain whose joints below the first carry stiff, heavily
    /// damped springs ([`stiff_chain`]).
    StiffChain(Box<Model>),
}

impl Kind {
    /// Whether the problem is a kane multibody model (so `Radau5Exact`,
    /// which needs its exact derivatives, applies).
    pub fn is_multibody(&self) -> bool {
        matches!(self, Kind::SpaceRobot(_) | Kind::StiffChain(_))
    }
}

/// The stiff chain of scripts/stiff_chain_reference.py: `links` rods of
/// 1 kg, homogeneous boxes of 0.5 × 0.05 × 0.05 m hanging from their joints
/// (mass centre 0.25 m along x), revolute about z, joint k at x = 0.5 m of
/// rod k − 1; joint 0 a free hinge, every other joint a spring of
/// `stiffness` with a damper of `damping` relaxed at 0; gravity −9.81 m/s²
/// along y.
pub fn stiff_chain(
    links: usize,
    stiffness: f64,
    damping: f64,
    gravity: Vector3<f64>,
) -> Result<Model, String> {
    let (m, (x, y, z)) = (1.0, (0.5, 0.05, 0.05));
    let inertia =
        Matrix3::from_diagonal(&Vector3::new(y * y + z * z, x * x + z * z, x * x + y * y))
            * (m / 12.0);
    let mut b = ModelBuilder::new();
    let mut parent = Parent::Ground;
    for k in 0..links {
        let rod = Body::new(format!("rod{k}"), m, Vector3::new(0.25, 0.0, 0.0), inertia)
            .map_err(|e| e.to_string())?;
        let offset = if k == 0 { 0.0 } else { 0.5 };
        let joint = Joint::revolute(format!("j{k}"), Vector3::z())
            .with_parent_placement(Isometry3::translation(offset, 0.0, 0.0));
        let id = b.add_body(rod, parent, joint).map_err(|e| e.to_string())?;
        if k > 0 {
            b.add_force(SpringDamper {
                joint: id,
                stiffness,
                damping,
                rest: 0.0,
            });
        }
        parent = Parent::Body(id);
    }
    b.add_force(UniformGravity {
        acceleration: gravity,
    });
    b.build().map_err(|e| e.to_string())
}

/// One test problem: its equations, initial state, span, reference final
/// state and error measure.
pub struct Problem {
    /// Short name (table, CSV).
    pub name: &'static str,
    /// Title of its plot panel.
    pub title: &'static str,
    /// What the error column means.
    pub error_measure: &'static str,
    /// atol = rtol · `atol_scale` (every component).
    pub atol_scale: f64,
    /// The system.
    pub kind: Kind,
    /// Initial state at t = 0.
    pub y0: Vec<f64>,
    /// End time.
    pub t_end: f64,
    /// The reference state at `t_end`.
    pub reference: Vec<f64>,
}

fn field<'v>(v: &'v serde_json::Value, path: &[&str]) -> Result<&'v serde_json::Value, String> {
    path.iter().try_fold(v, |v, k| {
        v.get(k)
            .ok_or_else(|| format!("reference data: no '{}'", path.join(".")))
    })
}

fn numbers(v: &serde_json::Value, path: &[&str]) -> Result<Vec<f64>, String> {
    field(v, path)?
        .as_array()
        .and_then(|a| a.iter().map(|x| x.as_f64()).collect::<Option<Vec<f64>>>())
        .ok_or_else(|| {
            format!(
                "reference data: '{}' is not a list of numbers",
                path.join(".")
            )
        })
}

fn number(v: &serde_json::Value, path: &[&str]) -> Result<f64, String> {
    field(v, path)?
        .as_f64()
        .ok_or_else(|| format!("reference data: '{}' is not a number", path.join(".")))
}

/// The space robot reference's SciPy run: its tolerance (rtol = atol) and
/// its evaluations; and SciPy's evaluations at rtol = atol = 1e-13.
pub fn space_robot_reference_run() -> Result<(f64, usize, usize), String> {
    let data: serde_json::Value =
        serde_json::from_str(REFERENCE_JSON).map_err(|e| format!("reference data: {e}"))?;
    let count = |key: &str| {
        field(&data, &["space_robot", key])?
            .as_u64()
            .map(|n| n as usize)
            .ok_or_else(|| format!("reference data: 'space_robot.{key}' is not a count"))
    };
    Ok((
        number(&data, &["space_robot", "rtol"])?,
        count("nfev")?,
        count("nfev_at_1e-13")?,
    ))
}

/// The problems of the comparison, with their references.
pub fn problems() -> Result<Vec<Problem>, String> {
    let data: serde_json::Value =
        serde_json::from_str(REFERENCE_JSON).map_err(|e| format!("reference data: {e}"))?;
    let chain: serde_json::Value =
        serde_json::from_str(STIFF_CHAIN_JSON).map_err(|e| format!("reference data: {e}"))?;
    let g = numbers(&chain, &["gravity"])?;
    if g.len() != 3 {
        return Err("reference data: 'gravity' is not a 3-vector".to_string());
    }
    let chain_model = stiff_chain(
        number(&chain, &["links"])? as usize,
        number(&chain, &["stiffness"])?,
        number(&chain, &["damping"])?,
        Vector3::new(g[0], g[1], g[2]),
    )?;
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).map_err(|e| e.to_string())?;
    let scenario = Scenario::seed();
    let y0 = scenario.initial_state();
    // The script integrates from the same initial state (SPACE_ROBOT.md's).
    let y0_ref = numbers(&data, &["space_robot", "y0"])?;
    let worst = y0
        .iter()
        .zip(&y0_ref)
        .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
        .fold(0.0, f64::max);
    if y0_ref.len() != y0.len() || worst > 1e-14 {
        return Err(format!(
            "reference data: the space robot's initial state differs from Scenario::seed() ({worst:e})"
        ));
    }
    Ok(vec![
        Problem {
            name: "space_robot",
            title: "Space robot, seed scenario, 0-300 s",
            error_measure: "rotation angle between the final attitude and the reference's, rad",
            atol_scale: 1.0,
            kind: Kind::SpaceRobot(Box::new(robot)),
            y0,
            t_end: number(&data, &["space_robot", "t_end"])?,
            reference: numbers(&data, &["space_robot", "y_final"])?,
        },
        Problem {
            name: "arenstorf",
            title: "Arenstorf orbit, one period",
            error_measure: "Euclidean norm of y(T) - y0",
            atol_scale: 1.0,
            kind: Kind::Arenstorf {
                mu: number(&data, &["arenstorf", "mu"])?,
            },
            y0: numbers(&data, &["arenstorf", "y0"])?,
            t_end: number(&data, &["arenstorf", "t_end"])?,
            reference: numbers(&data, &["arenstorf", "y_final"])?,
        },
        Problem {
            name: "van_der_pol",
            title: "Van der Pol, mu = 1000, 0-2000",
            error_measure: "test set's mixed error max_i |y_i - ref_i| / (1 + |ref_i|)",
            atol_scale: 1.0,
            kind: Kind::VanDerPol {
                mu: number(&data, &["van_der_pol", "mu"])?,
            },
            y0: numbers(&data, &["van_der_pol", "y0"])?,
            t_end: number(&data, &["van_der_pol", "t_end"])?,
            reference: numbers(&data, &["van_der_pol", "y_final"])?,
        },
        Problem {
            name: "stiff_chain",
            title: "Stiff chain, 8 links, 0-5 s",
            error_measure: "mixed error max_i |y_i - ref_i| / (1 + |ref_i|)",
            atol_scale: 1.0,
            kind: Kind::StiffChain(Box::new(chain_model)),
            y0: numbers(&chain, &["y0"])?,
            t_end: number(&chain, &["t_end"])?,
            reference: numbers(&chain, &["y_final"])?,
        },
    ])
}

/// Counts every evaluation of f, including those of the finite-difference
/// Jacobian: `jacobian` is not overridden, so the default forms it from
/// this wrapper's own `rhs`. (`Stats::rhs_evaluations` leaves those out.)
struct Counting<S> {
    inner: S,
    evaluations: usize,
}

impl<S: OdeSystem> OdeSystem for Counting<S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        self.evaluations += 1;
        self.inner.rhs(t, y, dydt)
    }
}

/// As [`Counting`], with the inner system's own (exact) Jacobian: no
/// evaluation of f is made inside it.
struct CountingExact<S> {
    inner: S,
    evaluations: usize,
}

impl<S: OdeSystem> OdeSystem for CountingExact<S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        self.evaluations += 1;
        self.inner.rhs(t, y, dydt)
    }
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &[f64],
        jac: &mut [f64],
        work: &mut [f64],
    ) -> Result<(), OdeError> {
        self.inner.jacobian(t, y, f, jac, work)
    }
}

/// The measured work and error of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Problem name.
    pub problem: &'static str,
    /// Method.
    pub method: Method,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// `None` if the run completed, else why it did not.
    pub failure: Option<String>,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// `Stats::rhs_evaluations` (the steps' own evaluations).
    pub rhs_evaluations: usize,
    /// Evaluations inside finite-difference Jacobians (n to 2n per Jacobian:
    /// one more for each column refined).
    pub jacobian_rhs_evaluations: usize,
    /// Every evaluation of f: the two above together.
    pub total_evaluations: usize,
    /// Jacobian evaluations.
    pub jacobians: usize,
    /// LU decompositions (Radau5 counts two per new iteration matrix).
    pub lu_decompositions: usize,
    /// Wall time, s (informative only: a shared machine).
    pub wall_s: f64,
    /// The problem's error measure at `t_end` (NaN after a failure).
    pub error: f64,
}

/// The problem's error measure of the final state `y`.
pub fn error(problem: &Problem, y: &[f64]) -> f64 {
    let r = &problem.reference;
    match problem.kind {
        Kind::SpaceRobot(_) => {
            let q = |v: &[f64]| {
                UnitQuaternion::from_quaternion(Quaternion::new(v[3], v[4], v[5], v[6]))
            };
            kane::attitude::rotation_angle_between(&q(y), &q(r))
        }
        Kind::Arenstorf { .. } => y
            .iter()
            .zip(r)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt(),
        Kind::VanDerPol { .. } | Kind::StiffChain(_) => y
            .iter()
            .zip(r)
            .map(|(a, b)| (a - b).abs() / (1.0 + b.abs()))
            .fold(0.0, f64::max),
    }
}

/// Integrates `problem` with `method` at `rtol` (atol = rtol · scale) to its
/// end time and measures the work and the error there. A failed run (too
/// many steps, a Newton failure, ...) is a record with `failure` set.
pub fn run(problem: &Problem, method: Method, rtol: f64) -> Record {
    run_from(problem, method, rtol, &problem.y0)
}

/// As [`run`], from the initial state `y0` instead of the problem's; the
/// error is measured (against the problem's reference) only from its own.
pub fn run_from(problem: &Problem, method: Method, rtol: f64, y0: &[f64]) -> Record {
    let atol = rtol * problem.atol_scale;
    let mut record = Record {
        problem: problem.name,
        method,
        rtol,
        atol,
        failure: None,
        accepted_steps: 0,
        rejected_steps: 0,
        rhs_evaluations: 0,
        jacobian_rhs_evaluations: 0,
        total_evaluations: 0,
        jacobians: 0,
        lu_decompositions: 0,
        wall_s: 0.0,
        error: f64::NAN,
    };
    if method == Method::Radau5Exact && !problem.kind.is_multibody() {
        record.failure = Some("no exact Jacobian: not a multibody model".to_string());
        return record;
    }
    let start = Instant::now();
    let (result, evaluations) = final_state(problem, method, rtol, atol, y0);
    record.wall_s = start.elapsed().as_secs_f64();
    record.total_evaluations = evaluations;
    match result {
        Ok((y, stats)) => {
            record.accepted_steps = stats.accepted_steps;
            record.rejected_steps = stats.rejected_steps;
            record.rhs_evaluations = stats.rhs_evaluations;
            record.jacobians = stats.jacobian_evaluations;
            record.lu_decompositions = stats.lu_decompositions;
            record.jacobian_rhs_evaluations = evaluations.saturating_sub(stats.rhs_evaluations);
            if y0 == problem.y0.as_slice() {
                record.error = error(problem, &y);
            }
        }
        Err(e) => {
            record.failure = Some(match e {
                OdeError::TooManySteps { t, max_steps } => {
                    format!("more than {max_steps} steps (stopped at t = {t:.6})")
                }
                e => e.to_string(),
            })
        }
    }
    record
}

type Outcome = Result<(Vec<f64>, kane::ode::Stats), OdeError>;

/// One run of a multibody model; `quaternions`: renormalize them after
/// every step, as `SpaceRobot::simulate` does (f depends on q only through
/// q/|q| and scales its rate with |q|, so the cached derivative stays
/// valid). `Radau5Exact` takes the model's exact Jacobian, every other
/// method differences (or none).
fn multibody(
    model: &Model,
    quaternions: bool,
    method: Method,
    stepper: &mut Box<dyn Stepper>,
    y0: &[f64],
    t_end: f64,
) -> (Outcome, usize) {
    let nq = model.nq();
    let mut integrator = Integrator::new().output(Output::Final).max_steps(MAX_STEPS);
    if quaternions {
        integrator = integrator.post_step(move |_t, y: &mut [f64]| {
            model.normalize_quaternions(&mut y[..nq])?;
            Ok(PostStep::Projected)
        });
    }
    if method == Method::Radau5Exact {
        let mut sys = CountingExact {
            inner: MultibodySystem::new(model).with_jacobian(JacobianMethod::Exact),
            evaluations: 0,
        };
        let out = integrator.run(&mut sys, stepper, 0.0, y0, t_end);
        (out.map(|s| (s.y_final, s.stats)), sys.evaluations)
    } else {
        let mut sys = Counting {
            inner: MultibodySystem::new(model),
            evaluations: 0,
        };
        let out = integrator.run(&mut sys, stepper, 0.0, y0, t_end);
        (out.map(|s| (s.y_final, s.stats)), sys.evaluations)
    }
}

/// The final state and statistics of one run, and the evaluations counted
/// (also for a failed run).
fn final_state(
    problem: &Problem,
    method: Method,
    rtol: f64,
    atol: f64,
    y0: &[f64],
) -> (Outcome, usize) {
    let tol = Tolerances {
        rtol,
        atol: atol.into(),
    };
    // On the multibody problems Hairer and Wanner's Newton test, which lets
    // a fast-contracting iteration (a fresh exact Jacobian) stop after one
    // iteration; elsewhere the default, SciPy's (NewtonConvergence's docs:
    // on the Arenstorf orbit Hairer and Wanner's loses accuracy from rtol
    // 3e-12 down).
    let newton = if problem.kind.is_multibody() {
        NewtonConvergence::HairerWanner
    } else {
        NewtonConvergence::Scipy
    };
    let mut stepper = match method.stepper(y0.len(), tol, newton) {
        Ok(s) => s,
        Err(e) => return (Err(e), 0),
    };
    let t_end = problem.t_end;
    match &problem.kind {
        Kind::SpaceRobot(robot) => multibody(robot.model(), true, method, &mut stepper, y0, t_end),
        Kind::StiffChain(model) => multibody(model, false, method, &mut stepper, y0, t_end),
        &Kind::Arenstorf { mu } => {
            let mut sys = Counting {
                inner: FnSystem::new(4, move |_t: f64, y: &[f64], d: &mut [f64]| {
                    let mup = 1.0 - mu;
                    let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
                    let d2 = ((y[0] - mup).powi(2) + y[1] * y[1]).powf(1.5);
                    d[0] = y[2];
                    d[1] = y[3];
                    d[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
                    d[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
                }),
                evaluations: 0,
            };
            let mut integrator = Integrator::new().output(Output::Final).max_steps(MAX_STEPS);
            let out = integrator.run(&mut sys, &mut stepper, 0.0, y0, t_end);
            (out.map(|s| (s.y_final, s.stats)), sys.evaluations)
        }
        &Kind::VanDerPol { mu } => {
            let mut sys = Counting {
                inner: FnSystem::new(2, move |_t: f64, y: &[f64], d: &mut [f64]| {
                    d[0] = y[1];
                    d[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
                }),
                evaluations: 0,
            };
            let mut integrator = Integrator::new().output(Output::Final).max_steps(MAX_STEPS);
            let out = integrator.run(&mut sys, &mut stepper, 0.0, y0, t_end);
            (out.map(|s| (s.y_final, s.stats)), sys.evaluations)
        }
    }
}
