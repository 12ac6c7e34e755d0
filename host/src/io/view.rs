//! The brain's picture of one tick, in the field frame: what the match log draws as a
//! `foxglove.SceneUpdate` and what the live viewer ([`super::viewer`]) sends to the browser.
//! Worked out once a tick from the brain, so the log and the viewer cannot disagree.
//!
//! Frame: the field's, x along the length toward the goal the yellow team attacks when
//! `yellow_attacks` is +1, y to its left, origin at the centre spot; m and rad. The brain's
//! beliefs are in its attacking frame and are turned back here.

use proto::{
    geom::RobotModel,
    msg::{GameCommand, GameState, TeamColor},
};
use serde::Serialize;

use crate::{
    brain::Brain,
    geom::Vec2,
    runtime::TickInput,
    strategy::{Team, action_selection::Choice, roles::Role},
};

/// How far ahead the ball's predicted path is drawn, s.
pub const PATH_HORIZON_S: f64 = 0.5;
/// The predicted path's sample spacing, s.
pub const PATH_STEP_S: f64 = 0.02;

/// One of our robots as the brain believes it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RobotView {
    /// Robot id.
    pub id: u8,
    /// Position, m.
    pub x: f32,
    /// Position, m.
    pub y: f32,
    /// Heading, rad in (-π, π], counter-clockwise from +x.
    pub heading: f32,
    /// Velocity, m/s.
    pub vx: f32,
    /// Velocity, m/s.
    pub vy: f32,
    /// Turn rate, rad/s, counter-clockwise.
    pub turn_rate: f32,
    /// Its role, when the strategy plans for it.
    pub role: Option<Role>,
}

/// The ball filter's state (section 2's Kalman filter), at its own time: the last frame's
/// capture, before the latency forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallFilterView {
    /// Its time, s (the frames' clock).
    pub t_s: f64,
    /// Position, m.
    pub x: f32,
    /// Position, m.
    pub y: f32,
    /// Velocity, m/s.
    pub vx: f32,
    /// Velocity, m/s.
    pub vy: f32,
    /// Spin about the vertical, counter-clockwise, rad/s.
    pub spin: f32,
    /// The position's standard deviation along its larger axis, m.
    pub sigma_m: f32,
    /// Whether the ball counts as seen now (not coasting past its limit).
    pub seen: bool,
    /// Detections rejected as outliers so far.
    pub rejected: u64,
}

/// Where SPAR (section 3.3) places a passive attacker.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlaceView {
    /// Robot id.
    pub id: u8,
    /// The place, m.
    pub x: f32,
    /// The place, m.
    pub y: f32,
}

/// The active agent's action (section 3.3, Table 1) and, when known, its terms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ActionView {
    /// The action.
    #[serde(flatten)]
    pub choice: Choice,
    /// Pr_pass (1 for a shot); absent when the action was not chosen by its value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pr_pass: Option<f32>,
    /// Pr_shoot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pr_shoot: Option<f32>,
    /// Time to complete it, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_s: Option<f32>,
    /// Value = Pr_pass · Pr_shoot / time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f32>,
}

/// The game as the referee has it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct GameView {
    /// `halt`, `stop`, `kickoff`, `running`, or `unknown` for a state the brain refused.
    pub command: &'static str,
    /// Goals of the yellow team.
    pub goals_yellow: u16,
    /// Goals of the blue team.
    pub goals_blue: u16,
    /// +1 when yellow attacks the goal at +x, -1 the one at -x.
    pub yellow_attacks: i8,
}

impl From<&GameState> for GameView {
    fn from(g: &GameState) -> Self {
        let command = match g.command() {
            Ok(GameCommand::Halt) => "halt",
            Ok(GameCommand::Stop) => "stop",
            Ok(GameCommand::Kickoff) => "kickoff",
            Ok(GameCommand::Running) => "running",
            Ok(GameCommand::FreeKick) => "free kick",
            Ok(GameCommand::PenaltyKick) => "penalty kick",
            Ok(GameCommand::GoalKick) => "goal kick",
            Ok(GameCommand::FreeBall) => "free ball",
            Err(_) => "unknown",
        };
        Self {
            command,
            goals_yellow: g.goals_yellow,
            goals_blue: g.goals_blue,
            yellow_attacks: g.yellow_attacks,
        }
    }
}

/// The brain's picture of one tick (field frame, m, rad).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldView {
    /// The tick's time, s (the frame's arrival on the frames' clock).
    pub t_s: f64,
    /// Our colour: `yellow` or `blue`.
    pub us: &'static str,
    /// The robots' model (every robot drawn with our size).
    pub robot: RobotModel,
    /// The game.
    pub game: GameView,
    /// Our robots.
    pub ours: Vec<RobotView>,
    /// The opponents' positions, m.
    pub theirs: Vec<[f32; 2]>,
    /// The ball, m, when the brain believes it seen (at the tick's time).
    pub ball: Option<[f32; 2]>,
    /// Its velocity, m/s (zero when unseen).
    pub ball_velocity: [f32; 2],
    /// The ball filter's own state, once it has one.
    pub ball_filter: Option<BallFilterView>,
    /// The ball's predicted path, [`PATH_HORIZON_S`] ahead every [`PATH_STEP_S`], m (empty
    /// when the ball is not seen).
    pub path: Vec<[f32; 2]>,
    /// SPAR's places for the passive attackers.
    pub places: Vec<PlaceView>,
    /// The active agent's action, when there is one.
    pub action: Option<ActionView>,
}

impl FieldView {
    /// The picture of `brain`, which has just ticked on `input`.
    pub fn of(input: &TickInput, brain: &Brain) -> Self {
        let us = brain.config().team;
        let world = brain.world();
        // The world's own frame, turned back (a game state the brain refused leaves it as it was).
        let f = world.frame();
        let xy = |v: Vec2| {
            let q = f.point(v);
            [q.x, q.y]
        };
        let team = brain.team();
        let ours = world
            .ours
            .iter()
            .map(|r| {
                let ([x, y], [vx, vy]) = (xy(r.position), xy(r.velocity));
                RobotView {
                    id: r.id,
                    x,
                    y,
                    heading: f.heading(r.heading),
                    vx,
                    vy,
                    turn_rate: r.turn_rate,
                    role: team.role(r.id),
                }
            })
            .collect();
        let path = world
            .ball_trajectory(PATH_HORIZON_S, PATH_STEP_S)
            .map(|p| p.samples().iter().map(|q| xy(q.position)).collect())
            .unwrap_or_default();
        Self {
            t_s: input.t_s(),
            us: if us == TeamColor::Yellow { "yellow" } else { "blue" },
            robot: brain.config().robot,
            game: GameView::from(&input.game),
            ours,
            theirs: world.theirs.iter().map(|&p| xy(p)).collect(),
            ball: world.ball.map(xy),
            ball_velocity: xy(world.ball_velocity),
            ball_filter: world.ball_filter().and_then(|f| {
                // (The filter works in the field frame, on the detections as they come.)
                let e = f.estimate()?;
                Some(BallFilterView {
                    t_s: e.t,
                    x: e.position.x,
                    y: e.position.y,
                    vx: e.velocity.x,
                    vy: e.velocity.y,
                    spin: e.spin,
                    sigma_m: f.position_sigma(),
                    seen: f.is_seen(world.now_s),
                    rejected: f.rejected(),
                })
            }),
            path,
            places: team
                .places()
                .map(|(id, p)| {
                    let [x, y] = xy(p);
                    PlaceView { id, x, y }
                })
                .collect(),
            action: action_of(team),
        }
    }
}

fn action_of(team: &Team) -> Option<ActionView> {
    let choice = team.choice()?;
    let k = team.chosen();
    Some(ActionView {
        choice,
        pr_pass: k.map(|k| k.pr_pass),
        pr_shoot: k.map(|k| k.pr_shoot),
        time_s: k.map(|k| k.time_s),
        value: k.map(|k| k.value()),
    })
}
