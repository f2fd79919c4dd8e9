//! Articulated-body inertia: a symmetric 6x6 spatial inertia that is no
//! longer the inertia of one rigid body (Featherstone, *Rigid Body Dynamics
//! Algorithms*, 2008, §7.1), in the world-aligned components about O' of
//! [`crate::math::spatial`].
//!
//! Stored as three 3x3 blocks, `f = [A B; Bᵀ C] v`: `n = A ω + B v_O'`,
//! `f = Bᵀ ω + C v_O'`, with `A` and `C` symmetric (six entries each, so the
//! 21 numbers of a symmetric 6x6 matrix). A rigid body's [`Inertia`] is the
//! special case `A = J_O'`, `B = [h]×`, `C = m 1`. The products are written
//! out: they are the inner loop of the articulated-body pass.

use nalgebra::{Matrix3, Vector3};

use crate::math::spatial::{Force, Inertia, Motion};

/// A symmetric 3x3 matrix `[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sym3 {
    pub xx: f64,
    pub xy: f64,
    pub xz: f64,
    pub yy: f64,
    pub yz: f64,
    pub zz: f64,
}

impl Sym3 {
    #[inline(always)]
    fn from_upper(m: &Matrix3<f64>) -> Sym3 {
        Sym3 {
            xx: m.m11,
            xy: m.m12,
            xz: m.m13,
            yy: m.m22,
            yz: m.m23,
            zz: m.m33,
        }
    }

    #[inline(always)]
    fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }

    /// `self −= s w wᵀ`.
    #[inline(always)]
    fn sub_outer(&mut self, w: &Vector3<f64>, s: f64) {
        let (sx, sy, sz) = (w.x * s, w.y * s, w.z * s);
        self.xx -= sx * w.x;
        self.xy -= sx * w.y;
        self.xz -= sx * w.z;
        self.yy -= sy * w.y;
        self.yz -= sy * w.z;
        self.zz -= sz * w.z;
    }

    #[inline(always)]
    fn add(&mut self, o: &Sym3) {
        self.xx += o.xx;
        self.xy += o.xy;
        self.xz += o.xz;
        self.yy += o.yy;
        self.yz += o.yz;
        self.zz += o.zz;
    }
}

/// A symmetric spatial inertia `[A B; Bᵀ C]` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ArticulatedInertia {
    pub a: Sym3,
    pub b: Matrix3<f64>,
    pub c: Sym3,
}

impl ArticulatedInertia {
    /// The rigid-body inertia `i` in block form.
    #[inline]
    pub fn from_rigid(i: &Inertia) -> ArticulatedInertia {
        let h = &i.first_moment;
        ArticulatedInertia {
            a: Sym3::from_upper(&i.rot),
            // [h]×
            b: Matrix3::new(0.0, -h.z, h.y, h.z, 0.0, -h.x, -h.y, h.x, 0.0),
            c: Sym3 {
                xx: i.mass,
                yy: i.mass,
                zz: i.mass,
                ..Sym3::default()
            },
        }
    }

    /// `I v`: the momentum-like force vector of a motion vector.
    #[inline(always)]
    pub fn mul(&self, v: &Motion) -> Force {
        let b = &self.b;
        let (w, l) = (&v.ang, &v.lin);
        let bv = Vector3::new(
            b.m11 * l.x + b.m12 * l.y + b.m13 * l.z,
            b.m21 * l.x + b.m22 * l.y + b.m23 * l.z,
            b.m31 * l.x + b.m32 * l.y + b.m33 * l.z,
        );
        let btw = Vector3::new(
            b.m11 * w.x + b.m21 * w.y + b.m31 * w.z,
            b.m12 * w.x + b.m22 * w.y + b.m32 * w.z,
            b.m13 * w.x + b.m23 * w.y + b.m33 * w.z,
        );
        Force {
            ang: self.a.mul(w) + bv,
            lin: btw + self.c.mul(l),
        }
    }

    /// `I − s w wᵀ` in place, where `w wᵀ` is the 6x6 outer product of the
    /// force vector `w` with itself (`(w wᵀ) v = w (w · v)`): the downdate
    /// that removes one joint freedom from an articulated inertia.
    #[inline(always)]
    pub fn sub_outer(&mut self, w: &Force, s: f64) {
        self.a.sub_outer(&w.ang, s);
        self.c.sub_outer(&w.lin, s);
        let (sx, sy, sz) = (w.ang.x * s, w.ang.y * s, w.ang.z * s);
        let l = &w.lin;
        let b = &mut self.b;
        b.m11 -= sx * l.x;
        b.m12 -= sx * l.y;
        b.m13 -= sx * l.z;
        b.m21 -= sy * l.x;
        b.m22 -= sy * l.y;
        b.m23 -= sy * l.z;
        b.m31 -= sz * l.x;
        b.m32 -= sz * l.y;
        b.m33 -= sz * l.z;
    }
}

impl std::ops::AddAssign for ArticulatedInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: ArticulatedInertia) {
        self.a.add(&o.a);
        self.b += o.b;
        self.c.add(&o.c);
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
    fn downdate_annihilates_its_direction_and_stays_symmetric() {
        // (I − U Uᵀ / d) s = 0 for U = I s, d = s · U: the articulated inertia
        // offers no resistance along the freed joint's motion; and the
        // pairing v · (I x) = x · (I v) of a symmetric operator holds.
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
        let x = Motion {
            ang: Vector3::new(0.3, -0.1, 0.2),
            lin: Vector3::new(-0.4, 0.5, 0.1),
        };
        let v = Motion {
            ang: Vector3::new(-0.2, 0.7, 0.1),
            lin: Vector3::new(0.6, 0.2, -0.3),
        };
        assert_relative_eq!(v.dot(&ia.mul(&x)), x.dot(&ia.mul(&v)), epsilon = 1e-14);
    }
}
