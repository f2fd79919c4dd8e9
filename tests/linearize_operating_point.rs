//! Linearization away from equilibrium: a double compound pendulum at an
//! operating point with non-zero angles and rates, where g(x₀, 0) ≠ 0 (so
//! `B = g(x₀, e_k) − g(x₀, 0)` differs from `g(x₀, e_k) + g(x₀, 0)`) and the
//! velocity-product terms enter `A`. The reference is the pendulum's
//! Lagrange equations written out by hand, `M(θ) θ̈ + c(θ, θ̇) + G(θ) = τ`,
//! with `B = [0; M⁻¹]` in closed form and `A` by a Richardson-extrapolated
//! central difference of those hand-written equations. Also: the
//! finite-difference step is refused outside (0, 1) with a typed error.

use kane::constraints::ConstraintSet;
use kane::linearize::{LinearModel, Linearizer};
use kane::{Body, Error, EvalError, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Matrix2, Matrix3, Vector2, Vector3};

const G: f64 = 9.81;
// Link 1: mass, pivot to mass centre, length (pivot to pivot), central Izz.
const M1: f64 = 1.7;
const D1: f64 = 0.35;
const L1: f64 = 0.8;
const J1: f64 = 0.09;
// Link 2: mass, pivot to mass centre, central Izz.
const M2: f64 = 1.1;
const D2: f64 = 0.45;
const J2: f64 = 0.05;

/// Two links hinged about z, the second at (L1, 0, 0) of the first, gravity
/// along −y; θ2 is relative to link 1.
fn double_pendulum() -> Model {
    let link = |name: &str, m: f64, d: f64, j: f64| {
        Body::new(
            name,
            m,
            Vector3::new(d, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.2 * j, 0.9 * j, j)),
        )
        .unwrap()
    };
    let mut mb = ModelBuilder::new();
    let a = mb
        .add_body(
            link("upper", M1, D1, J1),
            Parent::Ground,
            Joint::revolute("shoulder", Vector3::z()),
        )
        .unwrap();
    mb.add_body(
        link("lower", M2, D2, J2),
        a,
        Joint::revolute("elbow", Vector3::z())
            .with_parent_placement(Isometry3::translation(L1, 0.0, 0.0)),
    )
    .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -G, 0.0),
    });
    mb.build().unwrap()
}

/// The mass matrix of the hand-written Lagrange equations.
fn mass_matrix(th: &Vector2<f64>) -> Matrix2<f64> {
    let p1 = J1 + M1 * D1 * D1;
    let p2 = J2 + M2 * D2 * D2;
    let k = M2 * L1 * D2 * th.y.cos();
    Matrix2::new(p1 + p2 + M2 * L1 * L1 + 2.0 * k, p2 + k, p2 + k, p2)
}

/// (θ̇, θ̈) from `M θ̈ = τ − c − G`, with
/// `c = h (−(2 ω1 ω2 + ω2²), ω1²)`, `h = m2 l1 d2 sin θ2`, and
/// `G = g ((m1 d1 + m2 l1) cos θ1 + m2 d2 cos(θ1 + θ2), m2 d2 cos(θ1 + θ2))`.
fn rates(x: &[f64; 4], tau: &Vector2<f64>) -> [f64; 4] {
    let th = Vector2::new(x[0], x[1]);
    let w = Vector2::new(x[2], x[3]);
    let h = M2 * L1 * D2 * th.y.sin();
    let c = Vector2::new(-h * (2.0 * w.x * w.y + w.y * w.y), h * w.x * w.x);
    let c12 = (th.x + th.y).cos();
    let grav = Vector2::new(
        G * ((M1 * D1 + M2 * L1) * th.x.cos() + M2 * D2 * c12),
        G * M2 * D2 * c12,
    );
    let acc = mass_matrix(&th).try_inverse().unwrap() * (tau - c - grav);
    [w.x, w.y, acc.x, acc.y]
}

/// ∂g/∂x of the hand-written equations: central differences at h, h/2,
/// h/4, extrapolated twice (truncation O(h⁶)).
fn reference_a(x0: &[f64; 4]) -> [[f64; 4]; 4] {
    let zero = Vector2::zeros();
    let diff = |j: usize, h: f64| {
        let (mut p, mut m) = (*x0, *x0);
        p[j] += h;
        m[j] -= h;
        let (gp, gm) = (rates(&p, &zero), rates(&m, &zero));
        [0, 1, 2, 3].map(|i| (gp[i] - gm[i]) / (2.0 * h))
    };
    // Column j: d/dx_j of every rate.
    let columns = [0, 1, 2, 3].map(|j| {
        let h = 1e-2;
        let (d1, d2, d4) = (diff(j, h), diff(j, h / 2.0), diff(j, h / 4.0));
        [0, 1, 2, 3].map(|i| {
            let r1 = (4.0 * d2[i] - d1[i]) / 3.0;
            let r2 = (4.0 * d4[i] - d2[i]) / 3.0;
            (16.0 * r2 - r1) / 15.0
        })
    });
    std::array::from_fn(|i| std::array::from_fn(|j| columns[j][i]))
}

/// The operating point: neither angle nor rate zero, far from equilibrium.
const Q0: [f64; 2] = [0.7, -0.4];
const U0: [f64; 2] = [1.3, -0.8];

fn linearize(model: &Model, step: Option<f64>) -> Result<LinearModel, Error> {
    let set = ConstraintSet::new(model, vec![]).unwrap();
    let mut lin = Linearizer::new(model, &set)?.inputs(&[0, 1]);
    if let Some(s) = step {
        lin = lin.step(s);
    }
    lin.linearize(0.0, &Q0, &U0)
}

#[test]
fn input_matrix_away_from_equilibrium_is_the_inverse_mass_matrix() {
    // Catches B formed as g(x₀, e_k) + g(x₀, 0): here g(x₀, 0) has entries
    // of several rad/s², B of about 1/(kg m²).
    let model = double_pendulum();
    let x0 = [Q0[0], Q0[1], U0[0], U0[1]];
    let g0 = rates(&x0, &Vector2::zeros());
    assert!(g0.iter().all(|g| g.abs() > 0.5), "{g0:?}");
    let lm = linearize(&model, None).unwrap();
    assert_eq!(lm.coordinates, vec![0, 1]);
    assert_eq!(lm.speeds, vec![0, 1]);
    let m_inv = mass_matrix(&Vector2::new(Q0[0], Q0[1]))
        .try_inverse()
        .unwrap();
    for k in 0..2 {
        for i in 0..2 {
            assert!(lm.b[(i, k)].abs() < 1e-14, "B[{i},{k}] = {}", lm.b[(i, k)]);
            let (got, want) = (lm.b[(2 + i, k)], m_inv[(i, k)]);
            assert!(
                (got - want).abs() < 1e-12 * m_inv.abs().max(),
                "B[{},{k}] = {got} vs M⁻¹ {want}",
                2 + i
            );
        }
    }
}

#[test]
fn state_matrix_away_from_equilibrium_matches_the_hand_written_equations() {
    // The rate columns carry the Coriolis terms (zero at rest), the angle
    // columns the gravity and mass-matrix derivatives at θ ≠ 0.
    let model = double_pendulum();
    let x0 = [Q0[0], Q0[1], U0[0], U0[1]];
    let want = reference_a(&x0);
    let lm = linearize(&model, None).unwrap();
    let scale = want.iter().flatten().fold(0.0f64, |m, a| m.max(a.abs()));
    for (i, row) in want.iter().enumerate() {
        for (j, w) in row.iter().enumerate() {
            let got = lm.a[(i, j)];
            assert!(
                (got - w).abs() < 1e-9 * scale,
                "A[{i},{j}] = {got} vs {w} (scale {scale})"
            );
        }
    }
    // Velocity-dependent entries are present: ∂θ̈/∂θ̇ ≠ 0 at these rates.
    assert!(want[2][2].abs() > 0.1 && want[3][2].abs() > 0.1, "{want:?}");
}

#[test]
fn step_outside_the_open_unit_interval_is_refused_by_name() {
    // Catches `step > 0.0` loosened to `>=`: a zero step would divide 0 by 0.
    let model = double_pendulum();
    for step in [0.0, -0.0, -1e-3, 1.0, 2.0, f64::NAN, f64::INFINITY] {
        match linearize(&model, Some(step)) {
            Err(Error::Eval(EvalError::InvalidParameter { name, value, .. })) => {
                assert_eq!(name, "step");
                assert!(value.to_bits() == step.to_bits(), "{value} vs {step}");
            }
            other => panic!("step {step}: expected InvalidParameter, got {other:?}"),
        }
    }
    // A small positive step is accepted (and gives finite matrices).
    let tiny = linearize(&model, Some(1e-4)).unwrap();
    assert!(tiny.a.iter().chain(tiny.b.iter()).all(|x| x.is_finite()));
}

#[test]
fn hanging_double_pendulum_has_the_normal_mode_frequencies() {
    // About the hanging equilibrium (θ1 = −π/2, θ2 = 0) the modes solve
    // det(K − ω² M) = 0 with the stiffness K = ∂G/∂θ there,
    // K = g [[m1 d1 + m2 l1 + m2 d2, m2 d2], [m2 d2, m2 d2]]: four
    // eigenvalues ±iω1, ±iω2. Catches `eigenvalues` returning nothing (the
    // other tests zip over it).
    let model = double_pendulum();
    let set = ConstraintSet::new(&model, vec![]).unwrap();
    let th = Vector2::new(-std::f64::consts::FRAC_PI_2, 0.0);
    let lm = Linearizer::new(&model, &set)
        .unwrap()
        .linearize(0.0, &[th.x, th.y], &[0.0, 0.0])
        .unwrap();
    let m = mass_matrix(&th);
    let k = Matrix2::new(
        G * (M1 * D1 + M2 * L1 + M2 * D2),
        G * M2 * D2,
        G * M2 * D2,
        G * M2 * D2,
    );
    // det(K − λ M) = a λ² + b λ + c.
    let a = m.determinant();
    let b = -(k[(0, 0)] * m[(1, 1)] + k[(1, 1)] * m[(0, 0)] - 2.0 * k[(0, 1)] * m[(0, 1)]);
    let c = k.determinant();
    let disc = (b * b - 4.0 * a * c).sqrt();
    let (slow, fast) = (
        ((-b - disc) / (2.0 * a)).sqrt(),
        ((-b + disc) / (2.0 * a)).sqrt(),
    );
    let ev = lm.eigenvalues();
    assert_eq!(ev.len(), 4, "{ev:?}");
    // Sorted by real part (all ≈ 0), then imaginary part.
    let mut im: Vec<f64> = ev.iter().map(|e| e.im).collect();
    im.sort_by(f64::total_cmp);
    for (got, want) in im.iter().zip([-fast, -slow, slow, fast]) {
        assert!(
            (got - want).abs() < 1e-9 * fast,
            "{ev:?} vs ±{slow}, ±{fast}"
        );
    }
    assert!(ev.iter().all(|e| e.re.abs() < 1e-9 * fast), "{ev:?}");
}

#[test]
fn eigenvalues_away_from_equilibrium_are_those_of_the_reference_state_matrix() {
    let model = double_pendulum();
    let x0 = [Q0[0], Q0[1], U0[0], U0[1]];
    let want = reference_a(&x0);
    let want = nalgebra::Matrix4::from_fn(|i, j| want[i][j]).complex_eigenvalues();
    let mut want: Vec<_> = want.iter().copied().collect();
    want.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    let got = linearize(&model, None).unwrap().eigenvalues();
    assert_eq!(got.len(), 4);
    let scale = want.iter().fold(0.0f64, |m, e| m.max(e.norm()));
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).norm() < 1e-8 * scale, "{got:?} vs {want:?}");
    }
}
