//! Open angles: what part of a range of directions from a point is not shadowed by robots. One
//! piece of geometry for three of section 3's ideas: the goalkeeper's bisector of the open goal
//! (3.1), the defender's widest free direction to clear (3.2) and the shot's open goal (3.3.2).

use crate::geom::{Vec2, wrap};

/// Most shadows one query takes (every robot on the field, and room to spare).
pub const MAX_SHADOWS: usize = 16;

/// A range of directions, as angles relative to an axis, rad (`lo <= hi`, both in (-π, π)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// The lower bound, rad.
    pub lo: f32,
    /// The upper bound, rad.
    pub hi: f32,
}

impl Span {
    /// Its width, rad.
    pub fn width(&self) -> f32 {
        self.hi - self.lo
    }

    /// Its middle, rad.
    pub fn middle(&self) -> f32 {
        0.5 * (self.lo + self.hi)
    }
}

/// Directions seen from one point, measured from an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Where the directions start, m.
    pub from: Vec2,
    /// The axis angles are measured from, rad (field or brain frame, as `from`).
    pub axis: f32,
}

impl View {
    /// The angle of `p` from the axis, rad in (-π, π].
    pub fn angle_of(&self, p: Vec2) -> f32 {
        let d = p - self.from;
        wrap(d.y.atan2(d.x) - self.axis)
    }

    /// The unit vector at `angle` from the axis.
    pub fn direction(&self, angle: f32) -> Vec2 {
        let a = self.axis + angle;
        Vec2::new(a.cos(), a.sin())
    }

    /// The directions a disc at `centre` of `radius` hides, only counting discs in front of
    /// `within` m; `None` for a disc that covers the point itself or is beyond `within`.
    pub fn shadow(&self, centre: Vec2, radius: f32, within: f32) -> Option<Span> {
        let d = (centre - self.from).length();
        if d <= radius || d - radius > within {
            return None;
        }
        let mid = self.angle_of(centre);
        let half = (radius / d).asin();
        Some(Span { lo: mid - half, hi: mid + half })
    }
}

/// The shadows, as `view` sees them, of discs of `radius` at `centres`, those within `within` m.
pub fn shadows(
    view: &View,
    centres: impl IntoIterator<Item = Vec2>,
    radius: f32,
    within: f32,
) -> heapless::Vec<Span, MAX_SHADOWS> {
    let mut out = heapless::Vec::new();
    for c in centres {
        if let Some(s) = view.shadow(c, radius, within) {
            // More shadows than the list holds: the rest are ignored (more than every robot).
            let _ = out.push(s);
        }
    }
    out
}

/// A goal mouth between the posts at `a` and `b` as seen from `from`: the view (its axis on the
/// mouth's middle) and the span of directions between the posts.
pub fn mouth(from: Vec2, a: Vec2, b: Vec2) -> (View, Span) {
    let mid = (a + b) / 2.0 - from;
    let view = View { from, axis: mid.y.atan2(mid.x) };
    let (x, y) = (view.angle_of(a), view.angle_of(b));
    (view, Span { lo: x.min(y), hi: x.max(y) })
}

/// The free parts of `range` once `shadows` are taken out: the widest one (if any is left) and
/// the total free width, rad.
pub fn free(range: Span, shadows: &[Span]) -> (Option<Span>, f32) {
    let mut sorted: heapless::Vec<Span, MAX_SHADOWS> = heapless::Vec::new();
    for s in shadows.iter().filter(|s| s.hi > range.lo && s.lo < range.hi) {
        // More shadows than the list holds: the rest are ignored (more than every robot).
        let _ = sorted.push(*s);
    }
    sorted.sort_unstable_by(|a, b| a.lo.total_cmp(&b.lo));
    let (mut widest, mut total) = (None::<Span>, 0.0);
    let mut start = range.lo;
    let mut consider = |lo: f32, hi: f32| {
        if hi > lo {
            total += hi - lo;
            if widest.is_none_or(|w| hi - lo > w.width()) {
                widest = Some(Span { lo, hi });
            }
        }
    };
    for s in &sorted {
        consider(start, s.lo.min(range.hi));
        start = start.max(s.hi);
    }
    consider(start, range.hi);
    (widest, total)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shadows_are_taken_out_and_the_widest_gap_is_found() {
        let v = View { from: Vec2::ZERO, axis: 0.0 };
        let range = Span { lo: -1.0, hi: 1.0 };
        assert_eq!(free(range, &[]), (Some(range), 2.0));
        // A disc straight ahead of radius sin(0.2) at 1 m hides [-0.2, 0.2].
        let s = v.shadow(Vec2::X, 0.2f32.sin(), 5.0).expect("in front");
        assert!((s.lo + 0.2).abs() < 1e-5 && (s.hi - 0.2).abs() < 1e-5, "{s:?}");
        let (w, total) = free(range, &[s, Span { lo: 0.5, hi: 2.0 }]);
        assert!((total - 1.1).abs() < 1e-5, "{total}");
        let w = w.expect("a gap");
        assert!((w.lo + 1.0).abs() < 1e-5 && (w.hi + 0.2).abs() < 1e-5, "{w:?}");
        // Everything hidden: nothing free.
        assert_eq!(free(range, &[Span { lo: -2.0, hi: 2.0 }]), (None, 0.0));
        // Beyond the distance asked about, or covering the point: no shadow.
        assert_eq!(v.shadow(Vec2::new(3.0, 0.0), 0.1, 1.0), None);
        assert_eq!(v.shadow(Vec2::new(0.05, 0.0), 0.1, 1.0), None);
    }
}
