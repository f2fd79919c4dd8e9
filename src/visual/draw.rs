//! The draw list of one frame: flat-shaded faces, lines and discs sorted far
//! to near (painter's algorithm), as the HTML viewer's script builds it.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Vector3};

use super::model::{Color, Geometry, Visual};
use super::recording::blend;
use super::scene::{Camera, Scene};

/// One thing to draw, in pixels.
#[derive(Debug, Clone)]
pub(crate) enum Primitive {
    /// A filled convex polygon with an optional outline.
    Polygon {
        points: Vec<(f64, f64)>,
        fill: Color,
        stroke: Option<Color>,
    },
    /// A line segment of this width.
    Line {
        a: (f64, f64),
        b: (f64, f64),
        width: f64,
        color: Color,
    },
    /// A filled disc with an outline.
    Disc {
        center: (f64, f64),
        radius: f64,
        fill: Color,
        stroke: Color,
    },
}

/// Colours of E's x, y, z axes.
pub(crate) const AXIS_COLORS: [Color; 3] = [
    Color::rgb(0xd6, 0x27, 0x28),
    Color::rgb(0x2c, 0xa0, 0x2c),
    Color::rgb(0x1f, 0x77, 0xb4),
];

/// Camera quantities of one image.
struct View {
    camera: Camera,
    eye: Vector3<f64>,
    light: Vector3<f64>,
    focal: f64,
    width: f64,
    height: f64,
}

impl View {
    fn new(camera: &Camera, width: f64, height: f64) -> View {
        let [eye, r, u, f] = camera.basis();
        let light = (r * -0.4 + u * 0.6 + f * -0.7).normalize();
        View {
            camera: *camera,
            eye,
            light,
            focal: 0.5 * height / (0.5 * camera.fov_y).tan(),
            width,
            height,
        }
    }

    fn project(&self, p: &Vector3<f64>) -> Option<(f64, f64, f64)> {
        self.camera.project(p, self.width, self.height)
    }

    fn lit(&self, n: &Vector3<f64>) -> f64 {
        0.45 + 0.55 * n.dot(&self.light).max(0.0)
    }
}

/// `color` scaled by `k`, each channel rounded and clamped to 255.
pub(crate) fn shade(color: Color, k: f64) -> Color {
    let c = |x: u8| (f64::from(x) * k).round().min(255.0) as u8;
    Color::rgb(c(color.r), c(color.g), c(color.b))
}

/// The trail up to time `t` (pixels; `None` entries break the path) and the
/// frame's primitives, far first.
pub(crate) fn frame(
    scene: &Scene,
    t: f64,
    width: f64,
    height: f64,
) -> (Vec<Option<(f64, f64)>>, Vec<Primitive>) {
    let view = View::new(&scene.camera, width, height);
    let (i, j, s) = scene.bracket(t);
    let mut trail = Vec::new();
    if let Some((points, _)) = &scene.trail {
        let current = points[i] * (1.0 - s) + points[j] * s;
        trail.extend(
            points[..=i]
                .iter()
                .chain(std::iter::once(&current))
                .map(|p| view.project(p).map(|(x, y, _)| (x, y))),
        );
    }
    let mut prims: Vec<(f64, Primitive)> = Vec::new();
    if scene.axes_length > 0.0 {
        for (a, color) in AXIS_COLORS.iter().enumerate() {
            let mut e = Vector3::zeros();
            e[a] = scene.axes_length;
            line(&view, &mut prims, &Vector3::zeros(), &e, 2.0, *color);
        }
    }
    let nb = scene.names.len();
    for (k, visuals) in scene.visuals.iter().enumerate() {
        let pose = blend(&scene.poses[i * nb + k], &scene.poses[j * nb + k], s);
        for v in visuals {
            visual(&view, &mut prims, &(pose * v.placement), v);
        }
    }
    // Far first; the sort is stable, so equal depths keep the build order
    // (as JavaScript's Array.prototype.sort does).
    prims.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out: Vec<Primitive> = prims.into_iter().map(|(_, p)| p).collect();
    if scene.contact_style.show {
        contact_overlay(&view, scene, t, &mut out);
    }
    (trail, out)
}

/// Radius of a contact point's disc, pixels.
pub(crate) const CONTACT_MARKER_RADIUS: f64 = 4.0;
/// Width of a force arrow's shaft, pixels.
pub(crate) const ARROW_WIDTH: f64 = 2.0;
/// Longest arrow head, pixels (at most 40 % of the arrow's length).
pub(crate) const ARROW_HEAD: f64 = 10.0;

/// The contacts of the frame nearest `t`, drawn over the bodies: for each,
/// the force arrow (a shaft and a triangular head in screen space), then
/// the point's disc.
fn contact_overlay(view: &View, scene: &Scene, t: f64, out: &mut Vec<Primitive>) {
    let style = &scene.contact_style;
    let contacts = scene.contacts_at(t);
    for c in contacts {
        let tip = c.point + c.force * scene.force_scale;
        if let Some((a, b)) = view.project(&c.point).zip(view.project(&tip)) {
            out.extend(
                arrow((a.0, a.1), (b.0, b.1), style.force_color)
                    .into_iter()
                    .flatten(),
            );
        }
    }
    for c in contacts {
        if let Some((x, y, _)) = view.project(&c.point) {
            out.push(Primitive::Disc {
                center: (x, y),
                radius: CONTACT_MARKER_RADIUS,
                fill: style.point_color,
                stroke: style.point_color,
            });
        }
    }
}

/// An arrow from `a` to `b` (pixels): a shaft to the head's base and a
/// head of length `h = min(ARROW_HEAD, 0.4 |b − a|)` and half-width `h/2`;
/// nothing if shorter than a pixel.
pub(crate) fn arrow(a: (f64, f64), b: (f64, f64), color: Color) -> Option<[Primitive; 2]> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.hypot(dy);
    // A NaN length (a point at infinity) draws nothing too.
    if len.is_nan() || len < 1.0 {
        return None;
    }
    let (ux, uy) = (dx / len, dy / len);
    let head = ARROW_HEAD.min(0.4 * len);
    let base = (b.0 - head * ux, b.1 - head * uy);
    let (px, py) = (-uy * 0.5 * head, ux * 0.5 * head);
    Some([
        Primitive::Line {
            a,
            b: base,
            width: ARROW_WIDTH,
            color,
        },
        Primitive::Polygon {
            points: vec![b, (base.0 + px, base.1 + py), (base.0 - px, base.1 - py)],
            fill: color,
            stroke: None,
        },
    ])
}

fn apply(t: &Isometry3<f64>, x: Vector3<f64>) -> Vector3<f64> {
    (t * Point3::from(x)).coords
}

fn polygon(
    view: &View,
    out: &mut Vec<(f64, Primitive)>,
    points: &[Vector3<f64>],
    normal: &Vector3<f64>,
    centre: &Vector3<f64>,
    color: Color,
    outline: bool,
) {
    if normal.dot(&(view.eye - centre)) <= 0.0 {
        return; // facing away
    }
    let Some((_, _, depth)) = view.project(centre) else {
        return;
    };
    let Some(xy) = points
        .iter()
        .map(|p| view.project(p).map(|(x, y, _)| (x, y)))
        .collect::<Option<Vec<_>>>()
    else {
        return;
    };
    let k = view.lit(normal);
    out.push((
        depth,
        Primitive::Polygon {
            points: xy,
            fill: shade(color, k),
            stroke: outline.then(|| shade(color, 0.6 * k)),
        },
    ));
}

fn line(
    view: &View,
    out: &mut Vec<(f64, Primitive)>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    width: f64,
    color: Color,
) {
    let (Some(pa), Some(pb), Some(pm)) = (
        view.project(a),
        view.project(b),
        view.project(&((a + b) * 0.5)),
    ) else {
        return;
    };
    out.push((
        pm.2,
        Primitive::Line {
            a: (pa.0, pa.1),
            b: (pb.0, pb.1),
            width,
            color,
        },
    ));
}

fn visual(view: &View, out: &mut Vec<(f64, Primitive)>, t: &Isometry3<f64>, v: &Visual) {
    match v.geometry {
        Geometry::Box { size } => {
            let h = size * 0.5;
            for a in 0..3 {
                let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                for sg in [-1.0, 1.0] {
                    let pts: Vec<Vector3<f64>> =
                        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                            .iter()
                            .map(|&(e0, e1)| {
                                let mut x = Vector3::zeros();
                                x[a] = sg * h[a];
                                x[b] = e0 * h[b];
                                x[c] = e1 * h[c];
                                apply(t, x)
                            })
                            .collect();
                    let mut n = Vector3::zeros();
                    n[a] = sg;
                    let mut centre = Vector3::zeros();
                    centre[a] = sg * h[a];
                    polygon(
                        view,
                        out,
                        &pts,
                        &(t.rotation * n),
                        &apply(t, centre),
                        v.color,
                        true,
                    );
                }
            }
        }
        Geometry::Cylinder { radius, length } => {
            const N: usize = 24;
            let hl = 0.5 * length;
            let ring: Vec<(f64, f64)> = (0..N)
                .map(|m| {
                    let a = 2.0 * PI * m as f64 / N as f64;
                    (radius * a.cos(), radius * a.sin())
                })
                .collect();
            let rc = radius * (PI / N as f64).cos();
            for m in 0..N {
                let (p, q) = (ring[m], ring[(m + 1) % N]);
                let a = 2.0 * PI * (m as f64 + 0.5) / N as f64;
                let pts = [
                    Vector3::new(p.0, p.1, -hl),
                    Vector3::new(q.0, q.1, -hl),
                    Vector3::new(q.0, q.1, hl),
                    Vector3::new(p.0, p.1, hl),
                ]
                .map(|x| apply(t, x));
                let n = t.rotation * Vector3::new(a.cos(), a.sin(), 0.0);
                let centre = apply(t, Vector3::new(rc * a.cos(), rc * a.sin(), 0.0));
                polygon(view, out, &pts, &n, &centre, v.color, false);
            }
            for sg in [-1.0, 1.0] {
                let pts: Vec<Vector3<f64>> = ring
                    .iter()
                    .map(|p| apply(t, Vector3::new(p.0, p.1, sg * hl)))
                    .collect();
                let n = t.rotation * Vector3::new(0.0, 0.0, sg);
                polygon(
                    view,
                    out,
                    &pts,
                    &n,
                    &apply(t, Vector3::new(0.0, 0.0, sg * hl)),
                    v.color,
                    true,
                );
            }
        }
        Geometry::Rod { length, radius } => {
            let a = apply(t, Vector3::new(0.0, 0.0, -0.5 * length));
            let b = apply(t, Vector3::new(0.0, 0.0, 0.5 * length));
            let Some((_, _, depth)) = view.project(&t.translation.vector) else {
                return;
            };
            let width = (2.0 * radius * view.focal / depth).max(1.5);
            line(view, out, &a, &b, width, shade(v.color, 0.85));
        }
        Geometry::Sphere { radius } => {
            let Some((x, y, depth)) = view.project(&t.translation.vector) else {
                return;
            };
            // Sorted by its nearest point, so that a rod ending at its centre
            // is drawn under it.
            out.push((
                depth - radius,
                Primitive::Disc {
                    center: (x, y),
                    radius: view.focal * radius / depth,
                    fill: shade(v.color, 0.9),
                    stroke: shade(v.color, 0.6),
                },
            ));
        }
    }
}
