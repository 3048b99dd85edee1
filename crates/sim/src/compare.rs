//! Paired comparisons of planners (SPEC §13 "Paired comparisons"): the use
//! case behind `indoorsim compare` and Python `compare`.
//!
//! 1. **Pair** the runs of the baseline (`--baseline`, default the first
//!    planner in record order) with those of every other planner by
//!    (scenario, `run_index`): the same seed, the same mission
//!    (`compare/pairing.rs`).
//! 2. Per scenario, other planner and metric, one [`Comparison`]:
//!    * `success`: exact McNemar on the discordant pairs ([`mcnemar`]);
//!    * a numeric metric: over the pairs where both runs reached the goal
//!      (and both carry the metric), the differences `d = planner −
//!      baseline`; the Wilcoxon signed-rank test as scipy computes it
//!      ([`wilcoxon`]), the matched-pairs rank-biserial effect size, and the
//!      median of `d` with a seeded 95 % bootstrap interval ([`bootstrap`]).
//! 3. **Holm–Bonferroni** over every comparison of the call ([`holm`]);
//!    `significant` means the adjusted p-value is below [`ALPHA`].
//!
//! Each interval draws from its own stream, `stream_rng(derive_seed(seed,
//! Bootstrap, fnv1a64("scenario\0baseline\0planner\0metric")), Bootstrap)`,
//! so it depends on the seed and on its own pairs only, not on the other
//! comparisons of the call.
//!
//! Edge cases have defined results, never NaN: no pair with a value (`n =
//! 0`) or no nonzero difference gives `p = 1` and `null` statistics; see
//! [`Comparison`] and `docs/json-schema.md`.

pub mod bootstrap;
mod error;
pub mod holm;
pub mod mcnemar;
mod metric;
mod pairing;
mod record;
pub mod wilcoxon;

use std::path::Path;

pub use error::CompareError;
pub use metric::CompareMetric;
use pairing::{PairSet, pair_runs};
pub use record::{CompareTest, Comparison, TestMethod};

use crate::jsonl::{Line, push_line};
use crate::meta::Meta;
use crate::metrics::RunMetrics;
use crate::plot::load_runs;
use crate::scenario::fnv1a64;
use crate::seed::{StreamId, derive_seed, stream_rng};
use crate::summary::quantile_sorted;

/// The family-wise error rate of `significant` (on the Holm-adjusted p-value).
pub const ALPHA: f64 = 0.05;

/// What to compare.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareSpec {
    /// The planner every other one is compared with; `None`: the first in record order.
    pub baseline: Option<String>,
    /// The metrics, in output order (repeats are dropped).
    pub metrics: Vec<CompareMetric>,
    /// Seeds the bootstrap intervals.
    pub seed: u64,
}

impl Default for CompareSpec {
    fn default() -> Self {
        Self { baseline: None, metrics: CompareMetric::DEFAULT.to_vec(), seed: 0 }
    }
}

/// The comparisons of one call, in output order: per scenario (record
/// order), per other planner (record order), per metric (spec order).
#[derive(Debug, Clone, PartialEq)]
pub struct CompareReport {
    /// The baseline every comparison shares.
    pub baseline: String,
    /// The bootstrap seed.
    pub seed: u64,
    /// The comparisons.
    pub comparisons: Vec<Comparison>,
}

impl CompareReport {
    /// The JSON Lines output: a meta line naming `inputs` (the results
    /// files), then one `comparison` line each.
    pub fn to_jsonl(&self, inputs: &[String]) -> String {
        let mut out = String::new();
        push_line(&mut out, Line::Meta(&Meta::for_results(inputs.to_vec(), self.seed)));
        for comparison in &self.comparisons {
            push_line(&mut out, Line::Comparison(comparison));
        }
        out
    }
}

/// The run records of every file in `paths`, in order (each read as
/// [`load_runs`] reads `bench --json` output).
pub fn load_results(paths: &[impl AsRef<Path>]) -> Result<Vec<RunMetrics>, CompareError> {
    let mut runs = Vec::new();
    for path in paths {
        runs.extend(load_runs(path.as_ref())?);
    }
    Ok(runs)
}

/// Compares the baseline with every other planner of `runs` (see the module docs).
///
/// ```
/// use indoorsim_sim::compare::{CompareSpec, compare_runs};
/// use indoorsim_sim::{RunMetrics, RunStatus, run_seed};
/// let mut runs = Vec::new();
/// for (planner, plans) in [("rrt", [1, 2, 3, 4, 5, 6]), ("rrt-star", [2, 4, 6, 8, 10, 12])] {
///     for (i, p) in plans.into_iter().enumerate() {
///         let mut run = RunMetrics::new("B", planner, i as u64, run_seed(0, i as u64));
///         run.status = RunStatus::Reached;
///         run.plans = p;
///         runs.push(run);
///     }
/// }
/// let report = compare_runs(&runs, &CompareSpec::default()).unwrap();
/// let plans = report.comparisons.iter().find(|c| c.metric.key() == "plans").unwrap();
/// assert_eq!((plans.n, plans.positive, plans.difference), (6, 6, Some(3.5)));
/// assert_eq!(plans.p_value, 2.0 / 64.0); // exact: all six differences positive
/// assert_eq!(plans.effect_size, Some(1.0));
/// assert!(plans.p_holm >= plans.p_value);
/// ```
pub fn compare_runs(runs: &[RunMetrics], spec: &CompareSpec) -> Result<CompareReport, CompareError> {
    let mut metrics: Vec<CompareMetric> = Vec::with_capacity(spec.metrics.len());
    for metric in &spec.metrics {
        if !metrics.contains(metric) {
            metrics.push(*metric);
        }
    }
    if metrics.is_empty() {
        return Err(CompareError::NoMetrics);
    }
    let paired = pair_runs(runs, spec.baseline.as_deref())?;
    let mut comparisons: Vec<Comparison> = Vec::with_capacity(paired.sets.len() * metrics.len());
    for set in &paired.sets {
        for metric in &metrics {
            let comparison = if metric.is_success() {
                compare_success(set, paired.baseline)
            } else {
                compare_metric(set, paired.baseline, *metric, spec.seed)
            };
            comparisons.push(comparison);
        }
    }
    let p_values: Vec<f64> = comparisons.iter().map(|c| c.p_value).collect();
    for (comparison, p_holm) in comparisons.iter_mut().zip(holm::holm(&p_values)) {
        comparison.p_holm = p_holm;
        comparison.significant = p_holm < ALPHA;
    }
    Ok(CompareReport { baseline: paired.baseline.to_string(), seed: spec.seed, comparisons })
}

/// A comparison with every statistic empty, for `set` and `metric`.
fn blank(set: &PairSet<'_>, baseline: &str, metric: CompareMetric, test: CompareTest) -> Comparison {
    Comparison {
        scenario: set.scenario.to_string(),
        metric,
        test,
        baseline: baseline.to_string(),
        planner: set.group.to_string(),
        n: 0,
        positive: 0,
        negative: 0,
        zeros: 0,
        baseline_value: None,
        planner_value: None,
        difference: None,
        ci95: None,
        effect_size: None,
        statistic: None,
        method: TestMethod::None,
        p_value: 1.0,
        p_holm: 1.0,
        significant: false,
    }
}

/// Exact McNemar on the success of every pair of `set`.
fn compare_success(set: &PairSet<'_>, baseline: &str) -> Comparison {
    let n = set.pairs.len() as u64;
    let (mut both, mut baseline_only, mut planner_only) = (0u64, 0u64, 0u64);
    for pair in &set.pairs {
        match (pair.baseline.status.is_success(), pair.other.status.is_success()) {
            (true, true) => both += 1,
            (true, false) => baseline_only += 1,
            (false, true) => planner_only += 1,
            (false, false) => {}
        }
    }
    let rate = |count: u64| count as f64 / n as f64;
    let (baseline_rate, planner_rate) = (rate(both + baseline_only), rate(both + planner_only));
    let discordant = baseline_only + planner_only;
    Comparison {
        n,
        positive: planner_only,
        negative: baseline_only,
        zeros: n - discordant,
        baseline_value: Some(baseline_rate),
        planner_value: Some(planner_rate),
        difference: Some(planner_rate - baseline_rate),
        effect_size: (discordant > 0).then(|| (planner_only as f64 - baseline_only as f64) / discordant as f64),
        method: TestMethod::Binomial,
        p_value: mcnemar::mcnemar(baseline_only, planner_only),
        ..blank(set, baseline, CompareMetric::SUCCESS, CompareTest::Mcnemar)
    }
}

/// Wilcoxon, effect size and bootstrap interval of `metric` over the pairs
/// of `set` where both runs reached the goal and carry the metric.
fn compare_metric(set: &PairSet<'_>, baseline: &str, metric: CompareMetric, seed: u64) -> Comparison {
    let values: Vec<(f64, f64)> = set
        .pairs
        .iter()
        .filter(|p| p.baseline.status.is_success() && p.other.status.is_success())
        .filter_map(|p| Some((metric.value(p.baseline)?, metric.value(p.other)?)))
        .collect();
    let blank = blank(set, baseline, metric, CompareTest::Wilcoxon);
    if values.is_empty() {
        return blank;
    }
    let differences: Vec<f64> = values.iter().map(|(b, o)| o - b).collect();
    let test = wilcoxon::signed_rank(&differences);
    let key = [set.scenario, baseline, set.group, metric.key()].join("\0");
    let mut rng = stream_rng(derive_seed(seed, StreamId::Bootstrap, fnv1a64(key.as_bytes())), StreamId::Bootstrap);
    let interval = bootstrap::median_ci(&differences, bootstrap::RESAMPLES, &mut rng);
    let median = |side: fn(&(f64, f64)) -> f64| {
        let mut sorted: Vec<f64> = values.iter().map(side).collect();
        sorted.sort_by(f64::total_cmp);
        quantile_sorted(&sorted, 0.5)
    };
    Comparison {
        n: values.len() as u64,
        positive: test.positive,
        negative: test.negative,
        zeros: test.zeros,
        baseline_value: Some(median(|v| v.0)),
        planner_value: Some(median(|v| v.1)),
        difference: interval.map(|i| i.median),
        ci95: interval.map(|i| i.ci95),
        effect_size: test.rank_biserial(),
        statistic: test.statistic(),
        method: test.method,
        p_value: test.p_value,
        ..blank
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::RunStatus;
    use crate::seed::run_seed;

    /// Runs of `planner` on `scenario` with the given statuses (true =
    /// reached) and `distance_ratio` values.
    fn runs(scenario: &str, planner: &str, reached: &[bool], ratios: &[f64]) -> Vec<RunMetrics> {
        reached
            .iter()
            .zip(ratios)
            .enumerate()
            .map(|(i, (ok, ratio))| {
                let mut run = RunMetrics::new(scenario, planner, i as u64, run_seed(0, i as u64));
                run.status = if *ok { RunStatus::Reached } else { RunStatus::PlannerFailed };
                run.distance_ratio = *ratio;
                run
            })
            .collect()
    }

    fn spec(metrics: &[&str]) -> CompareSpec {
        let metrics = metrics.iter().map(|m| CompareMetric::from_key(m).unwrap()).collect();
        CompareSpec { metrics, ..CompareSpec::default() }
    }

    #[test]
    fn compare_runs_success_is_mcnemar_over_all_pairs() {
        let mut records = runs("A", "rrt", &[true, true, true, false, true], &[1.0; 5]);
        records.extend(runs("A", "rrt-star", &[true, false, false, false, true], &[1.0; 5]));
        let report = compare_runs(&records, &spec(&["success"])).unwrap();
        let c = &report.comparisons[0];
        assert_eq!(
            (c.test, c.method, c.n, c.positive, c.negative, c.zeros),
            (CompareTest::Mcnemar, TestMethod::Binomial, 5, 0, 2, 3)
        );
        assert_eq!((c.baseline_value, c.planner_value), (Some(0.8), Some(0.4)));
        assert_eq!(c.effect_size, Some(-1.0));
        assert_eq!((c.p_value, c.p_holm), (mcnemar::mcnemar(2, 0), c.p_value));
        assert_eq!((c.ci95, c.statistic), (None, None));
    }

    #[test]
    fn compare_runs_metric_uses_pairs_where_both_reached() {
        let mut records = runs("A", "rrt", &[true, true, false, true], &[2.0, 2.0, 9.0, 2.0]);
        records.extend(runs("A", "rrt-star", &[true, false, true, true], &[1.0, 9.0, 9.0, 2.0]));
        let report = compare_runs(&records, &spec(&["distance_ratio"])).unwrap();
        let c = &report.comparisons[0];
        // Pairs 0 and 3: d = [-1, 0]; the zero is dropped from the test.
        assert_eq!((c.n, c.positive, c.negative, c.zeros), (2, 0, 1, 1));
        assert_eq!((c.difference, c.baseline_value, c.planner_value), (Some(-0.5), Some(2.0), Some(1.5)));
        assert_eq!((c.method, c.p_value, c.effect_size), (TestMethod::Permutation, 1.0, Some(-1.0)));
        let [low, high] = c.ci95.unwrap();
        assert!((-1.0..=-0.5).contains(&low) && (-0.5..=0.0).contains(&high), "{low} {high}");
    }

    #[test]
    fn compare_runs_without_usable_pairs_or_differences_is_p_one_and_null() {
        let mut records = runs("A", "rrt", &[false, false], &[1.0, 1.0]);
        records.extend(runs("A", "rrt-star", &[true, true], &[1.0, 1.0]));
        records.extend(runs("B", "rrt", &[true, true, true], &[1.0, 1.5, 2.0]));
        records.extend(runs("B", "rrt-star", &[true, true, true], &[1.0, 1.5, 2.0]));
        let report = compare_runs(&records, &spec(&["distance_ratio", "optimality_ratio"])).unwrap();
        assert_eq!(report.comparisons.len(), 4);
        for c in &report.comparisons {
            assert_eq!((c.p_value, c.p_holm, c.method, c.significant), (1.0, 1.0, TestMethod::None, false));
            assert_eq!((c.effect_size, c.statistic), (None, None));
        }
        let [a, _, b, b_optimality] = &report.comparisons[..] else { unreachable!() };
        assert_eq!((a.scenario.as_str(), a.n, a.difference, a.ci95), ("A", 0, None, None));
        assert_eq!((b.scenario.as_str(), b.n, b.zeros, b.difference, b.ci95), ("B", 3, 3, Some(0.0), Some([0.0, 0.0])));
        assert_eq!(b_optimality.n, 0, "no run knows its optimality ratio");
        let json = serde_json::to_string(&report.comparisons).unwrap();
        assert!(!json.contains("NaN") && !json.contains("nan"), "{json}");
    }

    #[test]
    fn compare_runs_holm_spans_every_comparison_and_intervals_are_seeded() {
        let ratios: Vec<f64> = (0..30).map(|i| 1.0 + f64::from(i)).collect();
        let shifted: Vec<f64> = ratios.iter().map(|r| r + 2.0).collect();
        let mut records = runs("A", "rrt", &[true; 30], &ratios);
        records.extend(runs("A", "rrt-star", &[true; 30], &shifted));
        records.extend(runs("A", "rrt-connect", &[true; 30], &ratios));
        let report = compare_runs(&records, &spec(&["success", "distance_ratio", "success"])).unwrap();
        let p: Vec<f64> = report.comparisons.iter().map(|c| c.p_value).collect();
        let adjusted: Vec<f64> = report.comparisons.iter().map(|c| c.p_holm).collect();
        assert_eq!(p.len(), 4, "a repeated metric counts once");
        assert_eq!(adjusted, holm::holm(&p));
        let shifted = &report.comparisons[1];
        assert!(shifted.significant && shifted.p_value < 1e-5, "{shifted:?}");
        assert_eq!((shifted.difference, shifted.method), (Some(2.0), TestMethod::Normal));
        let again = compare_runs(&records, &spec(&["distance_ratio"])).unwrap();
        assert_eq!(again.comparisons[0].ci95, shifted.ci95, "an interval does not depend on the other comparisons");
        let reseeded = compare_runs(&records, &CompareSpec { seed: 1, ..spec(&["distance_ratio"]) }).unwrap();
        assert_eq!(reseeded.comparisons[0].p_value, shifted.p_value);
        assert!(compare_runs(&records, &spec(&[])).unwrap_err() == CompareError::NoMetrics);
    }

    #[test]
    fn compare_report_jsonl_is_a_meta_line_then_comparisons() {
        let mut records = runs("A", "rrt", &[true, true], &[1.0, 2.0]);
        records.extend(runs("A", "rrt-star", &[true, true], &[1.5, 2.5]));
        let report = compare_runs(&records, &CompareSpec::default()).unwrap();
        let text = report.to_jsonl(&["a.jsonl".to_string()]);
        let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines.len(), 1 + CompareMetric::DEFAULT.len());
        assert_eq!((lines[0]["type"].as_str(), lines[0]["inputs"][0].as_str()), (Some("meta"), Some("a.jsonl")));
        assert!(text.lines().nth(1).unwrap().starts_with(r#"{"type":"comparison","scenario":"A","metric":"success""#));
    }
}
