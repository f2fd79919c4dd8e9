//! Look-ups by name on a built model.

use crate::Model;
use crate::model::BodyId;

impl Model {
    /// The body whose joint (to its parent or the ground) is named `name`,
    /// if any. With [`Model::q_range`] and [`Model::u_range`] this maps a
    /// joint name (a URDF joint, say) to its coordinates and speeds. O(n) in
    /// the number of bodies: look up once, keep the ranges.
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent};
    /// use nalgebra::Vector3;
    /// let mut b = ModelBuilder::new();
    /// let base = b.add_body(Body::sphere("base", 10.0, 0.5)?, Parent::Ground, Joint::free("float"))?;
    /// b.add_body(Body::point_mass("tip", 1.0)?, base, Joint::revolute("shoulder", Vector3::z()))?;
    /// let model = b.build()?;
    /// let shoulder = model.joint_id("shoulder").unwrap();
    /// assert_eq!((model.q_range(shoulder)?, model.u_range(shoulder)?), (7..8, 6..7));
    /// assert!(model.joint_id("elbow").is_none());
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn joint_id(&self, name: &str) -> Option<BodyId> {
        self.body_ids()
            .find(|&b| self.joint(b).is_ok_and(|j| j.name() == name))
    }
}
