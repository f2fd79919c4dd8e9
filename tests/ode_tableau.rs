//! The Dormand–Prince 5(4) coefficients satisfy their order conditions, so a
//! typo in any entry fails here.

use kane::ode::tableaux::dopri5::{A, B, B_HAT, C, D, E};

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

// ----- All rooted trees: order conditions of any tableau -----------------------
//
// Butcher's theory (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.2): a
// method is of order p iff b·Φ(t) = 1/γ(t) for every rooted tree t with at
// most p vertices, where Φ(•) = 1 and Φ([t_1, ..., t_m]) is the
// component-wise product of A Φ(t_k), and γ([t_1, ..., t_m]) = |t| Π γ(t_k).
// A continuous extension b(θ) is of order p iff b(θ)·Φ(t) = θ^{|t|}/γ(t).

/// A rooted tree: its order, γ, and its children (indices into the list).
struct Tree {
    order: usize,
    gamma: f64,
    children: Vec<usize>,
}

/// Every rooted tree with at most `p` vertices, each once (children as a
/// non-decreasing list of indices), in order of size: 1, 1, 2, 4, 9, 20,
/// 48, 115 trees of orders 1 to 8.
fn trees(p: usize) -> Vec<Tree> {
    let mut all: Vec<Tree> = Vec::new();
    for n in 1..=p {
        // Multisets of existing trees (indices non-decreasing) whose orders
        // sum to n − 1.
        let mut found = Vec::new();
        fn multisets(
            all: &[Tree],
            rest: usize,
            from: usize,
            cur: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if rest == 0 {
                out.push(cur.clone());
                return;
            }
            for i in from..all.len() {
                if all[i].order <= rest {
                    cur.push(i);
                    multisets(all, rest - all[i].order, i, cur, out);
                    cur.pop();
                }
            }
        }
        multisets(&all, n - 1, 0, &mut Vec::new(), &mut found);
        for children in found {
            let gamma = n as f64 * children.iter().map(|&k| all[k].gamma).product::<f64>();
            all.push(Tree {
                order: n,
                gamma,
                children,
            });
        }
    }
    all
}

/// Φ(t) for every tree, for the matrix `a` (rows of any length ≤ s).
fn phis(ts: &[Tree], a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let s = a.len();
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(ts.len());
    for t in ts {
        let mut phi = vec![1.0; s];
        for &k in &t.children {
            let child = &out[k];
            for i in 0..s {
                let aphi: f64 = a[i].iter().zip(child).map(|(x, y)| x * y).sum();
                phi[i] *= aphi;
            }
        }
        out.push(phi);
    }
    out
}

/// Largest |b·Φ(t) − θ^{|t|}/γ(t)| over the trees of order `lo..=hi`.
fn worst(ts: &[Tree], ph: &[Vec<f64>], b: &[f64], theta: f64, lo: usize, hi: usize) -> f64 {
    ts.iter()
        .zip(ph)
        .filter(|(t, _)| (lo..=hi).contains(&t.order))
        .map(|(t, phi)| {
            let got: f64 = b.iter().zip(phi).map(|(x, y)| x * y).sum();
            (got - theta.powi(t.order as i32) / t.gamma).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn there_are_200_rooted_trees_up_to_order_8() {
    let ts = trees(8);
    let counts: Vec<usize> = (1..=8)
        .map(|n| ts.iter().filter(|t| t.order == n).count())
        .collect();
    // OEIS A000081.
    assert_eq!(counts, [1, 1, 2, 4, 9, 20, 48, 115]);
}

#[test]
fn the_tree_check_agrees_with_the_hand_written_dopri5_conditions() {
    let t = kane::ode::tableaux::dopri5::TABLEAU;
    let a: Vec<Vec<f64>> = t.a.iter().map(|r| r.to_vec()).collect();
    let ts = trees(6);
    let ph = phis(&ts, &a);
    assert!(worst(&ts, &ph, &t.b, 1.0, 1, 5) < TOL);
    assert!(
        worst(&ts, &ph, &t.b, 1.0, 6, 6) > 1e-4,
        "DOPRI5 is not of order 6"
    );
    assert!(worst(&ts, &ph, &t.b_hat, 1.0, 1, 4) < TOL);
    assert!(worst(&ts, &ph, &t.b_hat, 1.0, 5, 5) > 1e-4);
}

mod dop853 {
    use super::{phis, trees, worst};
    use kane::ode::tableaux::dop853::{A, A_EXTRA, B, C, C_EXTRA, D_DENSE, E3, E5, TABLEAU};

    /// The coefficients are doubles rounded from Hairer's rationals and
    /// reach ~60 in size; sums of up to 16 products: residuals ~1e-14.
    const TOL: f64 = 1e-12;

    fn a13() -> Vec<Vec<f64>> {
        TABLEAU.a.iter().map(|r| r.to_vec()).collect()
    }

    #[test]
    fn rows_nodes_and_fsal() {
        for i in 0..13 {
            let s: f64 = A[i].iter().sum();
            assert!((s - C[i]).abs() < TOL, "row {i}: {s} vs {}", C[i]);
        }
        for e in 0..3 {
            let s: f64 = A_EXTRA[e].iter().sum();
            assert!((s - C_EXTRA[e]).abs() < TOL, "extra row {e}");
            assert!(A_EXTRA[e][13 + e..].iter().all(|&x| x == 0.0), "explicit");
        }
        // FSAL: stage 13 is f(t + h, y_new).
        assert_eq!(C[12], 1.0);
        for j in 0..12 {
            assert_eq!(A[12][j], B[j]);
        }
        assert_eq!((B[12], E5[12], E3[12]), (0.0, 0.0, 0.0));
        for i in 0..13 {
            assert_eq!(TABLEAU.e[i], E5[i]);
            assert!((TABLEAU.b_hat[i] - (B[i] - E5[i])).abs() == 0.0);
        }
    }

    #[test]
    fn weights_are_of_order_8_and_not_9() {
        let ts = trees(9);
        let ph = phis(&ts, &a13());
        let w = worst(&ts, &ph, &B, 1.0, 1, 8);
        assert!(w < TOL, "{w}");
        // All 286 order-9 conditions cannot hold for 12 stages.
        assert!(worst(&ts, &ph, &B, 1.0, 9, 9) > 1e-6);
    }

    #[test]
    fn embedded_weights_are_of_orders_5_and_3() {
        let ts = trees(6);
        let ph = phis(&ts, &a13());
        let b5: Vec<f64> = (0..13).map(|i| B[i] - E5[i]).collect();
        let b3: Vec<f64> = (0..13).map(|i| B[i] - E3[i]).collect();
        assert!(worst(&ts, &ph, &b5, 1.0, 1, 5) < TOL);
        assert!(
            worst(&ts, &ph, &b5, 1.0, 6, 6) > 1e-6,
            "b̂₅ looks sixth order"
        );
        assert!(worst(&ts, &ph, &b3, 1.0, 1, 3) < TOL);
        assert!(
            worst(&ts, &ph, &b3, 1.0, 4, 4) > 1e-6,
            "b̂₃ looks fourth order"
        );
    }

    /// The continuous weights b_i(θ) over the 16 stages, expanded from the
    /// interpolant y_old + θ(F0 + (1−θ)(F1 + θ(F2 + (1−θ)(F3 + θ(F4 +
    /// (1−θ)(F5 + θ F6)))))) with F0 = h Σ b k, F1 = h k_1 − F0,
    /// F2 = 2 F0 − h (k_13 + k_1), F3..F6 = h Σ d k.
    fn dense_weights(theta: f64) -> Vec<f64> {
        let t1 = 1.0 - theta;
        (0..16)
            .map(|i| {
                let b = if i < 13 { B[i] } else { 0.0 };
                let d1 = if i == 0 { 1.0 } else { 0.0 };
                let d13 = if i == 12 { 1.0 } else { 0.0 };
                let f = [
                    b,
                    d1 - b,
                    2.0 * b - d13 - d1,
                    D_DENSE[0][i],
                    D_DENSE[1][i],
                    D_DENSE[2][i],
                    D_DENSE[3][i],
                ];
                let mut acc = f[6];
                for (k, fk) in f.iter().enumerate().take(6).rev() {
                    acc = fk + if k % 2 == 0 { t1 } else { theta } * acc;
                }
                theta * acc
            })
            .collect()
    }

    #[test]
    fn dense_output_is_of_order_7_for_every_theta() {
        let mut a: Vec<Vec<f64>> = TABLEAU
            .a
            .iter()
            .map(|r| {
                let mut v = r.to_vec();
                v.resize(16, 0.0);
                v
            })
            .collect();
        a.extend(A_EXTRA.iter().map(|r| r.to_vec()));
        let ts = trees(8);
        let ph = phis(&ts, &a);
        for k in 1..=10 {
            let theta = k as f64 / 10.0;
            let b = dense_weights(theta);
            let w = worst(&ts, &ph, &b, theta, 1, 7);
            assert!(w < TOL, "θ = {theta}: {w}");
        }
        // θ = 1 is the eighth-order solution itself.
        let b1 = dense_weights(1.0);
        for i in 0..16 {
            let b = if i < 13 { B[i] } else { 0.0 };
            assert!((b1[i] - b).abs() < TOL, "{i}: {} vs {b}", b1[i]);
        }
        // Not of order 8 in between.
        assert!(worst(&ts, &ph, &dense_weights(0.5), 0.5, 8, 8) > 1e-9);
    }
}

/// The former public paths of the tableaux and stepper types (before each
/// item had one path, issue 19) still compile and name the same values.
#[test]
#[allow(deprecated)]
fn the_former_paths_still_name_the_same_items() {
    use kane::ode::tableaux;
    assert_eq!(kane::ode::rk45::TABLEAU, tableaux::dopri5::TABLEAU);
    assert_eq!(kane::ode::dopri5::A, tableaux::dopri5::A);
    assert_eq!(kane::ode::dopri5::D, tableaux::dopri5::D);
    assert_eq!(kane::ode::dop853::TABLEAU, tableaux::dop853::TABLEAU);
    assert_eq!(kane::ode::dop853::D_DENSE, tableaux::dop853::D_DENSE);
    assert_eq!(kane::ode::ode45::BI, tableaux::ntrp45::BI);
    assert_eq!(kane::ode::radau5::C, tableaux::radau5::C);
    assert_eq!(kane::ode::radau5::E, tableaux::radau5::E);
    let _: kane::ode::rk45::Rk45Options = kane::ode::Rk45Options::default();
    let _: kane::ode::dop853::Dop853Options = kane::ode::Dop853Options::default();
    let _: kane::ode::control::Tolerances = kane::ode::Tolerances::default();
}
