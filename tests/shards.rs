//! `bench --shard K/N` and `indoorsim merge` (SPEC §13): the merged shards are
//! exactly one unsharded run's output (time fields masked, as for the golden
//! file), and shards of different benchmarks are refused with the field named.

use std::path::Path;

use indoorsim_sim::exact_json::parse_exact;
use serde_json::Value;

use crate::util::{assert_bad_input, run, scratch, stderr, stdout};

const TIME_KEYS: [&str; 3] = ["planning_time_s", "map_update_time_s", "wall_time_s"];

/// Every line, numbers read exactly (so a one-ulp drift fails), with the
/// wall-clock fields masked.
fn masked(text: &str) -> Vec<Value> {
    text.lines()
        .map(|line| {
            let mut value = parse_exact(line).unwrap_or_else(|e| panic!("{line}: {e}"));
            for (key, v) in value.as_object_mut().unwrap().iter_mut() {
                if TIME_KEYS.contains(&key.as_str()) {
                    *v = Value::String("<masked>".into());
                }
            }
            value
        })
        .collect()
}

/// `bench` of A and B, the four planners, 30 runs, seed 5, on one thread,
/// plus `extra` arguments; its JSON Lines.
fn bench(extra: &[&str]) -> String {
    let mut args = vec!["bench", "--scenario", "A", "--scenario", "B", "--runs", "30", "--seed", "5"];
    args.extend(["--threads", "1", "--json"]);
    args.extend(extra);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    stdout(&out)
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn merged_shards_equal_one_unsharded_bench() {
    let dir = scratch("shards/merge");
    let shards: Vec<String> = (0..3).map(|k| bench(&["--shard", &format!("{k}/3")])).collect();
    let meta: Value = serde_json::from_str(shards[1].lines().next().unwrap()).unwrap();
    assert_eq!(meta["shard"]["index"], 1);
    assert_eq!(meta["shard"]["count"], 3);
    assert_eq!(meta["shard"]["runs"], 30);
    assert_eq!(meta["shard"]["planners"].as_array().unwrap().len(), 4);
    for (k, text) in shards.iter().enumerate() {
        let runs = masked(text).into_iter().filter(|l| l["type"] == "run").collect::<Vec<_>>();
        assert_eq!(runs.len(), 2 * 4 * 10);
        assert!(runs.iter().all(|r| r["run_index"].as_u64().unwrap() % 3 == k as u64));
    }
    // Given in another order: merge puts the runs back in bench order.
    let files: Vec<String> = [2, 0, 1].iter().map(|&k| write(&dir, &format!("shard{k}.jsonl"), &shards[k])).collect();
    let mut args = vec!["merge"];
    args.extend(files.iter().map(String::as_str));
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let whole = bench(&[]);
    assert_eq!(masked(&stdout(&out)), masked(&whole));
    // -o writes the same text.
    let merged = dir.join("merged.jsonl");
    args.extend(["-o", merged.to_str().unwrap()]);
    assert_eq!(run(&args).status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), stdout(&out));
}

#[test]
fn shards_of_different_benchmarks_are_refused() {
    let dir = scratch("shards/refuse");
    let shard = |name: &str, args: &[&str]| {
        let mut all = vec!["bench", "--scenario", "B", "--planner", "rrt", "--json"];
        all.extend(args);
        if !args.contains(&"--runs") {
            all.extend(["--runs", "4"]);
        }
        let out = run(&all);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        write(&dir, name, &stdout(&out))
    };
    let zero = shard("zero.jsonl", &["--shard", "0/2"]);
    let one = shard("one.jsonl", &["--shard", "1/2"]);
    let other_seed = shard("seed.jsonl", &["--shard", "1/2", "--seed", "3"]);
    let other_runs = shard("runs.jsonl", &["--shard", "1/2", "--runs", "5"]);
    let other_params = shard("params.jsonl", &["--shard", "1/2", "--param", "rrt.goal_bias=0.1"]);
    let other_count = shard("count.jsonl", &["--shard", "1/3"]);
    let plain = shard("plain.jsonl", &[]);
    assert_bad_input(&["merge", &zero, &other_seed], "meta field base_seed differs");
    assert_bad_input(&["merge", &zero, &other_runs], "meta field shard.runs differs");
    assert_bad_input(&["merge", &zero, &other_params], "meta field shard.planners differs");
    assert_bad_input(&["merge", &zero, &other_count], "meta field shard.count differs");
    assert_bad_input(&["merge", &zero, &zero], "shard 0/2 is also in");
    assert_bad_input(&["merge", &one], "shard 0/2 is missing");
    assert_bad_input(&["merge", &plain], "not a shard");
    let text = std::fs::read_to_string(&one).unwrap().replace("\"version\":\"", "\"version\":\"9");
    let edited = write(&dir, "version.jsonl", &text);
    assert_bad_input(&["merge", &zero, &edited], "meta field version differs");
    let text = std::fs::read_to_string(&one).unwrap();
    let cut: String = text.lines().take(2).map(|l| format!("{l}\n")).collect();
    let cut = write(&dir, "cut.jsonl", &cut);
    assert_bad_input(&["merge", &zero, &cut], "is missing (a cancelled shard?)");
    assert_bad_input(&["merge", &zero, &one, "-o", dir.join("x.jsonl").to_str().unwrap(), "extra"], "extra");
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "2", "--shard", "2/2"], "shard 2/2: expected K/N");
    assert_bad_input(&["bench", "--scenario", "B", "--runs", "2", "--shard", "x"], "shard x: expected K/N");
    assert_eq!(run(&["merge", &zero, &one]).status.code(), Some(0));
}
