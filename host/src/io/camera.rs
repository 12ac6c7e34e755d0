//! Camera sources behind one trait: a V4L2 camera for real matches, a reader of recorded raw
//! frame files (and its writer), and the simulator's rendered frames (in `sim_run`).

use std::{
    fs::File,
    io::{BufReader, BufWriter, Read, Write},
    path::{Path, PathBuf},
    time::Instant,
};

use crate::vision::{OwnedFrame, PixelFormat};

/// Why a camera source could not give a frame.
#[derive(Debug, thiserror::Error)]
pub enum SourceError {
    /// The camera device could not be opened or set up.
    #[error("camera {device}: {reason}")]
    Device {
        /// The device path.
        device: PathBuf,
        /// Why.
        reason: String,
    },
    /// Capturing a frame failed.
    #[error("camera {device}: capture failed: {reason}")]
    Capture {
        /// The device path.
        device: PathBuf,
        /// Why.
        reason: String,
    },
    /// A frame could not be made into detections (wrong size for the calibration, a bad
    /// timestamp).
    #[error("frame refused: {reason}")]
    Frame {
        /// Why.
        reason: String,
    },
    /// A recorded frame file could not be read.
    #[error("frame file {path}: {reason}")]
    File {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// Something that gives camera frames.
pub trait FrameSource {
    /// The next frame: `Ok(None)` when there is none (yet, or any more).
    ///
    /// # Errors
    /// The source failed; the error names it.
    fn next_frame(&mut self) -> Result<Option<OwnedFrame>, SourceError>;
}

/// A boxed source is one (a camera chosen at run time: a device or a file).
impl<F: FrameSource + ?Sized> FrameSource for Box<F> {
    fn next_frame(&mut self) -> Result<Option<OwnedFrame>, SourceError> {
        (**self).next_frame()
    }
}

/// Magic bytes opening every record of a raw frame file.
const MAGIC: [u8; 4] = *b"CMUF";

/// Largest width or height a recorded frame may state, px: past any camera on a small-size
/// field (a 4096 × 4096 RGB frame is 48 MiB), so that a damaged header cannot ask for gigabytes.
pub const MAX_FRAME_SIDE_PX: u32 = 4096;

fn format_code(f: PixelFormat) -> u8 {
    match f {
        PixelFormat::Yuyv => 1,
        PixelFormat::Rgb24 => 2,
    }
}

/// Writes frames to a raw frame file: per frame, `CMUF`, format (u8: 1 YUYV, 2 RGB24), width
/// and height (u16 LE), capture time (f64 LE, s), byte count (u32 LE), then the bytes.
#[derive(Debug)]
pub struct FrameWriter {
    out: BufWriter<File>,
}

impl FrameWriter {
    /// Creates (or truncates) `path`.
    ///
    /// # Errors
    /// The file cannot be created.
    pub fn create(path: &Path) -> Result<Self, SourceError> {
        let f =
            File::create(path).map_err(|e| SourceError::File { path: path.into(), reason: e.to_string() })?;
        Ok(Self { out: BufWriter::new(f) })
    }

    /// Appends one frame.
    ///
    /// # Errors
    /// A write failed, or the frame is larger than the format allows.
    pub fn write(&mut self, frame: &OwnedFrame) -> std::io::Result<()> {
        let too_big = || std::io::Error::other("frame too large for the raw format");
        let w = u16::try_from(frame.width).map_err(|_| too_big())?;
        let h = u16::try_from(frame.height).map_err(|_| too_big())?;
        let n = u32::try_from(frame.data.len()).map_err(|_| too_big())?;
        self.out.write_all(&MAGIC)?;
        self.out.write_all(&[format_code(frame.format)])?;
        self.out.write_all(&w.to_le_bytes())?;
        self.out.write_all(&h.to_le_bytes())?;
        self.out.write_all(&frame.t_capture_s.to_le_bytes())?;
        self.out.write_all(&n.to_le_bytes())?;
        self.out.write_all(&frame.data)
    }

    /// Flushes the file.
    ///
    /// # Errors
    /// The flush failed.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.out.flush()
    }

    /// Sends the frames written so far on (to a pipe's reader, say).
    ///
    /// # Errors
    /// The flush failed.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// Reads a raw frame file written by [`FrameWriter`].
#[derive(Debug)]
pub struct RecordedFrames {
    path: PathBuf,
    input: BufReader<File>,
    index: u64,
}

impl RecordedFrames {
    /// Opens `path`.
    ///
    /// # Errors
    /// The file cannot be opened.
    pub fn open(path: &Path) -> Result<Self, SourceError> {
        let f =
            File::open(path).map_err(|e| SourceError::File { path: path.into(), reason: e.to_string() })?;
        Ok(Self { path: path.into(), input: BufReader::new(f), index: 0 })
    }

    fn fail(&self, reason: impl Into<String>) -> SourceError {
        SourceError::File {
            path: self.path.clone(),
            reason: format!("frame {}: {}", self.index, reason.into()),
        }
    }
}

impl FrameSource for RecordedFrames {
    fn next_frame(&mut self) -> Result<Option<OwnedFrame>, SourceError> {
        let mut head = [0u8; 21];
        let mut got = 0;
        while got < head.len() {
            match self.input.read(&mut head[got..]) {
                Ok(0) if got == 0 => return Ok(None),
                Ok(0) => return Err(self.fail("the file ends inside a frame header")),
                Ok(n) => got += n,
                Err(e) => return Err(self.fail(e.to_string())),
            }
        }
        if head[..4] != MAGIC {
            return Err(self.fail("not a frame record (bad magic)"));
        }
        let format = match head[4] {
            1 => PixelFormat::Yuyv,
            2 => PixelFormat::Rgb24,
            other => return Err(self.fail(format!("unknown pixel format {other}"))),
        };
        let width = u32::from(u16::from_le_bytes([head[5], head[6]]));
        let height = u32::from(u16::from_le_bytes([head[7], head[8]]));
        if width > MAX_FRAME_SIDE_PX || height > MAX_FRAME_SIDE_PX {
            return Err(self.fail(format!(
                "{width}x{height} px is larger than any camera ({MAX_FRAME_SIDE_PX} px a side at most)"
            )));
        }
        let mut t = [0u8; 8];
        t.copy_from_slice(&head[9..17]);
        let t_capture_s = f64::from_le_bytes(t);
        if !t_capture_s.is_finite() {
            return Err(self.fail(format!("capture time {t_capture_s} s is not a finite number")));
        }
        let n = u32::from_le_bytes([head[17], head[18], head[19], head[20]]) as usize;
        let expected = width as usize * height as usize * format.bytes_per_pixel();
        if n != expected {
            return Err(self.fail(format!("{n} bytes for a {width}x{height} {format:?} frame of {expected}")));
        }
        let mut data = vec![0; n];
        self.input.read_exact(&mut data).map_err(|_| self.fail("the file ends inside the frame's pixels"))?;
        self.index += 1;
        Ok(Some(OwnedFrame { format, width, height, data, t_capture_s }))
    }
}

/// A V4L2 camera (a USB webcam or an industrial camera with a V4L2 driver), capturing YUYV.
pub struct V4l2Camera {
    device: PathBuf,
    stream: linuxvideo::stream::ReadStream,
    width: u32,
    height: u32,
    started: Instant,
}

impl core::fmt::Debug for V4l2Camera {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("V4l2Camera")
            .field("device", &self.device)
            .field("size", &(self.width, self.height))
            .finish()
    }
}

impl V4l2Camera {
    /// Opens `device` (e.g. `/dev/video0`) for YUYV capture at `width` × `height`.
    ///
    /// # Errors
    /// No such device, not a capture device, or it will not give YUYV at that size; the
    /// error names the device.
    pub fn open(device: &Path, width: u32, height: u32) -> Result<Self, SourceError> {
        let fail = |reason: String| SourceError::Device { device: device.into(), reason };
        let dev = linuxvideo::Device::open(device).map_err(|e| fail(e.to_string()))?;
        let want = linuxvideo::format::PixFormat::new(width, height, linuxvideo::format::PixelFormat::YUYV);
        let capture = dev.video_capture(want).map_err(|e| fail(format!("cannot capture: {e}")))?;
        let got = capture.format();
        if got.pixel_format() != linuxvideo::format::PixelFormat::YUYV
            || got.width() != width
            || got.height() != height
        {
            return Err(fail(format!(
                "offers {}x{} {:?}, not {width}x{height} YUYV",
                got.width(),
                got.height(),
                got.pixel_format()
            )));
        }
        let stream = capture.into_stream().map_err(|e| fail(format!("cannot stream: {e}")))?;
        Ok(Self { device: device.into(), stream, width, height, started: Instant::now() })
    }
}

impl FrameSource for V4l2Camera {
    fn next_frame(&mut self) -> Result<Option<OwnedFrame>, SourceError> {
        let (w, h) = (self.width, self.height);
        let t_capture_s = self.started.elapsed().as_secs_f64();
        let data = self
            .stream
            .dequeue(|buf| yuyv_frame(&buf, w, h).map_err(std::io::Error::other))
            .map_err(|e| SourceError::Capture { device: self.device.clone(), reason: e.to_string() })?;
        Ok(Some(OwnedFrame { format: PixelFormat::Yuyv, width: w, height: h, data, t_capture_s }))
    }
}

/// A `w` × `h` YUYV frame's bytes from a driver's buffer, which may be longer (padding) but
/// must not be shorter (a driver that hands back a short buffer is refused, not trusted).
fn yuyv_frame(buf: &[u8], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let n = w as usize * h as usize * 2;
    buf.get(..n)
        .map(<[u8]>::to_vec)
        .ok_or_else(|| format!("the driver gave {} bytes for a {w}x{h} YUYV frame of {n}", buf.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("cmunited-{}-{name}", std::process::id()))
    }

    #[test]
    fn recorded_frames_round_trip() {
        let path = temp("frames.raw");
        let frames: Vec<OwnedFrame> = (0..3u8)
            .map(|i| OwnedFrame {
                format: PixelFormat::Yuyv,
                width: 4,
                height: 2,
                data: vec![i; 16],
                t_capture_s: f64::from(i) / 60.0,
            })
            .chain([OwnedFrame {
                format: PixelFormat::Rgb24,
                width: 2,
                height: 1,
                data: vec![1, 2, 3, 4, 5, 6],
                t_capture_s: 1.0,
            }])
            .collect();
        let mut w = FrameWriter::create(&path).expect("create");
        for f in &frames {
            w.write(f).expect("write");
        }
        w.finish().expect("flush");
        let mut r = RecordedFrames::open(&path).expect("open");
        for f in &frames {
            assert_eq!(r.next_frame().expect("read").as_ref(), Some(f));
        }
        assert_eq!(r.next_frame().expect("end"), None);
        let _ = std::fs::remove_file(path);
    }

    #[test]
    fn a_damaged_file_is_an_error_that_names_it() {
        let path = temp("damaged.raw");
        let f = OwnedFrame {
            format: PixelFormat::Yuyv,
            width: 4,
            height: 2,
            data: vec![7; 16],
            t_capture_s: 0.0,
        };
        let mut w = FrameWriter::create(&path).expect("create");
        w.write(&f).expect("write");
        w.finish().expect("flush");
        let mut bytes = std::fs::read(&path).expect("read");
        bytes.truncate(bytes.len() - 3);
        std::fs::write(&path, &bytes).expect("write");
        let e = RecordedFrames::open(&path).expect("open").next_frame().expect_err("truncated");
        assert!(e.to_string().contains("damaged.raw") && e.to_string().contains("pixels"), "{e}");
        std::fs::write(&path, b"JUNKJUNKJUNKJUNKJUNKJUNK").expect("write");
        let e = RecordedFrames::open(&path).expect("open").next_frame().expect_err("junk");
        assert!(e.to_string().contains("magic"), "{e}");
        let _ = std::fs::remove_file(&path);
        let e = RecordedFrames::open(&path).expect_err("missing");
        assert!(e.to_string().contains("damaged.raw"), "{e}");
    }

    #[test]
    fn a_short_driver_buffer_is_an_error_not_a_panic() {
        assert_eq!(yuyv_frame(&[1; 20], 2, 4), Ok(vec![1; 16]));
        let e = yuyv_frame(&[0; 15], 2, 4).expect_err("short");
        assert!(e.contains("15 bytes") && e.contains("16"), "{e}");
    }

    fn header(width: u16, height: u16, t: f64, n: u32) -> Vec<u8> {
        let mut b = MAGIC.to_vec();
        b.push(1);
        b.extend(width.to_le_bytes());
        b.extend(height.to_le_bytes());
        b.extend(t.to_le_bytes());
        b.extend(n.to_le_bytes());
        b
    }

    #[test]
    fn a_header_that_asks_for_gigabytes_is_refused() {
        let path = temp("huge.raw");
        // 65535 x 32767 YUYV is 4 GiB, and the byte count matches it, so only the bound stops
        // the reader from asking for that much.
        let n = 65_535u32 * 32_767 * 2;
        std::fs::write(&path, header(u16::MAX, 32_767, 0.0, n)).expect("write");
        let e = RecordedFrames::open(&path).expect("open").next_frame().expect_err("huge");
        let e = e.to_string();
        assert!(e.contains("huge.raw") && e.contains("larger than any camera"), "{e}");
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn a_non_finite_capture_time_is_refused() {
        let path = temp("nan.raw");
        for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut bytes = header(2, 1, t, 4);
            bytes.extend([0; 4]);
            std::fs::write(&path, &bytes).expect("write");
            let e = RecordedFrames::open(&path).expect("open").next_frame().expect_err("bad time");
            assert!(e.to_string().contains("capture time") && e.to_string().contains("nan.raw"), "{e}");
        }
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn a_missing_camera_is_named() {
        let e = V4l2Camera::open(Path::new("/dev/video-none-here"), 640, 480).expect_err("no camera");
        assert!(e.to_string().contains("/dev/video-none-here"), "{e}");
    }
}
