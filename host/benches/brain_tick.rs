//! The whole brain tick for 5 v 5 (criterion): world model (ball filter, ten robot tracks,
//! latency compensation), the full team strategy (roles, goalkeeper, defender, action selection
//! over the n² actions, SPAR for the passive attackers), the skills and motion control, and the
//! fixed-size output; on a recorded sequence of detection frames (the ball rolling through a
//! crowd), warmed up first.
//!
//! Beside it, the same tick from detection frame to radio bytes: the tick, the packer and the
//! serial radio's write to a pseudo-terminal (a thread plays the radio dongle, reading them).
//!
//! `cargo bench -p host --bench brain_tick`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use host::{Brain, BrainConfig, GameState};
use proto::msg::{BallDetection, DetectionFrame, RobotDetection, TeamColor};

fn frames() -> Vec<DetectionFrame> {
    (0..600)
        .map(|k| {
            let t = f64::from(k) / 60.0;
            let s = t as f32;
            let mut f = DetectionFrame::empty(k, t);
            for id in 0..5u8 {
                let i = f32::from(id);
                let (x, y) = (-1.1 + 0.45 * i + 0.1 * (s + i).sin(), -0.5 + 0.25 * i + 0.1 * (0.7 * s).cos());
                f.push_robot(RobotDetection::new(TeamColor::Yellow, x, y, Some(id), Some(0.3 * i + 0.2 * s)));
                f.push_robot(RobotDetection::new(
                    TeamColor::Blue,
                    -x * 0.9,
                    y + 0.1,
                    Some(id),
                    Some(3.0 - 0.3 * i),
                ));
            }
            // The ball rolls to and fro through the middle.
            let bx = 0.9 * (0.4 * s).sin();
            let by = 0.4 * (0.25 * s).cos();
            f.set_ball(BallDetection { x_m: bx, y_m: by, confidence: 1.0 });
            f
        })
        .collect()
}

/// Frame `i` of the sequence played over and over, its time moved on by each lap so that the
/// filters keep running.
fn lap(frames: &[DetectionFrame], i: usize) -> DetectionFrame {
    let mut f = frames[i % frames.len()];
    f.t_capture_s += ((i / frames.len()) as f64 + 1.0) * 10.0;
    f
}

fn benches(c: &mut Criterion) {
    let frames = frames();
    let game = GameState::RUNNING;
    let mut brain = Brain::new(BrainConfig::default());
    for f in &frames {
        brain.tick(f, &game);
    }
    let mut i = 0;
    c.bench_function("brain tick, 5 v 5, full team", |b| {
        b.iter(|| {
            let f = lap(&frames, i);
            i += 1;
            black_box(brain.tick(black_box(&f), &game).commands.count)
        })
    });
}

fn to_radio(c: &mut Criterion) {
    use host::io::serial::{SerialConfig, SerialRadio};
    use serialport::SerialPort;
    use std::io::Read;
    let frames = frames();
    let game = GameState::RUNNING;
    let Ok((mut master, slave)) = serialport::TTYPort::pair() else {
        eprintln!("no pseudo-terminal here: the detection-to-radio bench is skipped");
        return;
    };
    let Some(port) = slave.name() else { return };
    drop(slave);
    let Ok(mut radio) = SerialRadio::open(SerialConfig { port, ..SerialConfig::default() }) else {
        eprintln!("the pty's slave would not open: the detection-to-radio bench is skipped");
        return;
    };
    let _ = master.set_timeout(std::time::Duration::from_millis(50));
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let reader = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                let _ = master.read(&mut buf);
            }
        })
    };
    let mut brain = Brain::new(BrainConfig::default());
    for f in &frames {
        brain.tick(f, &game);
    }
    let mut i = 0;
    c.bench_function("detection frame to radio bytes, 5 v 5, full team, pty", |b| {
        b.iter(|| {
            let f = lap(&frames, i);
            i += 1;
            black_box(host::runtime::cycle(&mut brain, black_box(&f), None, &game, &mut radio).is_ok())
        })
    });
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let _ = reader.join();
}

criterion_group!(brain_tick, benches, to_radio);
criterion_main!(brain_tick);
