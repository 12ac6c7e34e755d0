//! Closing the loop on the simulator, as one instance of [`crate::runtime::cycle`]: the sim's
//! camera frames (or our vision over its rendered pixels) go into the brain, the brain's
//! commands go through the packer into the sim's radio ([`SimRadio`], a
//! [`CommandSink`]), and each simulated robot's firmware decodes them. The opponent team and
//! the referee, when there are any, play their part; the referee's state reaches the brain as
//! its [`GameState`].
//!
//! Sim-only helpers live beside it: seeded motion [`trials`] and [`ball_trials`], the run
//! [`summary`], the default match ([`demo`]).

pub mod ball_trials;
pub mod demo;
pub mod sim_server;
pub mod summary;
pub mod tournament;
pub mod trials;
pub mod umpire;

use proto::msg::{CommandSet, GameCommand, GameState, TeamColor};
use sim::{
    GameEvent, Opponent, OpponentTeam, Referee, RefereeConfig, Scenario, Setup, Sim, SimConfig, SimEvent,
    TaskSpec,
};

use crate::{
    Brain, BrainConfig,
    brain::{Note, Task},
    geom::{AttackFrame, Vec2, wrap},
    io::{
        camera::{FrameSource, SourceError},
        radio::CommandPacker,
        sink::{CommandSink, SinkError, SinkReport},
    },
    runtime,
    strategy::{Variant, roles::Role},
    vision::{ColorCalibration, OwnedFrame, PixelFormat, Vision, VisionConfig, lut::SIM_CALIBRATION},
};

/// The simulator's radio as a command sink: each tick's commands packed into one proto frame
/// and sent on our team's channel.
#[derive(Debug)]
pub struct SimRadio<'a> {
    /// The field.
    pub sim: &'a mut Sim,
    /// Our team (its channel).
    pub team: TeamColor,
    /// The packer, which numbers the frames across ticks.
    pub packer: &'a mut CommandPacker,
}

impl CommandSink for SimRadio<'_> {
    fn send(&mut self, commands: &CommandSet) -> Result<SinkReport, SinkError> {
        let packed = self.packer.pack(commands);
        self.sim.send_radio(self.team, &packed.bytes);
        Ok(SinkReport { rejected: packed.rejected, ..SinkReport::default() })
    }
}

/// The simulator's rendered frames as a camera source: the frame that reached the host during
/// the last step, if any.
impl FrameSource for Sim {
    fn next_frame(&mut self) -> Result<Option<OwnedFrame>, SourceError> {
        Ok(self.take_rendered().map(|f| OwnedFrame {
            format: PixelFormat::Yuyv,
            width: f.width,
            height: f.height,
            data: f.yuyv,
            t_capture_s: f.t_capture_s,
        }))
    }
}

/// A goto counts as arrived within this distance of its target, m.
pub const ARRIVED_WITHIN_M: f32 = 0.02;
/// … and this angle of its heading, rad (10°).
pub const ARRIVED_WITHIN_RAD: f32 = 10.0 * core::f32::consts::PI / 180.0;

/// What happened in a run, in the order it happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// On the field (touches, kicks).
    Field(SimEvent),
    /// Called by the referee, or a goal seen in a scenario without one.
    Game(GameEvent),
    /// Something the brain reports about a task (a target moved to a reachable one, a task
    /// refused).
    Brain(Note),
    /// A goto task's pose was reached (within [`ARRIVED_WITHIN_M`] and [`ARRIVED_WITHIN_RAD`]).
    Arrived {
        /// Our robot.
        id: u8,
        /// Sim time, s.
        t: f64,
    },
    /// With [`SimLoop::with_trace`]: the brain's ball after a tick, beside the true ball.
    BallEstimate(BallTrace),
    /// A shot, pass or save, as the [`umpire`] reads them.
    Play(umpire::Play),
}

/// The other team on the field.
#[derive(Debug)]
enum Rival {
    /// One of the simulator's teams.
    Sim(OpponentTeam),
    /// A brain of ours (another variant, say), over its own radio channel.
    Brain { brain: Box<Brain>, packer: CommandPacker },
}

/// The game of a simulated match: normal play, halted once it is `finished`, yellow attacking
/// the goal at `yellow_sign` · x > 0, the goals of yellow and blue.
pub fn game_state(finished: bool, yellow_sign: f32, [yellow, blue]: [u32; 2]) -> GameState {
    let command = if finished { GameCommand::Halt } else { GameCommand::Running };
    let goals = |n: u32| u16::try_from(n).unwrap_or(u16::MAX);
    GameState { goals_yellow: goals(yellow), goals_blue: goals(blue), ..GameState::new(command, yellow_sign) }
}

/// The brain's ball estimate at one tick and the simulator's true ball then, in the field
/// frame (m, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallTrace {
    /// Sim time of the tick, s.
    pub t: f64,
    /// The time the estimate is for: the frame's capture time plus the vision latency, s.
    pub t_estimate: f64,
    /// Whether the brain sees the ball (the estimate is `None` otherwise).
    pub estimate: Option<(Vec2, Vec2)>,
    /// The true ball at the tick: position and velocity.
    pub truth: (Vec2, Vec2),
}

/// A simulated field with our brain in the loop, and optionally an opponent and a referee.
#[derive(Debug)]
pub struct SimLoop {
    /// The simulated field.
    pub sim: Sim,
    /// Our brain.
    pub brain: Brain,
    /// The referee, when the run is a match.
    pub referee: Option<Referee>,
    rival: Option<Rival>,
    umpire: umpire::Umpire,
    /// For each goal in order: the robot that touched the ball last before it.
    pub goal_touches: Vec<Option<(TeamColor, u8)>>,
    packer: CommandPacker,
    team: TeamColor,
    vision: Option<Vision>,
    goals: [u32; 2],
    ball_in_goal: bool,
    arrived: Vec<u8>,
    /// Everything that happened.
    pub events: Vec<Event>,
    /// Camera frames the brain has taken.
    pub frames: u64,
    /// The latest tick's input to our brain: its detection frame (field frame), arrival time
    /// and game state.
    pub last_input: Option<runtime::TickInput>,
    /// Commands dropped by the packer (non-finite numbers).
    pub rejected_commands: u64,
    trace: bool,
}

impl SimLoop {
    /// A loop with `brain` playing `config.team` on a field set up as `setup`, nobody else.
    /// The brain plays on the simulator's field with the simulator's robots and ball: their
    /// geometry replaces `config.field`, `config.robot` and the ball filter's radius.
    pub fn new(sim_config: SimConfig, setup: &Setup, config: BrainConfig) -> Self {
        let mut config = BrainConfig { field: sim_config.field, robot: sim_config.robot.model, ..config };
        config.world.ball.radius_m = sim_config.ball.radius;
        Self {
            sim: Sim::new(sim_config, setup),
            brain: Brain::new(config),
            referee: None,
            rival: None,
            umpire: umpire::Umpire::default(),
            goal_touches: Vec::new(),
            packer: CommandPacker::new(config.team as u8),
            team: config.team,
            vision: None,
            goals: [0, 0],
            ball_in_goal: false,
            arrived: Vec::new(),
            events: Vec::new(),
            frames: 0,
            last_input: None,
            rejected_commands: 0,
            trace: false,
        }
    }

    /// Adds an opponent team, playing the other colour.
    pub fn with_opponent(mut self, kind: Opponent) -> Self {
        let c = self.sim.config();
        self.rival = Some(Rival::Sim(OpponentTeam::new(kind, self.team.opponent(), c.field, c.robot.model)));
        self
    }

    /// Adds a brain of ours as the other team, playing the other colour with `config` (on the
    /// simulator's field and robots, like ours).
    pub fn with_rival_brain(mut self, config: BrainConfig) -> Self {
        let c = self.sim.config();
        let team = self.team.opponent();
        let mut config = BrainConfig { team, field: c.field, robot: c.robot.model, ..config };
        config.world.ball.radius_m = c.ball.radius;
        self.rival = Some(Rival::Brain {
            brain: Box::new(Brain::new(config)),
            packer: CommandPacker::new(team as u8),
        });
        self
    }

    /// The team colour our brain plays.
    pub fn team(&self) -> TeamColor {
        self.team
    }

    /// Records the brain's ball at every tick, beside the truth, as [`Event::BallEstimate`].
    pub fn with_trace(mut self) -> Self {
        self.trace = true;
        self
    }

    /// Plays under a referee, from a kickoff.
    pub fn with_referee(mut self, config: RefereeConfig) -> Self {
        let mut r = Referee::new(config);
        let kickoff = r.kickoff(&mut self.sim);
        self.events.push(Event::Game(kickoff));
        self.referee = Some(r);
        self
    }

    /// Our brain sees through the pixel pipeline: the simulator renders camera frames through
    /// `render`'s camera and our vision turns them into detections (the opponent team still
    /// plays on the simulator's detections).
    pub fn with_pixel_vision(mut self, render: sim::render::RenderConfig) -> Self {
        let field = self.sim.config().field;
        let render = sim::render::RenderConfig { patterned_team: self.team, ..render };
        self.sim.enable_rendering(sim::render::Renderer::new(render, &field));
        // The built-in calibration matches the renderer's palette, so this cannot fail.
        let colors = ColorCalibration::parse(SIM_CALIBRATION).ok();
        let c = self.sim.config();
        let config = VisionConfig {
            our_team: self.team,
            robot_height_m: c.robot.model.height_m,
            ball_radius_m: c.ball.radius,
            ..VisionConfig::default()
        };
        self.vision = colors.and_then(|c| Vision::new(config, &c, render.camera).ok());
        self
    }

    /// The frame our brain takes this step: the simulator's detections, or, when seeing through
    /// pixels, what our vision makes of the rendered frame that arrived.
    fn our_frame(
        &mut self,
        detections: Option<proto::msg::DetectionFrame>,
    ) -> Option<proto::msg::DetectionFrame> {
        let Some(vision) = &mut self.vision else { return detections };
        let frame = self.sim.next_frame().ok().flatten()?;
        // A frame the vision cannot take gives the brain no tick (as a camera's would).
        crate::io::source::detect(vision, &frame, self.frames as u32).ok()
    }

    /// A loop set up as a scenario says: its strategy plays our robots without a task (none:
    /// they chase the ball), with its roles pinned.
    ///
    /// # Errors
    /// An unknown strategy or role name, named.
    pub fn from_scenario(s: &Scenario, brain: BrainConfig) -> Result<Self, String> {
        let mut brain = brain;
        brain.strategy.variant = match s.strategy.as_deref() {
            None => Variant::None,
            Some(name) => Variant::from_name(name).ok_or_else(|| {
                let names: Vec<&str> = Variant::NAMES.iter().map(|(n, _)| *n).collect();
                format!("strategy = \"{name}\": expected one of {names:?}")
            })?,
        };
        let mut lp = Self::new(s.config, &s.setup, BrainConfig { team: s.our_team, ..brain });
        lp = lp.with_opponent(s.opponent);
        if let Some(r) = s.referee {
            lp = lp.with_referee(r);
        }
        let flip = AttackFrame::new(lp.attack_sign(s.our_team));
        for &(id, task) in &s.tasks {
            // Scenario targets are field coordinates; the brain's frame attacks +x.
            let task = match task {
                TaskSpec::Goto([x, y, h]) => {
                    Task::Goto { target: flip.point(Vec2::new(x, y)), heading: flip.heading(h.to_radians()) }
                }
                TaskSpec::Intercept => Task::Intercept,
                TaskSpec::Shoot([x, y]) => Task::Shoot { target: flip.point(Vec2::new(x, y)) },
            };
            // A checked scenario has at most five robots a team, well within the brain's room.
            let _ = lp.brain.set_task(id, task);
        }
        for (id, name) in &s.roles {
            let role = match name.as_str() {
                "goalie" | "goalkeeper" => Role::Goalkeeper,
                "defender" => Role::Defender,
                "attacker" => Role::Attacker,
                other => {
                    return Err(format!(
                        "robot {id}: role = \"{other}\": expected \"goalie\", \"defender\" or \"attacker\""
                    ));
                }
            };
            let _ = lp.brain.set_role(*id, role);
        }
        Ok(lp)
    }

    /// +1 when `team` attacks the goal at +x (the referee's say, or yellow +x without one).
    pub fn attack_sign(&self, team: TeamColor) -> f32 {
        match &self.referee {
            Some(r) => r.attack_sign(team),
            None if team == TeamColor::Yellow => 1.0,
            None => -1.0,
        }
    }

    /// Goals by team (`TeamColor as usize`).
    pub fn score(&self) -> [u32; 2] {
        self.referee.as_ref().map_or(self.goals, Referee::score)
    }

    /// Whether the referee has ended the match.
    pub fn finished(&self) -> bool {
        self.referee.as_ref().is_some_and(Referee::finished)
    }

    /// The game as the referee has it: normal play, halted once the match is over (normal play
    /// with yellow attacking +x without a referee).
    pub fn game_state(&self) -> GameState {
        game_state(self.finished(), self.attack_sign(TeamColor::Yellow), self.score())
    }

    /// One physics step; when a camera frame arrives, one tick of each team and one radio
    /// frame each; then the referee.
    pub fn step(&mut self) {
        let detections = self.sim.step();
        // A frame reaches the brains now, on the simulator's clock (its capture time's).
        let now = Some(self.sim.time());
        if let Some(ours) = self.our_frame(detections) {
            let game = self.game_state();
            let mut radio = SimRadio { sim: &mut self.sim, team: self.team, packer: &mut self.packer };
            // The simulator's radio cannot fail.
            if let Ok((out, report)) = runtime::cycle(&mut self.brain, &ours, now, &game, &mut radio) {
                self.events.extend(out.notes.iter().copied().map(Event::Brain));
                self.rejected_commands += report.rejected.len() as u64;
            }
            if self.trace {
                let flip = AttackFrame::new(self.attack_sign(self.team));
                let w = self.brain.world();
                let b = self.sim.ball();
                self.events.push(Event::BallEstimate(BallTrace {
                    t: self.sim.time(),
                    t_estimate: w.now_s,
                    estimate: w.ball.map(|p| (flip.point(p), flip.point(w.ball_velocity))),
                    truth: (Vec2::new(b.x, b.y), Vec2::new(b.vx, b.vy)),
                }));
            }
            self.frames += 1;
            self.last_input = Some(runtime::TickInput { frame: ours, received_s: now, game });
        }
        if let Some(frame) = detections {
            let game = self.game_state();
            let sign = self.attack_sign(self.team.opponent());
            match &mut self.rival {
                Some(Rival::Sim(opp)) => {
                    let bytes = opp.tick(&frame, sign);
                    self.sim.send_radio(opp.team(), &bytes);
                }
                Some(Rival::Brain { brain, packer }) => {
                    let team = brain.config().team;
                    let mut radio = SimRadio { sim: &mut self.sim, team, packer };
                    // The simulator's radio cannot fail.
                    let _ = runtime::cycle(brain, &frame, now, &game, &mut radio);
                }
                None => {}
            }
        }
        let t = self.sim.time();
        let field_events = self.sim.take_events();
        self.umpire_step(&field_events);
        self.events.extend(field_events.into_iter().map(Event::Field));
        let goals_before = self.score();
        match &mut self.referee {
            Some(r) => self.events.extend(r.step(&mut self.sim).into_iter().map(Event::Game)),
            None => self.watch_goals(t),
        }
        if self.score() != goals_before {
            self.goal_touches.push(self.umpire.last_touch());
            if self.referee.is_some() {
                // The referee's kickoff follows its goal.
                self.umpire.restart();
            }
        }
        if matches!(
            self.events.last(),
            Some(Event::Game(GameEvent::Kickoff { .. } | GameEvent::FreeBall { .. }))
        ) {
            self.umpire.restart();
        }
        self.watch_arrivals(t);
    }

    fn umpire_step(&mut self, field_events: &[SimEvent]) {
        let b = self.sim.ball();
        let yellow = self.attack_sign(TeamColor::Yellow);
        let sign = |t: TeamColor| if t == TeamColor::Yellow { yellow } else { -yellow };
        let mut plays = Vec::new();
        let field = self.sim.config().field;
        self.umpire.step(field_events, ([b.x, b.y], [b.vx, b.vy]), &field, sign, &mut plays);
        self.events.extend(plays.into_iter().map(Event::Play));
    }

    /// Runs until sim time `t_s` or until the referee ends the match.
    pub fn run_until(&mut self, t_s: f64) {
        while self.sim.time() + 1e-9 < t_s && !self.finished() {
            self.step();
        }
    }

    /// Without a referee a goal is still an event (once per entry into a goal).
    fn watch_goals(&mut self, t: f64) {
        let inside = sim::referee::goal_scored(&self.sim, self.attack_sign(TeamColor::Yellow));
        if let (Some(team), false) = (inside, self.ball_in_goal) {
            self.goals[team as usize] += 1;
            self.events.push(Event::Game(GameEvent::Goal { team, t }));
        }
        self.ball_in_goal = inside.is_some();
    }

    fn watch_arrivals(&mut self, t: f64) {
        let flip = AttackFrame::new(self.attack_sign(self.team));
        let goals: heapless::Vec<(u8, Task), { crate::brain::MAX_ROBOTS }> =
            self.brain.given_tasks().collect();
        for (id, task) in goals {
            let Task::Goto { heading, .. } = task else { continue };
            // Judged at the place the robot is going: a blocked target's reachable stand-in.
            let Some(target) = self.brain.goto_target(id) else { continue };
            if self.arrived.contains(&id) {
                continue;
            }
            let Some(r) = self.sim.robot(self.team, id) else { continue };
            let (p, h) = (flip.point(Vec2::new(r.x, r.y)), flip.heading(r.heading));
            if (p - target).length() <= ARRIVED_WITHIN_M && wrap(h - heading).abs() <= ARRIVED_WITHIN_RAD {
                self.arrived.push(id);
                self.events.push(Event::Arrived { id, t });
            }
        }
    }
}

/// The outcome of [`chase_ball`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChaseOutcome {
    /// Sim time at which the robot touched the ball, s.
    pub reached_at_s: Option<f64>,
    /// Distance from the robot's front face to the ball's surface at the end, m.
    pub final_gap_m: f32,
    /// Camera frames the brain took.
    pub frames: u64,
    /// Command frames robot accepted, from its firmware's link counters.
    pub frames_accepted: u32,
    /// Frames its firmware rejected.
    pub frames_rejected: u32,
}

/// Gap between a robot's body and the ball's surface, m, measured between centres less the
/// robot's half size and the ball's radius (so 0 when the ball touches the front face).
fn gap(sim: &Sim, team: TeamColor, id: u8) -> f32 {
    let c = sim.config();
    let b = sim.ball();
    sim.robot(team, id).map_or(f32::INFINITY, |r| {
        ((r.x - b.x).hypot(r.y - b.y) - c.robot.model.half_size_m - c.ball.radius).max(0.0)
    })
}

/// Runs the thinnest closed loop: our robot `id` drives at the ball until it touches it
/// (gap under `touch_m`) or `timeout_s` passes. No strategy plays (whatever `config` says):
/// the robot chases the ball.
pub fn chase_ball(
    sim_config: SimConfig,
    setup: &Setup,
    config: BrainConfig,
    id: u8,
    touch_m: f32,
    timeout_s: f64,
) -> ChaseOutcome {
    let mut config = config;
    config.strategy.variant = Variant::None;
    let mut lp = SimLoop::new(sim_config, setup, config);
    let mut reached_at_s = None;
    while lp.sim.time() < timeout_s {
        lp.step();
        if gap(&lp.sim, config.team, id) <= touch_m {
            reached_at_s = Some(lp.sim.time());
            break;
        }
    }
    let stats = lp.sim.robot_core(config.team, id).map(|c| c.link().stats()).unwrap_or_default();
    ChaseOutcome {
        reached_at_s,
        final_gap_m: gap(&lp.sim, config.team, id),
        frames: lp.frames,
        frames_accepted: stats.accepted,
        frames_rejected: stats.rejected,
    }
}
