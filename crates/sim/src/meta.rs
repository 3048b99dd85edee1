//! The `{"type":"meta", …}` line that opens every JSON Lines output (SPEC
//! §12 "Seeds and records"): which build produced the records, from what
//! input, with which base seed, on how many threads of which CPU.
//!
//! One type serves every command; only its subject differs: the scenarios
//! of a benchmark or a mission, or the map and query of `plan`.

use indoorsim_core::{Occupancy, Point, Real};
use serde::{Deserialize, Serialize};

use crate::runner::PreparedScenario;

/// The meta line's fields, in output order. It reads back from JSON
/// (`load_jsonl`, `indoorsim merge`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// The simulator's version (the workspace version).
    pub version: String,
    /// The git commit the build came from, when it was built in a checkout.
    pub git_commit: Option<String>,
    /// What the records are about.
    #[serde(flatten)]
    pub subject: MetaSubject,
    /// The base seed: run `i` uses `run_seed(base_seed, i)`.
    pub base_seed: u64,
    /// Which shard of a benchmark the records are (`bench --shard K/N`);
    /// absent for an unsharded run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardMeta>,
    /// How often each query was repeated (`plan` only; the fastest repeat's
    /// time is kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeats: Option<u64>,
    /// Worker threads that ran the missions.
    pub threads: usize,
    /// The CPU model, where the system names it (`/proc/cpuinfo`).
    pub cpu: Option<String>,
}

/// What a JSON Lines output describes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MetaSubject {
    /// Missions on these scenarios (`bench`, `run`).
    Scenarios {
        /// One entry per scenario, in the order of the records.
        scenarios: Vec<ScenarioMeta>,
    },
    /// Planning queries on one fully known map (`plan`).
    Query {
        /// The map.
        map: MapMeta,
        /// Start `[x, y]`, cells.
        start: [Real; 2],
        /// Goal `[x, y]`, cells.
        goal: [Real; 2],
        /// Robot radius, cells.
        radius: Real,
    },
    /// Statistics over records read from files (`compare`).
    Results {
        /// The results files, as given.
        inputs: Vec<String>,
    },
}

/// A scenario as the meta line identifies it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioMeta {
    /// Scenario name (the records' `scenario`).
    pub name: String,
    /// The scenario file, or `builtin:NAME` for a built-in one.
    pub file: String,
    /// Digest of the resolved scenario (hex), so records can be matched to
    /// the exact scenario that produced them.
    pub hash: String,
    /// Exact any-angle optimum on the inflated global map, cells.
    pub optimal_length: Option<Real>,
}

impl ScenarioMeta {
    /// The meta entry of a prepared scenario.
    pub fn of(prepared: &PreparedScenario) -> Self {
        let scenario = prepared.scenario();
        Self {
            name: scenario.name.clone(),
            file: scenario.file.clone(),
            hash: scenario.hash_hex(),
            optimal_length: prepared.optimal_length(),
        }
    }
}

/// The part of a sharded benchmark a file holds: the runs with
/// `run_index % count == index` of `runs` runs of `planners` (SPEC §13
/// "Sweeps, shards, clusters"). `indoorsim merge` checks that the shards
/// of one benchmark agree on everything but `index`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardMeta {
    /// This shard, `0 … count − 1`.
    pub index: u64,
    /// How many shards the benchmark was cut into.
    pub count: u64,
    /// Runs per (scenario, planner) of the whole benchmark.
    pub runs: u64,
    /// The planners benchmarked, in record order, with their parameter overrides.
    pub planners: Vec<PlannerMeta>,
}

/// A benchmarked planner as a shard's meta line names it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannerMeta {
    /// The name the records carry.
    pub name: String,
    /// Its parameter overrides `[key, value]`, in order (the text of `--param`).
    pub params: Vec<[String; 2]>,
}

/// A map as the meta line of `plan` identifies it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapMeta {
    /// The map file as given.
    pub file: String,
    /// Width, cells.
    pub width: usize,
    /// Height, cells.
    pub height: usize,
}

impl MapMeta {
    /// The entry of `grid`, loaded from `file`.
    pub fn of(file: impl Into<String>, grid: &impl Occupancy) -> Self {
        Self { file: file.into(), width: grid.width(), height: grid.height() }
    }
}

impl Meta {
    /// The meta line of missions on `scenarios` from `base_seed` on `threads` threads.
    pub fn for_scenarios<'a>(
        scenarios: impl IntoIterator<Item = &'a PreparedScenario>,
        base_seed: u64,
        threads: usize,
    ) -> Self {
        let scenarios = scenarios.into_iter().map(ScenarioMeta::of).collect();
        Self::new(MetaSubject::Scenarios { scenarios }, base_seed, None, threads)
    }

    /// The meta line of statistics over the records of `inputs` (files),
    /// seeded by `seed`, computed on one thread.
    pub fn for_results(inputs: Vec<String>, seed: u64) -> Self {
        Self::new(MetaSubject::Results { inputs }, seed, None, 1)
    }

    /// The meta line of planning queries on `map` from `start` to `goal`
    /// for a robot of `radius` cells, each repeated `repeats` times, run on
    /// one thread.
    pub fn for_query(map: MapMeta, start: Point, goal: Point, radius: Real, base_seed: u64, repeats: u64) -> Self {
        let subject = MetaSubject::Query { map, start: [start.x, start.y], goal: [goal.x, goal.y], radius };
        Self::new(subject, base_seed, Some(repeats), 1)
    }

    fn new(subject: MetaSubject, base_seed: u64, repeats: Option<u64>, threads: usize) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: option_env!("INDOORSIM_GIT_COMMIT").map(str::to_string),
            subject,
            base_seed,
            shard: None,
            repeats,
            threads,
            cpu: cpu_model(),
        }
    }
}

/// The CPU model from `/proc/cpuinfo`, when there is one.
fn cpu_model() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    text.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_meta_lists_its_fields_in_order() {
        let map = MapMeta { file: "m.png".into(), width: 4, height: 3 };
        let meta = Meta::for_query(map, Point::new(0.5, 0.5), Point::new(3.5, 2.5), 0.0, 7, 2);
        let value = serde_json::to_value(&meta).unwrap();
        let keys: Vec<&str> = value.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            ["version", "git_commit", "map", "start", "goal", "radius", "base_seed", "repeats", "threads", "cpu"]
        );
        assert_eq!(value["map"]["width"], 4);
        assert_eq!(value["threads"], 1);
    }

    #[test]
    fn scenario_meta_has_no_repeats() {
        let meta = Meta::for_scenarios([], 3, 2);
        let value = serde_json::to_value(&meta).unwrap();
        let keys: Vec<&str> = value.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(keys, ["version", "git_commit", "scenarios", "base_seed", "threads", "cpu"]);
    }
}
