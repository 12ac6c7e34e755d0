//! One configuration file for match day (issue 14, point 6). At its top level the brain's tree
//! ([`BrainConfig`]: team colour, robot model, field, filters, motion, skills, strategy
//! weights), as every `--config` has read it; beside it two tables for the real field's loop:
//! `[match]` (our goal's side, the camera, its calibrations, the log) and `[radio]` (the serial
//! port, baud rate, link id, retries, telemetry). Every key has a built-in default
//! (`cmunited config --print` writes them all); an unknown key or a bad value is refused with
//! the key named.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::{
    BrainConfig,
    brain::ConfigError,
    io::{referee::RefereeKind, serial::SerialConfig},
};

/// The side of our goal, as the camera sees the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum GoalSide {
    /// At −x: we attack +x.
    Left,
    /// At +x.
    Right,
}

/// The real field's loop (`[match]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MatchConfig {
    /// The side of our goal (no default: a wrong one plays into our own goal; `match --side`
    /// or this key must say).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side: Option<GoalSide>,
    /// The camera: a V4L2 device or a recorded frames file.
    pub camera: PathBuf,
    /// The camera's calibration (TOML, `cmunited calibrate`); none: the simulator's camera.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibration: Option<PathBuf>,
    /// The colour calibration (TOML); none: the simulator's colours.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub colors: Option<PathBuf>,
    /// Where new match logs go (`<dir>/match-<unix ms>.mcap`).
    pub log_dir: PathBuf,
    /// Serve the live viewer on this address (`"127.0.0.1:8099"`; none: only with `--viewer`).
    /// An address off the loopback also needs `--viewer-public` on the command line.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viewer: Option<std::net::SocketAddr>,
    /// Where the game state comes from: `"none"` (play runs throughout), `"operator"` (calls
    /// typed on standard input), `"bus"` (`node brain`: what `node referee` publishes).
    pub referee: RefereeKind,
}

impl Default for MatchConfig {
    fn default() -> Self {
        Self {
            side: None,
            camera: "/dev/video0".into(),
            calibration: None,
            colors: None,
            log_dir: "logs".into(),
            viewer: None,
            referee: RefereeKind::None,
        }
    }
}

/// The table at `key`, deserialized; its errors name it.
fn part<T: serde::de::DeserializeOwned>(v: Option<toml::Value>, key: &str) -> Result<Option<T>, ConfigError> {
    v.map(|v| {
        v.try_into()
            .map_err(|e: toml::de::Error| ConfigError::Parse(format!("[{key}]: {}", e.to_string().trim())))
    })
    .transpose()
}

/// The whole host's configuration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HostConfig {
    /// The brain (the file's top level).
    pub brain: BrainConfig,
    /// `[match]`.
    pub field_match: MatchConfig,
    /// `[radio]`.
    pub radio: SerialConfig,
    /// Whether the file gave the team colour (`team`): `match` plays no default colour.
    pub team_given: bool,
}

impl HostConfig {
    /// Reads a configuration from TOML: any key left out keeps its default; an unknown key, a
    /// value of the wrong type, a number that is not finite or an impossible robot or field is
    /// an error that names it.
    ///
    /// # Errors
    /// As said.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let mut tree: toml::Table = toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        let table = |tree: &mut toml::Table, key: &str| -> Result<Option<toml::Value>, ConfigError> {
            match tree.remove(key) {
                Some(v @ toml::Value::Table(_)) => Ok(Some(v)),
                Some(_) => Err(ConfigError::Parse(format!("`{key}` is to be a table ([{key}])"))),
                None => Ok(None),
            }
        };
        let field_match: MatchConfig = part(table(&mut tree, "match")?, "match")?.unwrap_or_default();
        let radio: SerialConfig = part(table(&mut tree, "radio")?, "radio")?.unwrap_or_default();
        let team_given = tree.contains_key("team");
        let brain = BrainConfig::from_tree(toml::Value::Table(tree))?;
        Ok(Self { brain, field_match, radio, team_given })
    }

    /// Reads the configuration file at `path` (at most 1 MiB of UTF-8), as
    /// [`HostConfig::from_toml`] does.
    ///
    /// # Errors
    /// The file cannot be read or is not a configuration; the message names the file.
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = camera::text_file::read(path, "configuration").map_err(|e| e.to_string())?;
        Self::from_toml(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// The configuration as TOML: every value, the optional keys shown as comments.
    ///
    /// # Errors
    /// Cannot happen for a configuration of finite numbers; named if it does.
    pub fn to_toml(&self) -> Result<String, ConfigError> {
        let ser = |e: toml::ser::Error| ConfigError::Parse(e.to_string());
        let mut text = String::from(
            "# cmunited configuration: every key with its default (`cmunited config --print`).\n\
             # Keys left out keep their defaults; an unknown key is refused, named.\n\n",
        );
        text += &self.brain.to_toml()?;
        text += "\n# The real field's loop (`cmunited match`; its flags override these).\n[match]\n";
        text += &toml::to_string(&self.field_match).map_err(ser)?;
        if self.field_match.side.is_none() {
            text += "# side = \"left\"        # our goal's side as the camera sees it: left or right (no default)\n";
        }
        if self.field_match.calibration.is_none() {
            text += "# calibration = \"camera.toml\"   # default: the simulator's camera\n";
        }
        if self.field_match.colors.is_none() {
            text += "# colors = \"colors.toml\"        # default: the simulator's colours\n";
        }
        text += "\n[radio]\n";
        text += &toml::to_string(&self.radio).map_err(ser)?;
        Ok(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_printed_defaults_read_back_as_the_defaults() {
        let text = HostConfig::default().to_toml().expect("print");
        let back = HostConfig::from_toml(&text).expect("read back");
        assert_eq!(back.brain, BrainConfig::default());
        assert_eq!(back.field_match, MatchConfig::default());
        assert_eq!(back.radio, SerialConfig::default());
        assert!(back.team_given, "the printed file gives the colour");
        assert!(text.contains("[match]") && text.contains("[radio]") && text.contains("[strategy.spar]"));
        // The unset `supporters` is shown, and set it reads back.
        assert!(text.contains("[strategy]\n# supporters = 1"), "{text}");
        for n in [0u8, 2] {
            let set = text.replace("# supporters = 1", &format!("supporters = {n}"));
            assert_eq!(HostConfig::from_toml(&set).expect("read back").brain.strategy.supporters, Some(n));
        }
    }

    #[test]
    fn one_file_sets_the_brain_the_match_and_the_radio() {
        let c = HostConfig::from_toml(
            "team = \"blue\"\n[strategy.spar]\nw_ball = 2.5\n[match]\nside = \"right\"\ncamera = \"/dev/video2\"\n\
             viewer = \"127.0.0.1:9000\"\n\
             [radio]\nport = \"/dev/ttyACM0\"\nbaud = 57600\nlink = 3\n",
        )
        .expect("a configuration");
        assert_eq!(c.brain.team, proto::msg::TeamColor::Blue);
        assert!((c.brain.strategy.spar.w_ball - 2.5).abs() < 1e-6);
        assert_eq!(c.field_match.side, Some(GoalSide::Right));
        assert_eq!(c.field_match.camera, PathBuf::from("/dev/video2"));
        assert_eq!(c.field_match.viewer, Some(std::net::SocketAddr::from(([127, 0, 0, 1], 9000))));
        assert_eq!((c.radio.port.as_str(), c.radio.baud, c.radio.link), ("/dev/ttyACM0", 57600, 3));
        assert!(c.team_given);
        // A brain-only file, as `--config` has always read, is one too.
        let b = HostConfig::from_toml("[motion]\nmax_speed_m_s = 1.2\n").expect("brain only");
        assert!((b.brain.motion.max_speed_m_s - 1.2).abs() < 1e-6);
        assert!(!b.team_given);
        assert_eq!(b.field_match.side, None);
    }

    #[test]
    fn an_unknown_key_or_a_bad_value_is_refused_with_the_key_named() {
        for (text, named) in [
            ("[radio]\nbuad = 9600\n", "buad"),
            ("[match]\nside = \"middle\"\n", "middle"),
            ("[match]\nsied = \"left\"\n", "sied"),
            ("[match]\nviewer = \"localhost\"\n", "match"),
            ("[strategy.spar]\nw_bal = 1.0\n", "w_bal"),
            ("[strategy.spar]\nw_ball = \"heavy\"\n", "w_ball"),
            ("[motion]\nmax_speed_m_s = nan\n", "motion.max_speed_m_s"),
            ("radio = 3\n", "radio"),
            ("[frobnicate]\nx = 1\n", "frobnicate"),
        ] {
            match HostConfig::from_toml(text) {
                Err(e) => assert!(e.to_string().contains(named), "{text:?}: {e}"),
                Ok(_) => panic!("{text:?} accepted"),
            }
        }
    }
}
