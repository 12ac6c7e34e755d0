//! Match logs in MCAP: a played match's log reads back with the mcap crate's reader, with its
//! channels, schemas and a scene per camera frame; a log is never written over; a log replays
//! with no difference, and a changed brain or input is caught at its first tick; a log cut
//! short still reads up to its last whole chunk; a foreign file is refused, named.

use std::collections::BTreeMap;

use host::{
    BrainConfig,
    io::log::{LogError, LoggedMatch, MatchLog, topics},
    replay::replay,
    simulation::{SimLoop, demo},
};
use sim::{Opponent, SimConfig};

fn scratch(name: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("cmunited-log-{name}-{}.mcap", std::process::id()));
    let _ = std::fs::remove_file(&p);
    p
}

/// Plays a match of two halves of `half_s` against `chaser`, logging every tick of our brain
/// into `path`; returns the number of ticks and the game states' changes.
fn play_logged(path: &std::path::Path, half_s: f64) -> (usize, usize) {
    let rules = sim::RefereeConfig { half_duration_s: half_s, ..demo::match_rules() };
    let mut lp = SimLoop::new(SimConfig::default(), &demo::match_setup(5), BrainConfig::default())
        .with_opponent(Opponent::from_name("chaser").expect("chaser"))
        .with_referee(rules);
    let mut log = MatchLog::create(path, lp.brain.config()).expect("create");
    let (mut frames, mut games, mut last) = (0, 0, None);
    while !lp.finished() {
        let before = lp.frames;
        lp.step();
        if lp.frames == before {
            continue;
        }
        frames += 1;
        let input = lp.last_input.expect("the input the brain took");
        games += usize::from(last != Some(input.game));
        last = Some(input.game);
        let view = host::io::view::FieldView::of(&input, &lp.brain);
        log.tick(&input, &view, &lp.brain.output().commands).expect("tick");
    }
    log.event(lp.sim.time(), "full time").expect("event");
    assert_eq!(log.finish().expect("finish"), path);
    (frames, games)
}

#[test]
fn a_logged_match_reads_back_with_a_scene_per_frame() {
    let path = scratch("match");
    let (frames, games) = play_logged(&path, 3.0);

    let bytes = std::fs::read(&path).expect("read");
    let summary = mcap::Summary::read(&bytes).expect("a summary").expect("present");
    let names: BTreeMap<String, String> = summary
        .channels
        .values()
        .map(|c| (c.topic.clone(), c.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default()))
        .collect();
    assert_eq!(names.get(topics::SCENE).map(String::as_str), Some("foxglove.SceneUpdate"));
    assert_eq!(names.get(topics::EVENTS).map(String::as_str), Some("foxglove.Log"));
    assert_eq!(names.get(topics::DETECTIONS).map(String::as_str), Some("cmunited.DetectionFrame"));
    assert_eq!(names.get(topics::COMMANDS).map(String::as_str), Some("cmunited.CommandSet"));
    assert_eq!(names.get(topics::GAME).map(String::as_str), Some("cmunited.GameState"));
    assert_eq!(names.get(topics::TEAM).map(String::as_str), Some("cmunited.Team"));
    assert_eq!(names.get(topics::FILTER).map(String::as_str), Some("cmunited.Filter"));
    assert_eq!(names.get(topics::TELEMETRY).map(String::as_str), Some("cmunited.Telemetry"));
    let mut filtered = 0;
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    let (mut balls, mut actions) = (0, 0);
    for m in mcap::MessageStream::new(&bytes).expect("messages") {
        let m = m.expect("a message");
        assert_eq!(m.channel.message_encoding, "json");
        let v: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
        // The schema describes the message: every field it has, of the type it says.
        let schema = m.channel.schema.as_ref().expect("a schema");
        assert_eq!(schema.encoding, "jsonschema");
        let schema: serde_json::Value = serde_json::from_slice(&schema.data).expect("a JSON schema");
        let fields = v.as_object().expect("an object");
        let properties = schema["properties"].as_object().expect("properties");
        assert_eq!(fields.len(), properties.len(), "{}: {v}", m.channel.topic);
        for (key, value) in fields {
            let ty = &properties
                .get(key)
                .unwrap_or_else(|| panic!("{}: no `{key}` in its schema", m.channel.topic))["type"];
            let types: Vec<&str> = match ty {
                serde_json::Value::Array(a) => a.iter().filter_map(serde_json::Value::as_str).collect(),
                t => vec![t.as_str().expect("a type")],
            };
            let is = match value {
                serde_json::Value::Null => "null",
                serde_json::Value::Bool(_) => "boolean",
                serde_json::Value::Number(n) if n.is_u64() || n.is_i64() => "integer",
                serde_json::Value::Number(_) => "number",
                serde_json::Value::String(_) => "string",
                serde_json::Value::Array(_) => "array",
                serde_json::Value::Object(_) => "object",
            };
            // A whole number is a number too.
            assert!(
                types.contains(&is) || (is == "integer" && types.contains(&"number")),
                "{}: `{key}` is {is}, its schema says {ty}",
                m.channel.topic
            );
        }
        if m.channel.topic == topics::SCENE {
            let entities = v["entities"].as_array().expect("entities");
            assert!(entities.iter().all(|e| e["frame_id"] == "field"));
            // The field in every scene: its walls and goals as one closed line, reaching the
            // goals' backs, and the halfway line.
            let field = entities.iter().find(|e| e["id"] == "field").expect("the field");
            let lines = field["lines"].as_array().expect("lines");
            assert_eq!(lines.len(), 2, "{field}");
            let outline = lines[0]["points"].as_array().expect("points");
            assert_eq!(
                (outline.len(), outline.first(), outline.last().is_some()),
                (13, outline.last(), true)
            );
            let reach = outline.iter().map(|p| p["x"].as_f64().expect("x").abs()).fold(0.0, f64::max);
            let f = proto::geom::FieldGeometry::ROBOCUP99;
            assert!((reach - f64::from(f.half_length() + f.goal_depth)).abs() < 1e-6, "{reach}");
            balls += usize::from(entities.iter().any(|e| e["id"] == "ball"));
            assert!(
                entities.iter().filter(|e| e["id"].as_str().is_some_and(|s| s.starts_with("ours/"))).count()
                    >= 4
            );
        }
        if m.channel.topic == topics::TEAM {
            // Five roles, one goalkeeper; an action with Table 1's value when one is chosen.
            let roles = v["roles"].as_array().expect("roles");
            assert_eq!(roles.len(), 5, "{v}");
            assert_eq!(roles.iter().filter(|r| r["role"] == "goalkeeper").count(), 1, "{v}");
            if let Some(a) = v["action"].as_object() {
                actions += 1;
                let value = a.get("value").and_then(serde_json::Value::as_f64).expect("a value");
                assert!(value.is_finite() && value >= 0.0, "{v}");
            }
        }
        if m.channel.topic == topics::FILTER
            && let Some(f) = v["ball_filter"].as_object()
        {
            // The filter's estimate is near the ball believed now (the latency forward, some cm)
            // and its spread is a few mm to cm.
            let (fx, fy) = (f["x"].as_f64().expect("x"), f["y"].as_f64().expect("y"));
            let sigma = f["sigma_m"].as_f64().expect("sigma");
            assert!(sigma > 0.0 && sigma < 0.5, "{v}");
            if let Some(b) = v["ball"].as_array() {
                let (bx, by) = (b[0].as_f64().expect("x"), b[1].as_f64().expect("y"));
                assert!((fx - bx).hypot(fy - by) < 0.25, "{v}");
                filtered += 1;
            }
            assert_eq!(v["ours"].as_array().expect("ours").len(), 5, "{v}");
        }
        *count.entry(m.channel.topic.clone()).or_default() += 1;
    }
    assert!(filtered > frames * 9 / 10, "the filter's state in {filtered} of {frames} ticks");
    assert_eq!(count.get(topics::FILTER), Some(&frames));
    // 6 s of play at 60 Hz.
    assert!(frames > 300, "{frames} frames");
    assert_eq!(count.get(topics::SCENE), Some(&frames), "{count:?}");
    assert_eq!(count.get(topics::DETECTIONS), Some(&frames));
    assert_eq!(count.get(topics::COMMANDS), Some(&frames));
    assert_eq!(count.get(topics::EVENTS), Some(&1));
    assert_eq!(count.get(topics::TEAM), Some(&frames));
    assert!(actions > frames / 2, "an action chosen in {actions} of {frames} ticks");
    // The game changes at half time at least (the ends change).
    assert!(games >= 2, "{games} game states");
    assert_eq!(count.get(topics::GAME), Some(&games));
    assert!(balls > frames * 9 / 10, "the ball in {balls} of {frames} scenes");
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count, 5 * frames as u64 + games as u64 + 1);

    // Never written over: the same path again is refused, the log unchanged.
    match MatchLog::create(&path, &BrainConfig::default()) {
        Err(e @ LogError::Exists(_)) => assert!(e.to_string().contains("not written over"), "{e}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(std::fs::read(&path).expect("read"), bytes);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn play_writes_its_log_under_logs_and_prints_the_path() {
    let dir = std::env::temp_dir().join(format!("cmunited-play-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["play", "--half-s", "2", "--robots", "2"])
        .current_dir(&dir)
        .output()
        .expect("run cmunited");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().find_map(|l| l.strip_prefix("log: ")).expect("the log's path printed");
    assert!(line.starts_with("logs/") && line.ends_with(".mcap"), "{line}");
    let bytes = std::fs::read(dir.join(line)).expect("the log");
    let summary = mcap::Summary::read(&bytes).expect("a summary").expect("present");
    assert!(
        summary.stats.expect("stats").message_count > 3 * 200,
        "4 s of play at 60 Hz, three messages a frame"
    );
    assert!(stdout.lines().any(|l| l.starts_with("final score: yellow (us) ")), "{stdout}");
    // A foxglove.SceneUpdate for every camera frame the brain took.
    let mut per_topic: BTreeMap<String, usize> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("messages") {
        let m = m.expect("a message");
        *per_topic.entry(m.channel.topic.clone()).or_default() += 1;
        if m.channel.topic == topics::SCENE {
            assert_eq!(m.channel.schema.as_ref().map(|s| s.name.as_str()), Some("foxglove.SceneUpdate"));
        }
    }
    let frames = per_topic.get(topics::DETECTIONS).copied().unwrap_or(0);
    assert!(frames > 200, "{per_topic:?}");
    assert_eq!(per_topic.get(topics::SCENE).copied(), Some(frames), "{per_topic:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ctrl_c_ends_play_with_its_log_closed_whole() {
    let dir = std::env::temp_dir().join(format!("cmunited-play-int-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    // A match far longer than the test waits.
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["play", "--half-s", "600", "--robots", "2"])
        .current_dir(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run cmunited");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let pid = child.id().to_string();
    assert!(std::process::Command::new("kill").args(["-INT", &pid]).status().expect("kill").success());
    let out = child.wait_with_output().expect("finished");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.lines().any(|l| l.starts_with("stopped at ")), "{stdout}");
    let line = stdout.lines().find_map(|l| l.strip_prefix("log: ")).expect("the log's path printed");
    let path = dir.join(line);
    let bytes = std::fs::read(&path).expect("the log");
    assert!(mcap::Summary::read(&bytes).expect("a summary").is_some(), "closed whole: a summary");
    let log = LoggedMatch::read(&path).expect("the log reads back");
    assert!(
        log.cut_short.is_none() && !log.ticks.is_empty(),
        "{} ticks, {:?}",
        log.ticks.len(),
        log.cut_short
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_logged_match_replays_with_no_difference_and_a_change_is_caught_where_it_starts() {
    let path = scratch("replay");
    let (frames, _) = play_logged(&path, 6.0);
    let log = LoggedMatch::read(&path).expect("the log reads back");
    assert_eq!(log.cut_short, None);
    assert_eq!(log.ticks.len(), frames);
    assert_eq!(log.version, env!("CARGO_PKG_VERSION"));
    // The configuration is the one the loop's brain played with (the simulator's field in it).
    let played = SimLoop::new(SimConfig::default(), &demo::match_setup(5), BrainConfig::default());
    assert_eq!(log.brain, *played.brain.config());
    let report = replay(&log, |_| {});
    assert_eq!(report.first_difference, None, "a log of this build replays exactly");
    assert_eq!(report.ticks, frames);
    // Kicks and moving robots were in it (a replay of a match where nothing happens proves little).
    let kicks = log.ticks.iter().filter(|t| t.commands.commands().iter().any(|c| c.kick().is_some())).count();
    assert!(kicks > 0, "no kick in {frames} ticks");

    // A brain configured otherwise parts from the log, from the first tick it moves a robot.
    let mut slower = log.clone();
    slower.brain.motion.max_speed_m_s *= 0.9;
    let d = replay(&slower, |_| {}).first_difference.expect("a slower brain differs");
    assert!(d.tick < 30, "first difference at tick {}", d.tick);

    // One detection moved by 2 cm (within the filter's gate: a 20 cm jump is dropped as an
    // outlier and changes nothing): caught at that very tick, not before.
    let mut moved = log.clone();
    let k = frames / 4;
    let f = &mut moved.ticks[k].input.frame;
    assert!(f.ball().is_some(), "the ball seen at tick {k}");
    f.ball.x_m += 0.02;
    let d = replay(&moved, |_| {}).first_difference.expect("a moved ball differs");
    assert_eq!(d.tick, k);
    assert_ne!(d.logged, d.replayed);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_log_cut_short_reads_up_to_its_last_whole_chunk_and_a_foreign_file_is_refused() {
    let path = scratch("cut");
    let (frames, _) = play_logged(&path, 10.0);
    let bytes = std::fs::read(&path).expect("read");
    // A crash: the file ends two thirds of the way in, mid-chunk.
    let cut = &bytes[..bytes.len() * 2 / 3];
    let log = LoggedMatch::parse(&path, cut).expect("a log cut short still reads");
    let why = log.cut_short.clone().expect("said to be cut short");
    assert!(
        log.ticks.len() > frames / 3 && log.ticks.len() < frames,
        "{} of {frames} ticks ({why})",
        log.ticks.len()
    );
    assert_eq!(replay(&log, |_| {}).first_difference, None, "its whole ticks replay");

    // Not a log: named as such, for a text file, an MCAP file of someone else's, a missing file.
    let named = |r: Result<LoggedMatch, LogError>, what: &str| match r {
        Err(e) => assert!(e.to_string().contains(what), "{e}"),
        Ok(_) => panic!("{what}: accepted"),
    };
    named(LoggedMatch::parse(&path, b"t_s,x,y\n0,1,2\n"), "no MCAP magic");
    let mut other = Vec::new();
    {
        let mut w = mcap::WriteOptions::new().create(std::io::Cursor::new(&mut other)).expect("writer");
        w.finish().expect("finish");
    }
    named(LoggedMatch::parse(&path, &other), "no `brain` metadata");
    named(LoggedMatch::read(&scratch("missing")), "No such file");
    let _ = std::fs::remove_file(&path);
}

#[test]
fn replay_reports_on_the_command_line() {
    let dir = std::env::temp_dir().join(format!("cmunited-replay-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    let log = dir.join("m.mcap");
    play_logged(&log, 2.0);
    let run = |file: &std::path::Path| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_cmunited"))
            .arg("replay")
            .arg(file)
            .output()
            .expect("run cmunited");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr),
        )
    };
    let (code, text) = run(&log);
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("no difference"), "{text}");
    let bytes = std::fs::read(&log).expect("read");
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("write");
    let (code, text) = run(&cut);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("cut short"), "{text}");
    let foreign = dir.join("foreign.mcap");
    std::fs::write(&foreign, "not a log").expect("write");
    let (code, text) = run(&foreign);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("not a match log"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
