//! Named frames attached to bodies (or to the ground): the URDF links that
//! the importer welds into one body, end-effector and sensor frames, tool
//! points. A frame is pure description, a placement in its body's frame; its
//! pose, velocity, Jacobian and bias acceleration at a state are read from a
//! [`Kinematics`](crate::Kinematics) view (see `kane::kinematics`).
//!
//! Frame names form their own namespace (a frame may share its name with a
//! body, as a URDF link frame shares it with the body that carries it).

use nalgebra::Isometry3;

use super::{BodyId, BuildError, EvalError, Model, ModelBuilder, Parent};

/// A frame fixed in a body (or in the ground): its name, its carrier and its
/// placement there, `X_body_frame` (maps frame components and coordinates to
/// the body frame's).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub(crate) name: String,
    pub(crate) parent: Parent,
    pub(crate) placement: Isometry3<f64>,
}

impl Frame {
    /// The frame's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The body carrying the frame, or [`Parent::Ground`].
    pub fn parent(&self) -> Parent {
        self.parent
    }

    /// The frame's placement in its body's frame (or in E for a frame on the
    /// ground): `p_body = X p_frame`.
    pub fn placement(&self) -> &Isometry3<f64> {
        &self.placement
    }
}

/// Identifies a frame of one [`Model`] (returned by
/// [`ModelBuilder::add_frame`] and [`Model::frame_id`]); like a [`BodyId`],
/// it is refused by another model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FrameId {
    pub(crate) index: usize,
    pub(crate) model: u64,
}

impl FrameId {
    /// The frame's index in [`Model::frames`].
    pub fn index(&self) -> usize {
        self.index
    }
}

impl ModelBuilder {
    /// Attaches the frame `name` to `parent` (a body added before, or the
    /// ground) at `placement` (the frame's pose in the body frame); returns
    /// its id. Frames carry no mass and change no dynamics.
    ///
    /// Errors: [`BuildError::DuplicateName`] for a frame name used before,
    /// [`BuildError::ForeignBody`], [`BuildError::UnknownParent`] (its
    /// `joint` field then names the frame), [`BuildError::InvalidParameter`]
    /// for a non-finite placement.
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent};
    /// use nalgebra::{Isometry3, Vector3};
    /// let mut b = ModelBuilder::new();
    /// let arm = b.add_body(Body::sphere("arm", 1.0, 0.1)?, Parent::Ground, Joint::revolute("hinge", Vector3::z()))?;
    /// let tool = b.add_frame("tool", arm, Isometry3::translation(0.5, 0.0, 0.0))?;
    /// let model = b.build()?;
    /// assert_eq!(model.frame_id("tool"), Some(tool));
    /// assert_eq!(model.frame(tool)?.name(), "tool");
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn add_frame(
        &mut self,
        name: impl Into<String>,
        parent: impl Into<Parent>,
        placement: Isometry3<f64>,
    ) -> Result<FrameId, BuildError> {
        let name = name.into();
        let parent = parent.into();
        if let Parent::Body(id) = parent {
            if id.model != self.id {
                return Err(BuildError::ForeignBody {
                    index: id.index,
                    id_model: id.model,
                    model: self.id,
                });
            }
            if id.index >= self.bodies.len() {
                return Err(BuildError::UnknownParent {
                    joint: name,
                    parent: id.index,
                    bodies: self.bodies.len(),
                });
            }
        }
        let values = placement
            .translation
            .vector
            .iter()
            .chain(placement.rotation.coords.iter());
        if let Some(&value) = values.clone().find(|x| !x.is_finite()) {
            return Err(BuildError::InvalidParameter {
                context: format!("frame `{name}`"),
                name: "placement",
                value,
                reason: "must be finite",
            });
        }
        if self.frame_names.contains_key(&name) {
            return Err(BuildError::DuplicateName { name });
        }
        let index = self.frames.len();
        self.frame_names.insert(name.clone(), index);
        self.frames.push(Frame {
            name,
            parent,
            placement,
        });
        Ok(FrameId {
            index,
            model: self.id,
        })
    }
}

impl Model {
    /// Every frame, in the order added.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The frame named `name`, if any. O(1). A model imported from URDF has
    /// one frame per link, named after it, fixed-jointed links included.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frame_by_name.get(name).map(|&index| FrameId {
            index,
            model: self.id,
        })
    }

    /// The frame `id`. Errors: [`EvalError::ForeignFrame`],
    /// [`EvalError::UnknownFrame`].
    pub fn frame(&self, id: FrameId) -> Result<&Frame, EvalError> {
        Ok(&self.frames[self.check_frame(id)?])
    }

    pub(crate) fn check_frame(&self, id: FrameId) -> Result<usize, EvalError> {
        if id.model != self.id {
            Err(EvalError::ForeignFrame {
                index: id.index,
                id_model: id.model,
                model: self.id,
            })
        } else if id.index < self.frames.len() {
            Ok(id.index)
        } else {
            Err(EvalError::UnknownFrame {
                index: id.index,
                frames: self.frames.len(),
            })
        }
    }

    /// The body index carrying `parent` (`None` for the ground).
    pub(crate) fn carrier(&self, parent: Parent) -> Result<Option<usize>, EvalError> {
        match parent {
            Parent::Ground => Ok(None),
            Parent::Body(id) => self.check_body(id).map(Some),
        }
    }
}

/// Which frame a frame query is about: a model frame, a body frame, or a
/// point fixed in a body (whose frame's axes are the body's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrameRef {
    /// A frame of the model ([`ModelBuilder::add_frame`], the URDF links).
    Frame(FrameId),
    /// The body frame of a body.
    Body(BodyId),
    /// The body point at `point` (body-frame coordinates, m), with the
    /// body's axes.
    Point {
        /// The body carrying the point.
        body: BodyId,
        /// The point in body-frame coordinates, m.
        point: nalgebra::Vector3<f64>,
    },
}

impl From<FrameId> for FrameRef {
    fn from(id: FrameId) -> FrameRef {
        FrameRef::Frame(id)
    }
}

impl From<BodyId> for FrameRef {
    fn from(id: BodyId) -> FrameRef {
        FrameRef::Body(id)
    }
}

/// In which components a frame's velocity, acceleration or Jacobian is
/// written. Both give the velocity of the frame's origin and the frame's
/// angular velocity (not a spatial twist about the world origin); they
/// differ by the frame's rotation `R` (frame to E): `v_local = Rᵀ v_world`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Components {
    /// Inertial (E) axes: Pinocchio's `LOCAL_WORLD_ALIGNED`.
    #[doc(alias = "LOCAL_WORLD_ALIGNED")]
    World,
    /// The frame's own axes: Pinocchio's `LOCAL`.
    #[doc(alias = "LOCAL")]
    Local,
}
