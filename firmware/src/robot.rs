//! One robot's core, tying the link and the failsafe together in one tick.

use proto::RobotCommand;

use crate::{Failsafe, Link};

/// Wheel surface speed set-points, mm/s (+ drives the robot forward).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WheelTargets {
    /// Left wheel, mm/s.
    pub left_mm_s: i16,
    /// Right wheel, mm/s.
    pub right_mm_s: i16,
}

/// The firmware core of one robot: radio bytes in, wheel set-points out.
#[derive(Debug, Clone)]
pub struct RobotCore {
    link: Link,
    failsafe: Failsafe,
    command: Option<RobotCommand>,
}

impl RobotCore {
    /// The core of robot `robot_id` of team `team`, with the given failsafe.
    pub const fn new(robot_id: u8, team: u8, failsafe: Failsafe) -> Self {
        Self { link: Link::new(robot_id, team), failsafe, command: None }
    }

    /// The radio link (its counters).
    pub const fn link(&self) -> &Link {
        &self.link
    }

    /// Takes one radio byte received at `now_ms`.
    pub fn on_byte(&mut self, byte: u8, now_ms: u32) {
        if !self.failsafe.is_live(now_ms) {
            self.link.resync();
        }
        if let Some(cmd) = self.link.push(byte) {
            self.command = Some(cmd);
            self.failsafe.feed(now_ms);
        }
    }

    /// Takes a run of radio bytes received at `now_ms`.
    pub fn on_bytes(&mut self, bytes: &[u8], now_ms: u32) {
        for &b in bytes {
            self.on_byte(b, now_ms);
        }
    }

    /// The wheel set-points in force at `now_ms`: the last command, or zero when the failsafe
    /// has tripped.
    pub fn wheel_targets(&self, now_ms: u32) -> WheelTargets {
        match self.command {
            Some(c) if self.failsafe.is_live(now_ms) => {
                WheelTargets { left_mm_s: c.v_left_mm_s, right_mm_s: c.v_right_mm_s }
            }
            _ => WheelTargets::default(),
        }
    }
}
