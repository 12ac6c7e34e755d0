//! FIRASim, the IEEE Very Small Size league's simulator: its protobuf messages, what they mean
//! in our units, and the UDP links of a client (our brain playing in FIRASim) and of a server
//! (our simulator speaking FIRASim, [`crate::simulation::sim_server`]).
//!
//! The messages are FIRASim's proto3 files (package `fira_message` and
//! `fira_message.sim_to_ref`: `common.proto`, `command.proto`, `replacement.proto`,
//! `packet.proto`, as in VSSSLeague/FIRASim and its clients), written here as prost derives from
//! their field numbers: no `protoc`, no build script.
//!
//! FIRASim's frame is ours: metres, origin at the field's centre, angles in radians
//! counter-clockwise from +x. Yellow defends +x and attacks −x (its goal at +x is coloured
//! yellow; a ball past +x is a goal for blue). Two units differ: wheel speeds in [`Command`] are
//! the wheels' angular speeds, rad/s (a surface speed over [`WHEEL_RADIUS_M`]), and a
//! [`RobotReplacement`]'s orientation is in **degrees**.

use std::net::{SocketAddr, UdpSocket};

use proto::{
    geom::FieldGeometry,
    msg::{BallDetection, CommandSet, DetectionFrame, GameState, RobotDetection, TeamColor},
};

use super::{
    camera::SourceError,
    sink::{CommandSink, SinkError, SinkReport},
    source::DetectionSource,
    udp::{Datagrams, sender},
};

/// Where FIRASim publishes its [`Environment`] by default (its `VisionMulticastAddr` and
/// `VisionMulticastPort`).
pub const VISION_ADDR: &str = "224.0.0.1:10002";

/// Where FIRASim takes [`Packet`]s by default (its `CommandListenPort`; one port for both teams,
/// [`Command::yellowteam`] says whose robot).
pub const COMMAND_ADDR: &str = "127.0.0.1:20011";

/// The radius of FIRASim's VSS robot's wheels, m (robocin/FIRASim `config/Parsian.ini`,
/// `WheelRadius`; rSoccer's client divides by the same 0.026).
pub const WHEEL_RADIUS_M: f32 = 0.026;

/// FIRASim's protobuf messages.
pub mod wire {
    /// `fira_message.Ball`: m and m/s.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct Ball {
        /// m.
        #[prost(double, tag = "1")]
        pub x: f64,
        /// m.
        #[prost(double, tag = "2")]
        pub y: f64,
        /// m.
        #[prost(double, tag = "3")]
        pub z: f64,
        /// m/s.
        #[prost(double, tag = "4")]
        pub vx: f64,
        /// m/s.
        #[prost(double, tag = "5")]
        pub vy: f64,
        /// m/s.
        #[prost(double, tag = "6")]
        pub vz: f64,
    }

    /// `fira_message.Robot`: m, rad, m/s, rad/s (in a replacement, `orientation` is degrees).
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct Robot {
        /// 0-based within its team.
        #[prost(uint32, tag = "1")]
        pub robot_id: u32,
        /// m.
        #[prost(double, tag = "2")]
        pub x: f64,
        /// m.
        #[prost(double, tag = "3")]
        pub y: f64,
        /// rad, counter-clockwise from +x (degrees in a [`super::RobotReplacement`]).
        #[prost(double, tag = "4")]
        pub orientation: f64,
        /// m/s.
        #[prost(double, tag = "5")]
        pub vx: f64,
        /// m/s.
        #[prost(double, tag = "6")]
        pub vy: f64,
        /// rad/s.
        #[prost(double, tag = "7")]
        pub vorientation: f64,
    }

    /// `fira_message.Field`, m.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct Field {
        /// Wall to wall.
        #[prost(double, tag = "1")]
        pub width: f64,
        /// Goal line to goal line.
        #[prost(double, tag = "2")]
        pub length: f64,
        /// The goal's mouth.
        #[prost(double, tag = "3")]
        pub goal_width: f64,
        /// The goal's depth behind its line.
        #[prost(double, tag = "4")]
        pub goal_depth: f64,
    }

    /// `fira_message.Frame`: the ball and both teams' robots.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Frame {
        /// The ball.
        #[prost(message, optional, tag = "1")]
        pub ball: Option<Ball>,
        /// Yellow's robots.
        #[prost(message, repeated, tag = "2")]
        pub robots_yellow: Vec<Robot>,
        /// Blue's robots.
        #[prost(message, repeated, tag = "3")]
        pub robots_blue: Vec<Robot>,
    }

    /// `fira_message.sim_to_ref.Command`: one robot's wheel speeds, rad/s.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct Command {
        /// The robot, 0-based within its team.
        #[prost(uint32, tag = "1")]
        pub id: u32,
        /// Whose robot: yellow's (or blue's).
        #[prost(bool, tag = "2")]
        pub yellowteam: bool,
        /// Left wheel, rad/s, positive forward.
        #[prost(double, tag = "6")]
        pub wheel_left: f64,
        /// Right wheel, rad/s, positive forward.
        #[prost(double, tag = "7")]
        pub wheel_right: f64,
    }

    /// `fira_message.sim_to_ref.Commands`.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Commands {
        /// One a robot.
        #[prost(message, repeated, tag = "1")]
        pub robot_commands: Vec<Command>,
    }

    /// `fira_message.sim_to_ref.RobotReplacement`: a robot put at a pose (its orientation in
    /// degrees), and on or off.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct RobotReplacement {
        /// Its id, place and orientation (degrees).
        #[prost(message, optional, tag = "1")]
        pub position: Option<Robot>,
        /// Whose robot.
        #[prost(bool, tag = "5")]
        pub yellowteam: bool,
        /// On the field (or taken off).
        #[prost(bool, tag = "6")]
        pub turnon: bool,
    }

    /// `fira_message.sim_to_ref.BallReplacement`: m, m/s.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct BallReplacement {
        /// m.
        #[prost(double, tag = "1")]
        pub x: f64,
        /// m.
        #[prost(double, tag = "2")]
        pub y: f64,
        /// m/s.
        #[prost(double, tag = "3")]
        pub vx: f64,
        /// m/s.
        #[prost(double, tag = "4")]
        pub vy: f64,
    }

    /// `fira_message.sim_to_ref.Replacement`.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Replacement {
        /// The ball, if it is to be placed.
        #[prost(message, optional, tag = "1")]
        pub ball: Option<BallReplacement>,
        /// Robots to place.
        #[prost(message, repeated, tag = "2")]
        pub robots: Vec<RobotReplacement>,
    }

    /// `fira_message.sim_to_ref.Packet`: what a client sends to the command port.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Packet {
        /// Wheel speeds.
        #[prost(message, optional, tag = "1")]
        pub cmd: Option<Commands>,
        /// Places for the ball and robots.
        #[prost(message, optional, tag = "2")]
        pub replace: Option<Replacement>,
    }

    /// `fira_message.sim_to_ref.Environment`: what FIRASim publishes each step.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Environment {
        /// Simulated time, ms.
        #[prost(uint32, tag = "1")]
        pub step: u32,
        /// The ball and the robots.
        #[prost(message, optional, tag = "2")]
        pub frame: Option<Frame>,
        /// The field.
        #[prost(message, optional, tag = "3")]
        pub field: Option<Field>,
        /// Blue's goals.
        #[prost(uint32, tag = "4")]
        pub goals_blue: u32,
        /// Yellow's goals.
        #[prost(uint32, tag = "5")]
        pub goals_yellow: u32,
    }
}

pub use wire::{Command, Commands, Environment, Packet, RobotReplacement};

/// Why an [`Environment`] made no detection frame.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refused {
    /// The datagram is no `Environment`.
    #[error("not a FIRASim Environment: {0}")]
    NotEnvironment(String),
    /// It holds no frame.
    #[error("an Environment without a frame")]
    NoFrame,
    /// A number that is not finite.
    #[error("a {0} that is not a finite number")]
    NotFinite(&'static str),
    /// A robot id the team does not have.
    #[error("{team:?} robot id {id}: the team has ids 0 to {}", most - 1)]
    UnknownId {
        /// Its team.
        team: TeamColor,
        /// The id.
        id: u32,
        /// Robots a team has.
        most: u8,
    },
    /// More robots of a team than it has.
    #[error("{count} {team:?} robots: the team has {most}")]
    TooMany {
        /// The team.
        team: TeamColor,
        /// How many came.
        count: usize,
        /// How many it has.
        most: u8,
    },
    /// Something far outside the field.
    #[error("a {what} at ({x:.2}, {y:.2}) m, outside the field")]
    Outside {
        /// The ball or a robot.
        what: &'static str,
        /// m.
        x: f64,
        /// m.
        y: f64,
    },
}

/// How far outside the field's walls (and goals) a position may be before the frame is
/// refused, m: FIRASim's field margin is 0.3 m; nothing real lies beyond it.
pub const OUTSIDE_MARGIN_M: f64 = 0.3;

/// The detections in a FIRASim `Environment` on `field`, for teams of `robots` each (the time
/// its `step`, s of simulated time; every object seen with confidence 1, FIRASim's being
/// exact). The game state's side: yellow attacks −x.
///
/// # Errors
/// No frame, a number that is not finite, an unknown robot id, more robots than a team has, or
/// anything far outside the field: the whole frame is refused (never a command from it).
pub fn detections(env: &Environment, field: &FieldGeometry, robots: u8) -> Result<DetectionFrame, Refused> {
    let frame = env.frame.as_ref().ok_or(Refused::NoFrame)?;
    let (hx, hy) = (
        f64::from(field.half_length() + field.goal_depth) + OUTSIDE_MARGIN_M,
        f64::from(field.half_width()) + OUTSIDE_MARGIN_M,
    );
    let place = |what: &'static str, x: f64, y: f64| {
        if !(x.is_finite() && y.is_finite()) {
            return Err(Refused::NotFinite(what));
        }
        if x.abs() > hx || y.abs() > hy {
            return Err(Refused::Outside { what, x, y });
        }
        Ok((x as f32, y as f32))
    };
    let t_s = f64::from(env.step) / 1000.0;
    let mut out = DetectionFrame::empty(env.step, t_s);
    if let Some(ball) = &frame.ball {
        let (x, y) = place("ball", ball.x, ball.y)?;
        out.ball_seen = 1;
        out.ball = BallDetection { x_m: x, y_m: y, confidence: 1.0 };
    }
    for (team, list) in [(TeamColor::Yellow, &frame.robots_yellow), (TeamColor::Blue, &frame.robots_blue)] {
        if list.len() > usize::from(robots) {
            return Err(Refused::TooMany { team, count: list.len(), most: robots });
        }
        for r in list {
            if r.robot_id >= u32::from(robots) {
                return Err(Refused::UnknownId { team, id: r.robot_id, most: robots });
            }
            let (x, y) = place("robot", r.x, r.y)?;
            if !r.orientation.is_finite() {
                return Err(Refused::NotFinite("robot orientation"));
            }
            let id = Some(r.robot_id as u8);
            let heading = proto::geom::wrap_angle(r.orientation as f32);
            if !out.push_robot(RobotDetection::new(team, x, y, id, Some(heading))) {
                return Err(Refused::TooMany { team, count: list.len(), most: robots });
            }
        }
    }
    Ok(out)
}

/// The game as FIRASim has it (no referee: running), yellow attacking −x, with its score.
pub fn game(env: &Environment) -> GameState {
    GameState {
        goals_yellow: u16::try_from(env.goals_yellow).unwrap_or(u16::MAX),
        goals_blue: u16::try_from(env.goals_blue).unwrap_or(u16::MAX),
        ..GameState::new(proto::msg::GameCommand::Running, -1.0)
    }
}

/// One tick's commands of `team` as FIRASim's: each wheel's surface speed over `wheel_radius_m`,
/// rad/s. A kick has no place in FIRASim's command (its robots have no kicker) and is dropped; a
/// command that is not finite is dropped too (FIRASim would refuse it).
pub fn commands(set: &CommandSet, team: TeamColor, wheel_radius_m: f32) -> Commands {
    let robot_commands = set
        .commands()
        .iter()
        .filter(|c| c.left_m_s.is_finite() && c.right_m_s.is_finite())
        .map(|c| Command {
            id: u32::from(c.robot_id),
            yellowteam: team == TeamColor::Yellow,
            wheel_left: f64::from(c.left_m_s / wheel_radius_m),
            wheel_right: f64::from(c.right_m_s / wheel_radius_m),
        })
        .collect();
    Commands { robot_commands }
}

/// What a [`FiraVision`] refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct VisionStats {
    /// Environments made into detection frames.
    pub frames: u64,
    /// Datagrams refused (not an `Environment`, or one whose frame was bad).
    pub refused: u64,
}

/// FIRASim's `Environment` as our detection source: each datagram a frame; one that is no
/// `Environment` or holds a bad frame is dropped and counted (with a warning the first time
/// and a detail each time), never a tick of the brain.
#[derive(Debug)]
pub struct FiraVision {
    datagrams: Datagrams,
    field: FieldGeometry,
    robots: u8,
    frames: u64,
    /// The game state of the last good `Environment`, shared with its [`Scoreboard`]s.
    last_game: std::rc::Rc<std::cell::Cell<GameState>>,
    /// FIRASim's field was found other than ours (told once).
    field_differs: bool,
}

/// FIRASim's score as a game source (without a referee): running throughout, yellow
/// attacking −x, the goals as the last `Environment` that reached its [`FiraVision`] says.
#[derive(Debug, Clone)]
pub struct Scoreboard(std::rc::Rc<std::cell::Cell<GameState>>);

impl super::referee::GameSource for Scoreboard {
    fn game(&mut self) -> GameState {
        self.0.get()
    }
}

/// Whether FIRASim's `field` is not `ours` (by more than a centimetre anywhere).
pub fn field_differs(field: &wire::Field, ours: &FieldGeometry) -> bool {
    [
        (field.length, ours.length),
        (field.width, ours.width),
        (field.goal_width, ours.goal_width),
        (field.goal_depth, ours.goal_depth),
    ]
    .iter()
    .any(|&(theirs, ours)| (theirs - f64::from(ours)).abs() > 0.01)
}

impl FiraVision {
    /// Listening on `addr` for a field `field` with teams of `robots`.
    ///
    /// # Errors
    /// The address cannot be bound (named).
    pub fn open(addr: SocketAddr, field: FieldGeometry, robots: u8) -> Result<Self, SourceError> {
        Ok(Self {
            datagrams: Datagrams::open(addr, "FIRASim vision")?,
            field,
            robots,
            frames: 0,
            last_game: std::rc::Rc::new(std::cell::Cell::new(game(&Environment::default()))),
            field_differs: false,
        })
    }

    /// Ends the source (`Ok(None)`) once `stop` is set (Ctrl-C), checked while it waits.
    pub fn with_stop(mut self, stop: std::sync::Arc<std::sync::atomic::AtomicBool>) -> Self {
        self.datagrams = self.datagrams.with_stop(stop);
        self
    }

    /// What it took and refused so far.
    pub fn stats(&self) -> VisionStats {
        VisionStats { frames: self.frames, refused: self.datagrams.refused }
    }

    /// The game state of the last good `Environment` (its score).
    pub fn game(&self) -> GameState {
        self.last_game.get()
    }

    /// A game source that follows the score of the `Environment`s this source takes.
    pub fn scoreboard(&self) -> Scoreboard {
        Scoreboard(self.last_game.clone())
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.datagrams.local_addr()
    }

    /// Tells once that FIRASim's field is not ours.
    fn compare_field(&mut self, f: &wire::Field) {
        if self.field_differs || !field_differs(f, &self.field) {
            return;
        }
        self.field_differs = true;
        let ours = &self.field;
        tracing::warn!(
            "FIRASim's field is {:.3} x {:.3} m, goals {:.3} x {:.3} m; we play on {:.3} x {:.3} m, goals {:.3} x {:.3} m (--preset)",
            f.length,
            f.width,
            f.goal_width,
            f.goal_depth,
            ours.length,
            ours.width,
            ours.goal_width,
            ours.goal_depth
        );
    }
}

impl DetectionSource for FiraVision {
    fn next_detections(&mut self) -> Result<Option<DetectionFrame>, SourceError> {
        use prost::Message;
        loop {
            let Some(bytes) = self.datagrams.wait()? else { return Ok(None) };
            let env = Environment::decode(bytes).map_err(|e| Refused::NotEnvironment(e.to_string()));
            if let Ok(Some(f)) = env.as_ref().map(|e| e.field) {
                self.compare_field(&f);
            }
            match env.and_then(|env| Ok((detections(&env, &self.field, self.robots)?, game(&env)))) {
                Ok((frame, game)) => {
                    self.frames += 1;
                    self.last_game.set(game);
                    return Ok(Some(frame));
                }
                Err(e) => self.datagrams.refuse(&e),
            }
        }
    }
}

/// Our commands to FIRASim: each tick's wheel speeds of `team` as a `Packet` to its command
/// port.
#[derive(Debug)]
pub struct FiraCommands {
    socket: UdpSocket,
    to: SocketAddr,
    team: TeamColor,
    wheel_radius_m: f32,
    buf: Vec<u8>,
}

impl FiraCommands {
    /// Sending `team`'s commands to `to`, wheels of radius `wheel_radius_m`.
    ///
    /// # Errors
    /// No socket could be made.
    pub fn open(to: SocketAddr, team: TeamColor, wheel_radius_m: f32) -> Result<Self, SinkError> {
        let socket = sender(to)
            .map_err(|e| SinkError::Link { link: format!("FIRASim commands {to}"), reason: e.to_string() })?;
        Ok(Self { socket, to, team, wheel_radius_m, buf: Vec::with_capacity(512) })
    }
}

impl CommandSink for FiraCommands {
    fn send(&mut self, set: &CommandSet) -> Result<SinkReport, SinkError> {
        use prost::Message;
        let packet = Packet { cmd: Some(commands(set, self.team, self.wheel_radius_m)), replace: None };
        self.buf.clear();
        packet.encode(&mut self.buf).map_err(|e| SinkError::Link {
            link: format!("FIRASim commands {}", self.to),
            reason: e.to_string(),
        })?;
        self.socket.send_to(&self.buf, self.to).map_err(|e| SinkError::Link {
            link: format!("FIRASim commands {}", self.to),
            reason: e.to_string(),
        })?;
        let mut report = SinkReport::default();
        for c in set.commands() {
            if !(c.left_m_s.is_finite() && c.right_m_s.is_finite()) {
                let _ = report.rejected.push(c.robot_id);
            }
        }
        Ok(report)
    }
}

#[cfg(test)]
mod tests {
    use prost::Message;

    use super::*;

    /// A `Command` encoded by hand from command.proto's field numbers: id = 1 (varint),
    /// yellowteam = 2 (varint), wheel_left = 6 and wheel_right = 7 (fixed64 doubles).
    fn golden_command() -> Vec<u8> {
        let mut b = vec![0x08, 3, 0x10, 1, 0x31];
        b.extend(12.5f64.to_le_bytes());
        b.push(0x39);
        b.extend((-4.0f64).to_le_bytes());
        b
    }

    #[test]
    fn a_command_encodes_to_the_bytes_of_its_field_numbers_and_back() {
        let c = Command { id: 3, yellowteam: true, wheel_left: 12.5, wheel_right: -4.0 };
        assert_eq!(c.encode_to_vec(), golden_command());
        assert_eq!(Command::decode(&golden_command()[..]).expect("decode"), c);
        // A packet: cmd = 1 holding robot_commands = 1.
        let packet = Packet { cmd: Some(Commands { robot_commands: vec![c] }), replace: None };
        let inner = golden_command();
        let mut want = vec![0x0A, (inner.len() + 2) as u8, 0x0A, inner.len() as u8];
        want.extend(&inner);
        assert_eq!(packet.encode_to_vec(), want);
    }

    #[test]
    fn a_replacement_encodes_to_the_bytes_of_its_field_numbers_and_back() {
        // Replacement{ball = 1: {x = 1: 0.5, y = 2: -0.25}, robots = 2: [{position = 1:
        // {robot_id = 1: 2, x = 2: 0.1, y = 3: 0.2, orientation = 4: 90}, yellowteam = 5,
        // turnon = 6}]}; proto3 leaves zeros out.
        let double = |tag: u8, v: f64| -> Vec<u8> { [vec![tag], v.to_le_bytes().to_vec()].concat() };
        let ball = [double(0x09, 0.5), double(0x11, -0.25)].concat();
        let robot = [vec![0x08, 2], double(0x11, 0.1), double(0x19, 0.2), double(0x21, 90.0)].concat();
        let replacement = [vec![0x0A, robot.len() as u8], robot, vec![0x28, 1, 0x30, 1]].concat();
        let golden =
            [vec![0x0A, ball.len() as u8], ball, vec![0x12, replacement.len() as u8], replacement].concat();
        let r = wire::Replacement {
            ball: Some(wire::BallReplacement { x: 0.5, y: -0.25, vx: 0.0, vy: 0.0 }),
            robots: vec![RobotReplacement {
                position: Some(wire::Robot {
                    robot_id: 2,
                    x: 0.1,
                    y: 0.2,
                    orientation: 90.0,
                    ..Default::default()
                }),
                yellowteam: true,
                turnon: true,
            }],
        };
        assert_eq!(r.encode_to_vec(), golden);
        assert_eq!(wire::Replacement::decode(&golden[..]).expect("decode"), r);
    }

    #[test]
    fn an_environment_built_by_hand_decodes_field_by_field_and_unknown_fields_are_skipped() {
        // Environment{step = 1: 1500, frame = 2: {ball = 1: {x = 1: 0.25, y = 2: -0.1},
        // robots_yellow = 2: [{robot_id = 1: 2, x = 2: 0.5, orientation = 4: 1.0}]},
        // goals_blue = 4: 1, goals_yellow = 5: 3}, with an unknown field 9 (varint) and an
        // unknown field 10 (length-delimited) in between, as a newer FIRASim may send.
        let double = |tag: u8, v: f64| -> Vec<u8> { [vec![tag], v.to_le_bytes().to_vec()].concat() };
        let ball = [double(0x09, 0.25), double(0x11, -0.1)].concat();
        let robot = [vec![0x08, 2], double(0x11, 0.5), double(0x21, 1.0)].concat();
        let frame = [vec![0x0A, ball.len() as u8], ball, vec![0x12, robot.len() as u8], robot].concat();
        let mut bytes = vec![0x08, 0xDC, 0x0B]; // 1500 as a varint
        bytes.extend([0x48, 7]); // field 9, varint: unknown
        bytes.extend([0x52, 2, 0xAA, 0xBB]); // field 10, 2 bytes: unknown
        bytes.extend([0x12, frame.len() as u8]);
        bytes.extend(frame);
        bytes.extend([0x20, 1, 0x28, 3]);
        let env = Environment::decode(&bytes[..]).expect("decode");
        assert_eq!((env.step, env.goals_blue, env.goals_yellow), (1500, 1, 3));
        let f = env.frame.as_ref().expect("a frame");
        assert_eq!(f.ball, Some(wire::Ball { x: 0.25, y: -0.1, ..Default::default() }));
        assert_eq!(f.robots_yellow.len(), 1);
        assert_eq!(
            (f.robots_yellow[0].robot_id, f.robots_yellow[0].x, f.robots_yellow[0].orientation),
            (2, 0.5, 1.0)
        );
        assert!(f.robots_blue.is_empty());
        // Ours: the time in s, the ball and the robot where FIRASim puts them.
        let d = detections(&env, &FieldGeometry::VSS3, 3).expect("a frame");
        assert_eq!((d.t_capture_s, d.frame_number, d.ball_seen), (1.5, 1500, 1));
        assert!((d.ball.x_m - 0.25).abs() < 1e-6 && (d.ball.y_m + 0.1).abs() < 1e-6);
        let r = d.robots()[0];
        assert_eq!((r.team(), r.id()), (Some(TeamColor::Yellow), Some(2)));
        assert!(r.heading().is_some_and(|h| (h - 1.0).abs() < 1e-5), "{r:?}");
        let g = game(&env);
        assert_eq!((g.goals_yellow, g.goals_blue, g.yellow_attacks), (3, 1, -1));
    }

    #[test]
    fn bad_environments_are_refused_whole_and_named() {
        let robot = |id: u32, x: f64| wire::Robot { robot_id: id, x, ..Default::default() };
        let env = |yellow: Vec<wire::Robot>, ball: Option<wire::Ball>| Environment {
            frame: Some(wire::Frame { ball, robots_yellow: yellow, robots_blue: vec![] }),
            ..Default::default()
        };
        let f = FieldGeometry::VSS3;
        assert_eq!(detections(&Environment::default(), &f, 3), Err(Refused::NoFrame));
        let nan = wire::Ball { x: f64::NAN, ..Default::default() };
        assert_eq!(detections(&env(vec![], Some(nan)), &f, 3), Err(Refused::NotFinite("ball")));
        assert!(matches!(
            detections(&env(vec![robot(3, 0.0)], None), &f, 3),
            Err(Refused::UnknownId { id: 3, .. })
        ));
        let four = (0..4).map(|i| robot(i % 3, 0.0)).collect();
        assert!(matches!(detections(&env(four, None), &f, 3), Err(Refused::TooMany { count: 4, .. })));
        assert!(matches!(detections(&env(vec![robot(0, 40.0)], None), &f, 3), Err(Refused::Outside { .. })));
        assert!(Environment::decode(&b"\x0a\xff\xff\xff"[..]).is_err(), "a truncated datagram");
        assert!(
            detections(&env(vec![robot(0, 0.7)], None), &f, 3).is_ok(),
            "a robot in the goal is on the field"
        );
    }

    #[test]
    fn our_commands_become_wheel_speeds_in_rad_s_without_kicks_or_non_finite_numbers() {
        let mut set = CommandSet::empty(0.0);
        assert!(set.push(proto::msg::WheelCommand::new(0, 0.26, -0.52, Some(1.0))));
        assert!(set.push(proto::msg::WheelCommand::new(1, f32::NAN, 0.0, None)));
        let c = commands(&set, TeamColor::Blue, WHEEL_RADIUS_M);
        assert_eq!(c.robot_commands.len(), 1);
        let c0 = c.robot_commands[0];
        assert_eq!((c0.id, c0.yellowteam), (0, false));
        assert!((c0.wheel_left - 10.0).abs() < 1e-4 && (c0.wheel_right + 20.0).abs() < 1e-4, "{c0:?}");
    }

    #[test]
    fn a_field_other_than_ours_is_noticed() {
        let vss3 = wire::Field { length: 1.5, width: 1.3, goal_width: 0.4, goal_depth: 0.1 };
        assert!(!field_differs(&vss3, &FieldGeometry::VSS3));
        assert!(field_differs(&vss3, &FieldGeometry::VSS5));
        assert!(field_differs(&wire::Field { goal_depth: 0.15, ..vss3 }, &FieldGeometry::VSS3));
    }
}
