//! The battery's voltage, read through a resistor divider into an ADC pin, for telemetry's
//! `battery_mv` (issue 14): the divider's arithmetic, and a monitor that samples every
//! [`SAMPLE_PERIOD`] and smooths the dips the motors' current draws with a first-order filter
//! ([`SMOOTHING_SHIFT`]). Until the first good sample the monitor reports 0 mV, which the host
//! reads as "not measured".

use crate::time::{Duration, Instant};

/// The ADC at the seam (embedded-hal 1.0 has no ADC trait): the voltage at the divider's tap,
/// mV, the board's ADC reference already accounted for.
pub trait BatteryAdc {
    /// Why a reading failed.
    type Error;
    /// One reading of the tap, mV.
    ///
    /// # Errors
    /// The ADC could not convert.
    fn read_tap_mv(&mut self) -> Result<u16, Self::Error>;
}

/// A resistor divider: `top_ohm` from the battery's + to the tap, `bottom_ohm` from the tap to
/// ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Divider {
    /// Battery + to the tap, Ω.
    pub top_ohm: u32,
    /// The tap to ground, Ω.
    pub bottom_ohm: u32,
}

impl Divider {
    /// The Black Pill's (firmware/README.md): 100 kΩ over 33 kΩ, a 100 nF capacitor across the
    /// 33 kΩ for the ADC's sampling. 3.3 V at the tap is 13.3 V at the battery, so a 2S (8.4 V)
    /// or a full 3S (12.6 V) lithium pack stays in range; 3.2 mV a step of the 12-bit ADC.
    pub const BLACKPILL: Self = Self { top_ohm: 100_000, bottom_ohm: 33_000 };

    /// The battery's voltage for `tap_mv` at the tap, mV (at most `u16::MAX`).
    pub const fn battery_mv(&self, tap_mv: u16) -> u16 {
        if self.bottom_ohm == 0 {
            return u16::MAX;
        }
        let total = self.top_ohm as u64 + self.bottom_ohm as u64;
        let mv = tap_mv as u64 * total / self.bottom_ohm as u64;
        if mv > u16::MAX as u64 { u16::MAX } else { mv as u16 }
    }
}

/// How often the battery is sampled.
pub const SAMPLE_PERIOD: Duration = Duration::from_millis(10);

/// The filter's weight of a new sample, 2^-`SMOOTHING_SHIFT` (1/8: a time constant of about 8
/// samples, 80 ms, long beside a motor's start-up dip, short beside a pack's discharge).
pub const SMOOTHING_SHIFT: u32 = 3;

/// Samples the battery and keeps its smoothed voltage.
#[derive(Debug, Clone)]
pub struct BatteryMonitor {
    divider: Divider,
    next: Option<Instant>,
    /// The smoothed battery voltage, mV × 2^`SMOOTHING_SHIFT`.
    filtered: Option<u32>,
}

impl BatteryMonitor {
    /// A monitor of a battery behind `divider`; its first sample is due at once.
    pub const fn new(divider: Divider) -> Self {
        Self { divider, next: None, filtered: None }
    }

    /// Samples `adc` when a sample is due at `now` (the first at once, then every
    /// [`SAMPLE_PERIOD`]). A failed reading leaves the voltage as it was.
    ///
    /// # Errors
    /// The ADC failed (for the board to count; the Black Pill's conversion cannot fail).
    pub fn poll<A: BatteryAdc>(&mut self, adc: &mut A, now: Instant) -> Result<(), A::Error> {
        if self.next.is_some_and(|next| now.is_before(next)) {
            return Ok(());
        }
        self.next = Some(now + SAMPLE_PERIOD);
        let mv = u32::from(self.divider.battery_mv(adc.read_tap_mv()?));
        self.filtered = Some(match self.filtered {
            None => mv << SMOOTHING_SHIFT,
            // f += (x - f) / 2^k, in units of 2^-k mV.
            Some(f) => f - (f >> SMOOTHING_SHIFT) + mv,
        });
        Ok(())
    }

    /// The smoothed battery voltage, mV; 0 before the first good sample.
    pub fn millivolts(&self) -> u16 {
        self.filtered.map_or(0, |f| u16::try_from(f >> SMOOTHING_SHIFT).unwrap_or(u16::MAX))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An ADC that returns the readings given, then fails.
    struct Readings<'a>(&'a [u16]);

    impl BatteryAdc for Readings<'_> {
        type Error = ();
        fn read_tap_mv(&mut self) -> Result<u16, ()> {
            let (&first, rest) = self.0.split_first().ok_or(())?;
            self.0 = rest;
            Ok(first)
        }
    }

    fn at_ms(ms: u32) -> Instant {
        Instant::from_micros(ms * 1000)
    }

    #[test]
    fn the_divider_scales_the_tap_to_the_battery() {
        let d = Divider::BLACKPILL;
        // 8.4 V (a full 2S pack) puts 2084 mV on the tap.
        assert_eq!(d.battery_mv(2084), 8399);
        assert_eq!(d.battery_mv(3300), 13300);
        assert_eq!(d.battery_mv(0), 0);
        assert_eq!(Divider { top_ohm: 1_000_000, bottom_ohm: 1 }.battery_mv(3300), u16::MAX, "saturates");
        assert_eq!(Divider { top_ohm: 1, bottom_ohm: 0 }.battery_mv(1), u16::MAX, "no divide by zero");
    }

    #[test]
    fn zero_until_read_then_the_first_sample_then_smoothed() {
        let mut m = BatteryMonitor::new(Divider { top_ohm: 0, bottom_ohm: 1 });
        assert_eq!(m.millivolts(), 0, "not measured yet");
        let mut adc = Readings(&[8000, 7000, 7000]);
        m.poll(&mut adc, at_ms(0)).expect("read");
        assert_eq!(m.millivolts(), 8000, "the first sample is taken whole");
        m.poll(&mut adc, at_ms(5)).expect("not due");
        assert_eq!(m.millivolts(), 8000, "no sample before the period");
        m.poll(&mut adc, at_ms(10)).expect("read");
        assert_eq!(m.millivolts(), 7875, "an eighth of the way to 7000");
        m.poll(&mut adc, at_ms(20)).expect("read");
        assert_eq!(m.millivolts(), 7765);
        assert!(m.poll(&mut adc, at_ms(30)).is_err(), "the ADC's failure is told");
        assert_eq!(m.millivolts(), 7765, "and the last voltage kept");
    }

    #[test]
    fn a_steady_voltage_is_reported_as_it_is_and_a_step_settles() {
        let mut m = BatteryMonitor::new(Divider::BLACKPILL);
        let mut t = 0;
        let mut steady = Readings(&[1900; 50]);
        for _ in 0..50 {
            m.poll(&mut steady, at_ms(t)).expect("read");
            t += 10;
        }
        let v = Divider::BLACKPILL.battery_mv(1900);
        assert_eq!(m.millivolts(), v);
        // A step down of the pack settles within 40 samples (0.4 s) to within 1 %.
        let mut lower = Readings(&[1700; 40]);
        for _ in 0..40 {
            m.poll(&mut lower, at_ms(t)).expect("read");
            t += 10;
        }
        let w = Divider::BLACKPILL.battery_mv(1700);
        assert!(m.millivolts().abs_diff(w) < w / 100, "{} against {w}", m.millivolts());
    }
}
