"""The stability bounds a run's steps must respect, and what to say when one is broken.

Two bounds, both measured (docs/coupling.md, docs/verification.md):

- the DEM step against the contact: velocity Verlet is stable below sqrt(2) t_col and
  resolves a contact well below 0.2 t_col, t_col = sqrt(m_min / k_n);
- the coupled step against the drag relaxation time τ = κ0 ρ_s (1 − φ0)/η (docs/physics.md
  §4): the seepage force, held over `fluid.update_interval` steps, is an explicit drag,
  unstable when held for longer than about τ; and a DEM step beyond `DRAG_DT_LIMIT` τ is
  unstable even when the fluid is updated every step.
"""

from __future__ import annotations

import math

from liqsim.errors import SpecError
from liqsim.scales import DRAG_DT_LIMIT, collision_time

# overlap / smaller radius beyond which the contact law is meaningless: the run stops
OVERLAP_LIMIT = 0.5


def broken_coupling_bound(dt: float, update_interval: int, tau: float) -> str | None:
    """The coupled bound a cadence breaks, None if neither.

    "interval": the seepage force is held longer than τ; "step": the DEM step exceeds
    `DRAG_DT_LIMIT` τ.
    """
    if update_interval * dt > tau:
        return "interval"
    if dt > DRAG_DT_LIMIT * tau:
        return "step"
    return None


def check_coupling(dt: float, update_interval: int, tau: float) -> None:
    """Refuse a coupled cadence that is unstable: the interval or the step against τ."""
    interval = update_interval * dt
    broken = broken_coupling_bound(dt, update_interval, tau)
    if broken == "interval":
        raise SpecError(
            "fluid.update_interval",
            update_interval,
            f"Holding the seepage force for update_interval = {update_interval} steps "
            f"= {interval:.3g} s exceeds the drag relaxation time τ = {tau:.3g} s; the "
            "explicit coupling is unstable between τ and 2τ and gives wrong answers before "
            "it blows up (docs/coupling.md). Use `auto` (τ/2), at most τ/dt = "
            f"{int(tau / dt)} steps, or set `fluid.allow_unstable: true` to study it.",
        )
    if broken == "step":
        raise SpecError(
            "time.dt",
            f"{dt:.3g}",
            f"The DEM step dt = {dt:.3g} s exceeds {DRAG_DT_LIMIT} of the drag relaxation "
            f"time τ = {tau:.3g} s: the coupled grains are unstable even with the fluid "
            "updated every step (docs/coupling.md). Soften the contacts less "
            "(`contact.softening`), lower `time.dt_factor`, or set "
            "`fluid.allow_unstable: true` to study it.",
        )


def instability_message(
    t: float,
    dt: float,
    kn: float,
    m_min: float,
    overlap: float,
    what: str | None = None,
    tau: float | None = None,
    update_interval: int = 0,
) -> str:
    """What went wrong at time `t`, with the bound the step broke.

    Parameters
    ----------
    t, dt : float
        Simulated time and DEM step (s).
    kn, m_min : float
        Normal stiffness (N/m) and the smallest grain's mass (kg).
    overlap : float
        The largest overlap / radius seen (non-finite when the state is).
    what : str, optional
        What was seen, where it was not an overlap.
    tau : float, optional
        The drag relaxation time (s) of a coupled run, with its `update_interval`.
    """
    t_col = collision_time(m_min, kn)
    bound = math.sqrt(2.0) * t_col
    what = what or (
        "the grain state became non-finite"
        if not math.isfinite(overlap)
        else f"a contact overlap reached {overlap:.2f} of a grain radius (limit {OVERLAP_LIMIT})"
    )
    broken = None if tau is None else broken_coupling_bound(dt, update_interval, tau)
    if broken == "interval":
        interval = update_interval * dt
        return (
            f"The coupled run is unstable: at t = {t:.6g} s {what}. The seepage force is "
            f"held for fluid.update_interval = {update_interval} steps = {interval:.3g} s, "
            f"longer than the drag relaxation time τ = {tau:.3g} s; the explicit coupling "
            "is unstable beyond ~2τ (docs/coupling.md). Use `fluid.update_interval: auto` "
            "(τ/2)."
        )
    if broken == "step":
        return (
            f"The coupled run is unstable: at t = {t:.6g} s {what}. The DEM step dt = "
            f"{dt:.3g} s is {dt / tau:.2f} of the drag relaxation time τ = {tau:.3g} s; "
            "from about 0.9 τ the coupled grains are unstable even with the fluid "
            "updated every step (docs/coupling.md). Soften the contacts less "
            "(`contact.softening`) or lower `time.dt_factor`."
        )
    return (
        f"The DEM is unstable: at t = {t:.6g} s {what}. The time step dt = {dt:.3g} s is "
        f"{dt / t_col:.3g} t_col; the velocity-Verlet bound for k_n = {kn:.3g} N/m and the "
        f"smallest grains is sqrt(2) t_col = {bound:.3g} s, and contacts are resolved well "
        f"only below 0.2 t_col = {0.2 * t_col:.3g} s. Lower `time.dt` or `time.dt_factor` "
        "(default 0.1), or stiffen `contact.kn` if the overlaps come from a load the contacts "
        "cannot carry."
    )
