"""Parameter grids -> labelled arrays, computed serially, over processes, or with dask."""

from springleg.sweeps.grid import Axis, parse_axis
from springleg.sweeps.stability import CLASSES, stability_map

__all__ = ["CLASSES", "Axis", "parse_axis", "stability_map"]
