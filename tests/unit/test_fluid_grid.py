"""Fluid grid layout: spacings, minimum sizes, control volumes."""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import make_grid


@pytest.mark.parametrize(
    ("width", "level", "nx", "nz"),
    [(0.8, 0.28, 40, 14), (0.4, 1.44, 20, 72), (0.8, 0.291, 40, 15), (0.03, 0.01, 3, 2)],
)
def test_node_counts_and_exact_spacings(width: float, level: float, nx: int, nz: int) -> None:
    g = make_grid(width, level, 0.02, 0.01)
    assert (g.nx, g.nz_cells, g.nz_nodes) == (nx, nz, nz + 1)
    assert g.dx * g.nx == pytest.approx(width, rel=1e-15)
    assert g.dz * g.nz_cells == pytest.approx(level, rel=1e-15)
    assert g.z_nodes[0] == 0.0 and g.z_nodes[-1] == pytest.approx(level, rel=1e-15)
    assert g.shape == (nz + 1, nx) and g.n_unknowns == nz * nx


def test_control_volumes_tile_the_layer() -> None:
    """Half cells at the wall and the water level: the control volumes sum to L H t."""
    g = make_grid(0.8, 0.291, 0.02, 0.01)
    cv = g.control_volume
    assert np.sum(cv) == pytest.approx(0.8 * 0.291 * 0.01, rel=1e-13)
    assert cv[0, 0] == pytest.approx(0.5 * cv[1, 0]) and cv[-1, 0] == pytest.approx(0.5 * cv[1, 0])


def test_rejects_bad_sizes() -> None:
    with pytest.raises(ValueError, match="water_level"):
        make_grid(0.8, 0.0, 0.02, 0.01)
    with pytest.raises(ValueError, match="spacing"):
        make_grid(0.8, 0.2, float("nan"), 0.01)
