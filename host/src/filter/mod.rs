//! Filtering: noisy, late detections to a present-time world model.
//!
//! - [`ball`]: the Kalman filter of the ball with rolling friction, outlier gating, coasting,
//!   and a trajectory prediction f(t) that bounces off the walls (the paper's Kalman-Bucy
//!   filter, section 2.3, feeding interception and the goalkeeper).
//! - [`robots`]: trackers of both teams' robots, keeping identities through misses.
//! - [`latency`]: our robots' states carried forward through the known latency by the commands
//!   already sent.

pub mod ball;
pub mod kalman;
pub mod latency;
pub mod robots;

/// The field's walls as the filter sees them, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walls {
    /// Half the length (goal line to goal line), m.
    pub half_length: f32,
    /// Half the width, m.
    pub half_width: f32,
    /// Half the goal mouth, m.
    pub half_goal: f32,
    /// Goal depth, m.
    pub goal_depth: f32,
}

impl Walls {
    /// RoboCup-99 small size: 2.74 × 1.525 m, 0.50 m goals 0.18 m deep.
    pub const ROBOCUP99: Self =
        Self { half_length: 1.37, half_width: 0.7625, half_goal: 0.25, goal_depth: 0.18 };
}
