//! Linear combinations of Runge–Kutta stages, `out_i = y_i + h Σ_j a_j
//! k_{j,i}` and `out_i = h Σ_j a_j k_{j,i}`: the inner loops of every
//! explicit stepper.
//!
//! Each component's sum is formed exactly as the plain loop
//! `acc = 0.0; for j { acc += a_j * k_{j,i} }` forms it (the same operations
//! in the same order, no fused multiply-add, `0.0 +` kept so that a `−0`
//! first term still gives `+0`), so the results are bit for bit those of
//! that loop. What changes is only how the loop is compiled: the number of
//! stages is a constant (dispatched once per combination), the stage slices
//! are cut once with their length known, so the component loop has no
//! bounds checks, the stage loop is unrolled, and the components are
//! processed in SIMD lanes (which evaluate the same per-component
//! operations).

/// The first `J` stages of `k` (`n` components each, contiguous).
#[inline(always)]
pub(crate) fn stage_slices<const J: usize>(k: &[f64], n: usize) -> [&[f64]; J] {
    std::array::from_fn(|j| &k[j * n..(j + 1) * n])
}

/// `out_i = base_i + h Σ_{j<J} a_j ks_{j,i}` (`base = None`: `out_i = h Σ
/// …`) for `i < n`, with the stages given one slice each (at least `n`
/// entries each, as `out` and `base`).
#[inline(always)]
pub(crate) fn combine_stages<const J: usize>(
    out: &mut [f64],
    base: Option<&[f64]>,
    h: f64,
    a: &[f64; J],
    ks: [&[f64]; J],
    n: usize,
) {
    let ks: [&[f64]; J] = std::array::from_fn(|j| &ks[j][..n]);
    let out = &mut out[..n];
    match base {
        Some(y) => {
            let y = &y[..n];
            for i in 0..n {
                let mut acc = 0.0;
                for j in 0..J {
                    acc += a[j] * ks[j][i];
                }
                out[i] = y[i] + h * acc;
            }
        }
        None => {
            for i in 0..n {
                let mut acc = 0.0;
                for j in 0..J {
                    acc += a[j] * ks[j][i];
                }
                out[i] = h * acc;
            }
        }
    }
}

/// The same for any number of stages (the fallback of [`combine`]).
fn combine_any(out: &mut [f64], base: Option<&[f64]>, h: f64, a: &[f64], k: &[f64], n: usize) {
    for i in 0..n {
        let mut acc = 0.0;
        for (j, aj) in a.iter().enumerate() {
            acc += aj * k[j * n + i];
        }
        out[i] = match base {
            Some(y) => y[i] + h * acc,
            None => h * acc,
        };
    }
}

/// `out_i = base_i + h Σ_j a_j k_{j,i}` over the stages `j < a.len()` of
/// `k` (`n` components each); with `base = None`, `out_i = h Σ_j a_j
/// k_{j,i}`. `out` and `base` have at least `n` entries, `k` at least
/// `a.len() · n`.
#[inline(always)]
pub(crate) fn combine(
    out: &mut [f64],
    base: Option<&[f64]>,
    h: f64,
    a: &[f64],
    k: &[f64],
    n: usize,
) {
    macro_rules! dispatch {
        ($($j:literal)*) => {
            match a.len() {
                $($j => {
                    if let Ok(a) = <&[f64; $j]>::try_from(a) {
                        return combine_stages::<$j>(out, base, h, a, stage_slices(k, n), n);
                    }
                })*
                _ => {}
            }
        };
    }
    // Dopri5 and Ode45 use 1..=7 stages, Dop853 up to 16.
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    combine_any(out, base, h, a, k, n);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plain loop the combination must reproduce bit for bit.
    fn reference(base: Option<&[f64]>, h: f64, a: &[f64], k: &[f64], n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let mut acc = 0.0;
                for (j, aj) in a.iter().enumerate() {
                    acc += aj * k[j * n + i];
                }
                base.map_or(h * acc, |y| y[i] + h * acc)
            })
            .collect()
    }

    #[test]
    fn bit_identical_to_the_plain_loop_for_every_stage_count() {
        // Values of mixed magnitude and sign, so that the order of the sum
        // shows in the last bits; −0.0 entries check the `0.0 +` start.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            x * 10f64.powi((state % 17) as i32 - 8)
        };
        for n in [0usize, 1, 2, 3, 13, 17] {
            for stages in 1..=18 {
                let a: Vec<f64> = (0..stages).map(|_| next()).collect();
                let mut k: Vec<f64> = (0..stages * n).map(|_| next()).collect();
                if let Some(first) = k.first_mut() {
                    *first = -0.0;
                }
                let mut y: Vec<f64> = (0..n).map(|_| next()).collect();
                if let Some(first) = y.first_mut() {
                    // With −0 + h·(±0) the sign of the sum's zero shows.
                    *first = -0.0;
                }
                let h = next().abs();
                for base in [Some(&y[..]), None] {
                    let mut out = vec![f64::NAN; n];
                    combine(&mut out, base, h, &a, &k, n);
                    let want = reference(base, h, &a, &k, n);
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&out), bits(&want), "n {n}, {stages} stages");
                }
            }
        }
    }
}
