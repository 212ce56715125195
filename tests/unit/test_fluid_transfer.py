"""Grain → grid transfer: porosity, solid velocity, r̄², volume conservation, clamps."""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import make_grid
from liqsim.fluid import transfer as tr

D_GRAIN = 0.01  # grain diameter = lattice spacing = monolayer thickness (m)


def scatter(grid, x, z, r, ux, uz, n_mobile):
    n = grid.nz_nodes * grid.nx
    sums = np.zeros((5, n))
    tr.grains_to_grid(
        x, z, r, ux, uz, n_mobile, grid.water_level, grid.dx, grid.dz,
        grid.nx, grid.nz_cells, sums[0], sums[1], sums[2], sums[3], sums[4],
    )  # fmt: skip
    return sums


def nodal(
    grid, sums, r2_default=1.0, phi_min=tr.POROSITY_MIN, phi_max=tr.POROSITY_MAX, wall_ux=0.0
):
    n = sums.shape[1]
    out = np.zeros((4, n))
    tr.nodal_fields(
        sums[0], sums[1], sums[2], sums[3], sums[4], grid.control_volume.ravel(), r2_default,
        wall_ux, grid.nx, phi_min, phi_max, tr.EMPTY_SOLID_FRACTION,
        out[0], out[1], out[2], out[3],
    )  # fmt: skip
    return [a.reshape(grid.shape) for a in out]


def square_lattice(grid, z_values):
    xs = (np.arange(round(grid.width / D_GRAIN)) + 0.5) * D_GRAIN
    x, z = np.meshgrid(xs, z_values)
    return x.ravel(), z.ravel()


def test_offset_lattice_gives_uniform_porosity_in_every_row() -> None:
    """Square lattice (spacing d, centres at (k + ½) d) filling 0 … H: every node, bottom and
    top half-cells included, has φ = 1 − (π/6) (one sphere per d² × d), to 1e-12."""
    grid = make_grid(0.2, 0.1, 0.02, D_GRAIN)
    x, z = square_lattice(grid, (np.arange(10) + 0.5) * D_GRAIN)
    r = np.full(x.size, D_GRAIN / 2)
    sums = scatter(grid, x, z, r, np.zeros_like(x), np.zeros_like(x), x.size)
    phi = nodal(grid, sums)[0]
    np.testing.assert_allclose(phi, 1 - np.pi / 6, rtol=0, atol=1e-12)


def test_wall_half_grains_complete_the_bottom_row() -> None:
    """Lattice on z = k d: the k = 0 row is the wall (half-grains, half volume) and mobile
    grains fill z = d … H − d. Bottom and interior rows have the same φ = 1 − π/6 to 1e-12;
    without the wall grains the bottom row would be visibly more porous."""
    grid = make_grid(0.2, 0.1, 0.02, D_GRAIN)
    xm, zm = square_lattice(grid, np.arange(1, 10) * D_GRAIN)
    xw, zw = square_lattice(grid, np.array([0.0]))
    x, z = np.concatenate([xm, xw]), np.concatenate([zm, zw])
    r = np.full(x.size, D_GRAIN / 2)
    zeros = np.zeros_like(x)
    phi = nodal(grid, scatter(grid, x, z, r, zeros, zeros, xm.size))[0]
    np.testing.assert_allclose(phi[:-1], 1 - np.pi / 6, rtol=0, atol=1e-12)
    # counting the wall grains as whole spheres or leaving them out breaks the bottom row
    phi_full = nodal(grid, scatter(grid, x, z, r, zeros, zeros, x.size))[0]
    phi_none = nodal(
        grid, scatter(grid, xm, zm, r[: xm.size], zeros[: xm.size], zeros[: xm.size], xm.size)
    )[0]
    assert np.all(phi_full[0] < 1 - np.pi / 6 - 0.05)
    assert np.all(phi_none[0] > 1 - np.pi / 6 + 0.05)


def test_total_grain_volume_is_conserved() -> None:
    """Σ_nodes Σ w V equals the volume of the grains in the water (mobile: sphere; wall:
    half-sphere), to 1e-12, for random grains including x outside [0, L) and grains above
    the water level (which are skipped)."""
    grid = make_grid(0.4, 0.3, 0.02, D_GRAIN)
    rng = np.random.default_rng(3)
    n_mob, n_wall = 900, 40
    x = np.concatenate([rng.uniform(-0.5, 0.9, n_mob), np.arange(n_wall) * 0.01])
    z = np.concatenate([rng.uniform(0.0, 0.35, n_mob), np.zeros(n_wall)])
    r = rng.uniform(0.004, 0.006, n_mob + n_wall)
    zeros = np.zeros_like(x)
    sums = scatter(grid, x, z, r, zeros, zeros, n_mob)
    wet = z[:n_mob] <= grid.water_level
    expected = np.sum(4 / 3 * np.pi * r[:n_mob][wet] ** 3) + np.sum(2 / 3 * np.pi * r[n_mob:] ** 3)
    assert wet.sum() < n_mob  # some grains really are above the water
    assert np.sum(sums[0]) == pytest.approx(expected, rel=1e-12)


def test_uniform_translation_gives_that_velocity_and_r2_is_a_weighted_mean() -> None:
    """A packing translating at (u, w) has nodal u_s = (u, w) wherever it has grains (rel.
    1e-12); a monodisperse packing has r̄² = R² there; empty nodes get u_s = 0 and the
    r̄² default."""
    grid = make_grid(0.4, 0.3, 0.02, D_GRAIN)
    rng = np.random.default_rng(5)
    n = 2000
    x = rng.uniform(0, 0.4, n)
    z = rng.uniform(0.0, 0.2, n)  # the top rows stay empty
    r = np.full(n, 0.0047)
    sums = scatter(grid, x, z, r, np.full(n, 0.013), np.full(n, -0.002), n)
    phi, ux, uz, r2 = nodal(grid, sums, r2_default=1.234e-5)
    has = sums[0].reshape(grid.shape) > 0
    assert has.sum() > 100 and (~has).sum() > 50
    np.testing.assert_allclose(ux[has], 0.013, rtol=1e-12)
    np.testing.assert_allclose(uz[has], -0.002, rtol=1e-12)
    np.testing.assert_allclose(r2[has], 0.0047**2, rtol=1e-12)
    assert np.all(ux[~has] == 0) and np.all(uz[~has] == 0)
    assert np.all(r2[~has] == 1.234e-5) and np.all(phi[~has] == tr.POROSITY_MAX)


def test_porosity_clamps() -> None:
    """A node crammed with overlapping grains is clamped to the floor, an empty one to the
    ceiling; r̄² is the volume-weighted mean Σ V R²/Σ V."""
    grid = make_grid(0.06, 0.04, 0.02, D_GRAIN)
    x = np.array([0.02] * 30 + [0.02])
    z = np.array([0.02] * 30 + [0.02])
    r = np.array([0.005] * 30 + [0.004])
    zeros = np.zeros_like(x)
    phi, _, _, r2 = nodal(grid, scatter(grid, x, z, r, zeros, zeros, x.size))
    assert phi[1, 1] == tr.POROSITY_MIN
    assert phi[0, 0] == tr.POROSITY_MAX
    v = 4 / 3 * np.pi * r**3
    assert r2[1, 1] == pytest.approx(np.sum(v * r**2) / np.sum(v), rel=1e-12)


def test_interpolation_helper_matches_kernel_weights() -> None:
    """The NumPy interpolation helper reproduces a bilinear nodal field exactly."""
    grid = make_grid(0.4, 0.3, 0.02, D_GRAIN)
    zn = np.repeat(grid.z_nodes[:, None], grid.nx, axis=1)
    field = 2.0 + 3.0 * zn
    rng = np.random.default_rng(1)
    x = rng.uniform(-1, 1, 50)
    z = rng.uniform(0, grid.water_level, 50)
    got = tr.interpolate_nodal(grid, field, x, z)
    np.testing.assert_allclose(got, 2.0 + 3.0 * z, rtol=1e-12)


def test_fused_grid_fields_equal_the_two_kernels() -> None:
    """`grid_fields` (one call per coupled update) gives what `grains_to_grid` then
    `nodal_fields` give, bit for bit, on a random layer with wall grains, a given r̄² and
    grains above the water level; displacements over an interval give velocity
    displacement / interval. Without grains in the water and no r̄² given it reports False."""
    rng = np.random.default_rng(2)
    grid = make_grid(0.2, 0.1, 0.02, D_GRAIN)
    n_mobile, n_wall = 150, 20
    x = np.concatenate([rng.uniform(0, 0.2, n_mobile), (np.arange(n_wall) + 0.5) * 0.01])
    z = np.concatenate([rng.uniform(0.002, 0.12, n_mobile), np.zeros(n_wall)])
    r = rng.uniform(0.004, 0.006, x.size)
    interval = 3.7e-5
    dx_, dz_ = rng.normal(0, 1e-6, x.size), rng.normal(0, 1e-6, x.size)
    dx_[n_mobile:] = 2e-7
    dz_[n_mobile:] = 0.0
    ux, uz = dx_ / interval, dz_ / interval
    ref = nodal(grid, scatter(grid, x, z, r, ux, uz, n_mobile), r2_default=2.3e-5,
                wall_ux=ux[n_mobile])  # fmt: skip
    n = grid.nz_nodes * grid.nx
    sums, out = np.zeros((5, n)), np.zeros((4, n))
    args = (grid.water_level, grid.dx, grid.dz, grid.nx, grid.nz_cells,
            grid.control_volume.ravel(), 2.3e-5, tr.POROSITY_MIN, tr.POROSITY_MAX,
            tr.EMPTY_SOLID_FRACTION, sums, out)  # fmt: skip
    assert tr.grid_fields(x, z, r, dx_, dz_, interval, n_mobile, *args)
    for a, b in zip(out, ref, strict=True):
        np.testing.assert_array_equal(a.reshape(grid.shape), b)
    dry = np.full_like(z, 1.0)  # every grain above the water: no mean R² to fall back on
    no_default = args[:6] + (-1.0,) + args[7:]
    assert not tr.grid_fields(x, dry, r, dx_, dz_, interval, n_mobile, *no_default)
