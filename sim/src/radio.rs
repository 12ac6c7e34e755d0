//! The radio model: proto bytes from the host reach the robots after a latency.

use std::collections::VecDeque;

/// Radio parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadioConfig {
    /// From the host's send to the robots' UART, s.
    pub latency_s: f64,
}

impl Default for RadioConfig {
    fn default() -> Self {
        Self { latency_s: 0.010 }
    }
}

/// Bytes in flight on one team's radio channel.
#[derive(Debug, Clone, Default)]
pub struct RadioChannel {
    in_flight: VecDeque<(f64, Vec<u8>)>,
}

impl RadioChannel {
    /// Queues `bytes`, sent at `now_s`, for delivery `latency_s` later.
    pub fn send(&mut self, bytes: &[u8], now_s: f64, config: &RadioConfig) {
        self.in_flight.push_back((now_s + config.latency_s, bytes.to_vec()));
    }

    /// Hands every chunk due by `now_s` to `deliver`, in order of sending.
    pub fn deliver_due(&mut self, now_s: f64, mut deliver: impl FnMut(&[u8])) {
        while self.in_flight.front().is_some_and(|(t, _)| *t <= now_s) {
            if let Some((_, bytes)) = self.in_flight.pop_front() {
                deliver(&bytes);
            }
        }
    }
}
