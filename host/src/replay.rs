//! Replay (issue 14): the brain run again on a match log's inputs, tick by tick, its commands
//! compared with the logged ones. The brain is a pure function of its configuration and its
//! inputs, so a log written by this build replays with no difference; the first difference
//! says where a changed brain (or a log that is not what the brain took in) parts from it.

use proto::msg::CommandSet;

use crate::{brain::Brain, io::log::LoggedMatch};

/// Where the replayed brain first parted from the log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Difference {
    /// The tick, from 0.
    pub tick: usize,
    /// Its time, s.
    pub t_s: f64,
    /// The commands in the log.
    pub logged: CommandSet,
    /// The commands the brain gives now.
    pub replayed: CommandSet,
}

/// What a replay found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayReport {
    /// Ticks replayed (up to and including the first difference).
    pub ticks: usize,
    /// The first tick whose commands differ, if any.
    pub first_difference: Option<Difference>,
}

/// Whether two command sets are the same commands at the same time (bit for bit in their
/// numbers; the unused entries are not compared).
pub fn same_commands(a: &CommandSet, b: &CommandSet) -> bool {
    a.t_s.to_bits() == b.t_s.to_bits()
        && a.commands().len() == b.commands().len()
        && a.commands().iter().zip(b.commands()).all(|(x, y)| {
            x.robot_id == y.robot_id
                && x.left_m_s.to_bits() == y.left_m_s.to_bits()
                && x.right_m_s.to_bits() == y.right_m_s.to_bits()
                && x.kick().map(f32::to_bits) == y.kick().map(f32::to_bits)
        })
}

/// Runs a brain configured as the log says on every logged tick, stopping at the first whose
/// commands differ from the logged ones; `each` is told of every tick replayed.
pub fn replay(log: &LoggedMatch, mut each: impl FnMut(usize)) -> ReplayReport {
    let mut brain = Brain::new(log.brain);
    for (tick, logged) in log.ticks.iter().enumerate() {
        let input = &logged.input;
        let replayed = brain.tick_at(&input.frame, &input.game, input.received_s).commands;
        each(tick);
        if !same_commands(&replayed, &logged.commands) {
            let first_difference =
                Some(Difference { tick, t_s: input.t_s(), logged: logged.commands, replayed });
            return ReplayReport { ticks: tick + 1, first_difference };
        }
    }
    ReplayReport { ticks: log.ticks.len(), first_difference: None }
}
