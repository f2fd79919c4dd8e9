//! The property checks: Kane's equations, energy and constraint drift.

use super::*;

/// Kane's equations term by term at the initial state (see the module docs).
pub(super) fn kanes_equations_hold(spec: &Spec) -> Result<(), TestCaseError> {
    let (model, set, y) = build(spec);
    let (q, u) = y.split_at(model.nq());
    let mut cws = ConstraintWorkspace::new(&model, &set).unwrap();
    let eval = set.evaluate(&model, &mut cws, 0.0, q, u).unwrap();
    let n = model.nu();
    let (dep, ind) = (
        eval.dependent_speeds().to_vec(),
        eval.independent_speeds().to_vec(),
    );
    let tree = eval;
    let mut fstar = vec![0.0; n];
    tree.generalized_inertia_forces(eval.udot(), &mut fstar)
        .unwrap();
    let total: Vec<f64> = (0..n)
        .map(|r| tree.generalized_active_forces()[r] + fstar[r])
        .collect();
    let scale = tree.mass_matrix().amax() * eval.udot().iter().fold(1.0f64, |m, x| m.max(x.abs()))
        + total.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    // Nᵀ (F + F*) = 0: (F + F*)_r + Σ_s (F + F*)_s A_sr = 0.
    for (j, &r) in ind.iter().enumerate() {
        let mut s = total[r];
        for (k, &d) in dep.iter().enumerate() {
            s += total[d] * eval.dependent_coefficient(k, j).unwrap();
        }
        prop_assert!(
            s.abs() < 1e-12 * scale,
            "Kane's equation {r}: {s:e} (scale {scale:e})"
        );
    }
    // F + F* + Aᵀ λ = 0 (the multipliers are the constraint forces).
    let lambda = eval.multipliers();
    for (r, t) in total.iter().enumerate() {
        let at_l: f64 = (0..set.rows())
            .map(|i| eval.jacobian_row(i).unwrap()[r] * lambda[i])
            .sum();
        prop_assert!(
            (t + at_l).abs() < 1e-11 * scale,
            "speed {r}: {:e}",
            t + at_l
        );
    }
    let c_scale = eval
        .acceleration_bias()
        .iter()
        .fold(1.0f64, |m, x| m.max(x.abs()));
    prop_assert!(eval.acceleration_residual() < 1e-12 * (c_scale + scale));
    prop_assert!(eval.velocity_residual() < 1e-13 * speed_scale(&model, &y));
    // Nᵀ M N: symmetric, positive definite.
    let mr = eval.constrained_mass_matrix();
    let mr = DMatrix::from_fn(mr.nrows(), mr.ncols(), |i, j| mr[(i, j)]);
    prop_assert!((&mr - mr.transpose()).amax() <= 1e-14 * mr.amax());
    let eig = mr.clone().symmetric_eigenvalues();
    prop_assert!(eig.min() > 1e-9 * eig.max(), "eigenvalues {eig}");
    Ok(())
}

/// Energy conservation over 1 s with a projection after every step, and
/// the velocity constraints after each projection.
pub(super) fn energy_is_conserved(spec: &Spec) -> Result<(), TestCaseError> {
    let (model, set, y0) = build(spec);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let e0 = system.energy(0.0, &y0).unwrap();
    let scale = energy_scale(&mut system, &y0);
    let v_scale = speed_scale(&model, &y0);
    let mut projector = system.projector().unwrap();
    let mut check = system.clone();
    let mut worst_velocity = 0.0f64;
    let mut last = y0.clone();
    let mut stepper = Rk45::new(y0.len(), options()).unwrap();
    let run = Integrator::new()
        .output(Output::Final)
        .post_step(|t, y| {
            projector.project(t, y)?;
            worst_velocity = worst_velocity.max(check.velocity_residual(t, y)?.0);
            last.copy_from_slice(y);
            Ok(PostStep::Modified)
        })
        .run(&mut system, &mut stepper, 0.0, &y0, 1.0);
    let sol = match run {
        Ok(sol) => sol,
        Err(e) => return Err(run_failed(spec, &model, &last, e)),
    };
    let drift = (system.energy(1.0, &sol.y_final).unwrap() - e0).abs();
    measure("energy", drift / (TOL * scale));
    measure(
        "projected velocity residual",
        worst_velocity / (f64::EPSILON * v_scale),
    );
    // Round-off of the projection; the integration error at TOL.
    prop_assert!(
        worst_velocity < 1e-12 * v_scale,
        "velocity residual {worst_velocity:e}"
    );
    prop_assert!(
        drift < 100.0 * TOL * scale,
        "energy drift {drift:e} (scale {scale:e})"
    );
    Ok(())
}

/// The drift of the constraints over 0.3 s without projection.
fn constraints_drift_by_the_integration_error(spec: &Spec) -> Result<(), TestCaseError> {
    let (model, set, y0) = build(spec);
    let mut system = ConstrainedSystem::new(&model, &set).unwrap();
    let v_scale = speed_scale(&model, &y0);
    let mut last = y0.clone();
    let mut stepper = Rk45::new(y0.len(), options()).unwrap();
    let run = Integrator::new()
        .output(Output::Final)
        .post_step(|_, y| {
            model.normalize_quaternions(&mut y[..model.nq()])?;
            last.copy_from_slice(y);
            Ok(PostStep::Projected)
        })
        .run(&mut system, &mut stepper, 0.0, &y0, 0.3);
    let sol = match run {
        Ok(sol) => sol,
        Err(e) => return Err(run_failed(spec, &model, &last, e)),
    };
    let (vel, _) = system.velocity_residual(0.3, &sol.y_final).unwrap();
    let (pos, _) = system.position_residual(0.3, &sol.y_final).unwrap();
    measure("unprojected velocity drift", vel / (TOL * v_scale));
    measure("unprojected position drift", pos / (TOL * v_scale));
    // A wrong acceleration bias of relative size δ drifts by ~δ v_scale t.
    prop_assert!(
        vel < 100.0 * TOL * v_scale,
        "velocity drift {vel:e} (scale {v_scale})"
    );
    prop_assert!(pos < 100.0 * TOL * v_scale, "position drift {pos:e}");
    Ok(())
}

/// Sine of the angle between each wheel's axle and the ground's normal at
/// the state `y` (0: the wheel lies flat).
fn wheel_tilt_sines(spec: &Spec, model: &Model, y: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    let (q, u) = y.split_at(model.nq());
    let kin = model.kinematics(&mut ws, 0.0, q, u).unwrap();
    (0..spec.wheels.len())
        .map(|i| {
            let id = model.body_id(&format!("wheel{i}")).unwrap();
            let a = kin.rotation(id).unwrap() * v3(spec.wheels[i].axle).normalize();
            a.x.hypot(a.y)
        })
        .collect()
}

/// Below this sine of the axle's tilt from the normal a wheel lies flat.
const FLAT: f64 = 1e-6;

/// Rejects a case whose integration failed because a wheel fell flat. The
/// chassis has only one or two wheels, so it can tip over within the run;
/// a flat wheel has no contact point and `RollingDisk`'s `Degenerate` error
/// is right. Only that case is rejected, and only after checking it: the
/// error is `Degenerate` for a wheel whose axle was within `FLAT` (1e-6
/// rad) of the normal at the last accepted step (the library's threshold is
/// 1e-8). The caller fails the case on any other error.
fn reject_if_a_wheel_fell_flat(
    spec: &Spec,
    model: &Model,
    last: &[f64],
    err: &kane::Error,
) -> Result<(), TestCaseError> {
    if let kane::Error::Constraint(ConstraintError::Degenerate { constraint, .. }) = err {
        let sines = wheel_tilt_sines(spec, model, last);
        if let Some(i) = (0..sines.len()).find(|i| *constraint == format!("wheel{i}")) {
            let why = format!("wheel {i} fell flat (tilt sine {:e})", sines[i]);
            prop_assume!(sines[i] >= FLAT, "{}", why);
        }
    }
    Ok(())
}

/// The failure of a run that did not end in a flat wheel.
fn run_failed(spec: &Spec, model: &Model, last: &[f64], err: OdeError) -> TestCaseError {
    let err = kane::Error::from(err);
    match reject_if_a_wheel_fell_flat(spec, model, last, &err) {
        Err(reject) => reject,
        Ok(()) => TestCaseError::fail(format!("the integration failed: {err}")),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn kanes_equations_hold_term_by_term_and_the_constrained_mass_matrix_is_spd(spec in spec()) {
        kanes_equations_hold(&spec)?;
    }

    #[test]
    fn energy_is_conserved_and_the_constraints_hold_after_every_projected_step(spec in spec()) {
        energy_is_conserved(&spec)?;
    }

    #[test]
    fn without_projection_the_constraints_drift_only_by_the_integration_error(spec in spec()) {
        constraints_drift_by_the_integration_error(&spec)?;
    }
}
