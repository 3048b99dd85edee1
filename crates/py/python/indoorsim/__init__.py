"""Simulate indoor missions of a differential-drive robot and benchmark planners.

Grids are numpy arrays indexed ``[row, col]`` (row-major, ``H x W``) with the
canonical ``uint8`` values 0 free, 1 occupied, 2 unknown. Coordinates are
continuous cells: origin at the top-left corner of the map, ``x`` along
columns, ``y`` along rows (down), headings in radians from +x toward +y.

Everything public is re-exported here from the native module
``indoorsim._indoorsim``; import from ``indoorsim``, not from the native
module.
"""

from indoorsim._indoorsim import Map, PlanningError, __version__

__all__ = ["Map", "PlanningError", "__version__"]
