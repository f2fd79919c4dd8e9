//! The one-step method interface and its work counters.

use super::{OdeError, OdeSystem, interpolant::Interpolant};

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected step attempts (error estimate too large, or a non-finite
    /// stage).
    pub rejected_steps: usize,
    /// Evaluations of the right-hand side f(t, y), including those of the
    /// initial-step heuristic, of dense-output stages and of recomputations
    /// after a state change.
    pub rhs_evaluations: usize,
    /// Jacobian evaluations ∂f/∂y (implicit steppers; 0 for the explicit
    /// ones). The n evaluations of f inside a finite-difference Jacobian
    /// ([`OdeSystem::jacobian`]'s default) are made by the system itself and
    /// are not included in `rhs_evaluations`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub jacobian_evaluations: usize,
    /// LU decompositions of iteration matrices (implicit steppers; a
    /// [`Radau5`](super::Radau5) step with a new matrix counts two, the real
    /// and the complex one).
    #[cfg_attr(feature = "serde", serde(default))]
    pub lu_decompositions: usize,
}

/// A one-step method, pluggable into [`Integrator`](super::Integrator).
///
/// The driver owns the time `t` and the state `y`; the stepper owns its stage
/// buffers (sized once, at construction) and whatever it caches between
/// steps (the FSAL derivative, the dense-output coefficients). Only
/// [`step`](Self::step) is required.
///
/// The trait is object safe: a `Box<dyn Stepper>` chosen at run time works
/// with the driver like a concrete stepper. The system comes in as
/// `&mut dyn OdeSystem` (one indirect call per evaluation, nothing next to a
/// multibody evaluation).
///
/// Contract, as the driver calls it: [`set_dense_output`](Self::set_dense_output)
/// and [`init`](Self::init) once, then [`step`](Self::step) repeatedly, each
/// time with the `t` it returned last and the `y` it left; if the state is
/// changed between two steps in a way that changes f (the post-step hook
/// returned [`PostStep::Modified`](super::PostStep::Modified)),
/// [`state_modified`](Self::state_modified) is called first. After
/// [`PostStep::Projected`](super::PostStep::Projected) the state changed but
/// f(t, y) did not, and `step` is called without it: a cached derivative
/// stays in use.
pub trait Stepper {
    /// Prepares an integration from `(t0, y0)` towards `t_end` (either side of
    /// `t0`): checks the state length, evaluates and caches f(t0, y0) if the
    /// method uses it, picks the first step size. The default does nothing.
    fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        let _ = (sys, t0, y0, t_end);
        Ok(())
    }

    /// Advances `y` from `t` by one accepted step towards `t_end`, and returns
    /// the new time, which must lie in `(t, t_end]` (or `[t_end, t)` backwards).
    /// Rejected attempts are counted in `stats.rejected_steps`; the driver
    /// counts accepted steps and right-hand side evaluations itself.
    fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<f64, OdeError>;

    /// Writes the dense-output (continuous extension) value at time `t` of the
    /// last accepted step into `out`. `t` is meant to lie within that step.
    /// The default reports [`OdeError::DenseOutputUnavailable`].
    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        let _ = (t, out);
        Err(OdeError::DenseOutputUnavailable)
    }

    /// The continuous extension of the last accepted step in a form that can
    /// be stored (for [`Integrator::keep_dense_output`](super::Integrator::keep_dense_output)),
    /// or `None` before the first step or if the stepper cannot give one
    /// (the default).
    fn interpolant(&self) -> Option<Interpolant<'_>> {
        None
    }

    /// Tells the stepper whether dense output will be asked of it. A method
    /// whose continuous extension costs extra evaluations
    /// ([`Dop853`](super::Dop853)) skips them when it is not needed. The
    /// driver calls it before [`init`](Self::init); the default ignores it.
    fn set_dense_output(&mut self, needed: bool) {
        let _ = needed;
    }

    /// Asks the stepper to form costly dense-output data only when
    /// [`prepare_dense_output`](Self::prepare_dense_output) is called, and
    /// returns whether it will. After `true`, [`dense_output`](Self::dense_output)
    /// and [`interpolant`](Self::interpolant) refuse a step that was not
    /// prepared (they never answer with another step's polynomial); the
    /// deferral stays in force for the stepper's later steps, also outside
    /// the driver. The [`Integrator`](super::Integrator) calls it after
    /// [`set_dense_output`](Self::set_dense_output)`(true)`; the default
    /// declines (`false`), right for a method whose dense output is free.
    fn defer_dense_output(&mut self) -> bool {
        false
    }

    /// Forms the dense output of the last accepted step if it was deferred
    /// ([`Dop853`](super::Dop853)'s three extra stages), before any change
    /// of the state by a post-step hook. The default does nothing.
    fn prepare_dense_output(&mut self, sys: &mut dyn OdeSystem) -> Result<(), OdeError> {
        let _ = sys;
        Ok(())
    }

    /// Tells the stepper that the state at `t` was changed to `y` after the
    /// last step, so that anything it cached from the old state (such as an
    /// FSAL derivative) must be recomputed. The default does nothing, which
    /// is right for a stepper that caches nothing.
    fn state_modified(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        let _ = (sys, t, y);
        Ok(())
    }
}

impl<M: Stepper + ?Sized> Stepper for Box<M> {
    fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        (**self).init(sys, t0, y0, t_end)
    }
    fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<f64, OdeError> {
        (**self).step(sys, t, y, t_end, stats)
    }
    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        (**self).dense_output(t, out)
    }
    fn interpolant(&self) -> Option<Interpolant<'_>> {
        (**self).interpolant()
    }
    fn set_dense_output(&mut self, needed: bool) {
        (**self).set_dense_output(needed)
    }
    fn defer_dense_output(&mut self) -> bool {
        (**self).defer_dense_output()
    }
    fn prepare_dense_output(&mut self, sys: &mut dyn OdeSystem) -> Result<(), OdeError> {
        (**self).prepare_dense_output(sys)
    }
    fn state_modified(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        (**self).state_modified(sys, t, y)
    }
}

/// The accessors the steppers share, spelled once: `stepper_accessors!(Ty
/// { item => field.path, ... })` gives `Ty` the inherent methods named,
/// each with one documentation. Items: `dim`, `rtol`,
/// `next_step_size(signed)`, `next_step_size(unsigned)` (each reading the
/// field path given), and `last_step` (reading the stepper's `t_old` and
/// `h_last`). Attributes before an item (extra `///` lines) are added to
/// its documentation.
macro_rules! stepper_accessors {
    ($ty:ident { $( $(#[$attr:meta])* $item:ident $(($kind:ident))? $(=> $($field:ident).+)? ),* $(,)? }) => {
        impl $ty {
            $( $crate::stepper::stepper_accessors!(@item [$(#[$attr])*] $item $(($kind))? $([$($field).+])?); )*
        }
    };
    (@item [$(#[$attr:meta])*] dim [$($field:ident).+]) => {
        /// State dimension the stepper was created for.
        $(#[$attr])*
        pub fn dim(&self) -> usize {
            self.$($field).+
        }
    };
    (@item [$(#[$attr:meta])*] rtol [$($field:ident).+]) => {
        /// The relative tolerance in force (the one given, or 100·eps if it
        /// was smaller).
        $(#[$attr])*
        pub fn rtol(&self) -> f64 {
            self.$($field).+
        }
    };
    (@item [$(#[$attr:meta])*] next_step_size(signed) [$($field:ident).+]) => {
        /// Signed size of the next step attempt (0 before
        /// [`Stepper::init`](crate::Stepper::init)).
        $(#[$attr])*
        pub fn next_step_size(&self) -> f64 {
            self.$($field).+
        }
    };
    (@item [$(#[$attr:meta])*] next_step_size(unsigned) [$($field:ident).+]) => {
        /// Unsigned size of the next step attempt (0 before
        /// [`Stepper::init`](crate::Stepper::init)).
        $(#[$attr])*
        pub fn next_step_size(&self) -> f64 {
            self.$($field).+
        }
    };
    (@item [$(#[$attr:meta])*] last_step) => {
        /// Start time and signed size of the last accepted step (size 0
        /// before the first one).
        $(#[$attr])*
        pub fn last_step(&self) -> (f64, f64) {
            (self.t_old, self.h_last)
        }
    };
}
pub(crate) use stepper_accessors;
