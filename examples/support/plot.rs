//! PNG figures drawn with `plotters` in pure Rust.
//!
//! No system font is needed: the text is drawn with a TTF font bundled by the
//! `epaint_default_fonts` crate and registered with plotters' `ab_glyph`
//! support ([`register_fonts`], called by every drawing function here).
//!
//! - [`write_figures`] / [`stacked`]: panels stacked against time;
//! - [`log_series`]: positive series against time on a log scale (drifts);
//! - [`xy`]: curves in a plane, same scale on both axes (orbits).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use super::Error;

/// Size of every figure, pixels.
pub const SIZE: (u32, u32) = (1000, 800);

/// Font family name the plots use (registered by [`register_fonts`]).
pub const FONT: &str = "sans-serif";

/// Line colours of the first, second and third series.
pub const COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

/// Values below this are left out of log plots (exact zeros, e.g. a drift at t = 0).
pub const LOG_FLOOR: f64 = 1e-17;

/// One panel of a stacked figure: its y axis label and its values.
pub struct Panel {
    /// Y axis label, with the unit.
    pub label: String,
    /// One value per time.
    pub values: Vec<f64>,
}

/// The panel `label` with `f` of every row.
pub fn panel<R>(label: &str, rows: &[R], f: impl Fn(&R) -> f64) -> Panel {
    Panel {
        label: label.to_string(),
        values: rows.iter().map(f).collect(),
    }
}

/// A figure of panels stacked vertically against time.
pub struct Figure {
    /// File name in the output directory, e.g. `position.png`.
    pub file: String,
    /// Title above the panels.
    pub title: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// A figure named `file` with `title` and `panels`.
    pub fn new(file: &str, title: &str, panels: Vec<Panel>) -> Self {
        Self {
            file: file.to_string(),
            title: title.to_string(),
            panels,
        }
    }
}

/// Draws every figure into `dir` against `times` and returns the names of
/// the files written.
pub fn write_figures(dir: &Path, times: &[f64], figures: &[Figure]) -> Result<Vec<String>, Error> {
    let mut written = Vec::with_capacity(figures.len());
    for figure in figures {
        stacked(
            &dir.join(&figure.file),
            &figure.title,
            times,
            &figure.panels,
        )?;
        written.push(figure.file.clone());
    }
    Ok(written)
}

/// Registers the bundled font under [`FONT`].
pub fn register_fonts() -> Result<(), Error> {
    register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| Error::Run("the bundled plot font could not be loaded".to_string()))
}

/// The failure to draw or write the plot `path`.
fn draw_error(path: &Path, error: &dyn std::error::Error) -> Error {
    Error::Run(format!("cannot write plot '{}': {error}", path.display()))
}

/// Draws `panels` stacked vertically against `times`, with a common title,
/// into the PNG file `path`.
pub fn stacked(path: &Path, title: &str, times: &[f64], panels: &[Panel]) -> Result<(), Error> {
    register_fonts()?;
    draw_stacked(path, title, times, panels).map_err(|e| draw_error(path, e.as_ref()))
}

fn draw_stacked(
    path: &Path,
    title: &str,
    times: &[f64],
    panels: &[Panel],
) -> Result<(), Box<dyn std::error::Error>> {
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

/// Draws positive `series` (legend label, one value per time) against
/// `times` on a log scale into the PNG file `path`; values below
/// [`LOG_FLOOR`] are left out.
///
/// The y axis is linear in log10 of the values, labelled in powers of ten,
/// which gives one labelled grid line per decade whatever the range.
pub fn log_series(
    path: &Path,
    title: &str,
    y_desc: &str,
    times: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<(), Error> {
    register_fonts()?;
    draw_log_series(path, title, y_desc, times, series).map_err(|e| draw_error(path, e.as_ref()))
}

fn draw_log_series(
    path: &Path,
    title: &str,
    y_desc: &str,
    times: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<(), Box<dyn std::error::Error>> {
    let (lo, hi) = decade_range(series.iter().flat_map(|(_, d)| d.iter().copied()));
    // One decade of headroom for the legend.
    let hi = hi + 1.0;
    let (t0, t1) = time_range(times);
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, (FONT, 26))?;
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
        .y_desc(y_desc)
        .y_label_formatter(&|v: &f64| decade_label(*v))
        .x_label_formatter(&|v: &f64| format!("{v}"))
        .label_style((FONT, 17))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, (label, values)) in series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let points = times
            .iter()
            .copied()
            .zip(values.iter().copied())
            .filter(|&(_, d)| d.is_finite() && d >= LOG_FLOOR)
            .map(|(t, d)| (t, d.log10()));
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))?
            .label(label.as_str())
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

/// Draws curves `series` (legend label, points `(x, y)`) in the plane into
/// the square PNG file `path`, with the same scale on both axes (an orbit
/// shows as the ellipse it is).
pub fn xy(
    path: &Path,
    title: &str,
    (x_desc, y_desc): (&str, &str),
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), Error> {
    register_fonts()?;
    draw_xy(path, title, (x_desc, y_desc), series).map_err(|e| draw_error(path, e.as_ref()))
}

fn draw_xy(
    path: &Path,
    title: &str,
    (x_desc, y_desc): (&str, &str),
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), Box<dyn std::error::Error>> {
    let points = || series.iter().flat_map(|(_, p)| p.iter().copied());
    let ((x0, x1), (y0, y1)) = square_ranges(
        &points().map(|p| p.0).collect::<Vec<_>>(),
        &points().map(|p| p.1).collect::<Vec<_>>(),
    );
    let root = BitMapBackend::new(path, (SIZE.1, SIZE.1)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, (FONT, 26))?;
    // Equal label areas on both axes keep the plotting area square.
    let mut chart = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(70)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let (xs, ys) = ((x1 - x0) / 5.0, (y1 - y0) / 5.0);
    let magnitude = |a: f64, b: f64| a.abs().max(b.abs());
    chart
        .configure_mesh()
        .x_labels(6)
        .y_labels(6)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v: &f64| tick_label(*v, xs, magnitude(x0, x1)))
        .y_label_formatter(&|v: &f64| tick_label(*v, ys, magnitude(y0, y1)))
        .label_style((FONT, 17))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, (label, values)) in series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let finite = values
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        chart
            .draw_series(LineSeries::new(finite, color.stroke_width(2)))?
            .label(label.as_str())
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

/// x and y ranges of equal length holding the finite values of `x` and `y`,
/// each centred on its data, with a small margin.
pub fn square_ranges(x: &[f64], y: &[f64]) -> ((f64, f64), (f64, f64)) {
    let (xl, xh) = value_range(x);
    let (yl, yh) = value_range(y);
    let half = 0.5 * (xh - xl).max(yh - yl);
    let (xc, yc) = (0.5 * (xl + xh), 0.5 * (yl + yh));
    ((xc - half, xc + half), (yc - half, yc + half))
}

/// Label `1e<k>` of a log10 axis tick at `v` if `v` is the whole number `k`,
/// empty otherwise.
pub fn decade_label(v: f64) -> String {
    let k = v.round();
    if (v - k).abs() < 1e-6 {
        format!("1e{k}")
    } else {
        String::new()
    }
}

/// Time axis range.
pub fn time_range(times: &[f64]) -> (f64, f64) {
    let t0 = times.first().copied().unwrap_or(0.0);
    let t1 = times.last().copied().unwrap_or(1.0);
    if t1 > t0 { (t0, t1) } else { (t0, t0 + 1.0) }
}

/// A y range holding `values` with a small margin. Nearly constant values
/// (such as conserved momentum components) get a range of at least 0.1 % of
/// their magnitude, so they show as the flat lines they are rather than as
/// magnified round-off.
pub fn value_range(values: &[f64]) -> (f64, f64) {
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
/// [`LOG_FLOOR`].
pub fn decade_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v >= LOG_FLOOR)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (LOG_FLOOR.log10(), LOG_FLOOR.log10() + 2.0);
    }
    let (lo, hi) = (lo.log10().floor(), hi.log10().ceil());
    if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
}

/// Label of a linear-axis tick at `v`, for ticks `step` apart on an axis
/// whose largest absolute value is `magnitude`.
pub fn tick_label(v: f64, step: f64, magnitude: f64) -> String {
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
        // Equal spans, each centred on its data.
        let ((x0, x1), (y0, y1)) = square_ranges(&[0.0, 10.0], &[4.0, 6.0]);
        assert!((x1 - x0 - (y1 - y0)).abs() < 1e-12 && x1 - x0 > 10.0);
        assert!(((x0 + x1) / 2.0 - 5.0).abs() < 1e-12 && ((y0 + y1) / 2.0 - 5.0).abs() < 1e-12);
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(0.5, 0.1, 1.0), "0.5");
        assert_eq!(tick_label(-1e-18, 0.1, 1.0), "0.0");
        assert_eq!(tick_label(250.0, 50.0, 300.0), "250");
        assert_eq!(tick_label(1.5e-5, 5e-6, 2e-5), "1.5e-5");
    }

    #[test]
    fn draws_png_files() {
        let dir = std::env::temp_dir().join(format!("kane-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let times = [0.0, 1.0, 2.0];
        let rows = [1.0, -2.0, 3.0];
        let figures = [Figure::new(
            "a.png",
            "A",
            vec![panel("a (m)", &rows, |r| *r)],
        )];
        assert_eq!(write_figures(&dir, &times, &figures).unwrap(), ["a.png"]);
        let drift = vec![("d".to_string(), vec![0.0, 1e-12, 1e-10])];
        log_series(&dir.join("b.png"), "B", "drift", &times, &drift).unwrap();
        let circle: Vec<(f64, f64)> = (0..=64)
            .map(|k| f64::from(k) * std::f64::consts::TAU / 64.0)
            .map(|a| (7e6 * a.cos(), 7e6 * a.sin()))
            .collect();
        xy(
            &dir.join("c.png"),
            "C",
            ("x (m)", "y (m)"),
            &[("orbit".to_string(), circle)],
        )
        .unwrap();
        for f in ["a.png", "b.png", "c.png"] {
            let bytes = std::fs::read(dir.join(f)).unwrap();
            assert_eq!(&bytes[1..4], b"PNG", "{f}");
        }
        // A directory that does not exist: an error naming the plot.
        let e = stacked(&dir.join("missing/c.png"), "C", &times, &figures[0].panels).unwrap_err();
        assert!(e.message().contains("missing/c.png"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
