//! Contacts in recordings and pictures: a ball held at a known penetration
//! records its closed-form contact; the contacts of an integrated drop
//! round-trip through the viewer's embedded JSON to the element's reports;
//! non-finite marks and bad styles are refused; the GIF/PNG renderer draws
//! the point and the force arrow where the camera's formula projects them.

mod visual_scene;

use kane::MultibodySystem;
use kane::ode::{Dopri5, Dopri5Options, Integrator, Output};
use kane::visual::{
    ContactMark, ContactStyle, HtmlOptions, Recorder, Recording, Scene, View, ViewCenter,
    VisualError, VisualModel, html_string,
};
use nalgebra::Vector3;
use visual_scene::contact::{self as ball_scene, R};

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol
}

#[test]
fn a_held_ball_records_its_closed_form_contact() {
    let b = ball_scene::ball();
    let rec = ball_scene::held_recording(&b);
    let (point, normal, force) = ball_scene::held_contact();
    for frame in 0..2 {
        let marks = rec.contacts(frame).unwrap();
        assert_eq!(marks.len(), 1, "frame {frame}");
        let m = &marks[0];
        assert!(close(&m.point, &point, 1e-15), "{:?}", m.point);
        assert!(close(&m.normal, &normal, 1e-15), "{:?}", m.normal);
        assert!(
            close(&m.force, &force, 1e-12 * force.norm()),
            "{:?}",
            m.force
        );
    }
    assert!(rec.contacts(2).is_none());
    // A frame recorded without contacts has none; a scene draws the
    // contacts of the frame nearest the time (the later one at a tie).
    let (q, u) = ball_scene::held();
    let mut r = Recorder::new(&b.model);
    r.record(0.0, &q, &u).unwrap();
    r.record_with_contacts(1.0, &q, &u, &b.contact).unwrap();
    r.record(2.0, &q, &u).unwrap();
    // A refused frame leaves no marks behind (the time does not increase).
    assert!(matches!(
        r.record_with_contacts(2.0, &q, &u, &b.contact),
        Err(VisualError::NonIncreasingTime { index: 3, .. })
    ));
    let rec = r.finish();
    assert_eq!(rec.contacts(0), Some(&[][..]));
    assert_eq!(rec.contacts(1).map(<[_]>::len), Some(1));
    assert_eq!(rec.contacts(2), Some(&[][..]));
    let scene = Scene::new(&VisualModel::from_model(&b.model), &rec, &View::default()).unwrap();
    for (t, n) in [(0.0, 0), (0.49, 0), (0.5, 1), (1.3, 1), (1.5, 0), (9.0, 0)] {
        assert_eq!(scene.contacts_at(t).len(), n, "t = {t}");
    }
}

/// The JSON the viewer page embeds.
fn embedded_json(html: &str) -> serde_json::Value {
    let start = html.find("id=\"kane-data\">").unwrap() + "id=\"kane-data\">".len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn contacts_of_a_drop_round_trip_through_the_serialized_scene() {
    let b = ball_scene::ball();
    // Dropped from 5 mm, slightly spinning and sliding: flight, then
    // contact (bounces of about 2 ms), over 0.1 s.
    let y0 = [
        0.0,
        0.0,
        R + 5e-3,
        1.0,
        0.0,
        0.0,
        0.0,
        0.3,
        0.1,
        0.0,
        0.0,
        2.0,
        0.5,
    ];
    let mut system = MultibodySystem::new(&b.model);
    let mut stepper = Dopri5::new(y0.len(), Dopri5Options::default()).unwrap();
    let solution = Integrator::new()
        .output(Output::Interval(2e-4))
        .run(&mut system, &mut stepper, 0.0, &y0, 0.1)
        .unwrap();
    let rec = Recording::from_solution_with_contacts(&b.model, &solution, &b.contact).unwrap();
    // The expected contacts: the element's reports at each output state,
    // evaluated through another system's kinematics.
    let mut other = MultibodySystem::new(&b.model);
    let expected: Vec<Vec<_>> = solution
        .iter()
        .map(|(t, y)| {
            b.contact
                .contacts(&other.kinematics(t, y).unwrap())
                .unwrap()
        })
        .collect();
    let touching = expected.iter().filter(|r| !r.is_empty()).count();
    assert!(
        touching > 5 && touching < expected.len() - 5,
        "{touching} of {} frames in contact",
        expected.len()
    );
    let centre = Vector3::new(0.05, -0.02, 0.1);
    let view = View {
        center: ViewCenter::Fixed(centre),
        ..View::default()
    };
    let scene = Scene::new(&VisualModel::from_model(&b.model), &rec, &view).unwrap();
    let html = html_string(&scene, &HtmlOptions::default()).unwrap();
    let data = embedded_json(&html);
    let c = &data["contacts"];
    let (start, p, n, f) = (
        numbers(&c["start"]),
        numbers(&c["p"]),
        numbers(&c["n"]),
        numbers(&c["f"]),
    );
    assert_eq!(start.len(), expected.len());
    // The documented rounding: positions to 10^(⌊log10 R⌋ − 6) m for the
    // scene radius R, normals to 1e-6, forces to 10^(⌊log10 F⌋ − 6) N.
    let half = |step: f64| 0.5 * step * (1.0 + 1e-9);
    let p_tol = half(10f64.powi(scene.radius().log10().floor() as i32 - 6));
    let f_max = expected
        .iter()
        .flatten()
        .map(|r| r.force().norm())
        .fold(0.0, f64::max);
    let f_tol = half(10f64.powi(f_max.log10().floor() as i32 - 6));
    let mut k = 0;
    for (i, reports) in expected.iter().enumerate() {
        assert_eq!(start[i] as usize, k, "frame {i} starts elsewhere");
        for r in reports {
            let at = |v: &[f64]| Vector3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
            assert!(close(&(at(&p) + centre), &r.point, p_tol), "frame {i}");
            assert!(close(&at(&n), &r.normal, half(1e-6)), "frame {i}");
            assert!(close(&at(&f), &r.force(), f_tol), "frame {i}");
            k += 1;
        }
    }
    assert_eq!(k, p.len() / 3);
    assert_eq!(f.len(), p.len());
    // The default arrow scale: the largest force drawn 0.25 R long.
    assert!((scene.force_scale() * f_max - 0.25 * scene.radius()).abs() < 1e-12);
    assert_eq!(c["scale"].as_f64().unwrap(), scene.force_scale());
}

#[test]
fn non_finite_contact_data_is_refused() {
    let b = ball_scene::ball();
    let (q, u) = ball_scene::held();
    let good = ContactMark::new(Vector3::zeros(), Vector3::z(), Vector3::new(0.0, 0.0, 9.81));
    let mut r = Recorder::new(&b.model);
    r.record_with_marks(0.0, &q, &u, &[good]).unwrap();
    for (field, bad) in [
        (
            "point",
            ContactMark {
                point: Vector3::new(f64::NAN, 0.0, 0.0),
                ..good
            },
        ),
        (
            "normal",
            ContactMark {
                normal: Vector3::new(0.0, f64::INFINITY, 0.0),
                ..good
            },
        ),
        (
            "force",
            ContactMark {
                force: Vector3::new(0.0, 0.0, f64::NEG_INFINITY),
                ..good
            },
        ),
    ] {
        let err = r.record_with_marks(1.0, &q, &u, &[good, bad]).unwrap_err();
        assert!(
            matches!(
                err,
                VisualError::NonFiniteContact { frame: 1, contact: 1, field: f } if f == field
            ),
            "{err:?}"
        );
    }
    // Nothing was recorded by the refused calls.
    assert_eq!(r.num_frames(), 1);
    let rec = r.finish();
    assert_eq!(rec.contacts(0).map(<[_]>::len), Some(1));

    // A state whose contact cannot be evaluated is refused too.
    let mut r = Recorder::new(&b.model);
    let mut q_bad = q.clone();
    q_bad[2] = f64::NAN;
    assert!(r.record_with_contacts(0.0, &q_bad, &u, &b.contact).is_err());
    assert_eq!(r.num_frames(), 0);

    for scale in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let view = View {
            contacts: ContactStyle {
                force_scale: Some(scale),
                ..ContactStyle::default()
            },
            ..View::default()
        };
        let err = Scene::new(&VisualModel::from_model(&b.model), &rec, &view).unwrap_err();
        assert!(
            matches!(
                err,
                VisualError::InvalidParameter {
                    name: "force_scale",
                    ..
                }
            ),
            "{scale}: {err:?}"
        );
    }
}

#[cfg(feature = "gif")]
#[test]
fn the_renderer_draws_the_point_and_the_arrow_where_they_project() {
    let (w, h) = (320u32, 240u32);
    let at = |rgb: &[u8], (x, y): (f64, f64)| {
        let i = 3 * (y.round() as usize * w as usize + x.round() as usize);
        [rgb[i], rgb[i + 1], rgb[i + 2]]
    };
    let rgb_of = |c: kane::visual::Color| [c.r, c.g, c.b];
    let near = |x: [u8; 3], y: [u8; 3]| x.iter().zip(y).all(|(p, q)| p.abs_diff(q) <= 2);
    let (scene, p, tip, style) = ball_scene::held_scene(true);
    let (wf, hf) = (f64::from(w), f64::from(h));
    let px = |v: &Vector3<f64>| ball_scene::pixel(scene.camera(), v, wf, hf);
    let (a, b) = (px(&p), px(&tip));
    let along = |s: f64| (a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1));
    // The arrow is long and points up the image (the force leans back
    // along -x, seen from the side).
    assert!((b.0 - a.0).hypot(b.1 - a.1) > 40.0 && b.1 < a.1 - 40.0);
    assert_eq!(scene.contacts_at(0.3).len(), 1);

    let image = kane::visual::render_rgb(&scene, 0.0, w, h).unwrap();
    let force = rgb_of(style.force_color);
    assert!(
        near(at(&image, a), rgb_of(style.point_color)),
        "{:?}",
        at(&image, a)
    );
    for s in [0.3, 0.5, 0.8, 0.97] {
        assert!(
            near(at(&image, along(s)), force),
            "{s}: {:?}",
            at(&image, along(s))
        );
    }
    // Not beyond the tip, nor mirrored below the point.
    for s in [1.15, -0.5] {
        assert!(!near(at(&image, along(s)), force), "{s}");
    }
    // The head is at the tip, not at the point.
    let (head, tail) = ball_scene::beside_arrow(a, b);
    assert!(
        near(at(&image, head), force),
        "{:?} beside the head",
        at(&image, head)
    );
    assert!(!near(at(&image, tail), force), "a head at the tail");
    // Hidden: neither the point's colour nor the arrow's.
    let (hidden, ..) = ball_scene::held_scene(false);
    let image = kane::visual::render_rgb(&hidden, 0.0, w, h).unwrap();
    assert!(!near(at(&image, a), rgb_of(style.point_color)));
    for s in [0.3, 0.5, 0.8] {
        assert!(!near(at(&image, along(s)), force), "{s}");
    }
}
