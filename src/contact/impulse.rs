//! Rigid impacts by Kane's generalized impulse equations (Kane and
//! Levinson, *Dynamics: Theory and Applications*, 1985, ch. 5): the jump
//! of the generalized speeds when unilateral contacts close.
//!
//! # The equations
//! An impulse `P` (N s) applied at a body point `C` during an impact of
//! negligible duration changes the free generalized speeds by `Δu` with
//!
//! ```text
//! M(q, t) Δu = Σ_c Σ_r (v_r^C)ᵀ P_c        (the generalized impulse equations)
//! ```
//!
//! where `v_r^C` are the partial velocities of the contact point (the rows
//! of the contact Jacobian `J_c`, in the contact frame (n, t₁, t₂)). A
//! joint-limit impact is the same with `J = ±e_r` (the generalized impulse
//! acts on the joint's speed alone). The coordinates do not jump.
//! Prescribed joints keep their prescribed rates: they have no speed in `u`,
//! and what they take is a reaction impulse of their drive.
//!
//! In contact coordinates the contact velocities jump by `Δv = W P` with the
//! Delassus matrix `W = J M⁻¹ Jᵀ` (3 x 3 per pair of contacts).
//!
//! # The impact law (restitution and friction)
//! The impulse is `P = (1 + e) P_c`: the inelastic impulse `P_c` scaled by
//! one plus the coefficient of restitution `e` (the Poisson hypothesis
//! applied to the whole impulse). `P_c` solves Moreau's impact law with
//! Coulomb friction at the impulse level (restitution zero), for the
//! contact velocities `v⁻` before the impact:
//!
//! ```text
//! v_c = v⁻ + W P_c,  P_n ≥ 0,  v_c,n ≥ 0,  P_n v_c,n = 0,
//! stick:  v_c,t = 0                  if the impulse this needs has |P_t| ≤ μ P_n,
//! slide:  P_t = −μ P_n v_c,t/|v_c,t|  otherwise (opposing the slip after compression).
//! ```
//!
//! What follows from it, and is tested:
//! - a frictionless contact, or one whose normal is not coupled to its
//!   tangents in `W` (a ball, a particle), bounces by Newton's law
//!   `v⁺_n = −e v⁻_n` exactly;
//! - a sticking contact comes out with `v⁺ = −e v⁻` (normal and tangential);
//!   with `e = 0` it stays at rest, the classical plastic sticking impact;
//! - the kinetic energy never increases for `0 ≤ e ≤ 1`, with any number
//!   of contacts and any friction: with `a = P_cᵀ W P_c`, the law gives
//!   `P_c · v_c ≤ 0`, hence `P_c · v⁻ ≤ −a`, and
//!   `ΔT = (1+e) P_c·v⁻ + ½ (1+e)² a ≤ a (1+e)((1+e)/2 − 1) ≤ 0`
//!   (equality for `e = 1` without friction: energy is conserved);
//! - the angular momentum of the system about a contact point is conserved
//!   when all impulses act at that point (they have no moment about it).
//!
//! With several contacts, the scaled impulse can leave a contact that was
//! separating before (and was brought to rest by the others) approaching
//! again (`v⁺_n = −e v⁻_n < 0`); then a final inelastic impact (`e = 0`,
//! the same law, dissipative by the same bound) is added, so that no
//! contact comes out approaching.
//!
//! Why not Newton's law on the normal combined with Coulomb friction: on a
//! contact whose normal and tangential motions are coupled (a tilted rod, a
//! double pendulum striking a surface) it can *gain* energy (Kane's paradox:
//! T. R. Kane, "A dynamics puzzle", Stanford Mechanics Alumni Club
//! Newsletter, 1984; J. B. Keller, "Impact with friction", J. Appl. Mech.
//! 53, 1986). The rule here is energetically consistent instead; it does
//! not model slip reversal during the impact (Routh's graphical method,
//! Stronge's energetic coefficient): its slip direction is that of the
//! velocity after compression.
//!
//! # Simultaneous contacts
//! One contact is solved exactly (sticking by the pseudo-inverse of `W`,
//! sliding by a search over the slip direction: a bracketing grid of 720
//! cells on the angle, then bisection; of several Coulomb solutions, the
//! most dissipative). Several contacts are solved by block Gauss-Seidel,
//! each block exactly, to a relative fixed-point residual of 1e-12 within
//! 1000 sweeps, or [`ImpactError::NotConverged`]; all contacts of one
//! impact share one coefficient of restitution
//! ([`ImpactError::MixedRestitution`] otherwise). Frictional impacts of
//! strongly coupled contacts can have several Coulomb solutions; the
//! iteration may then alternate between them and is refused as not
//! converged (about 3 % of random 2- and 3-contact impacts on random trees
//! with μ up to 2 in `tests/contact_impulse.rs`; none of the frictionless or
//! single-contact ones).

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::impulse_solve::{Blocks, LocalFailure, inelastic_impulses};
use crate::error::Error;
use crate::error::impact::ImpactError;
use crate::kinematics::Kinematics;
use crate::math::cholesky::{cholesky_in_place, solve_in_place};
use crate::model::{BodyId, EvalError, Model};
use crate::workspace::Workspace;

/// The coefficients of an impact: restitution `e` (dimensionless, in
/// `[0, 1]`: 0 plastic, 1 elastic) and Coulomb friction `μ` (dimensionless,
/// `≥ 0`), validated by [`ImpactLaw::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactLaw {
    restitution: f64,
    friction: f64,
}

impl ImpactLaw {
    /// Restitution `e ∈ [0, 1]` and friction `μ ≥ 0`, both finite; otherwise
    /// [`ImpactError::InvalidParameter`] naming the coefficient.
    pub fn new(restitution: f64, friction: f64) -> Result<ImpactLaw, ImpactError> {
        let context = || "impact law".to_owned();
        if !(0.0..=1.0).contains(&restitution) {
            return Err(ImpactError::InvalidParameter {
                context: context(),
                name: "restitution",
                value: restitution,
                reason: "must be in [0, 1] (above 1 an impact would create energy)",
            });
        }
        if !(friction >= 0.0 && friction.is_finite()) {
            return Err(ImpactError::InvalidParameter {
                context: context(),
                name: "friction",
                value: friction,
                reason: "must be finite and non-negative",
            });
        }
        Ok(ImpactLaw {
            restitution,
            friction,
        })
    }

    /// A frictionless impact with restitution `e` (see [`new`](Self::new)).
    pub fn frictionless(restitution: f64) -> Result<ImpactLaw, ImpactError> {
        ImpactLaw::new(restitution, 0.0)
    }

    /// The coefficient of restitution `e`.
    pub fn restitution(&self) -> f64 {
        self.restitution
    }

    /// The coefficient of friction `μ`.
    pub fn friction(&self) -> f64 {
        self.friction
    }
}

/// A unilateral contact between a body point and a fixed plane of E: the
/// point `C` at `point` (body frame, m) may not go below the plane
/// `n · x = d` (unit normal `n` in E components, pointing to the free side;
/// offset `d`, m). Its gap is `g(q, t) = n · p_C(q, t) − d` (m), its normal
/// velocity `v_n = n · v_C` (m/s).
///
/// This is the interface a geometry layer feeds: a sphere of radius `ρ`
/// centred at `c` on a ground `z = 0` is the contact of point `c − ρ n`
/// (in the body frame) with `n = e_z`, `d = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnilateralContact {
    body: BodyId,
    point: Vector3<f64>,
    normal: Vector3<f64>,
    offset: f64,
    law: ImpactLaw,
}

impl UnilateralContact {
    /// The contact of `body`'s point `point` (body frame, m) with the plane
    /// `normal · x = offset` (the normal is normalized here), under `law`.
    /// Errors: [`ImpactError::InvalidParameter`] for a zero or non-finite
    /// normal, a non-finite point or offset.
    pub fn point_on_plane(
        body: BodyId,
        point: Vector3<f64>,
        normal: Vector3<f64>,
        offset: f64,
        law: ImpactLaw,
    ) -> Result<UnilateralContact, ImpactError> {
        let bad = |name, value, reason| ImpactError::InvalidParameter {
            context: format!("contact on body {}", body.index()),
            name,
            value,
            reason,
        };
        if let Some(&x) = point.iter().find(|x| !x.is_finite()) {
            return Err(bad("point", x, "must be finite"));
        }
        if !offset.is_finite() {
            return Err(bad("offset", offset, "must be finite"));
        }
        let norm = normal.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(bad("normal norm", norm, "must be finite and non-zero"));
        }
        Ok(UnilateralContact {
            body,
            point,
            normal: normal / norm,
            offset,
            law,
        })
    }

    /// The body.
    pub fn body(&self) -> BodyId {
        self.body
    }

    /// The contact point, body frame, m.
    pub fn point(&self) -> &Vector3<f64> {
        &self.point
    }

    /// The unit normal of the plane, E components.
    pub fn normal(&self) -> &Vector3<f64> {
        &self.normal
    }

    /// The impact law.
    pub fn law(&self) -> ImpactLaw {
        self.law
    }

    /// The gap `g = n · p_C − d` at the state of `kin`, m (negative: the
    /// point is below the plane).
    pub fn gap(&self, kin: &Kinematics<'_>) -> Result<f64, EvalError> {
        let k = kin.model().check_body(self.body)?;
        let buf = kin.stage();
        let p = buf.origin + buf.position[k] + buf.rotation[k] * self.point;
        Ok(self.normal.dot(&p) - self.offset)
    }

    /// The normal velocity `v_n = n · v_C` at the state of `kin`, m/s
    /// (negative: approaching).
    pub fn normal_velocity(&self, kin: &Kinematics<'_>) -> Result<f64, EvalError> {
        Ok(self
            .normal
            .dot(&kin.point_velocity(self.body, &self.point)?))
    }

    /// The contact frame: rows n, t₁, t₂ (orthonormal, right-handed).
    fn frame(&self) -> Matrix3<f64> {
        let n = self.normal;
        let helper = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let t1 = n.cross(&helper).normalize();
        let t2 = n.cross(&t1);
        Matrix3::from_rows(&[n.transpose(), t1.transpose(), t2.transpose()])
    }
}

/// A site of an impact: a body point on a plane, or a joint at a limit.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Site {
    /// A [`UnilateralContact`].
    Point(UnilateralContact),
    /// A joint's speed `r` at a limit: the "normal velocity" is
    /// `sign · u_r` (sign +1 at a lower limit, −1 at an upper one).
    Joint {
        r: usize,
        sign: f64,
        restitution: f64,
    },
}

impl Site {
    fn law(&self) -> (f64, f64) {
        match self {
            Site::Point(c) => (c.law.restitution, c.law.friction),
            Site::Joint { restitution, .. } => (*restitution, 0.0),
        }
    }
}

/// How a contact came out of an impact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ContactRegime {
    /// No impulse: the contact was not approaching (or others separated it).
    Inactive,
    /// An impulse with the contact point at rest after compression
    /// (sticking, or frictionless without slip).
    Sticking,
    /// An impulse on the friction cone's boundary, opposing the slip.
    Sliding,
}

/// The impulse at one site of an impact.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SiteImpulse {
    /// Normal impulse `P_n ≥ 0`: N s at a contact point, N m s (revolute) or
    /// N s (prismatic) at a joint limit.
    pub normal_impulse: f64,
    /// Tangential (friction) impulse, N s, E components (zero at a joint
    /// limit).
    pub tangential_impulse: Vector3<f64>,
    /// Normal velocity before the impact (m/s, or rad/s at a revolute limit;
    /// negative: approaching).
    pub normal_velocity_before: f64,
    /// Normal velocity after it.
    pub normal_velocity_after: f64,
    /// Stick, slide or no impulse.
    pub regime: ContactRegime,
}

/// The result of an impact: the impulse per site (in the order given) and
/// the kinetic energy before and after (J).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImpactReport {
    /// One per site, in the order of the impact set.
    pub sites: Vec<SiteImpulse>,
    /// Kinetic energy before the impact, J.
    pub kinetic_energy_before: f64,
    /// Kinetic energy after it, J.
    pub kinetic_energy_after: f64,
    /// Block Gauss-Seidel sweeps taken (1 for a single site).
    pub sweeps: usize,
}

/// Applies the impact of the unilateral contacts `contacts` (closing
/// simultaneously at `(t, q)`) to the speeds `u` in place: `u⁺ = u⁻ + Δu`
/// from the generalized impulse equations and the law of the [module
/// docs](self). Allocates (an impact is not a hot path): O(m nu² + nu³) for
/// m contacts.
///
/// Errors: those of [`Model::kinematics`] and [`Model::mass_matrix`];
/// [`ImpactError::Immovable`], [`ImpactError::NoCoulombSolution`],
/// [`ImpactError::NotConverged`], [`ImpactError::MixedRestitution`]. On an
/// error `u` is unchanged.
///
/// ```
/// use kane::contact::{ImpactLaw, UnilateralContact, apply_impact};
/// use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
/// use nalgebra::Vector3;
/// // A point mass on a prismatic joint along z falls onto z = 0 at 2 m/s.
/// let mut b = ModelBuilder::new();
/// let ball = b.add_body(Body::point_mass("ball", 1.0)?, Parent::Ground,
///     Joint::prismatic("z", Vector3::z()))?;
/// let model = b.build()?;
/// let law = ImpactLaw::frictionless(0.5)?;
/// let contact = UnilateralContact::point_on_plane(ball, Vector3::zeros(), Vector3::z(), 0.0, law)?;
/// let mut ws = Workspace::new(&model);
/// let mut u = [-2.0];
/// let report = apply_impact(&model, &mut ws, 0.0, &[0.0], &mut u, &[contact])?;
/// assert_eq!(u[0], 1.0); // v⁺ = −e v⁻
/// assert_eq!(report.sites[0].normal_impulse, 3.0); // m (1 + e) |v⁻|
/// # Ok::<(), kane::Error>(())
/// ```
pub fn apply_impact(
    model: &Model,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    u: &mut [f64],
    contacts: &[UnilateralContact],
) -> Result<ImpactReport, Error> {
    let sites: Vec<Site> = contacts.iter().cloned().map(Site::Point).collect();
    apply_sites(model, ws, t, q, u, &sites)
}

/// The jump at the sites `sites` (points and joint limits), as
/// [`apply_impact`].
pub(crate) fn apply_sites(
    model: &Model,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    u: &mut [f64],
    sites: &[Site],
) -> Result<ImpactReport, Error> {
    let m = sites.len();
    let nu = model.nu();
    let e = match sites.first() {
        None => 0.0,
        Some(s) => s.law().0,
    };
    if let Some(other) = sites.iter().map(|s| s.law().0).find(|&x| x != e) {
        return Err(ImpactError::MixedRestitution { first: e, other }.into());
    }
    // Contact Jacobian J (3m x nu, row-major, contact frames) and the
    // contact velocities before the impact (with the prescribed remainder).
    let mut jac = vec![0.0; 3 * m * nu];
    let mut v_before = vec![Vector3::zeros(); m];
    let mut frames = vec![Matrix3::identity(); m];
    let kinetic_energy_before = {
        let kin = model.kinematics(ws, t, q, u)?;
        for (i, site) in sites.iter().enumerate() {
            match site {
                Site::Point(c) => {
                    let f = c.frame();
                    v_before[i] = f * kin.point_velocity(c.body, &c.point)?;
                    for r in 0..nu {
                        let vr = f * kin.partial_velocity_of_point(c.body, &c.point, r)?;
                        for row in 0..3 {
                            jac[(3 * i + row) * nu + r] = vr[row];
                        }
                    }
                    frames[i] = f;
                }
                Site::Joint { r, sign, .. } => {
                    model.check_speed(*r)?;
                    jac[3 * i * nu + r] = *sign;
                    v_before[i] = Vector3::new(sign * u[*r], 0.0, 0.0);
                }
            }
        }
        kin.kinetic_energy()
    };
    // X = M⁻¹ Jᵀ (nu x 3m, one column per contact row), W = J X.
    let mass = model.mass_matrix(ws, t, q)?.clone();
    let mut factor = DMatrix::zeros(nu, nu);
    cholesky_in_place(&mass, &mut factor)
        .map_err(|(index, pivot)| EvalError::not_positive_definite(model, index, pivot))?;
    let mut x = vec![0.0; 3 * m * nu];
    // Without speeds X is empty (and chunks of length 0 are refused).
    if nu > 0 {
        for (col, row) in x.chunks_exact_mut(nu).zip(jac.chunks_exact(nu)) {
            col.copy_from_slice(row);
            solve_in_place(&factor, col);
        }
    }
    let n = 3 * m;
    let mut w = vec![0.0; n * n];
    for a in 0..n {
        for b in 0..=a {
            let ja = &jac[a * nu..(a + 1) * nu];
            let xb = &x[b * nu..(b + 1) * nu];
            let value: f64 = ja.iter().zip(xb).map(|(p, q)| p * q).sum();
            w[a * n + b] = value;
            w[b * n + a] = value;
        }
    }
    let mu: Vec<f64> = sites.iter().map(|s| s.law().1).collect();
    let (p_c, sweeps) = solve_blocks(&w, &v_before, &mu)?;
    // The restitution phase can leave a contact approaching that separated
    // before and was pushed to rest by the others; a final inelastic impact
    // (e = 0, dissipative too) stops it.
    let block = |i: usize, j: usize| Matrix3::from_fn(|r, c| w[(3 * i + r) * n + 3 * j + c]);
    let mut impulse: Vec<Vector3<f64>> = p_c.iter().map(|p| p * (1.0 + e)).collect();
    let v_scale = v_before.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let v_after: Vec<Vector3<f64>> = (0..m)
        .map(|i| {
            v_before[i]
                + (0..m)
                    .map(|j| block(i, j) * impulse[j])
                    .sum::<Vector3<f64>>()
        })
        .collect();
    let mut sweeps = sweeps;
    if v_after.iter().any(|v| v.x < -1e-12 * v_scale) {
        let (p2, more) = solve_blocks(&w, &v_after, &mu)?;
        sweeps += more;
        impulse.iter_mut().zip(&p2).for_each(|(p, q)| *p += q);
    }
    // The jump: Δu = X (1 + e) P_c; the contact velocities after compression
    // classify stick and slide.
    let mut du = vec![0.0; nu];
    for (i, p) in impulse.iter().enumerate() {
        for row in 0..3 {
            let pk = p[row];
            if pk != 0.0 {
                let col = &x[(3 * i + row) * nu..(3 * i + row + 1) * nu];
                du.iter_mut().zip(col).for_each(|(d, c)| *d += c * pk);
            }
        }
    }
    let mut u_after = u.to_vec();
    u_after.iter_mut().zip(&du).for_each(|(a, d)| *a += d);
    let kin = model.kinematics(ws, t, q, &u_after)?;
    let kinetic_energy_after = kin.kinetic_energy();
    let mut report_sites = Vec::with_capacity(m);
    for (i, site) in sites.iter().enumerate() {
        let p = impulse[i];
        let normal_velocity_after = match site {
            Site::Point(c) => c.normal_velocity(&kin)?,
            Site::Joint { r, sign, .. } => sign * u_after[*r],
        };
        let mut v_c = v_before[i];
        for (j, pj) in p_c.iter().enumerate() {
            v_c += block(i, j) * pj;
        }
        let slip = v_c.y.hypot(v_c.z);
        let regime = if p.x == 0.0 {
            ContactRegime::Inactive
        } else if slip <= 1e-9 * v_before[i].norm() {
            ContactRegime::Sticking
        } else {
            ContactRegime::Sliding
        };
        report_sites.push(SiteImpulse {
            normal_impulse: p.x,
            tangential_impulse: frames[i].transpose() * Vector3::new(0.0, p.y, p.z),
            normal_velocity_before: v_before[i].x,
            normal_velocity_after,
            regime,
        });
    }
    u.copy_from_slice(&u_after);
    Ok(ImpactReport {
        sites: report_sites,
        kinetic_energy_before,
        kinetic_energy_after,
        sweeps,
    })
}

/// The inelastic impulses of the sites, or the typed error of the failure.
fn solve_blocks(
    w: &[f64],
    v: &[Vector3<f64>],
    mu: &[f64],
) -> Result<(Vec<Vector3<f64>>, usize), ImpactError> {
    match inelastic_impulses(w, v, mu) {
        Blocks::Converged(p, sweeps) => Ok((p, sweeps)),
        Blocks::Local(contact, LocalFailure::Immovable) => Err(ImpactError::Immovable {
            contact,
            normal_velocity: v[contact].x,
        }),
        Blocks::Local(contact, LocalFailure::NoCoulombSolution) => {
            Err(ImpactError::NoCoulombSolution {
                contact,
                friction: mu[contact],
            })
        }
        Blocks::NotConverged(iterations, residual) => Err(ImpactError::NotConverged {
            contacts: v.len(),
            iterations,
            residual,
        }),
    }
}
