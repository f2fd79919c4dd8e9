//! Random multibody systems as plain descriptions, their proptest strategies,
//! and the translation of a description into a [`Model`] and an initial state.
//!
//! A [`SystemSpec`] is a free-floating root plus up to seven links, each with
//! a parent among the bodies before it (so the description is always a valid
//! tree), a joint kind, axis, placements, mass properties and, for 1-DOF
//! joints, a drive (free coordinate with its initial value and rate, or a
//! prescribed smooth motion). Proptest shrinks the description: links are
//! dropped, parents fall back to the root, rotation vectors to zero
//! (identity), axes to `z`, polynomials and sinusoid lists to empty, so a
//! counterexample ends up as a few bodies with round numbers.
//!
//! Degeneracy is kept out by construction (see [`Shape`]): masses are in
//! [0.2, 5] kg, solid bodies have every principal moment at least
//! `0.002 m` kg m² (flat plates included), and the only singular tensors
//! (slender rods, zero inertia about their own axis) never sit where that
//! zero direction could be a joint motion: a rod on a revolute joint is
//! laid perpendicular to the hinge axis, a rod on a spherical joint or on
//! the free root is given a thin radius (5 % of its length, a solid
//! cylinder). The mass matrix is then positive
//! definite, with condition numbers up to about 2e5 (measured over 20 000
//! random states).

use std::sync::Arc;

use kane::motion::{Polynomial, PrescribedMotion, Sinusoid, Sum};
use kane::{Body, BodyId, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Three numbers, printed on one line even by `{:#?}` (so that shrunk
/// counterexamples stay readable), with every digit (so that they can be
/// pasted back).
#[derive(Clone, Copy, PartialEq)]
pub struct V3(pub [f64; 3]);

impl std::fmt::Debug for V3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [x, y, z] = self.0;
        write!(f, "[{x:?}, {y:?}, {z:?}]")
    }
}

/// A rigid placement: translation (m) and rotation vector (axis × angle, rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    pub translation: V3,
    pub rotation: V3,
}

impl Pose {
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(v3(self.translation)),
            rotvec(self.rotation),
        )
    }
}

/// Mass distribution of a body.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A general body: central inertia `R diag(Syy+Szz, Sxx+Szz, Sxx+Syy) Rᵀ`
    /// from the second moments of the mass distribution along its principal
    /// axes, `S = mass * second_moments` (m²; each >= 0, so the tensor is
    /// physical: positive and satisfying the triangle inequality), principal
    /// axes rotated by the rotation vector `principal_axes`.
    Solid {
        second_moments: V3,
        principal_axes: V3,
    },
    /// A slender rod of `length` along `direction` (body frame; for a rod
    /// on a revolute joint the direction is taken perpendicular to the
    /// hinge): zero inertia about its own axis.
    Rod { length: f64, direction: V3 },
}

/// Mass properties: mass (kg), centre of mass (body frame, m), shape.
#[derive(Clone, Debug, PartialEq)]
pub struct MassSpec {
    pub mass: f64,
    pub com: V3,
    pub shape: Shape,
}

/// One sinusoid `amplitude sin(angular_frequency t + phase)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Wave {
    pub amplitude: f64,
    pub angular_frequency: f64,
    pub phase: f64,
}

/// A prescribed coordinate: polynomial (lowest degree first) plus sinusoids.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSpec {
    pub polynomial: Vec<f64>,
    pub waves: Vec<Wave>,
}

/// Drive of a 1-DOF joint.
#[derive(Clone, Debug, PartialEq)]
pub enum Drive {
    /// A generalized coordinate with initial value `q` and rate `u`.
    Free { q: f64, u: f64 },
    /// A prescribed function of time.
    Prescribed(MotionSpec),
}

/// A link's joint, with its initial state.
#[derive(Clone, Debug, PartialEq)]
pub enum JointSpec {
    Revolute {
        axis: V3,
        drive: Drive,
    },
    Prismatic {
        axis: V3,
        drive: Drive,
    },
    /// Initial relative attitude (rotation vector) and relative angular
    /// velocity (child-side joint-frame components).
    Spherical {
        attitude: V3,
        angular_velocity: V3,
    },
    Fixed,
}

/// A body hanging from an earlier one.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSpec {
    /// Raw parent choice; the parent of body `k` (k >= 1) is `parent % k`,
    /// so 0 (the root) is what shrinking reaches.
    pub parent: usize,
    pub joint: JointSpec,
    pub parent_placement: Pose,
    pub child_placement: Pose,
    pub body: MassSpec,
}

/// The free-floating root (free joint to the ground, identity placements)
/// and its initial state: position, attitude (rotation vector), velocity
/// (inertial components), angular velocity (body components).
#[derive(Clone, Debug, PartialEq)]
pub struct RootSpec {
    pub body: MassSpec,
    pub position: V3,
    pub attitude: V3,
    pub velocity: V3,
    pub angular_velocity: V3,
}

/// A whole system: body 0 is the root, body k is `links[k - 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemSpec {
    pub root: RootSpec,
    pub links: Vec<LinkSpec>,
}

impl SystemSpec {
    /// Parent index of body `k >= 1`.
    pub fn parent_of(&self, k: usize) -> usize {
        self.links[k - 1].parent % k
    }

    pub fn num_bodies(&self) -> usize {
        1 + self.links.len()
    }

    pub fn has_prescribed(&self) -> bool {
        self.links.iter().any(|l| {
            matches!(
                l.joint,
                JointSpec::Revolute {
                    drive: Drive::Prescribed(_),
                    ..
                } | JointSpec::Prismatic {
                    drive: Drive::Prescribed(_),
                    ..
                }
            )
        })
    }

    pub fn has_fixed(&self) -> bool {
        self.links.iter().any(|l| l.joint == JointSpec::Fixed)
    }
}

// ---------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------

/// What kind of systems to generate.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Whether 1-DOF joints may be prescribed (else all are free).
    pub prescribed: bool,
    /// Number of links (bodies besides the root), inclusive range.
    pub min_links: usize,
    pub max_links: usize,
}

pub fn arr3(lo: f64, hi: f64) -> impl Strategy<Value = V3> {
    [lo..hi, lo..hi, lo..hi].prop_map(V3)
}

/// A rotation vector (components up to 1.8 rad, so angles up to ~3.1 rad;
/// shrinks to 0, the identity).
pub fn rotation_vector() -> impl Strategy<Value = V3> {
    arr3(-1.8, 1.8)
}

/// A uniform gravity field of random direction, magnitude up to 9.81 m/s²
/// (shrinks to zero).
pub fn gravity() -> impl Strategy<Value = Vector3<f64>> {
    arr3(-5.66, 5.66).prop_map(v3)
}

fn pose(reach: f64) -> impl Strategy<Value = Pose> {
    (arr3(-reach, reach), rotation_vector()).prop_map(|(translation, rotation)| Pose {
        translation,
        rotation,
    })
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        // Generic bodies: second moments per unit mass 0.002..0.25 m² along
        // each principal axis (extent ~ 0.15 m to 1.7 m).
        3 => (arr3(0.002, 0.25), rotation_vector()).prop_map(|(second_moments, principal_axes)| {
            Shape::Solid { second_moments, principal_axes }
        }),
        // Plates: one second moment exactly zero (the triangle inequality
        // holds with equality).
        1 => (0.002..0.25f64, 0.002..0.25f64, 0..3usize, rotation_vector()).prop_map(
            |(a, b, zero, principal_axes)| {
                let mut s = [a, b, a];
                s[(zero + 1) % 3] = b;
                s[zero] = 0.0;
                Shape::Solid { second_moments: V3(s), principal_axes }
            }
        ),
        // Slender rods: two second moments zero.
        2 => (0.3..2.0f64, arr3(-1.0, 1.0)).prop_map(|(length, direction)| Shape::Rod {
            length,
            direction
        }),
    ]
}

fn mass_spec() -> impl Strategy<Value = MassSpec> {
    (0.2..5.0f64, arr3(-0.5, 0.5), shape()).prop_map(|(mass, com, shape)| MassSpec {
        mass,
        com,
        shape,
    })
}

fn wave(max_amplitude: f64) -> impl Strategy<Value = Wave> {
    (-max_amplitude..max_amplitude, 0.0..3.0f64, -3.2..3.2f64).prop_map(
        |(amplitude, angular_frequency, phase)| Wave {
            amplitude,
            angular_frequency,
            phase,
        },
    )
}

/// A smooth prescribed motion: a polynomial of degree <= 3 plus up to two
/// sinusoids, with rates of order 1 (per s) over the integration spans.
fn motion(scale: f64) -> impl Strategy<Value = MotionSpec> {
    (
        prop::collection::vec(-1.0..1.0f64, 0..=4),
        prop::collection::vec(wave(0.6), 0..=2),
    )
        .prop_map(move |(c, waves)| MotionSpec {
            // Coefficient k scaled by scale/(k+1)!: q ~ scale, q' ~ scale/s.
            polynomial: c
                .iter()
                .enumerate()
                .map(|(k, ck)| ck * scale / [1.0, 1.0, 2.0, 6.0][k])
                .collect(),
            waves: waves
                .into_iter()
                .map(|w| Wave {
                    amplitude: w.amplitude * scale,
                    ..w
                })
                .collect(),
        })
}

fn drive(prescribed: bool, scale: f64) -> BoxedStrategy<Drive> {
    let free = (-scale..scale, -1.0..1.0f64).prop_map(|(q, u)| Drive::Free { q, u });
    if prescribed {
        prop_oneof![1 => free, 1 => motion(scale).prop_map(Drive::Prescribed)].boxed()
    } else {
        free.boxed()
    }
}

fn joint(prescribed: bool) -> impl Strategy<Value = JointSpec> {
    prop_oneof![
        3 => (arr3(-1.0, 1.0), drive(prescribed, 3.0))
            .prop_map(|(axis, drive)| JointSpec::Revolute { axis, drive }),
        2 => (arr3(-1.0, 1.0), drive(prescribed, 0.5))
            .prop_map(|(axis, drive)| JointSpec::Prismatic { axis, drive }),
        2 => (rotation_vector(), arr3(-1.0, 1.0)).prop_map(|(attitude, angular_velocity)| {
            JointSpec::Spherical { attitude, angular_velocity }
        }),
        1 => Just(JointSpec::Fixed),
    ]
}

fn link(prescribed: bool) -> impl Strategy<Value = LinkSpec> {
    (
        0..8usize,
        joint(prescribed),
        pose(1.0),
        pose(0.5),
        mass_spec(),
    )
        .prop_map(
            |(parent, joint, parent_placement, child_placement, body)| LinkSpec {
                parent,
                joint,
                parent_placement,
                child_placement,
                body,
            },
        )
}

fn root() -> impl Strategy<Value = RootSpec> {
    (
        mass_spec(),
        arr3(-2.0, 2.0),
        rotation_vector(),
        arr3(-1.0, 1.0),
        arr3(-1.0, 1.0),
    )
        .prop_map(
            |(body, position, attitude, velocity, angular_velocity)| RootSpec {
                body,
                position,
                attitude,
                velocity,
                angular_velocity,
            },
        )
}

/// Random systems: a free-floating root and `min_links..=max_links` links.
pub fn system(options: Options) -> impl Strategy<Value = SystemSpec> {
    (
        root(),
        prop::collection::vec(
            link(options.prescribed),
            options.min_links..=options.max_links,
        ),
    )
        .prop_map(|(root, links)| SystemSpec { root, links })
}

/// Random systems with at least one fixed joint (the last link's joint is
/// made fixed when none is).
pub fn system_with_fixed_joint(options: Options) -> impl Strategy<Value = SystemSpec> {
    assert!(options.min_links >= 1);
    system(options).prop_map(|mut s| {
        if !s.has_fixed() {
            s.links.last_mut().unwrap().joint = JointSpec::Fixed;
        }
        s
    })
}

// ---------------------------------------------------------------------------
// Building
// ---------------------------------------------------------------------------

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
