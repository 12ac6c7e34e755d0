//! Standing ground against a push: the robot drives straight along its own axis into what it
//! is braced against (a ball an opponent pushes at it), without turning. A robot told to stand
//! still only brakes, and a braked wheel's force grows with the speed it is pushed at: an
//! opponent at full traction pushed our goalie and the ball along our goal line into the goal
//! at 0.3 to 0.5 m/s. Driving into the ball, the robot meets the push with its own traction.

use super::{Action, Context};
use crate::{
    control::{diff_drive::WheelSpeeds, motion::Pose},
    geom::Vec2,
};

/// Configuration of [`press`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PressConfig {
    /// Wheel speed asked for, m/s: above the speed at which a wheel held at rest gives its whole
    /// traction (friction × g × the motor's time constant, 0.63 m/s for the simulator's robot),
    /// so that the robot pushes back with all it has.
    pub speed_m_s: f32,
}

impl Default for PressConfig {
    fn default() -> Self {
        Self { speed_m_s: 0.8 }
    }
}

/// The point `toward` in the robot's body frame: (forward, left), m.
fn body(pose: Pose, toward: Vec2) -> Vec2 {
    Vec2::from_angle(-pose.heading).rotate(toward - pose.position)
}

/// Whether `toward` lies in front of one of the two flat faces (front or back) of a robot of
/// half size `half_size_m` at `pose`, so that driving straight meets it with a face.
pub fn on_a_face(half_size_m: f32, pose: Pose, toward: Vec2) -> bool {
    body(pose, toward).y.abs() <= half_size_m
}

/// The unit direction the robot at `pose` drives in to press `toward`: forward or back along its
/// axis, whichever faces it.
pub fn direction(pose: Pose, toward: Vec2) -> Vec2 {
    let f = Vec2::from_angle(pose.heading);
    if body(pose, toward).x >= 0.0 { f } else { -f }
}

/// Drives straight at `toward` along the robot's axis (forward or back), or stands still when
/// `toward` is beside the robot, not in front of a face (driving would not meet it).
pub fn press(cx: &Context, cfg: &PressConfig, pose: Pose, toward: Vec2) -> Action {
    if !(toward.is_finite() && on_a_face(cx.robot.half_size_m, pose, toward)) {
        return Action::STILL;
    }
    let v = cfg.speed_m_s.copysign(body(pose, toward).x);
    Action::drive(WheelSpeeds { left: v, right: v })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skills::with_context;

    #[test]
    fn a_robot_presses_with_the_face_towards_the_ball_and_never_turns() {
        with_context(|cx, cfg| {
            let pose = Pose { position: Vec2::ZERO, heading: core::f32::consts::FRAC_PI_2, reversing: false };
            // Ahead (+y for a robot facing +y): both wheels forward at the press speed.
            let a = press(cx, &cfg.press, pose, Vec2::new(0.03, 0.11));
            assert_eq!(a.wheels, WheelSpeeds { left: 0.8, right: 0.8 });
            assert_eq!(a.kick, None);
            // Behind: both back.
            let a = press(cx, &cfg.press, pose, Vec2::new(-0.05, -0.11));
            assert_eq!(a.wheels, WheelSpeeds { left: -0.8, right: -0.8 });
            assert_eq!(direction(pose, Vec2::new(-0.05, -0.11)), -Vec2::from_angle(pose.heading));
            // Beside it: driving would not meet it; still.
            assert_eq!(press(cx, &cfg.press, pose, Vec2::new(0.12, 0.0)), Action::STILL);
            assert_eq!(press(cx, &cfg.press, pose, Vec2::new(f32::NAN, 0.1)), Action::STILL);
        });
    }
}
