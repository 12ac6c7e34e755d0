use crate::framing::FramingError;

/// Why a frame was rejected. A rejected frame changes nothing on the receiving side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum Error {
    /// The COBS layer could not produce a payload.
    #[error("framing: {0}")]
    Framing(#[from] FramingError),
    /// The payload is shorter or longer than its header says it must be.
    #[error("bad length: {len} bytes, expected {expected}")]
    BadLength {
        /// Bytes received.
        len: usize,
        /// Bytes the header (or the smallest frame) calls for.
        expected: usize,
    },
    /// The version byte is not [`crate::VERSION`].
    #[error("unknown format version {0}")]
    UnknownVersion(u8),
    /// The CRC-16 over the frame does not match the one it carries.
    #[error("bad CRC: computed {computed:#06x}, frame carries {carried:#06x}")]
    BadCrc {
        /// CRC computed over the received bytes.
        computed: u16,
        /// CRC found in the last two bytes.
        carried: u16,
    },
    /// The kind byte is not the kind this decoder reads.
    #[error("unexpected frame kind {0:#04x}")]
    WrongKind(u8),
    /// The frame is for another team (another link id).
    #[error("frame for team {found}, this link is team {expected}")]
    WrongTeam {
        /// The team this receiver belongs to.
        expected: u8,
        /// The team in the frame.
        found: u8,
    },
    /// More robot records than [`crate::MAX_ROBOTS`].
    #[error("{0} robot records, at most {max} allowed", max = crate::MAX_ROBOTS)]
    TooManyRecords(u8),
    /// Two records address the same robot.
    #[error("robot {0} addressed twice in one frame")]
    DuplicateRobot(u8),
    /// A reserved flag bit is set.
    #[error("reserved flag bits set: {0:#04x}")]
    ReservedFlags(u8),
}
