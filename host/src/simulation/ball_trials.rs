//! The ball filter's trials over the whole field (issue 11), on the simulator's camera (its
//! noise, misses and latency) with no robots on the field, so that every change of the ball's
//! motion is a wall's.
//!
//! The generator ([`draw`]): the ball anywhere its centre can be on the playing area (walls and
//! corners included), at a speed uniform in 0.5–4 m/s, in a direction uniform over the circle,
//! for [`RUN_S`]; seed `k` always draws the same run. [`draw_burst`] draws runs towards a wall
//! (long or end, beside the goal or into it) and hides the ball from the camera for
//! [`BURST_FRAMES`] frames about the bounce.
//!
//! Per camera frame, at the sim time the frame reaches the brain: the world model's ball "now"
//! against the true ball then, and its trajectory 0.5 s ahead against the truth 0.5 s later,
//! each labelled with the wall contacts about it (found from the true ball: a change of
//! velocity no rolling friction makes).

use proto::msg::{DetectionFrame, TeamColor};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use sim::{Setup, Sim, SimConfig};

use crate::{
    geom::{FieldGeometry, RobotModel, Vec2},
    world::{WorldConfig, WorldModel},
};

/// How long each run rolls before its last prediction is made, s.
pub const RUN_S: f64 = 3.0;
/// The prediction horizon measured, s.
pub const AHEAD_S: f64 = 0.5;
/// Whether the ball is in a goal within the horizon is judged only where the truth decides
/// it by this much: the true ball is in one at some time at least this long inside the window
/// (after the prediction is made, before the horizon ends), or in none until at least this
/// long outside it, s (a ball crossing a goal line at either edge of the window is a matter of
/// milliseconds, and of millimetres, which a prediction cannot be held to: a ball leaving a
/// goal after its back threw it out is on its line at the window's start).
pub const GOAL_MARGIN_S: f64 = 0.05;
/// Nor is it judged where the true ball's path grazes a goal post: passes it with its edge
/// within this distance of the post's corner, or meets the corner by less. About the 90th
/// percentile of the 0.5 s prediction's error on free rolls (18.6 mm): which side of a post
/// such a ball goes is a matter of millimetres of the camera's noise, m.
pub const POST_MARGIN_M: f32 = 0.02;
/// Nor where the true ball is only this near a goal's line, in or out, in the window: it is in
/// a goal for the question only this far past the line, and out of them only this far
/// outside. A ball resting or rolling along the line, 0.1–2 mm inside it, is on the wrong side
/// by the camera's noise (2 mm), however well its still frames are averaged, m.
pub const LINE_MARGIN_M: f32 = 0.003;
/// Frames without the ball in a burst run.
pub const BURST_FRAMES: u32 = 10;
/// The filter acquires the ball over its first frames (the first has no speed yet): the
/// figures count frames from this long after the ball was first in a frame, s.
pub const ACQUIRE_S: f64 = 0.1;
/// A change of the true ball's velocity in one physics step above this is a contact, m/s
/// (rolling friction takes 0.4 m/s² × 1/240 s ≈ 1.7 mm/s a step).
const CONTACT_DV_M_S: f32 = 0.02;

/// One run: where the ball starts, how fast, and which frames hide it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallRun {
    /// The simulator's seed (camera noise and misses).
    pub seed: u64,
    /// Start, m (field frame).
    pub start: Vec2,
    /// Start velocity, m/s.
    pub velocity: Vec2,
    /// Frames captured in `[from, to)` s carry no ball.
    pub hidden: Option<(f64, f64)>,
}

/// The run of seed `seed`: anywhere, any direction, 0.5–4 m/s.
pub fn draw(field: &FieldGeometry, seed: u64) -> BallRun {
    let mut rng = Pcg64::seed_from_u64(seed ^ 0xba11_f117);
    let r = crate::geom::BallModel::GOLF.radius_m;
    let (xmax, ymax) = (field.half_length() - r, field.half_width() - r);
    let start = Vec2::new(rng.random_range(-xmax..xmax), rng.random_range(-ymax..ymax));
    let speed = rng.random_range(0.5..4.0f32);
    let dir = rng.random_range(-core::f32::consts::PI..core::f32::consts::PI);
    BallRun { seed, start, velocity: Vec2::new(dir.cos(), dir.sin()) * speed, hidden: None }
}

/// A run of seed `seed` at a wall, with the ball hidden for [`BURST_FRAMES`] frames about its
/// first contact: half the runs at an end wall (beside the goal or into its mouth), half at a
/// long wall, from 0.3–0.8 m away at 1–4 m/s, 20–90° to the wall.
pub fn draw_burst(config: &SimConfig, seed: u64) -> BallRun {
    let field = &config.field;
    let mut rng = Pcg64::seed_from_u64(seed ^ 0x000b_0b57);
    let r = crate::geom::BallModel::GOLF.radius_m;
    let d = rng.random_range(0.3..0.8f32);
    let speed = rng.random_range(1.0..4.0f32);
    let angle = rng.random_range(20f32..90.0).to_radians();
    let along = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let (start, velocity) = if seed.is_multiple_of(2) {
        // At an end wall: aimed at a point on it, in the mouth or beside it.
        let y = rng.random_range(-field.half_width() + 0.1..field.half_width() - 0.1);
        let aim = Vec2::new(side * (field.half_length() - r), y);
        let dir = Vec2::new(side * angle.sin(), along * angle.cos());
        (aim - dir * d, dir * speed)
    } else {
        let x = rng.random_range(-field.half_length() + 0.2..field.half_length() - 0.2);
        let aim = Vec2::new(x, side * (field.half_width() - r));
        let dir = Vec2::new(along * angle.cos(), side * angle.sin());
        (aim - dir * d, dir * speed)
    };
    let (xmax, ymax) = (field.half_length() - r, field.half_width() - r);
    let start = Vec2::new(start.x.clamp(-xmax, xmax), start.y.clamp(-ymax, ymax));
    let mut run = BallRun { seed, start, velocity, hidden: None };
    // The simulator is deterministic: a dry run finds the first contact's time.
    let contact = first_contact(config, &run).unwrap_or(0.5);
    let frame_s = 1.0 / config.camera.frame_rate_hz;
    let half = f64::from(BURST_FRAMES) / 2.0 * frame_s;
    run.hidden = Some((contact - half, contact + half));
    run
}

fn setup(run: &BallRun) -> Setup {
    Setup {
        ball_xy: (run.start.x, run.start.y),
        ball_velocity: (run.velocity.x, run.velocity.y),
        robots: vec![],
    }
}

fn first_contact(config: &SimConfig, run: &BallRun) -> Option<f64> {
    let mut sim = Sim::new(SimConfig { seed: run.seed, ..*config }, &setup(run));
    let mut v = run.velocity;
    while sim.time() < RUN_S {
        sim.step();
        let b = sim.ball();
        let now = Vec2::new(b.vx, b.vy);
        if (now - v).length() > CONTACT_DV_M_S {
            return Some(sim.time());
        }
        v = now;
    }
    None
}

/// The error at the first frame that carries the ball after a run's hidden window (`None`
/// when the run hid nothing or the brain did not see the ball then).
pub fn first_back_error_m(run: &[FrameSample]) -> Option<f32> {
    let hidden = run.iter().position(|s| s.hidden)?;
    run[hidden..].iter().find(|s| !s.hidden && s.ball_in_frame).and_then(|s| s.now_error_m)
}

/// One camera frame's errors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSample {
    /// Sim time the frame reached the brain, s.
    pub t: f64,
    /// Whether the frame carried the ball.
    pub ball_in_frame: bool,
    /// Whether the run's hidden window took the ball out of it.
    pub hidden: bool,
    /// Whether the ball was first in a frame at least [`ACQUIRE_S`] before.
    pub acquired: bool,
    /// The brain's ball now against the truth, m (`None` when it does not see the ball).
    pub now_error_m: Option<f32>,
    /// Whether the estimate (when there is one) is finite.
    pub finite: bool,
    /// Time since the last wall contact, s (infinite before the first).
    pub since_contact_s: f64,
    /// Time since the last contact with an end wall or a goal's back, s.
    pub since_end_contact_s: f64,
    /// The prediction [`AHEAD_S`] ahead, judged when its time came.
    pub ahead: Option<Ahead>,
}

/// A prediction [`AHEAD_S`] ahead against what the ball did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ahead {
    /// Its error at the horizon, m.
    pub error_m: f32,
    /// Whether the ball touched a wall within the window.
    pub wall_in_window: bool,
    /// When the true ball first entered a goal after the prediction was made, s after it
    /// (looked for up to [`AHEAD_S`] + [`GOAL_MARGIN_S`]).
    pub truth_entry_s: Option<f64>,
    /// When the predicted trajectory first enters a goal, s after it was made (within
    /// [`AHEAD_S`]).
    pub predicted_entry_s: Option<f64>,
    /// Whether the true ball was in a goal, [`LINE_MARGIN_M`] past its line, at some time
    /// [`GOAL_MARGIN_S`] or more inside the window (after it was made, before its horizon).
    pub truth_in_inner: bool,
    /// Whether the true ball was in a goal or within [`LINE_MARGIN_M`] of one at some time
    /// within [`GOAL_MARGIN_S`] of the window or in it.
    pub truth_in_outer: bool,
    /// How close the true ball's path in the window came to grazing a goal post: the least
    /// |distance from the ball's centre to a post's corner − the ball's radius|, m.
    pub post_graze_m: f32,
}

/// Plays `run` with the world model configured as `world`; one sample per camera frame.
pub fn play(config: &SimConfig, world: WorldConfig, run: &BallRun) -> Vec<FrameSample> {
    let field = config.field;
    let mut sim = Sim::new(SimConfig { seed: run.seed, ..*config }, &setup(run));
    let mut model = WorldModel::new(world, RobotModel::default(), field);
    let mut samples: Vec<FrameSample> = Vec::new();
    // (sample index, due time, predicted position, predicted entry into a goal, made at)
    let mut pending: Vec<(usize, f64, Vec2, Option<f64>, f64)> = Vec::new();
    // The true ball at each step: (t, position), for the error at a window's end.
    let mut truth: Vec<(f64, Vec2)> = Vec::new();
    let mut contacts: Vec<(f64, bool)> = Vec::new();
    let mut in_goal: Vec<f64> = Vec::new();
    // Times the ball was in a goal by more than the line's margin, and within it of one.
    let (mut in_deep, mut in_near): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut v_prev = run.velocity;
    let mut first_seen: Option<f64> = None;
    while sim.time() < RUN_S + AHEAD_S + GOAL_MARGIN_S {
        let frame = sim.step();
        let t = sim.time();
        let b = sim.ball();
        let (p, v) = (Vec2::new(b.x, b.y), Vec2::new(b.vx, b.vy));
        if (v - v_prev).length() > CONTACT_DV_M_S {
            // The x component turned: an end wall or a goal's back; else a long wall or a goal's side.
            let end = v.x * v_prev.x < 0.0 || (v.x.abs() < 0.5 * v_prev.x.abs() && v.y * v_prev.y > 0.0);
            contacts.push((t, end));
        }
        v_prev = v;
        for (list, margin) in
            [(&mut in_goal, 0.0), (&mut in_deep, LINE_MARGIN_M), (&mut in_near, -LINE_MARGIN_M)]
        {
            if in_goal_by(&field, p, margin) {
                list.push(t);
            }
        }
        truth.push((t, p));
        pending.retain(|&(i, due, predicted, predicted_entry_s, made)| {
            if due + GOAL_MARGIN_S > t + 1e-9 {
                return true;
            }
            let at_due = truth.iter().find(|(tt, _)| *tt >= due - 1e-9).map_or(p, |(_, q)| *q);
            samples[i].ahead = Some(Ahead {
                error_m: (predicted - at_due).length(),
                wall_in_window: contacts.iter().any(|&(c, _)| c > made && c <= due),
                truth_entry_s: in_goal.iter().find(|&&g| g >= made - 1e-9).map(|g| (g - made).max(0.0)),
                predicted_entry_s,
                truth_in_inner: in_deep
                    .iter()
                    .any(|&g| g >= made + GOAL_MARGIN_S && g <= due - GOAL_MARGIN_S),
                truth_in_outer: in_near
                    .iter()
                    .any(|&g| g >= made - GOAL_MARGIN_S && g <= due + GOAL_MARGIN_S),
                post_graze_m: truth
                    .iter()
                    .filter(|(tt, _)| *tt >= made - 1e-9 && *tt <= due + 1e-9)
                    .map(|(_, q)| post_graze_m(&field, *q))
                    .fold(f32::INFINITY, f32::min),
            });
            false
        });
        let Some(mut frame) = frame else { continue };
        if t >= RUN_S {
            continue;
        }
        let hidden = run.hidden.is_some_and(|(a, b)| (a..b).contains(&frame.t_capture_s));
        if hidden {
            frame.ball_seen = 0;
        }
        let ball_in_frame = frame.ball().is_some();
        if ball_in_frame && first_seen.is_none() {
            first_seen = Some(t);
        }
        update(&mut model, &frame, t);
        let est = model.ball;
        let last = |end_only: bool| {
            contacts.iter().rev().find(|c| !end_only || c.1).map_or(f64::INFINITY, |c| t - c.0)
        };
        let i = samples.len();
        samples.push(FrameSample {
            t,
            ball_in_frame,
            hidden,
            acquired: first_seen.is_some_and(|f| t - f >= ACQUIRE_S),
            now_error_m: est.map(|e| (e - p).length()),
            finite: est.is_none_or(|e| e.is_finite()) && model.ball_velocity.is_finite(),
            since_contact_s: last(false),
            since_end_contact_s: last(true),
            ahead: None,
        });
        if est.is_none() {
            continue;
        }
        let filter = model.ball_filter().expect("a model that sees the ball has a filter");
        if let Some(tr) = filter.trajectory(t, AHEAD_S, 0.01) {
            let entry = tr
                .samples()
                .iter()
                .find(|s| field.goal_side(s.position.x, s.position.y).is_some())
                .map(|s| s.t - t);
            pending.push((i, t + AHEAD_S, tr.at(AHEAD_S).position, entry, t));
        }
    }
    samples
}

/// Whether a ball centred at `p` is in a goal by `margin` (m): at least that far past the goal
/// line and inside the goal's sides; a negative margin, within that distance of a goal.
fn in_goal_by(field: &FieldGeometry, p: Vec2, margin: f32) -> bool {
    field.goal_side(p.x.abs() - margin, (p.y.abs() + margin).max(0.0)).is_some()
}

/// |distance from a ball centred at `p` to the nearest goal post's corner − the ball's radius|, m.
fn post_graze_m(field: &FieldGeometry, p: Vec2) -> f32 {
    let post = Vec2::new(field.half_length().copysign(p.x), field.half_goal().copysign(p.y));
    ((p - post).length() - crate::geom::BallModel::GOLF.radius_m).abs()
}

/// The world model's update as the brain makes it (we are yellow and attack +x, so the
/// brain's frame is the field's).
fn update(model: &mut WorldModel, frame: &DetectionFrame, received_s: f64) {
    model.update(frame, TeamColor::Yellow, 1.0, Some(received_s));
}

impl Ahead {
    /// Whether the truth decides the goal question, and if so whether the ball was in a goal
    /// within the window: `Some(true)` in one at some time [`GOAL_MARGIN_S`] or more inside the
    /// window, `Some(false)` in none within [`GOAL_MARGIN_S`] of it either; `None` when only
    /// the window's edges were in (the ball crossing a goal line then, by millimetres), when
    /// the ball was no farther than [`LINE_MARGIN_M`] past a line, or when the path grazed a
    /// post within [`POST_MARGIN_M`].
    pub fn truth_goal(&self) -> Option<bool> {
        if self.post_graze_m < POST_MARGIN_M {
            None
        } else if self.truth_in_inner {
            Some(true)
        } else if self.truth_in_outer {
            None
        } else {
            Some(false)
        }
    }

    /// [`Ahead::truth_goal`] with only the horizon's margin: `Some(true)` when the true ball
    /// was in a goal at some time from the window's start to [`GOAL_MARGIN_S`] before its
    /// horizon, `None` when it first was within that margin of the horizon (the rule of the
    /// figures before the start's margin and the posts' were added).
    pub fn truth_goal_horizon_only(&self) -> Option<bool> {
        match self.truth_entry_s {
            Some(e) if e <= AHEAD_S - GOAL_MARGIN_S => Some(true),
            Some(e) if e <= AHEAD_S + GOAL_MARGIN_S => None,
            _ => Some(false),
        }
    }

    /// Whether the prediction said "into a goal within the horizon" where the truth decided
    /// otherwise.
    pub fn goal_wrong(&self) -> bool {
        self.truth_goal().is_some_and(|g| g != self.predicted_entry_s.is_some())
    }
}

/// One chase over the whole field: our robot, anywhere, at any heading, drives at a ball
/// anywhere rolling at 0.5–4 m/s (the brain's chase task, no strategy) for [`RUN_S`], and goes
/// on pushing it after it reaches it (into walls and corners too).
#[derive(Debug, Clone, PartialEq)]
pub struct ChaseRun {
    /// The seed.
    pub seed: u64,
    /// Per frame after the first 0.3 s: the belief's heading error against the true heading
    /// at the belief's time, degrees.
    pub heading_errors_deg: Vec<f32>,
    /// Frames with a non-finite belief (the ball's position or velocity, our robot's pose).
    pub nonfinite_frames: u32,
    /// Commands the packer refused (a non-finite wheel speed).
    pub rejected_commands: u64,
}

/// The chase of seed `seed` with `brain` (its strategy set aside).
pub fn chase(config: &SimConfig, brain: crate::BrainConfig, seed: u64) -> ChaseRun {
    use crate::simulation::SimLoop;
    let field = config.field;
    let mut rng = Pcg64::seed_from_u64(seed ^ 0xc4a5_e000);
    let ball = draw(&field, seed);
    let margin = 0.1;
    let robot = sim::RobotSetup {
        team: TeamColor::Yellow,
        id: 0,
        x: rng.random_range(-field.half_length() + margin..field.half_length() - margin),
        y: rng.random_range(-field.half_width() + margin..field.half_width() - margin),
        heading: rng.random_range(-core::f32::consts::PI..core::f32::consts::PI),
    };
    let setup = Setup {
        ball_xy: (ball.start.x, ball.start.y),
        ball_velocity: (ball.velocity.x, ball.velocity.y),
        robots: vec![robot],
    };
    let mut brain = brain;
    brain.team = TeamColor::Yellow;
    brain.strategy.variant = crate::strategy::Variant::None;
    let mut lp = SimLoop::new(SimConfig { seed, ..*config }, &setup, brain);
    let mut truth: Vec<(f64, f32)> = Vec::new();
    let mut out =
        ChaseRun { seed, heading_errors_deg: Vec::new(), nonfinite_frames: 0, rejected_commands: 0 };
    while lp.sim.time() < RUN_S {
        let frames = lp.frames;
        lp.step();
        if let Some(r) = lp.sim.robot(TeamColor::Yellow, 0) {
            truth.push((lp.sim.time(), r.heading));
        }
        if lp.frames == frames {
            continue;
        }
        let w = lp.brain.world();
        let ball_ok = w.ball.is_none_or(|b| b.is_finite()) && w.ball_velocity.is_finite();
        let robot_ok = w.robot(0).is_none_or(|r| r.position.is_finite() && r.heading.is_finite());
        if !(ball_ok && robot_ok) {
            out.nonfinite_frames += 1;
        }
        if lp.sim.time() < 0.3 {
            continue;
        }
        let Some(r) = w.robot(0) else { continue };
        // The true heading interpolated to the belief's time.
        let Some(i) = truth.iter().position(|s| s.0 >= w.now_s) else { continue };
        let (a, b) = (truth[i.saturating_sub(1)], truth[i]);
        let k = if b.0 > a.0 { ((w.now_s - a.0) / (b.0 - a.0)) as f32 } else { 0.0 };
        let at = a.1 + crate::geom::wrap(b.1 - a.1) * k;
        out.heading_errors_deg.push(crate::geom::wrap(r.heading - at).abs().to_degrees());
    }
    out.rejected_commands = lp.rejected_commands;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ahead(inner: bool, outer: bool, graze_m: f32, predicted: bool) -> Ahead {
        Ahead {
            error_m: 0.0,
            wall_in_window: false,
            truth_entry_s: outer.then_some(0.0),
            predicted_entry_s: predicted.then_some(0.1),
            truth_in_inner: inner,
            truth_in_outer: outer,
            post_graze_m: graze_m,
        }
    }

    #[test]
    fn the_goal_question_is_judged_only_where_the_truth_decides_it() {
        // In a goal well inside the window, clear of the posts: decided, and a "no" is wrong.
        assert_eq!(ahead(true, true, 0.1, false).truth_goal(), Some(true));
        assert!(ahead(true, true, 0.1, false).goal_wrong());
        assert!(!ahead(true, true, 0.1, true).goal_wrong());
        // In one only at the window's edges (leaving it at the start): not decided.
        assert_eq!(ahead(false, true, 0.1, true).truth_goal(), None);
        assert!(!ahead(false, true, 0.1, true).goal_wrong());
        // In none: decided, and a "yes" is wrong.
        assert_eq!(ahead(false, false, 0.1, false).truth_goal(), Some(false));
        assert!(ahead(false, false, 0.1, true).goal_wrong());
        // A path that grazes a post is not decided either way.
        assert_eq!(ahead(true, true, POST_MARGIN_M * 0.5, false).truth_goal(), None);
        assert_eq!(ahead(false, false, POST_MARGIN_M * 0.5, true).truth_goal(), None);
    }

    #[test]
    fn a_ball_is_in_a_goal_by_a_margin_only_that_far_past_its_line() {
        let field = FieldGeometry::default();
        let (hl, m) = (field.half_length(), LINE_MARGIN_M);
        // 2 mm past our line, and 2 mm short of theirs.
        let (past, short) = (Vec2::new(-hl - 0.002, 0.1), Vec2::new(hl - 0.002, -0.1));
        assert!(
            in_goal_by(&field, past, 0.0) && !in_goal_by(&field, past, m) && in_goal_by(&field, past, -m)
        );
        assert!(
            !in_goal_by(&field, short, 0.0) && !in_goal_by(&field, short, m) && in_goal_by(&field, short, -m)
        );
        // Deep in, but 2 mm inside a side of the goal: in, not in by the margin.
        let by_side = Vec2::new(hl + 0.05, field.half_goal() - 0.002);
        assert!(in_goal_by(&field, by_side, 0.0) && !in_goal_by(&field, by_side, m));
    }

    #[test]
    fn a_post_graze_is_the_ball_edge_distance_to_the_nearest_post_corner() {
        let field = FieldGeometry::default();
        let r = crate::geom::BallModel::GOLF.radius_m;
        let corner = Vec2::new(-field.half_length(), field.half_goal());
        // Touching the corner from the field side, and 5 cm clear of it.
        assert!(post_graze_m(&field, corner + Vec2::new(r, 0.0)) < 1e-6);
        assert!((post_graze_m(&field, corner + Vec2::new(0.0, -(r + 0.05))) - 0.05).abs() < 1e-5);
    }
}
