//! `indoorsim.Scenario`: a resolved scenario prepared on its map, plus the
//! functions that make one (`scenario`, `load_scenario`, `scenarios`).
//!
//! The pyclass keeps the [`PreparedScenario`] (world, sensor, optimal-path
//! yardstick) behind an [`Arc`], so missions and benchmarks borrow it without
//! the GIL, and a second [`RangeSensor`] of the same model for missions run
//! by the bindings themselves (the prepared one is private to the runner).
//! Changing the start, goal, robot, sensor or planner values rebuilds both
//! from the modified resolved scenario and the same map.

use std::path::Path;
use std::sync::Arc;

use indoorsim_sim::{OccupancyGrid, Point, PreparedScenario, Real, SensorModel, SimError, builtin_scenarios};
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;

use crate::errors::sim_error_to_py;
use crate::map::Map;

/// What a mission needs besides the planner: the prepared scenario (world,
/// sensor, mission configuration and yardstick).
#[derive(Debug)]
pub(crate) struct Prepared {
    /// The prepared scenario.
    pub(crate) prepared: PreparedScenario,
}

impl Prepared {
    /// Prepares `scenario` on `grid` (placement checks, sensor, optimum).
    fn new(scenario: indoorsim_sim::Scenario, grid: OccupancyGrid) -> Result<Self, SimError> {
        Ok(Self { prepared: PreparedScenario::new(scenario, grid)? })
    }
}

/// A mission scenario: map, start, goal, robot, sensor and planner
/// parameters, resolved (cells, cells/s, rad/s, seconds) and checked against
/// its map.
///
/// ``start``, ``goal``, ``robot_radius``, ``robot_speed``,
/// ``robot_angular_speed``, ``sensor_range``, ``sensor_model``,
/// ``planner_range``, ``goal_bias``, ``max_samples`` and ``refine_samples``
/// can be replaced; the scenario is then re-checked and re-prepared
/// (``ValueError`` naming the attribute if the new value is out of range or
/// does not fit the map). The other values are read-only.
#[pyclass(module = "indoorsim", name = "Scenario")]
#[derive(Debug)]
pub struct PyScenario {
    pub(crate) inner: Arc<Prepared>,
}

impl PyScenario {
    fn scenario(&self) -> &indoorsim_sim::Scenario {
        self.inner.prepared.scenario()
    }

    /// Re-prepares a modified copy of the resolved scenario on the same map.
    fn rebuild(&mut self, edit: impl FnOnce(&mut indoorsim_sim::Scenario)) -> PyResult<()> {
        let mut scenario = self.scenario().clone();
        edit(&mut scenario);
        let grid = self.inner.prepared.world().grid().clone();
        self.inner = Arc::new(Prepared::new(scenario, grid).map_err(sim_error_to_py)?);
        Ok(())
    }
}

/// Checks that a point given from Python is finite.
fn finite_point(name: &str, (x, y): (Real, Real)) -> PyResult<Point> {
    if x.is_finite() && y.is_finite() {
        Ok(Point::new(x, y))
    } else {
        Err(PyValueError::new_err(format!("{name} must be finite, got ({x}, {y})")))
    }
}

/// Checks that a value given from Python is finite and `> 0`.
fn positive(name: &str, value: Real) -> PyResult<Real> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PyValueError::new_err(format!("{name} must be > 0 and finite, got {value}")))
    }
}

/// Checks that a count given from Python is at least `min`.
fn count(name: &str, value: i64, min: u64) -> PyResult<u64> {
    match u64::try_from(value) {
        Ok(v) if v >= min => Ok(v),
        _ => Err(PyValueError::new_err(format!("{name} must be an integer >= {min}, got {value}"))),
    }
}

#[pymethods]
impl PyScenario {
    /// Short name (``"A"``, or the file stem).
    #[getter]
    fn name(&self) -> String {
        self.scenario().name.clone()
    }

    /// One-line description.
    #[getter]
    fn description(&self) -> String {
        self.scenario().description.clone()
    }

    /// Start position ``(x, y)``, cells; the robot starts with heading 0.
    #[getter]
    fn get_start(&self) -> (Real, Real) {
        let p = self.scenario().start;
        (p.x, p.y)
    }

    /// Replaces the start (cells) and re-checks it against the map.
    #[setter]
    fn set_start(&mut self, start: (Real, Real)) -> PyResult<()> {
        let start = finite_point("start", start)?;
        self.rebuild(|s| s.start = start)
    }

    /// Goal position ``(x, y)``, cells.
    #[getter]
    fn get_goal(&self) -> (Real, Real) {
        let p = self.scenario().goal;
        (p.x, p.y)
    }

    /// Replaces the goal (cells) and re-checks it against the map.
    #[setter]
    fn set_goal(&mut self, goal: (Real, Real)) -> PyResult<()> {
        let goal = finite_point("goal", goal)?;
        self.rebuild(|s| s.goal = goal)
    }

    /// Goal tolerance, cells.
    #[getter]
    fn goal_tolerance(&self) -> Real {
        self.scenario().goal_tolerance
    }

    /// Robot footprint radius, cells (0 = point robot).
    #[getter]
    fn get_robot_radius(&self) -> Real {
        self.scenario().robot.radius
    }

    /// Replaces the robot radius (cells, finite, >= 0) and re-checks start
    /// and goal with the new footprint.
    #[setter]
    fn set_robot_radius(&mut self, radius: Real) -> PyResult<()> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(PyValueError::new_err(format!("robot_radius must be >= 0 and finite, got {radius}")));
        }
        self.rebuild(|s| s.robot.radius = radius)
    }

    /// Robot linear speed, cells/s.
    #[getter]
    fn get_robot_speed(&self) -> Real {
        self.scenario().robot.speed
    }

    /// Replaces the linear speed (cells/s, finite, > 0).
    #[setter]
    fn set_robot_speed(&mut self, speed: Real) -> PyResult<()> {
        let speed = positive("robot_speed", speed)?;
        self.rebuild(|s| s.robot.speed = speed)
    }

    /// Robot angular speed turning in place, rad/s.
    #[getter]
    fn get_robot_angular_speed(&self) -> Real {
        self.scenario().robot.angular_speed
    }

    /// Replaces the angular speed (rad/s, finite, > 0).
    #[setter]
    fn set_robot_angular_speed(&mut self, angular_speed: Real) -> PyResult<()> {
        let angular_speed = positive("robot_angular_speed", angular_speed)?;
        self.rebuild(|s| s.robot.angular_speed = angular_speed)
    }

    /// Sensor maximum range, cells.
    #[getter]
    fn get_sensor_range(&self) -> Real {
        self.scenario().sensor.max_range
    }

    /// Replaces the sensor maximum range (cells, finite, > 0).
    #[setter]
    fn set_sensor_range(&mut self, range: Real) -> PyResult<()> {
        let range = positive("sensor_range", range)?;
        self.rebuild(|s| s.sensor.max_range = range)
    }

    /// Sensor model, ``"beams"`` or ``"bins"``.
    #[getter]
    fn get_sensor_model(&self) -> &'static str {
        self.scenario().sensor.model.as_str()
    }

    /// Replaces the sensor model (``"beams"`` or ``"bins"``).
    #[setter]
    fn set_sensor_model(&mut self, model: &str) -> PyResult<()> {
        let model = SensorModel::from_name(model).ok_or_else(|| {
            PyValueError::new_err(format!("sensor_model must be \"beams\" or \"bins\", got {model:?}"))
        })?;
        self.rebuild(|s| s.sensor.model = model)
    }

    /// Planner edge length λ, cells.
    #[getter]
    fn get_planner_range(&self) -> Real {
        self.scenario().planner.range
    }

    /// Replaces the planner edge length λ (cells, finite, > 0).
    #[setter]
    fn set_planner_range(&mut self, range: Real) -> PyResult<()> {
        let range = positive("planner_range", range)?;
        self.rebuild(|s| s.planner.range = range)
    }

    /// Planner goal bias, a probability.
    #[getter]
    fn get_goal_bias(&self) -> Real {
        self.scenario().planner.goal_bias
    }

    /// Replaces the goal bias (a probability in ``[0, 1]``).
    #[setter]
    fn set_goal_bias(&mut self, bias: Real) -> PyResult<()> {
        if !(0.0..=1.0).contains(&bias) {
            return Err(PyValueError::new_err(format!("goal_bias must be between 0 and 1, got {bias}")));
        }
        self.rebuild(|s| s.planner.goal_bias = bias)
    }

    /// Sample budget per planner call.
    #[getter]
    fn get_max_samples(&self) -> u64 {
        self.scenario().planner.max_samples
    }

    /// Replaces the sample budget per planner call (an integer >= 1).
    #[setter]
    fn set_max_samples(&mut self, samples: i64) -> PyResult<()> {
        let samples = count("max_samples", samples, 1)?;
        self.rebuild(|s| s.planner.max_samples = samples)
    }

    /// Refinement samples after the first solution (RRT*, RRT-Dynamic).
    #[getter]
    fn get_refine_samples(&self) -> u64 {
        self.scenario().planner.refine_samples
    }

    /// Replaces the refinement samples after the first solution (an integer >= 0).
    #[setter]
    fn set_refine_samples(&mut self, samples: i64) -> PyResult<()> {
        let samples = count("refine_samples", samples, 0)?;
        self.rebuild(|s| s.planner.refine_samples = samples)
    }

    /// Number of moving obstacles.
    #[getter]
    fn movers(&self) -> usize {
        self.scenario().movers.len()
    }

    /// The scenario's map (a copy of the ground truth).
    #[getter]
    fn map(&self) -> Map {
        Map::from_grid(self.inner.prepared.world().grid().clone())
    }

    /// Length of the optimal any-angle path on the inflated global map,
    /// cells, or ``None`` when the goal is unreachable.
    #[getter]
    fn optimal_length(&self) -> Option<Real> {
        self.inner.prepared.optimal_length()
    }

    /// The resolved scenario as TOML with every default filled in.
    fn to_toml(&self) -> String {
        self.scenario().to_toml()
    }

    /// ``Scenario(name=…, start=(…), goal=(…), robot_radius=…)``.
    fn __repr__(&self) -> String {
        let s = self.scenario();
        format!(
            "Scenario(name={:?}, start=({}, {}), goal=({}, {}), robot_radius={})",
            s.name, s.start.x, s.start.y, s.goal.x, s.goal.y, s.robot.radius
        )
    }
}

/// Prepares a built-in scenario by name (``"A"``, ``"B"``, …).
fn builtin(name: &str) -> Result<Prepared, SimError> {
    Ok(Prepared { prepared: PreparedScenario::load_builtin(name)? })
}

/// Prepares the scenario file at `path` (its map path is relative to it).
fn from_file(path: &Path) -> Result<Prepared, SimError> {
    Ok(Prepared { prepared: PreparedScenario::load_file(path)? })
}

/// The built-in scenario ``name`` (see ``scenarios()``), prepared on its map.
///
/// Raises ``ValueError`` for an unknown name.
#[pyfunction]
pub(crate) fn scenario(py: Python<'_>, name: &str) -> PyResult<PyScenario> {
    let prepared = py.detach(|| builtin(name)).map_err(sim_error_to_py)?;
    Ok(PyScenario { inner: Arc::new(prepared) })
}

/// Loads a scenario TOML file and its map.
///
/// Raises ``FileNotFoundError`` when the file or its map does not exist and
/// ``ValueError`` for anything wrong inside them (same messages as the CLI).
#[pyfunction]
pub(crate) fn load_scenario(py: Python<'_>, path: std::path::PathBuf) -> PyResult<PyScenario> {
    if !path.exists() {
        return Err(PyFileNotFoundError::new_err(format!("scenario {}: no such file", path.display())));
    }
    let prepared = py.detach(|| from_file(&path)).map_err(sim_error_to_py)?;
    Ok(PyScenario { inner: Arc::new(prepared) })
}

/// The names of the built-in scenarios, in order.
#[pyfunction]
pub(crate) fn scenarios() -> Vec<&'static str> {
    builtin_scenarios().names()
}
