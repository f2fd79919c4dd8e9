//! The rate of a spatial inertia carried by a moving body,
//! `İ = v ×* I − I (v ×ᵐ)`, in nine numbers instead of a 6 x 6 matrix.
//!
//! With `I = [[J, [h]×], [−[h]×, m 1]]` (rotational inertia J about O',
//! first moment h = m c) and the twist `v = (ω, u)`, the mass does not
//! change, so
//!
//! ```text
//! İ = [[ J̇, [ḣ]× ], [ −[ḣ]×, 0 ]],   ḣ = m u + ω × h,
//! J̇ = [ω]× J − J [ω]× − (h uᵀ + u hᵀ) + 2 (u · h) 1   (symmetric),
//! ```
//!
//! (the blocks of the product, with `[a]×[b]× − [b]×[a]× = [a × b]×` and
//! `[a]×[b]× = b aᵀ − (a · b) 1`). Subtree sums add the nine numbers, and
//! `İ x` costs 9 + 12 multiply-adds against 36 for the matrix.

use nalgebra::{Matrix3, Vector3};

use super::spatial::{Force, Inertia, Motion, mat_vec};

/// `İ` of one body or the sum over a subtree (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InertiaRate {
    /// `J̇`, exactly symmetric.
    pub rot: Matrix3<f64>,
    /// `ḣ`, the rate of the first moment.
    pub first_moment: Vector3<f64>,
}

impl InertiaRate {
    pub const ZERO: InertiaRate = InertiaRate {
        rot: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        first_moment: Vector3::new(0.0, 0.0, 0.0),
    };

    /// The rate of `i` carried by the twist `v`.
    #[inline(always)]
    pub fn of(i: &Inertia, v: &Motion) -> InertiaRate {
        let (w, u, h) = (&v.ang, &v.lin, &i.first_moment);
        // P = [ω]× J, column by column; J [ω]× = −Pᵀ as J is symmetric.
        let p = Matrix3::from_columns(&[
            w.cross(&i.rot.column(0).into_owned()),
            w.cross(&i.rot.column(1).into_owned()),
            w.cross(&i.rot.column(2).into_owned()),
        ]);
        let two_uh = 2.0 * u.dot(h);
        let mut rot = Matrix3::zeros();
        for c in 0..3 {
            for r in 0..3 {
                rot[(r, c)] = (p[(r, c)] + p[(c, r)]) - (h[r] * u[c] + u[r] * h[c]);
            }
            rot[(c, c)] += two_uh;
        }
        InertiaRate {
            rot,
            first_moment: u * i.mass + w.cross(h),
        }
    }

    /// `İ x`: `(J̇ x_ang + ḣ × x_lin, −ḣ × x_ang)`.
    #[inline(always)]
    pub fn apply(&self, x: &Motion) -> Force {
        let h = &self.first_moment;
        Force {
            ang: mat_vec(&self.rot, &x.ang) + h.cross(&x.lin),
            lin: -h.cross(&x.ang),
        }
    }
}

impl std::ops::AddAssign for InertiaRate {
    #[inline(always)]
    fn add_assign(&mut self, other: InertiaRate) {
        self.rot += other.rot;
        self.first_moment += other.first_moment;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix6, Vector6};

    fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
    }

    /// The 6 x 6 matrices of the spatial algebra, formed entry by entry.
    fn inertia_matrix(i: &Inertia) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let hx = skew(&i.first_moment);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&i.rot);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-hx));
        x.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * i.mass));
        x
    }

    fn cross_motion_matrix(v: &Motion) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&v.ang));
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&v.lin));
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&skew(&v.ang));
        x
    }

    fn sample(seed: u64) -> (Inertia, Motion, Motion) {
        let mut unit = crate::math::test_sequence(seed);
        let mut v3 = |s: f64| Vector3::new(unit() - 0.5, unit() - 0.5, unit() - 0.5) * s;
        let c = v3(3.0);
        let a = Matrix3::from_columns(&[v3(1.0), v3(1.0), v3(1.0)]);
        let i_c = a * a.transpose() + Matrix3::identity() * 0.1;
        let inertia = Inertia::from_body(2.5, &c, &i_c);
        let v = Motion {
            ang: v3(4.0),
            lin: v3(20.0),
        };
        let x = Motion {
            ang: v3(1.0),
            lin: v3(1.0),
        };
        (inertia, v, x)
    }

    fn six(m: &Motion) -> Vector6<f64> {
        Vector6::new(m.ang.x, m.ang.y, m.ang.z, m.lin.x, m.lin.y, m.lin.z)
    }

    /// Against `v ×* I − I (v ×ᵐ)` from the matrices (`v ×* = −(v ×ᵐ)ᵀ`).
    #[test]
    fn agrees_with_the_matrix_product() {
        for seed in 1..50 {
            let (i, v, x) = sample(seed);
            let (im, vx) = (inertia_matrix(&i), cross_motion_matrix(&v));
            let expected = -vx.transpose() * im - im * vx;
            let rate = InertiaRate::of(&i, &v);
            let y = rate.apply(&x);
            let want = expected * six(&x);
            let scale = expected.amax() * six(&x).amax();
            let got = Vector6::new(y.ang.x, y.ang.y, y.ang.z, y.lin.x, y.lin.y, y.lin.z);
            assert!(
                (got - want).amax() <= 1e-14 * scale,
                "seed {seed}: {got} vs {want}"
            );
            assert_eq!(rate.rot, rate.rot.transpose(), "seed {seed}: J̇ symmetric");
        }
    }

    /// Subtree sums: the rate of a sum is the sum of the rates (each
    /// body with its own twist), as the sweep accumulates them.
    #[test]
    fn sums_add() {
        let (i1, v1, x) = sample(3);
        let (i2, v2, _) = sample(4);
        let mut sum = InertiaRate::of(&i1, &v1);
        sum += InertiaRate::of(&i2, &v2);
        let (m1, m2) = (inertia_matrix(&i1), inertia_matrix(&i2));
        let (x1, x2) = (cross_motion_matrix(&v1), cross_motion_matrix(&v2));
        let expected = (-x1.transpose() * m1 - m1 * x1) + (-x2.transpose() * m2 - m2 * x2);
        let y = sum.apply(&x);
        let got = Vector6::new(y.ang.x, y.ang.y, y.ang.z, y.lin.x, y.lin.y, y.lin.z);
        let want = expected * six(&x);
        assert!((got - want).amax() <= 1e-14 * expected.amax() * six(&x).amax());
        let mut zero = InertiaRate::ZERO;
        zero += InertiaRate::of(&i1, &v1);
        assert_eq!(zero, InertiaRate::of(&i1, &v1));
    }
}
