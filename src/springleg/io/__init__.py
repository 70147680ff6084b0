"""Configuration files and result files: a thin layer above the library.

Public API (by module):

- ``config``: ``Config``, ``load_config``, ``parse_config``, ``dump_config``: TOML configs.
- ``output``: ``STRIDE_CSV_COLUMNS``, ``write_strides_csv``, ``write_trajectory_csv``.
- ``tables``: ``write_branch_csv``, ``write_netcdf`` (xarray is imported on use).
"""

from springleg._exports import lazy_exports
from springleg.io.config import Config, dump_config, load_config, parse_config
from springleg.io.output import STRIDE_CSV_COLUMNS, write_strides_csv, write_trajectory_csv

__all__ = [
    "STRIDE_CSV_COLUMNS",
    "Config",
    "dump_config",
    "load_config",
    "parse_config",
    "write_branch_csv",
    "write_netcdf",
    "write_strides_csv",
    "write_trajectory_csv",
]

__getattr__, __dir__ = lazy_exports(
    __name__, {n: f"{__name__}.tables" for n in ("write_branch_csv", "write_netcdf")}, globals()
)
