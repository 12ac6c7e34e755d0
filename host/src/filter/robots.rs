//! Trackers of the robots of both teams: position and velocity (a constant-velocity Kalman
//! filter), heading and turn rate when the pattern gives one. Our robots and any robot seen
//! with an id keep that id; robots seen by their team marker alone (the opponents of 1999) are
//! matched to the nearest track of their team, so identities survive missed frames.

use proto::msg::{DetectionFrame, RobotDetection, TeamColor};

use super::kalman::{ConstantVelocity, Heading};
use crate::geom::Vec2;

/// Tuning of the robot trackers.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackerConfig {
    /// Standard deviation of a position measurement, m.
    pub position_sigma_m: f32,
    /// Standard deviation of a heading measurement, rad.
    pub heading_sigma_rad: f32,
    /// Unmodelled acceleration, m/s².
    pub accel_sigma: f32,
    /// Unmodelled angular acceleration, rad/s².
    pub angular_accel_sigma: f32,
    /// A detection without an id joins the nearest track of its team within this distance, m.
    pub association_m: f32,
    /// A track unseen this long is dropped, s.
    pub lost_after_s: f64,
    /// A robot seen this far from its track's prediction was moved (placed by the referee for a
    /// kickoff, or by hand): no robot drives that far between frames, so its track starts
    /// afresh there, at rest (filtered, the jump became a velocity of metres a second that
    /// took a dozen frames to die away), m.
    pub placed_beyond_m: f32,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        Self {
            position_sigma_m: 0.003,
            heading_sigma_rad: 0.02,
            accel_sigma: 4.0,
            angular_accel_sigma: 40.0,
            association_m: 0.2,
            lost_after_s: 0.5,
            placed_beyond_m: 0.25,
        }
    }
}

/// One tracked robot, at the time of the last frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotTrack {
    /// Team marker.
    pub team: TeamColor,
    /// Robot id, when its pattern gives one.
    pub id: Option<u8>,
    pos: ConstantVelocity,
    heading: Option<Heading>,
    /// When the last detection was taken, s.
    pub last_seen_s: f64,
    /// When the robot was last seen placed, s: a detection farther than
    /// [`TrackerConfig::placed_beyond_m`] from the track's prediction (the referee's or a hand's
    /// move) restarted the track there.
    pub placed_s: Option<f64>,
    /// A detection of the frame being taken has been matched to this track.
    taken: bool,
}

impl RobotTrack {
    /// Position, m.
    pub fn position(&self) -> Vec2 {
        self.pos.position()
    }
    /// Velocity, m/s.
    pub fn velocity(&self) -> Vec2 {
        self.pos.velocity()
    }
    /// Heading (rad) and turn rate (rad/s), when known.
    pub fn heading(&self) -> Option<(f32, f32)> {
        self.heading.map(|h| (h.angle(), h.rate()))
    }
}

/// Every robot on the field.
#[derive(Debug, Clone, Default)]
pub struct RobotTracker {
    config: TrackerConfig,
    tracks: Vec<RobotTrack>,
    t: f64,
}

impl RobotTracker {
    /// An empty tracker.
    pub fn new(config: TrackerConfig) -> Self {
        Self { config, tracks: Vec::new(), t: 0.0 }
    }

    /// The tracks, at the time of the last frame.
    pub fn tracks(&self) -> &[RobotTrack] {
        &self.tracks
    }

    /// The track of `team`'s robot `id`.
    pub fn robot(&self, team: TeamColor, id: u8) -> Option<&RobotTrack> {
        self.tracks.iter().find(|t| t.team == team && t.id == Some(id))
    }

    /// Takes one frame: predicts every track to its capture time, matches detections to
    /// tracks, corrects them, starts tracks for new robots and drops lost ones.
    pub fn update(&mut self, frame: &DetectionFrame) {
        let c = self.config;
        let t = frame.t_capture_s;
        let dt = (t - self.t).max(0.0) as f32;
        self.t = t;
        for tr in &mut self.tracks {
            tr.pos.predict(dt, c.accel_sigma, Vec2::ZERO);
            if let Some(h) = &mut tr.heading {
                h.predict(dt, c.angular_accel_sigma);
            }
        }
        for tr in &mut self.tracks {
            tr.taken = false;
        }
        for d in frame.robots() {
            let z = Vec2::new(d.x_m, d.y_m);
            let Some(team) = d.team() else { continue };
            if !z.is_finite() || d.heading().is_some_and(|h| !h.is_finite()) {
                continue;
            }
            let found = if let Some(id) = d.id() {
                self.tracks.iter().position(|tr| tr.team == team && tr.id == Some(id))
            } else {
                self.nearest_free(d, z)
            };
            match found {
                Some(i) => {
                    let tr = &mut self.tracks[i];
                    tr.taken = true;
                    if (z - tr.pos.position()).length() > c.placed_beyond_m {
                        tr.pos = ConstantVelocity::new(z, Vec2::ZERO, c.position_sigma_m, 1.0);
                        tr.heading = d.heading().map(|h| Heading::new(h, c.heading_sigma_rad));
                        tr.last_seen_s = t;
                        tr.placed_s = Some(t);
                        continue;
                    }
                    if !tr.pos.correct(z, c.position_sigma_m, f32::INFINITY) {
                        continue;
                    }
                    if let Some(heading) = d.heading() {
                        match &mut tr.heading {
                            Some(h) => h.correct(heading, c.heading_sigma_rad),
                            None => tr.heading = Some(Heading::new(heading, c.heading_sigma_rad)),
                        }
                    }
                    tr.last_seen_s = t;
                }
                None => {
                    self.tracks.push(RobotTrack {
                        team,
                        id: d.id(),
                        pos: ConstantVelocity::new(z, Vec2::ZERO, c.position_sigma_m, 1.0),
                        heading: d.heading().map(|h| Heading::new(h, c.heading_sigma_rad)),
                        last_seen_s: t,
                        placed_s: None,
                        taken: true,
                    });
                }
            }
        }
        self.tracks.retain(|tr| t - tr.last_seen_s <= c.lost_after_s);
    }

    fn nearest_free(&self, d: &RobotDetection, z: Vec2) -> Option<usize> {
        self.tracks
            .iter()
            .enumerate()
            .filter(|(_, tr)| d.is(tr.team) && tr.id.is_none() && !tr.taken)
            .map(|(i, tr)| (i, (tr.position() - z).length()))
            .filter(|(_, dist)| *dist <= self.config.association_m)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64, x: f32, y: f32) -> DetectionFrame {
        let mut f = DetectionFrame::empty(0, t);
        f.push_robot(RobotDetection::new(TeamColor::Yellow, x, y, Some(3), Some(0.0)));
        f
    }

    #[test]
    fn a_robot_placed_elsewhere_starts_its_track_afresh_at_rest() {
        let mut tracker = RobotTracker::new(TrackerConfig::default());
        for i in 0..30 {
            tracker.update(&frame(f64::from(i) / 60.0, -0.2, 0.3));
        }
        // The referee places it 1.1 m away for a kickoff.
        tracker.update(&frame(0.5, -1.25, 0.0));
        let tr = tracker.robot(TeamColor::Yellow, 3).expect("tracked");
        assert!((tr.position() - Vec2::new(-1.25, 0.0)).length() < 1e-3, "{}", tr.position());
        assert!(tr.velocity().length() < 0.01, "at rest: {}", tr.velocity());
        assert_eq!(tr.placed_s, Some(0.5), "seen placed then");
        // Driven, a frame's move is filtered as before: the velocity follows it.
        for i in 31..60 {
            tracker.update(&frame(f64::from(i) / 60.0, -1.25 + 0.02 * (i - 30) as f32, 0.0));
        }
        let tr = tracker.robot(TeamColor::Yellow, 3).expect("tracked");
        let v = tr.velocity();
        assert!((v.x - 1.2).abs() < 0.1 && v.y.abs() < 0.05, "{v}");
        assert_eq!(tr.placed_s, Some(0.5), "driven: not placed again");
    }
}
