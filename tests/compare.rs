//! `indoorsim compare` end to end: the table and the JSON Lines of `bench
//! --json` results (checked against docs/json-schema.md), baseline, metric
//! and seed flags, and bad input as one clear line with exit 2.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use serde_json::Value;

use crate::cli::check_record;
use crate::util::{assert_bad_input, run, scratch, stderr, stdout};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `bench --json` of rrt and rrt-connect on scenario B, 20 runs each, once.
fn results() -> &'static Path {
    static RESULTS: OnceLock<PathBuf> = OnceLock::new();
    RESULTS.get_or_init(|| {
        let out = scratch("compare/results").join("bench.jsonl");
        let args = ["bench", "--scenario", "B", "--runs", "20", "--planner", "rrt,rrt-connect", "--seed", "1"];
        let result = run(&[&args[..], &["--json", "--out", path(&out)]].concat());
        assert_eq!(result.status.code(), Some(0), "stderr {}", stderr(&result));
        out
    })
}

/// The JSON lines of `compare RESULTS --json` plus `extra` flags.
fn compare_json(extra: &[&str]) -> Vec<Value> {
    let out = run(&[&["compare", path(results()), "--json"][..], extra].concat());
    assert_eq!(out.status.code(), Some(0), "stderr {}", stderr(&out));
    stdout(&out).lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}"))).collect()
}

/// The run lines of the results, edited by `edit`, written to `name` in a scratch directory.
fn edited_results(name: &str, edit: impl Fn(&mut Value)) -> PathBuf {
    let text = std::fs::read_to_string(results()).unwrap();
    let mut lines = String::new();
    for line in text.lines() {
        let mut value: Value = serde_json::from_str(line).unwrap();
        if value["type"] == "run" {
            edit(&mut value);
            lines.push_str(&value.to_string());
            lines.push('\n');
        }
    }
    let file = scratch(&format!("compare/{name}")).join("results.jsonl");
    std::fs::write(&file, lines).unwrap();
    file
}

#[test]
fn compare_json_is_a_meta_line_then_comparisons_by_the_schema() {
    let lines = compare_json(&[]);
    assert_eq!(lines[0]["type"], "meta");
    assert_eq!(lines[0]["inputs"], serde_json::json!([path(results())]));
    assert_eq!(lines[0]["base_seed"], 0);
    lines.iter().for_each(check_record);
    let comparisons = &lines[1..];
    let metrics: Vec<&str> = comparisons.iter().map(|c| c["metric"].as_str().unwrap()).collect();
    assert_eq!(metrics, ["success", "plans", "control_points", "distance_ratio", "planning_time_s"]);
    for c in comparisons {
        assert_eq!((c["scenario"].as_str(), c["baseline"].as_str()), (Some("B"), Some("rrt")));
        assert_eq!(c["planner"], "rrt-connect");
        let counts = ["positive", "negative", "zeros"].map(|k| c[k].as_u64().unwrap());
        assert_eq!(counts.iter().sum::<u64>(), c["n"].as_u64().unwrap(), "{c}");
    }
    assert_eq!((comparisons[0]["test"].as_str(), comparisons[0]["n"].as_u64()), (Some("mcnemar"), Some(20)));
    let ratio = &comparisons[3];
    assert_eq!(ratio["test"], "wilcoxon");
    let [low, high] = [0, 1].map(|i| ratio["ci95"][i].as_f64().unwrap());
    let difference = ratio["difference"].as_f64().unwrap();
    assert!(low <= difference && difference <= high, "{ratio}");
}

#[test]
fn compare_flags_pick_baseline_metrics_and_seed() {
    let default = compare_json(&["--metric", "distance_ratio"]);
    let flipped = compare_json(&["--baseline", "rrt-connect", "--metric", "distance_ratio"]);
    assert_eq!((flipped[1]["baseline"].as_str(), flipped[1]["planner"].as_str()), (Some("rrt-connect"), Some("rrt")));
    assert_eq!(flipped[1]["p_value"], default[1]["p_value"], "the test is symmetric");
    assert_eq!(flipped[1]["difference"].as_f64(), default[1]["difference"].as_f64().map(|d| -d));
    let reseeded = compare_json(&["--metric", "distance_ratio", "--seed", "9"]);
    assert_eq!(reseeded[0]["base_seed"], 9);
    assert_eq!(reseeded[1]["p_value"], default[1]["p_value"]);
    let again = compare_json(&["--metric", "distance_ratio", "--seed", "9"]);
    assert_eq!(again[1], reseeded[1], "the bootstrap is seeded");
    let two = compare_json(&["--metric", "mission_time_s", "--metric", "success", "--metric", "mission_time_s"]);
    let metrics: Vec<&str> = two[1..].iter().map(|c| c["metric"].as_str().unwrap()).collect();
    assert_eq!(metrics, ["mission_time_s", "success"], "a repeated metric counts once");
}

#[test]
fn compare_table_shows_every_comparison_and_the_legend() {
    let out = run(&["compare", path(results())]);
    assert_eq!(out.status.code(), Some(0), "stderr {}", stderr(&out));
    let text = stdout(&out);
    let header = text.lines().next().unwrap();
    for column in ["scenario", "metric", "planner vs baseline", "n", "difference [95 % CI]", "effect", "p", "Holm p"] {
        assert!(header.contains(column), "{header}");
    }
    let rows: Vec<&str> = text.lines().skip(2).take_while(|l| !l.is_empty()).collect();
    assert_eq!(rows.len(), 5, "{text}");
    for (row, metric) in rows.iter().zip(["success", "plans", "control_points", "distance_ratio", "planning_time_s"]) {
        assert!(row.starts_with('B') && row.contains(metric) && row.contains("rrt-connect vs rrt"), "{row}");
        assert!(row.contains(" 20 "), "20 pairs: {row}");
    }
    assert!(text.contains("Holm p: adjusted over all 5 comparisons"), "{text}");
}

#[test]
fn compare_bad_input_is_one_line_and_exit_2() {
    let file = path(results());
    assert_bad_input(&["compare", "/nonexistent/results.jsonl"], "/nonexistent/results.jsonl");
    assert_bad_input(&["compare", file, "--baseline", "bit-star"], "baseline \"bit-star\" is not a planner");
    assert_bad_input(&["compare", file, "--metric", "seed"], "unknown metric \"seed\" (choices: success, plans");
    assert_bad_input(&["compare", file, file], "run_index 0 appears twice");
    let meta_only = scratch("compare/meta").join("meta.jsonl");
    std::fs::write(&meta_only, "{\"type\":\"meta\"}\n").unwrap();
    assert_bad_input(&["compare", path(&meta_only)], "no run records");
    let apart = edited_results("apart", |run| {
        if run["planner"] == "rrt-connect" {
            run["scenario"] = "C".into();
        }
    });
    assert_bad_input(&["compare", path(&apart)], "planner rrt-connect has no run paired with baseline rrt");
    let alone = edited_results("alone", |run| run["planner"] = "rrt".into());
    assert_bad_input(&["compare", path(&alone)], "only one planner in the records (rrt)");
    let reseeded = edited_results("seeds", |run| {
        if run["planner"] == "rrt-connect" {
            run["seed"] = 7.into();
        }
    });
    assert_bad_input(&["compare", path(&reseeded)], "benchmarks with different base seeds do not pair");
}
