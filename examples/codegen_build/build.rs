//! Generates the double pendulum's equations into `$OUT_DIR` when the crate
//! builds: the model is described here once, with the library's types, and
//! `src/main.rs` includes the generated module.

use kane::{Body, Joint, ModelBuilder, Parent, SpringDamper, UniformGravity};
use nalgebra::{Isometry3, Vector3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The model: two links hinged about y, gravity along −z, a damper on the
    // elbow. Rebuild this crate after changing it: the code follows.
    let mut b = ModelBuilder::new();
    let link = |name: &str| Body::slender_rod(name, 1.0, 1.0, Vector3::x());
    let upper = b.add_body(
        link("upper")?.with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))?,
        Parent::Ground,
        Joint::revolute("shoulder", Vector3::y()),
    )?;
    let elbow = Joint::revolute("elbow", Vector3::y())
        .with_parent_placement(Isometry3::translation(1.0, 0.0, 0.0));
    let lower = b.add_body(
        link("lower")?.with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))?,
        Parent::Body(upper),
        elbow,
    )?;
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: lower,
        stiffness: 0.0,
        damping: 0.05,
        rest: 0.0,
    });
    let model = b.build()?;

    let code = kane::codegen::generate(&model, "double_pendulum")?;
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
    std::fs::write(out.join("double_pendulum.rs"), code.rust("kane"))?;
    // The same equations as C99 for an embedded target, if wanted:
    std::fs::write(out.join("double_pendulum.c"), code.c_source())?;
    std::fs::write(out.join("double_pendulum.h"), code.c_header())?;
    println!("cargo::rerun-if-changed=build.rs");
    Ok(())
}
