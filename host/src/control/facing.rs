//! The kicker-face choice (section 4, "preferred side"): a robot whose task kicks leads with
//! its kicker face; any other may lead with its back when T̂ says that is clearly faster, and
//! keeps the face it leads with unless the other is better by a margin (no dithering).

use super::diff_drive::WheelSpeeds;

/// Which faces the robot may lead with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Facing {
    /// The kicker face only (tasks that kick: the kicker must meet the ball, section 4).
    Forward,
    /// Either: backwards when that is clearly faster.
    Either,
}

/// Whether to lead with the back, given T̂ leading with the front (`forward_s`) and with the
/// back (`backward_s`), whether the robot leads with its back now, and the margin (s) by which
/// the other face must be better before the robot changes: the hysteresis that keeps it from
/// dithering between faces.
pub fn prefer_back(forward_s: f32, backward_s: f32, reversing: bool, margin_s: f32) -> bool {
    if reversing { backward_s < forward_s + margin_s } else { backward_s + margin_s < forward_s }
}

/// A robot whose wheels' mean speed is above this shows which face it leads with; slower (a
/// turn on the spot, a stop) it keeps the face it led with last, m/s.
pub const FACE_SHOWN_M_S: f32 = 0.01;

/// Whether a robot that led with its back (`was`) leads with it after being sent `wheels`:
/// read off their mean, kept through turns on the spot, whose wheels say nothing of the face.
/// (Read off every command's wheels, a robot turning on the spot by an obstacle lost the
/// hysteresis of [`prefer_back`], changed face every half turn and spun.)
pub fn leads_with_back(was: bool, wheels: WheelSpeeds) -> bool {
    let mean = 0.5 * (wheels.left + wheels.right);
    if mean.abs() > FACE_SHOWN_M_S { mean < 0.0 } else { was }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_face_is_kept_through_a_turn_on_the_spot() {
        let w = |left, right| WheelSpeeds { left, right };
        assert!(leads_with_back(false, w(-0.3, -0.2)));
        assert!(!leads_with_back(true, w(0.3, 0.2)));
        assert!(leads_with_back(true, w(-0.5, 0.5)), "turning on the spot: still the back");
        assert!(!leads_with_back(false, w(0.5, -0.5)));
        assert!(leads_with_back(true, w(0.0, 0.0)), "stopped");
    }

    #[test]
    fn the_face_changes_only_past_the_margin() {
        assert!(!prefer_back(1.0, 0.95, false, 0.1), "not clearly faster");
        assert!(prefer_back(1.0, 0.85, false, 0.1));
        assert!(prefer_back(1.0, 1.05, true, 0.1), "keeps the back within the margin");
        assert!(!prefer_back(1.0, 1.15, true, 0.1));
    }
}
