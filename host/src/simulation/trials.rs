//! Seeded trials of the skills on the simulator, with its default noise and latency and the
//! firmware in the loop: the measurements of the skills (goto, goto among obstacles,
//! intercept, shoot) and the runs that T̂ is fitted to. Used by `cmunited fit-time`, the
//! `motion_trials` bench and the tests.
//!
//! Every pose is drawn over the whole legal field: anywhere the robot's square fits inside the
//! walls at its heading, corners included. Each trial says where it was played ([`Place`]), so
//! that the figures can be split by place. Success is judged on what a user sees: the settled
//! pose against the requested one, the real touch, the goal.
//!
//! Seeds: the bench and the tests report on seeds below [`FIT_SEEDS`]; `cmunited fit-time` fits
//! on seeds from [`FIT_SEEDS`] up, so a fit is never judged on the runs it was fitted to.

use proto::msg::TeamColor;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use sim::{GameEvent, RobotSetup, Setup, SimConfig, SimEvent};

use crate::{
    BrainConfig,
    brain::{Note, Task},
    control::{
        motion::{self, Facing, Goal, Pose},
        time_estimate::Features,
    },
    geom::{FieldGeometry, RobotModel, Vec2, body_extent, wrap},
    simulation::{Event, SimLoop},
};

/// The first seed of the fitting runs; reported trials use seeds below it.
pub const FIT_SEEDS: u64 = 1_000_000;

/// A goto is done within this distance of the requested target, m …
pub const GOTO_WITHIN_M: f32 = 0.02;
/// … and this angle of the requested heading, rad (10°).
pub const GOTO_WITHIN_RAD: f32 = 10.0 * core::f32::consts::PI / 180.0;
/// Settled: the robot stayed within the goal (and moved less than this much) for the last
/// [`SETTLE_S`] of the trial, m.
pub const SETTLE_M: f32 = 0.005;
/// See [`SETTLE_M`], s.
pub const SETTLE_S: f64 = 0.5;

/// Where on the field a trial was played.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Place {
    /// More than [`NEAR_WALL_M`] from every wall.
    Open,
    /// Within [`NEAR_WALL_M`] of one wall.
    NearWall,
    /// Within [`NEAR_WALL_M`] of a long wall and of an end wall.
    Corner,
    /// A shot from more than [`SHARP_ANGLE_RAD`] off the line to the goal (shoot only; open
    /// field).
    SharpAngle,
}

impl Place {
    /// Every place, in the order the tables print them.
    pub const ALL: [Self; 4] = [Self::Open, Self::NearWall, Self::Corner, Self::SharpAngle];

    /// The place's name in a table.
    pub fn name(self) -> &'static str {
        match self {
            Self::Open => "open field",
            Self::NearWall => "near a wall",
            Self::Corner => "corner",
            Self::SharpAngle => "sharp angle",
        }
    }
}

/// A point this close to a wall (centre to wall), m, is near it.
pub const NEAR_WALL_M: f32 = 0.15;
/// A shot is at a sharp angle beyond this angle between the goal's direction and +x, rad (50°).
pub const SHARP_ANGLE_RAD: f32 = 50.0 * core::f32::consts::PI / 180.0;

/// Where `p` is on `field`.
pub fn place(field: &FieldGeometry, p: Vec2) -> Place {
    let near_side = field.half_width() - p.y.abs() < NEAR_WALL_M;
    let near_end = field.half_length() - p.x.abs() < NEAR_WALL_M;
    match (near_side, near_end) {
        (true, true) => Place::Corner,
        (true, false) | (false, true) => Place::NearWall,
        (false, false) => Place::Open,
    }
}

/// Whether a robot at `p` with `heading` fits inside the walls (with `margin` to spare), m.
fn legal(field: &FieldGeometry, robot: &RobotModel, p: Vec2, heading: f32, margin: f32) -> bool {
    let e = body_extent(robot, heading) + margin;
    p.x.abs() <= field.half_length() - e && p.y.abs() <= field.half_width() - e
}

/// A pose drawn uniformly over the whole legal field: the robot's square inside the walls at
/// its heading (5 mm to spare, so that it does not start pressed against a wall).
fn legal_pose(rng: &mut Pcg64, field: &FieldGeometry, robot: &RobotModel) -> (Vec2, f32) {
    let pi = core::f32::consts::PI;
    let (hl, hw) = (field.half_length() - robot.half_size_m, field.half_width() - robot.half_size_m);
    loop {
        let p = Vec2::new(rng.random_range(-hl..hl), rng.random_range(-hw..hw));
        let h = rng.random_range(-pi..pi);
        if legal(field, robot, p, h, 0.005) {
            return (p, h);
        }
    }
}

fn robot_setup(team: TeamColor, id: u8, (p, heading): (Vec2, f32)) -> RobotSetup {
    RobotSetup { team, id, x: p.x, y: p.y, heading }
}

/// The outcome of one goto trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GotoOutcome {
    /// When the robot came within [`GOTO_WITHIN_M`] and [`GOTO_WITHIN_RAD`] of the requested
    /// pose to stay (settled at the end of the trial), s; `None`: not there, or not settled.
    pub arrived_s: Option<f64>,
    /// Whether our robot ever touched another robot.
    pub contact: bool,
    /// Obstacles placed (always the number asked for).
    pub obstacles: usize,
    /// Distance of the final position from the requested one, m.
    pub final_error_m: f32,
    /// Angle of the final heading from the requested one, rad.
    pub final_error_rad: f32,
    /// Where the target is.
    pub place: Place,
    /// T̂'s features at the start (for the face the controller chose).
    pub features: Features,
}

/// What a trials bench binary is asked for by its environment: `TRIALS_SCALE` (a share of the
/// trials; 0.02 unless run with `--bench`, so that `cargo test --benches` stays quick),
/// `SEED_OFFSET` (seeds of one's own, to tune on) and `BRAIN_CONFIG` (a brain configured as
/// `--config` does).
#[derive(Debug, Clone, Copy)]
pub struct BenchEnv {
    /// Share of each family's trials to run.
    pub scale: f64,
    /// Added to every seed.
    pub seed_offset: u64,
    /// The brain the trials run.
    pub brain: BrainConfig,
}

impl BenchEnv {
    /// Reads the environment and the command line.
    ///
    /// # Errors
    /// `BRAIN_CONFIG` names a file that cannot be read or is not a configuration.
    pub fn from_env() -> Result<Self, String> {
        let quick = !std::env::args().any(|a| a == "--bench");
        let number = |name: &str| std::env::var(name).ok().and_then(|s| s.parse::<f64>().ok());
        let brain = match std::env::var_os("BRAIN_CONFIG") {
            None => BrainConfig::default(),
            Some(path) => {
                BrainConfig::load(std::path::Path::new(&path)).map_err(|e| format!("BRAIN_CONFIG: {e}"))?
            }
        };
        Ok(Self {
            scale: number("TRIALS_SCALE").unwrap_or(if quick { 0.02 } else { 1.0 }),
            seed_offset: std::env::var("SEED_OFFSET").ok().and_then(|s| s.parse().ok()).unwrap_or(0),
            brain,
        })
    }

    /// How many of a family of `k` trials to run (at least one).
    pub fn count(&self, k: u64) -> u64 {
        ((k as f64 * self.scale).ceil() as u64).max(1)
    }
}

/// How long a goto trial lasts, s.
pub const GOTO_LIMIT_S: f64 = 8.0;

/// A goto from a random legal pose to a random legal pose at least 0.3 m away (more with
/// obstacles), with `obstacles` static robots placed on the straight way between them (all of
/// them: a layout that cannot be made is drawn again); 8 s, judged at the end.
pub fn goto(seed: u64, obstacles: usize, brain: BrainConfig) -> GotoOutcome {
    goto_watched(seed, obstacles, brain, |_| {})
}

/// [`goto`], with `watch` called after every step (to trace a trial).
pub fn goto_watched(
    seed: u64,
    obstacles: usize,
    brain: BrainConfig,
    mut watch: impl FnMut(&SimLoop),
) -> GotoOutcome {
    let mut rng = Pcg64::seed_from_u64(seed);
    let config = SimConfig { seed, ..SimConfig::default() };
    let (field, robot) = (config.field, config.robot.model);
    // Obstacles are kept out of the brain's clearance round the target, so it is never moved.
    let keep_clear = 2.0 * robot.radius_m() + brain.motion.obstacle_clearance_m + 0.01;
    let (start, target, robots) = 'draw: loop {
        let start = legal_pose(&mut rng, &field, &robot);
        let target = legal_pose(&mut rng, &field, &robot);
        let (s, t) = (start.0, target.0);
        if (t - s).length() < 0.3 + 0.3 * obstacles as f32 {
            continue;
        }
        let mut robots = vec![robot_setup(TeamColor::Yellow, 0, start)];
        for k in 0..obstacles {
            let placed = (0..50).find_map(|_| {
                let along = rng.random_range(0.3..0.7f32);
                let side = (t - s).perp().normalize_or_zero() * rng.random_range(-0.05..0.05f32);
                let p = s.lerp(t, along) + side;
                let h = rng.random_range(-3.0..3.0f32);
                let clear = robots.iter().all(|r| (Vec2::new(r.x, r.y) - p).length() > 0.25)
                    && (p - t).length() > keep_clear
                    && legal(&field, &robot, p, h, 0.005);
                clear.then_some((p, h))
            });
            match placed {
                Some(pose) => robots.push(robot_setup(TeamColor::Blue, k as u8, pose)),
                None => continue 'draw,
            }
        }
        break (start, target, robots);
    };
    let setup = Setup { ball_xy: (0.0, -field.half_width() + 0.03), ball_velocity: (0.0, 0.0), robots };
    let mut lp = SimLoop::new(config, &setup, brain);
    let (t, th) = target;
    let _ = lp.brain.set_task(0, Task::Goto { target: t, heading: th });
    let goal =
        Goal { target: t, heading: Some(th), arrive_in_s: None, facing: Facing::Either, final_stage: false };
    let pose = Pose { position: start.0, heading: start.1, reversing: false };
    let (features, _) = motion::chosen_features(&brain.motion, pose, &goal);
    let mut contact = false;
    // The last time the robot was outside the goal, and where it was at each step.
    let mut outside_at = 0.0;
    let mut track: Vec<(f64, Vec2)> = Vec::new();
    while lp.sim.time() < GOTO_LIMIT_S {
        lp.step();
        watch(&lp);
        contact |= lp.sim.robot_in_contact(TeamColor::Yellow, 0);
        let Some(r) = lp.sim.robot(TeamColor::Yellow, 0) else { break };
        let p = Vec2::new(r.x, r.y);
        if (p - t).length() > GOTO_WITHIN_M || wrap(r.heading - th).abs() > GOTO_WITHIN_RAD {
            outside_at = lp.sim.time();
        }
        track.push((lp.sim.time(), p));
    }
    let end = lp.sim.time();
    let last = track.last().map_or(start.0, |s| s.1);
    let final_heading = lp.sim.robot(TeamColor::Yellow, 0).map_or(start.1, |r| r.heading);
    let settled = end - outside_at >= SETTLE_S
        && track.iter().filter(|s| s.0 >= end - SETTLE_S).all(|s| (s.1 - last).length() < SETTLE_M);
    GotoOutcome {
        arrived_s: settled.then_some(outside_at),
        contact,
        obstacles: lp.sim.robots().count() - 1,
        final_error_m: (last - t).length(),
        final_error_rad: wrap(final_heading - th).abs(),
        place: place(&field, t),
        features,
    }
}

/// The outcome of one intercept trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InterceptOutcome {
    /// Whether the interception was feasible (decided from the ground truth before the run).
    pub feasible: bool,
    /// Time from the plan judged (see [`intercept`]) to the robot touching the ball, s.
    pub touched_s: Option<f64>,
    /// That plan's t*, s (from the `InterceptPlanned` event).
    pub t_hat_s: Option<f32>,
    /// Where the robot started.
    pub place: Place,
}

/// Feasible: the ball stays 15 cm inside the walls until some time t ≤ 2.5 s at which a robot
/// leaving after 0.4 s (turning, accelerating) at 1 m/s could be touching it. The ball is taken
/// to roll straight, slowing at the simulator's rolling deceleration.
fn feasible(field: &FieldGeometry, robot: Vec2, ball: Vec2, v: Vec2, decel: f32, reach: f32) -> bool {
    let speed = v.length();
    let dir = v / speed;
    (1..=250)
        .map(|k| k as f32 * 0.01)
        .take_while(|&t| {
            let s = (speed * t - 0.5 * decel * t * t).max(0.0).min(speed * speed / (2.0 * decel));
            let p = ball + dir * s;
            p.x.abs() < field.half_length() - 0.15 && p.y.abs() < field.half_width() - 0.15
        })
        .any(|t| {
            let s = (speed * t - 0.5 * decel * t * t).max(0.0).min(speed * speed / (2.0 * decel));
            ((ball + dir * s) - robot).length() - reach <= 1.0 * (t - 0.4).max(0.0)
        })
}

/// The ball filter's time to learn a rolling ball's velocity (18 frames), s.
pub const FILTER_SETTLE_S: f64 = 0.3;

/// A ball rolling at 0.5–2 m/s from a random place in a random direction; our robot from a
/// random legal pose intercepts it; 4 s at most. T̂ is judged on the plan in force once the
/// ball filter has watched the ball roll for [`FILTER_SETTLE_S`]: the last `InterceptPlanned`
/// event made by then (or the first after, if none was).
pub fn intercept(seed: u64, brain: BrainConfig) -> InterceptOutcome {
    let mut rng = Pcg64::seed_from_u64(seed);
    let config = SimConfig { seed, ..SimConfig::default() };
    let (field, robot) = (config.field, config.robot.model);
    let r_ball = config.ball.radius;
    let start = legal_pose(&mut rng, &field, &robot);
    let (ball, v) = loop {
        let (hl, hw) = (field.half_length() - r_ball, field.half_width() - r_ball);
        let b = Vec2::new(rng.random_range(-hl..hl), rng.random_range(-hw..hw));
        let dir = rng.random_range(-core::f32::consts::PI..core::f32::consts::PI);
        if (b - start.0).length() > 0.3 {
            break (b, Vec2::new(dir.cos(), dir.sin()) * rng.random_range(0.5..2.0f32));
        }
    };
    let reach = robot.half_size_m + r_ball;
    let ok = feasible(&field, start.0, ball, v, config.ball.rolling_deceleration, reach);
    let setup = Setup {
        ball_xy: (ball.x, ball.y),
        ball_velocity: (v.x, v.y),
        robots: vec![robot_setup(TeamColor::Yellow, 0, start)],
    };
    let mut lp = SimLoop::new(config, &setup, brain);
    let _ = lp.brain.set_task(0, Task::Intercept);
    let place = place(&field, start.0);
    while lp.sim.time() < 4.0 {
        lp.step();
        let touch = lp.events.iter().find_map(|e| match e {
            Event::Field(SimEvent::Touch { team: TeamColor::Yellow, t, .. }) => Some(*t),
            _ => None,
        });
        if let Some(t) = touch {
            let plans = lp.events.iter().filter_map(|e| match *e {
                Event::Brain(Note::InterceptPlanned { id: 0, t_s, t_star_s, .. }) => Some((t_s, t_star_s)),
                _ => None,
            });
            let (before, after): (Vec<_>, Vec<_>) = plans.partition(|p| p.0 <= FILTER_SETTLE_S);
            let judged = before.last().or(after.first()).copied();
            return InterceptOutcome {
                feasible: ok,
                touched_s: judged.map(|(t_s, _)| t - t_s),
                t_hat_s: judged.map(|p| p.1),
                place,
            };
        }
    }
    InterceptOutcome { feasible: ok, touched_s: None, t_hat_s: None, place }
}

/// The outcome of one shoot trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootOutcome {
    /// When the first goal came, if it was ours, s.
    pub goal_s: Option<f64>,
    /// Whether the first goal was into our own goal.
    pub own_goal: bool,
    /// Where the ball was.
    pub place: Place,
    /// The ball's centre's distance from the nearer side (long) wall at the start, m.
    pub side_wall_m: f32,
}

/// Issue 10's class of hard shots: a ball within this distance of a side wall (centre to
/// wall), m, or in a corner.
pub const AT_SIDE_WALL_M: f32 = 0.06;

impl ShootOutcome {
    /// Whether the ball was within [`AT_SIDE_WALL_M`] of a side wall or in a corner.
    pub fn at_side_wall_or_corner(&self) -> bool {
        self.side_wall_m < AT_SIDE_WALL_M || self.place == Place::Corner
    }
}

/// A stationary ball at a random place in the attacking half (anywhere it fits, against the
/// walls and in the corners too), an open goal at +x, our robot from a random legal pose on the
/// whole field shooting at the goal's centre; until the first goal, 10 s at most.
pub fn shoot(seed: u64, brain: BrainConfig) -> ShootOutcome {
    let (config, setup, place) = shoot_setup(seed);
    let goal = Vec2::new(config.field.half_length(), 0.0);
    let side_wall_m = config.field.half_width() - setup.ball_xy.1.abs();
    let mut lp = SimLoop::new(config, &setup, brain);
    let _ = lp.brain.set_task(0, Task::Shoot { target: goal });
    // The trial ends at the first goal, either way, as a referee's restart would end the play.
    while lp.sim.time() < 10.0 {
        lp.step();
        let first = lp.events.iter().find_map(|e| match *e {
            Event::Game(GameEvent::Goal { team, t }) => Some((team, t)),
            _ => None,
        });
        match first {
            Some((TeamColor::Yellow, t)) => {
                return ShootOutcome { goal_s: Some(t), own_goal: false, place, side_wall_m };
            }
            Some((TeamColor::Blue, _)) => {
                return ShootOutcome { goal_s: None, own_goal: true, place, side_wall_m };
            }
            None => {}
        }
    }
    ShootOutcome { goal_s: None, own_goal: false, place, side_wall_m }
}

/// The situation of shoot trial `seed` (see [`shoot`]): the simulator's configuration, the
/// setup (the ball and our robot) and where the ball is.
pub fn shoot_setup(seed: u64) -> (SimConfig, Setup, Place) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let config = SimConfig { seed, ..SimConfig::default() };
    let (field, robot) = (config.field, config.robot.model);
    let r = config.ball.radius + 0.002;
    let ball = Vec2::new(
        rng.random_range(0.0..field.half_length() - r),
        rng.random_range(-1.0..1.0f32) * (field.half_width() - r),
    );
    let start = loop {
        let p = legal_pose(&mut rng, &field, &robot);
        if (p.0 - ball).length() > 0.25 {
            break p;
        }
    };
    let setup = Setup {
        ball_xy: (ball.x, ball.y),
        ball_velocity: (0.0, 0.0),
        robots: vec![robot_setup(TeamColor::Yellow, 0, start)],
    };
    let to_goal = Vec2::new(field.half_length(), 0.0) - ball;
    let place = match place(&field, ball) {
        Place::Open if to_goal.y.atan2(to_goal.x).abs() > SHARP_ANGLE_RAD => Place::SharpAngle,
        p => p,
    };
    (config, setup, place)
}

/// Who keeps goal in a [`keeper`] trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keeper {
    /// The goalkeeper of section 3.1 (the full strategy, the role pinned).
    Goalkeeper,
    /// A robot that only intercepts the ball (section 2.3), for comparison.
    Interceptor,
}

/// A shot on target at our goal (−x): from anywhere in `from_x` (field x, m; y anywhere the ball
/// fits) at a speed drawn from `speed_m_s`, at a point of the goal mouth that the rolling model
/// says it reaches; our keeper, the only robot, starts in front of the goal's centre (within 10
/// cm across). Saved: no goal within 4 s. Returns whether it was saved.
pub fn keeper(seed: u64, brain: BrainConfig, who: Keeper, from_x: (f32, f32), speed_m_s: (f32, f32)) -> bool {
    let mut rng = Pcg64::seed_from_u64(seed);
    let config = SimConfig { seed, ..SimConfig::default() };
    let (field, robot) = (config.field, config.robot.model);
    let r = config.ball.radius + 0.002;
    let hx = field.half_length();
    let reaches = |from: Vec2, v: Vec2| {
        let mut s = crate::filter::ball::BallState { position: from, velocity: v, spin: 0.0, t: 0.0 };
        for _ in 0..200 {
            s = crate::filter::ball::roll(&brain.world.ball, &field, s, s.t + 0.02);
            if s.position.x <= -hx {
                return true;
            }
            if s.velocity == Vec2::ZERO {
                return false;
            }
        }
        false
    };
    let (ball, velocity) = loop {
        let from = Vec2::new(
            rng.random_range(from_x.0..from_x.1),
            rng.random_range(-1.0..1.0f32) * (field.half_width() - r),
        );
        let aim = Vec2::new(-hx, rng.random_range(-1.0..1.0f32) * (field.half_goal() - r));
        let v = (aim - from).normalize() * rng.random_range(speed_m_s.0..speed_m_s.1);
        if reaches(from, v) {
            break (from, v);
        }
    };
    let start = (
        Vec2::new(-hx + robot.half_size_m + 0.02, rng.random_range(-0.1..0.1)),
        core::f32::consts::FRAC_PI_2,
    );
    let setup = Setup {
        ball_xy: (ball.x, ball.y),
        ball_velocity: (velocity.x, velocity.y),
        robots: vec![robot_setup(TeamColor::Yellow, 0, start)],
    };
    saved_by(config, &setup, brain, who)
}

/// A ball rolling along our goal line into the mouth: from against the end wall beside a post
/// (0.03-0.30 m outside it), at 0.3-1.5 m/s towards the goal's centre, pressed to the wall or
/// leaving it at up to 10°; our keeper, the only robot, on its line anywhere across the goal,
/// heading along it within 10°. The scrambles at our goal line, where a goalie's corner turned
/// into the ball's way deflects it in. Saved: no goal within 4 s. Returns whether it was saved.
pub fn goal_line(seed: u64, brain: BrainConfig, who: Keeper) -> bool {
    let mut rng = Pcg64::seed_from_u64(seed);
    let config = SimConfig { seed, ..SimConfig::default() };
    let (field, robot) = (config.field, config.robot.model);
    let (hx, hg, r) = (field.half_length(), field.half_goal(), config.ball.radius);
    let side: f32 = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let ball = Vec2::new(-hx + r + 0.001, side * (hg + rng.random_range(0.03..0.30)));
    let angle = rng.random_range(0.0..10f32).to_radians();
    let speed = rng.random_range(0.3..1.5f32);
    let velocity = Vec2::new(angle.sin(), -side * angle.cos()) * speed;
    let heading = core::f32::consts::FRAC_PI_2 + rng.random_range(-10.0..10f32).to_radians();
    let start = (Vec2::new(-hx + robot.half_size_m + 0.01, rng.random_range(-hg..hg)), heading);
    let setup = Setup {
        ball_xy: (ball.x, ball.y),
        ball_velocity: (velocity.x, velocity.y),
        robots: vec![robot_setup(TeamColor::Yellow, 0, start)],
    };
    saved_by(config, &setup, brain, who)
}

/// Plays `setup` with `who` keeping our goal (−x) for 4 s: whether no goal was scored.
fn saved_by(config: SimConfig, setup: &Setup, brain: BrainConfig, who: Keeper) -> bool {
    let mut brain = brain;
    brain.strategy.variant = match who {
        Keeper::Goalkeeper => crate::strategy::Variant::Full,
        Keeper::Interceptor => crate::strategy::Variant::None,
    };
    let mut lp = SimLoop::new(config, setup, brain);
    match who {
        Keeper::Goalkeeper => {
            let _ = lp.brain.set_role(0, crate::strategy::roles::Role::Goalkeeper);
        }
        Keeper::Interceptor => {
            let _ = lp.brain.set_task(0, Task::Intercept);
        }
    }
    while lp.sim.time() < 4.0 {
        lp.step();
        if lp.events.iter().any(|e| matches!(e, Event::Game(GameEvent::Goal { team: TeamColor::Blue, .. }))) {
            return false;
        }
    }
    true
}

/// The outcome of one reach trial: a stationary ball to touch from a random pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachOutcome {
    /// Time to touch the ball, s.
    pub touched_s: Option<f64>,
    /// T̂'s features at the start: distance to where the body meets the ball, the heading
    /// error (for the face the controller chose).
    pub features: Features,
}

/// Touch a stationary ball at a random place from a random legal pose at least 0.3 m away, as
/// fast as the robot can (the interception's own estimate is zeroed, so it never holds back);
/// 6 s at most. The runs the reach estimate is fitted to.
pub fn reach(seed: u64, mut brain: BrainConfig) -> ReachOutcome {
    brain.motion.reach_estimate = crate::control::time_estimate::TimeEstimate { coefficients: [0.0; 4] };
    let mut rng = Pcg64::seed_from_u64(seed);
    let config = SimConfig { seed, ..SimConfig::default() };
    let (field, robot) = (config.field, config.robot.model);
    let start = legal_pose(&mut rng, &field, &robot);
    let ball = loop {
        let (hl, hw) = (field.half_length() - 0.15, field.half_width() - 0.15);
        let b = Vec2::new(rng.random_range(-hl..hl), rng.random_range(-hw..hw));
        if (b - start.0).length() > 0.3 {
            break b;
        }
    };
    let contact = robot.half_size_m + config.ball.radius;
    let to = ball - start.0;
    let meet = ball - to / to.length() * contact;
    let goal =
        Goal { target: meet, heading: None, arrive_in_s: None, facing: Facing::Either, final_stage: false };
    let pose = Pose { position: start.0, heading: start.1, reversing: false };
    let (features, _) = motion::chosen_features(&brain.motion, pose, &goal);
    let setup = Setup {
        ball_xy: (ball.x, ball.y),
        ball_velocity: (0.0, 0.0),
        robots: vec![robot_setup(TeamColor::Yellow, 0, start)],
    };
    let mut lp = SimLoop::new(config, &setup, brain);
    let _ = lp.brain.set_task(0, Task::Intercept);
    while lp.sim.time() < 6.0 {
        lp.step();
        let touch = lp.events.iter().find_map(|e| match e {
            Event::Field(SimEvent::Touch { team: TeamColor::Yellow, t, .. }) => Some(*t),
            _ => None,
        });
        if touch.is_some() {
            return ReachOutcome { touched_s: touch, features };
        }
    }
    ReachOutcome { touched_s: None, features }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawn_poses_are_legal_and_reach_the_corners() {
        let (field, robot) = (FieldGeometry::ROBOCUP99, RobotModel::CMUNITED99);
        let mut rng = Pcg64::seed_from_u64(1);
        let mut corners = 0;
        for _ in 0..5000 {
            let (p, h) = legal_pose(&mut rng, &field, &robot);
            assert!(legal(&field, &robot, p, h, 0.0), "{p} {h}");
            corners += usize::from(place(&field, p) == Place::Corner);
        }
        assert!(corners > 5, "corners drawn: {corners}");
    }
}

/// A link to a FIRASim server (FIRASim itself, or our `sim-server`) for goto trials over its
/// protocol: its `Environment`s in, our commands out, and replacements to put the robot at
/// each trial's start.
#[derive(Debug)]
pub struct FiraLink {
    vision: crate::io::firasim::FiraVision,
    commands: crate::io::firasim::FiraCommands,
    replace: std::net::UdpSocket,
    to: std::net::SocketAddr,
    team: TeamColor,
    field: FieldGeometry,
    robots: u8,
    robot_half_size: f32,
}

/// Frames a FIRASim goto trial waits after placing the robot, for the world model to settle.
pub const FIRA_SETTLE_FRAMES: u32 = 15;

impl FiraLink {
    /// Listening on `vision`, sending to `command`, for `team` of `robots` of the model `robot`
    /// on `field`.
    ///
    /// # Errors
    /// A socket could not be bound (named).
    pub fn open(
        vision: std::net::SocketAddr,
        command: std::net::SocketAddr,
        team: TeamColor,
        field: FieldGeometry,
        (robots, robot): (u8, &RobotModel),
    ) -> Result<Self, String> {
        use crate::io::{
            firasim::{FiraCommands, FiraVision, WHEEL_RADIUS_M},
            udp::sender,
        };
        Ok(Self {
            vision: FiraVision::open(vision, field, robots).map_err(|e| e.to_string())?,
            commands: FiraCommands::open(command, team, WHEEL_RADIUS_M).map_err(|e| e.to_string())?,
            replace: sender(command).map_err(|e| format!("{command}: {e}"))?,
            to: command,
            team,
            field,
            robots,
            robot_half_size: robot.half_size_m,
        })
    }

    fn next(&mut self) -> Result<proto::msg::DetectionFrame, String> {
        use crate::io::source::DetectionSource;
        match self.vision.next_detections() {
            Ok(Some(f)) => Ok(f),
            Ok(None) => Err("FIRASim vision ended".into()),
            Err(e) => Err(e.to_string()),
        }
    }

    /// Where the robots not in the trial stand: against the side walls near our goal line, 12 cm
    /// apart, ours (but robot 0) on one, theirs on the other (as (ours, id, place)).
    fn parked(&self) -> impl Iterator<Item = (bool, u8, Vec2)> + '_ {
        let hx = self.field.half_length();
        let wall = self.field.half_width() - self.robot_half_size - 0.005;
        let along = move |id: u8| -hx + 0.1 + 0.12 * f32::from(id);
        (1..self.robots)
            .map(move |id| (true, id, Vec2::new(along(id), -wall)))
            .chain((0..self.robots).map(move |id| (false, id, Vec2::new(along(id), wall))))
    }

    /// Puts our robot 0 at `pose`, our others along one side wall, the other team's along the
    /// other (out of the way: a target within a robot's clearance cannot be reached) and the
    /// ball in a corner.
    fn place(&self, (p, heading): (Vec2, f32)) -> Result<(), String> {
        use prost::Message;

        use crate::io::firasim::wire;
        let yellow = self.team == TeamColor::Yellow;
        let robot = |yellowteam: bool, id: u8, x: f32, y: f32, h: f32| wire::RobotReplacement {
            position: Some(wire::Robot {
                robot_id: u32::from(id),
                x: f64::from(x),
                y: f64::from(y),
                orientation: f64::from(h.to_degrees()),
                ..Default::default()
            }),
            yellowteam,
            turnon: true,
        };
        let (hx, hy) = (self.field.half_length(), self.field.half_width());
        let mut robots = vec![robot(yellow, 0, p.x, p.y, heading)];
        robots.extend(self.parked().map(|(ours, id, at)| robot(ours == yellow, id, at.x, at.y, 0.0)));
        let ball =
            wire::BallReplacement { x: f64::from(hx - 0.03), y: f64::from(hy - 0.03), vx: 0.0, vy: 0.0 };
        let packet =
            wire::Packet { cmd: None, replace: Some(wire::Replacement { ball: Some(ball), robots }) };
        self.replace
            .send_to(&packet.encode_to_vec(), self.to)
            .map(|_| ())
            .map_err(|e| format!("{}: {e}", self.to))
    }
}

/// A goto trial over FIRASim's protocol, drawn as [`goto`] draws its poses (on the link's field,
/// for `brain`'s robot): our robot 0 put at the start by a replacement, then driven by `brain`
/// to the target; the time it came there to stay (within [`GOTO_WITHIN_M`] and
/// [`GOTO_WITHIN_RAD`], settled), on FIRASim's clock, with T̂'s features at the start.
///
/// # Errors
/// The link failed.
pub fn firasim_goto(
    link: &mut FiraLink,
    seed: u64,
    brain: BrainConfig,
) -> Result<(Features, Option<f64>), String> {
    use crate::runtime;
    let mut rng = Pcg64::seed_from_u64(seed);
    let robot = brain.robot;
    // The start and the target out of the parked robots' way (kept out of the brain's
    // clearance round them, as the goto trials keep their obstacles off the target).
    let keep_clear = 2.0 * robot.radius_m() + brain.motion.obstacle_clearance_m + 0.01;
    let clear = |p: Vec2| link.parked().all(|(_, _, q)| (p - q).length() > keep_clear);
    let (start, target) = loop {
        let (s, t) = (legal_pose(&mut rng, &link.field, &robot), legal_pose(&mut rng, &link.field, &robot));
        if (t.0 - s.0).length() >= 0.3 && clear(s.0) && clear(t.0) {
            break (s, t);
        }
    };
    link.place(start)?;
    let mut brain = crate::Brain::new(BrainConfig { team: link.team, field: link.field, ..brain });
    for id in 0..link.robots {
        let _ = brain.set_task(id, Task::Stop);
    }
    // The brain's tasks are in the frame where we attack +x: here the field's own, whatever
    // FIRASim's goals are (a goto has no goal).
    let yellow_attacks = if link.team == TeamColor::Yellow { 1.0 } else { -1.0 };
    let game = proto::msg::GameState::new(proto::msg::GameCommand::Running, yellow_attacks);
    // Still, while the world model learns where everything now is.
    for _ in 0..FIRA_SETTLE_FRAMES {
        let f = link.next()?;
        runtime::cycle(&mut brain, &f, None, &game, &mut link.commands).map_err(|e| e.to_string())?;
    }
    let (t, th) = target;
    let _ = brain.set_task(0, Task::Goto { target: t, heading: th });
    let goal =
        Goal { target: t, heading: Some(th), arrive_in_s: None, facing: Facing::Either, final_stage: false };
    let first = link.next()?;
    let here = first.robots().iter().find(|r| r.is(link.team) && r.id() == Some(0)).copied();
    let pose = here.map_or(Pose { position: start.0, heading: start.1, reversing: false }, |r| Pose {
        position: Vec2::new(r.x_m, r.y_m),
        heading: r.heading().unwrap_or(start.1),
        reversing: false,
    });
    let (features, _) = motion::chosen_features(&brain.config().motion, pose, &goal);
    let t0 = first.t_capture_s;
    let mut frame = first;
    let (mut outside_at, mut track) = (0.0, Vec::new());
    loop {
        runtime::cycle(&mut brain, &frame, None, &game, &mut link.commands).map_err(|e| e.to_string())?;
        let now = frame.t_capture_s - t0;
        if let Some(r) = frame.robots().iter().find(|r| r.is(link.team) && r.id() == Some(0)) {
            let p = Vec2::new(r.x_m, r.y_m);
            let h = r.heading().unwrap_or(0.0);
            if (p - t).length() > GOTO_WITHIN_M || wrap(h - th).abs() > GOTO_WITHIN_RAD {
                outside_at = now;
            }
            track.push((now, p));
        }
        // There to stay: the trial can end (FIRASim runs at real time).
        let held = |end: f64| {
            track
                .iter()
                .filter(|s| s.0 >= end - SETTLE_S)
                .all(|s| (s.1 - track[track.len() - 1].1).length() < SETTLE_M)
        };
        if now >= GOTO_LIMIT_S || (now - outside_at >= SETTLE_S && held(now)) {
            break;
        }
        frame = link.next()?;
    }
    let end = track.last().map_or(0.0, |s| s.0);
    let last = track.last().map_or(start.0, |s| s.1);
    let settled = end - outside_at >= SETTLE_S
        && track.iter().filter(|s| s.0 >= end - SETTLE_S).all(|s| (s.1 - last).length() < SETTLE_M);
    Ok((features, settled.then_some(outside_at)))
}
