"""Terzaghi 1D consolidation with a rigid skeleton against the Fourier-series solution.

Uniform φ and κ, ∇·u_s = 0, uniform initial P' = p0, P' = 0 at the water level (top),
no flow at the bottom wall. With ζ = H − z the depth below the drained top,
T_v = D t / H², D = κ/(βηφ) and M_m = π(2m + 1)/2 (Terzaghi 1925; e.g. Verruijt,
*Soil Mechanics*, ch. 15):

    P'(ζ, t) = Σ_m (2 p0 / M_m) sin(M_m ζ / H) exp(−M_m² T_v)
    U(T_v)   = 1 − Σ_m (2 / M_m²) exp(−M_m² T_v)     (degree of consolidation)

The numerical U is 1 − (mean P')/p0 with the mean taken over the node control areas
(trapezoidal rule, the same volumes the scheme conserves).
"""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import PressureSolver, make_grid, solver_names

H = 1.0  # layer height (m)
BETA = 4.5e-10  # Pa^-1
ETA = 1.0e-3  # Pa s
PHI = 0.43
KAPPA = 6.1e-11  # m^2
P0 = 1.0e4  # Pa
D = KAPPA / (BETA * ETA * PHI)  # pressure diffusivity (m^2/s)


def terzaghi(zeta: np.ndarray, tv: float, n_terms: int = 2000) -> tuple[np.ndarray, float]:
    m = np.arange(n_terms)
    big_m = np.pi * (2 * m + 1) / 2
    decay = np.exp(-(big_m**2) * tv)
    p = (2 * P0 / big_m[:, None] * np.sin(big_m[:, None] * zeta[None, :] / H) * decay[:, None]).sum(
        0
    )
    u = 1.0 - float(np.sum(2.0 / big_m**2 * decay))
    return p, u


def run_terzaghi(
    scheme: str, linear_solver: str, nz: int, dtv: float, tvs: tuple[float, ...]
) -> list[tuple[float, float, float]]:
    """Return (T_v, max|P' − exact|/p0, |U − U_exact|/U_exact) at each requested T_v.

    ``dtv`` is the nondimensional step D Δt / H² (adjusted down so every T_v is hit).
    """
    grid = make_grid(3 * H / nz, H, H / nz, 0.01)
    solver = PressureSolver(
        grid, compressibility=BETA, viscosity=ETA, scheme=scheme, linear_solver=linear_solver
    )
    solver.set_coefficients(np.full(grid.shape, PHI), np.full(grid.shape, KAPPA))
    p = np.full(grid.shape, P0)
    p[-1] = 0.0
    tv_now = 0.0
    out = []
    for tv in tvs:
        n_steps = int(np.ceil((tv - tv_now) / dtv - 1e-9))
        dt = (tv - tv_now) * H**2 / D / n_steps
        for _ in range(n_steps):
            p = solver.step(p, dt)
        tv_now = tv
        assert np.all(np.abs(p - p[:, :1]) <= 1e-9 * P0), "solution must stay uniform in x"
        column = p[:, 0]
        exact, u_exact = terzaghi(H - grid.z_nodes, tv)
        u = 1.0 - float(np.sum(column * grid.row_height)) / (H * P0)
        out.append((tv, float(np.max(np.abs(column - exact))) / P0, abs(u - u_exact) / u_exact))
    return out


CASES = [(s, ls) for s in ("backward_euler", "crank_nicolson") for ls in solver_names()]


@pytest.mark.parametrize(("scheme", "linear_solver"), [*CASES, ("explicit", "splu")])
def test_terzaghi_within_one_percent(scheme: str, linear_solver: str) -> None:
    """P' within 1 % of p0 (max over the column) and U within 1 % (relative) at T_v = 0.05,
    0.2, 0.5, on a grid of 40 cells and D Δt/H² = 1/800 (explicit: 0.9 × its bound)."""
    nz = 40
    dtv = 0.9 * 0.25 / nz**2 if scheme == "explicit" else 1.0 / 800.0
    for tv, err_p, err_u in run_terzaghi(scheme, linear_solver, nz, dtv, (0.05, 0.2, 0.5)):
        assert err_p < 0.01, f"T_v={tv}: max |P' - exact| = {err_p:.3%} of p0"
        assert err_u < 0.01, f"T_v={tv}: U error {err_u:.3%}"


def observed_orders(errors: list[float]) -> np.ndarray:
    e = np.asarray(errors)
    return np.log2(e[:-1] / e[1:])


@pytest.mark.parametrize("linear_solver", solver_names())
@pytest.mark.parametrize(("scheme", "order"), [("backward_euler", 1.0), ("crank_nicolson", 2.0)])
def test_terzaghi_time_order(scheme: str, order: float, linear_solver: str) -> None:
    """Halving Δt (D Δt/H² = 0.05, 0.025, 0.0125) on a fine grid (160 cells, whose spatial
    error is < 1 % of the coarsest time error) reduces the error at T_v = 0.2 at the
    scheme's order: observed order within ±0.1 of 1 (BE) or 2 (CN), in both P' and U."""
    errs = [
        run_terzaghi(scheme, linear_solver, 160, dtv, (0.2,))[0] for dtv in (0.05, 0.025, 0.0125)
    ]
    for k, label in ((1, "P'"), (2, "U")):
        orders = observed_orders([e[k] for e in errs])
        assert np.all(np.abs(orders - order) < 0.1), f"{scheme} {label}: orders {orders}"


@pytest.mark.parametrize(
    ("scheme", "steps_per_cell"), [("crank_nicolson", 1.0), ("explicit", None)]
)
def test_terzaghi_space_order(scheme: str, steps_per_cell: float | None) -> None:
    """Refining the grid (10, 20, 40, 80 cells) reduces the error at T_v = 0.2 at second
    order (observed order within ±0.1 of 2, in P' and U). CN takes Δt ∝ Δz (both its
    errors are second order); explicit takes 0.9 × its bound, Δt ∝ Δz², so its first-order
    time error is also O(Δz²)."""
    errs = []
    for nz in (10, 20, 40, 80):
        dtv = 0.9 * 0.25 / nz**2 if steps_per_cell is None else 0.2 / (steps_per_cell * nz)
        errs.append(run_terzaghi(scheme, "splu", nz, dtv, (0.2,))[0])
    for k, label in ((1, "P'"), (2, "U")):
        orders = observed_orders([e[k] for e in errs])
        assert np.all(np.abs(orders - 2.0) < 0.1), f"{scheme} {label}: orders {orders}"
