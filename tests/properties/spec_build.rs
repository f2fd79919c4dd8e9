//! The translation of a [`SystemSpec`] into a [`Model`] and an initial state.

use super::*;

pub fn v3(a: V3) -> Vector3<f64> {
    Vector3::from(a.0)
}

pub fn rotvec(a: V3) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(v3(a))
}

/// A unit axis from a raw vector; short vectors (what shrinking produces)
/// become `z`.
pub fn unit_axis(a: V3) -> Vector3<f64> {
    let v = v3(a);
    if v.norm() < 0.1 {
        Vector3::z()
    } else {
        v.normalize()
    }
}

/// A unit vector perpendicular to the unit vector `a`, as close to `d` as
/// possible (any perpendicular if `d` is nearly parallel to `a`).
fn perpendicular(a: &Vector3<f64>, d: &Vector3<f64>) -> Vector3<f64> {
    let p = d - a * a.dot(d);
    if p.norm() > 0.1 * d.norm().max(1e-3) && p.norm() > 1e-3 {
        return p.normalize();
    }
    let e = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    (e - a * a.dot(&e)).normalize()
}

/// Where a body sits, for the choice of its rod geometry.
enum Mount {
    /// On a revolute joint with this hinge axis in body components.
    Hinge(Vector3<f64>),
    /// On a joint whose rotations include every direction (free root,
    /// spherical): rods get a thin radius.
    Ball,
    /// Prismatic or fixed: a true rod is fine.
    Other,
}

fn make_body(name: &str, spec: &MassSpec, mount: Mount) -> Body {
    let com = v3(spec.com);
    let m = spec.mass;
    let body = match &spec.shape {
        Shape::Solid {
            second_moments: s,
            principal_axes,
        } => {
            let r = rotvec(*principal_axes).to_rotation_matrix();
            let [sx, sy, sz] = s.0;
            let d = Vector3::new(sy + sz, sx + sz, sx + sy) * m;
            let i: Matrix3<f64> = r.matrix() * Matrix3::from_diagonal(&d) * r.matrix().transpose();
            // Exactly symmetric (round-off in the product is not).
            Body::new(name, m, Vector3::zeros(), (i + i.transpose()) * 0.5)
        }
        Shape::Rod { length, direction } => {
            let dir = unit_axis(*direction);
            match mount {
                Mount::Hinge(axis) => {
                    Body::slender_rod(name, m, *length, perpendicular(&axis, &dir))
                }
                Mount::Ball => Body::solid_cylinder(name, m, 0.05 * length, *length, dir),
                Mount::Other => Body::slender_rod(name, m, *length, dir),
            }
        }
    };
    body.and_then(|b| b.with_center_of_mass(com))
        .unwrap_or_else(|e| panic!("strategy produced an invalid body {name}: {e}"))
}

fn make_motion(spec: &MotionSpec) -> Arc<dyn PrescribedMotion> {
    let mut parts: Vec<Arc<dyn PrescribedMotion>> = vec![Arc::new(Polynomial {
        coefficients: spec.polynomial.clone(),
    })];
    for w in &spec.waves {
        parts.push(Arc::new(Sinusoid {
            amplitude: w.amplitude,
            angular_frequency: w.angular_frequency,
            phase: w.phase,
            offset: 0.0,
        }));
    }
    Arc::new(Sum(parts))
}

/// Wraps an `Arc<dyn PrescribedMotion>` for [`Joint::prescribed`].
#[derive(Debug)]
struct Shared(Arc<dyn PrescribedMotion>);

impl PrescribedMotion for Shared {
    fn sample(&self, t: f64) -> kane::motion::MotionSample {
        self.0.sample(t)
    }

    fn jerk(&self, t: f64) -> Option<f64> {
        self.0.jerk(t)
    }

    fn closed_form(&self) -> Option<kane::motion::MotionForm> {
        self.0.closed_form()
    }
}

/// A body ready for the builder: the body, its parent (index into the
/// built model), its joint, and its initial (q, u) entries.
pub struct Part {
    pub body: Body,
    pub parent: Option<usize>,
    pub joint: Joint,
    pub q: Vec<f64>,
    pub u: Vec<f64>,
}

fn quaternion_entries(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// The parts of a description, body by body (index = body index).
pub fn parts(spec: &SystemSpec) -> Vec<Part> {
    let mut out = Vec::with_capacity(spec.num_bodies());
    let r = &spec.root;
    let mut q0 = r.position.0.to_vec();
    q0.extend(quaternion_entries(&rotvec(r.attitude)));
    let mut u0 = r.velocity.0.to_vec();
    u0.extend(r.angular_velocity.0);
    out.push(Part {
        body: make_body("b0", &r.body, Mount::Ball),
        parent: None,
        joint: Joint::free("j0"),
        q: q0,
        u: u0,
    });
    for (i, l) in spec.links.iter().enumerate() {
        let k = i + 1;
        let name = format!("j{k}");
        let child = l.child_placement.isometry();
        let (joint, mount, q, u) = match &l.joint {
            JointSpec::Revolute { axis, drive } => {
                let a = unit_axis(*axis);
                // The hinge axis in body components: body = child⁻¹ · joint.
                let a_body = child.rotation.inverse() * a;
                let j = Joint::revolute(name, a);
                let (j, q, u) = with_drive(j, drive);
                (j, Mount::Hinge(a_body), q, u)
            }
            JointSpec::Prismatic { axis, drive } => {
                let (j, q, u) = with_drive(Joint::prismatic(name, unit_axis(*axis)), drive);
                (j, Mount::Other, q, u)
            }
            JointSpec::Spherical {
                attitude,
                angular_velocity,
            } => (
                Joint::spherical(name),
                Mount::Ball,
                quaternion_entries(&rotvec(*attitude)).to_vec(),
                angular_velocity.0.to_vec(),
            ),
            JointSpec::Fixed => (Joint::fixed(name), Mount::Other, vec![], vec![]),
        };
        out.push(Part {
            body: make_body(&format!("b{k}"), &l.body, mount),
            parent: Some(spec.parent_of(k)),
            joint: joint
                .with_parent_placement(l.parent_placement.isometry())
                .with_child_placement(child),
            q,
            u,
        });
    }
    out
}

fn with_drive(j: Joint, drive: &Drive) -> (Joint, Vec<f64>, Vec<f64>) {
    match drive {
        Drive::Free { q, u } => (j, vec![*q], vec![*u]),
        Drive::Prescribed(m) => (j.prescribed(Shared(make_motion(m))), vec![], vec![]),
    }
}

/// A built model and its initial state `y0 = (q0, u0)`.
pub struct Built {
    pub model: Model,
    pub y0: Vec<f64>,
}

/// Assembles parts into a model (optionally with uniform gravity).
pub fn assemble(parts: Vec<Part>, gravity: Option<Vector3<f64>>) -> Built {
    let mut b = ModelBuilder::new();
    let mut ids: Vec<BodyId> = Vec::new();
    let (mut q, mut u) = (Vec::new(), Vec::new());
    for p in parts {
        let parent = match p.parent {
            None => Parent::Ground,
            Some(i) => Parent::Body(ids[i]),
        };
        ids.push(b.add_body(p.body, parent, p.joint).expect("valid body"));
        q.extend(p.q);
        u.extend(p.u);
    }
    if let Some(g) = gravity {
        b.add_force(UniformGravity { acceleration: g });
    }
    let model = b.build().expect("valid model");
    assert_eq!((q.len(), u.len()), (model.nq(), model.nu()));
    q.extend(u);
    Built { model, y0: q }
}

pub fn build(spec: &SystemSpec, gravity: Option<Vector3<f64>>) -> Built {
    assemble(parts(spec), gravity)
}

/// The same system with every fixed joint collapsed: each welded body is
/// merged (Body::merged_with) into the body it is welded to, and the
/// welded body's children re-hang from that composite with their placements
/// composed. Body frames of the survivors are unchanged, and fixed joints
/// have no coordinates, so the state vector is the same as the original's.
pub fn build_merged(spec: &SystemSpec, gravity: Option<Vector3<f64>>) -> Built {
    let all = parts(spec);
    // For each original body: (representative original index, pose in it).
    let mut rep: Vec<(usize, Isometry3<f64>)> = Vec::with_capacity(all.len());
    for (k, p) in all.iter().enumerate() {
        match p.parent {
            Some(par) if matches!(spec.links[k - 1].joint, JointSpec::Fixed) => {
                let (r, pose_par) = rep[par];
                rep.push((
                    r,
                    pose_par * p.joint.parent_placement() * p.joint.child_placement(),
                ));
            }
            _ => rep.push((k, Isometry3::identity())),
        }
    }
    let mut merged_body: Vec<Option<Body>> = all.iter().map(|p| Some(p.body.clone())).collect();
    for k in 0..all.len() {
        let (r, pose) = rep[k];
        if r != k {
            let other = merged_body[k].take().unwrap();
            let base = merged_body[r].take().unwrap();
            merged_body[r] = Some(base.merged_with(&other, &pose).expect("valid composite"));
        }
    }
    // Survivors in original order; new index of each.
    let mut new_index = vec![usize::MAX; all.len()];
    let mut survivors = Vec::new();
    for (k, p) in all.into_iter().enumerate() {
        if rep[k].0 != k {
            continue;
        }
        let (parent, joint) = match p.parent {
            None => (None, p.joint),
            Some(par) => {
                let (r, pose) = rep[par];
                let placement = pose * p.joint.parent_placement();
                (
                    Some(new_index[r]),
                    p.joint.clone().with_parent_placement(placement),
                )
            }
        };
        new_index[k] = survivors.len();
        survivors.push(Part {
            body: merged_body[k].take().unwrap(),
            parent,
            joint,
            q: p.q,
            u: p.u,
        });
    }
    assemble(survivors, gravity)
}
