//! The robot's firmware core: `no_std`, no allocation, hardware-independent.
//!
//! The board binaries (under `boards/`) own the peripherals and feed this core; the simulator
//! runs the same core inside every simulated robot.
#![no_std]

pub mod failsafe;
pub mod link;
pub mod robot;

pub use failsafe::Failsafe;
pub use link::{Link, LinkStats};
pub use robot::{RobotCore, WheelTargets};
