//! The simulator's contacts are real: `touch` fires at contact, not at rapier's speculative
//! distance; a ball passing near a robot is not pushed by a contact that never happens; and
//! robot-robot contacts are reported.

use proto::{CommandFrame, RobotCommand, msg::TeamColor};
use sim::{RobotSetup, Setup, Sim, SimConfig, SimEvent};

fn config() -> SimConfig {
    // No camera misses and no radio loss: the tests are about contacts.
    SimConfig {
        camera: sim::CameraConfig { miss_probability: 0.0, ..Default::default() },
        radio: sim::RadioConfig { loss_probability: 0.0, ..Default::default() },
        ..Default::default()
    }
}

fn robot(team: TeamColor, id: u8, x: f32, y: f32, heading: f32) -> RobotSetup {
    RobotSetup { team, id, x, y, heading }
}

fn touches(events: &[SimEvent]) -> usize {
    events.iter().filter(|e| matches!(e, SimEvent::Touch { .. })).count()
}

#[test]
fn a_ball_at_rest_near_a_robot_does_not_touch_it() {
    let c = config();
    let (hs, r) = (c.robot.model.half_size_m, c.ball.radius);
    for gap in [0.0029, 0.01, 0.029] {
        let setup = Setup {
            ball_xy: (hs + r + gap, 0.0),
            robots: vec![robot(TeamColor::Yellow, 0, 0.0, 0.0, 0.0)],
            ..Default::default()
        };
        let mut sim = Sim::new(c, &setup);
        sim.run_until(1.0);
        let events = sim.take_events();
        assert_eq!(touches(&events), 0, "a ball {gap} m from the face touched: {events:?}");
    }
}

#[test]
fn touch_fires_within_a_millimetre_of_contact() {
    let c = config();
    let (hs, r) = (c.robot.model.half_size_m, c.ball.radius);
    for speed in [0.2, 0.5, 1.5, 3.0] {
        let setup = Setup {
            ball_xy: (hs + r + 0.03, 0.01),
            ball_velocity: (-speed, 0.0),
            robots: vec![robot(TeamColor::Yellow, 0, 0.0, 0.0, 0.0)],
        };
        let mut sim = Sim::new(c, &setup);
        let mut fired = None;
        while sim.time() < 2.0 && fired.is_none() {
            sim.step();
            if touches(&sim.take_events()) > 0 {
                let b = sim.ball();
                fired = Some(b.x - hs - r);
            }
        }
        let gap = fired.unwrap_or_else(|| panic!("a {speed} m/s ball never touched"));
        assert!(gap <= 0.001, "at {speed} m/s, touch fired {:.1} mm before contact", gap * 1000.0);
    }
}

#[test]
fn a_ball_passing_2_to_19_mm_from_a_robot_is_not_deflected() {
    let c = config();
    let (hs, r) = (c.robot.model.half_size_m, c.ball.radius);
    let sides = [(0.0f32, hs), (core::f32::consts::FRAC_PI_4, c.robot.model.radius_m())];
    for ((heading, reach), gap) in sides.into_iter().flat_map(|s| [0.002, 0.005, 0.019].map(|g| (s, g))) {
        // Along +x past the robot's side (or past its corner when it is turned 45°).
        let y = reach + r + gap;
        let setup = Setup {
            ball_xy: (-0.5, y),
            ball_velocity: (1.5, 0.0),
            robots: vec![robot(TeamColor::Yellow, 0, 0.0, 0.0, heading)],
        };
        let mut sim = Sim::new(c, &setup);
        let mut max_vy = 0.0f32;
        while sim.time() < 0.7 {
            sim.step();
            max_vy = max_vy.max(sim.ball().vy.abs());
        }
        let b = sim.ball();
        let rb = sim.robot(TeamColor::Yellow, 0).expect("robot");
        assert!(b.x > 0.3, "the ball got past: {b:?}");
        assert!(
            max_vy < 0.01,
            "heading {heading}, gap {gap}: deflected {max_vy} m/s sideways with no contact"
        );
        assert!(rb.x.hypot(rb.y) < 1e-4, "heading {heading}, gap {gap}: the robot was shoved to {rb:?}");
        assert_eq!(touches(&sim.take_events()), 0);
    }
}

#[test]
fn robots_that_collide_are_reported_with_the_impulse() {
    let c = config();
    let setup = Setup {
        ball_xy: (1.0, 0.6),
        robots: vec![robot(TeamColor::Yellow, 0, -0.3, 0.0, 0.0), robot(TeamColor::Blue, 2, 0.0, 0.0, 0.0)],
        ..Default::default()
    };
    let mut sim = Sim::new(c, &setup);
    let mut seq = 0u16;
    let mut contacts = Vec::new();
    while sim.time() < 1.5 {
        if sim.step().is_some() {
            let mut f = CommandFrame { team: TeamColor::Yellow as u8, seq, ..Default::default() };
            seq += 1;
            let cmd = RobotCommand { robot_id: 0, v_left_mm_s: 600, v_right_mm_s: 600, ..Default::default() };
            f.robots.push(cmd).expect("room");
            let mut out = [0; proto::downlink::MAX_WIRE_LEN];
            let bytes = f.to_wire(&mut out).expect("frame");
            sim.send_radio(TeamColor::Yellow, bytes);
        }
        contacts.extend(sim.take_events().into_iter().filter(|e| matches!(e, SimEvent::Contact { .. })));
    }
    // The first impact, then maybe others as the pushed robot slows and is caught again.
    let Some(&SimEvent::Contact { t, impulse_n_s, .. }) = contacts.first() else {
        panic!("no contact; robots {:?}", sim.robots().collect::<Vec<_>>())
    };
    for c in &contacts {
        assert!(
            matches!(c, SimEvent::Contact { a: (TeamColor::Yellow, 0), b: (TeamColor::Blue, 2), .. }),
            "{c:?}"
        );
    }
    let (t, impulse_n_s) = (&t, &impulse_n_s);
    // 15 cm apart after the 30 cm start: about 0.3 s at 0.6 m/s, after the wheels spin up.
    assert!(*t > 0.2 && *t < 1.2, "{t}");
    assert!(*impulse_n_s > 0.0, "{impulse_n_s}");
}

#[test]
fn a_ball_passing_a_post_is_not_bounced_by_it() {
    // Balls across each goal mouth along the end wall, 1–8 mm clear of the post's corner, at
    // 1–4 m/s: none touches it, and none is turned (a speculative contact is linearised along
    // its normal at the step's start, and at a corner the ball passing tangentially was stopped
    // and bounced by it: 3 mm clear at 3.7 m/s, it left at 2.4 m/s the other way).
    let c = config();
    let (hl, hg, r) = (c.field.half_length(), c.field.half_goal(), c.ball.radius);
    for clear in [0.001f32, 0.003, 0.008] {
        for speed in [1.0f32, 2.5, 4.0] {
            for (sx, sy) in [(-1.0f32, 1.0f32), (1.0, -1.0)] {
                let x = sx * (hl - r - clear);
                let setup =
                    Setup { ball_xy: (x, -sy * 0.05), ball_velocity: (0.0, sy * speed), robots: vec![] };
                let mut sim = Sim::new(c, &setup);
                while sim.ball().y * sy < hg + 0.1 {
                    let before = sim.ball();
                    sim.step();
                    let b = sim.ball();
                    assert!(
                        b.vx.abs() < 1e-3 && b.vy * sy > 0.0 && (b.vy - before.vy).abs() < 0.05,
                        "{clear} m clear at {speed} m/s ({sx}, {sy}): turned, {before:?} -> {b:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_end_wall_is_smooth_up_to_the_post() {
    // Balls along the end wall towards the post, beside the mouth, at 20–70° to the wall: each
    // bounces off the face as off any wall (the normal speed turned at the restitution, the
    // speed along the wall kept within friction's share), never thrown off a corner that the
    // wall's pieces might leave on the face.
    let c = config();
    let (hl, hg, r) = (c.field.half_length(), c.field.half_goal(), c.ball.radius);
    for (k, angle) in [20f32, 35.0, 50.0, 70.0].into_iter().enumerate() {
        for side in [-1.0f32, 1.0] {
            let a = angle.to_radians();
            let (speed, aim_y) = (3.0, hg + 0.025 + 0.01 * k as f32);
            let v = (side * speed * a.sin(), -speed * a.cos());
            let from = (side * (hl - r) - v.0 * 0.1, aim_y - v.1 * 0.1);
            let setup = Setup { ball_xy: from, ball_velocity: v, robots: vec![] };
            let mut sim = Sim::new(c, &setup);
            let before = sim.ball();
            let mut after = None;
            for _ in 0..60 {
                sim.step();
                let b = sim.ball();
                if b.vx * side < 0.0 {
                    after = Some(b);
                    break;
                }
            }
            let b = after.unwrap_or_else(|| panic!("{angle}° {side}: no bounce"));
            let e = -b.vx / before.vx;
            assert!((e - 0.6).abs() < 0.05, "{angle}° {side}: normal speed kept {e}: {b:?}");
            let along = b.vy / before.vy;
            assert!((0.6..=1.0).contains(&along), "{angle}° {side}: along-wall speed kept {along}: {b:?}");
        }
    }
}

#[test]
fn a_fast_ball_that_glances_a_robot_within_one_step_touches_it() {
    // At 2-4 m/s a ball moves 8-17 mm a step: one that meets a robot's face or corner and is
    // gone again within the step is as much a touch as a slow one (the last touch decides
    // whose goal it is).
    let c = config();
    let (mut deflected, mut missed) = (0, Vec::new());
    for speed in [2.0f32, 3.0, 4.0] {
        for k in 0..=40 {
            let y = -0.12 + 0.006 * k as f32;
            for heading in [0.0f32, 0.3, core::f32::consts::FRAC_PI_4] {
                let setup = Setup {
                    ball_xy: (-0.4, y),
                    ball_velocity: (speed, 0.0),
                    robots: vec![robot(TeamColor::Yellow, 0, 0.0, 0.0, heading)],
                };
                let mut sim = Sim::new(c, &setup);
                let (mut touched, mut hit) = (false, false);
                // Until the ball is past the robot or back, before any wall.
                while sim.time() < 0.5 && (-0.45..0.3).contains(&sim.ball().x) {
                    sim.step();
                    touched |= touches(&sim.take_events()) > 0;
                    let b = sim.ball();
                    hit |= b.vy.abs() > 0.02 || b.vx < 0.5 * speed;
                }
                deflected += usize::from(hit);
                if hit && !touched {
                    missed.push((speed, y, heading));
                }
            }
        }
    }
    assert!(deflected > 100, "only {deflected} balls met the robot: the layout is wrong");
    assert!(missed.is_empty(), "{} of {deflected} deflections raised no touch: {missed:?}", missed.len());
}

#[test]
fn a_bounce_loses_the_same_along_wall_speed_wherever_in_a_step_it_falls() {
    // A ball into the long wall at 3.2 m/s, 1.45 m/s along it, started at 24 points across
    // one step's travel: the wall's friction takes sim::BALL_WALL_FRICTION × the normal
    // impulse, 0.15 × the normal speed (here under a third of the along-wall speed), every
    // time. Rapier's own friction, bounded by its speculative contact's share of the impulse,
    // kept 70–96 % by the phase alone.
    let c = config();
    let (vt, vn) = (1.45f32, 3.2f32);
    let kept: Vec<f32> = (0..24)
        .map(|k| {
            let y = 0.5 + k as f32 * vn / c.physics_hz as f32 / 24.0;
            let mut sim = Sim::new(c, &Setup { ball_xy: (0.0, y), ball_velocity: (vt, vn), robots: vec![] });
            let mut before = sim.ball();
            for _ in 0..240 {
                sim.step();
                let b = sim.ball();
                if b.vy < 0.0 {
                    return b.vx / before.vx;
                }
                before = b;
            }
            panic!("start y {y}: no bounce");
        })
        .collect();
    let (lo, hi) = kept.iter().fold((f32::INFINITY, 0f32), |(lo, hi), &k| (lo.min(k), hi.max(k)));
    assert!(hi - lo < 0.005, "along-wall speed kept varies with the phase: {lo:.3}..{hi:.3}");
    let model = 1.0 - 0.15 * vn / vt;
    assert!((lo - model).abs() < 0.02, "kept {lo:.3}, the filter's model {model:.3}");
}
