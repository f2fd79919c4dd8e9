//! The PNG plots of the space robot run (drawn by `support::plot`).

use std::path::Path;

use crate::output::{angular_momentum, linear_momentum, relative_drift};
use crate::sim::Row;
use crate::support::Error;
use crate::support::plot::{Figure, Panel, log_series, panel, write_figures};

/// Writes every plot into `dir` and returns the names of the files written.
/// `drive_joints` names the drives of [`Row::tau`].
pub fn write_all(dir: &Path, rows: &[Row], drive_joints: &[String]) -> Result<Vec<String>, Error> {
    let times: Vec<f64> = rows.iter().map(|r| r.t).collect();
    let figures = [
        Figure::new(
            "position.png",
            "Satellite centre of mass position, relative to t = 0",
            position(rows),
        ),
        Figure::new(
            "velocity.png",
            "Satellite centre of mass velocity (inertial components)",
            velocity(rows),
        ),
        Figure::new(
            "euler_angles.png",
            "Satellite orientation: body-fixed 1-2-3 Euler angles",
            euler_angles(rows),
        ),
        Figure::new(
            "angular_velocity.png",
            "Satellite angular velocity (body components)",
            angular_velocity(rows),
        ),
        Figure::new("arm_angles.png", "Prescribed arm angles", arm_angles(rows)),
        Figure::new(
            "drive_torques.png",
            "Drive torques of the prescribed joints",
            drive_torques(rows, drive_joints),
        ),
        Figure::new(
            "angular_momentum.png",
            "Angular momentum about the system centre of mass (inertial components)",
            momentum(rows),
        ),
    ];
    let mut written = write_figures(dir, &times, &figures)?;
    let drift = [
        (
            "angular momentum  |H(t) - H(0)| / |H(0)|".to_string(),
            relative_drift(rows, angular_momentum),
        ),
        (
            "linear momentum  |P(t) - P(0)| / |P(0)|".to_string(),
            relative_drift(rows, linear_momentum),
        ),
    ];
    log_series(
        &dir.join("momentum_drift.png"),
        "Relative drift of the conserved momenta",
        "relative drift (log scale)",
        &times,
        &drift,
    )?;
    written.push("momentum_drift.png".to_string());
    Ok(written)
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

/// One panel per drive, labelled with its joint.
fn drive_torques(rows: &[Row], joints: &[String]) -> Vec<Panel> {
    joints
        .iter()
        .enumerate()
        .map(|(j, name)| panel(&format!("τ {name}  (N m)"), rows, |r| r.tau[j]))
        .collect()
}

/// hx, hy, hz.
fn momentum(rows: &[Row]) -> Vec<Panel> {
    vec![
        panel("Hx  (kg m²/s)", rows, |r| r.hx),
        panel("Hy  (kg m²/s)", rows, |r| r.hy),
        panel("Hz  (kg m²/s)", rows, |r| r.hz),
    ]
}
