//! The drive force of a joint prescribed inside a closed loop (issue 20,
//! point 3): a slider-crank whose crank angle is prescribed. The motor must
//! hold the crank against the loop; the constrained dynamics reports that
//! torque, constraint reactions included.
//!
//! Reference (independent of the code under test): the slider-crank's
//! closed form and the power balance. Crank OA (length a, uniform rod,
//! angle θ(t) prescribed), coupler AB (length b, uniform rod, angle φ),
//! slider B (point mass on the x axis at x). From `a sin θ + b sin φ = 0`
//! and `x = a cos θ + b cos φ`:
//!
//! ```text
//! φ̇ = −a cos θ θ̇ / (b cos φ)
//! φ̈ = (a sin θ θ̇² − a cos θ θ̈ + b sin φ φ̇²) / (b cos φ)
//! ẋ = −a sin θ θ̇ − b sin φ φ̇
//! ẍ = −a cos θ θ̇² − a sin θ θ̈ − b cos φ φ̇² − b sin φ φ̈
//! ```
//!
//! The ideal constraints do no work, so the motor's power is the rate of
//! the kinetic plus potential energy: `τ θ̇ = Σ_b (m_b a_b · v_b + I_b α_b ω_b)
//! + Σ_b m_b g v_b,y` (gravity along −y), which gives `τ` at `θ̇ ≠ 0`.

use kane::constraints::{
    BallClosure, Constraint, ConstraintError, ConstraintRows, ConstraintSet, ConstraintWorkspace,
};
use kane::kinematics::Kinematics;
use kane::motion::Polynomial;
use kane::{Body, BodyId, Error, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Vector2, Vector3};

const G: f64 = 9.81;
const A: f64 = 0.15;
const B: f64 = 0.6;
const M1: f64 = 2.0;
const M2: f64 = 3.5;
const M3: f64 = 4.0;

/// The crank angle θ(t) = θ0 + ω t + ½ α t².
const THETA0: f64 = 1.1;
const OMEGA: f64 = 12.0;
const ALPHA: f64 = -30.0;

fn rod(name: &str, mass: f64, len: f64) -> Body {
    Body::slender_rod(name, mass, len, Vector3::x())
        .unwrap()
        .with_center_of_mass(Vector3::new(len / 2.0, 0.0, 0.0))
        .unwrap()
}

/// The slider-crank: crank (prescribed), coupler on the crank's tip, the
/// slider on the ground's x axis, a planar ball closure coupler-tip to
/// slider. Returns the model and the coupler and slider ids.
fn slider_crank(extra_tip_mass: Option<f64>) -> (Model, BodyId, BodyId) {
    slider_crank_with_crank_torque(extra_tip_mass, None)
}

/// The slider-crank, with a constant joint torque `crank_torque` (N m) on
/// the prescribed crank's joint if given.
fn slider_crank_with_crank_torque(
    extra_tip_mass: Option<f64>,
    crank_torque: Option<f64>,
) -> (Model, BodyId, BodyId) {
    let mut mb = ModelBuilder::new();
    let crank = mb
        .add_body(
            rod("crank", M1, A),
            Parent::Ground,
            Joint::revolute("motor", Vector3::z()).prescribed(Polynomial {
                coefficients: vec![THETA0, OMEGA, 0.5 * ALPHA],
            }),
        )
        .unwrap();
    let coupler = mb
        .add_body(
            rod("coupler", M2, B),
            crank,
            Joint::revolute("A", Vector3::z())
                .with_parent_placement(Isometry3::translation(A, 0.0, 0.0)),
        )
        .unwrap();
    let slider = mb
        .add_body(
            Body::point_mass("slider", M3).unwrap(),
            Parent::Ground,
            Joint::prismatic("rail", Vector3::x()),
        )
        .unwrap();
    if let Some(m) = extra_tip_mass {
        // A second prescribed joint inside the loop's subtree: a mass on a
        // prescribed slide along the coupler.
        mb.add_body(
            Body::point_mass("runner", m).unwrap(),
            coupler,
            Joint::prismatic("runner drive", Vector3::x()).prescribed(Polynomial {
                coefficients: vec![0.2, 0.5, -1.5],
            }),
        )
        .unwrap();
    }
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -G, 0.0),
    });
    if let Some(tau0) = crank_torque {
        mb.add_force(kane::JointForce::new(crank, move |_, _, _| tau0));
    }
    (mb.build().unwrap(), coupler, slider)
}

fn closure(coupler: BodyId, slider: BodyId) -> BallClosure {
    BallClosure::new(
        "B",
        coupler,
        Vector3::new(B, 0.0, 0.0),
        slider,
        Vector3::zeros(),
    )
    .in_plane(Vector3::z())
}

/// The state on the loop at time t: (q, u) = ((φ − θ, x), (φ̇ − θ̇, ẋ)),
/// and the crank angle, rate and acceleration.
struct Closed {
    q: [f64; 2],
    u: [f64; 2],
    theta: [f64; 3],
    phi: [f64; 3],
    x: [f64; 3],
}

fn closed_form(t: f64) -> Closed {
    let (th, thd, thdd) = (
        THETA0 + OMEGA * t + 0.5 * ALPHA * t * t,
        OMEGA + ALPHA * t,
        ALPHA,
    );
    let (s, c) = th.sin_cos();
    let phi = (-A * s / B).asin();
    let (sp, cp) = phi.sin_cos();
    let phid = -A * c * thd / (B * cp);
    let phidd = (A * s * thd * thd - A * c * thdd + B * sp * phid * phid) / (B * cp);
    let x = A * c + B * cp;
    let xd = -A * s * thd - B * sp * phid;
    let xdd = -A * c * thd * thd - A * s * thdd - B * cp * phid * phid - B * sp * phidd;
    Closed {
        q: [phi - th, x],
        u: [phid - thd, xd],
        theta: [th, thd, thdd],
        phi: [phi, phid, phidd],
        x: [x, xd, xdd],
    }
}

/// The motor torque by the power balance (see the module docs).
fn virtual_work_torque(s: &Closed) -> f64 {
    let [th, thd, thdd] = s.theta;
    let [phi, phid, phidd] = s.phi;
    let [_, xd, xdd] = s.x;
    let e = |x: f64| Vector2::new(x.cos(), x.sin());
    let ep = |x: f64| Vector2::new(-x.sin(), x.cos());
    // Crank: rotation about O, I_O = m a²/3, centre at a/2.
    let v1 = ep(th) * (A / 2.0 * thd);
    let p_crank = M1 * A * A / 3.0 * thdd * thd + M1 * G * v1.y;
    // Coupler: centre at A + (b/2) e(φ), I_c = m b²/12.
    let v2 = ep(th) * (A * thd) + ep(phi) * (B / 2.0 * phid);
    let a2 = ep(th) * (A * thdd) - e(th) * (A * thd * thd) + ep(phi) * (B / 2.0 * phidd)
        - e(phi) * (B / 2.0 * phid * phid);
    let p_coupler = M2 * a2.dot(&v2) + M2 * B * B / 12.0 * phidd * phid + M2 * G * v2.y;
    // Slider: on the x axis, no potential change.
    let p_slider = M3 * xdd * xd;
    (p_crank + p_coupler + p_slider) / thd
}

#[test]
fn the_prescribed_crank_torque_includes_the_loop_and_matches_virtual_work() {
    let (model, coupler, slider) = slider_crank(None);
    let set = ConstraintSet::new(&model, vec![Box::new(closure(coupler, slider))]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    for &t in &[0.0, 0.05, 0.13, 0.21] {
        let s = closed_form(t);
        let eval = set.evaluate(&model, &mut ws, t, &s.q, &s.u).unwrap();
        assert!(
            eval.velocity_residual() < 1e-13,
            "{}",
            eval.velocity_residual()
        );
        // The motion itself: the loop's closed form.
        let want_udot = [s.phi[2] - s.theta[2], s.x[2]];
        for (got, want) in eval.udot().iter().zip(&want_udot) {
            assert!(
                (got - want).abs() < 1e-11 * want.abs().max(1.0),
                "{got} vs {want}"
            );
        }
        let drives = eval.drive_forces().unwrap();
        assert_eq!(drives.len(), 1);
        assert_eq!(drives[0].joint, "motor");
        let want = virtual_work_torque(&s);
        let got = drives[0].force;
        assert!(
            (got - want).abs() < 1e-10 * want.abs().max(1.0),
            "t = {t}: drive torque {got} N m vs virtual work {want} N m"
        );
        // The loop carries most of it: the tree-only value is far off.
        assert!(want.abs() > 1.0, "{want}");
        let power = eval.drive_power().unwrap();
        assert!((power - want * s.theta[1]).abs() < 1e-10 * power.abs());
        eprintln!("t = {t}: tau = {got:.12} N m, virtual work {want:.12} N m");
    }
}

/// A joint torque τ0 on the prescribed crank does not change the motion
/// (the crank's angle is given) and the drive supplies the rest: its torque
/// is the virtual-work torque less τ0.
#[test]
fn a_joint_torque_on_the_prescribed_crank_is_netted_from_its_drive() {
    let tau0 = 2.5;
    let (model, coupler, slider) = slider_crank_with_crank_torque(None, Some(tau0));
    let set = ConstraintSet::new(&model, vec![Box::new(closure(coupler, slider))]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    for &t in &[0.0, 0.13] {
        let s = closed_form(t);
        let eval = set.evaluate(&model, &mut ws, t, &s.q, &s.u).unwrap();
        let want = virtual_work_torque(&s) - tau0;
        let got = eval.drive_forces().unwrap()[0].force;
        assert!(
            (got - want).abs() < 1e-10 * want.abs().max(1.0),
            "t = {t}: drive torque {got} N m vs {want} N m"
        );
    }
}

#[test]
fn drive_forces_into_agrees_and_checks_its_length() {
    let (model, coupler, slider) = slider_crank(None);
    let set = ConstraintSet::new(&model, vec![Box::new(closure(coupler, slider))]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let s = closed_form(0.07);
    let eval = set.evaluate(&model, &mut ws, 0.07, &s.q, &s.u).unwrap();
    let mut out = eval.drive_forces().unwrap();
    let first = out[0].force;
    out[0].force = f64::NAN;
    eval.drive_forces_into(&mut out).unwrap();
    assert_eq!(out[0].force.to_bits(), first.to_bits());
    assert!(eval.drive_forces_into(&mut []).is_err());
}

#[test]
fn two_prescribed_joints_share_the_power_balance() {
    // A runner on a prescribed slide along the coupler: two drives; their
    // total power is d(T + V)/dt, checked by a central difference of the
    // energy along the (exact, closed-form) motion.
    let mr = 0.7;
    let (model, coupler, slider) = slider_crank(Some(mr));
    let set = ConstraintSet::new(&model, vec![Box::new(closure(coupler, slider))]).unwrap();
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let energy = |t: f64| {
        // T + V of the four bodies from the closed form, independently.
        let s = closed_form(t);
        let [th, thd, _] = s.theta;
        let [phi, phid, _] = s.phi;
        let e = |x: f64| Vector2::new(x.cos(), x.sin());
        let ep = |x: f64| Vector2::new(-x.sin(), x.cos());
        let (r, rd) = (0.2 + 0.5 * t - 1.5 * t * t, 0.5 - 3.0 * t);
        let v2 = ep(th) * (A * thd) + ep(phi) * (B / 2.0 * phid);
        let p3 = e(th) * A + e(phi) * r;
        let v3 = ep(th) * (A * thd) + ep(phi) * (r * phid) + e(phi) * rd;
        let kin = 0.5 * M1 * A * A / 3.0 * thd * thd
            + 0.5 * M2 * v2.norm_squared()
            + 0.5 * M2 * B * B / 12.0 * phid * phid
            + 0.5 * M3 * s.x[1] * s.x[1]
            + 0.5 * mr * v3.norm_squared();
        let pot =
            G * (M1 * A / 2.0 * th.sin() + M2 * (A * th.sin() + B / 2.0 * phi.sin()) + mr * p3.y);
        kin + pot
    };
    let t = 0.09;
    let s = closed_form(t);
    let eval = set.evaluate(&model, &mut ws, t, &s.q, &s.u).unwrap();
    let drives = eval.drive_forces().unwrap();
    assert_eq!(drives.len(), 2);
    let power: f64 = drives[0].force * s.theta[1] + drives[1].force * (0.5 - 3.0 * t);
    let h = 1e-4;
    let want = (energy(t + h) - energy(t - h)) / (2.0 * h);
    // Central difference: truncation h² |d³E/dt³| ~ 1e-6 of the power.
    assert!(
        (power - want).abs() < 1e-6 * want.abs(),
        "drive power {power} W vs d(T + V)/dt {want} W"
    );
    assert!((eval.drive_power().unwrap() - power).abs() < 1e-12 * power.abs());
}

/// The closure written by hand (the same two rows), optionally declaring
/// its prescribed-rate coefficients.
#[derive(Debug)]
struct HandClosure {
    coupler: BodyId,
    slider: BodyId,
    declare: bool,
}

impl Constraint for HandClosure {
    fn name(&self) -> &str {
        "hand-written B"
    }
    fn rows(&self) -> usize {
        2
    }
    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        let tip = Vector3::new(B, 0.0, 0.0);
        for (i, dir) in [Vector3::x(), Vector3::y()].iter().enumerate() {
            rows.add_point_velocity(i, kin, self.coupler, &tip, dir, 1.0)?;
            rows.add_point_velocity(i, kin, self.slider, &Vector3::zeros(), dir, -1.0)?;
            // A hand-written touch: adds nothing, but the row is now by hand.
            rows.a_row_mut(i)[0] += 0.0;
            if self.declare {
                rows.prescribed_row_mut(i);
            }
        }
        Ok(())
    }
}

#[test]
fn a_hand_written_row_without_its_prescribed_coefficients_is_refused_by_name() {
    let (model, coupler, slider) = slider_crank(None);
    let s = closed_form(0.05);
    let want = virtual_work_torque(&s);
    for declare in [false, true] {
        let c = HandClosure {
            coupler,
            slider,
            declare,
        };
        let set = ConstraintSet::new(&model, vec![Box::new(c)]).unwrap();
        let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
        let eval = set.evaluate(&model, &mut ws, 0.05, &s.q, &s.u).unwrap();
        match (declare, eval.drive_forces()) {
            (
                false,
                Err(Error::Constraint(ConstraintError::InvalidDefinition { constraint, .. })),
            ) => {
                assert_eq!(constraint, "hand-written B");
                assert!(eval.drive_power().is_err());
            }
            (true, Ok(d)) => {
                // The helpers filled the coefficients before the declaration.
                assert!((d[0].force - want).abs() < 1e-10 * want.abs());
            }
            (_, other) => panic!("declare = {declare}: {other:?}"),
        }
    }
}
