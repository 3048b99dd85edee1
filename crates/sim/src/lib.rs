//! The mission loop, scenarios, metrics and the benchmark runner of indoorsim.

pub mod bench;
pub mod bench_file;
pub mod benchmark;
pub mod compare;
pub mod error;
pub mod exact_json;
mod font;
pub mod jsonl;
pub mod map_info;
pub mod merge;
pub mod message;
pub mod meta;
pub mod metrics;
pub mod mission;
pub mod observer;
pub mod optimal;
pub mod path_metrics;
pub mod plan_report;
pub mod plot;
pub mod query;
pub mod render;
pub mod report;
pub mod runner;
pub mod scenario;
pub mod seed;
pub mod selection;
pub mod summary;
pub mod trace;

pub use bench::{
    BenchOptions, BenchOutput, Job, JobList, JobPool, JobSource, Progress, ProgressFn, RunIndices, StreamEnd,
    make_jobs, run_jobs,
};
pub use bench_file::{BenchFile, RecordsError};
pub use benchmark::{
    BenchPlanner, BenchReport, BenchSpec, BuildPlanner, MAX_RUNS, MAX_STREAMED_RUNS, Shard, Streamed, StreamedBench,
    mission_count, run_bench, run_bench_shard, shard_mission_count, stream_bench,
};
pub use error::{ScenarioError, SimError};
/// World-model types the faces (CLI, Python) use, so that they depend on sim alone.
pub use indoorsim_core::{
    CellState, CoreError, GeoReference, LocalMapModel, MapError, Occupancy, OccupancyGrid, PathMode, Point, Pose, Real,
    UnknownCells, load as load_map, sensor, sensor::SensorModel,
};
/// The planner interface, for planners written outside the workspace (Python planners).
pub use indoorsim_planners::{
    Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerConfig, PlannerInfo, all_planner_names, by_name,
    collision::CollisionChecker, planner_names,
};
pub use jsonl::{Line, push_line};
pub use map_info::MapInfo;
pub use merge::merge_shards;
pub use message::one_line;
pub use meta::{MapMeta, Meta, MetaSubject, PlannerMeta, ScenarioMeta, ShardMeta};
pub use metrics::{CollisionKind, RunMetrics, RunStatus};
pub use mission::{Mission, MissionConfig, MissionState, MissionTally, MotionModel, Outcome};
pub use observer::{MissionEvent, MissionObserver, NoObserver};
pub use optimal::{
    OptimalError, OptimalPath, VisibilityGraph, cached_optimal_length, optimal_path, optimal_path_length,
};
pub use plan_report::{PlanRecord, PlanReport, PlanSpec, PlanSummary, plan_report};
pub use query::{PlanOutcome, PlanQuery, QueryError, check_inside};
pub use render::{
    Beams, Caption, MissionPicture, MissionScene, PictureFormat, RenderError, RenderObserver, render_mission,
    render_mission_picture, render_picture,
};
pub use runner::{PlannerChoice, PreparedScenario};
pub use scenario::{
    BEAM_RESOLVED_RANGE, BUILTIN_MAP_PREFIX, BuiltinScenario, DEFAULTS, LimitsSpec, LocalMapKind, LocalMapSpec,
    MoverShapeKind, MoverSpec, PlannerSpec, Preset, RobotSpec, Scenario, ScenarioDefaults, ScenarioFile,
    ScenarioRegistry, ScenarioWarning, SensorSpec, builtin_scenarios, fnv1a64,
};
pub use scenario::{MotionKind, MotionSpec};
pub use seed::{StreamId, derive_seed, run_seed, stream_rng};
pub use summary::{BenchSummary, MetricStats, SummaryBuilder, summarize};
pub use trace::{
    TimedPose, Trace, TraceDocument, TraceObserver, TracedOutcome, TracedPeople, TracedPerson, TracedRoute, TracedStop,
    trace_mission,
};
