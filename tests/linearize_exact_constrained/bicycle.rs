//! The Whipple bicycle: exact A against Richardson, its eigenvalues and
//! benchmark matrices against the paper (Meijaard et al. 2007).

use super::*;

/// A state of the bicycle off upright, moving (lean, steer and their rates
/// nonzero): the constraint rows' q-derivatives and multipliers all enter.
pub fn bicycle_state(bike: &WhippleBicycle, s: [f64; 5]) -> Vec<f64> {
    bike.state(s[0], s[1], s[2], s[3], s[4]).unwrap()
}

pub fn bicycle_both(bike: &WhippleBicycle, y: &[f64]) -> (LinearModel, LinearModel) {
    let (q, u) = y.split_at(bike.model().nq());
    both(
        bike.model(),
        bike.constraints(),
        Some((
            &WhippleBicycle::INDEPENDENT_COORDINATES,
            &WhippleBicycle::INDEPENDENT_SPEEDS,
        )),
        &[WhippleBicycle::LEAN, WhippleBicycle::STEER],
        q,
        u,
    )
}

#[test]
fn bicycle_exact_matches_richardson_upright_and_off_upright() {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let mut worst = 0.0f64;
    for s in [
        [5.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [4.0, 0.2, -0.3, 0.5, -1.0],
        [1.5, -0.6, 0.8, -2.0, 3.0],
        [8.0, 0.05, 0.4, 0.0, 0.7],
    ] {
        let y = bicycle_state(&bike, s);
        let (exact, fd) = bicycle_both(&bike, &y);
        worst = worst.max(assert_agree(&exact, &fd, &format!("bicycle at {s:?}")));
    }
    println!("bicycle: exact A against Richardson {worst:.1e} of the largest entry");
}

/// The paper's matrices (eqs. A21-A24 for Table 1, as printed to 14 digits
/// in /work/shared/WHIPPLE.md).
fn paper() -> [Matrix2<f64>; 4] {
    [
        Matrix2::new(
            80.81722,
            2.31941332208709,
            2.31941332208709,
            0.29784188199686,
        ),
        Matrix2::new(0.0, 33.86641391492494, -0.85035641456978, 1.68540397397560),
        Matrix2::new(
            -80.95,
            -2.59951685249872,
            -2.59951685249872,
            -0.80329488458618,
        ),
        Matrix2::new(0.0, 76.59734589573222, 0.0, 2.65431523794604),
    ]
}

fn sorted_eigenvalues(a: &Matrix4<f64>) -> Vec<nalgebra::Complex<f64>> {
    let mut e: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    e
}

/// The lean-steer block `(φ, δ, φ', δ')` of the exact linearization at `v`.
fn exact_lean_steer(bike: &WhippleBicycle, v: f64) -> Matrix4<f64> {
    let y = bike.upright_state(v).unwrap();
    let (q, u) = y.split_at(bike.model().nq());
    let lm = Linearizer::new(bike.model(), bike.constraints())
        .unwrap()
        .independent_coordinates(&WhippleBicycle::INDEPENDENT_COORDINATES)
        .independent_speeds(&WhippleBicycle::INDEPENDENT_SPEEDS)
        .jacobian(JacobianMethod::Exact)
        .linearize(0.0, q, u)
        .unwrap();
    let idx = [
        lm.coordinate_index(WhippleBicycle::LEAN).unwrap(),
        lm.coordinate_index(WhippleBicycle::STEER).unwrap(),
        lm.speed_index(WhippleBicycle::LEAN).unwrap(),
        lm.speed_index(WhippleBicycle::STEER).unwrap(),
    ];
    Matrix4::from_fn(|i, j| lm.a[(idx[i], idx[j])])
}

#[test]
fn bicycle_eigenvalues_from_the_exact_a_match_the_paper() {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    // At 5 m/s against the eigenvalues the paper prints (12 digits: the
    // printed rounding alone is up to 5e-13 relative; 1e-11 allows it).
    let printed = [
        (-14.0783896928, 0.0),
        (-0.775341882196, -4.46486771379),
        (-0.775341882196, 4.46486771379),
        (-0.322866429004, 0.0),
    ];
    let ours = sorted_eigenvalues(&exact_lean_steer(&bike, 5.0));
    let mut worst_printed = 0.0f64;
    for (e, (re, im)) in ours.iter().zip(printed) {
        let p = nalgebra::Complex::new(re, im);
        worst_printed = worst_printed.max((e - p).norm() / p.norm());
    }
    // Over 0-10 m/s (steps of 0.1 m/s) against the eigenvalues of the
    // paper's matrices A(v) = [0 1; −M⁻¹(g K0 + v² K2)  −v M⁻¹ C1] (14
    // printed digits, so their eigenvalues carry ~1e-14 relative where they
    // are well conditioned). The error is relative to max(|λ|, 1e-3 ρ(A)):
    // the capsize eigenvalue crosses zero near 6.02 m/s, where a relative
    // error of λ itself would measure nothing but its smallness. (The grid
    // misses the double real root near 0.69 m/s, where any perturbation ε
    // of A moves the pair by ~√ε.)
    let [m, c1, k0, k2] = paper();
    let minv = m.try_inverse().unwrap();
    let (mut worst, mut worst_v) = (0.0f64, 0.0);
    for i in 0..=100 {
        let v = 0.1 * i as f64;
        let a = exact_lean_steer(&bike, v);
        let mut ap = Matrix4::zeros();
        ap[(0, 2)] = 1.0;
        ap[(1, 3)] = 1.0;
        ap.fixed_view_mut::<2, 2>(2, 0)
            .copy_from(&(-minv * (k0 * 9.81 + k2 * (v * v))));
        ap.fixed_view_mut::<2, 2>(2, 2).copy_from(&(-minv * c1 * v));
        let (ours, theirs) = (sorted_eigenvalues(&a), sorted_eigenvalues(&ap));
        let scale = theirs.iter().map(|e| e.norm()).fold(0.0, f64::max);
        for (e, p) in ours.iter().zip(&theirs) {
            let err = (e - p).norm() / p.norm().max(1e-3 * scale);
            if err > worst {
                (worst, worst_v) = (err, v);
            }
        }
    }
    // For the record: the same measure for Richardson's A.
    let mut worst_fd = 0.0f64;
    for i in 0..=100 {
        let v = 0.1 * i as f64;
        let (a, _) = bike.lean_steer_model(v).unwrap();
        let mut ap = Matrix4::zeros();
        ap[(0, 2)] = 1.0;
        ap[(1, 3)] = 1.0;
        ap.fixed_view_mut::<2, 2>(2, 0)
            .copy_from(&(-minv * (k0 * 9.81 + k2 * (v * v))));
        ap.fixed_view_mut::<2, 2>(2, 2).copy_from(&(-minv * c1 * v));
        let (ours, theirs) = (sorted_eigenvalues(&a), sorted_eigenvalues(&ap));
        let scale = theirs.iter().map(|e| e.norm()).fold(0.0, f64::max);
        for (e, p) in ours.iter().zip(&theirs) {
            worst_fd = worst_fd.max((e - p).norm() / p.norm().max(1e-3 * scale));
        }
    }
    println!("(Richardson's A over the same grid: {worst_fd:.1e})");
    println!(
        "bicycle eigenvalues from the exact A: {worst_printed:.1e} of the printed ones at 5 m/s, \
         {worst:.1e} (at v = {worst_v:.1} m/s) of those of the paper's matrices over 0-10 m/s"
    );
    assert!(worst_printed < 1e-11, "{worst_printed:e}");
    assert!(worst < 1e-12, "{worst:e} at v = {worst_v}");
}

#[test]
fn bicycle_benchmark_matrices_from_the_exact_a() {
    // M from B is exact in both methods; K0, K2 and C1 read off the exact A
    // (as `WhippleBicycle::benchmark_matrices` does off Richardson's).
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let [m, c1, k0, k2] = paper();
    let (a0, a1) = (exact_lean_steer(&bike, 0.0), exact_lean_steer(&bike, 1.0));
    let a21 = |a: &Matrix4<f64>| a.fixed_view::<2, 2>(2, 0).into_owned();
    let a22 = |a: &Matrix4<f64>| a.fixed_view::<2, 2>(2, 2).into_owned();
    let gk0 = -m * a21(&a0);
    let ours = [gk0 / 9.81, -m * a21(&a1) - gk0, -m * a22(&a1)];
    let mut worst = 0.0f64;
    for (o, p) in ours.iter().zip([k0, k2, c1]) {
        let scale = p.amax();
        for (x, y) in o.iter().zip(p.iter()) {
            worst = worst.max((x - y).abs() / if *y != 0.0 { y.abs() } else { scale });
        }
    }
    println!("K0, K2, C1 from the exact A: largest relative difference to the paper {worst:.1e}");
    // The paper's 14 digits: up to 5e-14 relative; the read-off multiplies
    // by the paper's own M (also 14 digits).
    assert!(worst < 1e-12, "{worst:e}");
}
