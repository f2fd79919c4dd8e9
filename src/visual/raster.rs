//! Pictures of a scene: animated GIFs and PNG stills (cargo feature `gif`).
//!
//! Frames are drawn with plotters' bitmap rasterizer from the same draw list
//! and projection as the HTML viewer, then encoded with `gif` / `png`.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::Color as _;

use super::draw::{self, Primitive};
use super::model::Color;
use super::scene::Scene;
use super::{VisualError, try_vec};

/// Largest image side accepted, pixels.
const MAX_SIDE: u32 = 4096;
/// Largest number of GIF frames accepted.
const MAX_FRAMES: usize = 100_000;

/// Options of [`write_gif`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GifOptions {
    /// Image width, pixels (1..=4096). Default 480.
    pub width: u32,
    /// Image height, pixels (1..=4096). Default 360.
    pub height: u32,
    /// Frames per second of playback, in (0, 50]. GIF stores the delay
    /// between frames in whole centiseconds: the delay is
    /// `d = round(100 / fps)` cs (so 15 fps plays at 100/7 ≈ 14.3 fps), and the
    /// frames are sampled `speed · d / 100` simulated seconds apart, so that
    /// the animation plays at exactly `speed`. Default 20.
    pub fps: f64,
    /// Simulated seconds per second of playback, finite and positive.
    /// Default 1.
    pub speed: f64,
    /// The simulated time span `(t_start, t_end)`, s, within the recording,
    /// `t_start < t_end`; `None` (default) for the whole recording.
    pub span: Option<(f64, f64)>,
}

impl Default for GifOptions {
    fn default() -> Self {
        GifOptions {
            width: 480,
            height: 360,
            fps: 20.0,
            speed: 1.0,
            span: None,
        }
    }
}

/// What [`write_gif`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct GifInfo {
    /// The simulated time of each frame, s.
    pub frame_times: Vec<f64>,
    /// Delay between frames, centiseconds.
    pub delay_centiseconds: u16,
}

impl GifOptions {
    /// The frame delay (cs) and the frame times for `scene`:
    /// `t_start + k · speed · d / 100` for `k = 0, 1, ...` up to `t_end`
    /// (a last time within 10⁻⁹ of a step of `t_end` counts as `t_end`).
    pub fn frame_times(&self, scene: &Scene) -> Result<(u16, Vec<f64>), VisualError> {
        let bad = |name, value, reason| {
            Err(VisualError::InvalidParameter {
                context: "GIF options".into(),
                name,
                value,
                reason,
            })
        };
        check_size(self.width, self.height)?;
        if !(self.fps > 0.0 && self.fps <= 50.0) {
            return bad("fps", self.fps, "must lie in (0, 50]");
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return bad("speed", self.speed, "must be finite and positive");
        }
        let times = scene.times();
        let (first, last) = (times[0], times[times.len() - 1]);
        let (t0, t1) = self.span.unwrap_or((first, last));
        if !(t0 >= first && t0 <= last) {
            return bad("span.0", t0, "must lie in the recorded span");
        }
        if !(t1 >= first && t1 <= last) {
            return bad("span.1", t1, "must lie in the recorded span");
        }
        // Both are in the recorded span here, so neither is NaN.
        if self.span.is_some() && t1 <= t0 {
            return bad("span.1", t1, "must exceed span.0");
        }
        let delay = (100.0 / self.fps).round().clamp(2.0, f64::from(u16::MAX)) as u16;
        let dt = self.speed * f64::from(delay) / 100.0;
        let steps = ((t1 - t0) / dt + 1e-9).floor();
        if steps.is_nan() || steps >= MAX_FRAMES as f64 {
            return Err(VisualError::TooLarge {
                what: "GIF frames",
                len: if steps.is_finite() {
                    steps as usize
                } else {
                    usize::MAX
                },
            });
        }
        let n = steps as usize + 1;
        let mut out = try_vec("GIF frame times", n)?;
        out.extend((0..n).map(|k| (t0 + k as f64 * dt).min(t1)));
        Ok((delay, out))
    }
}

/// A palette of at most 256 colours and the pixels of `rgb` as indices into
/// it. The palette holds the most frequent colours (the flat-shaded faces
/// and the background, kept exactly); rarer ones (anti-aliased edges) map to
/// their nearest palette colour. Cheaper and steadier from frame to frame
/// than a general quantizer.
fn indexed(rgb: &[u8]) -> (Vec<u8>, Vec<u8>) {
    use std::collections::HashMap;
    let key = |p: &[u8]| u32::from(p[0]) << 16 | u32::from(p[1]) << 8 | u32::from(p[2]);
    let mut counts: HashMap<u32, u32> = HashMap::new();
    for p in rgb.chunks_exact(3) {
        *counts.entry(key(p)).or_insert(0) += 1;
    }
    let mut colors: Vec<(u32, u32)> = counts.into_iter().collect();
    // Most frequent first; ties by colour, so the result is deterministic.
    colors.sort_unstable_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    colors.truncate(256);
    let palette: Vec<u8> = colors
        .iter()
        .flat_map(|&(c, _)| [(c >> 16) as u8, (c >> 8) as u8, c as u8])
        .collect();
    let mut index: HashMap<u32, u8> = colors
        .iter()
        .enumerate()
        .map(|(i, &(c, _))| (c, i as u8))
        .collect();
    let indices = rgb
        .chunks_exact(3)
        .map(|p| {
            *index.entry(key(p)).or_insert_with(|| {
                let d = |q: &[u8]| -> i32 {
                    (0..3)
                        .map(|m| (i32::from(p[m]) - i32::from(q[m])).pow(2))
                        .sum()
                };
                palette
                    .chunks_exact(3)
                    .enumerate()
                    .min_by_key(|(_, q)| d(q))
                    .map_or(0, |(i, _)| i as u8)
            })
        })
        .collect();
    (palette, indices)
}

/// The smallest rectangle `(x0, y0, x1, y1)` (end exclusive) holding every
/// pixel where the RGB images `a` and `b` differ; one pixel if none does.
fn changed_rectangle(a: &[u8], b: &[u8], w: usize, h: usize) -> (usize, usize, usize, usize) {
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for row in 0..h {
        let line = 3 * row * w..3 * (row + 1) * w;
        let (ra, rb) = (&a[line.clone()], &b[line]);
        if ra == rb {
            continue;
        }
        let first = (0..w)
            .find(|&x| ra[3 * x..3 * x + 3] != rb[3 * x..3 * x + 3])
            .unwrap_or(0);
        let last = (0..w)
            .rev()
            .find(|&x| ra[3 * x..3 * x + 3] != rb[3 * x..3 * x + 3])
            .unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last + 1);
        y0 = y0.min(row);
        y1 = row + 1;
    }
    if x1 == 0 {
        (0, 0, 1, 1)
    } else {
        (x0, y0, x1, y1)
    }
}

fn check_size(width: u32, height: u32) -> Result<(), VisualError> {
    for (name, v) in [("width", width), ("height", height)] {
        if !(1..=MAX_SIDE).contains(&v) {
            return Err(VisualError::InvalidParameter {
                context: "image size".into(),
                name,
                value: f64::from(v),
                reason: "must lie in 1..=4096 pixels",
            });
        }
    }
    Ok(())
}

fn io_error(path: &Path, e: impl std::fmt::Display) -> VisualError {
    VisualError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `scene` as an animated GIF (looping) to `path`: one frame per
/// [`GifOptions::frame_times`], drawn as the HTML viewer draws it (its
/// camera, trail and axes). After the first frame each stores only
/// the rectangle that changed.
pub fn write_gif(
    path: impl AsRef<Path>,
    scene: &Scene,
    options: &GifOptions,
) -> Result<GifInfo, VisualError> {
    let path = path.as_ref();
    let (delay, frame_times) = options.frame_times(scene)?;
    let (w, h) = (options.width, options.height);
    let file = File::create(path).map_err(|e| io_error(path, e))?;
    // Sizes were checked to fit u16.
    let mut encoder = gif::Encoder::new(BufWriter::new(file), w as u16, h as u16, &[])
        .map_err(|e| io_error(path, e))?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| io_error(path, e))?;
    let len = 3 * w as usize * h as usize;
    let mut rgb = try_vec::<u8>("GIF frame", len)?;
    rgb.resize(len, 0);
    let mut previous = try_vec::<u8>("GIF frame", len)?;
    let mut sub = try_vec::<u8>("GIF frame", len)?;
    for (k, &t) in frame_times.iter().enumerate() {
        render_into(&mut rgb, scene, t, w, h)?;
        // After the first frame only the rectangle that changed is stored,
        // drawn over the frame before (disposal "keep").
        let (x0, y0, x1, y1) = if k == 0 {
            (0, 0, w as usize, h as usize)
        } else {
            changed_rectangle(&previous, &rgb, w as usize, h as usize)
        };
        sub.clear();
        for row in y0..y1 {
            let at = 3 * (row * w as usize);
            sub.extend_from_slice(&rgb[at + 3 * x0..at + 3 * x1]);
        }
        let (palette, indices) = indexed(&sub);
        let mut frame = gif::Frame::from_palette_pixels(
            (x1 - x0) as u16,
            (y1 - y0) as u16,
            &indices,
            &palette,
            None,
        );
        frame.left = x0 as u16;
        frame.top = y0 as u16;
        frame.delay = delay;
        frame.dispose = gif::DisposalMethod::Keep;
        encoder.write_frame(&frame).map_err(|e| io_error(path, e))?;
        std::mem::swap(&mut previous, &mut rgb);
        rgb.clear();
        rgb.resize(len, 0);
    }
    Ok(GifInfo {
        frame_times,
        delay_centiseconds: delay,
    })
}

/// Writes the frame of `scene` at time `t` (clamped to the recording) as a
/// `width` x `height` PNG to `path`.
pub fn write_png(
    path: impl AsRef<Path>,
    scene: &Scene,
    t: f64,
    width: u32,
    height: u32,
) -> Result<(), VisualError> {
    let path = path.as_ref();
    let rgb = render_rgb(scene, t, width, height)?;
    let file = File::create(path).map_err(|e| io_error(path, e))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| io_error(path, e))?;
    writer.write_image_data(&rgb).map_err(|e| io_error(path, e))
}

/// The frame of `scene` at time `t` as `width · height` RGB pixels, row by
/// row from the top left (what [`write_png`] encodes).
pub fn render_rgb(scene: &Scene, t: f64, width: u32, height: u32) -> Result<Vec<u8>, VisualError> {
    check_size(width, height)?;
    let len = 3 * width as usize * height as usize;
    let mut rgb = try_vec::<u8>("image", len)?;
    rgb.resize(len, 0);
    render_into(&mut rgb, scene, t, width, height)?;
    Ok(rgb)
}

fn rgb(c: Color) -> RGBColor {
    RGBColor(c.r, c.g, c.b)
}

/// Pixel coordinates, kept within a margin of the image so that far
/// off-screen points cannot overflow the rasterizer.
fn px(p: (f64, f64), w: u32, h: u32) -> (i32, i32) {
    let lim = 4.0 * f64::from(w.max(h));
    (
        p.0.clamp(-lim, lim).round() as i32,
        p.1.clamp(-lim, lim).round() as i32,
    )
}

fn render_into(buf: &mut [u8], scene: &Scene, t: f64, w: u32, h: u32) -> Result<(), VisualError> {
    let draw_err = |e: &dyn std::fmt::Display| VisualError::Io {
        path: "(frame buffer)".into(),
        message: e.to_string(),
    };
    let root = BitMapBackend::with_buffer(buf, (w, h)).into_drawing_area();
    root.fill(&rgb(scene.background))
        .map_err(|e| draw_err(&e))?;
    let (trail, prims) = draw::frame(scene, t, f64::from(w), f64::from(h));
    if let Some((_, color)) = &scene.trail {
        // Break the path where a point is behind the eye.
        for run in trail.split(Option::is_none) {
            let pts: Vec<(i32, i32)> = run.iter().flatten().map(|&p| px(p, w, h)).collect();
            if pts.len() > 1 {
                root.draw(&PathElement::new(pts, rgb(*color).stroke_width(2)))
                    .map_err(|e| draw_err(&e))?;
            }
        }
    }
    for p in prims {
        match p {
            Primitive::Polygon {
                points,
                fill,
                stroke,
            } => {
                let pts: Vec<(i32, i32)> = points.iter().map(|&p| px(p, w, h)).collect();
                root.draw(&Polygon::new(pts.clone(), rgb(fill).filled()))
                    .map_err(|e| draw_err(&e))?;
                let mut closed = pts;
                closed.push(closed[0]);
                root.draw(&PathElement::new(closed, rgb(stroke.unwrap_or(fill))))
                    .map_err(|e| draw_err(&e))?;
            }
            Primitive::Line { a, b, width, color } => {
                let width = width.round().clamp(1.0, 64.0) as u32;
                root.draw(&PathElement::new(
                    vec![px(a, w, h), px(b, w, h)],
                    rgb(color).stroke_width(width),
                ))
                .map_err(|e| draw_err(&e))?;
                // Round caps, as the viewer's canvas draws them.
                if width > 2 {
                    for end in [a, b] {
                        root.draw(&Circle::new(px(end, w, h), width / 2, rgb(color).filled()))
                            .map_err(|e| draw_err(&e))?;
                    }
                }
            }
            Primitive::Disc {
                center,
                radius,
                fill,
                stroke,
            } => {
                let r = radius.clamp(0.5, 4.0 * f64::from(w.max(h))).round() as u32;
                root.draw(&Circle::new(px(center, w, h), r, rgb(fill).filled()))
                    .map_err(|e| draw_err(&e))?;
                root.draw(&Circle::new(px(center, w, h), r, rgb(stroke)))
                    .map_err(|e| draw_err(&e))?;
            }
        }
    }
    root.present().map_err(|e| draw_err(&e))?;
    Ok(())
}
