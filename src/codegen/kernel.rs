//! The equations the generator emits, as one algorithm over a scalar
//! [`Real`]: run on [`Sym`](super::expr::Sym) it records the graph that is
//! printed; run on `f64` it evaluates the same arithmetic directly.
//!
//! It is the generic core's mass-matrix path, written for straight-line
//! code:
//! 1. kinematics from the root outwards: each body's orientation `R_k` and
//!    origin `p_k`, twist `v_k = v_parent + S q̇`, partial twists `S_r`
//!    (columns of the motion subspaces) and bias accelerations
//!    `a_k = a_parent + v_parent ×ᵐ (S q̇) + c_J (+ S q̈(t) prescribed)`;
//! 2. Kane's equations over the tree: composite inertias `I^c_k` and the
//!    subtree sums of `I_k a_k + v_k ×* I_k v_k − f_k`, from which
//!    `M_sr = S_s · I^c_k S_r` and `F_r − C_r`;
//! 3. `M du/dt = F − C` by the tree-sparse `LᵀDL` factorization
//!    (Featherstone 2005), unrolled: only the entries on the tree's
//!    sparsity pattern exist (`ltdl.rs`). A free root with no speeds
//!    below it has its translations eliminated first: their block of M
//!    is the total mass times 1, so three of its six pivots are constants.
//!
//! Two choices make the code short. Components and moments are taken in
//! the computation frame C: body 0's child-side joint frame when body 0 is
//! on a free joint to the ground (its pose then enters only through
//! gravity and the final change of speeds), the ground's orientation
//! otherwise. Every tree on the ground other than the free root's takes
//! C's orientation and has its root joint's origin as reference point
//! (trees are decoupled, so each one's point is free; a point near the
//! tree's bodies loses the fewest digits, and the root's distance never
//! enters them).
//! In C the free root's speeds are the body-frame twist `w = (R(Q)ᵀ v, ω)`,
//! whose partial twists are unit vectors, so that `M` does not depend on
//! the root's attitude; the solved `dw/dt` gives
//! `dv/dt = R(Q) (dw_v/dt + ω × w_v)` back (the derivative of
//! `v = R(Q) w_v`, with `Ṙ(Q) = R(Q) [ω]×`). The velocity products are
//! formed at `v = 0` (du/dt is Galilean invariant, and the generic core's
//! computation frame does the same), so that `w_v = 0` and
//! `dv/dt = R(Q) dw_v/dt`. Uniform gravity on the root's
//! subtree is taken out of the relative motion and added to `dv/dt` as
//! `R_Pᵀ g` (the subtree falls with the field, as in the generic core's
//! free-falling frame).

use nalgebra::Vector3;

use super::ltdl::{solve_translations_first, solve_tree_ltdl};
use super::plan::{JointPlan, Plan};
use super::real::rotate_symmetric;
use super::real::{Force, Inertia, M3, Motion, Real, V3, axis_rotation, quaternion_rotation};
use crate::model::JointKind;
use crate::motion::MotionForm;

/// What one evaluation produces: du/dt, dq/dt, and each pivot `d_k` of the
/// factorization with the diagonal entry `M_kk` it came from (the pivot
/// test `d_k > rtol · M_kk`).
#[derive(Debug, Clone)]
pub(crate) struct Outputs<T> {
    pub udot: Vec<T>,
    pub qdot: Vec<T>,
    pub pivots: Vec<(T, T)>,
    /// `M` before the factorization, `m[r][s]` for the speeds `s <= r` on
    /// r's path to the root (zero off the tree's pattern). For the tests.
    #[cfg(test)]
    pub mass_matrix: Vec<Vec<T>>,
    /// `F − C`, the right-hand side (of the free root's speeds in C).
    #[cfg(test)]
    pub forces: Vec<T>,
}

/// `(q, q̇, q̈)` of a closed-form motion at `t`.
fn sample<T: Real>(m: &MotionForm, t: T) -> (T, T, T) {
    match m {
        MotionForm::Sinusoid(s) => {
            let w = s.angular_frequency;
            let arg = T::c(w) * t + T::c(s.phase);
            let (sn, cs) = (arg.sin(), arg.cos());
            let a = T::c(s.amplitude);
            (
                a * sn + T::c(s.offset),
                T::c(s.amplitude * w) * cs,
                -(T::c(s.amplitude * w * w) * sn),
            )
        }
        MotionForm::OneMinusCos(m) => {
            let w = m.angular_frequency;
            let arg = T::c(w) * t;
            let (sn, cs) = (arg.sin(), arg.cos());
            (
                T::c(m.amplitude) * (T::c(1.0) - cs),
                T::c(m.amplitude * w) * sn,
                T::c(m.amplitude * w * w) * cs,
            )
        }
        MotionForm::Constant(c) => (T::c(*c), T::c(0.0), T::c(0.0)),
        MotionForm::Polynomial(cs) => {
            let (mut p, mut dp, mut ddp) = (T::c(0.0), T::c(0.0), T::c(0.0));
            for &c in cs.iter().rev() {
                ddp = ddp * t + T::c(2.0) * dp;
                dp = dp * t + p;
                p = p * t + T::c(c);
            }
            (p, dp, ddp)
        }
        MotionForm::Sum(ms) => ms.iter().fold((T::c(0.0), T::c(0.0), T::c(0.0)), |acc, m| {
            let s = sample(m, t);
            (acc.0 + s.0, acc.1 + s.1, acc.2 + s.2)
        }),
    }
}

/// `r Rot(a, θ)` from `sin θ`, `cos θ`; a coordinate axis `±e_i` mixes two
/// columns only (no products with its zero entries, no `c + (1 − c)`).
fn rotate<T: Real>(r: &M3<T>, a: &Vector3<f64>, s: T, c: T) -> M3<T> {
    let axis = (0..3).find(|&i| a[i].abs() == 1.0);
    let rot = match axis {
        Some(i) => {
            let s = if a[i] > 0.0 { s } else { -s };
            let (ia, ib) = ((i + 1) % 3, (i + 2) % 3);
            let mut m = M3::identity();
            m.0[ia][ia] = c;
            m.0[ib][ib] = c;
            m.0[ib][ia] = s;
            m.0[ia][ib] = -s;
            m
        }
        None => axis_rotation(a, s, c),
    };
    r.mul(&rot)
}

fn mat<T: Real>(m: &Option<nalgebra::Matrix3<f64>>) -> Option<M3<T>> {
    m.as_ref().map(M3::from_f64)
}

/// Per-body results of the kinematics.
struct Body<T> {
    rotation: M3<T>,
    position: V3<T>,
    twist: Motion<T>,
    bias: Motion<T>,
}

/// The joint's child-side frame `(R_jc, p_jc)`, relative twist, bias `c_J`
/// (prescribed `S q̈` included), and its partial twists into `partial`.
#[allow(clippy::too_many_arguments)]
fn joint_motion<T: Real>(
    j: &JointPlan,
    r_j: &M3<T>,
    p_j: &V3<T>,
    t: T,
    q: &[T],
    w: &[T],
    partial: &mut [Motion<T>],
) -> (M3<T>, V3<T>, Motion<T>, Motion<T>) {
    let qj = &q[j.q_offset..j.q_offset + j.nq];
    let wj = &w[j.u_offset..j.u_offset + j.nu];
    let one_dof = |s: Motion<T>, partial: &mut [Motion<T>]| -> (Motion<T>, Motion<T>) {
        match &j.prescribed {
            Some(m) => {
                let (_, vel, acc) = sample(m, t);
                (s.scale(vel), s.scale(acc))
            }
            None => {
                partial[j.u_offset] = s;
                (s.scale(wj[0]), Motion::zero())
            }
        }
    };
    let coordinate = match &j.prescribed {
        Some(m) => Some(sample(m, t).0),
        None if j.nq == 1 => Some(qj[0]),
        None => None,
    };
    match j.kind {
        JointKind::Revolute { .. } => {
            let th = coordinate.unwrap_or(T::c(0.0));
            let r_jc = rotate(r_j, &j.axis, th.sin(), th.cos());
            let s = Motion::rotation_about(r_j.mul_v(&V3::from_f64(&j.axis)), p_j);
            let (v, a) = one_dof(s, partial);
            (r_jc, *p_j, v, a)
        }
        JointKind::Prismatic { .. } => {
            let d = coordinate.unwrap_or(T::c(0.0));
            let ax = r_j.mul_v(&V3::from_f64(&j.axis));
            let p_jc = p_j.add(&ax.scale(d));
            let (v, a) = one_dof(Motion::translation(ax), partial);
            (*r_j, p_jc, v, a)
        }
        JointKind::Spherical => {
            let r_jc = r_j.mul(&quaternion_rotation(qj[0], qj[1], qj[2], qj[3]));
            let mut v = Motion::zero();
            for i in 0..3 {
                let s = Motion::rotation_about(r_jc.col(i), p_j);
                partial[j.u_offset + i] = s;
                v = v.add(&s.scale(wj[i]));
            }
            (r_jc, *p_j, v, Motion::zero())
        }
        JointKind::Free => {
            let r_jc = r_j.mul(&quaternion_rotation(qj[3], qj[4], qj[5], qj[6]));
            let p_jc = p_j.add(&r_j.mul_v(&V3([qj[0], qj[1], qj[2]])));
            let (mut vt, mut vr) = (Motion::zero(), Motion::zero());
            for i in 0..3 {
                let st = Motion::translation(r_j.col(i));
                let sr = Motion::rotation_about(r_jc.col(i), &p_jc);
                partial[j.u_offset + i] = st;
                partial[j.u_offset + 3 + i] = sr;
                vt = vt.add(&st.scale(wj[i]));
                vr = vr.add(&sr.scale(wj[3 + i]));
            }
            (r_jc, p_jc, vt.add(&vr), vt.cross_motion(&vr))
        }
        JointKind::Planar { .. } => {
            let th = qj[2];
            let r_jc = rotate(r_j, &j.axis, th.sin(), th.cos());
            let [e1, e2] = &j.plane_axes;
            let d = V3::from_f64(e1)
                .scale(qj[0])
                .add(&V3::from_f64(e2).scale(qj[1]));
            let p_jc = p_j.add(&r_j.mul_v(&d));
            let s = [
                Motion::translation(r_jc.mul_v(&V3::from_f64(e1))),
                Motion::translation(r_jc.mul_v(&V3::from_f64(e2))),
                Motion::rotation_about(r_j.mul_v(&V3::from_f64(&j.axis)), &p_jc),
            ];
            let mut v = Motion::zero();
            for (i, s) in s.iter().enumerate() {
                partial[j.u_offset + i] = *s;
                v = v.add(&s.scale(wj[i]));
            }
            (r_jc, p_jc, v, Motion::zero())
        }
        // Fixed, and kinds added later that have no speeds.
        _ => (*r_j, *p_j, Motion::zero(), Motion::zero()),
    }
}

/// Evaluates the equations at `(t, q, u)` (see the module docs).
pub(crate) fn evaluate<T: Real>(p: &Plan, t: T, q: &[T], u: &[T]) -> Outputs<T> {
    let (nb, nu) = (p.bodies.len(), p.nu);
    let zero = T::c(0.0);
    // Speeds as the computation uses them: the free root's translation in
    // its child-side frame.
    let mut w: Vec<T> = u.to_vec();
    let g = V3::<T>::from_f64(&p.gravity);
    let gravity_on = p.gravity != Vector3::zeros();
    // The ground's orientation in C: R_G takes E components to C. Each tree
    // on the ground has its own reference point, its root joint's origin:
    // trees share no body and no speed (M is block-diagonal between them
    // and no wrench crosses), so the point is free, and one near the
    // tree's bodies loses the fewest digits. A body at distance r from the
    // point enters M through `m |c|²`-sized terms that cancel down to the
    // joint's own inertia: from the ground's origin instead, the Panda's
    // wrist rows were three times less accurate (and a tree beside a free
    // root, placed from the root, lost digits as the root moved away:
    // `tests/codegen/paths.rs`).
    let mut r_ground = M3::identity();
    let mut root_rotation = None;
    if p.free_root {
        let j = &p.joints[0];
        let qj = &q[j.q_offset..];
        let rq = quaternion_rotation(qj[3], qj[4], qj[5], qj[6]);
        // Galilean invariance: du/dt does not change when every body's
        // velocity changes by the same constant vector, the root's
        // translation speeds with it (they are the velocity of its
        // child-side origin, in the parent's fixed frame). The velocity
        // products are formed at zero translation speed, as in the generic
        // core's computation frame: no term grows with the translation
        // speed only to cancel.
        w[..3].fill(zero);
        let rp: M3<T> = mat(&j.parent_rotation).unwrap_or_else(M3::identity);
        r_ground = rp.mul(&rq).transpose();
        root_rotation = Some(rq);
    }
    let g_c = r_ground.mul_v(&g);

    let mut partial = vec![Motion::zero(); nu];
    let mut bodies: Vec<Body<T>> = Vec::with_capacity(nb);
    for (k, j) in p.joints.iter().enumerate() {
        let (r_jc, p_jc, twist, bias) = if k == 0 && p.free_root {
            for i in 0..3 {
                partial[i] = Motion::translation(V3::unit(i));
                partial[3 + i] = Motion {
                    ang: V3::unit(i),
                    lin: V3::zero(),
                };
            }
            let twist = Motion {
                ang: V3([w[3], w[4], w[5]]),
                lin: V3([w[0], w[1], w[2]]),
            };
            (M3::identity(), V3::zero(), twist, Motion::zero())
        } else {
            let (r_par, p_par, v_par, a_par) = match j.parent {
                Some(i) => {
                    let b = &bodies[i];
                    (b.rotation, b.position, b.twist, b.bias)
                }
                None => (r_ground, V3::zero(), Motion::zero(), Motion::zero()),
            };
            let r_j = match mat(&j.parent_rotation) {
                Some(r) => r_par.mul(&r),
                None => r_par,
            };
            let p_j = match j.parent {
                Some(_) => p_par.add(&r_par.mul_v(&V3::from_f64(&j.parent_translation))),
                // The tree's reference point.
                None => V3::zero(),
            };
            let (r_jc, p_jc, v_rel, a_local) = joint_motion(j, &r_j, &p_j, t, q, &w, &mut partial);
            let bias = a_par.add(&v_par.cross_motion(&v_rel)).add(&a_local);
            (r_jc, p_jc, v_par.add(&v_rel), bias)
        };
        let rotation = match mat(&j.child_rotation) {
            Some(r) => r_jc.mul(&r),
            None => r_jc,
        };
        let position = p_jc.add(&r_jc.mul_v(&V3::from_f64(&j.child_translation)));
        bodies.push(Body {
            rotation,
            position,
            twist,
            bias,
        });
    }

    // Kane's equations over the tree: subtree sums from the leaves in.
    let mut composite: Vec<Inertia<T>> = Vec::with_capacity(nb);
    let mut subtree_bias: Vec<Force<T>> = Vec::with_capacity(nb);
    for (k, (b, bp)) in bodies.iter().zip(&p.bodies).enumerate() {
        let m = T::c(bp.mass);
        let c = b.position.add(&b.rotation.mul_v(&V3::from_f64(&bp.com)));
        let i_c = rotate_symmetric(&b.rotation, &M3::from_f64(&bp.inertia));
        let gravity = gravity_on && !(p.free_root && p.in_root_subtree[k]);
        let f = inertial_wrench(m, &c, &i_c, &b.twist, &b.bias, gravity.then_some(&g_c));
        composite.push(Inertia::from_body(m, &c, &i_c));
        subtree_bias.push(f);
    }
    let mut tau = vec![zero; nu];
    for s in &p.springs {
        tau[s.speed] = tau[s.speed]
            - T::c(s.stiffness) * (q[s.q_index] - T::c(s.rest))
            - T::c(s.damping) * u[s.speed];
    }
    // m[r][s] for the speeds s on r's path to the root (s <= r).
    let mut m: Vec<Vec<T>> = (0..nu).map(|r| vec![zero; r + 1]).collect();
    let mut rhs = vec![zero; nu];
    for k in (0..nb).rev() {
        let j = &p.joints[k];
        let ic = composite[k];
        for r in j.u_offset..j.u_offset + j.nu {
            rhs[r] = tau[r] - partial[r].dot(&subtree_bias[k]);
            let f = ic.mul(&partial[r]);
            let mut s = Some(r);
            while let Some(i) = s {
                m[r][i] = partial[i].dot(&f);
                s = p.speed_parent[i];
            }
        }
        if let Some(par) = j.parent {
            composite[par] = composite[par].add(&ic);
            subtree_bias[par] = subtree_bias[par].add(&subtree_bias[k]);
        }
    }

    #[cfg(test)]
    let (mass_matrix, forces) = (m.clone(), rhs.clone());
    let (mut udot, pivots) = if p.free_root && !p.speed_parent.contains(&Some(5)) {
        solve_translations_first(&p.speed_parent, &m, &rhs)
    } else {
        solve_tree_ltdl(&p.speed_parent, m, rhs)
    };
    if let Some(rq) = root_rotation {
        // v = R(Q) w_v with w_v = 0 at this instant: dv/dt = R(Q) dw_v/dt.
        let mut a = rq.mul_v(&V3([udot[0], udot[1], udot[2]]));
        if gravity_on {
            let rp: Option<M3<T>> = mat(&p.joints[0].parent_rotation);
            a = a.add(&rp.map_or(g, |r| r.tr_mul_v(&g)));
        }
        udot[..3].copy_from_slice(&a.0);
    }
    Outputs {
        udot,
        qdot: kinematic_equations(p, q, u),
        pivots,
        #[cfg(test)]
        mass_matrix,
        #[cfg(test)]
        forces,
    }
}

/// The body's bias wrench about O', `I a + v ×* I v − (c × m g, m g)`
/// for the spatial inertia `I` of mass `m`, mass centre `c` (relative to
/// O') and central inertia `i_c`, twist `v = (ω, v_O')`, bias acceleration
/// `a = (α, a_O')` and the field `g` (when it acts), by Newton-Euler at
/// the mass centre:
///
/// ```text
/// v_c = v_O' + ω × c
/// f   = m (a_O' + α × c + ω × v_c − g)
/// n   = c × f + I_c α + ω × (I_c ω)
/// ```
///
/// Equal in exact arithmetic to the spatial products (expand
/// `I = (m, m c, I_c + m [c]ₓ[c]ₓᵀ)` and use the Jacobi identity) in about
/// two thirds of the operations, as the generic core's inverse dynamics
/// evaluates it (`algorithms::rnea::newton_euler`).
fn inertial_wrench<T: Real>(
    m: T,
    c: &V3<T>,
    i_c: &M3<T>,
    v: &Motion<T>,
    a: &Motion<T>,
    g: Option<&V3<T>>,
) -> Force<T> {
    let w = &v.ang;
    let v_c = v.lin.add(&w.cross(c));
    let mut acc = a.lin.add(&a.ang.cross(c)).add(&w.cross(&v_c));
    if let Some(g) = g {
        acc = acc.sub(g);
    }
    let f = acc.scale(m);
    let n = c
        .cross(&f)
        .add(&i_c.mul_v(&a.ang))
        .add(&w.cross(&i_c.mul_v(w)));
    Force { ang: n, lin: f }
}

/// `dq/dt = f(q, u)`, joint by joint (the kinds' kinematic equations).
fn kinematic_equations<T: Real>(p: &Plan, q: &[T], u: &[T]) -> Vec<T> {
    let mut qdot = vec![T::c(0.0); p.nq];
    let half = T::c(0.5);
    let rate = |qq: &[T], w: &[T], out: &mut [T]| {
        let (qw, x, y, z) = (qq[0], qq[1], qq[2], qq[3]);
        let (a, b, c) = (w[0], w[1], w[2]);
        out[0] = half * (-(x * a) - y * b - z * c);
        out[1] = half * (qw * a + y * c - z * b);
        out[2] = half * (qw * b + z * a - x * c);
        out[3] = half * (qw * c + x * b - y * a);
    };
    for j in &p.joints {
        let (qs, us) = (j.q_offset..j.q_offset + j.nq, j.u_offset..j.u_offset + j.nu);
        let (qq, uu) = (&q[qs.clone()], &u[us]);
        let out = &mut qdot[qs];
        match j.kind {
            JointKind::Free => {
                out[..3].copy_from_slice(&uu[..3]);
                rate(&qq[3..], &uu[3..], &mut out[3..]);
            }
            JointKind::Spherical => rate(qq, uu, out),
            JointKind::Planar { .. } => {
                let (s, c) = (qq[2].sin(), qq[2].cos());
                out[0] = c * uu[0] - s * uu[1];
                out[1] = s * uu[0] + c * uu[1];
                out[2] = uu[2];
            }
            _ => out.copy_from_slice(uu),
        }
    }
    qdot
}
