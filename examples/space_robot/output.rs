//! Output of the space robot example: the trajectory CSV, the run summary
//! (JSON file and text for stdout) and the conservation diagnostics.

use std::io;
use std::path::Path;

use serde::Serialize;

use crate::sim::{Method, Row, RunInfo, SimOptions};
use crate::support::{csv, num};

/// The state and diagnostic columns of `trajectory.csv`, in the order of
/// [`row_values`]; the drive torque columns ([`drive_column`]) follow.
pub const STATE_COLUMNS: [&str; 26] = [
    "t", "x", "y", "z", "qw", "qx", "qy", "qz", "phi", "theta", "psi", "vx", "vy", "vz", "wx",
    "wy", "wz", "theta_y", "theta_z", "px", "py", "pz", "hx", "hy", "hz", "ke",
];

/// The CSV column of the drive torque of joint `joint`: `tau_` and the
/// joint name (`yellow hinge` → `tau_yellow_hinge`).
pub use crate::support::drives::column as drive_column;

/// The header of `trajectory.csv` for drives on `joints`.
pub fn csv_header(joints: &[String]) -> Vec<String> {
    let mut header = csv::header(&STATE_COLUMNS);
    header.extend(joints.iter().map(|j| drive_column(j)));
    header
}

/// The values of one row, in the order of [`csv_header`].
pub fn row_values(r: &Row) -> Vec<f64> {
    let mut values = vec![
        r.t, r.x, r.y, r.z, r.qw, r.qx, r.qy, r.qz, r.phi, r.theta, r.psi, r.vx, r.vy, r.vz, r.wx,
        r.wy, r.wz, r.theta_y, r.theta_z, r.px, r.py, r.pz, r.hx, r.hy, r.hz, r.ke,
    ];
    values.extend_from_slice(&r.tau);
    values
}

/// Total linear momentum of a row, kg m/s.
pub fn linear_momentum(r: &Row) -> [f64; 3] {
    [r.px, r.py, r.pz]
}

/// Angular momentum about the system centre of mass of a row, kg m^2/s.
pub fn angular_momentum(r: &Row) -> [f64; 3] {
    [r.hx, r.hy, r.hz]
}

/// Writes `rows` as CSV to `path`, every value with 17 significant digits.
pub fn write_csv(path: &Path, joints: &[String], rows: &[Row]) -> io::Result<()> {
    csv::write(path, &csv_header(joints), rows.iter().map(row_values))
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

/// The largest drive torque of one joint over the output rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveTorqueMax {
    /// Joint name.
    pub joint: String,
    /// Its CSV column.
    pub column: String,
    /// max over the rows of |τ|, N m (NaN if a value is NaN).
    pub max_abs: f64,
    /// The output time of the maximum, s.
    pub t: f64,
}

/// The largest |τ| of drive `j` over `rows`.
fn drive_torque_max(rows: &[Row], j: usize, joint: &str) -> DriveTorqueMax {
    let mut max = DriveTorqueMax {
        joint: joint.to_string(),
        column: drive_column(joint),
        max_abs: 0.0,
        t: rows.first().map_or(0.0, |r| r.t),
    };
    for r in rows {
        let tau = r.tau[j].abs();
        if tau.is_nan() {
            max.max_abs = f64::NAN;
            max.t = r.t;
            break;
        }
        if tau > max.max_abs {
            max.max_abs = tau;
            max.t = r.t;
        }
    }
    max
}

/// The figures of one run, as written to `summary.json` and printed.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub dt: f64,
    pub t_end: f64,
    pub output_dt: f64,
    pub output_rows: usize,
    pub steps_accepted: u64,
    pub steps_rejected: u64,
    pub rhs_evals: u64,
    /// Jacobian evaluations (radau; 0 for the explicit methods).
    pub jacobian_evals: u64,
    /// LU decompositions of the iteration matrices (radau; 0 otherwise).
    pub lu_decompositions: u64,
    /// Wall time of the integration alone, s.
    pub wall_seconds: f64,
    /// Where du/dt came from: `generated` (the default) or `generic`.
    pub equations: &'static str,
    /// max over outputs of |H(t) - H(0)| / |H(0)|.
    pub h_drift_max_rel: f64,
    /// max over outputs of |P(t) - P(0)| / |P(0)|.
    pub p_drift_max_rel: f64,
    pub ke_min: f64,
    pub ke_max: f64,
    /// The largest torque of each drive over the output rows.
    pub drive_torque_max: Vec<DriveTorqueMax>,
}

impl Summary {
    /// Gathers the summary of a run from its options, statistics and rows.
    pub fn new(opts: &SimOptions, info: &RunInfo, rows: &[Row]) -> Self {
        let ke = rows.iter().map(|r| r.ke);
        Self {
            method: opts.method,
            rtol: opts.rtol,
            atol: opts.atol,
            dt: opts.dt,
            t_end: opts.t_end,
            output_dt: opts.output_dt,
            output_rows: rows.len(),
            steps_accepted: info.steps_accepted,
            steps_rejected: info.steps_rejected,
            rhs_evals: info.rhs_evals,
            jacobian_evals: info.jacobian_evals,
            lu_decompositions: info.lu_decompositions,
            wall_seconds: info.wall_seconds,
            equations: if opts.generic { "generic" } else { "generated" },
            h_drift_max_rel: max_of(&relative_drift(rows, angular_momentum)),
            p_drift_max_rel: max_of(&relative_drift(rows, linear_momentum)),
            ke_min: ke.clone().fold(f64::INFINITY, f64::min),
            ke_max: ke.fold(f64::NEG_INFINITY, f64::max),
            drive_torque_max: info
                .drive_joints
                .iter()
                .enumerate()
                .map(|(j, name)| drive_torque_max(rows, j, name))
                .collect(),
        }
    }

    /// The summary as text for stdout.
    pub fn to_text(&self) -> String {
        let tolerances = match self.method {
            Method::Rk4 => format!("dt {} s", num(self.dt)),
            Method::Rk45 | Method::Dop853 | Method::Radau => {
                format!("rtol {}, atol {}", num(self.rtol), num(self.atol))
            }
        };
        let mut text = format!(
            "space robot, {method} ({tolerances}), t_end {t_end} s, {rows} output rows every {odt} s\n\
             integrator: {acc} steps accepted, {rej} rejected, {rhs} rhs evaluations, {wall:.3} s wall\n\
             max relative drift: angular momentum {h:.3e}, linear momentum {p:.3e}\n\
             kinetic energy: min {kmin} J, max {kmax} J\n",
            method = self.method.name(),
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
        );
        if self.method == Method::Radau {
            text += &format!(
                "implicit solver: {} Jacobians, {} LU decompositions (the rhs evaluations above exclude those of the finite-difference Jacobians)\n",
                self.jacobian_evals, self.lu_decompositions
            );
        }
        for d in &self.drive_torque_max {
            text += &format!(
                "drive torque, {}: max |tau| {:.6} N m at t = {} s\n",
                d.joint,
                d.max_abs,
                num(d.t)
            );
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support::json;

    fn row(t: f64, h: [f64; 3], p: [f64; 3], ke: f64, tau: [f64; 2]) -> Row {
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
            tau: tau.to_vec(),
        }
    }

    fn rows() -> [Row; 3] {
        [
            row(0.0, [3.0, 4.0, 0.0], [0.0, 0.0, 2.0], 5.0, [0.5, -0.25]),
            row(1.0, [3.0, 4.0, 0.5], [0.0, 0.0, 2.0], 4.0, [-1.5, 0.125]),
            row(2.0, [3.0, 4.0, -0.1], [0.0, 0.2, 2.0], 6.0, [1.0, 0.0]),
        ]
    }

    fn info() -> RunInfo {
        RunInfo {
            steps_accepted: 200,
            steps_rejected: 0,
            rhs_evals: 800,
            jacobian_evals: 0,
            lu_decompositions: 0,
            wall_seconds: 0.5,
            drive_joints: vec!["yellow hinge".into(), "green hinge".into()],
        }
    }

    #[test]
    fn drift_and_energy_range() {
        let rows = rows();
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
            generic: false,
        };
        let s = Summary::new(&opts, &info(), &rows);
        assert_eq!((s.h_drift_max_rel, s.p_drift_max_rel), (0.1, 0.1));
        assert_eq!((s.ke_min, s.ke_max), (4.0, 6.0));
        let json = json::to_string(&s).unwrap();
        assert!(
            json.starts_with("{\n  \"method\": \"rk4\",\n  \"rtol\": 1e-8,\n"),
            "{json}"
        );
        assert!(json.contains("\"t_end\": 2.0,"));
        assert!(json.contains("\"output_rows\": 3,"));
        assert!(json.ends_with("}\n"));
        // The largest |tau| of each drive and when.
        assert_eq!(
            s.drive_torque_max,
            [
                DriveTorqueMax {
                    joint: "yellow hinge".into(),
                    column: "tau_yellow_hinge".into(),
                    max_abs: 1.5,
                    t: 1.0
                },
                DriveTorqueMax {
                    joint: "green hinge".into(),
                    column: "tau_green_hinge".into(),
                    max_abs: 0.25,
                    t: 0.0
                },
            ]
        );
        let back: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(back["drive_torque_max"][0]["max_abs"], 1.5);
        assert!(
            s.to_text()
                .contains("drive torque, yellow hinge: max |tau| 1.500000 N m at t = 1 s")
        );
    }

    /// dop853's figures are reported as rk45's: its name, its tolerances,
    /// the integrator statistics.
    #[test]
    fn dop853_summary_reports_its_tolerances_and_statistics() {
        let opts = SimOptions {
            method: Method::Dop853,
            rtol: 1e-12,
            atol: 1e-14,
            dt: 0.01,
            t_end: 2.0,
            output_dt: 1.0,
            generic: false,
        };
        let s = Summary::new(&opts, &info(), &rows());
        let json = json::to_string(&s).unwrap();
        assert!(
            json.starts_with(
                "{\n  \"method\": \"dop853\",\n  \"rtol\": 1e-12,\n  \"atol\": 1e-14,\n"
            ),
            "{json}"
        );
        for key in [
            "\"steps_accepted\": 200,",
            "\"steps_rejected\": 0,",
            "\"rhs_evals\": 800,",
        ] {
            assert!(json.contains(key), "summary.json lacks {key}: {json}");
        }
        let text = s.to_text();
        assert!(
            text.starts_with("space robot, dop853 (rtol 1e-12, atol 1e-14), t_end 2 s"),
            "{text}"
        );
        assert!(text.contains("200 steps accepted, 0 rejected, 800 rhs evaluations"));
    }

    /// radau's figures are reported as rk45's, plus its Jacobians and LU
    /// decompositions (in summary.json for every method, 0 for the
    /// explicit ones; in the text for radau only).
    #[test]
    fn radau_summary_reports_its_tolerances_and_statistics() {
        let opts = SimOptions {
            method: Method::Radau,
            rtol: 1e-6,
            atol: 1e-9,
            dt: 0.01,
            t_end: 2.0,
            output_dt: 1.0,
            generic: false,
        };
        let radau_info = RunInfo {
            jacobian_evals: 3,
            lu_decompositions: 17,
            ..info()
        };
        let s = Summary::new(&opts, &radau_info, &rows());
        let json = json::to_string(&s).unwrap();
        assert!(
            json.starts_with("{\n  \"method\": \"radau\",\n  \"rtol\": 1e-6,\n  \"atol\": 1e-9,\n"),
            "{json}"
        );
        for key in [
            "\"steps_accepted\": 200,",
            "\"steps_rejected\": 0,",
            "\"rhs_evals\": 800,",
            "\"jacobian_evals\": 3,",
            "\"lu_decompositions\": 17,",
        ] {
            assert!(json.contains(key), "summary.json lacks {key}: {json}");
        }
        let text = s.to_text();
        assert!(
            text.starts_with("space robot, radau (rtol 1e-6, atol 1e-9), t_end 2 s"),
            "{text}"
        );
        assert!(text.contains("200 steps accepted, 0 rejected, 800 rhs evaluations"));
        assert!(
            text.contains("implicit solver: 3 Jacobians, 17 LU decompositions (the rhs evaluations above exclude those of the finite-difference Jacobians)\n"),
            "{text}"
        );
        // The explicit methods' text has no such line; their JSON has zeros.
        let rk45 = Summary::new(
            &SimOptions {
                method: Method::Rk45,
                ..opts
            },
            &info(),
            &rows(),
        );
        assert!(!rk45.to_text().contains("implicit solver"));
        assert!(
            json::to_string(&rk45)
                .unwrap()
                .contains("\"jacobian_evals\": 0,")
        );
    }

    #[test]
    fn csv_header_and_columns() {
        let dir = std::env::temp_dir().join(format!("kane-space-robot-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trajectory.csv");
        write_csv(&path, &info().drive_joints, &rows()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "t,x,y,z,qw,qx,qy,qz,phi,theta,psi,vx,vy,vz,wx,wy,wz,theta_y,theta_z,px,py,pz,hx,hy,hz,ke,tau_yellow_hinge,tau_green_hinge"
        );
        let second: Vec<f64> = lines
            .nth(1)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(second, row_values(&rows()[1]));
        assert_eq!(&second[26..], [-1.5, 0.125]);
        assert_eq!(lines.count(), 1);
    }
}
