//! How many times faster than real time a whole 5 v 5 match runs, with the host brain in the
//! loop (camera model, brain, packer, radio model, the firmware core in all ten robots,
//! rapier2d at 240 Hz, the `chaser` team and the referee), on one core.
//!
//! `cargo bench -p host --bench match_speed` (a bench binary: it prints the figure; the
//! target is at least 200x). `PIXELS=1` plays it through the whole pixel pipeline instead
//! (each camera frame rendered, then our vision on it; target at least 50x).

use std::time::Instant;

use host::simulation::demo;

fn main() {
    // `cargo test --benches` runs bench binaries with `--bench` absent: keep that quick.
    let quick = !std::env::args().any(|a| a == "--bench");
    let half_s = if quick { 2.0 } else { 60.0 };
    let runs = if quick { 1 } else { 5 };
    let pixels = std::env::var("PIXELS").is_ok_and(|v| v == "1");
    let mut factors = Vec::new();
    for seed in 0..runs {
        let mut lp = demo::chaser_match(seed, half_s);
        if pixels {
            lp = lp.with_pixel_vision(sim::render::RenderConfig::default());
        }
        let started = Instant::now();
        lp.run_until(f64::INFINITY);
        let wall = started.elapsed().as_secs_f64();
        let factor = lp.sim.time() / wall;
        println!("seed {seed}: {:.0} s of match in {wall:.3} s: {factor:.0}x real time", lp.sim.time());
        factors.push(factor);
    }
    factors.sort_by(f64::total_cmp);
    let median = factors[factors.len() / 2];
    let (what, target) = if pixels { ("through pixels", 50) } else { ("on detections", 200) };
    println!(
        "5 v 5 vs chaser, brain in the loop, {what}: median {median:.0}x real time over {runs} matches (target {target}x)"
    );
}
