//! The robot: its parameters and the model built from them.

use nalgebra::{Isometry3, Vector3};

use crate::error::Error;
use crate::model::BuildError;
use crate::model::{Body, BodyId, Joint, Model, ModelBuilder, Parent};
use crate::motion::{OneMinusCos, Sinusoid};

/// Physical parameters of the space robot. `Default` gives the seed's values.
///
/// For sweeps and dispersions: with prescribed joint motion and no external
/// forces, the equations of motion are homogeneous of degree one in the
/// masses (`M(q, t) du/dt = f(q, u, t)` with `M` and `f` both linear in
/// them), so scaling *every* mass by one factor changes no motion. Inertia
/// dispersions act through the mass ratios (the arm masses
/// [`yellow_arm_mass`](Self::yellow_arm_mass) and
/// [`green_arm_mass`](Self::green_arm_mass) against `M`) and the lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SpaceRobotParams {
    /// Satellite mass `M`, kg (each arm has `M/4` unless its mass is given).
    /// Default 5.
    pub satellite_mass: f64,
    /// Length `L`, m: satellite long side (and each arm's length unless
    /// given). Default 1.
    pub length: f64,
    /// Yellow arm amplitude `θy0`, rad. Default 20° = 20π/180 exactly.
    pub yellow_amplitude: f64,
    /// Yellow arm angular frequency `Ωy`, rad/s. Default 1.5.
    pub yellow_frequency: f64,
    /// Green arm amplitude `θz0`, rad. Default −10° = −10π/180 exactly.
    pub green_amplitude: f64,
    /// Green arm angular frequency `Ωz`, rad/s. Default 0.8.
    pub green_frequency: f64,
    /// Yellow arm mass, kg. `None` (the default): the seed's `M/4`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub yellow_arm_mass: Option<f64>,
    /// Green arm mass, kg. `None` (the default): the seed's `M/4`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub green_arm_mass: Option<f64>,
    /// Yellow arm length, m. `None` (the default): the seed's `L`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub yellow_arm_length: Option<f64>,
    /// Green arm length, m. `None` (the default): the seed's `L`. The hinges
    /// stay where `L` puts them (`r_BM = (L/2) b1`,
    /// `r_BN = −(L/2) b1 + (L/10) b2`).
    #[cfg_attr(feature = "serde", serde(default))]
    pub green_arm_length: Option<f64>,
}

impl SpaceRobotParams {
    /// The yellow arm's mass: [`yellow_arm_mass`](Self::yellow_arm_mass),
    /// else `M/4`.
    pub fn yellow_mass(&self) -> f64 {
        self.yellow_arm_mass.unwrap_or(self.satellite_mass / 4.0)
    }

    /// The green arm's mass: [`green_arm_mass`](Self::green_arm_mass), else
    /// `M/4`.
    pub fn green_mass(&self) -> f64 {
        self.green_arm_mass.unwrap_or(self.satellite_mass / 4.0)
    }

    /// The yellow arm's length: [`yellow_arm_length`](Self::yellow_arm_length),
    /// else `L`.
    pub fn yellow_length(&self) -> f64 {
        self.yellow_arm_length.unwrap_or(self.length)
    }

    /// The green arm's length: [`green_arm_length`](Self::green_arm_length),
    /// else `L`.
    pub fn green_length(&self) -> f64 {
        self.green_arm_length.unwrap_or(self.length)
    }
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
            yellow_arm_mass: None,
            green_arm_mass: None,
            yellow_arm_length: None,
            green_arm_length: None,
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
        let positive = [
            ("satellite_mass", Some(m)),
            ("length", Some(l)),
            ("yellow_arm_mass", params.yellow_arm_mass),
            ("green_arm_mass", params.green_arm_mass),
            ("yellow_arm_length", params.yellow_arm_length),
            ("green_arm_length", params.green_arm_length),
        ];
        for (name, value) in positive {
            if let Some(value) = value
                && !(value.is_finite() && value > 0.0)
            {
                return Err(Error::Build(BuildError::InvalidParameter {
                    context: "space robot".into(),
                    name,
                    value,
                    reason: "must be finite and positive",
                }));
            }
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
        let (yellow_l, green_l) = (params.yellow_length(), params.green_length());
        let yellow = Body::slender_rod("yellow arm", params.yellow_mass(), yellow_l, Vector3::x())?
            .with_center_of_mass(Vector3::new(-yellow_l / 2.0, 0.0, 0.0))?;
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
        let green = Body::slender_rod("green arm", params.green_mass(), green_l, Vector3::x())?
            .with_center_of_mass(Vector3::new(green_l / 2.0, 0.0, 0.0))?;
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

    /// The robot's generated equations (the module
    /// `src/models/space_robot/generated.rs`, regenerated and compared in the
    /// tests), if they are this robot's: the default parameters and no
    /// force elements. Otherwise [`CodegenError::ModelMismatch`](crate::codegen::CodegenError::ModelMismatch).
    pub fn generated_equations(&self) -> Result<super::SpaceRobotEquations, Error> {
        let reason = if self.params != SpaceRobotParams::default() {
            Some(
                "it was generated for the default SpaceRobotParams; generate code for this robot with kane::codegen::generate",
            )
        } else if !self.model.force_elements().is_empty() {
            Some(
                "it was generated without force elements; generate code for this robot with kane::codegen::generate",
            )
        } else {
            None
        };
        match reason {
            None => Ok(super::SpaceRobotEquations),
            Some(reason) => Err(crate::codegen::CodegenError::ModelMismatch {
                model: "space robot".to_owned(),
                reason,
            }
            .into()),
        }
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
