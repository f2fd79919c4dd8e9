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
use crate::error::Error;
use crate::math::PIVOT_RTOL;
use crate::math::articulated_inertia::ArticulatedInertia;
use crate::math::spatial::{Force, Inertia, Motion};
use crate::workspace::KinematicsBuffers;

/// Buffers of the articulated-body pass, O(n) in size.
#[derive(Debug, Clone, Default)]
pub(crate) struct ArticulatedBuffers {
    /// Articulated inertia `I^A` of each body's subtree.
    pub inertia: Vec<ArticulatedInertia>,
    /// Articulated bias force `p^A` of each body's subtree.
    pub bias: Vec<Force>,
    /// The body's own inertia plus its children's articulated inertias
    /// before they shed their joint freedoms: the size of the terms that
    /// cancel in each pivot of `D`, its scale for the pivot test.
    pub magnitude: Vec<ArticulatedInertia>,
    /// Per speed: the column of `W = U L⁻ᵀ` (`D = L Lᵀ`); for a 1-DOF joint `U`.
    pub w: Vec<Force>,
    /// Per speed: `L⁻¹ y`; for a 1-DOF joint `y`.
    pub y: Vec<f64>,
    /// Per speed: its row of `L`; for a 1-DOF joint `[1/D, ..]`.
    pub factor: Vec<[f64; 6]>,
    /// Spatial acceleration of each body at the solved du/dt.
    pub acceleration: Vec<Motion>,
}

impl ArticulatedBuffers {
    /// Buffers for `nb` bodies and `nu` speeds; `None` if the memory is not
    /// available.
    pub fn try_new(nb: usize, nu: usize) -> Option<ArticulatedBuffers> {
        Some(ArticulatedBuffers {
            inertia: try_filled(nb, ArticulatedInertia::from_rigid(&Inertia::ZERO))?,
            bias: try_filled(nb, Force::ZERO)?,
            magnitude: try_filled(nb, ArticulatedInertia::from_rigid(&Inertia::ZERO))?,
            w: try_filled(nu, Force::ZERO)?,
            y: try_filled(nu, 0.0)?,
            factor: try_filled(nu, [0.0; 6])?,
            acceleration: try_filled(nb, Motion::ZERO)?,
        })
    }
}

/// `vec![x; n]` that reports an allocation failure instead of aborting.
pub(crate) fn try_filled<T: Clone>(n: usize, x: T) -> Option<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).ok()?;
    v.resize(n, x);
    Some(v)
}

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
) -> Result<(), Error> {
    let nb = model.bodies.len();
    debug_assert!(external.len() == nb && joint_forces.len() == model.nu);
    if ab.inertia.len() != nb || ab.w.len() != model.nu {
        // Workspace::new could not allocate them.
        return Err(Error::WorkspaceTooLarge {
            what: "articulated-body buffers",
            elements: nb.saturating_mul(36),
        });
    }
    for k in 0..nb {
        let inertia =
            Inertia::from_body(model.bodies[k].mass(), &kin.com[k], &kin.inertia_world[k]);
        let tw = &kin.twist[k];
        ab.inertia[k] = ArticulatedInertia::from_rigid(&inertia);
        ab.magnitude[k] = ab.inertia[k];
        ab.bias[k] = tw.cross_force(&inertia.mul(tw)) - external[k];
    }
    for k in (0..nb).rev() {
        let j = &model.joints[k];
        let c = velocity_product(model, kin, k);
        let mut ia = ab.inertia[k];
        let mut pa = ab.bias[k];
        let uo = j.u_offset;
        match j.nu {
            0 => pa += ia.mul(&c),
            1 => {
                let s = &kin.partial_twist[uo];
                let u = ia.mul(s);
                let d = s.dot(&u);
                check_pivot(model, uo, d, s.dot(&ab.magnitude[k].mul(s)))?;
                let d_inv = 1.0 / d;
                let y = joint_forces[uo] - s.dot(&pa);
                ia.sub_outer(&u, d_inv);
                pa += ia.mul(&c);
                pa += scaled(&u, y * d_inv);
                ab.w[uo] = u;
                ab.y[uo] = y;
                ab.factor[uo][0] = d_inv;
            }
            n => {
                let (mut l, mut w) = ([[0.0f64; 6]; 6], [Force::ZERO; 6]);
                let s = &kin.partial_twist[uo..uo + n];
                for i in 0..n {
                    w[i] = ia.mul(&s[i]);
                }
                // D = Sᵀ U = L Lᵀ, row by row.
                for i in 0..n {
                    for jj in 0..=i {
                        let mut x = s[i].dot(&w[jj]);
                        for m in 0..jj {
                            x -= l[i][m] * l[jj][m];
                        }
                        if i == jj {
                            check_pivot(model, uo + i, x, s[i].dot(&ab.magnitude[k].mul(&s[i])))?;
                            l[i][i] = x.sqrt();
                        } else {
                            l[i][jj] = x / l[jj][jj];
                        }
                    }
                }
                // W = U L⁻ᵀ (column j of U is Σ_{i<=j} W_i L_ji) and y = L⁻¹ (τ − Sᵀ p^A).
                let mut y = [0.0f64; 6];
                for i in 0..n {
                    let mut wi = w[i];
                    let mut yi = joint_forces[uo + i] - s[i].dot(&pa);
                    for m in 0..i {
                        wi = wi - scaled(&w[m], l[i][m]);
                        yi -= l[i][m] * y[m];
                    }
                    w[i] = scaled(&wi, 1.0 / l[i][i]);
                    y[i] = yi / l[i][i];
                }
                for i in 0..n {
                    ia.sub_outer(&w[i], 1.0);
                }
                pa += ia.mul(&c);
                for i in 0..n {
                    pa += scaled(&w[i], y[i]);
                    ab.w[uo + i] = w[i];
                    ab.y[uo + i] = y[i];
                    ab.factor[uo + i] = l[i];
                }
            }
        }
        if let Some(p) = j.parent {
            ab.inertia[p] += ia;
            ab.bias[p] += pa;
            let own = ab.inertia[k];
            ab.magnitude[p] += own;
        }
    }
    for k in 0..nb {
        let j = &model.joints[k];
        let mut a = velocity_product(model, kin, k);
        if let Some(p) = j.parent {
            a += ab.acceleration[p];
        }
        let uo = j.u_offset;
        match j.nu {
            0 => {}
            1 => {
                let r = uo;
                let x = (ab.y[r] - a.dot(&ab.w[r])) * ab.factor[r][0];
                udot[r] = x;
                a += kin.partial_twist[r].scaled(x);
            }
            n => {
                let mut z = [0.0f64; 6];
                for i in 0..n {
                    z[i] = ab.y[uo + i] - a.dot(&ab.w[uo + i]);
                }
                // du/dt = L⁻ᵀ z.
                for i in (0..n).rev() {
                    let mut x = z[i];
                    for m in i + 1..n {
                        x -= ab.factor[uo + m][i] * z[m];
                    }
                    z[i] = x / ab.factor[uo + i][i];
                }
                for i in 0..n {
                    udot[uo + i] = z[i];
                    a += kin.partial_twist[uo + i].scaled(z[i]);
                }
            }
        }
        ab.acceleration[k] = a;
    }
    Ok(())
}

/// The joint's velocity-product acceleration `c_k = a0_k − a0_parent`.
#[inline(always)]
fn velocity_product(model: &Model, kin: &KinematicsBuffers, k: usize) -> Motion {
    let a0 = kin.bias_acceleration[k];
    match model.joints[k].parent {
        Some(p) => {
            let ap = &kin.bias_acceleration[p];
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

#[inline(always)]
fn check_pivot(model: &Model, r: usize, pivot: f64, diagonal: f64) -> Result<(), Error> {
    if pivot.is_nan() || pivot <= PIVOT_RTOL * diagonal.abs() {
        return Err(Error::MassMatrixNotPositiveDefinite {
            index: r,
            speed: model.speed_names[r].clone(),
            pivot,
        });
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
