//! The narrow phase: contact points, normals and penetrations of a pair of
//! placed shapes.
//!
//! For a pair (A, B) each contact is a point `p` (relative to O', m), the
//! unit normal `n` pointing from B into A (the direction of the normal force
//! on A) and the penetration `δ > 0` (m), the overlap of the two shapes
//! along `n`. The point is the midpoint of the two deepest points (A's point
//! deepest inside B and B's deepest inside A), as Drake's point contact
//! places it, so that the force acts at the same place on both bodies.
//!
//! | pair | contacts |
//! |---|---|
//! | sphere–half-space | 1: the sphere's lowest point along the normal |
//! | capsule–half-space | 0 to 2: each end sphere of the capsule |
//! | box–half-space | 0 to 8: each corner below the plane |
//! | sphere–sphere | 1, along the line of centres (coincident centres: along +z of E) |
//! | sphere–capsule, capsule–capsule | 1, spheres at the closest points of the axis segments |
//! | sphere–box | 1, at the box point closest to the centre (centre inside: the nearest face) |
//!
//! Not supported (no contact is produced; [`unsupported`] names them):
//! box–box, box–capsule; half-space–half-space pairs never touch by rule.

use nalgebra::Vector3;

use super::geometry::{Placed, Shape};

/// One contact of a pair (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Touch {
    /// Contact point relative to O', m.
    pub point: Vector3<f64>,
    /// Unit normal from B into A.
    pub normal: Vector3<f64>,
    /// Penetration, m (> 0).
    pub depth: f64,
}

/// Whether the narrow phase has no test for the pair of shapes (in either
/// order): box–box and box–capsule.
pub fn unsupported(a: &Shape, b: &Shape) -> bool {
    matches!(
        (a, b),
        (Shape::Box { .. }, Shape::Box { .. })
            | (Shape::Box { .. }, Shape::Capsule { .. })
            | (Shape::Capsule { .. }, Shape::Box { .. })
    )
}

/// Calls `emit` with each contact of A (shape `sa` at `ga`) and B.
pub(crate) fn collide(
    sa: &Shape,
    ga: &Placed,
    sb: &Shape,
    gb: &Placed,
    emit: &mut dyn FnMut(Touch),
) {
    use Shape::*;
    match (*sa, *sb) {
        (_, HalfSpace) => against_plane(sa, ga, gb, emit),
        (HalfSpace, _) => against_plane(sb, gb, ga, &mut |t| emit(flipped(t))),
        (Sphere { radius: ra }, Sphere { radius: rb }) => {
            spheres(ga.origin, ra, gb.origin, rb).map(&mut *emit);
        }
        (Sphere { radius: ra }, Capsule { .. }) => {
            let (b0, b1, rb) = segment(sb, gb);
            let q = closest_on_segment(&ga.origin, &b0, &b1);
            spheres(ga.origin, ra, q, rb).map(&mut *emit);
        }
        (Capsule { .. }, Sphere { .. }) => {
            collide(sb, gb, sa, ga, &mut |t| emit(flipped(t)));
        }
        (Capsule { .. }, Capsule { .. }) => {
            let (a0, a1, ra) = segment(sa, ga);
            let (b0, b1, rb) = segment(sb, gb);
            let (pa, pb) = closest_between_segments(&a0, &a1, &b0, &b1);
            spheres(pa, ra, pb, rb).map(&mut *emit);
        }
        (Sphere { radius }, Box { half_extents }) => {
            sphere_box(&ga.origin, radius, gb, &half_extents).map(&mut *emit);
        }
        (Box { .. }, Sphere { .. }) => collide(sb, gb, sa, ga, &mut |t| emit(flipped(t))),
        (Box { .. }, Box { .. }) | (Box { .. }, Capsule { .. }) | (Capsule { .. }, Box { .. }) => {}
    }
}

fn flipped(t: Touch) -> Touch {
    Touch {
        normal: -t.normal,
        ..t
    }
}

/// A bounded shape A against the half-space at `plane` (B).
fn against_plane(shape: &Shape, g: &Placed, plane: &Placed, emit: &mut dyn FnMut(Touch)) {
    let n = plane.z_axis();
    let height = |x: &Vector3<f64>| (x - plane.origin).dot(&n);
    // A point of A at `x` that lies `below` the plane by the shape's
    // rounding radius `r`: penetration δ = r − height; B's deepest point is
    // on the plane, A's at x − r n: their midpoint is x − (r − δ/2) n.
    let mut rounded = |x: Vector3<f64>, r: f64| {
        let depth = r - height(&x);
        if depth > 0.0 {
            emit(Touch {
                point: x - n * (r - 0.5 * depth),
                normal: n,
                depth,
            });
        }
    };
    match *shape {
        Shape::Sphere { radius } => rounded(g.origin, radius),
        Shape::Capsule {
            radius,
            half_length,
        } => {
            let axis = g.z_axis() * half_length;
            rounded(g.origin + axis, radius);
            if half_length > 0.0 {
                rounded(g.origin - axis, radius);
            }
        }
        Shape::Box { half_extents } => {
            for corner in 0..8 {
                let sign = |bit: usize| if corner & bit == 0 { -1.0 } else { 1.0 };
                let local = Vector3::new(
                    sign(1) * half_extents.x,
                    sign(2) * half_extents.y,
                    sign(4) * half_extents.z,
                );
                rounded(g.origin + g.rotation * local, 0.0);
            }
        }
        Shape::HalfSpace => {}
    }
}

/// The contact of a sphere (ca, ra) as A with a sphere (cb, rb) as B.
fn spheres(ca: Vector3<f64>, ra: f64, cb: Vector3<f64>, rb: f64) -> Option<Touch> {
    let d = ca - cb;
    let dist = d.norm();
    let depth = ra + rb - dist;
    if depth.is_nan() || depth <= 0.0 {
        return None;
    }
    // Coincident centres have no line of centres: the documented rule is
    // to push A along +z of E.
    let normal = if dist > 0.0 { d / dist } else { Vector3::z() };
    let deepest_a = ca - normal * ra;
    let deepest_b = cb + normal * rb;
    Some(Touch {
        point: 0.5 * (deepest_a + deepest_b),
        normal,
        depth,
    })
}

/// The axis segment's ends (relative to O') and the radius of a sphere or
/// capsule.
fn segment(shape: &Shape, g: &Placed) -> (Vector3<f64>, Vector3<f64>, f64) {
    match *shape {
        Shape::Capsule {
            radius,
            half_length,
        } => {
            let axis = g.z_axis() * half_length;
            (g.origin - axis, g.origin + axis, radius)
        }
        Shape::Sphere { radius } => (g.origin, g.origin, radius),
        // Only spheres and capsules are passed here.
        Shape::Box { .. } | Shape::HalfSpace => (g.origin, g.origin, 0.0),
    }
}

/// The point of the segment [a, b] closest to `p`.
pub(crate) fn closest_on_segment(
    p: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
) -> Vector3<f64> {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 <= 0.0 {
        return *a;
    }
    let s = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    a + ab * s
}

/// The closest points of the segments [p0, p1] and [q0, q1] (Ericson,
/// Real-Time Collision Detection, 5.1.9; parallel segments: the first
/// segment's start projected, clamped).
pub(crate) fn closest_between_segments(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    if a <= 0.0 && e <= 0.0 {
        return (*p0, *q0);
    }
    if a <= 0.0 {
        return (*p0, q0 + d2 * (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(&r);
    if e <= 0.0 {
        return (p0 + d1 * (-c / a).clamp(0.0, 1.0), *q0);
    }
    let b = d1.dot(&d2);
    let denom = a * e - b * b;
    // Parallel (or nearly): any s works; take s = 0 and let t follow.
    let mut s = if denom > 1e-12 * a * e {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    (p0 + d1 * s, q0 + d2 * t)
}

/// A sphere (centre `c`, radius `r`) as A against a box (B, placed at `g`).
fn sphere_box(c: &Vector3<f64>, r: f64, g: &Placed, h: &Vector3<f64>) -> Option<Touch> {
    let local = g.rotation.transpose() * (c - g.origin);
    let clamped = Vector3::new(
        local.x.clamp(-h.x, h.x),
        local.y.clamp(-h.y, h.y),
        local.z.clamp(-h.z, h.z),
    );
    let diff = local - clamped;
    let dist = diff.norm();
    let (normal_local, surface_local, depth) = if dist > 0.0 {
        (diff / dist, clamped, r - dist)
    } else {
        // The centre is inside the box: leave through the nearest face.
        let gap = h - local.abs();
        let i = gap.imin();
        let sign = if local[i] < 0.0 { -1.0 } else { 1.0 };
        let mut n = Vector3::zeros();
        n[i] = sign;
        let mut surface = local;
        surface[i] = sign * h[i];
        (n, surface, r + gap[i])
    };
    if depth.is_nan() || depth <= 0.0 {
        return None;
    }
    let normal = g.rotation * normal_local;
    let surface = g.origin + g.rotation * surface_local;
    let deepest_a = c - normal * r;
    Some(Touch {
        point: 0.5 * (deepest_a + surface),
        normal,
        depth,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    fn at(x: f64, y: f64, z: f64) -> Placed {
        Placed {
            rotation: Matrix3::identity(),
            origin: Vector3::new(x, y, z),
        }
    }

    fn all(sa: &Shape, ga: &Placed, sb: &Shape, gb: &Placed) -> Vec<Touch> {
        let mut v = Vec::new();
        collide(sa, ga, sb, gb, &mut |t| v.push(t));
        v
    }

    #[test]
    fn sphere_on_plane_midpoint_and_depth() {
        let t = all(
            &Shape::Sphere { radius: 0.5 },
            &at(1.0, 2.0, 0.4),
            &Shape::HalfSpace,
            &Placed::IDENTITY,
        );
        assert_eq!(t.len(), 1);
        assert!((t[0].depth - 0.1).abs() < 1e-15);
        assert_eq!(t[0].normal, Vector3::z());
        // Midpoint of the sphere's lowest point (z = −0.1) and the plane.
        assert!((t[0].point - Vector3::new(1.0, 2.0, -0.05)).norm() < 1e-15);
        // Plane as A: the normal points from the sphere into the plane.
        let t = all(
            &Shape::HalfSpace,
            &Placed::IDENTITY,
            &Shape::Sphere { radius: 0.5 },
            &at(1.0, 2.0, 0.4),
        );
        assert_eq!(t[0].normal, -Vector3::z());
    }

    #[test]
    fn box_corners_below_the_plane() {
        let b = Shape::Box {
            half_extents: Vector3::new(0.1, 0.2, 0.3),
        };
        let t = all(
            &b,
            &at(0.0, 0.0, 0.29),
            &Shape::HalfSpace,
            &Placed::IDENTITY,
        );
        assert_eq!(t.len(), 4);
        for c in &t {
            assert!((c.depth - 0.01).abs() < 1e-15);
            assert!((c.point.x.abs() - 0.1).abs() < 1e-15 && (c.point.y.abs() - 0.2).abs() < 1e-15);
        }
    }

    #[test]
    fn capsule_lying_on_the_plane_touches_at_both_ends() {
        let tilt = Placed {
            rotation: *nalgebra::Rotation3::from_axis_angle(
                &Vector3::x_axis(),
                0.5 * std::f64::consts::PI,
            )
            .matrix(),
            origin: Vector3::new(0.0, 0.0, 0.09),
        };
        let t = all(
            &Shape::Capsule {
                radius: 0.1,
                half_length: 0.5,
            },
            &tilt,
            &Shape::HalfSpace,
            &Placed::IDENTITY,
        );
        assert_eq!(t.len(), 2);
        assert!((t[0].point.y + t[1].point.y).abs() < 1e-14);
        assert!((t[0].point.y.abs() - 0.5).abs() < 1e-14);
    }

    #[test]
    fn sphere_against_box_face_edge_and_inside() {
        let b = Shape::Box {
            half_extents: Vector3::new(1.0, 1.0, 1.0),
        };
        let s = Shape::Sphere { radius: 0.5 };
        let face = all(&s, &at(1.4, 0.0, 0.0), &b, &at(0.0, 0.0, 0.0));
        assert!((face[0].depth - 0.1).abs() < 1e-15 && face[0].normal == Vector3::x());
        let edge = all(&s, &at(1.3, 1.3, 0.0), &b, &at(0.0, 0.0, 0.0));
        let d = 0.5 - (0.18f64).sqrt();
        assert!((edge[0].depth - d).abs() < 1e-15);
        let inside = all(&s, &at(0.0, 0.0, -0.8), &b, &at(0.0, 0.0, 0.0));
        assert!((inside[0].depth - 0.7).abs() < 1e-15 && inside[0].normal == -Vector3::z());
    }

    #[test]
    fn crossed_capsules_touch_at_their_axes_crossing() {
        let c = Shape::Capsule {
            radius: 0.1,
            half_length: 1.0,
        };
        let along_x = Placed {
            rotation: *nalgebra::Rotation3::from_axis_angle(
                &Vector3::y_axis(),
                0.5 * std::f64::consts::PI,
            )
            .matrix(),
            origin: Vector3::new(0.0, 0.0, 0.15),
        };
        let t = all(&c, &along_x, &c, &at(0.3, 0.15, 0.0));
        // A's axis is the x axis lifted to z = 0.15, B's the z axis through
        // (0.3, 0.15): closest points (0.3, 0, 0.15) and (0.3, 0.15, 0.15),
        // 0.15 apart, so δ = 0.2 − 0.15 along −y (from B into A).
        assert_eq!(t.len(), 1);
        assert!((t[0].depth - 0.05).abs() < 1e-15);
        assert!((t[0].normal + Vector3::y()).norm() < 1e-15);
        assert!((t[0].point - Vector3::new(0.3, 0.075, 0.15)).norm() < 1e-15);
        assert!(unsupported(
            &Shape::Box {
                half_extents: Vector3::repeat(1.0)
            },
            &c
        ));
    }
}
