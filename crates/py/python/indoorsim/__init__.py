"""Simulate indoor missions of a differential-drive robot and benchmark planners.

Grids are numpy arrays indexed ``[row, col]`` (row-major, ``H x W``) with the
canonical ``uint8`` values 0 free, 1 occupied, 2 unknown. Coordinates are
continuous cells: origin at the top-left corner of the map, ``x`` along
columns, ``y`` along rows (down), headings in radians from +x toward +y.

Everything public is re-exported here from the native module
``indoorsim._indoorsim``; import from ``indoorsim``, not from the native
module.

A custom planner is any object with a ``plan(local_map, start, goal, seed)``
method returning a sequence of ``(x, y)`` points from ``start`` to ``goal``;
``local_map`` is the inflated local map as ``np.bool_[H, W]`` (True =
blocked). Pass it as ``planner=`` to ``run``, ``bench`` or ``plan``.
"""

from indoorsim._bench import bench
from indoorsim._indoorsim import (
    Map,
    PlanningError,
    RunResult,
    Scenario,
    ScenarioWarning,
    __version__,
    compare,
    load_jsonl,
    load_map,
    load_scenario,
    merge,
    plan,
    planners,
    plot,
    render,
    run,
    save_jsonl,
    scenario,
    scenarios,
    sense,
    summarize,
)
from indoorsim._records import Records
from indoorsim.analysis import summary_frame, to_pandas

__all__ = [
    "Map",
    "PlanningError",
    "Records",
    "RunResult",
    "Scenario",
    "ScenarioWarning",
    "__version__",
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
    "summary_frame",
    "to_pandas",
]
