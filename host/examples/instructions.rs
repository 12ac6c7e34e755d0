//! The workloads whose instruction counts CI holds to budgets (issue 16, point 3):
//! `scripts/instruction-budget.sh` runs each under callgrind, counting only inside the
//! `measured_*` functions (setup is not counted), and compares the counts with
//! `host/instruction-budgets.txt`. Run alone, it runs one workload and prints nothing but its
//! units.
//!
//! - `brain-tick`: a 5 v 5 brain (the full team) ticking on 3000 frames (50 s of play)
//!   recorded from a simulated match (filter, strategy with SPAR, skills, control, the command
//!   set). Fewer frames stood for one moment of the match, and any change to the simulator
//!   moved the count by the moment it recorded: 600 frames from 10 s in gave 218,125 a tick
//!   and, with the simulator's wall friction changed and the brain not, 359,903.
//! - `vision`: our vision on one rendered 640×480 frame with 10 robots and the ball, 10 times.
//! - `match-second`: one simulated second of the default 5 v 5 match against `chaser`
//!   (physics, firmware cores, camera, both teams, referee).

use std::hint::black_box;

use host::{
    Brain,
    runtime::TickInput,
    simulation::{SimLoop, demo},
    vision::{
        FrameRef, PixelFormat, Vision, VisionConfig,
        lut::{ColorCalibration, SIM_CALIBRATION},
    },
};
use sim::SimConfig;

fn default_match() -> SimLoop {
    demo::chaser_match(SimConfig::default().seed, 60.0)
}

#[inline(never)]
fn measured_brain_ticks(brain: &mut Brain, inputs: &[TickInput]) -> usize {
    inputs
        .iter()
        .map(|i| brain.tick_at(black_box(&i.frame), &i.game, i.received_s).commands.commands().len())
        .sum()
}

#[inline(never)]
fn measured_vision(vision: &mut Vision, frame: &FrameRef<'_>, times: u32) -> usize {
    (0..times).map(|i| vision.process(black_box(frame), 0.0, i).map_or(0, |d| d.robots().len())).sum()
}

#[inline(never)]
fn measured_match_second(lp: &mut SimLoop) -> u64 {
    let until = lp.sim.time() + 1.0;
    lp.run_until(until);
    lp.frames
}

fn main() {
    let workload = std::env::args().nth(1).unwrap_or_default();
    match workload.as_str() {
        "brain-tick" => {
            // 10 s of a match, then the next 3000 frames' inputs (to the end of the first half).
            let mut lp = default_match();
            lp.run_until(10.0);
            let mut inputs = Vec::new();
            while inputs.len() < 3000 {
                let before = lp.frames;
                lp.step();
                if lp.frames != before
                    && let Some(i) = lp.last_input
                {
                    inputs.push(i);
                }
            }
            // A fresh brain configured as the match's (the simulator's field in it).
            let mut brain = Brain::new(*lp.brain.config());
            let n = measured_brain_ticks(&mut brain, &inputs);
            println!("3000 ticks ({n} commands)");
        }
        "vision" => {
            let mut sim = sim::Sim::new(SimConfig::default(), &demo::match_setup(5));
            let render = sim::render::RenderConfig::default();
            sim.enable_rendering(sim::render::Renderer::new(render, &sim.config().field));
            let frame = loop {
                sim.step();
                if let Some(f) = sim.take_rendered() {
                    break f;
                }
            };
            let colors = ColorCalibration::parse(SIM_CALIBRATION).expect("calibration");
            let mut vision = Vision::new(VisionConfig::default(), &colors, render.camera).expect("vision");
            let f = FrameRef::new(PixelFormat::Yuyv, frame.width, frame.height, &frame.yuyv).expect("frame");
            // Warm: the buffers sized.
            vision.process(&f, 0.0, 0).expect("vision");
            let n = measured_vision(&mut vision, &f, 10);
            println!("10 frames ({n} robots)");
        }
        "match-second" => {
            let mut lp = default_match();
            lp.run_until(5.0);
            let frames = measured_match_second(&mut lp);
            println!("1 s of play ({frames} frames so far)");
        }
        other => {
            eprintln!("unknown workload `{other}`: brain-tick, vision or match-second");
            std::process::exit(2);
        }
    }
}
