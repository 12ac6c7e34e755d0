//! Motion control of the paper's section 2.

pub mod diff_drive;
