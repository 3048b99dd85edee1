"""``bench``: the native benchmark, plus progress bars and ``concurrent.futures`` executors.

With ``executor=`` the benchmark is cut into shards (``shard=(k, n)``: the runs
with ``run_index % n == k``), each shard runs as one picklable work unit on the
executor, and ``merge`` joins the shards exactly as ``indoorsim merge`` joins
``bench --shard`` outputs, so the records equal a local run's (time fields
aside).
"""

from __future__ import annotations

import concurrent.futures
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

from indoorsim import _indoorsim
from indoorsim._indoorsim import Scenario
from indoorsim._records import Records

if TYPE_CHECKING:
    from indoorsim._indoorsim import _ParamValue, _Planner

Progress = Callable[[int, int], object]
"""``progress(done, total)``: missions finished so far, missions in the benchmark."""

DEFAULT_SHARDS = 8
"""Work units of an executor run when ``shards`` is not given (at most ``runs``)."""


def _bench_shard(
    scenarios: Any,
    planners: Any,
    runs: int,
    seed: int,
    threads: int | None,
    params: Any,
    shard: tuple[int, int],
) -> Records:
    """One work unit on an executor's worker: shard ``shard`` of the benchmark."""
    return _indoorsim.bench(scenarios, planners, runs, seed, threads, params, shard=shard)


def _tqdm_progress() -> tuple[Progress | None, Callable[[], None]]:
    """A ``progress`` callback drawing a tqdm bar, and a function closing it (no bar without tqdm)."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, lambda: None
    bar: Any = None

    def update(done: int, total: int) -> None:
        nonlocal bar
        if bar is None:
            bar = tqdm(total=total, unit="mission")
        bar.update(done - bar.n)

    def close() -> None:
        if bar is not None:
            bar.close()

    return update, close


def bench(
    scenarios: Scenario | str | Iterable[Scenario | str],
    planners: _Planner | Iterable[_Planner] | None = None,
    runs: int = 100,
    seed: int = 0,
    threads: int | None = None,
    params: dict[str, dict[str, _ParamValue]] | None = None,
    *,
    executor: concurrent.futures.Executor | None = None,
    shards: int | None = None,
    progress: Progress | bool | None = None,
) -> Records:
    """Run ``runs`` missions of every planner on every scenario; returns their records in run order.

    ``scenarios`` is a ``Scenario``, a built-in name or an iterable of them;
    ``planners`` a registry name, a Python planner object or an iterable of
    them (``None``: the source study's four). Run ``i`` uses the seed
    ``run_seed(seed, i)`` for every planner, whatever ``threads`` (per process;
    ``None``: one per core) is. ``params`` maps a built-in planner's name to
    its parameter overrides. See the native ``indoorsim._indoorsim.bench`` for
    errors and Ctrl-C (``KeyboardInterrupt`` with the finished ``records``).

    ``executor``: any ``concurrent.futures.Executor`` (a ``ProcessPoolExecutor``,
    ``dask.distributed.Client(...).get_executor()``, Ray's
    ``RayExecutor``). The benchmark is cut into ``shards`` work units
    (default ``min(runs, 8)``; each is shard ``(k, shards)``, the runs with
    ``run_index % shards == k``), which must pickle: scenarios and built-in
    planner names do, Python planners must be importable classes. The merged
    records equal a local run's apart from time fields (the meta line keeps
    the first shard's ``threads`` and ``cpu``).

    ``progress``: ``progress(done, total)`` called as missions finish (on the
    calling thread; with an executor, per finished work unit, counting its
    missions), or ``True`` for a tqdm bar when tqdm is installed.
    """
    close: Callable[[], None] = lambda: None  # noqa: E731
    callback: Progress | None
    if progress is True:
        callback, close = _tqdm_progress()
    elif progress is False:
        callback = None
    else:
        callback = progress
    try:
        if executor is None:
            return _indoorsim.bench(scenarios, planners, runs, seed, threads, params, progress=callback)
        return _bench_on(executor, scenarios, planners, runs, seed, threads, params, shards, callback)
    finally:
        close()


def _bench_on(
    executor: concurrent.futures.Executor,
    scenarios: Any,
    planners: Any,
    runs: int,
    seed: int,
    threads: int | None,
    params: Any,
    shards: int | None,
    progress: Progress | None,
) -> Records:
    """``bench`` as ``shards`` work units on ``executor``, merged in run order."""
    count = min(runs, DEFAULT_SHARDS) if shards is None else shards
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"shards must be an integer >= 1, got {count!r}")
    # Lists, not one-shot iterators: every work unit gets the same ones.
    if not isinstance(scenarios, str | Scenario):
        scenarios = list(scenarios)
    if planners is not None and not isinstance(planners, str) and not hasattr(planners, "plan"):
        planners = list(planners)
    futures = [
        executor.submit(_bench_shard, scenarios, planners, runs, seed, threads, params, (k, count))
        for k in range(count)
    ]
    try:
        parts: list[Records] = []
        done = 0
        total: int | None = None
        for future in concurrent.futures.as_completed(futures):
            part = future.result()
            parts.append(part)
            if progress is not None:
                done += len(part)
                if total is None:
                    total = _mission_total(part, runs)
                progress(done, total)
    except BaseException:
        for future in futures:
            future.cancel()
        raise
    return _indoorsim.merge(parts)


def _mission_total(part: Records, runs: int) -> int:
    """Missions of the whole benchmark, from one shard's meta line."""
    meta = part.meta or {}
    scenarios = len(meta.get("scenarios", []))
    planners = len(meta.get("shard", {}).get("planners", []))
    return scenarios * planners * runs
