//! Seeing a model move: visual shapes, recordings of body poses, an
//! interactive HTML viewer and animated GIFs.
//!
//! The layer is kept apart from the dynamics, as Pinocchio keeps its
//! `GeometryModel` apart from its `Model`: nothing here changes how a model
//! moves, and the dynamics never look at it.
//!
//! * [`VisualModel`]: what each body looks like, a list of [`Visual`]s
//!   (box, cylinder, rod, sphere; placement in the body frame; colour) keyed
//!   by [`BodyId`](crate::BodyId). [`VisualModel::from_model`] derives them
//!   from the [`Shape`](crate::model::body::Shape) the bodies were built with.
//! * [`Recording`]: the pose of every body at output times, with the time
//!   stamps, from a [`Solution`](crate::ode::Solution) or recorded state by
//!   state with a [`Recorder`] (for example in a post-step hook).
//! * [`ContactMark`]: a contact's point, normal and force, recorded per
//!   frame beside the poses ([`Recorder::record_with_contacts`] from a
//!   [`CompliantContact`](crate::contact::CompliantContact),
//!   [`Recording::from_solution_with_contacts`]) and drawn as a point and a
//!   force arrow as the view's [`ContactStyle`] says.
//! * [`Scene`]: a visual model, a recording and a [`View`] (which point the
//!   camera follows, the [`Camera`], an optional [`Trail`] of a body point,
//!   the inertial axes), checked against each other once.
//! * [`write_html`]: one self-contained HTML file (inline JavaScript, the
//!   trajectory as embedded JSON, no network access) with play/pause, a time
//!   slider, playback speed, and a camera the mouse orbits and zooms.
//! * `write_gif` and `write_png` (cargo feature `gif`, on by default): the
//!   same scene, drawn by the same projection, as an animated GIF or a still.
//!
//! Frames: poses are body frames in the inertial frame E (rotation maps body
//! components to E components); the viewer draws them relative to the view
//! centre ([`ViewCenter`]) with E's z axis up on the screen.
//!
//! ```
//! use kane::ode::{Integrator, Output, Rk45, Rk45Options};
//! use kane::visual::{Recording, Scene, View, VisualModel};
//! use kane::{Body, Joint, ModelBuilder, MultibodySystem, Parent};
//! use nalgebra::Vector3;
//!
//! // A box tumbling freely about its intermediate axis.
//! let mut builder = ModelBuilder::new();
//! builder.add_body(
//!     Body::cuboid("brick", 1.0, Vector3::new(0.3, 0.2, 0.1))?,
//!     Parent::Ground,
//!     Joint::free("float"),
//! )?;
//! let model = builder.build()?;
//! let y0 = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.01, 5.0, 0.0];
//! let mut system = MultibodySystem::new(&model);
//! let mut stepper = Rk45::new(y0.len(), Rk45Options::default())?;
//! let solution = Integrator::new()
//!     .output(Output::Interval(0.05))
//!     .run(&mut system, &mut stepper, 0.0, &y0, 2.0)?;
//!
//! let recording = Recording::from_solution(&model, &solution)?;
//! assert_eq!(recording.num_frames(), 41);
//! let scene = Scene::new(&VisualModel::from_model(&model), &recording, &View::default())?;
//! let html = kane::visual::html_string(&scene, &kane::visual::HtmlOptions::default())?;
//! assert!(html.contains("<canvas") && !html.contains("http"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod contacts;
#[cfg(feature = "gif")]
mod draw;
mod html;
mod model;
#[cfg(feature = "gif")]
mod raster;
mod recording;
mod scene;

pub use contacts::{ContactMark, ContactStyle};
pub use html::{HtmlOptions, html_string, write_html};
pub use model::{Color, Geometry, Visual, VisualModel};
#[cfg(feature = "gif")]
pub use raster::{GifInfo, GifOptions, render_rgb, write_gif, write_png};
pub use recording::{Recorder, Recording};
pub use scene::{Camera, Scene, Trail, View, ViewCenter};

use thiserror::Error as ThisError;

/// Errors of the visual layer. The dynamics' own errors arrive wrapped in
/// [`VisualError::Model`].
#[derive(Debug, ThisError)]
#[non_exhaustive]
pub enum VisualError {
    /// The kinematics failed on a recorded state (wrong length, NaN, ...).
    #[error("kinematics of the recorded state: {0}")]
    Model(#[from] crate::Error),
    /// A parameter is out of its domain.
    #[error("{context}: `{name}` = {value} {reason}")]
    InvalidParameter {
        /// Where.
        context: String,
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// A body id issued by another model than the visual model's.
    #[error("body id {index} belongs to another model than the visual model's")]
    ForeignBody {
        /// The index the id carries.
        index: usize,
    },
    /// A body index outside the model.
    #[error("unknown body index {index} (the model has {bodies} bodies)")]
    UnknownBody {
        /// The index given.
        index: usize,
        /// Number of bodies.
        bodies: usize,
    },
    /// The visual model and the recording describe different bodies.
    #[error(
        "the visual model has {visual_bodies} bodies, the recording {recorded_bodies} (or their names differ)"
    )]
    BodyMismatch {
        /// Bodies of the visual model.
        visual_bodies: usize,
        /// Bodies of the recording.
        recorded_bodies: usize,
    },
    /// Recorded times must increase strictly.
    #[error("recorded time {t} at frame {index} does not follow {previous}")]
    NonIncreasingTime {
        /// Frame index.
        index: usize,
        /// Its time, s.
        t: f64,
        /// The time of the frame before, s.
        previous: f64,
    },
    /// A contact mark with a non-finite point, normal or force (it is
    /// refused, not skipped).
    #[error("contact {contact} of frame {frame}: non-finite {field}")]
    NonFiniteContact {
        /// The frame it was to be recorded in.
        frame: usize,
        /// Its index among the frame's contacts.
        contact: usize,
        /// `"point"`, `"normal"` or `"force"`.
        field: &'static str,
    },
    /// A scene needs at least one recorded frame.
    #[error("the recording has no frames")]
    EmptyRecording,
    /// The request needs more memory than is available, or more than the
    /// stated limit.
    #[error("{what}: {len} elements is too many")]
    TooLarge {
        /// What was being allocated.
        what: &'static str,
        /// How many elements.
        len: usize,
    },
    /// Writing the output failed.
    #[error("writing {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The reason.
        message: String,
    },
}

/// A model query or the kinematics of a recorded state failed: wrapped as
/// [`VisualError::Model`].
impl From<crate::EvalError> for VisualError {
    fn from(err: crate::EvalError) -> Self {
        VisualError::Model(err.into())
    }
}

/// A vector with room for `len` elements, or [`VisualError::TooLarge`].
pub(crate) fn try_vec<T>(what: &'static str, len: usize) -> Result<Vec<T>, VisualError> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| VisualError::TooLarge { what, len })?;
    Ok(v)
}
