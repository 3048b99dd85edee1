//! What a comparison compares: success (McNemar) or one numeric metric of
//! the run record (Wilcoxon).

use serde::{Serialize, Serializer};

use super::CompareError;
use crate::metrics::{RunMetrics, RunStatus};

/// A metric of `indoorsim compare --metric`: `success`, or a numeric key
/// of the run record (`plans`, `distance_ratio`, …).
///
/// ```
/// use indoorsim_sim::compare::CompareMetric;
/// assert_eq!(CompareMetric::from_key("plans").unwrap().key(), "plans");
/// assert!(CompareMetric::from_key("success").unwrap().is_success());
/// let err = CompareMetric::from_key("seed").unwrap_err().to_string();
/// assert!(err.starts_with("unknown metric \"seed\" (choices: success, plans, control_points"), "{err}");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CompareMetric {
    key: &'static str,
}

impl CompareMetric {
    /// Whether the run reached the goal, compared by exact McNemar.
    pub const SUCCESS: Self = Self { key: "success" };

    /// The default set: success and the source study's four metrics
    /// (plans, control points, distance ratio, planning time). `distance`
    /// and `optimality_ratio` are left out because within one scenario
    /// they are `distance_ratio` times a constant, so their tests repeat
    /// its result and would only enlarge the Holm family; pick them (or
    /// `mission_time_s`, `rotation_rad`, …) with `--metric`.
    pub const DEFAULT: [Self; 5] = [
        Self::SUCCESS,
        Self { key: "plans" },
        Self { key: "control_points" },
        Self { key: "distance_ratio" },
        Self { key: "planning_time_s" },
    ];

    /// Every name [`CompareMetric::from_key`] accepts: `success`, then the
    /// run record's numeric keys in record order.
    pub fn choices() -> Vec<&'static str> {
        let keys = RunMetrics::new("", "", 0, 0).numeric_metrics().map(|(key, _)| key);
        std::iter::once(Self::SUCCESS.key).chain(keys).collect()
    }

    /// The metric named `key`, or [`CompareError::UnknownMetric`] listing the choices.
    pub fn from_key(key: &str) -> Result<Self, CompareError> {
        Self::choices()
            .into_iter()
            .find(|k| *k == key)
            .map(|key| Self { key })
            .ok_or_else(|| CompareError::UnknownMetric { metric: key.to_string(), choices: Self::choices().join(", ") })
    }

    /// The name (`success` or the record key).
    pub fn key(self) -> &'static str {
        self.key
    }

    /// Whether this is [`CompareMetric::SUCCESS`].
    pub fn is_success(self) -> bool {
        self == Self::SUCCESS
    }

    /// The metric's value in `run` (success as 1 or 0); `None` for an
    /// optional metric the run lacks.
    pub(crate) fn value(self, run: &RunMetrics) -> Option<f64> {
        if self.is_success() {
            return Some(if run.status == RunStatus::Reached { 1.0 } else { 0.0 });
        }
        run.numeric_metrics().into_iter().find(|(key, _)| *key == self.key).and_then(|(_, value)| value)
    }
}

impl Serialize for CompareMetric {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.key)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_default_is_a_choice_and_every_choice_has_values() {
        let choices = CompareMetric::choices();
        assert_eq!(choices.len(), 24);
        for metric in CompareMetric::DEFAULT {
            assert_eq!(CompareMetric::from_key(metric.key()), Ok(metric));
        }
        let mut run = RunMetrics::new("A", "rrt", 0, 0);
        run.status = RunStatus::Reached;
        run.plans = 3;
        for key in choices {
            let metric = CompareMetric::from_key(key).unwrap();
            let optional = [
                "optimality_ratio",
                "distance_m",
                "clearance_min",
                "clearance_mean",
                "path_irregularity",
                "stops",
                "curvature_mean",
            ]
            .contains(&key)
                || RunMetrics::SOCIAL_KEYS.contains(&key);
            assert_eq!(metric.value(&run).is_some(), !optional, "{key}");
        }
        assert_eq!(CompareMetric::from_key("plans").unwrap().value(&run), Some(3.0));
        assert_eq!(CompareMetric::SUCCESS.value(&run), Some(1.0));
        run.status = RunStatus::Collision;
        assert_eq!(CompareMetric::SUCCESS.value(&run), Some(0.0));
        assert_eq!(serde_json::to_string(&CompareMetric::SUCCESS).unwrap(), "\"success\"");
    }
}
