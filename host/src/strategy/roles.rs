//! Roles and formations (section 3, after CMUnited-97's team architecture): a formation is the
//! set of roles the team plays for the number of robots it has; every tick the roles go to the
//! robots that the motion controller's T̂ says reach them soonest, with hysteresis (a robot
//! changing role costs a margin of time) so that robots do not swap roles every frame. Section
//! 4's extension: the numbers of attackers and defenders change with the ball's position and the
//! score.

use super::MAX_ROBOTS;

/// A robot's role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// Section 3.1.
    #[serde(alias = "goalie")]
    Goalkeeper,
    /// Section 3.2.
    Defender,
    /// Section 3.3.
    Attacker,
}

impl Role {
    /// Every role, in the order of [`Costs`]' columns.
    pub const ALL: [Self; 3] = [Self::Goalkeeper, Self::Defender, Self::Attacker];

    fn index(self) -> usize {
        self as usize
    }
}

/// Configuration of formations and role assignment.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RolesConfig {
    /// Section 4: whether the numbers of attackers and defenders follow the ball and the score.
    pub adaptive: bool,
    /// A ball with x (brain frame) below this fraction of the half length turns an attacker into
    /// a second defender (with four robots or more).
    pub deep_ball_x: f32,
    /// Leading by this many goals also adds a defender; trailing by as many, with the ball in
    /// their half, turns the defender into an attacker.
    pub score_margin: i32,
    /// This many opponents in our half also add a defender (with four robots or more); off when
    /// left out. Against `chaser` it measured no gain (seeds 5000–5059, 60 matches: +1.17 goals a
    /// match off, +1.03 at 3, +0.52 at 4, +0.58 at 5; the intervals ±0.65).
    pub intruders_for_defender: Option<usize>,
    /// A robot that changes role costs this much time in the assignment, s.
    pub swap_margin_s: f32,
    /// … and this much when the goalkeeper's role changes hands, s. (No margin counts on the
    /// tick robots of ours are seen placed: [`crate::world::RobotBelief::placed_s`].)
    pub goalkeeper_swap_margin_s: f32,
}

impl Default for RolesConfig {
    fn default() -> Self {
        Self {
            adaptive: true,
            deep_ball_x: -0.7,
            score_margin: 2,
            intruders_for_defender: None,
            swap_margin_s: 0.5,
            goalkeeper_swap_margin_s: 3.0,
        }
    }
}

/// The roles of a formation, at most one per robot.
pub type Formation = heapless::Vec<Role, MAX_ROBOTS>;

/// The formation for `n` robots: goalkeeper, defender, then attackers (one robot: an attacker;
/// two: goalkeeper and attacker). Adaptive: a second defender when the ball is deep in our half
/// or we lead by the score margin; the defender goes forward when we trail by it and the ball is
/// in their half. `ball_x` is the ball's x as a fraction of the half length (brain frame);
/// `intruders`: opponents in our half (the opponents' formation: as many as
/// [`RolesConfig::intruders_for_defender`] bring a second defender too).
pub fn formation(cfg: &RolesConfig, n: usize, ball_x: f32, score_diff: i32, intruders: usize) -> Formation {
    let mut f = Formation::new();
    let n = n.min(MAX_ROBOTS);
    let (goalies, mut defenders) = match n {
        0 | 1 => (0, 0),
        2 => (1, 0),
        _ => (1, 1),
    };
    if cfg.adaptive && n >= 4 {
        if ball_x < cfg.deep_ball_x
            || score_diff >= cfg.score_margin
            || cfg.intruders_for_defender.is_some_and(|k| intruders >= k)
        {
            defenders += 1;
        } else if score_diff <= -cfg.score_margin && ball_x > 0.0 {
            defenders -= 1;
        }
    }
    for i in 0..n {
        let role = if i < goalies {
            Role::Goalkeeper
        } else if i < goalies + defenders {
            Role::Defender
        } else {
            Role::Attacker
        };
        let _ = f.push(role);
    }
    f
}

/// Each robot's time to take up each role, s: `costs[i][role as usize]`.
pub type Costs = heapless::Vec<[f32; 3], MAX_ROBOTS>;

/// The roles of `formation` given to the robots (one per robot, in the order of `costs`) so that
/// the sum of their times, plus the swap margins of the robots whose role changes from
/// `previous`, is least. Robots with a `pinned` role keep it (its place in the formation taken
/// first; an attacker's place when the formation has none of it).
pub fn assign(
    cfg: &RolesConfig,
    formation: &Formation,
    costs: &Costs,
    previous: &[Option<Role>],
    pinned: &[Option<Role>],
) -> heapless::Vec<Role, MAX_ROBOTS> {
    let n = costs.len().min(formation.len());
    // What is left for the robots that are not pinned.
    let mut pool: heapless::Vec<Role, MAX_ROBOTS> = formation.clone();
    for p in pinned.iter().take(n).flatten() {
        let i = pool.iter().position(|r| r == p).or_else(|| pool.iter().position(|r| *r == Role::Attacker));
        match i {
            Some(i) => {
                pool.remove(i);
            }
            None => {
                pool.pop();
            }
        }
    }
    let margin = |i: usize, r: Role| match previous.get(i).copied().flatten() {
        Some(p) if p == r => 0.0,
        Some(p) if p == Role::Goalkeeper || r == Role::Goalkeeper => cfg.goalkeeper_swap_margin_s,
        Some(_) => cfg.swap_margin_s,
        None => 0.0,
    };
    let cost = |i: usize, r: Role| costs[i][r.index()] + margin(i, r);
    // Depth-first over the robots, each taking a role still in the pool; equal roles are tried
    // once per depth, so a formation of g, d and three attackers has at most 20 orders.
    let mut best: (f32, heapless::Vec<Role, MAX_ROBOTS>) = (f32::INFINITY, heapless::Vec::new());
    let mut chosen: heapless::Vec<Role, MAX_ROBOTS> = heapless::Vec::new();
    let mut counts = [0usize; 3];
    for r in &pool {
        counts[r.index()] += 1;
    }
    #[allow(clippy::too_many_arguments)]
    fn search(
        i: usize,
        n: usize,
        pinned: &[Option<Role>],
        counts: &mut [usize; 3],
        chosen: &mut heapless::Vec<Role, MAX_ROBOTS>,
        sum: f32,
        cost: &dyn Fn(usize, Role) -> f32,
        best: &mut (f32, heapless::Vec<Role, MAX_ROBOTS>),
    ) {
        if sum >= best.0 {
            return;
        }
        if i == n {
            *best = (sum, chosen.clone());
            return;
        }
        if let Some(p) = pinned.get(i).copied().flatten() {
            let _ = chosen.push(p);
            search(i + 1, n, pinned, counts, chosen, sum, cost, best);
            chosen.pop();
            return;
        }
        for r in Role::ALL {
            if counts[r.index()] == 0 {
                continue;
            }
            counts[r.index()] -= 1;
            let _ = chosen.push(r);
            search(i + 1, n, pinned, counts, chosen, sum + cost(i, r), cost, best);
            chosen.pop();
            counts[r.index()] += 1;
        }
    }
    search(0, n, pinned, &mut counts, &mut chosen, 0.0, &cost, &mut best);
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn costs(rows: &[[f32; 3]]) -> Costs {
        rows.iter().copied().collect()
    }

    #[test]
    fn formations_by_robots_ball_and_score() {
        let cfg = RolesConfig::default();
        use Role::*;
        assert_eq!(formation(&cfg, 1, 0.0, 0, 0).as_slice(), &[Attacker]);
        assert_eq!(formation(&cfg, 2, 0.0, 0, 0).as_slice(), &[Goalkeeper, Attacker]);
        assert_eq!(
            formation(&cfg, 5, 0.0, 0, 0).as_slice(),
            &[Goalkeeper, Defender, Attacker, Attacker, Attacker]
        );
        assert_eq!(
            formation(&cfg, 5, -0.8, 0, 0).as_slice(),
            &[Goalkeeper, Defender, Defender, Attacker, Attacker]
        );
        assert_eq!(
            formation(&cfg, 5, 0.0, 2, 0).as_slice(),
            &[Goalkeeper, Defender, Defender, Attacker, Attacker]
        );
        assert_eq!(
            formation(&cfg, 5, 0.3, -2, 0).as_slice(),
            &[Goalkeeper, Attacker, Attacker, Attacker, Attacker]
        );
        assert_eq!(formation(&cfg, 5, 0.0, 0, 4).as_slice(), formation(&cfg, 5, 0.0, 0, 0).as_slice());
        let crowd = RolesConfig { intruders_for_defender: Some(4), ..cfg };
        assert_eq!(
            formation(&crowd, 5, 0.0, 0, 4).as_slice(),
            &[Goalkeeper, Defender, Defender, Attacker, Attacker]
        );
        let fixed = RolesConfig { adaptive: false, ..cfg };
        assert_eq!(formation(&fixed, 5, -0.6, 3, 0).as_slice(), formation(&cfg, 5, 0.0, 0, 0).as_slice());
    }

    #[test]
    fn roles_go_to_the_quickest_with_hysteresis() {
        let cfg = RolesConfig::default();
        use Role::*;
        let f = formation(&cfg, 3, 0.0, 0, 0);
        // Robot 2 is nearest the goal, robot 0 nearest the ball.
        let c = costs(&[[3.0, 2.0, 0.5], [2.0, 1.0, 1.5], [0.5, 1.5, 2.5]]);
        let none = [None; 3];
        assert_eq!(assign(&cfg, &f, &c, &none, &none).as_slice(), &[Attacker, Defender, Goalkeeper]);
        // Slightly better for 0 and 1 to swap: they do not, within the margin.
        let c2 = costs(&[[3.0, 1.2, 1.1], [2.0, 1.0, 0.8], [0.5, 1.5, 2.5]]);
        let prev = [Some(Attacker), Some(Defender), Some(Goalkeeper)];
        assert_eq!(assign(&cfg, &f, &c2, &prev, &none).as_slice(), &[Attacker, Defender, Goalkeeper]);
        // Much better: they do.
        let c3 = costs(&[[3.0, 0.2, 2.5], [2.0, 2.0, 0.1], [0.5, 1.5, 2.5]]);
        assert_eq!(assign(&cfg, &f, &c3, &prev, &none).as_slice(), &[Defender, Attacker, Goalkeeper]);
        // A pinned goalkeeper keeps its role whatever the times.
        let pinned = [Some(Goalkeeper), None, None];
        assert_eq!(assign(&cfg, &f, &c, &none, &pinned)[0], Goalkeeper);
    }
}
