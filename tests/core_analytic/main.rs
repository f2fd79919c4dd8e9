//! Analytic verification of the Kane core: closed-form solutions and
//! identities that hold exactly (to round-off), derived by hand in the
//! comments, never from the code under test.
//!
//! Conventions used throughout (see `JointKind`): a free joint to the ground
//! has q = (x, y, z, qw, qx, qy, qz) and u = (velocity of the body origin, E
//! components; angular velocity, body components); a spherical joint has the
//! quaternion in q and the relative angular velocity in child components in
//! u; revolute q = angle, u = rate.

use approx::assert_relative_eq;
use kane::models::space_robot::{SpaceRobot, SpaceRobotParams};
use kane::motion::{Polynomial, Sinusoid, Sum};
use kane::{
    Body, BodyId, BodyLoad, Joint, JointKind, Model, ModelBuilder, Parent, UniformGravity,
    Workspace,
};
use nalgebra::{DMatrix, Isometry3, Matrix3, Point3, Quaternion, UnitQuaternion, Vector3};
use std::f64::consts::PI;
use std::sync::Arc;

// ----- helpers -----------------------------------------------------------------

#[path = "../common/mod.rs"]
mod common;
use common::Rng;

fn quat_q(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let c = q.quaternion();
    [c.w, c.i, c.j, c.k]
}

/// A random state of any model: random positions within ±1 m, angles in
/// ±π, random unit quaternions, speeds in ±`speed`.
fn random_state(model: &Model, rng: &mut Rng, speed: f64) -> (Vec<f64>, Vec<f64>) {
    let mut q = model.neutral_q();
    for id in model.body_ids() {
        let range = model.q_range(id).unwrap();
        if range.is_empty() {
            continue;
        }
        let s = range.start;
        match model.joint(id).unwrap().kind() {
            JointKind::Free => {
                for i in 0..3 {
                    q[s + i] = rng.range(-1.0, 1.0);
                }
                q[s + 3..s + 7].copy_from_slice(&quat_q(&rng.quaternion()));
            }
            JointKind::Spherical => q[s..s + 4].copy_from_slice(&quat_q(&rng.quaternion())),
            _ => q[s] = rng.range(-PI, PI),
        }
    }
    let u = (0..model.nu()).map(|_| rng.range(-speed, speed)).collect();
    (q, u)
}

fn udot_of(model: &Model, ws: &mut Workspace, t: f64, q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; model.nu()];
    model.udot(ws, t, q, u, &mut out).unwrap();
    out
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

mod kane_equations;
mod momentum;
mod pendulums;
mod rigid_body;
