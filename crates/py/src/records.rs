//! Records as the CLI writes them: `indoorsim.Records` (the run records of
//! a benchmark with its meta line and summaries), and `save_jsonl` /
//! `load_jsonl`, which write and read exactly `indoorsim bench --json`'s
//! JSON Lines through sim's [`BenchFile`].
//!
//! Records cross the boundary as JSON text (serde_json on this side,
//! Python's `json` on the other), so keys, key order and float digits are
//! the CLI's.

use indoorsim_sim::exact_json::parse_exact;
use indoorsim_sim::{BenchFile, BenchSummary, Meta, RunMetrics, merge_shards};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::errors::{file_not_found, value_error};

/// Serialises `value` with serde_json and parses it with Python's `json`,
/// keeping the field order.
fn to_py<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|err| value_error(format!("cannot serialise record: {err}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Parses a Python value (dumped by Python's `json`) as `T`; `what` names it in messages.
fn from_py<T: serde::de::DeserializeOwned>(py: Python<'_>, value: &Bound<'_, PyAny>, what: &str) -> PyResult<T> {
    let text: String = py.import("json")?.call_method1("dumps", (value,))?.extract()?;
    // Exact numbers (Python writes the shortest round-trip form): records keep every bit.
    let value = parse_exact(&text).map_err(|err| value_error(format!("{what}: {err}")))?;
    serde_json::from_value(value).map_err(|err| value_error(format!("{what}: {err}")))
}

/// The run records among `records` (dicts as `bench` returns them).
pub(crate) fn runs_from_py(py: Python<'_>, records: &Bound<'_, PyAny>) -> PyResult<Vec<RunMetrics>> {
    let mut runs = Vec::new();
    for (i, record) in records.try_iter()?.enumerate() {
        runs.push(from_py(py, &record?, &format!("records[{i}] is not a run record"))?);
    }
    Ok(runs)
}

/// An `indoorsim.Records` of `runs` with `meta` and `summaries` (the
/// summaries of the runs when `None`).
pub(crate) fn make_records(
    py: Python<'_>,
    meta: &Meta,
    runs: &[RunMetrics],
    summaries: Option<&[BenchSummary]>,
) -> PyResult<Py<PyAny>> {
    let list = PyList::empty(py);
    for record in runs {
        list.append(to_py(py, record)?)?;
    }
    let summaries = match summaries {
        Some(summaries) => {
            let out = PyList::empty(py);
            for summary in summaries {
                out.append(to_py(py, summary)?)?;
            }
            out.into_any()
        }
        None => py.None().into_bound(py),
    };
    let class = py.import("indoorsim._records")?.getattr("Records")?;
    Ok(class.call1((list, to_py(py, meta)?, summaries))?.unbind())
}

/// Writes ``records`` to ``path`` as ``indoorsim bench --json`` does: the
/// meta line, one ``run`` line per record, then the summaries, recomputed
/// from the records. ``meta`` defaults to ``records.meta`` (``bench`` and
/// ``load_jsonl`` results carry it); without one, ``ValueError``. The CLI
/// (``indoorsim plot``, ``merge``) reads the file.
#[pyfunction]
#[pyo3(signature = (path, records, meta = None))]
pub(crate) fn save_jsonl(
    py: Python<'_>,
    path: std::path::PathBuf,
    records: &Bound<'_, PyAny>,
    meta: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let meta = match meta {
        Some(meta) if !meta.is_none() => meta.clone(),
        _ => match records.getattr("meta") {
            Ok(meta) if !meta.is_none() => meta,
            _ => {
                return Err(value_error(
                    "records have no meta line: pass meta= (the records of bench() and load_jsonl() carry one)",
                ));
            }
        },
    };
    let meta: Meta = from_py(py, &meta, "meta is not a meta line")?;
    let runs = runs_from_py(py, records)?;
    let text = BenchFile::new(meta, runs).to_jsonl();
    std::fs::write(&path, text).map_err(|err| PyOSError::new_err(format!("{}: {err}", path.display())))
}

/// Reads benchmark JSON Lines (``indoorsim bench --json`` output or a
/// ``save_jsonl`` file) into ``Records``: the run records with the file's
/// meta line (``.meta``) and summary lines (``.summaries``).
///
/// Raises ``FileNotFoundError`` for a missing file and ``ValueError`` naming
/// the line for anything that is not bench output.
#[pyfunction]
pub(crate) fn load_jsonl(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Py<PyAny>> {
    if !path.exists() {
        return Err(file_not_found(format!("{}: no such file", path.display())));
    }
    let file = py.detach(|| BenchFile::load(&path)).map_err(|err| value_error(err.to_string()))?;
    make_records(py, &file.meta, &file.runs, Some(&file.summaries))
}

/// Joins the ``Records`` of every shard ``(k, n)`` of one benchmark
/// (``bench(..., shard=(k, n))`` or ``load_jsonl`` of ``bench --shard``
/// output), in any order, into the records of the unsharded benchmark: its
/// run order, one meta line, summaries recomputed (``indoorsim merge``).
///
/// Raises ``ValueError`` naming the meta field when the shards are not parts
/// of one benchmark, or naming a missing shard or run.
#[pyfunction]
pub(crate) fn merge(py: Python<'_>, shards: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let mut files = Vec::new();
    for (i, shard) in shards.try_iter()?.enumerate() {
        let shard = shard?;
        let name = format!("shards[{i}]");
        let meta = match shard.getattr("meta") {
            Ok(meta) if !meta.is_none() => meta,
            _ => return Err(value_error(format!("{name} has no meta line (not Records of bench)"))),
        };
        let meta: Meta = from_py(py, &meta, &format!("{name}.meta is not a meta line"))?;
        let runs = runs_from_py(py, &shard)?;
        files.push((name, BenchFile { meta, runs, summaries: Vec::new() }));
    }
    let merged = py.detach(|| merge_shards(&files)).map_err(|err| value_error(err.to_string()))?;
    make_records(py, &merged.meta, &merged.runs, Some(&merged.summaries))
}
