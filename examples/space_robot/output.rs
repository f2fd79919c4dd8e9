//! Output of the space robot example: the trajectory CSV, the run summary
//! (JSON file and text for stdout) and the conservation diagnostics.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use crate::sim::{Method, Row, RunInfo, SimOptions};

/// Header of `trajectory.csv`, in the order of [`row_values`].
pub const CSV_HEADER: &str =
    "t,x,y,z,qw,qx,qy,qz,phi,theta,psi,vx,vy,vz,wx,wy,wz,theta_y,theta_z,px,py,pz,hx,hy,hz,ke";

/// The values of one row, in the order of [`CSV_HEADER`].
fn row_values(r: &Row) -> [f64; 26] {
    [
        r.t, r.x, r.y, r.z, r.qw, r.qx, r.qy, r.qz, r.phi, r.theta, r.psi, r.vx, r.vy, r.vz, r.wx,
        r.wy, r.wz, r.theta_y, r.theta_z, r.px, r.py, r.pz, r.hx, r.hy, r.hz, r.ke,
    ]
}

/// Total linear momentum of a row, kg m/s.
pub fn linear_momentum(r: &Row) -> [f64; 3] {
    [r.px, r.py, r.pz]
}

/// Angular momentum about the system centre of mass of a row, kg m^2/s.
pub fn angular_momentum(r: &Row) -> [f64; 3] {
    [r.hx, r.hy, r.hz]
}

/// Writes `rows` as CSV to `path`. Every value is written with 17
/// significant digits (`{:.16e}`), enough for any `f64` to parse back to
/// itself exactly.
pub fn write_csv(path: &Path, rows: &[Row]) -> io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    writeln!(w, "{CSV_HEADER}")?;
    for row in rows {
        let mut line = String::with_capacity(26 * 24);
        for (i, v) in row_values(row).iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            // Writing to a String cannot fail.
            // `+ 0.0` turns -0 (e.g. sin of an angle of -0) into 0.
            let _ = write!(line, "{:.16e}", v + 0.0);
        }
        writeln!(w, "{line}")?;
    }
    w.flush()
}

/// `|X(t) - X(0)| / |X(0)|` for every row (Euclidean norm). If `|X(0)|` is
/// zero the absolute change `|X(t) - X(0)|` is returned instead.
pub fn relative_drift(rows: &[Row], vector: fn(&Row) -> [f64; 3]) -> Vec<f64> {
    let Some(first) = rows.first() else {
        return Vec::new();
    };
    let x0 = vector(first);
    let norm0 = norm(x0);
    let scale = if norm0 > 0.0 { norm0 } else { 1.0 };
    rows.iter()
        .map(|r| {
            let x = vector(r);
            norm([x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]]) / scale
        })
        .collect()
}

/// Euclidean norm.
fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Largest value, NaN if any value is NaN, 0 for an empty slice.
fn max_of(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m: f64, &v| {
        if v.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(v)
        }
    })
}

/// The figures of one run, as written to `summary.json` and printed.
pub struct Summary {
    pub method: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub dt: f64,
    pub t_end: f64,
    pub output_dt: f64,
    pub output_rows: usize,
    pub steps_accepted: u64,
    pub steps_rejected: u64,
    pub rhs_evals: u64,
    pub wall_seconds: f64,
    /// max over outputs of |H(t) - H(0)| / |H(0)|.
    pub h_drift_max_rel: f64,
    /// max over outputs of |P(t) - P(0)| / |P(0)|.
    pub p_drift_max_rel: f64,
    pub ke_min: f64,
    pub ke_max: f64,
}

impl Summary {
    /// Gathers the summary of a run from its options, statistics and rows.
    pub fn new(opts: &SimOptions, info: &RunInfo, rows: &[Row]) -> Self {
        let ke = rows.iter().map(|r| r.ke);
        Self {
            method: method_name(&opts.method),
            rtol: opts.rtol,
            atol: opts.atol,
            dt: opts.dt,
            t_end: opts.t_end,
            output_dt: opts.output_dt,
            output_rows: rows.len(),
            steps_accepted: info.steps_accepted,
            steps_rejected: info.steps_rejected,
            rhs_evals: info.rhs_evals,
            wall_seconds: info.wall_seconds,
            h_drift_max_rel: max_of(&relative_drift(rows, angular_momentum)),
            p_drift_max_rel: max_of(&relative_drift(rows, linear_momentum)),
            ke_min: ke.clone().fold(f64::INFINITY, f64::min),
            ke_max: ke.fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// `(key, JSON value)` pairs in output order.
    fn fields(&self) -> Vec<(&'static str, String)> {
        vec![
            ("method", format!("\"{}\"", self.method)),
            ("rtol", json_number(self.rtol)),
            ("atol", json_number(self.atol)),
            ("dt", json_number(self.dt)),
            ("t_end", json_number(self.t_end)),
            ("output_dt", json_number(self.output_dt)),
            ("output_rows", self.output_rows.to_string()),
            ("steps_accepted", self.steps_accepted.to_string()),
            ("steps_rejected", self.steps_rejected.to_string()),
            ("rhs_evals", self.rhs_evals.to_string()),
            ("wall_seconds", json_number(self.wall_seconds)),
            ("h_drift_max_rel", json_number(self.h_drift_max_rel)),
            ("p_drift_max_rel", json_number(self.p_drift_max_rel)),
            ("ke_min", json_number(self.ke_min)),
            ("ke_max", json_number(self.ke_max)),
        ]
    }

    /// The summary as a JSON object (numbers in round-trip precision,
    /// non-finite numbers as `null`).
    pub fn to_json(&self) -> String {
        let body: Vec<String> = self
            .fields()
            .iter()
            .map(|(k, v)| format!("  \"{k}\": {v}"))
            .collect();
        format!("{{\n{}\n}}\n", body.join(",\n"))
    }

    /// The summary as text for stdout.
    pub fn to_text(&self) -> String {
        let tolerances = match self.method {
            "rk4" => format!("dt {} s", num(self.dt)),
            _ => format!("rtol {}, atol {}", num(self.rtol), num(self.atol)),
        };
        format!(
            "space robot, {method} ({tolerances}), t_end {t_end} s, {rows} output rows every {odt} s\n\
             integrator: {acc} steps accepted, {rej} rejected, {rhs} rhs evaluations, {wall:.3} s wall\n\
             max relative drift: angular momentum {h:.3e}, linear momentum {p:.3e}\n\
             kinetic energy: min {kmin} J, max {kmax} J\n",
            method = self.method,
            t_end = num(self.t_end),
            rows = self.output_rows,
            odt = num(self.output_dt),
            acc = self.steps_accepted,
            rej = self.steps_rejected,
            rhs = self.rhs_evals,
            wall = self.wall_seconds,
            h = self.h_drift_max_rel,
            p = self.p_drift_max_rel,
            kmin = num(self.ke_min),
            kmax = num(self.ke_max),
        )
    }
}

/// Name of a method as given on the command line.
fn method_name(method: &Method) -> &'static str {
    match method {
        Method::Rk45 => "rk45",
        Method::Rk4 => "rk4",
    }
}

/// Writes the summary as JSON to `path`.
pub fn write_json(path: &Path, summary: &Summary) -> io::Result<()> {
    File::create(path)?.write_all(summary.to_json().as_bytes())
}

/// A round-trip exact JSON number, always with a fraction or exponent
/// (`300.0`, not `300`); `null` if not finite.
fn json_number(v: f64) -> String {
    if !v.is_finite() {
        return "null".to_string();
    }
    let text = num(v);
    if text.contains(['.', 'e']) {
        text
    } else {
        text + ".0"
    }
}

/// Shortest round-trip text of `v`: plain decimals for moderate magnitudes,
/// exponent notation otherwise (both valid JSON when finite).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(t: f64, h: [f64; 3], p: [f64; 3], ke: f64) -> Row {
        Row {
            t,
            x: 0.0,
            y: 0.0,
            z: 0.0,
            qw: 1.0,
            qx: 0.0,
            qy: 0.0,
            qz: 0.0,
            phi: 0.0,
            theta: 0.0,
            psi: 0.0,
            vx: 0.0,
            vy: 0.0,
            vz: 0.0,
            wx: 0.0,
            wy: 0.0,
            wz: 0.0,
            theta_y: 0.0,
            theta_z: 0.0,
            px: p[0],
            py: p[1],
            pz: p[2],
            hx: h[0],
            hy: h[1],
            hz: h[2],
            ke,
        }
    }

    #[test]
    fn drift_and_energy_range() {
        let rows = [
            row(0.0, [3.0, 4.0, 0.0], [0.0, 0.0, 2.0], 5.0),
            row(1.0, [3.0, 4.0, 0.5], [0.0, 0.0, 2.0], 4.0),
            row(2.0, [3.0, 4.0, -0.1], [0.0, 0.2, 2.0], 6.0),
        ];
        let drift = relative_drift(&rows, angular_momentum);
        let expected = [0.0, 0.1, 0.02];
        assert!(
            drift
                .iter()
                .zip(expected)
                .all(|(d, e)| (d - e).abs() < 1e-15),
            "{drift:?}"
        );
        let opts = SimOptions {
            method: Method::Rk4,
            rtol: 1e-8,
            atol: 1e-10,
            dt: 0.01,
            t_end: 2.0,
            output_dt: 1.0,
        };
        let info = RunInfo {
            steps_accepted: 200,
            steps_rejected: 0,
            rhs_evals: 800,
            wall_seconds: 0.5,
        };
        let s = Summary::new(&opts, &info, &rows);
        assert_eq!((s.h_drift_max_rel, s.p_drift_max_rel), (0.1, 0.1));
        assert_eq!((s.ke_min, s.ke_max), (4.0, 6.0));
        let json = s.to_json();
        assert!(json.contains("\"method\": \"rk4\""));
        assert!(json.contains("\"rtol\": 1e-8"));
        assert!(json.contains("\"t_end\": 2.0,"));
    }

    #[test]
    fn numbers_round_trip() {
        for v in [
            0.1 + 0.2,
            1e-300,
            5.7e6 + 1.0 / 3.0,
            -2.5e-17,
            123456789012345678.0,
        ] {
            assert_eq!(num(v).parse::<f64>(), Ok(v));
            assert_eq!(json_number(v).parse::<f64>(), Ok(v));
            let csv = format!("{v:.16e}");
            assert_eq!(csv.parse::<f64>(), Ok(v));
            let mantissa = csv.split('e').next().unwrap().trim_start_matches('-');
            assert_eq!(mantissa.chars().filter(char::is_ascii_digit).count(), 17);
        }
        assert_eq!(json_number(f64::NAN), "null");
    }
}
