//! The whole brain tick for 5 v 5 (criterion): world model (ball filter, ten robot tracks,
//! latency compensation), the full team strategy (roles, goalkeeper, defender, action selection
//! over the n² actions, SPAR for the passive attackers), the skills and motion control, and the
//! fixed-size output; on a recorded sequence of detection frames (the ball rolling through a
//! crowd), warmed up first.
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
            // The frames again, with their times moved on so that the filters keep running.
            let mut f = frames[i % frames.len()];
            let lap = (i / frames.len()) as f64 + 1.0;
            f.t_capture_s += lap * 10.0;
            i += 1;
            black_box(brain.tick(black_box(&f), &game).commands.count)
        })
    });
}

criterion_group!(brain_tick, benches);
criterion_main!(brain_tick);
