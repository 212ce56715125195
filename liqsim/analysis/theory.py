"""The drained compaction-front theory (docs/physics.md §4) beside the measurements."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from liqsim.analysis.front import FrontFit
from liqsim.analysis.record import Record
from liqsim.analysis.smoothing import time_mean


def front_velocity_theory(
    phi0: float | None, phi_c: float | None, u_terminal: float
) -> float | None:
    """u_front = (1 - φ0)/(φ0 - φc) u_szC; None unless φ0 > φc.

    Parameters
    ----------
    phi0, phi_c : float or None
        Porosity above (before) and below (after) the front.
    u_terminal : float
        u_szC (m/s).

    Returns
    -------
    float or None
    """
    if phi0 is None or phi_c is None or not phi0 > phi_c:
        return None
    return (1.0 - phi0) / (phi0 - phi_c) * u_terminal


def front_velocity_theory_error(
    theory: float | None, delta_phi: float | None, delta_phi_error: float | None
) -> float | None:
    """Uncertainty of the theory velocity from that of Δφ (u_front ∝ 1/Δφ)."""
    if theory is None or not delta_phi or delta_phi_error is None:
        return None
    return abs(theory) * delta_phi_error / abs(delta_phi)


def theory_pressure(z: np.ndarray, sigma0: np.ndarray, z_front: float) -> np.ndarray:
    """Two-segment drained profile: P' = σ0(z) above the front, σ0(z_front) below it.

    Parameters
    ----------
    z, sigma0 : ndarray, shape (nz,)
    z_front : float

    Returns
    -------
    ndarray, shape (nz,)
    """
    at_front = float(np.interp(z_front, z, sigma0))
    return np.where(z >= z_front, sigma0, at_front)


def profile_times(
    fit: FrontFit, t_start: float, t_end: float, fractions: tuple[float, ...]
) -> list[float]:
    """Times for P'(z) profiles: fractions of [t_i, t_f], or of the event without a front."""
    a, b = (fit.t_i, fit.t_f) if fit.found else (t_start, t_end)
    return [a + f * (b - a) for f in fractions]


def pressure_profiles(
    record: Record, fit: FrontFit, times: list[float], time_window: float
) -> dict[str, Any]:
    """Measured (time-smoothed) P'(z) at `times` beside the two-segment theory profile.

    The theory uses the fitted front height at each time (none without a front). The misfit is
    the RMS difference over the sub-layers below the surface, over max σ0.

    Returns
    -------
    dict
        `times`, `z`, `sigma0`, `front_height` (per time), `measured` and `theory`
        (lists per time) and `misfit`.
    """
    smooth = time_mean(record.pressure, record.time, time_window, causal=False)
    s_max = float(np.nanmax(record.sigma0)) if np.isfinite(record.sigma0).any() else 0.0
    out: dict[str, Any] = {
        "times": [],
        "z": record.z.tolist(),
        "sigma0": record.sigma0.tolist(),
        "front_height": [],
        "measured": [],
        "theory": [],
        "misfit": None,
    }
    squares: list[np.ndarray] = []
    for t in times:
        k = int(np.argmin(np.abs(record.time - t)))
        measured = smooth[k]
        out["times"].append(float(record.time[k]))
        out["measured"].append(measured.tolist())
        if fit.found:
            zf = float(fit.line_clipped(np.array([record.time[k]]))[0])
            theory = theory_pressure(record.z, record.sigma0, zf)
            below = record.z <= record.surface_height[k] - record.dz
            if s_max > 0:
                squares.append(((measured - theory)[below] / s_max) ** 2)
            out["front_height"].append(zf)
            out["theory"].append(theory.tolist())
        else:
            out["front_height"].append(None)
            out["theory"].append(None)
    if squares and record.pressure_available:
        values = np.concatenate(squares)
        values = values[np.isfinite(values)]
        out["misfit"] = math.sqrt(float(values.mean())) if values.size else None
    return out
