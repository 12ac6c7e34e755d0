//! VSSReferee, the Very Small Size league's referee (VSSSLeague/VSSReferee): its
//! `VSSRef_Command` (the foul or state, whose, the quadrant, the half) into our
//! [`GameState`], and our `VSSRef_Placement` back (where our robots stand for the restart).
//!
//! The messages are VSSReferee's proto3 files (`vssref_common.proto`, `vssref_command.proto`,
//! `vssref_placement.proto`, package `VSSRef`), written as prost derives from their field
//! numbers. VSSReferee works in FIRASim's frame (metres; yellow defends +x by its default
//! `blueIsLeftSide`), and a placement's orientation is in **degrees**.

use std::net::{SocketAddr, UdpSocket};

use prost::Message;
use proto::{
    geom::{FieldGeometry, RobotModel},
    msg::{GameCommand, GameState, TeamColor},
};

use super::{firasim, referee::GameSource};
use crate::strategy::restart::{RestartConfig, placement};

/// Where VSSReferee publishes its commands by default (`constants.json`; the game
/// controller's group, port 10003).
pub const COMMAND_ADDR: &str = "224.5.23.2:10003";

/// Where VSSReferee takes both teams' placements by default (its `replacerAddress` and
/// `replacerPort`; the team is in the message).
pub const PLACEMENT_ADDR: &str = "224.5.23.2:10004";

/// VSSReferee's protobuf messages.
pub mod wire {
    /// `VSSRef.Foul`.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
    #[repr(i32)]
    pub enum Foul {
        /// A free kick.
        FreeKick = 0,
        /// A penalty kick.
        PenaltyKick = 1,
        /// A goal kick.
        GoalKick = 2,
        /// A free ball.
        FreeBall = 3,
        /// A kickoff.
        Kickoff = 4,
        /// Play stopped.
        Stop = 5,
        /// Play on.
        GameOn = 6,
        /// Every robot still.
        Halt = 7,
    }

    /// `VSSRef.Color`.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
    #[repr(i32)]
    pub enum Color {
        /// Blue.
        Blue = 0,
        /// Yellow.
        Yellow = 1,
        /// Neither.
        None = 2,
    }

    /// `VSSRef.Quadrant`: Q1 (+x, +y), Q2 (−x, +y), Q3 (−x, −y), Q4 (+x, −y).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
    #[repr(i32)]
    pub enum Quadrant {
        /// None.
        NoQuadrant = 0,
        /// +x, +y.
        Quadrant1 = 1,
        /// −x, +y.
        Quadrant2 = 2,
        /// −x, −y.
        Quadrant3 = 3,
        /// +x, −y.
        Quadrant4 = 4,
    }

    /// `VSSRef.Half`.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
    #[repr(i32)]
    pub enum Half {
        /// None.
        NoHalf = 0,
        /// The first half.
        FirstHalf = 1,
        /// The second half.
        SecondHalf = 2,
        /// Overtime's first half.
        OvertimeFirstHalf = 3,
        /// Overtime's second half.
        OvertimeSecondHalf = 4,
        /// Penalty shoot-outs.
        PenaltyShootouts = 5,
    }

    /// `VSSRef.ref_to_team.VSSRef_Command`.
    #[derive(Clone, Copy, PartialEq, prost::Message)]
    pub struct Command {
        /// What is called ([`Foul`]).
        #[prost(enumeration = "Foul", tag = "1")]
        pub foul: i32,
        /// For whom ([`Color`]).
        #[prost(enumeration = "Color", tag = "2")]
        pub teamcolor: i32,
        /// Where, for a free ball ([`Quadrant`]).
        #[prost(enumeration = "Quadrant", tag = "3")]
        pub foul_quadrant: i32,
        /// The half's timer, s.
        #[prost(double, tag = "4")]
        pub timestamp: f64,
        /// The half ([`Half`]).
        #[prost(enumeration = "Half", tag = "5")]
        pub game_half: i32,
    }

    /// `VSSRef.Robot`: m, orientation in degrees.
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
        /// Degrees, counter-clockwise from +x.
        #[prost(double, tag = "4")]
        pub orientation: f64,
    }

    /// `VSSRef.Frame`: one team's robots.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Frame {
        /// The team ([`Color`]).
        #[prost(enumeration = "Color", tag = "1")]
        pub team_color: i32,
        /// Its robots.
        #[prost(message, repeated, tag = "2")]
        pub robots: Vec<Robot>,
    }

    /// `VSSRef.team_to_ref.VSSRef_Placement`.
    #[derive(Clone, PartialEq, prost::Message)]
    pub struct Placement {
        /// Our robots' places.
        #[prost(message, optional, tag = "1")]
        pub world: Option<Frame>,
    }
}

/// Why a datagram changed nothing.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Refused {
    /// Not a `VSSRef_Command`.
    #[error("not a VSSRef_Command: {0}")]
    NotCommand(String),
    /// A foul, colour or quadrant number the protocol does not have.
    #[error("a {what} numbered {n}, which VSSReferee does not have")]
    OutOfRange {
        /// Which field.
        what: &'static str,
        /// The number.
        n: i32,
    },
}

/// The game state a `VSSRef_Command` calls, the score and sides of `before` kept (yellow
/// attacks −x in VSSReferee's frame).
///
/// # Errors
/// A foul or colour the protocol does not have.
pub fn game_state(cmd: &wire::Command, before: GameState) -> Result<GameState, Refused> {
    let foul =
        wire::Foul::try_from(cmd.foul).map_err(|_| Refused::OutOfRange { what: "foul", n: cmd.foul })?;
    let color = wire::Color::try_from(cmd.teamcolor)
        .map_err(|_| Refused::OutOfRange { what: "colour", n: cmd.teamcolor })?;
    wire::Quadrant::try_from(cmd.foul_quadrant)
        .map_err(|_| Refused::OutOfRange { what: "quadrant", n: cmd.foul_quadrant })?;
    let command = match foul {
        wire::Foul::FreeKick => GameCommand::FreeKick,
        wire::Foul::PenaltyKick => GameCommand::PenaltyKick,
        wire::Foul::GoalKick => GameCommand::GoalKick,
        wire::Foul::FreeBall => GameCommand::FreeBall,
        wire::Foul::Kickoff => GameCommand::Kickoff,
        wire::Foul::Stop => GameCommand::Stop,
        wire::Foul::GameOn => GameCommand::Running,
        wire::Foul::Halt => GameCommand::Halt,
    };
    let state = GameState { command: command as u8, for_team: 0, yellow_attacks: -1, ..before };
    Ok(match color {
        wire::Color::Yellow => state.for_team(TeamColor::Yellow),
        wire::Color::Blue => state.for_team(TeamColor::Blue),
        wire::Color::None => state,
    })
}

/// Our placement for a restart called by `state`: [`placement`]'s poses (attack frame) for
/// our `n` robots, turned into VSSReferee's frame (we attack −x as yellow, +x as blue) with
/// orientations in degrees.
pub fn our_placement(
    state: &GameState,
    team: TeamColor,
    n: usize,
    field: &FieldGeometry,
    robot: &RobotModel,
) -> wire::Placement {
    let ours = state.command() == Ok(GameCommand::Kickoff) && state.restart_team() == Some(team);
    let sign = state.attack_sign(team).unwrap_or(1.0);
    let robots = placement(&RestartConfig::default(), field, robot, n, ours)
        .iter()
        .enumerate()
        .map(|(id, (at, heading))| {
            let h = if sign > 0.0 { *heading } else { core::f32::consts::PI - heading };
            wire::Robot {
                robot_id: id as u32,
                x: f64::from(sign * at.x),
                y: f64::from(at.y),
                orientation: f64::from(proto::geom::wrap_angle(h).to_degrees()),
            }
        })
        .collect();
    let team_color = if team == TeamColor::Yellow { wire::Color::Yellow } else { wire::Color::Blue } as i32;
    wire::Placement { world: Some(wire::Frame { team_color, robots }) }
}

/// VSSReferee as our game source: its commands over UDP become the game state of the next
/// tick; at each restart it calls (not game on, stop or halt) our placement goes back to it.
/// A datagram that is no command (or holds numbers the protocol does not have) is dropped and
/// counted, and the game stays as it was. Halted until the first command.
#[derive(Debug)]
pub struct VssReferee {
    socket: UdpSocket,
    placements: UdpSocket,
    placement_addr: SocketAddr,
    team: TeamColor,
    robots: usize,
    field: FieldGeometry,
    robot: RobotModel,
    state: GameState,
    buf: Vec<u8>,
    /// Commands taken, datagrams refused, placements sent.
    pub counts: (u64, u64, u64),
}

impl VssReferee {
    /// Listening for commands on `commands`, answering placements to `placements`, for `team`
    /// of `robots` robots of the model `robot` on `field`.
    ///
    /// # Errors
    /// A socket cannot be bound (named).
    pub fn open(
        commands: SocketAddr,
        placements: SocketAddr,
        team: TeamColor,
        robots: usize,
        field: FieldGeometry,
        robot: RobotModel,
    ) -> Result<Self, std::io::Error> {
        let socket = firasim::receiver(commands)?;
        socket.set_nonblocking(true)?;
        Ok(Self {
            socket,
            placements: firasim::sender(placements)?,
            placement_addr: placements,
            team,
            robots,
            field,
            robot,
            state: GameState::new(GameCommand::Halt, -1.0),
            buf: vec![0; 4096],
            counts: (0, 0, 0),
        })
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.socket.local_addr().ok()
    }

    fn take(&mut self, n: usize) -> Result<(), Refused> {
        let cmd = wire::Command::decode(&self.buf[..n]).map_err(|e| Refused::NotCommand(e.to_string()))?;
        let next = game_state(&cmd, self.state)?;
        let restart = !matches!(
            next.command(),
            Ok(GameCommand::Running | GameCommand::Stop | GameCommand::Halt) | Err(_)
        );
        if restart && next != self.state {
            let p = our_placement(&next, self.team, self.robots, &self.field, &self.robot);
            match self.placements.send_to(&p.encode_to_vec(), self.placement_addr) {
                Ok(_) => self.counts.2 += 1,
                Err(e) => {
                    tracing::warn!("VSSReferee: our placement not sent to {}: {e}", self.placement_addr)
                }
            }
        }
        if next != self.state {
            tracing::info!("VSSReferee: {:?}", next.command());
        }
        self.state = next;
        Ok(())
    }
}

impl GameSource for VssReferee {
    fn game(&mut self) -> GameState {
        loop {
            match self.socket.recv(&mut self.buf) {
                Ok(n) => match self.take(n) {
                    Ok(()) => self.counts.0 += 1,
                    Err(e) => {
                        self.counts.1 += 1;
                        tracing::warn!("VSSReferee: a datagram refused ({e}); the game stays as it was");
                    }
                },
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => {
                    tracing::warn!("VSSReferee: {e}");
                    break;
                }
            }
        }
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_command_encodes_to_the_bytes_of_its_field_numbers_and_back() {
        // foul = 1: FREE_BALL (3), teamcolor = 2: YELLOW (1), foulQuadrant = 3: 2,
        // timestamp = 4: 12.5 (a double), gameHalf = 5: SECOND_HALF (2).
        let mut golden = vec![0x08, 3, 0x10, 1, 0x18, 2, 0x21];
        golden.extend(12.5f64.to_le_bytes());
        golden.extend([0x28, 2]);
        let c = wire::Command {
            foul: wire::Foul::FreeBall as i32,
            teamcolor: wire::Color::Yellow as i32,
            foul_quadrant: wire::Quadrant::Quadrant2 as i32,
            timestamp: 12.5,
            game_half: wire::Half::SecondHalf as i32,
        };
        assert_eq!(c.encode_to_vec(), golden);
        assert_eq!(wire::Command::decode(&golden[..]).expect("decode"), c);
        // An unknown field (9, varint) is skipped.
        let mut more = golden.clone();
        more.extend([0x48, 1]);
        assert_eq!(wire::Command::decode(&more[..]).expect("decode"), c);
    }

    #[test]
    fn each_foul_becomes_our_game_state_with_its_team_and_the_score_kept() {
        let before = GameState { goals_yellow: 2, goals_blue: 1, ..GameState::RUNNING };
        let call = |foul: wire::Foul, color: wire::Color| {
            let cmd = wire::Command { foul: foul as i32, teamcolor: color as i32, ..Default::default() };
            game_state(&cmd, before).expect("a state")
        };
        let k = call(wire::Foul::Kickoff, wire::Color::Blue);
        assert_eq!((k.command(), k.restart_team()), (Ok(GameCommand::Kickoff), Some(TeamColor::Blue)));
        assert_eq!((k.goals_yellow, k.goals_blue, k.yellow_attacks), (2, 1, -1));
        let table = [
            (wire::Foul::FreeKick, GameCommand::FreeKick),
            (wire::Foul::PenaltyKick, GameCommand::PenaltyKick),
            (wire::Foul::GoalKick, GameCommand::GoalKick),
            (wire::Foul::FreeBall, GameCommand::FreeBall),
            (wire::Foul::Stop, GameCommand::Stop),
            (wire::Foul::GameOn, GameCommand::Running),
            (wire::Foul::Halt, GameCommand::Halt),
        ];
        for (foul, ours) in table {
            assert_eq!(call(foul, wire::Color::None).command(), Ok(ours), "{foul:?}");
        }
        let bad = wire::Command { foul: 42, ..Default::default() };
        assert_eq!(game_state(&bad, before), Err(Refused::OutOfRange { what: "foul", n: 42 }));
        let bad = wire::Command { teamcolor: 9, ..Default::default() };
        assert_eq!(game_state(&bad, before), Err(Refused::OutOfRange { what: "colour", n: 9 }));
    }

    #[test]
    fn our_placement_is_in_our_half_out_of_the_centre_circle_with_the_keeper_on_our_line() {
        let f = FieldGeometry::VSS3;
        let r = RobotModel::VSS;
        for team in [TeamColor::Yellow, TeamColor::Blue] {
            for kicker in [TeamColor::Yellow, TeamColor::Blue] {
                let state = GameState::new(GameCommand::Kickoff, -1.0).for_team(kicker);
                let p = our_placement(&state, team, 3, &f, &r);
                let frame = p.world.expect("a frame");
                assert_eq!(frame.team_color, if team == TeamColor::Yellow { 1 } else { 0 });
                assert_eq!(frame.robots.len(), 3);
                // Our half: +x for yellow (it attacks −x).
                let own = if team == TeamColor::Yellow { 1.0 } else { -1.0 };
                let keeper = frame.robots[0];
                assert!(own * keeper.x > f64::from(f.half_length()) - 0.06, "{keeper:?}");
                for rb in &frame.robots {
                    assert!(own * rb.x > 0.0, "{team:?}: {rb:?} in our half");
                    let d = rb.x.hypot(rb.y);
                    let kicking = kicker == team && rb.robot_id == 1;
                    assert!(kicking || d > 0.25, "{team:?}: {rb:?} out of the centre circle");
                    assert!(rb.orientation.abs() <= 180.0, "degrees: {rb:?}");
                }
                // The keeper faces the other goal.
                assert!((keeper.orientation - if own > 0.0 { 180.0 } else { 0.0 }).abs() < 1.0, "{keeper:?}");
            }
        }
    }
}
