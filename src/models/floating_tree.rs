//! The scaling benchmark models of issue 11: a free-floating base carrying
//! `limbs` serial chains of revolute links, the same models as
//! `scripts/pinocchio/chains_aba.cpp` builds for Pinocchio.
//!
//! - Base: a 5 kg cube of side 0.4 m on a free joint to the ground.
//! - Links: 1 kg solid cylinders, radius 0.02 m, length 0.3 m along their x
//!   axis, hung from one end (mass centre at (0.15, 0, 0)).
//! - Joints: revolute, axes cycling z, y, x along each limb (the first joint
//!   of a limb about z). Limb `l` starts at the base point `Rz(l·90°) (0.2, 0, 0)`
//!   with its joint frame rotated by `Rz(l·90°)`; the next joints sit at
//!   (0.3, 0, 0) of the previous link.
//! - No force elements (zero gravity).
//!
//! ```
//! use kane::models::floating_tree::floating_tree;
//! let model = floating_tree(4, 6)?; // the 4x6 tree
//! assert_eq!((model.num_bodies(), model.nu()), (25, 30));
//! # Ok::<(), kane::Error>(())
//! ```

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::Error;
use crate::model::BuildError;
use crate::{Body, Joint, Model, ModelBuilder, Parent};

/// Side of the cubic base, m.
pub const BASE_SIDE: f64 = 0.4;
/// Length of every link, m.
pub const LINK_LENGTH: f64 = 0.3;

/// The base with `limbs` limbs of `links` links each (see the module docs).
/// `floating_tree(1, n)` is the serial chain of `n` links.
///
/// Errors: [`BuildError::InvalidParameter`] if the model would have more than
/// `u32::MAX` bodies.
pub fn floating_tree(limbs: usize, links: usize) -> Result<Model, Error> {
    let bodies = limbs.checked_mul(links).filter(|&n| n < u32::MAX as usize);
    if bodies.is_none() {
        return Err(Error::Build(BuildError::InvalidParameter {
            context: "floating_tree".into(),
            name: "limbs * links",
            value: limbs as f64 * links as f64,
            reason: "the model must have fewer than 2^32 bodies",
        }));
    }
    let mut b = ModelBuilder::new();
    let base = b.add_body(
        Body::cuboid("base", 5.0, Vector3::repeat(BASE_SIDE))?,
        Parent::Ground,
        Joint::free("base"),
    )?;
    let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
    for l in 0..limbs {
        let mut parent = base;
        let turn = UnitQuaternion::from_axis_angle(
            &Vector3::z_axis(),
            l as f64 * std::f64::consts::FRAC_PI_2,
        );
        for i in 0..links {
            let placement = if i == 0 {
                let at = turn * Vector3::new(BASE_SIDE / 2.0, 0.0, 0.0);
                Isometry3::from_parts(Translation3::from(at), turn)
            } else {
                Isometry3::translation(LINK_LENGTH, 0.0, 0.0)
            };
            let link =
                Body::solid_cylinder(format!("link{l}_{i}"), 1.0, 0.02, LINK_LENGTH, Vector3::x())?
                    .with_center_of_mass(Vector3::new(LINK_LENGTH / 2.0, 0.0, 0.0))?;
            parent = b.add_body(
                link,
                parent,
                Joint::revolute(format!("joint{l}_{i}"), axes[i % 3])
                    .with_parent_placement(placement),
            )?;
        }
    }
    Ok(b.build()?)
}

/// A state of `model` for benchmarks and tests: base at (0.1, −0.2, 0.3) with
/// the attitude quaternion (w, x, y, z) ∝ (0.9, 0.1, −0.2, 0.3), joint angles
/// `q_i = 0.1 sin(i − 6)` for the entries after the base's 7, speeds
/// `u_i = 0.2 cos i`. Returns `(q, u)`.
pub fn sample_state(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let mut q = model.neutral_q();
    let quat = nalgebra::Vector4::new(0.9, 0.1, -0.2, 0.3).normalize();
    if q.len() >= 7 {
        q[..3].copy_from_slice(&[0.1, -0.2, 0.3]);
        q[3..7].copy_from_slice(quat.as_slice());
    }
    for (i, qi) in q.iter_mut().enumerate().skip(7) {
        *qi = 0.1 * ((i - 6) as f64).sin();
    }
    let u = (0..model.nu()).map(|i| 0.2 * (i as f64).cos()).collect();
    (q, u)
}
