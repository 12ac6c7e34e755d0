//! Connected regions: runs of one class that touch on consecutive rows (4-connectivity) are
//! joined by union-find; each region gets its area, centroid and bounding box.

use super::runs::Run;

/// A connected region of one colour class.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// Colour class.
    pub class: u8,
    /// Pixels.
    pub area: u32,
    /// Centroid, px (pixel centres at +0.5).
    pub cx: f32,
    /// Centroid, px.
    pub cy: f32,
    /// Bounding box, px: first column and row, one past the last.
    pub bbox: [u16; 4],
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let p = parent[i as usize];
        parent[i as usize] = parent[p as usize];
        i = p;
    }
    i
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        // The smaller index is the root, so roots stay in scan order.
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        parent[hi as usize] = lo;
    }
}

/// Scratch space of [`connect`], kept between frames so that a warm one allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    parent: Vec<u32>,
    slot: Vec<u32>,
    sums: Vec<(f64, f64)>,
}

/// Joins `runs` (as [`super::runs::encode`] left them, with their `row_starts`) into regions,
/// appended to `out` (cleared first).
pub fn connect(runs: &[Run], row_starts: &[usize], scratch: &mut Scratch, out: &mut Vec<Region>) {
    out.clear();
    let Scratch { parent, slot, sums } = scratch;
    parent.clear();
    parent.extend(0..runs.len() as u32);
    for w in row_starts.windows(3) {
        let (prev, cur) = (w[0]..w[1], w[1]..w[2]);
        let (mut i, mut j) = (prev.start, cur.start);
        while i < prev.end && j < cur.end {
            let (a, b) = (&runs[i], &runs[j]);
            if a.x1 > b.x0 && b.x1 > a.x0 && a.class == b.class {
                union(parent, i as u32, j as u32);
            }
            if a.x1 < b.x1 {
                i += 1;
            } else {
                j += 1;
            }
        }
    }
    // Accumulate per root, in the order roots appear.
    slot.clear();
    slot.resize(runs.len(), u32::MAX);
    sums.clear();
    for (k, r) in runs.iter().enumerate() {
        let root = find(parent, k as u32) as usize;
        if slot[root] == u32::MAX {
            slot[root] = out.len() as u32;
            out.push(Region { class: r.class, area: 0, cx: 0.0, cy: 0.0, bbox: [r.x0, r.y, r.x1, r.y + 1] });
            sums.push((0.0, 0.0));
        }
        let s = slot[root] as usize;
        let len = u32::from(r.x1 - r.x0);
        let g = &mut out[s];
        g.area += len;
        g.bbox = [g.bbox[0].min(r.x0), g.bbox[1].min(r.y), g.bbox[2].max(r.x1), g.bbox[3].max(r.y + 1)];
        // Sum of pixel-centre x over the run: len · (x0 + x1) / 2.
        sums[s].0 += f64::from(len) * (f64::from(r.x0) + f64::from(r.x1)) / 2.0;
        sums[s].1 += f64::from(len) * (f64::from(r.y) + 0.5);
    }
    for (g, &mut (sx, sy)) in out.iter_mut().zip(sums) {
        g.cx = (sx / f64::from(g.area)) as f32;
        g.cy = (sy / f64::from(g.area)) as f32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(y: u16, x0: u16, x1: u16, class: u8) -> Run {
        Run { y, x0, x1, class }
    }

    #[test]
    fn joins_touching_runs_of_one_class_only() {
        // Row 0: A [0,3) and B [5,8); row 1: A [2,6) touches both but only A's class matches
        // the first; row 2: class 1 [6,7) touches nothing of its class.
        let runs = [run(0, 0, 3, 0), run(0, 5, 8, 1), run(1, 2, 6, 0), run(2, 6, 7, 1)];
        let starts = [0, 2, 3, 4];
        let (mut scratch, mut out) = (Scratch::default(), Vec::new());
        connect(&runs, &starts, &mut scratch, &mut out);
        assert_eq!(out.len(), 3, "{out:?}");
        assert_eq!((out[0].class, out[0].area, out[0].bbox), (0, 7, [0, 0, 6, 2]));
        assert!((out[0].cx - (3.0 * 1.5 + 4.0 * 4.0) / 7.0).abs() < 1e-5);
        assert!((out[0].cy - (3.0 * 0.5 + 4.0 * 1.5) / 7.0).abs() < 1e-5);
        assert_eq!(out[1].area, 3);
        assert_eq!(out[2].area, 1);
    }

    #[test]
    fn a_u_shape_becomes_one_region() {
        // Two legs joined at the bottom: union-find must merge them late.
        let runs = [run(0, 0, 1, 2), run(0, 4, 5, 2), run(1, 0, 1, 2), run(1, 4, 5, 2), run(2, 0, 5, 2)];
        let starts = [0, 2, 4, 5];
        let (mut scratch, mut out) = (Scratch::default(), Vec::new());
        connect(&runs, &starts, &mut scratch, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].area, 9);
    }
}
