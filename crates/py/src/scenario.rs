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

    /// Re-prepares a modified copy of the resolved scenario on the same map;
    /// sim checks the new value (its range, and start and goal on the map),
    /// and the `ValueError` names the Python `attribute` first.
    fn rebuild(&mut self, attribute: &str, edit: impl FnOnce(&mut indoorsim_sim::Scenario)) -> PyResult<()> {
        let mut scenario = self.scenario().clone();
        edit(&mut scenario);
        let grid = self.inner.prepared.world().grid().clone();
        let prepared =
            Prepared::new(scenario, grid).map_err(|err| PyValueError::new_err(format!("{attribute}: {err}")))?;
        self.inner = Arc::new(prepared);
        Ok(())
    }
}

/// A Python int as a count; a negative one is a `ValueError` naming `attribute`.
fn count(attribute: &str, value: i64) -> PyResult<u64> {
    u64::try_from(value)
        .map_err(|_| PyValueError::new_err(format!("{attribute} must be a non-negative integer, got {value}")))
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
        self.rebuild("start", |s| s.start = Point::new(start.0, start.1))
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
        self.rebuild("goal", |s| s.goal = Point::new(goal.0, goal.1))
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
        self.rebuild("robot_radius", |s| s.robot.radius = radius)
    }

    /// Robot linear speed, cells/s.
    #[getter]
    fn get_robot_speed(&self) -> Real {
        self.scenario().robot.speed
    }

    /// Replaces the linear speed (cells/s; its range as in ``scenarios --show``).
    #[setter]
    fn set_robot_speed(&mut self, speed: Real) -> PyResult<()> {
        self.rebuild("robot_speed", |s| s.robot.speed = speed)
    }

    /// Robot angular speed turning in place, rad/s.
    #[getter]
    fn get_robot_angular_speed(&self) -> Real {
        self.scenario().robot.angular_speed
    }

    /// Replaces the angular speed (rad/s; its range as in ``scenarios --show``).
    #[setter]
    fn set_robot_angular_speed(&mut self, angular_speed: Real) -> PyResult<()> {
        self.rebuild("robot_angular_speed", |s| s.robot.angular_speed = angular_speed)
    }

    /// Sensor maximum range, cells.
    #[getter]
    fn get_sensor_range(&self) -> Real {
        self.scenario().sensor.max_range
    }

    /// Replaces the sensor maximum range (cells; its range as in ``scenarios --show``).
    #[setter]
    fn set_sensor_range(&mut self, range: Real) -> PyResult<()> {
        self.rebuild("sensor_range", |s| s.sensor.max_range = range)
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
        self.rebuild("sensor_model", |s| s.sensor.model = model)
    }

    /// Planner edge length λ, cells.
    #[getter]
    fn get_planner_range(&self) -> Real {
        self.scenario().planner.range
    }

    /// Replaces the planner edge length λ (cells; its range as in ``scenarios --show``).
    #[setter]
    fn set_planner_range(&mut self, range: Real) -> PyResult<()> {
        self.rebuild("planner_range", |s| s.planner.range = range)
    }

    /// Planner goal bias, a probability.
    #[getter]
    fn get_goal_bias(&self) -> Real {
        self.scenario().planner.goal_bias
    }

    /// Replaces the goal bias (a probability in ``[0, 1]``).
    #[setter]
    fn set_goal_bias(&mut self, bias: Real) -> PyResult<()> {
        self.rebuild("goal_bias", |s| s.planner.goal_bias = bias)
    }

    /// Sample budget per planner call.
    #[getter]
    fn get_max_samples(&self) -> u64 {
        self.scenario().planner.max_samples
    }

    /// Replaces the sample budget per planner call (an integer >= 1).
    #[setter]
    fn set_max_samples(&mut self, samples: i64) -> PyResult<()> {
        let samples = count("max_samples", samples)?;
        self.rebuild("max_samples", |s| s.planner.max_samples = samples)
    }

    /// Refinement samples after the first solution (RRT*, RRT-Dynamic).
    #[getter]
    fn get_refine_samples(&self) -> u64 {
        self.scenario().planner.refine_samples
    }

    /// Replaces the refinement samples after the first solution (an integer >= 0).
    #[setter]
    fn set_refine_samples(&mut self, samples: i64) -> PyResult<()> {
        let samples = count("refine_samples", samples)?;
        self.rebuild("refine_samples", |s| s.planner.refine_samples = samples)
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
