//! The compliant contact force element: geometries, laws, and the reports
//! of the last evaluation.

use std::sync::{Arc, Mutex, MutexGuard};

use nalgebra::Vector3;

use super::broad_phase::{Aabb, SweepAndPrune};
use super::compliant_laws::{HuntCrossley, RegularizedCoulomb};
use super::compliant_pass;
use super::geometry::{ContactGeometry, Placed};
use super::geometry_pairs::unsupported;
use crate::model::force::{ForceAccumulator, ForceElement};
use crate::model::view::Kinematics;
use crate::model::{BuildError, EvalError, Parent};

/// One contact of the last evaluation: which geometries, where, and the
/// forces. The force on A is `normal_force · normal + friction_force`, the
/// force on B its opposite, both at `point`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactReport {
    /// Index of geometry A in the element's geometries.
    pub geometry_a: usize,
    /// Index of geometry B.
    pub geometry_b: usize,
    /// The body carrying A (or the ground).
    pub body_a: Parent,
    /// The body carrying B (or the ground).
    pub body_b: Parent,
    /// Contact point, absolute, E components, m.
    pub point: Vector3<f64>,
    /// Unit normal from B into A, E components.
    pub normal: Vector3<f64>,
    /// Penetration δ, m (> 0).
    pub penetration: f64,
    /// Penetration rate δ̇, m/s (positive while approaching).
    pub penetration_rate: f64,
    /// Normal force on A, N (≥ 0).
    pub normal_force: f64,
    /// Friction force on A, N, E components (tangent to the contact).
    pub friction_force: Vector3<f64>,
    /// Slip velocity: A's contact point relative to B's, tangential part,
    /// m/s, E components.
    pub slip_velocity: Vector3<f64>,
}

impl ContactReport {
    /// The total force on A, N, E components.
    pub fn force(&self) -> Vector3<f64> {
        self.normal * self.normal_force + self.friction_force
    }
}

/// Which pairs of geometries are tested.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactOptions {
    /// Test geometries on a body against those on its parent body (default
    /// `false`: neighbouring links of a robot overlap at their joints, as
    /// MuJoCo and Drake exclude by default). Geometries on the same body,
    /// and two geometries on the ground, are never tested.
    pub adjacent_bodies: bool,
}

/// Compliant contact with friction between the geometries of a scene: a
/// [`ForceElement`].
///
/// At each evaluation, the broad phase (sweep and prune of bounding boxes,
/// `O(n + k)` for `n` geometries and `k` overlaps; every half-space against
/// every bounded geometry) finds the candidate pairs, the narrow phase
/// their contacts (see [`contact`](super) for the pairs supported), and
/// each contact adds a [`HuntCrossley`] normal force and a
/// [`RegularizedCoulomb`] friction force at its point, on both bodies.
/// Pairs of shapes the narrow phase has no test for produce no force and
/// are listed by [`unsupported_pairs`](Self::unsupported_pairs).
///
/// The element is a handle (cheap to clone, shared): add one clone to the
/// [`ModelBuilder`](crate::ModelBuilder) and keep another to read the
/// contacts of the last evaluation with
/// [`with_last_contacts`](Self::with_last_contacts). Evaluating allocates
/// nothing once the contact buffer has grown to the largest number of
/// simultaneous contacts seen (it starts with room for each bounded
/// geometry's points against each half-space, and two per bounded
/// geometry besides). Evaluations through clones of one model on several
/// threads serialize on the element's buffers; there the last contacts are
/// those of whichever evaluation ran last, and [`contacts`](Self::contacts)
/// gives those of a given state.
#[derive(Debug, Clone)]
pub struct CompliantContact {
    inner: Arc<Inner>,
}

#[derive(Debug)]
pub(crate) struct Inner {
    pub geometries: Vec<ContactGeometry>,
    pub normal: HuntCrossley,
    pub friction: RegularizedCoulomb,
    pub options: ContactOptions,
    /// Bounded geometries and half-spaces, by index.
    pub bounded: Vec<u32>,
    pub planes: Vec<u32>,
    unsupported: Vec<(usize, usize)>,
    scratch: Mutex<Scratch>,
}

/// The buffers of one evaluation.
#[derive(Debug, Clone)]
pub(crate) struct Scratch {
    /// Each geometry placed in E (relative to O').
    pub placed: Vec<Placed>,
    /// Each geometry's body index (`None`: the ground).
    pub body: Vec<Option<usize>>,
    /// Bounding boxes (half-spaces: unused).
    pub boxes: Vec<Aabb>,
    pub sweep: SweepAndPrune,
    pub reports: Vec<ContactReport>,
}

impl CompliantContact {
    /// Contact among `geometries` with the normal law `normal` and the
    /// friction law `friction`, default [`ContactOptions`].
    ///
    /// ```
    /// use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
    /// use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
    /// use nalgebra::Vector3;
    /// let mut b = ModelBuilder::new();
    /// let ball = b.add_body(Body::sphere("ball", 1.0, 0.1)?, Parent::Ground, Joint::free("float"))?;
    /// let contact = CompliantContact::new(
    ///     vec![
    ///         ContactGeometry::ground_plane("ground", 0.0)?,
    ///         ContactGeometry::sphere("ball", ball.into(), Vector3::zeros(), 0.1)?,
    ///     ],
    ///     HuntCrossley::new(1e6, 1.5, 0.2)?,
    ///     RegularizedCoulomb::new(0.5, 1e-3)?,
    /// )?;
    /// b.add_force(contact.clone());
    /// b.add_force(UniformGravity { acceleration: Vector3::new(0.0, 0.0, -9.81) });
    /// let model = b.build()?;
    /// // The ball 1 mm into the ground: one contact, pushing up.
    /// let mut ws = kane::Workspace::new(&model);
    /// let q = [0.0, 0.0, 0.099, 1.0, 0.0, 0.0, 0.0];
    /// let kin = model.kinematics(&mut ws, 0.0, &q, &[0.0; 6])?;
    /// let contacts = contact.contacts(&kin)?;
    /// assert_eq!(contacts.len(), 1);
    /// assert!((contacts[0].normal_force - 1e6 * 1e-3f64.powf(1.5)).abs() < 1e-9);
    /// # Ok::<(), kane::Error>(())
    /// ```
    ///
    /// Errors: [`BuildError::InvalidParameter`] for more than 2³² geometries.
    /// The geometries' bodies are checked against the model at each
    /// evaluation ([`EvalError::ForeignBody`], [`EvalError::UnknownBody`]).
    pub fn new(
        geometries: Vec<ContactGeometry>,
        normal: HuntCrossley,
        friction: RegularizedCoulomb,
    ) -> Result<CompliantContact, BuildError> {
        CompliantContact::with_options(geometries, normal, friction, ContactOptions::default())
    }

    /// As [`new`](Self::new), with the pair options `options`.
    pub fn with_options(
        geometries: Vec<ContactGeometry>,
        normal: HuntCrossley,
        friction: RegularizedCoulomb,
        options: ContactOptions,
    ) -> Result<CompliantContact, BuildError> {
        // Re-check the laws: their fields are private, so this holds unless
        // deserialized from bad data.
        let normal =
            HuntCrossley::new(normal.stiffness(), normal.exponent(), normal.dissipation())?;
        let friction = RegularizedCoulomb::new(friction.friction(), friction.transition_speed())?;
        let (mut bounded, mut planes) = (Vec::new(), Vec::new());
        for (i, g) in geometries.iter().enumerate() {
            let i = u32::try_from(i).map_err(|_| BuildError::InvalidParameter {
                context: "compliant contact".into(),
                name: "number of geometries",
                value: geometries.len() as f64,
                reason: "must fit in 32 bits",
            })?;
            if g.shape().is_bounded() {
                bounded.push(i);
            } else {
                planes.push(i);
            }
        }
        let mut unsupported_pairs = Vec::new();
        for (i, a) in geometries.iter().enumerate() {
            for (j, b) in geometries.iter().enumerate().skip(i + 1) {
                if a.parent() != b.parent() && unsupported(a.shape(), b.shape()) {
                    unsupported_pairs.push((i, j));
                }
            }
        }
        let n = geometries.len();
        let per_plane: usize = bounded
            .iter()
            .map(|&i| match geometries[i as usize].shape() {
                super::Shape::Box { .. } => 8,
                super::Shape::Capsule { .. } => 2,
                _ => 1,
            })
            .sum();
        let reserve = per_plane * planes.len() + 2 * bounded.len();
        let scratch = Scratch {
            placed: vec![Placed::IDENTITY; n],
            body: vec![None; n],
            boxes: vec![(Vector3::zeros(), Vector3::zeros()); n],
            sweep: SweepAndPrune::new(&bounded),
            reports: Vec::with_capacity(reserve),
        };
        Ok(CompliantContact {
            inner: Arc::new(Inner {
                geometries,
                normal,
                friction,
                options,
                bounded,
                planes,
                unsupported: unsupported_pairs,
                scratch: Mutex::new(scratch),
            }),
        })
    }

    /// The geometries, in the order given (the indices of the reports).
    pub fn geometries(&self) -> &[ContactGeometry] {
        &self.inner.geometries
    }

    /// The normal force law.
    pub fn normal_law(&self) -> &HuntCrossley {
        &self.inner.normal
    }

    /// The friction law.
    pub fn friction_law(&self) -> &RegularizedCoulomb {
        &self.inner.friction
    }

    /// Pairs of geometries (indices, on different parents) of shapes the
    /// narrow phase has no test for (box–box, box–capsule): they never
    /// produce a contact.
    pub fn unsupported_pairs(&self) -> &[(usize, usize)] {
        &self.inner.unsupported
    }

    fn scratch(&self) -> MutexGuard<'_, Scratch> {
        // A panic elsewhere while the lock was held leaves buffers that the
        // next evaluation overwrites entirely: the poison carries no state.
        self.inner
            .scratch
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Calls `read` with the contacts of the last evaluation (of
    /// [`accumulate`](ForceElement::accumulate) or
    /// [`evaluate`](Self::evaluate)), without copying them. In an
    /// integration, the last evaluation may be a trial stage of a step: to
    /// read the contacts of an output state, evaluate there.
    pub fn with_last_contacts<R>(&self, read: impl FnOnce(&[ContactReport]) -> R) -> R {
        read(&self.scratch().reports)
    }

    /// A copy of the contacts of the last evaluation (see
    /// [`with_last_contacts`](Self::with_last_contacts)).
    pub fn last_contacts(&self) -> Vec<ContactReport> {
        self.with_last_contacts(<[ContactReport]>::to_vec)
    }

    /// Finds the contacts and their forces at `kin` into the element's
    /// buffers (read them with [`with_last_contacts`](Self::with_last_contacts));
    /// returns their number. Allocates nothing once the buffer has grown
    /// (see the type's docs).
    ///
    /// Errors: [`EvalError::ForeignBody`] or [`EvalError::UnknownBody`] for
    /// a geometry on a body not in the model of `kin`.
    pub fn evaluate(&self, kin: &Kinematics<'_>) -> Result<usize, EvalError> {
        let mut s = self.scratch();
        compliant_pass::detect(&self.inner, kin, &mut s)?;
        Ok(s.reports.len())
    }

    /// The contacts at `kin`, in a new vector, without touching the
    /// element's buffers (so: safe to call beside evaluations on other
    /// threads; allocates).
    pub fn contacts(&self, kin: &Kinematics<'_>) -> Result<Vec<ContactReport>, EvalError> {
        let mut s = self.scratch().clone();
        compliant_pass::detect(&self.inner, kin, &mut s)?;
        Ok(s.reports)
    }
}

impl ForceElement for CompliantContact {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let mut s = self.scratch();
        compliant_pass::detect(&self.inner, kin, &mut s)?;
        compliant_pass::apply(&s, forces);
        Ok(())
    }

    /// The elastic energy `Σ k δⁿ⁺¹/(n + 1)` of the contacts at `kin`, J
    /// (the dissipation and friction are not conservative: with them, the
    /// total energy decreases).
    fn potential_energy(&self, kin: &Kinematics<'_>) -> Result<Option<f64>, EvalError> {
        let mut s = self.scratch();
        compliant_pass::detect(&self.inner, kin, &mut s)?;
        let hc = &self.inner.normal;
        Ok(Some(
            s.reports
                .iter()
                .map(|r| hc.elastic_energy(r.penetration))
                .sum(),
        ))
    }
}
