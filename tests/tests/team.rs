//! The team never pushes the ball towards its own goal from behind it (issue 12): for each skill
//! and role, a robot on the ball's upfield side (between the ball and their goal) does its job,
//! and the ball is never driven towards our goal.

use host::{
    BrainConfig,
    brain::Task,
    geom::Vec2,
    simulation::{Event, SimLoop},
    strategy::{Variant, roles::Role},
};
use proto::msg::TeamColor;
use sim::{GameEvent, RobotSetup, Setup, SimConfig};

/// Our robot 0 at `robot` (field frame, we attack +x) facing `heading`, the ball at rest at
/// `ball`; `give` hands it its task or role; runs `seconds`. Returns how far the ball went
/// towards our goal at most (m, from where it started) and whether it went in, until the first
/// goal (as a referee's restart would end the play: a goal scored at their end may bounce back
/// out of the net and roll the length of the field).
fn run(robot: Vec2, heading: f32, ball: Vec2, seconds: f64, give: impl FnOnce(&mut SimLoop)) -> (f32, bool) {
    let setup = Setup {
        ball_xy: (ball.x, ball.y),
        ball_velocity: (0.0, 0.0),
        robots: vec![RobotSetup { team: TeamColor::Yellow, id: 0, x: robot.x, y: robot.y, heading }],
    };
    let mut lp = SimLoop::new(SimConfig::default(), &setup, BrainConfig::default());
    give(&mut lp);
    let mut back = 0.0f32;
    let first_goal = |lp: &SimLoop| {
        lp.events.iter().find_map(|e| match e {
            Event::Game(GameEvent::Goal { team, .. }) => Some(*team),
            _ => None,
        })
    };
    while lp.sim.time() < seconds && first_goal(&lp).is_none() {
        lp.step();
        back = back.max(ball.x - lp.sim.ball().x);
    }
    (back, first_goal(&lp) == Some(TeamColor::Blue))
}

/// Balls over our half and the middle, near the walls too; the robot 20 cm upfield of each,
/// a little off the line, facing our goal.
fn cases() -> Vec<(Vec2, Vec2)> {
    let mut v = Vec::new();
    for x in [-1.0f32, -0.6, -0.2, 0.3] {
        for y in [-0.6f32, -0.25, 0.0, 0.3, 0.62] {
            let ball = Vec2::new(x, y);
            let robot = Vec2::new(x + 0.2, (y + 0.04).clamp(-0.65, 0.65));
            v.push((ball, robot));
        }
    }
    v
}

/// Runs every case with `task` for `seconds` and returns the ones in which the ball went more
/// than `allowed` m towards our goal (or in), each printed.
fn pushed_back(task: impl Fn(Vec2) -> Task, seconds: f64, allowed: f32) -> Vec<String> {
    let mut bad = Vec::new();
    for (ball, robot) in cases() {
        let (back, own) = run(robot, core::f32::consts::PI, ball, seconds, |lp| {
            assert!(lp.brain.set_task(0, task(ball)));
        });
        if own || back > allowed {
            bad.push(format!(
                "ball at {ball}, robot at {robot}: the ball went {back:.3} m towards our goal{}",
                if own { ", in" } else { "" }
            ));
        }
    }
    println!("{} of {} cases push the ball back:\n  {}", bad.len(), cases().len(), bad.join("\n  "));
    bad
}

// No case pushes the ball back (issue 12). Some did (8 covers, 6 shots) while the simulator let
// a robot's torque stand from step to step and the controller steered on the heading the robot
// had rather than the one it would have when the command took hold: a robot going round the
// ball at close range turned past its way and swept the ball with a corner. (The shots'
// count also took in goals that bounced back out of the net: a run now ends at its first goal.)

#[test]
fn a_cover_from_the_upfield_side_goes_round_the_ball() {
    // To a place on the ball's goal side, the straight way through the ball.
    let bad =
        pushed_back(|ball| Task::Cover { target: Vec2::new(ball.x - 0.35, ball.y), heading: 0.0 }, 4.0, 0.01);
    assert!(bad.is_empty(), "{} cases push the ball back", bad.len());
}

#[test]
fn a_shot_from_the_upfield_side_never_drives_the_ball_towards_our_goal() {
    let bad = pushed_back(|_| Task::Shoot { target: Vec2::new(1.37, 0.0) }, 6.0, 0.03);
    assert!(bad.is_empty(), "{} cases push the ball back", bad.len());
}

#[test]
fn the_goalkeeper_and_the_defender_never_put_the_ball_in_our_goal() {
    for role in [Role::Goalkeeper, Role::Defender] {
        // A slow ball in and around our box, the robot upfield of it.
        for (bx, by) in [(-1.2f32, 0.0f32), (-1.15, 0.2), (-1.25, -0.15), (-1.0, 0.35), (-0.9, -0.4)] {
            let ball = Vec2::new(bx, by);
            let robot = Vec2::new(bx + 0.25, by * 0.8);
            // The default brain plays the full team; the role is pinned.
            assert_eq!(BrainConfig::default().strategy.variant, Variant::Full);
            let (_, own) = run(robot, core::f32::consts::PI, ball, 6.0, |lp| {
                assert!(lp.brain.set_role(0, role));
            });
            assert!(!own, "{role:?} with the ball at {ball}, starting at {robot}: an own goal");
        }
    }
}

/// The ball at rest at `ball`, our robot 0 at `goalie` facing along its goal line (+y), their
/// robot 0 at `opponent` (x, y, heading), field frame (m, rad).
fn goalie_and_opponent(ball: (f32, f32), goalie: (f32, f32), opponent: (f32, f32, f32)) -> Setup {
    let (x, y) = goalie;
    let (ox, oy, heading) = opponent;
    Setup {
        ball_xy: ball,
        ball_velocity: (0.0, 0.0),
        robots: vec![
            RobotSetup { team: TeamColor::Yellow, id: 0, x, y, heading: core::f32::consts::FRAC_PI_2 },
            RobotSetup { team: TeamColor::Blue, id: 0, x: ox, y: oy, heading },
        ],
    }
}

/// Where our goalkeeper (robot 0, starting in the middle of its line) is after 2 s, with an
/// opponent standing still by our post at (−1.20, −0.45) and the ball at rest by the end wall
/// beside the goal below it, behind the goalie's line: it goes to block the ball at the post.
/// Also whether the goalie's body touched the opponent's.
fn goalie_by_a_crowded_post(contests: bool) -> (Vec2, bool) {
    let setup = goalie_and_opponent((-1.345, -0.33), (-1.27, 0.0), (-1.20, -0.45, 0.0));
    let mut brain = BrainConfig::default();
    brain.strategy.goalkeeper.contests_opponents = contests;
    let mut lp = SimLoop::new(SimConfig::default(), &setup, brain);
    assert!(lp.brain.set_role(0, Role::Goalkeeper));
    let mut contact = false;
    while lp.sim.time() < 2.0 {
        lp.step();
        contact |= lp.sim.robot_in_contact(TeamColor::Yellow, 0);
    }
    let r = lp.sim.robot(TeamColor::Yellow, 0).expect("our goalie");
    (Vec2::new(r.x, r.y), contact)
}

#[test]
fn the_goalkeeper_gets_to_its_post_past_an_opponent_standing_by_it() {
    // Kept off the opponent by a robot's clearance (31 cm), the goalie stopped short of the post
    // while opponents walked the ball in past it; it keeps off them as far as bodies touching.
    let (at, contact) = goalie_by_a_crowded_post(true);
    assert!(at.y < -0.15, "the goalie stands at {at}, short of the post");
    assert!(!contact, "kept off as far as bodies touching, it still does not touch the opponent");
    let (kept_off, _) = goalie_by_a_crowded_post(false);
    println!("contesting: {at}; kept off: {kept_off}");
    assert!(kept_off.y > at.y + 0.05, "kept off by the clearance it stands at {kept_off}, as near as {at}");
}

/// Our goalkeeper (robot 0) at its post facing along its line, the ball at rest against the end
/// wall beside the goal at its back, and the simulator's chaser behind the ball pushing it along
/// the wall into our goal mouth. Runs `seconds`; whether the ball went in.
fn goalie_pushed_at_its_post(brace: bool, seconds: f64) -> bool {
    let setup =
        goalie_and_opponent((-1.33, -0.40), (-1.27, -0.245), (-1.28, -0.52, core::f32::consts::FRAC_PI_2));
    let mut brain = BrainConfig::default();
    if !brace {
        brain.strategy.goalkeeper.brace_towards_line_deg = -1.0;
    }
    let mut lp = SimLoop::new(SimConfig::default(), &setup, brain).with_opponent(sim::Opponent::Chaser);
    assert!(lp.brain.set_role(0, Role::Goalkeeper));
    while lp.sim.time() < seconds {
        lp.step();
        if lp.events.iter().any(|e| matches!(e, Event::Game(GameEvent::Goal { .. }))) {
            return true;
        }
    }
    false
}

#[test]
fn the_goalkeeper_pushed_at_its_post_presses_back_and_keeps_the_ball_out() {
    // Braked only, the goalie was pushed along its line with the ball, and the ball went in
    // behind it (the scrums at our goal line, issue 12).
    assert!(!goalie_pushed_at_its_post(true, 10.0), "braced, the goalie let the ball in");
    assert!(
        goalie_pushed_at_its_post(false, 5.0),
        "braked only, it kept the ball out: the case tests nothing"
    );
}
