//! The fixed joint (a weld): no coordinate, no speed; the child moves with
//! the parent, `X_joint = 1`, and there is no motion subspace and no bias.

use nalgebra::{Matrix3, Vector3};

pub(super) const NQ: usize = 0;
pub(super) const SPEED_LABELS: &[&str] = &[];

#[inline]
pub(super) fn place(r_j: &Matrix3<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    (*r_j, Vector3::zeros())
}
