//! ANYmal C (from its URDF) dropped onto the ground on its four foot
//! spheres, its twelve joints held at zero by PD torques: it lands, settles
//! and stands. After settling the normal forces carry the weight
//! (`Σ f_n = m g`) and the feet stay put but for the friction model's
//! creep.
//!
//! ```text
//! cargo run --release --example quadruped_standing [-- --out DIR] [--no-gif]
//! ```
//!
//! Writes `summary.json` (total mass, Σ f_n − m g at the end, each foot's
//! normal force, the feet's drift over the last second) and the motion with
//! its contact points and force arrows as `viewer.html`, `animation.gif`
//! and `contact.png` (the frame of the largest contact force) into `DIR`
//! (default: `kane_quadruped_standing` in the temporary directory).

#[path = "contact_common/mod.rs"]
mod common;

use clap::Parser;
use kane::contact::{CompliantContact, ContactGeometry, HuntCrossley, RegularizedCoulomb, Shape};
use kane::urdf::{self, ROOT_JOINT, UrdfOptions};
use kane::visual::{Color, Geometry, Visual, VisualModel};
use kane::{JointForce, MultibodySystem, UniformGravity};
use nalgebra::Vector3;
use serde::Serialize;

const G: f64 = 9.81;
/// Joint PD gains, N m/rad and N m s/rad.
const KP: f64 = 300.0;
const KD: f64 = 10.0;
/// Foot contact: stiffness N/m^1.5, dissipation s/m, friction, v_s m/s.
const K: f64 = 1e6;
const C: f64 = 2.0;
const MU: f64 = 0.8;
const VS: f64 = 1e-3;
/// Drop height of the feet, m, and the simulated time, s.
const DROP: f64 = 0.02;
const T_END: f64 = 4.0;

#[derive(Serialize)]
struct Summary {
    robot: String,
    total_mass: f64,
    weight: f64,
    normal_force_sum: f64,
    normal_force_sum_minus_weight: f64,
    relative_error: f64,
    foot_normal_forces: Vec<f64>,
    foot_drift_last_second: f64,
    creep_bound: f64,
    skipped_collisions: usize,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("quadruped_standing: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args = common::Args::parse();
    let out = args.out_dir("quadruped_standing")?;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/urdf/anymal_c/anymal.urdf"
    );
    let robot = urdf::load_file(path, &UrdfOptions::floating_base())?;
    let probe = robot.clone().build()?;
    // The feet: the collision spheres of the foot links.
    let feet: Vec<ContactGeometry> = robot
        .contact_geometries(&probe)?
        .into_iter()
        .filter(|g| g.name().contains("FOOT") && matches!(g.shape(), Shape::Sphere { .. }))
        .collect();
    let mut geometries = vec![ContactGeometry::ground_plane("ground", 0.0)?];
    geometries.extend(feet);
    let contact = CompliantContact::new(
        geometries,
        HuntCrossley::new(K, 1.5, C)?,
        RegularizedCoulomb::new(MU, VS)?,
    )?;
    let joints: Vec<_> = robot
        .joints()
        .iter()
        .filter_map(|j| j.body.map(|b| (j.name.clone(), b)))
        .filter(|(name, _)| name != ROOT_JOINT)
        .collect();
    let name = robot.name().to_owned();
    let skipped = robot.skipped_collisions().len();
    let drawn = robot.contact_geometries(&probe)?;
    let mut b = robot.into_builder()?;
    common::add_floor(&mut b, 0.0, 1.4, 1.0)?;
    for (_, body) in &joints {
        b.add_force(JointForce::new(*body, |_t, q, rate| -KP * q - KD * rate));
    }
    b.add_force(contact.clone());
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -G),
    });
    let model = b.build()?;
    // The robot's mass (the drawn floor, welded to the ground, is not
    // carried by the feet).
    let mass = probe.total_mass();

    // Neutral pose, lifted so that the lowest foot is DROP above the ground.
    let mut y0 = model.neutral_q();
    y0.extend(std::iter::repeat_n(0.0, model.nu()));
    let mut system = MultibodySystem::new(&model);
    let lowest = lowest_foot(&contact, &system.kinematics(0.0, &y0)?)?;
    y0[2] = DROP - lowest;
    let solution = common::simulate(&model, &y0, T_END, 0.01, 1e-3, vec![])?;
    let reports = |t: f64, y: &[f64], system: &mut MultibodySystem<'_>| {
        let kin = system.kinematics(t, y)?;
        contact.contacts(&kin)
    };
    let end = reports(solution.t_final, &solution.y_final, &mut system)?;
    let normal_sum: f64 = end.iter().map(|r| r.normal_force).sum();
    // The feet's drift over the last second: the contact points' largest
    // horizontal displacement.
    let i_before = solution
        .t
        .iter()
        .rposition(|&t| t <= T_END - 1.0)
        .unwrap_or(0);
    let before = reports(
        solution.t[i_before],
        solution.y_at(i_before).unwrap_or(&y0),
        &mut system,
    )?;
    let drift = before
        .iter()
        .zip(&end)
        .map(|(a, b)| {
            let d = b.point - a.point;
            (d.x * d.x + d.y * d.y).sqrt()
        })
        .fold(0.0, f64::max);
    // Creep bound: the largest tangential-to-normal force ratio r < μ of a
    // foot at rest creeps at v_s r/√(μ² − r²).
    let creep = end
        .iter()
        .map(|r| {
            let ratio = r.friction_force.norm() / r.normal_force;
            VS * ratio / (MU * MU - ratio * ratio).max(1e-300).sqrt()
        })
        .fold(0.0, f64::max);
    let summary = Summary {
        robot: name,
        total_mass: mass,
        weight: mass * G,
        normal_force_sum: normal_sum,
        normal_force_sum_minus_weight: normal_sum - mass * G,
        relative_error: (normal_sum - mass * G) / (mass * G),
        foot_normal_forces: end.iter().map(|r| r.normal_force).collect(),
        foot_drift_last_second: drift,
        creep_bound: creep,
        skipped_collisions: skipped,
    };
    println!(
        "{}: m = {mass:.4} kg, Σ f_n = {normal_sum:.9} N, m g = {:.9} N (relative {:.2e}); feet drifted {drift:.2e} m in the last second (creep ≤ {creep:.2e} m/s)",
        summary.robot,
        mass * G,
        summary.relative_error
    );
    // Drawn: the collision boxes and spheres (ANYmal's visuals are meshes).
    let mut visuals = VisualModel::from_model(&model);
    for g in &drawn {
        if let kane::Parent::Body(body) = g.parent() {
            let geometry = match *g.shape() {
                Shape::Sphere { radius } => Geometry::Sphere { radius },
                Shape::Box { half_extents } => Geometry::Box {
                    size: 2.0 * half_extents,
                },
                _ => continue,
            };
            visuals.push(
                body,
                Visual::new(geometry, *g.pose(), Color::rgb(0xd0, 0x60, 0x30))?,
            )?;
        }
    }
    let base = model.body_ids().next().ok_or("no body")?;
    common::write_outputs(
        &args, &out, &model, &visuals, &solution, &contact, base, 1.0, &summary,
    )
}

/// The height of the lowest point of the foot spheres at `kin`, m.
fn lowest_foot(contact: &CompliantContact, kin: &kane::Kinematics<'_>) -> Result<f64, kane::Error> {
    let mut lowest = f64::INFINITY;
    for g in contact.geometries() {
        if let (kane::Parent::Body(body), Shape::Sphere { radius }) = (g.parent(), g.shape()) {
            let centre = kin.origin(body)? + kin.rotation(body)? * g.pose().translation.vector;
            lowest = lowest.min(centre.z - radius);
        }
    }
    Ok(lowest)
}
