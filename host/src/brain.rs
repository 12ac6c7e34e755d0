//! The pure tick: detections in, wheel commands out. No I/O, no clock, no randomness, so a run
//! with the same inputs is the same bit for bit wherever it runs.

use proto::msg::{DetectionFrame, TeamColor};

use crate::{
    control::diff_drive,
    world::{Vec2, WorldModel},
};

/// One robot's command for this tick, in host units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelCommand {
    /// The robot.
    pub robot_id: u8,
    /// Left wheel surface speed, m/s.
    pub left_m_s: f32,
    /// Right wheel surface speed, m/s.
    pub right_m_s: f32,
    /// Kick strength 0..=1, if the robot is to kick.
    pub kick: Option<f32>,
}

/// The brain's configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrainConfig {
    /// Our team colour.
    pub team: TeamColor,
    /// Top speed v of equation (1), m/s.
    pub max_speed_m_s: f32,
    /// Within this distance of its target a robot slows down linearly, m.
    pub slow_down_distance_m: f32,
    /// The slowest approach speed, as a fraction of `max_speed_m_s`.
    pub min_speed_fraction: f32,
}

impl Default for BrainConfig {
    fn default() -> Self {
        Self {
            team: TeamColor::Yellow,
            max_speed_m_s: 1.2,
            slow_down_distance_m: 0.3,
            min_speed_fraction: 0.3,
        }
    }
}

/// The team's brain.
#[derive(Debug, Clone, Default)]
pub struct Brain {
    config: BrainConfig,
    world: WorldModel,
}

impl Brain {
    /// A brain with `config` and an empty world model.
    pub fn new(config: BrainConfig) -> Self {
        Self { config, world: WorldModel::default() }
    }

    /// The world model as of the last tick.
    pub fn world(&self) -> &WorldModel {
        &self.world
    }

    /// One tick: takes a camera frame and returns a command for each of our robots seen.
    ///
    /// For now every robot drives at the ball with equation (1); the roles of section 3
    /// replace this.
    pub fn tick(&mut self, frame: &DetectionFrame) -> Vec<WheelCommand> {
        self.world.update(frame, self.config.team);
        let Some(ball) = self.world.ball else {
            return self.world.ours.iter().map(|r| stop(r.id)).collect();
        };
        self.world.ours.iter().map(|r| self.drive_to(r.id, r.position, r.heading, ball)).collect()
    }

    fn drive_to(&self, id: u8, from: Vec2, heading: f32, to: Vec2) -> WheelCommand {
        let c = &self.config;
        let d = to - from;
        let theta = d.y.atan2(d.x);
        let slow = (d.length() / c.slow_down_distance_m).clamp(c.min_speed_fraction, 1.0);
        let w = diff_drive::wheel_speeds(theta, heading, c.max_speed_m_s * slow);
        WheelCommand { robot_id: id, left_m_s: w.left, right_m_s: w.right, kick: None }
    }
}

fn stop(robot_id: u8) -> WheelCommand {
    WheelCommand { robot_id, left_m_s: 0.0, right_m_s: 0.0, kick: None }
}
