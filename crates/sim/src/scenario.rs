//! Scenario files (SPEC §8, §12 "Scenario files"): a mission's map, start,
//! goal, robot, sensor, planner parameters, limits and moving obstacles, as
//! plain TOML.
//!
//! Two stages keep the file apart from what the simulator runs:
//!
//! 1. [`ScenarioFile`] — the parsed text ([`ScenarioConfig`], every key
//!    optional except `map`, values spanned so errors can name the line).
//!    Syntax errors, unknown keys and wrong types are reported here.
//! 2. [`Scenario`] — the resolved, validated scenario in cells, made by
//!    [`ScenarioFile::resolve`] once the map is loaded: every default filled
//!    in, `*_m` keys converted with the map's resolution (metres per cell),
//!    every number checked. [`Scenario::check_placement`] then checks the
//!    start, goal and mover waypoints against the loaded map.
//!
//! Paths are relative to the TOML file. Units are cells, cells/s, rad/s and
//! seconds (frame: see `indoorsim_core`). Unknown keys are errors.
//!
//! # Keys and defaults
//!
//! The one table of defaults is [`DEFAULTS`]; [`Scenario::to_toml`] renders
//! a scenario with every default filled in (`indoorsim scenarios --show`).
//!
//! | key | unit | default | valid | `_m` variant |
//! |---|---|---|---|---|
//! | `name` | | file stem | non-empty, one line | |
//! | `description` | | `""` | one line | |
//! | `map` | path | *required* | image, ROS `.yaml` or MovingAI `.map` (a regular file) | |
//! | `start`, `goal` | cells `[x, y]` | *required* | finite, ≥ 0, inside the map, footprint free; goal farther than `goal_tolerance` from start | |
//! | `goal_tolerance` | cells | 1.0 | in (0, 1e7] | yes |
//! | `preset` | | `"seed"` | `"seed"`, `"realistic"` ([`Preset`]: defaults for the keys left unset) | |
//! | `robot.radius` | cells | 0.0 (point robot) | in [0, 1e7] and ≤ the map's diagonal | yes |
//! | `robot.speed` | cells/s | 20.0 | in [0.001, 1e6] | yes |
//! | `robot.angular_speed` | rad/s | π/2 ≈ 1.5707963 | in [0.001, 1000] | |
//! | `robot.track_width` | cells | 10.0 | in (0, 1e7] | yes |
//! | `robot.motion` | | `"turn_and_travel"` | `"turn_and_travel"`, `"turn_while_travel"` | |
//! | `robot.lookahead` | cells (pure pursuit) | λ/2 | in (0, 1e7] | yes |
//! | `robot.control_hz` | control steps per simulated s | 20.0 | in (0, 1000] | |
//! | `robot.turn_sigma` | rad per rad turned | 0.0 (exact) | in [0, 1] | |
//! | `robot.travel_sigma` | fraction of the speed | 0.0 (exact) | in [0, 1] | |
//! | `robot.heading_drift` | rad per cell driven | 0.0 (exact) | in [0, 1] | |
//! | `robot.waypoint_tolerance` | cells | 1.0 | in (0, 1e7] | yes |
//! | `sensor.model` | | `"beams"` | `"beams"`, `"bins"` | |
//! | `sensor.max_range` | cells | 150.0 | in (0, 1e7] | yes |
//! | `sensor.sense_every` | cells of travel | 0.0 (off) without movers, 10.0 with movers | 0 (off) or in [0.01, 1e7] | yes |
//! | `sensor.range_sigma` | cells | 0.0 (exact) | in [0, 1e7] | yes |
//! | `sensor.dropout` | probability per reading | 0.0 | in [0, 1] | |
//! | `sensor.false_hit` | probability per reading | 0.0 | in [0, 1] | |
//! | `sensor.rate_hz` | scans per simulated s while moving | none (off: sense at control points only) | in (0, 1000] | |
//! | `planner.range` (λ) | cells | 50.0 | in (0, 1e7] | yes |
//! | `planner.goal_bias` | probability | 0.05 | in [0, 1] | |
//! | `planner.max_samples` | samples per call | 100000 | in [1, 1e7] | |
//! | `planner.refine_samples` | samples | 1000 | in [0, 1e7] | |
//! | `planner.max_time_s` | wall-clock s per planner call | none (off) | in (0, 1e7] | |
//! | `planner.unknown` | | `"free"` | `"free"`, `"blocked"` (needs `local_map.model = "log_odds"`) | |
//! | `local_map.model` | | `"hits"` | `"hits"`, `"log_odds"` | |
//! | `limits.max_steps` | motion commands | 10000 | in [1, 1e6] | |
//! | `limits.max_time_s` | simulated s | 3600.0 | in (0, 1e7] | |
//! | `movers` | | none | at most 256 | |
//! | `movers[i].shape` | | `"disc"` | `"disc"`, `"box"` | |
//! | `movers[i].radius` (disc) | cells | 5.0 | in (0, 1e7] | yes |
//! | `movers[i].half_width`, `half_height` (box) | cells | 5.0 | in (0, 1e7] | yes |
//! | `movers[i].speed` | cells/s | 12.0 | in [0, 1e6] | yes |
//! | `movers[i].path` | cells `[[x, y], …]` | *required* | 1 to 1000 points of 2 coordinates, finite, ≥ 0, inside the map | |
//! | `movers[i].mode` | | `"ping-pong"` | `"ping-pong"`, `"loop"` | |
//! | `movers[i].phase` | s of head start | 0.0 | in [0, 1e7] | |
//! | `people` | | none | at most 256 | |
//! | `people[i].radius` | cells | 0.25 m, or 3.0 without a resolution | in (0, 1e7] | yes |
//! | `people[i].speed` | cells/s, or `"random"` | 1.3 m/s, or 15.0 without a resolution | in (0, 1e6]; `"random"`: N(1.3, 0.26²) m/s clipped to [0.5, 2.0] | yes |
//! | `people[i].path` | cells `[[x, y], …]` | *required* | 1 to 1000 points of 2 coordinates, finite, ≥ 0 | |
//! | `people[i].mode` | | `"loop"` | `"loop"`, `"ping-pong"`, `"vanish"` | |
//! | `people[i].ignores_robot` | | false | true, false | |
//! | `flows` | | none | at most 256 | |
//! | `flows[i].rate_per_min` | spawns per minute (Poisson; at most 256 people at a time) | *required* | in (0, 120] | |
//! | `flows[i].spawn`, `destination` | cells `[x_min, y_min, x_max, y_max]` | *required* | finite, ≥ 0, min ≤ max, inside the map | |
//! | `flows[i].radius` | cells | 0.25 m, or 3.0 without a resolution | in (0, 1e7] | yes |
//! | `flows[i].speed` | cells/s, or `"random"` | 1.3 m/s, or 15.0 without a resolution | in (0, 1e6]; `"random"` as for people | yes |
//! | `flows[i].ignores_robot` | | false | true, false | |
//! | `flows[i].phase` | s the flow has run at t = 0 | 0.0 | in [0, 600] | |
//!
//! The ranges are one table, [`bounds::BOUNDS`]: physical plausibility plus
//! bounded work (a mission's work is at most `limits.max_steps` times a
//! constant that does not depend on speeds). A `_m` key's range is its
//! key's, after conversion to cells. Out of range is bad input naming the
//! key, the value and the range.
//!
//! "Finite" applies everywhere: `nan` and `inf` are rejected. A key and its
//! `_m` variant may not both be given; `_m` keys need a map with a
//! resolution (ROS maps). Positions (`start`, `goal`, `path`) are always in
//! cells: metric positions would need the map's origin, not just its scale.
//!
//! ```
//! use indoorsim_sim::ScenarioFile;
//! let file = ScenarioFile::parse(
//!     "map = \"room.png\"\nstart = [1.5, 1.5]\ngoal = [20.5, 8.5]\n[robot]\nradius_m = 0.2\n",
//!     "maps/room.toml",
//! ).unwrap();
//! assert_eq!(file.map_path(), std::path::Path::new("maps/room.png"));
//! let scenario = file.resolve(Some(0.05)).unwrap();
//! assert_eq!(scenario.name, "room");
//! assert!((scenario.robot.radius - 4.0).abs() < 1e-12);
//! assert_eq!(scenario.planner.range, 50.0);
//! let err = file.resolve(None).unwrap_err();
//! assert_eq!(
//!     err.to_string(),
//!     "scenario maps/room.toml line 5: robot.radius_m is in metres but the map has no resolution; use robot.radius"
//! );
//! ```

pub mod bounds;
mod builtin;
pub(crate) mod placement;
mod preset;
mod raw;
mod render;
mod resolve;

use std::path::{Path, PathBuf};

use indoorsim_core::input::{MAX_SMALL_TEXT_BYTES, read_text_file};
use indoorsim_core::local_map::{LocalMapModel, UnknownCells};
use indoorsim_core::sensor::SensorModel;
use indoorsim_core::{MoverShape, PathMode, Point, Real, compact_numbers_in};
use indoorsim_planners::{Budget, RrtParams, RrtStarParams};
use serde::{Deserialize, Serialize};

pub use builtin::{BuiltinScenario, ScenarioRegistry, builtin_scenarios};
pub use placement::{BEAM_RESOLVED_RANGE, ScenarioWarning};
pub use preset::Preset;
pub use raw::{
    FlowConfig, LimitsConfig, MoverConfig, PersonConfig, PlannerConfig, RobotConfig, ScenarioConfig, SensorConfig,
    SpeedValue,
};
pub use render::fnv1a64;

use crate::error::ScenarioError;

/// The `map` value that names a built-in scenario's embedded map
/// (`map = "builtin:A"`), and the file label of a built-in scenario.
pub const BUILTIN_MAP_PREFIX: &str = "builtin:";

/// The file label prefix of a scenario made on a map in memory ([`Scenario::on_map`]).
const MEMORY_PREFIX: &str = "memory:";

/// The `map` value of a scenario made on a map in memory: it names no file.
const MEMORY_MAP: &str = "<map in memory>";

/// The footprint kind of a mover as written in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MoverShapeKind {
    /// A disc (`radius`).
    Disc,
    /// An axis-aligned box (`half_width`, `half_height`).
    Box,
}

/// The robot: a differential drive with a disc footprint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSpec {
    /// Footprint disc radius, cells (0 = point robot).
    pub radius: Real,
    /// Linear speed `v`, cells/s.
    pub speed: Real,
    /// Angular speed `ω` turning in place, rad/s.
    pub angular_speed: Real,
    /// Track width `W` (wheel separation), cells.
    pub track_width: Real,
}

/// How the robot follows its route (`robot.motion`, SPEC §13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// Turn in place, then drive straight (the seed mode).
    TurnAndTravel,
    /// Pure pursuit with exact arcs per control step.
    TurnWhileTravel,
}

impl MotionKind {
    /// The name as written in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            MotionKind::TurnAndTravel => "turn_and_travel",
            MotionKind::TurnWhileTravel => "turn_while_travel",
        }
    }
}

/// The motion model and the drive's noise (SPEC §13 "Motion", "Actuator
/// noise"; keys of `[robot]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSpec {
    /// `robot.motion`.
    pub model: MotionKind,
    /// Pure-pursuit lookahead `L`, cells; `None` = λ/2 (`planner.range / 2`).
    pub lookahead: Option<Real>,
    /// Control steps per simulated second (turn-while-travel).
    pub control_hz: Real,
    /// Turn noise, rad per rad turned (standard deviation).
    pub turn_sigma: Real,
    /// Speed noise, fraction of the commanded speed (standard deviation).
    pub travel_sigma: Real,
    /// Heading drift while driving, rad per cell (standard deviation).
    pub heading_drift: Real,
    /// Distance within which a control point counts as reached, cells.
    pub waypoint_tolerance: Real,
}

impl MotionSpec {
    /// The effective lookahead for a planner range `range` (λ), cells.
    pub fn lookahead_for(&self, range: Real) -> Real {
        self.lookahead.unwrap_or(0.5 * range)
    }

    /// Whether every key has its seed-mode value.
    pub fn is_seed(&self) -> bool {
        *self == DEFAULTS.motion
    }
}

/// The range sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSpec {
    /// Sensor model.
    pub model: SensorModel,
    /// Maximum range, cells.
    pub max_range: Real,
    /// Cells of travel between extra scans; 0 = off.
    pub sense_every: Real,
    /// Sensing while moving (SPEC §13): scans per simulated second during
    /// turns and travel, at the exact pose of that instant; `None` (the seed
    /// mode) = off.
    pub rate_hz: Option<Real>,
    /// Range noise: standard deviation of each reading's distance, cells
    /// (SPEC §13; 0 = exact, the seed mode).
    pub range_sigma: Real,
    /// Probability that a reading is lost (0 = never).
    pub dropout: Real,
    /// Probability that a reading is a spurious return nearer than the
    /// truth (0 = never).
    pub false_hit: Real,
}

/// Parameters common to every planner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerSpec {
    /// Maximum edge length λ, cells.
    pub range: Real,
    /// Probability of sampling the goal, in `[0, 1]`.
    pub goal_bias: Real,
    /// Sample budget per planner call.
    pub max_samples: u64,
    /// Extra samples after the first solution (RRT*, RRT-Dynamic); 0 = stop at the first.
    pub refine_samples: u64,
    /// Wall-clock cap per planner call, seconds; `None` (the seed mode) = no
    /// cap. A call that reaches it fails like an exhausted budget (typed
    /// `TimeLimit`); results under a cap depend on the machine's speed.
    pub max_time_s: Option<Real>,
    /// What planning makes of unknown cells of a log-odds local map (SPEC
    /// §13, `planner.unknown`); `Free` (the seed's optimism) otherwise.
    pub unknown: UnknownCells,
}

/// How the local map learns from scans (`[local_map] model`, SPEC §13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LocalMapKind {
    /// Static hits accumulate, unseen space is free (`hits`, the seed mode).
    #[default]
    Hits,
    /// Log-odds carving along each beam, tri-state cells (`log_odds`).
    LogOdds,
}

impl LocalMapKind {
    /// The name scenario files and Python use (`hits`, `log_odds`).
    pub fn as_str(self) -> &'static str {
        match self {
            LocalMapKind::Hits => "hits",
            LocalMapKind::LogOdds => "log_odds",
        }
    }

    /// The kind called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        [LocalMapKind::Hits, LocalMapKind::LogOdds].into_iter().find(|k| k.as_str() == name)
    }
}

/// The local map (`[local_map]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LocalMapSpec {
    /// The model.
    pub model: LocalMapKind,
}

impl Scenario {
    /// The local-map model a mission of this scenario builds: the
    /// `[local_map] model` with the `planner.unknown` rule.
    pub fn local_map_model(&self) -> LocalMapModel {
        match self.local_map.model {
            LocalMapKind::Hits => LocalMapModel::Hits,
            LocalMapKind::LogOdds => LocalMapModel::LogOdds { unknown: self.planner.unknown },
        }
    }
}

/// When a mission gives up (`step_limit`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitsSpec {
    /// Maximum number of motion commands.
    pub max_steps: u64,
    /// Maximum simulated time, seconds.
    pub max_time_s: Real,
}

/// One moving obstacle: a shape moving at constant speed along waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct MoverSpec {
    /// Footprint, cells.
    pub shape: MoverShape,
    /// Speed along the path, cells/s (0 = standing still).
    pub speed: Real,
    /// Waypoints, cells (at least one).
    pub path: Vec<Point>,
    /// Ping-pong or loop.
    pub mode: PathMode,
    /// Head start along the path, seconds.
    pub phase: Real,
}

/// The one table of scenario defaults (see the module docs for units and
/// valid ranges). Every key a scenario file omits takes its value from here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenarioDefaults {
    /// `goal_tolerance`, cells.
    pub goal_tolerance: Real,
    /// `[robot]`.
    pub robot: RobotSpec,
    /// `[sensor]`, with `sense_every` for scenarios without movers.
    pub sensor: SensorSpec,
    /// `sensor.sense_every` for scenarios with movers, cells.
    pub sense_every_with_movers: Real,
    /// `[planner]`.
    pub planner: PlannerSpec,
    /// `[limits]`.
    pub limits: LimitsSpec,
    /// `movers[i].shape`.
    pub mover_shape: MoverShapeKind,
    /// `movers[i].radius` (discs), cells.
    pub mover_radius: Real,
    /// `movers[i].half_width` and `half_height` (boxes), cells.
    pub mover_half_extent: Real,
    /// `movers[i].speed`, cells/s.
    pub mover_speed: Real,
    /// `movers[i].mode`.
    pub mover_mode: PathMode,
    /// `movers[i].phase`, seconds.
    pub mover_phase: Real,
    /// `people[i].radius` on maps without a resolution, cells.
    pub person_radius: Real,
    /// `people[i].radius` on maps with a resolution, metres.
    pub person_radius_m: Real,
    /// `people[i].speed` on maps without a resolution, cells/s.
    pub person_speed: Real,
    /// `people[i].speed` on maps with a resolution, m/s.
    pub person_speed_mps: Real,
    /// `[local_map]`.
    pub local_map: LocalMapSpec,
    /// The motion keys of `[robot]`.
    pub motion: MotionSpec,
}

/// The defaults of every optional scenario key (SPEC §12 planner defaults).
pub const DEFAULTS: ScenarioDefaults = ScenarioDefaults {
    goal_tolerance: 1.0,
    robot: RobotSpec { radius: 0.0, speed: 20.0, angular_speed: std::f64::consts::FRAC_PI_2, track_width: 10.0 },
    sensor: SensorSpec {
        model: SensorModel::Beams,
        max_range: 150.0,
        sense_every: 0.0,
        rate_hz: None,
        range_sigma: 0.0,
        dropout: 0.0,
        false_hit: 0.0,
    },
    sense_every_with_movers: 10.0,
    planner: PlannerSpec {
        range: 50.0,
        goal_bias: RrtParams::DEFAULT.goal_bias,
        max_samples: Budget::DEFAULT.max_samples,
        refine_samples: RrtStarParams::DEFAULT.refine_samples,
        max_time_s: None,
        unknown: UnknownCells::Free,
    },
    limits: LimitsSpec { max_steps: 10_000, max_time_s: 3600.0 },
    mover_shape: MoverShapeKind::Disc,
    mover_radius: 5.0,
    mover_half_extent: 5.0,
    mover_speed: 12.0,
    mover_mode: PathMode::PingPong,
    mover_phase: 0.0,
    person_radius: 3.0,
    person_radius_m: 0.25,
    person_speed: 15.0,
    person_speed_mps: 1.3,
    local_map: LocalMapSpec { model: LocalMapKind::Hits },
    motion: MotionSpec {
        model: MotionKind::TurnAndTravel,
        lookahead: None,
        control_hz: 20.0,
        turn_sigma: 0.0,
        travel_sigma: 0.0,
        heading_drift: 0.0,
        waypoint_tolerance: 1.0,
    },
};

impl Default for ScenarioDefaults {
    /// [`DEFAULTS`].
    fn default() -> Self {
        DEFAULTS
    }
}

/// A parsed, not yet resolved scenario file: the raw [`ScenarioConfig`] plus
/// where it came from (for messages and relative paths).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioFile {
    file: String,
    base_dir: Option<PathBuf>,
    default_name: String,
    text: String,
    config: ScenarioConfig,
    /// A preset imposed by the caller ([`ScenarioFile::set_preset`]),
    /// taking precedence over the file's `preset` key.
    preset: Option<Preset>,
}

impl ScenarioFile {
    /// Reads and parses the scenario at `path` (a regular file of at most
    /// [`MAX_SMALL_TEXT_BYTES`], 1 MiB). The map path is taken relative to
    /// the file's directory; the default name is the file stem.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = read_text_file(path, MAX_SMALL_TEXT_BYTES)
            .map_err(|e| ScenarioError::Io { file: file.clone(), message: e.to_string() })?;
        Self::parse(&text, &file)
    }

    /// Parses scenario `text` that came from `file` (a path: its directory is
    /// the base of the map path and its stem the default name; also the name
    /// in error messages). Reports TOML syntax, unknown keys, wrong types and
    /// missing required keys with their line.
    ///
    /// ```
    /// use indoorsim_sim::ScenarioFile;
    /// let err = ScenarioFile::parse("map = \"m.png\"\nstart = [1, 1]\ngoal = [5, 5]\nspeed = 3\n", "x.toml")
    ///     .unwrap_err();
    /// assert!(err.to_string().starts_with("scenario x.toml line 4: unknown field `speed`"), "{err}");
    /// ```
    pub fn parse(text: &str, file: &str) -> Result<Self, ScenarioError> {
        let path = Path::new(file);
        let base_dir = path.parent().map(Path::to_path_buf);
        let default_name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        Self::parse_with(text, file.to_string(), base_dir, default_name)
    }

    /// Parses with an explicit label, base directory and default name (used
    /// for built-in scenarios, which have no directory).
    pub(crate) fn parse_with(
        text: &str,
        file: String,
        base_dir: Option<PathBuf>,
        default_name: String,
    ) -> Result<Self, ScenarioError> {
        let config: ScenarioConfig = toml::from_str(text).map_err(|e| {
            let message = compact_numbers_in(&e.message().trim().replace('\n', " "));
            // Name the key when the error points at a `key = value` line's value.
            let key = e.span().and_then(|s| key_before(text, s.start));
            ScenarioError::Parse {
                line: e.span().and_then(|s| line_of(text, s.start)),
                message: key.map_or_else(|| message.clone(), |key| format!("{key}: {message}")),
                file: file.clone(),
            }
        })?;
        Ok(Self { file, base_dir, default_name, text: text.to_string(), config, preset: None })
    }

    /// The name this file goes by in messages (the path as given, or
    /// `builtin:<name>`).
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The raw parsed configuration.
    pub fn config(&self) -> &ScenarioConfig {
        &self.config
    }

    /// The map's path: the `map` key joined to the scenario file's directory
    /// (just the `map` key for built-ins).
    pub fn map_path(&self) -> PathBuf {
        let map = Path::new(self.config.map.get_ref());
        match &self.base_dir {
            Some(dir) => dir.join(map),
            None => map.to_path_buf(),
        }
    }

    /// Whether any `*_m` key is set, i.e. whether [`ScenarioFile::resolve`]
    /// will need the map's resolution.
    pub fn uses_metres(&self) -> bool {
        resolve::uses_metres(&self.config)
    }

    /// Imposes `preset` on this scenario, whatever its `preset` key says:
    /// the keys the file leaves unset take that preset's values
    /// ([`Preset`]); keys it sets keep theirs.
    pub fn set_preset(&mut self, preset: Preset) {
        self.preset = Some(preset);
    }

    /// Validates every value, fills in the defaults (those of the preset in
    /// force, [`Preset`]) and converts `*_m` keys with `map_resolution`
    /// (metres per cell; `None` for maps without one).
    pub fn resolve(&self, map_resolution: Option<Real>) -> Result<Scenario, ScenarioError> {
        resolve::resolve(self, map_resolution)
    }
}

/// The key of the `key = value` line whose value starts at byte `offset`.
fn key_before(text: &str, offset: usize) -> Option<String> {
    let line_start = text.get(..offset)?.rfind('\n').map_or(0, |i| i + 1);
    let (key, value) = text.get(line_start..offset)?.split_once('=')?;
    let key = key.trim();
    let plain = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    (plain && value.trim().is_empty()).then(|| key.to_string())
}

/// 1-based line of byte `offset` in `text`, if the offset lies in it.
fn line_of(text: &str, offset: usize) -> Option<usize> {
    text.get(..offset).map(|before| before.bytes().filter(|&b| b == b'\n').count() + 1)
}

/// Source lines of the values [`Scenario::check_placement`] reports on.
#[derive(Debug, Clone, Default, PartialEq)]
struct PlacementLines {
    radius: Option<usize>,
    start: Option<usize>,
    goal: Option<usize>,
    movers: Vec<Option<usize>>,
}

/// A resolved, validated scenario: every value in cells (cells/s, rad/s,
/// seconds), every default filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Short name (file stem by default).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// The scenario file's name in messages.
    pub file: String,
    /// The `map` key as written.
    pub map: String,
    /// The map's path, relative to the working directory (see [`ScenarioFile::map_path`]).
    pub map_path: PathBuf,
    /// Start position, cells. The robot starts with heading 0.
    pub start: Point,
    /// Goal position, cells.
    pub goal: Point,
    /// Distance to the goal within which the goal edge is tried and the goal
    /// counts as reached, cells.
    pub goal_tolerance: Real,
    /// The robot.
    pub robot: RobotSpec,
    /// The sensor.
    pub sensor: SensorSpec,
    /// Common planner parameters.
    pub planner: PlannerSpec,
    /// Mission limits.
    pub limits: LimitsSpec,
    /// Moving obstacles (empty for static scenarios).
    pub movers: Vec<MoverSpec>,
    /// People moved by the social force model (empty without people).
    pub people: Vec<indoorsim_core::people::PersonSpec>,
    /// The preset whose defaults filled the keys the file left unset (its
    /// values are in the fields above; the name is only shown).
    pub preset: Preset,
    /// Flows spawning people (empty without flows).
    pub flows: Vec<indoorsim_core::people::FlowSpec>,
    /// The local map (SPEC §13).
    pub local_map: LocalMapSpec,
    /// The motion model and actuator noise (`[robot]` keys, SPEC §13).
    pub motion: MotionSpec,
    lines: PlacementLines,
}

impl Scenario {
    /// The scenario as TOML with every default filled in and a unit comment
    /// on each line (what `scenarios --show` prints). Parsing it back and
    /// resolving without a resolution gives the same values.
    pub fn to_toml(&self) -> String {
        render::render(self, true)
    }

    /// [`Scenario::to_toml`] whose `map` key loads back from any directory:
    /// a built-in's map as `builtin:NAME` (the embedded map), a file's map
    /// as an absolute path. A scenario made on a map from memory
    /// ([`Scenario::on_map`]) keeps its label, which names no file.
    ///
    /// ```
    /// use indoorsim_sim::PreparedScenario;
    /// let a = PreparedScenario::load("A").unwrap();
    /// assert!(a.scenario().to_portable_toml().contains("map = \"builtin:A\""));
    /// ```
    pub fn to_portable_toml(&self) -> String {
        let map = match self.file.strip_prefix(BUILTIN_MAP_PREFIX) {
            Some(name) => format!("{BUILTIN_MAP_PREFIX}{name}"),
            None if self.file.starts_with(MEMORY_PREFIX) => self.map.clone(),
            None => std::path::absolute(&self.map_path).unwrap_or_else(|_| self.map_path.clone()).display().to_string(),
        };
        render::render_with_map(self, &map, true)
    }

    /// A scenario named `name` from `start` to `goal` (cells) on a map held
    /// in memory (`map_resolution`: its metres per cell, if any), every other
    /// value from [`DEFAULTS`]; its file label is `memory:NAME`. Prepare it
    /// on the map with [`crate::PreparedScenario::new`], which checks the
    /// placement.
    ///
    /// ```
    /// use indoorsim_sim::{Point, Scenario};
    /// let s = Scenario::on_map("door", Point::new(1.5, 1.5), Point::new(8.5, 1.5), None).unwrap();
    /// assert_eq!((s.name.as_str(), s.file.as_str(), s.robot.speed), ("door", "memory:door", 20.0));
    /// assert!(Scenario::on_map("", Point::new(1.5, 1.5), Point::new(8.5, 1.5), None).is_err());
    /// ```
    pub fn on_map(name: &str, start: Point, goal: Point, map_resolution: Option<Real>) -> Result<Self, ScenarioError> {
        let text = format!(
            "name = {}\nmap = {}\nstart = {}\ngoal = {}\n",
            render::string(name),
            render::string(MEMORY_MAP),
            render::point(start),
            render::point(goal)
        );
        let file = ScenarioFile::parse_with(&text, format!("{MEMORY_PREFIX}{name}"), None, name.to_string())?;
        file.resolve(map_resolution)
    }

    /// Marks the scenario's map as one held in memory, as after its map was
    /// replaced by another (Python's `Scenario.map = ...`): the file label
    /// becomes `memory:NAME` and the `map` key names no file, so neither
    /// [`Scenario::to_portable_toml`] nor the hash claim the old map.
    ///
    /// ```
    /// use indoorsim_sim::PreparedScenario;
    /// let mut a = PreparedScenario::load("A").unwrap().scenario().clone();
    /// a.use_memory_map();
    /// assert_eq!(a.file, "memory:A");
    /// assert!(!a.to_portable_toml().contains("builtin:"));
    /// ```
    pub fn use_memory_map(&mut self) {
        self.file = format!("{MEMORY_PREFIX}{}", self.name);
        self.map = MEMORY_MAP.to_string();
        self.map_path = PathBuf::from(MEMORY_MAP);
    }

    /// The scenario whose [`Scenario::canonical_toml`] is `text`, labelled
    /// `file` with its map at `map_path` (how a scenario crosses a process
    /// boundary: the same values, hence the same [`Scenario::hash`]).
    ///
    /// ```
    /// use indoorsim_sim::{PreparedScenario, Scenario};
    /// let b = PreparedScenario::load("B").unwrap();
    /// let s = b.scenario();
    /// let back = Scenario::from_canonical(&s.canonical_toml(), &s.file, &s.map_path, None).unwrap();
    /// assert_eq!((back.hash(), &back.file, &back.map_path), (s.hash(), &s.file, &s.map_path));
    /// ```
    pub fn from_canonical(
        text: &str,
        file: &str,
        map_path: &Path,
        map_resolution: Option<Real>,
    ) -> Result<Self, ScenarioError> {
        let parsed = ScenarioFile::parse_with(text, file.to_string(), None, String::new())?;
        let mut scenario = parsed.resolve(map_resolution)?;
        scenario.map_path = map_path.to_path_buf();
        Ok(scenario)
    }

    /// The canonical rendering: [`Scenario::to_toml`] without comments. Its
    /// bytes define [`Scenario::hash`].
    pub fn canonical_toml(&self) -> String {
        render::render(self, false)
    }

    /// A stable 64-bit hash of the resolved scenario: FNV-1a 64 ([`fnv1a64`])
    /// of [`Scenario::canonical_toml`]. Covers every resolved value and the
    /// map's name, not the map's contents (hash those with [`fnv1a64`] too).
    pub fn hash(&self) -> u64 {
        fnv1a64(self.canonical_toml().as_bytes())
    }

    /// [`Scenario::hash`] as 16 lower-case hex digits (the JSON meta line's form).
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.hash())
    }

    /// Straight-line start–goal distance, cells (the denominator of the
    /// distance ratio; validation makes it larger than the goal tolerance).
    pub fn straight_line_distance(&self) -> Real {
        (self.goal - self.start).norm()
    }
}
