//! The O(n) articulated-body path against the mass-matrix path: the same
//! du/dt on random trees (every joint kind, prescribed joints, gravity, body
//! loads and generalized forces), and a 100,000-link chain that builds and
//! evaluates in memory that grows linearly with the model.

mod common;

#[path = "properties/spec.rs"]
#[allow(dead_code)]
mod spec;

use kane::kinematics::Kinematics;
use kane::model::force::ForceAccumulator;
use kane::models::floating_tree::{floating_tree, sample_state};
use kane::{
    BodyId, BodyLoad, EvalError, ForceElement, ForwardDynamics, Joint, Model, ModelBuilder, Parent,
    UniformGravity, Workspace,
};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

use common::EverySpeed;
use spec::{Options, gravity, system, system_with_fixed_joint};

fn udot(model: &Model, t: f64, q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    let mut out = vec![0.0; model.nu()];
    model.udot(&mut ws, t, q, u, &mut out).unwrap();
    out
}

/// Relative backward error of `x` as a solution of Kane's equations
/// `F + F*(x) = 0` of `model` at the state: `|F + F*(x)|∞` over
/// `|M|∞ |x|∞ + |F|∞ + |C|∞`, the size of the terms that cancel.
fn backward_error(model: &Model, t: f64, q: &[f64], u: &[f64], x: &[f64]) -> f64 {
    let mut ws = Workspace::new(model);
    let d = model.dynamics(&mut ws, t, q, u).unwrap();
    let nu = model.nu();
    let (mut fstar, mut minus_c) = (vec![0.0; nu], vec![0.0; nu]);
    d.generalized_inertia_forces(x, &mut fstar).unwrap();
    d.generalized_inertia_forces(&vec![0.0; nu], &mut minus_c)
        .unwrap();
    let f = d.generalized_active_forces();
    let m = d.mass_matrix();
    let inf = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let m_inf = (0..nu)
        .map(|r| (0..nu).map(|c| m[(r, c)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let residual: Vec<f64> = f.iter().zip(&fstar).map(|(a, b)| a + b).collect();
    inf(&residual) / (m_inf * inf(x) + inf(f) + inf(&minus_c))
}

/// The spec's model with gravity, a state-dependent load on the last body and
/// generalized forces on every speed; returns it with its state `(q, u)`.
fn loaded(spec: &spec::SystemSpec, g: Vector3<f64>) -> (Model, Vec<f64>) {
    let mut b = ModelBuilder::new();
    let mut ids: Vec<BodyId> = Vec::new();
    let mut y0 = Vec::new();
    let mut u0 = Vec::new();
    for p in spec::parts(spec) {
        let parent = match p.parent {
            None => Parent::Ground,
            Some(i) => Parent::Body(ids[i]),
        };
        ids.push(b.add_body(p.body, parent, p.joint).unwrap());
        y0.extend(p.q);
        u0.extend(p.u);
    }
    y0.extend(u0);
    let last = *ids.last().unwrap();
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(EverySpeed);
    b.add_force(BodyLoad::from_fn(
        last,
        Vector3::new(0.1, -0.05, 0.2),
        |kin, body| {
            let v = kin.velocity(body).unwrap();
            (
                Vector3::new(0.3, -0.2, 0.5) - v * 0.7,
                Vector3::new(0.05, 0.1, -0.02),
            )
        },
    ));
    (b.build().unwrap(), y0)
}

/// The relative difference of the du/dt of the two paths over cond(M), and
/// the backward error of each.
fn both_paths(model: &Model, y0: &[f64], t: f64) -> (f64, f64, f64) {
    let (q, u) = y0.split_at(model.nq());
    let aba = model
        .clone()
        .with_forward_dynamics(ForwardDynamics::ArticulatedBody);
    let mm = model
        .clone()
        .with_forward_dynamics(ForwardDynamics::MassMatrix);
    let (a, m) = (udot(&aba, t, q, u), udot(&mm, t, q, u));
    let scale = m.iter().fold(1e-300f64, |s, x| s.max(x.abs()));
    let diff = a
        .iter()
        .zip(&m)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale;
    (
        diff / condition_number(model, t, q),
        backward_error(model, t, q, u, &a),
        backward_error(model, t, q, u, &m),
    )
}

/// The 2-norm condition number of the mass matrix at `(t, q)`.
fn condition_number(model: &Model, t: f64, q: &[f64]) -> f64 {
    let mut ws = Workspace::new(model);
    let m = model.mass_matrix(&mut ws, t, q).unwrap().clone();
    let s = m.singular_values();
    s.max() / s.min()
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: if cfg!(debug_assertions) { 32 } else { 512 },
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/articulated_body.txt",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Same du/dt from both paths on random trees with prescribed joints and
    /// applied forces of every kind (gravity, a state-dependent body load,
    /// generalized forces on every speed).
    ///
    /// Both solvers are backward stable, so the residual of Kane's equations
    /// relative to the terms that cancel in it (the backward error) must be
    /// at round-off whatever the conditioning of M; the forward difference of
    /// the two solutions is then at most about cond(M) times that. Measured
    /// over 10,000 cases per property (`KANE_ABA_MEASURE=1
    /// PROPTEST_CASES=5000 cargo test --release --test articulated_body --
    /// --nocapture`): backward errors of both paths at most 2.9e-16, relative
    /// difference at most 2.4e-16 cond(M) (median 1.2e-15 in absolute
    /// terms, largest 3.9e-12 at cond(M) ~ 2e5). The bounds, 1e-14 and
    /// 1e-14 cond(M), leave a margin of 35 over the worst case and fail for
    /// any missing term.
    #[test]
    fn articulated_body_matches_mass_matrix(
        spec in system(Options { prescribed: true, min_links: 0, max_links: 7 }),
        g in gravity(),
        t in 0.0..3.0f64,
    ) {
        let (model, y0) = loaded(&spec, g);
        let (diff, be_aba, be_mm) = both_paths(&model, &y0, t);
        if std::env::var_os("KANE_ABA_MEASURE").is_some() {
            eprintln!("MEASURE {diff:e} {be_aba:e} {be_mm:e}");
        }
        prop_assert!(be_aba < 1e-14, "articulated-body backward error {be_aba:e}");
        prop_assert!(be_mm < 1e-14, "mass-matrix backward error {be_mm:e}");
        prop_assert!(diff < 1e-14, "relative difference / cond(M) = {diff:e}");
    }

    /// The same with at least one fixed joint in the tree.
    #[test]
    fn articulated_body_matches_with_fixed_joints(
        spec in system_with_fixed_joint(Options { prescribed: true, min_links: 1, max_links: 7 }),
        g in gravity(),
        t in 0.0..3.0f64,
    ) {
        let (model, y0) = loaded(&spec, g);
        let (diff, be_aba, be_mm) = both_paths(&model, &y0, t);
        if std::env::var_os("KANE_ABA_MEASURE").is_some() {
            eprintln!("MEASURE {diff:e} {be_aba:e} {be_mm:e}");
        }
        prop_assert!(be_aba < 1e-14, "articulated-body backward error {be_aba:e}");
        prop_assert!(be_mm < 1e-14, "mass-matrix backward error {be_mm:e}");
        prop_assert!(diff < 1e-14, "relative difference / cond(M) = {diff:e}");
    }
}

#[test]
fn automatic_choice_follows_the_model_size() {
    use kane::forward_dynamics::AUTO_MASS_MATRIX_MAX_NU;
    let small = floating_tree(1, 2).unwrap();
    assert!(small.nu() <= AUTO_MASS_MATRIX_MAX_NU);
    assert_eq!(small.forward_dynamics(), ForwardDynamics::MassMatrix);
    let large = floating_tree(4, 6).unwrap();
    assert_eq!(large.forward_dynamics(), ForwardDynamics::ArticulatedBody);
    // On a free-floating base the mass matrix up to 10 speeds (its free
    // root in closed form), without one up to 8.
    use kane::forward_dynamics::AUTO_MASS_MATRIX_MAX_NU_FREE_ROOT;
    for (links, method) in [
        (4, ForwardDynamics::MassMatrix),
        (5, ForwardDynamics::ArticulatedBody),
    ] {
        let m = floating_tree(1, links).unwrap();
        assert_eq!(
            m.nu() <= AUTO_MASS_MATRIX_MAX_NU_FREE_ROOT,
            method == ForwardDynamics::MassMatrix
        );
        assert_eq!(m.forward_dynamics(), method, "free base + {links} links");
        let m = m.with_forward_dynamics(ForwardDynamics::Auto);
        assert_eq!(
            m.forward_dynamics(),
            method,
            "free base + {links} links, set again"
        );
    }
    // Nine hinges on the ground: 9 speeds, no free root.
    let mut b = ModelBuilder::new();
    let mut parent = Parent::Ground;
    for i in 0..9 {
        let rod = kane::Body::slender_rod(format!("rod{i}"), 1.0, 0.5, Vector3::x()).unwrap();
        parent = Parent::Body(
            b.add_body(rod, parent, Joint::revolute(format!("j{i}"), Vector3::z()))
                .unwrap(),
        );
    }
    let fixed = b.build().unwrap();
    assert_eq!(fixed.nu(), 9);
    assert_eq!(fixed.forward_dynamics(), ForwardDynamics::ArticulatedBody);
    // The user's choice wins either way.
    let forced = large.with_forward_dynamics(ForwardDynamics::MassMatrix);
    assert_eq!(forced.forward_dynamics(), ForwardDynamics::MassMatrix);
}

#[test]
fn issue_models_agree_on_both_paths() {
    // The benchmark models: chains up to 64 links and the 4x6 tree, whose
    // thin links (axial inertia 2e-4 kg m² against 0.0076 across) make M
    // ill-conditioned as the chain grows. Same bounds as the properties.
    for (limbs, links) in [(1, 1), (1, 8), (1, 64), (4, 6)] {
        let model = floating_tree(limbs, links).unwrap();
        let (q, mut y0) = sample_state(&model);
        let u = std::mem::take(&mut y0);
        let y: Vec<f64> = q.iter().chain(&u).copied().collect();
        let (diff, be_aba, be_mm) = both_paths(&model, &y, 0.0);
        assert!(
            be_aba < 1e-14 && be_mm < 1e-14,
            "{limbs}x{links}: {be_aba:e} {be_mm:e}"
        );
        assert!(
            diff < 1e-14,
            "{limbs}x{links}: difference / cond(M) = {diff:e}"
        );
    }
}

#[test]
fn dependent_speed_is_reported_by_both_paths() {
    // A rod hinged about its own axis, carrying a bead that slides along that
    // axis: no inertia about the hinge, a singular mass matrix. The bead's
    // joint moves, so `build()` leaves the check to the evaluation.
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            kane::Body::sphere("base", 2.0, 0.3).unwrap(),
            Parent::Ground,
            Joint::free("base"),
        )
        .unwrap();
    let rod = kane::Body::slender_rod("rod", 1.0, 0.5, Vector3::x()).unwrap();
    let rod = b
        .add_body(rod, base, Joint::revolute("spin", Vector3::x()))
        .unwrap();
    b.add_body(
        kane::Body::point_mass("bead", 0.5).unwrap(),
        rod,
        Joint::prismatic("slide", Vector3::x()),
    )
    .unwrap();
    let model = b.build().unwrap();
    let (q, u) = (model.neutral_q(), vec![0.1; model.nu()]);
    for method in [
        ForwardDynamics::ArticulatedBody,
        ForwardDynamics::MassMatrix,
    ] {
        let m = model.clone().with_forward_dynamics(method);
        let mut ws = Workspace::new(&m);
        let mut out = vec![0.0; m.nu()];
        match m.udot(&mut ws, 0.0, &q, &u, &mut out) {
            Err(EvalError::MassMatrixNotPositiveDefinite { speed, .. }) => {
                // The LDLᵀ of the articulated body eliminates the hinge first,
                // Cholesky last: both name it.
                assert_eq!(speed, "spin/angle_rate", "{method:?}");
            }
            other => panic!("{method:?}: expected a singular mass matrix, got {other:?}"),
        }
    }
}

/// Generalized forces `sin r` on the revolute speeds (after the base's 6):
/// joint torques, internal to the system.
#[derive(Debug)]
struct JointTorques;

impl ForceElement for JointTorques {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        f: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        for r in 6..kin.model().nu() {
            f.add_generalized_force(r, (r as f64).sin())?;
        }
        Ok(())
    }
}

#[test]
fn hundred_thousand_link_chain_builds_and_evaluates() {
    // Memory O(n): the mass matrix alone would take 2 x 80 GB. Checked by the
    // momentum balance at rest, where the accelerations are the velocities
    // of the state (q, u = du/dt) (both are Σ_r v_r du_r/dt, with no
    // velocity-product terms): with gravity g, a force F at a base point p
    // and joint torques on every hinge (internal),
    //   Σ m_k a_k = M g + F,   Σ (I_k α_k + c_k × m_k a_k) = Σ c_k × m_k g + p × F.
    const N: usize = 100_000;
    let g = Vector3::new(0.3, -9.81, 1.2);
    let (force, point) = (
        Vector3::new(40.0, 15.0, -30.0),
        Vector3::new(0.2, 0.1, -0.2),
    );
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            kane::Body::cuboid("base", 5.0, Vector3::repeat(0.4)).unwrap(),
            Parent::Ground,
            Joint::free("base"),
        )
        .unwrap();
    let mut parent = base;
    let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
    for i in 0..N {
        let link = kane::Body::solid_cylinder(format!("l{i}"), 1.0, 0.02, 0.3, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.15, 0.0, 0.0))
            .unwrap();
        let at = if i == 0 { 0.2 } else { 0.3 };
        parent = b
            .add_body(
                link,
                parent,
                Joint::revolute(format!("j{i}"), axes[i % 3])
                    .with_parent_placement(nalgebra::Isometry3::translation(at, 0.0, 0.0)),
            )
            .unwrap();
    }
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(BodyLoad::constant(base, point, force, Vector3::zeros()));
    b.add_force(JointTorques);
    let model = b.build().unwrap();
    assert_eq!(model.forward_dynamics(), ForwardDynamics::ArticulatedBody);
    let (q, _) = sample_state(&model);
    let u = vec![0.0; model.nu()];
    let mut ws = Workspace::new(&model);
    let (mut qdot, mut udot) = (vec![0.0; model.nq()], vec![0.0; model.nu()]);
    model
        .state_derivative(&mut ws, 0.0, &q, &u, &mut qdot, &mut udot)
        .unwrap();
    assert!(udot.iter().all(|x| x.is_finite()));

    let kin = model.kinematics(&mut ws, 0.0, &q, &udot).unwrap();
    let (mut p_rate, mut h_rate) = (Vector3::zeros(), Vector3::zeros());
    let (mut p_expected, mut h_expected) = (force, kin.center_of_mass(base).unwrap() * 0.0);
    let (mut p_scale, mut h_scale) = (force.norm(), 0.0);
    let base_point = kin.origin(base).unwrap() + kin.rotation(base).unwrap() * point;
    h_expected += base_point.cross(&force);
    for body in model.body_ids() {
        let m = model.body(body).unwrap().mass();
        let r = kin.rotation(body).unwrap();
        let inertia = r * model.body(body).unwrap().inertia() * r.transpose();
        let (a, alpha, c) = (
            kin.velocity(body).unwrap(),
            kin.angular_velocity(body).unwrap(),
            kin.center_of_mass(body).unwrap(),
        );
        p_rate += a * m;
        h_rate += inertia * alpha + c.cross(&(a * m));
        p_expected += g * m;
        h_expected += c.cross(&(g * m));
        // The size of the terms summed, for the round-off bound.
        p_scale += m * (a.norm() + g.norm());
        h_scale += (inertia * alpha).norm() + c.norm() * m * (a.norm() + g.norm());
    }
    let (p_err, h_err) = (
        (p_rate - p_expected).norm() / p_scale,
        (h_rate - h_expected).norm() / h_scale,
    );
    eprintln!("100k chain: momentum balance residuals {p_err:e} (linear), {h_err:e} (angular)");
    // Sums of 1e5 terms: round-off ~ 1e5 eps in the worst case.
    assert!(p_err < 1e-10 && h_err < 1e-10, "{p_err:e} {h_err:e}");
}
