//! The field's walls as colliders. The geometry itself ([`FieldGeometry`], its presets) is
//! stated once in `proto::geom`, shared with the host.

pub use proto::geom::{FIELD_PRESETS as PRESETS, FieldGeometry};

/// The walls of `field` as convex polygons (corner lists, m): the long walls, each goal's back,
/// and at each post one piece that is both the end wall beside the mouth and the goal's side.
///
/// A post is one piece because two boxes there would put a corner of one on a face of the
/// other: a ball running along the wall or the goal's side to the post would strike that
/// corner (a "ghost" contact, thrown off diagonally) where a real wall is smooth.
pub fn wall_polygons(field: &FieldGeometry) -> Vec<Vec<(f32, f32)>> {
    let (hl, hw, t) = (field.half_length(), field.half_width(), field.wall_thickness);
    let (hg, d) = (field.half_goal(), field.goal_depth);
    let rect = |x0: f32, y0: f32, x1: f32, y1: f32| vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
    let mut walls = vec![
        // Long walls, running past the goal lines over the goals.
        rect(-(hl + d + t), hw, hl + d + t, hw + t),
        rect(-(hl + d + t), -(hw + t), hl + d + t, -hw),
    ];
    for sx in [-1.0f32, 1.0] {
        // The goal's back.
        walls.push(rect(sx * (hl + d), -(hg + t), sx * (hl + d + t), hg + t));
        for sy in [-1.0f32, 1.0] {
            // The post, the end wall face up to the long wall, the goal's side back to its back.
            walls.push(
                [(hl, hg), (hl + d, hg), (hl + d, hg + t), (hl + t, hw), (hl, hw)]
                    .iter()
                    .map(|&(x, y)| (sx * x, sy * y))
                    .collect(),
            );
        }
    }
    walls
}
