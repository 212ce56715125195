"""Liquefaction indicators (pressure ratio, settling, shear-wave attenuation) and the verdict."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from liqsim.analysis.front import FrontFit
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import Record
from liqsim.analysis.smoothing import high_pass, time_mean

CLASSES = ("not", "partial", "liquefied")


def stress_guard(record: Record, options: AnalysisOptions) -> np.ndarray:
    """(nt, nz) mask of sub-layers where a ratio to sigma0 is meaningful.

    sigma0 must be positive and at least `sigma0_min_fraction` of its maximum (sigma0 -> 0 at
    the surface, where noise over sigma0 blows up), and the sub-layer must lie one sub-layer
    below the current surface.
    """
    s0 = record.sigma0
    s_max = float(np.nanmax(s0)) if np.isfinite(s0).any() else 0.0
    deep = np.isfinite(s0) & (s0 > 0) & (s0 >= options.sigma0_min_fraction * s_max)
    below_top = record.z[None, :] <= record.surface_height[:, None] - record.dz
    return deep[None, :] & below_top


def pressure_ratio(record: Record, options: AnalysisOptions) -> np.ndarray:
    """Time-smoothed P'/sigma0 on (time, z), NaN where `stress_guard` excludes it."""
    p = time_mean(record.pressure, record.time, options.time_window, causal=False)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = p / record.sigma0[None, :]
    return np.where(stress_guard(record, options), ratio, np.nan)


def _stress_reference(record: Record, options: AnalysisOptions) -> np.ndarray:
    """Contact-stress reference: sigma0, or the full (unbuoyed) weight in a dry run if the
    initial contact stress matches that better."""
    s0 = record.sigma0
    if record.mode != "dry" or record.normal_stress is None:
        return s0
    rho_s, rho_f = record.grain_density, record.fluid_density
    dry = s0 * rho_s / (rho_s - rho_f) if rho_s > rho_f else s0
    first = record.time <= record.time[0] + options.time_window
    measured = np.nanmean(record.normal_stress[first], axis=0)
    use = (s0 > 0) & (measured > 0)
    if not use.any():
        return s0
    miss_wet = np.nanmedian(np.abs(np.log(measured[use] / s0[use])))
    miss_dry = np.nanmedian(np.abs(np.log(measured[use] / dry[use])))
    return dry if miss_dry < miss_wet else s0


def stress_loss(record: Record, options: AnalysisOptions) -> np.ndarray | None:
    """Time-smoothed 1 - sigma'_contact/sigma0 on (time, z) from `normal_stress`, or None.

    The loss of effective (contact) stress is what P' -> sigma0 means for the grains; it is
    the pressure indicator's stand-in in hpp and dry runs, whose P' is zero.
    """
    if record.normal_stress is None:
        return None
    ref = _stress_reference(record, options)
    s = time_mean(record.normal_stress, record.time, options.time_window, causal=False)
    with np.errstate(invalid="ignore", divide="ignore"):
        loss = 1.0 - s / ref[None, :]
    return np.where(stress_guard(record, options), loss, np.nan)


def upper_region(
    record: Record, fit: FrontFit, t_start: float, t_end: float, options: AnalysisOptions
) -> np.ndarray:
    """(nt, nz) mask of the layer above the front, where liquefied grains should be.

    With a front: t_i <= t <= t_f, heights more than half a depth window above the fitted
    front and one sub-layer below the surface. Without one (or if that is empty): the upper
    half of the layer, one sub-layer below the surface, over the event after its first
    time window.
    """
    z = record.z[None, :]
    top = record.surface_height[:, None] - record.dz
    t = record.time[:, None]
    if fit.found:
        line = fit.line_clipped(record.time)[:, None]
        mask = (t >= fit.t_i) & (t <= fit.t_f) & (z > line + 0.5 * options.depth_window)
        mask &= z <= top
        if mask.any():
            return mask
    start = min(t_start + options.time_window, 0.5 * (t_start + t_end))
    mask = (t >= start) & (t <= t_end) & (z >= 0.5 * record.surface_height[:, None])
    return mask & (z <= top)


def settling_velocity(record: Record, region: np.ndarray) -> float | None:
    """Mean settling velocity -u_sz (m/s) over `region`."""
    values = -record.u_sz[region]
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else None


def shear_wave_ratio(record: Record, region: np.ndarray, options: AnalysisOptions) -> float | None:
    """RMS horizontal-velocity oscillation in `region` over the wall's in the same samples.

    Both signals are high-passed (minus their centred moving mean over one time window) so a
    drift does not count as a transmitted wave. ~1: the layer moves with the wall; << 1:
    shear waves are not transmitted (liquefied).
    """
    rows = region.any(axis=1)
    if not rows.any():
        return None
    u = high_pass(record.u_sx, record.time, options.time_window)[region]
    wall = high_pass(record.wall_u, record.time, options.time_window)[rows]
    u, wall = u[np.isfinite(u)], wall[np.isfinite(wall)]
    if not u.size or not wall.size:
        return None
    wall_rms = math.sqrt(float(np.mean(wall**2)))
    if wall_rms <= 0:
        return None
    return math.sqrt(float(np.mean(u**2))) / wall_rms


def window_max(
    field: np.ndarray | None, time: np.ndarray, t_start: float, t_end: float
) -> float | None:
    """Largest finite value of a (time, z) field between t_start and t_end."""
    if field is None:
        return None
    rows = (time >= t_start) & (time <= t_end)
    values = field[rows]
    values = values[np.isfinite(values)]
    return float(values.max()) if values.size else None


def classify(
    front_found: bool,
    pressure_ratio_max: float | None,
    stress_loss_max: float | None,
    settling_ratio: float | None,
    shear_ratio: float | None,
    pressure_available: bool,
    options: AnalysisOptions,
) -> dict[str, Any]:
    """Liquefied / partial / not from the indicators (rule in docs/analysis.md).

    Indicators (None = not available): `front` (a steadily rising front was measured),
    `pressure` (max P'/sigma0 >= pressure_ratio_min; where P' is zero - hpp, dry - it is
    replaced by `contact_stress`: max contact-stress loss >= stress_loss_min, if the file
    has `normal_stress`), `settling` (measured settling velocity / u_terminal within
    [settling_ratio_min, settling_ratio_max]) and `shear_waves` (shear-wave ratio <=
    shear_ratio_max). `liquefied`: at least three indicators available and all pass;
    `not`: none passes; `partial` otherwise.

    Returns
    -------
    dict
        `classification`, `liquefied`, and `indicators`: name -> pass (bool or None).
    """
    checks: dict[str, bool | None] = {"front": bool(front_found)}
    if pressure_available:
        checks["pressure"] = (
            None if pressure_ratio_max is None else pressure_ratio_max >= options.pressure_ratio_min
        )
    else:
        checks["contact_stress"] = (
            None if stress_loss_max is None else stress_loss_max >= options.stress_loss_min
        )
    checks["settling"] = (
        None
        if settling_ratio is None
        else options.settling_ratio_min <= settling_ratio <= options.settling_ratio_max
    )
    checks["shear_waves"] = None if shear_ratio is None else shear_ratio <= options.shear_ratio_max
    available = [v for v in checks.values() if v is not None]
    passed = sum(bool(v) for v in available)
    if len(available) >= 3 and passed == len(available):
        label = "liquefied"
    elif passed == 0:
        label = "not"
    else:
        label = "partial"
    return {
        "classification": label,
        "liquefied": label == "liquefied",
        "indicators": checks,
        "indicators_passed": passed,
        "indicators_available": len(available),
    }
