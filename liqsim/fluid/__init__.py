"""Pore fluid: grid, grain↔grid transfer, Kozeny–Carman, pressure schemes, linear solvers."""

from liqsim.fluid.coupling import FluidCoupling
from liqsim.fluid.grid import FluidGrid, make_grid
from liqsim.fluid.permeability import kozeny_carman
from liqsim.fluid.pressure import (
    PressureSolver,
    UnstableTimeStepError,
    make_scheme,
    pressure_gradient,
    scheme_names,
    solid_flux_source,
)
from liqsim.fluid.solvers import make_solver, solver_names

__all__ = [
    "FluidCoupling",
    "FluidGrid",
    "PressureSolver",
    "UnstableTimeStepError",
    "kozeny_carman",
    "make_grid",
    "make_scheme",
    "make_solver",
    "pressure_gradient",
    "scheme_names",
    "solid_flux_source",
    "solver_names",
]
