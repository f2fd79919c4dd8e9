//! A reference for the tests: the kernel's equations run in double-double
//! arithmetic (about 32 significant digits, Dekker 1971; Hida, Li and
//! Bailey 2001) on the model's own `f64` data. Its du/dt is the
//! model's exact du/dt to about 1e-30 times the condition of M, so it
//! measures how far each `f64` formulation (the generic core's and the
//! generated code's) is from the exact result, which two formulations'
//! difference alone cannot say. Exact, that is, for the kernel's
//! constants: a prescribed motion's `amplitude · ω` and `amplitude · ω²`
//! are folded in `f64` (one and two roundings), and so is the sum of
//! several uniform-gravity elements (none of the models here has two).
//! Because the reference is the generator's own kernel, a modelling error
//! common to it and the generated code would not show against it; the
//! tests therefore also hold the generic core, an independent
//! formulation, to the reference.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::real::Real;

/// `hi + lo` with `|lo| <= ulp(hi) / 2`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dd {
    pub hi: f64,
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    const fn new(hi: f64, lo: f64) -> Dd {
        Dd { hi, lo }
    }

    fn from_parts(hi: f64, lo: f64) -> Dd {
        let (hi, lo) = quick_two_sum(hi, lo);
        Dd { hi, lo }
    }

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// `sin` and `cos` of `x`: `x − k π/2` reduced to `|r| <= π/4` with a
    /// triple-double π/2, then Taylor series to below 1e-33.
    fn sin_cos(self) -> (Dd, Dd) {
        // π/2 to 159 bits (three doubles; the tails from a 60-digit
        // Machin sum in Python's `decimal`).
        const PIO2: [f64; 3] = [
            std::f64::consts::FRAC_PI_2,
            6.123233995736766e-17,
            -1.4973849048591698e-33,
        ];
        let k = (self.to_f64() / PIO2[0]).round();
        let r = self
            - Dd::c(k) * Dd::c(PIO2[0])
            - Dd::c(k) * Dd::new(PIO2[1], 0.0)
            - Dd::c(k) * Dd::new(PIO2[2], 0.0);
        let r2 = r * r;
        let (mut s, mut c) = (r, Dd::c(1.0));
        let (mut term_s, mut term_c) = (r, Dd::c(1.0));
        for n in 1..40 {
            let n = n as f64;
            term_s = -(term_s * r2) / Dd::c((2.0 * n) * (2.0 * n + 1.0));
            term_c = -(term_c * r2) / Dd::c((2.0 * n - 1.0) * (2.0 * n));
            s = s + term_s;
            c = c + term_c;
            if term_s.hi.abs() < 1e-34 && term_c.hi.abs() < 1e-34 {
                break;
            }
        }
        match (k as i64).rem_euclid(4) {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, y: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, y.hi);
        let (t, f) = two_sum(self.lo, y.lo);
        let (s, e) = quick_two_sum(s, e + t);
        Dd::from_parts(s, e + f)
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd::new(-self.hi, -self.lo)
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, y: Dd) -> Dd {
        self + (-y)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, y: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, y.hi);
        Dd::from_parts(p, e + (self.hi * y.lo + self.lo * y.hi))
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, y: Dd) -> Dd {
        let q1 = self.hi / y.hi;
        let r = self - Dd::c(q1) * y;
        let q2 = r.hi / y.hi;
        let r = r - Dd::c(q2) * y;
        let q3 = r.hi / y.hi;
        Dd::from_parts(q1, q2) + Dd::c(q3)
    }
}

impl Real for Dd {
    fn c(x: f64) -> Dd {
        Dd::new(x, 0.0)
    }
    fn sin(self) -> Dd {
        self.sin_cos().0
    }
    fn cos(self) -> Dd {
        self.sin_cos().1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codegen::kernel;
    use crate::codegen::plan::Plan;
    use crate::{ForwardDynamics, Model, Workspace};

    /// The arithmetic and the series hold 30 digits where the answer is
    /// known: `(1/3)·3 = 1`, `sin² + cos² = 1`, `sin(π/6) = 1/2` from the
    /// double-double π, and `sin 1` against a 60-digit sum.
    #[test]
    fn thirty_digits_where_the_answer_is_known() {
        let third = Dd::c(1.0) / Dd::c(3.0);
        let one = third * Dd::c(3.0) - Dd::c(1.0);
        assert!(one.to_f64().abs() < 1e-31, "{one:?}");
        for x in [
            -7.3, -2.0, -0.3, 0.0, 0.7, 1.6, 3.2, 4.9, 9.99, 17.3, 20.0, 100.0,
        ] {
            let (s, c) = Dd::c(x).sin_cos();
            let unit = s * s + c * c - Dd::c(1.0);
            assert!(unit.to_f64().abs() < 1e-30, "{x}: {unit:?}");
            assert!((s.hi - x.sin()).abs() <= 2.3e-16 * (1.0 + x.sin().abs()));
        }
        let pi = Dd::new(std::f64::consts::PI, 1.2246467991473532e-16);
        let half = (pi / Dd::c(6.0)).sin() - Dd::c(0.5);
        assert!(half.to_f64().abs() < 1e-31, "{half:?}");
        // sin 1 = 0.8414709848078965 + 1.776845092935536e-18 (60-digit
        // Taylor sum in Python's `decimal`).
        let s1 = Dd::c(1.0).sin() - Dd::new(0.8414709848078965, 1.776845092935536e-18);
        assert!(s1.to_f64().abs() < 1e-32, "{s1:?}");
    }

    /// `max_i |a_i − b_i| / max(|b|_∞, 1)`, as the integration tests measure.
    fn rel_err(a: &[f64], b: &[f64]) -> f64 {
        let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            / scale
    }

    /// The largest errors over 1,000 random states against the
    /// double-double du/dt (relative, [`rel_err`]).
    #[derive(Debug)]
    struct Errors {
        generated: f64,
        mass_matrix: f64,
        articulated_body: f64,
        /// Generated against `Model::udot` (what the agreement tests measure).
        gap: f64,
    }

    impl Errors {
        fn core(&self) -> f64 {
            self.mass_matrix.max(self.articulated_body)
        }
    }

    /// A random state as `tests/codegen/agreement.rs` draws them: q from
    /// neutral ± 0.8, u in (−1, 1), t in (0, 10).
    fn random_state(model: &Model, unit: &mut impl FnMut() -> f64) -> (f64, Vec<f64>, Vec<f64>) {
        let q = model
            .neutral_q()
            .iter()
            .map(|x| x + 1.6 * unit() - 0.8)
            .collect();
        let u = (0..model.nu()).map(|_| 2.0 * unit() - 1.0).collect();
        (10.0 * unit(), q, u)
    }

    /// The double-double value of each entry.
    fn lift(x: &[f64]) -> Vec<Dd> {
        x.iter().map(|&v| Dd::c(v)).collect()
    }

    /// Over 1,000 random states ([`random_state`]).
    fn errors(model: &Model, name: &str) -> Errors {
        let code = crate::codegen::generate(model, name).unwrap();
        let plan = Plan::new(model).unwrap();
        let mm = model
            .clone()
            .with_forward_dynamics(ForwardDynamics::MassMatrix);
        let ab = model
            .clone()
            .with_forward_dynamics(ForwardDynamics::ArticulatedBody);
        let (mut ws, mut wm, mut wa) = (
            Workspace::new(model),
            Workspace::new(&mm),
            Workspace::new(&ab),
        );
        let mut unit = crate::math::test_sequence(7);
        let nu = model.nu();
        let (mut core, mut a_mm, mut a_ab, mut generated) =
            (vec![0.0; nu], vec![0.0; nu], vec![0.0; nu], vec![0.0; nu]);
        let mut e = Errors {
            generated: 0.0,
            mass_matrix: 0.0,
            articulated_body: 0.0,
            gap: 0.0,
        };
        for _ in 0..1000 {
            let (t, q, u) = random_state(model, &mut unit);
            let exact: Vec<f64> = kernel::evaluate(&plan, Dd::c(t), &lift(&q), &lift(&u))
                .udot
                .iter()
                .map(|x| x.to_f64())
                .collect();
            code.interpret(t, &q, &u, &mut generated).unwrap();
            model.udot(&mut ws, t, &q, &u, &mut core).unwrap();
            mm.udot(&mut wm, t, &q, &u, &mut a_mm).unwrap();
            ab.udot(&mut wa, t, &q, &u, &mut a_ab).unwrap();
            e.generated = e.generated.max(rel_err(&generated, &exact));
            e.mass_matrix = e.mass_matrix.max(rel_err(&a_mm, &exact));
            e.articulated_body = e.articulated_body.max(rel_err(&a_ab, &exact));
            e.gap = e.gap.max(rel_err(&generated, &core));
        }
        println!(
            "{name}: error against the double-double du/dt: generated {:.2e}, core {:.2e} (mass matrix) and {:.2e} (articulated body); generated − Model::udot {:.2e}",
            e.generated, e.mass_matrix, e.articulated_body, e.gap
        );
        e
    }

    /// Where M is well conditioned the generated du/dt is the exact one to
    /// 1e-14 (the bicycle: 2.4e-15, while the core's two paths are 1.6e-14
    /// and 2.0e-14 from it: their difference from the generated code is
    /// theirs). On the 12-link chain, the floating tree and the Panda it is
    /// no further from the exact du/dt than the core's less accurate path
    /// (measured 0.99, 0.62 and 0.76 times it; against the nearer path
    /// 1.37, 0.63 and 0.79).
    fn check(e: &Errors, name: &str, well_conditioned: bool) {
        if well_conditioned {
            assert!(e.generated <= 1e-14, "{name}: {e:?}");
            // The core near the reference too: the reference is not a
            // different model (measured up to 2.0e-14, the bicycle).
            assert!(e.core() <= 5e-14, "{name}: {e:?}");
        }
        assert!(e.generated <= e.core().max(1e-14), "{name}: {e:?}");
    }

    #[test]
    fn as_accurate_as_the_core_against_a_double_double_reference() {
        let robot = crate::models::space_robot::SpaceRobot::new(&Default::default()).unwrap();
        check(&errors(robot.model(), "space_robot"), "space_robot", true);
        let chain = crate::models::chain::prescribed_chain(6).unwrap();
        check(
            &errors(&chain, "prescribed_chain"),
            "prescribed_chain",
            true,
        );
        let b = crate::models::bicycle::WhippleBicycle::new(&Default::default()).unwrap();
        check(&errors(b.model(), "bicycle"), "bicycle", true);
        let chain = crate::models::chain::chain(12).unwrap();
        check(&errors(&chain, "chain12"), "chain12", false);
        let tree = crate::models::floating_tree::floating_tree(3, 3).unwrap();
        check(&errors(&tree, "floating_tree"), "floating_tree", false);
    }

    /// The Panda with its joints' viscous damping and gravity, as in
    /// `tests/codegen/agreement.rs`.
    #[cfg(feature = "urdf")]
    fn panda() -> Model {
        let mut b = crate::urdf::load_file(
            format!(
                "{}/tests/data/urdf/panda/panda.urdf",
                env!("CARGO_MANIFEST_DIR")
            ),
            &crate::urdf::UrdfOptions::default()
                .with_joint_dynamics(crate::urdf::JointDynamics::ViscousDamping)
                .with_mimic(crate::urdf::MimicJoints::Independent),
        )
        .unwrap()
        .into_builder()
        .unwrap();
        b.add_force(crate::UniformGravity {
            acceleration: nalgebra::Vector3::new(0.0, 0.0, -9.81),
        });
        b.build().unwrap()
    }

    /// 2.1e-14 from the exact du/dt, against 2.6e-14 (mass matrix) and
    /// 2.8e-14 for the core; 6.7e-14 when the reference point was the
    /// ground's origin (see the next test).
    #[cfg(feature = "urdf")]
    #[test]
    fn panda_as_accurate_as_the_core_against_a_double_double_reference() {
        check(&errors(&panda(), "panda_damped"), "panda_damped", false);
    }

    /// Where the Panda's error comes from, against the double-double
    /// evaluation at the 1,000 states of [`errors`]: the `f64` mass matrix
    /// (entry by entry relative to `sqrt(M_ii M_jj)`: 3.0e-14 at most, the
    /// wrist's diagonal; 8.2e-14 when the reference point was the ground's
    /// origin, 0.33 m below the first joint) and the `f64` factorization
    /// and solve, which with `M` and `F − C` correctly rounded is 7.7e-15
    /// from the exact du/dt. The core's dense Cholesky of the same rounded
    /// equations is 5.0e-15 from it, and the two solutions are up to
    /// 1.1e-14 apart (measured; asserted above 5e-15): two correct `f64`
    /// solves of the same correctly rounded equations differ by about
    /// 1e-14 on the Panda.
    #[cfg(feature = "urdf")]
    #[test]
    fn panda_mass_matrix_and_solve_to_round_off() {
        let model = panda();
        let plan = Plan::new(&model).unwrap();
        let mut unit = crate::math::test_sequence(7);
        let nu = model.nu();
        let (mut m_err, mut solve_err) = (0.0f64, 0.0f64);
        let (mut core_solve_err, mut solve_gap) = (0.0f64, 0.0f64);
        for _ in 0..1000 {
            let (t, q, u) = random_state(&model, &mut unit);
            let exact = kernel::evaluate(&plan, Dd::c(t), &lift(&q), &lift(&u));
            let approx = kernel::evaluate(&plan, t, &q, &u);
            let m = &exact.mass_matrix;
            for r in 0..nu {
                for s in 0..=r {
                    let scale = (m[r][r].to_f64() * m[s][s].to_f64()).sqrt();
                    let e = (Dd::c(approx.mass_matrix[r][s]) - m[r][s]).to_f64();
                    m_err = m_err.max(e.abs() / scale);
                }
            }
            let rounded = |x: &[Dd]| x.iter().map(|v| v.to_f64()).collect::<Vec<_>>();
            let (udot, _) = crate::codegen::ltdl::solve_tree_ltdl(
                &plan.speed_parent,
                m.iter().map(|row| rounded(row)).collect(),
                rounded(&exact.forces),
            );
            solve_err = solve_err.max(rel_err(&udot, &rounded(&exact.udot)));
            // The core's 9-speed solve (dense Cholesky from the root) of the
            // same rounded equations.
            assert_eq!(nu, 9, "the dense solve below is for 9 speeds");
            let mut dense = [0.0; 81];
            for r in 0..nu {
                for s in 0..=r {
                    dense[r * nu + s] = m[r][s].to_f64();
                }
            }
            let mut x = rounded(&exact.forces);
            crate::math::cholesky_fixed::solve_fixed::<9>(&dense, &mut x).unwrap();
            core_solve_err = core_solve_err.max(rel_err(&x, &rounded(&exact.udot)));
            solve_gap = solve_gap.max(rel_err(&udot, &x));
        }
        println!(
            "panda: mass matrix {m_err:.2e} from exact; the solve of the rounded equations {solve_err:.2e}, the core's dense Cholesky's {core_solve_err:.2e}, the two apart by {solve_gap:.2e}"
        );
        assert!(m_err <= 4e-14, "mass matrix {m_err:e}");
        assert!(solve_err <= 1e-14, "solve {solve_err:e}");
        assert!(core_solve_err <= 1e-14, "core's solve {core_solve_err:e}");
        assert!(solve_gap > 5e-15, "the two solves {solve_gap:e} apart");
        // Not below round-off either: the measurement sees the f64 error.
        assert!(
            m_err > 1e-15 && solve_err > 1e-16,
            "{m_err:e} {solve_err:e}"
        );
    }
}
