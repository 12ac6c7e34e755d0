//! Motion control of the paper's section 2, a module per idea.

pub mod avoidance;
pub mod diff_drive;
pub mod facing;
pub mod interception;
pub mod motion;
pub mod path;
pub mod target_pose;
pub mod time_estimate;
