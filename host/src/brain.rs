//! The pure tick: detections in, wheel commands out. No I/O, no clock, no randomness, so a run
//! with the same inputs is the same bit for bit wherever it runs.
//!
//! The brain works in its own frame, in which our team attacks +x (section "Conventions" of
//! DESIGN.md): [`Brain::set_attack_sign`] tells it which way that is on the field.

use proto::msg::{DetectionFrame, TeamColor};

use crate::{
    control::{
        avoidance::Obstacle,
        diff_drive::WheelSpeeds,
        interception::intercept,
        motion::{self, Facing, Goal, MotionConfig, Pose},
    },
    world::{RobotBelief, Vec2, WorldConfig, WorldModel},
};

/// One robot's command for this tick, in host units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelCommand {
    /// The robot.
    pub robot_id: u8,
    /// Left wheel surface speed, m/s.
    pub left_m_s: f32,
    /// Right wheel surface speed, m/s.
    pub right_m_s: f32,
    /// Kick strength 0..=1, if the robot is to kick.
    pub kick: Option<f32>,
}

/// What one of our robots is doing. Targets are in the brain's frame (we attack +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Task {
    /// Drive at the ball (the default): intercept it wherever it goes.
    ChaseBall,
    /// Drive to a pose: position (m) and heading (rad).
    Goto {
        /// Target position, m.
        target: Vec2,
        /// Target heading, rad.
        heading: f32,
    },
    /// Intercept the ball (section 2.3).
    Intercept,
    /// Get behind the ball and kick it towards `target`.
    Shoot {
        /// Where the kick aims, m.
        target: Vec2,
    },
    /// Stand still.
    Stop,
}

/// Something the brain did with a task that the caller should know.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Note {
    /// A goto target outside the field or inside an obstacle was moved to the nearest
    /// reachable point.
    TargetAdjusted {
        /// Our robot.
        id: u8,
        /// The target asked for, m (brain frame).
        requested: Vec2,
        /// The target used, m.
        used: Vec2,
    },
    /// A task with non-finite numbers was refused; the robot stops.
    TaskRefused {
        /// Our robot.
        id: u8,
    },
}

/// The brain's configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrainConfig {
    /// Our team colour.
    pub team: TeamColor,
    /// The motion controller.
    pub motion: MotionConfig,
    /// Half the side of our robots' square body, m.
    pub robot_half_size_m: f32,
    /// Ball radius, m.
    pub ball_radius_m: f32,
    /// The filters and latencies of the world model.
    pub world: WorldConfig,
    /// A shot is taken when the robot faces within this angle of the aim, rad.
    pub shoot_alignment_rad: f32,
    /// How far ahead interception searches, s.
    pub intercept_horizon_s: f32,
    /// Speed of the last approach to a lined-up shot, m/s.
    pub shot_approach_m_s: f32,
    /// Step of the interception search, s.
    pub intercept_step_s: f32,
}

impl Default for BrainConfig {
    fn default() -> Self {
        Self {
            team: TeamColor::Yellow,
            motion: MotionConfig::default(),
            robot_half_size_m: 0.075,
            ball_radius_m: 0.02135,
            world: WorldConfig::default(),
            shoot_alignment_rad: 8f32.to_radians(),
            intercept_horizon_s: 3.0,
            shot_approach_m_s: 0.5,
            intercept_step_s: 0.02,
        }
    }
}

/// The team's brain.
#[derive(Debug, Clone)]
pub struct Brain {
    config: BrainConfig,
    world: WorldModel,
    tasks: Vec<(u8, Task)>,
    attack_sign: f32,
    last: Vec<(u8, WheelSpeeds)>,
    last_now_s: Option<f64>,
    notes: Vec<Note>,
    /// This tick's predicted ball trajectory (computed once, shared by every robot).
    trajectory: Option<crate::filter::ball::Trajectory>,
    /// The interception time t* each robot chose on its last tick, s from then.
    t_star: Vec<(u8, f32)>,
}

impl Default for Brain {
    fn default() -> Self {
        Self::new(BrainConfig::default())
    }
}

impl Brain {
    /// A brain with `config`, an empty world model, every robot chasing the ball, attacking +x.
    pub fn new(config: BrainConfig) -> Self {
        Self {
            config,
            world: WorldModel::new(config.world),
            tasks: Vec::new(),
            attack_sign: 1.0,
            last: Vec::new(),
            last_now_s: None,
            notes: Vec::new(),
            trajectory: None,
            t_star: Vec::new(),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &BrainConfig {
        &self.config
    }

    /// The world model as of the last tick, in the brain's frame.
    pub fn world(&self) -> &WorldModel {
        &self.world
    }

    /// Which goal we attack on the field: +1 for the one at +x, -1 for the one at -x.
    pub fn set_attack_sign(&mut self, sign: f32) {
        self.attack_sign = if sign < 0.0 { -1.0 } else { 1.0 };
    }

    /// Gives robot `id` a task.
    pub fn set_task(&mut self, id: u8, task: Task) {
        match self.tasks.iter_mut().find(|t| t.0 == id) {
            Some(t) => t.1 = task,
            None => self.tasks.push((id, task)),
        }
    }

    /// Every task set, by robot id.
    pub fn tasks(&self) -> &[(u8, Task)] {
        &self.tasks
    }

    /// Robot `id`'s task.
    pub fn task(&self, id: u8) -> Task {
        self.tasks.iter().find(|t| t.0 == id).map_or(Task::ChaseBall, |t| t.1)
    }

    /// The interception time t* robot `id` chose on its last tick (s from that tick), if it
    /// is intercepting.
    pub fn t_star(&self, id: u8) -> Option<f32> {
        self.t_star.iter().find(|e| e.0 == id).map(|e| e.1)
    }

    /// What the brain had to say since the last call.
    pub fn take_notes(&mut self) -> Vec<Note> {
        core::mem::take(&mut self.notes)
    }

    /// Half the field's extent, m.
    fn half_extent(&self) -> Vec2 {
        let w = self.config.world.ball.walls;
        Vec2::new(w.half_length, w.half_width)
    }

    /// One tick: takes a camera frame and returns a command for each of our robots seen.
    pub fn tick(&mut self, frame: &DetectionFrame) -> Vec<WheelCommand> {
        self.world.update(frame, self.config.team, self.attack_sign);
        let now = self.world.now_s;
        let dt = self.last_now_s.map_or(1.0 / 60.0, |t| (now - t).clamp(0.0, 0.2)) as f32;
        self.last_now_s = Some(now);
        self.trajectory = self.world.ball_trajectory(f64::from(self.config.intercept_horizon_s), 0.01);
        let robots = self.world.ours.clone();
        let mut commands = Vec::with_capacity(robots.len());
        for r in &robots {
            let (wanted, kick) = self.command(r);
            let last =
                self.last.iter().find(|l| l.0 == r.id).map_or(WheelSpeeds { left: 0.0, right: 0.0 }, |l| l.1);
            let w = motion::limit(&self.config.motion, wanted, last, dt);
            match self.last.iter_mut().find(|l| l.0 == r.id) {
                Some(l) => l.1 = w,
                None => self.last.push((r.id, w)),
            }
            commands.push(WheelCommand { robot_id: r.id, left_m_s: w.left, right_m_s: w.right, kick });
        }
        self.world.record_commands(commands.iter().map(|c| (c.robot_id, c.left_m_s, c.right_m_s)));
        commands
    }

    /// Every robot but `id`, as obstacles.
    fn obstacles(&self, id: u8) -> Vec<Obstacle> {
        let m = &self.config.motion;
        let radius = 2.0 * m.robot_radius_m + m.obstacle_clearance_m;
        self.world
            .ours
            .iter()
            .filter(|o| o.id != id)
            .map(|o| o.position)
            .chain(self.world.theirs.iter().copied())
            .map(|centre| Obstacle { centre, radius, slow_near: true })
            .collect()
    }

    /// The nearest point to `target` that a robot can stand on: inside the walls, outside
    /// every obstacle.
    fn reachable(&self, target: Vec2, obstacles: &[Obstacle]) -> Vec2 {
        let half = self.half_extent() - Vec2::splat(self.config.robot_half_size_m + 0.01);
        let mut t = target.clamp(-half, half);
        for o in obstacles {
            let d = t - o.centre;
            if d.length() < o.radius {
                let dir = if d.length() > 1e-6 { d / d.length() } else { Vec2::X };
                t = (o.centre + dir * o.radius).clamp(-half, half);
            }
        }
        t
    }

    fn command(&mut self, r: &RobotBelief) -> (WheelSpeeds, Option<f32>) {
        let still = (WheelSpeeds { left: 0.0, right: 0.0 }, None);
        let reversing = self.last.iter().find(|l| l.0 == r.id).is_some_and(|l| l.1.left + l.1.right < 0.0);
        let pose = Pose { position: r.position, heading: r.heading, reversing };
        let obstacles = self.obstacles(r.id);
        let m = self.config.motion;
        let half = self.half_extent();
        let go = |goal: Goal, obstacles: &[Obstacle]| motion::drive(&m, pose, &goal, obstacles, half).wheels;
        match self.task(r.id) {
            Task::Stop => still,
            Task::Goto { target, heading } => {
                if !(target.is_finite() && heading.is_finite()) {
                    self.notes.push(Note::TaskRefused { id: r.id });
                    self.set_task(r.id, Task::Stop);
                    return still;
                }
                let used = self.reachable(target, &obstacles);
                if used != target {
                    self.notes.push(Note::TargetAdjusted { id: r.id, requested: target, used });
                    self.set_task(r.id, Task::Goto { target: used, heading });
                }
                (
                    go(
                        Goal {
                            target: used,
                            heading: Some(heading),
                            arrive_in_s: None,
                            facing: Facing::Either,
                        },
                        &obstacles,
                    ),
                    None,
                )
            }
            Task::ChaseBall | Task::Intercept => match self.interception(pose) {
                Some(goal) => {
                    if let Some(t) = goal.arrive_in_s {
                        match self.t_star.iter_mut().find(|e| e.0 == r.id) {
                            Some(e) => e.1 = t,
                            None => self.t_star.push((r.id, t)),
                        }
                    }
                    (go(goal, &obstacles), None)
                }
                None => still,
            },
            Task::Shoot { target } => {
                if !target.is_finite() {
                    self.notes.push(Note::TaskRefused { id: r.id });
                    self.set_task(r.id, Task::Stop);
                    return still;
                }
                match self.world.ball {
                    Some(ball) => self.shoot(pose, ball, target, obstacles),
                    None => still,
                }
            }
        }
    }

    /// Section 2.3: where and when to meet the ball, and the goal that gets there then.
    fn interception(&self, pose: Pose) -> Option<Goal> {
        let c = &self.config;
        let traj = self.trajectory.as_ref()?;
        let m = c.motion;
        // Meeting the ball means the robot's body touches it, so aim short of its centre.
        let reach = c.robot_half_size_m + c.ball_radius_m;
        let short_of = |p: Vec2| {
            let to = p - pose.position;
            let d = to.length();
            if d > reach { p - to / d * reach } else { pose.position }
        };
        let t_hat = |p: Vec2| motion::time_to(&m, pose, short_of(p), None, Facing::Either);
        Some(match intercept(traj, c.intercept_horizon_s, c.intercept_step_s, t_hat) {
            Some(i) => {
                Goal { target: i.point, heading: None, arrive_in_s: Some(i.t_star), facing: Facing::Either }
            }
            // Out of reach within the horizon: go to where the ball will come to rest.
            None => Goal {
                target: traj.samples().last().map_or(pose.position, |s| s.position),
                heading: None,
                arrive_in_s: None,
                facing: Facing::Either,
            },
        })
    }

    /// Get behind the ball on the line from `target` through it, then drive through the ball,
    /// kicking when it is on the kicker (the kicker face leads: section 4's preferred side).
    /// A ball so near a wall that no robot fits behind it on that line is first played along the
    /// wall: the aim turns towards the wall's direction until the place behind the ball is
    /// reachable.
    fn shoot(
        &self,
        pose: Pose,
        ball: Vec2,
        target: Vec2,
        mut obstacles: Vec<Obstacle>,
    ) -> (WheelSpeeds, Option<f32>) {
        let c = &self.config;
        let m = c.motion;
        let contact = c.robot_half_size_m + c.ball_radius_m;
        let standoff = contact + 0.04;
        let half = self.half_extent();
        // Where a robot can stand and still move freely (a few centimetres inside the wall margin).
        let room = half - Vec2::splat(m.wall_margin_m + 0.04);
        let mut aim = (target - ball).normalize_or(Vec2::X);
        for _ in 0..9 {
            let behind = ball - aim * standoff;
            if behind.x.abs() <= room.x && behind.y.abs() <= room.y {
                break;
            }
            // Turn the aim 10° towards running along the near long wall, which moves the place
            // behind the ball away from that wall.
            let a = aim.y.atan2(aim.x) + ball.y.signum() * 10f32.to_radians();
            aim = Vec2::new(a.cos(), a.sin());
        }
        let aim_angle = aim.y.atan2(aim.x);
        let facing = Vec2::new(pose.heading.cos(), pose.heading.sin());
        let to_ball = ball - pose.position;
        let along = to_ball.dot(aim);
        let lateral = (to_ball - aim * along).length();
        let lined_up = facing.dot(aim) > c.shoot_alignment_rad.cos()
            && along > 0.0
            && lateral < 0.3 * c.robot_half_size_m;
        let e = wrap(aim_angle - pose.heading);
        if !lined_up && along > 0.0 && along < standoff + 0.03 && lateral < 0.5 * c.robot_half_size_m {
            // Already behind the ball but not facing the aim: turn on the spot rather than go
            // back round to the place behind it.
            return (motion::turn_on_spot(&m, e), None);
        }
        if !lined_up {
            // Coming from the wrong side, the ball itself is an obstacle to go round.
            if along < standoff {
                obstacles.push(Obstacle { centre: ball, radius: contact + 0.03, slow_near: false });
            }
            let goal = Goal {
                target: ball - aim * standoff,
                heading: Some(aim_angle),
                arrive_in_s: None,
                facing: Facing::Forward,
            };
            return (motion::drive(&m, pose, &goal, &obstacles, half).wheels, None);
        }
        // Lined up: roll in at the shot speed and fire a little before contact, early enough
        // for the latency of the radio and of the firmware's tick.
        let speed = c.shot_approach_m_s;
        let goal = Goal {
            target: ball + aim * 0.3,
            heading: Some(aim_angle),
            arrive_in_s: Some(0.3 / speed),
            facing: Facing::Forward,
        };
        // The kicker pushes a ball within 1 cm of its face while the 10 ms pulse lasts; the
        // command takes the radio latency to arrive, during which the robot closes the gap.
        let lead = 0.005 + speed * c.world.latency.command_latency_s as f32;
        let kick = (along <= contact + lead).then_some(1.0);
        (motion::drive(&m, pose, &goal, &[], half).wheels, kick)
    }
}

/// Normalises an angle to (-π, π].
pub fn wrap(a: f32) -> f32 {
    use core::f32::consts::{PI, TAU};
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r <= -PI { r + TAU } else { r }
}
