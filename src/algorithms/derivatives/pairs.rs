//! The sweep's walk over the pairs (speed, ancestor speed): the entries of
//! `∂τ/∂δq`, `∂τ/∂u` and `M` from the per-speed rows and columns the
//! sweep packed ([`crate::derivatives::SweepBuffers`]), O(n d) pairs.
//!
//! Each entry is a few dot products of 6-vectors, packed in groups of 8
//! lanes (the last two zero): with `row = (A, B, D)`, `col_q = (γ, β, S)`
//! and `col_u = (κ, seen)`,
//!
//! ```text
//! ∂τ/∂δq: Σ_l (γ_l A_l + β_l B_l) + S_l D_l,   ∂τ/∂u: Σ_l κ_l A_l + seen_l B_l,
//! M: Σ_l S_l A_l,
//! ```
//!
//! each lane's terms added in that order, then the 8 lanes as
//! `((v0 + v4) + (v2 + v6)) + ((v1 + v5) + (v3 + v7))`: the order of a
//! vector register's horizontal sum, so the AVX2 build of the walk
//! (detected at run time) and the portable one give the same bits.

use crate::Model;
use crate::derivatives::{SweepBuffers, TangentBuffers};
use crate::workspace::KinematicsBuffers;

/// The three lane sums of the pair (row, columns): `(q, u, m)` lane by
/// lane (see the module docs).
#[inline(always)]
fn lanes(row: &[f64; 24], cq: &[f64; 24], cu: &[f64; 16]) -> [[f64; 8]; 3] {
    let mut v = [[0.0; 8]; 3];
    for l in 0..8 {
        v[0][l] = (cq[l] * row[l] + cq[8 + l] * row[8 + l]) + cq[16 + l] * row[16 + l];
        v[1][l] = cu[l] * row[l] + cu[8 + l] * row[8 + l];
        v[2][l] = cq[16 + l] * row[l];
    }
    v
}

/// The horizontal sum `((v0 + v4) + (v2 + v6)) + ((v1 + v5) + (v3 + v7))`.
#[inline(always)]
fn horizontal(v: &[f64; 8]) -> f64 {
    let t = [v[0] + v[4], v[1] + v[5], v[2] + v[6], v[3] + v[7]];
    (t[0] + t[2]) + (t[1] + t[3])
}

/// `(q, u, m)` of the pair, portable.
#[inline(always)]
fn pair_sums_portable(row: &[f64; 24], cq: &[f64; 24], cu: &[f64; 16]) -> [f64; 3] {
    lanes(row, cq, cu).map(|v| horizontal(&v))
}

/// `(q, u, m)` of the pair in 256-bit registers (lanes 0–3 and 4–7).
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn pair_sums_avx2(row: &[f64; 24], cq: &[f64; 24], cu: &[f64; 16]) -> [f64; 3] {
    use std::arch::x86_64::{
        __m256d, _mm_add_pd, _mm_cvtsd_f64, _mm_unpackhi_pd, _mm256_add_pd, _mm256_castpd256_pd128,
        _mm256_extractf128_pd, _mm256_loadu_pd, _mm256_mul_pd,
    };
    // SAFETY: every load reads 4 entries at an offset ≤ len − 4 of its array.
    let ld = |a: &[f64], at: usize| unsafe { _mm256_loadu_pd(a[at..at + 4].as_ptr()) };
    let r: [__m256d; 6] = std::array::from_fn(|k| ld(row, 4 * k));
    let q: [__m256d; 6] = std::array::from_fn(|k| ld(cq, 4 * k));
    let u: [__m256d; 4] = std::array::from_fn(|k| ld(cu, 4 * k));
    let (mul, add) = (_mm256_mul_pd, _mm256_add_pd);
    let half = |h: usize| {
        [
            add(
                add(mul(q[h], r[h]), mul(q[2 + h], r[2 + h])),
                mul(q[4 + h], r[4 + h]),
            ),
            add(mul(u[h], r[h]), mul(u[2 + h], r[2 + h])),
            mul(q[4 + h], r[h]),
        ]
    };
    let (lo, hi) = (half(0), half(1));
    std::array::from_fn(|k| {
        // t = (v0 + v4, v1 + v5, v2 + v6, v3 + v7), then (t0 + t2) + (t1 + t3).
        let t = add(lo[k], hi[k]);
        let s = _mm_add_pd(_mm256_castpd256_pd128(t), _mm256_extractf128_pd::<1>(t));
        _mm_cvtsd_f64(_mm_add_pd(s, _mm_unpackhi_pd(s, s)))
    })
}

/// Entry (x, y) with x's body in the subtree of y's joint, added to the
/// force elements' terms already in `dq` and `du`; `m` set.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn below(
    model: &Model,
    kin: &KinematicsBuffers,
    b: &TangentBuffers,
    s: &SweepBuffers,
    x: usize,
    y: usize,
    dq: &mut [f64],
    du: &mut [f64],
    m: &mut [f64],
    sums: &impl Fn(&[f64; 24], &[f64; 24], &[f64; 16]) -> [f64; 3],
) {
    let nu = model.nu;
    let [mut q, u, mass] = sums(&s.row[x], &s.col_q[y], &s.col_u[y]);
    let body = model.speed_body[x];
    if s.parent_fixed[x] && body == model.speed_body[y] {
        // x's axis is fixed in the parent: it does not turn with y.
        q -= kin.partial_twist[y]
            .cross_motion(&kin.partial_twist[x])
            .dot(&b.subtree_wrench[body]);
    }
    let at = y * nu + x;
    dq[at] += q;
    du[at] += u;
    m[at] = mass;
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn walk(
    model: &Model,
    kin: &KinematicsBuffers,
    b: &TangentBuffers,
    s: &SweepBuffers,
    dq: &mut [f64],
    du: &mut [f64],
    m: &mut [f64],
    sums: impl Fn(&[f64; 24], &[f64; 24], &[f64; 16]) -> [f64; 3],
) {
    let nu = model.nu;
    for c in 0..nu {
        let kc = model.speed_body[c];
        below(model, kin, b, s, c, c, dq, du, m, &sums);
        let mut next = model.speed_tree.lambda[c];
        while let Some(r) = next {
            below(model, kin, b, s, c, r, dq, du, m, &sums);
            if model.speed_body[r] == kc {
                below(model, kin, b, s, r, c, dq, du, m, &sums);
                // M exactly symmetric (S_c · Ic S_r and S_r · Ic S_c differ
                // by round-off).
                m[c * nu + r] = m[r * nu + c];
            } else {
                // r above c's joint: its axis dotted with c's subtree
                // wrench tangents.
                let sr = &kin.partial_twist[r];
                let at = c * nu + r;
                dq[at] += sr.dot(&s.gq[c]);
                du[at] += sr.dot(&s.gu[c]);
                m[at] = m[r * nu + c];
            }
            next = model.speed_tree.lambda[r];
        }
    }
}

/// [`walk`] compiled for AVX2: the same sums, four lanes a register.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn walk_avx2(
    model: &Model,
    kin: &KinematicsBuffers,
    b: &TangentBuffers,
    s: &SweepBuffers,
    dq: &mut [f64],
    du: &mut [f64],
    m: &mut [f64],
) {
    // SAFETY: this function runs only where the CPU has AVX2.
    walk(model, kin, b, s, dq, du, m, |r, q, u| unsafe {
        pair_sums_avx2(r, q, u)
    });
}

/// Every pair's entries of `dq`, `du` (nu x nu column-major, holding the
/// force elements' terms) and `m`.
pub(super) fn fill(
    model: &Model,
    kin: &KinematicsBuffers,
    b: &TangentBuffers,
    s: &SweepBuffers,
    dq: &mut [f64],
    du: &mut [f64],
    m: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (detected just above), the one
        // requirement of calling a `target_feature(enable = "avx2")` function.
        unsafe { walk_avx2(model, kin, b, s, dq, du, m) };
        return;
    }
    walk(model, kin, b, s, dq, du, m, pair_sums_portable);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DynamicsDerivatives, Workspace};

    /// The AVX2 walk and the portable one give the same bits, on a tree
    /// with a free base (branches, same-body and ancestor pairs).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn wide_registers_change_no_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("skipped: this CPU has no AVX2, only the portable path runs");
            return;
        }
        let model = crate::models::floating_tree::floating_tree(3, 4).unwrap();
        let (q, u) = crate::models::floating_tree::sample_state(&model);
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        model
            .udot_derivatives(&mut ws, &mut d, 0.0, &q, &u)
            .unwrap();
        let n = model.nu * model.nu;
        let start: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let run = |wide: bool| {
            let (mut dq, mut du, mut m) = (start.clone(), start.clone(), vec![f64::NAN; n]);
            if wide {
                // SAFETY: AVX2 detected above.
                unsafe { walk_avx2(&model, &ws.kin, &d.pass, &d.sweep, &mut dq, &mut du, &mut m) };
            } else {
                walk(
                    &model,
                    &ws.kin,
                    &d.pass,
                    &d.sweep,
                    &mut dq,
                    &mut du,
                    &mut m,
                    pair_sums_portable,
                );
            }
            [dq, du, m].map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        };
        let (narrow, wide) = (run(false), run(true));
        assert_eq!(narrow, wide);
        // The walk wrote M's tree pairs (the caller zeroes the rest).
        assert!(narrow[2].iter().any(|&x| f64::from_bits(x).is_finite()));
    }

    /// The walk's entries against the tangent pass, direction by
    /// direction (the reference path): a free root (pairs within one
    /// body, its axes fixed in the parent), branches and ancestor pairs.
    #[test]
    fn the_walk_gives_the_tangent_reference() {
        let model = crate::models::floating_tree::floating_tree(3, 4).unwrap();
        let (q, u) = crate::models::floating_tree::sample_state(&model);
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        model
            .udot_derivatives(&mut ws, &mut d, 0.0, &q, &u)
            .unwrap();
        let mut r = DynamicsDerivatives::new(&model);
        r.use_tangent_reference(true);
        model
            .udot_derivatives(&mut ws, &mut r, 0.0, &q, &u)
            .unwrap();
        for (what, a, b) in [
            ("∂τ/∂δq", &d.dtau_dq, &r.dtau_dq),
            ("∂τ/∂u", &d.dtau_du, &r.dtau_du),
            ("M", &d.mass_matrix, &r.mass_matrix),
        ] {
            let scale = b.amax().max(1.0);
            assert!(
                (a - b).amax() <= 1e-12 * scale,
                "{what}: {}",
                (a - b).amax()
            );
            assert!(b.amax() > 0.1, "{what}: a zero reference sees nothing");
        }
        assert_eq!(
            d.mass_matrix,
            d.mass_matrix.transpose(),
            "M exactly symmetric"
        );
    }

    /// The lane sums follow the stated order (a cancellation shows it).
    #[test]
    fn pair_sums_follow_their_stated_order() {
        let mut row = [0.0; 24];
        let mut cq = [0.0; 24];
        let mut cu = [0.0; 16];
        // q: lanes 0 and 4 cancel (1e16 − 1e16), lane 1 carries 1 and lane
        // 5 carries 2: 3, where a left-to-right sum would lose the 1 (2).
        for (l, v) in [(0, 1e16), (1, 1.0), (4, -1e16), (5, 2.0)] {
            row[l] = 1.0;
            cq[l] = v;
        }
        cu[..8].copy_from_slice(&[3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        // u: lanes 0, 2 and 3: ((3 + 0) + (5 + 0)) + ((0 + 0) + (7 + 0)) = 15
        // only if each pair is added (a difference anywhere changes 15).
        for (l, v) in [(2, 5.0), (3, 7.0)] {
            row[l] = 1.0;
            cu[l] = v;
        }
        cq[16] = 0.5;
        let [q, u, m] = pair_sums_portable(&row, &cq, &cu);
        assert_eq!(q, 3.0);
        assert_eq!(u, 15.0);
        assert_eq!(m, 0.5);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 detected just above.
            assert_eq!(unsafe { pair_sums_avx2(&row, &cq, &cu) }, [q, u, m]);
        }
    }
}
