//! The animated GIF: it decodes, has the requested number of frames, size and
//! delay, its frames change where the pendulum swings and nowhere else, and
//! each frame is the still the PNG path renders at that time.
#![cfg(feature = "gif")]

mod visual_scene;

use kane::visual::{GifOptions, View, VisualError, render_rgb, write_gif, write_png};

/// Decodes a GIF into full RGB frames (applying each frame's rectangle over
/// the one before, as the "keep" disposal says), with the delays.
fn decode(path: &std::path::Path) -> (u16, u16, Vec<Vec<u8>>, Vec<u16>) {
    let file = std::fs::File::open(path).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(file).unwrap();
    let (w, h) = (decoder.width(), decoder.height());
    let mut canvas = vec![0u8; 3 * w as usize * h as usize];
    let (mut frames, mut delays) = (Vec::new(), Vec::new());
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        for row in 0..frame.height as usize {
            for col in 0..frame.width as usize {
                let src = 4 * (row * frame.width as usize + col);
                let (x, y) = (frame.left as usize + col, frame.top as usize + row);
                let dst = 3 * (y * w as usize + x);
                canvas[dst..dst + 3].copy_from_slice(&frame.buffer[src..src + 3]);
            }
        }
        frames.push(canvas.clone());
        delays.push(frame.delay);
    }
    (w, h, frames, delays)
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("kane-visual-gif-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn gif_has_the_requested_frames_and_size_and_moves() {
    let p = visual_scene::pendulum();
    let scene = visual_scene::scene(&p, &View::default());
    // 10 fps at 0.5x over 0.2..3.2 s: delay 10 cs, frames 0.05 s of
    // simulated time apart, 3 / 0.05 + 1 = 61 frames.
    let options = GifOptions {
        width: 160,
        height: 120,
        fps: 10.0,
        speed: 0.5,
        span: Some((0.2, 3.2)),
    };
    let path = temp("pendulum.gif");
    let info = write_gif(&path, &scene, &options).unwrap();
    assert_eq!(info.delay_centiseconds, 10);
    assert_eq!(info.frame_times.len(), 61);
    assert!((info.frame_times[60] - 3.2).abs() < 1e-12);
    let (w, h, frames, delays) = decode(&path);
    assert_eq!((w, h), (160, 120));
    assert_eq!(frames.len(), 61);
    assert!(delays.iter().all(|&d| d == 10));

    // Each decoded frame is the still at its time: exactly, except pixels
    // whose colour fell outside the 256 most frequent (anti-aliased edges).
    for (k, frame) in frames.iter().enumerate().step_by(15) {
        let still = render_rgb(&scene, info.frame_times[k], 160, 120).unwrap();
        let same = frame
            .chunks(3)
            .zip(still.chunks(3))
            .filter(|(a, b)| a == b)
            .count();
        assert!(
            same as f64 >= 0.99 * f64::from(160 * 120),
            "frame {k}: {same} pixels agree"
        );
    }

    // Frames change over time, and only where the pendulum moves: around
    // the base (which never moves) and in the far corners nothing changes.
    let camera = *scene.camera();
    let base = camera
        .project(
            &scene.pose_at(0.0, p.base).unwrap().translation.vector,
            160.0,
            120.0,
        )
        .unwrap();
    let pixel = |f: &Vec<u8>, x: f64, y: f64| {
        let i = 3 * (y.round() as usize * 160 + x.round() as usize);
        [f[i], f[i + 1], f[i + 2]]
    };
    let bob_px = |t: f64| {
        let c = scene.pose_at(t, p.bob).unwrap().translation.vector;
        camera.project(&c, 160.0, 120.0).unwrap()
    };
    let mut moving_pairs = 0;
    for (k, pair) in frames.windows(2).enumerate() {
        let (a, b) = (bob_px(info.frame_times[k]), bob_px(info.frame_times[k + 1]));
        // Where the bob's centre moves by 1.5 pixels or more the frames must
        // differ (near the turning points it may move less than a pixel).
        if (a.0 - b.0).hypot(a.1 - b.1) >= 1.5 {
            moving_pairs += 1;
            assert_ne!(pair[0], pair[1], "frames {k} and {} are equal", k + 1);
        }
        assert_eq!(
            pixel(&pair[0], base.0, base.1),
            pixel(&pair[1], base.0, base.1)
        );
        assert_eq!(pixel(&pair[0], 2.0, 117.0), pixel(&pair[1], 2.0, 117.0));
    }
    // The check above must have had work to do (31 of the 60 steps here).
    assert!(
        moving_pairs >= 20,
        "{moving_pairs} of 60 steps move the bob visibly"
    );
    let bg = [0xf4, 0xf5, 0xf7];
    assert_ne!(pixel(&frames[0], base.0, base.1), bg, "the base is drawn");
    std::fs::remove_file(&path).ok();
}

#[test]
fn frame_times_follow_the_centisecond_rule() {
    let p = visual_scene::pendulum();
    let scene = visual_scene::scene(&p, &View::default());
    // 15 fps: 100/15 = 6.67 cs rounds to 7 cs; frames 0.07 s apart at 1x;
    // the whole 4 s recording: floor(4 / 0.07) + 1 = 58 frames.
    let options = GifOptions {
        fps: 15.0,
        ..GifOptions::default()
    };
    let (delay, times) = options.frame_times(&scene).unwrap();
    assert_eq!(delay, 7);
    assert_eq!(times.len(), 58);
    assert!((times[57] - 57.0 * 0.07).abs() < 1e-12);
    for bad in [
        GifOptions {
            fps: 0.0,
            ..options
        },
        GifOptions {
            fps: 60.0,
            ..options
        },
        GifOptions {
            fps: f64::NAN,
            ..options
        },
        GifOptions {
            speed: -1.0,
            ..options
        },
        GifOptions {
            width: 0,
            ..options
        },
        GifOptions {
            height: 5000,
            ..options
        },
        GifOptions {
            span: Some((1.0, 0.5)),
            ..options
        },
        GifOptions {
            span: Some((-1.0, 2.0)),
            ..options
        },
        GifOptions {
            span: Some((0.0, 9.0)),
            ..options
        },
    ] {
        assert!(
            matches!(
                bad.frame_times(&scene),
                Err(VisualError::InvalidParameter { .. })
            ),
            "{bad:?}"
        );
    }
    // Ten million frames are refused before any is drawn.
    let many = GifOptions {
        fps: 50.0,
        speed: 1e-6,
        ..options
    };
    assert!(matches!(
        many.frame_times(&scene),
        Err(VisualError::TooLarge { .. })
    ));
}

#[test]
fn png_still_decodes_to_the_rendered_frame() {
    let p = visual_scene::pendulum();
    let scene = visual_scene::scene(&p, &View::default());
    let path = temp("still.png");
    write_png(&path, &scene, 1.0, 96, 64).unwrap();
    let decoder = png::Decoder::new(std::fs::File::open(&path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (96, 64));
    assert_eq!(
        &buf[..info.buffer_size()],
        &render_rgb(&scene, 1.0, 96, 64).unwrap()[..]
    );
    assert!(matches!(
        write_png(
            std::env::temp_dir().join("no-such-dir/x.png"),
            &scene,
            1.0,
            8,
            8
        ),
        Err(VisualError::Io { .. })
    ));
    std::fs::remove_file(&path).ok();
}
