//! The drive torques (or forces) of a model's prescribed joints along a
//! trajectory: `Dynamics::drive_forces`, the inverse dynamics of the
//! prescribed coordinates, evaluated at each output state.

use kane::{DriveForce, Error, Model, MultibodySystem};

use super::csv::column_name;

/// Evaluates the drive of every prescribed joint of one model at given
/// states, reusing one system and one buffer.
pub struct Drives<'m> {
    system: MultibodySystem<'m>,
    /// One entry per prescribed joint.
    out: Vec<DriveForce>,
    /// Joint names, in the order of the values.
    names: Vec<String>,
}

impl<'m> Drives<'m> {
    /// The drives of `model`: every prescribed joint, in body order (the
    /// order of `drive_forces`).
    pub fn new(model: &'m Model) -> Result<Self, Error> {
        let mut names = Vec::new();
        let mut out = Vec::new();
        for id in model.body_ids() {
            let joint = model.joint(id)?;
            if joint.is_prescribed() {
                names.push(joint.name().to_string());
                out.push(DriveForce {
                    body: id,
                    joint: joint.name().to_string(),
                    force: 0.0,
                });
            }
        }
        Ok(Self {
            system: MultibodySystem::new(model),
            out,
            names,
        })
    }

    /// Names of the prescribed joints, in the order of [`Drives::at`].
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// CSV column names `tau_<joint>` (`yellow hinge` → `tau_yellow_hinge`).
    pub fn columns(&self) -> Vec<String> {
        self.names.iter().map(|n| column(n)).collect()
    }

    /// The drive of each prescribed joint at time `t` and state
    /// `y = (q, u)`: N m for a revolute joint, N for a prismatic one.
    pub fn at(&mut self, t: f64, y: &[f64]) -> Result<Vec<f64>, Error> {
        self.system
            .dynamics(t, y)?
            .drive_forces_into(&mut self.out)?;
        Ok(self.out.iter().map(|d| d.force).collect())
    }
}

/// The CSV column of the drive of joint `joint`: `tau_` and the joint name.
pub fn column(joint: &str) -> String {
    format!("tau_{}", column_name(joint))
}

#[cfg(test)]
mod tests {
    use super::*;
    use kane::motion::Sinusoid;
    use kane::{Body, Joint, ModelBuilder, Parent};
    use nalgebra::Vector3;

    /// A rod on a prescribed hinge fixed to the ground, about an axis
    /// through its end: the drive torque is the inertia about the hinge times
    /// the prescribed angular acceleration, `(m L²/3) θ''(t)` (no gravity).
    #[test]
    fn a_fixed_base_rod_needs_its_inertia_times_acceleration() {
        let (m, l, a, w) = (2.0, 0.5, 0.3, 1.7);
        let rod = Body::slender_rod("rod", m, l, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(l / 2.0, 0.0, 0.0))
            .unwrap();
        let mut b = ModelBuilder::new();
        b.add_body(
            rod,
            Parent::Ground,
            Joint::revolute("elbow joint", Vector3::z()).prescribed(Sinusoid::new(a, w)),
        )
        .unwrap();
        let model = b.build().unwrap();
        assert_eq!(model.nu(), 0);
        let mut drives = Drives::new(&model).unwrap();
        assert_eq!(drives.names(), ["elbow joint"]);
        assert_eq!(drives.columns(), ["tau_elbow_joint"]);
        for t in [0.0, 0.4, 1.3] {
            let tau = drives.at(t, &[]).unwrap();
            let expected = m * l * l / 3.0 * (-a * w * w * (w * t).sin());
            assert!(
                (tau[0] - expected).abs() < 1e-14,
                "t = {t}: {} vs {expected}",
                tau[0]
            );
        }
    }
}
