//! The simulated field: rapier2d stepping, the robots' firmware, the camera and the radio.

use firmware::{RobotConfig, RobotCore, drive::DriveConfig, kicker::KickerConfig};
use proto::msg::{BallDetection, DetectionFrame, RobotDetection, TeamColor};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use rapier2d::prelude::*;

use crate::{
    BallParams, CameraConfig, FieldGeometry, RadioConfig, RobotParams,
    camera::Camera,
    hal::{self, SimRobotHw, bridge},
    radio::{RadioChannel, RadioStats},
    render::{RenderedFrame, Renderer},
    robot::{apply_drive, ball_on_kicker, covers, to_body},
};

/// Everything that configures a simulated field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// FieldGeometry geometry.
    pub field: FieldGeometry,
    /// The ball.
    pub ball: BallParams,
    /// Every robot's physical parameters.
    pub robot: RobotParams,
    /// The camera model.
    pub camera: CameraConfig,
    /// The radio model.
    pub radio: RadioConfig,
    /// Physics steps per second. At 240 Hz a 4 m/s ball moves 17 mm a step, less than its
    /// radius; the ball also has CCD on.
    pub physics_hz: f64,
    /// Control ticks per second of every robot's firmware (its own rate, as on the MCU).
    pub firmware_hz: f64,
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
            field: FieldGeometry::ROBOCUP99,
            ball: BallParams::default(),
            robot: RobotParams::default(),
            camera: CameraConfig::default(),
            radio: RadioConfig::default(),
            physics_hz: 240.0,
            firmware_hz: 1000.0,
            failsafe_timeout_us: firmware::failsafe::DEFAULT_TIMEOUT.as_micros(),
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

impl BallState {
    /// Speed, m/s.
    pub fn speed(&self) -> f32 {
        self.vx.hypot(self.vy)
    }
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

/// Something that happened on the field during a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SimEvent {
    /// A robot came into contact with the ball.
    Touch {
        /// Its team.
        team: TeamColor,
        /// Its id.
        id: u8,
        /// Sim time, s.
        t: f64,
    },
    /// Two robots came into contact (the first step their bodies touch).
    Contact {
        /// One robot: team and id (the one set up first).
        a: (TeamColor, u8),
        /// The other.
        b: (TeamColor, u8),
        /// Sim time, s.
        t: f64,
        /// The impulse between them in that step, N·s.
        impulse_n_s: f32,
    },
    /// A robot's kicker fired (the pulse's rising edge).
    Kick {
        /// Its team.
        team: TeamColor,
        /// Its id.
        id: u8,
        /// Sim time, s.
        t: f64,
    },
}

/// Rapier's speculative contacts start this far out, m: beyond a 4 m/s ball's step.
pub const PREDICTION_DISTANCE_M: f32 = 0.03;

/// Coulomb friction between the ball and the walls (the goals' too) in a step where their
/// contact is only speculative (the ball not yet at the wall), applied by the simulator itself
/// after the step from the step's normal impulse (dimensionless). Rapier's friction on such a
/// contact depended on where in a step the ball met the wall: anywhere from all of it to
/// almost none (a ball at 3.2 m/s into a long wall, 1.45 m/s along it, kept 70–99 % of its
/// along-wall speed by the step's phase alone). With the walls' restitution of 0.6 a bounce's
/// normal impulse is 1.6 m·vn, so this takes 0.15 × vn of the along-wall speed (at most a
/// third of its contact point's: then the ball rolls on the wall), as rapier did in most
/// bounces and as the host's ball filter models it. A ball at the wall (pressed on it by a
/// robot) keeps rapier's friction.
pub const BALL_WALL_FRICTION: f32 = 0.15 / 1.6;

/// Bodies touch when their surfaces are within this distance, m (the `touch` and `contact`
/// events, and [`Sim::robot_in_contact`]).
pub const TOUCH_DISTANCE_M: f32 = 0.001;

/// The simulator's random streams: each subsystem draws from its own, derived from the seed,
/// so that turning one on (rendering) or a team's sending more or less leaves every other's
/// draws as they were.
#[derive(Debug, Clone, Copy)]
enum Stream {
    Camera = 1,
    Render = 2,
    RadioYellow = 3,
    RadioBlue = 4,
}

/// Stream `which` of `seed`: a generator seeded by SplitMix64 of (seed, stream), so that each
/// stream has its own state (PCG streams that share a state and differ only in their increment
/// are correlated).
fn stream(seed: u64, which: Stream) -> Pcg64 {
    let mut z = seed ^ (which as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    Pcg64::seed_from_u64(z ^ (z >> 31))
}

/// The firmware's clock during one of its ticks.
struct FixedClock(firmware::Instant);

impl firmware::Monotonic for FixedClock {
    fn now(&self) -> firmware::Instant {
        self.0
    }
}

/// Sim time, s, as a reading of the firmware's wrapping microsecond clock.
fn firmware_instant(t_s: f64) -> firmware::Instant {
    firmware::Instant::from_micros((t_s * 1e6) as u64 as u32)
}

#[derive(Debug)]
struct SimRobot {
    team: TeamColor,
    id: u8,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    /// The firmware core on its simulated HAL.
    hw: SimRobotHw,
    kicking: bool,
    touching: bool,
}

/// A simulated field.
pub struct Sim {
    config: SimConfig,
    world: PhysicsWorld,
    ball: RigidBodyHandle,
    ball_collider: ColliderHandle,
    /// The walls whose contact with the ball was speculative in the last step (its friction
    /// taken off by [`SpeculativeWallFriction`]).
    speculative_walls: std::sync::Mutex<Vec<ColliderHandle>>,
    robots: Vec<SimRobot>,
    camera: Camera,
    radio: [RadioChannel; 2],
    /// The camera model's noise and misses.
    camera_rng: Pcg64,
    /// The renderer's pixel noise.
    render_rng: Pcg64,
    steps: u64,
    firmware_ticks: u64,
    events: Vec<SimEvent>,
    /// Pairs of robots (indices, the smaller first) in contact after the last step.
    robot_contacts: Vec<(usize, usize)>,
    renderer: Option<Renderer>,
    rendered: std::collections::VecDeque<(f64, RenderedFrame)>,
    arrived: Option<RenderedFrame>,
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
        // Speculative contacts further out than a 4 m/s ball moves in a step (17 mm at 240 Hz),
        // so that impacts are resolved before they happen rather than pushed out after.
        world.integration_parameters.normalized_prediction_distance = PREDICTION_DISTANCE_M;
        // Rapier recycles a pair's contact points while the bodies have moved less than 5 cm
        // relative to each other: a ball passing a robot's corner was pushed by the speculative
        // contact made on its way in. A collider with active hooks is never recycled, so the
        // ball has one (a hook that does nothing): every pair with the ball is worked out afresh
        // each step, the others (robots, walls) keep the saving.
        for wall in crate::field::wall_polygons(&config.field) {
            let corners: Vec<Vector> = wall.iter().map(|&(x, y)| Vector::new(x, y)).collect();
            // A validated field's pieces have area; a hull of them always exists.
            if let Some(collider) = ColliderBuilder::convex_hull(&corners) {
                world.insert_collider(collider.friction(0.2).restitution(0.6), None);
            }
        }
        let b = &config.ball;
        let (ball, ball_collider) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(setup.ball_xy.0, setup.ball_xy.1))
                .linvel(Vector::new(setup.ball_velocity.0, setup.ball_velocity.1))
                .ccd_enabled(true)
                .can_sleep(false),
            ColliderBuilder::ball(b.radius)
                .mass(b.mass)
                .restitution(b.restitution)
                .friction(0.1)
                .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS),
        );
        let r = &config.robot;
        let robots = setup
            .robots
            .iter()
            .map(|s| {
                let (body, collider) = world.insert(
                    RigidBodyBuilder::dynamic()
                        .translation(Vector::new(s.x, s.y))
                        .rotation(s.heading)
                        .can_sleep(false),
                    ColliderBuilder::cuboid(r.model.half_size_m, r.model.half_size_m)
                        .mass(r.mass)
                        .restitution(0.2)
                        .friction(0.3),
                );
                let core = RobotCore::new(RobotConfig {
                    robot_id: s.id,
                    team: s.team as u8,
                    failsafe_timeout: firmware::Duration::from_micros(config.failsafe_timeout_us),
                    drive: config.drive,
                    kicker: config.kicker,
                });
                SimRobot {
                    team: s.team,
                    id: s.id,
                    body,
                    collider,
                    hw: hal::robot(core),
                    kicking: false,
                    touching: false,
                }
            })
            .collect();
        Self {
            camera: Camera::new(config.camera),
            camera_rng: stream(config.seed, Stream::Camera),
            render_rng: stream(config.seed, Stream::Render),
            config,
            world,
            ball,
            ball_collider,
            speculative_walls: std::sync::Mutex::new(Vec::new()),
            robots,
            radio: [
                RadioChannel::new(stream(config.seed, Stream::RadioYellow)),
                RadioChannel::new(stream(config.seed, Stream::RadioBlue)),
            ],
            steps: 0,
            firmware_ticks: 0,
            events: Vec::new(),
            robot_contacts: Vec::new(),
            renderer: None,
            rendered: Default::default(),
            arrived: None,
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

    /// What `team`'s radio channel has carried (sends, losses and which were lost).
    pub fn radio_stats(&self, team: TeamColor) -> RadioStats {
        self.radio[team as usize].stats()
    }

    /// The events since the last call.
    pub fn take_events(&mut self) -> Vec<SimEvent> {
        core::mem::take(&mut self.events)
    }

    /// Advances one physics step. Returns the camera frame that reaches the host during it.
    pub fn step(&mut self) -> Option<DetectionFrame> {
        let now = self.time();
        let fw_now = firmware_instant(now);
        for (team, channel) in [TeamColor::Yellow, TeamColor::Blue].into_iter().zip(&mut self.radio) {
            let robots = &mut self.robots;
            channel.deliver_due(now, |bytes| {
                for r in robots.iter_mut().filter(|r| r.team == team) {
                    r.hw.core.on_bytes(bytes, fw_now);
                }
            });
        }
        let dt = self.world.integration_parameters.dt;
        let kick_high_s = self.run_firmware(now + f64::from(dt));
        let ball_p = self.world.bodies[self.ball].translation();
        let mut kick_dv = Vector::ZERO;
        for (r, high_s) in self.robots.iter_mut().zip(kick_high_s) {
            let body = &mut self.world.bodies[r.body];
            // Forces and torques are kept by rapier from step to step until cleared, each by its
            // own call: a torque left standing would keep turning the robot.
            body.reset_forces(false);
            body.reset_torques(false);
            let (left, right, _) = r.hw.devices();
            apply_drive(body, &self.config.robot, (bridge(left), bridge(right)), dt);
            if high_s > 0.0 {
                let (p, heading) = (body.translation(), body.rotation().angle());
                let local = to_body(p, heading, ball_p);
                if ball_on_kicker(&self.config.robot, local, self.config.ball.radius) {
                    // The solenoid pushes while energised: a full pulse gives `kick_speed_m_s`.
                    let full_s = f64::from(self.config.kicker.max_pulse.as_micros().max(1)) * 1e-6;
                    let dv = self.config.robot.model.kick_speed_m_s * (high_s / full_s) as f32;
                    kick_dv += Vector::new(heading.cos(), heading.sin()) * dv;
                }
            }
        }
        if kick_dv != Vector::ZERO {
            let ball = &mut self.world.bodies[self.ball];
            let v = ball.linvel() + kick_dv;
            ball.set_linvel(v, true);
        }
        self.apply_rolling_friction(dt);
        let hooks = SpeculativeWallFriction {
            ball: self.ball_collider,
            walls: &self.speculative_walls,
            dt: self.world.integration_parameters.dt,
        };
        self.world.step_with_events(&hooks, &());
        self.apply_wall_friction();
        self.steps += 1;
        let now = self.time();
        self.detect_touches(now);
        if self.camera.exposes_at(now) {
            if self.renderer.is_some() {
                let robots: Vec<RobotState> = self.robots().collect();
                let ball = self.ball();
                if let Some(r) = self.renderer.as_mut() {
                    let frame = r.render(&ball, &robots, &self.config, now, &mut self.render_rng);
                    self.rendered.push_back((now + self.config.camera.latency_s, frame));
                }
            }
            let truth = self.truth_frame();
            self.camera.expose(truth, now, &mut self.camera_rng);
        }
        if self.rendered.front().is_some_and(|(t, _)| *t <= now + 1e-9) {
            self.arrived = self.rendered.pop_front().map(|(_, f)| f);
        }
        self.camera.deliver_due(now)
    }

    /// Renders camera frames from now on (at the camera's rate, delivered after its latency),
    /// besides the detection frames.
    pub fn enable_rendering(&mut self, renderer: Renderer) {
        self.renderer = Some(renderer);
    }

    /// The rendered frame that reached the host during the last step, if any.
    pub fn take_rendered(&mut self) -> Option<RenderedFrame> {
        self.arrived.take()
    }

    /// Runs every robot's firmware at its own rate up to `until_s`; keeps the last motor
    /// outputs and returns, per robot, how long its kicker pin was high, s.
    fn run_firmware(&mut self, until_s: f64) -> Vec<f64> {
        let period = 1.0 / self.config.firmware_hz;
        let mut high = vec![0.0; self.robots.len()];
        loop {
            let t = self.firmware_ticks as f64 * period;
            if t >= until_s - 1e-12 {
                break;
            }
            let clock = FixedClock(firmware_instant(t));
            for (r, h) in self.robots.iter_mut().zip(&mut high) {
                // The simulated devices cannot fail.
                let _ = r.hw.poll(&clock);
                let kick = r.hw.devices().2.is_high();
                if kick {
                    *h += period;
                    if !r.kicking {
                        self.events.push(SimEvent::Kick { team: r.team, id: r.id, t });
                    }
                }
                r.kicking = kick;
            }
            self.firmware_ticks += 1;
        }
        high
    }

    /// Whether two colliders touched in the last step: the solver pushed them apart during it,
    /// or their shapes are within [`TOUCH_DISTANCE_M`] of each other now. Rapier's contact pair
    /// says only that they are near (its speculative contacts start at
    /// [`PREDICTION_DISTANCE_M`], and a recycled contact keeps the distance it was made at), so
    /// the distance is measured from the shapes; the impulse catches a fast ball that meets a
    /// robot and is gone again within one step, which the distance at the step's end misses.
    fn touching(&self, a: ColliderHandle, b: ColliderHandle) -> bool {
        let Some(pair) = self.world.contact_pair(a, b).filter(|p| p.has_any_active_contact()) else {
            return false;
        };
        if pair.total_impulse_magnitude() > 0.0 {
            return true;
        }
        let (ca, cb) = (&self.world.colliders[a], &self.world.colliders[b]);
        rapier2d::parry::query::distance(ca.position(), ca.shape(), cb.position(), cb.shape())
            .is_ok_and(|d| d.distance <= TOUCH_DISTANCE_M)
    }

    fn detect_touches(&mut self, now: f64) {
        for i in 0..self.robots.len() {
            let touching = self.touching(self.ball_collider, self.robots[i].collider);
            let r = &mut self.robots[i];
            if touching && !r.touching {
                self.events.push(SimEvent::Touch { team: r.team, id: r.id, t: now });
            }
            r.touching = touching;
        }
        let mut now_touching = Vec::new();
        for i in 0..self.robots.len() {
            for j in i + 1..self.robots.len() {
                let (a, b) = (&self.robots[i], &self.robots[j]);
                if !self.touching(a.collider, b.collider) {
                    continue;
                }
                now_touching.push((i, j));
                if !self.robot_contacts.contains(&(i, j)) {
                    let impulse_n_s = self
                        .world
                        .contact_pair(a.collider, b.collider)
                        .map_or(0.0, |p| p.total_impulse_magnitude());
                    self.events.push(SimEvent::Contact {
                        a: (a.team, a.id),
                        b: (b.team, b.id),
                        t: now,
                        impulse_n_s,
                    });
                }
            }
        }
        self.robot_contacts = now_touching;
    }

    /// Whether robot `id` of `team` is in contact with another robot.
    pub fn robot_in_contact(&self, team: TeamColor, id: u8) -> bool {
        let Some(me) = self.robots.iter().find(|r| r.team == team && r.id == id) else { return false };
        self.robots
            .iter()
            .filter(|o| o.collider != me.collider)
            .any(|o| self.touching(me.collider, o.collider))
    }

    /// Runs until `t_s` (or for no step when already past it), discarding camera frames.
    pub fn run_until(&mut self, t_s: f64) {
        while self.time() + 1e-9 < t_s {
            self.step();
        }
    }

    /// The ball's friction with the walls ([`BALL_WALL_FRICTION`]) from the normal impulse of
    /// the step just made: the impulse along the wall that slows the ball's contact point,
    /// never past rolling (a disc, I = m r² / 2: the contact point's speed along the wall is
    /// its speed less its spin times its radius, and an impulse j changes it by 3 j / m).
    fn apply_wall_friction(&mut self) {
        let r = self.config.ball.radius;
        let mut walls = self.speculative_walls.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        for wall in walls.drain(..) {
            let Some(pair) = self.world.contact_pair(self.ball_collider, wall) else { continue };
            let impulse = pair.total_impulse();
            let normal_impulse = impulse.length();
            if normal_impulse <= 0.0 {
                continue;
            }
            // The impulse on collider 1 is along -normal: turn it to the one on the ball.
            let on_ball = if pair.collider1 == self.ball_collider { -impulse } else { impulse };
            let n = on_ball / normal_impulse;
            let t = Vector::new(-n.y, n.x);
            let body = &mut self.world.bodies[self.ball];
            let (v, w, m) = (body.linvel(), body.angvel(), body.mass());
            let contact = v.dot(t) - w * r;
            let j = (BALL_WALL_FRICTION * normal_impulse).min(m * contact.abs() / 3.0) * contact.signum();
            body.set_linvel(v - t * (j / m), true);
            body.set_angvel(w + 2.0 * j / (m * r), true);
        }
    }

    fn apply_rolling_friction(&mut self, dt: f32) {
        let b = &self.config.ball;
        let body = &mut self.world.bodies[self.ball];
        body.reset_forces(false);
        body.reset_torques(false);
        let v = body.linvel();
        let speed = v.length();
        if speed <= b.rolling_deceleration * dt {
            body.set_linvel(Vector::ZERO, false);
        } else {
            body.add_force(-v / speed * (b.mass * b.rolling_deceleration), false);
        }
    }

    /// Puts the ball at `(x, y)` with velocity `(vx, vy)`.
    pub fn place_ball(&mut self, x: f32, y: f32, vx: f32, vy: f32) {
        let body = &mut self.world.bodies[self.ball];
        body.set_translation(Vector::new(x, y), true);
        body.set_linvel(Vector::new(vx, vy), true);
        body.set_angvel(0.0, true);
    }

    /// Puts a robot at a pose, at rest. Returns `false` if there is no such robot.
    pub fn place_robot(&mut self, team: TeamColor, id: u8, x: f32, y: f32, heading: f32) -> bool {
        let Some(r) = self.robots.iter().find(|r| r.team == team && r.id == id) else { return false };
        let body = &mut self.world.bodies[r.body];
        body.set_position(Pose::new(Vector::new(x, y), heading), true);
        body.set_linvel(Vector::ZERO, true);
        body.set_angvel(0.0, true);
        true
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

    /// The firmware core of one robot (its link counters, its command).
    pub fn robot_core(&self, team: TeamColor, id: u8) -> Option<&RobotCore> {
        self.robots.iter().find(|r| r.team == team && r.id == id).map(|r| &r.hw.core)
    }

    /// Whether a robot hides the ball from the camera: the line of sight from the camera (above
    /// the field centre) to the ball crosses the robot's top.
    fn ball_hidden(&self) -> bool {
        let h_cam = self.config.camera.height_m;
        let b = self.world.bodies[self.ball].translation();
        let (r_ball, h_robot) = (self.config.ball.radius, self.config.robot.model.height_m);
        if h_cam <= h_robot {
            return false;
        }
        // Where the sight line is at the height of the robots' tops.
        let p = b * ((h_cam - h_robot) / (h_cam - r_ball));
        self.robots.iter().any(|r| {
            let body = &self.world.bodies[r.body];
            covers(&self.config.robot, to_body(body.translation(), body.rotation().angle(), p))
        })
    }

    fn truth_frame(&self) -> DetectionFrame {
        let mut f = DetectionFrame::empty(0, self.time());
        if !self.ball_hidden() {
            let b = self.ball();
            f.set_ball(BallDetection { x_m: b.x, y_m: b.y, confidence: 1.0 });
        }
        for r in self.robots() {
            f.push_robot(RobotDetection::new(r.team, r.x, r.y, Some(r.id), Some(r.heading)));
        }
        f
    }
}

/// Takes rapier's friction off the ball's contacts with a wall (a fixed collider, no body)
/// while they are all speculative, and notes the wall: [`Sim`] applies the friction itself
/// after the step, the same whatever the step's phase (see [`BALL_WALL_FRICTION`]). The ball's
/// contacts with robots, and with a wall it is at, keep rapier's.
struct SpeculativeWallFriction<'a> {
    ball: ColliderHandle,
    walls: &'a std::sync::Mutex<Vec<ColliderHandle>>,
    /// The step, s.
    dt: f32,
}

/// A ball this near a wall along its way through a step keeps its speculative contacts with
/// it (the solver's impulses from robots in the same step can take it a little further), m.
const SWEEP_MARGIN_M: f32 = 0.0005;

impl SpeculativeWallFriction<'_> {
    /// Whether the ball's speculative contacts with the wall `wall` stay this step: it is within
    /// [`SWEEP_MARGIN_M`] of it, or too slow to close the gap at its own speed (the contact then
    /// acts only if a robot pushes it there), or its way through the step at its velocity comes
    /// within [`SWEEP_MARGIN_M`] of the wall. A speculative contact is linearised along the
    /// normal it had at the step's start, so a ball passing a corner (a post) tangentially was
    /// stopped and bounced by one it never reached: 3 mm off a post at 3.7 m/s, it left at
    /// 2.4 m/s the other way (`a_ball_passing_a_post_is_not_bounced_by_it` in
    /// `tests/contacts.rs`).
    fn reaches(&self, context: &ContactModificationContext, wall: ColliderHandle) -> bool {
        let (Some(ball), Some(wall)) = (context.colliders.get(self.ball), context.colliders.get(wall)) else {
            return true;
        };
        let Some(body) = ball.parent().and_then(|h| context.bodies.get(h)) else { return true };
        let Some(disc) = ball.shape().as_ball() else { return true };
        let (p, v) = (ball.position().translation, body.linvel());
        let gap = |shape: &dyn Shape| {
            rapier2d::parry::query::distance(&Pose::IDENTITY, shape, wall.position(), wall.shape())
                .map_or(0.0, |d| d.distance)
        };
        // A ball that cannot close the gap at its own speed keeps them as rapier made them (a
        // robot may push it there within the step, and rapier's contact then holds it off).
        let now = gap(&Capsule::new(p, p, disc.radius));
        now <= SWEEP_MARGIN_M
            || v.length() * self.dt < now
            || gap(&Capsule::new(p, p + v * self.dt, disc.radius)) <= SWEEP_MARGIN_M
    }
}

impl PhysicsHooks for SpeculativeWallFriction<'_> {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let wall = match (context.rigid_body1, context.rigid_body2) {
            (None, Some(_)) if context.collider2 == self.ball => context.collider1,
            (Some(_), None) if context.collider1 == self.ball => context.collider2,
            _ => return,
        };
        let speculative = matches!(&context.contacts, ModifiableContacts::Rigid(m)
            if !m.solver_contacts.is_empty() && m.solver_contacts.iter().all(|c| c.dist > 0.0));
        if !speculative {
            return;
        }
        let reaches = self.reaches(context, wall);
        if let ModifiableContacts::Rigid(m) = &mut context.contacts {
            if !reaches {
                // It does not reach the wall this step: no contact at all.
                m.solver_contacts.clear();
                return;
            }
            *m.friction = 0.0;
            self.walls.lock().unwrap_or_else(std::sync::PoisonError::into_inner).push(wall);
        }
    }
}
