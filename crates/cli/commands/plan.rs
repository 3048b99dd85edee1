//! `indoorsim plan`: planning queries on a fully known map, no simulation.

use std::io::Write;

use indoorsim_sim::{Occupancy, PlanReport, PlanSpec, Point, plan_report};

use super::shared::planner_choices;
use crate::args::PlanArgs;
use crate::output::{bad_input, mean_ci, table};

/// Parses `X,Y` (cells) for the flag `flag`.
pub(crate) fn parse_point(flag: &str, text: &str) -> anyhow::Result<Point> {
    let bad = || bad_input(format!("--{flag} {text:?}: expected X,Y with two finite numbers (cells)"));
    let (x, y) = text.split_once(',').ok_or_else(bad)?;
    let x: f64 = x.trim().parse().map_err(|_| bad())?;
    let y: f64 = y.trim().parse().map_err(|_| bad())?;
    if !(x.is_finite() && y.is_finite()) {
        return Err(bad());
    }
    Ok(Point::new(x, y))
}

pub(crate) fn run(args: PlanArgs) -> anyhow::Result<()> {
    let start = parse_point("start", &args.start)?;
    let goal = parse_point("goal", &args.goal)?;
    if !(args.radius.is_finite() && args.radius >= 0.0) {
        return Err(bad_input(format!("--radius {}: expected a finite number >= 0 (cells)", args.radius)));
    }
    let names: Vec<String> = args.planner.split(',').map(str::to_string).collect();
    let planners = planner_choices(&names, &args.params.params)?;
    let grid = indoorsim_sim::load_map(&args.map)?;
    let spec = PlanSpec {
        map_file: args.map.display().to_string(),
        grid: &grid,
        start,
        goal,
        radius: args.radius,
        planners,
        runs: args.runs,
        base_seed: args.seed,
        repeats: args.repeats,
    };
    let report =
        plan_report(&spec).map_err(|e| anyhow::Error::new(e).context(format!("map {}", args.map.display())))?;

    let mut stdout = std::io::stdout().lock();
    if args.json {
        stdout.write_all(report.to_jsonl().as_bytes())?;
    } else {
        writeln!(
            stdout,
            "map {} ({}x{}), ({}, {}) -> ({}, {}), radius {}, {} runs per planner, seed {}, repeats {}",
            args.map.display(),
            grid.width(),
            grid.height(),
            start.x,
            start.y,
            goal.x,
            goal.y,
            args.radius,
            args.runs,
            args.seed,
            args.repeats
        )?;
        write!(stdout, "{}", summary_table(&report))?;
    }
    stdout.flush()?;
    Ok(())
}

/// One row per planner: success, median time, mean ± CI of length, tree size and checks.
fn summary_table(report: &PlanReport) -> String {
    let rows: Vec<Vec<String>> = report
        .summaries
        .iter()
        .map(|s| {
            vec![
                s.planner.clone(),
                format!("{:.0} %", s.success_rate * 100.0),
                s.time_s.map_or("–".into(), |t| format!("{:.3}", t.median * 1e3)),
                mean_ci(s.length.as_ref(), 1),
                mean_ci(s.tree_size.as_ref(), 0),
                mean_ci(s.checks.as_ref(), 0),
            ]
        })
        .collect();
    let header = ["planner", "solved", "median time (ms)", "length (cells)", "tree size", "checks"];
    table(&header, &rows)
}
