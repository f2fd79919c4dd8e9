//! The all-columns sweep: `∂τ/∂δq`, `∂τ/∂u` and `M` of the recursive
//! Newton-Euler inverse dynamics in one backward pass over the bodies and
//! one walk over the pairs (speed, ancestor speed), O(n d) for depth d (the
//! analytical derivatives of Carpentier & Mansard, "Analytical derivatives
//! of rigid body dynamics algorithms", RSS 2018, in this crate's world
//! components about O' and tangent of q). It computes what the tangent pass
//! ([`super::tangent::directional`], kept as the reference) computes column
//! by column; the equations, and how they follow from the tangent pass's
//! recursion, are in the module docs of [`crate::derivatives`].

use nalgebra::{DMatrix, Vector3};

use super::pairs;
use super::tangent::{ElementTerms, fixed_in_child};
use crate::Model;
use crate::derivatives::{SweepBuffers, TangentBuffers};
use crate::math::inertia_rate::InertiaRate;
use crate::model::JointKind;
use crate::spatial::{Force, Motion};
use crate::workspace::KinematicsBuffers;

/// Spatial force cross product `m ×* f`.
#[inline(always)]
fn cross_force(m: &Motion, f: &Force) -> Force {
    Force {
        ang: m.ang.cross(&f.ang) + m.lin.cross(&f.lin),
        lin: m.ang.cross(&f.lin),
    }
}

#[inline(always)]
fn neg(f: &Force) -> Force {
    Force {
        ang: -f.ang,
        lin: -f.lin,
    }
}

#[inline(always)]
fn minus(a: &Motion, b: &Motion) -> Motion {
    Motion {
        ang: a.ang - b.ang,
        lin: a.lin - b.lin,
    }
}

/// Packs 6-vectors (angular, then linear parts) into `out`, each in a
/// group of 8 entries padded with two zeros (the pair walk's vector lanes).
#[inline(always)]
fn pack<const N: usize>(parts: &[(&Vector3<f64>, &Vector3<f64>)], out: &mut [f64; N]) {
    for (i, (a, l)) in parts.iter().enumerate() {
        out[8 * i..8 * i + 3].copy_from_slice(a.as_slice());
        out[8 * i + 3..8 * i + 6].copy_from_slice(l.as_slice());
        out[8 * i + 6..8 * i + 8].fill(0.0);
    }
}

/// Writes `∂τ/∂δq` into `dq`, `∂τ/∂u` into `du` and `M` into `m` (nu x nu,
/// column-major) from the base pass's results in `b` (inertias,
/// accelerations, subtree wrenches at `udot`) and the force elements'
/// terms, for every column at once.
#[allow(clippy::too_many_arguments)]
pub(crate) fn all_columns(
    model: &Model,
    kin: &KinematicsBuffers,
    udot: &[f64],
    terms: &ElementTerms<'_>,
    b: &TangentBuffers,
    s: &mut SweepBuffers,
    dq: &mut DMatrix<f64>,
    du: &mut DMatrix<f64>,
    m: &mut DMatrix<f64>,
) {
    let nb = model.bodies.len();
    let field = Motion {
        ang: Vector3::zeros(),
        lin: terms.field,
    };
    // Per body: its own terms, then (children before parents) the subtree
    // sums and every per-speed vector of its joint.
    for k in 0..nb {
        let (i, v) = (&b.inertia[k], &kin.frame_twist[k]);
        let h = i.mul(v);
        s.composite[k] = *i;
        s.composite_rate[k] = InertiaRate::of(i, v);
        s.momentum[k] = h;
        s.inertial[k] = i.mul(&minus(&b.acceleration[k], &field)) + cross_force(v, &h);
    }
    for k in (0..nb).rev() {
        let j = &model.joints[k];
        let (ic, idot, hk, fi) = (
            s.composite[k],
            s.composite_rate[k],
            s.momentum[k],
            s.inertial[k],
        );
        if j.nu > 0 {
            let fk = &b.subtree_wrench[k];
            let e = fi - *fk;
            let (v_p, a_p) = match j.parent {
                Some(p) => (kin.frame_twist[p], b.acceleration[p]),
                None => (Motion::ZERO, Motion::ZERO),
            };
            let in_frame = k == 0 && model.frame_root;
            let free = matches!(j.joint.kind, JointKind::Free) && !in_frame;
            // The part of the joint's motion fixed in its parent (`w`,
            // the twist the moved subtree's base keeps, and `α`, its
            // acceleration), and a free joint's translation and rotation
            // parts of S u for its bias.
            let (mut v_fixed, mut su_fixed) = (Motion::ZERO, Motion::ZERO);
            let (mut v_t, mut v_r) = (Motion::ZERO, Motion::ZERO);
            for (local, c) in (j.u_offset..j.u_offset + j.nu).enumerate() {
                let sc = kin.partial_twist[c];
                let u_c = if in_frame && local < 3 { 0.0 } else { kin.u[c] };
                if !fixed_in_child(&j.joint.kind, local) {
                    v_fixed += sc.scaled(u_c);
                    su_fixed += sc.scaled(udot[c]);
                }
                if local < 3 {
                    v_t += sc.scaled(u_c);
                } else {
                    v_r += sc.scaled(u_c);
                }
            }
            let w = v_p + v_fixed;
            let alpha = a_p + v_p.cross_motion(&v_fixed) + su_fixed;
            let g_minus_alpha = minus(&field, &alpha);
            let v_k = kin.frame_twist[k];
            for (local, c) in (j.u_offset..j.u_offset + j.nu).enumerate() {
                let sc = kin.partial_twist[c];
                s.a[c] = ic.mul(&sc);
                s.b[c] = idot.apply(&sc) - cross_force(&sc, &hk);
                s.d[c] = neg(&cross_force(&sc, &e));
                let beta = w.cross_motion(&sc);
                let gamma = minus(&sc.cross_motion(&g_minus_alpha), &beta.cross_motion(&w));
                s.beta[c] = beta;
                s.gamma[c] = gamma;
                s.gq[c] = cross_force(&sc, &fi)
                    + ic.mul(&gamma)
                    + idot.apply(&beta)
                    + cross_force(&beta, &hk);
                let seen = !(in_frame && local < 3);
                if seen {
                    let mut da = v_p.cross_motion(&sc);
                    if free {
                        da += if local < 3 {
                            sc.cross_motion(&v_r)
                        } else {
                            v_t.cross_motion(&sc)
                        };
                    }
                    let kappa = minus(&da, &sc.cross_motion(&v_k));
                    s.kappa[c] = kappa;
                    s.seen[c] = sc;
                    s.gu[c] = ic.mul(&kappa) + idot.apply(&sc) + cross_force(&sc, &hk);
                } else {
                    s.kappa[c] = Motion::ZERO;
                    s.seen[c] = Motion::ZERO;
                    s.gu[c] = Force::ZERO;
                }
                let (a, b, d) = (&s.a[c], &s.b[c], &s.d[c]);
                pack(
                    &[(&a.ang, &a.lin), (&b.ang, &b.lin), (&d.ang, &d.lin)],
                    &mut s.row[c],
                );
                pack(
                    &[
                        (&gamma.ang, &gamma.lin),
                        (&beta.ang, &beta.lin),
                        (&sc.ang, &sc.lin),
                    ],
                    &mut s.col_q[c],
                );
                let (kappa, seen) = (&s.kappa[c], &s.seen[c]);
                pack(
                    &[(&kappa.ang, &kappa.lin), (&seen.ang, &seen.lin)],
                    &mut s.col_u[c],
                );
                s.parent_fixed[c] = !fixed_in_child(&j.joint.kind, local);
            }
        }
        if let Some(p) = j.parent {
            s.composite[p] += ic;
            s.composite_rate[p] += idot;
            s.momentum[p] += hk;
            s.inertial[p] += fi;
        }
    }
    let (dq, du, m) = (dq.as_mut_slice(), du.as_mut_slice(), m.as_mut_slice());
    // Speeds on different branches couple through the force elements only;
    // every other entry is overwritten below.
    for (x, k) in dq.iter_mut().zip(terms.stiffness.as_slice()) {
        *x = -k;
    }
    for (x, c) in du.iter_mut().zip(terms.damping.as_slice()) {
        *x = -c;
    }
    m.fill(0.0);
    pairs::fill(model, kin, b, s, dq, du, m);
}
