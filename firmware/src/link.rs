//! The radio link: bytes in, this robot's command out.
//!
//! Bytes are fed one at a time, as a UART receive interrupt delivers them, into proto's stream
//! decoder. A frame is applied only if it decodes (CRC, version, lengths), belongs to this
//! robot's team, is newer than the last one taken (so a repeated or reordered frame changes
//! nothing), and carries a record for this robot id.

use proto::{CommandFrame, FrameDecoder, RobotCommand, downlink};

/// Counters of what the link has seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LinkStats {
    /// Frames of this team that were new and carried a record for this robot.
    pub accepted: u32,
    /// Frames dropped for any reason: framing, CRC, version, length, another team, stale or
    /// repeated sequence number.
    pub rejected: u32,
    /// Sequence number of the last frame of this team taken.
    pub last_seq: u16,
}

/// This robot's end of the radio link.
#[derive(Debug, Clone)]
pub struct Link {
    robot_id: u8,
    team: u8,
    decoder: FrameDecoder<{ downlink::MAX_WIRE_LEN }>,
    last_seq: Option<u16>,
    stats: LinkStats,
}

impl Link {
    /// The link of robot `robot_id` of team `team`.
    pub const fn new(robot_id: u8, team: u8) -> Self {
        Self {
            robot_id,
            team,
            decoder: FrameDecoder::new(),
            last_seq: None,
            stats: LinkStats { accepted: 0, rejected: 0, last_seq: 0 },
        }
    }

    /// This robot's id.
    pub const fn robot_id(&self) -> u8 {
        self.robot_id
    }

    /// This robot's team / link id.
    pub const fn team(&self) -> u8 {
        self.team
    }

    /// What the link has counted so far.
    pub const fn stats(&self) -> LinkStats {
        self.stats
    }

    /// Forgets the last sequence number, so that the next valid frame is taken whatever its
    /// number (after the failsafe has tripped, a restarted host starts counting again).
    pub fn resync(&mut self) {
        self.last_seq = None;
    }

    /// Takes one received byte; returns this robot's command when the byte completes a frame
    /// that passes every check.
    pub fn push(&mut self, byte: u8) -> Option<RobotCommand> {
        let framed = self.decoder.push(byte)?;
        let frame = match CommandFrame::from_framed(framed, self.team) {
            Ok(f) => f,
            Err(_) => {
                self.stats.rejected = self.stats.rejected.wrapping_add(1);
                return None;
            }
        };
        if let Some(last) = self.last_seq
            && !is_newer(frame.seq, last)
        {
            self.stats.rejected = self.stats.rejected.wrapping_add(1);
            return None;
        }
        self.last_seq = Some(frame.seq);
        self.stats.last_seq = frame.seq;
        let cmd = frame.command_for(self.robot_id).copied()?;
        self.stats.accepted = self.stats.accepted.wrapping_add(1);
        Some(cmd)
    }

    /// Takes a run of received bytes; returns the last command they complete, if any.
    pub fn push_all(&mut self, bytes: &[u8]) -> Option<RobotCommand> {
        bytes.iter().fold(None, |last, &b| self.push(b).or(last))
    }
}

/// Serial-number order (RFC 1982) on u16: `a` is newer than `b` when it is ahead by less than
/// half the range, so the order survives wrap-around.
pub const fn is_newer(a: u16, b: u16) -> bool {
    let d = a.wrapping_sub(b);
    d != 0 && d < 0x8000
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::vec::Vec;

    use super::*;
    use proto::CommandFlags;

    fn wire(team: u8, seq: u16, ids: &[u8]) -> Vec<u8> {
        let mut f = CommandFrame { team, seq, ..Default::default() };
        for &id in ids {
            let r = RobotCommand {
                robot_id: id,
                v_left_mm_s: 100 + i16::from(id),
                v_right_mm_s: -200,
                kick_power: 9,
                flags: CommandFlags::KICK,
            };
            f.robots.push(r).expect("fits");
        }
        let mut out = [0; downlink::MAX_WIRE_LEN];
        f.to_wire(&mut out).expect("encodes").to_vec()
    }

    #[test]
    fn takes_its_own_record_byte_by_byte() {
        let mut link = Link::new(2, 7);
        let cmd = link.push_all(&wire(7, 1, &[0, 1, 2, 3, 4])).expect("command");
        assert_eq!((cmd.robot_id, cmd.v_left_mm_s, cmd.v_right_mm_s), (2, 102, -200));
        assert_eq!(link.stats(), LinkStats { accepted: 1, rejected: 0, last_seq: 1 });
    }

    #[test]
    fn ignores_other_teams_other_robots_and_stale_frames() {
        let mut link = Link::new(2, 7);
        assert_eq!(link.push_all(&wire(8, 1, &[2])), None, "another team");
        assert_eq!(link.push_all(&wire(7, 5, &[0, 1])), None, "no record for robot 2");
        assert_eq!(link.push_all(&wire(7, 5, &[2])), None, "repeated sequence number");
        assert_eq!(link.push_all(&wire(7, 4, &[2])), None, "older sequence number");
        assert!(link.push_all(&wire(7, 6, &[2])).is_some());
        assert_eq!(link.stats(), LinkStats { accepted: 1, rejected: 3, last_seq: 6 });
    }

    #[test]
    fn sequence_order_survives_wrap_and_resync() {
        let mut link = Link::new(0, 0);
        assert!(link.push_all(&wire(0, u16::MAX, &[0])).is_some());
        assert!(link.push_all(&wire(0, 0, &[0])).is_some(), "0 follows 65535");
        assert!(link.push_all(&wire(0, 40_000, &[0])).is_none(), "half the range back is old");
        link.resync();
        assert!(link.push_all(&wire(0, 40_000, &[0])).is_some());
    }

    #[test]
    fn garbage_is_counted_and_then_the_link_is_in_step() {
        let mut link = Link::new(1, 1);
        assert_eq!(link.push_all(&[0x55, 0x13, 0x00, 0xFF, 0x02, 0x00]), None);
        assert_eq!(link.stats().rejected, 2);
        assert!(link.push_all(&wire(1, 1, &[1])).is_some());
    }
}
