//! The output of a comparison: one [`Comparison`] per test, the
//! `comparison` JSON line and the Python `compare` dict.

use serde::Serialize;

use super::CompareMetric;

/// Which test a comparison ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CompareTest {
    /// Wilcoxon signed-rank on a numeric metric.
    Wilcoxon,
    /// Exact McNemar on success.
    Mcnemar,
}

/// How a p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TestMethod {
    /// Wilcoxon's exact null distribution (no ties, no zeros, n ≤ 50).
    Exact,
    /// Exact enumeration of sign flips (ties or zeros, n ≤ 13).
    Permutation,
    /// Normal approximation with tie correction, no continuity correction.
    Normal,
    /// Exact binomial test (McNemar).
    Binomial,
    /// No nonzero difference to test: p = 1.
    None,
}

/// One comparison of a planner with the baseline on one scenario and
/// metric: the `comparison` JSON line (`docs/json-schema.md`, where every
/// field is defined) and the Python `compare` dict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Scenario name.
    pub scenario: String,
    /// `success` or the run record key.
    pub metric: CompareMetric,
    /// The test that gave `p_value`.
    pub test: CompareTest,
    /// The baseline planner.
    pub baseline: String,
    /// The planner compared with it.
    pub planner: String,
    /// Pairs used: all pairs for success, else those where both reached the
    /// goal and both carry the metric.
    pub n: u64,
    /// Pairs with `d > 0` (success: only the planner reached the goal).
    pub positive: u64,
    /// Pairs with `d < 0` (success: only the baseline reached the goal).
    pub negative: u64,
    /// Pairs with `d = 0` (success: both or neither reached it).
    pub zeros: u64,
    /// The baseline's median over the pairs (success: its success rate).
    pub baseline_value: Option<f64>,
    /// The planner's median over the pairs (success: its success rate).
    pub planner_value: Option<f64>,
    /// Median of `d = planner − baseline` (success: difference of the rates).
    pub difference: Option<f64>,
    /// 95 % bootstrap interval of the median difference (null for success).
    pub ci95: Option<[f64; 2]>,
    /// Matched-pairs rank-biserial correlation in `[−1, 1]` (success:
    /// `(positive − negative) / (positive + negative)`, its value on 0/1 data).
    pub effect_size: Option<f64>,
    /// Wilcoxon's `min(R+, R−)` as scipy reports it (null for success).
    pub statistic: Option<f64>,
    /// How `p_value` was computed.
    pub method: TestMethod,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Holm-adjusted p-value over every comparison of the call.
    pub p_holm: f64,
    /// `p_holm < ALPHA` (0.05).
    pub significant: bool,
}
