//! The mission loop, scenarios, metrics and the benchmark runner of indoorsim.

pub mod bench;
pub mod error;
mod font;
pub mod metrics;
pub mod mission;
pub mod observer;
pub mod optimal;
pub mod plot;
pub mod query;
pub mod render;
pub mod runner;
pub mod scenario;
pub mod seed;
pub mod summary;
pub mod trace;

pub use bench::{BenchOptions, BenchOutput, Job, Progress, ProgressFn, make_jobs, run_jobs};
pub use error::{ScenarioError, SimError};
pub use indoorsim_planners::PlannerConfig;
pub use metrics::{CollisionKind, RunMetrics, RunStatus};
pub use mission::{Mission, MissionConfig, MissionState, MissionTally, Outcome};
pub use observer::{MissionEvent, MissionObserver, NoObserver};
pub use optimal::{OptimalError, OptimalPath, VisibilityGraph, optimal_path, optimal_path_length};
pub use query::{PlanOutcome, PlanQuery, QueryError};
pub use render::{Beams, Caption, MissionScene, RenderError, RenderObserver, render_mission, render_picture};
pub use runner::{PlannerChoice, PreparedScenario};
pub use scenario::{
    BEAM_RESOLVED_RANGE, BuiltinScenario, DEFAULTS, LimitsSpec, MoverMode, MoverShapeKind, MoverSpec, PlannerSpec,
    RobotSpec, Scenario, ScenarioDefaults, ScenarioFile, ScenarioRegistry, ScenarioWarning, SensorKind, SensorSpec,
    builtin_scenarios, fnv1a64,
};
pub use seed::{StreamId, derive_seed, run_seed, stream_rng};
pub use summary::{BenchSummary, MetricStats, summarize};
pub use trace::{TimedPose, Trace, TraceObserver, TracedOutcome, TracedRoute};
