"""The straight-line fit of a front trajectory and the automatic choice of t_i, t_f (physics §6)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from liqsim.analysis.options import AnalysisOptions

# longest trajectory searched at full resolution; longer ones are decimated for the search
_SEARCH_POINTS = 2000


@dataclass(frozen=True)
class FrontFit:
    """A straight-line fit z = z_start + velocity (t - t_i) of a steadily rising front.

    `status` is `ok` when a front was measured, otherwise why not: `no_front` (nothing settles
    at the threshold), `starts_at_top` (detected only within one depth window of the surface),
    `no_steady_rise` (detected, but no window satisfies the steadiness rule, or the
    trajectory scatters too much to be one front: `fit_noise_factor` x `noise` above
    `fit_tolerance` sub-layers) or `short_record` (the event holds fewer samples or less time
    than one fit needs). `noise` is the trajectory's robust noise (m, `trajectory_noise`),
    whenever a front was detected.
    """

    status: str
    velocity: float | None = None
    velocity_error: float | None = None
    t_i: float | None = None
    t_f: float | None = None
    z_start: float | None = None
    z_end: float | None = None
    rms: float | None = None
    r2: float | None = None
    n_points: int = 0
    noise: float | None = None

    @property
    def found(self) -> bool:
        """True when a front velocity was measured."""
        return self.status == "ok"

    def line(self, t: np.ndarray) -> np.ndarray:
        """Fitted height at times `t` (NaN outside [t_i, t_f] or without a front)."""
        t = np.asarray(t, dtype=float)
        if not self.found:
            return np.full(t.shape, np.nan)
        z = self.z_start + self.velocity * (t - self.t_i)
        return np.where((t >= self.t_i) & (t <= self.t_f), z, np.nan)

    def line_clipped(self, t: np.ndarray) -> np.ndarray:
        """Fitted height at times `t`, held constant before t_i and after t_f."""
        t = np.asarray(t, dtype=float)
        if not self.found:
            return np.full(t.shape, np.nan)
        return self.z_start + self.velocity * (np.clip(t, self.t_i, self.t_f) - self.t_i)

    def crossing_time(self, z: np.ndarray) -> np.ndarray:
        """Time at which the fitted front passes heights `z`."""
        return self.t_i + (np.asarray(z, dtype=float) - self.z_start) / self.velocity


def _moments(t: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, ...]:
    """Prefix sums of 1, t, h, t², t h, h² (with a leading zero) for O(1) window fits."""

    def prefix(a: np.ndarray) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum(a)])

    return (
        prefix(np.ones(t.size)),
        prefix(t),
        prefix(h),
        prefix(t * t),
        prefix(t * h),
        prefix(h * h),
    )


def _window_fit(c: tuple[np.ndarray, ...], a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, ...]:
    """Slope, SSE and centred sum of h² of the line fits over samples [a, b) (arrays)."""
    c1, ct, ch, ctt, cth, chh = c
    m = c1[b] - c1[a]
    with np.errstate(invalid="ignore", divide="ignore"):
        st, sh = ct[b] - ct[a], ch[b] - ch[a]
        vtt = ctt[b] - ctt[a] - st * st / m
        vth = cth[b] - cth[a] - st * sh / m
        vhh = chh[b] - chh[a] - sh * sh / m
        slope = np.where(vtt > 0, vth / vtt, np.nan)
        sse = np.maximum(vhh - slope * vth, 0.0)
    return slope, sse, vhh, m


def _longest_linear_window(
    t: np.ndarray,
    h: np.ndarray,
    tolerance: float,
    r2_min: float,
    min_duration: float,
    min_rise: float,
    min_points: int,
    consistency: float,
) -> tuple[int, int, float] | None:
    """Longest [i, j] over which h rises steadily (the rule of `fit_front`).

    O(n²), vectorised over the window end, with prefix sums of the regression moments; ties
    go to the smaller RMS residual.
    """
    n = t.size
    if n < min_points:
        return None
    t0 = t - t[0]
    moments = _moments(t0, h - h.mean())
    best: tuple[float, float, int, int] | None = None  # (duration, -rms, i, j)
    for i in range(n - min_points + 1):
        if best is not None and t[-1] - t[i] < best[0]:
            break  # no later start can give a longer window
        j = np.arange(i + min_points - 1, n)
        start = np.full(j.size, i)
        slope, sse, vhh, m = _window_fit(moments, start, j + 1)
        duration = t[j] - t[i]
        with np.errstate(invalid="ignore", divide="ignore"):
            rms = np.sqrt(sse / m)
            r2 = np.where(vhh > 0, 1.0 - sse / vhh, 0.0)
        good = (
            (duration >= min_duration)
            & (slope > 0)
            & (slope * duration >= min_rise)
            & (rms <= tolerance)
            & (r2 >= r2_min)
        )
        if not good.any():
            continue
        # steadiness: each third of the window rises at the whole window's slope (± consistency)
        cuts = [np.searchsorted(t, t[i] + f * duration) for f in (1 / 3, 2 / 3)]
        bounds = [start, cuts[0], cuts[1], j + 1]
        for a, b in zip(bounds[:-1], bounds[1:], strict=True):
            part, _, _, count = _window_fit(moments, a, b)
            good &= (count >= 3) & (np.abs(part - slope) <= consistency * slope)
        if not good.any():
            continue
        idx = np.flatnonzero(good)
        longest = idx[duration[idx] == duration[idx].max()]
        pick = longest[np.argmin(rms[longest])]
        cand = (float(duration[pick]), -float(rms[pick]), i, int(j[pick]))
        if best is None or cand[:2] > best[:2]:
            best = cand
    if best is None:
        return None
    return best[2], best[3], -best[1]


def _ols(t: np.ndarray, h: np.ndarray) -> tuple[float, float, float, float, float]:
    """Slope, intercept at t[0], slope standard error, RMS residual and R² of a line fit."""
    tm, hm = t.mean(), h.mean()
    dt, dh = t - tm, h - hm
    stt = float(np.sum(dt * dt))
    slope = float(np.sum(dt * dh)) / stt
    intercept = hm + slope * (t[0] - tm)
    resid = dh - slope * dt
    sse = float(np.sum(resid * resid))
    n = t.size
    se = math.sqrt(sse / max(n - 2, 1) / stt)
    shh = float(np.sum(dh * dh))
    r2 = 1.0 - sse / shh if shh > 0 else 0.0
    return slope, intercept, se, math.sqrt(sse / n), r2


def trajectory_noise(t: np.ndarray, h: np.ndarray, lag_time: float) -> float:
    """Robust noise level of a front trajectory, blind to straight and kinked trends.

    1.4826 MAD of the second differences h(t+L) - 2h(t) + h(t-L) at a lag of `lag_time`
    (the smoothing window, over which the smoothed trajectory is correlated), over sqrt(6).

    Parameters
    ----------
    t, h : ndarray
        Finite samples of the trajectory.
    lag_time : float

    Returns
    -------
    float
        0.0 if there are too few samples.
    """
    if t.size < 5:
        return 0.0
    step = float(np.median(np.diff(t)))
    lag = max(1, int(round(lag_time / step)))
    if t.size <= 2 * lag:
        lag = max(1, (t.size - 1) // 2)
    # only triples that are evenly spaced in time (no gap inside)
    even = np.abs((t[2 * lag :] - t[lag:-lag]) - (t[lag:-lag] - t[: -2 * lag])) < 0.5 * step
    d2 = (h[2 * lag :] - 2 * h[lag:-lag] + h[: -2 * lag])[even]
    if d2.size < 3:
        return 0.0
    mad = float(np.median(np.abs(d2 - np.median(d2))))
    return 1.4826 * mad / math.sqrt(6.0)


def _tolerance(noise: float, dz: float, options: AnalysisOptions) -> float | None:
    """RMS tolerance of a front fit: fit_noise_factor x the trajectory noise, at least 0.1
    sub-layers; None above fit_tolerance sub-layers (too noisy to call any stretch steady).

    The tolerance is never clipped from above: a tolerance below about twice the noise
    rejects every long window of a steady front and keeps a short, lucky one, whose slope is
    biased high (docs/analysis.md §9, `scripts/front_fit_noise_study.py`)."""
    tolerance = max(options.fit_noise_factor * noise, 0.1 * dz)
    return None if tolerance > options.fit_tolerance * dz else float(tolerance)


def _trim_outlying_ends(
    t: np.ndarray, h: np.ndarray, i: int, j: int, limit: float, min_points: int
) -> tuple[float, int, int]:
    """Drop samples at either end of [i, j] that lie more than `limit` off the fitted line.

    The RMS criterion tolerates a few wild samples; at the ends of a window they are the
    smoothing artefacts of a front being born or stalling, or spurious detections, and they
    would set t_i or t_f."""
    for _ in range(5):
        slope, intercept, *_ = _ols(t[i : j + 1], h[i : j + 1])
        resid = np.abs(h[i : j + 1] - (intercept + slope * (t[i : j + 1] - t[i])))
        inside = np.flatnonzero(resid <= limit)
        if inside.size < min_points:
            break
        new_i, new_j = i + int(inside[0]), i + int(inside[-1])
        if (new_i, new_j) == (i, j):
            break
        i, j = new_i, new_j
    return t[j] - t[i], i, j


def fit_front(
    time: np.ndarray,
    height: np.ndarray,
    dz: float,
    options: AnalysisOptions | None = None,
    t_start: float = -math.inf,
    t_end: float = math.inf,
    surface: np.ndarray | None = None,
) -> FrontFit:
    """Pick t_i and t_f automatically and fit the front velocity between them.

    Rule (docs/analysis.md): among the finite front heights in [t_start, t_end], split where
    the detection has a gap longer than `options.gap`; [t_i, t_f] is the longest window
    whose least-squares line

    - rises by at least `min_rise` sub-layers, over at least one time window and
      `min_points` samples;
    - fits with RMS residual <= a tolerance: `fit_noise_factor` times the trajectory's own
      noise (`trajectory_noise`), at least 0.1 sub-layers, and with R² >= `fit_r2_min`
      (a trajectory whose tolerance would exceed `fit_tolerance` sub-layers is too noisy
      for a fit: `no_steady_rise`);
    - rises steadily: the slopes fitted to its first, middle and last thirds each lie within
      `slope_consistency` (relative) of the whole window's slope.

    Samples at either end more than two tolerances off the line are then dropped. The
    velocity is the slope of the line fitted to the window shortened by half a time window
    at each end (where the centred smoothing blurs the birth and the stall of the front), or
    to the whole window if that leaves too little. Its error is the least-squares standard
    error inflated by sqrt(n / n_eff), n_eff = duration / time_window (smoothed samples are
    correlated over one window).

    Parameters
    ----------
    time : ndarray, shape (nt,)
    height : ndarray, shape (nt,)
        Front trajectory (m), NaN where no front.
    dz : float
        Sub-layer spacing (m): the unit of `fit_tolerance` and `min_rise`.
    options : AnalysisOptions, optional
    t_start, t_end : float
        The time span (s) searched, e.g. one shaking event.
    surface : ndarray, shape (nt,), optional
        Surface height (m), to recognise a front that starts at the top.

    Returns
    -------
    FrontFit
    """
    options = options or AnalysisOptions()
    time = np.asarray(time, dtype=float)
    height = np.asarray(height, dtype=float)
    inside = (time >= t_start) & (time <= t_end)
    t, h = time[inside], height[inside]
    if t.size < options.min_points or t[-1] - t[0] < options.time_window:
        return FrontFit("short_record")
    ok = np.isfinite(h)
    if not ok.any():
        return FrontFit("no_front")
    tt, hh = t[ok], h[ok]
    near_top = None
    if surface is not None:
        top = np.asarray(surface, dtype=float)[inside][ok]
        near_top = (top - hh) < options.depth_window

    noise = trajectory_noise(tt, hh, options.time_window)
    tolerance = _tolerance(noise, dz, options)
    min_rise = options.min_rise * dz
    breaks = np.flatnonzero(np.diff(tt) > options.gap) + 1
    # too noisy for any steady stretch (tolerance None): no window is searched
    segments = np.split(np.arange(tt.size), breaks) if tolerance is not None else []
    best: tuple[float, int, int] | None = None
    for seg in segments:
        if seg.size < options.min_points:
            continue
        stride = max(1, math.ceil(seg.size / _SEARCH_POINTS))
        sub = seg[::stride]
        found = _longest_linear_window(
            tt[sub],
            hh[sub],
            tolerance,
            options.fit_r2_min,
            options.time_window,
            min_rise,
            max(3, options.min_points // stride),
            options.slope_consistency,
        )
        if found is None:
            continue
        i, j = int(sub[found[0]]), int(sub[found[1]])
        duration = tt[j] - tt[i]
        if best is None or duration > best[0]:
            best = (duration, i, j)
    if best is None:
        if near_top is not None and near_top.all():
            return FrontFit("starts_at_top", noise=noise)
        return FrontFit("no_steady_rise", noise=noise)

    _, i, j = _trim_outlying_ends(tt, hh, best[1], best[2], 2.0 * tolerance, options.min_points)
    t_i, t_f = float(tt[i]), float(tt[j])
    half = 0.5 * options.time_window
    core = (tt >= t_i + half) & (tt <= t_f - half)
    if core.sum() < options.min_points or (t_f - t_i - 2 * half) < options.time_window:
        core = (tt >= t_i) & (tt <= t_f)
    tc, hc = tt[core], hh[core]
    slope, intercept, se, _, _ = _ols(tc, hc)
    n_eff = max((tc[-1] - tc[0]) / options.time_window, 3.0)
    se *= math.sqrt(max(tc.size / n_eff, 1.0))
    z_start = intercept + slope * (t_i - tc[0])
    window = (tt >= t_i) & (tt <= t_f)
    resid = hh[window] - (z_start + slope * (tt[window] - t_i))
    rms = float(np.sqrt(np.mean(resid**2)))
    var = float(np.var(hh[window]))
    r2 = 1.0 - rms**2 / var if var > 0 else 0.0
    if near_top is not None and near_top[i]:
        return FrontFit("starts_at_top", noise=noise)
    if not slope > 0:
        return FrontFit("no_steady_rise", noise=noise)
    return FrontFit(
        status="ok",
        velocity=float(slope),
        velocity_error=float(se),
        t_i=t_i,
        t_f=t_f,
        z_start=float(z_start),
        z_end=float(z_start + slope * (t_f - t_i)),
        rms=rms,
        r2=float(r2),
        n_points=int(window.sum()),
        noise=noise,
    )
