//! The goalkeeper (section 3.1). When the ball's estimated speed towards our goal is above a
//! threshold, the goalie goes straight to the ball's predicted entry point on its line (from the
//! ball filter's trajectory, walls included) to be there before the ball. Otherwise it stands
//! where the bisector of the angle the ball sees between the goal posts meets its arc, which
//! leaves the least of the goal open; teammates between the ball and the goal (the defenders)
//! shadow part of it, and the goalie bisects the widest part they leave open (section 4: the
//! goalkeeper and the defenders cover different angles). A slow ball in our box it clears, away
//! from our goal, when it gets to it first (the strategy's `goalie_first`: T̂ to kick it
//! against the opponents' reach time; an opponent there first shot past a goalie gone round
//! the ball, off its line, and the goalie keeps its place instead); a ball already behind its
//! line it blocks on the line at the ball, or at the post for one beside the goal on its way in
//! along the end wall (it cannot get behind it, and keeping off it would leave its way in
//! open), and from in front of it, off it, when the goalie comes from upfield (the line's
//! point beside the ball overlaps it). It holds still, as a wall, by a ball pinned between it
//! and an opponent (pressing it back, straight along its own axis, when the ball is in front of
//! one of its faces and that does not drive it towards our goal line: braked, it was pushed
//! along its line with the ball), and by a ball behind its line within its corners' reach when
//! it is not heading along the line: turning there sweeps the ball in, or lets it squeeze past
//! (the scrums at our goal line).

use super::{Scene, angles};
use crate::{
    control::motion::Pose,
    geom::Vec2,
    skills::{Task, press},
};

/// Configuration of [`keep`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GoalkeeperConfig {
    /// Above this speed towards our goal line, on a path into the goal, the ball counts as a
    /// shot and the goalie goes to its entry point, m/s.
    pub shot_speed_m_s: f32,
    /// The arc the goalie stands on when there is no shot: its radius about the goal's centre,
    /// m.
    pub arc_radius_m: f32,
    /// The goalie's centre stays at least its half size and this far in front of the goal line,
    /// m.
    pub line_gap_m: f32,
    /// An entry point this far outside a post still counts as one (the ball is big), m.
    pub post_margin_m: f32,
    /// Our box, where the goalie clears a slow ball: its depth from the goal line, m …
    pub box_depth_m: f32,
    /// … and half its width, m.
    pub box_half_width_m: f32,
    /// A ball slower than this in our box is cleared, m/s.
    pub clear_speed_m_s: f32,
    /// A ball this near the goalie, with the goalie between it and the goal, is cleared at any
    /// speed (met facing it, not side on), m.
    pub engage_m: f32,
    /// A ball is cleared only when at least this far in front of the goalie's line, m.
    pub clear_depth_m: f32,
    /// A ball pinned between the goalie and an opponent (each within this gap of touching it)
    /// is held: the goalie stands still as a wall, for turning or driving off would let it
    /// squeeze past into our goal; 0 turns the rule off, m.
    pub pinned_gap_m: f32,
    /// The goalie counts as heading along its line within this angle of it, degrees: only then
    /// can it drive along the line next to a ball behind it; otherwise it holds still while the
    /// ball is within its corners' reach (turning would sweep the ball in). 90 turns the hold
    /// off.
    pub along_line_deg: f32,
    /// The goalie steers round other robots as a robot going for the ball does: opponents, and
    /// teammates near the ball, kept off only as far as bodies touching and not slowed near,
    /// not by a robot's clearance (opponents crowd our goal mouth).
    pub contests_opponents: bool,
    /// The goalie clears only a ball it can kick at the clear (T̂) before any opponent reaches
    /// it (at the action selection's opponent speed), within the margin below; otherwise it
    /// keeps its place on the bisector: going round the ball to clear it took it off its line,
    /// and the opponent there first shot past it.
    pub clear_first: bool,
    /// … or at most this much after them, s. T̂ prices the goalie's way round the ball, the
    /// opponents' time is only their distance at a speed. 0: at 0.6 s the goalie went into
    /// scrums to clear and turned the ball in (tuning seeds against `chaser`, 600 matches, with
    /// the stand-off of `front_gap_m`: 12 own goals at 0.6 s, 5 at 0; against `cmu97`, four
    /// tuning sets, +0.46 in the mean at 0, +0.52 at 0.6 s before the stand-off).
    pub clear_first_margin_s: f32,
    /// A goalie holding a pinned ball that sits in front of one of its faces presses it back
    /// (the skill `press`: straight into it, no turn) instead of only braking: braked, it was
    /// pushed along the goal line with the ball and the ball went in. Only where that drives no
    /// more than this far towards our goal line from along it, degrees; below 0 turns it off.
    pub brace_towards_line_deg: f32,
    /// A goalie upfield of a ball behind its line (its centre further from the ball than its
    /// half size and the ball's radius) blocks it from in front, its face this far off the
    /// ball, instead of going to its line at the ball: that point overlaps the ball, and a
    /// goalie coming from upfield pushed it in. Arrived, it is still upfield by this gap, which
    /// keeps it there; below 0 turns it off, m.
    pub front_gap_m: f32,
}

impl Default for GoalkeeperConfig {
    fn default() -> Self {
        Self {
            shot_speed_m_s: 0.3,
            arc_radius_m: 0.12,
            line_gap_m: 0.01,
            post_margin_m: 0.03,
            box_depth_m: 0.25,
            box_half_width_m: 0.40,
            clear_speed_m_s: 0.3,
            engage_m: 0.3,
            clear_depth_m: 0.05,
            pinned_gap_m: 0.05,
            along_line_deg: 20.0,
            contests_opponents: true,
            clear_first: true,
            clear_first_margin_s: 0.0,
            brace_towards_line_deg: 30.0,
            front_gap_m: 0.03,
        }
    }
}

/// What the goalie does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keeping {
    /// A shot is coming: to its entry point on the goalie's line.
    Save {
        /// Where, m (brain frame).
        entry: Vec2,
    },
    /// No shot: on the bisector of the open goal, on the arc.
    Position {
        /// Where, m.
        at: Vec2,
    },
    /// A slow ball in our box: kicked away from our goal.
    Clear {
        /// Where the kick aims, m.
        target: Vec2,
    },
    /// Standing still as a wall: the ball pinned between the goalie and an opponent, or behind
    /// its line within reach of its corners while it is not heading along the line.
    Hold,
    /// The pinned ball in front of a face, pressed back: driving straight into it.
    Brace {
        /// The ball, m.
        ball: Vec2,
    },
}

impl Keeping {
    /// The task that carries it out for a goalie facing `heading` (rad): it faces along its
    /// line, so that it moves across the goal driving straight, whichever way along it is
    /// nearer (it drives either face first: a goalie facing down the line turned half round
    /// to face up it, and let a shot in meanwhile).
    pub fn task(&self, heading: f32) -> Task {
        let across = core::f32::consts::FRAC_PI_2.copysign(heading.sin());
        match *self {
            Self::Save { entry } => Task::Goto { target: entry, heading: across },
            Self::Position { at } => Task::Cover { target: at, heading: across },
            Self::Clear { target } => Task::Shoot { target },
            Self::Hold => Task::Stop,
            Self::Brace { ball } => Task::Press { toward: ball },
        }
    }
}

/// The x of the goalie's line (its centre on it blocks the goal mouth), brain frame, m.
pub fn line_x(cfg: &GoalkeeperConfig, scene: &Scene) -> f32 {
    -scene.field.half_length() + scene.robot.half_size_m + cfg.line_gap_m
}

/// Whether the ball at `p` is in our box.
pub fn in_box(cfg: &GoalkeeperConfig, scene: &Scene, p: Vec2) -> bool {
    p.x < -scene.field.half_length() + cfg.box_depth_m && p.y.abs() < cfg.box_half_width_m
}

/// Where the goalie stands on its line for a ball whose predicted path crosses the line inside
/// the goal mouth (widened by the post margin), m; `None` when it does not within the
/// prediction. That is where the path meets the goalie's front face, standing on the line, not
/// where it crosses the line: a ball coming in steeply meets the face first, beside that (a
/// goalie centred on the line's crossing met such a ball with a corner and turned it in).
pub fn entry_point(cfg: &GoalkeeperConfig, scene: &Scene) -> Option<Vec2> {
    let x = line_x(cfg, scene);
    let face = x + scene.robot.half_size_m + scene.ball_radius_m;
    let mouth = scene.field.half_goal() + cfg.post_margin_m;
    let crossing = |a: Vec2, b: Vec2, at: f32| {
        (a.x > at && b.x <= at).then(|| {
            let s = (a.x - at) / (a.x - b.x);
            Vec2::new(at, a.y + s * (b.y - a.y))
        })
    };
    let first = |at: f32| match scene.trajectory {
        Some(traj) => traj.samples().windows(2).find_map(|w| crossing(w[0].position, w[1].position, at)),
        None if scene.ball_velocity.x < 0.0 => {
            let t = (at - scene.ball.x) / scene.ball_velocity.x;
            (t >= 0.0).then(|| scene.ball + scene.ball_velocity * t)
        }
        None => None,
    };
    let hit = first(x)?;
    if hit.y.abs() > mouth {
        return None;
    }
    let y = if scene.ball.x > face { first(face).map_or(hit.y, |f| f.y) } else { hit.y };
    Some(Vec2::new(x, y.clamp(-scene.field.half_goal(), scene.field.half_goal())))
}

/// The point on the goalie's arc on the bisector of the widest part of our goal the ball sees
/// unshadowed by `blockers` (teammates in front of the goal), m.
pub fn bisector_point(cfg: &GoalkeeperConfig, scene: &Scene, blockers: &[Vec2]) -> Vec2 {
    let hx = scene.field.half_length();
    let centre = Vec2::new(-hx, 0.0);
    let b = scene.ball;
    let floor = line_x(cfg, scene);
    let clamp =
        |p: Vec2| Vec2::new(p.x.max(floor), p.y.clamp(-scene.field.half_goal(), scene.field.half_goal()));
    if b.x <= floor {
        // A ball level with the goalie's line or behind it: stand beside it on the line (for
        // one beside the goal, at its post).
        return clamp(Vec2::new(floor, b.y));
    }
    let hg = scene.field.half_goal();
    let (view, range) = angles::mouth(b, Vec2::new(-hx, -hg), Vec2::new(-hx, hg));
    let radius = scene.robot.half_size_m + scene.ball_radius_m;
    let shadows = angles::shadows(&view, blockers.iter().copied(), radius, (b - centre).length());
    let open = angles::free(range, &shadows).0.unwrap_or(range);
    let u = view.direction(open.middle());
    // The first crossing of the ray b + t·u with the circle |p − centre| = R.
    let r = cfg.arc_radius_m;
    let m = b - centre;
    let (bq, cq) = (m.dot(u), m.length_squared() - r * r);
    let disc = bq * bq - cq;
    let at = if cq <= 0.0 {
        // The ball is inside the arc: stand between it and the goal's centre.
        centre + m.normalize_or(Vec2::X) * r.min(m.length())
    } else if disc >= 0.0 {
        b + u * (-bq - disc.sqrt())
    } else {
        // The bisector passes wide of the arc (the open part is at a post): the point of the
        // bisector nearest the goal's centre.
        b + u * (-bq).max(0.0)
    };
    if at.x < floor && u.x < -1e-3 {
        // The arc dips behind the goalie's line towards the posts: from a sharp angle the
        // goalie stands where the bisector meets its line (moved straight out to the line, the
        // arc's point left the near post open to a ball pushed along the goal line).
        return clamp(b + u * ((floor - b.x) / u.x));
    }
    clamp(at)
}

/// What the goalie at `me` does this tick.
pub fn keep(cfg: &GoalkeeperConfig, scene: &Scene, me: Vec2, heading: f32, blockers: &[Vec2]) -> Keeping {
    let side = if scene.ball.y >= 0.0 { 1.0 } else { -1.0 };
    let clear = Keeping::Clear { target: Vec2::new(0.0, side * scene.field.half_width()) };
    let x = line_x(cfg, scene);
    // A ball on the goalie's line or behind it cannot be got behind: it is blocked, not cleared
    // (turning round next to it would sweep it in with a corner).
    let clearable = in_box(cfg, scene, scene.ball) && scene.ball.x > x + cfg.clear_depth_m;
    let touching = |p: Vec2| {
        (p - scene.ball).length() < scene.robot.half_size_m + scene.ball_radius_m + cfg.pinned_gap_m
    };
    if cfg.pinned_gap_m > 0.0 && touching(me) && scene.theirs.iter().any(|&o| touching(o)) {
        let pose = Pose { position: me, heading, reversing: false };
        let towards_line = -press::direction(pose, scene.ball).x;
        if cfg.brace_towards_line_deg >= 0.0
            && press::on_a_face(scene.robot.half_size_m, pose, scene.ball)
            && towards_line <= cfg.brace_towards_line_deg.to_radians().sin()
        {
            return Keeping::Brace { ball: scene.ball };
        }
        return Keeping::Hold;
    }
    // A shot first: the speed towards our goal line (a ball rolling in along the line near a
    // post is one, whatever its angle to the goal's centre), on a path into the mouth.
    if -scene.ball_velocity.x > cfg.shot_speed_m_s
        && let Some(entry) = entry_point(cfg, scene)
    {
        return Keeping::Save { entry };
    }
    // A ball behind the goalie's line: blocked on the line where it is, or at the post for one
    // beside the goal on its way in along the end wall (as a cover the goalie would keep a
    // corner's reach off it, swerve round it upfield, and turn a corner into its way in). Not a
    // ball in front of the line, however near: a goalie coming from upfield would drive
    // through it to the line.
    if scene.ball.x < x {
        // Within its corners' reach and not heading along the line, the goalie cannot drive
        // along it without turning, and a turn sweeps the ball in: it holds still.
        let reach = scene.robot.radius_m() + scene.ball_radius_m + cfg.pinned_gap_m;
        if (scene.ball - me).length() < reach && heading.sin().abs() < cfg.along_line_deg.to_radians().cos() {
            return Keeping::Hold;
        }
        let hg = scene.field.half_goal();
        let y = scene.ball.y.clamp(-hg, hg);
        let face = scene.robot.half_size_m + scene.ball_radius_m;
        if cfg.front_gap_m >= 0.0 && me.x - scene.ball.x > face {
            return Keeping::Save { entry: Vec2::new(scene.ball.x + face + cfg.front_gap_m, y) };
        }
        return Keeping::Save { entry: Vec2::new(x, y) };
    }
    if clearable && (scene.ball - me).length() < cfg.engage_m && me.x < scene.ball.x {
        return clear;
    }
    if clearable && scene.ball_velocity.length() < cfg.clear_speed_m_s {
        // Out to the side of the ball, upfield: never across the front of our goal.
        return clear;
    }
    Keeping::Position { at: bisector_point(cfg, scene, blockers) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::tests::scene_with;

    /// Heading along the goal line.
    const ALONG: f32 = core::f32::consts::FRAC_PI_2;

    /// The goalie's line on the RoboCup-99 field with our robot, m.
    fn line_x_default(cfg: &GoalkeeperConfig) -> f32 {
        -crate::geom::FieldGeometry::ROBOCUP99.half_length()
            + crate::geom::RobotModel::CMUNITED99.half_size_m
            + cfg.line_gap_m
    }

    #[test]
    fn with_no_shot_the_goalie_bisects_the_goal_on_its_arc() {
        let cfg = GoalkeeperConfig::default();
        scene_with(Vec2::new(0.0, 0.0), Vec2::ZERO, |s| {
            // Ball straight in front: the goalie on the axis, on its arc.
            let p = bisector_point(&cfg, s, &[]);
            assert!(p.y.abs() < 1e-4, "{p}");
            assert!((p.x - (-s.field.half_length() + cfg.arc_radius_m)).abs() < 1e-3, "{p}");
        });
        scene_with(Vec2::new(-0.6, 0.5), Vec2::ZERO, |s| {
            // Ball up and to the left: the goalie moves that way, and the two posts make equal
            // angles with the line ball → goalie.
            let p = bisector_point(&cfg, s, &[]);
            assert!(p.y > 0.02, "{p}");
            let hx = s.field.half_length();
            let to = |q: Vec2| (q - s.ball).normalize();
            let g = to(p);
            let (a, b) = (to(Vec2::new(-hx, 0.25)).angle_to(g), g.angle_to(to(Vec2::new(-hx, -0.25))));
            assert!((a - b).abs() < 0.02, "{a} {b}");
        });
    }

    #[test]
    fn from_a_sharp_angle_the_goalie_leaves_no_gap_at_the_near_post() {
        let cfg = GoalkeeperConfig::default();
        let hg = crate::geom::FieldGeometry::ROBOCUP99.half_goal();
        let half = crate::geom::RobotModel::CMUNITED99.half_size_m;
        // Balls by the end wall beside our goal (a chaser pushes them along it into the mouth),
        // either side: between the goalie and the near post there is no room for the ball (the
        // arc's point moved out to the line left 5 cm there, and balls went in through it).
        for (x, y) in [(-1.25, -0.35), (-1.2, 0.4), (-1.3, -0.3), (-1.33, 0.5)] {
            scene_with(Vec2::new(x, y), Vec2::ZERO, |s| {
                let p = bisector_point(&cfg, s, &[]);
                let gap = hg - (p.y.abs() + half);
                assert!(p.y * y > 0.0 && gap < 2.0 * s.ball_radius_m, "ball ({x}, {y}): {p}, gap {gap}");
                assert!((p.x - line_x_default(&cfg)).abs() < 1e-4, "on its line: {p}");
            });
        }
    }

    #[test]
    fn a_defender_in_front_moves_the_goalie_to_the_open_side() {
        let cfg = GoalkeeperConfig::default();
        scene_with(Vec2::new(0.0, 0.0), Vec2::ZERO, |s| {
            // A defender shadowing the upper half of the goal: the goalie covers the lower.
            let defender = Vec2::new(-0.9, 0.07);
            let p = bisector_point(&cfg, s, &[defender]);
            assert!(p.y < -0.03, "{p}");
        });
    }

    #[test]
    fn a_shot_sends_the_goalie_to_its_entry_point() {
        let cfg = GoalkeeperConfig::default();
        // From (0, 0.3) at 2 m/s towards (-hx, -0.1).
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        let from = Vec2::new(0.0, 0.3);
        let v = (Vec2::new(-hx, -0.1) - from).normalize() * 2.0;
        scene_with(from, v, |s| match keep(&cfg, s, Vec2::new(-1.3, 0.0), ALONG, &[]) {
            Keeping::Save { entry } => {
                assert!((entry.x - line_x(&cfg, s)).abs() < 1e-5, "{entry}");
                assert!(entry.y < 0.0 && entry.y > -0.12, "{entry}");
            }
            k => panic!("{k:?}"),
        });
        // A ball near a post rolling in along the line, slow towards the goal's centre but not
        // towards the line, is one.
        scene_with(Vec2::new(-hx + 0.12, -0.2), Vec2::new(-0.5, -0.1), |s| {
            match keep(&cfg, s, Vec2::new(-1.3, 0.0), ALONG, &[]) {
                Keeping::Save { entry } => assert!(entry.y < -0.15, "{entry}"),
                k => panic!("{k:?}"),
            }
        });
        // The same ball going wide of the goal is no shot.
        let wide = (Vec2::new(-hx, -0.6) - from).normalize() * 2.0;
        scene_with(from, wide, |s| {
            assert!(matches!(keep(&cfg, s, Vec2::new(-1.3, 0.0), ALONG, &[]), Keeping::Position { .. }))
        });
    }

    #[test]
    fn a_steep_shot_is_met_where_it_reaches_the_goalies_face() {
        // From near the side wall, steeply at the goal's far half: the ball meets the face of
        // a goalie standing on its line 9.6 cm before the line itself, 10 cm or more across;
        // centred on the line's crossing, the goalie met it with a corner.
        let cfg = GoalkeeperConfig::default();
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        let from = Vec2::new(-0.9, 0.6);
        let v = (Vec2::new(-hx, -0.12) - from).normalize() * 1.5;
        scene_with(from, v, |s| {
            let x = line_x(&cfg, s);
            let at = |px: f32| from.y + v.y * (px - from.x) / v.x;
            let face = x + s.robot.half_size_m + s.ball_radius_m;
            assert!(at(face) - at(x) > 0.1, "steep: {} vs {}", at(face), at(x));
            match keep(&cfg, s, Vec2::new(x, 0.0), ALONG, &[]) {
                Keeping::Save { entry } => {
                    assert!((entry.x - x).abs() < 1e-5, "on the line: {entry}");
                    assert!(
                        (entry.y - at(face)).abs() < 1e-3,
                        "at the face's crossing {}: {entry}",
                        at(face)
                    );
                }
                k => panic!("{k:?}"),
            }
        });
    }

    #[test]
    fn a_ball_behind_the_goalies_line_is_blocked_on_the_line() {
        let cfg = GoalkeeperConfig::default();
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        // In the mouth, and beside it on its way in along the end wall: blocked at the post,
        // not covered (a cover keeps off the ball from upfield, and the goalie swerving round
        // it turned a corner into its way).
        let beside = [(0.35, Vec2::ZERO), (-0.45, Vec2::new(0.0, 0.8))];
        for (y, v) in
            [(-0.2f32, Vec2::ZERO), (0.1, Vec2::new(-0.2, 0.1)), (0.27, Vec2::ZERO)].into_iter().chain(beside)
        {
            scene_with(Vec2::new(-hx + 0.03, y), v, |s| {
                match keep(&cfg, s, Vec2::new(-1.28, 0.0), ALONG, &[]) {
                    Keeping::Save { entry } => {
                        assert!((entry.x - line_x(&cfg, s)).abs() < 1e-5, "{entry}");
                        let hg = s.field.half_goal();
                        assert!((entry.y - y.clamp(-hg, hg)).abs() < 1e-5, "{entry}");
                    }
                    k => panic!("ball at y {y}: {k:?}"),
                }
            });
        }
        // A ball in front of the line, however near, is not: the goalie would drive through it.
        let near = line_x_default(&cfg) + 0.5 * cfg.clear_depth_m;
        scene_with(Vec2::new(near, 0.1), Vec2::ZERO, |s| {
            assert!(s.ball.x > line_x(&cfg, s), "in front of the line");
            assert!(!matches!(keep(&cfg, s, Vec2::new(-1.0, 0.05), ALONG, &[]), Keeping::Save { .. }))
        });
    }

    #[test]
    fn a_goalie_from_upfield_blocks_a_ball_behind_its_line_from_in_front() {
        let cfg = GoalkeeperConfig::default();
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        // The ball at rest 5 cm in front of the goal line, the goalie coming back from upfield
        // (seed 5047 against chaser: it drove to its line through the ball and pushed it in).
        scene_with(Vec2::new(-hx + 0.05, 0.02), Vec2::ZERO, |s| {
            let face = s.robot.half_size_m + s.ball_radius_m;
            for me in [Vec2::new(-1.10, -0.06), Vec2::new(-0.6, 0.3), Vec2::new(-1.15, 0.02)] {
                match keep(&cfg, s, me, ALONG, &[]) {
                    Keeping::Save { entry } => {
                        // Standing there its face is off the ball (its line's point overlaps it).
                        assert!(entry.x - s.ball.x > face, "from {me}: {entry}");
                        assert!((entry.y - s.ball.y).abs() < 1e-5, "in front of the ball: {entry}");
                        // Arrived there, it keeps the place.
                        assert_eq!(keep(&cfg, s, entry, ALONG, &[]), Keeping::Save { entry });
                    }
                    k => panic!("from {me}: {k:?}"),
                }
            }
            // Beside it on its line it still slides along the line to it.
            match keep(&cfg, s, Vec2::new(-1.28, 0.25), ALONG, &[]) {
                Keeping::Save { entry } => assert!((entry.x - line_x(&cfg, s)).abs() < 1e-5, "{entry}"),
                k => panic!("{k:?}"),
            }
        });
    }

    #[test]
    fn a_goalie_turned_off_its_line_holds_still_by_a_ball_behind_it() {
        let cfg = GoalkeeperConfig::default();
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        let me = Vec2::new(-1.27, 0.0);
        scene_with(Vec2::new(-hx + 0.02, -0.06), Vec2::new(0.0, 0.2), |s| {
            // Facing its own goal (or upfield, or 30° off the line): a turn would sweep it in.
            for heading in [175f32, 0.0, 60.0, -120.0] {
                assert_eq!(keep(&cfg, s, me, heading.to_radians(), &[]), Keeping::Hold, "heading {heading}°");
            }
            // Along the line (either way), it slides along the line to block it.
            for heading in [90f32, -80.0] {
                let k = keep(&cfg, s, me, heading.to_radians(), &[]);
                assert!(matches!(k, Keeping::Save { .. }), "heading {heading}°: {k:?}");
            }
        });
        // Out of its corners' reach, it goes to block it whatever its heading.
        scene_with(Vec2::new(-hx + 0.02, -0.25), Vec2::ZERO, |s| {
            assert!(matches!(keep(&cfg, s, me, 0.0, &[]), Keeping::Save { .. }));
        });
        // In front of its line it does not stand still (only a ball behind the line is held).
        scene_with(Vec2::new(line_x_default(&cfg) + 0.02, -0.06), Vec2::ZERO, |s| {
            assert!(s.ball.x > line_x(&cfg, s));
            assert_ne!(keep(&cfg, s, me, 0.0, &[]), Keeping::Hold);
        });
    }

    #[test]
    fn the_goalie_faces_along_its_line_whichever_way_is_nearer() {
        let half_pi = core::f32::consts::FRAC_PI_2;
        let save = Keeping::Save { entry: Vec2::new(-1.28, 0.1) };
        // Facing down the line (or nearly), it keeps facing down it: no half turn before it moves.
        for (heading, across) in [(-1.5, -half_pi), (-2.9, -half_pi), (1.4, half_pi), (0.2, half_pi)] {
            match save.task(heading) {
                Task::Goto { heading: h, .. } => assert_eq!(h, across, "facing {heading}"),
                t => panic!("{t:?}"),
            }
        }
        let stand = Keeping::Position { at: Vec2::new(-1.28, 0.0) };
        assert!(matches!(stand.task(-2.0), Task::Cover { heading, .. } if heading == -half_pi));
    }

    #[test]
    fn a_ball_pinned_between_the_goalie_and_an_opponent_is_held_still() {
        use crate::strategy::tests::scene_full;
        let cfg = GoalkeeperConfig::default();
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        // The ball in our box against the goalie's face, an opponent pushing from upfield: the
        // goalie stands as a wall (turning to clear it would let it squeeze past).
        let (me, ball) = (Vec2::new(-hx + 0.09, 0.0), Vec2::new(-hx + 0.19, -0.02));
        let pusher = Vec2::new(ball.x + 0.1, ball.y);
        scene_full(ball, Vec2::new(-0.4, 0.0), &[pusher], |s| {
            assert_eq!(keep(&cfg, s, me, ALONG, &[]), Keeping::Hold);
            assert_eq!(Keeping::Hold.task(0.3), Task::Stop);
        });
        // With the opponent a robot's length off, the slow ball is cleared as before.
        scene_full(ball, Vec2::ZERO, &[pusher + Vec2::new(0.15, 0.0)], |s| {
            assert!(matches!(keep(&cfg, s, me, ALONG, &[]), Keeping::Clear { .. }));
        });
        // And off: never held.
        let off = GoalkeeperConfig { pinned_gap_m: 0.0, ..cfg };
        scene_full(ball, Vec2::ZERO, &[pusher], |s| assert_ne!(keep(&off, s, me, ALONG, &[]), Keeping::Hold));
    }

    #[test]
    fn a_ball_pushed_at_the_goalies_face_along_its_line_is_pressed_back() {
        use crate::strategy::tests::scene_full;
        let cfg = GoalkeeperConfig::default();
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        // The goalie at its post facing along its line; the ball against the end wall at its
        // back, an opponent beyond pushing it along the wall at our goal mouth: pressed back,
        // straight into it (braked, the goalie was pushed along its line and the ball went in).
        let me = Vec2::new(line_x_default(&cfg), -0.25);
        let ball = Vec2::new(-hx + 0.021, -0.36);
        let pusher = Vec2::new(-hx + 0.09, -0.47);
        scene_full(ball, Vec2::ZERO, &[pusher], |s| {
            let k = keep(&cfg, s, me, ALONG, &[]);
            assert_eq!(k, Keeping::Brace { ball });
            assert_eq!(k.task(ALONG), Task::Press { toward: ball });
            // Facing upfield, the ball by its corner is not in front of a face: it holds.
            assert_eq!(keep(&cfg, s, me, 0.0, &[]), Keeping::Hold);
            // Turned off: it holds.
            let off = GoalkeeperConfig { brace_towards_line_deg: -1.0, ..cfg };
            assert_eq!(keep(&off, s, me, ALONG, &[]), Keeping::Hold);
        });
        // Facing upfield with the ball pinned at its back, between it and our goal line: pressing
        // would drive the ball at our goal, so it holds.
        let me = Vec2::new(-hx + 0.2, 0.0);
        let ball = Vec2::new(me.x - 0.112, 0.0);
        scene_full(ball, Vec2::ZERO, &[Vec2::new(ball.x, 0.12)], |s| {
            assert_eq!(keep(&cfg, s, me, 0.0, &[]), Keeping::Hold);
        });
    }

    #[test]
    fn a_slow_ball_in_our_box_is_cleared_away_from_our_goal() {
        let cfg = GoalkeeperConfig::default();
        let hx = crate::geom::FieldGeometry::ROBOCUP99.half_length();
        for y in [-0.2f32, 0.0, 0.3] {
            scene_with(Vec2::new(-hx + 0.15, y), Vec2::ZERO, |s| {
                match keep(&cfg, s, Vec2::new(-1.3, 0.0), ALONG, &[]) {
                    Keeping::Clear { target } => {
                        assert!(target.x >= 0.0, "{target}");
                        assert!(target.y * y >= 0.0, "to the ball's side: {target}");
                    }
                    k => panic!("{k:?}"),
                }
            });
        }
    }
}
