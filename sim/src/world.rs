//! The simulated field: rapier2d stepping, the robots' firmware, the camera and the radio.

use firmware::{RobotConfig, RobotCore, drive::DriveConfig, kicker::KickerConfig};
use proto::msg::{BallDetection, DetectionFrame, RobotDetection, TeamColor};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use rapier2d::prelude::*;

use crate::{
    BallParams, CameraConfig, Field, RadioConfig, RobotParams, camera::Camera, radio::RadioChannel,
    robot::apply_drive,
};

/// Everything that configures a simulated field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Field geometry.
    pub field: Field,
    /// The ball.
    pub ball: BallParams,
    /// Every robot's physical parameters.
    pub robot: RobotParams,
    /// The camera model.
    pub camera: CameraConfig,
    /// The radio model.
    pub radio: RadioConfig,
    /// Physics steps per second; the robots' firmware runs once per step.
    pub physics_hz: f64,
    /// The firmware's failsafe timeout, µs.
    pub failsafe_timeout_us: u32,
    /// The firmware's drive configuration (every robot's).
    pub drive: DriveConfig,
    /// The firmware's kicker configuration (every robot's).
    pub kicker: KickerConfig,
    /// Seed of every random draw.
    pub seed: u64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            field: Field::ROBOCUP99,
            ball: BallParams::default(),
            robot: RobotParams::default(),
            camera: CameraConfig::default(),
            radio: RadioConfig::default(),
            physics_hz: 240.0,
            failsafe_timeout_us: firmware::failsafe::DEFAULT_TIMEOUT_US,
            drive: DriveConfig::default(),
            kicker: KickerConfig::default(),
            seed: 0,
        }
    }
}

/// Where one robot starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSetup {
    /// Team colour; its radio link id is the colour's number.
    pub team: TeamColor,
    /// Robot id within the team.
    pub id: u8,
    /// Position, m.
    pub x: f32,
    /// Position, m.
    pub y: f32,
    /// Heading, rad.
    pub heading: f32,
}

/// The starting state of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Setup {
    /// Ball position, m.
    pub ball_xy: (f32, f32),
    /// Ball velocity, m/s.
    pub ball_velocity: (f32, f32),
    /// The robots.
    pub robots: Vec<RobotSetup>,
}

/// The ball's true state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallState {
    /// Position, m.
    pub x: f32,
    /// Position, m.
    pub y: f32,
    /// Velocity, m/s.
    pub vx: f32,
    /// Velocity, m/s.
    pub vy: f32,
}

/// A robot's true state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotState {
    /// Team colour.
    pub team: TeamColor,
    /// Robot id.
    pub id: u8,
    /// Position, m.
    pub x: f32,
    /// Position, m.
    pub y: f32,
    /// Heading, rad in (-π, π].
    pub heading: f32,
    /// Velocity, m/s.
    pub vx: f32,
    /// Velocity, m/s.
    pub vy: f32,
    /// Turn rate, rad/s.
    pub omega: f32,
}

#[derive(Debug)]
struct SimRobot {
    team: TeamColor,
    id: u8,
    body: RigidBodyHandle,
    core: RobotCore,
}

/// A simulated field.
pub struct Sim {
    config: SimConfig,
    world: PhysicsWorld,
    ball: RigidBodyHandle,
    robots: Vec<SimRobot>,
    camera: Camera,
    radio: [RadioChannel; 2],
    rng: Pcg64,
    steps: u64,
}

impl core::fmt::Debug for Sim {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Sim")
            .field("t", &self.time())
            .field("robots", &self.robots.len())
            .finish_non_exhaustive()
    }
}

impl Sim {
    /// A field set up as `setup` says, at t = 0.
    pub fn new(config: SimConfig, setup: &Setup) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = (1.0 / config.physics_hz) as f32;
        for (x, y, hx, hy) in config.field.wall_boxes() {
            world.insert_collider(
                ColliderBuilder::cuboid(hx, hy).translation(Vector::new(x, y)).friction(0.2),
                None,
            );
        }
        let b = &config.ball;
        let (ball, _) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(setup.ball_xy.0, setup.ball_xy.1))
                .linvel(Vector::new(setup.ball_velocity.0, setup.ball_velocity.1))
                .ccd_enabled(true)
                .can_sleep(false),
            ColliderBuilder::ball(b.radius).mass(b.mass).restitution(b.restitution).friction(0.1),
        );
        let r = &config.robot;
        let robots = setup
            .robots
            .iter()
            .map(|s| {
                let (body, _) = world.insert(
                    RigidBodyBuilder::dynamic()
                        .translation(Vector::new(s.x, s.y))
                        .rotation(s.heading)
                        .can_sleep(false),
                    ColliderBuilder::cuboid(r.half_size, r.half_size)
                        .mass(r.mass)
                        .restitution(0.2)
                        .friction(0.3),
                );
                let core = RobotCore::new(RobotConfig {
                    robot_id: s.id,
                    team: s.team as u8,
                    failsafe_timeout_us: config.failsafe_timeout_us,
                    drive: config.drive,
                    kicker: config.kicker,
                });
                SimRobot { team: s.team, id: s.id, body, core }
            })
            .collect();
        Self {
            camera: Camera::new(config.camera),
            rng: Pcg64::seed_from_u64(config.seed),
            config,
            world,
            ball,
            robots,
            radio: Default::default(),
            steps: 0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 / self.config.physics_hz
    }

    /// Sends proto bytes on `team`'s radio channel now.
    pub fn send_radio(&mut self, team: TeamColor, bytes: &[u8]) {
        let now = self.time();
        self.radio[team as usize].send(bytes, now, &self.config.radio);
    }

    /// Advances one physics step. Returns the camera frame that reaches the host during it.
    pub fn step(&mut self) -> Option<DetectionFrame> {
        let now = self.time();
        // The firmware's free-running microsecond clock (wraps like the MCU's).
        let now_us = (self.steps as f64 * 1e6 / self.config.physics_hz) as u64 as u32;
        for (team, channel) in [TeamColor::Yellow, TeamColor::Blue].into_iter().zip(&mut self.radio) {
            let robots = &mut self.robots;
            channel.deliver_due(now, |bytes| {
                for r in robots.iter_mut().filter(|r| r.team == team) {
                    r.core.on_bytes(bytes, now_us);
                }
            });
        }
        let dt = self.world.integration_parameters.dt;
        for r in &mut self.robots {
            let out = r.core.tick(now_us);
            let body = &mut self.world.bodies[r.body];
            body.reset_forces(false);
            apply_drive(body, &self.config.robot, (out.left, out.right), dt);
        }
        self.apply_rolling_friction(dt);
        self.world.step();
        self.steps += 1;
        let now = self.time();
        if self.camera.exposes_at(now) {
            let truth = self.truth_frame();
            self.camera.expose(truth, now, &mut self.rng);
        }
        self.camera.deliver_due(now)
    }

    /// Runs until `t_s` (or for no step when already past it), discarding camera frames.
    pub fn run_until(&mut self, t_s: f64) {
        while self.time() + 1e-9 < t_s {
            self.step();
        }
    }

    fn apply_rolling_friction(&mut self, dt: f32) {
        let b = &self.config.ball;
        let body = &mut self.world.bodies[self.ball];
        body.reset_forces(false);
        let v = body.linvel();
        let speed = v.length();
        if speed <= b.rolling_deceleration * dt {
            body.set_linvel(Vector::ZERO, false);
        } else {
            body.add_force(-v / speed * (b.mass * b.rolling_deceleration), false);
        }
    }

    /// The ball's true state.
    pub fn ball(&self) -> BallState {
        let body = &self.world.bodies[self.ball];
        let (p, v) = (body.translation(), body.linvel());
        BallState { x: p.x, y: p.y, vx: v.x, vy: v.y }
    }

    /// Every robot's true state.
    pub fn robots(&self) -> impl Iterator<Item = RobotState> + '_ {
        self.robots.iter().map(|r| {
            let body = &self.world.bodies[r.body];
            let (p, v) = (body.translation(), body.linvel());
            RobotState {
                team: r.team,
                id: r.id,
                x: p.x,
                y: p.y,
                heading: body.rotation().angle(),
                vx: v.x,
                vy: v.y,
                omega: body.angvel(),
            }
        })
    }

    /// One robot's true state.
    pub fn robot(&self, team: TeamColor, id: u8) -> Option<RobotState> {
        self.robots().find(|r| r.team == team && r.id == id)
    }

    /// The firmware core of one robot (its link counters, its wheel set-points).
    pub fn robot_core(&self, team: TeamColor, id: u8) -> Option<&RobotCore> {
        self.robots.iter().find(|r| r.team == team && r.id == id).map(|r| &r.core)
    }

    fn truth_frame(&self) -> DetectionFrame {
        let mut f = DetectionFrame::empty(0, self.time());
        let b = self.ball();
        f.set_ball(BallDetection { x_m: b.x, y_m: b.y, confidence: 1.0 });
        for r in self.robots() {
            f.push_robot(RobotDetection {
                x_m: r.x,
                y_m: r.y,
                heading_rad: r.heading,
                confidence: 1.0,
                team: r.team,
                id: r.id,
                id_known: true,
                heading_known: true,
            });
        }
        f
    }
}
