//! A serial chain of uniform rods on a free-floating box: the model of the
//! benchmarks and scaling tests (one definition for all of them).
//!
//! - Base: a 10 kg box of 1 x 0.8 x 0.6 m on a free joint to the ground.
//! - Links `link0`, `link1`, ...: 1 kg slender rods of 0.5 m along their x
//!   axis, hung from one end (mass centre at (0.25, 0, 0)).
//! - Joints `joint0`, `joint1`, ...: revolute, about z for even and y for
//!   odd indices (so that the motion is fully three-dimensional), each at
//!   (0.5, 0, 0) of its parent (the first at the box's (0.5, 0, 0)).
//! - No force elements.
//!
//! ```
//! use kane::models::chain::chain;
//! let model = chain(64)?;
//! assert_eq!((model.num_bodies(), model.nu()), (65, 70));
//! # Ok::<(), kane::Error>(())
//! ```

use nalgebra::{Isometry3, Vector3};

use crate::error::Error;
use crate::motion::Sinusoid;
use crate::{Body, Joint, Model, ModelBuilder, Parent};

/// The box carrying `n` free links (see the module docs).
pub fn chain(n: usize) -> Result<Model, Error> {
    build(n, false)
}

/// The chain of [`chain`] with every link's joint prescribed: `joint i`
/// follows `0.2 sin((0.5 + 0.001 i) t)` rad (the drive-force benchmarks).
pub fn prescribed_chain(n: usize) -> Result<Model, Error> {
    build(n, true)
}

fn build(n: usize, prescribed: bool) -> Result<Model, Error> {
    let mut b = ModelBuilder::new();
    let mut parent = b.add_body(
        Body::cuboid("base", 10.0, Vector3::new(1.0, 0.8, 0.6))?,
        Parent::Ground,
        Joint::free("base"),
    )?;
    for i in 0..n {
        let rod = Body::slender_rod(format!("link{i}"), 1.0, 0.5, Vector3::x())?
            .with_center_of_mass(Vector3::new(0.25, 0.0, 0.0))?;
        let axis = if i % 2 == 0 {
            Vector3::z()
        } else {
            Vector3::y()
        };
        let mut joint = Joint::revolute(format!("joint{i}"), axis)
            .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0));
        if prescribed {
            joint = joint.prescribed(Sinusoid::new(0.2, 0.5 + 1e-3 * i as f64));
        }
        parent = b.add_body(rod, parent, joint)?;
    }
    Ok(b.build()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_drives() {
        let free = chain(3).unwrap();
        assert_eq!((free.num_bodies(), free.nq(), free.nu()), (4, 10, 9));
        assert_eq!(free.num_prescribed(), 0);
        let driven = prescribed_chain(3).unwrap();
        assert_eq!((driven.nu(), driven.num_prescribed()), (6, 3));
    }
}
