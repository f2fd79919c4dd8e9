//! Property-based tests of the Kane core on random multibody systems.
//!
//! Systems are generated as plain descriptions (`properties/spec.rs`): a
//! free-floating root and up to seven links in a random tree, random masses,
//! inertias (general, flat and slender-rod tensors), joint kinds (revolute,
//! prismatic, spherical, fixed), axes and placements, each 1-DOF joint free
//! or prescribed by a random polynomial-plus-sinusoids motion, and random
//! initial states. The model is built from the description inside each case,
//! so proptest shrinks the description to a small readable counterexample.
//!
//! Integrations use RK45 at `rtol = atol = TOL = 1e-10` over `SPAN = 1.5 s`
//! with the quaternions projected after each step. Every bound is
//! `K * TOL * scale`, with the scale a physical magnitude of the quantity
//! compared (stated at each property) and the factor `K` picked with a wide
//! margin over the distribution measured on the correct core: set
//! `KANE_PROPERTIES_MEASURE=1` to print each case's normalized drift
//! (`drift / (TOL * scale)`), and `PROPTEST_CASES=n` to run more cases, e.g.
//!
//! ```text
//! KANE_PROPERTIES_MEASURE=1 PROPTEST_CASES=20000 cargo test --release \
//!     --test properties -- --nocapture 2>&1 | grep MEASURE
//! ```
//!
//! (about two minutes). The measured distributions are tabulated at
//! [`K_MOMENTUM`]. Case counts are sized for the whole file to run in 13 to
//! 20 s in release mode on two cores. Failing seeds are persisted to
//! `proptest-regressions/properties.txt` and replayed first on every run;
//! the committed ones are the minimal counterexamples of deliberately broken
//! cores (a dropped transport acceleration term, the seed's rod inertia),
//! kept as regression cases.

#[path = "properties/spec.rs"]
mod spec;

use kane::attitude::rotation_angle_between;
use kane::models::space_robot::{SpaceRobot, SpaceRobotParams};
use kane::ode::{Integrator, Output, PostStep, Rk45, Rk45Options, Solution, Tolerances};
use kane::{Model, MultibodySystem};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

use spec::{Options, SystemSpec, build, build_merged, rotvec, system, system_with_fixed_joint, v3};

/// Integration tolerance (relative and absolute).
const TOL: f64 = 1e-10;
/// Integration span, s.
const SPAN: f64 = 1.5;
/// Number of output intervals over the span.
const SAMPLES: usize = 15;

/// Bound factors, `drift <= K * TOL * scale`. The normalized drifts
/// `drift / (TOL * scale)` measured on the correct core over 20 000 random
/// cases per property (`PROPTEST_CASES=20000`, see the module docs):
///
/// | property | median | p99 | max |
/// |---|---|---|---|
/// | linear momentum | 1.7 | 9.4 | 34 |
/// | angular momentum about C | 1.1 | 8.6 | 29 |
/// | kinetic energy (nothing prescribed) | 1.3 | 6.7 | 18 |
/// | T + V under gravity | 0.08 | 0.66 | 3.8 |
/// | frame invariance, positions | 0.11 | 1.0 | 3.4 |
/// | frame invariance, attitudes | 0.12 | 1.0 | 8.2 |
/// | welded vs merged states | 3e-5 | 3e-3 | 0.06 |
///
/// The drifts are of order one in units of TOL times the physical scale,
/// as they should be for a local error control at TOL relative to the state
/// over 5 to 1100 steps (median 55) whose errors partly cancel. K = 200
/// for the conservation laws leaves a margin of 6 over the worst of 20 000
/// cases (20 over the 99th percentile); K = 100 for the trajectory
/// comparisons a margin of 12 (100 over the 99th percentile). A wrong term
/// in the equations of motion drifts by 1e-6 to 1 relative, i.e. 1e4 to
/// 1e10 in these units (measured on deliberately broken cores: see the regression file).
const K_MOMENTUM: f64 = 200.0;
const K_ENERGY: f64 = 200.0;
const K_TRAJECTORY: f64 = 100.0;
/// Relative bound on pure round-off (no integration): Kane's equations term
/// by term, Hessian of T. Measured maxima over 20 000
/// cases: 2.6e-15 (Kane's equations), 1.8e-15 (Hessian, four energies of
/// size |M| + T0 combined); 1e-12 leaves a margin of 400 and is still far
/// below what a wrong term gives (1e-3 and more).
const ROUNDOFF: f64 = 1e-12;

/// Cases per property that integrates (one or two RK45 runs of 1.5 s, about
/// 1-3 ms each in release) and per instantaneous property (one evaluation
/// of the dynamics, or nu² kinetic energies). Measured: the whole file runs
/// in 13 to 20 s of wall time in release on two cores (`time cargo test
/// --release --test properties`), shrinking a failure takes up to two more
/// minutes (capped by `max_shrink_time`).
const INTEGRATION_CASES: u32 = 4000;
const INSTANT_CASES: u32 = 8000;

const REGRESSIONS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/proptest-regressions/properties.txt"
);

/// The configuration of a property with `cases` cases in release mode (a
/// tenth of them in a debug build, which is some 30 times slower);
/// `PROPTEST_CASES` overrides both.
fn config(cases: u32) -> ProptestConfig {
    let default = if cfg!(debug_assertions) {
        (cases / 10).max(8)
    } else {
        cases
    };
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(REGRESSIONS))),
        // Each shrink step may integrate a system; cap the total.
        max_shrink_iters: 4096,
        max_shrink_time: 120_000,
        ..ProptestConfig::default()
    }
}

/// Prints a normalized drift when measuring (see the module docs).
fn measure(property: &str, value: f64) {
    if std::env::var_os("KANE_PROPERTIES_MEASURE").is_some() {
        eprintln!("MEASURE {property} {value:e}");
    }
}

const ALL_JOINTS: Options = Options {
    prescribed: true,
    min_links: 0,
    max_links: 7,
};

const UNDRIVEN: Options = Options {
    prescribed: false,
    min_links: 0,
    max_links: 7,
};

/// Integrates `model` from `y0` at t = 0 over the span, with output at
/// `SAMPLES + 1` evenly spaced times (both ends included).
fn integrate(model: &Model, y0: &[f64]) -> Result<Solution, TestCaseError> {
    let mut sys = MultibodySystem::new(model);
    let dim = y0.len();
    let times: Vec<f64> = (0..=SAMPLES)
        .map(|i| SPAN * i as f64 / SAMPLES as f64)
        .collect();
    let mut stepper = Rk45::new(
        dim,
        Rk45Options::with_tol(Tolerances {
            rtol: TOL,
            atol: TOL.into(),
        }),
    )
    .map_err(|e| TestCaseError::fail(format!("stepper: {e}")))?;
    let nq = model.nq();
    Integrator::new()
        .output(Output::Times(times))
        .post_step(move |_t, y| {
            model.normalize_quaternions(&mut y[..nq])?;
            Ok(PostStep::Modified)
        })
        .run(&mut sys, &mut stepper, 0.0, y0, SPAN)
        .map_err(|e| TestCaseError::fail(format!("integration failed: {e}")))
}

fn kin_err(e: impl std::fmt::Display) -> TestCaseError {
    TestCaseError::fail(format!("evaluation failed: {e}"))
}

/// Per-sample conserved quantities and their magnitude scales.
struct Sample {
    p: Vector3<f64>,
    h: Vector3<f64>,
    t: f64,
    v: f64,
    /// Σ m_k |v_k|: the size of the momenta that cancel in P.
    p_scale: f64,
    /// Σ (m_k |r_k − r_C| |v_k − v_C| + |I_k ω_k|): same for H_C.
    h_scale: f64,
}

fn samples(model: &Model, sol: &Solution) -> Result<Vec<Sample>, TestCaseError> {
    let mut sys = MultibodySystem::new(model);
    let mut out = Vec::new();
    for (t, y) in sol.iter() {
        let kin = sys.kinematics(t, y).map_err(kin_err)?;
        let (mut rc, mut vc) = (Vector3::zeros(), Vector3::zeros());
        let m_tot = model.total_mass();
        for b in model.body_ids() {
            let m = model.body(b).unwrap().mass();
            rc += kin.center_of_mass(b).unwrap() * m / m_tot;
            vc += kin.velocity(b).unwrap() * m / m_tot;
        }
        let (mut p_scale, mut h_scale) = (0.0, 0.0);
        for b in model.body_ids() {
            let body = model.body(b).unwrap();
            let r = kin.rotation(b).unwrap();
            let v = kin.velocity(b).unwrap();
            let w = kin.angular_velocity(b).unwrap();
            p_scale += body.mass() * v.norm();
            let i_world = r.matrix() * body.inertia() * r.matrix().transpose();
            h_scale += body.mass() * (kin.center_of_mass(b).unwrap() - rc).norm() * (v - vc).norm()
                + (i_world * w).norm();
        }
        out.push(Sample {
            p: kin.linear_momentum(),
            h: kin.angular_momentum_about_center_of_mass(),
            t: kin.kinetic_energy(),
            v: kin.potential_energy().map_err(kin_err)?,
            p_scale,
            h_scale,
        });
    }
    Ok(out)
}

proptest! {
    #![proptest_config(config(INTEGRATION_CASES))]

    /// No external forces (prescribed drives are internal): the total linear
    /// momentum and the angular momentum about the system centre of mass,
    /// inertial components, stay constant along the integration.
    ///
    /// Scale: the largest over the samples of Σ m_k |v_k| (for P) and of
    /// Σ (m_k |r_k − r_C| |v_k − v_C| + |I_k ω_k|) (for H_C): the magnitudes
    /// whose cancellation the conservation is, floored at 1e-3 kg m/s
    /// (kg m²/s) for systems nearly at rest. Normalized drifts measured on
    /// 20 000 cases: max 34 (P) and 29 (H), 99th percentile 9; K = 200.
    /// Dropping the transport term of one body's acceleration fails this at
    /// 1e4 to 1e6 in these units.
    #[test]
    fn momentum_is_conserved_without_external_forces(spec in system(ALL_JOINTS)) {
        let built = build(&spec, None);
        let sol = integrate(&built.model, &built.y0)?;
        measure("work/steps", sol.stats.accepted_steps as f64);
        measure("work/bodies", built.model.num_bodies() as f64);
        measure("work/nu", built.model.nu() as f64);
        let s = samples(&built.model, &sol)?;
        let p_scale = s.iter().map(|x| x.p_scale).fold(0.0, f64::max).max(1e-3);
        let h_scale = s.iter().map(|x| x.h_scale).fold(0.0, f64::max).max(1e-3);
        let dp = s.iter().map(|x| (x.p - s[0].p).norm()).fold(0.0, f64::max);
        let dh = s.iter().map(|x| (x.h - s[0].h).norm()).fold(0.0, f64::max);
        measure("momentum/P", dp / (TOL * p_scale));
        measure("momentum/H", dh / (TOL * h_scale));
        prop_assert!(dp <= K_MOMENTUM * TOL * p_scale,
            "linear momentum drift {dp:e} > K TOL x scale {p_scale:e}; P0 = {:?}", s[0].p);
        prop_assert!(dh <= K_MOMENTUM * TOL * h_scale,
            "angular momentum drift {dh:e} > K TOL x scale {h_scale:e}; H0 = {:?}", s[0].h);
    }

    /// Every 1-DOF joint free, no force elements: the kinetic energy is
    /// constant. Scale: the largest kinetic energy over the samples (which
    /// at the right answer is T(0)), floored at 1e-6 J. Normalized drift
    /// measured on 20 000 cases: max 18, 99th percentile 6.7; K = 200.
    #[test]
    fn kinetic_energy_is_conserved_when_nothing_is_prescribed(spec in system(UNDRIVEN)) {
        prop_assert!(!spec.has_prescribed());
        let built = build(&spec, None);
        let sol = integrate(&built.model, &built.y0)?;
        let s = samples(&built.model, &sol)?;
        let scale = s.iter().map(|x| x.t).fold(0.0, f64::max).max(1e-6);
        let dt = s.iter().map(|x| (x.t - s[0].t).abs()).fold(0.0, f64::max);
        measure("energy/T", dt / (TOL * scale));
        prop_assert!(dt <= K_ENERGY * TOL * scale,
            "kinetic energy drift {dt:e} > K TOL x scale {scale:e}");
    }

    /// Uniform gravity, nothing prescribed: T + V is constant. Scale: the
    /// largest T over the samples plus the range of V (the energies being
    /// exchanged) plus M |g| x 1 m (so that a system nearly at rest is still
    /// held to a sensible absolute bound). Normalized drift measured on
    /// 20 000 cases: max 3.8, 99th percentile 0.66; K = 200.
    #[test]
    fn mechanical_energy_is_conserved_under_uniform_gravity(
        spec in system(UNDRIVEN),
        g in spec::gravity(),
    ) {
        prop_assert!(!spec.has_prescribed());
        let built = build(&spec, Some(g));
        let sol = integrate(&built.model, &built.y0)?;
        let s = samples(&built.model, &sol)?;
        let t_max = s.iter().map(|x| x.t).fold(0.0, f64::max);
        let v_range = s.iter().map(|x| (x.v - s[0].v).abs()).fold(0.0, f64::max);
        let scale = t_max + v_range + built.model.total_mass() * g.norm() + 1e-6;
        let de = s.iter().map(|x| (x.t + x.v - s[0].t - s[0].v).abs()).fold(0.0, f64::max);
        measure("energy/T+V", de / (TOL * scale));
        prop_assert!(de <= K_ENERGY * TOL * scale,
            "mechanical energy drift {de:e} > K TOL x scale {scale:e}");
    }

    /// Frame invariance: moving the whole initial state by a rigid motion
    /// (R0, p0) and giving the base an extra uniform velocity w moves the
    /// trajectory by the same Galilean motion, x'(t) = R0 x(t) + p0 + w t and
    /// R'(t) = R0 R(t) for every body (no gravity; prescribed joints are
    /// relative and do not care).
    ///
    /// The two runs are different numerical integrations (steps are chosen
    /// on differently sized state components), each with global error of
    /// order TOL times the state size. Bound on positions: K TOL (1 + the
    /// largest |x'|); on attitudes: K TOL (1 + SPAN x the largest |ω|)
    /// rad. Normalized differences measured on 20 000 cases: max 3.4
    /// (positions) and 8.2 (attitudes), 99th percentiles 1.0; K = 100. A
    /// frame-dependent error (a term using absolute instead of relative
    /// positions, a component mix-up, a dropped transport term) shows up
    /// at order 1e-3 to 1 m or rad.
    #[test]
    fn trajectories_are_frame_invariant(
        spec in system(ALL_JOINTS),
        rot in spec::rotation_vector(),
        shift in spec::arr3(-3.0, 3.0),
        boost in spec::arr3(-1.0, 1.0),
    ) {
        let built = build(&spec, None);
        let model = &built.model;
        let (r0, p0, w) = (rotvec(rot), v3(shift), v3(boost));
        let mut y1 = built.y0.clone();
        let p = r0 * Vector3::new(y1[0], y1[1], y1[2]) + p0;
        let q = r0 * UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(y1[3], y1[4], y1[5], y1[6]));
        let nq = model.nq();
        let v = r0 * Vector3::new(y1[nq], y1[nq + 1], y1[nq + 2]) + w;
        y1[..3].copy_from_slice(p.as_slice());
        y1[3..7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        y1[nq..nq + 3].copy_from_slice(v.as_slice());
        // The angular velocity of the root stays: it is in body components.

        let a = integrate(model, &built.y0)?;
        let b = integrate(model, &y1)?;
        let (mut sa, mut sb) = (MultibodySystem::new(model), MultibodySystem::new(model));
        let (mut dx, mut x_max, mut dr, mut w_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        prop_assert_eq!(a.len(), b.len());
        for ((t, ya), (_, yb)) in a.iter().zip(b.iter()) {
            let ka = sa.kinematics(t, ya).map_err(kin_err)?;
            let kb = sb.kinematics(t, yb).map_err(kin_err)?;
            for body in model.body_ids() {
                let xa = ka.origin(body).unwrap();
                let xb = kb.origin(body).unwrap();
                dx = dx.max((xb - (r0 * xa + p0 + w * t)).norm());
                x_max = x_max.max(xb.norm());
                let qa = ka.orientation(body).unwrap();
                let qb = kb.orientation(body).unwrap();
                dr = dr.max(rotation_angle_between(&qb, &(r0 * qa)));
                w_max = w_max.max(ka.angular_velocity(body).unwrap().norm());
            }
        }
        let x_scale = 1.0 + x_max;
        let r_scale = 1.0 + SPAN * w_max;
        measure("frame/x", dx / (TOL * x_scale));
        measure("frame/R", dr / (TOL * r_scale));
        prop_assert!(dx <= K_TRAJECTORY * TOL * x_scale,
            "positions differ by {dx:e} m > K TOL x {x_scale:e}");
        prop_assert!(dr <= K_TRAJECTORY * TOL * r_scale,
            "attitudes differ by {dr:e} rad > K TOL x {r_scale:e}");
    }

    /// A fixed joint welds: the system with its fixed joints gives the same
    /// motion as the system in which every welded body is merged into its
    /// parent as one composite body (Body::merged_with: combined mass, mass
    /// centre, and parallel-axis inertia), with or without gravity.
    ///
    /// Both models have the same state vector (fixed joints add no
    /// coordinates and the survivors' body frames are unchanged), so whole
    /// states are compared. Two integrations of the same ODE written with
    /// different round-off, which in practice take the same steps: bound
    /// K TOL (1 + max |y|); normalized difference measured on 20 000 cases:
    /// max 0.06, 99th percentile 3e-3; K = 100 still admits a run whose step
    /// sequence diverges (differences of order 1 in these units).
    #[test]
    fn fixed_joint_equals_composite_body(
        spec in system_with_fixed_joint(Options { min_links: 1, ..ALL_JOINTS }),
        g in prop_oneof![Just(None), spec::gravity().prop_map(Some)],
    ) {
        let welded = build(&spec, g);
        let merged = build_merged(&spec, g);
        prop_assert_eq!(&welded.y0, &merged.y0);
        prop_assert!(merged.model.num_bodies() < welded.model.num_bodies());
        let a = integrate(&welded.model, &welded.y0)?;
        let b = integrate(&merged.model, &merged.y0)?;
        let y_max = a.y.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let d = a.y.iter().zip(&b.y).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        let scale = 1.0 + y_max;
        measure("fixed/y", d / (TOL * scale));
        prop_assert!(d <= K_TRAJECTORY * TOL * scale,
            "welded and merged trajectories differ by {d:e} > K TOL x {scale:e}");
    }
}

// ---------------------------------------------------------------------------
// Instantaneous properties: no integration, so many more cases.
// ---------------------------------------------------------------------------

/// A random state of a random system at a random time, with random gravity.
fn at_a_state() -> impl Strategy<Value = (SystemSpec, Vector3<f64>, f64)> {
    (system(ALL_JOINTS), spec::gravity(), 0.0..SPAN)
}

proptest! {
    #![proptest_config(config(INSTANT_CASES))]

    /// The mass matrix is positive definite: a Cholesky factorization exists
    /// and the smallest eigenvalue is positive and above 1e-9 of the largest
    /// (the strategies keep the mass matrix well conditioned: the smallest
    /// ratio measured on 20 000 cases is 5.5e-6, the worst cases being the
    /// slender rods on hinges). Its symmetry is checked entry by entry,
    /// independently of how the core fills it, by the Hessian property below.
    #[test]
    fn mass_matrix_is_symmetric_positive_definite((spec, g, t) in at_a_state()) {
        let built = build(&spec, Some(g));
        let mut sys = MultibodySystem::new(&built.model);
        let d = sys.dynamics(t, &built.y0).map_err(kin_err)?;
        let m = d.mass_matrix().clone();
        let scale = m.amax();
        prop_assert!(scale > 0.0);
        prop_assert!(m.clone().cholesky().is_some(), "no Cholesky factor: {m}");
        let ev = m.symmetric_eigen().eigenvalues;
        let (lo, hi) = (ev.min(), ev.max());
        measure("mass/condition", lo / hi);
        prop_assert!(lo > 1e-9 * hi, "eigenvalues in [{lo:e}, {hi:e}]");
    }

    /// The mass matrix is the Hessian of the kinetic energy with respect to
    /// the speeds: T(u) = ½ uᵀ M u + bᵀ u + T0 (b, T0 from prescribed
    /// rates), so M_rs = T(e_r + e_s) − T(e_r) − T(e_s) + T(0) exactly for a
    /// quadratic. T comes from the diagnostics (body velocities), M from the
    /// partial velocity tables: an independent check of both. Bound:
    /// ROUNDOFF times the largest entry of M plus T0, for the round-off of
    /// four O(|M| + T0) energies; measured at most 1.8e-15 on 20 000 cases.
    #[test]
    fn mass_matrix_is_the_hessian_of_kinetic_energy((spec, _g, t) in at_a_state()) {
        let built = build(&spec, None);
        let model = &built.model;
        let (nq, nu) = (model.nq(), model.nu());
        let mut sys = MultibodySystem::new(model);
        let m = sys.dynamics(t, &built.y0).map_err(kin_err)?.mass_matrix().clone();
        let mut y = built.y0.clone();
        let mut energy = |u: &[f64]| -> Result<f64, TestCaseError> {
            y[nq..].copy_from_slice(u);
            Ok(sys.kinematics(t, &y).map_err(kin_err)?.kinetic_energy())
        };
        let zero = vec![0.0; nu];
        let t0 = energy(&zero)?;
        let mut single = Vec::with_capacity(nu);
        for r in 0..nu {
            let mut e = zero.clone();
            e[r] = 1.0;
            single.push(energy(&e)?);
        }
        let scale = m.amax() + t0.abs();
        let mut worst = 0.0f64;
        for r in 0..nu {
            for s in 0..nu {
                let mut e = zero.clone();
                e[r] += 1.0;
                e[s] += 1.0;
                let hessian = if r == s {
                    // T(2 e_r) − 2 T(e_r) + T(0) = M_rr.
                    energy(&e)? - 2.0 * single[r] + t0
                } else {
                    energy(&e)? - single[r] - single[s] + t0
                };
                worst = worst.max((hessian - m[(r, s)]).abs());
            }
        }
        measure("mass/hessian", worst / scale);
        prop_assert!(worst <= ROUNDOFF * scale, "M differs from the Hessian of T by {worst:e} (scale {scale:e})");
    }

    /// Kane's equations hold at the computed du/dt, written out from their
    /// definitions rather than from the core's matrices:
    /// F_r = Σ_k v_r^k · m_k g and
    /// F*_r = −Σ_k [ v_r^k · m_k a^k + ω_r^k · (I_k α^k + ω^k × I_k ω^k) ],
    /// with the partial velocities, velocities and accelerations the core
    /// reports body by body, and I_k = R_k I_body R_kᵀ. Then F + F* = 0, and
    /// the core's own F_r and F*_r(du/dt) = −(M du/dt + C) equal these sums.
    /// (F* is affine in du/dt by that formula; its linear part M is checked
    /// against the Hessian of T above.) Scale: Σ_k of the magnitudes of the
    /// summed terms; bound ROUNDOFF of it (sums of O(nu · bodies) products);
    /// measured on 20 000 cases: median 1.1e-16, 99th percentile 4.0e-16,
    /// maximum 2.6e-15.
    #[test]
    fn kanes_equations_hold_term_by_term((spec, g, t) in at_a_state()) {
        let built = build(&spec, Some(g));
        let model = &built.model;
        let nu = model.nu();
        let mut sys = MultibodySystem::new(model);
        let d = sys.dynamics(t, &built.y0).map_err(kin_err)?;
        let kin = d.kinematics();
        let udot = d.udot().to_vec();
        let mut fstar_core = vec![0.0; nu];
        d.generalized_inertia_forces(&udot, &mut fstar_core).map_err(kin_err)?;
        let f_core = d.generalized_active_forces().to_vec();
        let mut worst = 0.0f64;
        let mut scale = 1e-12f64;
        for r in 0..nu {
            let (mut f, mut fstar, mut size) = (0.0, 0.0, 0.0);
            for body in model.body_ids() {
                let b = model.body(body).map_err(kin_err)?;
                let rot = kin.rotation(body).map_err(kin_err)?;
                let i_w = rot.matrix() * b.inertia() * rot.matrix().transpose();
                let w = kin.angular_velocity(body).map_err(kin_err)?;
                let v_r = kin.partial_velocity(body, r).map_err(kin_err)?;
                let w_r = kin.partial_angular_velocity(body, r).map_err(kin_err)?;
                let a = d.acceleration(body).map_err(kin_err)?;
                let alpha = d.angular_acceleration(body).map_err(kin_err)?;
                let gravity = g * b.mass();
                let inertial = a * b.mass();
                let torque = i_w * alpha + w.cross(&(i_w * w));
                f += v_r.dot(&gravity);
                fstar -= v_r.dot(&inertial) + w_r.dot(&torque);
                size += v_r.norm() * (gravity.norm() + inertial.norm()) + w_r.norm() * torque.norm();
            }
            scale = scale.max(size);
            worst = worst
                .max((f + fstar).abs())
                .max((f - f_core[r]).abs())
                .max((fstar - fstar_core[r]).abs());
        }
        measure("kane/term_by_term", worst / scale);
        prop_assert!(worst <= ROUNDOFF * scale, "Kane's equations off by {worst:e} (scale {scale:e})");
    }

    /// The space robot's arms are homogeneous slender rods of their own mass
    /// (M/4 each) and length L, whatever M and L: the central inertia equals
    /// that of the mass spread evenly over the segment, computed here from
    /// first principles as N = 2000 equal point masses at the midpoints of N
    /// equal sub-segments, Σ (m/N) x_i² = m L²/12 (1 − 1/N²), about every
    /// axis across the rod, and zero about the rod. Relative bound 1e-6
    /// (the discretization is 2.5e-7 short).
    #[test]
    fn space_robot_arms_are_uniform_rods(
        mass in 0.5..50.0f64,
        length in 0.2..5.0f64,
    ) {
        let robot = SpaceRobot::new(&SpaceRobotParams {
            satellite_mass: mass,
            length,
            ..SpaceRobotParams::default()
        }).map_err(kin_err)?;
        for arm in [robot.yellow_arm(), robot.green_arm()] {
            let body = robot.model().body(arm).unwrap();
            prop_assert!((body.mass() - mass / 4.0).abs() <= 1e-14 * mass);
            let n = 2000;
            let dm = body.mass() / n as f64;
            let across: f64 = (0..n)
                .map(|i| {
                    let x = ((i as f64 + 0.5) / n as f64 - 0.5) * length;
                    dm * x * x
                })
                .sum();
            let expected = Matrix3::from_diagonal(&Vector3::new(0.0, across, across));
            let diff = (body.inertia() - expected).amax();
            prop_assert!(diff <= 1e-6 * across,
                "arm `{}` inertia {} differs from the uniform rod's {} ({diff:e})",
                body.name(), body.inertia(), expected);
        }
    }
}
