//! Planner-only comparisons on a fully known map (`indoorsim plan`): runs
//! of every chosen planner on one [`PlanQuery`], each optionally repeated to
//! take the fastest time, their records and per-planner statistics.
//!
//! Run `i` uses the seed [`run_seed`]`(base_seed, i)` for every planner, as a
//! benchmark's runs do. A repeat must reproduce the first call exactly
//! (route, iterations, checks); otherwise the planner is not deterministic
//! and the report fails.

use indoorsim_core::{OccupancyGrid, Point, Real};
use indoorsim_planners::PlannerConfig;
use serde::Serialize;

use crate::benchmark::check_runs;
use crate::error::SimError;
use crate::jsonl::{Line, push_line};
use crate::meta::{MapMeta, Meta};
use crate::query::{PlanOutcome, PlanQuery, QueryError};
use crate::runner::PlannerChoice;
use crate::seed::run_seed;
use crate::summary::MetricStats;

/// What to compare: the map, the query, the planners and how many runs.
#[derive(Debug, Clone)]
pub struct PlanSpec<'a> {
    /// The map file as the user named it (goes into the meta line).
    pub map_file: String,
    /// The loaded map; unknown cells count as blocked.
    pub grid: &'a OccupancyGrid,
    /// Start, cells.
    pub start: Point,
    /// Goal, cells.
    pub goal: Point,
    /// Robot radius, cells.
    pub radius: Real,
    /// The planners, each with its parameter overrides.
    pub planners: Vec<PlannerChoice>,
    /// Runs per planner (run `i` seeded `run_seed(base_seed, i)`), 1 to
    /// [`crate::benchmark::MAX_RUNS`].
    pub runs: u64,
    /// Base seed.
    pub base_seed: u64,
    /// Calls per run; the fastest one's time is kept (at least 1).
    pub repeats: u64,
}

/// One planning query's record: which run, then its outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanRecord {
    /// Run number, 0-based.
    pub run_index: u64,
    /// The run's seed.
    pub seed: u64,
    /// Planner name.
    pub planner: String,
    /// What the call produced.
    #[serde(flatten)]
    pub outcome: PlanOutcome,
}

/// Statistics of one planner's runs: success rate over all of them, the
/// rest over the solved ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanSummary {
    /// Planner name.
    pub planner: String,
    /// Runs of this planner.
    pub runs: u64,
    /// Solved runs ÷ runs.
    pub success_rate: Real,
    /// Route length, cells.
    pub length: Option<MetricStats>,
    /// Planning time, seconds (the fastest repeat of each run).
    pub time_s: Option<MetricStats>,
    /// Samples drawn.
    pub iterations: Option<MetricStats>,
    /// Tree vertices at the end.
    pub tree_size: Option<MetricStats>,
    /// Collision checker calls.
    pub checks: Option<MetricStats>,
}

/// Everything `plan` prints: the meta line, the records planner-major, then
/// one summary per planner.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanReport {
    /// The opening line.
    pub meta: Meta,
    /// Records, planner by planner, runs in order.
    pub records: Vec<PlanRecord>,
    /// One per planner, in the order of the spec.
    pub summaries: Vec<PlanSummary>,
}

impl PlanReport {
    /// The report as JSON Lines: meta, records, summaries.
    pub fn to_jsonl(&self) -> String {
        let mut out = String::new();
        push_line(&mut out, Line::Meta(&self.meta));
        for record in &self.records {
            push_line(&mut out, Line::Plan(record));
        }
        for summary in &self.summaries {
            push_line(&mut out, Line::PlanSummary(summary));
        }
        out
    }
}

/// Runs the comparison of `spec`. Every planner is built (and its overrides
/// checked) and the query validated before any planning.
///
/// ```
/// use indoorsim_core::{OccupancyGrid, Point};
/// use indoorsim_sim::{PlanSpec, PlannerChoice, plan_report};
/// let grid = OccupancyGrid::from_ascii("..........\n..........\n..........").unwrap();
/// let spec = PlanSpec {
///     map_file: "inline".into(),
///     grid: &grid,
///     start: Point::new(0.5, 0.5),
///     goal: Point::new(9.5, 2.5),
///     radius: 0.0,
///     planners: vec![PlannerChoice::named("rrt")],
///     runs: 3,
///     base_seed: 0,
///     repeats: 1,
/// };
/// let report = plan_report(&spec).unwrap();
/// assert_eq!(report.records.len(), 3);
/// assert_eq!(report.summaries[0].success_rate, 1.0);
/// ```
pub fn plan_report(spec: &PlanSpec<'_>) -> Result<PlanReport, QueryError> {
    check_runs(spec.runs, crate::benchmark::MAX_RUNS)?;
    if spec.repeats > MAX_REPEATS {
        return Err(SimError::TooManyRepeats { repeats: spec.repeats, max: MAX_REPEATS }.into());
    }
    let configs = spec.planners.iter().map(PlannerChoice::config).collect::<Result<Vec<_>, _>>()?;
    let query = PlanQuery::new(spec.grid, spec.start, spec.goal, spec.radius)?;
    let repeats = spec.repeats.max(1);
    let mut records = Vec::new();
    let mut summaries = Vec::new();
    for config in &configs {
        let first = records.len();
        for run_index in 0..spec.runs {
            let seed = run_seed(spec.base_seed, run_index);
            let outcome = fastest_repeat(&query, config, seed, repeats)?;
            records.push(PlanRecord { run_index, seed, planner: config.name().to_string(), outcome });
        }
        summaries.push(summarize_plans(config.name(), spec.runs, &records[first..]));
    }
    let map = MapMeta::of(spec.map_file.clone(), spec.grid);
    let meta = Meta::for_query(map, spec.start, spec.goal, spec.radius, spec.base_seed, repeats);
    Ok(PlanReport { meta, records, summaries })
}

/// The most times one planning query may be repeated (`plan --repeats`):
/// the fastest of a few repeats filters preemption; thousands add nothing.
pub const MAX_REPEATS: u64 = 1000;

/// Plans `repeats` times with a fresh planner of `config` and `seed`; keeps
/// the first outcome with the fastest time, after checking every repeat
/// planned the same.
fn fastest_repeat(query: &PlanQuery, config: &PlannerConfig, seed: u64, repeats: u64) -> Result<PlanOutcome, SimError> {
    let mut outcome = query.run(config.build().as_mut(), seed);
    for _ in 1..repeats {
        let again = query.run(config.build().as_mut(), seed);
        if (&again.route, again.iterations, again.checks) != (&outcome.route, outcome.iterations, outcome.checks) {
            return Err(SimError::NonDeterministic { planner: config.name().to_string(), seed });
        }
        outcome.time_s = outcome.time_s.min(again.time_s);
    }
    Ok(outcome)
}

/// The summary of one planner's `records` out of `runs`.
fn summarize_plans(planner: &str, runs: u64, records: &[PlanRecord]) -> PlanSummary {
    let solved: Vec<&PlanOutcome> = records.iter().map(|r| &r.outcome).filter(|o| o.status == "solved").collect();
    let stats = |f: &dyn Fn(&PlanOutcome) -> Option<f64>| {
        MetricStats::from_samples(&solved.iter().filter_map(|o| f(o)).collect::<Vec<_>>())
    };
    PlanSummary {
        planner: planner.to_string(),
        runs,
        success_rate: solved.len() as f64 / records.len().max(1) as f64,
        length: stats(&|o| o.length),
        time_s: stats(&|o| Some(o.time_s)),
        iterations: stats(&|o| Some(o.iterations as f64)),
        tree_size: stats(&|o| o.tree_size.map(|n| n as f64)),
        checks: stats(&|o| o.checks.map(|n| n as f64)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corridor() -> OccupancyGrid {
        OccupancyGrid::from_ascii(
            "....................
             ........#...........
             ....................",
        )
        .unwrap()
    }

    fn spec<'g>(grid: &'g OccupancyGrid, planners: &[&str]) -> PlanSpec<'g> {
        PlanSpec {
            map_file: "corridor".into(),
            grid,
            start: Point::new(0.5, 0.5),
            goal: Point::new(19.5, 2.5),
            radius: 0.0,
            planners: planners.iter().map(|p| PlannerChoice::named(*p)).collect(),
            runs: 4,
            base_seed: 5,
            repeats: 2,
        }
    }

    #[test]
    fn records_are_planner_major_with_shared_seeds() {
        let grid = corridor();
        let report = plan_report(&spec(&grid, &["rrt", "rrt-connect"])).unwrap();
        assert_eq!(report.records.len(), 8);
        assert_eq!(report.records[4].planner, "rrt-connect");
        assert_eq!(report.records[1].seed, report.records[5].seed);
        assert_eq!(report.records[1].seed, run_seed(5, 1));
        assert_eq!(report.summaries.len(), 2);
        assert_eq!(report.meta.repeats, Some(2));
        let jsonl = report.to_jsonl();
        let types: Vec<&str> =
            jsonl.lines().map(|l| if l.contains(r#""type":"plan""#) { "plan" } else { &l[9..13] }).collect();
        assert_eq!(types.len(), 1 + 8 + 2);
        assert!(jsonl.starts_with(r#"{"type":"meta","version":"#));
        assert!(jsonl.lines().nth(1).unwrap().starts_with(r#"{"type":"plan","run_index":0,"seed":"#));
        assert!(jsonl.lines().last().unwrap().starts_with(r#"{"type":"summary","planner":"rrt-connect","runs":4,"#));
    }

    #[test]
    fn repeats_beyond_the_cap_are_refused_before_planning() {
        let grid = corridor();
        let spec = PlanSpec { repeats: u64::MAX, ..spec(&grid, &["rrt"]) };
        let err = plan_report(&spec).unwrap_err();
        assert_eq!(err.to_string(), format!("repeats {}: must be between 1 and {MAX_REPEATS}", u64::MAX));
        assert!(plan_report(&PlanSpec { repeats: MAX_REPEATS, runs: 1, ..spec }).is_ok());
    }

    #[test]
    fn a_bad_override_fails_before_planning() {
        let grid = corridor();
        let mut spec = spec(&grid, &["rrt"]);
        spec.planners[0].params.push(("no_such_key".into(), "1".into()));
        assert!(matches!(plan_report(&spec), Err(QueryError::Sim(SimError::Planner(_)))));
    }

    #[test]
    fn a_blocked_goal_is_bad_input() {
        let grid = corridor();
        let mut spec = spec(&grid, &["rrt"]);
        spec.goal = Point::new(8.5, 1.5);
        assert!(matches!(plan_report(&spec), Err(QueryError::Blocked { field: "goal", .. })));
    }
}
