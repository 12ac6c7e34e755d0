//! The game's states (issue 12, item 7): at a kickoff the team takes legal places in its own
//! half, outside the centre circle, and, when the kickoff is ours, one attacker takes it; under
//! stop every robot keeps the stop distance from the ball (the brain also forbids kicks then).
//! Halt is the brain's: every wheel stopped.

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
    /// A kickoff: ours or theirs.
    Kickoff {
        /// Whether we kick off.
        ours: bool,
    },
    /// Play stopped: keep away from the ball.
    Stop,
}

/// Configuration of the restarts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RestartConfig {
    /// The centre circle's radius, m: nobody but our kicker inside it at a kickoff.
    pub centre_circle_m: f32,
    /// Under stop, robots keep this far from the ball, m.
    pub stop_distance_m: f32,
}

impl Default for RestartConfig {
    fn default() -> Self {
        Self { centre_circle_m: 0.25, stop_distance_m: 0.5 }
    }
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
/// kickoff the second stands behind the ball to take it. The same places for every restart:
/// restart-specific plays (a penalty taker, a goal kick's kicker) are not built yet.
pub fn placement(
    cfg: &RestartConfig,
    field: &FieldGeometry,
    robot: &RobotModel,
    n: usize,
    our_kickoff: bool,
) -> heapless::Vec<(Vec2, f32), { proto::msg::MAX_COMMANDS }> {
    let mut out = heapless::Vec::new();
    let keeper = Vec2::new(-field.half_length() + robot.half_size_m + 0.01, 0.0);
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
/// kickoff; every other plan is moved to a legal place.
pub fn apply(cfg: &RestartConfig, scene: &Scene, restart: Restart, kicker: Option<u8>, plans: &mut [Plan]) {
    let (hx, hy) = (scene.field.half_length(), scene.field.half_width());
    let face = |p: Vec2| {
        let d = scene.ball - p;
        d.y.atan2(d.x)
    };
    match restart {
        Restart::None => {}
        Restart::Kickoff { ours } => {
            let mut k = 0;
            for p in plans.iter_mut() {
                if p.role == Role::Goalkeeper {
                    continue;
                }
                if ours && Some(p.id) == kicker {
                    p.task = Task::Shoot { target: Vec2::new(hx, 0.0) };
                    continue;
                }
                let at = kickoff_place(cfg, scene.field, scene.robot, k);
                k += 1;
                p.task = Task::Cover { target: at, heading: face(at) };
            }
        }
        Restart::Stop => {
            let keep = cfg.stop_distance_m + scene.robot.radius_m();
            for p in plans.iter_mut() {
                let target = match p.task {
                    Task::Goto { target, .. } | Task::Cover { target, .. } => target,
                    // Whoever was going for the ball waits behind it, between it and our goal.
                    _ => scene.ball + (Vec2::new(-hx, 0.0) - scene.ball).normalize_or(-Vec2::X) * keep,
                };
                let off = target - scene.ball;
                let at =
                    if off.length() < keep { scene.ball + off.normalize_or(-Vec2::X) * keep } else { target };
                let margin = scene.robot.radius_m();
                let at = at.clamp(Vec2::new(-hx + margin, -hy + margin), Vec2::new(hx - margin, hy - margin));
                p.task = Task::Cover { target: at, heading: face(at) };
            }
        }
    }
}
