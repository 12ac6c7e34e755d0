//! The motion controller of section 2: one tick of driving a robot to a goal — a pose, or a
//! point to reach by a time — around obstacles, within the robot's limits, with the time
//! estimate T̂ the strategy leans on.

pub use super::facing::Facing;
use super::{
    avoidance::{Bounds, Obstacle, avoid, heading_blocked},
    diff_drive::WheelSpeeds,
    facing::prefer_back,
    target_pose::target_direction,
    time_estimate::{Features, TimeEstimate},
};
use crate::geom::{RobotModel, Vec2, body_extent, wrap};

/// Where to go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// Target point, m.
    pub target: Vec2,
    /// Heading to face there, rad (`None`: any).
    pub heading: Option<f32>,
    /// Arrive this long from now, s (interception); `None`: as fast as allowed, stopping there.
    pub arrive_in_s: Option<f32>,
    /// Which faces may lead.
    pub facing: Facing,
    /// Whether the final stage of a pose (`MotionConfig::final_radius_m`: a turn on the spot,
    /// then along the heading) may be used: only where nothing a turn could sweep (the ball)
    /// lies within a corner's reach. (Whichever face leads: the goto skill, which leads with
    /// either, is the one that asks for it.)
    pub final_stage: bool,
}

/// Limits and gains of the controller; all named configuration values. The robot's size and
/// track are the [`crate::geom::RobotModel`]'s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotionConfig {
    /// Top wheel speed, m/s (the wheels' no-load speed is 2 m/s; this leaves headroom).
    pub max_speed_m_s: f32,
    /// Most a wheel's commanded speed may change per second, m/s².
    pub max_accel_m_s2: f32,
    /// Deceleration planned for stopping on a target, m/s².
    pub stop_decel_m_s2: f32,
    /// Slowest approach speed, m/s.
    pub min_speed_m_s: f32,
    /// Clearance c of section 2.1, m.
    pub clearance_c_m: f32,
    /// Extra room kept round obstacles beyond contact, m.
    pub obstacle_clearance_m: f32,
    /// Near an obstacle the speed is at most `near_obstacle_speed + near_obstacle_gain · gap`
    /// (gap to its clearance, m): m/s …
    pub near_obstacle_speed_m_s: f32,
    /// … and 1/s.
    pub near_obstacle_gain: f32,
    /// Within this of touching an `untouchable` obstacle (a robot) at any pair of
    /// headings (centres twice the half diagonal apart: beyond it no turn brings two such
    /// squares together), the robot's speed towards that robot's centre is capped by
    /// [`MotionConfig::touch_guard_gain_per_s`] times what is left of it, short of
    /// [`TOUCH_GUARD_STOP_M`]; turning is left alone. (Squeezed between a wall and a robot, the
    /// avoidance's way out of a clearance brought corners together in 2 of 500 trials.) m …
    pub touch_guard_m: f32,
    /// … and 1/s.
    pub touch_guard_gain_per_s: f32,
    /// The robot's body is kept this far off the walls at whatever heading it has, m.
    pub wall_gap_m: f32,
    /// A robot at the walls' bounds facing out of them turns on the spot first: by the error
    /// there is when it is within this of the way it wants, else a quarter turn, rad.
    pub wall_turn_exact_rad: f32,
    /// This near a pose's target the robot goes straight to the point and turns there, m.
    pub direct_within_m: f32,
    /// A position is reached within this distance, m.
    pub arrive_distance_m: f32,
    /// Within this of a pose it is to stop at, and no more than `arrive_distance_m` to the side
    /// of the pose's heading, the robot turns on the spot to the heading and then moves only
    /// along it, m: a differential drive cannot step sideways, and driving round to mend a
    /// sideways centimetre (beside a wall, its lagging motors carrying it past) left robots
    /// hunting round the pose.
    pub final_radius_m: f32,
    /// There, the speed along the heading per metre still to go, 1/s (slow, so that the
    /// motors' lag does not carry it past).
    pub final_gain_per_s: f32,
    /// A heading is reached within this angle, rad.
    pub arrive_heading_rad: f32,
    /// Turn-on-the-spot gain, 1/s.
    pub turn_gain: f32,
    /// How long a turn is taken to go on before it can be slowed, s: the command's latency and
    /// the motors' lag (93 ms on the simulator) and about a frame more. The brain already steers
    /// on the heading led by that latency (`lead_above_rad_s`); this keeps a margin on top, and
    /// the shoot trials are flat in it from 0 to 0.16 s (host/README.md).
    pub turn_latency_s: f32,
    /// The turn rate the wheels can shed per second, rad/s² (below what `max_accel_m_s2` gives
    /// at the wheels, which the motors' lag does not quite follow).
    pub turn_decel_rad_s2: f32,
    /// The brain steers on the heading a robot will have when a command takes hold, leading it
    /// by its turn rate less this much, rad/s: the estimate of a robot turning slowly or not at
    /// all is noise of about this size, which led would swing its heading by ±5°.
    pub lead_above_rad_s: f32,
    /// Backwards is taken only when it saves at least this much turning, rad.
    pub backward_margin_rad: f32,
    /// T̂ to a pose (stopping there with a heading).
    pub time_estimate: TimeEstimate,
    /// T̂ to meet a point on the way (no heading, no stop): interception.
    pub reach_estimate: TimeEstimate,
}

impl Default for MotionConfig {
    fn default() -> Self {
        Self {
            max_speed_m_s: 1.5,
            max_accel_m_s2: 6.0,
            stop_decel_m_s2: 1.5,
            min_speed_m_s: 0.08,
            clearance_c_m: 0.12,
            obstacle_clearance_m: 0.10,
            near_obstacle_speed_m_s: 0.5,
            near_obstacle_gain: 1.5,
            touch_guard_m: 0.06,
            touch_guard_gain_per_s: 4.0,
            wall_gap_m: 0.01,
            wall_turn_exact_rad: core::f32::consts::FRAC_PI_4,
            direct_within_m: 0.04,
            arrive_distance_m: 0.012,
            final_radius_m: 0.04,
            final_gain_per_s: 4.0,
            arrive_heading_rad: 5f32.to_radians(),
            turn_gain: 5.0,
            turn_latency_s: 0.12,
            turn_decel_rad_s2: 60.0,
            lead_above_rad_s: 1.0,
            backward_margin_rad: 0.35,
            time_estimate: TimeEstimate::POSE,
            reach_estimate: TimeEstimate::REACH,
        }
    }
}

/// One robot's pose as the controller needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position, m.
    pub position: Vec2,
    /// Heading, rad.
    pub heading: f32,
    /// Whether the robot was last commanded backwards (the controller keeps to the face it
    /// leads with unless the other is better by a margin).
    pub reversing: bool,
}

/// The controller's output for one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Wheel speeds, m/s.
    pub wheels: WheelSpeeds,
    /// T̂ to the goal, s.
    pub t_hat: f32,
    /// Whether the goal is reached (position and, if any, heading).
    pub arrived: bool,
}

/// The features of T̂ for going from `pose` to `goal` (leading with the better face).
pub fn features(
    cfg: &MotionConfig,
    pose: Pose,
    target: Vec2,
    heading: Option<f32>,
    facing: Facing,
) -> Features {
    let (theta, d, alpha) = match heading {
        Some(h) => target_direction(pose.position, target, h, cfg.clearance_c_m),
        None => {
            let to = target - pose.position;
            (to.y.atan2(to.x), to.length(), 0.0)
        }
    };
    let delta = wrap(theta - pose.heading);
    let delta =
        if facing == Facing::Either { delta.abs().min(core::f32::consts::PI - delta.abs()) } else { delta };
    Features { d, alpha: alpha.abs(), delta: delta.abs() }
}

/// The T̂ for a goal: to a pose with a heading, or to a point met on the way.
pub fn estimate_for(cfg: &MotionConfig, heading: Option<f32>) -> &TimeEstimate {
    if heading.is_some() { &cfg.time_estimate } else { &cfg.reach_estimate }
}

/// T̂ from `pose` to `goal`, s.
pub fn time_to(cfg: &MotionConfig, pose: Pose, target: Vec2, heading: Option<f32>, facing: Facing) -> f32 {
    estimate_for(cfg, heading).estimate(features(cfg, pose, target, heading, facing))
}

/// Equation (1) (see [`super::diff_drive`]) for the kicker face only: where cos Δ < 0 the
/// equation would back into the target; leading with the front, the robot turns to it on the
/// spot instead.
fn forward_only(delta: f32, v: f32) -> WheelSpeeds {
    let (s, c) = delta.sin_cos();
    let t = if c > 0.0 { c * c } else { 0.0 };
    let r = if c > 0.0 { s * s * s.signum() } else { s.signum() };
    WheelSpeeds { left: v * (t - r), right: v * (t + r) }
}

/// One tick of the controller for a robot built as `robot` at `pose` going to `goal`, keeping
/// clear of `obstacles` and inside walls at `±half_extent`.
///
/// Leading with the back is leading with the front of the same robot turned round, with its
/// wheels swapped and reversed; with [`Facing::Either`] the controller takes whichever T̂ says
/// is clearly faster.
pub fn drive(
    cfg: &MotionConfig,
    robot: &RobotModel,
    pose: Pose,
    goal: &Goal,
    obstacles: &[Obstacle],
    half_extent: Vec2,
) -> Drive {
    let (features, backwards) = chosen_features(cfg, pose, goal);
    let t_hat = estimate_for(cfg, goal.heading).estimate(features);
    // A pose whose approach from behind (section 2.1's clearance c) lies in a wall is met
    // with the other face leading, whose approach lies on the field.
    let backwards = match goal.heading {
        Some(h) if goal.facing == Facing::Either => {
            let room = half_extent - Vec2::splat(robot.half_size_m);
            let behind = |h: f32| goal.target - Vec2::new(h.cos(), h.sin()) * cfg.clearance_c_m;
            let on_field = |q: Vec2| q.x.abs() <= room.x && q.y.abs() <= room.y;
            let pi = core::f32::consts::PI;
            match (on_field(behind(h)), on_field(behind(h + pi))) {
                (false, true) => true,
                (true, false) => false,
                _ => backwards,
            }
        }
        _ => backwards,
    };
    let d = if backwards {
        let (turned, turned_goal) = turn_round(pose, goal);
        let d = drive_forward(cfg, robot, turned, &turned_goal, obstacles, half_extent);
        Drive { wheels: WheelSpeeds { left: -d.wheels.right, right: -d.wheels.left }, ..d }
    } else {
        drive_forward(cfg, robot, pose, goal, obstacles, half_extent)
    };
    Drive { t_hat, wheels: touch_guard(cfg, robot, pose, d.wheels, obstacles), ..d }
}

/// The speed towards a robot it keeps off is brought to nothing this far before the two could
/// touch, m (the latency and the deceleration take up a little of it).
pub const TOUCH_GUARD_STOP_M: f32 = 0.005;

/// `wheels` with the driving (not the turn) slowed so that the speed towards any `untouchable`
/// obstacle within [`MotionConfig::touch_guard_m`] of touching it is at most
/// [`MotionConfig::touch_guard_gain_per_s`] times the gap left.
pub fn touch_guard(
    cfg: &MotionConfig,
    robot: &RobotModel,
    pose: Pose,
    wheels: WheelSpeeds,
    obstacles: &[Obstacle],
) -> WheelSpeeds {
    let v = 0.5 * (wheels.left + wheels.right);
    let u = Vec2::new(pose.heading.cos(), pose.heading.sin()) * v.signum();
    let touch = 2.0 * robot.radius_m();
    let mut speed = v.abs();
    for o in obstacles.iter().filter(|o| o.untouchable) {
        let to = o.centre - pose.position;
        let d = to.length();
        // (Centres on top of each other: every way is towards it.)
        let closing = if d > 1e-6 { u.dot(to) / d } else { 1.0 };
        if d < touch + cfg.touch_guard_m && closing > 0.0 {
            let cap = cfg.touch_guard_gain_per_s * (d - touch - TOUCH_GUARD_STOP_M).max(0.0) / closing;
            speed = speed.min(cap);
        }
    }
    let dv = v - speed.copysign(v);
    WheelSpeeds { left: wheels.left - dv, right: wheels.right - dv }
}

/// The robot turned round (its back as its front) and the goal as that robot sees it.
fn turn_round(pose: Pose, goal: &Goal) -> (Pose, Goal) {
    let pi = core::f32::consts::PI;
    (
        Pose { heading: wrap(pose.heading + pi), reversing: !pose.reversing, ..pose },
        Goal { heading: goal.heading.map(|h| wrap(h + pi)), ..*goal },
    )
}

/// The features of T̂ for the face the controller will lead with, and whether that is the back.
pub fn chosen_features(cfg: &MotionConfig, pose: Pose, goal: &Goal) -> (Features, bool) {
    let forward = features(cfg, pose, goal.target, goal.heading, Facing::Forward);
    if goal.facing == Facing::Forward {
        return (forward, false);
    }
    let (turned, turned_goal) = turn_round(pose, goal);
    let backward = features(cfg, turned, goal.target, turned_goal.heading, Facing::Forward);
    let te = estimate_for(cfg, goal.heading);
    let margin = te.coefficients[3] * cfg.backward_margin_rad;
    let (f, b) = (te.estimate(forward), te.estimate(backward));
    if prefer_back(f, b, pose.reversing, margin) { (backward, true) } else { (forward, false) }
}

/// The controller leading with the kicker face: equation (1) with the target direction of
/// section 2.1 and the avoidance of section 2.2, a target behind turned to on the spot.
fn drive_forward(
    cfg: &MotionConfig,
    robot: &RobotModel,
    pose: Pose,
    goal: &Goal,
    obstacles: &[Obstacle],
    half_extent: Vec2,
) -> Drive {
    let p = pose.position;
    let to = goal.target - p;
    let d = to.length();
    let t_hat = time_to(cfg, pose, goal.target, goal.heading, Facing::Forward);
    let still = WheelSpeeds { left: 0.0, right: 0.0 };
    // The final stage: near the pose and no more than an arrival's distance to its side (which
    // neither a turn on the spot nor a move along the heading changes, so the robot stays in
    // it); farther to the side, the approach below drives to the point first.
    let final_stage = goal
        .heading
        .filter(|_| goal.final_stage && goal.arrive_in_s.is_none() && d <= cfg.final_radius_m)
        .map(|h| (h, Vec2::new(h.cos(), h.sin())))
        .filter(|&(_, dir)| to.perp_dot(dir).abs() <= cfg.arrive_distance_m);
    if let Some((h, dir)) = final_stage {
        let e = wrap(h - pose.heading);
        if e.abs() > cfg.arrive_heading_rad {
            return Drive { wheels: turn_on_spot(cfg, robot.half_track_m, e), t_hat, arrived: false };
        }
        // Aligned: only the part of the way along the heading is driven (what is left to the
        // side stays). Arrived within the arrival distance, or within the stage's side limit
        // and half of it along (nothing a differential drive can mend without driving round).
        let along = to.dot(dir);
        if d <= cfg.arrive_distance_m || along.abs() <= 0.5 * cfg.arrive_distance_m {
            return Drive { wheels: still, t_hat, arrived: true };
        }
        // (`max`, then `min`: a configured top speed below the least one never panics.)
        let v = (cfg.final_gain_per_s * along.abs()).max(FINAL_MIN_SPEED_M_S).min(cfg.max_speed_m_s);
        let v = v.copysign(along);
        let turn = cfg.turn_gain * e * robot.half_track_m;
        return Drive { wheels: WheelSpeeds { left: v - turn, right: v + turn }, t_hat, arrived: false };
    }
    if d <= cfg.arrive_distance_m {
        let Some(h) = goal.heading else { return Drive { wheels: still, t_hat, arrived: true } };
        let e = wrap(h - pose.heading);
        if e.abs() <= cfg.arrive_heading_rad {
            return Drive { wheels: still, t_hat, arrived: true };
        }
        return Drive { wheels: turn_on_spot(cfg, robot.half_track_m, e), t_hat, arrived: false };
    }
    let theta = match goal.heading {
        // Within `direct_within_m` of the target the heading is left to the turn on the spot
        // there: the approach from behind would take a loop round it.
        Some(h) if d > cfg.direct_within_m => target_direction(p, goal.target, h, cfg.clearance_c_m).0,
        _ => to.y.atan2(to.x),
    };
    // The body keeps `wall_gap_m` off the walls at any heading (its corners reach the radius);
    // only near a target nearer a wall than that may it go closer, to reach it, and only as
    // close as its body at the heading it has now allows.
    let bounds = Bounds::inside(half_extent, robot.radius_m() + cfg.wall_gap_m);
    let fits = half_extent - Vec2::splat(body_extent(robot, pose.heading) + cfg.wall_gap_m);
    let bounds =
        if d < 2.0 * cfg.clearance_c_m { bounds.including(goal.target.clamp(-fits, fits)) } else { bounds };
    let theta = avoid(p, pose.heading, theta, d, obstacles, bounds);
    let v = match goal.arrive_in_s {
        Some(t) if t > 1e-3 => (d / t).max(cfg.min_speed_m_s).min(cfg.max_speed_m_s),
        Some(_) => cfg.max_speed_m_s,
        None => (2.0 * cfg.stop_decel_m_s2 * d).sqrt().max(cfg.min_speed_m_s).min(cfg.max_speed_m_s),
    };
    // Slower near obstacles, so that there is time to turn round them.
    let gap = obstacles
        .iter()
        .filter(|o| o.slow_near)
        .map(|o| (o.centre - p).length() - o.radius)
        .fold(f32::INFINITY, f32::min);
    let v = v.min(cfg.near_obstacle_speed_m_s + cfg.near_obstacle_gain * gap.max(0.0));
    let delta = wrap(theta - pose.heading);
    // Straight on would run into an obstacle: turn first (on the spot), then go.
    let lookahead = 0.05 + 0.3 * v;
    // Facing into a wall it is at, it would press its body into it: turn first (on the spot).
    // Near the way it wants, by the error there is: a quarter turn asked for there spun a
    // goalkeeper on its line (outside these bounds) past its heading and back, for seconds,
    // while shots rolled in.
    let blocked = heading_blocked(p, pose.heading, lookahead, obstacles);
    let out = bounds.faces_out(p, pose.heading);
    if !blocked && out && delta.abs() > 0.3 && delta.abs() <= cfg.wall_turn_exact_rad {
        return Drive { wheels: turn_on_spot(cfg, robot.half_track_m, delta), t_hat, arrived: false };
    }
    let delta = if delta.abs() > 0.3 && (blocked || out) {
        core::f32::consts::FRAC_PI_2.copysign(delta)
    } else {
        delta
    };
    let wheels = cap_turn(cfg, robot.half_track_m, forward_only(delta, v), delta);
    Drive { wheels, t_hat, arrived: false }
}

/// The fastest turn that can still stop within `error` rad of where it is: it goes on for
/// `turn_latency_s` and then slows at `turn_decel_rad_s2`, so ω·L + ω²/(2α) = |error|, rad/s.
/// Equation (1) alone turns at a rate set by the speed, not by the angle left: a robot that
/// turns faster than this overshoots its heading by more than it had to go.
pub fn stoppable_turn_rate(cfg: &MotionConfig, error: f32) -> f32 {
    let (l, a) = (cfg.turn_latency_s.max(0.0), cfg.turn_decel_rad_s2.max(1e-3));
    a * ((l * l + 2.0 * error.abs() / a).sqrt() - l)
}

/// `wheels` with their turning part (half their difference) cut to [`stoppable_turn_rate`] for
/// a heading `error` rad away; their forward part (the mean) kept.
fn cap_turn(cfg: &MotionConfig, half_track_m: f32, wheels: WheelSpeeds, error: f32) -> WheelSpeeds {
    let forward = 0.5 * (wheels.left + wheels.right);
    let most = stoppable_turn_rate(cfg, error) * half_track_m;
    let turn = (0.5 * (wheels.right - wheels.left)).clamp(-most, most);
    WheelSpeeds { left: forward - turn, right: forward + turn }
}

/// The slowest a robot is driven along its heading in the final radius, m/s (slower, stiction
/// holds the wheels; as [`turn_on_spot`]'s least wheel speed).
const FINAL_MIN_SPEED_M_S: f32 = 0.03;

/// Turning on the spot towards a heading `error` rad away: wheels opposite, at the turn rate
/// the error asks for (never so slow that stiction holds the wheels), for wheels
/// `half_track_m` from the centre.
pub fn turn_on_spot(cfg: &MotionConfig, half_track_m: f32, error: f32) -> WheelSpeeds {
    let most = (stoppable_turn_rate(cfg, error) * half_track_m).min(cfg.max_speed_m_s);
    let v = (cfg.turn_gain * error * half_track_m).clamp(-most, most);
    let v = v.signum() * v.abs().max(0.03);
    WheelSpeeds { left: -v, right: v }
}

/// Limits a new wheel command to what the wheels can follow from `last` in `dt` seconds.
pub fn limit(cfg: &MotionConfig, wanted: WheelSpeeds, last: WheelSpeeds, dt: f32) -> WheelSpeeds {
    let step = cfg.max_accel_m_s2 * dt.max(0.0);
    let one = |w: f32, l: f32| (l + (w - l).clamp(-step, step)).clamp(-cfg.max_speed_m_s, cfg.max_speed_m_s);
    WheelSpeeds { left: one(wanted.left, last.left), right: one(wanted.right, last.right) }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIELD: Vec2 = Vec2::new(1.37, 0.76);

    #[test]
    fn a_robot_a_corner_off_another_does_not_drive_into_it_but_turns_and_leaves() {
        let cfg = MotionConfig::default();
        let robot = RobotModel::CMUNITED99;
        let touch = 2.0 * robot.radius_m();
        let other = Vec2::new(0.0, 0.0);
        let kept_off =
            |untouchable| [Obstacle { centre: other, radius: touch + 0.1, slow_near: true, untouchable }];
        // Driving straight at it, 2 cm short of where corners could meet: the speed towards it
        // is at most the gain times the gap left.
        let p = Vec2::new(-(touch + 0.02), 0.0);
        let pose = Pose { position: p, heading: 0.0, reversing: false };
        let wheels = WheelSpeeds { left: 0.4, right: 0.6 };
        let w = touch_guard(&cfg, &robot, pose, wheels, &kept_off(true));
        let cap = cfg.touch_guard_gain_per_s * (0.02 - TOUCH_GUARD_STOP_M);
        assert!((0.5 * (w.left + w.right) - cap).abs() < 1e-5, "{w:?} against {cap}");
        assert!(((w.right - w.left) - 0.2).abs() < 1e-5, "the turn is kept: {w:?}");
        // Touching distance: no driving towards it at all; away (backing off) is left alone,
        // and so is a robot it does not keep off (the ball, an opponent it contests).
        let at = Pose { position: Vec2::new(-touch, 0.0), ..pose };
        let w = touch_guard(&cfg, &robot, at, wheels, &kept_off(true));
        assert!((w.left + w.right).abs() < 1e-5, "{w:?}");
        let back = WheelSpeeds { left: -0.6, right: -0.4 };
        assert_eq!(touch_guard(&cfg, &robot, at, back, &kept_off(true)), back);
        assert_eq!(touch_guard(&cfg, &robot, at, wheels, &kept_off(false)), wheels);
        // Beyond the guard nothing changes.
        let far = Pose { position: Vec2::new(-(touch + cfg.touch_guard_m + 0.01), 0.0), ..pose };
        assert_eq!(touch_guard(&cfg, &robot, far, wheels, &kept_off(true)), wheels);
    }

    #[test]
    fn a_goalie_on_its_line_facing_a_little_out_turns_by_its_error_not_a_quarter_turn() {
        // On its line (nearer the end wall than the walls' bounds), facing 30° out of the field
        // from along the line, going up the line: it turns back on the spot, no faster than
        // stops within those 30° (a quarter turn asked for spun it 120° past and back).
        let cfg = MotionConfig::default();
        let robot = RobotModel::CMUNITED99;
        let half = core::f32::consts::FRAC_PI_2;
        let goal = Goal {
            target: Vec2::new(-1.285, -0.05),
            heading: Some(half),
            arrive_in_s: None,
            facing: Facing::Either,
            final_stage: false,
        };
        let error = 30f32.to_radians();
        let pose = Pose { position: Vec2::new(-1.261, -0.411), heading: half + error, reversing: false };
        let w = drive(&cfg, &robot, pose, &goal, &[], FIELD).wheels;
        assert!(w.left > 0.0 && (w.left + w.right).abs() < 1e-6, "turns clockwise on the spot: {w:?}");
        let rate = w.left / robot.half_track_m;
        assert!(rate <= stoppable_turn_rate(&cfg, error) + 1e-3, "{rate} rad/s");
        // Far off the way it wants (60°), the quarter turn as before: faster than that.
        let far = Pose { heading: half + 2.0 * error, ..pose };
        let q = drive(&cfg, &robot, far, &goal, &[], FIELD).wheels;
        assert!(q.left > w.left && (q.left + q.right).abs() < 1e-6, "{q:?} against {w:?}");
    }

    #[test]
    fn a_target_behind_is_turned_to_by_a_kicker_and_backed_into_otherwise() {
        let cfg = MotionConfig::default();
        let pose = Pose { position: Vec2::ZERO, heading: 0.0, reversing: false };
        let goal = Goal {
            target: Vec2::new(-1.0, 0.0),
            heading: None,
            arrive_in_s: None,
            facing: Facing::Forward,
            final_stage: false,
        };
        let w = drive(&cfg, &RobotModel::CMUNITED99, pose, &goal, &[], FIELD).wheels;
        assert!(w.left * w.right < 0.0, "turns on the spot: {w:?}");
        let goal = Goal { facing: Facing::Either, ..goal };
        let w = drive(&cfg, &RobotModel::CMUNITED99, pose, &goal, &[], FIELD).wheels;
        assert!(w.left < 0.0 && w.right < 0.0, "backs: {w:?}");
    }

    #[test]
    fn limits_hold() {
        let cfg = MotionConfig::default();
        let w = limit(
            &cfg,
            WheelSpeeds { left: 9.0, right: -9.0 },
            WheelSpeeds { left: 0.0, right: 0.0 },
            1.0 / 60.0,
        );
        assert!(
            (w.left - cfg.max_accel_m_s2 / 60.0).abs() < 1e-6
                && (w.right + cfg.max_accel_m_s2 / 60.0).abs() < 1e-6
        );
        let w =
            limit(&cfg, WheelSpeeds { left: 9.0, right: 9.0 }, WheelSpeeds { left: 1.4, right: 1.4 }, 1.0);
        assert!(w.left <= cfg.max_speed_m_s && w.right <= cfg.max_speed_m_s);
    }

    #[test]
    fn arrived_needs_position_and_heading() {
        let cfg = MotionConfig::default();
        let pose = Pose { position: Vec2::new(0.005, 0.0), heading: 0.5, reversing: false };
        let goal = Goal {
            target: Vec2::ZERO,
            heading: Some(0.5),
            arrive_in_s: None,
            facing: Facing::Either,
            final_stage: false,
        };
        assert!(drive(&cfg, &RobotModel::CMUNITED99, pose, &goal, &[], FIELD).arrived);
        let goal = Goal { heading: Some(1.5), ..goal };
        let d = drive(&cfg, &RobotModel::CMUNITED99, pose, &goal, &[], FIELD);
        assert!(!d.arrived && d.wheels.right > 0.0 && d.wheels.left < 0.0, "turns left on the spot: {d:?}");
    }

    #[test]
    fn near_a_pose_it_turns_to_the_heading_then_moves_only_along_it() {
        let cfg = MotionConfig::default();
        let robot = RobotModel::CMUNITED99;
        let goal = Goal {
            target: Vec2::ZERO,
            heading: Some(0.0),
            arrive_in_s: None,
            facing: Facing::Either,
            final_stage: true,
        };
        let at = |x: f32, y: f32, heading: f32| Pose { position: Vec2::new(x, y), heading, reversing: false };
        // 3 cm short along the heading, 30° off it: a turn on the spot first (no drive to the
        // point, whose direction is the heading's already).
        let w = drive(&cfg, &robot, at(-0.03, 0.0, -0.5), &goal, &[], FIELD).wheels;
        assert!(w.left < 0.0 && w.right > 0.0 && (w.left + w.right).abs() < 1e-6, "turns on the spot: {w:?}");
        // Lined up: forward 3 cm short, back 3 cm past, slowly, without turning.
        for (x, sign) in [(-0.03, 1.0), (0.03, -1.0)] {
            let w = drive(&cfg, &robot, at(x, 0.005, 0.0), &goal, &[], FIELD).wheels;
            assert!(w.left * sign > 0.0 && w.right * sign > 0.0, "{x}: {w:?}");
            assert!((w.left - w.right).abs() < 0.01 && w.left.abs() <= 0.15, "{x}: {w:?}");
        }
        // Lined up with the pose 8 mm to the side and 4 mm along: it stands (a sideways step
        // is not a differential drive's; within the arrival distance it has arrived).
        let d = drive(&cfg, &robot, at(-0.004, 0.008, 0.0), &goal, &[], FIELD);
        assert!(d.arrived && d.wheels.left == 0.0 && d.wheels.right == 0.0, "{d:?}");
        // 2 cm to the side: not the final stage; the approach goes for the point.
        let w = drive(&cfg, &robot, at(-0.03, 0.02, 0.0), &goal, &[], FIELD).wheels;
        assert!(w.left > w.right, "turns right, towards the point: {w:?}");
    }
}
