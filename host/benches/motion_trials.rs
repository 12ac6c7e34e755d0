//! The skills' measurements over the whole legal field (a bench binary; the figures go in
//! host/README.md): goto (500 seeded trials), goto with 1–3 static robots on the way (500),
//! intercept of rolling balls (500 feasible ones), shoot at an open goal (300), each split by
//! place. On the simulator with its default noise and latency and the firmware in the loop.
//!
//! `cargo bench -p host --bench motion_trials` (`TRIALS_SCALE=0.2` for a fifth of the trials;
//! `FAMILIES=goto,obstacles,intercept,shoot,keeper,goal_line` for some of them; `SEED_OFFSET=100000` for seeds
//! of one's own, to tune on; `BRAIN_CONFIG=FILE.toml` for a brain configured as `--config` does).
//! Shoot trial k has seed `SEED_OFFSET + 30000 + k`.

use std::collections::BTreeMap;

use host::simulation::trials::{self, Place};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn pct(k: usize, n: usize) -> String {
    format!("{k}/{n} = {:.1} %", 100.0 * k as f64 / n.max(1) as f64)
}

/// One line per place: how many of its trials pass `ok`.
fn by_place<T>(runs: &[T], place: impl Fn(&T) -> Place, ok: impl Fn(&T) -> bool) {
    let mut table: BTreeMap<Place, (usize, usize)> = BTreeMap::new();
    for r in runs {
        let e = table.entry(place(r)).or_default();
        e.0 += usize::from(ok(r));
        e.1 += 1;
    }
    for (p, (k, n)) in table {
        println!("    {:<12} {}", p.name(), pct(k, n));
    }
}

fn main() {
    let env = trials::BenchEnv::from_env().unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let (n, brain) = (|k: u64| env.count(k), env.brain);
    let families = std::env::var("FAMILIES")
        .unwrap_or_else(|_| "goto,obstacles,intercept,shoot,keeper,goal_line".into());
    let wanted = |f: &str| families.split(',').any(|w| w.trim() == f);
    // Tuning runs use other seeds (`SEED_OFFSET=100000`, say), so that what is reported here
    // is not what was tuned on.
    let o = env.seed_offset;

    if wanted("goto") {
        let go: Vec<_> = (0..n(500)).map(|s| trials::goto(o + s, 0, brain)).collect();
        let arrived = go.iter().filter(|o| o.arrived_s.is_some()).count();
        println!(
            "goto: settled within 2 cm and 10 deg of the requested pose in {} (target 99 %)",
            pct(arrived, go.len())
        );
        by_place(&go, |o| o.place, |o| o.arrived_s.is_some());
        if std::env::var("SHOW_FAILS").is_ok() {
            for (s, o) in go.iter().enumerate().filter(|(_, o)| o.arrived_s.is_none()) {
                println!(
                    "    seed {s}: {:?} off by {:.3} m, {:.1} deg",
                    o.place,
                    o.final_error_m,
                    o.final_error_rad.to_degrees()
                );
            }
        }
    }

    if wanted("obstacles") {
        let ob: Vec<_> =
            (0..n(500)).map(|s| trials::goto(o + 10_000 + s, 1 + (s % 3) as usize, brain)).collect();
        let clean = ob.iter().filter(|o| !o.contact).count();
        let ob_arrived = ob.iter().filter(|o| o.arrived_s.is_some()).count();
        let three = ob.iter().filter(|o| o.obstacles == 3).count();
        println!(
            "goto past 1-3 static robots ({three} with three): no contact in {} (target 100 %); settled at the pose in {} (target 95 %)",
            pct(clean, ob.len()),
            pct(ob_arrived, ob.len())
        );
        by_place(&ob, |o| o.place, |o| o.arrived_s.is_some() && !o.contact);
        if std::env::var("SHOW_FAILS").is_ok() {
            for (s, o) in ob.iter().enumerate().filter(|(_, o)| o.arrived_s.is_none() || o.contact) {
                println!(
                    "    seed {}: {:?} {} obstacles, off by {:.3} m, {:.1} deg{}",
                    10_000 + s,
                    o.place,
                    o.obstacles,
                    o.final_error_m,
                    o.final_error_rad.to_degrees(),
                    if o.contact { ", contact" } else { "" }
                );
            }
        }
    }

    if wanted("intercept") {
        let runs: Vec<_> = (0..n(500) * 6)
            .map(|s| trials::intercept(o + 20_000 + s, brain))
            .filter(|r| r.feasible)
            .take(n(500) as usize)
            .collect();
        let touched = runs.iter().filter(|r| r.touched_s.is_some()).count();
        let signed: Vec<f64> =
            runs.iter().filter_map(|r| Some((f64::from(r.t_hat_s?) - r.touched_s?) / r.touched_s?)).collect();
        let gaps: Vec<f64> = signed.iter().map(|g| g.abs()).collect();
        println!(
            "intercept (feasible balls, 0.5-2 m/s): touched in {} (target 95 %); from the intercept_planned event, median |T-hat - t| / t = {:.1} % (target 10 %), signed {:+.1} %",
            pct(touched, runs.len()),
            100.0 * median(gaps),
            100.0 * median(signed)
        );
        by_place(&runs, |r| r.place, |r| r.touched_s.is_some());
    }

    if wanted("keeper") {
        use host::simulation::trials::Keeper;
        let hx = brain.field.half_length();
        for (name, from, speed, base) in [
            ("from the far half at 1-3 m/s", (0.0, hx - 0.1), (1.0, 3.0), 40_000),
            ("from our own half at 2-4 m/s", (-hx + 0.5, 0.0), (2.0, 4.0), 50_000),
        ] {
            let saved =
                |who| (0..n(300)).filter(|&k| trials::keeper(o + base + k, brain, who, from, speed)).count();
            let (g, i) = (saved(Keeper::Goalkeeper), saved(Keeper::Interceptor));
            println!(
                "keeper, shots on target {name}: the goalkeeper saves {} (target 95 % from the far half); a robot that only intercepts saves {}",
                pct(g, n(300) as usize),
                pct(i, n(300) as usize)
            );
        }
    }

    if wanted("goal_line") {
        use host::simulation::trials::Keeper;
        let saved = |who| (0..n(300)).filter(|&k| trials::goal_line(o + 60_000 + k, brain, who)).count();
        let (g, i) = (saved(Keeper::Goalkeeper), saved(Keeper::Interceptor));
        println!(
            "goal line, balls rolling along our goal line into the mouth at 0.3-1.5 m/s: the goalkeeper keeps out {} (target 95 %); a robot that only intercepts {}",
            pct(g, n(300) as usize),
            pct(i, n(300) as usize)
        );
    }

    if wanted("shoot") {
        let shots: Vec<_> = (0..n(300)).map(|k| trials::shoot(o + 30_000 + k, brain)).collect();
        let goals = shots.iter().filter(|s| s.goal_s.is_some()).count();
        let own = shots.iter().filter(|s| s.own_goal).count();
        println!(
            "shoot (stationary ball anywhere in the attacking half, open goal): first goal ours in {} (target 95 %); own goals in {} (target 0)",
            pct(goals, shots.len()),
            pct(own, shots.len())
        );
        by_place(&shots, |s| s.place, |s| s.goal_s.is_some());
        let hard: Vec<_> = shots.iter().filter(|s| s.at_side_wall_or_corner()).collect();
        println!(
            "    within {:.0} cm of a side wall or in a corner: {} (target 70 %)",
            trials::AT_SIDE_WALL_M * 100.0,
            pct(hard.iter().filter(|s| s.goal_s.is_some()).count(), hard.len())
        );
        if std::env::var("SHOW_FAILS").is_ok() {
            for (k, s) in shots.iter().enumerate().filter(|(_, s)| s.goal_s.is_none()) {
                println!(
                    "    seed {}: {:?}{}",
                    o + 30_000 + k as u64,
                    s.place,
                    if s.own_goal { ", own goal" } else { "" }
                );
            }
        }
    }
}
