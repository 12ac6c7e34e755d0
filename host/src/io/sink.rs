//! Where a tick's commands go.

use proto::msg::CommandSet;

use super::radio::{CommandPacker, Packed};

/// Why a sink could not take a tick's commands.
#[derive(Debug, thiserror::Error)]
pub enum SinkError {
    /// The link is down (a radio unplugged, a socket closed); the next tick may succeed.
    #[error("command link {link}: {reason}")]
    Link {
        /// The link (a port, an address).
        link: String,
        /// Why.
        reason: String,
    },
}

/// What a sink did with one tick's commands.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SinkReport {
    /// Robots whose command could not be sent (non-finite numbers, or more robots than one
    /// frame addresses); their firmware holds its previous command until its failsafe.
    pub rejected: heapless::Vec<u8, { proto::msg::MAX_COMMANDS }>,
    /// Telemetry that came back from the robots since the last tick (a radio's; the latest of
    /// each robot).
    pub telemetry: heapless::Vec<proto::Telemetry, { proto::MAX_ROBOTS }>,
}

/// Something that takes one tick's commands: a radio, a simulator, a log.
pub trait CommandSink {
    /// Sends one tick's commands.
    ///
    /// # Errors
    /// The link failed; the error names it.
    fn send(&mut self, commands: &CommandSet) -> Result<SinkReport, SinkError>;
}

/// A sink that speaks our radio protocol: packs each tick into one proto command frame and
/// hands the bytes to `write`.
#[derive(Debug)]
pub struct ProtoSink<W> {
    packer: CommandPacker,
    write: W,
}

impl<W: FnMut(&[u8]) -> Result<(), SinkError>> ProtoSink<W> {
    /// A sink for team link `team_link_id` writing each frame's bytes with `write`.
    pub fn new(team_link_id: u8, write: W) -> Self {
        Self { packer: CommandPacker::new(team_link_id), write }
    }
}

impl<W: FnMut(&[u8]) -> Result<(), SinkError>> CommandSink for ProtoSink<W> {
    fn send(&mut self, commands: &CommandSet) -> Result<SinkReport, SinkError> {
        let Packed { bytes, rejected } = self.packer.pack(commands);
        (self.write)(&bytes)?;
        Ok(SinkReport { rejected, ..SinkReport::default() })
    }
}
