//! `indoorsim run`: one mission, its metrics, optionally a JSON trace.

use std::io::Write;

use indoorsim_sim::{Line, Meta, RunMetrics, trace_mission};

use super::shared::one_mission;
use crate::args::RunArgs;
use crate::output::write_atomically;

pub(crate) fn run(args: RunArgs) -> anyhow::Result<()> {
    let (mut prepared, choice) = one_mission(&args.mission, "run")?;
    prepared.set_path_metrics(args.path_metrics);
    let document = trace_mission(&prepared, &choice, args.mission.seed)?;
    if let Some(path) = &args.trace {
        write_atomically(path, &(document.to_json() + "\n"))?;
    }

    let record = &document.record;
    let mut stdout = std::io::stdout().lock();
    if args.json {
        let meta = Meta::for_scenarios([&prepared], args.mission.seed, 1);
        writeln!(stdout, "{}", Line::Meta(&meta).to_json())?;
        writeln!(stdout, "{}", Line::Run(record).to_json())?;
    } else {
        write_text(&mut stdout, record)?;
    }
    stdout.flush()?;
    Ok(())
}

/// `key  value` lines, one per record field, in the record's key order.
fn write_text(out: &mut impl Write, record: &RunMetrics) -> anyhow::Result<()> {
    let value = serde_json::to_value(record)?;
    let width = RunMetrics::KEYS.iter().map(|k| k.len()).max().unwrap_or(0);
    for key in RunMetrics::KEYS {
        if RunMetrics::PATH_KEYS.contains(&key) && value.get(key).is_none() {
            continue;
        }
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
