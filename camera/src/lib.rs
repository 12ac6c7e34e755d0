//! The overhead camera: a pinhole with two-term radial distortion, posed over the field.
//!
//! One model, shared by the simulator (which renders frames through it) and the host's vision
//! (which maps pixels back to the field): [`Camera::project`] takes a field point at a height to
//! a pixel, [`Camera::unproject`] a pixel to the field point at a given height (robot tops at
//! the robot's height, the ball at its radius). [`fit`] estimates a camera from known field
//! points and their pixels.
//!
//! Frames: the field frame has its origin at the centre, x along the field, y across, z up. The
//! camera frame has z along the optical axis, x to the right of the image, y down the image.

mod fit;
pub mod pattern;
pub mod text_file;

pub use fit::{FitError, FitReport, fit};
use glam::{Mat3, Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// The largest image side a calibration may give, px (over any camera sold today: 16k).
pub const MAX_IMAGE_SIDE: u32 = 16_384;

/// A calibrated camera.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Image width, px.
    pub width: u32,
    /// Image height, px.
    pub height: u32,
    /// Focal lengths, px.
    pub fx: f32,
    /// Focal lengths, px.
    pub fy: f32,
    /// Principal point, px.
    pub cx: f32,
    /// Principal point, px.
    pub cy: f32,
    /// Radial distortion: r' = r (1 + k1 r² + k2 r⁴) in normalised image coordinates.
    pub k1: f32,
    /// Radial distortion, fourth order.
    pub k2: f32,
    /// Camera centre in the field frame, m.
    pub position: [f32; 3],
    /// Rotation from the field frame to the camera frame as a rotation vector (axis · angle),
    /// rad. `[π, 0, 0]` looks straight down with the image's x along the field's x.
    pub rotation: [f32; 3],
}

/// Why a calibration file was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct CalibrationError(pub String);

impl Camera {
    /// A 640 × 480 camera 3 m above the centre of the field, looking straight down, with a lens
    /// wide enough for the RoboCup-99 field and a little barrel distortion.
    pub fn overhead_default() -> Self {
        Self {
            width: 640,
            height: 480,
            fx: 600.0,
            fy: 600.0,
            cx: 320.0,
            cy: 240.0,
            k1: -0.05,
            k2: 0.0,
            position: [0.0, 0.0, 3.0],
            rotation: [core::f32::consts::PI, 0.0, 0.0],
        }
    }

    /// Reads a calibration file (TOML, the fields of [`Camera`]).
    ///
    /// # Errors
    /// The file cannot be read, has an unknown or missing key, or impossible values.
    pub fn load(path: &std::path::Path) -> Result<Self, CalibrationError> {
        let text =
            text_file::read(path, "camera calibration").map_err(|e| CalibrationError(e.to_string()))?;
        Self::parse(&text).map_err(|e| CalibrationError(format!("{}: {e}", path.display())))
    }

    /// Parses calibration text.
    ///
    /// # Errors
    /// As [`load`](Self::load).
    pub fn parse(text: &str) -> Result<Self, CalibrationError> {
        let c: Self = toml::from_str(text).map_err(|e| CalibrationError(e.to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// The calibration as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks that every value is finite and the image and focal lengths are positive.
    ///
    /// # Errors
    /// The first impossible value, by name.
    pub fn validate(&self) -> Result<(), CalibrationError> {
        if self.width == 0 || self.height == 0 {
            return Err(CalibrationError(format!("image size {}x{} is empty", self.width, self.height)));
        }
        if self.width > MAX_IMAGE_SIDE || self.height > MAX_IMAGE_SIDE {
            return Err(CalibrationError(format!(
                "image size {}x{}: expected at most {MAX_IMAGE_SIDE} px a side",
                self.width, self.height
            )));
        }
        let named = [
            ("fx", self.fx),
            ("fy", self.fy),
            ("cx", self.cx),
            ("cy", self.cy),
            ("k1", self.k1),
            ("k2", self.k2),
        ];
        for (n, v) in named
            .into_iter()
            .chain(self.position.map(|v| ("position", v)))
            .chain(self.rotation.map(|v| ("rotation", v)))
        {
            if !v.is_finite() {
                return Err(CalibrationError(format!("{n} = {v} is not a finite number")));
            }
        }
        if self.fx <= 0.0 || self.fy <= 0.0 {
            return Err(CalibrationError(format!(
                "focal lengths fx = {}, fy = {} must be positive",
                self.fx, self.fy
            )));
        }
        Ok(())
    }

    /// Rotation matrix from the field frame to the camera frame.
    pub fn rotation_matrix(&self) -> Mat3 {
        let r = Vec3::from(self.rotation);
        let angle = r.length();
        if angle < 1e-9 { Mat3::IDENTITY } else { Mat3::from_axis_angle(r / angle, angle) }
    }

    fn distort(&self, p: Vec2) -> Vec2 {
        let r2 = p.length_squared();
        p * (1.0 + self.k1 * r2 + self.k2 * r2 * r2)
    }

    fn undistort(&self, d: Vec2) -> Vec2 {
        // Fixed-point iteration: converges in a few steps for the mild distortion of real lenses.
        let mut p = d;
        for _ in 0..8 {
            let r2 = p.length_squared();
            p = d / (1.0 + self.k1 * r2 + self.k2 * r2 * r2);
        }
        p
    }

    /// The pixel (x right, y down) where the field point `p` (m) is seen; `None` behind the camera.
    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        self.pixel_of(self.rotation_matrix() * (p - Vec3::from(self.position)))
    }

    /// [`Camera::project`] with the rotation worked out once, for projecting many points; also
    /// `None` for points so far off the axis that the lens model has folded back (beyond where
    /// its radius r·(1 + k1·r² + k2·r⁴) first stops growing with r: such a point would land back
    /// in the image).
    pub fn projector(&self) -> impl Fn(Vec3) -> Option<Vec2> + '_ {
        let to_camera = self.rotation_matrix();
        let fold_r2 = self.fold_r2();
        move |p| {
            let c = to_camera * (p - Vec3::from(self.position));
            let r2 = Vec2::new(c.x, c.y).length_squared() / (c.z * c.z);
            if r2 < fold_r2 { self.pixel_of(c) } else { None }
        }
    }

    /// The smallest r² (normalised image plane) where the distorted radius stops growing: the
    /// first positive root of 1 + 3·k1·s + 5·k2·s² (infinity when it has none).
    fn fold_r2(&self) -> f32 {
        let (a, b) = (5.0 * self.k2, 3.0 * self.k1);
        let roots = if a.abs() < 1e-12 {
            [if b < 0.0 { -1.0 / b } else { f32::INFINITY }, f32::INFINITY]
        } else {
            let disc = b * b - 4.0 * a;
            if disc < 0.0 {
                [f32::INFINITY; 2]
            } else {
                [(-b - disc.sqrt()) / (2.0 * a), (-b + disc.sqrt()) / (2.0 * a)]
            }
        };
        roots.into_iter().filter(|s| *s > 0.0).fold(f32::INFINITY, f32::min)
    }

    /// The pixel where point `c` of the camera frame is seen.
    fn pixel_of(&self, c: Vec3) -> Option<Vec2> {
        if c.z <= 1e-6 {
            return None;
        }
        let d = self.distort(Vec2::new(c.x / c.z, c.y / c.z));
        Some(Vec2::new(self.fx * d.x + self.cx, self.fy * d.y + self.cy))
    }

    /// The field point at height `h` (m) seen at pixel `px`; `None` when that ray misses the
    /// plane (it points up, or along it).
    pub fn unproject(&self, px: Vec2, h: f32) -> Option<Vec2> {
        self.on_plane(self.sight_ray_with(&self.rotation_matrix().transpose(), px), h)
    }

    /// The sight line through every pixel's centre, row by row: directions in the field frame
    /// for [`Camera::on_plane`] (undistorting is iterative: a renderer works them out once).
    /// `on_plane(rays[y · width + x], h)` is `unproject((x + 0.5, y + 0.5), h)` bit for bit.
    pub fn sight_rays(&self) -> Vec<Vec3> {
        let to_field = self.rotation_matrix().transpose();
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| Vec2::new(x as f32 + 0.5, y as f32 + 0.5)))
            .map(|px| self.sight_ray_with(&to_field, px))
            .collect()
    }

    fn sight_ray_with(&self, to_field: &Mat3, px: Vec2) -> Vec3 {
        let n = self.undistort(Vec2::new((px.x - self.cx) / self.fx, (px.y - self.cy) / self.fy));
        *to_field * Vec3::new(n.x, n.y, 1.0)
    }

    /// Where the sight line `ray` (a direction from [`Camera::sight_rays`]) meets the plane at
    /// height `h` (m); `None` when it misses it.
    pub fn on_plane(&self, ray: Vec3, h: f32) -> Option<Vec2> {
        let o = Vec3::from(self.position);
        if ray.z.abs() < 1e-9 {
            return None;
        }
        let s = (h - o.z) / ray.z;
        (s > 0.0).then(|| Vec2::new(o.x + s * ray.x, o.y + s * ray.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_down_maps_the_centre_to_the_principal_point() {
        let c = Camera::overhead_default();
        let px = c.project(Vec3::ZERO).expect("in view");
        assert!((px - Vec2::new(320.0, 240.0)).length() < 1e-3, "{px}");
        // +x of the field goes right in the image; +y of the field goes up (rows decrease).
        let right = c.project(Vec3::new(0.5, 0.0, 0.0)).expect("in view");
        let up = c.project(Vec3::new(0.0, 0.5, 0.0)).expect("in view");
        assert!(right.x > 320.0 && (right.y - 240.0).abs() < 1e-3);
        assert!(up.y < 240.0 && (up.x - 320.0).abs() < 1e-3);
    }

    #[test]
    fn the_projector_projects_as_project_and_refuses_points_where_the_lens_folds_back() {
        let c = Camera::overhead_default();
        let project = c.projector();
        for p in [Vec3::ZERO, Vec3::new(1.3, -0.7, 0.15), Vec3::new(-2.0, 1.5, 0.02)] {
            assert_eq!(project(p), c.project(p));
        }
        // k1 = -0.05 folds at r² = 1/0.15 (7.7 m off the axis 3 m down): `project` puts such a
        // point back inside the image, the projector refuses it.
        let far = Vec3::new(9.0, 9.0, 0.0);
        let folded = c.project(far).expect("in front of the camera");
        assert!(folded.x > 0.0 && folded.x < 640.0 && folded.y > 0.0 && folded.y < 480.0, "{folded}");
        assert_eq!(project(far), None);
        // k1 < 0 and k2 > 0: the radius stops growing at r² = 1.07 and grows again past 3.73;
        // a point past the second root is refused too (it lands back in the image as well).
        let wild = Camera { k1: -0.4, k2: 0.05, ..c };
        let project = wild.projector();
        let r = 2.0 * 3.0; // r² = 4 at 3 m down
        assert!(wild.project(Vec3::new(r, 0.0, 0.0)).is_some());
        assert_eq!(project(Vec3::new(r, 0.0, 0.0)), None);
        assert!(project(Vec3::new(0.9 * 3.0, 0.0, 0.0)).is_some(), "r² = 0.81 is before the fold");
    }

    #[test]
    fn unproject_inverts_project_at_every_height() {
        let mut c = Camera::overhead_default();
        c.k1 = -0.12;
        c.k2 = 0.02;
        c.rotation = [3.1, 0.05, -0.03];
        c.position = [0.05, -0.02, 2.8];
        for &(x, y, h) in &[(0.0, 0.0, 0.0), (1.3, 0.7, 0.0), (-1.2, 0.6, 0.15), (0.4, -0.7, 0.021)] {
            let px = c.project(Vec3::new(x, y, h)).expect("in view");
            let back = c.unproject(px, h).expect("on the plane");
            assert!((back - Vec2::new(x, y)).length() < 1e-4, "({x}, {y}, {h}) -> {px} -> {back}");
        }
    }

    #[test]
    fn the_file_format_round_trips_and_bad_files_are_named() {
        let c = Camera::overhead_default();
        assert_eq!(Camera::parse(&c.to_toml()), Ok(c));
        let e = Camera::parse(&c.to_toml().replace("fx = 600.0", "fx = -1.0")).expect_err("bad fx");
        assert!(e.0.contains("fx"), "{e}");
        let e = Camera::parse(&format!("{}\nzoom = 2.0\n", c.to_toml())).expect_err("unknown key");
        assert!(e.0.contains("zoom"), "{e}");
        let e = Camera::parse(&c.to_toml().replace("k1 = -0.05\n", "")).expect_err("missing key");
        assert!(e.0.contains("k1"), "{e}");
        let e = Camera { width: 4_000_000_000, ..c }.validate().expect_err("huge image");
        assert!(e.0.contains("at most 16384"), "{e}");
    }
}

/// A file of known field points and the pixels where they are seen (TOML: `[[point]]` tables
/// with `field = [x, y, z]` in m and `pixel = [u, v]` in px).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointsFile {
    point: Vec<PointSpec>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointSpec {
    field: [f32; 3],
    pixel: [f32; 2],
}

/// Reads a file of known points for [`fit`].
///
/// # Errors
/// The file cannot be read or parsed, or a value is not finite.
pub fn load_points(path: &std::path::Path) -> Result<Vec<(Vec3, Vec2)>, CalibrationError> {
    let text = text_file::read(path, "points file").map_err(|e| CalibrationError(e.to_string()))?;
    let f: PointsFile =
        toml::from_str(&text).map_err(|e| CalibrationError(format!("{}: {e}", path.display())))?;
    f.point
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (w, px) = (Vec3::from(p.field), Vec2::from(p.pixel));
            if w.is_finite() && px.is_finite() {
                Ok((w, px))
            } else {
                Err(CalibrationError(format!("{}: point[{i}] is not finite", path.display())))
            }
        })
        .collect()
}
