//! The command packer: the brain's wheel commands to proto command-frame bytes.

use proto::{
    CommandFlags, CommandFrame, RobotCommand, downlink,
    msg::{CommandSet, MAX_COMMANDS},
};

/// Packs each tick's commands into one proto command frame, numbering the frames; when asked,
/// every `telemetry_every`-th frame asks one of its robots, in turn, for a telemetry frame (the
/// robots share one radio channel back, so one answers at a time).
#[derive(Debug, Clone)]
pub struct CommandPacker {
    team_link_id: u8,
    seq: u16,
    telemetry_every: u16,
    polled: u32,
}

/// One tick's bytes, and what could not be sent.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Packed {
    /// The frame as it goes on the wire (COBS and delimiter included).
    pub bytes: Vec<u8>,
    /// Robots whose command was dropped because it held a non-finite number; they receive
    /// no record this tick, so their firmware holds the previous command until its failsafe.
    pub rejected: heapless::Vec<u8, MAX_COMMANDS>,
}

impl CommandPacker {
    /// A packer for the link `team_link_id`, starting at sequence number 0.
    pub fn new(team_link_id: u8) -> Self {
        Self { team_link_id, seq: 0, telemetry_every: 0, polled: 0 }
    }

    /// The same, asking for telemetry every `every`-th frame (0: never).
    pub fn with_telemetry_every(self, every: u16) -> Self {
        Self { telemetry_every: every, ..self }
    }

    /// Packs up to [`proto::MAX_ROBOTS`] commands (any more are dropped and reported).
    pub fn pack(&mut self, commands: &CommandSet) -> Packed {
        let mut frame = CommandFrame { team: self.team_link_id, seq: self.seq, ..Default::default() };
        let mut rejected = heapless::Vec::new();
        for c in commands.commands() {
            let record = match (mm_s(c.left_m_s), mm_s(c.right_m_s), kick_power(c.kick())) {
                (Some(l), Some(r), Some(k)) => RobotCommand {
                    robot_id: c.robot_id,
                    v_left_mm_s: l,
                    v_right_mm_s: r,
                    kick_power: k,
                    flags: if c.kick().is_some() { CommandFlags::KICK } else { CommandFlags::empty() },
                },
                _ => {
                    // A set holds at most MAX_COMMANDS, so the list always has room.
                    let _ = rejected.push(c.robot_id);
                    continue;
                }
            };
            if frame.command_for(c.robot_id).is_some() || frame.robots.push(record).is_err() {
                let _ = rejected.push(c.robot_id);
            }
        }
        if self.telemetry_every > 0
            && self.seq.is_multiple_of(self.telemetry_every)
            && !frame.robots.is_empty()
        {
            let k = self.polled as usize % frame.robots.len();
            frame.robots[k].flags = frame.robots[k].flags.union(CommandFlags::TELEMETRY);
            self.polled = self.polled.wrapping_add(1);
        }
        self.seq = self.seq.wrapping_add(1);
        let mut out = [0; downlink::MAX_WIRE_LEN];
        // Records are distinct by construction, so encoding cannot fail.
        let bytes = frame.to_wire(&mut out).map(<[u8]>::to_vec).unwrap_or_default();
        Packed { bytes, rejected }
    }
}

/// m/s to the wire's mm/s, saturating at the i16 range; `None` for NaN or infinity.
fn mm_s(v: f32) -> Option<i16> {
    // `as` saturates, and the range check above it keeps the rounding honest.
    v.is_finite().then(|| (v * 1000.0).round().clamp(f32::from(i16::MIN), f32::from(i16::MAX)) as i16)
}

/// A kick strength in 0..=1 to the wire's 0..=255; no kick is 0. `None` for a non-finite kick.
fn kick_power(kick: Option<f32>) -> Option<u8> {
    match kick {
        None => Some(0),
        Some(k) if k.is_finite() => Some((k.clamp(0.0, 1.0) * 255.0).round() as u8),
        Some(_) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proto::{FrameDecoder, msg::WheelCommand};

    fn set(commands: &[WheelCommand]) -> CommandSet {
        let mut s = CommandSet::empty(0.0);
        for c in commands {
            assert!(s.push(*c));
        }
        s
    }

    fn decode(bytes: &[u8]) -> CommandFrame {
        let mut d = FrameDecoder::<64>::new();
        let mut out = None;
        d.feed(bytes, |r| out = Some(CommandFrame::from_framed(r, 1).expect("valid")));
        out.expect("one frame")
    }

    #[test]
    fn packs_converts_and_numbers_frames() {
        let mut p = CommandPacker::new(1);
        let cmds =
            set(&[WheelCommand::new(0, 0.5, -1.25, None), WheelCommand::new(3, 100.0, -100.0, Some(0.5))]);
        let f = decode(&p.pack(&cmds).bytes);
        assert_eq!(f.seq, 0);
        assert_eq!((f.robots[0].v_left_mm_s, f.robots[0].v_right_mm_s), (500, -1250));
        assert_eq!((f.robots[1].v_left_mm_s, f.robots[1].v_right_mm_s), (i16::MAX, i16::MIN));
        assert!(f.robots[1].kicks() && f.robots[1].kick_power == 128);
        assert_eq!(decode(&p.pack(&cmds).bytes).seq, 1);
    }

    #[test]
    fn telemetry_is_asked_of_one_robot_at_a_time_in_turn() {
        let cmds = set(&[
            WheelCommand::new(0, 0.1, 0.1, None),
            WheelCommand::new(1, 0.1, 0.1, Some(0.3)),
            WheelCommand::new(4, 0.1, 0.1, None),
        ]);
        let mut p = CommandPacker::new(1).with_telemetry_every(2);
        let asked: Vec<Vec<u8>> = (0..8)
            .map(|_| {
                let f = decode(&p.pack(&cmds).bytes);
                f.robots.iter().filter(|r| r.wants_telemetry()).map(|r| r.robot_id).collect()
            })
            .collect();
        assert_eq!(asked, [vec![0], vec![], vec![1], vec![], vec![4], vec![], vec![0], vec![]]);
        // The kick stays a kick.
        assert!(decode(&CommandPacker::new(1).with_telemetry_every(1).pack(&cmds).bytes).robots[1].kicks());
        // Off by default.
        let mut p = CommandPacker::new(1);
        assert!(decode(&p.pack(&cmds).bytes).robots.iter().all(|r| !r.wants_telemetry()));
    }

    #[test]
    fn non_finite_commands_are_never_sent() {
        let mut p = CommandPacker::new(1);
        let cmds = set(&[
            WheelCommand::new(0, f32::NAN, 0.0, None),
            WheelCommand::new(1, 0.1, 0.1, Some(f32::INFINITY)),
            WheelCommand::new(2, 0.1, 0.1, None),
        ]);
        let packed = p.pack(&cmds);
        assert_eq!(packed.rejected.as_slice(), &[0, 1]);
        let f = decode(&packed.bytes);
        assert_eq!(f.robots.len(), 1);
        assert_eq!(f.robots[0].robot_id, 2);
    }
}
