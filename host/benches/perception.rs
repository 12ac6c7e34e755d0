//! Perception speed (criterion): the vision pipeline on a 640x480 YUYV frame with 10 robots and
//! a ball, beside a plain copy of the same frame (the ratio is the figure to watch across
//! machines), and one world-model update (ball filter, trackers for 10 robots, latency
//! compensation of our 5) for 11 objects.
//!
//! `cargo bench -p host --bench perception`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use host::{
    geom::{FieldGeometry, RobotModel},
    vision::{ColorCalibration, FrameRef, PixelFormat, Vision, VisionConfig, lut::SIM_CALIBRATION},
    world::{WorldConfig, WorldModel},
};
use proto::msg::TeamColor;
use sim::{
    RobotSetup, Setup, Sim, SimConfig,
    render::{RenderConfig, Renderer},
};

fn scene() -> Setup {
    let mut robots = Vec::new();
    for id in 0..5u8 {
        let f = f32::from(id);
        robots.push(RobotSetup {
            team: TeamColor::Yellow,
            id,
            x: -1.1 + 0.5 * f,
            y: 0.4 - 0.1 * f,
            heading: 0.7 * f,
        });
        robots.push(RobotSetup {
            team: TeamColor::Blue,
            id,
            x: -1.0 + 0.5 * f,
            y: -0.45 + 0.05 * f,
            heading: -0.5 * f,
        });
    }
    Setup { ball_xy: (0.15, 0.05), ball_velocity: (0.3, 0.2), robots }
}

/// The bench frame as `camera` sees it, and the vision for that camera.
fn frame_and_vision(camera: camera::Camera) -> (sim::render::RenderedFrame, Vision) {
    let mut sim = Sim::new(SimConfig::default(), &scene());
    let render = RenderConfig { camera, ..RenderConfig::default() };
    sim.enable_rendering(Renderer::new(render, &sim.config().field));
    let frame = loop {
        sim.step();
        if let Some(f) = sim.take_rendered() {
            break f;
        }
    };
    let colors = ColorCalibration::parse(SIM_CALIBRATION).expect("calibration");
    let vision = Vision::new(VisionConfig::default(), &colors, camera).expect("vision");
    (frame, vision)
}

fn benches(c: &mut Criterion) {
    let (frame, mut vision) = frame_and_vision(RenderConfig::default().camera);
    let f = FrameRef::new(PixelFormat::Yuyv, frame.width, frame.height, &frame.yuyv).expect("frame");
    let det = vision.process(&f, 0.0, 0).expect("vision");
    assert!(det.ball().is_some() && det.robots().len() == 10, "the bench frame must show everything");

    let mut copy = vec![0u8; frame.yuyv.len()];
    c.bench_function("copy 640x480 YUYV frame", |b| b.iter(|| copy.copy_from_slice(black_box(&frame.yuyv))));
    c.bench_function("vision 640x480 YUYV, 10 robots + ball", |b| {
        b.iter(|| vision.process(black_box(&f), 0.0, 0).expect("vision"))
    });
    // The simulator's renderer drawing that frame (for `--vision pixels`).
    let sim = Sim::new(SimConfig::default(), &scene());
    let mut renderer = Renderer::new(RenderConfig::default(), &sim.config().field);
    let (ball, robots): (_, Vec<_>) = (sim.ball(), sim.robots().collect());
    let mut rng = <rand_pcg::Pcg64 as rand::SeedableRng>::seed_from_u64(1);
    c.bench_function("render 640x480 YUYV, 10 robots + ball", |b| {
        b.iter(|| renderer.render(black_box(&ball), &robots, sim.config(), 0.0, &mut rng))
    });

    // A common SSL camera size: the same field, twice the resolution across.
    let base = RenderConfig::default().camera;
    let big = camera::Camera {
        width: 1280,
        height: 1024,
        fx: 2.0 * base.fx,
        fy: 2.0 * base.fy,
        cx: 640.0,
        cy: 512.0,
        ..base
    };
    let (big_frame, mut big_vision) = frame_and_vision(big);
    let bf =
        FrameRef::new(PixelFormat::Yuyv, big_frame.width, big_frame.height, &big_frame.yuyv).expect("frame");
    let big_det = big_vision.process(&bf, 0.0, 0).expect("vision");
    assert!(big_det.ball().is_some() && big_det.robots().len() == 10, "the big frame must show everything");
    let mut big_copy = vec![0u8; big_frame.yuyv.len()];
    c.bench_function("copy 1280x1024 YUYV frame", |b| {
        b.iter(|| big_copy.copy_from_slice(black_box(&big_frame.yuyv)))
    });
    c.bench_function("vision 1280x1024 YUYV, 10 robots + ball", |b| {
        b.iter(|| big_vision.process(black_box(&bf), 0.0, 0).expect("vision"))
    });

    // The world model on a stream of frames of the same 11 objects.
    let mut world = WorldModel::new(WorldConfig::default(), RobotModel::CMUNITED99, FieldGeometry::ROBOCUP99);
    let mut t = 0.0;
    let mut next = det;
    c.bench_function("world model update, 11 objects", |b| {
        b.iter(|| {
            t += 1.0 / 60.0;
            next.t_capture_s = t;
            world.update(black_box(&next), TeamColor::Yellow, 1.0, None);
            world.record_commands((0..5).map(|id| (id, 0.5, 0.6)));
        })
    });
}

criterion_group!(perception, benches);
criterion_main!(perception);
