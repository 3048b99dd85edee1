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

use indoorsim_sim::{
    LocalMapKind, OccupancyGrid, PreparedScenario, Preset, Real, SensorModel, SimError, UnknownCells, builtin_scenarios,
};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::convert;
use crate::errors::{file_not_found, sim_error_to_py, value_error, warn_scenario};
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
/// ``name``, ``map``, ``start``, ``goal``, ``robot_radius``, ``robot_speed``,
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

    /// Prepares `scenario` on `grid` and issues its warnings.
    pub(crate) fn prepare(py: Python<'_>, scenario: indoorsim_sim::Scenario, grid: OccupancyGrid) -> PyResult<Self> {
        let prepared = py.detach(|| Prepared::new(scenario, grid)).map_err(sim_error_to_py)?;
        warn_scenario(py, prepared.prepared.scenario())?;
        Ok(Self { inner: Arc::new(prepared) })
    }

    /// Re-prepares a modified copy of the resolved scenario on the same map;
    /// sim checks the new value (its range, and start and goal on the map),
    /// and the `ValueError` names the Python `attribute` first. The new
    /// scenario's warnings are issued.
    fn rebuild(
        &mut self,
        py: Python<'_>,
        attribute: &str,
        edit: impl FnOnce(&mut indoorsim_sim::Scenario),
    ) -> PyResult<()> {
        let grid = self.inner.prepared.world().grid().clone();
        self.rebuild_on(py, attribute, grid, edit)
    }

    /// [`PyScenario::rebuild`] on another map.
    fn rebuild_on(
        &mut self,
        py: Python<'_>,
        attribute: &str,
        grid: OccupancyGrid,
        edit: impl FnOnce(&mut indoorsim_sim::Scenario),
    ) -> PyResult<()> {
        let mut scenario = self.scenario().clone();
        edit(&mut scenario);
        let prepared =
            py.detach(|| Prepared::new(scenario, grid)).map_err(|err| value_error(format!("{attribute}: {err}")))?;
        warn_scenario(py, prepared.prepared.scenario())?;
        self.inner = Arc::new(prepared);
        Ok(())
    }
}

/// A Python int as a count; a negative one is a `ValueError` naming `attribute`.
fn count(attribute: &str, value: i64) -> PyResult<u64> {
    u64::try_from(value).map_err(|_| value_error(format!("{attribute} must be a non-negative integer, got {value}")))
}

/// Rebuilds a pickled scenario (see `Scenario.__reduce__`): the canonical
/// TOML, the file label, the map path and the map.
#[pyfunction]
pub(crate) fn _scenario_from_pickle(
    py: Python<'_>,
    canonical: &str,
    file: &str,
    map_path: std::path::PathBuf,
    map: &Map,
) -> PyResult<PyScenario> {
    let grid = map.grid().clone();
    let resolution = grid.georef().map(|g| g.resolution);
    let scenario = indoorsim_sim::Scenario::from_canonical(canonical, file, &map_path, resolution)
        .map_err(|err| sim_error_to_py(err.into()))?;
    let prepared = py.detach(|| Prepared::new(scenario, grid)).map_err(sim_error_to_py)?;
    Ok(PyScenario { inner: Arc::new(prepared) })
}

#[pymethods]
impl PyScenario {
    /// A scenario on ``map`` from ``start`` to ``goal`` (cells, any
    /// length-2 sequence), named ``name``, for a robot of ``robot_radius``
    /// cells (0, the default, warns: a point robot can collide), with every
    /// other value at its default (``scenarios --show``); change them
    /// through the attributes.
    ///
    /// Raises ``ValueError`` for a start or goal outside the map or blocked,
    /// or a bad name.
    #[new]
    #[pyo3(signature = (map, start, goal, *, name = "scenario", robot_radius = 0.0))]
    fn new(
        py: Python<'_>,
        map: &Map,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        name: &str,
        robot_radius: Real,
    ) -> PyResult<Self> {
        let (start, goal) = (convert::point("start", start)?, convert::point("goal", goal)?);
        let grid = map.grid().clone();
        let mut scenario = indoorsim_sim::Scenario::on_map(name, start, goal, grid.georef().map(|g| g.resolution))
            .map_err(|err| sim_error_to_py(err.into()))?;
        scenario.robot.radius = robot_radius;
        Self::prepare(py, scenario, grid)
    }

    /// Short name (``"A"``, or the file stem): the ``scenario`` of records
    /// and summaries, so variants of one scenario are told apart by it.
    #[getter]
    fn get_name(&self) -> String {
        self.scenario().name.clone()
    }

    /// Renames the scenario (non-empty, one line).
    #[setter]
    fn set_name(&mut self, py: Python<'_>, name: String) -> PyResult<()> {
        self.rebuild(py, "name", |s| s.name = name)
    }

    /// One-line description.
    #[getter]
    fn description(&self) -> String {
        self.scenario().description.clone()
    }

    /// The preset whose values filled the keys the scenario left unset:
    /// ``"seed"`` (every round-2 behaviour off) or ``"realistic"``.
    #[getter]
    fn preset(&self) -> &'static str {
        self.scenario().preset.name()
    }

    /// Start position ``(x, y)``, cells; the robot starts with heading 0.
    #[getter]
    fn get_start(&self) -> (Real, Real) {
        let p = self.scenario().start;
        (p.x, p.y)
    }

    /// Replaces the start (cells) and re-checks it against the map.
    #[setter]
    fn set_start(&mut self, py: Python<'_>, start: &Bound<'_, PyAny>) -> PyResult<()> {
        let start = convert::point("start", start)?;
        self.rebuild(py, "start", |s| s.start = start)
    }

    /// Goal position ``(x, y)``, cells.
    #[getter]
    fn get_goal(&self) -> (Real, Real) {
        let p = self.scenario().goal;
        (p.x, p.y)
    }

    /// Replaces the goal (cells) and re-checks it against the map.
    #[setter]
    fn set_goal(&mut self, py: Python<'_>, goal: &Bound<'_, PyAny>) -> PyResult<()> {
        let goal = convert::point("goal", goal)?;
        self.rebuild(py, "goal", |s| s.goal = goal)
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
    fn set_robot_radius(&mut self, py: Python<'_>, radius: Real) -> PyResult<()> {
        self.rebuild(py, "robot_radius", |s| s.robot.radius = radius)
    }

    /// Robot linear speed, cells/s.
    #[getter]
    fn get_robot_speed(&self) -> Real {
        self.scenario().robot.speed
    }

    /// Replaces the linear speed (cells/s; its range as in ``scenarios --show``).
    #[setter]
    fn set_robot_speed(&mut self, py: Python<'_>, speed: Real) -> PyResult<()> {
        self.rebuild(py, "robot_speed", |s| s.robot.speed = speed)
    }

    /// Robot angular speed turning in place, rad/s.
    #[getter]
    fn get_robot_angular_speed(&self) -> Real {
        self.scenario().robot.angular_speed
    }

    /// Replaces the angular speed (rad/s; its range as in ``scenarios --show``).
    #[setter]
    fn set_robot_angular_speed(&mut self, py: Python<'_>, angular_speed: Real) -> PyResult<()> {
        self.rebuild(py, "robot_angular_speed", |s| s.robot.angular_speed = angular_speed)
    }

    /// Sensor maximum range, cells.
    #[getter]
    fn get_sensor_range(&self) -> Real {
        self.scenario().sensor.max_range
    }

    /// Replaces the sensor maximum range (cells; its range as in ``scenarios --show``).
    #[setter]
    fn set_sensor_range(&mut self, py: Python<'_>, range: Real) -> PyResult<()> {
        self.rebuild(py, "sensor_range", |s| s.sensor.max_range = range)
    }

    /// Sensor model, ``"beams"`` or ``"bins"``.
    #[getter]
    fn get_sensor_model(&self) -> &'static str {
        self.scenario().sensor.model.as_str()
    }

    /// Replaces the sensor model (``"beams"`` or ``"bins"``).
    #[setter]
    fn set_sensor_model(&mut self, py: Python<'_>, model: &str) -> PyResult<()> {
        let model = SensorModel::from_name(model)
            .ok_or_else(|| value_error(format!("sensor_model must be \"beams\" or \"bins\", got {model:?}")))?;
        self.rebuild(py, "sensor_model", |s| s.sensor.model = model)
    }

    /// Sensing while moving: scans per simulated second during turns and
    /// travel (``None`` = off, the seed mode).
    #[getter]
    fn get_sensor_rate_hz(&self) -> Option<Real> {
        self.scenario().sensor.rate_hz
    }

    /// Replaces the sensing-while-moving rate (Hz, ``None`` = off; its range
    /// as in ``scenarios --show``).
    #[setter]
    fn set_sensor_rate_hz(&mut self, py: Python<'_>, rate_hz: Option<Real>) -> PyResult<()> {
        self.rebuild(py, "sensor_rate_hz", |s| s.sensor.rate_hz = rate_hz)
    }

    /// Range noise: standard deviation of each reading's distance, cells (0 = exact).
    #[getter]
    fn get_sensor_range_sigma(&self) -> Real {
        self.scenario().sensor.range_sigma
    }

    /// Replaces the range noise (cells; its range as in ``scenarios --show``).
    #[setter]
    fn set_sensor_range_sigma(&mut self, py: Python<'_>, sigma: Real) -> PyResult<()> {
        self.rebuild(py, "sensor_range_sigma", |s| s.sensor.range_sigma = sigma)
    }

    /// Probability that a reading is lost.
    #[getter]
    fn get_sensor_dropout(&self) -> Real {
        self.scenario().sensor.dropout
    }

    /// Replaces the dropout probability (in [0, 1]).
    #[setter]
    fn set_sensor_dropout(&mut self, py: Python<'_>, dropout: Real) -> PyResult<()> {
        self.rebuild(py, "sensor_dropout", |s| s.sensor.dropout = dropout)
    }

    /// Probability that a reading is a spurious nearer return.
    #[getter]
    fn get_sensor_false_hit(&self) -> Real {
        self.scenario().sensor.false_hit
    }

    /// Replaces the false-hit probability (in [0, 1]).
    #[setter]
    fn set_sensor_false_hit(&mut self, py: Python<'_>, false_hit: Real) -> PyResult<()> {
        self.rebuild(py, "sensor_false_hit", |s| s.sensor.false_hit = false_hit)
    }

    /// What scans teach the local map: ``"hits"`` (the seed mode) or
    /// ``"log_odds"`` (SPEC §13: carving along each beam, tri-state cells).
    #[getter]
    fn get_local_map_model(&self) -> &'static str {
        self.scenario().local_map.model.as_str()
    }

    /// Replaces the local-map model (``"hits"`` or ``"log_odds"``).
    #[setter]
    fn set_local_map_model(&mut self, py: Python<'_>, model: &str) -> PyResult<()> {
        let model = LocalMapKind::from_name(model)
            .ok_or_else(|| value_error(format!("local_map_model must be \"hits\" or \"log_odds\", got {model:?}")))?;
        self.rebuild(py, "local_map_model", |s| s.local_map.model = model)
    }

    /// What planning makes of a log-odds map's unknown cells: ``"free"``
    /// (the seed's optimism) or ``"blocked"`` (within a scan's reach).
    #[getter]
    fn get_planner_unknown(&self) -> &'static str {
        self.scenario().planner.unknown.name()
    }

    /// Replaces the unknown-cell rule (``"free"``, or ``"blocked"`` with
    /// ``local_map_model = "log_odds"``).
    #[setter]
    fn set_planner_unknown(&mut self, py: Python<'_>, unknown: &str) -> PyResult<()> {
        let unknown = match unknown {
            "free" => UnknownCells::Free,
            "blocked" => UnknownCells::Blocked,
            other => {
                return Err(value_error(format!("planner_unknown must be \"free\" or \"blocked\", got {other:?}")));
            }
        };
        self.rebuild(py, "planner_unknown", |s| s.planner.unknown = unknown)
    }

    /// Motion model (SPEC §13): ``"turn_and_travel"`` (the seed mode) or
    /// ``"turn_while_travel"`` (pure pursuit, exact arcs).
    #[getter]
    fn get_robot_motion(&self) -> &'static str {
        self.scenario().motion.model.as_str()
    }

    /// Replaces the motion model.
    #[setter]
    fn set_robot_motion(&mut self, py: Python<'_>, motion: &str) -> PyResult<()> {
        let model = match motion {
            "turn_and_travel" => indoorsim_sim::MotionKind::TurnAndTravel,
            "turn_while_travel" => indoorsim_sim::MotionKind::TurnWhileTravel,
            _ => {
                return Err(value_error(format!(
                    "robot_motion must be \"turn_and_travel\" or \"turn_while_travel\", got {motion:?}"
                )));
            }
        };
        self.rebuild(py, "robot_motion", |s| s.motion.model = model)
    }

    /// Pure-pursuit lookahead, cells (``None`` = λ/2).
    #[getter]
    fn get_robot_lookahead(&self) -> Option<Real> {
        self.scenario().motion.lookahead
    }

    /// Replaces the lookahead (cells, ``None`` = λ/2).
    #[setter]
    fn set_robot_lookahead(&mut self, py: Python<'_>, lookahead: Option<Real>) -> PyResult<()> {
        self.rebuild(py, "robot_lookahead", |s| s.motion.lookahead = lookahead)
    }

    /// Turn-while-travel control steps per simulated second.
    #[getter]
    fn get_robot_control_hz(&self) -> Real {
        self.scenario().motion.control_hz
    }

    /// Replaces the control rate (Hz).
    #[setter]
    fn set_robot_control_hz(&mut self, py: Python<'_>, control_hz: Real) -> PyResult<()> {
        self.rebuild(py, "robot_control_hz", |s| s.motion.control_hz = control_hz)
    }

    /// Turn noise, rad per rad turned (standard deviation; 0 = exact).
    #[getter]
    fn get_robot_turn_sigma(&self) -> Real {
        self.scenario().motion.turn_sigma
    }

    /// Replaces the turn noise.
    #[setter]
    fn set_robot_turn_sigma(&mut self, py: Python<'_>, sigma: Real) -> PyResult<()> {
        self.rebuild(py, "robot_turn_sigma", |s| s.motion.turn_sigma = sigma)
    }

    /// Speed noise, fraction of the commanded speed (standard deviation; 0 = exact).
    #[getter]
    fn get_robot_travel_sigma(&self) -> Real {
        self.scenario().motion.travel_sigma
    }

    /// Replaces the speed noise.
    #[setter]
    fn set_robot_travel_sigma(&mut self, py: Python<'_>, sigma: Real) -> PyResult<()> {
        self.rebuild(py, "robot_travel_sigma", |s| s.motion.travel_sigma = sigma)
    }

    /// Heading drift while driving, rad per cell (standard deviation; 0 = exact).
    #[getter]
    fn get_robot_heading_drift(&self) -> Real {
        self.scenario().motion.heading_drift
    }

    /// Replaces the heading drift.
    #[setter]
    fn set_robot_heading_drift(&mut self, py: Python<'_>, drift: Real) -> PyResult<()> {
        self.rebuild(py, "robot_heading_drift", |s| s.motion.heading_drift = drift)
    }

    /// Distance within which a control point counts as reached, cells.
    #[getter]
    fn get_robot_waypoint_tolerance(&self) -> Real {
        self.scenario().motion.waypoint_tolerance
    }

    /// Replaces the waypoint tolerance (cells).
    #[setter]
    fn set_robot_waypoint_tolerance(&mut self, py: Python<'_>, tolerance: Real) -> PyResult<()> {
        self.rebuild(py, "robot_waypoint_tolerance", |s| s.motion.waypoint_tolerance = tolerance)
    }

    /// Planner edge length λ, cells.
    #[getter]
    fn get_planner_range(&self) -> Real {
        self.scenario().planner.range
    }

    /// Replaces the planner edge length λ (cells; its range as in ``scenarios --show``).
    #[setter]
    fn set_planner_range(&mut self, py: Python<'_>, range: Real) -> PyResult<()> {
        self.rebuild(py, "planner_range", |s| s.planner.range = range)
    }

    /// Planner goal bias, a probability.
    #[getter]
    fn get_goal_bias(&self) -> Real {
        self.scenario().planner.goal_bias
    }

    /// Replaces the goal bias (a probability in ``[0, 1]``).
    #[setter]
    fn set_goal_bias(&mut self, py: Python<'_>, bias: Real) -> PyResult<()> {
        self.rebuild(py, "goal_bias", |s| s.planner.goal_bias = bias)
    }

    /// Sample budget per planner call.
    #[getter]
    fn get_max_samples(&self) -> u64 {
        self.scenario().planner.max_samples
    }

    /// Replaces the sample budget per planner call (an integer >= 1).
    #[setter]
    fn set_max_samples(&mut self, py: Python<'_>, samples: i64) -> PyResult<()> {
        let samples = count("max_samples", samples)?;
        self.rebuild(py, "max_samples", |s| s.planner.max_samples = samples)
    }

    /// Refinement samples after the first solution (RRT*, RRT-Dynamic).
    #[getter]
    fn get_refine_samples(&self) -> u64 {
        self.scenario().planner.refine_samples
    }

    /// Replaces the refinement samples after the first solution (an integer >= 0).
    #[setter]
    fn set_refine_samples(&mut self, py: Python<'_>, samples: i64) -> PyResult<()> {
        let samples = count("refine_samples", samples)?;
        self.rebuild(py, "refine_samples", |s| s.planner.refine_samples = samples)
    }

    /// Number of moving obstacles.
    #[getter]
    fn movers(&self) -> usize {
        self.scenario().movers.len()
    }

    /// Number of ``[[people]]`` (people moved by the social force model).
    #[getter]
    fn people(&self) -> usize {
        self.scenario().people.len()
    }

    /// Number of ``[[flows]]`` (spawning people at a rate).
    #[getter]
    fn flows(&self) -> usize {
        self.scenario().flows.len()
    }

    /// The scenario's map (a copy of the ground truth).
    #[getter]
    fn get_map(&self) -> Map {
        Map::from_grid(self.inner.prepared.world().grid().clone())
    }

    /// Replaces the map; start, goal and movers are re-checked on it.
    #[setter]
    fn set_map(&mut self, py: Python<'_>, map: PyRef<'_, Map>) -> PyResult<()> {
        let grid = map.grid().clone();
        self.rebuild_on(py, "map", grid, indoorsim_sim::Scenario::use_memory_map)
    }

    /// Length of the optimal any-angle path on the inflated global map,
    /// cells, or ``None`` when the goal is unreachable.
    #[getter]
    fn optimal_length(&self) -> Option<Real> {
        self.inner.prepared.optimal_length()
    }

    /// The resolved scenario as TOML with every default filled in; its
    /// ``map`` loads back from any directory (a built-in's embedded map as
    /// ``builtin:NAME``, a file's map by absolute path). A scenario made on
    /// a map in memory names no map file.
    fn to_toml(&self) -> String {
        self.scenario().to_portable_toml()
    }

    /// Pickles as the canonical TOML, file label, map path and map.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let s = self.scenario();
        let rebuild = py.import("indoorsim._indoorsim")?.getattr("_scenario_from_pickle")?;
        let args = (s.canonical_toml(), s.file.clone(), s.map_path.clone(), self.get_map()).into_pyobject(py)?;
        Ok((rebuild, args))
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
fn builtin(name: &str, preset: Option<Preset>) -> Result<Prepared, SimError> {
    Ok(Prepared { prepared: PreparedScenario::load_builtin_with_preset(name, preset)? })
}

/// Prepares the scenario file at `path` (its map path is relative to it).
fn from_file(path: &Path, preset: Option<Preset>) -> Result<Prepared, SimError> {
    Ok(Prepared { prepared: PreparedScenario::load_file_with_preset(path, preset)? })
}

/// The preset called `name` (``None`` = none imposed), or ``ValueError``.
fn preset_named(name: Option<&str>) -> PyResult<Option<Preset>> {
    name.map(|n| {
        Preset::from_name(n)
            .ok_or_else(|| value_error(format!("preset: expected one of {}, got {n:?}", Preset::choices())))
    })
    .transpose()
}

/// The built-in scenario ``name`` (see ``scenarios()``), prepared on its map;
/// ``preset`` (``"realistic"``, ``"seed"``) fills the keys it leaves unset.
///
/// Raises ``ValueError`` for an unknown name or preset.
#[pyfunction]
#[pyo3(signature = (name, *, preset = None))]
pub(crate) fn scenario(py: Python<'_>, name: &str, preset: Option<&str>) -> PyResult<PyScenario> {
    let preset = preset_named(preset)?;
    let prepared = py.detach(|| builtin(name, preset)).map_err(sim_error_to_py)?;
    warn_scenario(py, prepared.prepared.scenario())?;
    Ok(PyScenario { inner: Arc::new(prepared) })
}

/// Loads a scenario TOML file and its map.
///
/// Raises ``FileNotFoundError`` when the file or its map does not exist and
/// ``ValueError`` for anything wrong inside them (same messages as the CLI).
/// ``preset`` as for ``scenario()``.
#[pyfunction]
#[pyo3(signature = (path, *, preset = None))]
pub(crate) fn load_scenario(py: Python<'_>, path: std::path::PathBuf, preset: Option<&str>) -> PyResult<PyScenario> {
    let preset = preset_named(preset)?;
    if !path.exists() {
        return Err(file_not_found(format!("scenario {}: no such file", path.display())));
    }
    let prepared = py.detach(|| from_file(&path, preset)).map_err(sim_error_to_py)?;
    warn_scenario(py, prepared.prepared.scenario())?;
    Ok(PyScenario { inner: Arc::new(prepared) })
}

/// The names of the built-in scenarios, in order.
#[pyfunction]
pub(crate) fn scenarios() -> Vec<&'static str> {
    builtin_scenarios().names()
}
