//! A scene: a visual model and a recording seen from a view, checked once.

use nalgebra::{Isometry3, Translation3, Vector3};

use super::contacts::{ContactMark, ContactStyle};
use super::model::{Color, Visual, VisualModel};
use super::recording::{Recording, blend, bracket};
use super::{VisualError, try_vec};
use crate::BodyId;

/// Which point of the scene stays at the centre of the view.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ViewCenter {
    /// A fixed point, m, E components.
    Fixed(Vector3<f64>),
    /// The system centre of mass of the first frame, fixed (the default:
    /// a fixed base stays still on the screen).
    #[default]
    InitialCenterOfMass,
    /// The system centre of mass, followed frame by frame (for a
    /// free-floating system drifting away).
    CenterOfMass,
    /// The frame origin of this body, followed frame by frame.
    Body(BodyId),
}

/// The path of a body point, drawn up to the current time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trail {
    /// The body.
    pub body: BodyId,
    /// The point, body-frame components, m.
    pub point: Vector3<f64>,
    /// Colour of the path.
    pub color: Color,
}

/// A perspective camera looking at the view centre, E's z axis up.
///
/// The eye sits at `distance · (cos e cos a, cos e sin a, sin e)` from the
/// view centre (`a` azimuth, `e` elevation). With the screen basis
/// `f` (eye to centre), `r = f × z / |f × z|`, `u = r × f`, a point at
/// `rel = p − eye` lands at pixel
/// `x = W/2 + F (rel·r)/(rel·f)`, `y = H/2 − F (rel·u)/(rel·f)` with
/// `F = (H/2) / tan(fov_y/2)` (y grows downwards). The HTML viewer and
/// the GIF renderer use this same projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Azimuth of the eye about E's z axis from E's x axis, rad.
    pub azimuth: f64,
    /// Elevation of the eye above E's xy plane, rad, |e| < π/2.
    pub elevation: f64,
    /// Distance from the eye to the view centre, m.
    pub distance: f64,
    /// Vertical field of view, rad, in (0, π).
    pub fov_y: f64,
}

/// Points closer to the eye than this fraction of the camera distance are
/// not drawn (they would project to infinity).
const NEAR: f64 = 1e-3;

impl Camera {
    /// The eye and the screen basis `(eye, r, u, f)` in view coordinates.
    pub(crate) fn basis(&self) -> [Vector3<f64>; 4] {
        let (se, ce) = self.elevation.sin_cos();
        let (sa, ca) = self.azimuth.sin_cos();
        let back = Vector3::new(ce * ca, ce * sa, se);
        let f = -back;
        let r = f.cross(&Vector3::z()).normalize();
        let u = r.cross(&f);
        [back * self.distance, r, u, f]
    }

    /// The pixel `(x, y)` and depth (m along the view direction) of the
    /// point `p` (view coordinates: relative to the view centre, E
    /// components) on a `width` x `height` image; `None` behind or too near
    /// the eye.
    pub fn project(&self, p: &Vector3<f64>, width: f64, height: f64) -> Option<(f64, f64, f64)> {
        let [eye, r, u, f] = self.basis();
        let rel = p - eye;
        let depth = rel.dot(&f);
        if depth.is_nan() || depth <= NEAR * self.distance {
            return None;
        }
        let focal = 0.5 * height / (0.5 * self.fov_y).tan();
        Some((
            0.5 * width + focal * rel.dot(&r) / depth,
            0.5 * height - focal * rel.dot(&u) / depth,
            depth,
        ))
    }

    fn check(&self) -> Result<(), VisualError> {
        let bad = |name, value, reason| {
            Err(VisualError::InvalidParameter {
                context: "camera".into(),
                name,
                value,
                reason,
            })
        };
        if !self.azimuth.is_finite() {
            return bad("azimuth", self.azimuth, "must be finite");
        }
        if self.elevation.is_nan() || self.elevation.abs() >= 0.5 * std::f64::consts::PI {
            return bad("elevation", self.elevation, "must lie in (-π/2, π/2)");
        }
        if !(self.distance.is_finite() && self.distance > 0.0) {
            return bad("distance", self.distance, "must be finite and positive");
        }
        if !(self.fov_y > 0.0 && self.fov_y < std::f64::consts::PI) {
            return bad("fov_y", self.fov_y, "must lie in (0, π)");
        }
        Ok(())
    }
}

/// How a scene is seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// The point kept at the centre. Default [`ViewCenter::InitialCenterOfMass`].
    pub center: ViewCenter,
    /// The camera; `None` (default) frames the whole motion: azimuth 45°,
    /// elevation 25°, field of view 40°, distance 1.1 R / sin 20° for a scene
    /// of radius R ([`Scene::radius`]).
    pub camera: Option<Camera>,
    /// A body point whose path is drawn. Default none.
    pub trail: Option<Trail>,
    /// Draw E's axes (x red, y green, z blue) at the view centre, of length
    /// 0.3 R. Default true.
    pub inertial_axes: bool,
    /// Background colour. Default light grey.
    pub background: Color,
    /// How the recording's contacts are drawn ([`ContactStyle`]: points
    /// and force arrows, shown by default).
    pub contacts: ContactStyle,
}

impl Default for View {
    fn default() -> Self {
        View {
            center: ViewCenter::InitialCenterOfMass,
            camera: None,
            trail: None,
            inertial_axes: true,
            background: Color::rgb(0xf4, 0xf5, 0xf7),
            contacts: ContactStyle::default(),
        }
    }
}

/// A visual model and a recording of the same model, seen from a [`View`]:
/// the input of [`write_html`](super::write_html) and the GIF writer.
///
/// Poses are stored relative to the view centre of their frame, so that a
/// spacecraft thousands of kilometres from E's origin is drawn from
/// differences of nearby numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub(crate) names: Vec<String>,
    pub(crate) visuals: Vec<Vec<Visual>>,
    pub(crate) times: Vec<f64>,
    /// Frame-major, relative to the view centre.
    pub(crate) poses: Vec<Isometry3<f64>>,
    pub(crate) trail: Option<(Vec<Vector3<f64>>, Color)>,
    pub(crate) camera: Camera,
    pub(crate) radius: f64,
    pub(crate) axes_length: f64,
    pub(crate) background: Color,
    /// Frame `i`'s contacts start at `contact_start[i]`; points relative
    /// to the frame's view centre.
    pub(crate) contact_start: Vec<usize>,
    pub(crate) contacts: Vec<ContactMark>,
    pub(crate) contact_style: ContactStyle,
    /// Arrow length per unit force, m/N (resolved from the style).
    pub(crate) force_scale: f64,
}

impl Scene {
    /// Checks that `visuals` and `recording` describe the same bodies (count
    /// and names), that the recording has a frame, and that the view's
    /// bodies and camera are valid.
    pub fn new(
        visuals: &VisualModel,
        recording: &Recording,
        view: &View,
    ) -> Result<Scene, VisualError> {
        let nb = recording.num_bodies();
        if visuals.names() != recording.body_names() {
            return Err(VisualError::BodyMismatch {
                visual_bodies: visuals.num_bodies(),
                recorded_bodies: nb,
            });
        }
        let n = recording.num_frames();
        if n == 0 {
            return Err(VisualError::EmptyRecording);
        }
        let check_body = |id: BodyId| {
            if id.index() < nb {
                Ok(id)
            } else {
                Err(VisualError::UnknownBody {
                    index: id.index(),
                    bodies: nb,
                })
            }
        };
        if let ViewCenter::Body(id) = view.center {
            check_body(id)?;
        }
        if let Some(trail) = &view.trail {
            check_body(trail.body)?;
            if !trail.point.iter().all(|v| v.is_finite()) {
                return Err(VisualError::InvalidParameter {
                    context: "trail".into(),
                    name: "point",
                    value: f64::NAN,
                    reason: "must be finite",
                });
            }
        }
        if let ViewCenter::Fixed(p) = view.center
            && !p.iter().all(|v| v.is_finite())
        {
            return Err(VisualError::InvalidParameter {
                context: "view centre".into(),
                name: "point",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        if let Some(camera) = &view.camera {
            camera.check()?;
        }
        view.contacts.check()?;

        let mut poses = try_vec("scene poses", n.saturating_mul(nb))?;
        let mut trail = match view.trail {
            Some(_) => Some(try_vec("trail points", n)?),
            None => None,
        };
        let mut contact_start = try_vec("scene contact ranges", n)?;
        let mut contacts = try_vec(
            "scene contacts",
            (0..n)
                .map(|i| recording.contacts(i).map_or(0, <[_]>::len))
                .sum(),
        )?;
        let mut max_force: f64 = 0.0;
        let mut radius: f64 = 0.0;
        for i in 0..n {
            let frame = recording.frame(i).unwrap_or(&[]);
            let com = |j: usize| recording.center_of_mass(j).copied().unwrap_or_default();
            let c = match view.center {
                ViewCenter::Fixed(p) => p,
                ViewCenter::InitialCenterOfMass => com(0),
                ViewCenter::CenterOfMass => com(i),
                ViewCenter::Body(id) => frame[id.index()].translation.vector,
            };
            for (k, pose) in frame.iter().enumerate() {
                let rel = Isometry3::from_parts(
                    Translation3::from(pose.translation.vector - c),
                    pose.rotation,
                );
                for v in &visuals.all()[k] {
                    let centre = rel * nalgebra::Point3::from(v.placement.translation.vector);
                    radius = radius.max(centre.coords.norm() + v.geometry.bounding_radius());
                }
                poses.push(rel);
            }
            if let (Some(points), Some(t)) = (trail.as_mut(), view.trail.as_ref()) {
                let p = frame[t.body.index()] * nalgebra::Point3::from(t.point);
                let rel = p.coords - c;
                radius = radius.max(rel.norm());
                points.push(rel);
            }
            contact_start.push(contacts.len());
            for m in recording.contacts(i).unwrap_or(&[]) {
                let point = m.point - c;
                radius = radius.max(point.norm());
                max_force = max_force.max(m.force.norm());
                contacts.push(ContactMark { point, ..*m });
            }
        }
        if !(radius > 0.0 && radius.is_finite()) {
            radius = 1.0;
        }
        let camera = view.camera.unwrap_or(Camera {
            azimuth: 45f64.to_radians(),
            elevation: 25f64.to_radians(),
            distance: 1.1 * radius / 20f64.to_radians().sin(),
            fov_y: 40f64.to_radians(),
        });
        Ok(Scene {
            names: recording.body_names().to_vec(),
            visuals: visuals.all().to_vec(),
            times: recording.times().to_vec(),
            poses,
            trail: trail.zip(view.trail.map(|t| t.color)),
            camera,
            radius,
            axes_length: if view.inertial_axes {
                0.3 * radius
            } else {
                0.0
            },
            background: view.background,
            contact_start,
            contacts,
            contact_style: view.contacts,
            force_scale: view.contacts.resolve(radius, max_force),
        })
    }

    /// The camera (the view's, or the default framing the motion).
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// Replaces the camera (checked as in [`Scene::new`]).
    pub fn set_camera(&mut self, camera: Camera) -> Result<(), VisualError> {
        camera.check()?;
        self.camera = camera;
        Ok(())
    }

    /// Radius of the smallest sphere about the view centre holding every
    /// visual and trail point over the whole recording, m (1 m if empty).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The recorded times, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Number of bodies.
    pub fn num_bodies(&self) -> usize {
        self.names.len()
    }

    /// The pose of `body` relative to the view centre at time `t` (clamped to
    /// the recorded span), interpolated between the neighbouring frames as
    /// the viewer draws it: positions linearly, quaternions by normalized
    /// linear blending.
    pub fn pose_at(&self, t: f64, body: BodyId) -> Result<Isometry3<f64>, VisualError> {
        let nb = self.names.len();
        let k = body.index();
        if k >= nb {
            return Err(VisualError::UnknownBody {
                index: k,
                bodies: nb,
            });
        }
        let (i, j, s) = self.bracket(t);
        Ok(blend(&self.poses[i * nb + k], &self.poses[j * nb + k], s))
    }

    /// The contacts drawn at time `t`: those of the recorded frame nearest
    /// `t` (the later one at a tie), points relative to that frame's view
    /// centre.
    pub fn contacts_at(&self, t: f64) -> &[ContactMark] {
        let (i, j, s) = self.bracket(t);
        self.frame_contacts(if s < 0.5 { i } else { j })
    }

    /// The contacts of frame `frame` (points relative to its view centre).
    pub(crate) fn frame_contacts(&self, frame: usize) -> &[ContactMark] {
        let start = self.contact_start.get(frame).copied().unwrap_or(0);
        let end = self
            .contact_start
            .get(frame + 1)
            .copied()
            .unwrap_or(self.contacts.len());
        self.contacts.get(start..end).unwrap_or(&[])
    }

    /// The length of the force arrows per unit force, m/N: the style's
    /// [`force_scale`](ContactStyle::force_scale), or by its default rule
    /// (0 if the recording has no force).
    pub fn force_scale(&self) -> f64 {
        self.force_scale
    }

    /// The frames around `t` and the weight of the later one.
    pub(crate) fn bracket(&self, t: f64) -> (usize, usize, f64) {
        // A scene has at least one frame.
        bracket(&self.times, t).unwrap_or((0, 0, 0.0))
    }
}
