//! Linearization of a closed loop whose dependent coordinates move at first
//! order with the independent one: the four-bar of `common/four_bar.rs`
//! (crank angle θ and slider z independent, coupler and rocker angles
//! dependent), about a moving state off any equilibrium. The reference is
//! the four-bar's closed form θ̈(θ, θ̇), differentiated by Richardson
//! central differences, independent of the code under test.
//!
//! With x = (θ, z, θ̇, ż): dθ/dt = θ̇, dz/dt = ż, z̈ = 0 and θ̈ from the
//! closed form, so `A` is zero except `A[0][2] = A[1][3] = 1`,
//! `A[2][0] = ∂θ̈/∂θ` and `A[2][2] = ∂θ̈/∂θ̇`.

use kane::linearize::Linearizer;

#[path = "common/four_bar.rs"]
mod four_bar;

const THETA: f64 = 1.0;
const THETA_DOT: f64 = 1.7;

fn theta_ddot(theta: f64, theta_dot: f64) -> f64 {
    four_bar::closed_form(theta, theta_dot, 0.2, 0.3).2[0]
}

/// Richardson extrapolation of central differences at h and h/2: the
/// truncation error falls from O(h²) to O(h⁴) (1e-12 at h = 1e-3 here),
/// and the round-off is about eps |θ̈| / h ≈ 1e-13.
fn derivative(f: impl Fn(f64) -> f64, x: f64) -> f64 {
    let h = 1e-3;
    let d = |h: f64| (f(x + h) - f(x - h)) / (2.0 * h);
    (4.0 * d(h / 2.0) - d(h)) / 3.0
}

#[test]
fn dependent_coordinates_follow_the_loop_in_the_linearization() {
    let (model, set) = four_bar::model();
    let (q, u, _) = four_bar::closed_form(THETA, THETA_DOT, 0.2, 0.3);
    let mut lin = Linearizer::new(&model, &set)
        .unwrap()
        .independent_coordinates(&[0, 2])
        .independent_speeds(&[0, 2]);
    let lm = lin.linearize(0.0, &q, &u).unwrap();

    let d_theta = derivative(|th| theta_ddot(th, THETA_DOT), THETA);
    let d_rate = derivative(|w| theta_ddot(THETA, w), THETA_DOT);
    let mut want = nalgebra::DMatrix::<f64>::zeros(4, 4);
    want[(0, 2)] = 1.0;
    want[(1, 3)] = 1.0;
    want[(2, 0)] = d_theta;
    want[(2, 2)] = d_rate;
    // The premise: the loop makes both entries large (a wrong dependent
    // coordinate, e.g. the rocker left at its operating value, changes
    // ∂θ̈/∂θ at first order).
    assert!(
        d_theta.abs() > 1.0 && d_rate.abs() > 0.1,
        "{d_theta} {d_rate}"
    );
    let scale = d_theta.abs();
    eprintln!(
        "max |A - closed form| / scale = {:e}",
        (&lm.a - &want).abs().max() / scale
    );
    for i in 0..4 {
        for j in 0..4 {
            // The Linearizer's differences are accurate to about 1e-12
            // relative (module docs of `linearize`), the reference's to
            // about 1e-12 (above); measured 1e-13. 1e-11 leaves a margin.
            assert!(
                (lm.a[(i, j)] - want[(i, j)]).abs() < 1e-11 * scale,
                "A[{i}][{j}] = {:e}, closed form {:e}\n{}",
                lm.a[(i, j)],
                want[(i, j)],
                lm.a
            );
        }
    }
}
