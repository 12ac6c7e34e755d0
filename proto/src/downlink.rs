//! The command frame: host to robots, once per tick, up to [`MAX_ROBOTS`] records.
//!
//! | offset | size | field | unit / meaning |
//! |---|---|---|---|
//! | 0 | 1 | version | [`crate::VERSION`] |
//! | 1 | 1 | kind | `0x01` ([`FrameKind::Command`]) |
//! | 2 | 1 | team | team / link id |
//! | 3 | 2 | seq | sequence number, u16 LE, wraps |
//! | 5 | 1 | count | records that follow, 0..=5 |
//! | 6 + 7i | 1 | robot_id | |
//! | 7 + 7i | 2 | v_left_mm_s | i16 LE, mm/s, + drives the wheel forward |
//! | 9 + 7i | 2 | v_right_mm_s | i16 LE, mm/s |
//! | 11 + 7i | 1 | kick_power | 0..=255, fraction of the kicker's full pulse |
//! | 12 + 7i | 1 | flags | bit 0: kick; bit 1: reply with telemetry; bits 2–7 reserved, 0 |
//! | 6 + 7n | 2 | crc | CRC-16/IBM-3740 over bytes 0..6 + 7n, u16 LE |

use heapless::Vec;

use crate::{
    Error, FrameKind, MAX_ROBOTS,
    framing::{self, FramingError},
    wire::{self, CRC_LEN, HEADER_LEN},
};

/// Bytes of one robot record.
pub const RECORD_LEN: usize = 7;
/// Bytes of a command frame with no records.
pub const MIN_LEN: usize = HEADER_LEN + 3 + CRC_LEN;
/// Bytes of a command frame with [`MAX_ROBOTS`] records.
pub const MAX_LEN: usize = MIN_LEN + MAX_ROBOTS * RECORD_LEN;
/// Bytes of the largest command frame on the wire (COBS and delimiter included).
pub const MAX_WIRE_LEN: usize = framing::wire_len(MAX_LEN);

/// Per-record flag bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CommandFlags(u8);

impl CommandFlags {
    /// Fire the kicker with [`RobotCommand::kick_power`].
    pub const KICK: Self = Self(1 << 0);
    /// Answer this frame with a telemetry frame (the host polls one robot at a time, so the
    /// robots never talk over each other on the shared channel).
    pub const TELEMETRY: Self = Self(1 << 1);
    const KNOWN: u8 = Self::KICK.0 | Self::TELEMETRY.0;

    /// No flag set.
    pub const fn empty() -> Self {
        Self(0)
    }
    /// The raw byte.
    pub const fn bits(self) -> u8 {
        self.0
    }
    /// Flags from a raw byte, rejecting reserved bits.
    ///
    /// # Errors
    /// [`Error::ReservedFlags`] when a bit other than the known ones is set.
    pub const fn from_bits(bits: u8) -> Result<Self, Error> {
        if bits & !Self::KNOWN != 0 { Err(Error::ReservedFlags(bits)) } else { Ok(Self(bits)) }
    }
    /// Whether every bit of `other` is set.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
    /// These flags with `other`'s bits set too.
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}

/// What one robot is told to do this tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RobotCommand {
    /// The robot addressed.
    pub robot_id: u8,
    /// Left wheel surface speed, mm/s; positive drives the robot forward.
    pub v_left_mm_s: i16,
    /// Right wheel surface speed, mm/s; positive drives the robot forward.
    pub v_right_mm_s: i16,
    /// Kick strength as a fraction of the full pulse, 0..=255 (used with [`CommandFlags::KICK`]).
    pub kick_power: u8,
    /// Flag bits.
    pub flags: CommandFlags,
}

impl RobotCommand {
    /// Whether this command fires the kicker.
    pub const fn kicks(&self) -> bool {
        self.flags.contains(CommandFlags::KICK)
    }

    /// Whether the host asks this robot for a telemetry frame.
    pub const fn wants_telemetry(&self) -> bool {
        self.flags.contains(CommandFlags::TELEMETRY)
    }
}

/// One command frame: a team's records for one tick.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct CommandFrame {
    /// Team / link id; a robot ignores frames of other teams.
    pub team: u8,
    /// Sequence number; robots ignore a frame whose number is not newer than the last.
    pub seq: u16,
    /// One record per addressed robot, robot ids distinct.
    pub robots: Vec<RobotCommand, MAX_ROBOTS>,
}

impl CommandFrame {
    /// The record for `robot_id`, if this frame has one.
    pub fn command_for(&self, robot_id: u8) -> Option<&RobotCommand> {
        self.robots.iter().find(|r| r.robot_id == robot_id)
    }

    /// Writes the frame (without COBS) into `out` and returns its length.
    ///
    /// # Errors
    /// [`Error::DuplicateRobot`] when two records address the same robot.
    pub fn encode(&self, out: &mut [u8; MAX_LEN]) -> Result<usize, Error> {
        check_distinct(&self.robots)?;
        wire::put_header(out, FrameKind::Command, self.team);
        out[3..5].copy_from_slice(&self.seq.to_le_bytes());
        // `robots` holds at most MAX_ROBOTS (5) records, so the count fits a byte.
        out[5] = self.robots.len() as u8;
        let mut at = HEADER_LEN + 3;
        for r in &self.robots {
            let rec = &mut out[at..at + RECORD_LEN];
            rec[0] = r.robot_id;
            rec[1..3].copy_from_slice(&r.v_left_mm_s.to_le_bytes());
            rec[3..5].copy_from_slice(&r.v_right_mm_s.to_le_bytes());
            rec[5] = r.kick_power;
            rec[6] = r.flags.bits();
            at += RECORD_LEN;
        }
        Ok(wire::seal(out, at))
    }

    /// Writes the frame as it goes on the wire (COBS and delimiter) and returns the bytes.
    ///
    /// # Errors
    /// As [`encode`](Self::encode).
    pub fn to_wire<'a>(&self, out: &'a mut [u8; MAX_WIRE_LEN]) -> Result<&'a [u8], Error> {
        let mut raw = [0; MAX_LEN];
        let n = self.encode(&mut raw)?;
        let w = framing::encode(&raw[..n], out).map_err(Error::from)?;
        Ok(&out[..w])
    }

    /// Reads a frame (a payload the framing layer produced), of any team.
    ///
    /// # Errors
    /// Every check has its [`Error`]: length, version, CRC, kind, record count, duplicate
    /// robot ids, reserved flags.
    pub fn decode(bytes: &[u8]) -> Result<Self, Error> {
        let (team, body) = wire::open(bytes, FrameKind::Command, MIN_LEN)?;
        if body.len() < 3 {
            return Err(Error::BadLength { len: bytes.len(), expected: MIN_LEN });
        }
        let seq = u16::from_le_bytes([body[0], body[1]]);
        let count = body[2];
        if usize::from(count) > MAX_ROBOTS {
            return Err(Error::TooManyRecords(count));
        }
        let expected = MIN_LEN + usize::from(count) * RECORD_LEN;
        if bytes.len() != expected {
            return Err(Error::BadLength { len: bytes.len(), expected });
        }
        let mut robots = Vec::new();
        for rec in body[3..].chunks_exact(RECORD_LEN) {
            let cmd = RobotCommand {
                robot_id: rec[0],
                v_left_mm_s: i16::from_le_bytes([rec[1], rec[2]]),
                v_right_mm_s: i16::from_le_bytes([rec[3], rec[4]]),
                kick_power: rec[5],
                flags: CommandFlags::from_bits(rec[6])?,
            };
            // Cannot fail: count <= MAX_ROBOTS was checked above.
            robots.push(cmd).map_err(|_| Error::TooManyRecords(count))?;
        }
        check_distinct(&robots)?;
        Ok(Self { team, seq, robots })
    }

    /// Reads a frame and rejects it unless it is for `team`.
    ///
    /// # Errors
    /// As [`decode`](Self::decode), and [`Error::WrongTeam`].
    pub fn decode_for_team(bytes: &[u8], team: u8) -> Result<Self, Error> {
        let frame = Self::decode(bytes)?;
        wire::check_team(frame.team, team)?;
        Ok(frame)
    }

    /// Reads the result of a framing step: a payload, or why the framing layer dropped one.
    ///
    /// # Errors
    /// The framing error, or as [`decode_for_team`](Self::decode_for_team).
    pub fn from_framed(framed: Result<&[u8], FramingError>, team: u8) -> Result<Self, Error> {
        Self::decode_for_team(framed?, team)
    }
}

fn check_distinct(robots: &[RobotCommand]) -> Result<(), Error> {
    for (i, a) in robots.iter().enumerate() {
        if robots[..i].iter().any(|b| b.robot_id == a.robot_id) {
            return Err(Error::DuplicateRobot(a.robot_id));
        }
    }
    Ok(())
}
