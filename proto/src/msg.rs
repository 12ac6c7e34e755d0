//! Fixed-size messages between host processes and between the simulator and the host.
//!
//! These are host-side data, not radio bytes: SI units (m, rad, s) in the field frame of
//! the camera (origin at the centre, +x towards the goal the yellow team attacks, angles
//! counter-clockwise from +x). They are `#[repr(C)]` with fixed capacity so that they can
//! travel through shared memory unchanged.

/// Most robots one detection frame carries (two teams of five, with room for strays).
pub const MAX_ROBOT_DETECTIONS: usize = 16;

/// A team's colour marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[repr(u8)]
pub enum TeamColor {
    /// Yellow team marker.
    #[default]
    Yellow = 0,
    /// Blue team marker.
    Blue = 1,
}

impl TeamColor {
    /// The other team.
    pub const fn opponent(self) -> Self {
        match self {
            Self::Yellow => Self::Blue,
            Self::Blue => Self::Yellow,
        }
    }
}

/// The ball as seen in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct BallDetection {
    /// Position, m.
    pub x_m: f32,
    /// Position, m.
    pub y_m: f32,
    /// How sure vision is, 0..=1.
    pub confidence: f32,
}

/// One robot as seen in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct RobotDetection {
    /// Position of the robot's centre, m.
    pub x_m: f32,
    /// Position of the robot's centre, m.
    pub y_m: f32,
    /// Heading, rad in (-π, π]; meaningful only when `heading_known`.
    pub heading_rad: f32,
    /// How sure vision is, 0..=1.
    pub confidence: f32,
    /// Team marker.
    pub team: TeamColor,
    /// Robot id from its pattern; meaningful only when `id_known`.
    pub id: u8,
    /// Whether the pattern gave an id (our robots) or only a team marker was seen.
    pub id_known: bool,
    /// Whether the pattern gave a heading.
    pub heading_known: bool,
}

/// Everything one camera frame showed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct DetectionFrame {
    /// When the frame was exposed, s, on the clock of the system that runs the brain.
    pub t_capture_s: f64,
    /// Camera frame counter.
    pub frame_number: u32,
    /// Whether `ball` holds a detection.
    pub ball_seen: bool,
    /// Robots in `robots` that hold detections.
    pub robot_count: u8,
    /// The ball, when `ball_seen`.
    pub ball: BallDetection,
    /// The first `robot_count` entries hold detections.
    pub robots: [RobotDetection; MAX_ROBOT_DETECTIONS],
}

impl DetectionFrame {
    /// A frame that saw nothing.
    pub const fn empty(frame_number: u32, t_capture_s: f64) -> Self {
        Self {
            t_capture_s,
            frame_number,
            ball_seen: false,
            robot_count: 0,
            ball: BallDetection { x_m: 0.0, y_m: 0.0, confidence: 0.0 },
            robots: [RobotDetection {
                x_m: 0.0,
                y_m: 0.0,
                heading_rad: 0.0,
                confidence: 0.0,
                team: TeamColor::Yellow,
                id: 0,
                id_known: false,
                heading_known: false,
            }; MAX_ROBOT_DETECTIONS],
        }
    }

    /// The ball, if seen.
    pub fn ball(&self) -> Option<&BallDetection> {
        self.ball_seen.then_some(&self.ball)
    }

    /// Sets the ball detection.
    pub fn set_ball(&mut self, ball: BallDetection) {
        self.ball = ball;
        self.ball_seen = true;
    }

    /// The robots seen.
    pub fn robots(&self) -> &[RobotDetection] {
        &self.robots[..usize::from(self.robot_count).min(MAX_ROBOT_DETECTIONS)]
    }

    /// Adds a robot; returns `false` (and drops it) when the frame is full.
    pub fn push_robot(&mut self, robot: RobotDetection) -> bool {
        let n = usize::from(self.robot_count);
        if n >= MAX_ROBOT_DETECTIONS {
            return false;
        }
        self.robots[n] = robot;
        self.robot_count += 1;
        true
    }
}
