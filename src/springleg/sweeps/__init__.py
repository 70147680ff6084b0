"""Parameter grids -> labelled arrays, computed serially, over processes, or with dask.

Public API:

| name | what |
|---|---|
| ``Axis``, ``parse_axis`` | one axis of a grid (``NAME=START:STOP:NUM``) |
| ``stability_map`` | the periodic gait and its class at every grid point (an xarray Dataset) |
| ``CLASSES``, ``EXECUTORS`` | the class names (in code order) and the executors |
"""

from springleg.sweeps.grid import Axis, parse_axis
from springleg.sweeps.stability import CLASSES, EXECUTORS, stability_map

__all__ = ["CLASSES", "EXECUTORS", "Axis", "parse_axis", "stability_map"]
