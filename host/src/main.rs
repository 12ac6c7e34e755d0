//! `cmunited`: the CMUnited-99 host. With no arguments it plays the embedded default on the
//! simulator.

use anyhow::Result;
use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(name = "cmunited", about = "CMUnited-99 small-size robot soccer host", version)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Play the embedded default on the simulator: one robot drives to the ball (eq. 1), through
    /// the camera model, the brain, proto frames, the radio model and the real firmware core.
    Play {
        /// Seed of every random draw in the simulator.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command.unwrap_or(Command::Play { seed: 0 }) {
        Command::Play { seed } => play(seed),
    }
}

#[cfg(feature = "sim")]
fn play(seed: u64) -> Result<()> {
    use host::{BrainConfig, sim_run};
    let setup = host::demo::default_setup();
    let config = sim::SimConfig { seed, ..Default::default() };
    let r = &setup.robots[0];
    let b = setup.ball_xy;
    println!(
        "CMUnited-99 host, simulated field {:.2} x {:.3} m, seed {seed}",
        config.field.length, config.field.width
    );
    println!(
        "robot {} (yellow) at ({:.2}, {:.2}) heading {:.0} deg; ball at ({:.2}, {:.2})",
        r.id,
        r.x,
        r.y,
        r.heading.to_degrees(),
        b.0,
        b.1
    );
    let out = sim_run::chase_ball(
        config,
        &setup,
        BrainConfig::default(),
        r.id,
        host::demo::TOUCH_M,
        host::demo::TIMEOUT_S,
    );
    match out.reached_at_s {
        Some(t) => println!("reached the ball at t = {t:.3} s"),
        None => println!(
            "did not reach the ball within {:.1} s (gap {:.3} m)",
            host::demo::TIMEOUT_S,
            out.final_gap_m
        ),
    }
    println!(
        "brain ticks {}, robot firmware accepted {} frames and rejected {}",
        out.frames, out.frames_accepted, out.frames_rejected
    );
    anyhow::ensure!(out.reached_at_s.is_some(), "the robot did not reach the ball");
    Ok(())
}

#[cfg(not(feature = "sim"))]
fn play(_seed: u64) -> Result<()> {
    anyhow::bail!("this build has no simulator: rebuild with the `sim` feature")
}
