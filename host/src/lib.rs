//! The CMUnited-99 host: the brain that turns camera detections into radio commands.
//!
//! The brain ([`brain::Brain`]) is pure: `tick(detections) -> commands`, no I/O inside, so the
//! same code runs at a match, in the simulator, in tests and on a replayed log. I/O sits at
//! the edges ([`io`]).

pub mod brain;
pub mod control;
#[cfg(feature = "sim")]
pub mod demo;
pub mod filter;
pub mod io;
#[cfg(feature = "sim")]
pub mod sim_run;
#[cfg(feature = "sim")]
pub mod summary;
#[cfg(feature = "sim")]
pub mod trials;
pub mod vision;
pub mod world;

pub use brain::{Brain, BrainConfig, WheelCommand};
