//! The one loop every run is an instance of: source → brain → sink.
//!
//! [`cycle`] is one turn of it for a frame in hand (the simulator gets its frames from its own
//! step); [`run`] pulls frames from a [`DetectionSource`] until it has no more. The brain stays
//! pure: the loop does the I/O around it.

use std::ops::ControlFlow;

use proto::msg::{DetectionFrame, GameState};

use crate::{
    brain::{Brain, TickOutput},
    io::{
        camera::SourceError,
        referee::GameSource,
        sink::{CommandSink, SinkError, SinkReport},
        source::DetectionSource,
    },
};

/// Why the loop stopped.
#[derive(Debug, thiserror::Error)]
pub enum LoopError {
    /// The detection source failed.
    #[error(transparent)]
    Source(#[from] SourceError),
    /// The command sink failed.
    #[error(transparent)]
    Sink(#[from] SinkError),
}

/// Everything one tick of the brain takes in. The brain is a pure function of its configuration
/// and the sequence of these: a log of them replays it exactly ([`crate::replay`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickInput {
    /// The detections (field frame).
    pub frame: DetectionFrame,
    /// When the frame reached the brain, s, on the frames' clock (`None`: the loop cannot say).
    pub received_s: Option<f64>,
    /// The game as the referee has it.
    pub game: GameState,
}

impl TickInput {
    /// The time of the tick, s: the frame's arrival, or its capture when that is unknown.
    pub fn t_s(&self) -> f64 {
        self.received_s.unwrap_or(self.frame.t_capture_s)
    }
}

/// One turn: the brain ticks on `frame`, which reached it at `received_s` (s, the frames'
/// clock; `None` when the loop cannot say, see [`Brain::tick_at`]), under `game`, and its
/// commands go to `sink`.
///
/// # Errors
/// The sink failed (the brain has ticked; its output is in [`Brain::output`]).
pub fn cycle<'b, K: CommandSink + ?Sized>(
    brain: &'b mut Brain,
    frame: &DetectionFrame,
    received_s: Option<f64>,
    game: &GameState,
    sink: &mut K,
) -> Result<(&'b TickOutput, SinkReport), SinkError> {
    let out = brain.tick_at(frame, game, received_s);
    let report = sink.send(&out.commands)?;
    Ok((brain.output(), report))
}

/// What a [`run`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunStats {
    /// Brain ticks (frames turned into commands).
    pub ticks: u64,
    /// Frames the source could not make into detections (skipped; the loop goes on).
    pub frames_refused: u64,
    /// Ticks whose commands the sink could not send: its link was down (the loop goes on).
    pub ticks_unsent: u64,
}

/// Runs `brain` on every frame of `source` under the state `game` says at each tick, its
/// commands into `sink`, until the source has no more frames; `each` sees every tick's input, the brain that has just ticked on
/// it (its output in [`Brain::output`]) and what the sink did with the commands (its report, or the link error), and stops the loop by returning
/// [`ControlFlow::Break`] (an operator's Ctrl-C). A frame the source cannot make into detections
/// ([`SourceError::Frame`]) is skipped and counted, as is a tick the sink's link could not
/// carry ([`SinkError::Link`]: a radio unplugged, which it retries): the brain runs on. Any
/// other failure of the source stops the loop.
///
/// # Errors
/// The source failed other than on one frame (a camera gone, a file unreadable).
pub fn run<S, G, K>(
    source: &mut S,
    brain: &mut Brain,
    game: &mut G,
    sink: &mut K,
    mut each: impl FnMut(&TickInput, &Brain, Result<&SinkReport, &SinkError>) -> ControlFlow<()>,
) -> Result<RunStats, LoopError>
where
    S: DetectionSource + ?Sized,
    G: GameSource + ?Sized,
    K: CommandSink + ?Sized,
{
    let mut stats = RunStats::default();
    loop {
        let frame = match source.next_detections() {
            Ok(Some(frame)) => frame,
            Ok(None) => return Ok(stats),
            Err(SourceError::Frame { .. }) => {
                stats.frames_refused += 1;
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        stats.ticks += 1;
        let input = TickInput { frame, received_s: None, game: game.game() };
        let flow = match cycle(brain, &frame, None, &input.game, sink) {
            Ok((_, report)) => each(&input, brain, Ok(&report)),
            Err(e @ SinkError::Link { .. }) => {
                stats.ticks_unsent += 1;
                each(&input, brain, Err(&e))
            }
        };
        if flow.is_break() {
            return Ok(stats);
        }
    }
}
