//! The summary of a simulated run, as printed by `cmunited scenario … --json` (format in
//! sim/README.md).

use proto::msg::TeamColor;
use serde::Serialize;
use sim::{GameEvent, SimEvent};

use crate::{
    brain::Note,
    geom::AttackFrame,
    simulation::{Event, SimLoop, umpire::Play},
};

/// A team colour as it is written: `"yellow"` or `"blue"`.
fn color(t: TeamColor) -> &'static str {
    match t {
        TeamColor::Yellow => "yellow",
        TeamColor::Blue => "blue",
    }
}

/// One event, tagged by `type`.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum EventOut {
    /// A goal for `team`, with the robot that touched the ball last before it (a goal whose
    /// last touch is by the other team is an own goal).
    Goal { team: &'static str, t: f64, last_touch: Option<TouchOut> },
    /// A shot at the goal `team` attacks (see `host::simulation::umpire` for how plays are read).
    Shot { team: &'static str, robot: u8, t: f64 },
    /// A pass from `from` to `to`, received at `t`.
    Pass { team: &'static str, from: u8, to: u8, t: f64 },
    /// A shot stopped by `team`'s robot.
    Save { team: &'static str, robot: u8, t: f64 },
    /// A robot touched the ball.
    Touch { team: &'static str, robot: u8, t: f64 },
    /// Two robots came into contact (impulse in N·s).
    Contact { a_team: &'static str, a_robot: u8, b_team: &'static str, b_robot: u8, t: f64, impulse_n_s: f32 },
    /// A robot planned to meet the ball `t_star_s` after `t` at `point` (field frame, m).
    InterceptPlanned { robot: u8, t: f64, t_star_s: f32, point: [f32; 2] },
    /// A robot's kicker fired.
    Kick { team: &'static str, robot: u8, t: f64 },
    /// A goto task arrived.
    Arrived { robot: u8, t: f64 },
    /// A goto target outside the field or in an obstacle was moved (field frame, m).
    TargetAdjusted { robot: u8, requested: [f32; 2], used: [f32; 2] },
    /// A task with non-finite numbers was refused; the robot stopped.
    TaskRefused { robot: u8 },
    /// A detection frame failed its check and was not used.
    FrameRefused { reason: String },
    /// The game state failed its check; the brain halted.
    GameStateRefused { reason: String },
    /// More of our robots than the brain holds; this one got no command.
    RobotDropped { robot: u8 },
    /// A frame from well before the brain's present: its source's clock started again, and the
    /// world model with it.
    ClockRestarted { from: f64, to: f64 },
    /// A command with a non-finite number; the robot was stopped instead.
    CommandRefused { robot: u8 },
    /// The brain's ball (field frame) at a tick, estimated for `t_estimate`, beside the true
    /// ball at the tick's sim time `t` (with `--trace`).
    BallEstimate {
        t: f64,
        t_estimate: f64,
        seen: bool,
        position: Option<[f32; 2]>,
        velocity: Option<[f32; 2]>,
        true_position: [f32; 2],
        true_velocity: [f32; 2],
    },
    /// Kickoff positions.
    Kickoff { t: f64 },
    /// Stuck ball restarted on a free-ball spot.
    FreeBall { t: f64 },
    /// A robot put back out of a goal.
    RobotOutOfGoal { team: &'static str, robot: u8, t: f64 },
    /// Half time.
    HalfTime { t: f64 },
    /// Full time.
    FullTime { t: f64 },
}

/// A robot, by team and id.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct TouchOut {
    team: &'static str,
    robot: u8,
}

impl EventOut {
    /// `e` as written, with brain-frame positions turned to the field frame by `sign`; a goal
    /// carries `last_touch`.
    fn new(e: &Event, sign: f32, last_touch: Option<(TeamColor, u8)>) -> Self {
        let flip = AttackFrame::new(sign);
        match *e {
            Event::Brain(Note::TargetAdjusted { id, requested, used }) => Self::TargetAdjusted {
                robot: id,
                requested: flip.point(requested).to_array(),
                used: flip.point(used).to_array(),
            },
            Event::Brain(Note::TaskRefused { id }) => Self::TaskRefused { robot: id },
            Event::Brain(Note::FrameRefused { error }) => Self::FrameRefused { reason: error.to_string() },
            Event::Brain(Note::GameStateRefused { error }) => {
                Self::GameStateRefused { reason: error.to_string() }
            }
            Event::Brain(Note::RobotDropped { id }) => Self::RobotDropped { robot: id },
            Event::Brain(Note::ClockRestarted { from_s, to_s }) => {
                Self::ClockRestarted { from: from_s, to: to_s }
            }
            Event::Brain(Note::CommandRefused { id }) => Self::CommandRefused { robot: id },
            Event::Field(SimEvent::Touch { team, id, t }) => Self::Touch { team: color(team), robot: id, t },
            Event::Field(SimEvent::Kick { team, id, t }) => Self::Kick { team: color(team), robot: id, t },
            Event::Field(SimEvent::Contact { a, b, t, impulse_n_s }) => Self::Contact {
                a_team: color(a.0),
                a_robot: a.1,
                b_team: color(b.0),
                b_robot: b.1,
                t,
                impulse_n_s,
            },
            Event::Brain(Note::InterceptPlanned { id, t_s, t_star_s, point }) => {
                Self::InterceptPlanned { robot: id, t: t_s, t_star_s, point: flip.point(point).to_array() }
            }
            Event::Arrived { id, t } => Self::Arrived { robot: id, t },
            Event::BallEstimate(b) => Self::BallEstimate {
                t: b.t,
                t_estimate: b.t_estimate,
                seen: b.estimate.is_some(),
                position: b.estimate.map(|e| e.0.to_array()),
                velocity: b.estimate.map(|e| e.1.to_array()),
                true_position: b.truth.0.to_array(),
                true_velocity: b.truth.1.to_array(),
            },
            Event::Game(GameEvent::Goal { team, t }) => Self::Goal {
                team: color(team),
                t,
                last_touch: last_touch.map(|(team, robot)| TouchOut { team: color(team), robot }),
            },
            Event::Play(Play::Shot { team, robot, t }) => Self::Shot { team: color(team), robot, t },
            Event::Play(Play::Pass { team, from, to, t }) => Self::Pass { team: color(team), from, to, t },
            Event::Play(Play::Save { team, robot, t }) => Self::Save { team: color(team), robot, t },
            Event::Game(GameEvent::Kickoff { t }) => Self::Kickoff { t },
            Event::Game(GameEvent::FreeBall { t }) => Self::FreeBall { t },
            Event::Game(GameEvent::RobotOutOfGoal { team, id, t }) => {
                Self::RobotOutOfGoal { team: color(team), robot: id, t }
            }
            Event::Game(GameEvent::HalfTime { t }) => Self::HalfTime { t },
            Event::Game(GameEvent::FullTime { t }) => Self::FullTime { t },
        }
    }
}

/// Final ball state.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BallOut {
    x: f32,
    y: f32,
    vx: f32,
    vy: f32,
}

/// Final state of one robot.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RobotOut {
    team: &'static str,
    id: u8,
    x: f32,
    y: f32,
    heading_deg: f32,
    vx: f32,
    vy: f32,
}

/// Score by team.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ScoreOut {
    yellow: u32,
    blue: u32,
}

/// The whole summary.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// Seed of the run.
    pub seed: u64,
    /// Sim time run, s.
    pub sim_time_s: f64,
    /// Wall time it took, s.
    pub wall_time_s: f64,
    /// Goals.
    pub score: ScoreOut,
    /// Everything that happened, in order.
    pub events: Vec<EventOut>,
    /// The ball at the end.
    pub ball: BallOut,
    /// The robots at the end.
    pub robots: Vec<RobotOut>,
    /// Camera frames our brain took.
    pub frames: u64,
}

impl Summary {
    /// The summary of `lp` after `wall_time_s` of running.
    pub fn of(lp: &SimLoop, wall_time_s: f64) -> Self {
        let b = lp.sim.ball();
        let [yellow, blue] = lp.score();
        Self {
            seed: lp.sim.config().seed,
            sim_time_s: lp.sim.time(),
            wall_time_s,
            score: ScoreOut { yellow, blue },
            events: {
                let mut goals = lp.goal_touches.iter().copied();
                let sign = lp.attack_sign(lp.brain.config().team);
                lp.events
                    .iter()
                    .map(|e| {
                        let touch = if matches!(e, Event::Game(GameEvent::Goal { .. })) {
                            goals.next().flatten()
                        } else {
                            None
                        };
                        EventOut::new(e, sign, touch)
                    })
                    .collect()
            },
            ball: BallOut { x: b.x, y: b.y, vx: b.vx, vy: b.vy },
            robots: lp
                .sim
                .robots()
                .map(|r| RobotOut {
                    team: color(r.team),
                    id: r.id,
                    x: r.x,
                    y: r.y,
                    heading_deg: r.heading.to_degrees(),
                    vx: r.vx,
                    vy: r.vy,
                })
                .collect(),
            frames: lp.frames,
        }
    }

    /// Goals of the yellow team.
    pub fn score_yellow(&self) -> u32 {
        self.score.yellow
    }

    /// Goals of the blue team.
    pub fn score_blue(&self) -> u32 {
        self.score.blue
    }

    /// The summary as one line of JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}
