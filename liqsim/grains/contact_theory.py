"""Closed-form binary collision of the linear spring-dashpot law (docs/physics.md §2).

Overlap δ obeys m_eff δ'' = −F_n with F_n = k_n δ + γ m_eff δ' while F_n > 0 (γ applied to
the effective mass). Without the F_n ≥ 0 clamp the classic result is t_c = π/ω and
e = exp(−γ π / (2 ω)), ω = sqrt(k_n/m_eff − γ²/4). With the clamp (no attraction) the force
vanishes at t_f < π/ω, when k_n δ + γ m_eff δ' = 0, and the grains then separate freely.
liqsim implements the clamped law, so these functions give its exact restitution.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq


def collision(kn: float, damping: float, m_eff: float) -> dict[str, float]:
    """Restitution and contact duration of a head-on collision (clamped and unclamped).

    Returns a dict with ``restitution``, ``duration`` (clamped law: force-free separation
    included until the overlap is zero), ``restitution_unclamped``, ``duration_unclamped``.
    """
    w0sq = kn / m_eff
    g = damping
    wsq = w0sq - 0.25 * g * g
    if wsq <= 0:
        raise ValueError("overdamped contact: damping^2/4 >= kn/m_eff")
    w = math.sqrt(wsq)
    t_unc = math.pi / w
    e_unc = math.exp(-0.5 * g * t_unc)
    # overlap for unit approach speed: δ = e^{-gt/2} sin(wt)/w
    # rate:  δ' = e^{-gt/2} (cos wt − (g/2w) sin wt)
    # clamp: w0² δ + g δ' = 0  ->  tan(w t_f) = −g w / (w0² − g²/2)
    phase = math.atan2(g * w, w0sq - 0.5 * g * g)  # in (0, π)
    t_f = (math.pi - phase) / w
    decay = math.exp(-0.5 * g * t_f)
    delta_f = decay * math.sin(w * t_f) / w
    rate_f = decay * (math.cos(w * t_f) - 0.5 * g / w * math.sin(w * t_f))
    e = -rate_f
    duration = t_f + delta_f / e
    return {
        "restitution": e,
        "duration": duration,
        "restitution_unclamped": e_unc,
        "duration_unclamped": t_unc,
    }


def damping_for_restitution(kn: float, m_eff: float, restitution: float) -> float:
    """The γ (s⁻¹, on m_eff) that gives `restitution` for the clamped law."""
    if restitution >= 1.0:
        return 0.0
    gmax = 2.0 * math.sqrt(kn / m_eff) * (1 - 1e-12)
    return brentq(
        lambda g: collision(kn, g, m_eff)["restitution"] - restitution, 0.0, gmax, xtol=1e-12
    )
