//! Kane's equations over the tree (see [`crate::equations`] for the
//! formulation): one backward sweep (children before parents) forms the
//! composite inertias and the subtree sums of applied and inertial wrenches,
//! and from them `F_r`, `C_r` and the columns of the mass matrix; the dense
//! Cholesky (or tree-sparse `LᵀDL`) solve gives du/dt.

use nalgebra::{DMatrix, Vector3};

use super::{applied_forces, free_root};
use crate::Model;
use crate::math::cholesky::{cholesky_in_place, solve_in_place};
use crate::math::cholesky_fixed::{solve_fixed, solve_fixed_free_root};
use crate::math::{PIVOT_RTOL, ltdl};
use crate::model::EvalError;
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::{DynamicsBuffers, KinematicsBuffers};

/// `M du/dt = F − C` into `d.udot`, from the terms of [`equations_pass`].
pub(crate) fn solve(model: &Model, d: &mut DynamicsBuffers) -> Result<(), EvalError> {
    for r in 0..model.nu {
        d.udot[r] = d.active[r] - d.bias[r];
    }
    solve_mass_matrix(model, d)?;
    let a = d.frame_acceleration;
    add_frame_acceleration(model, &a, &mut d.udot);
    Ok(())
}

/// du/dt relative to the free-falling frame plus the frame's own motion:
/// its acceleration `a` on the root's translation speeds (parent joint-frame
/// components, `R_jᵀ a`). A uniform acceleration of body 0's subtree is
/// exactly that change of the root's translation rates, whose partial
/// velocities are the same for every body of the subtree.
pub(crate) fn add_frame_acceleration(model: &Model, a: &Vector3<f64>, udot: &mut [f64]) {
    if *a == Vector3::zeros() {
        return;
    }
    let j = &model.joints[0];
    let a = if j.parent_rotation_is_identity {
        *a
    } else {
        j.parent_rotation.transpose() * a
    };
    for i in 0..3 {
        udot[i] += a[i];
    }
}

/// Puts the free-falling frame's uniform field back into the subtree sums
/// of the applied wrenches and into `F` (after the solve): the subtree of
/// body k under the field `a` has the wrench `I^c_k (0, a)` (its composite
/// inertia), and its speeds the generalized forces `S_r · I^c_k (0, a)`.
pub(crate) fn restore_frame(model: &Model, kin: &KinematicsBuffers, d: &mut DynamicsBuffers) {
    let a = Motion {
        ang: Vector3::zeros(),
        lin: d.frame_acceleration,
    };
    if a.lin == Vector3::zeros() {
        return;
    }
    for k in 0..model.bodies.len() {
        if !model.supports(0, k) {
            continue;
        }
        let w = d.composite[k].mul(&a);
        d.external[k] += w;
        let j = &model.joints[k];
        for r in j.u_offset..j.u_offset + j.nu {
            d.active[r] += kin.partial_twist[r].dot(&w);
        }
    }
    d.frame_acceleration = Vector3::zeros();
}

/// The terms of Kane's equations `M du/dt = F − C` without the solve: the
/// applied forces, then one backward sweep for the composite inertias, the
/// generalized active forces `F` (`d.active`), the bias `C` (`d.bias`) and
/// the upper triangle of `M` (`d.mass_matrix`, whose dense group the caller
/// allocated). Needs the kinematics pass. After it `d.external` holds the
/// subtree sums of the applied wrenches.
pub(crate) fn equations_pass(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsBuffers,
) -> Result<(), EvalError> {
    applied_forces::accumulate(model, kin, d)?;
    let (nb, nu) = (model.bodies.len(), model.nu);
    // The buffers as slices of one length, borrowed apart: the loops then
    // index local slices without bounds checks on `k` and `r`.
    let DynamicsBuffers {
        external,
        joint_forces,
        inertial_bias,
        composite,
        active,
        bias,
        mass_matrix,
        ..
    } = d;
    let (joints, bodies) = (&model.joints[..nb], &model.bodies[..nb]);
    let (external, inertial_bias, composite) = (
        &mut external[..nb],
        &mut inertial_bias[..nb],
        &mut composite[..nb],
    );
    let (joint_forces, active, bias) = (&joint_forces[..nu], &mut active[..nu], &mut bias[..nu]);
    let (com, inertia_world) = (&kin.com[..nb], &kin.inertia_world[..nb]);
    let (frame_twist, frame_bias) = (&kin.frame_twist[..nb], &kin.frame_bias_acceleration[..nb]);
    let partial_twist = &kin.partial_twist[..nu];
    for k in 0..nb {
        let inertia = Inertia::from_body(bodies[k].mass(), &com[k], &inertia_world[k]);
        composite[k] = inertia;
        inertial_bias[k] = inertia.mul(&frame_bias[k]) + inertia.bias_force(&frame_twist[k]);
    }
    // Backward pass: composite inertias and subtree force sums; children have
    // larger indices than their parents, so a reverse sweep sees every child
    // before its parent.
    let m = mass_matrix.as_mut_slice();
    for k in (0..nb).rev() {
        let j = &joints[k];
        let ic = composite[k];
        if k == 0 && model.frame_root {
            // The free root's rows in closed form (`free_root`); body 0 has
            // no parent to pass its sums to.
            let f = free_root::project(kin, &external[0]);
            let c = free_root::project(kin, &inertial_bias[0]);
            for r in 0..6 {
                active[r] = joint_forces[r] + f[r];
                bias[r] = c[r];
            }
            free_root::mass_block(kin, &ic, m, nu);
            continue;
        }
        for r in j.u_offset..j.u_offset + j.nu {
            let s_r = &partial_twist[r];
            active[r] = joint_forces[r] + s_r.dot(&external[k]);
            bias[r] = s_r.dot(&inertial_bias[k]);
            // Column r of M: the subtree's momentum per unit u_r, paired with
            // the partial twists of this joint and of every ancestor joint.
            fill_mass_matrix_column(model, kin, m, k, r, &ic.mul(s_r));
        }
        // Entries between speeds of bodies on different branches are
        // structurally zero and never written.
        if let Some(p) = j.parent {
            let (c, b, e) = (composite[k], inertial_bias[k], external[k]);
            composite[p] += c;
            inertial_bias[p] += b;
            external[p] += e;
        }
    }
    Ok(())
}

/// Solves `M du/dt = F − C` (right-hand side in `d.udot`) by Cholesky. Small
/// systems (the common case: a free base and a few joints) use a kernel whose
/// size is a compile-time constant, so that every loop unrolls; larger ones
/// factor in the workspace, by the tree-sparse `LᵀDL` when the tree's
/// branches make it cheaper than the dense Cholesky (`Model::sparse_factor`).
fn solve_mass_matrix(model: &Model, d: &mut DynamicsBuffers) -> Result<(), EvalError> {
    macro_rules! fixed {
        ($($n:literal)*) => {
            match model.nu {
                $($n => solve_fixed::<$n>(d.mass_matrix.as_slice(), &mut d.udot),)*
                n if model.sparse_factor => {
                    let tree = &model.speed_tree;
                    ltdl::factor(d.mass_matrix.as_slice(), d.factor.as_mut_slice(), n, tree, PIVOT_RTOL)
                        .map(|()| ltdl::solve_in_place(d.factor.as_slice(), n, tree, &mut d.udot))
                }
                _ => {
                    cholesky_in_place(&d.mass_matrix, &mut d.factor)
                        .map(|()| solve_in_place(&d.factor, &mut d.udot))
                }
            }
        };
    }
    let m = d.mass_matrix.as_slice();
    let free = |x: &mut [f64]| match model.nu {
        // The free root's translations eliminated first (their block is m 1).
        6 => Some(solve_fixed_free_root::<6, 3>(m, x)),
        7 => Some(solve_fixed_free_root::<7, 4>(m, x)),
        8 => Some(solve_fixed_free_root::<8, 5>(m, x)),
        9 => Some(solve_fixed_free_root::<9, 6>(m, x)),
        10 => Some(solve_fixed_free_root::<10, 7>(m, x)),
        11 => Some(solve_fixed_free_root::<11, 8>(m, x)),
        12 => Some(solve_fixed_free_root::<12, 9>(m, x)),
        _ => None,
    };
    let solved = if model.frame_root {
        free(&mut d.udot)
    } else {
        None
    };
    solved
        .unwrap_or_else(|| fixed!(1 2 3 4 5 6 7 8 9 10 11 12))
        .map_err(|(index, pivot)| EvalError::not_positive_definite(model, index, pivot))
}

/// Composite inertias and the mass matrix only.
pub(crate) fn mass_matrix_pass(model: &Model, kin: &KinematicsBuffers, d: &mut DynamicsBuffers) {
    for k in 0..model.bodies.len() {
        d.composite[k] =
            Inertia::from_body(model.bodies[k].mass(), &kin.com[k], &kin.inertia_world[k]);
    }
    for k in (0..model.bodies.len()).rev() {
        let j = &model.joints[k];
        let ic = d.composite[k];
        if k == 0 && model.frame_root {
            free_root::mass_block(kin, &ic, d.mass_matrix.as_mut_slice(), model.nu);
            continue;
        }
        for r in j.u_offset..j.u_offset + j.nu {
            fill_mass_matrix_column(
                model,
                kin,
                d.mass_matrix.as_mut_slice(),
                k,
                r,
                &ic.mul(&kin.partial_twist[r]),
            );
        }
        if let Some(p) = j.parent {
            d.composite[p] += ic;
        }
    }
}

/// Writes column `r` of the upper triangle, `M[s][r] = S_s · f` for the
/// speeds `s <= r` of body `k`'s joint and all speeds of its ancestors' joints
/// (which come earlier in u), where `f = I^c_k S_r` is the momentum of body k's
/// subtree per unit `u_r`. Entries between speeds on different branches are
/// structurally zero and never written.
fn fill_mass_matrix_column(
    model: &Model,
    kin: &KinematicsBuffers,
    m: &mut [f64],
    k: usize,
    r: usize,
    f: &Force,
) {
    let nu = model.nu;
    let column = &mut m[r * nu..r * nu + r + 1];
    let j = &model.joints[k];
    let fill = |column: &mut [f64], speeds: std::ops::Range<usize>| {
        for (entry, s) in column[speeds.clone()]
            .iter_mut()
            .zip(&kin.partial_twist[speeds])
        {
            *entry = s.dot(f);
        }
    };
    fill(column, j.u_offset..r + 1);
    let mut anc = j.parent;
    while let Some(a) = anc {
        let ja = &model.joints[a];
        if a == 0 && model.frame_root {
            column[..6].copy_from_slice(&free_root::project(kin, f));
        } else {
            fill(column, ja.u_offset..ja.u_offset + ja.nu);
        }
        anc = ja.parent;
    }
}

/// Copies the upper triangle of `m` into its lower triangle.
pub(crate) fn symmetrize(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    for c in 0..n {
        for r in c + 1..n {
            m[(r, c)] = m[(c, r)];
        }
    }
}
