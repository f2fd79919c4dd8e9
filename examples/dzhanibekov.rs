//! The Dzhanibekov effect: a T-handle spun about its intermediate principal
//! axis flips over and back again and again, although no torque acts on it.
//!
//! ```text
//! cargo run --release --example dzhanibekov [-- OUT_DIR]
//! ```
//!
//! Writes `OUT_DIR/viewer.html` (interactive 3D viewer: open it in a
//! browser) and `OUT_DIR/animation.gif` (default `OUT_DIR`:
//! `dzhanibekov_out`), and prints the flip times and how well the kinetic
//! energy and the angular momentum are kept. The T-handle is one free rigid
//! body, a crossbar and a handle merged; its visual is the two cylinders.
//! Spun at 10 rad/s about the intermediate axis with a 0.1 % perturbation,
//! it flips about every 1.5 s.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use kane::ode::{Integrator, Output, Rk45, Rk45Options, StepOptions, Tolerances};
use kane::visual::{
    Color, Geometry, GifOptions, HtmlOptions, Recording, Scene, Trail, View, Visual, VisualModel,
};
use kane::{Body, Joint, ModelBuilder, MultibodySystem, Parent};
use nalgebra::{Isometry3, SymmetricEigen, UnitQuaternion, Vector3};

/// Crossbar: solid cylinder along y, m, kg.
const BAR_LENGTH: f64 = 0.08;
const BAR_RADIUS: f64 = 0.006;
const BAR_MASS: f64 = 0.030;
/// Handle: solid cylinder along x from the crossbar's centre.
const HANDLE_LENGTH: f64 = 0.05;
const HANDLE_RADIUS: f64 = 0.005;
const HANDLE_MASS: f64 = 0.015;
/// Spin about the intermediate axis, rad/s, and the relative perturbation.
const SPIN: f64 = 10.0;
const PERTURBATION: f64 = 1e-3;
const T_END: f64 = 8.0;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("dzhanibekov: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("dzhanibekov_out"));
    std::fs::create_dir_all(&out)?;

    // The T-handle: the crossbar's frame, the handle merged at its place.
    let bar = Body::solid_cylinder("T-handle", BAR_MASS, BAR_RADIUS, BAR_LENGTH, Vector3::y())?;
    let handle = Body::solid_cylinder(
        "handle",
        HANDLE_MASS,
        HANDLE_RADIUS,
        HANDLE_LENGTH,
        Vector3::x(),
    )?;
    let handle_pose = Isometry3::translation(0.5 * HANDLE_LENGTH, 0.0, 0.0);
    let t_handle = bar.merged_with(&handle, &handle_pose)?;
    let com = *t_handle.center_of_mass();

    // Principal axes; spin about the intermediate one.
    let eig = SymmetricEigen::new(*t_handle.inertia());
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let axis = |k: usize| eig.eigenvectors.column(order[k]).into_owned();
    let omega = axis(1) * SPIN + axis(0) * (SPIN * PERTURBATION);
    println!(
        "principal moments: {:.4e} {:.4e} {:.4e} kg m²; spin {SPIN} rad/s about the intermediate axis {:?}",
        eig.eigenvalues[order[0]],
        eig.eigenvalues[order[1]],
        eig.eigenvalues[order[2]],
        axis(1).as_slice()
    );

    let mut builder = ModelBuilder::new();
    let body = builder.add_body(t_handle, Parent::Ground, Joint::free("float"))?;
    let model = builder.build()?;

    // At rest in translation: the frame origin moves with ω × (−c) so that
    // the mass centre stays put (u1..u3: origin velocity, E components).
    let v0 = omega.cross(&(-com));
    let y0 = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, v0.x, v0.y, v0.z, omega.x, omega.y, omega.z,
    ];
    let mut system = MultibodySystem::new(&model);
    let options = Rk45Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-10,
                atol: 1e-12.into(),
            },
            ..Rk45Options::default().step
        },
        ..Rk45Options::default()
    };
    let mut stepper = Rk45::new(y0.len(), options)?;
    let start = Instant::now();
    let solution = Integrator::new().output(Output::Interval(0.01)).run(
        &mut system,
        &mut stepper,
        0.0,
        &y0,
        T_END,
    )?;
    println!(
        "integrated {T_END} s in {:.3} s ({} steps)",
        start.elapsed().as_secs_f64(),
        solution.stats.accepted_steps
    );

    // Flips: sign changes of the body angular velocity along the intermediate axis.
    let mut flips = Vec::new();
    let mut previous: Option<(f64, f64)> = None;
    let (e0, h0) = {
        let kin = system.kinematics(0.0, &y0)?;
        (
            kin.kinetic_energy(),
            kin.angular_momentum_about_center_of_mass(),
        )
    };
    let (mut de, mut dh) = (0.0f64, 0.0f64);
    for (t, y) in solution.iter() {
        let w_int = Vector3::new(y[10], y[11], y[12]).dot(&axis(1));
        if let Some((tp, wp)) = previous
            && wp.signum() != w_int.signum()
        {
            flips.push(tp + (t - tp) * wp / (wp - w_int));
        }
        previous = Some((t, w_int));
        let kin = system.kinematics(t, y)?;
        de = de.max((kin.kinetic_energy() - e0).abs() / e0);
        dh = dh.max((kin.angular_momentum_about_center_of_mass() - h0).norm() / h0.norm());
    }
    let flips_text: Vec<String> = flips.iter().map(|t| format!("{t:.3}")).collect();
    println!(
        "flips (ω along the intermediate axis changes sign) at t = {} s",
        flips_text.join(", ")
    );
    println!("max relative drift: kinetic energy {de:.2e}, angular momentum {dh:.2e}");
    if flips.len() < 2 {
        return Err("the handle did not flip: the intermediate axis should be unstable".into());
    }

    // The visual: the two cylinders the body was merged from.
    let mut visuals = VisualModel::from_model(&model);
    let steel = Color::rgb(0x8a, 0x99, 0xa8);
    let orange = Color::rgb(0xe0, 0x7b, 0x39);
    let along_y =
        UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::y()).unwrap_or_default();
    let along_x =
        UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::x()).unwrap_or_default();
    visuals.set(
        body,
        vec![
            Visual::new(
                Geometry::Cylinder {
                    radius: BAR_RADIUS,
                    length: BAR_LENGTH,
                },
                Isometry3::from_parts(Default::default(), along_y),
                steel,
            )?,
            Visual::new(
                Geometry::Cylinder {
                    radius: HANDLE_RADIUS,
                    length: HANDLE_LENGTH,
                },
                Isometry3::from_parts(handle_pose.translation, along_x),
                orange,
            )?,
        ],
    )?;
    let recording = Recording::from_solution(&model, &solution)?;
    let view = View {
        trail: Some(Trail {
            body,
            point: Vector3::new(0.0, 0.5 * BAR_LENGTH, 0.0),
            color: orange,
        }),
        ..View::default()
    };
    let scene = Scene::new(&visuals, &recording, &view)?;

    let start = Instant::now();
    let html = out.join("viewer.html");
    let html_options = HtmlOptions {
        title: "Dzhanibekov effect: T-handle spun about its intermediate axis".into(),
        speed: 0.5,
        ..HtmlOptions::default()
    };
    kane::visual::write_html(&html, &scene, &html_options)?;
    println!(
        "wrote {} ({} kB) in {:.3} s",
        html.display(),
        std::fs::metadata(&html)?.len() / 1000,
        start.elapsed().as_secs_f64()
    );
    let start = Instant::now();
    let gif = out.join("animation.gif");
    let gif_options = GifOptions {
        width: 320,
        height: 260,
        fps: 20.0,
        speed: 0.5,
        span: Some((0.0, 4.0)),
    };
    let info = kane::visual::write_gif(&gif, &scene, &gif_options)?;
    println!(
        "wrote {} ({} frames, {} kB) in {:.3} s",
        gif.display(),
        info.frame_times.len(),
        std::fs::metadata(&gif)?.len() / 1000,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
