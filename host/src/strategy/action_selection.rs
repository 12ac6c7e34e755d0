//! Decision-theoretic action selection (section 3.3.2). With n attackers there are n² actions:
//! each attacker shoots, or passes to another who then shoots. Each action's value is
//!
//! ```text
//! Value = Pr_pass · Pr_shoot / time
//! ```
//!
//! (Pr_pass = 1 for a shot), and the largest value picks both the active agent and what it does,
//! every tick (Table 1).
//!
//! The paper leaves the probabilities' model open; ours ([`SelectionConfig`]):
//! - *getting there first*: an action succeeds only if our robot reaches the ball before any
//!   opponent: σ((t_opp − t_us) / τ), where t_us is the motion controller's T̂ to the place
//!   behind the ball, t_opp the nearest opponent's distance to the ball over an assumed speed,
//!   σ the logistic function and τ [`SelectionConfig::margin_s`];
//! - *the shot*: the fraction of their goal mouth that the shooter sees free of opponents (at
//!   least [`SelectionConfig::min_open_fraction`]), times exp(−distance / shot range);
//! - *the pass*: for every opponent, σ((t_opp − t_ball) / τ) at the point of the pass line
//!   nearest it (t_ball: the ball's time to get there at the pass speed; t_opp: the opponent's,
//!   at the assumed speed), times exp(−length / pass range);
//! - *time*: T̂ to the ball, plus the ball's travel to the receiver at the pass speed, plus the
//!   receiver's time to turn the pass into a shot, plus the shot's travel to the goal.

use super::{Scene, angles};
use crate::{
    control::motion::{self, Facing, Pose},
    geom::Vec2,
};

/// Most attackers the selection weighs (n² actions).
pub const MAX_ATTACKERS: usize = 5;

/// Configuration of the selection's probability and time model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SelectionConfig {
    /// Speed at which opponents are assumed to reach a point, m/s.
    pub opponent_speed_m_s: f32,
    /// τ: the time margin over which a race for a point goes from even to won, s.
    pub margin_s: f32,
    /// A shot's chance falls by e over this distance to the goal, m.
    pub shot_range_m: f32,
    /// A pass's chance falls by e over this length, m.
    pub pass_range_m: f32,
    /// The ball's mean speed on a pass or a shot, m/s.
    pub ball_speed_m_s: f32,
    /// The receiver's time to turn a pass into a shot, s.
    pub receive_s: f32,
    /// Passes go only to teammates at most this far behind the ball (towards our goal), m …
    pub pass_back_m: f32,
    /// … and with x (brain frame) at least this fraction of the half length (never into our
    /// defending area).
    pub pass_min_x: f32,
    /// The action chosen on the last tick has its value multiplied by this, so that the choice
    /// does not flicker between near-equal actions. A value divides by the whole action's time
    /// (the shot's travel to the goal too), so it is stickier than the same factor on T̂ alone:
    /// at 2 it kept an active agent up to three times slower to the ball than another (with 1 s
    /// of the ball's travel, 0.5 s against 1.5 s). 1.3 keeps about what
    /// [`SelectionConfig::nearest_keep_bonus`]'s 2 keeps on T̂ (with the bracing goalie, on four
    /// tuning sets against `no-decision`: −0.05 goals a match at 1.3, −0.20 at 2; against
    /// `cmu97`: +0.52 at 1.3, +0.35 at 2).
    pub keep_bonus: f32,
    /// Without the decision (`no-decision`, `cmu97`): the attacker nearest the ball (by T̂)
    /// stays the active one until another's T̂ is this many times shorter.
    pub nearest_keep_bonus: f32,
    /// The least time an action can take, s (keeps the value finite at the ball).
    pub min_time_s: f32,
    /// The least open fraction of their goal a shot is given: a goal the opponents shadow
    /// wholly now still leaves a chance (they move; the ball deflects). Without it every action
    /// is worth zero behind a wall of opponents, and the choice of the active agent among equal
    /// zeros is arbitrary: a far robot could be sent while the nearest stood by.
    pub min_open_fraction: f32,
}

impl Default for SelectionConfig {
    fn default() -> Self {
        Self {
            opponent_speed_m_s: 1.0,
            margin_s: 1.0,
            shot_range_m: 2.0,
            pass_range_m: 1.5,
            ball_speed_m_s: 2.5,
            receive_s: 0.4,
            pass_back_m: 0.2,
            pass_min_x: -0.3,
            keep_bonus: 1.3,
            nearest_keep_bonus: 2.0,
            min_time_s: 0.1,
            min_open_fraction: 0.05,
        }
    }
}

/// One of the n² actions (as JSON: `{"kind": "shoot", "by": 1}`, `{"kind": "pass", "from":
/// 1, "to": 2}`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Choice {
    /// Attacker `by` shoots at the goal.
    Shoot {
        /// Our robot.
        by: u8,
    },
    /// Attacker `from` passes to `to`, who then shoots.
    Pass {
        /// The passer.
        from: u8,
        /// The receiver.
        to: u8,
    },
}

impl Choice {
    /// The active agent: the one who goes to the ball.
    pub fn active(&self) -> u8 {
        match *self {
            Self::Shoot { by } => by,
            Self::Pass { from, .. } => from,
        }
    }
}

/// An action with its estimated chances and time (a row of Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The action.
    pub choice: Choice,
    /// Pr_pass (1 for a shot).
    pub pr_pass: f32,
    /// Pr_shoot.
    pub pr_shoot: f32,
    /// Time to complete it, s.
    pub time_s: f32,
}

impl Candidate {
    /// Value = Pr_pass · Pr_shoot / time.
    pub fn value(&self) -> f32 {
        self.pr_pass * self.pr_shoot / self.time_s
    }
}

/// The largest-valued candidate; the one chosen last tick (`previous`) counts `keep_bonus`
/// times its value, and every other action of the same active agent the square root of it (so
/// that the active agent is not handed from robot to robot while it closes on the ball).
pub fn select(candidates: &[Candidate], previous: Option<Choice>, keep_bonus: f32) -> Option<Candidate> {
    let score = |c: &Candidate| {
        let bonus = match previous {
            Some(p) if p == c.choice => keep_bonus,
            Some(p) if p.active() == c.choice.active() => keep_bonus.sqrt(),
            _ => 1.0,
        };
        c.value() * bonus
    };
    candidates.iter().copied().filter(|c| c.value().is_finite()).max_by(|a, b| score(a).total_cmp(&score(b)))
}

fn logistic(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

/// The opponents' earliest time to `p` at the assumed speed, s (infinite with no opponents).
pub fn opponents_time(cfg: &SelectionConfig, scene: &Scene, p: Vec2) -> f32 {
    let reach = scene.robot.half_size_m + scene.ball_radius_m;
    scene
        .theirs
        .iter()
        .map(|o| ((*o - p).length() - reach).max(0.0) / cfg.opponent_speed_m_s)
        .fold(f32::INFINITY, f32::min)
}

/// The chance that our robot, `t_us` s from the ball, gets to it before any opponent.
pub fn pr_first(cfg: &SelectionConfig, scene: &Scene, t_us: f32) -> f32 {
    logistic((opponents_time(cfg, scene, scene.ball) - t_us) / cfg.margin_s)
}

/// The chance that a shot from `p` goes in: the open fraction of their goal seen from `p`,
/// times exp(−distance / shot range).
pub fn pr_shot_from(cfg: &SelectionConfig, scene: &Scene, p: Vec2) -> f32 {
    let hx = scene.field.half_length();
    let hg = scene.field.half_goal();
    let goal = Vec2::new(hx, 0.0);
    let d = (goal - p).length();
    if p.x >= hx {
        return 0.0;
    }
    let (view, range) = angles::mouth(p, Vec2::new(hx, -hg), Vec2::new(hx, hg));
    let shadows = angles::shadows(
        &view,
        scene.theirs.iter().copied(),
        scene.robot.half_size_m + scene.ball_radius_m,
        d,
    );
    let open = (angles::free(range, &shadows).1 / range.width().max(1e-6)).max(cfg.min_open_fraction);
    open * (-d / cfg.shot_range_m).exp()
}

/// The chance that a pass from `from` to `to` gets there: no opponent beats the ball to any point
/// of its line, and it falls off with length.
pub fn pr_pass(cfg: &SelectionConfig, scene: &Scene, from: Vec2, to: Vec2) -> f32 {
    let line = to - from;
    let len = line.length();
    let reach = scene.robot.half_size_m + scene.ball_radius_m;
    let mut p = (-len / cfg.pass_range_m).exp();
    for o in scene.theirs {
        let s = if len > 1e-6 { ((*o - from).dot(line) / (len * len)).clamp(0.0, 1.0) } else { 0.0 };
        let q = from + line * s;
        let t_ball = s * len / cfg.ball_speed_m_s;
        let t_opp = ((*o - q).length() - reach).max(0.0) / cfg.opponent_speed_m_s;
        p *= logistic((t_opp - t_ball) / cfg.margin_s);
    }
    p
}

/// Where a shot from `from` aims: the middle of the widest part of their goal mouth free of
/// opponents (the goal's centre when none is free), m.
pub fn shot_target(scene: &Scene, from: Vec2) -> Vec2 {
    let hx = scene.field.half_length();
    let hg = scene.field.half_goal();
    let goal = Vec2::new(hx, 0.0);
    if from.x >= hx {
        return goal;
    }
    let d = (goal - from).length();
    let (view, posts) = angles::mouth(from, Vec2::new(hx, -hg), Vec2::new(hx, hg));
    // The ball must pass a post by its radius.
    let inset = (scene.ball_radius_m / d.max(0.1)).min(0.5 * posts.width());
    let range = angles::Span { lo: posts.lo + inset, hi: posts.hi - inset };
    let shadows = angles::shadows(
        &view,
        scene.theirs.iter().copied(),
        scene.robot.half_size_m + scene.ball_radius_m,
        d,
    );
    let Some(open) = angles::free(range, &shadows).0 else { return goal };
    let dir = view.direction(open.middle());
    if dir.x <= 1e-3 {
        return goal;
    }
    let t = (hx - from.x) / dir.x;
    Vec2::new(hx, (from.y + dir.y * t).clamp(-hg, hg))
}

/// An attacker the selection weighs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attacker {
    /// Our robot.
    pub id: u8,
    /// Where it is.
    pub pose: Pose,
}

/// T̂ for `pose` to kick the ball at `target`, s: the reach estimate (no stop) to the ball's
/// contact point, with the kicker face leading, plus the pose estimate's cost per radian of α
/// for going round the ball, α being the angle between the robot's line to the ball and the
/// aim (0 for a robot already behind the ball on the aim's line).
pub fn time_to_kick(scene: &Scene, pose: Pose, target: Vec2) -> f32 {
    let aim = (target - scene.ball).normalize_or(Vec2::X);
    let contact = scene.ball - aim * (scene.robot.half_size_m + scene.ball_radius_m);
    let to_ball = scene.ball - pose.position;
    let alpha = if to_ball.length() > 1e-6 { to_ball.angle_to(aim).abs() } else { 0.0 };
    let reach = motion::time_to(scene.motion, pose, contact, None, Facing::Forward);
    (reach + scene.motion.time_estimate.coefficients[2] * alpha).max(0.0)
}

/// Every action of `attackers` with its chances and time (n², fewer when a pass goes too far
/// back).
pub fn candidates(
    cfg: &SelectionConfig,
    scene: &Scene,
    attackers: &[Attacker],
) -> heapless::Vec<Candidate, { MAX_ATTACKERS * MAX_ATTACKERS }> {
    let goal = Vec2::new(scene.field.half_length(), 0.0);
    let to_goal = |p: Vec2| (goal - p).length() / cfg.ball_speed_m_s;
    let mut out = heapless::Vec::new();
    for a in attackers.iter().take(MAX_ATTACKERS) {
        let t_shoot = time_to_kick(scene, a.pose, goal);
        let first = pr_first(cfg, scene, t_shoot);
        let _ = out.push(Candidate {
            choice: Choice::Shoot { by: a.id },
            pr_pass: 1.0,
            pr_shoot: first * pr_shot_from(cfg, scene, scene.ball),
            time_s: (t_shoot + to_goal(scene.ball)).max(cfg.min_time_s),
        });
        for b in attackers.iter().take(MAX_ATTACKERS).filter(|b| b.id != a.id) {
            let to = b.pose.position;
            if to.x < scene.ball.x - cfg.pass_back_m || to.x < cfg.pass_min_x * scene.field.half_length() {
                continue;
            }
            let t_pass = time_to_kick(scene, a.pose, to);
            let _ = out.push(Candidate {
                choice: Choice::Pass { from: a.id, to: b.id },
                pr_pass: pr_first(cfg, scene, t_pass) * pr_pass(cfg, scene, scene.ball, to),
                pr_shoot: pr_shot_from(cfg, scene, to),
                time_s: (t_pass
                    + (to - scene.ball).length() / cfg.ball_speed_m_s
                    + cfg.receive_s
                    + to_goal(to))
                .max(cfg.min_time_s),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::tests::scene_full;

    #[test]
    fn table_1_values_and_choice() {
        // Table 1: attackers 1 and 2.
        let rows = [
            Candidate { choice: Choice::Shoot { by: 1 }, pr_pass: 1.0, pr_shoot: 0.60, time_s: 2.0 },
            Candidate { choice: Choice::Pass { from: 1, to: 2 }, pr_pass: 0.60, pr_shoot: 0.90, time_s: 1.0 },
            Candidate { choice: Choice::Shoot { by: 2 }, pr_pass: 1.0, pr_shoot: 0.80, time_s: 1.5 },
            Candidate { choice: Choice::Pass { from: 2, to: 1 }, pr_pass: 0.50, pr_shoot: 0.40, time_s: 0.8 },
        ];
        let values: Vec<f32> = rows.iter().map(|c| (c.value() * 100.0).round() / 100.0).collect();
        assert_eq!(values, [0.30, 0.54, 0.53, 0.25]);
        let best = select(&rows, None, 1.0).expect("a choice");
        assert_eq!(best.choice, Choice::Pass { from: 1, to: 2 });
        assert_eq!(best.choice.active(), 1);
        // Last tick's choice is kept against a slightly better one, not against a much better one.
        assert_eq!(
            select(&rows, Some(Choice::Shoot { by: 2 }), 1.05).map(|c| c.choice),
            Some(rows[2].choice)
        );
        assert_eq!(
            select(&rows, Some(Choice::Shoot { by: 1 }), 1.25).map(|c| c.choice),
            Some(rows[1].choice)
        );
    }

    #[test]
    fn the_active_agent_goes_to_a_robot_three_times_quicker_to_the_ball() {
        // Attacker 1 was active but is now 1.5 s from the ball, attacker 2 0.5 s; each shot then
        // travels 1 s to the goal. The values differ by 5 : 3 only, and a keep bonus of 2 kept
        // the slow one; the default hands the ball to the quick one.
        let cfg = SelectionConfig::default();
        let rows = [
            Candidate { choice: Choice::Shoot { by: 1 }, pr_pass: 1.0, pr_shoot: 0.5, time_s: 1.5 + 1.0 },
            Candidate { choice: Choice::Shoot { by: 2 }, pr_pass: 1.0, pr_shoot: 0.5, time_s: 0.5 + 1.0 },
        ];
        let previous = Some(Choice::Shoot { by: 1 });
        assert_eq!(select(&rows, previous, cfg.keep_bonus).map(|c| c.choice), Some(rows[1].choice));
        assert_eq!(select(&rows, previous, 2.0).map(|c| c.choice), Some(rows[0].choice));
        // A robot only a little quicker does not take over.
        let close = Candidate { time_s: 1.3 + 1.0, ..rows[1] };
        assert_eq!(
            select(&[rows[0], close], previous, cfg.keep_bonus).map(|c| c.choice),
            Some(rows[0].choice)
        );
    }

    #[test]
    fn opponents_in_the_way_lower_the_shot_and_the_pass() {
        let cfg = SelectionConfig::default();
        let ball = Vec2::new(0.5, 0.0);
        scene_full(ball, Vec2::ZERO, &[], |s| {
            let open = pr_shot_from(&cfg, s, ball);
            let pass = pr_pass(&cfg, s, ball, Vec2::new(0.8, 0.5));
            scene_full(ball, Vec2::ZERO, &[Vec2::new(1.0, 0.0), Vec2::new(0.65, 0.25)], |t| {
                assert!(pr_shot_from(&cfg, t, ball) < 0.8 * open, "{open}");
                assert!(pr_pass(&cfg, t, ball, Vec2::new(0.8, 0.5)) < 0.5 * pass, "{pass}");
            });
            // Further from the goal, a worse shot.
            assert!(pr_shot_from(&cfg, s, Vec2::new(-0.5, 0.0)) < open);
        });
    }

    #[test]
    fn behind_a_wall_of_opponents_the_nearest_attacker_still_goes() {
        let cfg = SelectionConfig::default();
        let ball = Vec2::new(0.0, 0.0);
        // One opponent just upfield of the ball shadows the whole goal from it.
        scene_full(ball, Vec2::ZERO, &[Vec2::new(0.2, 0.0)], |s| {
            let pose = |x: f32, y: f32| Pose { position: Vec2::new(x, y), heading: 0.0, reversing: false };
            // The far one last: among equal values the selection would take it.
            let attackers =
                [Attacker { id: 1, pose: pose(-0.3, 0.0) }, Attacker { id: 2, pose: pose(-1.0, 0.5) }];
            let all = candidates(&cfg, s, &attackers);
            assert!(all.iter().all(|c| c.value() > 0.0), "{all:?}");
            let best = select(&all, None, cfg.keep_bonus).expect("a choice");
            assert_eq!(best.choice.active(), 1, "{all:?}");
        });
    }
}
