//! A way round the obstacles for a goto. Section 2.2's avoidance turns the direction to the
//! target tangent to the nearest obstacle in the way, one obstacle and one tick at a time: it
//! can lead a robot into the gap between a wall and an obstacle's clearance, or between two
//! clearances, where no tangent leads out. Here the way is planned whole: the shortest path
//! from the robot to the target through a visibility graph whose nodes are the corners of an
//! octagon round each obstacle's clearance (its sides outside the clearance) inside the walls'
//! bounds; the robot is steered to the path's first corner, and the avoidance still acts on the
//! way there. Planned afresh every tick, like the avoidance.

use super::avoidance::{MAX_OBSTACLES, Obstacle};
use crate::geom::Vec2;

/// Corners of the octagon round each obstacle.
const SIDES: usize = 8;

/// The most nodes: the two ends and each obstacle's octagon.
const MAX_NODES: usize = 2 + SIDES * MAX_OBSTACLES;

/// The result of [`plan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Way {
    /// Nothing in the way: straight to the target.
    Direct,
    /// The path's first corner, and its length from the robot to the target, m.
    Via {
        /// The corner, m.
        corner: Vec2,
        /// The whole path's length, m.
        length_m: f32,
    },
    /// No way round inside the bounds: the target cannot be reached past these obstacles.
    Unreachable,
}

/// Squared distance from `c` to the segment `a`–`b`, m².
fn segment_distance_squared(c: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let s = if len2 > 0.0 { ((c - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * s - c).length_squared()
}

/// Whether the segment `a`–`b` keeps out of every obstacle's clearance, not counting the ones
/// an end is already inside (a robot inside a clearance may leave it; a target moved onto one's
/// edge may be reached).
fn clear(a: Vec2, b: Vec2, obstacles: &[Obstacle]) -> bool {
    obstacles.iter().all(|o| {
        let r2 = o.radius * o.radius;
        (a - o.centre).length_squared() < r2
            || (b - o.centre).length_squared() < r2
            || segment_distance_squared(o.centre, a, b) >= r2
    })
}

/// The way from `from` to `to` past `obstacles`, the robot's centre kept inside the box
/// `lo`..`hi` (the walls less the robot's reach), each corner `gap` (m) outside a clearance.
pub fn plan(from: Vec2, to: Vec2, obstacles: &[Obstacle], lo: Vec2, hi: Vec2, gap: f32) -> Way {
    if clear(from, to, obstacles) {
        return Way::Direct;
    }
    // The octagon's corners at R / cos(π/8) keep its sides outside the circle of radius R.
    let stretch = 1.0 / (core::f32::consts::PI / SIDES as f32).cos();
    let mut nodes: heapless::Vec<Vec2, MAX_NODES> = heapless::Vec::new();
    let _ = nodes.push(from);
    let _ = nodes.push(to);
    for o in obstacles {
        let r = (o.radius + gap) * stretch;
        for k in 0..SIDES {
            let q = o.centre + Vec2::from_angle(k as f32 * core::f32::consts::TAU / SIDES as f32) * r;
            let inside_bounds = q.cmpge(lo).all() && q.cmple(hi).all();
            if inside_bounds && obstacles.iter().all(|p| (q - p.centre).length() >= p.radius) {
                let _ = nodes.push(q);
            }
        }
    }
    // Dijkstra from the robot (node 0) to the target (node 1), the edges tested as nodes are
    // settled (A* with the straight distance to the target as its estimate).
    let n = nodes.len();
    let mut cost = [f32::INFINITY; MAX_NODES];
    let mut came = [usize::MAX; MAX_NODES];
    let mut done = [false; MAX_NODES];
    let mut estimate = [0.0f32; MAX_NODES];
    for (e, q) in estimate.iter_mut().zip(&nodes) {
        *e = (*q - to).length();
    }
    cost[0] = 0.0;
    loop {
        let next = (0..n)
            .filter(|&i| !done[i] && cost[i].is_finite())
            .min_by(|&a, &b| (cost[a] + estimate[a]).total_cmp(&(cost[b] + estimate[b])));
        let Some(i) = next else { return Way::Unreachable };
        if i == 1 {
            break;
        }
        done[i] = true;
        for j in 0..n {
            if done[j] {
                continue;
            }
            let c = cost[i] + (nodes[j] - nodes[i]).length();
            if c < cost[j] && clear(nodes[i], nodes[j], obstacles) {
                cost[j] = c;
                came[j] = i;
            }
        }
    }
    // Back from the target to the node after the robot.
    let mut k = 1;
    while came[k] != 0 {
        k = came[k];
    }
    Way::Via { corner: nodes[k], length_m: cost[1] }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HALF: Vec2 = Vec2::new(1.37, 0.76);

    fn robot(centre: Vec2) -> Obstacle {
        Obstacle { centre, radius: 0.312, slow_near: true, untouchable: true }
    }

    #[test]
    fn a_clear_way_is_direct_and_a_blocked_one_goes_round_the_nearer_side() {
        let (lo, hi) = (-HALF + Vec2::splat(0.12), HALF - Vec2::splat(0.12));
        let from = Vec2::new(-0.8, 0.0);
        let to = Vec2::new(0.8, 0.0);
        assert_eq!(plan(from, to, &[robot(Vec2::new(0.0, 0.5))], lo, hi, 0.03), Way::Direct);
        // A robot a little above the straight way: round it below.
        let Way::Via { corner, length_m } = plan(from, to, &[robot(Vec2::new(0.0, 0.05))], lo, hi, 0.03)
        else {
            panic!("a way round")
        };
        assert!(corner.y < 0.0, "{corner}");
        assert!(length_m > 1.6 && length_m < 2.0, "{length_m}");
    }

    #[test]
    fn no_way_is_planned_through_the_gap_between_a_clearance_and_the_wall() {
        // A robot 0.35 m from the upper wall's bound: its clearance (0.312 m) leaves a gap the
        // avoidance's tangent leads into, but no robot's centre can pass there with the gap.
        let (lo, hi) = (-HALF + Vec2::splat(0.12), HALF - Vec2::splat(0.12));
        let o = robot(Vec2::new(0.0, hi.y - 0.33));
        let from = Vec2::new(-0.6, hi.y - 0.02);
        let to = Vec2::new(0.6, hi.y - 0.02);
        let Way::Via { corner, .. } = plan(from, to, &[o], lo, hi, 0.03) else { panic!("a way round") };
        assert!(corner.y < o.centre.y, "round below: {corner}");
    }

    #[test]
    fn a_target_walled_in_by_clearances_is_unreachable() {
        let (lo, hi) = (-HALF + Vec2::splat(0.12), HALF - Vec2::splat(0.12));
        // The target in the corner of the bounds, robots across the corner's way out.
        let to = Vec2::new(hi.x, hi.y);
        let wall = [
            robot(Vec2::new(hi.x - 0.45, hi.y)),
            robot(Vec2::new(hi.x, hi.y - 0.45)),
            robot(Vec2::new(hi.x - 0.3, hi.y - 0.3)),
        ];
        assert_eq!(plan(Vec2::ZERO, to, &wall, lo, hi, 0.03), Way::Unreachable);
        // A robot starting inside a clearance may leave it.
        let from = Vec2::new(0.1, 0.0);
        assert!(matches!(
            plan(from, Vec2::new(-0.8, 0.3), &[robot(Vec2::ZERO)], lo, hi, 0.03),
            Way::Direct | Way::Via { .. }
        ));
    }
}
