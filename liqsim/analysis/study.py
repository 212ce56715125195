"""Per-case numbers of a parameter study: compaction, shear transmission, initial rate, drainage.

What the scene A reproduction (scripts/reproduce_scene_a.py, docs/reproduction/scene_a.md)
measures on each result file, as functions of a `Record` or of plain arrays, so that each can
be checked on synthetic input. The definitions follow Ben-Zeev et al. 2020 (docs/physics.md
§5): relative compaction Δ⟨φ⟩/φ0 after the shaking, the ratio of the upper layer's
horizontal oscillation to the wall's, the dpp compaction rate at the start, and Darcy's
drained relation u_sz = (κ0/η) ∂P'/∂z (docs/physics.md §4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from liqsim.analysis.compaction import settlement_break
from liqsim.analysis.indicators import pressure_ratio, shear_wave_ratio
from liqsim.analysis.interior import (
    SURFACE_SUBLAYERS,
    interior_mask,
    interior_porosity,
    surface_sublayer,
)
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import Record
from liqsim.analysis.smoothing import time_mean


def seed_stats(
    values: list[float | None], missing: float | None = None
) -> tuple[float | None, float | None, int]:
    """Mean, sample standard deviation (ddof 1) and count of the finite values among seeds.

    None and non-finite entries (a run without a front, a failed case) are left out. Where
    a statistic is undefined (no value; the spread of a single value) it is ``missing``:
    None for tables that print "—", ``math.nan`` for arithmetic that propagates it.
    """
    v = [float(x) for x in values if x is not None and math.isfinite(x)]
    if not v:
        return missing, missing, 0
    std = float(np.std(v, ddof=1)) if len(v) > 1 else missing
    return float(np.mean(v)), std, len(v)


def passage_velocity(
    time: np.ndarray,
    z_front: np.ndarray,
    h0: float,
    lower: float = 0.2,
    upper: float = 0.6,
) -> float | None:
    """Mean speed of the front across the lower middle of the layer (m/s), or None.

    (upper − lower) h0 over the time from the front's last crossing of ``lower`` · h0 to its
    first arrival at ``upper`` · h0 (NaN samples, where no front is detected, count as below
    both). A measure of the whole passage that does not depend on where a straight-line fit
    starts and ends, for a front that accelerates or slows on its way up (the analysis'
    `front_velocity` is the slope of its longest steady stretch, docs/analysis.md §2).
    The default levels stay clear of the wall, where the front is born, and of the upper
    third, where the smoothed detection loses a front that nears the settling surface.
    """
    t = np.asarray(time, dtype=float)
    z = np.asarray(z_front, dtype=float)
    above_hi = np.nonzero(np.isfinite(z) & (z >= upper * h0))[0]
    if above_hi.size == 0:
        return None
    k_hi = int(above_hi[0])
    below_lo = np.nonzero(~(z[:k_hi] >= lower * h0))[0]  # NaN counts as below
    if below_lo.size == 0:
        return None
    k_lo = int(below_lo[-1]) + 1  # first sample of the final crossing
    if k_lo >= k_hi:
        return None
    return (upper - lower) * h0 / float(t[k_hi] - t[k_lo])


@dataclass(frozen=True)
class SettlementBudget:
    """Where an event's settlement happened relative to its fitted front (fractions of it).

    ``before``: from the event start to t_i; ``during``: over the fitted rise [t_i, t_f];
    ``after``: from t_f to the end of the event's span. ``rate_during`` is the mean
    settlement rate over [t_i, t_f] (m/s).
    """

    before: float
    during: float
    after: float
    rate_during: float


def settlement_budget(
    time: np.ndarray,
    settlement: np.ndarray,
    t_start: float,
    t_i: float,
    t_f: float,
    t_stop: float,
) -> SettlementBudget | None:
    """Split an event's settlement at the fitted front's t_i and t_f; None without any.

    The drained front theory (docs/physics.md §4) puts all of it in [t_i, t_f]: the grains
    above a sharp front settle at u_szC, those below rest. With that budget, the fitted
    front's ratio to the theory factors exactly as

        u_front / u_theory = (Δφ / Δφ_balance) · (rate_during / u_szC),

    u_theory = (1 − φ0) u_szC / Δφ and Δφ_balance = (1 − φ0) · settlement / rise over
    [t_i, t_f] (docs/analysis.md §3): a Δφ measured from the initial to the final porosity
    also counts what settled before t_i and after t_f, the balance does not.

    Parameters
    ----------
    time, settlement : ndarray, shape (nt,)
        Sample times (s) and the surface's settlement (m, positive down) since the start.
    t_start, t_i, t_f, t_stop : float
        The event's start, the fitted front's start and end, and the end of the event's span
        (s), in increasing order.
    """
    t = np.asarray(time, dtype=float)
    s = np.asarray(settlement, dtype=float)
    ok = np.isfinite(t) & np.isfinite(s)  # as the balance reads it (compaction.py)
    if ok.sum() < 2 or not t_start <= t_i < t_f <= t_stop:
        return None
    at = np.interp([t_start, t_i, t_f, t_stop], t[ok], s[ok])
    total = float(at[3] - at[0])
    if not math.isfinite(total) or total <= 0.0:
        return None
    before, during, after = (float(b - a) / total for a, b in zip(at[:-1], at[1:], strict=True))
    return SettlementBudget(before, during, after, float(at[2] - at[1]) / (t_f - t_i))


def compaction_series(record: Record) -> np.ndarray:
    """Δ⟨φ⟩(t) of the whole layer from the settlement s(t), conserving the solid volume.

    The layer of height H0 and mean porosity ⟨φ⟩0 holds the solid (1 − ⟨φ⟩0) H0 per unit
    area; at height H0 − s the same solid gives ⟨φ⟩ = 1 − (1 − ⟨φ⟩0) H0/(H0 − s), so

        Δ⟨φ⟩ = ⟨φ⟩0 − ⟨φ⟩ = (1 − ⟨φ⟩0) s / (H0 − s).

    ⟨φ⟩0 is the file's `mean_porosity` at the first sample and H0 its surface height.

    Parameters
    ----------
    record : Record

    Returns
    -------
    ndarray, shape (nt,)
        Δ⟨φ⟩ at every sample (positive: compaction).
    """
    h0 = float(record.surface_height[0])
    mean0 = float(record.mean_porosity[0])
    s = record.settlement
    with np.errstate(invalid="ignore", divide="ignore"):
        return (1.0 - mean0) * s / (h0 - s)


@dataclass(frozen=True)
class Compaction:
    """Relative compaction of a layer after shaking (`relative_compaction`)."""

    phi0: float | None  # interior mean porosity at the start
    delta_phi: float | None  # whole layer, from the settlement (mass balance)
    delta_phi_field: float | None  # interior sub-layers, from the porosity field
    settlement: float | None  # time-mean settlement over the window (m)

    @property
    def relative(self) -> float | None:
        """Δ⟨φ⟩/φ0 from the mass balance."""
        if self.phi0 is None or self.delta_phi is None:
            return None
        return self.delta_phi / self.phi0

    @property
    def relative_field(self) -> float | None:
        """Δφ/φ0 of the interior from the porosity field."""
        if self.phi0 is None or self.delta_phi_field is None:
            return None
        return self.delta_phi_field / self.phi0


def relative_compaction(
    record: Record, t_end: float, window: float = 0.25, **kw: int
) -> Compaction:
    """Δ⟨φ⟩/φ0 at the end of shaking: mass balance, and the porosity field beside it.

    Parameters
    ----------
    record : Record
    t_end : float
        End of the shaking (s); the numbers are time means over [t_end − window, t_end].
    window : float
        Averaging window (s).
    **kw
        `wall` and `top`, the sub-layers left out of the interior (`interior_mask`).

    Returns
    -------
    Compaction
        φ0 is the interior mean porosity of the first sample; Δ⟨φ⟩ the time mean of
        `compaction_series` over the window; Δφ_field the interior sub-layers' mean
        porosity at the start minus their time-mean porosity over the window (sub-layers
        that are interior both at the start and at the window's end).
    """
    t = record.time
    rows = (t >= t_end - window) & (t <= t_end)
    if not rows.any():
        return Compaction(interior_porosity(record, 0, **kw), None, None, None)
    phi0 = interior_porosity(record, 0, **kw)
    series = compaction_series(record)[rows]
    series = series[np.isfinite(series)]
    delta = float(series.mean()) if series.size else None
    s = record.settlement[rows]
    s = s[np.isfinite(s)]
    last = int(np.flatnonzero(rows)[-1])
    mask = interior_mask(record.z, float(record.surface_height[0]), **kw)
    mask &= interior_mask(record.z, float(record.surface_height[last]), **kw)
    field = None
    if mask.any():
        before = record.porosity[0][mask]
        after = np.nanmean(record.porosity[rows][:, mask], axis=0)
        diff = (before - after)[np.isfinite(before) & np.isfinite(after)]
        field = float(diff.mean()) if diff.size else None
    return Compaction(phi0, delta, field, float(s.mean()) if s.size else None)


def upper_layer_region(
    record: Record,
    t_start: float,
    t_end: float,
    fraction: float = 0.25,
    top: int = SURFACE_SUBLAYERS,
) -> np.ndarray:
    """(nt, nz) mask: the top `fraction` of the layer below the `top` surface sub-layers.

    Samples in [t_start, t_end]; in each, the sub-layers whose centre is at least
    (1 − fraction) of the current surface height and that lie below the `top` sub-layers at
    the surface. If none qualifies, the highest sub-layer below those `top` is used.

    Parameters
    ----------
    record : Record
    t_start, t_end : float
        Time span (s).
    fraction : float
        Upper fraction of the layer height.
    top : int
        Sub-layers left out at the surface.

    Returns
    -------
    ndarray of bool, shape (nt, nz)
    """
    t = record.time[:, None]
    z = record.z[None, :]
    k = np.arange(record.z.size)[None, :]
    highest = surface_sublayer(record.z, record.surface_height)[:, None] - top
    mask = (z >= (1.0 - fraction) * record.surface_height[:, None]) & (k <= highest)
    mask |= (k == highest) & ~mask.any(axis=1, keepdims=True)
    return mask & (t >= t_start) & (t <= t_end)


def transmission_ratio(
    record: Record,
    t_end: float,
    window: float = 1.0,
    fraction: float = 0.25,
    options: AnalysisOptions | None = None,
) -> float | None:
    """RMS horizontal-velocity oscillation of the upper layer over the wall's.

    Over the last `window` seconds of shaking, in `upper_layer_region`; both signals are
    high-passed over one analysis time window (`indicators.shear_wave_ratio`). ≈ 1: the
    layer moves with the wall; ≪ 1: shear is not transmitted upward.

    Parameters
    ----------
    record : Record
    t_end : float
        End of the shaking (s).
    window : float
        Length (s) of the span that ends at `t_end`.
    fraction : float
        Upper fraction of the layer (`upper_layer_region`).
    options : AnalysisOptions, optional
        Its `time_window` sets the high-pass.

    Returns
    -------
    float or None
        None when the region or the wall's oscillation is empty.
    """
    options = options or AnalysisOptions()
    region = upper_layer_region(record, t_end - window, t_end, fraction)
    return shear_wave_ratio(record, region, options)


# the column rate's span: the first 3 s of shaking, the threshold study's whole shaking
COLUMN_SPAN = 3.0


def transmission_profile(
    record: Record, t_end: float, window: float = 1.0, options: AnalysisOptions | None = None
) -> np.ndarray:
    """`transmission_ratio` sub-layer by sub-layer: one value per sub-layer (NaN above the
    surface or where undefined), over the last `window` seconds of shaking.

    Where along the height the wall's horizontal oscillation is lost: ≈ 1 in the lowest
    sub-layer means the layer does not slip on the wall, and a fall higher up locates the
    yielding inside the layer.
    """
    options = options or AnalysisOptions()
    rows = (record.time >= t_end - window) & (record.time <= t_end)
    out = np.full(record.z.size, np.nan)
    if not rows.any():
        return out
    top = np.nanmin(record.surface_height[rows])
    for j in range(record.z.size):
        if record.z[j] + 0.5 * record.dz > top:  # the sub-layer reaches above the surface
            continue
        region = np.zeros((record.time.size, record.z.size), dtype=bool)
        region[rows, j] = True
        value = shear_wave_ratio(record, region, options)
        out[j] = np.nan if value is None else value
    return out


def column_rate_ratio(
    time: np.ndarray, settlement: np.ndarray, t_start: float, t_end: float, u_terminal: float,
    skip: float = 0.1, span: float | None = COLUMN_SPAN,
) -> float | None:  # fmt: skip
    """A column's mean settlement rate over [t_start + skip, t_b], in units of u_szC.

    t_b is the shaking's end `t_end` or, when `span` is given, t_start + span if that is
    earlier (by default the first 3 s, so that shakings of different lengths compare). The
    settlement gained over the window (interpolated at its ends, as `settlement_budget`
    reads it) over the window's length, divided by u_terminal = u_szC; the first `skip`
    seconds hold the start-up transient. What the ratio says in dpp and in hpp:
    docs/packing.md ("What a liquefying layer needs"). None when the samples do not cover
    the window, with fewer than two finite samples, or without a finite u_terminal > 0.
    """
    t = np.asarray(time, dtype=float)
    s = np.asarray(settlement, dtype=float)
    ok = np.isfinite(t) & np.isfinite(s)
    t_a = t_start + skip
    if span is not None:
        t_end = min(t_end, t_start + span)
    if ok.sum() < 2 or not t_a < t_end or not (math.isfinite(u_terminal) and u_terminal > 0.0):
        return None
    if t[ok].min() > t_a or t[ok].max() < t_end:  # no extrapolation
        return None
    s_a, s_b = np.interp([t_a, t_end], t[ok], s[ok])
    return float(s_b - s_a) / (t_end - t_a) / u_terminal


@dataclass(frozen=True)
class InitialRate:
    """Settlement rate at the start of compaction (m/s) and how it was measured."""

    rate: float | None
    t_from: float | None  # where the fit starts: the onset of compaction
    t_e: float | None  # the break of the two-segment fit; None: no break in the span
    method: str  # `two-segment fit` or `linear fit` (no break within the shaking)


def initial_rate(
    record: Record,
    t_start: float,
    t_end: float,
    options: AnalysisOptions | None = None,
    onset_window: float = 1.0,
    min_segment: float = 0.5,
) -> InitialRate:
    """Settlement slope over the initial linear part of the compaction in [t_start, t_end].

    A layer often dilates over the first cycles (the surface rises) before it compacts;
    compaction starts at the lowest settlement within `onset_window` seconds of t_start.
    From there, the analysis' two-segment settlement fit (`compaction.settlement_break`),
    with each segment at least `min_segment` seconds long (a rebound over a few cycles is
    not the linear part), gives the rate before the break t_e where compaction slows; when
    compaction does not slow within the span (no break), the span is linear and its
    least-squares slope is the rate.

    Parameters
    ----------
    record : Record
    t_start, t_end : float
        The shaking (s).
    options : AnalysisOptions, optional
        The settlement fit's `min_points` and `settlement_drop`.
    onset_window : float
        Where (s after t_start) the onset of compaction is looked for.
    min_segment : float
        Shortest segment (s) of the two-segment fit.

    Returns
    -------
    InitialRate
        Rate in m/s (positive: the surface goes down).
    """
    options = options or AnalysisOptions()
    t, s = record.time, record.settlement
    early = (t >= t_start) & (t <= t_start + onset_window) & np.isfinite(s)
    if not early.any():
        return InitialRate(None, None, None, "linear fit")
    t_from = float(t[early][int(np.argmin(s[early]))])
    dt = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    points = max(options.min_points, math.ceil(min_segment / dt))
    fit = settlement_break(t, s, t_from, t_end, replace(options, min_points=points))
    if fit.t_e is not None and fit.rate is not None:
        return InitialRate(fit.rate, t_from, fit.t_e, "two-segment fit")
    use = (t >= t_from) & (t <= t_end) & np.isfinite(s)
    if use.sum() < 2:
        return InitialRate(None, t_from, None, "linear fit")
    slope = float(np.polyfit(t[use], s[use], 1)[0])
    return InitialRate(slope, t_from, None, "linear fit")


def midlayer_index(record: Record) -> int:
    """The sub-layer whose centre is nearest half the initial surface height (mid-depth)."""
    return int(np.argmin(np.abs(record.z - 0.5 * float(record.surface_height[0]))))


def midlayer_pressure_ratio(
    record: Record, t_start: float, t_end: float, options: AnalysisOptions | None = None
) -> float | None:
    """Largest smoothed P'/σ0 (`indicators.pressure_ratio`) at mid-depth during the shaking.

    Mid-depth is the sub-layer whose centre is nearest half the initial surface height;
    None where P' is not computed (hpp, dry) or the ratio is guarded there.

    Parameters
    ----------
    record : Record
    t_start, t_end : float
        The shaking (s).
    options : AnalysisOptions, optional
        Its `time_window` smooths P'/σ0.

    Returns
    -------
    float or None
    """
    if not record.pressure_available:
        return None
    options = options or AnalysisOptions()
    ratio = pressure_ratio(record, options)
    j = midlayer_index(record)
    rows = (record.time >= t_start) & (record.time <= t_end)
    values = ratio[rows, j]
    values = values[np.isfinite(values)]
    return float(values.max()) if values.size else None


@dataclass(frozen=True)
class DrainedRelation:
    """Measured against predicted settling velocity, point by point, and their slope."""

    predicted: np.ndarray  # (κ0/η) ∂P'/∂z, smoothed (m/s)
    measured: np.ndarray  # u_sz, smoothed (m/s)
    slope: float | None  # least-squares slope through the origin


def drained_relation(
    time: np.ndarray,
    z: np.ndarray,
    surface: np.ndarray,
    u_sz: np.ndarray,
    predicted: np.ndarray,
    t_start: float,
    t_end: float,
    window: float = 0.3,
) -> DrainedRelation:
    """Darcy's drained relation u_sz = (κ0/η) ∂P'/∂z (docs/physics.md §4), tested point-wise.

    Both fields are centred running means over `window` seconds (the papers' smoothing);
    used are the samples in [t_start, t_end] and the sub-layers above the lowest one (wall
    grains) whose top lies below the current surface.

    Parameters
    ----------
    time : ndarray, shape (nt,)
    z : ndarray, shape (nz,)
    surface : ndarray, shape (nt,)
    u_sz, predicted : ndarray, shape (nt, nz)
        Measured vertical grain velocity and (κ0/η) ∂P'/∂z.
    t_start, t_end : float
    window : float

    Returns
    -------
    DrainedRelation
    """
    dz = float(np.median(np.diff(z))) if z.size > 1 else 0.0
    u = time_mean(u_sz, time, window, causal=False)
    p = time_mean(predicted, time, window, causal=False)
    inside = (z[None, :] > z[0]) & (z[None, :] + 0.5 * dz < surface[:, None])
    inside &= ((time >= t_start) & (time <= t_end))[:, None]
    inside &= np.isfinite(u) & np.isfinite(p)
    u, p = u[inside], p[inside]
    denom = float(np.sum(p * p))
    slope = float(np.sum(u * p) / denom) if denom > 0 else None
    if slope is not None and not math.isfinite(slope):
        slope = None
    return DrainedRelation(p, u, slope)
