//! The event-driven run with rigid impacts: integrate, locate the touchdown
//! of a contact or the arrival at a joint limit as a terminal event of the
//! ODE layer, apply the velocity jump of the generalized impulse equations
//! ([`impulse`](super::impulse)), continue.
//!
//! Each unilateral contact's gap `g = n · p_C − d` and each impact limit's
//! `x − lower`, `upper − x` is an [`Event`] falling
//! through zero, located on the stepper's dense output by Brent's method to
//! [`ImpactOptions::event_time_tolerance`] (default: round-off). At the
//! root, every site whose gap is within [`ImpactOptions::gap_tolerance`]
//! joins the impact (simultaneous contacts), the jump is applied to `u`
//! (the coordinates do not jump), and the integration restarts there. A
//! site whose gap is at or below zero when a flight starts (the one just
//! impacted, located a round-off below zero; or a run started in contact)
//! is watched from that gap: its next event is where the gap falls below
//! its starting value, so that a flight shorter than one step is not lost.
//!
//! # Chattering and Zeno behaviour
//! A bouncing body with `e < 1` makes infinitely many impacts in finite
//! time. The documented rule: when the site that triggered an impact leaves
//! it with a normal speed below [`ImpactOptions::rest_speed`] (or arrived
//! with one), the run stops there with [`ImpactTermination::Resting`]:
//! resting contact needs a contact force (a compliant contact element, or a
//! constraint), not impacts. A run also stops with
//! [`ImpactTermination::MaxImpacts`] after [`ImpactOptions::max_impacts`]
//! impacts. Neither is silent: the termination says which and where.
//!
//! # Integrator settings
//! Any stepper with dense output (`Dopri5`, `Dop853`, `Ode45`, `Radau5`).
//! The event root is as accurate as the dense output: `Dopri5`'s is of
//! order 4, so the impact state carries an error of about the local
//! tolerance; tight tolerances (`rtol` 1e-10) give event times to about
//! 1e-9 s on a bouncing ball. Limit `h_max` below the shortest flight time
//! if two roots of one gap could fall in one step (they would cancel out).

use super::impulse::{ImpactReport, Site, UnilateralContact, apply_sites};
use super::limits::{JointLimit, LimitEnforcement};
use crate::MultibodySystem;
use crate::error::Error;
use crate::error::impact::ImpactError;
use crate::model::Model;
use crate::ode::{Direction, Event, Integrator, PostStep, Stats, Stepper, Termination};
use crate::workspace::Workspace;

/// Options of [`simulate_with_impacts`] (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImpactOptions {
    /// Normal speed (m/s at a contact, rad/s or m/s at a joint limit) below
    /// which the triggering site is at rest and the run stops. Default 1e-3.
    pub rest_speed: f64,
    /// Largest number of impacts of one run. Default 10 000.
    pub max_impacts: usize,
    /// Gap (m, or rad / m at a limit) within which a site joins an impact
    /// triggered by another. Default 1e-8.
    pub gap_tolerance: f64,
    /// Absolute tolerance of the event times, s (0: round-off). Default 0.
    pub event_time_tolerance: f64,
    /// Largest number of accepted steps between two impacts. Default 100 000.
    pub max_steps: usize,
}

impl Default for ImpactOptions {
    fn default() -> Self {
        ImpactOptions {
            rest_speed: 1e-3,
            max_impacts: 10_000,
            gap_tolerance: 1e-8,
            event_time_tolerance: 0.0,
            max_steps: 100_000,
        }
    }
}

impl ImpactOptions {
    fn check(&self) -> Result<(), ImpactError> {
        let bad = |name, value| ImpactError::InvalidParameter {
            context: "impact options".to_owned(),
            name,
            value,
            reason: "must be finite and non-negative",
        };
        for (name, value) in [
            ("rest_speed", self.rest_speed),
            ("gap_tolerance", self.gap_tolerance),
            ("event_time_tolerance", self.event_time_tolerance),
        ] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(bad(name, value));
            }
        }
        Ok(())
    }
}

/// A site of the run: a contact or a joint limit's bound, by index in the
/// slices given to [`simulate_with_impacts`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SiteRef {
    /// `contacts[i]`.
    Contact(usize),
    /// `limits[i]`'s lower bound.
    LowerLimit(usize),
    /// `limits[i]`'s upper bound.
    UpperLimit(usize),
}

/// One impact of a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImpactRecord {
    /// Time of the impact (the event root), s.
    pub t: f64,
    /// The site whose event triggered it.
    pub trigger: SiteRef,
    /// The sites of the impact (the trigger first), in the order of
    /// `report.sites`.
    pub sites: Vec<SiteRef>,
    /// Impulses, velocities and energies.
    pub report: ImpactReport,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ImpactTermination {
    /// `t_end` was reached.
    Completed,
    /// The triggering site came out of an impact (or arrived) slower than
    /// [`ImpactOptions::rest_speed`]: resting contact, which impacts do not
    /// model. The state is the one after the impact.
    Resting {
        /// Time, s.
        t: f64,
        /// The site at rest.
        site: SiteRef,
    },
    /// [`ImpactOptions::max_impacts`] impacts were made.
    MaxImpacts {
        /// Time of the last impact, s.
        t: f64,
    },
}

/// The result of [`simulate_with_impacts`]: the states at the accepted
/// steps of every flight phase (at an impact, two rows with the same time:
/// before and after the jump), the impacts and the termination.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImpactRun {
    /// State dimension `nq + nu`.
    pub dim: usize,
    /// Output times, s.
    pub t: Vec<f64>,
    /// Output states `y = (q, u)`, row after row.
    pub y: Vec<f64>,
    /// Time where the run ended.
    pub t_final: f64,
    /// State where it ended.
    pub y_final: Vec<f64>,
    /// The impacts, in time order.
    pub impacts: Vec<ImpactRecord>,
    /// Why it ended.
    pub termination: ImpactTermination,
    /// Work counters summed over the flight phases.
    pub stats: Stats,
}

/// Integrates `model` from `(t0, y0)` (`y = (q, u)`) to `t_end` with
/// `stepper`, with rigid impacts at the `contacts` and at the impact
/// limits `limits` (see the [module docs](self)). Quaternions are
/// renormalized after each step.
///
/// Errors: [`ImpactError::SpringLimitInRun`] for a spring-damper limit (it
/// belongs in the model: [`install_joint_limits`](super::install_joint_limits)),
/// [`ImpactError::NotOneDof`], [`ImpactError::PrescribedJoint`],
/// [`ImpactError::InvalidParameter`] for bad options, the errors of the
/// impacts ([`apply_impact`](super::apply_impact)) and of the integration.
/// An evaluation error inside an event function (a gap that cannot be
/// evaluated) surfaces as the ODE layer's non-finite event error.
#[allow(clippy::too_many_arguments)]
pub fn simulate_with_impacts<M: Stepper + ?Sized>(
    model: &Model,
    contacts: &[UnilateralContact],
    limits: &[JointLimit],
    stepper: &mut M,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    options: &ImpactOptions,
) -> Result<ImpactRun, Error> {
    options.check()?;
    let nq = model.nq();
    let dim = nq + model.nu();
    crate::model::check_len("y0", dim, y0.len())?;
    // The event sites, in the order of their events.
    let mut sites: Vec<SiteRef> = (0..contacts.len()).map(SiteRef::Contact).collect();
    let mut limit_index = Vec::with_capacity(limits.len());
    for (i, limit) in limits.iter().enumerate() {
        if let LimitEnforcement::SpringDamper { .. } = limit.enforcement() {
            return Err(ImpactError::SpringLimitInRun {
                joint: limit.name().to_owned(),
            }
            .into());
        }
        limit_index.push(limit.indices(model)?);
        if limit.lower().is_finite() {
            sites.push(SiteRef::LowerLimit(i));
        }
        if limit.upper().is_finite() {
            sites.push(SiteRef::UpperLimit(i));
        }
    }
    let gap = |ws: &mut Workspace, site: SiteRef, t: f64, y: &[f64]| -> Result<f64, Error> {
        Ok(match site {
            SiteRef::Contact(i) => {
                let kin = model.kinematics(ws, t, &y[..nq], &y[nq..])?;
                contacts[i].gap(&kin)?
            }
            SiteRef::LowerLimit(i) => y[limit_index[i].0] - limits[i].lower(),
            SiteRef::UpperLimit(i) => limits[i].upper() - y[limit_index[i].0],
        })
    };
    let mut workspaces: Vec<Workspace> = sites.iter().map(|_| Workspace::new(model)).collect();
    let mut ws = Workspace::new(model);
    let mut run = ImpactRun {
        dim,
        t: Vec::new(),
        y: Vec::new(),
        t_final: t0,
        y_final: y0.to_vec(),
        impacts: Vec::new(),
        termination: ImpactTermination::Completed,
        stats: Stats::default(),
    };
    let mut t = t0;
    let mut y = y0.to_vec();
    loop {
        let mut sys = MultibodySystem::new(model);
        let mut integrator =
            Integrator::new()
                .max_steps(options.max_steps)
                .post_step(|_t, y: &mut [f64]| {
                    model.normalize_quaternions(&mut y[..nq])?;
                    Ok(PostStep::Projected)
                });
        for (&site, ws) in sites.iter().zip(workspaces.iter_mut()) {
            // A site at or below zero gap at the start of a flight (just
            // impacted, the root located a round-off below zero) is watched
            // from where it is: otherwise a flight shorter than the first
            // step would start and end below zero and be missed.
            let start = gap(ws, site, t, &y)?;
            let g = move |t: f64, y: &[f64]| match gap(ws, site, t, y) {
                Ok(g) if start <= 0.0 => (g - start) + f64::MIN_POSITIVE,
                Ok(g) => g,
                Err(_) => f64::NAN,
            };
            integrator = integrator.event(
                Event::new(g)
                    .terminal()
                    .direction(Direction::Falling)
                    .time_tolerance(options.event_time_tolerance),
            );
        }
        let sol = integrator.run(&mut sys, stepper, t, &y, t_end)?;
        drop(integrator);
        run.stats.accepted_steps += sol.stats.accepted_steps;
        run.stats.rejected_steps += sol.stats.rejected_steps;
        run.stats.rhs_evaluations += sol.stats.rhs_evaluations;
        run.stats.jacobian_evaluations += sol.stats.jacobian_evaluations;
        run.stats.lu_decompositions += sol.stats.lu_decompositions;
        run.t.extend_from_slice(&sol.t);
        run.y.extend_from_slice(&sol.y);
        t = sol.t_final;
        y.copy_from_slice(&sol.y_final);
        let Termination::Event { index, .. } = sol.termination else {
            break;
        };
        // The impact set: the trigger, then every other site at zero gap.
        let trigger = sites[index];
        let mut set = vec![trigger];
        for (k, &site) in sites.iter().enumerate() {
            if k != index && gap(&mut ws, site, t, &y)? <= options.gap_tolerance {
                set.push(site);
            }
        }
        let impact_sites: Vec<Site> = set
            .iter()
            .map(|&s| match s {
                SiteRef::Contact(i) => Site::Point(contacts[i].clone()),
                SiteRef::LowerLimit(i) => limits[i].site(limit_index[i].1, false),
                SiteRef::UpperLimit(i) => limits[i].site(limit_index[i].1, true),
            })
            .collect();
        let (q, u) = y.split_at_mut(nq);
        let report = apply_sites(model, &mut ws, t, q, u, &impact_sites)?;
        let before = report.sites[0].normal_velocity_before;
        let after = report.sites[0].normal_velocity_after;
        run.impacts.push(ImpactRecord {
            t,
            trigger,
            sites: set,
            report,
        });
        run.t.push(t);
        run.y.extend_from_slice(&y);
        if -before < options.rest_speed || after < options.rest_speed {
            run.termination = ImpactTermination::Resting { t, site: trigger };
            break;
        }
        if run.impacts.len() >= options.max_impacts {
            run.termination = ImpactTermination::MaxImpacts { t };
            break;
        }
        if t == t_end {
            break;
        }
    }
    run.t_final = t;
    run.y_final = y;
    Ok(run)
}
