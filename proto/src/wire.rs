//! Header and CRC helpers shared by the frame kinds.

use crate::{Error, FrameKind, VERSION, framing::crc16};

/// Bytes before the kind-specific body: version, kind, team.
pub(crate) const HEADER_LEN: usize = 3;
/// Bytes of the trailing CRC-16.
pub(crate) const CRC_LEN: usize = 2;

/// Writes the header at the start of `out`.
pub(crate) fn put_header(out: &mut [u8], kind: FrameKind, team: u8) {
    out[0] = VERSION;
    out[1] = kind as u8;
    out[2] = team;
}

/// Appends the CRC of `out[..len]` at `out[len..len + 2]` and returns the frame length.
pub(crate) fn seal(out: &mut [u8], len: usize) -> usize {
    let crc = crc16(&out[..len]);
    out[len..len + CRC_LEN].copy_from_slice(&crc.to_le_bytes());
    len + CRC_LEN
}

/// Checks version, minimum length, CRC and kind, in that order, and returns the body between
/// the header and the CRC together with the team byte.
pub(crate) fn open(bytes: &[u8], kind: FrameKind, min_len: usize) -> Result<(u8, &[u8]), Error> {
    if let Some(&v) = bytes.first()
        && v != VERSION
    {
        return Err(Error::UnknownVersion(v));
    }
    if bytes.len() < min_len {
        return Err(Error::BadLength { len: bytes.len(), expected: min_len });
    }
    let (covered, tail) = bytes.split_at(bytes.len() - CRC_LEN);
    let carried = u16::from_le_bytes([tail[0], tail[1]]);
    let computed = crc16(covered);
    if computed != carried {
        return Err(Error::BadCrc { computed, carried });
    }
    if covered[1] != kind as u8 {
        return Err(Error::WrongKind(covered[1]));
    }
    Ok((covered[2], &covered[HEADER_LEN..]))
}

/// Rejects a frame whose team is not `expected`.
pub(crate) fn check_team(found: u8, expected: u8) -> Result<(), Error> {
    if found == expected { Ok(()) } else { Err(Error::WrongTeam { expected, found }) }
}
