//! Paired comparisons from Python: `compare`, the use case of
//! `indoorsim compare` ([`indoorsim_sim::compare`]) over run records.

use indoorsim_sim::compare::{CompareMetric, CompareSpec, compare_runs};
use pyo3::prelude::*;

use crate::errors::value_error;

use crate::records::runs_from_py;
use crate::run::to_py_json;

/// Paired significance tests of run records (dicts as returned by
/// ``bench``), as ``indoorsim compare --json``: the runs of ``baseline``
/// (``None``: the first planner in the records) and of every other planner
/// pair by (scenario, run_index); per scenario, planner and metric, exact
/// McNemar for ``"success"`` and the Wilcoxon signed-rank test (scipy's
/// defaults), rank-biserial effect size and a bootstrap 95 % interval
/// (seeded by ``seed``) of the median difference for a numeric metric;
/// Holm-adjusted p-values over all comparisons of the call.
///
/// ``metrics`` lists ``"success"`` and run-record keys (``None``: success,
/// plans, control_points, distance_ratio, planning_time_s). Returns one
/// dict per comparison with the fields of the ``comparison`` JSON line
/// (without ``type``; docs/json-schema.md). Raises ``ValueError`` for a
/// record that is not a run record, an unknown metric or baseline, or
/// planners that do not pair.
#[pyfunction]
#[pyo3(signature = (records, baseline = None, metrics = None, seed = 0))]
pub(crate) fn compare(
    py: Python<'_>,
    records: &Bound<'_, PyAny>,
    baseline: Option<String>,
    metrics: Option<Vec<String>>,
    seed: u64,
) -> PyResult<Py<PyAny>> {
    let runs = runs_from_py(py, records)?;
    let metrics = match metrics {
        None => CompareMetric::DEFAULT.to_vec(),
        Some(keys) => keys
            .iter()
            .enumerate()
            .map(|(i, key)| CompareMetric::from_key(key).map_err(|err| value_error(format!("metrics[{i}]: {err}"))))
            .collect::<PyResult<_>>()?,
    };
    let spec = CompareSpec { baseline, metrics, seed };
    let report = py.detach(|| compare_runs(&runs, &spec)).map_err(|err| value_error(err.to_string()))?;
    Ok(to_py_json(py, &report.comparisons)?.unbind())
}
