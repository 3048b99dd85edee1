//! Pictures from Python, drawn by sim exactly as the CLI draws them:
//! `render` (sim's `render_mission_picture`, as `indoorsim render`) and
//! `plot` (sim's `plot_summaries`, as `indoorsim plot`).

use indoorsim_sim::plot::{ChartFormat, PlotMetric, plot_summaries};
use indoorsim_sim::{PictureFormat, PreparedScenario, Real, render_mission_picture};
use numpy::PyArray3;
use numpy::ndarray::Array3;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::errors::{sim_error_to_py, value_error};
use crate::records::runs_from_py;
use crate::run::{named_planner, scenario_arg};

/// Draws one mission of ``scenario`` with the built-in ``planner`` and
/// ``seed`` (as run 0), as ``indoorsim render`` does: the global map, what
/// the robot saw, the last tree, every route, the trajectory, a caption.
///
/// ``format`` is ``"png"`` (the final state, PNG bytes), ``"gif"`` (an
/// animation with a frame every ``every`` motion commands, GIF bytes) or
/// ``"array"`` (the final state as a ``uint8[H, W, 3]`` RGB array);
/// ``scale`` is pixels per cell. ``params`` overrides planner parameters as
/// in ``run``. Raises ``ValueError`` for a bad format, scale or planner.
/// Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (scenario, planner = "rrt", seed = 0, format = "png", scale = 1.0, every = 1, params = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn render(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    planner: &str,
    seed: i128,
    format: &str,
    scale: Real,
    every: usize,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let seed = crate::convert::seed(seed)?;
    let picture_format = match format {
        "png" | "array" => PictureFormat::Png,
        "gif" => PictureFormat::Gif { every },
        other => {
            return Err(value_error(format!("format must be \"png\", \"gif\" or \"array\", got {other:?}")));
        }
    };
    let prepared = scenario_arg(py, scenario)?;
    let choice = named_planner(planner, params)?;
    let picture = py
        .detach(|| {
            // A fresh preparation: drawing records trees, which a shared scenario must not.
            let scenario = prepared.prepared.scenario().clone();
            let mut own = PreparedScenario::new(scenario, prepared.prepared.world().grid().clone())?;
            render_mission_picture(&mut own, &choice, seed, picture_format, scale)
        })
        .map_err(sim_error_to_py)?;
    if format != "array" {
        return Ok(PyBytes::new(py, &picture.bytes).into_any().unbind());
    }
    let (width, height, rgb) = picture.to_rgb().map_err(|err| PyRuntimeError::new_err(err.to_string()))?;
    let array = Array3::from_shape_vec((height as usize, width as usize, 3), rgb)
        .map_err(|err| PyRuntimeError::new_err(format!("picture does not fit its size: {err}")))?;
    Ok(PyArray3::from_owned_array(py, array).into_any().unbind())
}

/// Bar charts of run ``records`` (dicts as ``bench`` returns them), as
/// ``indoorsim plot`` draws them: x = planner, a colour per scenario, the
/// mean over successful runs with ±ci95, success rate over all runs.
/// ``metric`` is a record key (``plans``, ``control_points``,
/// ``distance_ratio``, ``planning_time_s``, ``optimality_ratio``,
/// ``success_rate``) or ``"all"`` (a 2 × 3 grid); ``format`` ``"png"`` or
/// ``"svg"``. Returns the encoded chart. Raises ``ValueError`` for a bad
/// metric, format or record, or no records.
#[pyfunction]
#[pyo3(signature = (records, metric = "all", format = "png"))]
pub(crate) fn plot(py: Python<'_>, records: &Bound<'_, PyAny>, metric: &str, format: &str) -> PyResult<Py<PyBytes>> {
    let metrics = PlotMetric::select(metric).ok_or_else(|| {
        value_error(format!("metric must be one of {}, got {metric:?}", PlotMetric::CHOICES.join(", ")))
    })?;
    let format = match format {
        "png" => ChartFormat::Png,
        "svg" => ChartFormat::Svg,
        other => return Err(value_error(format!("format must be \"png\" or \"svg\", got {other:?}"))),
    };
    let runs = runs_from_py(py, records)?;
    let bytes = py
        .detach(|| plot_summaries(&indoorsim_sim::summarize(&runs), &metrics, format))
        .map_err(|err| value_error(err.to_string()))?;
    Ok(PyBytes::new(py, &bytes).unbind())
}
