//! The world model: what the brain believes about the field at the present tick.
//!
//! For now it holds the latest detection of each object; the Kalman filter of the perception
//! work replaces this with filtered, latency-compensated states.

use proto::msg::{DetectionFrame, TeamColor};

/// A point or vector in the field frame, m.
pub type Vec2 = glam::Vec2;

/// One robot as the brain believes it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotBelief {
    /// Robot id.
    pub id: u8,
    /// Position, m.
    pub position: Vec2,
    /// Heading, rad in (-π, π].
    pub heading: f32,
    /// Time of the detection this belief rests on, s.
    pub seen_at_s: f64,
}

/// What the brain believes about the field.
#[derive(Debug, Clone, Default)]
pub struct WorldModel {
    /// The ball's position, m, if ever seen.
    pub ball: Option<Vec2>,
    /// When the ball was last seen, s.
    pub ball_seen_at_s: f64,
    /// Our robots, by id.
    pub ours: Vec<RobotBelief>,
    /// Opponents (position only).
    pub theirs: Vec<Vec2>,
    /// Time of the latest frame, s.
    pub now_s: f64,
}

impl WorldModel {
    /// Takes a camera frame for team `us`, attacking the field's +x goal when `attack_sign`
    /// is +1 and its -x goal when -1; the model is kept in the frame where we attack +x.
    /// Detections with non-finite numbers are dropped.
    pub fn update(&mut self, frame: &DetectionFrame, us: TeamColor, attack_sign: f32) {
        let s = if attack_sign < 0.0 { -1.0 } else { 1.0 };
        let turn = if s < 0.0 { core::f32::consts::PI } else { 0.0 };
        self.now_s = frame.t_capture_s;
        if let Some(b) = frame.ball() {
            let p = Vec2::new(b.x_m, b.y_m) * s;
            if p.is_finite() {
                self.ball = Some(p);
                self.ball_seen_at_s = frame.t_capture_s;
            }
        }
        self.theirs.clear();
        for r in frame.robots() {
            let p = Vec2::new(r.x_m, r.y_m) * s;
            if !p.is_finite() {
                continue;
            }
            if r.team != us {
                self.theirs.push(p);
            } else if r.id_known && r.heading_known && r.heading_rad.is_finite() {
                let belief = RobotBelief {
                    id: r.id,
                    position: p,
                    heading: crate::brain::wrap(r.heading_rad + turn),
                    seen_at_s: frame.t_capture_s,
                };
                match self.ours.iter_mut().find(|o| o.id == r.id) {
                    Some(o) => *o = belief,
                    None => self.ours.push(belief),
                }
            }
        }
    }

    /// Our robot `id`, if ever seen.
    pub fn robot(&self, id: u8) -> Option<&RobotBelief> {
        self.ours.iter().find(|r| r.id == id)
    }
}
