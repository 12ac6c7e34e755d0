//! The ball filter over the whole field (issue 11; a bench binary, the figures go in
//! host/README.md): 300 runs from anywhere at 0.5–4 m/s (`simulation::ball_trials::draw`) and
//! 200 runs at a wall with a burst of 10 missed frames about the bounce (`draw_burst`), on the
//! simulator's default camera; and 300 chases over the whole field (`ball_trials::chase`, seeds
//! `SEED_OFFSET + 70000 + k`). Frames count from 0.1 s after the ball was first in one
//! (`ball_trials::ACQUIRE_S`).
//!
//! `cargo bench -p host --bench ball_trials` (`TRIALS_SCALE=0.2` for a fifth of the runs;
//! `SEED_OFFSET=100000` for seeds of one's own, to tune on; `BRAIN_CONFIG=FILE.toml` for a
//! world model configured as `--config` does; `SHOW_FAILS=1` lists the windows whose goal
//! question was predicted wrong). Run k has seed `SEED_OFFSET + k`, burst run k
//! `SEED_OFFSET + 50000 + k`.

use host::simulation::ball_trials::{self, FrameSample};
use sim::SimConfig;

fn quantile(v: &mut [f32], q: f64) -> f32 {
    if v.is_empty() {
        return f32::NAN;
    }
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn mm(v: &mut [f32]) -> String {
    format!(
        "median {:.1} mm, p90 {:.1} mm, max {:.1} mm (n = {})",
        quantile(v, 0.5) * 1e3,
        quantile(v, 0.9) * 1e3,
        quantile(v, 1.0) * 1e3,
        v.len()
    )
}

fn main() {
    let env = host::simulation::trials::BenchEnv::from_env().unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let (n, offset, world) = (|k: u64| env.count(k), env.seed_offset, env.brain.world);
    let config = SimConfig::default();

    let runs: Vec<Vec<FrameSample>> = (0..n(300))
        .map(|k| ball_trials::play(&config, world, &ball_trials::draw(&config.field, offset + k)))
        .collect();
    let frames = runs.iter().flatten().filter(|s| s.acquired);
    let nonfinite = frames.clone().filter(|s| !s.finite).count();
    let mut now: Vec<f32> = frames.clone().filter_map(|s| s.now_error_m).collect();
    let mut after: Vec<f32> =
        frames.clone().filter(|s| s.since_contact_s <= 0.25).filter_map(|s| s.now_error_m).collect();
    let teleports = frames
        .clone()
        .filter(|s| s.since_end_contact_s <= 0.5 && s.now_error_m.is_some_and(|e| e > 0.10))
        .count();
    let contacts: usize = runs
        .iter()
        .map(|r| r.windows(2).filter(|w| w[1].since_contact_s < w[0].since_contact_s).count())
        .sum();
    let aheads = frames.clone().filter_map(|s| s.ahead);
    let mut free: Vec<f32> = aheads.clone().filter(|a| !a.wall_in_window).map(|a| a.error_m).collect();
    let mut walls: Vec<f32> = aheads.clone().filter(|a| a.wall_in_window).map(|a| a.error_m).collect();
    let goal_windows = aheads.clone().filter(|a| a.truth_goal() == Some(true)).count();
    let goal_wrong = aheads.clone().filter(|a| a.goal_wrong()).count();
    let decided = aheads.clone().filter(|a| a.truth_goal().is_some()).count();
    let grazes = aheads.clone().filter(|a| a.post_graze_m < ball_trials::POST_MARGIN_M).count();
    let all = aheads.clone().count();
    let horizon_only_wrong = aheads
        .clone()
        .filter(|a| a.truth_goal_horizon_only().is_some_and(|g| g != a.predicted_entry_s.is_some()))
        .count();
    if std::env::var_os("SHOW_FAILS").is_some() {
        for (k, run) in runs.iter().enumerate() {
            for s in run.iter().filter(|s| s.acquired && s.ahead.is_some_and(|a| a.goal_wrong())) {
                let a = s.ahead.expect("filtered on it");
                println!(
                    "  goal wrong: seed {} t {:.3} s, truth entry {:?}, predicted entry {:?}, error {:.0} mm, inner {} outer {} graze {:.1} mm",
                    offset + k as u64,
                    s.t,
                    a.truth_entry_s,
                    a.predicted_entry_s,
                    a.error_m * 1e3,
                    a.truth_in_inner,
                    a.truth_in_outer,
                    a.post_graze_m * 1e3
                );
            }
        }
    }
    println!(
        "ball filter over the whole field: {} runs, seeds {offset} up, {contacts} wall contacts",
        runs.len()
    );
    println!("  now:                      {}", mm(&mut now));
    println!("  now, 0.25 s after a wall: {}", mm(&mut after));
    println!("  frames > 10 cm off within 0.5 s of an end-wall contact: {teleports}");
    println!("  non-finite estimates: {nonfinite}");
    println!("  0.5 s ahead, free rolls:  {}", mm(&mut free));
    println!("  0.5 s ahead, wall hits:   {}", mm(&mut walls));
    println!(
        "  0.5 s ahead, in a goal or not: {goal_windows} windows in; {decided} of {all} decided (not a goal line crossed within {:.0} ms of the window's ends, nor the ball within {:.0} mm of one, nor a post grazed within {:.0} mm: {grazes}), {goal_wrong} of them wrong ({horizon_only_wrong} with the horizon's margin only)",
        ball_trials::GOAL_MARGIN_S * 1e3,
        ball_trials::LINE_MARGIN_M * 1e3,
        ball_trials::POST_MARGIN_M * 1e3
    );

    let bursts: Vec<Vec<FrameSample>> = (0..n(200))
        .map(|k| ball_trials::play(&config, world, &ball_trials::draw_burst(&config, offset + 50_000 + k)))
        .collect();
    let mut back: Vec<f32> = bursts.iter().filter_map(|r| ball_trials::first_back_error_m(r)).collect();
    println!("burst of {} missed frames across a bounce: {} runs", ball_trials::BURST_FRAMES, bursts.len());
    println!("  error at the first frame back: {}", mm(&mut back));

    let brain = host::BrainConfig { world, ..host::BrainConfig::default() };
    let chases: Vec<_> =
        (0..n(300)).map(|k| ball_trials::chase(&config, brain, offset + 70_000 + k)).collect();
    let mut heading: Vec<f32> = chases.iter().flat_map(|c| c.heading_errors_deg.iter().copied()).collect();
    let nonfinite: u32 = chases.iter().map(|c| c.nonfinite_frames).sum();
    let refused: u64 = chases.iter().map(|c| c.rejected_commands).sum();
    println!(
        "chases over the whole field (robot and ball anywhere, ball at 0.5–4 m/s): {} runs",
        chases.len()
    );
    println!(
        "  heading error: median {:.2}°, p90 {:.2}°, max {:.1}° (n = {}); non-finite frames {nonfinite}, commands refused {refused}",
        quantile(&mut heading, 0.5),
        quantile(&mut heading, 0.9),
        quantile(&mut heading, 1.0),
        heading.len()
    );
}
