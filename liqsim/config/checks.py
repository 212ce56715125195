"""Warnings for settings outside their documented safe range (printed by `liqsim validate`)."""

from __future__ import annotations

from liqsim.config.derived import Derived
from liqsim.config.schema import RunSpec

# dt_factor above which contacts are resolved by fewer than ~15 steps (docs/verification.md)
SAFE_DT_FACTOR = 0.2


def warnings_for(spec: RunSpec, d: Derived) -> list[str]:
    """Human-readable warnings about settings outside their safe range."""
    out = []
    factor = d.dt / d.t_col
    if factor > SAFE_DT_FACTOR:
        out.append(
            f"time step dt = {d.dt:.3g} s is {factor:.2f} t_col (safe: <= {SAFE_DT_FACTOR}); "
            "contacts will be poorly resolved or unstable (`time.dt`, `time.dt_factor`)."
        )
    if d.restitution == 0.0:
        out.append(
            f"contact.damping = {d.damping:.3g} 1/s over-damps contacts at contact.kn = "
            f"{spec.contact.kn:.3g} N/m; give `contact.restitution` instead when softening."
        )
    return out
