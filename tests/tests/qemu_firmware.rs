//! The real firmware image in QEMU (`mps2-an386`, Cortex-M4): proto frames in on UART0, every
//! PWM and pin change read back from UART1, telemetry back on UART0. A second test runs the
//! `qemu-panic` test image (the same loop, panicking on purpose after some frames) and checks
//! that the panic handler brakes both motors and puts the bridge in standby.
//!
//! Needs `qemu-system-arm` and the images built by `scripts/build-firmware.sh`. Without them the
//! tests are reported as ignored, with the reason (`tests/build.rs` decides); with
//! `REQUIRE_QEMU=1` or `CI` set (as in `.ci/run`) they run and fail on whatever is missing. An
//! image older than the sources it is built from fails the test (rebuild it).

use std::{
    collections::HashMap,
    io::{BufRead, BufReader, Read, Write},
    os::unix::net::{UnixListener, UnixStream},
    path::{Path, PathBuf},
    process::{Child, Command, Stdio},
    sync::{Mutex, mpsc},
    thread,
    time::{Duration, Instant},
};

use firmware::drive::DriveConfig;
use proto::{CommandFlags, CommandFrame, FrameDecoder, RobotCommand, Telemetry, downlink, framing};

/// The images' robot id and team (firmware/boards/qemu/src/app.rs).
const ROBOT: u8 = 1;
const TEAM: u8 = 0;
/// Frames after which the `qemu-panic` image panics (firmware/boards/qemu/src/bin/panic.rs).
const PANIC_AFTER_FRAMES: usize = 20;
/// Every output of the fake bridge at rest: both motors braked, the kicker low.
const IDLE: [(&str, u32); 7] =
    [("L.pwm", 0), ("L.a", 1), ("L.b", 1), ("R.pwm", 0), ("R.a", 1), ("R.b", 1), ("K", 0)];

/// One QEMU at a time: the tests' timing windows were measured with one emulator running.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// One report line: firmware time (µs), what changed, its new value.
#[derive(Debug, Clone, PartialEq)]
struct Change {
    t_us: u64,
    name: String,
    value: u32,
}

struct Qemu {
    child: Child,
    radio: UnixStream,
    changes: mpsc::Receiver<Change>,
    _dir: TempDir,
}

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

/// The image `name` (or the one the environment variable `env` names) and the emulator, or why
/// the test cannot run.
fn prerequisites(name: &str, env: &str) -> Result<(PathBuf, PathBuf), String> {
    let elf =
        std::env::var_os(env).map_or_else(|| Path::new(env!("QEMU_IMAGES_DIR")).join(name), PathBuf::from);
    if !elf.is_file() {
        return Err(format!("no firmware image at {} (run scripts/build-firmware.sh)", elf.display()));
    }
    let qemu = std::env::var_os("PATH")
        .into_iter()
        .flat_map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .map(|d| d.join("qemu-system-arm"))
        .find(|p| p.is_file())
        .ok_or("qemu-system-arm is not installed (Debian: apt-get install qemu-system-arm)")?;
    Ok((elf, qemu))
}

fn accept(listener: &UnixListener, child: &mut Child, what: &str) -> UnixStream {
    listener.set_nonblocking(true).expect("nonblocking");
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        match listener.accept() {
            Ok((s, _)) => {
                s.set_nonblocking(false).expect("blocking");
                return s;
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                if let Ok(Some(status)) = child.try_wait() {
                    panic!("qemu exited before connecting {what}: {status}");
                }
                assert!(Instant::now() < deadline, "qemu did not connect {what}");
                thread::sleep(Duration::from_millis(10));
            }
            Err(e) => panic!("accept {what}: {e}"),
        }
    }
}

/// Every file the QEMU images are built from.
fn image_sources() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else {
                out.push(p);
            }
        }
    }
    let root = workspace_root();
    let mut out = Vec::new();
    for d in ["proto/src", "firmware/src", "firmware/boards/qemu"] {
        walk(&root.join(d), &mut out);
    }
    out.extend(
        ["proto/Cargo.toml", "firmware/Cargo.toml", "firmware/boards/Cargo.toml"].map(|f| root.join(f)),
    );
    out
}

/// The image and the emulator; a test that runs without them, or with an image older than its
/// sources, fails naming what is wrong.
fn image(name: &str, env: &str) -> (PathBuf, PathBuf) {
    let (elf, qemu) =
        prerequisites(name, env).unwrap_or_else(|why| panic!("the QEMU test cannot run: {why}"));
    let built = std::fs::metadata(&elf).and_then(|m| m.modified()).expect("image mtime");
    if std::env::var_os(env).is_none() {
        for src in image_sources() {
            let changed = std::fs::metadata(&src).and_then(|m| m.modified()).expect("source mtime");
            assert!(
                changed <= built,
                "{} is older than {}: run scripts/build-firmware.sh",
                elf.display(),
                src.display()
            );
        }
    }
    (elf, qemu)
}

/// A frame whose CRC bytes are changed and which is then COBS-encoded again: only the CRC
/// check rejects it.
fn crc_only_bad(team: u8, seq: u16, robots: &[RobotCommand]) -> Vec<u8> {
    let mut f = CommandFrame { team, seq, ..Default::default() };
    for r in robots {
        f.robots.push(*r).expect("fits");
    }
    let mut raw = [0; downlink::MAX_LEN];
    let n = f.encode(&mut raw).expect("encodes");
    raw[n - 1] ^= 0x5A;
    let mut out = [0; downlink::MAX_WIRE_LEN];
    let w = framing::encode(&raw[..n], &mut out).expect("fits");
    out[..w].to_vec()
}

fn start(elf: &Path, qemu: &Path) -> Qemu {
    let image = elf.file_name().and_then(|n| n.to_str()).unwrap_or("image");
    let dir = std::env::temp_dir().join(format!("cmunited-qemu-{}-{image}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (radio_path, report_path) = (dir.join("radio.sock"), dir.join("report.sock"));
    let radio_l = UnixListener::bind(&radio_path).expect("bind radio");
    let report_l = UnixListener::bind(&report_path).expect("bind report");
    let mut child = Command::new(qemu)
        .args(["-machine", "mps2-an386", "-cpu", "cortex-m4", "-display", "none", "-monitor", "none"])
        .arg("-chardev")
        .arg(format!("socket,id=radio,path={}", radio_path.display()))
        .arg("-chardev")
        .arg(format!("socket,id=report,path={}", report_path.display()))
        .args(["-serial", "chardev:radio", "-serial", "chardev:report", "-kernel"])
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .expect("spawn qemu");
    let radio = accept(&radio_l, &mut child, "UART0");
    let report = accept(&report_l, &mut child, "UART1");
    let (tx, changes) = mpsc::channel();
    thread::spawn(move || {
        for line in BufReader::new(report).lines() {
            let Ok(line) = line else { break };
            let mut it = line.split_whitespace();
            let (Some(t), Some(name), Some(v)) = (it.next(), it.next(), it.next()) else { continue };
            let (Ok(t_us), Ok(value)) = (t.parse(), v.parse()) else { continue };
            if tx.send(Change { t_us, name: name.to_string(), value }).is_err() {
                break;
            }
        }
    });
    Qemu { child, radio, changes, _dir: TempDir(dir) }
}

/// Firmware time is a wrapping u32 of µs; the test runs far shorter than a wrap.
fn frame(team: u8, seq: u16, robots: &[RobotCommand]) -> Vec<u8> {
    let mut f = CommandFrame { team, seq, ..Default::default() };
    for r in robots {
        f.robots.push(*r).expect("fits");
    }
    let mut out = [0; downlink::MAX_WIRE_LEN];
    f.to_wire(&mut out).expect("encodes").to_vec()
}

fn drive(robot_id: u8, l: i16, r: i16) -> RobotCommand {
    RobotCommand { robot_id, v_left_mm_s: l, v_right_mm_s: r, kick_power: 0, flags: CommandFlags::empty() }
}

/// Every change that arrives within `wait`.
fn drain(q: &Qemu, wait: Duration) -> Vec<Change> {
    let deadline = Instant::now() + wait;
    let mut out = Vec::new();
    while let Some(left) = deadline.checked_duration_since(Instant::now()) {
        match q.changes.recv_timeout(left) {
            Ok(c) => out.push(c),
            Err(_) => break,
        }
    }
    out
}

fn apply(state: &mut HashMap<String, u32>, changes: &[Change]) {
    for c in changes {
        state.insert(c.name.clone(), c.value);
    }
}

/// Power-up: the boot line, everything idle (braked, kicker low), and only then the bridge out
/// of standby. Returns the state.
fn check_boot(q: &Qemu) -> HashMap<String, u32> {
    let boot = drain(q, Duration::from_millis(300));
    assert!(boot.iter().any(|c| c.name == "boot" && c.value == u32::from(ROBOT)), "{boot:?}");
    let mut state = HashMap::new();
    apply(&mut state, &boot);
    for (k, v) in IDLE.into_iter().chain([("STBY", 1)]) {
        assert_eq!(state.get(k), Some(&v), "idle {k} at power-up: {boot:?}");
    }
    let standby_off = boot.iter().position(|c| c.name == "STBY").expect("STBY written");
    for (k, _) in IDLE {
        let written = boot.iter().position(|c| c.name == k).expect("written at power-up");
        assert!(written < standby_off, "{k} set before the bridge leaves standby: {boot:?}");
    }
    state
}

#[test]
#[cfg_attr(
    qemu_missing,
    ignore = "needs qemu-system-arm and the images of scripts/build-firmware.sh (.ci/run runs it)"
)]
fn firmware_image_in_qemu_drives_kicks_fails_safe_and_ignores_bad_frames() {
    let (elf, qemu) = image("qemu", "FIRMWARE_QEMU_ELF");
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let mut q = start(&elf, &qemu);
    eprintln!("firmware image: {}", elf.display());
    let mut state = check_boot(&q);

    // Phase 1: drive left forward, right backward; kick once; ask for telemetry once.
    let first = RobotCommand {
        kick_power: 255,
        flags: CommandFlags::KICK.union(CommandFlags::TELEMETRY),
        ..drive(ROBOT, 1000, -500)
    };
    let mut seq = 0u16;
    let mut phase1 = Vec::new();
    for i in 0..30 {
        let rec = if i == 0 { first } else { drive(ROBOT, 1000, -500) };
        q.radio.write_all(&frame(TEAM, seq, &[drive(4, 9, 9), rec])).expect("send");
        seq += 1;
        phase1.extend(drain(&q, Duration::from_millis(10)));
    }
    phase1.extend(drain(&q, Duration::from_millis(20)));
    let last_rx = phase1.iter().rev().find(|c| c.name == "rx").cloned().expect("frames taken");
    // What the outputs were at the last frame, before the failsafe could act.
    let before_stop: Vec<Change> = phase1.iter().filter(|c| c.t_us <= last_rx.t_us).cloned().collect();
    apply(&mut state, &before_stop);
    let d = DriveConfig::default();
    assert_eq!(state["L.pwm"], d.duty_for(1000) as u32, "left duty");
    assert_eq!((state["L.a"], state["L.b"]), (1, 0), "left forward");
    assert_eq!(state["R.pwm"], d.duty_for(500) as u32, "right duty");
    assert_eq!((state["R.a"], state["R.b"]), (0, 1), "right reverse");
    // The duty rose in slew-limited steps (at most `slew_per_ms` per ms), never in one jump.
    let left: Vec<(u64, u32)> =
        before_stop.iter().filter(|c| c.name == "L.pwm").map(|c| (c.t_us, c.value)).collect();
    assert!(left.len() >= 10, "slew steps: {left:?}");
    // Report lines are stamped when written, up to one control tick after the tick that
    // changed the duty, so each step is allowed one tick of stamp jitter; the whole ramp must
    // take at least full duty / slew rate.
    let rate = u64::from(d.slew_per_ms);
    for w in left.windows(2) {
        let allowed = rate * (w[1].0 - w[0].0 + 1000) / 1000;
        assert!(u64::from(w[1].1.abs_diff(w[0].1)) <= allowed, "slew limit broken: {w:?} in {left:?}");
    }
    let (t0, t1) = (left[0].0, left[left.len() - 1].0);
    let min_ramp_us = u64::from(left[left.len() - 1].1 - left[0].1) * 1000 / rate;
    assert!(t1 - t0 + 1000 >= min_ramp_us, "ramp of {} µs is faster than the slew limit", t1 - t0);
    // One kick pulse of 10 ms (full power): the pin moves on 1 kHz control ticks, so the pulse
    // is 9–11 ms, and the report stamps add up to half a millisecond of jitter when QEMU's
    // SysTick runs late on a loaded machine (seen in CI: 8.98 ms).
    let kicks: Vec<&Change> = phase1.iter().filter(|c| c.name == "K").collect();
    assert_eq!(kicks.iter().map(|c| c.value).collect::<Vec<_>>(), vec![1, 0], "one pulse: {kicks:?}");
    let pulse = kicks[1].t_us - kicks[0].t_us;
    assert!((8_500..=11_500).contains(&pulse), "pulse {pulse} µs");

    // Telemetry came back on UART0 for the one request.
    q.radio.set_read_timeout(Some(Duration::from_millis(500))).expect("timeout");
    let mut dec = FrameDecoder::<64>::new();
    let mut telemetry = Vec::new();
    let mut buf = [0u8; 256];
    while telemetry.is_empty() {
        let n = q.radio.read(&mut buf).expect("telemetry bytes within 500 ms");
        assert!(n > 0, "UART0 closed");
        dec.feed(&buf[..n], |r| telemetry.push(Telemetry::from_framed(r, TEAM)));
    }
    let t = telemetry[0].expect("valid telemetry");
    assert_eq!((t.robot_id, t.team, t.frames_accepted, t.battery_mv), (ROBOT, TEAM, 1, 7400));
    assert_eq!(t.hw_errors, 0, "the fakes never fail");

    // Phase 2: silence. The failsafe brakes both motors 100 ms after the last frame taken.
    let stop = drain(&q, Duration::from_millis(250));
    let after: Vec<Change> =
        phase1.iter().filter(|c| c.t_us > last_rx.t_us).chain(stop.iter()).cloned().collect();
    let brake = after.iter().find(|c| c.name == "L.pwm" && c.value == 0).expect("failsafe braked");
    let waited = brake.t_us - last_rx.t_us;
    // The watchdog's 100 ms, the next 1 kHz control tick, and the stamp jitter of the reports.
    assert!((99_500..=102_500).contains(&waited), "failsafe after {waited} µs");
    apply(&mut state, &after);
    for (k, v) in IDLE {
        assert_eq!(state.get(k), Some(&v), "braked {k}");
    }

    // Phase 3: garbage, frames for another robot, for another team, corrupted frames, one that
    // only the CRC rejects: nothing changes and nothing is taken.
    let mut corrupted = frame(TEAM, seq + 100, &[drive(ROBOT, 1500, 1500)]);
    corrupted[5] ^= 0x04;
    let bad: Vec<Vec<u8>> = vec![
        vec![0x13, 0x37, 0xFF, 0x00, 0x00, 0x42],
        (0..=255u8).collect(),
        vec![0],
        frame(TEAM, seq + 1, &[drive(2, 1500, 1500)]),
        frame(TEAM + 5, seq + 2, &[drive(ROBOT, 1500, 1500)]),
        corrupted,
        frame(TEAM, seq + 3, &[drive(ROBOT, 1500, 1500)])[..10].to_vec(),
        vec![0],
        crc_only_bad(TEAM, seq + 4, &[drive(ROBOT, 1500, 1500)]),
    ];
    for _ in 0..5 {
        for b in &bad {
            q.radio.write_all(b).expect("send");
        }
        thread::sleep(Duration::from_millis(20));
    }
    let noise = drain(&q, Duration::from_millis(200));
    assert!(noise.is_empty(), "bad frames changed something: {noise:?}");

    // Phase 4: a live link. Good frames (forward) every 20 ms; between them, with reverse and a
    // kick: the last number again, older numbers, a newer one that only its CRC spoils, and a
    // new number whose records are all for other robots. Only the good frames count: forward
    // at the asked duty, never reverse, no kick.
    let bad_cmd = RobotCommand { kick_power: 255, flags: CommandFlags::KICK, ..drive(ROBOT, -1500, -1500) };
    let others = [
        RobotCommand { robot_id: 0, ..bad_cmd },
        RobotCommand { robot_id: 2, ..bad_cmd },
        RobotCommand { robot_id: 4, ..bad_cmd },
    ];
    let base = seq + 1000;
    let mut live = Vec::new();
    for i in 0..12u16 {
        let s = base + 2 * i;
        q.radio.write_all(&frame(TEAM, s, &[drive(2, 9, 9), drive(ROBOT, 600, 600)])).expect("send");
        live.extend(drain(&q, Duration::from_millis(10)));
        for stale in [s, s.wrapping_sub(1), s.wrapping_sub(7)] {
            q.radio.write_all(&frame(TEAM, stale, &[bad_cmd])).expect("send");
        }
        q.radio.write_all(&crc_only_bad(TEAM, s + 1, &[bad_cmd])).expect("send");
        q.radio.write_all(&frame(TEAM, s + 1, &others)).expect("send");
        live.extend(drain(&q, Duration::from_millis(10)));
    }
    let taken = live.iter().filter(|c| c.name == "rx").count();
    assert!(taken >= 6, "the good frames were taken: {live:?}");
    let wrong: Vec<&Change> = live
        .iter()
        .filter(|c| {
            (c.name == "K" && c.value == 1) || (matches!(c.name.as_str(), "L.a" | "R.a") && c.value == 0)
        })
        .collect();
    assert!(wrong.is_empty(), "a stale, CRC-spoilt or other robots' frame acted: {wrong:?}");
    let mut state = HashMap::new();
    apply(&mut state, &live);
    assert_eq!(
        state.get("L.pwm"),
        Some(&(d.duty_for(600) as u32)),
        "forward at the good frames' duty: {live:?}"
    );
    assert_eq!(state.get("R.pwm"), Some(&(d.duty_for(600) as u32)), "{live:?}");
}

/// The `qemu-panic` image runs the normal loop and panics after [`PANIC_AFTER_FRAMES`] frames,
/// while the wheels are driven and frames keep coming: the panic handler, not the failsafe,
/// must set both duties to zero, brake both motors, lower the kicker and then put the bridge in
/// standby, at once; after that the image is halted and nothing changes any more.
#[test]
#[cfg_attr(
    qemu_missing,
    ignore = "needs qemu-system-arm and the images of scripts/build-firmware.sh (.ci/run runs it)"
)]
fn a_panic_in_the_firmware_brakes_both_motors_and_disables_the_bridge() {
    let (elf, qemu) = image("qemu-panic", "FIRMWARE_QEMU_PANIC_ELF");
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let mut q = start(&elf, &qemu);
    eprintln!("firmware image: {}", elf.display());
    let mut state = check_boot(&q);

    // Drive: left forward, right backward, a frame every 10 ms, past the panic.
    let mut changes = Vec::new();
    for seq in 0..PANIC_AFTER_FRAMES as u16 + 10 {
        q.radio.write_all(&frame(TEAM, seq, &[drive(ROBOT, 1000, -500)])).expect("send");
        changes.extend(drain(&q, Duration::from_millis(10)));
    }
    changes.extend(drain(&q, Duration::from_millis(200)));
    let rx: Vec<usize> = (0..changes.len()).filter(|&i| changes[i].name == "rx").collect();
    // The image reports the last sequence number taken each time its count of frames goes up;
    // frames that arrive together (a loaded machine) are one report. Sequence numbers start at
    // 0, so the panic came once frame PANIC_AFTER_FRAMES - 1 (or one that came with it) was in.
    let last_seq = rx.last().map(|&i| changes[i].value as usize);
    assert!(
        last_seq.is_some_and(|s| (PANIC_AFTER_FRAMES - 1..=PANIC_AFTER_FRAMES).contains(&s)),
        "frames taken before the panic: {changes:?}"
    );
    let panic_at = changes.iter().position(|c| c.name == "panic").expect("the panic handler reported");
    assert_eq!(panic_at, changes.len() - 1, "nothing changes after the panic: {changes:?}");

    // Until the last frame taken, the main loop drove the wheels (the panic comes right after).
    let (driving, stop) = changes.split_at(rx[rx.len() - 1] + 1);
    apply(&mut state, driving);
    let d = DriveConfig::default();
    assert_eq!(state["L.pwm"], d.duty_for(1000) as u32, "left duty before the panic");
    assert_eq!((state["L.a"], state["L.b"]), (1, 0), "left forward before the panic");
    assert_eq!(state["R.pwm"], d.duty_for(500) as u32, "right duty before the panic");
    assert_eq!((state["R.a"], state["R.b"]), (0, 1), "right reverse before the panic");
    assert_eq!(state["STBY"], 1, "bridge on before the panic");

    // Then the handler: everything off, the bridge to standby last, within a few milliseconds
    // of the last frame (far inside the failsafe's 100 ms, and frames were still coming).
    apply(&mut state, stop);
    for (k, v) in IDLE.into_iter().chain([("STBY", 0)]) {
        assert_eq!(state.get(k), Some(&v), "{k} after the panic: {stop:?}");
    }
    let outputs: Vec<&str> = stop.iter().filter(|c| c.name != "panic").map(|c| c.name.as_str()).collect();
    assert_eq!(outputs.last(), Some(&"STBY"), "the bridge goes to standby after the brake: {stop:?}");
    let took = stop[stop.len() - 1].t_us.checked_sub(driving[driving.len() - 1].t_us);
    let took = took.expect("report stamps in order");
    assert!(took < 5_000, "the panic stop took {took} µs after the last frame: {stop:?}");
}
