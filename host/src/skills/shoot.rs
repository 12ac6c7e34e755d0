//! Shooting: get behind the ball on the line from the target through it, then drive through
//! the ball with the kicker face leading (section 4's preferred side), kicking when the ball
//! is on the kicker, early enough for the command's latency.
//!
//! A ball so near a wall that no robot fits behind it on that line is first played along the
//! wall: the aim turns towards the wall's direction until the place behind the ball is
//! reachable.

use super::{Action, Context};
use crate::{
    control::{
        avoidance::{MAX_OBSTACLES, Obstacle},
        diff_drive::WheelSpeeds,
        motion::{self, Facing, Goal, Pose},
    },
    filter::ball::{BallFilterConfig, BallState, roll},
    geom::{Vec2, body_extent_facing, wrap},
};

/// Configuration of [`shoot`]; lengths in m, angles in rad, speeds in m/s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShootConfig {
    /// A shot is taken when the robot faces within this angle of the aim, rad.
    pub alignment_rad: f32,
    /// Speed of the last approach to a lined-up shot, m/s.
    pub approach_m_s: f32,
    /// The robot lines up this far behind contact with the ball, m.
    pub standoff_gap_m: f32,
    /// The robot's body behind the ball, at the aim's heading, must be this far inside the
    /// walls beyond the controller's wall gap, m.
    pub room_margin_m: f32,
    /// Each turn of the aim towards the near long wall, rad.
    pub wall_turn_step_rad: f32,
    /// Most turns of the aim (a count).
    pub wall_turn_steps: u32,
    /// Lined up: the ball within this fraction of the robot's half size of the aim line.
    pub lined_up_lateral: f32,
    /// Behind the ball but facing wrong: turn on the spot when within this much beyond the
    /// standoff, m …
    pub turn_in_place_depth_m: f32,
    /// … and this fraction of the robot's half size off the aim line (no more than
    /// `lined_up_lateral`: a robot that turned to the aim there must then be lined up; beside
    /// the line it would go for the place behind the ball, which turns it off the aim again,
    /// and it did that over and over by balls at a wall).
    pub turn_in_place_lateral: f32,
    /// Coming from the wrong side, the ball is an obstacle this much beyond a corner's reach
    /// (see [`ball_obstacle`]), m.
    pub ball_clearance_m: f32,
    /// A robot already inside that obstacle on the ball's upfield side backs straight off it at
    /// this speed (a turn there would sweep it with a corner, towards our goal as often as not;
    /// see [`back_off`]), m/s (0: off).
    pub back_off_m_s: f32,
    /// The lined-up approach aims this far past the ball, m.
    pub follow_through_m: f32,
    /// The kicker pushes a ball within this distance of its face while its pulse lasts, m.
    pub kicker_reach_m: f32,
    /// How far ahead a kick's path is predicted to see where it ends, s.
    pub kick_horizon_s: f32,
    /// A robot turning faster than this does not kick, rad/s.
    pub max_kick_turn_rate_rad_s: f32,
    /// Pressed (an opponent this near the ball, m), a robot with the ball on its kicker kicks
    /// it wherever it faces, when that kick is allowed, rather than line up on the aim.
    pub pressed_within_m: f32,
    /// Pressed, the lined-up robot drives in at this speed, m/s.
    pub pressed_m_s: f32,
    /// A ball faster than this is met where it will be, not where it is, m/s.
    pub meet_above_m_s: f32,
    /// Pressed, a robot this near the ball on its goal side (within 45° of the aim line) drives
    /// straight into it, m.
    pub tackle_within_m: f32,
    /// A snap kick is not fired by a robot turning faster than this, rad/s (looser than an aimed
    /// shot's gate: a snap kick need only go upfield).
    pub snap_max_turn_rate_rad_s: f32,
    /// A kicked ball predicted to come back through our half faster than this is a danger to
    /// our goal (the kick is not fired: a snap kick's path, and an aimed shot's doubted paths;
    /// see [`kick_allowed`]), m/s.
    pub rollback_danger_m_s: f32,
    /// A snap kick takes a ball within this fraction of the half size of the face's middle
    /// (the kicker plate covers the middle 80 %).
    pub snap_lateral: f32,
    /// A kick is fired only if, turned this much either way, its path is still no danger to
    /// our goal (see [`kick_allowed`]), rad.
    pub doubt_turn_rad: f32,
    /// … and off walls giving back this share of the model's restitution.
    pub doubt_restitution: f32,
    /// A ball this near both an end wall and a long wall (centre to wall) is in a corner, m.
    pub corner_within_m: f32,
    /// Spin rate of [`spin_out`], rad/s (0: off; 23 is the wheels' top speed, 1.5 m/s, over
    /// the half track, 0.065 m).
    pub corner_spin_rad_s: f32,
    /// The spin's place is this far beyond face contact with the ball, m …
    pub corner_gap_m: f32,
    /// … and the robot spins once within this distance of it, m.
    pub corner_arrive_m: f32,
    /// A kick's path is stopped by a teammate ([`Context::mates`]), or bounced by an opponent
    /// ([`Context::opponents`]), it passes within the robot's reach (half diagonal) plus the
    /// ball's radius plus this, m (robots move).
    pub mate_margin_m: f32,
    /// Share of its speed towards an opponent that a ball kicked into one keeps coming back
    /// (dimensionless; the simulator's robots 0.2 and ball 0.6, averaged as rapier combines
    /// them: a 3.7 m/s shot came back off one at 1.6 m/s).
    pub robot_restitution: f32,
    /// A bank shot meets the wall at most this steeply (off the wall's direction), rad: a
    /// steeper one comes back off the wall into the kicker's face, still moving in behind it,
    /// and goes anywhere (on the tuning shots, balls by the long wall near their end wall
    /// kicked at 80-85° ended deep in the corner).
    pub bank_steepest_rad: f32,
}

impl Default for ShootConfig {
    fn default() -> Self {
        Self {
            alignment_rad: 8f32.to_radians(),
            approach_m_s: 0.5,
            standoff_gap_m: 0.04,
            room_margin_m: 0.01,
            wall_turn_step_rad: 10f32.to_radians(),
            wall_turn_steps: 9,
            lined_up_lateral: 0.4,
            turn_in_place_depth_m: 0.03,
            turn_in_place_lateral: 0.4,
            ball_clearance_m: 0.03,
            back_off_m_s: 0.3,
            follow_through_m: 0.3,
            kicker_reach_m: 0.005,
            kick_horizon_s: 3.0,
            max_kick_turn_rate_rad_s: 1.5,
            pressed_within_m: 0.25,
            pressed_m_s: 1.5,
            meet_above_m_s: 0.3,
            tackle_within_m: 0.35,
            rollback_danger_m_s: 1.0,
            snap_max_turn_rate_rad_s: 4.0,
            snap_lateral: 0.7,
            doubt_turn_rad: 4f32.to_radians(),
            doubt_restitution: 0.5,
            corner_within_m: 0.15,
            corner_spin_rad_s: 23.0,
            corner_gap_m: 0.0,
            corner_arrive_m: 0.04,
            mate_margin_m: 0.02,
            robot_restitution: 0.4,
            bank_steepest_rad: 75f32.to_radians(),
        }
    }
}

/// The direction to kick the ball at `ball` so that it heads for `target`: straight at it when
/// there is room for the robot behind the ball on that line; else, for a ball near a long
/// wall, off that wall (a bank shot, the paper's robots' use of the walls) when there is room
/// behind that line; else turned along the near long wall until there is.
pub fn aim(cx: &Context, cfg: &ShootConfig, ball: Vec2, target: Vec2) -> Vec2 {
    aim_with_room(cx, cfg, ball, target).0
}

/// [`aim`], and whether a robot fits behind the ball on it.
fn aim_with_room(cx: &Context, cfg: &ShootConfig, ball: Vec2, target: Vec2) -> (Vec2, bool) {
    let standoff = cx.contact_m() + cfg.standoff_gap_m;
    // Where a robot facing the aim fits, with room to spare.
    let has_room = |aim: Vec2| {
        let behind = ball - aim * standoff;
        let body = body_extent_facing(cx.robot, aim) + cx.motion.wall_gap_m + cfg.room_margin_m;
        let room = cx.half_extent - Vec2::splat(body);
        behind.x.abs() <= room.x && behind.y.abs() <= room.y
    };
    let mut aim = (target - ball).normalize_or(Vec2::X);
    if !has_room(aim)
        && let Some(bank) = bank_shot(cx, cfg, ball, target)
        && has_room(bank)
    {
        return (bank, true);
    }
    for _ in 0..cfg.wall_turn_steps {
        if has_room(aim) {
            return (aim, true);
        }
        // Turning towards running along the near long wall moves the place behind the ball
        // away from that wall.
        let a = aim.y.atan2(aim.x) + ball.y.signum() * cfg.wall_turn_step_rad;
        aim = Vec2::new(a.cos(), a.sin());
    }
    (aim, has_room(aim))
}

/// A ball in a corner with no room behind it for any shot: from beside it on the field's side,
/// facing the corner, the robot spins so that its face sweeps the ball out along the end wall
/// towards `target` (section 4's robots play the ball off the walls).
fn spin_out(cx: &Context, cfg: &ShootConfig, pose: Pose, ball: Vec2, target: Vec2) -> WheelSpeeds {
    let (place, into) = spin_place(cx, cfg, ball);
    if (place - pose.position).length() > cfg.corner_arrive_m {
        let goal = Goal {
            target: place,
            heading: Some(into.y.atan2(into.x)),
            arrive_in_s: None,
            facing: Facing::Forward,
            final_stage: false,
        };
        return cx.drive(pose, &goal, &[]);
    }
    let sweep = into.perp_dot(target - ball).signum();
    let v = sweep * cfg.corner_spin_rad_s * cx.robot.half_track_m;
    WheelSpeeds { left: -v, right: v }
}

/// Where [`spin_out`] spins for a ball in a corner, and the direction into that corner: beside
/// the ball on the field's side, as near as a turning body keeps off the walls.
fn spin_place(cx: &Context, cfg: &ShootConfig, ball: Vec2) -> (Vec2, Vec2) {
    let into = Vec2::new(ball.x.signum(), ball.y.signum()).normalize();
    let room = cx.half_extent - Vec2::splat(cx.robot.radius_m() + cx.motion.wall_gap_m);
    ((ball - into * (cx.contact_m() + cfg.corner_gap_m)).clamp(-room, room), into)
}

/// One shot's situation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shot {
    /// The shooter, as steered: its heading is the one it will have when a command takes hold
    /// (see the brain's steering lead).
    pub pose: Pose,
    /// Its heading now, rad (a kick leaves within the radio's latency: it is timed on this).
    pub heading_now: f32,
    /// Its turn rate, rad/s.
    pub turn_rate: f32,
    /// Its speed along its heading, m/s (the kick is timed on it: a robot still gathering
    /// speed closes the gap to the ball more slowly than the approach speed asks).
    pub speed: f32,
    /// The ball now, m.
    pub ball: Vec2,
    /// Where the shooter meets it: where a moving ball will be when the robot gets there
    /// (section 2.3), the ball itself when it rests, m.
    pub meet: Vec2,
    /// Where the kick aims, m.
    pub target: Vec2,
    /// An opponent is within [`ShootConfig::pressed_within_m`] of the ball: a ball on the
    /// kicker is kicked at once wherever the robot faces, if that kick is allowed (it never
    /// goes towards our goal), and a lined-up robot drives in at the pressed speed.
    pub pressed: bool,
}

/// One tick of `shot`, past `obstacles` (the other robots).
pub fn shoot(
    cx: &Context,
    cfg: &ShootConfig,
    shot: &Shot,
    obstacles: heapless::Vec<Obstacle, MAX_OBSTACLES>,
) -> Action {
    let action = steer(cx, cfg, shot, obstacles);
    if !shot.pressed || action.kick.is_some() {
        return action;
    }
    let now = Pose { heading: shot.heading_now, ..shot.pose };
    Action { kick: snap_kick(cx, cfg, now, shot.turn_rate, shot.ball), ..action }
}

/// A kick for a ball on the kicker now, wherever the robot faces upfield, when that kick is
/// allowed (its path goes into their goal or ends in their half; never towards ours): for a robot under
/// pressure, or one that meets the ball while doing something else.
pub fn snap_kick(cx: &Context, cfg: &ShootConfig, pose: Pose, turn_rate: f32, ball: Vec2) -> Option<f32> {
    let facing = Vec2::new(pose.heading.cos(), pose.heading.sin());
    let to_ball = ball - pose.position;
    let along = to_ball.dot(facing);
    let lateral = (to_ball - facing * along).length();
    let lead = cfg.kicker_reach_m + cfg.approach_m_s * cx.command_latency_s;
    let on_kicker =
        along > 0.0 && along <= cx.contact_m() + lead && lateral < cfg.snap_lateral * cx.robot.half_size_m;
    let at_kick = pose.heading + turn_rate * cx.command_latency_s;
    let steady = turn_rate.abs() <= cfg.snap_max_turn_rate_rad_s;
    let direction = Vec2::new(at_kick.cos(), at_kick.sin());
    // Only upfield: off the walls into their half by the rolling model is a gamble on their
    // restitution, taken through our own half.
    if !(on_kicker && steady && direction.x > 0.0) {
        return None;
    }
    strength(cx, cfg, ball, direction, 0.0)
}

/// Kick strengths tried, strongest first: a kick too strong to be allowed (it would come back
/// fast through our half off their end wall) may be allowed softer.
pub const KICK_STRENGTHS: [f32; 3] = [1.0, 0.7, 0.45];

/// The strongest of [`KICK_STRENGTHS`] whose kick of the ball at `ball` along `direction` (the
/// robot moving at `speed` m/s behind it) is allowed, a slow roll back through our half
/// counting as safe (see [`ShootConfig::rollback_danger_m_s`]); `None` when none is.
fn strength(cx: &Context, cfg: &ShootConfig, ball: Vec2, direction: Vec2, speed: f32) -> Option<f32> {
    KICK_STRENGTHS
        .into_iter()
        .find(|s| kick_allowed(cx, cfg, ball, direction * (cx.robot.kick_speed_m_s * s + speed), true))
}

/// [`shoot`] without the pressed kick: lining up on the aim and kicking when lined up; pressed,
/// the lined-up robot drives into the ball at the pressed speed (an opponent pushing the ball
/// the other way must be pushed back).
fn steer(
    cx: &Context,
    cfg: &ShootConfig,
    shot: &Shot,
    mut obstacles: heapless::Vec<Obstacle, MAX_OBSTACLES>,
) -> Action {
    let Shot { pose, heading_now, turn_rate, speed: moving_at, ball, meet, target, pressed } = *shot;
    let contact = cx.contact_m();
    let standoff = contact + cfg.standoff_gap_m;
    let half_size = cx.robot.half_size_m;
    let (aim, room) = aim_with_room(cx, cfg, meet, target);
    let aim_angle = aim.y.atan2(aim.x);
    // Only in their half: swept along our end wall, the ball would pass our goal.
    let corner = meet.x > 0.0 && (cx.half_extent - meet.abs()).max_element() < cfg.corner_within_m;
    if !room && corner && cfg.corner_spin_rad_s > 0.0 {
        return Action::drive(spin_out(cx, cfg, pose, meet, target));
    }
    let facing = Vec2::new(pose.heading.cos(), pose.heading.sin());
    let to_ball = meet - pose.position;
    let along = to_ball.dot(aim);
    let lateral = (to_ball - aim * along).length();
    let lined_up = facing.dot(aim) > cfg.alignment_rad.cos()
        && along > 0.0
        && lateral < cfg.lined_up_lateral * half_size;
    if pressed && !lined_up && along > 0.0 && along < cfg.tackle_within_m && lateral < along {
        // Pressed, and on the ball's goal side: no time to line up; drive into the ball (a
        // snap kick clears it once it is on the kicker).
        let goal = Goal {
            target: ball,
            heading: None,
            arrive_in_s: Some(0.0),
            facing: Facing::Forward,
            final_stage: false,
        };
        return Action::drive(cx.drive(pose, &goal, &[]));
    }
    let facing_aim = facing.dot(aim) > cfg.alignment_rad.cos();
    // A robot whose corners would meet a wall as it turns (they reach its radius) cannot turn
    // on the spot there: the corner jams against the wall. It goes back to the place behind
    // the ball, which has room.
    let room_to_turn =
        (cx.half_extent - pose.position.abs()).min_element() > cx.robot.radius_m() + cx.motion.wall_gap_m;
    if !facing_aim
        && room_to_turn
        && along > 0.0
        && along < standoff + cfg.turn_in_place_depth_m
        && lateral < cfg.turn_in_place_lateral * half_size
    {
        // Already behind the ball but not facing the aim: turn on the spot rather than go
        // back round to the place behind it.
        let e = wrap(aim_angle - pose.heading);
        return Action::drive(motion::turn_on_spot(cx.motion, cx.robot.half_track_m, e));
    }
    if !lined_up {
        // Coming from the wrong side, the ball itself is an obstacle to go round, kept a
        // corner's reach off (a robot turning beside it would sweep it with a corner). (A full
        // list has no room for it: the robot then goes straight for the place behind it.)
        if along < standoff {
            if let Some(wheels) = back_off(cx, cfg, pose, ball) {
                return Action::drive(wheels);
            }
            let _ = obstacles.push(ball_obstacle(cx, cfg, ball));
        }
        let goal = Goal {
            target: meet - aim * standoff,
            heading: Some(aim_angle),
            arrive_in_s: None,
            facing: Facing::Forward,
            final_stage: false,
        };
        return Action::drive(cx.drive(pose, &goal, &obstacles));
    }
    // Lined up: roll in at the shot speed and fire a little before contact, early enough for
    // the latency of the radio and of the firmware's tick, during which the robot closes the gap.
    let speed = if pressed { cfg.pressed_m_s } else { cfg.approach_m_s };
    let goal = Goal {
        target: meet + aim * cfg.follow_through_m,
        heading: Some(aim_angle),
        arrive_in_s: Some(cfg.follow_through_m / speed),
        facing: Facing::Forward,
        final_stage: false,
    };
    // The gap closes at the speed the robot has (a 10 ms pulse fired into air costs the
    // recharge time), never faster than the speed asked for.
    let lead = cfg.kicker_reach_m + moving_at.clamp(0.0, speed) * cx.command_latency_s;
    // Fired on the ball where it is now, wherever it was to be met.
    let now = (ball - pose.position).dot(aim);
    let on_kicker = now <= contact + lead && (now > 0.0 || meet == ball);
    // The kick leaves along the heading the robot will have when the command acts, which a
    // turning robot has not yet: a robot turning fast does not kick.
    let steady = turn_rate.abs() <= cfg.max_kick_turn_rate_rad_s;
    let at_kick = heading_now + turn_rate * cx.command_latency_s;
    let leaving = Vec2::new(at_kick.cos(), at_kick.sin()) * (cx.robot.kick_speed_m_s + speed);
    let kick = (on_kicker && steady && kick_allowed(cx, cfg, ball, leaving, false)).then_some(1.0);
    Action { wheels: cx.drive(pose, &goal, &[]), kick }
}

/// The ball as an obstacle to go round, for a robot on its wrong side: kept a corner's reach
/// and [`ShootConfig::ball_clearance_m`] off (a robot turning beside it would sweep it with a
/// corner).
pub fn ball_obstacle(cx: &Context, cfg: &ShootConfig, ball: Vec2) -> Obstacle {
    Obstacle {
        centre: ball,
        radius: cx.corner_reach_m() + cfg.ball_clearance_m,
        slow_near: false,
        untouchable: false,
    }
}

/// A robot upfield of the ball (the ball between it and our goal) already inside
/// [`ball_obstacle`], where a turn could sweep it with a corner towards our goal: wheels that
/// take it straight off along its heading, forwards or backwards, whichever leaves the ball, at
/// [`ShootConfig::back_off_m_s`] and without turning (avoidance would turn it out of the
/// obstacle). `None` when it is clear of the ball.
pub fn back_off(cx: &Context, cfg: &ShootConfig, pose: Pose, ball: Vec2) -> Option<WheelSpeeds> {
    let to_ball = ball - pose.position;
    let reach = ball_obstacle(cx, cfg, ball).radius;
    if cfg.back_off_m_s <= 0.0 || to_ball.x >= 0.0 || to_ball.length_squared() >= reach * reach {
        return None;
    }
    let facing = Vec2::new(pose.heading.cos(), pose.heading.sin());
    let v = -cfg.back_off_m_s.copysign(facing.dot(to_ball));
    Some(WheelSpeeds { left: v, right: v })
}

/// Bank shots are played by balls this near a long wall (centre to the wall's line), m.
pub const BANK_WITHIN_M: f32 = 0.15;

/// The direction that sends a ball at `ball` off the near long wall to `target`, with the
/// wall's restitution e and friction (the ball filter's): the ball's centre meets the line
/// y = ±(half width − radius) at x_w, where the slope after the bounce, e / a times the one
/// before turned round (a the share of the along-wall speed kept, which depends on the slope:
/// a few rounds settle it), leads to the target. `None` when the target is not ahead of the
/// ball along x, or when the shot would meet the wall steeper than
/// [`ShootConfig::bank_steepest_rad`].
pub fn bank_shot(cx: &Context, cfg: &ShootConfig, ball: Vec2, target: Vec2) -> Option<Vec2> {
    let side = if ball.y >= 0.0 { 1.0 } else { -1.0 };
    // In the frame where the near wall is at +y.
    let (yb, yt) = (ball.y * side, target.y * side);
    let wall = cx.half_extent.y - cx.ball.radius_m;
    if target.x <= ball.x + 0.05 || yb >= wall || yt >= wall || wall - yb > BANK_WITHIN_M {
        return None;
    }
    // Before: slope (wall - yb) / (xw - xb); after: (yt - wall) / (xt - xw) = -(e / a) · before.
    let (a, b) = (wall - yb, wall - yt);
    let mut along = 1.0;
    let mut xw = ball.x;
    for _ in 0..4 {
        let e = (cx.ball.wall_restitution / along).max(0.05);
        xw = (b * ball.x + e * a * target.x) / (b + e * a);
        along = crate::filter::ball::along_factor(cx.ball, a, (xw - ball.x).max(1e-6));
    }
    let direction = Vec2::new(xw - ball.x, a * side).normalize_or_zero();
    (xw > ball.x && direction.y.abs() <= cfg.bank_steepest_rad.sin()).then_some(direction)
}

/// Where a kick ends: into their goal (+x), into ours (-x), or on the field within the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KickEnd {
    /// The ball enters the goal we attack.
    Theirs,
    /// The ball enters our own goal, or rolls through our half towards it.
    Ours,
    /// It stops, or is still rolling, on the field, here (m).
    Field(Vec2),
}

/// The path of a ball at `ball` leaving at `velocity` (m/s), by the ball filter's rolling model
/// with its wall bounces, to where it ends within the horizon: a teammate in the way
/// ([`Context::mates`]) ends it where it would meet them (a ball kicked into a robot comes back
/// off it: in our half that is a danger, as a clear into a teammate was, straight back at our
/// goal); an opponent in the way ([`Context::opponents`]) bounces it back, as off a round
/// body of the robots' reach giving back [`ShootConfig::robot_restitution`] of the normal
/// speed (in the tournaments every goal against the simulator's `wall` and `idle` teams was a
/// shot of ours come back off one of them and deflected into our goal by one of ours).
///
/// A ball coming back through our half counts as [`KickEnd::Ours`] when faster than
/// `danger_m_s` there (0: always).
pub fn kick_end(cx: &Context, cfg: &ShootConfig, ball: Vec2, velocity: Vec2, danger_m_s: f32) -> KickEnd {
    const STEP_S: f64 = 0.02;
    let mut s = BallState { position: ball, velocity, spin: 0.0, t: 0.0 };
    let steps = (f64::from(cfg.kick_horizon_s) / STEP_S).ceil() as u32;
    // A teammate is a body of our model: its corners' reach is ours.
    let reach = cx.corner_reach_m() + cfg.mate_margin_m;
    // Not an opponent at the ball (within the pressed distance of where it starts): a kick into
    // it is a tackle, and not kicking lets it push the ball our way (against the `chaser` team,
    // bouncing off those too doubled our own goals).
    let opponents: heapless::Vec<Vec2, MAX_OBSTACLES> = cx
        .opponents
        .iter()
        .copied()
        .filter(|&o| (o - ball).length() >= cfg.pressed_within_m)
        .take(MAX_OBSTACLES)
        .collect();
    for _ in 0..steps {
        s = roll(cx.ball, cx.field, s, s.t + STEP_S);
        if cx.mates.iter().any(|&m| (m - s.position).length_squared() < reach * reach) {
            return KickEnd::Field(s.position);
        }
        for &o in &opponents {
            let off = s.position - o;
            // Bounced once, as it comes in: going away, it has been.
            if off.length_squared() < reach * reach && s.velocity.dot(off) < 0.0 {
                let n = off.normalize_or(-s.velocity.normalize_or(Vec2::X));
                s.velocity -= n * ((1.0 + cfg.robot_restitution) * s.velocity.dot(n));
                s.spin = 0.0;
            }
        }
        match cx.field.goal_side(s.position.x, s.position.y) {
            Some(side) if side > 0.0 => return KickEnd::Theirs,
            Some(_) => return KickEnd::Ours,
            // Back through our half towards our goal, fast (off their end wall, say): a danger
            // whether or not it gets there. A slow one is a clear that came back.
            None if s.position.x < 0.0
                && s.velocity.x < 0.0
                && velocity.x > 0.0
                && s.velocity.length() > danger_m_s =>
            {
                return KickEnd::Ours;
            }
            None if s.velocity == Vec2::ZERO => return KickEnd::Field(s.position),
            None => {}
        }
    }
    KickEnd::Field(s.position)
}

/// Whether a kick may be fired: never one whose predicted path ends in our goal, rolls back
/// through our half towards it (`lenient`: only faster than the danger speed), or stops in our
/// half; one that goes into theirs, or leaves the ball in their half (a ball against a wall
/// played along it), may (otherwise the robot keeps pushing the ball instead of kicking).
///
/// An aimed shot (not `lenient`) as it may really go must not be a danger either: turned by
/// [`ShootConfig::doubt_turn_rad`] either way, and off walls that give back only
/// [`ShootConfig::doubt_restitution`] of the model's restitution (a ball kicked against a wall
/// it is at leaves softer and flatter than the model says), its path must not end in our goal
/// or come back through our half faster than [`ShootConfig::rollback_danger_m_s`] (counting
/// every slow roll back as a danger there too left a bank shot a window of 2°, narrower than
/// the robots' heading at the kick, and the robot pushed the ball along the wall instead of
/// kicking). (A snap kick, `lenient`, is not doubted: it is taken under
/// pressure, and it is tried at each of [`KICK_STRENGTHS`], so the doubts would cost its path
/// many times a tick.)
fn kick_allowed(cx: &Context, cfg: &ShootConfig, ball: Vec2, velocity: Vec2, lenient: bool) -> bool {
    let danger = if lenient { cfg.rollback_danger_m_s } else { 0.0 };
    let nominal = match kick_end(cx, cfg, ball, velocity, danger) {
        KickEnd::Theirs => true,
        KickEnd::Ours => false,
        KickEnd::Field(end) => end.x > 0.0,
    };
    if !nominal || lenient {
        return nominal;
    }
    let soft =
        BallFilterConfig { wall_restitution: cx.ball.wall_restitution * cfg.doubt_restitution, ..*cx.ball };
    let soft_cx = Context { ball: &soft, ..*cx };
    let turned = |a: f32| Vec2::from_angle(a).rotate(velocity);
    [(cx, turned(cfg.doubt_turn_rad)), (cx, turned(-cfg.doubt_turn_rad)), (&soft_cx, velocity)]
        .into_iter()
        .all(|(c, v)| kick_end(c, cfg, ball, v, cfg.rollback_danger_m_s) != KickEnd::Ours)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;

    fn with_context<T>(f: impl FnOnce(&Context, &ShootConfig) -> T) -> T {
        super::super::with_context(|cx, skills| f(cx, &skills.shoot))
    }

    #[test]
    fn a_bank_shot_off_the_near_wall_goes_in_by_the_rolling_model() {
        with_context(|cx, cfg| {
            let goal = Vec2::new(1.37, 0.0);
            for ball in [Vec2::new(0.6, 0.70), Vec2::new(0.3, -0.68), Vec2::new(1.0, 0.66)] {
                let dir = bank_shot(cx, cfg, ball, goal).expect("a bank shot");
                // Towards the near wall, forwards.
                assert!(dir.x > 0.0 && dir.y * ball.y > 0.0, "{ball}: {dir}");
                assert_eq!(kick_end(cx, cfg, ball, dir * 4.0, 0.0), KickEnd::Theirs, "{ball}: {dir}");
            }
            // Not for a ball out in the open, nor one level with or past the target.
            assert_eq!(bank_shot(cx, cfg, Vec2::new(0.5, 0.2), goal), None);
            assert_eq!(bank_shot(cx, cfg, Vec2::new(1.36, 0.7), goal), None);
        });
    }

    #[test]
    fn a_bank_shot_steeper_than_the_limit_is_not_played() {
        with_context(|cx, cfg| {
            // By the long wall 0.14 m short of the goal line: off the wall into the goal is
            // a shot at over 75° to it.
            let (ball, goal) = (Vec2::new(1.23, 0.64), Vec2::new(1.37, 0.0));
            let steep = ShootConfig { bank_steepest_rad: 90f32.to_radians(), ..*cfg };
            let dir = bank_shot(cx, &steep, ball, goal).expect("a bank shot with no limit");
            assert!(dir.y.asin() > cfg.bank_steepest_rad, "{dir}");
            assert_eq!(bank_shot(cx, cfg, ball, goal), None);
        });
    }

    #[test]
    fn a_doubted_path_that_rolls_slowly_back_into_our_half_does_not_stop_a_bank_shot() {
        with_context(|cx, cfg| {
            // A bank shot 3° off its aim (the heading a robot has at the kick): in by the
            // model; 4° further it misses, and comes back off their end wall slowly.
            let (ball, goal) = (Vec2::new(0.561, 0.624), Vec2::new(1.37, 0.0));
            let aim = bank_shot(cx, cfg, ball, goal).expect("a bank shot");
            let v = Vec2::from_angle(3f32.to_radians()).rotate(aim) * (cx.robot.kick_speed_m_s + 0.5);
            assert_eq!(kick_end(cx, cfg, ball, v, 0.0), KickEnd::Theirs);
            let wider = Vec2::from_angle(cfg.doubt_turn_rad).rotate(v);
            assert_eq!(kick_end(cx, cfg, ball, wider, 0.0), KickEnd::Ours);
            assert_ne!(kick_end(cx, cfg, ball, wider, cfg.rollback_danger_m_s), KickEnd::Ours);
            assert!(kick_allowed(cx, cfg, ball, v, false));
        });
    }

    #[test]
    fn a_kick_that_goes_in_only_if_it_goes_exactly_right_is_not_fired() {
        with_context(|cx, cfg| {
            // At the far post's inside from the middle: in by the model, but 4° wider it
            // comes back off the end wall through our half.
            let ball = Vec2::new(0.3, 0.0);
            let post = Vec2::new(1.37, cx.field.half_goal() - cx.ball.radius_m - 0.005);
            let v = (post - ball).normalize() * cx.robot.kick_speed_m_s;
            assert_eq!(kick_end(cx, cfg, ball, v, 0.0), KickEnd::Theirs);
            assert!(!kick_allowed(cx, cfg, ball, v, false));
            let trusting = ShootConfig { doubt_turn_rad: 0.0, doubt_restitution: 1.0, ..*cfg };
            assert!(kick_allowed(cx, &trusting, ball, v, false));
            // Straight at the goal's middle it is fired.
            assert!(kick_allowed(cx, cfg, ball, Vec2::X * cx.robot.kick_speed_m_s, false));
        });
    }

    #[test]
    fn a_ball_in_their_corner_is_swept_out_by_a_spin_and_one_in_ours_is_not() {
        with_context(|cx, cfg| {
            let goal = Vec2::new(1.37, 0.0);
            let spin_at = |ball: Vec2, target: Vec2| {
                let (place, into) = spin_place(cx, cfg, ball);
                let heading = into.y.atan2(into.x);
                let shot = Shot {
                    pose: Pose { position: place, heading, reversing: false },
                    heading_now: heading,
                    turn_rate: 0.0,
                    speed: 0.0,
                    ball,
                    meet: ball,
                    target,
                    pressed: false,
                };
                shoot(cx, cfg, &shot, heapless::Vec::new()).wheels
            };
            // In their corner by the +y wall: clockwise (the face sweeps it towards -y, the goal).
            let w = spin_at(Vec2::new(1.33, 0.72), goal);
            assert!(w.left > 1.0 && (w.left + w.right).abs() < 1e-6, "{w:?}");
            // By the -y wall: anticlockwise.
            let w = spin_at(Vec2::new(1.33, -0.72), goal);
            assert!(w.right > 1.0 && (w.left + w.right).abs() < 1e-6, "{w:?}");
            // In our own corner (a clear upfield): no spin, it could sweep the ball past our goal.
            let w = spin_at(Vec2::new(-1.33, 0.72), Vec2::new(0.5, 0.0));
            assert!((w.left + w.right).abs() > 1e-3 || w.left.abs() < 1.0, "{w:?}");
        });
    }

    #[test]
    fn a_robot_facing_along_a_wall_fits_closer_to_it_than_one_turned_diagonally() {
        with_context(|cx, cfg| {
            // 11 cm from the long wall (centre to wall): a shot along the wall has room (the
            // body's half size plus the gaps), which a fixed margin of a diagonal body's reach
            // refused.
            let ball = Vec2::new(0.3, 0.65);
            let target = Vec2::new(1.37, 0.65);
            let a = aim(cx, cfg, ball, target);
            assert!((a - Vec2::X).length() < 1e-3, "{a}");
        });
    }

    #[test]
    fn a_kick_that_rolls_back_towards_our_goal_is_seen() {
        with_context(|cx, cfg| {
            // Into the end wall beside their goal, hard: it comes back through our half.
            let h: f32 = -0.13;
            let end = kick_end(cx, cfg, Vec2::new(0.12, 0.59), Vec2::new(h.cos(), h.sin()) * 4.0, 0.0);
            assert_eq!(end, KickEnd::Ours);
            // Straight at their goal from in front of it.
            assert_eq!(kick_end(cx, cfg, Vec2::new(0.5, 0.0), Vec2::new(3.0, 0.0), 0.0), KickEnd::Theirs);
        });
    }

    #[test]
    fn a_snap_kick_towards_our_end_is_never_fired_even_when_the_walls_would_bring_it_back() {
        with_context(|cx, cfg| {
            // From the middle at 128°, full strength: by the rolling model it comes off the long
            // wall and our end wall and stops in their half (a real one went into our goal).
            let ball = Vec2::new(-0.04, -0.28);
            let d = Vec2::new(128f32.to_radians().cos(), 128f32.to_radians().sin());
            let v = d * cx.robot.kick_speed_m_s;
            assert!(matches!(kick_end(cx, cfg, ball, v, 1.0), KickEnd::Field(p) if p.x > 0.0));
            // A robot facing that way with the ball on its kicker does not snap-kick it.
            let pose =
                Pose { position: ball - d * cx.contact_m(), heading: 128f32.to_radians(), reversing: false };
            assert_eq!(snap_kick(cx, cfg, pose, 0.0, ball), None);
            // Turned upfield, it does.
            let up = Vec2::new(1.0, 0.3).normalize();
            let pose =
                Pose { position: ball - up * cx.contact_m(), heading: up.y.atan2(up.x), reversing: false };
            assert!(snap_kick(cx, cfg, pose, 0.0, ball).is_some());
        });
    }

    #[test]
    fn a_kick_into_a_teammate_in_our_half_is_not_fired() {
        with_context(|cx, cfg| {
            // A kick from by our goal, straight upfield at full strength: allowed alone.
            let ball = Vec2::new(-0.8, -0.1);
            let up = Vec2::new(1.0, 0.05).normalize();
            let v = up * cx.robot.kick_speed_m_s;
            assert!(kick_allowed(cx, cfg, ball, v, false));
            assert!(kick_allowed(cx, cfg, ball, v, true));
            // A teammate 0.5 m on in its path, still in our half (a clear into one came straight
            // back into our goal): refused, aimed or snapped; one a robot's reach off the path
            // does not stop it.
            let mate = ball + up * 0.5;
            let mates = [mate];
            let with_mate = Context { mates: &mates, ..*cx };
            assert!(matches!(kick_end(&with_mate, cfg, ball, v, 0.0), KickEnd::Field(p) if p.x < 0.0));
            assert!(!kick_allowed(&with_mate, cfg, ball, v, false));
            assert!(!kick_allowed(&with_mate, cfg, ball, v, true));
            let aside = [mate + up.perp() * (cx.corner_reach_m() + cfg.mate_margin_m + 0.05)];
            assert!(kick_allowed(&Context { mates: &aside, ..*cx }, cfg, ball, v, false));
            // A teammate in their half in the path: the ball stops by it there, which is allowed.
            let far = [Vec2::new(0.6, 0.0)];
            let shot = Vec2::new(3.0, 0.0);
            assert!(kick_allowed(&Context { mates: &far, ..*cx }, cfg, Vec2::new(0.2, 0.0), shot, false));
        });
    }

    #[test]
    fn a_shot_into_an_opponent_comes_back_off_it_and_is_not_fired() {
        with_context(|cx, cfg| {
            // From just inside their half straight at the goal's centre, an opponent 0.4 m on
            // in the way (the `idle` team's, as in the tournaments' own goals): the ball comes
            // back through our half, so the kick is refused.
            let ball = Vec2::new(0.35, -0.1);
            let v = (Vec2::new(1.37, 0.0) - ball).normalize() * cx.robot.kick_speed_m_s;
            assert!(kick_allowed(cx, cfg, ball, v, false), "alone it goes in");
            let opponents = [ball + v.normalize() * 0.4];
            let blocked = Context { opponents: &opponents, ..*cx };
            assert_eq!(kick_end(&blocked, cfg, ball, v, 0.0), KickEnd::Ours);
            assert!(!kick_allowed(&blocked, cfg, ball, v, false));
            // One beside the path does not stop it.
            let aside = [opponents[0] + v.normalize().perp() * 0.2];
            assert_eq!(kick_end(&Context { opponents: &aside, ..*cx }, cfg, ball, v, 0.0), KickEnd::Theirs);
            // One at the ball, pressing it, is tackled: the kick is fired.
            let at_ball = [ball + v.normalize() * (cfg.pressed_within_m * 0.5)];
            assert!(kick_allowed(&Context { opponents: &at_ball, ..*cx }, cfg, ball, v, false));
        });
    }

    #[test]
    fn a_robot_by_the_ball_on_its_upfield_side_backs_straight_off_it() {
        with_context(|cx, cfg| {
            let ball = Vec2::new(-1.1, -0.09);
            // Upfield of the ball with it by its front corner (a turn there swept one into our
            // goal): both wheels the same (no turn), backwards, away from the ball.
            let pose =
                Pose { position: Vec2::new(-1.04, 0.0), heading: -150f32.to_radians(), reversing: false };
            let w = back_off(cx, cfg, pose, ball).expect("backs off");
            assert_eq!(w.left, w.right);
            assert!(w.left < 0.0, "{w:?}");
            // Facing away from it, forwards.
            let away = Pose { heading: 30f32.to_radians(), ..pose };
            let w = back_off(cx, cfg, away, ball).expect("backs off");
            assert!(w.left == w.right && w.left > 0.0, "{w:?}");
            // Clear of its corners' reach, or on the ball's goal side (a sweep sends it
            // upfield), it does not.
            let clear = Pose { position: ball + Vec2::new(0.2, 0.0), ..pose };
            assert_eq!(back_off(cx, cfg, clear, ball), None);
            let goal_side = Pose { position: ball + Vec2::new(-0.06, 0.09), ..pose };
            assert_eq!(back_off(cx, cfg, goal_side, ball), None);
        });
    }
}
