//! The `cmunited` binary: scenarios from the command line, their JSON summary, and refusals.

use std::process::Command;

fn cmunited(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cmunited")).args(args).output().expect("run cmunited")
}

fn scenario(name: &str) -> String {
    format!("{}/../sim/scenarios/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_scenario_prints_its_json_summary() {
    let out = cmunited(&["scenario", &scenario("goto.toml"), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one line of JSON");
    assert!((v["sim_time_s"].as_f64().expect("sim time") - 6.0).abs() < 0.01);
    assert!(v["wall_time_s"].as_f64().expect("wall time") > 0.0);
    assert_eq!(v["score"]["yellow"], 0);
    let events = v["events"].as_array().expect("events");
    assert!(events.iter().any(|e| e["type"] == "arrived" && e["robot"] == 0), "{events:?}");
    assert_eq!(v["robots"].as_array().expect("robots").len(), 1);
    assert!(v["ball"]["x"].is_number());
}

#[test]
fn the_seed_flag_changes_the_run() {
    let run = |seed: &str| {
        let out = cmunited(&["scenario", &scenario("intercept.toml"), "--json", "--seed", seed]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        (v["seed"].clone(), v["robots"][0]["x"].clone())
    };
    let (a, b) = (run("1"), run("2"));
    assert_eq!(a.0, 1);
    assert_eq!(b.0, 2);
    assert_eq!(a, run("1"), "same seed, same run");
    assert_ne!(a.1, b.1, "another seed, another run");
}

#[test]
fn a_bad_scenario_is_refused_with_the_key_named() {
    let dir = std::env::temp_dir().join(format!("cmunited-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("bad.toml");
    std::fs::write(&path, "duration_s = 2.0\nspeed = 3\n[ball]\nposition = [0.0, 0.0]\n").expect("write");
    let out = cmunited(&["scenario", path.to_str().expect("utf-8"), "--json"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("speed") && err.contains("bad.toml"), "{err}");
    assert!(out.stdout.is_empty(), "nothing ran");
    let out = cmunited(&["scenario", "/no/such/file.toml"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/file.toml"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn play_refuses_an_unknown_opponent() {
    let out = cmunited(&["play", "--opponent", "rusher"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("rusher"));
}

#[test]
fn calibrate_fits_the_example_points() {
    let points = format!("{}/config/calibration-points-example.toml", env!("CARGO_MANIFEST_DIR"));
    let out = cmunited(&["calibrate", &points]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cam = camera::Camera::parse(&String::from_utf8_lossy(&out.stdout)).expect("a calibration file");
    let truth = camera::Camera::overhead_default();
    assert!((cam.fx - truth.fx).abs() < 1.0 && (cam.position[2] - truth.position[2]).abs() < 0.01, "{cam:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("rms"));
    let out = cmunited(&["calibrate", "/no/points.toml"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/points.toml"));
}

#[test]
fn the_trace_carries_the_brains_ball_beside_the_truth() {
    let out = cmunited(&["scenario", &scenario("intercept.toml"), "--json", "--trace"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let traced: Vec<&serde_json::Value> =
        v["events"].as_array().expect("events").iter().filter(|e| e["type"] == "ball_estimate").collect();
    let frames = v["frames"].as_u64().expect("frames");
    assert_eq!(traced.len() as u64, frames, "one estimate per tick");
    // Seen while on the field (in a goal the robot that scored may stand over it), and near the
    // truth (the estimate is for a moment ~3 ms before the tick, and the robot's touches throw
    // it for a few frames: the median is what holds).
    let half_length = f64::from(proto::geom::FieldGeometry::ROBOCUP99.half_length());
    let on_field: Vec<_> = traced
        .iter()
        .filter(|e| e["true_position"][0].as_f64().is_some_and(|x| x.abs() < half_length))
        .collect();
    // The intercepting robot pushes the ball into the far goal after about 1.9 s (114 frames).
    assert!(on_field.len() >= 60, "on the field in {} of {frames}", on_field.len());
    let mut errors: Vec<f64> = on_field
        .iter()
        .filter(|e| e["seen"] == true)
        .map(|e| {
            let (p, q) = (&e["position"], &e["true_position"]);
            let d = |i: usize| p[i].as_f64().unwrap_or(f64::NAN) - q[i].as_f64().unwrap_or(f64::NAN);
            d(0).hypot(d(1))
        })
        .collect();
    assert!(
        errors.len() as f64 > 0.9 * on_field.len() as f64,
        "seen in {} of {}",
        errors.len(),
        on_field.len()
    );
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    assert!(median < 0.01, "median {median} m from the truth");
    // Without the flag, no trace.
    let out = cmunited(&["scenario", &scenario("intercept.toml"), "--json"]);
    let plain = String::from_utf8_lossy(&out.stdout);
    assert!(!plain.contains("ball_estimate"));
}

#[test]
fn numbers_outside_their_ranges_are_refused_with_the_range() {
    for (args, expect) in [
        (vec!["play", "--half-s", "1e12"], "at most 3600"),
        (vec!["fit-time", "--trials", "18446744073709551615"], "8 to 100000"),
        (vec!["tournament", "--matches", "0"], "--matches 0"),
        (vec!["tournament", "--shard", "2/2"], "--shard 2/2"),
        (vec!["tournament", "--us", "chasr"], "chasr"),
        (vec!["scenario", "/dev/zero"], "over 1048576 bytes: not a scenario"),
        (vec!["calibrate", "/dev/zero"], "over 1048576 bytes: not a points file"),
        (vec!["tournament", "--config", "/dev/zero"], "over 1048576 bytes: not a configuration"),
        (vec!["tournament", "--them-config", "/dev/zero"], "over 1048576 bytes: not a configuration"),
        (
            vec!["tournament", "--them", "chaser", "--them-config", "/dev/null"],
            "--them chaser is a simulator team",
        ),
        (vec!["tournament", "merge", "/dev/zero"], "over 1048576 bytes: not a tournament's --json output"),
    ] {
        let out = cmunited(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} was accepted");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}
