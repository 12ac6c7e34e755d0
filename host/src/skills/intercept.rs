//! Meeting the moving ball (section 2.3): the first time t* at which the robot's T̂ to where the
//! ball will be is within t*, along the ball filter's predicted trajectory.

use super::Context;
use crate::{
    control::{
        interception::intercept,
        motion::{self, Facing, Goal, Pose},
    },
    filter::ball::Trajectory,
    geom::Vec2,
};

/// Configuration of [`interception`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InterceptConfig {
    /// How far ahead the search for t* looks (and the ball's trajectory is predicted), s.
    pub horizon_s: f32,
    /// Step of the search, s.
    pub step_s: f32,
    /// A plan counts as new (and is reported) when the meeting time moves by more than this, s.
    pub replan_threshold_s: f32,
}

impl Default for InterceptConfig {
    fn default() -> Self {
        Self { horizon_s: 3.0, step_s: 0.02, replan_threshold_s: 0.1 }
    }
}

/// Where and when to meet the ball on `traj`, as a goal for the motion controller; the goal
/// carries t* as its arrival time. Out of reach within the horizon: the point where the ball
/// comes to rest, with no arrival time.
pub fn interception(cx: &Context, cfg: &InterceptConfig, traj: &Trajectory, pose: Pose) -> Goal {
    // Meeting the ball means the robot's body touches it, so aim short of its centre.
    let reach = cx.contact_m();
    let short_of = |p: Vec2| {
        let to = p - pose.position;
        let d = to.length();
        if d > reach { p - to / d * reach } else { pose.position }
    };
    let t_hat = |p| motion::time_to(cx.motion, pose, short_of(p), None, Facing::Either);
    match intercept(traj, cfg.horizon_s, cfg.step_s, t_hat) {
        Some(i) => Goal {
            target: i.point,
            heading: None,
            arrive_in_s: Some(i.t_star),
            facing: Facing::Either,
            final_stage: false,
        },
        None => Goal {
            target: traj.samples().last().map_or(pose.position, |s| s.position),
            heading: None,
            arrive_in_s: None,
            facing: Facing::Either,
            final_stage: false,
        },
    }
}
