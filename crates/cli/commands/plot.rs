//! `indoorsim plot`: bar charts of `bench --json` results (and the chart
//! of `bench --plot`).

use std::io::Write;
use std::path::Path;

use indoorsim_sim::BenchSummary;
use indoorsim_sim::plot::{ChartFormat, PlotError, PlotMetric, load_runs, plot_summaries};

use crate::args::PlotArgs;
use crate::output::{bad_input, write_bytes_atomically};

pub(crate) fn run(args: PlotArgs) -> anyhow::Result<()> {
    let format = chart_format(&args.output)?;
    let runs = load_runs(&args.results).map_err(input_error)?;
    let summaries = indoorsim_sim::summarize(&runs);
    let metrics = PlotMetric::select(&args.metric)
        .ok_or_else(|| bad_input(format!("--metric {:?}: unknown metric", args.metric)))?;
    write_chart(&args.output, &summaries, &metrics, format)?;
    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "{}: {} of {} runs ({} scenario × planner groups)",
        args.output.display(),
        metrics.iter().map(|m| m.key()).collect::<Vec<_>>().join(", "),
        runs.len(),
        summaries.len()
    )?;
    stdout.flush()?;
    Ok(())
}

/// The chart format of `path`, as bad input when it is neither .png nor .svg.
pub(crate) fn chart_format(path: &Path) -> anyhow::Result<ChartFormat> {
    ChartFormat::from_path(path).map_err(input_error)
}

/// Draws `metrics` of `summaries` and writes the chart to `path` atomically.
pub(crate) fn write_chart(
    path: &Path,
    summaries: &[BenchSummary],
    metrics: &[PlotMetric],
    format: ChartFormat,
) -> anyhow::Result<()> {
    let bytes = plot_summaries(summaries, metrics, format)?;
    write_bytes_atomically(path, &bytes)
}

/// Input problems (unreadable file, bad line, no runs, bad extension) are
/// bad input (exit 2); a drawing failure is not.
fn input_error(err: PlotError) -> anyhow::Error {
    match err {
        PlotError::Draw(_) => anyhow::Error::new(err),
        other => bad_input(other.to_string()),
    }
}
