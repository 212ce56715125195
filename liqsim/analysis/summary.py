"""`liqsim analyze`: every event's front, compaction and indicators, and the JSON summary."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import xarray as xr

from liqsim.analysis.compaction import (
    BALANCE_TOLERANCE,
    PorosityJump,
    balance_delta_phi,
    initial_porosity,
    porosity_jump,
    settlement_break,
)
from liqsim.analysis.front import (
    FrontFit,
    fit_front,
    front_height,
    front_trajectory,
    smoothed_settling,
)
from liqsim.analysis.indicators import (
    classify,
    pressure_ratio,
    settling_velocity,
    shear_wave_ratio,
    stress_loss,
    upper_region,
    window_max,
)
from liqsim.analysis.options import AnalysisOptions
from liqsim.analysis.record import record_from_dataset
from liqsim.analysis.results import Analysis, EventAnalysis
from liqsim.analysis.shaking import (
    ScheduleEvent,
    parse_schedule,
    resolve_timeline,
    shaking_measures,
)
from liqsim.analysis.theory import (
    front_velocity_theory,
    front_velocity_theory_error,
    pressure_profiles,
    profile_times,
)
from liqsim.errors import LiqsimError


def _value_at(time: np.ndarray, series: np.ndarray, t: float) -> float:
    ok = np.isfinite(series)
    if not ok.any():
        return math.nan
    return float(np.interp(t, time[ok], series[ok]))


def _ratio(a: float | None, b: float | None) -> float | None:
    if a is None or b is None or b == 0:
        return None
    return a / b


def _stall_height(
    time: np.ndarray, height: np.ndarray, fit: FrontFit, t_end: float, window: float
) -> float | None:
    """Where the front stood when the event ended; None if it was gone by then (it reached
    the surface or never formed). The fitted line at the end if the fit reaches into the
    last two windows of the event, else the median detection over its last window."""
    near = (time >= t_end - window) & (time <= t_end) & np.isfinite(height)
    if not near.any():
        return None
    if fit.found and fit.t_f >= t_end - 2 * window:
        return float(fit.z_start + fit.velocity * (t_end - fit.t_i))
    return float(np.median(height[near]))


def _balance_check(jump: PorosityJump, expected: float | None) -> dict[str, Any]:
    """Measured Δφ beside the mass balance's, and whether they agree within 25%."""
    ratio = _ratio(jump.delta_phi, expected) if expected and expected > 0 else None
    consistent = None if ratio is None else abs(ratio - 1.0) <= BALANCE_TOLERANCE
    warning = None
    if consistent is False:
        warning = (
            f"delta_phi {jump.delta_phi:.4g} (porosity) and {expected:.4g} (mass balance: "
            f"settlement over front rise in [t_i, t_f]) differ by more than "
            f"{BALANCE_TOLERANCE:.0%}; the front velocity theory rests on the former"
        )
    return {
        "delta_phi_balance": expected,
        "delta_phi_balance_ratio": ratio,
        "delta_phi_consistent": consistent,
        "delta_phi_warning": warning,
    }


def _analyze_event(
    analysis: Analysis, ev: ScheduleEvent, t_stop: float, stress: np.ndarray | None
) -> EventAnalysis:
    rec, opt = analysis.record, analysis.options
    fit = fit_front(
        rec.time,
        analysis.front_height,
        rec.dz,
        opt,
        t_start=ev.start,
        t_end=ev.end,
        surface=rec.surface_height,
    )
    t_from = fit.t_i if fit.found else ev.start
    settle = settlement_break(rec.time, rec.settlement, t_from, t_stop, opt)
    jump = porosity_jump(
        rec.time,
        rec.z,
        rec.porosity,
        rec.surface_height,
        fit,
        ev.start,
        t_stop,
        opt,
        settling=analysis.settling,
        front=analysis.front_height,
    )
    phi0 = jump.phi0
    if phi0 is None:
        phi0 = initial_porosity(rec.time, rec.z, rec.porosity, rec.surface_height, ev.start, opt)
    region = upper_region(rec, fit, ev.start, ev.end, opt)
    u_settle = settling_velocity(rec, region)
    settle_ratio = _ratio(u_settle, rec.u_terminal)
    shear = shear_wave_ratio(rec, region, opt)
    p_max = window_max(analysis.pressure_ratio, rec.time, ev.start, ev.end)
    if not rec.pressure_available:
        p_max = None
    s_max = window_max(stress, rec.time, ev.start, ev.end)
    verdict = classify(fit.found, p_max, s_max, settle_ratio, shear, rec.pressure_available, opt)
    # the theory needs a Δφ larger than its error; an unmeasurable one gives no velocity
    if jump.measured:
        theory = front_velocity_theory(jump.phi0, jump.phi_c, rec.u_terminal)
    else:
        theory = None
    balance = _balance_check(jump, balance_delta_phi(rec.time, rec.settlement, fit, phi0))
    theory_err = front_velocity_theory_error(theory, jump.delta_phi, jump.delta_phi_error)
    t_e_theory = None
    if fit.found and fit.velocity > 0:
        top = _value_at(rec.time, rec.surface_height, t_stop)
        t_e_theory = fit.t_i + (top - fit.z_start) / fit.velocity
    s_start = _value_at(rec.time, rec.settlement, ev.start)
    s_stop = _value_at(rec.time, rec.settlement, t_stop)
    measures = shaking_measures(ev, rec.grain_density, rec.time, rec.wall_u)
    summary: dict[str, Any] = {
        "index": ev.index,
        "waveform": ev.waveform,
        "start": ev.start,
        "end": ev.end,
        "end_rule": ev.end_rule,
        "front_status": fit.status,
        "front_velocity": fit.velocity,
        "front_velocity_error": fit.velocity_error,
        "front_velocity_theory": theory,
        "front_velocity_theory_error": theory_err,
        "front_velocity_ratio": _ratio(fit.velocity, theory),
        "t_i": fit.t_i,
        "t_f": fit.t_f,
        "z0": fit.z_start,
        "z_front_end": fit.z_end,
        "front_fit_rms": fit.rms,
        "front_fit_r2": fit.r2,
        "front_noise": fit.noise,
        "stall_height": _stall_height(
            rec.time, analysis.front_height, fit, ev.end, opt.time_window
        ),
        "t_e": settle.t_e,
        "t_e_theory": t_e_theory,
        "settlement_rate": settle.rate,
        "settlement_rate_after": settle.rate_after,
        "settlement": s_stop - s_start,
        "phi0": phi0,
        "phi_c": jump.phi_c,
        "delta_phi": jump.delta_phi,
        "delta_phi_error": jump.delta_phi_error,
        "delta_phi_status": jump.status,
        **balance,
        "porosity_layers": jump.n_layers,
        "settling_velocity": u_settle,
        "settling_ratio": settle_ratio,
        "max_pressure_ratio": p_max,
        "max_stress_loss": s_max,
        "shear_wave_ratio": shear,
        **verdict,
        **measures,
    }
    return EventAnalysis(ev, t_stop, fit, settle, jump, region, summary)


# top-level keys taken from the primary event (docs/interfaces.md names first)
_PRIMARY_KEYS = (
    "classification",
    "liquefied",
    "front_velocity",
    "front_velocity_error",
    "front_velocity_theory",
    "front_velocity_theory_error",
    "front_velocity_ratio",
    "front_status",
    "t_i",
    "t_f",
    "t_e",
    "t_e_theory",
    "z0",
    "phi0",
    "phi_c",
    "delta_phi",
    "delta_phi_error",
    "delta_phi_status",
    "delta_phi_balance",
    "delta_phi_balance_ratio",
    "delta_phi_consistent",
    "delta_phi_warning",
    "settlement_rate",
    "settling_velocity",
    "settling_ratio",
    "max_pressure_ratio",
    "max_stress_loss",
    "shear_wave_ratio",
    "indicators",
    "indicators_passed",
    "indicators_available",
    "energy_density",
    "seismic_power",
    "pgv",
    "pga",
    "gamma",
    "amplitude",
    "frequency",
)


def analyze(ds: xr.Dataset, options: AnalysisOptions | None = None) -> Analysis:
    """Analyse a result dataset: fronts, compaction, indicators, theory, per event.

    Parameters
    ----------
    ds : xarray.Dataset
        A result file's root group (see docs/interfaces.md), e.g. from `xarray.open_dataset`.
    options : AnalysisOptions, optional
        Windows, thresholds and limits; the defaults follow the papers.

    Returns
    -------
    Analysis
        Arrays for figures and notebooks, and `summary` (the JSON summary as a dict, NaN
        already mapped to None).

    Raises
    ------
    LiqsimError
        The dataset breaks the result-file contract in a way the analysis cannot work around.
    """
    options = options or AnalysisOptions()
    if not isinstance(options, AnalysisOptions):
        raise LiqsimError(f"`options` must be an AnalysisOptions, got {type(options).__name__}.")
    rec = record_from_dataset(ds)
    online = front_height(rec.time, rec.z, rec.u_sz, rec.u_terminal, options)
    centred = front_trajectory(rec.time, rec.z, rec.u_sz, rec.u_terminal, options)
    schedule = resolve_timeline(
        parse_schedule(rec.config), rec.time, online, rec.layer_height, rec.wall_u
    )
    analysis = Analysis(
        record=rec,
        options=options,
        schedule=schedule,
        front_height=centred,
        front_height_online=online,
        settling=smoothed_settling(rec.time, rec.z, rec.u_sz, rec.u_terminal, options),
        pressure_ratio=pressure_ratio(rec, options),
    )
    stress = stress_loss(rec, options)
    shaking = [ev for ev in schedule if ev.is_shaking and ev.start < rec.time[-1]]
    for k, ev in enumerate(shaking):
        t_stop = shaking[k + 1].start if k + 1 < len(shaking) else float(rec.time[-1])
        analysis.events.append(_analyze_event(analysis, ev, t_stop, stress))
    found = [k for k, ev in enumerate(analysis.events) if ev.fit.found]
    if analysis.events:
        analysis.primary = found[0] if found else 0
    _summarise(analysis)
    return analysis


def _summarise(analysis: Analysis) -> None:
    rec, opt = analysis.record, analysis.options
    primary = analysis.events[analysis.primary] if analysis.primary is not None else None
    if primary is not None:
        ev = primary.event
        if opt.profile_times is not None:
            times = list(opt.profile_times)
        else:
            times = profile_times(primary.fit, ev.start, ev.end, opt.profile_fractions)
        analysis.profiles = pressure_profiles(rec, primary.fit, times, opt.time_window)
    summary: dict[str, Any] = {
        "liquefied": False,
        "classification": "not",
        **{k: None for k in _PRIMARY_KEYS if k not in ("liquefied", "classification")},
    }
    if primary is not None:
        summary.update({k: primary.summary.get(k) for k in _PRIMARY_KEYS})
    finite = rec.settlement[np.isfinite(rec.settlement)]
    summary.update(
        {
            "settlement": float(finite[-1]) if finite.size else None,
            "u_terminal": rec.u_terminal,
            "deborah": rec.deborah,
            "layer_height": rec.layer_height,
            "phi0_file": rec.phi0_file,
            "mode": rec.mode,
            "pressure_available": rec.pressure_available,
            "primary_event": primary.event.index if primary is not None else None,
            "strongest_event": _strongest(analysis.events),
            "n_fronts": sum(ev.fit.found for ev in analysis.events),
            "events": [ev.summary for ev in analysis.events],
            "schedule": [
                {
                    "index": ev.index,
                    "kind": ev.kind,
                    "start": ev.start,
                    "end": ev.end,
                    "end_rule": ev.end_rule,
                }
                for ev in analysis.schedule
            ],
            "pressure_profiles": analysis.profiles or None,
            "front_time_lag_online": 0.5 * opt.time_window,
            "options": opt.as_dict(),
            "liqsim_version": rec.version,
            "source_revision": rec.source_revision,
        }
    )
    analysis.summary = to_jsonable(summary)


def _strongest(events: list[EventAnalysis]) -> int | None:
    """Schedule index of the shaking event with the largest seismic power."""
    powers = [(ev.summary.get("seismic_power"), ev.event.index) for ev in events]
    powers = [(p, k) for p, k in powers if p is not None and math.isfinite(p)]
    return max(powers)[1] if powers else None


def to_jsonable(value: Any) -> Any:
    """Plain JSON types: NaN and inf become None, numpy scalars and arrays become Python.

    Parameters
    ----------
    value : Any

    Returns
    -------
    Any
    """
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        v = float(value)
        return v if math.isfinite(v) else None
    return value


def analyze_dataset(ds: xr.Dataset, options: AnalysisOptions | None = None) -> dict[str, Any]:
    """The JSON summary of a result dataset (docs/interfaces.md keys and more).

    Parameters
    ----------
    ds : xarray.Dataset
        A result file's root group.
    options : AnalysisOptions, optional

    Returns
    -------
    dict
        JSON-serialisable (NaN mapped to None). Top-level front, compaction, indicator and
        shaking numbers describe the primary event (the first shaking event with a front,
        else the first shaking event); `events` lists every shaking event.

    Raises
    ------
    LiqsimError
        See `analyze`.
    """
    return analyze(ds, options).summary
