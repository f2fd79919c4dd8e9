//! What a loaded robot offers before it is built.

use super::*;
use crate::SpringDamper;
use crate::error::Error;
use crate::model::{BodyId, ModelBuilder, Parent};
use crate::motion::PrescribedMotion;

impl UrdfRobot {
    /// The robot's name (the `<robot name>` attribute).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of bodies the robot adds.
    pub fn num_bodies(&self) -> usize {
        self.staged.len()
    }

    /// Every URDF joint, in file order.
    pub fn joints(&self) -> &[UrdfJoint] {
        &self.joints
    }

    /// The URDF joint named `name`.
    pub fn joint(&self, name: &str) -> Option<&UrdfJoint> {
        self.joint_index.get(name).map(|&i| &self.joints[i])
    }

    /// The body a URDF joint moves (`None` for a fixed or unknown joint; on
    /// a floating base [`ROOT_JOINT`] names the root's body).
    pub fn joint_body(&self, name: &str) -> Option<BodyId> {
        match self.joint_index.get(name) {
            Some(&i) => self.joints[i].body,
            None => (self.floating && name == ROOT_JOINT).then_some(BodyId {
                index: 0,
                model: self.tag,
            }),
        }
    }

    /// Every element of the file the importer did not read, in file order
    /// (see [`IgnoredElement`]). Check it when loading a file for the first
    /// time: a `<collision>` or `<gazebo>` is expected; an unknown element
    /// may carry something the robot needs.
    pub fn ignored_elements(&self) -> &[IgnoredElement] {
        &self.ignored
    }

    /// Where link `name` sits: its body (or the ground) and its pose there.
    pub fn link_frame(&self, name: &str) -> Option<&LinkFrame> {
        self.links.get(name)
    }

    /// Range in q of joint `name`'s coordinates in the model this robot
    /// builds (empty for a prescribed joint), or `None` if the robot has no
    /// such moving joint. O(n) in the number of bodies.
    pub fn q_range(&self, name: &str) -> Option<std::ops::Range<usize>> {
        let k = self.joint_body(name)?.index;
        let start: usize = self.staged[..k].iter().map(|s| s.joint.nq()).sum();
        Some(start..start + self.staged[k].joint.nq())
    }

    /// Range in u of joint `name`'s speeds (see [`q_range`](Self::q_range)).
    pub fn u_range(&self, name: &str) -> Option<std::ops::Range<usize>> {
        let k = self.joint_body(name)?.index;
        let start: usize = self.staged[..k].iter().map(|s| s.joint.nu()).sum();
        Some(start..start + self.staged[k].joint.nu())
    }

    /// Prescribes the coordinate of the revolute, continuous or prismatic
    /// joint `name` as `motion` (rad or m, a function of time). The joint
    /// then has no coordinate in q nor speed in u.
    ///
    /// Errors: [`UrdfError::UnknownJoint`], [`UrdfError::NotPrescribable`]
    /// for a fixed joint or the floating base.
    pub fn prescribe(
        &mut self,
        name: &str,
        motion: impl PrescribedMotion + 'static,
    ) -> Result<&mut UrdfRobot, Error> {
        if self.floating && name == ROOT_JOINT {
            return Err(UrdfError::NotPrescribable {
                joint: name.to_owned(),
            }
            .into());
        }
        let Some(info) = self.joint(name) else {
            return Err(UrdfError::UnknownJoint {
                joint: name.to_owned(),
            }
            .into());
        };
        let Some(BodyId { index: k, .. }) = info.body.filter(|_| {
            !matches!(
                info.joint_type,
                UrdfJointType::Floating | UrdfJointType::Planar
            )
        }) else {
            return Err(UrdfError::NotPrescribable {
                joint: name.to_owned(),
            }
            .into());
        };
        let s = &mut self.staged[k];
        s.joint = s.joint.clone().prescribed(motion);
        Ok(self)
    }

    /// A [`ModelBuilder`] holding the robot's bodies (ids as documented), to
    /// add force elements and further bodies to.
    pub fn into_builder(self) -> Result<ModelBuilder, Error> {
        let springs: Vec<_> = self
            .joint_limits()?
            .iter()
            .filter_map(crate::contact::JointLimitSpring::from_limit)
            .collect();
        let mut builder = ModelBuilder::with_tag(self.tag);
        let mut ids = Vec::new();
        ids.try_reserve(self.staged.len()).map_err(|_| {
            // Merge of the ODE error split: the allocation variant moved
            // to OdeError; a URDF-layer variant would fit better.
            Error::Ode(crate::ode::OdeError::DimensionTooLarge {
                what: "the URDF robot's bodies",
                dim: self.staged.len(),
            })
        })?;
        for s in self.staged {
            let parent = match s.parent {
                None => Parent::Ground,
                Some(p) => Parent::Body(ids[p]),
            };
            let id = builder.add_body(s.body, parent, s.joint)?;
            if self.viscous_damping && s.damping != 0.0 {
                // A spring-damper without stiffness: −d q̇, with exact
                // derivatives and a closed form for the code generator.
                builder.add_force(SpringDamper {
                    joint: id,
                    stiffness: 0.0,
                    damping: s.damping,
                    rest: 0.0,
                });
            }
            ids.push(id);
        }
        for spring in springs {
            builder.add_force(spring);
        }
        // Every link as a frame, welded ones included, in file order.
        for name in &self.link_names {
            let frame = &self.links[name];
            builder.add_frame(name.clone(), frame.parent, frame.pose)?;
        }
        Ok(builder)
    }

    /// The links' `<visual>` boxes, cylinders and spheres as a visual model
    /// of `model`, the model built from this robot (call it on a clone kept
    /// before [`build`](Self::build)): each shape on the body carrying its
    /// link, placed by the link frame and the visual `origin`, in its material
    /// colour (the robot-level `<material>` of that name if the visual names
    /// one without a colour; grey if none). Bodies without visuals are not
    /// drawn. Errors: [`VisualError::Model`](crate::visual::VisualError::Model)
    /// with [`EvalError::ForeignBody`](crate::EvalError::ForeignBody) when `model` was not built from this robot;
    /// a visual geometry with a negative or non-finite size.
    ///
    /// ```
    /// use kane::urdf::{self, UrdfOptions};
    /// let text = r#"<robot name="p">
    ///   <link name="base"/>
    ///   <link name="bob">
    ///     <inertial><mass value="2"/>
    ///       <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    ///     <visual><origin xyz="0 0 -1"/><geometry><sphere radius="0.1"/></geometry></visual>
    ///     <visual><geometry><mesh filename="bob.stl"/></geometry></visual>
    ///   </link>
    ///   <joint name="hinge" type="continuous">
    ///     <parent link="base"/><child link="bob"/><axis xyz="0 1 0"/>
    ///   </joint>
    /// </robot>"#;
    /// let robot = urdf::load_str(text, &UrdfOptions::fixed_base())?;
    /// let model = robot.clone().build()?;
    /// let visuals = robot.visual_model(&model)?;
    /// let bob = model.body_id("bob").unwrap();
    /// let sphere = &visuals.visuals(bob)?[0];
    /// assert_eq!(sphere.geometry, kane::visual::Geometry::Sphere { radius: 0.1 });
    /// assert_eq!(sphere.placement.translation.vector, nalgebra::Vector3::new(0.0, 0.0, -1.0));
    /// assert_eq!(visuals.visuals(bob)?.len(), 1);
    /// assert_eq!(robot.skipped_visuals(), ["bob: mesh `bob.stl`"]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn visual_model(
        &self,
        model: &crate::Model,
    ) -> Result<crate::visual::VisualModel, crate::visual::VisualError> {
        use crate::visual::{Color, Visual, VisualModel};
        let mut out = VisualModel::empty(model);
        for v in &self.visuals {
            let Some(frame) = self.links.get(&v.link) else {
                continue;
            };
            if let Parent::Body(body) = frame.parent {
                model.check_body(body)?;
                let color = v.color.unwrap_or(Color::rgb(160, 160, 160));
                out.push(body, Visual::new(v.geometry, frame.pose * v.origin, color)?)?;
            }
        }
        Ok(out)
    }

    /// The `<visual>` elements [`visual_model`](Self::visual_model) cannot
    /// draw, as `link: what` (meshes, capsules, visuals of links welded to a
    /// fixed base).
    pub fn skipped_visuals(&self) -> Vec<String> {
        let on_ground = self.visuals.iter().filter(|v| {
            self.links
                .get(&v.link)
                .is_none_or(|f| f.parent == Parent::Ground)
        });
        self.skipped_visuals
            .iter()
            .cloned()
            .chain(on_ground.map(|v| format!("{}: on the ground (fixed base)", v.link)))
            .collect()
    }

    /// The links' `<collision>` boxes and spheres as contact geometries of
    /// `model`, the model built from this robot (call it on a clone kept
    /// before [`build`](Self::build)): each on the body carrying its link
    /// (or on the ground for links welded to a fixed base), placed by the
    /// link frame and the collision `origin`, named `link/i` (the i-th
    /// collision element of the link read). Pass them, with a ground plane,
    /// to [`CompliantContact`](crate::contact::CompliantContact).
    ///
    /// Errors: [`EvalError::ForeignBody`](crate::EvalError::ForeignBody)
    /// when `model` was not built from this robot;
    /// [`BuildError::InvalidParameter`](crate::BuildError::InvalidParameter)
    /// for a size that is not finite and positive.
    ///
    /// ```
    /// use kane::urdf::{self, UrdfOptions};
    /// let text = r#"<robot name="leg">
    ///   <link name="foot">
    ///     <inertial><mass value="1"/>
    ///       <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    ///     <collision><origin xyz="0 0 -0.3"/><geometry><sphere radius="0.02"/></geometry></collision>
    ///     <collision><geometry><cylinder radius="0.02" length="0.3"/></geometry></collision>
    ///   </link>
    /// </robot>"#;
    /// let robot = urdf::load_str(text, &UrdfOptions::floating_base())?;
    /// let model = robot.clone().build()?;
    /// let geometries = robot.contact_geometries(&model)?;
    /// assert_eq!(geometries.len(), 1);
    /// assert_eq!(geometries[0].shape(), &kane::contact::Shape::Sphere { radius: 0.02 });
    /// assert_eq!(geometries[0].pose().translation.vector.z, -0.3);
    /// assert_eq!(robot.skipped_collisions(), ["foot: cylinder (no cylinder contact)"]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn contact_geometries(
        &self,
        model: &crate::Model,
    ) -> Result<Vec<crate::contact::ContactGeometry>, Error> {
        let mut out = Vec::with_capacity(self.collisions.len());
        let mut count: HashMap<&str, usize> = HashMap::new();
        for c in &self.collisions {
            let Some(frame) = self.links.get(&c.link) else {
                continue;
            };
            if let Parent::Body(body) = frame.parent {
                model.check_body(body)?;
            }
            let i = count.entry(c.link.as_str()).or_default();
            let name = format!("{}/{i}", c.link);
            *i += 1;
            out.push(crate::contact::ContactGeometry::new(
                name,
                frame.parent,
                frame.pose * c.origin,
                c.shape,
            )?);
        }
        Ok(out)
    }

    /// The `<collision>` elements [`contact_geometries`](Self::contact_geometries)
    /// skips, as `link: what` (meshes, cylinders, capsules).
    pub fn skipped_collisions(&self) -> &[String] {
        &self.skipped_collisions
    }

    /// The model of the robot alone (no force elements, unless viscous joint
    /// damping or spring-damper joint limits were asked for).
    pub fn build(self) -> Result<crate::Model, Error> {
        Ok(self.into_builder()?.build()?)
    }
}
