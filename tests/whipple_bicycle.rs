//! The Whipple bicycle benchmark (Meijaard, Papadopoulos, Ruina and Schwab,
//! Proc. R. Soc. A 463, 2007, 1955-1982; Table 1 parameters): the nonlinear
//! model built with the public API, linearized about upright straight
//! running, against the paper's printed M, C1, K0, K2, eigenvalues, weave
//! and capsize speeds; nonlinear runs (self-stable at 5 m/s, not at 3 m/s)
//! and energy conservation.

use kane::constraints::ConstrainedSystem;
use kane::models::bicycle::{WhippleBicycle, WhippleParams};
use kane::ode::{Integrator, Output, PostStep, Rk45, Rk45Options, Tolerances};
use nalgebra::{Matrix2, Matrix4};

/// The paper's eqs. A21-A24 for Table 1 (as printed, 14 digits).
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

/// Largest entrywise difference relative to the entry (or, for the paper's
/// zeros, relative to the matrix's largest entry).
fn rel_diff(ours: &Matrix2<f64>, theirs: &Matrix2<f64>) -> f64 {
    let scale = theirs.amax();
    ours.iter()
        .zip(theirs.iter())
        .map(|(a, b)| (a - b).abs() / if *b != 0.0 { b.abs() } else { scale })
        .fold(0.0, f64::max)
}

fn eigenvalues(a: &Matrix4<f64>) -> Vec<nalgebra::Complex<f64>> {
    let mut e: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    e
}

#[test]
fn benchmark_matrices_match_the_paper() {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let ours = bike.benchmark_matrices().unwrap();
    let names = ["M", "C1", "K0", "K2"];
    let mut worst = 0.0f64;
    for ((name, o), p) in names
        .iter()
        .zip([ours.m, ours.c1, ours.k0, ours.k2])
        .zip(paper())
    {
        let d = rel_diff(&o, &p);
        println!("{name}: {o:.14} paper {p:.14} largest relative difference {d:e}");
        worst = worst.max(d);
    }
    // The paper prints 14 significant digits (M11 = 80.81722 and
    // K0_11 = -80.95 exactly); the linearization's error is ~1e-11.
    assert!(worst < 1e-9, "largest relative difference {worst:e}");
}

#[test]
fn eigenvalues_at_5_m_s_match_the_paper() {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let (a, _) = bike.lean_steer_model(5.0).unwrap();
    let ours = eigenvalues(&a);
    // WHIPPLE.md: -14.0783896928, -0.775341882196 ± 4.46486771379 i, -0.322866429004.
    let paper = [
        (-14.0783896928, 0.0),
        (-0.775341882196, -4.46486771379),
        (-0.775341882196, 4.46486771379),
        (-0.322866429004, 0.0),
    ];
    let mut worst = 0.0f64;
    for (e, (re, im)) in ours.iter().zip(paper) {
        let err = ((e.re - re).powi(2) + (e.im - im).powi(2)).sqrt() / (re * re + im * im).sqrt();
        worst = worst.max(err);
    }
    println!("eigenvalues at 5 m/s: {ours:?}, largest relative difference {worst:e}");
    // The paper's values carry 12 digits: agreement to 1e-10 relative.
    assert!(worst < 1e-10, "{worst:e}");
}

/// The speed in [lo, hi] where `f` changes sign, by bisection to 1e-12.
fn root(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo);
    assert!(flo * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    while hi - lo > 1e-12 {
        let mid = 0.5 * (lo + hi);
        if f(mid) * flo > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn weave_and_capsize_speeds_match_the_paper() {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let max_re = |v: f64, oscillatory: bool| {
        let (a, _) = bike.lean_steer_model(v).unwrap();
        eigenvalues(&a)
            .iter()
            .filter(|e| (e.im.abs() > 1e-9) == oscillatory)
            .map(|e| e.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    // Weave: the oscillatory pair becomes stable; capsize: the real
    // capsize mode becomes unstable.
    let weave = root(4.0, 4.5, |v| max_re(v, true));
    let capsize = root(5.5, 6.5, |v| max_re(v, false));
    println!(
        "weave speed {weave:.11} m/s (paper 4.29238253634), capsize speed {capsize:.11} m/s (paper 6.02426201539)"
    );
    assert!((weave - 4.29238253634).abs() < 1e-9, "{weave}");
    assert!((capsize - 6.02426201539).abs() < 1e-9, "{capsize}");
}

/// Lean angle of the rear frame (the roll of a yaw-roll-pitch sequence):
/// sin φ = the body y axis's downward (z) component.
fn lean(y: &[f64]) -> f64 {
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        y[3], y[4], y[5], y[6],
    ));
    (q * nalgebra::Vector3::y()).z.asin()
}

/// Runs the nonlinear bicycle from a lean-rate kick (rad/s), returns the largest
/// |lean| in the first and last seconds and the energy drift.
fn run(v: f64, lean_rate: f64, duration: f64) -> (f64, f64, f64, f64) {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let y0 = bike.state(v, 0.0, 0.0, lean_rate, 0.0).unwrap();
    let mut system = ConstrainedSystem::new(bike.model(), bike.constraints()).unwrap();
    let e0 = system.energy(0.0, &y0).unwrap();
    let mut projector = system.projector().unwrap();
    let opts = Rk45Options::with_tol(Tolerances {
        rtol: 1e-10,
        atol: 1e-12.into(),
    });
    let mut stepper = Rk45::new(y0.len(), opts).unwrap();
    let times: Vec<f64> = (1..=(duration * 100.0) as usize)
        .map(|i| i as f64 * 0.01)
        .collect();
    let sol = Integrator::new()
        .output(Output::Times(times))
        .post_step(|t, y| {
            projector.project(t, y)?;
            Ok(PostStep::Modified)
        })
        .run(&mut system, &mut stepper, 0.0, &y0, duration)
        .unwrap();
    let (mut first, mut last, mut drift) = (0.0f64, 0.0f64, 0.0f64);
    for (t, y) in sol.iter() {
        if t <= 1.0 {
            first = first.max(lean(y).abs());
        }
        if t > duration - 1.0 {
            last = last.max(lean(y).abs());
        }
        drift = drift.max((system.energy(t, y).unwrap() - e0).abs());
    }
    (first, last, drift, e0)
}

#[test]
fn nonlinear_bicycle_is_self_stable_at_5_m_s() {
    let (first, last, drift, e0) = run(5.0, 0.5, 10.0);
    println!(
        "v = 5 m/s: max |lean| {first:e} rad in the first second, {last:e} in the 10th; |ΔE| {drift:e} J of {e0} J"
    );
    // Slowest mode at 5 m/s: −0.32 1/s: over 9 s the lean shrinks ~20x.
    assert!(last < 0.1 * first, "{first} -> {last}");
    assert!(drift < 1e-7 * e0.abs(), "energy drift {drift:e}");
}

#[test]
fn nonlinear_bicycle_weaves_unstably_at_3_m_s() {
    // The weave's eigenvalues at 3 m/s are 1.71 ± 2.32i: a kick of
    // 1e-3 rad/s grows ~e^(1.7 t) (the bicycle falls over after ~5 s);
    // over 4 s the lean must grow at least 20x.
    let (first, last, drift, e0) = run(3.0, 1e-3, 4.0);
    println!(
        "v = 3 m/s: max |lean| {first:e} rad in the first second, {last:e} in the 4th; |ΔE| {drift:e} J of {e0} J"
    );
    assert!(last > 20.0 * first, "{first} -> {last}");
    assert!(drift < 1e-7 * e0.abs(), "energy drift {drift:e}");
}

#[test]
fn eigenvalues_over_the_speed_range_match_those_of_the_paper_matrices() {
    // The paper's matrices give the exact linearized A(v); ours comes from
    // differentiating the nonlinear model. Away from v ~ 0.7 m/s (where two
    // real eigenvalues meet and eigenvalues are ill-conditioned) they must
    // agree to 1e-8 relative (the target); measured ~1e-12.
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let [m, c1, k0, k2] = paper();
    let minv = m.try_inverse().unwrap();
    let mut worst = 0.0f64;
    for i in 2..=20 {
        let v = 0.5 * i as f64;
        let (a, _) = bike.lean_steer_model(v).unwrap();
        let k = -minv * (k0 * 9.81 + k2 * (v * v));
        let c = -minv * c1 * v;
        let mut ap = Matrix4::zeros();
        ap[(0, 2)] = 1.0;
        ap[(1, 3)] = 1.0;
        ap.fixed_view_mut::<2, 2>(2, 0).copy_from(&k);
        ap.fixed_view_mut::<2, 2>(2, 2).copy_from(&c);
        for (e, p) in eigenvalues(&a).iter().zip(eigenvalues(&ap)) {
            worst = worst.max((e - p).norm() / p.norm());
        }
    }
    println!(
        "eigenvalues for v in [1, 10]: largest relative difference to the paper's matrices {worst:e}"
    );
    assert!(worst < 1e-10, "{worst:e}");
}
