//! Helpers shared by the integration tests (each test binary uses a subset).
#![allow(dead_code)] // not every test binary uses every helper

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// SplitMix64: a tiny seeded generator (reproducible, no dependency).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn quaternion(&mut self) -> UnitQuaternion<f64> {
        loop {
            let q = Quaternion::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let n = q.norm();
            if n > 0.1 && n <= 1.0 {
                return UnitQuaternion::from_quaternion(q);
            }
        }
    }
    /// A random physical inertia tensor: R diag(b+c, a+c, a+b) Rᵀ with
    /// a, b, c > 0 (second moments of a mass distribution along principal
    /// axes), so the triangle inequality holds, and a random R so that the
    /// tensor is full (not diagonal) in the body frame.
    pub fn inertia(&mut self) -> Matrix3<f64> {
        let (a, b, c) = (
            self.range(0.05, 0.5),
            self.range(0.05, 0.5),
            self.range(0.05, 0.5),
        );
        let r = *self.quaternion().to_rotation_matrix().matrix();
        let i = r * Matrix3::from_diagonal(&Vector3::new(b + c, a + c, a + b)) * r.transpose();
        (i + i.transpose()) * 0.5
    }
}

/// A generalized force on every speed, `Q_r = sin(r + t)` (N or N m): joint
/// torques and base forces at once.
#[derive(Debug)]
pub struct EverySpeed;

impl kane::ForceElement for EverySpeed {
    fn accumulate(
        &self,
        kin: &kane::kinematics::Kinematics<'_>,
        f: &mut kane::model::force::ForceAccumulator<'_>,
    ) -> Result<(), kane::EvalError> {
        for r in 0..kin.model().nu() {
            f.add_generalized_force(r, (r as f64 + kin.time()).sin())?;
        }
        Ok(())
    }
}
