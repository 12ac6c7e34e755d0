//! The defender (section 3.2, figures 2 and 3): *blocking* (like the goalie, further from the
//! goal line), *clearing* (the ball pushed towards the widest direction free of robots) and
//! *annoying* (between the ball and the opponent nearest to it), chosen by the decision tree of
//! figure 3: ball upfield of the defender → clear when safe to clear, else block; ball between
//! the defender and our goal → annoy. A clear never goes towards our goal: only directions
//! within the clearing cone about the attacking direction count.

use super::{Scene, angles};
use crate::{geom::Vec2, skills::Task};

/// Configuration of [`defend`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DefenderConfig {
    /// Blocking stands on this arc about our goal's centre, m.
    pub block_radius_m: f32,
    /// Several defenders block side by side this far apart along the arc, m.
    pub block_spacing_m: f32,
    /// "Safe to clear": the widest free direction is at least this wide, rad.
    pub safe_clear_rad: f32,
    /// Clears go within this angle of the attacking direction (never towards our goal), rad.
    pub clear_cone_rad: f32,
    /// Robots count as blocking a clear out to this distance from the ball, m.
    pub clear_look_m: f32,
    /// The defender clears only a ball in the defending area: with x (brain frame) below this
    /// fraction of the half length, −1 at our goal line, 1 at theirs.
    pub clear_zone_x: f32,
    /// Annoying stands this far from the ball towards the opponent nearest it, beyond contact,
    /// m.
    pub annoy_gap_m: f32,
    /// A ball nearer our goal line than this is the goalie's: the defender blocks instead of
    /// annoying there (at the ball in our goal mouth, defenders pushed it over the line), m.
    pub annoy_beyond_m: f32,
    /// With no opponent within this distance of the ball, a clearing defender and the attackers
    /// do not go for it together: the quicker to kick it (T̂) does, and the other keeps off (the
    /// attackers their places, the defender blocking: `strategy::one_at_the_ball`); 0 turns the
    /// rule off, m.
    pub clears_alone_m: f32,
    /// At most one defender clears, the quickest to kick the ball by T̂; the others block
    /// (`strategy::one_defender_clears`).
    pub one_clears: bool,
}

impl Default for DefenderConfig {
    fn default() -> Self {
        Self {
            block_radius_m: 0.55,
            block_spacing_m: 0.17,
            safe_clear_rad: 25f32.to_radians(),
            clear_cone_rad: 70f32.to_radians(),
            clear_look_m: 0.8,
            clear_zone_x: -0.1,
            annoy_gap_m: 0.06,
            annoy_beyond_m: 0.3,
            clears_alone_m: 0.5,
            one_clears: true,
        }
    }
}

/// The defender's behaviour this tick (figure 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Defending {
    /// Between the ball and our goal, on the blocking arc.
    Block {
        /// Where, m (brain frame).
        at: Vec2,
    },
    /// The ball pushed out of the defending area, towards the widest free direction.
    Clear {
        /// Where the push aims, m.
        target: Vec2,
    },
    /// Between the ball and the opponent nearest to it.
    Annoy {
        /// Where, m.
        at: Vec2,
        /// Facing the opponent, rad.
        heading: f32,
    },
}

impl Defending {
    /// The task that carries it out.
    pub fn task(&self, scene: &Scene) -> Task {
        match *self {
            Self::Block { at } => {
                let to_ball = scene.ball - at;
                Task::Cover { target: at, heading: to_ball.y.atan2(to_ball.x) }
            }
            Self::Clear { target } => Task::Shoot { target },
            Self::Annoy { at, heading } => Task::Cover { target: at, heading },
        }
    }
}

/// The widest direction free of robots (all but `me`) for a clear of the ball, within the cone
/// about +x: its middle (angle from +x, rad) and width, rad.
pub fn widest_clear(cfg: &DefenderConfig, scene: &Scene, me: u8) -> Option<angles::Span> {
    let view = angles::View { from: scene.ball, axis: 0.0 };
    let radius = scene.robot.radius_m() + scene.ball_radius_m;
    let others =
        scene.ours.iter().filter(|r| r.id != me).map(|r| r.position).chain(scene.theirs.iter().copied());
    let shadows = angles::shadows(&view, others, radius, cfg.clear_look_m);
    // Directions that run into a long wall within the look distance are not free either.
    let wall = scene.field.half_width() - scene.ball_radius_m;
    let cone = cfg.clear_cone_rad;
    let lo = if scene.ball.y - cfg.clear_look_m * cone.sin() < -wall {
        -((scene.ball.y + wall) / cfg.clear_look_m).clamp(0.0, 1.0).asin()
    } else {
        -cone
    };
    let hi = if scene.ball.y + cfg.clear_look_m * cone.sin() > wall {
        ((wall - scene.ball.y) / cfg.clear_look_m).clamp(0.0, 1.0).asin()
    } else {
        cone
    };
    angles::free(angles::Span { lo: lo.min(hi), hi }, &shadows).0
}

/// The blocking point of defender `index` of `count`: on the blocking arc where the bisector
/// of the goal as the ball sees it crosses it, the defenders side by side across it, m.
pub fn block_point(cfg: &DefenderConfig, scene: &Scene, index: usize, count: usize) -> Vec2 {
    let hx = scene.field.half_length();
    let centre = Vec2::new(-hx, 0.0);
    let to_ball = (scene.ball - centre).normalize_or(Vec2::X);
    // The bisector of the posts seen from the ball passes near the goal's centre; on the arc
    // the point towards the ball is the blocking place, kept in front of the goal line.
    let on_arc = centre + to_ball * cfg.block_radius_m;
    let across = Vec2::new(-to_ball.y, to_ball.x);
    let offset = (index as f32 - (count.max(1) - 1) as f32 / 2.0) * cfg.block_spacing_m;
    let p = on_arc + across * offset;
    let floor = -hx + scene.robot.half_size_m * 2.0;
    Vec2::new(p.x.max(floor), p.y.clamp(-scene.field.half_width() + 0.1, scene.field.half_width() - 0.1))
}

/// Figure 3's decision tree for defender `me` at `position`, defender `index` of `count`.
pub fn defend(
    cfg: &DefenderConfig,
    scene: &Scene,
    me: u8,
    position: Vec2,
    index: usize,
    count: usize,
) -> Defending {
    let ball = scene.ball;
    let upfield = ball.x > position.x;
    if upfield {
        let in_area = ball.x < cfg.clear_zone_x * scene.field.half_length();
        let widest = widest_clear(cfg, scene, me);
        match widest {
            Some(w) if in_area && w.width() >= cfg.safe_clear_rad => {
                let a = w.middle();
                return Defending::Clear { target: ball + Vec2::new(a.cos(), a.sin()) * cfg.clear_look_m };
            }
            _ => return Defending::Block { at: block_point(cfg, scene, index, count) },
        }
    }
    // The ball is nearer our goal than the defender: the first defender annoys the opponent
    // nearest to it; more defenders keep blocking (two annoying would stand on one spot), and
    // all of them block a ball by our goal line, which is the goalie's.
    if index > 0 || ball.x < -scene.field.half_length() + cfg.annoy_beyond_m {
        return Defending::Block { at: block_point(cfg, scene, index, count) };
    }
    let nearest =
        scene.theirs.iter().copied().min_by(|a, b| (*a - ball).length().total_cmp(&(*b - ball).length()));
    match nearest {
        Some(o) => {
            let dir = (o - ball).normalize_or(Vec2::X);
            let at = ball + dir * (scene.robot.half_size_m + scene.ball_radius_m + cfg.annoy_gap_m);
            Defending::Annoy { at, heading: dir.y.atan2(dir.x) }
        }
        None => Defending::Block { at: block_point(cfg, scene, index, count) },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::tests::{scene_full, scene_with};

    #[test]
    fn figure_3_ball_upfield_and_safe_clears_ball_behind_annoys() {
        let cfg = DefenderConfig::default();
        // Ball upfield of the defender, in our half, nobody near: clear.
        scene_with(Vec2::new(-0.6, 0.1), Vec2::ZERO, |s| {
            let d = defend(&cfg, s, 9, Vec2::new(-0.9, 0.0), 0, 1);
            assert!(matches!(d, Defending::Clear { .. }), "{d:?}");
        });
        // Upfield but every direction blocked by opponents: block.
        let wall: Vec<Vec2> = (-6..=6).map(|k| Vec2::new(-0.45, 0.1 + 0.07 * k as f32)).collect();
        scene_full(Vec2::new(-0.6, 0.1), Vec2::ZERO, &wall, |s| {
            let d = defend(&cfg, s, 9, Vec2::new(-0.9, 0.0), 0, 1);
            assert!(matches!(d, Defending::Block { .. }), "{d:?}");
        });
        // Ball behind the defender (nearer our goal), an opponent beside it: annoy, between them.
        let opp = [Vec2::new(-0.8, 0.3)];
        scene_full(Vec2::new(-0.9, 0.1), Vec2::ZERO, &opp, |s| {
            match defend(&cfg, s, 9, Vec2::new(-0.5, 0.0), 0, 1) {
                Defending::Annoy { at, .. } => {
                    assert!((at - s.ball).dot(opp[0] - s.ball) > 0.0, "{at}");
                    assert!((at - s.ball).length() < (opp[0] - s.ball).length(), "{at}");
                }
                d => panic!("{d:?}"),
            }
        });
        // The same by our goal line, in the goalie's mouth: the defender blocks and keeps off
        // (at the ball there, defenders pushed it over the line).
        let opp = [Vec2::new(-1.2, 0.25)];
        scene_full(Vec2::new(-1.3, 0.1), Vec2::ZERO, &opp, |s| {
            let d = defend(&cfg, s, 9, Vec2::new(-1.0, 0.0), 0, 1);
            assert!(matches!(d, Defending::Block { .. }), "{d:?}");
        });
    }

    #[test]
    fn a_clear_never_goes_towards_our_goal() {
        let cfg = DefenderConfig::default();
        // Balls all over our half, opponents in front of them: every clear goes upfield.
        for (i, ball) in
            [Vec2::new(-1.2, 0.6), Vec2::new(-1.0, -0.7), Vec2::new(-0.5, 0.0), Vec2::new(-1.25, 0.0)]
                .into_iter()
                .enumerate()
        {
            let opp = [ball + Vec2::new(0.2, 0.05 * i as f32)];
            scene_full(ball, Vec2::ZERO, &opp, |s| {
                if let Defending::Clear { target } = defend(&cfg, s, 9, ball - Vec2::new(0.2, 0.0), 0, 1) {
                    let dir = (target - ball).normalize();
                    assert!(dir.x >= cfg.clear_cone_rad.cos() - 1e-4, "{ball}: {dir}");
                }
            });
        }
    }

    #[test]
    fn two_defenders_block_side_by_side() {
        let cfg = DefenderConfig::default();
        scene_with(Vec2::new(0.3, 0.0), Vec2::ZERO, |s| {
            let (a, b) = (block_point(&cfg, s, 0, 2), block_point(&cfg, s, 1, 2));
            assert!(((a - b).length() - cfg.block_spacing_m).abs() < 1e-4, "{a} {b}");
            assert!((a.y + b.y).abs() < 1e-4, "symmetric about the ball's line");
        });
    }
}
