//! The world model: what the brain believes about the field at the present tick.
//!
//! Detections go through the filters ([`crate::filter`]) in the field frame; the beliefs are
//! then given at the present time (the frame's capture time plus the vision latency), our
//! robots carried forward by the commands already sent, all in the brain's frame, in which we
//! attack +x.

use proto::msg::{DetectionFrame, TeamColor};

use crate::{
    filter::{
        ball::{BallFilter, BallFilterConfig, BallState},
        latency::{CommandHistory, DriveState, LatencyConfig, wheels_from_motion},
        robots::{RobotTracker, TrackerConfig},
    },
    geom::{AttackFrame, FieldGeometry, RobotModel, Vec2},
};

/// The filters' configuration.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldConfig {
    /// The ball filter.
    pub ball: BallFilterConfig,
    /// The robot trackers.
    pub tracker: TrackerConfig,
    /// Latencies and the forward prediction of our robots.
    pub latency: LatencyConfig,
}

/// One robot as the brain believes it is now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotBelief {
    /// Robot id.
    pub id: u8,
    /// Position, m.
    pub position: Vec2,
    /// Heading, rad in (-π, π].
    pub heading: f32,
    /// Velocity, m/s.
    pub velocity: Vec2,
    /// Turn rate, rad/s.
    pub turn_rate: f32,
    /// Time of the detection this belief rests on, s.
    pub seen_at_s: f64,
    /// When the robot was last seen placed (the tracker restarted its track far from where it
    /// was: [`crate::filter::robots::RobotTrack::placed_s`]), s.
    pub placed_s: Option<f64>,
}

/// What the brain believes about the field.
#[derive(Debug, Clone, Default)]
pub struct WorldModel {
    config: WorldConfig,
    robot: RobotModel,
    field: FieldGeometry,
    ball_filter: Option<BallFilter>,
    tracker: RobotTracker,
    history: CommandHistory,
    frame: AttackFrame,
    /// The ball's position now, m, when it is seen (or was, within the filter's coasting time).
    pub ball: Option<Vec2>,
    /// The ball's velocity now, m/s (zero when unseen).
    pub ball_velocity: Vec2,
    /// Our robots, by id.
    pub ours: Vec<RobotBelief>,
    /// Opponents (position only, now).
    pub theirs: Vec<Vec2>,
    /// The present time: when the latest frame reached the brain (its capture time plus the
    /// vision latency, when the loop cannot say), s.
    pub now_s: f64,
    /// The latest frame's latency, capture to `now_s`, s.
    pub latency_s: f64,
}

/// An arrival time later than this after the frame's capture is not believed (a clock
/// stepped, a stale frame): the configured latency is taken instead, s.
pub const MAX_VISION_LATENCY_S: f64 = 0.5;

impl WorldModel {
    /// An empty model with `config`, for our robots built as `robot` on `field`.
    pub fn new(config: WorldConfig, robot: RobotModel, field: FieldGeometry) -> Self {
        Self {
            config,
            robot,
            field,
            ball_filter: Some(BallFilter::new(config.ball, field)),
            tracker: RobotTracker::new(config.tracker),
            ..Self::default()
        }
    }

    /// The frame the beliefs are in (the latest update's; its calls turn them back to the
    /// field's).
    pub fn frame(&self) -> AttackFrame {
        self.frame
    }

    /// The filters' configuration.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// Takes a camera frame for team `us`, attacking the field's +x goal when `attack_sign`
    /// is +1 and its -x goal when -1, that reached the brain at `received_s` (s, the frames'
    /// clock): the beliefs are given for then. Without an arrival time (`None`), or with one
    /// before the capture or more than [`MAX_VISION_LATENCY_S`] after it, the frame is taken
    /// to have arrived [`LatencyConfig::vision_latency_s`] after its capture.
    pub fn update(
        &mut self,
        frame: &DetectionFrame,
        us: TeamColor,
        attack_sign: f32,
        received_s: Option<f64>,
    ) {
        let flip = AttackFrame::new(attack_sign);
        self.frame = flip;
        let t = frame.t_capture_s;
        let now = match received_s {
            Some(r) if (t..=t + MAX_VISION_LATENCY_S).contains(&r) => r,
            _ => t + self.config.latency.vision_latency_s,
        };
        self.now_s = now;
        self.latency_s = now - t;
        let filter = self.ball_filter.get_or_insert_with(|| BallFilter::new(self.config.ball, self.field));
        filter.update(t, frame.ball().map(|b| Vec2::new(b.x_m, b.y_m)));
        self.tracker.update(frame);
        match filter.predict(now).filter(|_| filter.is_seen(now)) {
            Some(b) => {
                self.ball = Some(flip.point(b.position));
                self.ball_velocity = flip.point(b.velocity);
            }
            None => {
                self.ball = None;
                self.ball_velocity = Vec2::ZERO;
            }
        }
        let (lat, robot) = (self.config.latency, self.robot);
        self.ours.clear();
        self.theirs.clear();
        for tr in self.tracker.tracks() {
            if tr.team != us {
                let p = tr.position() + tr.velocity() * (now - t) as f32;
                self.theirs.push(flip.point(p));
                continue;
            }
            let (Some(id), Some((heading, rate))) = (tr.id, tr.heading()) else { continue };
            let wheels = wheels_from_motion(tr.velocity(), heading, rate, robot.half_track_m);
            let seen = DriveState { position: tr.position(), heading, wheels };
            let d = self.history.forward(&lat, &robot, id, seen, t, now);
            self.ours.push(RobotBelief {
                id,
                position: flip.point(d.position),
                heading: flip.heading(d.heading),
                velocity: flip.point(d.velocity()),
                turn_rate: d.turn_rate(robot.half_track_m),
                seen_at_s: tr.last_seen_s,
                placed_s: tr.placed_s,
            });
        }
        // Ids are distinct, so the unstable sort gives the same order (and needs no buffer).
        self.ours.sort_unstable_by_key(|r| r.id);
    }

    /// Records the wheel commands sent now (the brain calls this once per tick).
    pub fn record_commands(&mut self, commands: impl IntoIterator<Item = (u8, f32, f32)>) {
        for (id, l, r) in commands {
            self.history.record(self.now_s, id, l, r);
        }
    }

    /// Our robot `id`, if tracked.
    pub fn robot(&self, id: u8) -> Option<&RobotBelief> {
        self.ours.iter().find(|r| r.id == id)
    }

    /// The ball's predicted state at `t_s`, in the brain's frame (`None` when unseen).
    pub fn ball_at(&self, t_s: f64) -> Option<BallState> {
        let f = self.ball_filter.as_ref()?;
        if !f.is_seen(self.now_s) {
            return None;
        }
        f.predict(t_s).map(|b| BallState {
            position: self.frame.point(b.position),
            velocity: self.frame.point(b.velocity),
            // A half turn keeps the sense of rotation.
            spin: b.spin,
            t: b.t,
        })
    }

    /// The ball's predicted trajectory from now, in the brain's frame: `horizon_s` ahead in
    /// steps of `step_s` (`None` when unseen).
    pub fn ball_trajectory(&self, horizon_s: f64, step_s: f64) -> Option<crate::filter::ball::Trajectory> {
        let mut out = crate::filter::ball::Trajectory::default();
        self.ball_trajectory_into(&mut out, horizon_s, step_s).then_some(out)
    }

    /// [`WorldModel::ball_trajectory`] into `out`, reusing its memory; `false` (and `out`
    /// empty) when the ball is unseen.
    pub fn ball_trajectory_into(
        &self,
        out: &mut crate::filter::ball::Trajectory,
        horizon_s: f64,
        step_s: f64,
    ) -> bool {
        let Some(f) = self.ball_filter.as_ref().filter(|f| f.is_seen(self.now_s)) else {
            out.clear();
            return false;
        };
        if !f.trajectory_into(out, self.now_s, horizon_s, step_s) {
            return false;
        }
        out.turn(self.frame);
        true
    }

    /// The ball filter (in the field frame).
    pub fn ball_filter(&self) -> Option<&BallFilter> {
        self.ball_filter.as_ref()
    }
}
