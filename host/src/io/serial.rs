//! The serial radio (issue 14): each tick's commands packed into one proto command frame and
//! written to a serial port (the radio's USB dongle), and the robots' telemetry frames read back
//! from it. A port that fails (a dongle unplugged) is closed and opened again with back-off
//! while the brain runs on: a tick while it is down is reported as a link error, not queued (a
//! late command is a wrong one), and frames flow again as soon as the port is back.
//!
//! `serialport` is built without its default features (no libudev): ports are opened by path
//! (`/dev/ttyUSB0`, or a stable `/dev/serial/by-id/...` link).

use std::{
    io::{Read, Write},
    time::{Duration, Instant},
};

use proto::{FrameDecoder, Telemetry, msg::CommandSet, uplink};
use serialport::{SerialPort, TTYPort};

use super::{
    radio::{CommandPacker, Packed},
    sink::{CommandSink, SinkError, SinkReport},
};

/// Where the radio is and how it is driven.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SerialConfig {
    /// The port's path.
    pub port: String,
    /// Baud rate, bit/s.
    pub baud: u32,
    /// The team's radio link id (the robots' firmware listens to one).
    pub link: u8,
    /// After a failure the port is tried again this long after, s …
    pub retry_first_s: f64,
    /// … doubling at each failed try up to this, s.
    pub retry_max_s: f64,
    /// Every this many frames one robot, in turn, is asked for telemetry (0: never): at 60
    /// frames a second, 6 asks ten a second, each of five robots twice.
    pub telemetry_every: u16,
    /// A robot whose battery reads below this is warned of, mV (0: never); once, until it
    /// reads [`LOW_BATTERY_HYSTERESIS_MV`] above it again (a pack swapped). The default,
    /// 6,800 mV, is a 2S lithium pack at 3.4 V a cell.
    pub low_battery_mv: u16,
}

/// How far above `low_battery_mv` a robot's battery must read again before another warning, mV.
pub const LOW_BATTERY_HYSTERESIS_MV: u16 = 200;

impl Default for SerialConfig {
    fn default() -> Self {
        Self {
            port: "/dev/ttyUSB0".into(),
            baud: 115_200,
            link: 0,
            retry_first_s: 0.05,
            retry_max_s: 2.0,
            telemetry_every: 6,
            low_battery_mv: 6800,
        }
    }
}

/// Why the radio could not start.
#[derive(Debug, thiserror::Error)]
pub enum SerialError {
    /// The port could not be opened (missing, busy, not a serial port, no permission).
    #[error("serial port {port}: {reason}")]
    Open {
        /// The port's path.
        port: String,
        /// Why.
        reason: String,
    },
    /// An impossible configuration value.
    #[error("serial radio: {0}")]
    Config(String),
}

/// What the radio has done so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SerialStats {
    /// Command frames written.
    pub frames_sent: u64,
    /// Ticks whose frame was not written: the port was down.
    pub ticks_down: u64,
    /// Times the port failed and was closed.
    pub failures: u64,
    /// Times it was opened again after a failure.
    pub reconnects: u64,
    /// Telemetry frames decoded (of our team).
    pub telemetry_frames: u64,
    /// Bytes read back that made no valid telemetry frame of our team.
    pub telemetry_rejected: u64,
}

/// The serial radio: a [`CommandSink`].
#[derive(Debug)]
pub struct SerialRadio {
    config: SerialConfig,
    team_link_id: u8,
    packer: CommandPacker,
    port: Option<TTYPort>,
    retry_at: Instant,
    backoff: Duration,
    decoder: FrameDecoder<{ uplink::MAX_WIRE_LEN }>,
    telemetry: heapless::Vec<Telemetry, { proto::MAX_ROBOTS }>,
    /// Telemetry heard since the last tick's frame went out (the latest of each robot).
    heard: heapless::Vec<Telemetry, { proto::MAX_ROBOTS }>,
    /// The robots warned of a low battery.
    low_battery: heapless::Vec<u8, { proto::MAX_ROBOTS }>,
    stats: SerialStats,
    last_error: Option<String>,
}

/// Warns once of a robot whose battery `t` reads below `low_mv` (0 mV: not measured; `low_mv`
/// 0: never), and forgets it once it reads [`LOW_BATTERY_HYSTERESIS_MV`] above again.
fn watch_battery(low: &mut heapless::Vec<u8, { proto::MAX_ROBOTS }>, low_mv: u16, t: &Telemetry) {
    let mv = t.battery_mv;
    if low_mv == 0 || mv == 0 {
        return;
    }
    let warned = low.iter().position(|&id| id == t.robot_id);
    match warned {
        None if mv < low_mv => {
            tracing::warn!("robot {}: battery low, {mv} mV (below {low_mv} mV)", t.robot_id);
            // (More robots than a team has are not warned of twice: the list is full.)
            let _ = low.push(t.robot_id);
        }
        Some(i) if mv >= low_mv.saturating_add(LOW_BATTERY_HYSTERESIS_MV) => {
            tracing::info!("robot {}: battery back to {mv} mV", t.robot_id);
            low.remove(i);
        }
        _ => {}
    }
}

fn open_port(config: &SerialConfig) -> Result<TTYPort, SerialError> {
    serialport::new(config.port.as_str(), config.baud)
        .timeout(Duration::from_millis(20))
        .open_native()
        .map_err(|e| SerialError::Open { port: config.port.clone(), reason: e.to_string() })
}

impl SerialRadio {
    /// Opens the radio at `config.port` for team link `config.link`.
    ///
    /// # Errors
    /// The port cannot be opened now (a radio that is missing at the start is a setup error,
    /// not a link that dropped), or a retry time is not a positive number.
    pub fn open(config: SerialConfig) -> Result<Self, SerialError> {
        let team_link_id = config.link;
        for (name, v) in [("retry_first_s", config.retry_first_s), ("retry_max_s", config.retry_max_s)] {
            if !(v.is_finite() && v > 0.0 && v <= 3600.0) {
                return Err(SerialError::Config(format!("{name} = {v}: not within (0, 3600] s")));
            }
        }
        let port = open_port(&config)?;
        let first = Duration::from_secs_f64(config.retry_first_s);
        Ok(Self {
            team_link_id,
            packer: CommandPacker::new(team_link_id).with_telemetry_every(config.telemetry_every),
            port: Some(port),
            retry_at: Instant::now(),
            backoff: first,
            decoder: FrameDecoder::new(),
            telemetry: heapless::Vec::new(),
            heard: heapless::Vec::new(),
            low_battery: heapless::Vec::new(),
            stats: SerialStats::default(),
            last_error: None,
            config,
        })
    }

    /// What the radio has done so far.
    pub fn stats(&self) -> SerialStats {
        self.stats
    }

    /// Whether the port is open now.
    pub fn is_up(&self) -> bool {
        self.port.is_some()
    }

    /// The latest telemetry of each robot heard from.
    pub fn telemetry(&self) -> &[Telemetry] {
        &self.telemetry
    }

    /// The robots whose battery read low (below `low_battery_mv`, and not back above it by
    /// [`LOW_BATTERY_HYSTERESIS_MV`] since), in the order they were warned of.
    pub fn low_battery(&self) -> &[u8] {
        &self.low_battery
    }

    /// Reads whatever telemetry has arrived (never waits) and decodes it.
    pub fn poll(&mut self) {
        let Some(port) = &mut self.port else { return };
        let mut buf = [0u8; 256];
        loop {
            let waiting = match port.bytes_to_read() {
                Ok(n) => n as usize,
                Err(e) => {
                    let reason = e.to_string();
                    self.fail(reason);
                    return;
                }
            };
            if waiting == 0 {
                return;
            }
            let take = waiting.min(buf.len());
            let n = match port.read(&mut buf[..take]) {
                Ok(n) => n,
                Err(e) => {
                    self.fail(e.to_string());
                    return;
                }
            };
            let (team, stats, low_mv) = (self.team_link_id, &mut self.stats, self.config.low_battery_mv);
            let (telemetry, heard, low) = (&mut self.telemetry, &mut self.heard, &mut self.low_battery);
            self.decoder.feed(&buf[..n], |framed| match Telemetry::from_framed(framed, team) {
                Ok(t) => {
                    stats.telemetry_frames += 1;
                    keep_latest(telemetry, t);
                    keep_latest(heard, t);
                    watch_battery(low, low_mv, &t);
                }
                Err(_) => stats.telemetry_rejected += 1,
            });
        }
    }

    /// The port failed: closed, and tried again after the back-off.
    fn fail(&mut self, reason: String) {
        tracing::warn!(port = %self.config.port, "radio down: {reason}; retrying");
        self.port = None;
        self.stats.failures += 1;
        self.backoff = Duration::from_secs_f64(self.config.retry_first_s);
        self.retry_at = Instant::now() + self.backoff;
        self.decoder.reset();
        self.last_error = Some(reason);
    }

    /// Opens the port again if it is down and its retry is due.
    fn reconnect(&mut self) {
        if self.port.is_some() || Instant::now() < self.retry_at {
            return;
        }
        match open_port(&self.config) {
            Ok(p) => {
                tracing::info!(port = %self.config.port, "radio back");
                self.port = Some(p);
                self.stats.reconnects += 1;
                self.backoff = Duration::from_secs_f64(self.config.retry_first_s);
            }
            Err(e) => {
                tracing::debug!(port = %self.config.port, "radio still down: {e}");
                self.backoff = (self.backoff * 2).min(Duration::from_secs_f64(self.config.retry_max_s));
                self.retry_at = Instant::now() + self.backoff;
                self.last_error = Some(e.to_string());
            }
        }
    }

    fn down(&self) -> SinkError {
        SinkError::Link {
            link: self.config.port.clone(),
            reason: format!(
                "down ({}); trying again every {:.2} s at most",
                self.last_error.as_deref().unwrap_or("closed"),
                self.backoff.as_secs_f64()
            ),
        }
    }
}

/// The bench test of `cmunited radio-test` at `t_s` s into it: each robot of `robots` in turn
/// drives its wheels forward at `speed_m_s` for the first third of `each_s`, back for the
/// second, and stands for the last; a kick of strength `kick` (0..=1, if any) halfway. `None` once every
/// robot has had its turn.
pub fn bench_test(
    robots: &[u8],
    t_s: f64,
    each_s: f64,
    speed_m_s: f32,
    kick: Option<f32>,
) -> Option<CommandSet> {
    let turn = (t_s / each_s).floor();
    let id = *robots.get(turn as usize)?;
    let phase = (t_s - turn * each_s) / each_s;
    let v = if phase < 1.0 / 3.0 {
        speed_m_s
    } else if phase < 2.0 / 3.0 {
        -speed_m_s
    } else {
        0.0
    };
    let kick = kick.filter(|_| (0.5..0.5 + 1.0 / 60.0 / each_s).contains(&phase));
    let mut set = CommandSet::empty(t_s);
    for &other in robots {
        let (l, r) = if other == id { (v, v) } else { (0.0, 0.0) };
        let _ = set.push(proto::msg::WheelCommand::new(other, l, r, if other == id { kick } else { None }));
    }
    Some(set)
}

/// Keeps `t` as its robot's latest in `list` (more robots than a team has: the first ones heard
/// are kept).
fn keep_latest(list: &mut heapless::Vec<Telemetry, { proto::MAX_ROBOTS }>, t: Telemetry) {
    match list.iter_mut().find(|o| o.robot_id == t.robot_id) {
        Some(slot) => *slot = t,
        None => {
            let _ = list.push(t);
        }
    }
}

impl CommandSink for SerialRadio {
    /// Writes the tick's frame; first reads any telemetry waiting, and opens the port again
    /// when it is down and due.
    ///
    /// # Errors
    /// [`SinkError::Link`] while the port is down (this tick's frame is dropped; the next tick
    /// tries again).
    fn send(&mut self, commands: &CommandSet) -> Result<SinkReport, SinkError> {
        self.reconnect();
        self.poll();
        let Packed { bytes, rejected } = self.packer.pack(commands);
        let Some(port) = &mut self.port else {
            self.stats.ticks_down += 1;
            return Err(self.down());
        };
        if let Err(e) = port.write_all(&bytes).and_then(|()| port.flush()) {
            self.fail(e.to_string());
            self.stats.ticks_down += 1;
            return Err(self.down());
        }
        self.stats.frames_sent += 1;
        Ok(SinkReport { rejected, telemetry: core::mem::take(&mut self.heard) })
    }
}
