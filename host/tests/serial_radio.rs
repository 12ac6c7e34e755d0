//! The serial radio over a pseudo-terminal pair (serialport's `TTYPort::pair`): the robot side
//! is the pty's master, our radio opens the slave through a link that a "replug" points at a new
//! pty, as a `/dev/serial/by-id/...` link follows a dongle. Frames arrive byte-exact; an
//! unplug and replug loses no tick of the loop (every tick is sent or reported down, and the
//! frames flow again once the port is back); telemetry is read back.

use std::{
    io::{Read, Write},
    path::{Path, PathBuf},
    time::{Duration, Instant},
};

use host::io::{
    radio::CommandPacker,
    serial::{SerialConfig, SerialError, SerialRadio},
    sink::CommandSink,
};
use proto::msg::{CommandSet, WheelCommand};
use serialport::{SerialPort, TTYPort};

mod common;
use common::rendered_frames;

/// The tests take turns: a pty's master is not closed on exec, so a `cmunited` another test
/// spawns would inherit it and keep an "unplugged" pty alive.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn turn() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A pty pair whose slave is reachable at `link`; the robot's side is the master.
fn plug(link: &Path) -> TTYPort {
    // The radio opens the slave itself: this handle goes.
    plug_held(link).0
}

/// [`plug`], also keeping a handle of the slave, so that the pty keeps the bytes written to it
/// after the radio closes it.
fn plug_held(link: &Path) -> (TTYPort, TTYPort) {
    use std::os::fd::AsRawFd;
    let (master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
    // A `cmunited` spawned later must not inherit the robot's side: unplugging it would not
    // close the pty.
    let cloexec = nix::fcntl::FcntlArg::F_SETFD(nix::fcntl::FdFlag::FD_CLOEXEC);
    nix::fcntl::fcntl(master.as_raw_fd(), cloexec).expect("close-on-exec");
    let name = slave.name().expect("the slave's path");
    let _ = std::fs::remove_file(link);
    std::os::unix::fs::symlink(&name, link).expect("link to the slave");
    (master, slave)
}

fn tick(i: u32) -> CommandSet {
    let mut set = CommandSet::empty(f64::from(i) / 60.0);
    for id in 0..3u8 {
        let v = 0.1 * f32::from(id) + 0.01 * i as f32;
        let kick = (i.is_multiple_of(7) && id == 1).then_some(2.5);
        assert!(set.push(WheelCommand::new(id, v, -v, kick)));
    }
    set
}

/// What the robot's side receives: `want` bytes, or what came within a second, and whatever
/// else is waiting then.
fn drain(master: &mut TTYPort, want: usize) -> Vec<u8> {
    let mut out = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(1);
    while Instant::now() < deadline {
        let n = master.bytes_to_read().unwrap_or(0) as usize;
        if n == 0 {
            if out.len() >= want {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
            continue;
        }
        let mut buf = vec![0; n];
        let got = master.read(&mut buf).expect("read the master");
        out.extend_from_slice(&buf[..got]);
    }
    out
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cmunited-serial-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir.join("radio")
}

#[test]
fn frames_arrive_byte_exact_and_an_unplug_loses_no_tick() {
    let _turn = turn();
    let link = scratch("replug");
    let mut master = plug(&link);
    let config = SerialConfig {
        port: link.display().to_string(),
        baud: 115_200,
        link: 3,
        retry_first_s: 0.01,
        retry_max_s: 0.04,
        telemetry_every: 4,
        low_battery_mv: 6800,
    };
    let mut radio = SerialRadio::open(config).expect("open the radio");
    // What the radio should write, tick by tick: the same packer, the same sequence numbers
    // (the radio packs every tick, sent or not).
    let mut reference = CommandPacker::new(3).with_telemetry_every(4);
    let mut expected = Vec::new();
    for i in 0..20 {
        let set = tick(i);
        expected.extend(reference.pack(&set).bytes);
        radio.send(&set).expect("the port is up");
    }
    assert_eq!(drain(&mut master, expected.len()), expected, "the bytes on the wire");

    // Unplugged: the robot's side goes; ticks go on, each reported down.
    drop(master);
    let _ = std::fs::remove_file(&link);
    let (mut sent, mut down) = (0, 0);
    for i in 20..40 {
        let set = tick(i);
        let _ = reference.pack(&set);
        match radio.send(&set) {
            Ok(_) => sent += 1,
            Err(e) => {
                assert!(e.to_string().contains(&link.display().to_string()), "{e}");
                down += 1;
            }
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    // The first write after the unplug may still land in the kernel's buffer.
    assert!(down >= 19 && sent + down == 20, "sent {sent}, down {down}");
    assert!(!radio.is_up());

    // Replugged: a new pty behind the same link; within the back-off the frames flow again.
    let mut master = plug(&link);
    std::thread::sleep(Duration::from_millis(60));
    let mut after = Vec::new();
    let mut first_up = None;
    for i in 40..60 {
        let set = tick(i);
        let bytes = reference.pack(&set).bytes;
        if radio.send(&set).is_ok() {
            first_up.get_or_insert(i);
            after.extend(bytes);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    assert_eq!(first_up, Some(40), "the port was back before the first tick after the replug");
    assert_eq!(drain(&mut master, after.len()), after, "the bytes after the replug");
    let stats = radio.stats();
    assert_eq!((stats.failures, stats.reconnects), (1, 1), "{stats:?}");
    assert_eq!(stats.frames_sent + stats.ticks_down, 60, "every tick sent or reported: {stats:?}");

    // Telemetry read back: the robot answers, the radio decodes it on its next tick.
    let t = proto::Telemetry {
        team: 3,
        robot_id: 1,
        last_seq: 59,
        frames_accepted: 40,
        frames_rejected: 2,
        battery_mv: 7400,
        kicker_ready: true,
        hw_errors: 0,
    };
    let mut wire = [0; proto::uplink::MAX_WIRE_LEN];
    master.write_all(t.to_wire(&mut wire)).expect("the robot answers");
    // Another team's telemetry on the same channel is not ours.
    let other = proto::Telemetry { team: 4, ..t };
    master.write_all(other.to_wire(&mut wire)).expect("another team's");
    master.flush().expect("flush");
    std::thread::sleep(Duration::from_millis(20));
    let report = radio.send(&tick(60)).expect("up");
    assert_eq!(radio.telemetry(), &[t]);
    // The tick's report carries what was heard since the last tick, once.
    assert_eq!(&report.telemetry[..], &[t]);
    assert!(radio.send(&tick(61)).expect("up").telemetry.is_empty());
    assert_eq!((radio.stats().telemetry_frames, radio.stats().telemetry_rejected), (1, 1));
    assert!(radio.low_battery().is_empty(), "7,400 mV is not low");

    // A battery that reads low is warned of (once), and forgotten when a fresh pack reads well
    // above the threshold again; 0 mV is "not measured", never low.
    let mut low_of = |mv: u16, robot_id: u8| {
        let t = proto::Telemetry { battery_mv: mv, robot_id, ..t };
        master.write_all(t.to_wire(&mut wire)).expect("the robot answers");
        master.flush().expect("flush");
        std::thread::sleep(Duration::from_millis(20));
        radio.send(&tick(62)).expect("up");
        radio.low_battery().to_vec()
    };
    assert_eq!(low_of(6700, 1), [1]);
    assert_eq!(low_of(0, 2), [1], "not measured");
    assert_eq!(low_of(6900, 1), [1], "not yet back above the threshold by the margin");
    assert_eq!(low_of(8100, 1), [0u8; 0], "a fresh pack");
    let _ = std::fs::remove_file(&link);
}

#[test]
fn a_busy_port_is_a_clear_error_at_the_start() {
    let _turn = turn();
    let link = scratch("busy");
    let _master = plug(&link);
    let config = SerialConfig { port: link.display().to_string(), ..SerialConfig::default() };
    let _first = SerialRadio::open(config.clone()).expect("the first opens it");
    // The port is held (opened exclusively): a second radio, another `match` say, is refused.
    match SerialRadio::open(config) {
        Err(e @ SerialError::Open { .. }) => {
            let text = e.to_string();
            assert!(
                text.contains(&link.display().to_string()) && text.to_lowercase().contains("busy"),
                "{text}"
            );
        }
        other => panic!("{other:?}"),
    }
    // So is a `match` on it: the port named, exit non-zero, and no log left.
    let camera = link.with_file_name("frames.raw");
    let mut w = host::io::camera::FrameWriter::create(&camera).expect("create");
    for f in rendered_frames(2) {
        w.write(&f).expect("write");
    }
    w.finish().expect("flush");
    let log = link.with_file_name("match.mcap");
    let _ = std::fs::remove_file(&log);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .arg("match")
        .arg("--camera")
        .arg(&camera)
        .arg("--radio")
        .arg(&link)
        .arg("--log")
        .arg(&log)
        .args(["--color", "yellow", "--side", "left"])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&link.display().to_string()) && err.to_lowercase().contains("busy"), "{err}");
    assert!(!log.exists(), "no log of a match that never started");
    let _ = std::fs::remove_file(&camera);
    let _ = std::fs::remove_file(&link);
}

#[test]
fn a_missing_port_is_a_clear_error_at_the_start() {
    let _turn = turn();
    let link = scratch("missing");
    let _ = std::fs::remove_file(&link);
    let config = SerialConfig { port: link.display().to_string(), ..SerialConfig::default() };
    match SerialRadio::open(config) {
        Err(e @ SerialError::Open { .. }) => assert!(e.to_string().contains("radio"), "{e}"),
        other => panic!("{other:?}"),
    }
    let bad = SerialConfig { retry_first_s: f64::NAN, ..SerialConfig::default() };
    assert!(matches!(SerialRadio::open(bad), Err(SerialError::Config(_))));
}

/// Runs `cmunited args`, reading the robot's side of the pty while it runs (a pty's buffered
/// bytes are gone once its last slave closes).
fn run_reading(master: &mut TTYPort, args: &[&str]) -> (std::process::Output, Vec<u8>) {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run cmunited");
    let mut bytes = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut buf = [0u8; 512];
    while Instant::now() < deadline {
        let exited = child.try_wait().expect("wait").is_some();
        let n = master.bytes_to_read().unwrap_or(0) as usize;
        let got = if n > 0 { master.read(&mut buf[..n.min(512)]).unwrap_or(0) } else { 0 };
        bytes.extend_from_slice(&buf[..got]);
        if exited && got == 0 {
            break;
        }
        if got == 0 {
            std::thread::sleep(Duration::from_millis(1));
        }
    }
    (child.wait_with_output().expect("finished"), bytes)
}

#[test]
fn radio_test_turns_one_robots_wheels_forward_then_back_and_never_kicks() {
    let _turn = turn();
    let link = scratch("bench");
    let mut master = plug(&link);
    let (out, bytes) = run_reading(
        &mut master,
        &["radio-test", &link.display().to_string(), "--robot", "2", "--speed", "0.1"],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut decoder = proto::FrameDecoder::<64>::new();
    let mut speeds = Vec::new();
    decoder.feed(&bytes, |raw| {
        let f = proto::CommandFrame::from_framed(raw, 0).expect("a valid command frame");
        for r in f.robots.iter() {
            assert!(!r.kicks(), "a kick nobody asked for");
        }
        speeds.push(f.command_for(2).map(|r| (r.v_left_mm_s, r.v_right_mm_s)));
    });
    assert!(speeds.len() > 60, "{} frames", speeds.len());
    let forward = speeds.iter().position(|s| *s == Some((100, 100))).expect("forward at 0.1 m/s");
    let back = speeds.iter().position(|s| *s == Some((-100, -100))).expect("then back");
    assert!(forward < back, "forward first");
    // It ends stopped: the last frame carries no command (or zero) for the robot.
    assert!(matches!(speeds.last(), Some(None | Some((0, 0)))), "{:?}", speeds.last());
    let _ = std::fs::remove_file(&link);
}

#[test]
fn radio_test_names_a_missing_port() {
    let _turn = turn();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["radio-test", "/dev/no-such-radio"])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/dev/no-such-radio"), "{err}");
}

#[test]
fn match_plays_recorded_frames_through_vision_and_brain_onto_the_radio() {
    use host::io::{camera::FrameWriter, log::LoggedMatch};
    let _turn = turn();
    // 20 rendered frames, recorded as a camera would.
    let file = scratch("match").with_file_name("frames.raw");
    let mut w = FrameWriter::create(&file).expect("create");
    for f in rendered_frames(20) {
        w.write(&f).expect("write");
    }
    w.finish().expect("flush");
    let link = scratch("match");
    let log = link.with_file_name("match.mcap");
    let _ = std::fs::remove_file(&log);
    let (mut master, _held) = plug_held(&link);
    // A robot has answered before the match starts: its telemetry goes into the log.
    let heard = proto::Telemetry { team: 2, robot_id: 1, battery_mv: 7350, ..proto::Telemetry::default() };
    let mut wire = [0; proto::uplink::MAX_WIRE_LEN];
    master.write_all(heard.to_wire(&mut wire)).expect("the robot answers");
    master.flush().expect("flush");
    let (camera, radio) = (file.to_str().expect("path"), link.to_str().expect("path"));
    let args = [
        "match",
        "--camera",
        camera,
        "--radio",
        radio,
        "--color",
        "yellow",
        "--side",
        "left",
        "--link",
        "2",
        "--log",
        log.to_str().expect("path"),
    ];
    let (out, mut bytes) = run_reading(&mut master, &args);
    bytes.extend(drain(&mut master, 0));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("ticks 20, frames refused 0, ticks unsent 0"), "{stdout}");
    // Notices only with -v (warnings always).
    assert!(!String::from_utf8_lossy(&out.stderr).contains("match: camera"), "quiet by default");
    // The match's log: every tick, whole, and it replays with no difference.
    assert!(stdout.contains(&format!("log: {}", log.display())), "{stdout}");
    let logged = LoggedMatch::read(&log).expect("the match's log");
    assert_eq!((logged.ticks.len(), logged.cut_short.as_deref()), (20, None));
    let telemetry = common::logged(&log, "/telemetry");
    assert_eq!(telemetry.len(), 1, "{telemetry:?}");
    assert_eq!(
        (telemetry[0]["robot_id"].as_u64(), telemetry[0]["battery_mv"].as_u64()),
        (Some(1), Some(7350))
    );
    assert_eq!(host::replay::replay(&logged, |_| {}).first_difference, None);
    let _ = std::fs::remove_file(&log);
    // The same match from one configuration file, no flags but the file (and the log).
    let config = link.with_file_name("host.toml");
    std::fs::write(
        &config,
        format!("team = \"yellow\"\n[match]\nside = \"left\"\ncamera = {camera:?}\n[radio]\nport = {radio:?}\nlink = 2\n"),
    )
    .expect("write");
    let (c, l) = (config.to_str().expect("path"), log.to_str().expect("path"));
    let (out, mut again) = run_reading(&mut master, &["-v", "match", "--config", c, "--log", l]);
    again.extend(drain(&mut master, 0));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let notices = String::from_utf8_lossy(&out.stderr);
    assert!(notices.contains("INFO") && notices.contains("match: camera"), "{notices}");
    assert_eq!(again, bytes, "the same bytes as with the flags");
    let _ = std::fs::remove_file(&log);
    // Without a colour from either, no match: the error says where to give one.
    std::fs::write(&config, format!("[match]\nside = \"left\"\ncamera = {camera:?}\n")).expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["match", "--config", c, "--radio", radio, "--log", l])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--color"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!log.exists());
    let _ = std::fs::remove_file(&config);
    let mut decoder = proto::FrameDecoder::<64>::new();
    let mut frames = 0;
    decoder.feed(&bytes, |raw| {
        let f = proto::CommandFrame::from_framed(raw, 2).expect("a valid command frame of link 2");
        assert_eq!(f.robots.len(), 3, "a command for each of our robots seen");
        frames += 1;
    });
    assert_eq!(frames, 20, "one command frame per camera frame");
    // Bad input: a missing camera file is named, and nothing goes out on the radio.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["match", "--camera", "/no/such/frames.raw", "--radio", link.to_str().expect("path")])
        .args(["--color", "blue", "--side", "right"])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/frames.raw"));
    assert!(drain(&mut master, 0).is_empty(), "nothing on the radio");
    // A camera device that is not there is named as a device, and no log is made.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args([
            "match",
            "--camera",
            "/dev/video-not-here",
            "--radio",
            radio,
            "--log",
            log.to_str().expect("path"),
        ])
        .args(["--color", "blue", "--side", "right"])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("camera /dev/video-not-here: no such device"), "{err}");
    assert!(!log.exists() && drain(&mut master, 0).is_empty(), "no log, nothing on the radio");
    // A bad configuration is refused with its key named, before anything opens.
    let bad = link.with_file_name("bad.toml");
    std::fs::write(&bad, "[radio]\nbuad = 9600\n").expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["match", "--config", bad.to_str().expect("path"), "--camera", camera, "--radio", radio])
        .args(["--color", "blue", "--side", "right", "--log", log.to_str().expect("path")])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("buad"), "the key named: {err}");
    assert!(!log.exists() && drain(&mut master, 0).is_empty(), "no log, nothing on the radio");
    let _ = std::fs::remove_file(&bad);
    // A missing serial port is named, and no log is left behind.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["match", "--camera", camera, "--radio", "/no/such/tty", "--log", log.to_str().expect("path")])
        .args(["--color", "blue", "--side", "right"])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("/no/such/tty"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!log.exists(), "no log of a match that never started");
    // A referee `match` cannot have (the process bus's) is named, before anything opens.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["match", "--camera", camera, "--radio", radio, "--log", log.to_str().expect("path")])
        .args(["--color", "blue", "--side", "right", "--referee", "bus"])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("referee `bus`") && err.contains("node referee"), "{err}");
    assert!(!log.exists() && drain(&mut master, 0).is_empty(), "no log, nothing on the radio");
    // An existing log is never written over, and the radio never opens.
    std::fs::write(&log, "kept").expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["match", "--camera", camera, "--radio", radio, "--log", log.to_str().expect("path")])
        .args(["--color", "blue", "--side", "right"])
        .output()
        .expect("run cmunited");
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("not written over"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(std::fs::read_to_string(&log).expect("read"), "kept");
    assert!(drain(&mut master, 0).is_empty(), "nothing on the radio");
    let _ = std::fs::remove_file(&log);
    let _ = std::fs::remove_file(&link);
    let _ = std::fs::remove_file(&file);
}

/// A `match` whose camera is a pipe, so that a test says when each frame comes: the process,
/// the pipe's writer and the log's path; `extra` are more arguments, `calls` pipes its stdin.
struct PipedMatch {
    child: std::process::Child,
    camera: PathBuf,
    frames: host::io::camera::FrameWriter,
    log: PathBuf,
}

impl PipedMatch {
    fn start(link: &Path, extra: &[&str], calls: bool) -> Self {
        let (camera, log) = (link.with_file_name("camera"), link.with_file_name("match.mcap"));
        let _ = std::fs::remove_file(&camera);
        let _ = std::fs::remove_file(&log);
        assert!(std::process::Command::new("mkfifo").arg(&camera).status().expect("mkfifo").success());
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
            .arg("match")
            .arg("--camera")
            .arg(&camera)
            .arg("--radio")
            .arg(link)
            .args(["--color", "yellow", "--side", "left"])
            .args(extra)
            .arg("--log")
            .arg(&log)
            .stdin(if calls { std::process::Stdio::piped() } else { std::process::Stdio::null() })
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("run cmunited");
        // Opening the pipe waits for the match to open it.
        let frames = host::io::camera::FrameWriter::create(&camera).expect("the camera pipe");
        Self { child, camera, frames, log }
    }

    /// Sends one camera frame.
    fn frame(&mut self, f: &host::vision::OwnedFrame) {
        self.frames.write(f).expect("a frame");
        self.frames.flush().expect("flush");
    }

    /// Ctrl-C, then `last` (the loop is waiting for a frame: it takes this one, then stops);
    /// what the match printed, once it ended by itself.
    fn interrupt(mut self, last: &host::vision::OwnedFrame, master: &mut TTYPort) -> std::process::Output {
        let pid = self.child.id().to_string();
        assert!(std::process::Command::new("kill").args(["-INT", &pid]).status().expect("kill").success());
        std::thread::sleep(Duration::from_millis(200));
        self.frame(last);
        let deadline = Instant::now() + Duration::from_secs(10);
        while self.child.try_wait().expect("wait").is_none() {
            if Instant::now() > deadline {
                let _ = self.child.kill();
                panic!("the match did not stop on Ctrl-C");
            }
            let _ = drain(master, 0);
        }
        let _ = std::fs::remove_file(&self.camera);
        self.child.wait_with_output().expect("finished")
    }
}

#[test]
fn ctrl_c_ends_a_match_after_the_tick_in_hand_with_its_log_closed_whole() {
    use host::io::log::LoggedMatch;
    let _turn = turn();
    // The camera is a pipe that never ends: only Ctrl-C stops the loop.
    let link = scratch("ctrl-c");
    let (mut master, _held) = plug_held(&link);
    let mut m = PipedMatch::start(&link, &[], false);
    let log = m.log.clone();
    let frames = rendered_frames(11);
    let mut sent = 0;
    for f in &frames[..10] {
        m.frame(f);
        sent += drain(&mut master, 1).len();
    }
    assert!(sent > 0, "commands on the radio");
    let out = m.interrupt(&frames[10], &mut master);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("ticks 11,"), "{stdout}");
    let logged = LoggedMatch::read(&log).expect("the match's log");
    assert_eq!((logged.ticks.len(), logged.cut_short.as_deref()), (11, None), "closed whole");
    let _ = std::fs::remove_file(&log);
    let _ = std::fs::remove_file(&link);
}

#[test]
fn a_radio_unplugged_and_plugged_again_during_a_match_loses_no_tick_of_the_brain() {
    use host::io::log::LoggedMatch;
    let _turn = turn();
    let link = scratch("match-replug");
    let config = link.with_file_name("host.toml");
    std::fs::write(&config, "[radio]\nretry_first_s = 0.01\nretry_max_s = 0.04\n").expect("write");
    let master = plug(&link);
    let mut m = PipedMatch::start(&link, &["--config", config.to_str().expect("path")], false);
    let log = m.log.clone();
    let frames = rendered_frames(13);
    let mut master = Some(master);
    for (i, f) in frames[..12].iter().enumerate() {
        if i == 4 {
            // Unplugged: the dongle's side goes, and its device with it.
            drop(master.take());
            let _ = std::fs::remove_file(&link);
        }
        if i == 8 {
            // Plugged in again: a new device behind the same link, found within the back-off.
            master = Some(plug(&link));
            std::thread::sleep(Duration::from_millis(100));
        }
        m.frame(f);
        match &mut master {
            Some(port) => assert!(!drain(port, 1).is_empty(), "frame {i}: a command frame on the radio"),
            None => std::thread::sleep(Duration::from_millis(50)),
        }
    }
    let mut port = master.expect("plugged");
    let out = m.interrupt(&frames[12], &mut port);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stderr}");
    // Every frame made a tick of the brain, and the log has them all; the ticks while it was
    // out were counted, and the radio said so, naming its port.
    let unsent: u64 = stdout
        .split("ticks unsent ")
        .nth(1)
        .and_then(|r| r.split(|c: char| !c.is_ascii_digit()).next())
        .and_then(|n| n.parse().ok())
        .expect("the unsent ticks printed");
    assert!(stdout.contains("ticks 13, frames refused 0,") && (3..=4).contains(&unsent), "{stdout}");
    assert!(stdout.contains("reconnects 1"), "{stdout}");
    assert!(stderr.contains(&link.display().to_string()), "the radio's warning names its port: {stderr}");
    let logged = LoggedMatch::read(&log).expect("the match's log");
    assert_eq!((logged.ticks.len(), logged.cut_short.as_deref()), (13, None));
    assert_eq!(host::replay::replay(&logged, |_| {}).first_difference, None);
    let _ = std::fs::remove_file(&log);
    let _ = std::fs::remove_file(&config);
    let _ = std::fs::remove_file(&link);
}

#[test]
fn an_operators_calls_halt_and_start_the_match_at_the_next_tick_and_a_bad_call_is_named() {
    use host::io::log::LoggedMatch;
    use proto::msg::GameCommand;
    let _turn = turn();
    // The operator types on the match's standard input between frames.
    let link = scratch("referee");
    let (mut master, _held) = plug_held(&link);
    let mut m = PipedMatch::start(&link, &["--referee", "operator"], true);
    let log = m.log.clone();
    let mut calls = m.child.stdin.take().expect("the match's stdin");
    let frames = rendered_frames(13);
    let mut tick = |m: &mut PipedMatch, f: &host::vision::OwnedFrame| {
        m.frame(f);
        assert!(!drain(&mut master, 1).is_empty(), "a command frame for each tick");
    };
    // The reader thread takes a line well within this; the tick after it plays the call.
    let settle = || std::thread::sleep(Duration::from_millis(300));
    for f in &frames[..4] {
        tick(&mut m, f);
    }
    calls.write_all(b"run\n").expect("a call");
    calls.flush().expect("flush");
    settle();
    for f in &frames[4..8] {
        tick(&mut m, f);
    }
    calls.write_all(b"hlat\nhalt\n").expect("calls");
    calls.flush().expect("flush");
    settle();
    for f in &frames[8..12] {
        tick(&mut m, f);
    }
    let out = m.interrupt(&frames[12], &mut master);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("`hlat` is no referee call"), "the bad call named: {stderr}");
    let logged = LoggedMatch::read(&log).expect("the match's log");
    assert_eq!(logged.ticks.len(), 13);
    let commands: Vec<_> = logged.ticks.iter().map(|t| t.input.game.command().expect("a game")).collect();
    let want = [[GameCommand::Halt; 4], [GameCommand::Running; 4], [GameCommand::Halt; 4]].concat();
    assert_eq!(&commands[..12], &want[..], "each call from the next tick on");
    // Halted, every wheel stands and nothing kicks; running, the team moves.
    let moving = |t: &host::io::log::LoggedTick| {
        t.commands
            .commands()
            .iter()
            .any(|c| c.left_m_s != 0.0 || c.right_m_s != 0.0 || c.kick_strength != 0.0)
    };
    assert!(logged.ticks[..4].iter().chain(&logged.ticks[8..12]).all(|t| !moving(t)), "halted");
    assert!(logged.ticks[4..8].iter().any(moving), "running");
    assert_eq!(host::replay::replay(&logged, |_| {}).first_difference, None);
    // Each call an event of the log (`foxglove.Log`).
    let events: Vec<String> =
        common::logged(&log, "/events").iter().map(|e| e["message"].to_string()).collect();
    assert_eq!(events.len(), 3, "{events:?}");
    assert!(
        events[0].contains("Halt") && events[1].contains("Running") && events[2].contains("Halt"),
        "{events:?}"
    );
    let _ = std::fs::remove_file(&log);
    let _ = std::fs::remove_file(&link);
}

#[test]
fn match_plays_on_ssl_vision_from_the_sim_server_onto_the_radio() {
    use host::simulation::sim_server::{Pace, ServerConfig, SimServer};
    let _turn = turn();
    let link = scratch("ssl");
    let log = link.with_file_name("match.mcap");
    let _ = std::fs::remove_file(&log);
    let (mut master, _held) = plug_held(&link);
    let port = std::net::UdpSocket::bind("127.0.0.1:0").expect("bind").local_addr().expect("addr").port();
    let vision = format!("ssl:127.0.0.1:{port}");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["match", "--vision", &vision, "--color", "yellow", "--side", "right", "--radio"])
        .arg(&link)
        .arg("--log")
        .arg(&log)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run cmunited");
    std::thread::sleep(Duration::from_millis(300));
    // Our simulator speaks SSL-vision to the match (its FIRASim frames go nowhere).
    let nowhere = std::net::UdpSocket::bind("127.0.0.1:0").expect("bind");
    let mut server = SimServer::open(ServerConfig {
        field: proto::geom::FieldGeometry::VSS3,
        robots: 3,
        opponent: None,
        vision: nowhere.local_addr().expect("addr"),
        command: "127.0.0.1:0".parse().expect("addr"),
        ssl_vision: Some(format!("127.0.0.1:{port}").parse().expect("addr")),
        pace: Pace::RealTime,
        duration_s: None,
        seed: 3,
    })
    .expect("a server");
    let mut frames = 0;
    for _ in 0..30 {
        server.frame().expect("a frame");
        std::thread::sleep(Duration::from_millis(10));
        let bytes = drain(&mut master, 0);
        let mut decoder = proto::FrameDecoder::<64>::new();
        decoder.feed(&bytes, |raw| {
            let f = proto::CommandFrame::from_framed(raw, 0).expect("a command frame of link 0");
            assert_eq!(f.robots.len(), 3, "a command for each of our three robots");
            frames += 1;
        });
    }
    let pid = child.id().to_string();
    assert!(std::process::Command::new("kill").args(["-INT", &pid]).status().expect("kill").success());
    let deadline = Instant::now() + Duration::from_secs(10);
    while child.try_wait().expect("wait").is_none() {
        assert!(Instant::now() < deadline, "the match did not stop on Ctrl-C");
        let _ = drain(&mut master, 0);
    }
    let out = child.wait_with_output().expect("finished");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(frames >= 25, "command frames for the SSL-vision frames: {frames}");
    let logged = host::io::log::LoggedMatch::read(&log).expect("the log");
    assert!(logged.ticks.len() >= 25 && logged.ticks.iter().all(|t| t.input.frame.robots().len() == 6));
    assert_eq!(host::replay::replay(&logged, |_| {}).first_difference, None);
    let _ = std::fs::remove_file(&log);
    let _ = std::fs::remove_file(&link);
}
