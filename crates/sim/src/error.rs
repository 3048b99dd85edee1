//! Typed errors of the simulator crate. Messages are lower-case one-liners
//! that name the scenario file, the line (when known), the field and the
//! offending value, e.g.
//! `scenario maps/x.toml line 7: robot.radius must be >= 0, got -1`.

use indoorsim_core::{Compact, CoreError, MapError};

/// Renders the location prefix of a scenario message: `scenario FILE` or
/// `scenario FILE line N`.
fn at(file: &str, line: &Option<usize>) -> String {
    match line {
        Some(line) => format!("scenario {file} line {line}"),
        None => format!("scenario {file}"),
    }
}

/// Everything that can be wrong with a scenario file, from TOML syntax to a
/// start point inside a wall.
///
/// `file` is the name the scenario was loaded under (the path as given, or
/// `builtin:<name>` for a compiled-in scenario); `line` is 1-based and present
/// whenever the offending text can be located in the source.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The scenario file could not be read.
    #[error("scenario {file}: cannot read file: {message}")]
    Io {
        /// The path as given.
        file: String,
        /// The operating system's reason.
        message: String,
    },
    /// The text is not valid TOML, a key is unknown, a value has the wrong
    /// type or a required key is missing (the TOML/serde message verbatim).
    #[error("{}: {message}", at(.file, .line))]
    Parse {
        /// The scenario's name for messages.
        file: String,
        /// 1-based line of the problem, when known.
        line: Option<usize>,
        /// What the parser said.
        message: String,
    },
    /// A value is out of its valid range (negative, zero, NaN, infinite, …).
    #[error("{}: {field} must be {expected}, got {value}", at(.file, .line))]
    Invalid {
        /// The scenario's name for messages.
        file: String,
        /// 1-based line of the value, when known.
        line: Option<usize>,
        /// Dotted key as the user writes it (`robot.radius`, `movers[1].speed`).
        field: String,
        /// The valid range in words (`>= 0`, `> 0 and finite`).
        expected: String,
        /// The offending value as text.
        value: String,
    },
    /// Two keys that mean the same thing were both given (`radius` and `radius_m`).
    #[error("{}: {field} and {other} are both set; give only one", at(.file, .line))]
    Conflict {
        /// The scenario's name for messages.
        file: String,
        /// 1-based line of the second key, when known.
        line: Option<usize>,
        /// The first key.
        field: String,
        /// The key it conflicts with.
        other: String,
    },
    /// A required key is missing (also: neither of a key and its `_m` variant).
    #[error("{}: missing {field}", at(.file, .line))]
    Missing {
        /// The scenario's name for messages.
        file: String,
        /// 1-based line of the enclosing table, when known.
        line: Option<usize>,
        /// The key that must be given (`start`, `movers[0].radius`).
        field: String,
    },
    /// A `*_m` key was used but the map has no resolution (not a ROS map).
    #[error("{}: {field} is in metres but the map has no resolution; use {cells_field}", at(.file, .line))]
    NeedsResolution {
        /// The scenario's name for messages.
        file: String,
        /// 1-based line of the key, when known.
        line: Option<usize>,
        /// The metric key (`robot.radius_m`).
        field: String,
        /// The cell-unit key to use instead (`robot.radius`).
        cells_field: String,
    },
    /// A mover key that does not apply to its shape (`radius` on a box,
    /// `half_width` on a disc).
    #[error("{}: {field} does not apply to shape {shape:?}", at(.file, .line))]
    Inapplicable {
        /// The scenario's name for messages.
        file: String,
        /// 1-based line of the key, when known.
        line: Option<usize>,
        /// The key (`movers[0].radius`).
        field: String,
        /// The mover's shape as written (`box`).
        shape: String,
    },
    /// The start or goal (or a mover waypoint) does not fit the loaded map:
    /// outside it, or the robot's footprint touches an obstacle there.
    #[error("{}: {field} ({}, {}) {reason}", at(.file, .line), Compact::of(.x), Compact::of(.y))]
    Placement {
        /// The scenario's name for messages.
        file: String,
        /// 1-based line of the key, when known.
        line: Option<usize>,
        /// `start`, `goal` or `movers[i].path[j]`.
        field: String,
        /// x (column), cells.
        x: f64,
        /// y (row), cells.
        y: f64,
        /// What is wrong (`is outside the 40x30 map`, `is blocked (footprint radius 2)`).
        reason: String,
    },
    /// No built-in scenario has this name.
    #[error("unknown scenario {name:?}; built-in scenarios: {known}")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// Comma-separated list of the known names (`(none)` if there are none).
        known: String,
    },
}

/// The error type of the simulator crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A scenario is malformed or does not fit its map.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A map could not be read.
    #[error(transparent)]
    Map(#[from] MapError),
    /// Another world-model error.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The collision checker could not be built.
    #[error(transparent)]
    Checker(#[from] indoorsim_planners::collision::CollisionError),
    /// A planner name or parameter is wrong.
    #[error(transparent)]
    Planner(#[from] indoorsim_planners::PlanError),
    /// No planner has this name.
    #[error("unknown planner {name:?}; known planners: {known}")]
    UnknownPlanner {
        /// The name asked for.
        name: String,
        /// Comma-separated list of the known names.
        known: String,
    },
    /// A planner parameter override is malformed or names an unknown planner.
    #[error("--param {text:?}: {reason}")]
    BadOverride {
        /// The override as given.
        text: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A planner list named no planner.
    #[error("--planner names no planner")]
    NoPlanner,
    /// A repeat of a planning query planned differently from the first call.
    #[error("{planner} seed {seed}: a repeat planned differently (non-deterministic planner)")]
    NonDeterministic {
        /// Planner name.
        planner: String,
        /// The query's seed.
        seed: u64,
    },
    /// Two scenarios of one benchmark share a name, so their records could not be told apart.
    #[error("two scenarios are named {name:?}; records and summaries are keyed by name, so give each scenario its own")]
    DuplicateScenario {
        /// The shared name.
        name: String,
    },
    /// More worker threads than [`crate::bench::MAX_THREADS`].
    #[error("threads {threads}: at most {max} worker threads")]
    TooManyThreads {
        /// The count asked for.
        threads: usize,
        /// The cap.
        max: usize,
    },
    /// A runs count outside `1..=max`.
    #[error("runs {runs}: must be between 1 and {max} per planner and scenario (split larger studies by base seed)")]
    TooManyRuns {
        /// The count asked for.
        runs: u64,
        /// The cap, [`crate::benchmark::MAX_RUNS`].
        max: u64,
    },
    /// A shard that is not `K/N` with `0 <= K < N`.
    #[error("shard {value}: expected K/N with 0 <= K < N, e.g. 0/3")]
    InvalidShard {
        /// The shard as given.
        value: String,
    },
    /// A picture could not be drawn or encoded (a bad scale is bad input).
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    /// `plan --repeats` beyond [`crate::plan_report::MAX_REPEATS`].
    #[error("repeats {repeats}: must be between 1 and {max}")]
    TooManyRepeats {
        /// The repeats asked for.
        repeats: u64,
        /// The cap.
        max: u64,
    },
    /// A streamed benchmark's sink refused a record (the caller keeps why,
    /// e.g. a closed output).
    #[error("the benchmark's output stopped taking records")]
    SinkStopped,
    /// The benchmark's thread pool could not be started.
    #[error("cannot start a pool of {threads} threads: {message}")]
    ThreadPool {
        /// Requested thread count (0 = one per core).
        threads: usize,
        /// Rayon's reason.
        message: String,
    },
}

impl SimError {
    /// Whether the error is the caller's input (a bad scenario, map, planner
    /// name or parameter: exit code 2 in the CLI, `ValueError` in Python)
    /// rather than a failure of the run itself.
    pub fn is_bad_input(&self) -> bool {
        use crate::render::RenderError;
        match self {
            Self::ThreadPool { .. } | Self::NonDeterministic { .. } | Self::SinkStopped => false,
            Self::Render(err) => matches!(err, RenderError::BadScale(_) | RenderError::BadSize { .. }),
            _ => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_with_line_renders_the_documented_shape() {
        let err = ScenarioError::Invalid {
            file: "maps/x.toml".into(),
            line: Some(7),
            field: "robot.radius".into(),
            expected: ">= 0".into(),
            value: "-1".into(),
        };
        assert_eq!(err.to_string(), "scenario maps/x.toml line 7: robot.radius must be >= 0, got -1");
    }

    #[test]
    fn missing_without_line_omits_the_line() {
        let err = ScenarioError::Missing { file: "a.toml".into(), line: None, field: "start".into() };
        assert_eq!(err.to_string(), "scenario a.toml: missing start");
    }

    #[test]
    fn sim_error_wraps_scenario_error_transparently() {
        let inner = ScenarioError::UnknownBuiltin { name: "Z".into(), known: "A, B".into() };
        let err: SimError = inner.clone().into();
        assert_eq!(err.to_string(), inner.to_string());
        assert_eq!(err.to_string(), "unknown scenario \"Z\"; built-in scenarios: A, B");
    }
}
