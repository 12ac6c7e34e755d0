//! Match logs in MCAP (issue 14, part): per camera frame the detections, the brain's beliefs
//! drawn as a `foxglove.SceneUpdate` (robots, ball and its predicted path in the frame `field`)
//! and the commands, and the match's events as `foxglove.Log`; JSON messages with JSON-schema
//! schemas, zstd chunks. A log is never written over an existing file. (Not built yet: closing
//! the log on Ctrl-C, and recovering the summary of a log cut short by a crash.)

use std::{
    collections::BTreeMap,
    fs::File,
    io::BufWriter,
    path::{Path, PathBuf},
};

use proto::msg::{CommandSet, DetectionFrame, TeamColor};
use serde_json::{Value, json};

use crate::{filter::ball::Trajectory, world::WorldModel};

/// Why a log could not be written.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file exists already (a log is never written over).
    #[error("log {0}: exists already; not written over")]
    Exists(PathBuf),
    /// The file could not be created or written.
    #[error("log {path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// The topics a match log carries.
pub mod topics {
    /// Our brain's detection frame (JSON, schema `cmunited.DetectionFrame`).
    pub const DETECTIONS: &str = "/detections";
    /// The beliefs drawn for Foxglove (`foxglove.SceneUpdate`).
    pub const SCENE: &str = "/scene";
    /// The commands sent (JSON, schema `cmunited.CommandSet`).
    pub const COMMANDS: &str = "/commands";
    /// Goals, half time and the like (`foxglove.Log`).
    pub const EVENTS: &str = "/events";
}

/// An open match log.
pub struct MatchLog {
    path: PathBuf,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    channels: [u16; 4],
    sequence: u32,
}

impl std::fmt::Debug for MatchLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MatchLog").field("path", &self.path).field("messages", &self.sequence).finish()
    }
}

/// A JSON schema that names the fields a message carries (Foxglove picks its panels by the
/// schema's name; the fields are described for other readers).
fn schema(title: &str, fields: &[&str]) -> Vec<u8> {
    let properties: serde_json::Map<String, Value> =
        fields.iter().map(|f| ((*f).into(), json!({}))).collect();
    json!({ "$schema": "https://json-schema.org/draft/2020-12/schema", "title": title, "type": "object", "properties": properties })
        .to_string()
        .into_bytes()
}

fn stamp(t_s: f64) -> Value {
    let t = t_s.max(0.0);
    json!({ "sec": t.floor() as u64, "nsec": ((t - t.floor()) * 1e9) as u32 })
}

fn ns(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9) as u64
}

impl MatchLog {
    /// Creates the log at `path`.
    ///
    /// # Errors
    /// The file exists, or cannot be created.
    pub fn create(path: &Path) -> Result<Self, LogError> {
        let io = |e: &dyn std::fmt::Display| LogError::Io { path: path.into(), reason: e.to_string() };
        let file = match File::create_new(path) {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                return Err(LogError::Exists(path.into()));
            }
            Err(e) => return Err(io(&e)),
        };
        let mut w = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile("")
            .create(BufWriter::new(file))
            .map_err(|e| io(&e))?;
        let mut channel = |topic: &str, name: &str, fields: &[&str]| -> Result<u16, LogError> {
            let id = w.add_schema(name, "jsonschema", &schema(name, fields)).map_err(|e| io(&e))?;
            w.add_channel(id, topic, "json", &BTreeMap::new()).map_err(|e| io(&e))
        };
        let channels = [
            channel(
                topics::DETECTIONS,
                "cmunited.DetectionFrame",
                &["t_capture_s", "frame", "ball", "robots"],
            )?,
            channel(topics::SCENE, "foxglove.SceneUpdate", &["deletions", "entities"])?,
            channel(topics::COMMANDS, "cmunited.CommandSet", &["t_s", "commands"])?,
            channel(
                topics::EVENTS,
                "foxglove.Log",
                &["timestamp", "level", "message", "name", "file", "line"],
            )?,
        ];
        Ok(Self { path: path.into(), writer: Some(w), channels, sequence: 0 })
    }

    /// Where the log is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write(&mut self, channel: usize, t_s: f64, message: &Value) -> Result<(), LogError> {
        let Some(w) = &mut self.writer else { return Ok(()) };
        let header = mcap::records::MessageHeader {
            channel_id: self.channels[channel],
            sequence: self.sequence,
            log_time: ns(t_s),
            publish_time: ns(t_s),
        };
        self.sequence = self.sequence.wrapping_add(1);
        w.write_to_known_channel(&header, message.to_string().as_bytes())
            .map_err(|e| LogError::Io { path: self.path.clone(), reason: e.to_string() })
    }

    /// Logs a camera frame's detections (field frame), at `t_s` (s).
    ///
    /// # Errors
    /// The file could not be written.
    pub fn detections(&mut self, t_s: f64, f: &DetectionFrame) -> Result<(), LogError> {
        let robots: Vec<Value> = f
            .robots()
            .iter()
            .map(|r| {
                json!({ "team": if r.is(TeamColor::Yellow) { "yellow" } else { "blue" }, "id": r.id(),
                        "x": r.x_m, "y": r.y_m, "heading": r.heading(), "confidence": r.confidence })
            })
            .collect();
        let ball = f.ball().map(|b| json!({ "x": b.x_m, "y": b.y_m, "confidence": b.confidence }));
        let m =
            json!({ "t_capture_s": f.t_capture_s, "frame": f.frame_number, "ball": ball, "robots": robots });
        self.write(0, t_s, &m)
    }

    /// Logs the brain's beliefs as a scene (field frame: `world`'s beliefs are in its attacking
    /// frame, turned back by `attack_sign`), our team `us`, with the ball's predicted path.
    ///
    /// # Errors
    /// The file could not be written.
    pub fn scene(
        &mut self,
        t_s: f64,
        world: &WorldModel,
        us: TeamColor,
        attack_sign: f32,
        path: Option<&Trajectory>,
    ) -> Result<(), LogError> {
        let s = attack_sign;
        let ts = stamp(t_s);
        let (ours, theirs) = if us == TeamColor::Yellow {
            (
                json!({ "r": 1.0, "g": 0.85, "b": 0.1, "a": 1.0 }),
                json!({ "r": 0.15, "g": 0.35, "b": 1.0, "a": 1.0 }),
            )
        } else {
            (
                json!({ "r": 0.15, "g": 0.35, "b": 1.0, "a": 1.0 }),
                json!({ "r": 1.0, "g": 0.85, "b": 0.1, "a": 1.0 }),
            )
        };
        let entity = |id: String, cubes: Vec<Value>, spheres: Vec<Value>, lines: Vec<Value>| {
            json!({ "timestamp": ts, "frame_id": "field", "id": id, "lifetime": { "sec": 0, "nsec": 0 },
                    "frame_locked": false, "metadata": [], "arrows": [], "cubes": cubes, "spheres": spheres,
                    "cylinders": [], "lines": lines, "triangles": [], "texts": [], "models": [] })
        };
        let pose = |x: f32, y: f32, z: f32, heading: f32| {
            json!({ "position": { "x": x, "y": y, "z": z },
                    "orientation": { "x": 0.0, "y": 0.0, "z": (heading / 2.0).sin(), "w": (heading / 2.0).cos() } })
        };
        let size = json!({ "x": 0.15, "y": 0.15, "z": 0.12 });
        let mut entities: Vec<Value> = world
            .ours
            .iter()
            .map(|r| {
                let h = if s > 0.0 { r.heading } else { crate::geom::wrap(r.heading + core::f32::consts::PI) };
                let cube = json!({ "pose": pose(r.position.x * s, r.position.y * s, 0.06, h), "size": size, "color": ours });
                entity(format!("ours/{}", r.id), vec![cube], vec![], vec![])
            })
            .collect();
        entities.extend(world.theirs.iter().enumerate().map(|(i, p)| {
            let cube = json!({ "pose": pose(p.x * s, p.y * s, 0.06, 0.0), "size": size, "color": theirs });
            entity(format!("theirs/{i}"), vec![cube], vec![], vec![])
        }));
        if let Some(b) = world.ball {
            let orange = json!({ "r": 1.0, "g": 0.45, "b": 0.0, "a": 1.0 });
            let ball = json!({ "pose": pose(b.x * s, b.y * s, 0.021, 0.0),
                               "size": { "x": 0.043, "y": 0.043, "z": 0.043 }, "color": orange });
            let points: Vec<Value> = path
                .map(|p| {
                    p.samples()
                        .iter()
                        .map(|q| json!({ "x": q.position.x * s, "y": q.position.y * s, "z": 0.005 }))
                        .collect()
                })
                .unwrap_or_default();
            let line = json!({ "type": 0, "pose": pose(0.0, 0.0, 0.0, 0.0), "thickness": 0.005, "scale_invariant": false,
                               "points": points, "color": orange, "colors": [], "indices": [] });
            entities.push(entity("ball".into(), vec![], vec![ball], vec![line]));
        }
        self.write(1, t_s, &json!({ "deletions": [], "entities": entities }))
    }

    /// Logs the commands sent.
    ///
    /// # Errors
    /// The file could not be written.
    pub fn commands(&mut self, t_s: f64, set: &CommandSet) -> Result<(), LogError> {
        let commands: Vec<Value> = set
            .commands()
            .iter()
            .map(|c| json!({ "id": c.robot_id, "left_m_s": c.left_m_s, "right_m_s": c.right_m_s, "kick": c.kick() }))
            .collect();
        self.write(2, t_s, &json!({ "t_s": set.t_s, "commands": commands }))
    }

    /// Logs an event (a goal, half time) as a `foxglove.Log` at level INFO.
    ///
    /// # Errors
    /// The file could not be written.
    pub fn event(&mut self, t_s: f64, message: &str) -> Result<(), LogError> {
        let m = json!({ "timestamp": stamp(t_s), "level": 2, "message": message, "name": "match", "file": "", "line": 0 });
        self.write(3, t_s, &m)
    }

    /// Finishes the log: the last chunk, the summary and the footer.
    ///
    /// # Errors
    /// The file could not be written.
    pub fn finish(mut self) -> Result<PathBuf, LogError> {
        if let Some(mut w) = self.writer.take() {
            w.finish().map_err(|e| LogError::Io { path: self.path.clone(), reason: e.to_string() })?;
        }
        Ok(self.path.clone())
    }
}
