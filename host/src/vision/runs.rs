//! Run-length encoding: each row as runs of one colour class (pixels of no class are skipped).

use super::{
    frame::{FrameRef, PixelFormat},
    lut::{BLOCK_PAIRS, ColorLut, NONE, rgb_to_yuv},
};

/// A horizontal run of pixels of one class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// Row, px.
    pub y: u16,
    /// First column, px.
    pub x0: u16,
    /// One past the last column, px.
    pub x1: u16,
    /// Colour class.
    pub class: u8,
}

/// The run being built along one row.
struct RowRuns<'a> {
    out: &'a mut Vec<Run>,
    y: u16,
    /// The class of the run in hand ([`NONE`]: none).
    class: u8,
    /// Its first column.
    start: u16,
}

impl RowRuns<'_> {
    /// Pixel `x` is of `class`: the run in hand ends when the class changes.
    #[inline]
    fn pixel(&mut self, x: u16, class: u8) {
        if class != self.class {
            if self.class != NONE {
                self.out.push(Run { y: self.y, x0: self.start, x1: x, class: self.class });
            }
            self.class = class;
            self.start = x;
        }
    }

    /// The YUYV pairs in `bytes`, the first at column `x`.
    #[inline]
    fn yuyv_pairs(&mut self, lut: &ColorLut, x: u16, bytes: &[u8]) {
        for (i, q) in bytes.chunks_exact(4).enumerate() {
            let x = x + 2 * i as u16;
            let m = lut.uv_mask(q[1], q[3]);
            self.pixel(x, lut.classify_masked(q[0], m));
            self.pixel(x + 1, lut.classify_masked(q[2], m));
        }
    }
}

/// Classifies every pixel of `frame` and appends its runs to `out` (cleared first), row by row,
/// left to right. Returns the index in `out` where each row's runs start (one more entry at the
/// end for the total). YUYV rows go by blocks of [`BLOCK_PAIRS`] pairs: a block that can hold
/// no class is passed over whole.
pub fn encode(frame: &FrameRef<'_>, lut: &ColorLut, out: &mut Vec<Run>, row_starts: &mut Vec<usize>) {
    out.clear();
    row_starts.clear();
    for y in 0..frame.height() {
        row_starts.push(out.len());
        let row = frame.row(y);
        let mut runs = RowRuns { out: &mut *out, y: y as u16, class: NONE, start: 0 };
        match frame.format() {
            PixelFormat::Yuyv => {
                let blocks = row.chunks_exact(4 * BLOCK_PAIRS);
                let rest = blocks.remainder();
                let mut x = 0u16;
                for block in blocks {
                    match <&[u8; 4 * BLOCK_PAIRS]>::try_from(block) {
                        Ok(b) if !lut.block_may_classify(b) => runs.pixel(x, NONE),
                        _ => runs.yuyv_pairs(lut, x, block),
                    }
                    x += 2 * BLOCK_PAIRS as u16;
                }
                runs.yuyv_pairs(lut, x, rest);
            }
            PixelFormat::Rgb24 => {
                for (i, p) in row.chunks_exact(3).enumerate() {
                    let (yy, u, v) = rgb_to_yuv(p[0], p[1], p[2]);
                    runs.pixel(i as u16, lut.classify(yy, u, v));
                }
            }
        }
        runs.pixel(frame.width() as u16, NONE);
    }
    row_starts.push(out.len());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::lut::{ColorCalibration, SIM_CALIBRATION};

    /// The plain encoder, pixel by pixel through the three tables: what [`encode`] must give.
    fn reference(frame: &FrameRef<'_>, lut: &ColorLut) -> Vec<Run> {
        let mut out = Vec::new();
        for y in 0..frame.height() {
            let row = frame.row(y);
            let classes: Vec<u8> = row
                .chunks_exact(4)
                .flat_map(|q| [lut.classify(q[0], q[1], q[3]), lut.classify(q[2], q[1], q[3])])
                .chain([NONE])
                .collect();
            let mut start = 0;
            for x in 1..classes.len() {
                if classes[x] != classes[x - 1] {
                    if classes[x - 1] != NONE {
                        out.push(Run { y: y as u16, x0: start, x1: x as u16, class: classes[x - 1] });
                    }
                    start = x as u16;
                }
            }
        }
        out
    }

    #[test]
    fn block_skipping_gives_the_runs_of_the_plain_encoder_bit_for_bit() {
        let lut = ColorLut::new(&ColorCalibration::parse(SIM_CALIBRATION).expect("parses")).expect("builds");
        // Noise that hits every class often, in frames whose widths end mid-block; and carpet
        // with scattered patches of each class's colours.
        let mut state = 0x1234_5678_u32;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state
        };
        let palette: Vec<[u8; 4]> = camera::pattern::ColorClass::ALL
            .iter()
            .map(|c| {
                let [r, g, b] = c.rgb();
                let (y, u, v) = rgb_to_yuv(r, g, b);
                [y, u, y, v]
            })
            .collect();
        for (width, height) in [(640u32, 48u32), (34, 20), (62, 9), (2, 3)] {
            for kind in 0..3 {
                let data: Vec<u8> = (0..width * height / 2)
                    .flat_map(|_| {
                        let r = next();
                        match kind {
                            0 => r.to_le_bytes(),
                            1 if r % 7 == 0 => palette[(r >> 8) as usize % palette.len()],
                            _ => [110, 120, 110, 125],
                        }
                    })
                    .collect();
                let frame = FrameRef::new(PixelFormat::Yuyv, width, height, &data).expect("a frame");
                let (mut runs, mut starts) = (Vec::new(), Vec::new());
                encode(&frame, &lut, &mut runs, &mut starts);
                assert_eq!(runs, reference(&frame, &lut), "{width}x{height}, kind {kind}");
                assert_eq!(starts.len(), height as usize + 1);
                if kind == 1 && width * height >= 600 {
                    assert!(!runs.is_empty(), "the patches are found in {width}x{height}");
                }
            }
        }
    }
}
