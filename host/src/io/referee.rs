//! Where the game state comes from: the referee.
//!
//! The brain takes a [`GameState`] with every tick (halt, stop, kickoff, running; the score; the
//! side each team attacks). A [`GameSource`] gives it. The simulator's referee is one (it hands
//! its state to [`crate::runtime::cycle`] itself); on the real field it is one of:
//!
//! - a fixed state ([`GameState`] is a `GameSource` of itself): play runs throughout, for a
//!   field without a referee (`match --referee none`);
//! - [`Operator`]: calls typed by a person at the field side, a line each ([`Call`]:
//!   `halt`, `stop`, `kickoff yellow`, `run`, `goal blue`), on standard input
//!   (`match --referee operator`), or published on the process bus by `node referee`;
//! - [`BusGame`]: the state on the process bus's `game` service (`node brain --referee bus`).
//!
//! Later, the leagues' referees (the SSL game controller, VSSReferee) are more of them.

use std::{
    io::BufRead,
    sync::mpsc::{Receiver, TryRecvError, channel},
};

use proto::msg::{GameCommand, GameState, TeamColor};
use serde::{Deserialize, Serialize};

use super::bus::{Bus, BusError, Subscriber};

/// Something that says the state of the game.
pub trait GameSource {
    /// The state for the tick about to run: the newest the referee has said.
    fn game(&mut self) -> GameState;
}

/// A fixed state: the game never changes.
impl GameSource for GameState {
    fn game(&mut self) -> GameState {
        *self
    }
}

/// Which referee a real-field loop takes its game state from (`--referee`, `match.referee`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum RefereeKind {
    /// None: play runs from the first frame to the last.
    #[default]
    None,
    /// An operator's calls, a line each on standard input; the game starts halted.
    Operator,
    /// The process bus's `game` service (what `node referee` publishes); halted until a state
    /// arrives.
    Bus,
    /// The SSL game controller's `Referee` messages (`--referee-addr`); halted until the first.
    Ssl,
}

/// One call of the operator's referee, as typed: a word, and a team where the call needs one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// `halt`: every robot stands still.
    Halt,
    /// `stop`: robots may move but keep off the ball.
    Stop,
    /// `kickoff yellow|blue`: a kickoff for that team (its robots take their places; the
    /// kick is taken at `run`).
    Kickoff(TeamColor),
    /// `run` (or `go`, `start`): normal play.
    Run,
    /// `goal yellow|blue`: a goal for that team (the score; play stops).
    Goal(TeamColor),
}

/// A line that is no [`Call`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CallError {
    /// The first word is no call.
    #[error("`{0}` is no referee call (halt, stop, kickoff yellow|blue, run, goal yellow|blue)")]
    Unknown(String),
    /// The call needs a team, and the line names none (or another word).
    #[error("`{call}` needs a team, yellow or blue, not `{got}`")]
    Team {
        /// The call.
        call: String,
        /// What the line gave instead of a team.
        got: String,
    },
    /// Words after a whole call.
    #[error("`{0}`: more words than the call takes")]
    Trailing(String),
}

impl std::str::FromStr for Call {
    type Err = CallError;

    /// A call from its line: words separated by white space, in any case.
    fn from_str(line: &str) -> Result<Self, CallError> {
        let lower = line.trim().to_ascii_lowercase();
        let mut words = lower.split_whitespace();
        let word = words.next().unwrap_or("");
        let mut team = || match words.next() {
            Some("yellow" | "y") => Ok(TeamColor::Yellow),
            Some("blue" | "b") => Ok(TeamColor::Blue),
            other => Err(CallError::Team { call: word.to_owned(), got: other.unwrap_or("").to_owned() }),
        };
        let call = match word {
            "halt" => Call::Halt,
            "stop" => Call::Stop,
            "kickoff" => Call::Kickoff(team()?),
            "run" | "go" | "start" => Call::Run,
            "goal" => Call::Goal(team()?),
            other => return Err(CallError::Unknown(other.to_owned())),
        };
        match words.next() {
            Some(_) => Err(CallError::Trailing(line.trim().to_owned())),
            None => Ok(call),
        }
    }
}

impl Call {
    /// The state after this call in `state`. The score and the sides are kept; a kickoff names
    /// its team, and a run after it starts that team's kickoff (running for it, as the game
    /// controller's NORMAL_START: the other team keeps off until the ball is in play); other
    /// calls clear it.
    pub fn apply(self, state: GameState) -> GameState {
        let (command, team) = match self {
            Self::Halt => (GameCommand::Halt, None),
            Self::Stop => (GameCommand::Stop, None),
            Self::Kickoff(team) => (GameCommand::Kickoff, Some(team)),
            Self::Run => (GameCommand::Running, state.taken_by()),
            Self::Goal(_) => (GameCommand::Stop, None),
        };
        let mut next = GameState { command: command as u8, for_team: 0, ..state };
        if let Some(team) = team {
            next = next.for_team(team);
        }
        match self {
            Self::Goal(TeamColor::Yellow) => next.goals_yellow = next.goals_yellow.saturating_add(1),
            Self::Goal(TeamColor::Blue) => next.goals_blue = next.goals_blue.saturating_add(1),
            _ => {}
        }
        next
    }
}

/// The operator's referee: calls come as lines (a person typing at the field side), are
/// taken in order at the next tick, and the state is the last call's. A line that is no call
/// is refused with a warning that names it, and the state stays as it was.
#[derive(Debug)]
pub struct Operator {
    state: GameState,
    lines: Receiver<String>,
    /// The lines have ended (the input closed): the last state holds.
    ended: bool,
}

impl Operator {
    /// An operator whose calls come over `lines`, the game in `start` until the first.
    pub fn new(start: GameState, lines: Receiver<String>) -> Self {
        Self { state: start, lines, ended: false }
    }

    /// An operator typing on standard input (a thread reads it), the game halted until the
    /// first call. The calls are told on standard error.
    pub fn stdin(sides: GameState) -> Self {
        Self::reading(std::io::BufReader::new(std::io::stdin()), sides)
    }

    /// An operator whose calls are the lines of `input` (read on a thread of its own), the
    /// game halted until the first.
    pub fn reading(input: impl BufRead + Send + 'static, sides: GameState) -> Self {
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            for line in input.lines() {
                let Ok(line) = line else { break };
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        tracing::info!(
            "referee: halted; calls, a line each: halt, stop, kickoff yellow|blue, run, goal yellow|blue"
        );
        Self::new(Call::Halt.apply(sides), rx)
    }

    /// The state now, after every call that has come.
    pub fn state(&self) -> GameState {
        self.state
    }

    /// Whether the calls have ended (their input closed).
    pub fn ended(&self) -> bool {
        self.ended
    }
}

impl GameSource for Operator {
    fn game(&mut self) -> GameState {
        while !self.ended {
            match self.lines.try_recv() {
                Ok(line) => {
                    if line.trim().is_empty() {
                        continue;
                    }
                    match line.parse::<Call>() {
                        Ok(call) => {
                            self.state = call.apply(self.state);
                            tracing::info!("referee: {call:?}");
                        }
                        Err(e) => tracing::warn!("referee: {e}; the game stays as it was"),
                    }
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    tracing::info!("referee: the calls ended; the game stays {:?}", self.state.command());
                    self.ended = true;
                }
            }
        }
        self.state
    }
}

/// The game state on the process bus (published by `node referee`), halted until one comes.
/// The sides are the brain's own (its `--side`): the operator's calls say what the game is and
/// the score, not which goal is whose.
#[derive(Debug)]
pub struct BusGame {
    state: GameState,
    states: Subscriber<GameState>,
}

impl BusGame {
    /// The game on `bus`, halted until a state is published, the sides always those of `sides`.
    ///
    /// # Errors
    /// The bus's `game` service cannot be opened.
    pub fn new(bus: &Bus, sides: GameState) -> Result<Self, BusError> {
        Ok(Self { state: Call::Halt.apply(sides), states: bus.subscriber()? })
    }
}

impl GameSource for BusGame {
    fn game(&mut self) -> GameState {
        loop {
            match self.states.receive() {
                Ok(Some(state)) => {
                    self.state = GameState { yellow_attacks: self.state.yellow_attacks, ..state };
                }
                Ok(None) => break,
                Err(e) => {
                    tracing::warn!("referee: {e}");
                    break;
                }
            }
        }
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calls_are_read_in_any_case_and_a_bad_line_names_what_is_wrong() {
        assert_eq!("halt".parse(), Ok(Call::Halt));
        assert_eq!("  Kickoff BLUE ".parse(), Ok(Call::Kickoff(TeamColor::Blue)));
        assert_eq!("go".parse(), Ok(Call::Run));
        assert_eq!("goal y".parse(), Ok(Call::Goal(TeamColor::Yellow)));
        assert_eq!("hlat".parse::<Call>(), Err(CallError::Unknown("hlat".into())));
        assert_eq!(
            "kickoff red".parse::<Call>(),
            Err(CallError::Team { call: "kickoff".into(), got: "red".into() })
        );
        assert_eq!("goal".parse::<Call>(), Err(CallError::Team { call: "goal".into(), got: String::new() }));
        assert_eq!("halt now".parse::<Call>(), Err(CallError::Trailing("halt now".into())));
        assert!(CallError::Unknown("hlat".into()).to_string().contains("`hlat`"));
    }

    #[test]
    fn a_call_keeps_the_sides_and_the_score_and_a_goal_counts_for_its_team() {
        let sides = GameState::new(GameCommand::Running, -1.0);
        let k = Call::Kickoff(TeamColor::Blue).apply(sides);
        assert_eq!(k.command(), Ok(GameCommand::Kickoff));
        assert_eq!(k.restart_team(), Some(TeamColor::Blue));
        assert_eq!(k.yellow_attacks, -1);
        let run = Call::Run.apply(k);
        assert_eq!((run.command(), run.restart_team()), (Ok(GameCommand::Running), Some(TeamColor::Blue)));
        assert_eq!(Call::Run.apply(run).restart_team(), Some(TeamColor::Blue), "run again: kept");
        assert_eq!(Call::Run.apply(Call::Stop.apply(run)).restart_team(), None, "after a stop: nobody's");
        let g = Call::Goal(TeamColor::Blue)
            .apply(Call::Goal(TeamColor::Yellow).apply(Call::Goal(TeamColor::Blue).apply(run)));
        assert_eq!((g.goals_yellow, g.goals_blue, g.command()), (1, 2, Ok(GameCommand::Stop)));
        assert_eq!(Call::Halt.apply(g).goals_blue, 2);
    }

    #[test]
    fn the_operator_starts_halted_takes_calls_in_order_and_keeps_its_state_through_a_bad_line() {
        let sides = GameState::new(GameCommand::Running, 1.0);
        let input = std::io::Cursor::new("kickoff yellow\n\nrun\nhlat\n");
        let mut op = Operator::reading(input, sides);
        // Before the thread has read anything the game is halted; once it has read all, the
        // last call holds, the bad line changing nothing.
        let first = op.state();
        assert_eq!(first.command(), Ok(GameCommand::Halt));
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
        while !op.ended() && std::time::Instant::now() < deadline {
            op.game();
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        assert!(op.ended(), "the input's end was not seen");
        assert_eq!(op.game().command(), Ok(GameCommand::Running));
        assert_eq!(op.game().yellow_attacks, 1);
    }

    #[test]
    fn calls_between_ticks_are_taken_at_the_next_tick_in_order() {
        let (tx, rx) = channel();
        let mut op = Operator::new(GameState::RUNNING, rx);
        assert_eq!(op.game().command(), Ok(GameCommand::Running));
        tx.send("stop".into()).expect("open");
        tx.send("halt".into()).expect("open");
        assert_eq!(op.game().command(), Ok(GameCommand::Halt));
        tx.send("goal blue".into()).expect("open");
        let g = op.game();
        assert_eq!((g.command(), g.goals_blue), (Ok(GameCommand::Stop), 1));
        assert!(!op.ended());
        drop(tx);
        assert_eq!(op.game(), g);
        assert!(op.ended());
    }
}
