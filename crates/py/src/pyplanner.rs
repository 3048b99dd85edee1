//! Planners written in Python (SPEC §12 "Python planners"): a Rust
//! [`Planner`] that holds the Python object and calls its
//! `plan(local_map, start, goal, seed)` with the GIL reacquired.
//!
//! The planner sees the inflated local map as `np.bool_[H, W]` (`[row,
//! col]`, True = blocked), rasterised from the request's checker at every
//! cell centre (so tracked movers appear as the static discs the built-in
//! planners see). The route it returns is validated: an `(N, 2)` array of
//! finite floats with N ≥ 2 that starts at the start and ends at the goal;
//! edges longer than λ are split evenly; every edge is checked with the
//! request's checker. A `PlanningError` the planner raises itself ends the
//! mission `planner_failed`, as a built-in planner's failure does. Any other
//! failure is stored as a Python exception in the
//! shared [`ErrorSlot`] (the planner's own exception with its traceback, a
//! `ValueError` for a malformed route, [`PlanningError`] for a route that
//! crosses the map) and reported to the mission as a [`PlanError`]; the
//! binding re-raises the stored exception afterwards.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use indoorsim_sim::{
    CollisionChecker, Plan, PlanError, PlanRequest, PlanStats, Planner, PlannerInfo, Point, Real, StreamId, derive_seed,
};
use numpy::ndarray::Array2;
use numpy::{PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{PlanningError, value_error};

/// Where a Python planner leaves the exception of a failed call (the first
/// one wins), and the flag that then stops a benchmark (Ctrl-C sets it
/// too); shared with the binding that runs the missions.
#[derive(Debug, Default)]
pub(crate) struct Failure {
    error: Mutex<Option<PyErr>>,
    stop: AtomicBool,
}

impl Failure {
    /// Keeps `err` unless an earlier one is there, and raises the stop flag.
    fn store(&self, err: PyErr) {
        let mut slot = self.error.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if slot.is_none() {
            *slot = Some(err);
        }
        self.stop.store(true, Ordering::Relaxed);
    }

    /// The stored exception, if any (taken out).
    pub(crate) fn take(&self) -> Option<PyErr> {
        self.error.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).take()
    }

    /// The flag a benchmark checks before each mission.
    pub(crate) fn stop_flag(&self) -> &AtomicBool {
        &self.stop
    }
}

/// A [`Failure`] shared between the binding and its Python planners.
pub(crate) type ErrorSlot = Arc<Failure>;

/// How far (cells) the first / last route point may be from the start / goal.
const ENDPOINT_TOLERANCE: Real = 1e-6;

/// A planner implemented by a Python object with a `plan` method.
pub(crate) struct PyPlanner {
    object: Py<PyAny>,
    run_seed: u64,
    calls: u64,
    error: ErrorSlot,
}

impl std::fmt::Debug for PyPlanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PyPlanner").field("run_seed", &self.run_seed).field("calls", &self.calls).finish()
    }
}

impl PyPlanner {
    /// Wraps `object` for one mission (or one query) seeded by `run_seed`;
    /// call `i` receives `derive_seed(run_seed, PythonPlanner, i)`.
    pub(crate) fn new(object: Py<PyAny>, run_seed: u64, error: ErrorSlot) -> Self {
        Self { object, run_seed, calls: 0, error }
    }

    fn fail(&self, err: PyErr, what: &str) -> PlanError {
        self.error.store(err);
        PlanError::InvalidParameter {
            name: "python planner".into(),
            value: what.into(),
            expected: "a valid route (see the raised exception)".into(),
        }
    }
}

/// Checks that `object` can serve as a planner: it has a callable `plan`.
pub(crate) fn check_planner_object(object: &Bound<'_, PyAny>) -> PyResult<()> {
    match object.getattr("plan") {
        Ok(plan) if plan.is_callable() => Ok(()),
        _ => {
            let type_name = object.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
            Err(PyTypeError::new_err(format!(
                "planner must be a planner name or an object with a plan(local_map, start, goal, seed) method, \
                 got {type_name}"
            )))
        }
    }
}

/// The name a Python planner gets in records: its `name` attribute when that
/// is a string, else its type's name.
pub(crate) fn planner_object_name(object: &Bound<'_, PyAny>) -> String {
    if let Ok(name) = object.getattr("name")
        && let Ok(name) = name.extract::<String>()
    {
        return name;
    }
    object.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "python".into())
}

/// The blocked cells of `checker` on a `width × height` grid, tested at
/// every cell centre, row-major.
fn rasterise(checker: &dyn CollisionChecker, width: usize, height: usize) -> Vec<bool> {
    let mut cells = Vec::with_capacity(width * height);
    for row in 0..height {
        for col in 0..width {
            cells.push(!checker.is_free(Point::new(col as Real + 0.5, row as Real + 0.5)));
        }
    }
    cells
}

/// Converts the planner's return value into points: an `(N, 2)` array of
/// finite floats, N ≥ 2.
fn route_from_py(value: &Bound<'_, PyAny>) -> PyResult<Vec<Point>> {
    let py = value.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let array = py
        .import("numpy")?
        .call_method("asarray", (value,), Some(&kwargs))
        .map_err(|err| value_error(format!("python planner route must be a sequence of (x, y) points: {err}")))?;
    let untyped = array.cast::<PyUntypedArray>()?;
    let shape = untyped.shape().to_vec();
    if shape.len() != 2 || shape[1] != 2 || shape[0] < 2 {
        return Err(value_error(format!(
            "python planner route must have shape (N, 2) with N >= 2, got shape {shape:?}"
        )));
    }
    let typed: PyReadonlyArray2<'_, f64> = array.extract()?;
    let view = typed.as_array();
    let mut points = Vec::with_capacity(shape[0]);
    for (i, row) in view.rows().into_iter().enumerate() {
        let (x, y) = (row[0], row[1]);
        if !(x.is_finite() && y.is_finite()) {
            return Err(value_error(format!("python planner route point {i} is not finite: ({x}, {y})")));
        }
        points.push(Point::new(x, y));
    }
    Ok(points)
}

/// Snaps the ends to the exact start and goal, splits edges longer than
/// `range` and checks every edge on `checker`.
fn validate_route(mut route: Vec<Point>, req: &PlanRequest<'_>) -> PyResult<Vec<Point>> {
    let (first, last) = (route[0], route[route.len() - 1]);
    if (first - req.start).norm() > ENDPOINT_TOLERANCE {
        return Err(value_error(format!(
            "python planner route must start at the start ({}, {}), got ({}, {})",
            req.start.x, req.start.y, first.x, first.y
        )));
    }
    if (last - req.goal).norm() > ENDPOINT_TOLERANCE {
        return Err(value_error(format!(
            "python planner route must end at the goal ({}, {}), got ({}, {})",
            req.goal.x, req.goal.y, last.x, last.y
        )));
    }
    route[0] = req.start;
    let end = route.len() - 1;
    route[end] = req.goal;
    let mut split = vec![route[0]];
    for w in route.windows(2) {
        let (a, b) = (w[0], w[1]);
        let pieces = ((b - a).norm() / req.range).ceil().max(1.0) as usize;
        for k in 1..pieces {
            split.push(a + (b - a) * (k as Real / pieces as Real));
        }
        split.push(b);
    }
    for (i, w) in split.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        // The first edge may leave a freshly inflated margin with the exact footprint (SPEC §12).
        let free = if i == 0 && !req.checker.is_free(a) {
            req.checker.is_free_exact(a) && req.checker.segment_free_exact(a, b)
        } else {
            req.checker.segment_free(a, b)
        };
        if !free {
            return Err(PlanningError::new_err(format!(
                "python planner route edge {i} ({}, {}) -> ({}, {}) crosses the local map",
                a.x, a.y, b.x, b.y
            )));
        }
    }
    Ok(split)
}

impl Planner for PyPlanner {
    fn name(&self) -> &'static str {
        "python"
    }

    fn info(&self) -> PlannerInfo {
        PlannerInfo {
            name: "python",
            summary: "a planner written in Python, called with the inflated local map",
            reference: "SPEC §12 Python planners",
            params: Vec::new(),
        }
    }

    fn plan(&mut self, req: &PlanRequest<'_>, _rng: &mut dyn rand::Rng) -> Result<Plan, PlanError> {
        req.validate()?;
        let started = Instant::now();
        let index = self.calls;
        self.calls += 1;
        let seed = derive_seed(self.run_seed, StreamId::PythonPlanner, index);
        let width = req.bounds.max.x.max(0.0) as usize;
        let height = req.bounds.max.y.max(0.0) as usize;
        let cells = rasterise(req.checker, width, height);
        let result = Python::attach(|py| -> PyResult<Vec<Point>> {
            let grid = Array2::from_shape_vec((height, width), cells)
                .map_err(|err| value_error(format!("local map does not fit its shape: {err}")))?;
            let local_map = PyArray2::from_owned_array(py, grid);
            local_map.readwrite().make_nonwriteable();
            let start = (req.start.x, req.start.y);
            let goal = (req.goal.x, req.goal.y);
            let value = self.object.bind(py).call_method1("plan", (local_map, start, goal, seed))?;
            route_from_py(&value)
        });
        let route = match result {
            Ok(route) => route,
            // The planner's own PlanningError is a failure to plan, as a built-in's is.
            Err(err) if Python::attach(|py| err.is_instance_of::<PlanningError>(py)) => {
                let message = Python::attach(|py| err.value(py).to_string());
                return Err(PlanError::NoRoute { message: format!("python planner: {message}") });
            }
            Err(err) => return Err(self.fail(err, "exception")),
        };
        let route = match validate_route(route, req) {
            Ok(route) => route,
            Err(err) => return Err(self.fail(err, "route")),
        };
        let stats = PlanStats {
            iterations: 0,
            tree_size: 0,
            collision_checks: route.len() as u64,
            time_s: started.elapsed().as_secs_f64(),
        };
        Ok(Plan { route, stats, tree: None })
    }
}
