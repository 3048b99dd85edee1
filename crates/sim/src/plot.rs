//! Bar charts of benchmark results (`indoorsim plot`, `bench --plot`), like
//! the source study's figures: per metric, x = planner, one bar colour per
//! scenario, bar = mean over the successful runs with ±ci95 error bars (the
//! [`BenchSummary`] statistics, SPEC §12), success rate as a percentage
//! over all runs (no error bar). PNG or SVG, text in the bundled font.

mod chart;
mod load;

use std::path::Path;

pub(crate) use chart::{INK, SCENARIO_COLOURS, draw_error, planner_chart, style};
pub use chart::{chart_size, plot_summaries};
pub use load::{load_runs, parse_runs};

use crate::summary::BenchSummary;

/// Why a chart cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The results file cannot be read.
    #[error("{file}: {message}")]
    Read {
        /// The file.
        file: String,
        /// Why.
        message: String,
    },
    /// A line is not JSON, has no `type`, or is a malformed `run` record.
    #[error("{file}:{line}: {message}")]
    BadLine {
        /// The file.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file holds no `run` record.
    #[error("{file}: no run records (expected `indoorsim bench --json` output)")]
    NoRuns {
        /// The file.
        file: String,
    },
    /// The output is neither `.png` nor `.svg`.
    #[error("{file}: the chart must be a .png or .svg file")]
    BadExtension {
        /// The output path.
        file: String,
    },
    /// Nothing to chart (no metric or no summary).
    #[error("nothing to plot: {0}")]
    Empty(&'static str),
    /// The drawing backend failed.
    #[error("cannot draw the chart: {0}")]
    Draw(String),
}

/// A metric `indoorsim plot` can chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PlotMetric {
    /// Planner calls per mission.
    Plans,
    /// Control points reached per mission.
    ControlPoints,
    /// Distance / straight-line distance.
    DistanceRatio,
    /// Planning wall time per mission (charted in milliseconds).
    PlanningTimeS,
    /// Distance / exact optimum.
    OptimalityRatio,
    /// Fraction of runs that reached the goal (charted in percent).
    SuccessRate,
}

/// One bar: its height and the half-width of its error bar, chart units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    /// Bar height.
    pub value: f64,
    /// Error bar half-width (ci95), when defined.
    pub error: Option<f64>,
}

impl PlotMetric {
    /// Every metric, in the order of the `all` grid (row by row).
    pub const ALL: [Self; 6] = [
        Self::Plans,
        Self::ControlPoints,
        Self::DistanceRatio,
        Self::PlanningTimeS,
        Self::OptimalityRatio,
        Self::SuccessRate,
    ];

    /// The record key (`plans`, `planning_time_s`, …).
    pub fn key(self) -> &'static str {
        match self {
            Self::Plans => "plans",
            Self::ControlPoints => "control_points",
            Self::DistanceRatio => "distance_ratio",
            Self::PlanningTimeS => "planning_time_s",
            Self::OptimalityRatio => "optimality_ratio",
            Self::SuccessRate => "success_rate",
        }
    }

    /// The metric of record key `key`.
    ///
    /// ```
    /// use indoorsim_sim::plot::PlotMetric;
    /// assert_eq!(PlotMetric::from_key("distance_ratio"), Some(PlotMetric::DistanceRatio));
    /// assert_eq!(PlotMetric::from_key("seed"), None);
    /// ```
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.key() == key)
    }

    /// The metrics `name` selects: the metric of that record key, or every
    /// one for `all` (the `plot --metric` values, see [`PlotMetric::CHOICES`]).
    ///
    /// ```
    /// use indoorsim_sim::plot::PlotMetric;
    /// assert_eq!(PlotMetric::select("plans"), Some(vec![PlotMetric::Plans]));
    /// assert_eq!(PlotMetric::select("all").unwrap().len(), 6);
    /// assert_eq!(PlotMetric::select("seed"), None);
    /// ```
    pub fn select(name: &str) -> Option<Vec<Self>> {
        if name == "all" { Some(Self::ALL.to_vec()) } else { Self::from_key(name).map(|m| vec![m]) }
    }

    /// The names [`PlotMetric::select`] accepts: every record key, then `all`.
    pub const CHOICES: [&'static str; 7] =
        ["plans", "control_points", "distance_ratio", "planning_time_s", "optimality_ratio", "success_rate", "all"];

    /// Panel title.
    pub fn title(self) -> &'static str {
        match self {
            Self::Plans => "Planner calls",
            Self::ControlPoints => "Control points",
            Self::DistanceRatio => "Distance ratio",
            Self::PlanningTimeS => "Planning time",
            Self::OptimalityRatio => "Optimality ratio",
            Self::SuccessRate => "Success rate",
        }
    }

    /// Y-axis label, with the unit.
    pub fn axis_label(self) -> &'static str {
        match self {
            Self::Plans => "planner calls per mission",
            Self::ControlPoints => "control points reached per mission",
            Self::DistanceRatio => "distance / straight line (1 = straight)",
            Self::PlanningTimeS => "planning time per mission (ms)",
            Self::OptimalityRatio => "distance / optimum (1 = optimal)",
            Self::SuccessRate => "missions reaching the goal (%)",
        }
    }

    /// The bar of `summary` in chart units (ms, %), `None` when the metric
    /// has no statistics (no successful run).
    ///
    /// ```
    /// use indoorsim_sim::{BenchSummary, RunMetrics, RunStatus, plot::PlotMetric};
    /// let mut ok = RunMetrics::new("B", "rrt", 0, 1);
    /// ok.status = RunStatus::Reached;
    /// ok.planning_time_s = 0.002;
    /// let s = BenchSummary::from_runs("B", "rrt", &[ok.clone(), ok, RunMetrics::new("B", "rrt", 2, 3)]);
    /// let time = PlotMetric::PlanningTimeS.bar(&s).unwrap();
    /// assert!((time.value - 2.0).abs() < 1e-9 && time.error == Some(0.0));
    /// let rate = PlotMetric::SuccessRate.bar(&s).unwrap();
    /// assert!((rate.value - 200.0 / 3.0).abs() < 1e-9 && rate.error.is_none());
    /// ```
    pub fn bar(self, summary: &BenchSummary) -> Option<Bar> {
        let factor = match self {
            Self::PlanningTimeS => 1e3,
            _ => 1.0,
        };
        match self {
            Self::SuccessRate => Some(Bar { value: summary.success_rate * 100.0, error: None }),
            _ => {
                summary.metric(self.key()).map(|s| Bar { value: s.mean * factor, error: s.ci95.map(|ci| ci * factor) })
            }
        }
    }
}

/// Output format of a chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartFormat {
    /// PNG image.
    Png,
    /// SVG document (text as `<text>` in `sans-serif`).
    Svg,
}

impl ChartFormat {
    /// The format of `path` by its extension (case-insensitive).
    ///
    /// ```
    /// use std::path::Path;
    /// use indoorsim_sim::plot::ChartFormat;
    /// assert_eq!(ChartFormat::from_path(Path::new("c.SVG")), Ok(ChartFormat::Svg));
    /// assert!(ChartFormat::from_path(Path::new("c.jpg")).is_err());
    /// ```
    pub fn from_path(path: &Path) -> Result<Self, PlotError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            _ => Err(PlotError::BadExtension { file: path.display().to_string() }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_choice_selects_and_every_key_is_a_choice() {
        for choice in PlotMetric::CHOICES {
            assert!(PlotMetric::select(choice).is_some(), "{choice}");
        }
        for metric in PlotMetric::ALL {
            assert!(PlotMetric::CHOICES.contains(&metric.key()));
        }
    }
}
