//! The immutable model: bodies, the joint tree, force elements.
//!
//! Build one with [`ModelBuilder`]; bodies are added parent first, so body
//! indices are a topological order of the tree (every parent index is smaller
//! than its children's).

pub mod body;
mod evaluate;
pub mod force;
pub mod joint;
pub(crate) mod topology;

use std::collections::HashSet;
use std::sync::Arc;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::error::Error;
pub use body::{Body, parallel_axis};
pub use force::ForceElement;
pub use joint::{BodyId, Drive, Joint, JointKind, Parent};
use topology::Topology;

/// A joint with everything the evaluation needs precomputed.
#[derive(Debug, Clone)]
pub(crate) struct JointData {
    pub joint: Joint,
    pub parent: Option<usize>,
    /// Unit axis (revolute/prismatic), joint-frame components.
    pub axis: Vector3<f64>,
    /// `Some(i)` when the axis is exactly the joint frame's i-th coordinate
    /// axis: a revolute rotation then mixes only two columns.
    pub coordinate_axis: Option<usize>,
    pub parent_rotation: Matrix3<f64>,
    pub parent_translation: Vector3<f64>,
    pub child_rotation: Matrix3<f64>,
    pub child_translation: Vector3<f64>,
    /// Placement rotations that are exactly the identity are skipped.
    pub parent_rotation_is_identity: bool,
    pub child_rotation_is_identity: bool,
    /// First index of the joint's coordinates in q.
    pub q_offset: usize,
    /// First index of the joint's speeds in u.
    pub u_offset: usize,
    pub nq: usize,
    pub nu: usize,
}

/// A multibody system: a tree of rigid bodies connected by joints, and the
/// force elements acting on it. Immutable once built, `Send + Sync`, cheap to
/// share across threads; evaluate it with a [`Workspace`](crate::Workspace).
///
/// The state is `(t, q, u)`: `q` holds the free joints' coordinates body by
/// body in the order bodies were added ([`JointKind`] lists each kind's
/// layout), `u` the generalized speeds in the same order. Prescribed
/// coordinates are in neither.
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) bodies: Vec<Body>,
    pub(crate) joints: Vec<JointData>,
    pub(crate) forces: Vec<Arc<dyn ForceElement>>,
    pub(crate) nq: usize,
    pub(crate) nu: usize,
    /// For each speed: the body whose joint owns it.
    pub(crate) speed_body: Vec<usize>,
    pub(crate) speed_names: Vec<String>,
    /// Offsets in q of every quaternion (free and spherical joints), with
    /// the body whose joint owns it.
    pub(crate) quaternion_offsets: Vec<(usize, usize)>,
    /// Identifies the model for its workspaces (clones share it: they are the
    /// same system).
    pub(crate) id: u64,
    /// Parent array, depth-first order, subtree ranges, prescribed joints.
    pub(crate) topology: Topology,
}

/// Source of [`Model`] ids.
static NEXT_MODEL_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

impl Model {
    /// Number of bodies.
    pub fn num_bodies(&self) -> usize {
        self.bodies.len()
    }

    /// Length of the coordinate vector q.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of generalized speeds (length of u).
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// The body with index `id`.
    pub fn body(&self, id: BodyId) -> Result<&Body, Error> {
        self.bodies.get(id.0).ok_or(Error::UnknownBody {
            index: id.0,
            bodies: self.bodies.len(),
        })
    }

    /// The joint that connects body `id` to its parent.
    pub fn joint(&self, id: BodyId) -> Result<&Joint, Error> {
        self.joints
            .get(id.0)
            .map(|j| &j.joint)
            .ok_or(Error::UnknownBody {
                index: id.0,
                bodies: self.bodies.len(),
            })
    }

    /// The parent of body `id` (`None` for a joint to the ground).
    pub fn parent(&self, id: BodyId) -> Result<Option<BodyId>, Error> {
        self.joints
            .get(id.0)
            .map(|j| j.parent.map(BodyId))
            .ok_or(Error::UnknownBody {
                index: id.0,
                bodies: self.bodies.len(),
            })
    }

    /// All body ids, in order.
    pub fn body_ids(&self) -> impl Iterator<Item = BodyId> + '_ {
        (0..self.bodies.len()).map(BodyId)
    }

    /// The body named `name`, if any.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.name() == name)
            .map(BodyId)
    }

    /// Range of body `id`'s joint coordinates in q (empty when prescribed or fixed).
    pub fn q_range(&self, id: BodyId) -> Result<std::ops::Range<usize>, Error> {
        self.joint_data(id).map(|j| j.q_offset..j.q_offset + j.nq)
    }

    /// Range of body `id`'s joint speeds in u (empty when prescribed or fixed).
    pub fn u_range(&self, id: BodyId) -> Result<std::ops::Range<usize>, Error> {
        self.joint_data(id).map(|j| j.u_offset..j.u_offset + j.nu)
    }

    /// Name of generalized speed `r`, `joint/speed` (e.g. `base/wx`).
    pub fn speed_name(&self, r: usize) -> Result<&str, Error> {
        self.speed_names
            .get(r)
            .map(String::as_str)
            .ok_or(Error::UnknownSpeed {
                index: r,
                nu: self.nu,
            })
    }

    /// The body whose joint owns generalized speed `r`.
    pub fn speed_body(&self, r: usize) -> Result<BodyId, Error> {
        self.speed_body
            .get(r)
            .map(|&b| BodyId(b))
            .ok_or(Error::UnknownSpeed {
                index: r,
                nu: self.nu,
            })
    }

    /// The force elements acting on the model.
    pub fn force_elements(&self) -> &[Arc<dyn ForceElement>] {
        &self.forces
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(Body::mass).sum()
    }

    /// The neutral coordinates: zero positions and angles, identity
    /// quaternions.
    pub fn neutral_q(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for &(w, _) in &self.quaternion_offsets {
            q[w] = 1.0;
        }
        q
    }

    /// Normalizes every quaternion in `q` in place (the projection to apply
    /// after an integration step).
    pub fn normalize_quaternions(&self, q: &mut [f64]) -> Result<(), Error> {
        check_len("q", self.nq, q.len())?;
        for &(w, body) in &self.quaternion_offsets {
            let n = q[w..w + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(n.is_finite() && n > f64::MIN_POSITIVE.sqrt()) {
                return Err(Error::DegenerateQuaternion {
                    joint: self.joints[body].joint.name.clone(),
                    index: w,
                    norm: n,
                });
            }
            q[w..w + 4].iter_mut().for_each(|x| *x /= n);
        }
        Ok(())
    }

    /// The bodies of body `id`'s subtree: `id` first, then its descendants
    /// depth first (children in the order they were added).
    pub fn subtree(&self, id: BodyId) -> Result<impl Iterator<Item = BodyId> + '_, Error> {
        let k = self.check_body(id)?;
        let t = &self.topology;
        Ok(t.dfs_order[t.subtree_range(k)].iter().map(|&b| BodyId(b)))
    }

    /// The number of prescribed joints (the length of
    /// [`Dynamics::drive_forces`](crate::Dynamics::drive_forces)'s output).
    pub fn num_prescribed(&self) -> usize {
        self.topology.prescribed.len()
    }

    /// True if body `ancestor` is `body` or on its path to the ground. O(1).
    #[inline]
    pub(crate) fn supports(&self, ancestor: usize, body: usize) -> bool {
        self.topology.supports(ancestor, body)
    }

    pub(crate) fn joint_data(&self, id: BodyId) -> Result<&JointData, Error> {
        self.joints.get(id.0).ok_or(Error::UnknownBody {
            index: id.0,
            bodies: self.bodies.len(),
        })
    }

    pub(crate) fn check_body(&self, id: BodyId) -> Result<usize, Error> {
        if id.0 < self.bodies.len() {
            Ok(id.0)
        } else {
            Err(Error::UnknownBody {
                index: id.0,
                bodies: self.bodies.len(),
            })
        }
    }

    pub(crate) fn check_speed(&self, r: usize) -> Result<(), Error> {
        if r < self.nu {
            Ok(())
        } else {
            Err(Error::UnknownSpeed {
                index: r,
                nu: self.nu,
            })
        }
    }
}

pub(crate) fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), Error> {
    if expected == found {
        Ok(())
    } else {
        Err(Error::StateLength {
            what,
            expected,
            found,
        })
    }
}

/// Builds a [`Model`] body by body.
///
/// ```
/// use kane::{Body, Joint, ModelBuilder, Parent};
/// use nalgebra::Vector3;
/// let mut b = ModelBuilder::new();
/// let base = b.add_body(Body::sphere("base", 10.0, 0.5)?, Parent::Ground, Joint::free("float"))?;
/// let link = Body::slender_rod("link", 1.0, 1.0, Vector3::x())?
///     .with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))?;
/// b.add_body(link, base, Joint::revolute("shoulder", Vector3::z()))?;
/// let model = b.build()?;
/// assert_eq!((model.nq(), model.nu()), (8, 7));
/// # Ok::<(), kane::Error>(())
/// ```
#[derive(Debug, Default)]
pub struct ModelBuilder {
    bodies: Vec<Body>,
    joints: Vec<JointData>,
    forces: Vec<Arc<dyn ForceElement>>,
    nq: usize,
    nu: usize,
    /// Names taken so far, for O(1) duplicate checks.
    body_names: HashSet<String>,
    joint_names: HashSet<String>,
}

impl ModelBuilder {
    /// An empty builder.
    pub fn new() -> ModelBuilder {
        ModelBuilder::default()
    }

    /// Adds `body`, connected to `parent` by `joint`; returns its id.
    ///
    /// Errors: [`Error::UnknownParent`], [`Error::DuplicateName`],
    /// [`Error::InvalidAxis`], [`Error::PrescribedMultiDof`],
    /// [`Error::InvalidParameter`] for a non-finite placement.
    pub fn add_body(
        &mut self,
        body: Body,
        parent: impl Into<Parent>,
        joint: Joint,
    ) -> Result<BodyId, Error> {
        let parent = match parent.into() {
            Parent::Ground => None,
            Parent::Body(BodyId(p)) if p < self.bodies.len() => Some(p),
            Parent::Body(BodyId(p)) => {
                return Err(Error::UnknownParent {
                    joint: joint.name,
                    parent: p,
                    bodies: self.bodies.len(),
                });
            }
        };
        if self.body_names.contains(body.name()) {
            return Err(Error::DuplicateName {
                name: body.name().to_owned(),
            });
        }
        if self.joint_names.contains(&joint.name) {
            return Err(Error::DuplicateName { name: joint.name });
        }
        let axis = match joint.kind {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
                let n = axis.norm();
                // The same rule as for body axes: any finite direction that
                // can be normalized.
                if !(n.is_finite() && n > f64::MIN_POSITIVE.sqrt()) {
                    return Err(Error::InvalidAxis {
                        joint: joint.name,
                        axis: [axis.x, axis.y, axis.z],
                    });
                }
                axis / n
            }
            _ => {
                if joint.is_prescribed() {
                    return Err(Error::PrescribedMultiDof { joint: joint.name });
                }
                Vector3::zeros()
            }
        };
        let mut joint = joint;
        match &mut joint.kind {
            JointKind::Revolute { axis: a } | JointKind::Prismatic { axis: a } => *a = axis,
            _ => {}
        }
        for (name, iso) in [
            ("parent_placement", &joint.parent_placement),
            ("child_placement", &joint.child_placement),
        ] {
            let bad = iso
                .translation
                .vector
                .iter()
                .chain(iso.rotation.coords.iter())
                .find(|v| !v.is_finite());
            if let Some(&value) = bad {
                return Err(Error::InvalidParameter {
                    context: format!("joint `{}`", joint.name),
                    name,
                    value,
                    reason: "placements must be finite",
                });
            }
            // A `UnitQuaternion` built unchecked may not be unit; a scaled
            // rotation would silently scale the child's geometry.
            let norm = iso.rotation.coords.norm();
            if (norm - 1.0).abs() > 1e-12 {
                return Err(Error::InvalidParameter {
                    context: format!("joint `{}`", joint.name),
                    name,
                    value: norm,
                    reason: "the placement's rotation quaternion must have unit norm",
                });
            }
        }
        let (nq, nu) = (joint.nq(), joint.nu());
        let coordinate_axis = (0..3).find(|&i| axis == Vector3::ith(i, 1.0));
        let data = JointData {
            parent,
            axis,
            coordinate_axis,
            parent_rotation: *joint
                .parent_placement
                .rotation
                .to_rotation_matrix()
                .matrix(),
            parent_translation: joint.parent_placement.translation.vector,
            child_rotation: *joint.child_placement.rotation.to_rotation_matrix().matrix(),
            child_translation: joint.child_placement.translation.vector,
            parent_rotation_is_identity: joint.parent_placement.rotation
                == UnitQuaternion::identity(),
            child_rotation_is_identity: joint.child_placement.rotation
                == UnitQuaternion::identity(),
            q_offset: self.nq,
            u_offset: self.nu,
            nq,
            nu,
            joint,
        };
        self.nq += nq;
        self.nu += nu;
        // Recorded only once every check has passed: a refused body leaves
        // the builder as it was.
        self.body_names.insert(body.name().to_owned());
        self.joint_names.insert(data.joint.name.clone());
        self.bodies.push(body);
        self.joints.push(data);
        Ok(BodyId(self.bodies.len() - 1))
    }

    /// Adds a force element (gravity, a spring, a user's own).
    pub fn add_force(&mut self, element: impl ForceElement + 'static) -> &mut ModelBuilder {
        self.forces.push(Arc::new(element));
        self
    }

    /// Finishes the model. Errors: [`Error::EmptyModel`].
    pub fn build(self) -> Result<Model, Error> {
        if self.bodies.is_empty() {
            return Err(Error::EmptyModel);
        }
        let mut speed_body = Vec::with_capacity(self.nu);
        let mut speed_names = Vec::with_capacity(self.nu);
        let mut quaternion_offsets = Vec::new();
        for (k, j) in self.joints.iter().enumerate() {
            for label in j.joint.speed_labels() {
                speed_body.push(k);
                speed_names.push(format!("{}/{}", j.joint.name, label));
            }
            if j.nq > 0 {
                match j.joint.kind {
                    JointKind::Free => quaternion_offsets.push((j.q_offset + 3, k)),
                    JointKind::Spherical => quaternion_offsets.push((j.q_offset, k)),
                    _ => {}
                }
            }
        }
        let topology = Topology::new(
            self.joints.iter().map(|j| j.parent).collect(),
            self.joints.iter().map(|j| j.joint.is_prescribed()),
        );
        Ok(Model {
            topology,
            bodies: self.bodies,
            joints: self.joints,
            forces: self.forces,
            nq: self.nq,
            nu: self.nu,
            speed_body,
            speed_names,
            quaternion_offsets,
            id: NEXT_MODEL_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        })
    }
}
