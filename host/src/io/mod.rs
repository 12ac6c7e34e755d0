//! I/O at the edges of the brain.

pub mod camera;
pub mod radio;
