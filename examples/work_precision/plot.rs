//! The work-precision figure: one log-log panel per problem, error against
//! evaluations of f, one line per method, each point labelled by the
//! exponent k of its rtol = 10^-k.

use std::path::Path;

use plotters::prelude::*;

use crate::runner::{Method, Problem, Record};
use crate::support::Error;
use crate::support::plot::{COLORS, FONT, LOG_FLOOR, decade_label, register_fonts};

/// A plotted run: log10 evaluations, log10 error, k of rtol = 1e-k.
type Point = (f64, f64, i32);

/// Width of one panel and height of the figure, pixels.
const PANEL: (u32, u32) = (620, 600);

/// Draws `records` of `problems` into the PNG file `path`.
pub fn work_precision(path: &Path, problems: &[Problem], records: &[Record]) -> Result<(), Error> {
    register_fonts()?;
    draw(path, problems, records)
        .map_err(|e| Error::Run(format!("cannot write plot '{}': {e}", path.display())))
}

/// The (log10 evaluations, log10 error, k) points of one method's
/// completed runs, in the order of decreasing rtol.
fn points(records: &[Record], problem: &str, method: Method) -> Vec<Point> {
    records
        .iter()
        .filter(|r| r.problem == problem && r.method == method && r.failure.is_none())
        .filter(|r| r.total_evaluations > 0)
        .map(|r| {
            (
                (r.total_evaluations as f64).log10(),
                r.error.max(LOG_FLOOR).log10(),
                -r.rtol.log10().round() as i32,
            )
        })
        .collect()
}

/// Whole decades around `values`, with at least one decade of span.
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.floor(), hi.ceil());
    if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
}

fn draw(
    path: &Path,
    problems: &[Problem],
    records: &[Record],
) -> Result<(), Box<dyn std::error::Error>> {
    let n = problems.len().max(1) as u32;
    let root = BitMapBackend::new(path, (PANEL.0 * n, PANEL.1)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Work-precision: error at t_end against evaluations of f (labels: k of rtol = 1e-k)",
        (FONT, 24),
    )?;
    let areas = root.split_evenly((1, problems.len().max(1)));
    for (area, problem) in areas.iter().zip(problems) {
        let series: Vec<(Method, Vec<Point>)> = Method::ALL
            .iter()
            .map(|&m| (m, points(records, problem.name, m)))
            .collect();
        let all = || series.iter().flat_map(|(_, p)| p.iter());
        // A tenth of a decade of margin keeps points off the frame.
        let (x0, x1) = decades(all().flat_map(|p| [p.0 - 0.1, p.0 + 0.1]));
        let (y0, y1) = decades(all().flat_map(|p| [p.1 - 0.1, p.1 + 0.1]));
        let mut chart = ChartBuilder::on(area)
            .caption(problem.title, (FONT, 20))
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_labels((x1 - x0) as usize + 1)
            .y_labels((y1 - y0) as usize + 1)
            .x_desc("evaluations of f (incl. finite-difference Jacobians)")
            .y_desc("error at t_end")
            .x_label_formatter(&|v: &f64| decade_label(*v))
            .y_label_formatter(&|v: &f64| decade_label(*v))
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 16))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (i, (method, pts)) in series.iter().enumerate() {
            // A fourth colour (matplotlib's purple) for Radau5 exact J.
            let color = COLORS.get(i).copied().unwrap_or(RGBColor(148, 103, 189));
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|p| (p.0, p.1)),
                    color.stroke_width(2),
                ))?
                .label(method.name())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x - 5, y), (x + 15, y)], color.stroke_width(3))
                });
            // A marker per run, labelled by k (rtol = 1e-k) just above right.
            chart.draw_series(pts.iter().map(|p| {
                EmptyElement::at((p.0, p.1))
                    + Circle::new((0, 0), 4, color.filled())
                    + Text::new(
                        format!("{}", p.2),
                        (5, -16),
                        (FONT, 13).into_font().color(&color),
                    )
            }))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .label_font((FONT, 16))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}
