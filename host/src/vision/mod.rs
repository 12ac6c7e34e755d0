//! Vision in the manner of CMVision (the CMU small-size teams' colour vision, and ssl-vision's
//! core): camera pixels to detections.
//!
//! 1. [`lut`]: every pixel's YUV to a colour class through three threshold tables ANDed.
//! 2. [`runs`]: run-length encoding of each row's classes.
//! 3. [`regions`]: runs joined into connected regions by union-find, with area, centroid and
//!    bounding box.
//! 4. [`identify`]: the ball as the best orange region; our robots from their team marker and
//!    the two id patches (id and heading); opponents from their team marker (position only);
//!    pixels to the field through the calibrated camera at each marker's height.

pub mod frame;
pub mod identify;
pub mod lut;
pub mod regions;
pub mod runs;

pub use frame::{FrameError, FrameRef, OwnedFrame, PixelFormat};
pub use identify::{Vision, VisionConfig};
pub use lut::{ColorCalibration, ColorLut};
