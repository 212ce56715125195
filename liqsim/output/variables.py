"""The one table of result-file variables: name, dimensions, units, long_name.

It drives the NetCDF writer, the docs (docs/result_file.md) and the contract test, so a
variable is declared exactly once (docs/architecture.md habit 6).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Variable:
    name: str
    dims: tuple[str, ...]
    units: str
    long_name: str
    dtype: str = "f8"


COORDINATES = (
    Variable("time", ("time",), "s", "simulated time since the start of shaking"),
    Variable("z", ("z",), "m", "sub-layer centre height above the bottom wall"),
)

VARIABLES = (
    # (time, z): horizontally averaged depth-time fields
    Variable(
        "u_sx",
        ("time", "z"),
        "m s-1",
        "sub-layer mean horizontal grain velocity over the output interval",
    ),
    Variable(
        "u_sz",
        ("time", "z"),
        "m s-1",
        "sub-layer mean vertical grain velocity over the output interval",
    ),
    Variable(
        "porosity", ("time", "z"), "1", "sub-layer porosity (3D, monolayer of one mean diameter)"
    ),
    Variable("pressure", ("time", "z"), "Pa", "dynamic pore pressure P' (sub-layer mean)"),
    Variable("pressure_gradient", ("time", "z"), "Pa m-1", "vertical gradient of P' (dP'/dz)"),
    Variable(
        "drained_velocity",
        ("time", "z"),
        "m s-1",
        "<kappa dP'/dz>/eta: the solid velocity Darcy's law predicts with no net flux",
    ),
    Variable(
        "shear_stress",
        ("time", "z"),
        "Pa",
        "horizontal contact shear stress across the plane at the sub-layer centre",
    ),
    Variable(
        "normal_stress",
        ("time", "z"),
        "Pa",
        "vertical contact stress across the plane at the sub-layer centre, compression > 0",
    ),
    Variable("grain_count", ("time", "z"), "1", "number of grain centres in the sub-layer", "i4"),
    # (z,)
    Variable(
        "sigma0", ("z",), "Pa", "initial effective static stress (1-phi0)(rho_s-rho_f) g (H-z)"
    ),
    # (time,)
    Variable("wall_x", ("time",), "m", "bottom wall horizontal displacement"),
    Variable("wall_u", ("time",), "m s-1", "bottom wall horizontal velocity"),
    Variable(
        "mean_porosity", ("time",), "1", "porosity of the layer between the wall and the surface"
    ),
    Variable("surface_height", ("time",), "m", "mean height of the granular free surface"),
    Variable("settlement", ("time",), "m", "surface_height(0) - surface_height(t)"),
    Variable(
        "kinetic_energy",
        ("time",),
        "J",
        "translational + rotational kinetic energy of mobile grains",
    ),
    Variable(
        "max_overlap",
        ("time",),
        "1",
        "largest contact overlap / smaller radius since the previous sample",
    ),
)

# global attributes every result file carries (docs/interfaces.md)
GLOBAL_ATTRIBUTES = (
    "liqsim_version",
    "config",
    "phi0",
    "kappa0",
    "alpha",
    "deborah",
    "u_terminal",
    "layer_height",
    "dt",
    "n_grains",
    "prep_gamma_max",
    "wall_seconds",
    "completed",
)

BY_NAME = {v.name: v for v in COORDINATES + VARIABLES}


def on_dims(*dims: str) -> tuple[Variable, ...]:
    """Variables with exactly these dimensions."""
    return tuple(v for v in VARIABLES if v.dims == dims)
