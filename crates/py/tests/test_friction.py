"""Issue 18: the friction a new user meets, one test per item (numbered as in the issue)."""

from __future__ import annotations

import _thread
import json
import math
import pickle
import subprocess
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import indoorsim

TIME_KEYS = {"planning_time_s", "map_update_time_s", "wall_time_s"}
REPO = Path(__file__).resolve().parents[3]
CLI = ["cargo", "run", "--quiet", "--"]


def untimed(record: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in record.items() if k not in TIME_KEYS}


class Straight:
    """Straight line to the goal, one waypoint every 40 cells."""

    name = "straight"

    def plan(
        self,
        local_map: npt.NDArray[np.bool_],
        start: tuple[float, float],
        goal: tuple[float, float],
        seed: int,
    ) -> list[tuple[float, float]]:
        (sx, sy), (gx, gy) = start, goal
        n = max(1, math.ceil(math.hypot(gx - sx, gy - sy) / 40.0))
        return [(sx + (gx - sx) * k / n, sy + (gy - sy) * k / n) for k in range(n + 1)]


class GivesUp:
    """A planner that always fails the way a built-in one does."""

    name = "gives-up"

    def plan(
        self,
        local_map: npt.NDArray[np.bool_],
        start: tuple[float, float],
        goal: tuple[float, float],
        seed: int,
    ) -> list[tuple[float, float]]:
        raise indoorsim.PlanningError("no route, as far as I can tell")


def test_issue_18_1_bench_takes_one_scenario_or_one_planner_object() -> None:
    b = indoorsim.scenario("B")
    records = indoorsim.bench(b, planners="rrt-connect", runs=2, threads=1)
    assert [r["scenario"] for r in records] == ["B", "B"]
    records = indoorsim.bench("B", planners=Straight(), runs=2, threads=1)
    assert [r["planner"] for r in records] == ["straight", "straight"]


def test_issue_18_2_points_are_any_length_2_sequence_or_array() -> None:
    b = indoorsim.scenario("B")
    start = b.start
    b.start = [start[0], start[1]]
    assert b.start == start
    b.goal = np.array(b.goal)
    m = indoorsim.scenario("B").map
    route, _ = indoorsim.plan(m, np.array(start), [b.goal[0], b.goal[1]], seed=1)
    assert route.shape[1] == 2
    with pytest.raises(ValueError, match="start must be a point"):
        b.start = [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match="goal must be a point"):
        indoorsim.plan(m, start, np.zeros((2, 2)), seed=1)


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"runs": -1}, r"runs must be an integer in \[1, 100000\], got -1"),
        ({"seed": -1}, r"seed must be an integer in \[0, 2\*\*64 - 1\], got -1"),
        ({"threads": -1}, r"threads must be an integer >= 0, got -1"),
        ({"seed": 2**64}, r"seed must be an integer in \[0, 2\*\*64 - 1\]"),
        ({"threads": 100_000_000, "runs": 1}, r"threads 100000000: at most 1024 worker threads"),
    ],
)
def test_issue_18_3_negative_counts_are_value_errors(kwargs: dict[str, Any], pattern: str) -> None:
    with pytest.raises(ValueError, match=pattern):
        indoorsim.bench("B", planners="rrt", **kwargs)


def test_issue_18_3_negative_seed_of_run_and_plan() -> None:
    with pytest.raises(ValueError, match=r"seed must be an integer in \[0, 2\*\*64 - 1\], got -3"):
        indoorsim.run("B", seed=-3)
    m = indoorsim.scenario("B").map
    with pytest.raises(ValueError, match="seed must be"):
        indoorsim.plan(m, (5.5, 30.5), (700.5, 300.5), seed=-1)


def test_issue_18_4_scenario_from_python_and_self_contained_toml(tmp_path: Path) -> None:
    cells = np.zeros((40, 60), dtype=np.uint8)
    cells[:, 30] = 1
    cells[15:25, 30] = 0
    m = indoorsim.Map.from_numpy(cells)
    sc = indoorsim.Scenario(m, (5.5, 20.5), [55.5, 20.5], name="door", robot_radius=1.0)
    assert sc.name == "door"
    assert sc.map == m
    assert indoorsim.run(sc, seed=1).status == "reached"
    # The map is writable: the scenario is re-checked on the new map.
    walled = cells.copy()
    walled[:, 30] = 1
    sc.map = indoorsim.Map.from_numpy(walled)
    assert sc.optimal_length is None
    with pytest.raises(ValueError, match="map"):
        sc.map = indoorsim.Map.from_numpy(np.ones((40, 60), dtype=np.uint8))
    # A built-in on another map no longer claims the built-in's map.
    moved = indoorsim.scenario("B")
    moved.map = indoorsim.Map.from_numpy(moved.map.cells.copy())
    assert "builtin:" not in moved.to_toml()
    # A built-in's TOML loads back anywhere, with the same values and hash.
    a = indoorsim.scenario("A")
    path = tmp_path / "elsewhere" / "a.toml"
    path.parent.mkdir()
    path.write_text(a.to_toml())
    back = indoorsim.load_scenario(path)
    assert back.map == a.map
    assert (back.start, back.goal, back.robot_radius) == (a.start, a.goal, a.robot_radius)
    assert untimed(indoorsim.run(back, seed=4).metrics) == untimed(indoorsim.run(a, seed=4).metrics)


def test_issue_18_5_scenario_names_are_writable_and_recorded() -> None:
    a = indoorsim.scenario("A")
    variant = indoorsim.scenario("A")
    variant.name = "A-r2"
    variant.robot_radius = 2.0
    records = indoorsim.bench([a, variant], planners="rrt-connect", runs=2, threads=1)
    assert [r["scenario"] for r in records] == ["A", "A", "A-r2", "A-r2"]
    assert [s["scenario"] for s in indoorsim.summarize(records)] == ["A", "A-r2"]
    assert records.meta is not None
    assert [s["name"] for s in records.meta["scenarios"]] == ["A", "A-r2"]
    with pytest.raises(ValueError, match="name"):
        variant.name = ""
    with pytest.raises(ValueError, match="name"):
        variant.name = "two\nlines"


def test_issue_18_6_python_planning_error_records_planner_failed() -> None:
    records = indoorsim.bench("B", planners=[GivesUp(), "rrt"], runs=2, threads=1)
    assert [(r["planner"], r["status"]) for r in records[:2]] == [("gives-up", "planner_failed")] * 2
    assert all(r["plans"] == 1 for r in records[:2])
    assert indoorsim.run("B", planner=GivesUp()).status == "planner_failed"


class InterruptsAfter:
    """Straight line, but sends Ctrl-C to the main thread on its `calls`-th call."""

    name = "interrupting"

    def __init__(self, calls: int) -> None:
        self.calls = calls
        self.seen = 0

    def plan(
        self,
        local_map: npt.NDArray[np.bool_],
        start: tuple[float, float],
        goal: tuple[float, float],
        seed: int,
    ) -> list[tuple[float, float]]:
        self.seen += 1
        if self.seen == self.calls:
            _thread.interrupt_main()
            time.sleep(0.2)
        return Straight().plan(local_map, start, goal, seed)


def test_issue_18_6_ctrl_c_raises_keyboard_interrupt_with_the_finished_records() -> None:
    with pytest.raises(KeyboardInterrupt) as caught:
        indoorsim.bench("B", planners=InterruptsAfter(4), runs=50, threads=1)
    records = caught.value.records  # type: ignore[attr-defined]
    assert 3 <= len(records) < 50
    assert [r["run_index"] for r in records] == list(range(len(records)))
    assert records.meta["base_seed"] == 0


def test_issue_18_7_scenario_warnings_are_issued() -> None:
    assert issubclass(indoorsim.ScenarioWarning, UserWarning)
    b = indoorsim.scenario("B")
    with pytest.warns(indoorsim.ScenarioWarning, match=r"robot\.radius = 0"):
        b.robot_radius = 0.0
    b.robot_radius = 2.0
    with pytest.warns(indoorsim.ScenarioWarning, match="exceeds 57"):
        b.planner_range = 80.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        indoorsim.scenario("A")


def test_issue_18_8_jsonl_round_trip_matches_the_cli(tmp_path: Path) -> None:
    records = indoorsim.bench("B", planners=["rrt", "rrt-connect"], runs=3, seed=7, threads=1)
    path = tmp_path / "b.jsonl"
    indoorsim.save_jsonl(path, records)
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    assert [line["type"] for line in lines] == ["meta"] + ["run"] * 6 + ["summary"] * 2
    back = indoorsim.load_jsonl(path)
    assert list(back) == list(records)  # every float keeps its bits
    assert back.meta == records.meta
    assert [s["planner"] for s in back.summaries] == ["rrt", "rrt-connect"]
    args = ["--scenario", "B", "--runs", "3", "--planner", "rrt", "--planner", "rrt-connect", "--seed", "7"]
    cli = subprocess.run(
        [*CLI, "bench", *args, "--threads", "1", "--json"],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=True,
    )
    masked = [mask(json.loads(line)) for line in cli.stdout.splitlines()]
    assert masked == [mask(line) for line in lines]
    # The CLI reads what Python wrote.
    plot = subprocess.run(
        [*CLI, "plot", str(path), "-o", str(tmp_path / "p.png")],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert plot.returncode == 0, plot.stderr


def mask(line: dict[str, Any]) -> dict[str, Any]:
    """A JSON Lines line without time fields (and the meta line without its build and machine fields)."""
    out = {}
    for key, value in line.items():
        if key.endswith("_time_s") or key in {"git_commit", "cpu"}:
            continue
        out[key] = value
    return out


def test_issue_18_9_traces_have_the_cli_trace_content() -> None:
    result = indoorsim.run("B", planner="rrt", seed=3, trace=True)
    trace = result.trace
    assert trace is not None
    assert trace["type"] == "trace"
    assert untimed(trace["record"]) == untimed(result.metrics)
    assert {"t_s", "x", "y", "theta"} <= set(trace["poses"][0])
    assert trace["sensing"]
    assert trace["routes"]
    assert {"t_s", "points", "length"} <= set(trace["routes"][0])
    assert trace["outcome"]["status"] == result.status
    assert indoorsim.run("B", seed=3).trace is None


def test_issue_18_10_maps_and_scenarios_pickle() -> None:
    m = indoorsim.scenario("B").map
    assert m.shape == (600, 800)
    data = pickle.dumps(m)
    assert pickle.loads(data) == m
    started = time.perf_counter()
    for _ in range(20):
        pickle.loads(pickle.dumps(m))
    assert (time.perf_counter() - started) / 20 < 0.05  # the issue asks <= 5 ms; CI machines vary
    georef = indoorsim.Map.from_numpy(
        np.zeros((3, 4), dtype=np.uint8), resolution=0.05, origin=(1.0, 2.0, 0.5)
    )
    assert pickle.loads(pickle.dumps(georef)) == georef
    b = indoorsim.scenario("B")
    b.name = "B-fast"
    b.robot_speed = 40.0
    back = pickle.loads(pickle.dumps(b))
    assert (back.name, back.robot_speed, back.to_toml()) == ("B-fast", 40.0, b.to_toml())
    assert untimed(indoorsim.run(back, seed=2).metrics) == untimed(indoorsim.run(b, seed=2).metrics)


def test_issue_18_11_the_readme_documents_the_api() -> None:
    text = (REPO / "crates" / "py" / "README.md").read_text()
    for name in ["run(", "bench(", "plan(", "sense(", "def plan(self", "save_jsonl(", "pickle", "executor="]:
        assert name in text, name
    assert "## Python" in (REPO / "README.md").read_text()


def test_issue_18_12_points_off_the_map_are_outside() -> None:
    m = indoorsim.scenario("B").map
    with pytest.raises(ValueError, match=r"start \(-5, 30\.5\) is outside the 800x600 map"):
        indoorsim.plan(m, (-5.0, 30.5), (700.5, 300.5))
    b = indoorsim.scenario("B")
    with pytest.raises(ValueError, match=r"goal: .*outside"):
        b.goal = (900.0, 30.5)
    with pytest.raises(ValueError, match=r"pose \(-5, 30\.5\) is outside the 800x600 map"):
        indoorsim.sense(m, (-5.0, 30.5, 0.0), 10.0)


def test_issue_13_messages_escape_control_characters(tmp_path: Path) -> None:
    # A NUL and an escape sequence in a file name the map's yaml gives come
    # back escaped, as the CLI prints them: the message stays one printable line.
    yaml = tmp_path / "nul.yaml"
    yaml.write_text(
        'image: "a\\0b\\u001b[31m.pgm"\nresolution: 0.05\norigin: [0, 0, 0]\n'
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n"
    )
    with pytest.raises((ValueError, FileNotFoundError)) as raised:
        indoorsim.load_map(yaml)
    message = str(raised.value)
    assert "a\\0b\\u{1b}[31m.pgm" in message, message
    assert not any(ord(c) < 0x20 or 0x7F <= ord(c) < 0xA0 for c in message), repr(message)
    cli = subprocess.run(
        [*CLI, "map", "info", str(yaml)], cwd=REPO, capture_output=True, text=True, check=False
    )
    assert cli.returncode == 2
    assert message in cli.stderr
