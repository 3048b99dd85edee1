//! A benchmark's JSON Lines output as data (`docs/json-schema.md`): the meta
//! line, the run records and the summaries — what `bench --json` writes,
//! what Python's `save_jsonl` writes and `load_jsonl` reads, and what
//! `indoorsim merge` joins.
//!
//! ```
//! use indoorsim_sim::{BenchFile, Meta, RunMetrics};
//! let file = BenchFile::new(Meta::for_scenarios([], 7, 1), vec![RunMetrics::new("A", "rrt", 0, 1)]);
//! let text = file.to_jsonl();
//! assert!(text.starts_with(r#"{"type":"meta","#));
//! assert_eq!(BenchFile::parse(&text, "x.jsonl").unwrap().to_jsonl(), text);
//! ```
//!
//! Numbers read back exactly ([`crate::exact_json`]): parsing and writing
//! again gives the same bytes.
//!
//! ```
//! use indoorsim_sim::{BenchFile, BenchOptions, BenchPlanner, BenchSpec, PlannerChoice, PreparedScenario, run_bench};
//! let b = PreparedScenario::load("B").unwrap();
//! let planners = vec![BenchPlanner::Registry(PlannerChoice::named("rrt"))];
//! let spec = BenchSpec { scenarios: vec![&b], planners, runs: 3, base_seed: 7 };
//! let text = run_bench(&spec, &BenchOptions::new(1)).unwrap().to_jsonl();
//! assert_eq!(BenchFile::parse(&text, "b.jsonl").unwrap().to_jsonl(), text);
//! ```

use std::path::Path;

use indoorsim_core::input::{MAX_RECORDS_BYTES, read_text_file};

use crate::exact_json::parse_exact;
use crate::jsonl::{Line, push_line};
use crate::meta::Meta;
use crate::metrics::RunMetrics;
use crate::summary::{BenchSummary, summarize};

/// Why a benchmark file cannot be read or merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RecordsError {
    /// The file cannot be read.
    #[error("{file}: {message}")]
    Read {
        /// The file as given.
        file: String,
        /// The reader's message.
        message: String,
    },
    /// A line is not a valid record.
    #[error("{file} line {line}: {message}")]
    BadLine {
        /// The file as given.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// The file has no meta line before its records.
    #[error("{file}: no {{\"type\":\"meta\"}} line before the records")]
    NoMeta {
        /// The file as given.
        file: String,
    },
    /// `merge` got no files.
    #[error("no shard files to merge")]
    NothingToMerge,
    /// A file's meta line has no `shard` (it is not `bench --shard` output).
    #[error("{file}: not a shard (its meta line has no \"shard\"; write shards with bench --shard K/N)")]
    NotAShard {
        /// The file as given.
        file: String,
    },
    /// Two shards disagree on a meta field, so they are not parts of one benchmark.
    #[error(
        "{file}: meta field {field} differs from {first}'s ({value} vs {first_value}); not shards of one benchmark"
    )]
    MetaMismatch {
        /// The disagreeing file.
        file: String,
        /// The first file, whose meta the others must match.
        first: String,
        /// The meta field (`version`, `scenarios`, `base_seed`, `shard.runs`, …).
        field: &'static str,
        /// Its value in `file` (JSON).
        value: String,
        /// Its value in `first` (JSON).
        first_value: String,
    },
    /// Two files hold the same shard.
    #[error("{file}: shard {index}/{count} is also in {other}")]
    DuplicateShard {
        /// The second file holding it.
        file: String,
        /// The first file holding it.
        other: String,
        /// Shard index.
        index: u64,
        /// Shard count.
        count: u64,
    },
    /// A shard of the benchmark is not among the files.
    #[error("shard {index}/{count} is missing")]
    MissingShard {
        /// Shard index.
        index: u64,
        /// Shard count.
        count: u64,
    },
    /// A shard's records are not the runs its meta line promises (a
    /// cancelled or edited shard).
    #[error("{file}: {message}")]
    BadShard {
        /// The file as given.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// A benchmark's records: the meta line, the runs in output order and
/// their summaries.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchFile {
    /// The meta line.
    pub meta: Meta,
    /// Run records, in output order.
    pub runs: Vec<RunMetrics>,
    /// Summaries per (scenario, planner).
    pub summaries: Vec<BenchSummary>,
}

impl BenchFile {
    /// The file of `runs` under `meta`, with the summaries computed from the
    /// runs (as `bench` computes them).
    pub fn new(meta: Meta, runs: Vec<RunMetrics>) -> Self {
        let summaries = summarize(&runs);
        Self { meta, runs, summaries }
    }

    /// The JSON Lines text: meta, runs, summaries (byte for byte what
    /// `bench --json` prints for the same records).
    pub fn to_jsonl(&self) -> String {
        let mut out = String::new();
        push_line(&mut out, Line::Meta(&self.meta));
        for record in &self.runs {
            push_line(&mut out, Line::Run(record));
        }
        for summary in &self.summaries {
            push_line(&mut out, Line::Summary(summary));
        }
        out
    }

    /// Parses benchmark JSON Lines `text` (`file` names it in errors): one
    /// meta line first, then `run` and `summary` lines; blank lines are
    /// skipped, any other line is an error.
    pub fn parse(text: &str, file: &str) -> Result<Self, RecordsError> {
        let mut meta = None;
        let mut runs = Vec::new();
        let mut summaries = Vec::new();
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let bad = |message: String| RecordsError::BadLine { file: file.to_string(), line: i + 1, message };
            // Exact numbers: a file read and written again keeps every bit.
            let value = parse_exact(line).map_err(|err| bad(err.to_string()))?;
            let kind = value.get("type").and_then(serde_json::Value::as_str).unwrap_or_default().to_string();
            match (kind.as_str(), meta.is_some()) {
                ("meta", false) => {
                    meta = Some(serde_json::from_value(value).map_err(|err| bad(format!("meta line: {err}")))?);
                }
                ("meta", true) => return Err(bad("a second meta line".into())),
                (_, false) => return Err(RecordsError::NoMeta { file: file.to_string() }),
                ("run", true) => {
                    runs.push(serde_json::from_value(value).map_err(|err| bad(format!("run record: {err}")))?);
                }
                ("summary", true) => {
                    summaries.push(serde_json::from_value(value).map_err(|err| bad(format!("summary record: {err}")))?);
                }
                (other, true) => {
                    return Err(bad(format!("expected a run or summary line of bench output, got type {other:?}")));
                }
            }
        }
        let meta = meta.ok_or_else(|| RecordsError::NoMeta { file: file.to_string() })?;
        Ok(Self { meta, runs, summaries })
    }

    /// [`BenchFile::parse`] of the file at `path` (a regular file of at most
    /// [`MAX_RECORDS_BYTES`], 1 GiB).
    pub fn load(path: &Path) -> Result<Self, RecordsError> {
        let file = path.display().to_string();
        let text = read_text_file(path, MAX_RECORDS_BYTES)
            .map_err(|err| RecordsError::Read { file: file.clone(), message: err.to_string() })?;
        Self::parse(&text, &file)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_refuses_records_before_the_meta_line_and_foreign_lines() {
        let run = Line::Run(&RunMetrics::new("A", "rrt", 0, 1)).to_json();
        assert_eq!(BenchFile::parse(&run, "x").unwrap_err(), RecordsError::NoMeta { file: "x".into() });
        let meta = Line::Meta(&Meta::for_scenarios([], 1, 1)).to_json();
        let err = BenchFile::parse(&format!("{meta}\n{{\"type\":\"plan\"}}\n"), "x").unwrap_err();
        assert!(err.to_string().starts_with("x line 2: expected a run or summary line"), "{err}");
        let err = BenchFile::parse(&format!("{meta}\n{meta}\n"), "x").unwrap_err();
        assert_eq!(err.to_string(), "x line 2: a second meta line");
        assert!(BenchFile::parse("not json", "x").unwrap_err().to_string().starts_with("x line 1: "));
    }
}
