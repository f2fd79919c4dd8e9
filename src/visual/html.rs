//! The interactive viewer: one self-contained HTML file.

use std::fmt::Write as _;
use std::path::Path;

use super::VisualError;
use super::model::Geometry;
use super::scene::Scene;

/// The viewer's script, inlined into every file.
const SCRIPT: &str = include_str!("viewer.js");

/// Options of [`write_html`].
#[derive(Debug, Clone, PartialEq)]
pub struct HtmlOptions {
    /// Page title, also drawn in the corner. Default `"kane viewer"`.
    pub title: String,
    /// Initial playback speed, simulated seconds per second of playback
    /// (finite, positive; the page offers 0.1x to 100x as well). Default 1.
    pub speed: f64,
    /// Start playing when the page opens. Default true.
    pub autoplay: bool,
}

impl Default for HtmlOptions {
    fn default() -> Self {
        HtmlOptions {
            title: "kane viewer".into(),
            speed: 1.0,
            autoplay: true,
        }
    }
}

/// Writes the viewer of `scene` to `path` (see [`html_string`]).
pub fn write_html(
    path: impl AsRef<Path>,
    scene: &Scene,
    options: &HtmlOptions,
) -> Result<(), VisualError> {
    let page = html_string(scene, options)?;
    std::fs::write(path.as_ref(), page).map_err(|e| VisualError::Io {
        path: path.as_ref().display().to_string(),
        message: e.to_string(),
    })
}

/// The viewer of `scene` as one HTML page: a canvas, play/pause, a time
/// slider, the playback speed, a camera that the mouse orbits (drag) and
/// zooms (wheel), the inertial axes and the trail if the view has them. The
/// script and the data are inline, so the file opens without network access.
///
/// The address can select a time and pause: `viewer.html#t=12.5&paused`.
///
/// The trajectory is embedded as JSON, rounded for display: positions to
/// `10^(⌊log10 R⌋ − 6)` m for a scene of radius R (at most 10⁻⁶ R),
/// quaternion components to 10⁻⁶; the times are exact. Contacts (if the
/// recording has them) are embedded per frame: points as positions, unit
/// normals to 10⁻⁶, forces to `10^(⌊log10 F⌋ − 6)` N for the largest force
/// F. The page draws them as [`ContactStyle`](super::ContactStyle) says,
/// with a check box to hide them and a choice of arrow scale (¼× to 4× of
/// the scene's [`force_scale`](Scene::force_scale)); the address can set
/// both: `#contacts=0`, `#fscale=2`.
pub fn html_string(scene: &Scene, options: &HtmlOptions) -> Result<String, VisualError> {
    if !(options.speed.is_finite() && options.speed > 0.0) {
        return Err(VisualError::InvalidParameter {
            context: "HTML viewer".into(),
            name: "speed",
            value: options.speed,
            reason: "must be finite and positive",
        });
    }
    let data = scene_json(scene, options);
    let mut page = String::new();
    page.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
    );
    page.push_str(&html_escape(&options.title));
    page.push_str(
        "</title>\n<style>\n\
         html, body { margin: 0; height: 100%; overflow: hidden; font: 14px sans-serif; }\n\
         canvas { display: block; touch-action: none; cursor: grab; }\n\
         #bar { position: fixed; left: 0; right: 0; bottom: 0; height: 44px; box-sizing: border-box;\n\
           display: flex; align-items: center; gap: 10px; padding: 0 10px; background: #e4e6ea; }\n\
         #time { flex: 1; }\n\
         #label { min-width: 13em; font-variant-numeric: tabular-nums; }\n\
         </style>\n</head>\n<body>\n<canvas id=\"view\"></canvas>\n<div id=\"bar\">\n\
         <button id=\"play\">pause</button>\n\
         <input id=\"time\" type=\"range\" aria-label=\"time\">\n\
         <span id=\"label\"></span>\n\
         <label>speed <select id=\"speed\"></select></label>\n\
         <label><input id=\"trail\" type=\"checkbox\" checked> trail</label>\n\
         <span id=\"contactControls\"><label><input id=\"contacts\" type=\"checkbox\" checked> contacts</label>\n\
         <label>arrows <select id=\"fscale\"></select></label></span>\n\
         <button id=\"reset\">reset view</button>\n\
         </div>\n<script type=\"application/json\" id=\"kane-data\">",
    );
    page.push_str(&data);
    page.push_str("</script>\n<script>\n");
    page.push_str(SCRIPT);
    page.push_str("</script>\n</body>\n</html>\n");
    Ok(page)
}

/// The scene as the JSON object the script reads.
fn scene_json(scene: &Scene, options: &HtmlOptions) -> String {
    // Decimals of positions: resolution 10^(floor(log10 R) - 6) m.
    let decimals = (6 - scene.radius.log10().floor() as i32).clamp(0, 15) as usize;
    let mut s = String::with_capacity(64 + scene.poses.len() * 64);
    s.push_str("{\"title\":");
    json_string(&mut s, &options.title);
    s.push_str(",\"names\":[");
    for (k, name) in scene.names.iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        json_string(&mut s, name);
    }
    s.push_str("],\"visuals\":[");
    for (k, visuals) in scene.visuals.iter().enumerate() {
        s.push_str(if k > 0 { ",[" } else { "[" });
        for (m, v) in visuals.iter().enumerate() {
            if m > 0 {
                s.push(',');
            }
            match v.geometry {
                Geometry::Box { size } => {
                    s.push_str("{\"k\":\"box\",\"s\":[");
                    push_numbers(&mut s, size.iter().copied(), decimals);
                    s.push(']');
                }
                Geometry::Cylinder { radius, length } => {
                    s.push_str("{\"k\":\"cyl\"");
                    let _ = write!(
                        s,
                        ",\"r\":{},\"l\":{}",
                        fixed(radius, decimals),
                        fixed(length, decimals)
                    );
                }
                Geometry::Rod { length, radius } => {
                    s.push_str("{\"k\":\"rod\"");
                    let _ = write!(
                        s,
                        ",\"r\":{},\"l\":{}",
                        fixed(radius, decimals),
                        fixed(length, decimals)
                    );
                }
                Geometry::Sphere { radius } => {
                    let _ = write!(s, "{{\"k\":\"sph\",\"r\":{}", fixed(radius, decimals));
                }
            }
            s.push_str(",\"p\":[");
            push_pose(&mut s, &v.placement, decimals);
            let _ = write!(s, "],\"c\":\"{}\"}}", v.color.hex());
        }
        s.push(']');
    }
    s.push_str("],\"times\":[");
    for (i, t) in scene.times.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        // Shortest representation that reads back to the same f64.
        let _ = write!(s, "{t:?}");
    }
    s.push_str("],\"poses\":[");
    for (i, pose) in scene.poses.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        push_pose(&mut s, pose, decimals);
    }
    s.push_str("],\"trail\":");
    match &scene.trail {
        Some((points, color)) => {
            s.push('[');
            push_numbers(
                &mut s,
                points.iter().flat_map(|p| p.iter().copied()),
                decimals,
            );
            let _ = write!(s, "],\"trailColor\":\"{}\"", color.hex());
        }
        None => s.push_str("null,\"trailColor\":\"#000000\""),
    }
    push_contacts(&mut s, scene, decimals);
    let c = &scene.camera;
    let _ = write!(
        s,
        ",\"camera\":{{\"azimuth\":{:?},\"elevation\":{:?},\"distance\":{:?},\"fov\":{:?}}}",
        c.azimuth, c.elevation, c.distance, c.fov_y
    );
    let _ = write!(
        s,
        ",\"axes\":{:?},\"background\":\"{}\",\"speed\":{:?},\"autoplay\":{}}}",
        scene.axes_length,
        scene.background.hex(),
        options.speed,
        options.autoplay
    );
    s
}

/// `,"contacts":{...}`: per frame the start of its contacts, then the
/// points (relative to the view centre, `decimals` decimals), the unit
/// normals (10⁻⁶) and the forces (to `10^(⌊log10 F⌋ − 6)` N for a largest
/// force F), the arrow scale (m/N) and the style.
fn push_contacts(s: &mut String, scene: &Scene, decimals: usize) {
    let max_force = scene
        .contacts
        .iter()
        .map(|c| c.force.norm())
        .fold(0.0, f64::max);
    let force_decimals = if max_force > 0.0 {
        (6 - max_force.log10().floor() as i32).clamp(0, 15) as usize
    } else {
        6
    };
    s.push_str(",\"contacts\":{\"start\":[");
    for (i, start) in scene.contact_start.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{start}");
    }
    s.push_str("],\"p\":[");
    push_numbers(
        s,
        scene.contacts.iter().flat_map(|c| c.point.iter().copied()),
        decimals,
    );
    s.push_str("],\"n\":[");
    push_numbers(
        s,
        scene.contacts.iter().flat_map(|c| c.normal.iter().copied()),
        6,
    );
    s.push_str("],\"f\":[");
    push_numbers(
        s,
        scene.contacts.iter().flat_map(|c| c.force.iter().copied()),
        force_decimals,
    );
    let style = &scene.contact_style;
    let _ = write!(
        s,
        "],\"scale\":{:?},\"show\":{},\"pointColor\":\"{}\",\"forceColor\":\"{}\"}}",
        scene.force_scale,
        style.show,
        style.point_color.hex(),
        style.force_color.hex()
    );
}

fn push_pose(s: &mut String, pose: &nalgebra::Isometry3<f64>, decimals: usize) {
    let p = &pose.translation.vector;
    let q = pose.rotation.quaternion();
    push_numbers(s, [p.x, p.y, p.z].into_iter(), decimals);
    s.push(',');
    push_numbers(s, [q.w, q.i, q.j, q.k].into_iter(), 6);
}

fn push_numbers(s: &mut String, values: impl Iterator<Item = f64>, decimals: usize) {
    for (i, v) in values.enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(&fixed(v, decimals));
    }
}

/// `v` with `decimals` decimals, trailing zeros dropped, `-0` as `0`.
/// Non-finite values (which a checked scene does not hold) become 0, as JSON
/// has no NaN.
fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let mut text = format!("{v:.decimals$}");
    if text.contains('.') {
        let trimmed = text.trim_end_matches('0').trim_end_matches('.').len();
        text.truncate(trimmed);
    }
    if text == "-0" {
        text = "0".into();
    }
    text
}

/// A JSON string literal that is also safe inside `<script>`: `<` is
/// written `\u003c`, so no `</script>` can occur.
fn json_string(s: &mut String, text: &str) {
    s.push('"');
    for ch in text.chars() {
        match ch {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            '<' => s.push_str("\\u003c"),
            c if (c as u32) < 0x20 || c == '\u{2028}' || c == '\u{2029}' => {
                let _ = write!(s, "\\u{:04x}", c as u32);
            }
            c => s.push(c),
        }
    }
    s.push('"');
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_rounded_by_the_documented_rule() {
        assert_eq!(fixed(0.5, 6), "0.5");
        assert_eq!(fixed(-1.23456789, 6), "-1.234568");
        assert_eq!(fixed(-0.0000001, 6), "0");
        assert_eq!(fixed(1200.0, 0), "1200");
        assert_eq!(fixed(f64::NAN, 3), "0");
    }

    #[test]
    fn strings_cannot_close_the_script() {
        let mut s = String::new();
        json_string(&mut s, "a</script>\"\\\n");
        assert_eq!(s, "\"a\\u003c/script>\\\"\\\\\\u000a\"");
    }
}
