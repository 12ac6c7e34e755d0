//! Colour classification, CMVision style: three 256-entry tables, one per channel, each entry a
//! bit mask of the classes whose threshold range holds that value; a pixel's classes are the
//! AND of its Y, U and V entries, and the first class in priority order wins.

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

/// The three tables.
#[derive(Debug, Clone)]
pub struct ColorLut {
    y: [u8; 256],
    u: [u8; 256],
    v: [u8; 256],
    /// Class of each of the 64 masks of 6 bits: the first set bit, or [`NONE`].
    first: [u8; 64],
}

impl ColorLut {
    /// Builds the tables.
    ///
    /// # Errors
    /// A class is missing or one of its ranges is empty.
    pub fn new(cal: &ColorCalibration) -> Result<Self, CalibrationError> {
        let mut lut = Self { y: [0; 256], u: [0; 256], v: [0; 256], first: [NONE; 64] };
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
        Ok(lut)
    }

    /// The class of one YUV value ([`NONE`] for none).
    #[inline]
    pub fn classify(&self, y: u8, u: u8, v: u8) -> u8 {
        self.first[usize::from(self.y[usize::from(y)] & self.u[usize::from(u)] & self.v[usize::from(v)] & 63)]
    }
}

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
}
