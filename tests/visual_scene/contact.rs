//! A ball on the ground plane with compliant contact, for the contact
//! drawing tests: held at a known penetration and slip, so that its single
//! contact has a closed form, or dropped and integrated.

use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb};
use kane::visual::{
    Camera, ContactStyle, Recorder, Recording, Scene, View, ViewCenter, VisualModel,
};
use kane::{Body, BodyId, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::Vector3;

/// Radius, m; mass, kg.
pub const R: f64 = 0.1;
pub const M: f64 = 1.0;
/// Hunt–Crossley stiffness (N/m^1.5), exponent, dissipation (s/m).
pub const K: f64 = 1e6;
pub const N: f64 = 1.5;
pub const C: f64 = 0.5;
/// Friction coefficient and transition speed, m/s.
pub const MU: f64 = 0.5;
pub const VS: f64 = 1e-3;
/// The held state: penetration, m; the centre's horizontal place, m; the
/// sliding speed along x, m/s.
pub const DEPTH: f64 = 1e-3;
pub const X: f64 = 0.2;
pub const Y: f64 = -0.1;
pub const SLIDE: f64 = 0.5;

pub struct Ball {
    pub model: Model,
    pub ball: BodyId,
    pub contact: CompliantContact,
}

pub fn ball() -> Ball {
    let mut b = ModelBuilder::new();
    let ball = b
        .add_body(
            Body::sphere("ball", M, R).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let contact = CompliantContact::new(
        vec![
            ContactGeometry::ground_plane("ground", 0.0).unwrap(),
            ContactGeometry::sphere("ball", ball.into(), Vector3::zeros(), R).unwrap(),
        ],
        HuntCrossley::new(K, N, C).unwrap(),
        RegularizedCoulomb::new(MU, VS).unwrap(),
    )
    .unwrap();
    b.add_force(contact.clone());
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    Ball {
        model: b.build().unwrap(),
        ball,
        contact,
    }
}

/// The held state `(q, u)`: centre at (X, Y, R − DEPTH), no rotation,
/// sliding along x at SLIDE without spin.
pub fn held() -> (Vec<f64>, Vec<f64>) {
    (
        vec![X, Y, R - DEPTH, 1.0, 0.0, 0.0, 0.0],
        vec![SLIDE, 0.0, 0.0, 0.0, 0.0, 0.0],
    )
}

/// The held state's contact in closed form: the point midway between the
/// sphere's lowest point and the plane, (X, Y, −DEPTH/2); the normal +z;
/// the force on the ball `k δⁿ ẑ − μ k δⁿ v/√(v² + v_s²) x̂` (no
/// penetration rate).
pub fn held_contact() -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let fn_ = K * DEPTH.powf(N);
    let ft = -MU * fn_ * SLIDE / (SLIDE * SLIDE + VS * VS).sqrt();
    (
        Vector3::new(X, Y, -0.5 * DEPTH),
        Vector3::z(),
        Vector3::new(ft, 0.0, fn_),
    )
}

/// The held state recorded at t = 0 and t = 1 with its contacts.
pub fn held_recording(b: &Ball) -> Recording {
    let (q, u) = held();
    let mut r = Recorder::new(&b.model);
    for t in [0.0, 1.0] {
        r.record_with_contacts(t, &q, &u, &b.contact).unwrap();
    }
    r.finish()
}

/// The camera's documented projection, written out here: eye at
/// `d (cos e cos a, cos e sin a, sin e)`, `f` towards the centre,
/// `r = f × z / |f × z|`, `u = r × f`, pixel `(W/2 + F rel·r / rel·f,
/// H/2 − F rel·u / rel·f)` with `F = (H/2) / tan(fov/2)`.
pub fn pixel(camera: &Camera, p: &Vector3<f64>, w: f64, h: f64) -> (f64, f64) {
    let (a, e) = (camera.azimuth, camera.elevation);
    let back = Vector3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin());
    let f = -back;
    let r = f.cross(&Vector3::z()).normalize();
    let u = r.cross(&f);
    let rel = p - back * camera.distance;
    let focal = 0.5 * h / (0.5 * camera.fov_y).tan();
    (
        0.5 * w + focal * rel.dot(&r) / rel.dot(&f),
        0.5 * h - focal * rel.dot(&u) / rel.dot(&f),
    )
}

/// The held ball seen from the side, its contact's force drawn 0.3 m long.
pub fn held_scene(show: bool) -> (Scene, Vector3<f64>, Vector3<f64>, ContactStyle) {
    let b = ball();
    let rec = held_recording(&b);
    let centre = Vector3::new(X, Y, R - DEPTH);
    let (point, _, force) = held_contact();
    let style = ContactStyle {
        show,
        force_scale: Some(0.3 / force.norm()),
        ..ContactStyle::default()
    };
    let view = View {
        center: ViewCenter::Fixed(centre),
        camera: Some(Camera {
            azimuth: (-80f64).to_radians(),
            elevation: 15f64.to_radians(),
            distance: 1.5,
            fov_y: 40f64.to_radians(),
        }),
        inertial_axes: false,
        contacts: style,
        ..View::default()
    };
    let scene = Scene::new(&VisualModel::from_model(&b.model), &rec, &view).unwrap();
    // The point and the arrow's tip relative to the view centre.
    let p = point - centre;
    (scene, p, p + force * 0.3 / force.norm(), style)
}

/// Pixels beside the arrow from `a` to `b`, 2.5 px off its axis and 7 px
/// from an end: `(head, tail)`. The head (10 px long, 5 px half-width at
/// its base) covers the first; only the 2-px shaft passes the second.
pub fn beside_arrow(a: (f64, f64), b: (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let len = (b.0 - a.0).hypot(b.1 - a.1);
    let (ux, uy) = ((b.0 - a.0) / len, (b.1 - a.1) / len);
    let (px, py) = (-uy * 2.5, ux * 2.5);
    (
        (b.0 - 7.0 * ux + px, b.1 - 7.0 * uy + py),
        (a.0 + 7.0 * ux + px, a.1 + 7.0 * uy + py),
    )
}
