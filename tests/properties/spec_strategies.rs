//! Proptest strategies for [`SystemSpec`] descriptions.

use super::*;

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
