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
    let (lo, hi) = (
        -half + Vec2::splat(robot.radius_m() + cfg.wall_gap_m),
        half - Vec2::splat(robot.radius_m() + cfg.wall_gap_m),
    );
    c.bench_function("path plan, 5 robots among 10 obstacles", |b| {
        b.iter(|| {
            for (p, g) in robots.iter().zip(&goals) {
                black_box(path::plan(black_box(p.position), g.target, &obstacles, lo, hi, 0.03));
            }
        })
    });
}

criterion_group!(controller, benches);
criterion_main!(controller);
