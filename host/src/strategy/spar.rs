//! SPAR, Strategic Positioning with Attraction and Repulsion (section 3.3.3): a passive attacker
//! stands where
//!
//! ```text
//! Σ w_O · dist(P, O_i) + Σ w_T · dist(P, T_i) − w_B · dist(P, B) − w_G · dist(P, G)
//! ```
//!
//! is largest, under two constraints: (a) P does not block the active teammate's direct shot
//! (the triangle from the ball to their goal posts, widened by a robot), and (b) P is not
//! behind another robot as the passer sees it (the ball → P line passes clear of every robot).
//! Each repulsion counts only out to a range ([`SparConfig::repulsion_range_m`]): beyond it a
//! robot is far enough, and the attractions decide. Solved every tick by a grid search over
//! the attackers' region followed by a local refinement with halving steps.

use super::Scene;
use crate::geom::Vec2;

/// SPAR's weights and search.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SparConfig {
    /// w_O: repulsion from each opponent.
    pub w_opponent: f32,
    /// w_T: repulsion from each teammate.
    pub w_teammate: f32,
    /// w_B: attraction to the ball.
    pub w_ball: f32,
    /// w_G: attraction to their goal.
    pub w_goal: f32,
    /// A robot further than this repels no more, m.
    pub repulsion_range_m: f32,
    /// The constraints keep P this far (beyond a robot's radius) from the shot triangle and from
    /// every robot's pass shadow, m.
    pub margin_m: f32,
    /// The passive attackers' region: x (brain frame) at least this fraction of the half
    /// length (−1 at our goal line).
    pub min_x: f32,
    /// Robots stand at least this far from the walls, m.
    pub wall_gap_m: f32,
    /// Grid step of the search, m.
    pub grid_m: f32,
    /// Halvings of the local refinement.
    pub refinements: u32,
    /// The place chosen last tick is kept unless a new one is better by this much (in the
    /// objective's units, m).
    pub keep_margin: f32,
}

impl Default for SparConfig {
    fn default() -> Self {
        Self {
            w_opponent: 1.0,
            w_teammate: 1.0,
            w_ball: 0.6,
            w_goal: 1.0,
            repulsion_range_m: 0.5,
            margin_m: 0.02,
            min_x: -0.2,
            wall_gap_m: 0.12,
            grid_m: 0.1,
            refinements: 3,
            keep_margin: 0.05,
        }
    }
}

/// Who SPAR positions around.
#[derive(Debug, Clone, Copy)]
pub struct Spar<'a> {
    /// The configuration.
    pub config: &'a SparConfig,
    /// The field, the ball, the robots.
    pub scene: &'a Scene<'a>,
    /// The robot being placed (left out of the teammates).
    pub me: u8,
    /// Where teammates already placed this tick will stand (they repel like teammates).
    pub placed: &'a [Vec2],
}

fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let s = if ab.length_squared() > 1e-12 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).length()
}

/// Most other robots SPAR weighs (both teams' and the places already given this tick): more
/// than any league fields; beyond it the rest are left out.
pub const MAX_OTHERS: usize = 40;

/// Another robot as SPAR weighs it.
#[derive(Debug, Clone, Copy)]
struct Other {
    at: Vec2,
    /// w_T or w_O.
    weight: f32,
    /// Its distance from the ball, m.
    from_ball: f32,
}

/// One solve's scene, gathered once: the other robots and the shot's triangle.
struct Prepared<'s> {
    spar: &'s Spar<'s>,
    others: heapless::Vec<Other, MAX_OTHERS>,
    /// Their goal's middle, m.
    goal: Vec2,
    /// The triangle's far corners (their posts), m.
    posts: (Vec2, Vec2),
    /// Constraint (a)'s and (b)'s distances, m.
    keep_shot: f32,
    keep_pass: f32,
    /// The shot's triangle's bounding box widened by `keep_shot` and a millimetre, m.
    shot_box: (Vec2, Vec2),
}

impl<'s> Spar<'s> {
    fn prepare(&'s self) -> Prepared<'s> {
        let (c, s) = (self.config, self.scene);
        let ours = s.ours.iter().filter(|r| r.id != self.me).map(|r| (r.position, c.w_teammate));
        let placed = self.placed.iter().map(|p| (*p, c.w_teammate));
        let theirs = s.theirs.iter().map(|o| (*o, c.w_opponent));
        let others = ours
            .chain(placed)
            .chain(theirs)
            .map(|(at, weight)| Other { at, weight, from_ball: (at - s.ball).length() })
            .take(MAX_OTHERS)
            .collect();
        let (hx, hg) = (s.field.half_length(), s.field.half_goal());
        let keep_shot = s.robot.radius_m() + c.margin_m;
        let (l, r) = (Vec2::new(hx, hg), Vec2::new(hx, -hg));
        let widen = Vec2::splat(keep_shot + 1e-3);
        Prepared {
            spar: self,
            others,
            goal: Vec2::new(hx, 0.0),
            posts: (l, r),
            keep_shot,
            keep_pass: s.robot.radius_m() + s.ball_radius_m + c.margin_m,
            shot_box: (s.ball.min(l).min(r) - widen, s.ball.max(l).max(r) + widen),
        }
    }

    /// The weighted single objective at `p` (larger is better).
    pub fn objective(&self, p: Vec2) -> f32 {
        self.prepare().objective(p)
    }

    /// Constraint (a): `p` is clear of the active teammate's shot, the triangle ball → their posts.
    pub fn clear_of_shot(&self, p: Vec2) -> bool {
        self.prepare().clear_of_shot(p)
    }

    /// Constraint (b): from the ball, `p` is not behind any other robot: the pass line ball → p
    /// passes clear of every robot nearer the ball than p.
    pub fn open_to_pass(&self, p: Vec2) -> bool {
        self.prepare().open_to_pass(p)
    }

    /// Whether `p` meets both constraints and the region.
    pub fn feasible(&self, p: Vec2) -> bool {
        self.prepare().feasible(p)
    }

    /// SPAR's place for the robot: the best feasible point of the grid, refined; `previous` is
    /// kept while it is feasible and within the keep margin of the best. `None` when no point of
    /// the grid is feasible.
    pub fn solve(&self, previous: Option<Vec2>) -> Option<Vec2> {
        let at = self.prepare();
        let c = self.config;
        let f = self.scene.field;
        let (x0, x1) = (c.min_x * f.half_length(), f.half_length() - c.wall_gap_m);
        let hy = f.half_width() - c.wall_gap_m;
        let nx = ((x1 - x0) / c.grid_m).floor() as i32;
        let ny = ((2.0 * hy) / c.grid_m).floor() as i32;
        let mut best: Option<(Vec2, f32)> = None;
        for i in 0..=nx {
            for j in 0..=ny {
                let p = Vec2::new(x0 + i as f32 * c.grid_m, -hy + j as f32 * c.grid_m);
                if !at.feasible(p) {
                    continue;
                }
                let v = at.objective(p);
                if best.is_none_or(|(_, bv)| v > bv) {
                    best = Some((p, v));
                }
            }
        }
        let (mut p, mut v) = best?;
        let mut step = c.grid_m / 2.0;
        for _ in 0..c.refinements {
            for d in [Vec2::X, -Vec2::X, Vec2::Y, -Vec2::Y] {
                let q = p + d * step;
                if at.feasible(q) {
                    let w = at.objective(q);
                    if w > v {
                        (p, v) = (q, w);
                    }
                }
            }
            step /= 2.0;
        }
        match previous {
            Some(q) if at.feasible(q) && at.objective(q) + c.keep_margin >= v => Some(q),
            _ => Some(p),
        }
    }
}

impl Prepared<'_> {
    fn objective(&self, p: Vec2) -> f32 {
        let c = self.spar.config;
        let range = c.repulsion_range_m;
        let repulsion: f32 = self.others.iter().map(|o| o.weight * (p - o.at).length().min(range)).sum();
        repulsion - c.w_ball * (p - self.spar.scene.ball).length() - c.w_goal * (p - self.goal).length()
    }

    fn clear_of_shot(&self, p: Vec2) -> bool {
        let b = self.spar.scene.ball;
        let (l, r) = self.posts;
        let keep = self.keep_shot;
        // Far outside the triangle's box (by more than rounding could ever decide), clear.
        let (lo, hi) = self.shot_box;
        if p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y {
            return true;
        }
        let cross = |a: Vec2, c: Vec2, q: Vec2| (c - a).perp_dot(q - a);
        // Inside the triangle (same side of all three edges), or within `keep` of its two long
        // edges or of the line through its middle.
        let inside = {
            let (d1, d2, d3) = (cross(b, l, p), cross(l, r, p), cross(r, b, p));
            (d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0) || (d1 <= 0.0 && d2 <= 0.0 && d3 <= 0.0)
        };
        !(inside
            || distance_to_segment(p, b, l) < keep
            || distance_to_segment(p, b, r) < keep
            || distance_to_segment(p, b, self.goal) < keep)
    }

    fn open_to_pass(&self, p: Vec2) -> bool {
        let b = self.spar.scene.ball;
        let d = (p - b).length();
        self.others.iter().all(|o| o.from_ball >= d || distance_to_segment(o.at, b, p) >= self.keep_pass)
    }

    /// On the field, in the attackers' region, clear of the walls.
    fn in_region(&self, p: Vec2) -> bool {
        let (c, f) = (self.spar.config, self.spar.scene.field);
        let (hx, hy) = (f.half_length() - c.wall_gap_m, f.half_width() - c.wall_gap_m);
        p.x >= c.min_x * f.half_length() && p.x <= hx && p.y.abs() <= hy
    }

    fn feasible(&self, p: Vec2) -> bool {
        self.in_region(p) && self.clear_of_shot(p) && self.open_to_pass(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::tests::scene_full;

    #[test]
    fn constraint_a_never_in_the_active_teammates_shot() {
        let cfg = SparConfig { w_goal: 3.0, ..SparConfig::default() };
        // Attraction to their goal pulls into the shot's triangle; the constraint keeps it out.
        for ball in [Vec2::new(0.2, 0.0), Vec2::new(0.5, 0.4), Vec2::new(-0.1, -0.5)] {
            scene_full(ball, Vec2::ZERO, &[], |s| {
                let spar = Spar { config: &cfg, scene: s, me: 9, placed: &[] };
                let p = spar.solve(None).expect("a place");
                assert!(spar.clear_of_shot(p), "{ball}: {p}");
                // Without the constraint the attraction would have put it in there.
                let mid = (ball + Vec2::new(s.field.half_length(), 0.0)) / 2.0;
                assert!(!spar.clear_of_shot(mid));
            });
        }
    }

    #[test]
    fn constraint_b_never_behind_a_robot_as_the_passer_sees_it() {
        let cfg = SparConfig::default();
        let ball = Vec2::new(0.0, 0.0);
        // Opponents placed where SPAR would otherwise go.
        let theirs = [Vec2::new(0.5, 0.35), Vec2::new(0.5, -0.35), Vec2::new(0.8, 0.0)];
        scene_full(ball, Vec2::ZERO, &theirs, |s| {
            let spar = Spar { config: &cfg, scene: s, me: 9, placed: &[] };
            let p = spar.solve(None).expect("a place");
            assert!(spar.open_to_pass(p), "{p}");
            // A point right behind the first opponent is refused.
            let behind = theirs[0] * 1.5;
            assert!(!spar.open_to_pass(behind));
            assert!(spar.open_to_pass(theirs[0] * 0.5 + Vec2::new(0.0, -0.2)));
        });
    }

    #[test]
    fn the_objective_weighs_repulsion_and_attraction() {
        let cfg = SparConfig::default();
        scene_full(Vec2::new(0.0, 0.0), Vec2::ZERO, &[Vec2::new(0.6, 0.3)], |s| {
            let spar = Spar { config: &cfg, scene: s, me: 9, placed: &[] };
            // Nearer the goal is better, all else equal; right on an opponent is worse.
            assert!(spar.objective(Vec2::new(0.9, -0.4)) > spar.objective(Vec2::new(0.3, -0.4)));
            assert!(spar.objective(Vec2::new(0.6, 0.3)) < spar.objective(Vec2::new(0.6, -0.3)));
        });
    }
}
