//! Articulated-body inertia: a symmetric 6x6 spatial inertia that is no
//! longer the inertia of one rigid body (Featherstone, *Rigid Body Dynamics
//! Algorithms*, 2008, §7.1), in the world-aligned components about O' of
//! [`crate::math::spatial`].
//!
//! Stored as three 3x3 blocks, `f = [A B; Bᵀ C] v`: `n = A ω + B v_O'`,
//! `f = Bᵀ ω + C v_O'`, with `A` and `C` symmetric. A rigid body's
//! [`Inertia`] is the special case `A = J_O'`, `B = [h]×`, `C = m 1`.

use nalgebra::{Matrix3, Vector3};

use crate::math::spatial::{Force, Inertia, Motion, mat_vec};

/// A symmetric spatial inertia `[A B; Bᵀ C]` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ArticulatedInertia {
    pub a: Matrix3<f64>,
    pub b: Matrix3<f64>,
    pub c: Matrix3<f64>,
}

/// `[v]×`, the cross-product matrix.
#[inline(always)]
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// `x yᵀ s`.
#[inline(always)]
fn outer(x: &Vector3<f64>, y: &Vector3<f64>, s: f64) -> Matrix3<f64> {
    let (sx, sy, sz) = (x.x * s, x.y * s, x.z * s);
    Matrix3::new(
        sx * y.x,
        sx * y.y,
        sx * y.z,
        sy * y.x,
        sy * y.y,
        sy * y.z,
        sz * y.x,
        sz * y.y,
        sz * y.z,
    )
}

impl ArticulatedInertia {
    /// The rigid-body inertia `i` as a full 6x6 block matrix.
    #[inline]
    pub fn from_rigid(i: &Inertia) -> ArticulatedInertia {
        ArticulatedInertia {
            a: i.rot,
            b: skew(&i.first_moment),
            c: Matrix3::from_diagonal_element(i.mass),
        }
    }

    /// `I v`: the momentum-like force vector of a motion vector.
    #[inline]
    pub fn mul(&self, v: &Motion) -> Force {
        Force {
            ang: mat_vec(&self.a, &v.ang) + mat_vec(&self.b, &v.lin),
            lin: self.b.tr_mul(&v.ang) + mat_vec(&self.c, &v.lin),
        }
    }

    /// `I − s⁻¹ w wᵀ` in place, where `w wᵀ` is the 6x6 outer product of the
    /// force vector `w` with itself (`(w wᵀ) v = w (w · v)`): the downdate
    /// that removes one joint freedom from an articulated inertia.
    #[inline]
    pub fn sub_outer(&mut self, w: &Force, s: f64) {
        self.a -= outer(&w.ang, &w.ang, s);
        self.b -= outer(&w.ang, &w.lin, s);
        self.c -= outer(&w.lin, &w.lin, s);
    }
}

impl std::ops::AddAssign for ArticulatedInertia {
    #[inline]
    fn add_assign(&mut self, o: ArticulatedInertia) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rigid_block_form_gives_the_rigid_momentum() {
        let c = Vector3::new(0.3, -0.2, 0.7);
        let i_c = Matrix3::new(0.4, 0.01, -0.02, 0.01, 0.5, 0.03, -0.02, 0.03, 0.6);
        let rigid = Inertia::from_body(2.5, &c, &i_c);
        let v = Motion {
            ang: Vector3::new(0.1, -0.7, 0.4),
            lin: Vector3::new(1.0, 2.0, -0.5),
        };
        let (f, g) = (
            rigid.mul(&v),
            ArticulatedInertia::from_rigid(&rigid).mul(&v),
        );
        assert_relative_eq!(f.ang, g.ang, epsilon = 1e-14);
        assert_relative_eq!(f.lin, g.lin, epsilon = 1e-14);
    }

    #[test]
    fn downdate_annihilates_its_direction() {
        // (I − U Uᵀ / d) s = 0 for U = I s, d = s · U: the articulated inertia
        // offers no resistance along the freed joint's motion.
        let rigid = Inertia::from_body(
            1.5,
            &Vector3::new(0.2, 0.1, -0.3),
            &Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.3)),
        );
        let mut ia = ArticulatedInertia::from_rigid(&rigid);
        let s = Motion::rotation_about(Vector3::new(0.0, 0.6, 0.8), &Vector3::new(1.0, 0.0, 0.5));
        let u = ia.mul(&s);
        let d = s.dot(&u);
        ia.sub_outer(&u, 1.0 / d);
        let r = ia.mul(&s);
        assert!(r.ang.norm() < 1e-14 && r.lin.norm() < 1e-14, "{r:?}");
    }
}
