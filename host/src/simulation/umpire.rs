//! What happened with the ball, read off the simulator's events and the true ball: who touched
//! it last before a goal (own goals are goals whose last touch is by the conceding team), shots,
//! passes and saves. The rules:
//!
//! - *shot*: a kick by a robot that touched the ball last, after which (within
//!   [`SHOT_STEPS`] physics steps) the true ball moves faster than [`SHOT_MIN_SPEED_M_S`] on a
//!   straight line that enters the goal mouth its team attacks;
//! - *save*: after a shot, the first touch is by a robot of the defending team (before a goal);
//! - *pass*: a kick by a robot that touched the ball last, and the next touch by anyone else is
//!   a teammate's, within [`PASS_WITHIN_S`].

use proto::msg::TeamColor;
use sim::{FieldGeometry, SimEvent};

/// Steps after a kick in which its shot is looked for.
pub const SHOT_STEPS: u32 = 6;
/// A kicked ball slower than this is no shot, m/s.
pub const SHOT_MIN_SPEED_M_S: f32 = 1.0;
/// A pass is received within this time of its kick, s.
pub const PASS_WITHIN_S: f64 = 3.0;

/// A play, by team colour and robot id (sim time in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Play {
    /// A shot at the goal `team` attacks.
    Shot {
        /// The shooter's team.
        team: TeamColor,
        /// The shooter.
        robot: u8,
        /// When it was kicked, s.
        t: f64,
    },
    /// A pass between teammates.
    Pass {
        /// Their team.
        team: TeamColor,
        /// The passer.
        from: u8,
        /// The receiver.
        to: u8,
        /// When it was received, s.
        t: f64,
    },
    /// A shot stopped by the defending team's robot.
    Save {
        /// The defending team.
        team: TeamColor,
        /// The robot that stopped it.
        robot: u8,
        /// When, s.
        t: f64,
    },
}

/// The umpire's memory.
#[derive(Debug, Clone, Default)]
pub struct Umpire {
    last_touch: Option<(TeamColor, u8)>,
    kick: Option<(TeamColor, u8, f64, u32)>,
    passer: Option<(TeamColor, u8, f64)>,
    shot: Option<TeamColor>,
}

impl Umpire {
    /// The robot that touched the ball last since the last restart.
    pub fn last_touch(&self) -> Option<(TeamColor, u8)> {
        self.last_touch
    }

    /// A restart (kickoff, free ball): nobody has touched the ball.
    pub fn restart(&mut self) {
        *self = Self::default();
    }

    /// One physics step's field events and the true ball after it (position and velocity, m
    /// and m/s, field frame); `attack_sign(team)` is +1 when `team` attacks +x. Returns the
    /// plays seen.
    pub fn step(
        &mut self,
        events: &[SimEvent],
        ball: ([f32; 2], [f32; 2]),
        field: &FieldGeometry,
        attack_sign: impl Fn(TeamColor) -> f32,
        out: &mut Vec<Play>,
    ) {
        for e in events {
            match *e {
                SimEvent::Touch { team, id, t } => {
                    if let Some(shooter) = self.shot.take()
                        && team != shooter
                    {
                        out.push(Play::Save { team, robot: id, t });
                    }
                    if let Some((pt, from, t0)) = self.passer
                        && (pt, from) != (team, id)
                    {
                        if pt == team && t - t0 <= PASS_WITHIN_S {
                            out.push(Play::Pass { team, from, to: id, t });
                        }
                        self.passer = None;
                    }
                    self.last_touch = Some((team, id));
                }
                SimEvent::Kick { team, id, t } if self.last_touch == Some((team, id)) => {
                    self.kick = Some((team, id, t, 0));
                    self.passer = Some((team, id, t));
                }
                _ => {}
            }
        }
        let Some((team, id, t, steps)) = self.kick else { return };
        let ([x, y], [vx, vy]) = ball;
        let s = attack_sign(team);
        let speed = vx.hypot(vy);
        if self.last_touch == Some((team, id)) && speed > SHOT_MIN_SPEED_M_S && vx * s > 0.0 {
            let goal_x = s * field.half_length();
            let y_at = y + vy * (goal_x - x) / vx;
            if y_at.abs() <= field.half_goal() {
                out.push(Play::Shot { team, robot: id, t });
                self.shot = Some(team);
            }
            self.kick = None;
        } else if steps + 1 >= SHOT_STEPS {
            self.kick = None;
        } else {
            self.kick = Some((team, id, t, steps + 1));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kick_at_goal_is_a_shot_and_the_keepers_touch_a_save() {
        let f = FieldGeometry::ROBOCUP99;
        let sign = |t: TeamColor| if t == TeamColor::Yellow { 1.0 } else { -1.0 };
        let mut u = Umpire::default();
        let mut out = Vec::new();
        let (y, b) = (TeamColor::Yellow, TeamColor::Blue);
        u.step(
            &[SimEvent::Touch { team: y, id: 2, t: 1.0 }, SimEvent::Kick { team: y, id: 2, t: 1.0 }],
            ([0.5, 0.0], [3.0, 0.2]),
            &f,
            sign,
            &mut out,
        );
        assert_eq!(out, [Play::Shot { team: y, robot: 2, t: 1.0 }]);
        u.step(&[SimEvent::Touch { team: b, id: 0, t: 1.3 }], ([1.3, 0.0], [0.0, 0.0]), &f, sign, &mut out);
        assert_eq!(out[1], Play::Save { team: b, robot: 0, t: 1.3 });
        assert_eq!(u.last_touch(), Some((b, 0)));
        // A kick wide is no shot; the teammate's next touch makes it a pass.
        let mut out = Vec::new();
        u.step(
            &[SimEvent::Touch { team: y, id: 1, t: 2.0 }, SimEvent::Kick { team: y, id: 1, t: 2.0 }],
            ([0.0, 0.0], [1.0, 2.0]),
            &f,
            sign,
            &mut out,
        );
        for _ in 0..SHOT_STEPS {
            u.step(&[], ([0.0, 0.0], [1.0, 2.0]), &f, sign, &mut out);
        }
        u.step(&[SimEvent::Touch { team: y, id: 3, t: 2.5 }], ([0.3, 0.6], [0.0, 0.0]), &f, sign, &mut out);
        assert_eq!(out, [Play::Pass { team: y, from: 1, to: 3, t: 2.5 }]);
        // A kick with the ball elsewhere (not last touched by the kicker) is nothing.
        let mut out = Vec::new();
        u.step(&[SimEvent::Kick { team: b, id: 4, t: 3.0 }], ([0.0, 0.0], [-3.0, 0.0]), &f, sign, &mut out);
        assert!(out.is_empty());
    }
}
