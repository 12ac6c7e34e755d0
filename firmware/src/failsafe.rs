//! The failsafe: no valid command for a while means stop.
//!
//! Nothing moves at power-up until the first valid frame, and the motors brake to zero when no
//! valid frame has come for the timeout (default [`DEFAULT_TIMEOUT_US`]).

use crate::time::{Micros, elapsed};

/// Default time without a valid frame after which the robot stops, µs (100 ms).
pub const DEFAULT_TIMEOUT_US: u32 = 100_000;

/// Watchdog over the radio commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Failsafe {
    timeout_us: u32,
    last_valid: Option<Micros>,
}

impl Default for Failsafe {
    fn default() -> Self {
        Self::new(DEFAULT_TIMEOUT_US)
    }
}

impl Failsafe {
    /// A watchdog that trips `timeout_us` after the last valid frame; tripped at power-up.
    pub const fn new(timeout_us: u32) -> Self {
        Self { timeout_us, last_valid: None }
    }

    /// The configured timeout, µs.
    pub const fn timeout_us(&self) -> u32 {
        self.timeout_us
    }

    /// Records a valid frame at `now`.
    pub fn feed(&mut self, now: Micros) {
        self.last_valid = Some(now);
    }

    /// Whether the robot may move at `now`. Once tripped it stays tripped until the next
    /// valid frame, even if the clock wraps round to the old reading.
    pub fn is_live(&mut self, now: Micros) -> bool {
        match self.last_valid {
            Some(t) if elapsed(now, t) < self.timeout_us => true,
            _ => {
                self.last_valid = None;
                false
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_at_power_up_live_after_a_frame_dead_after_timeout() {
        let mut f = Failsafe::new(100_000);
        assert!(!f.is_live(0));
        f.feed(10);
        assert!(f.is_live(10));
        assert!(f.is_live(100_009));
        assert!(!f.is_live(100_010));
        // Tripped stays tripped, even when the clock comes round again.
        assert!(!f.is_live(20));
    }

    #[test]
    fn survives_clock_wrap() {
        let mut f = Failsafe::new(100_000);
        f.feed(u32::MAX - 20_000);
        assert!(f.is_live(50_000));
        assert!(!f.is_live(80_000));
    }
}
