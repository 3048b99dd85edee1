//! Why a comparison cannot be made: [`CompareError`].

use crate::plot::PlotError;

/// Why a comparison cannot be made. Every variant is bad input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CompareError {
    /// A results file cannot be read, has a bad line or no run record.
    #[error(transparent)]
    Load(#[from] PlotError),
    /// No run record at all.
    #[error("no run records to compare")]
    NoRuns,
    /// The records hold a single planner.
    #[error("only one planner in the records ({group}): nothing to compare")]
    OnlyOneGroup {
        /// That planner.
        group: String,
    },
    /// The chosen baseline is not among the records' planners.
    #[error("baseline {baseline:?} is not a planner of the records ({groups})")]
    UnknownBaseline {
        /// The name asked for.
        baseline: String,
        /// The planners present, comma-separated.
        groups: String,
    },
    /// A metric name that is neither `success` nor a numeric record key.
    #[error("unknown metric {metric:?} (choices: {choices})")]
    UnknownMetric {
        /// The name asked for.
        metric: String,
        /// Every valid name, comma-separated.
        choices: String,
    },
    /// An empty metric list.
    #[error("no metric to compare")]
    NoMetrics,
    /// Two runs of one planner with the same scenario and `run_index`.
    #[error(
        "scenario {scenario}, planner {group}: run_index {run_index} appears twice (the same results given twice?)"
    )]
    DuplicateRun {
        /// Scenario name.
        scenario: String,
        /// Planner.
        group: String,
        /// The repeated index.
        run_index: u64,
    },
    /// Two runs to pair whose seeds differ: not the same mission.
    #[error(
        "scenario {scenario}, run_index {run_index}: {baseline} has seed {baseline_seed} but {group} has seed {seed} \
         (benchmarks with different base seeds do not pair)"
    )]
    SeedMismatch {
        /// Scenario name.
        scenario: String,
        /// The run index.
        run_index: u64,
        /// The baseline planner.
        baseline: String,
        /// Its run's seed.
        baseline_seed: u64,
        /// The other planner.
        group: String,
        /// Its run's seed.
        seed: u64,
    },
    /// A planner none of whose runs has a baseline run to pair with.
    #[error("planner {group} has no run paired with baseline {baseline} (same scenario and run_index)")]
    NoPairs {
        /// The planner without pairs.
        group: String,
        /// The baseline.
        baseline: String,
    },
}
