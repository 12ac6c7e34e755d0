//! The team (section 3): roles in a formation, the goalkeeper, the defenders, the attackers'
//! decision-theoretic choice of the active agent and its action, and SPAR for the passive ones.
//! Each tick [`Team::plan`] turns the world model into a task per robot; the skills carry the
//! tasks out. Everything here is in the brain's frame (we attack +x, our goal at −x).
//!
//! - [`roles`]: formations and role assignment by T̂ (section 3; section 4's adaptive numbers).
//! - [`goalkeeper`]: section 3.1.
//! - [`defender`]: section 3.2, figure 3's decision tree.
//! - [`action_selection`]: section 3.3.2, Table 1.
//! - [`spar`]: section 3.3.3.
//! - [`angles`]: the open-angle geometry they share.
//!
//! The [`Variant`]s take ideas out, for ablation: `no-spar` (passive attackers hold formation
//! places), `no-decision` (the attacker nearest the ball shoots; nobody passes), `cmu97` (both).

pub mod action_selection;
pub mod angles;
pub mod defender;
pub mod goalkeeper;
pub mod restart;
pub mod roles;
pub mod spar;

pub use proto::msg::MAX_COMMANDS as MAX_ROBOTS;

use self::{
    action_selection::{Attacker, Choice, SelectionConfig},
    defender::DefenderConfig,
    goalkeeper::GoalkeeperConfig,
    restart::{Restart, RestartConfig},
    roles::{Role, RolesConfig},
    spar::SparConfig,
};
use crate::{
    control::motion::{self, Facing, MotionConfig, Pose},
    filter::ball::Trajectory,
    geom::{FieldGeometry, RobotModel, Vec2},
    skills::Task,
    world::RobotBelief,
};

/// Which team plays: the full team of section 3, or one with ideas taken out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// No strategy: every robot does the task it is given (the ball chased by default).
    None,
    /// Roles, goalkeeper, defenders, decision-theoretic action selection and SPAR.
    #[default]
    Full,
    /// Passive attackers hold fixed formation places instead of SPAR's.
    NoSpar,
    /// The attacker nearest the ball (by T̂) shoots; no passes.
    NoDecision,
    /// Both taken out: CMUnited-97's active/passive team.
    Cmu97,
}

impl Variant {
    /// Every variant by name.
    pub const NAMES: [(&'static str, Self); 5] = [
        ("none", Self::None),
        ("full", Self::Full),
        ("no-spar", Self::NoSpar),
        ("no-decision", Self::NoDecision),
        ("cmu97", Self::Cmu97),
    ];

    /// The variant called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::NAMES.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
    }

    /// Its name.
    pub fn name(&self) -> &'static str {
        Self::NAMES.iter().find(|(_, v)| v == self).map_or("full", |(n, _)| n)
    }

    fn spar(&self) -> bool {
        matches!(self, Self::Full | Self::NoDecision)
    }

    fn decision(&self) -> bool {
        matches!(self, Self::Full | Self::NoSpar)
    }

    /// Active agents besides the one the choice makes, when the configuration leaves it open:
    /// one (section 3.3's "one or a few agents"), but none for `cmu97` ("the agent that goes
    /// to the ball is viewed as the active agent, while the other teammates are passive").
    pub fn supporters(&self) -> u8 {
        match self {
            Self::Cmu97 | Self::None => 0,
            Self::Full | Self::NoSpar | Self::NoDecision => 1,
        }
    }
}

/// The strategy's configuration: the variant and every idea's named values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StrategyConfig {
    /// Which team plays.
    pub variant: Variant,
    /// Formations and role assignment.
    pub roles: RolesConfig,
    /// Section 3.1.
    pub goalkeeper: GoalkeeperConfig,
    /// Section 3.2.
    pub defender: DefenderConfig,
    /// Section 3.3.2.
    pub selection: SelectionConfig,
    /// Section 3.3.3.
    pub spar: SparConfig,
    /// A ball the camera loses (hidden under a robot, say) is played where it was last seen for
    /// this long, s.
    pub ball_memory_s: f32,
    /// Attackers besides the active one that also go for the ball, the next quickest to it:
    /// section 3.3's "one or a few" active agents. Unset: the variant's own
    /// ([`Variant::supporters`]: one for CMUnited-98/99's variants, none for `cmu97`, whose
    /// single active agent is CMUnited-97's).
    pub supporters: Option<u8>,
    /// Kickoffs and stops.
    pub restart: RestartConfig,
}

impl Default for StrategyConfig {
    fn default() -> Self {
        Self {
            variant: Variant::default(),
            roles: RolesConfig::default(),
            goalkeeper: GoalkeeperConfig::default(),
            defender: DefenderConfig::default(),
            selection: SelectionConfig::default(),
            spar: SparConfig::default(),
            ball_memory_s: 3.0,
            supporters: None,
            restart: RestartConfig::default(),
        }
    }
}

/// Formation places of passive attackers when SPAR is off, as fractions of the half length and
/// half width (brain frame), taken in order.
pub const HOLD_PLACES: [(f32, f32); 4] = [(0.35, 0.45), (0.35, -0.45), (0.65, 0.0), (0.0, 0.0)];

/// What the strategy sees in one tick (brain frame).
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    /// The ball now, m.
    pub ball: Vec2,
    /// Its velocity, m/s.
    pub ball_velocity: Vec2,
    /// Its predicted path (the ball filter's, walls included), if seen.
    pub trajectory: Option<&'a Trajectory>,
    /// Our robots.
    pub ours: &'a [RobotBelief],
    /// Theirs (positions).
    pub theirs: &'a [Vec2],
    /// The field.
    pub field: &'a FieldGeometry,
    /// Our robots' body.
    pub robot: &'a RobotModel,
    /// The motion controller (for T̂).
    pub motion: &'a MotionConfig,
    /// The ball's radius, m.
    pub ball_radius_m: f32,
    /// Our goals less theirs.
    pub score_diff: i32,
}

impl Scene<'_> {
    fn pose(r: &RobotBelief) -> Pose {
        Pose { position: r.position, heading: r.heading, reversing: false }
    }
}

/// One robot's part this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Our robot.
    pub id: u8,
    /// Its role.
    pub role: Role,
    /// Its task.
    pub task: Task,
}

/// The plan of one tick, a robot each.
pub type Plans = heapless::Vec<Plan, MAX_ROBOTS>;

/// The team's memory from tick to tick (for hysteresis): each robot's role and SPAR place, and
/// the action chosen.
#[derive(Debug, Clone, Default)]
pub struct Team {
    roles: heapless::Vec<(u8, Role), MAX_ROBOTS>,
    places: heapless::Vec<(u8, Vec2), MAX_ROBOTS>,
    choice: Option<Choice>,
    /// The chosen action's row of Table 1, when the decision chose it.
    chosen: Option<action_selection::Candidate>,
    /// The newest detection of our robots the last tick rested on, s.
    seen_s: Option<f64>,
    /// Our restart's kicker, kept off the ball by the double-touch rule.
    double_touch: restart::DoubleTouch,
}

impl Team {
    /// The action chosen on the last tick (section 3.3.2), if any.
    pub fn choice(&self) -> Option<Choice> {
        self.choice
    }

    /// The chosen action with its chances, time and value (Table 1's row), when the
    /// decision-theoretic selection chose it (not under `no-decision`).
    pub fn chosen(&self) -> Option<action_selection::Candidate> {
        self.chosen
    }

    /// Each robot's role on the last tick.
    pub fn roles(&self) -> impl Iterator<Item = (u8, Role)> + '_ {
        self.roles.iter().copied()
    }

    /// The passive attackers' places on the last tick (SPAR's, or the formation's), brain
    /// frame, m.
    pub fn places(&self) -> impl Iterator<Item = (u8, Vec2)> + '_ {
        self.places.iter().copied()
    }

    /// Robot `id`'s role on the last tick.
    pub fn role(&self, id: u8) -> Option<Role> {
        self.roles.iter().find(|(i, _)| *i == id).map(|(_, r)| *r)
    }

    /// One tick of the team: a plan for each robot of `scene.ours`, robots with a `pinned`
    /// role keeping it, turned for the `restart` being played.
    pub fn plan(
        &mut self,
        cfg: &StrategyConfig,
        scene: &Scene,
        pinned: &[(u8, Role)],
        restart: Restart,
    ) -> Plans {
        let mut plans = Plans::new();
        if cfg.variant == Variant::None {
            return plans;
        }
        let roles = self.assign_roles(cfg, scene, pinned);
        // The kicker of our restart, while the double-touch rule keeps it off the ball: never
        // the active attacker, a supporter or a clearing defender.
        let barred = self.double_touch.barred(&cfg.restart, scene, restart);
        let defenders: heapless::Vec<&RobotBelief, MAX_ROBOTS> =
            scene.ours.iter().zip(&roles).filter(|(_, r)| **r == Role::Defender).map(|(b, _)| b).collect();
        let attackers: heapless::Vec<Attacker, MAX_ROBOTS> = scene
            .ours
            .iter()
            .zip(&roles)
            .filter(|(b, r)| **r == Role::Attacker && Some(b.id) != barred)
            .map(|(b, _)| Attacker { id: b.id, pose: Scene::pose(b) })
            .collect();
        let (choice, chosen) = self.choose(cfg, scene, &attackers, roles.contains(&Role::Goalkeeper));
        (self.choice, self.chosen) = (choice, chosen);
        // Supporters: the attackers next quickest to the ball (by T̂ to kick it at the goal)
        // contest it too.
        let goal = Vec2::new(scene.field.half_length(), 0.0);
        let n_supporters = cfg.supporters.unwrap_or_else(|| cfg.variant.supporters());
        let mut others: heapless::Vec<(f32, u8), MAX_ROBOTS> = attackers
            .iter()
            .filter(|_| n_supporters > 0)
            .filter(|a| {
                choice.is_some_and(|c| {
                    c.active() != a.id && !matches!(c, Choice::Pass { to, .. } if to == a.id)
                })
            })
            .map(|a| (action_selection::time_to_kick(scene, a.pose, goal), a.id))
            .collect();
        others.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let supporters: heapless::Vec<u8, MAX_ROBOTS> =
            others.iter().take(usize::from(n_supporters)).map(|(_, id)| *id).collect();
        let mut defending: heapless::Vec<(u8, defender::Defending), MAX_ROBOTS> = defenders
            .iter()
            .enumerate()
            .map(|(index, d)| {
                (d.id, defender::defend(&cfg.defender, scene, d.id, d.position, index, defenders.len()))
            })
            .collect();
        block_clears(cfg, scene, &mut defending, |id| Some(id) == barred);
        if cfg.defender.one_clears {
            one_defender_clears(cfg, scene, &mut defending);
        }
        let clearing = one_at_the_ball(cfg, scene, choice, &supporters, &mut defending);
        let mut placed: heapless::Vec<Vec2, MAX_ROBOTS> = heapless::Vec::new();
        let mut new_places: heapless::Vec<(u8, Vec2), MAX_ROBOTS> = heapless::Vec::new();
        let mut passive = 0;
        for (r, role) in scene.ours.iter().zip(roles.iter().copied()) {
            let task = match role {
                Role::Goalkeeper => {
                    let blockers: heapless::Vec<Vec2, MAX_ROBOTS> =
                        defenders.iter().map(|d| d.position).collect();
                    let keeping =
                        match goalkeeper::keep(&cfg.goalkeeper, scene, r.position, r.heading, &blockers) {
                            goalkeeper::Keeping::Clear { target }
                                if !goalie_first(cfg, scene, r.id, target) =>
                            {
                                goalkeeper::Keeping::Position {
                                    at: goalkeeper::bisector_point(&cfg.goalkeeper, scene, &blockers),
                                }
                            }
                            k => k,
                        };
                    keeping.task(r.heading)
                }
                Role::Defender => {
                    defending.iter().find(|(id, _)| *id == r.id).map_or(Task::Stop, |(_, d)| d.task(scene))
                }
                Role::Attacker => {
                    // A ball a defender clears is its own: the attackers keep their places
                    // (`one_at_the_ball`).
                    let at_ball = match choice {
                        _ if clearing => None,
                        Some(Choice::Shoot { by }) if by == r.id => {
                            Some(Task::Shoot { target: action_selection::shot_target(scene, scene.ball) })
                        }
                        _ if supporters.contains(&r.id) => {
                            Some(Task::Shoot { target: action_selection::shot_target(scene, scene.ball) })
                        }
                        Some(Choice::Pass { from, to }) if from == r.id => {
                            let to =
                                scene.ours.iter().find(|o| o.id == to).map_or(scene.ball, |o| o.position);
                            Some(Task::Shoot { target: to })
                        }
                        _ => None,
                    };
                    match at_ball {
                        Some(task) => task,
                        None => {
                            let face = |p: Vec2| {
                                let d = scene.ball - p;
                                d.y.atan2(d.x)
                            };
                            let at = match choice {
                                // The receiver waits where it is, facing the ball.
                                Some(Choice::Pass { to, .. }) if to == r.id => r.position,
                                _ if cfg.variant.spar() => {
                                    let previous =
                                        self.places.iter().find(|(i, _)| *i == r.id).map(|(_, p)| *p);
                                    let s =
                                        spar::Spar { config: &cfg.spar, scene, me: r.id, placed: &placed };
                                    s.solve(previous).unwrap_or(r.position)
                                }
                                _ => {
                                    let (fx, fy) = HOLD_PLACES[passive % HOLD_PLACES.len()];
                                    Vec2::new(fx * scene.field.half_length(), fy * scene.field.half_width())
                                }
                            };
                            passive += 1;
                            let _ = placed.push(at);
                            let _ = new_places.push((r.id, at));
                            Task::Cover { target: at, heading: face(at) }
                        }
                    }
                }
            };
            let _ = plans.push(Plan { id: r.id, role, task });
        }
        self.places = new_places;
        self.roles = plans.iter().map(|p| (p.id, p.role)).collect();
        self.seen_s = scene.ours.iter().map(|r| r.seen_at_s).reduce(f64::max).or(self.seen_s);
        self.double_touch.taking(&cfg.restart, restart, choice.map(|c| c.active()));
        restart::apply(&cfg.restart, scene, restart, choice.map(|c| c.active()), &mut plans);
        plans
    }

    fn assign_roles(
        &self,
        cfg: &StrategyConfig,
        scene: &Scene,
        pinned: &[(u8, Role)],
    ) -> heapless::Vec<Role, MAX_ROBOTS> {
        let n = scene.ours.len().min(MAX_ROBOTS);
        let ball_x = scene.ball.x / scene.field.half_length();
        let intruders = scene.theirs.iter().filter(|o| o.x < 0.0).count();
        let formation = roles::formation(&cfg.roles, n, ball_x, scene.score_diff, intruders);
        let gk = &cfg.goalkeeper;
        let home = Vec2::new(goalkeeper::line_x(gk, scene), 0.0);
        let across = core::f32::consts::FRAC_PI_2;
        let block = defender::block_point(&cfg.defender, scene, 0, 1);
        // Robots of ours seen placed since the last tick (by the referee for a kickoff, or by
        // hand): the roles held before say nothing about where they now stand, so they are
        // assigned afresh, without margins (else the goalkeeper, placed out in the field, kept
        // its role for the margin and ran back while a kickoff was shot at our goal).
        let placed = scene.ours.iter().any(|r| r.placed_s.is_some_and(|p| self.seen_s.is_none_or(|s| p > s)));
        // Then the costs are T̂'s distance term alone: its heading terms priced a robot placed
        // 2.5 cm from home facing upfield (it turns there on the spot) above one placed 0.6 m
        // off (1.75 s against 1.60 s), and the turn to the way there one left 4.5 cm off with
        // its tracked heading mid-way through the placement's jump (0.64 s against 0.70 s);
        // the one in goal played defender while the goalkeeper ran back. (In play the heading's
        // terms are kept: without them, on the tuning seeds, +3.75 and +3.49 against `chaser`
        // instead of +3.95 and +3.83.)
        let cost = |p: Pose, to: Vec2, heading: Option<f32>| {
            if placed {
                let [c0, c1, ..] = scene.motion.reach_estimate.coefficients;
                c0 + c1 * (to - p.position).length()
            } else {
                motion::time_to(scene.motion, p, to, heading, Facing::Either)
            }
        };
        let costs: roles::Costs = scene
            .ours
            .iter()
            .take(n)
            .map(|r| {
                let p = Scene::pose(r);
                [cost(p, home, Some(across)), cost(p, block, None), cost(p, scene.ball, None)]
            })
            .collect();
        let role_of = |id: u8, list: &[(u8, Role)]| list.iter().find(|(i, _)| *i == id).map(|(_, r)| *r);
        let previous: heapless::Vec<Option<Role>, MAX_ROBOTS> = scene
            .ours
            .iter()
            .take(n)
            .map(|r| if placed { None } else { role_of(r.id, &self.roles) })
            .collect();
        let pins: heapless::Vec<Option<Role>, MAX_ROBOTS> =
            scene.ours.iter().take(n).map(|r| role_of(r.id, pinned)).collect();
        roles::assign(&cfg.roles, &formation, &costs, &previous, &pins)
    }

    /// The active agent and its action: by Table 1's values (section 3.3.2), or, without the
    /// decision, the attacker nearest the ball shooting. No one goes for a ball in our box (the
    /// goalkeeper's).
    fn choose(
        &self,
        cfg: &StrategyConfig,
        scene: &Scene,
        attackers: &[Attacker],
        keeper: bool,
    ) -> (Option<Choice>, Option<action_selection::Candidate>) {
        if attackers.is_empty() || (keeper && goalkeeper::in_box(&cfg.goalkeeper, scene, scene.ball)) {
            return (None, None);
        }
        if cfg.variant.decision() {
            let candidates = action_selection::candidates(&cfg.selection, scene, attackers);
            let chosen = action_selection::select(&candidates, self.choice, cfg.selection.keep_bonus);
            return (chosen.map(|c| c.choice), chosen);
        }
        let goal = Vec2::new(scene.field.half_length(), 0.0);
        let time = |a: &Attacker| action_selection::time_to_kick(scene, a.pose, goal);
        let keep = |a: &Attacker| {
            if self.choice == Some(Choice::Shoot { by: a.id }) {
                1.0 / cfg.selection.nearest_keep_bonus
            } else {
                1.0
            }
        };
        let choice = attackers
            .iter()
            .min_by(|a, b| (time(a) * keep(a)).total_cmp(&(time(b) * keep(b))))
            .map(|a| Choice::Shoot { by: a.id });
        (choice, None)
    }
}

/// T̂ for our robot `id` to kick the ball towards `target`; infinite for a robot not seen.
fn kick_time(scene: &Scene, id: u8, target: Vec2) -> f32 {
    scene
        .ours
        .iter()
        .find(|r| r.id == id)
        .map_or(f32::INFINITY, |r| action_selection::time_to_kick(scene, Scene::pose(r), target))
}

/// Whether our goalie `id` kicks the ball at `target` (T̂) before any opponent reaches it, within
/// [`GoalkeeperConfig::clear_first_margin_s`], to clear it (always, with
/// [`GoalkeeperConfig::clear_first`] off).
fn goalie_first(cfg: &StrategyConfig, scene: &Scene, id: u8, target: Vec2) -> bool {
    !cfg.goalkeeper.clear_first
        || kick_time(scene, id, target)
            <= action_selection::opponents_time(&cfg.selection, scene, scene.ball)
                + cfg.goalkeeper.clear_first_margin_s
}

/// At most one defender clears (section 4's defenders that never get in each other's way): the
/// quickest of those whose figure 3 says clear, by T̂ to kick the ball at its clear; the others
/// block. Two defenders meeting a ball rolling at our goal from either side turned it in
/// between them.
fn one_defender_clears(cfg: &StrategyConfig, scene: &Scene, defending: &mut [(u8, defender::Defending)]) {
    let quickest = quickest_clear(scene, defending).map(|(id, _)| id);
    block_clears(cfg, scene, defending, |id| Some(id) != quickest);
}

/// The clearing defender of `defending` quickest to kick the ball at its clear, and its T̂ (s).
fn quickest_clear(scene: &Scene, defending: &[(u8, defender::Defending)]) -> Option<(u8, f32)> {
    defending
        .iter()
        .filter_map(|(id, d)| match d {
            defender::Defending::Clear { target } => Some((*id, kick_time(scene, *id, *target))),
            _ => None,
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Turns the clearing defenders of `defending` that `turned` picks (by id) to blocking, each on
/// its place of the blocking arc.
fn block_clears(
    cfg: &StrategyConfig,
    scene: &Scene,
    defending: &mut [(u8, defender::Defending)],
    turned: impl Fn(u8) -> bool,
) {
    let count = defending.len();
    for (index, (id, d)) in defending.iter_mut().enumerate() {
        if matches!(d, defender::Defending::Clear { .. }) && turned(*id) {
            *d = defender::Defending::Block { at: defender::block_point(&cfg.defender, scene, index, count) };
        }
    }
}

/// With no opponent within [`DefenderConfig::clears_alone_m`] of the ball, one of ours goes for
/// it, not a clearing defender and the attackers together (three of ours at one ball by our
/// goal pushed it in among them): whichever is quicker to kick it (T̂). Whether the defenders'
/// clear stands (the attackers then keep their places); if not, the clearing defenders in
/// `defending` are turned to blocking.
fn one_at_the_ball(
    cfg: &StrategyConfig,
    scene: &Scene,
    choice: Option<Choice>,
    supporters: &[u8],
    defending: &mut [(u8, defender::Defending)],
) -> bool {
    let near = cfg.defender.clears_alone_m;
    if near <= 0.0 || scene.theirs.iter().any(|o| (*o - scene.ball).length() < near) {
        return false;
    }
    let Some((_, clear)) = quickest_clear(scene, defending).filter(|(_, t)| t.is_finite()) else {
        return false;
    };
    let shot = action_selection::shot_target(scene, scene.ball);
    let attacking = choice
        .map(|c| c.active())
        .into_iter()
        .chain(supporters.iter().copied())
        .map(|id| kick_time(scene, id, shot))
        .fold(f32::INFINITY, f32::min);
    if clear <= attacking {
        return true;
    }
    block_clears(cfg, scene, defending, |_| true);
    false
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Runs `f` on a scene with the ball at `ball` moving at `velocity`, none of our robots, and
    /// opponents at `theirs`, on the RoboCup-99 field.
    pub fn scene_full(ball: Vec2, velocity: Vec2, theirs: &[Vec2], f: impl FnOnce(&Scene)) {
        scene_of(ball, velocity, &[], theirs, f);
    }

    /// [`scene_full`] with our robots `ours`.
    pub fn scene_of(
        ball: Vec2,
        velocity: Vec2,
        ours: &[RobotBelief],
        theirs: &[Vec2],
        f: impl FnOnce(&Scene),
    ) {
        let field = FieldGeometry::ROBOCUP99;
        let robot = RobotModel::CMUNITED99;
        let motion = MotionConfig::default();
        let s = Scene {
            ball,
            ball_velocity: velocity,
            trajectory: None,
            ours,
            theirs,
            field: &field,
            robot: &robot,
            motion: &motion,
            ball_radius_m: crate::geom::BallModel::GOLF.radius_m,
            score_diff: 0,
        };
        f(&s);
    }

    /// [`scene_full`] without opponents.
    pub fn scene_with(ball: Vec2, velocity: Vec2, f: impl FnOnce(&Scene)) {
        scene_full(ball, velocity, &[], f);
    }

    fn belief(id: u8, x: f32, y: f32) -> RobotBelief {
        RobotBelief {
            id,
            position: Vec2::new(x, y),
            heading: 0.0,
            velocity: Vec2::ZERO,
            turn_rate: 0.0,
            seen_at_s: 0.0,
            placed_s: None,
        }
    }

    #[test]
    fn five_robots_play_one_goalkeeper_one_defender_and_attackers() {
        let ours = [
            belief(0, -1.2, 0.0),
            belief(1, -0.6, 0.1),
            belief(2, 0.2, 0.3),
            belief(3, 0.2, -0.3),
            belief(4, 0.3, 0.1),
        ];
        scene_of(Vec2::new(0.4, 0.1), Vec2::ZERO, &ours, &[Vec2::new(0.9, 0.0)], |s| {
            let mut team = Team::default();
            let cfg = StrategyConfig::default();
            let plans = team.plan(&cfg, s, &[], Restart::None);
            let role = |id: u8| plans.iter().find(|p| p.id == id).map(|p| p.role);
            assert_eq!(role(0), Some(Role::Goalkeeper));
            assert_eq!(role(1), Some(Role::Defender));
            let active = team.choice().expect("an action").active();
            assert!([2, 3, 4].contains(&active), "{active}");
            let shooters =
                |plans: &Plans| plans.iter().filter(|p| matches!(p.task, Task::Shoot { .. })).count();
            assert_eq!(shooters(&plans), 2, "the active agent and a supporter: {plans:?}");
            let one = StrategyConfig { supporters: Some(0), ..cfg };
            assert_eq!(shooters(&Team::default().plan(&one, s, &[], Restart::None)), 1);
            // The ablations: without the decision the attacker nearest the ball shoots, and
            // CMUnited-97 has one active agent.
            let plans = Team::default().plan(
                &StrategyConfig { variant: Variant::Cmu97, ..cfg },
                s,
                &[],
                Restart::None,
            );
            assert!(plans.iter().any(|p| p.id == 4 && matches!(p.task, Task::Shoot { .. })), "{plans:?}");
            assert_eq!(shooters(&plans), 1, "one active agent: {plans:?}");
            // A pinned role is kept.
            let plans = Team::default().plan(&cfg, s, &[(4, Role::Goalkeeper)], Restart::None);
            assert_eq!(plans.iter().find(|p| p.id == 4).map(|p| p.role), Some(Role::Goalkeeper));
            assert_eq!(plans.iter().filter(|p| p.role == Role::Goalkeeper).count(), 1, "{plans:?}");
        });
    }

    #[test]
    fn with_no_opponent_near_a_clearing_defender_and_the_attackers_do_not_both_go() {
        // Seed 11004 against `wall`: the ball at rest by our box, four of ours round it and no
        // opponent near; a defender cleared while the active attacker and its supporter shot,
        // and among them they pushed it into our goal.
        let ours = [
            belief(0, -1.13, 0.17),
            belief(1, -0.96, 0.07),
            belief(2, -1.27, 0.01),
            belief(3, -1.02, 0.34),
            belief(4, -0.77, 0.07),
        ];
        let roles = TWO_DEFENDERS_KEEPER_2;
        let ball = Vec2::new(-0.98, 0.23);
        // Robots of the role going for the ball.
        let going = |plans: &Plans, role: Role| {
            plans.iter().filter(|p| p.role == role && matches!(p.task, Task::Shoot { .. })).count()
        };
        let far = [Vec2::new(0.75, 0.27), Vec2::new(1.25, 0.18)];
        scene_of(ball, Vec2::ZERO, &ours, &far, |s| {
            let cfg = StrategyConfig::default();
            let plans = Team::default().plan(&cfg, s, &roles, Restart::None);
            let (d, a) = (going(&plans, Role::Defender), going(&plans, Role::Attacker));
            assert!(d + a > 0 && (d == 0 || a == 0), "{plans:?}");
            // Without the rule the defender and both attackers went.
            let off =
                StrategyConfig { defender: DefenderConfig { clears_alone_m: 0.0, ..cfg.defender }, ..cfg };
            let plans = Team::default().plan(&off, s, &roles, Restart::None);
            assert!(going(&plans, Role::Defender) > 0 && going(&plans, Role::Attacker) > 0, "{plans:?}");
            // An opponent near the ball (behind it, out of the clear's way): it is contested.
            let near = [Vec2::new(-1.2, 0.55)];
            scene_of(ball, Vec2::ZERO, &ours, &near, |s| {
                let plans = Team::default().plan(&cfg, s, &roles, Restart::None);
                assert!(going(&plans, Role::Defender) > 0 && going(&plans, Role::Attacker) > 0, "{plans:?}");
            });
            // Which goes is which is quicker: here the defender (the attackers keep off).
            assert!(d > 0, "{plans:?}");
        });
        // An attacker right behind the ball facing their goal, the defenders well back: the
        // attacker goes, and the defenders block instead of clearing.
        let quick = [
            belief(0, -1.25, -0.2),
            belief(1, -1.22, 0.0),
            belief(2, -1.28, 0.0),
            RobotBelief { heading: 0.0, ..belief(3, -1.08, 0.23) },
            belief(4, -0.3, -0.3),
        ];
        scene_of(ball, Vec2::ZERO, &quick, &far, |s| {
            let cfg = StrategyConfig::default();
            let plans = Team::default().plan(&cfg, s, &roles, Restart::None);
            assert!(going(&plans, Role::Attacker) > 0 && going(&plans, Role::Defender) == 0, "{plans:?}");
            let off =
                StrategyConfig { defender: DefenderConfig { clears_alone_m: 0.0, ..cfg.defender }, ..cfg };
            let plans = Team::default().plan(&off, s, &roles, Restart::None);
            assert!(going(&plans, Role::Defender) > 0, "the defender clears with the rule off: {plans:?}");
        });
    }

    #[test]
    fn the_goalie_clears_only_a_ball_it_gets_to_first() {
        // Seed 9049 against `chaser`: the goalie went round a slow ball by its post to clear it,
        // an opponent got there first and shot past it, off its line.
        let ours = [
            belief(0, -0.9, 0.3),
            belief(1, -0.9, -0.3),
            belief(2, -1.27, 0.1),
            belief(3, 0.3, 0.3),
            belief(4, 0.3, -0.3),
        ];
        let roles = TWO_DEFENDERS_KEEPER_2;
        let cfg = StrategyConfig::default();
        let ball = Vec2::new(-1.17, 0.31);
        let goalie = |cfg: &StrategyConfig, theirs: &[Vec2]| {
            let mut task = Task::Stop;
            scene_of(ball, Vec2::ZERO, &ours, theirs, |s| {
                task = Team::default()
                    .plan(cfg, s, &roles, Restart::None)
                    .iter()
                    .find(|p| p.id == 2)
                    .map_or(Task::Stop, |p| p.task);
            });
            task
        };
        let far = [Vec2::new(0.8, 0.0)];
        assert!(matches!(goalie(&cfg, &far), Task::Shoot { .. }), "{:?}", goalie(&cfg, &far));
        let near = [Vec2::new(-1.08, 0.56)];
        assert!(matches!(goalie(&cfg, &near), Task::Cover { .. }), "{:?}", goalie(&cfg, &near));
        // One coming from farther, 0.8 s off (T̂ says 1.15 s for the goalie facing upfield):
        // it would be there first, and the goalie keeps its place; with a margin of 0.6 s in
        // the race the goalie clears.
        let coming = [Vec2::new(-0.3, 0.65)];
        assert!(matches!(goalie(&cfg, &coming), Task::Cover { .. }), "{:?}", goalie(&cfg, &coming));
        let margin = StrategyConfig {
            goalkeeper: GoalkeeperConfig { clear_first_margin_s: 0.6, ..cfg.goalkeeper },
            ..cfg
        };
        assert!(matches!(goalie(&margin, &coming), Task::Shoot { .. }), "{:?}", goalie(&margin, &coming));
        let off =
            StrategyConfig { goalkeeper: GoalkeeperConfig { clear_first: false, ..cfg.goalkeeper }, ..cfg };
        assert!(matches!(goalie(&off, &near), Task::Shoot { .. }), "{:?}", goalie(&off, &near));
    }

    #[test]
    fn two_defenders_never_clear_one_ball_together() {
        // Seed 1059 against `wall`: a ball rolling back at our goal at 1 m/s passed between
        // our two defenders; both went to clear it, both touched it, and it went in.
        let ours = [
            belief(0, -0.81, -0.12),
            belief(1, -0.87, 0.31),
            belief(2, -1.29, -0.03),
            belief(3, 0.41, 0.0),
            belief(4, -0.16, 0.09),
        ];
        let roles = TWO_DEFENDERS_KEEPER_2;
        let theirs = [
            Vec2::new(1.28, 0.18),
            Vec2::new(0.75, -0.27),
            Vec2::new(0.76, 0.27),
            Vec2::new(0.47, -0.26),
            Vec2::new(0.27, 0.19),
        ];
        let clearing = |plans: &Plans| {
            plans.iter().filter(|p| p.role == Role::Defender && matches!(p.task, Task::Shoot { .. })).count()
        };
        scene_of(Vec2::new(-0.71, 0.23), Vec2::new(-0.85, -0.5), &ours, &theirs, |s| {
            let cfg = StrategyConfig::default();
            let plans = Team::default().plan(&cfg, s, &roles, Restart::None);
            assert_eq!(clearing(&plans), 1, "{plans:?}");
            let off =
                StrategyConfig { defender: DefenderConfig { one_clears: false, ..cfg.defender }, ..cfg };
            let plans = Team::default().plan(&off, s, &roles, Restart::None);
            assert_eq!(clearing(&plans), 2, "{plans:?}");
        });
    }

    #[test]
    fn robots_placed_for_a_kickoff_take_their_roles_afresh() {
        // Robot 2 keeps goal; robot 0 plays upfield. Then the referee places them for a
        // kickoff: robot 0 by our goal, robot 2 out in our half. The goalkeeper's margin would
        // keep robot 2 in goal (it would run back while the kickoff is shot); placed, the roles
        // go afresh, and robot 0 keeps goal. Moved only as far as a robot drives, it keeps
        // them.
        let before = [belief(0, -0.2, 0.3), belief(1, -0.6, 0.1), belief(2, -1.25, 0.0)];
        // A tick later, the tracker having seen robots 0 and 2 placed (its tracks restarted).
        let at = |ours: &[RobotBelief], t: f64, placed: bool| -> Vec<RobotBelief> {
            let moved = |r: &RobotBelief, b: &RobotBelief| (r.position - b.position).length() > 0.1;
            ours.iter()
                .zip(&before)
                .map(|(r, b)| RobotBelief {
                    seen_at_s: t,
                    placed_s: if placed && moved(r, b) { Some(t) } else { r.placed_s },
                    ..*r
                })
                .collect()
        };
        let spots = [belief(0, -1.25, 0.0), belief(1, -0.6, 0.1), belief(2, -0.7, 0.27)];
        let placed = at(&spots, 1.0 / 60.0, true);
        let cfg = StrategyConfig::default();
        let goalie = |team: &mut Team, ours: &[RobotBelief]| {
            let mut g = None;
            scene_of(Vec2::ZERO, Vec2::ZERO, ours, &[Vec2::new(0.3, 0.0)], |s| {
                let plans = team.plan(&cfg, s, &[], Restart::None);
                g = plans.iter().find(|p| p.role == Role::Goalkeeper).map(|p| p.id);
            });
            g
        };
        let mut team = Team::default();
        assert_eq!(goalie(&mut team, &before), Some(2));
        let mut kept = team.clone();
        assert_eq!(goalie(&mut team, &placed), Some(0), "placed: afresh");
        // A tick after, nobody placed since (the tracker still says when they were), robot 2
        // now the nearer our goal: the margins keep the roles.
        let mut after = at(&placed, 2.0 / 60.0, false);
        after[0].position = Vec2::new(0.2, 0.3);
        after[2].position = Vec2::new(-1.25, 0.0);
        assert_eq!(after[0].placed_s, Some(1.0 / 60.0));
        assert_eq!(goalie(&mut Team::default(), &after), Some(2), "the set-up: afresh, robot 2 keeps goal");
        assert_eq!(goalie(&mut team, &after), Some(0), "the tick after");
        // The same move not seen as a placement, or spread over ticks a robot could drive,
        // keeps the goalkeeper's role where it was.
        assert_eq!(goalie(&mut kept.clone(), &at(&spots, 1.0 / 60.0, false)), Some(2), "not placed");
        let mut ours = before.to_vec();
        for k in 1..=40 {
            let f = k as f32 / 40.0;
            for (o, (a, b)) in ours.iter_mut().zip(before.iter().zip(&placed)) {
                o.position = a.position.lerp(b.position, f);
                o.seen_at_s = f64::from(k) / 60.0;
            }
            assert_eq!(goalie(&mut kept, &ours), Some(2), "driven, step {k}");
        }
    }

    #[test]
    fn the_robot_placed_in_goal_for_a_kickoff_keeps_goal() {
        // Seed 1031 against `chaser`: after our goal the referee placed robot 0 in goal, facing
        // upfield 2.5 cm off the goalkeeper's spot, and the goalkeeper (robot 1) 0.6 m out; by
        // T̂ with the heading along the line robot 1 kept goal, ran back as the kickoff came at
        // our goal at 1 m/s, and turned the ball in.
        let before = [
            belief(0, -0.83, -0.15),
            RobotBelief { heading: core::f32::consts::FRAC_PI_2, ..belief(1, -1.28, 0.07) },
            belief(2, -0.88, 0.14),
            belief(3, 0.8, -0.2),
            belief(4, 0.2, -0.02),
        ];
        let spots = [(-1.26, 0.0), (-0.75, -0.27), (-0.75, 0.27), (-0.27, -0.19), (-0.27, 0.19)];
        let placed: Vec<RobotBelief> = before
            .iter()
            .zip(spots)
            .map(|(b, (x, y))| RobotBelief {
                position: Vec2::new(x, y),
                heading: 0.0,
                seen_at_s: 1.0 / 60.0,
                placed_s: Some(1.0 / 60.0),
                ..*b
            })
            .collect();
        let cfg = StrategyConfig::default();
        let mut team = Team::default();
        let theirs = [Vec2::new(0.3, 0.0)];
        // (Robot 1 keeping goal before: pinned for the tick.)
        scene_of(Vec2::new(1.0, -0.2), Vec2::ZERO, &before, &theirs, |s| {
            team.plan(&cfg, s, &[(1, Role::Goalkeeper)], Restart::None);
        });
        assert_eq!(team.role(1), Some(Role::Goalkeeper), "{:?}", team.roles().collect::<Vec<_>>());
        scene_of(Vec2::ZERO, Vec2::ZERO, &placed, &theirs, |s| {
            team.plan(&cfg, s, &[], Restart::None);
        });
        assert_eq!(team.role(0), Some(Role::Goalkeeper), "{:?}", team.roles().collect::<Vec<_>>());
        // Seed 5168: the goalkeeper (robot 0) was left in goal, moved 10 cm by the placement
        // (not enough to be seen placed), its tracked heading mid-way through the jump, 4.5 cm
        // from home; the others placed, the ball still in their goal. The turn to the way home
        // priced it above robot 2 placed 0.6 m off, which kept goal from out there.
        let mut team = Team::default();
        scene_of(Vec2::new(1.0, -0.2), Vec2::ZERO, &before, &theirs, |s| {
            team.plan(&cfg, s, &[(0, Role::Goalkeeper)], Restart::None);
        });
        let left = [
            RobotBelief {
                position: Vec2::new(-1.29, 0.04),
                heading: -0.35,
                seen_at_s: 1.0 / 60.0,
                ..before[0]
            },
            placed[1],
            RobotBelief {
                position: Vec2::new(-0.73, 0.32),
                heading: -0.11,
                seen_at_s: 1.0 / 60.0,
                ..before[2]
            },
            placed[3],
            placed[4],
        ];
        scene_of(Vec2::new(1.51, 0.06), Vec2::new(2.56, 0.42), &left, &theirs, |s| {
            team.plan(&cfg, s, &[], Restart::None);
        });
        assert_eq!(team.role(0), Some(Role::Goalkeeper), "{:?}", team.roles().collect::<Vec<_>>());
    }

    /// Roles pinned for five: defenders 0 and 1, goalkeeper 2, attackers 3 and 4.
    const TWO_DEFENDERS_KEEPER_2: [(u8, Role); 5] = [
        (0, Role::Defender),
        (1, Role::Defender),
        (2, Role::Goalkeeper),
        (3, Role::Attacker),
        (4, Role::Attacker),
    ];

    /// Five of ours in our half, as for a kickoff: a goalkeeper, a defender and three forward.
    fn kickoff_lineup() -> [RobotBelief; 5] {
        [
            belief(0, -1.2, 0.0),
            belief(1, -0.6, 0.1),
            belief(2, -0.2, 0.3),
            belief(3, -0.2, -0.3),
            belief(4, -0.1, 0.0),
        ]
    }

    #[test]
    fn our_kicker_keeps_off_the_ball_until_another_robot_touches_it() {
        // The double-touch rule: after our kickoff (or free kick) the kicker may not play the
        // ball again before another robot has touched it.
        let ours = kickoff_lineup();
        let far = [Vec2::new(1.2, 0.5)];
        // Who goes for the ball: the active attacker, and no supporter (its kick would be a
        // touch too).
        let going = |team: &Team, plans: &Plans| {
            let active = team.choice().map(|c| c.active());
            let kicking: Vec<u8> =
                plans.iter().filter(|p| matches!(p.task, Task::Shoot { .. })).map(|p| p.id).collect();
            (active, kicking)
        };
        for restart in
            [Restart::Kickoff { ours: true, taken: true }, Restart::FreeKick { ours: true, taken: true }]
        {
            for rule in [true, false] {
                let cfg = StrategyConfig {
                    restart: RestartConfig { double_touch: rule, ..RestartConfig::default() },
                    ..StrategyConfig::default()
                };
                let mut team = Team::default();
                let mut kicker = None;
                scene_of(Vec2::ZERO, Vec2::ZERO, &ours, &far, |s| {
                    let plans = team.plan(&cfg, s, &[], restart);
                    kicker = going(&team, &plans).0;
                });
                let Some(k) = kicker else { panic!("{restart:?}: nobody takes it") };
                // Kicked: the ball in play, rolling upfield, nobody else near it.
                let ball = Vec2::new(0.3, 0.05);
                scene_of(ball, Vec2::new(1.0, 0.1), &ours, &far, |s| {
                    let plans = team.plan(&cfg, s, &[], Restart::None);
                    let (now, kicking) = going(&team, &plans);
                    assert!(now.is_some(), "{restart:?}: nobody goes");
                    assert_eq!(now == kicker, !rule, "{restart:?}, rule {rule}: {now:?} after {kicker:?}");
                    assert_eq!(kicking.contains(&k), !rule, "{restart:?}, rule {rule}: {plans:?}");
                });
                // The kicker the only attacker: nobody goes while it is barred; once an opponent
                // has touched the ball, it does.
                let only: Vec<(u8, Role)> = (0..5)
                    .map(|id| match id {
                        0 => (0, Role::Goalkeeper),
                        _ if id == k => (id, Role::Attacker),
                        _ => (id, Role::Defender),
                    })
                    .collect();
                scene_of(ball, Vec2::ZERO, &ours, &far, |s| {
                    let plans = team.plan(&cfg, s, &only, Restart::None);
                    assert_eq!(going(&team, &plans).0, (!rule).then_some(k), "{restart:?}, rule {rule}");
                });
                let touching = [Vec2::new(0.3, 0.05 - 0.1)];
                scene_of(ball, Vec2::ZERO, &ours, &touching, |s| {
                    let plans = team.plan(&cfg, s, &only, Restart::None);
                    assert_eq!(going(&team, &plans).0, Some(k), "{restart:?}, rule {rule}");
                });
            }
        }
    }

    #[test]
    fn kickoffs_and_stops_take_legal_places() {
        let ours = kickoff_lineup();
        scene_of(Vec2::ZERO, Vec2::ZERO, &ours, &[Vec2::new(0.3, 0.0)], |s| {
            let cfg = StrategyConfig::default();
            let circle = cfg.restart.centre_circle_m;
            let target = |t: Task| match t {
                Task::Goto { target, .. } | Task::Cover { target, .. } => Some(target),
                _ => None,
            };
            // Theirs, prepared or taken: everyone in our half, outside the centre circle; nobody
            // goes for the ball.
            for taken in [false, true] {
                let plans = Team::default().plan(&cfg, s, &[], Restart::Kickoff { ours: false, taken });
                for p in &plans {
                    let at =
                        target(p.task).unwrap_or_else(|| panic!("{p:?} goes for the ball at their kickoff"));
                    assert!(at.x < 0.0 && at.length() > circle, "{p:?}");
                }
            }
            // Ours prepared: nobody shoots yet; the kicker waits behind the ball, clear of it;
            // the rest placed.
            let plans = Team::default().plan(&cfg, s, &[], Restart::Kickoff { ours: true, taken: false });
            let at: Vec<_> =
                plans.iter().map(|p| target(p.task).unwrap_or_else(|| panic!("{p:?}"))).collect();
            let clear = RobotModel::CMUNITED99.half_size_m + crate::geom::BallModel::GOLF.radius_m;
            let waiting: Vec<_> = at.iter().filter(|a| a.length() < circle).collect();
            assert!(matches!(waiting[..], [w] if w.x < -clear && w.y.abs() < 1e-3), "{plans:?}");
            assert!(at.iter().all(|a| a.x < 0.0), "{plans:?}");
            // Taken: one kicker shoots, the rest keep their places.
            let plans = Team::default().plan(&cfg, s, &[], Restart::Kickoff { ours: true, taken: true });
            let kickers: Vec<_> = plans.iter().filter(|p| matches!(p.task, Task::Shoot { .. })).collect();
            assert_eq!(kickers.len(), 1, "{plans:?}");
            assert!(plans.iter().filter_map(|p| target(p.task)).all(|at| at.x < 0.0 && at.length() > circle));
        });
        // Stop: every robot at the stop distance from the ball or further, on the field, the
        // ball in the middle, against a wall or in a corner.
        let (hx, hy) = (FieldGeometry::ROBOCUP99.half_length(), FieldGeometry::ROBOCUP99.half_width());
        for ball in [
            Vec2::ZERO,
            Vec2::new(0.3, hy - 0.03),
            Vec2::new(-hx + 0.03, -hy + 0.03),
            Vec2::new(hx - 0.05, 0.1),
        ] {
            scene_of(ball, Vec2::ZERO, &ours, &[Vec2::new(0.3, 0.0)], |s| {
                let cfg = StrategyConfig::default();
                let plans = Team::default().plan(&cfg, s, &[], Restart::Stop);
                for p in &plans {
                    let Task::Cover { target: at, .. } = p.task else {
                        panic!("{p:?} goes for the ball under stop")
                    };
                    assert!(
                        (at - ball).length() >= cfg.restart.stop_distance_m,
                        "{p:?} near the ball at {ball}"
                    );
                    assert!(at.x.abs() < hx && at.y.abs() < hy, "{p:?} off the field");
                }
            });
        }
    }

    #[test]
    fn at_a_penalty_everyone_but_the_kicker_and_the_keeper_stands_behind_the_ball() {
        let ours = [
            belief(0, -1.2, 0.0),
            belief(1, -0.6, 0.1),
            belief(2, 0.2, 0.3),
            belief(3, 0.9, -0.3),
            belief(4, -0.9, 0.5),
        ];
        let cfg = StrategyConfig::default();
        let (hx, hy) = (FieldGeometry::ROBOCUP99.half_length(), FieldGeometry::ROBOCUP99.half_width());
        let robot = RobotModel::CMUNITED99;
        let on_field = |at: Vec2| at.x.abs() < hx && at.y.abs() < hy;
        let behind = cfg.restart.penalty_behind_m;
        // Ours, at their penalty mark: the kicker behind the ball facing their goal, the
        // keeper keeping goal, the others 1 m behind the ball.
        let mark = Vec2::new(hx - 0.45, 0.0);
        scene_of(mark, Vec2::ZERO, &ours, &[Vec2::new(hx - 0.1, 0.0)], |s| {
            for taken in [false, true] {
                let mut team = Team::default();
                let plans = team.plan(&cfg, s, &[], Restart::Penalty { ours: true, taken });
                let keeper = plans.iter().find(|p| p.role == Role::Goalkeeper).expect("a keeper");
                let field: Vec<_> = plans.iter().filter(|p| p.role != Role::Goalkeeper).collect();
                let mut kickers = 0;
                for p in &field {
                    match p.task {
                        Task::Shoot { .. } if taken => kickers += 1,
                        Task::Cover { target, heading }
                            if (target - mark).length() < robot.radius_m() + 0.05 =>
                        {
                            assert!(!taken && target.x < mark.x && heading.abs() < 0.1, "{p:?}");
                            kickers += 1;
                        }
                        Task::Cover { target, .. } => {
                            assert!(target.x <= mark.x - behind + 1e-4 && on_field(target), "{p:?}")
                        }
                        _ => panic!("{p:?} at our penalty, taken {taken}"),
                    }
                }
                assert_eq!(kickers, 1, "{plans:?}");
                assert!(!matches!(keeper.task, Task::Shoot { .. }), "{keeper:?}");
            }
        });
        // Theirs, at our penalty mark: our keeper on its goal line, everybody else 1 m behind
        // the ball as their kicker sees it (toward their goal); nobody goes for the ball.
        for mark in [Vec2::new(-hx + 0.45, 0.0), Vec2::new(-hx + 0.45, 0.2)] {
            scene_of(mark, Vec2::ZERO, &ours, &[Vec2::new(-hx + 0.6, 0.0)], |s| {
                let plans = Team::default().plan(&cfg, s, &[], Restart::Penalty { ours: false, taken: true });
                for p in &plans {
                    let Task::Cover { target, heading } = p.task else {
                        panic!("{p:?} plays at their penalty")
                    };
                    if p.role == Role::Goalkeeper {
                        assert!((target.x - (-hx + robot.half_size_m + 0.01)).abs() < 1e-4, "{p:?}");
                        assert!(target.y.abs() <= FieldGeometry::ROBOCUP99.half_goal(), "{p:?}");
                        assert!((heading.abs() - core::f32::consts::FRAC_PI_2).abs() < 1e-4, "{p:?}");
                    } else {
                        assert!(target.x >= mark.x + behind - 1e-4 && on_field(target), "{p:?}");
                    }
                }
            });
        }
    }

    #[test]
    fn at_a_free_kick_ours_waits_behind_the_ball_and_theirs_is_kept_off() {
        let ours = [belief(0, -1.2, 0.0), belief(1, 0.1, 0.1), belief(2, -0.3, 0.3), belief(3, 0.6, -0.3)];
        let cfg = StrategyConfig::default();
        let hy = FieldGeometry::ROBOCUP99.half_width();
        let robot = RobotModel::CMUNITED99;
        // Against the side wall too: the waiting place stays on the field.
        for ball in [Vec2::new(0.3, 0.1), Vec2::new(0.5, hy - 0.03)] {
            scene_of(ball, Vec2::ZERO, &ours, &[Vec2::new(0.8, 0.0)], |s| {
                let plans =
                    Team::default().plan(&cfg, s, &[], Restart::FreeKick { ours: true, taken: false });
                let near: Vec<_> = plans
                    .iter()
                    .filter(|p| matches!(p.task, Task::Cover { target, .. } if (target - ball).length() < cfg.restart.stop_distance_m))
                    .collect();
                assert_eq!(near.len(), 1, "one kicker waits by the ball: {plans:?}");
                let Task::Cover { target, .. } = near[0].task else { unreachable!() };
                assert!((target - ball).length() >= robot.half_size_m, "{near:?}");
                assert!(target.y.abs() < hy - robot.half_size_m, "{near:?}");
                assert!(
                    plans.iter().all(|p| !matches!(p.task, Task::Shoot { .. } | Task::Intercept)),
                    "{plans:?}"
                );
                let plans =
                    Team::default().plan(&cfg, s, &[], Restart::FreeKick { ours: false, taken: false });
                for p in &plans {
                    let Task::Cover { target, .. } = p.task else { panic!("{p:?} plays at their free kick") };
                    assert!((target - ball).length() >= cfg.restart.stop_distance_m, "{p:?}");
                }
            });
        }
    }
}
