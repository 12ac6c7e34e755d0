//! The ball's Kalman filter and its trajectory prediction.
//!
//! State (x, y, vx, vy) in m and m/s, field frame. The motion model is the carpet's: constant
//! velocity slowed by a constant rolling deceleration along the direction of travel (taken as a
//! known input computed from the estimate, so the filter stays linear). Measurements are
//! positions. An innovation outside the gate is an outlier and is dropped; a run of outliers
//! means the ball really went elsewhere (a kick, a collision) and the filter restarts there.
//! Without measurements it coasts and, after [`BallFilterConfig::lost_after_s`], says the ball is
//! unseen: it never invents a ball it has not seen.

use super::kalman::ConstantVelocity;
use crate::geom::{AttackFrame, BallModel, FieldGeometry, Vec2};

/// Tuning of the ball filter; every value is a named configuration value.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BallFilterConfig {
    /// Rolling deceleration of the ball on the carpet, m/s².
    pub rolling_deceleration: f32,
    /// Standard deviation of a position measurement, m.
    pub measurement_sigma_m: f32,
    /// Standard deviation of the unmodelled acceleration (bumps, spin), m/s².
    pub process_accel_sigma: f32,
    /// Squared Mahalanobis distance beyond which a measurement is an outlier (χ², 2 dof;
    /// dimensionless).
    pub gate: f32,
    /// This many outliers in a row that agree with each other (see `max_ball_speed_m_s`)
    /// restart the filter at the latest, at the speed they show (a count, at most 8).
    pub restart_after_outliers: u32,
    /// Outliers that would need the ball to move faster than this between them do not agree:
    /// no restart on them, m/s.
    pub max_ball_speed_m_s: f32,
    /// Without a measurement for this long the ball is unseen, s.
    pub lost_after_s: f64,
    /// Restitution of the walls (the goals' included): the share of the normal speed a
    /// bounce keeps (dimensionless; the simulator's walls and ball both have 0.6).
    pub wall_restitution: f32,
    /// Friction of a bounce: the along-wall speed of the ball's contact point loses this
    /// times the normal speed, at most all of it (where the ball rolls on the wall: a disc
    /// then keeps two thirds of its along-wall speed and takes the rest as spin);
    /// dimensionless, fitted to the simulator: 0.15, its ball's and walls' friction averaged.
    pub wall_friction: f32,
    /// Standard deviation of the along-wall speed after a bounce, as a share of it (the spin
    /// the ball brings is estimated only from the bounces the filter saw; dimensionless).
    pub bounce_sigma: f32,
    /// Standard deviation of the velocity after a bounce off a post, as a share of the speed,
    /// in every direction (a corner's normal depends on the contact to the millimetre, and
    /// the simulator's speculative contacts take it a step early; dimensionless).
    pub post_bounce_sigma: f32,
    /// A frame taken after the filter's path passed within this of a post (or met one) is
    /// weighed against the other ways past it (passing it, meeting it, leaving it at the angles
    /// of [`BallFilterConfig::post_turns_deg`]): the nearest to the frame is kept, m (negative:
    /// off; 0: only a post met).
    pub post_doubt_m: f32,
    /// The turns of a post's contact normal weighed, either way, degrees.
    pub post_turns_deg: [f32; 2],
    /// The ways past a post are weighed against this many frames (a count).
    pub post_doubt_frames: u32,
    /// Another way past a post becomes the estimate when its squared misses of the frames so
    /// far are smaller than the estimate's by this many measurement variances (dimensionless).
    pub post_switch_chi2: f32,
    /// A detection rejected this long or more after the path passed a post (within
    /// [`BallFilterConfig::post_doubt_m`]), and at most
    /// [`BallFilterConfig::post_restart_within_s`], restarts the filter at once, at the speed
    /// from the place it passed the post to the detection, when it is no farther than the speed
    /// coming in allows; s (sooner, the speed is too uncertain).
    pub post_restart_after_s: f64,
    /// See [`BallFilterConfig::post_restart_after_s`], s.
    pub post_restart_within_s: f64,
    /// Ball radius, m.
    pub radius_m: f32,
    /// Below this speed the ball is at rest: its velocity is zero, in the filter and in the
    /// prediction (a length that small cannot be divided by: it underflows), m/s.
    pub rest_speed_m_s: f32,
    /// A ball estimated slower than this may be still: it is predicted with
    /// [`BallFilterConfig::still_accel_sigma`] instead, so that the frames of a ball at rest
    /// average out, while a detection that model does not expect (beyond
    /// [`BallFilterConfig::still_gate`]) is taken with the rolling ball's model, as before (a
    /// kick from rest loses nothing); m/s (0: off).
    pub still_speed_m_s: f32,
    /// Standard deviation of the unmodelled acceleration of a still ball, m/s².
    pub still_accel_sigma: f32,
    /// Squared Mahalanobis distance within which a detection is what a still ball would give
    /// (χ², 2 dof; dimensionless).
    pub still_gate: f32,
}

impl Default for BallFilterConfig {
    fn default() -> Self {
        Self {
            rolling_deceleration: 0.4,
            measurement_sigma_m: 0.003,
            process_accel_sigma: 1.5,
            gate: 16.0,
            restart_after_outliers: 3,
            max_ball_speed_m_s: 8.0,
            lost_after_s: 0.5,
            wall_restitution: 0.6,
            wall_friction: 0.15,
            bounce_sigma: 0.1,
            post_bounce_sigma: 0.5,
            post_doubt_m: 0.005,
            post_turns_deg: [15.0, 30.0],
            post_doubt_frames: 3,
            post_switch_chi2: 9.0,
            post_restart_after_s: 0.008,
            post_restart_within_s: 0.06,
            radius_m: BallModel::GOLF.radius_m,
            rest_speed_m_s: 1e-3,
            still_speed_m_s: 0.05,
            still_accel_sigma: 0.05,
            still_gate: 9.0,
        }
    }
}

/// A ball state: position (m) and velocity (m/s) at a time (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallState {
    /// Position, m.
    pub position: Vec2,
    /// Velocity, m/s.
    pub velocity: Vec2,
    /// Spin about the vertical, counter-clockwise, rad/s (the walls' friction gives it; it
    /// changes the next bounce).
    pub spin: f32,
    /// Time, s.
    pub t: f64,
}

/// The ball filter.
#[derive(Debug, Clone)]
pub struct BallFilter {
    config: BallFilterConfig,
    field: FieldGeometry,
    kf: Option<ConstantVelocity>,
    /// The spin the bounces gave the estimate, rad/s.
    spin: f32,
    t: f64,
    last_seen_s: f64,
    outliers: u32,
    rejected: u64,
    numeric_resets: u64,
    /// The outliers since the last accepted detection: (time s, position m).
    pending: heapless::Vec<(f64, Vec2), MAX_PENDING>,
    /// The other ways the ball may have left a post the estimate passed by (state and spin),
    /// carried with it and weighed against each frame until
    /// [`BallFilterConfig::post_doubt_frames`] have been.
    doubts: heapless::Vec<Way, MAX_DOUBTS>,
    /// Frames weighed since the doubts were raised.
    doubt_frames: u32,
    /// The way past the post the estimate stands for (the model's, unless a doubt won).
    rule: PostRule,
    /// The estimate's squared misses of the frames since the doubts were raised, m².
    misses_m2: f32,
    /// The last time its path passed a post within the doubts' reach: when (s), the centre
    /// there (m), and its speed coming in (m/s).
    post_pass: Option<(f64, Vec2, f32)>,
}

/// Most ways past a post weighed at once (passing or meeting it, and two turns either way).
const MAX_DOUBTS: usize = 6;

/// One way past a post the filter weighs: its state and spin, the way it stands for (which it
/// keeps to in the next steps), and its squared misses of the frames so far (m²).
#[derive(Debug, Clone, Copy)]
struct Way {
    kf: ConstantVelocity,
    spin: f32,
    rule: PostRule,
    misses_m2: f32,
}

/// Most outliers in a row the filter remembers to decide on a restart.
const MAX_PENDING: usize = 8;

/// Most steps one prediction between frames is cut into (a long gap is coarser).
const MAX_SUBSTEPS: f32 = 16.0;

impl BallFilter {
    /// A filter that has seen nothing.
    /// A filter with `config` for a ball on `field` (whose walls the prediction bounces off).
    pub fn new(config: BallFilterConfig, field: FieldGeometry) -> Self {
        Self {
            config,
            field,
            kf: None,
            spin: 0.0,
            t: 0.0,
            last_seen_s: f64::NEG_INFINITY,
            outliers: 0,
            rejected: 0,
            numeric_resets: 0,
            pending: heapless::Vec::new(),
            doubts: heapless::Vec::new(),
            doubt_frames: 0,
            rule: PostRule::Model,
            misses_m2: 0.0,
            post_pass: None,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &BallFilterConfig {
        &self.config
    }

    /// Measurements dropped as outliers so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Times the state was found not finite after a step and dropped (the ball then unseen
    /// until the next detection).
    pub fn numeric_resets(&self) -> u64 {
        self.numeric_resets
    }

    /// A state that is not finite is no estimate: dropped, and counted.
    fn check_finite(&mut self) {
        if self.kf.is_some_and(|kf| !(kf.position().is_finite() && kf.velocity().is_finite())) {
            self.kf = None;
            self.numeric_resets += 1;
        }
    }

    /// Whether the ball has been seen within [`BallFilterConfig::lost_after_s`] of `now_s`.
    pub fn is_seen(&self, now_s: f64) -> bool {
        self.kf.is_some() && now_s - self.last_seen_s <= self.config.lost_after_s
    }

    /// The estimate at the filter's time (the last frame's capture time).
    pub fn estimate(&self) -> Option<BallState> {
        self.kf.map(|kf| BallState {
            position: kf.position(),
            velocity: kf.velocity(),
            spin: self.spin,
            t: self.t,
        })
    }

    /// Position standard deviation of the estimate, m (the larger axis).
    pub fn position_sigma(&self) -> f32 {
        self.kf.map_or(f32::INFINITY, |kf| kf.position_sigma())
    }

    /// Takes one frame captured at `t_s`: a measured position, or `None` when the frame has no
    /// ball (the filter then coasts). Non-finite measurements are dropped.
    pub fn update(&mut self, t_s: f64, measured: Option<Vec2>) {
        let z = measured.filter(|m| m.is_finite());
        let c = self.config;
        if self.kf.is_some() && t_s < self.t {
            // Older than the estimate (frames out of order): it can only pull the state back.
            return;
        }
        let Some(kf) = &mut self.kf else {
            if let Some(z) = z {
                self.restart(t_s, z);
            }
            return;
        };
        let dt = (t_s - self.t) as f32;
        if dt > 0.0 {
            let still = kf.velocity().length() <= c.still_speed_m_s;
            let prior = (*kf, self.spin);
            let (mut still_kf, mut still_spin) = prior;
            let near = advance(&c, &self.field, kf, &mut self.spin, dt, c.process_accel_sigma, self.rule);
            for w in &mut self.doubts {
                advance(&c, &self.field, &mut w.kf, &mut w.spin, dt, c.process_accel_sigma, w.rule);
            }
            if near.gap_m < c.post_doubt_m && self.doubts.is_empty() && !still {
                self.post_pass = Some((self.t + f64::from(near.after_s), near.at, near.speed_m_s));
                // By a post: the other ways the ball could have left it, weighed against this
                // frame and the next few.
                for rule in post_hypotheses(&c, near.gap_m) {
                    let (mut k, mut sp) = prior;
                    advance(&c, &self.field, &mut k, &mut sp, dt, c.process_accel_sigma, rule);
                    let _ = self.doubts.push(Way { kf: k, spin: sp, rule, misses_m2: 0.0 });
                }
                (self.doubt_frames, self.misses_m2) = (0, 0.0);
            }
            if let Some(z) = z
                && !self.doubts.is_empty()
            {
                // The way that has missed the frames least so far becomes the estimate, when the
                // frames tell it from the estimate's by a margin (one noisy frame does not).
                let miss2 = |k: &ConstantVelocity| (k.position() - z).length_squared();
                self.misses_m2 += miss2(kf);
                for w in &mut self.doubts {
                    w.misses_m2 += miss2(&w.kf);
                }
                let best =
                    self.doubts.iter().enumerate().min_by(|a, b| a.1.misses_m2.total_cmp(&b.1.misses_m2));
                let margin = c.post_switch_chi2 * c.measurement_sigma_m * c.measurement_sigma_m;
                if let Some((i, w)) = best
                    && w.misses_m2 + margin < self.misses_m2
                {
                    let main = Way { kf: *kf, spin: self.spin, rule: self.rule, misses_m2: self.misses_m2 };
                    let w = self.doubts[i];
                    (*kf, self.spin, self.rule, self.misses_m2) = (w.kf, w.spin, w.rule, w.misses_m2);
                    self.doubts[i] = main;
                }
                let (sigma, gate) = (c.measurement_sigma_m, c.gate);
                self.doubts.retain_mut(|w| w.kf.correct(z, sigma, gate));
                self.doubt_frames += 1;
            }
            // (Not while the ways past a post are weighed: it would undo the one that won.)
            if still && self.doubts.is_empty() {
                advance(
                    &c,
                    &self.field,
                    &mut still_kf,
                    &mut still_spin,
                    dt,
                    c.still_accel_sigma,
                    PostRule::Model,
                );
                // A still ball's model, unless the detection says the ball moves.
                if z.is_none_or(|z| still_kf.distance2(z, c.measurement_sigma_m) <= c.still_gate) {
                    (*kf, self.spin) = (still_kf, still_spin);
                }
            }
            self.t = t_s;
        }
        let Some(z) = z else {
            self.expire_doubts(t_s);
            self.check_finite();
            return;
        };
        let mut accepted = kf.correct(z, c.measurement_sigma_m, c.gate);
        if !accepted
            && let Some(w) = self.doubts.iter().min_by(|a, b| a.misses_m2.total_cmp(&b.misses_m2)).copied()
        {
            // A way past the post took the frame that the estimate rejects: it becomes the
            // estimate (it was corrected with the frame above).
            (*kf, self.spin, self.rule, self.misses_m2) = (w.kf, w.spin, w.rule, w.misses_m2);
            self.doubts.clear();
            accepted = true;
        }
        self.expire_doubts(t_s);
        if accepted {
            self.outliers = 0;
            self.pending.clear();
            self.last_seen_s = t_s;
            self.check_finite();
            return;
        }
        self.check_finite();
        self.rejected += 1;
        self.outliers += 1;
        if let Some((tc, pc, speed)) = self.post_pass
            && t_s - tc >= c.post_restart_after_s
            && t_s - tc <= c.post_restart_within_s
        {
            // Just past a post, the ball went where no way weighed took it: off the post, it
            // left the place it passed it at no more than the speed it came in at. Started
            // again from there at once, not after the outliers a restart otherwise wants.
            let dt = (t_s - tc) as f32;
            if (z - pc).length() <= speed * dt + 4.0 * c.measurement_sigma_m {
                self.restart_moving(t_s, z, ((z - pc) / dt).clamp_length_max(speed));
                return;
            }
        }
        // The outliers in a row, the latest last (a full list drops its oldest).
        if self.pending.is_full() {
            self.pending.remove(0);
        }
        let _ = self.pending.push((t_s, z));
        let n = (c.restart_after_outliers as usize).clamp(1, MAX_PENDING);
        if self.pending.len() >= n && self.consistent(n) {
            // Not noise: the ball went somewhere else (a kick, a collision), and the last
            // outliers agree on where it went. Start again there, at the speed they show.
            let (t1, z1) = self.pending[self.pending.len() - 1];
            let velocity = match self.pending.len().checked_sub(2).map(|i| self.pending[i]) {
                Some((t0, z0)) if t1 > t0 => (z1 - z0) / (t1 - t0) as f32,
                _ => Vec2::ZERO,
            };
            self.restart_moving(t1, z1, velocity);
        }
    }

    /// Whether the last `n` outliers could be one ball: no step between them faster than the
    /// ball can roll (with the measurement noise).
    fn consistent(&self, n: usize) -> bool {
        let c = &self.config;
        let last = &self.pending[self.pending.len() - n..];
        last.windows(2).all(|w| {
            let (dt, d) = ((w[1].0 - w[0].0) as f32, (w[1].1 - w[0].1).length());
            d <= c.max_ball_speed_m_s * dt + 4.0 * c.measurement_sigma_m
        })
    }

    /// Ends the weighing of the ways past a post after [`BallFilterConfig::post_doubt_frames`]
    /// frames, [`BallFilterConfig::post_restart_within_s`] after the post, or when none is
    /// left; the estimate's way is then the model's again.
    fn expire_doubts(&mut self, t_s: f64) {
        let c = &self.config;
        let old = self.post_pass.is_none_or(|(tc, _, _)| t_s - tc > c.post_restart_within_s);
        if self.doubts.is_empty() || self.doubt_frames >= c.post_doubt_frames || old {
            self.doubts.clear();
            self.rule = PostRule::Model;
        }
    }

    fn restart(&mut self, t_s: f64, z: Vec2) {
        self.restart_moving(t_s, z, Vec2::ZERO);
    }

    fn restart_moving(&mut self, t_s: f64, z: Vec2, velocity: Vec2) {
        let velocity = if velocity.is_finite() { velocity } else { Vec2::ZERO };
        self.kf = Some(ConstantVelocity::new(z, velocity, self.config.measurement_sigma_m, 2.0));
        self.spin = 0.0;
        self.t = t_s;
        self.last_seen_s = t_s;
        self.outliers = 0;
        self.pending.clear();
        self.doubts.clear();
        self.rule = PostRule::Model;
        self.post_pass = None;
    }

    /// The predicted state at `t_s` (at or after the estimate's time): rolling friction and
    /// bounces off the walls, none off robots. `None` before the first sighting.
    pub fn predict(&self, t_s: f64) -> Option<BallState> {
        let e = self.estimate()?;
        Some(roll(&self.config, &self.field, e, t_s))
    }

    /// The trajectory from `from_s` on, sampled every `step_s` for `horizon_s`: the f(t) of
    /// interception and of the goalkeeper's entry point.
    /// `None` before the first sighting, or for a step or horizon that is not a positive number.
    pub fn trajectory(&self, from_s: f64, horizon_s: f64, step_s: f64) -> Option<Trajectory> {
        let mut out = Trajectory::default();
        self.trajectory_into(&mut out, from_s, horizon_s, step_s).then_some(out)
    }

    /// [`BallFilter::trajectory`] into `out`, reusing its memory (a tick that predicts the
    /// same horizon every time allocates nothing). Returns `false`, leaving `out` empty, when
    /// there is no trajectory.
    pub fn trajectory_into(&self, out: &mut Trajectory, from_s: f64, horizon_s: f64, step_s: f64) -> bool {
        out.samples.clear();
        out.step_s = step_s;
        if !(step_s > 0.0 && horizon_s > 0.0 && (horizon_s / step_s) < 1e6) {
            return false;
        }
        let Some(mut s) = self.predict(from_s) else { return false };
        let n = (horizon_s / step_s).ceil().max(1.0) as usize;
        out.samples.reserve(n + 1);
        out.samples.push(s);
        for _ in 0..n {
            s = roll(&self.config, &self.field, s, s.t + step_s);
            out.samples.push(s);
        }
        true
    }
}

/// The other ways past a post for a ball whose modelled path came `near` m beyond touching it
/// (negative: it met it): passing it, or meeting it, with the contact normal turned by each of
/// [`BallFilterConfig::post_turns_deg`] either way.
fn post_hypotheses(c: &BallFilterConfig, near: f32) -> impl Iterator<Item = PostRule> + '_ {
    let reach = near.max(0.0) + 1e-4;
    let missed = (near < 0.0).then_some(PostRule::Missed);
    let turns = c.post_turns_deg.iter().flat_map(|d| [d.to_radians(), -d.to_radians()]);
    missed
        .into_iter()
        .chain((near >= 0.0).then_some(PostRule::Met { reach, turn: 0.0 }))
        .chain(turns.map(move |turn| PostRule::Met { reach, turn }))
}

/// How near a step's path came to a post (see [`advance`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct PostPass {
    /// The centre's distance beyond touching the post, m (negative: it met it; infinite: it
    /// was nowhere near one).
    gap_m: f32,
    /// The centre there, m.
    at: Vec2,
    /// When, s after the step's start.
    after_s: f32,
    /// The speed coming in, m/s.
    speed_m_s: f32,
}

/// Carries the filter's state `kf` (and the spin the bounces give it) `dt` s on with the
/// unmodelled acceleration `accel_sigma` (m/s²): in steps of at most a ball radius of travel,
/// so that no wall or post is passed through unseen; rolling friction as a known input (it
/// slows the speed by a·h, never past zero; a ball slower than the rest speed stops); and the
/// walls in the process model (a state carried past one bounces; a corner is two walls).
/// Posts are met as `rule` says. Returns how near the ball's centre came to a post on the way.
fn advance(
    c: &BallFilterConfig,
    field: &FieldGeometry,
    kf: &mut ConstantVelocity,
    spin: &mut f32,
    dt: f32,
    accel_sigma: f32,
    rule: PostRule,
) -> PostPass {
    let steps = (kf.velocity().length() * dt / c.radius_m).ceil().clamp(1.0, MAX_SUBSTEPS);
    let h = dt / steps;
    let mut nearest = PostPass { gap_m: f32::INFINITY, at: Vec2::ZERO, after_s: 0.0, speed_m_s: 0.0 };
    for k in 0..steps as u32 {
        let v = kf.velocity();
        let speed = v.length();
        let dv =
            if speed > c.rest_speed_m_s { -v / speed * (c.rolling_deceleration * h).min(speed) } else { -v };
        let p0 = kf.position();
        kf.predict(h, accel_sigma, dv);
        let p = kf.position();
        if p.x.abs() > field.half_length() - c.radius_m - c.post_doubt_m - speed * h {
            // The nearest approach to the nearest post along this step.
            let post = Vec2::new(field.half_length().copysign(p.x), field.half_goal().copysign(p.y));
            let (d, m) = (p - p0, post - p0);
            let s =
                if d.length_squared() > 0.0 { (m.dot(d) / d.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
            let at = p0 + d * s;
            let gap_m = (at - post).length() - c.radius_m;
            if gap_m < nearest.gap_m {
                nearest = PostPass { gap_m, at, after_s: (k as f32 + s) * h, speed_m_s: speed };
            }
        }
        for _ in 0..2 {
            let Some(b) = rebound_by(c, field, kf.position(), kf.velocity(), *spin, h, rule) else { break };
            let along = b.normal.perp_dot(kf.velocity()).abs();
            kf.reflect(b.normal, b.at, b.restitution, b.along_dv, c.bounce_sigma * along);
            if b.post {
                kf.add_velocity_variance((c.post_bounce_sigma * kf.velocity().length()).powi(2));
                nearest.gap_m = nearest.gap_m.min(-f32::EPSILON);
            }
            *spin = b.spin;
        }
    }
    nearest
}

/// A predicted ball trajectory, sampled at a fixed step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    samples: Vec<BallState>,
    step_s: f64,
}

impl Trajectory {
    /// The time of the first sample, s.
    pub fn start_s(&self) -> f64 {
        self.samples.first().map_or(0.0, |s| s.t)
    }

    /// The predicted state `dt_s` after the first sample (linear between samples; the last
    /// sample beyond the horizon).
    pub fn at(&self, dt_s: f64) -> BallState {
        let i = (dt_s.max(0.0) / self.step_s).floor() as usize;
        let (Some(a), Some(b)) = (self.samples.get(i), self.samples.get(i.saturating_add(1))) else {
            return *self.samples.last().unwrap_or(&BallState {
                position: Vec2::ZERO,
                velocity: Vec2::ZERO,
                spin: 0.0,
                t: 0.0,
            });
        };
        let w = ((dt_s - i as f64 * self.step_s) / self.step_s) as f32;
        BallState {
            position: a.position.lerp(b.position, w),
            velocity: a.velocity.lerp(b.velocity, w),
            spin: a.spin,
            t: a.t + dt_s - i as f64 * self.step_s,
        }
    }

    /// The samples.
    pub fn samples(&self) -> &[BallState] {
        &self.samples
    }

    /// Empties the trajectory (keeping its memory).
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// Turns the trajectory into the brain's frame in place.
    pub fn turn(&mut self, frame: AttackFrame) {
        for s in &mut self.samples {
            s.position = frame.point(s.position);
            s.velocity = frame.point(s.velocity);
        }
    }
}

/// A bounce: the ball's centre went past a wall, the line `normal · q = at` (the normal a unit
/// vector into the field; the centre must keep `normal · p >= at`). It comes back with its
/// normal speed turned round and times `restitution`, its speed along the wall's tangent
/// (`normal.perp()`) changed by `along_dv`, and spin `spin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rebound {
    /// The wall's normal, into the field (unit).
    pub normal: Vec2,
    /// The wall's line: `normal · q = at`, m.
    pub at: f32,
    /// Share of the normal speed kept.
    pub restitution: f32,
    /// Change of the speed along the tangent `normal.perp()` (friction), m/s.
    pub along_dv: f32,
    /// The spin after, rad/s.
    pub spin: f32,
    /// Whether the wall is a post (a corner, not a face).
    pub post: bool,
}

/// The wall the ball's centre at `p`, moving at `v` (field frame), has gone past, if any, among
/// the long walls (over the goals too), the end walls beside the goal mouths, the four posts
/// (points), and each goal's sides and back (so a ball can come back out of a goal, as it does
/// on the simulator). Of the walls `p` is past, the one its straight way back crosses last
/// (the most recent crossing) is the one it met. Only a ball moving into a wall bounces.
///
/// Friction acts on the contact point, whose speed along the wall is the ball's less its spin
/// `spin` (rad/s, counter-clockwise) times its radius; the impulse that changes the speed by
/// `j` changes the spin by `2j / r` (a disc: I = m r² / 2), so a ball that comes to roll on the
/// wall keeps two thirds of its speed along it.
pub fn rebound(
    c: &BallFilterConfig,
    field: &FieldGeometry,
    p: Vec2,
    v: Vec2,
    spin: f32,
    step_s: f32,
) -> Option<Rebound> {
    rebound_by(c, field, p, v, spin, step_s, PostRule::Model)
}

/// How a step meets a post: as [`rebound`] models it, or as one of the other ways a ball can
/// leave a corner that [`BallFilter::update`] weighs against the frame (a corner's normal
/// depends on the contact to the millimetre: a ball can pass a post the model has it meet, or
/// meet one the model has it pass, or leave it at another angle).
#[derive(Debug, Clone, Copy, PartialEq)]
enum PostRule {
    /// As modelled.
    Model,
    /// Not met: the ball goes on past it.
    Missed,
    /// Met from `reach` m further off than the ball's radius, the normal turned by `turn` rad.
    Met {
        /// Extra reach, m.
        reach: f32,
        /// Turn of the contact normal, rad.
        turn: f32,
    },
}

fn rebound_by(
    c: &BallFilterConfig,
    field: &FieldGeometry,
    p: Vec2,
    v: Vec2,
    spin: f32,
    step_s: f32,
    rule: PostRule,
) -> Option<Rebound> {
    let (reach, turn) = match rule {
        PostRule::Met { reach, turn } => (reach, turn),
        _ => (0.0, 0.0),
    };
    // The walls meet the ball's radius; a post may be met from further off (a doubt).
    let (r, rp) = (c.radius_m, c.radius_m + reach);
    let (hl, hw, hg, depth) = (field.half_length(), field.half_width(), field.half_goal(), field.goal_depth);
    // Inside the walls' lines, nothing below can be met (each wall, goal side and post needs
    // the centre past one of them): the common case, answered at once.
    if p.x.abs() <= hl - rp && p.y.abs() <= hw - rp {
        return None;
    }
    let (sx, sy) = (if p.x >= 0.0 { 1.0 } else { -1.0 }, if p.y >= 0.0 { 1.0 } else { -1.0 });
    // (time back to the crossing, inward normal, line offset, a post)
    let mut best: Option<(f32, Vec2, f32, bool)> = None;
    let mut consider = |t: f32, n: Vec2, at: f32, post: bool| {
        if t.is_finite() && t >= 0.0 && best.is_none_or(|b| t < b.0) {
            best = Some((t, n, at, post));
        }
    };
    // A straight wall the centre's coordinate `q` (moving at `vq`) has gone past, its limit
    // |q| <= lim: how long ago it crossed, along its way back.
    let back =
        |q: f32, vq: f32, lim: f32| (q.abs() > lim && q * vq > 0.0).then(|| (q.abs() - lim) / vq.abs());
    if let Some(t) = back(p.y, v.y, hw - r) {
        consider(t, Vec2::new(0.0, -sy), -(hw - r), false);
    }
    if let Some(t) = back(p.x, v.x, hl - r) {
        // The end wall beside the mouth (the centre beside it, or at a post).
        if p.y.abs() > hg - r && (p.y - v.y * t).abs() >= hg {
            consider(t, Vec2::new(-sx, 0.0), -(hl - r), false);
        }
    }
    if let Some(t) = back(p.y, v.y, hg - r) {
        // A goal's side, behind the goal line (the centre too), met from inside the goal (a
        // centre beyond the side's face is not in that goal: a ball in the field's corner,
        // moving slowly up the end wall, was thrown across the goal's side by a crossing its
        // straight way back made, 1.3 s before, behind the goal line).
        let x = (p.x - v.x * t).abs();
        if p.x.abs() > hl - r && p.y.abs() < hg && x >= hl && x <= hl + depth {
            consider(t, Vec2::new(0.0, -sy), -(hg - r), false);
        }
    }
    if let Some(t) = back(p.x, v.x, hl + depth - r) {
        // A goal's back.
        if (p.y - v.y * t).abs() < hg {
            consider(t, Vec2::new(-sx, 0.0), -(hl + depth - r), false);
        }
    }
    // The nearest post, a point: the ball's centre within its radius, having come in within
    // the last step (`step_s`: a fast ball's centre can be past its nearest approach by then),
    // and at the contact in front of the goal line and within the mouth (elsewhere a face of
    // the wall is nearer than the corner).
    let post = Vec2::new(sx * hl, sy * hg);
    let m = p - post;
    let (mv, vv) = (m.dot(v), v.length_squared());
    let disc = mv * mv + vv * (rp * rp - m.length_squared());
    // As modelled, the centre is within the post's reach now (having come in within the step);
    // a way met from further off, its path through the step came within it (a step is longer
    // than that reach is wide, and may end past it).
    let within = match rule {
        PostRule::Missed => false,
        PostRule::Model => {
            m.length_squared() < rp * rp && (mv < 0.0 || v.length() * step_s > rp - m.length())
        }
        PostRule::Met { .. } => vv > 0.0 && disc >= 0.0 && (mv + disc.sqrt()) / vv <= step_s,
    };
    if within && vv > 0.0 {
        // How long ago the centre came within reach, and where it was then.
        let t = (mv + disc.max(0.0).sqrt()) / vv;
        let contact = m - v * t;
        // (A post met from further off is a doubt about a ball that passed it, from the end
        // wall's side too.)
        if t >= 0.0 && contact.x * sx < 0.0 && (contact.y * sy < 0.0 || reach > 0.0) {
            let n = contact.normalize_or(-v.normalize_or(Vec2::X));
            let n = if turn == 0.0 { n } else { Vec2::from_angle(turn).rotate(n) };
            // A turned normal the ball does not move into is no way off the post. (The state is
            // reflected about the line a radius off the post along the normal: for a turned one
            // that fits the simulator's bounces, taken a step early by its speculative contacts,
            // better than the line through the centre at the contact: seed 700243, 10 mm
            // against 101.)
            if n.dot(v) < 0.0 {
                consider(t, n, n.dot(post) + rp, true);
            }
        }
    }
    let (_, normal, at, post) = best?;
    let contact = normal.perp().dot(v) - spin * r;
    let j = friction_impulse(c, normal.dot(v).abs(), contact) * contact.signum();
    Some(Rebound {
        normal,
        at,
        restitution: c.wall_restitution,
        along_dv: -j,
        spin: spin + 2.0 * j / r,
        post,
    })
}

/// The change of along-wall speed a bounce's friction makes, m/s: [`BallFilterConfig::
/// wall_friction`] × the normal speed `vn`, at most a third of the contact point's speed
/// `contact` (then the ball rolls on the wall), both m/s.
fn friction_impulse(c: &BallFilterConfig, vn: f32, contact: f32) -> f32 {
    (c.wall_friction * vn).min(contact.abs() / 3.0)
}

/// The share of its along-wall speed `vt` a ball without spin meeting a wall at normal speed
/// `vn` keeps (m/s both; see [`rebound`]).
pub fn along_factor(c: &BallFilterConfig, vn: f32, vt: f32) -> f32 {
    if vt > 1e-6 { 1.0 - friction_impulse(c, vn, vt) / vt } else { 1.0 }
}

impl Rebound {
    /// The state after the bounce: the way gone past the wall comes back at the restitution's
    /// share.
    pub fn apply(&self, p: Vec2, v: Vec2) -> (Vec2, Vec2) {
        let n = self.normal;
        let (depth, vn) = (self.at - n.dot(p), n.dot(v));
        let p = p + n * depth * (1.0 + self.restitution);
        let v = -n * (vn * self.restitution) + (v - n * vn) + n.perp() * self.along_dv;
        (p, v)
    }
}

/// Rolls `s` forward to `t_s`: constant deceleration and the walls' bounces ([`rebound`]). The
/// filter's prediction, and the shooting skill's of a kick.
pub fn roll(c: &BallFilterConfig, field: &FieldGeometry, s: BallState, t_s: f64) -> BallState {
    const STEP: f32 = 0.005;
    let mut remaining = (t_s - s.t).max(0.0) as f32;
    let (mut p, mut v, mut spin) = (s.position, s.velocity, s.spin);
    while remaining > 0.0 {
        let speed = v.length();
        // At rest, or not a number (which no comparison passes): stopped either way.
        if speed.is_nan() || speed <= c.rest_speed_m_s {
            v = Vec2::ZERO;
            break;
        }
        let dt = remaining.min(STEP);
        remaining -= dt;
        let new_speed = (speed - c.rolling_deceleration * dt).max(0.0);
        let avg = (speed + new_speed) / 2.0;
        p += v / speed * avg * dt;
        v = v / speed * new_speed;
        // A corner is two walls.
        for _ in 0..2 {
            let Some(b) = rebound(c, field, p, v, spin, dt) else { break };
            (p, v) = b.apply(p, v);
            spin = b.spin;
        }
    }
    BallState { position: p, velocity: v, spin, t: t_s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_without_a_ball_never_invents_one() {
        let mut f = BallFilter::new(BallFilterConfig::default(), FieldGeometry::ROBOCUP99);
        for i in 0..10 {
            f.update(f64::from(i) / 60.0, None);
        }
        assert!(f.estimate().is_none() && !f.is_seen(1.0));
        f.update(0.2, Some(Vec2::new(0.1, 0.2)));
        assert!(f.is_seen(0.2));
        // Coasts through misses, then says unseen.
        for i in 1..60 {
            f.update(0.2 + f64::from(i) / 60.0, None);
        }
        assert!(f.estimate().is_some());
        assert!(!f.is_seen(1.2), "seen half a second after the last sighting");
    }

    #[test]
    fn tracks_a_rolling_ball_and_rejects_an_outlier() {
        let c = BallFilterConfig::default();
        let mut f = BallFilter::new(c, FieldGeometry::ROBOCUP99);
        let v0 = Vec2::new(1.0, 0.5);
        let truth = |t: f64| {
            let s = BallState { position: Vec2::new(-0.5, -0.3), velocity: v0, spin: 0.0, t: 0.0 };
            roll(&c, &FieldGeometry::ROBOCUP99, s, t).position
        };
        for i in 0..60 {
            let t = f64::from(i) / 60.0;
            let z = if i == 40 { truth(t) + Vec2::new(0.3, 0.0) } else { truth(t) };
            f.update(t, Some(z));
        }
        assert_eq!(f.rejected(), 1);
        let e = f.estimate().expect("estimate");
        assert!((e.position - truth(e.t)).length() < 0.005, "{e:?}");
        let speed = v0.length() - c.rolling_deceleration * e.t as f32;
        assert!((e.velocity.length() - speed).abs() < 0.05, "{e:?} vs {speed}");
    }

    #[test]
    fn prediction_bounces_off_the_walls_posts_and_goals_as_the_simulator_does() {
        let c = BallFilterConfig::default();
        let w = FieldGeometry::ROBOCUP99;
        let s = BallState { position: Vec2::new(0.0, 0.6), velocity: Vec2::new(0.0, 1.0), spin: 0.0, t: 0.0 };
        let later = roll(&c, &w, s, 0.5);
        assert!(later.velocity.y < 0.0 && later.position.y < w.half_width(), "{later:?}");
        // Off a long wall at 45°: the normal speed at 0.6, the along-wall speed less 0.15 of
        // the normal (the simulator's 0.6 and about 0.85 of it).
        let s = BallState { position: Vec2::new(0.0, 0.6), velocity: Vec2::new(1.0, 1.0), spin: 0.0, t: 0.0 };
        let later = roll(&c, &w, s, 0.3);
        let (vn, vt) = (-later.velocity.y, later.velocity.x);
        assert!((vn / vt - 0.6 / 0.85).abs() < 0.03, "{later:?}");
        // Into the goal: off its back and out again, slower.
        let s = BallState { position: Vec2::new(1.0, 0.0), velocity: Vec2::new(2.0, 0.0), spin: 0.0, t: 0.0 };
        let inside = roll(&c, &w, s, 0.3);
        assert!(w.goal_side(inside.position.x, inside.position.y).is_some(), "{inside:?}");
        let later = roll(&c, &w, s, 2.0);
        assert!(later.position.x < w.half_length() && later.velocity.x < 0.0, "{later:?}");
        // Into the goal at an angle: its side wall keeps it in.
        let s =
            BallState { position: Vec2::new(1.30, 0.20), velocity: Vec2::new(2.0, 0.6), spin: 0.0, t: 0.0 };
        let later = roll(&c, &w, s, 0.2);
        assert!(later.position.x > w.half_length() && later.position.y.abs() < w.half_goal(), "{later:?}");
        assert!(later.velocity.y < 0.0, "{later:?}");
        // Beside the mouth, the end wall turns it back; at the post, the post does.
        let s = BallState { position: Vec2::new(1.0, 0.4), velocity: Vec2::new(2.0, 0.0), spin: 0.0, t: 0.0 };
        let later = roll(&c, &w, s, 0.4);
        assert!(later.velocity.x < 0.0 && later.position.x < w.half_length(), "{later:?}");
        let post = Vec2::new(w.half_length(), w.half_goal());
        let s = BallState {
            position: Vec2::new(1.0, post.y + 0.01),
            velocity: Vec2::new(2.0, 0.0),
            spin: 0.0,
            t: 0.0,
        };
        let later = roll(&c, &w, s, 0.4);
        assert!(
            later.velocity.x < 0.0 && later.velocity.y.abs() < 1e-3,
            "beside the post: the face: {later:?}"
        );
        let s = BallState { position: Vec2::new(1.0, post.y - 0.01), ..s };
        let later = roll(&c, &w, s, 0.4);
        assert!(later.velocity.x < 0.0 && later.velocity.y < -0.1, "off the post, into the mouth: {later:?}");
        // A ball that stops on its own: 1 m/s at 0.4 m/s² rolls 1.25 m.
        let s =
            BallState { position: Vec2::new(-0.6, 0.0), velocity: Vec2::new(1.0, 0.0), spin: 0.0, t: 0.0 };
        let later = roll(&c, &w, s, 5.0);
        assert!((later.position.x - 0.65).abs() < 0.01 && later.velocity == Vec2::ZERO, "{later:?}");
    }

    /// A seeded xorshift for the randomised runs, in [-1, 1).
    fn noise(state: &mut u64) -> f32 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 40) as f32 / (1u64 << 23) as f32 - 1.0
    }

    /// The RMS error of the estimate of a ball at rest at `at`, over frames 30–120 of noise
    /// uniform in ±3.5 mm (σ 2 mm, the simulator's camera), and the speed it estimates four
    /// frames after that ball is kicked at 2 m/s (a kick is outliers to either model, and the
    /// third that agree restart the filter at their speed).
    fn still_then_kicked(c: BallFilterConfig, at: Vec2, state: &mut u64) -> (f32, f32) {
        let mut f = BallFilter::new(c, FieldGeometry::ROBOCUP99);
        let (mut sum, mut n) = (0.0, 0);
        for i in 0..=120 {
            let z = at + Vec2::new(noise(state), noise(state)) * 0.0035;
            f.update(f64::from(i) / 60.0, Some(z));
            if i >= 30 {
                sum += (f.estimate().expect("seen").position - at).length_squared();
                n += 1;
            }
        }
        for i in 1..=4 {
            let z = at + Vec2::new(2.0 * i as f32 / 60.0, 0.0);
            f.update(f64::from(120 + i) / 60.0, Some(z));
        }
        ((sum / n as f32).sqrt(), f.estimate().expect("seen").velocity.length())
    }

    #[test]
    fn a_still_ball_is_averaged_and_a_kick_from_rest_is_followed_as_before() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let at = Vec2::new(0.3, -0.2);
        let (still_rms, still_kicked) = still_then_kicked(BallFilterConfig::default(), at, &mut state);
        let rolling = BallFilterConfig { still_speed_m_s: 0.0, ..BallFilterConfig::default() };
        let (rolling_rms, rolling_kicked) = still_then_kicked(rolling, at, &mut state);
        assert!(
            still_rms < 0.6 * rolling_rms && still_rms < 0.001,
            "at rest: {:.2} mm RMS with the still model, {:.2} mm without",
            still_rms * 1e3,
            rolling_rms * 1e3
        );
        assert!(
            (still_kicked - rolling_kicked).abs() < 0.05 && still_kicked > 1.0,
            "four frames after a kick from rest: {still_kicked:.2} m/s with the still model, {rolling_kicked:.2} without"
        );
    }

    #[test]
    fn a_ball_seen_at_rest_then_hidden_never_turns_to_nan() {
        let field = FieldGeometry::ROBOCUP99;
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut bad = 0;
        for run in 0..10_000 {
            let c = BallFilterConfig::default();
            let mut f = BallFilter::new(c, field);
            let at = Vec2::new(noise(&mut state) * 1.3, noise(&mut state) * 0.7);
            let seen = 20 + run % 60;
            for i in 0..seen + 40 {
                let t = f64::from(i) / 60.0;
                let z = (i < seen).then(|| at + Vec2::new(noise(&mut state), noise(&mut state)) * 0.003);
                f.update(t, z);
                let ok = f.predict(t).is_none_or(|b| b.position.is_finite() && b.velocity.is_finite())
                    && f.predict(t + 0.5).is_none_or(|b| b.position.is_finite() && b.velocity.is_finite())
                    && f.trajectory(t, 1.0, 0.01)
                        .is_none_or(|tr| tr.samples().iter().all(|s| s.position.is_finite()));
                if !ok || f.numeric_resets() > 0 {
                    bad += 1;
                    break;
                }
            }
        }
        assert_eq!(bad, 0, "{bad} of 10000 runs gave a non-finite ball (or had to drop one)");
    }

    #[test]
    fn the_filter_follows_a_ball_through_its_bounces() {
        let c = BallFilterConfig::default();
        let field = FieldGeometry::ROBOCUP99;
        // Off the end wall beside the goal, the long wall, a post, into a goal's side: each at
        // 3 m/s, measured at 60 Hz (the truth is the prediction's own model here).
        for (from, v) in [
            (Vec2::new(0.9, 0.45), Vec2::new(3.0, 0.4)),
            (Vec2::new(0.0, 0.3), Vec2::new(1.5, 2.6)),
            (Vec2::new(0.9, 0.27), Vec2::new(3.0, 0.0)),
            (Vec2::new(1.0, 0.0), Vec2::new(2.5, 1.6)),
        ] {
            let start = BallState { position: from, velocity: v, spin: 0.0, t: 0.0 };
            let mut f = BallFilter::new(c, field);
            for i in 0..60 {
                let t = f64::from(i) / 60.0;
                f.update(t, Some(roll(&c, &field, start, t).position));
                let e = f.estimate().expect("estimate");
                if i > 5 {
                    let err = (e.position - roll(&c, &field, start, t).position).length();
                    assert!(err < 0.01, "from {from} at {v}: {err} m off at {t} s");
                }
            }
            assert_eq!(f.rejected(), 0, "from {from} at {v}: a bounce taken for an outlier");
        }
    }

    #[test]
    fn a_tiny_velocity_rolls_to_rest_not_to_nan() {
        let c = BallFilterConfig::default();
        let field = FieldGeometry::ROBOCUP99;
        // 1e-25 m/s a component: its length underflows to zero in f32.
        let s = BallState { position: Vec2::new(0.3, 0.1), velocity: Vec2::splat(1e-25), spin: 0.0, t: 0.0 };
        assert_eq!(s.velocity.length(), 0.0, "the case: a length that underflows");
        let later = roll(&c, &field, s, 0.5);
        assert_eq!((later.position, later.velocity), (s.position, Vec2::ZERO));
    }

    /// A ball along the end wall towards the post, 1.5 mm further out than touching the
    /// post's corner (the model passes it, into the goal mouth), whose frames show it leaving
    /// the corner at `after` (m/s), at 60 Hz, meeting it `phase` of a frame after one: the
    /// worst error after the contact (m) and the frames rejected.
    fn past_a_post(c: BallFilterConfig, after: Vec2, phase: f32) -> (f32, u64) {
        let field = FieldGeometry::ROBOCUP99;
        let (hl, hg) = (field.half_length(), field.half_goal());
        let (x, v0) = (-(hl - c.radius_m) + 0.0015, Vec2::new(0.0, -1.8));
        let start = 0.55 + 1.8 * phase / 60.0;
        let hit_s = f64::from((start - hg) / 1.8);
        let at_hit = Vec2::new(x, hg);
        let truth = |t: f64| {
            if t < hit_s { Vec2::new(x, start) + v0 * t as f32 } else { at_hit + after * (t - hit_s) as f32 }
        };
        let mut f = BallFilter::new(c, field);
        let mut worst = 0.0f32;
        for i in 0..30 {
            let t = f64::from(i) / 60.0;
            f.update(t, Some(truth(t)));
            let e = f.estimate().expect("seen");
            if t > hit_s {
                worst = worst.max((e.position - truth(e.t)).length());
            }
        }
        (worst, f.rejected())
    }

    #[test]
    fn a_ball_thrown_off_a_post_the_model_has_it_pass_is_followed_at_once() {
        // The true ball meets the corner (a millimetre decides it), its normal 20° from the end
        // wall's (the model's contact normal there is 5° off it), and keeps the restitution's
        // share of the normal speed: one of the ways the filter weighs.
        // Wherever between two frames it meets the post.
        let after = Vec2::new(0.9, -1.45);
        for phase in [0.0, 0.25, 0.5, 0.75] {
            let (worst, rejected) = past_a_post(BallFilterConfig::default(), after, phase);
            assert!(worst < 0.015 && rejected == 0, "{phase}: off by {worst} m, {rejected} frames rejected");
            // Without the ways past a post weighed, the estimate runs into the goal mouth and
            // the frames that show the bounce are rejected.
            let off = BallFilterConfig { post_doubt_m: -1.0, ..BallFilterConfig::default() };
            let (worst, rejected) = past_a_post(off, after, phase);
            assert!(worst > 0.03 && rejected > 0, "{phase}: off by {worst} m, {rejected} frames rejected");
        }
    }

    #[test]
    fn a_ball_thrown_off_a_post_where_no_way_weighed_goes_restarts_at_the_first_frame_it_can() {
        // Thrown back the way it came (no turn weighed takes it there): the first detection far
        // enough after the post restarts the filter at the speed from the post to it, not the
        // third outlier in a row.
        // (The ways weighed are kept sure of their velocity, so that they reject the frames
        // too: otherwise one of them, corrected by the frames, comes to follow them.)
        let after = Vec2::new(0.4, 1.0);
        let sure = BallFilterConfig { post_bounce_sigma: 0.02, ..BallFilterConfig::default() };
        let (worst, rejected) = past_a_post(sure, after, 0.0);
        assert!(worst < 0.04 && rejected == 1, "off by {worst} m, {rejected} frames rejected");
        let late = BallFilterConfig { post_restart_within_s: 0.0, ..sure };
        let (worst, rejected) = past_a_post(late, after, 0.0);
        assert!(worst > 0.04 && rejected == 3, "off by {worst} m, {rejected} frames rejected");
    }

    #[test]
    fn a_ball_in_the_corner_is_not_thrown_across_a_goals_side() {
        // Moving slowly up the end wall in the field's corner, a hair past the end wall's line:
        // its straight way back crossed a goal's side line behind the goal line 1.3 s before,
        // which is no bounce (it was thrown 0.8 m, to the goal mouth).
        let c = BallFilterConfig::default();
        let field = FieldGeometry::ROBOCUP99;
        let s = BallState {
            position: Vec2::new(-(field.half_length() - c.radius_m) - 0.0005, 0.7172),
            velocity: Vec2::new(0.069, 0.369),
            spin: 0.0,
            t: 0.0,
        };
        let next = roll(&c, &field, s, 0.005);
        assert!((next.position - s.position).length() < 0.01, "{next:?}");
        assert!(next.velocity.y > 0.3, "{next:?}");
    }

    #[test]
    fn a_restart_needs_outliers_that_agree_and_takes_their_speed() {
        let field = FieldGeometry::ROBOCUP99;
        let v0 = Vec2::new(1.0, 0.0);
        let truth = |t: f64| Vec2::new(-0.8, 0.0) + v0 * t as f32;
        let mut f = BallFilter::new(BallFilterConfig::default(), field);
        for i in 0..30 {
            let t = f64::from(i) / 60.0;
            f.update(t, Some(truth(t)));
        }
        // Three outliers that jump about (no ball moves like that): no restart on them.
        for (k, z) in
            [Vec2::new(0.9, 0.5), Vec2::new(-0.5, -0.6), Vec2::new(0.7, -0.3)].into_iter().enumerate()
        {
            f.update(f64::from(30 + k as u32) / 60.0, Some(z));
        }
        let e = f.estimate().expect("estimate");
        assert!((e.position - truth(e.t)).length() < 0.02, "followed a jumping outlier: {e:?}");
        // A kick: from here the ball leaves at 3 m/s the other way. After three detections
        // that agree, the filter restarts on them, at their speed.
        let kicked_at = 34.0 / 60.0;
        let from = truth(kicked_at);
        let kick = Vec2::new(-2.0, 2.2);
        for i in 34..40 {
            let t = f64::from(i) / 60.0;
            f.update(t, Some(from + kick * (t - kicked_at) as f32));
        }
        let e = f.estimate().expect("estimate");
        let want = from + kick * (e.t - kicked_at) as f32;
        assert!((e.position - want).length() < 0.02, "{e:?} vs {want}");
        assert!((e.velocity - kick).length() < 0.3, "restarted at the kick's speed: {e:?}");
    }
}
