//! The pixel pipeline end to end: the simulator renders a frame through the camera model (lens
//! distortion, uneven light, pixel noise), the host's vision finds the ball and the robots,
//! and the detections match the simulator's ground truth.

use camera::Camera;
use host::vision::{ColorCalibration, FrameRef, PixelFormat, Vision, VisionConfig, lut::SIM_CALIBRATION};
use proto::msg::TeamColor;
use sim::{
    RobotSetup, Setup, Sim, SimConfig,
    render::{RenderConfig, Renderer},
};

fn scene() -> Setup {
    let mut robots = Vec::new();
    // Ours spread over the field (the corners too, where the lens distorts most); theirs in
    // between. No two robots overlap.
    let ours =
        [(-1.1, 0.55, 0.3), (-0.6, -0.5, 2.0), (-0.2, 0.2, -1.2), (0.3, -0.15, 3.0), (1.1, 0.55, -2.6)];
    let theirs = [(-1.1, -0.55), (-0.6, 0.25), (0.2, 0.5), (0.7, -0.1), (1.1, -0.3)];
    for (id, (&(x, y, h), &(ox, oy))) in ours.iter().zip(&theirs).enumerate() {
        robots.push(RobotSetup { team: TeamColor::Yellow, id: id as u8 + 2, x, y, heading: h });
        robots.push(RobotSetup { team: TeamColor::Blue, id: id as u8, x: ox, y: oy, heading: h + 1.0 });
    }
    Setup { ball_xy: (1.2, -0.65), ball_velocity: (0.0, 0.0), robots }
}

fn first_rendered(sim: &mut Sim) -> sim::render::RenderedFrame {
    for _ in 0..100 {
        sim.step();
        if let Some(f) = sim.take_rendered() {
            return f;
        }
    }
    panic!("no frame rendered")
}

/// The scene on the simulator, one frame rendered through `camera`, and a vision for it.
fn rendered(camera: Camera) -> (Sim, sim::render::RenderedFrame, Vision) {
    let mut sim = Sim::new(SimConfig::default(), &scene());
    sim.enable_rendering(Renderer::new(
        RenderConfig { camera, ..RenderConfig::default() },
        &sim.config().field,
    ));
    let frame = first_rendered(&mut sim);
    let colors = ColorCalibration::parse(SIM_CALIBRATION).expect("calibration");
    let vision = Vision::new(VisionConfig::default(), &colors, camera).expect("vision");
    (sim, frame, vision)
}

fn run(camera: Camera) {
    let (sim, frame, mut vision) = rendered(camera);
    let f = FrameRef::new(PixelFormat::Yuyv, frame.width, frame.height, &frame.yuyv).expect("frame");
    let det = vision.process(&f, frame.t_capture_s, 0).expect("processed");

    let b = sim.ball();
    let seen = det.ball().expect("ball found");
    let err = (seen.x_m - b.x).hypot(seen.y_m - b.y);
    assert!(err < 0.01, "ball off by {err} m: {seen:?} vs {b:?}");

    for truth in sim.robots() {
        let found: Vec<_> = det
            .robots()
            .iter()
            .filter(|d| d.is(truth.team) && (d.x_m - truth.x).hypot(d.y_m - truth.y) < 0.03)
            .collect();
        assert_eq!(found.len(), 1, "{truth:?} seen {} times in {:?}", found.len(), det.robots());
        let d = found[0];
        let pos_err = (d.x_m - truth.x).hypot(d.y_m - truth.y);
        assert!(pos_err < 0.01, "{:?} {} off by {pos_err} m", truth.team, truth.id);
        if truth.team == TeamColor::Yellow {
            assert!(d.id().is_some() && d.heading().is_some(), "{d:?}");
            assert_eq!(d.id, truth.id);
            let h_err = host::geom::wrap(d.heading_rad - truth.heading).abs().to_degrees();
            assert!(h_err < 3.0, "robot {} heading off by {h_err} deg", truth.id);
        } else {
            assert!(d.id().is_none() && d.heading().is_none(), "opponents carry team markers only: {d:?}");
        }
    }
    assert_eq!(det.robots().len(), 10, "{:?}", det.robots());
}

#[test]
fn rendered_frames_give_the_ground_truth_through_the_default_camera() {
    run(Camera::overhead_default());
}

#[test]
fn rendered_frames_give_the_ground_truth_through_a_tilted_distorted_camera() {
    run(Camera {
        k1: -0.15,
        k2: 0.03,
        rotation: [3.08, 0.04, 0.03],
        position: [0.06, -0.04, 3.1],
        ..Camera::overhead_default()
    });
}

#[test]
fn a_frame_of_the_wrong_size_is_refused() {
    let colors = ColorCalibration::parse(SIM_CALIBRATION).expect("calibration");
    let mut vision =
        Vision::new(VisionConfig::default(), &colors, Camera::overhead_default()).expect("vision");
    assert!(FrameRef::new(PixelFormat::Yuyv, 640, 480, &[0; 100]).is_err());
    assert!(FrameRef::new(PixelFormat::Yuyv, 641, 1, &[0; 1282]).is_err());
    let small = vec![0; 320 * 240 * 2];
    let f = FrameRef::new(PixelFormat::Yuyv, 320, 240, &small).expect("consistent");
    assert!(vision.process(&f, 0.0, 0).is_err());
    // A black frame: no ball, no robots, and none invented.
    let black = vec![0; 640 * 480 * 2];
    let f = FrameRef::new(PixelFormat::Yuyv, 640, 480, &black).expect("frame");
    let det = vision.process(&f, 0.0, 0).expect("processed");
    assert!(det.ball().is_none() && det.robots().is_empty());
    // A frame stamped with a time that is no number is refused, not passed on.
    for t in [f64::NAN, f64::INFINITY] {
        let e = vision.process(&f, t, 1).expect_err("bad time");
        assert!(e.to_string().contains("capture time"), "{e}");
    }
}

#[test]
fn the_brain_plays_through_the_pixel_pipeline() {
    // The thin loop again, but our brain sees only rendered pixels through our vision.
    let setup = host::simulation::demo::default_setup();
    let mut lp = host::simulation::SimLoop::new(SimConfig::default(), &setup, host::BrainConfig::default())
        .with_pixel_vision(RenderConfig::default());
    let mut reached = None;
    while lp.sim.time() < 4.0 && reached.is_none() {
        lp.step();
        let (r, b) = (lp.sim.robot(TeamColor::Yellow, 0).expect("robot"), lp.sim.ball());
        let c = lp.sim.config();
        if (r.x - b.x).hypot(r.y - b.y) < c.robot.model.half_size_m + c.ball.radius + 0.01 {
            reached = Some(lp.sim.time());
        }
    }
    assert!(lp.frames > 60, "vision gave the brain {} frames", lp.frames);
    assert!(reached.is_some(), "did not reach the ball through the pixel pipeline");
}

/// YUYV to packed RGB (BT.601), as a camera that delivers RGB would.
fn to_rgb(yuyv: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(yuyv.len() / 2 * 3);
    for q in yuyv.chunks_exact(4) {
        let (u, v) = (f32::from(q[1]) - 128.0, f32::from(q[3]) - 128.0);
        for y in [q[0], q[2]] {
            let y = f32::from(y);
            for c in [y + 1.402 * v, y - 0.344 * u - 0.714 * v, y + 1.772 * u] {
                out.push(c.round().clamp(0.0, 255.0) as u8);
            }
        }
    }
    out
}

#[test]
fn rgb_frames_give_the_same_detections() {
    let (_, frame, mut vision) = rendered(Camera::overhead_default());
    let yuyv = FrameRef::new(PixelFormat::Yuyv, frame.width, frame.height, &frame.yuyv).expect("frame");
    let a = vision.process(&yuyv, 0.0, 0).expect("yuyv");
    let rgb_bytes = to_rgb(&frame.yuyv);
    let rgb = FrameRef::new(PixelFormat::Rgb24, frame.width, frame.height, &rgb_bytes).expect("frame");
    let b = vision.process(&rgb, 0.0, 0).expect("rgb");
    let (ba, bb) = (a.ball().expect("ball"), b.ball().expect("ball in rgb"));
    assert!((ba.x_m - bb.x_m).hypot(ba.y_m - bb.y_m) < 0.005);
    assert_eq!(a.robots().len(), b.robots().len());
    for (ra, rb) in a.robots().iter().zip(b.robots()) {
        assert_eq!((ra.team, ra.id(), ra.flags), (rb.team, rb.id(), rb.flags));
        assert!((ra.x_m - rb.x_m).hypot(ra.y_m - rb.y_m) < 0.005);
    }
}

#[test]
fn the_generic_loop_runs_recorded_frames_through_vision_and_the_brain_into_a_radio() {
    use host::{
        Brain, GameState,
        io::{
            camera::{FrameWriter, RecordedFrames},
            sink::ProtoSink,
            source::VisionSource,
        },
        runtime,
        vision::OwnedFrame,
    };
    // Record 30 rendered frames of the scene to a file, as a camera at a match would.
    let (mut sim, first, _) = rendered(Camera::overhead_default());
    let path = std::env::temp_dir().join(format!("cmunited-{}-loop.raw", std::process::id()));
    let mut w = FrameWriter::create(&path).expect("create");
    let mut frame = Some(first);
    let mut written = 0;
    while written < 30 {
        if let Some(f) = frame.take() {
            let own = OwnedFrame {
                format: PixelFormat::Yuyv,
                width: f.width,
                height: f.height,
                data: f.yuyv,
                t_capture_s: f.t_capture_s,
            };
            w.write(&own).expect("write");
            written += 1;
            if written == 10 {
                // A frame the vision cannot take (not the calibrated size): skipped, not fatal.
                let odd = OwnedFrame {
                    format: PixelFormat::Yuyv,
                    width: 4,
                    height: 2,
                    data: vec![0; 16],
                    t_capture_s: 0.2,
                };
                w.write(&odd).expect("write");
            }
        }
        sim.step();
        frame = sim.take_rendered();
    }
    w.finish().expect("flush");

    // source (recorded frames → vision) → brain → sink (proto frames into a buffer).
    let colors = ColorCalibration::parse(SIM_CALIBRATION).expect("calibration");
    let vision = Vision::new(VisionConfig::default(), &colors, Camera::overhead_default()).expect("vision");
    let mut source = VisionSource::new(RecordedFrames::open(&path).expect("open"), vision);
    let mut wire = Vec::new();
    let mut sink = ProtoSink::new(0, |bytes: &[u8]| {
        wire.push(bytes.to_vec());
        Ok(())
    });
    let mut brain = Brain::default();
    let mut commanded = 0;
    let stats =
        runtime::run(&mut source, &mut brain, &mut { GameState::RUNNING }, &mut sink, |_, brain, report| {
            let report = report.expect("the buffer always takes the bytes");
            assert!(report.rejected.is_empty(), "{report:?}");
            commanded += brain.output().commands.commands().len();
            std::ops::ControlFlow::Continue(())
        })
        .expect("the loop runs to the end of the file");
    let _ = std::fs::remove_file(&path);
    assert_eq!((stats.ticks, stats.frames_refused), (30, 1));
    // Every tick sent one frame addressed to our five robots (the scene's yellow ones).
    assert_eq!(wire.len(), 30);
    assert_eq!(commanded, 30 * 5);
    let mut decoder = proto::FrameDecoder::<64>::new();
    let mut decoded = 0;
    for bytes in &wire {
        decoder.feed(bytes, |raw| {
            let f = proto::CommandFrame::from_framed(raw, 0).expect("a valid command frame");
            assert_eq!(f.robots.len(), 5);
            decoded += 1;
        });
    }
    assert_eq!(decoded, 30);
}
