//! Time: microseconds of a free-running 32-bit clock that wraps (every 71.6 minutes).
//! Every comparison goes through `wrapping_sub`, so intervals up to half the range are exact.

/// A reading of the monotonic clock, µs.
pub type Micros = u32;

/// A monotonic time source: the board's timer (SysTick, a 32-bit TIM) or a simulated clock.
pub trait Monotonic {
    /// Now, µs; wraps.
    fn now_us(&self) -> Micros;
}

/// Microseconds from `since` to `now`, across a wrap.
pub const fn elapsed(now: Micros, since: Micros) -> u32 {
    now.wrapping_sub(since)
}

/// Control period of the boards' main loop, µs (1 kHz).
pub const CONTROL_PERIOD_US: u32 = 1_000;

/// Says when a fixed-rate task is due: at most once per `period_us`, without drifting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ticker {
    period_us: u32,
    next: Option<Micros>,
}

impl Ticker {
    /// A ticker whose first tick is due at once.
    pub const fn new(period_us: u32) -> Self {
        Self { period_us, next: None }
    }

    /// Whether a tick is due at `now`; if so, schedules the next one. After a stall longer
    /// than a period it skips the missed ticks rather than firing them in a burst.
    pub fn due(&mut self, now: Micros) -> bool {
        match self.next {
            Some(next) if (now.wrapping_sub(next) as i32) < 0 => false,
            Some(next) if elapsed(now, next) < self.period_us => {
                self.next = Some(next.wrapping_add(self.period_us));
                true
            }
            _ => {
                self.next = Some(now.wrapping_add(self.period_us));
                true
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticker_fires_once_per_period_without_drift_and_skips_after_a_stall() {
        let mut t = Ticker::new(1000);
        assert!(t.due(5));
        assert!(!t.due(500));
        assert!(t.due(1010), "due at 1005");
        assert!(!t.due(2004));
        assert!(t.due(2005), "next at 2005: no drift from the late tick");
        assert!(t.due(9000), "after a stall, one tick");
        assert!(!t.due(9500));
        assert!(t.due(10_000));
    }

    #[test]
    fn ticker_survives_wrap() {
        let mut t = Ticker::new(1000);
        assert!(t.due(u32::MAX - 100));
        assert!(!t.due(u32::MAX));
        assert!(t.due(900));
    }
}
