//! Reading the `run` records of `bench --json` output (JSON Lines,
//! `docs/json-schema.md`). Other record types (`meta`, `summary`) are
//! skipped: the charts summarise the runs themselves.

use std::path::Path;

use indoorsim_core::input::{MAX_RECORDS_BYTES, read_text_file};

use super::PlotError;
use crate::metrics::RunMetrics;

/// The `run` records of the JSON Lines `text`; `file` names the source in
/// errors. Blank lines are skipped.
///
/// ```
/// use indoorsim_sim::plot::parse_runs;
/// let record = serde_json::to_value(indoorsim_sim::RunMetrics::new("A", "rrt", 0, 1)).unwrap();
/// let mut line = serde_json::json!({"type": "run"});
/// line.as_object_mut().unwrap().extend(record.as_object().unwrap().clone());
/// let text = format!("{{\"type\":\"meta\"}}\n{line}\n");
/// assert_eq!(parse_runs(&text, "x.jsonl").unwrap().len(), 1);
/// assert!(parse_runs("{\"type\":\"meta\"}\n", "x.jsonl").unwrap_err().to_string().contains("no run records"));
/// ```
pub fn parse_runs(text: &str, file: &str) -> Result<Vec<RunMetrics>, PlotError> {
    let mut runs = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let bad = |message: String| PlotError::BadLine { file: file.to_string(), line: i + 1, message };
        let value: serde_json::Value = serde_json::from_str(line).map_err(|err| bad(err.to_string()))?;
        let kind =
            value.get("type").and_then(serde_json::Value::as_str).ok_or_else(|| bad("no \"type\" field".into()))?;
        if kind == "run" {
            let record: RunMetrics = serde_json::from_value(value).map_err(|err| bad(format!("run record: {err}")))?;
            runs.push(record);
        }
    }
    if runs.is_empty() {
        return Err(PlotError::NoRuns { file: file.to_string() });
    }
    Ok(runs)
}

/// [`parse_runs`] of the file at `path` (a regular file of at most
/// [`MAX_RECORDS_BYTES`], 1 GiB).
pub fn load_runs(path: &Path) -> Result<Vec<RunMetrics>, PlotError> {
    let file = path.display().to_string();
    let text = read_text_file(path, MAX_RECORDS_BYTES)
        .map_err(|err| PlotError::Read { file: file.clone(), message: err.to_string() })?;
    parse_runs(&text, &file)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_line(scenario: &str, planner: &str) -> String {
        let mut object = serde_json::Map::new();
        object.insert("type".into(), "run".into());
        if let serde_json::Value::Object(fields) =
            serde_json::to_value(RunMetrics::new(scenario, planner, 0, 1)).unwrap()
        {
            object.extend(fields);
        }
        serde_json::Value::Object(object).to_string()
    }

    #[test]
    fn errors_name_the_file_and_line() {
        let text = format!("{}\n\nnot json\n", run_line("A", "rrt"));
        let err = parse_runs(&text, "r.jsonl").unwrap_err();
        assert!(matches!(&err, PlotError::BadLine { line: 3, .. }), "{err}");
        assert!(err.to_string().starts_with("r.jsonl:3: "), "{err}");
        let err = parse_runs("{\"type\":\"run\",\"planner\":\"rrt\"}", "r.jsonl").unwrap_err();
        assert!(err.to_string().contains("r.jsonl:1: run record"), "{err}");
        let err = parse_runs("[1, 2]", "r.jsonl").unwrap_err();
        assert!(err.to_string().contains("\"type\""), "{err}");
        assert_eq!(parse_runs("\n", "r.jsonl").unwrap_err(), PlotError::NoRuns { file: "r.jsonl".into() });
        let err = load_runs(Path::new("/nonexistent/r.jsonl")).unwrap_err();
        assert!(err.to_string().starts_with("/nonexistent/r.jsonl: "), "{err}");
    }

    #[test]
    fn run_records_are_kept_in_order_and_others_skipped() {
        let text = format!(
            "{{\"type\":\"meta\"}}\n{}\n{}\n{{\"type\":\"summary\"}}\n",
            run_line("A", "rrt"),
            run_line("B", "rrt")
        );
        let runs = parse_runs(&text, "r.jsonl").unwrap();
        assert_eq!(runs.iter().map(|r| r.scenario.as_str()).collect::<Vec<_>>(), ["A", "B"]);
    }
}
