//! Reading the project's text files (camera and colour calibrations, scenarios, brain
//! configurations, tournament outputs) with a bound on their size. It lives here because
//! `camera` is the one std crate that both the simulator and the host build on.

use std::{io::Read, path::Path};

/// The most bytes any of those files may have: 1 MiB (the largest real one is a few KiB).
pub const MAX_TEXT_FILE_BYTES: u64 = 1 << 20;

/// Why a text file was refused; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum TextFileError {
    /// It cannot be opened or read.
    #[error("cannot read {path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// The system's reason.
        reason: String,
    },
    /// It is longer than [`MAX_TEXT_FILE_BYTES`].
    #[error("{path}: over {max} bytes: not a {what}")]
    TooLong {
        /// The file.
        path: String,
        /// The limit, bytes.
        max: u64,
        /// What it was to be.
        what: String,
    },
    /// It is not UTF-8 text.
    #[error("{path}: not UTF-8 text")]
    NotText {
        /// The file.
        path: String,
    },
}

/// Reads `path`, a `what` (for the message), as UTF-8 text of at most
/// [`MAX_TEXT_FILE_BYTES`], reading no further than one byte past the limit (a device such as
/// `/dev/zero`, which has no length to ask, is refused at once).
///
/// # Errors
/// [`TextFileError`], naming the file.
pub fn read(path: &Path, what: &str) -> Result<String, TextFileError> {
    let shown = path.display().to_string();
    let cannot = |e: std::io::Error| TextFileError::Read { path: shown.clone(), reason: e.to_string() };
    let file = std::fs::File::open(path).map_err(cannot)?;
    let mut bytes = Vec::new();
    file.take(MAX_TEXT_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > MAX_TEXT_FILE_BYTES {
        return Err(TextFileError::TooLong { path: shown, max: MAX_TEXT_FILE_BYTES, what: what.into() });
    }
    String::from_utf8(bytes).map_err(|_| TextFileError::NotText { path: shown })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_over_the_bound_or_not_text_or_missing_is_refused_by_name() {
        let dir = std::env::temp_dir().join(format!("cmunited-text-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let big = dir.join("big.toml");
        std::fs::write(&big, vec![b'#'; MAX_TEXT_FILE_BYTES as usize + 1]).expect("write");
        let e = read(&big, "calibration").expect_err("too long").to_string();
        assert!(e.contains("big.toml") && e.contains("over 1048576 bytes: not a calibration"), "{e}");
        let at_limit = dir.join("ok.toml");
        std::fs::write(&at_limit, vec![b'#'; MAX_TEXT_FILE_BYTES as usize]).expect("write");
        assert_eq!(read(&at_limit, "calibration").expect("at the limit").len(), MAX_TEXT_FILE_BYTES as usize);
        let binary = dir.join("bin.toml");
        std::fs::write(&binary, [0xff, 0xfe, 0x00]).expect("write");
        assert!(matches!(read(&binary, "x"), Err(TextFileError::NotText { .. })));
        assert!(matches!(read(&dir.join("none.toml"), "x"), Err(TextFileError::Read { .. })));
        // No length to ask: still refused at once.
        if Path::new("/dev/zero").exists() {
            assert!(matches!(read(Path::new("/dev/zero"), "x"), Err(TextFileError::TooLong { .. })));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
