//! The CMUnited-99 host: the brain that turns camera detections into radio commands.
//!
//! The brain ([`brain::Brain`]) is pure: `tick(detections, game state) -> output`, no I/O
//! inside, so the same code runs at a match, in the simulator, in tests and on a replayed log.
//! I/O sits at the edges ([`io`]: camera sources, detection sources, command sinks), joined by
//! one generic loop ([`runtime`]); the simulated match is one instance of it ([`simulation`],
//! feature `sim`).
//!
//! Layering (imports only point down): [`geom`] ← [`vision`], [`filter`], [`control`] ←
//! [`world`], [`skills`] ← [`strategy`] ← [`brain`] ← [`io`], [`runtime`] ← [`simulation`].

pub mod brain;
pub mod config;
pub mod control;
pub mod filter;
pub mod geom;
pub mod io;
pub mod replay;
pub mod runtime;
#[cfg(feature = "sim")]
pub mod simulation;
pub mod skills;
pub mod strategy;
pub mod vision;
pub mod world;

pub use brain::{Brain, BrainConfig, Note, Task, TickOutput};
pub use proto::msg::{CommandSet, GameCommand, GameState, WheelCommand};
