"""The wall row's share of the compaction source (liqsim/fluid/transfer.py, docs/coupling.md).

The wall's half-grains move rigidly with the wall, which is impermeable: their motion moves
no fluid through the layer. These tests check the compaction source S_n = ∫∇·u_s dA that
`FluidCoupling.update` builds: invariant under a uniform horizontal velocity of everything
(Galilean), zero for a layer translating rigidly over a shaking wall, and unchanged from the
transfer before the fix (`wall_velocity_in_average`) for grains settling onto the wall.
"""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import FluidCoupling, make_grid

D = 0.01  # mean grain diameter = monolayer thickness (m)
WIDTH, WATER = 0.2, 0.12
INTERVAL = 1.0e-4


def layer(seed: int = 2):
    """Random mobile grains up to 8 cm over a wall of touching half-grains of random size;
    the water stands 4 cm above the grains, so the top rows are empty."""
    rng = np.random.default_rng(seed)
    wall_r = rng.uniform(0.35 * D, 0.65 * D, 20)
    wall_r *= WIDTH / (2 * wall_r.sum())  # touching half-grains fill the width exactly
    wall_x = np.cumsum(2 * wall_r) - wall_r
    n = 180
    x = np.concatenate([rng.uniform(0, WIDTH, n), wall_x])
    z = np.concatenate([rng.uniform(0.5 * D, 0.08, n), np.zeros_like(wall_x)])
    r = np.concatenate([rng.uniform(0.4 * D, 0.6 * D, n), wall_r])
    return x, z, r, n


def source(x, z, r, n, ux, uz, *, old: bool = False) -> np.ndarray:
    """The compaction source of one update with grain velocities (ux, uz)."""
    grid = make_grid(WIDTH, WATER, 2 * D, D)
    c = FluidCoupling(grid, compressibility=4.5e-10, viscosity=1e-3, alpha=1e-5)
    c.wall_velocity_in_average = old  # instance attribute: the class default stays False
    c.update(INTERVAL, x, z, r, ux * INTERVAL, uz * INTERVAL, None, None, n)
    return c.source


def row_weight_spread(x, z, r, n) -> float:
    """Spread along row 0 of the wall's share of the nodal solid (what the old transfer
    turned slip into divergence with)."""
    grid = make_grid(WIDTH, WATER, 2 * D, D)
    c = FluidCoupling(grid, compressibility=4.5e-10, viscosity=1e-3, alpha=1e-5)
    zero = np.zeros_like(x)
    c.update(INTERVAL, x, z, r, zero, zero, None, None, n)
    solid, mobile = c._sums[0][: grid.nx], c._sums[4][: grid.nx]
    return float(np.std((solid - mobile) / solid))


def test_uniform_horizontal_velocity_leaves_the_source_unchanged() -> None:
    """Random grain velocities, then the same plus U = 0.2 m/s on every grain and the wall:
    the source is the same to 1e-12 of U·dz per node, empty rows included. (The old
    transfer was invariant too except in a row with both empty and filled nodes, where its
    empty nodes stayed at rest; the fix moves them with the wall.)"""
    x, z, r, n = layer()
    rng = np.random.default_rng(7)
    ux = rng.normal(0, 0.01, x.size)
    uz = rng.normal(0, 0.01, x.size)
    ux[n:] = 0.03  # the wall's velocity, shared by its grains
    uz[n:] = 0.0
    U, scale = 0.2, 0.2 * 2 * D
    base = source(x, z, r, n, ux, uz)
    moved = source(x, z, r, n, ux + U, uz)
    assert np.max(np.abs(base)) > 1e-3 * scale  # a nonzero source to compare
    np.testing.assert_allclose(moved, base, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("wall_u, layer_u", [(0.05, 0.0), (-0.08, 0.02), (0.0, 0.1)])
def test_rigid_layer_on_a_shaking_wall_makes_no_source(wall_u: float, layer_u: float) -> None:
    """Every mobile grain at (layer_u, 0), the wall at (wall_u, 0): a rigid slip over an
    impermeable wall, ∇·u_s = 0. The source is zero to 1e-12 of |slip|·dz per node. The old
    transfer gives row 0 the closed form S_i = (h0/2)(wall_u − layer_u)(f_{i+1} − f_{i−1})
    (h0 = dz/2, f_i the node's wall share of the solid), matched here to 1e-12, and that is
    not small: the wall row's shares really are lumpy."""
    x, z, r, n = layer()
    ux = np.full(x.size, layer_u)
    ux[n:] = wall_u
    uz = np.zeros_like(x)
    slip = abs(wall_u - layer_u)
    scale = slip * 2 * D
    new = source(x, z, r, n, ux, uz)
    np.testing.assert_allclose(new, 0.0, rtol=0, atol=1e-12 * scale)
    old = source(x, z, r, n, ux, uz, old=True)
    grid = make_grid(WIDTH, WATER, 2 * D, D)
    c = FluidCoupling(grid, compressibility=4.5e-10, viscosity=1e-3, alpha=1e-5)
    c.update(INTERVAL, x, z, r, uz, uz, None, None, n)
    solid, mobile = c._sums[0][: grid.nx], c._sums[4][: grid.nx]
    f = (solid - mobile) / solid
    expected = 0.25 * grid.dz * (wall_u - layer_u) * (np.roll(f, -1) - np.roll(f, 1))
    np.testing.assert_allclose(old[0], expected, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(old[1:], 0.0, rtol=0, atol=1e-12 * scale)
    assert row_weight_spread(x, z, r, n) > 0.02
    assert np.max(np.abs(old[0])) > 0.01 * scale


def test_settling_onto_the_wall_keeps_its_source() -> None:
    """Mobile grains settling at v = 2 mm/s (and moving with the wall, 0.05 m/s) onto the
    resting-vertically wall: the solid flux through every horizontal face between rows that
    the packing fills is −v L, so the source summed over rows 0…j is −v L for those j
    (rel. 1e-12), for the fix and for the old transfer alike. The two agree row by row
    (row sums, rel. 1e-12) and node by node above row 1 (exactly): the fix changes only
    how rows 0–1 share the squeezed-out fluid along x, not how much there is."""
    x, z, r, n = layer()
    v, wall_u = 2.0e-3, 0.05
    ux = np.full(x.size, wall_u)
    uz = np.full(x.size, -v)
    uz[n:] = 0.0
    new = source(x, z, r, n, ux, uz)
    old = source(x, z, r, n, ux, uz, old=True)
    grid = make_grid(WIDTH, WATER, 2 * D, D)
    filled = int(0.07 // grid.dz)  # faces j → j+1 with both rows inside the packing
    for s in (new, old):
        cumulative = np.cumsum(s.sum(axis=1))
        np.testing.assert_allclose(cumulative[1:filled], -v * WIDTH, rtol=1e-12)
    np.testing.assert_allclose(new.sum(axis=1), old.sum(axis=1), rtol=1e-12, atol=1e-15 * v)
    assert np.array_equal(new[2:], old[2:])
    assert not np.array_equal(new[:2], old[:2])  # the rows 0–1 split does change


def test_interior_rows_are_bit_identical_to_the_old_transfer() -> None:
    """Random motion: above row 0 the nodal solid velocity, and above row 1 the source, are
    exactly those of the old transfer (no wall grain reaches them), so the fix changes
    nothing away from the wall."""
    x, z, r, n = layer(5)
    rng = np.random.default_rng(11)
    ux, uz = rng.normal(0, 0.02, x.size), rng.normal(0, 0.02, x.size)
    ux[n:], uz[n:] = -0.04, 0.0
    grid = make_grid(WIDTH, WATER, 2 * D, D)
    fields = []
    for old in (False, True):
        c = FluidCoupling(grid, compressibility=4.5e-10, viscosity=1e-3, alpha=1e-5)
        c.wall_velocity_in_average = old
        c.update(INTERVAL, x, z, r, ux * INTERVAL, uz * INTERVAL, None, None, n)
        fields.append((c.solid_velocity_x, c.solid_velocity_z, c.source, c.porosity))
    (nx_, nz_, ns, nphi), (ox, oz, os_, ophi) = fields
    filled = ophi < 0.99  # nodes that hold solid (empty ones: the old transfer had u = 0)
    assert np.array_equal(nphi, ophi)
    assert np.array_equal(nx_[1:][filled[1:]], ox[1:][filled[1:]])
    assert np.array_equal(nz_[1:], oz[1:])
    rows = slice(2, int(0.06 // grid.dz))
    assert np.array_equal(ns[rows], os_[rows])
