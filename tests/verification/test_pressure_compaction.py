"""Uniform prescribed compaction of a drained layer: parabolic P' and the fluid balance.

With ∇·u_s = c < 0 everywhere (the skeleton loses volume at the rate |c| per unit volume;
u_s,z = c z, zero at the wall), uniform κ, P' = 0 at the water level H and no flow at the
wall, the steady state of βφ ∂P'/∂t = ∇·(κ/η ∇P') − ∇·u_s is

    P'(z) = (c η / 2κ) (z² − H²)   (positive: excess pore pressure, largest at the wall)

and the Darcy flux out through the water level, −(κ/η) ∂P'/∂z at H, is −c H: the fluid
expelled equals the volume the skeleton lost.
"""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import PressureSolver, make_grid, solid_flux_source, solver_names

BETA = 4.5e-10
ETA = 1.0e-3
PHI = 0.43
KAPPA = 6.1e-11
D = KAPPA / (BETA * ETA * PHI)
H = 0.28
WIDTH = 0.8
RATE = -0.05  # ∇·u_s (1/s), compaction


def setup(scheme: str, linear_solver: str) -> tuple:
    grid = make_grid(WIDTH, H, 0.02, 0.01)  # scene A's grid, 40 x 14 cells
    solver = PressureSolver(
        grid, compressibility=BETA, viscosity=ETA, scheme=scheme, linear_solver=linear_solver
    )
    solver.set_coefficients(np.full(grid.shape, PHI), np.full(grid.shape, KAPPA))
    uz = RATE * np.repeat(grid.z_nodes[:, None], grid.nx, axis=1)
    source = solid_flux_source(grid, np.zeros(grid.shape), uz)
    return grid, solver, source


def test_uniform_compaction_source_is_exact() -> None:
    """S_n = c · A_n for the linear velocity field (round-off, rel. 1e-12), and its sum is
    the volume rate c · L · H of the whole layer."""
    grid, _, source = setup("quasi_static", "splu")
    np.testing.assert_allclose(source, RATE * grid.node_area, rtol=1e-12, atol=0)
    assert np.sum(source) == pytest.approx(RATE * WIDTH * H, rel=1e-12)


@pytest.mark.parametrize("linear_solver", solver_names())
@pytest.mark.parametrize("scheme", ["quasi_static", "backward_euler", "crank_nicolson"])
def test_steady_parabolic_profile_and_balance(scheme: str, linear_solver: str) -> None:
    """The steady P' equals the parabola at every node (rel. 1e-8 of its maximum; the
    discrete operator is exact on quadratics) and the outflow through the water level
    equals the skeleton's volume loss −c L H (rel. 1e-8). Transient schemes march 40 steps
    of 0.5 H²/D from P' = 0: the slowest mode decays by e^{−49}; Crank–Nicolson's
    grid-scale modes (amplification ≈ −0.99 at this Δt, not L-stable) are left at ~1e-9
    after its two damped start-up steps, which the tolerance admits with a factor 10."""
    grid, solver, source = setup(scheme, linear_solver)
    p = np.zeros(grid.shape)
    n_steps = 1 if scheme == "quasi_static" else 40
    for _ in range(n_steps):
        p = solver.step(p, 0.5 * H**2 / D, source)
    exact = RATE * ETA / (2 * KAPPA) * (grid.z_nodes**2 - H**2)
    assert exact[0] > 0
    np.testing.assert_allclose(
        p, np.repeat(exact[:, None], grid.nx, 1), rtol=0, atol=1e-8 * exact[0]
    )
    assert solver.outflow() == pytest.approx(-RATE * WIDTH * H, rel=1e-8)


@pytest.mark.parametrize("scheme", ["backward_euler", "crank_nicolson", "explicit"])
def test_transient_balance_every_step(scheme: str) -> None:
    """During the transient, every step conserves fluid volume to round-off:
    outflow + ∫βφ ∂P'/∂t dA = −c L H (rel. 1e-10), the volume the skeleton loses per unit
    time at the prescribed strain rate c (written out here, not summed from the source the
    solver is given), while the outflow grows from zero to that loss. The cumulative
    outflow is checked the same way."""
    grid, solver, source = setup(scheme, "splu")
    dt = 0.9 * solver.stable_dt_explicit() if scheme == "explicit" else 0.002 * H**2 / D
    p = np.zeros(grid.shape)
    lost = -RATE * WIDTH * H  # 0.05/s x 0.8 m x 0.28 m = 1.12e-2 m²/s
    total_out = total_storage = 0.0
    outflows = []
    for _ in range(200):
        p = solver.step(p, dt, source)
        storage = float(np.sum(solver.last_storage_change))
        assert solver.outflow() + storage == pytest.approx(lost, rel=1e-10)
        total_out += solver.outflow() * dt
        total_storage += storage * dt
        outflows.append(solver.outflow())
    assert total_out + total_storage == pytest.approx(lost * 200 * dt, rel=1e-10)
    assert 0.0 < outflows[0] < outflows[-1] < lost * 1.0000001
