//! The impulse problem of an impact in contact coordinates, without bodies:
//! the inelastic (compression) impulse of each contact under Coulomb's law,
//! for one contact exactly and for several by block Gauss-Seidel.
//!
//! Contact `i` has coordinates (n, t₁, t₂) (normal first), a free velocity
//! `vᵢ` (the contact point's velocity before the impact, in those
//! coordinates) and the blocks `W_ij = J_i M⁻¹ J_jᵀ` of the Delassus matrix.
//! The inelastic impulse `P_c` is the solution of Moreau's impact law with
//! Coulomb friction (restitution zero):
//!
//! ```text
//! v⁺ = v + W P_c,   P_n ≥ 0,  v⁺_n ≥ 0,  P_n v⁺_n = 0,
//! stick: v⁺_t = 0 and |P_t| ≤ μ P_n;   slide: P_t = −μ P_n v⁺_t / |v⁺_t|.
//! ```
//!
//! A contact without friction (μ = 0, or a joint limit) has the normal row
//! alone.

use nalgebra::{Matrix3, SymmetricEigen, Vector2, Vector3};

/// Why a contact's local problem has no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LocalFailure {
    /// Approaching, but `W_nn` is zero: nothing can stop it.
    Immovable,
    /// Neither a sticking nor a sliding impulse satisfies Coulomb's law.
    NoCoulombSolution,
}

/// Cells of the search over sliding directions in the tangent plane (the
/// slip condition is a trigonometric polynomial of degree 2 in the angle,
/// with at most 4 roots).
const SLIDE_CELLS: usize = 720;

/// Relative size below which a Delassus entry counts as zero.
const DEGENERATE: f64 = 1e-12;

/// The scales of an impact problem, for its relative tests.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scales {
    /// The largest diagonal entry of the whole Delassus matrix.
    pub w: f64,
    /// The largest contact speed before the impact.
    pub v: f64,
}

/// Relative normal speed (to [`Scales::v`]) below which a contact counts as
/// not approaching: round-off of the velocities the other contacts leave.
const SPEED_RTOL: f64 = 1e-12;

/// One contact's inelastic impulse (contact coordinates) for the Delassus
/// block `w` (symmetric positive semi-definite), the free velocity `v` and
/// the friction coefficient `mu` (0 for a frictionless contact).
pub(crate) fn local_impulse(
    w: &Matrix3<f64>,
    v: &Vector3<f64>,
    mu: f64,
    scales: Scales,
) -> Result<Vector3<f64>, LocalFailure> {
    // Separating or resting without approach: no impulse is a solution
    // (and the one of least dissipation).
    if v.x >= -SPEED_RTOL * scales.v {
        return Ok(Vector3::zeros());
    }
    if w[(0, 0)] <= DEGENERATE * scales.w {
        return Err(LocalFailure::Immovable);
    }
    if mu == 0.0 {
        return Ok(Vector3::new(-v.x / w[(0, 0)], 0.0, 0.0));
    }
    if let Some(p) = stick(w, v, mu, scales) {
        return Ok(p);
    }
    slide(w, v, mu, scales)
}

/// The sticking impulse `P = −W⁺ v` (`v⁺ = 0`), if it exists and lies in
/// the friction cone.
fn stick(w: &Matrix3<f64>, v: &Vector3<f64>, mu: f64, scales: Scales) -> Option<Vector3<f64>> {
    let eig = SymmetricEigen::new(*w);
    let top = eig.eigenvalues.amax();
    let mut p = Vector3::zeros();
    for k in 0..3 {
        let lambda = eig.eigenvalues[k];
        if lambda > DEGENERATE * top {
            let e = eig.eigenvectors.column(k);
            p -= e * (e.dot(v) / lambda);
        }
    }
    // A velocity component no impulse can change (a planar model's
    // out-of-plane tangent moving) cannot be brought to rest.
    let residual = (w * p + v).norm();
    if residual > 1e-9 * scales.v {
        return None;
    }
    let tangential = Vector2::new(p.y, p.z).norm();
    (p.x >= 0.0 && tangential <= mu * p.x * (1.0 + 1e-12)).then_some(p)
}

/// The sliding impulse `P = P_n (1, −μ cos φ, −μ sin φ)` whose sliding
/// direction `ŝ = (cos φ, sin φ)` is that of the tangential velocity after
/// it. Roots of the slip condition are bracketed on a grid of the angle and
/// bisected; of several valid ones the most dissipative is taken.
fn slide(
    w: &Matrix3<f64>,
    v: &Vector3<f64>,
    mu: f64,
    scales: Scales,
) -> Result<Vector3<f64>, LocalFailure> {
    // With a = (1, −μ ŝ), D = (W a)_n and P_n = −v_n / D, the velocity after
    // is v⁺ = v + P_n W a; slip along ŝ means v⁺_t ∥ ŝ. Multiplied by
    // D (> 0 where valid), the condition is continuous in φ:
    // h(φ) = (D v_t − v_n (W a)_t) × ŝ = 0.
    let h = |phi: f64| -> f64 {
        let (s, c) = phi.sin_cos();
        let wa = w * Vector3::new(1.0, -mu * c, -mu * s);
        let d = wa.x;
        let y = Vector2::new(d * v.y - v.x * wa.y, d * v.z - v.x * wa.z);
        y.x * s - y.y * c
    };
    let candidate = |phi: f64| -> Option<(Vector3<f64>, f64)> {
        let (s, c) = phi.sin_cos();
        let a = Vector3::new(1.0, -mu * c, -mu * s);
        let wa = w * a;
        if wa.x <= 0.0 {
            return None;
        }
        let pn = -v.x / wa.x;
        let p = a * pn;
        let after = v + wa * pn;
        // Sliding along ŝ, not against it.
        let along = after.y * c + after.z * s;
        if along < -1e-9 * scales.v {
            return None;
        }
        // Kinetic energy change for this impulse: ΔT = P·v + ½ PᵀWP.
        Some((p, p.dot(v) + 0.5 * p.dot(&(w * p))))
    };
    let step = std::f64::consts::TAU / SLIDE_CELLS as f64;
    let mut best: Option<(Vector3<f64>, f64)> = None;
    let mut consider = |phi: f64| {
        if let Some((p, dt)) = candidate(phi)
            && best.is_none_or(|(_, b)| dt < b)
        {
            best = Some((p, dt));
        }
    };
    let mut a = 0.0;
    let mut ha = h(a);
    for k in 1..=SLIDE_CELLS {
        let b = step * k as f64;
        let hb = h(b);
        if ha == 0.0 {
            consider(a);
        } else if ha * hb < 0.0 {
            let (mut lo, mut hi, mut hlo) = (a, b, ha);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let hm = h(mid);
                if hm == 0.0 {
                    lo = mid;
                    hi = mid;
                    break;
                }
                if (hm < 0.0) == (hlo < 0.0) {
                    lo = mid;
                    hlo = hm;
                } else {
                    hi = mid;
                }
            }
            consider(0.5 * (lo + hi));
        }
        a = b;
        ha = hb;
    }
    best.map(|(p, _)| p).ok_or(LocalFailure::NoCoulombSolution)
}

/// The outcome of the block Gauss-Seidel iteration.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Blocks {
    /// Converged inelastic impulses, one per contact, and the sweeps taken.
    Converged(Vec<Vector3<f64>>, usize),
    /// A contact's local problem failed.
    Local(usize, LocalFailure),
    /// Not converged: sweeps done and the relative residual reached.
    NotConverged(usize, f64),
}

/// Largest number of Gauss-Seidel sweeps.
pub(crate) const MAX_SWEEPS: usize = 1000;
/// Relative fixed-point residual at which the sweeps stop.
pub(crate) const SWEEP_TOLERANCE: f64 = 1e-12;

/// The inelastic impulses of `m` simultaneous contacts: `w` is the
/// Delassus matrix (3m x 3m, row-major, blocks `W_ij`), `v` the free
/// velocities, `mu` the friction coefficients. One contact is solved
/// exactly; several by block Gauss-Seidel, each block by
/// [`local_impulse`], until a sweep changes no impulse by more than
/// [`SWEEP_TOLERANCE`] relative to the impulse scale; then the fixed-point
/// residual (a further sweep's change) is checked against the same bound.
pub(crate) fn inelastic_impulses(w: &[f64], v: &[Vector3<f64>], mu: &[f64]) -> Blocks {
    let m = v.len();
    let n = 3 * m;
    let block = |i: usize, j: usize| -> Matrix3<f64> {
        Matrix3::from_fn(|r, c| w[(3 * i + r) * n + 3 * j + c])
    };
    let scales = Scales {
        w: (0..n).map(|k| w[k * n + k]).fold(0.0, f64::max),
        v: v.iter().map(|x| x.norm()).fold(0.0, f64::max),
    };
    let mut p = vec![Vector3::zeros(); m];
    let p_scale = if scales.w > 0.0 {
        scales.v / scales.w
    } else {
        0.0
    };
    let sweep = |p: &mut [Vector3<f64>], update: bool| -> Result<f64, (usize, LocalFailure)> {
        let mut change: f64 = 0.0;
        for i in 0..m {
            let mut free = v[i];
            for (j, pj) in p.iter().enumerate() {
                if j != i {
                    free += block(i, j) * pj;
                }
            }
            let pi = local_impulse(&block(i, i), &free, mu[i], scales).map_err(|e| (i, e))?;
            change = change.max((pi - p[i]).norm());
            if update {
                p[i] = pi;
            }
        }
        Ok(change)
    };
    if m == 1 {
        return match local_impulse(&block(0, 0), &v[0], mu[0], scales) {
            Ok(p0) => Blocks::Converged(vec![p0], 1),
            Err(e) => Blocks::Local(0, e),
        };
    }
    let bound = SWEEP_TOLERANCE * p_scale.max(f64::MIN_POSITIVE);
    for it in 1..=MAX_SWEEPS {
        match sweep(&mut p, true) {
            Err((i, e)) => return Blocks::Local(i, e),
            Ok(change) if change <= bound => {
                return match sweep(&mut p, false) {
                    Err((i, e)) => Blocks::Local(i, e),
                    Ok(residual) if residual <= bound => Blocks::Converged(p, it),
                    Ok(residual) => Blocks::NotConverged(it, residual / p_scale),
                };
            }
            Ok(_) => {}
        }
    }
    // Slow (but steady) convergence may end within the bound.
    match sweep(&mut p, false) {
        Err((i, e)) => Blocks::Local(i, e),
        Ok(residual) if residual <= bound => Blocks::Converged(p, MAX_SWEEPS),
        Ok(residual) => Blocks::NotConverged(MAX_SWEEPS, residual / p_scale),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A free point mass m: W = I/m; hitting at v = (−1, 0.5, 0) with μ
    /// large sticks (P = −m v), with μ small slides with P_t = μ P_n
    /// opposing the slip.
    #[test]
    fn point_mass_sticks_or_slides() {
        let w = Matrix3::identity() * 0.5; // m = 2
        let v = Vector3::new(-1.0, 0.5, 0.0);
        let sc = Scales {
            w: 0.5,
            v: v.norm(),
        };
        let p = local_impulse(&w, &v, 1.0, sc).unwrap();
        assert!((p - Vector3::new(2.0, -1.0, 0.0)).norm() < 1e-14);
        let p = local_impulse(&w, &v, 0.1, sc).unwrap();
        assert!((p.x - 2.0).abs() < 1e-14);
        assert!((p.y + 0.2).abs() < 1e-12 && p.z.abs() < 1e-12, "{p:?}");
    }

    #[test]
    fn separating_contacts_take_no_impulse() {
        let w = Matrix3::identity();
        let sc = Scales { w: 1.0, v: 1.0 };
        let p = local_impulse(&w, &Vector3::new(0.3, 1.0, 0.0), 0.5, sc).unwrap();
        assert_eq!(p, Vector3::zeros());
    }
}
