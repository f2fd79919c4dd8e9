//! Prints the space robot's partial velocity and partial angular velocity
//! tables at one state, like the textbook tables of Kane's method (compare
//! with the seed document's equations II.21 to II.25). Vectors are given in
//! the satellite's frame B, as the seed writes them.
//!
//! ```text
//! cargo run --example partial_velocities
//! ```

use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::{Error, Workspace};
use nalgebra::Vector3;

fn main() -> Result<(), Error> {
    let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
    let model = robot.model();
    let scenario = Scenario::seed();
    let t = 1.0; // the arms are away from zero here
    let mut ws = Workspace::new(model);
    let kin = model.kinematics(&mut ws, t, &scenario.initial_q(), &scenario.initial_u())?;
    // Partial velocities are E vectors; express them in B to compare with
    // the seed's b-components (u1..u3 give e-vectors, shown in B too).
    let r_eb = kin.rotation(robot.satellite())?;
    let in_b = |v: Vector3<f64>| r_eb.inverse() * v;
    let fmt = |v: Vector3<f64>| format!("({:+.6}, {:+.6}, {:+.6})", v.x, v.y, v.z);
    for body in model.body_ids() {
        let name = model.body(body)?.name();
        println!(
            "{name}: partial velocities of the mass centre and partial angular velocities (B components)"
        );
        for r in 0..model.nu() {
            println!(
                "  u{} ({:>14}): v_r = {}   w_r = {}",
                r + 1,
                model.speed_name(r)?,
                fmt(in_b(kin.partial_velocity(body, r)?)),
                fmt(in_b(kin.partial_angular_velocity(body, r)?)),
            );
        }
        println!(
            "  remainder (prescribed motion): v_t = {}   w_t = {}",
            fmt(in_b(kin.velocity_remainder(body)?)),
            fmt(in_b(kin.angular_velocity_remainder(body)?)),
        );
    }
    Ok(())
}
