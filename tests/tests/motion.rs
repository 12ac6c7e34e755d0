//! The skills on the simulator over the whole legal field (its default noise and latency, the
//! firmware in the loop): fewer seeded trials than the `motion_trials` bench, which measures the
//! figures in host/README.md. The marks here are floors that hold today, so that a change that
//! makes a skill worse fails; where they are below the targets of host/README.md, the README
//! says so.

use host::{
    BrainConfig,
    simulation::{
        Event,
        trials::{self, Keeper},
    },
};
use sim::Scenario;

#[test]
fn goto_settles_within_2_cm_and_10_degrees_of_the_requested_pose() {
    let n = 60;
    let ok = (0..n).filter(|&s| trials::goto(s, 0, BrainConfig::default()).arrived_s.is_some()).count();
    assert!(ok as f64 >= 0.95 * n as f64, "settled in {ok}/{n}");
}

#[test]
fn goto_never_touches_static_robots_on_the_way() {
    let n = 60;
    let runs: Vec<_> =
        (0..n).map(|s| trials::goto(10_000 + s, 1 + (s % 3) as usize, BrainConfig::default())).collect();
    for (s, o) in runs.iter().enumerate() {
        assert_eq!(o.obstacles, 1 + s % 3, "seed {}: every obstacle placed", 10_000 + s);
    }
    let clean = runs.iter().filter(|o| !o.contact).count();
    let arrived = runs.iter().filter(|o| o.arrived_s.is_some()).count();
    assert_eq!(clean, runs.len(), "no contact in {clean}/{n}");
    assert!(arrived as f64 >= 0.7 * n as f64, "and still got there: {arrived}/{n}");
}

#[test]
fn intercept_touches_rolling_balls_on_time() {
    let runs: Vec<_> = (0..300)
        .map(|s| trials::intercept(20_000 + s, BrainConfig::default()))
        .filter(|r| r.feasible)
        .take(60)
        .collect();
    assert!(runs.len() >= 50, "only {} feasible", runs.len());
    let touched = runs.iter().filter(|r| r.touched_s.is_some()).count();
    assert!(touched as f64 >= 0.95 * runs.len() as f64, "touched {touched}/{}", runs.len());
    let mut gaps: Vec<f64> = runs
        .iter()
        .filter_map(|r| Some(((f64::from(r.t_hat_s?) - r.touched_s?) / r.touched_s?).abs()))
        .collect();
    gaps.sort_by(f64::total_cmp);
    let median = gaps[gaps.len() / 2];
    assert!(median <= 0.12, "median |T-hat - t| / t = {median}");
}

#[test]
fn shoot_scores_into_an_open_goal_and_never_into_ours() {
    let n = 40;
    let shots: Vec<_> = (0..n).map(|s| trials::shoot(30_000 + s, BrainConfig::default())).collect();
    let goals = shots.iter().filter(|s| s.goal_s.is_some()).count();
    assert!(goals as f64 >= 0.8 * n as f64, "goals {goals}/{n}");
    assert!(shots.iter().all(|s| !s.own_goal), "an own goal: {shots:?}");
}

#[test]
fn the_goalkeeper_keeps_out_balls_rolling_along_our_goal_line() {
    // Each ball comes along the end wall from beside a post (the scrambles at our goal line);
    // a goalie that covers it from upfield swerves round it, turns a corner into its way and
    // deflects it in (33 of the first 40 kept out so).
    let n = 40;
    let kept =
        (0..n).filter(|&k| trials::goal_line(60_000 + k, BrainConfig::default(), Keeper::Goalkeeper)).count();
    assert!(kept >= 38, "kept out {kept}/{n}");
}

#[test]
fn a_target_outside_the_field_is_moved_and_reported() {
    let text = r#"
duration_s = 5.0
[ball]
position = [0.0, -0.6]
[[robots]]
team = "yellow"
id = 0
pose = [-0.5, 0.0, 0.0]
task = { goto = [0.5, 0.74, 90.0] }
[[robots]]
team = "blue"
id = 0
pose = [0.5, 0.2, 0.0]
"#;
    let s = Scenario::parse(text).expect("valid: the field check is the robot's, not the file's");
    let mut lp = host::simulation::SimLoop::from_scenario(&s, BrainConfig::default()).expect("scenario");
    lp.run_until(s.duration_s);
    let adjusted = lp.events.iter().find_map(|e| match e {
        Event::Brain(host::brain::Note::TargetAdjusted { used, .. }) => Some(*used),
        _ => None,
    });
    let used = adjusted.expect("the adjustment is reported");
    let (field, robot) = (lp.brain.config().field, lp.brain.config().robot);
    assert!(used.y < field.half_width() - robot.half_size_m, "moved inside the field: {used}");
    let json = host::simulation::summary::Summary::of(&lp, 0.0).to_json();
    assert!(json.contains("\"type\":\"target_adjusted\""), "{json}");
    // It then drives to the reachable pose instead.
    let r = lp.sim.robot(proto::msg::TeamColor::Yellow, 0).expect("robot");
    assert!((r.x - used.x).hypot(r.y - used.y) < 0.03, "{r:?} vs {used}");
}

#[test]
fn non_finite_tasks_are_refused_and_never_become_wheel_commands() {
    let setup = host::simulation::demo::default_setup();
    let mut lp = host::simulation::SimLoop::new(sim::SimConfig::default(), &setup, BrainConfig::default());
    lp.brain
        .set_task(0, host::brain::Task::Goto { target: host::geom::Vec2::new(f32::NAN, 0.0), heading: 0.0 });
    lp.run_until(1.0);
    assert!(lp.events.iter().any(|e| matches!(e, Event::Brain(host::brain::Note::TaskRefused { id: 0 }))));
    assert_eq!(lp.rejected_commands, 0, "nothing non-finite reached the packer");
    let r = lp.sim.robot(proto::msg::TeamColor::Yellow, 0).expect("robot");
    assert!((r.x + 0.8).abs() < 0.01 && (r.y + 0.2).abs() < 0.01, "the robot stayed put: {r:?}");
}
