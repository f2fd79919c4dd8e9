//! The free root's rows of Kane's equations in closed form.
//!
//! With body 0 on a free joint to the ground (`Model::frame_root`), its six
//! partial twists are `S_i = (0, t_i)`, the translation directions `t_i`
//! (the columns of the parent joint frame's rotation `T`), and
//! `S_{3+i} = (a_i, p × a_i)`, rotations about the axes `a_i` (the columns of
//! the child-side joint frame's rotation `A`) through its origin `p`. Paired
//! with a wrench `(n, f)` about O' they give
//!
//! ```text
//! S_i · (n, f) = t_i · f,        S_{3+i} · (n, f) = a_i · (n + f × p) = a_i · n_p,
//! ```
//!
//! and with the composite inertia of the whole tree `(m, h, J)` about O' the
//! root's block of the mass matrix `S_s · (I^c S_r)` is
//!
//! ```text
//! M_tt = m 1,   M_tr = Tᵀ [a_l × h_p]_l,   M_rr = Aᵀ J_p A,
//! h_p = h − m p,   J_p = J + (m |p|² − 2 h·p) 1 + h pᵀ + p hᵀ − m p pᵀ,
//! ```
//!
//! the first moment and the rotational inertia about `p`. These are the same
//! sums as the general pairing of partial twists and momenta, formed with a
//! fifth of the operations (the general form pairs six momenta with six
//! twists; `t_i · t_l` is `δ_il`, exactly when `T` is the identity and to
//! round-off otherwise).

use nalgebra::{Matrix3, Vector3};

use crate::spatial::{Force, Inertia, mat_vec, rotate_inertia};
use crate::workspace::KinematicsBuffers;

/// `S_rᵀ (n, f)` for the root's six speeds (see the module docs).
#[inline(always)]
pub(crate) fn project(kin: &KinematicsBuffers, w: &Force) -> [f64; 6] {
    let s = &kin.partial_twist;
    let n_p = w.ang + w.lin.cross(&kin.root_point);
    [
        s[0].lin.dot(&w.lin),
        s[1].lin.dot(&w.lin),
        s[2].lin.dot(&w.lin),
        s[3].ang.dot(&n_p),
        s[4].ang.dot(&n_p),
        s[5].ang.dot(&n_p),
    ]
}

/// Writes the upper triangle of the root's 6 x 6 block of the column-major
/// `m` (`nu` x `nu`) from the composite inertia `ic` of the whole tree.
#[inline(always)]
pub(crate) fn mass_block(kin: &KinematicsBuffers, ic: &Inertia, m: &mut [f64], nu: usize) {
    let s = &kin.partial_twist;
    let p = kin.root_point;
    let (h_p, j_p) = if p == Vector3::zeros() {
        (ic.first_moment, ic.rot)
    } else {
        let h = ic.first_moment;
        let shift = ic.mass * p.norm_squared() - 2.0 * h.dot(&p);
        let j_p =
            ic.rot + Matrix3::from_diagonal_element(shift) + h * p.transpose() + p * h.transpose()
                - p * (p * ic.mass).transpose();
        (h - p * ic.mass, j_p)
    };
    let a_t = Matrix3::from_rows(&[
        s[3].ang.transpose(),
        s[4].ang.transpose(),
        s[5].ang.transpose(),
    ]);
    let m_rr = rotate_inertia(&a_t, &j_p);
    let t_t = Matrix3::from_rows(&[
        s[0].lin.transpose(),
        s[1].lin.transpose(),
        s[2].lin.transpose(),
    ]);
    for i in 0..3 {
        let column = &mut m[i * nu..i * nu + i + 1];
        column.iter_mut().for_each(|x| *x = 0.0);
        column[i] = ic.mass;
    }
    for l in 0..3 {
        let r = 3 + l;
        let column = &mut m[r * nu..r * nu + r + 1];
        let m_tr = mat_vec(&t_t, &s[r].ang.cross(&h_p));
        column[..3].copy_from_slice(m_tr.as_slice());
        for i in 0..=l {
            column[3 + i] = m_rr[(i, l)];
        }
    }
}
