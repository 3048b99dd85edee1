//! `indoorsim bench`: runs × planners × scenarios, a table or JSON Lines.

use std::io::Write;
use std::sync::atomic::AtomicBool;

use indoorsim_sim::{
    BenchOptions, BenchPlanner, BenchSpec, Line, MAX_RUNS, PreparedScenario, Shard, SimError, Streamed,
    shard_mission_count, stream_bench,
};

use indoorsim_sim::report::{Replay, ReportInput};

use super::shared::{load_scenario, planner_choices};
use crate::args::BenchArgs;
use crate::atomic::OutputFile;
use crate::output::{mean_ci, mean_ci_scaled, table};

/// Set by the first Ctrl-C or SIGTERM: the bench stops starting missions and
/// exits 1; the JSON Lines already printed stay (whole lines, no summaries),
/// an `--out` file is not written. A second one exits at once
/// ([`crate::signals`]).
static CANCEL: AtomicBool = AtomicBool::new(false);

pub(crate) fn run(args: BenchArgs) -> anyhow::Result<()> {
    crate::signals::cancel_on_interrupt(&CANCEL);
    let planners = planner_choices(&args.planner, &args.params.params)?;
    let shard = args.shard.as_deref().map(str::parse::<Shard>).transpose()?;
    if args.report.is_some() && args.runs > MAX_RUNS {
        // The report needs every record in memory.
        return Err(anyhow::Error::new(SimError::TooManyRuns { runs: args.runs, max: MAX_RUNS }).context("--report"));
    }
    // Check the chart's file name before any mission runs.
    let chart = args.plot.as_deref().map(|path| super::plot::chart_format(path).map(|f| (path, f))).transpose()?;
    let mut prepared: Vec<PreparedScenario> =
        args.scenarios.iter().map(|s| load_scenario(s, args.preset)).collect::<Result<_, _>>()?;
    prepared.iter_mut().for_each(|p| p.set_path_metrics(args.path_metrics));
    // Open `--out` before any mission runs: an unwritable path fails at once.
    let mut out = args.out.as_deref().map(OutputFile::create).transpose()?;
    let spec = BenchSpec {
        scenarios: prepared.iter().collect(),
        planners: planners.iter().cloned().map(BenchPlanner::Registry).collect(),
        runs: args.runs,
        base_seed: args.seed,
    };
    let total = shard_mission_count(&spec, shard);
    let progress = indicatif::ProgressBar::new(total);
    progress.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} missions {elapsed_precise} (eta {eta})")
            .expect("static template"),
    );
    let tick = |_: indoorsim_sim::Progress| progress.inc(1);
    let threads = args.threads.map_or(0, |t| t as usize);
    let options = BenchOptions::new(threads).with_progress(&tick).with_cancel(&CANCEL);

    // Records stream out in job order as they finish: to `--out` and, with
    // `--json`, to stdout. Only `--report` keeps them.
    let mut stdout = std::io::stdout().lock();
    let mut kept = Vec::new();
    let mut meta = None;
    let mut write_error = None;
    let mut emit = |json: String| -> anyhow::Result<()> {
        if let Some(out) = out.as_mut() {
            out.write_all(json.as_bytes())?;
        }
        if args.json {
            stdout.write_all(json.as_bytes())?;
        }
        Ok(())
    };
    let streamed = stream_bench(&spec, shard, &options, |line| {
        let json = match &line {
            Streamed::Meta(m) => Line::Meta(m).to_json(),
            Streamed::Run { record, .. } => Line::Run(record).to_json(),
        } + "\n";
        if let Err(err) = emit(json) {
            write_error = Some(err);
            return Err(SimError::SinkStopped);
        }
        match line {
            Streamed::Meta(m) => meta = Some(m.clone()),
            Streamed::Run { record, .. } if args.report.is_some() => kept.push(record),
            Streamed::Run { .. } => {}
        }
        Ok(())
    });
    progress.finish_and_clear();
    if let Some(err) = write_error {
        return Err(err);
    }
    let streamed = streamed?;
    if streamed.cancelled {
        let mut message = format!("interrupted: {} of {total} missions done", streamed.done);
        if args.json {
            message.push_str("; the records printed so far stand (no summaries)");
        }
        if let Some(path) = &args.out {
            message.push_str(&format!("; {} not written", path.display()));
        }
        anyhow::bail!(message);
    }
    for summary in &streamed.summaries {
        emit(Line::Summary(summary).to_json() + "\n")?;
    }
    if let Some(out) = out {
        out.commit()?;
    }
    if let Some((path, format)) = chart {
        super::plot::write_chart(path, &streamed.summaries, &indoorsim_sim::plot::PlotMetric::ALL, format)?;
    }
    if !args.json {
        for scenario in &prepared {
            let name = &scenario.scenario().name;
            let rows: Vec<Vec<String>> = streamed
                .summaries
                .iter()
                .filter(|s| &s.scenario == name)
                .map(|s| {
                    vec![
                        s.label().to_string(),
                        format!("{:.0} %", s.success_rate * 100.0),
                        mean_ci(s.plans.as_ref(), 2),
                        mean_ci(s.control_points.as_ref(), 2),
                        distance_cell(s),
                        mean_ci(s.distance_ratio.as_ref(), 2),
                        mean_ci(s.optimality_ratio.as_ref(), 2),
                        mean_ci_scaled(s.planning_time_s.as_ref(), 1e3, 2),
                    ]
                })
                .collect();
            writeln!(
                stdout,
                "scenario {name}: {} ({} runs per planner, seed {})",
                scenario.scenario().description,
                args.runs,
                args.seed
            )?;
            let header = [
                "planner",
                "success",
                "plans",
                "control pts",
                "distance (cells)",
                "distance ratio",
                "optimality",
                "planning time (ms)",
            ];
            writeln!(stdout, "{}", table(&header, &rows))?;
        }
    }
    stdout.flush()?;
    if let Some(path) = &args.report {
        // The records as they are in memory, and the bench's own scenarios and planners for the replays.
        let meta = serde_json::to_value(meta.expect("the meta line comes first"))?;
        let input = ReportInput { file: "bench".into(), meta: Some(meta), runs: kept };
        let mut replay = Replay::new(prepared, planners);
        super::report::write(path, &[input], &args.report_options, Some(&mut replay))?;
    }
    Ok(())
}

/// Mean travelled distance in cells, with metres beside it when the map has
/// a resolution (ROS maps).
fn distance_cell(summary: &indoorsim_sim::BenchSummary) -> String {
    let cells = mean_ci(summary.distance.as_ref(), 0);
    match &summary.distance_m {
        Some(Some(m)) => format!("{cells} ({:.1} m)", m.mean),
        _ => cells,
    }
}
