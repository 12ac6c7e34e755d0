//! The referee of a simulated match: kickoff positions, goals and the score, restarts after a
//! goal, halves with a change of ends, the stuck-ball rule (VSS's free ball), and robots pushed
//! out of the goals.

use proto::msg::TeamColor;

use crate::{FieldGeometry, Sim, wrap_angle};

/// Rules of a simulated match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefereeConfig {
    /// Length of one half, s of sim time.
    pub half_duration_s: f64,
    /// Halves in a match.
    pub halves: u8,
    /// Whether the teams change ends at half time.
    pub switch_sides: bool,
    /// The ball counts as stuck below this speed, m/s.
    pub stuck_speed_m_s: f32,
    /// A ball stuck this long is restarted as a free ball, s.
    pub stuck_time_s: f64,
    /// Whether yellow attacks the goal at +x in the first half (else blue does).
    pub yellow_starts_positive_x: bool,
}

impl Default for RefereeConfig {
    fn default() -> Self {
        Self {
            half_duration_s: 300.0,
            halves: 2,
            switch_sides: true,
            stuck_speed_m_s: 0.1,
            stuck_time_s: 5.0,
            yellow_starts_positive_x: true,
        }
    }
}

/// What the referee called.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GameEvent {
    /// Robots at their kickoff positions, ball at the centre.
    Kickoff {
        /// Sim time, s.
        t: f64,
    },
    /// `team` scored.
    Goal {
        /// The team that scored.
        team: TeamColor,
        /// Sim time, s.
        t: f64,
    },
    /// The ball was stuck and was put on a free-ball spot.
    FreeBall {
        /// Sim time, s.
        t: f64,
    },
    /// A robot inside a goal was put back on the field.
    RobotOutOfGoal {
        /// Its team.
        team: TeamColor,
        /// Its id.
        id: u8,
        /// Sim time, s.
        t: f64,
    },
    /// A half ended and another begins (ends changed when the rules say so).
    HalfTime {
        /// Sim time, s.
        t: f64,
    },
    /// The match is over.
    FullTime {
        /// Sim time, s.
        t: f64,
    },
}

/// The referee's state.
#[derive(Debug, Clone)]
pub struct Referee {
    config: RefereeConfig,
    score: [u32; 2],
    half: u8,
    half_started_s: f64,
    stuck_since_s: Option<f64>,
    yellow_attacks_positive_x: bool,
    finished: bool,
}

/// Kickoff spots as fractions of (half length, half width), own half, goalkeeper first.
const KICKOFF: [(f32, f32); 5] = [(0.92, 0.0), (0.55, 0.35), (0.55, -0.35), (0.2, 0.25), (0.2, -0.25)];

impl Referee {
    /// A referee at the start of the first half, yellow attacking +x.
    pub fn new(config: RefereeConfig) -> Self {
        Self {
            config,
            score: [0, 0],
            half: 1,
            half_started_s: 0.0,
            stuck_since_s: None,
            yellow_attacks_positive_x: config.yellow_starts_positive_x,
            finished: false,
        }
    }

    /// Goals by team, indexed by `TeamColor as usize`.
    pub fn score(&self) -> [u32; 2] {
        self.score
    }

    /// The half being played, from 1.
    pub fn half(&self) -> u8 {
        self.half
    }

    /// Whether the match is over.
    pub fn finished(&self) -> bool {
        self.finished
    }

    /// +1 when `team` attacks the goal at +x, -1 otherwise.
    pub fn attack_sign(&self, team: TeamColor) -> f32 {
        if (team == TeamColor::Yellow) == self.yellow_attacks_positive_x { 1.0 } else { -1.0 }
    }

    /// Puts every robot on its kickoff spot (each team in its own half, facing the other
    /// goal) and the ball at rest on the centre spot.
    pub fn kickoff(&mut self, sim: &mut Sim) -> GameEvent {
        let f = sim.config().field;
        let robots: Vec<(TeamColor, u8)> = sim.robots().map(|r| (r.team, r.id)).collect();
        for team in [TeamColor::Yellow, TeamColor::Blue] {
            let s = self.attack_sign(team);
            let mut ids: Vec<u8> = robots.iter().filter(|r| r.0 == team).map(|r| r.1).collect();
            ids.sort_unstable();
            for (i, id) in ids.into_iter().enumerate() {
                let (fx, fy) = kickoff_spot(i);
                let heading = if s > 0.0 { 0.0 } else { core::f32::consts::PI };
                sim.place_robot(team, id, -s * fx * f.half_length(), fy * f.half_width(), heading);
            }
        }
        sim.place_ball(0.0, 0.0, 0.0, 0.0);
        self.stuck_since_s = None;
        GameEvent::Kickoff { t: sim.time() }
    }

    /// Applies the rules after a sim step; returns what was called.
    pub fn step(&mut self, sim: &mut Sim) -> Vec<GameEvent> {
        let mut events = Vec::new();
        if self.finished {
            return events;
        }
        let t = sim.time();
        let f = sim.config().field;
        if let Some(scorer) = goal_scored(sim, self.attack_sign(TeamColor::Yellow)) {
            self.score[scorer as usize] += 1;
            events.push(GameEvent::Goal { team: scorer, t });
            events.push(self.kickoff(sim));
        } else {
            self.check_stuck(sim, t, &mut events);
        }
        self.push_out_of_goals(sim, &f, t, &mut events);
        if t - self.half_started_s >= self.config.half_duration_s - 1e-9 {
            if self.half < self.config.halves {
                self.half += 1;
                self.half_started_s = t;
                if self.config.switch_sides {
                    self.yellow_attacks_positive_x = !self.yellow_attacks_positive_x;
                }
                events.push(GameEvent::HalfTime { t });
                events.push(self.kickoff(sim));
            } else {
                self.finished = true;
                events.push(GameEvent::FullTime { t });
            }
        }
        events
    }

    fn check_stuck(&mut self, sim: &mut Sim, t: f64, events: &mut Vec<GameEvent>) {
        let ball = sim.ball();
        if ball.speed() >= self.config.stuck_speed_m_s {
            self.stuck_since_s = None;
            return;
        }
        let since = *self.stuck_since_s.get_or_insert(t);
        if t - since < self.config.stuck_time_s {
            return;
        }
        // The free-ball spot of the ball's quadrant, a quarter of the field in from each wall.
        let f = sim.config().field;
        let (sx, sy) = (f.half_length() / 2.0 * sign(ball.x), f.half_width() / 2.0 * sign(ball.y));
        let clear = 0.25;
        let pushed: Vec<(TeamColor, u8, f32, f32, f32)> = sim
            .robots()
            .filter_map(|r| {
                let (dx, dy) = (r.x - sx, r.y - sy);
                let d = dx.hypot(dy);
                (d < clear).then(|| {
                    let (ux, uy) = if d > 1e-6 { (dx / d, dy / d) } else { (-sign(sx), 0.0) };
                    (r.team, r.id, sx + ux * clear, sy + uy * clear, r.heading)
                })
            })
            .collect();
        for (team, id, x, y, heading) in pushed {
            sim.place_robot(team, id, x, y, heading);
        }
        sim.place_ball(sx, sy, 0.0, 0.0);
        self.stuck_since_s = None;
        events.push(GameEvent::FreeBall { t });
    }

    fn push_out_of_goals(&mut self, sim: &mut Sim, f: &FieldGeometry, t: f64, events: &mut Vec<GameEvent>) {
        let hs = sim.config().robot.model.half_size_m;
        let inside: Vec<_> = sim.robots().filter(|r| r.x.abs() > f.half_length()).collect();
        for r in inside {
            let x = r.x.signum() * (f.half_length() - hs - 0.01);
            let y = r.y.clamp(-f.half_width() + hs, f.half_width() - hs);
            sim.place_robot(r.team, r.id, x, y, wrap_angle(r.heading));
            events.push(GameEvent::RobotOutOfGoal { team: r.team, id: r.id, t });
        }
    }
}

/// The team whose goal the ball is in right now, wholly over the goal line and within the
/// mouth, with yellow attacking the goal at `yellow_attack_sign · x > 0`.
pub fn goal_scored(sim: &Sim, yellow_attack_sign: f32) -> Option<TeamColor> {
    let ball = sim.ball();
    let side = sim.config().field.goal_side(ball.x - ball.x.signum() * sim.config().ball.radius, ball.y)?;
    Some(if side == yellow_attack_sign { TeamColor::Yellow } else { TeamColor::Blue })
}

fn kickoff_spot(i: usize) -> (f32, f32) {
    // Past five robots, further spots line up along the own goal area.
    KICKOFF.get(i).copied().unwrap_or_else(|| (0.8, -0.8 + 0.2 * (i - KICKOFF.len()) as f32))
}

fn sign(v: f32) -> f32 {
    if v < 0.0 { -1.0 } else { 1.0 }
}
