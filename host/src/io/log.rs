//! Match logs in MCAP (issue 14, part): the brain's configuration (metadata `brain`), and per
//! tick the game state when it changes, the detections with their arrival time, the brain's
//! beliefs drawn as a `foxglove.SceneUpdate` (robots, ball and its predicted path in the frame
//! `field`) and the commands; the match's events as `foxglove.Log`. JSON messages with
//! JSON-schema schemas, zstd chunks. A log is never written over an existing file.
//!
//! A tick's input is logged whole and exactly (numbers as the f64 that holds the f32, which
//! JSON carries without loss), so [`LoggedMatch::read`] gives back what the brain took in and
//! [`crate::replay`] runs it again. A log cut short (a crash before [`MatchLog::finish`]) still
//! reads, up to its last whole chunk.

use std::{
    collections::BTreeMap,
    fs::File,
    io::BufWriter,
    path::{Path, PathBuf},
};

use proto::msg::{
    BallDetection, CommandSet, DetectionFrame, GameState, RobotDetection, TeamColor, WheelCommand,
};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::{BrainConfig, io::view::FieldView, runtime::TickInput};

/// Why a log could not be written.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file exists already (a log is never written over).
    #[error("log {0}: exists already; not written over")]
    Exists(PathBuf),
    /// The file could not be created, written or read.
    #[error("log {path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The file is not a match log of ours (not MCAP, or without the brain's configuration or
    /// its channels).
    #[error("log {path}: not a match log: {reason}")]
    Foreign {
        /// The file.
        path: PathBuf,
        /// What is missing or wrong.
        reason: String,
    },
    /// A message of the log does not hold what its topic says.
    #[error("log {path}: message {index} on {topic}: {reason}")]
    Message {
        /// The file.
        path: PathBuf,
        /// Its topic.
        topic: String,
        /// Its place among the log's messages, from 0.
        index: usize,
        /// What is wrong.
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
    /// The game state (JSON, schema `cmunited.GameState`), logged when it changes.
    pub const GAME: &str = "/game";
    /// The filter's state (JSON, schema `cmunited.Filter`): the ball filter's estimate at its own
    /// time with its spread and outlier count, the ball and our robots with their velocities at
    /// the tick's time.
    pub const FILTER: &str = "/filter";
    /// The team's plan (JSON, schema `cmunited.Team`): each robot's role, the chosen action
    /// with Table 1's chances, time and value, the passive attackers' places (field frame).
    pub const TEAM: &str = "/team";
    /// What a robot reported over the radio (JSON, schema `cmunited.Telemetry`), as it came.
    pub const TELEMETRY: &str = "/telemetry";
    /// The metadata record that holds the brain's configuration (TOML) and the build.
    pub const BRAIN_METADATA: &str = "brain";
}

/// One robot's telemetry as logged.
#[derive(Debug, Serialize)]
struct TelemetryMsg {
    robot_id: u8,
    battery_mv: u16,
    kicker_ready: bool,
    last_seq: u16,
    frames_accepted: u32,
    frames_rejected: u32,
    hw_errors: u32,
}

/// A detection frame as logged (the numbers widened to f64, exactly).
#[derive(Debug, Serialize, Deserialize)]
struct DetectionsMsg {
    t_capture_s: f64,
    frame: u32,
    /// When the frame reached the brain, s (`null`: the loop could not say).
    received_s: Option<f64>,
    ball: Option<BallMsg>,
    robots: Vec<RobotMsg>,
}

#[derive(Debug, Serialize, Deserialize)]
struct BallMsg {
    x: f64,
    y: f64,
    confidence: f64,
}

#[derive(Debug, Serialize, Deserialize)]
struct RobotMsg {
    team: TeamColor,
    id: Option<u8>,
    x: f64,
    y: f64,
    heading: Option<f64>,
    confidence: f64,
}

impl DetectionsMsg {
    fn of(f: &DetectionFrame, received_s: Option<f64>) -> Self {
        let robots = f
            .robots()
            .iter()
            .map(|r| RobotMsg {
                team: r.team().unwrap_or_default(),
                id: r.id(),
                x: r.x_m.into(),
                y: r.y_m.into(),
                heading: r.heading().map(f64::from),
                confidence: r.confidence.into(),
            })
            .collect();
        let ball =
            f.ball().map(|b| BallMsg { x: b.x_m.into(), y: b.y_m.into(), confidence: b.confidence.into() });
        Self { t_capture_s: f.t_capture_s, frame: f.frame_number, received_s, ball, robots }
    }

    #[allow(clippy::cast_possible_truncation)] // f64s that hold f32s exactly
    fn frame(&self) -> DetectionFrame {
        let mut f = DetectionFrame::empty(self.frame, self.t_capture_s);
        if let Some(b) = &self.ball {
            f.set_ball(BallDetection { x_m: b.x as f32, y_m: b.y as f32, confidence: b.confidence as f32 });
        }
        for r in &self.robots {
            let mut d =
                RobotDetection::new(r.team, r.x as f32, r.y as f32, r.id, r.heading.map(|h| h as f32));
            d.confidence = r.confidence as f32;
            f.push_robot(d);
        }
        f
    }
}

/// A command set as logged.
#[derive(Debug, Serialize, Deserialize)]
struct CommandsMsg {
    t_s: f64,
    commands: Vec<CommandMsg>,
}

#[derive(Debug, Serialize, Deserialize)]
struct CommandMsg {
    id: u8,
    left_m_s: f64,
    right_m_s: f64,
    kick: Option<f64>,
}

impl From<&CommandSet> for CommandsMsg {
    fn from(set: &CommandSet) -> Self {
        let commands = set
            .commands()
            .iter()
            .map(|c| CommandMsg {
                id: c.robot_id,
                left_m_s: c.left_m_s.into(),
                right_m_s: c.right_m_s.into(),
                kick: c.kick().map(f64::from),
            })
            .collect();
        Self { t_s: set.t_s, commands }
    }
}

impl CommandsMsg {
    #[allow(clippy::cast_possible_truncation)] // f64s that hold f32s exactly
    fn set(&self) -> CommandSet {
        let mut set = CommandSet::empty(self.t_s);
        for c in &self.commands {
            set.push(WheelCommand::new(
                c.id,
                c.left_m_s as f32,
                c.right_m_s as f32,
                c.kick.map(|k| k as f32),
            ));
        }
        set
    }
}

/// The log's channels, in the order [`MatchLog::create`] adds them.
#[derive(Debug, Clone, Copy)]
enum Channel {
    Detections,
    Scene,
    Commands,
    Events,
    Game,
    Team,
    Telemetry,
    Filter,
}

/// An open match log.
pub struct MatchLog {
    path: PathBuf,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    channels: [u16; 8],
    sequence: u32,
    last_game: Option<GameState>,
    /// The field the scene draws (the brain's).
    field: proto::geom::FieldGeometry,
}

impl std::fmt::Debug for MatchLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MatchLog").field("path", &self.path).field("messages", &self.sequence).finish()
    }
}

/// A JSON schema of a message: its fields and each one's JSON type (`"number"`, `"integer"`,
/// `"boolean"`, `"string"`, `"object"`, `"array"`; `"x|null"` for a field that may be null).
/// Foxglove picks its panels by the schema's name; the fields are described for other readers.
fn schema(title: &str, fields: &[(&str, &str)]) -> Vec<u8> {
    let properties: serde_json::Map<String, Value> = fields
        .iter()
        .map(|&(f, ty)| {
            let ty = match ty.split_once('|') {
                Some((a, b)) => json!([a, b]),
                None => json!(ty),
            };
            (f.into(), json!({ "type": ty }))
        })
        .collect();
    let required: Vec<&str> = fields.iter().map(|(f, _)| *f).collect();
    json!({ "$schema": "https://json-schema.org/draft/2020-12/schema", "title": title, "type": "object",
            "properties": properties, "required": required })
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
    /// Creates the log at `path`, for a brain configured as `brain` (written into the log: a
    /// replay runs a brain configured so).
    ///
    /// # Errors
    /// The file exists, or cannot be created.
    pub fn create(path: &Path, brain: &BrainConfig) -> Result<Self, LogError> {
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
        let mut channel = |topic: &str, name: &str, fields: &[(&str, &str)]| -> Result<u16, LogError> {
            let id = w.add_schema(name, "jsonschema", &schema(name, fields)).map_err(|e| io(&e))?;
            w.add_channel(id, topic, "json", &BTreeMap::new()).map_err(|e| io(&e))
        };
        let (number, integer, array, object) = ("number", "integer", "array", "object");
        let channels = [
            channel(
                topics::DETECTIONS,
                "cmunited.DetectionFrame",
                &[
                    ("t_capture_s", number),
                    ("frame", integer),
                    ("received_s", "number|null"),
                    ("ball", "object|null"),
                    ("robots", array),
                ],
            )?,
            channel(topics::SCENE, "foxglove.SceneUpdate", &[("deletions", array), ("entities", array)])?,
            channel(topics::COMMANDS, "cmunited.CommandSet", &[("t_s", number), ("commands", array)])?,
            channel(
                topics::EVENTS,
                "foxglove.Log",
                &[
                    ("timestamp", object),
                    ("level", integer),
                    ("message", "string"),
                    ("name", "string"),
                    ("file", "string"),
                    ("line", integer),
                ],
            )?,
            channel(
                topics::GAME,
                "cmunited.GameState",
                &[
                    ("command", integer),
                    ("goals_yellow", integer),
                    ("goals_blue", integer),
                    ("yellow_attacks", integer),
                    ("for_team", integer),
                    ("goalkeeper_yellow", integer),
                    ("goalkeeper_blue", integer),
                    ("designated", integer),
                    ("designated_x_mm", integer),
                    ("designated_y_mm", integer),
                    ("stage", integer),
                ],
            )?,
            channel(
                topics::TEAM,
                "cmunited.Team",
                &[("roles", array), ("action", "object|null"), ("places", array)],
            )?,
            channel(
                topics::TELEMETRY,
                "cmunited.Telemetry",
                &[
                    ("robot_id", integer),
                    ("battery_mv", integer),
                    ("kicker_ready", "boolean"),
                    ("last_seq", integer),
                    ("frames_accepted", integer),
                    ("frames_rejected", integer),
                    ("hw_errors", integer),
                ],
            )?,
            channel(
                topics::FILTER,
                "cmunited.Filter",
                &[
                    ("ball_filter", "object|null"),
                    ("ball", "array|null"),
                    ("ball_velocity", array),
                    ("ours", array),
                ],
            )?,
        ];
        let config = brain.to_toml().map_err(|e| io(&e))?;
        let metadata = BTreeMap::from([
            ("config".to_string(), config),
            ("version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
        ]);
        w.write_metadata(&mcap::records::Metadata { name: topics::BRAIN_METADATA.into(), metadata })
            .map_err(|e| io(&e))?;
        Ok(Self {
            path: path.into(),
            writer: Some(w),
            channels,
            sequence: 0,
            last_game: None,
            field: brain.field,
        })
    }

    /// Where the log is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write(&mut self, channel: Channel, t_s: f64, message: &impl Serialize) -> Result<(), LogError> {
        let text = serde_json::to_vec(message)
            .map_err(|e| LogError::Io { path: self.path.clone(), reason: e.to_string() })?;
        let Some(w) = &mut self.writer else { return Ok(()) };
        let header = mcap::records::MessageHeader {
            channel_id: self.channels[channel as usize],
            sequence: self.sequence,
            log_time: ns(t_s),
            publish_time: ns(t_s),
        };
        self.sequence = self.sequence.wrapping_add(1);
        w.write_to_known_channel(&header, &text)
            .map_err(|e| LogError::Io { path: self.path.clone(), reason: e.to_string() })
    }

    /// Logs one tick: its input, the brain's picture of it `view` (as a scene, with the ball's
    /// predicted path, and the team's roles, action and places) and the `commands` it sent; the
    /// game state only when it has changed; all at the tick's time.
    ///
    /// # Errors
    /// The file could not be written.
    pub fn tick(
        &mut self,
        input: &TickInput,
        view: &FieldView,
        commands: &CommandSet,
    ) -> Result<(), LogError> {
        let t = input.t_s();
        if self.last_game != Some(input.game) {
            self.write(Channel::Game, t, &input.game)?;
            self.last_game = Some(input.game);
        }
        self.write(Channel::Detections, t, &DetectionsMsg::of(&input.frame, input.received_s))?;
        self.write(Channel::Scene, t, &scene(view, &self.field))?;
        self.write(Channel::Team, t, &json!({ "roles": view.ours.iter().filter_map(|r| r.role.map(|role| json!({ "id": r.id, "role": role }))).collect::<Vec<_>>(),
                                              "action": view.action, "places": view.places }))?;
        self.write(
            Channel::Filter,
            t,
            &json!({ "ball_filter": view.ball_filter, "ball": view.ball, "ball_velocity": view.ball_velocity,
                     "ours": view.ours }),
        )?;
        self.write(Channel::Commands, t, &CommandsMsg::from(commands))
    }

    /// Logs the telemetry that came back from the robots at `t_s` (the tick's time), a message
    /// a robot.
    ///
    /// # Errors
    /// The file could not be written.
    pub fn telemetry(&mut self, t_s: f64, heard: &[proto::Telemetry]) -> Result<(), LogError> {
        for t in heard {
            let m = TelemetryMsg {
                robot_id: t.robot_id,
                battery_mv: t.battery_mv,
                kicker_ready: t.kicker_ready,
                last_seq: t.last_seq,
                frames_accepted: t.frames_accepted,
                frames_rejected: t.frames_rejected,
                hw_errors: t.hw_errors,
            };
            self.write(Channel::Telemetry, t_s, &m)?;
        }
        Ok(())
    }

    /// Logs an event (a goal, half time) as a `foxglove.Log` at level INFO.
    ///
    /// # Errors
    /// The file could not be written.
    pub fn event(&mut self, t_s: f64, message: &str) -> Result<(), LogError> {
        let m = json!({ "timestamp": stamp(t_s), "level": 2, "message": message, "name": "match", "file": "", "line": 0 });
        self.write(Channel::Events, t_s, &m)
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

/// `view` as a `foxglove.SceneUpdate` in the frame `field`: the field's walls, goals and halfway
/// line as lines, robots as cubes (ours with their id and role above them), the ball as a
/// sphere and its predicted path as a line. The field is in every message, so a reader that
/// starts anywhere in the log draws it.
fn scene(view: &FieldView, field: &proto::geom::FieldGeometry) -> Value {
    let ts = stamp(view.t_s);
    let yellow = json!({ "r": 1.0, "g": 0.85, "b": 0.1, "a": 1.0 });
    let blue = json!({ "r": 0.15, "g": 0.35, "b": 1.0, "a": 1.0 });
    let (ours, theirs) = if view.us == "yellow" { (yellow, blue) } else { (blue, yellow) };
    let entity =
        |id: String, cubes: Vec<Value>, spheres: Vec<Value>, lines: Vec<Value>, texts: Vec<Value>| {
            json!({ "timestamp": ts, "frame_id": "field", "id": id, "lifetime": { "sec": 0, "nsec": 0 },
            "frame_locked": false, "metadata": [], "arrows": [], "cubes": cubes, "spheres": spheres,
            "cylinders": [], "lines": lines, "triangles": [], "texts": texts, "models": [] })
        };
    let white = json!({ "r": 1.0, "g": 1.0, "b": 1.0, "a": 1.0 });
    let pose = |x: f32, y: f32, z: f32, heading: f32| {
        json!({ "position": { "x": x, "y": y, "z": z },
                "orientation": { "x": 0.0, "y": 0.0, "z": (heading / 2.0).sin(), "w": (heading / 2.0).cos() } })
    };
    let (side, height) = (view.robot.half_size_m * 2.0, view.robot.height_m);
    let size = json!({ "x": side, "y": side, "z": height });
    // The walls round the playing area and each goal, and the halfway line.
    let (l, w, g, d) = (field.half_length(), field.half_width(), field.half_goal(), field.goal_depth);
    let outline: Vec<Value> = [
        (-l, -w),
        (l, -w),
        (l, -g),
        (l + d, -g),
        (l + d, g),
        (l, g),
        (l, w),
        (-l, w),
        (-l, g),
        (-l - d, g),
        (-l - d, -g),
        (-l, -g),
        (-l, -w),
    ]
    .iter()
    .map(|&(x, y)| json!({ "x": x, "y": y, "z": 0.0 }))
    .collect();
    let halfway = vec![json!({ "x": 0.0, "y": -w, "z": 0.0 }), json!({ "x": 0.0, "y": w, "z": 0.0 })];
    let field_lines = [(0, outline), (1, halfway)].map(|(kind, points)| {
        json!({ "type": kind, "pose": pose(0.0, 0.0, 0.0, 0.0), "thickness": 0.01, "scale_invariant": false,
                "points": points, "color": white, "colors": [], "indices": [] })
    });
    let mut entities: Vec<Value> = vec![entity("field".into(), vec![], vec![], field_lines.to_vec(), vec![])];
    entities.extend(view
        .ours
        .iter()
        .map(|r| {
            let cube = json!({ "pose": pose(r.x, r.y, height / 2.0, r.heading), "size": size, "color": ours });
            // Its id and role above it.
            let role = r.role.map(|r| json!(r));
            let role = role.as_ref().and_then(Value::as_str).unwrap_or("");
            let label = json!({ "pose": pose(r.x, r.y, 0.2, 0.0), "billboard": true, "font_size": 14.0,
                                "scale_invariant": true, "color": white, "text": format!("{} {role}", r.id) });
            entity(format!("ours/{}", r.id), vec![cube], vec![], vec![], vec![label])
        }));
    entities.extend(view.theirs.iter().enumerate().map(|(i, p)| {
        let cube = json!({ "pose": pose(p[0], p[1], height / 2.0, 0.0), "size": size, "color": theirs });
        entity(format!("theirs/{i}"), vec![cube], vec![], vec![], vec![])
    }));
    if let Some([x, y]) = view.ball {
        let orange = json!({ "r": 1.0, "g": 0.45, "b": 0.0, "a": 1.0 });
        let d = 2.0 * proto::geom::BallModel::GOLF.radius_m;
        let ball = json!({ "pose": pose(x, y, d / 2.0, 0.0),
                           "size": { "x": d, "y": d, "z": d }, "color": orange });
        let points: Vec<Value> =
            view.path.iter().map(|q| json!({ "x": q[0], "y": q[1], "z": 0.005 })).collect();
        let line = json!({ "type": 0, "pose": pose(0.0, 0.0, 0.0, 0.0), "thickness": 0.005, "scale_invariant": false,
                           "points": points, "color": orange, "colors": [], "indices": [] });
        entities.push(entity("ball".into(), vec![], vec![ball], vec![line], vec![]));
    }
    json!({ "deletions": [], "entities": entities })
}

/// One tick read back from a log: everything the brain took in, and the commands it sent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoggedTick {
    /// The tick's input.
    pub input: TickInput,
    /// The commands logged for it.
    pub commands: CommandSet,
}

/// A match log read back.
#[derive(Debug, Clone)]
pub struct LoggedMatch {
    /// The brain's configuration the log was written with.
    pub brain: BrainConfig,
    /// The version of the host that wrote it.
    pub version: String,
    /// Every whole tick, in order.
    pub ticks: Vec<LoggedTick>,
    /// Why reading stopped before a finished log's end (a log cut short by a crash, or
    /// damaged); the ticks before it are all there.
    pub cut_short: Option<String>,
}

impl LoggedMatch {
    /// Reads the log at `path`.
    ///
    /// # Errors
    /// The file cannot be read, is not a match log of ours, or holds a message that is not what
    /// its topic says. A log cut short is no error (see [`LoggedMatch::cut_short`]).
    pub fn read(path: &Path) -> Result<Self, LogError> {
        let bytes =
            std::fs::read(path).map_err(|e| LogError::Io { path: path.into(), reason: e.to_string() })?;
        Self::parse(path, &bytes)
    }

    /// Reads a log held in `bytes` (`path` names it in errors).
    ///
    /// # Errors
    /// As [`LoggedMatch::read`].
    pub fn parse(path: &Path, bytes: &[u8]) -> Result<Self, LogError> {
        use mcap::records::Record;
        let foreign = |reason: &str| LogError::Foreign { path: path.into(), reason: reason.into() };
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(foreign("no MCAP magic at its start"));
        }
        let records =
            mcap::read::ChunkFlattener::new_with_options(bytes, mcap::read::Options::IgnoreEndMagic.into())
                .map_err(|e| foreign(&e.to_string()))?;
        let mut topics: BTreeMap<u16, String> = BTreeMap::new();
        let (mut brain, mut version) = (None, String::new());
        let (mut game, mut pending) = (None, None);
        let (mut ticks, mut cut_short, mut finished, mut index) = (Vec::new(), None, false, 0);
        for record in records {
            let record = match record {
                Ok(r) => r,
                Err(e) => {
                    cut_short = Some(e.to_string());
                    break;
                }
            };
            match record {
                Record::Channel(c) => {
                    topics.insert(c.id, c.topic);
                }
                Record::Metadata(m) if m.name == topics::BRAIN_METADATA => {
                    let config = m
                        .metadata
                        .get("config")
                        .ok_or_else(|| foreign("`brain` metadata without `config`"))?;
                    let c = BrainConfig::from_toml(config)
                        .map_err(|e| foreign(&format!("the brain's configuration in it is refused: {e}")))?;
                    brain = Some(c);
                    version = m.metadata.get("version").cloned().unwrap_or_default();
                }
                Record::Message { header, data } => {
                    let topic = topics.get(&header.channel_id).map_or("?", String::as_str);
                    let bad = |reason: String| LogError::Message {
                        path: path.into(),
                        topic: topic.into(),
                        index,
                        reason,
                    };
                    match topic {
                        topics::GAME => {
                            game = Some(serde_json::from_slice(&data).map_err(|e| bad(e.to_string()))?);
                        }
                        topics::DETECTIONS => {
                            let d: DetectionsMsg =
                                serde_json::from_slice(&data).map_err(|e| bad(e.to_string()))?;
                            pending = Some((d.frame(), d.received_s));
                        }
                        topics::COMMANDS => {
                            let c: CommandsMsg =
                                serde_json::from_slice(&data).map_err(|e| bad(e.to_string()))?;
                            if let Some((frame, received_s)) = pending.take() {
                                let game =
                                    game.ok_or_else(|| bad("commands before any game state".into()))?;
                                ticks.push(LoggedTick {
                                    input: TickInput { frame, received_s, game },
                                    commands: c.set(),
                                });
                            }
                        }
                        _ => {}
                    }
                    index += 1;
                }
                Record::Footer(_) => finished = true,
                _ => {}
            }
        }
        let brain = brain.ok_or_else(|| foreign("no `brain` metadata (the brain's configuration)"))?;
        if !topics.values().any(|t| t == topics::DETECTIONS) && cut_short.is_none() {
            return Err(foreign("no /detections channel"));
        }
        if cut_short.is_none() && !finished {
            cut_short = Some("no footer: the log was never finished".into());
        }
        Ok(Self { brain, version, ticks, cut_short })
    }
}
