"""Shared fixtures of the indoorsim Python tests."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pytest


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator, so every test run sees the same arrays."""
    return np.random.default_rng(20200613)


@pytest.fixture
def room() -> npt.NDArray[np.uint8]:
    """A 5 x 7 room ([row, col]): walls all around, one unknown cell, one inner obstacle."""
    cells = np.zeros((5, 7), dtype=np.uint8)
    cells[0, :] = 1
    cells[-1, :] = 1
    cells[:, 0] = 1
    cells[:, -1] = 1
    cells[2, 3] = 1
    cells[1, 5] = 2
    return cells
