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


# Δφ and Δφ_balance may differ by this fraction before `analyze` flags them (the scene A
# validity target: Δφ within 25 % of mass balance)
BALANCE_TOLERANCE = 0.25


@dataclass(frozen=True)
class PorosityJump:
    """Porosity of the sub-layers the front swept: initial (φ0) and final at rest (φc).

    `status` is `ok` when Δφ was measured with an error below its value, `unmeasurable`
    when its error reaches its value, fewer than three sub-layers qualify (too few for an
    error) or none does, and `no_front` without a front.
    """

    phi0: float | None
    phi_c: float | None
    delta_phi: float | None
    delta_phi_error: float | None
    n_layers: int
    status: str = "no_front"

    @property
    def measured(self) -> bool:
        """True when Δφ is larger than its error."""
        return self.status == "ok"


def porosity_jump(
    time: np.ndarray,
    z: np.ndarray,
    porosity: np.ndarray,
    surface: np.ndarray,
    fit: FrontFit,
    t_start: float,
    t_stop: float,
    options: AnalysisOptions | None = None,
    settling: np.ndarray | None = None,
    front: np.ndarray | None = None,
) -> PorosityJump:
    """φ0, φc and Δφ per swept sub-layer: its porosity before the front, and at rest after.

    The swept sub-layers are those whose centre lies between the fitted front's start z0
    (or, with `front`, the lowest height the front reached in the event before t_f, less
    half a sub-layer) and its end z_front_end, and 1.5 sub-layers below the lowest surface.
    For each, φ0 is its porosity at the event start `t_start`, before the front reaches it:
    the value at `t_start` of a straight line through the samples of the first time window
    (compaction may already be under way). φc is its mean porosity over the last time
    window of the event's span (up to `t_stop`, the next event or the end of the record),
    when the sub-layer is at rest: the front passed it at least one window earlier and, if
    `settling` is given, its smoothed normalised settling velocity over that window is below
    half the front threshold. A sub-layer the front reaches within the first window has no
    "before" and is left out. Initial against final counts the compaction that happens ahead
    of a thick front and the relaxation behind it, which windows next to the front's
    crossing miss. Δφ is the mean per-sub-layer difference φ0 − φc, φ0 and φc the means, and
    `delta_phi_error` the standard error of the mean difference over sub-layers (they
    compact unequally, and that scatter dominates the error). Comparing each sub-layer with
    itself cancels the depth structure of the packing.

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
    settling : ndarray, shape (nt, nz), optional
        Smoothed normalised settling velocity (`smoothed_settling`), for the rest check.
    front : ndarray, shape (nt,), optional
        Front trajectory (`front_trajectory`): the band starts at the lowest height it
        reached in the event before t_f, where the front was born, rather than at z0.

    Returns
    -------
    PorosityJump
    """
    options = options or AnalysisOptions()
    none = PorosityJump(None, None, None, None, 0)
    if not fit.found or fit.velocity <= 0:
        return none
    w = options.time_window
    dz = float(np.median(np.diff(z))) if z.size > 1 else 0.0
    span = (time >= t_start) & (time <= t_stop)
    top = float(np.nanmin(surface[span])) if span.any() else math.nan
    bottom = fit.z_start
    if front is not None:
        seen = span & (time <= fit.t_f) & np.isfinite(front)
        if seen.any():  # the front is born below where its steady rise starts
            bottom = min(bottom, float(np.min(front[seen])) - 0.5 * dz)
    band = (z >= bottom) & (z <= fit.z_end) & (z <= top - 1.5 * dz)
    crossing = fit.crossing_time(z)
    first = span & (time <= t_start + w)
    last = span & (time >= t_stop - w)
    band &= (crossing >= t_start + w) & (crossing <= t_stop - 2 * w)
    if settling is not None and last.any():
        with np.errstate(invalid="ignore"):
            moving = np.nanmean(settling[last], axis=0)
        band &= ~(moving >= 0.5 * options.threshold)
    nothing = PorosityJump(None, None, None, None, 0, "unmeasurable")
    if not band.any() or first.sum() < 1 or last.sum() < 1:
        return nothing
    with np.errstate(invalid="ignore"):
        phi_before = _value_at_start(time[first] - t_start, porosity[first][:, band])
        phi_after = np.nanmean(porosity[last][:, band], axis=0)
    use = np.isfinite(phi_before) & np.isfinite(phi_after)
    if not use.any():
        return nothing
    diff = (phi_before - phi_after)[use]
    k = int(use.sum())
    delta = float(diff.mean())
    error = float(np.std(diff, ddof=1) / math.sqrt(k)) if k >= 3 else None
    measured = error is not None and delta > 0 and error < delta
    return PorosityJump(
        phi0=float(phi_before[use].mean()),
        phi_c=float(phi_after[use].mean()),
        delta_phi=delta,
        delta_phi_error=error,
        n_layers=k,
        status="ok" if measured else "unmeasurable",
    )


def _value_at_start(tau: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Per column, the least-squares line through (tau, values) at tau = 0 (the column mean
    when there are fewer than three finite samples or tau does not vary)."""
    ok = np.isfinite(values)
    n = ok.sum(axis=0)
    tt = np.where(ok, tau[:, None], 0.0)
    vv = np.where(ok, values, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        tm = tt.sum(axis=0) / n
        vm = vv.sum(axis=0) / n
        dt = np.where(ok, tau[:, None] - tm, 0.0)
        stt = (dt * dt).sum(axis=0)
        slope = (dt * (vv - vm)).sum(axis=0) / stt
        line = vm - slope * tm
    return np.where((n >= 3) & (stt > 0), line, vm)


def balance_delta_phi(
    time: np.ndarray, settlement: np.ndarray, fit: FrontFit, phi0: float | None
) -> float | None:
    """Δφ that mass balance requires from the settlement and the front over [t_i, t_f].

    A front rising at u_front leaves the grains below it at rest with porosity φc while
    those above settle at u_s with porosity φ0; solid volume crossing the front per unit
    time and area is the same on both sides, (1 − φ0)(u_front + u_s) = (1 − φc) u_front,
    so (φ0 − φc) u_front = (1 − φ0) u_s. Over [t_i, t_f] the surface settles by
    s = u_s (t_f − t_i) and the front rises by R = u_front (t_f − t_i), hence

        Δφ_balance = (1 − φ0) s / R   (= (1 − φc) s / (R + s), the same number).

    Parameters
    ----------
    time, settlement : ndarray, shape (nt,)
        The record's settlement (m, positive down).
    fit : FrontFit
    phi0 : float or None
        Porosity above the front.

    Returns
    -------
    float or None
        None without a front, φ0 or finite settlement samples.
    """
    ok = np.isfinite(settlement)
    if not fit.found or phi0 is None or fit.velocity <= 0 or ok.sum() < 2:
        return None
    s = np.interp([fit.t_i, fit.t_f], time[ok], settlement[ok])
    rise = fit.velocity * (fit.t_f - fit.t_i)
    if not rise > 0:
        return None
    return float((1.0 - phi0) * (s[1] - s[0]) / rise)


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
