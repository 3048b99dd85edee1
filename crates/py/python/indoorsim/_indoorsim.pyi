"""Type stubs of the native module ``indoorsim._indoorsim`` (checked by mypy.stubtest)."""

from collections.abc import Callable, Iterable, Sequence
from os import PathLike
from typing import Any, Literal, Protocol, TypeAlias, final, overload

import numpy as np
import numpy.typing as npt

from indoorsim._records import Records

__all__ = [
    "Map",
    "PlanningError",
    "RunResult",
    "Scenario",
    "ScenarioWarning",
    "__version__",
    "_map_from_pickle",
    "_scenario_from_pickle",
    "bench",
    "compare",
    "load_jsonl",
    "load_map",
    "load_scenario",
    "merge",
    "plan",
    "planners",
    "plot",
    "render",
    "run",
    "save_jsonl",
    "scenario",
    "scenarios",
    "sense",
    "summarize",
]

__version__: str
"""The package version (the Cargo version of the bindings)."""

class PlanningError(RuntimeError):
    """A planner failed to find a route (budget exhausted, start or goal blocked, ...)."""

class ScenarioWarning(UserWarning):
    """A scenario runs, but collisions are possible (a point robot, a planner range beyond the beams)."""

_Point: TypeAlias = Sequence[float] | npt.NDArray[np.float64]

@final
class Map:
    """A 2-d occupancy grid indexed ``[row, col]``: 0 free, 1 occupied, 2 unknown."""

    @staticmethod
    def from_numpy(
        cells: npt.NDArray[np.bool_] | npt.NDArray[np.uint8],
        *,
        resolution: float | None = None,
        origin: tuple[float, float, float] | None = None,
    ) -> Map:
        """Build a map from a 2-d ``bool`` or ``uint8`` array (copied)."""

    @property
    def cells(self) -> npt.NDArray[np.uint8]:
        """Read-only ``uint8[H, W]`` view of the grid; its ``base`` is this map."""

    @property
    def blocked(self) -> npt.NDArray[np.bool_]:
        """New ``bool[H, W]`` array: True where the cell is occupied or unknown."""

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)`` in cells."""

    @property
    def width(self) -> int:
        """Number of columns."""

    @property
    def height(self) -> int:
        """Number of rows."""

    @property
    def resolution(self) -> float | None:
        """Metres per cell, or ``None`` without a metric reference."""

    @property
    def origin(self) -> tuple[float, float, float] | None:
        """``(x_m, y_m, yaw_rad)`` of the bottom-left corner, or ``None``."""

    def counts(self) -> dict[str, int]:
        """Cells per state: ``{"free": n, "occupied": n, "unknown": n}``."""

    def __eq__(self, value: object, /) -> bool:
        """Equal when cells and metric reference are equal."""
    __hash__: None  # type: ignore[assignment]

class _PythonPlanner(Protocol):
    def plan(
        self,
        local_map: npt.NDArray[np.bool_],
        start: tuple[float, float],
        goal: tuple[float, float],
        seed: int,
        /,
    ) -> Any: ...

_Planner: TypeAlias = str | _PythonPlanner

def load_map(path: str | PathLike[str]) -> Map:
    """Load an image, ROS ``.yaml`` or MovingAI ``.map`` file (FileNotFoundError if missing)."""

@final
class Scenario:
    """A resolved mission scenario prepared on its map.

    Start, goal, robot, sensor and planner values can be replaced; the
    scenario is then re-checked and re-prepared (``ValueError`` naming the
    attribute for a bad value).
    """

    def __new__(
        cls, map: Map, start: _Point, goal: _Point, *, name: str = "scenario", robot_radius: float = 0.0
    ) -> Scenario:
        """A scenario on ``map`` from ``start`` to ``goal`` with every other value at its default."""
    @property
    def name(self) -> str:
        """Short name (the ``scenario`` of records)."""
    @name.setter
    def name(self, value: str) -> None: ...
    @property
    def description(self) -> str:
        """One-line description."""
    @property
    def preset(self) -> str:
        """The preset that filled the keys the scenario left unset (``"seed"`` or ``"realistic"``)."""
    @property
    def start(self) -> tuple[float, float]:
        """Start ``(x, y)``, cells."""
    @start.setter
    def start(self, value: _Point) -> None: ...
    @property
    def goal(self) -> tuple[float, float]:
        """Goal ``(x, y)``, cells."""
    @goal.setter
    def goal(self, value: _Point) -> None: ...
    @property
    def goal_tolerance(self) -> float:
        """Goal tolerance, cells."""
    @property
    def robot_radius(self) -> float:
        """Robot footprint radius, cells."""
    @robot_radius.setter
    def robot_radius(self, value: float) -> None: ...
    @property
    def robot_speed(self) -> float:
        """Linear speed, cells/s."""
    @robot_speed.setter
    def robot_speed(self, value: float) -> None: ...
    @property
    def robot_angular_speed(self) -> float:
        """Angular speed, rad/s."""
    @robot_angular_speed.setter
    def robot_angular_speed(self, value: float) -> None: ...
    @property
    def sensor_range(self) -> float:
        """Sensor maximum range, cells."""
    @sensor_range.setter
    def sensor_range(self, value: float) -> None: ...
    @property
    def sensor_model(self) -> str:
        """``"beams"`` or ``"bins"``."""
    @sensor_model.setter
    def sensor_model(self, value: str) -> None: ...
    @property
    def sensor_rate_hz(self) -> float | None:
        """Sensing while moving, scans per simulated second (``None`` = off)."""
    @sensor_rate_hz.setter
    def sensor_rate_hz(self, value: float | None) -> None: ...
    @property
    def sensor_range_sigma(self) -> float:
        """Range noise, standard deviation of each reading's distance, cells (0 = exact)."""
    @sensor_range_sigma.setter
    def sensor_range_sigma(self, value: float) -> None: ...
    @property
    def sensor_dropout(self) -> float:
        """Probability that a reading is lost."""
    @sensor_dropout.setter
    def sensor_dropout(self, value: float) -> None: ...
    @property
    def sensor_false_hit(self) -> float:
        """Probability that a reading is a spurious nearer return."""
    @sensor_false_hit.setter
    def sensor_false_hit(self, value: float) -> None: ...
    @property
    def local_map_model(self) -> str:
        """``"hits"`` (the seed mode) or ``"log_odds"`` (tri-state cells)."""
    @local_map_model.setter
    def local_map_model(self, value: str) -> None: ...
    @property
    def planner_unknown(self) -> str:
        """Unknown cells of a log-odds map for planning: ``"free"`` or ``"blocked"``."""
    @planner_unknown.setter
    def planner_unknown(self, value: str) -> None: ...
    @property
    def robot_motion(self) -> str:
        """``"turn_and_travel"`` (the seed mode) or ``"turn_while_travel"`` (pure pursuit)."""
    @robot_motion.setter
    def robot_motion(self, value: str) -> None: ...
    @property
    def robot_lookahead(self) -> float | None:
        """Pure-pursuit lookahead, cells (``None`` = λ/2)."""
    @robot_lookahead.setter
    def robot_lookahead(self, value: float | None) -> None: ...
    @property
    def robot_control_hz(self) -> float:
        """Turn-while-travel control steps per simulated second."""
    @robot_control_hz.setter
    def robot_control_hz(self, value: float) -> None: ...
    @property
    def robot_turn_sigma(self) -> float:
        """Turn noise, rad per rad turned (0 = exact)."""
    @robot_turn_sigma.setter
    def robot_turn_sigma(self, value: float) -> None: ...
    @property
    def robot_travel_sigma(self) -> float:
        """Speed noise, fraction of the commanded speed (0 = exact)."""
    @robot_travel_sigma.setter
    def robot_travel_sigma(self, value: float) -> None: ...
    @property
    def robot_heading_drift(self) -> float:
        """Heading drift while driving, rad per cell (0 = exact)."""
    @robot_heading_drift.setter
    def robot_heading_drift(self, value: float) -> None: ...
    @property
    def robot_waypoint_tolerance(self) -> float:
        """Distance within which a control point counts as reached, cells."""
    @robot_waypoint_tolerance.setter
    def robot_waypoint_tolerance(self, value: float) -> None: ...
    @property
    def planner_range(self) -> float:
        """Planner edge length λ, cells."""
    @planner_range.setter
    def planner_range(self, value: float) -> None: ...
    @property
    def goal_bias(self) -> float:
        """Planner goal bias."""
    @goal_bias.setter
    def goal_bias(self, value: float) -> None: ...
    @property
    def max_samples(self) -> int:
        """Sample budget per planner call."""
    @max_samples.setter
    def max_samples(self, value: int) -> None: ...
    @property
    def refine_samples(self) -> int:
        """Refinement samples (RRT*, RRT-Dynamic)."""
    @refine_samples.setter
    def refine_samples(self, value: int) -> None: ...
    @property
    def movers(self) -> int:
        """Number of moving obstacles."""
    @property
    def people(self) -> int:
        """Number of ``[[people]]`` (people moved by the social force model)."""
    @property
    def flows(self) -> int:
        """Number of ``[[flows]]`` (spawning people at a rate)."""
    @property
    def map(self) -> Map:
        """The scenario's map (a copy)."""
    @map.setter
    def map(self, value: Map) -> None: ...
    @property
    def optimal_length(self) -> float | None:
        """Optimal any-angle path length, cells, or ``None``."""
    def to_toml(self) -> str:
        """The resolved scenario as TOML; its ``map`` loads back from any directory."""

def scenario(name: str, *, preset: str | None = None) -> Scenario:
    """A built-in scenario by name; ``preset`` fills the keys it leaves unset."""

def load_scenario(path: str | PathLike[str], *, preset: str | None = None) -> Scenario:
    """Load a scenario TOML file and its map; ``preset`` as for ``scenario()``."""

def scenarios() -> list[str]:
    """Names of the built-in scenarios."""

@final
class RunResult:
    """The result of one mission."""

    @property
    def metrics(self) -> dict[str, Any]:
        """The run record (keys of ``bench --json`` run lines)."""
    @property
    def status(self) -> str:
        """``reached``, ``planner_failed``, ``collision`` or ``step_limit``."""
    @property
    def trajectory(self) -> npt.NDArray[np.float64] | None:
        """``float64[N, 3]`` poses when ``trace=True``."""
    @property
    def routes(self) -> list[npt.NDArray[np.float64]]:
        """Every planned route as ``float64[N, 2]``."""
    @property
    def local_map(self) -> npt.NDArray[np.bool_]:
        """``bool[H, W]``: cells sensed occupied."""
    @property
    def trace(self) -> dict[str, Any] | None:
        """The ``indoorsim run --trace`` document when ``trace=True`` (with people: positions per scan)."""

_ParamValue: TypeAlias = int | float | str

def run(
    scenario: Scenario | str,
    planner: _Planner | None = None,
    seed: int = 0,
    trace: bool = False,
    params: dict[str, _ParamValue] | None = None,
) -> RunResult:
    """Run one mission; ``params`` overrides a built-in planner's parameters."""

def planners() -> list[str]:
    """Planner names: the study's four (the default ``bench`` set), variants, grid and informed planners."""

def bench(
    scenarios: Scenario | str | Iterable[Scenario | str],
    planners: _Planner | Iterable[_Planner] | None = None,
    runs: int = 100,
    seed: int = 0,
    threads: int | None = None,
    params: dict[str, dict[str, _ParamValue]] | None = None,
    shard: tuple[int, int] | None = None,
    progress: Callable[[int, int], object] | None = None,
) -> Records:
    """Run a benchmark (``threads`` None or 0: one per core); returns run records.

    ``params`` maps a built-in planner's name to its parameter overrides;
    ``shard=(k, n)`` runs the runs with ``run_index % n == k``; ``progress(done, total)``
    is called as missions finish.
    """

def merge(shards: Iterable[Records]) -> Records:
    """Join the records of every shard of one benchmark into the unsharded run's records."""

def summarize(records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """Summaries per (scenario, planner)."""

def compare(
    records: Iterable[dict[str, Any]],
    baseline: str | None = None,
    metrics: Sequence[str] | None = None,
    seed: int = 0,
) -> list[dict[str, Any]]:
    """Paired comparisons of every planner with ``baseline``: the ``comparison`` JSON lines as dicts.

    ``metrics``: ``"success"`` (exact McNemar) and run-record keys (Wilcoxon signed-rank);
    ``seed`` seeds the bootstrap intervals of the median differences.
    """

def plan(
    map: Map,
    start: _Point,
    goal: _Point,
    planner: _Planner | None = None,
    seed: int = 0,
    radius: float = 0.0,
) -> tuple[npt.NDArray[np.float64], dict[str, Any]]:
    """Plan one route on the full map.

    ``ValueError`` for a start or goal outside the map or blocked; ``PlanningError`` when no route is found.
    """

def sense(
    map: Map, pose: Sequence[float] | npt.NDArray[np.float64], max_range: float, model: str = "beams"
) -> npt.NDArray[np.float64]:
    """One 360-reading sweep; ``max_range`` where nothing was hit."""

def save_jsonl(
    path: str | PathLike[str], records: Iterable[dict[str, Any]], meta: dict[str, Any] | None = None
) -> None:
    """Write records as ``indoorsim bench --json`` does (meta line, runs, summaries)."""

def load_jsonl(path: str | PathLike[str]) -> Records:
    """Read benchmark JSON Lines (CLI or ``save_jsonl`` output)."""

def _map_from_pickle(
    cells: bytes, width: int, height: int, resolution: float | None, origin: tuple[float, float, float] | None
) -> Map: ...
def _scenario_from_pickle(canonical: str, file: str, map_path: str | PathLike[str], map: Map) -> Scenario: ...
@overload
def render(
    scenario: Scenario | str,
    planner: str = "rrt",
    seed: int = 0,
    format: Literal["png", "gif"] = "png",
    scale: float = 1.0,
    every: int = 1,
    params: dict[str, _ParamValue] | None = None,
) -> bytes:
    """Draw one mission as PNG or GIF bytes (``indoorsim render``)."""

@overload
def render(
    scenario: Scenario | str,
    planner: str = "rrt",
    seed: int = 0,
    *,
    format: Literal["array"],
    scale: float = 1.0,
    every: int = 1,
    params: dict[str, _ParamValue] | None = None,
) -> npt.NDArray[np.uint8]:
    """Draw one mission's final state as a ``uint8[H, W, 3]`` RGB array."""

def plot(
    records: Iterable[dict[str, Any]], metric: str = "all", format: Literal["png", "svg"] = "png"
) -> bytes:
    """Bar charts of run records as ``indoorsim plot`` draws them (PNG or SVG bytes)."""
