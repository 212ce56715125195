"""The grain-grain contact law, pointwise: one function a reader can check against physics §2."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def contact_force(delta, vn, vt, vs, xi, m_eff, kn, kt, gamma, gamma_t, mu, dt):
    """Normal and tangential force magnitudes of one contact, and its new tangential history.

    docs/physics.md §2:
      F_n = k_n δ − γ m_eff v_n, clamped to F_n ≥ 0 (no attraction); here `vn` is the approach
      speed (−v_n, positive when the grains close in), so F_n = k_n δ + γ m_eff vn.
      γ follows the m_eff convention (γ = 2.16e5 s⁻¹, k_n = 1e8 N/m, mean grains: the
      unclamped restitution is ≈ 0.39; see liqsim.scales for the clamped one).
      Cundall-Strack: ξ ← ξ + v_s Δt, F_t = −k_t ξ − γ_t m_eff v_t, capped at μ F_n; when
      sliding, ξ is rescaled so that spring and dashpot together give the cap,
      ξ = −(F_t + γ_t m_eff v_t)/k_t (with γ_t = 0: |ξ| = μ F_n / k_t). γ_t is the
      tangential dashpot (`contact.tangential_damping_ratio` × γ; 0, none, by default: the
      papers state none; LAMMPS's gran/hooke/history defaults to γ_t = γ/2). The rescaling
      is LAMMPS's: where the dashpot alone exceeds the cap (a grazing contact, F_n → 0) it
      leaves ξ of the opposite sign, the spring holding the cap against the dashpot.

    Parameters
    ----------
    delta : overlap r_i + r_j − d (> 0 in contact)
    vn : approach speed of the contact points along n (from i towards j)
    vt : tangential slip speed of i's contact point relative to j's, along t (the dashpot's)
    vs : the same from the velocities that moved the grains over this step, so that ξ
         accumulates the contact points' actual relative displacement (docs/physics.md
         §2); in `liqsim.grains.kernels.advance` the half-step velocities, where `vt` is
         from the predicted end-of-step ones
    xi : tangential spring elongation before this step
    gamma_t : tangential dashpot coefficient (1/s, on m_eff); 0 for none
    """
    # Written as selects, not branches: whether the dashpot clamps or the contact slides
    # changes from step to step in a shaken layer, a branch on it is mispredicted often, and
    # in this form the compiler emits conditional moves (the DEM step is ~15% faster,
    # docs/performance.md). 1/k_t is loop-invariant and hoisted out of the pair loop.
    fn = kn * delta + gamma * m_eff * vn
    fn = fn if fn > 0.0 else 0.0
    inv_kt = 1.0 / kt if kt > 0.0 else 0.0
    xi_new = xi + vs * dt
    dash = gamma_t * m_eff * vt
    ft = -kt * xi_new - dash
    cap = mu * fn
    ft_cap = math.copysign(cap, ft)
    slide = math.fabs(ft) > cap
    xi_new = -(ft_cap + dash) * inv_kt if slide else xi_new
    ft = ft_cap if slide else ft
    return fn, ft, xi_new


# the rolling torque's cap at slow relative rotation, as a fraction of the torque that would
# stop an isolated pair's relative rotation in one step (kept below 1/3: a grain with up to
# six contacts, each near its cap, still loses relative rotation without reversing it)
ROLLING_STOP_FRACTION = 0.25


@njit(cache=True, inline="always")
def rolling_torque(w_rel, fn, ri, rj, inv_mi, inv_mj, mu_r, dt):
    """Rolling-resistance torque on grain i of one contact (−it on j), off in the papers.

    A constant directional torque (Zhou et al. 1999, Physica A 269, 536; model A in Ai
    et al. 2011, Powder Technol. 206, 269) against the relative rotation ω_rel = ω_i − ω_j:

      M_i = −sign(ω_rel) min(μ_r R* F_n, c I* |ω_rel| / Δt),  R* = r_i r_j/(r_i + r_j),

    with I* = 1/(1/I_i + 1/I_j), I = (2/5) m r² (a wall half-grain does not rotate: 1/I = 0).
    The second term keeps the torque from reversing a slow relative rotation within one step
    (c = ROLLING_STOP_FRACTION), where the bare model A chatters about ω_rel = 0; it makes
    a slowly rolling pair a stiff rotational dashpot, so a torque below μ_r R* F_n is resisted
    by creep at ω_rel ≈ M Δt/(c I*), not held statically. μ_r is dimensionless
    (`contact.rolling_friction`; 0: off, as the papers state no rolling resistance).
    """
    if w_rel == 0.0:  # no relative rotation, no torque (and no 0/0 at Δt = 0)
        return 0.0
    r_eff = ri * rj / (ri + rj)
    inv_i = 2.5 * (inv_mi / (ri * ri) + inv_mj / (rj * rj))
    cap = mu_r * r_eff * fn
    step = inv_i * dt  # change of ω_rel per unit torque over one step
    stop = ROLLING_STOP_FRACTION * math.fabs(w_rel) / step if step > 0.0 else math.inf
    m = cap if cap < stop else stop
    return -math.copysign(m, w_rel)
