"""Recorded ground motion for `waveform: record` events: read, baseline-correct, resample.

File format (CSV, header row, SI units): a `time` column (s, increasing) and exactly one of
`displacement` (m), `velocity` (m/s) or `acceleration` (m/s²). Lines starting with `#` are
comments. The motion is resampled to a uniform step (the median spacing of the file, at most
`max_step`), integrated to displacement where needed, and baseline-corrected: acceleration
and velocity records get the least-squares linear trend removed from the integrated
velocity, so the wall ends at rest instead of drifting. `scale` multiplies the motion.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from liqsim.errors import LiqsimError

COLUMNS = ("displacement", "velocity", "acceleration")


def _cumtrapz(y: np.ndarray, h: float) -> np.ndarray:
    out = np.zeros_like(y)
    out[1:] = np.cumsum(0.5 * h * (y[1:] + y[:-1]))
    return out


def load_record(
    path: str | Path, scale: float = 1.0, max_step: float = 1e-3, key: str = "shaking.file"
) -> tuple[np.ndarray, np.ndarray]:
    """Uniformly sampled (time, displacement) of a ground-motion record, starting at X = 0."""
    p = Path(path)
    if not p.is_file():
        raise LiqsimError(f"Invalid value for `{key}`: {str(path)!r} does not exist.")
    # comment lines go first: genfromtxt would take a leading `#` line for the header
    lines = [
        ln for ln in p.read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")
    ]
    try:
        data = np.genfromtxt(io.StringIO("\n".join(lines)), delimiter=",", names=True, dtype=float)
    except ValueError as exc:
        raise LiqsimError(f"Invalid value for `{key}`: {str(path)!r} is not a CSV: {exc}") from None
    names = data.dtype.names or ()
    kinds = [c for c in COLUMNS if c in names]
    if "time" not in names or len(kinds) != 1:
        raise LiqsimError(
            f"Invalid value for `{key}`: {str(path)!r} has columns {list(names)}; it needs "
            f"`time` and exactly one of {', '.join(COLUMNS)}."
        )
    t = np.atleast_1d(data["time"])
    y = np.atleast_1d(data[kinds[0]]) * scale
    if t.size < 2 or not np.all(np.isfinite(t)) or not np.all(np.isfinite(y)):
        raise LiqsimError(
            f"Invalid value for `{key}`: {str(path)!r} needs at least two finite rows."
        )
    if not np.all(np.diff(t) > 0):
        raise LiqsimError(f"Invalid value for `{key}`: time in {str(path)!r} must increase.")
    h = min(float(np.median(np.diff(t))), max_step)
    tu = np.arange(t[0], t[-1] + 0.5 * h, h)
    yu = np.interp(tu, t, y)
    if kinds[0] == "displacement":
        x = yu - yu[0]
    else:
        v = yu if kinds[0] == "velocity" else _cumtrapz(yu, h)
        # baseline correction: remove the linear trend of the velocity (end at rest)
        coef = np.polyfit(tu - tu[0], v, 1)
        v = v - np.polyval(coef, tu - tu[0])
        x = _cumtrapz(v, h)
    return tu - tu[0], x
