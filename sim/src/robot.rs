//! Differential-drive robots: a rigid body pushed by forces at its two wheels, with a
//! first-order motor model, a traction limit and lateral grip. Each robot runs the real
//! firmware core, which turns radio bytes into wheel set-points.

use rapier2d::prelude::{RigidBody, Vector};

/// Physical parameters of one robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotParams {
    /// Half the side of the square body, m (RoboCup-99: within an 18 cm footprint).
    pub half_size: f32,
    /// Mass, kg.
    pub mass: f32,
    /// Distance from the centre to each wheel's contact point, m.
    pub half_track: f32,
    /// Time constant of a wheel's speed following its set-point, s.
    pub motor_time_constant: f32,
    /// Top wheel surface speed the motors reach, m/s.
    pub max_wheel_speed: f32,
    /// Tyre-carpet friction coefficient: bounds the traction and the lateral grip.
    pub friction: f32,
}

impl Default for RobotParams {
    fn default() -> Self {
        Self {
            half_size: 0.075,
            mass: 1.5,
            half_track: 0.065,
            motor_time_constant: 0.08,
            max_wheel_speed: 1.5,
            friction: 0.8,
        }
    }
}

const G: f32 = 9.81;

/// Forward and left unit vectors of a body.
fn axes(body: &RigidBody) -> (Vector, Vector) {
    let a = body.rotation().angle();
    let (s, c) = a.sin_cos();
    (Vector::new(c, s), Vector::new(-s, c))
}

/// Applies, for one physics step of `dt` seconds, the wheel forces that drive the wheels
/// towards `targets_m_s` (left, right surface speeds) and the lateral grip that keeps the
/// robot from sliding sideways. Forces are added; the caller resets them each step.
pub fn apply_drive(body: &mut RigidBody, params: &RobotParams, targets_m_s: (f32, f32), dt: f32) {
    let (fwd, left) = axes(body);
    let c = body.translation();
    let m = params.mass;
    // Each wheel carries half the weight, so half the traction.
    let traction = params.friction * m * G / 2.0;
    for (side, target) in [(1.0f32, targets_m_s.0), (-1.0, targets_m_s.1)] {
        let p = c + left * (side * params.half_track);
        let speed = body.velocity_at_point(p).dot(fwd);
        let target = target.clamp(-params.max_wheel_speed, params.max_wheel_speed);
        let f = ((m / 2.0) * (target - speed) / params.motor_time_constant).clamp(-traction, traction);
        body.add_force_at_point(fwd * f, p, true);
    }
    // Lateral grip: cancel sideways velocity within the friction limit.
    let v_lat = body.linvel().dot(left);
    let f_lat = (-m * v_lat / dt).clamp(-params.friction * m * G, params.friction * m * G);
    body.add_force(left * f_lat, true);
}
