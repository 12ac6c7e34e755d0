//! COBS framing with a `0x00` delimiter, the CRC-16 of every frame, and a streaming decoder.
//!
//! On the wire every frame is `COBS(payload) 0x00`. COBS removes every zero from the payload,
//! so a zero always ends a frame: a receiver that starts in the middle of a frame, or that
//! sees garbage, is back in step at the next zero.

/// The CRC of every frame: CRC-16/IBM-3740 (CCITT polynomial 0x1021, initial value 0xFFFF, no
/// reflection). Its Hamming distance of 4 at these lengths catches every error of up to three
/// flipped bits and every burst of up to 16.
pub const CRC: crc::Crc<u16> = crc::Crc::<u16>::new(&crc::CRC_16_IBM_3740);

/// The CRC-16 of `bytes` (see [`CRC`]).
pub fn crc16(bytes: &[u8]) -> u16 {
    CRC.checksum(bytes)
}

/// Bytes that `payload_len` payload bytes take on the wire, delimiter included.
pub const fn wire_len(payload_len: usize) -> usize {
    cobs::max_encoding_length(payload_len) + 1
}

/// Writes `COBS(payload) 0x00` into `out` and returns the bytes written.
///
/// # Errors
/// [`FramingError::Overflow`] when `out` is shorter than [`wire_len`]`(payload.len())`.
pub fn encode(payload: &[u8], out: &mut [u8]) -> Result<usize, FramingError> {
    if out.len() < wire_len(payload.len()) {
        return Err(FramingError::Overflow);
    }
    let n = cobs::encode(payload, out);
    out[n] = 0;
    Ok(n + 1)
}

/// Why the framing layer dropped a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum FramingError {
    /// More bytes came before the delimiter than the decoder's buffer holds.
    #[error("frame longer than the receive buffer")]
    Overflow,
    /// The bytes between two delimiters are not a valid COBS encoding.
    #[error("invalid COBS encoding")]
    BadCobs,
}

/// A streaming frame decoder with a buffer of `N` encoded bytes.
///
/// Feed it bytes as they come, one at a time ([`push`](Self::push), as from a UART interrupt)
/// or in chunks of any size ([`feed`](Self::feed)); it yields each payload when its delimiter
/// arrives. An over-long frame is dropped whole and reported once, at its delimiter; empty
/// frames (two delimiters in a row) are skipped silently. It never panics.
#[derive(Debug, Clone)]
pub struct FrameDecoder<const N: usize> {
    buf: [u8; N],
    len: usize,
    overflowed: bool,
}

impl<const N: usize> Default for FrameDecoder<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> FrameDecoder<N> {
    /// An empty decoder.
    pub const fn new() -> Self {
        Self { buf: [0; N], len: 0, overflowed: false }
    }

    /// Takes one byte. Returns the decoded payload, or why it was dropped, when `byte` is a
    /// delimiter that ends a non-empty frame; `None` otherwise.
    pub fn push(&mut self, byte: u8) -> Option<Result<&[u8], FramingError>> {
        if byte != 0 {
            if self.len < N {
                self.buf[self.len] = byte;
                self.len += 1;
            } else {
                self.overflowed = true;
            }
            return None;
        }
        let len = core::mem::take(&mut self.len);
        if core::mem::take(&mut self.overflowed) {
            return Some(Err(FramingError::Overflow));
        }
        if len == 0 {
            return None;
        }
        match cobs::decode_in_place(&mut self.buf[..len]) {
            Ok(n) => Some(Ok(&self.buf[..n])),
            Err(_) => Some(Err(FramingError::BadCobs)),
        }
    }

    /// Takes a chunk of bytes and calls `on_frame` for every frame that ends in it, in order.
    /// A frame may start in one chunk and end in a later one.
    pub fn feed(&mut self, chunk: &[u8], mut on_frame: impl FnMut(Result<&[u8], FramingError>)) {
        for &b in chunk {
            if let Some(frame) = self.push(b) {
                on_frame(frame);
            }
        }
    }

    /// Drops a partly received frame.
    pub fn reset(&mut self) {
        self.len = 0;
        self.overflowed = false;
    }
}
