//! Radau5's two Jacobians on the stiff chain from many initial states.
//!
//! At tight tolerances a single run cannot rank the two: each run keeps
//! a handful of Jacobians, and which state each was taken at sets the
//! Newton iterations and the error estimates of the thousands of steps
//! after it, so a change of the Jacobian by round-off moves the count by
//! up to about 0.6 %. The mean over perturbed initial states, with the
//! standard error of the paired difference, ranks them.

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

/// Per rtol, over `states` initial states (the two methods alternating
/// state by state): the mean evaluations of each, the mean of the paired
/// difference (differences − exact) with its standard error, how many
/// states the exact run is the cheaper on, and each method's total wall
/// time. Markdown.
pub fn compare(problem: &Problem, rtols: &[f64], states: usize) -> String {
    let y0s = initial_states(problem, states);
    let mut s = format!(
        "### {}: Radau5's Jacobians over {states} initial states\n\n\
         First joint's angle moved by up to ±0.05 rad, the sprung joints' by up to \
         ±5e-5 rad; the two methods alternate state by state. Difference: \
         differences' evaluations − exact's, mean ± standard error.\n\n\
         | rtol | differences: mean evals | exact J: mean evals | difference | exact cheaper | wall s (exact J), total |\n\
         |---:|---:|---:|---:|---:|---:|\n",
        problem.title
    );
    for &rtol in rtols {
        let (mut fd, mut ex, mut d, mut d2) = (0.0, 0.0, 0.0, 0.0);
        let (mut t_fd, mut t_ex, mut wins, mut failed) = (0.0, 0.0, 0, 0);
        for y0 in &y0s {
            let a = runner::run_from(problem, Method::Radau5, rtol, y0);
            let b = runner::run_from(problem, Method::Radau5Exact, rtol, y0);
            if a.failure.is_some() || b.failure.is_some() {
                failed += 1;
                continue;
            }
            let (ea, eb) = (a.total_evaluations as f64, b.total_evaluations as f64);
            fd += ea;
            ex += eb;
            d += ea - eb;
            d2 += (ea - eb) * (ea - eb);
            t_fd += a.wall_s;
            t_ex += b.wall_s;
            wins += usize::from(eb < ea);
        }
        let n = (states - failed) as f64;
        let mean = d / n;
        let se = ((d2 / n - mean * mean).max(0.0) / (n - 1.0).max(1.0)).sqrt();
        let _ = writeln!(
            s,
            "| {} | {:.1} | {:.1} | {mean:.1} ± {se:.1} | {wins} of {} | {t_fd:.3} ({t_ex:.3}) |",
            support::num(rtol),
            fd / n,
            ex / n,
            states - failed
        );
    }
    s
}
