//! Centroidal quantities in O(n): the system's centre of mass and its
//! Jacobian, the centroidal momentum matrix `A_G` (Orin, Goswami and Lee
//! 2013; Pinocchio's `ccrba`) and its bias term (Pinocchio's `dccrba`).
//!
//! With the spatial inertia `I_k` of body k about O' (world components), the
//! composite inertia of the subtree of body b, `I^c_b = Σ_{k ⊒ b} I_k`
//! (one backward sweep), and the partial twist `S_r` of speed r (moving the
//! body `b(r)` and its subtree), the spatial momentum about O' the speed
//! gives is `I^c_{b(r)} S_r`. Shifted to the centre of mass G (`c`, relative
//! to O'), linear first:
//!
//! ```text
//! A_G[:, r] = [ P_r           ]     P_r the linear part of I^c_{b(r)} S_r,
//!             [ H_O,r − c × P_r ]   H_O,r its angular part (about O')
//! h_G = [P; H_G] = A_G u + h_t,     h_t = shift(Σ_k I_k (ω_t, v_t)_k)
//! ```
//!
//! `H_G` is the angular momentum about the centre of mass,
//! `Σ_k m_k (c_k − c) × (v_k − v_G) + I_k ω_k`, in world components. The bias
//! is the rate of `h_G` at the state's u with du/dt = 0 (the prescribed
//! joints following their motion):
//!
//! ```text
//! ḣ_G = A_G du/dt + b_G,   b_G = shift(Σ_k [ I_k a0_k + v_k ×* I_k v_k ])
//! ```
//!
//! with `a0_k` the kinematics pass's bias acceleration; the shift of a rate
//! to the moving G is the same `H_O − c × P` (since `ċ × P = 0`). This is
//! `dAg v` of Pinocchio's `dccrba` on a model without prescribed joints and
//! with a fixed base (with a free flyer, see the floating-base note in
//! `scripts/pinocchio/frames_reference.py`). The centre of mass Jacobian is
//! the linear rows over the total mass: `J_G = A_G[0..3] / m`.

use nalgebra::{DMatrix, Vector3, Vector6};

use crate::model::view::KinematicsBuffers;
use crate::model::{EvalError, Model, check_len};
use crate::spatial::{Force, Inertia, Motion};

/// The centroidal momentum at a state (see [`Model::centroidal_momentum_matrix`]):
/// every 6-vector is linear first (kg m/s, or N for rates), then angular
/// about the system's centre of mass (kg m²/s, N m), world components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentroidalMomentum {
    /// Total mass, kg.
    pub mass: f64,
    /// The system's centre of mass, absolute, m.
    pub center_of_mass: Vector3<f64>,
    /// `h_G = A_G u + h_t`: linear momentum and angular momentum about the
    /// centre of mass.
    pub momentum: Vector6<f64>,
    /// `h_t`: the momentum from the prescribed joints alone (u = 0).
    pub prescribed_momentum: Vector6<f64>,
    /// `b_G`: the rate of `h_G` at du/dt = 0, `ḣ_G = A_G du/dt + b_G`
    /// (Pinocchio's `dAg v`).
    pub momentum_rate_bias: Vector6<f64>,
}

/// The motion of the system's centre of mass at a state (see
/// [`Model::center_of_mass_jacobian`]), m, m/s, m/s², world components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CenterOfMassMotion {
    /// Absolute position.
    pub position: Vector3<f64>,
    /// Velocity, `J_G u + v_G,t`.
    pub velocity: Vector3<f64>,
    /// `v_G,t`: the velocity from the prescribed joints alone (u = 0).
    pub prescribed_velocity: Vector3<f64>,
    /// The acceleration at du/dt = 0: `a_G = J_G du/dt + bias`.
    pub bias_acceleration: Vector3<f64>,
}

/// The composite inertias `I^c_b` (about O', world components) of every
/// subtree into `composite`: one sweep to place the bodies' inertias, one
/// backward sweep (children have larger indices) to add each into its
/// parent.
pub(crate) fn composite_inertias(
    model: &Model,
    kin: &KinematicsBuffers,
    composite: &mut [Inertia],
) {
    for (k, body) in model.bodies.iter().enumerate() {
        composite[k] = Inertia::from_body(body.mass(), &kin.com[k], &kin.inertia_world[k]);
    }
    for k in (0..model.bodies.len()).rev() {
        if let Some(p) = model.topology.parent[k] {
            let c = composite[k];
            composite[p] += c;
        }
    }
}

/// `[P; H_O − c × P]` of a spatial momentum (or rate) about O'.
fn shift(f: &Force, c: &Vector3<f64>) -> Vector6<f64> {
    let h = f.ang - c.cross(&f.lin);
    Vector6::new(f.lin.x, f.lin.y, f.lin.z, h.x, h.y, h.z)
}

/// The system's mass and centre of mass relative to O', from the composite
/// inertias of the roots.
fn mass_and_center(model: &Model, composite: &[Inertia]) -> (f64, Vector3<f64>) {
    let (mut m, mut h) = (0.0, Vector3::zeros());
    for (k, c) in composite.iter().enumerate() {
        if model.topology.parent[k].is_none() {
            m += c.mass;
            h += c.first_moment;
        }
    }
    (m, h / m)
}

/// Writes `A_G` into `a_g` (checked `6 x nu`) and returns the centroidal
/// momentum; needs [`composite_inertias`] of the same state.
pub(crate) fn centroidal_momentum(
    model: &Model,
    kin: &KinematicsBuffers,
    composite: &[Inertia],
    a_g: &mut DMatrix<f64>,
) -> Result<CentroidalMomentum, EvalError> {
    check_len("centroidal momentum matrix rows", 6, a_g.nrows())?;
    check_len("centroidal momentum matrix columns", model.nu, a_g.ncols())?;
    let (mass, c) = mass_and_center(model, composite);
    for (r, &b) in model.speed_body.iter().enumerate() {
        let col = shift(&composite[b].mul(&kin.partial_twist[r]), &c);
        a_g.fixed_view_mut::<6, 1>(0, r).copy_from(&col);
    }
    let (mut h, mut h_t, mut rate) = (Force::ZERO, Force::ZERO, Force::ZERO);
    for (k, body) in model.bodies.iter().enumerate() {
        let inertia = Inertia::from_body(body.mass(), &kin.com[k], &kin.inertia_world[k]);
        h += inertia.mul(&kin.twist[k]);
        h_t += inertia.mul(&kin.twist_remainder[k]);
        rate +=
            inertia.mul(&kin.frame_bias_acceleration[k]) + inertia.bias_force(&kin.frame_twist[k]);
    }
    Ok(CentroidalMomentum {
        mass,
        center_of_mass: kin.origin + c,
        momentum: shift(&h, &c),
        prescribed_momentum: shift(&h_t, &c),
        momentum_rate_bias: shift(&rate, &c),
    })
}

/// Writes the centre of mass Jacobian into `j` (checked `3 x nu`): column r
/// is the linear part of `I^c_{b(r)} S_r` over the total mass,
/// `(m^c S_r,lin + S_r,ang × h^c) / m`. Needs [`composite_inertias`].
pub(crate) fn center_of_mass_jacobian(
    model: &Model,
    kin: &KinematicsBuffers,
    composite: &[Inertia],
    j: &mut DMatrix<f64>,
) -> Result<CenterOfMassMotion, EvalError> {
    check_len("centre of mass Jacobian rows", 3, j.nrows())?;
    check_len("centre of mass Jacobian columns", model.nu, j.ncols())?;
    let (mass, c) = mass_and_center(model, composite);
    for (r, &b) in model.speed_body.iter().enumerate() {
        let s: &Motion = &kin.partial_twist[r];
        let ic = &composite[b];
        let col = (s.lin * ic.mass + s.ang.cross(&ic.first_moment)) / mass;
        j.fixed_view_mut::<3, 1>(0, r).copy_from(&col);
    }
    let (mut v, mut v_t, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for (k, body) in model.bodies.iter().enumerate() {
        let (tw, p) = (&kin.twist[k], &kin.com[k]);
        // The bias pairs with the computation frame's twist (its classical
        // point accelerations are the absolute ones).
        let (a0, ftw) = (&kin.frame_bias_acceleration[k], &kin.frame_twist[k]);
        v += tw.velocity_at(p) * body.mass();
        v_t += kin.twist_remainder[k].velocity_at(p) * body.mass();
        a += (a0.velocity_at(p) + ftw.ang.cross(&ftw.velocity_at(p))) * body.mass();
    }
    Ok(CenterOfMassMotion {
        position: kin.origin + c,
        velocity: v / mass,
        prescribed_velocity: v_t / mass,
        bias_acceleration: a / mass,
    })
}
