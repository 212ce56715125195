"""Compaction-front detection z_front(t) (physics §6); the line fit is in `front_fit`."""

from __future__ import annotations

import math

import numpy as np

from liqsim.analysis.front_fit import FrontFit, fit_front, trajectory_noise
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.smoothing import depth_half_width, depth_mean, time_mean
from liqsim.errors import LiqsimError

__all__ = [
    "FrontFit",
    "fit_front",
    "front_height",
    "front_trajectory",
    "normalised_settling",
    "scan_front",
    "smoothed_settling",
    "trajectory_noise",
]


def normalised_settling(u_sz: np.ndarray, u_terminal: float) -> np.ndarray:
    """Settling velocity -u_sz over the terminal velocity u_szC (1 = settling at u_szC)."""
    return -np.asarray(u_sz, dtype=float) / float(u_terminal)


def smoothed_settling(
    time: np.ndarray,
    z: np.ndarray,
    u_sz: np.ndarray,
    u_terminal: float,
    options: AnalysisOptions | None = None,
    causal: bool = False,
) -> np.ndarray:
    """Normalised settling velocity smoothed in time, then in depth.

    Parameters
    ----------
    time : ndarray, shape (nt,)
        Sample times (s), strictly increasing.
    z : ndarray, shape (nz,)
        Sub-layer centre heights (m), increasing.
    u_sz : ndarray, shape (nt, nz)
        Sub-layer mean vertical grain velocity (m/s, up positive).
    u_terminal : float
        Terminal settling velocity u_szC (m/s), positive.
    options : AnalysisOptions, optional
        Windows (`time_window`, `depth_window`).
    causal : bool
        Trailing time window (value at t from samples up to t only) instead of centred.

    Returns
    -------
    ndarray, shape (nt, nz)
    """
    options = options or AnalysisOptions()
    time, z, u_sz = _check_arrays(time, z, u_sz, u_terminal)
    field = time_mean(normalised_settling(u_sz, u_terminal), time, options.time_window, causal)
    return depth_mean(field, z, options.depth_window, outside=0.0)


def scan_front(
    field: np.ndarray,
    z: np.ndarray,
    threshold: float,
    confirm: float | None = None,
    reach: int = 0,
) -> np.ndarray:
    """Lowest height where `field` reaches `threshold`, scanning each row from the bottom.

    The height is interpolated linearly between the last sub-layer below the threshold and the
    first one at or above it. With `confirm`, a sub-layer counts only if the field reaches
    `confirm` somewhere within `reach` sub-layers above it: the front must be the lower edge
    of a settling region, not a place where a field hovering near the threshold (when
    settling starts or stops everywhere at once) happens to touch it.

    Parameters
    ----------
    field : ndarray, shape (nt, nz)
    z : ndarray, shape (nz,)
    threshold : float
    confirm : float, optional
        Level the settling region above the front must reach.
    reach : int
        How many sub-layers above the candidate to look for `confirm`.

    Returns
    -------
    ndarray, shape (nt,)
        NaN where no sub-layer qualifies.
    """
    field = np.asarray(field, dtype=float)
    z = np.asarray(z, dtype=float)
    hit = field >= threshold
    if confirm is not None:
        padded = np.pad(
            np.nan_to_num(field, nan=-np.inf), ((0, 0), (0, reach)), constant_values=-np.inf
        )
        ahead = np.lib.stride_tricks.sliding_window_view(padded, reach + 1, axis=1).max(axis=2)
        hit &= ahead >= confirm
    found = hit.any(axis=1)
    j = hit.argmax(axis=1)
    below = np.maximum(j - 1, 0)
    rows = np.arange(field.shape[0])
    v1 = field[rows, j]
    v0 = field[rows, below]
    usable = (j > 0) & np.isfinite(v0) & (v1 > v0) & (v0 < threshold)
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(usable, (threshold - v0) / np.where(usable, v1 - v0, 1.0), 1.0)
    frac = np.clip(frac, 0.0, 1.0)
    height = z[below] + frac * (z[j] - z[below])
    return np.where(found, height, np.nan)


def _scan(field: np.ndarray, z: np.ndarray, options: AnalysisOptions) -> np.ndarray:
    """The scan of `front_height` and `front_trajectory` (threshold, plateau confirmation)."""
    reach = 2 * depth_half_width(z, options.depth_window)
    confirm = options.threshold + options.plateau_margin
    return scan_front(field, z, options.threshold, confirm=confirm, reach=reach)


def front_height(
    time: np.ndarray,
    z: np.ndarray,
    u_sz: np.ndarray,
    u_terminal: float,
    options: AnalysisOptions | None = None,
) -> np.ndarray:
    """Front height z_front per time sample, usable online on the record gathered so far.

    The time smoothing is causal (trailing window of `options.time_window`), so the value at a
    sample depends only on samples up to it: calling this on the first n samples gives the
    first n values of the call on the whole record. The engine's `until: {front_height: f}`
    stop condition and `liqsim analyze` (which locates the end of such an event with this
    function) therefore agree exactly. Being causal, it lags the centred trajectory written
    by `analyze` by about half the time window.

    Parameters
    ----------
    time : array_like, shape (nt,)
        Sample times (s), strictly increasing; nt >= 1.
    z : array_like, shape (nz,)
        Sub-layer centre heights (m), increasing.
    u_sz : array_like, shape (nt, nz)
        Sub-layer mean vertical grain velocity (m/s, up positive); empty sub-layers as 0.
    u_terminal : float
        Terminal settling velocity u_szC (m/s), positive.
    options : AnalysisOptions, optional
        Windows and threshold; the defaults follow the papers.

    Returns
    -------
    ndarray, shape (nt,)
        Height of the front (m); NaN where nothing settles at the threshold.
    """
    options = options or AnalysisOptions()
    field = smoothed_settling(time, z, u_sz, u_terminal, options, causal=True)
    return _scan(field, np.asarray(z, dtype=float), options)


def front_trajectory(
    time: np.ndarray,
    z: np.ndarray,
    u_sz: np.ndarray,
    u_terminal: float,
    options: AnalysisOptions | None = None,
) -> np.ndarray:
    """Front height per time sample with the centred time window (for post-processing).

    Parameters
    ----------
    time, z, u_sz, u_terminal, options
        As for `front_height`.

    Returns
    -------
    ndarray, shape (nt,)
        Height of the front (m); NaN where nothing settles at the threshold.
    """
    options = options or AnalysisOptions()
    field = smoothed_settling(time, z, u_sz, u_terminal, options, causal=False)
    return _scan(field, np.asarray(z, dtype=float), options)


def _check_arrays(
    time: np.ndarray, z: np.ndarray, u_sz: np.ndarray, u_terminal: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    time = np.atleast_1d(np.asarray(time, dtype=float))
    z = np.atleast_1d(np.asarray(z, dtype=float))
    u_sz = np.asarray(u_sz, dtype=float)
    if u_sz.ndim == 1 and time.size == 1:
        u_sz = u_sz[None, :]
    if u_sz.shape != (time.size, z.size):
        raise ValueError(
            f"u_sz has shape {u_sz.shape}; expected (len(time), len(z)) = ({time.size}, {z.size})"
        )
    if not (math.isfinite(float(u_terminal)) and float(u_terminal) > 0):
        raise LiqsimError(
            f"u_terminal must be a positive velocity (m/s) to normalise the settling velocity, "
            f"got {u_terminal!r}."
        )
    return time, z, u_sz
