//! Our simulator as a FIRASim server (`cmunited sim-server`): any FIRASim client (another
//! team's software, a learning environment, our own `cmunited firasim`) can play in it.
//!
//! Each camera frame (60 Hz) it publishes an [`Environment`] of the true state (FIRASim's is
//! exact), and it takes [`Packet`]s: wheel speeds (rad/s) and replacements. Wheel speeds reach
//! the simulated robots as a real base station would send them: packed into our radio frames,
//! through the radio model and each robot's firmware core; the simulator never takes wheel
//! speeds itself. A colour is driven from outside, or by one of the simulator's teams.
//!
//! Goals are counted and the ball put back on the centre spot by the simulator's referee,
//! yellow attacking −x as in FIRASim; there are no halves.

use std::{
    net::{SocketAddr, UdpSocket},
    time::{Duration, Instant},
};

use prost::Message;
use proto::{
    geom::FieldGeometry,
    msg::{CommandSet, TeamColor, WheelCommand},
};
use sim::{OpponentTeam, Referee, RefereeConfig, RobotParams, RobotSetup, Setup, Sim, SimConfig};

use super::{SimRadio, tournament::Side};
use crate::{
    Brain, BrainConfig,
    io::{
        firasim::{self, Environment, Packet, wire},
        radio::CommandPacker,
        ssl, udp,
    },
    runtime,
};

/// How the server steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pace {
    /// At real time: a frame every 1/60 s of the wall clock; commands taken as they come.
    RealTime,
    /// As fast as the clients answer: after each frame, the next step waits for a command
    /// packet from every colour driven from outside (at most [`LOCKSTEP_WAIT`]).
    Lockstep,
}

/// How often the SSL-vision packets carry the field's geometry, frames (as FIRASim sends its
/// geometry every 120).
pub const SSL_GEOMETRY_EVERY: u64 = 120;

/// The longest a lockstep server waits for a client's commands before it steps on without
/// them (a client that is gone or has not started).
pub const LOCKSTEP_WAIT: Duration = Duration::from_millis(500);

/// The server's set-up.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// The field (`vss3`, `vss5`).
    pub field: FieldGeometry,
    /// Robots a team.
    pub robots: u8,
    /// The team driving one colour inside the server (the other driven from outside): one of
    /// the simulator's, or a brain of ours (a strategy variant); none: both from outside.
    pub opponent: Option<(Side, TeamColor)>,
    /// Where the `Environment`s go (FIRASim's vision multicast by default).
    pub vision: SocketAddr,
    /// Where `Packet`s are taken (FIRASim's command port by default).
    pub command: SocketAddr,
    /// Also publish each frame as SSL-vision does (`SSL_WrapperPacket`, one camera, mm), here.
    pub ssl_vision: Option<SocketAddr>,
    /// Real time or lockstep.
    pub pace: Pace,
    /// Simulated seconds to run (none: until stopped).
    pub duration_s: Option<f64>,
    /// The simulator's seed.
    pub seed: u64,
}

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ServerStats {
    /// `Environment`s published.
    pub frames: u64,
    /// `Packet`s taken.
    pub packets: u64,
    /// Datagrams refused (not a `Packet`, or a command for a robot that is not there or of the
    /// simulator's own colour, or a number that is not finite).
    pub refused: u64,
    /// Goals of yellow and of blue.
    pub goals: [u32; 2],
}

/// The team inside the server.
#[derive(Debug)]
enum Inside {
    /// One of the simulator's teams.
    Sim(OpponentTeam),
    /// A brain of ours over its own radio channel.
    Brain { brain: Box<Brain>, packer: CommandPacker },
}

/// A FIRASim server over our simulator.
#[derive(Debug)]
pub struct SimServer {
    config: ServerConfig,
    sim: Sim,
    referee: Referee,
    opponent: Option<Inside>,
    packers: [CommandPacker; 2],
    vision: UdpSocket,
    commands: UdpSocket,
    buf: Vec<u8>,
    stats: ServerStats,
    /// Each outside colour's commands since the last frame.
    heard: [bool; 2],
}

/// The simulator's configuration for a FIRASim field: its VSS robots, whose firmware's full duty
/// is their no-load speed.
pub fn sim_config(field: FieldGeometry, seed: u64) -> SimConfig {
    let robot = RobotParams::VSS;
    let mut config = SimConfig { field, robot, seed, ..SimConfig::default() };
    config.drive.top_speed_mm_s = (robot.no_load_speed * 1000.0) as u16;
    config
}

/// Both teams in their own halves (yellow's at +x), facing the other goal, the ball on the spot.
fn kickoff_setup(robots: u8, field: &FieldGeometry) -> Setup {
    let robots = [TeamColor::Yellow, TeamColor::Blue]
        .into_iter()
        .flat_map(|team| {
            let s = if team == TeamColor::Yellow { 1.0 } else { -1.0 };
            (0..robots).map(move |id| RobotSetup {
                team,
                id,
                x: s * field.half_length() * 0.5,
                y: field.half_width() * (-0.6 + 0.6 * f32::from(id)),
                heading: if s > 0.0 { core::f32::consts::PI } else { 0.0 },
            })
        })
        .collect();
    Setup { ball_xy: (0.0, 0.0), ball_velocity: (0.0, 0.0), robots }
}

impl SimServer {
    /// A server as `config` says, its sockets open.
    ///
    /// # Errors
    /// A socket cannot be bound (the command port in use: named), or the team is too big.
    pub fn open(config: ServerConfig) -> Result<Self, std::io::Error> {
        if !(1..=5).contains(&config.robots) {
            return Err(std::io::Error::other(format!("{} robots a team: expected 1 to 5", config.robots)));
        }
        let sim =
            Sim::new(sim_config(config.field, config.seed), &kickoff_setup(config.robots, &config.field));
        let rules = RefereeConfig {
            half_duration_s: config.duration_s.unwrap_or(f64::MAX),
            halves: 1,
            switch_sides: false,
            yellow_starts_positive_x: false,
            ..RefereeConfig::default()
        };
        let sim_config = sim.config();
        let opponent = config.opponent.map(|(side, team)| match side {
            Side::Sim(kind) => {
                Inside::Sim(OpponentTeam::new(kind, team, config.field, RobotParams::VSS.model))
            }
            Side::Variant(variant) => {
                let mut c = BrainConfig {
                    team,
                    field: sim_config.field,
                    robot: sim_config.robot.model,
                    ..BrainConfig::default()
                };
                c.strategy.variant = variant;
                c.world.ball.radius_m = sim_config.ball.radius;
                Inside::Brain { brain: Box::new(Brain::new(c)), packer: CommandPacker::new(team as u8) }
            }
        });
        let commands = udp::receiver(config.command)?;
        commands.set_nonblocking(true)?;
        let vision = udp::sender(config.vision)?;
        Ok(Self {
            referee: Referee::new(rules),
            sim,
            opponent,
            packers: [CommandPacker::new(TeamColor::Yellow as u8), CommandPacker::new(TeamColor::Blue as u8)],
            vision,
            commands,
            buf: vec![0; 16 * 1024],
            stats: ServerStats::default(),
            heard: [false; 2],
            config,
        })
    }

    /// The address it takes commands on (its port, when it was given port 0).
    pub fn command_addr(&self) -> Option<SocketAddr> {
        self.commands.local_addr().ok()
    }

    /// What it did so far.
    pub fn stats(&self) -> ServerStats {
        self.stats
    }

    /// The colours driven from outside.
    fn outside(&self) -> impl Iterator<Item = TeamColor> + '_ {
        [TeamColor::Yellow, TeamColor::Blue]
            .into_iter()
            .filter(|t| self.config.opponent.is_none_or(|(_, inside)| inside != *t))
    }

    /// The state now as FIRASim publishes it.
    pub fn environment(&self) -> Environment {
        let b = self.sim.ball();
        let robots = |team: TeamColor| -> Vec<wire::Robot> {
            let mut list: Vec<wire::Robot> = self
                .sim
                .robots()
                .filter(|r| r.team == team)
                .map(|r| wire::Robot {
                    robot_id: u32::from(r.id),
                    x: f64::from(r.x),
                    y: f64::from(r.y),
                    orientation: f64::from(proto::geom::wrap_angle(r.heading)),
                    vx: f64::from(r.vx),
                    vy: f64::from(r.vy),
                    vorientation: f64::from(r.omega),
                })
                .collect();
            list.sort_by_key(|r| r.robot_id);
            list
        };
        let f = &self.config.field;
        let [yellow, blue] = self.referee.score();
        Environment {
            step: (self.sim.time() * 1000.0).round() as u32,
            frame: Some(wire::Frame {
                ball: Some(wire::Ball {
                    x: f64::from(b.x),
                    y: f64::from(b.y),
                    z: 0.0,
                    vx: f64::from(b.vx),
                    vy: f64::from(b.vy),
                    vz: 0.0,
                }),
                robots_yellow: robots(TeamColor::Yellow),
                robots_blue: robots(TeamColor::Blue),
            }),
            field: Some(wire::Field {
                width: f64::from(f.width),
                length: f64::from(f.length),
                goal_width: f64::from(f.goal_width),
                goal_depth: f64::from(f.goal_depth),
            }),
            goals_blue: blue,
            goals_yellow: yellow,
        }
    }

    /// The frame as SSL-vision publishes it: camera 0 seeing everything exactly, in mm, at the
    /// simulated time; the field's geometry every [`SSL_GEOMETRY_EVERY`] frames.
    pub fn ssl_packet(&self, env: &Environment) -> ssl::wire::WrapperPacket {
        let mm = |m: f64| (m * 1000.0) as f32;
        let robots = |list: &[wire::Robot]| -> Vec<ssl::wire::DetectionRobot> {
            list.iter()
                .map(|r| ssl::wire::DetectionRobot {
                    confidence: 1.0,
                    robot_id: Some(r.robot_id),
                    x: mm(r.x),
                    y: mm(r.y),
                    orientation: Some(r.orientation as f32),
                    pixel_x: 0.0,
                    pixel_y: 0.0,
                })
                .collect()
        };
        let frame = env.frame.clone().unwrap_or_default();
        let t = self.sim.time();
        let detection = ssl::wire::DetectionFrame {
            frame_number: self.stats.frames as u32,
            t_capture: t,
            t_sent: t,
            camera_id: 0,
            balls: frame
                .ball
                .iter()
                .map(|b| ssl::wire::DetectionBall {
                    confidence: 1.0,
                    x: mm(b.x),
                    y: mm(b.y),
                    pixel_x: 0.0,
                    pixel_y: 0.0,
                })
                .collect(),
            robots_yellow: robots(&frame.robots_yellow),
            robots_blue: robots(&frame.robots_blue),
        };
        let f = &self.config.field;
        let mm_i = |m: f32| (m * 1000.0).round() as i32;
        let geometry =
            self.stats.frames.is_multiple_of(SSL_GEOMETRY_EVERY).then(|| ssl::wire::GeometryData {
                field: ssl::wire::GeometryFieldSize {
                    field_length: mm_i(f.length),
                    field_width: mm_i(f.width),
                    goal_width: mm_i(f.goal_width),
                    goal_depth: mm_i(f.goal_depth),
                    boundary_width: mm_i(f.wall_thickness),
                },
            });
        ssl::wire::WrapperPacket { detection: Some(detection), geometry }
    }

    /// Takes one datagram: a `Packet`'s commands for a colour driven from outside go over that
    /// colour's radio; its replacement places the ball and robots. A bad one is refused whole.
    fn take(&mut self, bytes: &[u8]) -> Result<(), String> {
        let packet = Packet::decode(bytes).map_err(|e| format!("not a FIRASim Packet: {e}"))?;
        let mut sets = [CommandSet::empty(self.sim.time()), CommandSet::empty(self.sim.time())];
        if let Some(cmd) = &packet.cmd {
            for c in &cmd.robot_commands {
                let team = if c.yellowteam { TeamColor::Yellow } else { TeamColor::Blue };
                if !self.outside().any(|t| t == team) {
                    return Err(format!("a command for {team:?}, which the simulator's team drives"));
                }
                let id = u8::try_from(c.id).ok().filter(|id| *id < self.config.robots);
                let id = id
                    .ok_or_else(|| format!("{team:?} robot {}: the team has {}", c.id, self.config.robots))?;
                let r = f64::from(firasim::WHEEL_RADIUS_M);
                let (left, right) = ((c.wheel_left * r) as f32, (c.wheel_right * r) as f32);
                if !(left.is_finite() && right.is_finite()) {
                    return Err(format!("{team:?} robot {id}: a wheel speed that is not finite"));
                }
                if !sets[team as usize].push(WheelCommand::new(id, left, right, None)) {
                    return Err(format!("more than {} commands for {team:?}", proto::msg::MAX_COMMANDS));
                }
            }
        }
        if let Some(replace) = &packet.replace {
            self.replace(replace)?;
        }
        for team in [TeamColor::Yellow, TeamColor::Blue] {
            let set = &sets[team as usize];
            if !set.commands().is_empty() {
                let packed = self.packers[team as usize].pack(set);
                self.sim.send_radio(team, &packed.bytes);
                self.heard[team as usize] = true;
            }
        }
        Ok(())
    }

    /// Places the ball and robots as a `Replacement` says (robot orientations in degrees, as
    /// FIRASim reads them). Every place is checked first: one off the field, or a robot that is
    /// not there, refuses the whole replacement and nothing moves. (`turnon` is not played: a
    /// robot cannot be taken off our field.)
    fn replace(&mut self, replace: &wire::Replacement) -> Result<(), String> {
        let f = self.config.field;
        let on_field = |x: f64, y: f64| {
            x.is_finite()
                && y.is_finite()
                && x.abs() <= f64::from(f.half_length())
                && y.abs() <= f64::from(f.half_width())
        };
        if let Some(b) = &replace.ball
            && !(on_field(b.x, b.y) && b.vx.is_finite() && b.vy.is_finite())
        {
            return Err(format!("a ball replaced at ({}, {}), off the field", b.x, b.y));
        }
        let mut robots = Vec::new();
        for r in &replace.robots {
            let Some(p) = &r.position else { continue };
            let team = if r.yellowteam { TeamColor::Yellow } else { TeamColor::Blue };
            if !(on_field(p.x, p.y) && p.orientation.is_finite()) {
                return Err(format!(
                    "{team:?} robot {} replaced at ({}, {}), off the field",
                    p.robot_id, p.x, p.y
                ));
            }
            let id = u8::try_from(p.robot_id).ok().filter(|id| self.sim.robot(team, *id).is_some());
            let id = id.ok_or_else(|| format!("{team:?} robot {}: not on the field", p.robot_id))?;
            robots.push((team, id, p.x as f32, p.y as f32, p.orientation.to_radians() as f32));
        }
        if let Some(b) = &replace.ball {
            self.sim.place_ball(b.x as f32, b.y as f32, b.vx as f32, b.vy as f32);
        }
        for (team, id, x, y, heading) in robots {
            self.sim.place_robot(team, id, x, y, heading);
        }
        Ok(())
    }

    /// Takes every datagram waiting; `wait`: until each colour driven from outside has sent
    /// commands since the last frame, or that long.
    fn receive(&mut self, wait: Option<Duration>) {
        let until = wait.map(|w| Instant::now() + w);
        loop {
            match self.commands.recv(&mut self.buf) {
                Ok(n) => {
                    let bytes = self.buf[..n].to_vec();
                    match self.take(&bytes) {
                        Ok(()) => self.stats.packets += 1,
                        Err(e) => {
                            if self.stats.refused == 0 {
                                tracing::warn!(
                                    "sim-server: a datagram refused ({e}); more are told with -vv"
                                );
                            } else {
                                tracing::debug!("sim-server: a datagram refused ({e})");
                            }
                            self.stats.refused += 1;
                        }
                    }
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                    let all = self.outside().all(|t| self.heard[t as usize]);
                    match until {
                        Some(u) if !all && Instant::now() < u => {
                            std::thread::sleep(Duration::from_micros(100))
                        }
                        _ => return,
                    }
                }
                Err(e) => {
                    tracing::warn!("sim-server: {e}");
                    return;
                }
            }
        }
    }

    /// Steps to the next camera frame: the simulator's team (if any) ticks on its detections,
    /// the referee counts goals, and the frame's `Environment` is published.
    ///
    /// # Errors
    /// The `Environment` could not be sent.
    pub fn frame(&mut self) -> Result<(), std::io::Error> {
        let wait = (self.config.pace == Pace::Lockstep && self.stats.frames > 0).then_some(LOCKSTEP_WAIT);
        self.receive(wait);
        self.heard = [false; 2];
        loop {
            let detections = self.sim.step();
            self.referee.step(&mut self.sim);
            if let Some(frame) = detections {
                match &mut self.opponent {
                    Some(Inside::Sim(opp)) => {
                        let sign = self.referee.attack_sign(opp.team());
                        let bytes = opp.tick(&frame, sign);
                        self.sim.send_radio(opp.team(), &bytes);
                    }
                    Some(Inside::Brain { brain, packer }) => {
                        let team = brain.config().team;
                        let r = &self.referee;
                        let game =
                            super::game_state(r.finished(), r.attack_sign(TeamColor::Yellow), r.score());
                        let now = Some(self.sim.time());
                        let mut radio = SimRadio { sim: &mut self.sim, team, packer };
                        // The simulator's radio cannot fail.
                        let _ = runtime::cycle(brain, &frame, now, &game, &mut radio);
                    }
                    None => {}
                }
                break;
            }
        }
        let env = self.environment();
        self.vision.send_to(&env.encode_to_vec(), self.config.vision)?;
        if let Some(to) = self.config.ssl_vision {
            self.vision.send_to(&self.ssl_packet(&env).encode_to_vec(), to)?;
        }
        self.stats.frames += 1;
        self.stats.goals = self.referee.score();
        Ok(())
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Runs until the duration is over or `stop` is set, at the configured pace.
    ///
    /// # Errors
    /// An `Environment` could not be sent.
    pub fn run(&mut self, stop: &std::sync::atomic::AtomicBool) -> Result<ServerStats, std::io::Error> {
        let started = Instant::now();
        while !stop.load(std::sync::atomic::Ordering::Relaxed) && !self.referee.finished() {
            self.frame()?;
            if self.config.pace == Pace::RealTime {
                let ahead = self.sim.time() - started.elapsed().as_secs_f64();
                if ahead > 0.0 {
                    std::thread::sleep(Duration::from_secs_f64(ahead));
                }
            }
        }
        Ok(self.stats)
    }
}
