"""NetCDF result files: created by xarray from the variable table, appended sample by sample.

The file is created with an unlimited `time` dimension, so a run appends depth-time
samples as it goes (bounded memory) and a reader can open it at any moment; `completed`
is 0 until the run has finished and the final attributes are written.
"""

from __future__ import annotations

import math
from pathlib import Path

import netCDF4
import numpy as np
import xarray as xr

from liqsim.output.variables import BY_NAME, COORDINATES, VARIABLES


def _attr_value(v):
    if v is None:
        return math.nan
    if isinstance(v, bool):
        return int(v)
    return v


class ResultWriter:
    """Append-only writer of one result file.

    Parameters
    ----------
    path : path of the NetCDF file (overwritten)
    z : sub-layer centre heights (m)
    sigma0 : initial effective static stress at z (Pa)
    attrs : global attributes known at the start (`completed` is set to 0)
    """

    def __init__(self, path: str | Path, z: np.ndarray, sigma0: np.ndarray, attrs: dict):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        nz = len(z)
        data_vars = {}
        for v in VARIABLES:
            shape = tuple(0 if d == "time" else nz for d in v.dims)
            values = sigma0 if v.name == "sigma0" else np.zeros(shape, dtype=v.dtype)
            data_vars[v.name] = (v.dims, values, {"units": v.units, "long_name": v.long_name})
        coords = {}
        for c in COORDINATES:
            values = np.asarray(z, float) if c.name == "z" else np.zeros(0)
            coords[c.name] = (c.dims, values, {"units": c.units, "long_name": c.long_name})
        attrs = {k: _attr_value(v) for k, v in {**attrs, "completed": 0}.items()}
        ds = xr.Dataset(data_vars, coords=coords, attrs=attrs)
        encoding = {
            name: {"_FillValue": None}
            for name in list(data_vars) + list(coords)
            if BY_NAME[name].dtype == "f8"
        }
        ds.to_netcdf(self.path, unlimited_dims=["time"], encoding=encoding, format="NETCDF4")
        self._nc = netCDF4.Dataset(self.path, "a")
        self.n = 0

    def append(self, times: list[float], rows: list[dict]) -> None:
        """Append samples (one dict of variables per time) and flush to disk."""
        if not times:
            return
        k0, k1 = self.n, self.n + len(times)
        nc = self._nc
        nc["time"][k0:k1] = np.asarray(times)
        for v in VARIABLES:
            if "time" not in v.dims:
                continue
            block = np.asarray([row[v.name] for row in rows])
            nc[v.name][k0:k1, ...] = block
        self.n = k1
        nc.sync()

    def set_attrs(self, attrs: dict) -> None:
        for k, v in attrs.items():
            self._nc.setncattr(k, _attr_value(v))
        self._nc.sync()

    def close(self, completed: bool, attrs: dict | None = None) -> None:
        """Write final attributes; `completed = 1` only when the run finished."""
        self.set_attrs({**(attrs or {}), "completed": 1 if completed else 0})
        self._nc.close()
