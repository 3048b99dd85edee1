//! Missions and benchmarks from Python: `run`, `bench`, `summarize`, plus
//! the planner-only `plan` and the sensor-only `sense`.
//!
//! Missions run without the GIL. Records cross the boundary as the CLI's
//! JSON (serde_json, parsed by Python's `json`), so their keys and key order
//! are exactly those of `indoorsim bench --json` ([`RunMetrics::KEYS`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use indoorsim_sim::sensor::{RangeSensor, Scan, SensorModel};
use indoorsim_sim::{
    BenchOptions, BenchPlanner, BenchSpec, BuildPlanner, MissionEvent, MissionObserver, Occupancy, PlanQuery,
    PlannerChoice, Point, Pose, Real, SimError, TraceDocument, TraceObserver, check_inside, run_bench_shard,
    shard_mission_count,
};
use numpy::ndarray::{Array1, Array2};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};

use crate::convert::{self, type_name};
use crate::errors::{PlanningError, query_error_to_py, sim_error_to_py, value_error};
use crate::map::Map;
use crate::pyplanner::{ErrorSlot, PyPlanner, check_planner_object, planner_object_name};
use crate::records::{make_records, runs_from_py};
use crate::scenario::{Prepared, PyScenario};

/// A planner argument: a registry name or a Python object.
enum PlannerArg {
    Named(PlannerChoice),
    Python { name: String, build: Box<BuildPlanner<'static>> },
}

impl PlannerArg {
    /// A registry name, or a Python planner object whose missions report
    /// their exceptions to `errors`.
    fn extract(value: &Bound<'_, PyAny>, errors: &ErrorSlot) -> PyResult<Self> {
        if let Ok(name) = value.extract::<String>() {
            return Ok(Self::Named(PlannerChoice::named(name)));
        }
        check_planner_object(value)?;
        let object = value.clone().unbind();
        let errors = errors.clone();
        let build = move |seed: u64| -> Result<Box<dyn indoorsim_sim::Planner>, SimError> {
            let object = Python::attach(|py| object.clone_ref(py));
            Ok(Box::new(PyPlanner::new(object, seed, errors.clone())))
        };
        Ok(Self::Python { name: planner_object_name(value), build: Box::new(build) })
    }

    fn name(&self) -> &str {
        match self {
            Self::Named(choice) => &choice.name,
            Self::Python { name, .. } => name,
        }
    }

    /// The planner as a benchmark runs it.
    fn bench_planner(&self) -> BenchPlanner<'_> {
        match self {
            Self::Named(choice) => BenchPlanner::Registry(choice.clone()),
            Self::Python { name, build } => BenchPlanner::Custom { name: name.clone(), build: build.as_ref() },
        }
    }

    /// The planner for one mission of `prepared` (or, without a scenario,
    /// one query) seeded by `seed`. Needs no GIL for a named planner;
    /// reacquires it to clone a Python object's reference.
    fn build(&self, prepared: Option<&Prepared>, seed: u64) -> Result<Box<dyn indoorsim_sim::Planner>, SimError> {
        match (self, prepared) {
            (Self::Named(choice), Some(prepared)) => prepared.prepared.planner(choice),
            (Self::Named(choice), None) => Ok(choice.config()?.build()),
            (Self::Python { build, .. }, _) => build(seed),
        }
    }
}

/// Converts a dict of planner parameter overrides (``{"refine_samples":
/// 0}``) into the `(name, value)` text pairs of [`PlannerChoice::params`],
/// in the dict's order. Values are ints, floats or strings (the text the
/// CLI's `--param` takes); `what` names the argument in messages. The
/// planner itself checks names and values when it is built.
fn param_pairs(what: &str, params: &Bound<'_, PyAny>) -> PyResult<Vec<(String, String)>> {
    let dict = params
        .cast::<PyDict>()
        .map_err(|_| PyTypeError::new_err(format!("{what} must be a dict, got {}", type_name(params))))?;
    let mut pairs = Vec::with_capacity(dict.len());
    for (key, value) in dict.iter() {
        let key: String = key
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("{what} keys must be str, got {}", type_name(&key))))?;
        let text = if value.is_instance_of::<PyBool>() {
            None
        } else if let Ok(v) = value.extract::<i64>() {
            Some(v.to_string())
        } else if let Ok(v) = value.extract::<f64>() {
            Some(v.to_string())
        } else {
            value.extract::<String>().ok()
        };
        let text = text.ok_or_else(|| {
            PyTypeError::new_err(format!("{what}[{key:?}] must be an int, a float or a str, got {}", type_name(&value)))
        })?;
        pairs.push((key, text));
    }
    Ok(pairs)
}

/// Collects what `RunResult` exposes beyond the record; with `trace`, also
/// the CLI's `--trace` document (sim's [`TraceObserver`]).
#[derive(Default)]
struct Recorder {
    trace: Option<TraceObserver>,
    poses: Vec<[Real; 3]>,
    routes: Vec<Vec<Point>>,
}

impl MissionObserver for Recorder {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        if let Some(trace) = &mut self.trace {
            trace.on_event(event);
        }
        match event {
            MissionEvent::Moved { segment } if self.trace.is_some() => {
                let pose = segment.end_pose();
                self.poses.push([pose.x, pose.y, pose.theta]);
            }
            MissionEvent::Planned { plan, .. } => self.routes.push(plan.route.clone()),
            _ => {}
        }
    }
}

/// Serialises `value` with serde_json and parses it with Python's `json`,
/// keeping the field order.
pub(crate) fn to_py_json<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|err| value_error(format!("cannot serialise record: {err}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// An `N × 2` float array of points.
fn points_array<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    let array = Array2::from_shape_vec((points.len(), 2), flat).expect("two coordinates per point");
    PyArray2::from_owned_array(py, array)
}

/// The result of one mission.
#[pyclass(module = "indoorsim", name = "RunResult", frozen)]
#[derive(Debug)]
pub struct RunResult {
    /// The record, a dict with the keys of ``indoorsim bench --json`` run lines.
    #[pyo3(get)]
    metrics: Py<PyAny>,
    /// How the mission ended: ``"reached"``, ``"planner_failed"``, ``"collision"`` or ``"step_limit"``.
    #[pyo3(get)]
    status: String,
    /// ``float64[N, 3]`` poses ``(x, y, θ)`` (cells, radians): the start, then
    /// the end pose of every motion command; ``None`` unless ``trace=True``.
    #[pyo3(get)]
    trajectory: Option<Py<PyAny>>,
    /// Every planned route as a ``float64[N, 2]`` array of ``(x, y)`` points, cells.
    #[pyo3(get)]
    routes: Py<PyAny>,
    /// ``bool[H, W]`` (``[row, col]``): the cells the robot sensed occupied (not inflated).
    #[pyo3(get)]
    local_map: Py<PyAny>,
    /// The mission's trace, the document ``indoorsim run --trace`` writes
    /// (inputs, record, timed poses, routes with their times, sensing poses,
    /// outcome and, among people, ``people``: every person's ``id``, ``x``,
    /// ``y`` and ``radius`` at each scan; ``docs/json-schema.md``) as a dict;
    /// ``None`` unless ``trace=True``.
    #[pyo3(get)]
    trace: Option<Py<PyAny>>,
}

#[pymethods]
impl RunResult {
    /// ``RunResult(status=…, plans=…)``.
    fn __repr__(&self, py: Python<'_>) -> String {
        let plans = self.metrics.bind(py).get_item("plans").map(|v| v.to_string()).unwrap_or_default();
        format!("RunResult(status={:?}, plans={plans})", self.status)
    }
}

/// Resolves a scenario argument: a ``Scenario`` or a built-in name.
pub(crate) fn scenario_arg(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Arc<Prepared>> {
    if let Ok(s) = value.cast::<PyScenario>() {
        return Ok(s.borrow().inner.clone());
    }
    if let Ok(name) = value.extract::<String>() {
        return Ok(crate::scenario::scenario(py, &name, None)?.inner);
    }
    Err(PyTypeError::new_err(format!(
        "scenario must be an indoorsim.Scenario or a built-in name, got {}",
        type_name(value)
    )))
}

/// Applies the overrides `params` (a dict, see [`param_pairs`]; `what`
/// names it in messages) to a named planner; a Python planner takes none
/// (``ValueError``).
fn with_params(what: &str, planner: &mut PlannerArg, params: &Bound<'_, PyAny>) -> PyResult<()> {
    match planner {
        PlannerArg::Named(choice) => {
            choice.params = param_pairs(what, params)?;
            Ok(())
        }
        PlannerArg::Python { name, .. } => Err(value_error(format!(
            "{what}: parameters apply to built-in planners only, not to the python planner {name:?}"
        ))),
    }
}

/// The registry planner `name` with the overrides `params` (a dict, as
/// ``run``'s ``params``).
pub(crate) fn named_planner(name: &str, params: Option<&Bound<'_, PyAny>>) -> PyResult<PlannerChoice> {
    let mut choice = PlannerChoice::named(name);
    if let Some(params) = params.filter(|p| !p.is_none()) {
        choice.params = param_pairs("params", params)?;
    }
    Ok(choice)
}

/// Runs one mission of ``scenario`` (a ``Scenario`` or a built-in name) with
/// ``planner`` (a registry name or an object with ``plan(local_map, start,
/// goal, seed)``) and the run seed ``seed``, as run 0 of a benchmark.
///
/// A failing built-in planner ends the mission with status
/// ``"planner_failed"``; a Python planner's exception propagates, a
/// malformed route raises ``ValueError`` and a route that crosses the local
/// map raises ``PlanningError``. Runs without the GIL (except inside a
/// Python planner). A Python planner is not guaranteed to terminate.
///
/// ``params`` overrides parameters of a built-in planner after the
/// scenario's ``goal_bias`` and ``refine_samples`` are applied, e.g.
/// ``{"refine_samples": 0}``; values are ints, floats or strings (the text
/// of the CLI's ``--param``). An unknown name or a bad value raises
/// ``ValueError`` (so does ``params`` with a Python planner), a value of
/// another type ``TypeError``.
#[pyfunction]
#[pyo3(signature = (scenario, planner = None, seed = 0, trace = false, params = None))]
pub(crate) fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    planner: Option<&Bound<'_, PyAny>>,
    seed: i128,
    trace: bool,
    params: Option<&Bound<'_, PyAny>>,
) -> PyResult<RunResult> {
    let seed = convert::seed(seed)?;
    let prepared = scenario_arg(py, scenario)?;
    let errors: ErrorSlot = Arc::default();
    let mut planner = match planner {
        Some(p) => PlannerArg::extract(p, &errors)?,
        None => PlannerArg::Named(PlannerChoice::named("rrt-connect")),
    };
    if let Some(params) = params {
        with_params("params", &mut planner, params)?;
    }
    let mut recorder = Recorder { trace: trace.then(TraceObserver::new), ..Recorder::default() };
    let outcome = py.detach(|| {
        let built = planner.build(Some(&prepared), seed)?;
        prepared.prepared.run_planner(built, planner.name(), 0, seed, &mut recorder)
    });
    if let Some(err) = errors.take() {
        return Err(err);
    }
    let (record, local) = outcome.map_err(sim_error_to_py)?;
    let document = recorder
        .trace
        .take()
        .map(|observer| TraceDocument::new(&prepared.prepared, record.clone(), observer.into_trace()).to_json());
    let trace_dict = match document {
        Some(text) => Some(py.import("json")?.call_method1("loads", (text,))?.unbind()),
        None => None,
    };
    let start = prepared.prepared.scenario().start;
    let trajectory = trace.then(|| {
        let mut flat = vec![start.x, start.y, 0.0];
        flat.extend(recorder.poses.iter().flatten());
        let rows = flat.len() / 3;
        let array = Array2::from_shape_vec((rows, 3), flat).expect("three values per pose");
        PyArray2::from_owned_array(py, array).into_any().unbind()
    });
    let routes = PyList::new(py, recorder.routes.iter().map(|r| points_array(py, r)))?;
    let raw = local.raw();
    let known: Vec<bool> = raw.cells().iter().map(|&v| v != 0).collect();
    let local_map = Array2::from_shape_vec((raw.height(), raw.width()), known)
        .map_err(|err| value_error(format!("local map does not fit its shape: {err}")))?;
    Ok(RunResult {
        metrics: to_py_json(py, &record)?.unbind(),
        status: record.status.as_str().to_string(),
        trajectory,
        routes: routes.into_any().unbind(),
        local_map: PyArray2::from_owned_array(py, local_map).into_any().unbind(),
        trace: trace_dict,
    })
}

/// The planner names ``run``, ``bench`` and ``plan`` accept: the source
/// study's four (the default ``bench`` set), then named variants such as
/// ``rrt+shortcut`` (the inner planner's route, shortcut), then the grid
/// planners ``a-star``, ``theta-star`` and ``d-star-lite``.
#[pyfunction]
pub(crate) fn planners() -> Vec<&'static str> {
    indoorsim_sim::all_planner_names().collect()
}

/// Runs ``runs`` missions of every planner on every scenario on a pool of
/// ``threads`` threads (``None`` or 0: one per core, as the CLI's
/// ``--threads 0``) and returns the run records
/// in the order of ``indoorsim bench --json`` (scenario, planner, run),
/// run ``i`` seeded ``run_seed(seed, i)``, as ``indoorsim.Records``: a list
/// of dicts (``pandas.DataFrame(records)`` turns it into a table) with the
/// meta line as ``.meta`` and the summaries as ``.summaries``.
///
/// ``scenarios`` is a ``Scenario``, a built-in name, or an iterable of
/// them; ``planners`` a registry name, a Python planner object, or an
/// iterable of them (``None``: the source study's four built-in planners,
/// not the variants such as ``rrt+shortcut``). Runs without the GIL. A
/// Python planner that raises ``PlanningError`` ends its mission
/// ``planner_failed``; any other exception of a Python planner stops the
/// benchmark and is raised. Ctrl-C stops it after the missions under way
/// and raises ``KeyboardInterrupt`` whose ``records`` attribute holds the
/// finished runs (``Records``, in order).
///
/// ``params`` maps a built-in planner's name to its overrides, e.g.
/// ``{"rrt-star": {"refine_samples": 0}}`` (the per-planner dicts are those
/// of ``run(..., params=...)``); a name that is not among ``planners`` or
/// names a Python planner, and an unknown parameter or bad value, raise
/// ``ValueError`` before any mission starts. A negative ``runs``, ``seed``
/// or ``threads`` raises ``ValueError`` naming the range.
///
/// ``shard=(k, n)`` runs only the runs with ``run_index % n == k`` (the
/// CLI's ``--shard k/n``; ``merge`` joins the shards). ``progress`` is
/// called as ``progress(done, total)`` on the calling thread as missions
/// finish (an exception it raises stops the benchmark and propagates).
#[pyfunction]
#[pyo3(signature = (scenarios, planners = None, runs = 100, seed = 0, threads = None, params = None, shard = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn bench(
    py: Python<'_>,
    scenarios: &Bound<'_, PyAny>,
    planners: Option<&Bound<'_, PyAny>>,
    runs: i128,
    seed: i128,
    threads: Option<i128>,
    params: Option<&Bound<'_, PyAny>>,
    shard: Option<(i128, i128)>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let (runs, seed, threads) = (convert::runs(runs)?, convert::seed(seed)?, convert::threads(threads)?);
    let shard = shard.map(convert::shard).transpose()?;
    let progress = progress.filter(|p| !p.is_none());
    let prepared = scenario_list(py, scenarios)?;
    let errors: ErrorSlot = Arc::default();
    let mut planners = planner_list(planners, &errors)?;
    if let Some(params) = params {
        apply_bench_params(&mut planners, params)?;
    }
    let spec = BenchSpec {
        scenarios: prepared.iter().map(|p| &p.prepared).collect(),
        planners: planners.iter().map(PlannerArg::bench_planner).collect(),
        runs,
        base_seed: seed,
    };
    let done = AtomicUsize::new(0);
    let tick = |_: indoorsim_sim::Progress| {
        done.fetch_add(1, Ordering::Relaxed);
    };
    let options = BenchOptions::new(threads).with_cancel(errors.stop_flag()).with_progress(&tick);
    let total = shard_mission_count(&spec, shard);
    let mut interrupt = None;
    let mut reported = None;
    let result = std::thread::scope(|scope| {
        let worker = scope.spawn(|| run_bench_shard(&spec, shard, &options));
        loop {
            let finished = worker.is_finished();
            if let Some(callback) = progress
                && interrupt.is_none()
            {
                let now = done.load(Ordering::Relaxed);
                if reported != Some(now)
                    && let Err(err) = callback.call1((now, total))
                {
                    errors.stop_flag().store(true, Ordering::Relaxed);
                    interrupt = Some(err);
                }
                reported = Some(now);
            }
            if finished {
                break;
            }
            py.detach(|| std::thread::sleep(Duration::from_millis(20)));
            if interrupt.is_none()
                && let Err(err) = py.check_signals()
            {
                errors.stop_flag().store(true, Ordering::Relaxed);
                interrupt = Some(err);
            }
        }
        py.detach(|| worker.join())
    });
    let report = match result {
        Ok(report) => report,
        Err(panic) => std::panic::resume_unwind(panic),
    };
    if let Some(err) = interrupt {
        if let Ok(report) = &report {
            let finished = make_records(py, &report.meta, &report.output.runs, Some(&report.output.summaries))?;
            err.value(py).setattr("records", finished)?;
        }
        return Err(err);
    }
    if let Some(err) = errors.take() {
        return Err(err);
    }
    let report = report.map_err(sim_error_to_py)?;
    make_records(py, &report.meta, &report.output.runs, Some(&report.output.summaries))
}

/// The scenarios of a `bench` call: one ``Scenario`` or name, or an iterable of them.
fn scenario_list(py: Python<'_>, scenarios: &Bound<'_, PyAny>) -> PyResult<Vec<Arc<Prepared>>> {
    if scenarios.extract::<String>().is_ok() || scenarios.cast::<PyScenario>().is_ok() {
        return Ok(vec![scenario_arg(py, scenarios)?]);
    }
    let iter = scenarios.try_iter().map_err(|_| {
        PyTypeError::new_err(format!(
            "scenarios must be a Scenario, a built-in name or an iterable of them, got {}",
            type_name(scenarios)
        ))
    })?;
    iter.map(|s| scenario_arg(py, &s?)).collect()
}

/// The planners of a `bench` call: ``None`` (the source study's four), one
/// name or Python planner, or an iterable of them.
fn planner_list(planners: Option<&Bound<'_, PyAny>>, errors: &ErrorSlot) -> PyResult<Vec<PlannerArg>> {
    match planners {
        None => {
            Ok(indoorsim_sim::planner_names().iter().map(|n| PlannerArg::Named(PlannerChoice::named(*n))).collect())
        }
        Some(p) if p.extract::<String>().is_ok() || p.hasattr("plan").unwrap_or(false) => {
            Ok(vec![PlannerArg::extract(p, errors)?])
        }
        Some(p) => {
            let iter = p.try_iter().map_err(|_| {
                PyTypeError::new_err(format!(
                    "planners must be a planner name, a planner object or an iterable of them, got {}",
                    type_name(p)
                ))
            })?;
            iter.map(|item| PlannerArg::extract(&item?, errors)).collect()
        }
    }
}

/// Applies `bench`'s ``params`` (planner name → overrides) to `planners`.
fn apply_bench_params(planners: &mut [PlannerArg], params: &Bound<'_, PyAny>) -> PyResult<()> {
    let by_planner = params.cast::<PyDict>().map_err(|_| {
        PyTypeError::new_err(format!("params must be a dict of planner name to dict, got {}", type_name(params)))
    })?;
    for (name, overrides) in by_planner.iter() {
        let name: String = name
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("params keys must be str, got {}", type_name(&name))))?;
        let mut matched = false;
        for planner in planners.iter_mut().filter(|p| p.name() == name) {
            with_params(&format!("params[{name:?}]"), planner, &overrides)?;
            matched = true;
        }
        if !matched {
            let names: Vec<&str> = planners.iter().map(PlannerArg::name).collect();
            return Err(value_error(format!(
                "params names planner {name:?}, which is not benchmarked (planners: {})",
                names.join(", ")
            )));
        }
    }
    Ok(())
}

/// Summarises run records (dicts as returned by ``bench`` or
/// ``run(...).metrics``) per (scenario, planner), as the summary lines of
/// ``indoorsim bench --json``: success rate, then mean / median / std / p90
/// / ci95 of each metric over the successful runs.
///
/// Raises ``ValueError`` for a record that is not a valid run record.
#[pyfunction]
pub(crate) fn summarize(py: Python<'_>, records: &Bound<'_, PyAny>) -> PyResult<Py<PyList>> {
    let runs = runs_from_py(py, records)?;
    let summaries = indoorsim_sim::summarize(&runs);
    let list = PyList::empty(py);
    for summary in &summaries {
        list.append(to_py_json(py, summary)?)?;
    }
    Ok(list.unbind())
}

/// Plans one route on the full ``map`` (unknown cells blocked) from
/// ``start`` to ``goal`` (cells) for a disc robot of ``radius`` cells, with
/// the SPEC defaults (λ = 50, 100 000 samples), as ``indoorsim plan`` does.
/// ``planner`` is a registry name or a Python planner object; ``seed``
/// seeds its random stream.
///
/// Returns ``(route, stats)``: ``float64[N, 2]`` points from start to goal
/// and ``{"iterations", "tree_size", "collision_checks", "time_s"}``.
/// Raises ``PlanningError`` when no route is found, ``ValueError`` for bad
/// input: a radius that is negative or not finite, a start or goal outside
/// the map or whose footprint is blocked (the CLI's exit code 2). Runs
/// without the GIL.
#[pyfunction]
#[pyo3(signature = (map, start, goal, planner = None, seed = 0, radius = 0.0))]
pub(crate) fn plan<'py>(
    py: Python<'py>,
    map: &Map,
    start: &Bound<'py, PyAny>,
    goal: &Bound<'py, PyAny>,
    planner: Option<&Bound<'py, PyAny>>,
    seed: i128,
    radius: Real,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyDict>)> {
    let (start, goal) = (convert::point("start", start)?, convert::point("goal", goal)?);
    let seed = convert::seed(seed)?;
    let errors: ErrorSlot = Arc::default();
    let planner = match planner {
        Some(p) => PlannerArg::extract(p, &errors)?,
        None => PlannerArg::Named(PlannerChoice::named("rrt-connect")),
    };
    let grid = map.grid();
    let outcome = py.detach(|| {
        let query = PlanQuery::new(grid, start, goal, radius).map_err(query_error_to_py)?;
        let mut built = planner.build(None, seed).map_err(sim_error_to_py)?;
        Ok::<_, PyErr>(query.run(built.as_mut(), seed))
    });
    if let Some(err) = errors.take() {
        return Err(err);
    }
    let outcome = outcome?;
    if let Some(message) = outcome.error {
        return Err(PlanningError::new_err(message));
    }
    let route: Vec<Point> = outcome.route.iter().map(|p| Point::new(p[0], p[1])).collect();
    let stats = PyDict::new(py);
    stats.set_item("iterations", outcome.iterations)?;
    stats.set_item("tree_size", outcome.tree_size)?;
    stats.set_item("collision_checks", outcome.checks)?;
    stats.set_item("time_s", outcome.time_s)?;
    Ok((points_array(py, &route), stats))
}

/// One 360-reading sweep of the range sensor on ``map`` (unknown cells
/// block) from ``pose`` = ``(x, y, θ)`` (cells, radians; ``ValueError`` off the map): reading ``i``
/// looks along ``θ + (i + 1)°`` (reading 359 straight ahead). Returns ``float64[360]`` distances, cells,
/// ``max_range`` where nothing was hit. ``model`` is ``"beams"`` (exact
/// rays) or ``"bins"`` (cells binned by bearing).
#[pyfunction]
#[pyo3(signature = (map, pose, max_range, model = "beams"))]
pub(crate) fn sense<'py>(
    py: Python<'py>,
    map: &Map,
    pose: &Bound<'py, PyAny>,
    max_range: Real,
    model: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let model = SensorModel::from_name(model)
        .ok_or_else(|| value_error(format!("model must be \"beams\" or \"bins\", got {model:?}")))?;
    let [x, y, theta] = convert::pose("pose", pose)?;
    if !(x.is_finite() && y.is_finite() && theta.is_finite()) {
        return Err(value_error(format!("pose must be finite, got ({x}, {y}, {theta})")));
    }
    let grid = map.grid();
    check_inside(grid, "pose", Point::new(x, y)).map_err(query_error_to_py)?;
    let distances = py.detach(|| {
        let sensor = RangeSensor::new(grid, max_range, model)?;
        let mut scan = Scan::new();
        sensor.sweep(Pose::new(x, y, theta), &[], &mut scan);
        Ok::<_, indoorsim_sim::CoreError>(
            scan.readings().iter().map(|r| r.map_or(max_range, |hit| hit.distance)).collect::<Vec<f64>>(),
        )
    });
    let distances = distances.map_err(|err| value_error(err.to_string()))?;
    Ok(PyArray1::from_owned_array(py, Array1::from(distances)))
}
