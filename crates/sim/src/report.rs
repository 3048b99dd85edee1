//! One self-contained HTML report of benchmark results (`indoorsim report`,
//! `bench --report`; SPEC §13 "Report").
//!
//! The file needs nothing but itself: CSS inline, charts as inline SVG drawn
//! by the same plotters code as `indoorsim plot`, GIFs as `data:` URIs, no
//! JavaScript and no reference to anything outside. It holds:
//!
//! - the provenance of every results file (version, git commit, base seed,
//!   threads, CPU, scenarios with their digests and optima) and the command
//!   that made the report;
//! - per scenario, the summary table (mean ± 95 % CI over the successful runs,
//!   success rate and, with path metrics, SPL, over all runs), the paired
//!   comparisons of every planner with the baseline ([`crate::compare`],
//!   Holm-adjusted, with significance marks), the bar charts of the summary
//!   metrics, box plots of the per-run distributions, and with `gifs = K` the
//!   K worst runs per planner as animations (re-simulated from their seeds,
//!   shown only when the replay reproduces the record).

mod distribution;
mod page;
mod replay;

use std::path::Path;

use indoorsim_core::input::{MAX_RECORDS_BYTES, read_text_file};

pub use replay::{Replay, worst_runs};

use crate::compare::{CompareError, CompareSpec, compare_runs};
use crate::metrics::RunMetrics;
use crate::plot::{PlotError, parse_runs};
use crate::summary::summarize;

/// Why a report cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A results file cannot be read or parsed.
    #[error(transparent)]
    Read(#[from] PlotError),
    /// The paired comparisons failed (e.g. an unknown baseline).
    #[error(transparent)]
    Compare(#[from] CompareError),
    /// A chart could not be drawn.
    #[error("cannot draw the report's charts: {0}")]
    Draw(String),
    /// No results file was given.
    #[error("report: no results file given")]
    NoInput,
}

/// One results file: its name, its meta line (when it has one) and its runs.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportInput {
    /// The file as given (shown in the report).
    pub file: String,
    /// The `meta` line, as JSON.
    pub meta: Option<serde_json::Value>,
    /// The `run` records, in file order.
    pub runs: Vec<RunMetrics>,
}

impl ReportInput {
    /// Reads `bench --json` output from `path`.
    pub fn load(path: &Path) -> Result<Self, ReportError> {
        let file = path.display().to_string();
        let text = read_text_file(path, MAX_RECORDS_BYTES)
            .map_err(|err| PlotError::Read { file: file.clone(), message: err.to_string() })?;
        Self::parse(&text, &file)
    }

    /// Parses `bench --json` output `text`; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, ReportError> {
        let runs = parse_runs(text, file)?;
        let meta = text
            .lines()
            .filter_map(|line| serde_json::from_str::<serde_json::Value>(line).ok())
            .find(|value| value["type"] == "meta");
        Ok(Self { file: file.to_string(), meta, runs })
    }
}

/// What the report shows beyond the results.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReportSpec {
    /// The planner (or sweep variant) every other one is compared with;
    /// `None`: the first in record order.
    pub baseline: Option<String>,
    /// Seeds the bootstrap intervals of the comparisons.
    pub seed: u64,
    /// The command line that made the report, shown in its header.
    pub command: Option<String>,
    /// Worst runs per planner and scenario to show as animations.
    pub gifs: usize,
}

/// The report of `inputs` as one HTML document. `replay` knows the
/// scenarios and planner overrides (shown as the parameters) and draws the
/// animations of the worst runs (when `spec.gifs > 0`).
pub fn build_report(
    inputs: &[ReportInput],
    spec: &ReportSpec,
    replay: Option<&mut Replay>,
) -> Result<String, ReportError> {
    if inputs.is_empty() {
        return Err(ReportError::NoInput);
    }
    let runs: Vec<RunMetrics> = inputs.iter().flat_map(|i| i.runs.iter().cloned()).collect();
    let summaries = summarize(&runs);
    let compare = CompareSpec { baseline: spec.baseline.clone(), seed: spec.seed, ..CompareSpec::default() };
    let comparisons = match compare_runs(&runs, &compare) {
        Ok(report) => report.comparisons,
        Err(CompareError::OnlyOneGroup { .. }) => Vec::new(),
        Err(err) => return Err(err.into()),
    };
    let baseline = comparisons.first().map_or_else(|| runs[0].group().to_string(), |c| c.baseline.clone());
    let mut scenarios: Vec<&str> = Vec::new();
    for run in &runs {
        if !scenarios.contains(&run.scenario.as_str()) {
            scenarios.push(&run.scenario);
        }
    }
    let mut html = page::Page::new(inputs, spec, &baseline);
    let mut replay = replay;
    if let Some(replay) = replay.as_deref() {
        html.overrides(&replay.overrides());
    }
    for scenario in scenarios {
        let own: Vec<&RunMetrics> = runs.iter().filter(|r| r.scenario == scenario).collect();
        let own_summaries: Vec<_> = summaries.iter().filter(|s| s.scenario == scenario).cloned().collect();
        let own_comparisons: Vec<_> = comparisons.iter().filter(|c| c.scenario == scenario).collect();
        let distributions = distribution::box_plots(scenario, &own).map_err(ReportError::Draw)?;
        let bars =
            crate::plot::plot_summaries(&own_summaries, &crate::plot::PlotMetric::ALL, crate::plot::ChartFormat::Svg)
                .map_err(|err| ReportError::Draw(err.to_string()))?;
        let animations: Vec<_> = match (spec.gifs, replay.as_deref_mut()) {
            (0, _) | (_, None) => Vec::new(),
            (k, Some(replay)) => worst_runs(&own, k).into_iter().map(|run| (run, replay.gif(run))).collect(),
        };
        let parameters = replay.as_deref().and_then(|r| r.scenario_toml(scenario));
        html.scenario(
            scenario,
            parameters.as_deref(),
            &own_summaries,
            &own_comparisons,
            &String::from_utf8_lossy(&bars),
            &distributions,
            &animations,
        );
    }
    Ok(html.finish())
}

#[cfg(test)]
mod tests;
