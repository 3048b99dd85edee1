//! `indoorsim run`: one mission, its metrics, optionally a JSON trace.

use std::io::Write;

use indoorsim_sim::{RunMetrics, TraceObserver};

use super::shared::{meta_line, one_mission};
use crate::args::RunArgs;
use crate::output::{run_line, write_atomically};

pub(crate) fn run(args: RunArgs) -> anyhow::Result<()> {
    let (prepared, choice) = one_mission(&args.mission, "run")?;
    let mut observer = TraceObserver::new();
    let record = prepared.run(&choice, 0, args.mission.seed, &mut observer)?;

    if let Some(path) = &args.trace {
        let scenario = prepared.scenario();
        let grid = prepared.world().grid();
        let trace = observer.into_trace();
        let value = serde_json::json!({
            "type": "trace",
            "scenario": scenario.name,
            "planner": record.planner,
            "seed": record.seed,
            "map": {
                "file": scenario.map,
                "width": indoorsim_core::Occupancy::width(grid),
                "height": indoorsim_core::Occupancy::height(grid),
            },
            "robot_radius": scenario.robot.radius,
            "start": [scenario.start.x, scenario.start.y],
            "goal": [scenario.goal.x, scenario.goal.y],
            "goal_tolerance": scenario.goal_tolerance,
            "record": record,
            "poses": trace.poses,
            "routes": trace.routes,
            "sensing": trace.sensing,
            "outcome": trace.outcome,
        });
        write_atomically(path, &(serde_json::to_string(&value)? + "\n"))?;
    }

    let mut stdout = std::io::stdout().lock();
    if args.json {
        writeln!(stdout, "{}", meta_line(&[&prepared], args.mission.seed, 1)?)?;
        writeln!(stdout, "{}", run_line(&record)?)?;
    } else {
        write_text(&mut stdout, &record)?;
    }
    stdout.flush()?;
    Ok(())
}

/// `key  value` lines, one per record field, in the record's key order.
fn write_text(out: &mut impl Write, record: &RunMetrics) -> anyhow::Result<()> {
    let value = serde_json::to_value(record)?;
    let width = RunMetrics::KEYS.iter().map(|k| k.len()).max().unwrap_or(0);
    for key in RunMetrics::KEYS {
        let text = match value.get(key) {
            Some(serde_json::Value::String(s)) => s.clone(),
            Some(serde_json::Value::Null) | None => "–".into(),
            Some(serde_json::Value::Number(n)) => match n.as_f64() {
                Some(f) if !n.is_u64() && !n.is_i64() => format!("{f:.4}"),
                _ => n.to_string(),
            },
            Some(other) => other.to_string(),
        };
        writeln!(out, "{key:width$}  {text}")?;
    }
    Ok(())
}
