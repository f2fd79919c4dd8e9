//! Landing the last step exactly on `t_end`.

/// The step `(h, t_new)` to take from `t` with the controller's signed step
/// `h`, where `r = t_end − t` remains: if `|r| ≤ 1.1 |h|` the step is
/// stretched to `t_end` (and `t_new = t_end` exactly), if `|r| < 2 |h|` it is
/// split into two halves, so that no sliver step is taken; otherwise `h`.
#[inline]
pub(crate) fn land_on_end(t: f64, t_end: f64, r: f64, h: f64) -> (f64, f64) {
    if r.abs() <= 1.1 * h.abs() {
        (r, t_end)
    } else if r.abs() < 2.0 * h.abs() {
        (0.5 * r, t + 0.5 * r)
    } else {
        (h, t + h)
    }
}
