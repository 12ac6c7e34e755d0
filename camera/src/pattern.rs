//! The markers on the robots' tops and the colours of the scene, as the simulator paints them
//! and the vision reads them.
//!
//! Each of our robots carries its team's marker (a disc at the centre) and two id patches in
//! front of it, left and right of the heading; the patch colours give the id (3 colours, two
//! patches: ids 0..=8) and the side the patches are on gives the heading. Opponents carry their
//! team marker only, as in 1999.

use glam::Vec2;

/// The colour classes the vision knows, in priority order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ColorClass {
    /// The ball.
    Orange = 0,
    /// Yellow team marker.
    Yellow = 1,
    /// Blue team marker.
    Blue = 2,
    /// Id patch.
    Green = 3,
    /// Id patch.
    Pink = 4,
    /// Id patch.
    Cyan = 5,
}

impl ColorClass {
    /// Every class, in priority order.
    pub const ALL: [Self; 6] = [Self::Orange, Self::Yellow, Self::Blue, Self::Green, Self::Pink, Self::Cyan];
    /// The id patch colours, in the order of their digit.
    pub const PATCHES: [Self; 3] = [Self::Green, Self::Pink, Self::Cyan];

    /// The class's name in calibration files.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Orange => "orange",
            Self::Yellow => "yellow",
            Self::Blue => "blue",
            Self::Green => "green",
            Self::Pink => "pink",
            Self::Cyan => "cyan",
        }
    }

    /// The colour the simulator paints, RGB.
    pub const fn rgb(self) -> [u8; 3] {
        match self {
            Self::Orange => [255, 110, 0],
            Self::Yellow => [250, 230, 20],
            Self::Blue => [20, 60, 230],
            Self::Green => [20, 200, 40],
            Self::Pink => [250, 60, 180],
            Self::Cyan => [20, 220, 230],
        }
    }

    /// The digit of an id patch colour.
    pub fn patch_digit(self) -> Option<u8> {
        Self::PATCHES.iter().position(|&c| c == self).map(|i| i as u8)
    }
}

/// The carpet the simulator paints, RGB.
pub const CARPET_RGB: [u8; 3] = [40, 90, 40];
/// The robots' tops the simulator paints, RGB.
pub const ROBOT_TOP_RGB: [u8; 3] = [30, 30, 30];
/// The walls and lines the simulator paints, RGB.
pub const WHITE_RGB: [u8; 3] = [235, 235, 235];

/// Geometry of the markers on a robot's top, m, in the robot's frame (x forward, y left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pattern {
    /// Radius of the team marker at the centre, m.
    pub marker_radius: f32,
    /// Radius of each id patch, m.
    pub patch_radius: f32,
    /// Where the left patch's centre is (the right one is mirrored in y), m.
    pub patch_offset: Vec2,
}

impl Default for Pattern {
    fn default() -> Self {
        Self { marker_radius: 0.025, patch_radius: 0.017, patch_offset: Vec2::new(0.040, 0.035) }
    }
}

impl Pattern {
    /// Ids a pattern can tell apart.
    pub const IDS: u8 = 9;

    /// The (left, right) patch colours of robot `id` (0..9).
    pub fn patches(id: u8) -> (ColorClass, ColorClass) {
        let p = ColorClass::PATCHES;
        (p[usize::from(id / 3 % 3)], p[usize::from(id % 3)])
    }

    /// The id of a (left, right) pair of patch colours.
    pub fn id(left: ColorClass, right: ColorClass) -> Option<u8> {
        Some(left.patch_digit()? * 3 + right.patch_digit()?)
    }
}
