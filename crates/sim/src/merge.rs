//! `indoorsim merge` (SPEC §13 "Sweeps, shards, clusters"): the outputs of
//! `bench --shard K/N` for every `K` joined into exactly the output of one
//! unsharded run — one meta line (the shards' without `shard`), the runs in
//! scenario, planner, run order, the summaries recomputed — identical to it
//! apart from time fields. Python's `bench(..., executor=...)` joins its
//! work units with the same function.
//!
//! Shards merge only when they are parts of one benchmark: the same
//! version and git commit, the same scenarios (names, files, digests), base
//! seed, runs and planners with their parameters, every shard of `N` once,
//! and every run a shard promises present. Threads and CPU may differ (a
//! cluster's machines do); the merged meta line keeps the first shard's.

use std::collections::HashMap;

use serde::Serialize;

use crate::bench_file::{BenchFile, RecordsError};
use crate::meta::{MetaSubject, ShardMeta};
use crate::metrics::RunMetrics;

/// `value` as compact JSON, for messages.
fn json<T: Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_default()
}

/// The shard meta of `file`, or [`RecordsError::NotAShard`].
fn shard_of<'a>(name: &str, file: &'a BenchFile) -> Result<&'a ShardMeta, RecordsError> {
    match (&file.meta.shard, &file.meta.subject) {
        (Some(shard), MetaSubject::Scenarios { .. }) => Ok(shard),
        _ => Err(RecordsError::NotAShard { file: name.to_string() }),
    }
}

/// Checks that `file`'s meta matches `first`'s on every field that makes
/// them parts of one benchmark.
fn check_same(first: (&str, &BenchFile), file: (&str, &BenchFile)) -> Result<(), RecordsError> {
    let ((first_name, a), (name, b)) = (first, file);
    let (sa, sb) = (shard_of(first_name, a)?, shard_of(name, b)?);
    let fields: [(&'static str, String, String); 7] = [
        ("version", json(&a.meta.version), json(&b.meta.version)),
        ("git_commit", json(&a.meta.git_commit), json(&b.meta.git_commit)),
        ("scenarios", json(&a.meta.subject), json(&b.meta.subject)),
        ("base_seed", json(&a.meta.base_seed), json(&b.meta.base_seed)),
        ("shard.count", json(&sa.count), json(&sb.count)),
        ("shard.runs", json(&sa.runs), json(&sb.runs)),
        ("shard.planners", json(&sa.planners), json(&sb.planners)),
    ];
    for (field, first_value, value) in fields {
        if first_value != value {
            return Err(RecordsError::MetaMismatch {
                file: name.to_string(),
                first: first_name.to_string(),
                field,
                value,
                first_value,
            });
        }
    }
    Ok(())
}

/// Joins the shards `files` (each `(name for messages, contents)`, in any
/// order) into the output of the unsharded benchmark.
///
/// ```
/// use indoorsim_sim::{BenchOptions, BenchPlanner, BenchSpec, PlannerChoice, PreparedScenario, Shard};
/// use indoorsim_sim::{BenchFile, merge_shards, run_bench, run_bench_shard};
/// let b = PreparedScenario::load("B").unwrap();
/// let spec = BenchSpec {
///     scenarios: vec![&b],
///     planners: vec![BenchPlanner::Registry(PlannerChoice::named("rrt-connect"))],
///     runs: 3,
///     base_seed: 9,
/// };
/// let options = BenchOptions::new(1);
/// let shard = |k| {
///     let report = run_bench_shard(&spec, Some(Shard::new(k, 2).unwrap()), &options).unwrap();
///     (format!("shard{k}"), BenchFile::new(report.meta, report.output.runs))
/// };
/// let merged = merge_shards(&[shard(1), shard(0)]).unwrap();
/// let whole = run_bench(&spec, &options).unwrap();
/// assert_eq!(merged.meta, whole.meta);
/// let runs = |r: &[indoorsim_sim::RunMetrics]| r.iter().map(|m| (m.run_index, m.seed, m.plans)).collect::<Vec<_>>();
/// assert_eq!(runs(&merged.runs), runs(&whole.output.runs));
/// assert!(merge_shards(&[shard(0)]).unwrap_err().to_string().contains("shard 1/2 is missing"));
/// ```
pub fn merge_shards(files: &[(String, BenchFile)]) -> Result<BenchFile, RecordsError> {
    let (first_name, first) = files.first().ok_or(RecordsError::NothingToMerge)?;
    let shard = shard_of(first_name, first)?;
    let mut holders: HashMap<u64, &str> = HashMap::new();
    for (name, file) in files {
        check_same((first_name, first), (name, file))?;
        let index = shard_of(name, file)?.index;
        if let Some(other) = holders.insert(index, name) {
            return Err(RecordsError::DuplicateShard {
                file: name.clone(),
                other: other.to_string(),
                index,
                count: shard.count,
            });
        }
    }
    if let Some(index) = (0..shard.count).find(|i| !holders.contains_key(i)) {
        return Err(RecordsError::MissingShard { index, count: shard.count });
    }
    let MetaSubject::Scenarios { scenarios } = &first.meta.subject else {
        return Err(RecordsError::NotAShard { file: first_name.clone() });
    };
    let mut by_key: HashMap<(&str, &str, u64), &RunMetrics> = HashMap::new();
    for (name, file) in files {
        let this = shard_of(name, file)?;
        for record in &file.runs {
            let key = (record.scenario.as_str(), record.planner.as_str(), record.run_index);
            if record.run_index % this.count != this.index {
                return Err(RecordsError::BadShard {
                    file: name.clone(),
                    message: format!(
                        "run {} of ({}, {}) does not belong to shard {}/{}",
                        record.run_index, record.scenario, record.planner, this.index, this.count
                    ),
                });
            }
            if by_key.insert(key, record).is_some() {
                return Err(RecordsError::BadShard {
                    file: name.clone(),
                    message: format!(
                        "run {} of ({}, {}) appears twice",
                        record.run_index, record.scenario, record.planner
                    ),
                });
            }
        }
    }
    let mut runs = Vec::with_capacity(by_key.len());
    for scenario in scenarios {
        for planner in &shard.planners {
            for run_index in 0..shard.runs {
                let key = (scenario.name.as_str(), planner.name.as_str(), run_index);
                let record = by_key.remove(&key).ok_or_else(|| RecordsError::BadShard {
                    file: holders.get(&(run_index % shard.count)).map_or_else(String::new, |f| f.to_string()),
                    message: format!(
                        "run {run_index} of ({}, {}) is missing (a cancelled shard?)",
                        scenario.name, planner.name
                    ),
                })?;
                runs.push(record.clone());
            }
        }
    }
    if let Some(((scenario, planner, run_index), _)) = by_key.into_iter().next() {
        return Err(RecordsError::BadShard {
            file: first_name.clone(),
            message: format!("run {run_index} of ({scenario}, {planner}) is not part of the benchmark"),
        });
    }
    let mut meta = first.meta.clone();
    meta.shard = None;
    Ok(BenchFile::new(meta, runs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::meta::{Meta, PlannerMeta};

    fn shard(index: u64, count: u64, seed: u64) -> BenchFile {
        let mut meta = Meta::for_scenarios([], seed, 1);
        meta.shard = Some(ShardMeta {
            index,
            count,
            runs: 0,
            planners: vec![PlannerMeta { name: "rrt".into(), params: vec![] }],
        });
        BenchFile::new(meta, vec![])
    }

    #[test]
    fn shards_of_other_benchmarks_are_refused_naming_the_field() {
        let files = [("a".to_string(), shard(0, 2, 1)), ("b".to_string(), shard(1, 2, 2))];
        let err = merge_shards(&files).unwrap_err();
        assert_eq!(err.to_string(), "b: meta field base_seed differs from a's (2 vs 1); not shards of one benchmark");
        let mut other = shard(1, 2, 1);
        other.meta.shard.as_mut().unwrap().planners[0].params.push(["goal_bias".into(), "0.1".into()]);
        let files = [("a".to_string(), shard(0, 2, 1)), ("b".to_string(), other)];
        assert!(matches!(merge_shards(&files), Err(RecordsError::MetaMismatch { field: "shard.planners", .. })));
        let mut other = shard(1, 2, 1);
        other.meta.version = "9.9.9".into();
        let files = [("a".to_string(), shard(0, 2, 1)), ("b".to_string(), other)];
        assert!(matches!(merge_shards(&files), Err(RecordsError::MetaMismatch { field: "version", .. })));
    }

    #[test]
    fn duplicate_missing_and_unsharded_files_are_refused() {
        let files = [("a".to_string(), shard(0, 2, 1)), ("b".to_string(), shard(0, 2, 1))];
        assert_eq!(merge_shards(&files).unwrap_err().to_string(), "b: shard 0/2 is also in a");
        let files = [("a".to_string(), shard(1, 3, 1))];
        assert_eq!(merge_shards(&files).unwrap_err().to_string(), "shard 0/3 is missing");
        let mut plain = shard(0, 1, 1);
        plain.meta.shard = None;
        assert!(matches!(merge_shards(&[("p".to_string(), plain)]), Err(RecordsError::NotAShard { .. })));
        assert_eq!(merge_shards(&[]).unwrap_err(), RecordsError::NothingToMerge);
    }
}
