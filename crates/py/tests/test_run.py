"""Scenarios, missions, benchmarks, planning, sensing and Python planners."""

from __future__ import annotations

import math
import re
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import indoorsim

TIME_KEYS = {"planning_time_s", "map_update_time_s", "wall_time_s"}


def untimed(record: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in record.items() if k not in TIME_KEYS}


class StraightLine:
    """Straight line to the goal with a waypoint every 50 cells (the bindings check the route)."""

    name = "straight"

    def __init__(self) -> None:
        self.calls: list[tuple[tuple[int, int], int]] = []

    def plan(
        self,
        local_map: npt.NDArray[np.bool_],
        start: tuple[float, float],
        goal: tuple[float, float],
        seed: int,
    ) -> list[tuple[float, float]]:
        assert local_map.dtype == np.bool_
        assert not local_map.flags.writeable
        self.calls.append((local_map.shape, seed))
        (sx, sy), (gx, gy) = start, goal
        n = max(1, math.ceil(math.hypot(gx - sx, gy - sy) / 50.0))
        return [(sx + (gx - sx) * k / n, sy + (gy - sy) * k / n) for k in range(n + 1)]


def test_builtin_scenarios_are_listed_and_readable() -> None:
    names = indoorsim.scenarios()
    assert {"A", "B"} <= set(names)
    b = indoorsim.scenario("B")
    assert b.name == "B"
    assert b.planner_range == 50.0
    assert b.sensor_model in {"beams", "bins"}
    assert b.map.shape == (600, 800)
    dist = math.dist(b.start, b.goal)
    assert dist >= 6 * b.planner_range


def test_scenario_start_goal_and_radius_are_replaceable() -> None:
    b = indoorsim.scenario("B")
    b.start = (b.start[0] + 1.0, b.start[1])
    b.robot_radius = 1.0
    assert b.robot_radius == 1.0
    with pytest.raises(ValueError, match="goal"):
        b.goal = (-5.0, 3.0)
    with pytest.raises(ValueError, match="robot_radius"):
        b.robot_radius = -1.0
    # The ranges are sim's, the same as a scenario file's (`scenarios --show`).
    with pytest.raises(ValueError, match=r"robot_speed: .*robot\.speed must be in \[0\.001, 1e6\]"):
        b.robot_speed = 1e300
    with pytest.raises(ValueError, match=r"max_samples: .*planner\.max_samples must be in \[1, 1e7\]"):
        b.max_samples = 0
    assert indoorsim.run(b, seed=3).status == "reached"


def test_unknown_names_and_missing_files_raise() -> None:
    with pytest.raises(ValueError, match="unknown scenario"):
        indoorsim.scenario("no-such")
    with pytest.raises(FileNotFoundError):
        indoorsim.load_map("does/not/exist.png")
    with pytest.raises(FileNotFoundError):
        indoorsim.load_scenario("does/not/exist.toml")
    with pytest.raises(ValueError, match="unknown planner"):
        indoorsim.run("B", planner="prm")
    with pytest.raises(TypeError):
        indoorsim.run("B", planner=42)  # type: ignore[arg-type]


def test_bad_map_file_raises_value_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not a png")
    with pytest.raises(ValueError, match=r"bad\.png"):
        indoorsim.load_map(bad)


def test_run_matches_the_rust_bench_record_for_the_same_seed() -> None:
    records = indoorsim.bench(["B"], ["rrt-connect", "rrt"], runs=2, seed=11, threads=2)
    assert len(records) == 4
    for record in records[::2]:
        ours = indoorsim.run("B", planner=record["planner"], seed=record["seed"])
        assert list(ours.metrics) == list(record)
        assert untimed(ours.metrics) == untimed(record)
        assert ours.status == record["status"]


def test_run_result_arrays() -> None:
    result = indoorsim.run("B", seed=5, trace=True)
    assert result.status == "reached"
    traj = result.trajectory
    assert traj is not None
    assert traj.shape[1] == 3
    assert traj.dtype == np.float64
    b = indoorsim.scenario("B")
    assert tuple(traj[0, :2]) == b.start
    assert np.allclose(traj[-1, :2], b.goal)
    assert len(result.routes) == result.metrics["plans"]
    for route in result.routes:
        assert route.shape[1] == 2
    assert result.local_map.dtype == np.bool_
    assert result.local_map.shape == (600, 800)
    assert result.local_map.any()
    assert indoorsim.run("B", seed=5).trajectory is None


def test_bench_records_are_ordered_and_summarize() -> None:
    records = indoorsim.bench("B", "rrt-connect", runs=3, seed=2)
    assert [r["run_index"] for r in records] == [0, 1, 2]
    summary = indoorsim.summarize(records)
    assert len(summary) == 1
    assert summary[0]["runs"] == 3
    assert summary[0]["planner"] == "rrt-connect"
    with pytest.raises(ValueError, match="records\\[0\\]"):
        indoorsim.summarize([{"scenario": "B"}])


def test_grid_planners_are_listed_and_benchmarked_by_name() -> None:
    names = indoorsim.planners()
    assert names[-5:] == ["a-star", "theta-star", "d-star-lite", "informed-rrt-star", "bit-star"]
    records = indoorsim.bench("B", ["a-star", "d-star-lite"], runs=1, seed=1)
    assert [r["planner"] for r in records] == ["a-star", "d-star-lite"]
    assert all(r["status"] == "reached" and r["collisions"] == 0 for r in records)
    assert records[0]["distance"] == records[1]["distance"]


def test_shortcut_variants_are_listed_and_benchmarked_by_name() -> None:
    names = indoorsim.planners()
    assert names[:4] == ["rrt", "rrt-star", "rrt-dynamic", "rrt-connect"]
    assert {"rrt+shortcut", "rrt-connect+shortcut"} <= set(names)
    assert "rrt-dynamic+shortcut" not in names
    records = indoorsim.bench("B", ["rrt", "rrt+shortcut"], runs=3, seed=1)
    assert [r["planner"] for r in records] == ["rrt"] * 3 + ["rrt+shortcut"] * 3
    assert all(r["status"] == "reached" and r["collisions"] == 0 for r in records)
    assert [r["seed"] for r in records[:3]] == [r["seed"] for r in records[3:]]
    assert {r["planner"] for r in indoorsim.bench("B", runs=1)} == set(names[:4])
    with pytest.raises(ValueError, match="rrt-dynamic\\+shortcut"):
        indoorsim.bench("B", "rrt-dynamic+shortcut", runs=1)


def test_bench_records_load_into_pandas() -> None:
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame(indoorsim.bench(["B"], ["rrt"], runs=2, seed=1))
    assert len(frame) == 2
    assert "distance_ratio" in frame.columns


def test_bench_releases_the_gil() -> None:
    ticks = 0
    stop = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    before = ticks
    indoorsim.bench(["A"], ["rrt-star"], runs=2, seed=0, threads=1)
    during = ticks - before
    stop.set()
    thread.join()
    assert during > 5


def test_custom_python_planner_completes_scenario_b() -> None:
    planner = StraightLine()
    result = indoorsim.run("B", planner=planner, seed=4)
    assert result.status == "reached"
    assert result.metrics["planner"] == "straight"
    assert planner.calls
    assert planner.calls[0][0] == (600, 800)
    seeds = [seed for _, seed in planner.calls]
    assert len(set(seeds)) == len(seeds)
    for route in result.routes:
        assert np.all(np.hypot(*np.diff(route, axis=0).T) <= 50.0 + 1e-9)
    again = StraightLine()
    indoorsim.run("B", planner=again, seed=4)
    assert [s for _, s in again.calls] == seeds
    records = indoorsim.bench(["B"], [StraightLine()], runs=2, seed=4, threads=2)
    assert [r["status"] for r in records] == ["reached", "reached"]


class Through:
    """Goes straight through the walls of scenario A."""

    def plan(self, local_map: Any, start: Any, goal: Any, seed: int) -> Any:
        return [start, goal]


class Raising:
    def plan(self, local_map: Any, start: Any, goal: Any, seed: int) -> Any:
        raise KeyError("planner bug")


class Shapeless:
    def __init__(self, route: Any) -> None:
        self.route = route

    def plan(self, local_map: Any, start: Any, goal: Any, seed: int) -> Any:
        return self.route


def test_bad_custom_routes_raise() -> None:
    m = indoorsim.Map.from_numpy(np.pad(np.zeros((20, 18), dtype=np.uint8), 1, constant_values=1))
    wall = np.zeros((20, 20), dtype=np.uint8)
    wall[:, 10] = 1
    walled = indoorsim.Map.from_numpy(wall)
    with pytest.raises(indoorsim.PlanningError, match="crosses the local map"):
        indoorsim.plan(walled, (2.5, 5.5), (17.5, 5.5), planner=Through())
    with pytest.raises(KeyError, match="planner bug") as info:
        indoorsim.plan(m, (2.5, 5.5), (15.5, 5.5), planner=Raising())
    assert info.traceback[-1].name == "plan"
    for route in (
        [1.0, 2.0],
        [[2.5, 5.5, 0.0], [15.5, 5.5, 0.0]],
        [[2.5, 5.5], [math.nan, 1.0], [15.5, 5.5]],
    ):
        with pytest.raises(ValueError, match="python planner route"):
            indoorsim.plan(m, (2.5, 5.5), (15.5, 5.5), planner=Shapeless(route))
    with pytest.raises(ValueError, match="end at the goal"):
        indoorsim.plan(m, (2.5, 5.5), (15.5, 5.5), planner=Shapeless([[2.5, 5.5], [3.5, 5.5]]))
    with pytest.raises(KeyError):
        indoorsim.run("B", planner=Raising())
    with pytest.raises(KeyError):
        indoorsim.bench(["B"], [Raising()], runs=3, threads=2)


def test_plan_on_a_full_map() -> None:
    wall = np.zeros((30, 40), dtype=np.uint8)
    wall[0:25, 20] = 1
    m = indoorsim.Map.from_numpy(wall)
    route, stats = indoorsim.plan(m, (5.5, 5.5), (35.5, 5.5), planner="rrt-connect", seed=1, radius=1.0)
    assert route.shape[1] == 2
    assert tuple(route[0]) == (5.5, 5.5)
    assert tuple(route[-1]) == (35.5, 5.5)
    assert stats["tree_size"] >= 2
    assert set(stats) == {"iterations", "tree_size", "collision_checks", "time_s"}
    again, _ = indoorsim.plan(m, (5.5, 5.5), (35.5, 5.5), planner="rrt-connect", seed=1, radius=1.0)
    assert np.array_equal(route, again)
    # A blocked or outside start or goal is bad input, as in the CLI (exit 2).
    with pytest.raises(ValueError, match=r"start \(20.5, 5.5\) is blocked"):
        indoorsim.plan(m, (20.5, 5.5), (35.5, 5.5))
    with pytest.raises(ValueError, match=r"goal .* is outside"):
        indoorsim.plan(m, (5.5, 5.5), (45.5, 5.5))
    sealed = wall.copy()
    sealed[:, 20] = 1
    with pytest.raises(indoorsim.PlanningError, match="budget"):
        indoorsim.plan(indoorsim.Map.from_numpy(sealed), (5.5, 5.5), (35.5, 5.5), planner="rrt")
    with pytest.raises(ValueError, match="radius"):
        indoorsim.plan(m, (5.5, 5.5), (35.5, 5.5), radius=-1.0)


def test_sense_returns_distances_to_the_walls() -> None:
    cells = np.zeros((20, 30), dtype=np.uint8)
    cells[:, 25] = 1
    m = indoorsim.Map.from_numpy(cells)
    d = indoorsim.sense(m, (10.0, 10.0, 0.0), 100.0)
    assert d.shape == (360,)
    assert d.dtype == np.float64
    # Reading i looks along theta + (i + 1) degrees: 359 straight ahead, 179 straight back.
    assert d[359] == pytest.approx(15.0)
    assert d[0] == pytest.approx(15.0 / math.cos(math.radians(1.0)))
    assert d[89] == pytest.approx(d[269])
    bins = indoorsim.sense(m, (10.0, 10.0, 0.0), 5.0, model="bins")
    assert bins[0] == 5.0
    with pytest.raises(ValueError, match="model"):
        indoorsim.sense(m, (10.0, 10.0, 0.0), 5.0, model="laser")
    with pytest.raises(ValueError, match="pose"):
        indoorsim.sense(m, (math.nan, 10.0, 0.0), 5.0)


SETTABLE: list[tuple[str, Any, Any]] = [
    # (attribute, a valid new value, an invalid value)
    ("robot_speed", 7.5, 0.0),
    ("robot_angular_speed", 2.0, -1.0),
    ("sensor_range", 80.0, math.inf),
    ("sensor_model", "bins", "laser"),
    ("sensor_rate_hz", 10.0, 0.0),
    ("sensor_range_sigma", 0.5, -1.0),
    ("sensor_dropout", 0.01, 1.5),
    ("sensor_false_hit", 0.01, math.nan),
    ("local_map_model", "log_odds", "octree"),
    ("planner_range", 30.0, math.nan),
    ("goal_bias", 0.2, 1.5),
    ("max_samples", 5000, 0),
    ("refine_samples", 0, -1),
    ("robot_motion", "turn_while_travel", "wiggle"),
    ("robot_lookahead", 30.0, 0.0),
    ("robot_control_hz", 10.0, 0.0),
    ("robot_turn_sigma", 0.02, -0.1),
    ("robot_travel_sigma", 0.02, 2.0),
    ("robot_heading_drift", 0.001, math.nan),
    ("robot_waypoint_tolerance", 2.0, 0.0),
]


@pytest.mark.parametrize(("name", "value", "bad"), SETTABLE)
def test_scenario_robot_sensor_and_planner_values_are_replaceable(name: str, value: Any, bad: Any) -> None:
    b = indoorsim.scenario("B")
    before = getattr(b, name)
    assert before != value
    setattr(b, name, value)
    assert getattr(b, name) == value
    assert indoorsim.scenario("B").to_toml() != b.to_toml()
    with pytest.raises(ValueError, match=name):
        setattr(b, name, bad)
    assert getattr(b, name) == value


def test_replaced_values_reach_the_missions() -> None:
    b = indoorsim.scenario("B")
    b.max_samples = 1
    assert indoorsim.run(b, planner="rrt", seed=3).status == "planner_failed"
    slow = indoorsim.scenario("B")
    fast = indoorsim.scenario("B")
    fast.robot_speed = 2 * slow.robot_speed
    fast.robot_angular_speed = 2 * slow.robot_angular_speed
    slow_run = indoorsim.run(slow, planner="rrt-connect", seed=3).metrics
    fast_run = indoorsim.run(fast, planner="rrt-connect", seed=3).metrics
    assert slow_run["status"] == fast_run["status"] == "reached"
    assert fast_run["mission_time_s"] < slow_run["mission_time_s"]


def test_run_params_override_the_scenario_planner_values() -> None:
    plain = indoorsim.scenario("B")
    edited = indoorsim.scenario("B")
    edited.refine_samples = 0
    by_params = indoorsim.run(plain, planner="rrt-star", seed=2, params={"refine_samples": 0}).metrics
    by_scenario = indoorsim.run(edited, planner="rrt-star", seed=2).metrics
    default = indoorsim.run(plain, planner="rrt-star", seed=2).metrics
    assert untimed(by_params) == untimed(by_scenario)
    assert untimed(by_params) != untimed(default)
    with pytest.raises(ValueError, match="no parameter refine"):
        indoorsim.run("B", planner="rrt", params={"refine": 0})
    with pytest.raises(ValueError, match="refine_samples"):
        indoorsim.run("B", planner="rrt-star", params={"refine_samples": -3})
    with pytest.raises(ValueError, match="built-in planners only"):
        indoorsim.run("B", planner=StraightLine(), params={"goal_bias": 0.1})
    with pytest.raises(TypeError, match="goal_bias"):
        indoorsim.run("B", planner="rrt", params={"goal_bias": [0.1]})  # type: ignore[dict-item]


def test_bench_params_apply_per_planner() -> None:
    edited = indoorsim.scenario("B")
    edited.refine_samples = 0
    records = indoorsim.bench(
        ["B"], ["rrt-star", "rrt"], runs=1, seed=5, threads=2, params={"rrt-star": {"refine_samples": "0"}}
    )
    expected = indoorsim.bench([edited], ["rrt-star"], runs=1, seed=5, threads=1)
    assert untimed(records[0]) == untimed(expected[0])
    assert untimed(records[1]) == untimed(indoorsim.bench(["B"], ["rrt"], runs=1, seed=5)[0])
    with pytest.raises(ValueError, match="not benchmarked"):
        indoorsim.bench(["B"], ["rrt"], runs=1, params={"rrt-star": {"refine_samples": 0}})
    with pytest.raises(ValueError, match="no parameter"):
        indoorsim.bench(["B"], ["rrt"], runs=1, params={"rrt": {"refine_samples": 0}})
    with pytest.raises(ValueError, match="built-in planners only"):
        indoorsim.bench(["B"], [StraightLine()], runs=1, params={"straight": {"goal_bias": 0.1}})


def test_bench_threads_zero_means_one_per_core() -> None:
    zero = indoorsim.bench(["B"], ["rrt-connect"], runs=3, seed=8, threads=0)
    one = indoorsim.bench(["B"], ["rrt-connect"], runs=3, seed=8, threads=1)
    assert [untimed(r) for r in zero] == [untimed(r) for r in one]


class ThreadRecorder(StraightLine):
    """A straight-line planner that records the thread each call runs on."""

    def __init__(self) -> None:
        super().__init__()
        self.threads: set[int] = set()

    def plan(
        self,
        local_map: npt.NDArray[np.bool_],
        start: tuple[float, float],
        goal: tuple[float, float],
        seed: int,
    ) -> list[tuple[float, float]]:
        self.threads.add(threading.get_ident())
        time.sleep(0.005)  # Without the GIL: lets the other worker take jobs.
        return super().plan(local_map, start, goal, seed)


@pytest.mark.parametrize(("threads", "expected"), [(1, 1), (2, 2)])
def test_bench_runs_missions_on_the_requested_number_of_threads(threads: int, expected: int) -> None:
    planner = ThreadRecorder()
    records = indoorsim.bench(["B"], [planner], runs=8, seed=3, threads=threads)
    assert [r["status"] for r in records] == ["reached"] * 8
    assert len(planner.threads) == expected
    assert threading.get_ident() not in planner.threads


def test_bench_refuses_runs_beyond_the_cap_and_duplicate_scenarios() -> None:
    with pytest.raises(ValueError, match="runs 100001: must be between 1 and 100000"):
        indoorsim.bench(["B"], ["rrt"], runs=100_001)
    with pytest.raises(ValueError, match='two scenarios are named "B"'):
        indoorsim.bench(["B", "B"], ["rrt"], runs=1)


def test_sensing_while_moving_adds_stops_to_the_records() -> None:
    b = indoorsim.scenario("B")
    assert b.sensor_rate_hz is None
    plain = indoorsim.run(b, "rrt-connect", seed=3).metrics
    assert "stops" not in plain
    b.sensor_rate_hz = 10.0
    moving = indoorsim.run(b, "rrt-connect", seed=3).metrics
    assert moving["stops"] >= 0
    assert moving["sensor_updates"] > plain["sensor_updates"]
    b.sensor_rate_hz = None
    assert "stops" not in indoorsim.run(b, "rrt-connect", seed=3).metrics


def test_sensor_noise_is_reproducible_and_adds_no_record_keys() -> None:
    b = indoorsim.scenario("B")
    exact = indoorsim.run(b, "rrt-connect", seed=3).metrics
    b.sensor_range_sigma = 0.5
    b.sensor_dropout = 0.01
    noisy = untimed(indoorsim.run(b, "rrt-connect", seed=3).metrics)
    assert noisy == untimed(indoorsim.run(b, "rrt-connect", seed=3).metrics)
    assert set(noisy) == set(untimed(exact)), "noise adds no record keys"


def test_a_preset_fills_the_keys_a_scenario_leaves_unset(tmp_path: Path) -> None:
    seed = indoorsim.scenario("B")
    assert seed.preset == "seed"
    assert seed.sensor_rate_hz is None
    realistic = indoorsim.scenario("B", preset="realistic")
    assert realistic.preset == "realistic"
    sensor = (realistic.sensor_rate_hz, realistic.sensor_range_sigma, realistic.sensor_dropout)
    assert sensor == (10.0, 0.5, 0.01)
    assert "stops" in indoorsim.run(realistic, "rrt-connect", seed=3).metrics
    own = tmp_path / "own.toml"
    own.write_text(realistic.to_toml().replace("rate_hz = 10.0", "rate_hz = 4.0"))
    assert indoorsim.load_scenario(own).sensor_rate_hz == 4.0
    imposed = indoorsim.load_scenario(own, preset="seed")
    assert imposed.sensor_range_sigma == 0.5, "explicit keys keep their values"
    message = 'preset: expected one of "seed" | "realistic", got "noisy"'
    with pytest.raises(ValueError, match=re.escape(message)):
        indoorsim.scenario("B", preset="noisy")


def test_bit_star_runs_by_name_with_its_own_parameters() -> None:
    result = indoorsim.run("B", planner="bit-star", seed=3, params={"refine_samples": 200})
    assert result.metrics["status"] == "reached"
    assert result.metrics["planner"] == "bit-star"
    with pytest.raises(ValueError, match="goal_bias"):
        indoorsim.run("B", planner="bit-star", params={"goal_bias": 0.1})


def test_issue_15_traces_among_people_hold_their_positions_per_scan(tmp_path: Path) -> None:
    lobby = indoorsim.scenario("lobby-crowd")
    assert (lobby.people, lobby.flows, lobby.movers) == (0, 3, 0)
    assert indoorsim.scenario("office-people").people == 8
    result = indoorsim.run(lobby, planner="rrt-connect", seed=2, trace=True)
    trace = result.trace
    assert trace is not None
    people = trace["people"]
    assert len(people) == len(trace["sensing"]), "one snapshot per scan"
    assert [p["t_s"] for p in people] == [s["t_s"] for s in trace["sensing"]]
    counts = [len(p["people"]) for p in people]
    assert all(0 < n <= 256 for n in counts), counts
    assert 12 <= sum(counts) / len(counts) <= 25, counts
    first = people[0]["people"][0]
    assert set(first) == {"id", "x", "y", "radius"}
    assert result.metrics["personal_space_time_s"] is not None
    # A replay by seed walks the same people.
    again = indoorsim.run(lobby, planner="rrt-connect", seed=2, trace=True).trace
    assert again is not None
    assert again["people"] == people
    # No people, no key (the seed mode's traces stay as they were).
    plain = indoorsim.run("A", planner="rrt", seed=1, trace=True).trace
    assert plain is not None
    assert "people" not in plain


def test_log_odds_and_unknown_blocked_are_scenario_properties() -> None:
    b = indoorsim.scenario("B")
    assert (b.local_map_model, b.planner_unknown) == ("hits", "free")
    with pytest.raises(ValueError, match=re.escape("planner.unknown must be")):
        b.planner_unknown = "blocked"
    assert b.planner_unknown == "free"
    plain = indoorsim.run(b, "rrt-connect", seed=3).metrics
    b.local_map_model = "log_odds"
    b.planner_unknown = "blocked"
    carved = indoorsim.run(b, "rrt-connect", seed=3).metrics
    assert carved["status"] == "reached"
    assert set(carved) == set(plain), "no new record keys"
    with pytest.raises(ValueError, match="planner_unknown must be"):
        b.planner_unknown = "maybe"
    with pytest.raises(ValueError, match=re.escape("planner.unknown must be")):
        b.local_map_model = "hits"
    assert 'unknown = "blocked"' in b.to_toml()
    assert 'model = "log_odds"' in b.to_toml()


def test_turn_while_travel_adds_curvature_and_stops_to_the_records() -> None:
    b = indoorsim.scenario("B")
    assert b.robot_motion == "turn_and_travel"
    assert b.robot_lookahead is None
    plain = indoorsim.run(b, "rrt-connect", seed=3).metrics
    assert "curvature_mean" not in plain
    b.robot_motion = "turn_while_travel"
    b.robot_turn_sigma = 0.02
    pursuing = indoorsim.run(b, "rrt-connect", seed=3).metrics
    assert pursuing["status"] == "reached"
    assert pursuing["curvature_mean"] == pytest.approx(pursuing["rotation_rad"] / pursuing["distance"])
    assert pursuing["stops"] >= 0
