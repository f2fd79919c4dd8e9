//! From the tangent of q to the model's raw coordinates and back: the
//! Jacobian of the state derivative `f(y) = (dq/dt, du/dt)`, `y = (q, u)`,
//! for the implicit steppers, and the matrix `A` of the linearization in
//! the chart `q = q₀ ⊕ ξ`, both from the exact derivatives of du/dt.
//!
//! # The state Jacobian
//! With `E = ∂ξ/∂q` the map from raw coordinate increments to the tangent
//! (per joint) and `N(q)` the kinematic equations `dq/dt = N(q) u`:
//!
//! ```text
//! ∂f/∂y = [ ∂(N(q) u)/∂q         N(q)        ]
//!         [ ∂(du/dt)/∂δq · E     ∂(du/dt)/∂u ]
//! ```
//!
//! | joint | `E` | `∂(N u)/∂q` |
//! |---|---|---|
//! | revolute, prismatic | 1 | 0 |
//! | free translation | 1 | 0 |
//! | quaternion `Q = (w, v)`, `Q̂ = Q/|Q| = (ŵ, v̂)` | `δθ = (2/|Q|) [−v̂ | ŵ 1 − [v̂]×] δQ` | `½ [(0, ω) right-multiplication]` (the rate uses Q as given) |
//! | planar `(x, y, θ)` | `(R₂(θ)ᵀ (δx, δy), δθ)` | `∂(R₂(θ) (v_x, v_y))/∂θ` |
//!
//! (`E` for a quaternion is `2 vec(Q̂* ⊗ δQ)/|Q|`: the body-frame rotation
//! vector of the normalized attitude's change; the part of δQ along Q
//! changes nothing.)
//!
//! # The linearization's A
//! In the chart `q = q₀ ⊕ ξ` at `ξ = 0`, `x = (ξ, u)`, `dξ/dt = C(ξ) u`
//! with `C(0) = 1` (the chart rates of [`crate::linearize`]):
//!
//! ```text
//! A = [ ∂(C(ξ) u)/∂ξ |₀     1           ]
//!     [ ∂(du/dt)/∂δq        ∂(du/dt)/∂u ]
//! ```
//!
//! with `∂(C u)/∂ξ = −½ [ω]×` for a rotation vector (from
//! `J_r(ξ)⁻¹ = 1 + ½ [ξ]× + O(ξ²)`), and for a planar joint
//! `∂(dρ/dt)/∂ξ_θ = (i/2) v`, `∂(dρ/dt)/∂ρ = −(i/2) ω` (`ρ = ξ_x + i ξ_y`,
//! `v = v_x + i v_y`; from `g = 1 + i ξ_θ/2 + O(ξ_θ²)`, `h = i/2 + O(ξ_θ)`).

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::derivatives::DynamicsDerivatives;
use crate::model::{JointKind, Model};

/// `E = ∂δθ/∂Q` (3 x 4) of a quaternion `q[..4]` of any non-zero norm.
fn quaternion_tangent(q: &[f64]) -> [[f64; 4]; 3] {
    let n = q[..4].iter().map(|x| x * x).sum::<f64>().sqrt();
    let (w, v) = (q[0] / n, Vector3::new(q[1] / n, q[2] / n, q[3] / n));
    let k = 2.0 / n;
    let m = Matrix3::identity() * w - v.cross_matrix();
    let mut e = [[0.0; 4]; 3];
    for i in 0..3 {
        e[i][0] = -k * v[i];
        for j in 0..3 {
            e[i][1 + j] = k * m[(i, j)];
        }
    }
    e
}

/// `∂(½ Q ⊗ (0, ω))/∂Q` (4 x 4) for ω = `w[..3]`.
fn quaternion_rate_wrt_q(w: &[f64]) -> [[f64; 4]; 4] {
    let (p, r, s) = (0.5 * w[0], 0.5 * w[1], 0.5 * w[2]);
    [
        [0.0, -p, -r, -s],
        [p, 0.0, s, -r],
        [r, -s, 0.0, p],
        [s, r, -p, 0.0],
    ]
}

/// `∂(½ Q ⊗ (0, ω))/∂ω` (4 x 3).
fn quaternion_rate_wrt_w(q: &[f64]) -> [[f64; 3]; 4] {
    let (w, x, y, z) = (0.5 * q[0], 0.5 * q[1], 0.5 * q[2], 0.5 * q[3]);
    [[-x, -y, -z], [w, -z, y], [z, w, -x], [-y, x, w]]
}

/// Writes `∂f/∂y` (column-major, n = nq + nu) at `(q, u)` from the
/// derivatives of du/dt in `d` (filled at the same state).
pub(crate) fn state_jacobian(
    model: &Model,
    q: &[f64],
    u: &[f64],
    d: &DynamicsDerivatives,
    jac: &mut [f64],
) {
    let (nq, nu) = (model.nq, model.nu);
    let n = nq + nu;
    jac.fill(0.0);
    let mut set = |i: usize, j: usize, v: f64| jac[i + j * n] = v;
    // du/dt rows against u.
    for c in 0..nu {
        for i in 0..nu {
            set(nq + i, nq + c, d.dudot_du[(i, c)]);
        }
    }
    let dq = &d.dudot_dq;
    for j in model.joints.iter().filter(|j| j.nq > 0) {
        let (qo, uo) = (j.q_offset, j.u_offset);
        let (qj, uj) = (&q[qo..qo + j.nq], &u[uo..uo + j.nu]);
        // A quaternion block at coordinate `qa` and speed `ua`.
        let quaternion = |qa: usize, ua: usize, set: &mut dyn FnMut(usize, usize, f64)| {
            let e = quaternion_tangent(&q[qa..qa + 4]);
            for i in 0..nu {
                let row = [dq[(i, ua)], dq[(i, ua + 1)], dq[(i, ua + 2)]];
                for k in 0..4 {
                    let v: f64 = row.iter().zip(&e).map(|(d, e_c)| d * e_c[k]).sum();
                    set(nq + i, qa + k, v);
                }
            }
            let (wq, ww) = (
                quaternion_rate_wrt_q(&u[ua..ua + 3]),
                quaternion_rate_wrt_w(&q[qa..qa + 4]),
            );
            for (r, (row_q, row_w)) in wq.iter().zip(&ww).enumerate() {
                for (k, &v) in row_q.iter().enumerate() {
                    set(qa + r, qa + k, v);
                }
                for (c, &v) in row_w.iter().enumerate() {
                    set(qa + r, nq + ua + c, v);
                }
            }
        };
        match j.joint.kind {
            JointKind::Free => {
                for c in 0..3 {
                    set(qo + c, nq + uo + c, 1.0);
                    for i in 0..nu {
                        set(nq + i, qo + c, dq[(i, uo + c)]);
                    }
                }
                quaternion(qo + 3, uo + 3, &mut set);
            }
            JointKind::Spherical => quaternion(qo, uo, &mut set),
            JointKind::Planar { .. } => {
                let (s, c) = crate::math::trig::sin_cos(qj[2]);
                // dq/dt = (R₂(θ) (v_x, v_y), ω).
                set(qo, nq + uo, c);
                set(qo, nq + uo + 1, -s);
                set(qo + 1, nq + uo, s);
                set(qo + 1, nq + uo + 1, c);
                set(qo + 2, nq + uo + 2, 1.0);
                set(qo, qo + 2, -s * uj[0] - c * uj[1]);
                set(qo + 1, qo + 2, c * uj[0] - s * uj[1]);
                // δξ = (R₂(θ)ᵀ (δx, δy), δθ).
                for i in 0..nu {
                    let (a, b) = (dq[(i, uo)], dq[(i, uo + 1)]);
                    set(nq + i, qo, a * c - b * s);
                    set(nq + i, qo + 1, a * s + b * c);
                    set(nq + i, qo + 2, dq[(i, uo + 2)]);
                }
            }
            _ => {
                // One coordinate, its own tangent: dq/dt = u.
                set(qo, nq + uo, 1.0);
                for i in 0..nu {
                    set(nq + i, qo, dq[(i, uo)]);
                }
            }
        }
    }
}

/// Writes the linearization's `A` (2nu x 2nu, state `(ξ, u)` at ξ = 0) at
/// the speeds `u` from the derivatives of du/dt in `d`.
pub(crate) fn chart_state_matrix(
    model: &Model,
    u: &[f64],
    d: &DynamicsDerivatives,
    a: &mut DMatrix<f64>,
) {
    let nu = model.nu;
    a.fill(0.0);
    for r in 0..nu {
        a[(r, nu + r)] = 1.0;
        for i in 0..nu {
            a[(nu + i, r)] = d.dudot_dq[(i, r)];
            a[(nu + i, nu + r)] = d.dudot_du[(i, r)];
        }
    }
    chart_rate_block(model, u, a);
}

/// Writes `∂(C(ξ) u)/∂ξ` at ξ = 0 (fixed u) into the top-left nu x nu block
/// of `a`, whose other entries of that block must be zero: the rotation
/// vectors' `−½ [ω]×` and the planar joints' terms (module docs).
pub(crate) fn chart_rate_block(model: &Model, u: &[f64], a: &mut DMatrix<f64>) {
    for j in model.joints.iter().filter(|j| j.nq > 0) {
        let uo = j.u_offset;
        let rotation = match j.joint.kind {
            JointKind::Free => Some(uo + 3),
            JointKind::Spherical => Some(uo),
            _ => None,
        };
        if let Some(ra) = rotation {
            // ∂(J_r(ξ)⁻¹ ω)/∂ξ at 0 = ½ ∂(ξ × ω)/∂ξ = −½ [ω]×.
            let w = Vector3::new(u[ra], u[ra + 1], u[ra + 2]);
            let m = w.cross_matrix() * -0.5;
            for r in 0..3 {
                for c in 0..3 {
                    a[(ra + r, ra + c)] = m[(r, c)];
                }
            }
        }
        if let JointKind::Planar { .. } = j.joint.kind {
            // dρ/dt = g v − ω h ρ: ∂/∂ξ_θ = (i/2) v, ∂/∂ρ = −(i/2) ω.
            let (vx, vy, w) = (u[uo], u[uo + 1], u[uo + 2]);
            a[(uo, uo + 2)] = -0.5 * vy;
            a[(uo + 1, uo + 2)] = 0.5 * vx;
            a[(uo, uo + 1)] = 0.5 * w;
            a[(uo + 1, uo)] = -0.5 * w;
        }
    }
}

/// The linearization's `(A, B)` at `(t, q0, u0)` in the state
/// `x = (ξ[coordinates], u[speeds])` with unit generalized forces on
/// `inputs` (B = the rows of `M⁻¹` for the speeds), exactly, for a model
/// without constraints (every coordinate and speed independent).
pub(crate) fn exact_linearization(
    model: &Model,
    t: f64,
    q0: &[f64],
    u0: &[f64],
    coordinates: &[usize],
    speeds: &[usize],
    inputs: &[usize],
) -> Result<(DMatrix<f64>, DMatrix<f64>), crate::model::EvalError> {
    let nu = model.nu;
    let mut ws = crate::Workspace::try_new(model)?;
    let mut d = DynamicsDerivatives::try_new(model)?;
    super::udot_derivatives_with(model, &mut ws, &mut d, t, q0, u0, false)?;
    let mut full = DMatrix::zeros(2 * nu, 2 * nu);
    chart_state_matrix(model, u0, &d, &mut full);
    let index: Vec<usize> = coordinates
        .iter()
        .copied()
        .chain(speeds.iter().map(|&r| nu + r))
        .collect();
    let a = DMatrix::from_fn(index.len(), index.len(), |i, j| full[(index[i], index[j])]);
    let pc = coordinates.len();
    let b = DMatrix::from_fn(index.len(), inputs.len(), |i, k| {
        if i < pc {
            0.0
        } else {
            d.inverse_mass_matrix[(speeds[i - pc], inputs[k])]
        }
    });
    Ok((a, b))
}
