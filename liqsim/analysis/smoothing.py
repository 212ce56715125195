"""Moving averages over time (centred or causal) and depth, NaN-aware and vectorised."""

from __future__ import annotations

import numpy as np


def _prefix(values: np.ndarray, axis: int) -> np.ndarray:
    """Cumulative sum along `axis` with a leading zero slab."""
    shape = list(values.shape)
    shape[axis] = 1
    return np.concatenate([np.zeros(shape), np.cumsum(values, axis=axis)], axis=axis)


def window_bounds(time: np.ndarray, window: float, causal: bool) -> tuple[np.ndarray, np.ndarray]:
    """Index bounds [lo, hi) of the moving window around each sample.

    Parameters
    ----------
    time : ndarray, shape (nt,)
        Strictly increasing sample times (s).
    window : float
        Window length (s).
    causal : bool
        True: the trailing window (t - window, t]; False: the centred window
        [t - window/2, t + window/2].

    Returns
    -------
    lo, hi : ndarray of int
    """
    time = np.asarray(time, dtype=float)
    nt = time.size
    # a sliver of a sample spacing keeps windows of uniformly spaced samples equally long
    step = float(np.median(np.diff(time))) if nt > 1 else 1.0
    eps = 1e-6 * step
    if causal:
        lo = np.searchsorted(time, time - window + eps, side="left")
        hi = np.arange(1, nt + 1)
    else:
        lo = np.searchsorted(time, time - 0.5 * window - eps, side="left")
        hi = np.searchsorted(time, time + 0.5 * window + eps, side="right")
    return lo, hi


def time_mean(values: np.ndarray, time: np.ndarray, window: float, causal: bool) -> np.ndarray:
    """Moving mean along axis 0 (time), ignoring NaN; windows are truncated at the ends.

    Parameters
    ----------
    values : ndarray, shape (nt, ...)
    time : ndarray, shape (nt,)
    window : float
        Window length (s).
    causal : bool
        Trailing window (the value at t uses samples up to t only) or centred window.

    Returns
    -------
    ndarray, shape of `values`
        NaN where the window holds no finite sample.
    """
    values = np.asarray(values, dtype=float)
    lo, hi = window_bounds(time, window, causal)
    finite = np.isfinite(values)
    sums = _prefix(np.where(finite, values, 0.0), 0)
    counts = _prefix(finite.astype(float), 0)
    total = sums[hi] - sums[lo]
    n = counts[hi] - counts[lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, total / np.maximum(n, 1.0), np.nan)


def depth_half_width(z: np.ndarray, window: float) -> int:
    """Half width m (sub-layers) of a depth window: 2m+1 sub-layers span about `window`."""
    z = np.asarray(z, dtype=float)
    if z.size < 2:
        return 0
    dz = float(np.median(np.diff(z)))
    return max(0, int(round(0.5 * window / dz)))


def depth_mean(
    values: np.ndarray, z: np.ndarray, window: float, outside: float = 0.0
) -> np.ndarray:
    """Centred moving mean along axis 1 (depth) over 2m+1 sub-layers.

    Heights beyond the grid count as samples of value `outside` (for the settling velocity:
    the wall below and the empty space above do not settle), so a step in the field is
    located without bias up to the boundaries. NaN samples are ignored.

    Parameters
    ----------
    values : ndarray, shape (nt, nz)
    z : ndarray, shape (nz,)
    window : float
        Window length (m).
    outside : float
        Value assumed beyond the grid.

    Returns
    -------
    ndarray, shape (nt, nz)
    """
    values = np.asarray(values, dtype=float)
    m = depth_half_width(z, window)
    if m == 0:
        return values.copy()
    finite = np.isfinite(values)
    pad = ((0, 0), (m, m))
    v = np.pad(np.where(finite, values, 0.0), pad, constant_values=outside)
    w = np.pad(finite.astype(float), pad, constant_values=1.0)
    sums = _prefix(v, 1)
    counts = _prefix(w, 1)
    k = 2 * m + 1
    total = sums[:, k:] - sums[:, :-k]
    n = counts[:, k:] - counts[:, :-k]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, total / np.maximum(n, 1.0), np.nan)


def high_pass(values: np.ndarray, time: np.ndarray, window: float) -> np.ndarray:
    """Values minus their centred moving mean along axis 0 (removes drift, keeps oscillation)."""
    return np.asarray(values, dtype=float) - time_mean(values, time, window, causal=False)
