"""indoorsim.Map: numpy round trips, zero-copy views, metadata, bad input."""

from __future__ import annotations

import gc
import math

import numpy as np
import numpy.typing as npt
import pytest

import indoorsim
from indoorsim import Map


def test_from_numpy_uint8_round_trips(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room)
    assert m.cells.dtype == np.uint8
    assert m.cells.shape == room.shape
    np.testing.assert_array_equal(m.cells, room)


def test_from_numpy_bool_maps_true_to_occupied(rng: np.random.Generator) -> None:
    occupied = rng.random((9, 13)) < 0.3
    m = Map.from_numpy(occupied)
    np.testing.assert_array_equal(m.cells, occupied.astype(np.uint8))
    np.testing.assert_array_equal(m.blocked, occupied)


@pytest.mark.parametrize("shape", [(1, 1), (1, 17), (23, 1), (31, 64), (100, 3)])
def test_from_numpy_random_grids_round_trip(rng: np.random.Generator, shape: tuple[int, int]) -> None:
    cells = rng.integers(0, 3, size=shape, dtype=np.uint8)
    m = Map.from_numpy(cells)
    np.testing.assert_array_equal(m.cells, cells)
    assert m.shape == shape
    assert (m.height, m.width) == shape


def test_from_numpy_non_contiguous_input_keeps_logical_order(rng: np.random.Generator) -> None:
    base = rng.integers(0, 3, size=(20, 30), dtype=np.uint8)
    for view in (base.T, base[::2, ::3], base[::-1, 5:], np.asfortranarray(base)):
        m = Map.from_numpy(view)
        np.testing.assert_array_equal(m.cells, view)
        assert m.cells.flags.c_contiguous


def test_from_numpy_copies_the_input(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room)
    room[2, 2] = 1
    assert m.cells[2, 2] == 0
    assert not np.shares_memory(m.cells, room)


def test_cells_is_a_zero_copy_view_owned_by_the_map(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room)
    first, second = m.cells, m.cells
    assert first.base is m  # type: ignore[comparison-overlap]
    assert np.shares_memory(first, second)
    assert first.ctypes.data == second.ctypes.data
    assert first.strides == (room.shape[1], 1)


def test_cells_is_read_only(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room)
    view = m.cells
    assert not view.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        view[1, 1] = 1
    with pytest.raises(ValueError, match="WRITEABLE"):
        view.setflags(write=True)
    writable = view.copy()
    writable[1, 1] = 1
    assert m.cells[1, 1] == 0


def test_cells_view_keeps_the_map_alive(room: npt.NDArray[np.uint8]) -> None:
    view = Map.from_numpy(room).cells
    gc.collect()
    # The Map is referenced only through the view's base; its grid must still be there.
    assert isinstance(view.base, Map)
    np.testing.assert_array_equal(view, room)
    junk = [Map.from_numpy(np.ones((50, 50), dtype=np.uint8)) for _ in range(20)]
    del junk
    gc.collect()
    np.testing.assert_array_equal(view, room)


def test_blocked_counts_unknown_as_blocked(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room)
    blocked = m.blocked
    assert blocked.dtype == np.bool_
    np.testing.assert_array_equal(blocked, room != 0)
    assert blocked[1, 5]
    assert not np.shares_memory(blocked, m.cells)
    assert blocked.flags.writeable


def test_counts_match_numpy(rng: np.random.Generator) -> None:
    cells = rng.integers(0, 3, size=(37, 41), dtype=np.uint8)
    counts = Map.from_numpy(cells).counts()
    assert counts == {
        "free": int(np.count_nonzero(cells == 0)),
        "occupied": int(np.count_nonzero(cells == 1)),
        "unknown": int(np.count_nonzero(cells == 2)),
    }


def test_no_georef_by_default(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room)
    assert m.resolution is None
    assert m.origin is None


def test_georef_from_arguments(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room, resolution=0.05, origin=(-10.0, -2.5, 0.25))
    assert m.resolution == 0.05
    assert m.origin == (-10.0, -2.5, 0.25)
    assert Map.from_numpy(room, resolution=0.1).origin == (0.0, 0.0, 0.0)


def test_repr_names_size_counts_and_georef(room: npt.NDArray[np.uint8]) -> None:
    assert repr(Map.from_numpy(room)) == "Map(width=7, height=5, free=13, occupied=21, unknown=1)"
    with_geo = Map.from_numpy(room, resolution=0.05, origin=(-10.0, 2.0, 0.5))
    assert repr(with_geo) == (
        "Map(width=7, height=5, free=13, occupied=21, unknown=1, resolution=0.05, origin=(-10.0, 2.0, 0.5))"
    )


def test_equality_compares_cells_and_georef(room: npt.NDArray[np.uint8]) -> None:
    assert Map.from_numpy(room) == Map.from_numpy(room.copy())
    other = room.copy()
    other[2, 2] = 2
    assert Map.from_numpy(room) != Map.from_numpy(other)
    assert Map.from_numpy(room) != Map.from_numpy(room, resolution=1.0)
    assert Map.from_numpy(room) != "not a map"
    with pytest.raises(TypeError):
        hash(Map.from_numpy(room))


def test_map_is_immutable(room: npt.NDArray[np.uint8]) -> None:
    m = Map.from_numpy(room)
    with pytest.raises(AttributeError):
        m.cells = room  # type: ignore[misc]
    with pytest.raises(TypeError):
        Map()


@pytest.mark.parametrize(
    ("cells", "message"),
    [
        (np.zeros(5, dtype=np.uint8), "2-d array"),
        (np.zeros((2, 3, 4), dtype=np.uint8), "got 3 dimensions"),
        (np.zeros((0, 4), dtype=np.uint8), r"empty, got shape \(0, 4\)"),
        (np.zeros((4, 0), dtype=np.bool_), "empty"),
        (np.zeros((3, 3), dtype=np.int64), "dtype bool or uint8, got int64"),
        (np.zeros((3, 3), dtype=np.float32), "got float32"),
        (np.zeros((3, 3), dtype=np.int8), "got int8"),
    ],
)
def test_from_numpy_bad_array_raises_value_error(cells: npt.NDArray[np.generic], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        Map.from_numpy(cells)  # type: ignore[arg-type]


def test_from_numpy_out_of_range_value_names_the_cell(room: npt.NDArray[np.uint8]) -> None:
    room[3, 4] = 255
    with pytest.raises(ValueError, match=r"cells\[3, 4\] is 255"):
        Map.from_numpy(room)


@pytest.mark.parametrize("cells", [[[0, 1], [1, 0]], None, "map.png", 3])
def test_from_numpy_non_array_raises_type_error(cells: object) -> None:
    with pytest.raises(TypeError, match=r"numpy\.ndarray"):
        Map.from_numpy(cells)  # type: ignore[arg-type]


@pytest.mark.parametrize("resolution", [0.0, -0.05, math.nan, math.inf])
def test_from_numpy_bad_resolution_raises(room: npt.NDArray[np.uint8], resolution: float) -> None:
    with pytest.raises(ValueError, match="resolution must be > 0 and finite"):
        Map.from_numpy(room, resolution=resolution)


def test_from_numpy_bad_origin_raises(room: npt.NDArray[np.uint8]) -> None:
    with pytest.raises(ValueError, match="origin needs a resolution"):
        Map.from_numpy(room, origin=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="origin yaw must be finite, got NaN"):
        Map.from_numpy(room, resolution=0.05, origin=(0.0, 0.0, math.nan))


def test_planning_error_is_a_runtime_error() -> None:
    assert issubclass(indoorsim.PlanningError, RuntimeError)
    with pytest.raises(RuntimeError, match="no route"):
        raise indoorsim.PlanningError("no route")
    assert indoorsim.PlanningError.__module__ == "indoorsim"


def test_package_exports() -> None:
    assert set(indoorsim.__all__) == {
        "Map",
        "PlanningError",
        "Records",
        "RunResult",
        "ScenarioWarning",
        "load_jsonl",
        "merge",
        "plot",
        "render",
        "summary_frame",
        "to_pandas",
        "save_jsonl",
        "Scenario",
        "__version__",
        "bench",
        "compare",
        "load_map",
        "load_scenario",
        "plan",
        "planners",
        "run",
        "scenario",
        "scenarios",
        "sense",
        "summarize",
    }
    for name in indoorsim.__all__:
        assert hasattr(indoorsim, name)
    assert indoorsim.Map is indoorsim._indoorsim.Map
    assert indoorsim.__version__.count(".") == 2
    assert Map.__module__ == "indoorsim"


def test_docstrings_on_public_api() -> None:
    assert indoorsim.__doc__
    for obj in (Map, indoorsim.PlanningError, Map.from_numpy, Map.counts):
        assert obj.__doc__, obj
    for prop in ("cells", "blocked", "shape", "width", "height", "resolution", "origin"):
        assert getattr(Map, prop).__doc__, prop
