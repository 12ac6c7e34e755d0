//! Tournaments: many seeded matches between two teams, played in parallel, summed into one
//! table (`cmunited tournament`). Match i plays with seed S + i; the colours alternate every
//! match and the ends every two, so neither team keeps an advantage of colour or side. A team is
//! one of our strategy's variants or one of the simulator's teams; at least one side must be a
//! variant (a brain of ours). Sharded runs (`--shard I/K` plays the matches with i mod K = I)
//! merge into the same table as one run.

use std::sync::{
    Mutex,
    atomic::{AtomicU64, Ordering},
};

use proto::msg::TeamColor;
use serde::{Deserialize, Serialize};
use sim::{Opponent, RefereeConfig, SimConfig};

use crate::{
    BrainConfig,
    geom::FieldGeometry,
    simulation::{Event, SimLoop, demo, umpire::Play},
    strategy::Variant,
};

/// Most matches one tournament plays.
pub const MAX_MATCHES: u64 = 1_000_000;
/// Longest half, s of sim time.
pub const MAX_HALF_S: f64 = 3600.0;

/// One side of a tournament.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Our brain, playing this variant.
    Variant(Variant),
    /// One of the simulator's teams.
    Sim(Opponent),
}

impl Side {
    /// The side called `name`: a variant (`full`, `no-spar`, `no-decision`, `cmu97`) or a
    /// simulator team (`chaser`, `wall`, `idle`).
    ///
    /// # Errors
    /// An unknown name, with the names known.
    pub fn parse(name: &str) -> Result<Self, String> {
        if let Some(v) = Variant::from_name(name).filter(|v| *v != Variant::None) {
            return Ok(Self::Variant(v));
        }
        Opponent::from_name(name).map(Self::Sim).ok_or_else(|| {
            format!("unknown team `{name}`: expected full, no-spar, no-decision, cmu97, chaser, wall or idle")
        })
    }
}

/// What a tournament plays.
#[derive(Debug, Clone, PartialEq)]
pub struct TournamentConfig {
    /// Our side's name and team.
    pub us: (String, Side),
    /// Theirs.
    pub them: (String, Side),
    /// Matches in the whole tournament (all shards).
    pub matches: u64,
    /// Seed of match 0.
    pub seed: u64,
    /// Length of a half, s (two halves, ends changed at half time).
    pub half_s: f64,
    /// Robots a side.
    pub robots: u8,
    /// The field preset's name and the field.
    pub preset: (String, FieldGeometry),
    /// Threads.
    pub jobs: usize,
    /// Only matches with i mod K = I: (I, K).
    pub shard: (u64, u64),
    /// The brain of our side when it is a variant (the variant replaces its
    /// `strategy.variant`).
    pub brain: BrainConfig,
    /// The other side's brain when it is a variant (the defaults unless `--them-config`).
    pub their_brain: BrainConfig,
}

impl TournamentConfig {
    /// Checks the numbers.
    ///
    /// # Errors
    /// The first bad value, by option name.
    pub fn check(&self) -> Result<(), String> {
        if matches!((self.us.1, self.them.1), (Side::Sim(_), Side::Sim(_))) {
            return Err(format!(
                "--us {} --them {}: at least one side must be a variant of ours (full, no-spar, no-decision, cmu97)",
                self.us.0, self.them.0
            ));
        }
        if !(1..=MAX_MATCHES).contains(&self.matches) {
            return Err(format!("--matches {}: expected 1 to {MAX_MATCHES}", self.matches));
        }
        if !(self.half_s.is_finite() && self.half_s > 0.0 && self.half_s <= MAX_HALF_S) {
            return Err(format!("--half-s {}: expected more than 0 and at most {MAX_HALF_S} s", self.half_s));
        }
        if !(1..=5).contains(&self.robots) {
            return Err(format!("--robots {}: expected 1 to 5", self.robots));
        }
        let (i, k) = self.shard;
        if k == 0 || i >= k {
            return Err(format!("--shard {i}/{k}: expected I/K with 0 <= I < K"));
        }
        if self.jobs == 0 {
            return Err("--jobs 0: expected at least 1".into());
        }
        Ok(())
    }
}

/// One match's result, from our side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MatchOut {
    /// Its seed.
    pub seed: u64,
    /// Our goals.
    #[serde(rename = "for")]
    pub goals_for: u32,
    /// Theirs.
    pub against: u32,
    /// Goals against us last touched by one of our robots.
    pub own_goals: u32,
    /// Our shots, passes and the saves of our robots.
    pub shots: u32,
    /// Our passes.
    pub passes: u32,
    /// Our saves.
    pub saves: u32,
}

/// A tournament's table (`--json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TournamentOut {
    /// Our side.
    pub us: String,
    /// Theirs.
    pub them: String,
    /// Matches played.
    pub matches: u64,
    /// Matches in the whole tournament (all shards).
    pub planned: u64,
    /// Seed of match 0.
    pub seed: u64,
    /// Length of a half, s.
    pub half_s: f64,
    /// Robots a side.
    pub robots: u8,
    /// The field preset.
    pub preset: String,
    /// Wins, draws, losses.
    pub wins: u64,
    /// Draws.
    pub draws: u64,
    /// Losses.
    pub losses: u64,
    /// Goals for us.
    pub goals_for: u64,
    /// Goals against us.
    pub goals_against: u64,
    /// Mean goal difference per match.
    pub goal_diff_mean: f64,
    /// Its 95 % confidence interval (normal approximation).
    pub goal_diff_ci95: [f64; 2],
    /// Goals against us last touched by us.
    pub own_goals: u64,
    /// Our shots.
    pub shots: u64,
    /// Our passes.
    pub passes: u64,
    /// Our saves.
    pub saves: u64,
    /// Each match, by seed.
    pub per_match: Vec<MatchOut>,
}

impl TournamentOut {
    /// The table of `per_match` (sorted by seed here).
    fn of(cfg: &TournamentConfig, mut per_match: Vec<MatchOut>) -> Self {
        per_match.sort_by_key(|m| m.seed);
        Self::from_matches(
            (
                cfg.us.0.clone(),
                cfg.them.0.clone(),
                cfg.matches,
                cfg.seed,
                cfg.half_s,
                cfg.robots,
                cfg.preset.0.clone(),
            ),
            per_match,
        )
    }

    #[allow(clippy::type_complexity)]
    fn from_matches(head: (String, String, u64, u64, f64, u8, String), per_match: Vec<MatchOut>) -> Self {
        let n = per_match.len() as u64;
        let count = |f: &dyn Fn(&MatchOut) -> bool| per_match.iter().filter(|m| f(m)).count() as u64;
        let sum = |f: &dyn Fn(&MatchOut) -> u32| per_match.iter().map(|m| u64::from(f(m))).sum::<u64>();
        let diffs: Vec<f64> =
            per_match.iter().map(|m| f64::from(m.goals_for) - f64::from(m.against)).collect();
        let mean = if n > 0 { diffs.iter().sum::<f64>() / n as f64 } else { 0.0 };
        let half = if n > 1 {
            let var = diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            1.96 * (var / n as f64).sqrt()
        } else {
            0.0
        };
        let (us, them, planned, seed, half_s, robots, preset) = head;
        Self {
            us,
            them,
            matches: n,
            planned,
            seed,
            half_s,
            robots,
            preset,
            wins: count(&|m| m.goals_for > m.against),
            draws: count(&|m| m.goals_for == m.against),
            losses: count(&|m| m.goals_for < m.against),
            goals_for: sum(&|m| m.goals_for),
            goals_against: sum(&|m| m.against),
            goal_diff_mean: mean,
            goal_diff_ci95: [mean - half, mean + half],
            own_goals: sum(&|m| m.own_goals),
            shots: sum(&|m| m.shots),
            passes: sum(&|m| m.passes),
            saves: sum(&|m| m.saves),
            per_match,
        }
    }

    /// Shard outputs of one tournament merged into its table.
    ///
    /// # Errors
    /// No parts; parts of different tournaments (teams, matches, seed, half, robots, preset);
    /// a match in two parts.
    pub fn merge(parts: &[Self]) -> Result<Self, String> {
        let first = parts.first().ok_or("merge: no shard outputs given")?;
        let head = |p: &Self| {
            (p.us.clone(), p.them.clone(), p.planned, p.seed, p.half_s.to_bits(), p.robots, p.preset.clone())
        };
        for (i, p) in parts.iter().enumerate() {
            if head(p) != head(first) {
                return Err(format!(
                    "merge: part {} is from another tournament ({} v {}, {} matches, seed {}, half {} s, {} robots, {}) than part 1 ({} v {}, {} matches, seed {}, half {} s, {} robots, {})",
                    i + 1,
                    p.us,
                    p.them,
                    p.planned,
                    p.seed,
                    p.half_s,
                    p.robots,
                    p.preset,
                    first.us,
                    first.them,
                    first.planned,
                    first.seed,
                    first.half_s,
                    first.robots,
                    first.preset
                ));
            }
        }
        let mut all: Vec<MatchOut> = parts.iter().flat_map(|p| p.per_match.iter().copied()).collect();
        all.sort_by_key(|m| m.seed);
        if let Some(w) = all.windows(2).find(|w| w[0].seed == w[1].seed) {
            return Err(format!("merge: the match with seed {} is in two parts", w[0].seed));
        }
        Ok(Self::from_matches(
            (
                first.us.clone(),
                first.them.clone(),
                first.planned,
                first.seed,
                first.half_s,
                first.robots,
                first.preset.clone(),
            ),
            all,
        ))
    }

    /// The table as text.
    pub fn table(&self) -> String {
        let [lo, hi] = self.goal_diff_ci95;
        format!(
            "{us} v {them}: {n} matches of 2 x {h:.0} s, {r} v {r} on {p} (seeds {s}..)\n\
             \x20 wins {w}  draws {d}  losses {l}\n\
             \x20 goals for {gf}  against {ga}  own goals {og}\n\
             \x20 mean goal difference {m:+.2} (95 % CI {lo:+.2} .. {hi:+.2})\n\
             \x20 shots {sh}  passes {pa}  saves {sv}",
            us = self.us,
            them = self.them,
            n = self.matches,
            h = self.half_s,
            r = self.robots,
            p = self.preset,
            s = self.seed,
            w = self.wins,
            d = self.draws,
            l = self.losses,
            gf = self.goals_for,
            ga = self.goals_against,
            og = self.own_goals,
            m = self.goal_diff_mean,
            sh = self.shots,
            pa = self.passes,
            sv = self.saves,
        )
    }
}

/// Draws the goal difference of each match (by seed) with the mean and its 95 % interval, as
/// an SVG file at `path`.
///
/// # Errors
/// The file cannot be written.
pub fn plot(out: &TournamentOut, path: &std::path::Path) -> Result<(), String> {
    use plotters::prelude::*;
    let err = |e: &dyn std::fmt::Display| format!("--plot {}: {e}", path.display());
    let diffs: Vec<(f64, f64)> = out
        .per_match
        .iter()
        .enumerate()
        .map(|(i, m)| (i as f64, f64::from(m.goals_for) - f64::from(m.against)))
        .collect();
    let n = diffs.len().max(1) as f64;
    let top = diffs.iter().map(|d| d.1.abs()).fold(1.0, f64::max) + 1.0;
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{} v {}: goal difference per match", out.us, out.them), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(-0.5..n - 0.5, -top..top)
        .map_err(|e| err(&e))?;
    chart.configure_mesh().x_desc("match").y_desc("goals for - against").draw().map_err(|e| err(&e))?;
    chart
        .draw_series(diffs.iter().map(|&(x, y)| Circle::new((x, y), 3, BLUE.filled())))
        .map_err(|e| err(&e))?;
    let [lo, hi] = out.goal_diff_ci95;
    for (y, style) in
        [(out.goal_diff_mean, RED.stroke_width(2)), (lo, RED.stroke_width(1)), (hi, RED.stroke_width(1))]
    {
        chart.draw_series(LineSeries::new([(-0.5, y), (n - 0.5, y)], style)).map_err(|e| err(&e))?;
    }
    chart
        .draw_series(LineSeries::new([(-0.5, 0.0), (n - 0.5, 0.0)], BLACK.stroke_width(1)))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

fn brain_for(base: BrainConfig, variant: Variant) -> BrainConfig {
    let mut c = base;
    c.strategy.variant = variant;
    c
}

/// Plays match `i` of the tournament.
pub fn play_match(cfg: &TournamentConfig, i: u64) -> MatchOut {
    let seed = cfg.seed.wrapping_add(i);
    let us_colour = if i.is_multiple_of(2) { TeamColor::Yellow } else { TeamColor::Blue };
    let rules = RefereeConfig {
        half_duration_s: cfg.half_s,
        yellow_starts_positive_x: (i / 2).is_multiple_of(2),
        ..demo::match_rules()
    };
    let sim_config = SimConfig { seed, field: cfg.preset.1, ..SimConfig::default() };
    // The loop's own brain is ours when we are a variant, else theirs.
    let theirs = cfg.their_brain;
    let (primary, other, primary_is_us) = match (cfg.us.1, cfg.them.1) {
        (Side::Variant(v), other) => (v, other, true),
        (other, Side::Variant(v)) => (v, other, false),
        // Refused by `check`.
        (Side::Sim(_), Side::Sim(_)) => (Variant::Full, cfg.them.1, true),
    };
    let primary_colour = if primary_is_us { us_colour } else { us_colour.opponent() };
    let (base, other_base) = if primary_is_us { (cfg.brain, theirs) } else { (theirs, cfg.brain) };
    let config = BrainConfig { team: primary_colour, ..brain_for(base, primary) };
    let mut lp = SimLoop::new(sim_config, &demo::match_setup(cfg.robots), config);
    lp = match other {
        Side::Variant(v) => lp.with_rival_brain(brain_for(other_base, v)),
        Side::Sim(o) => lp.with_opponent(o),
    };
    lp = lp.with_referee(rules);
    while !lp.finished() {
        lp.step();
    }
    let score = lp.score();
    let mut out = MatchOut {
        seed,
        goals_for: score[us_colour as usize],
        against: score[us_colour.opponent() as usize],
        own_goals: 0,
        shots: 0,
        passes: 0,
        saves: 0,
    };
    let mut goal = 0;
    for e in &lp.events {
        match *e {
            Event::Game(sim::GameEvent::Goal { team, .. }) => {
                let touch = lp.goal_touches.get(goal).copied().flatten();
                goal += 1;
                if team != us_colour && touch.is_some_and(|(t, _)| t == us_colour) {
                    out.own_goals += 1;
                }
            }
            Event::Play(Play::Shot { team, .. }) if team == us_colour => out.shots += 1,
            Event::Play(Play::Pass { team, .. }) if team == us_colour => out.passes += 1,
            Event::Play(Play::Save { team, .. }) if team == us_colour => out.saves += 1,
            _ => {}
        }
    }
    out
}

/// Plays the tournament's matches (this shard's) on `cfg.jobs` threads; `done` is called after
/// each match.
///
/// # Errors
/// A bad configuration ([`TournamentConfig::check`]).
pub fn run(cfg: &TournamentConfig, done: &(dyn Fn() + Sync)) -> Result<TournamentOut, String> {
    cfg.check()?;
    let (shard, shards) = cfg.shard;
    let mine: Vec<u64> = (0..cfg.matches).filter(|i| i % shards == shard).collect();
    let next = AtomicU64::new(0);
    let results = Mutex::new(Vec::with_capacity(mine.len()));
    std::thread::scope(|s| {
        for _ in 0..cfg.jobs.min(mine.len().max(1)) {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed) as usize;
                    let Some(&i) = mine.get(k) else { break };
                    let m = play_match(cfg, i);
                    if let Ok(mut r) = results.lock() {
                        r.push(m);
                    }
                    done();
                }
            });
        }
    });
    let per_match = results.into_inner().unwrap_or_default();
    Ok(TournamentOut::of(cfg, per_match))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(us: &str, them: &str) -> TournamentConfig {
        TournamentConfig {
            us: (us.into(), Side::parse(us).expect("us")),
            them: (them.into(), Side::parse(them).expect("them")),
            matches: 4,
            seed: 7,
            half_s: 3.0,
            robots: 3,
            preset: ("robocup99".into(), FieldGeometry::ROBOCUP99),
            jobs: 2,
            shard: (0, 1),
            brain: BrainConfig::default(),
            their_brain: BrainConfig::default(),
        }
    }

    #[test]
    fn shards_merge_into_the_whole_run_and_bad_input_is_named() {
        let whole = run(&config("full", "chaser"), &|| {}).expect("run");
        assert_eq!(whole.matches, 4);
        assert_eq!(whole.per_match.iter().map(|m| m.seed).collect::<Vec<_>>(), [7, 8, 9, 10]);
        let parts: Vec<TournamentOut> = (0..2)
            .map(|i| {
                run(&TournamentConfig { shard: (i, 2), ..config("full", "chaser") }, &|| {}).expect("shard")
            })
            .collect();
        assert_eq!(parts[0].matches + parts[1].matches, 4);
        assert_eq!(TournamentOut::merge(&parts).expect("merge"), whole);
        // The same shard twice, or a shard of another tournament, is refused.
        let e = TournamentOut::merge(&[parts[0].clone(), parts[0].clone()]).expect_err("twice");
        assert!(e.contains("in two parts"), "{e}");
        let other = run(&TournamentConfig { shard: (1, 2), seed: 8, ..config("full", "chaser") }, &|| {})
            .expect("other");
        let e = TournamentOut::merge(&[parts[0].clone(), other]).expect_err("another tournament");
        assert!(e.contains("another tournament"), "{e}");
        // Bad input, named.
        assert!(Side::parse("chasr").expect_err("unknown").contains("chasr"));
        let e = run(&TournamentConfig { matches: 0, ..config("full", "chaser") }, &|| {}).expect_err("0");
        assert!(e.contains("--matches 0"), "{e}");
        let e =
            run(&TournamentConfig { shard: (2, 2), ..config("full", "chaser") }, &|| {}).expect_err("shard");
        assert!(e.contains("--shard 2/2"), "{e}");
        let e = run(&config("wall", "chaser"), &|| {}).expect_err("two sim teams");
        assert!(e.contains("at least one side"), "{e}");
        // Our variants play each other, either colour.
        let v = run(&TournamentConfig { matches: 2, ..config("cmu97", "full") }, &|| {}).expect("variants");
        assert_eq!(v.matches, 2);
    }
}
