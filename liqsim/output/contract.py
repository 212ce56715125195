"""Check a result file against the result-file contract (`liqsim check`, docs/result_file.md).

The contract is the declared variable table of `liqsim.output.variables`: every coordinate
and variable there, with its dimensions, its `units` and a `long_name`; finite values;
`time` and `z` strictly increasing; every global attribute of `GLOBAL_ATTRIBUTES`; and
`completed = 1` unless a partial file (an interrupted run) is accepted. Nothing else in a
file is judged, so extra variables, attributes and the `analysis` group are allowed.
"""

from __future__ import annotations

from pathlib import Path

import netCDF4
import numpy as np

from liqsim.errors import LiqsimError
from liqsim.output.variables import COORDINATES, GLOBAL_ATTRIBUTES, VARIABLES, Variable

# global attributes that hold text; every other one holds a number
TEXT_ATTRIBUTES = frozenset({"liqsim_version", "config"})

# numpy dtype kinds each declared dtype accepts ("f8" data stored as f4 is still a float)
_KINDS = {"f": "f", "i": "iu"}

_NETCDF_MAGIC = (b"\x89HDF\r\n\x1a\n", b"CDF")


def _open(path: str | Path) -> netCDF4.Dataset:
    p = Path(path)
    if not p.exists():
        raise LiqsimError(f"Result file `{path}` does not exist.")
    if not p.is_file():
        raise LiqsimError(f"Result file `{path}` is not a file.")
    try:
        with p.open("rb") as f:
            magic = f.read(8)
    except OSError as exc:
        raise LiqsimError(f"Result file `{path}` cannot be read: {exc.strerror}.") from None
    if not magic.startswith(_NETCDF_MAGIC):
        raise LiqsimError(
            f"`{path}` is not a NetCDF file (neither NetCDF4/HDF5 nor NetCDF3); `liqsim check` "
            "reads the result files written by `liqsim run`."
        )
    try:
        return netCDF4.Dataset(p, "r")
    except OSError as exc:
        raise LiqsimError(f"`{path}` is not a readable NetCDF file: {exc}.") from None


def _variable_problems(nc: netCDF4.Dataset, v: Variable) -> list[str]:
    kind = "coordinate" if v in COORDINATES else "variable"
    if v.name not in nc.variables:
        return [f"{kind} `{v.name}` missing"]
    var = nc.variables[v.name]
    out = []
    if tuple(var.dimensions) != v.dims:
        out.append(f"{kind} `{v.name}` has dims {tuple(var.dimensions)}, expected {v.dims}")
    units = getattr(var, "units", None)
    if units is None:
        out.append(f"{kind} `{v.name}` has no `units` attribute (expected {v.units!r})")
    elif units != v.units:
        out.append(f"{kind} `{v.name}` has units {units!r}, expected {v.units!r}")
    if not getattr(var, "long_name", ""):
        out.append(f"{kind} `{v.name}` has no `long_name` attribute")
    if var.dtype.kind not in _KINDS[v.dtype[0]]:
        out.append(f"{kind} `{v.name}` has dtype {var.dtype}, expected {v.dtype}")
        return out
    values = np.ma.filled(np.ma.asarray(var[:], dtype=float), np.nan)
    bad = int(np.count_nonzero(~np.isfinite(values)))
    if bad:
        out.append(f"{kind} `{v.name}` has {bad} missing or non-finite value(s)")
    elif kind == "coordinate" and values.size > 1 and not (np.diff(values) > 0).all():
        out.append(f"coordinate `{v.name}` is not strictly increasing")
    return out


def _attribute_problems(nc: netCDF4.Dataset, partial: bool) -> list[str]:
    out = []
    present = set(nc.ncattrs())
    for name in GLOBAL_ATTRIBUTES:
        if name not in present:
            out.append(f"global attribute `{name}` missing")
            continue
        value = nc.getncattr(name)
        is_text = isinstance(value, str)
        shown = repr(value.tolist() if isinstance(value, np.ndarray | np.generic) else value)
        if name in TEXT_ATTRIBUTES and not is_text:
            out.append(f"global attribute `{name}` is {shown}, expected text")
        elif name not in TEXT_ATTRIBUTES and (is_text or np.size(value) != 1):
            out.append(f"global attribute `{name}` is {shown}, expected one number")
    if "completed" in present:
        value = nc.getncattr("completed")
        if not isinstance(value, str) and np.size(value) == 1:
            done = float(np.ravel(value)[0])
            if done not in (0.0, 1.0):
                out.append(f"`completed` is {done:g}, expected 1 (finished) or 0 (partial)")
            elif done == 0.0 and not partial:
                out.append("`completed` is 0: the run did not finish (a partial file)")
    return out


def contract_problems(path: str | Path, partial: bool = False) -> list[str]:
    """What in a result file breaks the result-file contract; empty when it holds.

    Parameters
    ----------
    path : str or Path
        A NetCDF result file.
    partial : bool
        Accept ``completed = 0`` (the file of an interrupted or still running run).

    Returns
    -------
    list of str
        One line per problem, naming the variable or attribute and what was expected.

    Raises
    ------
    LiqsimError
        The path does not exist, cannot be read or is not a NetCDF file.
    """
    with _open(path) as nc:
        nc.set_auto_mask(True)
        out = []
        for v in COORDINATES + VARIABLES:
            out += _variable_problems(nc, v)
        out += _attribute_problems(nc, partial)
    return out
