//! Differential-drive robots: a rigid body pushed by forces at its two wheels, with a motor
//! model (PWM duty to a steady wheel speed, a first-order lag towards it, saturation), a
//! traction limit and lateral grip. Each robot runs the real firmware core on a simulated HAL
//! ([`crate::hal`]); the motor model reads the PWM duty and H-bridge pins, never speeds.

use rapier2d::prelude::{RigidBody, Vector};

use proto::geom::RobotModel;

use crate::hal::Bridge;

/// Physical parameters of one robot: its body and wheels as the host knows them too
/// ([`RobotModel`]), and what only physics needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotParams {
    /// Body size, wheel track, height and motor lag, shared with the host.
    pub model: RobotModel,
    /// Mass, kg.
    pub mass: f32,
    /// Wheel surface speed at full duty with no load, m/s.
    pub no_load_speed: f32,
    /// Duty fraction below which the motor does not overcome stiction.
    pub stiction_duty: f32,
    /// Tyre-carpet friction coefficient: bounds the traction and the lateral grip.
    pub friction: f32,
}

impl Default for RobotParams {
    fn default() -> Self {
        Self {
            model: RobotModel::CMUNITED99,
            mass: 1.5,
            no_load_speed: 2.0,
            stiction_duty: 0.08,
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

impl RobotParams {
    /// The VSS robot of FIRASim ([`RobotModel::VSS`]): 0.15 kg (a 0.120 kg body and two
    /// 0.015 kg wheels), 1.2 m/s at the wheels with no load (440 rpm of a 26 mm wheel).
    pub const VSS: Self =
        Self { model: RobotModel::VSS, mass: 0.15, no_load_speed: 1.2, stiction_duty: 0.08, friction: 0.8 };

    /// The wheel speed a motor settles at, m/s: zero below the stiction duty, linear above it
    /// up to the no-load speed; braked is zero; coasting has none (`None`: no motor force).
    pub fn steady_speed(&self, bridge: Bridge) -> Option<f32> {
        let duty = match bridge {
            Bridge::Drive(d) => d,
            Bridge::Brake => return Some(0.0),
            Bridge::Coast => return None,
        };
        let span = (1.0 - self.stiction_duty).max(1e-3);
        Some(self.no_load_speed * ((duty.abs() - self.stiction_duty) / span).clamp(0.0, 1.0) * duty.signum())
    }
}

/// Applies, for one physics step of `dt` seconds, the wheel forces that drive each wheel
/// towards the speed its motor output settles at, and the lateral grip that keeps the robot
/// from sliding sideways. Forces are added; the caller resets them each step.
pub fn apply_drive(body: &mut RigidBody, params: &RobotParams, motors: (Bridge, Bridge), dt: f32) {
    let (fwd, left) = axes(body);
    let c = body.translation();
    let m = params.mass;
    // Each wheel carries half the weight, so half the traction.
    let traction = params.friction * m * G / 2.0;
    for (side, motor) in [(1.0f32, motors.0), (-1.0, motors.1)] {
        let p = c + left * (side * params.model.half_track_m);
        let speed = body.velocity_at_point(p).dot(fwd);
        let Some(target) = params.steady_speed(motor) else { continue };
        let f =
            ((m / 2.0) * (target - speed) / params.model.motor_time_constant_s).clamp(-traction, traction);
        body.add_force_at_point(fwd * f, p, true);
    }
    // Lateral grip: cancel sideways velocity within the friction limit.
    let v_lat = body.linvel().dot(left);
    let f_lat = (-m * v_lat / dt).clamp(-params.friction * m * G, params.friction * m * G);
    body.add_force(left * f_lat, true);
}

/// The ball's position in a robot's body frame (x forward, y left), m.
pub fn to_body(robot_xy: Vector, heading: f32, p: Vector) -> Vector {
    let (s, c) = heading.sin_cos();
    let d = p - robot_xy;
    Vector::new(c * d.x + s * d.y, -s * d.x + c * d.y)
}

/// Whether a ball of `ball_radius` at body-frame position `local` sits against the kicker
/// plate on the robot's flat front face (within 1 cm, inside the middle 80 % of the face).
pub fn ball_on_kicker(params: &RobotParams, local: Vector, ball_radius: f32) -> bool {
    let hs = params.model.half_size_m;
    local.x >= hs && local.x <= hs + ball_radius + 0.01 && local.y.abs() <= 0.8 * hs
}

/// Whether body-frame point `local` lies on the robot's square footprint.
pub fn covers(params: &RobotParams, local: Vector) -> bool {
    local.x.abs() <= params.model.half_size_m && local.y.abs() <= params.model.half_size_m
}
