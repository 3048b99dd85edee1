//! The benchmark use case shared by `indoorsim bench` and Python's
//! `bench()`: scenarios × planners × runs as missions, their records, the
//! summaries and the meta line.
//!
//! Planners are registry planners with parameter overrides or planners the
//! caller builds per mission (Python objects). Every registry planner is
//! built once per scenario before the first mission, so a bad override fails
//! before any work; scenario names must be unique, since records and
//! summaries are keyed by them.

use std::collections::HashSet;

use indoorsim_planners::{Planner, PlannerConfig};

use crate::bench::{BenchOptions, BenchOutput, Job, JobList, JobPool, RunIndices};
use crate::error::SimError;
use crate::jsonl::{Line, push_line};
use crate::meta::{Meta, PlannerMeta, ShardMeta};
use crate::metrics::RunMetrics;
use crate::observer::NoObserver;
use crate::runner::{PlannerChoice, PreparedScenario};
use crate::summary::BenchSummary;

/// The most runs per (scenario, planner) a call that keeps its records in
/// memory takes ([`run_bench`], `plan`, Python's `bench`: about 0.5 KB a
/// record); larger studies stream ([`stream_bench`]) or run as several calls
/// with other base seeds.
pub const MAX_RUNS: u64 = 100_000;

/// The most runs per (scenario, planner) a streamed benchmark
/// ([`stream_bench`], the CLI's `bench`) takes: its records are written as
/// they come, and only the summaries' metric values stay in memory.
pub const MAX_STREAMED_RUNS: u64 = 1_000_000_000;

/// Checks a runs count against `max` ([`MAX_RUNS`] or [`MAX_STREAMED_RUNS`]).
pub(crate) fn check_runs(runs: u64, max: u64) -> Result<(), SimError> {
    if (1..=max).contains(&runs) { Ok(()) } else { Err(SimError::TooManyRuns { runs, max }) }
}

/// Builds a caller's planner for the mission with the given seed.
pub type BuildPlanner<'a> = dyn Fn(u64) -> Result<Box<dyn Planner>, SimError> + Sync + 'a;

/// One planner of a benchmark.
pub enum BenchPlanner<'a> {
    /// A registry planner with its overrides (applied after the scenario's
    /// own planner parameters).
    Registry(PlannerChoice),
    /// A planner the caller builds for each mission, recorded as `name`.
    Custom {
        /// The name the records carry.
        name: String,
        /// Called once per mission with the mission's seed.
        build: &'a BuildPlanner<'a>,
    },
}

impl BenchPlanner<'_> {
    /// What the records are grouped under: a sweep variant's label, else
    /// the planner name.
    pub fn name(&self) -> &str {
        match self {
            Self::Registry(choice) => choice.variant.as_deref().unwrap_or(&choice.name),
            Self::Custom { name, .. } => name,
        }
    }

    /// The planner as a shard's meta line names it: its name and overrides.
    fn meta(&self) -> PlannerMeta {
        let params = match self {
            Self::Registry(choice) => choice.params.iter().map(|(k, v)| [k.clone(), v.clone()]).collect(),
            Self::Custom { .. } => Vec::new(),
        };
        PlannerMeta { name: self.name().to_string(), params }
    }

    /// What builds this planner's missions on `scenario`: a registry
    /// planner's typed configuration, resolved now, or the caller's builder.
    fn resolve(&self, scenario: &PreparedScenario) -> Result<Resolved<'_>, SimError> {
        match self {
            Self::Registry(choice) => Ok(Resolved::Config(scenario.planner_config(choice)?)),
            Self::Custom { build, .. } => Ok(Resolved::Custom(*build)),
        }
    }
}

/// A benchmark planner ready to build one planner per mission.
enum Resolved<'a> {
    Config(PlannerConfig),
    Custom(&'a BuildPlanner<'a>),
}

impl Resolved<'_> {
    fn build(&self, seed: u64) -> Result<Box<dyn Planner>, SimError> {
        match self {
            Self::Config(config) => Ok(config.build()),
            Self::Custom(build) => build(seed),
        }
    }
}

impl std::fmt::Debug for BenchPlanner<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Registry(choice) => f.debug_tuple("Registry").field(choice).finish(),
            Self::Custom { name, .. } => f.debug_struct("Custom").field("name", name).finish_non_exhaustive(),
        }
    }
}

/// What to benchmark.
#[derive(Debug)]
pub struct BenchSpec<'a> {
    /// The scenarios, each with a distinct name.
    pub scenarios: Vec<&'a PreparedScenario>,
    /// The planners, in record order.
    pub planners: Vec<BenchPlanner<'a>>,
    /// Runs per (scenario, planner).
    pub runs: u64,
    /// Run `i` uses `run_seed(base_seed, i)` for every planner.
    pub base_seed: u64,
}

/// A finished benchmark: the meta line and the runner's output.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchReport {
    /// The meta line (scenarios, base seed, threads used).
    pub meta: Meta,
    /// Records, summaries and whether a cancellation cut it short.
    pub output: BenchOutput,
}

impl BenchReport {
    /// The report as JSON Lines: meta, run records, summaries.
    pub fn to_jsonl(&self) -> String {
        let mut out = String::new();
        push_line(&mut out, Line::Meta(&self.meta));
        for record in &self.output.runs {
            push_line(&mut out, Line::Run(record));
        }
        for summary in &self.output.summaries {
            push_line(&mut out, Line::Summary(summary));
        }
        out
    }
}

/// One shard of a benchmark (`bench --shard K/N`, SPEC §13): the runs with
/// `run_index % count == index`, for every scenario and planner, so `count`
/// machines share one benchmark and `indoorsim merge` joins their outputs.
///
/// ```
/// use indoorsim_sim::Shard;
/// let shard: Shard = "1/3".parse().unwrap();
/// assert_eq!((shard.index, shard.count), (1, 3));
/// assert!(shard.contains(4) && !shard.contains(3));
/// assert!("3/3".parse::<Shard>().is_err() && "1".parse::<Shard>().is_err() && "0/0".parse::<Shard>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0 … count − 1`.
    pub index: u64,
    /// How many shards the benchmark is cut into (≥ 1).
    pub count: u64,
}

impl Shard {
    /// Shard `index` of `count`; `index < count` is required.
    pub fn new(index: u64, count: u64) -> Result<Self, SimError> {
        if index < count {
            Ok(Self { index, count })
        } else {
            Err(SimError::InvalidShard { value: format!("{index}/{count}") })
        }
    }

    /// Whether run `run_index` belongs to this shard.
    pub fn contains(&self, run_index: u64) -> bool {
        run_index % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = SimError;

    /// `K/N`, e.g. `0/3`.
    fn from_str(text: &str) -> Result<Self, SimError> {
        let invalid = || SimError::InvalidShard { value: text.to_string() };
        let (index, count) = text.split_once('/').ok_or_else(invalid)?;
        let index = index.trim().parse().map_err(|_| invalid())?;
        let count = count.trim().parse().map_err(|_| invalid())?;
        Self::new(index, count).map_err(|_| invalid())
    }
}

/// The number of missions `spec` asks for.
pub fn mission_count(spec: &BenchSpec<'_>) -> u64 {
    spec.scenarios.len() as u64 * spec.planners.len() as u64 * spec.runs
}

/// The number of missions of `spec` that `shard` runs (all for `None`):
/// the run indices `K, K + N, …` below `runs`, for every scenario and planner.
///
/// ```
/// use indoorsim_sim::{BenchPlanner, BenchSpec, PlannerChoice, Shard, shard_mission_count};
/// let planners = vec![BenchPlanner::Registry(PlannerChoice::named("rrt"))];
/// let spec = BenchSpec { scenarios: vec![], planners, runs: 10, base_seed: 0 };
/// assert_eq!(shard_mission_count(&spec, Some(Shard::new(1, 3).unwrap())), 0);
/// ```
pub fn shard_mission_count(spec: &BenchSpec<'_>, shard: Option<Shard>) -> u64 {
    let runs = match shard {
        Some(s) => spec.runs.saturating_sub(s.index).div_ceil(s.count),
        None => spec.runs,
    };
    spec.scenarios.len() as u64 * spec.planners.len() as u64 * runs
}

/// Runs the benchmark of `spec` with `options` (threads, progress,
/// cancellation). The records are in scenario, planner, run order and
/// identical for any thread count. The first failing mission (a caller's
/// planner that cannot be built, say) stops the benchmark with its error.
///
/// ```
/// use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, PlannerChoice, PreparedScenario, run_bench};
/// let b = PreparedScenario::load("B").unwrap();
/// let spec = BenchSpec {
///     scenarios: vec![&b],
///     planners: vec![BenchPlanner::Registry(PlannerChoice::named("rrt-connect"))],
///     runs: 2,
///     base_seed: 0,
/// };
/// let report = run_bench(&spec, &BenchOptions::new(1)).unwrap();
/// assert_eq!(report.output.runs.len(), 2);
/// assert_eq!(report.meta.threads, 1);
/// ```
pub fn run_bench(spec: &BenchSpec<'_>, options: &BenchOptions<'_>) -> Result<BenchReport, SimError> {
    run_bench_shard(spec, None, options)
}

/// [`run_bench`] of the runs of `shard` only (all runs for `None`): the
/// records keep their run indices and seeds, and the meta line records the
/// shard with the whole benchmark's runs count and planners, so
/// [`crate::merge_shards`] can check that shards belong together.
///
/// ```
/// use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, PlannerChoice, PreparedScenario, Shard, run_bench_shard};
/// let b = PreparedScenario::load("B").unwrap();
/// let spec = BenchSpec {
///     scenarios: vec![&b],
///     planners: vec![BenchPlanner::Registry(PlannerChoice::named("rrt-connect"))],
///     runs: 5,
///     base_seed: 0,
/// };
/// let report = run_bench_shard(&spec, Some(Shard::new(1, 2).unwrap()), &BenchOptions::new(1)).unwrap();
/// assert_eq!(report.output.runs.iter().map(|r| r.run_index).collect::<Vec<_>>(), [1, 3]);
/// assert_eq!(report.meta.shard.unwrap().runs, 5);
/// ```
pub fn run_bench_shard(
    spec: &BenchSpec<'_>,
    shard: Option<Shard>,
    options: &BenchOptions<'_>,
) -> Result<BenchReport, SimError> {
    check_runs(spec.runs, MAX_RUNS)?;
    let (mut runs, mut skipped) = (Vec::new(), Vec::new());
    let mut meta = None;
    let end = stream_bench(spec, shard, options, |line| {
        match line {
            Streamed::Meta(m) => meta = Some(m.clone()),
            Streamed::Run { job, record } => {
                skipped.extend(runs.len() + skipped.len()..job);
                runs.push(record);
            }
        }
        Ok(())
    })?;
    skipped.extend(runs.len() + skipped.len()..shard_mission_count(spec, shard) as usize);
    let output =
        BenchOutput { cancelled: end.cancelled, skipped, runs, summaries: end.summaries, threads: end.threads };
    Ok(BenchReport { meta: meta.expect("the meta line comes first"), output })
}

/// What [`stream_bench`] hands its sink: the meta line first, then every
/// run record in order.
#[derive(Debug)]
#[allow(clippy::large_enum_variant, reason = "one value per record, consumed at once; a box would allocate per record")]
pub enum Streamed<'a> {
    /// The meta line (known before any mission runs).
    Meta(&'a Meta),
    /// One mission's record.
    Run {
        /// The mission's position in the benchmark's job order.
        job: usize,
        /// Its record.
        record: RunMetrics,
    },
}

/// The end of a [`stream_bench`]: summaries over the runs that finished.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamedBench {
    /// Missions that ran.
    pub done: usize,
    /// Whether cancellation stopped the benchmark early.
    pub cancelled: bool,
    /// One summary per (scenario, group) over the finished runs.
    pub summaries: Vec<BenchSummary>,
    /// Worker threads the pool ran.
    pub threads: usize,
}

/// [`run_bench_shard`] that hands the meta line and each record to `sink`
/// as soon as it is known (in job order) instead of keeping them, so a
/// benchmark of up to [`MAX_STREAMED_RUNS`] runs starts writing at once and
/// holds only the summaries' metric values (about 140 bytes per successful
/// run). Records and summaries are those [`run_bench_shard`] gives.
///
/// ```
/// use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, PlannerChoice, PreparedScenario, Streamed, stream_bench};
/// let b = PreparedScenario::load("B").unwrap();
/// let planners = vec![BenchPlanner::Registry(PlannerChoice::named("rrt-connect"))];
/// let spec = BenchSpec { scenarios: vec![&b], planners, runs: 3, base_seed: 0 };
/// let mut seen = Vec::new();
/// let end = stream_bench(&spec, None, &BenchOptions::new(1), |line| {
///     seen.push(match line { Streamed::Meta(_) => u64::MAX, Streamed::Run { record, .. } => record.run_index });
///     Ok(())
/// })
/// .unwrap();
/// assert_eq!(seen, [u64::MAX, 0, 1, 2]);
/// assert_eq!((end.done, end.summaries[0].runs), (3, 3));
/// ```
pub fn stream_bench<S>(
    spec: &BenchSpec<'_>,
    shard: Option<Shard>,
    options: &BenchOptions<'_>,
    mut sink: S,
) -> Result<StreamedBench, SimError>
where
    S: FnMut(Streamed<'_>) -> Result<(), SimError>,
{
    check_runs(spec.runs, MAX_STREAMED_RUNS)?;
    let mut names = HashSet::new();
    for scenario in &spec.scenarios {
        let name = &scenario.scenario().name;
        if !names.insert(name) {
            return Err(SimError::DuplicateScenario { name: name.clone() });
        }
    }
    // Typed configurations per (scenario, registry planner), resolved once:
    // a bad override fails before any mission runs.
    let configs = spec
        .scenarios
        .iter()
        .map(|s| spec.planners.iter().map(|p| p.resolve(s)).collect::<Result<Vec<_>, _>>())
        .collect::<Result<Vec<_>, _>>()?;
    let scenario_names: Vec<&str> = spec.scenarios.iter().map(|s| s.scenario().name.as_str()).collect();
    let planner_names: Vec<&str> = spec.planners.iter().map(BenchPlanner::name).collect();
    let indices = match shard {
        Some(shard) => RunIndices::shard(spec.runs, shard.index, shard.count),
        None => RunIndices::all(spec.runs),
    };
    let jobs = JobList::new(&scenario_names, &planner_names, indices, spec.base_seed);
    let pool = JobPool::new(options.threads)?;
    let mut meta = Meta::for_scenarios(spec.scenarios.iter().copied(), spec.base_seed, pool.threads());
    meta.shard = shard.map(|shard| ShardMeta {
        index: shard.index,
        count: shard.count,
        runs: spec.runs,
        planners: spec.planners.iter().map(BenchPlanner::meta).collect(),
    });
    sink(Streamed::Meta(&meta))?;
    let run = |job: &Job| {
        let scenario = spec.scenarios[job.scenario_index];
        let resolved = &configs[job.scenario_index][job.planner_index];
        let built = resolved.build(job.seed)?;
        let mut record = scenario.run_planner(built, &job.planner, job.run_index, job.seed, &mut NoObserver)?.0;
        if let (BenchPlanner::Registry(choice), Resolved::Config(config)) =
            (&spec.planners[job.planner_index], resolved)
            && choice.variant.is_some()
        {
            record.planner = choice.name.clone();
            record.variant = choice.variant.clone();
            record.params = Some(effective_params(config));
        }
        Ok(record)
    };
    let end = pool.stream(&jobs, options, run, |job, record| sink(Streamed::Run { job: job.index, record }))?;
    Ok(StreamedBench { done: end.done, cancelled: end.cancelled, summaries: end.summaries, threads: pool.threads() })
}

/// Every parameter of `config` with its effective value, as JSON (numbers
/// and booleans as such, anything else as text).
fn effective_params(config: &PlannerConfig) -> serde_json::Map<String, serde_json::Value> {
    config
        .describe()
        .into_iter()
        .map(|doc| {
            let value = serde_json::from_str(&doc.value).unwrap_or(serde_json::Value::String(doc.value));
            (doc.name.to_string(), value)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn registry(names: &[&str]) -> Vec<BenchPlanner<'static>> {
        names.iter().map(|n| BenchPlanner::Registry(PlannerChoice::named(*n))).collect()
    }

    #[test]
    fn one_and_two_threads_give_the_same_records() {
        let b = PreparedScenario::load("B").unwrap();
        let spec =
            BenchSpec { scenarios: vec![&b], planners: registry(&["rrt", "rrt-connect"]), runs: 3, base_seed: 4 };
        let one = run_bench(&spec, &BenchOptions::new(1)).unwrap();
        let two = run_bench(&spec, &BenchOptions::new(2)).unwrap();
        let masked = |r: &BenchReport| {
            r.output.runs.iter().map(|m| (m.planner.clone(), m.seed, m.status, m.plans, m.distance)).collect::<Vec<_>>()
        };
        assert_eq!(masked(&one), masked(&two));
        assert_eq!(two.meta.threads, 2);
        assert_eq!(one.output.summaries.len(), 2);
    }

    #[test]
    fn runs_beyond_the_cap_are_refused_before_any_work() {
        let b = PreparedScenario::load("B").unwrap();
        for runs in [0, MAX_RUNS + 1, u64::MAX] {
            let spec = BenchSpec { scenarios: vec![&b], planners: registry(&["rrt"]), runs, base_seed: 0 };
            assert_eq!(
                run_bench(&spec, &BenchOptions::new(1)).unwrap_err(),
                SimError::TooManyRuns { runs, max: MAX_RUNS }
            );
        }
    }

    #[test]
    fn streamed_runs_beyond_their_cap_are_refused_before_the_meta_line() {
        let b = PreparedScenario::load("B").unwrap();
        for runs in [0, MAX_STREAMED_RUNS + 1, u64::MAX] {
            let spec = BenchSpec { scenarios: vec![&b], planners: registry(&["rrt"]), runs, base_seed: 0 };
            let err = stream_bench(&spec, None, &BenchOptions::new(1), |_| panic!("nothing streams")).unwrap_err();
            assert_eq!(err, SimError::TooManyRuns { runs, max: MAX_STREAMED_RUNS });
        }
    }

    #[test]
    fn a_streamed_shard_gives_the_records_and_summaries_of_run_bench_shard() {
        let b = PreparedScenario::load("B").unwrap();
        let spec =
            BenchSpec { scenarios: vec![&b], planners: registry(&["rrt", "rrt-connect"]), runs: 7, base_seed: 9 };
        let shard = Some(Shard::new(1, 3).unwrap());
        let kept = run_bench_shard(&spec, shard, &BenchOptions::new(2)).unwrap();
        let mut lines = Vec::new();
        let end = stream_bench(&spec, shard, &BenchOptions::new(1), |line| {
            lines.push(match line {
                Streamed::Meta(meta) => Line::Meta(meta).to_json(),
                Streamed::Run { record, .. } => Line::Run(&record).to_json(),
            });
            Ok(())
        })
        .unwrap();
        lines.extend(end.summaries.iter().map(|s| Line::Summary(s).to_json()));
        let untimed = |text: &str| {
            let mut value: serde_json::Value = serde_json::from_str(text).unwrap();
            for key in ["threads", "planning_time_s", "map_update_time_s", "wall_time_s"] {
                value.as_object_mut().unwrap().remove(key);
            }
            value
        };
        let expected: Vec<_> = kept.to_jsonl().lines().map(untimed).collect();
        assert_eq!(lines.iter().map(|l| untimed(l)).collect::<Vec<_>>(), expected);
        assert_eq!((end.done, end.cancelled), (kept.output.runs.len(), false));
    }

    #[test]
    fn scenarios_with_the_same_name_are_refused() {
        let b = PreparedScenario::load("B").unwrap();
        let spec = BenchSpec { scenarios: vec![&b, &b], planners: registry(&["rrt"]), runs: 1, base_seed: 0 };
        assert_eq!(
            run_bench(&spec, &BenchOptions::new(1)).unwrap_err(),
            SimError::DuplicateScenario { name: "B".into() }
        );
    }

    #[test]
    fn a_bad_override_fails_before_any_mission() {
        let b = PreparedScenario::load("B").unwrap();
        let mut choice = PlannerChoice::named("rrt");
        choice.params.push(("goal_bias".into(), "7".into()));
        let spec =
            BenchSpec { scenarios: vec![&b], planners: vec![BenchPlanner::Registry(choice)], runs: 1, base_seed: 0 };
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let progress = |_| {
            calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        };
        assert!(matches!(run_bench(&spec, &BenchOptions::new(1).with_progress(&progress)), Err(SimError::Planner(_))));
        assert_eq!(calls.into_inner(), 0);
    }

    #[test]
    fn a_custom_planner_that_cannot_be_built_stops_the_bench() {
        let b = PreparedScenario::load("B").unwrap();
        let build = |_seed: u64| -> Result<Box<dyn Planner>, SimError> { Err(SimError::NoPlanner) };
        let spec = BenchSpec {
            scenarios: vec![&b],
            planners: vec![BenchPlanner::Custom { name: "mine".into(), build: &build }],
            runs: 5,
            base_seed: 0,
        };
        assert_eq!(run_bench(&spec, &BenchOptions::new(2)).unwrap_err(), SimError::NoPlanner);
        assert_eq!(mission_count(&spec), 5);
    }
}
