"""Store the front trajectory and the summary in the result file's `analysis` group."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import h5py
import netCDF4
import numpy as np

from liqsim.errors import LiqsimError

if TYPE_CHECKING:
    from liqsim.analysis.results import Analysis

GROUP = "analysis"
_ATTRIBUTE_LIMIT = 48_000


def _variables(analysis: Analysis) -> dict[str, tuple[np.ndarray, str]]:
    return {
        "front_height": (
            analysis.front_height,
            "compaction-front height z_front(t), centred time window (liqsim analyze)",
        ),
        "front_height_online": (
            analysis.front_height_online,
            "compaction-front height with a trailing time window, as the `until: "
            "front_height` stop condition sees it",
        ),
        "front_fit": (
            analysis.front_fit_curve(),
            "straight front line fitted over [t_i, t_f] of each shaking event",
        ),
    }


def _attributes(summary: dict[str, Any]) -> dict[str, Any]:
    """Top-level scalars of the summary as NetCDF attributes (bool -> 0/1, None skipped)."""
    out: dict[str, Any] = {}
    for key, value in summary.items():
        if isinstance(value, bool):
            out[key] = int(value)
        elif isinstance(value, int | float | str):
            out[key] = value
    text = json.dumps(summary)
    if len(text) > _ATTRIBUTE_LIMIT:  # HDF5 keeps attributes in the object header (64 KiB)
        text = json.dumps({k: v for k, v in summary.items() if k != "pressure_profiles"})
    out["summary_json"] = text
    return out


def _same_layout(group: netCDF4.Group, names: list[str], nt: int) -> bool:
    dim = group.dimensions.get("time")
    return dim is not None and len(dim) == nt and all(n in group.variables for n in names)


def _update_attributes(group: netCDF4.Group, attrs: dict[str, Any]) -> None:
    """Set attributes that changed and drop stale ones; unchanged ones are not rewritten
    (rewriting an HDF5 attribute leaves dead space, so an unchanged re-analysis would grow
    the file)."""
    for key in group.ncattrs():
        if key not in attrs:
            group.delncattr(key)
    for key, value in attrs.items():
        if key in group.ncattrs():
            old, new = np.asarray(group.getncattr(key)), np.asarray(value)
            if old.dtype.kind == new.dtype.kind and np.array_equal(old, new):
                continue
            group.delncattr(key)
        group.setncattr(key, value)


def write_analysis(path: str | Path, analysis: Analysis) -> str:
    """Write (or overwrite) the `analysis` group of a NetCDF4 result file.

    The group has its own `time` dimension and coordinate (a copy of the root one), so it
    never touches the root group that the contract check reads. A group of the same layout
    is overwritten in place (the file does not grow on re-analysis); otherwise the old group
    is deleted first.

    Parameters
    ----------
    path : str or Path
    analysis : Analysis

    Returns
    -------
    str
        `analysis group`, or why nothing was stored (a NetCDF3 file cannot hold groups).

    Raises
    ------
    LiqsimError
        The file cannot be written.
    """
    path = Path(path)
    if not h5py.is_hdf5(path):
        return "not stored: the file is not NetCDF4/HDF5, which groups need"
    time = analysis.record.time
    variables = _variables(analysis)
    attrs = _attributes({k: v for k, v in analysis.summary.items()})
    names = list(variables)
    try:
        with netCDF4.Dataset(path, "a") as nc:
            group = nc.groups.get(GROUP)
            if group is not None and _same_layout(group, names, time.size):
                group.variables["time"][:] = time
                for name, (values, _) in variables.items():
                    group.variables[name][:] = values
                _update_attributes(group, attrs)
                return "analysis group"
            stale = group is not None
        if stale:
            with h5py.File(path, "a") as f:
                del f[GROUP]
        with netCDF4.Dataset(path, "a") as nc:
            group = nc.createGroup(GROUP)
            group.createDimension("time", time.size)
            tvar = group.createVariable("time", "f8", ("time",))
            tvar[:] = time
            tvar.units = "s"
            tvar.long_name = "simulated time since the start of shaking"
            for name, (values, long_name) in variables.items():
                var = group.createVariable(name, "f8", ("time",), fill_value=np.nan)
                var[:] = values
                var.units = "m"
                var.long_name = long_name
            group.setncatts(attrs)
    except OSError as exc:
        raise LiqsimError(
            f"Could not write the analysis into `{path}` ({exc}); is it writable and not open "
            "in another program?"
        ) from None
    return "analysis group"
