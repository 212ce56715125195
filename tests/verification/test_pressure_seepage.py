"""Seepage force on a grain in a prescribed linear pressure field: F = −V ∇P'/(1 − φ).

Nodal gradients are second-order differences, exact for a linear field, and bilinear
interpolation reproduces linear nodal fields exactly, so the force must equal the closed
form to round-off wherever the field is consistent with the grid: a field linear in z
anywhere in x, including grains across the periodic seam (x < 0 or x ≥ L are wrapped), at
heights above the lowest cell (the no-flow wall imposes ∂P'/∂z = 0 on the bottom row,
which a field with a vertical gradient violates); a field linear in x (not periodic) at
grains whose stencil stays away from the seam, down to the wall.
"""

from __future__ import annotations

import numpy as np

from liqsim.fluid import FluidCoupling, make_grid

GRID = make_grid(0.8, 0.28, 0.02, 0.01)  # 40 x 14 cells
RNG = np.random.default_rng(12345)


def coupling_with(pressure: np.ndarray, porosity: np.ndarray) -> FluidCoupling:
    c = FluidCoupling(GRID, compressibility=4.5e-10, viscosity=1e-3, alpha=1e-5)
    state = c.state()
    state["pressure"] = pressure
    state["porosity"] = porosity
    state["permeability"] = np.full(GRID.shape, 1e-11)
    c.load_state(state)
    return c


def forces(c: FluidCoupling, x: np.ndarray, z: np.ndarray, r: np.ndarray) -> tuple:
    fx = np.full(x.size, np.nan)
    fz = np.full(x.size, np.nan)
    c.seepage_forces(x, z, r, x.size, fx, fz)
    return fx, fz


def porosity_field(z: np.ndarray) -> np.ndarray:
    return 0.30 + 0.4 * z / GRID.water_level  # linear in z, 0.30 … 0.70


def test_vertical_gradient_anywhere_including_the_periodic_seam() -> None:
    """P' = P_b + b z: F = (0, −V b/(1 − φ(z))) to rel. 1e-12 for 400 random grains with
    x in [−L, 2L) (wrapped) and z in [dz, H]."""
    b = -7.3e3  # Pa/m
    zn = np.repeat(GRID.z_nodes[:, None], GRID.nx, axis=1)
    c = coupling_with(2.0e3 + b * (zn - GRID.water_level), porosity_field(zn))
    n = 400
    x = RNG.uniform(-GRID.width, 2 * GRID.width, n)
    x[:4] = [-1e-9, GRID.width, GRID.width - 1e-12, -GRID.width]  # on and at the seam
    z = RNG.uniform(GRID.dz, GRID.water_level, n)
    r = RNG.uniform(0.004, 0.006, n)
    fx, fz = forces(c, x, z, r)
    volume = 4.0 / 3.0 * np.pi * r**3
    np.testing.assert_allclose(fz, -volume * b / (1.0 - porosity_field(z)), rtol=1e-12, atol=0)
    np.testing.assert_allclose(fx, 0.0, rtol=0, atol=1e-12 * np.max(np.abs(fz)))


def test_oblique_gradient_away_from_the_seam() -> None:
    """P' = a x + b z + P_c: F = −V (a, b)/(1 − φ) to rel. 1e-12 for grains with
    x in [dx, L − 2dx] (stencil clear of the seam) and z in [dz, H]."""
    a, b = 4.1e3, -9.7e3
    xn = np.repeat(GRID.x_nodes[None, :], GRID.nz_nodes, axis=0)
    zn = np.repeat(GRID.z_nodes[:, None], GRID.nx, axis=1)
    c = coupling_with(a * xn + b * zn + 50.0, porosity_field(zn))
    n = 400
    x = RNG.uniform(GRID.dx, GRID.width - 2 * GRID.dx, n)
    z = RNG.uniform(GRID.dz, GRID.water_level, n)
    r = RNG.uniform(0.004, 0.006, n)
    fx, fz = forces(c, x, z, r)
    factor = -4.0 / 3.0 * np.pi * r**3 / (1.0 - porosity_field(z))
    np.testing.assert_allclose(fx, factor * a, rtol=1e-12, atol=0)
    np.testing.assert_allclose(fz, factor * b, rtol=1e-12, atol=0)


def test_horizontal_gradient_down_to_the_wall() -> None:
    """P' = a x (consistent with the no-flow wall): exact also in the lowest cell."""
    a = 3.3e3
    xn = np.repeat(GRID.x_nodes[None, :], GRID.nz_nodes, axis=0)
    zn = np.repeat(GRID.z_nodes[:, None], GRID.nx, axis=1)
    c = coupling_with(a * xn, porosity_field(zn))
    n = 200
    x = RNG.uniform(GRID.dx, GRID.width - 2 * GRID.dx, n)
    z = RNG.uniform(0.0, GRID.dz, n)
    r = np.full(n, 0.005)
    fx, fz = forces(c, x, z, r)
    factor = -4.0 / 3.0 * np.pi * r**3 / (1.0 - porosity_field(z))
    np.testing.assert_allclose(fx, factor * a, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(fz, 0.0)


def test_no_force_above_water_or_on_wall_grains() -> None:
    """Grains above the water level and wall grains (index ≥ n_mobile) get exactly zero;
    the output arrays are overwritten."""
    zn = np.repeat(GRID.z_nodes[:, None], GRID.nx, axis=1)
    c = coupling_with(1e3 * (GRID.water_level - zn), porosity_field(zn))
    x = np.array([0.1, 0.2, 0.3, 0.4])
    z = np.array([0.1, GRID.water_level + 1e-6, 0.0, 0.0])
    r = np.full(4, 0.005)
    fx = np.full(4, 7.0)
    fz = np.full(4, 7.0)
    c.seepage_forces(x, z, r, 2, fx, fz)
    assert fz[0] > 0  # P' decreases upward: the fluid pushes the grain up
    np.testing.assert_array_equal(fz[1:], 0.0)
    np.testing.assert_array_equal(fx[1:], 0.0)
