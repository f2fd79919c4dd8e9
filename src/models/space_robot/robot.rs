//! The robot: its parameters and the model built from them.

use nalgebra::{Isometry3, Vector3};

use crate::error::Error;
use crate::model::BuildError;
use crate::model::{Body, BodyId, Joint, Model, ModelBuilder, Parent};
use crate::motion::{OneMinusCos, Sinusoid};

/// Physical parameters of the space robot. `Default` gives the seed's values.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SpaceRobotParams {
    /// Satellite mass `M`, kg (each arm has `M/4`). Default 5.
    pub satellite_mass: f64,
    /// Length `L`, m: satellite long side and arm length. Default 1.
    pub length: f64,
    /// Yellow arm amplitude `θy0`, rad. Default 20° = 20π/180 exactly.
    pub yellow_amplitude: f64,
    /// Yellow arm angular frequency `Ωy`, rad/s. Default 1.5.
    pub yellow_frequency: f64,
    /// Green arm amplitude `θz0`, rad. Default −10° = −10π/180 exactly.
    pub green_amplitude: f64,
    /// Green arm angular frequency `Ωz`, rad/s. Default 0.8.
    pub green_frequency: f64,
}

impl Default for SpaceRobotParams {
    fn default() -> Self {
        SpaceRobotParams {
            satellite_mass: 5.0,
            length: 1.0,
            yellow_amplitude: 20.0f64.to_radians(),
            yellow_frequency: 1.5,
            green_amplitude: (-10.0f64).to_radians(),
            green_frequency: 0.8,
        }
    }
}

/// The ids of the space robot's three bodies, handed to the `add` callback
/// of [`SpaceRobot::with_force_elements`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpaceRobotBodies {
    /// The satellite (B).
    pub satellite: BodyId,
    /// The yellow arm (hinge about b2).
    pub yellow_arm: BodyId,
    /// The green arm (hinge about b3).
    pub green_arm: BodyId,
}

/// The built space robot: the model and the ids of its three bodies.
#[derive(Debug, Clone)]
pub struct SpaceRobot {
    model: Model,
    params: SpaceRobotParams,
    satellite: BodyId,
    yellow_arm: BodyId,
    green_arm: BodyId,
}

impl SpaceRobot {
    /// Builds the model. Errors name the parameter if a mass or length is not
    /// positive and finite.
    pub fn new(params: &SpaceRobotParams) -> Result<SpaceRobot, Error> {
        SpaceRobot::with_force_elements(params, |_, _| Ok(()))
    }

    /// Builds the model with extra force elements: once the three bodies are
    /// in, `add` is called with the builder and their ids and may add any
    /// force elements (central gravity, joint motors, ...). With an `add`
    /// that adds nothing this is [`SpaceRobot::new`].
    ///
    /// ```
    /// use kane::gravity::CentralGravity;
    /// use kane::models::space_robot::{SpaceRobot, SpaceRobotParams};
    /// let robot = SpaceRobot::with_force_elements(&SpaceRobotParams::default(), |b, _| {
    ///     b.add_force(CentralGravity::earth());
    ///     Ok(())
    /// })?;
    /// assert_eq!(robot.model().force_elements().len(), 1);
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn with_force_elements(
        params: &SpaceRobotParams,
        add: impl FnOnce(&mut ModelBuilder, &SpaceRobotBodies) -> Result<(), Error>,
    ) -> Result<SpaceRobot, Error> {
        let (m, l) = (params.satellite_mass, params.length);
        if !(m.is_finite() && m > 0.0) {
            return Err(Error::Build(BuildError::InvalidParameter {
                context: "space robot".into(),
                name: "satellite_mass",
                value: m,
                reason: "must be finite and positive",
            }));
        }
        if !(l.is_finite() && l > 0.0) {
            return Err(Error::Build(BuildError::InvalidParameter {
                context: "space robot".into(),
                name: "length",
                value: l,
                reason: "must be finite and positive",
            }));
        }
        for (name, value) in [
            ("yellow_amplitude", params.yellow_amplitude),
            ("yellow_frequency", params.yellow_frequency),
            ("green_amplitude", params.green_amplitude),
            ("green_frequency", params.green_frequency),
        ] {
            if !value.is_finite() {
                return Err(Error::Build(BuildError::InvalidParameter {
                    context: "space robot".into(),
                    name,
                    value,
                    reason: "must be finite",
                }));
            }
        }
        let mut b = ModelBuilder::new();
        let satellite = b.add_body(
            Body::cuboid("satellite", m, Vector3::new(l, l / 5.0, l / 5.0))?,
            Parent::Ground,
            Joint::free("satellite"),
        )?;
        // Each arm's frame turns with its joint; the rod lies along −x
        // (yellow) or +x (green) of that frame.
        let yellow = Body::slender_rod("yellow arm", m / 4.0, l, Vector3::x())?
            .with_center_of_mass(Vector3::new(-l / 2.0, 0.0, 0.0))?;
        let yellow_arm = b.add_body(
            yellow,
            satellite,
            Joint::revolute("yellow hinge", Vector3::y())
                .with_parent_placement(Isometry3::translation(l / 2.0, 0.0, 0.0))
                .prescribed(Sinusoid::new(
                    params.yellow_amplitude,
                    params.yellow_frequency,
                )),
        )?;
        let green = Body::slender_rod("green arm", m / 4.0, l, Vector3::x())?
            .with_center_of_mass(Vector3::new(l / 2.0, 0.0, 0.0))?;
        let green_arm = b.add_body(
            green,
            satellite,
            Joint::revolute("green hinge", Vector3::z())
                .with_parent_placement(Isometry3::translation(-l / 2.0, l / 10.0, 0.0))
                .prescribed(OneMinusCos {
                    amplitude: params.green_amplitude,
                    angular_frequency: params.green_frequency,
                }),
        )?;
        add(
            &mut b,
            &SpaceRobotBodies {
                satellite,
                yellow_arm,
                green_arm,
            },
        )?;
        Ok(SpaceRobot {
            model: b.build()?,
            params: *params,
            satellite,
            yellow_arm,
            green_arm,
        })
    }

    /// The multibody model: `q = (x, y, z, qw, qx, qy, qz)`, `u = (u1..u6)`.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &SpaceRobotParams {
        &self.params
    }

    /// The satellite body (B).
    pub fn satellite(&self) -> BodyId {
        self.satellite
    }

    /// The yellow arm (hinge about b2).
    pub fn yellow_arm(&self) -> BodyId {
        self.yellow_arm
    }

    /// The green arm (hinge about b3).
    pub fn green_arm(&self) -> BodyId {
        self.green_arm
    }
}
