//! Skills: what one robot does towards its task this tick, on top of the motion controller of
//! section 2. Each skill is a pure function of a [`Context`] (the robot, the field, the
//! controller's limits), the robot's pose and what it is after, and returns an [`Action`].
//!
//! - [`goto`]: to a pose, the target first moved to where a robot can stand.
//! - [`intercept`]: meet the moving ball at t* (section 2.3).
//! - [`shoot`]: get behind the ball and kick it at a target (section 2.3's moving targets, with
//!   section 4's kicker face).
//! - [`press`]: stand ground against a push, driving straight into it.

pub mod goto;
pub mod intercept;
pub mod press;
pub mod shoot;

use crate::{
    control::{
        avoidance::Obstacle,
        diff_drive::WheelSpeeds,
        motion::{self, Goal, MotionConfig, Pose},
    },
    filter::ball::BallFilterConfig,
    geom::{FieldGeometry, RobotModel, Vec2},
};

/// What one of our robots is doing: a skill and what it is after. Targets are in the brain's
/// frame (we attack +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Task {
    /// Drive at the ball (the default without a strategy): intercept it wherever it goes.
    ChaseBall,
    /// Drive to a pose: position (m) and heading (rad).
    Goto {
        /// Target position, m.
        target: Vec2,
        /// Target heading, rad.
        heading: f32,
    },
    /// Intercept the ball (section 2.3).
    Intercept,
    /// Drive to a pose without pushing the ball towards our goal: from the ball's upfield side
    /// (farther from our goal than the ball) the ball is an obstacle to go round.
    Cover {
        /// Target position, m.
        target: Vec2,
        /// Target heading, rad.
        heading: f32,
    },
    /// Get behind the ball and kick it towards `target`.
    Shoot {
        /// Where the kick aims, m.
        target: Vec2,
    },
    /// Stand still.
    Stop,
    /// Stand ground against a push at `toward` (a ball an opponent pushes at the robot): drive
    /// straight into it with the face towards it, without turning ([`press`]).
    Press {
        /// What the robot is braced against, m.
        toward: Vec2,
    },
}

/// Every skill's configuration; all named values with units.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SkillsConfig {
    /// [`goto`].
    pub goto: goto::GotoConfig,
    /// [`intercept`].
    pub intercept: intercept::InterceptConfig,
    /// [`shoot`].
    pub shoot: shoot::ShootConfig,
    /// [`press`].
    pub press: press::PressConfig,
}

/// What every skill needs to know besides the robot's own state.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// The motion controller's limits and gains.
    pub motion: &'a MotionConfig,
    /// Our robots' body.
    pub robot: &'a RobotModel,
    /// Half the field's extent (goal line, long wall), m.
    pub half_extent: Vec2,
    /// The ball's radius, m.
    pub ball_radius_m: f32,
    /// From the brain's send to the robot acting on the command, s.
    pub command_latency_s: f32,
    /// The field (its goals, for where a kick will go).
    pub field: &'a FieldGeometry,
    /// The ball's rolling model (the ball filter's: deceleration, wall restitution, radius).
    pub ball: &'a BallFilterConfig,
    /// Teammates a kick must not hit (the robot itself and a pass's receiver left out), brain
    /// frame, m: a ball kicked into a teammate near it comes straight back.
    pub mates: &'a [Vec2],
    /// The opponents, brain frame, m: a kick's path bounces off them (a shot into an opponent
    /// in front of their goal comes back through our half; see [`shoot::kick_end`]).
    pub opponents: &'a [Vec2],
}

impl Context<'_> {
    /// The motion controller's wheel speeds for `pose` going to `goal` past `obstacles`.
    pub fn drive(&self, pose: Pose, goal: &Goal, obstacles: &[Obstacle]) -> WheelSpeeds {
        motion::drive(self.motion, self.robot, pose, goal, obstacles, self.half_extent).wheels
    }

    /// Centre distance at which the robot's flat front face touches the ball, m.
    pub fn contact_m(&self) -> f32 {
        self.robot.half_size_m + self.ball_radius_m
    }

    /// Centre distance within which a robot's corners (its half diagonal), at any heading, can
    /// meet the ball, m: a robot turning nearer than this sweeps it.
    pub fn corner_reach_m(&self) -> f32 {
        self.robot.radius_m() + self.ball_radius_m
    }
}

/// What a skill decides for one robot this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Action {
    /// Wheel speeds wanted (before the brain's acceleration limits), m/s.
    pub wheels: WheelSpeeds,
    /// Kick strength 0..=1, if the robot is to kick now.
    pub kick: Option<f32>,
}

impl Action {
    /// Standing still, no kick.
    pub const STILL: Self = Self { wheels: WheelSpeeds { left: 0.0, right: 0.0 }, kick: None };

    /// Driving with `wheels`, no kick.
    pub fn drive(wheels: WheelSpeeds) -> Self {
        Self { wheels, kick: None }
    }
}

/// A [`Context`] for tests: the default brain's robot and motion on the RoboCup-99 field, no
/// other robots.
#[cfg(test)]
pub(crate) fn with_context<T>(f: impl FnOnce(&Context, &SkillsConfig) -> T) -> T {
    let c = crate::brain::BrainConfig::default();
    let field = FieldGeometry::ROBOCUP99;
    let cx = Context {
        motion: &c.motion,
        robot: &c.robot,
        half_extent: Vec2::new(field.half_length(), field.half_width()),
        ball_radius_m: c.world.ball.radius_m,
        command_latency_s: 0.013,
        field: &field,
        ball: &c.world.ball,
        mates: &[],
        opponents: &[],
    };
    f(&cx, &c.skills)
}
