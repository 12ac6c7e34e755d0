//! I/O at the edges of the brain, each behind a small trait with a real implementation and a
//! simulated one:
//!
//! - [`camera::FrameSource`]: camera pixels (V4L2, recorded frame files, the simulator's
//!   renderer).
//! - [`source::DetectionSource`]: detection frames (vision over any frame source, the
//!   simulator's camera model; later SSL-vision and FIRASim).
//! - [`sink::CommandSink`]: where a tick's commands go (the simulator's radio, the
//!   [`serial::SerialRadio`]; later other simulators). [`radio::CommandPacker`] makes the proto
//!   bytes a radio link carries.
//! - [`referee::GameSource`]: the state of the game (a fixed one, an operator's calls, the
//!   process bus; the simulator's referee; later the leagues' referees).

pub mod bus;
pub mod camera;
pub mod firasim;
pub mod log;
pub mod radio;
pub mod referee;
pub mod serial;
pub mod sink;
pub mod source;
pub mod ssl;
pub mod udp;
pub mod view;
pub mod viewer;
pub mod vssref;
