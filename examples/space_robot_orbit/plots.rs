//! PNG plots of the orbit run (plotters, bitmap backend, the bundled font of
//! `epaint_default_fonts`: no system font needed).

use std::error::Error;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::sim::{Row, Run};

const SIZE: (u32, u32) = (1200, 900);
const FONT: &str = "sans-serif";
const BLUE: RGBColor = RGBColor(31, 119, 180);
const RED: RGBColor = RGBColor(214, 39, 40);
const GREEN: RGBColor = RGBColor(44, 160, 44);

/// A figure drawer: writes one PNG to the path.
type Figure<'a> = dyn Fn(&Path) -> Result<(), Box<dyn Error>> + 'a;

/// Points of a line, (x, y).
type Points = Vec<(f64, f64)>;

/// One line of a panel.
struct Line {
    label: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
}

/// Writes the four figures into `dir`. `main_has_gradient` says which of
/// the two runs has the gravity-gradient torque; `fine` is the first 300 s
/// of the main run's configuration on a 0.01 s grid.
pub fn write_all(
    dir: &Path,
    main: &Run,
    other: &Run,
    fine: &[Row],
    main_has_gradient: bool,
) -> Result<(), String> {
    register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| "the bundled plot font could not be loaded".to_string())?;
    let (with, without) = if main_has_gradient {
        (main, other)
    } else {
        (other, main)
    };
    let jobs: [(&str, Box<Figure<'_>>); 4] = [
        ("orbit.png", Box::new(|p| orbit(p, &main.rows))),
        (
            "attitude.png",
            Box::new(|p| attitude(p, &with.rows, &without.rows)),
        ),
        (
            "drive_torques.png",
            Box::new(|p| drive_torques(p, &main.rows, fine)),
        ),
        (
            "conservation.png",
            Box::new(|p| conservation(p, &main.rows)),
        ),
    ];
    for (name, draw) in jobs {
        let path = dir.join(name);
        draw(&path).map_err(|e| format!("cannot write plot '{}': {e}", path.display()))?;
    }
    Ok(())
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = (0.05 * (hi - lo))
        .max(1e-12 * lo.abs().max(hi.abs()))
        .max(1e-300);
    (lo - pad, hi + pad)
}

/// One chart of `lines` in `area`. Lines are one pixel wide: plotters draws
/// wider polylines with mitred joins, which spike at the sharp corners of
/// noisy data.
fn panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    x_desc: &str,
    y_desc: &str,
    lines: &[Line],
) -> Result<(), Box<dyn Error>> {
    let (x0, x1) = range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.0)));
    let (y0, y1) = range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(95)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels((area.dim_in_pixel().0 / 120).max(2) as usize)
        .y_labels(5)
        .y_label_formatter(&|v: &f64| tick(*v, (y1 - y0).abs()))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for line in lines {
        let color = line.color;
        chart
            .draw_series(LineSeries::new(
                line.points.iter().copied(),
                color.stroke_width(1),
            ))?
            .label(line.label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x - 5, y), (x + 15, y)], color.stroke_width(3))
            });
    }
    if lines.len() > 1 || !lines.iter().all(|l| l.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

/// Tick label: fixed notation for moderate spans, scientific otherwise.
fn tick(v: f64, span: f64) -> String {
    if (1e-2..1e5).contains(&span) {
        let digits = (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.2e}")
    }
}

fn series(rows: &[Row], label: &str, color: RGBColor, f: impl Fn(&Row) -> f64) -> Line {
    Line {
        label: label.to_string(),
        points: rows.iter().map(|r| (r.t, f(r))).collect(),
        color,
    }
}

/// The orbit in its initial plane (km) and the radius's deviation from |r_C(0)|.
fn orbit(path: &Path, rows: &[Row]) -> Result<(), Box<dyn Error>> {
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Orbit of the system centre of mass (initial orbital plane)",
        (FONT, 24),
    )?;
    let (left, right) = root.split_horizontally(SIZE.1 - 40);
    let Some(first) = rows.first() else {
        return Ok(());
    };
    let e1 = first.com.normalize();
    let normal = first.com.cross(&first.com_velocity).normalize();
    let e2 = normal.cross(&e1);
    let plane = Line {
        label: "system centre of mass".into(),
        points: rows
            .iter()
            .map(|r| (r.com.dot(&e1) / 1e3, r.com.dot(&e2) / 1e3))
            .collect(),
        color: BLUE,
    };
    panel(&left, "along r0 (km)", "along the velocity (km)", &[plane])?;
    let r0 = first.com.norm();
    let parts = right.split_evenly((2, 1));
    panel(
        &parts[0],
        "time t (s)",
        "|r_C| - |r_C(0)| (m)",
        &[series(rows, "", RED, |r| r.com.norm() - r0)],
    )?;
    panel(
        &parts[1],
        "time t (s)",
        "out of plane (m)",
        &[series(rows, "", GREEN, |r| r.com.dot(&normal))],
    )?;
    root.present()?;
    Ok(())
}

/// The rotation angle between the satellite's attitudes with and without
/// the gravity-gradient torque over the run, and the quaternions of both
/// over the last 60 s (the satellite turns at about 0.45 rad/s: a whole
/// orbit of them would only show aliasing).
fn attitude(path: &Path, with: &[Row], without: &[Row]) -> Result<(), Box<dyn Error>> {
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Satellite attitude with and without the gravity-gradient torque",
        (FONT, 24),
    )?;
    let areas = root.split_evenly((5, 1));
    let angle = Line {
        label: "rotation angle between the two attitudes".into(),
        points: with
            .iter()
            .zip(without)
            .map(|(a, b)| (a.t, a.attitude.angle_to(&b.attitude).to_degrees()))
            .collect(),
        color: GREEN,
    };
    panel(&areas[0], "time t (s)", "angle (deg)", &[angle])?;
    let t_last = with.last().map_or(0.0, |r| r.t);
    let tail = |rows: &[Row]| -> Vec<Row> {
        rows.iter()
            .filter(|r| r.t >= t_last - 60.0)
            .copied()
            .collect()
    };
    let (with, without) = (tail(with), tail(without));
    for (i, name) in ["qw", "qx", "qy", "qz"].iter().enumerate() {
        let c = |r: &Row| r.attitude.quaternion().coords[(i + 3) % 4];
        let x_desc = if i == 3 { "time t (s), last 60 s" } else { "" };
        panel(
            &areas[i + 1],
            x_desc,
            name,
            &[
                series(&with, "with gradient", BLUE, c),
                series(&without, "without", RED, c),
            ],
        )?;
    }
    root.present()?;
    Ok(())
}

/// Minimum and maximum of `f` over consecutive windows of `width` s: the
/// envelope of a signal that oscillates far faster than the plot resolves.
fn envelope(rows: &[Row], width: f64, f: impl Fn(&Row) -> f64) -> (Points, Points) {
    let (mut lo, mut hi) = (Vec::new(), Vec::new());
    let mut start = 0;
    while start < rows.len() {
        let t0 = rows[start].t;
        let end = rows[start..]
            .iter()
            .position(|r| r.t >= t0 + width)
            .map_or(rows.len(), |n| start + n.max(1));
        let window = &rows[start..end];
        let mid = 0.5 * (t0 + window[window.len() - 1].t);
        let (a, b) = window
            .iter()
            .map(&f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        lo.push((mid, a));
        hi.push((mid, b));
        start = end;
    }
    (lo, hi)
}

/// The drive torques: their envelope over the orbit (20 s windows) and
/// their time history over the first 30 s (from the 0.01 s grid of `fine`).
fn drive_torques(path: &Path, rows: &[Row], fine: &[Row]) -> Result<(), Box<dyn Error>> {
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled("Arm drive torques (Dynamics::drive_forces)", (FONT, 24))?;
    let areas = root.split_evenly((2, 2));
    let early: Vec<Row> = fine.iter().filter(|r| r.t <= 30.0).copied().collect();
    for (k, (name, color)) in [("yellow arm τy (N m)", BLUE), ("green arm τz (N m)", RED)]
        .iter()
        .enumerate()
    {
        let (lo, hi) = envelope(rows, 20.0, |r| r.torque[k]);
        let lines = [
            Line {
                label: "max over 20 s".into(),
                points: hi,
                color: *color,
            },
            Line {
                label: "min over 20 s".into(),
                points: lo,
                color: BLACK,
            },
        ];
        panel(&areas[2 * k], "time t (s)", name, &lines)?;
        panel(
            &areas[2 * k + 1],
            "time t (s), first 30 s",
            name,
            &[series(&early, "", *color, |r| r.torque[k])],
        )?;
    }
    root.present()?;
    Ok(())
}

/// log10 of the relative drifts of T + V − W and of H about the centre.
fn conservation(path: &Path, rows: &[Row]) -> Result<(), Box<dyn Error>> {
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled("Conservation: relative drifts (log10)", (FONT, 24))?;
    let Some(first) = rows.first() else {
        return Ok(());
    };
    let e0 = first.kinetic + first.potential - first.work;
    let h0 = first.h_center;
    let log = |v: f64| if v > 1e-17 { v.log10() } else { f64::NAN };
    let energy = series(rows, "|T + V - W - E(0)| / |E(0)|", BLUE, |r| {
        log((r.kinetic + r.potential - r.work - e0).abs() / e0.abs())
    });
    let h = series(rows, "|H_c - H_c(0)| / |H_c(0)|", RED, |r| {
        log((r.h_center - h0).norm() / h0.norm())
    });
    let hz = series(rows, "|Hz - Hz(0)| / |H_c(0)|", GREEN, |r| {
        log((r.h_center.z - h0.z).abs() / h0.norm())
    });
    let energy = Line {
        points: energy
            .points
            .into_iter()
            .filter(|p| p.1.is_finite())
            .collect(),
        ..energy
    };
    let h = Line {
        points: h.points.into_iter().filter(|p| p.1.is_finite()).collect(),
        ..h
    };
    let hz = Line {
        points: hz.points.into_iter().filter(|p| p.1.is_finite()).collect(),
        ..hz
    };
    panel(
        &root,
        "time t (s)",
        "log10 relative drift",
        &[energy, h, hz],
    )?;
    root.present()?;
    Ok(())
}
