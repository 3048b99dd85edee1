"""Issue 18 beyond the fixes: shards and merge, executors (process pool, Dask), progress."""

from __future__ import annotations

import multiprocessing
import subprocess
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import indoorsim

TIME_KEYS = {"planning_time_s", "map_update_time_s", "wall_time_s"}
REPO = Path(__file__).resolve().parents[3]
CLI = ["cargo", "run", "--quiet", "--"]
PLANNERS = ["rrt", "rrt-connect"]


def untimed(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k not in TIME_KEYS} for r in records]


def same_benchmark(ours: indoorsim.Records, local: indoorsim.Records) -> None:
    """Equal apart from time fields; one meta line without a shard."""
    assert untimed(ours) == untimed(local)
    assert ours.meta is not None
    assert local.meta is not None
    assert "shard" not in ours.meta
    assert ours.meta["scenarios"] == local.meta["scenarios"]
    assert ours.meta["base_seed"] == local.meta["base_seed"]
    assert [s["planner"] for s in ours.summaries] == [s["planner"] for s in local.summaries]


@pytest.fixture(scope="module")
def local() -> indoorsim.Records:
    return indoorsim.bench(["A", "B"], PLANNERS, runs=6, seed=3, threads=1)


def test_shards_merge_into_the_unsharded_records(local: indoorsim.Records) -> None:
    parts = [indoorsim._indoorsim.bench(["A", "B"], PLANNERS, 6, 3, 1, shard=(k, 4)) for k in range(4)]
    assert parts[1].meta is not None
    assert parts[1].meta["shard"]["index"] == 1
    assert {r["run_index"] % 4 for r in parts[2]} == {2}
    same_benchmark(indoorsim.merge(reversed(parts)), local)
    with pytest.raises(ValueError, match="shard 3/4 is missing"):
        indoorsim.merge(parts[:3])
    other = indoorsim._indoorsim.bench(["A", "B"], PLANNERS, 6, 4, 1, shard=(3, 4))
    with pytest.raises(ValueError, match="meta field base_seed differs"):
        indoorsim.merge([*parts[:3], other])
    with pytest.raises(ValueError, match=r"shard must be \(k, n\) with 0 <= k < n, got \(4, 4\)"):
        indoorsim._indoorsim.bench("B", "rrt", 2, shard=(4, 4))


def test_bench_on_a_process_pool_equals_a_local_run(local: indoorsim.Records) -> None:
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
        records = indoorsim.bench(["A", "B"], PLANNERS, runs=6, seed=3, threads=1, executor=pool, shards=3)
    same_benchmark(records, local)


def test_bench_on_a_dask_cluster_equals_a_local_run(local: indoorsim.Records) -> None:
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        records = indoorsim.bench(
            [indoorsim.scenario("A"), "B"],
            PLANNERS,
            runs=6,
            seed=3,
            threads=1,
            executor=client.get_executor(),
        )
    same_benchmark(records, local)


class InlineExecutor(Executor):
    """Runs each work unit at once in this process (counts the units)."""

    def __init__(self) -> None:
        self.units = 0

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Future[Any]:
        self.units += 1
        future: Future[Any] = Future()
        future.set_result(fn(*args, **kwargs))
        return future


def test_executor_progress_counts_work_units_and_shards_are_checked(local: indoorsim.Records) -> None:
    executor = InlineExecutor()
    seen: list[tuple[int, int]] = []
    records = indoorsim.bench(
        ["A", "B"],
        PLANNERS,
        runs=6,
        seed=3,
        threads=1,
        executor=executor,
        progress=lambda d, t: seen.append((d, t)),
    )
    same_benchmark(records, local)
    assert executor.units == 6  # min(runs, 8)
    assert [t for _, t in seen] == [24] * 6
    assert seen[-1] == (24, 24)
    with pytest.raises(ValueError, match="shards must be an integer >= 1, got 0"):
        indoorsim.bench("B", "rrt", runs=2, executor=executor, shards=0)


def test_progress_callback_sees_every_mission() -> None:
    seen: list[tuple[int, int]] = []
    records = indoorsim.bench("B", PLANNERS, runs=3, threads=1, progress=lambda d, t: seen.append((d, t)))
    assert len(records) == 6
    assert seen[-1] == (6, 6)
    assert all(t == 6 for _, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_a_failing_progress_callback_stops_the_bench() -> None:
    def fail(done: int, total: int) -> None:
        raise RuntimeError("progress broke")

    with pytest.raises(RuntimeError, match="progress broke"):
        indoorsim.bench("B", "rrt", runs=3, threads=1, progress=fail)


def test_progress_true_draws_a_tqdm_bar(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("tqdm")
    records = indoorsim.bench("B", "rrt", runs=3, threads=1, progress=True)
    assert len(records) == 3
    assert "3/3" in capsys.readouterr().err


def test_to_pandas_and_summary_frame(local: indoorsim.Records) -> None:
    pd = pytest.importorskip("pandas")
    frame = indoorsim.to_pandas(local)
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns[:5]) == ["scenario", "planner", "run_index", "seed", "status"]
    assert len(frame) == len(local)
    assert frame["seed"].tolist() == [r["seed"] for r in local]
    summary = indoorsim.summary_frame(local.summaries)
    assert list(summary.columns[:4]) == ["scenario", "planner", "runs", "success_rate"]
    assert len(summary) == 4
    assert summary.loc[0, "plans_mean"] == local.summaries[0]["plans"]["mean"]
    assert "distance_ratio_ci95" in summary.columns
    means = (
        frame[frame["status"] == "reached"].groupby(["scenario", "planner"], sort=False)["distance"].mean()
    )
    assert means.tolist() == pytest.approx(summary["distance_mean"].tolist())


def test_render_and_plot_share_the_cli_drawing(tmp_path: Path) -> None:
    png = indoorsim.render("B", planner="rrt", seed=1, scale=0.5)
    assert png.startswith(b"\x89PNG")
    rgb = indoorsim.render("B", planner="rrt", seed=1, scale=0.5, format="array")
    assert rgb.dtype == np.uint8
    assert rgb.ndim == 3
    assert rgb.shape[2] == 3
    assert rgb.shape[1] == 400  # 800 cells x 0.5; the caption and legend go below the map
    gif = indoorsim.render("B", planner="rrt", seed=1, scale=0.25, format="gif", every=5)
    assert gif.startswith(b"GIF8")
    cli = tmp_path / "b.png"
    out = subprocess.run(
        [
            *CLI,
            "render",
            "--scenario",
            "B",
            "--planner",
            "rrt",
            "--seed",
            "1",
            "--scale",
            "0.5",
            "-o",
            str(cli),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    assert cli.read_bytes() == png
    records = indoorsim.bench("B", ["rrt", "rrt-connect"], runs=3, threads=1)
    chart = indoorsim.plot(records)
    assert chart.startswith(b"\x89PNG")
    assert indoorsim.plot(records, metric="plans", format="svg").startswith(b"<svg")
    path = tmp_path / "b.jsonl"
    indoorsim.save_jsonl(path, records)
    plotted = subprocess.run([*CLI, "plot", path, "-o", tmp_path / "c.png"], cwd=REPO, capture_output=True)
    assert plotted.returncode == 0
    assert (tmp_path / "c.png").read_bytes() == chart
    with pytest.raises(ValueError, match="metric must be one of"):
        indoorsim.plot(records, metric="seed")
    with pytest.raises(ValueError, match="format must be"):
        indoorsim.render("B", format="jpeg")  # type: ignore[call-overload]
