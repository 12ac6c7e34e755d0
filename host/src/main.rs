//! `cmunited`: the CMUnited-99 host. With no arguments it plays the embedded default: a 5 v 5
//! match on the simulator against its `chaser` team.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(name = "cmunited", about = "CMUnited-99 small-size robot soccer host", version)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// More diagnostics on stderr: -v notices, -vv details (warnings and errors always).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Play a simulated match: our brain (yellow) against one of the simulator's teams.
    Play {
        /// Seed of every random draw in the simulator.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// The opponent: idle, chaser or wall.
        #[arg(long, default_value = "chaser")]
        opponent: String,
        /// Robots a side (1 to 5).
        #[arg(long, default_value_t = 5)]
        robots: u8,
        /// Length of each of the two halves, s of sim time.
        #[arg(long, default_value_t = 60.0)]
        half_s: f64,
        /// What our brain sees: the simulator's detections, or its rendered camera pixels
        /// through our vision.
        #[arg(long, value_enum, default_value_t = Seeing::Detections)]
        vision: Seeing,
        #[command(flatten)]
        viewer: ViewerArgs,
    },
    /// Run one scenario file headless and print its summary.
    Scenario {
        /// The scenario (TOML; see sim/README.md).
        file: PathBuf,
        /// Override the scenario's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Print the summary as one line of JSON.
        #[arg(long)]
        json: bool,
        /// Add the brain's ball at every tick, beside the true ball, to the events
        /// (`ball_estimate`).
        #[arg(long)]
        trace: bool,
        /// What our brain sees.
        #[arg(long, value_enum, default_value_t = Seeing::Detections)]
        vision: Seeing,
    },
    /// Fit a camera calibration to known field points and the pixels where they are seen.
    Calibrate {
        /// The points (TOML: `[[point]]` tables with `field = [x, y, z]`, `pixel = [u, v]`).
        points: PathBuf,
        /// A first guess (a calibration file); default: 3 m above the centre, looking down.
        #[arg(long)]
        initial: Option<PathBuf>,
        /// Where to write the fitted calibration; default: print it.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Fit T̂'s coefficients (section 2.1) to goto runs on the simulator by least squares.
    FitTime {
        /// Random start and target pairs to run.
        #[arg(long, default_value_t = 400)]
        trials: u64,
        /// Seed of the first trial.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Fit on goto runs in FIRASim (or our sim-server) over its protocol instead of on our
        /// simulator: `--firasim` with `firasim`'s `--color`, `--vision`, `--command`,
        /// `--preset` and `--config`.
        #[arg(long)]
        firasim: bool,
        #[command(flatten)]
        fira: FiraLinkArgs,
    },
    /// Play many seeded matches between two teams in parallel and print the table; or merge the
    /// JSON outputs of shards (`tournament merge A.json B.json ...`).
    #[command(args_conflicts_with_subcommands = true)]
    Tournament {
        #[command(subcommand)]
        merge: Option<Merge>,
        #[command(flatten)]
        args: TournamentArgs,
    },
    /// The real field: camera frames (a V4L2 device, or a recorded frames file replayed as fast
    /// as it reads) → vision → brain → serial radio, one command frame per frame, the match
    /// logged; Ctrl-C ends it after the tick in hand, the log closed whole.
    Match(MatchArgs),
    /// Play in FIRASim, the Very Small Size league's simulator (or anything speaking its
    /// protocol, `sim-server` too): its `Environment` in (UDP, multicast by default) → brain →
    /// its `Commands` out, wheel speeds in rad/s, one packet a frame; the match logged; Ctrl-C
    /// ends it.
    Firasim(FirasimArgs),
    /// Our simulator as a FIRASim server: `Environment` published each camera frame (60 Hz),
    /// `Packet`s taken (wheel speeds through our radio model and the robots' firmware; ball and
    /// robot replacements). Ctrl-C ends it.
    SimServer(SimServerArgs),
    /// One stage of `match` as its own process on the process bus (iceoryx2, services named
    /// `<bus-prefix>/detections`, `/commands`): `vision` (camera → detections), `brain`
    /// (detections → commands, the match logged), `radio` (commands → serial radio). Each takes
    /// `match`'s options and configuration; each can stop and start again while the others run.
    /// The bus keeps no history: a recorded frames file is published as fast as it reads, and a
    /// frame no brain has taken in time is dropped (a camera's rate is the pace).
    Node {
        /// The stage.
        #[arg(value_enum)]
        stage: Stage,
        /// The prefix of the bus's service names (two stacks on one machine take two).
        #[arg(long, default_value = host::io::bus::DEFAULT_PREFIX)]
        bus_prefix: String,
        #[command(flatten)]
        args: MatchArgs,
    },
    /// Run the brain again on a match log's inputs and report the first tick whose commands
    /// differ from the logged ones (none, for a log of this build: the brain is deterministic).
    /// Exits as `cmp` does: 0 no difference, 1 a difference, 2 trouble (not a match log,
    /// unreadable, or cut short: its whole ticks are replayed first).
    Replay {
        /// The log (`.mcap`, from `play` or `match`).
        log: PathBuf,
    },
    /// The configuration file: `--print` writes every key with its default (a starting file);
    /// `--check FILE` reads one, refusing an unknown key or a bad value with the key named, and
    /// prints it whole.
    Config {
        /// Print the defaults.
        #[arg(long)]
        print: bool,
        /// Check this file and print it with the defaults filled in.
        #[arg(long, conflicts_with = "print")]
        check: Option<PathBuf>,
    },
    /// For a robot on the bench: through the serial radio at PORT, each robot in turn turns its
    /// wheels forward, then back, then stops (no kick unless asked); prints what came back.
    RadioTest {
        /// The radio's serial port (`/dev/ttyUSB0`, `/dev/serial/by-id/...`).
        port: String,
        /// Only this robot (default: robots 0 to 4 in turn).
        #[arg(long)]
        robot: Option<u8>,
        /// Baud rate, bit/s.
        #[arg(long, default_value_t = 115_200)]
        baud: u32,
        /// The team's link id (the robots' firmware listens to one).
        #[arg(long, default_value_t = 0)]
        link: u8,
        /// Wheel surface speed, m/s (at most 0.5 on the bench).
        #[arg(long, default_value_t = 0.2)]
        speed: f32,
        /// Kick once halfway through each robot's turn, at this strength (0 to 1).
        #[arg(long)]
        kick: Option<f32>,
    },
    /// The thinnest closed loop: one robot drives to the ball through camera, brain (eq. 1),
    /// proto frames, radio and the real firmware core.
    Chase {
        /// Seed of every random draw in the simulator.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
}

/// `match`.
#[derive(Debug, clap::Args)]
struct MatchArgs {
    /// The camera: a V4L2 device (`/dev/video0`) or a recorded frames file; default: the
    /// configuration's `match.camera`.
    #[arg(long)]
    camera: Option<PathBuf>,
    /// What sees the field: `camera` (our vision on `--camera`, the default) or `ssl` /
    /// `ssl:ADDR` (SSL-vision's detections, its cameras merged; by default from 224.5.23.2:10006).
    #[arg(long, default_value = "camera")]
    vision: String,
    /// Where the SSL game controller publishes, for `--referee ssl`.
    #[arg(long, default_value = host::io::ssl::REFEREE_ADDR)]
    referee_addr: std::net::SocketAddr,
    /// The radio's serial port; default: the configuration's `radio.port`.
    #[arg(long)]
    radio: Option<String>,
    /// Our team's colour (or `team` in the configuration: one of them must say).
    #[arg(long, value_enum)]
    color: Option<Color>,
    /// The side of our goal, as the camera sees the field (left: −x); or `match.side` in the
    /// configuration: one of them must say.
    #[arg(long, value_enum)]
    side: Option<host::config::GoalSide>,
    /// The configuration (TOML, `cmunited config --print`): the brain, `[match]`, `[radio]`.
    #[arg(long)]
    config: Option<PathBuf>,
    /// The camera's calibration (TOML, `cmunited calibrate`); default: the configuration's, or
    /// the simulator's.
    #[arg(long)]
    calibration: Option<PathBuf>,
    /// The colour calibration (TOML); default: the configuration's, or the simulator's.
    #[arg(long)]
    colors: Option<PathBuf>,
    /// Baud rate, bit/s; default: the configuration's (115200).
    #[arg(long)]
    baud: Option<u32>,
    /// The team's radio link id; default: the configuration's (0).
    #[arg(long)]
    link: Option<u8>,
    /// The match log to write (never over an existing file); default
    /// `<match.log_dir>/match-<unix ms>.mcap` (`logs/`).
    #[arg(long)]
    log: Option<PathBuf>,
    /// Where the game state comes from: `none` (play runs throughout), `operator` (calls typed
    /// on standard input, a line each: halt, stop, kickoff yellow|blue, run, goal yellow|blue;
    /// halted until the first), `bus` (`node brain` only: what `node referee` publishes);
    /// default: the configuration's `match.referee` (none).
    #[arg(long, value_enum)]
    referee: Option<host::io::referee::RefereeKind>,
    #[command(flatten)]
    viewer: ViewerArgs,
}

/// A link to FIRASim (or our `sim-server`): `firasim`'s and `fit-time --firasim`'s.
#[derive(Debug, Clone, clap::Args)]
struct FiraLinkArgs {
    /// Our colour (FIRASim's yellow defends +x, blue −x); `firasim` and `fit-time --firasim`
    /// need it.
    #[arg(long, value_enum)]
    color: Option<Color>,
    /// Where FIRASim publishes its `Environment` (a multicast group is joined).
    #[arg(long, default_value = host::io::firasim::VISION_ADDR)]
    vision: std::net::SocketAddr,
    /// FIRASim's command port.
    #[arg(long, default_value = host::io::firasim::COMMAND_ADDR)]
    command: std::net::SocketAddr,
    /// The field: vss3 or vss5 (its robots a team: 3 or 5).
    #[arg(long, default_value = "vss3")]
    preset: String,
    /// The brain's configuration (TOML; `[robot]` defaults to FIRASim's VSS robot).
    #[arg(long)]
    config: Option<PathBuf>,
}

impl FiraLinkArgs {
    /// Our team, which must be said.
    fn team(&self) -> Result<proto::msg::TeamColor> {
        match self.color {
            Some(Color::Yellow) => Ok(proto::msg::TeamColor::Yellow),
            Some(Color::Blue) => Ok(proto::msg::TeamColor::Blue),
            None => anyhow::bail!("no team colour: give --color yellow or --color blue"),
        }
    }
}

/// `firasim`'s options.
#[derive(Debug, Clone, clap::Args)]
struct FirasimArgs {
    #[command(flatten)]
    link: FiraLinkArgs,
    /// Take the game state from VSSReferee, listening for its commands here (`--referee`
    /// alone: its default group); without it play runs throughout.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = host::io::vssref::COMMAND_ADDR)]
    referee: Option<std::net::SocketAddr>,
    /// Where our placements for VSSReferee's restarts go.
    #[arg(long, default_value = host::io::vssref::PLACEMENT_ADDR)]
    placement: std::net::SocketAddr,
    /// The match log to write (never over an existing file); default `logs/firasim-<ms>.mcap`.
    #[arg(long)]
    log: Option<PathBuf>,
}

/// `sim-server`'s options.
#[derive(Debug, Clone, clap::Args)]
struct SimServerArgs {
    /// The field: vss3 or vss5 (3 or 5 robots a team).
    #[arg(long, default_value = "vss3")]
    preset: String,
    /// The team driving one colour inside the server: one of the simulator's (idle, chaser,
    /// wall) or a brain of ours (full, no-spar, no-decision, cmu97); none: both colours from
    /// outside.
    #[arg(long, default_value = "none")]
    opponent: String,
    /// The colour the simulator's team drives.
    #[arg(long, value_enum, default_value = "blue")]
    opponent_color: Color,
    /// Where the `Environment`s go.
    #[arg(long, default_value = host::io::firasim::VISION_ADDR)]
    vision: std::net::SocketAddr,
    /// Where `Packet`s are taken (all interfaces, FIRASim's port, by default).
    #[arg(long, default_value = "0.0.0.0:20011")]
    command: std::net::SocketAddr,
    /// Also publish each frame as SSL-vision does (`SSL_WrapperPacket`), here (`--ssl-vision`
    /// alone: SSL-vision's group, 224.5.23.2:10006).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = host::io::ssl::VISION_ADDR)]
    ssl_vision: Option<std::net::SocketAddr>,
    /// Step as fast as the clients answer (each frame waits for every outside colour's
    /// commands, at most 0.5 s) instead of at real time.
    #[arg(long)]
    lockstep: bool,
    /// Simulated seconds to run (default: until Ctrl-C).
    #[arg(long)]
    duration: Option<f64>,
    /// Seed of every random draw in the simulator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

/// The live viewer's options (`play`, `match`, `node viewer`).
#[derive(Debug, Clone, clap::Args)]
struct ViewerArgs {
    /// Serve the live viewer on this address (a page to open in a browser; `--viewer` alone:
    /// 127.0.0.1:8099; port 0: any free port, printed). With it, `play` runs at real time.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = host::io::viewer::DEFAULT_ADDR)]
    viewer: Option<std::net::SocketAddr>,
    /// Let the viewer serve an address off this machine's loopback (the whole network can
    /// then watch).
    #[arg(long)]
    viewer_public: bool,
}

impl ViewerArgs {
    /// The viewer asked for (`--viewer`, else `configured`), serving (its address printed), for
    /// a match on `field`.
    fn serve(
        &self,
        configured: Option<std::net::SocketAddr>,
        field: &proto::geom::FieldGeometry,
    ) -> Result<Option<host::io::viewer::Viewer>> {
        self.viewer.or(configured).map(|addr| self.serve_on(addr, field)).transpose()
    }

    /// The viewer serving on `addr` (its address printed).
    fn serve_on(
        &self,
        addr: std::net::SocketAddr,
        field: &proto::geom::FieldGeometry,
    ) -> Result<host::io::viewer::Viewer> {
        let v = host::io::viewer::Viewer::serve(addr, self.viewer_public, field)?;
        println!("viewer: {}", v.url());
        Ok(v)
    }
}

/// `tournament merge`.
#[derive(Debug, Subcommand)]
enum Merge {
    /// Merge the `--json` outputs of a tournament's shards into its table.
    Merge {
        /// The shard outputs (one JSON line each).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the merged table as one line of JSON.
        #[arg(long)]
        json: bool,
        /// Write a chart of the goal difference per match (SVG).
        #[arg(long)]
        plot: Option<PathBuf>,
    },
}

/// `tournament`'s options.
#[derive(Debug, clap::Args)]
struct TournamentArgs {
    /// Our team: a variant (full, no-spar, no-decision, cmu97) or a simulator team (chaser,
    /// wall, idle).
    #[arg(long, default_value = "full")]
    us: String,
    /// Their team (the same names).
    #[arg(long, default_value = "chaser")]
    them: String,
    /// Matches to play (match i uses seed S + i).
    #[arg(long, default_value_t = 100)]
    matches: u64,
    /// Seed of match 0.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Length of each of the two halves, s of sim time.
    #[arg(long, default_value_t = 120.0)]
    half_s: f64,
    /// Robots a side (1 to 5).
    #[arg(long, default_value_t = 5)]
    robots: u8,
    /// The field: robocup99, vss3 or vss5.
    #[arg(long, default_value = "robocup99")]
    preset: String,
    /// Threads (default: the machine's cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Play only the matches with i mod K = I (I/K).
    #[arg(long, default_value = "0/1")]
    shard: String,
    /// Print the table as one line of JSON.
    #[arg(long)]
    json: bool,
    /// Write a chart of the goal difference per match (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Our brain's configuration (TOML; keys left out keep their defaults; the variant given
    /// by --us replaces its strategy.variant).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Their brain's configuration when they are a variant (the same form as --config; the
    /// defaults without it).
    #[arg(long)]
    them_config: Option<PathBuf>,
}

/// A team colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Color {
    /// Yellow.
    Yellow,
    /// Blue.
    Blue,
}

/// A stage of the match-day loop, for `node`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Stage {
    /// Camera frames → vision → detections on the bus.
    Vision,
    /// Detections from the bus → brain → commands on the bus; the match logged.
    Brain,
    /// Commands from the bus → the serial radio.
    Radio,
    /// An operator's referee calls, a line each on standard input → the game state on the bus
    /// (for `node brain --referee bus`).
    Referee,
    /// The brain's pictures from the bus → the live viewer (`--viewer ADDR`, default
    /// 127.0.0.1:8099).
    Viewer,
}

/// What our brain sees on the simulator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Seeing {
    /// The camera model's detections (noise, misses, latency).
    Detections,
    /// Rendered camera frames through our vision (CMVision pipeline, calibrated camera).
    Pixels,
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => tracing::Level::WARN,
        1 => tracing::Level::INFO,
        2 => tracing::Level::DEBUG,
        _ => tracing::Level::TRACE,
    };
    let colour = std::io::IsTerminal::is_terminal(&std::io::stderr());
    tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .with_max_level(level)
        .with_target(false)
        .with_ansi(colour)
        .init();
    let default = Command::Play {
        seed: 0,
        opponent: "chaser".into(),
        robots: 5,
        half_s: 60.0,
        vision: Seeing::Detections,
        viewer: ViewerArgs { viewer: None, viewer_public: false },
    };
    match cli.command.unwrap_or(default) {
        Command::Play { seed, opponent, robots, half_s, vision, viewer } => {
            play::play(seed, &opponent, robots, half_s, vision == Seeing::Pixels, &viewer)
        }
        Command::Scenario { file, seed, json, trace, vision } => {
            play::scenario(&file, seed, json, trace, vision == Seeing::Pixels)
        }
        Command::Chase { seed } => play::chase(seed),
        Command::RadioTest { port, robot, baud, link, speed, kick } => {
            radio_test(&port, robot, baud, link, speed, kick)
        }
        Command::Match(args) => field_match(&args),
        Command::Firasim(args) => firasim_client(&args),
        Command::SimServer(args) => play::sim_server(&args),
        Command::Node { stage, bus_prefix, args } => node::run(stage, &bus_prefix, &args),
        Command::Config { print, check } => {
            let config = match check {
                Some(path) => host::config::HostConfig::load(&path).map_err(anyhow::Error::msg)?,
                None if print => host::config::HostConfig::default(),
                None => anyhow::bail!("config: give --print, or --check FILE"),
            };
            print!("{}", config.to_toml()?);
            Ok(())
        }
        Command::Replay { log } => replay(&log).or_else(|e| {
            eprintln!("Error: {e:#}");
            std::process::exit(2)
        }),
        Command::Tournament { merge: Some(Merge::Merge { files, json, plot }), .. } => {
            play::merge(&files, json, plot.as_deref())
        }
        Command::Tournament { merge: None, args } => play::tournament(&args),
        Command::FitTime { trials, seed, firasim, fira } => {
            if firasim {
                play::fit_time_firasim(trials, seed, &fira)
            } else {
                play::fit_time(trials, seed)
            }
        }
        Command::Calibrate { points, initial, out } => calibrate(&points, initial.as_deref(), out.as_deref()),
    }
}

/// A flag that Ctrl-C (or SIGTERM) sets, for a loop to end on after the step in hand.
fn stop_on_ctrl_c() -> Result<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed))
        .context("cannot watch for Ctrl-C")?;
    Ok(stop)
}

/// The configuration file at `path`, or the defaults without one.
fn host_config(path: Option<&std::path::Path>) -> Result<host::config::HostConfig> {
    match path {
        Some(p) => host::config::HostConfig::load(p).map_err(anyhow::Error::msg),
        None => Ok(host::config::HostConfig::default()),
    }
}

/// A new log's path in `dir` (created if need be): `<dir>/<what>-<unix ms>.mcap`.
fn new_log_path(dir: &std::path::Path, what: &str) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?;
    let stamp =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis());
    Ok(dir.join(format!("{what}-{stamp}.mcap")))
}

/// `replay`: exits 1 on a difference, 2 on a log cut short (the caller exits 2 on an error).
fn replay(path: &std::path::Path) -> Result<()> {
    use host::io::log::LoggedMatch;
    let log = LoggedMatch::read(path)?;
    let bar = indicatif::ProgressBar::new(log.ticks.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} ticks, {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let report = host::replay::replay(&log, |i| {
        if i % 256 == 0 {
            bar.set_position(i as u64);
        }
    });
    bar.finish_and_clear();
    let written =
        if log.version.is_empty() { String::new() } else { format!(", written by host {}", log.version) };
    println!("{}: {} ticks{written}", path.display(), log.ticks.len());
    if let Some(d) = report.first_difference {
        println!("first difference at tick {} (t = {:.3} s):", d.tick, d.t_s);
        for (name, set) in [("logged", &d.logged), ("replayed", &d.replayed)] {
            let commands: Vec<String> = set
                .commands()
                .iter()
                .map(|c| {
                    let kick = c.kick().map_or(String::new(), |k| format!(" kick {k}"));
                    format!("{}: {} {}{kick}", c.robot_id, c.left_m_s, c.right_m_s)
                })
                .collect();
            println!("  {name:8} t {} s: {}", set.t_s, commands.join(", "));
        }
        std::process::exit(1);
    }
    println!("replayed {} ticks: no difference", report.ticks);
    if let Some(why) = &log.cut_short {
        eprintln!(
            "error: {}: cut short ({why}); the {} whole ticks before replayed",
            path.display(),
            report.ticks
        );
        std::process::exit(2);
    }
    Ok(())
}

/// What `match` and its stages read from the configuration file and the flags.
struct FieldSetup {
    file: host::config::HostConfig,
}

impl FieldSetup {
    fn read(a: &MatchArgs) -> Result<Self> {
        Ok(Self { file: host_config(a.config.as_deref())? })
    }

    /// The brain's configuration with our colour, and the game state with our side.
    fn brain(
        &self,
        a: &MatchArgs,
    ) -> Result<(host::BrainConfig, proto::msg::GameState, host::config::GoalSide)> {
        use host::config::GoalSide;
        use proto::msg::{GameCommand, GameState, TeamColor};
        let file = &self.file;
        let mut brain_config = file.brain;
        brain_config.team = match a.color {
            Some(Color::Yellow) => TeamColor::Yellow,
            Some(Color::Blue) => TeamColor::Blue,
            None if file.team_given => file.brain.team,
            None => anyhow::bail!("no team colour: give --color, or `team` in the configuration"),
        };
        let side = match a.side {
            Some(side) => side,
            None => file.field_match.side.ok_or_else(|| {
                anyhow::anyhow!("no side for our goal: give --side, or `side` in the configuration's [match]")
            })?,
        };
        // Our goal on the left: we attack +x; the game state says where yellow attacks.
        let ours = if side == GoalSide::Left { 1.0 } else { -1.0 };
        let yellow_attacks = if brain_config.team == TeamColor::Yellow { ours } else { -ours };
        Ok((brain_config, GameState::new(GameCommand::Running, yellow_attacks), side))
    }

    /// The referee asked for (`--referee`, else the configuration's), for a game whose sides
    /// are those of `sides`; `bus` only where the stage has one.
    fn referee(
        &self,
        a: &MatchArgs,
        sides: proto::msg::GameState,
        bus: Option<&host::io::bus::Bus>,
    ) -> Result<Box<dyn host::io::referee::GameSource>> {
        use host::io::referee::{BusGame, Operator, RefereeKind};
        Ok(match a.referee.unwrap_or(self.file.field_match.referee) {
            RefereeKind::None => Box::new(sides),
            RefereeKind::Operator => Box::new(Operator::stdin(sides)),
            RefereeKind::Ssl => Box::new(
                host::io::ssl::SslReferee::open(a.referee_addr, sides)
                    .with_context(|| format!("SSL game controller on {}", a.referee_addr))?,
            ),
            RefereeKind::Bus => match bus {
                Some(bus) => Box::new(BusGame::new(bus, sides)?),
                None => anyhow::bail!(
                    "referee `bus`: `match` has no process bus; run `node referee` and `node brain --referee bus`, or give --referee operator"
                ),
            },
        })
    }

    fn radio(&self, a: &MatchArgs) -> host::io::serial::SerialConfig {
        let file = &self.file;
        host::io::serial::SerialConfig {
            port: a.radio.clone().unwrap_or_else(|| file.radio.port.clone()),
            baud: a.baud.unwrap_or(file.radio.baud),
            link: a.link.unwrap_or(file.radio.link),
            ..file.radio.clone()
        }
    }

    /// What sees the field (`--vision`): our vision on the camera, or SSL-vision; and what it
    /// is, for the notices.
    fn detections(
        &self,
        a: &MatchArgs,
        field: proto::geom::FieldGeometry,
        stop: &std::sync::Arc<std::sync::atomic::AtomicBool>,
    ) -> Result<(Box<dyn host::io::source::DetectionSource>, String)> {
        let ssl = match a.vision.as_str() {
            "camera" => None,
            "ssl" => Some(host::io::ssl::VISION_ADDR.parse()?),
            other => match other.strip_prefix("ssl:") {
                Some(addr) => {
                    Some(addr.parse().with_context(|| format!("--vision {other}: not an address"))?)
                }
                None => anyhow::bail!("--vision {other}: expected camera, ssl or ssl:ADDR"),
            },
        };
        Ok(match ssl {
            Some(addr) => {
                // SSL robot ids run 0 to 15.
                let source = host::io::ssl::SslVision::open(addr, field, 16)?.with_stop(stop.clone());
                (Box::new(source), format!("SSL-vision {addr}"))
            }
            None => {
                let (source, path) = self.vision(a)?;
                (Box::new(source), format!("camera {}", path.display()))
            }
        })
    }

    /// The camera (a V4L2 device or a recorded frames file) through our vision.
    fn vision(
        &self,
        a: &MatchArgs,
    ) -> Result<(host::io::source::VisionSource<Box<dyn host::io::camera::FrameSource>>, PathBuf)> {
        use host::{
            io::{
                camera::{FrameSource, RecordedFrames, V4l2Camera},
                source::VisionSource,
            },
            vision::{ColorCalibration, Vision, VisionConfig, lut::SIM_CALIBRATION},
        };
        use std::os::unix::fs::FileTypeExt;
        let file = &self.file;
        let camera_path = a.camera.clone().unwrap_or_else(|| file.field_match.camera.clone());
        let cam = match a.calibration.as_ref().or(file.field_match.calibration.as_ref()) {
            Some(p) => camera::Camera::load(p).map_err(anyhow::Error::msg)?,
            None => camera::Camera::overhead_default(),
        };
        let colors = match a.colors.as_ref().or(file.field_match.colors.as_ref()) {
            Some(p) => ColorCalibration::load(p).map_err(anyhow::Error::msg)?,
            None => ColorCalibration::parse(SIM_CALIBRATION).map_err(anyhow::Error::msg)?,
        };
        let (width, height) = (cam.width, cam.height);
        let vision = Vision::new(VisionConfig::default(), &colors, cam).map_err(anyhow::Error::msg)?;
        let device = std::fs::metadata(&camera_path).map(|m| m.file_type().is_char_device()).unwrap_or(false);
        // A camera device that is not there is said as such, not as a missing frames file.
        if !camera_path.exists() && camera_path.starts_with("/dev") {
            anyhow::bail!(
                "camera {}: no such device (is the camera plugged in? `ls /dev/video*` lists them; a recorded frames file also works)",
                camera_path.display()
            );
        }
        let frames: Box<dyn FrameSource> = if device {
            Box::new(V4l2Camera::open(&camera_path, width, height)?)
        } else {
            Box::new(RecordedFrames::open(&camera_path)?)
        };
        Ok((VisionSource::new(frames, vision), camera_path))
    }

    /// A new match log (never over a file), `--log` or under the configuration's log dir.
    fn log(&self, a: &MatchArgs, brain: &host::BrainConfig) -> Result<(host::io::log::MatchLog, PathBuf)> {
        let path = match &a.log {
            Some(p) => p.clone(),
            None => new_log_path(&self.file.field_match.log_dir, "match")?,
        };
        Ok((host::io::log::MatchLog::create(&path, brain)?, path))
    }
}

/// The brain's loop over `source` into `sink`, each tick logged into `log` and shown to `show`
/// (the live viewer), until the source ends or `stop` is set (after the tick in hand); the log
/// closed whole however it ended.
fn play_logged<S, K>(
    source: &mut S,
    sink: &mut K,
    brain_config: host::BrainConfig,
    game: &mut dyn host::io::referee::GameSource,
    mut log: host::io::log::MatchLog,
    mut show: impl FnMut(&host::io::view::FieldView),
    stop: &std::sync::atomic::AtomicBool,
) -> Result<host::runtime::RunStats>
where
    S: host::io::source::DetectionSource + ?Sized,
    K: host::io::sink::CommandSink + ?Sized,
{
    let mut brain = host::Brain::new(brain_config);
    let mut log_error = None;
    let mut last_game = None;
    let ran = host::runtime::run(source, &mut brain, game, sink, |input, brain, sent| {
        // The radio warns once when it goes down and says when it is back; each tick down, a
        // detail.
        if let Err(e) = sent {
            tracing::debug!("tick unsent: {e}");
        }
        // The log is the brain's input, written after the tick (the commands first), and the
        // telemetry the radio heard.
        let heard = sent.map_or(&[][..], |r| &r.telemetry[..]);
        let view = host::io::view::FieldView::of(input, brain);
        // The referee's calls are events too (a change of the game state).
        let called = (last_game != Some(input.game)).then(|| game_event(&input.game));
        last_game = Some(input.game);
        if log_error.is_none()
            && let Err(e) = log
                .tick(input, &view, &brain.output().commands)
                .and_then(|()| log.telemetry(input.t_s(), heard))
                .and_then(|()| called.map_or(Ok(()), |text| log.event(input.t_s(), &text)))
        {
            log_error = Some(e);
        }
        show(&view);
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    });
    let closed = log.finish();
    if let Some(e) = log_error {
        tracing::warn!("the log stopped early: {e}");
    }
    println!("log: {}", closed?.display());
    Ok(ran?)
}

/// A game state as an event of the log: the command, whose restart, the score.
fn game_event(game: &proto::msg::GameState) -> String {
    let command = game.command().map_or_else(|e| format!("a bad game state ({e})"), |c| format!("{c:?}"));
    let team = game.restart_team().map_or(String::new(), |t| format!(" for {t:?}"));
    format!("referee: {command}{team} ({} : {} yellow : blue)", game.goals_yellow, game.goals_blue)
}

fn field_match(a: &MatchArgs) -> Result<()> {
    let setup = FieldSetup::read(a)?;
    let (brain_config, sides, side) = setup.brain(a)?;
    let mut game = setup.referee(a, sides, None)?;
    let radio_config = setup.radio(a);
    // Every input is checked before the radio opens, so a bad one never moves a robot.
    // Ctrl-C (or SIGTERM) ends the loop after the tick in hand, so the log is closed whole.
    let stop = stop_on_ctrl_c()?;
    let (mut source, seeing) = setup.detections(a, brain_config.field, &stop)?;
    let viewer = a.viewer.serve(setup.file.field_match.viewer, &brain_config.field)?;
    let (log, log_path) = setup.log(a, &brain_config)?;
    let (port, baud) = (radio_config.port.clone(), radio_config.baud);
    let mut radio = match host::io::serial::SerialRadio::open(radio_config) {
        Ok(r) => r,
        Err(e) => {
            // Nothing played: the log just made goes again.
            drop(log);
            let _ = std::fs::remove_file(&log_path);
            return Err(e.into());
        }
    };
    tracing::info!(
        "match: {seeing}, radio {port} ({baud} bit/s), {:?} defending the {:?} goal; log {}",
        brain_config.team,
        side,
        log_path.display()
    );
    let show = |v: &host::io::view::FieldView| {
        if let Some(w) = &viewer {
            w.show(v);
        }
    };
    let stats = play_logged(source.as_mut(), &mut radio, brain_config, game.as_mut(), log, show, &stop)?;
    println!(
        "ticks {}, frames refused {}, ticks unsent {}; {}",
        stats.ticks,
        stats.frames_refused,
        stats.ticks_unsent,
        radio_summary(&radio)
    );
    Ok(())
}

/// The field preset `name` and its robots a team (vss3: 3, vss5: 5, robocup99: 5).
fn vss_preset(name: &str) -> Result<(proto::geom::FieldGeometry, u8)> {
    let field = proto::geom::FieldGeometry::preset(name)
        .ok_or_else(|| anyhow::anyhow!("--preset {name}: expected vss3 or vss5"))?;
    Ok((field, if name == "vss3" { 3 } else { 5 }))
}

fn firasim_client(a: &FirasimArgs) -> Result<()> {
    use host::io::firasim::{FiraCommands, FiraVision, WHEEL_RADIUS_M};
    let link = &a.link;
    let (field, robots) = vss_preset(&link.preset)?;
    let file = host_config(link.config.as_deref())?;
    let team = link.team()?;
    let mut brain_config = file.brain;
    brain_config.team = team;
    brain_config.field = field;
    if link.config.is_none() {
        brain_config.robot = proto::geom::RobotModel::VSS;
    }
    let stop = stop_on_ctrl_c()?;
    let mut source = FiraVision::open(link.vision, field, robots)?.with_stop(stop.clone());
    let mut sink = FiraCommands::open(link.command, team, WHEEL_RADIUS_M)?;
    let path = match &a.log {
        Some(p) => p.clone(),
        None => new_log_path(&file.field_match.log_dir, "firasim")?,
    };
    let log = host::io::log::MatchLog::create(&path, &brain_config)?;
    tracing::info!(
        "firasim: {team:?} on {}, Environment from {}, commands to {}",
        link.preset,
        link.vision,
        link.command
    );
    // Without VSSReferee play runs throughout, yellow attacking −x (FIRASim's frame), with
    // FIRASim's score.
    let mut game: Box<dyn host::io::referee::GameSource> = match a.referee {
        Some(addr) => Box::new(
            host::io::vssref::VssReferee::open(
                addr,
                a.placement,
                team,
                usize::from(robots),
                field,
                brain_config.robot,
            )
            .with_context(|| format!("VSSReferee on {addr}"))?,
        ),
        None => Box::new(source.scoreboard()),
    };
    let stats = play_logged(&mut source, &mut sink, brain_config, game.as_mut(), log, |_| {}, &stop)?;
    let v = source.stats();
    let g = source.game();
    println!(
        "ticks {}, Environments {} (refused {}); score yellow {} : {} blue",
        stats.ticks, v.frames, v.refused, g.goals_yellow, g.goals_blue
    );
    Ok(())
}

/// What the serial radio did, for the summary line `match` and `node radio` print.
fn radio_summary(radio: &host::io::serial::SerialRadio) -> String {
    let s = radio.stats();
    format!(
        "radio: frames sent {}, failures {}, reconnects {}, telemetry {}",
        s.frames_sent, s.failures, s.reconnects, s.telemetry_frames
    )
}

/// `node`: one stage of the match on the process bus.
mod node {
    /// How often `node referee` publishes the game state when it has not changed.
    const REFEREE_REPEAT: core::time::Duration = core::time::Duration::from_millis(100);

    use anyhow::Result;
    use host::io::{
        bus::{Bus, BusCommands, BusDetections},
        camera::SourceError,
        sink::CommandSink,
        source::DetectionSource,
    };

    use super::{FieldSetup, MatchArgs, Stage};

    pub fn run(stage: Stage, prefix: &str, a: &MatchArgs) -> Result<()> {
        let setup = FieldSetup::read(a)?;
        let open = |name: &str| -> Result<Bus> {
            let (bus, cleaned) = Bus::open(name, prefix)?;
            if cleaned > 0 {
                tracing::info!("process bus: removed what {cleaned} dead node(s) left behind");
            }
            Ok(bus)
        };
        match stage {
            Stage::Vision => {
                let (mut source, camera) = setup.vision(a)?;
                let bus = open("vision")?;
                let frames = bus.publisher()?;
                tracing::info!("node vision: camera {} onto {prefix}/detections", camera.display());
                let (mut sent, mut refused) = (0u64, 0u64);
                // Stops at the end of a recorded file, or when asked to (Ctrl-C, SIGTERM).
                while bus.wait(core::time::Duration::ZERO) {
                    match source.next_detections() {
                        Ok(Some(frame)) => {
                            frames.send(frame)?;
                            sent += 1;
                        }
                        Ok(None) => break,
                        Err(SourceError::Frame { reason }) => {
                            tracing::debug!("frame refused: {reason}");
                            refused += 1;
                        }
                        Err(e) => return Err(e.into()),
                    }
                }
                println!("frames published {sent}, refused {refused}");
            }
            Stage::Brain => {
                let (brain_config, sides, side) = setup.brain(a)?;
                // The bus first: a log is made only for a brain that can run.
                let bus = open("brain")?;
                let mut game = setup.referee(a, sides, Some(&bus))?;
                let mut source = BusDetections::new(&bus)?;
                let mut sink = BusCommands::new(&bus)?;
                let views = bus.view_publisher()?;
                let (log, log_path) = setup.log(a, &brain_config)?;
                tracing::info!(
                    "node brain: {:?} defending the {side:?} goal, {prefix}/detections onto {prefix}/commands; log {}",
                    brain_config.team,
                    log_path.display()
                );
                // Ctrl-C and SIGTERM reach the bus, whose source then ends the loop.
                let stop = std::sync::atomic::AtomicBool::new(false);
                // Each tick's picture for a viewer node (its loss is told once: the match goes on).
                let mut told = false;
                let show = |v: &host::io::view::FieldView| {
                    if let Err(e) = views.send(v)
                        && !std::mem::replace(&mut told, true)
                    {
                        tracing::warn!("node brain: a view not published: {e}");
                    }
                };
                let stats = super::play_logged(
                    &mut source,
                    &mut sink,
                    brain_config,
                    game.as_mut(),
                    log,
                    show,
                    &stop,
                )?;
                println!("ticks {}", stats.ticks);
            }
            Stage::Radio => {
                let config = setup.radio(a);
                let port = config.port.clone();
                let mut radio = host::io::serial::SerialRadio::open(config)?;
                let bus = open("radio")?;
                let commands = bus.subscriber()?;
                let reports = bus.publisher::<proto::msg::TelemetryReport>()?;
                tracing::info!(
                    "node radio: {prefix}/commands onto {port}, what the robots report onto {prefix}/telemetry"
                );
                let mut unsent = 0u64;
                while let Some(set) = commands.next(&bus)? {
                    match radio.send(&set) {
                        Ok(report) => {
                            for t in &report.telemetry {
                                reports.send(proto::msg::TelemetryReport::new(t))?;
                            }
                        }
                        Err(e) => {
                            tracing::debug!("tick unsent: {e}");
                            unsent += 1;
                        }
                    }
                }
                println!("ticks unsent {unsent}; {}", super::radio_summary(&radio));
            }
            Stage::Referee => {
                use host::io::referee::{GameSource, Operator};
                let bus = open("referee")?;
                let states = bus.publisher::<proto::msg::GameState>()?;
                let mut operator = Operator::stdin(proto::msg::GameState::RUNNING);
                tracing::info!("node referee: calls on standard input onto {prefix}/game");
                // Published at every change and every 100 ms besides, so a brain that starts
                // (or starts again) later learns the game within 100 ms.
                let (mut published, mut last, mut at) = (0u64, None, std::time::Instant::now());
                while bus.wait(core::time::Duration::from_millis(2)) {
                    let now = operator.game();
                    if last != Some(now) || at.elapsed() >= REFEREE_REPEAT {
                        states.send(now)?;
                        (published, last, at) = (published + 1, Some(now), std::time::Instant::now());
                    }
                }
                println!("game states published {published}");
            }
            Stage::Viewer => {
                // A viewer node serves whether or not it was given an address.
                let addr = match a.viewer.viewer.or(setup.file.field_match.viewer) {
                    Some(addr) => addr,
                    None => host::io::viewer::DEFAULT_ADDR.parse()?,
                };
                let viewer = a.viewer.serve_on(addr, &setup.file.brain.field)?;
                let bus = open("viewer")?;
                let views = bus.view_subscriber()?;
                tracing::info!("node viewer: {prefix}/view onto {}", viewer.url());
                // A browser wants no more than its screen's rate; the newest view each time.
                while bus.wait(core::time::Duration::from_millis(5)) {
                    match views.latest() {
                        Ok(Some(view)) => viewer.show_json(&view),
                        Ok(None) => {}
                        // A message that is not a view is dropped, named; the viewer goes on.
                        Err(e) => tracing::warn!("node viewer: {e}"),
                    }
                }
                println!("views shown {}", viewer.shown());
            }
        }
        Ok(())
    }
}

fn radio_test(
    port: &str,
    robot: Option<u8>,
    baud: u32,
    link: u8,
    speed: f32,
    kick: Option<f32>,
) -> Result<()> {
    use host::io::{serial, sink::CommandSink};
    if !(speed.is_finite() && speed.abs() <= 0.5) {
        anyhow::bail!("--speed {speed}: a bench test drives at most 0.5 m/s");
    }
    if let Some(k) = kick
        && !(k.is_finite() && (0.0..=1.0).contains(&k))
    {
        anyhow::bail!("--kick {k}: a strength within 0 to 1");
    }
    if robot.is_some_and(|r| usize::from(r) >= proto::MAX_ROBOTS) {
        anyhow::bail!("--robot: ids are 0 to {}", proto::MAX_ROBOTS - 1);
    }
    let config = serial::SerialConfig { port: port.into(), baud, link, ..Default::default() };
    let mut radio = serial::SerialRadio::open(config)?;
    let robots: Vec<u8> = robot.map_or_else(|| (0..proto::MAX_ROBOTS as u8).collect(), |r| vec![r]);
    let (each_s, start) = (1.5, std::time::Instant::now());
    eprintln!("radio-test on {port}: robots {robots:?}, {speed} m/s forward then back, {each_s} s each");
    while let Some(set) = serial::bench_test(&robots, start.elapsed().as_secs_f64(), each_s, speed, kick) {
        if let Err(e) = radio.send(&set) {
            tracing::debug!("tick unsent: {e}");
        }
        std::thread::sleep(std::time::Duration::from_secs_f64(1.0 / 60.0));
    }
    // Every robot stopped before leaving.
    let _ = radio.send(&proto::msg::CommandSet::empty(start.elapsed().as_secs_f64()));
    let s = radio.stats();
    println!(
        "frames sent {}, ticks with the port down {}, telemetry frames {}",
        s.frames_sent, s.ticks_down, s.telemetry_frames
    );
    for t in radio.telemetry() {
        println!(
            "robot {}: battery {} mV, frames accepted {} rejected {}, last seq {}, kicker {}, hardware errors {}",
            t.robot_id,
            t.battery_mv,
            t.frames_accepted,
            t.frames_rejected,
            t.last_seq,
            if t.kicker_ready { "ready" } else { "charging" },
            t.hw_errors
        );
    }
    Ok(())
}

fn calibrate(
    points: &std::path::Path,
    initial: Option<&std::path::Path>,
    out: Option<&std::path::Path>,
) -> Result<()> {
    use anyhow::Context;
    let pts = camera::load_points(points).map_err(anyhow::Error::msg)?;
    let init = match initial {
        Some(p) => camera::Camera::load(p).map_err(anyhow::Error::msg)?,
        None => camera::Camera::overhead_default(),
    };
    let (cam, report) = camera::fit(&init, &pts).map_err(anyhow::Error::msg).context("calibration failed")?;
    eprintln!(
        "fitted to {} points: rms {:.3} px, max {:.3} px, {} iterations{}",
        pts.len(),
        report.rms_px,
        report.max_px,
        report.iterations,
        if report.height_held { " (all points at one height: camera height held at the guess)" } else { "" }
    );
    match out {
        Some(path) => {
            std::fs::write(path, cam.to_toml()).with_context(|| format!("cannot write {}", path.display()))?
        }
        None => print!("{}", cam.to_toml()),
    }
    Ok(())
}

#[cfg(feature = "sim")]
mod play {
    use std::{path::Path, time::Instant};

    use anyhow::{Context, Result, bail, ensure};
    use host::{
        BrainConfig,
        simulation::{self as sim_run, SimLoop, demo, summary::Summary},
    };
    use sim::{Opponent, Scenario, SimConfig};

    pub fn play(
        seed: u64,
        opponent: &str,
        robots: u8,
        half_s: f64,
        pixels: bool,
        viewer: &super::ViewerArgs,
    ) -> Result<()> {
        let Some(kind) = Opponent::from_name(opponent) else {
            bail!("--opponent {opponent}: expected idle, chaser or wall")
        };
        ensure!((1..=5).contains(&robots), "--robots {robots}: expected 1 to 5");
        let most = host::simulation::tournament::MAX_HALF_S;
        ensure!(
            half_s.is_finite() && half_s > 0.0 && half_s <= most,
            "--half-s {half_s}: expected more than 0 and at most {most} s"
        );
        let config = SimConfig { seed, ..SimConfig::default() };
        let rules = sim::RefereeConfig { half_duration_s: half_s, ..demo::match_rules() };
        println!(
            "CMUnited-99 host: {robots} v {robots} on the simulated {:.2} x {:.3} m field against `{opponent}`, \
             two halves of {half_s:.0} s, seed {seed}",
            config.field.length, config.field.width
        );
        let started = Instant::now();
        let mut lp = SimLoop::new(config, &demo::match_setup(robots), BrainConfig::default())
            .with_opponent(kind)
            .with_referee(rules);
        if pixels {
            lp = lp.with_pixel_vision(sim::render::RenderConfig::default());
        }
        let viewer = viewer.serve(None, &lp.brain.config().field)?;
        let mut log = host::io::log::MatchLog::create(
            &super::new_log_path(Path::new("logs"), &format!("match-seed{seed}"))?,
            lp.brain.config(),
        )?;
        // Ctrl-C (or SIGTERM) ends the match after the step in hand, its log closed whole.
        let stop = super::stop_on_ctrl_c()?;
        let stopped = || stop.load(std::sync::atomic::Ordering::Relaxed);
        let mut printed = 0;
        while !lp.finished() && !stopped() {
            let until = lp.sim.time() + 1.0;
            while lp.sim.time() + 1e-9 < until && !lp.finished() && !stopped() {
                let frames = lp.frames;
                lp.step();
                if lp.frames != frames
                    && let Some(input) = &lp.last_input
                {
                    let view = host::io::view::FieldView::of(input, &lp.brain);
                    log.tick(input, &view, &lp.brain.output().commands)?;
                    if let Some(v) = &viewer {
                        v.show(&view);
                        // Watched, the match plays at real time.
                        let ahead = lp.sim.time() - started.elapsed().as_secs_f64();
                        if ahead > 0.0 {
                            std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
                        }
                    }
                }
            }
            let s = Summary::of(&lp, 0.0);
            for e in &s.events[printed..] {
                use host::simulation::summary::EventOut::*;
                let line = match e {
                    Goal { team, t, .. } => Some((
                        *t,
                        format!("goal for {team}  ({} : {} yellow : blue)", s.score_yellow(), s.score_blue()),
                    )),
                    HalfTime { t } => Some((*t, "half time, ends changed".to_string())),
                    FullTime { t } => Some((*t, "full time".to_string())),
                    FreeBall { t } => Some((*t, "free ball (stuck)".to_string())),
                    _ => None,
                };
                if let Some((t, text)) = line {
                    println!("{t:7.2} s  {text}");
                    log.event(t, &text)?;
                }
            }
            printed = s.events.len();
        }
        let log_path = log.finish()?;
        let wall = started.elapsed().as_secs_f64();
        let [y, b] = lp.score();
        if stopped() {
            println!("stopped at {:.2} s: yellow (us) {y} : {b} blue ({opponent})", lp.sim.time());
        } else {
            println!("final score: yellow (us) {y} : {b} blue ({opponent})");
        }
        println!("log: {}", log_path.display());
        println!(
            "{:.0} s of play in {wall:.2} s of wall time ({:.0}x real time)",
            lp.sim.time(),
            lp.sim.time() / wall
        );
        Ok(())
    }

    pub fn scenario(file: &Path, seed: Option<u64>, json: bool, trace: bool, pixels: bool) -> Result<()> {
        let mut s = Scenario::load(file).map_err(anyhow::Error::msg).context("scenario refused")?;
        if let Some(seed) = seed {
            s.config.seed = seed;
        }
        let started = Instant::now();
        let mut lp = SimLoop::from_scenario(&s, BrainConfig::default())
            .map_err(anyhow::Error::msg)
            .context("scenario refused")?;
        if trace {
            lp = lp.with_trace();
        }
        if pixels {
            lp = lp.with_pixel_vision(sim::render::RenderConfig::default());
        }
        lp.run_until(s.duration_s);
        let summary = Summary::of(&lp, started.elapsed().as_secs_f64());
        if json {
            println!("{}", summary.to_json());
        } else {
            println!(
                "{}: {:.2} s of sim time in {:.3} s; score yellow {} : {} blue; {} events",
                file.display(),
                summary.sim_time_s,
                summary.wall_time_s,
                summary.score_yellow(),
                summary.score_blue(),
                summary.events.len()
            );
            for e in &summary.events {
                println!("  {}", serde_json::to_string(e).unwrap_or_default());
            }
        }
        Ok(())
    }

    pub fn fit_time(trials: u64, seed: u64) -> Result<()> {
        use host::control::time_estimate::Features;
        const MOST_TRIALS: u64 = 100_000;
        ensure!((8..=MOST_TRIALS).contains(&trials), "--trials {trials}: expected 8 to {MOST_TRIALS}");
        let brain = BrainConfig::default();
        // Fitting runs draw from their own seeds, disjoint from the ones the bench reports on.
        let first = host::simulation::trials::FIT_SEEDS.saturating_add(seed);
        let poses: Vec<(Features, f32)> = (0..trials)
            .filter_map(|k| {
                let o = host::simulation::trials::goto(first.saturating_add(k), 0, brain);
                o.arrived_s.map(|t| (o.features, t as f32))
            })
            .collect();
        let reaches: Vec<(Features, f32)> = (0..trials)
            .filter_map(|k| {
                let o = host::simulation::trials::reach(first.saturating_add(k), brain);
                o.touched_s.map(|t| (o.features, t as f32))
            })
            .collect();
        report_fit("pose", trials, &poses, brain.motion.time_estimate)?;
        report_fit("reach", trials, &reaches, brain.motion.reach_estimate)
    }

    /// T̂ fitted on half of `runs` (of `trials` tried), checked on the other half against the
    /// coefficients in use, `current`; printed.
    fn report_fit(
        name: &str,
        trials: u64,
        runs: &[(host::control::time_estimate::Features, f32)],
        current: host::control::time_estimate::TimeEstimate,
    ) -> Result<()> {
        use host::control::time_estimate::TimeEstimate;
        ensure!(runs.len() >= 8, "only {} of {trials} {name} runs finished", runs.len());
        let (fit_on, check_on) = runs.split_at(runs.len() / 2);
        let fitted = TimeEstimate::fit(fit_on).map_err(anyhow::Error::msg)?;
        let [c0, c1, c2, c3] = fitted.coefficients;
        println!(
            "{name}: {} of {trials} runs finished; fitted on {}, checked on {}",
            runs.len(),
            fit_on.len(),
            check_on.len()
        );
        println!("  T-hat = {c0:.3} s + {c1:.3} s/m * d + {c2:.3} s/rad * |alpha| + {c3:.3} s/rad * |Delta|");
        println!("  coefficients: [{c0:.3}, {c1:.3}, {c2:.3}, {c3:.3}]");
        println!(
            "  median relative error: {:.1} % on the fit half, {:.1} % held out (coefficients in use: {:.1} %)",
            100.0 * fitted.median_relative_error(fit_on),
            100.0 * fitted.median_relative_error(check_on),
            100.0 * current.median_relative_error(check_on)
        );
        Ok(())
    }

    /// `fit-time --firasim`: goto runs over FIRASim's protocol, T̂ fitted to them.
    pub fn fit_time_firasim(trials: u64, seed: u64, a: &super::FiraLinkArgs) -> Result<()> {
        use host::simulation::trials::{FIT_SEEDS, FiraLink, firasim_goto};
        const MOST_TRIALS: u64 = 10_000;
        ensure!((8..=MOST_TRIALS).contains(&trials), "--trials {trials}: expected 8 to {MOST_TRIALS}");
        let (field, robots) = super::vss_preset(&a.preset)?;
        let mut brain = match &a.config {
            Some(p) => host::config::HostConfig::load(p).map_err(anyhow::Error::msg)?.brain,
            None => BrainConfig { robot: host::geom::RobotModel::VSS, ..BrainConfig::default() },
        };
        brain.field = field;
        let team = a.team()?;
        let mut link = FiraLink::open(a.vision, a.command, team, field, (robots, &brain.robot))
            .map_err(anyhow::Error::msg)?;
        let first = FIT_SEEDS.saturating_add(seed);
        let mut poses = Vec::new();
        for k in 0..trials {
            let (features, arrived) =
                firasim_goto(&mut link, first.saturating_add(k), brain).map_err(anyhow::Error::msg)?;
            if let Some(t) = arrived {
                poses.push((features, t as f32));
            }
        }
        report_fit("pose (FIRASim)", trials, &poses, brain.motion.time_estimate)
    }

    pub fn sim_server(a: &super::SimServerArgs) -> Result<()> {
        use host::simulation::sim_server::{Pace, ServerConfig, SimServer};
        let (field, robots) = super::vss_preset(&a.preset)?;
        let opponent = match a.opponent.as_str() {
            "none" => None,
            name => {
                let kind = host::simulation::tournament::Side::parse(name)
                    .map_err(|e| anyhow::anyhow!("--opponent: {e}, or none"))?;
                let team = if a.opponent_color == super::Color::Yellow {
                    proto::msg::TeamColor::Yellow
                } else {
                    proto::msg::TeamColor::Blue
                };
                Some((kind, team))
            }
        };
        if let Some(d) = a.duration {
            ensure!(d.is_finite() && d > 0.0, "--duration {d}: expected a time above 0 s");
        }
        let config = ServerConfig {
            field,
            robots,
            opponent,
            vision: a.vision,
            command: a.command,
            ssl_vision: a.ssl_vision,
            pace: if a.lockstep { Pace::Lockstep } else { Pace::RealTime },
            duration_s: a.duration,
            seed: a.seed,
        };
        let mut server = SimServer::open(config).with_context(|| format!("sim-server on {}", a.command))?;
        let stop = super::stop_on_ctrl_c()?;
        tracing::info!("sim-server: {} on {}, Environment to {}", a.preset, a.command, a.vision);
        let started = Instant::now();
        let s = server.run(&stop)?;
        let wall = started.elapsed().as_secs_f64();
        println!(
            "frames {}, packets {}, refused {}; goals yellow {} : {} blue; {:.1} s simulated in {wall:.2} s ({:.1}x real time)",
            s.frames,
            s.packets,
            s.refused,
            s.goals[0],
            s.goals[1],
            server.time(),
            server.time() / wall
        );
        Ok(())
    }

    pub fn tournament(a: &super::TournamentArgs) -> Result<()> {
        use host::simulation::tournament::{Side, TournamentConfig};
        let side = |flag: &str, name: &str| Side::parse(name).map_err(|e| anyhow::anyhow!("--{flag}: {e}"));
        let Some(field) = host::geom::FieldGeometry::preset(&a.preset) else {
            bail!("--preset {}: expected robocup99, vss3 or vss5", a.preset)
        };
        let shard = a
            .shard
            .split_once('/')
            .and_then(|(i, k)| Some((i.trim().parse::<u64>().ok()?, k.trim().parse::<u64>().ok()?)))
            .ok_or_else(|| anyhow::anyhow!("--shard {}: expected I/K, two whole numbers", a.shard))?;
        let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
        let cfg = TournamentConfig {
            us: (a.us.clone(), side("us", &a.us)?),
            them: (a.them.clone(), side("them", &a.them)?),
            matches: a.matches,
            seed: a.seed,
            half_s: a.half_s,
            robots: a.robots,
            preset: (a.preset.clone(), field),
            jobs: a.jobs.unwrap_or(cores),
            shard,
            // One configuration file serves every command: its brain here.
            brain: super::host_config(a.config.as_deref())?.brain,
            their_brain: super::host_config(a.them_config.as_deref())?.brain,
        };
        cfg.check().map_err(anyhow::Error::msg)?;
        if a.them_config.is_some() && !matches!(cfg.them.1, Side::Variant(_)) {
            anyhow::bail!(
                "--them-config: --them {} is a simulator team, which has no brain to configure",
                a.them
            );
        }
        let mine = (0..cfg.matches).filter(|i| i % shard.1 == shard.0).count() as u64;
        let bar = indicatif::ProgressBar::new(mine);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} matches, {elapsed} (eta {eta})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        let started = Instant::now();
        let out = host::simulation::tournament::run(&cfg, &|| bar.inc(1)).map_err(anyhow::Error::msg)?;
        bar.finish_and_clear();
        report(&out, a.json, a.plot.as_deref())?;
        if !a.json {
            println!("  {:.1} s of wall time on {} threads", started.elapsed().as_secs_f64(), cfg.jobs);
        }
        Ok(())
    }

    pub fn merge(files: &[std::path::PathBuf], json: bool, plot: Option<&Path>) -> Result<()> {
        use host::simulation::tournament::TournamentOut;
        let parts = files
            .iter()
            .map(|f| {
                let text = camera::text_file::read(f, "tournament's --json output")?;
                serde_json::from_str::<TournamentOut>(text.trim())
                    .with_context(|| format!("{}: not a tournament's --json output", f.display()))
            })
            .collect::<Result<Vec<_>>>()?;
        let out = TournamentOut::merge(&parts).map_err(anyhow::Error::msg)?;
        report(&out, json, plot)
    }

    fn report(
        out: &host::simulation::tournament::TournamentOut,
        json: bool,
        plot: Option<&Path>,
    ) -> Result<()> {
        if json {
            println!("{}", serde_json::to_string(out)?);
        } else {
            println!("{}", out.table());
        }
        if let Some(path) = plot {
            host::simulation::tournament::plot(out, path).map_err(anyhow::Error::msg)?;
            if !json {
                println!("  goal difference per match drawn in {}", path.display());
            }
        }
        Ok(())
    }

    pub fn chase(seed: u64) -> Result<()> {
        let setup = demo::default_setup();
        let config = SimConfig { seed, ..Default::default() };
        let r = &setup.robots[0];
        let b = setup.ball_xy;
        println!(
            "robot {} (yellow) at ({:.2}, {:.2}) heading {:.0} deg; ball at ({:.2}, {:.2})",
            r.id,
            r.x,
            r.y,
            r.heading.to_degrees(),
            b.0,
            b.1
        );
        let out =
            sim_run::chase_ball(config, &setup, BrainConfig::default(), r.id, demo::TOUCH_M, demo::TIMEOUT_S);
        match out.reached_at_s {
            Some(t) => println!("reached the ball at t = {t:.3} s"),
            None => println!(
                "did not reach the ball within {:.1} s (gap {:.3} m)",
                demo::TIMEOUT_S,
                out.final_gap_m
            ),
        }
        println!(
            "brain ticks {}, robot firmware accepted {} frames and rejected {}",
            out.frames, out.frames_accepted, out.frames_rejected
        );
        ensure!(out.reached_at_s.is_some(), "the robot did not reach the ball");
        Ok(())
    }
}

#[cfg(not(feature = "sim"))]
mod play {
    use std::path::Path;

    use anyhow::{Result, bail};

    const NO_SIM: &str = "this build has no simulator: rebuild with the `sim` feature";

    pub fn play(_: u64, _: &str, _: u8, _: f64, _: bool, _: &super::ViewerArgs) -> Result<()> {
        bail!(NO_SIM)
    }
    pub fn scenario(_: &Path, _: Option<u64>, _: bool, _: bool, _: bool) -> Result<()> {
        bail!(NO_SIM)
    }
    pub fn chase(_: u64) -> Result<()> {
        bail!(NO_SIM)
    }
    pub fn fit_time(_: u64, _: u64) -> Result<()> {
        bail!(NO_SIM)
    }
    pub fn fit_time_firasim(_: u64, _: u64, _: &super::FiraLinkArgs) -> Result<()> {
        bail!(NO_SIM)
    }
    pub fn tournament(_: &super::TournamentArgs) -> Result<()> {
        bail!(NO_SIM)
    }
    pub fn merge(_: &[std::path::PathBuf], _: bool, _: Option<&Path>) -> Result<()> {
        bail!(NO_SIM)
    }
    pub fn sim_server(_: &super::SimServerArgs) -> Result<()> {
        bail!(NO_SIM)
    }
}
