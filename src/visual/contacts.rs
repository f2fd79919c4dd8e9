//! Contact marks in recordings: per frame, the contact points, normals and
//! force vectors, and how the viewer and the GIF renderer draw them.

use nalgebra::Vector3;

use super::VisualError;
use super::model::Color;
use super::recording::{Recorder, Recording};
use crate::Model;
use crate::contact::{CompliantContact, ContactReport};
use crate::ode::Solution;

/// One contact of a recorded frame: where it is, its normal and the force.
///
/// From a [`ContactReport`] (`From`): the point, the unit normal from B
/// into A, and the total force on A ([`ContactReport::force`]: normal plus
/// friction), all in E components. Any other force or impulse can be
/// recorded the same way with [`ContactMark::new`] (for example the
/// impulses of a rigid impact, in N s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMark {
    /// Contact point, absolute, E components, m.
    pub point: Vector3<f64>,
    /// Unit normal from B into A, E components.
    pub normal: Vector3<f64>,
    /// Force on A at the point, N, E components.
    pub force: Vector3<f64>,
}

impl ContactMark {
    /// A mark at `point` (m) with `normal` and `force` (N), E components.
    pub fn new(point: Vector3<f64>, normal: Vector3<f64>, force: Vector3<f64>) -> ContactMark {
        ContactMark {
            point,
            normal,
            force,
        }
    }

    /// The first non-finite field (`"point"`, `"normal"`, `"force"`), if
    /// any.
    pub(crate) fn non_finite_field(&self) -> Option<&'static str> {
        [
            ("point", &self.point),
            ("normal", &self.normal),
            ("force", &self.force),
        ]
        .into_iter()
        .find(|(_, v)| !v.iter().all(|x| x.is_finite()))
        .map(|(name, _)| name)
    }
}

impl From<&ContactReport> for ContactMark {
    fn from(r: &ContactReport) -> ContactMark {
        ContactMark::new(r.point, r.normal, r.force())
    }
}

/// How contacts are drawn (a field of [`View`](super::View)).
///
/// Each contact of the frame nearest the drawn time is a disc of 4 pixels'
/// radius at its point and an arrow from the point to
/// `point + force_scale · force`. They are drawn over the bodies (not depth
/// sorted), so that a contact under a body stays visible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactStyle {
    /// Draw the contacts (the HTML viewer has a check box for it too).
    /// Default true.
    pub show: bool,
    /// Arrow length per unit force, m/N, finite and positive; `None`
    /// (default): the largest force of the recording is drawn `0.25 R` long
    /// for a scene of radius R ([`Scene::radius`](super::Scene::radius)).
    /// The HTML viewer can multiply it by 1/4 to 4.
    pub force_scale: Option<f64>,
    /// Colour of the contact points. Default black.
    pub point_color: Color,
    /// Colour of the force arrows. Default magenta.
    pub force_color: Color,
}

impl Default for ContactStyle {
    fn default() -> Self {
        ContactStyle {
            show: true,
            force_scale: None,
            point_color: Color::rgb(0x10, 0x10, 0x10),
            force_color: Color::rgb(0xd0, 0x1c, 0x8b),
        }
    }
}

impl ContactStyle {
    pub(crate) fn check(&self) -> Result<(), VisualError> {
        match self.force_scale {
            Some(k) if !(k.is_finite() && k > 0.0) => Err(VisualError::InvalidParameter {
                context: "contact style".into(),
                name: "force_scale",
                value: k,
                reason: "must be finite and positive",
            }),
            _ => Ok(()),
        }
    }

    /// The arrow length per unit force for a scene of radius `radius`
    /// whose largest force is `max_force`, m/N (0 if no force).
    pub(crate) fn resolve(&self, radius: f64, max_force: f64) -> f64 {
        match self.force_scale {
            Some(k) => k,
            None if max_force > 0.0 => 0.25 * radius / max_force,
            None => 0.0,
        }
    }
}

impl Recording {
    /// The contact marks of frame `frame` (empty for a frame recorded
    /// without contacts), or `None` past the last frame.
    pub fn contacts(&self, frame: usize) -> Option<&[ContactMark]> {
        let start = *self.contact_start.get(frame)?;
        let end = self
            .contact_start
            .get(frame + 1)
            .copied()
            .unwrap_or(self.contacts.len());
        self.contacts.get(start..end)
    }

    /// The poses at every output point of `solution` (as
    /// [`from_solution`](Self::from_solution)) and, for each, the contacts
    /// of `contact` at that state ([`CompliantContact::contacts`], so the
    /// element's own buffers are not touched).
    ///
    /// Errors: those of [`from_solution`](Self::from_solution), an
    /// evaluation error of the element ([`VisualError::Model`]), and
    /// [`VisualError::NonFiniteContact`] for a report with a non-finite
    /// point, normal or force.
    ///
    /// ```
    /// use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
    /// use kane::ode::{Integrator, Output, Rk45, Rk45Options};
    /// use kane::visual::{Recording, Scene, View, VisualModel};
    /// use kane::{Body, Joint, ModelBuilder, MultibodySystem, Parent, UniformGravity};
    /// use nalgebra::Vector3;
    /// // A ball resting 1 mm deep in the ground.
    /// let mut b = ModelBuilder::new();
    /// let ball = b.add_body(Body::sphere("ball", 1.0, 0.1)?, Parent::Ground, Joint::free("f"))?;
    /// let contact = CompliantContact::new(
    ///     vec![
    ///         ContactGeometry::ground_plane("ground", 0.0)?,
    ///         ContactGeometry::sphere("ball", ball.into(), Vector3::zeros(), 0.1)?,
    ///     ],
    ///     HuntCrossley::new(1e4, 1.5, 0.5)?,
    ///     RegularizedCoulomb::new(0.5, 1e-3)?,
    /// )?;
    /// b.add_force(contact.clone());
    /// b.add_force(UniformGravity { acceleration: Vector3::new(0.0, 0.0, -9.81) });
    /// let model = b.build()?;
    /// let mut y0 = vec![0.0, 0.0, 0.099, 1.0, 0.0, 0.0, 0.0];
    /// y0.extend([0.0; 6]);
    /// let solution = Integrator::new().output(Output::Interval(0.01)).run(
    ///     &mut MultibodySystem::new(&model),
    ///     &mut Rk45::new(y0.len(), Rk45Options::default())?,
    ///     0.0, &y0, 0.1,
    /// )?;
    /// let recording = Recording::from_solution_with_contacts(&model, &solution, &contact)?;
    /// let first = recording.contacts(0).unwrap();
    /// // k δ^1.5 = 1e4 · (1e-3)^1.5 N, straight up, at the ball's lowest point's midway.
    /// assert_eq!(first.len(), 1);
    /// assert!((first[0].force.z - 1e4 * 1e-3f64.powf(1.5)).abs() < 1e-12);
    /// let scene = Scene::new(&VisualModel::from_model(&model), &recording, &View::default())?;
    /// assert!(scene.force_scale() > 0.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_solution_with_contacts(
        model: &Model,
        solution: &Solution,
        contact: &CompliantContact,
    ) -> Result<Recording, VisualError> {
        let nq = model.nq();
        let mut recorder = Recorder::with_capacity(model, solution.len())?;
        for (t, y) in solution.iter() {
            let (q, u) = y.split_at(nq.min(y.len()));
            recorder.record_with_contacts(t, q, u, contact)?;
        }
        Ok(recorder.finish())
    }
}

impl Recorder<'_> {
    /// Appends the poses at `(t, q, u)` (as [`record`](Self::record)) and
    /// the contacts of `contact` at that state
    /// ([`CompliantContact::contacts`]; allocates).
    ///
    /// Errors: those of [`record`](Self::record), an evaluation error of
    /// the element, and [`VisualError::NonFiniteContact`]. On an error
    /// nothing is recorded.
    pub fn record_with_contacts(
        &mut self,
        t: f64,
        q: &[f64],
        u: &[f64],
        contact: &CompliantContact,
    ) -> Result<(), VisualError> {
        self.check_time(t)?;
        let reports = {
            let kin = self.model.kinematics(&mut self.ws, t, q, u)?;
            contact.contacts(&kin)?
        };
        let marks: Vec<ContactMark> = reports.iter().map(ContactMark::from).collect();
        self.record_with_marks(t, q, u, &marks)
    }

    /// Appends the poses at `(t, q, u)` (as [`record`](Self::record)) with
    /// the contact marks `marks` as the frame's contacts.
    ///
    /// Errors: those of [`record`](Self::record), and
    /// [`VisualError::NonFiniteContact`] for a mark with a non-finite
    /// point, normal or force (nothing is skipped silently). On an error
    /// nothing is recorded.
    pub fn record_with_marks(
        &mut self,
        t: f64,
        q: &[f64],
        u: &[f64],
        marks: &[ContactMark],
    ) -> Result<(), VisualError> {
        let frame = self.num_frames();
        for (k, m) in marks.iter().enumerate() {
            if let Some(field) = m.non_finite_field() {
                return Err(VisualError::NonFiniteContact {
                    frame,
                    contact: k,
                    field,
                });
            }
        }
        let rec = &mut self.recording;
        rec.contacts
            .try_reserve(marks.len())
            .map_err(|_| VisualError::TooLarge {
                what: "recorded contacts",
                len: rec.contacts.len().saturating_add(marks.len()),
            })?;
        self.record(t, q, u)?;
        // `record` added the frame and its (empty) contact range.
        self.recording.contacts.extend_from_slice(marks);
        Ok(())
    }
}
