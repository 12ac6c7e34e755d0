//! Accuracy of the world model on the simulator with its default noise and latency: the ball
//! now, the ball 0.5 s ahead, our robots' headings. Prints the figures it asserts.

use host::{BrainConfig, geom::Vec2, simulation::SimLoop};
use proto::msg::TeamColor;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use sim::{RobotSetup, Setup, SimConfig};

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

#[test]
fn ball_filter_accuracy_now_and_half_a_second_ahead() {
    let mut rng = Pcg64::seed_from_u64(5);
    let (mut now_err, mut ahead_err) = (Vec::new(), Vec::new());
    for trial in 0..40u64 {
        let speed = rng.random_range(0.5..2.0f32);
        let dir = rng.random_range(-core::f32::consts::PI..core::f32::consts::PI);
        let setup = Setup {
            ball_xy: (rng.random_range(-0.8..0.8), rng.random_range(-0.4..0.4)),
            ball_velocity: (speed * dir.cos(), speed * dir.sin()),
            robots: vec![],
        };
        let mut lp =
            SimLoop::new(SimConfig { seed: trial, ..SimConfig::default() }, &setup, BrainConfig::default());
        let mut pending: Vec<(f64, Vec2)> = Vec::new();
        while lp.sim.time() < 3.0 {
            let frames = lp.frames;
            lp.step();
            let t = lp.sim.time();
            let b = lp.sim.ball();
            let truth = Vec2::new(b.x, b.y);
            pending.retain(|(due, p)| {
                if *due <= t + 1e-9 {
                    ahead_err.push((*p - truth).length());
                    false
                } else {
                    true
                }
            });
            if lp.frames == frames || t < 0.3 {
                continue;
            }
            let w = lp.brain.world();
            if let Some(est) = w.ball_at(t) {
                now_err.push((est.position - truth).length());
            }
            if let Some(p) = w.ball_at(t + 0.5) {
                pending.push((t + 0.5, p.position));
            }
        }
    }
    let (now, ahead) = (median(now_err), median(ahead_err));
    println!("ball position error, median: now {:.2} mm, 0.5 s ahead {:.1} mm", now * 1e3, ahead * 1e3);
    // Measured (seeded, so the same on every machine): now 1.85 mm, 0.5 s ahead 9.0 mm. The
    // bounds leave 60 % and 22 % of headroom; the one ahead is what a filter without its
    // rolling friction breaks (a friction-free predict step gives 13.4 mm; scripts/mutants.sh).
    assert!(now <= 0.003, "ball now: {now} m");
    assert!(ahead <= 0.011, "ball 0.5 s ahead: {ahead} m");
}

#[test]
fn robot_heading_accuracy_while_driving() {
    let mut errs = Vec::new();
    // 24 runs: with fewer, the median swings with the noise draws (6 runs gave 1.9° to 4.5°
    // on different random streams of the same code).
    for seed in 0..24u64 {
        let setup = Setup {
            ball_xy: (0.6 - 0.2 * (seed % 6) as f32, 0.4),
            ball_velocity: (0.0, -0.5),
            robots: vec![RobotSetup { team: TeamColor::Yellow, id: 0, x: -0.7, y: -0.3, heading: 2.0 }],
        };
        // The robot chases the ball (no strategy), as when the figure was first measured: with the
        // default team it shoots instead, and the figure would move with the strategy (2.64°
        // there), not with the filter.
        let mut config = BrainConfig::default();
        config.strategy.variant = host::strategy::Variant::None;
        let mut lp = SimLoop::new(SimConfig { seed, ..SimConfig::default() }, &setup, config);
        // The true heading at every step, to compare a belief with the truth at its own time.
        let mut truth: Vec<(f64, f32)> = Vec::new();
        while lp.sim.time() < 3.0 {
            let frames = lp.frames;
            lp.step();
            truth.push((lp.sim.time(), lp.sim.robot(TeamColor::Yellow, 0).expect("robot").heading));
            if lp.frames == frames || lp.sim.time() < 0.3 {
                continue;
            }
            let w = lp.brain.world();
            let Some(r) = w.robot(0) else { continue };
            // Interpolated between the two steps around the belief's time.
            let Some(i) = truth.iter().position(|s| s.0 >= w.now_s) else { continue };
            let (a, b) = (truth[i.saturating_sub(1)], truth[i]);
            let k = if b.0 > a.0 { ((w.now_s - a.0) / (b.0 - a.0)) as f32 } else { 0.0 };
            let at = a.1 + host::geom::wrap(b.1 - a.1) * k;
            errs.push(host::geom::wrap(r.heading - at).abs().to_degrees());
        }
    }
    let mut sorted = errs.clone();
    sorted.sort_by(f32::total_cmp);
    let p90 = sorted[sorted.len() * 9 / 10];
    let m = median(errs);
    println!("our robot heading error while driving: median {m:.2} deg, 90th percentile {p90:.2} deg");
    // The target is 3°; measured 0.84° (host/README.md), chasing. It was 3.30° while the
    // simulator let a robot's torque stand from step to step: the heading swung ±0.3 rad at
    // about 6 Hz with both wheels commanded alike, and any estimate 43 ms late erred with it.
    assert!(m <= 1.2, "heading: {m} deg");
    // Issue 11 asks 5° at the 90th percentile; measured 2.26° (it was 11.6° with the torque
    // standing from step to step).
    assert!(p90 <= 3.0, "heading, 90th percentile: {p90} deg");
}
