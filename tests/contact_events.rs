//! The event-driven run with rigid impacts (`kane::contact::simulate_with_impacts`):
//! a bouncing ball against the closed forms of free fall and Newton's
//! restitution law, and its Zeno rule.

use kane::contact::{
    ImpactLaw, ImpactOptions, ImpactTermination, SiteRef, UnilateralContact, simulate_with_impacts,
};
use kane::ode::{Rk45, Rk45Options, Tolerances};
use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
use nalgebra::Vector3;

const G: f64 = 9.81;
const RADIUS: f64 = 0.1;
const H0: f64 = 1.0;

fn stepper(dim: usize) -> Rk45 {
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-14.into(),
    };
    Rk45::new(dim, Rk45Options::with_tol(tol)).unwrap()
}

/// A sphere on a free joint dropped from rest with its lowest point at
/// height H0 onto the ground z = 0 (the centre's contact with z = RADIUS),
/// e = 0.8, no friction. Closed forms of free fall: first touchdown at
/// t₁ = √(2 H0 / g) with speed v₁ = √(2 g H0); each impact reverses the
/// speed exactly by e (v_k⁺ = e v_k⁻, Newton's law of a frictionless
/// contact); between impacts k and k+1 the flight lasts Δt_k = 2 v_k⁺ / g
/// and reaches the apex h_k = g Δt_k² / 8 = e^{2k} H0. The run stops at rest
/// when v_k⁺ = e^k v₁ falls below the rest speed 1e-3 m/s: after the first
/// k > ln(1e-3 / v₁) / ln e impacts.
#[test]
fn bouncing_ball_rebounds_by_e_and_its_apexes_fall_by_e_squared() {
    let e: f64 = 0.8;
    let mut b = ModelBuilder::new();
    let ball = b
        .add_body(
            Body::sphere("ball", 0.3, RADIUS).unwrap(),
            Parent::Ground,
            Joint::free("free"),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = b.build().unwrap();
    let contact = UnilateralContact::point_on_plane(
        ball,
        Vector3::zeros(),
        Vector3::z(),
        RADIUS,
        ImpactLaw::frictionless(e).unwrap(),
    )
    .unwrap();
    let y0 = [
        0.0,
        0.0,
        H0 + RADIUS,
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    let options = ImpactOptions::default();
    let run = simulate_with_impacts(
        &model,
        &[contact],
        &[],
        &mut stepper(13),
        0.0,
        &y0,
        20.0,
        &options,
    )
    .unwrap();
    let v1 = (2.0 * G * H0).sqrt();
    let t1 = (2.0 * H0 / G).sqrt();
    let expected_count = ((options.rest_speed / v1).ln() / e.ln()).floor() as usize + 1;
    assert_eq!(run.impacts.len(), expected_count);
    assert!(matches!(
        run.termination,
        ImpactTermination::Resting {
            site: SiteRef::Contact(0),
            ..
        }
    ));
    let first = &run.impacts[0];
    let t1_err = (first.t - t1).abs();
    let v1_err = (-first.report.sites[0].normal_velocity_before - v1).abs() / v1;
    let (mut worst_ratio, mut worst_speed, mut worst_apex) = (0.0f64, 0.0f64, 0.0f64);
    for (k, imp) in run.impacts.iter().enumerate() {
        let s = &imp.report.sites[0];
        // Rebound exactly e times the impact speed (round-off).
        worst_ratio =
            worst_ratio.max((s.normal_velocity_after / -s.normal_velocity_before - e).abs());
        // Impact speeds from the integrated flights: e^k v₁.
        let vk = e.powi(k as i32) * v1;
        worst_speed = worst_speed.max((-s.normal_velocity_before - vk).abs() / vk);
        if let Some(next) = run.impacts.get(k + 1) {
            let dt = next.t - imp.t;
            let apex = G * dt * dt / 8.0;
            let expected = e.powi(2 * (k as i32 + 1)) * H0;
            worst_apex = worst_apex.max((apex - expected).abs() / expected);
        }
    }
    println!(
        "bouncing ball: {} impacts; t₁ err {t1_err:e} s, v₁ rel err {v1_err:e}; worst |v⁺/v⁻ − e| {worst_ratio:e}, impact speed rel err {worst_speed:e}, apex rel err {worst_apex:e}",
        run.impacts.len()
    );
    assert!(t1_err < 1e-12);
    assert!(v1_err < 1e-12);
    assert!(worst_ratio < 1e-14, "{worst_ratio:e}");
    assert!(worst_speed < 1e-9, "{worst_speed:e}");
    // Event times are located to round-off of t (~1e-15 s): the apex of the
    // last short flights (Δt ~ 1e-3 s) carries a relative error of about
    // 2 · 1e-15 / Δt.
    assert!(worst_apex < 1e-9, "{worst_apex:e}");
}

/// The run's options are checked.
#[test]
fn bad_options_are_typed_errors() {
    let mut b = ModelBuilder::new();
    b.add_body(
        Body::sphere("ball", 1.0, RADIUS).unwrap(),
        Parent::Ground,
        Joint::free("free"),
    )
    .unwrap();
    let model = b.build().unwrap();
    let y0 = [
        0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    for options in [
        ImpactOptions {
            rest_speed: f64::NAN,
            ..Default::default()
        },
        ImpactOptions {
            gap_tolerance: -1.0,
            ..Default::default()
        },
        ImpactOptions {
            event_time_tolerance: f64::INFINITY,
            ..Default::default()
        },
    ] {
        let r = simulate_with_impacts(&model, &[], &[], &mut stepper(13), 0.0, &y0, 1.0, &options);
        assert!(
            matches!(
                r,
                Err(kane::Error::Impact(
                    kane::contact::ImpactError::InvalidParameter { .. }
                ))
            ),
            "{r:?}"
        );
    }
    let r = simulate_with_impacts(
        &model,
        &[],
        &[],
        &mut stepper(13),
        0.0,
        &y0[..5],
        1.0,
        &ImpactOptions::default(),
    );
    assert!(
        matches!(
            r,
            Err(kane::Error::Eval(kane::EvalError::StateLength { .. }))
        ),
        "{r:?}"
    );
}

/// A horizontal rod (uniform cylinder, mass 2 kg, length 1 m along body x)
/// dropped flat from 0.5 m lands on both ends at once: both contacts join
/// the first impact, and by symmetry it leaves without spin at
/// v_G⁺ = e √(2 g h) (the impulses, equal, sum to M (1 + e) √(2 g h)).
#[test]
fn a_flat_rod_lands_on_both_ends_in_one_impact() {
    let (mass, length, h, e) = (2.0, 1.0, 0.5, 0.5);
    let mut b = ModelBuilder::new();
    let rod = b
        .add_body(
            Body::solid_cylinder("rod", mass, 0.01, length, Vector3::x()).unwrap(),
            Parent::Ground,
            Joint::free("free"),
        )
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = b.build().unwrap();
    let law = ImpactLaw::new(e, 0.5).unwrap();
    let ends = [-0.5 * length, 0.5 * length].map(|x| {
        UnilateralContact::point_on_plane(rod, Vector3::new(x, 0.0, 0.0), Vector3::z(), 0.0, law)
            .unwrap()
    });
    let y0 = [
        0.0, 0.0, h, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let run = simulate_with_impacts(
        &model,
        &ends,
        &[],
        &mut stepper(13),
        0.0,
        &y0,
        0.5,
        &ImpactOptions::default(),
    )
    .unwrap();
    let first = &run.impacts[0];
    assert_eq!(first.sites.len(), 2, "{:?}", first.sites);
    let v = (2.0 * G * h).sqrt();
    let after = first.report.sites.iter().map(|s| s.normal_velocity_after);
    for va in after {
        assert!((va - e * v).abs() < 1e-9 * v, "{va} vs {}", e * v);
    }
    let total: f64 = first.report.sites.iter().map(|s| s.normal_impulse).sum();
    let err = (total - mass * (1.0 + e) * v).abs() / (mass * (1.0 + e) * v);
    println!("flat rod: total impulse rel err {err:e}");
    assert!(err < 1e-9);
}
