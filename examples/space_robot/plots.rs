//! PNG plots of the space robot run, drawn with `plotters` in pure Rust.
//!
//! No system font is needed: the text is drawn with a TTF font bundled by the
//! `epaint_default_fonts` crate and registered with plotters' `ab_glyph`
//! support.

use std::error::Error;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::output::{angular_momentum, linear_momentum, relative_drift};
use crate::sim::Row;

/// Size of every figure, pixels.
const SIZE: (u32, u32) = (1000, 800);

/// Font family name the plots use (registered by [`register_fonts`]).
const FONT: &str = "sans-serif";

/// Line colours of the first, second and third component.
const COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

/// Drift values below this are left out of the log plot (exact zeros, e.g. at t = 0).
const DRIFT_FLOOR: f64 = 1e-17;

/// One panel of a stacked figure: its y axis label and its values.
struct Panel {
    label: String,
    values: Vec<f64>,
}

/// Writes every plot into `dir` and returns the names of the files written.
pub fn write_all(dir: &Path, rows: &[Row]) -> Result<Vec<String>, String> {
    register_fonts()?;
    let times: Vec<f64> = rows.iter().map(|r| r.t).collect();
    let figures: [(&str, &str, Vec<Panel>); 6] = [
        (
            "position.png",
            "Satellite centre of mass position, relative to t = 0",
            position(rows),
        ),
        (
            "velocity.png",
            "Satellite centre of mass velocity (inertial components)",
            velocity(rows),
        ),
        (
            "euler_angles.png",
            "Satellite orientation: body-fixed 1-2-3 Euler angles",
            euler_angles(rows),
        ),
        (
            "angular_velocity.png",
            "Satellite angular velocity (body components)",
            angular_velocity(rows),
        ),
        ("arm_angles.png", "Prescribed arm angles", arm_angles(rows)),
        (
            "angular_momentum.png",
            "Angular momentum about the system centre of mass (inertial components)",
            momentum(rows),
        ),
    ];
    let mut written = Vec::new();
    for (name, title, panels) in &figures {
        let path = dir.join(name);
        stacked(&path, title, &times, panels).map_err(|e| draw_error(&path, e.as_ref()))?;
        written.push(name.to_string());
    }
    let path = dir.join("momentum_drift.png");
    drift(&path, rows).map_err(|e| draw_error(&path, e.as_ref()))?;
    written.push("momentum_drift.png".to_string());
    Ok(written)
}

/// Message for a plot that could not be drawn or written.
fn draw_error(path: &Path, error: &dyn Error) -> String {
    format!("cannot write plot '{}': {error}", path.display())
}

/// Registers the bundled font under [`FONT`].
fn register_fonts() -> Result<(), String> {
    register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| "the bundled plot font could not be loaded".to_string())
}

/// Builds a panel from a label and a function of the row.
fn panel(label: &str, rows: &[Row], f: impl Fn(&Row) -> f64) -> Panel {
    Panel {
        label: label.to_string(),
        values: rows.iter().map(f).collect(),
    }
}

/// x - x0, y - y0, z - z0.
fn position(rows: &[Row]) -> Vec<Panel> {
    let Some(r0) = rows.first() else {
        return Vec::new();
    };
    vec![
        panel("x - x(0)  (m)", rows, |r| r.x - r0.x),
        panel("y - y(0)  (m)", rows, |r| r.y - r0.y),
        panel("z - z(0)  (m)", rows, |r| r.z - r0.z),
    ]
}

/// vx, vy, vz.
fn velocity(rows: &[Row]) -> Vec<Panel> {
    vec![
        panel("vx  (m/s)", rows, |r| r.vx),
        panel("vy  (m/s)", rows, |r| r.vy),
        panel("vz  (m/s)", rows, |r| r.vz),
    ]
}

/// phi, theta, psi in degrees.
fn euler_angles(rows: &[Row]) -> Vec<Panel> {
    vec![
        panel("φ  (deg)", rows, |r| r.phi.to_degrees()),
        panel("θ  (deg)", rows, |r| r.theta.to_degrees()),
        panel("ψ  (deg)", rows, |r| r.psi.to_degrees()),
    ]
}

/// wx, wy, wz.
fn angular_velocity(rows: &[Row]) -> Vec<Panel> {
    vec![
        panel("ωx  (rad/s)", rows, |r| r.wx),
        panel("ωy  (rad/s)", rows, |r| r.wy),
        panel("ωz  (rad/s)", rows, |r| r.wz),
    ]
}

/// theta_y, theta_z in degrees.
fn arm_angles(rows: &[Row]) -> Vec<Panel> {
    vec![
        panel("θy  (deg)", rows, |r| r.theta_y.to_degrees()),
        panel("θz  (deg)", rows, |r| r.theta_z.to_degrees()),
    ]
}

/// hx, hy, hz.
fn momentum(rows: &[Row]) -> Vec<Panel> {
    vec![
        panel("Hx  (kg m²/s)", rows, |r| r.hx),
        panel("Hy  (kg m²/s)", rows, |r| r.hy),
        panel("Hz  (kg m²/s)", rows, |r| r.hz),
    ]
}

/// Draws `panels` stacked vertically against `times`, with a common title.
fn stacked(
    path: &Path,
    title: &str,
    times: &[f64],
    panels: &[Panel],
) -> Result<(), Box<dyn Error>> {
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, (FONT, 26))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    let (t0, t1) = time_range(times);
    for (i, (area, panel)) in areas.iter().zip(panels).enumerate() {
        let (lo, hi) = value_range(&panel.values);
        let last = i + 1 == panels.len();
        let mut chart = ChartBuilder::on(area)
            .margin_left(10)
            .margin_right(25)
            .margin_top(8)
            .x_label_area_size(if last { 60 } else { 32 })
            .y_label_area_size(105)
            .build_cartesian_2d(t0..t1, lo..hi)?;
        let step = (hi - lo) / 5.0;
        chart
            .configure_mesh()
            .x_labels(10)
            .y_labels(5)
            .x_desc(if last { "time t (s)" } else { "" })
            .y_desc(panel.label.as_str())
            .y_label_formatter(&|v: &f64| tick_label(*v, step, lo.abs().max(hi.abs())))
            .x_label_formatter(&|v: &f64| format!("{v}"))
            .label_style((FONT, 17))
            .axis_desc_style((FONT, 19))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let points = times.iter().copied().zip(panel.values.iter().copied());
        chart.draw_series(LineSeries::new(
            points,
            COLORS[i % COLORS.len()].stroke_width(2),
        ))?;
    }
    root.present()?;
    Ok(())
}

/// Draws |H(t) - H(0)| / |H(0)| and |P(t) - P(0)| / |P(0)| on a log scale.
///
/// The y axis is linear in log10 of the drift, labelled in powers of ten,
/// which gives one labelled grid line per decade whatever the range.
fn drift(path: &Path, rows: &[Row]) -> Result<(), Box<dyn Error>> {
    let times: Vec<f64> = rows.iter().map(|r| r.t).collect();
    let series = [
        (
            "angular momentum  |H(t) - H(0)| / |H(0)|",
            relative_drift(rows, angular_momentum),
        ),
        (
            "linear momentum  |P(t) - P(0)| / |P(0)|",
            relative_drift(rows, linear_momentum),
        ),
    ];
    let (lo, hi) = decade_range(series.iter().flat_map(|(_, d)| d.iter().copied()));
    // One decade of headroom for the legend.
    let hi = hi + 1.0;
    let (t0, t1) = time_range(&times);
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled("Relative drift of the conserved momenta", (FONT, 26))?;
    let mut chart = ChartBuilder::on(&root)
        .margin_left(10)
        .margin_right(25)
        .margin_top(8)
        .x_label_area_size(60)
        .y_label_area_size(105)
        .build_cartesian_2d(t0..t1, lo..hi)?;
    chart
        .configure_mesh()
        .x_labels(10)
        .y_labels((hi - lo) as usize + 1)
        .x_desc("time t (s)")
        .y_desc("relative drift (log scale)")
        .y_label_formatter(&|v: &f64| decade_label(*v))
        .x_label_formatter(&|v: &f64| format!("{v}"))
        .label_style((FONT, 17))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, (label, values)) in series.iter().enumerate() {
        let color = COLORS[i];
        let points = times
            .iter()
            .copied()
            .zip(values.iter().copied())
            .filter(|&(_, d)| d.is_finite() && d >= DRIFT_FLOOR)
            .map(|(t, d)| (t, d.log10()));
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))?
            .label(*label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x - 5, y), (x + 15, y)], color.stroke_width(3))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font((FONT, 18))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// Label `1e<k>` of a log10 axis tick at `v` if `v` is the whole number `k`,
/// empty otherwise.
fn decade_label(v: f64) -> String {
    let k = v.round();
    if (v - k).abs() < 1e-6 {
        format!("1e{k}")
    } else {
        String::new()
    }
}

/// Time axis range.
fn time_range(times: &[f64]) -> (f64, f64) {
    let t0 = times.first().copied().unwrap_or(0.0);
    let t1 = times.last().copied().unwrap_or(1.0);
    if t1 > t0 { (t0, t1) } else { (t0, t0 + 1.0) }
}

/// A y range holding `values` with a small margin. Nearly constant values
/// (such as conserved momentum components) get a range of at least 0.1 % of
/// their magnitude, so they show as the flat lines they are rather than as
/// magnified round-off.
fn value_range(values: &[f64]) -> (f64, f64) {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return (-1.0, 1.0);
    }
    let magnitude = lo.abs().max(hi.abs());
    let pad = (0.05 * (hi - lo)).max(5e-4 * magnitude);
    if pad > 0.0 {
        (lo - pad, hi + pad)
    } else {
        (lo - 1.0, hi + 1.0)
    }
}

/// The whole decades `(floor, ceil)` of log10 of the values at or above
/// [`DRIFT_FLOOR`].
fn decade_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v >= DRIFT_FLOOR)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (DRIFT_FLOOR.log10(), DRIFT_FLOOR.log10() + 2.0);
    }
    let (lo, hi) = (lo.log10().floor(), hi.log10().ceil());
    if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
}

/// Label of a linear-axis tick at `v`, for ticks `step` apart on an axis
/// whose largest absolute value is `magnitude`.
fn tick_label(v: f64, step: f64, magnitude: f64) -> String {
    if !(step > 0.0 && step.is_finite()) {
        return format!("{v}");
    }
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    let digits = (magnitude / step).log10().ceil().max(1.0) as usize;
    if !(1e-3..1e6).contains(&magnitude) || digits > 7 {
        format!("{:.*e}", digits.min(8), v)
    } else {
        let decimals = (-step.log10()).ceil().max(0.0) as usize;
        format!("{:.*}", decimals.min(8), v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        assert_eq!(value_range(&[0.0, 0.0]), (-1.0, 1.0));
        let (lo, hi) = value_range(&[100.0, 100.0 + 1e-10]);
        assert!(lo < 99.96 && hi > 100.04, "{lo} {hi}");
        assert_eq!(decade_range([0.0, 3e-13, 2e-10].into_iter()), (-13.0, -9.0));
        assert_eq!(decade_range([0.0, 1e-12].into_iter()), (-12.0, -11.0));
        assert_eq!(decade_range([0.0].into_iter()), (-17.0, -15.0));
        assert_eq!(decade_label(-12.0), "1e-12");
        assert_eq!(decade_label(-12.5), "");
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(0.5, 0.1, 1.0), "0.5");
        assert_eq!(tick_label(-1e-18, 0.1, 1.0), "0.0");
        assert_eq!(tick_label(250.0, 50.0, 300.0), "250");
        assert_eq!(tick_label(1.5e-5, 5e-6, 2e-5), "1.5e-5");
    }
}
