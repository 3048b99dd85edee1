//! Benchmark statistics: [`BenchSummary`] per (scenario, planner)
//! (SPEC §7, §12 "Metrics").
//!
//! * `success_rate` is over **all** runs of the group.
//! * Every numeric metric is summarised over the **successful** runs only
//!   (status `reached`) as [`MetricStats`]: mean, median, sample standard
//!   deviation (n − 1), p90 by linear interpolation (numpy's default
//!   `method="linear"`), and the half-width of the 95 % confidence interval
//!   of the mean, `ci95 = t(0.975, n − 1) · s / √n` (Student's t quantile
//!   from `statrs`).
//! * Small samples: with **n = 0** (no successful run has the metric) the
//!   metric is `null`; with **n = 1** `mean`, `median` and `p90` are the value
//!   and `std` and `ci95` are `null` — undefined, not zero, because a
//!   zero-width interval would claim a certainty one run cannot give.
//! * Optional metrics (`optimality_ratio`, `distance_m`) are summarised over
//!   the successful runs that carry a value. `distance_m` is left out of the
//!   summary altogether when no run of the group has it (non-metric maps),
//!   mirroring the records; so are the path metrics (`clearance_min`,
//!   `clearance_mean`, `path_irregularity`) when no run measured them, and
//!   `stops` when no run sensed while moving.
//! * `spl` (success weighted by path length, Anderson et al. 2018) is the
//!   mean over **all** runs of `S · ℓ* / max(ℓ, ℓ*)`, with `S` 1 for a run
//!   that reached the goal and 0 otherwise, `ℓ` the distance travelled and
//!   `ℓ*` the exact optimum — for a successful run `1 / max(optimality_ratio,
//!   1)`. It appears with the path metrics, and is left out when a
//!   successful run does not know its optimum.

use serde::{Deserialize, Deserializer, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};

use crate::metrics::RunMetrics;

/// Descriptive statistics of one metric over the successful runs of a group.
///
/// ```
/// use indoorsim_sim::MetricStats;
/// let s = MetricStats::from_samples(&[1.0, 2.0, 3.0, 4.0]).unwrap();
/// assert_eq!((s.mean, s.median), (2.5, 2.5));
/// assert!((s.p90 - 3.7).abs() < 1e-12);
/// assert!(MetricStats::from_samples(&[]).is_none());
/// let one = MetricStats::from_samples(&[5.0]).unwrap();
/// assert_eq!((one.mean, one.std, one.ci95), (5.0, None, None));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MetricStats {
    /// Arithmetic mean.
    pub mean: f64,
    /// Median (mean of the two middle values for even n).
    pub median: f64,
    /// Sample standard deviation (divisor n − 1); `None` for n = 1.
    pub std: Option<f64>,
    /// 90th percentile, linear interpolation between closest ranks
    /// (numpy's default).
    pub p90: f64,
    /// Half-width of the 95 % confidence interval of the mean,
    /// `t(0.975, n − 1) · std / √n`; `None` for n = 1.
    pub ci95: Option<f64>,
}

/// The `q`-quantile (`0 ≤ q ≤ 1`) of ascending-sorted, non-empty `sorted`,
/// linearly interpolated at rank `(n − 1) q` (numpy `method="linear"`).
pub(crate) fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let rank = (sorted.len() - 1) as f64 * q;
    let lo = rank.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    let frac = rank - lo as f64;
    sorted[lo] + frac * (sorted[hi] - sorted[lo])
}

/// The 0.975 quantile of Student's t with `df` degrees of freedom (`df ≥ 1`).
fn t_975(df: usize) -> Option<f64> {
    StudentsT::new(0.0, 1.0, df as f64).ok().map(|t| t.inverse_cdf(0.975))
}

impl MetricStats {
    /// Statistics of `values` (any order); `None` when `values` is empty.
    /// Non-finite values are not expected (records hold finite numbers);
    /// they sort by `f64::total_cmp` and propagate into the results.
    pub fn from_samples(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let n = values.len();
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let mean = sorted.iter().sum::<f64>() / n as f64;
        let (std, ci95) = if n >= 2 {
            let var = sorted.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1) as f64;
            let std = var.sqrt();
            (Some(std), t_975(n - 1).map(|t| t * std / (n as f64).sqrt()))
        } else {
            (None, None)
        };
        Some(Self { mean, median: quantile_sorted(&sorted, 0.5), std, p90: quantile_sorted(&sorted, 0.9), ci95 })
    }
}

/// Deserialises a present key (even `null`) as `Some(..)`, so a missing key
/// and `null` stay distinct.
fn present<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Option<MetricStats>>, D::Error> {
    Option::<MetricStats>::deserialize(d).map(Some)
}

/// The statistics of one (scenario, planner) group of runs.
///
/// Serialised flat, with one nested object per metric in the order of the
/// run record: `{"scenario": …, "planner": …, "runs": …, "success_rate": …,
/// "plans": {"mean": …, "median": …, "std": …, "p90": …, "ci95": …}, …}`.
/// A metric is `null` when no successful run has it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchSummary {
    /// Scenario name.
    pub scenario: String,
    /// Planner name.
    pub planner: String,
    /// The sweep variant's label, when the runs are one (as in the records).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    /// Number of runs in the group.
    pub runs: u64,
    /// Fraction of the runs that reached the goal, in `[0, 1]` (0 for no runs).
    pub success_rate: f64,
    /// Planner calls.
    pub plans: Option<MetricStats>,
    /// Control points reached.
    pub control_points: Option<MetricStats>,
    /// Distance ratio.
    pub distance_ratio: Option<MetricStats>,
    /// Planning wall time, seconds.
    pub planning_time_s: Option<MetricStats>,
    /// Collisions (0 over successful runs, kept for completeness).
    pub collisions: Option<MetricStats>,
    /// Distance travelled, cells.
    pub distance: Option<MetricStats>,
    /// Optimality ratio (over successful runs that know it).
    pub optimality_ratio: Option<MetricStats>,
    /// Simulated mission time, seconds.
    pub mission_time_s: Option<MetricStats>,
    /// Total rotation, radians.
    pub rotation_rad: Option<MetricStats>,
    /// Tree vertices over all plans.
    pub tree_size: Option<MetricStats>,
    /// Sensor sweeps.
    pub sensor_updates: Option<MetricStats>,
    /// Map update wall time, seconds.
    pub map_update_time_s: Option<MetricStats>,
    /// Whole-mission wall time, seconds.
    pub wall_time_s: Option<MetricStats>,
    /// Distance travelled, metres: outer `None` (key skipped) when no run of
    /// the group has a metric map, inner `None` (`null`) when no successful
    /// run has it.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub distance_m: Option<Option<MetricStats>>,
    /// Smallest clearance over the path, cells: outer `None` (key skipped)
    /// when no run measured path metrics, like `distance_m`.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub clearance_min: Option<Option<MetricStats>>,
    /// Mean clearance, cells (as `clearance_min`).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub clearance_mean: Option<Option<MetricStats>>,
    /// Rotation per cell, radians per cell (as `clearance_min`).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub path_irregularity: Option<Option<MetricStats>>,
    /// Mid-segment stops: outer `None` (key skipped) when no run sensed
    /// while moving, like `distance_m`.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub stops: Option<Option<MetricStats>>,
    /// Success weighted by path length over all runs, in `[0, 1]` (module
    /// docs); skipped without path metrics or when a successful run does not
    /// know the optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spl: Option<f64>,
    /// Smallest robot–person distance, cells: outer `None` (key skipped)
    /// when no run had people, like `distance_m`.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub min_person_distance: Option<Option<MetricStats>>,
    /// Time in personal space, s (as `min_person_distance`).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub personal_space_time_s: Option<Option<MetricStats>>,
    /// Time in intimate space, s (as `min_person_distance`).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub intimate_space_time_s: Option<Option<MetricStats>>,
    /// Smallest time to collision with a person, s (as `min_person_distance`).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub min_time_to_collision_s: Option<Option<MetricStats>>,
    /// Turning per cell driven (turn-while-travel): outer `None` (key
    /// skipped) when no run drove by pure pursuit.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
    pub curvature_mean: Option<Option<MetricStats>>,
}

impl BenchSummary {
    /// Summarises `runs`, all of which belong to `scenario` × `planner`
    /// (the names are taken as given, not checked against the records).
    ///
    /// ```
    /// use indoorsim_sim::{BenchSummary, RunMetrics, RunStatus};
    /// let mut ok = RunMetrics::new("B", "rrt", 0, 1);
    /// ok.status = RunStatus::Reached;
    /// ok.plans = 2;
    /// let failed = RunMetrics::new("B", "rrt", 1, 2);
    /// let s = BenchSummary::from_runs("B", "rrt", &[ok, failed]);
    /// assert_eq!((s.runs, s.success_rate), (2, 0.5));
    /// assert_eq!(s.plans.unwrap().mean, 2.0); // successful runs only
    /// ```
    pub fn from_runs<'a>(
        scenario: impl Into<String>,
        planner: impl Into<String>,
        runs: impl IntoIterator<Item = &'a RunMetrics>,
    ) -> Self {
        let mut tally = GroupTally::new(scenario.into(), planner.into());
        for run in runs {
            tally.push(run);
        }
        tally.finish()
    }

    /// What the group is shown as: the sweep variant's label, else the
    /// planner name ([`RunMetrics::group`]).
    pub fn label(&self) -> &str {
        self.variant.as_deref().unwrap_or(&self.planner)
    }

    /// The statistics of the metric named `key` (a [`RunMetrics`] key such
    /// as `"plans"` or `"distance_ratio"`); `None` if the key is not a
    /// numeric metric or has no statistics in this summary.
    ///
    /// ```
    /// use indoorsim_sim::{BenchSummary, RunMetrics, RunStatus};
    /// let mut ok = RunMetrics::new("B", "rrt", 0, 1);
    /// ok.status = RunStatus::Reached;
    /// ok.distance_ratio = 1.25;
    /// let s = BenchSummary::from_runs("B", "rrt", &[ok]);
    /// assert_eq!(s.metric("distance_ratio").unwrap().median, 1.25);
    /// assert!(s.metric("seed").is_none());
    /// ```
    pub fn metric(&self, key: &str) -> Option<&MetricStats> {
        self.metrics().into_iter().find(|(k, _)| *k == key).and_then(|(_, s)| s)
    }

    /// Every numeric metric with its statistics, in record key order.
    pub fn metrics(&self) -> [(&'static str, Option<&MetricStats>); 23] {
        [
            ("plans", self.plans.as_ref()),
            ("control_points", self.control_points.as_ref()),
            ("distance_ratio", self.distance_ratio.as_ref()),
            ("planning_time_s", self.planning_time_s.as_ref()),
            ("collisions", self.collisions.as_ref()),
            ("distance", self.distance.as_ref()),
            ("optimality_ratio", self.optimality_ratio.as_ref()),
            ("mission_time_s", self.mission_time_s.as_ref()),
            ("rotation_rad", self.rotation_rad.as_ref()),
            ("tree_size", self.tree_size.as_ref()),
            ("sensor_updates", self.sensor_updates.as_ref()),
            ("map_update_time_s", self.map_update_time_s.as_ref()),
            ("wall_time_s", self.wall_time_s.as_ref()),
            ("distance_m", self.distance_m.as_ref().and_then(Option::as_ref)),
            ("clearance_min", self.clearance_min.as_ref().and_then(Option::as_ref)),
            ("clearance_mean", self.clearance_mean.as_ref().and_then(Option::as_ref)),
            ("path_irregularity", self.path_irregularity.as_ref().and_then(Option::as_ref)),
            ("stops", self.stops.as_ref().and_then(Option::as_ref)),
            ("min_person_distance", self.min_person_distance.as_ref().and_then(Option::as_ref)),
            ("personal_space_time_s", self.personal_space_time_s.as_ref().and_then(Option::as_ref)),
            ("intimate_space_time_s", self.intimate_space_time_s.as_ref().and_then(Option::as_ref)),
            ("min_time_to_collision_s", self.min_time_to_collision_s.as_ref().and_then(Option::as_ref)),
            ("curvature_mean", self.curvature_mean.as_ref().and_then(Option::as_ref)),
        ]
    }
}

/// What one (scenario, group) summary needs, gathered run by run: counts,
/// flags and the metric values of the successful runs (about 17 numbers a
/// run; the records themselves are not kept, so a streamed benchmark holds
/// only these).
#[derive(Debug, Clone)]
struct GroupTally {
    scenario: String,
    planner: String,
    variant: Option<String>,
    runs: u64,
    successes: u64,
    any_metric_map: bool,
    any_path_metrics: bool,
    any_stops: bool,
    any_curvature: bool,
    any_people: bool,
    /// One column per [`RunMetrics::numeric_metrics`] entry, successful runs only.
    columns: Vec<Vec<f64>>,
    /// Σ 1 / max(optimality, 1) over the successful runs so far; `None` once
    /// one of them did not know its optimum.
    spl_sum: Option<f64>,
}

/// The next statistics, kept (`Some`) when the group has the metric's key
/// at all, else left out (`None`): `next` is called either way, so the
/// columns stay in step.
fn gated(next: &mut impl FnMut() -> Option<MetricStats>, present: bool) -> Option<Option<MetricStats>> {
    let stats = next();
    present.then_some(stats)
}

impl GroupTally {
    fn new(scenario: String, planner: String) -> Self {
        Self {
            scenario,
            planner,
            variant: None,
            runs: 0,
            successes: 0,
            any_metric_map: false,
            any_path_metrics: false,
            any_stops: false,
            any_curvature: false,
            any_people: false,
            columns: Vec::new(),
            spl_sum: Some(0.0),
        }
    }

    fn push(&mut self, run: &RunMetrics) {
        if self.runs == 0 {
            self.variant = run.variant.clone();
        }
        self.runs += 1;
        self.any_metric_map |= run.distance_m.is_some();
        self.any_path_metrics |= run.clearance_min.is_some();
        self.any_stops |= run.stops.is_some();
        self.any_curvature |= run.curvature_mean.is_some();
        self.any_people |= run.personal_space_time_s.is_some();
        if !run.status.is_success() {
            return;
        }
        self.successes += 1;
        let metrics = run.numeric_metrics();
        self.columns.resize(metrics.len(), Vec::new());
        for (column, (_, value)) in self.columns.iter_mut().zip(metrics) {
            if let Some(v) = value {
                column.push(v);
            }
        }
        self.spl_sum = match (self.spl_sum, run.optimality_ratio) {
            (Some(sum), Some(ratio)) => Some(sum + 1.0 / ratio.max(1.0)),
            _ => None,
        };
    }

    fn finish(self) -> BenchSummary {
        let success_rate = if self.runs == 0 { 0.0 } else { self.successes as f64 / self.runs as f64 };
        let mut stats = self.columns.iter().map(|c| MetricStats::from_samples(c));
        let mut next = || stats.next().flatten();
        let (metric_map, path_metrics, stops, people) =
            (self.any_metric_map, self.any_path_metrics, self.any_stops, self.any_people);
        BenchSummary {
            scenario: self.scenario,
            planner: self.planner,
            variant: self.variant,
            runs: self.runs,
            success_rate,
            plans: next(),
            control_points: next(),
            distance_ratio: next(),
            planning_time_s: next(),
            collisions: next(),
            distance: next(),
            optimality_ratio: next(),
            mission_time_s: next(),
            rotation_rad: next(),
            tree_size: next(),
            sensor_updates: next(),
            map_update_time_s: next(),
            wall_time_s: next(),
            distance_m: gated(&mut next, metric_map),
            clearance_min: gated(&mut next, path_metrics),
            clearance_mean: gated(&mut next, path_metrics),
            path_irregularity: gated(&mut next, path_metrics),
            stops: gated(&mut next, stops),
            min_person_distance: gated(&mut next, people),
            personal_space_time_s: gated(&mut next, people),
            intimate_space_time_s: gated(&mut next, people),
            min_time_to_collision_s: gated(&mut next, people),
            curvature_mean: gated(&mut next, self.any_curvature),
            spl: if path_metrics && self.runs > 0 { self.spl_sum.map(|sum| sum / self.runs as f64) } else { None },
        }
    }
}

/// Summaries built one record at a time, for benchmarks whose records are
/// streamed out rather than kept: groups by (scenario,
/// [`RunMetrics::group`]) in order of first appearance, like [`summarize`]
/// (which is this over a slice), with the same bits.
///
/// ```
/// use indoorsim_sim::{RunMetrics, SummaryBuilder, summarize};
/// let runs = vec![RunMetrics::new("A", "rrt", 0, 1), RunMetrics::new("A", "rrt-star", 0, 1)];
/// let mut builder = SummaryBuilder::default();
/// runs.iter().for_each(|r| builder.push(r));
/// assert_eq!(builder.finish(), summarize(&runs));
/// ```
#[derive(Debug, Clone, Default)]
pub struct SummaryBuilder {
    groups: Vec<((String, String), GroupTally)>,
}

impl SummaryBuilder {
    /// Adds one run record to its group.
    pub fn push(&mut self, run: &RunMetrics) {
        let key = (run.scenario.as_str(), run.group());
        let tally = match self.groups.iter().position(|((s, g), _)| (s.as_str(), g.as_str()) == key) {
            Some(i) => &mut self.groups[i].1,
            None => {
                let tally = GroupTally::new(run.scenario.clone(), run.planner.clone());
                self.groups.push(((run.scenario.clone(), run.group().to_string()), tally));
                &mut self.groups.last_mut().expect("just pushed").1
            }
        };
        tally.push(run);
    }

    /// One summary per group, in order of first appearance.
    pub fn finish(self) -> Vec<BenchSummary> {
        self.groups.into_iter().map(|(_, tally)| tally.finish()).collect()
    }
}

/// Groups `runs` by (scenario, [`RunMetrics::group`]: the sweep variant or
/// else the planner), in order of first appearance, and summarises each
/// group.
///
/// ```
/// use indoorsim_sim::{RunMetrics, summarize};
/// let runs = vec![
///     RunMetrics::new("A", "rrt", 0, 1),
///     RunMetrics::new("A", "rrt-star", 0, 1),
///     RunMetrics::new("A", "rrt", 1, 2),
/// ];
/// let s = summarize(&runs);
/// assert_eq!(s.len(), 2);
/// assert_eq!((s[0].planner.as_str(), s[0].runs), ("rrt", 2));
/// ```
pub fn summarize(runs: &[RunMetrics]) -> Vec<BenchSummary> {
    let mut builder = SummaryBuilder::default();
    for run in runs {
        builder.push(run);
    }
    builder.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::RunStatus;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn from_samples_hand_computed_small_sample() {
        // x = 2, 4, 4, 4, 5, 5, 7, 9: mean 5, squared deviations sum 32,
        // sample var 32/7, median (4+5)/2, p90 rank 6.3 → 7 + 0.3·2 = 7.6.
        let s = MetricStats::from_samples(&[9.0, 2.0, 4.0, 5.0, 4.0, 7.0, 4.0, 5.0]).unwrap();
        assert_eq!(s.mean, 5.0);
        assert_eq!(s.median, 4.5);
        assert!(close(s.p90, 7.6, 1e-12));
        assert!(close(s.std.unwrap(), (32.0f64 / 7.0).sqrt(), 1e-12));
        // t(0.975, 7) = 2.364624251592785 (tables).
        assert!(close(s.ci95.unwrap(), 2.364624251592785 * (32.0f64 / 7.0).sqrt() / 8f64.sqrt(), 1e-9));
    }

    #[test]
    fn from_samples_matches_independent_python_statistics() {
        // Expected values computed with Python's `statistics` module
        // (quantiles(method="inclusive") is numpy's linear method, stdev is
        // the n − 1 estimator) and t quantiles from published tables.
        let x = [0.1631, 2.6609, 1.5089, 0.2539, 0.0626, 1.4156, 0.071, 0.0099, 3.5];
        let s = MetricStats::from_samples(&x).unwrap();
        assert!(close(s.mean, 1.0717666666666665, 1e-12));
        assert!(close(s.median, 0.2539, 1e-12));
        assert!(close(s.std.unwrap(), 1.2929163681383262, 1e-12));
        assert!(close(s.p90, 2.8287199999999997, 1e-12));
        // t(0.975, 8) = 2.306004135204166
        assert!(close(s.ci95.unwrap(), 2.306004135204166 * 1.2929163681383262 / 3.0, 1e-9));

        let y = [1.0, 10.0];
        let s = MetricStats::from_samples(&y).unwrap();
        assert_eq!((s.mean, s.median), (5.5, 5.5));
        assert!(close(s.p90, 9.1, 1e-12));
        assert!(close(s.std.unwrap(), 6.363961030678928, 1e-12));
        // t(0.975, 1) = 12.706204736174707
        assert!(close(s.ci95.unwrap(), 12.706204736174707 * 6.363961030678928 / 2f64.sqrt(), 1e-9));
    }

    #[test]
    fn t_quantile_matches_tables() {
        for (df, t) in [
            (1, 12.706204736174707),
            (2, 4.302652729749464),
            (4, 2.7764451051977934),
            (9, 2.2621571628540993),
            (29, 2.045229642132703),
            (99, 1.9842169515086827),
        ] {
            assert!(close(t_975(df).unwrap(), t, 1e-9), "df {df}: {} vs {t}", t_975(df).unwrap());
        }
    }

    #[test]
    fn from_samples_constant_sample_has_zero_spread() {
        let s = MetricStats::from_samples(&[3.0; 5]).unwrap();
        assert_eq!((s.mean, s.median, s.p90, s.std, s.ci95), (3.0, 3.0, 3.0, Some(0.0), Some(0.0)));
    }

    fn run(planner: &str, i: u64, status: RunStatus, plans: u64, distance_m: Option<f64>) -> RunMetrics {
        let mut m = RunMetrics::new("S", planner, i, i);
        m.status = status;
        m.plans = plans;
        m.distance_ratio = plans as f64 * 0.5;
        m.distance_m = distance_m;
        m
    }

    #[test]
    fn from_runs_statistics_use_successful_runs_only() {
        let runs = [
            run("rrt", 0, RunStatus::Reached, 1, None),
            run("rrt", 1, RunStatus::Collision, 100, None),
            run("rrt", 2, RunStatus::Reached, 3, None),
            run("rrt", 3, RunStatus::StepLimit, 100, None),
        ];
        let s = BenchSummary::from_runs("S", "rrt", &runs);
        assert_eq!((s.runs, s.success_rate), (4, 0.5));
        let plans = s.plans.unwrap();
        assert_eq!((plans.mean, plans.median), (2.0, 2.0));
        assert!(close(plans.std.unwrap(), 2f64.sqrt(), 1e-12));
        assert_eq!(s.distance_ratio.unwrap().mean, 1.0);
        assert!(s.optimality_ratio.is_none());
        assert!(s.distance_m.is_none());
    }

    #[test]
    fn from_runs_no_success_gives_null_metrics() {
        let runs = [run("rrt", 0, RunStatus::PlannerFailed, 1, Some(2.0))];
        let s = BenchSummary::from_runs("S", "rrt", &runs);
        assert_eq!(s.success_rate, 0.0);
        assert!(s.metrics().iter().all(|(_, m)| m.is_none()));
        assert_eq!(s.distance_m, Some(None));
        let json = serde_json::to_string(&s).unwrap();
        assert!(json.contains(r#""plans":null"#));
        assert!(json.contains(r#""distance_m":null"#));
    }

    #[test]
    fn from_runs_empty_has_zero_success_rate() {
        let s = BenchSummary::from_runs("S", "rrt", &[]);
        assert_eq!((s.runs, s.success_rate), (0, 0.0));
    }

    #[test]
    fn summary_json_nests_metrics_and_round_trips() {
        let runs = [run("rrt", 0, RunStatus::Reached, 2, Some(1.5)), run("rrt", 1, RunStatus::Reached, 4, Some(2.5))];
        let s = BenchSummary::from_runs("S", "rrt", &runs);
        let json = serde_json::to_string(&s).unwrap();
        assert!(json.starts_with(
            r#"{"scenario":"S","planner":"rrt","runs":2,"success_rate":1.0,"plans":{"mean":3.0,"median":3.0,"std":"#
        ));
        assert!(json.contains(r#""distance_m":{"mean":2.0"#));
        assert_eq!(serde_json::from_str::<BenchSummary>(&json).unwrap(), s);

        let no_metric = BenchSummary::from_runs("S", "rrt", &[run("rrt", 0, RunStatus::Reached, 2, None)]);
        let json = serde_json::to_string(&no_metric).unwrap();
        assert!(!json.contains("distance_m"));
        let one = no_metric.plans.unwrap();
        assert_eq!((one.std, one.ci95), (None, None));
        assert!(json.contains(r#""plans":{"mean":2.0,"median":2.0,"std":null,"p90":2.0,"ci95":null}"#));
        assert_eq!(serde_json::from_str::<BenchSummary>(&json).unwrap(), no_metric);
    }

    #[test]
    fn summarize_groups_in_first_appearance_order() {
        let runs = [
            run("b", 0, RunStatus::Reached, 1, None),
            run("a", 0, RunStatus::Reached, 1, None),
            run("b", 1, RunStatus::Reached, 5, None),
        ];
        let s = summarize(&runs);
        assert_eq!(s.iter().map(|s| (s.planner.as_str(), s.runs)).collect::<Vec<_>>(), vec![("b", 2), ("a", 1)]);
        assert_eq!(s[0].plans.unwrap().mean, 3.0);
    }

    #[test]
    fn metric_lookup_covers_every_numeric_key() {
        let runs = [run("rrt", 0, RunStatus::Reached, 2, Some(1.0))];
        let s = BenchSummary::from_runs("S", "rrt", &runs);
        for (key, value) in runs[0].numeric_metrics() {
            assert_eq!(s.metric(key).map(|m| m.mean), value, "{key}");
        }
    }

    mod props {
        use super::super::*;
        use proptest::prelude::*;

        proptest! {
            #[test]
            fn quantiles_lie_within_the_sample(values in proptest::collection::vec(-1e6f64..1e6, 1..40)) {
                let s = MetricStats::from_samples(&values).unwrap();
                let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                prop_assert!(lo <= s.median && s.median <= s.p90 && s.p90 <= hi);
                prop_assert!(lo - 1e-6 <= s.mean && s.mean <= hi + 1e-6);
                // Brute-force reference for the linear p90: the value v at
                // which the interpolated empirical CDF reaches 0.9.
                let mut sorted = values.clone();
                sorted.sort_by(f64::total_cmp);
                let n = sorted.len();
                let below = sorted.iter().filter(|&&v| v < s.p90).count();
                let at_or_below = sorted.iter().filter(|&&v| v <= s.p90).count();
                let rank = (n - 1) as f64 * 0.9;
                prop_assert!(below as f64 <= rank.ceil() && rank.floor() < at_or_below as f64);
            }
        }
    }
}
