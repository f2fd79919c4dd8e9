//! The Dormand–Prince 5(4) coefficients satisfy their order conditions, so a
//! typo in any entry fails here.

use kane::ode::rk45::{A, B, B_HAT, C, D, E};

/// Rational coefficients up to ~1e1 in size, sums of at most 7 products:
/// round-off stays below ~1e-14.
const TOL: f64 = 1e-13;

fn dot(x: &[f64; 7], y: &[f64; 7]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

fn mat(v: &[f64; 7]) -> [f64; 7] {
    let mut out = [0.0; 7];
    for i in 0..7 {
        for j in 0..i {
            out[i] += A[i][j] * v[j];
        }
    }
    out
}

fn mul(x: &[f64; 7], y: &[f64; 7]) -> [f64; 7] {
    std::array::from_fn(|i| x[i] * y[i])
}

fn pow(k: i32) -> [f64; 7] {
    std::array::from_fn(|i| C[i].powi(k))
}

/// The order conditions (rooted trees) up to order `order`, as
/// (Σ b_i Φ_i(tree), 1/γ(tree)) pairs scaled by θ^order(tree) for a
/// continuous extension; θ = 1 gives the classical conditions.
fn conditions(b: &[f64; 7], order: usize, theta: f64) -> Vec<(f64, f64, &'static str)> {
    let one = [1.0; 7];
    let c = pow(1);
    let ac = mat(&c);
    let mut v = vec![
        (dot(b, &one), theta, "b·1 = 1"),
        (dot(b, &c), theta.powi(2) / 2.0, "b·c = 1/2"),
    ];
    if order >= 3 {
        v.push((dot(b, &pow(2)), theta.powi(3) / 3.0, "b·c² = 1/3"));
        v.push((dot(b, &ac), theta.powi(3) / 6.0, "b·Ac = 1/6"));
    }
    if order >= 4 {
        let t4 = theta.powi(4);
        v.push((dot(b, &pow(3)), t4 / 4.0, "b·c³ = 1/4"));
        v.push((dot(b, &mul(&c, &ac)), t4 / 8.0, "b·(c Ac) = 1/8"));
        v.push((dot(b, &mat(&pow(2))), t4 / 12.0, "b·Ac² = 1/12"));
        v.push((dot(b, &mat(&ac)), t4 / 24.0, "b·AAc = 1/24"));
    }
    if order >= 5 {
        let t5 = theta.powi(5);
        let ac2 = mat(&pow(2));
        let aac = mat(&ac);
        v.push((dot(b, &pow(4)), t5 / 5.0, "b·c⁴ = 1/5"));
        v.push((dot(b, &mul(&pow(2), &ac)), t5 / 10.0, "b·(c² Ac) = 1/10"));
        v.push((dot(b, &mul(&c, &ac2)), t5 / 15.0, "b·(c Ac²) = 1/15"));
        v.push((dot(b, &mul(&c, &aac)), t5 / 30.0, "b·(c AAc) = 1/30"));
        v.push((dot(b, &mul(&ac, &ac)), t5 / 20.0, "b·(Ac)² = 1/20"));
        v.push((dot(b, &mat(&pow(3))), t5 / 20.0, "b·Ac³ = 1/20"));
        v.push((dot(b, &mat(&mul(&c, &ac))), t5 / 40.0, "b·A(c Ac) = 1/40"));
        v.push((dot(b, &mat(&ac2)), t5 / 60.0, "b·AAc² = 1/60"));
        v.push((dot(b, &mat(&aac)), t5 / 120.0, "b·AAAc = 1/120"));
    }
    v
}

#[test]
fn row_sums_equal_nodes() {
    for i in 0..7 {
        let s: f64 = A[i].iter().sum();
        assert!((s - C[i]).abs() < TOL, "row {i}: sum {s} != c = {}", C[i]);
    }
}

#[test]
fn fifth_order_weights_satisfy_all_17_conditions() {
    let conds = conditions(&B, 5, 1.0);
    assert_eq!(conds.len(), 17);
    for (got, want, name) in conds {
        assert!((got - want).abs() < TOL, "{name}: {got} vs {want}");
    }
}

#[test]
fn embedded_weights_are_fourth_order_but_not_fifth() {
    for (got, want, name) in conditions(&B_HAT, 4, 1.0) {
        assert!((got - want).abs() < TOL, "{name}: {got} vs {want}");
    }
    // A distinct embedded method: some fifth-order condition fails clearly,
    // otherwise the error estimate would vanish at leading order.
    let worst = conditions(&B_HAT, 5, 1.0)
        .iter()
        .map(|(g, w, _)| (g - w).abs())
        .fold(0.0, f64::max);
    assert!(worst > 1e-4, "b̂ looks fifth order: {worst}");
}

#[test]
fn first_same_as_last_and_error_weights() {
    for j in 0..6 {
        assert_eq!(A[6][j], B[j], "FSAL: a_7{j} must equal b_{j}");
    }
    assert_eq!(B[6], 0.0);
    for i in 0..7 {
        assert!(
            (E[i] - (B[i] - B_HAT[i])).abs() < 1e-16,
            "e_{i} != b_{i} - b̂_{i}"
        );
    }
}

/// Weights b_i(θ) of the DOPRI5 continuous extension, expanded from the form
/// documented on `D`:
/// b_i(θ) = θ b_i + θ(1−θ)(δ_i1 − b_i) + θ²(1−θ)(2 b_i − δ_i1 − δ_i7) + θ²(1−θ)² d_i.
fn dense_weights(theta: f64) -> [f64; 7] {
    let t1 = 1.0 - theta;
    std::array::from_fn(|i| {
        let d1 = if i == 0 { 1.0 } else { 0.0 };
        let d7 = if i == 6 { 1.0 } else { 0.0 };
        theta * B[i]
            + theta * t1 * (d1 - B[i])
            + theta * theta * t1 * (2.0 * B[i] - d1 - d7)
            + theta * theta * t1 * t1 * D[i]
    })
}

#[test]
fn dense_output_is_fourth_order_for_every_theta() {
    for k in 1..10 {
        let theta = k as f64 / 10.0;
        let b = dense_weights(theta);
        for (got, want, name) in conditions(&b, 4, theta) {
            assert!(
                (got - want).abs() < TOL,
                "θ = {theta}: {name}: {got} vs {want}"
            );
        }
    }
    // At θ = 1 the interpolant is the fifth-order solution itself.
    let b1 = dense_weights(1.0);
    for i in 0..7 {
        assert!((b1[i] - B[i]).abs() < TOL);
    }
}
