//! Closing the loop on the simulator: the sim's camera frames go into the brain, the brain's
//! commands go through the packer into the sim's radio, and each simulated robot's firmware
//! decodes them.

use proto::msg::TeamColor;
use sim::{Setup, Sim, SimConfig};

use crate::{Brain, BrainConfig, io::radio::CommandPacker};

/// A simulated field with our brain in the loop.
#[derive(Debug)]
pub struct SimLoop {
    /// The simulated field.
    pub sim: Sim,
    /// Our brain.
    pub brain: Brain,
    packer: CommandPacker,
    team: TeamColor,
    /// Camera frames the brain has taken.
    pub frames: u64,
    /// Commands dropped by the packer (non-finite numbers).
    pub rejected_commands: u64,
}

impl SimLoop {
    /// A loop with `brain` playing `config.team` on a field set up as `setup`.
    pub fn new(sim_config: SimConfig, setup: &Setup, config: BrainConfig) -> Self {
        Self {
            sim: Sim::new(sim_config, setup),
            brain: Brain::new(config),
            packer: CommandPacker::new(config.team as u8),
            team: config.team,
            frames: 0,
            rejected_commands: 0,
        }
    }

    /// One physics step; when a camera frame arrives, one brain tick and one radio frame.
    pub fn step(&mut self) {
        if let Some(frame) = self.sim.step() {
            let commands = self.brain.tick(&frame);
            let packed = self.packer.pack(&commands);
            self.rejected_commands += packed.rejected.len() as u64;
            self.sim.send_radio(self.team, &packed.bytes);
            self.frames += 1;
        }
    }
}

/// The outcome of [`chase_ball`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChaseOutcome {
    /// Sim time at which the robot touched the ball, s.
    pub reached_at_s: Option<f64>,
    /// Distance from the robot's front face to the ball's surface at the end, m.
    pub final_gap_m: f32,
    /// Camera frames the brain took.
    pub frames: u64,
    /// Command frames robot accepted, from its firmware's link counters.
    pub frames_accepted: u32,
    /// Frames its firmware rejected.
    pub frames_rejected: u32,
}

/// Gap between a robot's body and the ball's surface, m, measured between centres less the
/// robot's half size and the ball's radius (so 0 when the ball touches the front face).
fn gap(sim: &Sim, team: TeamColor, id: u8) -> f32 {
    let c = sim.config();
    let b = sim.ball();
    sim.robot(team, id).map_or(f32::INFINITY, |r| {
        ((r.x - b.x).hypot(r.y - b.y) - c.robot.half_size - c.ball.radius).max(0.0)
    })
}

/// Runs the thinnest closed loop: our robot `id` drives at the ball until it touches it
/// (gap under `touch_m`) or `timeout_s` passes.
pub fn chase_ball(
    sim_config: SimConfig,
    setup: &Setup,
    config: BrainConfig,
    id: u8,
    touch_m: f32,
    timeout_s: f64,
) -> ChaseOutcome {
    let mut lp = SimLoop::new(sim_config, setup, config);
    let mut reached_at_s = None;
    while lp.sim.time() < timeout_s {
        lp.step();
        if gap(&lp.sim, config.team, id) <= touch_m {
            reached_at_s = Some(lp.sim.time());
            break;
        }
    }
    let stats = lp.sim.robot_core(config.team, id).map(|c| c.link().stats()).unwrap_or_default();
    ChaseOutcome {
        reached_at_s,
        final_gap_m: gap(&lp.sim, config.team, id),
        frames: lp.frames,
        frames_accepted: stats.accepted,
        frames_rejected: stats.rejected,
    }
}
