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

/// The directions of the octagon's corners from its centre, counter-clockwise from +x (a
/// table: a sine and a cosine for every corner of every obstacle were a tenth of a plan's cost).
const CORNERS: [Vec2; SIDES] = {
    let d = core::f32::consts::FRAC_1_SQRT_2;
    [
        Vec2::new(1.0, 0.0),
        Vec2::new(d, d),
        Vec2::new(0.0, 1.0),
        Vec2::new(-d, d),
        Vec2::new(-1.0, 0.0),
        Vec2::new(-d, -d),
        Vec2::new(0.0, -1.0),
        Vec2::new(d, -d),
    ]
};

/// The most nodes: the two ends and each obstacle's octagon.
const MAX_NODES: usize = 2 + SIDES * MAX_OBSTACLES;

/// The result of [`plan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Way {
    /// Nothing in the way: straight to the target.
    Direct,
    /// The path's first corner: steer there first.
    Via {
        /// The corner, m.
        corner: Vec2,
    },
    /// No way found round the obstacles inside the bounds (through the octagons' corners).
    Unreachable,
}

/// Whether the segment `a`–`b` keeps out of `o`'s clearance. An end already inside it (a robot
/// inside a clearance, a target moved onto its edge) may leave or enter it, but the segment
/// never comes nearer its centre than that end is: nothing passes through a body.
fn keeps_out(a: Vec2, b: Vec2, o: &Obstacle) -> bool {
    let ab = b - a;
    let len2 = ab.length_squared();
    let (ca, cb) = (o.centre - a, o.centre - b);
    let (da, db) = (ca.length_squared(), cb.length_squared());
    let limit = (o.radius * o.radius).min(da).min(db) - 1e-6;
    // The squared distance from the centre to the segment, compared without a division: past
    // an end, the end's; along the segment, |ca|² − (ca·ab)² / |ab|².
    let along = ca.dot(ab);
    if along <= 0.0 {
        da >= limit
    } else if along >= len2 {
        db >= limit
    } else {
        da * len2 - along * along >= limit * len2
    }
}

/// Whether the segment `a`–`b` keeps out of every obstacle's clearance ([`keeps_out`]).
fn clear(a: Vec2, b: Vec2, obstacles: &[Obstacle]) -> bool {
    obstacles.iter().all(|o| keeps_out(a, b, o))
}

/// [`clear`], testing first the obstacles `owners` (indices into `obstacles`, or past its end for
/// none).
fn clear_owners_first(a: Vec2, b: Vec2, owners: [usize; 2], obstacles: &[Obstacle]) -> bool {
    owners.iter().filter_map(|&k| obstacles.get(k)).all(|o| keeps_out(a, b, o))
        && obstacles.iter().enumerate().all(|(k, o)| owners.contains(&k) || keeps_out(a, b, o))
}

/// A first corner nearer the robot than this is passed for the next one, m: a robot stopped
/// a few millimetres short of a corner (arrived, as a point without a heading) was planned back
/// to the same corner.
pub const CORNER_REACHED_M: f32 = 0.05;

/// The way from `from` to `to` past `obstacles` (at most [`MAX_OBSTACLES`]; the corners of any
/// more are left out, though they are still kept clear of), the robot's centre kept inside the
/// box `lo`..`hi` (the walls less the robot's reach), each corner `gap` (m) outside a
/// clearance (the ways between corners keep only the clearances).
pub fn plan(from: Vec2, to: Vec2, obstacles: &[Obstacle], lo: Vec2, hi: Vec2, gap: f32) -> Way {
    if clear(from, to, obstacles) {
        return Way::Direct;
    }
    let (nodes, owners) = corners(from, to, obstacles, lo, hi, gap);
    let Some(came) = search(&nodes, &owners, obstacles) else { return Way::Unreachable };
    // Back from the target to the node after the robot, and the one after that.
    let (mut k, mut after) = (1, 1);
    while came[k] != 0 {
        after = k;
        k = came[k];
    }
    let corner = if (nodes[k] - from).length() < CORNER_REACHED_M { nodes[after] } else { nodes[k] };
    Way::Via { corner }
}

/// The graph's nodes: the robot (0), the target (1), and the corners of the octagon round each
/// obstacle's clearance that lie inside the bounds and outside every clearance; and beside each
/// node the obstacle it is a corner of (`usize::MAX` for the ends).
fn corners(
    from: Vec2,
    to: Vec2,
    obstacles: &[Obstacle],
    lo: Vec2,
    hi: Vec2,
    gap: f32,
) -> (heapless::Vec<Vec2, MAX_NODES>, heapless::Vec<usize, MAX_NODES>) {
    // The octagon's corners at R / cos(π/8) keep its sides outside the circle of radius R.
    let stretch = 1.0 / (core::f32::consts::PI / SIDES as f32).cos();
    let mut nodes: heapless::Vec<Vec2, MAX_NODES> = heapless::Vec::new();
    let mut owners: heapless::Vec<usize, MAX_NODES> = heapless::Vec::new();
    let _ = nodes.push(from);
    let _ = nodes.push(to);
    let _ = owners.push(usize::MAX);
    let _ = owners.push(usize::MAX);
    for (k, o) in obstacles.iter().enumerate() {
        let r = (o.radius + gap) * stretch;
        for dir in CORNERS {
            let q = o.centre + dir * r;
            let inside_bounds = q.cmpge(lo).all() && q.cmple(hi).all();
            if inside_bounds
                && obstacles.iter().all(|p| (q - p.centre).length_squared() >= p.radius * p.radius)
            {
                let _ = nodes.push(q);
                let _ = owners.push(k);
            }
        }
    }
    (nodes, owners)
}

/// A* from the robot (node 0) to the target (node 1) through `nodes`, an edge wherever
/// [`clear`] says, the straight distance to the target its estimate and the edges tested as
/// nodes are settled: each node's predecessor on the shortest way, or `None` when there is none.
/// An edge is tested first against the obstacles its ends are corners of, which block most of
/// the edges that are blocked (the answer is the same in any order; it comes sooner).
fn search(nodes: &[Vec2], owners: &[usize], obstacles: &[Obstacle]) -> Option<[usize; MAX_NODES]> {
    let n = nodes.len();
    let to = nodes[1];
    let mut cost = [f32::INFINITY; MAX_NODES];
    let mut came = [usize::MAX; MAX_NODES];
    let mut done = [false; MAX_NODES];
    let mut estimate = [0.0f32; MAX_NODES];
    for (e, q) in estimate.iter_mut().zip(nodes) {
        *e = (*q - to).length();
    }
    cost[0] = 0.0;
    loop {
        let i = (0..n)
            .filter(|&i| !done[i] && cost[i].is_finite())
            .min_by(|&a, &b| (cost[a] + estimate[a]).total_cmp(&(cost[b] + estimate[b])))?;
        if i == 1 {
            return Some(came);
        }
        done[i] = true;
        for j in 0..n {
            let c = cost[i] + (nodes[j] - nodes[i]).length();
            if !done[j]
                && c < cost[j]
                && clear_owners_first(nodes[i], nodes[j], [owners[i], owners[j]], obstacles)
            {
                cost[j] = c;
                came[j] = i;
            }
        }
    }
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
        let Way::Via { corner } = plan(from, to, &[robot(Vec2::new(0.0, 0.05))], lo, hi, 0.03) else {
            panic!("a way round")
        };
        assert!(corner.y < 0.0, "{corner}");
        // The corner is on the octagon round the clearance, beside the robot, not far off.
        assert!(corner.x.abs() < 0.35 && corner.y > -0.45, "{corner}");
    }

    #[test]
    fn no_way_is_planned_through_the_gap_between_a_clearance_and_the_wall() {
        // A robot 0.35 m from the upper wall's bound: its clearance (0.312 m) leaves a gap the
        // avoidance's tangent leads into, but no robot's centre can pass there with the gap.
        let (lo, hi) = (-HALF + Vec2::splat(0.12), HALF - Vec2::splat(0.12));
        let o = robot(Vec2::new(0.0, hi.y - 0.33));
        let from = Vec2::new(-0.6, hi.y - 0.02);
        let to = Vec2::new(0.6, hi.y - 0.02);
        let Way::Via { corner } = plan(from, to, &[o], lo, hi, 0.03) else { panic!("a way round") };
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
    }

    #[test]
    fn a_robot_inside_a_clearance_leaves_it_but_never_through_the_body() {
        let (lo, hi) = (-HALF + Vec2::splat(0.12), HALF - Vec2::splat(0.12));
        let o = robot(Vec2::ZERO);
        // Leaving away from the obstacle: straight.
        assert_eq!(plan(Vec2::new(0.25, 0.0), Vec2::new(0.9, 0.1), &[o], lo, hi, 0.03), Way::Direct);
        // The target on the far side: round, on the side it starts (above the line), not
        // through the body.
        let Way::Via { corner } = plan(Vec2::new(-0.25, 0.02), Vec2::new(0.8, 0.0), &[o], lo, hi, 0.03)
        else {
            panic!("a way round")
        };
        assert!(corner.y > 0.2, "{corner}");
        // A target moved onto the clearance's edge, a hair inside, is entered from its side but
        // not reached through the body from the far side.
        let edge = Vec2::new(0.312 - 1e-6, 0.0);
        assert_eq!(plan(Vec2::new(0.8, 0.0), edge, &[o], lo, hi, 0.03), Way::Direct);
        assert!(matches!(plan(Vec2::new(-0.8, 0.0), edge, &[o], lo, hi, 0.03), Way::Via { .. }));
    }

    #[test]
    fn the_segment_test_agrees_with_the_distance_to_the_segment_in_any_order() {
        // A small xorshift: uniform numbers in [0, 1) without a dependency.
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let (mut blocked, mut free) = (0, 0);
        for trial in 0..20_000 {
            let mut at = || Vec2::new(2.0 * unit() - 1.0, 2.0 * unit() - 1.0);
            // Now and then a segment of no length.
            let (a, b) = if trial % 50 == 0 {
                let p = at();
                (p, p)
            } else {
                (at(), at())
            };
            let obstacles: Vec<Obstacle> = (0..1 + trial % 6).map(|_| robot(at())).collect();
            for o in &obstacles {
                // The squared distance from the centre to the segment, with a division.
                let ab = b - a;
                let len2 = ab.length_squared();
                let s = if len2 > 0.0 { ((o.centre - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let d2 = (a + ab * s - o.centre).length_squared();
                let limit = (o.radius * o.radius)
                    .min((a - o.centre).length_squared())
                    .min((b - o.centre).length_squared());
                if (d2 - limit).abs() > 1e-4 {
                    assert_eq!(keeps_out(a, b, o), d2 >= limit - 1e-6, "{a} {b} {o:?}");
                    if d2 >= limit { free += 1 } else { blocked += 1 }
                }
            }
            let owners = [trial % 7, (trial / 7) % 9];
            assert_eq!(clear_owners_first(a, b, owners, &obstacles), clear(a, b, &obstacles), "{owners:?}");
        }
        assert!(blocked > 5000 && free > 5000, "{blocked} blocked, {free} free");
    }
}
