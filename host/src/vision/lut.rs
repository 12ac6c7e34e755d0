//! Colour classification, CMVision style: three 256-entry tables, one per channel, each entry a
//! bit mask of the classes whose threshold range holds that value; a pixel's classes are the
//! AND of its Y, U and V entries, and the first class in priority order wins.
//!
//! For YUYV frames, where a pair of pixels shares its U and V, a 64 KiB table gives the pair's
//! U·V mask in one lookup; and a rectangle of the U·V plane that holds no class, worked out
//! when the tables are built (the one around the neutral colours, where carpet, lines and
//! walls lie, that covers most of them), lets a block of 16 pairs be shown to hold no class at
//! all with a few vector compares: [`ColorLut::block_may_classify`]. A block that may hold a
//! class is classified pixel by pixel, so the rectangle changes the speed, never the result.

use camera::pattern::ColorClass;
use serde::Deserialize;

/// A pixel of no class.
pub const NONE: u8 = 0xFF;

/// Why a colour calibration was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CalibrationError {
    /// The file could not be read.
    #[error("cannot read colour calibration {path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// Not valid TOML, an unknown key, or a malformed range.
    #[error("colour calibration: {0}")]
    Parse(String),
    /// A colour the vision needs is missing.
    #[error("colour calibration lacks `{0}`")]
    Missing(&'static str),
    /// A colour's thresholds hold no value at all.
    #[error("`{0}` classifies nothing: its {1} range is empty")]
    Empty(&'static str, &'static str),
}

/// Inclusive threshold ranges of one class in Y, U and V.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thresholds {
    /// Luma range.
    pub y: [u8; 2],
    /// Blue-difference range.
    pub u: [u8; 2],
    /// Red-difference range.
    pub v: [u8; 2],
}

/// The thresholds of every class (a colour calibration file, TOML: a table per colour with
/// `y`, `u` and `v` ranges).
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColorCalibration {
    orange: Option<Thresholds>,
    yellow: Option<Thresholds>,
    blue: Option<Thresholds>,
    green: Option<Thresholds>,
    pink: Option<Thresholds>,
    cyan: Option<Thresholds>,
}

/// The colour calibration that matches the simulator's palette and lighting.
pub const SIM_CALIBRATION: &str = include_str!("../../config/colors-sim.toml");

impl ColorCalibration {
    /// Parses calibration text.
    ///
    /// # Errors
    /// Invalid TOML or an unknown key.
    pub fn parse(text: &str) -> Result<Self, CalibrationError> {
        toml::from_str(text).map_err(|e| CalibrationError::Parse(e.to_string()))
    }

    /// Reads a calibration file.
    ///
    /// # Errors
    /// The file cannot be read or parsed.
    pub fn load(path: &std::path::Path) -> Result<Self, CalibrationError> {
        let text = camera::text_file::read(path, "colour calibration").map_err(|e| {
            CalibrationError::Read { path: path.display().to_string(), reason: e.to_string() }
        })?;
        Self::parse(&text)
    }

    fn get(&self, c: ColorClass) -> Option<Thresholds> {
        match c {
            ColorClass::Orange => self.orange,
            ColorClass::Yellow => self.yellow,
            ColorClass::Blue => self.blue,
            ColorClass::Green => self.green,
            ColorClass::Pink => self.pink,
            ColorClass::Cyan => self.cyan,
        }
    }
}

/// Pixel pairs in a block of [`ColorLut::block_may_classify`] (64 bytes of YUYV).
pub const BLOCK_PAIRS: usize = 16;

/// The three tables.
#[derive(Debug, Clone)]
pub struct ColorLut {
    y: [u8; 256],
    u: [u8; 256],
    v: [u8; 256],
    /// Class of each of the 64 masks of 6 bits: the first set bit, or [`NONE`].
    first: [u8; 64],
    /// `u[u] & v[v]` at `u << 8 | v`.
    uv: Box<[u8]>,
    /// A classless rectangle of the U·V plane as its first and last (U, V) repeated over 8
    /// pairs: the layout of a pair's U and V bytes side by side (255, 0 when there is none:
    /// no byte lies between).
    empty: (wide::u8x16, wide::u8x16),
}

impl ColorLut {
    /// Builds the tables.
    ///
    /// # Errors
    /// A class is missing or one of its ranges is empty.
    pub fn new(cal: &ColorCalibration) -> Result<Self, CalibrationError> {
        let mut lut = Self {
            y: [0; 256],
            u: [0; 256],
            v: [0; 256],
            first: [NONE; 64],
            uv: vec![0; 1 << 16].into_boxed_slice(),
            empty: (wide::u8x16::splat(255), wide::u8x16::ZERO),
        };
        for c in ColorClass::ALL {
            let t = cal.get(c).ok_or(CalibrationError::Missing(c.name()))?;
            let bit = 1u8 << (c as u8);
            for (table, range, name) in
                [(&mut lut.y, t.y, "y"), (&mut lut.u, t.u, "u"), (&mut lut.v, t.v, "v")]
            {
                if range[0] > range[1] {
                    return Err(CalibrationError::Empty(c.name(), name));
                }
                for e in &mut table[usize::from(range[0])..=usize::from(range[1])] {
                    *e |= bit;
                }
            }
        }
        for (m, f) in lut.first.iter_mut().enumerate() {
            if m != 0 {
                *f = (m as u8).trailing_zeros() as u8;
            }
        }
        for (i, m) in lut.uv.iter_mut().enumerate() {
            *m = lut.u[i >> 8] & lut.v[i & 0xFF];
        }
        if let Some([u0, u1, v0, v1]) = empty_rectangle(&lut.uv) {
            // U at even bytes, V at odd, as `block_may_classify` packs them.
            let side_by_side =
                |u: u8, v: u8| wide::u8x16::from(std::array::from_fn(|i| if i % 2 == 0 { u } else { v }));
            lut.empty = (side_by_side(u0, v0), side_by_side(u1, v1));
        }
        Ok(lut)
    }

    /// Whether any pixel of a block of [`BLOCK_PAIRS`] YUYV pairs can be of a class: `false`
    /// means every one is of none (each pair's U and V lie in the classless rectangle). The U
    /// and V bytes are packed side by side into two vector registers, a few compares each, no
    /// branch.
    #[inline]
    pub fn block_may_classify(&self, block: &[u8; 4 * BLOCK_PAIRS]) -> bool {
        use wide::{i16x8, u8x16, u16x8};
        let load = |i: usize| {
            let mut bytes = [0u8; 16];
            bytes.copy_from_slice(&block[16 * i..16 * i + 16]);
            // Each pair as two u16 (Y0 U, Y1 V): the high bytes are U and V.
            bytemuck::cast::<u16x8, i16x8>(bytemuck::cast::<[u8; 16], u16x8>(bytes) >> 8)
        };
        let (first, last) = self.empty;
        let mut open = u16x8::ZERO;
        for uv in [u8x16::narrow_i16x8(load(0), load(1)), u8x16::narrow_i16x8(load(2), load(3))] {
            // first <= byte <= last: both saturating differences zero; a pair (U, V as one u16)
            // is inside when both its bytes are.
            let inside = (first.saturating_sub(uv) | uv.saturating_sub(last)).simd_eq(u8x16::ZERO);
            open |= bytemuck::cast::<u8x16, u16x8>(inside).simd_eq(u16x8::MAX).simd_eq(u16x8::ZERO);
        }
        open.any()
    }

    /// The classes a pair's U and V allow (a mask for [`ColorLut::classify_masked`]).
    #[inline]
    pub fn uv_mask(&self, u: u8, v: u8) -> u8 {
        self.uv[usize::from(u) << 8 | usize::from(v)]
    }

    /// The class of a pixel of luma `y` whose pair allows `uv_mask`.
    #[inline]
    pub fn classify_masked(&self, y: u8, uv_mask: u8) -> u8 {
        self.first[usize::from(self.y[usize::from(y)] & uv_mask & 63)]
    }

    /// The class of one YUV value ([`NONE`] for none).
    #[inline]
    pub fn classify(&self, y: u8, u: u8, v: u8) -> u8 {
        self.first[usize::from(self.y[usize::from(y)] & self.u[usize::from(u)] & self.v[usize::from(v)] & 63)]
    }
}

/// A rectangle `[u0, u1, v0, v1]` (inclusive) of the U·V plane where the mask table `uv` holds
/// no class, through the neutral point (128, 128) where greys, white lines and a carpet's dull
/// colour lie: of all the rectangles there that reach as far as they can, the one covering the
/// most of the neighbourhood within [`NEUTRAL_REACH`] of it. `None` where the neutral point is
/// of a class itself. (A second rectangle, for what the first leaves, was tried: on the
/// simulator's frames it passed over no more blocks and doubled the test's time.)
fn empty_rectangle(uv: &[u8]) -> Option<[u8; 4]> {
    const C: usize = 128;
    let free = |u: usize, v: usize| uv[u << 8 | v] == 0;
    if !free(C, C) {
        return None;
    }
    // Per U column, the classless V interval through the neutral V.
    let reach = |u: usize| {
        if !free(u, C) {
            return None;
        }
        let lo = (0..=C).rev().take_while(|&v| free(u, v)).last().unwrap_or(C);
        let hi = (C..256).take_while(|&v| free(u, v)).last().unwrap_or(C);
        Some((lo, hi))
    };
    let columns: Vec<Option<(usize, usize)>> = (0..256).map(reach).collect();
    // What `r` covers of the neutral neighbourhood, in cells.
    let window = [C - NEUTRAL_REACH, C + NEUTRAL_REACH, C - NEUTRAL_REACH, C + NEUTRAL_REACH];
    let near = |r: [usize; 4]| {
        let side = |lo: usize, hi: usize| (hi + 1).saturating_sub(lo);
        side(r[0].max(window[0]), r[1].min(window[1])) * side(r[2].max(window[2]), r[3].min(window[3]))
    };
    // Every U extent through the neutral U, with the V extent its columns all allow.
    let mut candidates = Vec::new();
    for u0 in (0..=C).rev() {
        let Some(mut band) = columns[u0] else { break };
        for (u1, column) in columns.iter().enumerate().skip(u0) {
            let Some((lo, hi)) = *column else { break };
            band = (band.0.max(lo), band.1.min(hi));
            if u1 >= C {
                candidates.push([u0, u1, band.0, band.1]);
            }
        }
    }
    candidates.into_iter().max_by_key(|&r| near(r)).map(|r| r.map(|x| x as u8))
}

/// How far from the neutral point (128, 128), in U and V, the classless rectangle is chosen to
/// cover: the dull colours of carpets and walls.
const NEUTRAL_REACH: usize = 48;

/// RGB to YUV (BT.601, full range, integer arithmetic).
#[inline]
pub fn rgb_to_yuv(r: u8, g: u8, b: u8) -> (u8, u8, u8) {
    let (r, g, b) = (i32::from(r), i32::from(g), i32::from(b));
    let y = (77 * r + 150 * g + 29 * b + 128) >> 8;
    let u = ((-43 * r - 85 * g + 128 * b + 128) >> 8) + 128;
    let v = ((128 * r - 107 * g - 21 * b + 128) >> 8) + 128;
    (y.clamp(0, 255) as u8, u.clamp(0, 255) as u8, v.clamp(0, 255) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sim_calibration_classifies_the_sim_palette() {
        let lut = ColorLut::new(&ColorCalibration::parse(SIM_CALIBRATION).expect("parses")).expect("builds");
        for c in ColorClass::ALL {
            let [r, g, b] = c.rgb();
            for scale in [0.75f32, 1.0] {
                let s = |x: u8| (f32::from(x) * scale) as u8;
                let (y, u, v) = rgb_to_yuv(s(r), s(g), s(b));
                assert_eq!(lut.classify(y, u, v), c as u8, "{c:?} at {scale} light: yuv {y} {u} {v}");
            }
        }
        let [r, g, b] = camera::pattern::CARPET_RGB;
        let (y, u, v) = rgb_to_yuv(r, g, b);
        assert_eq!(lut.classify(y, u, v), NONE, "carpet");
    }

    #[test]
    fn a_missing_or_empty_colour_is_named() {
        let without_pink: String = SIM_CALIBRATION.split("[pink]").next().unwrap_or_default().to_string()
            + SIM_CALIBRATION
                .split("[cyan]")
                .nth(1)
                .map(|s| format!("[cyan]{s}"))
                .unwrap_or_default()
                .as_str();
        let e = ColorLut::new(&ColorCalibration::parse(&without_pink).expect("parses")).expect_err("no pink");
        assert_eq!(e, CalibrationError::Missing("pink"));
        let text = "[orange]\ny = [200, 100]\nu = [0, 255]\nv = [0, 255]\n";
        let e = ColorLut::new(&ColorCalibration::parse(text).expect("parses")).expect_err("empty");
        assert_eq!(e, CalibrationError::Empty("orange", "y"));
        assert!(
            matches!(ColorCalibration::parse("[mauve]\ny = [0, 1]\n"), Err(CalibrationError::Parse(m)) if m.contains("mauve"))
        );
    }

    #[test]
    fn the_classless_rectangle_holds_no_class_and_the_carpet() {
        let lut = ColorLut::new(&ColorCalibration::parse(SIM_CALIBRATION).expect("parses")).expect("builds");
        let rect = empty_rectangle(&lut.uv).expect("a rectangle around the neutral point");
        let [u0, u1, v0, v1] = rect;
        for u in u0..=u1 {
            for v in v0..=v1 {
                assert_eq!(lut.uv_mask(u, v), 0, "({u}, {v}) in {rect:?} holds a class");
            }
        }
        // The carpet under the simulator's light (60 % to 105 %), noise aside, lies in it.
        let [r, g, b] = camera::pattern::CARPET_RGB;
        for light in [0.6f32, 0.8, 1.0, 1.05] {
            let s = |x: u8| (f32::from(x) * light) as u8;
            let (_, u, v) = rgb_to_yuv(s(r), s(g), s(b));
            assert!(
                rect[0] <= u && u <= rect[1] && rect[2] <= v && v <= rect[3],
                "carpet ({u}, {v}) at {light}"
            );
        }
        // A class on the neutral point leaves no rectangle: every block is classified in full.
        let grey = SIM_CALIBRATION
            .replace("[orange]\ny = [70, 157]\nu = [41, 91]", "[orange]\ny = [70, 157]\nu = [41, 140]");
        let grey = grey.replace("v = [170, 218]", "v = [100, 218]");
        let lut = ColorLut::new(&ColorCalibration::parse(&grey).expect("parses")).expect("builds");
        assert_eq!(empty_rectangle(&lut.uv), None);
        let block = [128u8; 64];
        assert!(lut.block_may_classify(&block));
    }
}
