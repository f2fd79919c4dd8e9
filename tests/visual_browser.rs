//! The HTML viewer in a real headless browser (Chromium or Chrome): it opens
//! without console messages, draws where the Rust camera projects, two
//! screenshots at different times differ where the pendulum moves and agree
//! everywhere else, the time slider changes the drawn frame, and a contact's
//! point and force arrow are drawn where the camera projects them (hidden
//! by the check box, scaled by the arrow-scale choice).
//!
//! The browser is `$KANE_BROWSER`, else the first of `chromium`,
//! `chromium-browser`, `google-chrome`, `google-chrome-stable` on the PATH.
//! Without one each test prints that it is skipped (on the terminal, past
//! the test harness's capture) and passes, unless `KANE_REQUIRE_BROWSER=1`
//! (as `.ci/run` sets when it has a browser), which makes it fail.

mod visual_scene;

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use kane::visual::{Color, HtmlOptions, Scene, View, write_html};

/// Window size; the canvas is the window minus the 44-pixel control bar.
const W: u32 = 640;
const H: u32 = 480;
const CANVAS_H: u32 = H - 44;
/// A browser that has not finished by then has hung.
const TIMEOUT: Duration = Duration::from_secs(60);

fn browser() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("KANE_BROWSER") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ]
    .iter()
    .flat_map(|name| std::env::split_paths(&path).map(move |dir| dir.join(name)))
    .find(|p| p.is_file())
}

/// The browser, or `None` after saying loudly that the test is skipped.
fn browser_or_skip(test: &str) -> Option<PathBuf> {
    let found = browser();
    if found.is_none() {
        if std::env::var_os("KANE_REQUIRE_BROWSER").is_some_and(|v| v == "1") {
            panic!("{test}: no browser found and KANE_REQUIRE_BROWSER=1");
        }
        // Straight to the terminal: the harness captures print! output.
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED {test}: no Chromium/Chrome found (apt-get install chromium, or set KANE_BROWSER)"
        );
    }
    found
}

/// A scratch directory for this test process.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kane-visual-browser-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

struct Run {
    stdout: String,
    /// The page's console messages (Chromium logs each as `...:CONSOLE...`).
    console: Vec<String>,
}

/// Runs the headless browser on `url` with `extra` arguments.
fn run(browser: &Path, url: &str, extra: &[String]) -> Run {
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let profile = scratch().join(format!("profile-{n}"));
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--window-size={W},{H}"))
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the browser starts");
    // Read both pipes on threads so that neither fills up and blocks it.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out, &mut s).ok();
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut err, &mut s).ok();
        s
    });
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > TIMEOUT {
            child.kill().ok();
            child.wait().ok();
            panic!("the browser did not finish within {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let stderr = err.join().unwrap();
    std::fs::remove_dir_all(&profile).ok();
    Run {
        stdout: out.join().unwrap(),
        console: stderr
            .lines()
            .filter(|l| l.contains(":CONSOLE"))
            .map(str::to_owned)
            .collect(),
    }
}

/// The pendulum's viewer page, written once per process.
fn page() -> &'static (PathBuf, Scene, visual_scene::Pendulum) {
    static PAGE: OnceLock<(PathBuf, Scene, visual_scene::Pendulum)> = OnceLock::new();
    PAGE.get_or_init(|| {
        let p = visual_scene::pendulum();
        let scene = visual_scene::scene(&p, &View::default());
        let path = scratch().join("viewer.html");
        let options = HtmlOptions {
            title: "pendulum".into(),
            ..HtmlOptions::default()
        };
        write_html(&path, &scene, &options).unwrap();
        (path, scene, p)
    })
}

fn url(path: &Path, hash: &str) -> String {
    format!("file://{}#{hash}", path.display())
}

/// An RGB screenshot of the page at `hash`, taken once per process and
/// checked for console messages.
struct Shot {
    rgb: Vec<u8>,
}

impl Shot {
    fn at(&self, x: f64, y: f64) -> [u8; 3] {
        let i = 3 * (y.round() as usize * W as usize + x.round() as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

fn shot(browser: &Path, hash: &str) -> Arc<Shot> {
    shot_of(browser, &page().0, hash)
}

/// As [`shot`], of the page at `path`.
fn shot_of(browser: &Path, path: &Path, hash: &str) -> Arc<Shot> {
    static SHOTS: OnceLock<Mutex<HashMap<String, Arc<Shot>>>> = OnceLock::new();
    let shots = SHOTS.get_or_init(Default::default);
    let key = format!("{}#{hash}", path.display());
    if let Some(s) = shots.lock().unwrap().get(&key) {
        return s.clone();
    }
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let file = scratch().join(format!("shot-{stem}-{}.png", hash.replace(['&', '='], "_")));
    let run = run(
        browser,
        &url(path, hash),
        &[format!("--screenshot={}", file.display())],
    );
    assert!(
        run.console.is_empty(),
        "console messages at #{hash}: {:?}",
        run.console
    );
    let decoder = png::Decoder::new(std::fs::File::open(&file).expect("a screenshot"));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (W, H));
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("unexpected screenshot format {other:?}"),
    };
    let rgb = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let s = Arc::new(Shot { rgb });
    shots.lock().unwrap().insert(key, s.clone());
    s
}

/// Pixel of the centre of `body` at time `t`, as the Rust camera projects it.
fn projected(scene: &Scene, body: kane::BodyId, t: f64) -> (f64, f64, f64) {
    let c = scene.pose_at(t, body).unwrap().translation.vector;
    scene
        .camera()
        .project(&c, f64::from(W), f64::from(CANVAS_H))
        .unwrap()
}

#[test]
fn viewer_opens_without_console_messages_and_is_self_contained() {
    let Some(browser) = browser_or_skip("viewer_opens_without_console_messages") else {
        return;
    };
    let (path, _, _) = page();
    let html = std::fs::read_to_string(path).unwrap();
    for needle in ["http://", "https://", " src=", "<link", "import("] {
        assert!(!html.contains(needle), "the page refers to `{needle}`");
    }
    let run_ok = run(&browser, &url(path, "t=0.5&paused"), &["--dump-dom".into()]);
    assert!(run_ok.console.is_empty(), "console: {:?}", run_ok.console);
    assert!(
        run_ok.stdout.contains("data-ready=\"1\""),
        "the script did not finish"
    );
    // 201 frames over 4 s: t = 0.5 s is frame 25.
    assert!(
        run_ok.stdout.contains("data-frame=\"25\""),
        "{}",
        &run_ok.stdout[..400.min(run_ok.stdout.len())]
    );

    // The detector works: a page whose script throws is caught.
    let broken = scratch().join("broken.html");
    std::fs::write(
        &broken,
        html.replacen("\"use strict\";", "\"use strict\"; noSuchFunction();", 1),
    )
    .unwrap();
    let run_bad = run(&browser, &url(&broken, "paused"), &["--dump-dom".into()]);
    assert!(
        run_bad.console.iter().any(|l| l.contains("noSuchFunction")),
        "the thrown error was not seen: {:?}",
        run_bad.console
    );
    assert!(!run_bad.stdout.contains("data-ready"));
}

#[test]
fn screenshots_differ_where_the_pendulum_moves_and_nowhere_else() {
    let Some(browser) = browser_or_skip("screenshots_differ_where_the_pendulum_moves") else {
        return;
    };
    let (_, scene, p) = page();
    let (a, b) = (shot(&browser, "t=0&paused"), shot(&browser, "t=1&paused"));

    // The browser draws where the Rust camera projects: the bob's centre has
    // the bob's fill colour (palette colour 2 shaded by 0.9; see draw.rs).
    let bob_fill = {
        let c = Color::palette(p.bob.index());
        let k = |x: u8| (f64::from(x) * 0.9).round() as u8;
        [k(c.r), k(c.g), k(c.b)]
    };
    let near = |x: [u8; 3], y: [u8; 3]| x.iter().zip(y).all(|(p, q)| p.abs_diff(q) <= 2);
    // A point of the bob beyond its centre, away from the rod's end (which
    // is drawn over the centre).
    let bob_point = |t: f64| {
        let c = scene.pose_at(t, p.bob).unwrap().translation.vector;
        let hinge = scene.pose_at(t, p.rod).unwrap().translation.vector;
        let x = c + (c - hinge).normalize() * (0.6 * 0.12);
        scene
            .camera()
            .project(&x, f64::from(W), f64::from(CANVAS_H))
            .unwrap()
    };
    let (b0, b1) = (bob_point(0.0), bob_point(1.0));
    assert!(
        near(a.at(b0.0, b0.1), bob_fill),
        "t=0: {:?} at the bob",
        a.at(b0.0, b0.1)
    );
    assert!(
        near(b.at(b1.0, b1.1), bob_fill),
        "t=1: {:?} at the bob",
        b.at(b1.0, b1.1)
    );
    // ... and it moved away from each place.
    assert!(!near(a.at(b1.0, b1.1), bob_fill));
    assert!(!near(b.at(b0.0, b0.1), bob_fill));

    // Every pixel that differs lies within the projected bounding circle
    // (plus 3 pixels of anti-aliasing) of the rod or the bob at either time.
    let mut circles = Vec::new();
    for body in [p.rod, p.bob] {
        let radius = match body {
            b if b == p.rod => 0.5 * visual_scene::L + 0.02 * visual_scene::L,
            _ => 0.12,
        };
        for t in [0.0, 1.0] {
            // The rod's bounding sphere is about its mass centre.
            let pose = scene.pose_at(t, body).unwrap();
            let centre = if body == p.rod {
                pose * nalgebra::Point3::new(0.0, 0.0, -0.5 * visual_scene::L)
            } else {
                nalgebra::Point3::from(pose.translation.vector)
            };
            let (x, y, depth) = scene
                .camera()
                .project(&centre.coords, f64::from(W), f64::from(CANVAS_H))
                .unwrap();
            let focal = 0.5 * f64::from(CANVAS_H) / (0.5 * scene.camera().fov_y).tan();
            circles.push((x, y, focal * radius / depth + 3.0));
        }
    }
    let mut differing = 0;
    for y in 0..CANVAS_H {
        for x in 0..W {
            let (xf, yf) = (f64::from(x), f64::from(y));
            if a.at(xf, yf) != b.at(xf, yf) {
                differing += 1;
                assert!(
                    circles
                        .iter()
                        .any(|&(cx, cy, r)| (xf - cx).hypot(yf - cy) <= r),
                    "pixel ({x}, {y}) changed away from the pendulum"
                );
            }
        }
    }
    assert!(differing > 500, "only {differing} pixels changed");
    // The base, which never moves, is drawn (not background) and unchanged.
    let base = projected(scene, p.base, 0.0);
    assert_eq!(a.at(base.0, base.1), b.at(base.0, base.1));
    assert_ne!(a.at(base.0, base.1), [0xf4, 0xf5, 0xf7]);
}

#[test]
fn time_slider_changes_the_drawn_frame() {
    let Some(browser) = browser_or_skip("time_slider_changes_the_drawn_frame") else {
        return;
    };
    let (path, _, _) = page();
    // slider=0.25: the script sets the slider to a quarter of the 4 s span
    // and fires its input event, as a drag does.
    let dom = run(
        &browser,
        &url(path, "t=0&paused&slider=0.25"),
        &["--dump-dom".into()],
    );
    assert!(dom.console.is_empty(), "console: {:?}", dom.console);
    assert!(
        dom.stdout.contains("data-frame=\"50\""),
        "slider did not reach frame 50"
    );
    assert!(dom.stdout.contains("data-t=\"1.000000\""));
    let slid = shot(&browser, "t=0&paused&slider=0.25");
    let at_0 = shot(&browser, "t=0&paused");
    let at_1 = shot(&browser, "t=1&paused");
    let canvas = 3 * (W * CANVAS_H) as usize;
    assert_ne!(
        slid.rgb[..canvas],
        at_0.rgb[..canvas],
        "the frame did not change"
    );
    assert_eq!(
        slid.rgb[..canvas],
        at_1.rgb[..canvas],
        "the slider drew another time"
    );
}

#[test]
fn contact_point_and_force_arrow_are_drawn_where_they_project() {
    let Some(browser) = browser_or_skip("contact_point_and_force_arrow_are_drawn") else {
        return;
    };
    let (scene, p, tip, style) = visual_scene::contact::held_scene(true);
    let path = scratch().join("contact.html");
    write_html(&path, &scene, &HtmlOptions::default()).unwrap();
    // The page counts the arrows it drew.
    for (hash, arrows) in [("t=0&paused", "1"), ("t=0&paused&contacts=0", "0")] {
        let dom = run(&browser, &url(&path, hash), &["--dump-dom".into()]);
        assert!(
            dom.console.is_empty(),
            "console at #{hash}: {:?}",
            dom.console
        );
        assert!(
            dom.stdout.contains(&format!("data-arrows=\"{arrows}\"")),
            "#{hash}: expected {arrows} arrows"
        );
    }
    let (wf, hf) = (f64::from(W), f64::from(CANVAS_H));
    let px = |v: &nalgebra::Vector3<f64>| visual_scene::contact::pixel(scene.camera(), v, wf, hf);
    let (a, b) = (px(&p), px(&tip));
    let along = |s: f64| (a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1));
    let rgb_of = |c: Color| [c.r, c.g, c.b];
    let near = |x: [u8; 3], y: [u8; 3]| x.iter().zip(y).all(|(p, q)| p.abs_diff(q) <= 8);
    let (point, force) = (rgb_of(style.point_color), rgb_of(style.force_color));

    let shown = shot_of(&browser, &path, "t=0&paused");
    assert!(
        near(shown.at(a.0, a.1), point),
        "{:?} at the point",
        shown.at(a.0, a.1)
    );
    for s in [0.3, 0.5, 0.8] {
        let (x, y) = along(s);
        assert!(near(shown.at(x, y), force), "{s}: {:?}", shown.at(x, y));
    }
    for s in [1.3, -0.5] {
        let (x, y) = along(s);
        assert!(
            !near(shown.at(x, y), force),
            "{s}: arrow drawn beyond its ends"
        );
    }
    // The head is at the tip, not at the point.
    let (head, tail) = visual_scene::contact::beside_arrow(a, b);
    assert!(
        near(shown.at(head.0, head.1), force),
        "{:?} beside the head",
        shown.at(head.0, head.1)
    );
    assert!(!near(shown.at(tail.0, tail.1), force), "a head at the tail");
    // Twice the scale: the arrow reaches 1.6 times as far.
    let doubled = shot_of(&browser, &path, "t=0&paused&fscale=2");
    let (x, y) = along(1.6);
    assert!(
        near(doubled.at(x, y), force),
        "{:?} at 1.6",
        doubled.at(x, y)
    );
    // Hidden by the check box.
    let hidden = shot_of(&browser, &path, "t=0&paused&contacts=0");
    assert!(!near(hidden.at(a.0, a.1), point));
    for s in [0.3, 0.5, 0.8] {
        let (x, y) = along(s);
        assert!(!near(hidden.at(x, y), force), "{s}: drawn while hidden");
    }
}
