//! The simulator: determinism, no tunnelling, the referee, and a whole 5 v 5 match of the host
//! brain against `chaser`.

use std::hash::{DefaultHasher, Hash, Hasher};

use host::{
    BrainConfig,
    simulation::{Event, SimLoop, demo},
};
use proto::msg::TeamColor;
use sim::{GameEvent, Referee, RefereeConfig, RobotSetup, Scenario, Setup, Sim, SimConfig};

fn scenario(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../sim/scenarios").join(name);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Hash of every body's position and velocity bits after every step of `seconds`.
fn trajectory_hash(s: &Scenario, seconds: f64) -> u64 {
    let mut lp = SimLoop::from_scenario(s, BrainConfig::default()).expect("scenario");
    let mut h = DefaultHasher::new();
    while lp.sim.time() < seconds {
        lp.step();
        let b = lp.sim.ball();
        [b.x, b.y, b.vx, b.vy].map(f32::to_bits).hash(&mut h);
        for r in lp.sim.robots() {
            [r.x, r.y, r.heading, r.vx, r.vy, r.omega].map(f32::to_bits).hash(&mut h);
        }
    }
    lp.score().hash(&mut h);
    h.finish()
}

#[test]
fn same_scenario_and_seed_give_the_same_run_bit_for_bit() {
    let s = scenario("match_vss3.toml");
    let a = trajectory_hash(&s, 20.0);
    assert_eq!(a, trajectory_hash(&s, 20.0), "two runs of one seed differ");
    let mut other = s.clone();
    other.config.seed += 1;
    assert_ne!(a, trajectory_hash(&other, 20.0), "the seed changes nothing: is the noise seeded?");
}

fn lone_ball(x: f32, y: f32, vx: f32, vy: f32, robots: Vec<RobotSetup>) -> Sim {
    let config = SimConfig {
        camera: sim::CameraConfig { miss_probability: 0.0, ..Default::default() },
        ..Default::default()
    };
    Sim::new(config, &Setup { ball_xy: (x, y), ball_velocity: (vx, vy), robots })
}

#[test]
fn a_4_m_s_ball_never_passes_through_a_wall() {
    let f = SimConfig::default().field;
    let r = SimConfig::default().ball.radius;
    // At the long walls, and at the end walls beside the goal mouths, at several angles. The
    // contact solver lets the ball overlap a wall by up to 3 mm during an impact (its slop),
    // never more: a ball that passed through would be metres out.
    for (vx, vy, y0) in [
        (0.0, 4.0, 0.0),
        (0.0, -4.0, 0.0),
        (4.0, 0.0, 0.5),
        (-4.0, 0.0, -0.5),
        (2.83, 2.83, 0.3),
        (-2.83, -2.83, -0.3),
    ] {
        let mut sim = lone_ball(0.0, y0, vx, vy, vec![]);
        let mut bounced = false;
        for _ in 0..600 {
            sim.step();
            let b = sim.ball();
            assert!(b.y.abs() <= f.half_width() - r + 0.003, "through a long wall: {b:?}");
            if b.y.abs() > f.goal_width / 2.0 {
                assert!(b.x.abs() <= f.half_length() - r + 0.003, "through an end wall: {b:?}");
            }
            bounced |= b.vx * vx + b.vy * vy < 0.0;
        }
        assert!(bounced, "the ball at ({vx}, {vy}) never came back off the wall");
    }
}

#[test]
fn a_4_m_s_ball_never_passes_through_a_robot() {
    let robot = RobotSetup { team: TeamColor::Blue, id: 0, x: 0.5, y: 0.0, heading: 0.4 };
    for (y0, vy) in [(0.0, 0.0), (0.04, 0.0), (-0.05, 0.0), (0.3, -0.6)] {
        let mut sim = lone_ball(-0.5, y0, 4.0, vy, vec![robot]);
        let mut hit = false;
        for _ in 0..240 {
            sim.step();
            let b = sim.ball();
            let r = sim.robot(TeamColor::Blue, 0).expect("robot");
            let local_x = (b.x - r.x) * r.heading.cos() + (b.y - r.y) * r.heading.sin();
            let local_y = -(b.x - r.x) * r.heading.sin() + (b.y - r.y) * r.heading.cos();
            let hs = sim.config().robot.model.half_size_m;
            assert!(local_x.abs() > hs || local_y.abs() > hs, "ball centre inside the robot: {b:?} {r:?}");
            hit |= b.vx < 0.0;
        }
        assert!(hit, "the ball from y {y0} never bounced off the robot");
    }
}

fn referee_sim(ball: (f32, f32), v: (f32, f32)) -> (Sim, Referee) {
    let robots = vec![
        RobotSetup { team: TeamColor::Yellow, id: 0, x: -0.5, y: 0.5, heading: 0.0 },
        RobotSetup { team: TeamColor::Blue, id: 0, x: 0.5, y: 0.5, heading: 0.0 },
    ];
    let sim = Sim::new(SimConfig::default(), &Setup { ball_xy: ball, ball_velocity: v, robots });
    let rules = RefereeConfig { half_duration_s: 8.0, halves: 2, ..RefereeConfig::default() };
    (sim, Referee::new(rules))
}

fn run(sim: &mut Sim, r: &mut Referee, seconds: f64) -> Vec<GameEvent> {
    let mut out = Vec::new();
    let end = sim.time() + seconds;
    while sim.time() < end && !r.finished() {
        sim.step();
        out.extend(r.step(sim));
    }
    out
}

#[test]
fn a_goal_is_scored_counted_and_restarted_from_the_centre() {
    // Yellow attacks +x in the first half: a ball rolled into the +x goal is yellow's.
    let (mut sim, mut r) = referee_sim((1.0, 0.05), (2.0, 0.0));
    let ev = run(&mut sim, &mut r, 1.0);
    assert!(matches!(ev.first(), Some(GameEvent::Goal { team: TeamColor::Yellow, .. })), "{ev:?}");
    assert!(matches!(ev.get(1), Some(GameEvent::Kickoff { .. })), "{ev:?}");
    assert_eq!(r.score(), [1, 0]);
    let b = sim.ball();
    assert!(b.x.abs() < 0.01 && b.y.abs() < 0.01 && b.speed() < 0.01, "ball back on the centre spot: {b:?}");
    // Kickoff spots: each team in its own half.
    assert!(sim.robot(TeamColor::Yellow, 0).expect("y").x < 0.0);
    assert!(sim.robot(TeamColor::Blue, 0).expect("b").x > 0.0);
}

#[test]
fn a_ball_wide_of_the_goal_is_no_goal() {
    let (mut sim, mut r) = referee_sim((1.0, 0.5), (2.0, 0.0));
    let ev = run(&mut sim, &mut r, 1.0);
    assert!(!ev.iter().any(|e| matches!(e, GameEvent::Goal { .. })), "{ev:?}");
    assert_eq!(r.score(), [0, 0]);
}

#[test]
fn a_stuck_ball_is_restarted_as_a_free_ball_after_5_s() {
    let (mut sim, mut r) = referee_sim((-0.9, -0.4), (0.0, 0.0));
    let ev = run(&mut sim, &mut r, 4.9);
    assert!(ev.is_empty(), "{ev:?}");
    let ev = run(&mut sim, &mut r, 0.2);
    assert!(matches!(ev.as_slice(), [GameEvent::FreeBall { .. }]), "{ev:?}");
    let b = sim.ball();
    let f = sim.config().field;
    assert!((b.x + f.half_length() / 2.0).abs() < 1e-3 && (b.y + f.half_width() / 2.0).abs() < 1e-3, "{b:?}");
}

#[test]
fn halves_change_ends_and_the_match_ends() {
    let (mut sim, mut r) = referee_sim((0.0, 0.3), (0.0, 0.0));
    assert_eq!(r.attack_sign(TeamColor::Yellow), 1.0);
    let ev = run(&mut sim, &mut r, 8.1);
    assert!(ev.iter().any(|e| matches!(e, GameEvent::HalfTime { .. })), "{ev:?}");
    assert_eq!((r.half(), r.attack_sign(TeamColor::Yellow)), (2, -1.0));
    assert!(sim.robot(TeamColor::Yellow, 0).expect("y").x > 0.0, "yellow now defends +x");
    let ev = run(&mut sim, &mut r, 9.0);
    assert!(ev.iter().any(|e| matches!(e, GameEvent::FullTime { .. })), "{ev:?}");
    assert!(r.finished());
}

#[test]
fn a_robot_in_a_goal_is_pushed_out() {
    let (mut sim, mut r) = referee_sim((0.0, 0.0), (0.0, 0.0));
    let f = sim.config().field;
    sim.place_robot(TeamColor::Blue, 0, f.half_length() + 0.08, 0.0, 0.0);
    let ev = run(&mut sim, &mut r, 0.05);
    assert!(
        ev.iter().any(|e| matches!(e, GameEvent::RobotOutOfGoal { team: TeamColor::Blue, id: 0, .. })),
        "{ev:?}"
    );
    assert!(sim.robot(TeamColor::Blue, 0).expect("b").x < f.half_length());
}

#[test]
fn the_host_brain_plays_a_whole_5_v_5_match_against_chaser() {
    // The first match from seed 12 up with goals, so that the goal checks below check
    // something (a pinned seed's goals came and went with every change of play: seed 11's, then
    // 12's, then 14's). Our team scores in most matches, so a run of eight without a goal fails.
    let play = |seed: u64| {
        let mut lp = demo::chaser_match(seed, 60.0);
        lp.run_until(200.0);
        lp
    };
    let lp = (12..20)
        .map(play)
        .find(|lp| lp.score().iter().sum::<u32>() > 0)
        .expect("eight matches without a goal");
    assert!(lp.finished(), "the match did not end");
    assert!((lp.sim.time() - 120.0).abs() < 0.01, "two halves of 60 s: {}", lp.sim.time());
    let games: Vec<&GameEvent> =
        lp.events.iter().filter_map(|e| if let Event::Game(g) = e { Some(g) } else { None }).collect();
    assert_eq!(games.iter().filter(|g| matches!(g, GameEvent::HalfTime { .. })).count(), 1);
    assert!(matches!(games.last(), Some(GameEvent::FullTime { .. })));
    let goals = games.iter().filter(|g| matches!(g, GameEvent::Goal { .. })).count() as u32;
    assert_eq!(goals, lp.score()[0] + lp.score()[1], "every goal counted once");
    // Both teams played: every robot touched the ball or moved from its kickoff spot.
    let touches = lp.events.iter().filter(|e| matches!(e, Event::Field(sim::SimEvent::Touch { .. }))).count();
    assert!(touches > 10, "hardly anyone touched the ball: {touches}");
    assert_eq!(lp.rejected_commands, 0);
    for r in lp.sim.robots() {
        let core = lp.sim.robot_core(r.team, r.id).expect("core");
        assert!(
            core.link().stats().accepted > 1000,
            "{:?} {} heard too little: {:?}",
            r.team,
            r.id,
            core.link().stats()
        );
    }
    // Every goal has its last touch recorded, and the summary reports it: own goals (a goal
    // against a team last touched by that team) can be counted from outside.
    assert_eq!(lp.goal_touches.len() as u32, goals, "a last touch for every goal");
    assert!(goals > 0, "a match of 2 x 60 s with no goal checks nothing of the goals");
    let json = host::simulation::summary::Summary::of(&lp, 0.0).to_json();
    assert_eq!(json.matches("\"type\":\"goal\"").count() as u32, goals, "{json}");
    // The goals in order, each with its last touch.
    let mut rest = json.as_str();
    for touch in &lp.goal_touches {
        let at = rest.find("\"type\":\"goal\"").expect("a goal event");
        rest = &rest[at..];
        let end =
            rest.find('}').map_or(rest.len(), |e| rest[e + 1..].find('}').map_or(rest.len(), |f| e + f + 2));
        let event = &rest[..end];
        let expect = match touch {
            Some((team, robot)) => {
                let name = if *team == TeamColor::Yellow { "yellow" } else { "blue" };
                format!("\"last_touch\":{{\"team\":\"{name}\",\"robot\":{robot}}}")
            }
            None => "\"last_touch\":null".to_string(),
        };
        assert!(event.contains(&expect), "{event} lacks {expect}");
        rest = &rest[1..];
    }
    // The full team plays: every one of our robots was given a role.
    for id in 0..5 {
        assert!(lp.brain.team().role(id).is_some(), "robot {id} has no role");
    }
}

/// The radio's sends, losses and which sends were lost, and a hash of every detection frame, for
/// a loop that sends the same bytes every step, with or without rendering.
fn radio_and_camera(render: bool) -> (sim::RadioStats, u64) {
    let setup = demo::default_setup();
    let mut sim = Sim::new(SimConfig { seed: 11, ..SimConfig::default() }, &setup);
    if render {
        let field = sim.config().field;
        sim.enable_rendering(sim::render::Renderer::new(sim::render::RenderConfig::default(), &field));
    }
    let mut h = DefaultHasher::new();
    let mut rendered = 0;
    while sim.time() < 5.0 {
        if let Some(f) = sim.step() {
            (f.t_capture_s.to_bits(), f.ball().map(|b| (b.x_m.to_bits(), b.y_m.to_bits()))).hash(&mut h);
            for r in f.robots() {
                (r.team, r.id, r.x_m.to_bits(), r.y_m.to_bits(), r.heading_rad.to_bits()).hash(&mut h);
            }
            sim.send_radio(TeamColor::Yellow, &[0]);
        }
        rendered += usize::from(sim.take_rendered().is_some());
    }
    assert_eq!(rendered > 0, render, "rendering on: {render}, frames rendered: {rendered}");
    (sim.radio_stats(TeamColor::Yellow), h.finish())
}

#[test]
fn the_brain_seeing_through_pixels_loses_the_same_radio_frames() {
    // The whole loop: with the pixel pipeline on, the brain ticks on its vision's frames
    // (rendered at the camera's rate), and its radio loses the same sends as without.
    let setup = demo::default_setup();
    let run = |pixels: bool| {
        let mut lp =
            SimLoop::new(SimConfig { seed: 5, ..SimConfig::default() }, &setup, BrainConfig::default());
        if pixels {
            lp = lp.with_pixel_vision(sim::render::RenderConfig::default());
        }
        lp.run_until(5.0);
        (lp.frames, lp.sim.radio_stats(TeamColor::Yellow))
    };
    let (frames, plain) = run(false);
    let (frames_px, with_pixels) = run(true);
    assert!(plain.lost > 0 && frames > 250, "too few sends or losses to tell: {plain:?}");
    assert_eq!(frames, frames_px, "the brain ticked on a different number of frames");
    assert_eq!(plain, with_pixels, "the loop's radio losses changed with the pixel pipeline on");
}

#[test]
fn rendering_changes_neither_the_radio_losses_nor_the_camera_noise() {
    let (plain, camera_plain) = radio_and_camera(false);
    let (with_pixels, camera_with_pixels) = radio_and_camera(true);
    assert!(plain.sent > 250 && plain.lost > 0, "too few sends or losses to tell: {plain:?}");
    assert_eq!(plain, with_pixels, "the radio's loss pattern changed when rendering was turned on");
    assert_eq!(camera_plain, camera_with_pixels, "the camera's noise changed when rendering was turned on");
}

#[test]
fn a_scenario_hands_our_team_to_the_strategy_with_a_pinned_role() {
    let text = |strategy: &str, role: &str| {
        format!(
            "duration_s = 4.0\nopponent = \"idle\"\nstrategy = \"{strategy}\"\n[ball]\nposition = [0.5, 0.2]\n\
             [[robots]]\nteam = \"yellow\"\nid = 0\npose = [-1.2, 0.0, 0.0]\n\
             [[robots]]\nteam = \"yellow\"\nid = 1\npose = [-0.3, -0.4, 0.0]\nrole = \"{role}\"\n\
             [[robots]]\nteam = \"yellow\"\nid = 2\npose = [-0.3, 0.3, 0.0]\n"
        )
    };
    let s = Scenario::parse(&text("full", "goalie")).expect("scenario");
    let mut lp = SimLoop::from_scenario(&s, BrainConfig::default()).expect("loop");
    // Robot 1 keeps goal though robot 0 stands nearer it; robot 0 plays another role. It is
    // judged on how near our goal line it came, not where it is at the end: the attacker may
    // score at once, the ball come back off the goal's back (a scenario has no referee to
    // restart) and the goalkeeper go out to clear it. It starts in our half: from 0.3 m up
    // the field it met that ball, rolling the length of the field, before it reached its line.
    let mut nearest = f32::INFINITY;
    while lp.sim.time() < s.duration_s {
        lp.run_until(lp.sim.time() + 0.1);
        nearest = nearest.min(lp.sim.robot(TeamColor::Yellow, 1).expect("robot 1").x);
    }
    assert!(nearest < -1.05, "the pinned goalie never went to our goal: nearest x {nearest}");
    use host::strategy::roles::Role;
    assert_eq!(lp.brain.team().role(1), Some(Role::Goalkeeper));
    assert_ne!(lp.brain.team().role(0), Some(Role::Goalkeeper));
    // Unknown names are refused, named.
    let e = SimLoop::from_scenario(
        &Scenario::parse(&text("fll", "goalie")).expect("parses"),
        BrainConfig::default(),
    )
    .expect_err("unknown strategy");
    assert!(e.contains("fll"), "{e}");
    let e = SimLoop::from_scenario(
        &Scenario::parse(&text("full", "keeper")).expect("parses"),
        BrainConfig::default(),
    )
    .expect_err("unknown role");
    assert!(e.contains("keeper"), "{e}");
}
