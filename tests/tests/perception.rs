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
    // Measured (seeded, so the same on every machine): now 1.78 mm, 0.5 s ahead 7.6 mm. The
    // bounds leave 69 % and 25 % of headroom; the one ahead is what a filter without its
    // rolling friction breaks (a friction-free predict step gives 11.0 mm; scripts/mutants.sh).
    assert!(now <= 0.003, "ball now: {now} m");
    assert!(ahead <= 0.0095, "ball 0.5 s ahead: {ahead} m");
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

fn quantile(v: &mut [f32], q: f64) -> f32 {
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

#[test]
fn ball_filter_over_the_whole_field_through_wall_bounces() {
    // Issue 11's measurement on a sample (the bench `ball_trials` runs 300 and 200): balls from
    // anywhere at 0.5–4 m/s, and bursts of 10 missed frames across a bounce.
    use host::simulation::ball_trials::{self, FrameSample};
    let config = SimConfig::default();
    let world = host::world::WorldConfig::default();
    let runs: Vec<Vec<FrameSample>> =
        (0..60).map(|k| ball_trials::play(&config, world, &ball_trials::draw(&config.field, k))).collect();
    let frames: Vec<&FrameSample> = runs.iter().flatten().filter(|s| s.acquired).collect();
    assert!(frames.iter().all(|s| s.finite), "a non-finite ball estimate");
    let mut now: Vec<f32> = frames.iter().filter_map(|s| s.now_error_m).collect();
    let mut after: Vec<f32> =
        frames.iter().filter(|s| s.since_contact_s <= 0.25).filter_map(|s| s.now_error_m).collect();
    let mut walls: Vec<f32> =
        frames.iter().filter_map(|s| s.ahead).filter(|a| a.wall_in_window).map(|a| a.error_m).collect();
    let (now_med, after_p90, now_max) =
        (quantile(&mut now, 0.5), quantile(&mut after, 0.9), quantile(&mut now, 1.0));
    let (wall_med, wall_p90) = (quantile(&mut walls, 0.5), quantile(&mut walls, 0.9));
    let bursts: Vec<f32> = (0..40)
        .filter_map(|k| {
            let r = ball_trials::play(&config, world, &ball_trials::draw_burst(&config, 50_000 + k));
            ball_trials::first_back_error_m(&r)
        })
        .collect();
    let burst_med = quantile(&mut bursts.clone(), 0.5);
    println!(
        "whole field: now median {:.1} mm, p90 within 0.25 s of a wall {:.1} mm, max {:.1} mm; 0.5 s ahead across a wall median {:.1} mm, p90 {:.1} mm; first frame after a 10-frame burst median {:.1} mm",
        now_med * 1e3,
        after_p90 * 1e3,
        now_max * 1e3,
        wall_med * 1e3,
        wall_p90 * 1e3,
        burst_med * 1e3
    );
    // Seeded, so the same everywhere: measured 1.8 mm, 3.7 mm, 9.0 mm; 8.5 mm, 20.9 mm; 3.5 mm.
    // The bounds are the targets where those are tighter, else about 1.4 × the
    // figure: a filter whose update has no walls (its prediction still bouncing) gives 8.7 mm
    // after a wall, 57.9 mm at most, 37.8 mm at the 90th percentile ahead and 19.2 mm after a
    // burst, and fails all four.
    assert!(now_med <= 0.002, "ball now, median: {now_med} m");
    assert!(after_p90 <= 0.005, "ball now within 0.25 s of a wall, 90th percentile: {after_p90} m");
    assert!(now_max <= 0.013, "ball now, max: {now_max} m");
    assert!(wall_med <= 0.012 && wall_p90 <= 0.029, "0.5 s ahead across a wall: {wall_med} m, {wall_p90} m");
    assert!(burst_med <= 0.005, "first frame after a burst of misses: {burst_med} m");
}
