//! `indoorsim plan`: planning queries on a fully known map, no simulation.

use std::io::Write;

use indoorsim_core::{Occupancy, Point};
use indoorsim_sim::{MetricStats, PlanOutcome, PlanQuery, PlannerConfig, run_seed};

use super::shared::{cpu_model, planner_choice, planner_list};
use crate::args::PlanArgs;
use crate::output::{bad_input, mean_ci, table, tagged_line};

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
    let planners = planner_list(&args.planner.split(',').map(str::to_string).collect::<Vec<_>>())?;
    // Resolve every planner's parameters once up front, so a bad --param fails before any work.
    let mut choices = Vec::new();
    for name in &planners {
        let choice = planner_choice(name, &args.params.params)?;
        choices.push(PlannerConfig::new(name)?.with_overrides(&choice.params)?);
    }
    let grid = indoorsim_core::load(&args.map)?;
    let query = PlanQuery::new(&grid, start, goal, args.radius)
        .map_err(|e| anyhow::Error::new(e).context(format!("map {}", args.map.display())))?;

    let mut lines = vec![tagged_line(
        "meta",
        serde_json::json!({
            "version": env!("CARGO_PKG_VERSION"),
            "git_commit": option_env!("INDOORSIM_GIT_COMMIT"),
            "map": {"file": args.map.display().to_string(), "width": grid.width(), "height": grid.height()},
            "start": [start.x, start.y],
            "goal": [goal.x, goal.y],
            "radius": args.radius,
            "base_seed": args.seed,
            "repeats": args.repeats,
            "threads": 1,
            "cpu": cpu_model(),
        }),
    )?];
    let mut rows = Vec::new();
    let mut summaries = Vec::new();
    for choice in &choices {
        let mut outcomes: Vec<PlanOutcome> = Vec::new();
        for i in 0..args.runs {
            let seed = run_seed(args.seed, i);
            let solve = || -> anyhow::Result<PlanOutcome> { Ok(query.run(choice.build().as_mut(), seed)) };
            let mut outcome = solve()?;
            for _ in 1..args.repeats {
                let again = solve()?;
                if (&again.route, again.iterations, again.checks)
                    != (&outcome.route, outcome.iterations, outcome.checks)
                {
                    anyhow::bail!(
                        "{} seed {seed}: a repeat planned differently (non-deterministic planner)",
                        choice.name()
                    );
                }
                outcome.time_s = outcome.time_s.min(again.time_s);
            }
            let mut value = serde_json::json!({"run_index": i, "seed": seed, "planner": choice.name()});
            if let (serde_json::Value::Object(head), serde_json::Value::Object(rest)) =
                (&mut value, serde_json::to_value(&outcome)?)
            {
                head.extend(rest);
            }
            lines.push(tagged_line("plan", value)?);
            outcomes.push(outcome);
        }
        let solved: Vec<&PlanOutcome> = outcomes.iter().filter(|o| o.status == "solved").collect();
        let stats = |f: &dyn Fn(&PlanOutcome) -> Option<f64>| {
            MetricStats::from_samples(&solved.iter().filter_map(|o| f(o)).collect::<Vec<_>>())
        };
        let length = stats(&|o| o.length);
        let time_s = stats(&|o| Some(o.time_s));
        let iterations = stats(&|o| Some(o.iterations as f64));
        let tree_size = stats(&|o| o.tree_size.map(|n| n as f64));
        let checks = stats(&|o| o.checks.map(|n| n as f64));
        let success_rate = solved.len() as f64 / outcomes.len().max(1) as f64;
        summaries.push(tagged_line(
            "summary",
            serde_json::json!({
                "planner": choice.name(),
                "runs": args.runs,
                "success_rate": success_rate,
                "length": length,
                "time_s": time_s,
                "iterations": iterations,
                "tree_size": tree_size,
                "checks": checks,
            }),
        )?);
        let median_ms = time_s.map_or("–".into(), |s| format!("{:.3}", s.median * 1e3));
        rows.push(vec![
            choice.name().to_string(),
            format!("{:.0} %", success_rate * 100.0),
            median_ms,
            mean_ci(length.as_ref(), 1),
            mean_ci(tree_size.as_ref(), 0),
            mean_ci(checks.as_ref(), 0),
        ]);
    }
    lines.extend(summaries);

    let mut stdout = std::io::stdout().lock();
    if args.json {
        for line in &lines {
            writeln!(stdout, "{line}")?;
        }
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
        let header = ["planner", "solved", "median time (ms)", "length (cells)", "tree size", "checks"];
        write!(stdout, "{}", table(&header, &rows))?;
    }
    stdout.flush()?;
    Ok(())
}
