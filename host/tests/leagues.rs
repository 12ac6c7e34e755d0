//! The leagues' protocols over UDP on 127.0.0.1 (unicast): FIRASim (our `cmunited firasim`
//! client playing in our `cmunited sim-server`, a replacement placing the ball and a robot, bad
//! datagrams refused, the client's time from an `Environment` received to its `Commands`
//! sent), VSSReferee (commands into the game state, a placement back), SSL-vision (the
//! server's packets into our frames) and the SSL game controller.
//!
//! `cargo test -p host --test leagues -- --nocapture` prints the figures.

use std::{
    net::{SocketAddr, UdpSocket},
    process::{Command, Stdio},
    time::{Duration, Instant},
};

use host::{
    io::firasim::{Environment, Packet, wire},
    simulation::sim_server::{Pace, ServerConfig, SimServer},
};
use prost::Message;
use proto::geom::FieldGeometry;

/// A port free on the loopback now.
fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0").expect("bind").local_addr().expect("addr").port()
}

fn addr(port: u16) -> SocketAddr {
    SocketAddr::from(([127, 0, 0, 1], port))
}

fn kill_int(child: &std::process::Child) {
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-INT", &pid]).status().expect("kill").success());
}

#[test]
fn our_firasim_client_scores_in_our_sim_server_against_idle_in_30_s() {
    let dir = std::env::temp_dir().join(format!("cmunited-firasim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let log = dir.join("client.mcap");
    let _ = std::fs::remove_file(&log);
    let (vision, command) = (free_port(), free_port());
    let (v, c) = (addr(vision).to_string(), addr(command).to_string());
    let client = Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["firasim", "--color", "yellow", "--vision", &v, "--command", &c, "--log"])
        .arg(&log)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run the client");
    std::thread::sleep(Duration::from_millis(300));
    let server = Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["sim-server", "--opponent", "idle", "--lockstep", "--duration", "30"])
        .args(["--vision", &v, "--command", &c])
        .output()
        .expect("run the server");
    kill_int(&client);
    let client = client.wait_with_output().expect("the client");
    let (s_out, c_out) = (String::from_utf8_lossy(&server.stdout), String::from_utf8_lossy(&client.stdout));
    let c_err = String::from_utf8_lossy(&client.stderr);
    assert!(server.status.success(), "{}", String::from_utf8_lossy(&server.stderr));
    assert!(client.status.success(), "{c_err}");
    eprintln!("sim-server: {s_out}client: {c_out}");
    // The server's count: 30 s at 60 frames, a packet of ours for (nearly) each, and goals.
    let goals: u32 = s_out
        .split("goals yellow ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .expect("the goals printed");
    assert!(s_out.contains("frames 1799,") && s_out.contains("refused 0;"), "{s_out}");
    assert!(goals >= 1, "our team scores against idle through FIRASim's protocol: {s_out}");
    assert!(s_out.contains(": 0 blue"), "and concedes none: {s_out}");
    // The client took every frame it read (Ctrl-C may come before the last one or two) and
    // its log replays exactly.
    let ticks: usize = c_out
        .split("ticks ")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .and_then(|n| n.parse().ok())
        .expect("the ticks printed");
    assert!(ticks >= 1795 && c_out.contains(&format!("Environments {ticks} (refused 0)")), "{c_out}");
    let logged = host::io::log::LoggedMatch::read(&log).expect("the client's log");
    assert_eq!(logged.ticks.len(), ticks);
    assert_eq!(host::replay::replay(&logged, |_| {}).first_difference, None);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A server on the loopback publishing to a socket of the test's (and SSL-vision packets to
/// `ssl`); one frame stepped.
fn server_and_eyes_with(ssl: Option<SocketAddr>) -> (SimServer, UdpSocket) {
    server_with(ssl, None)
}

/// [`server_and_eyes_with`], one colour driven inside by `inside`.
fn server_with(
    ssl: Option<SocketAddr>,
    inside: Option<(host::simulation::tournament::Side, proto::msg::TeamColor)>,
) -> (SimServer, UdpSocket) {
    let eyes = UdpSocket::bind("127.0.0.1:0").expect("bind");
    eyes.set_read_timeout(Some(Duration::from_secs(5))).expect("timeout");
    let config = ServerConfig {
        field: FieldGeometry::VSS3,
        robots: 3,
        opponent: inside,
        vision: eyes.local_addr().expect("addr"),
        command: "127.0.0.1:0".parse().expect("addr"),
        ssl_vision: ssl,
        pace: Pace::RealTime,
        duration_s: None,
        seed: 1,
    };
    let mut server = SimServer::open(config).expect("a server");
    server.frame().expect("a frame");
    (server, eyes)
}

fn server_and_eyes() -> (SimServer, UdpSocket) {
    server_and_eyes_with(None)
}

/// The server's next frame's `Environment`.
fn next_environment_after(server: &mut SimServer, eyes: &UdpSocket) -> Environment {
    server.frame().expect("a frame");
    next_environment(eyes)
}

fn next_environment(eyes: &UdpSocket) -> Environment {
    let mut buf = vec![0; 16 * 1024];
    let n = eyes.recv(&mut buf).expect("an Environment");
    Environment::decode(&buf[..n]).expect("decode")
}

#[test]
fn a_replacement_places_the_ball_and_a_robot_and_bad_datagrams_are_refused() {
    let (mut server, eyes) = server_and_eyes();
    let first = next_environment(&eyes);
    let f = first.frame.as_ref().expect("a frame");
    assert_eq!((f.robots_yellow.len(), f.robots_blue.len()), (3, 3));
    assert_eq!(first.field.map(|f| (f.length, f.width)), Some((1.5f32.into(), 1.3f32.into())));
    let to = server.command_addr().expect("its port");
    let client = UdpSocket::bind("127.0.0.1:0").expect("bind");
    // Garbage, a command for a robot the team does not have, a ball off the field: refused.
    client.send_to(b"\xff\xff\xff\xff not protobuf", to).expect("send");
    let bad_id = Packet {
        cmd: Some(wire::Commands {
            robot_commands: vec![wire::Command {
                id: 7,
                yellowteam: true,
                wheel_left: 1.0,
                wheel_right: 1.0,
            }],
        }),
        replace: None,
    };
    client.send_to(&bad_id.encode_to_vec(), to).expect("send");
    let off = wire::Replacement {
        ball: Some(wire::BallReplacement { x: 9.0, ..Default::default() }),
        robots: vec![],
    };
    client.send_to(&Packet { cmd: None, replace: Some(off) }.encode_to_vec(), to).expect("send");
    // The ball at (0.3, -0.2) at rest, blue's robot 1 at (-0.4, 0.1) facing 90 degrees.
    let place = wire::Replacement {
        ball: Some(wire::BallReplacement { x: 0.3, y: -0.2, vx: 0.0, vy: 0.0 }),
        robots: vec![wire::RobotReplacement {
            position: Some(wire::Robot {
                robot_id: 1,
                x: -0.4,
                y: 0.1,
                orientation: 90.0,
                ..Default::default()
            }),
            yellowteam: false,
            turnon: true,
        }],
    };
    client.send_to(&Packet { cmd: None, replace: Some(place) }.encode_to_vec(), to).expect("send");
    std::thread::sleep(Duration::from_millis(50));
    server.frame().expect("a frame");
    let env = next_environment(&eyes);
    let f = env.frame.as_ref().expect("a frame");
    let ball = f.ball.expect("the ball");
    assert!((ball.x - 0.3).abs() < 0.005 && (ball.y + 0.2).abs() < 0.005, "{ball:?}");
    let r = f.robots_blue.iter().find(|r| r.robot_id == 1).expect("blue 1");
    assert!((r.x + 0.4).abs() < 0.005 && (r.y - 0.1).abs() < 0.005, "{r:?}");
    assert!((r.orientation - std::f64::consts::FRAC_PI_2).abs() < 0.02, "degrees in, radians out: {r:?}");
    let stats = server.stats();
    assert_eq!((stats.packets, stats.refused), (1, 3), "{stats:?}");
}

#[test]
fn the_client_answers_each_environment_with_its_commands_and_refuses_bad_ones() {
    use host::io::firasim::{FiraCommands, FiraVision};
    // The test is FIRASim: it sends Environments to the client's vision port and takes its
    // Packets on a command port of its own.
    let commands = UdpSocket::bind("127.0.0.1:0").expect("bind");
    commands.set_read_timeout(Some(Duration::from_secs(5))).expect("timeout");
    let mut source =
        FiraVision::open("127.0.0.1:0".parse().expect("addr"), FieldGeometry::VSS3, 3).expect("vision");
    let vision = source.local_addr().expect("its port");
    let mut sink =
        FiraCommands::open(commands.local_addr().expect("addr"), proto::msg::TeamColor::Blue, 0.026)
            .expect("sink");
    let (mut server, eyes) = server_and_eyes();
    let mut brain = host::Brain::new(host::BrainConfig {
        team: proto::msg::TeamColor::Blue,
        field: FieldGeometry::VSS3,
        robot: proto::geom::RobotModel::VSS,
        ..host::BrainConfig::default()
    });
    let fira = UdpSocket::bind("127.0.0.1:0").expect("bind");
    let game = proto::msg::GameState::new(proto::msg::GameCommand::Running, -1.0);
    // A bad datagram first: dropped and counted, no tick.
    fira.send_to(b"not an environment", vision).expect("send");
    let mut latencies = Vec::new();
    let mut buf = vec![0; 4096];
    for _ in 0..300 {
        server.frame().expect("a frame");
        let env = next_environment(&eyes).encode_to_vec();
        let sent = Instant::now();
        fira.send_to(&env, vision).expect("send");
        let frame = host::io::source::DetectionSource::next_detections(&mut source)
            .expect("vision")
            .expect("a frame");
        host::runtime::cycle(&mut brain, &frame, None, &game, &mut sink).expect("sent");
        let n = commands.recv(&mut buf).expect("a Packet");
        latencies.push(sent.elapsed());
        let packet = Packet::decode(&buf[..n]).expect("a Packet");
        let cmds = packet.cmd.expect("commands").robot_commands;
        assert_eq!(cmds.len(), 3, "a command for each of our robots");
        assert!(cmds.iter().all(|c| !c.yellowteam && c.wheel_left.is_finite() && c.wheel_right.is_finite()));
    }
    assert_eq!((source.stats().frames, source.stats().refused), (300, 1));
    // Without a referee the game follows FIRASim's score: an Environment with goals in it.
    let mut board = source.scoreboard();
    let scored = Environment { goals_yellow: 2, goals_blue: 1, ..next_environment_after(&mut server, &eyes) };
    fira.send_to(&scored.encode_to_vec(), vision).expect("send");
    host::io::source::DetectionSource::next_detections(&mut source).expect("vision").expect("a frame");
    let g = host::io::referee::GameSource::game(&mut board);
    assert_eq!((g.goals_yellow, g.goals_blue, g.command()), (2, 1, Ok(proto::msg::GameCommand::Running)));
    latencies.sort();
    eprintln!(
        "FIRASim client, Environment received to Commands sent (loopback, 300 frames): median {:?}, 99th percentile {:?}",
        latencies[150], latencies[297]
    );
}

#[test]
fn vssreferee_commands_change_the_game_state_and_a_restart_gets_our_placement() {
    use host::io::{
        referee::GameSource,
        vssref::{VssReferee, wire},
    };
    use proto::msg::{GameCommand, TeamColor};
    let placements = UdpSocket::bind("127.0.0.1:0").expect("bind");
    placements.set_read_timeout(Some(Duration::from_secs(5))).expect("timeout");
    let mut referee = VssReferee::open(
        "127.0.0.1:0".parse().expect("addr"),
        placements.local_addr().expect("addr"),
        TeamColor::Blue,
        3,
        FieldGeometry::VSS3,
        proto::geom::RobotModel::VSS,
    )
    .expect("a referee source");
    let to = referee.local_addr().expect("its port");
    let vssref = UdpSocket::bind("127.0.0.1:0").expect("bind");
    // Halted until it says anything.
    assert_eq!(referee.game().command(), Ok(GameCommand::Halt));
    let call = |foul: wire::Foul, color: wire::Color| {
        let c = wire::Command { foul: foul as i32, teamcolor: color as i32, ..Default::default() };
        vssref.send_to(&c.encode_to_vec(), to).expect("send");
        std::thread::sleep(Duration::from_millis(30));
    };
    call(wire::Foul::Kickoff, wire::Color::Blue);
    let g = referee.game();
    assert_eq!((g.command(), g.restart_team()), (Ok(GameCommand::Kickoff), Some(TeamColor::Blue)));
    // Our placement came back: blue's three robots in blue's half (−x), the keeper on its line.
    let mut buf = vec![0; 4096];
    let n = placements.recv(&mut buf).expect("our placement");
    let p = wire::Placement::decode(&buf[..n]).expect("a VSSRef_Placement");
    let frame = p.world.expect("a frame");
    assert_eq!((frame.team_color, frame.robots.len()), (wire::Color::Blue as i32, 3));
    assert!(frame.robots.iter().all(|r| r.x < 0.0), "{frame:?}");
    assert!(frame.robots[0].x < -0.6, "the keeper in our goal area: {frame:?}");
    // Game on, then a datagram that is not a command (the game stays), then halt.
    call(wire::Foul::GameOn, wire::Color::None);
    let g = referee.game();
    assert_eq!(
        (g.command(), g.restart_team()),
        (Ok(GameCommand::Running), Some(TeamColor::Blue)),
        "blue's kickoff taken"
    );
    vssref.send_to(b"\x08\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff", to).expect("send");
    std::thread::sleep(Duration::from_millis(30));
    assert_eq!(referee.game().command(), Ok(GameCommand::Running));
    call(wire::Foul::Halt, wire::Color::None);
    assert_eq!(referee.game().command(), Ok(GameCommand::Halt));
    assert_eq!(referee.counts(), (3, 1, 1), "commands taken, refused, placements sent");
}

#[test]
fn the_sim_servers_ssl_vision_packets_make_our_detection_frames() {
    use host::io::{source::DetectionSource, ssl::SslVision};
    let mut vision =
        SslVision::open("127.0.0.1:0".parse().expect("addr"), FieldGeometry::VSS3, 16).expect("vision");
    let (mut server, eyes) = server_and_eyes_with(vision.local_addr());
    let env = next_environment(&eyes);
    let frame = vision.next_detections().expect("vision").expect("a frame");
    // The same ball and robots as the Environment, in metres; the geometry with the first frame.
    let f = env.frame.expect("a frame");
    let ball = f.ball.expect("the ball");
    assert!(
        (f64::from(frame.ball.x_m) - ball.x).abs() < 1e-3
            && (f64::from(frame.ball.y_m) - ball.y).abs() < 1e-3
    );
    assert_eq!(frame.robots().len(), 6);
    for r in &f.robots_yellow {
        let ours = frame
            .robots()
            .iter()
            .find(|d| d.id() == Some(r.robot_id as u8) && d.team() == Some(proto::msg::TeamColor::Yellow))
            .expect("each robot");
        assert!((f64::from(ours.x_m) - r.x).abs() < 1e-3 && (f64::from(ours.y_m) - r.y).abs() < 1e-3);
    }
    let g = vision.geometry.expect("the geometry");
    assert!((g.length - 1.5).abs() < 1e-6 && (g.goal_width - 0.4).abs() < 1e-6, "{g:?}");
    server.frame().expect("a frame");
    assert!(vision.next_detections().expect("vision").is_some(), "a frame a frame");
    assert_eq!(vision.refused(), 0);
}

#[test]
fn the_ssl_game_controllers_messages_change_the_game_state_over_udp() {
    use host::io::{
        referee::GameSource,
        ssl::{SslReferee, wire},
    };
    use proto::msg::{GameCommand, TeamColor};
    let mut referee = SslReferee::open("127.0.0.1:0".parse().expect("addr"), proto::msg::GameState::RUNNING)
        .expect("a referee source");
    let to = referee.local_addr().expect("its port");
    assert_eq!(referee.game().command(), Ok(GameCommand::Halt), "halted until it says");
    let gc = UdpSocket::bind("127.0.0.1:0").expect("bind");
    let team = |score: u32| wire::TeamInfo { name: "t".into(), score, goalkeeper: 0 };
    let send = |c: wire::RefereeCommand| {
        let m = wire::Referee {
            packet_timestamp: 1,
            stage: 1,
            command: c as i32,
            command_counter: 1,
            command_timestamp: 1,
            yellow: team(1),
            blue: team(0),
            designated_position: None,
            blue_team_on_positive_half: Some(false),
        };
        gc.send_to(&m.encode_to_vec(), to).expect("send");
        std::thread::sleep(Duration::from_millis(30));
    };
    send(wire::RefereeCommand::PrepareKickoffYellow);
    let g = referee.game();
    assert_eq!(
        (g.command(), g.restart_team(), g.goals_yellow),
        (Ok(GameCommand::Kickoff), Some(TeamColor::Yellow), 1)
    );
    assert_eq!(g.yellow_attacks, -1, "blue on the negative half: yellow attacks -x");
    send(wire::RefereeCommand::NormalStart);
    let g = referee.game();
    assert_eq!(
        (g.command(), g.restart_team()),
        (Ok(GameCommand::Running), Some(TeamColor::Yellow)),
        "yellow's kickoff taken"
    );
    gc.send_to(b"garbage", to).expect("send");
    std::thread::sleep(Duration::from_millis(30));
    assert_eq!(referee.game().command(), Ok(GameCommand::Running), "a bad datagram changes nothing");
    assert_eq!(referee.counts(), (2, 1));
}

#[test]
fn a_brain_of_ours_drives_one_colour_inside_the_server() {
    use host::{simulation::tournament::Side, strategy::Variant};
    let (mut server, eyes) =
        server_with(None, Some((Side::Variant(Variant::Full), proto::msg::TeamColor::Blue)));
    let first = next_environment(&eyes).frame.expect("a frame");
    for _ in 0..120 {
        server.frame().expect("a frame");
        let _ = next_environment(&eyes);
    }
    server.frame().expect("a frame");
    let last = next_environment(&eyes).frame.expect("a frame");
    let moved = |a: &[wire::Robot], b: &[wire::Robot]| {
        a.iter().zip(b).map(|(p, q)| (p.x - q.x).hypot(p.y - q.y)).fold(0.0, f64::max)
    };
    assert!(moved(&first.robots_blue, &last.robots_blue) > 0.05, "blue, our brain inside, plays");
    assert!(moved(&first.robots_yellow, &last.robots_yellow) < 0.01, "yellow, driven by nobody, stands");
}

#[test]
fn fit_time_fits_t_hat_on_goto_runs_over_firasims_protocol() {
    let (vision, command) = (free_port(), free_port());
    let (v, c) = (addr(vision).to_string(), addr(command).to_string());
    let server = Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args(["sim-server", "--opponent", "idle", "--lockstep", "--vision", &v, "--command", &c])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run the server");
    std::thread::sleep(Duration::from_millis(300));
    let fit = Command::new(env!("CARGO_BIN_EXE_cmunited"))
        .args([
            "fit-time",
            "--firasim",
            "--color",
            "yellow",
            "--trials",
            "24",
            "--vision",
            &v,
            "--command",
            &c,
        ])
        .output()
        .expect("run fit-time");
    kill_int(&server);
    let server = server.wait_with_output().expect("the server");
    let out = String::from_utf8_lossy(&fit.stdout);
    assert!(fit.status.success(), "{}{out}", String::from_utf8_lossy(&fit.stderr));
    assert!(server.status.success(), "{}", String::from_utf8_lossy(&server.stderr));
    eprintln!("{out}");
    // Nearly every run arrives and settles, and four finite coefficients come out.
    let finished: u64 = out
        .split("pose (FIRASim): ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .expect("the runs that finished");
    assert!(finished >= 20, "{out}");
    let coefficients: Vec<f64> = out
        .split("coefficients: [")
        .nth(1)
        .and_then(|r| r.split(']').next())
        .map(|r| r.split(", ").filter_map(|x| x.parse().ok()).collect())
        .expect("the coefficients");
    assert_eq!(coefficients.len(), 4, "{out}");
    assert!(coefficients[1] > 0.1 && coefficients[1] < 10.0, "seconds a metre: {out}");
}

#[test]
#[cfg_attr(
    multicast_missing,
    ignore = "multicast does not loop back on this machine (REQUIRE_MULTICAST=1 or CI runs it)"
)]
fn two_clients_on_one_machine_both_hear_firasims_multicast() {
    use host::io::{firasim::FiraVision, source::DetectionSource};
    // FIRASim's group, on a port of the test's own; two clients (one a colour) share it.
    let group: SocketAddr = format!("224.0.0.1:{}", free_port()).parse().expect("addr");
    let mut yellow = FiraVision::open(group, FieldGeometry::VSS3, 3).expect("the first client");
    let mut blue = FiraVision::open(group, FieldGeometry::VSS3, 3).expect("the second, on the same port");
    let (mut server, eyes) = server_and_eyes();
    let env = next_environment(&eyes);
    let fira = host::io::udp::sender(group).expect("a sender");
    fira.send_to(&env.encode_to_vec(), group).expect("published");
    for client in [&mut yellow, &mut blue] {
        let f = client.next_detections().expect("vision").expect("a frame");
        assert_eq!(f.robots().len(), 6);
    }
    server.frame().expect("a frame");
}

#[test]
fn ssl_vision_over_udp_merges_two_cameras_and_counts_what_it_refuses() {
    use host::io::{
        source::DetectionSource,
        ssl::{SslVision, wire},
    };
    let mut vision =
        SslVision::open("127.0.0.1:0".parse().expect("addr"), FieldGeometry::ROBOCUP99, 16).expect("vision");
    let to = vision.local_addr().expect("its port");
    let sslvision = UdpSocket::bind("127.0.0.1:0").expect("bind");
    let camera = |id: u32, t: f64, robot: u32, x_mm: f32| wire::WrapperPacket {
        detection: Some(wire::DetectionFrame {
            frame_number: 1,
            t_capture: t,
            t_sent: t,
            camera_id: id,
            balls: vec![],
            robots_yellow: vec![wire::DetectionRobot {
                confidence: 0.9,
                robot_id: Some(robot),
                x: x_mm,
                y: 0.0,
                orientation: Some(0.0),
                pixel_x: 0.0,
                pixel_y: 0.0,
            }],
            robots_blue: vec![],
        }),
        geometry: None,
    };
    let send = |bytes: &[u8]| {
        sslvision.send_to(bytes, to).expect("send");
    };
    send(&camera(0, 5.0, 0, -900.0).encode_to_vec());
    send(&camera(1, 5.004, 1, 900.0).encode_to_vec());
    // Not protobuf, and protobuf of another message (a FIRASim Environment): refused, counted.
    send(b"\xff\xfe not protobuf");
    let (_server, eyes) = server_and_eyes();
    send(&next_environment(&eyes).encode_to_vec());
    send(&camera(0, 5.016, 0, -900.0).encode_to_vec());
    let first = vision.next_detections().expect("vision").expect("a frame");
    assert_eq!(first.robots().len(), 1, "camera 0 alone at first");
    let both = vision.next_detections().expect("vision").expect("a frame");
    let ids: Vec<_> = both.robots().iter().map(|r| r.id()).collect();
    assert_eq!(ids, vec![Some(0), Some(1)], "the round of both cameras: {both:?}");
    assert!((both.robots()[1].x_m - 0.9).abs() < 1e-6, "mm into m");
    assert_eq!(vision.refused(), 2);
}
