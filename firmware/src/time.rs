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
