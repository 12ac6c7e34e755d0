//! The robot's firmware core: `no_std`, no allocation, hardware-independent.
//!
//! Radio bytes go in one at a time ([`link`]); this robot's command comes out when a frame
//! passes every check; the [`failsafe`] brakes the motors when the commands stop; [`drive`]
//! turns wheel speeds into PWM duty and bridge direction; the [`kicker`] turns kick power into
//! a pulse with a recharge lockout; [`robot::RobotCore`] ties them together in one tick and
//! fills the telemetry frame. [`hw`] applies the outputs to embedded-hal 1.0 devices.
//!
//! The board binaries (under `boards/`) own the peripherals and feed this core; the simulator
//! runs the same core inside every simulated robot.
#![no_std]

pub mod battery;
pub mod drive;
pub mod failsafe;
pub mod hw;
pub mod kicker;
pub mod link;
pub mod robot;
pub mod time;

pub use failsafe::Failsafe;
pub use link::{Link, LinkStats};
pub use robot::{Outputs, RobotConfig, RobotCore};
pub use time::{Duration, Instant, Monotonic, Ticker};
