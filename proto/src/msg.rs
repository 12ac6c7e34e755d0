//! Fixed-size messages between host processes and between the simulator and the host.
//!
//! These are host-side data, not radio bytes: SI units (m, rad, s) in the field frame of
//! the camera (origin at the centre, +x towards the goal the yellow team attacks, angles
//! counter-clockwise from +x). They are plain data, `#[repr(C)]` of integers, floats and fixed
//! arrays only (flags and enums as integers), so that they can travel through shared memory
//! unchanged and any bit pattern is a value; whoever reads one checks it
//! ([`DetectionFrame::check`], [`GameState::command`], [`CommandSet::check`]).

/// Most robots one detection frame carries (two teams of five, with room for strays).
pub const MAX_ROBOT_DETECTIONS: usize = 16;

#[cfg(feature = "bus")]
use iceoryx2_bb_derive_macros::ZeroCopySend;
#[cfg(feature = "bus")]
use iceoryx2_bb_elementary_traits::zero_copy_send::ZeroCopySend;

/// Most wheel commands one [`CommandSet`] carries (one team, one per robot id the radio
/// addresses, with room for a spare).
pub const MAX_COMMANDS: usize = 8;

/// A team's colour marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[repr(u8)]
pub enum TeamColor {
    /// Yellow team marker.
    #[default]
    Yellow = 0,
    /// Blue team marker.
    Blue = 1,
}

impl TeamColor {
    /// The other team.
    pub const fn opponent(self) -> Self {
        match self {
            Self::Yellow => Self::Blue,
            Self::Blue => Self::Yellow,
        }
    }

    /// The colour numbered `n` (its `as u8`), if any.
    pub const fn from_u8(n: u8) -> Option<Self> {
        match n {
            0 => Some(Self::Yellow),
            1 => Some(Self::Blue),
            _ => None,
        }
    }
}

/// Why a message read from outside was refused.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MsgError {
    /// A time that is NaN or infinite.
    #[error("non-finite time {0} s")]
    BadTime(f64),
    /// More entries than the message holds.
    #[error("count {count} over the capacity {capacity}")]
    Count {
        /// The count given.
        count: u8,
        /// What the message holds.
        capacity: usize,
    },
    /// A team number that is no colour.
    #[error("entry {index}: team {team} is neither 0 (yellow) nor 1 (blue)")]
    Team {
        /// Which entry.
        index: usize,
        /// The number given.
        team: u8,
    },
    /// Reserved bytes that are not zero (a writer of another layout).
    #[error("entry {index}: reserved bytes not zero")]
    Reserved {
        /// Which entry (255: the message's own header).
        index: usize,
    },
    /// Flag bits that mean nothing.
    #[error("entry {index}: unknown flag bits {flags:#04x}")]
    Flags {
        /// Which entry.
        index: usize,
        /// The flags given.
        flags: u8,
    },
    /// A game command number that means nothing.
    #[error("game command {0} is unknown")]
    Command(u8),
    /// A side that is neither +1 nor -1.
    #[error("side {0} is neither +1 nor -1")]
    Side(i8),
    /// A restart's team that is none of 0 (none), 1 (yellow), 2 (blue).
    #[error("restart team {0} is none of 0 (none), 1 (yellow), 2 (blue)")]
    RestartTeam(u8),
}

/// The ball as seen in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "bus", derive(ZeroCopySend))]
#[repr(C)]
pub struct BallDetection {
    /// Position, m.
    pub x_m: f32,
    /// Position, m.
    pub y_m: f32,
    /// How sure vision is, 0..=1.
    pub confidence: f32,
}

/// One robot as seen in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "bus", derive(ZeroCopySend))]
#[repr(C)]
pub struct RobotDetection {
    /// Position of the robot's centre, m.
    pub x_m: f32,
    /// Position of the robot's centre, m.
    pub y_m: f32,
    /// Heading, rad in (-π, π]; meaningful only with [`RobotDetection::HEADING_KNOWN`].
    pub heading_rad: f32,
    /// How sure vision is, 0..=1.
    pub confidence: f32,
    /// Team marker: a [`TeamColor`] as `u8`.
    pub team: u8,
    /// Robot id from its pattern; meaningful only with [`RobotDetection::ID_KNOWN`].
    pub id: u8,
    /// [`RobotDetection::ID_KNOWN`] | [`RobotDetection::HEADING_KNOWN`].
    pub flags: u8,
    /// Zero; keeps the layout free of padding.
    pub reserved: u8,
}

impl RobotDetection {
    /// The pattern gave an id (our robots); otherwise only a team marker was seen.
    pub const ID_KNOWN: u8 = 1;
    /// The pattern gave a heading.
    pub const HEADING_KNOWN: u8 = 2;

    /// A robot of `team` at `(x_m, y_m)`, with an id and a heading when they are known.
    pub fn new(team: TeamColor, x_m: f32, y_m: f32, id: Option<u8>, heading_rad: Option<f32>) -> Self {
        let flags = if id.is_some() { Self::ID_KNOWN } else { 0 }
            | if heading_rad.is_some() { Self::HEADING_KNOWN } else { 0 };
        Self {
            x_m,
            y_m,
            heading_rad: heading_rad.unwrap_or(0.0),
            confidence: 1.0,
            team: team as u8,
            id: id.unwrap_or(0),
            flags,
            reserved: 0,
        }
    }

    /// The team marker (`None` for a number that is no colour; [`DetectionFrame::check`]
    /// refuses such a frame).
    pub fn team(&self) -> Option<TeamColor> {
        TeamColor::from_u8(self.team)
    }

    /// Whether this is a robot of `team`.
    pub fn is(&self, team: TeamColor) -> bool {
        self.team == team as u8
    }

    /// The id, when the pattern gave one.
    pub fn id(&self) -> Option<u8> {
        (self.flags & Self::ID_KNOWN != 0).then_some(self.id)
    }

    /// The heading, rad, when the pattern gave one.
    pub fn heading(&self) -> Option<f32> {
        (self.flags & Self::HEADING_KNOWN != 0).then_some(self.heading_rad)
    }
}

/// Everything one camera frame showed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "bus", derive(ZeroCopySend))]
#[repr(C)]
pub struct DetectionFrame {
    /// When the frame was exposed, s, on the clock of the system that runs the brain.
    pub t_capture_s: f64,
    /// Camera frame counter.
    pub frame_number: u32,
    /// 1 when `ball` holds a detection, 0 when not.
    pub ball_seen: u8,
    /// Robots in `robots` that hold detections.
    pub robot_count: u8,
    /// Zero; keeps the layout free of padding.
    pub reserved: [u8; 6],
    /// The ball, when `ball_seen`.
    pub ball: BallDetection,
    /// The first `robot_count` entries hold detections.
    pub robots: [RobotDetection; MAX_ROBOT_DETECTIONS],
}

impl DetectionFrame {
    /// A frame that saw nothing.
    pub const fn empty(frame_number: u32, t_capture_s: f64) -> Self {
        Self {
            t_capture_s,
            frame_number,
            ball_seen: 0,
            robot_count: 0,
            reserved: [0; 6],
            ball: BallDetection { x_m: 0.0, y_m: 0.0, confidence: 0.0 },
            robots: [RobotDetection {
                x_m: 0.0,
                y_m: 0.0,
                heading_rad: 0.0,
                confidence: 0.0,
                team: 0,
                id: 0,
                flags: 0,
                reserved: 0,
            }; MAX_ROBOT_DETECTIONS],
        }
    }

    /// The ball, if seen.
    pub fn ball(&self) -> Option<&BallDetection> {
        (self.ball_seen != 0).then_some(&self.ball)
    }

    /// Sets the ball detection.
    pub fn set_ball(&mut self, ball: BallDetection) {
        self.ball = ball;
        self.ball_seen = 1;
    }

    /// The robots seen.
    pub fn robots(&self) -> &[RobotDetection] {
        &self.robots[..usize::from(self.robot_count).min(MAX_ROBOT_DETECTIONS)]
    }

    /// Adds a robot; returns `false` (and drops it) when the frame is full.
    pub fn push_robot(&mut self, robot: RobotDetection) -> bool {
        let n = usize::from(self.robot_count);
        if n >= MAX_ROBOT_DETECTIONS {
            return false;
        }
        self.robots[n] = robot;
        self.robot_count += 1;
        true
    }

    /// Checks a frame that came from outside: a finite time, a count within the capacity,
    /// known teams and flags, and zero reserved bytes. A frame that fails is no frame. The
    /// numbers of one entry are not checked here: a filter drops a non-finite detection and
    /// keeps the rest of the frame.
    ///
    /// # Errors
    /// The first thing wrong.
    pub fn check(&self) -> Result<(), MsgError> {
        if !self.t_capture_s.is_finite() {
            return Err(MsgError::BadTime(self.t_capture_s));
        }
        if usize::from(self.robot_count) > MAX_ROBOT_DETECTIONS {
            return Err(MsgError::Count { count: self.robot_count, capacity: MAX_ROBOT_DETECTIONS });
        }
        if self.ball_seen > 1 {
            return Err(MsgError::Flags { index: 255, flags: self.ball_seen });
        }
        if self.reserved != [0; 6] {
            return Err(MsgError::Reserved { index: 255 });
        }
        for (index, r) in self.robots().iter().enumerate() {
            if r.team().is_none() {
                return Err(MsgError::Team { index, team: r.team });
            }
            if r.flags & !(RobotDetection::ID_KNOWN | RobotDetection::HEADING_KNOWN) != 0 {
                return Err(MsgError::Flags { index, flags: r.flags });
            }
            if r.reserved != 0 {
                return Err(MsgError::Reserved { index });
            }
        }
        Ok(())
    }
}

/// What the referee says the game is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[repr(u8)]
pub enum GameCommand {
    /// Every robot stands still (wheels stopped, no kick).
    Halt = 0,
    /// Play is stopped; robots may move but not touch the ball.
    Stop = 1,
    /// A kickoff is being prepared (for [`GameState::restart_team`]): places, no kick.
    Kickoff = 2,
    /// Normal play, or a restart being taken (see the field `GameState::for_team`).
    #[default]
    Running = 3,
    /// A free kick is being prepared (for [`GameState::restart_team`]): keep off the ball.
    FreeKick = 4,
    /// A penalty kick is being prepared.
    PenaltyKick = 5,
    /// A goal kick is being prepared.
    GoalKick = 6,
    /// A free ball (VSS: the ball put on a free-ball mark) is being prepared.
    FreeBall = 7,
}

impl GameCommand {
    /// The command numbered `n`, if any.
    pub const fn from_u8(n: u8) -> Option<Self> {
        match n {
            0 => Some(Self::Halt),
            1 => Some(Self::Stop),
            2 => Some(Self::Kickoff),
            3 => Some(Self::Running),
            4 => Some(Self::FreeKick),
            5 => Some(Self::PenaltyKick),
            6 => Some(Self::GoalKick),
            7 => Some(Self::FreeBall),
            _ => None,
        }
    }
}

/// The state of the game, from whichever referee is there (the simulator's today).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "bus", derive(ZeroCopySend))]
#[repr(C)]
pub struct GameState {
    /// Goals of the yellow team.
    pub goals_yellow: u16,
    /// Goals of the blue team.
    pub goals_blue: u16,
    /// A [`GameCommand`] as `u8`.
    pub command: u8,
    /// +1 when the yellow team attacks the goal at +x, -1 when it attacks the one at -x.
    pub yellow_attacks: i8,
    /// The team a restart is for: 0 none, 1 yellow, 2 blue. With [`GameCommand::Running`],
    /// the team taking a restart (the SSL game controller's NORMAL_START after a prepared
    /// kickoff or penalty, its direct free kick, VSSReferee's game on after a foul, the host's
    /// operator's run after a kickoff): the other team keeps off until the ball is in play.
    /// Running for no team is play on.
    pub for_team: u8,
    /// Yellow's goalkeeper as the referee names it ([`GameState::NO_GOALKEEPER`]: not named).
    #[cfg_attr(feature = "serde", serde(default = "no_goalkeeper"))]
    pub goalkeeper_yellow: u8,
    /// Blue's goalkeeper as the referee names it.
    #[cfg_attr(feature = "serde", serde(default = "no_goalkeeper"))]
    pub goalkeeper_blue: u8,
    /// 1 when `designated_x_mm` and `designated_y_mm` hold where the ball is to be placed (the
    /// SSL game controller's designated position), 0 when not.
    #[cfg_attr(feature = "serde", serde(default))]
    pub designated: u8,
    /// The stage of the match as the referee says it (the SSL game controller's
    /// `Referee.Stage`: 0 first half's pre-game, 1 first half, 2 half time, ... 13 post game),
    /// [`GameState::NO_STAGE`] when it says none.
    #[cfg_attr(feature = "serde", serde(default = "no_stage"))]
    pub stage: u8,
    /// Zero; keeps the layout free of padding.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub reserved: [u8; 1],
    /// Where the ball is to be placed, mm (field frame), when `designated` is 1.
    #[cfg_attr(feature = "serde", serde(default))]
    pub designated_x_mm: i32,
    /// Where the ball is to be placed, mm, when `designated` is 1.
    #[cfg_attr(feature = "serde", serde(default))]
    pub designated_y_mm: i32,
}

#[cfg(feature = "serde")]
fn no_goalkeeper() -> u8 {
    GameState::NO_GOALKEEPER
}

#[cfg(feature = "serde")]
fn no_stage() -> u8 {
    GameState::NO_STAGE
}

impl GameState {
    /// Normal play, yellow attacking +x, no goals.
    pub const RUNNING: Self = Self {
        goals_yellow: 0,
        goals_blue: 0,
        command: GameCommand::Running as u8,
        yellow_attacks: 1,
        for_team: 0,
        goalkeeper_yellow: Self::NO_GOALKEEPER,
        goalkeeper_blue: Self::NO_GOALKEEPER,
        designated: 0,
        stage: Self::NO_STAGE,
        reserved: [0; 1],
        designated_x_mm: 0,
        designated_y_mm: 0,
    };

    /// A goalkeeper the referee has not named.
    pub const NO_GOALKEEPER: u8 = u8::MAX;

    /// No stage said.
    pub const NO_STAGE: u8 = u8::MAX;

    /// `command`, with yellow attacking the goal on the side `yellow_attacks` (+1: +x).
    pub fn new(command: GameCommand, yellow_attacks: f32) -> Self {
        Self {
            command: command as u8,
            yellow_attacks: if yellow_attacks < 0.0 { -1 } else { 1 },
            ..Self::RUNNING
        }
    }

    /// The same state, its restart for `team`.
    pub fn for_team(self, team: TeamColor) -> Self {
        Self { for_team: team as u8 + 1, ..self }
    }

    /// The command, checked (with the restart's team and the reserved bytes).
    ///
    /// # Errors
    /// A number that is no command, a restart team that is none of 0, 1, 2, or reserved bytes
    /// that are not zero.
    pub fn command(&self) -> Result<GameCommand, MsgError> {
        if self.reserved != [0; 1] || self.designated > 1 {
            return Err(MsgError::Reserved { index: 255 });
        }
        if self.for_team > 2 {
            return Err(MsgError::RestartTeam(self.for_team));
        }
        GameCommand::from_u8(self.command).ok_or(MsgError::Command(self.command))
    }

    /// The team a restart is for, if any (unchecked: read [`GameState::command`] first).
    pub fn restart_team(&self) -> Option<TeamColor> {
        match self.for_team {
            1 => Some(TeamColor::Yellow),
            2 => Some(TeamColor::Blue),
            _ => None,
        }
    }

    /// The team a referee's go after this state gives the ball to (running for it, see
    /// `for_team`): the restart team of a restart prepared or already being taken; none after a
    /// stop, a halt or a free ball (a free ball is nobody's), or a bad state.
    pub fn taken_by(&self) -> Option<TeamColor> {
        let prepared = !matches!(
            self.command(),
            Ok(GameCommand::Stop | GameCommand::Halt | GameCommand::FreeBall) | Err(_)
        );
        self.restart_team().filter(|_| prepared)
    }

    /// `team`'s goalkeeper, when the referee names one.
    pub fn goalkeeper(&self, team: TeamColor) -> Option<u8> {
        let id = if team == TeamColor::Yellow { self.goalkeeper_yellow } else { self.goalkeeper_blue };
        (id != Self::NO_GOALKEEPER).then_some(id)
    }

    /// Where the referee wants the ball placed, m (field frame), when it says.
    pub fn designated_position(&self) -> Option<(f32, f32)> {
        (self.designated == 1)
            .then(|| (self.designated_x_mm as f32 / 1000.0, self.designated_y_mm as f32 / 1000.0))
    }

    /// +1 when `team` attacks the goal at +x, -1 when the one at -x; checked.
    ///
    /// # Errors
    /// A side that is neither +1 nor -1.
    pub fn attack_sign(&self, team: TeamColor) -> Result<f32, MsgError> {
        let yellow = match self.yellow_attacks {
            1 => 1.0,
            -1 => -1.0,
            other => return Err(MsgError::Side(other)),
        };
        Ok(if team == TeamColor::Yellow { yellow } else { -yellow })
    }
}

impl Default for GameState {
    fn default() -> Self {
        Self::RUNNING
    }
}

/// One robot's wheel command, in host units (what the brain decides; a radio link packs it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "bus", derive(ZeroCopySend))]
#[repr(C)]
pub struct WheelCommand {
    /// Left wheel surface speed, m/s.
    pub left_m_s: f32,
    /// Right wheel surface speed, m/s.
    pub right_m_s: f32,
    /// Kick strength 0..=1; meaningful only with [`WheelCommand::KICK`].
    pub kick_strength: f32,
    /// The robot.
    pub robot_id: u8,
    /// [`WheelCommand::KICK`] or 0.
    pub flags: u8,
    /// Zero; keeps the layout free of padding.
    pub reserved: [u8; 2],
}

impl WheelCommand {
    /// The robot is to kick.
    pub const KICK: u8 = 1;

    /// Robot `robot_id`'s wheels at `left_m_s`, `right_m_s`, kicking at `kick` if any.
    pub fn new(robot_id: u8, left_m_s: f32, right_m_s: f32, kick: Option<f32>) -> Self {
        Self {
            left_m_s,
            right_m_s,
            kick_strength: kick.unwrap_or(0.0),
            robot_id,
            flags: if kick.is_some() { Self::KICK } else { 0 },
            reserved: [0; 2],
        }
    }

    /// The kick strength, when the robot is to kick.
    pub fn kick(&self) -> Option<f32> {
        (self.flags & Self::KICK != 0).then_some(self.kick_strength)
    }
}

/// One team's commands for one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "bus", derive(ZeroCopySend))]
#[repr(C)]
pub struct CommandSet {
    /// The time of the tick that made them (its present time), s.
    pub t_s: f64,
    /// Entries of `commands` in use.
    pub count: u8,
    /// Zero; keeps the layout free of padding.
    pub reserved: [u8; 7],
    /// The first `count` entries are commands.
    pub commands: [WheelCommand; MAX_COMMANDS],
}

impl CommandSet {
    /// No commands, at `t_s`.
    pub fn empty(t_s: f64) -> Self {
        Self { t_s, ..Self::default() }
    }

    /// The commands.
    pub fn commands(&self) -> &[WheelCommand] {
        &self.commands[..usize::from(self.count).min(MAX_COMMANDS)]
    }

    /// Adds a command; returns `false` (and drops it) when the set is full.
    pub fn push(&mut self, c: WheelCommand) -> bool {
        let n = usize::from(self.count);
        if n >= MAX_COMMANDS {
            return false;
        }
        self.commands[n] = c;
        self.count += 1;
        true
    }

    /// Checks a set that came from outside: count within the capacity, known flags, zero
    /// reserved bytes (the numbers themselves are checked by the packer, which never sends a
    /// non-finite one).
    ///
    /// # Errors
    /// The first thing wrong.
    pub fn check(&self) -> Result<(), MsgError> {
        if usize::from(self.count) > MAX_COMMANDS {
            return Err(MsgError::Count { count: self.count, capacity: MAX_COMMANDS });
        }
        if self.reserved != [0; 7] {
            return Err(MsgError::Reserved { index: 255 });
        }
        for (index, c) in self.commands().iter().enumerate() {
            if c.flags & !WheelCommand::KICK != 0 {
                return Err(MsgError::Flags { index, flags: c.flags });
            }
            if c.reserved != [0; 2] {
                return Err(MsgError::Reserved { index });
            }
        }
        Ok(())
    }
}

/// One robot's report as it crossed the radio (its telemetry frame, CRC and all, without the
/// COBS framing), for whatever process logs it: plain bytes, checked when read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "bus", derive(ZeroCopySend))]
#[repr(C)]
pub struct TelemetryReport {
    /// The frame, [`crate::uplink::LEN`] bytes.
    pub frame: [u8; crate::uplink::LEN],
}

impl TelemetryReport {
    /// The report of `telemetry`.
    pub fn new(telemetry: &crate::Telemetry) -> Self {
        let mut frame = [0; crate::uplink::LEN];
        telemetry.encode(&mut frame);
        Self { frame }
    }

    /// The telemetry it carries, checked (CRC, kind, length, reserved bits).
    ///
    /// # Errors
    /// The bytes are no telemetry frame.
    pub fn telemetry(&self) -> Result<crate::Telemetry, crate::Error> {
        crate::Telemetry::decode(&self.frame)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_telemetry_report_carries_the_telemetry_and_a_damaged_one_is_refused() {
        let t = crate::Telemetry {
            team: 2,
            robot_id: 4,
            battery_mv: 7350,
            kicker_ready: true,
            hw_errors: 3,
            ..Default::default()
        };
        let report = TelemetryReport::new(&t);
        assert_eq!(report.telemetry(), Ok(t));
        let mut damaged = report;
        damaged.frame[5] ^= 1;
        assert!(damaged.telemetry().is_err());
    }

    #[test]
    fn a_frame_from_outside_is_checked() {
        let mut f = DetectionFrame::empty(1, 0.5);
        f.push_robot(RobotDetection::new(TeamColor::Blue, 0.1, 0.2, Some(3), Some(0.5)));
        assert_eq!(f.check(), Ok(()));
        let r = f.robots()[0];
        assert_eq!((r.team(), r.id(), r.heading()), (Some(TeamColor::Blue), Some(3), Some(0.5)));
        assert!(matches!(DetectionFrame { t_capture_s: f64::NAN, ..f }.check(), Err(MsgError::BadTime(_))));
        assert!(matches!(
            DetectionFrame { t_capture_s: f64::INFINITY, ..f }.check(),
            Err(MsgError::BadTime(_))
        ));
        assert!(matches!(
            DetectionFrame { robot_count: 17, ..f }.check(),
            Err(MsgError::Count { count: 17, .. })
        ));
        let mut bad = f;
        bad.robots[0].team = 7;
        assert_eq!(bad.check(), Err(MsgError::Team { index: 0, team: 7 }));
        let mut bad = f;
        bad.robots[0].flags = 0x80;
        assert!(matches!(bad.check(), Err(MsgError::Flags { index: 0, .. })));
        let mut bad = f;
        bad.robots[0].reserved = 1;
        assert_eq!(bad.check(), Err(MsgError::Reserved { index: 0 }));
        assert_eq!(
            DetectionFrame { reserved: [0, 0, 0, 9, 0, 0], ..f }.check(),
            Err(MsgError::Reserved { index: 255 })
        );
        assert!(matches!(
            DetectionFrame { ball_seen: 2, ..f }.check(),
            Err(MsgError::Flags { index: 255, .. })
        ));
        // A non-finite number in one entry is the filters' to drop, not the frame's to refuse.
        let mut odd = f;
        odd.robots[0].x_m = f32::NAN;
        odd.set_ball(BallDetection { x_m: f32::INFINITY, y_m: 0.0, confidence: 1.0 });
        assert_eq!(odd.check(), Ok(()));
        // An entry past the count is not looked at.
        let mut f2 = f;
        f2.robots[5].team = 9;
        assert_eq!(f2.check(), Ok(()));
    }

    #[test]
    fn game_state_is_checked_where_it_is_read() {
        let g = GameState::new(GameCommand::Halt, -1.0);
        assert_eq!(g.command(), Ok(GameCommand::Halt));
        assert_eq!(g.attack_sign(TeamColor::Yellow), Ok(-1.0));
        assert_eq!(g.attack_sign(TeamColor::Blue), Ok(1.0));
        assert_eq!(GameState { command: 9, ..g }.command(), Err(MsgError::Command(9)));
        assert_eq!(GameState { yellow_attacks: 0, ..g }.attack_sign(TeamColor::Blue), Err(MsgError::Side(0)));
        let k = GameState::new(GameCommand::Kickoff, 1.0).for_team(TeamColor::Blue);
        assert_eq!((k.command(), k.restart_team()), (Ok(GameCommand::Kickoff), Some(TeamColor::Blue)));
        assert_eq!(GameState { for_team: 3, ..k }.command(), Err(MsgError::RestartTeam(3)));
        // A go after a prepared restart, or one being taken, is its team's; after a stop, a
        // halt, a free ball or a bad state, nobody's.
        assert_eq!(k.taken_by(), Some(TeamColor::Blue));
        let taken = GameState::new(GameCommand::Running, 1.0).for_team(TeamColor::Yellow);
        assert_eq!(taken.taken_by(), Some(TeamColor::Yellow));
        for c in [GameCommand::Stop, GameCommand::Halt, GameCommand::FreeBall] {
            assert_eq!(GameState::new(c, 1.0).for_team(TeamColor::Blue).taken_by(), None, "{c:?}");
        }
        assert_eq!(GameState { for_team: 3, ..k }.taken_by(), None);
    }

    #[test]
    fn command_sets_hold_what_fits() {
        let mut s = CommandSet::empty(1.0);
        for id in 0..MAX_COMMANDS as u8 {
            assert!(s.push(WheelCommand::new(id, 0.1, 0.2, (id == 2).then_some(0.5))));
        }
        assert!(!s.push(WheelCommand::new(99, 0.0, 0.0, None)));
        assert_eq!(s.commands().len(), MAX_COMMANDS);
        assert_eq!(s.commands()[2].kick(), Some(0.5));
        assert_eq!(s.commands()[3].kick(), None);
        assert_eq!(s.check(), Ok(()));
        assert!(matches!(CommandSet { count: 200, ..s }.check(), Err(MsgError::Count { .. })));
    }

    #[test]
    fn messages_have_no_padding() {
        use core::mem::size_of;
        assert_eq!(size_of::<RobotDetection>(), 4 * 4 + 4);
        assert_eq!(size_of::<BallDetection>(), 12);
        assert_eq!(size_of::<DetectionFrame>(), 8 + 4 + 2 + 6 + 12 + 20 * MAX_ROBOT_DETECTIONS);
        assert_eq!(size_of::<WheelCommand>(), 16);
        assert_eq!(size_of::<CommandSet>(), 16 + 16 * MAX_COMMANDS);
        // Goals 2 + 2, eight bytes of commands, ids, flags and reserve, the designated spot 4 + 4.
        assert_eq!(size_of::<GameState>(), 2 + 2 + 8 + 4 + 4);
        assert_eq!(size_of::<TelemetryReport>(), crate::uplink::LEN);
    }
}
