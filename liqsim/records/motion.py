"""From a record to the wall's motion: window, scale, resample, integrate, baseline, measures.

See `liqsim.records` and docs/spec.md ("From record to wall motion") for the scheme.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from liqsim.errors import LiqsimError
from liqsim.records.formats import MAX_STEP, STANDARD_GRAVITY, Record, read_record


@dataclass(frozen=True)
class GroundMotion:
    """The wall motion of a record event, on a uniform grid from 0 (SI units).

    `pga` and `arias` are measured on the record as read (units, window and scale applied,
    before resampling and baseline); `pgv` and `pgd` on the wall's velocity and
    displacement. `baseline_offset` is the constant acceleration (m/s²) the drift removal
    subtracted (for velocity records: the velocity trend's slope), `residual_velocity` the
    end velocity (m/s) the integration gave before it.
    """

    t: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    quantity: str
    source: str
    n_samples: int  # samples of the (windowed) record
    sample_step: float  # the record's median sample step (s)
    duration: float  # s, last minus first sample of the window
    scale: float  # the factor applied (scale or scale_to_pga)
    pga: float
    pgv: float
    pgd: float
    arias: float  # m/s
    baseline_offset: float
    residual_velocity: float


def cumtrapz(y: np.ndarray, h: float) -> np.ndarray:
    """Running trapezoidal integral of uniformly sampled `y` (step h), 0 at the first sample."""
    out = np.zeros_like(y)
    out[1:] = np.cumsum(0.5 * h * (y[1:] + y[:-1]))
    return out


def arias_intensity(t: np.ndarray, a: np.ndarray, gravity: float = STANDARD_GRAVITY) -> float:
    """I_a = π/(2g) ∫ a² dt (m/s), trapezoidal on the samples; `a` in m/s²."""
    a2 = a * a
    return float(math.pi / (2.0 * gravity) * np.sum(0.5 * np.diff(t) * (a2[1:] + a2[:-1])))


def window(rec: Record, start: float | None, end: float | None, key: str = "record") -> Record:
    """The samples with start <= t <= end (times of the file); None: the record's ends."""
    t0 = rec.t[0] if start is None else start
    t1 = rec.t[-1] if end is None else end
    tol = 1e-9 * float(np.median(np.diff(rec.t)))
    keep = (rec.t >= t0 - tol) & (rec.t <= t1 + tol)
    if np.count_nonzero(keep) < 2:
        which = "end" if start is None else "start"
        raise LiqsimError(
            f"Invalid value for `{key}.{which}`: the window start = {start!r}, end = {end!r} holds "
            f"fewer than two samples of the record, which runs from {rec.t[0]:.6g} s to "
            f"{rec.t[-1]:.6g} s."
        )
    return Record(rec.t[keep], rec.y[keep], rec.quantity, rec.source)


def ground_motion(
    rec: Record,
    scale: float = 1.0,
    scale_to_pga: float | None = None,
    max_step: float = MAX_STEP,
    key: str = "record",
) -> GroundMotion:
    """Scale, resample and integrate a (windowed) record into the wall's motion.

    Parameters
    ----------
    rec : Record
        The record (SI units), already windowed.
    scale : float
        Multiplies the motion (ignored when `scale_to_pga` is given).
    scale_to_pga : float, optional
        Scale so that the record's peak |acceleration| becomes this (m/s²).
    max_step : float
        Finest wall-table step (s).

    Returns
    -------
    GroundMotion
    """
    t = rec.t - rec.t[0]
    step = float(np.median(np.diff(t)))
    h = min(step, max_step)
    tu = np.arange(0.0, t[-1] + 0.5 * h, h)
    yu = np.interp(tu, t, rec.y)
    # acceleration on the record's own samples (for PGA and Arias)
    if rec.quantity == "acceleration":
        t_a, acc = t, rec.y
    elif rec.quantity == "velocity":
        t_a, acc = tu, np.gradient(yu, tu) if tu.size > 2 else np.zeros_like(tu)
    else:
        vel = np.gradient(yu, tu)
        t_a, acc = tu, np.gradient(vel, tu) if tu.size > 2 else np.zeros_like(tu)
    pga_raw = float(np.max(np.abs(acc)))
    if scale_to_pga is not None:
        if not pga_raw > 0:
            raise LiqsimError(
                f"Invalid value for `{key}.scale_to_pga`: {scale_to_pga!r}. Scaling to a peak "
                "acceleration needs a record that moves; this one is at rest."
            )
        scale = scale_to_pga / pga_raw
    yu = yu * scale
    acc = acc * scale
    T = float(tu[-1])
    if rec.quantity == "displacement":
        x = yu - yu[0]
        v = np.gradient(x, tu)
        offset, residual = 0.0, float(v[-1])
    else:
        v = cumtrapz(yu, h) if rec.quantity == "acceleration" else yu.copy()
        v0, residual = float(v[0]), float(v[-1])
        offset = (residual - v0) / T
        v = v - v0 - offset * tu  # the straight line from the first to the last value
        x = cumtrapz(v, h)
    return GroundMotion(
        t=tu,
        displacement=x,
        velocity=v,
        quantity=rec.quantity,
        source=rec.source,
        n_samples=int(rec.t.size),
        sample_step=step,
        duration=float(t[-1]),
        scale=float(scale),
        pga=float(np.max(np.abs(acc))),
        pgv=float(np.max(np.abs(v))),
        pgd=float(np.max(np.abs(x))),
        arias=arias_intensity(t_a, acc),
        baseline_offset=float(offset),
        residual_velocity=residual,
    )


def load_motion(
    path: str | Path,
    units: str | None = None,
    start: float | None = None,
    end: float | None = None,
    scale: float = 1.0,
    scale_to_pga: float | None = None,
    max_step: float = MAX_STEP,
    key: str = "record",
) -> GroundMotion:
    """Read a record file, cut the window, scale it and integrate it into wall motion.

    Parameters
    ----------
    path : str or Path
        A PEER AT2 file or a CSV with a header (module docstring).
    units : str, optional
        Units of the motion column where the header does not say (`UNITS`).
    start, end : float, optional
        Window (s, on the file's time axis); None: the record's ends.
    scale, scale_to_pga : float
        Multiply the motion, or scale it to this peak acceleration (m/s²).
    max_step : float
        Finest wall-table step (s).
    key : str
        The event's spec key (``shaking.0``); messages name ``key.file``, ``key.start``...

    Returns
    -------
    GroundMotion

    Raises
    ------
    LiqsimError
        A missing, unreadable or uninterpretable file, or an empty window.
    """
    rec = read_record(path, units, key)
    rec = window(rec, start, end, key)
    return ground_motion(rec, scale, scale_to_pga, max_step, key)
