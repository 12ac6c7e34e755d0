//! The embedded defaults of `cargo run`: a 5 v 5 match against the simulator's `chaser`, and
//! the thinnest closed loop (one robot of ours, the ball, an empty field).

use proto::msg::TeamColor;
use sim::{Opponent, RefereeConfig, RobotSetup, Setup, SimConfig};

use super::SimLoop;
use crate::brain::BrainConfig;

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

/// `n` robots a side, yellow (ours) and blue; the referee's kickoff puts them in place.
pub fn match_setup(n: u8) -> Setup {
    let robots = [TeamColor::Yellow, TeamColor::Blue]
        .into_iter()
        .flat_map(|team| {
            (0..n).map(move |id| RobotSetup {
                team,
                id,
                x: if team == TeamColor::Yellow { -0.3 } else { 0.3 },
                y: -0.6 + 0.25 * f32::from(id),
                heading: 0.0,
            })
        })
        .collect();
    Setup { ball_xy: (0.0, 0.0), ball_velocity: (0.0, 0.0), robots }
}

/// The default match: two halves of 60 s of sim time, ends changed at half time.
pub fn match_rules() -> RefereeConfig {
    RefereeConfig { half_duration_s: 60.0, ..RefereeConfig::default() }
}

/// The default match on `seed`, halves of `half_s` s: our default brain's five against the
/// simulator's `chaser`.
pub fn chaser_match(seed: u64, half_s: f64) -> SimLoop {
    let rules = RefereeConfig { half_duration_s: half_s, ..match_rules() };
    SimLoop::new(SimConfig { seed, ..SimConfig::default() }, &match_setup(5), BrainConfig::default())
        .with_opponent(Opponent::Chaser)
        .with_referee(rules)
}
