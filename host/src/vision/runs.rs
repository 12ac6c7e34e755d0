//! Run-length encoding: each row as runs of one colour class (pixels of no class are skipped).

use super::{
    frame::{FrameRef, PixelFormat},
    lut::{ColorLut, NONE, rgb_to_yuv},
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

/// Classifies every pixel of `frame` and appends its runs to `out` (cleared first), row by row,
/// left to right. Returns the index in `out` where each row's runs start (one more entry at the
/// end for the total).
pub fn encode(frame: &FrameRef<'_>, lut: &ColorLut, out: &mut Vec<Run>, row_starts: &mut Vec<usize>) {
    out.clear();
    row_starts.clear();
    for y in 0..frame.height() {
        row_starts.push(out.len());
        let row = frame.row(y);
        let mut cur = NONE;
        let mut start = 0u16;
        let mut push = |x: u16, class: u8, cur: &mut u8, start: &mut u16| {
            if class != *cur {
                if *cur != NONE {
                    out.push(Run { y: y as u16, x0: *start, x1: x, class: *cur });
                }
                *cur = class;
                *start = x;
            }
        };
        match frame.format() {
            PixelFormat::Yuyv => {
                for (i, q) in row.chunks_exact(4).enumerate() {
                    let x = (i * 2) as u16;
                    push(x, lut.classify(q[0], q[1], q[3]), &mut cur, &mut start);
                    push(x + 1, lut.classify(q[2], q[1], q[3]), &mut cur, &mut start);
                }
            }
            PixelFormat::Rgb24 => {
                for (i, p) in row.chunks_exact(3).enumerate() {
                    let (yy, u, v) = rgb_to_yuv(p[0], p[1], p[2]);
                    push(i as u16, lut.classify(yy, u, v), &mut cur, &mut start);
                }
            }
        }
        push(frame.width() as u16, NONE, &mut cur, &mut start);
    }
    row_starts.push(out.len());
}
