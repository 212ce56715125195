"""NetCDF result files: created by xarray from the variable table, appended sample by sample.

The samples go to a working copy beside the result (``out.nc`` -> ``out.nc.part``) with an
unlimited `time` dimension (bounded memory). The result path itself only ever receives
whole, closed files by an atomic rename: a snapshot of the working copy at every
checkpoint (`ResultWriter.publish`, ``completed = 0``) and the finished file at the end
(`ResultWriter.close`). A kill during a write can therefore damage only the working copy;
the published file stays readable and is marked ``completed = 1`` only by a run that
finished (docs/reliability.md).
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
from pathlib import Path

import netCDF4
import numpy as np
import xarray as xr

from liqsim.errors import LiqsimError
from liqsim.output.checkpoint import atomic_output, fsync_dir, fsync_file
from liqsim.output.variables import BY_NAME, COORDINATES, VARIABLES

# the depth-time and time-series variables a sample carries
SAMPLE_VARIABLES = tuple(v for v in VARIABLES if "time" in v.dims)


def _attr_value(v):
    if v is None:
        return math.nan
    if isinstance(v, bool):
        return int(v)
    return v


def part_path(path: str | Path) -> Path:
    """The working copy a run appends to: ``out.nc`` -> ``out.nc.part``."""
    p = Path(path)
    return p.with_name(p.name + ".part")


class ResultWriter:
    """Writer of one result file: appends to a working copy, publishes it atomically.

    Parameters
    ----------
    path : path
        The result file. It is not touched until `publish` or `close`.
    z : numpy.ndarray
        Sub-layer centre heights (m).
    sigma0 : numpy.ndarray
        Initial effective static stress at z (Pa).
    attrs : dict
        Global attributes known at the start (`completed` is set to 0).
    """

    def __init__(self, path: str | Path, z: np.ndarray, sigma0: np.ndarray, attrs: dict):
        self.path = Path(path)
        self.part = part_path(self.path)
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
        with contextlib.suppress(FileNotFoundError):
            self.part.unlink()  # a working copy left by a killed run
        ds.to_netcdf(self.part, unlimited_dims=["time"], encoding=encoding, format="NETCDF4")
        self._nc: netCDF4.Dataset | None = netCDF4.Dataset(self.part, "a")
        self.n = 0

    @property
    def _open(self) -> netCDF4.Dataset:
        if self._nc is None:
            raise RuntimeError(f"result writer for {self.path} is closed")
        return self._nc

    def append(self, times: list[float], rows: list[dict]) -> None:
        """Append samples (one dict of variables per time) to the working copy."""
        if not times:
            return
        block = {v.name: np.asarray([row[v.name] for row in rows]) for v in SAMPLE_VARIABLES}
        self.append_block(np.asarray(times, dtype=float), block)

    def append_block(self, times: np.ndarray, block: dict[str, np.ndarray]) -> None:
        """Append samples given as arrays with a leading time axis (one per variable)."""
        if len(times) == 0:
            return
        k0, k1 = self.n, self.n + len(times)
        nc = self._open
        nc["time"][k0:k1] = np.asarray(times)
        for v in SAMPLE_VARIABLES:
            nc[v.name][k0:k1, ...] = block[v.name]
        self.n = k1
        nc.sync()

    def set_attrs(self, attrs: dict) -> None:
        nc = self._open
        for k, v in attrs.items():
            nc.setncattr(k, _attr_value(v))
        nc.sync()

    def publish(self, attrs: dict | None = None) -> None:
        """Replace the result file by a snapshot of the working copy (``completed = 0``).

        The working copy is closed (so the snapshot is a complete HDF5 file), copied to a
        temporary file beside the result, flushed to disk and renamed onto the result.
        """
        if attrs:
            self.set_attrs(attrs)
        self._open.close()
        self._nc = None
        with atomic_output(self.path) as tmp:
            shutil.copyfile(self.part, tmp)
        self._nc = netCDF4.Dataset(self.part, "a")

    def close(self, completed: bool, attrs: dict | None = None) -> None:
        """Write the final attributes and publish the working copy as the result file.

        `completed = 1` only when the run finished; the result file is replaced by one
        rename, so it is never seen half-written.
        """
        self.set_attrs({**(attrs or {}), "completed": 1 if completed else 0})
        self._open.close()
        self._nc = None
        fsync_file(self.part)
        os.replace(self.part, self.path)
        fsync_dir(self.path.parent)

    def discard(self) -> None:
        """Close and delete the working copy; the result file keeps its last published state."""
        if self._nc is not None:
            with contextlib.suppress(Exception):
                self._nc.close()
            self._nc = None
        with contextlib.suppress(FileNotFoundError):
            self.part.unlink()


def read_result_head(path: str | Path) -> dict:
    """Sample count, `completed` and `config` of a result file (cheap: no data read).

    Raises
    ------
    LiqsimError
        If the file is missing or not a readable NetCDF file.
    """
    try:
        with netCDF4.Dataset(path, "r") as nc:
            times = nc["time"][:]
            return {
                "n": int(len(nc.dimensions["time"])),
                "last_time": float(times[-1]) if len(times) else math.nan,
                "completed": int(getattr(nc, "completed", 0)),
                "config": str(getattr(nc, "config", "")),
            }
    except (OSError, KeyError, IndexError) as exc:
        raise LiqsimError(f"Result file `{path}` cannot be read: {exc}") from None


def read_samples(path: str | Path, n: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The first `n` samples of a result file: times and one array per sample variable."""
    try:
        with netCDF4.Dataset(path, "r") as nc:
            nc.set_auto_mask(False)
            times = np.array(nc["time"][:n])
            block = {v.name: np.array(nc[v.name][:n, ...]) for v in SAMPLE_VARIABLES}
    except (OSError, KeyError, IndexError) as exc:
        raise LiqsimError(f"Result file `{path}` cannot be read: {exc}") from None
    if len(times) != n:
        raise LiqsimError(f"Result file `{path}` holds {len(times)} samples, expected {n}.")
    return times, block
