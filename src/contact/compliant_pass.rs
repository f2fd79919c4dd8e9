//! One evaluation of compliant contact: place the geometries, find the
//! contacts (broad and narrow phase), compute their forces, and add them
//! into the force accumulator.

use nalgebra::Vector3;

use super::compliant::{ContactReport, Inner, Scratch};
use super::geometry::{Placed, bounding_box};
use super::geometry_pairs::{Touch, collide};
use crate::model::force::ForceAccumulator;
use crate::model::view::Kinematics;
use crate::model::{EvalError, Parent};
use crate::spatial::Force;

/// Fills `s.reports` with the contacts at `kin` and their forces.
pub(crate) fn detect(
    inner: &Inner,
    kin: &Kinematics<'_>,
    s: &mut Scratch,
) -> Result<(), EvalError> {
    let model = kin.model;
    let buf = kin.buf;
    for (i, g) in inner.geometries.iter().enumerate() {
        let (rotation, translation) = (
            g.pose().rotation.to_rotation_matrix(),
            g.pose().translation.vector,
        );
        let (placed, body) = match g.parent() {
            Parent::Ground => (
                Placed {
                    rotation: *rotation.matrix(),
                    origin: translation - buf.origin,
                },
                None,
            ),
            Parent::Body(id) => {
                let k = model.check_body(id)?;
                (
                    Placed {
                        rotation: buf.rotation[k] * rotation.matrix(),
                        origin: buf.position[k] + buf.rotation[k] * translation,
                    },
                    Some(k),
                )
            }
        };
        s.placed[i] = placed;
        s.body[i] = body;
    }
    for &i in &inner.bounded {
        let i = i as usize;
        if let Some(b) = bounding_box(inner.geometries[i].shape(), &s.placed[i]) {
            s.boxes[i] = b;
        }
    }
    s.reports.clear();
    let parents = &model.topology.parent;
    let skip = |body: &[Option<usize>], a: usize, b: usize| -> bool {
        match (body[a], body[b]) {
            (None, None) => true,
            (Some(x), Some(y)) => {
                x == y
                    || (!inner.options.adjacent_bodies
                        && (parents[x] == Some(y) || parents[y] == Some(x)))
            }
            _ => false,
        }
    };
    let Scratch {
        placed,
        body,
        boxes,
        sweep,
        reports,
    } = s;
    let mut contact = |a: usize, b: usize, t: Touch| {
        reports.push(report(inner, kin, body, a, b, &t));
    };
    // Every half-space against every bounded geometry (A: the bounded one).
    for &p in &inner.planes {
        let p = p as usize;
        for &g in &inner.bounded {
            let g = g as usize;
            if skip(body, g, p) {
                continue;
            }
            let (sg, sp) = (inner.geometries[g].shape(), inner.geometries[p].shape());
            collide(sg, &placed[g], sp, &placed[p], &mut |t| contact(g, p, t));
        }
    }
    sweep.candidates(boxes, |a, b| {
        if skip(body, a, b) {
            return;
        }
        let (sa, sb) = (inner.geometries[a].shape(), inner.geometries[b].shape());
        collide(sa, &placed[a], sb, &placed[b], &mut |t| contact(a, b, t));
    });
    Ok(())
}

/// The velocity of the point `p` (relative to O') of body `k`, or zero on
/// the ground.
fn point_velocity(kin: &Kinematics<'_>, k: Option<usize>, p: &Vector3<f64>) -> Vector3<f64> {
    match k {
        Some(k) => kin.buf.twist[k].velocity_at(p),
        None => Vector3::zeros(),
    }
}

/// The contact `t` of geometries `a` and `b` with its forces.
fn report(
    inner: &Inner,
    kin: &Kinematics<'_>,
    body: &[Option<usize>],
    a: usize,
    b: usize,
    t: &Touch,
) -> ContactReport {
    let v = point_velocity(kin, body[a], &t.point) - point_velocity(kin, body[b], &t.point);
    let vn = v.dot(&t.normal);
    let slip = v - t.normal * vn;
    let rate = -vn;
    let normal_force = inner.normal.normal_force(t.depth, rate);
    let friction_force = inner.friction.force(normal_force, &slip);
    ContactReport {
        geometry_a: a,
        geometry_b: b,
        body_a: inner.geometries[a].parent(),
        body_b: inner.geometries[b].parent(),
        point: t.point + kin.buf.origin,
        normal: t.normal,
        penetration: t.depth,
        penetration_rate: rate,
        normal_force,
        friction_force,
        slip_velocity: slip,
    }
}

/// Adds each contact's force on A and its opposite on B at the contact
/// point into `forces`.
pub(crate) fn apply(s: &Scratch, forces: &mut ForceAccumulator<'_>) {
    let origin = forces.kin.buf.origin;
    for r in &s.reports {
        let f = r.force();
        let p = r.point - origin;
        if let Some(k) = s.body[r.geometry_a] {
            forces.wrenches[k] += Force::at_point(f, &p);
        }
        if let Some(k) = s.body[r.geometry_b] {
            forces.wrenches[k] += Force::at_point(-f, &p);
        }
    }
}
