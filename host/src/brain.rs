//! The pure tick: detections in, wheel commands out. No I/O, no clock, no randomness, so a run
//! with the same inputs is the same bit for bit wherever it runs.
//!
//! The brain works in its own frame, in which our team attacks +x (section "Conventions" of
//! DESIGN.md): [`Brain::set_attack_sign`] tells it which way that is on the field.

use proto::msg::{DetectionFrame, TeamColor};

use crate::{
    control::diff_drive,
    world::{Vec2, WorldConfig, WorldModel},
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

/// What one of our robots is doing. Targets are in the brain's frame (we attack +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Task {
    /// Drive at the ball (the default).
    ChaseBall,
    /// Drive to a pose: position (m) and heading (rad).
    Goto {
        /// Target position, m.
        target: Vec2,
        /// Target heading, rad.
        heading: f32,
    },
    /// Intercept the ball.
    Intercept,
    /// Get behind the ball and kick it towards `target`.
    Shoot {
        /// Where the kick aims, m.
        target: Vec2,
    },
    /// Stand still.
    Stop,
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
    /// Half the side of our robots' square body, m.
    pub robot_half_size_m: f32,
    /// Half the distance between the wheels, m.
    pub half_track_m: f32,
    /// Ball radius, m.
    pub ball_radius_m: f32,
    /// The filters and latencies of the world model.
    pub world: WorldConfig,
    /// A goto is reached within this distance, m.
    pub arrive_distance_m: f32,
    /// A goto's heading is reached within this angle, rad.
    pub arrive_heading_rad: f32,
    /// Turn rate gain when turning on the spot, 1/s.
    pub turn_gain: f32,
    /// A shot is taken when the robot faces within this angle of the target line, rad.
    pub shoot_alignment_rad: f32,
}

impl Default for BrainConfig {
    fn default() -> Self {
        Self {
            team: TeamColor::Yellow,
            max_speed_m_s: 1.2,
            slow_down_distance_m: 0.3,
            min_speed_fraction: 0.3,
            robot_half_size_m: 0.075,
            half_track_m: 0.065,
            ball_radius_m: 0.02135,
            world: WorldConfig::default(),
            arrive_distance_m: 0.02,
            arrive_heading_rad: 10f32.to_radians(),
            turn_gain: 4.0,
            shoot_alignment_rad: 15f32.to_radians(),
        }
    }
}

/// The team's brain.
#[derive(Debug, Clone)]
pub struct Brain {
    config: BrainConfig,
    world: WorldModel,
    tasks: Vec<(u8, Task)>,
    attack_sign: f32,
}

impl Default for Brain {
    fn default() -> Self {
        Self::new(BrainConfig::default())
    }
}

impl Brain {
    /// A brain with `config`, an empty world model, every robot chasing the ball, attacking +x.
    pub fn new(config: BrainConfig) -> Self {
        Self { config, world: WorldModel::new(config.world), tasks: Vec::new(), attack_sign: 1.0 }
    }

    /// The configuration.
    pub fn config(&self) -> &BrainConfig {
        &self.config
    }

    /// The world model as of the last tick, in the brain's frame.
    pub fn world(&self) -> &WorldModel {
        &self.world
    }

    /// Which goal we attack on the field: +1 for the one at +x, -1 for the one at -x.
    pub fn set_attack_sign(&mut self, sign: f32) {
        self.attack_sign = if sign < 0.0 { -1.0 } else { 1.0 };
    }

    /// Gives robot `id` a task.
    pub fn set_task(&mut self, id: u8, task: Task) {
        match self.tasks.iter_mut().find(|t| t.0 == id) {
            Some(t) => t.1 = task,
            None => self.tasks.push((id, task)),
        }
    }

    /// Every task set, by robot id.
    pub fn tasks(&self) -> &[(u8, Task)] {
        &self.tasks
    }

    /// Robot `id`'s task.
    pub fn task(&self, id: u8) -> Task {
        self.tasks.iter().find(|t| t.0 == id).map_or(Task::ChaseBall, |t| t.1)
    }

    /// One tick: takes a camera frame and returns a command for each of our robots seen.
    pub fn tick(&mut self, frame: &DetectionFrame) -> Vec<WheelCommand> {
        self.world.update(frame, self.config.team, self.attack_sign);
        let robots = self.world.ours.clone();
        let commands: Vec<WheelCommand> =
            robots.iter().map(|r| self.command(r.id, r.position, r.heading)).collect();
        self.world.record_commands(commands.iter().map(|c| (c.robot_id, c.left_m_s, c.right_m_s)));
        commands
    }

    fn command(&self, id: u8, p: Vec2, heading: f32) -> WheelCommand {
        let ball = self.world.ball;
        match (self.task(id), ball) {
            (Task::Stop, _) | (Task::ChaseBall | Task::Intercept | Task::Shoot { .. }, None) => stop(id),
            (Task::Goto { target, heading: h }, _) => self.goto(id, p, heading, target, h),
            (Task::ChaseBall | Task::Intercept, Some(b)) => self.drive_to(id, p, heading, b),
            (Task::Shoot { target }, Some(b)) => self.shoot(id, p, heading, b, target),
        }
    }

    fn drive_to(&self, id: u8, from: Vec2, heading: f32, to: Vec2) -> WheelCommand {
        let c = &self.config;
        let d = to - from;
        let theta = d.y.atan2(d.x);
        let slow = (d.length() / c.slow_down_distance_m).clamp(c.min_speed_fraction, 1.0);
        let w = diff_drive::wheel_speeds(theta, heading, c.max_speed_m_s * slow);
        WheelCommand { robot_id: id, left_m_s: w.left, right_m_s: w.right, kick: None }
    }

    fn goto(&self, id: u8, p: Vec2, heading: f32, target: Vec2, target_heading: f32) -> WheelCommand {
        let c = &self.config;
        if (target - p).length() > c.arrive_distance_m {
            return self.drive_to(id, p, heading, target);
        }
        let e = wrap(target_heading - heading);
        if e.abs() <= c.arrive_heading_rad / 2.0 {
            return stop(id);
        }
        // On the spot: wheels opposite, at the turn rate the error asks for.
        let v = (c.turn_gain * e * c.half_track_m).clamp(-c.max_speed_m_s, c.max_speed_m_s);
        WheelCommand { robot_id: id, left_m_s: -v, right_m_s: v, kick: None }
    }

    fn shoot(&self, id: u8, p: Vec2, heading: f32, ball: Vec2, target: Vec2) -> WheelCommand {
        let c = &self.config;
        let aim = (target - ball).normalize_or_zero();
        let contact = c.robot_half_size_m + c.ball_radius_m;
        let behind = ball - aim * (contact + 0.05);
        let facing = Vec2::new(heading.cos(), heading.sin());
        let to_ball = ball - p;
        let lined_up = facing.dot(aim) > c.shoot_alignment_rad.cos()
            && to_ball.dot(aim) > 0.0
            && (to_ball - aim * to_ball.dot(aim)).length() < c.robot_half_size_m * 0.6;
        if !lined_up {
            return self.drive_to(id, p, heading, behind);
        }
        // Lined up behind the ball: drive through it, kicking once it is on the kicker.
        let mut cmd = self.drive_to(id, p, heading, ball + aim * 0.1);
        if to_ball.dot(facing) <= contact + 0.02 {
            cmd.kick = Some(1.0);
        }
        cmd
    }
}

fn stop(robot_id: u8) -> WheelCommand {
    WheelCommand { robot_id, left_m_s: 0.0, right_m_s: 0.0, kick: None }
}

/// Normalises an angle to (-π, π].
pub fn wrap(a: f32) -> f32 {
    use core::f32::consts::{PI, TAU};
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r <= -PI { r + TAU } else { r }
}
