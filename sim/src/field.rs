//! Field geometry.

/// A field with walls and two goals, in the field frame (origin at the centre, +x towards the
/// goal that the yellow team attacks). Metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Wall to wall along x, m.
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

impl Field {
    /// RoboCup-99 small-size: 2.74 m × 1.525 m, 0.50 m goals.
    pub const ROBOCUP99: Self =
        Self { length: 2.74, width: 1.525, goal_width: 0.50, goal_depth: 0.18, wall_thickness: 0.05 };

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
}
