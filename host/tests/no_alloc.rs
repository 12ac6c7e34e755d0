//! After warm-up, a brain tick of a 5 v 5 game allocates nothing: its output is fixed-size and
//! every buffer inside (the ball's predicted trajectory, the tracks, the command history) is
//! reused. Counted by a global allocator that counts this thread's allocations.

// A counting allocator has to implement the unsafe `GlobalAlloc` trait; it only forwards to
// the system allocator and bumps a thread-local counter.
#![allow(unsafe_code)]

use std::{
    alloc::{GlobalAlloc, Layout, System},
    cell::Cell,
};

use host::{Brain, GameCommand, GameState, Note, Task, geom::Vec2};
use proto::msg::{BallDetection, DetectionFrame, RobotDetection, TeamColor};

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: every call is forwarded unchanged to `System`, which upholds the trait's contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: the caller's layout is passed on as given.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: as for `alloc` and `dealloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Frame `i` of a game: five robots a side moving on circles, a ball rolling and bouncing.
fn frame(i: u32) -> DetectionFrame {
    let t = f64::from(i) / 60.0;
    let mut f = DetectionFrame::empty(i, t);
    let s = t as f32;
    let x = -1.2 + ((0.8 * s) % 2.4);
    f.set_ball(BallDetection { x_m: x, y_m: 0.5 * (0.7 * s).sin(), confidence: 1.0 });
    for k in 0..5u8 {
        let a = 0.5 * s + f32::from(k);
        let (cx, cy) = (-0.9 + 0.45 * f32::from(k), 0.3 * (f32::from(k) - 2.0) / 2.0);
        let heading = proto::geom::wrap_angle(a + core::f32::consts::FRAC_PI_2);
        f.push_robot(RobotDetection::new(
            TeamColor::Yellow,
            cx + 0.2 * a.cos(),
            cy + 0.2 * a.sin(),
            Some(k),
            Some(heading),
        ));
        f.push_robot(RobotDetection::new(TeamColor::Blue, -cx, -cy - 0.1, None, None));
    }
    f
}

#[test]
fn a_tick_after_warm_up_allocates_nothing() {
    let mut brain = Brain::default();
    let tasks = [
        Task::ChaseBall,
        Task::Intercept,
        Task::Shoot { target: Vec2::new(1.37, 0.0) },
        Task::Goto { target: Vec2::new(2.0, 0.9), heading: 1.0 },
        Task::Stop,
    ];
    for (id, task) in tasks.into_iter().enumerate() {
        assert!(brain.set_task(id as u8, task));
    }
    let running = GameState::RUNNING;
    let halt = GameState::new(GameCommand::Halt, 1.0);
    // Phases of the game after warm-up: play; the ball hidden for 1 s (lost, then found again);
    // robot 2 unseen for 1 s (its track dropped, then made again); a halt; a frame refused.
    let frames: Vec<(DetectionFrame, GameState)> = (0..900u32)
        .map(|i| {
            let mut f = frame(i);
            if (300..360).contains(&i) {
                f.ball_seen = 0;
            }
            if (420..480).contains(&i) {
                let keep: Vec<RobotDetection> =
                    f.robots().iter().copied().filter(|r| r.id() != Some(2)).collect();
                f.robot_count = 0;
                for r in keep {
                    f.push_robot(r);
                }
            }
            if i == 600 {
                f.t_capture_s = f64::NAN;
            }
            (f, if (540..570).contains(&i) { halt } else { running })
        })
        .collect();
    // Warm-up: the buffers grow to their working size (the command history holds 0.5 s).
    for (f, g) in &frames[..120] {
        brain.tick(f, g);
    }
    let before = allocations();
    let (mut commands, mut refused, mut halted, mut robot2_back) = (0, 0, 0, 0);
    for (i, (f, g)) in frames.iter().enumerate().skip(120) {
        let out = brain.tick(f, g);
        commands += out.commands.commands().len();
        robot2_back += usize::from(i >= 500 && out.commands.commands().iter().any(|c| c.robot_id == 2));
        refused += usize::from(out.notes.iter().any(|n| matches!(n, Note::FrameRefused { .. })));
        halted += usize::from(
            g == &halt && out.commands.commands().iter().all(|c| c.left_m_s == 0.0 && c.right_m_s == 0.0),
        );
    }
    let during = allocations() - before;
    assert_eq!((refused, halted), (1, 30), "the phases happened");
    assert!(robot2_back > 300, "robot 2 tracked and commanded again once back: {robot2_back}");
    assert!(commands > 770 * 4, "robots commanded: {commands}");
    assert_eq!(during, 0, "{during} allocations in 780 ticks");
}

#[test]
fn vision_after_warm_up_allocates_nothing() {
    use host::vision::{
        FrameRef, PixelFormat, Vision, VisionConfig,
        lut::{ColorCalibration, SIM_CALIBRATION},
    };
    use sim::{
        RobotSetup, Setup, Sim, SimConfig,
        render::{RenderConfig, Renderer},
    };
    let robots = (0..5u8)
        .flat_map(|id| {
            let f = f32::from(id);
            [TeamColor::Yellow, TeamColor::Blue].map(|team| RobotSetup {
                team,
                id,
                x: -1.0 + 0.5 * f,
                y: if team == TeamColor::Yellow { 0.35 } else { -0.35 },
                heading: 0.6 * f,
            })
        })
        .collect();
    let setup = Setup { ball_xy: (0.1, 0.05), ball_velocity: (0.4, 0.1), robots };
    let mut sim = Sim::new(SimConfig::default(), &setup);
    let render = RenderConfig::default();
    sim.enable_rendering(Renderer::new(render, &sim.config().field));
    let mut frames = Vec::new();
    while frames.len() < 12 {
        sim.step();
        if let Some(f) = sim.take_rendered() {
            frames.push(f);
        }
    }
    let colors = ColorCalibration::parse(SIM_CALIBRATION).expect("calibration");
    let mut vision = Vision::new(VisionConfig::default(), &colors, render.camera).expect("vision");
    let mut seen = 0;
    let mut counted = 0;
    for (i, f) in frames.iter().enumerate() {
        let frame = FrameRef::new(PixelFormat::Yuyv, f.width, f.height, &f.yuyv).expect("frame");
        let before = allocations();
        let d = vision.process(&frame, i as f64 / 60.0, i as u32).expect("vision");
        // The first frames size the buffers.
        if i >= 4 {
            counted += allocations() - before;
        }
        seen += d.robots().len();
    }
    assert!(seen >= 12 * 9, "the robots are seen: {seen}");
    assert_eq!(counted, 0, "allocations after warm-up");
}
