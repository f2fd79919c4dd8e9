//! Rigid impacts (`kane::contact`): closed forms of the generalized impulse
//! equations, conservation laws, the energy bound on random trees, typed
//! errors. Every expected value is derived here by hand (comments give the
//! derivation); nothing is taken from the code under test.

mod common;

use common::Rng;
use kane::contact::{ContactRegime, ImpactError, ImpactLaw, UnilateralContact, apply_impact};
use kane::{Body, BodyId, Error, Joint, Model, ModelBuilder, Parent, Workspace};
use nalgebra::{UnitQuaternion, Vector3};

const M: f64 = 2.0;
const L: f64 = 1.0;
const R: f64 = 0.01;

/// A uniform cylinder (mass M, length L along body x, radius R) on a free
/// joint: q = (p, quaternion w x y z), u = (v in E, ω in body axes).
fn rod() -> (Model, BodyId) {
    let mut b = ModelBuilder::new();
    let body = Body::solid_cylinder("rod", M, R, L, Vector3::x()).unwrap();
    let id = b
        .add_body(body, Parent::Ground, Joint::free("free"))
        .unwrap();
    (b.build().unwrap(), id)
}

/// Transverse moment of inertia about the mass centre, m (3 r² + L²)/12.
fn i_g() -> f64 {
    M * (3.0 * R * R + L * L) / 12.0
}

/// The rod tilted by θ (its end P = −L/2 x_body lowest, at the origin),
/// falling at speed v: body x maps to (cos θ, 0, sin θ), so the mass centre
/// G is at r_PG = (L/2)(cos θ, 0, sin θ).
fn tilted_state(theta: f64, v: f64) -> (Vec<f64>, Vec<f64>) {
    let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -theta);
    let g = Vector3::new(theta.cos(), 0.0, theta.sin()) * (L / 2.0);
    let q = vec![g.x, g.y, g.z, rot.w, rot.i, rot.j, rot.k];
    let u = vec![0.0, 0.0, -v, 0.0, 0.0, 0.0];
    (q, u)
}

fn end_contact(body: BodyId, law: ImpactLaw) -> UnilateralContact {
    UnilateralContact::point_on_plane(
        body,
        Vector3::new(-L / 2.0, 0.0, 0.0),
        Vector3::z(),
        0.0,
        law,
    )
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// A falling rod striking the ground with one end, friction large enough to
/// stick, e = 0: the impulse acts at P, so the angular momentum about P is
/// conserved, and after the impact the rod turns about P:
/// H_P⁻ = r_PG × M v_G⁻ = M v (L/2) cos θ e_y, H_P⁺ = (I_G + M L²/4) ω⁺,
/// so ω⁺ = M v L cos θ / (2 (I_G + M L²/4)) (= 3 v cos θ / (2 L) for a
/// slender rod). The end is at rest after it.
#[test]
fn rod_corner_impact_sticking_matches_the_angular_momentum_closed_form() {
    let (model, rod) = rod();
    let mut ws = Workspace::new(&model);
    let (theta, v) = (30f64.to_radians(), 3.0);
    let (q, mut u) = tilted_state(theta, v);
    let contact = end_contact(rod, ImpactLaw::new(0.0, 2.0).unwrap());
    let p = Vector3::zeros();
    let h_before = model
        .kinematics(&mut ws, 0.0, &q, &u)
        .unwrap()
        .angular_momentum_about(&p);
    let report = apply_impact(&model, &mut ws, 0.0, &q, &mut u, &[contact]).unwrap();
    let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
    let h_after = kin.angular_momentum_about(&p);
    let omega = kin.angular_velocity(rod).unwrap();
    let expected = M * v * L * theta.cos() / (2.0 * (i_g() + M * L * L / 4.0));
    let err = rel(omega.y, expected);
    println!(
        "sticking rod: ω⁺ = {} (closed form {expected}), rel err {err:e}",
        omega.y
    );
    println!(
        "H_P drift {:e}",
        (h_after - h_before).norm() / h_before.norm()
    );
    assert!(err < 1e-13, "{err:e}");
    assert!(omega.x.abs() < 1e-13 && omega.z.abs() < 1e-13);
    assert!((h_after - h_before).norm() <= 1e-13 * h_before.norm());
    let v_p = kin
        .point_velocity(rod, &Vector3::new(-L / 2.0, 0.0, 0.0))
        .unwrap();
    assert!(v_p.norm() < 1e-13 * v, "{v_p:?}");
    assert_eq!(report.sites[0].regime, ContactRegime::Sticking);
    // Required friction ratio for the slender rod: 3cs/(4 − 3c²) ≈ 0.742 < 2.
    let pt = report.sites[0].tangential_impulse.norm();
    assert!(pt < 2.0 * report.sites[0].normal_impulse);
    assert!(report.kinetic_energy_after < report.kinetic_energy_before);
}

/// The same impact with small friction slides. With slip sign σ of the end
/// after compression and P_t = −μ σ P_n along x, e = 0 (end's normal
/// velocity zero after), the planar impulse equations give
/// P_n = v / (1/M + (L²/4) c (c + μ σ s) / I_G),
/// v_Gx⁺ = −μ σ P_n / M, v_Gz⁺ = −v + P_n / M,
/// ω⁺ = (L/2)(c + μ σ s) P_n / I_G, end slip v_Px⁺ = v_Gx⁺ − ω⁺ L s / 2,
/// where σ is the sign that makes v_Px⁺ consistent.
#[test]
fn rod_corner_impact_sliding_matches_the_coulomb_closed_form() {
    let (model, rod) = rod();
    let mut ws = Workspace::new(&model);
    let (theta, v, mu) = (30f64.to_radians(), 3.0, 0.1);
    let (c, s) = (theta.cos(), theta.sin());
    let (q, mut u) = tilted_state(theta, v);
    let contact = end_contact(rod, ImpactLaw::new(0.0, mu).unwrap());
    let report = apply_impact(&model, &mut ws, 0.0, &q, &mut u, &[contact]).unwrap();
    let mut solution = None;
    for sigma in [1.0, -1.0] {
        let pn = v / (1.0 / M + L * L / 4.0 * c * (c + mu * sigma * s) / i_g());
        let vgx = -mu * sigma * pn / M;
        let vgz = -v + pn / M;
        let w = L / 2.0 * (c + mu * sigma * s) * pn / i_g();
        let slip = vgx - w * L * s / 2.0;
        if slip * sigma > 0.0 {
            assert!(solution.is_none(), "two consistent slip signs");
            solution = Some((pn, vgx, vgz, w));
        }
    }
    let (pn, vgx, vgz, w) = solution.unwrap();
    let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
    let vg = kin.velocity(rod).unwrap();
    let omega = kin.angular_velocity(rod).unwrap();
    let errs = [
        rel(report.sites[0].normal_impulse, pn),
        rel(vg.x, vgx),
        rel(vg.z, vgz),
        rel(omega.y, w),
    ];
    println!("sliding rod: rel errors P_n, v_Gx, v_Gz, ω: {errs:?}");
    assert!(errs.iter().all(|&e| e < 1e-12), "{errs:?}");
    assert_eq!(report.sites[0].regime, ContactRegime::Sliding);
    let pt = report.sites[0].tangential_impulse;
    assert!(rel(pt.norm(), mu * pn) < 1e-12);
    assert!(pt.y.abs() < 1e-12 * pn);
}

/// e = 1 without friction: the kinetic energy is conserved (to round-off),
/// and the closed form of the frictionless impact holds: W_nn = 1/M +
/// (L c/2)²/I_G, P_n = (1 + e) v / W_nn, ω⁺ = (L c / 2) P_n / I_G, and the
/// end's normal velocity reverses exactly (Newton's law, v⁺_n = −e v⁻_n).
#[test]
fn elastic_frictionless_impact_conserves_energy() {
    let (model, rod) = rod();
    let mut ws = Workspace::new(&model);
    let (theta, v) = (40f64.to_radians(), 2.5);
    let c = theta.cos();
    for e in [1.0, 0.6] {
        let (q, mut u) = tilted_state(theta, v);
        let contact = end_contact(rod, ImpactLaw::frictionless(e).unwrap());
        let report = apply_impact(&model, &mut ws, 0.0, &q, &mut u, &[contact]).unwrap();
        let w_nn = 1.0 / M + (L * c / 2.0).powi(2) / i_g();
        let pn = (1.0 + e) * v / w_nn;
        let omega = model
            .kinematics(&mut ws, 0.0, &q, &u)
            .unwrap()
            .angular_velocity(rod)
            .unwrap();
        let site = &report.sites[0];
        let newton = rel(site.normal_velocity_after, e * v);
        let de = (report.kinetic_energy_after - report.kinetic_energy_before)
            / report.kinetic_energy_before;
        println!(
            "e = {e}: P_n rel err {:e}, ω rel err {:e}, Newton rel err {newton:e}, ΔT/T {de:e}",
            rel(site.normal_impulse, pn),
            rel(omega.y, L * c / 2.0 * pn / i_g())
        );
        assert!(rel(site.normal_impulse, pn) < 1e-13);
        assert!(rel(omega.y, L * c / 2.0 * pn / i_g()) < 1e-13);
        assert!(newton < 1e-13);
        if e == 1.0 {
            assert!(de.abs() < 1e-14, "{de:e}");
        } else {
            // ΔT = −½ (1 − e²) v² / W_nn (frictionless, single contact).
            let expected = -0.5 * (1.0 - e * e) * v * v / w_nn;
            assert!(
                rel(
                    report.kinetic_energy_after - report.kinetic_energy_before,
                    expected
                ) < 1e-12
            );
        }
    }
}

/// A horizontal rod landing flat on both ends at once (two simultaneous
/// contacts, block Gauss-Seidel): by symmetry ω⁺ = 0 and v_G⁺ = e v, the
/// impulses are equal, summing to M (1 + e) v.
#[test]
fn flat_rod_on_two_contacts_bounces_by_symmetry() {
    let (model, rod) = rod();
    let mut ws = Workspace::new(&model);
    let (v, e) = (2.0, 0.5);
    let (q, mut u) = tilted_state(0.0, v);
    let law = ImpactLaw::new(e, 0.3).unwrap();
    let ends = [-L / 2.0, L / 2.0].map(|x| {
        UnilateralContact::point_on_plane(rod, Vector3::new(x, 0.0, 0.0), Vector3::z(), 0.0, law)
            .unwrap()
    });
    let report = apply_impact(&model, &mut ws, 0.0, &q, &mut u, &ends).unwrap();
    let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
    let vg = kin.velocity(rod).unwrap();
    let omega = kin.angular_velocity(rod).unwrap();
    let total: f64 = report.sites.iter().map(|s| s.normal_impulse).sum();
    println!(
        "two contacts: {} sweeps, v_G rel err {:e}, |ω| {:e}, impulse rel err {:e}",
        report.sweeps,
        rel(vg.z, e * v),
        omega.norm(),
        rel(total, M * (1.0 + e) * v)
    );
    assert!(rel(vg.z, e * v) < 1e-10);
    assert!(omega.norm() < 1e-10 * v / L);
    assert!(rel(total, M * (1.0 + e) * v) < 1e-10);
    assert!(
        rel(
            report.sites[0].normal_impulse,
            report.sites[1].normal_impulse
        ) < 1e-10
    );
}

/// A random tree of revolute, prismatic and spherical joints under a free
/// base or on the ground; bodies with random inertia.
fn random_tree(rng: &mut Rng, n: usize) -> (Model, Vec<BodyId>) {
    let mut b = ModelBuilder::new();
    let mut ids: Vec<BodyId> = Vec::new();
    let floating = rng.unit() < 0.5;
    for k in 0..n {
        let inertia = rng.inertia() * rng.range(0.2, 2.0);
        let body = Body::new(
            format!("b{k}"),
            rng.range(0.5, 3.0),
            Vector3::new(
                rng.range(-0.3, 0.3),
                rng.range(-0.3, 0.3),
                rng.range(-0.3, 0.3),
            ),
            inertia,
        )
        .unwrap();
        let axis = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let joint = if k == 0 && floating {
            Joint::free("j0")
        } else {
            match (rng.unit() * 3.0) as usize {
                0 => Joint::revolute(format!("j{k}"), axis),
                1 => Joint::prismatic(format!("j{k}"), axis),
                _ => Joint::spherical(format!("j{k}")),
            }
        }
        .with_parent_placement(nalgebra::Isometry3::translation(
            rng.range(-0.5, 0.5),
            rng.range(-0.5, 0.5),
            rng.range(-0.5, 0.5),
        ));
        let parent = if k == 0 {
            Parent::Ground
        } else {
            Parent::Body(ids[(rng.unit() * k as f64) as usize])
        };
        ids.push(b.add_body(body, parent, joint).unwrap());
    }
    (b.build().unwrap(), ids)
}

/// Random trees, random states and 1 to 3 random contacts with one random
/// e in [0, 1] and random friction in [0, 2]: the kinetic energy never
/// increases (the bound of the impulse-scaling rule, proven in the module
/// docs), to round-off; every failure is a typed error, never a panic.
#[test]
fn random_impacts_never_increase_the_kinetic_energy() {
    let mut rng = Rng(0x1badb002);
    let (mut ok, mut refused, mut worst) = (0, 0, f64::NEG_INFINITY);
    for case in 0..400 {
        let n = 1 + (rng.unit() * 5.0) as usize;
        let (model, ids) = random_tree(&mut rng, n);
        let mut ws = Workspace::new(&model);
        let mut q = model.neutral_q();
        for x in q.iter_mut() {
            *x += rng.range(-0.5, 0.5);
        }
        model.normalize_quaternions(&mut q).unwrap();
        let mut u: Vec<f64> = (0..model.nu()).map(|_| rng.range(-2.0, 2.0)).collect();
        let e = if case % 4 == 0 { 1.0 } else { rng.unit() };
        let m = 1 + (rng.unit() * 3.0) as usize;
        let contacts: Vec<UnilateralContact> = (0..m)
            .map(|_| {
                let body = ids[(rng.unit() * n as f64) as usize];
                let mu = if rng.unit() < 0.25 {
                    0.0
                } else {
                    rng.range(0.0, 2.0)
                };
                let normal = Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), 1.0);
                let point = Vector3::new(
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                );
                UnilateralContact::point_on_plane(
                    body,
                    point,
                    normal,
                    0.0,
                    ImpactLaw::new(e, mu).unwrap(),
                )
                .unwrap()
            })
            .collect();
        let u0 = u.clone();
        match apply_impact(&model, &mut ws, 0.0, &q, &mut u, &contacts) {
            Ok(report) => {
                ok += 1;
                let t0 = report.kinetic_energy_before;
                let gain = (report.kinetic_energy_after - t0) / t0;
                worst = worst.max(gain);
                assert!(gain <= 1e-10, "case {case}: energy gain {gain:e}");
                for s in &report.sites {
                    assert!(s.normal_impulse >= 0.0);
                    assert!(
                        s.normal_velocity_after >= -1e-8 * (1.0 + s.normal_velocity_before.abs())
                    );
                }
            }
            Err(Error::Impact(
                ImpactError::NotConverged { .. }
                | ImpactError::NoCoulombSolution { .. }
                | ImpactError::Immovable { .. },
            )) => {
                refused += 1;
                assert_eq!(u, u0, "u changed on an error");
                // Only frictional multi-contact impacts may be refused (several
                // Coulomb solutions); single contacts always have one.
                assert!(m >= 2 && contacts.iter().any(|c| c.law().friction() > 0.0));
            }
            Err(other) => panic!("case {case}: unexpected error {other}"),
        }
    }
    println!("random impacts: {ok} solved, {refused} refused (typed), worst ΔT/T {worst:e}");
    assert!(ok >= 350, "{ok} solved");
}

#[test]
fn bad_parameters_are_typed_errors() {
    for (e, mu) in [
        (f64::NAN, 0.0),
        (-0.1, 0.0),
        (1.5, 0.0),
        (0.5, -1.0),
        (0.5, f64::INFINITY),
        (0.5, f64::NAN),
    ] {
        assert!(matches!(
            ImpactLaw::new(e, mu),
            Err(ImpactError::InvalidParameter { .. })
        ));
    }
    let (model, rod) = rod();
    let law = ImpactLaw::frictionless(0.5).unwrap();
    for (point, normal, offset) in [
        (Vector3::new(f64::NAN, 0.0, 0.0), Vector3::z(), 0.0),
        (Vector3::zeros(), Vector3::zeros(), 0.0),
        (Vector3::zeros(), Vector3::new(f64::INFINITY, 0.0, 1.0), 0.0),
        (Vector3::zeros(), Vector3::z(), f64::NAN),
    ] {
        assert!(matches!(
            UnilateralContact::point_on_plane(rod, point, normal, offset, law),
            Err(ImpactError::InvalidParameter { .. })
        ));
    }
    // A non-finite state is the evaluation's typed error; u is untouched.
    let mut ws = Workspace::new(&model);
    let (q, mut u) = tilted_state(0.3, 1.0);
    u[2] = f64::NAN;
    let c = end_contact(rod, law);
    assert!(matches!(
        apply_impact(&model, &mut ws, 0.0, &q, &mut u, std::slice::from_ref(&c)),
        Err(Error::Eval(kane::EvalError::NonFiniteState { .. }))
    ));
    // Mixed restitution in one impact is refused.
    let (q, mut u) = tilted_state(0.0, 1.0);
    let other = UnilateralContact::point_on_plane(
        rod,
        Vector3::new(L / 2.0, 0.0, 0.0),
        Vector3::z(),
        0.0,
        ImpactLaw::frictionless(0.9).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        apply_impact(&model, &mut ws, 0.0, &q, &mut u, &[c, other]),
        Err(Error::Impact(ImpactError::MixedRestitution { .. }))
    ));
}

/// A body moved only by a prescribed joint cannot be stopped by an impulse:
/// the approaching contact is refused (the impulse would be infinite), and
/// a separating one takes none.
#[test]
fn a_contact_no_free_speed_can_move_is_refused() {
    let mut b = ModelBuilder::new();
    let driver = b
        .add_body(
            Body::point_mass("slider", 1.0).unwrap(),
            Parent::Ground,
            Joint::prismatic("z", Vector3::z()).prescribed(kane::motion::Sinusoid::new(1.0, 1.0)),
        )
        .unwrap();
    let free = b
        .add_body(
            Body::point_mass("bead", 1.0).unwrap(),
            Parent::Body(driver),
            Joint::prismatic("x", Vector3::x()),
        )
        .unwrap();
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let law = ImpactLaw::frictionless(0.5).unwrap();
    // The bead's z is prescribed: its normal (z) velocity is the drive's.
    let c =
        UnilateralContact::point_on_plane(free, Vector3::zeros(), Vector3::z(), 0.0, law).unwrap();
    let mut u = [0.7];
    // z = sin t: its rate cos t is negative at t = 3π/4.
    let t = std::f64::consts::PI * 0.75;
    let result = apply_impact(&model, &mut ws, t, &[0.0], &mut u, &[c]);
    assert!(
        matches!(result, Err(Error::Impact(ImpactError::Immovable { .. }))),
        "{result:?}"
    );
    assert_eq!(u, [0.7]);
}

/// A model without speeds (a body welded to the ground, or moved only by a
/// prescribed joint): no impulse can act. At rest the impact is a no-op; a
/// prescribed approach is refused as immovable (it panicked before: a
/// chunk length of zero).
#[test]
fn a_model_without_speeds_takes_no_impulse() {
    let law = ImpactLaw::frictionless(0.5).unwrap();
    let mut b = ModelBuilder::new();
    let welded = b
        .add_body(
            Body::point_mass("welded", 1.0).unwrap(),
            Parent::Ground,
            Joint::fixed("weld"),
        )
        .unwrap();
    let model = b.build().unwrap();
    assert_eq!(model.nu(), 0);
    let mut ws = Workspace::new(&model);
    let c = UnilateralContact::point_on_plane(welded, Vector3::zeros(), Vector3::z(), 0.0, law)
        .unwrap();
    let mut u: [f64; 0] = [];
    let report = apply_impact(&model, &mut ws, 0.0, &[], &mut u, &[c]).unwrap();
    assert_eq!(report.sites[0].normal_impulse, 0.0);

    let mut b = ModelBuilder::new();
    let driven = b
        .add_body(
            Body::point_mass("driven", 1.0).unwrap(),
            Parent::Ground,
            Joint::prismatic("z", Vector3::z()).prescribed(kane::motion::Sinusoid::new(1.0, 1.0)),
        )
        .unwrap();
    let model = b.build().unwrap();
    assert_eq!(model.nu(), 0);
    let mut ws = Workspace::new(&model);
    let c = UnilateralContact::point_on_plane(driven, Vector3::zeros(), Vector3::z(), 0.0, law)
        .unwrap();
    // z = sin t falls at t = 3π/4.
    let t = std::f64::consts::PI * 0.75;
    let result = apply_impact(&model, &mut ws, t, &[], &mut u, &[c]);
    assert!(
        matches!(result, Err(Error::Impact(ImpactError::Immovable { .. }))),
        "{result:?}"
    );
}
