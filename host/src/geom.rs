//! Basic geometry every other module imports: vectors, the angle wrap, and the flip between
//! the field frame and the brain's frame.
//!
//! The field frame is the camera's (origin at the centre, +x towards the goal the yellow team
//! attacks in the first half, angles counter-clockwise from +x, metres and radians). The brain
//! works in its own frame, in which our team attacks +x: the same frame turned by π when we
//! attack the goal at -x ([`AttackFrame`]).

pub use proto::geom::{BallModel, FieldGeometry, RobotModel, wrap_angle as wrap};

/// A point or vector, m (or m/s).
pub type Vec2 = glam::Vec2;

/// How far `robot`'s square body reaches from its centre along the x axis (and along y) when it
/// faces `heading` (rad): the half size square on, the corner's √2 times it at 45°, m.
pub fn body_extent(robot: &RobotModel, heading: f32) -> f32 {
    body_extent_facing(robot, Vec2::from_angle(heading))
}

/// [`body_extent`] for a robot facing along the unit vector `facing`, m.
pub fn body_extent_facing(robot: &RobotModel, facing: Vec2) -> f32 {
    robot.half_size_m * (facing.x.abs() + facing.y.abs())
}

/// The turn between the field frame and the brain's frame (we attack +x). The turn is by 0 or
/// π, so it is its own inverse: the same calls take field to brain and brain to field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttackFrame {
    sign: f32,
}

impl AttackFrame {
    /// Attacking the field's +x goal: the brain's frame is the field's.
    pub const PLUS_X: Self = Self { sign: 1.0 };

    /// We attack the field's +x goal when `attack_sign` is +1 (or any non-negative number),
    /// its -x goal when negative.
    pub fn new(attack_sign: f32) -> Self {
        Self { sign: if attack_sign < 0.0 { -1.0 } else { 1.0 } }
    }

    /// +1 when we attack the field's +x goal, -1 when its -x goal.
    pub fn sign(&self) -> f32 {
        self.sign
    }

    /// A point or vector turned between the frames.
    pub fn point(&self, p: Vec2) -> Vec2 {
        p * self.sign
    }

    /// A heading turned between the frames, rad in (-π, π].
    pub fn heading(&self, h: f32) -> f32 {
        if self.sign < 0.0 { wrap(h + core::f32::consts::PI) } else { wrap(h) }
    }
}

impl Default for AttackFrame {
    fn default() -> Self {
        Self::PLUS_X
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flip_is_its_own_inverse() {
        let f = AttackFrame::new(-1.0);
        let p = Vec2::new(0.3, -0.2);
        assert_eq!(f.point(p), Vec2::new(-0.3, 0.2));
        assert_eq!(f.point(f.point(p)), p);
        for h in [0.0f32, 1.0, -2.5, 3.1] {
            assert!((f.heading(f.heading(h)) - h).abs() < 1e-5, "{h}");
            assert!((wrap(f.heading(h) - h).abs() - core::f32::consts::PI).abs() < 1e-5);
        }
        let same = AttackFrame::new(1.0);
        assert_eq!((same.point(p), same.heading(0.5)), (p, 0.5));
    }
}
