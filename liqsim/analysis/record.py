"""Read and check a result file (docs/interfaces.md contract) into plain numpy arrays."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
import yaml

from liqsim.errors import LiqsimError

# the result-file contract (docs/interfaces.md); `normal_stress` is an optional extra
ON_TIME_Z = (
    "u_sx",
    "u_sz",
    "porosity",
    "pressure",
    "pressure_gradient",
    "shear_stress",
    "grain_count",
)
ON_Z = ("sigma0",)
ON_TIME = (
    "wall_x",
    "wall_u",
    "mean_porosity",
    "surface_height",
    "settlement",
    "kinetic_energy",
    "max_overlap",
)
DEFAULT_GRAIN_DENSITY = 2640.0
DEFAULT_FLUID_DENSITY = 1000.0


@dataclass
class Record:
    """The arrays and attributes of one result file that the analysis uses (SI units)."""

    time: np.ndarray
    z: np.ndarray
    u_sx: np.ndarray
    u_sz: np.ndarray
    porosity: np.ndarray
    pressure: np.ndarray
    sigma0: np.ndarray
    wall_x: np.ndarray
    wall_u: np.ndarray
    surface_height: np.ndarray
    settlement: np.ndarray
    mean_porosity: np.ndarray
    normal_stress: np.ndarray | None
    u_terminal: float
    layer_height: float
    deborah: float | None
    phi0_file: float | None
    config: dict[str, Any] = field(default_factory=dict)
    version: str | None = None
    # the git commit that produced the file (liqsim.provenance); None in older files
    source_revision: str | None = None
    mode_attribute: str | None = None
    # contact shear stress across each sub-layer's mid-plane (Pa); None where not read
    shear_stress: np.ndarray | None = None

    @property
    def dz(self) -> float:
        """Sub-layer spacing (m)."""
        if self.z.size < 2:
            return float(self.layer_height)
        return float(np.median(np.diff(self.z)))

    @property
    def mode(self) -> str | None:
        """Fluid mode (`dry`, `hpp`, `dpp`) from the spec, else the `mode` attribute, else None."""
        fluid = self.config.get("fluid")
        mode = fluid.get("mode") if isinstance(fluid, dict) else None
        if mode is None:
            mode = self.mode_attribute
        return str(mode) if mode is not None else None

    @property
    def grain_density(self) -> float:
        """rho_s from `grains.density` of the spec (default 2640 kg/m3)."""
        return _section_number(self.config, "grains", "density", DEFAULT_GRAIN_DENSITY)

    @property
    def fluid_density(self) -> float:
        """rho_f from `fluid.density` of the spec (default 1000 kg/m3)."""
        return _section_number(self.config, "fluid", "density", DEFAULT_FLUID_DENSITY)

    @property
    def pressure_available(self) -> bool:
        """False in hpp/dry runs, whose P' variables are present but identically zero."""
        if self.mode in ("hpp", "dry"):
            return False
        return bool(np.nanmax(np.abs(self.pressure)) > 0.0)


def _section_number(config: dict[str, Any], section: str, key: str, default: float) -> float:
    node = config.get(section)
    value = node.get(key) if isinstance(node, dict) else None
    try:
        out = float(value)
    except (TypeError, ValueError):
        return default
    return out if math.isfinite(out) and out > 0 else default


def _attr_float(ds: xr.Dataset, name: str) -> float | None:
    value = ds.attrs.get(name)
    try:
        out = float(value)
    except (TypeError, ValueError):
        return None
    return out if math.isfinite(out) else None


def parse_config(text: Any) -> dict[str, Any]:
    """The resolved run spec from the `config` global attribute (YAML), {} when absent.

    Parameters
    ----------
    text : str or dict or None
        The attribute value.

    Returns
    -------
    dict
    """
    if text is None:
        return {}
    if isinstance(text, dict):
        return text
    try:
        data = yaml.safe_load(str(text))
    except yaml.YAMLError as exc:
        raise LiqsimError(
            f"The result file's `config` attribute is not valid YAML ({exc}); it should hold "
            "the resolved run spec."
        ) from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise LiqsimError(
            "The result file's `config` attribute must be a YAML mapping (the resolved run "
            f"spec), not a {type(data).__name__}."
        )
    return data


def _seconds(values: np.ndarray) -> np.ndarray:
    values = np.asarray(values)
    if np.issubdtype(values.dtype, np.timedelta64):
        return values / np.timedelta64(1, "s")
    return values.astype(float)


def record_from_dataset(ds: xr.Dataset) -> Record:
    """Check `ds` against the result-file contract and extract the arrays.

    Parameters
    ----------
    ds : xarray.Dataset
        An open result file (or an equivalent in-memory dataset).

    Returns
    -------
    Record

    Raises
    ------
    LiqsimError
        A contract variable or the `u_terminal` attribute is missing or bad, or the file
        holds fewer than two time samples.
    """
    missing = [n for n in ("time", "z") if n not in ds.variables]
    missing += [n for n in ON_TIME_Z + ON_Z + ON_TIME if n not in ds.variables]
    if missing:
        raise LiqsimError(
            f"The result file lacks the contract variable(s) {', '.join(missing)}; "
            "`liqsim analyze` needs the full result-file contract of docs/interfaces.md "
            "(coordinates time and z; depth-time fields, sigma0 and the wall and surface "
            "series). Was it written by an older or foreign tool?"
        )
    for names, dims in ((ON_TIME_Z, {"time", "z"}), (ON_Z, {"z"}), (ON_TIME, {"time"})):
        for name in names:
            if set(ds[name].dims) != dims:
                raise LiqsimError(
                    f"Variable `{name}` has dimensions {tuple(ds[name].dims)}; the contract "
                    f"expects {tuple(sorted(dims, reverse=True))}."
                )
    time = _seconds(ds["time"].values)
    z = np.asarray(ds["z"].values, dtype=float)
    if time.ndim != 1 or time.size < 2:
        raise LiqsimError(
            f"The result file holds {time.size} time sample(s); the analysis needs at least "
            "two (a front, a settlement rate and smoothed fields are functions of time). "
            "Was the run stopped right after it started?"
        )
    if not np.all(np.diff(time) > 0):
        raise LiqsimError("The result file's `time` coordinate is not strictly increasing.")
    if z.size < 1 or (z.size > 1 and not np.all(np.diff(z) > 0)):
        raise LiqsimError("The result file's `z` coordinate is empty or not strictly increasing.")
    u_terminal = _attr_float(ds, "u_terminal")
    if u_terminal is None or u_terminal <= 0:
        raise LiqsimError(
            f"The result file's `u_terminal` attribute is {ds.attrs.get('u_terminal')!r}; it "
            "must be the positive terminal settling velocity u_szC (m/s) that normalises the "
            "settling velocity (docs/physics.md §4)."
        )

    def tz(name: str) -> np.ndarray:
        return np.asarray(ds[name].transpose("time", "z").values, dtype=float)

    def t1(name: str) -> np.ndarray:
        return np.asarray(ds[name].values, dtype=float)

    surface = t1("surface_height")
    height = _attr_float(ds, "layer_height")
    if height is None or height <= 0:
        finite = surface[np.isfinite(surface)]
        height = float(finite[0]) if finite.size else float(z[-1])
    return Record(
        time=time,
        z=z,
        u_sx=tz("u_sx"),
        u_sz=tz("u_sz"),
        porosity=tz("porosity"),
        pressure=tz("pressure"),
        sigma0=t1("sigma0"),
        wall_x=t1("wall_x"),
        wall_u=t1("wall_u"),
        surface_height=surface,
        settlement=t1("settlement"),
        mean_porosity=t1("mean_porosity"),
        normal_stress=tz("normal_stress") if "normal_stress" in ds.variables else None,
        u_terminal=u_terminal,
        layer_height=height,
        deborah=_attr_float(ds, "deborah"),
        phi0_file=_attr_float(ds, "phi0"),
        config=parse_config(ds.attrs.get("config")),
        version=str(ds.attrs["liqsim_version"]) if "liqsim_version" in ds.attrs else None,
        source_revision=(
            str(ds.attrs["source_revision"]) if "source_revision" in ds.attrs else None
        ),
        mode_attribute=str(ds.attrs["mode"]) if "mode" in ds.attrs else None,
        shear_stress=tz("shear_stress"),
    )


def open_result(path: str | Path) -> xr.Dataset:
    """Load a result file into memory and close it.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    xarray.Dataset
        The root group, fully loaded (the file is closed again).

    Raises
    ------
    LiqsimError
        The file does not exist or is not a readable NetCDF file.
    """
    p = Path(path)
    if not p.exists():
        raise LiqsimError(f"Result file `{path}` does not exist.")
    if not p.is_file():
        raise LiqsimError(f"Result file `{path}` is not a file.")
    with p.open("rb") as f:
        magic = f.read(8)
    if not (magic.startswith(b"\x89HDF\r\n\x1a\n") or magic.startswith(b"CDF")):
        raise LiqsimError(
            f"`{path}` is not a NetCDF file (neither NetCDF4/HDF5 nor NetCDF3). `liqsim "
            "analyze` reads the NetCDF result files written by `liqsim run`."
        )
    try:
        with xr.open_dataset(p, decode_times=False, decode_timedelta=False) as ds:
            return ds.load()
    except Exception as exc:  # netCDF4/h5py/xarray raise many types for foreign files
        detail = " ".join(str(exc).split())[:300]
        raise LiqsimError(
            f"`{path}` could not be read as a NetCDF result file ({type(exc).__name__}: "
            f"{detail}). `liqsim analyze` reads the NetCDF files written by `liqsim run`."
        ) from None
