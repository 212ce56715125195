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
