//! The RoboCup small-size league's protocols: SSL-vision's detections (`SSL_WrapperPacket`,
//! from several cameras, merged into our detection frames) and the SSL game controller's
//! `Referee` message (into our [`GameState`]).
//!
//! The messages are the leagues' proto2 files (RoboCup-SSL/ssl-vision
//! `messages_robocup_ssl_wrapper.proto`, `_detection.proto`, `_geometry.proto`;
//! RoboCup-SSL/ssl-game-controller `ssl_gc_referee_message.proto`), the fields we use written
//! as prost derives from their numbers; the others are skipped as unknown fields. SSL-vision
//! works in millimetres, origin at the field's centre, angles in radians: the same frame as
//! ours once in metres.

use std::net::SocketAddr;

use proto::{
    geom::FieldGeometry,
    msg::{BallDetection, DetectionFrame, GameCommand, GameState, RobotDetection, TeamColor},
};

use super::{camera::SourceError, referee::GameSource, source::DetectionSource, udp::Datagrams};

/// Where SSL-vision publishes by default (the game controller's `VisionAddress`).
pub const VISION_ADDR: &str = "224.5.23.2:10006";

/// Where the SSL game controller publishes its `Referee` messages by default.
pub const REFEREE_ADDR: &str = "224.5.23.1:10003";

/// SSL-vision's and the game controller's protobuf messages (the fields we use).
pub mod wire {
    /// `SSL_WrapperPacket`.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct WrapperPacket {
        /// One camera's detections.
        #[prost(message, optional, tag = "1")]
        pub detection: Option<DetectionFrame>,
        /// The field's geometry (sent now and then).
        #[prost(message, optional, tag = "2")]
        pub geometry: Option<GeometryData>,
    }

    /// `SSL_DetectionFrame`: one camera's view, mm and rad.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct DetectionFrame {
        /// The camera's frame counter.
        #[prost(uint32, required, tag = "1")]
        pub frame_number: u32,
        /// When it was exposed, s (Unix time of the vision machine).
        #[prost(double, required, tag = "2")]
        pub t_capture: f64,
        /// When it was sent, s.
        #[prost(double, required, tag = "3")]
        pub t_sent: f64,
        /// The camera.
        #[prost(uint32, required, tag = "4")]
        pub camera_id: u32,
        /// Balls seen.
        #[prost(message, repeated, tag = "5")]
        pub balls: Vec<DetectionBall>,
        /// Yellow's robots seen.
        #[prost(message, repeated, tag = "6")]
        pub robots_yellow: Vec<DetectionRobot>,
        /// Blue's robots seen.
        #[prost(message, repeated, tag = "7")]
        pub robots_blue: Vec<DetectionRobot>,
    }

    /// `SSL_DetectionBall`, mm.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct DetectionBall {
        /// 0..1.
        #[prost(float, required, tag = "1")]
        pub confidence: f32,
        /// mm.
        #[prost(float, required, tag = "3")]
        pub x: f32,
        /// mm.
        #[prost(float, required, tag = "4")]
        pub y: f32,
        /// Pixel column.
        #[prost(float, required, tag = "6")]
        pub pixel_x: f32,
        /// Pixel row.
        #[prost(float, required, tag = "7")]
        pub pixel_y: f32,
    }

    /// `SSL_DetectionRobot`, mm and rad.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct DetectionRobot {
        /// 0..1.
        #[prost(float, required, tag = "1")]
        pub confidence: f32,
        /// Its id, when its pattern was read.
        #[prost(uint32, optional, tag = "2")]
        pub robot_id: Option<u32>,
        /// mm.
        #[prost(float, required, tag = "3")]
        pub x: f32,
        /// mm.
        #[prost(float, required, tag = "4")]
        pub y: f32,
        /// rad, counter-clockwise from +x.
        #[prost(float, optional, tag = "5")]
        pub orientation: Option<f32>,
        /// Pixel column.
        #[prost(float, required, tag = "6")]
        pub pixel_x: f32,
        /// Pixel row.
        #[prost(float, required, tag = "7")]
        pub pixel_y: f32,
    }

    /// `SSL_GeometryData` (its field size only).
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct GeometryData {
        /// The field.
        #[prost(message, required, tag = "1")]
        pub field: GeometryFieldSize,
    }

    /// `SSL_GeometryFieldSize`, mm (its lines and arcs skipped).
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct GeometryFieldSize {
        /// Goal line to goal line.
        #[prost(int32, required, tag = "1")]
        pub field_length: i32,
        /// Touch line to touch line.
        #[prost(int32, required, tag = "2")]
        pub field_width: i32,
        /// The goal's mouth.
        #[prost(int32, required, tag = "3")]
        pub goal_width: i32,
        /// The goal's depth.
        #[prost(int32, required, tag = "4")]
        pub goal_depth: i32,
        /// Beyond the lines.
        #[prost(int32, required, tag = "5")]
        pub boundary_width: i32,
    }

    /// `Referee.Command`.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
    #[repr(i32)]
    pub enum RefereeCommand {
        /// Every robot still.
        Halt = 0,
        /// Keep off the ball.
        Stop = 1,
        /// The prepared restart may be taken.
        NormalStart = 2,
        /// Play on, both teams.
        ForceStart = 3,
        /// Yellow's kickoff.
        PrepareKickoffYellow = 4,
        /// Blue's kickoff.
        PrepareKickoffBlue = 5,
        /// Yellow's penalty.
        PreparePenaltyYellow = 6,
        /// Blue's penalty.
        PreparePenaltyBlue = 7,
        /// Yellow's free kick.
        DirectFreeYellow = 8,
        /// Blue's free kick.
        DirectFreeBlue = 9,
        /// (deprecated) Yellow's indirect free kick.
        IndirectFreeYellow = 10,
        /// (deprecated) Blue's indirect free kick.
        IndirectFreeBlue = 11,
        /// Yellow's timeout.
        TimeoutYellow = 12,
        /// Blue's timeout.
        TimeoutBlue = 13,
        /// (deprecated) A goal for yellow.
        GoalYellow = 14,
        /// (deprecated) A goal for blue.
        GoalBlue = 15,
        /// Yellow places the ball.
        BallPlacementYellow = 16,
        /// Blue places the ball.
        BallPlacementBlue = 17,
    }

    /// `Referee.TeamInfo` (the fields we use).
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct TeamInfo {
        /// The team's name.
        #[prost(string, required, tag = "1")]
        pub name: String,
        /// Its goals.
        #[prost(uint32, required, tag = "2")]
        pub score: u32,
        /// Its goalkeeper's id.
        #[prost(uint32, required, tag = "8")]
        pub goalkeeper: u32,
    }

    /// `Referee.Point`, mm.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct Point {
        /// mm.
        #[prost(float, required, tag = "1")]
        pub x: f32,
        /// mm.
        #[prost(float, required, tag = "2")]
        pub y: f32,
    }

    /// `Referee` (the fields we use; game events and the rest are skipped).
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Referee {
        /// µs since 1970.
        #[prost(uint64, required, tag = "1")]
        pub packet_timestamp: u64,
        /// `Referee.Stage`.
        #[prost(int32, required, tag = "2")]
        pub stage: i32,
        /// What is called.
        #[prost(enumeration = "RefereeCommand", required, tag = "4")]
        pub command: i32,
        /// Counts the commands.
        #[prost(uint32, required, tag = "5")]
        pub command_counter: u32,
        /// µs since 1970.
        #[prost(uint64, required, tag = "6")]
        pub command_timestamp: u64,
        /// Yellow.
        #[prost(message, required, tag = "7")]
        pub yellow: TeamInfo,
        /// Blue.
        #[prost(message, required, tag = "8")]
        pub blue: TeamInfo,
        /// Where the ball is to be placed, mm.
        #[prost(message, optional, tag = "9")]
        pub designated_position: Option<Point>,
        /// Whether blue defends +x.
        #[prost(bool, optional, tag = "10")]
        pub blue_team_on_positive_half: Option<bool>,
    }
}

/// Why a packet made no frame (or no game state).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refused {
    /// Not the message the port carries.
    #[error("not an {what}: {reason}")]
    NotMessage {
        /// The message expected.
        what: &'static str,
        /// The decoder's reason.
        reason: String,
    },
    /// A number that is not finite.
    #[error("a {0} that is not a finite number")]
    NotFinite(&'static str),
    /// Something far outside the field.
    #[error("a {what} at ({x:.2}, {y:.2}) m, outside the field")]
    Outside {
        /// The ball or a robot.
        what: &'static str,
        /// m.
        x: f32,
        /// m.
        y: f32,
    },
    /// A robot id a team cannot have, or more robots of a team than it has.
    #[error("{team:?}: {what}")]
    Robots {
        /// The team.
        team: TeamColor,
        /// What was wrong.
        what: String,
    },
    /// A command number the protocol does not have.
    #[error("a referee command numbered {0}, which the game controller does not have")]
    Command(i32),
    /// A camera id beyond [`MAX_CAMERAS`].
    #[error("camera {0}: a merge takes cameras 0 to {most}", most = MAX_CAMERAS - 1)]
    Camera(u32),
}

/// How far outside the field's lines a detection may be before it is refused, m.
pub const OUTSIDE_MARGIN_M: f32 = 0.5;

/// Two detections of one robot (or of the ball) from two cameras closer than this are one, m.
pub const SAME_OBJECT_M: f32 = 0.1;

/// A camera whose latest frame's capture is this far from the newest (either way) is left out
/// of the merge, s: not heard from lately, or on a clock of its own.
pub const CAMERA_STALE_S: f64 = 0.5;

/// Camera ids a merge takes (SSL-vision numbers its cameras from 0; a division A field has 8).
pub const MAX_CAMERAS: u32 = 16;

/// The cameras' detections merged into our frames: one frame each time every live camera has
/// sent one (a camera silent for [`CAMERA_STALE_S`] is not waited for), at the newest capture
/// time. In the overlap of two cameras a robot (team and id) or the ball seen twice is one
/// detection: the more confident, or the mean when both are within [`SAME_OBJECT_M`].
#[derive(Debug, Clone)]
pub struct CameraMerge {
    field: FieldGeometry,
    robots: u8,
    /// The latest frame of each camera, by id, with its capture time.
    latest: Vec<(u32, wire::DetectionFrame)>,
    /// Cameras heard since the last merged frame.
    pending: Vec<u32>,
    count: u32,
    /// Robots left out of merged frames for want of room (a frame holds
    /// [`proto::msg::MAX_ROBOT_DETECTIONS`]).
    pub robots_dropped: u64,
}

impl CameraMerge {
    /// Merging for `field`, teams of `robots`.
    pub fn new(field: FieldGeometry, robots: u8) -> Self {
        Self { field, robots, latest: Vec::new(), pending: Vec::new(), count: 0, robots_dropped: 0 }
    }

    /// Takes one camera's frame; the merged frame when it completes a round of the live
    /// cameras.
    ///
    /// # Errors
    /// The frame holds a number that is not finite, something far outside the field, or robot
    /// ids the team cannot have: the camera's frame is refused whole.
    pub fn push(&mut self, frame: wire::DetectionFrame) -> Result<Option<DetectionFrame>, Refused> {
        self.check(&frame)?;
        let t = frame.t_capture;
        let cam = frame.camera_id;
        match self.latest.iter_mut().find(|(c, _)| *c == cam) {
            Some(slot) => slot.1 = frame,
            None => self.latest.push((cam, frame)),
        }
        if !self.pending.contains(&cam) {
            self.pending.push(cam);
        }
        let live: Vec<u32> = self
            .latest
            .iter()
            .filter(|(_, f)| (t - f.t_capture).abs() < CAMERA_STALE_S)
            .map(|(c, _)| *c)
            .collect();
        if !live.iter().all(|c| self.pending.contains(c)) {
            return Ok(None);
        }
        self.pending.clear();
        Ok(Some(self.merged(&live, t)))
    }

    fn check(&self, f: &wire::DetectionFrame) -> Result<(), Refused> {
        if !f.t_capture.is_finite() {
            return Err(Refused::NotFinite("capture time"));
        }
        if f.camera_id >= MAX_CAMERAS {
            return Err(Refused::Camera(f.camera_id));
        }
        let (hx, hy) = (
            self.field.half_length() + self.field.goal_depth + OUTSIDE_MARGIN_M,
            self.field.half_width() + OUTSIDE_MARGIN_M,
        );
        let place = |what: &'static str, x_mm: f32, y_mm: f32| {
            let (x, y) = (x_mm / 1000.0, y_mm / 1000.0);
            if !(x.is_finite() && y.is_finite()) {
                return Err(Refused::NotFinite(what));
            }
            if x.abs() > hx || y.abs() > hy {
                return Err(Refused::Outside { what, x, y });
            }
            Ok(())
        };
        for b in &f.balls {
            place("ball", b.x, b.y)?;
        }
        for (team, list) in [(TeamColor::Yellow, &f.robots_yellow), (TeamColor::Blue, &f.robots_blue)] {
            let mut ids = Vec::new();
            for r in list {
                place("robot", r.x, r.y)?;
                if r.orientation.is_some_and(|o| !o.is_finite()) {
                    return Err(Refused::NotFinite("robot orientation"));
                }
                if let Some(id) = r.robot_id {
                    if id >= u32::from(self.robots) {
                        let what = format!("robot id {id}: the team has ids 0 to {}", self.robots - 1);
                        return Err(Refused::Robots { team, what });
                    }
                    ids.push(id);
                }
            }
            if list.len() > 2 * usize::from(self.robots) {
                let what = format!("{} robots seen by one camera: the team has {}", list.len(), self.robots);
                return Err(Refused::Robots { team, what });
            }
        }
        Ok(())
    }

    /// One frame of the `live` cameras' latest, at `t_s`.
    fn merged(&mut self, live: &[u32], t_s: f64) -> DetectionFrame {
        let frames: Vec<&wire::DetectionFrame> =
            self.latest.iter().filter(|(c, _)| live.contains(c)).map(|(_, f)| f).collect();
        let mut out = DetectionFrame::empty(self.count, t_s);
        self.count = self.count.wrapping_add(1);
        // The ball: the most confident of the cameras' balls, averaged with those near it.
        let balls: Vec<&wire::DetectionBall> = frames.iter().flat_map(|f| f.balls.iter()).collect();
        if let Some(best) = balls.iter().max_by(|a, b| a.confidence.total_cmp(&b.confidence)) {
            let near: Vec<&&wire::DetectionBall> = balls
                .iter()
                .filter(|b| (b.x - best.x).hypot(b.y - best.y) < SAME_OBJECT_M * 1000.0)
                .collect();
            let n = near.len() as f32;
            let (x, y) =
                (near.iter().map(|b| b.x).sum::<f32>() / n, near.iter().map(|b| b.y).sum::<f32>() / n);
            out.ball_seen = 1;
            out.ball = BallDetection {
                x_m: x / 1000.0,
                y_m: y / 1000.0,
                confidence: best.confidence.clamp(0.0, 1.0),
            };
        }
        for team in [TeamColor::Yellow, TeamColor::Blue] {
            let all: Vec<&wire::DetectionRobot> = frames
                .iter()
                .flat_map(|f| {
                    if team == TeamColor::Yellow { f.robots_yellow.iter() } else { f.robots_blue.iter() }
                })
                .collect();
            let mut taken = vec![false; all.len()];
            for i in 0..all.len() {
                if taken[i] {
                    continue;
                }
                // This robot as every camera saw it: the same id (or, without one, the same
                // place).
                let same: Vec<usize> = (i..all.len())
                    .filter(|&j| {
                        !taken[j]
                            && all[j].robot_id == all[i].robot_id
                            && (all[j].x - all[i].x).hypot(all[j].y - all[i].y) < SAME_OBJECT_M * 1000.0
                    })
                    .collect();
                for &j in &same {
                    taken[j] = true;
                }
                let n = same.len() as f32;
                let x = same.iter().map(|&j| all[j].x).sum::<f32>() / n / 1000.0;
                let y = same.iter().map(|&j| all[j].y).sum::<f32>() / n / 1000.0;
                let best = same.iter().map(|&j| all[j]).max_by(|a, b| a.confidence.total_cmp(&b.confidence));
                let heading = best.and_then(|b| b.orientation).map(proto::geom::wrap_angle);
                let id = all[i].robot_id.and_then(|id| u8::try_from(id).ok());
                let conf = best.map_or(0.0, |b| b.confidence).clamp(0.0, 1.0);
                let pushed = out.push_robot(RobotDetection {
                    confidence: conf,
                    ..RobotDetection::new(team, x, y, id, heading)
                });
                if !pushed {
                    if self.robots_dropped == 0 {
                        tracing::warn!("SSL-vision: more robots than a frame holds; the rest are left out");
                    }
                    self.robots_dropped += 1;
                }
            }
        }
        out
    }
}

/// SSL-vision as our detection source: `SSL_WrapperPacket`s over UDP, the cameras merged
/// ([`CameraMerge`]). A datagram that is no wrapper packet, or a camera frame with bad
/// numbers, is dropped and counted. Each frame's capture time is on SSL-vision's clock.
#[derive(Debug)]
pub struct SslVision {
    datagrams: Datagrams,
    merge: CameraMerge,
    /// The field as SSL-vision last sent its geometry, m.
    pub geometry: Option<FieldGeometry>,
}

impl SslVision {
    /// Listening on `addr` (a multicast group is joined) for `field`, teams of `robots`.
    ///
    /// # Errors
    /// The address cannot be bound (named).
    pub fn open(addr: SocketAddr, field: FieldGeometry, robots: u8) -> Result<Self, SourceError> {
        Ok(Self {
            datagrams: Datagrams::open(addr, "SSL-vision")?,
            merge: CameraMerge::new(field, robots),
            geometry: None,
        })
    }

    /// Ends the source once `stop` is set.
    pub fn with_stop(mut self, stop: std::sync::Arc<std::sync::atomic::AtomicBool>) -> Self {
        self.datagrams = self.datagrams.with_stop(stop);
        self
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.datagrams.local_addr()
    }

    /// Datagrams refused so far.
    pub fn refused(&self) -> u64 {
        self.datagrams.refused
    }
}

impl DetectionSource for SslVision {
    fn next_detections(&mut self) -> Result<Option<DetectionFrame>, SourceError> {
        use prost::Message;
        loop {
            let Some(bytes) = self.datagrams.wait()? else { return Ok(None) };
            let packet = wire::WrapperPacket::decode(bytes)
                .map_err(|e| Refused::NotMessage { what: "SSL_WrapperPacket", reason: e.to_string() });
            let taken = packet.and_then(|packet| {
                if let Some(g) = packet.geometry {
                    let f = g.field;
                    let m = |mm: i32| mm as f32 / 1000.0;
                    self.geometry = Some(FieldGeometry {
                        length: m(f.field_length),
                        width: m(f.field_width),
                        goal_width: m(f.goal_width),
                        goal_depth: m(f.goal_depth),
                        wall_thickness: m(f.boundary_width),
                    });
                }
                packet.detection.map_or(Ok(None), |d| self.merge.push(d))
            });
            match taken {
                Ok(Some(frame)) => return Ok(Some(frame)),
                Ok(None) => {}
                Err(e) => self.datagrams.refuse(&e),
            }
        }
    }
}

/// The game state a game controller's `Referee` message calls: the command (a prepared kickoff
/// or penalty for its team; its start, and a free kick, as running for the team taking it; a
/// forced start as running for nobody), the score, and the sides (`blue_team_on_positive_half`,
/// else `before`'s).
///
/// # Errors
/// A command number the protocol does not have.
pub fn game_state(r: &wire::Referee, before: GameState) -> Result<GameState, Refused> {
    use wire::RefereeCommand as C;
    let c = C::try_from(r.command).map_err(|_| Refused::Command(r.command))?;
    let (command, team) = match c {
        C::Halt | C::TimeoutYellow | C::TimeoutBlue => (GameCommand::Halt, None),
        C::Stop | C::GoalYellow | C::GoalBlue => (GameCommand::Stop, None),
        // Our strategy does not place the ball: keep off it while the other team (or we, unable)
        // place it.
        C::BallPlacementYellow | C::BallPlacementBlue => (GameCommand::Stop, None),
        // NORMAL_START lets the prepared restart be taken: running for the team that takes it
        // (the brain keeps the other team's robots off until the ball is in play), kept while
        // the controller repeats it. A forced start is running for nobody: in play at once.
        C::NormalStart => (GameCommand::Running, before.taken_by()),
        C::ForceStart => (GameCommand::Running, None),
        C::PrepareKickoffYellow => (GameCommand::Kickoff, Some(TeamColor::Yellow)),
        C::PrepareKickoffBlue => (GameCommand::Kickoff, Some(TeamColor::Blue)),
        C::PreparePenaltyYellow => (GameCommand::PenaltyKick, Some(TeamColor::Yellow)),
        C::PreparePenaltyBlue => (GameCommand::PenaltyKick, Some(TeamColor::Blue)),
        // A free kick is taken at once (no NORMAL_START follows): running for its team.
        C::DirectFreeYellow | C::IndirectFreeYellow => (GameCommand::Running, Some(TeamColor::Yellow)),
        C::DirectFreeBlue | C::IndirectFreeBlue => (GameCommand::Running, Some(TeamColor::Blue)),
    };
    let yellow_attacks = match r.blue_team_on_positive_half {
        Some(true) => 1,
        Some(false) => -1,
        None => before.yellow_attacks,
    };
    let keeper = |id: u32| u8::try_from(id).ok().filter(|id| *id != GameState::NO_GOALKEEPER);
    let (designated, x_mm, y_mm) = match r.designated_position {
        Some(p) if p.x.is_finite() && p.y.is_finite() => (1, p.x.round() as i32, p.y.round() as i32),
        _ => (0, 0, 0),
    };
    let state = GameState {
        command: command as u8,
        for_team: 0,
        yellow_attacks,
        goals_yellow: u16::try_from(r.yellow.score).unwrap_or(u16::MAX),
        goals_blue: u16::try_from(r.blue.score).unwrap_or(u16::MAX),
        goalkeeper_yellow: keeper(r.yellow.goalkeeper).unwrap_or(GameState::NO_GOALKEEPER),
        goalkeeper_blue: keeper(r.blue.goalkeeper).unwrap_or(GameState::NO_GOALKEEPER),
        designated,
        designated_x_mm: x_mm,
        designated_y_mm: y_mm,
        stage: u8::try_from(r.stage).ok().filter(|s| *s <= 13).unwrap_or(GameState::NO_STAGE),
        ..before
    };
    Ok(team.map_or(state, |t| state.for_team(t)))
}

/// The SSL game controller as our game source: its `Referee` messages over UDP, halted until
/// the first. A datagram that is no `Referee`, or a command the protocol does not have, is
/// dropped and counted; the game stays as it was.
#[derive(Debug)]
pub struct SslReferee {
    messages: Datagrams,
    state: GameState,
    taken: u64,
}

impl SslReferee {
    /// Listening on `addr`, the sides of `sides` until the controller says.
    ///
    /// # Errors
    /// The address cannot be bound (named).
    pub fn open(addr: SocketAddr, sides: GameState) -> Result<Self, std::io::Error> {
        let state = GameState { command: GameCommand::Halt as u8, ..sides };
        Ok(Self { messages: Datagrams::open_polled(addr, "SSL game controller")?, state, taken: 0 })
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.messages.local_addr()
    }

    /// Messages taken and refused.
    pub fn counts(&self) -> (u64, u64) {
        (self.taken, self.messages.refused)
    }
}

impl GameSource for SslReferee {
    fn game(&mut self) -> GameState {
        use prost::Message;
        while let Some(bytes) = self.messages.poll() {
            let next = wire::Referee::decode(bytes)
                .map_err(|e| Refused::NotMessage { what: "SSL Referee message", reason: e.to_string() })
                .and_then(|r| game_state(&r, self.state));
            match next {
                Ok(s) => {
                    if s != self.state {
                        tracing::info!("SSL game controller: {:?}", s.command());
                    }
                    self.state = s;
                    self.taken += 1;
                }
                Err(e) => self.messages.refuse(&e),
            }
        }
        self.state
    }
}

#[cfg(test)]
mod tests {
    use prost::Message;

    use super::*;

    fn robot(id: u32, x: f32, y: f32, conf: f32) -> wire::DetectionRobot {
        wire::DetectionRobot {
            confidence: conf,
            robot_id: Some(id),
            x,
            y,
            orientation: Some(0.5),
            pixel_x: 0.0,
            pixel_y: 0.0,
        }
    }

    fn camera(
        id: u32,
        t: f64,
        balls: Vec<wire::DetectionBall>,
        yellow: Vec<wire::DetectionRobot>,
    ) -> wire::DetectionFrame {
        wire::DetectionFrame {
            frame_number: 1,
            t_capture: t,
            t_sent: t,
            camera_id: id,
            balls,
            robots_yellow: yellow,
            robots_blue: vec![],
        }
    }

    #[test]
    fn a_detection_robot_encodes_to_the_bytes_of_its_field_numbers_and_back() {
        // confidence = 1 (float), robot_id = 2 (varint), x = 3, y = 4, orientation = 5,
        // pixel_x = 6, pixel_y = 7 (floats).
        let r = robot(3, 1500.0, -250.0, 0.75);
        let f = |tag: u8, v: f32| [vec![tag], v.to_le_bytes().to_vec()].concat();
        let golden = [
            f(0x0D, 0.75),
            vec![0x10, 3],
            f(0x1D, 1500.0),
            f(0x25, -250.0),
            f(0x2D, 0.5),
            f(0x35, 0.0),
            f(0x3D, 0.0),
        ]
        .concat();
        assert_eq!(r.encode_to_vec(), golden);
        assert_eq!(wire::DetectionRobot::decode(&golden[..]).expect("decode"), r);
    }

    #[test]
    fn a_wrapper_packet_and_a_referee_message_decode_from_the_bytes_of_their_field_numbers() {
        let float = |tag: u8, v: f32| -> Vec<u8> { [vec![tag], v.to_le_bytes().to_vec()].concat() };
        let double = |tag: u8, v: f64| -> Vec<u8> { [vec![tag], v.to_le_bytes().to_vec()].concat() };
        // SSL_DetectionBall{confidence = 1, (area = 2, unknown to us), x = 3, y = 4,
        // pixel_x = 6, pixel_y = 7}: proto2's required fields are all there.
        let ball = |area: bool| {
            let mut b = float(0x0D, 0.9);
            if area {
                b.extend([0x10, 5]);
            }
            [b, float(0x1D, 100.0), float(0x25, -50.0), float(0x35, 0.0), float(0x3D, 0.0)].concat()
        };
        // SSL_DetectionFrame{frame_number = 1, t_capture = 2, t_sent = 3, camera_id = 4,
        // balls = 5}, inside SSL_WrapperPacket{detection = 1}.
        let frame = |area: bool| {
            let b = ball(area);
            [vec![0x08, 7], double(0x11, 1.5), double(0x19, 1.5), vec![0x20, 1, 0x2A, b.len() as u8], b]
                .concat()
        };
        let packet = |area: bool| {
            let f = frame(area);
            [vec![0x0A, f.len() as u8], f].concat()
        };
        let want = wire::WrapperPacket {
            detection: Some(wire::DetectionFrame {
                frame_number: 7,
                t_capture: 1.5,
                t_sent: 1.5,
                camera_id: 1,
                balls: vec![wire::DetectionBall {
                    confidence: 0.9,
                    x: 100.0,
                    y: -50.0,
                    pixel_x: 0.0,
                    pixel_y: 0.0,
                }],
                robots_yellow: vec![],
                robots_blue: vec![],
            }),
            geometry: None,
        };
        assert_eq!(wire::WrapperPacket::decode(&packet(true)[..]).expect("decode"), want, "area skipped");
        assert_eq!(want.encode_to_vec(), packet(false));
        // Referee{packet_timestamp = 1, stage = 2, command = 4, command_counter = 5,
        // command_timestamp = 6, yellow = 7 {name = 1, score = 2, goalkeeper = 8}, blue = 8,
        // (game_events = 16, unknown to us), blue_team_on_positive_half = 10}.
        let yellow = [0x0A, 1, b'Y', 0x10, 1, 0x40, 0];
        let blue = [0x0A, 1, b'B', 0x10, 0, 0x40, 2];
        let mut golden = vec![0x08, 1, 0x10, 1, 0x20, 2, 0x28, 3, 0x30, 4, 0x3A, 7];
        golden.extend(yellow);
        golden.extend([0x42, 7]);
        golden.extend(blue);
        golden.extend([0x82, 0x01, 2, 0xAA, 0xBB]);
        golden.extend([0x50, 1]);
        let r = wire::Referee::decode(&golden[..]).expect("decode");
        assert_eq!(
            (r.packet_timestamp, r.stage, r.command, r.command_counter, r.command_timestamp),
            (1, 1, 2, 3, 4)
        );
        assert_eq!((r.yellow.name.as_str(), r.yellow.score, r.yellow.goalkeeper), ("Y", 1, 0));
        assert_eq!((r.blue.name.as_str(), r.blue.score, r.blue.goalkeeper), ("B", 0, 2));
        assert_eq!((r.designated_position, r.blue_team_on_positive_half), (None, Some(true)));
    }

    #[test]
    fn two_cameras_merge_into_one_frame_with_a_robot_in_their_overlap_seen_once() {
        let mut m = CameraMerge::new(FieldGeometry::ROBOCUP99, 5);
        let ball = wire::DetectionBall { confidence: 0.9, x: 100.0, y: 0.0, pixel_x: 0.0, pixel_y: 0.0 };
        // Camera 0 sees the ball and robots 0 and 1 (1 in the overlap); camera 1 robot 1 again
        // (1 cm off) and robot 2.
        let c0 = camera(0, 10.0, vec![ball], vec![robot(0, -800.0, 0.0, 0.9), robot(1, 0.0, 300.0, 0.6)]);
        let c1 = camera(1, 10.004, vec![], vec![robot(1, 10.0, 300.0, 0.8), robot(2, 800.0, 0.0, 0.9)]);
        // The first round: camera 0 alone is all the merge knows of, so it makes a frame.
        assert!(m.push(c0.clone()).expect("good").is_some());
        // Camera 1 joins: now a round needs both, and camera 0 has not been heard in it.
        assert!(m.push(c1).expect("good").is_none());
        let c0 = wire::DetectionFrame { t_capture: 10.016, ..c0 };
        let both = m.push(c0).expect("good").expect("a round of both cameras");
        assert_eq!(both.robots().len(), 3, "{:?}", both.robots());
        let one = both.robots().iter().find(|r| r.id() == Some(1)).expect("robot 1");
        assert!((one.x_m - 0.005).abs() < 1e-4 && (one.y_m - 0.3).abs() < 1e-4, "averaged: {one:?}");
        assert!((one.confidence - 0.8).abs() < 1e-6, "the more confident view's confidence");
        assert_eq!(both.ball_seen, 1);
        assert!((both.ball.x_m - 0.1).abs() < 1e-6);
        assert!((both.t_capture_s - 10.016).abs() < 1e-9, "the newest capture");
        // Each round needs both: camera 1 alone makes no frame, camera 0 completes it.
        assert!(m.push(camera(1, 10.020, vec![], vec![])).expect("good").is_none());
        assert!(m.push(camera(0, 10.032, vec![], vec![])).expect("good").is_some());
        // A camera on a clock of its own (far ahead) is not waited for either.
        assert!(m.push(camera(1, 1.0e9, vec![], vec![])).expect("good").is_some());
        assert!(m.push(camera(0, 10.048, vec![], vec![])).expect("good").is_some(), "not stalled by it");
        // A camera silent for half a second is not waited for.
        assert!(m.push(camera(0, 10.6, vec![], vec![])).expect("good").is_some());
    }

    #[test]
    fn bad_camera_frames_are_refused_whole() {
        let mut m = CameraMerge::new(FieldGeometry::ROBOCUP99, 5);
        let nan = wire::DetectionBall { confidence: 1.0, x: f32::NAN, y: 0.0, pixel_x: 0.0, pixel_y: 0.0 };
        assert_eq!(m.push(camera(0, 1.0, vec![nan], vec![])), Err(Refused::NotFinite("ball")));
        assert!(matches!(
            m.push(camera(0, 1.0, vec![], vec![robot(0, 90_000.0, 0.0, 1.0)])),
            Err(Refused::Outside { .. })
        ));
        assert!(matches!(
            m.push(camera(0, 1.0, vec![], vec![robot(9, 0.0, 0.0, 1.0)])),
            Err(Refused::Robots { .. })
        ));
        assert!(wire::WrapperPacket::decode(&b"\x0a\x05\x01"[..]).is_err(), "truncated");
        assert_eq!(m.push(camera(99, 1.0, vec![], vec![])), Err(Refused::Camera(99)));
    }

    #[test]
    fn the_game_controllers_commands_become_our_game_state() {
        use wire::RefereeCommand as C;
        let team = |score: u32| wire::TeamInfo { name: "t".into(), score, goalkeeper: score + 2 };
        let msg = |c: C, blue_positive: Option<bool>| wire::Referee {
            packet_timestamp: 1,
            stage: 1,
            command: c as i32,
            command_counter: 1,
            command_timestamp: 1,
            yellow: team(2),
            blue: team(1),
            designated_position: None,
            blue_team_on_positive_half: blue_positive,
        };
        let before = GameState::RUNNING;
        let k = game_state(&msg(C::PrepareKickoffBlue, Some(true)), before).expect("a state");
        assert_eq!((k.command(), k.restart_team()), (Ok(GameCommand::Kickoff), Some(TeamColor::Blue)));
        assert_eq!((k.goals_yellow, k.goals_blue, k.yellow_attacks), (2, 1, 1));
        assert_eq!((k.goalkeeper(TeamColor::Yellow), k.goalkeeper(TeamColor::Blue)), (Some(4), Some(3)));
        assert_eq!((k.designated_position(), k.stage), (None, 1), "the first half");
        let placing = wire::Referee {
            designated_position: Some(wire::Point { x: 1500.0, y: -250.0 }),
            ..msg(C::BallPlacementBlue, None)
        };
        let g = game_state(&placing, before).expect("a state");
        assert_eq!(g.designated_position(), Some((1.5, -0.25)), "mm into m");
        assert_eq!(g.command(), Ok(GameCommand::Stop));
        let p = game_state(&msg(C::PreparePenaltyYellow, Some(false)), before).expect("a state");
        assert_eq!(
            (p.command(), p.restart_team(), p.yellow_attacks),
            (Ok(GameCommand::PenaltyKick), Some(TeamColor::Yellow), -1)
        );
        for (c, ours) in [
            (C::Halt, GameCommand::Halt),
            (C::Stop, GameCommand::Stop),
            (C::NormalStart, GameCommand::Running),
            (C::ForceStart, GameCommand::Running),
            (C::DirectFreeBlue, GameCommand::Running),
            (C::TimeoutYellow, GameCommand::Halt),
            (C::BallPlacementBlue, GameCommand::Stop),
        ] {
            assert_eq!(game_state(&msg(c, None), before).expect("a state").command(), Ok(ours), "{c:?}");
        }
        // The start of a prepared restart is running for the team that takes it, while the
        // controller repeats it; a forced start, or a start after a stop, for nobody.
        let team_of = |c: C, before: GameState| {
            let g = game_state(&msg(c, None), before).expect("a state");
            (g.command(), g.restart_team())
        };
        let started = game_state(&msg(C::NormalStart, None), k).expect("a state");
        assert_eq!(team_of(C::NormalStart, k), (Ok(GameCommand::Running), Some(TeamColor::Blue)));
        assert_eq!(team_of(C::NormalStart, started), (Ok(GameCommand::Running), Some(TeamColor::Blue)));
        assert_eq!(team_of(C::NormalStart, p), (Ok(GameCommand::Running), Some(TeamColor::Yellow)));
        assert_eq!(team_of(C::ForceStart, k), (Ok(GameCommand::Running), None));
        assert_eq!(team_of(C::NormalStart, g), (Ok(GameCommand::Running), None));
        // A free kick is taken at once: running for its team.
        assert_eq!(team_of(C::DirectFreeYellow, g), (Ok(GameCommand::Running), Some(TeamColor::Yellow)));
        let bad = wire::Referee { command: 99, ..msg(C::Halt, None) };
        assert_eq!(game_state(&bad, before), Err(Refused::Command(99)));
    }
}
