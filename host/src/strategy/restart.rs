//! The game's states (issue 12, item 7). A restart is first *prepared* (the referee's kickoff,
//! penalty, free kick, goal kick or free ball: the team takes legal places and nobody kicks),
//! then *taken* (the SSL game controller's NORMAL_START or direct free kick, VSSReferee's
//! game on: the restart team may kick), and the ball is *in play* once it has moved
//! [`RestartConfig::in_play_m`] (the SSL rules' "ball in and out of play"); until then the
//! other team keeps its places. [`BallInPlay`] follows the phases; [`apply`] turns the team's
//! plans for them.
//! - Kickoff: everybody in our half, outside the centre circle; our kicker waits behind the
//!   ball and shoots once the kickoff is taken.
//! - Penalty: our keeper on its goal line at theirs; our kicker behind the ball at ours;
//!   everybody else [`RestartConfig::penalty_behind_m`] behind the ball.
//! - Free kick (and goal kick): at ours the kicker waits behind the ball; at theirs, as under
//!   stop.
//! - Stop (and a free ball, and their free kick): every robot keeps the stop distance from
//!   the ball. Halt is the brain's: every wheel stopped.

use proto::msg::GameCommand;

use super::{Plan, Scene, roles::Role};
use crate::{
    geom::{FieldGeometry, RobotModel, Vec2},
    skills::Task,
};

/// The restart being played.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Restart {
    /// Normal play.
    None,
    /// A kickoff: ours or theirs, prepared or taken (the ball not yet in play).
    Kickoff {
        /// Whether we kick off.
        ours: bool,
        /// Whether it has been taken (our kicker may kick).
        taken: bool,
    },
    /// A penalty kick: ours or theirs, prepared or taken.
    Penalty {
        /// Whether the penalty is ours.
        ours: bool,
        /// Whether it has been taken.
        taken: bool,
    },
    /// A free kick (or goal kick): ours or theirs, prepared, or ours taken (the ball not yet
    /// in play; theirs taken is played as [`Restart::Stop`]).
    FreeKick {
        /// Whether it is ours.
        ours: bool,
        /// Whether it has been taken (our team plays it as in normal play).
        taken: bool,
    },
    /// Play stopped (or their free kick being taken, or a free ball being prepared): keep
    /// away from the ball.
    Stop,
}

/// What the team plays this tick: the restart, and whether our robots may kick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Play {
    /// The restart the plans are turned for.
    pub restart: Restart,
    /// Whether a kick may be fired.
    pub kicks: bool,
}

impl Play {
    /// Normal play.
    pub const ON: Self = Self { restart: Restart::None, kicks: true };

    const fn held(restart: Restart) -> Self {
        Self { restart, kicks: false }
    }
}

/// Where a restart stands.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
enum Phase {
    /// The ball in play (or no restart since the brain began).
    #[default]
    InPlay,
    /// A restart prepared, not yet taken.
    Prepared(Restart),
    /// A restart taken; the ball, first seen `from` after, not yet moved far enough.
    Taken {
        /// The restart (its places kept meanwhile).
        restart: Restart,
        /// Ours: our kicker may kick.
        ours: bool,
        /// Where the ball stood when it was first seen after the restart was taken.
        from: Option<Vec2>,
    },
}

/// The phase of the restarts, from the referee's commands and the ball: one step a tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallInPlay {
    phase: Phase,
}

impl BallInPlay {
    /// This tick's play under `command`, `ours` saying whose restart it names (`None`: no
    /// team's), the ball where it is seen.
    ///
    /// `Running` for a team is a restart being taken (VSSReferee's game on and the game
    /// controller's NORMAL_START after a prepared restart, or a direct free kick after a stop);
    /// `Running` for no team (a forced start, or normal play) puts the ball in play at once.
    pub fn step(
        &mut self,
        cfg: &RestartConfig,
        command: GameCommand,
        ours: Option<bool>,
        ball: Option<Vec2>,
    ) -> Play {
        let mine = ours == Some(true);
        let prepared = match command {
            GameCommand::Halt => return Play::held(Restart::Stop),
            GameCommand::Stop | GameCommand::FreeBall => Restart::Stop,
            GameCommand::Kickoff => Restart::Kickoff { ours: mine, taken: false },
            GameCommand::PenaltyKick => Restart::Penalty { ours: mine, taken: false },
            GameCommand::FreeKick | GameCommand::GoalKick => Restart::FreeKick { ours: mine, taken: false },
            GameCommand::Running => return self.running(cfg, ours, ball),
        };
        self.phase = Phase::Prepared(prepared);
        Play::held(prepared)
    }

    fn running(&mut self, cfg: &RestartConfig, ours: Option<bool>, ball: Option<Vec2>) -> Play {
        let (restart, ours, from) = match (self.phase, ours) {
            (Phase::InPlay, _) | (_, None) => {
                self.phase = Phase::InPlay;
                return Play::ON;
            }
            (Phase::Prepared(restart), Some(ours)) => (restart, ours, None),
            (Phase::Taken { restart, ours, from }, _) => (restart, ours, from),
        };
        // Whose it is, the referee's word on taking it decides (places and kicks agree).
        let restart = match restart {
            Restart::Kickoff { .. } => Restart::Kickoff { ours, taken: true },
            Restart::Penalty { .. } => Restart::Penalty { ours, taken: true },
            // Our free kick: the active attacker plays it as in normal play (taken, so that the
            // kicker is known to the double-touch rule until the ball is in play).
            _ if ours => Restart::FreeKick { ours: true, taken: true },
            // Theirs (after a stop or a prepared one): as under stop.
            _ => Restart::Stop,
        };
        let from = from.or(ball);
        if let (Some(from), Some(ball)) = (from, ball)
            && (ball - from).length() >= cfg.in_play_m
        {
            self.phase = Phase::InPlay;
            return Play::ON;
        }
        self.phase = Phase::Taken { restart, ours, from };
        Play { restart, kicks: ours }
    }
}

/// Configuration of the restarts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RestartConfig {
    /// The centre circle's radius, m: nobody but our kicker inside it at a kickoff.
    pub centre_circle_m: f32,
    /// Under stop, robots keep this far from the ball, m.
    pub stop_distance_m: f32,
    /// At a penalty, every robot but the kicker and the defending keeper stands at least this
    /// far behind the ball (on the kicker's side), m: 1 m in the SSL rules.
    pub penalty_behind_m: f32,
    /// A kickoff or penalty taken, or their free kick, is over, and the ball in play, once the
    /// ball has moved this far, m (the SSL rules' 0.05 m); until then the other team keeps its
    /// places. (Our free kick, taken, is played as in normal play meanwhile: the distance only
    /// ends the double-touch rule's wait for its kicker to be known.)
    pub in_play_m: f32,
    /// The double-touch rule (the SSL rules: after a kickoff or a free kick the kicker must not
    /// touch the ball again before another robot has): our kicker keeps off the ball until
    /// the ball is seen within [`RestartConfig::touch_reach_m`] of another robot or play
    /// stops ([`DoubleTouch`]). Off for leagues without it.
    pub double_touch: bool,
    /// A robot touches the ball, for the double-touch rule, when the ball's centre is within
    /// this of the robot's side (its half size and the ball's radius beyond its centre), m.
    pub touch_reach_m: f32,
}

impl Default for RestartConfig {
    fn default() -> Self {
        Self {
            centre_circle_m: 0.25,
            stop_distance_m: 0.5,
            penalty_behind_m: 1.0,
            in_play_m: 0.05,
            double_touch: true,
            touch_reach_m: 0.01,
        }
    }
}

/// The double-touch rule: the robot that took our kickoff or free kick, kept off the ball
/// once it is in play until another robot has touched it (seen within reach of it) or play
/// stops. The kicker is the one going for the ball while the restart is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DoubleTouch {
    kicker: Option<u8>,
}

impl DoubleTouch {
    /// The robot kept off the ball this tick under `restart`, from the kickers of the ticks
    /// before; a touch by another robot (ours or theirs) or another restart ends it.
    pub fn barred(&mut self, cfg: &RestartConfig, scene: &Scene, restart: Restart) -> Option<u8> {
        if restart != Restart::None {
            // Ours being taken: its kicker plays. Any other restart ends the rule's wait.
            if !Self::ours_taken(restart) {
                self.kicker = None;
            }
            return None;
        }
        let k = self.kicker?;
        let reach = scene.robot.half_size_m + scene.ball_radius_m + cfg.touch_reach_m;
        let mut others =
            scene.ours.iter().filter(|r| r.id != k).map(|r| r.position).chain(scene.theirs.iter().copied());
        if others.any(|p| (p - scene.ball).length() <= reach) {
            self.kicker = None;
        }
        self.kicker
    }

    /// Records `kicker`, the robot going for the ball while `restart` is taken (ours).
    pub fn taking(&mut self, cfg: &RestartConfig, restart: Restart, kicker: Option<u8>) {
        if cfg.double_touch && Self::ours_taken(restart) {
            self.kicker = kicker;
        }
    }

    /// Our kickoff or free kick, taken: the restarts the rule is for.
    fn ours_taken(restart: Restart) -> bool {
        matches!(
            restart,
            Restart::Kickoff { ours: true, taken: true } | Restart::FreeKick { ours: true, taken: true }
        )
    }
}

/// Points of the stop distance's circle round the ball tried for a robot a wall keeps off it.
const STOP_CIRCLE_POINTS: usize = 64;

/// Where our keeper stands on our goal line for a restart (its back 1 cm inside the line), m.
fn goal_line_x(field: &FieldGeometry, robot: &RobotModel) -> f32 {
    -field.half_length() + robot.half_size_m + 0.01
}

/// Kickoff places of the field players in our half as fractions of (half length, half width),
/// taken in order by the defenders then the attackers (the goalkeeper keeps goal).
pub const KICKOFF_PLACES: [(f32, f32); 4] = [(-0.55, 0.0), (-0.25, 0.45), (-0.25, -0.45), (-0.45, 0.3)];

/// The `k`-th field player's kickoff place (attack frame): [`KICKOFF_PLACES`] on `field`, out
/// of the centre circle and in our half.
fn kickoff_place(cfg: &RestartConfig, field: &FieldGeometry, robot: &RobotModel, k: usize) -> Vec2 {
    let (fx, fy) = KICKOFF_PLACES[k % KICKOFF_PLACES.len()];
    let mut at = Vec2::new(fx * field.half_length(), fy * field.half_width());
    if at.length() < cfg.centre_circle_m + robot.radius_m() {
        at = at.normalize_or(-Vec2::X) * (cfg.centre_circle_m + robot.radius_m());
    }
    at.x = at.x.min(-robot.radius_m());
    at
}

/// Where a team of `n` robots stands for a restart a referee places the robots for (VSSReferee
/// asks each team): poses in the attack frame, the goalkeeper (the first) on our goal line,
/// the field players on their kickoff places facing the ball on the centre spot; at our own
/// kickoff the second stands behind the ball to take it. (VSSReferee's own restart places are
/// `io::vssref::restart_places`; the team's places while a restart is played are [`apply`]'s.)
pub fn placement(
    cfg: &RestartConfig,
    field: &FieldGeometry,
    robot: &RobotModel,
    n: usize,
    our_kickoff: bool,
) -> heapless::Vec<(Vec2, f32), { proto::msg::MAX_COMMANDS }> {
    let mut out = heapless::Vec::new();
    let keeper = Vec2::new(goal_line_x(field, robot), 0.0);
    let _ = out.push((keeper, 0.0));
    let mut k = 0;
    while out.len() < n.min(out.capacity()) {
        let at = if our_kickoff && out.len() == 1 {
            // Behind the ball, the kicker's body clear of it.
            Vec2::new(-(robot.half_size_m + 0.03), 0.0)
        } else {
            k += 1;
            kickoff_place(cfg, field, robot, k - 1)
        };
        let _ = out.push((at, (-at.y).atan2(-at.x)));
    }
    out
}

/// The plans turned for `restart`: `kicker` (the attacker that would go to the ball) takes our
/// kickoff, penalty or free kick; every other plan is moved to a legal place, but the
/// goalkeeper's at a kickoff and at our penalty (it keeps goal as in play).
pub fn apply(cfg: &RestartConfig, scene: &Scene, restart: Restart, kicker: Option<u8>, plans: &mut [Plan]) {
    let (hx, hy) = (scene.field.half_length(), scene.field.half_width());
    let face = |p: Vec2| {
        let d = scene.ball - p;
        d.y.atan2(d.x)
    };
    let their_goal = Vec2::new(hx, 0.0);
    let margin = scene.robot.radius_m();
    let on_field =
        |p: Vec2| p.clamp(Vec2::new(-hx + margin, -hy + margin), Vec2::new(hx - margin, hy - margin));
    // Our kicker waiting for its restart: behind the ball on the line to their goal, its body
    // clear of it, facing the goal.
    let waits = || {
        let aim = (their_goal - scene.ball).normalize_or(Vec2::X);
        let at = on_field(scene.ball - aim * (scene.robot.half_size_m + scene.ball_radius_m + 0.03));
        Task::Cover { target: at, heading: aim.y.atan2(aim.x) }
    };
    let cover = |at: Vec2| Task::Cover { target: at, heading: face(at) };
    // Where a robot doing `task` keeps the stop distance from the ball, whoever was going for
    // it waiting between it and our goal.
    let keep_off = |task: Task| {
        let keep = cfg.stop_distance_m + scene.robot.radius_m();
        let target = match task {
            Task::Goto { target, .. } | Task::Cover { target, .. } => target,
            _ => scene.ball + (Vec2::new(-hx, 0.0) - scene.ball).normalize_or(-Vec2::X) * keep,
        };
        let off = target - scene.ball;
        if off.length() >= keep {
            return on_field(target);
        }
        let at = on_field(scene.ball + off.normalize_or(-Vec2::X) * keep);
        if (at - scene.ball).length() >= keep - 1e-4 {
            return at;
        }
        // Pushed off the field by a wall near the ball: the point of the keep circle on the field
        // nearest where it would have stood (the clamp alone left it inside the stop distance).
        (0..STOP_CIRCLE_POINTS)
            .map(|k| {
                scene.ball
                    + Vec2::from_angle(k as f32 * core::f32::consts::TAU / STOP_CIRCLE_POINTS as f32) * keep
            })
            .filter(|&q| on_field(q) == q)
            .min_by(|a, b| (*a - at).length_squared().total_cmp(&(*b - at).length_squared()))
            .unwrap_or(at)
    };
    let mut k = 0;
    for p in plans.iter_mut() {
        let kicks = Some(p.id) == kicker;
        p.task = match restart {
            Restart::None => continue,
            Restart::Kickoff { .. } | Restart::Penalty { ours: true, .. } if p.role == Role::Goalkeeper => {
                continue;
            }
            Restart::Kickoff { ours: true, taken } | Restart::Penalty { ours: true, taken } if kicks => {
                if taken {
                    Task::Shoot { target: their_goal }
                } else {
                    waits()
                }
            }
            Restart::Kickoff { .. } => {
                k += 1;
                cover(kickoff_place(cfg, scene.field, scene.robot, k - 1))
            }
            // Their penalty: our keeper on its goal line before the ball, along the line.
            Restart::Penalty { ours: false, .. } if p.role == Role::Goalkeeper => {
                let reach = (scene.field.half_goal() - scene.robot.half_size_m).max(0.0);
                let at = Vec2::new(goal_line_x(scene.field, scene.robot), scene.ball.y.clamp(-reach, reach));
                Task::Cover { target: at, heading: core::f32::consts::FRAC_PI_2 }
            }
            Restart::Penalty { ours, .. } => {
                let at = keep_off(p.task);
                // Behind the ball as the kicker sees it: toward our goal at ours, toward
                // theirs at theirs.
                let x = if ours {
                    at.x.min(scene.ball.x - cfg.penalty_behind_m)
                } else {
                    at.x.max(scene.ball.x + cfg.penalty_behind_m)
                };
                cover(keep_off(Task::Cover { target: Vec2::new(x, at.y), heading: 0.0 }))
            }
            Restart::FreeKick { ours: true, taken: true } => continue,
            Restart::FreeKick { ours: true, taken: false } if kicks => waits(),
            Restart::FreeKick { .. } | Restart::Stop => cover(keep_off(p.task)),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn their_kickoff_keeps_its_places_until_the_ball_has_moved() {
        let c = RestartConfig::default();
        let mut p = BallInPlay::default();
        let ball = Vec2::ZERO;
        let prepared = Restart::Kickoff { ours: false, taken: false };
        assert_eq!(
            p.step(&c, GameCommand::Kickoff, Some(false), Some(ball)),
            Play { restart: prepared, kicks: false }
        );
        // Taken (NORMAL_START, game on): our robots hold off while their kicker is at the ball.
        let taken = Play { restart: Restart::Kickoff { ours: false, taken: true }, kicks: false };
        for dx in [0.0, 0.01, 0.03, 0.049] {
            assert_eq!(
                p.step(&c, GameCommand::Running, Some(false), Some(Vec2::new(dx, 0.0))),
                taken,
                "{dx}"
            );
        }
        // Hidden a tick: still held.
        assert_eq!(p.step(&c, GameCommand::Running, Some(false), None), taken);
        assert_eq!(p.step(&c, GameCommand::Running, Some(false), Some(Vec2::new(0.051, 0.0))), Play::ON);
        // In play it stays, however the ball moves and while the referee repeats its command.
        assert_eq!(p.step(&c, GameCommand::Running, Some(false), Some(ball)), Play::ON);
        // The rule off (a ball that must move a kilometre): held.
        let mut off = BallInPlay::default();
        let never = RestartConfig { in_play_m: 1000.0, ..c };
        off.step(&never, GameCommand::Kickoff, Some(false), Some(ball));
        assert_eq!(off.step(&never, GameCommand::Running, Some(false), Some(Vec2::new(0.5, 0.0))), taken);
    }

    #[test]
    fn our_kickoff_is_shot_only_once_taken() {
        let c = RestartConfig::default();
        let mut p = BallInPlay::default();
        let ball = Some(Vec2::ZERO);
        let prepared = p.step(&c, GameCommand::Kickoff, Some(true), ball);
        assert_eq!(prepared, Play { restart: Restart::Kickoff { ours: true, taken: false }, kicks: false });
        let taken = p.step(&c, GameCommand::Running, Some(true), ball);
        assert_eq!(taken, Play { restart: Restart::Kickoff { ours: true, taken: true }, kicks: true });
        assert_eq!(p.step(&c, GameCommand::Running, Some(true), Some(Vec2::new(0.2, 0.0))), Play::ON);
    }

    #[test]
    fn a_robot_kept_off_the_ball_by_a_wall_still_keeps_the_stop_distance() {
        let c = RestartConfig::default();
        use crate::{geom::FieldGeometry, strategy::Plan};
        let hy = FieldGeometry::ROBOCUP99.half_width();
        let robot = crate::geom::RobotModel::CMUNITED99;
        let keep = c.stop_distance_m + robot.radius_m();
        // The ball 0.2 m off the side wall, robots planned beside it towards the wall, in the
        // corner and right at it.
        for ball in [Vec2::new(0.0, hy - 0.2), Vec2::new(1.2, hy - 0.1), Vec2::new(-0.4, -hy + 0.05)] {
            crate::strategy::tests::scene_of(ball, Vec2::ZERO, &[], &[], |s| {
                let side = ball.y.signum();
                let mut plans = [
                    Plan {
                        id: 1,
                        role: Role::Defender,
                        task: Task::Cover { target: ball + Vec2::new(0.05, 0.15 * side), heading: 0.0 },
                    },
                    Plan { id: 2, role: Role::Attacker, task: Task::Shoot { target: Vec2::new(1.37, 0.0) } },
                    Plan { id: 3, role: Role::Attacker, task: Task::Cover { target: ball, heading: 0.0 } },
                ];
                apply(&c, s, Restart::Stop, None, &mut plans);
                for p in &plans {
                    let Task::Cover { target, .. } = p.task else { panic!("{p:?}") };
                    assert!(
                        (target - ball).length() >= keep - 1e-3,
                        "{p:?} within the stop distance of {ball}"
                    );
                    assert!(target.y.abs() <= hy - robot.radius_m() + 1e-4, "{p:?} off the field");
                }
            });
        }
    }

    #[test]
    fn free_kicks_stops_and_forced_starts() {
        let c = RestartConfig::default();
        let ball = Some(Vec2::new(0.4, 0.3));
        // A direct free kick after a stop (the SSL game controller's): ours is played as in normal
        // play, taken until the ball has moved (the double-touch rule then knows its kicker);
        // theirs is kept off as under stop until the ball has moved.
        let mut p = BallInPlay::default();
        assert_eq!(p.step(&c, GameCommand::Stop, None, ball), Play { restart: Restart::Stop, kicks: false });
        let taken = Play { restart: Restart::FreeKick { ours: true, taken: true }, kicks: true };
        assert_eq!(p.step(&c, GameCommand::Running, Some(true), ball), taken);
        let moved = ball.map(|b| b + Vec2::new(0.051, 0.0));
        assert_eq!(p.step(&c, GameCommand::Running, Some(true), moved), Play::ON);
        p.step(&c, GameCommand::Stop, None, ball);
        let held = Play { restart: Restart::Stop, kicks: false };
        assert_eq!(p.step(&c, GameCommand::Running, Some(false), ball), held);
        assert_eq!(p.step(&c, GameCommand::Running, Some(false), ball), held);
        // A forced start (no team's): in play at once.
        assert_eq!(p.step(&c, GameCommand::Running, None, ball), Play::ON);
        // A prepared free kick (VSSReferee's): held, our kicker waiting, until game on.
        let mut p = BallInPlay::default();
        let ours = Play { restart: Restart::FreeKick { ours: true, taken: false }, kicks: false };
        assert_eq!(p.step(&c, GameCommand::GoalKick, Some(true), ball), ours);
        assert_eq!(p.step(&c, GameCommand::Running, Some(true), ball), taken);
        // Halt holds everything and keeps the phase.
        let mut p = BallInPlay::default();
        p.step(&c, GameCommand::PenaltyKick, Some(false), ball);
        assert_eq!(p.step(&c, GameCommand::Halt, None, ball), held);
        let penalty = Play { restart: Restart::Penalty { ours: false, taken: true }, kicks: false };
        assert_eq!(p.step(&c, GameCommand::Running, Some(false), ball), penalty);
        // A brain that begins in running play plays.
        assert_eq!(BallInPlay::default().step(&c, GameCommand::Running, Some(false), ball), Play::ON);
    }
}
