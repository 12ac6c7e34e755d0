//! I/O at the edges of the brain.

pub mod radio;
