"""Compaction numbers of an event: t_e from the settlement curve, φ0, φc and Δφ across the front."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from liqsim.analysis.front import FrontFit
from liqsim.analysis.options import AnalysisOptions


@dataclass(frozen=True)
class SettlementFit:
    """Continuous two-segment line s(t) = a + rate (t - t_e)_- + rate_after (t - t_e)_+."""

    t_e: float | None
    rate: float | None
    rate_after: float | None
    t_start: float
    t_stop: float
    value_at_break: float | None
    rms: float | None

    def curve(self, t: np.ndarray) -> np.ndarray:
        """The fitted settlement at times `t` (NaN outside the fitted span)."""
        t = np.asarray(t, dtype=float)
        if self.t_e is None or self.rate is None:
            return np.full(t.shape, np.nan)
        d = t - self.t_e
        s = self.value_at_break + self.rate * np.minimum(d, 0) + self.rate_after * np.maximum(d, 0)
        return np.where((t >= self.t_start) & (t <= self.t_stop), s, np.nan)


def settlement_break(
    time: np.ndarray,
    settlement: np.ndarray,
    t_start: float,
    t_stop: float,
    options: AnalysisOptions | None = None,
) -> SettlementFit:
    """t_e: when compaction slows markedly, from a two-segment fit of the settlement curve.

    Every sample of [t_start, t_stop] that leaves `min_points` samples on each side is tried
    as the break of a continuous two-segment line; the least-squares best break is t_e if the
    rate after it is below `settlement_drop` times the rate before it, the rate before is
    positive, and the settlement gained before the break exceeds three RMS residuals.
    Otherwise compaction did not slow within the span and t_e is None.

    Parameters
    ----------
    time, settlement : ndarray, shape (nt,)
    t_start, t_stop : float
        Fitted span (s): from t_i (or the event start) to the next event or the record end.
    options : AnalysisOptions, optional

    Returns
    -------
    SettlementFit
    """
    options = options or AnalysisOptions()
    inside = (time >= t_start) & (time <= t_stop) & np.isfinite(settlement)
    t_all, s_all = time[inside], settlement[inside]
    empty = SettlementFit(None, None, None, t_start, t_stop, None, None)
    p = options.min_points
    if t_all.size < 2 * p + 1:
        return empty
    tm, sm = t_all.mean(), s_all.mean()
    t, s = t_all - tm, s_all - sm
    n = t.size

    def prefix(a: np.ndarray) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum(a)])

    c1, ct, ctt = prefix(np.ones(n)), prefix(t), prefix(t * t)
    cs, cts = prefix(s), prefix(t * s)
    m = np.arange(p, n - p)  # candidate break samples
    tb = t[m]
    # left: samples j < m (regressor t - tb <= 0); right: j > m
    nl, sl_t, sl_tt = c1[m], ct[m], ctt[m]
    sl_s, sl_ts = cs[m], cts[m]
    nr = c1[n] - c1[m + 1]
    sr_t, sr_tt = ct[n] - ct[m + 1], ctt[n] - ctt[m + 1]
    sr_s, sr_ts = cs[n] - cs[m + 1], cts[n] - cts[m + 1]
    su = sl_t - nl * tb
    suu = sl_tt - 2 * tb * sl_t + nl * tb * tb
    sw = sr_t - nr * tb
    sww = sr_tt - 2 * tb * sr_t + nr * tb * tb
    sus = sl_ts - tb * sl_s
    sws = sr_ts - tb * sr_s
    a = np.zeros((m.size, 3, 3))
    a[:, 0, 0] = n
    a[:, 0, 1] = a[:, 1, 0] = su
    a[:, 0, 2] = a[:, 2, 0] = sw
    a[:, 1, 1] = suu
    a[:, 2, 2] = sww
    rhs = np.stack([np.full(m.size, cs[n]), sus, sws], axis=1)
    good = (suu > 0) & (sww > 0)
    if not good.any():
        return empty
    beta = np.full((m.size, 3), np.nan)
    beta[good] = np.linalg.solve(a[good], rhs[good][..., None])[..., 0]
    sse = np.where(good, float(np.sum(s * s)) - np.sum(beta * rhs, axis=1), np.inf)
    best = int(np.argmin(sse))
    b0, rate, after = beta[best]
    t_e = float(tb[best] + tm)
    rms = math.sqrt(max(float(sse[best]), 0.0) / n)
    gained = rate * (t_e - t_all[0])
    if not (rate > 0 and after < options.settlement_drop * rate and gained > 3 * rms):
        return SettlementFit(None, None, None, t_start, t_stop, None, rms)
    return SettlementFit(
        t_e=t_e,
        rate=float(rate),
        rate_after=float(after),
        t_start=float(t_all[0]),
        t_stop=float(t_all[-1]),
        value_at_break=float(b0 + sm),
        rms=rms,
    )


@dataclass(frozen=True)
class PorosityJump:
    """Porosity of the sub-layers the front swept, before (φ0) and after (φc) it passed."""

    phi0: float | None
    phi_c: float | None
    delta_phi: float | None
    delta_phi_error: float | None
    n_layers: int


def porosity_jump(
    time: np.ndarray,
    z: np.ndarray,
    porosity: np.ndarray,
    surface: np.ndarray,
    fit: FrontFit,
    t_start: float,
    t_stop: float,
    options: AnalysisOptions | None = None,
) -> PorosityJump:
    """φ0, φc and Δφ from the porosity field above and below the front.

    Each sub-layer the fitted front swept (at least one sub-layer above its start and below
    its end, and 1.5 sub-layers below the lowest surface) is averaged in time while the front
    is below it (from `t_start` to its crossing time minus a margin) and after the front has
    passed (from the crossing plus the margin to `t_stop`); the margin is the larger of half
    a time window and the time the front takes to cross one sub-layer. φ0 and φc are the
    means over sub-layers, Δφ the mean of their per-sub-layer difference, and its error the
    standard error of that mean. The same sub-layers on both sides cancel the depth structure
    of the packing.

    Parameters
    ----------
    time : ndarray, shape (nt,)
    z : ndarray, shape (nz,)
    porosity : ndarray, shape (nt, nz)
    surface : ndarray, shape (nt,)
    fit : FrontFit
        A found front.
    t_start, t_stop : float
        Span (s) of the event: its start and the start of the next event (or record end).
    options : AnalysisOptions, optional

    Returns
    -------
    PorosityJump
    """
    options = options or AnalysisOptions()
    none = PorosityJump(None, None, None, None, 0)
    if not fit.found or fit.velocity <= 0:
        return none
    dz = float(np.median(np.diff(z))) if z.size > 1 else 0.0
    span = (time >= t_start) & (time <= t_stop)
    top = float(np.nanmin(surface[span])) if span.any() else math.nan
    band = (z >= fit.z_start + dz) & (z <= fit.z_end - dz) & (z <= top - 1.5 * dz)
    if not band.any():
        return none
    zb = z[band]
    phi = porosity[:, band]
    crossing = fit.crossing_time(zb)
    margin = max(0.5 * options.time_window, dz / fit.velocity)
    t = time[:, None]
    before = span[:, None] & (t <= crossing[None, :] - margin) & np.isfinite(phi)
    after = span[:, None] & (t >= crossing[None, :] + margin) & np.isfinite(phi)
    nb, na = before.sum(axis=0), after.sum(axis=0)
    use = (nb >= 3) & (na >= 3)
    if not use.any():
        return none
    with np.errstate(invalid="ignore", divide="ignore"):
        phi_before = np.where(before, phi, 0.0).sum(axis=0) / nb
        phi_after = np.where(after, phi, 0.0).sum(axis=0) / na
    diff = (phi_before - phi_after)[use]
    k = int(use.sum())
    error = float(np.std(diff, ddof=1) / math.sqrt(k)) if k > 1 else None
    return PorosityJump(
        phi0=float(phi_before[use].mean()),
        phi_c=float(phi_after[use].mean()),
        delta_phi=float(diff.mean()),
        delta_phi_error=error,
        n_layers=k,
    )


def initial_porosity(
    time: np.ndarray,
    z: np.ndarray,
    porosity: np.ndarray,
    surface: np.ndarray,
    t_start: float,
    options: AnalysisOptions | None = None,
) -> float | None:
    """Mean porosity of the layer interior over the first time window from `t_start`.

    The interior excludes the lowest sub-layer (wall grains) and the 1.5 sub-layers below
    the surface.

    Parameters
    ----------
    time, z, porosity, surface
        As in `porosity_jump`.
    t_start : float
    options : AnalysisOptions, optional

    Returns
    -------
    float or None
    """
    options = options or AnalysisOptions()
    dz = float(np.median(np.diff(z))) if z.size > 1 else 0.0
    span = (time >= t_start) & (time <= t_start + options.time_window)
    if not span.any():
        span = np.zeros(time.size, dtype=bool)
        span[np.argmin(np.abs(time - t_start))] = True
    rows = porosity[span]
    top = surface[span][:, None]
    inner = (z[None, :] > z[0] + 0.5 * dz) & (z[None, :] <= top - 1.5 * dz) & np.isfinite(rows)
    if not inner.any():
        return None
    return float(rows[inner].mean())
