//! Field geometry and its presets.

use serde::Deserialize;

/// A field with walls and two goals, in the field frame (origin at the centre, +x towards the
/// goal that the yellow team attacks in the first half). Metres.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Field {
    /// Goal line to goal line along x, m.
    pub length: f32,
    /// Wall to wall along y, m.
    pub width: f32,
    /// Goal mouth, m.
    pub goal_width: f32,
    /// Goal depth behind the goal line, m.
    pub goal_depth: f32,
    /// Thickness of the wall colliders, m (outside the playing area).
    pub wall_thickness: f32,
}

/// The named field presets.
pub const PRESETS: [(&str, Field); 3] =
    [("robocup99", Field::ROBOCUP99), ("vss3", Field::VSS3), ("vss5", Field::VSS5)];

impl Field {
    /// RoboCup-99 small-size: 2.74 m × 1.525 m, 0.50 m goals.
    pub const ROBOCUP99: Self =
        Self { length: 2.74, width: 1.525, goal_width: 0.50, goal_depth: 0.18, wall_thickness: 0.05 };
    /// IEEE Very Small Size, 3 v 3: 1.50 m × 1.30 m, 0.40 m goals 0.10 m deep.
    pub const VSS3: Self =
        Self { length: 1.50, width: 1.30, goal_width: 0.40, goal_depth: 0.10, wall_thickness: 0.05 };
    /// IEEE Very Small Size, 5 v 5: 2.20 m × 1.80 m, 0.40 m goals 0.15 m deep.
    pub const VSS5: Self =
        Self { length: 2.20, width: 1.80, goal_width: 0.40, goal_depth: 0.15, wall_thickness: 0.05 };

    /// The preset called `name`.
    pub fn preset(name: &str) -> Option<Self> {
        PRESETS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
    }

    /// Checks that every dimension is finite and positive and the goal fits the end wall.
    ///
    /// # Errors
    /// The name of the first impossible value.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("length", self.length),
            ("width", self.width),
            ("goal_width", self.goal_width),
            ("goal_depth", self.goal_depth),
            ("wall_thickness", self.wall_thickness),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("field.{name} = {v}: must be a positive number of metres"));
            }
        }
        if self.goal_width >= self.width {
            return Err(format!(
                "field.goal_width = {} is not narrower than field.width = {}",
                self.goal_width, self.width
            ));
        }
        Ok(())
    }

    /// Half the length, m.
    pub fn half_length(&self) -> f32 {
        self.length / 2.0
    }

    /// Half the width, m.
    pub fn half_width(&self) -> f32 {
        self.width / 2.0
    }

    /// The wall segments as axis-aligned boxes `(centre_x, centre_y, half_x, half_y)`.
    pub fn wall_boxes(&self) -> Vec<(f32, f32, f32, f32)> {
        let (hl, hw, t) = (self.half_length(), self.half_width(), self.wall_thickness);
        let hg = self.goal_width / 2.0;
        let d = self.goal_depth;
        let mut walls = vec![
            // Long walls, running past the goal lines over the goals.
            (0.0, hw + t / 2.0, hl + d + t, t / 2.0),
            (0.0, -(hw + t / 2.0), hl + d + t, t / 2.0),
        ];
        let side = (hw - hg) / 2.0;
        for s in [-1.0f32, 1.0] {
            // End walls beside the goal mouth.
            walls.push((s * (hl + t / 2.0), hg + side, t / 2.0, side));
            walls.push((s * (hl + t / 2.0), -(hg + side), t / 2.0, side));
            // The goal's back and sides.
            walls.push((s * (hl + d + t / 2.0), 0.0, t / 2.0, hg + t));
            walls.push((s * (hl + d / 2.0), hg + t / 2.0, d / 2.0, t / 2.0));
            walls.push((s * (hl + d / 2.0), -(hg + t / 2.0), d / 2.0, t / 2.0));
        }
        walls
    }

    /// Whether a point lies on the playing area (inside the walls, goals excluded).
    pub fn contains(&self, x: f32, y: f32) -> bool {
        x.abs() <= self.half_length() && y.abs() <= self.half_width()
    }

    /// Whether a point lies inside one of the goals (behind a goal line, within the mouth);
    /// the sign of the goal's x side if so.
    pub fn goal_side(&self, x: f32, y: f32) -> Option<f32> {
        (x.abs() > self.half_length() && y.abs() < self.goal_width / 2.0).then(|| x.signum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_named() {
        for (name, f) in PRESETS {
            f.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(Field::preset(name), Some(f));
        }
        assert_eq!(Field::preset("vss7"), None);
    }

    #[test]
    fn impossible_geometry_is_named() {
        let f = Field { goal_width: 2.0, ..Field::ROBOCUP99 };
        assert!(f.validate().expect_err("invalid").contains("goal_width"));
        let f = Field { length: -1.0, ..Field::ROBOCUP99 };
        assert!(f.validate().expect_err("invalid").contains("field.length"));
    }
}
