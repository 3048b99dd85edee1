//! The scenario file as written: every key optional except `map`, every value
//! [`Spanned`] so validation can name its line. Unknown keys are rejected
//! (`deny_unknown_fields`). Nothing here is validated or defaulted; that is
//! [`super::ScenarioFile::resolve`]'s job.

use serde::Deserialize;
use toml::Spanned;

use indoorsim_core::people::WalkMode;

use indoorsim_core::local_map::UnknownCells;

use super::{LocalMapKind, MotionKind, MoverShapeKind, PathMode, SensorModel};

/// A spanned number (cells, cells/s, rad/s, seconds or metres).
type Num = Option<Spanned<f64>>;
/// A spanned integer (counts).
type Int = Option<Spanned<i64>>;
/// A spanned `[x, y]` position, cells: read as a list so the resolver can
/// refuse a wrong length (a fixed-size array would drop a third value).
type Pos = Option<Spanned<Vec<f64>>>;

/// The top level of a scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// `name`: short name.
    pub name: Option<Spanned<String>>,
    /// `description`: one line.
    pub description: Option<Spanned<String>>,
    /// `map`: path of the map, relative to the scenario file (required).
    pub map: Spanned<String>,
    /// `start`: `[x, y]`, cells (required).
    pub start: Pos,
    /// `goal`: `[x, y]`, cells (required).
    pub goal: Pos,
    /// `goal_tolerance`, cells.
    pub goal_tolerance: Num,
    /// `goal_tolerance_m`, metres.
    pub goal_tolerance_m: Num,
    /// `preset`: the name of a set of defaults (`"seed"`, `"realistic"`).
    pub preset: Option<Spanned<String>>,
    /// `[robot]`.
    #[serde(default)]
    pub robot: RobotConfig,
    /// `[sensor]`.
    #[serde(default)]
    pub sensor: SensorConfig,
    /// `[planner]`.
    #[serde(default)]
    pub planner: PlannerConfig,
    /// `[limits]`.
    #[serde(default)]
    pub limits: LimitsConfig,
    /// `[[movers]]`, in file order.
    #[serde(default)]
    pub movers: Vec<Spanned<MoverConfig>>,
    /// `[[people]]`, in file order.
    #[serde(default)]
    pub people: Vec<Spanned<PersonConfig>>,
    /// `[[flows]]`, in file order.
    #[serde(default)]
    pub flows: Vec<Spanned<FlowConfig>>,
    /// `[local_map]`.
    #[serde(default)]
    pub local_map: LocalMapConfig,
}

/// The `[local_map]` table (SPEC §13).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocalMapConfig {
    /// `model`: `"hits"` or `"log_odds"`.
    pub model: Option<Spanned<LocalMapKind>>,
}

/// The `[robot]` table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// `radius`, cells.
    pub radius: Num,
    /// `radius_m`, metres.
    pub radius_m: Num,
    /// `speed`, cells/s.
    pub speed: Num,
    /// `speed_m`, m/s.
    pub speed_m: Num,
    /// `angular_speed`, rad/s.
    pub angular_speed: Num,
    /// `track_width`, cells.
    pub track_width: Num,
    /// `track_width_m`, metres.
    pub track_width_m: Num,
    /// `motion`: `"turn_and_travel"` or `"turn_while_travel"` (SPEC §13).
    pub motion: Option<Spanned<MotionKind>>,
    /// `lookahead`, cells (pure pursuit).
    pub lookahead: Num,
    /// `lookahead_m`, metres.
    pub lookahead_m: Num,
    /// `control_hz`, control steps per simulated second.
    pub control_hz: Num,
    /// `turn_sigma`, rad per rad turned.
    pub turn_sigma: Num,
    /// `travel_sigma`, fraction of the speed.
    pub travel_sigma: Num,
    /// `heading_drift`, rad per cell driven.
    pub heading_drift: Num,
    /// `waypoint_tolerance`, cells.
    pub waypoint_tolerance: Num,
    /// `waypoint_tolerance_m`, metres.
    pub waypoint_tolerance_m: Num,
}

/// The `[sensor]` table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    /// `model`: `"beams"` or `"bins"`.
    pub model: Option<Spanned<SensorModel>>,
    /// `max_range`, cells.
    pub max_range: Num,
    /// `max_range_m`, metres.
    pub max_range_m: Num,
    /// `sense_every`, cells of travel.
    pub sense_every: Num,
    /// `sense_every_m`, metres of travel.
    pub sense_every_m: Num,
    /// `rate_hz`, scans per simulated second while moving (SPEC §13).
    pub rate_hz: Num,
    /// `range_sigma`, cells: Gaussian range noise (SPEC §13).
    pub range_sigma: Num,
    /// `range_sigma_m`, metres.
    pub range_sigma_m: Num,
    /// `dropout`, probability per reading.
    pub dropout: Num,
    /// `false_hit`, probability per reading.
    pub false_hit: Num,
}

/// The `[planner]` table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerConfig {
    /// `range` (λ), cells.
    pub range: Num,
    /// `range_m`, metres.
    pub range_m: Num,
    /// `goal_bias`, probability.
    pub goal_bias: Num,
    /// `max_samples` per call.
    pub max_samples: Int,
    /// `refine_samples` after the first solution.
    pub refine_samples: Int,
    /// `max_time_s`, wall-clock seconds per planner call.
    pub max_time_s: Num,
    /// `unknown`: `"free"` or `"blocked"` (SPEC §13).
    pub unknown: Option<Spanned<UnknownCells>>,
}

/// The `[limits]` table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsConfig {
    /// `max_steps`, motion commands.
    pub max_steps: Int,
    /// `max_time_s`, simulated seconds.
    pub max_time_s: Num,
}

/// One `[[movers]]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoverConfig {
    /// `shape`: `"disc"` or `"box"`.
    pub shape: Option<Spanned<MoverShapeKind>>,
    /// `radius` (discs), cells.
    pub radius: Num,
    /// `radius_m` (discs), metres.
    pub radius_m: Num,
    /// `half_width` (boxes), cells.
    pub half_width: Num,
    /// `half_width_m` (boxes), metres.
    pub half_width_m: Num,
    /// `half_height` (boxes), cells.
    pub half_height: Num,
    /// `half_height_m` (boxes), metres.
    pub half_height_m: Num,
    /// `speed`, cells/s.
    pub speed: Num,
    /// `speed_m`, m/s.
    pub speed_m: Num,
    /// `path`: waypoints `[[x, y], …]`, cells (required). Each waypoint is
    /// read as a list so that one of the wrong length is reported, not cut.
    pub path: Spanned<Vec<Vec<f64>>>,
    /// `mode`: `"ping-pong"` or `"loop"`.
    pub mode: Option<Spanned<PathMode>>,
    /// `phase`, seconds of head start.
    pub phase: Num,
}

/// A person's `speed`: a number or the word `"random"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum SpeedValue {
    /// A fixed speed (cells/s, or m/s for `speed_m`).
    Number(f64),
    /// A word; only `"random"` is valid.
    Word(String),
}

/// One `[[people]]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PersonConfig {
    /// `radius`, cells.
    pub radius: Num,
    /// `radius_m`, metres.
    pub radius_m: Num,
    /// `speed`: desired speed, cells/s, or `"random"`.
    pub speed: Option<Spanned<SpeedValue>>,
    /// `speed_m`: desired speed, m/s.
    pub speed_m: Num,
    /// `path`: waypoints `[[x, y], …]`, cells (required).
    pub path: Spanned<Vec<Vec<f64>>>,
    /// `mode`: `"loop"`, `"ping-pong"` or `"vanish"`.
    pub mode: Option<Spanned<WalkMode>>,
    /// `ignores_robot`: whether the person walks as if the robot were not there.
    pub ignores_robot: Option<Spanned<bool>>,
}

/// One `[[flows]]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlowConfig {
    /// `rate_per_min`: mean spawns per minute (required).
    pub rate_per_min: Spanned<f64>,
    /// `spawn`: `[x_min, y_min, x_max, y_max]`, cells (required).
    pub spawn: Spanned<Vec<f64>>,
    /// `destination`: `[x_min, y_min, x_max, y_max]`, cells (required).
    pub destination: Spanned<Vec<f64>>,
    /// `radius`, cells.
    pub radius: Num,
    /// `radius_m`, metres.
    pub radius_m: Num,
    /// `speed`: desired speed, cells/s, or `"random"`.
    pub speed: Option<Spanned<SpeedValue>>,
    /// `speed_m`: desired speed, m/s.
    pub speed_m: Num,
    /// `ignores_robot`: whether the flow's people walk as if the robot were not there.
    pub ignores_robot: Option<Spanned<bool>>,
    /// `phase`: seconds the flow has been running when the mission starts.
    pub phase: Num,
}
