//! Obstacle avoidance of section 2.2: a target direction that passes too close to an obstacle
//! is turned to run tangent to the obstacle's allowed clearance, on the side that turns it
//! least, a side where the clearance reaches past the walls' bounds costed as walled (no way
//! through there); the walls hold the direction along them. It is recomputed every tick, so paths are
//! replanned continuously.

use crate::geom::{Vec2, wrap};

/// Most obstacles one robot steers round: every other robot one frame can show, and the ball.
pub const MAX_OBSTACLES: usize = proto::msg::MAX_ROBOT_DETECTIONS + 1;

/// How far along a tangent the avoidance looks for a wall, m.
const WALL_LOOKAHEAD_M: f32 = 0.15;

/// Something to keep clear of: a disc, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Centre, m.
    pub centre: Vec2,
    /// Radius to keep the robot's centre out of (obstacle + robot + clearance), m.
    pub radius: f32,
    /// Whether the robot slows down near it (robots, which it must not touch; not the ball,
    /// which it only goes round).
    pub slow_near: bool,
    /// Whether the robot never drives into it: near touching, its speed towards it is capped
    /// (`MotionConfig::touch_guard_m`). Every robot kept off (not contested) by a robot on a
    /// task given to it; none for the strategy's robots (defending is done body to body); never
    /// the ball.
    pub untouchable: bool,
}

/// The box the robot's centre keeps inside, m: the walls less the robot's reach at its heading
/// and a gap, so that its body (a corner, turned diagonally) never presses into a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// The lower corner, m.
    pub lo: Vec2,
    /// The upper corner, m.
    pub hi: Vec2,
}

impl Bounds {
    /// Within `half ± margin`.
    pub fn inside(half: Vec2, margin: f32) -> Self {
        Self { lo: -half + Vec2::splat(margin), hi: half - Vec2::splat(margin) }
    }

    /// Widened to take in `p` (a target nearer the wall than the margin, but one a robot can
    /// stand on).
    pub fn including(self, p: Vec2) -> Self {
        Self { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    /// Which parts of direction `u` (x, y) would take a robot at `p` out of the bounds: it is
    /// at a bound and `u` points out through it.
    fn blocked(&self, p: Vec2, u: Vec2) -> (bool, bool) {
        (
            (p.x >= self.hi.x && u.x > 0.0) || (p.x <= self.lo.x && u.x < 0.0),
            (p.y >= self.hi.y && u.y > 0.0) || (p.y <= self.lo.y && u.y < 0.0),
        )
    }

    /// Whether a robot at `p` facing `heading` is at the bounds and faces out of them.
    pub fn faces_out(&self, p: Vec2, heading: f32) -> bool {
        let (x, y) = self.blocked(p, Vec2::new(heading.cos(), heading.sin()));
        x || y
    }
}

/// Turns direction `theta` (rad) from `p` so that the path up to `reach` (m) keeps out of
/// every obstacle, and keeps the robot's centre inside `bounds`. Of the two tangents it takes the one that turns least from `theta` and from
/// the robot's `heading` together, so that a robot already swinging one way keeps to that
/// side instead of dithering. A robot already inside an obstacle's radius heads out of it.
pub fn avoid(p: Vec2, heading: f32, theta: f32, reach: f32, obstacles: &[Obstacle], bounds: Bounds) -> f32 {
    let mut dir = theta;
    // A few rounds: a tangent round one obstacle may lead into another.
    for _ in 0..4 {
        let u = Vec2::new(dir.cos(), dir.sin());
        let mut worst: Option<(f32, &Obstacle)> = None;
        for o in obstacles {
            let to = o.centre - p;
            let dist = to.length();
            if dist <= o.radius {
                // Inside the clearance: leave it by the way that is nearest the wish (and not
                // into a wall).
                let out = (-to).y.atan2(-to.x);
                let d = wrap(theta - out);
                let leave = hold_off_walls(p, wrap(out + d.clamp(-1.2, 1.2)), theta, bounds);
                // Not by a way the walls turn back past the obstacle (out towards a wall is
                // along it, which ran a robot along the wall past the obstacle it was inside the
                // clearance of, and into its body): then straight out, less what runs into a
                // wall.
                let approaches = Vec2::new(leave.cos(), leave.sin()).dot(to) > 0.0;
                return if approaches { hold_off_walls(p, out, out, bounds) } else { leave };
            }
            let along = to.dot(u);
            if along <= 0.0 || along - o.radius > reach {
                continue;
            }
            let miss = (to - u * along).length();
            if miss < o.radius && worst.is_none_or(|(a, _)| along < a) {
                worst = Some((along, o));
            }
        }
        let Some((_, o)) = worst else { break };
        let to = o.centre - p;
        let base = to.y.atan2(to.x);
        let half = (o.radius / to.length()).clamp(-1.0, 1.0).asin();
        let (left, right) = (wrap(base + half), wrap(base - half));
        // A tangent that runs out of the bounds (into a wall) within a short way is the wrong
        // side to pass on: the walls would turn the robot back into the obstacle. So is a side
        // where the obstacle's clearance reaches past the bounds: there is no way through
        // between it and the wall (a robot squeezing through there turned on the spot, and its
        // corners met the obstacle). Judged at the point of the clearance straight across the
        // line to the obstacle on that side (judged by how far the whole circle reaches through
        // the wall that side faces, the trials settled less often on every seed set tried:
        // 2,840 → 2,811 of 3,000).
        let outside = |q: Vec2| {
            q.x > bounds.hi.x.max(p.x)
                || q.x < bounds.lo.x.min(p.x)
                || q.y > bounds.hi.y.max(p.y)
                || q.y < bounds.lo.y.min(p.y)
        };
        let side = (to / to.length()).perp();
        let walled = |t: f32, passing: Vec2| {
            outside(p + Vec2::new(t.cos(), t.sin()) * WALL_LOOKAHEAD_M) || outside(passing)
        };
        let cost = |t: f32, passing: Vec2| {
            wrap(t - theta).abs()
                + 0.3 * wrap(t - heading).abs()
                + if walled(t, passing) { 10.0 } else { 0.0 }
        };
        // The left tangent passes the obstacle on its side to the left of the line to it.
        let (by_left, by_right) = (o.centre + side * o.radius, o.centre - side * o.radius);
        dir = if cost(left, by_left) <= cost(right, by_right) { left } else { right };
    }
    hold_off_walls(p, dir, theta, bounds)
}

/// Whether driving straight on along `heading` would take the robot into an obstacle's
/// clearance within `lookahead` (m): then it must turn before it moves on.
pub fn heading_blocked(p: Vec2, heading: f32, lookahead: f32, obstacles: &[Obstacle]) -> bool {
    let u = Vec2::new(heading.cos(), heading.sin());
    obstacles.iter().any(|o| {
        let to = o.centre - p;
        let along = to.dot(u);
        let miss = (to - u * along).length();
        along > 0.0 && miss < o.radius && along - (o.radius * o.radius - miss * miss).sqrt() < lookahead
    })
}

/// Removes the part of the direction that runs out of `bounds` where the robot is at them.
/// Nothing left (heading straight at a wall, or into a corner): along the wall, the way nearer
/// the `wish`.
fn hold_off_walls(p: Vec2, dir: f32, wish: f32, bounds: Bounds) -> f32 {
    let mut u = Vec2::new(dir.cos(), dir.sin());
    let (out_x, out_y) = bounds.blocked(p, u);
    if out_x {
        u.x = 0.0;
    }
    if out_y {
        u.y = 0.0;
    }
    if u.length_squared() >= 1e-6 {
        return u.y.atan2(u.x);
    }
    let w = Vec2::new(wish.cos(), wish.sin());
    let along = [Vec2::X, -Vec2::X, Vec2::Y, -Vec2::Y]
        .into_iter()
        .filter(|&a| bounds.blocked(p, a) == (false, false))
        .max_by(|a, b| a.dot(w).total_cmp(&b.dot(w)));
    along.map_or(dir, |a| a.y.atan2(a.x))
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIELD: Vec2 = Vec2::new(1.37, 0.76);

    #[test]
    fn a_clear_path_is_left_alone() {
        let o = [Obstacle { centre: Vec2::new(0.5, 0.5), radius: 0.2, slow_near: true, untouchable: true }];
        assert_eq!(avoid(Vec2::ZERO, 0.0, 0.0, 1.0, &o, Bounds::inside(FIELD, 0.1)), 0.0);
    }

    #[test]
    fn a_blocked_path_turns_tangent_on_the_nearer_side() {
        let o = [Obstacle { centre: Vec2::new(0.5, 0.05), radius: 0.2, slow_near: true, untouchable: true }];
        let d = avoid(Vec2::ZERO, 0.0, 0.0, 1.0, &o, Bounds::inside(FIELD, 0.1));
        // The obstacle sits a little left of the line: pass it on the right.
        let expect = 0.05f32.atan2(0.5) - (0.2 / 0.5025f32).asin();
        assert!((d - expect).abs() < 1e-3, "{d} vs {expect}");
        // An obstacle beyond the target does not matter.
        assert_eq!(avoid(Vec2::ZERO, 0.0, 0.0, 0.2, &o, Bounds::inside(FIELD, 0.1)), 0.0);
    }

    #[test]
    fn no_way_is_taken_between_an_obstacle_and_a_wall_its_clearance_reaches() {
        // The obstacle sits a little below the line, so the nearer tangent passes above it; but
        // its clearance reaches past the bounds there (0.43 + 0.31 > 0.623): the way is below.
        let bounds = Bounds::inside(FIELD, 0.137);
        let o = [Obstacle { centre: Vec2::new(0.5, 0.43), radius: 0.31, slow_near: true, untouchable: true }];
        let d = avoid(Vec2::new(0.0, 0.45), 0.0, 0.0, 1.0, &o, bounds);
        assert!(d < -0.3, "{d}");
    }

    #[test]
    fn inside_a_clearance_by_a_wall_the_robot_does_not_leave_along_the_wall_past_the_obstacle() {
        // At the upper bound, inside the clearance of an obstacle below and behind it, wishing
        // to go on past it: out towards the wall is along it, back past the obstacle. It goes
        // straight out instead, less the part into the wall.
        let bounds = Bounds::inside(FIELD, 0.137);
        let (p, centre) = (Vec2::new(0.0, 0.623), Vec2::new(-0.1, 0.45));
        let o = [Obstacle { centre, radius: 0.31, slow_near: true, untouchable: true }];
        let d = avoid(p, core::f32::consts::PI, core::f32::consts::PI, 1.0, &o, bounds);
        assert!(Vec2::new(d.cos(), d.sin()).dot(centre - p) <= 1e-6, "{d}");
        assert!(d.abs() < 1e-4, "{d}");
    }

    #[test]
    fn walls_hold_the_direction_along_them() {
        let d = avoid(Vec2::new(1.3, 0.0), 0.5, 0.5, 1.0, &[], Bounds::inside(FIELD, 0.1));
        assert!((d - core::f32::consts::FRAC_PI_2).abs() < 1e-5, "{d}");
    }
}
