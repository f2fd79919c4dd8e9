//! A closed loop whose tree mass matrix is singular while its constrained
//! mass matrix `Nᵀ M N` is positive definite: a four-bar whose coupler has
//! no inertia of its own (its mass sits on its pin A, and a point mass
//! sliding along the pin's axis hangs from it), so the coupler's relative
//! rotation moves no inertia and the tree's `M` has a zero pivot. The loop
//! moves the coupler only together with the crank and the rocker, so the
//! constrained equations are well posed.
//!
//! Reference (independent of the code under test): the four-bar's closed
//! form (`common/four_bar.rs`). The loop `a e(θ) + b e(ψ) = d x̂ + c e(φ)` gives the coupler and
//! rocker angles by intersecting two circles; differentiating it gives
//! `φ̇ = k θ̇` and `φ̈ = k θ̈ + β` (2 x 2 linear solves); with one degree of
//! freedom in the plane (and the slider's free, force-free `z`), Kane's
//! equation for θ is
//!
//! ```text
//! (I_1 + (m_A + m_s) a² + I_3 k²) θ̈ = τ_1 + k τ_3 − k I_3 β,    z̈ = 0
//! ```
//!
//! with `I_1 = m_1 a²/3`, `I_3 = m_3 c²/3` (slender rods about their ends),
//! `τ_1 = −g (m_1 a/2 + (m_A + m_s) a) cos θ` and `τ_3 = −g m_3 (c/2) cos φ`
//! the gravity moments about the pivots (the coupler's two point masses
//! move with A).

use kane::constraints::ConstraintWorkspace;
use kane::{EvalError, Workspace};

#[path = "common/four_bar.rs"]
mod four_bar;

#[test]
fn a_coupler_without_inertia_evaluates_and_matches_the_closed_form() {
    let (model, set) = four_bar::model();
    let (q, u, expected) = four_bar::closed_form(60f64.to_radians(), 1.7, 0.2, 0.3);
    // The premise: the tree alone is singular (the coupler's speed).
    let mut ws = Workspace::new(&model);
    let mut udot = [0.0; 4];
    match model.udot(&mut ws, 0.0, &q, &u, &mut udot) {
        Err(EvalError::MassMatrixNotPositiveDefinite { joint, .. }) => assert_eq!(joint, "A"),
        other => panic!("the tree's M should be singular at the coupler: {other:?}"),
    }

    let mut cws = ConstraintWorkspace::new(&model, &set).unwrap();
    let eval = set.evaluate(&model, &mut cws, 0.0, &q, &u).unwrap();
    // The closed-form state is on the constraints (the geometry agrees).
    assert!(
        eval.velocity_residual() < 1e-14,
        "{}",
        eval.velocity_residual()
    );
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (r, (got, want)) in eval.udot().iter().zip(&expected).enumerate() {
        // Round-off of a 2 x 2 reduced solve: a few ulps of the largest term.
        assert!(
            (got - want).abs() < 1e-13 * scale,
            "speed {r}: {got:e} vs {want:e} (scale {scale:e})"
        );
    }
    assert!(eval.acceleration_residual() < 1e-12);
    // The tree's M is singular, Nᵀ M N is not.
    let m_tree = eval.mass_matrix();
    assert!(m_tree[(1, 1)].abs() < 1e-15, "{}", m_tree[(1, 1)]);
    let reduced = eval.constrained_mass_matrix();
    assert!(reduced.clone_owned().cholesky().is_some());
}
