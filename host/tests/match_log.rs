//! Match logs in MCAP: a played match's log reads back with the mcap crate's reader, with its
//! channels, schemas and a scene per camera frame; a log is never written over.

use std::collections::BTreeMap;

use host::{
    BrainConfig,
    io::log::{LogError, MatchLog, topics},
    simulation::{SimLoop, demo},
};
use sim::{Opponent, SimConfig};

fn scratch(name: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("cmunited-log-{name}-{}.mcap", std::process::id()));
    let _ = std::fs::remove_file(&p);
    p
}

#[test]
fn a_logged_match_reads_back_with_a_scene_per_frame() {
    let path = scratch("match");
    let rules = sim::RefereeConfig { half_duration_s: 3.0, ..demo::match_rules() };
    let mut lp = SimLoop::new(SimConfig::default(), &demo::match_setup(5), BrainConfig::default())
        .with_opponent(Opponent::from_name("chaser").expect("chaser"))
        .with_referee(rules);
    let mut log = MatchLog::create(&path).expect("create");
    let mut frames = 0;
    while !lp.finished() {
        let before = lp.frames;
        lp.step();
        if lp.frames == before {
            continue;
        }
        frames += 1;
        let t = lp.sim.time();
        log.detections(t, &lp.last_frame.expect("the frame the brain took")).expect("detections");
        let team = lp.brain.config().team;
        let path = lp.brain.world().ball_trajectory(0.5, 0.02);
        log.scene(t, lp.brain.world(), team, lp.attack_sign(team), path.as_ref()).expect("scene");
        log.commands(t, &lp.brain.output().commands).expect("commands");
    }
    log.event(lp.sim.time(), "full time").expect("event");
    let written = log.finish().expect("finish");
    assert_eq!(written, path);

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
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    let mut balls = 0;
    for m in mcap::MessageStream::new(&bytes).expect("messages") {
        let m = m.expect("a message");
        assert_eq!(m.channel.message_encoding, "json");
        let v: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
        if m.channel.topic == topics::SCENE {
            let entities = v["entities"].as_array().expect("entities");
            assert!(entities.iter().all(|e| e["frame_id"] == "field"));
            balls += usize::from(entities.iter().any(|e| e["id"] == "ball"));
            assert!(
                entities.iter().filter(|e| e["id"].as_str().is_some_and(|s| s.starts_with("ours/"))).count()
                    >= 4
            );
        }
        *count.entry(m.channel.topic.clone()).or_default() += 1;
    }
    // 6 s of play at 60 Hz.
    assert!(frames > 300, "{frames} frames");
    assert_eq!(count.get(topics::SCENE), Some(&frames), "{count:?}");
    assert_eq!(count.get(topics::DETECTIONS), Some(&frames));
    assert_eq!(count.get(topics::COMMANDS), Some(&frames));
    assert_eq!(count.get(topics::EVENTS), Some(&1));
    assert!(balls > frames * 9 / 10, "the ball in {balls} of {frames} scenes");
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count, 3 * frames as u64 + 1);

    // Never written over: the same path again is refused, the log unchanged.
    match MatchLog::create(&path) {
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
    let _ = std::fs::remove_dir_all(&dir);
}
