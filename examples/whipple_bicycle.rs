//! The Whipple bicycle benchmark (Meijaard, Papadopoulos, Ruina and Schwab,
//! Proc. R. Soc. A 463, 2007): the nonlinear bicycle built with `kane`'s
//! public API (`kane::models::bicycle`), linearized about upright straight
//! running at every forward speed v from 0 to 10 m/s in steps of 0.01 m/s.
//!
//! ```text
//! cargo run --release --example whipple_bicycle [OUTPUT_DIR]
//! ```
//!
//! writes into `OUTPUT_DIR` (default `bicycle_out`):
//! * `eigenvalues.csv`: columns `v,re1,im1,re2,im2,re3,im3,re4,im4`, the
//!   four eigenvalues of the lean-steer state matrix sorted by real part;
//! * `summary.json`: `M`, `C1`, `K0`, `K2` (2x2, read off the
//!   linearization), `weave_speed` and `capsize_speed` (m/s);
//! * `eigenvalues.png`: the real and imaginary parts against v.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use kane::models::bicycle::{WhippleBicycle, WhippleParams};
use nalgebra::{Complex, Matrix2};
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

/// Eigenvalues of the lean-steer model at speed `v`, sorted by real part.
fn eigenvalues(bike: &WhippleBicycle, v: f64) -> Result<[Complex<f64>; 4], kane::Error> {
    let (a, _) = bike.lean_steer_model(v)?;
    let mut e: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    Ok([e[0], e[1], e[2], e[3]])
}

/// The speed in `[lo, hi]` where `f` changes sign, by bisection to 1e-12 m/s.
fn bisect(
    mut lo: f64,
    mut hi: f64,
    f: impl Fn(f64) -> Result<f64, kane::Error>,
) -> Result<f64, String> {
    let flo = f(lo).map_err(|e| e.to_string())?;
    if flo * f(hi).map_err(|e| e.to_string())? >= 0.0 {
        return Err(format!("no sign change in [{lo}, {hi}]"));
    }
    while hi - lo > 1e-12 {
        let mid = 0.5 * (lo + hi);
        if f(mid).map_err(|e| e.to_string())? * flo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Largest real part among the oscillatory (or the real) eigenvalues.
fn max_real_part(bike: &WhippleBicycle, v: f64, oscillatory: bool) -> Result<f64, kane::Error> {
    Ok(eigenvalues(bike, v)?
        .iter()
        .filter(|e| (e.im.abs() > 1e-9) == oscillatory)
        .map(|e| e.re)
        .fold(f64::NEG_INFINITY, f64::max))
}

fn matrix_json(m: &Matrix2<f64>) -> String {
    format!(
        "[[{:.17e}, {:.17e}], [{:.17e}, {:.17e}]]",
        m[(0, 0)],
        m[(0, 1)],
        m[(1, 0)],
        m[(1, 1)]
    )
}

fn main() {
    if let Err(e) = run() {
        eprintln!("whipple_bicycle: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "bicycle_out".into()),
    );
    run_into(&dir)
}

/// Computes everything and writes the three files into `dir`.
fn run_into(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create '{}': {e}", dir.display()))?;
    let bike = WhippleBicycle::new(&WhippleParams::default()).map_err(|e| e.to_string())?;

    let bm = bike.benchmark_matrices().map_err(|e| e.to_string())?;
    let weave = bisect(4.0, 4.5, |v| max_real_part(&bike, v, true))?;
    let capsize = bisect(5.5, 6.5, |v| max_real_part(&bike, v, false))?;

    let mut csv = String::from("v,re1,im1,re2,im2,re3,im3,re4,im4\n");
    let mut rows = Vec::with_capacity(1001);
    for i in 0..=1000 {
        let v = i as f64 * 0.01;
        let e = eigenvalues(&bike, v).map_err(|e| format!("at v = {v}: {e}"))?;
        let _ = write!(csv, "{v:.2}");
        for z in &e {
            let _ = write!(csv, ",{:.17e},{:.17e}", z.re, z.im);
        }
        csv.push('\n');
        rows.push((v, e));
    }
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("cannot write '{}': {e}", path.display()))
    };
    write("eigenvalues.csv", &csv)?;
    let summary = format!(
        "{{\n  \"M\": {},\n  \"C1\": {},\n  \"K0\": {},\n  \"K2\": {},\n  \"weave_speed\": {:.17e},\n  \"capsize_speed\": {:.17e}\n}}\n",
        matrix_json(&bm.m),
        matrix_json(&bm.c1),
        matrix_json(&bm.k0),
        matrix_json(&bm.k2),
        weave,
        capsize
    );
    write("summary.json", &summary)?;
    let png = dir.join("eigenvalues.png");
    plot(&png, &rows, weave, capsize)
        .map_err(|e| format!("cannot draw '{}': {e}", png.display()))?;

    println!("M  = {:.14}", bm.m);
    println!("C1 = {:.14}", bm.c1);
    println!("K0 = {:.14}", bm.k0);
    println!("K2 = {:.14}", bm.k2);
    println!("weave speed   {weave:.11} m/s (paper 4.29238253634)");
    println!("capsize speed {capsize:.11} m/s (paper 6.02426201539)");
    println!(
        "wrote eigenvalues.csv, summary.json, eigenvalues.png in {}",
        dir.display()
    );
    Ok(())
}

/// The classic plot: real parts (filled) and imaginary parts (hollow) of
/// the eigenvalues against v, with the weave and capsize speeds marked.
fn plot(
    path: &Path,
    rows: &[(f64, [Complex<f64>; 4])],
    weave: f64,
    capsize: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    const FONT: &str = "sans-serif";
    register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| "the bundled plot font could not be loaded")?;
    let root = BitMapBackend::new(path, (1000, 750)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Whipple bicycle benchmark: eigenvalues of upright straight running",
        (FONT, 24),
    )?;
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..10.0, -10.0..10.0)?;
    chart
        .configure_mesh()
        .x_desc("forward speed v (m/s)")
        .y_desc("eigenvalue (1/s)")
        .label_style((FONT, 17))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    let real = rows
        .iter()
        .flat_map(|(v, e)| e.iter().map(move |z| (*v, z.re)))
        .filter(|(_, y)| y.abs() <= 10.0);
    chart
        .draw_series(real.map(|p| Circle::new(p, 2, blue.filled())))?
        .label("real part")
        .legend(move |(x, y)| Circle::new((x, y), 4, blue.filled()));
    let imag = rows
        .iter()
        .flat_map(|(v, e)| e.iter().filter(|z| z.im > 0.0).map(move |z| (*v, z.im)))
        .filter(|(_, y)| y.abs() <= 10.0);
    chart
        .draw_series(imag.map(|p| Circle::new(p, 2, red.stroke_width(1))))?
        .label("imaginary part (> 0)")
        .legend(move |(x, y)| Circle::new((x, y), 4, red.stroke_width(1)));
    for (speed, name) in [(weave, "weave"), (capsize, "capsize")] {
        chart.draw_series(LineSeries::new(
            [(speed, -10.0), (speed, 10.0)],
            BLACK.mix(0.5).stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{name} {speed:.3} m/s"),
            (speed + 0.08, 9.0),
            (FONT, 16),
        )))?;
    }
    chart.draw_series(LineSeries::new(
        [(0.0, 0.0), (10.0, 0.0)],
        BLACK.stroke_width(1),
    ))?;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT, 16))
        .position(SeriesLabelPosition::LowerRight)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_the_csv_json_and_plot_with_the_documented_layout() {
        let dir = std::env::temp_dir().join(format!("kane_bicycle_{}", std::process::id()));
        let (csv, json) = {
            run_into(&dir).unwrap();
            (
                std::fs::read_to_string(dir.join("eigenvalues.csv")).unwrap(),
                std::fs::read_to_string(dir.join("summary.json")).unwrap(),
            )
        };
        let png = std::fs::metadata(dir.join("eigenvalues.png"))
            .unwrap()
            .len();
        std::fs::remove_dir_all(&dir).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "v,re1,im1,re2,im2,re3,im3,re4,im4");
        assert_eq!(lines.len(), 1002, "header + v = 0, 0.01, ..., 10");
        assert!(lines[1].starts_with("0.00,") && lines[1001].starts_with("10.00,"));
        // At 5 m/s the eigenvalues sorted by real part, as WHIPPLE.md lists them.
        let row: Vec<f64> = lines[501].split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(row[0], 5.0);
        assert!((row[1] + 14.0783896928).abs() < 1e-8 && (row[7] + 0.322866429004).abs() < 1e-8);
        assert!(row[2..9].iter().all(|x| x.is_finite()));
        for key in [
            "\"M\"",
            "\"C1\"",
            "\"K0\"",
            "\"K2\"",
            "\"weave_speed\"",
            "\"capsize_speed\"",
        ] {
            assert!(json.contains(key), "summary.json lacks {key}");
        }
        assert!(json.contains("\"weave_speed\": 4.2923825363"));
        assert!(png > 10_000);
    }
}
