//! Scenario files: a TOML description of one run (field, duration, seed, ball, robots and
//! their tasks, the opponent team, and optionally match rules). Every key is checked: an
//! unknown key, a missing or impossible value is an error that names it, and nothing runs
//! half-configured. The format is documented in sim/README.md.

use std::path::Path;

use proto::{MAX_ROBOTS, msg::TeamColor};
use serde::Deserialize;

use crate::{FieldGeometry, Opponent, RefereeConfig, RobotSetup, Setup, SimConfig, field::PRESETS};

/// Why a scenario was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ScenarioError(pub String);

fn err<T>(msg: impl Into<String>) -> Result<T, ScenarioError> {
    Err(ScenarioError(msg.into()))
}

/// A task for one of our robots; the host's motion control carries it out.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum TaskSpec {
    /// Drive to a pose: `[x m, y m, heading degrees]`.
    Goto([f32; 3]),
    /// Intercept the ball.
    Intercept,
    /// Intercept the ball and kick it towards a point: `[x m, y m]`.
    Shoot([f32; 2]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FieldSpec {
    preset: Option<String>,
    length: Option<f32>,
    width: Option<f32>,
    goal_width: Option<f32>,
    goal_depth: Option<f32>,
    wall_thickness: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BallSpec {
    position: [f32; 2],
    #[serde(default)]
    velocity: [f32; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSpec {
    team: String,
    id: u8,
    pose: [f32; 3],
    task: Option<TaskSpec>,
    role: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MatchSpec {
    half_duration_s: f64,
    #[serde(default = "two")]
    halves: u8,
    #[serde(default = "yes")]
    switch_sides: bool,
}

fn two() -> u8 {
    2
}
fn yes() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    duration_s: Option<f64>,
    #[serde(default)]
    seed: u64,
    opponent: Option<String>,
    our_team: Option<String>,
    strategy: Option<String>,
    field: Option<FieldSpec>,
    ball: BallSpec,
    #[serde(rename = "match")]
    match_rules: Option<MatchSpec>,
    #[serde(default)]
    robots: Vec<RobotSpec>,
}

/// The longest run a scenario may ask for, s of sim time (ten hours).
pub const MAX_DURATION_S: f64 = 36_000.0;
/// The fastest ball a scenario may start, m/s (a hard kick is 4–6 m/s; SSL caps shots at 6.5).
pub const MAX_BALL_SPEED_M_S: f32 = 10.0;

/// A checked scenario, ready to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The simulator's configuration (field and seed from the file, the rest defaults).
    pub config: SimConfig,
    /// Starting state.
    pub setup: Setup,
    /// Sim time to run, s.
    pub duration_s: f64,
    /// The team our host brain plays.
    pub our_team: TeamColor,
    /// The team the simulator plays against us.
    pub opponent: Opponent,
    /// Match rules, when the scenario is a match under the referee.
    pub referee: Option<RefereeConfig>,
    /// Tasks of our robots, by id.
    pub tasks: Vec<(u8, TaskSpec)>,
    /// The team strategy our robots without a task play (the host names them: `full`, …);
    /// `None`: robots without a task chase the ball.
    pub strategy: Option<String>,
    /// Roles pinned on our robots, by id (the host names them: `goalie`, …).
    pub roles: Vec<(u8, String)>,
}

fn team(name: &str, key: &str) -> Result<TeamColor, ScenarioError> {
    match name {
        "yellow" => Ok(TeamColor::Yellow),
        "blue" => Ok(TeamColor::Blue),
        other => err(format!("{key} = \"{other}\": expected \"yellow\" or \"blue\"")),
    }
}

fn finite(key: &str, values: &[f32]) -> Result<(), ScenarioError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => err(format!("{key}: {v} is not a finite number")),
        None => Ok(()),
    }
}

impl Scenario {
    /// Reads and checks a scenario file.
    ///
    /// # Errors
    /// The file cannot be read, is not valid TOML, has an unknown key, or a missing or
    /// impossible value; the message names the file and the key.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = camera::text_file::read(path, "scenario").map_err(|e| ScenarioError(e.to_string()))?;
        Self::parse(&text).map_err(|e| ScenarioError(format!("{}: {e}", path.display())))
    }

    /// Parses and checks scenario text.
    ///
    /// # Errors
    /// As [`load`](Self::load).
    pub fn parse(text: &str) -> Result<Self, ScenarioError> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError(e.to_string()))?;
        let field = build_field(file.field)?;
        let our_team = team(file.our_team.as_deref().unwrap_or("yellow"), "our_team")?;
        let opponent = match file.opponent.as_deref() {
            None => Opponent::Idle,
            Some(name) => Opponent::from_name(name).ok_or_else(|| {
                ScenarioError(format!("opponent = \"{name}\": expected \"idle\", \"chaser\" or \"wall\""))
            })?,
        };
        let referee = match file.match_rules {
            None => None,
            Some(m) => {
                if !(m.half_duration_s.is_finite() && m.half_duration_s > 0.0) {
                    return err(format!("match.half_duration_s = {}: must be positive", m.half_duration_s));
                }
                if m.halves == 0 {
                    return err("match.halves = 0: must be at least 1");
                }
                Some(RefereeConfig {
                    half_duration_s: m.half_duration_s,
                    halves: m.halves,
                    switch_sides: m.switch_sides,
                    ..RefereeConfig::default()
                })
            }
        };
        let duration_s = match (file.duration_s, &referee) {
            (Some(d), _) if !(d.is_finite() && d > 0.0 && d <= MAX_DURATION_S) => {
                return err(format!("duration_s = {d}: expected more than 0 and at most {MAX_DURATION_S} s"));
            }
            (Some(d), _) => d,
            (None, Some(r)) if r.half_duration_s * f64::from(r.halves) > MAX_DURATION_S => {
                return err(format!(
                    "match: {} halves of {} s is over {MAX_DURATION_S} s of play",
                    r.halves, r.half_duration_s
                ));
            }
            (None, Some(r)) => r.half_duration_s * f64::from(r.halves),
            (None, None) => return err("duration_s is missing (or give a [match] table)"),
        };
        let config = SimConfig { field, seed: file.seed, ..SimConfig::default() };
        let hs = config.robot.model.half_size_m;
        let (hl, hw) = (field.half_length(), field.half_width());

        let b = &file.ball;
        finite("ball.position", &b.position)?;
        finite("ball.velocity", &b.velocity)?;
        let speed = b.velocity[0].hypot(b.velocity[1]);
        if speed > MAX_BALL_SPEED_M_S {
            return err(format!(
                "ball.velocity = {:?}: {speed} m/s, expected at most {MAX_BALL_SPEED_M_S} m/s",
                b.velocity
            ));
        }
        let r_ball = config.ball.radius;
        if b.position[0].abs() > hl - r_ball || b.position[1].abs() > hw - r_ball {
            return err(format!("ball.position = {:?} is outside the field", b.position));
        }

        let mut robots: Vec<RobotSetup> = Vec::new();
        let mut tasks = Vec::new();
        let mut roles = Vec::new();
        for (i, r) in file.robots.iter().enumerate() {
            let key = format!("robots[{i}]");
            let t = team(&r.team, &format!("{key}.team"))?;
            finite(&format!("{key}.pose"), &r.pose)?;
            let [x, y, heading_deg] = r.pose;
            if x.abs() > hl - hs || y.abs() > hw - hs {
                return err(format!("{key}.pose = {:?}: the robot is outside the field", r.pose));
            }
            if robots.iter().any(|o| o.team == t && o.id == r.id) {
                return err(format!("{key}.id = {}: two robots of team {} have this id", r.id, r.team));
            }
            if let Some(o) = robots.iter().position(|o| (o.x - x).hypot(o.y - y) < 2.0 * hs) {
                return err(format!("{key}.pose = {:?} overlaps robots[{o}]", r.pose));
            }
            if (b.position[0] - x).hypot(b.position[1] - y) < hs + r_ball {
                return err(format!("{key}.pose = {:?} overlaps the ball", r.pose));
            }
            if robots.iter().filter(|o| o.team == t).count() >= MAX_ROBOTS {
                return err(format!("{key}: more than {MAX_ROBOTS} robots in team {}", r.team));
            }
            if let Some(task) = r.task {
                if t != our_team {
                    return err(format!("{key}.task: only our team's robots ({our_team:?}) take tasks"));
                }
                check_task(&key, &task)?;
                tasks.push((r.id, task));
            }
            if let Some(role) = &r.role {
                if t != our_team {
                    return err(format!("{key}.role: only our team's robots ({our_team:?}) take roles"));
                }
                if r.task.is_some() {
                    return err(format!("{key}: a robot takes a task or a role, not both"));
                }
                if file.strategy.is_none() {
                    return err(format!(
                        "{key}.role = \"{role}\": roles need a strategy (strategy = \"full\")"
                    ));
                }
                roles.push((r.id, role.clone()));
            }
            robots.push(RobotSetup { team: t, id: r.id, x, y, heading: heading_deg.to_radians() });
        }
        let setup = Setup {
            ball_xy: (b.position[0], b.position[1]),
            ball_velocity: (b.velocity[0], b.velocity[1]),
            robots,
        };
        Ok(Self {
            config,
            setup,
            duration_s,
            our_team,
            opponent,
            referee,
            tasks,
            strategy: file.strategy,
            roles,
        })
    }
}

fn check_task(key: &str, task: &TaskSpec) -> Result<(), ScenarioError> {
    match task {
        TaskSpec::Goto(p) => finite(&format!("{key}.task.goto"), p),
        TaskSpec::Shoot(p) => finite(&format!("{key}.task.shoot"), p),
        TaskSpec::Intercept => Ok(()),
    }
}

fn build_field(spec: Option<FieldSpec>) -> Result<FieldGeometry, ScenarioError> {
    let Some(spec) = spec else { return Ok(FieldGeometry::ROBOCUP99) };
    let mut f = match spec.preset.as_deref() {
        None => FieldGeometry::ROBOCUP99,
        Some(name) => FieldGeometry::preset(name).ok_or_else(|| {
            let names: Vec<&str> = PRESETS.iter().map(|p| p.0).collect();
            ScenarioError(format!("field.preset = \"{name}\": expected one of {names:?}"))
        })?,
    };
    for (slot, v) in [
        (&mut f.length, spec.length),
        (&mut f.width, spec.width),
        (&mut f.goal_width, spec.goal_width),
        (&mut f.goal_depth, spec.goal_depth),
        (&mut f.wall_thickness, spec.wall_thickness),
    ] {
        if let Some(v) = v {
            *slot = v;
        }
    }
    f.validate().map_err(|e| ScenarioError(e.to_string()))?;
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
duration_s = 4.0
seed = 3
opponent = "chaser"
[field]
preset = "vss3"
[ball]
position = [0.1, 0.0]
[[robots]]
team = "yellow"
id = 0
pose = [-0.4, 0.0, 0.0]
task = { goto = [0.3, 0.2, 90.0] }
[[robots]]
team = "blue"
id = 0
pose = [0.4, 0.0, 180.0]
"#;

    fn error_of(text: &str) -> String {
        Scenario::parse(text).expect_err("must be refused").0
    }

    #[test]
    fn a_good_scenario_parses() {
        let s = Scenario::parse(GOOD).expect("valid");
        assert_eq!(s.config.field, FieldGeometry::VSS3);
        assert_eq!((s.duration_s, s.config.seed, s.opponent), (4.0, 3, Opponent::Chaser));
        assert_eq!(s.tasks, vec![(0, TaskSpec::Goto([0.3, 0.2, 90.0]))]);
        assert!((s.setup.robots[1].heading - core::f32::consts::PI).abs() < 1e-6);
    }

    #[test]
    fn bad_input_names_the_key_or_value() {
        assert!(error_of(&GOOD.replace("seed = 3", "seed = 3\ncolour = 1")).contains("colour"));
        assert!(error_of(&GOOD.replace("duration_s = 4.0", "duration_s = -1.0")).contains("duration_s"));
        assert!(error_of(&GOOD.replace("duration_s = 4.0\n", "")).contains("duration_s"));
        assert!(error_of(&GOOD.replace("\"vss3\"", "\"vss9\"")).contains("vss9"));
        assert!(
            error_of(&GOOD.replace("[-0.4, 0.0, 0.0]", "[-2.0, 0.0, 0.0]")).contains("outside the field")
        );
        assert!(
            error_of(&GOOD.replace("[0.4, 0.0, 180.0]", "[-0.35, 0.05, 0.0]")).contains("overlaps robots[0]")
        );
        assert!(error_of(&GOOD.replace("\"chaser\"", "\"rusher\"")).contains("rusher"));
        assert!(error_of(&GOOD.replace("team = \"blue\"", "team = \"green\"")).contains("green"));
        assert!(error_of(&GOOD.replace("position = [0.1, 0.0]", "position = [0.1]")).contains("position"));
        assert!(error_of(&GOOD.replace("goto = [0.3, 0.2, 90.0]", "fly = [1.0]")).contains("fly"));
        assert!(
            error_of(&GOOD.replace("preset = \"vss3\"", "preset = \"vss3\"\ngoal_width = 5.0"))
                .contains("goal_width")
        );
        assert!(error_of(&GOOD.replace("[0.1, 0.0]", "[-0.38, 0.0]")).contains("overlaps the ball"));
    }

    #[test]
    fn inputs_outside_their_ranges_are_refused_with_the_range() {
        let e = error_of(&GOOD.replace("duration_s = 4.0", "duration_s = 1e12"));
        assert!(e.contains("duration_s = 1000000000000") && e.contains("36000"), "{e}");
        let m = GOOD.replace("duration_s = 4.0\n", "") + "[match]\nhalf_duration_s = 30000.0\nhalves = 2\n";
        assert!(error_of(&m).contains("over 36000 s"), "{}", error_of(&m));
        let e = error_of(
            &GOOD.replace("position = [0.1, 0.0]", "position = [0.1, 0.0]\nvelocity = [500.0, 0.0]"),
        );
        assert!(e.contains("500 m/s") && e.contains("at most 10"), "{e}");
        let e = error_of(&GOOD.replace(
            "preset = \"vss3\"",
            "length = 1e6\nwidth = 1.3\ngoal_width = 0.4\ngoal_depth = 0.1\nwall_thickness = 0.05",
        ));
        assert!(e.contains("field.length") && e.contains("0.5 to 15"), "{e}");
        let e = error_of(&GOOD.replace(
            "preset = \"vss3\"",
            "length = 0.3\nwidth = 1.3\ngoal_width = 0.4\ngoal_depth = 0.1\nwall_thickness = 0.05",
        ));
        assert!(e.contains("field.length = 0.3"), "{e}");
    }

    #[test]
    fn a_file_that_never_ends_is_refused_without_reading_it_all() {
        let e = Scenario::load(Path::new("/dev/zero")).expect_err("/dev/zero");
        assert!(e.0.contains("over 1048576 bytes"), "{e}");
    }

    #[test]
    fn a_missing_file_is_named() {
        let e = Scenario::load(Path::new("/no/such/scenario.toml")).expect_err("missing");
        assert!(e.0.contains("/no/such/scenario.toml"), "{e}");
    }
}
