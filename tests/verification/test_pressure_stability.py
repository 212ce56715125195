"""Time-step stability: implicit schemes at 100 × the explicit limit, forward Euler at it.

On a uniform square grid (Δx = Δz) the forward-Euler bound of the 2D five-point operator is
Δt_c = Δx²/(4D) (the familiar 0.5 Δx²/D is the 1D value; a 2D grid has twice the
neighbours). The code's bound, min_n βφA/ΣT_f, is that value exactly; the true limit
exceeds it by < 0.1 % on this 20 × 20 grid, so 1.05 × is unstable and 0.95 × stable.
"""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import PressureSolver, UnstableTimeStepError, make_grid

BETA = 4.5e-10
ETA = 1.0e-3
PHI = 0.43
KAPPA = 6.1e-11
D = KAPPA / (BETA * ETA * PHI)
GRID = make_grid(0.4, 0.4, 0.02, 0.01)  # 20 x 20 cells, dx = dz = 2 cm


def solver_and_noise(scheme: str, allow_unstable: bool = False) -> tuple:
    s = PressureSolver(
        GRID, compressibility=BETA, viscosity=ETA, scheme=scheme, allow_unstable=allow_unstable
    )
    s.set_coefficients(np.full(GRID.shape, PHI), np.full(GRID.shape, KAPPA))
    p = np.random.default_rng(7).uniform(-1e3, 1e3, GRID.shape)  # every grid mode present
    p[-1] = 0.0
    return s, p


def energy(p: np.ndarray) -> float:
    """Storage-weighted squared norm Σ A P'² (the norm the schemes are stable in)."""
    return float(np.sum(GRID.node_area[:-1] * p[:-1] ** 2))


def test_explicit_bound_is_the_2d_five_point_limit() -> None:
    s, _ = solver_and_noise("explicit")
    assert GRID.dx == pytest.approx(GRID.dz, rel=1e-12)
    assert s.stable_dt_explicit() == pytest.approx(GRID.dx**2 / (4 * D), rel=1e-12)


@pytest.mark.parametrize("scheme", ["backward_euler", "crank_nicolson", "quasi_static"])
def test_implicit_bounded_at_100x_the_explicit_limit(scheme: str) -> None:
    """Δt = 100 × 0.5 Δx²/D, 50 steps from random data: the storage norm never grows, and
    (backward Euler, an M-matrix scheme) max|P'| never grows either."""
    s, p = solver_and_noise(scheme)
    dt = 100 * 0.5 * GRID.dx**2 / D
    e, m = energy(p), np.max(np.abs(p))
    for _ in range(50):
        p = s.step(p, dt)
        assert np.all(np.isfinite(p))
        assert energy(p) <= e * (1 + 1e-12)
        if scheme == "backward_euler":
            assert np.max(np.abs(p)) <= m * (1 + 1e-12)
        e, m = energy(p), np.max(np.abs(p))


def test_explicit_stable_just_below_the_bound() -> None:
    """0.95 × bound, 300 steps: the storage norm never grows."""
    s, p = solver_and_noise("explicit")
    dt = 0.95 * s.stable_dt_explicit()
    e0 = e = energy(p)
    for _ in range(300):
        p = s.step(p, dt)
        assert energy(p) <= e * (1 + 1e-12)
        e = energy(p)
    assert e < e0


def test_explicit_diverges_just_above_the_bound() -> None:
    """1.05 × bound (allow_unstable=True), 300 steps: max|P'| grows by > 10⁶."""
    s, p = solver_and_noise("explicit", allow_unstable=True)
    dt = 1.05 * s.stable_dt_explicit()
    m0 = np.max(np.abs(p))
    for _ in range(300):
        p = s.step(p, dt)
    assert np.max(np.abs(p)) > 1e6 * m0


def test_explicit_refuses_above_the_bound() -> None:
    """Without allow_unstable the step is refused; the message names dt and the bound."""
    s, p = solver_and_noise("explicit")
    bound = s.stable_dt_explicit()
    dt = 1.05 * bound
    with pytest.raises(UnstableTimeStepError) as info:
        s.step(p, dt)
    msg = str(info.value)
    assert f"{dt:.6g}" in msg and f"{bound:.6g}" in msg and "allow_unstable" in msg
    assert info.value.dt == dt and info.value.bound == bound
