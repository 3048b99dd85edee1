//! Helpers every area of the integration tests shares: the binary, its
//! output as text, scratch directories and the bad-input contract (SPEC §10).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `indoorsim` binary under test.
pub(crate) fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_indoorsim"))
}

/// Runs the binary with `args` and waits for it.
pub(crate) fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

/// Standard output as UTF-8.
pub(crate) fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).expect("utf-8 stdout")
}

/// Standard error as UTF-8.
pub(crate) fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).expect("utf-8 stderr")
}

/// `path` (relative to the repository root) as an absolute path string.
pub(crate) fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path).display().to_string()
}

/// A fresh, empty scratch directory `name` (a relative path, e.g.
/// `"render/bad"`) under Cargo's temporary directory for integration tests.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Exit 2, nothing on stdout, one line on stderr that contains `needle`
/// (clap's own usage errors may take several), no panic.
#[track_caller]
pub(crate) fn assert_bad_input(args: &[&str], needle: &str) {
    let out = run(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {err}");
    assert!(out.stdout.is_empty(), "{args:?}: stdout {:?}", stdout(&out));
    assert!(err.contains(needle), "{args:?}: stderr {err:?} lacks {needle:?}");
    assert!(!err.contains("panicked") && !err.contains("backtrace"), "{args:?}: {err}");
    if !err.starts_with("error: invalid value") && !err.contains("Usage") {
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: one line expected, got {err:?}");
    }
}

/// [`assert_bad_input`], and `output` was not written.
#[track_caller]
pub(crate) fn assert_bad_input_writes_nothing(args: &[&str], needle: &str, output: &Path) {
    assert_bad_input(args, needle);
    assert!(!output.exists(), "{args:?}: nothing is written");
}

/// `record` with its wall-time fields zeroed (the only fields that differ
/// between two runs of one mission).
pub(crate) fn untimed(mut record: indoorsim_sim::RunMetrics) -> indoorsim_sim::RunMetrics {
    (record.planning_time_s, record.map_update_time_s, record.wall_time_s) = (0.0, 0.0, 0.0);
    record
}

/// The run records of `planners` (registry names) on `scenarios`, `runs`
/// each from `base_seed`, on `threads` threads (as `indoorsim bench`).
pub(crate) fn bench_runs(
    scenarios: Vec<&indoorsim_sim::PreparedScenario>,
    planners: &[&str],
    runs: u64,
    base_seed: u64,
    threads: usize,
) -> Vec<indoorsim_sim::RunMetrics> {
    use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, PlannerChoice, run_bench};
    let spec = BenchSpec {
        scenarios,
        planners: planners.iter().map(|n| BenchPlanner::Registry(PlannerChoice::named(*n))).collect(),
        runs,
        base_seed,
    };
    run_bench(&spec, &BenchOptions::new(threads)).unwrap().output.runs
}
