//! The failsafe: no valid command for a while means stop.
//!
//! Nothing moves at power-up until the first valid frame, and the motors brake to zero when no
//! valid frame has come for [`Failsafe::timeout_ms`].

/// Default time without a valid frame after which the robot stops, ms.
pub const DEFAULT_TIMEOUT_MS: u32 = 100;

/// Watchdog over the radio commands. Times are milliseconds of a monotonic clock that wraps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Failsafe {
    timeout_ms: u32,
    last_valid_ms: Option<u32>,
}

impl Default for Failsafe {
    fn default() -> Self {
        Self::new(DEFAULT_TIMEOUT_MS)
    }
}

impl Failsafe {
    /// A watchdog that trips `timeout_ms` after the last valid frame; tripped at power-up.
    pub const fn new(timeout_ms: u32) -> Self {
        Self { timeout_ms, last_valid_ms: None }
    }

    /// The configured timeout, ms.
    pub const fn timeout_ms(&self) -> u32 {
        self.timeout_ms
    }

    /// Records a valid frame at `now_ms`.
    pub fn feed(&mut self, now_ms: u32) {
        self.last_valid_ms = Some(now_ms);
    }

    /// Whether the robot may move at `now_ms`.
    pub fn is_live(&self, now_ms: u32) -> bool {
        self.last_valid_ms.is_some_and(|t| now_ms.wrapping_sub(t) < self.timeout_ms)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_at_power_up_live_after_a_frame_dead_after_timeout() {
        let mut f = Failsafe::new(100);
        assert!(!f.is_live(0));
        f.feed(10);
        assert!(f.is_live(10));
        assert!(f.is_live(109));
        assert!(!f.is_live(110));
    }

    #[test]
    fn survives_clock_wrap() {
        let mut f = Failsafe::new(100);
        f.feed(u32::MAX - 20);
        assert!(f.is_live(50));
        assert!(!f.is_live(80));
    }
}
