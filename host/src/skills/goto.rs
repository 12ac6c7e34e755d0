//! Going to a pose (section 2.1's target configuration), with the target first moved to the
//! nearest place a robot can stand on.

use super::{Action, Context};
use crate::{
    control::{
        avoidance::Obstacle,
        motion::{Facing, Goal, Pose},
        path::{self, Way},
    },
    geom::{Vec2, body_extent},
};

/// Configuration of [`goto`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GotoConfig {
    /// A target is kept this far inside the walls beyond the robot's body at the target's
    /// heading, m.
    pub wall_gap_m: f32,
    /// Once there, the robot stands still until it is this far from the target again, m …
    pub hold_distance_m: f32,
    /// … or this far from the heading, rad: wider than the controller's arrival, so that the
    /// camera's noise does not set it hunting round the pose.
    pub hold_heading_rad: f32,
    /// The final stage of the pose (a turn on the spot, then along the heading:
    /// `MotionConfig::final_radius_m`) is taken only with the ball farther than the robot's
    /// corner reach and the ball's radius and this, m: a turn beside the ball would sweep it
    /// (where a goalkeeper or a defender stands, into our goal).
    pub final_ball_gap_m: f32,
    /// A pose given to the robot is driven to along a way planned round the obstacles
    /// ([`crate::control::path`]); off, the avoidance alone steers it.
    pub plan_way: bool,
    /// The planned way's corners are this far outside the obstacles' clearances, m.
    pub path_gap_m: f32,
}

impl Default for GotoConfig {
    fn default() -> Self {
        Self {
            wall_gap_m: 0.005,
            hold_distance_m: 0.02,
            hold_heading_rad: 8f32.to_radians(),
            final_ball_gap_m: 0.05,
            plan_way: true,
            path_gap_m: 0.03,
        }
    }
}

/// The nearest point to `target` that a robot facing `heading` can stand on: its body inside
/// the walls, its centre outside every obstacle.
pub fn reachable(cx: &Context, cfg: &GotoConfig, target: Vec2, heading: f32, obstacles: &[Obstacle]) -> Vec2 {
    let half = cx.half_extent - Vec2::splat(body_extent(cx.robot, heading) + cfg.wall_gap_m);
    let mut t = target.clamp(-half, half);
    for o in obstacles {
        let d = t - o.centre;
        if d.length() < o.radius {
            let dir = if d.length() > 1e-6 { d / d.length() } else { Vec2::X };
            t = (o.centre + dir * o.radius).clamp(-half, half);
        }
    }
    t
}

/// How a [`goto`] ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Settle {
    /// Steered by the avoidance alone, no final stage: the strategy's poses, which move every
    /// tick.
    Free,
    /// The final stage (turned to the heading on the spot, then along it) when the ball is
    /// clear, no planned way: the goalkeeper's, whose poses lie on its line with the heading
    /// along it (facing upfield there, it could not follow a ball along the line).
    Heading,
    /// The final stage when the ball is clear, along a way planned round the obstacles: a pose
    /// given to the robot.
    Pose,
}

/// Drives to `target` (already made reachable) with `heading`, leading with either face, the
/// ball (when seen) at `ball`, ending as `settle` says. A robot `holding` (arrived on an
/// earlier tick) stands still while it is within the hold distance and angle. Returns the
/// action and whether the robot is holding now.
#[allow(clippy::too_many_arguments)]
pub fn goto(
    cx: &Context,
    cfg: &GotoConfig,
    pose: Pose,
    target: Vec2,
    heading: f32,
    obstacles: &[Obstacle],
    ball: Option<Vec2>,
    settle: Settle,
    holding: bool,
) -> (Action, bool) {
    let off = (pose.position - target).length();
    let turned = crate::geom::wrap(pose.heading - heading).abs();
    if holding && off <= cfg.hold_distance_m && turned <= cfg.hold_heading_rad {
        return (Action::STILL, true);
    }
    let clear = cx.corner_reach_m() + cfg.final_ball_gap_m;
    let final_stage = settle != Settle::Free && ball.is_none_or(|b| (b - pose.position).length() > clear);
    let goal =
        Goal { target, heading: Some(heading), arrive_in_s: None, facing: Facing::Either, final_stage };
    let way = if settle == Settle::Pose && cfg.plan_way {
        let reach = cx.robot.radius_m() + cx.motion.wall_gap_m;
        let half = cx.half_extent - Vec2::splat(reach);
        path::plan(pose.position, target, obstacles, -half, half, cfg.path_gap_m)
    } else {
        Way::Direct
    };
    let goal = match way {
        Way::Via { corner } => Goal { target: corner, heading: None, final_stage: false, ..goal },
        Way::Direct | Way::Unreachable => goal,
    };
    let d = crate::control::motion::drive(cx.motion, cx.robot, pose, &goal, obstacles, cx.half_extent);
    (Action::drive(d.wheels), d.arrived && !matches!(way, Way::Via { .. }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_goalie_a_little_off_its_spot_ends_on_it_heading_along_its_line() {
        // The goalie on its line by the end wall, 2 cm along it from its spot, facing upfield
        // (as after a clearance); its heading there is along the line. Driven there freely it
        // ends 2 cm out in front of its line facing 75 degrees off it, and could not follow a
        // ball along the line; settling the heading, it turns along the line and drives along it.
        super::super::with_context(|cx, skills| {
            let (target, along) = (Vec2::new(-1.285, -0.25), -core::f32::consts::FRAC_PI_2);
            let ball = Some(Vec2::new(0.5, 0.3));
            let mut pose =
                Pose { position: target + Vec2::new(-0.003, 0.02), heading: 0.0, reversing: false };
            let mut holding = false;
            // Two seconds of ticks, the wheels taken as commanded (a unicycle).
            for _ in 0..120 {
                let (a, h) = goto(cx, &skills.goto, pose, target, along, &[], ball, Settle::Heading, holding);
                holding = h;
                let v = 0.5 * (a.wheels.left + a.wheels.right);
                let w = 0.5 * (a.wheels.right - a.wheels.left) / cx.robot.half_track_m;
                let dt = 1.0 / 60.0;
                pose.position += Vec2::new(pose.heading.cos(), pose.heading.sin()) * v * dt;
                pose.heading = crate::geom::wrap(pose.heading + w * dt);
            }
            let off_line = crate::geom::wrap(pose.heading - along)
                .abs()
                .min(crate::geom::wrap(pose.heading + along).abs());
            assert!(off_line < 10f32.to_radians(), "heading {:.0} deg", pose.heading.to_degrees());
            assert!((pose.position - target).length() < 0.015, "at {}", pose.position);
        });
    }
}
