//! The process bus (iceoryx2) end to end: `cmunited node brain` and `cmunited node radio` as two
//! processes, detection frames published by this test, command frames read off the robot's side
//! of a pseudo-terminal. The brain is killed and started again while the radio runs on.
//!
//! `cargo test -p host --test bus -- --nocapture` also prints the latency from a detection
//! frame published to its command frame on the pty.

use std::{
    io::Read,
    path::{Path, PathBuf},
    process::{Child, Command, Stdio},
    time::{Duration, Instant},
};

use host::io::{
    bus::{Bus, Publisher},
    log::LoggedMatch,
};
use proto::msg::{BallDetection, DetectionFrame, RobotDetection, TeamColor};
use serialport::{SerialPort, TTYPort};

mod common;

/// Frame `n` of a scene with our three robots and the ball, exposed `n / 60` s in.
fn frame(n: u32) -> DetectionFrame {
    let t = f64::from(n) / 60.0;
    let mut f = DetectionFrame::empty(n, t);
    for id in 0..3u8 {
        let y = -0.4 + 0.4 * f32::from(id);
        assert!(f.push_robot(RobotDetection::new(TeamColor::Yellow, -0.5, y, Some(id), Some(0.0))));
    }
    f.ball_seen = 1;
    f.ball = BallDetection { x_m: 0.3, y_m: 0.1 + 0.001 * (n % 100) as f32, confidence: 1.0 };
    f
}

/// Command frames of link 0 that came off the pty since the last call (bytes kept between calls).
struct RobotSide {
    master: TTYPort,
    decoder: proto::FrameDecoder<64>,
}

impl RobotSide {
    fn frames(&mut self) -> usize {
        let n = self.master.bytes_to_read().unwrap_or(0) as usize;
        if n == 0 {
            return 0;
        }
        let mut buf = vec![0; n];
        let got = self.master.read(&mut buf).expect("read the master");
        let mut frames = 0;
        self.decoder.feed(&buf[..got], |raw| {
            let f = proto::CommandFrame::from_framed(raw, 0).expect("a command frame of link 0");
            assert_eq!(f.robots.len(), 3, "a command for each of our robots");
            frames += 1;
        });
        frames
    }

    /// Publishes frames every 5 ms from `next` until `want` command frames came back (or 10 s
    /// went by); how many came.
    fn publish_until(&mut self, frames: &Publisher<DetectionFrame>, next: &mut u32, want: usize) -> usize {
        let (deadline, mut got) = (Instant::now() + Duration::from_secs(10), 0);
        while got < want && Instant::now() < deadline {
            frames.send(frame(*next)).expect("publish");
            *next += 1;
            std::thread::sleep(Duration::from_millis(5));
            got += self.frames();
        }
        got
    }
}

/// A node's process, killed if the test ends (a failed assertion) before [`stop`] ends it.
struct Node(Option<Child>);

impl Node {
    fn child(&mut self) -> &mut Child {
        self.0.as_mut().expect("running")
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        if let Some(mut c) = self.0.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn node(stage: &str, prefix: &str, extra: &[&str]) -> Node {
    let child = Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["-v", "node", stage, "--bus-prefix", prefix])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run cmunited node");
    Node(Some(child))
}

/// Asks `node` to stop (SIGTERM) and returns its output.
fn stop(mut node: Node) -> std::process::Output {
    let child = node.0.take().expect("running");
    let status = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().expect("kill");
    assert!(status.success());
    child.wait_with_output().expect("wait")
}

/// Held by each test: opening the bus removes every dead node's resources, the other test's
/// too, so the tests take turns (the restart test counts what its new brain cleaned).
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// A directory of the test `name`'s own.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cmunited-bus-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn brain(prefix: &str, log: &Path) -> Node {
    let _ = std::fs::remove_file(log);
    node("brain", prefix, &["--color", "yellow", "--side", "left", "--log", log.to_str().expect("path")])
}

#[test]
fn brain_and_radio_run_as_two_processes_and_a_restarted_brain_is_picked_up_again() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = scratch("restart");
    let prefix = format!("cmunited-test-{}", std::process::id());
    let (master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
    let link = dir.join("radio");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(slave.name().expect("the slave's path"), &link).expect("link");
    let mut robot = RobotSide { master, decoder: proto::FrameDecoder::new() };

    let radio = node("radio", &prefix, &["--radio", link.to_str().expect("path")]);
    let first_log = dir.join("first.mcap");
    let mut first = brain(&prefix, &first_log);
    let (bus, _) = Bus::open("test", &prefix).expect("the bus");
    let frames = bus.publisher::<DetectionFrame>().expect("a publisher of detections");
    let mut next = 1;
    // Frames published before a node has subscribed are not kept: publish until the commands
    // flow, then count a run of them.
    assert!(robot.publish_until(&frames, &mut next, 1) >= 1, "commands came through brain and radio");
    assert!(robot.publish_until(&frames, &mut next, 50) >= 50, "and keep coming");

    // The brain dies (no clean-up: SIGKILL). Nothing more comes, and the radio runs on.
    first.child().kill().expect("kill the brain");
    let _ = first.child().wait();
    std::thread::sleep(Duration::from_millis(100));
    let _ = robot.frames();
    for _ in 0..20 {
        frames.send(frame(next)).expect("publish");
        next += 1;
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(robot.frames(), 0, "no brain, no commands");
    // The dead brain's log reads as far as it got, said to be cut short: no error, no panic.
    let crashed = LoggedMatch::read(&first_log).expect("a crashed brain's log still reads");
    assert!(crashed.cut_short.is_some(), "{} ticks, not said to be cut short", crashed.ticks.len());

    // A new brain: the radio takes its commands, and what the dead one left is cleaned up.
    let second_log = dir.join("second.mcap");
    let second = brain(&prefix, &second_log);
    if robot.publish_until(&frames, &mut next, 30) < 30 {
        let out = stop(second);
        panic!("the restarted brain is not picked up: {}", String::from_utf8_lossy(&out.stderr));
    }

    // Latency: a frame published, its command frame on the pty.
    let mut latencies = Vec::new();
    for _ in 0..100 {
        std::thread::sleep(Duration::from_millis(10));
        let _ = robot.frames();
        let sent = Instant::now();
        frames.send(frame(next)).expect("publish");
        next += 1;
        while robot.frames() == 0 && sent.elapsed() < Duration::from_secs(1) {
            std::thread::sleep(Duration::from_micros(50));
        }
        latencies.push(sent.elapsed());
    }
    latencies.sort();
    eprintln!(
        "detection published to command frame on the pty: median {:?}, 90th percentile {:?}",
        latencies[50], latencies[90]
    );

    // A robot reports: the radio stage hears it, the brain stage logs it.
    let heard =
        proto::Telemetry { team: 0, robot_id: 1, battery_mv: 7350, hw_errors: 2, ..Default::default() };
    let mut wire = [0; proto::uplink::MAX_WIRE_LEN];
    std::io::Write::write_all(&mut robot.master, heard.to_wire(&mut wire)).expect("the robot answers");
    assert!(robot.publish_until(&frames, &mut next, 20) >= 20, "commands flow on");

    let out = stop(second);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let notices = String::from_utf8_lossy(&out.stderr);
    assert!(notices.contains("removed what 1 dead node(s) left behind"), "{notices}");
    let telemetry = common::logged(&second_log, "/telemetry");
    assert_eq!(telemetry.len(), 1, "the report logged once: {telemetry:?}");
    assert_eq!(
        (
            telemetry[0]["robot_id"].as_u64(),
            telemetry[0]["battery_mv"].as_u64(),
            telemetry[0]["hw_errors"].as_u64()
        ),
        (Some(1), Some(7350), Some(2))
    );
    // The brain's log: closed whole on SIGTERM, and it replays with no difference.
    let logged = LoggedMatch::read(&second_log).expect("the restarted brain's log");
    assert!(logged.ticks.len() >= 130 && logged.cut_short.is_none(), "{} ticks", logged.ticks.len());
    assert_eq!(host::replay::replay(&logged, |_| {}).first_difference, None);
    let out = stop(radio);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("reconnects 0"), "the radio ran on through the brain's restart: {stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_viewer_node_shows_the_brain_nodes_pictures() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = scratch("viewer");
    let prefix = format!("cmunited-view-{}", std::process::id());
    let log = dir.join("viewed.mcap");
    let brain = brain(&prefix, &log);
    let mut viewer = node("viewer", &prefix, &["--viewer", "127.0.0.1:0"]);
    let mut lines =
        std::io::BufRead::lines(std::io::BufReader::new(viewer.child().stdout.take().expect("stdout")));
    let url = lines
        .by_ref()
        .map(|l| l.expect("a line"))
        .find_map(|l| l.strip_prefix("viewer: http://").map(|a| a.trim_end_matches('/').to_string()))
        .expect("node viewer prints its address");
    let tcp = std::net::TcpStream::connect(&url).expect("connect to the viewer");
    tcp.set_read_timeout(Some(Duration::from_secs(10))).expect("timeout");
    let (mut ws, _) = tungstenite::client(format!("ws://{url}/ws"), tcp).expect("a WebSocket");
    let text = |m: tungstenite::Message| -> serde_json::Value {
        serde_json::from_str(m.to_text().expect("text")).expect("json")
    };
    let hello = text(ws.read().expect("hello"));
    assert_eq!(hello["kind"], "hello");
    // Frames until the brain node is up and its pictures reach the browser through the viewer
    // node (a bus port stays on the thread that made it).
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let (stop_publishing, bus_prefix) = (done.clone(), prefix.clone());
    let publisher = std::thread::spawn(move || {
        let (bus, _) = Bus::open("test", &bus_prefix).expect("the bus");
        let frames = bus.publisher::<DetectionFrame>().expect("a publisher of detections");
        for n in 1..=2000 {
            if stop_publishing.load(std::sync::atomic::Ordering::Relaxed) {
                return;
            }
            frames.send(frame(n)).expect("publish");
            std::thread::sleep(Duration::from_millis(5));
        }
    });
    let mut views = 0;
    let mut last = serde_json::Value::Null;
    while views < 20 {
        let m = text(ws.read().expect("a view within 10 s"));
        assert_eq!(m["kind"], "view");
        views += 1;
        last = m["view"].clone();
    }
    // The brain's picture of the frames: our three robots where the frames put them, the ball.
    let ours = last["ours"].as_array().expect("ours");
    assert_eq!(ours.len(), 3, "{last}");
    for (id, r) in ours.iter().enumerate() {
        let y = -0.4 + 0.4 * id as f64;
        let (rx, ry) = (r["x"].as_f64().expect("x"), r["y"].as_f64().expect("y"));
        assert!((rx + 0.5).hypot(ry - y) < 0.03, "robot {id} at ({rx}, {ry}), seen at (-0.5, {y})");
    }
    let ball = &last["ball"];
    assert!((ball[0].as_f64().expect("ball") - 0.3).abs() < 0.03, "{ball}");
    done.store(true, std::sync::atomic::Ordering::Relaxed);
    publisher.join().expect("publisher");
    let out = stop(viewer);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = stop(brain);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_referee_node_publishes_an_operators_calls_and_a_brain_on_the_bus_plays_them() {
    use proto::msg::{CommandSet, GameCommand, GameState};
    use std::io::Write;
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = scratch("referee");
    let prefix = format!("cmunited-referee-{}", std::process::id());
    let mut referee = Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["-v", "node", "referee", "--bus-prefix", &prefix])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run cmunited node referee");
    let mut calls = referee.stdin.take().expect("the referee's stdin");
    let referee = Node(Some(referee));
    let log = dir.join("brain.mcap");
    let _ = std::fs::remove_file(&log);
    let l = log.to_str().expect("path");
    let brain =
        node("brain", &prefix, &["--color", "yellow", "--side", "left", "--referee", "bus", "--log", l]);
    let (bus, _) = Bus::open("test", &prefix).expect("the bus");
    let frames = bus.publisher::<DetectionFrame>().expect("a publisher of detections");
    let commands = bus.subscriber::<CommandSet>().expect("a subscriber of commands");
    let games = bus.subscriber::<GameState>().expect("a subscriber of the game");
    let moving = |set: &CommandSet| set.commands().iter().any(|c| c.left_m_s != 0.0 || c.right_m_s != 0.0);
    // Publishes a frame every 5 ms until `until` holds of a command set (or 10 s went by);
    // the command sets seen.
    let mut next = 1;
    let mut play = |until: &dyn Fn(&[CommandSet]) -> bool| {
        let (deadline, mut seen) = (Instant::now() + Duration::from_secs(10), Vec::new());
        while Instant::now() < deadline {
            frames.send(frame(next)).expect("publish");
            next += 1;
            std::thread::sleep(Duration::from_millis(5));
            while let Some(set) = commands.receive().expect("commands") {
                seen.push(set);
            }
            if until(&seen) {
                break;
            }
        }
        seen
    };
    // Until the operator calls, the game is halted: 30 ticks and nothing moves.
    let halted = play(&|seen| seen.len() >= 30);
    assert!(halted.len() >= 30, "the brain ticks on the bus");
    assert!(!halted.iter().any(moving), "halted until the referee says");
    calls.write_all(b"run\n").expect("a call");
    calls.flush().expect("flush");
    assert!(
        play(&|seen| seen.iter().any(moving)).iter().any(moving),
        "the team plays once the referee says run"
    );
    // The referee publishes its state again and again, so a brain that comes later learns it.
    while games.receive().expect("game states").is_some() {}
    std::thread::sleep(Duration::from_millis(250));
    let mut states = Vec::new();
    while let Some(g) = games.receive().expect("game states") {
        states.push(g.command().expect("a game state"));
    }
    assert!(states.len() >= 2 && states.iter().all(|&c| c == GameCommand::Running), "{states:?}");
    let out = stop(brain);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = stop(referee);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // The brain's log has the game as it played it: halted, then running; it replays the same.
    let logged = LoggedMatch::read(&log).expect("the brain's log");
    let played: Vec<_> = logged.ticks.iter().map(|t| t.input.game.command().expect("a game")).collect();
    let first_run = played.iter().position(|&c| c == GameCommand::Running).expect("running in the log");
    assert!(first_run >= 30 && played[first_run..].iter().all(|&c| c == GameCommand::Running), "{played:?}");
    assert!(logged.ticks.iter().all(|t| t.input.game.yellow_attacks == 1), "the brain's own side");
    assert_eq!(host::replay::replay(&logged, |_| {}).first_difference, None);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_vision_node_publishes_what_it_sees_in_a_recorded_camera_and_stops_at_its_end() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = scratch("vision");
    let prefix = format!("cmunited-vision-{}", std::process::id());
    let camera = dir.join("frames.raw");
    let mut w = host::io::camera::FrameWriter::create(&camera).expect("create");
    let rendered = common::rendered_frames(120);
    for f in &rendered {
        w.write(f).expect("write");
    }
    w.finish().expect("flush");
    // Subscribed first: what is published before a subscriber comes is not kept.
    let (bus, _) = Bus::open("test", &prefix).expect("the bus");
    let detections = bus.subscriber::<DetectionFrame>().expect("a subscriber of detections");
    let mut vision = node("vision", &prefix, &["--camera", camera.to_str().expect("path")]);
    let (deadline, mut seen) = (Instant::now() + Duration::from_secs(20), Vec::new());
    loop {
        while let Some(f) = detections.receive().expect("detections") {
            seen.push(f);
        }
        if vision.child().try_wait().expect("wait").is_some() || Instant::now() > deadline {
            break;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    while let Some(f) = detections.receive().expect("detections") {
        seen.push(f);
    }
    let out = vision.0.take().expect("the node").wait_with_output().expect("its output");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("frames published 120, refused 0"), "stopped at the file's end: {stdout}");
    // What came: our three robots where they stand, the ball where it lies, in frame order.
    assert!(!seen.is_empty(), "detections on the bus");
    assert!(seen.windows(2).all(|p| p[0].frame_number < p[1].frame_number), "in order");
    for f in &seen {
        f.check().expect("a good frame");
        assert_eq!(f.robots().len(), 3, "{f:?}");
        assert!(
            f.ball_seen == 1 && (f.ball.x_m - 0.3).abs() < 0.02 && (f.ball.y_m - 0.1).abs() < 0.02,
            "{f:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_stacks_under_other_prefixes_do_not_meet() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let (a, _) = Bus::open("stack-a", &format!("cmunited-a-{}", std::process::id())).expect("bus a");
    let (b, _) = Bus::open("stack-b", &format!("cmunited-b-{}", std::process::id())).expect("bus b");
    let on_a = a.subscriber::<DetectionFrame>().expect("a subscriber on a");
    let on_b = b.subscriber::<DetectionFrame>().expect("a subscriber on b");
    let to_a = a.publisher::<DetectionFrame>().expect("a publisher on a");
    to_a.send(frame(7)).expect("publish");
    std::thread::sleep(Duration::from_millis(20));
    assert_eq!(on_a.receive().expect("a").map(|f| f.frame_number), Some(7), "its own stack hears it");
    assert_eq!(on_b.receive().expect("b"), None, "the other stack does not");
}
