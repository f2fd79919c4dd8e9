//! `--animate`: the run as an animated GIF, a still and an interactive viewer.
//!
//! The scenario is integrated once more with output every `FRAME_DT` (the
//! dense output: the steps are those of the main run), every body's pose is
//! recorded, and `kane::visual` draws the satellite and its arms about the
//! system centre of mass (which drifts at about 4.6 m/s).

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::sim::SimOptions;
use kane::models::space_robot::{Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams};
use kane::visual::{
    Color, GifOptions, HtmlOptions, Recorder, Scene, View, ViewCenter, VisualModel, write_gif,
    write_html, write_png,
};

/// Spacing of the recorded frames, s.
const FRAME_DT: f64 = 0.2;
/// The GIF: the first `GIF_SPAN` s at `GIF_SPEED`x, `GIF_FPS` frames per
/// second (one recorded frame per GIF frame), `GIF_SIZE` pixels.
const GIF_SPAN: f64 = 60.0;
const GIF_SPEED: f64 = 2.0;
const GIF_FPS: f64 = 10.0;
const GIF_SIZE: (u32, u32) = (400, 300);
/// Time of the still, s.
const STILL_T: f64 = 3.0;

/// What was written, for the summary line.
pub struct Written {
    /// Each file, its size in bytes and the seconds it took to write.
    pub files: Vec<(PathBuf, u64, f64)>,
    pub frames: usize,
    /// Seconds to integrate and record.
    pub simulate_seconds: f64,
}

/// Writes `animation.gif`, `animation.png` and `viewer.html` into `out` for
/// the seed scenario integrated with the method and end time of `opts`.
pub fn write(out: &Path, opts: &SimOptions) -> Result<Written, String> {
    let start = Instant::now();
    let t_end = opts.t_end;
    let method = opts.library_method();
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).map_err(|e| e.to_string())?;
    let model = robot.model();
    let options = SimulationOptions {
        method,
        t_end,
        output_dt: FRAME_DT,
    };
    let trajectory = robot
        .simulate(&Scenario::seed(), &options)
        .map_err(|e| e.to_string())?;

    // The samples carry the satellite's mass-centre position, orientation
    // and speeds: rebuild q = (frame origin, quaternion) and u from them.
    let c_body = *model
        .body(robot.satellite())
        .map_err(|e| e.to_string())?
        .center_of_mass();
    let mut recorder =
        Recorder::with_capacity(model, trajectory.samples.len()).map_err(|e| e.to_string())?;
    for s in &trajectory.samples {
        let origin = s.position - s.orientation * c_body;
        let q = s.orientation.quaternion();
        let (v, w) = (s.velocity, s.angular_velocity);
        let q_state = [origin.x, origin.y, origin.z, q.w, q.i, q.j, q.k];
        let u_state = [v.x, v.y, v.z, w.x, w.y, w.z];
        recorder
            .record(s.t, &q_state, &u_state)
            .map_err(|e| e.to_string())?;
    }
    let recording = recorder.finish();
    let frames = recording.num_frames();
    let simulate_seconds = start.elapsed().as_secs_f64();

    let mut visuals = VisualModel::from_model(model);
    for (body, color) in [
        (robot.satellite(), Color::rgb(0x8a, 0x99, 0xa8)),
        (robot.yellow_arm(), Color::rgb(0xe3, 0xb5, 0x05)),
        (robot.green_arm(), Color::rgb(0x3a, 0x9a, 0x4a)),
    ] {
        visuals.set_color(body, color).map_err(|e| e.to_string())?;
    }
    let view = View {
        center: ViewCenter::CenterOfMass,
        ..View::default()
    };
    let scene = Scene::new(&visuals, &recording, &view).map_err(|e| e.to_string())?;
    let html = out.join("viewer.html");
    let html_options = HtmlOptions {
        title: "space robot (seed scenario), about the system centre of mass".into(),
        speed: 5.0,
        ..HtmlOptions::default()
    };
    let timed = Instant::now();
    write_html(&html, &scene, &html_options).map_err(|e| e.to_string())?;
    let html_seconds = timed.elapsed().as_secs_f64();
    let gif = out.join("animation.gif");
    let gif_options = GifOptions {
        width: GIF_SIZE.0,
        height: GIF_SIZE.1,
        fps: GIF_FPS,
        speed: GIF_SPEED,
        span: Some((0.0, GIF_SPAN.min(t_end))),
    };
    let timed = Instant::now();
    write_gif(&gif, &scene, &gif_options).map_err(|e| e.to_string())?;
    let gif_seconds = timed.elapsed().as_secs_f64();
    let png = out.join("animation.png");
    let timed = Instant::now();
    write_png(&png, &scene, STILL_T.min(t_end), GIF_SIZE.0, GIF_SIZE.1)
        .map_err(|e| e.to_string())?;
    let png_seconds = timed.elapsed().as_secs_f64();

    let mut files = Vec::new();
    for (path, seconds) in [(gif, gif_seconds), (png, png_seconds), (html, html_seconds)] {
        let size = std::fs::metadata(&path).map_err(|e| e.to_string())?.len();
        files.push((path, size, seconds));
    }
    Ok(Written {
        files,
        frames,
        simulate_seconds,
    })
}
