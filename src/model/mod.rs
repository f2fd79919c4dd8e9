//! The immutable model: bodies, the joint tree, force elements.
//!
//! Build one with [`ModelBuilder`]; bodies are added parent first, so body
//! indices are a topological order of the tree (every parent index is smaller
//! than its children's).

pub mod body;
// The model layer's errors (re-exported at the crate root and in
// `kane::error`, whose `Error` joins them with the other layers' from above).
pub(crate) mod build_error;
pub(crate) mod eval_error;
pub mod force;
pub mod force_derivatives;
pub mod frame;
pub mod joint;
mod joint_inertia;
pub(crate) mod topology;
pub(crate) mod view;

use std::collections::HashMap;
use std::sync::Arc;

pub use body::{Body, parallel_axis};
pub(crate) use build_error::{BuildError, InertiaDefect};
pub(crate) use eval_error::EvalError;
pub use force::ForceElement;
pub use frame::{Components, Frame, FrameId, FrameRef};
pub(crate) use joint::JointData;
pub use joint::{BodyId, Drive, Joint, JointKind, Parent};
use topology::Topology;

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
    /// The same elements with the `UniformGravity` ones summed into one
    /// acceleration, which the inverse dynamics folds into the ground's.
    pub(crate) folded: force::FoldedForces,
    pub(crate) nq: usize,
    pub(crate) nu: usize,
    /// For each speed: the body whose joint owns it.
    pub(crate) speed_body: Vec<usize>,
    pub(crate) speed_names: Vec<String>,
    /// Offsets in q of every quaternion (free and spherical joints), with
    /// the body whose joint owns it.
    pub(crate) quaternion_offsets: Vec<(usize, usize)>,
    /// Identifies the model for its workspaces and its [`BodyId`]s (clones
    /// share it: they are the same system); the tag of the builder that built
    /// it.
    pub(crate) id: u64,
    /// The method du/dt runs: the user's, with `Auto` resolved by size once
    /// (see [`ForwardDynamics`](crate::ForwardDynamics)).
    pub(crate) forward_dynamics: crate::ForwardDynamics,
    /// For each speed, its parent speed λ(r) < r in the tree of speeds (the
    /// previous speed of its joint, else the last speed of the nearest
    /// ancestor joint with speeds): the sparsity of the mass matrix.
    pub(crate) speed_parent: Vec<Option<usize>>,
    /// The same as a tree with its runs of consecutive speeds, for the
    /// tree-sparse factorization.
    pub(crate) speed_tree: crate::math::ltdl::SpeedTree,
    /// Whether the mass-matrix path factors M by the tree-sparse `LᵀDL`
    /// rather than the dense Cholesky (see `ModelBuilder::build`).
    pub(crate) sparse_factor: bool,
    /// Whether body 0 is on a free joint to the ground: then the evaluation
    /// runs in a frame that translates with that joint (see
    /// [`Kinematics`](crate::kinematics::Kinematics) and the crate docs on
    /// the computation frame).
    pub(crate) frame_root: bool,
    /// Body index by body name, and by joint name.
    pub(crate) body_by_name: HashMap<String, usize>,
    pub(crate) body_by_joint_name: HashMap<String, usize>,
    /// Parent array, depth-first order, subtree ranges, prescribed joints.
    pub(crate) topology: Topology,
    /// Named frames fixed in bodies (`frame.rs`), and their index by name.
    pub(crate) frames: Vec<frame::Frame>,
    pub(crate) frame_by_name: HashMap<String, usize>,
}

/// Source of [`Model`] ids (drawn by [`ModelBuilder::new`]).
static NEXT_MODEL_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// A fresh builder (and so model) tag.
pub(crate) fn new_builder_tag() -> u64 {
    NEXT_MODEL_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl Model {
    /// The model with `method` as its way of solving for du/dt. It is the
    /// same system: workspaces of `self` stay valid for it.
    pub fn with_forward_dynamics(mut self, method: crate::ForwardDynamics) -> Model {
        self.forward_dynamics = method.resolve_for(self.nu, self.frame_root);
        self
    }

    /// The method [`Model::udot`] runs: the one set, or for
    /// [`ForwardDynamics::Auto`](crate::ForwardDynamics::Auto) the choice by
    /// size. Never `Auto`.
    pub fn forward_dynamics(&self) -> crate::ForwardDynamics {
        self.forward_dynamics
    }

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
    pub fn body(&self, id: BodyId) -> Result<&Body, EvalError> {
        self.check_body(id).map(|k| &self.bodies[k])
    }

    /// The joint that connects body `id` to its parent.
    pub fn joint(&self, id: BodyId) -> Result<&Joint, EvalError> {
        self.joint_data(id).map(|j| &j.joint)
    }

    /// The parent of body `id` (`None` for a joint to the ground).
    pub fn parent(&self, id: BodyId) -> Result<Option<BodyId>, EvalError> {
        self.joint_data(id)
            .map(|j| j.parent.map(|p| self.body_id_of(p)))
    }

    /// All body ids, in order.
    pub fn body_ids(&self) -> impl Iterator<Item = BodyId> + '_ {
        (0..self.bodies.len()).map(|k| self.body_id_of(k))
    }

    /// The body named `name`, if any. O(1).
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.body_by_name.get(name).map(|&k| self.body_id_of(k))
    }

    /// The body whose joint (to its parent or the ground) is named `name`, if
    /// any: the id that names the joint. O(1). With [`Model::q_range`] and
    /// [`Model::u_range`] this maps a joint name (a URDF joint, say) to its
    /// coordinates and speeds.
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent};
    /// use nalgebra::Vector3;
    /// let mut b = ModelBuilder::new();
    /// let base = b.add_body(Body::sphere("base", 10.0, 0.5)?, Parent::Ground, Joint::free("float"))?;
    /// let tip = Body::point_mass("tip", 1.0)?.with_center_of_mass(Vector3::x())?;
    /// b.add_body(tip, base, Joint::revolute("shoulder", Vector3::z()))?;
    /// let model = b.build()?;
    /// let shoulder = model.joint_id("shoulder").unwrap();
    /// assert_eq!((model.q_range(shoulder)?, model.u_range(shoulder)?), (7..8, 6..7));
    /// assert!(model.joint_id("elbow").is_none());
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn joint_id(&self, name: &str) -> Option<BodyId> {
        self.body_by_joint_name
            .get(name)
            .map(|&k| self.body_id_of(k))
    }

    /// Range of body `id`'s joint coordinates in q (empty when prescribed or fixed).
    pub fn q_range(&self, id: BodyId) -> Result<std::ops::Range<usize>, EvalError> {
        self.joint_data(id).map(|j| j.q_offset..j.q_offset + j.nq)
    }

    /// Range of body `id`'s joint speeds in u (empty when prescribed or fixed).
    pub fn u_range(&self, id: BodyId) -> Result<std::ops::Range<usize>, EvalError> {
        self.joint_data(id).map(|j| j.u_offset..j.u_offset + j.nu)
    }

    /// Name of generalized speed `r`, `joint/speed` (e.g. `base/wx`).
    pub fn speed_name(&self, r: usize) -> Result<&str, EvalError> {
        self.speed_names
            .get(r)
            .map(String::as_str)
            .ok_or(EvalError::UnknownSpeed {
                index: r,
                nu: self.nu,
            })
    }

    /// The body whose joint owns generalized speed `r`.
    pub fn speed_body(&self, r: usize) -> Result<BodyId, EvalError> {
        self.speed_body
            .get(r)
            .map(|&b| self.body_id_of(b))
            .ok_or(EvalError::UnknownSpeed {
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
        self.joints.iter().for_each(|j| j.neutral(&mut q));
        q
    }

    /// Normalizes every quaternion in `q` in place (the projection to apply
    /// after an integration step).
    ///
    /// # Quaternions off unit norm
    ///
    /// Every evaluation uses the attitude `q/|q|`, for any finite norm above
    /// `sqrt(f64::MIN_POSITIVE)` (below it: [`EvalError::DegenerateQuaternion`]),
    /// and the kinematic equations ([`Model::qdot`]) make `q/|q|` turn at
    /// exactly ω whatever `|q|` is, so a state such as `q = (2, 0, 0, 0)` is
    /// integrated correctly as it is. Normalizing the initial state with this
    /// function is still recommended (absolute tolerances then mean the same
    /// for every quaternion component).
    ///
    /// # Cached derivatives after the projection
    ///
    /// The quaternion rates `½ q ⊗ (0, ω)` scale with `|q|`, and du/dt
    /// depends on `q/|q|` only. After a step, `|q| − 1` is the step's drift
    /// of the norm (round-off and the local error of the integrator, not a
    /// property of the motion); renormalizing changes the quaternion rates by
    /// that relative amount and nothing else. This is the size of the
    /// projection itself, far below the step's error tolerance, so a
    /// post-step hook that calls this function may return
    /// [`PostStep::Projected`](crate::ode::PostStep::Projected) and keep the
    /// cached (FSAL) derivative, as the space robot's simulation does.
    pub fn normalize_quaternions(&self, q: &mut [f64]) -> Result<(), EvalError> {
        check_len("q", self.nq, q.len())?;
        for &(w, body) in &self.quaternion_offsets {
            joint::quaternion::normalize(&mut q[w..w + 4]).map_err(|norm| {
                EvalError::DegenerateQuaternion {
                    joint: self.joints[body].joint.name.clone(),
                    index: w,
                    norm,
                }
            })?;
        }
        Ok(())
    }

    /// The bodies of body `id`'s subtree: `id` first, then its descendants
    /// depth first (children in the order they were added).
    pub fn subtree(&self, id: BodyId) -> Result<impl Iterator<Item = BodyId> + '_, EvalError> {
        let k = self.check_body(id)?;
        let t = &self.topology;
        Ok(t.dfs_order[t.subtree_range(k)]
            .iter()
            .map(|&b| self.body_id_of(b)))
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

    pub(crate) fn joint_data(&self, id: BodyId) -> Result<&JointData, EvalError> {
        self.check_body(id).map(|k| &self.joints[k])
    }

    /// The id of body index `k` (< the number of bodies) in this model.
    #[inline]
    pub(crate) fn body_id_of(&self, k: usize) -> BodyId {
        BodyId {
            index: k,
            model: self.id,
        }
    }

    /// The index of body `id`: refuses an id of another model
    /// ([`EvalError::ForeignBody`]) and an index out of range.
    pub(crate) fn check_body(&self, id: BodyId) -> Result<usize, EvalError> {
        if id.model != self.id {
            Err(EvalError::ForeignBody {
                index: id.index,
                id_model: id.model,
                model: self.id,
            })
        } else if id.index < self.bodies.len() {
            Ok(id.index)
        } else {
            Err(EvalError::UnknownBody {
                index: id.index,
                bodies: self.bodies.len(),
            })
        }
    }

    pub(crate) fn check_speed(&self, r: usize) -> Result<(), EvalError> {
        if r < self.nu {
            Ok(())
        } else {
            Err(EvalError::UnknownSpeed {
                index: r,
                nu: self.nu,
            })
        }
    }
}

/// The tree-sparse `LᵀDL` takes `Σ_r d_r²/2` multiply-adds for speed depths
/// `d_r` (the length of r's chain of λ), the dense Cholesky `nu³/6`; with
/// its loops over runs of consecutive speeds the sparse kernel costs only a
/// little more per operation, and is used when it needs at most 0.4 of the
/// dense kernel's operations. Measured (callgrind instructions per du/dt of
/// the `floating_tree` models, each kernel forced, sparse / dense): 4x6 tree
/// (operation ratio 0.26) 78.8 k / 91.0 k, chosen sparse; 2x8 tree (0.55)
/// 57.8 k / 55.7 k, chain of 16 links (1.0) 68.3 k / 59.5 k, of 64 links
/// 643 k / 578 k, dense.
fn use_sparse_factor(speed_parent: &[Option<usize>]) -> bool {
    let mut depth = vec![0usize; speed_parent.len()];
    let mut sparse = 0.0;
    for (r, p) in speed_parent.iter().enumerate() {
        depth[r] = p.map_or(1, |p| depth[p] + 1);
        sparse += (depth[r] * depth[r]) as f64 / 2.0;
    }
    let n = speed_parent.len() as f64;
    sparse <= 0.4 * n * n * n / 6.0
}

pub(crate) fn check_len(
    what: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), EvalError> {
    if expected == found {
        Ok(())
    } else {
        Err(EvalError::StateLength {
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
#[derive(Debug)]
pub struct ModelBuilder {
    /// Tag of the ids this builder returns, and of the model it builds.
    id: u64,
    bodies: Vec<Body>,
    joints: Vec<JointData>,
    forces: Vec<Arc<dyn ForceElement>>,
    folded: force::FoldedForces,
    nq: usize,
    nu: usize,
    forward_dynamics: crate::ForwardDynamics,
    /// Names taken so far, with their body index, for O(1) duplicate checks
    /// and the model's lookups by name.
    body_names: HashMap<String, usize>,
    joint_names: HashMap<String, usize>,
    /// Frames added so far (`frame.rs`), and their index by name.
    frames: Vec<frame::Frame>,
    frame_names: HashMap<String, usize>,
}

impl Default for ModelBuilder {
    fn default() -> ModelBuilder {
        ModelBuilder::new()
    }
}

impl ModelBuilder {
    /// An empty builder, with a tag of its own for the [`BodyId`]s it returns
    /// (the built model keeps it).
    pub fn new() -> ModelBuilder {
        ModelBuilder::with_tag(new_builder_tag())
    }

    /// An empty builder whose ids carry `tag` (from [`new_builder_tag`]), for
    /// importers that hand out ids before the builder exists.
    pub(crate) fn with_tag(tag: u64) -> ModelBuilder {
        ModelBuilder {
            id: tag,
            bodies: Vec::new(),
            joints: Vec::new(),
            forces: Vec::new(),
            folded: force::FoldedForces::default(),
            nq: 0,
            nu: 0,
            forward_dynamics: crate::ForwardDynamics::default(),
            body_names: HashMap::new(),
            joint_names: HashMap::new(),
            frames: Vec::new(),
            frame_names: HashMap::new(),
        }
    }

    /// Adds `body`, connected to `parent` by `joint`; returns its id.
    ///
    /// Errors: [`BuildError::UnknownParent`], [`BuildError::ForeignBody`] for a parent
    /// id returned by another builder, [`BuildError::DuplicateName`],
    /// [`BuildError::InvalidAxis`], [`BuildError::PrescribedMultiDof`],
    /// [`BuildError::InvalidParameter`] for a non-finite placement.
    pub fn add_body(
        &mut self,
        body: Body,
        parent: impl Into<Parent>,
        joint: Joint,
    ) -> Result<BodyId, BuildError> {
        let parent = match parent.into() {
            Parent::Ground => None,
            Parent::Body(id) if id.model != self.id => {
                return Err(BuildError::ForeignBody {
                    index: id.index,
                    id_model: id.model,
                    model: self.id,
                });
            }
            Parent::Body(BodyId { index: p, .. }) if p < self.bodies.len() => Some(p),
            Parent::Body(BodyId { index: p, .. }) => {
                return Err(BuildError::UnknownParent {
                    joint: joint.name,
                    parent: p,
                    bodies: self.bodies.len(),
                });
            }
        };
        if self.body_names.contains_key(body.name()) {
            return Err(BuildError::DuplicateName {
                name: body.name().to_owned(),
            });
        }
        if self.joint_names.contains_key(&joint.name) {
            return Err(BuildError::DuplicateName { name: joint.name });
        }
        let data = JointData::new(joint, parent, self.nq, self.nu)?;
        let (nq, nu) = (data.nq, data.nu);
        self.nq += nq;
        self.nu += nu;
        // Recorded only once every check has passed: a refused body leaves
        // the builder as it was.
        let k = self.bodies.len();
        self.body_names.insert(body.name().to_owned(), k);
        self.joint_names.insert(data.joint.name.clone(), k);
        self.bodies.push(body);
        self.joints.push(data);
        Ok(BodyId {
            index: k,
            model: self.id,
        })
    }

    /// Sets how [`Model::udot`] solves for du/dt (default
    /// [`ForwardDynamics::Auto`](crate::ForwardDynamics::Auto)).
    #[deprecated(
        note = "use `Model::with_forward_dynamics`, the one way to choose the method: it applies to every model (built, imported from URDF, built-in)"
    )]
    pub fn forward_dynamics(&mut self, method: crate::ForwardDynamics) -> &mut ModelBuilder {
        self.forward_dynamics = method;
        self
    }

    /// Adds a force element (gravity, a spring, a user's own).
    pub fn add_force(&mut self, element: impl ForceElement + 'static) -> &mut ModelBuilder {
        let element = Arc::new(element);
        self.folded.push(&element);
        self.forces.push(element);
        self
    }

    /// Finishes the model. Errors: [`BuildError::EmptyModel`];
    /// [`BuildError::SingularJointInertia`] for a body that its joint rotates
    /// about an axis with no inertia (a point mass or a slender rod on a free
    /// joint, a point mass on a spherical joint at its position, a hinge
    /// along a rod). Decided exactly for every body whose subtree is rigid
    /// (the body and what is welded to it by fixed joints); a singularity
    /// that depends on moving descendants shows at the first evaluation as
    /// [`EvalError::MassMatrixNotPositiveDefinite`], naming the body and joint.
    pub fn build(self) -> Result<Model, BuildError> {
        if self.bodies.is_empty() {
            return Err(BuildError::EmptyModel);
        }
        let parents: Vec<Option<usize>> = self.joints.iter().map(|j| j.parent).collect();
        joint_inertia::check(&self.bodies, &self.joints, &parents)?;
        if self.bodies.iter().all(|b| b.mass() <= 0.0) {
            return Err(BuildError::NoMass);
        }
        let mut speed_body = Vec::with_capacity(self.nu);
        let mut speed_names = Vec::with_capacity(self.nu);
        let mut quaternion_offsets = Vec::new();
        let mut speed_parent = Vec::with_capacity(self.nu);
        // The last speed on the path from each body to the ground.
        let mut last_speed: Vec<Option<usize>> = Vec::with_capacity(self.joints.len());
        for (k, j) in self.joints.iter().enumerate() {
            let above = j.parent.and_then(|p| last_speed[p]);
            speed_parent.extend((0..j.nu).map(|i| {
                if i == 0 {
                    above
                } else {
                    Some(j.u_offset + i - 1)
                }
            }));
            last_speed.push(if j.nu > 0 {
                Some(j.u_offset + j.nu - 1)
            } else {
                above
            });
            for label in j.joint.speed_labels() {
                speed_body.push(k);
                speed_names.push(format!("{}/{}", j.joint.name, label));
            }
            if let (true, Some(at)) = (j.nq > 0, j.joint.kind.quaternion_at()) {
                quaternion_offsets.push((j.q_offset + at, k));
            }
        }
        let topology = Topology::new(parents, self.joints.iter().map(|j| j.joint.is_prescribed()));
        let frame_root = self.joints.first().is_some_and(|j| {
            j.parent.is_none() && matches!(j.joint.kind, joint::JointKind::Free) && j.nu == 6
        });
        Ok(Model {
            frame_root,
            topology,
            bodies: self.bodies,
            joints: self.joints,
            forces: self.forces,
            folded: self.folded,
            nq: self.nq,
            nu: self.nu,
            speed_body,
            speed_names,
            quaternion_offsets,
            id: self.id,
            body_by_name: self.body_names,
            body_by_joint_name: self.joint_names,
            forward_dynamics: self.forward_dynamics.resolve_for(self.nu, frame_root),
            sparse_factor: use_sparse_factor(&speed_parent),
            speed_tree: crate::math::ltdl::SpeedTree::new(speed_parent.clone()),
            speed_parent,
            frames: self.frames,
            frame_by_name: self.frame_names,
        })
    }
}
