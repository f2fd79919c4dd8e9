//! What the contact examples share: the command line, the floor, the
//! integration and the output files (`summary.json`, `viewer.html`,
//! `animation.gif`, `contact.png`), which draw the contact points and force
//! arrows.
//!
//! ```ignore
//! #[path = "contact_common/mod.rs"]
//! mod common;
//! ```

use std::path::PathBuf;

use clap::Parser;
use kane::contact::CompliantContact;
use kane::ode::{
    Dopri5, Dopri5Options, Event, Integrator, Output, Solution, StepOptions, Tolerances,
};
use kane::visual::{GifOptions, HtmlOptions, Recording, Scene, Trail, View, VisualModel};
use kane::{Body, BodyId, Joint, Model, ModelBuilder, MultibodySystem, Parent};
use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

/// Command line of the contact examples.
#[derive(Debug, Parser)]
pub struct Args {
    /// Output directory (default: `kane_<example>` in the system's temporary directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the GIF.
    #[arg(long)]
    pub no_gif: bool,
}

impl Args {
    /// The output directory, created.
    pub fn out_dir(&self, example: &str) -> std::io::Result<PathBuf> {
        let dir = self
            .out
            .clone()
            .unwrap_or_else(|| std::env::temp_dir().join(format!("kane_{example}")));
        std::fs::create_dir_all(&dir)?;
        Ok(dir)
    }
}

/// A drawn floor: a thin slab welded to the ground just below z = 0 (it
/// only gives the animation a ground; the contact plane is on the ground).
pub fn add_floor(
    b: &mut ModelBuilder,
    centre_x: f64,
    size_x: f64,
    size_y: f64,
) -> Result<BodyId, kane::Error> {
    let thickness = 0.01;
    let slab = Body::cuboid("floor", 1.0, Vector3::new(size_x, size_y, thickness))?;
    let placement = Isometry3::translation(centre_x, 0.0, -0.5 * thickness);
    Ok(b.add_body(
        slab,
        Parent::Ground,
        Joint::fixed("floor").with_parent_placement(placement),
    )?)
}

/// Integrates `model` from `y0` to `t_end` with Dopri5 (rtol 1e-9, atol
/// 1e-11, `h_max`), output every `dt`, with the `events`.
pub fn simulate(
    model: &Model,
    y0: &[f64],
    t_end: f64,
    dt: f64,
    h_max: f64,
    events: Vec<Event<'_>>,
) -> Result<Solution, kane::Error> {
    let options = Dopri5Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-9,
                atol: 1e-11.into(),
            },
            h_max,
            ..StepOptions::default()
        },
        ..Dopri5Options::default()
    };
    let mut stepper = Dopri5::new(y0.len(), options)?;
    let mut system = MultibodySystem::new(model);
    let mut integrator = Integrator::new()
        .output(Output::Interval(dt))
        .max_steps(10_000_000);
    for e in events {
        integrator = integrator.event(e);
    }
    Ok(integrator.run(&mut system, &mut stepper, 0.0, y0, t_end)?)
}

/// Writes `summary` as `summary.json`, the motion with the contacts of
/// `contact` at every output state as `viewer.html` and, unless `--no-gif`,
/// as `animation.gif` and `contact.png` (the recorded frame with the largest
/// total contact force), into `out`. The bodies are drawn by `visuals`, with
/// the trail of `body`'s origin.
#[allow(clippy::too_many_arguments)]
pub fn write_outputs(
    args: &Args,
    out: &std::path::Path,
    model: &Model,
    visuals: &VisualModel,
    solution: &Solution,
    contact: &CompliantContact,
    body: BodyId,
    speed: f64,
    summary: &impl Serialize,
) -> Result<(), Box<dyn std::error::Error>> {
    let text = serde_json::to_string_pretty(summary)? + "\n";
    std::fs::write(out.join("summary.json"), text)?;
    println!("wrote {}", out.join("summary.json").display());
    let recording = Recording::from_solution_with_contacts(model, solution, contact)?;
    let view = View {
        trail: Some(Trail {
            body,
            point: Vector3::zeros(),
            color: kane::visual::Color::rgb(0xe0, 0x7b, 0x39),
        }),
        ..View::default()
    };
    let scene = Scene::new(visuals, &recording, &view)?;
    let html = out.join("viewer.html");
    // The example's name (its executable's).
    let title = std::env::current_exe()
        .ok()
        .and_then(|p| p.file_stem().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "kane contact".into());
    let html_options = HtmlOptions {
        title,
        speed,
        ..HtmlOptions::default()
    };
    kane::visual::write_html(&html, &scene, &html_options)?;
    println!("wrote {}", html.display());
    if !args.no_gif {
        let gif = out.join("animation.gif");
        let options = GifOptions {
            speed,
            ..GifOptions::default()
        };
        kane::visual::write_gif(&gif, &scene, &options)?;
        println!("wrote {}", gif.display());
        // The frame where the contacts push hardest.
        let total = |i: usize| -> f64 {
            recording
                .contacts(i)
                .unwrap_or(&[])
                .iter()
                .map(|c| c.force.norm())
                .sum()
        };
        let peak = (0..recording.num_frames())
            .max_by(|&a, &b| total(a).total_cmp(&total(b)))
            .unwrap_or(0);
        let png = out.join("contact.png");
        kane::visual::write_png(&png, &scene, recording.times()[peak], 480, 360)?;
        println!(
            "wrote {} (t = {:.3} s, Σ|f| = {:.4} N)",
            png.display(),
            recording.times()[peak],
            total(peak)
        );
    }
    Ok(())
}
