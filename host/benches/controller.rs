//! The motion controller's cost (criterion): one tick for 5 robots among 10 obstacles (the
//! other 4 of ours and 5 opponents, and one more), each driving to a pose with the target
//! direction of section 2.1, avoidance of section 2.2 and the speed limits.
//!
//! `cargo bench -p host --bench controller`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use host::{
    control::{
        avoidance::Obstacle,
        motion::{self, Facing, Goal, MotionConfig, Pose},
        path,
    },
    geom::Vec2,
};

fn benches(c: &mut Criterion) {
    let cfg = MotionConfig::default();
    let field = host::geom::FieldGeometry::ROBOCUP99;
    let half = Vec2::new(field.half_length(), field.half_width());
    let robot = host::geom::RobotModel::CMUNITED99;
    let robots: Vec<Pose> = (0..5)
        .map(|i| Pose {
            position: Vec2::new(-1.0 + 0.45 * i as f32, -0.4 + 0.2 * i as f32),
            heading: 0.9 * i as f32 - 1.5,
            reversing: i % 2 == 0,
        })
        .collect();
    let obstacles: Vec<Obstacle> = (0..10)
        .map(|i| Obstacle {
            centre: Vec2::new(-1.1 + 0.24 * i as f32, 0.35 * ((i as f32) * 1.7).sin()),
            radius: 2.0 * robot.radius_m() + cfg.obstacle_clearance_m,
            slow_near: true,
            untouchable: true,
        })
        .collect();
    let goals: Vec<Goal> = (0..5)
        .map(|i| Goal {
            target: Vec2::new(1.0 - 0.5 * i as f32, 0.5 - 0.25 * i as f32),
            heading: Some(0.6 * i as f32),
            arrive_in_s: None,
            facing: Facing::Either,
            final_stage: false,
        })
        .collect();
    c.bench_function("controller tick, 5 robots among 10 obstacles", |b| {
        b.iter(|| {
            for (p, g) in robots.iter().zip(&goals) {
                black_box(motion::drive(&cfg, &robot, black_box(*p), g, &obstacles, half));
            }
        })
    });
    // A goto given to the robot plans its way round the obstacles first (`control::path`).
    // Among the ten robots above, whose clearances overlap in a row across the field, no way
    // is found (four) or none is needed (one): the search's worst case, its side of the row
    // searched whole.
    let reach = Vec2::splat(robot.radius_m() + cfg.wall_gap_m);
    let (lo, hi) = (-half + reach, half - reach);
    c.bench_function("path plan, 5 robots among 10 obstacles", |b| {
        b.iter(|| {
            for (p, g) in robots.iter().zip(&goals) {
                black_box(path::plan(black_box(p.position), g.target, &obstacles, lo, hi, 0.03));
            }
        })
    });
    // Five robots, each with three robots on its way (as the goto trials have them): every one
    // plans a way round (checked).
    let radius = 2.0 * robot.radius_m() + cfg.obstacle_clearance_m;
    let ways: Vec<(Vec2, Vec2, Vec<Obstacle>)> = (0..5)
        .map(|i| {
            let y = -0.3 + 0.15 * i as f32;
            let (from, to) = (Vec2::new(-1.0, y), Vec2::new(1.0, y));
            let on_way = (0..3)
                .map(|k| {
                    let centre = Vec2::new(-0.5 + 0.5 * k as f32, y + 0.03 * (k as f32 - 1.0));
                    Obstacle { centre, radius, slow_near: true, untouchable: true }
                })
                .collect();
            (from, to, on_way)
        })
        .collect();
    for (from, to, on_way) in &ways {
        let way = path::plan(*from, *to, on_way, lo, hi, 0.03);
        assert!(matches!(way, path::Way::Via { .. }), "{from} to {to}: {way:?}");
    }
    c.bench_function("path plan, 5 robots each past 3 robots on its way", |b| {
        b.iter(|| {
            for (from, to, on_way) in &ways {
                black_box(path::plan(black_box(*from), *to, on_way, lo, hi, 0.03));
            }
        })
    });
}

criterion_group!(controller, benches);
criterion_main!(controller);
