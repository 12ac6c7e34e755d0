//! The pure tick: detections and the game state in, one fixed-size output (the team's wheel
//! commands and the brain's notes) out. No I/O, no clock, no randomness, so a run with the
//! same inputs is the same bit for bit wherever it runs.
//!
//! The brain only orchestrates: world model → (today the per-robot tasks; tomorrow the
//! strategy) → skills → motion control → limits. It works in its own frame, in which our
//! team attacks +x ([`crate::geom::AttackFrame`]); the game state says which goal that is.

use proto::msg::{
    CommandSet, DetectionFrame, GameCommand, GameState, MAX_COMMANDS, MsgError, TeamColor, WheelCommand,
};

use crate::{
    control::{
        avoidance::{MAX_OBSTACLES, Obstacle},
        diff_drive::WheelSpeeds,
        facing,
        motion::{self, MotionConfig, Pose},
    },
    filter::ball::Trajectory,
    geom::{FieldGeometry, RobotModel, Vec2, wrap},
    skills::{self, Action, Context, SkillsConfig, goto::Settle},
    strategy::{
        Plans, Scene, StrategyConfig, Team, Variant,
        restart::{BallInPlay, Restart},
        roles::Role,
    },
    world::{RobotBelief, WorldConfig, WorldModel},
};

/// Most robots of ours the brain keeps a state for (one per robot id it has seen or been given
/// a task for): as many as one tick's output commands.
pub const MAX_ROBOTS: usize = MAX_COMMANDS;
/// A robot the brain has seen but was given no task is forgotten when unseen this long, s (its
/// place goes to robots seen later).
pub const FORGET_UNSEEN_S: f64 = 1.0;
/// Most notes one tick carries.
pub const MAX_NOTES: usize = 16;
/// A goto target moved to where a robot can stand is reported again only when that place
/// moves by more than this, m.
pub const ADJUST_REPORT_M: f32 = 0.01;
/// Step of the ball's predicted trajectory that interception searches, s.
pub const TRAJECTORY_STEP_S: f64 = 0.01;
/// A robot going for the ball keeps off teammates within this of the ball only as far as
/// bodies touching (see `Brain::obstacles`), m: about a robot's length beyond the place behind
/// the ball.
pub const CONTEST_NEAR_BALL_M: f32 = 0.35;

pub use crate::skills::Task;

/// Something the brain did that the caller should know.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Note {
    /// A goto target outside the field or inside an obstacle was moved to the nearest
    /// reachable point.
    TargetAdjusted {
        /// Our robot.
        id: u8,
        /// The target asked for, m (brain frame).
        requested: Vec2,
        /// The target used, m.
        used: Vec2,
    },
    /// A task with non-finite numbers was refused; the robot stops.
    TaskRefused {
        /// Our robot.
        id: u8,
    },
    /// A detection frame failed its check and was not used; no commands this tick (each
    /// robot's firmware holds its last command until its failsafe brakes it).
    FrameRefused {
        /// What was wrong.
        error: MsgError,
    },
    /// The game state failed its check: the brain halts every robot until a good one comes.
    GameStateRefused {
        /// What was wrong.
        error: MsgError,
    },
    /// The robot's command came out with a non-finite number (from the world model or the
    /// configuration): it was stopped instead.
    CommandRefused {
        /// Our robot.
        id: u8,
    },
    /// A frame came from before the brain's present by more than [`CLOCK_RESTART_S`]: its
    /// source started again on a clock of its own (a vision process restarted). The world model
    /// starts afresh from this frame, as filters that only take newer frames would ignore it.
    ClockRestarted {
        /// The brain's present before, s.
        from_s: f64,
        /// The frame's time, s.
        to_s: f64,
    },
    /// More of our robots than the output or the brain's state holds: this one got no command.
    RobotDropped {
        /// Our robot.
        id: u8,
    },
    /// A robot planned to meet the ball (section 2.3's t*): the first plan of its intercept,
    /// or one whose meeting time moved by more than the skill's `replan_threshold_s`.
    InterceptPlanned {
        /// Our robot.
        id: u8,
        /// The tick's present time, s.
        t_s: f64,
        /// t*: the robot means to meet the ball this long after `t_s`, s.
        t_star_s: f32,
        /// Where, m (brain frame).
        point: Vec2,
    },
}

/// A frame this much older than the brain's present, s, means its source's clock started again.
pub const CLOCK_RESTART_S: f64 = 1.0;

/// The brain's configuration: a tree of named values with units, loadable from TOML.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BrainConfig {
    /// Our team colour.
    pub team: TeamColor,
    /// Our robots' body (stated once: motion, latency and skills take it from here).
    pub robot: RobotModel,
    /// The field (stated once: the ball filter, the walls of motion and the skills take it from
    /// here).
    pub field: FieldGeometry,
    /// The motion controller.
    pub motion: MotionConfig,
    /// The filters and latencies of the world model.
    pub world: WorldConfig,
    /// The skills.
    pub skills: SkillsConfig,
    /// The team (section 3): which variant plays, and every idea's values. Robots given a task
    /// ([`Brain::set_task`]) do it; the strategy plays the others.
    pub strategy: StrategyConfig,
}

impl Default for BrainConfig {
    fn default() -> Self {
        Self {
            team: TeamColor::Yellow,
            robot: RobotModel::CMUNITED99,
            field: FieldGeometry::ROBOCUP99,
            motion: MotionConfig::default(),
            world: WorldConfig::default(),
            skills: SkillsConfig::default(),
            strategy: StrategyConfig::default(),
        }
    }
}

impl BrainConfig {
    /// Reads a configuration from TOML: any key left out keeps its default, an unknown key
    /// is an error that names it.
    ///
    /// # Errors
    /// The TOML does not parse, has an unknown key, a value of the wrong type or a number that
    /// is not finite (`nan`, `inf`), or gives an impossible robot or field.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let tree: toml::Value = toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        if let Some(key) = first_non_finite(&tree, "") {
            return Err(ConfigError::Parse(format!("{key}: not a finite number")));
        }
        let c: Self = toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        c.validated()
    }

    /// A configuration from a TOML tree already parsed (the top level of a host configuration
    /// file, `crate::config`), checked as [`BrainConfig::from_toml`] checks text.
    ///
    /// # Errors
    /// As [`BrainConfig::from_toml`]; the message names the key.
    pub fn from_tree(tree: toml::Value) -> Result<Self, ConfigError> {
        if let Some(key) = first_non_finite(&tree, "") {
            return Err(ConfigError::Parse(format!("{key}: not a finite number")));
        }
        let c: Self = tree
            .try_into()
            .map_err(|e: toml::de::Error| ConfigError::Parse(e.to_string().trim().to_string()))?;
        c.validated()
    }

    fn validated(self) -> Result<Self, ConfigError> {
        self.robot.validate()?;
        self.field.validate()?;
        Ok(self)
    }

    /// Reads a configuration from the TOML file at `path` (at most 1 MiB of UTF-8, see
    /// `camera::text_file`), as [`BrainConfig::from_toml`] does.
    ///
    /// # Errors
    /// The file cannot be read or is not a configuration; the message names the file.
    pub fn load(path: &std::path::Path) -> Result<Self, String> {
        let text = camera::text_file::read(path, "brain configuration").map_err(|e| e.to_string())?;
        Self::from_toml(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// The configuration as TOML (every value, defaults included).
    ///
    /// # Errors
    /// Cannot happen for a configuration of finite numbers; named if it does.
    pub fn to_toml(&self) -> Result<String, ConfigError> {
        let mut text = toml::to_string(self).map_err(|e| ConfigError::Parse(e.to_string()))?;
        if self.strategy.supporters.is_none() {
            // An unset key is left out by TOML: shown as a comment, so that it can be found.
            let (ours, cmu97) = (self.strategy.variant.supporters(), Variant::Cmu97.supporters());
            let note =
                format!("# supporters = {ours}   # default: the variant's own ({ours}; {cmu97} for cmu97)\n");
            if let Some(i) = text.find("\n[strategy]\n") {
                text.insert_str(i + "\n[strategy]\n".len(), &note);
            }
        }
        Ok(text)
    }
}

/// The command when every number of it is finite; `None` otherwise (the caller stops the robot
/// and reports it).
fn finite_command(w: WheelSpeeds, kick: Option<f32>) -> Option<(WheelSpeeds, Option<f32>)> {
    (w.left.is_finite() && w.right.is_finite() && kick.is_none_or(f32::is_finite)).then_some((w, kick))
}

/// The first non-finite number in a configuration's tree, by its dotted key.
fn first_non_finite(v: &toml::Value, path: &str) -> Option<String> {
    match v {
        toml::Value::Float(f) if !f.is_finite() => Some(path.to_string()),
        toml::Value::Table(t) => t.iter().find_map(|(k, v)| {
            let key = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
            first_non_finite(v, &key)
        }),
        toml::Value::Array(a) => {
            a.iter().enumerate().find_map(|(i, v)| first_non_finite(v, &format!("{path}[{i}]")))
        }
        _ => None,
    }
}

/// A configuration that could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// The text is not a configuration.
    #[error("configuration: {0}")]
    Parse(String),
    /// An impossible robot or field.
    #[error("configuration: {0}")]
    Geometry(#[from] proto::geom::GeometryError),
}

/// What one tick decided: fixed-size, so a tick allocates nothing for its output.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TickOutput {
    /// A command for each of our robots seen (at the tick's present time).
    pub commands: CommandSet,
    /// What the brain has to say about this tick.
    pub notes: heapless::Vec<Note, MAX_NOTES>,
}

impl TickOutput {
    fn note(&mut self, n: Note) {
        // A tick with more than MAX_NOTES notes keeps the first ones.
        let _ = self.notes.push(n);
    }
}

/// The brain's state for one of our robots.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RobotSlot {
    id: u8,
    task: Task,
    /// The wheel speeds sent last, m/s.
    last: WheelSpeeds,
    /// Whether it was last driven leading with its back ([`facing::leads_with_back`]): kept
    /// across a new task and a stop, whose first commands lead with the face it had.
    reversing: bool,
    /// The interception time t* chosen on its last tick, s from then.
    t_star: Option<f32>,
    /// Whether the task was given (by [`Brain::set_task`]) rather than the default.
    assigned: bool,
    /// A goto that has arrived: the robot holds its pose.
    holding: bool,
    /// Where a goto's blocked target was last reported moved to, m.
    adjusted_to: Option<Vec2>,
    /// When the robot was last in the world model, s.
    seen_s: f64,
    /// When the last reported plan meets the ball, s (absolute); `None`: no plan reported.
    planned_meet_s: Option<f64>,
    /// A role the strategy must give it ([`Brain::set_role`]).
    pinned: Option<Role>,
}

/// The team's brain.
#[derive(Debug, Clone)]
pub struct Brain {
    config: BrainConfig,
    world: WorldModel,
    slots: heapless::Vec<RobotSlot, MAX_ROBOTS>,
    attack_sign: f32,
    last_now_s: Option<f64>,
    output: TickOutput,
    /// This tick's predicted ball trajectory (one buffer, reused every tick).
    trajectory: Trajectory,
    /// The team's state (roles, SPAR places, the action chosen).
    team: Team,
    /// Where the ball was last seen, and when (s).
    last_ball: Option<(Vec2, f64)>,
    /// The restart's phase: prepared, taken, the ball in play.
    in_play: BallInPlay,
}

impl Default for Brain {
    fn default() -> Self {
        Self::new(BrainConfig::default())
    }
}

impl Brain {
    /// A brain with `config`, an empty world model, every robot chasing the ball, attacking +x.
    pub fn new(config: BrainConfig) -> Self {
        Self {
            config,
            world: WorldModel::new(config.world, config.robot, config.field),
            slots: heapless::Vec::new(),
            attack_sign: 1.0,
            last_now_s: None,
            output: TickOutput::default(),
            trajectory: Trajectory::default(),
            team: Team::default(),
            last_ball: None,
            in_play: BallInPlay::default(),
        }
    }

    /// The team's state as of the last tick (roles, the action chosen).
    pub fn team(&self) -> &Team {
        &self.team
    }

    /// Pins robot `id`'s role: the strategy gives it `role` whatever the times say (and takes
    /// away any task given it). Returns `false` when the brain already keeps [`MAX_ROBOTS`]
    /// other robots.
    pub fn set_role(&mut self, id: u8, role: Role) -> bool {
        match self.slot(id) {
            Some(s) => {
                s.pinned = Some(role);
                s.assigned = false;
                s.task = Task::ChaseBall;
                true
            }
            None => false,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &BrainConfig {
        &self.config
    }

    /// The world model as of the last tick, in the brain's frame.
    pub fn world(&self) -> &WorldModel {
        &self.world
    }

    /// The output of the last tick.
    pub fn output(&self) -> &TickOutput {
        &self.output
    }

    /// Gives robot `id` a task. Returns `false` (and gives none) when the brain already keeps
    /// [`MAX_ROBOTS`] other robots.
    pub fn set_task(&mut self, id: u8, task: Task) -> bool {
        match self.slot(id) {
            Some(s) => {
                s.task = task;
                s.assigned = true;
                s.pinned = None;
                s.holding = false;
                s.adjusted_to = None;
                s.planned_meet_s = None;
                true
            }
            None => false,
        }
    }

    /// Every robot the brain keeps (given a task, or seen lately), with its task.
    pub fn tasks(&self) -> impl Iterator<Item = (u8, Task)> + '_ {
        self.slots.iter().map(|s| (s.id, s.task))
    }

    /// The robots given a task by [`Brain::set_task`], with it.
    pub fn given_tasks(&self) -> impl Iterator<Item = (u8, Task)> + '_ {
        self.slots.iter().filter(|s| s.assigned).map(|s| (s.id, s.task))
    }

    /// Robot `id`'s task.
    pub fn task(&self, id: u8) -> Task {
        self.slots.iter().find(|s| s.id == id).map_or(Task::ChaseBall, |s| s.task)
    }

    /// Where robot `id`'s goto is taking it (brain frame, m): the target asked for, or the place
    /// it was moved to when that one is blocked or outside the field (as last reported).
    pub fn goto_target(&self, id: u8) -> Option<Vec2> {
        let s = self.slots.iter().find(|s| s.id == id)?;
        match s.task {
            Task::Goto { target, .. } => Some(s.adjusted_to.unwrap_or(target)),
            _ => None,
        }
    }

    /// The interception time t* robot `id` chose on its last tick (s from that tick), if it
    /// is intercepting.
    pub fn t_star(&self, id: u8) -> Option<f32> {
        self.slots.iter().find(|s| s.id == id).and_then(|s| s.t_star)
    }

    /// Robot `id`'s state, made (chasing the ball) if new; `None` when the brain is full.
    fn slot(&mut self, id: u8) -> Option<&mut RobotSlot> {
        if let Some(i) = self.slots.iter().position(|s| s.id == id) {
            return self.slots.get_mut(i);
        }
        let fresh = RobotSlot {
            id,
            task: Task::ChaseBall,
            last: WheelSpeeds { left: 0.0, right: 0.0 },
            reversing: false,
            t_star: None,
            assigned: false,
            holding: false,
            adjusted_to: None,
            seen_s: self.world.now_s,
            planned_meet_s: None,
            pinned: None,
        };
        if self.slots.is_full() {
            // Room for a robot seen now: forget one seen before but long gone, with no task given.
            let now = self.world.now_s;
            let stale = self.slots.iter().position(|s| !s.assigned && now - s.seen_s > FORGET_UNSEEN_S);
            if let Some(i) = stale {
                self.slots.swap_remove(i);
            }
        }
        self.slots.push(fresh).ok()?;
        self.slots.last_mut()
    }

    /// One tick: takes a camera frame and the game state; returns a command for each of our
    /// robots seen, and the notes. A frame that fails its check is not used (no commands, a
    /// note); a game state that fails its check halts every robot (a note). The frame is taken
    /// to have arrived the configured vision latency after its capture: a loop that knows
    /// when it arrived calls [`Brain::tick_at`].
    pub fn tick(&mut self, frame: &DetectionFrame, game: &GameState) -> &TickOutput {
        self.tick_at(frame, game, None)
    }

    /// [`Brain::tick`] for a frame that reached the brain at `received_s` (s, the frames'
    /// clock; see [`WorldModel::update`]): the world model's present, and the commands' time.
    pub fn tick_at(
        &mut self,
        frame: &DetectionFrame,
        game: &GameState,
        received_s: Option<f64>,
    ) -> &TickOutput {
        self.output.notes.clear();
        self.output.commands = CommandSet::empty(self.world.now_s);
        if let Err(error) = frame.check() {
            self.output.note(Note::FrameRefused { error });
            return &self.output;
        }
        let command = match game.command().and_then(|c| game.attack_sign(self.config.team).map(|s| (c, s))) {
            Ok((c, sign)) => {
                self.attack_sign = sign;
                c
            }
            Err(error) => {
                self.output.note(Note::GameStateRefused { error });
                GameCommand::Halt
            }
        };
        if frame.t_capture_s < self.world.now_s - CLOCK_RESTART_S {
            let c = &self.config;
            self.output.note(Note::ClockRestarted { from_s: self.world.now_s, to_s: frame.t_capture_s });
            self.world = WorldModel::new(c.world, c.robot, c.field);
            // Everything kept by the old clock's times goes with it: the ball last seen (its
            // time would be in the new clock's future), the last tick's time, and the team's
            // state (it compares the times robots are seen placed with its last tick's).
            self.last_ball = None;
            self.last_now_s = None;
            self.team = Team::default();
        }
        self.world.update(frame, self.config.team, self.attack_sign, received_s);
        let now = self.world.now_s;
        if let Some(b) = self.world.ball {
            self.last_ball = Some((b, now));
        }
        self.output.commands.t_s = now;
        let dt = self.last_now_s.map_or(1.0 / 60.0, |t| (now - t).clamp(0.0, 0.2)) as f32;
        self.last_now_s = Some(now);
        let horizon = self.config.skills.intercept.horizon_s;
        // Taken out for the tick (a move, not a copy) so that the skills can read it while the
        // brain's state changes.
        let mut trajectory = core::mem::take(&mut self.trajectory);
        let seen = self.world.ball_trajectory_into(&mut trajectory, f64::from(horizon), TRAJECTORY_STEP_S);
        let ours = game.restart_team().map(|t| t == self.config.team);
        let play = self.in_play.step(&self.config.strategy.restart, command, ours, self.play_ball());
        let plans = self.plan(game, play.restart, seen.then_some(&trajectory));
        for i in 0..self.world.ours.len() {
            let r = self.world.ours[i];
            let Some(slot) = self.slot(r.id).copied() else {
                self.output.note(Note::RobotDropped { id: r.id });
                continue;
            };
            let planned = plans.iter().find(|p| p.id == r.id);
            let slot = planned.map_or(slot, |p| RobotSlot { task: p.task, ..slot });
            let report = planned.is_none();
            if let Some(s) = self.slot(r.id) {
                s.seen_s = now;
            }
            let action = match command {
                GameCommand::Halt => Action::STILL,
                // Play is on (or our restart taken): the robots play. Otherwise (play stopped, a
                // restart being prepared, or theirs taken and the ball not yet in play) robots
                // may move but must not play the ball.
                _ if play.kicks => self.act(&r, slot, seen.then_some(&trajectory), report),
                _ => Action { kick: None, ..self.act(&r, slot, seen.then_some(&trajectory), report) },
            };
            let w = motion::limit(&self.config.motion, action.wheels, slot.last, dt);
            let w = if command == GameCommand::Halt { WheelSpeeds { left: 0.0, right: 0.0 } } else { w };
            // A non-finite number anywhere upstream (the world model, a configuration) never
            // becomes a command: the robot is stopped and the tick says so.
            let (w, kick) = finite_command(w, action.kick).unwrap_or_else(|| {
                self.output.note(Note::CommandRefused { id: r.id });
                (WheelSpeeds { left: 0.0, right: 0.0 }, None)
            });
            if !self.output.commands.push(WheelCommand::new(r.id, w.left, w.right, kick)) {
                self.output.note(Note::RobotDropped { id: r.id });
                continue;
            }
            if let Some(s) = self.slot(r.id) {
                s.last = w;
                s.reversing = facing::leads_with_back(s.reversing, w);
            }
        }
        self.trajectory = trajectory;
        let sent = self.output.commands;
        self.world.record_commands(sent.commands().iter().map(|c| (c.robot_id, c.left_m_s, c.right_m_s)));
        &self.output
    }

    /// The strategy's plan for the robots it plays (those given no task), when a variant plays
    /// and the ball is seen.
    fn plan(&mut self, game: &GameState, restart: Restart, trajectory: Option<&Trajectory>) -> Plans {
        let c = &self.config;
        let (Some(ball), false) = (self.play_ball(), c.strategy.variant == Variant::None) else {
            return Plans::new();
        };
        let ours: heapless::Vec<RobotBelief, MAX_ROBOTS> = self
            .world
            .ours
            .iter()
            .filter(|r| self.slots.iter().find(|s| s.id == r.id).is_none_or(|s| !s.assigned))
            .take(MAX_ROBOTS)
            .copied()
            .collect();
        let mut pinned: heapless::Vec<(u8, Role), MAX_ROBOTS> =
            self.slots.iter().filter_map(|s| s.pinned.map(|r| (s.id, r))).collect();
        // The goalkeeper the referee names (the SSL game controller does) keeps goal, unless a
        // role is pinned already.
        if let Some(g) = game.goalkeeper(c.team)
            && ours.iter().any(|r| r.id == g)
            && !pinned.iter().any(|&(id, role)| id == g || role == Role::Goalkeeper)
        {
            let _ = pinned.push((g, Role::Goalkeeper));
        }
        let (yellow, blue) = (i32::from(game.goals_yellow), i32::from(game.goals_blue));
        let score_diff = if c.team == TeamColor::Yellow { yellow - blue } else { blue - yellow };
        let scene = Scene {
            ball,
            ball_velocity: if self.world.ball.is_some() { self.world.ball_velocity } else { Vec2::ZERO },
            trajectory,
            ours: &ours,
            theirs: &self.world.theirs,
            field: &c.field,
            robot: &c.robot,
            motion: &c.motion,
            ball_radius_m: c.world.ball.radius_m,
            score_diff,
        };
        self.team.plan(&c.strategy, &scene, &pinned, restart)
    }

    /// The ball the robots play: the world model's, or where it was last seen within
    /// [`StrategyConfig::ball_memory_s`] (a ball hidden under a robot is still there; a robot
    /// told to shoot it must not stop dead beside it).
    fn play_ball(&self) -> Option<Vec2> {
        let memory = f64::from(self.config.strategy.ball_memory_s);
        self.world
            .ball
            .or_else(|| self.last_ball.filter(|(_, t)| self.world.now_s - t <= memory).map(|(b, _)| b))
    }

    /// Every robot but `id`, as obstacles. `contest`: the robot is going for the ball, so
    /// opponents are kept off only as far as bodies touching (and not slowed near): a ball an
    /// opponent is at must still be won; and so are teammates within [`CONTEST_NEAR_BALL_M`] of
    /// the ball: one standing by the place behind the ball must not keep the shooter from it (a
    /// defender covering there kept one circling for a whole match). Teammates further off are
    /// steered round as always. On a task `given` to the robot (by [`Brain::set_task`]) every
    /// robot is one it never drives into (the touch guard); the strategy's robots defend body to
    /// body (kept off every robot by the guard, the team's margin over cmu97 on the tuning seeds
    /// read +0.46 goals a match against +0.86).
    fn obstacles(&self, id: u8, contest: bool, given: bool) -> heapless::Vec<Obstacle, MAX_OBSTACLES> {
        let radius = 2.0 * self.config.robot.radius_m() + self.config.motion.obstacle_clearance_m;
        let touching = 2.0 * self.config.robot.half_size_m;
        let near_ball = |p: Vec2| self.world.ball.is_some_and(|b| (b - p).length() < CONTEST_NEAR_BALL_M);
        let ours = self.world.ours.iter().filter(|o| o.id != id).map(|o| {
            if contest && near_ball(o.position) {
                Obstacle { centre: o.position, radius: touching, slow_near: false, untouchable: false }
            } else {
                Obstacle { centre: o.position, radius, slow_near: true, untouchable: given }
            }
        });
        let theirs = self.world.theirs.iter().map(|&centre| {
            if contest {
                Obstacle { centre, radius: touching, slow_near: false, untouchable: false }
            } else {
                Obstacle { centre, radius, slow_near: true, untouchable: given }
            }
        });
        ours.chain(theirs)
            // More robots than the list holds: the nearest ones in the list come first anyway
            // in a real match (ten robots); the rest are not steered round.
            .take(MAX_OBSTACLES - 1)
            .collect()
    }

    /// What the skills say robot `r` with state `slot` does this tick.
    /// `report`: whether its goto's moved targets are reported (not for the strategy's, which
    /// move every tick).
    fn act(
        &mut self,
        r: &RobotBelief,
        slot: RobotSlot,
        trajectory: Option<&Trajectory>,
        report: bool,
    ) -> Action {
        let c = &self.config;
        let reversing = slot.reversing;
        // Steered on the heading the robot will have when this command has taken hold (the radio,
        // then the motors' lag): a robot turning fast is steered on where it is going, not
        // where it was (the wheels cannot reverse a turn sooner).
        let lead = c.world.latency.command_latency_s as f32 + c.robot.motor_time_constant_s;
        let led = r.turn_rate.signum() * (r.turn_rate.abs() - c.motion.lead_above_rad_s).max(0.0);
        let pose = Pose { position: r.position, heading: wrap(r.heading + led * lead), reversing };
        // A robot going for the ball, and the goalkeeper (opponents crowd our goal mouth: kept
        // off by a robot's clearance it froze short of its post while they walked the ball
        // in), keep off others only as far as bodies touching.
        let keeper = !slot.assigned && self.team.role(r.id) == Some(Role::Goalkeeper);
        let contest = !report
            && ((keeper && c.strategy.goalkeeper.contests_opponents)
                || matches!(slot.task, Task::Shoot { .. }));
        let mut obstacles = self.obstacles(r.id, contest, slot.assigned);
        let ball = self.play_ball();
        // The teammates a kick must not hit: all but this robot and the one a shot is aimed at
        // (a pass's receiver).
        let aimed_at = match slot.task {
            Task::Shoot { target } => Some(target),
            _ => None,
        };
        let mates: heapless::Vec<Vec2, MAX_ROBOTS> = self
            .world
            .ours
            .iter()
            .filter(|o| o.id != r.id)
            .map(|o| o.position)
            .filter(|&p| aimed_at.is_none_or(|t| (p - t).length() >= c.robot.radius_m()))
            .take(MAX_ROBOTS)
            .collect();
        let cx = Context {
            motion: &c.motion,
            robot: &c.robot,
            half_extent: Vec2::new(c.field.half_length(), c.field.half_width()),
            ball_radius_m: c.world.ball.radius_m,
            command_latency_s: c.world.latency.command_latency_s as f32,
            field: &c.field,
            ball: &c.world.ball,
            mates: &mates,
            opponents: &self.world.theirs,
        };
        // A cover is a goto that keeps off the ball from its upfield side (never pushing it
        // towards our goal); already within a corner's reach of it there, it backs straight off
        // (turning out of the ball's circle, a cover swept it into our goal with a corner).
        let mut backing = None;
        let task = match slot.task {
            Task::Cover { target, heading } => {
                if let Some(b) = ball
                    && r.position.x > b.x
                {
                    // Kept a corner's reach off: turning on the spot beside it never sweeps it.
                    let _ = obstacles.push(skills::shoot::ball_obstacle(&cx, &c.skills.shoot, b));
                    // (Backing off, it is still kept from driving into an untouchable robot.)
                    backing = skills::shoot::back_off(&cx, &c.skills.shoot, pose, b)
                        .map(|w| motion::touch_guard(&c.motion, &c.robot, pose, w, &obstacles));
                }
                Task::Goto { target, heading }
            }
            t => t,
        };
        let skills = c.skills;
        let mut goto_state = None;
        let (action, t_star, task, note) = match task {
            // (A cover was turned into its goto above.)
            Task::Stop | Task::Cover { .. } => (Action::STILL, slot.t_star, slot.task, None),
            Task::Press { toward } => {
                (skills::press::press(&cx, &skills.press, pose, toward), slot.t_star, slot.task, None)
            }
            Task::Goto { target, heading } if !(target.is_finite() && heading.is_finite()) => {
                (Action::STILL, slot.t_star, Task::Stop, Some(Note::TaskRefused { id: r.id }))
            }
            Task::Goto { target, heading } => {
                // The task keeps the target asked for; where the robot can stand is worked out
                // from it afresh each tick (so a blocked target is moved once, not walked on),
                // and reported when it first differs or moves again.
                let used = skills::goto::reachable(&cx, &skills.goto, target, heading, &obstacles);
                let moved =
                    used != target && slot.adjusted_to.is_none_or(|a| (a - used).length() > ADJUST_REPORT_M);
                let note =
                    (moved && report).then_some(Note::TargetAdjusted { id: r.id, requested: target, used });
                let (action, holding) = skills::goto::goto(
                    &cx,
                    &skills.goto,
                    pose,
                    used,
                    heading,
                    &obstacles,
                    ball,
                    // (A pose given by `set_task` is settled at; the strategy's move every
                    // tick, and a robot of the strategy's keeps its last one while the ball is
                    // hidden.)
                    if slot.assigned {
                        Settle::Pose
                    } else if keeper {
                        Settle::Heading
                    } else {
                        Settle::Free
                    },
                    slot.holding,
                );
                let adjusted = if used == target {
                    None
                } else if moved {
                    Some(used)
                } else {
                    slot.adjusted_to
                };
                goto_state = Some((holding, adjusted));
                (action, slot.t_star, slot.task, note)
            }
            Task::ChaseBall | Task::Intercept => match trajectory {
                Some(traj) => {
                    let goal = skills::intercept::interception(&cx, &skills.intercept, traj, pose);
                    let now = self.world.now_s;
                    let note = goal.arrive_in_s.and_then(|t_star_s| {
                        let meet = now + f64::from(t_star_s);
                        let threshold = f64::from(skills.intercept.replan_threshold_s);
                        let new = slot.planned_meet_s.is_none_or(|m| (meet - m).abs() > threshold);
                        new.then_some(Note::InterceptPlanned {
                            id: r.id,
                            t_s: now,
                            t_star_s,
                            point: goal.target,
                        })
                    });
                    (
                        Action::drive(cx.drive(pose, &goal, &obstacles)),
                        goal.arrive_in_s.or(slot.t_star),
                        slot.task,
                        note,
                    )
                }
                None => (Action::STILL, slot.t_star, slot.task, None),
            },
            Task::Shoot { target } if !target.is_finite() => {
                (Action::STILL, slot.t_star, Task::Stop, Some(Note::TaskRefused { id: r.id }))
            }
            Task::Shoot { target } => match ball {
                Some(ball) => (
                    {
                        let near = skills.shoot.pressed_within_m;
                        let pressed = self.world.theirs.iter().any(|o| (*o - ball).length() < near);
                        // A moving ball is met where the robot can get to it (section 2.3).
                        let moving = !report
                            && self.world.ball.is_some()
                            && self.world.ball_velocity.length() > skills.shoot.meet_above_m_s;
                        let meet = match trajectory {
                            Some(traj) if moving => {
                                skills::intercept::interception(&cx, &skills.intercept, traj, pose)
                                    .arrive_in_s
                                    .map_or(ball, |t| traj.at(f64::from(t)).position)
                            }
                            _ => ball,
                        };
                        let shot = skills::shoot::Shot {
                            pose,
                            heading_now: r.heading,
                            turn_rate: r.turn_rate,
                            speed: r.velocity.dot(Vec2::new(r.heading.cos(), r.heading.sin())),
                            ball,
                            meet,
                            target,
                            pressed,
                        };
                        skills::shoot::shoot(&cx, &skills.shoot, &shot, obstacles)
                    },
                    slot.t_star,
                    slot.task,
                    None,
                ),
                None => (Action::STILL, slot.t_star, slot.task, None),
            },
        };
        let action = backing.map_or(action, Action::drive);
        // The strategy's robots kick a ball that comes onto their kicker whatever they are doing,
        // when the kick is safe.
        let action = match (action.kick, ball) {
            (None, Some(b)) if !report && task != Task::Stop => {
                let now = Pose { heading: r.heading, ..pose };
                Action { kick: skills::shoot::snap_kick(&cx, &skills.shoot, now, r.turn_rate, b), ..action }
            }
            _ => action,
        };
        if let Some(n) = note {
            self.output.note(n);
        }
        if let Some(s) = self.slot(r.id) {
            s.task = task;
            s.t_star = t_star;
            (s.holding, s.adjusted_to) = goto_state.unwrap_or((false, None));
            if let Some(Note::InterceptPlanned { t_s, t_star_s, .. }) = note {
                s.planned_meet_s = Some(t_s + f64::from(t_star_s));
            }
        }
        action
    }
}

#[cfg(test)]
mod tests {
    use proto::msg::RobotDetection;

    use super::*;

    fn frame(t: f64) -> DetectionFrame {
        let mut f = DetectionFrame::empty(0, t);
        f.push_robot(RobotDetection::new(TeamColor::Yellow, -0.5, 0.0, Some(0), Some(0.0)));
        f.set_ball(proto::msg::BallDetection { x_m: 0.5, y_m: 0.0, confidence: 1.0 });
        f
    }

    /// A brain without a strategy: every robot chases the ball.
    fn chasing() -> Brain {
        let mut c = BrainConfig::default();
        c.strategy.variant = Variant::None;
        Brain::new(c)
    }

    fn run(brain: &mut Brain, game: &GameState, ticks: u32) -> TickOutput {
        for i in 0..ticks {
            brain.tick(&frame(f64::from(i) / 60.0), game);
        }
        brain.output().clone()
    }

    #[test]
    fn the_goalkeeper_the_referee_names_keeps_goal() {
        // Five of ours spread over the field; the one the referee names, far upfield, keeps goal.
        let frame = |t: f64| {
            let mut f = DetectionFrame::empty(0, t);
            for id in 0..5u8 {
                let x = -1.1 + 0.5 * f32::from(id);
                f.push_robot(RobotDetection::new(TeamColor::Yellow, x, 0.3, Some(id), Some(0.0)));
            }
            f.set_ball(proto::msg::BallDetection { x_m: 0.2, y_m: -0.2, confidence: 1.0 });
            f
        };
        let named = |g: u8| {
            let mut b = Brain::default();
            let game = GameState { goalkeeper_yellow: g, ..GameState::RUNNING };
            for i in 0..30 {
                b.tick(&frame(f64::from(i) / 60.0), &game);
            }
            b.team().roles().filter(|(_, r)| *r == Role::Goalkeeper).map(|(id, _)| id).collect::<Vec<_>>()
        };
        let unnamed = named(GameState::NO_GOALKEEPER);
        assert!(unnamed.len() == 1 && unnamed[0] != 4, "unnamed: one near our goal, by T-hat: {unnamed:?}");
        assert_eq!(named(4), vec![4], "named: that one, wherever it is");
        assert_eq!(named(9), unnamed, "an id we do not have changes nothing");
    }

    #[test]
    fn a_cover_by_the_ball_on_its_upfield_side_backs_straight_off_without_turning() {
        // Our robot facing up the field (+x, which we attack), the ball 9 cm behind it, on the
        // side of our goal; its cover target far up the field behind the ball's circle: turning
        // out of the circle would sweep the ball towards our goal with a corner.
        let frame = |t: f64| {
            let mut f = DetectionFrame::empty(0, t);
            f.push_robot(RobotDetection::new(TeamColor::Yellow, 0.0, 0.0, Some(0), Some(0.3)));
            f.set_ball(proto::msg::BallDetection { x_m: -0.09, y_m: 0.02, confidence: 1.0 });
            f
        };
        let mut b = Brain::default();
        assert!(b.set_task(0, Task::Cover { target: Vec2::new(0.8, -0.5), heading: 0.0 }));
        let mut c = None;
        for i in 0..10 {
            c = Some(b.tick(&frame(f64::from(i) / 60.0), &GameState::RUNNING).commands.commands()[0]);
        }
        let c = c.expect("ticks");
        assert!(c.left_m_s > 0.05 && (c.left_m_s - c.right_m_s).abs() < 1e-3, "straight on, away: {c:?}");
    }

    #[test]
    fn a_robot_told_to_shoot_goes_on_for_a_ball_the_camera_loses() {
        let mut b = Brain::default();
        assert!(b.set_task(0, Task::Shoot { target: Vec2::new(1.37, 0.0) }));
        run(&mut b, &GameState::RUNNING, 20);
        // Hidden (under a robot, say) for a second, twice the filter's `lost_after_s`.
        let mut out = None;
        for i in 20..80 {
            let mut f = frame(f64::from(i) / 60.0);
            f.ball_seen = 0;
            out = Some(b.tick(&f, &GameState::RUNNING).clone());
        }
        assert!(b.world().ball.is_none(), "the filter still sees it");
        let c = out.expect("ticks").commands.commands()[0];
        assert!(c.left_m_s.abs() + c.right_m_s.abs() > 0.1, "stopped dead: {c:?}");
    }

    #[test]
    fn running_chases_and_halt_stops_every_wheel() {
        let mut b = Brain::default();
        let out = run(&mut b, &GameState::RUNNING, 20);
        let c = out.commands.commands()[0];
        assert!(c.left_m_s > 0.1 && c.right_m_s > 0.1, "drives at the ball: {c:?}");
        let out = run(&mut b, &GameState::new(GameCommand::Halt, 1.0), 1);
        let c = out.commands.commands()[0];
        assert_eq!((c.left_m_s, c.right_m_s, c.kick()), (0.0, 0.0, None));
    }

    #[test]
    fn a_source_that_starts_its_clock_again_restarts_the_world_model_with_a_note() {
        let mut b = chasing();
        // An hour of frames, then a vision process started again: its frames from 0 s.
        for i in 0..10 {
            b.tick(&frame(3600.0 + f64::from(i) / 60.0), &GameState::RUNNING);
        }
        // The first frame of the new clock without the ball (hidden): nothing of the old
        // clock's is kept, no ball remembered from the new clock's future.
        let mut hidden = DetectionFrame::empty(0, 0.5);
        hidden.push_robot(RobotDetection::new(TeamColor::Yellow, -0.5, 0.0, Some(0), Some(0.0)));
        let out = b.tick(&hidden, &GameState::RUNNING).clone();
        assert!(
            out.notes.iter().any(|n| matches!(n, Note::ClockRestarted { to_s, .. } if *to_s == 0.5)),
            "{out:?}"
        );
        assert_eq!(b.last_ball, None, "a ball of the old clock's");
        assert_eq!(b.play_ball(), None);
        // The new frames are taken, not ignored as older than the old present.
        let out = run(&mut b, &GameState::RUNNING, 20);
        assert!(b.world().now_s < 1.0, "{}", b.world().now_s);
        let c = out.commands.commands()[0];
        assert!(c.left_m_s > 0.1 && c.right_m_s > 0.1, "drives at the ball again: {c:?}");
        // A frame a little late (within the limit) is no restart.
        let out = b.tick(&frame(0.2), &GameState::RUNNING).clone();
        assert!(!out.notes.iter().any(|n| matches!(n, Note::ClockRestarted { .. })), "{out:?}");
    }

    #[test]
    fn a_bad_frame_or_game_state_is_refused_with_a_note() {
        let mut b = Brain::default();
        run(&mut b, &GameState::RUNNING, 5);
        for t in [f64::NAN, f64::INFINITY] {
            let out = b.tick(&frame(t), &GameState::RUNNING);
            assert_eq!(out.commands.count, 0);
            assert!(
                matches!(out.notes.as_slice(), [Note::FrameRefused { error: MsgError::BadTime(_) }]),
                "{out:?}"
            );
        }
        let bad = GameState { command: 42, ..GameState::RUNNING };
        let out = b.tick(&frame(0.2), &bad).clone();
        assert_eq!(out.notes.as_slice(), &[Note::GameStateRefused { error: MsgError::Command(42) }]);
        let c = out.commands.commands()[0];
        assert_eq!((c.left_m_s, c.right_m_s), (0.0, 0.0), "halts on a game state it cannot read");
    }

    #[test]
    fn the_game_state_says_which_goal_we_attack() {
        // Yellow attacking -x: the ball at field x = +0.5 is at brain x = -0.5.
        let mut b = Brain::default();
        run(&mut b, &GameState::new(GameCommand::Running, -1.0), 3);
        let ball = b.world().ball.expect("ball seen");
        assert!((ball.x + 0.5).abs() < 0.05, "{ball:?}");
        // Blue, with yellow attacking -x, attacks +x: the brain's frame is the field's.
        let mut b = Brain::new(BrainConfig { team: TeamColor::Blue, ..BrainConfig::default() });
        run(&mut b, &GameState::new(GameCommand::Running, -1.0), 3);
        let ball = b.world().ball.expect("ball seen");
        assert!((ball.x - 0.5).abs() < 0.05, "{ball:?}");
        // And with yellow attacking +x, blue attacks -x.
        let mut b = Brain::new(BrainConfig { team: TeamColor::Blue, ..BrainConfig::default() });
        run(&mut b, &GameState::RUNNING, 3);
        let ball = b.world().ball.expect("ball seen");
        assert!((ball.x + 0.5).abs() < 0.05, "{ball:?}");
    }

    #[test]
    fn an_intercept_reports_its_plan_once_and_again_only_when_it_moves() {
        let mut b = chasing();
        let mut plans = Vec::new();
        for i in 0..60 {
            let out = b.tick(&frame(f64::from(i) / 60.0), &GameState::RUNNING);
            plans.extend(out.notes.iter().filter_map(|n| match *n {
                Note::InterceptPlanned { id: 0, t_s, t_star_s, .. } => Some(t_s + f64::from(t_star_s)),
                _ => None,
            }));
        }
        assert!(!plans.is_empty(), "no plan reported");
        assert!(plans.len() < 10, "a plan every tick: {plans:?}");
        // Each new plan meets the ball more than the threshold away from the one before.
        let threshold = f64::from(b.config().skills.intercept.replan_threshold_s);
        assert!(plans.windows(2).all(|w| (w[1] - w[0]).abs() > threshold), "{plans:?}");
    }

    #[test]
    fn under_stop_robots_move_but_never_kick() {
        let mut b = Brain::default();
        // Robot 0 right behind the ball, facing it: shooting, it would kick at once.
        let mut f = DetectionFrame::empty(0, 0.0);
        f.push_robot(RobotDetection::new(TeamColor::Yellow, 0.40, 0.0, Some(0), Some(0.0)));
        f.set_ball(proto::msg::BallDetection {
            x_m: 0.40 + RobotModel::CMUNITED99.half_size_m + crate::geom::BallModel::GOLF.radius_m + 0.002,
            y_m: 0.0,
            confidence: 1.0,
        });
        assert!(b.set_task(0, Task::Shoot { target: Vec2::new(1.37, 0.0) }));
        fn kicks(b: &mut Brain, mut f: DetectionFrame, game: GameState) -> usize {
            let mut n = 0;
            let t0 = b.world().now_s;
            for i in 1..=10 {
                f.t_capture_s = t0 + f64::from(i) / 60.0;
                n += usize::from(b.tick(&f, &game).commands.commands().iter().any(|c| c.kick().is_some()));
            }
            n
        }
        assert!(kicks(&mut b.clone(), f, GameState::RUNNING) > 0, "the set-up kicks in play");
        assert_eq!(kicks(&mut b, f, GameState::new(GameCommand::Stop, 1.0)), 0);
        // A free kick after the stop (the game controller's direct free kick): theirs, and the
        // ball has not moved, still no kick; ours, at once.
        let theirs = GameState::RUNNING.for_team(TeamColor::Blue);
        assert_eq!(kicks(&mut b.clone(), f, theirs), 0, "their free kick");
        assert!(kicks(&mut b.clone(), f, GameState::RUNNING.for_team(TeamColor::Yellow)) > 0, "ours");
        // Their kickoff taken: held as well.
        kicks(&mut b, f, GameState::new(GameCommand::Kickoff, 1.0).for_team(TeamColor::Blue));
        assert_eq!(kicks(&mut b, f, theirs), 0, "their kickoff");
    }

    #[test]
    fn the_configuration_round_trips_through_toml_and_refuses_unknown_keys() {
        let c = BrainConfig::default();
        let text = c.to_toml().expect("toml");
        assert_eq!(BrainConfig::from_toml(&text), Ok(c));
        // A VSS robot: only the size given; every other key keeps its default.
        let partial =
            BrainConfig::from_toml("team = \"blue\"\n[robot]\nhalf_size_m = 0.0375\n[field]\nlength = 1.5\n")
                .expect("partial");
        assert_eq!(partial.team, TeamColor::Blue);
        assert_eq!(partial.robot, RobotModel { half_size_m: 0.0375, ..RobotModel::CMUNITED99 });
        assert_eq!(partial.field, FieldGeometry { length: 1.5, ..FieldGeometry::ROBOCUP99 });
        assert_eq!(partial.motion, MotionConfig::default());
        let e = BrainConfig::from_toml("[motion]\nmax_speed = 2.0\n").expect_err("unknown key");
        assert!(e.to_string().contains("max_speed"), "{e}");
        let e = BrainConfig::from_toml("[field]\nlength = -1.0\nwidth = 1.0\ngoal_width = 0.4\ngoal_depth = 0.1\nwall_thickness = 0.05\n")
            .expect_err("impossible field");
        assert!(e.to_string().contains("field.length"), "{e}");
    }

    #[test]
    fn a_non_finite_command_is_stopped() {
        let w = WheelSpeeds { left: 0.4, right: 0.5 };
        assert_eq!(finite_command(w, Some(1.0)), Some((w, Some(1.0))));
        for bad in
            [WheelSpeeds { left: f32::NAN, right: 0.5 }, WheelSpeeds { left: 0.1, right: f32::INFINITY }]
        {
            assert_eq!(finite_command(bad, None), None);
        }
        assert_eq!(finite_command(w, Some(f32::NAN)), None);
    }

    #[test]
    fn a_configuration_with_a_non_finite_number_is_refused_by_name() {
        let e = BrainConfig::from_toml("[motion]\nmax_speed_m_s = nan\n").expect_err("nan");
        assert!(e.to_string().contains("motion.max_speed_m_s"), "{e}");
        let e = BrainConfig::from_toml("[strategy.spar]\nw_ball = inf\n").expect_err("inf");
        assert!(e.to_string().contains("strategy.spar.w_ball"), "{e}");
    }

    #[test]
    fn more_robots_than_the_brain_holds_are_dropped_with_a_note() {
        let mut b = Brain::default();
        for id in 0..MAX_ROBOTS as u8 {
            assert!(b.set_task(id, Task::Stop));
        }
        assert!(!b.set_task(200, Task::Stop));
        let mut f = frame(0.0);
        f.push_robot(RobotDetection::new(TeamColor::Yellow, 0.5, 0.5, Some(201), Some(0.0)));
        let out = b.tick(&f, &GameState::RUNNING);
        assert!(out.notes.contains(&Note::RobotDropped { id: 201 }), "{out:?}");
        assert_eq!(out.commands.count, 1, "robot 0 still gets its command");
    }
}
