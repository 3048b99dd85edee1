//! The `indoorsim` binary end to end: exit codes, stderr lines, JSON Lines
//! against the documented schema (docs/json-schema.md), the golden bench
//! output, `run` reproducing a bench record, traces checked against the map.

use std::path::Path;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

use crate::util::{assert_bad_input, bin, repo, run, scratch, stderr, stdout};

/// Writes a binary PGM from rows of `.` (free) and `#` (occupied).
fn write_pgm(path: &Path, rows: &[&str]) {
    let (w, h) = (rows[0].len(), rows.len());
    let mut bytes = format!("P5\n{w} {h}\n255\n").into_bytes();
    for row in rows {
        bytes.extend(row.bytes().map(|c| if c == b'#' { 0u8 } else { 255u8 }));
    }
    std::fs::write(path, bytes).unwrap();
}

fn lines(text: &str) -> Vec<Value> {
    text.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}"))).collect()
}

// ---------------------------------------------------------------- schema

/// Field types as documented in docs/json-schema.md.
#[derive(Clone, Copy)]
enum T {
    Str,
    OptStr,
    UInt,
    Num,
    OptNum,
    OptStats,
    Obj,
    Arr,
    OptPoint,
    Bool,
}

fn record_fields(kind: &str) -> Vec<(&'static str, T, bool)> {
    // (name, type, required)
    use T::*;
    match kind {
        "meta" => vec![
            ("type", Str, true),
            ("version", Str, true),
            ("git_commit", OptStr, true),
            ("base_seed", UInt, true),
            ("threads", UInt, true),
            ("cpu", OptStr, true),
            ("scenarios", Arr, false),
            ("map", Obj, false),
            ("start", Arr, false),
            ("goal", Arr, false),
            ("radius", Num, false),
            ("repeats", UInt, false),
            ("inputs", Arr, false),
        ],
        "run" => vec![
            ("type", Str, true),
            ("scenario", Str, true),
            ("planner", Str, true),
            ("variant", Str, false),
            ("params", Obj, false),
            ("run_index", UInt, true),
            ("seed", UInt, true),
            ("status", Str, true),
            ("plans", UInt, true),
            ("control_points", UInt, true),
            ("distance_ratio", Num, true),
            ("planning_time_s", Num, true),
            ("collisions", UInt, true),
            ("collision_with", OptStr, true),
            ("distance", Num, true),
            ("optimality_ratio", OptNum, true),
            ("mission_time_s", Num, true),
            ("rotation_rad", Num, true),
            ("tree_size", UInt, true),
            ("sensor_updates", UInt, true),
            ("map_update_time_s", Num, true),
            ("wall_time_s", Num, true),
            ("distance_m", OptNum, false),
            ("clearance_min", Num, false),
            ("clearance_mean", Num, false),
            ("path_irregularity", Num, false),
            ("stops", UInt, false),
            ("min_person_distance", OptNum, false),
            ("personal_space_time_s", Num, false),
            ("intimate_space_time_s", Num, false),
            ("min_time_to_collision_s", OptNum, false),
        ],
        "summary" => vec![
            ("type", Str, true),
            ("planner", Str, true),
            ("runs", UInt, true),
            ("success_rate", Num, true),
            ("scenario", Str, false),
            ("variant", Str, false),
            ("spl", Num, false),
        ],
        "plan" => vec![
            ("type", Str, true),
            ("run_index", UInt, true),
            ("seed", UInt, true),
            ("planner", Str, true),
            ("status", Str, true),
            ("error", OptStr, true),
            ("length", OptNum, true),
            ("time_s", Num, true),
            ("iterations", UInt, true),
            ("tree_size", OptNum, true),
            ("checks", OptNum, true),
            ("route", Arr, true),
        ],
        "comparison" => vec![
            ("type", Str, true),
            ("scenario", Str, true),
            ("metric", Str, true),
            ("test", Str, true),
            ("baseline", Str, true),
            ("planner", Str, true),
            ("n", UInt, true),
            ("positive", UInt, true),
            ("negative", UInt, true),
            ("zeros", UInt, true),
            ("baseline_value", OptNum, true),
            ("planner_value", OptNum, true),
            ("difference", OptNum, true),
            ("ci95", OptPoint, true),
            ("effect_size", OptNum, true),
            ("statistic", OptNum, true),
            ("method", Str, true),
            ("p_value", Num, true),
            ("p_holm", Num, true),
            ("significant", Bool, true),
        ],
        other => panic!("undocumented record type {other:?}"),
    }
}

const BENCH_SUMMARY_STATS: [&str; 22] = [
    "plans",
    "control_points",
    "distance_ratio",
    "planning_time_s",
    "collisions",
    "distance",
    "optimality_ratio",
    "mission_time_s",
    "rotation_rad",
    "tree_size",
    "sensor_updates",
    "map_update_time_s",
    "wall_time_s",
    "distance_m",
    "clearance_min",
    "clearance_mean",
    "path_irregularity",
    "stops",
    "min_person_distance",
    "personal_space_time_s",
    "intimate_space_time_s",
    "min_time_to_collision_s",
];
/// Summary statistics present only with their optional run keys.
const OPTIONAL_SUMMARY_STATS: [&str; 9] = [
    "distance_m",
    "clearance_min",
    "clearance_mean",
    "path_irregularity",
    "stops",
    "min_person_distance",
    "personal_space_time_s",
    "intimate_space_time_s",
    "min_time_to_collision_s",
];
const PLAN_SUMMARY_STATS: [&str; 5] = ["length", "time_s", "iterations", "tree_size", "checks"];

fn type_ok(value: &Value, t: T) -> bool {
    let stats_ok = |v: &Value| {
        v.as_object().is_some_and(|o| {
            o.len() == 5
                && ["mean", "median", "p90"].iter().all(|k| o.get(*k).is_some_and(Value::is_number))
                && ["std", "ci95"].iter().all(|k| o.get(*k).is_some_and(|x| x.is_number() || x.is_null()))
        })
    };
    match t {
        T::Str => value.is_string(),
        T::OptStr => value.is_string() || value.is_null(),
        T::UInt => value.is_u64(),
        T::Num => value.is_number(),
        T::OptNum => value.is_number() || value.is_null(),
        T::OptStats => value.is_null() || stats_ok(value),
        T::Obj => value.is_object(),
        T::Arr => value.is_array(),
        T::OptPoint => {
            value.is_null() || value.as_array().is_some_and(|a| a.len() == 2 && a.iter().all(Value::is_number))
        }
        T::Bool => value.is_boolean(),
    }
}

/// Checks one JSON Lines record against the documented fields: every
/// required field present with its type, no undocumented field.
pub(crate) fn check_record(line: &Value) {
    let object = line.as_object().unwrap_or_else(|| panic!("not an object: {line}"));
    let kind = object.get("type").and_then(Value::as_str).unwrap_or_else(|| panic!("no type: {line}"));
    let mut fields = record_fields(kind);
    if kind == "summary" {
        let names: &[&'static str] =
            if object.contains_key("scenario") { &BENCH_SUMMARY_STATS } else { &PLAN_SUMMARY_STATS };
        fields.extend(names.iter().map(|n| (*n, T::OptStats, !OPTIONAL_SUMMARY_STATS.contains(n))));
        if !object.contains_key("scenario") {
            assert!(object.len() == 4 + PLAN_SUMMARY_STATS.len(), "plan summary fields: {line}");
        }
    }
    for (name, t, required) in &fields {
        match object.get(*name) {
            Some(v) => assert!(type_ok(v, *t), "{kind}.{name} has the wrong type: {v}"),
            None => assert!(!required, "{kind} lacks {name}: {line}"),
        }
    }
    for key in object.keys() {
        assert!(fields.iter().any(|(n, _, _)| n == key), "{kind}.{key} is not documented: {line}");
    }
    if kind == "plan" {
        for p in object["route"].as_array().unwrap() {
            assert!(type_ok(p, T::OptPoint) && !p.is_null(), "route point {p}");
        }
        let status = object["status"].as_str().unwrap();
        assert!(status == "solved" || status == "failed");
    }
    if kind == "run" {
        let status = object["status"].as_str().unwrap();
        assert!(["reached", "planner_failed", "collision", "step_limit"].contains(&status));
    }
    if kind == "comparison" {
        let (test, method) = (object["test"].as_str().unwrap(), object["method"].as_str().unwrap());
        assert!(["wilcoxon", "mcnemar"].contains(&test), "{line}");
        assert!(["exact", "permutation", "normal", "binomial", "none"].contains(&method), "{line}");
        let (p, holm) = (object["p_value"].as_f64().unwrap(), object["p_holm"].as_f64().unwrap());
        assert!(0.0 <= p && p <= holm && holm <= 1.0, "{line}");
    }
}

/// First a meta line, then records, then summaries.
fn check_stream(text: &str, record_kind: &str) -> Vec<Value> {
    let records = lines(text);
    assert_eq!(records[0]["type"], "meta");
    let kinds: Vec<&str> = records.iter().map(|r| r["type"].as_str().unwrap()).collect();
    let first_summary = kinds.iter().position(|k| *k == "summary").unwrap_or(kinds.len());
    assert!(kinds[1..first_summary].iter().all(|k| *k == record_kind), "{kinds:?}");
    assert!(kinds[first_summary..].iter().all(|k| *k == "summary"), "{kinds:?}");
    records.iter().for_each(check_record);
    records
}

// ---------------------------------------------------------------- golden

const WALL_TIME_KEYS: [&str; 4] = ["planning_time_s", "map_update_time_s", "wall_time_s", "time_s"];

fn mask(mut value: Value) -> Value {
    if let Some(object) = value.as_object_mut() {
        for (key, v) in object.iter_mut() {
            let meta_key = ["cpu", "threads", "git_commit"].contains(&key.as_str());
            if WALL_TIME_KEYS.contains(&key.as_str()) || meta_key {
                *v = Value::String("<masked>".into());
            }
        }
    }
    value
}

#[test]
fn bench_json_matches_the_golden_file_and_the_schema() {
    let out =
        run(&["bench", "--scenario", "B", "--runs", "2", "--planner", "rrt,rrt-connect", "--seed", "7", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "run");
    assert_eq!(records.len(), 1 + 4 + 2);
    let masked: String = records.into_iter().map(|r| mask(r).to_string() + "\n").collect();
    let golden = repo("tests/data/golden/bench_b_seed7.jsonl");
    if std::env::var_os("INDOORSIM_UPDATE_GOLDEN").is_some() {
        std::fs::write(&golden, &masked).unwrap();
    }
    let expected = std::fs::read_to_string(&golden).expect("golden file (INDOORSIM_UPDATE_GOLDEN=1 writes it)");
    assert_eq!(masked, expected, "bench output drifted from {golden}");
}

#[test]
fn bench_path_metrics_follow_the_schema_and_spl_follows_its_definition() {
    let args = ["bench", "--scenario", "A", "--runs", "6", "--planner", "rrt,rrt-connect", "--seed", "3", "--json"];
    let plain = check_stream(&stdout(&run(&args)), "run");
    let out = run(&[&args[..], &["--path-metrics"]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "run");
    assert!(plain[1..13].iter().all(|r| r.get("clearance_min").is_none()), "path metrics are off by default");
    for (with, without) in records[1..13].iter().zip(&plain[1..13]) {
        let (min, mean) = (with["clearance_min"].as_f64().unwrap(), with["clearance_mean"].as_f64().unwrap());
        assert!((0.0..=mean).contains(&min), "{with}");
        let irregularity = with["rotation_rad"].as_f64().unwrap() / with["distance"].as_f64().unwrap();
        assert!((with["path_irregularity"].as_f64().unwrap() - irregularity).abs() < 1e-12);
        let mut masked = mask(with.clone());
        for key in ["clearance_min", "clearance_mean", "path_irregularity"] {
            masked.as_object_mut().unwrap().remove(key);
        }
        assert_eq!(masked, mask(without.clone()), "the flag changes no other field");
    }
    for summary in &records[13..] {
        let planner = summary["planner"].as_str().unwrap();
        let runs: Vec<&Value> = records[1..13].iter().filter(|r| r["planner"] == planner).collect();
        let spl: f64 = runs
            .iter()
            .filter(|r| r["status"] == "reached")
            .map(|r| 1.0 / r["optimality_ratio"].as_f64().unwrap().max(1.0))
            .sum::<f64>()
            / runs.len() as f64;
        assert!((summary["spl"].as_f64().unwrap() - spl).abs() < 1e-12, "{summary}");
        assert!(summary["clearance_mean"]["mean"].is_number(), "{summary}");
    }
    assert!(plain[13..].iter().all(|s| s.get("spl").is_none() && s.get("clearance_min").is_none()));
}

#[test]
fn bench_sweep_3x2_gives_six_labelled_variants_with_their_params() {
    let out = run(&[
        "bench",
        "--scenario",
        "B",
        "--runs",
        "2",
        "--planner",
        "rrt-star",
        "--json",
        "--param",
        "rrt-star.goal_bias=0.05,0.1,0.2",
        "--param",
        "rrt-star.refine_samples=0,200",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "run");
    assert_eq!(records.len(), 1 + 12 + 6);
    let mut labels = Vec::new();
    for record in &records[1..13] {
        assert_eq!(record["planner"], "rrt-star");
        let (bias, refine) = (&record["params"]["goal_bias"], &record["params"]["refine_samples"]);
        let label = format!("rrt-star[goal_bias={bias},refine_samples={refine}]");
        assert_eq!(record["variant"].as_str(), Some(label.as_str()), "{record}");
        assert!(record["params"].as_object().unwrap().len() >= 3, "the full effective set: {record}");
        if !labels.contains(&label) {
            labels.push(label);
        }
    }
    assert_eq!(labels.len(), 6, "{labels:?}");
    let summaries: Vec<&str> = records[13..].iter().map(|s| s["variant"].as_str().unwrap()).collect();
    assert_eq!(summaries, labels.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(records[13..].iter().all(|s| s["runs"] == 2));
    // Runs of one index share the seed across variants (a paired design).
    let seeds: Vec<&Value> = records[1..13].iter().filter(|r| r["run_index"] == 0).map(|r| &r["seed"]).collect();
    assert!(seeds.windows(2).all(|w| w[0] == w[1]));
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "1", "--param", "rrt.goal_bias=0.1,,0.2"], "empty value");
}

#[test]
fn bench_shortcut_variant_follows_the_schema_and_names_itself() {
    let out = run(&["bench", "--scenario", "B", "--planner", "rrt+shortcut", "--runs", "3", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "run");
    assert_eq!(records.len(), 1 + 3 + 1);
    for record in &records[1..] {
        assert_eq!(record["planner"], "rrt+shortcut", "{record}");
    }
    assert!(records[1..4].iter().all(|r| r["status"] == "reached"), "{records:?}");
    let shown = stdout(&run(&["planners", "--show", "rrt+shortcut"]));
    assert!(shown.starts_with("rrt+shortcut: ") && shown.contains("goal_bias"), "{shown}");
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "1", "--planner", "rrt-dynamic+shortcut"], "rrt+shortcut");
}

#[test]
fn run_with_a_bench_seed_reproduces_the_bench_record() {
    let out = run(&["bench", "--scenario", "B", "--runs", "2", "--planner", "rrt", "--seed", "3", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "run");
    let bench = records.iter().find(|r| r["type"] == "run" && r["run_index"] == 1).unwrap().clone();
    let seed = bench["seed"].as_u64().unwrap().to_string();
    let out = run(&["run", "--scenario", "B", "--planner", "rrt", "--seed", &seed, "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let run_records = check_stream(&stdout(&out), "run");
    assert_eq!(run_records.len(), 2);
    let mut single = run_records[1].clone();
    assert_eq!(single["run_index"], 0);
    let mut bench = bench;
    for key in WALL_TIME_KEYS.iter().chain(&["run_index"]) {
        bench.as_object_mut().unwrap().remove(*key);
        single.as_object_mut().unwrap().remove(*key);
    }
    assert_eq!(single, bench);
}

#[test]
fn plan_json_follows_the_schema_and_seeds() {
    let out = run(&[
        "plan",
        "--map",
        &repo("maps/scenario_b.png"),
        "--start",
        "490.5,40.5",
        "--goal",
        "770.5,235.5",
        "--planner",
        "rrt,rrt-connect",
        "--runs",
        "2",
        "--radius",
        "3",
        "--seed",
        "5",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "plan");
    assert_eq!(records.len(), 1 + 4 + 2);
    let plans: Vec<&Value> = records.iter().filter(|r| r["type"] == "plan").collect();
    // Run i uses run_seed(5, i), the same for every planner.
    assert_eq!(plans[0]["seed"], plans[2]["seed"]);
    assert_ne!(plans[0]["seed"], plans[1]["seed"]);
    for plan in plans {
        assert_eq!(plan["status"], "solved");
        let route = plan["route"].as_array().unwrap();
        assert_eq!(route[0], serde_json::json!([490.5, 40.5]));
        assert_eq!(route[route.len() - 1], serde_json::json!([770.5, 235.5]));
    }
}

#[test]
fn plan_repeats_report_the_same_queries_with_the_fastest_time() {
    let map = repo("maps/scenario_b.png");
    let plans = |repeats: &str| {
        let out = run(&[
            "plan",
            "--map",
            &map,
            "--start",
            "490.5,40.5",
            "--goal",
            "770.5,235.5",
            "--planner",
            "rrt-connect",
            "--runs",
            "3",
            "--seed",
            "2",
            "--repeats",
            repeats,
            "--json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        check_stream(&stdout(&out), "plan")
    };
    let (once, thrice) = (plans("1"), plans("3"));
    assert_eq!(once[0]["repeats"], 1);
    assert_eq!(thrice[0]["repeats"], 3);
    for (a, b) in once[1..4].iter().zip(&thrice[1..4]) {
        assert!(b["time_s"].as_f64().unwrap() > 0.0);
        let (mut a, mut b) = (a.clone(), b.clone());
        a.as_object_mut().unwrap().remove("time_s");
        b.as_object_mut().unwrap().remove("time_s");
        assert_eq!(a, b, "repeats must not change what is planned");
    }
}

#[test]
fn plan_that_exhausts_its_budget_is_a_result() {
    let dir = scratch("cli/plan_fail");
    let map = dir.join("walled.pgm");
    write_pgm(&map, &["..........#.........", "..........#.........", "..........#........."]);
    let map = map.display().to_string();
    let args =
        ["plan", "--map", &map, "--start", "1.5,1.5", "--goal", "18.5,1.5", "--param", "rrt.goal_bias=0.5", "--json"];
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "plan");
    assert_eq!(records[1]["status"], "failed");
    assert_eq!(records[1]["iterations"], 100_000);
    assert!(records[1]["error"].as_str().unwrap().contains("budget"));
    assert_eq!(records[2]["success_rate"], 0.0);
}

#[test]
fn run_trace_is_consistent_with_the_map() {
    let dir = scratch("cli/trace");
    let trace_path = dir.join("trace.json");
    let out = run(&[
        "run",
        "--scenario",
        "B",
        "--planner",
        "rrt-connect",
        "--seed",
        "4",
        "--trace",
        trace_path.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("status"));
    let trace: Value = serde_json::from_str(&std::fs::read_to_string(&trace_path).unwrap()).unwrap();
    assert_eq!(trace["type"], "trace");
    let image = image::open(repo("maps/scenario_b.png")).unwrap().to_luma8();
    let radius = trace["robot_radius"].as_f64().unwrap();
    let blocked = |x: f64, y: f64| {
        // Independent check: any dark pixel whose square lies within the radius.
        let (c0, c1) = ((x - radius).floor() as i64 - 1, (x + radius).floor() as i64 + 1);
        let (r0, r1) = ((y - radius).floor() as i64 - 1, (y + radius).floor() as i64 + 1);
        (r0..=r1).any(|r| {
            (c0..=c1).any(|c| {
                let dx = (c as f64 - x).max(x - (c + 1) as f64).max(0.0);
                let dy = (r as f64 - y).max(y - (r + 1) as f64).max(0.0);
                let inside = c >= 0 && r >= 0 && (c as u32) < image.width() && (r as u32) < image.height();
                dx * dx + dy * dy < radius * radius - 1e-9 && (!inside || image.get_pixel(c as u32, r as u32)[0] < 128)
            })
        })
    };
    let poses = trace["poses"].as_array().unwrap();
    assert!(poses.len() >= 2);
    let mut distance = 0.0;
    for w in poses.windows(2) {
        let (a, b) = (
            (w[0]["x"].as_f64().unwrap(), w[0]["y"].as_f64().unwrap()),
            (w[1]["x"].as_f64().unwrap(), w[1]["y"].as_f64().unwrap()),
        );
        assert!(w[1]["t_s"].as_f64() >= w[0]["t_s"].as_f64());
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        distance += len;
        let steps = (len / 0.2).ceil().max(1.0) as usize;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            assert!(!blocked(x, y), "trajectory touches a wall at ({x}, {y})");
        }
    }
    let record = &trace["record"];
    assert!((distance - record["distance"].as_f64().unwrap()).abs() < 1e-6);
    assert_eq!(trace["outcome"]["status"], record["status"]);
    assert_eq!(trace["routes"].as_array().unwrap().len() as u64, record["plans"].as_u64().unwrap());
    assert_eq!(trace["sensing"].as_array().unwrap().len() as u64, record["sensor_updates"].as_u64().unwrap());
}

/// Writes `map.pgm` from `rows` and `scenario.toml` (start (5.5, 15.5), goal
/// (35.5, 15.5), then `extra`) into a scratch directory named `name`;
/// returns the scenario's path.
fn scenario_file(name: &str, rows: &[&str], extra: &str) -> String {
    let dir = scratch(&format!("cli/{name}"));
    write_pgm(&dir.join("map.pgm"), rows);
    let toml = format!("map = \"map.pgm\"\nstart = [5.5, 15.5]\ngoal = [35.5, 15.5]\n{extra}");
    std::fs::write(dir.join("scenario.toml"), toml).unwrap();
    dir.join("scenario.toml").display().to_string()
}

/// `indoorsim run` of `scenario` with RRT, seed 1, JSON output.
fn run_rrt(scenario: &str) -> Output {
    run(&["run", "--scenario", scenario, "--planner", "rrt", "--seed", "1", "--json"])
}

#[test]
fn unreachable_goal_in_run_is_planner_failed_with_exit_0() {
    let rows = ["..............................#........."; 30];
    let scenario = scenario_file("unreachable", &rows, "[robot]\nradius = 0.5\n[planner]\nmax_samples = 2000\n");
    let out = run_rrt(&scenario);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let records = check_stream(&stdout(&out), "run");
    assert_eq!(records[1]["status"], "planner_failed");
}

#[test]
fn static_point_robot_scenario_warns_on_stderr_and_still_runs() {
    let rows = ["........................................"; 30];
    let out = run_rrt(&scenario_file("point-robot", &rows, "[robot]\nradius = 0.0\n"));
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).contains("robot.radius = 0"), "{}", stderr(&out));
    assert_eq!(check_stream(&stdout(&out), "run")[1]["status"], "reached");
    let out = run_rrt(&scenario_file("disc-robot", &rows, "[robot]\nradius = 1.0\n"));
    assert!(!stderr(&out).contains("robot.radius"), "{}", stderr(&out));
}

// ---------------------------------------------------------------- bad input

#[test]
fn unknown_names_are_bad_input() {
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "2", "--planner", "nope"], "nope");
    assert_bad_input(&["bench", "--scenario", "Z", "--runs", "2"], "Z");
    assert_bad_input(&["run", "--scenario", "B", "--planner", "nope"], "nope");
    assert_bad_input(&["planners", "--show", "nope"], "nope");
    assert_bad_input(&["scenarios", "--show", "nope"], "nope");
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "2", "--planner", "rrt", "--param", "rrt.nope=1"], "nope");
    assert_bad_input(&["run", "--scenario", "B", "--param", "rrt.goal_bias=7"], "goal_bias");
}

#[test]
fn bad_flag_values_are_bad_input() {
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "0"], "--runs");
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "-3"], "-3");
    assert_bad_input(&["bench", "--scenario", "B", "--seed", "abc"], "abc");
    assert_bad_input(&["run", "--scenario", "B", "--seed", "abc"], "abc");
    let map = repo("maps/scenario_b.png");
    assert_bad_input(&["plan", "--map", &map, "--start", "1,1", "--goal", "2,2", "--runs", "0"], "--runs");
    assert_bad_input(&["plan", "--map", &map, "--start", "1,1", "--goal", "2,2", "--repeats", "0"], "--repeats");
    assert_bad_input(&["plan", "--map", &map, "--start", "nan,40", "--goal", "770.5,235.5"], "--start");
    assert_bad_input(&["plan", "--map", &map, "--start", "490.5,40.5", "--goal", "770.5,inf"], "--goal");
    assert_bad_input(&["plan", "--map", &map, "--start", "490.5", "--goal", "770.5,235.5"], "--start");
    assert_bad_input(
        &["plan", "--map", &map, "--start", "490.5,40.5", "--goal", "770.5,235.5", "--radius", "nan"],
        "radius",
    );
}

#[test]
fn bad_maps_are_bad_input() {
    let dir = scratch("cli/bad_maps");
    let plan = |map: &Path| {
        let map = map.display().to_string();
        assert_bad_input(&["plan", "--map", &map, "--start", "1,1", "--goal", "2,2"], &map);
        assert_bad_input(&["map", "info", &map], &map);
    };
    plan(&dir.join("missing.png"));
    let text = dir.join("text.png");
    std::fs::write(&text, "this is not a png\n").unwrap();
    plan(&text);
    let empty = dir.join("empty.png");
    std::fs::write(&empty, "").unwrap();
    plan(&empty);
    let png = std::fs::read(repo("maps/scenario_b.png")).unwrap();
    let truncated = dir.join("truncated.png");
    std::fs::write(&truncated, &png[..png.len() / 2]).unwrap();
    plan(&truncated);
}

#[test]
fn bad_placements_are_bad_input() {
    let map = repo("maps/scenario_b.png");
    // (0.5, 0.5) is inside the outer wall of the floor plan.
    assert_bad_input(&["plan", "--map", &map, "--start", "0.5,0.5", "--goal", "770.5,235.5"], "start");
    assert_bad_input(&["plan", "--map", &map, "--start", "490.5,40.5", "--goal", "900,235"], "outside");
    assert_bad_input(&["plan", "--map", &map, "--start", "490.5,40.5", "--goal", "770.5,-1"], "outside");
}

#[test]
fn bad_scenarios_are_bad_input() {
    let dir = scratch("cli/bad_scenarios");
    let map = repo("maps/scenario_b.png");
    let write = |name: &str, body: &str| {
        let path = dir.join(name);
        std::fs::write(&path, format!("map = {map:?}\nstart = [490.5, 40.5]\ngoal = [770.5, 235.5]\n{body}")).unwrap();
        path.display().to_string()
    };
    let negative = write("negative.toml", "[robot]\nradius = -1.0\n");
    assert_bad_input(&["run", "--scenario", &negative], "radius");
    assert_bad_input(&["bench", "--scenario", &negative, "--runs", "2"], "radius");
    let nan_speed = write("nan.toml", "[robot]\nspeed = nan\n");
    assert_bad_input(&["run", "--scenario", &nan_speed], "speed");
    let walled = dir.join("walled.toml");
    std::fs::write(&walled, format!("map = {map:?}\nstart = [0.5, 0.5]\ngoal = [770.5, 235.5]\n")).unwrap();
    assert_bad_input(&["run", "--scenario", walled.to_str().unwrap()], "start");
    let malformed = dir.join("malformed.toml");
    std::fs::write(&malformed, "map = \nstart = [").unwrap();
    assert_bad_input(&["run", "--scenario", malformed.to_str().unwrap()], "malformed.toml");
}

#[test]
fn closed_stdout_pipe_exits_quietly() {
    let mut child = bin()
        .args(["bench", "--scenario", "B", "--runs", "2", "--planner", "rrt", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {err}");
    assert!(!err.contains("error") && !err.contains("panicked"), "stderr: {err}");
}

// ---------------------------------------------------------------- listings and maps

#[test]
fn planners_and_scenarios_list_and_show() {
    let out = run(&["planners"]);
    assert_eq!(out.status.code(), Some(0));
    for name in ["rrt", "rrt-star", "rrt-connect", "rrt-dynamic", "rrt+shortcut", "rrt-connect+shortcut"] {
        assert!(stdout(&out).lines().any(|l| l.starts_with(name)), "{name} missing");
    }
    assert!(!stdout(&out).contains("rrt-dynamic+shortcut"), "rrt-dynamic has no shortcut variant");
    let out = stdout(&run(&["planners", "--show", "rrt-star"]));
    for needle in ["refine_samples", "1000", "samples", "goal_bias", "0.05", "[0, 1]"] {
        assert!(out.contains(needle), "planners --show lacks {needle}: {out}");
    }
    let out = stdout(&run(&["planners", "--show", "bit-star"]));
    for needle in ["refine_samples", "5000", "rewire_factor", "Batch Informed Trees"] {
        assert!(out.contains(needle), "planners --show bit-star lacks {needle}: {out}");
    }
    assert!(!out.contains("goal_bias"), "BIT* has no goal bias: {out}");
    let out = stdout(&run(&["scenarios"]));
    assert!(out.lines().any(|l| l.starts_with("B ") && l.contains("static")));
    assert!(out.lines().any(|l| l.starts_with("corridor-people") && l.contains("moving obstacles")));
    let shown = run(&["scenarios", "--show", "B"]);
    assert_eq!(shown.status.code(), Some(0));
    for needle in ["start = [490.5, 40.5]", "radius", "max_samples", "sense_every"] {
        assert!(stdout(&shown).contains(needle), "scenarios --show B lacks {needle}");
    }
}

#[test]
fn map_info_and_convert() {
    let out = run(&["map", "info", &repo("maps/scenario_b.png"), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let info: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    assert_eq!((info["width"].as_u64(), info["height"].as_u64()), (Some(800), Some(600)));
    let total = info["occupied"].as_u64().unwrap() + info["free"].as_u64().unwrap() + info["unknown"].as_u64().unwrap();
    assert_eq!(total, 800 * 600);

    let yaml = repo("tests/data/real/nav2_tb3_sandbox/tb3_sandbox.yaml");
    let out = run(&["map", "info", &yaml, "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let info: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    assert!(info["resolution"].as_f64().unwrap() > 0.0);
    assert!(info["unknown"].as_u64().unwrap() > 0, "a ROS map has unknown cells");

    let dir = scratch("cli/convert");
    let pgm = dir.join("arena.pgm");
    let out = run(&["map", "convert", &yaml, pgm.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let image = image::open(&pgm).unwrap().to_luma8();
    assert_eq!(u64::from(image.width()), info["width"].as_u64().unwrap());
    let white = image.pixels().filter(|p| p[0] == 255).count() as u64;
    let black = image.pixels().filter(|p| p[0] == 0).count() as u64;
    assert_eq!(white, info["free"].as_u64().unwrap(), "white = free");
    assert_eq!(
        black,
        info["occupied"].as_u64().unwrap() + info["unknown"].as_u64().unwrap(),
        "black = blocked incl. unknown"
    );
    assert!(std::fs::read(&pgm).unwrap().starts_with(b"P5"));

    let png = dir.join("arena.png");
    let out = run(&["map", "convert", pgm.to_str().unwrap(), png.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(image::open(&png).unwrap().to_luma8(), image);

    // A failed conversion leaves no file behind.
    let nowhere = dir.join("no_such_dir").join("x.png");
    let out = run(&["map", "convert", pgm.to_str().unwrap(), nowhere.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!nowhere.exists());
    assert_bad_input(&["map", "convert", pgm.to_str().unwrap(), dir.join("x.jpg").to_str().unwrap()], "--format");
    assert!(!dir.join("x.jpg").exists());
}

#[test]
fn ctrl_c_stops_a_bench_whose_streamed_records_stand() {
    let dir = scratch("cli/ctrl_c");
    let out_file = dir.join("bench.jsonl");
    let mut child = bin()
        .args(["bench", "--scenario", "B", "--runs", "100000", "--json", "--out", out_file.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The meta line comes after the handler is installed, however loaded the
    // machine; then let a few missions run and interrupt.
    let mut records = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut text = String::new();
    std::io::BufRead::read_line(&mut records, &mut text).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(300));
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(status.success());
    std::io::Read::read_to_string(&mut records, &mut text).unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {err}");
    assert!(err.contains("interrupted"), "stderr: {err}");
    // The records streamed before the interrupt stand: whole lines, the meta
    // line first, then the first runs in order, no summaries.
    let lines: Vec<serde_json::Value> =
        text.lines().map(|l| serde_json::from_str(l).expect("whole JSON lines")).collect();
    assert_eq!(lines.first().map(|l| l["type"].clone()), Some("meta".into()), "stderr: {err}");
    let runs: Vec<u64> = lines[1..].iter().map(|l| l["run_index"].as_u64().expect("run records only")).collect();
    assert_eq!(runs, (0..runs.len() as u64).collect::<Vec<_>>(), "a prefix of the runs");
    assert!(!out_file.exists(), "no partial --out file");
}

#[test]
fn bench_table_shows_metres_beside_cells_on_a_ros_map() {
    let house = repo("maps/real_small_house.toml");
    let out = run(&["bench", "--scenario", &house, "--runs", "1", "--planner", "rrt"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let table = stdout(&out);
    assert!(table.contains("distance (cells)") && table.contains(" m)"), "{table}");
    let plain = run(&["bench", "--scenario", "B", "--runs", "1", "--planner", "rrt"]);
    assert!(!stdout(&plain).contains(" m)"), "B's map has no resolution");
}

#[test]
fn meta_line_names_the_git_commit_when_built_from_a_checkout() {
    if !Path::new(env!("CARGO_MANIFEST_DIR")).join(".git").exists() {
        return; // a source tarball: the commit is unknown and stays null
    }
    let out = run(&["bench", "--scenario", "B", "--runs", "1", "--planner", "rrt", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let meta = &lines(&stdout(&out))[0];
    let commit = meta["git_commit"].as_str().expect("git_commit is a string in a checkout");
    assert!(commit.len() == 40 && commit.chars().all(|c| c.is_ascii_hexdigit()), "{commit}");
}

#[test]
fn bench_refuses_two_scenarios_with_the_same_name() {
    assert_bad_input(&["bench", "--scenario", "B", "--scenario", "B", "--runs", "1"], "two scenarios are named \"B\"");
}

#[test]
fn bench_meta_threads_is_the_pool_that_ran() {
    let out = bin()
        .env("RAYON_NUM_THREADS", "1")
        .args(["bench", "--scenario", "B", "--runs", "1", "--planner", "rrt", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let meta: Value = serde_json::from_str(stdout(&out).lines().next().unwrap()).unwrap();
    assert_eq!(meta["threads"], 1);
    let out = run(&["bench", "--scenario", "B", "--runs", "1", "--planner", "rrt", "--threads", "3", "--json"]);
    let meta: Value = serde_json::from_str(stdout(&out).lines().next().unwrap()).unwrap();
    assert_eq!(meta["threads"], 3);
}

#[test]
fn plot_metric_names_are_record_keys() {
    assert_bad_input(&["plot", "x.jsonl", "-o", "x.png", "--metric", "seed"], "seed");
}

#[test]
fn run_counts_beyond_what_a_call_can_hold_are_bad_input_at_once() {
    // A streamed bench takes up to 1e9 runs (its records are not kept); the
    // calls that keep every record (`plan`, `bench --report`) take 1e5.
    assert_bad_input(
        &["bench", "--scenario", "B", "--runs", "1000000001"],
        "runs 1000000001: must be between 1 and 1000000000",
    );
    assert_bad_input(
        &["bench", "--scenario", "B", "--runs", "100001", "--report", "r.html"],
        "--report: runs 100001: must be between 1 and 100000",
    );
    assert_bad_input(
        &["plan", "--map", &repo("maps/scenario_b.png"), "--start", "1,1", "--goal", "2,2", "--runs", "100001"],
        "runs 100001",
    );
}

/// SPEC §13: `--preset realistic` fills what a scenario leaves unset, on
/// every command that loads one; explicit keys keep their values.
#[test]
fn preset_realistic_fills_unset_keys_on_show_run_and_bench() {
    let shown = stdout(&run(&["scenarios", "--show", "B", "--preset", "realistic"]));
    let needles = [
        "preset = \"realistic\"",
        "rate_hz = 10.0",
        "range_sigma = 0.5",
        "dropout = 0.01",
        "model = \"log_odds\"",
        "turn_sigma = 0.02",
        "travel_sigma = 0.02",
        "heading_drift = 0.001",
    ];
    for needle in needles {
        assert!(shown.contains(needle), "scenarios --show B --preset realistic lacks {needle}:\n{shown}");
    }
    assert!(!stdout(&run(&["scenarios", "--show", "B"])).contains("preset"), "the seed mode shows no preset");

    let file = crate::util::scratch("preset").join("own.toml");
    let text = format!(
        "map = {:?}\nstart = [490.5, 40.5]\ngoal = [770.5, 200.5]\npreset = \"realistic\"\n[robot]\nradius = 3.0\n\
         [sensor]\nrate_hz = 4.0\n",
        repo("maps/scenario_b.png")
    );
    std::fs::write(&file, text).unwrap();
    let own = stdout(&run(&["scenarios", "--show", file.to_str().unwrap()]));
    assert!(own.contains("rate_hz = 4.0") && own.contains("range_sigma = 0.5"), "{own}");
    let imposed = stdout(&run(&["scenarios", "--show", file.to_str().unwrap(), "--preset", "seed"]));
    assert!(imposed.contains("rate_hz = 4.0") && imposed.contains("range_sigma = 0.0"), "{imposed}");

    let bench = run(&[
        "bench",
        "--scenario",
        "B",
        "--runs",
        "2",
        "--planner",
        "rrt-connect",
        "--preset",
        "realistic",
        "--json",
    ]);
    assert_eq!(bench.status.code(), Some(0), "{}", stderr(&bench));
    let records = lines(&stdout(&bench));
    let runs: Vec<&Value> = records.iter().filter(|r| r["type"] == "run").collect();
    assert_eq!(runs.len(), 2);
    assert!(runs.iter().all(|r| r["stops"].is_u64()), "sensing while moving reports stops: {runs:?}");
    let seed = runs[1]["seed"].as_u64().unwrap().to_string();
    let one = run(&[
        "run",
        "--scenario",
        "B",
        "--planner",
        "rrt-connect",
        "--preset",
        "realistic",
        "--seed",
        &seed,
        "--json",
    ]);
    assert_eq!(one.status.code(), Some(0), "{}", stderr(&one));
    let (mut single, mut from_bench) = (lines(&stdout(&one))[1].clone(), runs[1].clone());
    for key in WALL_TIME_KEYS.iter().chain(&["run_index"]) {
        single.as_object_mut().unwrap().remove(*key);
        from_bench.as_object_mut().unwrap().remove(*key);
    }
    assert_eq!(single, from_bench, "run reproduces the bench's run 1 under the same preset");
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "2", "--preset", "noisy"], "--preset");
}
