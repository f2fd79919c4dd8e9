//! The sweep's walk over the pairs (speed, ancestor speed): the entries of
//! `∂τ/∂δq`, `∂τ/∂u` and `M` from the per-speed rows and columns the
//! sweep packed ([`crate::derivatives::SweepBuffers`]), O(n d) pairs.
//!
//! Each entry is a few dot products of 6 to 18 terms. They are summed in
//! four partial sums by index mod 4, then the tail in order, so that the
//! AVX2 build of the walk (detected at run time; one register per four
//! sums) and the portable one give the same bits.

use crate::Model;
use crate::derivatives::{SweepBuffers, TangentBuffers};
use crate::workspace::KinematicsBuffers;

/// `Σ a_i b_i` in four partial sums (index mod 4), then the `N mod 4` last
/// terms in order.
#[inline(always)]
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = [0.0f64; 4];
    let body = N - N % 4;
    let mut i = 0;
    while i < body {
        for l in 0..4 {
            s[l] += a[i + l] * b[i + l];
        }
        i += 4;
    }
    let mut tail = 0.0;
    for k in body..N {
        tail += a[k] * b[k];
    }
    ((s[0] + s[2]) + (s[1] + s[3])) + tail
}

/// The first `M` entries of `a`.
#[inline(always)]
fn head<const N: usize, const M: usize>(a: &[f64; N]) -> &[f64; M] {
    a[..M].try_into().expect("M ≤ N")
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
) {
    let nu = model.nu;
    let (row, cq) = (&s.row[x], &s.col_q[y]);
    let mut q = dot(cq, row);
    let body = model.speed_body[x];
    if s.parent_fixed[x] && body == model.speed_body[y] {
        // x's axis is fixed in the parent: it does not turn with y.
        q -= kin.partial_twist[y]
            .cross_motion(&kin.partial_twist[x])
            .dot(&b.subtree_wrench[body]);
    }
    let at = y * nu + x;
    dq[at] += q;
    du[at] += dot(&s.col_u[y], head(row));
    let s_y: &[f64; 6] = cq[12..].try_into().expect("18 - 12 = 6");
    m[at] = dot(s_y, head(row));
}

#[inline(always)]
fn walk(
    model: &Model,
    kin: &KinematicsBuffers,
    b: &TangentBuffers,
    s: &SweepBuffers,
    dq: &mut [f64],
    du: &mut [f64],
    m: &mut [f64],
) {
    let nu = model.nu;
    for c in 0..nu {
        let kc = model.speed_body[c];
        below(model, kin, b, s, c, c, dq, du, m);
        let mut next = model.speed_tree.lambda[c];
        while let Some(r) = next {
            below(model, kin, b, s, c, r, dq, du, m);
            if model.speed_body[r] == kc {
                below(model, kin, b, s, r, c, dq, du, m);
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
    walk(model, kin, b, s, dq, du, m);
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
    walk(model, kin, b, s, dq, du, m);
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
                walk(&model, &ws.kin, &d.pass, &d.sweep, &mut dq, &mut du, &mut m);
            }
            [dq, du, m].map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        };
        let (narrow, wide) = (run(false), run(true));
        assert_eq!(narrow, wide);
        // The walk wrote M's tree pairs (the caller zeroes the rest).
        assert!(narrow[2].iter().any(|&x| f64::from_bits(x).is_finite()));
    }

    #[test]
    fn dot_sums_in_its_stated_order() {
        let a: [f64; 6] = [1e16, 1.0, -1e16, 1.0, 3.0, 0.5];
        let b = [1.0; 6];
        // Lanes: (1e16 + -1e16) + (1 + 1) = 2, then the tail 3, 0.5.
        assert_eq!(dot(&a, &b), 5.5);
        let a: [f64; 3] = [1.0, 2.0, 3.0];
        assert_eq!(dot(&a, &[4.0, 5.0, 6.0]), 32.0);
    }
}
