//! Recordings: the pose of every body at output times.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::contacts::ContactMark;
use super::{VisualError, try_vec};
use crate::ode::Solution;
use crate::{Model, Workspace};

/// The poses of every body of a model at increasing times, with the system
/// centre of mass, as the kinematics compute them.
///
/// Pose `k` of a frame maps body-`k` components to inertial (E) components
/// (rotation) and holds the absolute position of the body frame's origin in
/// E, m (translation). Along a body's history the quaternion sign is kept
/// continuous (each is flipped, if need be, to lie on the side of the one
/// before), so that neighbouring frames can be interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    names: Vec<String>,
    times: Vec<f64>,
    /// Frame-major: frame `i`, body `k` at `i * nb + k`.
    poses: Vec<Isometry3<f64>>,
    center_of_mass: Vec<Vector3<f64>>,
    /// Frame `i`'s contact marks are `contacts[contact_start[i]..]` up to
    /// the next frame's start (see `contacts.rs`).
    pub(super) contact_start: Vec<usize>,
    pub(super) contacts: Vec<ContactMark>,
}

impl Recording {
    /// The poses at every output point of `solution`, whose states are
    /// `y = (q, u)` of `model` (as [`MultibodySystem`](crate::MultibodySystem)
    /// integrates them). The times must increase strictly
    /// ([`VisualError::NonIncreasingTime`]; reverse a backward integration
    /// first); a state the kinematics refuse is a [`VisualError::Model`].
    pub fn from_solution(model: &Model, solution: &Solution) -> Result<Recording, VisualError> {
        let nq = model.nq();
        let mut recorder = Recorder::with_capacity(model, solution.len())?;
        for (t, y) in solution.iter() {
            // A state of the wrong length leaves q or u of the wrong length,
            // which the kinematics refuse by name.
            let (q, u) = y.split_at(nq.min(y.len()));
            recorder.record(t, q, u)?;
        }
        Ok(recorder.finish())
    }

    /// Number of recorded frames.
    pub fn num_frames(&self) -> usize {
        self.times.len()
    }

    /// Number of bodies.
    pub fn num_bodies(&self) -> usize {
        self.names.len()
    }

    /// Body names, in body order.
    pub fn body_names(&self) -> &[String] {
        &self.names
    }

    /// The time stamps, s, strictly increasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The poses of all bodies at frame `frame` (body order), or `None`.
    pub fn frame(&self, frame: usize) -> Option<&[Isometry3<f64>]> {
        let nb = self.names.len();
        let start = frame.checked_mul(nb)?;
        self.poses.get(start..start.checked_add(nb)?)
    }

    /// The pose of body `body` at frame `frame`, or `None`.
    pub fn pose(&self, frame: usize, body: crate::BodyId) -> Option<&Isometry3<f64>> {
        self.frame(frame)?.get(body.index())
    }

    /// The system centre of mass at frame `frame`, m, E components.
    pub fn center_of_mass(&self, frame: usize) -> Option<&Vector3<f64>> {
        self.center_of_mass.get(frame)
    }
}

/// The frames around time `t` in the increasing `times` and the weight of
/// the later one: `(i, i + 1, s)` with `t = (1 − s) t_i + s t_{i+1}`; `t` is
/// clamped to the span (NaN counts as its start). `None` if `times` is empty.
pub(crate) fn bracket(times: &[f64], t: f64) -> Option<(usize, usize, f64)> {
    let n = times.len();
    if n == 0 {
        return None;
    }
    if n == 1 || t.is_nan() || t <= times[0] {
        return Some((0, 0, 0.0));
    }
    if t >= times[n - 1] {
        return Some((n - 1, n - 1, 0.0));
    }
    // First index with times[j] > t; 1 <= j <= n - 1 here.
    let j = times.partition_point(|&x| x <= t);
    let (t0, t1) = (times[j - 1], times[j]);
    Some((j - 1, j, (t - t0) / (t1 - t0)))
}

/// Linear interpolation of two poses: positions linearly, rotations by the
/// normalized linear blend of their (sign-continuous) quaternions, as the
/// HTML viewer does.
pub(crate) fn blend(a: &Isometry3<f64>, b: &Isometry3<f64>, s: f64) -> Isometry3<f64> {
    if s == 0.0 {
        return *a;
    }
    let p = a.translation.vector * (1.0 - s) + b.translation.vector * s;
    let q = a.rotation.coords * (1.0 - s) + b.rotation.coords * s;
    let rotation = UnitQuaternion::new_normalize(nalgebra::Quaternion::from(q));
    Isometry3::from_parts(Translation3::from(p), rotation)
}

/// Records poses state by state, with its own [`Workspace`]: for example in
/// an [`Integrator::post_step`](crate::ode::Integrator::post_step) hook, or
/// over states computed any other way.
///
/// ```
/// use kane::visual::Recorder;
/// use kane::motion::Sinusoid;
/// use kane::{Body, Joint, ModelBuilder, Parent};
/// use nalgebra::Vector3;
/// // A rod swinging by a prescribed angle: no state at all (nq = nu = 0).
/// let mut b = ModelBuilder::new();
/// let rod = b.add_body(
///     Body::slender_rod("rod", 1.0, 1.0, Vector3::x())?.with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))?,
///     Parent::Ground,
///     Joint::revolute("hinge", Vector3::z()).prescribed(Sinusoid::new(1.0, 2.0)),
/// )?;
/// let model = b.build()?;
/// let mut recorder = Recorder::new(&model);
/// for i in 0..=10 {
///     recorder.record(0.1 * i as f64, &[], &[])?;
/// }
/// let recording = recorder.finish();
/// assert_eq!(recording.num_frames(), 11);
/// assert!(recording.pose(10, rod).is_some());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Recorder<'m> {
    pub(super) model: &'m Model,
    pub(super) ws: Workspace,
    pub(super) recording: Recording,
}

impl<'m> Recorder<'m> {
    /// An empty recording of `model`.
    pub fn new(model: &'m Model) -> Recorder<'m> {
        Recorder {
            model,
            ws: Workspace::new(model),
            recording: Recording {
                names: model
                    .body_ids()
                    .filter_map(|id| model.body(id).ok())
                    .map(|b| b.name().to_owned())
                    .collect(),
                times: Vec::new(),
                poses: Vec::new(),
                center_of_mass: Vec::new(),
                contact_start: Vec::new(),
                contacts: Vec::new(),
            },
        }
    }

    /// An empty recording with room for `frames` frames
    /// ([`VisualError::TooLarge`] if that much memory is not available).
    pub fn with_capacity(model: &'m Model, frames: usize) -> Result<Recorder<'m>, VisualError> {
        let mut r = Recorder::new(model);
        let nb = model.num_bodies();
        let poses = frames.checked_mul(nb).ok_or(VisualError::TooLarge {
            what: "recorded poses",
            len: usize::MAX,
        })?;
        r.recording.times = try_vec("recorded times", frames)?;
        r.recording.poses = try_vec("recorded poses", poses)?;
        r.recording.center_of_mass = try_vec("recorded centres of mass", frames)?;
        r.recording.contact_start = try_vec("recorded contact ranges", frames)?;
        Ok(r)
    }

    /// Appends the poses at `(t, q, u)` (the speeds do not change a pose but
    /// the kinematics check them). `t` must exceed the last recorded time.
    pub fn record(&mut self, t: f64, q: &[f64], u: &[f64]) -> Result<(), VisualError> {
        self.check_time(t)?;
        let rec = &mut self.recording;
        let nb = rec.names.len();
        rec.poses
            .try_reserve(nb)
            .map_err(|_| VisualError::TooLarge {
                what: "recorded poses",
                len: rec.poses.len().saturating_add(nb),
            })?;
        rec.times
            .try_reserve(1)
            .map_err(|_| VisualError::TooLarge {
                what: "recorded times",
                len: rec.times.len().saturating_add(1),
            })?;
        rec.center_of_mass
            .try_reserve(1)
            .map_err(|_| VisualError::TooLarge {
                what: "recorded centres of mass",
                len: rec.center_of_mass.len().saturating_add(1),
            })?;
        rec.contact_start
            .try_reserve(1)
            .map_err(|_| VisualError::TooLarge {
                what: "recorded contact ranges",
                len: rec.contact_start.len().saturating_add(1),
            })?;
        let kin = self.model.kinematics(&mut self.ws, t, q, u)?;
        let start = rec.poses.len();
        for id in self.model.body_ids() {
            let mut rotation = UnitQuaternion::from_rotation_matrix(&kin.rotation(id)?);
            if start >= nb {
                let before = &rec.poses[start - nb + id.index()].rotation;
                if before.coords.dot(&rotation.coords) < 0.0 {
                    rotation = UnitQuaternion::new_unchecked(-rotation.into_inner());
                }
            }
            let origin = kin.origin(id)?;
            rec.poses
                .push(Isometry3::from_parts(Translation3::from(origin), rotation));
        }
        rec.center_of_mass.push(kin.system_center_of_mass());
        rec.contact_start.push(rec.contacts.len());
        rec.times.push(t);
        Ok(())
    }

    /// [`VisualError::NonIncreasingTime`] unless `t` exceeds the last
    /// recorded time.
    pub(super) fn check_time(&self, t: f64) -> Result<(), VisualError> {
        let times = &self.recording.times;
        match times.last() {
            Some(&previous) if t.is_nan() || t <= previous => Err(VisualError::NonIncreasingTime {
                index: times.len(),
                t,
                previous,
            }),
            _ => Ok(()),
        }
    }

    /// Frames recorded so far.
    pub fn num_frames(&self) -> usize {
        self.recording.num_frames()
    }

    /// The recording.
    pub fn finish(self) -> Recording {
        self.recording
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Body, Joint, ModelBuilder, Parent};

    fn one_body() -> Model {
        let mut b = ModelBuilder::new();
        b.add_body(
            Body::sphere("s", 1.0, 0.1).unwrap(),
            Parent::Ground,
            Joint::free("f"),
        )
        .unwrap();
        b.build().unwrap()
    }

    #[test]
    fn times_must_increase() {
        let model = one_body();
        let mut r = Recorder::new(&model);
        let q = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        r.record(1.0, &q, &[0.0; 6]).unwrap();
        for t in [1.0, 0.5, f64::NAN] {
            assert!(matches!(
                r.record(t, &q, &[0.0; 6]),
                Err(VisualError::NonIncreasingTime { index: 1, .. })
            ));
        }
        assert!(matches!(
            r.record(2.0, &q[..3], &[0.0; 6]),
            Err(VisualError::Model(crate::Error::Eval(
                crate::EvalError::StateLength { .. }
            )))
        ));
        // Failed calls leave nothing behind.
        assert_eq!(r.num_frames(), 1);
        assert_eq!(r.finish().frame(0).map(<[_]>::len), Some(1));
    }

    #[test]
    fn quaternion_signs_stay_continuous() {
        let model = one_body();
        let mut r = Recorder::new(&model);
        // A full turn about z in 64 steps: the state quaternion passes
        // through w = 0, where the matrix-to-quaternion conversion would flip.
        for i in 0..=64 {
            let a = std::f64::consts::TAU * i as f64 / 64.0;
            let q = [0.0, 0.0, 0.0, (a / 2.0).cos(), 0.0, 0.0, (a / 2.0).sin()];
            r.record(i as f64, &q, &[0.0; 6]).unwrap();
        }
        let rec = r.finish();
        for i in 1..rec.num_frames() {
            let a = rec.frame(i - 1).unwrap()[0].rotation.coords;
            let b = rec.frame(i).unwrap()[0].rotation.coords;
            // Neighbours are 1/64 turn apart: cos(π/64) ≈ 0.9988.
            assert!(a.dot(&b) > 0.998, "frame {i}");
        }
    }

    #[test]
    fn bracket_clamps_and_interpolates() {
        let model = one_body();
        let mut r = Recorder::new(&model);
        let q = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        for t in [0.0, 1.0, 3.0] {
            r.record(t, &q, &[0.0; 6]).unwrap();
        }
        let times = r.finish().times().to_vec();
        assert_eq!(bracket(&times, -1.0), Some((0, 0, 0.0)));
        assert_eq!(bracket(&times, 2.0), Some((1, 2, 0.5)));
        assert_eq!(bracket(&times, 1.0), Some((1, 2, 0.0)));
        assert_eq!(bracket(&times, 9.0), Some((2, 2, 0.0)));
        assert_eq!(bracket(&[], 1.0), None);
    }
}
