//! The embedded default run of `cargo run`: one robot of ours, the ball, an empty field.

use proto::msg::TeamColor;
use sim::{RobotSetup, Setup};

/// Counts as touching when the gap between the robot's body and the ball is under this, m.
pub const TOUCH_M: f32 = 0.01;
/// Gives up after this much sim time, s.
pub const TIMEOUT_S: f64 = 5.0;

/// Our robot 0 in our own half, facing away from the ball; the ball off-centre in theirs.
pub fn default_setup() -> Setup {
    Setup {
        ball_xy: (0.6, 0.3),
        ball_velocity: (0.0, 0.0),
        robots: vec![RobotSetup {
            team: TeamColor::Yellow,
            id: 0,
            x: -0.8,
            y: -0.2,
            heading: core::f32::consts::PI,
        }],
    }
}
