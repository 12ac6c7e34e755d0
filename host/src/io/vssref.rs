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

use super::{referee::GameSource, udp};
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
    let team = match (foul, color) {
        // Game on after a foul: running for the team whose restart it was (the brain keeps the
        // other team off until the ball is in play), kept while it is repeated; the colour a
        // game on carries (proto3's default is blue) is not read. A free ball is nobody's.
        (wire::Foul::GameOn, _) => before.taken_by(),
        (_, wire::Color::Yellow) => Some(TeamColor::Yellow),
        (_, wire::Color::Blue) => Some(TeamColor::Blue),
        (_, wire::Color::None) => None,
    };
    Ok(team.map_or(state, |t| state.for_team(t)))
}

/// The free-ball marks' distance in from the goal lines and from the side walls, m
/// (VSSReferee's `FBMarkX` 0.375 and the 0.25 that gives its 0.40 on the 3 v 3 field).
pub const FREE_BALL_MARK_M: (f32, f32) = (0.375, 0.25);

/// The goal area's depth and half width, m (VSSReferee's goal-kick spot is its corner).
pub const GOAL_AREA_M: (f32, f32) = (0.15, 0.35);

/// Where VSSReferee puts the ball for `state`'s restart, in the frame where `team` attacks +x
/// (`quadrant` for a free ball, in the field's frame). VSSReferee's `getBallPlaceByFoul`: the
/// centre for a kickoff, the penalty mark before the goal the kicking team attacks (a free kick
/// the same), the kicking team's own goal-area corner for a goal kick, the quadrant's mark
/// for a free ball.
pub fn ball_place(
    state: &GameState,
    team: TeamColor,
    quadrant: wire::Quadrant,
    field: &FieldGeometry,
) -> (f32, f32) {
    let sign = state.attack_sign(team).unwrap_or(1.0);
    let ours = state.restart_team() == Some(team);
    let toward = if ours { 1.0 } else { -1.0 };
    let (hx, hy) = (field.half_length(), field.half_width());
    match state.command() {
        Ok(GameCommand::PenaltyKick | GameCommand::FreeKick) => (toward * (hx - FREE_BALL_MARK_M.0), 0.0),
        Ok(GameCommand::GoalKick) => (-toward * (hx - GOAL_AREA_M.0), GOAL_AREA_M.1),
        Ok(GameCommand::FreeBall) => {
            let (qx, qy) = match quadrant {
                wire::Quadrant::Quadrant1 => (1.0, 1.0),
                wire::Quadrant::Quadrant2 => (-1.0, 1.0),
                wire::Quadrant::Quadrant3 => (-1.0, -1.0),
                wire::Quadrant::Quadrant4 | wire::Quadrant::NoQuadrant => (1.0, -1.0),
            };
            (sign * qx * (hx - FREE_BALL_MARK_M.0), sign * qy * (hy - FREE_BALL_MARK_M.1))
        }
        _ => (0.0, 0.0),
    }
}

/// Our robots' places for `state`'s restart in the frame where we attack +x (our goal at −x),
/// after VSSReferee's own default placements (`replacer.cpp`, given as distances from the lines
/// so that they fit the 5 v 5 field too): the keeper (robot 0) in our goal area, the attacker
/// (1) where it takes our restart or out of the way of theirs, the supporter (2) clear of both;
/// more robots on the kickoff places. All face the ball but the keeper, which faces up the
/// field. VSSReferee checks only that no two robots stand within 1.1 robot lengths.
pub fn restart_places(
    state: &GameState,
    team: TeamColor,
    quadrant: wire::Quadrant,
    n: usize,
    field: &FieldGeometry,
    robot: &RobotModel,
) -> Vec<(crate::geom::Vec2, f32)> {
    use crate::geom::Vec2;
    let (hx, hy) = (field.half_length(), field.half_width());
    let ours = state.restart_team() == Some(team);
    let (bx, by) = ball_place(state, team, quadrant, field);
    let ball = Vec2::new(bx, by);
    let side = if by < 0.0 { -1.0 } else { 1.0 };
    let keeper_x = -(hx - 2.0 * robot.half_size_m);
    let behind = 2.0 * robot.half_size_m + 0.02;
    let (keeper, attacker, supporter) = match (state.command(), ours) {
        (Ok(GameCommand::PenaltyKick | GameCommand::FreeKick), true) => {
            (Vec2::new(keeper_x, 0.0), Vec2::new(bx - behind, 0.0), Vec2::new(-0.1, 0.4 * hy / 0.65))
        }
        // Theirs: the keeper on our goal line, the others in their half.
        (Ok(GameCommand::PenaltyKick | GameCommand::FreeKick), false) => (
            Vec2::new(-(hx - robot.half_size_m), 0.0),
            Vec2::new(0.1, 0.25 * hy / 0.65),
            Vec2::new(0.1, -0.4 * hy / 0.65),
        ),
        // Ours: the keeper beside the ball to take it.
        (Ok(GameCommand::GoalKick), true) => (
            Vec2::new(bx - behind, by - side * 0.08),
            Vec2::new(-(hx - 0.30), -0.32 * side),
            Vec2::new(-(hx - 0.45), 0.47 * hy / 0.65 * -side),
        ),
        (Ok(GameCommand::GoalKick), false) => {
            (Vec2::new(keeper_x, 0.0), Vec2::new(-0.225, 0.10), Vec2::new(-0.15, -0.32 * hy / 0.65))
        }
        // A free ball: our attacker faces it from our goal's side, 0.2 m off.
        (Ok(GameCommand::FreeBall), _) => {
            (Vec2::new(keeper_x, 0.0), Vec2::new(bx - 0.2, by), Vec2::new(-0.1, -side * 0.2))
        }
        // A kickoff (and anything else): ours close behind the ball, theirs out of the circle.
        _ => (
            Vec2::new(keeper_x, 0.0),
            Vec2::new(if ours { -behind } else { -0.25 }, 0.0),
            Vec2::new(-0.4 * hx / 0.75, 0.25 * hy / 0.65),
        ),
    };
    let face = |p: Vec2| (ball.y - p.y).atan2(ball.x - p.x);
    let mut out = vec![(keeper, 0.0), (attacker, face(attacker)), (supporter, face(supporter))];
    // More robots on the kickoff places (in their half at their penalty, out of our area).
    let their_penalty =
        !ours && matches!(state.command(), Ok(GameCommand::PenaltyKick | GameCommand::FreeKick));
    let more = placement(&RestartConfig::default(), field, robot, n.max(3), false);
    out.extend(more.iter().skip(3).map(|&(p, _)| {
        let p = if their_penalty { Vec2::new(-p.x, p.y) } else { p };
        (p, face(p))
    }));
    out.truncate(n);
    out
}

/// Our placement for `state`'s restart: [`restart_places`] for our `n` robots, turned into
/// VSSReferee's frame (a half turn when we attack −x), orientations in degrees.
pub fn our_placement(
    state: &GameState,
    quadrant: wire::Quadrant,
    team: TeamColor,
    n: usize,
    field: &FieldGeometry,
    robot: &RobotModel,
) -> wire::Placement {
    let sign = state.attack_sign(team).unwrap_or(1.0);
    let robots = restart_places(state, team, quadrant, n, field, robot)
        .iter()
        .enumerate()
        .map(|(id, (at, heading))| {
            let h = if sign > 0.0 { *heading } else { heading + core::f32::consts::PI };
            wire::Robot {
                robot_id: id as u32,
                x: f64::from(sign * at.x),
                y: f64::from(sign * at.y),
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
    commands: udp::Datagrams,
    placements: UdpSocket,
    placement_addr: SocketAddr,
    team: TeamColor,
    robots: usize,
    field: FieldGeometry,
    robot: RobotModel,
    state: GameState,
    quadrant: wire::Quadrant,
    taken: u64,
    placed: u64,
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
        Ok(Self {
            commands: udp::Datagrams::open_polled(commands, "VSSReferee")?,
            placements: udp::sender(placements)?,
            placement_addr: placements,
            team,
            robots,
            field,
            robot,
            state: GameState::new(GameCommand::Halt, -1.0),
            quadrant: wire::Quadrant::NoQuadrant,
            taken: 0,
            placed: 0,
        })
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.commands.local_addr()
    }

    /// Commands taken, datagrams refused, placements sent.
    pub fn counts(&self) -> (u64, u64, u64) {
        (self.taken, self.commands.refused, self.placed)
    }

    fn take(&mut self, cmd: &wire::Command) -> Result<(), Refused> {
        let next = game_state(cmd, self.state)?;
        let quadrant = wire::Quadrant::try_from(cmd.foul_quadrant).unwrap_or(wire::Quadrant::NoQuadrant);
        let restart = !matches!(
            next.command(),
            Ok(GameCommand::Running | GameCommand::Stop | GameCommand::Halt) | Err(_)
        );
        if restart && (next != self.state || quadrant != self.quadrant) {
            let p = our_placement(&next, quadrant, self.team, self.robots, &self.field, &self.robot);
            match self.placements.send_to(&p.encode_to_vec(), self.placement_addr) {
                Ok(_) => self.placed += 1,
                Err(e) => {
                    tracing::warn!("VSSReferee: our placement not sent to {}: {e}", self.placement_addr)
                }
            }
        }
        if next != self.state {
            tracing::info!("VSSReferee: {:?}", next.command());
        }
        (self.state, self.quadrant) = (next, quadrant);
        Ok(())
    }
}

impl GameSource for VssReferee {
    fn game(&mut self) -> GameState {
        while let Some(bytes) = self.commands.poll() {
            let cmd = wire::Command::decode(bytes).map_err(|e| Refused::NotCommand(e.to_string()));
            match cmd.and_then(|cmd| self.take(&cmd)) {
                Ok(()) => self.taken += 1,
                Err(e) => self.commands.refuse(&e),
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
    fn a_placement_encodes_to_the_bytes_of_its_field_numbers() {
        // VSSRef_Placement{world = 1: Frame{teamColor = 1: YELLOW (1), robots = 2: [Robot{x = 2:
        // 0.675, orientation = 4: 180}]}} (robot_id 0 and y 0 left out, as proto3 does).
        let double = |tag: u8, v: f64| -> Vec<u8> { [vec![tag], v.to_le_bytes().to_vec()].concat() };
        let robot = [double(0x11, 0.675), double(0x21, 180.0)].concat();
        let frame = [vec![0x08, 1, 0x12, robot.len() as u8], robot].concat();
        let golden = [vec![0x0A, frame.len() as u8], frame].concat();
        let p = wire::Placement {
            world: Some(wire::Frame {
                team_color: wire::Color::Yellow as i32,
                robots: vec![wire::Robot { robot_id: 0, x: 0.675, y: 0.0, orientation: 180.0 }],
            }),
        };
        assert_eq!(p.encode_to_vec(), golden);
        assert_eq!(wire::Placement::decode(&golden[..]).expect("decode"), p);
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
        // Game on takes the foul's restart for its team, and keeps it while repeated; after a
        // stop, for nobody.
        let on = wire::Command { foul: wire::Foul::GameOn as i32, ..Default::default() };
        let started = game_state(&on, k).expect("a state");
        assert_eq!(
            (started.command(), started.restart_team()),
            (Ok(GameCommand::Running), Some(TeamColor::Blue))
        );
        let again = game_state(&on, started).expect("a state");
        assert_eq!(again.restart_team(), Some(TeamColor::Blue));
        let stopped = call(wire::Foul::Stop, wire::Color::None);
        assert_eq!(game_state(&on, stopped).expect("a state").restart_team(), None);
        let free_ball = call(wire::Foul::FreeBall, wire::Color::Blue);
        assert_eq!(game_state(&on, free_ball).expect("a state").restart_team(), None);
        let bad = wire::Command { foul: 42, ..Default::default() };
        assert_eq!(game_state(&bad, before), Err(Refused::OutOfRange { what: "foul", n: 42 }));
        let bad = wire::Command { teamcolor: 9, ..Default::default() };
        assert_eq!(game_state(&bad, before), Err(Refused::OutOfRange { what: "colour", n: 9 }));
    }

    #[test]
    fn our_places_for_every_restart_keep_apart_on_the_field_the_keeper_in_our_area() {
        use crate::geom::Vec2;
        let r = RobotModel::VSS;
        let commands = [
            GameCommand::Kickoff,
            GameCommand::PenaltyKick,
            GameCommand::FreeKick,
            GameCommand::GoalKick,
            GameCommand::FreeBall,
        ];
        let quadrants = [
            wire::Quadrant::Quadrant1,
            wire::Quadrant::Quadrant2,
            wire::Quadrant::Quadrant3,
            wire::Quadrant::Quadrant4,
        ];
        for (f, n) in [(FieldGeometry::VSS3, 3), (FieldGeometry::VSS5, 5)] {
            for c in commands {
                for (team, kicker) in [
                    (TeamColor::Yellow, TeamColor::Yellow),
                    (TeamColor::Yellow, TeamColor::Blue),
                    (TeamColor::Blue, TeamColor::Blue),
                    (TeamColor::Blue, TeamColor::Yellow),
                ] {
                    for q in quadrants {
                        let state = GameState::new(c, -1.0).for_team(kicker);
                        let places = restart_places(&state, team, q, n, &f, &r);
                        let (bx, by) = ball_place(&state, team, q, &f);
                        let ball = Vec2::new(bx, by);
                        let what =
                            format!("{c:?} for {kicker:?}, we {team:?}, {q:?}, {n} a side: {places:?}");
                        assert_eq!(places.len(), n, "{what}");
                        for (k, (p, _)) in places.iter().enumerate() {
                            // Inside the walls at any heading; the keeper may stand on its
                            // goal line, in the mouth.
                            let e = 2.0f32.sqrt() * r.half_size_m;
                            let reach_x =
                                if k == 0 && p.y.abs() < f.half_goal() - e { r.half_size_m } else { e };
                            assert!(
                                p.x.abs() <= f.half_length() - reach_x + 1e-3
                                    && p.y.abs() <= f.half_width() - e + 1e-3,
                                "on the field: {what}"
                            );
                            // VSSReferee halts on two robots within 1.1 robot lengths.
                            for (q2, _) in &places[k + 1..] {
                                assert!((*p - *q2).length() > 1.1 * 2.0 * r.half_size_m, "apart: {what}");
                            }
                            // Not on the ball (ours taking it stand a body behind it).
                            assert!((*p - ball).length() > r.half_size_m + 0.0215, "off the ball: {what}");
                        }
                        let keeper = places[0].0;
                        assert!(
                            keeper.x < -(f.half_length() - GOAL_AREA_M.0) && keeper.y.abs() < GOAL_AREA_M.1,
                            "keeper in our area: {what}"
                        );
                        if kicker != team && matches!(c, GameCommand::PenaltyKick) {
                            assert!(
                                places[1..].iter().all(|(p, _)| p.x > 0.0),
                                "their penalty: ours in their half: {what}"
                            );
                        }
                        if c == GameCommand::Kickoff {
                            assert!(places.iter().all(|(p, _)| p.x < 0.0), "a kickoff: our half: {what}");
                        }
                    }
                }
            }
        }
        // Into VSSReferee's frame: yellow attacks -x there, so our keeper stands at +x, facing -x.
        let state = GameState::new(GameCommand::Kickoff, -1.0).for_team(TeamColor::Blue);
        let p =
            our_placement(&state, wire::Quadrant::NoQuadrant, TeamColor::Yellow, 3, &FieldGeometry::VSS3, &r);
        let keeper = p.world.expect("a frame").robots[0];
        assert!(keeper.x > 0.6 && (keeper.orientation.abs() - 180.0).abs() < 1.0, "{keeper:?}");
    }
}
