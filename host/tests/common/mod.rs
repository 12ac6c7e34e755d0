//! What more than one of host's integration tests uses.

/// `n` rendered camera frames of a field with our three yellow robots and the ball.
pub fn rendered_frames(n: usize) -> Vec<host::vision::OwnedFrame> {
    use host::io::camera::FrameSource;
    use sim::{
        RobotSetup, Setup, Sim, SimConfig,
        render::{RenderConfig, Renderer},
    };
    let setup = Setup {
        ball_xy: (0.3, 0.1),
        ball_velocity: (0.0, 0.0),
        robots: (0..3u8)
            .map(|id| RobotSetup {
                team: proto::msg::TeamColor::Yellow,
                id,
                x: -0.6 + 0.4 * f32::from(id),
                y: -0.3,
                heading: 0.5,
            })
            .collect(),
    };
    let mut sim = Sim::new(SimConfig::default(), &setup);
    sim.enable_rendering(Renderer::new(RenderConfig::default(), &sim.config().field));
    let mut frames = Vec::new();
    while frames.len() < n {
        sim.step();
        // The simulator is a frame source of its own (its rendered frames).
        if let Some(own) = FrameSource::next_frame(&mut sim).expect("a rendered frame") {
            frames.push(own);
        }
    }
    frames
}

/// The messages on `topic` of the match log at `path`, as JSON.
pub fn logged(path: &std::path::Path, topic: &str) -> Vec<serde_json::Value> {
    let bytes = std::fs::read(path).expect("the log");
    mcap::MessageStream::new(&bytes)
        .expect("mcap")
        .map(|m| m.expect("a message"))
        .filter(|m| m.channel.topic == topic)
        .map(|m| serde_json::from_slice(&m.data).expect("json"))
        .collect()
}
