//! The drive's physics: wheel forces act only in the step they are applied in. A robot that
//! has turned and is then driven straight goes straight, and a turn on the spot settles at the
//! turn rate its wheel speeds give.

use proto::{CommandFrame, RobotCommand, msg::TeamColor};
use sim::{RobotSetup, Setup, Sim, SimConfig};

fn config() -> SimConfig {
    // No camera misses and no radio loss: every command arrives.
    SimConfig {
        camera: sim::CameraConfig { miss_probability: 0.0, ..Default::default() },
        radio: sim::RadioConfig { loss_probability: 0.0, ..Default::default() },
        ..Default::default()
    }
}

/// Runs one robot from the middle of the field with the wheel speeds `wheels(t)` (mm/s) sent
/// on every camera frame until `until_s`; returns its (time, heading, turn rate) each step.
fn drive(until_s: f64, wheels: impl Fn(f64) -> (i16, i16)) -> Vec<(f64, f32, f32)> {
    let setup = Setup {
        ball_xy: (1.2, 0.7),
        robots: vec![RobotSetup { team: TeamColor::Yellow, id: 0, x: -0.6, y: 0.0, heading: 0.0 }],
        ..Default::default()
    };
    let mut sim = Sim::new(config(), &setup);
    let mut seq = 0u16;
    let mut out = Vec::new();
    while sim.time() < until_s {
        if sim.step().is_some() {
            let (l, r) = wheels(sim.time());
            let mut f = CommandFrame { team: TeamColor::Yellow as u8, seq, ..Default::default() };
            seq += 1;
            let cmd = RobotCommand { robot_id: 0, v_left_mm_s: l, v_right_mm_s: r, ..Default::default() };
            f.robots.push(cmd).expect("room");
            let mut buf = [0; proto::downlink::MAX_WIRE_LEN];
            sim.send_radio(TeamColor::Yellow, f.to_wire(&mut buf).expect("frame"));
        }
        let r = sim.robot(TeamColor::Yellow, 0).expect("robot");
        out.push((sim.time(), r.heading, r.omega));
    }
    out
}

#[test]
fn a_robot_driven_straight_after_a_turn_goes_straight() {
    // A left turn for 0.4 s, then both wheels at 0.6 m/s for 0.8 s.
    let run = drive(1.2, |t| if t < 0.4 { (300, 700) } else { (600, 600) });
    let last: Vec<_> = run.iter().filter(|s| s.0 > 0.8).collect();
    let worst_rate = last.iter().map(|s| s.2.abs()).fold(0.0, f32::max);
    let (lo, hi) = last.iter().fold((f32::MAX, f32::MIN), |(lo, hi), s| (lo.min(s.1), hi.max(s.1)));
    // Torque left over from the turn (a torque never cleared between steps) kept the robot
    // swinging at ±3 rad/s here.
    assert!(worst_rate < 0.05, "turn rate {worst_rate} rad/s while driving straight");
    assert!(hi - lo < 0.01, "heading swung over {} rad while driving straight", hi - lo);
}

#[test]
fn a_turn_on_the_spot_settles_at_the_rate_its_wheels_give() {
    // Wheels at ∓0.2 m/s: ω = 0.2 / half track.
    let run = drive(1.5, |_| (-200, 200));
    let half_track = sim::RobotParams::default().model.half_track_m;
    let want = 0.2 / half_track;
    for s in run.iter().filter(|s| s.0 > 0.9) {
        assert!((s.2 - want).abs() < 0.05 * want, "turn rate {} rad/s at {:.3} s, want {want}", s.2, s.0);
    }
}
