//! The articulated-body algorithm: du/dt in O(n) for a tree of n bodies
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §7.3; the same
//! recursion as Pinocchio's `aba`).
//!
//! Every vector is in world components about the computation origin O'
//! ([`crate::math::spatial`]), so no coordinate transform runs between bodies. With
//! `S` the joint's motion subspace (its speeds' partial twists), `c` the
//! joint's velocity-product acceleration (`a0_k − a0_parent` of the kinematics
//! pass, which also carries a prescribed joint's known acceleration) and `τ`
//! the generalized joint forces, the pass runs
//!
//! ```text
//! backward:  I^A = I_k + Σ_children Ia,     p^A = v ×* I_k v − f_ext + Σ_children pa
//!            U = I^A S,  D = Sᵀ U,  y = τ − Sᵀ p^A
//!            Ia = I^A − U D⁻¹ Uᵀ,   pa = p^A + Ia c + U D⁻¹ y
//! forward:   a' = a_parent + c,     du/dt = D⁻¹ (y − Uᵀ a'),   a = a' + S du/dt
//! ```
//!
//! Fixed and prescribed joints have no speed: `Ia = I^A`, `pa = p^A + I^A c`.
//! Memory and time are O(n): no mass matrix is formed.

use crate::Model;
use crate::math::PIVOT_RTOL;
use crate::math::articulated_inertia::ArticulatedInertia;
use crate::math::spatial::{Force, Inertia, Motion};
use crate::model::EvalError;
use crate::model::JointData;
use crate::workspace::{ArticulatedBuffers, KinematicsBuffers};

/// Runs the articulated-body recursion on the kinematics in `kin` with the
/// per-body external wrenches `external` (about O') and the generalized joint
/// forces `joint_forces` (per speed), writing du/dt into `udot`.
pub(crate) fn articulated_body_pass(
    model: &Model,
    kin: &KinematicsBuffers,
    external: &[Force],
    joint_forces: &[f64],
    ab: &mut ArticulatedBuffers,
    udot: &mut [f64],
) -> Result<(), EvalError> {
    let (nb, nu) = (model.bodies.len(), model.nu);
    // Equal lengths up front let the compiler drop most bounds checks below.
    let joints = &model.joints[..nb];
    let s_all = &kin.partial_twist[..nu];
    let (external, joint_forces, udot) = (&external[..nb], &joint_forces[..nu], &mut udot[..nu]);
    let (inertia, bias, accel) = (
        &mut ab.inertia[..nb],
        &mut ab.bias[..nb],
        &mut ab.acceleration[..nb],
    );
    let (pivot_scale, w_all, y_all, factor) = (
        &mut ab.pivot_scale[..nu],
        &mut ab.w[..nu],
        &mut ab.y[..nu],
        &mut ab.factor[..nu],
    );
    let (bodies, com, inertia_world, twist) = (
        &model.bodies[..nb],
        &kin.com[..nb],
        &kin.inertia_world[..nb],
        &kin.frame_twist[..nb],
    );
    for k in 0..nb {
        let rigid = Inertia::from_body(bodies[k].mass(), &com[k], &inertia_world[k]);
        inertia[k] = ArticulatedInertia::from_rigid(&rigid);
        bias[k] = rigid.bias_force(&twist[k]) - external[k];
    }
    pivot_scale.iter_mut().for_each(|x| *x = 0.0);
    for k in (0..nb).rev() {
        let j = &joints[k];
        let c = velocity_product(joints, kin, k);
        let mut ia = inertia[k];
        let mut pa = bias[k];
        let uo = j.u_offset;
        // A root (no parent) hands no articulated inertia or bias on: its
        // `Ia` and `pa` are never formed (the forward pass needs only `U`,
        // `D` and `y`). Bit-identical: the skipped values are never read.
        let hands_on = j.parent.is_some();
        // Body 0 on a free joint seen from the computation frame: its
        // velocity-product acceleration is zero (the kinematics pass), so
        // the forward pass's `Uᵀ a'` vanishes for it and `W` is not needed.
        let zero_bias_root = k == 0 && model.frame_root;
        match j.nu {
            0 => {
                if hands_on {
                    pa += ia.mul(&c);
                }
            }
            1 => {
                let s = &s_all[uo];
                let u = ia.mul(s);
                let d = s.dot(&u);
                check_pivot(model, uo, d, d + pivot_scale[uo])?;
                let d_inv = 1.0 / d;
                let y = joint_forces[uo] - s.dot(&pa);
                if hands_on {
                    ia.sub_outer(&u, d_inv);
                    pa += ia.mul(&c);
                    pa += scaled(&u, y * d_inv);
                }
                // What this joint removed from its parent joint's pivots.
                if let Some(last) = model.speed_parent[uo] {
                    let a = &joints[model.speed_body[last]];
                    for r in a.u_offset..=last {
                        let x = s_all[r].dot(&u);
                        pivot_scale[r] += x * x * d_inv;
                    }
                }
                w_all[uo] = u;
                y_all[uo] = y;
                factor[uo][0] = d_inv;
            }
            n => {
                let (mut l, mut w) = ([[0.0f64; 6]; 6], [Force::ZERO; 6]);
                let s = &s_all[uo..uo + n];
                for i in 0..n {
                    w[i] = ia.mul(&s[i]);
                }
                // D = Sᵀ U = L Lᵀ, row by row.
                for i in 0..n {
                    for jj in 0..=i {
                        let d_ij = s[i].dot(&w[jj]);
                        let x = d_ij
                            - l[i][..jj]
                                .iter()
                                .zip(&l[jj][..jj])
                                .map(|(a, b)| a * b)
                                .sum::<f64>();
                        if i == jj {
                            check_pivot(model, uo + i, x, d_ij + pivot_scale[uo + i])?;
                            l[i][i] = x.sqrt();
                        } else {
                            l[i][jj] = x / l[jj][jj];
                        }
                    }
                }
                // W = U L⁻ᵀ (column j of U is Σ_{i<=j} W_i L_ji) and y = L⁻¹ (τ − Sᵀ p^A).
                let mut y = [0.0f64; 6];
                for i in 0..n {
                    let mut yi = joint_forces[uo + i] - s[i].dot(&pa);
                    for m in 0..i {
                        yi -= l[i][m] * y[m];
                    }
                    y[i] = yi / l[i][i];
                }
                if !zero_bias_root {
                    for i in 0..n {
                        let mut wi = w[i];
                        for m in 0..i {
                            wi = wi - scaled(&w[m], l[i][m]);
                        }
                        w[i] = scaled(&wi, 1.0 / l[i][i]);
                    }
                }
                if hands_on {
                    for wi in &w[..n] {
                        ia.sub_outer(wi, 1.0);
                    }
                    pa += ia.mul(&c);
                }
                if let Some(last) = model.speed_parent[uo] {
                    let a = &joints[model.speed_body[last]];
                    for r in a.u_offset..=last {
                        pivot_scale[r] += w[..n]
                            .iter()
                            .map(|wi| s_all[r].dot(wi).powi(2))
                            .sum::<f64>();
                    }
                }
                for i in 0..n {
                    if hands_on {
                        pa += scaled(&w[i], y[i]);
                    }
                    w_all[uo + i] = w[i];
                    y_all[uo + i] = y[i];
                    factor[uo + i] = l[i];
                }
            }
        }
        if let Some(p) = j.parent {
            inertia[p] += ia;
            bias[p] += pa;
        }
    }
    for k in 0..nb {
        let j = &joints[k];
        let mut a = velocity_product(joints, kin, k);
        if let Some(p) = j.parent {
            a += accel[p];
        }
        let uo = j.u_offset;
        match j.nu {
            0 => {}
            1 => {
                let x = (y_all[uo] - a.dot(&w_all[uo])) * factor[uo][0];
                udot[uo] = x;
                a += s_all[uo].scaled(x);
            }
            n => {
                let mut z = [0.0f64; 6];
                if k == 0 && model.frame_root {
                    // a' = 0 (see the backward sweep): z = y.
                    z[..n].copy_from_slice(&y_all[uo..uo + n]);
                } else {
                    for i in 0..n {
                        z[i] = y_all[uo + i] - a.dot(&w_all[uo + i]);
                    }
                }
                // du/dt = L⁻ᵀ z.
                for i in (0..n).rev() {
                    let mut x = z[i];
                    for m in i + 1..n {
                        x -= factor[uo + m][i] * z[m];
                    }
                    z[i] = x / factor[uo + i][i];
                }
                for i in 0..n {
                    udot[uo + i] = z[i];
                    a += s_all[uo + i].scaled(z[i]);
                }
            }
        }
        accel[k] = a;
    }
    Ok(())
}

/// The joint's velocity-product acceleration `c_k = a0_k − a0_parent`.
#[inline(always)]
fn velocity_product(joints: &[JointData], kin: &KinematicsBuffers, k: usize) -> Motion {
    let a0 = kin.frame_bias_acceleration[k];
    match joints[k].parent {
        Some(p) => {
            let ap = &kin.frame_bias_acceleration[p];
            Motion {
                ang: a0.ang - ap.ang,
                lin: a0.lin - ap.lin,
            }
        }
        None => a0,
    }
}

#[inline(always)]
fn scaled(f: &Force, s: f64) -> Force {
    Force {
        ang: f.ang * s,
        lin: f.lin * s,
    }
}

/// A pivot that is NaN or not above `PIVOT_RTOL` times the size of the
/// terms that cancel in it is round-off: the speed is numerically dependent
/// on the others (the same rule as the mass-matrix path's Cholesky).
#[inline(always)]
fn check_pivot(model: &Model, r: usize, pivot: f64, scale: f64) -> Result<(), EvalError> {
    if pivot.is_nan() || pivot <= PIVOT_RTOL * scale.abs() {
        return Err(EvalError::not_positive_definite(model, r, pivot));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::floating_tree::{floating_tree, sample_state};
    use crate::motion::Sinusoid;
    use crate::{Body, Joint, ModelBuilder, Parent, Workspace};
    use nalgebra::{Isometry3, Vector3};

    fn compare(model: &Model, t: f64, q: &[f64], u: &[f64]) -> f64 {
        let mut ws = Workspace::new(model);
        let mut expected = vec![0.0; model.nu()];
        model.udot(&mut ws, t, q, u, &mut expected).unwrap();
        let mut ab = ArticulatedBuffers::try_new(model.num_bodies(), model.nu()).unwrap();
        let mut got = vec![0.0; model.nu()];
        let zeros_f = vec![Force::ZERO; model.num_bodies()];
        let zeros_t = vec![0.0; model.nu()];
        crate::algorithms::kinematics::forward_pass(model, &mut ws.kin, t, q, u).unwrap();
        articulated_body_pass(model, &ws.kin, &zeros_f, &zeros_t, &mut ab, &mut got).unwrap();
        let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        expected
            .iter()
            .zip(&got)
            .map(|(a, b)| (a - b).abs() / scale)
            .fold(0.0, f64::max)
    }

    #[test]
    fn matches_the_mass_matrix_path_on_the_4x6_tree() {
        let model = floating_tree(4, 6).unwrap();
        let (q, u) = sample_state(&model);
        let err = compare(&model, 0.0, &q, &u);
        eprintln!("relative difference {err:e}");
        assert!(err < 1e-12, "{err}");
    }

    /// Multi-speed roots other than the free-floating body 0 (whose
    /// velocity-product acceleration is zero and whose `W` is skipped): a
    /// spherical and a planar root off the joint origin, each carrying a
    /// hinge, and a second tree on the ground.
    #[test]
    fn matches_with_spherical_and_planar_roots() {
        for root in [
            Joint::spherical("root"),
            Joint::planar("root", Vector3::new(0.3, -1.0, 0.2)),
        ] {
            let mut b = ModelBuilder::new();
            let body = |n: &str| {
                Body::solid_cylinder(n, 0.9, 0.03, 0.4, Vector3::x())
                    .unwrap()
                    .with_center_of_mass(Vector3::new(0.2, 0.05, -0.03))
                    .unwrap()
            };
            let off = Isometry3::translation(0.1, -0.2, 0.15);
            let r = b
                .add_body(
                    body("r"),
                    Parent::Ground,
                    root.clone().with_child_placement(off),
                )
                .unwrap();
            b.add_body(
                body("h"),
                r,
                Joint::revolute("h", Vector3::new(0.0, 0.0, -1.0)).with_parent_placement(off),
            )
            .unwrap();
            b.add_body(
                body("s"),
                Parent::Ground,
                Joint::spherical("second").with_child_placement(off),
            )
            .unwrap();
            let model = b.build().unwrap();
            let mut q = model.neutral_q();
            for (i, qi) in q.iter_mut().enumerate() {
                *qi += 0.3 * (1.3 * i as f64).sin();
            }
            let u: Vec<f64> = (0..model.nu())
                .map(|i| 0.8 * (0.7 * i as f64 + 0.4).cos())
                .collect();
            let err = compare(&model, 0.0, &q, &u);
            eprintln!("relative difference {err:e}");
            assert!(err < 1e-12, "{err}");
        }
    }

    #[test]
    fn matches_with_every_joint_kind() {
        let mut b = ModelBuilder::new();
        let base = b
            .add_body(
                Body::cuboid("base", 4.0, Vector3::new(0.5, 0.4, 0.3)).unwrap(),
                Parent::Ground,
                Joint::free("base"),
            )
            .unwrap();
        let rod = |n: &str| {
            Body::solid_cylinder(n, 0.7, 0.03, 0.4, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.2, 0.01, -0.02))
                .unwrap()
        };
        let at = |x: f64, y: f64| Isometry3::translation(x, y, 0.05);
        let a = b
            .add_body(
                rod("a"),
                base,
                Joint::spherical("ball").with_parent_placement(at(0.25, 0.0)),
            )
            .unwrap();
        let p = b
            .add_body(
                rod("p"),
                a,
                Joint::prismatic("slide", Vector3::new(0.3, 1.0, 0.2))
                    .with_parent_placement(at(0.4, 0.0)),
            )
            .unwrap();
        let f = b
            .add_body(
                rod("f"),
                p,
                Joint::fixed("weld").with_parent_placement(at(0.4, 0.1)),
            )
            .unwrap();
        b.add_body(
            rod("r"),
            f,
            Joint::revolute("hinge", Vector3::new(0.2, -0.5, 1.0))
                .with_parent_placement(at(0.4, 0.0)),
        )
        .unwrap();
        let d = b
            .add_body(
                rod("d"),
                base,
                Joint::revolute("driven", Vector3::y())
                    .with_parent_placement(at(-0.25, 0.1))
                    .prescribed(Sinusoid::new(0.4, 1.3)),
            )
            .unwrap();
        b.add_body(
            rod("e"),
            d,
            Joint::revolute("elbow", Vector3::z()).with_parent_placement(at(0.4, 0.0)),
        )
        .unwrap();
        let model = b.build().unwrap();
        let mut q = model.neutral_q();
        for (i, qi) in q.iter_mut().enumerate() {
            *qi += 0.2 * (1.7 * i as f64).sin();
        }
        let u: Vec<f64> = (0..model.nu())
            .map(|i| 0.5 * (0.9 * i as f64).cos())
            .collect();
        let err = compare(&model, 0.7, &q, &u);
        eprintln!("relative difference {err:e}");
        assert!(err < 1e-12, "{err}");
    }
}
