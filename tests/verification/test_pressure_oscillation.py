"""Oscillating pressure at the drained top of a deep layer: the skin-depth solution.

With P' = p0 cos(ωt) on the water level and no flow at the bottom, the periodic state of
∂P'/∂t = D ∂²P'/∂z² is P' = Re[p0 e^{iωt} cosh(kz)/cosh(kH)], k = (1 + i)/δ,
δ = √(2D/ω) (Carslaw & Jaeger, *Conduction of Heat in Solids*, §2.6). For a deep layer
(H = 8δ) this is, within 2e-6 over ζ ≤ 3δ, the half-space solution: the amplitude
decays as e^{−ζ/δ} and the phase lags by ζ/δ, ζ = H − z the depth below the top.
"""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import PressureSolver, make_grid

BETA = 4.5e-10
ETA = 1.0e-3
PHI = 0.43
KAPPA = 6.1e-11
P0 = 1.0e4
D = KAPPA / (BETA * ETA * PHI)
DELTA = 0.1  # skin depth (m)
OMEGA = 2.0 * D / DELTA**2


def periodic_response(scheme: str, steps_per_period: int, periods: int = 3) -> tuple:
    """Run from the exact periodic state at t = 0; return depth, complex amplitude a(ζ)/p0
    (first harmonic over the last period) and the exact cosh profile."""
    depth = 8 * DELTA
    nz = 160  # 20 cells per skin depth
    dz = depth / nz
    grid = make_grid(3 * dz, depth, dz, 0.01)
    solver = PressureSolver(grid, compressibility=BETA, viscosity=ETA, scheme=scheme)
    solver.set_coefficients(np.full(grid.shape, PHI), np.full(grid.shape, KAPPA))
    k = (1 + 1j) / DELTA
    exact = np.cosh(k * grid.z_nodes) / np.cosh(k * depth)
    p = np.repeat((P0 * exact.real)[:, None], grid.nx, axis=1)
    period = 2 * np.pi / OMEGA
    if scheme == "explicit":  # the largest step below 0.9 x the stability bound
        steps_per_period = int(np.ceil(period / (0.9 * solver.stable_dt_explicit())))
    dt = period / steps_per_period
    acc = np.zeros(grid.nz_nodes, dtype=complex)
    for n in range(1, periods * steps_per_period + 1):
        t = n * dt
        p = solver.step(p, dt, top_pressure=P0 * np.cos(OMEGA * t))
        if n > (periods - 1) * steps_per_period:
            acc += p[:, 0] * np.exp(-1j * OMEGA * t)
    return depth - grid.z_nodes, acc * 2 / (steps_per_period * P0), exact


@pytest.mark.parametrize(
    ("scheme", "steps_per_period"),
    [("backward_euler", 1000), ("crank_nicolson", 100), ("explicit", 0)],
)
def test_amplitude_decays_over_skin_depth(scheme: str, steps_per_period: int) -> None:
    """Over 0 ≤ ζ ≤ 3δ: the fitted decay length of |a| is δ within 1 %; |a| matches
    e^{−ζ/δ} within 0.005 (of p0) and the phase lag ζ/δ within 0.02 rad."""
    zeta, a, exact = periodic_response(scheme, steps_per_period)
    sel = zeta <= 3 * DELTA + 1e-12
    # the deep-layer premise: here the finite-depth profile differs from the half-space one
    # by ~e^{-2(H-ζ)/δ} e^{-ζ/δ} ≤ e^{-13} ≈ 2e-6
    assert np.max(np.abs(np.abs(exact[sel]) - np.exp(-zeta[sel] / DELTA))) < 1e-5
    amp = np.abs(a[sel])
    slope = np.polyfit(zeta[sel], np.log(amp), 1)[0]
    delta_fit = -1.0 / slope
    assert abs(delta_fit / DELTA - 1.0) < 0.01, f"fitted skin depth {delta_fit:.5g} vs {DELTA}"
    assert np.max(np.abs(amp - np.exp(-zeta[sel] / DELTA))) < 0.005
    lag = -np.unwrap(np.angle(a[::-1]))[::-1][sel]
    assert np.max(np.abs(lag - zeta[sel] / DELTA)) < 0.02
