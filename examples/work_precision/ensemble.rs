//! Radau5's two Jacobians on the stiff chain from many initial states.
//!
//! At tight tolerances a single run cannot rank the two: each run keeps
//! a handful of Jacobians, and which state each was taken at sets the
//! Newton iterations and the error estimates of the thousands of steps
//! after it, so a small change of the Jacobian or the initial state moves
//! the count by more than the differences' own evaluations. The mean over
//! perturbed initial states, with the standard error of the paired
//! difference, ranks them. (Evaluations and time only: the reference, and
//! so the error, belongs to the problem's own initial state.)

use std::fmt::Write as _;

use crate::runner::{self, Method, Problem};
use crate::support;

/// SplitMix64: a fixed, portable sequence for the perturbations.
struct SplitMix(u64);

impl SplitMix {
    /// Uniform in [-0.5, 0.5).
    fn centred(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// The initial states: the problem's, with the first joint's angle moved
/// by up to ±0.05 rad and the sprung joints' by up to ±5e-5 rad (speeds
/// unchanged: the chain starts at rest).
fn initial_states(problem: &Problem, states: usize) -> Vec<Vec<f64>> {
    let mut rng = SplitMix(20_261_224);
    let joints = problem.y0.len() / 2;
    (0..states)
        .map(|_| {
            let mut y0 = problem.y0.clone();
            for (j, q) in y0.iter_mut().enumerate().take(joints) {
                *q += rng.centred() * if j == 0 { 0.1 } else { 1e-4 };
            }
            y0
        })
        .collect()
}

/// Per rtol, over `states` initial states (the two methods alternating,
/// each first on every other state): the mean evaluations of each, the
/// mean of the paired difference (differences − exact) with its standard
/// error, how many states the exact run is the cheaper on, each method's
/// total wall time, and the states on which either run failed (left out
/// of the means). Markdown.
pub fn compare(problem: &Problem, rtols: &[f64], states: usize) -> String {
    let y0s = initial_states(problem, states);
    let mut s = format!(
        "### {}: Radau5's Jacobians over {states} initial states\n\n\
         First joint's angle moved by up to ±0.05 rad, the sprung joints' by up to \
         ±5e-5 rad; the two methods alternate, each first on every other state. \
         Difference: differences' evaluations − exact's, mean ± standard error.\n\n\
         | rtol | differences: mean evals | exact J: mean evals | difference | exact cheaper | wall s (exact J), total | failed |\n\
         |---:|---:|---:|---:|---:|---:|---:|\n",
        problem.title
    );
    for &rtol in rtols {
        let (mut fd, mut ex, mut d, mut d2) = (0.0, 0.0, 0.0, 0.0);
        let (mut t_fd, mut t_ex, mut wins, mut ok) = (0.0, 0.0, 0usize, 0usize);
        for (k, y0) in y0s.iter().enumerate() {
            let run = |m| runner::run_from(problem, m, rtol, y0);
            let (a, b) = if k % 2 == 0 {
                let a = run(Method::Radau5);
                (a, run(Method::Radau5Exact))
            } else {
                let b = run(Method::Radau5Exact);
                (run(Method::Radau5), b)
            };
            if a.failure.is_some() || b.failure.is_some() {
                continue;
            }
            ok += 1;
            let (ea, eb) = (a.total_evaluations as f64, b.total_evaluations as f64);
            fd += ea;
            ex += eb;
            d += ea - eb;
            d2 += (ea - eb) * (ea - eb);
            t_fd += a.wall_s;
            t_ex += b.wall_s;
            wins += usize::from(eb < ea);
        }
        let rtol_text = support::num(rtol);
        let failed = states - ok;
        if ok == 0 {
            let _ = writeln!(s, "| {rtol_text} | - | - | - | - | - | {failed} |");
            continue;
        }
        let n = ok as f64;
        let mean = d / n;
        let spread = if ok > 1 {
            // The sample variance of the differences over n, square-rooted.
            let se = ((d2 / n - mean * mean).max(0.0) / (n - 1.0)).sqrt();
            format!("{mean:.1} ± {se:.1}")
        } else {
            format!("{mean:.1}")
        };
        let _ = writeln!(
            s,
            "| {rtol_text} | {:.1} | {:.1} | {spread} | {wins} of {ok} | {t_fd:.3} ({t_ex:.3}) | {failed} |",
            fd / n,
            ex / n,
        );
    }
    s
}
