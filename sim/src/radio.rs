//! The radio model: proto bytes from the host reach the robots after a latency, and a sent
//! frame may be lost.

use std::collections::VecDeque;

use rand::RngExt;
use rand_pcg::Pcg64;

/// Radio parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadioConfig {
    /// From the host's send to the robots' UART, s.
    pub latency_s: f64,
    /// Chance that one send (one command frame) is lost whole.
    pub loss_probability: f64,
}

impl Default for RadioConfig {
    fn default() -> Self {
        Self { latency_s: 0.010, loss_probability: 0.01 }
    }
}

/// Bytes in flight on one team's radio channel.
#[derive(Debug, Clone, Default)]
pub struct RadioChannel {
    in_flight: VecDeque<(f64, Vec<u8>)>,
}

impl RadioChannel {
    /// Queues `bytes`, sent at `now_s`, for delivery `latency_s` later, unless the draw from
    /// `rng` loses them.
    pub fn send(&mut self, bytes: &[u8], now_s: f64, config: &RadioConfig, rng: &mut Pcg64) {
        if rng.random_bool(config.loss_probability.clamp(0.0, 1.0)) {
            return;
        }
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
