//! Equation (1) of the paper (section 2.1): wheel velocities that steer a differential-drive
//! robot towards a target direction.
//!
//! With θ the direction of the target point and φ the robot's heading (both in the fixed field
//! frame, counter-clockwise from +x), Δ = θ − φ and
//! (t, r) = (cos²Δ·sgn(cos Δ), sin²Δ·sgn(sin Δ)), v_l = v(t − r), v_r = v(t + r).
//! A target behind the robot (cos Δ < 0) makes t negative: the robot drives backwards towards
//! it rather than turning round, as the equation says.

/// Left and right wheel surface speeds, m/s (+ drives forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSpeeds {
    /// Left wheel, m/s.
    pub left: f32,
    /// Right wheel, m/s.
    pub right: f32,
}

/// Equation (1): wheel speeds for target direction `theta`, heading `phi` (rad) and desired
/// speed `v` (m/s). Each wheel's magnitude is at most |v|.
pub fn wheel_speeds(theta: f32, phi: f32, v: f32) -> WheelSpeeds {
    let delta = theta - phi;
    let (s, c) = delta.sin_cos();
    let t = c * c * sgn(c);
    let r = s * s * sgn(s);
    WheelSpeeds { left: v * (t - r), right: v * (t + r) }
}

fn sgn(x: f32) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    fn close(a: WheelSpeeds, l: f32, r: f32) -> bool {
        (a.left - l).abs() < 1e-5 && (a.right - r).abs() < 1e-5
    }

    #[test]
    fn straight_ahead_drives_both_wheels_forward() {
        assert!(close(wheel_speeds(0.3, 0.3, 1.0), 1.0, 1.0));
    }

    #[test]
    fn target_to_the_left_turns_counter_clockwise_on_the_spot() {
        // Δ = +90°: t = 0, r = 1, so v_l = −v and v_r = +v.
        assert!(close(wheel_speeds(FRAC_PI_2, 0.0, 1.0), -1.0, 1.0));
        assert!(close(wheel_speeds(-FRAC_PI_2, 0.0, 1.0), 1.0, -1.0));
    }

    #[test]
    fn target_behind_drives_backwards() {
        assert!(close(wheel_speeds(PI, 0.0, 1.0), -1.0, -1.0));
    }

    #[test]
    fn diagonal_blends_turn_and_drive() {
        // Δ = 45°: t = r = 1/2, so v_l = 0 and v_r = v.
        assert!(close(wheel_speeds(FRAC_PI_4, 0.0, 2.0), 0.0, 2.0));
        // Δ = 135°: t = −1/2, r = 1/2, so v_l = −v and v_r = 0: backing while turning.
        assert!(close(wheel_speeds(3.0 * FRAC_PI_4, 0.0, 2.0), -2.0, 0.0));
    }

    #[test]
    fn wheel_speeds_never_exceed_v() {
        for i in 0..720 {
            let d = i as f32 * PI / 360.0;
            let w = wheel_speeds(d, 0.0, 1.5);
            assert!(w.left.abs() <= 1.5 + 1e-6 && w.right.abs() <= 1.5 + 1e-6);
        }
    }
}
