//! From regions to detections: the ball, our robots (team marker, id and heading from the two
//! patches) and the opponents (team marker), mapped to the field through the calibrated camera
//! at each marker's height.

use camera::{
    Camera,
    pattern::{ColorClass, Pattern},
};
use glam::Vec2;
use proto::msg::{BallDetection, DetectionFrame, RobotDetection, TeamColor};

use super::{
    frame::{FrameError, FrameRef},
    lut::{CalibrationError, ColorCalibration, ColorLut},
    regions::{self, Region},
    runs::{self, Run},
};

/// Tuning of the vision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisionConfig {
    /// Our team's marker colour: robots of this colour are read for id and heading.
    pub our_team: TeamColor,
    /// The marker geometry on our robots' tops.
    pub pattern: Pattern,
    /// Height of the robots' tops (where the markers are), m.
    pub robot_height_m: f32,
    /// Ball radius (the height of its centre), m.
    pub ball_radius_m: f32,
    /// Smallest orange region taken as the ball, as a fraction of its expected area.
    pub min_ball_fraction: f32,
    /// Smallest region taken as a marker or patch, as a fraction of its expected area.
    pub min_marker_fraction: f32,
}

impl Default for VisionConfig {
    fn default() -> Self {
        Self {
            our_team: TeamColor::Yellow,
            pattern: Pattern::default(),
            robot_height_m: crate::geom::RobotModel::CMUNITED99.height_m,
            ball_radius_m: crate::geom::BallModel::GOLF.radius_m,
            min_ball_fraction: 0.25,
            min_marker_fraction: 0.3,
        }
    }
}

/// The vision pipeline, with its scratch buffers (no allocation per frame once warm).
#[derive(Debug, Clone)]
pub struct Vision {
    config: VisionConfig,
    lut: ColorLut,
    camera: Camera,
    runs: Vec<Run>,
    row_starts: Vec<usize>,
    scratch: regions::Scratch,
    regions: Vec<Region>,
    /// Scratch of the identification, kept so that a frame allocates nothing once warm.
    markers: Vec<Blob>,
    patches: Vec<Blob>,
    used: Vec<bool>,
    near: Vec<(usize, f32)>,
    /// Expected areas, px, at the image centre: ball, marker, patch.
    expected_px: (f32, f32, f32),
}

#[derive(Debug, Clone, Copy)]
struct Blob {
    class: ColorClass,
    field: Vec2,
    area: u32,
}

impl Vision {
    /// A pipeline for `camera` with the colours of `colors`.
    ///
    /// # Errors
    /// The colour calibration lacks a colour or has an empty range.
    pub fn new(
        config: VisionConfig,
        colors: &ColorCalibration,
        camera: Camera,
    ) -> Result<Self, CalibrationError> {
        let disc = |r: f32, h: f32| {
            let z = (camera.position[2] - h).max(0.1);
            let rp = camera.fx * r / z;
            core::f32::consts::PI * rp * rp
        };
        let p = config.pattern;
        Ok(Self {
            expected_px: (
                disc(config.ball_radius_m, config.ball_radius_m),
                disc(p.marker_radius, config.robot_height_m),
                disc(p.patch_radius, config.robot_height_m),
            ),
            config,
            lut: ColorLut::new(colors)?,
            camera,
            runs: Vec::new(),
            row_starts: Vec::new(),
            scratch: regions::Scratch::default(),
            regions: Vec::new(),
            markers: Vec::new(),
            patches: Vec::new(),
            used: Vec::new(),
            near: Vec::new(),
        })
    }

    /// The camera calibration in use.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The regions of the last frame processed.
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }

    /// Everything `frame` shows.
    ///
    /// # Errors
    /// The frame is not the size the camera is calibrated for.
    pub fn process(
        &mut self,
        frame: &FrameRef<'_>,
        t_capture_s: f64,
        frame_number: u32,
    ) -> Result<DetectionFrame, FrameError> {
        if !t_capture_s.is_finite() {
            return Err(FrameError::BadTime(t_capture_s));
        }
        let size = (self.camera.width, self.camera.height);
        if (frame.width(), frame.height()) != size {
            return Err(FrameError::NotCalibratedSize {
                expected: size,
                got: (frame.width(), frame.height()),
            });
        }
        runs::encode(frame, &self.lut, &mut self.runs, &mut self.row_starts);
        regions::connect(&self.runs, &self.row_starts, &mut self.scratch, &mut self.regions);
        let mut out = DetectionFrame::empty(frame_number, t_capture_s);
        let c = self.config;
        let (ball_px, marker_px, patch_px) = self.expected_px;

        let ball = self
            .regions
            .iter()
            .filter(|r| r.class == ColorClass::Orange as u8 && r.area as f32 >= c.min_ball_fraction * ball_px)
            .max_by_key(|r| r.area);
        if let Some(r) = ball
            && let Some(p) = self.camera.unproject(Vec2::new(r.cx, r.cy), c.ball_radius_m)
        {
            out.set_ball(BallDetection {
                x_m: p.x,
                y_m: p.y,
                confidence: (r.area as f32 / ball_px).min(1.0),
            });
        }

        let (markers, patches, used, near) =
            (&mut self.markers, &mut self.patches, &mut self.used, &mut self.near);
        markers.clear();
        patches.clear();
        for r in &self.regions {
            let class = ColorClass::ALL[usize::from(r.class).min(5)];
            let (min, list) = match class {
                ColorClass::Yellow | ColorClass::Blue => (marker_px, &mut *markers),
                ColorClass::Green | ColorClass::Pink | ColorClass::Cyan => (patch_px, &mut *patches),
                ColorClass::Orange => continue,
            };
            if (r.area as f32) < c.min_marker_fraction * min {
                continue;
            }
            if let Some(field) = self.camera.unproject(Vec2::new(r.cx, r.cy), c.robot_height_m) {
                list.push(Blob { class, field, area: r.area });
            }
        }
        let ours = match c.our_team {
            TeamColor::Yellow => ColorClass::Yellow,
            TeamColor::Blue => ColorClass::Blue,
        };
        let reach = c.pattern.patch_offset.length() * 1.5;
        used.clear();
        used.resize(patches.len(), false);
        for m in markers.iter() {
            let team = if m.class == ColorClass::Yellow { TeamColor::Yellow } else { TeamColor::Blue };
            let mut det = RobotDetection::new(team, m.field.x, m.field.y, None, None);
            det.confidence = (m.area as f32 / marker_px).min(1.0);
            if m.class == ours {
                if let Some((heading, id, a, b)) = read_pattern(m.field, patches, used, reach, near) {
                    det.heading_rad = heading;
                    det.id = id;
                    det.flags = RobotDetection::ID_KNOWN | RobotDetection::HEADING_KNOWN;
                    used[a] = true;
                    used[b] = true;
                } else {
                    det.confidence *= 0.5;
                }
            }
            out.push_robot(det);
        }
        Ok(out)
    }
}

/// The heading and id from the two patches nearest a marker: the patches sit ahead of the
/// centre, one each side, so their midpoint gives the heading and the side of each its digit.
/// `near` is scratch.
fn read_pattern(
    m: Vec2,
    patches: &[Blob],
    used: &[bool],
    reach: f32,
    near: &mut Vec<(usize, f32)>,
) -> Option<(f32, u8, usize, usize)> {
    near.clear();
    near.extend(
        patches
            .iter()
            .enumerate()
            .filter(|(i, p)| !used[*i] && (p.field - m).length() <= reach)
            .map(|(i, p)| (i, (p.field - m).length())),
    );
    near.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (&(a, _), &(b, _)) = (near.first()?, near.get(1)?);
    let (pa, pb) = (patches[a], patches[b]);
    let front = (pa.field + pb.field) / 2.0 - m;
    let heading = front.y.atan2(front.x);
    let (left, right) = if front.perp_dot(pa.field - m) > 0.0 { (pa, pb) } else { (pb, pa) };
    Some((heading, Pattern::id(left.class, right.class)?, a, b))
}
