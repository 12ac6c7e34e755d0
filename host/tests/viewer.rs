//! The live viewer end to end (issue 14): `cmunited play --viewer` runs a simulated match, headless
//! Chromium opens the page and takes a screenshot while it plays, and the screenshot shows the
//! ball and every robot where the match log's scene for that view puts them (checked by the
//! pixels' colours at those places). The page writes the number of the view it drew in its
//! header (24 black or white cells), which says which scene of the log to compare with.

use std::{
    io::{BufRead, BufReader},
    path::{Path, PathBuf},
    process::{Command, Stdio},
    time::Duration,
};

/// The window Chromium draws the page in, px.
const WIDTH: usize = 960;
const HEIGHT: usize = 640;
/// The page's layout (host/src/io/viewer.html): header height and margin, px; the view's
/// number: cells of `CELL` px, `BITS` of them, ending 8 px from the right, 8 px from the top.
const HEADER: f64 = 40.0;
const PAD: f64 = 20.0;
const CELL: usize = 6;
const BITS: usize = 24;
/// The page's colours (sRGB).
const YELLOW: [u8; 3] = [255, 217, 26];
const BLUE: [u8; 3] = [38, 89, 255];
const BALL: [u8; 3] = [255, 115, 0];

struct Shot {
    rgb: Vec<u8>,
}

impl Shot {
    fn read(path: &Path) -> Self {
        let file = std::fs::File::open(path).expect("the screenshot");
        let mut decoder = png::Decoder::new(BufReader::new(file));
        decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = decoder.read_info().expect("a PNG");
        let mut buf = vec![0; reader.output_buffer_size().expect("size")];
        let info = reader.next_frame(&mut buf).expect("a frame");
        assert_eq!((info.width as usize, info.height as usize), (WIDTH, HEIGHT), "the window's size");
        let channels = info.color_type.samples();
        let rgb = buf[..info.buffer_size()].chunks(channels).flat_map(|p| [p[0], p[1], p[2]]).collect();
        Self { rgb }
    }

    fn at(&self, x: f64, y: f64) -> [u8; 3] {
        let (x, y) = (x.round() as usize, y.round() as usize);
        let i = 3 * (y.min(HEIGHT - 1) * WIDTH + x.min(WIDTH - 1));
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The view's number the page wrote.
    fn seq(&self) -> u64 {
        let x0 = WIDTH - 8 - BITS * CELL;
        (0..BITS).fold(0, |n, i| {
            let c = self.at((x0 + i * CELL + CELL / 2) as f64, (8 + CELL / 2) as f64);
            let bit = match c {
                [0..=40, 0..=40, 0..=40] => 1,
                [215..=255, 215..=255, 215..=255] => 0,
                other => panic!("cell {i} of the view's number is {other:?}, neither black nor white"),
            };
            (n << 1) | bit
        })
    }

    /// Pixels within `tol` of `color`, as (x, y).
    fn matching(&self, color: [u8; 3], tol: u8) -> Vec<(f64, f64)> {
        self.rgb
            .chunks(3)
            .enumerate()
            .filter(|(_, p)| near([p[0], p[1], p[2]], color, tol))
            .map(|(i, _)| ((i % WIDTH) as f64, (i / WIDTH) as f64))
            .collect()
    }
}

fn near(a: [u8; 3], b: [u8; 3], tol: u8) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= tol)
}

/// The page's field-to-pixel mapping for the RoboCup-99 field.
fn pixel(x: f64, y: f64) -> (f64, f64) {
    let f = proto::geom::FieldGeometry::ROBOCUP99;
    let span_x = f64::from(f.length + 2.0 * (f.goal_depth + f.wall_thickness));
    let span_y = f64::from(f.width + 2.0 * f.wall_thickness);
    let (w, h) = (WIDTH as f64, HEIGHT as f64);
    let scale = ((w - 2.0 * PAD) / span_x).min((h - HEADER - 2.0 * PAD) / span_y);
    (w / 2.0 + x * scale, HEADER + (h - HEADER) / 2.0 - y * scale)
}

/// An entity's position (its first `kind`, `cubes` or `spheres`), in pixels.
fn position(e: &serde_json::Value, kind: &str) -> (f64, f64) {
    let p = &e[kind][0]["pose"]["position"];
    pixel(p["x"].as_f64().expect("x"), p["y"].as_f64().expect("y"))
}

/// The `n`-th scene of the log (0 first).
fn scene(log: &Path, n: u64) -> serde_json::Value {
    let bytes = std::fs::read(log).expect("the log");
    let scenes = mcap::MessageStream::new(&bytes)
        .expect("messages")
        .map(|m| m.expect("a message"))
        .filter(|m| m.channel.topic == host::io::log::topics::SCENE);
    let m = scenes.into_iter().nth(usize::try_from(n).expect("n")).expect("the view's scene is in the log");
    serde_json::from_slice(&m.data).expect("json")
}

fn chromium(url: &str, out: &Path, profile: &Path) {
    let status = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--force-device-scale-factor=1",
            "--hide-scrollbars",
            &format!("--user-data-dir={}", profile.display()),
            &format!("--window-size={WIDTH},{HEIGHT}"),
            // Time for the WebSocket to connect and a few views to arrive.
            "--virtual-time-budget=1500",
            &format!("--screenshot={}", out.display()),
            url,
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("chromium runs (Debian's package `chromium`)");
    assert!(status.success(), "chromium: {status}");
}

#[test]
#[cfg_attr(
    chromium_missing,
    ignore = "chromium is not installed (Debian package `chromium`); CI installs it"
)]
fn a_screenshot_shows_the_ball_and_the_robots_where_the_state_puts_them() {
    let dir = std::env::temp_dir().join(format!("cmunited-viewer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mut play = Command::new(env!("CARGO_BIN_EXE_cmunited"))
        // Halves long enough that the screenshot (2-5 s in, on a busy machine) falls in the
        // first, with play going on round it.
        .args(["play", "--half-s", "8", "--seed", "3", "--opponent", "idle", "--viewer", "127.0.0.1:0"])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("cmunited play");
    let mut lines = BufReader::new(play.stdout.take().expect("stdout")).lines();
    let url = lines
        .by_ref()
        .map(|l| l.expect("a line"))
        .find_map(|l| l.strip_prefix("viewer: ").map(str::to_string))
        .expect("play prints the viewer's address");
    // While the match plays (it runs at real time with a viewer), the ball in play.
    std::thread::sleep(Duration::from_millis(2000));
    let shot_path = dir.join("shot.png");
    chromium(&url, &shot_path, &dir.join("profile"));
    // (Read to the end: play writes after the log's path.)
    let rest: Vec<String> = lines.map(|l| l.expect("a line")).collect();
    let log: PathBuf = rest
        .iter()
        .find_map(|l| l.strip_prefix("log: ").map(PathBuf::from))
        .expect("play prints the log's path");
    assert!(play.wait().expect("play ends").success());

    let shot = Shot::read(&shot_path);
    let seq = shot.seq();
    assert!(seq > 10, "the page drew view {seq}: the match was playing when the screenshot was taken");
    let log = dir.join(log);
    let scene = scene(&log, seq);
    let entities = scene["entities"].as_array().expect("entities");
    // Every moving entity's place on the screen in a scene, by id (the field stands still).
    let places = |s: &serde_json::Value| -> std::collections::BTreeMap<String, (f64, f64)> {
        s["entities"]
            .as_array()
            .expect("entities")
            .iter()
            .filter(|e| e["id"] != "field")
            .map(|e| {
                let kind = if e["id"] == "ball" { "spheres" } else { "cubes" };
                (e["id"].as_str().expect("id").to_string(), position(e, kind))
            })
            .collect()
    };
    let (mut ours, mut theirs, mut ball) = (0, 0, None);
    for e in entities {
        let id = e["id"].as_str().expect("id");
        if id.starts_with("ours/") || id.starts_with("theirs/") {
            let (x, y) = position(e, "cubes");
            let color = if id.starts_with("ours/") { YELLOW } else { BLUE };
            let seen = shot.at(x, y);
            assert!(near(seen, color, 12), "{id} at pixel ({x:.0}, {y:.0}): {seen:?}, expected {color:?}");
            if id.starts_with("ours/") { ours += 1 } else { theirs += 1 }
        } else if id == "ball" {
            ball = Some(position(e, "spheres"));
        }
    }
    assert_eq!((ours, theirs), (5, 5), "every robot of both teams is in the scene and was checked");
    let orange = shot.matching(BALL, 12);
    match ball {
        Some((x, y)) => {
            // The disc's centre where the scene puts the ball, and nothing else that colour.
            let n = orange.len() as f64;
            assert!(n >= 10.0, "the ball is drawn ({n} pixels of its colour)");
            let (cx, cy) = orange.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
            assert!(
                (cx - x).hypot(cy - y) < 2.0,
                "the ball drawn at ({cx:.1}, {cy:.1}), the scene's at ({x:.1}, {y:.1})"
            );
            assert!(near(shot.at(x, y), BALL, 12), "the ball's centre pixel");
        }
        None => assert!(orange.is_empty(), "no ball in the scene, yet {} pixels of its colour", orange.len()),
    }
    // The check has teeth: within ten ticks either side, something (the ball, a robot) is more
    // than 3 px elsewhere on the screen, so a page that drew a view that far off would fail it.
    // (Not two ticks: at a quiet moment of the match, with the ball at rest and the robots
    // turning, nothing moved 3 px between views 171 and 173, and a page that drew either
    // would have drawn the same picture.)
    let now = places(&scene);
    for side in [-1i64, 1] {
        let moved = (2..=10).any(|k| {
            let then = places(&self::scene(&log, seq.saturating_add_signed(side * k)));
            now.iter()
                .filter_map(|(id, p)| then.get(id).map(|q| (p.0 - q.0).hypot(p.1 - q.1)))
                .any(|d| d > 3.0)
        });
        assert!(
            moved,
            "nothing moved within ten views {} of view {seq}: the screenshot cannot tell them apart",
            if side < 0 { "before" } else { "after" }
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
