"""Type stubs of the native module ``indoorsim._indoorsim`` (checked by mypy.stubtest)."""

from typing import final

import numpy as np
import numpy.typing as npt

__all__ = ["Map", "PlanningError", "__version__"]

__version__: str
"""The package version (the Cargo version of the bindings)."""

class PlanningError(RuntimeError):
    """A planner failed to find a route (budget exhausted, start or goal blocked, ...)."""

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
