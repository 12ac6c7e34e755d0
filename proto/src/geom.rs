//! The robot and the field, stated once for the host and the simulator, and the angle wrap
//! both of them use.
//!
//! Units: metres and seconds; the field frame is the camera's (origin at the centre, +x towards
//! the goal the yellow team attacks in the first half, angles counter-clockwise from +x).

use core::f32::consts::{PI, TAU};

/// Normalises an angle to (-π, π], rad.
pub fn wrap_angle(a: f32) -> f32 {
    // `%` keeps the sign of `a + π`; one correction brings it to [0, 2π). `%` is a software
    // fmodf, dozens of instructions, and exact: it leaves |r| < 2π as it is, and on [2π, 4π)
    // it is r − 2π, which a subtraction gives exactly there too (Sterbenz), so the call is
    // left for angles further out (a difference of two wrapped angles never is).
    let mut r = a + PI;
    if r.abs() >= TAU {
        r = if (TAU..2.0 * TAU).contains(&r) { r - TAU } else { r % TAU };
    }
    if r < 0.0 {
        r += TAU;
    }
    let r = r - PI;
    if r <= -PI { r + TAU } else { r }
}

/// A differential-drive robot's body as the brain and the simulator see it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct RobotModel {
    /// Half the side of the square body, m (RoboCup-99: within an 18 cm footprint).
    pub half_size_m: f32,
    /// Half the distance between the wheels' contact points, m.
    pub half_track_m: f32,
    /// Height of the robot's top (where its markers are), m.
    pub height_m: f32,
    /// Time constant of a wheel's speed following its set-point, s.
    pub motor_time_constant_s: f32,
    /// Ball speed a full-power kick (the firmware's longest pulse) gives a ball at rest, m/s.
    pub kick_speed_m_s: f32,
}

impl RobotModel {
    /// CMUnited-99's robot: a 15 cm square, wheels 13 cm apart, 15 cm tall, 80 ms motor lag,
    /// a kick of 3.5 m/s.
    pub const CMUNITED99: Self = Self {
        half_size_m: 0.075,
        half_track_m: 0.065,
        height_m: 0.15,
        motor_time_constant_s: 0.08,
        kick_speed_m_s: 3.5,
    };

    /// The Very Small Size league's robot as FIRASim simulates it (robocin/FIRASim
    /// `config/Parsian.ini`): a 7.5 cm cube, wheels 8.0 cm apart (their centres at the body's
    /// sides plus half a wheel's 5 mm), 5.6 cm tall. The motor lag is ours (FIRASim gives a
    /// torque limit, not a lag). It has no kicker: `kick_speed_m_s` is the speed a ball leaves
    /// a robot driving through it at full speed.
    pub const VSS: Self = Self {
        half_size_m: 0.0375,
        half_track_m: 0.040,
        height_m: 0.056,
        motor_time_constant_s: 0.08,
        kick_speed_m_s: 1.2,
    };

    /// Radius of the circle round the centre that holds the body (the corners), m.
    pub fn radius_m(&self) -> f32 {
        self.half_size_m * core::f32::consts::SQRT_2
    }

    /// Checks that every dimension is finite and positive.
    ///
    /// # Errors
    /// The first impossible value, by name.
    pub fn validate(&self) -> Result<(), GeometryError> {
        positive(&[
            ("robot.half_size_m", self.half_size_m),
            ("robot.half_track_m", self.half_track_m),
            ("robot.height_m", self.height_m),
            ("robot.motor_time_constant_s", self.motor_time_constant_s),
            ("robot.kick_speed_m_s", self.kick_speed_m_s),
        ])
    }
}

impl Default for RobotModel {
    fn default() -> Self {
        Self::CMUNITED99
    }
}

/// The ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallModel {
    /// Radius, m.
    pub radius_m: f32,
    /// Mass, kg.
    pub mass_kg: f32,
}

impl BallModel {
    /// The orange golf ball of RoboCup-99 small-size: 42.7 mm, 46 g.
    pub const GOLF: Self = Self { radius_m: 0.02135, mass_kg: 0.046 };
}

/// A field with walls and two goals, in the field frame. Metres.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FieldGeometry {
    /// Goal line to goal line along x, m.
    pub length: f32,
    /// Wall to wall along y, m.
    pub width: f32,
    /// Goal mouth, m.
    pub goal_width: f32,
    /// Goal depth behind the goal line, m.
    pub goal_depth: f32,
    /// Thickness of the walls (outside the playing area), m.
    pub wall_thickness: f32,
}

/// The range a field's length and width must lie in, m: from the smallest field a robot can
/// play on to a little over a modern SSL division A field (12 m × 9 m).
pub const FIELD_SIDE_M: (f32, f32) = (0.5, 15.0);

/// The named field presets.
pub const FIELD_PRESETS: [(&str, FieldGeometry); 3] =
    [("robocup99", FieldGeometry::ROBOCUP99), ("vss3", FieldGeometry::VSS3), ("vss5", FieldGeometry::VSS5)];

impl FieldGeometry {
    /// RoboCup-99 small-size: 2.74 m × 1.525 m, 0.50 m goals 0.18 m deep.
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
        FIELD_PRESETS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
    }

    /// Checks that every dimension is finite and positive and the goal fits the end wall.
    ///
    /// # Errors
    /// The first impossible value, by name.
    pub fn validate(&self) -> Result<(), GeometryError> {
        positive(&[
            ("field.length", self.length),
            ("field.width", self.width),
            ("field.goal_width", self.goal_width),
            ("field.goal_depth", self.goal_depth),
            ("field.wall_thickness", self.wall_thickness),
        ])?;
        if self.goal_width >= self.width {
            return Err(GeometryError::GoalTooWide { goal_width: self.goal_width, width: self.width });
        }
        for (name, value) in [("field.length", self.length), ("field.width", self.width)] {
            if !(FIELD_SIDE_M.0..=FIELD_SIDE_M.1).contains(&value) {
                return Err(GeometryError::OutOfRange {
                    name,
                    value,
                    lo: FIELD_SIDE_M.0,
                    hi: FIELD_SIDE_M.1,
                });
            }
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

    /// Half the goal mouth, m.
    pub fn half_goal(&self) -> f32 {
        self.goal_width / 2.0
    }

    /// Whether a point lies on the playing area (inside the walls, goals excluded).
    pub fn contains(&self, x: f32, y: f32) -> bool {
        x.abs() <= self.half_length() && y.abs() <= self.half_width()
    }

    /// Whether a point lies inside one of the goals (behind a goal line, within the mouth);
    /// the sign of the goal's x side if so.
    pub fn goal_side(&self, x: f32, y: f32) -> Option<f32> {
        (x.abs() > self.half_length() && y.abs() < self.half_goal()).then_some(if x < 0.0 {
            -1.0
        } else {
            1.0
        })
    }
}

impl Default for FieldGeometry {
    fn default() -> Self {
        Self::ROBOCUP99
    }
}

/// An impossible robot or field.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A dimension that must be a finite positive number is not.
    #[error("{name} = {value}: must be a positive number")]
    NotPositive {
        /// The configuration key.
        name: &'static str,
        /// Its value.
        value: f32,
    },
    /// A dimension outside its physical range.
    #[error("{name} = {value}: expected {lo} to {hi} m")]
    OutOfRange {
        /// The configuration key.
        name: &'static str,
        /// Its value.
        value: f32,
        /// The least allowed, m.
        lo: f32,
        /// The most allowed, m.
        hi: f32,
    },
    /// The goal mouth is not narrower than the field.
    #[error("field.goal_width = {goal_width} is not narrower than field.width = {width}")]
    GoalTooWide {
        /// Goal mouth, m.
        goal_width: f32,
        /// Field width, m.
        width: f32,
    },
}

fn positive(values: &[(&'static str, f32)]) -> Result<(), GeometryError> {
    match values.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        Some(&(name, value)) => Err(GeometryError::NotPositive { name, value }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_lands_in_the_half_open_interval() {
        for (a, want) in
            [(0.0, 0.0), (PI, PI), (-PI, PI), (3.0 * PI, PI), (TAU + 0.5, 0.5), (-TAU - 0.5, -0.5)]
        {
            let w = wrap_angle(a);
            assert!((w - want).abs() < 1e-5, "wrap({a}) = {w}, want {want}");
        }
        for i in -400..400 {
            let w = wrap_angle(i as f32 * 0.1);
            assert!(w > -PI && w <= PI, "{w}");
        }
    }

    #[test]
    fn wrap_skipping_the_remainder_in_range_is_the_remainder_bit_for_bit() {
        let reference = |a: f32| {
            let mut r = (a + PI) % TAU;
            if r < 0.0 {
                r += TAU;
            }
            let r = r - PI;
            if r <= -PI { r + TAU } else { r }
        };
        for i in -200_000..200_000 {
            let a = i as f32 * 1.234_567e-4;
            assert_eq!(wrap_angle(a).to_bits(), reference(a).to_bits(), "{a}");
        }
        for a in [PI, -PI, TAU, -TAU, PI + 1e-6, -PI - 1e-6, 1e9, -1e9, f32::MIN_POSITIVE] {
            assert_eq!(wrap_angle(a).to_bits(), reference(a).to_bits(), "{a}");
        }
        assert!(wrap_angle(f32::NAN).is_nan());
    }

    #[test]
    fn presets_are_valid_and_named() {
        for (name, f) in FIELD_PRESETS {
            assert_eq!(f.validate(), Ok(()), "{name}");
            assert_eq!(FieldGeometry::preset(name), Some(f));
        }
        assert_eq!(FieldGeometry::preset("vss7"), None);
        assert_eq!(RobotModel::CMUNITED99.validate(), Ok(()));
    }

    #[test]
    fn impossible_geometry_is_named() {
        let f = FieldGeometry { goal_width: 2.0, ..FieldGeometry::ROBOCUP99 };
        assert!(matches!(f.validate(), Err(GeometryError::GoalTooWide { .. })));
        let f = FieldGeometry { length: -1.0, ..FieldGeometry::ROBOCUP99 };
        assert_eq!(f.validate(), Err(GeometryError::NotPositive { name: "field.length", value: -1.0 }));
        let r = RobotModel { half_track_m: f32::NAN, ..RobotModel::CMUNITED99 };
        assert!(matches!(r.validate(), Err(GeometryError::NotPositive { name: "robot.half_track_m", .. })));
    }

    #[test]
    fn goals_are_behind_the_lines_within_the_mouth() {
        let f = FieldGeometry::ROBOCUP99;
        assert_eq!(f.goal_side(1.40, 0.1), Some(1.0));
        assert_eq!(f.goal_side(-1.40, -0.1), Some(-1.0));
        assert_eq!(f.goal_side(1.40, 0.3), None);
        assert_eq!(f.goal_side(1.30, 0.0), None);
    }
}
