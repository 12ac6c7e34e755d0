//! Our robots carried forward through the latency: a frame shows where a robot was when it was
//! exposed, but the commands sent since then are already moving it. From the frame's time to
//! now, the robot's wheel speeds are taken to follow the commands in effect (each effective one
//! radio latency after it was sent) with the motors' first-order lag.

use std::collections::VecDeque;

use crate::geom::{RobotModel, Vec2, wrap};

/// The latencies of the forward prediction (the drive model is the [`RobotModel`]'s: its
/// half track and motor lag).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LatencyConfig {
    /// From exposure to the frame reaching the brain, s: assumed only when the loop cannot say
    /// when the frame arrived (a recorded run, a test); a live loop gives the arrival time
    /// and the latency is measured per frame.
    pub vision_latency_s: f64,
    /// From the brain's send to the robot acting on the command, s: on the simulator the
    /// radio's 10 ms, the firmware's 1 kHz control tick, and the 4.2 ms physics step at which
    /// the bytes arrive; 13 ms in all.
    pub command_latency_s: f64,
}

impl Default for LatencyConfig {
    fn default() -> Self {
        Self { vision_latency_s: 0.030, command_latency_s: 0.013 }
    }
}

/// A robot's pose and wheel speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveState {
    /// Position, m.
    pub position: Vec2,
    /// Heading, rad.
    pub heading: f32,
    /// Left and right wheel surface speeds, m/s.
    pub wheels: (f32, f32),
}

impl DriveState {
    /// Velocity of the centre, m/s.
    pub fn velocity(&self) -> Vec2 {
        let v = (self.wheels.0 + self.wheels.1) / 2.0;
        Vec2::new(self.heading.cos(), self.heading.sin()) * v
    }

    /// Turn rate, rad/s, for half track `half_track`.
    pub fn turn_rate(&self, half_track: f32) -> f32 {
        (self.wheels.1 - self.wheels.0) / (2.0 * half_track)
    }
}

/// The wheel commands sent lately, per robot.
#[derive(Debug, Clone, Default)]
pub struct CommandHistory {
    sent: VecDeque<(f64, u8, f32, f32)>,
}

impl CommandHistory {
    /// Records robot `id`'s command, sent at `t_s`.
    pub fn record(&mut self, t_s: f64, id: u8, left: f32, right: f32) {
        self.sent.push_back((t_s, id, left, right));
        // Half a second is far more than any latency.
        while self.sent.front().is_some_and(|(t, ..)| *t < t_s - 0.5) {
            self.sent.pop_front();
        }
    }

    /// `state`, observed at `from_s`, carried forward to `to_s`.
    pub fn forward(
        &self,
        c: &LatencyConfig,
        robot: &RobotModel,
        id: u8,
        mut state: DriveState,
        from_s: f64,
        to_s: f64,
    ) -> DriveState {
        const STEP: f64 = 0.004;
        // This robot's commands, by the time they take effect (sent in time order, so in order
        // of effect too); at each step the last one in effect drives the wheels.
        let mut mine = self
            .sent
            .iter()
            .filter(|e| e.1 == id)
            .map(|&(t, _, l, r)| (t + c.command_latency_s, l, r))
            .peekable();
        let mut current = None;
        let mut t = from_s;
        while t < to_s {
            let dt = STEP.min(to_s - t);
            while let Some((_, l, r)) = mine.next_if(|e| e.0 <= t) {
                current = Some((l, r));
            }
            if let Some((l, r)) = current {
                let k = (dt as f32 / robot.motor_time_constant_s).min(1.0);
                state.wheels.0 += (l - state.wheels.0) * k;
                state.wheels.1 += (r - state.wheels.1) * k;
            }
            let w = state.turn_rate(robot.half_track_m);
            let mid = state.heading + w * dt as f32 / 2.0;
            let v = (state.wheels.0 + state.wheels.1) / 2.0;
            state.position += Vec2::new(mid.cos(), mid.sin()) * v * dt as f32;
            state.heading = wrap(state.heading + w * dt as f32);
            t += dt;
        }
        state
    }
}

/// The wheel speeds that give velocity `v` (m/s) along `heading` and turn rate `w` (rad/s):
/// the forward component of `v` only (a differential drive cannot slide sideways).
pub fn wheels_from_motion(v: Vec2, heading: f32, w: f32, half_track: f32) -> (f32, f32) {
    let fwd = v.dot(Vec2::new(heading.cos(), heading.sin()));
    (fwd - w * half_track, fwd + w * half_track)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_commanded_turn_carries_the_pose_forward() {
        let c = LatencyConfig { command_latency_s: 0.010, ..LatencyConfig::default() };
        let robot = RobotModel { motor_time_constant_s: 1e-3, ..RobotModel::CMUNITED99 };
        let mut h = CommandHistory::default();
        // Spin on the spot at 2 rad/s from t = 0 (effective at 10 ms).
        h.record(0.0, 1, -0.13, 0.13);
        let s = DriveState { position: Vec2::ZERO, heading: 0.0, wheels: (0.0, 0.0) };
        let later = h.forward(&c, &robot, 1, s, 0.0, 0.11);
        assert!((later.heading - 0.2).abs() < 0.01, "{later:?}");
        assert!(later.position.length() < 1e-3);
        // Another robot's commands do not move robot 2.
        let other = h.forward(&c, &robot, 2, s, 0.0, 0.11);
        assert_eq!(other.heading, 0.0);
    }
}
